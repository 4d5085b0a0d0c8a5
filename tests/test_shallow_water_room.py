"""Shallow-water floodwater coupled to the ship (issue 15): Torricelli filling, steady heel
against the quasi-static model, the centre-of-mass invariant, a rolling tank against linear
theory, mass balance through openings, and the case keys."""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pytest

from shipstab_cli.case import CaseError, load_case
from shipstab_cli.dynamics.model import RigidBody, Settings, Waves, run
from shipstab_cli.flooding import seam
from shipstab_cli.flooding.deck_grid import deck_grid
from shipstab_cli.flooding.model import flooding_model
from shipstab_cli.geometry.boxes import box_mesh
from shipstab_cli.geometry.ship import build_ship

G, RHO = 9.81, 1025.0

BOX = """\
schema_version: 1
name: {name}
hull:
  box: {{length: 100.0, breadth: 20.0, depth: 10.0}}
  panel_size: 2.5
loading:
  displacement: 10250.0
  lcg: 50.0
  kg: [{kg}]
  radii_of_gyration: {{roll: 7.0, pitch: 25.0, yaw: 25.0}}
compartments:
{rooms}
openings:
{openings}
hydrodynamics: {{radiation: none}}
"""


def _ship(tmp_path, name, rooms, openings, kg=6.0):
    p = Path(tmp_path) / f"{name}.yaml"
    p.write_text(BOX.format(name=name, kg=kg, rooms=rooms, openings=openings))
    case = load_case(p)
    s, _ = build_ship(case)
    g = s.g(kg)
    pose = s.intact().equilibrium(s.volume, g)
    body = RigidBody(s.hull.vertices, s.hull.faces, g, s.displacement_t * 1000.0,
                     s.radii_of_gyration)
    return s, body, pose


def _room(name, box, model, extra=""):
    return (f"  - {{name: {name}, box: {box}, permeability: 1.0, "
            f"floodwater: {{model: {model}{extra}}}}}")


def test_torricelli_filling_of_a_shallow_water_room(tmp_path):
    """The Torricelli test of test_flooding with the room as shallow water: √(h_out − h_in)
    falls linearly with slope Cd·A·√(2g)/(2 A_c) within 1 % (measured −0.53 %: the inflow
    piles up at the hole, whose cell level sets the flow), and the water on board equals the
    sea's inflow account to 1e-9 of it at every record."""
    s, body, pose = _ship(tmp_path, "torricelli", _room(
        "room_a", "{x: [45.0, 55.0], y: [-10.0, -2.0], z: [0.5, 8.0]}", "shallow-water"),
        "  - {name: hole, rectangle: {side: starboard, x: [49.0, 51.0], z: [0.5, 0.7]}, "
        "discharge_coefficient: 0.6}")
    f = flooding_model(s)
    assert f.models == ["shallow-water"]
    res = run(body, (pose.z_g, pose.phi, pose.theta), Waves.calm(),
              Settings(duration=600, captive=True, ramp=0.0), flooding=f)
    t = res.series["t_s"]
    vol = res.series["water_room_a_t"] * 1000.0 / RHO
    level = 0.5 + vol / 80.0
    draft = 6.0 - pose.z_g
    ok = (level > 0.8) & (level < draft - 0.5)
    slope = np.polyfit(t[ok], np.sqrt(draft - level[ok]), 1)[0]
    assert -slope == pytest.approx(0.6 * 0.4 * math.sqrt(2 * G) / (2 * 80.0), rel=0.01)
    # (the room starts dry; a record shows the layer after its advance over the next step,
    # whose exchanges are booked in the inflow account at the same time)
    np.testing.assert_allclose(vol, res.series["inflow_sea_m3"], rtol=0, atol=1e-9 * vol[-1])


