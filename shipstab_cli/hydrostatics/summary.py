"""The hydrostatics of one loading condition as a plain dict: equilibrium, GM, GZ curve and,
when the upright (free-floating) state is unstable, the angle of loll.

:func:`hydrostatics_summary` is what ``shipstab hydrostatics --json`` prints;
:func:`summary_lines` its readable text. No click here: the command line only prints.

Stability verdict (``status``):

* ``"stable"``: the free-floating equilibrium has GM > 0 (figures exactly those of
  :meth:`Ship.condition <shipstab_cli.geometry.ship.Ship.condition>`).
* ``"loll"``: GM ≤ 0 there (below :data:`~.equilibrium.GM_SEARCH_BELOW`); the ship falls to the
  nearest heel where GZ rises through zero (dGZ/dφ > 0), within ±90°. ``loll_deg`` is the one
  nearest upright (starboard on a tie), ``loll_angles_deg`` every side that has one,
  ``gm_loll_m`` = dGZ/dφ there (m/rad, the effective GM about the loll). The equilibrium
  figures (draft, trim, heel, KB, BM, GML, floodwater, waterplane, wetted surface) are those
  of the loll; ``gm_m`` and ``kmt_m`` stay the upright ones (negative GM: why it lolls). Each
  GZ point also gets ``heel_from_loll_deg``.
* ``"no-stable-equilibrium"``: GZ never rights the ship within ±90°: it capsizes. The figures
  are those of the unstable free-floating state.

Floats are finite or ``None`` (strict JSON).
"""

from __future__ import annotations

import math
import re

from .equilibrium import (
    GM_SEARCH_BELOW,
    HydrostaticsError,
    condition,
    gz_curve,
    loll_search,
)

#: Heel range (degrees, either side) searched for an angle of loll.
LOLL_SEARCH_DEG = 90.0


def _finite(v: float) -> float | None:
    v = float(v)
    return v if math.isfinite(v) else None


def hydrostatics_summary(ship, kg: float, heels: list[float], damaged: bool = False) -> dict:
    """Equilibrium, stability figures and GZ curve (at ``heels``, degrees) at KG ``kg`` (m).

    Keys: displacement_t, draft_m, trim_deg, heel_deg, kb_m, bm_m, kmt_m, gm_m, floodwater_t,
    gz [{heel_deg, gz_m}], gml_m, awp_m2, wetted_area_m2, upright_stable, loll_deg,
    loll_angles_deg, gm_loll_m, loll_search_deg, status (module docstring).
    ``loll_search_deg`` is set for "no-stable-equilibrium" only: the (starboard, port) heels
    up to which GZ was found capsizing (±90, or where the solver could no longer float it).

    When the solver finds no free-floating equilibrium (KG above the metacentre with G off the
    centreline: no near-upright one), the figures before the search are those of the upright
    ship (heel held at 0) and the loll is searched from there. Raises
    :class:`~shipstab_cli.hydrostatics.equilibrium.HydrostaticsError` when the ship cannot
    float even upright (it sinks).
    """
    hull = ship.damaged() if damaged else ship.intact()
    g = ship.g(kg)
    balanced = True
    try:
        cond = ship.condition(kg, damaged=damaged)
        gz = ship.gz(kg, heels, damaged=damaged)
    except HydrostaticsError as exc:
        # No free-floating equilibrium found near upright, as with KG above the metacentre
        # and G off the centreline: search the loll from the upright ship (heel held at 0).
        try:
            upright = hull.equilibrium(ship.volume, g, heel=0.0)
        except HydrostaticsError:
            raise exc from None
        cond = condition(hull, ship.volume, g, upright)
        gz = gz_curve(hull, ship.volume, g, list(heels), start=upright)
        balanced = False  # upright is no equilibrium: the ship heels one way or the other
    shown = cond
    status, loll, lolls = "stable", None, []
    reach = (LOLL_SEARCH_DEG, -LOLL_SEARCH_DEG)
    if cond.gm_m < GM_SEARCH_BELOW or not balanced:
        found = loll_search(hull, ship.volume, g, cond.pose, max_heel_deg=LOLL_SEARCH_DEG)
        reach = found.reach_deg
        lolls = found.lolls
        if lolls:
            status = "loll"
            # nearest upright; starboard when both sides agree to 1e-6 deg (symmetric hull)
            loll = min(lolls, key=lambda lo: (round(abs(lo.heel_deg), 6), -lo.heel_deg))
            shown = condition(hull, ship.volume, g, loll.pose)
        elif not (balanced and all(found.restoring)):
            status = "no-stable-equilibrium"
    out = {
        "displacement_t": shown.displacement_t,
        "draft_m": shown.draft_m,
        "trim_deg": shown.trim_deg,
        "heel_deg": shown.heel_deg,
        "kb_m": shown.kb_m,
        "bm_m": shown.bm_m,
        "kmt_m": cond.kmt_m,
        "gm_m": cond.gm_m,
        "floodwater_t": shown.floodwater_t,
        "gz": [{"heel_deg": p.heel_deg, "gz_m": p.gz_m} for p in gz],
        "gml_m": shown.gml_m,
        "awp_m2": shown.awp_m2,
        "wetted_area_m2": shown.wetted_area_m2,
        "upright_stable": status == "stable",
        "loll_deg": loll.heel_deg if loll is not None else None,
        "loll_angles_deg": [lo.heel_deg for lo in lolls],
        "gm_loll_m": loll.gm_m if loll is not None else None,
        "loll_search_deg": ([reach[0], reach[1]] if status == "no-stable-equilibrium"
                            else None),
        "status": status,
    }
    if loll is not None:
        for p in out["gz"]:
            p["heel_from_loll_deg"] = p["heel_deg"] - loll.heel_deg
    return _strict(out)


