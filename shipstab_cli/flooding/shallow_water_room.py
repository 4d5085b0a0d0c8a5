"""A shallow-water room coupled to the ship: its effective gravity from the ship's motion, its
opening flows cell by cell, its force, moment and mass matrix on the ship (design §6.6).

The layer itself is solved by :mod:`shipstab_cli.flooding.shallow_water`. The water is a set
of columns: cell k holds the mass m_k = ρ μ A h_k (A the cell area, μ the permeability) at
r_k = (x_k, y_k, b_k + h_k/2) (body axes, from G), moving relative to the ship with the
momentum p_k = ρ μ A (hu_k, hv_k, 0). Newton's law for the water, summed over the columns,
gives its force and moment on the ship (body axes, about G):

    F = Σ m_k (g_b − a_k) − (Ṗ + 2 ω × P),            P = Σ p_k
    M = Σ r_k × m_k (g_b − a_k) − (Ḣ + 2 Σ r_k × (ω × p_k)),   H = Σ r_k × p_k

with a_k = a_G + α × r_k + ω × (ω × r_k) the acceleration of the ship's point r_k. The first
terms are the water moving with the ship: its weight at the columns and its rigid-body
inertia, which enters the ship's mass matrix (:func:`room_mass`: m, m r_c and the columns'
inertia Σ m_k(|r_k|² I − r_k r_kᵀ), so the ship's acceleration is solved for with the water's
inertia implicitly, and the rest of a_k, m_k(ω × u + ω × (ω × r_k)) with u the velocity of G,
as forces: the rigid water's Coriolis–centripetal terms, which the quasi-static model
neglects). The rest is the flow relative to the ship: Ṗ and Ḣ are the rates of
its momentum and angular momentum over the ship's step from the layer's own sub-steps
(the momentum the opening jets bring in or carry out excluded: the sea's pressure drives the
jets, not the ship), the Coriolis terms from the momenta. This is the pressure of the water
on the floor and walls, consistent with the layer's momentum balance by construction: over a
step the ship receives exactly the impulse that the layer's relative momentum loses (tested:
a ship free in sway only with sloshing water keeps the momentum of ship + water to round-off).

Coupling order (explicit, first order in the ship's step dt): at the start of each step
t_n → t_n + dt (:func:`room_advance`, called by the kernel in the step's first stage, after
the wave table of t_n is built) the layer is advanced over the whole step in CFL sub-steps
under the effective gravity of the ship's state at t_n, its attitude extrapolated with its
angular rates and its accelerations those of the previous step's last stage; the opening
flows are exchanged after each sub-step with the sea level of t_n. The ship's step then sees
the water's mass distribution interpolated linearly between the layer at t_n and at t_n + dt
(its weight, moment and mass matrix at each stage's time) and the relative-flow forces of the
advance. The room's state slice y[base + c] holds its water volume (m³, μ applied) at t_n;
the layer itself (h, hu, hv per cell) is the model's own state, advanced outside the
Runge–Kutta stages (whose weights would not keep depths non-negative, at four solves per
step).
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np

from .. import _jitcache  # noqa: F401  (numba's cache: stamped by every kernel source)
from ..waves.table import _EPS_Z, _interp
from .flow import panel_flow
from .shallow_water import (
    cube_roots,
    head_field,
    is_dry,
    max_rate,
    sub_step_length,
    substep,
)

N_SUM = 24
"""Sums of a layer (:func:`layer_sums`): [0] mass (kg); [1:4] Σ m r; [4:10] Σ m r rᵀ (xx, yy,
zz, xy, xz, yz); [10:13] P; [13:16] H; [16] Σ r·p; [17:23] Q = Σ p rᵀ, rows x and y; [23]
volume (m³, μ applied). Body axes from G, SI."""


@nb.njit(cache=True, error_model="numpy")
def layer_sums(k0, n, act, geo, u, rho, mu_a, out) -> None:
    """The sums of :data:`N_SUM` of one room's layer (cells k0 … k0 + n − 1; geo (3, N) the
    cells' x, y, floor z from G; u (3, N) h, hu, hv; ρ kg/m³; mu_a = μ A m²) into out."""
    # the sums in locals, not in ``out``: numba cannot tell ``out`` from the inputs, so each
    # += on it would be a load and a store per cell (the same sums in the same order)
    s0 = s1 = s2 = s3 = s4 = s5 = s6 = s7 = s8 = s9 = s10 = s11 = 0.0
    s13 = s14 = s15 = s16 = s17 = s18 = s19 = s20 = s21 = s22 = s23 = 0.0
    rma = rho * mu_a
    for k in range(k0, k0 + n):
        h = u[0, k]
        if act[k] == 0 or h <= 0.0:
            continue
        m = rma * h
        x, y, z = geo[0, k], geo[1, k], geo[2, k] + 0.5 * h
        px, py = rma * u[1, k], rma * u[2, k]
        s0 += m
        s1 += m * x
        s2 += m * y
        s3 += m * z
        s4 += m * x * x
        s5 += m * y * y
        s6 += m * (z * z + h * h / 12.0)
        s7 += m * x * y
        s8 += m * x * z
        s9 += m * y * z
        s10 += px
        s11 += py
        s13 += -z * py
        s14 += z * px
        s15 += x * py - y * px
        s16 += x * px + y * py
        s17 += px * x
        s18 += px * y
        s19 += px * z
        s20 += py * x
        s21 += py * y
        s22 += py * z
        s23 += mu_a * h
    out[0], out[1], out[2], out[3], out[4], out[5] = s0, s1, s2, s3, s4, s5
    out[6], out[7], out[8], out[9], out[10], out[11] = s6, s7, s8, s9, s10, s11
    out[12] = 0.0  # (no vertical momentum: the layer flows in the floor's plane)
    out[13], out[14], out[15], out[16], out[17] = s13, s14, s15, s16, s17
    out[18], out[19], out[20], out[21], out[22], out[23] = s18, s19, s20, s21, s22, s23


