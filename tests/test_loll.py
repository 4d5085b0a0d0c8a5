"""KG above the metacentre: the angle of loll, its GM, or no stable equilibrium (capsize).

Reference (wall-sided box, valid while the deck edge stays dry and the bilge wet): with
GZ(φ) = sin φ (GM + BM/2 tan²φ) the loll is the non-zero root, tan φ_L = √(2 (KG − KM)/BM),
and its slope dGZ/dφ = cos φ (GM + BM/2 tan²φ) + BM sin φ tan φ / cos²φ; the first term
vanishes at the root, so GM_L = BM tan²φ_L / cos φ_L = 2 |GM| / cos φ_L (m/rad).
The box L × B × D = 100 × 20 × 10 m at T = 5 m: KB = 2.5, BM = B²/12T = 6.667, KM = 9.1667 m;
the deck edge immerses at atan(2 (D − T)/B) = 26.57°, so KG < 10.0 m keeps the loll wall-sided.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from click.testing import CliRunner
from scipy.optimize import brentq

from shipstab_cli.case import load_case
from shipstab_cli.cli import main
from shipstab_cli.geometry.ship import build_ship
from shipstab_cli.hydrostatics.equilibrium import condition, gz_at, loll_search
from shipstab_cli.hydrostatics.summary import fmt, hydrostatics_summary

B, D, T = 20.0, 10.0, 5.0
KB, BM = T / 2, B**2 / (12 * T)
KM = KB + BM
DECK_EDGE_DEG = math.degrees(math.atan(2 * (D - T) / B))
HEELS = [0.0, 5.0, 10.0, 15.0, 20.0, 25.0, 30.0]

CASE = """\
schema_version: 1
name: box
hull:
  box: {{length: 100.0, breadth: 20.0, depth: 10.0}}
  panel_size: 2.5
loading:
  displacement: 10250.0
  lcg: 50.0
  tcg: {tcg}
  kg: [6.0]
  radii_of_gyration: {{roll: 7.0, pitch: 25.0, yaw: 25.0}}
hydrodynamics: {{radiation: none}}
{extra}"""

DAMAGE = """\
compartments:
  - {name: mid, box: {x: [40.0, 60.0], y: [-10.0, 10.0], z: [0.0, 10.0]}, permeability: 1.0}
openings:
  - {name: hole, rectangle: {side: starboard, x: [49.0, 51.0], z: [0.5, 0.7]}}
