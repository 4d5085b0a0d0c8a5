"""numba's on-disk kernel cache, invalidated when any of shipstab's kernel sources changes.

numba keys a cached function by its own source file alone (a SHA-256 of that file's bytes),
so a kernel that inlines or calls a function of another file — the time loop calls the
floodwater, the hull pressure, the wave tables, each in a file of its own — loads its old
machine code after that other file changed: after a ``git pull`` into an editable install
(``make setup`` installs so) or a developer's edit, ``shipstab simulate`` would run the old
physics without a word. Importing this module (every module that defines
``@nb.njit(cache=True)`` kernels does, before its first one; a test checks it) puts locators in
front of numba's own that keep the same cache folders (``NUMBA_CACHE_DIR`` when set, else the
source's ``__pycache__``, else numba's user-wide folder) but stamp every cached kernel of this
package with the SHA-256 of all of its kernel sources (:func:`package_stamp`): a change to any
of them recompiles each kernel once (about 1.5 min for the damaged Ro-Ro's time loop) instead
of running stale code. Built on numba's cache-locator classes (``numba.core.caching``).
"""

from __future__ import annotations

import functools
from pathlib import Path

from numba.core import caching

from .diskcache import code_digest

__all__ = ["install", "kernel_sources", "package_stamp"]

_PACKAGE = Path(__file__).resolve().parent


def kernel_sources(package: Path = _PACKAGE) -> list[Path]:
    """Every ``.py`` file below ``package`` that mentions ``njit``, sorted: the sources whose
    change must recompile the kernels."""
    return sorted(p for p in package.rglob("*.py") if b"njit" in p.read_bytes())


@functools.cache
def package_stamp(package: Path = _PACKAGE) -> str:
    """:func:`~shipstab_cli.diskcache.code_digest` of :func:`kernel_sources` (once per
    process): the source stamp of every cached kernel of shipstab."""
    return code_digest(*kernel_sources(package))


def _in_package(py_file: str) -> bool:
    try:
        return Path(py_file).resolve().is_relative_to(_PACKAGE)
    except (OSError, ValueError):
        return False


class _PackageStamped:
    """A numba cache locator for this package's kernels only, stamped by the whole package."""

    def get_source_stamp(self) -> str:
        return package_stamp()

    @classmethod
    def from_function(cls, py_func, py_file):  # noqa: ANN001, ANN206 (numba's signature)
        if not _in_package(py_file):
            return None
        return super().from_function(py_func, py_file)


def _numba(name: str):  # noqa: ANN202
    """numba's class ``name`` (public since numba 0.6x, with a leading underscore before)."""
    return getattr(caching, name, None) or getattr(caching, "_" + name)


class _UserProvided(_PackageStamped, _numba("UserProvidedCacheLocator")):
    pass


class _InTree(_PackageStamped, _numba("InTreeCacheLocator")):
    pass


class _UserWide(_PackageStamped, _numba("UserWideCacheLocator")):
    pass


_LOCATORS = [_UserProvided, _InTree, _UserWide]


def install() -> None:
    """Put the package-stamped locators first in numba's list (idempotent)."""
    impl = _numba("CacheImpl")
    current = impl._locator_classes
    if current[:len(_LOCATORS)] != _LOCATORS:
        impl._locator_classes = [*_LOCATORS, *(c for c in current if c not in _LOCATORS)]


install()
