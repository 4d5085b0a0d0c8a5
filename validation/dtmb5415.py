#!/usr/bin/env python
"""Issue 8, validation studies 1 and 2: the DTMB 5415, damaged (seed 002) and intact (seed 004).

Study 1 — damaged 5415 in regular beam waves (seed 002, Table 3; Begovic's 1:51 model tests).
Case ``validation/cases/dtmb5415_damaged.yaml``: two starboard midship compartments open to the
sea, loading of seed 002 Table 1 (T 6.15 m, KG 7.555 m, kxx 6.932 m). Each of the ten model
frequencies ω_m is run **at full scale** with Froude scaling, ω = ω_m/√51, wave steepness
H/λ = 1/50 with the deep-water λ = 2πg/ω², waves from the damaged side (``damage-facing``,
heading 90°), from the damaged equilibrium, for ``--periods`` wave periods after the ramp.
Roll angles are the same at both scales; frequencies are reported at model scale
(ω_m = ω·√51). **Roll amplitude** = half the peak-to-peak roll in each of the last
``--window`` wave periods, averaged over them: an amplitude about the mean heel (the
experiment's "roll response", taken as the same; seed 002 non-dimensionalises it by kA as an
RAO, i.e. an oscillation amplitude). **Steady-state rule** (issue 16): the amplitude is
measured only once the per-period roll range varies by less than ``--steady-tol`` (2 %) over
the window, (max − min)/mean of the per-period half ranges; a run that has not settled after
``--periods`` is run again twice as long, up to ``--max-periods``; the window used (s) and the
remaining variation are reported per frequency (a run still above the tolerance at the cap is
reported as not steady, never dropped). The mean heel over the window and the first-harmonic
amplitude are reported too. Errors are computed − experiment, in degrees; MAE = mean |error|.
The damaged roll natural frequency is taken from a calm-water decay (``--decay-heel`` degrees
added to the damaged equilibrium heel; mean period of the first ``--decay-cycles`` cycles,
from zero crossings of roll − final mean) and from linear hydrostatics,
ω = √(ρ g ∇ GM_d / (I44 + A44(ω))), A44 at ω itself (fixed point), compared with 4.135 rad/s
(model scale).

Study 2 — intact 5415 roll natural period (seed 004, Table 1: 11.5 s at KG 7.51 m, GM 1.95 m).
Case ``validation/cases/dtmb5415_intact.yaml`` (kxx 6.932 m of seed 002: seed 004 gives none):
calm-water roll decay from ``--decay-heel`` degrees with Capytaine radiation, period as above,
and the linear estimate. A sensitivity run with kxx = 0.40 B (a value common for the 5415 but
not in the seeds) is reported separately, never as the result.

Both cases: Capytaine radiation and diffraction (the database is solved on first use and cached),
viscous roll damping by Ikeda's method for the naked hull (the seeds give no bilge keels), the
same for every frequency; time step, ramp and integrator are the case/default settings.
Conventions: SI, full scale unless said; angles in degrees, roll positive starboard down.

Ikeda's roll damping uses the hull's own particulars (issue 16: midship section clipped from
the mesh, Cm 0.814 here; before, Cm 0.98 for every ship); its breakdown (friction, eddy, lift,
wave, bilge keel) at 5°, 10° and 20° of roll at the fitted frequency is reported with the
validated-range warnings. ``--baseline FILE`` sets an earlier run's JSON beside this one (old
vs new per frequency); ``--layouts`` adds the sensitivity of the damaged study to the unknown
compartment geometry (validation/cases/dtmb5415_damaged_*.yaml beside the study's case): the
damaged heel and the MAE per layout, stated as sensitivity, never as a fit.
``--spring-damping Z`` and ``--ikeda-cm C`` re-run the damaged study with the former
heading-line damping or Ikeda Cm, to attribute a change to one fix (not the result);
``--time-step DT`` runs both studies at another ship step (a check of the step, not the result).

Writes ``validation/out/dtmb5415.json``, ``validation/out/dtmb5415.md`` and
``docs/figures/dtmb5415_damaged_roll.png`` (roll amplitude against ω_m, experiment and computed)
and ``docs/figures/dtmb5415_roll_decay.png``.

    OMP_NUM_THREADS=1 .venv/bin/python validation/dtmb5415.py [--periods 60] [--window 20]

About 1 min once both Capytaine databases are cached (about 3–4 min each to solve, 2 cores).
"""

from __future__ import annotations

import argparse
import json
import math
import time
from dataclasses import replace
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
CASE_DAMAGED = ROOT / "validation" / "cases" / "dtmb5415_damaged.yaml"
CASE_INTACT = ROOT / "validation" / "cases" / "dtmb5415_intact.yaml"
SCALE = 51.0
STEEPNESS = 1.0 / 50.0
KG_DAMAGED = 7.555  # m, seed 002 Table 1
KG_INTACT = 7.51  # m, seed 004 Table 1
# seed 002, Table 3 (model scale): ω rad/s, experiment roll (deg), RANS simulation (deg)
TABLE3 = [
    (2.812, 6.704, 6.843), (3.234, 8.283, 8.440), (3.419, 11.186, 11.427),
    (3.717, 13.637, 13.865), (4.086, 15.675, 16.295), (4.269, 16.478, 16.620),
    (4.517, 15.484, 15.580), (4.691, 6.417, 7.250), (5.004, 2.979, 3.909),
    (5.606, 1.99, 2.501),
]
OMEGA_DAMAGED_EXP_MODEL = 4.135  # rad/s, seed 002 (Begovic 2015), damaged roll natural frequency
T_INTACT_REF = 11.5  # s, seed 004 Table 1
MAE_TARGET = 1.5  # deg


_TIME_STEP: float | None = None
"""``--time-step``: the ship's step (s) of both studies instead of their cases' (a check of the
step, not the result; None: the cases' own)."""


def _load(path: Path):
    from shipstab_cli.case import load_case
    from shipstab_cli.geometry.ship import build_ship

    case = load_case(path)
    if _TIME_STEP is not None:
        case = case.model_copy(update={"simulation": case.simulation.model_copy(
            update={"time_step": _TIME_STEP})})
    ship, _ = build_ship(case)
    return case, ship