def test_two_shallow_water_rooms_fill_each_through_its_own_hole(tmp_path):
    """Two Torricelli rooms side by side, both in shallow water, each with its own hole: each
    fills at the one-room rate (slope within 1 %): every panel is exchanged once per step,
    however many shallow-water rooms the ship has."""
    rooms = "\n".join([
        _room("room_a", "{x: [35.0, 45.0], y: [-10.0, -2.0], z: [0.5, 8.0]}", "shallow-water"),
        _room("room_b", "{x: [55.0, 65.0], y: [-10.0, -2.0], z: [0.5, 8.0]}", "shallow-water"),
    ])
    openings = "\n".join(
        f"  - {{name: hole_{n}, rectangle: {{side: starboard, x: [{x - 1}, {x + 1}], "
        f"z: [0.5, 0.7]}}, discharge_coefficient: 0.6}}" for n, x in (("a", 40.0), ("b", 60.0)))
    s, body, pose = _ship(tmp_path, "two", rooms, openings)
    res = run(body, (pose.z_g, pose.phi, pose.theta), Waves.calm(),
              Settings(duration=600, captive=True, ramp=0.0), flooding=flooding_model(s))
    t = res.series["t_s"]
    draft = 6.0 - pose.z_g
    for name in ("room_a", "room_b"):
        level = 0.5 + res.series[f"water_{name}_t"] * 1000.0 / RHO / 80.0
        ok = (level > 0.8) & (level < draft - 0.5)
        slope = np.polyfit(t[ok], np.sqrt(draft - level[ok]), 1)[0]
        assert -slope == pytest.approx(0.6 * 0.4 * math.sqrt(2 * G) / (2 * 80.0), rel=0.01)


@pytest.mark.parametrize("heel", [5.0, 10.0, 20.0])
def test_steady_heel_matches_the_quasi_static_room(tmp_path, heel):
    """A captive ship held at a heel, a deck-like room (80 x 8 x 6 m) filling through a hole
    at its floor: once the transient has died out (volume steady to 1e-3 over the last 100 s)
    the shallow-water room's volume, centroid and heeling moment equal the quasi-static
    room's within 1 % (measured: volume −0.1 %, moment −0.19 % at 20°)."""
    out = {}
    for model in ("quasi-static", "shallow-water"):
        s, body, pose = _ship(tmp_path, "heel", _room(
            "deck", "{x: [10.0, 90.0], y: [-10.0, -2.0], z: [4.0, 10.0]}", model),
            "  - {name: hole, rectangle: {side: starboard, x: [47.0, 53.0], z: [4.0, 5.0]}, "
            "discharge_coefficient: 0.6}")
        res = run(body, (pose.z_g, pose.phi, pose.theta), Waves.calm(),
                  Settings(duration=600.0, captive=True, ramp=0.0, capsize_roll_deg=80.0,
                           capsize_mean_heel_deg=80.0),
                  flooding=flooding_model(s), initial_heel_deg=heel)
        S = res.series
        v = S["water_deck_t"]
        late = S["t_s"] > S["t_s"][-1] - 100.0
        assert np.ptp(v[late]) <= 1e-3 * v[-1], model
        r = np.array([S[f"water_deck_{a}_m"][-1] for a in "xyz"]) - body.g_body
        phi = math.radians(heel)
        arm = r[1] * math.cos(phi) - r[2] * math.sin(phi)  # earth y from G
        out[model] = (v[-1], r, v[-1] * arm)
    (vq, rq, mq), (vs, rs, ms) = out["quasi-static"], out["shallow-water"]
    assert vs == pytest.approx(vq, rel=0.01)
    assert np.abs(rs - rq).max() <= 0.01 * 8.0
    assert ms == pytest.approx(mq, rel=0.01)


def _free_box(tmp_path, dt):
    s, body, pose = _ship(tmp_path, "free", _room(
        "deck", "{x: [10.0, 90.0], y: [-10.0, 10.0], z: [6.0, 9.5]}", "shallow-water"),
        "  - {name: vent, rectangle: {side: starboard, x: [49.0, 51.0], z: [9.3, 9.5]}, "
        "discharge_coefficient: 0.6}", kg=5.0)
    f = flooding_model(s)
    f.water0[:] = 80.0 * 20.0 * 0.4
    res = run(body, (pose.z_g, pose.phi, pose.theta), Waves.calm(),
              Settings(duration=100.0, time_step=dt, ramp=0.0, spring_period=0.0,
                       yaw_spring_period=0.0, record_hz=1.0 / dt),
              flooding=f, initial_heel_deg=10.0)
    return body, res.series


def _rotation(phi, theta, psi):
    cf, sf, ct, st, cp, sp = (np.cos(phi), np.sin(phi), np.cos(theta), np.sin(theta),
                              np.cos(psi), np.sin(psi))
    r = np.empty((phi.size, 3, 3))
    r[:, 0] = np.stack([cp * ct, cp * st * sf - sp * cf, cp * st * cf + sp * sf], 1)
    r[:, 1] = np.stack([sp * ct, sp * st * sf + cp * cf, sp * st * cf - cp * sf], 1)
    r[:, 2] = np.stack([-st, ct * sf, ct * cf], 1)
    return r


