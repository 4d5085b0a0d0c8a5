"""Flooding verification (issue 5): Torricelli filling and equalising, mass balance."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from shipstab_cli.case import load_case
from shipstab_cli.dynamics.model import RigidBody, Settings, Waves, run
from shipstab_cli.flooding.model import flooding_model
from shipstab_cli.geometry.ship import build_ship

G = 9.81

CASE = """\
schema_version: 1
name: torricelli
hull:
  box: {length: 100.0, breadth: 20.0, depth: 10.0}
  panel_size: 2.5
loading:
  displacement: 10250.0
  lcg: 50.0
  kg: [6.0]
  radii_of_gyration: {roll: 7.0, pitch: 25.0, yaw: 25.0}
compartments:
  - {name: room_a, box: {x: [45.0, 55.0], y: [-10.0, -2.0], z: [0.5, 8.0]}, permeability: 1.0}
  - {name: room_b, box: {x: [55.0, 65.0], y: [-10.0, -2.0], z: [0.5, 8.0]}, permeability: 1.0}
openings:
  - name: hole
    rectangle: {side: starboard, x: [49.0, 51.0], z: [0.5, 0.7]}
    discharge_coefficient: 0.6
  - name: door
    between: [room_a, room_b]
    rectangle: {x: 55.0, y: [-7.0, -5.0], z: [0.5, 0.7]}
    discharge_coefficient: 0.6
