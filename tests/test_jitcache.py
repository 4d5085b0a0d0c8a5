"""numba's kernel cache is stamped by every kernel source of the package (shipstab_cli._jitcache):
a change to a callee in another file must not leave a caller's cached machine code in use."""

from __future__ import annotations

import re
import shutil
from pathlib import Path

import shipstab_cli
from shipstab_cli import _jitcache

PACKAGE = Path(shipstab_cli.__file__).resolve().parent


def test_every_kernel_module_imports_the_stamp_before_its_kernels():
    """A module that defines cached kernels imports _jitcache before its first decorator (else
    its kernels would be cached under numba's own per-file stamp if it were imported first)."""
    checked = 0
    for path in sorted(PACKAGE.rglob("*.py")):
        text = path.read_text()
        first = re.search(r"^@(nb\.)?njit\(.*cache=True", text, re.M)
        if first is None:
            continue
        checked += 1
        stamp = re.search(r"^from \.+ import _jitcache", text, re.M)
        assert stamp is not None and stamp.start() < first.start(), path
    assert checked >= 12


def test_the_stamp_changes_with_any_kernel_source_only(tmp_path):
    """Editing a kernel file (a comment in the deck solver) changes the stamp every kernel is
    cached under; editing a file without kernels (the HTML report) does not."""
    def edited(name: str, where: str | None) -> Path:
        copy = tmp_path / name / "shipstab_cli"
        shutil.copytree(PACKAGE, copy, ignore=shutil.ignore_patterns("__pycache__"))
        if where is not None:
            path = copy / where
            path.write_text(path.read_text() + "\n# an edit\n")
        return copy

    before = _jitcache.package_stamp(edited("same", None))
    assert before == _jitcache.package_stamp(PACKAGE)
    assert b"njit" not in (PACKAGE / "report" / "html.py").read_bytes()
    assert _jitcache.package_stamp(edited("report", "report/html.py")) == before
    assert _jitcache.package_stamp(edited("deck", "flooding/shallow_water.py")) != before
    names = [p.relative_to(PACKAGE).as_posix() for p in _jitcache.kernel_sources()]
    assert "flooding/shallow_water.py" in names and "dynamics/kernel.py" in names


def test_numba_caches_the_time_loop_under_the_package_stamp():
    """The time-loop kernel and the deck's cube roots are located by the package-stamped
    locators and stamped with the whole package (not with their own files alone)."""
    from shipstab_cli.dynamics import kernel
    from shipstab_cli.flooding import shallow_water

    for fn in (kernel.simulate, shallow_water.cube_roots):
        locator = fn._cache._impl.locator
        assert isinstance(locator, tuple(_jitcache._LOCATORS)), type(locator)
        assert locator.get_source_stamp() == _jitcache.package_stamp()
    assert not _jitcache._in_package(__file__)
