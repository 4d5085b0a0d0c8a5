"""Shallow-water floodwater (``floodwater: {model: shallow-water}``; design §6.6).

For vehicle decks and other wide, shallow spaces: the water is a layer of depth h(x, y) over
the compartment floor, flowing in the floor's plane, solved in body axes on a grid of square
cells over the floor's plan (:mod:`shipstab_cli.flooding.deck_grid` builds the grid; cells
outside the plan or cut by its edge are walls).

Equations (the moving-tank shallow-water equations, body axes; Dillingham 1981, "Motion
studies of a vessel with water on deck", Marine Technology 18; Huang & Hsiung 1996, "Nonlinear
shallow water flow on deck", J. Ship Research 40; the effective gravity of a tank in a moving
ship as in Armenio & La Rocca 1996, Ocean Eng. 23):

    ∂h/∂t + ∂(hu)/∂x + ∂(hv)/∂y = 0
    ∂(hu)/∂t + ∂(hu² + ½ g_n h²)/∂x + ∂(huv)/∂y = −g_n h ∂b/∂x + h g_x + 2 r h v − τ_x/ρ
    ∂(hv)/∂t + ∂(huv)/∂x + ∂(hv² + ½ g_n h²)/∂y = −g_n h ∂b/∂y + h g_y − 2 r h u − τ_y/ρ

with (u, v) the flow velocity relative to the ship along body x, y, b(x, y) the floor height
(body z), and the effective gravity of the point r of the ship (body axes, from G)

    g_e(r) = Rᵀ (0, 0, −g) − [a_G + α × r + ω × (ω × r)],

a_G the acceleration of G, ω = (p, q, r) and α = ω̇ the ship's angular velocity and
acceleration (body axes): its normal part g_n = −g_e,z sets the hydrostatic pressure of the
layer, its in-plane part (g_x, g_y) drives the flow; 2 r (v, −u) is the in-plane Coriolis
acceleration (the vertical Coriolis part, 2(q u − p v), is neglected beside g_n). Friction:
Manning's law τ/ρ = g_n n² |u| u / h^{1/3} (n in s/m^{1/3}; default 0.012, a smooth steel
deck), applied implicitly after each sub-step's flow step.

Scheme: finite volumes, second order in space and time (MUSCL–Hancock: minmod slopes of h, u,
v and η = h + B, each cell's primitive state advanced by dt/2 with them, one flux evaluation
per sub-step; van Leer 1984, Toro 2001 §14.4), with the hydrostatic reconstruction of Audusse,
Bouchut, Bristeau, Klein & Perthame (2004, SIAM J. Sci. Comput. 25) and the HLL flux (Harten,
Lax & van Leer 1983; wave speeds of Toro 2001, *Shock-Capturing Methods for Free-Surface
Shallow Flows*, §10.5, with the dry-bed speeds u ± 2c). The conservative part of the effective
gravity enters the reconstruction through the "bed" B = Φ/g_n (Φ its potential at the floor,
:func:`head_field`), so that a layer at rest under any uniform effective gravity (a heeled
ship, a tilted floor) stays at rest exactly, wet/dry shorelines included; the rest (−α × r in
the plane) is an explicit source. Sub-steps at Δt Σ_dir (|u| + c)/Δ ≤ 0.45 (c = √(g_n h), 2c
next to a dry cell). Walls reflect: the HLL flux against the mirrored state (zero mass flux,
the impact pressure of water running into the wall).

All arrays are flat over a padded (ny + 2) × (nx + 2) grid (index k = (j + 1)(nx + 2) + i + 1
for cell (i, j)); ``act`` marks the water cells. Nothing allocates.
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np
from numba import types
from numba.extending import intrinsic

from .. import _jitcache  # noqa: F401  (numba's cache: stamped by every kernel source)

CFL = 0.45
"""Courant number of the sub-steps: Δt Σ_dir (|u| + c)/Δ ≤ CFL (positivity needs ≤ 1/2)."""

H_DRY = 1e-6
"""Depth (m) below which a cell's velocity is taken as zero (wet/dry fronts)."""

DEFAULT_MANNING = 0.012
"""Manning's n of the deck, s/m^{1/3}: a smooth painted steel deck (Chow 1959, Table 5-6:
0.011-0.014 for smooth metal and painted steel)."""