hydrodynamics: {radiation: none}
"""


@pytest.fixture(scope="module")
def ship(tmp_path_factory) -> tuple:
    p = Path(tmp_path_factory.mktemp("case")) / "torricelli.yaml"
    p.write_text(CASE)
    case = load_case(p)
    s, _ = build_ship(case)
    hull = s.intact()
    g = s.g(6.0)
    pose = hull.equilibrium(s.volume, g)
    body = RigidBody(s.hull.vertices, s.hull.faces, g, s.displacement_t * 1000.0,
                     s.radii_of_gyration)
    return s, body, pose


def test_panels_cover_the_openings(ship):
    s, *_ = ship
    f = flooding_model(s)
    assert f.names == ["room_a", "room_b"]
    sea = f.other < 0
    assert f.area[sea].sum() == pytest.approx(2.0 * 0.2, rel=1e-12)
    assert f.area[~sea].sum() == pytest.approx(2.0 * 0.2, rel=1e-12)
    assert set(f.into[sea]) == {0}
    assert np.all(f.panels[sea][:, 1] == pytest.approx(-10.0))


def test_torricelli_filling_through_a_small_side_opening(ship):
    """Captive box, room of plan area A_c = 80 m² filling through a 2 × 0.2 m hole at its
    floor, 4.3-4.5 m below the still water: once the inside level is above the hole,
    √(h_out − h_in) falls linearly in time with slope Cd·A·√(2g)/(2·A_c) (within 1 %)."""
    s, body, pose = ship
    f = flooding_model(s)
    f.cd[f.other >= 0] = 0.0  # close the door: room_b is not part of this test
    res = run(body, (pose.z_g, pose.phi, pose.theta), Waves.calm(),
              Settings(duration=600, captive=True, ramp=0.0), flooding=f)
    t = res.series["t_s"]
    level = 0.5 + res.series["water_room_a_t"] * 1000.0 / 1025.0 / 80.0  # body z of the level
    draft = pose.z_g * -1.0 + 6.0  # outside level in body z (upright, even keel)
    ok = (level > 0.8) & (level < draft - 0.5)
    root = np.sqrt(draft - level[ok])
    slope = np.polyfit(t[ok], root, 1)[0]
    expected = 0.6 * 0.4 * math.sqrt(2 * G) / (2 * 80.0)
    assert -slope == pytest.approx(expected, rel=0.01)
    assert np.max(np.diff(root)) < 0  # monotone


def test_two_rooms_equalise_through_an_internal_opening(ship):
    """Room a starts with 2 m of water, room b dry; the door (2 × 0.2 m at the floor):
    √(h_a − h_b) falls linearly with slope Cd·A·√(2g)·(1/A_a + 1/A_b)/2 (within 1 %), once
    both levels are above the door."""
    s, body, pose = ship
    f = flooding_model(s)
    f.cd[f.other < 0] = 0.0  # shut the hole to the sea
    f.water0[:] = [80.0 * 2.0, 80.0 * 0.3]
    res = run(body, (pose.z_g, pose.phi, pose.theta), Waves.calm(),
              Settings(duration=400, captive=True, ramp=0.0), flooding=f)
    t = res.series["t_s"]
    ha = res.series["water_room_a_t"] * 1000.0 / 1025.0 / 80.0
    hb = res.series["water_room_b_t"] * 1000.0 / 1025.0 / 80.0
    ok = (hb > 0.25) & (ha - hb > 0.05)
    root = np.sqrt(ha[ok] - hb[ok])
    slope = np.polyfit(t[ok], root, 1)[0]
    expected = 0.6 * 0.4 * math.sqrt(2 * G) * (1 / 80.0 + 1 / 80.0) / 2
    assert -slope == pytest.approx(expected, rel=0.01)
    total = (res.series["water_room_a_t"] + res.series["water_room_b_t"]) * 1000.0 / 1025.0
    assert np.max(np.abs(total - total[0])) < 1e-9 * total[0]


def test_water_through_openings_equals_water_in_compartments(ship):
    """Free ship in waves, both openings open: Σ compartment water − initial = inflow from the
    sea, to round-off, at every recorded instant."""
    s, body, pose = ship
    f = flooding_model(s)
    res = run(body, (pose.z_g, pose.phi, pose.theta), Waves.regular(2.0, 8.0, 90.0),
              Settings(duration=300, b44_linear=5e8), flooding=f)
    total = (res.series["water_room_a_t"] + res.series["water_room_b_t"]) * 1000.0 / 1025.0
    assert total[-1] > 100.0
    np.testing.assert_allclose(total - total[0], res.series["inflow_sea_m3"], rtol=0,
                               atol=1e-9 * total[-1])


def test_free_ship_flooding_from_intact_settles_to_the_damaged_hydrostatics(tmp_path):
    """Calm water, free ship, ``start: intact``: the two starboard rooms fill through the hole
    and the door and the ship settles to the damaged equilibrium of the hydrostatics (lost
    buoyancy): heel within 0.2°, sinkage of G within 2 cm, floodwater within 1 % (measured:
    all to ~1e-7)."""
    from shipstab_cli.dynamics.simulate import prepare, run_case

    p = tmp_path / "free.yaml"
    p.write_text(CASE.replace(
        "hydrodynamics: {radiation: none}",
        "hydrodynamics: {radiation: none, roll_damping: {fraction_of_critical: 0.1}}\n"
        "simulation: {start: intact, duration: 2400, ramp: 0}"))
    case = load_case(p)
    s, _ = build_ship(case)
    prep = prepare(case, s, 6.0)
    res, row = run_case(case, s, 6.0, prepared=prep)
    assert row["outcome"] == "survive"
    series = res.series
    last = series["t_s"] > series["t_s"][-1] - 300.0
    damaged = s.condition(6.0, damaged=True)
    pose = s.damaged().equilibrium(s.volume, s.g(6.0))
    assert damaged.heel_deg > 5.0  # a real list to starboard, not a trivial case
    assert series["roll_deg"][last].mean() == pytest.approx(damaged.heel_deg, abs=0.2)
    assert series["z_m"][last].mean() == pytest.approx(pose.z_g, abs=0.02)
    water = (series["water_room_a_t"] + series["water_room_b_t"])[last].mean()
    assert water == pytest.approx(damaged.floodwater_t, rel=0.01)
    assert row["final_floodwater_t"] == pytest.approx(damaged.floodwater_t, rel=0.01)


STATIC_CASE = """\
schema_version: 1
name: static
hull:
  box: {{length: 100.0, breadth: 20.0, depth: 10.0}}
  panel_size: 2.5
loading:
  displacement: 10250.0
  lcg: 50.0
  kg: [{kg}]
  radii_of_gyration: {{roll: 7.0, pitch: 25.0, yaw: 25.0}}
compartments:
  - {{name: room, box: {{x: {x}, y: [-10.0, 10.0], z: [0.0, 10.0]}}, permeability: 1.0}}
openings:
  - {{name: hole, rectangle: {{side: starboard, x: [49.0, 51.0], z: [0.5, 0.7]}}}}