def test_ship_and_sloshing_water_keep_their_centre_of_mass(tmp_path):
    """Calm water, no radiation, damping or heading lines: the horizontal forces on the ship
    are the deck water's alone. Released at 10° heel with 656 t of water at rest piled on
    the low side of a 20 m-wide deck, the ship rolls (16° range) and sways (0.8 m) while the
    water runs across (13 m of its centroid): the horizontal centre of mass of ship + water
    stays fixed to 1e-6 m over 100 s (measured 2.3e-7 m at dt 0.1 s, 1.5e-8 m at 0.05 s)."""
    body, S = _free_box(tmp_path, 0.1)
    ms, mw = body.mass, S["water_deck_t"] * 1000.0
    rot = _rotation(*(np.radians(S[k]) for k in ("roll_deg", "pitch_deg", "yaw_deg")))
    rc = np.stack([S[f"water_deck_{a}_m"] for a in "xyz"], 1) - body.g_body
    we = np.einsum("nij,nj->ni", rot, rc)
    assert np.ptp(we[:, 1]) > 10.0 and np.ptp(S["roll_deg"]) > 10.0  # it did move
    for d, key in ((0, "x_m"), (1, "y_m")):
        com = (ms * S[key] + mw * (S[key] + we[:, d])) / (ms + mw)
        assert np.abs(com - com[0]).max() <= 1e-6


def _tank_moment(omega_nd, b=10.0, h=0.4, l=2.0, cell=0.5, phia_deg=0.5, periods=30,
                 n_per=100):
    """A tank b wide, l long, water h deep, rolled as φa sin ωt about the floor's centre
    line (Ω = ω √(b/g)), through the floodwater seam as the kernel calls it: the first
    harmonic of the water's roll moment on the tank over the last 10 periods, as
    K/(ρ g l b³ φa), and its lag behind φ (deg)."""
    mesh = box_mesh((0.0, l), (-b / 2, b / 2), (0.0, 2.0), 5.0)
    gr = deck_grid(mesh, cell)
    gb = np.array([l / 2, 0.0, 0.0])
    layers = [(0, gr.nx, gr.ny, gr.dx, gr.dy, gr.act, gr.cx - gb[0], gr.cy - gb[1],
               gr.bed - gb[2], 0.0)]
    e, ei = np.zeros(0), np.zeros(0, np.int64)
    fl = seam.make_flood(mesh.vertices - gb, mesh.faces, np.array([0, mesh.n_vertices]),
                         np.array([0, mesh.n_faces]), np.array([1.0]),
                         np.array([mesh.volume()]), np.zeros((0, 3)), e, e, ei, ei,
                         np.array([0.0]), layers)
    w = omega_nd * math.sqrt(G / b)
    period = 2 * math.pi / w
    dt = period / n_per
    phia = math.radians(phia_deg)
    y = np.zeros(14)
    y[12] = b * l * h
    dprev, dy, fh, amat, tab = np.zeros(14), np.zeros(14), np.zeros(6), np.zeros((6, 6)), \
        np.zeros((2, 2))
    seam.flood_start(y, 12, np.eye(3), RHO, G, fl)

    def motion(t):  # amplitude ramped up over 10 periods
        a = phia * 0.5 * (1 - math.cos(math.pi * min(t / (10 * period), 1.0)))
        return a * math.sin(w * t), a * w * math.cos(w * t), -a * w * w * math.sin(w * t)

    def rot(phi):
        c, s = math.cos(phi), math.sin(phi)
        return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])

    ts, mx = [], []
    for n in range(periods * n_per):
        t = n * dt
        y[3], y[9], dprev[9] = motion(t)
        seam.flood_advance(t, dt, y, 12, dprev, RHO, G, 1.0, 0.0, rot(y[3]), tab, 0.0, 1.0, 2,
                           0.0, fl)
        tm = t + 0.5 * dt
        y[3], y[9], acc = motion(tm)
        r = rot(y[3])
        fh[:] = 0.0
        seam.flood_stage(tm, y, dy, 12, RHO, G, 1.0, 0.0, r, tab, 0.0, 1.0, 2, 0.0, fl, fh)
        amat[:] = 0.0
        seam.flood_mass(y, 12, RHO, r, fl, amat)
        ts.append(tm)
        mx.append((r.T @ fh[3:6])[0] - amat[3, 3] * acc)  # weight + flow − rigid inertia
    ts, mx = np.array(ts), np.array(mx)
    late = ts > (periods - 10) * period
    s_, c_ = np.sin(w * ts[late]), np.cos(w * ts[late])
    a_s = np.sum(mx[late] * s_) / np.sum(s_ * s_)
    a_c = np.sum(mx[late] * c_) / np.sum(c_ * c_)
    return math.hypot(a_s, a_c) / (RHO * G * l * b ** 3 * phia), math.degrees(
        math.atan2(-a_c, a_s))


