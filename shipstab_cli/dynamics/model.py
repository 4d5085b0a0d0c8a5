"""Assemble the arrays of one realisation for the numba kernel, and run it.

Everything with names and units stays here; :func:`~shipstab_cli.dynamics.kernel.simulate`
sees only float64 arrays (design §2).

Heading lines (MSC.141(76) §4.2: the model drifts freely, kept in beam seas, "heading of
approximately 90°", by heading control lines): horizontal springs on surge and sway, in earth
axes at the CoG, with natural period ``spring_period`` (default 120 s: free drift, far above
every wave period), and a yaw spring of natural period ``yaw_spring_period`` (default 40 s:
still four times the damaged roll period and far above the wave periods, but stiff enough to
hold the heading within a few degrees — with 120 s the Ro-Ro example yawed up to 65° in Hs 2.5 m
before capsizing, a heading the test method does not allow). A period of 0 switches that spring
off. Case keys: ``simulation.heading_lines: {period, yaw_period, damping, yaw_damping}``.

Each spring mode is damped by ``spring_damping`` ζ (default **0.7**) of its own critical
damping (``yaw_spring_damping`` for yaw when given; :func:`heading_line_coefficients`), so that
a start-up transient on the lines dies out: a linear oscillator's envelope falls to 1 % in
``ln(100) / (ζ ω_n)`` (ζ < 1; :func:`heading_line_settling_time`), 126 s for the 120 s lines
at ζ = 0.7, 42 s for the 40 s yaw line. (Issue 16: at the former 20 % the DTMB 5415 in regular
beam waves at ω_m 4.69 and 5.00 kept a slow sway oscillation of 37–47 m peak to peak on the
lines that modulated the "steady" roll between 3° and 13° — likely the mean drift force
growing as the ship drifts down-wave and its encounter frequency falls toward the roll
resonance, a negative damping of the slow sway; at 0.7 it dies out.) The dashpot also acts at
the wave frequency, with 2 ζ ω_n / ω of the sway inertia force (10 % at ζ 0.7, T 120 s,
ω 0.7 rad/s).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..flooding.model import Flooding
from ..flooding.seam import no_flood
from . import kernel as K  # noqa: N812
from .hull_pressure import hull_order
from .radiation_memory import memory_model

OUTCOMES = {K.SURVIVE: "survive", K.CAPSIZE_ROLL: "capsize", K.CAPSIZE_MEAN_HEEL: "capsize",
            K.DIVERGED: "diverged", K.SINK: "capsize"}
CAPSIZE_MODES = {K.SURVIVE: "", K.CAPSIZE_ROLL: "roll", K.CAPSIZE_MEAN_HEEL: "mean_heel",
                 K.DIVERGED: "", K.SINK: "sink"}

# z′ levels (m below the stretched surface) of the dynamic-pressure table.
_Z_LEVELS = -np.array([0.0, 0.25, 0.5, 0.75, 1.0, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 7.5, 9.0,
                       11.0, 13.0, 16.0, 20.0, 25.0, 30.0, 40.0, 60.0])


@dataclass
class Waves:
    """Long-crested incident sea: components (n,) and heading (deg, design §4)."""

    omega: np.ndarray
    amplitude: np.ndarray
    phase: np.ndarray
    wavenumber: np.ndarray
    heading_deg: float = 90.0
    depth: float = math.inf

    @staticmethod
    def calm() -> Waves:
        e = np.zeros(0)
        return Waves(e, e, e, e)

    @staticmethod
    def regular(height: float, period: float, heading_deg: float = 90.0, g: float = 9.81,
                phase: float = 0.0) -> Waves:
        """One deep-water Airy component: η = (H/2) cos(k s − ω t + phase)."""
        w = 2 * math.pi / period
        return Waves(np.array([w]), np.array([height / 2]), np.array([phase]),
                     np.array([w * w / g]), heading_deg)


@dataclass
class Radiation:
    """A∞ (6, 6) and a state-space memory model (A (n, n), B (n, 6), C (6, n)), body axes."""

    added_mass_inf: np.ndarray = field(default_factory=lambda: np.zeros((6, 6)))
    a: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))
    b: np.ndarray = field(default_factory=lambda: np.zeros((0, 6)))
    c: np.ndarray = field(default_factory=lambda: np.zeros((6, 0)))


@dataclass
class RigidBody:
    """Mass properties and hull of one loading condition (SI, kg)."""

    hull_vertices: np.ndarray  # (n_v, 3) body axes, m (origin at AP/CL/baseline)
    faces: np.ndarray  # (n_f, 3)
    g_body: np.ndarray  # (3,) CoG in body axes, m
    mass: float  # kg
    radii: tuple[float, float, float]  # kxx, kyy, kzz, m
    rho: float = 1025.0
    gravity: float = 9.81

    def inertia(self) -> np.ndarray:
        k = np.asarray(self.radii, float)
        return np.diag(self.mass * k * k)


DEFAULT_TIME_STEP = 0.1
"""Default time step of the Runge–Kutta–Nyström scheme (:mod:`.kernel`), s full scale.
Verified against 0.05 and 0.025 s: an irregular beam sea with radiation and diffraction
(tests/test_dynamics_radiation.py: heave, roll, sway within 7.5e-4 of their range) and a
flooding transient (tests/test_flooding.py: floodwater within 1e-7 of its mass); the must-show
tests run at it. The memory poles are bounded for it (``retardation.RK4_MEMORY_RADIUS``: the
memory states take the RK4 weights)."""


@dataclass
class Settings:
    duration: float = 1800.0
    time_step: float = DEFAULT_TIME_STEP
    ramp: float = 30.0
    capsize_roll_deg: float = 30.0
    capsize_mean_heel_deg: float = 20.0
    capsize_window_s: float = 180.0
    b44_linear: float = 0.0  # N m s/rad
    b44_quadratic: float = 0.0  # N m s²/rad²
    spring_period: float = 120.0  # s, surge and sway; 0 = no heading lines
    yaw_spring_period: float = 40.0  # s; 0 = no yaw line
    spring_damping: float = 0.7  # fraction of critical of each spring mode
    yaw_spring_damping: float | None = None  # yaw's, when not spring_damping
    record_hz: float = 10.0
    captive: bool = False


@dataclass
class RunResult:
    outcome: str
    capsize_mode: str
    t_end: float
    max_abs_roll_deg: float
    mean_heel_final_deg: float
    series: dict[str, np.ndarray]
    deck: dict[str, np.ndarray] | None = None
    """Shallow-water deck snapshots (:func:`deck_table`), when asked for."""
    info: dict | None = None
    """The run's model constants (``Prepared.info`` of :mod:`.simulate`: roll damping and
    heading lines), set by ``run_case``; ``simulate --json`` prints them under ``"model"``."""
    warnings: list[str] = field(default_factory=list)
    """``Prepared.warnings`` of the run's loading condition, set by ``run_case``
    (``shipstab simulate`` prints them)."""

    @property
    def time_to_capsize_s(self) -> float:
        return self.t_end if self.outcome == "capsize" else math.nan


def _table_geometry(verts: np.ndarray, heading_deg: float, waves: Waves) -> tuple[float, int]:
    """Spacing (m) and size of the wave table along the propagation direction."""
    b = math.radians(heading_deg)
    yaw = math.radians(20.0)  # room for yaw drift
    half = float(np.max(np.abs(verts[:, 0]) * (abs(math.cos(b)) + math.sin(yaw))
                        + np.abs(verts[:, 1]) * (abs(math.sin(b)) + math.sin(yaw))
                        + np.abs(verts[:, 2]))) + 5.0
    kmax = float(waves.wavenumber.max()) if waves.wavenumber.size else 0.0
    # 12 points per shortest wavelength: linear interpolation error (k ds)²/8 ≤ 3.4 % of the
    # shortest component's amplitude (which carries little energy), 0.5 m at most.
    ds = 0.5 if kmax == 0.0 else min(0.5, 2 * math.pi / kmax / 12.0)
    return ds, int(math.ceil(2 * half / ds)) + 1


def _depth_amp(waves: Waves, z_levels: np.ndarray) -> np.ndarray:
    """a_i f_i(z′_l) with column 0 = a_i; f = e^{kz} (deep) or cosh k(z+h)/cosh kh."""
    k = waves.wavenumber[:, None]
    z = z_levels[None, :]
    if math.isinf(waves.depth):
        f = np.exp(k * z)
    else:
        h = waves.depth
        f = np.cosh(k * (np.maximum(z, -h) + h)) / np.cosh(k * h)
    return np.ascontiguousarray(np.concatenate([waves.amplitude[:, None],
                                                waves.amplitude[:, None] * f], axis=1).T)


def _pole_rate(a: np.ndarray) -> float:
    """max |λ| of the memory matrix A (n, n), 1/s. The fits' real modal form (1×1 blocks and
    2×2 blocks [[σ, ω], [−ω, σ]] on the diagonal) is read block by block; any other A goes
    through a full eigenvalue solve (tens of ms at n = 128, per run)."""
    n = a.shape[0]
    tri = np.diag(np.diag(a)) + np.diag(np.diag(a, 1), 1) + np.diag(np.diag(a, -1), -1)
    if np.array_equal(tri, a):
        rate, k = 0.0, 0
        while k < n:
            if k + 1 < n and (a[k, k + 1] != 0.0 or a[k + 1, k] != 0.0):
                if k + 2 < n and (a[k + 1, k + 2] != 0.0 or a[k + 2, k + 1] != 0.0):
                    break  # not block-diagonal
                rate = max(rate, float(np.max(np.abs(np.linalg.eigvals(a[k:k + 2, k:k + 2])))))
                k += 2
            else:
                rate = max(rate, abs(float(a[k, k])))
                k += 1
        else:
            return rate
    return float(np.max(np.abs(np.linalg.eigvals(a))))


def _check_memory_step(rad: Radiation, dt: float) -> None:
    """Refuse a memory model that the time step dt cannot integrate (the memory states take
    the RK4 weights of the Nyström step, :mod:`.kernel`): an eigenvalue λ of the state-space A
    with λ·dt outside RK4's stability half-disc (radius 2.61) would grow without bound. Fit
    the memory for the step (``radiation_from_database(db, dt)``)."""
    if rad.a.size == 0:
        return
    rate = _pole_rate(rad.a)
    if rate * dt > 2.61:
        raise ValueError(
            f"radiation memory has a pole of {rate:.1f} rad/s: the memory states (RK4 weights)"
            f" at time_step {dt:g} s are "
            f"stable only below {2.61 / dt:.1f} rad/s; fit it with "
            f"radiation_from_database(db, time_step={dt:g})")


def heading_line_coefficients(mass: float, inertia_zz: float, added_mass_inf: np.ndarray,
                              settings: Settings) -> dict[str, dict[str, float]]:
    """Stiffness and damping of the heading-line springs (module docstring), per mode.

    Each spring mode is a linear oscillator of natural period T (``spring_period`` for surge
    and sway, ``yaw_spring_period`` for yaw; 0 = no spring) on the mode's rigid inertia plus
    its sway (resp. yaw) added inertia at infinite frequency, M = m + A∞22 (kg) or
    I = I_zz + A∞66 (kg m²)::

        ω_n = 2π / T,   k = M ω_n²,   c = 2 ζ M ω_n   (ζ = ``spring_damping``)

    k in N/m (N m/rad for yaw), c in N s/m (N m s/rad), ζ = ``yaw_spring_damping`` for yaw when
    given. Returns ``{"surge"|"sway"|"yaw": {"period_s", "stiffness", "damping",
    "fraction_of_critical", "settling_time_s"}}`` (settling: :func:`_settling_time`); a mode
    without a spring has 0 stiffness, damping and settling time. (Surge takes the sway inertia
    too: one spring for both horizontal lines, as before.)"""
    m_h = mass + float(added_mass_inf[1, 1])
    i_zz = inertia_zz + float(added_mass_inf[5, 5])
    zeta_yaw = (settings.spring_damping if settings.yaw_spring_damping is None
                else settings.yaw_spring_damping)
    out: dict[str, dict[str, float]] = {}
    for mode, period, inert, zeta in (("surge", settings.spring_period, m_h,
                                       settings.spring_damping),
                                      ("sway", settings.spring_period, m_h,
                                       settings.spring_damping),
                                      ("yaw", settings.yaw_spring_period, i_zz, zeta_yaw)):
        k = c = 0.0
        if period > 0:
            wn = 2 * math.pi / period
            k, c = inert * wn * wn, 2 * zeta * inert * wn
        out[mode] = {"period_s": float(period), "stiffness": k, "damping": c,
                     "fraction_of_critical": float(zeta) if period > 0 else 0.0,
                     "settling_time_s": _settling_time(period, zeta)}
    return out


def _settling_time(period: float, zeta: float) -> float:
    """1 % settling time (s) of a linear oscillator of natural period T (s) and damping ζ: the
    time its free response's envelope takes to fall to 1 %, ln(100)/(ζ ω_n) for ζ < 1 and
    ln(100)/(ω_n (ζ − √(ζ² − 1))) (the slow real root) for ζ ≥ 1; inf for ζ = 0, 0 without
    a spring (T = 0)."""
    if period <= 0:
        return 0.0
    if zeta <= 0:
        return math.inf
    wn = 2 * math.pi / period
    rate = zeta * wn if zeta < 1 else wn * (zeta - math.sqrt(zeta * zeta - 1.0))
    return math.log(100.0) / rate


def heading_line_settling_time(settings: Settings) -> float:
    """The documented settling time of the heading lines (s): the ramp plus the slowest spring
    mode's 1 % settling time (:func:`_settling_time`). A regular-wave run's per-period roll
    range is steady (< 1 % variation) after it when the roll's own transient has died too
    (tests/test_dynamics_radiation.py)."""
    zeta_yaw = (settings.spring_damping if settings.yaw_spring_damping is None
                else settings.yaw_spring_damping)
    return settings.ramp + max(_settling_time(settings.spring_period, settings.spring_damping),
                               _settling_time(settings.yaw_spring_period, zeta_yaw))


def run(
    body: RigidBody,
    start: tuple[float, float, float],
    waves: Waves,
    settings: Settings,
    radiation: Radiation | None = None,
    diffraction: np.ndarray | None = None,
    initial_heel_deg: float = 0.0,
    flooding: Flooding | None = None,
    deck_snapshots: int = 0,
) -> RunResult:
    """Integrate one realisation.

    start : (z_G, φ, θ) of the equilibrium pose (m, rad, rad) from the hydrostatics.
    diffraction : complex (n_comp, 6) force per component at the CoG in earth axes, N and N·m,
        amplitude included: F(t) = Re(X e^{iθ}), θ = k s_G − ω t + φ.
    deck_snapshots : this many evenly spaced snapshots of the shallow-water rooms' depths,
        besides those at the largest |roll| and at the end (RunResult.deck, :func:`deck_table`);
        0 with no shallow-water room: none.
    """
    rad = radiation or Radiation()
    _check_memory_step(rad, settings.time_step)
    m = body.mass
    inertia = body.inertia()
    mrb = np.zeros((6, 6))
    mrb[:3, :3] = m * np.eye(3)
    mrb[3:, 3:] = inertia
    m0 = np.ascontiguousarray(mrb + rad.added_mass_inf)
    # hull from G, body axes, in the kernel's vertex and face order (same mesh)
    verts, faces = hull_order(body.hull_vertices - body.g_body, body.faces)
    ds, n_s = _table_geometry(verts, waves.heading_deg, waves)
    hmax = float(np.ptp(body.hull_vertices[:, 2])) + 10.0
    # levels down to the deepest point the hull can reach (its whole height below the surface)
    keep = np.concatenate([[True], -_Z_LEVELS[1:] <= hmax])
    keep[np.argmax(~keep)] = True  # one level beyond, so every hull depth is bracketed
    z_levels = np.ascontiguousarray(_Z_LEVELS[keep])
    n_c = waves.omega.size
    depth_amp = _depth_amp(waves, z_levels) if n_c else np.zeros((z_levels.size + 1, 0))
    if diffraction is None:
        diff_re = np.zeros((n_c, 6))
        diff_im = np.zeros((n_c, 6))
    else:
        diff_re = np.ascontiguousarray(diffraction.real)
        diff_im = np.ascontiguousarray(diffraction.imag)
    s = settings
    b = math.radians(waves.heading_deg)
    lines = heading_line_coefficients(m, inertia[2, 2], rad.added_mass_inf, s)
    ks, cs = lines["sway"]["stiffness"], lines["sway"]["damping"]
    ky, cy = lines["yaw"]["stiffness"], lines["yaw"]["damping"]
    rec_every = max(1, int(round(1.0 / (s.record_hz * s.time_step))))
    par = np.zeros(K.N_PAR)
    par[K.P_RHO], par[K.P_G], par[K.P_MASS] = body.rho, body.gravity, m
    par[K.P_DT], par[K.P_DURATION], par[K.P_RAMP] = s.time_step, s.duration, s.ramp
    par[K.P_COSB], par[K.P_SINB], par[K.P_DS], par[K.P_NS] = math.cos(b), math.sin(b), ds, n_s
    par[K.P_CAP_ROLL] = math.radians(s.capsize_roll_deg)
    par[K.P_CAP_HEEL] = math.radians(s.capsize_mean_heel_deg)
    par[K.P_CAP_WINDOW] = s.capsize_window_s
    par[K.P_B44_LIN], par[K.P_B44_QUAD] = s.b44_linear, s.b44_quadratic
    par[K.P_K_SURGE] = par[K.P_K_SWAY] = ks
    par[K.P_K_YAW] = ky
    par[K.P_C_SURGE] = par[K.P_C_SWAY] = cs
    par[K.P_C_YAW] = cy
    par[K.P_REC_EVERY] = rec_every
    par[K.P_DEPTH] = waves.depth if math.isfinite(waves.depth) else -1.0
    par[K.P_CAPTIVE] = 1.0 if s.captive else 0.0
    par[K.P_ZLIM] = 2.0 * float(np.ptp(body.hull_vertices[:, 2]))
    n_r = rad.a.shape[0]
    flood = flooding.kernel_tuple(body.g_body) if flooding is not None else no_flood()
    n_cmp = flood[4].shape[0]
    y0 = np.zeros(12 + n_r + n_cmp + 1)
    y0[2], y0[3], y0[4] = start[0], start[1] + math.radians(initial_heel_deg), start[2]
    if flooding is not None:
        y0[12 + n_r:12 + n_r + n_cmp] = flooding.water0
    n_steps = int(round(s.duration / s.time_step))
    rec = np.zeros((n_steps // rec_every + 2, 9 + 4 * n_cmp))
    heel_buf = np.zeros(max(1, int(round(s.capsize_window_s / s.time_step))))
    k1, k2, k3, k4, ytmp = (np.zeros_like(y0) for _ in range(5))
    n_cells = flood[18][3].shape[0]
    snap = np.zeros((2 + deck_snapshots, 3 + n_cells) if deck_snapshots > 0 and n_cells > 0
                    else (0, 3 + n_cells))
    omega = np.ascontiguousarray(waves.omega, dtype=float)
    kk = np.ascontiguousarray(waves.wavenumber, dtype=float)
    work = K.make_sim_work(verts, faces, n_s, kk, z_levels, ds)
    ph = np.ascontiguousarray(waves.phase, dtype=float)
    outcome, t_end, n_rec, max_roll, mean_heel = K.simulate(
        par, y0, verts, faces, m0, inertia, omega, kk, ph,
        depth_amp, z_levels, diff_re, diff_im, memory_model(rad.a, rad.b, rad.c),
        flood, work, k1, k2, k3, k4, ytmp, heel_buf, rec, snap,
    )
    r = rec[:n_rec]
    series = {"t_s": r[:, 0], "x_m": r[:, 1], "y_m": r[:, 2], "z_m": r[:, 3],
              "roll_deg": np.degrees(r[:, 4]), "pitch_deg": np.degrees(r[:, 5]),
              "yaw_deg": np.degrees(r[:, 6]), "wave_m": r[:, 7]}
    if flooding is not None:
        for c, name in enumerate(flooding.names):
            series[f"water_{name}_t"] = r[:, 9 + c] * body.rho / 1000.0
        for c, name in enumerate(flooding.names):
            for d, ax in enumerate("xyz"):
                series[f"water_{name}_{ax}_m"] = r[:, 9 + n_cmp + 3 * c + d] + body.g_body[d]
        series["inflow_sea_m3"] = r[:, 8]
    deck = deck_table(flooding, snap) if snap.shape[0] else None
    return RunResult(OUTCOMES[outcome], CAPSIZE_MODES[outcome], float(t_end),
                     math.degrees(max_roll), math.degrees(mean_heel), series, deck)


def deck_table(flooding: Flooding, snap: np.ndarray) -> dict[str, np.ndarray]:
    """The deck snapshots as a table, one row per (instant, water cell): ``instant``
    ("largest_roll", "final", "t=<s>"), ``t_s`` (the layer's time), ``roll_deg``, ``room``,
    ``i``, ``j`` (the cell's column along x and row along y), ``x_m``, ``y_m`` (its centre),
    ``floor_z_m`` (body axes from AP/CL/baseline, m) and ``depth_m`` (the water's depth over
    the floor, normal to it, m)."""
    cols: dict[str, list] = {k: [] for k in ("instant", "t_s", "roll_deg", "room", "i", "j",
                                             "x_m", "y_m", "floor_z_m", "depth_m")}
    for s_i in range(snap.shape[0]):
        row = snap[s_i]
        if row[2] == 0.0:
            continue
        label = ("largest_roll" if s_i == 0 else "final" if s_i == 1 else f"t={row[0]:.0f}s")
        k0 = 0
        for name, gr in zip(flooding.names, flooding.grids or [], strict=False):
            if gr is None:
                continue
            n = gr.act.size
            wet = np.nonzero(gr.act > 0)[0]
            for key, val in (("x_m", gr.cx[wet]), ("y_m", gr.cy[wet]),
                             ("floor_z_m", gr.bed[wet]), ("depth_m", row[3 + k0 + wet]),
                             ("i", wet % (gr.nx + 2) - 1), ("j", wet // (gr.nx + 2) - 1)):
                cols[key].append(val)
            m = wet.size
            cols["instant"].append(np.full(m, label, dtype=object))
            cols["t_s"].append(np.full(m, row[0]))
            cols["roll_deg"].append(np.full(m, math.degrees(row[1])))
            cols["room"].append(np.full(m, name, dtype=object))
            k0 += n
    return {k: (np.concatenate(v) if v else np.zeros(0)) for k, v in cols.items()}
