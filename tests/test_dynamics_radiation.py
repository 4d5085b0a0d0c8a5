"""Time domain with radiation from a real (small) Capytaine database: box barge decays and
regular-wave responses against linear theory (issue 4)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from shipstab_cli.dynamics.model import RigidBody, Settings, Waves, run
from shipstab_cli.dynamics.simulate import radiation_from_database, radiation_warnings
from shipstab_cli.geometry.boxes import box_mesh
from shipstab_cli.hydrodynamics.bem import wetted_mesh
from shipstab_cli.hydrodynamics.database import get_database
from shipstab_cli.hydrodynamics.retardation import retardation_kernel
from shipstab_cli.hydrostatics.equilibrium import Hull, condition

RHO, G = 1025.0, 9.81
V = 10_000.0
MASS = RHO * V
KXX = 7.0


@pytest.fixture(scope="module")
def barge(tmp_path_factory):
    """Box 100 × 20 × 10 m at T = 5 m, KG 6 m; BEM on the 2.5 m-panel wetted mesh, 40 ω."""
    mesh = box_mesh((0.0, 100.0), (-10.0, 10.0), (0.0, 10.0), 2.5)
    g = np.array([50.0, 0.0, 6.0])
    hull = Hull(mesh)
    pose = hull.equilibrium(V, g)
    cond = condition(hull, V, g, pose)
    wm = wetted_mesh(box_mesh((0.0, 100.0), (-10.0, 10.0), (0.0, 10.0), 2.5), g, pose.z_g,
                     pose.phi, pose.theta)
    db = get_database(wm.vertices, wm.faces, np.linspace(0.1, 2.0, 40), [90.0], RHO, G,
                      math.inf, np.array([0.0, 0.0, pose.z_g]), progress=False,
                      cache_dir=tmp_path_factory.mktemp("hydrodb"))
    rad, report = radiation_from_database(db)
    body = RigidBody(mesh.vertices, mesh.faces, g, MASS, (KXX, 25.0, 25.0))
    return body, pose, cond, db, rad, report


def test_pairs_left_out_of_the_memory_are_named_in_a_warning(barge):
    """At a 0.4-s step the memory poles' bound (RK4_MEMORY_RADIUS / dt = 5 rad/s) leaves the
    barge's sway–roll retardation fit above its tolerance (L2 0.025 > 0.02, measured), so the
    pair is left out of the memory: one warning names it (both orders share one fit) and the
    bound; at the default step every pair is fitted and nothing is said."""
    _, _, _, db, _, report = barge
    assert radiation_warnings(report) == []
    rad, rep = radiation_from_database(db, 0.4)
    w = radiation_warnings(rep)
    assert len(w) == 1 and "Sway-Roll" in w[0] and "5 rad/s" in w[0], w
    # no state of the memory maps a sway velocity to a roll moment, or roll to sway
    sway_in, roll_in = rad.b[:, 1] != 0.0, rad.b[:, 3] != 0.0
    assert not np.any(rad.c[3, sway_in]) and not np.any(rad.c[1, roll_in])
    assert np.any(rad.c[3, roll_in]) and np.any(rad.c[1, sway_in])  # roll–roll, sway–sway kept
    # what `simulate --json` and api.simulate return: the warnings under "model", if any
    from types import SimpleNamespace

    from shipstab_cli.api import json_output
    assert json_output({}, SimpleNamespace(info={"x": 1}, warnings=w))["model"] == {
        "x": 1, "warnings": w}
    assert json_output({}, SimpleNamespace(info={"x": 1}, warnings=[]))["model"] == {"x": 1}


def crossings(t: np.ndarray, x: np.ndarray) -> np.ndarray:
    i = np.nonzero((x[:-1] < 0) & (x[1:] >= 0))[0]
    return t[i] - x[i] * (t[i + 1] - t[i]) / (x[i + 1] - x[i])


def peaks(x: np.ndarray) -> np.ndarray:
    return x[1:-1][(x[1:-1] > x[:-2]) & (x[1:-1] > x[2:])]


def test_radiation_model_is_state_space_and_stable(barge):
    *_, rad, report = barge
    assert report["method"] == "state-space"
    assert np.all(np.linalg.eigvals(rad.a).real < 0)


def test_heave_decay_period_matches_linear_cummins(barge):
    """Released 0.2 m low: the nonlinear time domain against the linear Cummins equation
    (m + A∞) z̈ + ∫K33(τ) ż(t − τ) dτ + C33 z = 0 integrated with the tabulated K33(t)
    (direct convolution — independent of the state-space fit). Mean period of the first three
    cycles within 2 %. (The box's heave is ~13 % critically damped with a steep A33(ω), so the
    undamped formula ω² = C33/(m + A33(ω)) would not describe the decay.)"""
    body, pose, _, db, rad, _ = barge
    r = run(body, (pose.z_g - 0.2, pose.phi, pose.theta), Waves.calm(),
            Settings(duration=40, ramp=0.0), rad)
    tc = crossings(r.series["t_s"], r.series["z_m"] - pose.z_g)
    t_td = (tc[3] - tc[0]) / 3.0
    t_k, k = retardation_kernel(db.omega, db.damping, t_max=40.0, dt=0.01)
    k33 = k[:, 2, 2]
    c33 = RHO * G * 2000.0
    m_inf = MASS + db.added_mass_inf[2, 2]
    dt, n = 0.01, 4000
    z = np.zeros(n)
    v = np.zeros(n)
    z[0] = -0.2
    for i in range(n - 1):  # semi-implicit Euler, trapezoid memory integral
        m = min(i + 1, k33.size)
        hist = v[i::-1][:m]
        mem = dt * (np.dot(k33[:m], hist) - 0.5 * (k33[0] * hist[0] + k33[m - 1] * hist[-1]))
        v[i + 1] = v[i] + dt * (-c33 * z[i] - mem) / m_inf
        z[i + 1] = z[i] + dt * v[i + 1]
    tl = crossings(np.arange(n) * dt, z)
    t_lin = (tl[3] - tl[0]) / 3.0
    assert t_td == pytest.approx(t_lin, rel=0.02)


def test_roll_decay_period_matches_linear_theory(barge):
    """Roll coupled with free sway (the heading-line springs are far softer): ω² = C44 (m +
    A22) / ((m + A22)(I44 + A44) − A24²) at A(ω), iterated; decay period within 2 %."""
    body, pose, cond, db, rad, _ = barge
    r = run(body, (pose.z_g, pose.phi, pose.theta), Waves.calm(),
            Settings(duration=120, ramp=0.0), rad, initial_heel_deg=2.0)
    tc = crossings(r.series["t_s"], r.series["roll_deg"])
    t_td = float(np.mean(np.diff(tc[:8])))
    c44 = RHO * G * V * cond.gm_m
    i44 = MASS * KXX**2
    w = 2 * math.pi / t_td
    for _ in range(60):
        a = {(i, j): np.interp(w, db.omega, db.added_mass[:, i, j]) for i, j in
             ((1, 1), (3, 3), (1, 3))}
        w = math.sqrt(c44 * (MASS + a[1, 1]) / ((MASS + a[1, 1]) * (i44 + a[3, 3])
                                                 - a[1, 3] ** 2))
    assert t_td == pytest.approx(2 * math.pi / w, rel=0.02)


def test_prescribed_linear_roll_damping_is_recovered(barge):
    """Two decays, without and with a prescribed B44 (10 % of critical): the difference of
    the equivalent linear damping identified from the logarithmic decrement, B = 2 ζ ω (I44 +
    A44), equals the prescribed value within 5 %."""
    body, pose, cond, db, rad, _ = barge
    c44 = RHO * G * V * cond.gm_m
    i44 = MASS * KXX**2

    def identified(b44: float) -> float:
        r = run(body, (pose.z_g, pose.phi, pose.theta), Waves.calm(),
                Settings(duration=100, ramp=0.0, b44_linear=b44), rad, initial_heel_deg=2.0)
        x = r.series["roll_deg"]
        p = peaks(x)[:4]
        delta = float(np.mean(np.log(p[:-1] / p[1:])))
        zeta = delta / math.sqrt(4 * math.pi**2 + delta**2)
        w = 2 * math.pi / float(np.mean(np.diff(crossings(r.series["t_s"], x)[:4])))
        a44 = np.interp(w, db.omega, db.added_mass[:, 3, 3])
        return 2 * zeta * w * (i44 + a44) / math.sqrt(1 - zeta**2)

    w0 = math.sqrt(c44 / (i44 + np.interp(0.65, db.omega, db.added_mass[:, 3, 3])))
    b_presc = 0.1 * 2 * math.sqrt(c44 * c44 / w0**2)
    assert identified(b_presc) - identified(0.0) == pytest.approx(b_presc, rel=0.05)


def _steady_amplitude(t: np.ndarray, x: np.ndarray, w: float, t0: float) -> float:
    """Amplitude of the ω-harmonic of x over t ≥ t0 by least squares (mean removed)."""
    m = t >= t0
    basis = np.stack([np.cos(w * t[m]), np.sin(w * t[m]), np.ones(m.sum())], 1)
    c, *_ = np.linalg.lstsq(basis, x[m], rcond=None)
    return float(math.hypot(c[0], c[1]))


def _hull_force(body, pose, omega: float, amp: float, t: float) -> np.ndarray:
    """Earth-axis hydrostatic + Froude–Krylov force/moment about G of the time-domain kernel,
    ship held at its equilibrium, regular beam wave of amplitude ``amp`` at time t."""
    from shipstab_cli.dynamics import hull_pressure as HP  # noqa: N812
    from shipstab_cli.dynamics import kernel as K  # noqa: N812
    from shipstab_cli.dynamics.model import _Z_LEVELS, _depth_amp
    from shipstab_cli.waves import table as WT  # noqa: N812

    verts = np.ascontiguousarray(body.hull_vertices - body.g_body)
    w = Waves.regular(2 * amp, 2 * math.pi / omega, 90.0)
    zl = np.ascontiguousarray(_Z_LEVELS[:16])
    work = HP.make_work(verts.shape[0], 200, 1, zl.size)
    rot, table, cw, we, ws, wz, wp, p3, z3, poly, pp, fh, *_ = work
    K.rotation_matrix(pose.phi, pose.theta, 0.0, rot)
    pos = np.array([0.0, 0.0, pose.z_g])
    smin, smax = HP.place_vertices(verts, pos, rot, 0.0, 1.0, we, ws)
    n = int((smax - smin) / 0.25) + 2
    WT.wave_table(t, smin, 0.25, n, w.omega, w.wavenumber, w.phase, _depth_amp(w, zl), 1.0, cw,
                 table)
    HP.hull_forces(body.faces, pos, RHO, G, table, smin, 0.25, n, zl, we, ws, wz, wp, p3, z3,
                  poly, pp, fh)
    return fh.copy()


def exact_linear_fk(body, pose, omega: float) -> np.ndarray:
    """Linear Froude–Krylov force per unit amplitude, complex (6,), from the kernel's exact
    pressure integration at a tiny amplitude: X = [F(0) + i F(T/4) − (1 + i) F_static]/a."""
    a = 1e-4
    f0 = _hull_force(body, pose, omega, 0.0, 0.0)
    fr = _hull_force(body, pose, omega, a, 0.0)
    fi = _hull_force(body, pose, omega, a, 0.5 * math.pi / omega)
    return ((fr - f0) + 1j * (fi - f0)) / a


@pytest.mark.parametrize("omega", [0.5, 0.8, 1.0])
def test_froude_krylov_roll_moment_of_the_box_converges_to_the_closed_form(barge, omega):
    """Linear FK roll moment about G (z_G = 1 m above the waterline) of the box in beam seas,
    deep water, against the closed form M = ρga L [e^{−kT} ∫ y sin ky dy + 2 sin(kb)
    ∫(z − z_G) e^{kz} dz] (b = B/2). The kernel integrates a pressure linear over each
    triangle, so the error falls as (k h)²: on 2.5 m panels within 2.5 %, on 1.25 m panels
    within 0.7 % and at least 3× smaller. (Capytaine's centroid-quadrature FK is 10 % low on
    5 m panels and ~3 % on 2.5 m here: the bottom and side moments nearly cancel.)"""
    _, pose, *_ = barge
    k = omega**2 / G
    b, t, zg, length = 10.0, 5.0, pose.z_g, 100.0
    bottom = 2 * (math.sin(k * b) / k**2 - b * math.cos(k * b) / k) * math.exp(-k * t)
    iz = (-zg / k - 1 / k**2) - math.exp(-k * t) * ((-t - zg) / k - 1 / k**2)  # ∫(z−z_G)e^{kz}
    m_exact = abs(RHO * G * length * (bottom + 2 * math.sin(k * b) * iz))
    errors = []
    for panel in (2.5, 1.25):
        mesh = box_mesh((0.0, 100.0), (-10.0, 10.0), (0.0, 10.0), panel)
        body = RigidBody(mesh.vertices, mesh.faces, np.array([50.0, 0.0, 6.0]), MASS,
                         (KXX, 25.0, 25.0))
        errors.append(abs(abs(exact_linear_fk(body, pose, omega)[3]) / m_exact - 1.0))
    assert errors[0] < 0.025
    assert errors[1] < 0.007
    assert errors[1] < errors[0] / 3.0


@pytest.mark.parametrize("omega", [0.4, 0.5, 0.65, 0.8, 0.9])
def test_regular_beam_wave_response_matches_the_frequency_domain_rao(barge, omega):
    """Small regular beam waves (H = 0.4 m): steady heave and roll amplitudes of the nonlinear
    time domain within 5 % of Capytaine's frequency-domain RAO (its A, B, FK and diffraction
    interpolated to exactly ω, then solved), with the same viscous roll damping (10 % of
    critical) and heading-line springs, at five frequencies away from roll resonance
    (0.65 rad/s) and at it. (Measured: heave 0.97–1.00, roll 0.99 of the RAO; at 1.0 rad/s,
    not tested, heave is 5.4 % high and roll 3 % low on these 2.5 m panels.)"""
    from shipstab_cli.dynamics.simulate import diffraction_forces
    from shipstab_cli.hydrodynamics.rao import rao

    body, pose, cond, db, rad, _ = barge
    c44 = RHO * G * V * cond.gm_m
    i44 = MASS * KXX**2
    b44 = 0.1 * 2 * math.sqrt(c44 * (i44 + np.interp(0.65, db.omega, db.added_mass[:, 3, 3])))
    period = 2 * math.pi / omega
    s = Settings(duration=40 * period, ramp=5 * period, b44_linear=b44)
    waves = Waves.regular(0.4, period, heading_deg=90.0)
    r = run(body, (pose.z_g, pose.phi, pose.theta), waves, s, rad,
            diffraction_forces(db, waves))
    t = r.series["t_s"]
    heave_td = _steady_amplitude(t, r.series["z_m"], omega, 20 * period)
    roll_td = math.radians(_steady_amplitude(t, r.series["roll_deg"], omega, 20 * period))
    m = np.diag([MASS, MASS, MASS, i44, MASS * 25.0**2, MASS * 25.0**2])
    c = np.zeros((6, 6))
    c[2, 2] = RHO * G * cond.awp_m2
    c[3, 3] = c44
    c[4, 4] = RHO * G * V * cond.gml_m
    # the heading-line springs of Settings: surge/sway 120 s, yaw 40 s, 70 % of critical
    s_def = Settings()
    wn = 2 * math.pi / s_def.spring_period
    wy = 2 * math.pi / s_def.yaw_spring_period
    m_h = MASS + db.added_mass_inf[1, 1]
    izz = MASS * 25.0**2 + db.added_mass_inf[5, 5]
    c[0, 0] = c[1, 1] = m_h * wn**2
    c[5, 5] = izz * wy**2
    bv = np.zeros((6, 6))
    bv[3, 3] = b44
    bv[0, 0] = bv[1, 1] = 2 * s_def.spring_damping * m_h * wn
    bv[5, 5] = 2 * s_def.spring_damping * izz * wy
    # the database at exactly this ω (linear interpolation of the coefficients, not the RAO)
    fd = rao(_interp_database(db, omega), m, c, 90.0, bv)[0]
    assert heave_td == pytest.approx(0.2 * abs(fd[2]), rel=0.05)
    assert roll_td == pytest.approx(0.2 * abs(fd[3]), rel=0.05)


def _per_period_ranges(t: np.ndarray, x: np.ndarray, period: float, t0: float) -> np.ndarray:
    """Peak-to-peak of x in each whole wave period from t0 on."""
    n = int((t[-1] - t0) // period)
    return np.array([np.ptp(x[(t >= t0 + k * period) & (t < t0 + (k + 1) * period)])
                     for k in range(n)])


def test_damped_heading_lines_settle_the_regular_wave_response(barge):
    """Regular beam waves at 0.8 rad/s (above roll resonance, where a slow sway on the lines
    shifts the encounter frequency): with the default heading lines (ζ 0.7 of each mode's
    critical damping) the per-period roll range varies < 1 % (max/min − 1) over 20 periods
    from the documented settling time on (ramp + ln(100)/(ζ ω_n) of the slowest line,
    model.heading_line_settling_time: 5 periods + 126 s). With undamped lines (ζ = 0) the same
    window still varies by more than 1 % (measured 1.5 %): the damping is what settles it."""
    from shipstab_cli.dynamics.model import heading_line_settling_time
    from shipstab_cli.dynamics.simulate import diffraction_forces

    body, pose, cond, db, rad, _ = barge
    omega = 0.8
    period = 2 * math.pi / omega
    c44 = RHO * G * V * cond.gm_m
    b44 = 0.1 * 2 * math.sqrt(c44 * (MASS * KXX**2
                                     + np.interp(0.65, db.omega, db.added_mass[:, 3, 3])))
    waves = Waves.regular(0.4, period, heading_deg=90.0)
    diff = diffraction_forces(db, waves)
    variation = {}
    for zeta in (Settings().spring_damping, 0.0):
        s = Settings(ramp=5 * period, b44_linear=b44, spring_damping=zeta)
        settle = heading_line_settling_time(Settings(ramp=5 * period, b44_linear=b44))
        s.duration = settle + 21 * period
        r = run(body, (pose.z_g, pose.phi, pose.theta), waves, s, rad, diff)
        rng = _per_period_ranges(r.series["t_s"], r.series["roll_deg"], period, settle)
        assert rng.size == 20
        variation[zeta] = float(rng.max() / rng.min() - 1.0)
        print(f"heading lines zeta {zeta}: per-period roll range varies {variation[zeta]:.2e}")
    assert Settings().spring_damping == 0.7
    assert heading_line_settling_time(Settings(ramp=0.0)) == pytest.approx(
        math.log(100) / (0.7 * 2 * math.pi / 120.0))
    assert variation[0.7] < 0.01
    assert variation[0.0] > 0.01


def _interp_database(db, omega: float):
    import copy

    one = copy.copy(db)
    f = lambda arr: np.apply_along_axis(lambda c: np.interp(omega, db.omega, c), 0, arr)  # noqa: E731
    one.omega = np.array([omega])
    one.added_mass = f(db.added_mass)[None]
    one.damping = f(db.damping)[None]
    d = db.diffraction[0]
    one.diffraction = (f(d.real) + 1j * f(d.imag))[None, None]
    k = db.froude_krylov[0]
    one.froude_krylov = (f(k.real) + 1j * f(k.imag))[None, None]
    one.headings_deg = db.headings_deg[:1]
    return one


def test_default_time_step_converges_in_an_irregular_beam_sea(barge):
    """The default step (Settings, 0.1 s; Runge–Kutta–Nyström) against 0.05 and 0.025 s:
    JONSWAP Hs 3 m, Tp 9 s beam seas, 120 components, radiation memory (fitted for each step:
    its poles are bounded by RK4_MEMORY_RADIUS / dt), diffraction, 5 % critical roll damping,
    300 s. Heave, roll and
    sway of the default step stay within 1 % of the 0.025-s run's range (measured below), and
    0.05 s closer still. 0.2 s (the Ro-Ro example's step, with its memory fitted for 0.2 s)
    within 0.5 % (measured 0.17 %, 0.20 %, 0.30 %; 0.1 s: 0.05 %, 0.10 %, 0.05 %)."""
    from shipstab_cli.dynamics.simulate import diffraction_forces
    from shipstab_cli.waves.realisation import make_realisation, realisation_seed

    body, pose, cond, db, _, _ = barge
    assert Settings().time_step == 0.1
    real, _ = make_realisation("jonswap", 3.0, 9.0, 3.3, 120,
                               realisation_seed("dt-test", 3.0, 9.0, 0), 90.0)
    waves = Waves(np.array(real.omega), np.array(real.amplitude), np.array(real.phase),
                  np.array(real.wavenumber), 90.0)
    diff = diffraction_forces(db, waves)
    c44 = RHO * G * V * cond.gm_m
    b44 = 0.05 * 2 * math.sqrt(c44 * (MASS * KXX**2 + db.added_mass_inf[3, 3]))
    series = {}
    for dt in (0.2, 0.1, 0.05, 0.025):
        rad, _ = radiation_from_database(db, dt)
        r = run(body, (pose.z_g, pose.phi, pose.theta), waves,
                Settings(duration=300.0, time_step=dt, ramp=20.0, b44_linear=b44), rad, diff)
        assert r.outcome == "survive"
        s = r.series
        keep = np.isclose(np.mod(s["t_s"] + 1e-9, 0.1), 0.0, atol=1e-6)  # common 10 Hz samples
        series[dt] = {k: s[k][keep] for k in ("t_s", "z_m", "roll_deg", "y_m")}
    ref = series[0.025]
    assert np.allclose(series[0.1]["t_s"], ref["t_s"])
    for key in ("z_m", "roll_deg", "y_m"):
        scale = float(np.ptp(ref[key]))
        e1 = float(np.max(np.abs(series[0.1][key] - ref[key]))) / scale
        e2 = float(np.max(np.abs(series[0.05][key] - ref[key]))) / scale
        print(f"{key}: dt 0.1 {e1:.2e}, dt 0.05 {e2:.2e} of the range {scale:.3f}")
        assert e1 < 0.01
        assert e2 < e1
        n2 = series[0.2][key].size  # the 0.2-s run's samples are every other 10-Hz one
        assert np.allclose(series[0.2]["t_s"], ref["t_s"][::2][:n2])
        e0 = float(np.max(np.abs(series[0.2][key] - ref[key][::2][:n2]))) / scale
        print(f"{key}: dt 0.2 {e0:.2e}")
        assert e0 < 0.005