def _linear_tank(omega_nd, b=10.0, h=0.4, zbar=0.2):
    """Linear shallow-water theory of a rolling tank (the forced standing wave of
    u_t + g η_y = −g φ + z̄ φ̈ between walls, η̂ ∝ sin ky / cos(kb/2)): K/(ρ g l b³ φa) =
    (1 + Ω² z̄/b)·[(tan θ − θ)/(4θ³) + (h/b)(z̄/b) tan θ/θ], θ = Ω/(2√(h/b)), z̄ the water's
    mid-depth above the roll axis; static limit 1/12 + h z̄/b² (the free-surface moment and
    the layer's weight). Negative: in antiphase with φ."""
    th = omega_nd / (2 * math.sqrt(h / b))
    return (1 + omega_nd ** 2 * zbar / b) * ((math.tan(th) - th) / (4 * th ** 3)
                                             + (h / b) * (zbar / b) * math.tan(th) / th)


@pytest.mark.parametrize("omega_nd", [0.05, 0.3, 0.4, 0.8])
def test_rolling_tank_moment_against_linear_theory(omega_nd):
    """A 10 m tank with 0.4 m of water (h/b = 0.04, first resonance Ω₀ = π√(h/b) = 0.628)
    rolled by 0.5° about its floor: the roll moment of the layer within 2 % of linear
    theory and in phase (below Ω₀) or antiphase (above) within 5°, at frequencies away from
    the resonances. Measured at 0.25 m cells (ratio to theory, lag): Ω 0.05 1.000 0°, 0.2
    1.000 0.1°, 0.3 1.000 0.2°, 0.4 1.002 0.3°, 0.5 1.149 7°, 0.55 0.959 35°, 0.6 0.396 63°,
    0.7 0.987 124°, 0.8 0.995 180°, 1.0 0.90 180°, 1.2 0.78 180° — near Ω₀ the numerical
    damping bounds the peak; above 1.5 Ω₀ the model's moment falls short of this theory
    (converged in the cell size: 0.898 and 0.781 at 0.125 m), which omits, among others, the
    vertical inertia of the columns moving with the floor (ρ h b³/12 · ω²φ, 5-16 % of the
    moment there). No published measurement of this case was found (closing note)."""
    k = _linear_tank(omega_nd)
    amp, lag = _tank_moment(omega_nd)
    assert amp == pytest.approx(abs(k), rel=0.02)
    assert abs(lag - (0.0 if k > 0 else 180.0)) <= 5.0


def test_two_shallow_water_rooms_exchange_water_without_loss(tmp_path):
    """Two shallow-water rooms joined by a door, one full, one dry, and a quasi-static room
    with a door to the second: the water moves between them and the total stays to 1e-9."""
    rooms = "\n".join([
        _room("room_a", "{x: [40.0, 50.0], y: [-10.0, 10.0], z: [1.0, 4.0]}", "shallow-water"),
        _room("room_b", "{x: [50.0, 60.0], y: [-10.0, 10.0], z: [1.0, 4.0]}", "shallow-water"),
        _room("room_c", "{x: [60.0, 70.0], y: [-10.0, 10.0], z: [1.0, 4.0]}", "quasi-static"),
    ])
    openings = "\n".join([
        "  - {name: door, between: [room_a, room_b], rectangle: {x: 50.0, y: [-1.0, 1.0], "
        "z: [1.0, 2.0]}, discharge_coefficient: 0.6}",
        "  - {name: door2, between: [room_b, room_c], rectangle: {x: 60.0, y: [-1.0, 1.0], "
        "z: [1.0, 2.0]}, discharge_coefficient: 0.6}",
    ])
    s, body, pose = _ship(tmp_path, "doors", rooms, openings)
    f = flooding_model(s)
    assert f.models == ["shallow-water", "shallow-water", "quasi-static"]
    f.water0[:] = [200.0 * 1.5, 0.0, 0.0]
    res = run(body, (pose.z_g, pose.phi, pose.theta), Waves.calm(),
              Settings(duration=300.0, captive=True, ramp=0.0), flooding=f)
    S = res.series
    total = sum(S[f"water_room_{c}_t"] for c in "abc")
    assert S["water_room_b_t"][-1] > 10.0 and S["water_room_c_t"][-1] > 10.0
    assert np.abs(total - total[0]).max() <= 1e-9 * total[0]