"""


def write_case(tmp_path, tcg: float = 0.0, extra: str = ""):
    p = tmp_path / "box.yaml"
    p.write_text(CASE.format(tcg=tcg, extra=extra))
    return p


@pytest.fixture(scope="module")
def box(tmp_path_factory):
    p = write_case(tmp_path_factory.mktemp("loll"))
    case = load_case(p)
    ship, _ = build_ship(case)
    return case, ship


def wall_sided_loll(kg: float) -> tuple[float, float]:
    """(φ_L degrees, GM_L m/rad) of the wall-sided box."""
    gm = KM - kg
    phi = math.atan(math.sqrt(-2 * gm / BM))
    return math.degrees(phi), -2 * gm / math.cos(phi)


def exact_section_gz(phi_deg: float, kg: float) -> float:
    """Independent 2-D reference: the box section rotated about G, clipped by the waterline
    exactly (Sutherland–Hodgman) at constant area B·T."""
    phi = math.radians(phi_deg)
    pts = (np.array([[-B / 2, 0.0], [B / 2, 0.0], [B / 2, D], [-B / 2, D]]) - [0.0, kg]) @ \
        np.array([[math.cos(phi), -math.sin(phi)], [math.sin(phi), math.cos(phi)]]).T

    def clip(c: float) -> np.ndarray:
        out = []
        for i in range(4):
            p, q = pts[i], pts[(i + 1) % 4]
            if p[1] <= c:
                out.append(p)
            if (p[1] - c) * (q[1] - c) < 0:
                out.append(p + (c - p[1]) / (q[1] - p[1]) * (q - p))
        return np.array(out)

    def area_centroid(poly: np.ndarray) -> tuple[float, float]:
        y, z = poly[:, 0], poly[:, 1]
        cr = y * np.roll(z, -1) - np.roll(y, -1) * z
        a = cr.sum() / 2
        return a, (((y + np.roll(y, -1)) * cr).sum() / (6 * a) if a else 0.0)

    c = brentq(lambda c: area_centroid(clip(c))[0] - B * T, pts[:, 1].min() + 1e-9,
               pts[:, 1].max() - 1e-9, xtol=1e-15, rtol=1e-15)
    return -area_centroid(clip(c))[1]


@pytest.mark.parametrize("kg", [9.2, 9.5, 9.9])
def test_box_loll_matches_wall_sided_formula(box, kg):
    """Loll angle within 1e-6° (measured: 1e-10°) and GM at loll within 1e-6 m/rad (measured
    5e-8 m/rad, the central difference's truncation) of the wall-sided formula, which the
    exact 2-D clipping confirms (its root agrees within 1e-8°)."""
    _, ship = box
    phi_l, gm_l = wall_sided_loll(kg)
    assert phi_l < DECK_EDGE_DEG  # wall-sided range
    exact = brentq(lambda a: exact_section_gz(a, kg), 0.5 * phi_l, min(1.5 * phi_l, 26.0),
                   xtol=1e-12)
    assert exact == pytest.approx(phi_l, abs=1e-8)
    s = hydrostatics_summary(ship, kg, HEELS)
    assert s["status"] == "loll" and s["upright_stable"] is False
    assert s["loll_deg"] == pytest.approx(phi_l, abs=1e-6)
    assert s["gm_loll_m"] == pytest.approx(gm_l, abs=1e-6)
    # symmetric hull: a loll either side, starboard (+) reported
    assert s["loll_deg"] > 0
    assert sorted(s["loll_angles_deg"]) == pytest.approx([-phi_l, phi_l], abs=1e-6)
    # the equilibrium shown is the loll's; GM and KMT stay the upright ones
    assert s["heel_deg"] == s["loll_deg"]
    assert s["gm_m"] == pytest.approx(KM - kg, abs=1e-9)
    assert s["kmt_m"] == pytest.approx(KM, abs=1e-9)
    assert s["draft_m"] == pytest.approx(T, abs=1e-9)  # wall-sided: mid draft unchanged
    tan2 = math.tan(math.radians(phi_l)) ** 2
    assert s["kb_m"] == pytest.approx(KB + B**2 * tan2 / (24 * T), abs=1e-8)
    assert s["trim_deg"] == pytest.approx(0.0, abs=1e-9)
    # GZ measured from the loll, and zero there
    for p in s["gz"]:
        assert p["heel_from_loll_deg"] == pytest.approx(p["heel_deg"] - phi_l, abs=1e-6)
    hull, g = ship.intact(), ship.g(kg)
    pose = condition(hull, ship.volume, g, ship.intact().equilibrium(ship.volume, g)).pose
    gz, _ = gz_at(hull, ship.volume, g, math.radians(s["loll_deg"]), pose)
    assert abs(gz) < 1e-10


def test_stable_case_unchanged(box):
    _, ship = box
    s = hydrostatics_summary(ship, 6.0, HEELS)
    cond, gz = ship.condition(6.0), ship.gz(6.0, HEELS)
    assert s["status"] == "stable" and s["upright_stable"] is True
    assert s["loll_deg"] is None and s["gm_loll_m"] is None and s["loll_angles_deg"] == []
    assert s["loll_search_deg"] is None
    for k in ("displacement_t", "draft_m", "trim_deg", "heel_deg", "kb_m", "bm_m", "kmt_m",
              "gm_m", "floodwater_t", "gml_m", "awp_m2", "wetted_area_m2"):
        assert s[k] == getattr(cond, k), k  # bit-identical
    assert s["gz"] == [{"heel_deg": p.heel_deg, "gz_m": p.gz_m} for p in gz]


def test_kg_so_high_there_is_no_stable_equilibrium(box):
    """KG 12 m: GZ < 0 from upright to 90° (the box's GZ at KG 6 less 6 sin φ)."""
    _, ship = box
    s = hydrostatics_summary(ship, 12.0, HEELS)
    assert s["status"] == "no-stable-equilibrium" and s["upright_stable"] is False
    assert s["loll_deg"] is None and s["gm_loll_m"] is None and s["loll_angles_deg"] == []
    assert s["loll_search_deg"] == [90.0, -90.0]
    assert s["heel_deg"] == pytest.approx(0.0, abs=1e-9)
    assert s["gm_m"] == pytest.approx(KM - 12.0, abs=1e-9)
    assert all(p["gz_m"] < 0 for p in s["gz"] if p["heel_deg"] > 0)


def test_damaged_no_stable_equilibrium(tmp_path):
    """The midship room open: GM' = −1.04 m at KG 9.5 and the damaged GZ stays negative."""
    ship, _ = build_ship(load_case(write_case(tmp_path, extra=DAMAGE)))
    s = hydrostatics_summary(ship, 9.5, HEELS, damaged=True)
    assert s["status"] == "no-stable-equilibrium"
    assert s["floodwater_t"] > 0 and s["gm_m"] < 0


def test_off_centre_g_lolls_to_its_side(tmp_path):
    """G 5 cm to port at KG 9.5: no near-upright equilibrium; from upright (GZ = +0.05 m) the
    ship falls to port onto the loll where sin φ (GM + BM/2 tan²φ) + 0.05 cos φ = 0."""
    ship, _ = build_ship(load_case(write_case(tmp_path, tcg=0.05)))
    s = hydrostatics_summary(ship, 9.5, HEELS)
    gm = KM - 9.5
    phi = math.degrees(brentq(lambda a: math.sin(a) * (gm + BM / 2 * math.tan(a) ** 2)
                              + 0.05 * math.cos(a), math.radians(-26), math.radians(-5)))
    assert s["status"] == "loll"
    assert s["loll_angles_deg"] == [pytest.approx(phi, abs=1e-6)]  # port only
    assert s["loll_deg"] == pytest.approx(phi, abs=1e-6) and s["gm_loll_m"] > 0


def test_loll_search_restoring_side_is_reported(box):
    """From the upright state of a stable ship GZ rights at once on both sides."""
    _, ship = box
    hull, g = ship.intact(), ship.g(6.0)
    r = loll_search(hull, ship.volume, g, hull.equilibrium(ship.volume, g))
    assert r.lolls == [] and r.restoring == (True, True)


def test_fmt_has_no_negative_zero():
    assert fmt(-1.8e-16, "9.4f") == "   0.0000"
    assert fmt(-0.0, ".2f") == "0.00"
    assert fmt(-0.00004, "9.4f") == "   0.0000"
    assert fmt(-0.00006, "9.4f") == "  -0.0001"
    assert fmt(None, "9.4f") == "        -"


def _strict_loads(text: str):
    def no_constant(name):
        raise ValueError(f"non-strict JSON constant {name}")

    return json.loads(text, parse_constant=no_constant)


@pytest.mark.parametrize("kg, status", [(6.0, "stable"), (9.5, "loll"),
                                        (12.0, "no-stable-equilibrium")])
def test_cli_json_strict_and_text_plain(tmp_path, kg, status):
    p = write_case(tmp_path)
    r = CliRunner().invoke(main, ["hydrostatics", str(p), "--kg", str(kg), "--json"])
    assert r.exit_code == 0, r.output
    d = _strict_loads(r.stdout)
    assert d["status"] == status
    r = CliRunner().invoke(main, ["hydrostatics", str(p), "--kg", str(kg), "--heel",
                                  "-20,-10,0,10,20,30"])
    assert r.exit_code == 0, r.output
    assert "-0.0000" not in r.stdout and "-0.00 " not in r.stdout
    expected = {"stable": "GM transverse             %.4f m" % (KM - kg),
                "loll": "upright unstable (GM -0.333 m): angle of loll 17.55 deg to starboard "
                        "(or 17.55 deg to port), GM at loll 0.699 m",
                "no-stable-equilibrium": "no stable equilibrium: the ship capsizes "
                                         "(GZ < 0 up to 90 deg, either side)"}[status]
    assert expected in r.stdout


def test_simulate_kg_above_km_is_integrated_or_a_static_capsize(tmp_path):
    """Intact box, calm water: KG 9.5 m has a loll (17.5°) within the roll criterion: the run
    is integrated from upright as before, with finite figures; KG 12 m has no stable
    equilibrium: a static capsize at t = 0, not integrated, with finite heel figures (90°
    toward starboard, the default fall side)."""
    from shipstab_cli.dynamics.simulate import run_case

    case = load_case(write_case(tmp_path))
    ship, _ = build_ship(case)
    _, row = run_case(case, ship, 9.5, duration=20.0)
    assert row["outcome"] == "survive" and row["duration_s"] == pytest.approx(20.0)
    assert math.isfinite(row["max_abs_roll_deg"]) and math.isfinite(row["mean_heel_final_deg"])
    _, row = run_case(case, ship, 12.0, duration=20.0)
    assert row["outcome"] == "capsize" and row["capsize_mode"] == "static"
    assert row["duration_s"] == 0.0 and row["time_to_capsize_s"] == 0.0
    assert row["max_abs_roll_deg"] == 90.0 and row["mean_heel_final_deg"] == 90.0
    assert row["wall_s"] > 0.0


def test_simulate_loll_beyond_the_roll_criterion_is_a_static_capsize(tmp_path):
    """KG 9.9 m lolls at 25.13°: with capsize.roll 20° that is a static capsize whose heel is
    the loll's."""
    from shipstab_cli.dynamics.simulate import run_case

    case = load_case(write_case(tmp_path, extra="simulation: {capsize: {roll: 20.0}}\n"))
    ship, _ = build_ship(case)
    _, row = run_case(case, ship, 9.9, duration=20.0)
    phi_l, _ = wall_sided_loll(9.9)
    assert row["capsize_mode"] == "static" and row["duration_s"] == 0.0
    assert row["max_abs_roll_deg"] == pytest.approx(phi_l, abs=1e-6)
    assert row["mean_heel_final_deg"] == pytest.approx(phi_l, abs=1e-6)


@pytest.mark.parametrize("x, kg, mode, heel", [("[2.0, 98.0]", 6.0, "sink", 0.0),
                                               ("[40.0, 60.0]", 9.6, "static", 90.0)])
def test_static_capsize_rows_are_finite(tmp_path, x, kg, mode, heel):
    """Damaged start without a damaged equilibrium: finite heel figures (sink: the intact
    heel; static: 90° toward the damage, starboard)."""
    from shipstab_cli.dynamics.simulate import run_case

    extra = DAMAGE.replace("[40.0, 60.0]", x)
    case = load_case(write_case(tmp_path, extra=extra))
    ship, _ = build_ship(case)
    _, row = run_case(case, ship, kg, hs=1.0, tp=6.0)
    assert row["capsize_mode"] == mode and row["time_to_capsize_s"] == 0.0
    assert row["max_abs_roll_deg"] == pytest.approx(heel, abs=1e-9)
    assert row["mean_heel_final_deg"] == pytest.approx(heel, abs=1e-9)
    assert all(math.isfinite(row[k]) for k in ("max_abs_roll_deg", "mean_heel_final_deg"))
