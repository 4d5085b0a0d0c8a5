"""Benchmark: the first BEM solve of the Ro-Ro example (issue 17: ≤ 30 s on the 2-core machine).

The database exactly as ``shipstab simulate``/``sweep`` ask for it (``prepare``:
:func:`~shipstab_cli.hydrodynamics.database.database_for_ship` of ``cases/roro_ntua.yaml`` at
its first KG, damaged start, the BEM mesh of ``hydro_mesh`` at panel size max(case, L/40), the
damage-facing heading), into an empty temporary cache, so that the Capytaine solve is timed
as a user's first run meets it. Prints the wall time, the CPU time of this process and of its
children (Capytaine's loky workers, sampled with psutil before they stop, and the reaped ones
from ``getrusage``), the panels, the BEM frequencies and the machine's load (``os.getloadavg``)
before and after: on a shared machine the wall time alone says little.

``--earlier`` times the path before issue 17 instead (full mesh, all 40 frequencies, float64,
one process with Capytaine's threads: ``bem_step=1, symmetric=False, precision="float64"``,
``SHIPSTAB_BEM_JOBS=1``). ``--save FILE.npz`` keeps the database (ω, A, B, X at the case's
heading, about G); ``--reference FILE.npz`` (an ``--earlier --save`` file) prints the largest
relative difference of each coefficient of tests/test_bem_speed_accuracy.py over all the
database frequencies from 0.40 rad/s (the res14 seaways' lowest component) up.
``--fresh-tabulation`` also starts without Capytaine's Green-function table: an empty
Capytaine cache (``CAPYTAINE_CACHE_DIR`` a temporary directory) and no installed table
(``SHIPSTAB_TABULATION_DIR`` empty; ``make setup`` computes one into the environment): the
solve then includes the tabulation, computed once per machine and Capytaine version
(:mod:`shipstab_cli.hydrodynamics.green_tabulation`), as for shipstab installed without
``make``. ``make bench`` (both ways); not part of ``make test``.

    .venv/bin/python bench/bench_bem.py [--earlier] [--fresh-tabulation] [--save db.npz]
        [--reference ref.npz]
"""

from __future__ import annotations

import argparse
import os
import resource
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from shipstab_cli.api import _ship, load_case  # noqa: E402
from shipstab_cli.dynamics.simulate import _heading, hydro_mesh  # noqa: E402
from shipstab_cli.hydrodynamics.database import database_for_ship  # noqa: E402

CASE = ROOT / "cases" / "roro_ntua.yaml"


