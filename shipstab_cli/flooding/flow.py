"""Flow through the openings (design §6.6): Bernoulli's law panel by panel.

Each opening is split into small panels (:mod:`shipstab_cli.flooding.model`). Through a panel
at height z_p with area dA:

    dQ = Cd · sign(Δh) · √(2 g |Δh|) · dA,   Δh = max(h_out, z_p) − max(h_in, z_p),

with h_out the incident wave elevation at the panel (shell openings) or the other
compartment's level (internal openings) and h_in the compartment's level; a panel above both
levels carries nothing. Flow stops into a full compartment and out of an empty one.
"""

from __future__ import annotations

import math

import numba as nb

from .. import _jitcache  # noqa: F401  (numba's cache: stamped by every kernel source)
from ..waves.table import _EPS_Z, _interp


@nb.njit(cache=True, inline="always", error_model="numpy")
def panel_flow(cd: float, area: float, z_p: float, h_out: float, h_in: float, g: float) -> float:
    """Bernoulli flow (m³/s) through one panel, positive from the ``out`` side to ``in``."""
    dh = max(h_out, z_p) - max(h_in, z_p)
    if dh == 0.0:
        return 0.0
    q = cd * area * math.sqrt(2.0 * g * abs(dh))
    return q if dh > 0.0 else -q





@nb.njit(cache=True, inline="always", error_model="numpy")
def openings_flow(y, dy, base, g, cos_b, sin_b, rot, tab, s0, inv_ds, n_used, eta_max,
                  flood) -> None:
    """Flow through the openings' panels into dy (m³/s into pan_a from pan_b, −1 = the sea):
    dy[base + c] for room c, dy[base + n_c] the inflow from the sea. The sea level at a panel
    is the incident elevation of the wave table (tab, s0, inv_ds, n_used; g in m/s²,
    (cos_b, sin_b) the wave direction).

    A panel above the highest tabulated sea level (eta_max, the interpolated elevation cannot
    exceed it) and above the water on both sides carries nothing (:func:`panel_flow` gives
    exactly 0): skipped without the look-up.
    """
    (comp_verts, comp_faces, comp_vstart, comp_fstart, comp_mu, comp_vmax, pan_pos, pan_area,
     pan_cd, pan_a, pan_b, levels, comp_e, fs_poly, fs_acc, fs_res, wcen, fs_pred) = flood[:18]
    n_c = comp_mu.shape[0]
    for c in range(n_c):
        dy[base + c] = 0.0
    dy[base + n_c] = 0.0
    pan_cell = flood[18][9]
    for q_ in range(pan_area.shape[0]):
        if pan_cell[q_, 0] >= 0 or pan_cell[q_, 1] >= 0:
            continue  # a shallow-water room's panel: exchanged cell by cell in its advance
        bx, by, bz = pan_pos[q_, 0], pan_pos[q_, 1], pan_pos[q_, 2]
        zp = rot[2, 0] * bx + rot[2, 1] * by + rot[2, 2] * bz + y[2]
        a = pan_a[q_]
        b = pan_b[q_]
        if zp >= levels[a] and zp >= (eta_max + _EPS_Z if b < 0 else levels[b]):
            continue
        ex = rot[0, 0] * bx + rot[0, 1] * by + rot[0, 2] * bz + y[0]
        ey = rot[1, 0] * bx + rot[1, 1] * by + rot[1, 2] * bz + y[1]
        h_out = _interp(tab, s0, inv_ds, n_used, ex * cos_b + ey * sin_b, 0) if b < 0 \
            else levels[b]
        q = panel_flow(pan_cd[q_], pan_area[q_], zp, h_out, levels[a], g)
        va = y[base + a]
        if (q > 0.0 and va >= comp_mu[a] * comp_vmax[a]) or (q < 0.0 and va <= 0.0):
            q = 0.0
        if b >= 0:
            vb = y[base + b]
            if (q < 0.0 and vb >= comp_mu[b] * comp_vmax[b]) or (q > 0.0 and vb <= 0.0):
                q = 0.0
            dy[base + b] -= q
        else:
            dy[base + n_c] += q
        dy[base + a] += q