@nb.njit(cache=True, error_model="numpy")
def lake_at_rest(k0, n, act, geo, u, g0, volume, area_mu, amat, work) -> None:
    """Fill one room's layer with ``volume`` (m³, μ applied) at rest under the uniform
    gravity g0 (body axes, m/s²): h = max(0, η − B) with B of :func:`head_field` and η by
    bisection on the volume μ A Σ h (then scaled to it exactly). amat (3, 3) scratch."""
    for i in range(3):
        for j in range(3):
            amat[i, j] = 0.0
    gn, gx, gy, bpot = work[5], work[6], work[7], work[16]
    act_r = act[k0:k0 + n]
    head_field(act_r, geo[0, k0:k0 + n], geo[1, k0:k0 + n], geo[2, k0:k0 + n], g0, amat,
               gn, gx, gy, bpot)
    lo, hi = np.inf, -np.inf
    n_wet = 0
    for i in range(n):
        u[1, k0 + i] = 0.0
        u[2, k0 + i] = 0.0
        u[0, k0 + i] = 0.0
        if act_r[i] != 0:
            lo = min(lo, bpot[i])
            hi = max(hi, bpot[i])
            n_wet += 1
    if volume <= 0.0 or n_wet == 0:
        return
    hi += volume / (area_mu * n_wet)  # every cell below this level: more than the volume
    for _ in range(200):
        eta = 0.5 * (lo + hi)
        v = 0.0
        for i in range(n):
            if act_r[i] != 0 and eta > bpot[i]:
                v += eta - bpot[i]
        if v * area_mu > volume:
            hi = eta
        else:
            lo = eta
        if hi - lo < 1e-13 * max(1.0, abs(eta)):
            break
    eta = 0.5 * (lo + hi)
    v = 0.0
    for i in range(n):
        if act_r[i] != 0 and eta > bpot[i]:
            v += eta - bpot[i]
    scale = volume / (v * area_mu) if v > 0.0 else 0.0
    for i in range(n):
        if act_r[i] != 0 and eta > bpot[i]:
            u[0, k0 + i] = (eta - bpot[i]) * scale


