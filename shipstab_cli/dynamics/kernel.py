"""The numba time-domain core: one call integrates one realisation (design §6, §8).

State vector ``y`` (float64):

==========  =====================================================================
y[0:3]      CoG position in earth axes (x, y, z), m; z = 0 is the calm water plane
y[3:6]      attitude, Euler angles (φ roll, θ pitch, ψ yaw), rad, z-y-x convention
            R = R_z(ψ) R_y(θ) R_x(φ) maps body to earth axes (the hydrostatics pose
            convention with ψ = 0). Euler angles are chosen over a quaternion because
            roll *is* the capsize criterion and pitch never approaches ±90°, the only
            singularity; they also keep the state human-readable.
y[6:9]      body-axis velocity of the CoG (u, v, w), m/s
y[9:12]     body-axis angular velocity (p, q, r), rad/s
y[12:12+nr] radiation memory states (state-space model)
y[..+nc]    floodwater volume of each compartment, m³ (μ applied: the water itself)
y[-1]       cumulative volume that entered from the sea, m³ (mass-balance check)
==========  =====================================================================


The kernel is split by concern, one file each:

==============================================  ==============================================
:mod:`shipstab_cli.waves.table`                 incident-wave tables (elevation, pressure head)
:mod:`.hull_pressure`                           hydrostatic + Froude–Krylov hull forces
:mod:`shipstab_cli.flooding.seam`               floodwater models and opening flows
:mod:`.motion`                                  equations of motion: dy/dt of a stage
this module                                     the time step and the capsize detector
==============================================  ==============================================

Time step: fourth-order Runge–Kutta–Nyström (Nyström 1925; the classical scheme of Kreyszig,
*Advanced Engineering Mathematics*, §21.3, for y″ = f(t, y, y′)) in the positions and Euler
angles q = y[0:6], their rates q̇ = J(q) ν and the first-order rest z = y[12:] (memory states,
floodwater), with f = q̈ = J̇ ν + J ν̇ (:func:`_qdd`) and h = dt:

    k₁ = f(t, q, q̇)                              q₂ = q + h/2 q̇ + h²/8 k₁
    k₂ = f(t + h/2, q₂, q̇ + h/2 k₁)              k₃ = f(t + h/2, q₂, q̇ + h/2 k₂)
    k₄ = f(t + h, q + h q̇ + h²/2 k₃, q̇ + h k₃)
    q ← q + h q̇ + h²/6 (k₁ + k₂ + k₃),   q̇ ← q̇ + h/6 (k₁ + 2k₂ + 2k₃ + k₄)

and z by the classical RK4 weights at the same stages (z is a "velocity" whose "position" no
force depends on, so the scheme stays Nyström's, of order 4 for f depending on q̇ too: tested
at ratio 16 per halving of dt). Its stages 2 and 3 share the time and q, and the hull pressure
forces depend on (t, q) alone, so they are integrated three times per step instead of RK4's
four: ~25 % less time per step. Against RK4 at the same step it is the more accurate scheme
here (300 s of the bench sea on the DTMB 5415 at 0.1 s: heave, roll, sway and pitch within
1.0–2.2e-4 of their ranges of RK4 at 0.0125 s, RK4 at 0.1 s 2.7–5.3e-4; for an undamped
oscillator at ω dt = 0.1 it loses 1.7e-9 of the amplitude per step against RK4's 6.9e-9).
The memory states and the floodwater keep RK4's stability region (the bound of
``retardation.RK4_MEMORY_RADIUS``); for the oscillations it ends at ω dt ≈ 2.6 (RK4 2.8).
ν is carried as y[6:12] between steps (ν = J⁻¹ q̇, :func:`_nu_from_qdot`).

"""

from __future__ import annotations

import math

import numba as nb
import numpy as np

from .. import _jitcache  # noqa: F401  (numba's cache: stamped by every kernel source)
from ..flooding.seam import flood_record, flood_snapshot, flood_start
from ..waves.table import _aligned, _n_bins, _phasor_steps, level_affine, level_bins, time_phasor
from .hull_pressure import face_span, face_weights, hull_weights
from .motion import _qdd, _rhs  # noqa: F401  (_qdd: tested through this module)
from .state import (  # noqa: F401  (the kernel's public vocabulary, re-exported)
    CAPSIZE_MEAN_HEEL,
    CAPSIZE_ROLL,
    DIVERGED,
    N_PAR,
    P_B44_LIN,
    P_B44_QUAD,
    P_C_SURGE,
    P_C_SWAY,
    P_C_YAW,
    P_CAP_HEEL,
    P_CAP_ROLL,
    P_CAP_WINDOW,
    P_CAPTIVE,
    P_COSB,
    P_DEPTH,
    P_DS,
    P_DT,
    P_DURATION,
    P_G,
    P_K_SURGE,
    P_K_SWAY,
    P_K_YAW,
    P_MASS,
    P_NS,
    P_RAMP,
    P_REC_EVERY,
    P_RHO,
    P_SINB,
    P_ZLIM,
    SINK,
    SURVIVE,
    rotation_matrix,
)