def roll_amplitude(t: np.ndarray, roll: np.ndarray, period: float, n_window: int) -> dict:
    """Half peak-to-peak roll per wave period over the last ``n_window`` periods (mean, min,
    max), the mean heel and the first-harmonic amplitude over the same window (deg)."""
    t_end = float(t[-1])
    halves = []
    for k in range(n_window):
        m = (t > t_end - (k + 1) * period) & (t <= t_end - k * period)
        halves.append(0.5 * float(np.ptp(roll[m])))
    m = t > t_end - n_window * period
    tw, rw = t[m], roll[m]
    w = 2 * math.pi / period
    c = np.exp(-1j * w * tw)
    first = 2.0 * abs(np.trapezoid((rw - rw.mean()) * c, tw)) / float(tw[-1] - tw[0])
    return {"amplitude_deg": float(np.mean(halves)), "amplitude_min_deg": float(min(halves)),
            "amplitude_max_deg": float(max(halves)), "mean_heel_deg": float(rw.mean()),
            "first_harmonic_deg": float(first)}


def steadiness(t: np.ndarray, roll: np.ndarray, period: float, n_window: int) -> dict:
    """Variation of the per-period roll range over the last ``n_window`` wave periods:
    (max − min) / mean of the half peak-to-peak per period (fraction), and the window
    [start, end] in s."""
    t_end = float(t[-1])
    halves = []
    for k in range(n_window):
        m = (t > t_end - (k + 1) * period) & (t <= t_end - k * period)
        halves.append(0.5 * float(np.ptp(roll[m])))
    h = np.array(halves)
    return {"variation": float((h.max() - h.min()) / h.mean()) if h.mean() > 0 else math.nan,
            "window_start_s": t_end - n_window * period, "window_end_s": t_end}


def steady_run(case, ship, kg: float, prep, height: float, period: float, a):
    """The regular-wave run of the steady-state rule (module docstring): (result, row,
    :func:`steadiness` of the last run, wave periods run after the ramp)."""
    from shipstab_cli.dynamics.simulate import run_case

    periods = a.periods
    while True:
        res, row = run_case(case, ship, kg, regular=(height, period),
                            duration=prep.settings.ramp + periods * period, prepared=prep)
        if row["outcome"] != "survive":
            return res, row, {"variation": math.nan}, periods
        st = steadiness(res.series["t_s"], res.series["roll_deg"], period, a.window)
        if st["variation"] < a.steady_tol or 2 * periods > a.max_periods:
            return res, row, st, periods
        periods *= 2


def ikeda_breakdown(case, ship, kg: float, prep, amplitudes_deg=(5.0, 10.0, 20.0)) -> dict:
    """Ikeda's components (N m s/rad and B̂ = B/(ρ∇B²)√(B/2g)) at the roll frequency the run's
    (b1, b2) were fitted at, for each amplitude; the wave term is Capytaine's B44(ω) there
    (reported, as in the run, where the radiation model supplies it); the validated-range
    warnings as printed."""
    import warnings

    from shipstab_cli.hydrodynamics.ikeda_hull import ikeda_hull_for_ship
    from shipstab_cli.hydrodynamics.roll_damping import ikeda_roll_damping

    rd = case.hydrodynamics.roll_damping
    rep = ikeda_hull_for_ship(ship, kg, overrides=rd.hull, bilge_keel=rd.bilge_keel)
    w = prep.info["roll_damping"]["omega_roll_rad_s"]
    db = prep.database
    b44w = float(np.interp(w, db.omega, db.damping[:, 3, 3])) if db is not None else None
    rows, printed = [], []
    for amp in amplitudes_deg:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            c = ikeda_roll_damping(rep.hull, w, math.radians(amp), rho=ship.rho, g=ship.gravity,
                                   b44_wave=b44w)
        printed += [str(x.message) for x in caught]
        rows.append({"amplitude_deg": amp, "friction": c.friction, "eddy": c.eddy,
                     "lift": c.lift, "wave": c.wave, "bilge_keel": c.bilge_keel,
                     "viscous": c.viscous, "total": c.total,
                     "hat": {k: c.hat(k) for k in ("friction", "eddy", "lift", "wave",
                                                   "bilge_keel", "total")}})
    return {"omega_rad_s": w, "hull": rep.as_dict(), "rows": rows,
            "warnings": sorted(set(printed))}


def decay_period(t: np.ndarray, roll: np.ndarray, cycles: int) -> dict:
    """Mean period of the first ``cycles`` cycles of a decay, from the upward and downward
    zero crossings of roll − mean of the record's last third (interpolated), and the
    logarithmic decrement of successive same-side peaks."""
    mean = float(roll[t >= t[-1] * 2.0 / 3.0].mean())
    x = roll - mean
    s = np.signbit(x)
    idx = np.flatnonzero(s[1:] != s[:-1])
    tz = t[idx] - x[idx] * (t[idx + 1] - t[idx]) / (x[idx + 1] - x[idx])
    n = min(2 * cycles, tz.size - 1)
    half = np.diff(tz[: n + 1])
    period = 2.0 * float(half.mean())
    peaks = [float(np.max(np.abs(x[(t >= a) & (t < b)]))) for a, b in zip(tz[:-1], tz[1:],
                                                                         strict=True)]
    pk = np.array(peaks[: n])
    zeta = math.nan
    if pk.size >= 3:
        dec = np.log(pk[:-2] / pk[2:]).mean()  # same-side peaks, one period apart
        zeta = float(dec / math.sqrt(4 * math.pi ** 2 + dec ** 2))
    return {"period_s": period, "omega_rad_s": 2 * math.pi / period, "cycles": n // 2,
            "mean_heel_deg": mean, "first_peak_deg": float(pk[0]) if pk.size else math.nan,
            "zeta_log_decrement": zeta}


def decay_run(case, ship, kg: float, prep, a):
    """Calm-water roll decay from the starting pose + ``a.decay_heel`` degrees, ``a.decay_duration``
    s: (the run's result, :func:`decay_period` of its roll over ``a.decay_cycles`` cycles)."""
    from shipstab_cli.dynamics.simulate import run_case

    res, _ = run_case(case, ship, kg, initial_heel_deg=a.decay_heel,
                      duration=a.decay_duration, prepared=prep)
    return res, decay_period(res.series["t_s"], res.series["roll_deg"], a.decay_cycles)


def linear_roll(ship, prep) -> dict:
    """ω = √(C44/(I44 + A44(ω))) with A44(ω) of the database at ω itself (fixed point);
    C44 = ρ g ∇ GM of the starting condition (damaged GM for a damaged start)."""
    db = prep.database
    gm = prep.gm_damaged if math.isfinite(prep.gm_damaged) and ship.openings else prep.gm_intact
    c44 = ship.rho * ship.gravity * ship.volume * gm
    i44 = ship.displacement_t * 1000.0 * ship.radii_of_gyration[0] ** 2
    w = math.sqrt(c44 / i44)
    for _ in range(50):
        a44 = float(np.interp(w, db.omega, db.added_mass[:, 3, 3]))
        w = math.sqrt(c44 / (i44 + a44))
    return {"gm_m": float(gm), "c44_Nm_per_rad": c44, "i44_kgm2": i44, "a44_kgm2": a44,
            "a44_inf_kgm2": float(prep.radiation.added_mass_inf[3, 3]),
            "omega_rad_s": w, "period_s": 2 * math.pi / w}