@nb.njit(cache=True, inline="always", error_model="numpy")
def add_offset_mass(amat, m, sx, sy, sz) -> None:
    """amat (6, 6) += the translational block of a mass m (kg) whose first moment about G is
    (sx, sy, sz) = m r (body axes, kg m): m I and the couplings −[m r]× (upper right),
    [m r]× (lower left)."""
    for i in range(3):
        amat[i, i] += m
    amat[0, 4] += sz
    amat[0, 5] -= sy
    amat[1, 3] -= sz
    amat[1, 5] += sx
    amat[2, 3] += sy
    amat[2, 4] -= sx
    amat[4, 0] += sz
    amat[5, 0] -= sy
    amat[3, 1] -= sz
    amat[5, 1] += sx
    amat[3, 2] += sy
    amat[4, 2] -= sx


@nb.njit(cache=True, inline="always", error_model="numpy")
def _mu_a(sw_flt, r):
    """μ A of room r's cells (m²)."""
    return sw_flt[r, 3] * sw_flt[r, 0] * sw_flt[r, 1]


@nb.njit(cache=True, inline="always", error_model="numpy")
def _lerp(s0, s1, i, th):
    return s0[i] + th * (s1[i] - s0[i])


@nb.njit(cache=True, error_model="numpy")
def room_stage(r, c, t, rot, nu, g, sw, wcen, fh) -> None:
    """Shallow-water room r (compartment c) at a stage at time t: the water's weight and
    relative-flow force and moment into fh (6,) (earth axes, about G; N, N·m), its centroid
    into wcen[c] (earth axes from G). nu (6,) the ship's body velocities (u, v, w, p, q, r)
    (m/s, rad/s); the mass distribution is interpolated over the step (module docstring)."""
    sw_sum, sw_rel, sw_time = sw[6], sw[7], sw[11]
    dt = sw_time[1]
    th = min(max((t - sw_time[0]) / dt, 0.0), 1.0) if dt > 0.0 else 0.0
    sw_time[2] = th
    s0, s1 = sw_sum[r, 0], sw_sum[r, 1]
    m = _lerp(s0, s1, 0, th)
    # Σ m r on the flow's quadratic over the step: the linear interpolation + ½ S̈ τ (τ − dt)
    qc = 0.5 * th * dt * (th * dt - dt)
    rel = sw_rel[r]
    bx = _lerp(s0, s1, 1, th) + qc * rel[0]
    by = _lerp(s0, s1, 2, th) + qc * rel[1]
    bz = _lerp(s0, s1, 3, th) + qc * rel[2]
    ex = rot[0, 0] * bx + rot[0, 1] * by + rot[0, 2] * bz
    ey = rot[1, 0] * bx + rot[1, 1] * by + rot[1, 2] * bz
    ez = rot[2, 0] * bx + rot[2, 1] * by + rot[2, 2] * bz
    if m > 0.0:
        wcen[c, 0] = ex / m
        wcen[c, 1] = ey / m
        wcen[c, 2] = ez / m
    fh[2] -= g * m
    fh[3] -= g * ey
    fh[4] += g * ex
    # relative flow (body axes): F = −S̈ − 2 ω × Ṡ (S = Σ m r, the flow's quadratic over the
    # step), M = −Ḣ − 2 (ω s − Q ω) (from the layer's momenta)
    vel = sw[16]
    tau = th * dt
    px = vel[r, 3] + rel[0] * tau
    py = vel[r, 4] + rel[1] * tau
    pz = vel[r, 5] + rel[2] * tau
    ss = _lerp(s0, s1, 16, th)
    wx, wy, wz = nu[3], nu[4], nu[5]
    qwx = _lerp(s0, s1, 17, th) * wx + _lerp(s0, s1, 18, th) * wy + _lerp(s0, s1, 19, th) * wz
    qwy = _lerp(s0, s1, 20, th) * wx + _lerp(s0, s1, 21, th) * wy + _lerp(s0, s1, 22, th) * wz
    f0 = -rel[0] - 2.0 * (wy * pz - wz * py)
    f1 = -rel[1] - 2.0 * (wz * px - wx * pz)
    f2 = -rel[2] - 2.0 * (wx * py - wy * px)
    m0 = -rel[3] - 2.0 * (wx * ss - qwx)
    m1 = -rel[4] - 2.0 * (wy * ss - qwy)
    m2 = -rel[5] - 2.0 * (wz * ss)
    # the water moving with the ship: −m ω × u − ω × (ω × S₁) and −S₁ × (ω × u) − ω × (I_w ω)
    # (the rest of its rigid-body acceleration, u̇ + α × r, is in the mass matrix)
    wu0 = wy * nu[2] - wz * nu[1]
    wu1 = wz * nu[0] - wx * nu[2]
    wu2 = wx * nu[1] - wy * nu[0]
    ws0 = wy * bz - wz * by
    ws1 = wz * bx - wx * bz
    ws2 = wx * by - wy * bx
    f0 -= m * wu0 + (wy * ws2 - wz * ws1)
    f1 -= m * wu1 + (wz * ws0 - wx * ws2)
    f2 -= m * wu2 + (wx * ws1 - wy * ws0)
    xx, yy, zz = _lerp(s0, s1, 4, th), _lerp(s0, s1, 5, th), _lerp(s0, s1, 6, th)
    xy, xz, yz = _lerp(s0, s1, 7, th), _lerp(s0, s1, 8, th), _lerp(s0, s1, 9, th)
    iw0 = (yy + zz) * wx - xy * wy - xz * wz
    iw1 = -xy * wx + (xx + zz) * wy - yz * wz
    iw2 = -xz * wx - yz * wy + (xx + yy) * wz
    m0 -= (by * wu2 - bz * wu1) + (wy * iw2 - wz * iw1)
    m1 -= (bz * wu0 - bx * wu2) + (wz * iw0 - wx * iw2)
    m2 -= (bx * wu1 - by * wu0) + (wx * iw1 - wy * iw0)
    for a in range(3):
        fh[a] += rot[a, 0] * f0 + rot[a, 1] * f1 + rot[a, 2] * f2
        fh[3 + a] += rot[a, 0] * m0 + rot[a, 1] * m1 + rot[a, 2] * m2