def _strict(value):
    """NaN / ±inf → None, recursively (the figures are finite in any real condition; the
    draft at 90° heel is not)."""
    if isinstance(value, float):
        return _finite(value)
    if isinstance(value, dict):
        return {k: _strict(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_strict(v) for v in value]
    return value


def fmt(value: float | None, spec: str) -> str:
    """``format(value, spec)`` without a negative zero ("-0.0000" → "0.0000"); None → "-"."""
    if value is None:
        return "-".rjust(int(re.match(r"\d*", spec).group() or 0))
    text = format(value, spec)
    if text.lstrip().startswith("-") and float(text) == 0.0:
        text = format(0.0, spec)
    return text


def _side(heel_deg: float) -> str:
    return "starboard" if heel_deg > 0 else "port"


def verdict(summary: dict) -> str:
    """One sentence on the stability of the upright (free-floating) state."""
    gm = fmt(summary["gm_m"], ".3f")
    if summary["status"] == "stable":
        return f"upright stable (GM {gm} m)"
    if summary["status"] == "loll":
        loll = summary["loll_deg"]
        others = [a for a in summary["loll_angles_deg"] if a != loll]
        also = "".join(f" (or {fmt(abs(a), '.2f')} deg to {_side(a)})" for a in others)
        upright = "unstable" if summary["gm_m"] < 0.0 else "not in equilibrium"
        return (f"upright {upright} (GM {gm} m): angle of loll {fmt(abs(loll), '.2f')} deg to "
                f"{_side(loll)}{also}, GM at loll {fmt(summary['gm_loll_m'], '.3f')} m")
    stbd, port = summary["loll_search_deg"]
    if stbd == -port:
        why = f"GZ < 0 up to {fmt(stbd, 'g')} deg, either side"
    else:
        why = (f"no righting lever up to {fmt(stbd, 'g')} deg to starboard and "
               f"{fmt(-port, 'g')} deg to port")
    return f"no stable equilibrium: the ship capsizes ({why})"


def summary_lines(summary: dict) -> list[str]:
    """The readable table of :func:`hydrostatics_summary` (without the title line).

    A stable condition prints as it always has; otherwise a verdict line comes first, GM
    transverse is labelled upright, and a loll adds its GM and each GZ point's heel from it.
    """
    s = summary
    stable = s["status"] == "stable"
    lines = [] if stable else ["  " + verdict(s)]
    if s["status"] == "loll":
        lines.append("  equilibrium at the loll (KMT and GM upright: of the upright state)")
    rows = [
        ("displacement", s["displacement_t"], "t"),
        ("draft (mid-length)", s["draft_m"], "m"),
        ("trim (bow down +)", s["trim_deg"], "deg"),
        ("heel (stbd down +)", s["heel_deg"], "deg"),
        ("KB", s["kb_m"], "m"),
        ("BM transverse", s["bm_m"], "m"),
        ("KMT", s["kmt_m"], "m"),
        ("GM upright" if s["status"] == "loll" else "GM transverse", s["gm_m"], "m"),
    ]
    if s["status"] == "loll":
        rows.append(("GM at loll", s["gm_loll_m"], "m"))
    rows += [
        ("GM longitudinal", s["gml_m"], "m"),
        ("floodwater", s["floodwater_t"], "t"),
        ("waterplane area", s["awp_m2"], "m2"),
        ("wetted surface", s["wetted_area_m2"], "m2"),
    ]
    for name, value, unit in rows:
        lines.append(f"  {name:<20s}{fmt(value, '12.4f')} {unit}")
    if s["status"] == "loll":
        lines.append("  heel (deg)   GZ (m)   from loll (deg)")
        for p in s["gz"]:
            lines.append(f"  {fmt(p['heel_deg'], '9.2f')} {fmt(p['gz_m'], '9.4f')} "
                         f"{fmt(p['heel_from_loll_deg'], '12.2f')}")
    else:
        lines.append("  heel (deg)   GZ (m)")
        for p in s["gz"]:
            lines.append(f"  {fmt(p['heel_deg'], '9.2f')} {fmt(p['gz_m'], '9.4f')}")
    return lines