@nb.njit(cache=True, inline="always", error_model="numpy")
def _hll(hl, ul, vl, hr, ur, vr, g):
    """HLL flux (mass, normal momentum, tangential momentum) across a face, states left and
    right as (depth, normal velocity, tangential velocity), gravity g (m/s²); zero when both
    sides are dry.

    Written with selections, no branches, so that the face loop vectorises: every case (dry
    sides, supercritical flow) is computed and the right one picked, the same values as the
    cases written out."""
    cl = math.sqrt(g * hl)
    cr = math.sqrt(g * hr)
    sl = min(ul - cl, ur - cr)
    sr = max(ul + cl, ur + cr)
    sl = ul - cl if hr <= 0.0 else sl
    sr = ul + 2.0 * cl if hr <= 0.0 else sr
    sl = ur - 2.0 * cr if hl <= 0.0 else sl
    sr = ur + cr if hl <= 0.0 else sr
    fl0 = hl * ul
    fl1 = hl * ul * ul + 0.5 * g * hl * hl
    fl2 = hl * ul * vl
    fr0 = hr * ur
    fr1 = hr * ur * ur + 0.5 * g * hr * hr
    fr2 = hr * ur * vr
    w = 1.0 / (sr - sl)  # inf when both sides are dry: that case is picked away below
    ss = sl * sr
    s0 = (sr * fl0 - sl * fr0 + ss * (hr - hl)) * w
    s1 = (sr * fl1 - sl * fr1 + ss * (hr * ur - hl * ul)) * w
    s2 = (sr * fl2 - sl * fr2 + ss * (hr * vr - hl * vl)) * w
    dry = (hl <= 0.0) & (hr <= 0.0)
    left = sl >= 0.0
    right = sr <= 0.0
    return (0.0 if dry else (fl0 if left else (fr0 if right else s0)),
            0.0 if dry else (fl1 if left else (fr1 if right else s1)),
            0.0 if dry else (fl2 if left else (fr2 if right else s2)))


@nb.njit(cache=True, inline="always", error_model="numpy")
def _minmod(a, b):
    m = a if abs(a) < abs(b) else b  # selections, not branches: the signs are unpredictable
    return m if a * b > 0.0 else 0.0


@nb.njit(cache=True, error_model="numpy")
def _slopes(act, step, h, u, v, eta, sh, su, sv, se) -> None:
    """Limited (minmod) slopes of h, u, v and η = h + B along one direction (neighbour offset
    ``step`` in the flat index: 1 for x, nx + 2 for y) into sh, su, sv, se; 0 next to a wall
    and in dry cells with dry neighbours. (Selections and unsigned indices: the loop
    vectorises; the first and last ``step`` cells are padding, their slopes 0.)"""
    n = act.shape[0]
    for k in range(min(step, n)):
        sh[k] = su[k] = sv[k] = se[k] = 0.0
        sh[n - 1 - k] = su[n - 1 - k] = sv[n - 1 - k] = se[n - 1 - k] = 0.0
    us = np.uint64(step)
    for i in range(n - 2 * step):
        k = np.uint64(step + i)
        km, kp = k - us, k + us
        flat = (act[k] == 0) | (act[km] == 0) | (act[kp] == 0) | (
            (h[k] <= 0.0) & (h[km] <= 0.0) & (h[kp] <= 0.0))
        sh[k] = 0.0 if flat else _minmod(h[k] - h[km], h[kp] - h[k])
        su[k] = 0.0 if flat else _minmod(u[k] - u[km], u[kp] - u[k])
        sv[k] = 0.0 if flat else _minmod(v[k] - v[km], v[kp] - v[k])
        se[k] = 0.0 if flat else _minmod(eta[k] - eta[km], eta[kp] - eta[k])


