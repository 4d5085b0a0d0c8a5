"""The floodwater seam: the one interface between the dynamics kernel and the floodwater
models (design §6.6). Nothing here imports :mod:`shipstab_cli.dynamics`.

The kernel sees the floodwater as one tuple (:func:`make_flood`) and calls, per stage,

* :func:`flood_stage` — every room's model (its free surface or its flow), the water's weight
  and relative-flow forces into the ship's force vector (earth axes, about G), and the flows
  through the openings (sea ↔ room, room ↔ room) into the time derivative of the state;
* :func:`flood_mass` — every room's contribution to the ship's 6×6 mass matrix (body axes,
  about G).

State slice (after the 12 rigid-body states and the n_r radiation memory states, ``base =
12 + n_r``): y[base + c] the water volume of room c (m³, μ applied), y[base + n_c] the
cumulative volume that entered from the sea (m³, the mass-balance check).

Models: :mod:`.quasi_static` (a flat earth-horizontal surface, the default) and
:mod:`.shallow_water_room` (a shallow-water layer on the floor, with its own sub-stepped
state; the kernel also calls :func:`flood_start` once before the time loop and
:func:`flood_advance` at the first stage of every step). The opening panels that touch a
shallow-water room exchange water in :func:`flood_advance`, cell by cell; the others in
:func:`flood_stage`.
"""

from __future__ import annotations

import numba as nb
import numpy as np

from .. import _jitcache  # noqa: F401  (numba's cache: stamped by every kernel source)
from . import shallow_water_room as swr
from .flow import flow_panels, openings_flow
from .quasi_static import _simplify_compartments, room_stage


@nb.njit(cache=True, inline="always", error_model="numpy")
def flood_stage(t, y, dy, base, rho, g, cos_b, sin_b, rot, tab, s0, inv_ds, n_used, eta_max,
                flood, fh) -> None:
    """Floodwater of one stage: each room's model, its weight into fh (6,) (earth axes,
    about G; N, N·m), the water centroids (wcen of ``flood``) and the opening flows dV/dt
    (m³/s) into dy.

    t : the stage's time (s); y, dy : the state and its derivative (the kernel's layout,
    module docstring); rho, g : water density (kg/m³) and gravity (m/s²); (cos_b, sin_b) :
    the wave direction; rot (3, 3)
    body → earth; tab, s0, inv_ds, n_used, eta_max : the stage's wave table (elevation in
    column 0, its highest value eta_max).
    """
    n_c = flood[4].shape[0]
    sw = flood[18]
    room_model = sw[0]
    for c in range(n_c):
        if room_model[c] < 0:
            room_stage(c, y[base + c], y[2], rot, rho, g, flood, fh)
        else:
            swr.room_stage(room_model[c], c, t, rot, y[6:12], g, sw, flood[16], fh)
    openings_flow(y, dy, base, g, cos_b, sin_b, rot, tab, s0, inv_ds, n_used, eta_max, flood)


@nb.njit(cache=True, inline="always", error_model="numpy")
def flood_mass(y, base, rho, rot, flood, amat) -> None:
    """Add the floodwater to the mass matrix amat (6, 6) (body axes, about G): each room's
    water a point mass m_c = ρ V_c at its centroid r_c (body axes, from G),
    M_w = m_c [[1, −[r_c]×], [[r_c]×, −[r_c]×²]]; a shallow-water room's water its columns
    (:func:`~shipstab_cli.flooding.shallow_water_room.room_mass`)."""
    wcen = flood[16]
    n_c = flood[4].shape[0]
    room_model = flood[18][0]
    for c in range(n_c):
        if room_model[c] >= 0:
            swr.room_mass(room_model[c], flood[18], amat)
            continue
        mw = rho * max(y[base + c], 0.0)
        if mw == 0.0:
            continue
        rx = rot[0, 0] * wcen[c, 0] + rot[1, 0] * wcen[c, 1] + rot[2, 0] * wcen[c, 2]
        ry = rot[0, 1] * wcen[c, 0] + rot[1, 1] * wcen[c, 1] + rot[2, 1] * wcen[c, 2]
        rz = rot[0, 2] * wcen[c, 0] + rot[1, 2] * wcen[c, 1] + rot[2, 2] * wcen[c, 2]
        r2 = rx * rx + ry * ry + rz * rz
        swr.add_offset_mass(amat, mw, mw * rx, mw * ry, mw * rz)
        rr = (rx, ry, rz)
        for i in range(3):
            for j in range(3):
                amat[3 + i, 3 + j] += mw * ((r2 if i == j else 0.0) - rr[i] * rr[j])