def _db_info(prep) -> dict:
    meta = prep.database.meta if prep.database is not None else {}
    keep = ("cache", "n_panels", "n_lid_panels", "solve_seconds", "capytaine_version")
    info = {k: meta.get(k) for k in keep if k in meta}
    info["omega_range_rad_s"] = [float(prep.database.omega.min()),
                                 float(prep.database.omega.max())]
    info["dropped_omega"] = list(prep.radiation_report.get("dropped_omega", []))
    return info


def _variant_case(case, a):
    """The case with ``--ikeda-cm`` (an Ikeda hull override) applied, if given."""
    if a.ikeda_cm is None:
        return case
    from shipstab_cli.case.schema import IkedaHullParams

    rd = case.hydrodynamics.roll_damping
    rd2 = rd.model_copy(update={"hull": IkedaHullParams(midship_coefficient=a.ikeda_cm)})
    hd2 = case.hydrodynamics.model_copy(update={"roll_damping": rd2})
    return case.model_copy(update={"hydrodynamics": hd2})


def _variant_prep(prep, a):
    """The prepared run with ``--spring-damping`` applied, if given."""
    if a.spring_damping is None:
        return prep
    from shipstab_cli.dynamics.model import heading_line_coefficients

    s2 = replace(prep.settings, spring_damping=a.spring_damping)
    info = {**prep.info, "heading_lines": heading_line_coefficients(
        prep.body.mass, prep.body.inertia()[2, 2], prep.radiation.added_mass_inf, s2)}
    return replace(prep, settings=s2, info=info)


def study_damaged(a, log: dict, case_path: Path = CASE_DAMAGED, decay: bool = True) -> dict:
    from shipstab_cli.dynamics.simulate import prepare

    case, ship = _load(case_path)
    case = _variant_case(case, a)
    t0 = time.perf_counter()
    prep = _variant_prep(prepare(case, ship, KG_DAMAGED, progress=True), a)
    log["damaged_prepare_s"] = time.perf_counter() - t0
    g = ship.gravity
    ramp = prep.settings.ramp
    rows = []
    series = {}
    t0 = time.perf_counter()
    for w_m, exp, cfd in TABLE3:
        w = w_m / math.sqrt(SCALE)
        period = 2 * math.pi / w
        lam = 2 * math.pi * g / w ** 2
        height = STEEPNESS * lam
        res, row, st, periods = steady_run(case, ship, KG_DAMAGED, prep, height, period, a)
        duration = ramp + periods * period
        s = res.series
        r = {"omega_model_rad_s": w_m, "omega_full_rad_s": w, "period_full_s": period,
             "wavelength_full_m": lam, "wave_height_full_m": height,
             "wavelength_model_m": lam / SCALE, "duration_s": duration,
             "periods_run": periods, "steady_variation_pct": 100 * st["variation"],
             "steady": bool(st["variation"] < a.steady_tol),
             "window_start_s": st.get("window_start_s", math.nan),
             "window_end_s": st.get("window_end_s", math.nan),
             "outcome": row["outcome"], "experiment_deg": exp, "rans_seed002_deg": cfd}
        if row["outcome"] == "survive":
            r.update(roll_amplitude(s["t_s"], s["roll_deg"], period, a.window))
            r["error_deg"] = r["amplitude_deg"] - exp
        else:
            r.update(amplitude_deg=math.nan, error_deg=math.nan,
                     time_to_capsize_s=row["time_to_capsize_s"])
        water = sum(v for k, v in s.items() if k.startswith("water_") and k.endswith("_t"))
        r["floodwater_mean_t"] = float(np.mean(water[s["t_s"] > s["t_s"][-1]
                                                     - a.window * period]))
        rows.append(r)
        series[w_m] = (s["t_s"], s["roll_deg"])
        print(f"  omega_m {w_m:.3f}: T {period:6.2f} s  H {height:5.2f} m  roll amp "
              f"{r['amplitude_deg']:6.2f} deg (exp {exp:6.2f})  mean heel "
              f"{r.get('mean_heel_deg', math.nan):5.2f}  {row['outcome']}  {periods} periods, "
              f"variation {r['steady_variation_pct']:.2f} %", flush=True)
    log["damaged_waves_s"] = time.perf_counter() - t0
    errs = np.array([r["error_deg"] for r in rows])
    mae = float(np.mean(np.abs(errs))) if np.all(np.isfinite(errs)) else math.nan
    cfd_mae = float(np.mean([abs(c - e) for _, e, c in TABLE3]))
    summary = {"case": str(case_path.relative_to(ROOT)), "kg_m": KG_DAMAGED,
               "gm_damaged_m": prep.gm_damaged,
               "equilibrium_heel_deg": math.degrees(prep.start[1]) + prep.initial_heel_deg,
               "floodwater_equilibrium_t": float(prep.flooding.water0.sum() * ship.rho
                                                 / 1000.0),
               "rows": rows, "mae_deg": mae}
    if not decay:
        return summary
    # calm-water decay from the damaged equilibrium (+ decay_heel)
    t0 = time.perf_counter()
    res, dec = decay_run(case, ship, KG_DAMAGED, prep, a)
    log["damaged_decay_s"] = time.perf_counter() - t0
    lin = linear_roll(ship, prep)
    w_exp_full = OMEGA_DAMAGED_EXP_MODEL / math.sqrt(SCALE)
    natural = {
        "experiment_model_rad_s": OMEGA_DAMAGED_EXP_MODEL,
        "experiment_full_rad_s": w_exp_full,
        "experiment_full_period_s": 2 * math.pi / w_exp_full,
        "decay": {**dec, "omega_model_rad_s": dec["omega_rad_s"] * math.sqrt(SCALE),
                  "error_pct": 100 * (dec["omega_rad_s"] / w_exp_full - 1),
                  "initial_heel_added_deg": a.decay_heel},
        "linear": {**lin, "omega_model_rad_s": lin["omega_rad_s"] * math.sqrt(SCALE),
                   "error_pct": 100 * (lin["omega_rad_s"] / w_exp_full - 1)},
    }
    return {"case": str(CASE_DAMAGED.relative_to(ROOT)), "kg_m": KG_DAMAGED,
            "gm_intact_m": prep.gm_intact, "gm_damaged_m": prep.gm_damaged,
            "equilibrium_heel_deg": math.degrees(prep.start[1]) + prep.initial_heel_deg,
            "equilibrium_trim_deg": math.degrees(prep.start[2]),
            "floodwater_equilibrium_t": float(prep.flooding.water0.sum() * ship.rho / 1000.0),
            "roll_damping": {"b44_linear_Nms": prep.settings.b44_linear,
                             "b44_quadratic_Nms2": prep.settings.b44_quadratic,
                             "ikeda_hull": prep.info["roll_damping"].get("ikeda_hull")},
            "ikeda_breakdown": ikeda_breakdown(case, ship, KG_DAMAGED, prep),
            "heading_lines": prep.info["heading_lines"],
            "time_step_s": prep.settings.time_step, "ramp_s": ramp,
            "periods": a.periods, "max_periods": a.max_periods, "window_periods": a.window,
            "steady_tol_pct": 100 * a.steady_tol,
            "variant": {"spring_damping": a.spring_damping, "ikeda_cm": a.ikeda_cm},
            "database": _db_info(prep), "rows": rows, "mae_deg": mae,
            "mae_target_deg": MAE_TARGET, "meets_target": bool(mae <= MAE_TARGET),
            "rans_seed002_mae_deg": cfd_mae, "natural_frequency": natural,
            "_series": series, "_decay": (res.series["t_s"], res.series["roll_deg"])}