@nb.njit(cache=True, error_model="numpy")
def _faces(nx, ny, direction, act, h, un, ut, eta, gn, sh, sn, st, se, dn, dmn, dmt, inv_d,
           flux):
    """All faces of one direction (0: x, 1: y) of the reconstructed state: hydrostatic
    reconstruction, HLL, the Audusse pressure corrections, and walls; their rates added to
    dn, dmn, dmt. un, ut : velocity normal and tangential to the faces; eta = h + B; sh, sn,
    st, se : their limited slopes along the direction; flux (4, N) scratch.

    Face (k, k + step) is stored at k: first every face as if between two water cells (a
    loop without branches, which vectorises; faces touching a wall cell or between two dry
    cells give 0), then the wall faces (few: a scalar loop), then each cell takes the rates
    of its two faces, the lower one's first (the order of the face-by-face sums)."""
    stride = nx + 2
    step = 1 if direction == 0 else stride
    us = np.uint64(step)
    # the faces: x, of the rows 1..ny (the padding columns included); y, rows 0..ny
    k_lo = stride if direction == 0 else 1
    k_hi = (ny + 1) * stride - 1 if direction == 0 else ny * stride + nx + 1
    f_m, f_l, f_r, f_t = flux[0], flux[1], flux[2], flux[3]
    for i in range(k_hi - k_lo):
        kl = np.uint64(k_lo + i)
        kr = kl + us
        g = 0.5 * (gn[kl] + gn[kr])
        hl = max(h[kl] + 0.5 * sh[kl], 0.0)
        hr = max(h[kr] - 0.5 * sh[kr], 0.0)
        bl = eta[kl] + 0.5 * se[kl] - (h[kl] + 0.5 * sh[kl])
        br = eta[kr] - 0.5 * se[kr] - (h[kr] - 0.5 * sh[kr])
        bs = max(bl, br)
        hls = max(0.0, hl + bl - bs)
        hrs = max(0.0, hr + br - bs)
        f0, f1, f2 = _hll(hls, un[kl] + 0.5 * sn[kl], ut[kl] + 0.5 * st[kl],
                          hrs, un[kr] - 0.5 * sn[kr], ut[kr] - 0.5 * st[kr], g)
        on = (act[kl] != 0) & (act[kr] != 0) & ~((h[kl] <= 0.0) & (h[kr] <= 0.0))
        f_m[kl] = f0 * inv_d if on else 0.0
        f_l[kl] = (f1 + 0.5 * g * (hl * hl - hls * hls)) * inv_d if on else 0.0
        f_r[kl] = (f1 + 0.5 * g * (hr * hr - hrs * hrs)) * inv_d if on else 0.0
        f_t[kl] = f2 * inv_d if on else 0.0
    for kl in range(k_lo, k_hi):  # walls: the HLL flux against the mirrored state
        kr = kl + step
        al = act[kl] != 0
        if al == (act[kr] != 0):
            continue
        k = kl if al else kr
        hk = h[k]
        if hk > 0.0:
            u = un[k] if al else -un[k]
            _, f1, _ = _hll(hk, u, ut[k], hk, -u, ut[k], gn[k])
            if al:
                f_l[kl] = f1 * inv_d
            else:
                f_r[kl] = f1 * inv_d
    for i in range(ny * stride):
        k = np.uint64(stride + i)
        km = k - us
        wet = act[k] != 0
        dn[k] = (dn[k] + f_m[km]) - f_m[k] if wet else dn[k]
        dmn[k] = (dmn[k] + f_r[km]) - f_l[k] if wet else dmn[k]
        dmt[k] = (dmt[k] + f_t[km]) - f_t[k] if wet else dmt[k]