def make_flood(comp_verts, comp_faces, comp_vstart, comp_fstart, comp_mu, comp_vmax, pan_pos,
               pan_area, pan_cd, pan_a, pan_b, levels0, layers=(), pan_cell=None,
               pan_nrm=None) -> tuple:
    """The floodwater tuple of the kernel: compartments (vertices (Nv, 3) body axes from G,
    faces (Nf, 3) local to each compartment, offsets (n_c + 1,), permeability, moulded volume),
    opening panels (position (n_p, 3) body axes from G, area, Cd, compartment index, other side
    index or −1 for the sea) and the starting levels (earth z); plus scratch and the
    free-surface warm start (per compartment: [0:3] centre of the free surface in body axes
    from G, [3] volume, [4] μ·A_wp (0: none), [5:8] the surface's normal in body axes, [8] its
    tilt coefficient κ). Compartment meshes go through :func:`merge_planar` (same surfaces).

    layers : the shallow-water rooms, (c, nx, ny, dx, dy, act, cx, cy, bed, manning) each:
    compartment index, the grid of :class:`~shipstab_cli.flooding.deck_grid.DeckGrid` with
    cx, cy, bed from G (body axes, m), Manning's n; pan_cell (n_p, 2) the flat cell index
    (into the rooms' concatenated cells) that each panel's side a / b meets, −1 for none;
    pan_nrm (n_p, 3) the unit normal of each panel into side a (body axes). Entry 19: the
    flow panels of :func:`~shipstab_cli.flooding.flow.flow_panels`."""
    comp_verts, comp_faces, comp_vstart, comp_fstart = _simplify_compartments(
        np.asarray(comp_verts, dtype=np.float64), np.asarray(comp_faces, dtype=np.int64),
        np.asarray(comp_vstart, dtype=np.int64), np.asarray(comp_fstart, dtype=np.int64))
    nv = comp_verts.shape[0]
    nc = comp_mu.shape[0]
    if pan_cell is None:  # no shallow-water room: no panel meets a cell
        pan_cell = -np.ones((np.shape(pan_a)[0], 2), dtype=np.int64)
    f = np.ascontiguousarray
    return (f(comp_verts, dtype=np.float64), f(comp_faces, dtype=np.uint32),
            f(comp_vstart, dtype=np.int64), f(comp_fstart, dtype=np.int64),
            f(comp_mu, dtype=np.float64), f(comp_vmax, dtype=np.float64),
            f(pan_pos, dtype=np.float64), f(pan_area, dtype=np.float64),
            f(pan_cd, dtype=np.float64), f(pan_a, dtype=np.int64), f(pan_b, dtype=np.int64),
            np.array(levels0, dtype=np.float64), np.empty((nv, 3)), np.empty((4, 3)),
            np.empty(7), np.empty(7), np.zeros((nc, 3)), np.zeros((nc, 9)),
            _make_layers(nc, pan_pos, pan_a, pan_b, comp_mu, layers, pan_cell, pan_nrm),
            flow_panels(pan_pos, pan_area, pan_cd, pan_a, pan_b, pan_cell, nc))