def make_sim_work(verts_b: np.ndarray, faces: np.ndarray, n_s: int, k: np.ndarray,
                  z_levels: np.ndarray, ds: float) -> tuple:
    """Scratch and per-realisation constants of :func:`simulate`, allocated once per run.

    verts_b (n_v, 3) hull vertices from G, body axes; faces (n_f, 3); n_s rows of each of the
    two cached wave tables (spacing ds, m); k (n_comp,) wavenumbers; z_levels (n_l,) the z′
    levels of the table columns.
    """
    verts_b = np.ascontiguousarray(verts_b, dtype=np.float64)
    faces = np.ascontiguousarray(faces, dtype=np.int64)
    z_levels = np.ascontiguousarray(z_levels, dtype=np.float64)
    k = np.ascontiguousarray(k, dtype=np.float64)
    n_v = verts_b.shape[0]
    n_c = k.shape[0]
    n_l = z_levels.shape[0]
    if n_l < 2:
        raise ValueError("make_sim_work: at least two z' levels")
    wv = np.empty((6, n_v))
    hull_weights(verts_b, faces, wv)
    lbin = np.empty(_n_bins(z_levels), dtype=np.int64)
    inv_dz = np.empty(max(n_l - 1, 1))
    inv_bin = level_bins(z_levels, lbin, inv_dz)
    wpar = np.array([inv_bin, 1.0 if _aligned(z_levels, inv_bin) else 0.0])
    misc = (np.empty((3, 3)), np.empty(6), np.empty(6), np.empty(6), np.empty((6, 6)),
            np.empty(6), np.zeros(9), np.zeros((2, max(n_c, 1))))
    span = np.empty((4, faces.shape[0]), dtype=np.int64)
    face_span(faces, span)
    wf = np.empty((faces.shape[0], 12))
    face_weights(verts_b, faces, wf)
    hw = (faces.astype(np.uint32), wv, np.empty(n_v), np.empty(n_v), np.empty(n_v), np.empty(n_v),
          np.empty((4, 3)), np.empty(4), lbin, inv_dz, wpar, span, wf,
          level_affine(z_levels, lbin, inv_dz), np.ascontiguousarray(verts_b.T),
          np.zeros((2, n_v), dtype=np.int64), np.zeros((2, n_v)))
    dc = np.empty(max(n_c, 1))
    dsn = np.empty(max(n_c, 1))
    _phasor_steps(k, ds, dc, dsn)
    nc1 = max(n_c, 1)
    tw = (np.zeros((2, n_s, n_l + 1)), np.full((2, 3), np.nan), np.zeros((2, 4), np.int64),
          np.empty((n_s, nc1), np.float32), np.empty(n_c), np.empty(n_c), dc[:n_c], dsn[:n_c],
          np.zeros((2, 2, n_c)), np.zeros((2, 2, n_c)), np.zeros((2, n_c)), np.zeros(1))
    return misc, hw, tw


@nb.njit(cache=True, error_model="numpy")
def _nu_from_qdot(y: np.ndarray, qdot: np.ndarray, rot: np.ndarray) -> None:
    """y[6:12] ← ν = J(q)⁻¹ q̇ for q = y[0:6]: u = Rᵀ ẋ and (p, q, r) = T⁻¹ η̇ with
    T⁻¹ = [[1, 0, −sθ], [0, cφ, sφ cθ], [0, −sφ, cφ cθ]] (z-y-x Euler angles); rot (3, 3)
    scratch."""
    rotation_matrix(y[3], y[4], y[5], rot)
    for a in range(3):
        y[6 + a] = rot[0, a] * qdot[0] + rot[1, a] * qdot[1] + rot[2, a] * qdot[2]
    cf, sf = math.cos(y[3]), math.sin(y[3])
    ct, st = math.cos(y[4]), math.sin(y[4])
    phid, thd, psid = qdot[3], qdot[4], qdot[5]
    y[9] = phid - psid * st
    y[10] = thd * cf + psid * sf * ct
    y[11] = -thd * sf + psid * cf * ct