@nb.njit(cache=True, error_model="numpy")
def head_field(act, cx, cy, bed, g0, amat, gn, gx, gy, bpot) -> None:
    """Effective gravity of every water cell (module docstring) at its floor point r = (x, y,
    b) (body axes, from G), for g_e(r) = g0 − A r with g0 = Rᵀ(0, 0, −g) − a_G and A = [α]× +
    [ω]×[ω]× (3, 3):

    gn ← −g_e,z, the normal gravity (m/s², clamped to ≥ 1e-3 |g0|: the layer never floats
    free here); bpot ← B = Φ(r)/g_n0, the "bed" of the hydrostatic reconstruction, with Φ(r) =
    −g0·r + ½ rᵀ A_s r the potential of the conservative part of g_e (A_s the symmetric part
    of A: the centripetal field) and g_n0 = −g0_z; (gx, gy) ← the in-plane part of the
    non-conservative rest, −(α × r) (m/s²), an explicit source.
    """
    g_ref = max(-g0[2], 1e-3 * math.sqrt(g0[0] * g0[0] + g0[1] * g0[1] + g0[2] * g0[2]))
    inv_g = 1.0 / g_ref
    g_low = 1e-3 * g_ref
    # the field's coefficients as scalars (loads from g0 and amat inside the loop would have
    # to be repeated: the compiler cannot tell them apart from the outputs)
    g0x, g0y, g0z = g0[0], g0[1], g0[2]
    a00, a11, a22 = amat[0, 0], amat[1, 1], amat[2, 2]
    a20, a21 = amat[2, 0], amat[2, 1]
    s01 = 0.5 * (amat[0, 1] + amat[1, 0])
    s02 = 0.5 * (amat[0, 2] + amat[2, 0])
    s12 = 0.5 * (amat[1, 2] + amat[2, 1])
    w01 = 0.5 * (amat[0, 1] - amat[1, 0])
    w02 = 0.5 * (amat[0, 2] - amat[2, 0])
    w12 = 0.5 * (amat[1, 2] - amat[2, 1])
    for k in range(act.shape[0]):  # selections, not branches: the loop vectorises
        wet = act[k] != 0
        x, y, z = cx[k], cy[k], bed[k]
        phi = -(g0x * x + g0y * y + g0z * z) + 0.5 * (
            a00 * x * x + a11 * y * y + a22 * z * z
            + 2.0 * (s01 * x * y + s02 * x * z + s12 * y * z))
        gn[k] = max(-(g0z - (a20 * x + a21 * y + a22 * z)), g_low) if wet else gn[k]
        bpot[k] = phi * inv_g if wet else bpot[k]
        gx[k] = -(w01 * y + w02 * z) if wet else gx[k]
        gy[k] = -(-w01 * x + w12 * z) if wet else gy[k]


@nb.njit(cache=True, error_model="numpy")
def max_rate(nx, ny, dx, dy, act, h, hu, hv, gn, rates) -> float:
    """max over water cells of Σ_dir (|u| + c)/Δ (1/s), with 2c for a cell next to a dry one
    (the speed of a front running onto a dry floor): the CFL rate of a sub-step (a direction
    with one cell counts nothing). rates (N,) scratch: each cell's rate."""
    fx = 1.0 / dx if nx > 1 else 0.0
    fy = 1.0 / dy if ny > 1 else 0.0
    stride = nx + 2
    us = np.uint64(stride)
    one = np.uint64(1)
    rate = 0.0
    # the water cells lie in rows 1..ny (the rest is padding); selections and unsigned
    # indices, so the loop vectorises
    for i in range(ny * stride):
        k = np.uint64(stride + i)
        hk = h[k]
        c = math.sqrt(gn[k] * hk)
        front = ((act[k - one] != 0) & (h[k - one] <= 0.0)) | (
            (act[k + one] != 0) & (h[k + one] <= 0.0)) | (
            (act[k - us] != 0) & (h[k - us] <= 0.0)) | (
            (act[k + us] != 0) & (h[k + us] <= 0.0))
        c = 2.0 * c if front else c
        moving = hk > H_DRY
        u = abs(hu[k]) / hk if moving else 0.0
        v = abs(hv[k]) / hk if moving else 0.0
        r = (u + c) * fx + (v + c) * fy
        rates[k] = r if (act[k] != 0) & (hk > 0.0) else 0.0
    for i in range(ny * stride):  # (numba's max-reductions do not vectorise)
        r = rates[stride + i]
        if r > rate:
            rate = r
    return rate


@nb.njit(cache=True, error_model="numpy")
def _primitives(act, h, hu, hv, bpot, work) -> None:
    """Work rows 0, 1, 8 ← u, v (0 in a cell thinner than H_DRY) and η = h + B; rows 2-4
    (the rates) ← 0."""
    u, v, dn, dmx, dmy, eta = work[0], work[1], work[2], work[3], work[4], work[8]
    for k in range(act.shape[0]):  # selections, not branches: the loop vectorises
        dn[k] = 0.0
        dmx[k] = 0.0
        dmy[k] = 0.0
        hk = h[k]
        moving = (act[k] != 0) & (hk > H_DRY)
        u[k] = hu[k] / hk if moving else 0.0
        v[k] = hv[k] / hk if moving else 0.0
        eta[k] = hk + bpot[k]


