"""Quasi-static floodwater (``floodwater: {model: quasi-static}``, the default; design §6.6).

Model (after the lumped-mass models of Papanikolaou et al. 1997 and Chang & Blume 1998,
seeds 000/001): each compartment holds a water volume V_c (m³, its slice of the state). Its
free surface is flat and earth-horizontal, at the level h_c (earth z) where μ_c times the
compartment volume below it equals V_c (quasi-static water: no sloshing, no free-surface
dynamics), found by Newton's method with dV/dh = μ_c A_wp(h), warm-started from the previous
level and closed by a linear correction once within 1e-6 of the volume. The spaces are vented
(no air cushion). The water's weight ρ g V_c acts at the centroid of that volume, and its
inertia is that of a point mass there (:func:`~shipstab_cli.flooding.seam.flood_mass`); the
momentum carried in by the inflow is neglected.

Cheap in the time loop (issue 5): compartment meshes with fewer triangles for the same
surfaces (:func:`merge_planar`), a free-surface warm start that follows the ship's rotation
(:func:`room_stage`). The warm start changes the level within the free-surface solver's own
tolerance (1e-6 of the water volume).

All arrays are float64/int64 (faces uint32) and contiguous; nothing allocates.
"""

from __future__ import annotations

import hashlib

import numba as nb
import numpy as np

from .. import _jitcache  # noqa: F401  (numba's cache: stamped by every kernel source)

_THIRD = 1.0 / 3.0


@nb.njit(cache=True, inline="always", error_model="numpy")
def _tri_below(ax, ay, az, bx, by, bz, cx, cy, cz):
    """One flat triangle's terms of (V, V x_B, V y_B, V z_B, A_wp, A_wp x_F, A_wp y_F) for the
    plane z = 0 (the three-edge-midpoint rule of the hydrostatics kernel's ``_accumulate``,
    same arithmetic); scalars in and out."""
    ux, uy = bx - ax, by - ay
    vx, vy = cx - ax, cy - ay
    nz = 0.5 * (ux * vy - uy * vx)  # n_z dS of the whole triangle
    x0, y0, z0 = 0.5 * (ax + bx), 0.5 * (ay + by), 0.5 * (az + bz)
    x1, y1, z1 = 0.5 * (bx + cx), 0.5 * (by + cy), 0.5 * (bz + cz)
    x2, y2, z2 = 0.5 * (cx + ax), 0.5 * (cy + ay), 0.5 * (cz + az)
    w = nz * _THIRD
    return (w * (z0 + z1 + z2), w * (x0 * z0 + x1 * z1 + x2 * z2),
            w * (y0 * z0 + y1 * z1 + y2 * z2), w * 0.5 * (z0 * z0 + z1 * z1 + z2 * z2), -nz,
            -w * (x0 + x1 + x2), -w * (y0 + y1 + y2))


@nb.njit(cache=True, inline="always", error_model="numpy")
def _add7(a, g):
    """The 7 integrals ``a`` plus those of one triangle ``g`` (tuples, in registers)."""
    return (a[0] + g[0], a[1] + g[1], a[2] + g[2], a[3] + g[3], a[4] + g[4], a[5] + g[5],
            a[6] + g[6])


