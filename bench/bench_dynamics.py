"""Benchmark: simulated seconds per wall second of one 1800 s irregular-sea realisation.

Box barge (100 × 20 × 10 m, 2048 triangles) and the DTMB 5415 mesh (3436 triangles), JONSWAP
Hs 4 m, Tp 8 s, γ 3.3, 120 components, beam seas, the Runge–Kutta–Nyström step at the default
time step, one core, after compilation; nonlinear hydrostatics + Froude–Krylov on the
instantaneous wetted hull, viscous roll damping and heading-line springs (no radiation memory:
its few states cost little beside the hull). Prints the real-time factor and runs per minute;
``make bench``.

The machine may be shared: each ship runs ``--repeat`` times (same realisation) and the best
wall time counts (the others are printed: their spread is the noise of the machine), plus the
wall time per time step (4 right-hand sides, 3 of which integrate the hull pressure: stages 2
and 3 share it). The CPU time of the run (the process's own time on its core) is printed too:
on a machine where other processes compete for the cores, it is what one dedicated core would
take (caches and memory bandwidth still shared).
"""

from __future__ import annotations

import argparse
import os
import platform
import time
from pathlib import Path

import numpy as np

from shipstab_cli.dynamics.model import RigidBody, Settings, Waves, run
from shipstab_cli.geometry.boxes import box_mesh
from shipstab_cli.geometry.stl import read_stl
from shipstab_cli.hydrostatics.equilibrium import Hull, Pose
from shipstab_cli.waves.realisation import make_realisation, realisation_seed

STL = Path(__file__).resolve().parents[1] / ".." / "shared" / "hulls" / "dtmb5415.stl"


def sea() -> Waves:
    real, _ = make_realisation("jonswap", 4.0, 8.0, 3.3, 120,
                               realisation_seed("bench", 4.0, 8.0, 0), 90.0)
    return Waves(np.array(real.omega), np.array(real.amplitude), np.array(real.phase),
                 np.array(real.wavenumber), 90.0)


def ships():
    box = box_mesh((0.0, 100.0), (-10.0, 10.0), (0.0, 10.0), 2.5)
    g = np.array([50.0, 0.0, 6.0])
    yield "box barge", box, g, 10_000.0, (7.0, 25.0, 25.0), 2e8
    if STL.exists():
        m = read_stl(STL)
        probe = np.array([70.0, 0.0, 7.555])
        it = Hull(m).integrals(probe, Pose(7.555 - 6.15, 0.0, 0.0))
        g = np.array([70.0 + it.centroid[0], 0.0, 7.555])
        yield "DTMB 5415", m, g, it.volume, (6.932, 36.0, 36.0), 5e7


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--duration", type=float, default=1800.0)
    ap.add_argument("--repeat", type=int, default=3, help="runs per ship; the best counts")
    args = ap.parse_args()
    waves = sea()
    print(f"machine: {platform.machine()}, {os.cpu_count()} cores, Python "
          f"{platform.python_version()}; numba kernels, one core")
    for name, mesh, g, volume, radii, b44 in ships():
        hull = Hull(mesh)
        pose = hull.equilibrium(volume, g)
        body = RigidBody(mesh.vertices, mesh.faces, g, 1025.0 * volume, radii)
        settings = Settings(duration=args.duration, b44_linear=b44)
        run(body, (pose.z_g, pose.phi, pose.theta), waves,
            Settings(duration=5.0, b44_linear=b44))  # compile
        walls, cpus = [], []
        for _ in range(max(1, args.repeat)):
            t0, c0 = time.perf_counter(), time.process_time()
            res = run(body, (pose.z_g, pose.phi, pose.theta), waves, settings)
            walls.append(time.perf_counter() - t0)
            cpus.append(time.process_time() - c0)
        wall = min(walls)
        cpu = min(cpus)
        steps = res.t_end / settings.time_step
        print(f"  {name:<10s} {mesh.n_faces:5d} triangles: {res.t_end:.0f} s simulated in "
              f"{wall:6.2f} s wall -> {res.t_end / wall:7.1f}x real time, "
              f"{60.0 / wall:6.1f} runs/min/core, {1e6 * wall / steps:5.1f} us/step "
              f"({res.outcome}, max roll {res.max_abs_roll_deg:.1f} deg; best of "
              f"{len(walls)}: {', '.join(f'{w:.2f}' for w in walls)} s)")
        print(f"  {'':<10s} {'':5s}            CPU time of the run (the core's own work, "
              f"robust to other processes on the machine): {cpu:6.2f} s -> "
              f"{res.t_end / cpu:7.1f}x real time, {1e6 * cpu / steps:5.1f} us/step")


if __name__ == "__main__":
    main()