@nb.njit(cache=True, error_model="numpy")
def room_mass(r, sw, amat) -> None:
    """Add room r's water, moving with the ship, to the mass matrix amat (6, 6) (body axes,
    about G): m [[I, −[r_c]×], [[r_c]×, ·]] and the columns' inertia tr(S₂) I − S₂ with S₂ =
    Σ m_k r_k r_kᵀ, at the stage's time (:func:`room_stage` set it)."""
    sw_sum, sw_rel, sw_time = sw[6], sw[7], sw[11]
    th, dt = sw_time[2], sw_time[1]
    s0, s1 = sw_sum[r, 0], sw_sum[r, 1]
    m = _lerp(s0, s1, 0, th)
    if m <= 0.0:
        return
    qc = 0.5 * th * dt * (th * dt - dt)
    sx = _lerp(s0, s1, 1, th) + qc * sw_rel[r, 0]
    sy = _lerp(s0, s1, 2, th) + qc * sw_rel[r, 1]
    sz = _lerp(s0, s1, 3, th) + qc * sw_rel[r, 2]
    xx, yy, zz = _lerp(s0, s1, 4, th), _lerp(s0, s1, 5, th), _lerp(s0, s1, 6, th)
    xy, xz, yz = _lerp(s0, s1, 7, th), _lerp(s0, s1, 8, th), _lerp(s0, s1, 9, th)
    add_offset_mass(amat, m, sx, sy, sz)
    amat[3, 3] += yy + zz
    amat[4, 4] += xx + zz
    amat[5, 5] += xx + yy
    amat[3, 4] -= xy
    amat[4, 3] -= xy
    amat[3, 5] -= xz
    amat[5, 3] -= xz
    amat[4, 5] -= yz
    amat[5, 4] -= yz


@nb.njit(cache=True, error_model="numpy")
def _cell_level(k, zg, rot, sw_geo, sw_u) -> float:
    """Earth z (m) of cell k's water surface (its floor if dry) at the cell's centre."""
    zb = sw_geo[2, k] + sw_u[0, k]
    return rot[2, 0] * sw_geo[0, k] + rot[2, 1] * sw_geo[1, k] + rot[2, 2] * zb + zg