hydrodynamics: {{radiation: none}}
"""


@pytest.mark.parametrize("x, kg, mode", [("[2.0, 98.0]", 6.0, "sink"),
                                         ("[40.0, 60.0]", 9.6, "static")])
def test_no_damaged_equilibrium_is_a_capsize_at_time_zero(tmp_path, x, kg, mode):
    """A flooded ship the hull cannot float sinks (``sink``: the room spans 96 % of the box);
    one whose damaged GZ has no root (midship room, KG 9.6 m: GM' = −1.1 m and the deck edge
    immerses at 20.6°) capsizes statically (``static``) — both at t = 0, not errors."""
    from shipstab_cli.dynamics.simulate import run_case

    p = tmp_path / "static.yaml"
    p.write_text(STATIC_CASE.format(x=x, kg=kg))
    case = load_case(p)
    s, _ = build_ship(case)
    res, row = run_case(case, s, kg, hs=1.0, tp=6.0)
    assert row["outcome"] == "capsize"
    assert row["capsize_mode"] == mode
    assert row["time_to_capsize_s"] == 0.0


def test_flooding_transient_converges_in_time_step(tmp_path):
    """The free ship flooding from intact (above) through its first 400 s, at the default step
    (0.1 s) against 0.025 s: floodwater of each room within 0.5 % of its final mass and roll
    within 0.5 % of the damaged heel at every 10-Hz sample. Flow through an opening goes as
    √Δh (stiff near equalisation), so this is the step's hardest part of the flooding model."""
    from shipstab_cli.dynamics.simulate import prepare, run_case

    series = {}
    for dt in (0.1, 0.025):
        p = tmp_path / f"free_{dt}.yaml"
        p.write_text(CASE.replace(
            "hydrodynamics: {radiation: none}",
            "hydrodynamics: {radiation: none, roll_damping: {fraction_of_critical: 0.1}}\n"
            f"simulation: {{start: intact, duration: 400, ramp: 0, time_step: {dt}}}"))
        case = load_case(p)
        s, _ = build_ship(case)
        res, row = run_case(case, s, 6.0, prepared=prepare(case, s, 6.0))
        keep = np.isclose(np.mod(res.series["t_s"] + 1e-9, 0.1), 0.0, atol=1e-6)
        series[dt] = {k: np.asarray(v)[keep] for k, v in res.series.items()}
    a, ref = series[0.1], series[0.025]
    assert np.allclose(a["t_s"], ref["t_s"])
    for room in ("water_room_a_t", "water_room_b_t"):
        final = float(ref[room][-1])
        assert final > 100.0  # the rooms do fill in these 400 s
        err = float(np.max(np.abs(a[room] - ref[room])))
        print(f"{room}: final {final:.1f} t, max difference {err:.3g} t")
        assert err < 0.005 * final
    heel = float(np.max(np.abs(ref["roll_deg"])))
    assert heel > 5.0
    assert np.max(np.abs(a["roll_deg"] - ref["roll_deg"])) < 0.005 * heel


def _panel_sums(y, base, g, cos_b, sin_b, rot, tab, s0, inv_ds, n_used, eta_max, fl, cell):
    """The opening flows as the one-loop code summed them: each panel's panel_flow with the
    full/empty stops, added to the rooms and the sea one by one in the panels' order (Python
    floats: the same IEEE arithmetic)."""
    from shipstab_cli.flooding.flow import panel_flow
    from shipstab_cli.waves.table import _EPS_Z, _interp

    mu, vmax, pos, area, cd, pa, pb, levels = fl[4], fl[5], fl[6], fl[7], fl[8], fl[9], fl[10], \
        fl[11]
    n_c = mu.shape[0]
    out = [0.0] * (n_c + 1)
    for q in range(area.shape[0]):
        if cell[q, 0] >= 0 or cell[q, 1] >= 0:
            continue
        bx, by, bz = pos[q]
        zp = rot[2, 0] * bx + rot[2, 1] * by + rot[2, 2] * bz + y[2]
        a, b = int(pa[q]), int(pb[q])
        if zp >= levels[a] and zp >= (eta_max + _EPS_Z if b < 0 else levels[b]):
            continue
        ex = rot[0, 0] * bx + rot[0, 1] * by + rot[0, 2] * bz + y[0]
        ey = rot[1, 0] * bx + rot[1, 1] * by + rot[1, 2] * bz + y[1]
        h_out = _interp(tab, s0, inv_ds, n_used, ex * cos_b + ey * sin_b, 0) if b < 0 \
            else levels[b]
        f = panel_flow(cd[q], area[q], zp, h_out, levels[a], g)
        va = y[base + a]
        if (f > 0.0 and va >= mu[a] * vmax[a]) or (f < 0.0 and va <= 0.0):
            f = 0.0
        if b >= 0:
            vb = y[base + b]
            if (f < 0.0 and vb >= mu[b] * vmax[b]) or (f > 0.0 and vb <= 0.0):
                f = 0.0
            out[b] -= f
        else:
            out[n_c] += f
        out[a] += f
    return np.array(out)