@nb.njit(cache=True, inline="always", error_model="numpy")
def sub_step_length(rate, t, duration) -> float:
    """The next sub-step (s) from t toward ``duration`` at the CFL rate (1/s, :func:`max_rate`):
    CFL / rate, or what is left when that is less (a remainder below 1e-9 of the duration is
    taken along)."""
    dt = duration - t
    if rate * dt > CFL:
        dt = CFL / rate
        if duration - t - dt < 1e-9 * duration:
            dt = duration - t
    return dt


@nb.njit(cache=True, error_model="numpy")
def _hancock_rates(nx, ny, dx, dy, act, h, hu, hv, gn, gx, gy, bpot, omega_z, dt,
                   work) -> None:
    """Rates d(h, hu, hv)/dt of the MUSCL–Hancock scheme into work rows 2-4: limited slopes
    of h, u, v and η = h + B in both directions, each cell's primitive state advanced by
    dt/2 with them (the quasi-linear equations: h_t = −u·∇h − h ∇·u, u_t = −(u·∇)u − g_n ∇η +
    g + Coriolis; a layer at rest has zero slopes of η and u, so it stays at rest), then the
    faces of the predicted state (:func:`_faces`) and the sources at dt/2 (Toro 2001, §14.4;
    van Leer 1984). One flux evaluation per sub-step, second order in space and time."""
    u, v, dn, dmx, dmy, eta = work[0], work[1], work[2], work[3], work[4], work[8]
    shx, sux, svx, sex = work[9], work[10], work[11], work[12]
    shy, suy, svy, sey = work[13], work[14], work[15], work[18]
    hp, up, vp, ep = work[19], work[20], work[21], work[22]
    n = act.shape[0]
    stride = nx + 2
    _primitives(act, h, hu, hv, bpot, work)
    _slopes(act, 1, h, u, v, eta, shx, sux, svx, sex)
    _slopes(act, stride, h, u, v, eta, shy, suy, svy, sey)
    idx, idy = 1.0 / dx, 1.0 / dy
    half = 0.5 * dt
    two_r = 2.0 * omega_z
    for k in range(n):  # the predictor (selections: the loop vectorises)
        wet = act[k] != 0
        hk, uk, vk = h[k], u[k], v[k]
        ht = -(uk * shx[k] + hk * sux[k]) * idx - (vk * shy[k] + hk * svy[k]) * idy
        moving = hk > H_DRY
        ut = -uk * sux[k] * idx - vk * suy[k] * idy - gn[k] * (sex[k] * idx) + gx[k] \
            + two_r * vk if moving else 0.0
        vt = -uk * svx[k] * idx - vk * svy[k] * idy - gn[k] * (sey[k] * idy) + gy[k] \
            - two_r * uk if moving else 0.0
        hpk = max(hk + half * ht, 0.0)
        hp[k] = hpk if wet else 0.0
        up[k] = uk + half * ut if wet else 0.0
        vp[k] = vk + half * vt if wet else 0.0
        ep[k] = eta[k] + (hpk - hk) if wet else bpot[k]
    if nx >= 1:
        _faces(nx, ny, 0, act, hp, up, vp, ep, gn, shx, sux, svx, sex, dn, dmx, dmy, idx,
               work[23:27])
    if ny >= 1:
        _faces(nx, ny, 1, act, hp, vp, up, ep, gn, shy, svy, suy, sey, dn, dmy, dmx, idy,
               work[23:27])
    for k in range(n):
        wet = act[k] != 0
        hk = hp[k]
        # centred bed terms of the reconstruction (Audusse et al. 2004), then sources
        mx = dmx[k] + (-gn[k] * hk * (sex[k] - shx[k]) * idx + hk * gx[k] + two_r * hk * vp[k])
        my = dmy[k] + (-gn[k] * hk * (sey[k] - shy[k]) * idy + hk * gy[k] - two_r * hk * up[k])
        dmx[k] = mx if wet else dmx[k]
        dmy[k] = my if wet else dmy[k]