@nb.njit(cache=True, error_model="numpy")
def _cell_add(k, dv, vjet, nx_, ny_, mu_a, sw_geo, sw_u, dmom) -> None:
    """Volume dv (m³, μ applied; < 0: out) into cell k; water coming in carries the jet's
    momentum (speed vjet along (nx_, ny_), body axes), water going out its own. dmom (8,)
    += the changes per ρ of the layer's relative momentum (2), angular momentum (3) and first
    moment of mass Σ m r (3) that this exchange makes."""
    h0, qx0, qy0 = sw_u[0, k], sw_u[1, k], sw_u[2, k]
    h1 = max(h0 + dv / mu_a, 0.0)
    if dv >= 0.0:
        qx1 = qx0 + dv / mu_a * vjet * nx_
        qy1 = qy0 + dv / mu_a * vjet * ny_
    elif h0 > 0.0:
        qx1 = qx0 * h1 / h0
        qy1 = qy0 * h1 / h0
    else:
        qx1 = qy1 = 0.0
    sw_u[0, k] = h1
    sw_u[1, k] = qx1
    sw_u[2, k] = qy1
    x, y, b = sw_geo[0, k], sw_geo[1, k], sw_geo[2, k]
    z0, z1 = b + 0.5 * h0, b + 0.5 * h1
    dmom[0] += mu_a * (qx1 - qx0)
    dmom[1] += mu_a * (qy1 - qy0)
    dmom[2] += mu_a * (-z1 * qy1 + z0 * qy0)
    dmom[3] += mu_a * (z1 * qx1 - z0 * qx0)
    dmom[4] += mu_a * (x * (qy1 - qy0) - y * (qx1 - qx0))
    dmom[5] += mu_a * (h1 - h0) * x
    dmom[6] += mu_a * (h1 - h0) * y
    dmom[7] += mu_a * (h1 * z1 - h0 * z0)


