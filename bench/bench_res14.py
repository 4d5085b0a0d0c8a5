"""Benchmark: the whole Res.14 matrix of the Ro-Ro example, as a user runs it (issue 17).

``shipstab sweep cases/roro_ntua.yaml --preset res14 -j 2`` (4 KG x 7 Hs x 10 realisations of
1800 s = 280 runs) as a subprocess, with the hydrodynamic database and the start-up caches in
place (``cached``) and, with ``--fresh``, also from empty caches (a temporary
``SHIPSTAB_CACHE_DIR`` and ``XDG_CACHE_HOME``: the first Capytaine solve included; Capytaine's
Green-function table is part of the installation, ``make setup``, and stays — with
``--without-table`` too it is computed as well, as for shipstab installed without ``make``:
``SHIPSTAB_TABULATION_DIR`` empty). Prints the
wall time, the runs per minute and the real-time factor per run and per core (simulated
seconds of all runs over wall time x jobs). Takes about 7 minutes per sweep on the 2-core
machine; not part of ``make test``.

    .venv/bin/python bench/bench_res14.py [--fresh [--without-table]] [--jobs 2] [--preset res14]
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pyarrow.parquet as pq

ROOT = Path(__file__).resolve().parents[1]
CASE = ROOT / "cases" / "roro_ntua.yaml"


def sweep(jobs: int, preset: str, env: dict[str, str]) -> tuple[float, float, int]:
    """(wall s, simulated s of all runs, runs) of one sweep into a fresh directory."""
    exe = Path(sys.executable).with_name("shipstab")
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "out"
        t0 = time.perf_counter()
        subprocess.run([str(exe), "sweep", str(CASE), "--preset", preset, "-j", str(jobs),
                        "-o", str(out), "--quiet"], check=True, env=env,
                       stdout=subprocess.DEVNULL)
        wall = time.perf_counter() - t0
        runs = pq.read_table(out / "runs.parquet", columns=["duration_s"],
                             use_threads=False).column(0).to_numpy()
    return wall, float(runs.sum()), int(runs.size)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--preset", default="res14")
    ap.add_argument("--fresh", action="store_true", help="also from empty caches")
    ap.add_argument("--without-table", action="store_true",
                    help="with --fresh: and no installed Green-function table")
    args = ap.parse_args()
    if args.without_table and not args.fresh:
        ap.error("--without-table goes with --fresh")
    cases = [("cached", dict(os.environ))]
    if args.fresh:
        tmp = tempfile.mkdtemp(prefix="shipstab-bench-cache-")
        env = {**os.environ, "SHIPSTAB_CACHE_DIR": tmp, "XDG_CACHE_HOME": tmp}
        if args.without_table:
            env["SHIPSTAB_TABULATION_DIR"] = ""
        cases.append(("fresh caches", env))
    print(f"shipstab sweep {CASE.relative_to(ROOT)} --preset {args.preset} -j {args.jobs} "
          f"({os.cpu_count()} cores)")
    for label, env in cases:
        wall, simulated, n = sweep(args.jobs, args.preset, env)
        print(f"  {label:<13s} {n} runs in {wall / 60:.1f} min wall: {60 * n / wall:.1f} "
              f"runs/min, {simulated / (wall * args.jobs):.0f}x real time per core "
              f"(simulated {simulated / 3600:.1f} h)")


if __name__ == "__main__":
    main()