@nb.njit(cache=True, error_model="numpy")
def _euler(act, h, hu, hv, dt, work) -> None:
    """(h, hu, hv) += dt · rates (work rows 2-4); a cell thinner than H_DRY stops."""
    dn, dmx, dmy = work[2], work[3], work[4]
    for k in range(act.shape[0]):  # selections, not branches: the loop vectorises
        wet = act[k] != 0
        hk = h[k]
        hn = hk + dt * dn[k]
        stop = hn <= H_DRY
        h[k] = (max(hn, 0.0) if stop else hn) if wet else hk
        hu[k] = (0.0 if stop else hu[k] + dt * dmx[k]) if wet else hu[k]
        hv[k] = (0.0 if stop else hv[k] + dt * dmy[k]) if wet else hv[k]


@nb.njit(cache=True, error_model="numpy")
def _friction(act, h, hu, hv, gn, manning, dt, cbrt_h) -> None:
    """Manning's friction over dt, implicitly: q ← q / (1 + dt g_n n² |q| / (h² h^{1/3})),
    with h^{1/3} from ``cbrt_h`` (:func:`cube_roots`, refreshed once per ship step: the
    factor's depth exponent is weak, a 10 % change of depth moves it by 3 %)."""
    m2 = manning * manning
    if m2 <= 0.0:
        return
    for k in range(act.shape[0]):  # selections, not branches: the loop vectorises
        hk = h[k]
        qx, qy = hu[k], hv[k]
        q2 = qx * qx + qy * qy
        # (where a cell is skipped, f is computed but not used: no water, or no momentum)
        on = (act[k] != 0) & (hk > H_DRY) & (q2 != 0.0)
        f = 1.0 / (1.0 + dt * gn[k] * m2 * math.sqrt(q2) / (hk * hk * max(cbrt_h[k], 1e-2)))
        hu[k] = qx * f if on else qx
        hv[k] = qy * f if on else qy


@nb.njit(cache=True, error_model="numpy")
def is_dry(act, h, hu, hv) -> bool:
    """Whether no water cell holds water or momentum (h = hu = hv = 0 exactly in every cell
    with act ≠ 0). Such a layer is left exactly as it is by :func:`substep` (every face dry:
    zero HLL fluxes; every source and the friction proportional to h), and its CFL rate
    (:func:`max_rate`) is 0, so a caller may skip both (``tests/test_shallow_water.py``
    checks the no-op bit for bit). Counted as an integer sum, so the loop vectorises."""
    n = 0
    for k in range(act.shape[0]):
        n += np.int64((act[k] != 0) & ((h[k] != 0.0) | (hu[k] != 0.0) | (hv[k] != 0.0)))
    return n == 0


@nb.njit(cache=True, error_model="numpy")
def cube_roots(act, h, out) -> None:
    """out ← h^{1/3} of every water cell (for :func:`_friction`), by :func:`_cbrt` (within one
    ulp of the exact root), in a loop that vectorises."""
    for k in range(act.shape[0]):
        out[k] = _cbrt(h[k]) if act[k] != 0 and h[k] > 0.0 else 0.0


@intrinsic
def _as_int(typingctx, x):
    """The bits of a float64 as an int64."""
    def codegen(context, builder, signature, args):
        return builder.bitcast(args[0], context.get_value_type(types.int64))
    return types.int64(types.float64), codegen


@intrinsic
def _as_float(typingctx, x):
    """The float64 of an int64's bits."""
    def codegen(context, builder, signature, args):
        return builder.bitcast(args[0], context.get_value_type(types.float64))
    return types.float64(types.int64), codegen


# The cube root's first guess: the bits of x, read as an integer, divided by 3 and offset so
# that cube_root(1) ≈ 1 — a third of x's exponent and (roughly) of its log-mantissa (the
# integer-arithmetic trick of Blinn 1997, "Floating-point tricks", IEEE Computer Graphics and
# Applications 17(4)). The offset is (2/3)·1023·2⁵² (exact at x = 1) less 0.0335·2⁵², which
# balances the guess's relative error over every mantissa to within ±3.2 % (found here by
# scanning the offset over 2·10⁵ log-uniform x; 5.8 % one-sided without it).
_CBRT_GUESS = (682 << 52) - round(0.0335 * 2.0**52)