@nb.njit(cache=True, error_model="numpy")
def _exchange(r, y, base, g, cos_b, sin_b, rot, tab, s0, inv_ds, n_used, eta_max, dts, flood,
              sw, dmom) -> None:
    """The opening panels of shallow-water room r, over one of its sub-steps dts (s): each
    panel's Bernoulli flow (:func:`~shipstab_cli.flooding.flow.panel_flow`) with the level of
    the cell it meets, applied as volume (and jet momentum) to that cell, to a quasi-static
    room's volume y[base + c] or to the sea's inflow account y[base + n_c]. A panel between two
    shallow-water rooms belongs to its side a's room (each panel is exchanged once per step,
    in its room's sub-steps). Explicit, so each
    panel's volume is capped to what moves its cell's level to the other side's level (1/n of
    it for n panels meeting one cell, half of it between two shallow-water cells): a single
    cell's small area makes the exchange stiff (a sub-step would otherwise overshoot the
    equilibrium and set the level oscillating).

    A shell panel above its cell's water and above eta_max (m, the highest elevation of the
    wave table's rows; the interpolated sea level cannot exceed it) carries nothing
    (:func:`~shipstab_cli.flooding.flow.panel_flow` gives exactly 0) and is skipped without
    the look-up, as in :func:`~shipstab_cli.flooding.flow.openings_flow`: most of a vehicle
    deck's opening panels stand above the sea most of the time (the Ro-Ro's: 455 of 617).
    The panels go in the groups of :func:`~shipstab_cli.flooding.seam.panel_groups`: a group
    of sea panels whose lowest possible height (its box's, less 1e-9 m for the rounding of
    each panel's) is at or above eta_max + ε and above the water of every cell that room r's
    sea panels meet is passed over whole — each of its panels would have been skipped — and
    the groups of other rooms too; the rest panel by panel, in their order (the same results
    bit for bit)."""
    comp_mu, comp_vmax, pan_pos, pan_area, pan_cd, pan_a, pan_b, levels = (
        flood[4], flood[5], flood[6], flood[7], flood[8], flood[9], flood[10], flood[11])
    room_model, sw_flt, sw_geo, sw_u, pan_cell, pan_nrm = sw[0], sw[2], sw[4], sw[5], sw[9], \
        sw[10]
    pan_share = sw[15]
    groups, boxes, cell_start, cells = sw[17], sw[18], sw[19], sw[20]
    n_c = comp_mu.shape[0]
    sea_top = eta_max + _EPS_Z  # above it no interpolated sea level reaches
    r2x, r2y, r2z = rot[2, 0], rot[2, 1], rot[2, 2]
    ax_, ay_, az_ = abs(r2x), abs(r2y), abs(r2z)
    bound = 0.0
    stale = True  # the bound is recomputed after any exchange changed a cell's water
    for gi in range(groups.shape[0]):
        if groups[gi, 2] != r:
            continue  # another room's panels, or none's
        if groups[gi, 3] != 0:
            if stale:
                bound = sea_top
                for i in range(cell_start[r], cell_start[r + 1]):
                    bound = max(bound, _cell_level(cells[i], y[2], rot, sw_geo, sw_u))
                stale = False
            z_lo = (r2x * boxes[gi, 0] + r2y * boxes[gi, 1] + r2z * boxes[gi, 2] + y[2]
                    - (ax_ * boxes[gi, 3] + ay_ * boxes[gi, 4] + az_ * boxes[gi, 5]) - 1e-9)
            if z_lo >= bound:
                continue
        # every panel of the group is room r's (panel_groups): no per-panel room test
        for q_ in range(groups[gi, 0], groups[gi, 1]):
            ka, kb = pan_cell[q_, 0], pan_cell[q_, 1]
            a, b = pan_a[q_], pan_b[q_]
            bx, by, bz = pan_pos[q_, 0], pan_pos[q_, 1], pan_pos[q_, 2]
            zp = rot[2, 0] * bx + rot[2, 1] * by + rot[2, 2] * bz + y[2]
            h_in = _cell_level(ka, y[2], rot, sw_geo, sw_u) if ka >= 0 else levels[a]
            if b < 0:
                if zp >= h_in and zp >= sea_top:
                    continue  # above the sea (the table's highest η) and the cell: q = 0 exactly
                ex = rot[0, 0] * bx + rot[0, 1] * by + rot[0, 2] * bz + y[0]
                ey = rot[1, 0] * bx + rot[1, 1] * by + rot[1, 2] * bz + y[1]
                h_out = _interp(tab, s0, inv_ds, n_used, ex * cos_b + ey * sin_b, 0)
            elif kb >= 0:
                h_out = _cell_level(kb, y[2], rot, sw_geo, sw_u)
            else:
                h_out = levels[b]
            q = panel_flow(pan_cd[q_], pan_area[q_], zp, h_out, h_in, g)
            if q == 0.0:
                continue
            dv = q * dts  # into a (> 0) or out of a
            # what the giving side holds, what the receiving side can take
            if dv > 0.0:
                if b >= 0:
                    avail = sw_u[0, kb] * _mu_a(sw_flt, room_model[b]) if kb >= 0 \
                        else max(y[base + b], 0.0)
                    dv = min(dv, avail)
                if ka < 0:
                    dv = min(dv, max(comp_mu[a] * comp_vmax[a] - y[base + a], 0.0))
            else:
                avail = sw_u[0, ka] * _mu_a(sw_flt, room_model[a]) if ka >= 0 \
                    else max(y[base + a], 0.0)
                dv = max(dv, -avail)
                if b >= 0 and kb < 0:
                    dv = max(dv, -max(comp_mu[b] * comp_vmax[b] - y[base + b], 0.0))
            # explicit exchange without overshoot: a cell's level may not cross the other side's
            # within a sub-step (the panels into one cell share that bound)
            dh = abs(max(h_out, zp) - max(h_in, zp))
            cz = max(rot[2, 2], 1e-3)
            half = 0.5 if (ka >= 0 and kb >= 0) else 1.0
            if ka >= 0:
                ra = room_model[a]
                cap = half * dh * _mu_a(sw_flt, ra) / (cz * pan_share[q_, 0])
                dv = min(max(dv, -cap), cap)
            if kb >= 0:
                rb = room_model[b]
                cap = half * dh * _mu_a(sw_flt, rb) / (cz * pan_share[q_, 1])
                dv = min(max(dv, -cap), cap)
            if dv == 0.0:
                continue
            vjet = math.sqrt(2.0 * g * abs(max(h_out, zp) - max(h_in, zp)))
            nxa, nya = pan_nrm[q_, 0], pan_nrm[q_, 1]
            if ka >= 0:
                ra = room_model[a]
                mu_a = _mu_a(sw_flt, ra)
                _cell_add(ka, dv, vjet, nxa, nya, mu_a, sw_geo, sw_u, dmom[ra])
                stale = True  # the cell's water changed
            else:
                y[base + a] += dv
            if b >= 0:
                if kb >= 0:
                    rb = room_model[b]
                    mu_a = _mu_a(sw_flt, rb)
                    _cell_add(kb, -dv, vjet, -nxa, -nya, mu_a, sw_geo, sw_u, dmom[rb])
                    stale = True  # the cell's water changed
                else:
                    y[base + b] -= dv
            else:
                y[base + n_c] += dv