@nb.njit(cache=True, error_model="numpy")
def volume_below(verts_e: np.ndarray, faces: np.ndarray, h: float, poly: np.ndarray,
                 acc: np.ndarray) -> None:
    """The integrals of :func:`~shipstab_cli.hydrostatics.kernel.clip_integrate` that the free
    surface needs, for the part of a closed mesh below the earth plane z = h, without copying
    the mesh: acc (7,) ← [V, V·x_B, V·y_B, V·z_B (z from h), A_wp, A_wp·x_F, A_wp·y_F].

    verts_e (n, 3) earth axes; faces (n_f, 3) uint32 (unsigned: no wrap-around on the gathers);
    poly (4, 3) scratch. Same clipping as clip_integrate; a cut triangle's part below may be
    fanned differently (the rule is exact for these integrands: same result to round-off).
    """
    acc7 = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    for f in range(faces.shape[0]):
        i0, i1, i2 = faces[f, 0], faces[f, 1], faces[f, 2]
        z0 = verts_e[i0, 2] - h
        z1 = verts_e[i1, 2] - h
        z2 = verts_e[i2, 2] - h
        if z0 > 0.0 and z1 > 0.0 and z2 > 0.0:
            continue
        if z0 <= 0.0 and z1 <= 0.0 and z2 <= 0.0:
            g = _tri_below(verts_e[i0, 0], verts_e[i0, 1], z0, verts_e[i1, 0], verts_e[i1, 1],
                           z1, verts_e[i2, 0], verts_e[i2, 1], z2)
            acc7 = _add7(acc7, g)
            continue
        if z0 != 0.0 and z1 != 0.0 and z2 != 0.0:
            # cut, no vertex on the plane: the part below is a triangle (one vertex below) or a
            # quadrilateral (two); any triangulation integrates the same polynomials exactly
            ax, ay, bx, by, cx, cy = (verts_e[i0, 0], verts_e[i0, 1], verts_e[i1, 0],
                                      verts_e[i1, 1], verts_e[i2, 0], verts_e[i2, 1])
            n_below = int(z0 < 0.0) + int(z1 < 0.0) + int(z2 < 0.0)
            # P the vertex alone on its side, then Q, R in the triangle's order
            if (z0 < 0.0) == (n_below == 1):
                px, py, pz, qx, qy, qz, rx, ry, rz = ax, ay, z0, bx, by, z1, cx, cy, z2
            elif (z1 < 0.0) == (n_below == 1):
                px, py, pz, qx, qy, qz, rx, ry, rz = bx, by, z1, cx, cy, z2, ax, ay, z0
            else:
                px, py, pz, qx, qy, qz, rx, ry, rz = cx, cy, z2, ax, ay, z0, bx, by, z1
            t = pz / (pz - qz)  # the cut points on P→Q and R→P (z = 0 there)
            xqx, xqy = px + t * (qx - px), py + t * (qy - py)
            t = rz / (rz - pz)
            xrx, xry = rx + t * (px - rx), ry + t * (py - ry)
            if n_below == 1:  # (P, xq, xr)
                g = _tri_below(px, py, pz, xqx, xqy, 0.0, xrx, xry, 0.0)
            else:  # (Q, R, xr, xq) = (Q, R, xr) + (Q, xr, xq)
                g = _tri_below(qx, qy, qz, rx, ry, rz, xrx, xry, 0.0)
                acc7 = _add7(acc7, g)
                g = _tri_below(qx, qy, qz, xrx, xry, 0.0, xqx, xqy, 0.0)
            acc7 = _add7(acc7, g)
            continue
        # a vertex on the plane: clip_triangle (kept vertices, ζ ≤ 0, and strict crossings,
        # in the triangle's order)
        m = 0
        for e in range(3):
            if e == 0:
                ia, ib, za, zb = i0, i1, z0, z1
            elif e == 1:
                ia, ib, za, zb = i1, i2, z1, z2
            else:
                ia, ib, za, zb = i2, i0, z2, z0
            if za <= 0.0:
                poly[m, 0] = verts_e[ia, 0]
                poly[m, 1] = verts_e[ia, 1]
                poly[m, 2] = za
                m += 1
            if (za < 0.0 and zb > 0.0) or (za > 0.0 and zb < 0.0):
                t = za / (za - zb)
                poly[m, 0] = verts_e[ia, 0] + t * (verts_e[ib, 0] - verts_e[ia, 0])
                poly[m, 1] = verts_e[ia, 1] + t * (verts_e[ib, 1] - verts_e[ia, 1])
                poly[m, 2] = za + t * (zb - za)
                m += 1
        for q in range(1, m - 1):
            g = _tri_below(poly[0, 0], poly[0, 1], poly[0, 2], poly[q, 0], poly[q, 1],
                           poly[q, 2], poly[q + 1, 0], poly[q + 1, 1], poly[q + 1, 2])
            acc7 = _add7(acc7, g)
    for k in range(7):
        acc[k] = acc7[k]