def _make_layers(nc, pan_pos, pan_a, pan_b, comp_mu, layers, pan_cell, pan_nrm) -> tuple:
    """The shallow-water part of the floodwater tuple (:mod:`.shallow_water_room`):
    (room_model (n_c,), ints (n_sw, 4) [nx, ny, k0, n], floats (n_sw, 4) [dx, dy, manning, μ],
    act (N,), geo (3, N) [x, y, floor z], state (3, N) [h, hu, hv], sums (n_sw, 2, N_SUM),
    relative-flow rates (n_sw, 6), scratch (17, n_max), pan_cell (n_p, 2), pan_nrm (n_p, 3),
    time (3,) [t_n, dt, θ], scratch (n_sw, 8), (3, 3), (3,), pan_share (n_p, 2),
    velocities (n_sw, 6) [d/dt Σ m r at the next step's start, at this step's start],
    then the panel groups of :func:`panel_groups` (groups (n_g, 4), boxes (n_g, 6), the
    rooms' sea cells' offsets (n_sw + 1,) and cells)."""
    from .shallow_water import make_work

    n_p = int(np.asarray(pan_a).shape[0])
    room_model = -np.ones(nc, dtype=np.int64)
    ints, flts, acts, geos = [], [], [], []
    k0 = 0
    for r, (c, nx, ny, dx, dy, act, cx, cy, bed, manning) in enumerate(layers):
        room_model[c] = r
        n = int(act.shape[0])
        ints.append((nx, ny, k0, n))
        flts.append((dx, dy, manning, float(comp_mu[c])))
        acts.append(np.asarray(act, dtype=np.int8))
        geos.append(np.stack([cx, cy, bed]))
        k0 += n
    n_sw = len(ints)
    act = np.concatenate(acts) if acts else np.zeros(0, np.int8)
    geo = np.ascontiguousarray(np.concatenate(geos, axis=1)) if geos else np.zeros((3, 0))
    n_max = max((i[3] for i in ints), default=0)
    if pan_nrm is None:
        pan_nrm = np.zeros((n_p, 3))
    return (room_model, np.array(ints, dtype=np.int64).reshape(n_sw, 4),
            np.array(flts, dtype=np.float64).reshape(n_sw, 4), act, geo,
            np.zeros((3, act.shape[0])), np.zeros((n_sw, 2, swr.N_SUM)), np.zeros((n_sw, 6)),
            make_work(n_max), np.ascontiguousarray(pan_cell, dtype=np.int64),
            np.ascontiguousarray(pan_nrm, dtype=np.float64), np.zeros(3), np.zeros((n_sw, 8)),
            np.zeros((3, 3)), np.zeros(3), _panel_share(pan_cell), np.zeros((n_sw, 6)),
            *panel_groups(pan_pos, pan_a, pan_b, pan_cell, room_model, n_sw))


#: Most panels in one group of :func:`panel_groups` (the Ro-Ro's opening rows hold 8).
GROUP_PANELS = 8


def panel_groups(pan_pos, pan_a, pan_b, pan_cell, room_model, n_sw) -> tuple:
    """The opening panels in groups for the shallow-water rooms' exchange
    (:func:`~.shallow_water_room._exchange`), so that a group standing above the sea and above
    its room's water is passed over with one test instead of one per panel.

    pan_pos (n_p, 3) body axes from G (m); pan_a, pan_b (n_p,) the sides' compartments (b −1:
    the sea); pan_cell (n_p, 2) the cells the sides meet (−1 none); room_model (n_c,) each
    compartment's shallow-water room (−1 none).

    Returns (groups (n_g, 4) int64 [first panel, end, room r, sea], boxes (n_g, 6) float64
    [centre (3), half extents (3)] of the group's panel positions, cell_start (n_sw + 1,) and
    cells (n,) int64: the cells that room r's sea panels meet are cells[cell_start[r]:
    cell_start[r + 1]]). Groups are runs of consecutive panels (the panels keep their order)
    of one kind — sea = 1: the sea on side b and a cell of room r on side a; sea = 0: any other
    panel of room r's exchange; r = −1: panels no shallow-water room exchanges (no cell on
    either side) — of at most :data:`GROUP_PANELS` panels, cut where the panels' height
    changes (an opening's rows), so that the boxes stay tight."""
    pan_pos = np.asarray(pan_pos, dtype=np.float64).reshape(-1, 3)
    n_p = pan_pos.shape[0]
    pan_cell = np.asarray(pan_cell, dtype=np.int64).reshape(n_p, 2)
    room, sea = np.full(n_p, -1, dtype=np.int64), np.zeros(n_p, dtype=np.int64)
    for q in range(n_p):
        ka, kb = pan_cell[q]
        if ka < 0 and kb < 0:
            continue
        room[q] = room_model[pan_a[q]] if ka >= 0 else room_model[pan_b[q]]
        sea[q] = int(pan_b[q] < 0 and ka >= 0)
    groups, boxes = [], []
    q = 0
    while q < n_p:
        e = q + 1
        while (e < n_p and e - q < GROUP_PANELS and room[e] == room[q] and sea[e] == sea[q]
               and pan_pos[e, 2] == pan_pos[q, 2]):
            e += 1
        lo, hi = pan_pos[q:e].min(axis=0), pan_pos[q:e].max(axis=0)
        groups.append((q, e, room[q], sea[q]))
        boxes.append(np.concatenate([0.5 * (lo + hi), 0.5 * (hi - lo)]))
        q = e
    cells = [np.unique(pan_cell[(room == r) & (sea == 1), 0]) for r in range(n_sw)]
    cell_start = np.cumsum([0] + [c.size for c in cells]).astype(np.int64)
    return (np.array(groups, dtype=np.int64).reshape(-1, 4),
            np.array(boxes, dtype=np.float64).reshape(-1, 6), cell_start,
            np.concatenate(cells).astype(np.int64) if cells else np.zeros(0, np.int64))


