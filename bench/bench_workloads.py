"""Benchmark: what users run (issue 17) — real-time factors of the example cases as they are.

One 1800 s realisation each, 120-component JONSWAP (the case's seaway), the case's own models
(radiation from the Capytaine database, floodwater models, roll damping), the case's time
step (the Ro-Ro 0.25 s since 2026-12-21, the 5415 0.2 s since 2026-12-20; the default
0.1 s), one core, after compilation and with the hydrodynamic databases in the cache (the
first solve is timed separately by ``bench/bench_res14.py --fresh``):

* intact DTMB 5415 with Capytaine radiation (``cases/dtmb5415.yaml`` without its openings);
* damaged DTMB 5415 (``cases/dtmb5415.yaml``: two rooms quasi-static);
* damaged Ro-Ro (``cases/roro_ntua.yaml``: engine rooms quasi-static, vehicle deck shallow
  water), at its model's KG 6.914 m in Hs 2.0 m: a run that survives the whole 1800 s with
  water on the vehicle deck (~1500 t aboard at the end; until 2026-12-21 the bench ran Hs 2.5 m,
  which capsizes at 896 s, so its factor covered half a run);

plus the start-up of ``shipstab simulate`` (cache present), in calm water and in the Ro-Ro's
Hs 2.0 m sea (the irregular run also sets up the spectrum and its components), the best of
five, as the VM's speed swings between minutes: the whole wall time of a 0.1-s run from the
shell — the command to its first step, that step and the exit —, and (until 2026-12-22 the
only figure) that time less the run's own ``wall_s``. The second leaves out the time loop's
first call, which loads the kernel from numba's cache (~0.1 s) before the first step; the
first counts it, so it is the one that bounds "the command to the first step".

Each run is repeated ``--repeat`` times (same realisation) and the best wall time counts; the
process's CPU time is printed too (what one dedicated core would take on a shared machine).
``make bench``.
"""

from __future__ import annotations

import argparse
import copy
import json
import os
import platform
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from shipstab_cli.api import _ship, load_case  # noqa: E402
from shipstab_cli.dynamics.simulate import prepare, run_case  # noqa: E402

WORKLOADS = (
    # name, case file, KG (m), Hs (m), damaged
    ("intact DTMB 5415, radiation", "cases/dtmb5415.yaml", 7.555, 4.0, False),
    ("damaged DTMB 5415 (2 rooms)", "cases/dtmb5415.yaml", 7.555, 4.0, True),
    ("damaged Ro-Ro (3 rooms, SW deck)", "cases/roro_ntua.yaml", 6.914, 2.0, True),
)


def time_run(case_file: str, kg: float, hs: float, damaged: bool, duration: float,
             repeat: int) -> dict:
    case = load_case(ROOT / case_file)
    ship = _ship(case)
    if not damaged:
        ship = copy.copy(ship)
        ship.openings = []
    tp = case.seaway.tp_values(hs)[0]
    prep = prepare(case, ship, kg)
    run_case(case, ship, kg, hs=hs, tp=tp, index=0, prepared=prep, duration=5.0)  # compile
    walls, cpus = [], []
    row = {}
    for _ in range(max(1, repeat)):
        t0, c0 = time.perf_counter(), time.process_time()
        _, row = run_case(case, ship, kg, hs=hs, tp=tp, index=0, prepared=prep,
                          duration=duration)
        walls.append(time.perf_counter() - t0)
        cpus.append(time.process_time() - c0)
    return {"row": row, "wall": min(walls), "cpu": min(cpus), "walls": walls,
            "memory_states": int(prep.radiation.a.shape[0]),
            "rooms": 0 if prep.flooding is None else len(prep.flooding.names),
            "time_step": float(case.simulation.time_step)}


def startup(case_file: str, kg: float, repeat: int,
            hs: float | None = None) -> tuple[float, float]:
    """Wall time (s) of ``shipstab simulate CASE --kg KG [--hs HS] --duration 0.1 --json``,
    whole and less its run's ``wall_s`` (which holds the kernel's load from numba's cache):
    the best of ``repeat`` of each."""
    exe = Path(sys.executable).with_name("shipstab")
    sea = [] if hs is None else ["--hs", str(hs)]
    # the package's bytecode up to date, as `make bench` leaves it (the Makefile's PYC target:
    # with PYTHONDONTWRITEBYTECODE set, an edited module is compiled again at every start)
    subprocess.run([sys.executable, "-m", "compileall", "-q", str(ROOT / "shipstab_cli")],
                   check=True)
    whole = less_run = float("inf")
    for _ in range(max(1, repeat)):
        t0 = time.perf_counter()
        out = subprocess.run([str(exe), "simulate", str(ROOT / case_file), "--kg", str(kg),
                              *sea, "--duration", "0.1", "--json"], capture_output=True,
                             text=True, check=True)
        wall = time.perf_counter() - t0
        whole = min(whole, wall)
        less_run = min(less_run, wall - json.loads(out.stdout)["wall_s"])
    return whole, less_run


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--duration", type=float, default=1800.0)
    ap.add_argument("--repeat", type=int, default=2, help="runs per workload; the best counts")
    args = ap.parse_args()
    print(f"machine: {platform.machine()}, {os.cpu_count()} cores, Python "
          f"{platform.python_version()}; one core per run")
    for name, case_file, kg, hs, damaged in WORKLOADS:
        r = time_run(case_file, kg, hs, damaged, args.duration, args.repeat)
        row = r["row"]
        d = row["duration_s"]
        print(f"  {name:<34s} {d:.0f} s in {r['wall']:6.2f} s wall -> {d / r['wall']:6.0f}x "
              f"real time (CPU {d / r['cpu']:6.0f}x); {r['memory_states']} memory states, "
              f"{r['rooms']} rooms, step {r['time_step']:g} s; {row['outcome']}, max roll "
              f"{row['max_abs_roll_deg']:.1f} deg (best of {len(r['walls'])}: "
              f"{', '.join(f'{w:.2f}' for w in r['walls'])} s)")
    calm = startup("cases/roro_ntua.yaml", 6.914, 5)
    sea = startup("cases/roro_ntua.yaml", 6.914, 5, hs=2.0)
    print(f"  shipstab simulate of 0.1 s, the command to its exit (cache present; best of 5): "
          f"calm water {calm[0]:.2f} s, Hs 2.0 m {sea[0]:.2f} s; less the run's wall_s (the "
          f"kernel's load from the cache): {calm[1]:.2f} s, {sea[1]:.2f} s")


if __name__ == "__main__":
    main()