@nb.njit(cache=True, error_model="numpy")
def free_surface(
    verts_e: np.ndarray,
    faces: np.ndarray,
    mu: float,
    v_water: float,
    level0: float,
    z_min: float,
    z_max: float,
    poly: np.ndarray,
    acc: np.ndarray,
    res: np.ndarray,
) -> None:
    """Level and centroid of the water of one compartment.

    verts_e : (n, 3) compartment vertices in earth axes relative to ``z = 0`` of the level
        (absolute earth z), m. faces : (n_f, 3) uint32. mu : permeability.
    v_water : water volume, m³. level0 : starting guess of the level (earth z), m; z_min,
        z_max : the compartment's current lowest and highest vertex heights.
    poly (4, 3), acc (7,) : scratch.
    res : (7,) ← [level, x_c, y_c, z_c (centroid, earth), μ·A_wp, x_F, y_F (centre of the
        free surface, earth)].
    """
    n = verts_e.shape[0]
    if v_water <= 0.0:
        res[0] = z_min
        res[1] = 0.0
        res[2] = 0.0
        res[3] = z_min
        res[4] = 0.0
        for i in range(n):
            if verts_e[i, 2] <= z_min:
                res[1] = verts_e[i, 0]
                res[2] = verts_e[i, 1]
                break
        res[5] = res[1]
        res[6] = res[2]
        return
    h = min(max(level0, z_min), z_max)
    lo = z_min
    hi = z_max
    vol = 0.0
    awp = 0.0
    err = 0.0
    for _ in range(60):
        volume_below(verts_e, faces, h, poly, acc)
        vol = mu * acc[0]
        awp = mu * acc[4]
        err = vol - v_water
        if err > 0.0:
            hi = h
        else:
            lo = h
        # Close enough (1e-6 of the water, at least 1e-6 m³): finish with the linear
        # correction instead of another clip — the level is then off by O(err²/A_wp), and the
        # warm start makes this the usual one-clip exit. Else Newton (bisection-guarded).
        if abs(err) <= max(1e-6 * v_water, 1e-6) and awp > 0.0:
            h -= err / awp
            break
        if hi - lo < 1e-9:
            break
        hn = h - err / awp if awp > 0.0 else 0.5 * (lo + hi)
        if not (lo < hn < hi):
            hn = 0.5 * (lo + hi)
        h = hn
    res[0] = h
    if acc[0] > 0.0:  # centroid of the last clipped volume (at most 1e-6 of V away)
        res[1] = acc[1] / acc[0]
        res[2] = acc[2] / acc[0]
        res[3] = acc[3] / acc[0] + (h + err / awp if awp > 0.0 else h)
    else:
        res[1] = 0.0
        res[2] = 0.0
        res[3] = h
    res[4] = awp
    if acc[4] != 0.0:
        res[5] = acc[5] / acc[4]
        res[6] = acc[6] / acc[4]
    else:
        res[5] = res[1]
        res[6] = res[2]


@nb.njit(cache=True, fastmath=True, error_model="numpy")
def _place_comp(verts_b: np.ndarray, rot: np.ndarray, zg: float,
                out: np.ndarray) -> tuple[float, float]:
    """Compartment vertices (body, from G) in earth axes (x, y from G, z absolute) into
    ``out``; returns their (min z, max z). (fastmath: the reductions vectorise; n ≥ 1.)"""
    zmin = zmax = rot[2, 0] * verts_b[0, 0] + rot[2, 1] * verts_b[0, 1] + \
        rot[2, 2] * verts_b[0, 2] + zg
    for i in range(verts_b.shape[0]):
        bx, by, bz = verts_b[i, 0], verts_b[i, 1], verts_b[i, 2]
        out[i, 0] = rot[0, 0] * bx + rot[0, 1] * by + rot[0, 2] * bz
        out[i, 1] = rot[1, 0] * bx + rot[1, 1] * by + rot[1, 2] * bz
        ez = rot[2, 0] * bx + rot[2, 1] * by + rot[2, 2] * bz + zg
        out[i, 2] = ez
        zmin = ez if ez < zmin else zmin
        zmax = ez if ez > zmax else zmax
    return zmin, zmax