@nb.njit(cache=True, inline="always", error_model="numpy")
def _gravity_minus(g, phi, theta, ax, ay, az, g0) -> None:
    """g0 (3,) ← Rᵀ(0, 0, −g) − a_G: gravity in body axes at roll φ, pitch θ (rad), less the
    acceleration (ax, ay, az) of G (body axes, m/s²)."""
    ct = math.cos(theta)
    g0[0] = g * math.sin(theta) - ax
    g0[1] = -g * ct * math.sin(phi) - ay
    g0[2] = -g * ct * math.cos(phi) - az


@nb.njit(cache=True, error_model="numpy")
def flood_advance_layers(t, dt, y, base, dprev, rho, g, cos_b, sin_b, rot, tab, s0, inv_ds,
                         n_used, eta_max, flood) -> None:
    """Advance every shallow-water room over the ship's step t → t + dt (module docstring):
    the layers in CFL sub-steps under the effective gravity of the ship's state y (at t) and
    accelerations dprev[6:12] (ν̇ of the previous step's last stage), the opening flows after
    each sub-step; then the sums at both ends and the relative-flow rates."""
    sw = flood[18]
    sw_int, sw_flt, sw_act, sw_geo, sw_u, sw_sum, sw_rel, work, sw_time = (
        sw[1], sw[2], sw[3], sw[4], sw[5], sw[6], sw[7], sw[8], sw[11])
    room_model = sw[0]
    n_sw = sw_int.shape[0]
    if n_sw == 0:
        return
    sw_time[0] = t
    sw_time[1] = dt
    dmom, amat, g0, vel = sw[12], sw[13], sw[14], sw[16]
    for r in range(n_sw):
        for i in range(8):
            dmom[r, i] = 0.0
    for r in range(n_sw):  # the layers are as the last advance (or the start) left them
        for i in range(N_SUM):
            sw_sum[r, 0, i] = sw_sum[r, 1, i]
    # ship kinematics at t (body axes)
    u, v, w = y[6], y[7], y[8]
    p, q, rr = y[9], y[10], y[11]
    ax = dprev[6] + (q * w - rr * v)
    ay = dprev[7] + (rr * u - p * w)
    az = dprev[8] + (p * v - q * u)
    al0, al1, al2 = dprev[9], dprev[10], dprev[11]
    # A = [α]× + [ω]×[ω]×, [ω]×[ω]× = ω ωᵀ − |ω|² I
    w2 = p * p + q * q + rr * rr
    amat[0, 0] = p * p - w2
    amat[1, 1] = q * q - w2
    amat[2, 2] = rr * rr - w2
    amat[0, 1] = p * q - al2
    amat[1, 0] = p * q + al2
    amat[0, 2] = p * rr + al1
    amat[2, 0] = p * rr - al1
    amat[1, 2] = q * rr - al0
    amat[2, 1] = q * rr + al0
    phi, theta = y[3], y[4]
    cf, sf = math.cos(phi), math.sin(phi)
    phid = p + (sf * q + cf * rr) * math.tan(theta)
    thd = cf * q - sf * rr
    for c in range(room_model.shape[0]):
        r = room_model[c]
        if r < 0:
            continue
        nx, ny, k0, n = sw_int[r, 0], sw_int[r, 1], sw_int[r, 2], sw_int[r, 3]
        dx, dy, manning = sw_flt[r, 0], sw_flt[r, 1], sw_flt[r, 2]
        act = sw_act[k0:k0 + n]
        cx, cy, bed = sw_geo[0, k0:k0 + n], sw_geo[1, k0:k0 + n], sw_geo[2, k0:k0 + n]
        h, hu, hv = sw_u[0, k0:k0 + n], sw_u[1, k0:k0 + n], sw_u[2, k0:k0 + n]
        # the scratch's whole rows (n_max ≥ n cells): a column slice work[:, :n] would not be
        # contiguous, and the solver's loops vectorise only over contiguous rows
        gn, gx, gy, bpot = work[5], work[6], work[7], work[16]
        tau = 0.0
        # the sub-step's CFL rate from the normal gravity of the step's start (it changes by
        # ~|α| r dt within a step); the field itself at each sub-step's middle
        _gravity_minus(g, phi, theta, ax, ay, az, g0)
        head_field(act, cx, cy, bed, g0, amat, gn, gx, gy, bpot)
        cube_roots(act, h, work[17])
        while tau < dt:
            # a room without water (a vehicle deck the sea has not reached yet) has a CFL
            # rate of 0 and a sub-step leaves it as it is (:func:`is_dry`): only the
            # openings' exchange over the rest of the step, which may bring the first water
            dry = is_dry(act, h, hu, hv)
            rate = 0.0 if dry else max_rate(nx, ny, dx, dy, act, h, hu, hv, gn, work[27])
            dts = sub_step_length(rate, tau, dt)
            if not dry:  # the field at the sub-step's middle: only the sub-step reads it
                ph, tt = phi + phid * (tau + 0.5 * dts), theta + thd * (tau + 0.5 * dts)
                _gravity_minus(g, ph, tt, ax, ay, az, g0)
                head_field(act, cx, cy, bed, g0, amat, gn, gx, gy, bpot)
                substep(nx, ny, dx, dy, act, h, hu, hv, gn, gx, gy, bpot, rr, manning, dts,
                        work)
            _exchange(r, y, base, g, cos_b, sin_b, rot, tab, s0, inv_ds, n_used, eta_max, dts,
                      flood, sw, dmom)
            tau += dts
    for c in range(room_model.shape[0]):
        r = room_model[c]
        if r < 0:
            continue
        k0, n = sw_int[r, 2], sw_int[r, 3]
        mu_a = _mu_a(sw_flt, r)
        layer_sums(k0, n, sw_act, sw_geo, sw_u, rho, mu_a, sw_sum[r, 1])
        y[base + c] = sw_sum[r, 1, 23]  # the water at t + dt, as the exchanges were applied
        s_a, s_b = sw_sum[r, 0], sw_sum[r, 1]
        for d in range(3):
            # the flow's displacement of Σ m r over the step, D its rate at t: a quadratic
            # S(τ) = S(t) + D τ + ½ S̈ τ² through both ends, D carried to the next step
            ds = s_b[1 + d] - s_a[1 + d] - rho * dmom[r, 5 + d]
            acc = 2.0 * (ds - vel[r, d] * dt) / (dt * dt)
            sw_rel[r, d] = acc
            vel[r, 3 + d] = vel[r, d]
            vel[r, d] += acc * dt
            sw_rel[r, 3 + d] = (s_b[13 + d] - s_a[13 + d] - rho * dmom[r, 2 + d]) / dt