@pytest.mark.parametrize("seed", range(6))
def test_opening_flows_are_the_panels_bernoulli_sums_bit_for_bit(seed):
    """openings_flow (passes over the flow panels: look-ups, heads, vectorised square roots,
    sums in registers) against the panel-by-panel loop it replaced, bit for bit: three rooms
    (one full, one empty in some draws), shell panels into two of them and internal panels
    between them interleaved in runs, a tilted and moved ship, sea levels from a wave table
    that the panels overrun at both ends (the clamped look-up), panels above every level
    and a shallow-water room's panels (left to its advance: not summed here)."""
    from shipstab_cli.flooding import seam
    from shipstab_cli.flooding.flow import openings_flow
    from shipstab_cli.geometry.boxes import box_mesh

    rng = np.random.default_rng(seed)
    meshes = [box_mesh((10.0 * i, 10.0 * i + 10.0), (-5.0, 5.0), (-4.0, 2.0), 2.0)
              for i in range(3)]
    verts = np.concatenate([m.vertices for m in meshes])
    faces = np.concatenate([m.faces for m in meshes])
    vstart = np.cumsum([0] + [m.n_vertices for m in meshes])
    fstart = np.cumsum([0] + [m.n_faces for m in meshes])
    mu = np.array([0.95, 0.9, 1.0])
    vmax = np.array([m.volume() for m in meshes])
    n_p = 400
    pos = np.column_stack([rng.uniform(-5.0, 40.0, n_p), rng.uniform(-6.0, 6.0, n_p),
                           np.sort(rng.uniform(-4.0, 3.0, n_p))])
    run = np.repeat(np.arange(n_p // 4), 4)  # runs of four panels into the same room
    pa = (run % 3).astype(np.int64)
    pb = np.where(run % 5 == 0, (pa + 1) % 3, np.where(run % 7 == 0, (pa + 2) % 3, -1))
    area = rng.uniform(0.05, 0.1, n_p)
    cd = rng.uniform(0.5, 0.7, n_p)
    cell = -np.ones((n_p, 2), dtype=np.int64)
    cell[rng.choice(n_p, 30, replace=False), 0] = 0  # a shallow-water room's panels
    fl = seam.make_flood(verts, faces, vstart, fstart, mu, vmax, pos, area, cd, pa,
                         pb.astype(np.int64), np.zeros(3))
    fl = fl[:19] + (seam.flow_panels(pos, area, cd, pa, pb.astype(np.int64), cell, 3),)
    n_rows, ds, s0 = 20, 1.5, 5.0  # s of 5-33.5 m: the panels overrun both ends
    tab = np.ascontiguousarray(rng.normal(0.0, 0.8, (n_rows, 3)))
    eta_max = float(tab[:, 0].max())
    base = 12
    y = np.zeros(base + 4)
    y[0:3] = rng.uniform(-1.0, 1.0, 3)
    phi, theta = rng.uniform(-0.4, 0.4), rng.uniform(-0.05, 0.05)
    c, s = math.cos(phi), math.sin(phi)
    ct, st = math.cos(theta), math.sin(theta)
    rot = np.array([[ct, s * st, c * st], [0.0, c, -s], [-st, s * ct, c * ct]])
    y[base:base + 3] = mu * vmax * rng.uniform(0.1, 0.9, 3)
    fl[11][:] = rng.uniform(-2.0, 1.0, 3)
    if seed % 2:  # room 1 full with its level low (the sea and room 0 would flow in), room 2
        # empty with its level high (it would flow out): the stops
        y[base + 1] = mu[1] * vmax[1]
        y[base + 2] = 0.0
        fl[11][1:] = -2.0, 1.5
    # waves along +x (the panels overrun the table at both ends) or along −x (the low end)
    beta = rng.uniform(-0.5, 0.5) + (math.pi if seed % 3 == 2 else 0.0)
    args = (y, base, G, math.cos(beta), math.sin(beta), rot, tab, s0, 1.0 / ds, n_rows,
            eta_max)
    want = _panel_sums(*args, fl, cell)
    dy = np.full(base + 4, np.nan)
    openings_flow(y, dy, base, G, math.cos(beta), math.sin(beta), rot, tab, s0, 1.0 / ds,
                  n_rows, eta_max, fl)
    got = dy[base:]
    assert want[0] != 0.0 and want[3] != 0.0  # flows run (the draws are not all dry)
    if seed % 2:  # the stops bind: rooms 1 and 2 half full would take and give water
        y_free = y.copy()
        y_free[base + 1:base + 3] = 0.5 * mu[1:] * vmax[1:]
        free = _panel_sums(y_free, *args[1:], fl, cell)
        assert want[1] == want[2] == 0.0 and free[1] > 0.0 and free[2] < 0.0
    assert np.array_equal(got.view(np.uint64), want.view(np.uint64)), (got, want)
