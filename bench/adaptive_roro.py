"""Adaptive sweep against the full grid on the Ro-Ro example (issue 6, "show it on the Ro-Ro").

The case cases/roro_ntua.yaml on a fine KG grid (5.0-8.0 m every 0.125 m, 25 values) at
Hs 2.5 and 3.5 m (Tp = 4 sqrt(Hs)), 10 realisations per cell of 300 s (a short-duration
variant of the MSC.141 matrix, so that the full grid of 500 runs fits a bench run): the full
grid and ``--adaptive`` are swept into two folders and compared — runs used, the logistic
limiting KG and its 95 % interval, the MSC.141 reading, and whether every adaptive run equals
the full grid's run of the same coordinates — and the fewest runs any plan could need for the
full grid's precision on the same p(KG) curve (:func:`logistic_run_bound`: where capsize is a
coin-flip over a wide KG band, no plan reaches it with a small share of the runs).

Run: ``.venv/bin/python bench/adaptive_roro.py [-j 2] [--out DIR] [--hs "2.5, 3.5"]
[--duration 300] [--kg "5.0, 8.0, 0.125"]`` (about 10-15 min on 2 cores with the defaults).
With ``--duration 1800`` the runs are MSC.141's (30 min, mean heel over 180 s).
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd

from shipstab_cli.results.stats import logistic_run_bound

ROOT = Path(__file__).resolve().parents[1]
PRESET = """description: adaptive demonstration ({duration:g} s, 10 realisations, Hs {hs})
seaway:
  hs: [{hs}]
  tp: 4*sqrt(hs)
simulation:
  duration: {duration:g}
  realisations: 10
  capsize: {{roll: 30, mean_heel: 20, mean_heel_window: {window:g}}}
"""


def _sweep(case: Path, preset: Path, out: Path, jobs: int, adaptive: bool) -> float:
    cmd = [sys.executable, "-m", "shipstab_cli.cli", "sweep", str(case), "--preset", str(preset),
           "-o", str(out), "-j", str(jobs), "--force", "--quiet"]
    if adaptive:
        cmd.append("--adaptive")
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True)
    return time.perf_counter() - t0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("-j", type=int, default=2)
    ap.add_argument("--out", type=Path, default=ROOT / "out" / "adaptive-roro")
    ap.add_argument("--hs", default="2.5, 3.5", help="Hs values, m (comma-separated)")
    ap.add_argument("--duration", type=float, default=300.0, help="run duration, s")
    ap.add_argument("--kg", default="5.0, 8.0, 0.125",
                    help="KG grid 'start, stop, step', m")
    ap.add_argument("--reuse-full", action="store_true",
                    help="keep a finished full-grid sweep in OUT/full (same case and preset)")
    a = ap.parse_args()
    kg0, kg1, dkg = (float(v) for v in a.kg.split(","))
    # MSC.141's 180-s mean-heel window for runs of at least 30 min, 60 s for the short variant
    window = 180.0 if a.duration >= 1800.0 else 60.0
    a.out.mkdir(parents=True, exist_ok=True)
    text = (ROOT / "cases" / "roro_ntua.yaml").read_text()
    start = text.index("  kg: {")
    end = text.index("\n", start)
    case = a.out / "roro_fine_kg.yaml"
    case.write_text(text[:start] + f"  kg: {{start: {kg0:g}, stop: {kg1:g}, step: {dkg:g}}}"
                    + text[end:])
    preset = a.out / "adaptive_demo.yaml"
    preset.write_text(PRESET.format(duration=a.duration, hs=a.hs, window=window))
    wall = {}
    for name, adaptive in (("full", False), ("adaptive", True)):
        if name == "full" and a.reuse_full and (a.out / "full" / "runs.parquet").exists():
            wall[name] = float("nan")
            continue
        wall[name] = _sweep(case, preset, a.out / name, a.j, adaptive)
    runs = {n: pd.read_parquet(a.out / n / "runs.parquet") for n in wall}
    bnd = {n: pd.read_parquet(a.out / n / "boundary.parquet") for n in wall}
    print(f"runs: full {len(runs['full'])}, adaptive {len(runs['adaptive'])} "
          f"({len(runs['adaptive']) / len(runs['full']):.0%}); wall full {wall['full']:.0f} s, "
          f"adaptive {wall['adaptive']:.0f} s ({a.j} jobs)")
    for hs in sorted(runs["full"]["hs_m"].unique()):
        for n in wall:
            b = bnd[n][bnd[n]["hs_m"] == hs].set_index("method")
            lg, ms = b.loc["logistic"], b.loc["msc141"]
            nr = int((runs[n]["hs_m"] == hs).sum())
            print(f"  Hs {hs:.1f} m {n:8s}: {nr:3d} runs; logistic KG {lg.kg_limit_m:.3f} m "
                  f"[{lg.kg_limit_low_m:.3f}, {lg.kg_limit_high_m:.3f}] (width "
                  f"{lg.kg_limit_high_m - lg.kg_limit_low_m:.3f} m, {lg.status}); "
                  f"MSC.141 KG {ms.kg_limit_m:.3f} m")
        full = runs["full"][runs["full"]["hs_m"] == hs]
        bound = logistic_run_bound(full["kg_m"], full["outcome"] == "capsize")
        print(f"  Hs {hs:.1f} m: the fewest runs any plan needs for the full grid's precision "
              f"(Fisher bound, logistic_run_bound): {bound:.0f} ({bound / len(full):.0%} of "
              f"the full grid)")
    key = ["kg_m", "hs_m", "tp_s", "realisation"]
    m = runs["adaptive"].merge(runs["full"], on=key, suffixes=("", "_full"))
    roll, roll_full = m["max_abs_roll_deg"], m["max_abs_roll_deg_full"]  # NaN: static capsize
    same = bool((m["outcome"] == m["outcome_full"]).all()
                and ((roll == roll_full) | (roll.isna() & roll_full.isna())).all())
    extra = int((runs["adaptive"]["realisation"] >= 10).sum())
    print(f"every adaptive run of a grid realisation equals the full grid's run: {same} "
          f"({len(m)} matched; {extra} runs of further seas near the limit)")


if __name__ == "__main__":
    main()