@nb.njit(cache=True, inline="always", error_model="numpy")
def room_stage(c, vol_state, zg, rot, rho, g, flood, fh) -> None:
    """Quasi-static room ``c`` of one stage: its free surface, its weight into fh (earth
    axes, about G) and its water centroid (wcen of ``flood``, earth axes from G).

    vol_state : the room's water volume state (m³); zg : the CoG's earth z (m); rot (3, 3)
    body → earth; flood : the tuple of :func:`~shipstab_cli.flooding.seam.make_flood`.
    """
    (comp_verts, comp_faces, comp_vstart, comp_fstart, comp_mu, comp_vmax, pan_pos, pan_area,
     pan_cd, pan_a, pan_b, levels, comp_e, fs_poly, fs_acc, fs_res, wcen, fs_pred) = flood[:18]
    v0, v1 = comp_vstart[c], comp_vstart[c + 1]
    zmin, zmax = _place_comp(comp_verts[v0:v1], rot, zg, comp_e[v0:v1])
    vol = min(max(vol_state, 0.0), comp_mu[c] * comp_vmax[c])
    # Warm start: the earlier stage's free surface moved with the ship about its own
    # centre F (the volume below a plane is stationary to first order for rotations about
    # an axis through the centre of the waterplane), plus the volume change over μ A_wp,
    # plus κ·|Δn|²/2 for the tilt Δn of the surface in body axes, κ from the last miss
    # (second order: large for a thin layer on a deck).
    h0 = levels[c]
    dn2 = 0.0
    h1 = 0.0
    if fs_pred[c, 4] > 0.0 and vol > 0.0:
        for d in range(3):
            dn = rot[2, d] - fs_pred[c, 5 + d]
            dn2 += dn * dn
        h1 = (rot[2, 0] * fs_pred[c, 0] + rot[2, 1] * fs_pred[c, 1]
              + rot[2, 2] * fs_pred[c, 2] + zg + (vol - fs_pred[c, 3]) / fs_pred[c, 4])
        h0 = h1 + 0.5 * fs_pred[c, 8] * dn2
    free_surface(comp_e[v0:v1], comp_faces[comp_fstart[c]:comp_fstart[c + 1]], comp_mu[c],
                 vol, h0, zmin, zmax, fs_poly, fs_acc, fs_res)
    levels[c] = fs_res[0]
    if vol > 0.0 and fs_res[4] > 0.0:
        if dn2 > 1e-8:  # (tilts of ≳ 1e-4 rad: smaller ones measure noise)
            fs_pred[c, 8] = 2.0 * (fs_res[0] - h1) / dn2
        fx, fy, fz = fs_res[5], fs_res[6], fs_res[0] - zg
        for d in range(3):
            fs_pred[c, d] = rot[0, d] * fx + rot[1, d] * fy + rot[2, d] * fz
            fs_pred[c, 5 + d] = rot[2, d]
        fs_pred[c, 3] = vol
        fs_pred[c, 4] = fs_res[4]
    else:
        fs_pred[c, 4] = 0.0
        fs_pred[c, 8] = 0.0
    wcen[c, 0] = fs_res[1]
    wcen[c, 1] = fs_res[2]
    wcen[c, 2] = fs_res[3] - zg
    wt = rho * g * vol
    fh[2] -= wt
    fh[3] -= wt * wcen[c, 1]
    fh[4] += wt * wcen[c, 0]