def _panel_share(pan_cell: np.ndarray) -> np.ndarray:
    """(n_p, 2): how many panels meet the cell that each panel's side a / b meets (1 for
    none)."""
    share = np.ones(pan_cell.shape, dtype=np.float64)
    for side in range(pan_cell.shape[1]):
        sel = pan_cell[:, side] >= 0
        if sel.any():
            _, inv, counts = np.unique(pan_cell[sel, side], return_inverse=True,
                                       return_counts=True)
            share[sel, side] = counts[inv.ravel()]
    return share


def no_flood() -> tuple:
    """An empty floodwater tuple (intact ship)."""
    z = np.zeros(0)
    zi = np.zeros(0, dtype=np.int64)
    return make_flood(np.zeros((0, 3)), np.zeros((0, 3), dtype=np.int64), np.zeros(1, np.int64),
                      np.zeros(1, np.int64), z, z, np.zeros((0, 3)), z, z, zi, zi, z)


@nb.njit(cache=True, error_model="numpy")
def flood_start(y, base, rot, rho, g, flood) -> None:
    """Before the time loop: no free-surface warm start from an earlier run, and every
    shallow-water room's initial water at rest under the gravity of the attitude ``rot``."""
    fs_pred = flood[17]
    for c in range(fs_pred.shape[0]):
        fs_pred[c, 4] = 0.0
        fs_pred[c, 8] = 0.0
    swr.flood_start_layers(y, base, rot, rho, g, flood)


@nb.njit(cache=True, inline="always", error_model="numpy")
def flood_advance(t, dt, y, base, dprev, rho, g, cos_b, sin_b, rot, tab, s0, inv_ds, n_used,
                  eta_max, flood) -> None:
    """At the first stage of a step t → t + dt: the sub-stepped models' advance over the step
    (:func:`~shipstab_cli.flooding.shallow_water_room.flood_advance_layers`; y the state at
    t, dprev[6:12] the ship's acceleration of the previous step's last stage; eta_max (m) the
    highest elevation of the wave table's first n_used rows)."""
    swr.flood_advance_layers(t, dt, y, base, dprev, rho, g, cos_b, sin_b, rot, tab, s0, inv_ds,
                             n_used, eta_max, flood)


@nb.njit(cache=True, inline="always", error_model="numpy")
def flood_record(y, base, rot, flood, row) -> None:
    """One record of the floodwater into row (1 + 4 n_c,): the inflow from the sea (m³), each
    room's water volume V_c (m³, μ applied), then each room's water centroid (x, y, z) in
    body axes from G (m; NaN for an empty room), as of the last stage (rot (3, 3) its
    attitude)."""
    n_c = flood[4].shape[0]
    wcen = flood[16]
    row[0] = y[base + n_c]
    for c in range(n_c):
        row[1 + c] = y[base + c]
        for d in range(3):
            row[1 + n_c + 3 * c + d] = (rot[0, d] * wcen[c, 0] + rot[1, d] * wcen[c, 1]
                                        + rot[2, d] * wcen[c, 2]) if y[base + c] > 0.0 \
                else np.nan


@nb.njit(cache=True, error_model="numpy")
def flood_snapshot(flood, roll, row) -> None:
    """row (3 + n_cells,) ← [time of the layers (s), the ship's roll (rad), 1, the depth h of
    every shallow-water cell (m, the rooms' padded grids one after the other)]."""
    sw = flood[18]
    sw_u, sw_time = sw[5], sw[11]
    row[0] = sw_time[0] + sw_time[1]
    row[1] = roll
    row[2] = 1.0
    for k in range(sw_u.shape[1]):
        row[3 + k] = sw_u[0, k]