@nb.njit(cache=True, error_model="numpy")
def _has_diffraction(diff_re: np.ndarray, diff_im: np.ndarray) -> bool:
    """Whether any of the diffraction force amplitudes diff_re, diff_im (n_c, 6) is nonzero.

    A function of its own so that the flag reaches :func:`_rhs` typed as a plain bool: set
    in the kernel as a constant and changed in a loop, numba's type inference first sees it
    as the literal False and compiled every :func:`_rhs` specialisation for that type too,
    before the unified bool (half of the kernel's compile time, never run).
    """
    for c in range(diff_re.shape[0]):
        for d in range(6):
            if diff_re[c, d] != 0.0 or diff_im[c, d] != 0.0:
                return True
    return False


@nb.njit(cache=True, inline="always", error_model="numpy")
def _stage_state(y, ytmp, qv, vs, a, kz, c, cq, move, rot) -> None:
    """The state of a Nyström stage into ytmp from the step's start y (module docstring):
    q̇ = qv + c a, z = y[12:] + c kz[12:] and, if ``move``, q = y[0:6] + c qv + cq a (else
    ytmp keeps the previous stage's q); ν from q̇ (:func:`_nu_from_qdot`, rot (3, 3)
    scratch)."""
    for i in range(6):
        if move:
            ytmp[i] = y[i] + c * qv[i] + cq * a[i]
        vs[i] = qv[i] + c * a[i]
    for i in range(12, y.shape[0]):
        ytmp[i] = y[i] + c * kz[i]
    _nu_from_qdot(ytmp, vs, rot)