def merge_planar(verts: np.ndarray, faces: np.ndarray, rtol: float = 1e-10):
    """The same closed surface in fewer triangles: each set of coplanar faces (same plane and
    orientation) that covers a convex polygon is re-triangulated as a fan of that polygon's
    corners. Returns (verts, faces) (unused vertices dropped) or ``None`` if nothing merges.

    For the floodwater only: its integrands (volume, moments, waterplane) are polynomials the
    clip rule integrates exactly, over each triangle separately, so any triangulation of the
    same surface gives the same integrals below any plane to round-off (T-junctions between
    the merged polygons and their neighbours do not matter for a surface integral). A box
    meshed in 196 triangles needs 12; a deck's flat side walls, cut by every free surface on
    the deck, become two triangles each.
    """
    from scipy.spatial import ConvexHull, QhullError

    verts = np.asarray(verts, dtype=np.float64)
    faces = np.asarray(faces, dtype=np.int64)
    if faces.shape[0] < 4:
        return None
    a, b, c = verts[faces[:, 0]], verts[faces[:, 1]], verts[faces[:, 2]]
    cr = np.cross(b - a, c - a)
    area2 = np.linalg.norm(cr, axis=1)
    ok = area2 > 0.0
    n = np.zeros_like(cr)
    n[ok] = cr[ok] / area2[ok, None]
    d = np.einsum("ij,ij->i", n, a)
    size = float(np.ptp(verts, axis=0).max()) or 1.0
    key = np.c_[np.round(n * 1e9), np.round(d / size * 1e9)]
    _, group = np.unique(key, axis=0, return_inverse=True)
    group = group.ravel()
    new_faces = []
    merged = False
    for gi in np.unique(group):
        idx = np.nonzero(group == gi)[0]
        if idx.size < 3 or not ok[idx].all():
            new_faces.append(faces[idx])
            continue
        nn = n[idx[0]]
        vid = np.unique(faces[idx])
        p = verts[vid]
        if np.abs(p @ nn - d[idx[0]]).max() > 1e-9 * size:
            new_faces.append(faces[idx])
            continue
        u = np.cross(nn, [1.0, 0.0, 0.0] if abs(nn[0]) < 0.9 else [0.0, 1.0, 0.0])
        u /= np.linalg.norm(u)
        w = np.cross(nn, u)  # (u, w, n) right-handed: counter-clockwise in (u, w) is outward
        q = np.c_[p @ u, p @ w]
        try:
            hull = ConvexHull(q)
        except (QhullError, ValueError):
            new_faces.append(faces[idx])
            continue
        total = 0.5 * float(area2[idx].sum())
        if hull.vertices.size - 2 >= idx.size or abs(hull.volume - total) > rtol * total:
            new_faces.append(faces[idx])
            continue
        ring = vid[hull.vertices]  # counter-clockwise
        new_faces.append(np.c_[np.full(ring.size - 2, ring[0]), ring[1:-1], ring[2:]])
        merged = True
    if not merged:
        return None
    f = np.concatenate(new_faces)
    keep = np.unique(f)
    new = -np.ones(verts.shape[0], dtype=np.int64)
    new[keep] = np.arange(keep.size)
    return np.ascontiguousarray(verts[keep]), np.ascontiguousarray(new[f])


# Every run of a loading condition builds the same floodwater tuple: the merged meshes are
# kept by the bytes of their input (merge_planar was half of a run's set-up, ~25 ms), in
# memory for the runs of one process and on disk (``merged`` cache, :func:`_disk_key`) for the
# next command: with scipy.spatial's import, ~60 ms of a ``shipstab simulate`` start-up.
_SIMPLIFIED: dict[bytes, tuple] = {}
_SIMPLIFIED_NAMES = ("verts", "faces", "vstart", "fstart")


def _disk_key(key: bytes) -> str:
    """The disk cache's name for input digest ``key``: with this file's bytes and the numpy
    and scipy versions (Qhull orders the merged polygons), so a changed merge misses."""
    import scipy

    from ..diskcache import code_digest

    h = hashlib.sha256(key)
    h.update(f"scipy-{scipy.__version__} {code_digest(__file__)}".encode())
    return h.hexdigest()


def _simplify_compartments(verts, faces, vstart, fstart):
    """Each compartment mesh through :func:`merge_planar`; offsets rebuilt. The result's
    arrays are shared between calls with equal input: read only. A disk-cache hit returns
    the arrays the merge made, bit for bit."""
    from ..diskcache import cache_root, save_npz

    h = hashlib.sha256()
    for a in (verts, faces, vstart, fstart):
        a = np.ascontiguousarray(a)
        h.update(str((a.dtype, a.shape)).encode())
        h.update(a.tobytes())
    key = h.digest()
    out = _SIMPLIFIED.get(key)
    if out is None:
        if len(_SIMPLIFIED) >= 64:
            _SIMPLIFIED.clear()
        path = cache_root("merged") / f"{_disk_key(key)}.npz"
        try:
            with np.load(path) as data:
                out = tuple(data[n] for n in _SIMPLIFIED_NAMES)
        except (OSError, ValueError, KeyError):
            out = _simplify(verts, faces, vstart, fstart)
            save_npz(path, **dict(zip(_SIMPLIFIED_NAMES, out, strict=True)))
        _SIMPLIFIED[key] = out
    return out


def _simplify(verts, faces, vstart, fstart):
    vs, fs = [], []
    for c in range(vstart.shape[0] - 1):
        v = verts[vstart[c]:vstart[c + 1]]
        f = faces[fstart[c]:fstart[c + 1]]
        m = merge_planar(v, f)
        if m is not None:
            v, f = m
        vs.append(v)
        fs.append(f)
    if not vs:
        return verts, faces, vstart, fstart
    return (np.concatenate(vs), np.concatenate(fs),
            np.cumsum([0] + [v.shape[0] for v in vs]), np.cumsum([0] + [f.shape[0] for f in fs]))
