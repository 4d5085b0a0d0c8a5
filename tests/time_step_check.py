"""A case at its own time step against 0.025 s, from the same start: the helpers of
tests/test_roro_time_step.py and tests/test_dtmb5415_time_step.py."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from shipstab_cli.api import simulate
from shipstab_cli.case import load_case

ROOT = Path(__file__).resolve().parents[1]


def example_without_radiation(name: str, step: float):
    """The example case ``cases/<name>``, checked to run at ``step`` (s), with its radiation
    off (its Capytaine database costs minutes of CPU on an empty cache)."""
    case = load_case(ROOT / "cases" / name)
    assert case.simulation.time_step == step
    return case.model_copy(update={"hydrodynamics": case.hydrodynamics.model_copy(
        update={"radiation": "none"})})


def series(case, kg: float, dt: float, **kw):
    """The time series of ``simulate(case, kg, **kw)`` at step ``dt`` (s), as recorded (10 Hz,
    or every step if longer); the run must survive."""
    c = case.model_copy(update={"simulation": case.simulation.model_copy(
        update={"time_step": dt})})
    row, s = simulate(c, kg, **kw)
    assert row["outcome"] == "survive"
    return s


def errors(case, kg: float, **kw) -> dict[str, tuple[float, float]]:
    """{column: (max |case step − 0.025 s|, scale)} over roll, heave (z_m), sway (y_m) and each
    room's water, at the samples both runs recorded (every 0.2 s for a 0.2-s step, 0.5 s for
    0.25 s): scale the range of a motion, the largest mass of a room's water."""
    a = series(case, kg, case.simulation.time_step, **kw)
    ref = series(case, kg, 0.025, **kw)
    ta, tr = np.round(a["t_s"].to_numpy(), 6), np.round(ref["t_s"].to_numpy(), 6)
    a = a[np.isin(ta, tr)].reset_index(drop=True)
    ref = ref[np.isin(tr, ta)].reset_index(drop=True)
    assert np.allclose(a["t_s"], ref["t_s"])
    assert len(a) >= float(ref["t_s"].iloc[-1]) / 0.5  # at least every 0.5 s
    out = {}
    for key in ref.columns:
        if key in ("roll_deg", "z_m", "y_m") or (key.startswith("water_")
                                                  and key.endswith("_t")):
            scale = float(np.ptp(ref[key]) if not key.startswith("water_")
                          else ref[key].abs().max())
            out[key] = (float(np.max(np.abs(a[key].to_numpy() - ref[key].to_numpy()))), scale)
            print(f"{key}: {out[key][0] / max(scale, 1e-300):.2e} of {scale:.4g}")
    return out