@nb.njit(cache=True, inline="always", error_model="numpy")
def _cbrt(x: float) -> float:
    """x^{1/3} for a finite x > 0, within one unit in the last place of the exact root
    (measured 0.92 ulp at most against 50-digit references over every exponent, subnormals
    included: ``tests/test_shallow_water.py``), branch-free so that :func:`cube_roots`
    vectorises, and without the C library's ``frexp``/``ldexp`` calls (~20 ns a cell of the
    Ro-Ro's deck).

    The guess y₀ of :data:`_CBRT_GUESS` (relative error ≤ 3.2 %), then three Halley steps for
    f(y) = y³ − x, written as corrections, y ← y − y (y³ − x)/(2y³ + x) (cubic convergence:
    3e-2 → 3e-5 → 3e-14 → round-off; the correction's ratio is formed before the product with
    y, which would underflow for x below ~1e-250). A subnormal x is scaled by 2⁵⁴ first and
    its root by 2⁻¹⁸, an x above 10³⁰⁰ by 2⁻⁵⁴ and 2¹⁸."""
    sub = x < 2.2250738585072014e-308
    big = x > 1e300  # 2y³ + x would overflow near the largest floats
    xs = x * 18014398509481984.0 if sub else (x * 5.551115123125783e-17 if big else x)
    # b/3 in floating point: exact enough for a guess (b < 2⁶³, 53 bits kept) and, unlike the
    # integer division, vectorised
    y = _as_float(np.int64(float(_as_int(xs)) * (1.0 / 3.0)) + _CBRT_GUESS)
    for _ in range(3):
        t = y * y * y
        y = y - y * ((t - xs) / (2.0 * t + xs))
    return y * (3.814697265625e-06 if sub else (262144.0 if big else 1.0))


@nb.njit(cache=True, error_model="numpy")
def substep(nx, ny, dx, dy, act, h, hu, hv, gn, gx, gy, bpot, omega_z, manning, dt,
            work) -> None:
    """Advance (h, hu, hv) of one room by one sub-step dt (s) of MUSCL–Hancock
    (:func:`_hancock_rates`), then the friction over dt (split: implicit, after the flow
    step), under the fields of :func:`head_field` and the yaw rate omega_z (rad/s, the
    Coriolis term); manning : Manning's n (s/m^{1/3}). work : :func:`make_work` scratch, its
    row 17 the cells' h^{1/3} (:func:`cube_roots`)."""
    _hancock_rates(nx, ny, dx, dy, act, h, hu, hv, gn, gx, gy, bpot, omega_z, dt, work)
    _euler(act, h, hu, hv, dt, work)
    _friction(act, h, hu, hv, gn, manning, dt, work[17])


@nb.njit(cache=True, error_model="numpy")
def advance(nx, ny, dx, dy, act, bed, cx, cy, h, hu, hv, g0, amat, omega_z, manning,
            duration, work) -> int:
    """Advance one room over ``duration`` (s) under a fixed effective-gravity field (g0, amat
    of :func:`head_field`) in CFL sub-steps; returns their number."""
    gn, gx, gy, bpot = work[5], work[6], work[7], work[16]
    head_field(act, cx, cy, bed, g0, amat, gn, gx, gy, bpot)
    cube_roots(act, h, work[17])
    t = 0.0
    n_sub = 0
    while t < duration:
        dt = sub_step_length(max_rate(nx, ny, dx, dy, act, h, hu, hv, gn, work[27]), t,
                             duration)
        substep(nx, ny, dx, dy, act, h, hu, hv, gn, gx, gy, bpot, omega_z, manning, dt, work)
        t += dt
        n_sub += 1
    return n_sub


def make_work(n: int) -> np.ndarray:
    """Scratch of :func:`advance` for a room of n padded cells, (28, n): rows 0-1 u, v, 2-4
    the rates, 5-7 the fields g_n, g_x, g_y, 8 η, 9-12 and 13-15, 18 the x and y slopes, 16 B,
    17 h^{1/3} (:func:`cube_roots`), 19-22 the predicted state, 23-26 the face rates
    (:func:`_faces`), 27 the cells' CFL rates (:func:`max_rate`)."""
    return np.zeros((28, n))