BAD = [
    ("{model: sloshing}", "compartments[0] 'deck'.floodwater.model", "must be one of"),
    ("{model: shallow-water, cell_size: 0}", "compartments[0] 'deck'.floodwater.cell_size", "> 0"),
    ("{model: shallow-water, cell_size: 50}", "compartments[0] 'deck'.floodwater.cell_size",
     "larger than the room"),
    ("{model: shallow-water, friction: -1}", "compartments[0] 'deck'.floodwater.friction", ">= 0"),
    ("{model: quasi-static, cell_size: 1.0}", "compartments[0] 'deck'.floodwater.cell_size",
     "only used with model: shallow-water"),
]


@pytest.mark.parametrize("floodwater, path, message", BAD)
def test_bad_floodwater_keys_are_input_errors(tmp_path, floodwater, path, message):
    """Unknown model, cell_size ≤ 0 or larger than the room, negative friction, keys of the
    other model: an input error naming the file, line, YAML path (and the compartment), exit
    status 2 from the CLI, no traceback."""
    from click.testing import CliRunner

    from shipstab_cli.cli import main

    p = Path(tmp_path) / "bad.yaml"
    p.write_text(BOX.format(
        name="bad", kg=6.0,
        rooms=f"  - {{name: deck, box: {{x: [40.0, 60.0], y: [-10.0, 10.0], z: [8.0, 10.0]}}, "
              f"floodwater: {floodwater}}}",
        openings="  - {name: hole, rectangle: {side: starboard, x: [49.0, 51.0], "
                 "z: [8.5, 9.0]}}"))
    with pytest.raises(CaseError) as info:
        build_ship(load_case(p))
    text = str(info.value)
    assert path in text and message in text and "bad.yaml:" in text
    r = CliRunner().invoke(main, ["validate", str(p)])
    assert r.exit_code == 2 and "Traceback" not in r.output


def test_a_deep_shallow_water_room_gets_a_warning(tmp_path):
    """Mean depth over a tenth of the plan's length: a warning naming the compartment."""
    p = Path(tmp_path) / "deep.yaml"
    p.write_text(BOX.format(
        name="deep", kg=6.0,
        rooms="  - {name: tank, box: {x: [45.0, 55.0], y: [-10.0, 0.0], z: [0.5, 8.0]}, "
              "floodwater: {model: shallow-water}}",
        openings="  - {name: hole, rectangle: {side: starboard, x: [49.0, 51.0], "
                 "z: [0.5, 0.7]}}"))
    _, warnings = build_ship(load_case(p))
    assert any("'tank'" in str(w) and "deep" in str(w) for w in warnings)


if __name__ == "__main__":  # the rolling-tank table of the docstring
    for om in (0.05, 0.2, 0.3, 0.4, 0.5, 0.55, 0.6, 0.7, 0.8, 1.0, 1.2):
        a, lag = _tank_moment(om, cell=float(sys.argv[1]) if len(sys.argv) > 1 else 0.25)
        print(f"{om:4.2f} {a / abs(_linear_tank(om)):6.3f} {lag:6.1f}")


