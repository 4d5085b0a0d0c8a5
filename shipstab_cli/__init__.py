"""shipstab: numerical Res.14 / MSC.141(76) survival tests of damaged ships in beam seas.

The Python API (design §9; :mod:`shipstab_cli.api`)::

    import shipstab_cli as ss
    case = ss.load_case("cases/roro_ntua.yaml")            # validated; raises ss.CaseError
    h = ss.hydrostatics(case, kg=6.914, damaged=True)      # dict, as `hydrostatics --json`
    row, ts = ss.simulate(case, kg=6.914, hs=2.5, seed=1)  # dict as `simulate --json`, DataFrame
    res = ss.sweep(case, preset="quick", jobs=2, out="out/roro")   # res.runs, .cells, .boundary

``ss.hydrostatics`` and ``ss.sweep`` are the API's functions, although subpackages of the same
names exist (``shipstab_cli.hydrostatics``, ``shipstab_cli.sweep``): those are imported here
first, so that the functions bound after them stay; reach the subpackages with ``from
shipstab_cli.sweep import engine`` or ``importlib.import_module``. The API module imports
only the standard library; numpy, numba and the rest load on the first call.
"""

from importlib.metadata import PackageNotFoundError, version

from ._exit_guard import install as _install_exit_guard

try:
    __version__ = version("shipstab-cli")
except PackageNotFoundError:  # running from a source tree that is not installed
    __version__ = "0.1.0"

_install_exit_guard()

# The subpackages whose names the API's functions take: import them (their __init__ files are
# empty or docstrings) before binding the functions, because importing a subpackage later
# would set the package attribute to the module.
from . import hydrostatics as _hydrostatics_package  # noqa: E402, F401
from . import sweep as _sweep_package  # noqa: E402, F401
from .api import (  # noqa: E402
    SweepResult,
    hydrostatics,
    load_case,
    open_sweep,
    read_table,
    simulate,
    sweep,
)


def __getattr__(name: str):  # noqa: ANN202 - module attribute hook
    if name == "CaseError":  # loaded on use: the case package imports pydantic
        from .case.errors import CaseError

        return CaseError
    raise AttributeError(f"module 'shipstab_cli' has no attribute {name!r}")

__all__ = ["CaseError", "SweepResult", "__version__", "hydrostatics", "load_case", "open_sweep",
           "read_table", "simulate", "sweep"]
