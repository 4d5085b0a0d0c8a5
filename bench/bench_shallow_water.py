"""Benchmark: the shallow-water floodwater solver alone, in ns per water cell and sub-step.

A box deck of the Ro-Ro's vehicle-deck plan (96 m × 17.2 m, the default 10 cells across:
56 × 10 cells of 1.72 m), 0.2–0.5 m of water with a dry strip along one side, under a roll
of ±8.6° at a 12-s period and a small yaw acceleration; ``--steps`` ship steps of 0.2 s, each
advanced in its CFL sub-steps (:func:`shipstab_cli.flooding.shallow_water.advance`, the
scheme the time loop runs). ``--cells`` sets the cells across (the grid question of the
README's "What users run": a finer deck costs ~(cells across)³ per simulated second, the cells
squared times the sub-steps). Prints the best of ``--repeat`` and a hash of the final state
(the same hash before and after a refactor proves it bit-identical). ``make bench``.

    .venv/bin/python bench/bench_shallow_water.py [--cells 10] [--steps 1500] [--repeat 5]
"""

from __future__ import annotations

import argparse
import hashlib
import math
import time

import numpy as np

from shipstab_cli.flooding import shallow_water as sw
from shipstab_cli.flooding.deck_grid import deck_grid
from shipstab_cli.geometry.boxes import box_mesh

G = 9.81
STEP = 0.2  # s, the Ro-Ro example's ship step


def run(grid, n_steps: int, work: np.ndarray) -> tuple[int, np.ndarray, np.ndarray, np.ndarray]:
    """(sub-steps, h, hu, hv) after n_steps ship steps from the same start."""
    wet = grid.act > 0
    h = np.where(wet, 0.35 + 0.15 * np.cos(math.pi * grid.cx / 96.0) + 0.1 * grid.cy / 8.6, 0.0)
    h = np.where(grid.cy > 6.0, 0.0, h)
    hu, hv = np.zeros_like(h), np.zeros_like(h)
    amat = np.zeros((3, 3))
    amat[0, 1], amat[1, 0] = 0.01, -0.01  # a yaw acceleration of 0.01 rad/s²
    n_sub = 0
    for i in range(n_steps):
        a = 0.15 * math.sin(2.0 * math.pi * i * STEP / 12.0)
        g0 = np.array([0.0, -G * math.sin(a), -G * math.cos(a)])
        n_sub += sw.advance(grid.nx, grid.ny, grid.dx, grid.dy, grid.act, grid.bed, grid.cx,
                            grid.cy, h, hu, hv, g0, amat, 0.02, sw.DEFAULT_MANNING, STEP, work)
    return n_sub, h, hu, hv


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cells", type=int, default=10, help="cells across the 17.2 m deck")
    ap.add_argument("--steps", type=int, default=1500, help="ship steps of 0.2 s")
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()
    grid = deck_grid(box_mesh((0.0, 96.0), (-8.6, 8.6), (0.0, 5.0), 5.0), 17.2 / args.cells)
    n_wet = int((grid.act > 0).sum())
    work = sw.make_work(grid.act.size)
    run(grid, 5, work)  # compile
    best = math.inf
    for _ in range(max(1, args.repeat)):
        t0 = time.perf_counter()
        n_sub, h, hu, hv = run(grid, args.steps, work)
        best = min(best, time.perf_counter() - t0)
    digest = hashlib.sha256(h.tobytes() + hu.tobytes() + hv.tobytes()).hexdigest()[:16]
    print(f"shallow-water deck {grid.nx} x {grid.ny} cells ({n_wet} water cells, "
          f"{grid.dx:.2f} m), {args.steps} steps of {STEP} s: {n_sub} sub-steps "
          f"({n_sub / args.steps:.2f} per step) in {best:.3f} s: "
          f"{best * 1e9 / (n_sub * n_wet):.1f} ns per cell and sub-step, "
          f"{best * 1e3 / (args.steps * STEP):.3f} ms per simulated second "
          f"(best of {args.repeat}); state {digest}")


if __name__ == "__main__":
    main()
