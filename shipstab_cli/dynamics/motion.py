"""Equations of motion: the right-hand side dy/dt of one stage (design §6.1–6.6).

Equations of motion about the CoG in body axes (Fossen 2011, §3.3, zero speed):

    (M_RB + A∞ + M_w) ν̇ = F_hs+FK + F_g + F_w + F_rad,mem + F_diff + F_visc + F_springs
                          − C_RB(ν) ν

with M_RB = diag(m, m, m, I) (I the inertia tensor about G in body axes), the rigid-body
Coriolis–centripetal terms [ω × m v; ω × I ω], and the floodwater's mass matrix M_w and forces
F_w from the floodwater seam (:mod:`shipstab_cli.flooding.seam`). A∞ and the memory model come
from the BEM database about the mean position; they are applied in body axes, the usual
seakeeping approximation for a ship at zero speed. The hull forces F_hs+FK come from
:mod:`.hull_pressure`.
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np
from numba.core.options import DefaultOptions

from .. import _jitcache  # noqa: F401  (numba's cache: stamped by every kernel source)
from ..flooding.seam import flood_advance, flood_mass, flood_stage
from ..waves.table import _interp
from .hull_pressure import _hydro
from .radiation_memory import memory_forces, memory_rates
from .state import (
    P_B44_LIN,
    P_B44_QUAD,
    P_C_SURGE,
    P_C_SWAY,
    P_C_YAW,
    P_CAPTIVE,
    P_COSB,
    P_DS,
    P_DT,
    P_G,
    P_K_SURGE,
    P_K_SWAY,
    P_K_YAW,
    P_MASS,
    P_RHO,
    P_SINB,
)


@nb.njit(cache=True, error_model="numpy")
def solve6(a: np.ndarray, b: np.ndarray, x: np.ndarray) -> None:
    """Solve the 6×6 system a x = b by Gaussian elimination with partial pivoting.

    ``a`` (6, 6) and ``b`` (6,) are overwritten (scratch); no allocation.
    """
    n = 6
    for c in range(n):
        p = c
        big = abs(a[c, c])
        for r in range(c + 1, n):
            if abs(a[r, c]) > big:
                big = abs(a[r, c])
                p = r
        if p != c:
            for k in range(n):
                a[c, k], a[p, k] = a[p, k], a[c, k]
            b[c], b[p] = b[p], b[c]
        for r in range(c + 1, n):
            f = a[r, c] / a[c, c]
            for k in range(c, n):
                a[r, k] -= f * a[c, k]
            b[r] -= f * b[c]
    for c in range(n - 1, -1, -1):
        acc = b[c]
        for k in range(c + 1, n):
            acc -= a[c, k] * x[k]
        x[c] = acc / a[c, c]

@nb.njit(cache=True, inline="always", error_model="numpy")
def _motion(t, y, dy, par, m0, inertia, omega, k, phase, diff_re, diff_im, mem,
            flood, rot, fh, fb, nu_dot, amat, s_g, ramp, has_diff, qdd, reuse, phs) -> None:
    """Diffraction, springs, damping, radiation memory, mass matrix (with the floodwater's,
    :func:`~shipstab_cli.flooding.seam.flood_mass`) and the kinematics: the rest of dy/dt,
    given fh (earth axes).

    qdd (6,) ← q̈, the second time derivative of the position and Euler angles q = y[0:6]
    (:func:`_qdd`), for the Nyström step of :func:`simulate`."""
    rho, mass = par[P_RHO], par[P_MASS]
    phi, theta, psi = y[3], y[4], y[5]
    base = 12 + mem[0].shape[0] - 1
    # diffraction: F = ramp Σ Re(X_c e^{iθ_c}), θ_c = k_c s_G − ω_c t + φ_c (a_c folded in X);
    # ``reuse`` (t and s_G those of the last call): its cos and sin, kept in phs (2, n_c)
    # (summed in locals: numba cannot tell fh from the other arrays, so += on fh would be a
    # load and a store per term; the same sums in the same order)
    h0, h1, h2, h3, h4, h5 = fh[0], fh[1], fh[2], fh[3], fh[4], fh[5]
    for c in range(omega.shape[0] if has_diff else 0):
        if reuse:
            cc, sc = phs[0, c], phs[1, c]
        else:
            th = k[c] * s_g - omega[c] * t + phase[c]
            cc, sc = math.cos(th), math.sin(th)
            phs[0, c] = cc
            phs[1, c] = sc
        h0 += ramp * (diff_re[c, 0] * cc - diff_im[c, 0] * sc)
        h1 += ramp * (diff_re[c, 1] * cc - diff_im[c, 1] * sc)
        h2 += ramp * (diff_re[c, 2] * cc - diff_im[c, 2] * sc)
        h3 += ramp * (diff_re[c, 3] * cc - diff_im[c, 3] * sc)
        h4 += ramp * (diff_re[c, 4] * cc - diff_im[c, 4] * sc)
        h5 += ramp * (diff_re[c, 5] * cc - diff_im[c, 5] * sc)
    fh[0], fh[1], fh[2], fh[3], fh[4], fh[5] = h0, h1, h2, h3, h4, h5
    # earth-axis velocities for the heading-line springs
    u, v, w = y[6], y[7], y[8]
    xd = rot[0, 0] * u + rot[0, 1] * v + rot[0, 2] * w
    yd = rot[1, 0] * u + rot[1, 1] * v + rot[1, 2] * w
    p, q, r = y[9], y[10], y[11]
    cf, sf = math.cos(phi), math.sin(phi)
    ct, tt = math.cos(theta), math.tan(theta)
    psid = (sf * q + cf * r) / ct
    fh[0] -= par[P_K_SURGE] * y[0] + par[P_C_SURGE] * xd
    fh[1] -= par[P_K_SWAY] * y[1] + par[P_C_SWAY] * yd
    fh[5] -= par[P_K_YAW] * psi + par[P_C_YAW] * psid
    # to body axes: f_body = Rᵀ f_earth
    for a in range(3):
        fb[a] = rot[0, a] * fh[0] + rot[1, a] * fh[1] + rot[2, a] * fh[2]
        fb[3 + a] = rot[0, a] * fh[3] + rot[1, a] * fh[4] + rot[2, a] * fh[5]
    # viscous roll damping (body roll rate)
    fb[3] -= par[P_B44_LIN] * p + par[P_B44_QUAD] * p * abs(p)
    # radiation memory: F = −C x_r ; ẋ_r = A x_r + B ν (:mod:`.radiation_memory`)
    memory_forces(mem, y, fb)
    memory_rates(mem, y, dy)
    # rigid-body Coriolis–centripetal terms: −[ω × m v ; ω × I ω]
    fb[0] -= mass * (q * w - r * v)
    fb[1] -= mass * (r * u - p * w)
    fb[2] -= mass * (p * v - q * u)
    iw0 = inertia[0, 0] * p + inertia[0, 1] * q + inertia[0, 2] * r
    iw1 = inertia[1, 0] * p + inertia[1, 1] * q + inertia[1, 2] * r
    iw2 = inertia[2, 0] * p + inertia[2, 1] * q + inertia[2, 2] * r
    fb[3] -= q * iw2 - r * iw1
    fb[4] -= r * iw0 - p * iw2
    fb[5] -= p * iw1 - q * iw0
    # mass matrix with the floodwater point masses (body axes, about G); solve for ν̇
    for i in range(6):
        for j in range(6):
            amat[i, j] = m0[i, j]
    flood_mass(y, base, rho, rot, flood, amat)
    solve6(amat, fb, nu_dot)
    if par[P_CAPTIVE] != 0.0:
        for i in range(12):
            dy[i] = 0.0
        for i in range(6):
            qdd[i] = 0.0
        return
    # kinematics
    dy[0] = xd
    dy[1] = yd
    dy[2] = rot[2, 0] * u + rot[2, 1] * v + rot[2, 2] * w
    dy[3] = p + (sf * q + cf * r) * tt
    dy[4] = cf * q - sf * r
    dy[5] = psid
    for i in range(6):
        dy[6 + i] = nu_dot[i]
    _qdd(y, dy, rot, cf, sf, ct, qdd)


@nb.njit(cache=True, inline="always", error_model="numpy")
def _qdd(y, dy, rot, cf, sf, ct, qdd) -> None:
    """qdd (6,) ← q̈ = d/dt (J(q) ν) = J̇ ν + J ν̇, q = (x, y, z, φ, θ, ψ) = y[0:6], ν = y[6:12],
    given q̇ = J ν = dy[0:6] and ν̇ = dy[6:12] (z-y-x Euler angles, the module's convention).

    Translation: ẋ = R u, so ẍ = Ṙ u + R u̇ = R (ω × u + u̇) (Ṙ = R [ω]×).
    Rotation: η̇ = T(φ, θ) ω with T = [[1, sφ tθ, cφ tθ], [0, cφ, −sφ], [0, sφ/cθ, cφ/cθ]],
    so η̈ = T ω̇ + φ̇ ∂T/∂φ ω + θ̇ ∂T/∂θ ω (Fossen 2011, §2.2.1, differentiated).
    """
    u, v, w = y[6], y[7], y[8]
    p, q, r = y[9], y[10], y[11]
    ax = q * w - r * v + dy[6]
    ay = r * u - p * w + dy[7]
    az = p * v - q * u + dy[8]
    for a in range(3):
        qdd[a] = rot[a, 0] * ax + rot[a, 1] * ay + rot[a, 2] * az
    pd, qd, rd = dy[9], dy[10], dy[11]
    st = math.sin(y[4])
    ic = 1.0 / ct
    tt = st * ic
    phid, thd = dy[3], dy[4]
    sqr = sf * q + cf * r
    cqr = cf * q - sf * r
    sdd = sf * qd + cf * rd
    qdd[3] = pd + sdd * tt + phid * cqr * tt + thd * sqr * ic * ic
    qdd[4] = cf * qd - sf * rd - phid * sqr
    qdd[5] = sdd * ic + phid * cqr * ic + thd * sqr * st * ic * ic



# Compiled without numba's reference counting (``_nrt=False``, numba's own option, inherited
# by every function this one calls that is compiled for it): a stage takes ~90 arrays in nested
# tuples, and counting a reference to each as it is unpacked, sliced and passed on cost ~500
# atomic increments and decrements per call (~5 % of a damaged run in the counting alone,
# 5–15 % of its time in all, measured). Nothing below allocates
# (numba refuses to compile an allocation without it) or returns an array (a test walks the
# compiled call tree), so every array lives in the caller, :func:`~.kernel.simulate`. (A numba
# without the option compiles the stage as before, with the counting, and the test says so.)
_NO_REFCOUNT = {"_nrt": False} if hasattr(DefaultOptions, "_nrt") else {}


@nb.njit(cache=True, error_model="numpy", **_NO_REFCOUNT)
def _rhs(
    t, y, dy, par, verts_b, m0, inertia, omega, k, phase, depth_amp_t, z_levels,
    diff_re, diff_im, mem, flood, work, has_diff, qdd, reuse, advance, dprev,
) -> float:
    """Right-hand side dy/dt of the state ``y``, and q̈ into qdd (6,) (:func:`_qdd`); returns
    the wave elevation at the CoG (m).

    ``mem`` the radiation memory of :func:`~.radiation_memory.memory_model`, ``flood`` the
    tuple of :func:`make_flood`, ``work`` that of :func:`make_sim_work`;
    ``has_diff`` False skips the (all-zero) diffraction forces. ``reuse``: t and y[0:6] are
    those of the previous call, so its hull pressure forces and its diffraction phases (which
    depend on them alone) are taken as they are instead of computed again (stages 2 and 3 of
    the Nyström step; the same values, summed in the same order).
    ``advance``: the first stage of a step — the floodwater's sub-stepped models advance over
    the step first (:func:`~shipstab_cli.flooding.seam.flood_advance`; dprev (n,) the
    previous step's last-stage derivative, for the ship's acceleration).
    """
    rot, fh, fb, nu_dot, amat, _, hkeep, phs = work[0]
    if reuse:
        for d in range(6):
            fh[d] = hkeep[d]
        slot, s_g, ramp = int(hkeep[6]), hkeep[7], hkeep[8]
    else:
        slot, s_g, ramp = _hydro(t, y, par, verts_b, omega, k, phase, depth_amp_t, z_levels,
                                 work)
        for d in range(6):
            hkeep[d] = fh[d]
        hkeep[6], hkeep[7], hkeep[8] = slot, s_g, ramp
    tw = work[2]
    base = 12 + mem[0].shape[0] - 1
    ds = par[P_DS]
    tab = tw[0][slot]
    s0 = tw[2][slot, 0] * ds
    n_used = tw[2][slot, 1]
    eta_g = _interp(tab, s0, 1.0 / ds, n_used, s_g, 0)
    if advance:
        flood_advance(t, par[P_DT], y, base, dprev, par[P_RHO], par[P_G],
                      par[P_COSB], par[P_SINB], rot, tab, s0, 1.0 / ds, n_used, tw[1][slot, 1],
                      flood)
    # gravity (earth axes)
    fh[2] -= par[P_MASS] * par[P_G]
    flood_stage(t, y, dy, base, par[P_RHO], par[P_G], par[P_COSB], par[P_SINB], rot,
                tab, s0, 1.0 / ds, n_used, tw[1][slot, 1], flood, fh)
    _motion(t, y, dy, par, m0, inertia, omega, k, phase, diff_re, diff_im, mem,
            flood, rot, fh, fb, nu_dot, amat, s_g, ramp, has_diff, qdd, reuse, phs)
    return eta_g
