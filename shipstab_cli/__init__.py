"""shipstab: numerical Res.14 / MSC.141(76) survival tests of damaged ships in beam seas.

The Python API (design §9; :mod:`shipstab_cli.api`)::

    import shipstab_cli as ss
    case = ss.load_case("cases/roro_ntua.yaml")            # validated; raises ss.CaseError
    h = ss.hydrostatics(case, kg=6.914, damaged=True)      # dict, as `hydrostatics --json`
    row, ts = ss.simulate(case, kg=6.914, hs=2.5, seed=1)  # dict as `simulate --json`, DataFrame
    res = ss.sweep(case, preset="quick", jobs=2, out="out/roro")   # res.runs, .cells, .boundary

The names are imported on first use, so ``import shipstab_cli`` stays light.
"""

from importlib.metadata import PackageNotFoundError, version
from typing import Any

from ._exit_guard import install as _install_exit_guard

try:
    __version__ = version("shipstab-cli")
except PackageNotFoundError:  # running from a source tree that is not installed
    __version__ = "0.1.0"

_install_exit_guard()

_API = ("load_case", "hydrostatics", "simulate", "sweep", "open_sweep", "read_table",
        "SweepResult")

__all__ = ["CaseError", "__version__", *_API]


def __getattr__(name: str) -> Any:
    if name in _API:
        from . import api

        return getattr(api, name)
    if name == "CaseError":
        from .case.errors import CaseError

        return CaseError
    raise AttributeError(f"module 'shipstab_cli' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))