@nb.njit(cache=True, error_model="numpy")
def simulate(
    par, y0, verts_b, faces, m0, inertia, omega, k, phase, depth_amp_t, z_levels,
    diff_re, diff_im, mem, flood, work, k1, k2, k3, k4, ytmp, heel_buf, rec,
    snap,
):
    """Integrate one realisation with the fixed-step Runge–Kutta–Nyström scheme of the module
    docstring from t = 0 to the duration or capsize.

    mem : the radiation memory, :func:`~.radiation_memory.memory_model`; flood :
    :func:`make_flood` / :func:`no_flood`; work : :func:`make_sim_work`.
    rec : (n_rec, 9 + 4 n_c) receives rows [t, x, y, z, φ, θ, ψ, η_G, and from
        :func:`~shipstab_cli.flooding.seam.flood_record` the inflow from the sea (m³), V_1 …
        V_nc (m³) and the water centroids] every ``P_REC_EVERY`` steps and at the final state.
    heel_buf : (n_window,) ring buffer of roll for the mean-heel criterion.
    snap : (n_snap, 3 + n_cells) receives snapshots of the shallow-water layers
        (:func:`~shipstab_cli.flooding.seam.flood_snapshot`): row 0 at the largest |roll|,
        row 1 the final state, rows 2 … at n_snap − 2 evenly spaced times; (0, ·): none.
    Returns (outcome, t_end, n_rows, max_abs_roll_rad, mean_heel_rad).
    """
    dt = par[P_DT]
    n_steps = int(round(par[P_DURATION] / dt))
    rec_every = int(par[P_REC_EVERY])
    cap_roll = par[P_CAP_ROLL]
    cap_heel = par[P_CAP_HEEL]
    n_win = heel_buf.shape[0]
    n = y0.shape[0]
    base = 12 + mem[0].shape[0] - 1  # the floodwater's slice of the state
    y = ytmp.copy()  # the only allocations: the state and the step's scratch, once per call
    for i in range(n):
        y[i] = y0[i]
    nys = np.zeros((6, 6))
    qv, vs, a1, a2, a3, a4 = nys[0], nys[1], nys[2], nys[3], nys[4], nys[5]
    rtmp = np.empty((3, 3))
    hh = 0.5 * dt
    h2 = 0.125 * dt * dt
    heel_sum = 0.0
    max_roll = 0.0
    n_rec = 0
    outcome = SURVIVE
    t = 0.0
    eta = 0.0
    step = 0
    snap_every = max(1, n_steps // max(snap.shape[0] - 2, 1))
    time_phasor(omega, 0.5 * dt, work[2])  # (and no table survives from an earlier call)
    amp = depth_amp_t.astype(np.float32)  # the table product's operand (module docstring)
    rotation_matrix(y[3], y[4], y[5], rtmp)
    flood_start(y, base, rtmp, par[P_RHO], par[P_G], flood)
    has_diff = _has_diffraction(diff_re, diff_im)
    # _rhs's stage flags (reuse, advance) as plain bools, bool(·) (written as literals, numba
    # compiles _rhs once per combination of them: three specialisations, 35 s more to compile
    # in every fresh process, and measured no faster)
    no, yes = bool(False), bool(True)  # noqa: UP018  (the call makes them non-literal)
    for step in range(n_steps + 1):
        t = step * dt
        # stage times as exact multiples of dt/2: equal times share one cached wave table
        t_half = (step + 0.5) * dt
        t_next = (step + 1) * dt
        bad = False
        for i in range(n):
            if not math.isfinite(y[i]):
                bad = True
        # runaway: speeds no floating ship reaches (10 rad/s, 100 m/s), the CoG further from
        # the calm surface than P_ZLIM (twice the hull's height), or a position far off
        for i in range(3):
            if abs(y[6 + i]) > 100.0 or abs(y[9 + i]) > 10.0:
                bad = True
        if bad or abs(y[2]) > par[P_ZLIM] or abs(y[0]) > 1e5 or abs(y[1]) > 1e5:
            outcome = DIVERGED
            break
        if y[2] < -0.5 * par[P_ZLIM]:  # G a hull height below the surface: the ship sank
            outcome = SINK
        eta = _rhs(t, y, k1, par, verts_b, m0, inertia, omega, k, phase, amp, z_levels,
                   diff_re, diff_im, mem, flood, work, has_diff, a1, no,
                   yes, k4)
        roll = y[3]
        if abs(roll) > max_roll:
            max_roll = abs(roll)
            if snap.shape[0] > 0:
                flood_snapshot(flood, roll, snap[0])
        if snap.shape[0] > 2 and step % snap_every == 0 and \
                step // snap_every < snap.shape[0] - 2:
            flood_snapshot(flood, roll, snap[2 + step // snap_every])
        slot = step % n_win
        if step >= n_win:
            heel_sum -= heel_buf[slot]
        heel_buf[slot] = roll
        heel_sum += roll
        if outcome == SINK:
            pass
        elif abs(roll) > cap_roll:
            outcome = CAPSIZE_ROLL
        elif step >= n_win and abs(heel_sum / n_win) > cap_heel:
            outcome = CAPSIZE_MEAN_HEEL
        if (step % rec_every == 0 or outcome != SURVIVE) and n_rec < rec.shape[0]:
            rec[n_rec, 0] = t
            for i in range(6):
                rec[n_rec, 1 + i] = y[i]
            rec[n_rec, 7] = eta
            flood_record(y, base, work[0][0], flood, rec[n_rec, 8:])
            n_rec += 1
        if outcome != SURVIVE or step == n_steps:
            break
        # the Nyström step (module docstring) in q = y[0:6], q̇ = J(q) ν and the rest of the
        # state z = y[12:]: stages 2 and 3 share (t + dt/2, q), hence the hull forces
        for i in range(6):
            qv[i] = k1[i]
        _stage_state(y, ytmp, qv, vs, a1, k1, hh, h2, True, rtmp)
        _rhs(t_half, ytmp, k2, par, verts_b, m0, inertia, omega, k, phase, amp,
             z_levels, diff_re, diff_im, mem, flood, work, has_diff, a2, no,
             no, k4)
        _stage_state(y, ytmp, qv, vs, a2, k2, hh, 0.0, False, rtmp)
        _rhs(t_half, ytmp, k3, par, verts_b, m0, inertia, omega, k, phase, amp,
             z_levels, diff_re, diff_im, mem, flood, work, has_diff, a3, yes,
             no, k4)
        _stage_state(y, ytmp, qv, vs, a3, k3, dt, 0.5 * dt * dt, True, rtmp)
        _rhs(t_next, ytmp, k4, par, verts_b, m0, inertia, omega, k, phase, amp,
             z_levels, diff_re, diff_im, mem, flood, work, has_diff, a4, no,
             no, k4)
        for i in range(6):
            y[i] += dt * qv[i] + dt * dt / 6.0 * (a1[i] + a2[i] + a3[i])
            vs[i] = qv[i] + dt / 6.0 * (a1[i] + 2.0 * a2[i] + 2.0 * a3[i] + a4[i])
        for i in range(12, n):
            y[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
        _nu_from_qdot(y, vs, rtmp)
    if snap.shape[0] > 1:
        flood_snapshot(flood, y[3], snap[1])
    mean_heel = heel_sum / min(step + 1, n_win)
    return outcome, t, n_rec, max_roll, mean_heel