def test_simulate_writes_deck_snapshots_and_plot_draws_them(tmp_path):
    """``simulate --timeseries RUN --deck-snapshots DECK`` on a ship with a shallow-water
    room: DECK has the documented columns, six instants (largest roll, final, four evenly
    spaced), and its final depths hold the run's final water (μ A Σ h to 1e-9); ``plot RUN``
    draws the run and the deck figures. A case without a shallow-water room is refused."""
    import pyarrow.parquet as pq
    from click.testing import CliRunner

    from shipstab_cli.cli import main

    room = _room("deck", "{x: [40.0, 60.0], y: [-10.0, 10.0], z: [0.5, 4.0]}",
                 "shallow-water")
    p = Path(tmp_path) / "deck.yaml"
    p.write_text(BOX.format(name="deck", kg=6.0, rooms=room, openings=(
        "  - {name: hole, rectangle: {side: starboard, x: [49.0, 51.0], z: [0.5, 1.0]}, "
        "discharge_coefficient: 0.6}")).replace("hydrodynamics: {radiation: none}",
                                                "hydrodynamics: {radiation: none}\n"
                                                "simulation: {start: intact}"))
    run_p, deck_p = Path(tmp_path) / "run.parquet", Path(tmp_path) / "deck_snap.parquet"
    r = CliRunner().invoke(main, ["simulate", str(p), "--kg", "6", "--regular-height", "1",
                                  "--period", "8", "--duration", "60", "--timeseries",
                                  str(run_p), "--deck-snapshots", str(deck_p)])
    assert r.exit_code == 0, r.output
    deck = pq.read_table(deck_p, use_threads=False).to_pandas(use_threads=False)
    assert list(deck.columns) == ["instant", "t_s", "roll_deg", "room", "i", "j", "x_m", "y_m",
                                  "floor_z_m", "depth_m"]
    assert deck["instant"].nunique() == 6 and {"largest_roll", "final"} <= set(deck["instant"])
    assert (deck["depth_m"] >= 0.0).all()
    series = pq.read_table(run_p, use_threads=False).to_pandas(use_threads=False)
    final = deck[deck["instant"] == "final"]
    cell = 2.0  # 20 m breadth / 10
    assert final["depth_m"].sum() * cell * cell == pytest.approx(
        series["water_deck_t"].iloc[-1] * 1000.0 / RHO, rel=1e-9)
    r = CliRunner().invoke(main, ["plot", str(run_p)])
    assert r.exit_code == 0, r.output
    assert run_p.with_suffix(".png").is_file() and deck_p.with_suffix(".png").is_file()
    q = Path(tmp_path) / "qs.yaml"
    q.write_text(p.read_text().replace("model: shallow-water", "model: quasi-static"))
    r = CliRunner().invoke(main, ["simulate", str(q), "--kg", "6", "--duration", "10",
                                  "--deck-snapshots", str(Path(tmp_path) / "x.parquet")])
    assert r.exit_code == 2 and "shallow-water" in r.output and "Traceback" not in r.output


def test_opening_groups_above_the_sea_change_nothing(monkeypatch):
    """The vehicle deck's exchange passes over a whole group of opening panels whose box
    stands above the sea and above the water of the cells its room's sea panels meet
    (:func:`seam.panel_groups`; each of its panels would carry exactly 0): the Ro-Ro's Res.14
    opening (617 panels, 455 into the deck in rows of 8 of one height) in an Hs 3 m beam
    sea, 150 s from its damaged equilibrium with the deck taking water, gives the same
    series bit for bit as with the panels looked at one by one (measured: the deck's
    exchange 3.4 → 1.1 % of a damaged Ro-Ro run's time, perf)."""
    from shipstab_cli.dynamics.simulate import prepare, run_case

    case = load_case(Path(__file__).resolve().parents[1] / "cases" / "roro_ntua.yaml")
    case = case.model_copy(update={
        "hydrodynamics": case.hydrodynamics.model_copy(update={"radiation": "none"})})
    ship, _ = build_ship(case)
    prep = prepare(case, ship, 6.5)
    fl = prep.flooding
    deck = fl.names.index("vehicle_deck")
    pan_cell = np.where(fl.into == deck, 0, -1)[:, None] * np.ones(2, np.int64)
    room_model = -np.ones(len(fl.names), np.int64)
    room_model[deck] = 0
    groups, boxes, _, _ = seam.panel_groups(fl.panels, fl.into, fl.other, pan_cell,
                                            room_model, 1)
    sea = (groups[:, 2] == 0) & (groups[:, 3] == 1)
    assert np.sum(groups[sea, 1] - groups[sea, 0]) == 455 and sea.sum() >= 455 / 8
    assert np.all(boxes[sea, 5] == 0.0)  # each group one row of the opening

    def series():
        res, row = run_case(case, ship, 6.5, hs=3.0, tp=4.0 * 3.0 ** 0.5, index=1,
                            prepared=prep, duration=150.0)
        return res.series, row

    grouped, row = series()
    assert grouped["water_vehicle_deck_t"][-1] > 10.0  # the deck took water

    original = seam.panel_groups

    def one_by_one(*args):
        g, _, c0, c1 = original(*args)
        rows = [(q, q + 1, g[i, 2], 0) for i in range(g.shape[0]) for q in range(g[i, 0],
                                                                                g[i, 1])]
        return np.array(rows, np.int64).reshape(-1, 4), np.zeros((len(rows), 6)), c0, c1

    monkeypatch.setattr(seam, "panel_groups", one_by_one)
    plain, row2 = series()
    assert row2["outcome"] == row["outcome"]
    for k in grouped:
        assert np.array_equal(np.asarray(grouped[k]), np.asarray(plain[k]), equal_nan=True), k
