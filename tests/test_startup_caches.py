"""The start-up caches (issue 17): each returns exactly what it replaces, and misses when what it
was built from changes.

* generated hull meshes (geometry/mesh_cache.py): a cache hit equals a fresh build bit for bit;
  another parameter or panel size is another key;
* the netCDF database's .npz twin (hydrodynamics/database.py): equal to the netCDF load;
* the fitted radiation memory (dynamics/simulate.cached_radiation): equal to the fit;
* the per-run set-up kept in memory between the runs of a sweep: the equal-energy bin edges
  (waves/discretise.py) and the merged compartment meshes (flooding/quasi_static.py, also on
  disk for the next command) — a run with them kept equals a run that built them, bit for bit.
"""

from __future__ import annotations

import numpy as np
import pytest

from shipstab_cli.geometry import mesh_cache
from shipstab_cli.geometry.parametric import parametric_hull
from shipstab_cli.hydrodynamics.database import HydroDatabase, cache_key, get_database

PARAMS = dict(length_bp=40.0, breadth=8.0, depth=4.0, draft=2.0, block_coefficient=0.6,
              midship_coefficient=0.95, panel_size=2.0)


@pytest.fixture
def cache_dir(tmp_path, monkeypatch):
    monkeypatch.setenv("SHIPSTAB_CACHE_DIR", str(tmp_path / "cache"))
    return tmp_path / "cache"


def test_mesh_cache_returns_the_built_mesh_exactly(cache_dir):
    build = lambda: parametric_hull(**PARAMS)  # noqa: E731
    fresh = build()
    first = mesh_cache.cached_mesh("parametric", PARAMS, build)  # a miss: built and stored
    calls = []
    second = mesh_cache.cached_mesh("parametric", PARAMS, lambda: calls.append(1) or build())
    assert not calls, "the second call must come from the cache"
    for m in (first, second):
        assert np.array_equal(m.vertices, fresh.vertices) and m.vertices.dtype == np.float64
        assert np.array_equal(m.faces, fresh.faces) and m.faces.dtype == np.int64
    assert len(list((cache_dir / "meshes").glob("parametric-*.npz"))) == 1
    # another panel size is another mesh
    other = dict(PARAMS, panel_size=1.5)
    mesh_cache.cached_mesh("parametric", other, lambda: calls.append(1) or
                           parametric_hull(**other))
    assert calls == [1]
    assert len(list((cache_dir / "meshes").glob("parametric-*.npz"))) == 2


def test_mesh_cache_ignores_a_damaged_file(cache_dir):
    build = lambda: parametric_hull(**PARAMS)  # noqa: E731
    mesh_cache.cached_mesh("parametric", PARAMS, build)
    (path,) = (cache_dir / "meshes").glob("parametric-*.npz")
    path.write_bytes(b"not a numpy file")
    again = mesh_cache.cached_mesh("parametric", PARAMS, build)
    assert np.array_equal(again.vertices, build().vertices)


def _database() -> HydroDatabase:
    rng = np.random.default_rng(3)
    nw = 12
    a = rng.normal(size=(nw, 6, 6))
    b = rng.normal(size=(nw, 6, 6))
    return HydroDatabase(
        omega=np.linspace(0.2, 2.0, nw), added_mass=a + a.transpose(0, 2, 1),
        damping=b @ b.transpose(0, 2, 1), added_mass_inf=np.eye(6) * 1e5,
        headings_deg=np.array([90.0]),
        diffraction=rng.normal(size=(1, nw, 6)) + 1j * rng.normal(size=(1, nw, 6)),
        depth=np.inf, meta={"source": "test", "solve_seconds": 1.5})


def test_database_npz_twin_equals_the_netcdf_load(tmp_path):
    db = _database()
    verts = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0]])
    faces = np.array([[0, 1, 2]])
    key = cache_key(verts, faces, db.omega, db.headings_deg, 1025.0, 9.81, np.inf,
                    np.zeros(3), True)
    db.save_netcdf(tmp_path / f"{key}.nc")
    netcdf = HydroDatabase.load_netcdf(tmp_path / f"{key}.nc")
    args = (verts, faces, db.omega, db.headings_deg, 1025.0, 9.81, np.inf, np.zeros(3))
    first = get_database(*args, cache_dir=tmp_path, progress=False)  # netCDF, writes the twin
    assert (tmp_path / f"{key}.npz").is_file()
    second = get_database(*args, cache_dir=tmp_path, progress=False)  # the twin
    for got in (first, second):
        for name in ("omega", "added_mass", "damping", "added_mass_inf", "headings_deg",
                     "diffraction", "rotation_centre"):
            assert np.array_equal(getattr(got, name), getattr(netcdf, name)), name
        assert (got.rho, got.g, got.depth) == (netcdf.rho, netcdf.g, netcdf.depth)
        assert got.meta["cache"] == "hit"


