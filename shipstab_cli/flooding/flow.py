"""Flow through the openings (design §6.6): Bernoulli's law panel by panel.

Each opening is split into small panels (:mod:`shipstab_cli.flooding.model`). Through a panel
at height z_p with area dA:

    dQ = Cd · sign(Δh) · √(2 g |Δh|) · dA,   Δh = max(h_out, z_p) − max(h_in, z_p),

with h_out the incident wave elevation at the panel (shell openings) or the other
compartment's level (internal openings) and h_in the compartment's level; a panel above both
levels carries nothing. Flow stops into a full compartment and out of an empty one.

The panels that touch a shallow-water room exchange their water cell by cell in that room's
advance (:mod:`.shallow_water_room`); the others, the *flow panels*, are summed here every
stage (:func:`openings_flow`) from their own compact arrays (:func:`flow_panels`).
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np

from .. import _jitcache  # noqa: F401  (numba's cache: stamped by every kernel source)
from ..waves.table import _EPS_Z, _row_bracket


@nb.njit(cache=True, inline="always", error_model="numpy")
def panel_flow(cd: float, area: float, z_p: float, h_out: float, h_in: float, g: float) -> float:
    """Bernoulli flow (m³/s) through one panel, positive from the ``out`` side to ``in``."""
    dh = max(h_out, z_p) - max(h_in, z_p)
    if dh == 0.0:
        return 0.0
    q = cd * area * math.sqrt(2.0 * g * abs(dh))
    return q if dh > 0.0 else -q


def flow_panels(pan_pos: np.ndarray, pan_area: np.ndarray, pan_cd: np.ndarray,
                pan_a: np.ndarray, pan_b: np.ndarray, pan_cell: np.ndarray, n_c: int) -> tuple:
    """The flow panels of :func:`openings_flow`: the opening panels with no shallow-water side
    (pan_cell (n_p, 2) −1 on both sides), in their order, as (pos_t (3, n_f) centres in body
    axes from G as rows, cda (n_f,) Cd·dA (m²), a (n_f,) the compartment index, bs (n_f,)
    the other side's slot (its compartment index, n_c for the sea), work (4, n_f) and
    slots (3, n_c + 1) scratch); n_c the number of compartments."""
    pan_cell = np.asarray(pan_cell, dtype=np.int64).reshape(-1, 2)
    sel = np.nonzero((pan_cell[:, 0] < 0) & (pan_cell[:, 1] < 0))[0]
    pos = np.asarray(pan_pos, dtype=np.float64).reshape(-1, 3)[sel]
    cda = np.asarray(pan_cd, dtype=np.float64)[sel] * np.asarray(pan_area, dtype=np.float64)[sel]
    b = np.asarray(pan_b, dtype=np.int64)[sel]
    return (np.ascontiguousarray(pos.T), np.ascontiguousarray(cda),
            np.ascontiguousarray(np.asarray(pan_a, dtype=np.int64)[sel]),
            np.ascontiguousarray(np.where(b < 0, n_c, b), dtype=np.int64),
            np.zeros((4, sel.size)), np.zeros((3, n_c + 1)))


@nb.njit(cache=True, inline="always", error_model="numpy")
def openings_flow(y, dy, base, g, cos_b, sin_b, rot, tab, s0, inv_ds, n_used, eta_max,
                  flood) -> None:
    """Flow through the flow panels (:func:`flow_panels`, flood[19]) into dy (m³/s into a
    from b, −1 = the sea): dy[base + c] for room c, dy[base + n_c] the inflow from the sea.
    The sea level at a panel is the incident elevation of the wave table (tab (n_rows, n_col)
    with the elevation in column 0, s0 its first row's s, inv_ds = 1/ds, n_used rows; g in
    m/s², (cos_b, sin_b) the wave direction). Each panel's flow is :func:`panel_flow`'s.

    A panel above the highest tabulated sea level (eta_max, the interpolated elevation cannot
    exceed it) and above the water on both sides carries nothing; no flow runs into a full
    room or out of an empty one.

    In passes over the panels, so that none waits on another (one loop with a branch per
    panel chained every panel's look-up and square root to the previous panel's sums: ~¼ of
    a damaged DTMB 5415 run): the positions (vectorised); each panel's head Δh from the
    levels on both sides (the elevation look-up clamped to the table as
    :func:`~shipstab_cli.waves.table._interp` does, without branches), 0 where the panel
    carries nothing or its flow is stopped; the flows (vectorised); the sums into dy in the
    panels' order (in registers but where an internal opening's panel adds to two rooms). A
    flow of ±0 leaves a sum unchanged (a sum that starts at +0 is never −0), and the sign of
    a flow is that of its Δh, so dy is the one loop's, bit for bit.
    """
    levels = flood[11]
    comp_mu, comp_vmax = flood[4], flood[5]
    pos_t, cda, pa, pbs, w, slots = flood[19]
    n_c = comp_mu.shape[0]
    for c in range(n_c):
        dy[base + c] = 0.0
    dy[base + n_c] = 0.0
    n_f = cda.shape[0]
    if n_f == 0:
        return
    # per slot (the rooms, then the sea): its level, whether water may flow in (not full)
    # and out (not empty)
    lv, ok_in, ok_out = slots[0], slots[1], slots[2]
    for c in range(n_c):
        v = y[base + c]
        lv[c] = levels[c]
        ok_in[c] = 0.0 if v >= comp_mu[c] * comp_vmax[c] else 1.0
        ok_out[c] = 0.0 if v <= 0.0 else 1.0
    lv[n_c] = eta_max + _EPS_Z
    ok_in[n_c] = ok_out[n_c] = 1.0
    two_g = 2.0 * g
    r00, r01, r02 = rot[0, 0], rot[0, 1], rot[0, 2]
    r10, r11, r12 = rot[1, 0], rot[1, 1], rot[1, 2]
    r20, r21, r22 = rot[2, 0], rot[2, 1], rot[2, 2]
    y0, y1, y2 = y[0], y[1], y[2]
    px, py, pz = pos_t[0], pos_t[1], pos_t[2]
    zs, xs, dhs, qs = w[0], w[1], w[2], w[3]
    # earth z of each panel and its position along s in table rows (vectorised)
    for q in range(n_f):
        bx, by, bz = px[q], py[q], pz[q]
        zs[q] = r20 * bx + r21 * by + r22 * bz + y2
        ex = r00 * bx + r01 * by + r02 * bz + y0
        ey = r10 * bx + r11 * by + r12 * bz + y1
        xs[q] = (ex * cos_b + ey * sin_b - s0) * inv_ds
    # the head: Δh = max(h_out, z_p) − max(h_in, z_p), h_out the sea's elevation (the row
    # bracket clamped without branches) or the other room's level; 0 above both levels (for
    # the sea: above eta_max) and when stopped
    tf = tab.reshape(tab.size)
    n_col = tab.shape[1]
    j_max = n_used - 2
    for q in range(n_f):
        j, f = _row_bracket(xs[q], j_max)
        r0 = np.uint64(j * n_col)
        eta = tf[r0] * (1.0 - f) + tf[r0 + np.uint64(n_col)] * f
        bs = pbs[q]
        a = np.uint64(pa[q])
        b = np.uint64(bs)
        zp = zs[q]
        h_in = lv[a]
        top = lv[b]
        h_out = eta if bs == n_c else top
        dh = max(h_out, zp) - max(h_in, zp)
        ok = ok_in[a] * ok_out[b] if dh > 0.0 else ok_out[a] * ok_in[b]
        dhs[q] = 0.0 if ((zp >= h_in) & (zp >= top)) | (ok == 0.0) else dh
    # the flows (vectorised): panel_flow's
    for q in range(n_f):
        dh = dhs[q]
        f = cda[q] * math.sqrt(two_g * abs(dh))
        qs[q] = f if dh > 0.0 else -f
    # into the rooms and from the sea, in the panels' order. The sea's sum and the running sum
    # of the room of the current run of panels are kept in registers (a sum in dy chained
    # each panel to the last one's store); each sum still adds its panels' flows one by one
    # in their order.
    sea = 0.0
    cur_a = -1
    cur = 0.0
    for q in range(n_f):
        f = qs[q]
        a = pa[q]
        b = pbs[q]
        if b < n_c:  # an internal opening: both rooms' sums in dy
            if cur_a >= 0:
                dy[base + cur_a] = cur
                cur_a = -1
            dy[base + b] -= f
            dy[base + a] += f
        else:
            sea += f
            if a != cur_a:
                if cur_a >= 0:
                    dy[base + cur_a] = cur
                cur_a = a
                cur = dy[base + a]
            cur += f
    if cur_a >= 0:
        dy[base + cur_a] = cur
    dy[base + n_c] = sea