def _cpu_seconds() -> tuple[float, float]:
    """(this process's user+system CPU s, all threads; its children's: living + reaped)."""
    me = resource.getrusage(resource.RUSAGE_SELF)
    reaped = resource.getrusage(resource.RUSAGE_CHILDREN)
    living = 0.0
    try:
        import psutil

        for child in psutil.Process().children(recursive=True):
            try:
                t = child.cpu_times()
                living += t.user + t.system
            except psutil.Error:
                pass
    except ImportError:
        pass
    return me.ru_utime + me.ru_stime, reaped.ru_utime + reaped.ru_stime + living


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--kg", type=float, default=None, help="KG (m); default the case's first")
    ap.add_argument("--save", type=Path, default=None, help="write the database to this .npz")
    ap.add_argument("--earlier", action="store_true", help="the path before issue 17")
    ap.add_argument("--reference", type=Path, default=None,
                    help="compare with this .npz (written by --earlier --save)")
    ap.add_argument("--fresh-tabulation", action="store_true",
                    help="also an empty Capytaine cache (the Green-function tabulation timed)")
    args = ap.parse_args()
    if args.fresh_tabulation:
        cpt_tmp = tempfile.TemporaryDirectory(prefix="shipstab-bench-cpt-")
        os.environ["CAPYTAINE_CACHE_DIR"] = cpt_tmp.name  # removed at exit
        os.environ["SHIPSTAB_TABULATION_DIR"] = ""  # and no installed table
    earlier = dict(bem_step=1, symmetric=False, precision="float64") if args.earlier else {}
    if args.earlier:
        os.environ["SHIPSTAB_BEM_JOBS"] = "1"
    case = load_case(CASE)
    ship = _ship(case)
    kg = args.kg if args.kg is not None else float(case.loading.kg[0])
    mesh = hydro_mesh(case, ship)
    panel = max(case.hull.panel_size, ship.length / 40.0)
    load0 = os.getloadavg()
    with tempfile.TemporaryDirectory(prefix="shipstab-bench-bem-") as tmp:
        cpu0 = _cpu_seconds()
        t0 = time.perf_counter()
        db = database_for_ship(ship, kg, damaged=True, panel_size=panel,
                               headings_deg=(_heading(case, ship),), hull_mesh=mesh,
                               cache_dir=tmp, progress=False, **earlier)
        wall = time.perf_counter() - t0
        cpu1 = _cpu_seconds()
    load1 = os.getloadavg()
    me, kids = cpu1[0] - cpu0[0], cpu1[1] - cpu0[1]
    m = db.meta
    tab = ", Green-function tabulation included" if args.fresh_tabulation else ""
    print(f"first BEM solve ({'earlier path' if args.earlier else 'default path'}{tab}), "
          f"{CASE.relative_to(ROOT)} at KG {kg} m (damaged start), {os.cpu_count()} cores")
    print(f"  panels: {m.get('n_panels')} hull + {m.get('n_lid_panels')} lid; "
          f"{m.get('n_bem_omega', db.omega.size)} BEM frequencies + infinity "
          f"(database: {db.omega.size}, {db.omega[0]:.3f}-{db.omega[-1]:.3f} rad/s); "
          f"symmetric {m.get('symmetric', False)}, {m.get('precision', 'float64')}, "
          f"{m.get('n_jobs', 1)} process(es)")
    print(f"  wall {wall:.1f} s (Capytaine {m.get('solve_seconds', float('nan')):.1f} s); "
          f"CPU {me + kids:.1f} s ({me:.1f} s this process, {kids:.1f} s its workers)")
    print(f"  load average (1, 5, 15 min) before {load0[0]:.2f} {load0[1]:.2f} {load0[2]:.2f}, "
          f"after {load1[0]:.2f} {load1[1]:.2f} {load1[2]:.2f}")
    if args.save is not None:
        b = db.heading_index(_heading(case, ship))
        np.savez(args.save, omega=db.omega, added_mass=db.added_mass, damping=db.damping,
                 added_mass_inf=db.added_mass_inf, diffraction=db.diffraction[b],
                 froude_krylov=db.froude_krylov[b], wall=wall, cpu=me + kids)
        print(f"  saved {args.save}")
    if args.reference is not None:
        compare(db, _heading(case, ship), args.reference)


def compare(db, heading_deg: float, path: Path) -> None:
    """Print the largest relative difference of each compared coefficient from the saved
    database at ``path`` over ω ≥ 0.40 rad/s (cross terms A24, B24: of their peak)."""
    from types import SimpleNamespace

    sys.path.insert(0, str(ROOT / "tests"))
    from test_bem_speed_accuracy import CROSS, curves

    ref = np.load(path)
    if not np.allclose(ref["omega"], db.omega, rtol=0, atol=1e-9):
        raise SystemExit(f"{path}: other frequencies")
    r = SimpleNamespace(added_mass=ref["added_mass"], damping=ref["damping"],
                        diffraction=ref["diffraction"][None],
                        froude_krylov=ref["froude_krylov"][None], heading_index=lambda h: 0)
    c_new, c_ref = curves(db, heading_deg), curves(r, heading_deg)
    band = db.omega >= 0.40
    print(f"  against {path} over {band.sum()} frequencies {db.omega[band][0]:.3f}-"
          f"{db.omega[-1]:.3f} rad/s (largest relative difference, at ω):")
    for name, y in c_ref.items():
        scale = np.abs(y).max() if name in CROSS else np.abs(y)
        err = (np.abs(c_new[name] - y) / scale)[band]
        k = int(np.argmax(err))
        print(f"    {name:6s} {100 * err[k]:5.2f} % at {db.omega[band][k]:.3f} rad/s")


if __name__ == "__main__":
    main()
