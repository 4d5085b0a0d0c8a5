"""Capytaine's Green-function tabulation computed in slices on several processes
(shipstab_cli.hydrodynamics.green_tabulation): the same table bit for bit as Capytaine's own
routine over the whole grid, saved where Capytaine's Delhommeau loads it from."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("capytaine")

from shipstab_cli.hydrodynamics import green_tabulation as gt  # noqa: E402

# a small grid of Capytaine's own spacing (the default is 676 x 372 points of 1001
# integration points: 21.7 s on one core); the slicing does not depend on the size
SMALL = {"tabulation_nr": 40, "tabulation_rmax": 100.0, "tabulation_nz": 30,
         "tabulation_zmin": -251.0, "tabulation_nb_integration_points": 201,
         "tabulation_grid_shape": "scaled_nemoh3"}


def test_sliced_tabulation_equals_capytaines_whole_table():
    import capytaine as cpt

    whole = cpt.Delhommeau(tabulation_cache_dir=None, **SMALL)  # Capytaine computes it
    r, z, values = gt.compute_tabulation("float64", SMALL, jobs=2)
    np.testing.assert_array_equal(r, whole.tabulated_r_range)
    np.testing.assert_array_equal(z, whole.tabulated_z_range)
    assert values.shape == (40, 30, 5)
    assert np.array_equal(values, whole.tabulated_integrals)  # bit for bit
    # three uneven contiguous slices too
    sliced = np.concatenate([gt.tabulation_slice("float64", p, z, 201)
                             for p in np.array_split(r, 3)])
    assert np.array_equal(sliced, whole.tabulated_integrals)


def test_saved_tabulation_is_what_capytaine_loads(tmp_path, monkeypatch):
    import capytaine as cpt
    from capytaine.green_functions.delhommeau import Delhommeau

    assert gt.ensure_tabulation("float64", jobs=2, cache_dir=tmp_path, settings=SMALL)
    path = gt.tabulation_path("float64", SMALL, tmp_path)
    assert path.exists() and list(tmp_path.iterdir()) == [path]  # no temporary file left
    assert not gt.ensure_tabulation("float64", jobs=2, cache_dir=tmp_path, settings=SMALL)

    def no_tabulation(*args, **kwargs):
        raise AssertionError("Capytaine computed the tabulation instead of loading it")

    monkeypatch.setattr(Delhommeau, "_create_tabulation", no_tabulation)
    loaded = cpt.Delhommeau(tabulation_cache_dir=str(tmp_path), **SMALL)
    monkeypatch.undo()
    own = cpt.Delhommeau(tabulation_cache_dir=None, **SMALL)
    assert np.array_equal(loaded.tabulated_integrals, own.tabulated_integrals)


def test_default_settings_are_capytaines():
    from capytaine.green_functions.delhommeau import _default_parameters

    s = gt.tabulation_settings()
    assert all(s[k] == _default_parameters[k] for k in s)
    name = gt.tabulation_path("float64", s, "/x").name
    assert name == "tabulation_float64_scaled_nemoh3_676_100.0_372_-251.0_1001.npz"


def test_the_installed_tabulation_is_used_when_it_is_there(tmp_path, monkeypatch):
    """``make setup`` puts the table into the environment (the module's ``main``); a solve
    then loads it from there and computes none; without one (``SHIPSTAB_TABULATION_DIR``
    empty) it is computed into Capytaine's cache directory as before."""
    import sys

    import capytaine
    from capytaine.green_functions.delhommeau import Delhommeau

    monkeypatch.delenv("SHIPSTAB_TABULATION_DIR", raising=False)
    assert gt.installed_dir() == (Path(sys.prefix) / "share" / "shipstab"
                                  / f"capytaine-{capytaine.__version__}")
    monkeypatch.setattr(gt, "tabulation_settings", lambda: dict(SMALL))
    inst, user = tmp_path / "installed", tmp_path / "user"
    monkeypatch.setenv("CAPYTAINE_CACHE_DIR", str(user))
    monkeypatch.setenv("SHIPSTAB_TABULATION_DIR", str(inst))
    assert gt.installed_dir() == inst
    assert gt.main(["--precision", "float64", "--jobs", "2"]) == 0
    assert gt.tabulation_path("float64", SMALL, inst).is_file()

    def no_tabulation(*args, **kwargs):
        raise AssertionError("Capytaine computed the tabulation instead of loading it")

    monkeypatch.setattr(Delhommeau, "_create_tabulation", no_tabulation)
    g = gt.green_function("float64", jobs=2)
    assert g.tabulation_cache_dir == str(inst)
    assert not list(user.rglob("tabulation_*"))
    monkeypatch.undo()
    monkeypatch.setattr(gt, "tabulation_settings", lambda: dict(SMALL))
    monkeypatch.setenv("CAPYTAINE_CACHE_DIR", str(user))
    monkeypatch.setenv("SHIPSTAB_TABULATION_DIR", "")
    assert gt.installed_dir() is None
    g = gt.green_function("float64", jobs=2)
    assert Path(g.tabulation_cache_dir).parent == user  # Capytaine's <cache>/<version>
    assert gt.tabulation_path("float64", SMALL, g.tabulation_cache_dir).is_file()
    own = Delhommeau(tabulation_cache_dir=None, **SMALL)
    assert np.array_equal(g.tabulated_integrals, own.tabulated_integrals)