def test_radiation_fit_cache_is_the_fit(cache_dir, monkeypatch):
    from shipstab_cli.dynamics import simulate

    monkeypatch.setattr("shipstab_cli.hydrodynamics.database.default_cache_dir",
                        lambda: cache_dir / "hydrodb")
    db = HydroDatabase.load_netcdf(_saved(_real_like_database(), cache_dir))
    fit, report = simulate.radiation_from_database(db, 0.1)
    calls = []
    real = simulate.radiation_from_database
    monkeypatch.setattr(simulate, "radiation_from_database",
                        lambda *a, **k: calls.append(1) or real(*a, **k))
    first, _ = simulate.cached_radiation(db, 0.1)  # miss: fitted and stored
    second, rep2 = simulate.cached_radiation(db, 0.1)  # hit
    assert calls == [1]
    for rad in (first, second):
        for name in ("added_mass_inf", "a", "b", "c"):
            assert np.array_equal(getattr(rad, name), getattr(fit, name)), name
    assert rep2.keys() == report.keys()
    simulate.cached_radiation(db, 0.05)  # another step: another fit
    assert calls == [1, 1]


def _real_like_database() -> HydroDatabase:
    """A passive, smooth database: the heave and roll of a box-like hull (one-DOF damping
    peaks), enough for the state-space fit to run."""
    w = np.linspace(0.1, 3.0, 40)
    a = np.zeros((w.size, 6, 6))
    b = np.zeros((w.size, 6, 6))
    for d, (a0, b0, w0) in {2: (4e5, 3e5, 1.0), 3: (2e6, 1e6, 0.8), 1: (3e5, 2e5, 0.9)}.items():
        a[:, d, d] = a0 * (1.0 + 0.3 * np.exp(-((w - w0) / 0.5) ** 2))
        b[:, d, d] = b0 * (w / w0) ** 2 * np.exp(1.0 - (w / w0) ** 2)
    ainf = np.diag([1e5, 3e5, 4e5, 2e6, 1e7, 1e7])
    for d in (0, 4, 5):
        a[:, d, d] = ainf[d, d]
    return HydroDatabase(omega=w, added_mass=a, damping=b, added_mass_inf=ainf,
                         headings_deg=np.array([90.0]),
                         diffraction=np.zeros((1, w.size, 6), dtype=complex))


def _saved(db: HydroDatabase, folder) -> object:
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / "db.nc"
    db.save_netcdf(path)
    return path


def test_kept_equal_energy_edges_are_the_computed_ones():
    from shipstab_cli.waves import discretise as d

    rng = lambda: np.random.default_rng(5)  # noqa: E731
    d._EDGES.clear()
    first = d.randomised_equal_energy("jonswap", 3.0, 4 * 3.0 ** 0.5, 3.3, 120, rng())
    assert len(d._EDGES) == 1
    # another Hs and Tp with the default cut-offs (0.5 and 5 ωp): the same edges in x
    d.randomised_equal_energy("jonswap", 1.0, 4.0, 3.3, 120, rng())
    assert len(d._EDGES) == 1
    kept = d.randomised_equal_energy("jonswap", 3.0, 4 * 3.0 ** 0.5, 3.3, 120, rng())
    for a, b in zip(first, kept, strict=True):
        assert np.array_equal(a, b)
    shape = d._Shape("jonswap", 3.0, 6.0, 3.3, 0.07, 0.09)
    edges = d._equal_energy_edges(shape, 0.5, 5.0, 40)
    edges[:] = -1.0  # a caller's change does not reach the kept copy
    assert np.array_equal(d._equal_energy_edges(shape, 0.5, 5.0, 40),
                          d._compute_edges(shape, 0.5, 5.0, 40))


def test_kept_compartment_meshes_give_the_same_run(cache_dir):
    from shipstab_cli.api import _ship, load_case
    from shipstab_cli.dynamics.simulate import prepare, run_case
    from shipstab_cli.flooding import quasi_static as qs

    case = load_case("cases/roro_ntua.yaml")
    case = case.model_copy(update={"hydrodynamics": case.hydrodynamics.model_copy(
        update={"radiation": "none"})})
    ship = _ship(case)
    prep = prepare(case, ship, 6.914)
    qs._SIMPLIFIED.clear()
    built, _ = run_case(case, ship, 6.914, hs=3.0, tp=6.93, index=2, prepared=prep,
                        duration=60.0)
    assert len(qs._SIMPLIFIED) == 1
    kept, _ = run_case(case, ship, 6.914, hs=3.0, tp=6.93, index=2, prepared=prep,
                       duration=60.0)
    assert len(qs._SIMPLIFIED) == 1
    for k, v in built.series.items():
        assert np.array_equal(v, kept.series[k], equal_nan=True), k
    # the next process: memory empty, the merged meshes from the disk cache, bit for bit
    stored = list((cache_dir / "merged").glob("*.npz"))
    assert len(stored) == 1
    merged = next(iter(qs._SIMPLIFIED.values()))
    qs._SIMPLIFIED.clear()
    calls = []
    real = qs._simplify
    qs._simplify = lambda *a: calls.append(1) or real(*a)
    try:
        again, _ = run_case(case, ship, 6.914, hs=3.0, tp=6.93, index=2, prepared=prep,
                            duration=60.0)
    finally:
        qs._simplify = real
    assert not calls, "the merged meshes must come from the disk cache"
    for a, b in zip(merged, next(iter(qs._SIMPLIFIED.values())), strict=True):
        assert a.dtype == b.dtype and np.array_equal(a, b)
    for k, v in built.series.items():
        assert np.array_equal(v, again.series[k], equal_nan=True), k
    # another merge (this file's bytes, numpy or scipy) is another key
    assert qs._disk_key(b"x") != qs._disk_key(b"y")
