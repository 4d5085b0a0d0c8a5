#!/usr/bin/env python
"""Issue 8, validation study 4: HSVA Ship A (seed 000, Chang & Blume), limiting KG/GM per draft.

Runs (``--run``) or reads the Res.14-style sweep of the one case file
``validation/cases/hsva_ship_a.yaml`` (the whole programme: six ``variants``, Versions A and E
at the intact drafts 5.9 / 6.2 / 6.4 m) with the preset ``validation/cases/hsva_res14.yaml``
(JONSWAP gamma 3.3, Hs 3 / 4 / 5 m with Tp = 4 sqrt(Hs) -- the seed's Hs 4 m, Tp 8 s, where
the limits and trends are read, and 3 and 5 m for each KG's critical Hs --, 1800 s, 10
realisations per cell) -- one command, one output directory
``validation/out/hsva_ship_a/programme/`` -- and writes

* ``validation/out/hsva_ship_a.json`` — per variant: draft, deck, the boundary rows (logistic
  and MSC.141 readings: kg_limit_m, its interval, gm_limit_intact_m, gm_limit_damaged_m,
  status), the cells, run counts and wall times, and the trend checks;
* ``validation/out/hsva_ship_a.md`` — the section ``## HSVA Ship A (seed 000, Chang & Blume)``;
* ``docs/figures/hsva_ship_a_gm_limit.png`` — p(capsize) against intact GM per variant, and
  the limiting GM against the draft (Hs 4 m);
* ``docs/figures/hsva_ship_a_hs_crit.png`` — ``shipstab plot``'s critical Hs and s_dyn against
  the static s per variant (``hs_crit.parquet``).

Variants (key: the case's variant): ``t59`` A-T5.9, ``t62`` A-T6.2, ``t64`` A-T6.4 (Version A
deck) and ``t59_e`` E-T5.9, ``t62_e`` E-T6.2, ``t64_e`` E-T6.4 (Version E: transverse deck
bulkheads at frames 40 and 137). t59, t62, t64 and t62_e are the former case files
``hsva_ship_a_t59/_t62/_t64/_t62_e.yaml`` exactly, with the same seeds, so their runs are
those of the former per-file sweeps (tests/test_case_variants.py, tests/test_sweep_variants.py).

    .venv/bin/python validation/hsva_ship_a.py            # read the sweep, write the report
    .venv/bin/python validation/hsva_ship_a.py --run -j 1 # run what is missing first
    .venv/bin/python validation/hsva_ship_a.py --run --variants t62 t62_e   # some now

The sweep is ``shipstab sweep validation/cases/hsva_ship_a.yaml --preset
validation/cases/hsva_res14.yaml -j J -o DIR [--variant V ...]`` (``--resume`` when DIR holds
part of it: a later run adds the other variants). Expect ~5-20 s of one core per 1800-s run
and ~3-5 min per new draft for the Capytaine database (cached).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
CASES = ROOT / "validation" / "cases"
PRESET = CASES / "hsva_res14.yaml"
OUT = ROOT / "validation" / "out"
FIG = ROOT / "docs" / "figures" / "hsva_ship_a_gm_limit.png"
FIG_CRIT = ROOT / "docs" / "figures" / "hsva_ship_a_hs_crit.png"
#: The reading of the finished sweeps (markdown bullets under "Trends"), written after looking
#: at them; the numbers in the table and the trend lines above it are computed.
NOTES: list[str] = [
    "",
    "Reading of the programme run of 2026-12-22 (the model of 2026-12-20's run; since then only "
    "round-off-level changes of the kernel — the deck friction's own cube root, the hull "
    "pressure's summation in passes, radiation fits of up to 20 states per pair, which changes "
    "no HSVA fit — and A-T6.4's KG grid moved to 7.75-9.0 m; one sweep of 1080 runs, 20 min on "
    "2 cores, 38 min of CPU against 127 min on 2026-12-20). Limits at the seed's Hs 4 m, Tp 8 s:",
    "",
    "- **Against 2026-12-20's run: the same within sampling.** Of the 90 cells both runs have "
    "(A-T6.4's grid moved), 85 give the same capsize count and 5 differ by one run in 10 "
    "(two-sided Fisher exact p = 1.00 each); 362 capsizes in those 900 runs against 363. The "
    "limits: A-T5.9 6.24 → 6.21 m, A-T6.2 6.68 → 6.68 m, E-T5.9 4.94 → 4.94 m, E-T6.2 4.99 → "
    "4.99 m, E-T6.4 4.76 → 4.83 m of intact GM. A-T6.4 on its new grid gives exactly the "
    "supplementary sweep of 2026-12-21 over the same KGs (same seas): 88 capsizes in 180 runs, "
    "KG 8.06 [7.89, 8.20] m.",
    "- **Version A, draft trend: seen over all three drafts, in the programme itself.** "
    "Limiting intact GM 6.21 [6.05, 6.35] m at 5.9 m, 6.68 [6.65, 6.86] m at 6.2 m and "
    "7.02 [6.88, 7.19] m at 6.4 m, each pair's intervals apart (MSC.141 reading: last pass GM "
    "6.79 / 6.93 / 7.33 m). Issue 15's shallow-water sweeps (heading lines at 0.2, Ikeda with "
    "Cm 0.98): 6.21 m and 6.68 m at 5.9 and 6.2 m; quasi-static 5.83 m and 6.70 m.",
    "- **Deck bulkheads (Version E): seen, and resolved, at all three drafts.** Limiting GM "
    "4.94 [4.74, 5.15] / 4.99 [4.86, 5.13] / 4.83 [4.28, 5.38] m at 5.9 / 6.2 / 6.4 m against "
    "Version A's 6.21 / 6.68 / 7.02 m (−1.3, −1.7 and −2.2 m). With the deck split the draft no "
    "longer matters (the three overlap): the middle deck space alone takes water, and the "
    "capsizes are fast (median 269-357 s against 429-817 s for A). Issue 15's Version E at "
    "6.2 m: 5.01 m; quasi-static 4.93 m.",
    "- **Hs: the limits fall with the sea as they should** (logistic KG limit at Hs 3 / 4 / 5 m): "
    "A-T5.9 ≥ 10.25 (all survive) / 9.83 / 9.37 m, A-T6.2 ≥ 8.75 / 8.75 / 8.50 m, A-T6.4 ≥ 9.00 "
    "/ 8.06 / 7.85 m, E-T5.9 11.60 / 11.10 / 10.80 m, E-T6.2 10.93 / 10.45 / 10.21 m, E-T6.4 "
    "11.09 / 10.25 / 9.94 m.",
    "- **Level: still far above any real ferry.** Intact GMs of 5-7 m are not a loading a ship "
    "can have; the seed's conclusion 2 ('unreasonably large metacentric height is required for "
    "the ship in its original state') points the same way but its values are lost. The deck "
    "water's physics (quasi-static → shallow water) moved the limits by less than 0.4 m of GM: "
    "it was not what made them implausible. Remaining candidates: full-breadth symmetric rooms, "
    "the assumed hull and bilge keels, the 30-min criterion at Hs 4 m on a 144-m ship.",
    "- **s_dyn against the static s** (table above): where the ship is far from its limit both "
    "are ≈ 1 (F(4 m) = 0.990: any Hs_crit ≥ 4 m gives s_dyn ≥ 0.99). Near and past the limit "
    "they part both ways. Version E at 5.9 and 6.2 m at its highest KGs keeps a static s of "
    "0.87-0.94 where the time domain gives Hs_crit ≤ 2.6 m (E-T6.2 KG 11.25 m: s_dyn 0 [0, "
    "0.965] against static 0.868; E-T5.9 KG 12.0 m: 0.64 [0, 0.96] against 0.925) — the static "
    "curve credits the deck spaces it keeps dry —, while at 6.4 m, in both versions, the static "
    "s is below s_dyn: Version E at KG 10.5-11.5 m 0.90 / 0.74 / 0.62 against 0.984 / 0.973 / "
    "0.898, Version A at KG 8.5-9.0 m 0.97 / 0.95 / 0.92 against 0.986-0.990 — the small "
    "residual freeboard penalised more than the motions bear out. The s_dyn intervals past the "
    "limit are wide (a KG that capsizes at Hs 3 m has Hs_crit below the grid): an Hs grid down "
    "to 1-2 m would narrow them. E-T5.9 at KG 12.5 m capsized 10 / 10 / 9 of 10 at Hs 3 / 4 / "
    "5 m (2026-12-20: 30 of 30), so its Hs fit finds no trend.",
    "",
    "Not run (budget): Tp 12 s, damage D11+12, Version F, 50-min runs. Every variant uses the "
    "same model, preset and sea realisations; no input was tuned to a result.",
]
SHIPSTAB = ROOT / ".venv" / "bin" / "shipstab"

PROGRAMME = CASES / "hsva_ship_a.yaml"
SWEEP_DIR = OUT / "hsva_ship_a" / "programme"

#: key -> (the programme case's variant, intact draft m, deck version, label)
VARIANTS: dict[str, tuple[str, float, str, str]] = {
    "t59": ("A-T5.9", 5.9, "A", "Version A, T 5.9 m"),
    "t62": ("A-T6.2", 6.2, "A", "Version A, T 6.2 m"),
    "t64": ("A-T6.4", 6.4, "A", "Version A, T 6.4 m"),
    "t59_e": ("E-T5.9", 5.9, "E", "Version E, T 5.9 m"),
    "t62_e": ("E-T6.2", 6.2, "E", "Version E, T 6.2 m"),
    "t64_e": ("E-T6.4", 6.4, "E", "Version E, T 6.4 m"),
}
DECK_NAMES = {"A": "A (open deck)", "E": "E (transverse deck bulkheads)"}


def run_sweep(keys: list[str], jobs: int, force: bool) -> None:
    """One sweep of the programme case for the variants ``keys`` (all six by default)."""
    cmd = [str(SHIPSTAB), "sweep", str(PROGRAMME), "--preset", str(PRESET),
           "-j", str(jobs), "-o", str(SWEEP_DIR), "--quiet"]
    if set(keys) != set(VARIANTS):
        for k in keys:
            cmd += ["--variant", VARIANTS[k][0]]
    if force:
        cmd.append("--force")
    elif (SWEEP_DIR / "sweep.json").exists():
        cmd.append("--resume")  # finished variants' runs are kept, only the missing run
    env = dict(os.environ, OMP_NUM_THREADS="1", MKL_NUM_THREADS="1", OPENBLAS_NUM_THREADS="1")
    print(" ".join(cmd), flush=True)
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True, env=env)
    print(f"done in {time.perf_counter() - t0:.0f} s", flush=True)


def clean(v):
    """JSON-safe copy: NaN -> null, ±inf -> "inf"/"-inf", numpy scalars -> Python."""
    if isinstance(v, dict):
        return {str(k): clean(x) for k, x in v.items()}
    if isinstance(v, list | tuple):
        return [clean(x) for x in v]
    if isinstance(v, np.generic):
        v = v.item()
    if isinstance(v, float):
        if math.isnan(v):
            return None
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
    return v


def _tables() -> dict[str, pd.DataFrame] | None:
    d = SWEEP_DIR
    if not (d / "boundary.parquet").exists():
        return None
    out = {t: pd.read_parquet(d / f"{t}.parquet") for t in ("runs", "cells", "boundary")}
    crit = d / "hs_crit.parquet"
    out["hs_crit"] = pd.read_parquet(crit) if crit.exists() else pd.DataFrame()
    return out


def read_variant(variant: str, tables: dict[str, pd.DataFrame] | None) -> dict | None:
    name, draft, deck, label = VARIANTS[variant]
    if tables is None:
        return None

    def mine(t: pd.DataFrame) -> pd.DataFrame:
        return t[t["variant"] == name] if "variant" in t and len(t) else t.iloc[0:0]

    runs, cells, bnd = mine(tables["runs"]), mine(tables["cells"]), mine(tables["boundary"])
    if not len(runs):
        return None
    crit = mine(tables["hs_crit"])
    # hydrostatic GM (intact, damaged) per grid KG, from the runs table
    gm = runs.groupby("kg_m")[["gm_intact_m", "gm_damaged_m"]].first().reset_index()
    caps = runs[runs["outcome"] == "capsize"]
    return {
        "variant": variant, "case_variant": name,
        "case": f"validation/cases/hsva_ship_a.yaml (variant {name})", "draft_m": draft,
        "deck": deck, "label": label,
        "n_runs": int(len(runs)), "n_capsize": int(len(caps)),
        "n_runs_hs4": int(np.isclose(runs["tp_s"], 8.0).sum()),
        "n_capsize_hs4": int(np.isclose(caps["tp_s"], 8.0).sum()),
        "n_diverged": int((runs["outcome"] == "diverged").sum()),
        "wall_s_sum": float(runs["wall_s"].sum()),
        "wall_s_per_run_mean": float(runs["wall_s"].mean()),
        "capsize_modes": {str(k): int(v) for k, v in caps["capsize_mode"].value_counts().items()},
        "median_time_to_capsize_s": float(caps["time_to_capsize_s"].median())
        if len(caps) else math.nan,
        "grid": gm.to_dict("records"),
        "cells": cells.to_dict("records"),
        "boundary": bnd.to_dict("records"),
        "hs_crit": crit.to_dict("records"),
    }


def limit(v: dict, method: str, tp: float = 8.0) -> dict:
    rows = [r for r in v["boundary"] if r["method"] == method and abs(r["tp_s"] - tp) < 1e-9]
    return rows[0] if rows else {}


def fmt(x, nd: int = 2) -> str:
    if x is None:
        return "–"
    x = float(x)
    if math.isnan(x):
        return "–"
    if math.isinf(x):
        return "+∞" if x > 0 else "−∞"
    return f"{x:.{nd}f}"


def _val(r: dict, key: str) -> float:
    v = r.get(key)
    return math.nan if v is None else float(v)


def gm_interval(v: dict, method: str) -> tuple[float, float, float]:
    """(point, low, high) of the limiting intact GM (m) of a variant for one reading.

    Intact GM = KMT − KG with KMT fixed by the draft, so a KG interval maps onto GM reversed.
    logistic: the 95 % profile interval; msc141: between the first failing and the last
    passing grid KG (none-pass: above the GM of the lowest KG; all-pass: below the highest).
    """
    km = float(np.mean([g["gm_intact_m"] + g["kg_m"] for g in v["grid"]]))
    r = limit(v, method)
    if not r:
        return math.nan, math.nan, math.nan
    k, kl, kh = (_val(r, q) for q in ("kg_limit_m", "kg_limit_low_m", "kg_limit_high_m"))
    status = r.get("status", "")
    if method == "msc141":
        if status == "ok":
            return km - k, km - kh, km - kl
        if status == "none-pass":
            return math.nan, km - kh, math.inf  # every tested GM fails
        if status == "all-pass":
            return math.nan, -math.inf, km - kl
        return math.nan, math.nan, math.nan
    return km - k, km - kh, km - kl


def _order(lo_hi_a: tuple[float, float, float], lo_hi_b: tuple[float, float, float]) -> str:
    """'resolved' if interval a lies wholly below b, 'point' if only the points are in order,
    'reversed' / 'overlap' otherwise (a, b: (point, low, high))."""
    pa, la, ha = lo_hi_a
    pb, lb, hb = lo_hi_b
    if math.isfinite(ha) and math.isfinite(lb) and ha < lb:
        return "resolved"
    if math.isfinite(hb) and math.isfinite(la) and hb < la:
        return "reversed (resolved)"
    if math.isfinite(pa) and math.isfinite(pb):
        return "point" if pa < pb else "reversed (not resolved)"
    return "overlap"


def trends(res: dict[str, dict]) -> dict:
    """The seed's two trends, on the logistic and the MSC.141 readings, with their intervals.

    Draft: for each pair of consecutive drafts, is the limiting GM of the smaller draft lower?
    ``resolved`` (the intervals do not overlap), ``point`` (only the estimates are in order),
    ``reversed …`` or ``overlap`` (nothing to compare). Deck bulkheads: the same between
    Version A and Version E at 6.2 m (E lower = less GM needed).
    """
    out: dict = {}
    a = [res[k] for k in ("t59", "t62", "t64") if k in res]
    e = [res[k] for k in ("t59_e", "t62_e", "t64_e") if k in res]
    for method in ("logistic", "msc141"):
        iv = {v["variant"]: gm_interval(v, method) for v in res.values()}
        out[f"gm_limit_intact_{method}"] = {k: list(x) for k, x in iv.items()}
        out[f"gm_limit_damaged_{method}"] = {
            v["variant"]: _val(limit(v, method), "gm_limit_damaged_m") for v in res.values()}
        out[f"draft_pairs_{method}"] = [
            [u["variant"], w["variant"], _order(iv[u["variant"]], iv[w["variant"]])]
            for s in (a, e) for u, w in zip(s, s[1:], strict=False)]
        if "t62" in res and "t62_e" in res:
            out[f"deck_bulkheads_{method}"] = _order(iv["t62_e"], iv["t62"])
        for t in ("t59", "t64"):
            if t in res and f"{t}_e" in res:
                out[f"deck_bulkheads_{t}_{method}"] = _order(iv[f"{t}_e"], iv[t])
    return out


def figure(res: dict[str, dict], path: Path) -> None:
    fig, ax = plt.subplots(1, 2, figsize=(11.0, 4.4), dpi=120)
    colors = {"t59": "tab:green", "t62": "tab:blue", "t64": "tab:red", "t59_e": "tab:olive",
              "t62_e": "tab:purple", "t64_e": "tab:brown"}
    for k, v in res.items():
        c = pd.DataFrame(v["cells"])
        c = c[np.isclose(c["tp_s"], 8.0)].sort_values("gm_intact_m")
        err = np.vstack([c["p_capsize"] - c["p_low"], c["p_high"] - c["p_capsize"]])
        ls = "--" if v["deck"] == "E" else "-"
        ax[0].errorbar(c["gm_intact_m"], c["p_capsize"], yerr=err, fmt="o" + ls, ms=4,
                       capsize=2, lw=1.0, color=colors.get(k), label=v["label"])
        g, glo, ghi = gm_interval(v, "logistic")
        if all(math.isfinite(q) for q in (g, glo, ghi)):  # the p = 0.5 GM, if resolved
            ax[0].axvline(g, color=colors.get(k), lw=0.6, ls=":")
    ax[0].set_xlabel("intact GM (m)")
    ax[0].set_ylabel("p(capsize), 95 % Wilson interval")
    ax[0].set_title("Hs 4 m, Tp 8 s, 10 × 1800 s per cell")
    ax[0].set_ylim(-0.03, 1.03)
    ax[0].legend(fontsize=8)
    # right: limiting intact GM against draft. Filled marker + bar: logistic p = 0.5 with its
    # 95 % interval; hollow marker: the logistic interval is unbounded (no KG trend resolved).
    # Grey band: the MSC.141 reading, GM between the first failing and the last passing KG
    # (an arrow: every tested GM failed, the limit lies above).
    ymax = 0.0
    for deck, mk, dx in (("A", "o", 0.0), ("E", "s", 0.012)):
        vs = sorted((v for v in res.values() if v["deck"] == deck), key=lambda v: v["draft_m"])
        for v in vs:
            x = v["draft_m"] + dx
            p, lo, hi = gm_interval(v, "logistic")
            col = colors.get(v["variant"])
            bounded = math.isfinite(lo) and math.isfinite(hi)
            if math.isfinite(p):
                ax[1].errorbar([x], [p], yerr=[[p - lo], [hi - p]] if bounded else None,
                               fmt=mk, color=col, capsize=3, ms=7,
                               mfc=col if bounded else "none",
                               label=f"{v['label']}" + ("" if bounded else " (interval open)"))
                ymax = max(ymax, p)
            mp, mlo, mhi = gm_interval(v, "msc141")
            if math.isfinite(mlo) and math.isfinite(mhi):
                ax[1].plot([x - 0.006] * 2, [mlo, mhi], "-", color="0.5", lw=5, alpha=0.45)
                ymax = max(ymax, mhi)
            elif math.isfinite(mlo):  # none pass: the limit is above the lowest KG's GM
                ax[1].annotate("", xy=(x - 0.006, mlo + 0.6), xytext=(x - 0.006, mlo),
                               arrowprops={"arrowstyle": "->", "color": "0.4", "lw": 1.5})
                ymax = max(ymax, mlo + 0.6)
            elif math.isfinite(mhi):  # all pass: the limit is below the highest KG's GM
                ax[1].annotate("", xy=(x - 0.006, mhi - 0.6), xytext=(x - 0.006, mhi),
                               arrowprops={"arrowstyle": "->", "color": "0.4", "lw": 1.5})
    a_pts = sorted((v["draft_m"], gm_interval(v, "logistic")[0]) for v in res.values()
                   if v["deck"] == "A")
    if len(a_pts) >= 2:
        ax[1].plot(*zip(*a_pts, strict=True), "-", color="0.6", lw=0.8, zorder=0)
    ax[1].set_ylim(top=ymax + 0.4)
    ax[1].set_xlim(5.8, 6.5)
    ax[1].set_xlabel("intact draft (m)")
    ax[1].set_ylabel("limiting intact GM (m)")
    ax[1].set_title("logistic p = 0.5 [95 %]; grey: MSC.141 (fail … pass)", fontsize=10)
    ax[1].legend(fontsize=8)
    ax[1].grid(alpha=0.3)
    fig.suptitle("HSVA Ship A (seed 000), damage D9+10, JONSWAP γ 3.3, Hs 4 m, Tp 8 s")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path)
    plt.close(fig)


ASSUMPTIONS = [
    "Hull: parametric ro-ro family (no lines plan in the seed): Lpp 144 m, B 29 m, design "
    "draught 6.05 m, Cb 0.58, Cm 0.97, 30 % parallel midbody, 25° stem rake, no flare, closed "
    "at 16 m (the top of the seed's opening); 15496 t and KMT 15.43 m at 6.2 m. The seed gives "
    "no displacement, Cb, KG or GM: the KG grids are placed by pilots, not by the seed.",
    "Damage D9+10: two full-breadth rooms of 9.0 m (12 frames of 0.75 m) at 63-72-81 m over a "
    "1.5 m double bottom (not flooded), up to the vehicle deck, permeability 0.95; Res.14 "
    "opening on the port side centred on their bulkhead at midship (72 m). Damaged drafts "
    "6.93 / 7.30 / 7.54 m (residual freeboard 1.2 / 0.8 / 0.56 m). Symmetric rooms: the damaged "
    "ship floats upright (the seed reports ≤ 4° to port) and starts with 1° toward the damage.",
    "Vehicle deck 8.10-16 m, 1-138 m, permeability 0.95, one space (Version A; the centre trunk "
    "is not modelled: with a quasi-static flat floodwater surface it would only remove volume). "
    "Version E: transverse deck bulkheads at frames 40 and 137 = 30.0 m and 102.75 m (frame 0 at "
    "the AP, 0.75 m spacing from the seed's '1.5 m between frames 122 and 124'); the opening "
    "cuts only the middle space (72.75 m long).",
    "Radii of gyration: roll 0.37 B = 10.7 m, pitch/yaw 0.25 Lpp; roll damping by Ikeda's method "
    "with bilge keels 40 m × 0.45 m (size assumed; B/T 4.7 is outside Ikeda's validated range, "
    "the tool warns); equivalent to about 2.5 / 5 / 10 % of critical at 5 / 10 / 20° roll.",
    "Seaway: JONSWAP γ 3.3, Hs 4 m, Tp 8 s, beam seas with the damage to windward, 120 "
    "components, 1800 s per run (the seed simulated 50 min; MSC.141 tests are 30 min), 10 "
    "realisations per KG; all variants share the case name, hence the same 10 seas per cell.",
    "Same model for every variant; nothing was adjusted to any seed number (the seed's Tables "
    "1-3 with the limiting GM values did not survive the OCR, so there is no number to compare "
    "with, only the two stated trends).",
]


_VERDICT = {"resolved": "lower, intervals apart: seen",
            "point": "lower in the estimates, intervals overlap: seen, not resolved",
            "reversed (resolved)": "higher, intervals apart: NOT seen",
            "reversed (not resolved)": "higher in the estimates, intervals overlap: not seen",
            "overlap": "no finite estimate on one side: not resolved"}


def _iv_text(x) -> str:
    p, lo, hi = x
    return f"{fmt(p)} [{fmt(lo)}, {fmt(hi)}]"


def _trend_lines(res: dict[str, dict], tr: dict) -> list[str]:
    L = []
    for method, name in (("logistic", "logistic p = 0.5 [95 %]"),
                         ("msc141", "MSC.141 reading [first fail, last pass]")):
        iv = tr.get(f"gm_limit_intact_{method}", {})
        order = [k for k in VARIANTS if k in iv]
        seq = "; ".join(f"{k}: {_iv_text(iv[k])}" for k in order)
        L.append(f"- Limiting intact GM (m), {name}: {seq}.")
        for u, w, o in tr.get(f"draft_pairs_{method}", []):
            L.append(f"  - Version {res[u]['deck']}, draft {res[u]['draft_m']:.1f} m against "
                     f"{res[w]['draft_m']:.1f} m: the smaller draft's limiting GM is "
                     f"{_VERDICT[o]}.")
        if f"deck_bulkheads_{method}" in tr:
            L.append(f"  - Version E against A at 6.2 m: E's limiting GM is "
                     f"{_VERDICT[tr[f'deck_bulkheads_{method}']]}.")
    return L


def markdown(res: dict[str, dict], tr: dict, notes: list[str] | None = None) -> str:
    L = ["## HSVA Ship A (seed 000, Chang & Blume)", ""]
    L += ["Parametric model of HSVA Ship A (Lpp 144 m, B 29 m, design draught 6.05 m, vehicle "
          "deck 8.10 m), midship damage D9+10 on the port side with the Res.14 opening (7.32 m, "
          "B/5 = 5.8 m, to 16 m above base), beam seas, damage facing, JONSWAP γ 3.3 at "
          "Hs 3, 4 and 5 m with Tp = 4√Hs (at the seed's Hs 4 m exactly its Tp 8 s: the "
          "limits and trends below are read there; 3 and 5 m give each KG its critical Hs), "
          "10 realisations of 1800 s per cell (one case file, "
          "`validation/cases/hsva_ship_a.yaml`, with a variant per deck version and draft; "
          "preset `validation/cases/hsva_res14.yaml`, script `validation/hsva_ship_a.py`; "
          "tables in `validation/out/hsva_ship_a/programme/`, a `variant` column in each).", ""]
    L += ["![limiting GM](figures/hsva_ship_a_gm_limit.png)", ""]
    L += ["| variant | deck | draft (m) | KG grid (m) | logistic KG limit (m) [95 %] | GM intact "
          "(m) | GM damaged (m) | status | MSC.141 KG pass / fail (m) | GM intact pass (m) | "
          "GM damaged pass (m) | runs at Hs 4 m (capsize) |",
          "|---|---|---:|---|---|---:|---:|---|---|---:|---:|---:|"]
    for k, v in res.items():
        lg, ms = limit(v, "logistic"), limit(v, "msc141")
        kgs = [g["kg_m"] for g in v["grid"]]
        grid = f"{min(kgs):.2f}–{max(kgs):.2f} ({len(kgs)})"
        L.append(
            f"| {k} | {v['deck']} | {v['draft_m']:.1f} | {grid} | {fmt(lg.get('kg_limit_m'))} "
            f"[{fmt(lg.get('kg_limit_low_m'))}, {fmt(lg.get('kg_limit_high_m'))}] | "
            f"{fmt(lg.get('gm_limit_intact_m'))} | {fmt(lg.get('gm_limit_damaged_m'))} | "
            f"{lg.get('status', '–')} | {fmt(ms.get('kg_limit_low_m'))} / "
            f"{fmt(ms.get('kg_limit_high_m'))} | {fmt(ms.get('gm_limit_intact_m'))} | "
            f"{fmt(ms.get('gm_limit_damaged_m'))} | {v['n_runs_hs4']} ({v['n_capsize_hs4']}) |")
    L += ["", "Cells, KG (intact GM) m: capsizes / runs, at Hs 3 / 4 / 5 m:", ""]
    for k, v in res.items():
        c = pd.DataFrame(v["cells"]).sort_values(["hs_m", "kg_m"])
        per_hs = []
        for hs, g in c.groupby("hs_m"):
            cells = ", ".join(f"{r.kg_m:.2f} ({r.gm_intact_m:.2f}): {r.n_capsize}/{r.n_runs}"
                              for r in g.itertuples())
            per_hs.append(f"Hs {hs:g} m — {cells}")
        L.append(f"- **{k}**: {'; '.join(per_hs)}. Median time to capsize "
                 f"{fmt(v['median_time_to_capsize_s'], 0)} s; capsize modes {v['capsize_modes']}; "
                 f"{v['n_runs']} runs, {v['wall_s_sum'] / 60:.1f} min of one core.")
    L += ["", "### Critical Hs and the time-domain survival factor (issue 19)", "",
          "Per variant and KG: the Hs at p(capsize) = 0.5 of a logistic fit in Hs over the "
          "KG's 30 runs (Hs 3/4/5 m) with its 95 % profile interval, s_dyn = F(Hs_crit) with "
          "F(Hs) = exp(−exp(0.16 − 1.2 Hs)) the distribution of Hs at collisions "
          "(docs/s_factor.md: the form as it is commonly quoted, not yet read off its source), "
          "and the SOLAS 2009 s of the same damage from the damaged GZ curve.", "",
          "![critical Hs and s](figures/hsva_ship_a_hs_crit.png)", "",
          "| variant | KG (m) | GM intact (m) | Hs_crit (m) [95 %] | status | s_dyn [95 %] | "
          "s static |", "|---|---:|---:|---|---|---|---:|"]
    for k, v in res.items():
        for r in sorted(v["hs_crit"], key=lambda r: r["kg_m"]):
            L.append(f"| {k} | {r['kg_m']:.2f} | {fmt(r['gm_intact_m'])} | "
                     f"{fmt(r['hs_crit_m'])} [{fmt(r['hs_crit_low_m'])}, "
                     f"{fmt(r['hs_crit_high_m'])}] | {r['status']} | {fmt(r['s_dyn'], 3)} "
                     f"[{fmt(r['s_dyn_low'], 3)}, {fmt(r['s_dyn_high'], 3)}] | "
                     f"{fmt(r['s_static'], 3)} |")
    L += ["", "### Trends (seed: smaller draft needs much less GM; transverse deck bulkheads "
          "need less GM)", ""]
    L += _trend_lines(res, tr)
    L += list(notes or [])
    L += ["", "### Assumptions", ""]
    L += [f"- {x}" for x in ASSUMPTIONS]
    L += [""]
    return "\n".join(L)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--run", action="store_true", help="run the sweeps that are missing")
    ap.add_argument("--force", action="store_true", help="with --run: redo finished sweeps")
    ap.add_argument("-j", "--jobs", type=int, default=1, help="sweep worker processes")
    ap.add_argument("--variants", nargs="+", choices=list(VARIANTS), default=list(VARIANTS))
    a = ap.parse_args()
    if a.run:
        run_sweep(a.variants, a.jobs, a.force)
    tables = _tables()
    res = {k: v for k in a.variants if (v := read_variant(k, tables)) is not None}
    if not res:
        sys.exit(f"no finished sweep in {SWEEP_DIR} (run with --run)")
    tr = trends(res)
    OUT.mkdir(parents=True, exist_ok=True)
    notes = NOTES
    doc = {"study": "HSVA Ship A (seed 000, Chang & Blume)",
           "preset": str(PRESET.relative_to(ROOT)), "variants": res, "trends": tr,
           "assumptions": ASSUMPTIONS, "notes": notes}
    (OUT / "hsva_ship_a.json").write_text(json.dumps(clean(doc), indent=1, allow_nan=False)
                                          + "\n")
    figure(res, FIG)
    subprocess.run([str(SHIPSTAB), "plot", str(SWEEP_DIR)], check=True, capture_output=True)
    shutil.copyfile(SWEEP_DIR / "hs_crit.png", FIG_CRIT)
    md = markdown(res, tr, notes)
    (OUT / "hsva_ship_a.md").write_text(md)
    print(md)


if __name__ == "__main__":
    main()