@nb.njit(cache=True, error_model="numpy")
def flood_start_layers(y, base, rot, rho, g, flood) -> None:
    """Fill every shallow-water room with its initial volume y[base + c] at rest under the
    gravity of the attitude ``rot`` (body → earth), and set both ends of its step sums to it
    (no relative flow)."""
    sw = flood[18]
    room_model, sw_int, sw_flt, sw_act, sw_geo, sw_u, sw_sum, sw_rel, work, sw_time = (
        sw[0], sw[1], sw[2], sw[3], sw[4], sw[5], sw[6], sw[7], sw[8], sw[11])
    g0, amat = sw[14], sw[13]
    for d in range(3):
        g0[d] = -g * rot[2, d]
    for i in range(3):
        sw_time[i] = 0.0
    for c in range(room_model.shape[0]):
        r = room_model[c]
        if r < 0:
            continue
        k0, n = sw_int[r, 2], sw_int[r, 3]
        mu_a = _mu_a(sw_flt, r)
        lake_at_rest(k0, n, sw_act, sw_geo, sw_u, g0, max(y[base + c], 0.0), mu_a, amat, work)
        layer_sums(k0, n, sw_act, sw_geo, sw_u, rho, mu_a, sw_sum[r, 0])
        for i in range(N_SUM):
            sw_sum[r, 1, i] = sw_sum[r, 0, i]
        for i in range(6):
            sw_rel[r, i] = 0.0
            sw[16][r, i] = 0.0