def study_intact(a, log: dict) -> dict:
    from shipstab_cli.dynamics.simulate import prepare

    case, ship = _load(CASE_INTACT)
    case = _variant_case(case, a)
    t0 = time.perf_counter()
    prep = _variant_prep(prepare(case, ship, KG_INTACT, progress=True), a)
    log["intact_prepare_s"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    res, dec = decay_run(case, ship, KG_INTACT, prep, a)
    log["intact_decay_s"] = time.perf_counter() - t0
    lin = linear_roll(ship, prep)
    out = {"case": str(CASE_INTACT.relative_to(ROOT)), "kg_m": KG_INTACT,
           "gm_m": prep.gm_intact, "kxx_m": ship.radii_of_gyration[0],
           "reference_period_s": T_INTACT_REF,
           "roll_damping": {"b44_linear_Nms": prep.settings.b44_linear,
                            "b44_quadratic_Nms2": prep.settings.b44_quadratic,
                            "ikeda_hull": prep.info["roll_damping"].get("ikeda_hull")},
           "database": _db_info(prep),
           "decay": {**dec, "error_s": dec["period_s"] - T_INTACT_REF,
                     "error_pct": 100 * (dec["period_s"] / T_INTACT_REF - 1),
                     "initial_heel_deg": a.decay_heel},
           "linear": {**lin, "error_pct": 100 * (lin["period_s"] / T_INTACT_REF - 1)},
           "_decay": (res.series["t_s"], res.series["roll_deg"])}
    # sensitivity (not the result): kxx = 0.40 B
    kxx = 0.40 * ship.breadth
    ship_k = replace(ship, radii_of_gyration=(kxx, *ship.radii_of_gyration[1:]))
    prep_k = _variant_prep(prepare(case, ship_k, KG_INTACT), a)
    _, dk = decay_run(case, ship_k, KG_INTACT, prep_k, a)
    out["sensitivity_kxx_0p40B"] = {"kxx_m": kxx, "period_s": dk["period_s"],
                                    "error_pct": 100 * (dk["period_s"] / T_INTACT_REF - 1),
                                    "linear_period_s": linear_roll(ship_k, prep_k)["period_s"]}
    # total radius of gyration (with A44) that the reference period implies
    c44 = lin["c44_Nm_per_rad"]
    m = ship.displacement_t * 1000.0
    out["implied"] = {"k_total_m": math.sqrt(c44 * (T_INTACT_REF / (2 * math.pi)) ** 2 / m),
                      "kxx_dry_m": math.sqrt(max(c44 * (T_INTACT_REF / (2 * math.pi)) ** 2
                                                 - lin["a44_kgm2"], 0.0) / m)}
    return out


def figures(dam: dict, intact: dict, figdir: Path, base: dict | None = None) -> list[str]:
    figdir.mkdir(parents=True, exist_ok=True)
    rows = dam["rows"]
    w = [r["omega_model_rad_s"] for r in rows]
    fig, ax = plt.subplots(figsize=(7.2, 4.4), dpi=120)
    ax.plot(w, [r["experiment_deg"] for r in rows], "ko", label="experiment (seed 002, Table 3)")
    ax.plot(w, [r["rans_seed002_deg"] for r in rows], "s", mfc="none", color="tab:gray",
            label="RANS, seed 002 (for reference)")
    ax.plot(w, [r["amplitude_deg"] for r in rows], "o-", color="tab:red",
            label=f"shipstab (MAE {dam['mae_deg']:.2f}°)")
    if base is not None and base.get("damaged"):
        b = base["damaged"]
        ax.plot([r["omega_model_rad_s"] for r in b["rows"]],
                [r["amplitude_deg"] for r in b["rows"]], "x--", color="tab:red", alpha=0.5,
                label=f"shipstab before issue 16 (MAE {b['mae_deg']:.2f}°)")
    wn = dam["natural_frequency"]
    ax.axvline(wn["experiment_model_rad_s"], color="k", ls=":", lw=0.8)
    ax.axvline(wn["decay"]["omega_model_rad_s"], color="tab:red", ls=":", lw=0.8)
    ax.text(wn["experiment_model_rad_s"], ax.get_ylim()[1] * 0.97, " ω_φ exp.", fontsize=7,
            va="top")
    ax.set_xlabel("wave frequency ω, model scale 1:51 (rad/s)")
    ax.set_ylabel("roll amplitude about the mean heel (deg)")
    ax.set_title("DTMB 5415 damaged, regular beam waves H/λ = 1/50, from the damaged side",
                 fontsize=9)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(figdir / "dtmb5415_damaged_roll.png")
    plt.close(fig)
    fig, ax = plt.subplots(2, 1, figsize=(7.2, 5.2), dpi=120, sharex=True)
    for k, (d, lab) in enumerate(((intact, "intact, KG 7.51 m"), (dam, "damaged, KG 7.555 m"))):
        t, r = d["_decay"]
        ax[k].plot(t, r, lw=0.8)
        ax[k].set_ylabel("roll (deg)")
        dd = d["decay"] if "decay" in d else d["natural_frequency"]["decay"]
        ax[k].set_title(f"DTMB 5415 {lab}: calm-water decay, period {dd['period_s']:.2f} s",
                        fontsize=9)
        ax[k].grid(alpha=0.3)
    ax[1].set_xlabel("t (s, full scale)")
    fig.tight_layout()
    fig.savefig(figdir / "dtmb5415_roll_decay.png")
    plt.close(fig)
    return ["dtmb5415_damaged_roll.png", "dtmb5415_roll_decay.png"]


def _fmt(v, spec: str = ".2f") -> str:
    return "–" if v is None or (isinstance(v, float) and not math.isfinite(v)) else \
        format(v, spec)


def _study1_table(dam: dict, base: dict | None) -> list[str]:
    old = {round(r["omega_model_rad_s"], 3): r for r in (base or {}).get("rows", [])}
    head = ("| ω_m (rad/s) | T full (s) | H full (m) | experiment (°) | computed (°) | error (°) "
            + ("| before (°) | error before (°) " if base else "")
            + "| per-period range (°) | variation (%) | window (s) | periods run "
            "| 1st harmonic (°) | mean heel (°) | RANS seed 002 (°) |")
    n = head.count("|") - 1
    L = [head, "|" + "---:|" * n]
    for r in dam["rows"]:
        o = old.get(round(r["omega_model_rad_s"], 3), {})
        L.append(
            f"| {r['omega_model_rad_s']:.3f} | {r['period_full_s']:.2f} | "
            f"{r['wave_height_full_m']:.2f} | {r['experiment_deg']:.3f} | "
            f"{_fmt(r['amplitude_deg'])} | {_fmt(r['error_deg'], '+.2f')} | "
            + (f"{_fmt(o.get('amplitude_deg'))} | {_fmt(o.get('error_deg'), '+.2f')} | "
               if base else "")
            + f"{_fmt(r.get('amplitude_min_deg'))}–{_fmt(r.get('amplitude_max_deg'))} | "
            f"{_fmt(r.get('steady_variation_pct'))}{'' if r.get('steady') else ' (not steady)'}"
            f" | {_fmt(r.get('window_start_s'), '.0f')}–{_fmt(r.get('window_end_s'), '.0f')} | "
            f"{r.get('periods_run', '–')} | {_fmt(r.get('first_harmonic_deg'))} | "
            f"{_fmt(r.get('mean_heel_deg'))} | {r['rans_seed002_deg']:.3f} |")
    return L


def _breakdown_table(bd: dict, title: str) -> list[str]:
    h = bd["hull"]
    L = [f"{title}: ω = {bd['omega_rad_s']:.4f} rad/s (the fitted roll frequency), Lpp "
         f"{h['lpp_m']:.2f} m, B {h['breadth_m']:.2f} m, d {h['draft_m']:.3f} m, Cb "
         f"{h['cb']:.3f}, Cm {h['cm']:.3f}, OG {h['og_m']:+.3f} m, bilge radius "
         f"{h['bilge_radius_m']:.2f} m ({h['bilge_radius_source']}), midship section "
         f"{h['midship_section_area_m2']:.2f} m² at x {h['midship_x_m']:.2f} m; N m s/rad "
         "(B̂ in brackets). Wave: Capytaine's B44(ω) (the run's radiation model supplies it; "
         "Ikeda's wave term is not used); lift 0 at zero speed.", "",
         "| roll (°) | friction | eddy | lift | wave | bilge keel | viscous | total |",
         "|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for r in bd["rows"]:
        hat = r["hat"]
        L.append(f"| {r['amplitude_deg']:.0f} | " + " | ".join(
            f"{r[k]:.3g} ({hat[k]:.2e})" for k in ("friction", "eddy", "lift", "wave",
                                                   "bilge_keel"))
            + f" | {r['viscous']:.3g} | {r['total']:.3g} ({hat['total']:.2e}) |")
    L += ["", "Warnings printed: " + ("; ".join(f"`{w}`" for w in bd["warnings"])
                                      if bd["warnings"] else "none") + ".", ""]
    return L


def markdown(dam: dict, intact: dict, log: dict, base: dict | None = None,
             layouts: list[dict] | None = None, attribution: list[dict] | None = None) -> str:
    """docs/validation.md's DTMB 5415 section. ``base``: an earlier run's JSON (its
    "damaged"/"intact"), set beside this one; ``layouts``: the compartment sensitivity;
    ``attribution``: damaged-study summaries with one fix undone."""
    nf = dam["natural_frequency"]
    bdam = (base or {}).get("damaged")
    L = ["## DTMB 5415 (seeds 002, 004)", ""]
    L += [
        "Script `validation/dtmb5415.py`, cases `validation/cases/dtmb5415_damaged.yaml` and "
        "`validation/cases/dtmb5415_intact.yaml` (hull `../shared/hulls/dtmb5415.stl`, full "
        "scale). Numbers: `validation/out/dtmb5415.json`.", "",
        "### Study 1: damaged, regular beam waves (seed 002, Table 3)", "",
        "Runs at full scale, Froude-scaled: ω = ω_m/√51, H = λ/50 with deep-water λ = 2πg/ω², "
        "waves from the damaged (starboard) side, heading 90°, from the damaged equilibrium, "
        f"after a {dam['ramp_s']:.0f} s ramp, time step {dam['time_step_s']} s (case default). "
        f"Roll amplitude = half the peak-to-peak roll per wave period, mean of the last "
        f"{dam['window_periods']} periods (about the mean heel); the experiment's roll response "
        "is taken as the same (an amplitude: seed 002 plots it as φ/kA). **Steady-state rule**: "
        f"measured only once the per-period range varies by less than {dam['steady_tol_pct']:.0f}"
        f" % ((max − min)/mean) over those {dam['window_periods']} periods; runs start at "
        f"{dam['periods']} periods after the ramp and are doubled until they do (at most "
        f"{dam['max_periods']}). *Before* = the run of 2026-12-18 (Ikeda Cm 0.98, heading lines "
        "at 0.2 of critical, fixed 60 periods).", ""]
    L += _study1_table(dam, bdam)
    verdict = "meets" if dam["meets_target"] else "misses"
    L += ["", f"**MAE {dam['mae_deg']:.2f}°** (target ≤ {MAE_TARGET}°: {verdict} it; the "
          f"project's aim ≤ 1.0°; the RANS of seed 002 has {dam['rans_seed002_mae_deg']:.2f}°)"
          + (f"; before: {bdam['mae_deg']:.2f}°." if bdam else "."), ""]
    if attribution:
        L += ["Each fix alone (the other as now; same steady-state rule):", "",
              "| run | Ikeda Cm | heading-line damping | MAE (°) | not steady after "
              f"{dam['max_periods']} periods (variation) |", "|---|---:|---:|---:|---|"]

        def unsteady(rows: list[dict]) -> str:
            bad = [f"ω_m {r['omega_model_rad_s']:.3f} ({r['steady_variation_pct']:.0f} %)"
                   for r in rows if not r.get("steady")]
            return ", ".join(bad) or "none"

        L.append(f"| now | {dam['roll_damping']['ikeda_hull']['cm']:.3f} | "
                 f"{dam['heading_lines']['sway']['fraction_of_critical']:.2f} | "
                 f"{dam['mae_deg']:.2f} | {unsteady(dam['rows'])} |")
        for at in attribution:
            L.append(f"| {at['label']} | {at['cm']:.3f} | {at['zeta']:.2f} | "
                     f"{_fmt(at['mae_deg'])} | {unsteady(at['rows'])} |")
        L.append("")
    worst = sorted((r for r in dam["rows"] if math.isfinite(r["error_deg"])),
                   key=lambda r: -abs(r["error_deg"]))[:4]
    big = max((r for r in dam["rows"] if math.isfinite(r["amplitude_deg"])),
              key=lambda r: r["amplitude_deg"])
    bd = dam["ikeda_breakdown"]
    b10 = next((r for r in bd["rows"] if r["amplitude_deg"] == 10.0), bd["rows"][0])
    L += ["**Reading.** Both fixes of issue 16 are corrections of the set-up, not fits, and "
          "together they move the MAE "
          + ("the wrong way" if bdam and dam["mae_deg"] > bdam["mae_deg"] else "")
          + (f" ({bdam['mae_deg']:.2f}° → {dam['mae_deg']:.2f}°)" if bdam else "")
          + ". The largest errors: " + ", ".join(
              f"ω_m {r['omega_model_rad_s']:.3f} {r['error_deg']:+.2f}°" for r in worst)
          + ". The heading-line damping removes the slow modulation ("
          + ("every frequency now steady to the rule" if all(r.get("steady") for r in
                                                            dam["rows"])
             else "not every frequency is steady yet: see the table")
          + "), so the amplitudes above resonance are the model's own steady "
          "response, not a mix of two states; the Ikeda hull with the 5415's own Cm "
          f"({dam['roll_damping']['ikeda_hull']['cm']:.3f}, outside the regression's "
          "0.90–0.99) roughly halves the eddy-making term against Cm 0.98 (at 10° the "
          f"viscous B44 is {b10['viscous']:.3g} N m s/rad, eddy {b10['eddy']:.3g}, against "
          f"the wave term {b10['wave']:.3g}), so the resonant peak rises. Remaining suspected "
          "causes, none tuned here: (1) the eddy term itself — Kawahara et al.'s regression "
          "is fitted to cargo-ship sections with Cm ≥ 0.90 and extrapolates to the 5415's "
          "V-shaped, deadrise sections; Ikeda's sectional method (with the sonar dome and "
          "skeg) is not implemented; (2) the floodwater: the flooded rooms hold "
          f"{dam['floodwater_equilibrium_t']:.0f} t with a quasi-static, instantly flat "
          "surface, which gives no internal-water lag — a flooded room acting as a passive "
          "anti-roll tank would damp the resonance, and the shallow-water model is not used "
          "for these deep rooms; (3) the unknown compartment layout and damaged heel (the "
          "sensitivity below); (4) the nonlinear response: at the largest amplitude (ω_m "
          f"{big['omega_model_rad_s']:.3f}) the damaged ship rolls between "
          f"{big['mean_heel_deg'] - big['amplitude_deg']:.0f}° and "
          f"{big['mean_heel_deg'] + big['amplitude_deg']:.0f}° about a "
          f"{big['mean_heel_deg']:.1f}° mean heel, where the shape of its GZ curve can put "
          "the time domain on another branch of the response than the experiment's.", ""]
    L += ["![damaged roll](figures/dtmb5415_damaged_roll.png)", "",
          "Damaged roll natural frequency (model scale; experiment "
          f"{nf['experiment_model_rad_s']:.3f} rad/s, full scale "
          f"{nf['experiment_full_period_s']:.2f} s):", "",
          "| source | ω_m (rad/s) | T full (s) | error (%) |", "|---|---:|---:|---:|",
          f"| experiment (seed 002) | {nf['experiment_model_rad_s']:.3f} | "
          f"{nf['experiment_full_period_s']:.2f} | |",
          f"| calm-water decay (+{nf['decay']['initial_heel_added_deg']:.0f}° from the "
          f"equilibrium, {nf['decay']['cycles']} cycles) | "
          f"{nf['decay']['omega_model_rad_s']:.3f} | {nf['decay']['period_s']:.2f} | "
          f"{nf['decay']['error_pct']:+.1f} |",
          f"| linear: ρg∇GM_d / (I44 + A44(ω)), GM_d {nf['linear']['gm_m']:.3f} m | "
          f"{nf['linear']['omega_model_rad_s']:.3f} | {nf['linear']['period_s']:.2f} | "
          f"{nf['linear']['error_pct']:+.1f} |", ""]
    L += ["#### Ikeda's roll damping of the damaged study", ""]
    L += _breakdown_table(dam["ikeda_breakdown"], "DTMB 5415, KG 7.555 m, T 6.15 m")
    if layouts:
        L += ["#### Sensitivity to the compartment layout (not in the seeds)", "",
              "The seeds give only \"two damaged compartments at the starboard midship\" and "
              "the opening area; the study's rooms are one guess. The same runs with other "
              "plausible layouts show how much the result depends on it — a sensitivity, not "
              "a fit: the study keeps its layout whichever agrees better.", "",
              "| layout (case) | damaged heel (°) | GM_d (m) | floodwater (t) | MAE (°) | "
              + " | ".join(f"{r['omega_model_rad_s']:.3f}" for r in dam["rows"]) + " |",
              "|---|---:|---:|---:|---:|" + "---:|" * len(dam["rows"]),
              "| experiment (°) | | | | | " + " | ".join(f"{r['experiment_deg']:.2f}"
                                                      for r in dam["rows"]) + " |"]
        for lay in [dam, *layouts]:
            errs = [abs(r["error_deg"]) for r in lay["rows"]
                    if r["error_deg"] is not None and math.isfinite(r["error_deg"])]
            n_cap = sum(r["outcome"] == "capsize" for r in lay["rows"])
            mae = (_fmt(lay["mae_deg"]) if n_cap == 0 else
                   f"{_fmt(float(np.mean(errs)) if errs else math.nan)} over the "
                   f"{len(errs)} survivors ({n_cap} capsize)")
            L.append(f"| {lay.get('label', 'study: starboard halves, x 61.6–81.6 m')} "
                     f"(`{Path(lay['case']).name}`) | {lay['equilibrium_heel_deg']:.2f} | "
                     f"{_fmt(lay['gm_damaged_m'], '.3f')} | "
                     f"{lay['floodwater_equilibrium_t']:.0f} | {mae} | "
                     + " | ".join(("capsize" if r["outcome"] == "capsize" else
                                   _fmt(r["amplitude_deg"]) + ("" if r.get("steady", True)
                                                               else "*"))
                                  for r in lay["rows"]) + " |")
        L += ["", "(* not steady by the rule at the longest run: the amplitude is the mean of "
              "the last window's per-period ranges. Capsize: |roll| beyond the study's 60°.)",
              ""]
    d = intact["decay"]
    s = intact["sensitivity_kxx_0p40B"]
    bint = (base or {}).get("intact")
    L += ["### Study 2: intact roll natural period (seed 004, Table 1)", "",
          f"KG {intact['kg_m']} m → GM {intact['gm_m']:.3f} m on this mesh (seed: 1.95 m); "
          f"kxx {intact['kxx_m']:.3f} m (seed 002; seed 004 gives none). Calm-water decay from "
          f"{d['initial_heel_deg']:.0f}°, Capytaine radiation, Ikeda damping.", "",
          "| source | period (s) | error | before (s) |", "|---|---:|---:|---:|",
          f"| reference (seed 004) | {T_INTACT_REF:.2f} | | |",
          f"| decay, {d['cycles']} cycles | {d['period_s']:.2f} | {d['error_s']:+.2f} s "
          f"({d['error_pct']:+.1f} %) | "
          f"{_fmt((bint or {}).get('decay', {}).get('period_s'))} |",
          f"| linear, A44(ω) = {intact['linear']['a44_kgm2'] / 1e6:.1f}e6 kg m² "
          f"({100 * intact['linear']['a44_kgm2'] / intact['linear']['i44_kgm2']:.1f} % of I44) "
          f"| {intact['linear']['period_s']:.2f} | {intact['linear']['error_pct']:+.1f} % | "
          f"{_fmt((bint or {}).get('linear', {}).get('period_s'))} |",
          f"| sensitivity only: decay with kxx = 0.40 B = {s['kxx_m']:.2f} m (not in the "
          f"seeds) | {s['period_s']:.2f} | {s['error_pct']:+.1f} % | "
          f"{_fmt((bint or {}).get('sensitivity_kxx_0p40B', {}).get('period_s'))} |", "",
          f"The reference period implies a total roll radius (with added inertia) of "
          f"{intact['implied']['k_total_m']:.2f} m, i.e. a dry kxx of "
          f"{intact['implied']['kxx_dry_m']:.2f} m with this A44, against the 6.932 m of seed "
          "002 (a 1:51 model's kxx, quoted 'in water'): the period error is mostly the "
          "inertia input, not the hydrodynamics.", "",
          "![roll decays](figures/dtmb5415_roll_decay.png)", ""]
    rd = dam["roll_damping"]
    hl = dam["heading_lines"]
    ih = rd["ikeda_hull"]
    L += ["### Assumptions", "",
          "- Geometry (not in the seeds beyond 'two damaged compartments at the starboard "
          "midship with air pipe on the top' and the opening area 58.148 m², seed 002 "
          "Table 1): the starboard halves of the hull between x = 61.6 and 81.6 m (two 10 m "
          "compartments either side of midship), tank top 1.0 m to 10.5 m, permeability 0.95, "
          "vented; one side rectangle of the seed's area, x 68.54–74.66 m × z 1.0–10.5 m "
          "(58.14 m²), Cd 0.6, opening both compartments over their height.",
          f"- Damaged equilibrium (lost buoyancy): heel {dam['equilibrium_heel_deg']:.2f}°, "
          f"trim {dam['equilibrium_trim_deg']:.2f}°, floodwater "
          f"{dam['floodwater_equilibrium_t']:.0f} t, GM_d {dam['gm_damaged_m']:.3f} m. "
          "The experiment's heel is not in the seeds.",
          "- Loading: T 6.15 m (mesh ∇ 8386 m³ vs 8424 m³ of seed 002), KG 7.555 m, kxx "
          "6.932 m taken as the dry radius of gyration, kyy = kzz = 0.25 L.",
          "- Roll damping: Ikeda's method, naked hull (the seeds give no bilge keels), with the "
          f"hull's own particulars (issue 16): Cm {ih['cm']:.3f} from the mesh's midship "
          f"section (references.md: 0.816), Cb {ih['cb']:.3f}, B/d "
          f"{ih['breadth_m'] / ih['draft_m']:.2f}, OG/d {ih['og_m'] / ih['draft_m']:+.3f} "
          "(before: Cm 0.98 for every ship). Cm is below the range of the Kawahara et al. "
          "(2009) regression (0.90–0.99): the regression is evaluated as it stands and the "
          "warning says so; its eddy term falls with Cm. Fitted once at the starting "
          f"condition's roll frequency: B1 = {rd['b44_linear_Nms']:.3g} N m s, "
          f"B2 = {rd['b44_quadratic_Nms2']:.3g} N m s²; the same for every frequency. Wave "
          "damping from Capytaine, floodwater flow losses from the Bernoulli opening model; "
          "no sloshing (quasi-static free surface).",
          f"- Capytaine: damaged database {dam['database'].get('n_panels')} panels, intact "
          f"{intact['database'].get('n_panels')} panels, ω "
          f"{dam['database']['omega_range_rad_s'][0]:.3f}–"
          f"{dam['database']['omega_range_rad_s'][1]:.3f} rad/s (full scale), 40 frequencies; "
          "solved once and cached.",
          f"- Heading lines: surge/sway {hl['sway']['period_s']:.0f} s, yaw "
          f"{hl['yaw']['period_s']:.0f} s, each damped at "
          f"{hl['sway']['fraction_of_critical']:.2f} of its critical damping (issue 16; "
          "before 0.2). At 0.2 the runs at ω_m 4.691 and 5.004 kept a slow sway on the lines "
          "(37–47 m peak to peak, ~160 s) that did not die out in 480 wave periods and "
          "modulated the roll per period between 3° and 13° (the Doppler shift of the "
          "encounter frequency). The fitted radiation memory's damping is positive at that "
          "slow frequency, so the likely mechanism — not proven here — is the drift force: "
          "drifting down-wave lowers the encounter frequency toward the roll resonance, the "
          "roll and the drift force grow, a negative damping of the slow sway that 0.2 of "
          "critical did not overcome. An artefact of the set-up, not a response of the ship.",
          "- Wall times (s): " + ", ".join(f"{k} {v:.1f}" for k, v in log.items()) + ".", ""]
    return "\n".join(L)


def _clean(obj):
    if isinstance(obj, dict):
        return {k: _clean(v) for k, v in obj.items() if not str(k).startswith("_")}
    if isinstance(obj, list | tuple):
        return [_clean(v) for v in obj]
    if isinstance(obj, np.generic):
        return obj.item()
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    return obj


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--periods", type=int, default=60, help="wave periods per run after the "
                    "ramp, first try (default 60)")
    ap.add_argument("--max-periods", type=int, default=480, help="longest run of the "
                    "steady-state rule, wave periods (default 480)")
    ap.add_argument("--steady-tol", type=float, default=0.02, help="steady when the per-period "
                    "roll range varies by less than this over the window (default 0.02)")
    ap.add_argument("--window", type=int, default=20, help="last N periods analysed (20)")
    ap.add_argument("--baseline", type=Path, default=None, help="an earlier dtmb5415.json to "
                    "set beside this run (old vs new)")
    ap.add_argument("--layouts", action="store_true", help="also the compartment-layout "
                    "sensitivity (validation/cases/dtmb5415_damaged_*.yaml)")
    ap.add_argument("--spring-damping", type=float, default=None, help="attribution only: "
                    "this heading-line damping instead of the case's")
    ap.add_argument("--ikeda-cm", type=float, default=None, help="attribution only: this Ikeda "
                    "Cm instead of the hull's")
    ap.add_argument("--attribution", action="store_true", help="also the damaged study with "
                    "each fix undone alone (heading lines at 0.2; Ikeda Cm 0.98)")
    ap.add_argument("--decay-heel", type=float, default=5.0, help="initial heel of the decays, "
                    "deg, added to the equilibrium (5)")
    ap.add_argument("--decay-duration", type=float, default=150.0, help="decay length, s (150)")
    ap.add_argument("--decay-cycles", type=int, default=4, help="cycles averaged (4)")
    ap.add_argument("--out", type=Path, default=ROOT / "validation" / "out")
    ap.add_argument("--figures", type=Path, default=ROOT / "docs" / "figures")
    ap.add_argument("--markdown-only", type=Path, default=None, metavar="JSON",
                    help="rewrite dtmb5415.md from this run's JSON (no runs)")
    ap.add_argument("--time-step", type=float, default=None, metavar="DT",
                    help="check of the step: both studies at this ship time step, s (with "
                         "--out and --figures elsewhere; not the result)")
    a = ap.parse_args()
    global _TIME_STEP
    _TIME_STEP = a.time_step
    if a.markdown_only is not None:
        d = json.loads(a.markdown_only.read_text())
        base = json.loads(a.baseline.read_text()) if a.baseline is not None else None
        (a.out / "dtmb5415.md").write_text(markdown(d["damaged"], d["intact"], d["wall_s"],
                                                    base, d.get("layouts"),
                                                    d.get("attribution")))
        print(f"wrote {a.out / 'dtmb5415.md'}")
        return
    log: dict[str, float] = {}
    t_all = time.perf_counter()
    base = json.loads(a.baseline.read_text()) if a.baseline is not None else None
    print("study 2: intact roll decay", flush=True)
    intact = study_intact(a, log)
    print(f"  period {intact['decay']['period_s']:.2f} s (ref {T_INTACT_REF} s, "
          f"{intact['decay']['error_pct']:+.1f} %), linear {intact['linear']['period_s']:.2f} s",
          flush=True)
    print("study 1: damaged, regular beam waves", flush=True)
    dam = study_damaged(a, log)
    nf = dam["natural_frequency"]
    print(f"  MAE {dam['mae_deg']:.2f} deg; damaged omega_n (model) decay "
          f"{nf['decay']['omega_model_rad_s']:.3f}, linear {nf['linear']['omega_model_rad_s']:.3f}"
          f" vs {OMEGA_DAMAGED_EXP_MODEL}", flush=True)
    layouts = []
    if a.layouts:
        for path in sorted(CASE_DAMAGED.parent.glob("dtmb5415_damaged_*.yaml")):
            print(f"layout sensitivity: {path.name}", flush=True)
            lay = study_damaged(a, {}, path, decay=False)
            first = path.read_text().splitlines()[0].lstrip("# ").strip()
            lay["label"] = first.split(":", 1)[-1].strip() if ":" in first else path.stem
            print(f"  heel {lay['equilibrium_heel_deg']:.2f} deg, MAE {lay['mae_deg']:.2f} deg",
                  flush=True)
            layouts.append(lay)
    attribution = []
    if a.attribution:
        cm_now = dam["roll_damping"]["ikeda_hull"]["cm"]
        zeta_now = dam["heading_lines"]["sway"]["fraction_of_critical"]
        for label, change in (("heading lines as before (0.2), Ikeda as now",
                               {"spring_damping": 0.2}),
                              ("Ikeda as before (Cm 0.98), heading lines as now",
                               {"ikeda_cm": 0.98})):
            print(f"attribution: {label}", flush=True)
            av = argparse.Namespace(**{**vars(a), **change})
            at = study_damaged(av, {}, CASE_DAMAGED, decay=False)
            attribution.append({"label": label, "mae_deg": at["mae_deg"],
                                "cm": change.get("ikeda_cm", cm_now),
                                "zeta": change.get("spring_damping", zeta_now),
                                "rows": at["rows"]})
            print(f"  MAE {at['mae_deg']:.2f} deg", flush=True)
    log["total_s"] = time.perf_counter() - t_all
    names = figures(dam, intact, a.figures, base)
    a.out.mkdir(parents=True, exist_ok=True)
    (a.out / "dtmb5415.json").write_text(json.dumps(_clean(
        {"damaged": dam, "intact": intact, "layouts": layouts, "attribution": attribution,
         "wall_s": log, "figures": [f"docs/figures/{n}" for n in names]}), indent=1) + "\n")
    (a.out / "dtmb5415.md").write_text(markdown(dam, intact, log, base, layouts, attribution))
    print(f"wrote {a.out / 'dtmb5415.json'}, {a.out / 'dtmb5415.md'}, "
          + ", ".join(str(a.figures / n) for n in names))


if __name__ == "__main__":
    main()
