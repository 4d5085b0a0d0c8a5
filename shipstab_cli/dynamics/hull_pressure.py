"""Hydrostatic and Froude–Krylov forces of the hull: the incident pressure integrated over the
instantaneous wetted surface of the closed hull mesh (design §6.2).

Hydrostatics + Froude–Krylov: the total incident pressure p = ρ g (η_d(s, z′) − z) with
Wheeler stretching (z′ = z − η in deep water) is evaluated at every hull vertex below the
incident surface and integrated exactly as a linear function over every flat (clipped)
triangle:  F = −∫ p n dS, M = −∫ p (r − r_G) × n dS. For a long-crested sea the dynamic
pressure depends on the position along the propagation direction s = x cos β + y sin β and on
z′ only; it is tabulated on a grid of s (spacing ``ds``) and of fixed z′ levels (design §8)
and interpolated bilinearly. In calm water the pressure is exactly linear and the forces equal
the hydrostatics kernel's to round-off.

How the integration is kept cheap (issue 4):

* The pressure integral over a fully wetted flat triangle is linear in its three vertex
  pressures with weights fixed in body axes, so the sum over all fully wetted triangles is
  Σ_v p_v W_v with per-vertex weights W_v (6,) precomputed once (:func:`hull_weights`); only
  the triangles the surface cuts are clipped (in body axes: clipping commutes with the rigid
  motion), with the same polygons and fans as before, and their corner terms replaced by the
  clipped integral (:func:`_hull_core`). Vertices above the highest tabulated elevation are
  dry without a look-up; the z′ bracket is a table look-up. Same results to round-off.
  The pressure loop's time is the latency of its chain of dependent loads (position → row →
  η → ζ → level bracket → head), so the chain is kept short: the vertices' positions along s
  come in table rows (x = s/ds, :func:`_place_zs`, one multiplication folded into the
  vectorised placement), the row bracket needs no clamping when the table holds every
  vertex's rows (always, unless a yaw beyond the table's ±20° allowance cuts it short), and
  each level bin carries its bracket's interpolation coefficients (:func:`level_affine`):
  1–5 % less time per stage on the DTMB 5415, the same results to round-off. The chain is
  then cut into passes over the vertices (bracket, ζ, level, head: :func:`_pressure_loop`),
  so that many vertices' steps overlap: ~30 % less time in the look-ups on the damaged
  Ro-Ro, the same values bit for bit.
  With the vertices sorted by height and the faces by their lowest vertex (:func:`hull_order`),
  only the faces between the last wet and the first dry vertex index can be cut, so the cut
  scan looks at a narrow band of faces (:func:`face_span`) and the weighted sum stops after
  the last wet vertex. A cut face's one or two wet sub-triangles are fractions of the face
  with points that are combinations of its corners, so its correction (clipped integral minus
  the corner terms) is four scalars times per-face constants (the area vector N and v_c × N,
  :func:`face_weights`), the odd corner picked by indexed loads: ~30 % less time in
  :func:`_hull_cut`, the same integrals to round-off (≤ 1e-11 of the corrections).
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np

from .. import _jitcache  # noqa: F401  (numba's cache: stamped by every kernel source)
from ..waves.table import (
    _EPS_Z,
    _aligned,
    _bracket,
    _interp_rows,
    _n_bins,
    _row_bracket,
    _update_table,
    level_affine,
    level_bins,
)
from .state import P_COSB, P_DS, P_G, P_RAMP, P_RHO, P_SINB, rotation_matrix

# -- hull pressure integration -----------------------------------------------------------------

@nb.njit(cache=True, error_model="numpy")
def place_vertices(
    verts_b: np.ndarray, pos: np.ndarray, rot: np.ndarray, cos_b: float, sin_b: float,
    work_e: np.ndarray, work_s: np.ndarray,
) -> tuple[float, float]:
    """Rotate body vertices (relative to G) to earth axes (still relative to G) into
    ``work_e`` and their position along the wave direction into ``work_s``; returns the
    (min, max) of s."""
    smin = np.inf
    smax = -np.inf
    for v in range(verts_b.shape[0]):
        bx, by, bz = verts_b[v, 0], verts_b[v, 1], verts_b[v, 2]
        ex = rot[0, 0] * bx + rot[0, 1] * by + rot[0, 2] * bz
        ey = rot[1, 0] * bx + rot[1, 1] * by + rot[1, 2] * bz
        ez = rot[2, 0] * bx + rot[2, 1] * by + rot[2, 2] * bz
        work_e[v, 0] = ex
        work_e[v, 1] = ey
        work_e[v, 2] = ez
        s = (ex + pos[0]) * cos_b + (ey + pos[1]) * sin_b
        work_s[v] = s
        smin = min(smin, s)
        smax = max(smax, s)
    return smin, smax


# fastmath: the products contract to fused multiply-adds (the results were verified with it)
@nb.njit(cache=True, fastmath=True, error_model="numpy")
def _place_zs(
    verts_t: np.ndarray, pos: np.ndarray, rot: np.ndarray, cos_b: float, sin_b: float,
    inv_ds: float, zabs: np.ndarray, xv: np.ndarray,
) -> tuple[float, float, float]:
    """Earth z of every body vertex (relative to G; verts_t (3, n_v): the coordinates as
    rows, so that the loop reads them contiguously and vectorises) and its position along
    the wave direction in rows of the earth-fixed table grid, x = s/ds (s = x cos β + y sin β,
    ds = 1/inv_ds); returns (min x, max x, min z), G's included (:func:`_extremes`)."""
    r0, r1, r2 = rot[2, 0], rot[2, 1], rot[2, 2]
    q0 = (cos_b * rot[0, 0] + sin_b * rot[1, 0]) * inv_ds
    q1 = (cos_b * rot[0, 1] + sin_b * rot[1, 1]) * inv_ds
    q2 = (cos_b * rot[0, 2] + sin_b * rot[1, 2]) * inv_ds
    xg = (pos[0] * cos_b + pos[1] * sin_b) * inv_ds
    zg = pos[2]
    vx, vy, vz = verts_t[0], verts_t[1], verts_t[2]
    for v in range(vx.shape[0]):
        bx, by, bz = vx[v], vy[v], vz[v]
        zabs[v] = r0 * bx + r1 * by + r2 * bz + zg
        xv[v] = q0 * bx + q1 * by + q2 * bz + xg
    return _extremes(xv, zabs, xg, zg)


@nb.njit(cache=True, error_model="numpy")
def _extremes(xv: np.ndarray, zabs: np.ndarray, xg: float, zg: float) -> tuple:
    """(min(xg, min xv), max(xg, max xv), min(zg, min zabs)) in four interleaved running
    extremes each (numba's min/max reductions do not vectorise; four chains of compare and
    select run in parallel instead of one). The values are exact, in any order."""
    a0 = a1 = a2 = a3 = b0 = b1 = b2 = b3 = xg
    c0 = c1 = c2 = c3 = zg
    n = xv.shape[0]
    m = n - n % 4
    for v in range(0, m, 4):
        x0, x1, x2, x3 = xv[v], xv[v + 1], xv[v + 2], xv[v + 3]
        z0, z1, z2, z3 = zabs[v], zabs[v + 1], zabs[v + 2], zabs[v + 3]
        a0 = x0 if x0 < a0 else a0
        a1 = x1 if x1 < a1 else a1
        a2 = x2 if x2 < a2 else a2
        a3 = x3 if x3 < a3 else a3
        b0 = x0 if x0 > b0 else b0
        b1 = x1 if x1 > b1 else b1
        b2 = x2 if x2 > b2 else b2
        b3 = x3 if x3 > b3 else b3
        c0 = z0 if z0 < c0 else c0
        c1 = z1 if z1 < c1 else c1
        c2 = z2 if z2 < c2 else c2
        c3 = z3 if z3 < c3 else c3
    for v in range(m, n):
        x, z = xv[v], zabs[v]
        a0 = x if x < a0 else a0
        b0 = x if x > b0 else b0
        c0 = z if z < c0 else c0
    return (min(min(a0, a1), min(a2, a3)), max(max(b0, b1), max(b2, b3)),
            min(min(c0, c1), min(c2, c3)))


_THIRD = 1.0 / 3.0
_TWELFTH = 1.0 / 12.0


@nb.njit(cache=True, inline="always", error_model="numpy")
def _tri6(ax, ay, az, bx, by, bz, cx, cy, cz, pa, pb, pc):
    """−∫ p n dS and −∫ p r × n dS of a flat triangle with linear pressure (r from G).

    ∫ p dS = S (pa + pb + pc)/3;  ∫ p r dS = S/12 [(pa + pb + pc)(a + b + c) + pa a + pb b + pc c]
    """
    ux, uy, uz = bx - ax, by - ay, bz - az
    vx, vy, vz = cx - ax, cy - ay, cz - az
    nx = 0.5 * (uy * vz - uz * vy)
    ny = 0.5 * (uz * vx - ux * vz)
    nz = 0.5 * (ux * vy - uy * vx)
    sp = pa + pb + pc
    ip = sp * _THIRD
    rx = (sp * (ax + bx + cx) + pa * ax + pb * bx + pc * cx) * _TWELFTH
    ry = (sp * (ay + by + cy) + pa * ay + pb * by + pc * cy) * _TWELFTH
    rz = (sp * (az + bz + cz) + pa * az + pb * bz + pc * cz) * _TWELFTH
    return (-ip * nx, -ip * ny, -ip * nz, -(ry * nz - rz * ny), -(rz * nx - rx * nz),
            -(rx * ny - ry * nx))


@nb.njit(cache=True, error_model="numpy")
def hull_weights(verts: np.ndarray, faces: np.ndarray, wvt: np.ndarray) -> None:
    """Per-vertex weights W_v of the pressure integral, wvt (6, n_v): for a mesh wetted all
    over, [−∫ p n dS, −∫ p r × n dS] = Σ_v p_v W_v (the sum of :func:`_tri6` over the faces,
    which is linear in the vertex pressures), in the frame of ``verts``."""
    wvt[:, :] = 0.0
    for f in range(faces.shape[0]):
        i0, i1, i2 = faces[f, 0], faces[f, 1], faces[f, 2]
        for c in range(3):
            pa = 1.0 if c == 0 else 0.0
            pb = 1.0 if c == 1 else 0.0
            pc = 1.0 if c == 2 else 0.0
            w = _tri6(verts[i0, 0], verts[i0, 1], verts[i0, 2], verts[i1, 0], verts[i1, 1],
                      verts[i1, 2], verts[i2, 0], verts[i2, 1], verts[i2, 2], pa, pb, pc)
            v = faces[f, c]
            for q in range(6):
                wvt[q, v] += w[q]


@nb.njit(cache=True, error_model="numpy")
def face_weights(verts: np.ndarray, faces: np.ndarray, wf: np.ndarray) -> None:
    """Per-face constants of the cut corrections (:func:`_hull_cut`), wf (n_f, 12): the area
    vector N = ½ (b − a) × (c − a) of face f and v_c × N of each corner c, in the frame of
    ``verts``. Any part of the face's plane with a pressure linear over each of its triangles
    integrates to F = −(β/3) N, M = −(1/12) Σ_c α_c (v_c × N) for scalars β, α_c (the
    sub-triangles are fractions of N, their points combinations of the corners): for the
    whole face, β = Σ p_c and α_c = Σ p + p_c (:func:`_tri6`)."""
    for f in range(faces.shape[0]):
        i0, i1, i2 = faces[f, 0], faces[f, 1], faces[f, 2]
        ux = verts[i1, 0] - verts[i0, 0]
        uy = verts[i1, 1] - verts[i0, 1]
        uz = verts[i1, 2] - verts[i0, 2]
        vx = verts[i2, 0] - verts[i0, 0]
        vy = verts[i2, 1] - verts[i0, 1]
        vz = verts[i2, 2] - verts[i0, 2]
        nx = 0.5 * (uy * vz - uz * vy)
        ny = 0.5 * (uz * vx - ux * vz)
        nz = 0.5 * (ux * vy - uy * vx)
        wf[f, 0] = nx
        wf[f, 1] = ny
        wf[f, 2] = nz
        for c in range(3):
            i = faces[f, c]
            x, y, z = verts[i, 0], verts[i, 1], verts[i, 2]
            wf[f, 3 + 3 * c] = y * nz - z * ny
            wf[f, 4 + 3 * c] = z * nx - x * nz
            wf[f, 5 + 3 * c] = x * ny - y * nx


@nb.njit(cache=True, error_model="numpy")
def face_span(faces: np.ndarray, span: np.ndarray) -> None:
    """Vertex-index bounds of the faces for the cut scan of :func:`_hull_cut`, span (4, n_f):
    each face's smallest and largest vertex index, the running maximum of the largest over
    faces 0..f and the running minimum of the smallest over faces f..n_f − 1 (both monotone,
    so bisection finds where the faces that can be cut start and end: with the faces ordered
    by their lowest vertex (:func:`hull_order`) that is a narrow band)."""
    n_f = faces.shape[0]
    run = -1
    for f in range(n_f):
        lo = min(faces[f, 0], min(faces[f, 1], faces[f, 2]))
        hi = max(faces[f, 0], max(faces[f, 1], faces[f, 2]))
        span[0, f] = lo
        span[1, f] = hi
        run = max(run, hi)
        span[2, f] = run
    run = np.iinfo(np.int64).max
    for f in range(n_f - 1, -1, -1):
        run = min(run, span[0, f])
        span[3, f] = run


@nb.njit(cache=True, inline="always", error_model="numpy")
def _first_at_least(a: np.ndarray, x: int) -> int:
    """First index i of the non-decreasing ``a`` with a[i] ≥ x (a.shape[0] if none)."""
    lo = 0
    hi = a.shape[0]
    while lo < hi:
        mid = (lo + hi) >> 1
        if a[mid] < x:
            lo = mid + 1
        else:
            hi = mid
    return lo


@nb.njit(cache=True, error_model="numpy")
def _hull_core(
    verts: np.ndarray, faces: np.ndarray, span: np.ndarray, wf: np.ndarray, wvt: np.ndarray,
    zabs: np.ndarray, xv: np.ndarray, j0: float, exact: bool,
    tab: np.ndarray, n_rows: int, eta_max: float,
    z_levels: np.ndarray, lbin: np.ndarray, inv_bin: float, aligned: bool, inv_dz: np.ndarray,
    lab: np.ndarray, rg: float, zeta: np.ndarray, pres: np.ndarray, pidx: np.ndarray,
    pwork: np.ndarray, poly: np.ndarray, ppoly: np.ndarray, out: np.ndarray,
) -> None:
    """Hydrostatic + Froude–Krylov force and moment about G in the frame of ``verts``.

    verts (n_v, 3) vertices relative to G in any frame, faces (n_f, 3) uint32 with their
    :func:`face_span` span (4, n_f) and :func:`face_weights` wf (n_f, 12), wvt (6, n_v) their
    :func:`hull_weights` in that frame;
    zabs, xv (n_v,) earth z and position along s of each vertex in table rows: row r of tab
    (C-contiguous, r < n_rows, max η ≤ eta_max) is at x = j0 + r. ``exact``: j0 is an integer
    and every vertex's bracket ⌊x⌋ − j0, ⌊x⌋ − j0 + 1 is a row of the table (then the look-up
    takes it as it is); otherwise it is clamped to the table as :func:`_interp` does.
    zeta, pres (n_v,), pidx (2, n_v) int64, pwork (2, n_v), poly (4, 3), ppoly (4,) scratch;
    out (6,) ← [F, M] in the frame of ``verts``.

    ζ = z − η(s) at each vertex (dry above eta_max: ζ is evaluated only if a cut triangle
    needs it); p = ρ g (η_d(s, ζ) − z) below the surface. All fully wetted triangles sum to
    Σ p_v W_v; each triangle the surface cuts (a vertex with ζ < 0 and one with ζ > 0) has its
    corner terms replaced by the integral over its clipped polygon (:func:`_hull_cut`).
    """
    wet_hi, dry_lo = _hull_pressure(zabs, xv, j0, exact, tab, n_rows, eta_max, z_levels, lbin,
                                    inv_bin, aligned, inv_dz, lab, rg, zeta, pres, pidx,
                                    pwork)
    _hull_sum(pres, wvt, wet_hi + 1, out)
    _hull_cut(verts, faces, span, wf, wet_hi, dry_lo, zabs, xv, j0, tab, n_rows, zeta,
              pres, poly, ppoly, out)


@nb.njit(cache=True, error_model="numpy")
def _hull_pressure(
    zabs: np.ndarray, xv: np.ndarray, j0: float, exact: bool, tab: np.ndarray, n_rows: int,
    eta_max: float, z_levels: np.ndarray, lbin: np.ndarray, inv_bin: float, aligned: bool,
    inv_dz: np.ndarray, lab: np.ndarray, rg: float, zeta: np.ndarray, pres: np.ndarray,
    pidx: np.ndarray, pwork: np.ndarray,
) -> tuple[int, int]:
    """ζ (zeta, +inf where dry above eta_max) and pressure (pres, 0 where ζ ≥ 0) per vertex;
    returns the largest index of a vertex with ζ < 0 (−1 if none) and the smallest of one with
    ζ > 0 (n_v if none), the bounds of the cut scan (:func:`_hull_cut`).

    ``aligned``: :func:`_aligned` of the levels (then the bin gives the bracket directly);
    ``exact``: the row brackets lie in the table (:func:`_hull_core`); pidx (2, n_v) int64,
    pwork (2, n_v) scratch.
    The loop is compiled once for each pair of values (fewer live registers and instructions
    in the loop). At least two levels.
    """
    if exact:
        if aligned:
            return _pressure_loop(zabs, xv, j0, True, tab, n_rows, eta_max, z_levels, lbin,
                                  inv_bin, True, inv_dz, lab, rg, zeta, pres, pidx, pwork)
        return _pressure_loop(zabs, xv, j0, True, tab, n_rows, eta_max, z_levels, lbin, inv_bin,
                              False, inv_dz, lab, rg, zeta, pres, pidx, pwork)
    if aligned:
        return _pressure_loop(zabs, xv, j0, False, tab, n_rows, eta_max, z_levels, lbin, inv_bin,
                              True, inv_dz, lab, rg, zeta, pres, pidx, pwork)
    return _pressure_loop(zabs, xv, j0, False, tab, n_rows, eta_max, z_levels, lbin, inv_bin,
                          False, inv_dz, lab, rg, zeta, pres, pidx, pwork)


@nb.njit(cache=True, inline="always", error_model="numpy")
def _pressure_loop(zabs, xv, j0, exact, tab, n_rows, eta_max, z_levels, lbin, inv_bin, aligned,
                   inv_dz, lab, rg, zeta, pres, pidx, pwork):
    """The loops of :func:`_hull_pressure` (``exact``, ``aligned`` constants where it is
    inlined), over the vertices up to the last one below eta_max (the rest are dry).

    In passes over the vertices, each with a short chain of dependent steps, instead of one
    loop with the whole chain (position → row → η → ζ → level bracket → head) per vertex:
    the loop's time was that chain's latency, the out-of-order window holding only a few
    vertices' chains; in passes the vertices' steps overlap (the bracket passes vectorise).
    Per vertex the same operations in the same order, so the same values bit for bit
    (~30 % less time per call on the damaged Ro-Ro's 3771 vertices, 2026-12-21). Between the
    passes: the row offset and the head's level offset in pidx (2, n_v) int64, the row
    fraction and the level fraction in pwork (2, n_v).

    Computed indices are cast to unsigned (numba then skips the negative-index wrap-around,
    a large part of the instructions here); they are non-negative by construction.
    """
    n_l = z_levels.shape[0]
    n_lc = tab.shape[1]
    tf = tab.reshape(tab.size)
    lim = eta_max + _EPS_Z
    z_top = z_levels[0]
    z_bot = z_levels[n_l - 1]
    n_bins = lbin.shape[0] - 1
    n_v = zabs.shape[0]
    j_max = n_rows - 2
    roff, loff = pidx[0], pidx[1]
    wrow, flev = pwork[0], pwork[1]
    n = n_v  # past the last vertex below eta_max all are dry: no look-ups
    while n > 0 and zabs[n - 1] > lim:
        n -= 1
    for v in range(n, n_v):
        zeta[v] = np.inf
        pres[v] = 0.0
    # the row bracket of each vertex
    for v in range(n):
        x = xv[v] - j0
        if exact:  # 0 ≤ x < n_rows − 1: the bracket as it is
            j = int(x)
            w = x - j
        else:
            # clamped to the table as :func:`_interp` does, without branches
            j, w = _row_bracket(x, j_max)
        wrow[v] = w
        roff[v] = j * n_lc
    # ζ = z − η(s)
    for v in range(n):
        r0 = np.uint64(roff[v])
        w = wrow[v]
        zeta[v] = zabs[v] - (tf[r0] * (1.0 - w) + tf[r0 + np.uint64(n_lc)] * w)
    # the head's level bracket at z′ = ζ clamped to the levels (beyond them the end level's
    # value, f = 0 or 1 exactly), for the dry vertices too (discarded)
    if aligned:  # the bin is the bracket (a bin one off by rounding: f clamps to 0 or 1);
        # loff holds each vertex's bin until the next pass replaces it by the level offset
        for v in range(n):
            zc = min(max(zeta[v], z_bot), z_top)
            loff[v] = min(int((z_top - zc) * inv_bin), n_bins)
    for v in range(n):
        zc = min(max(zeta[v], z_bot), z_top)
        if aligned:
            bu = np.uint64(loff[v])
            l = lbin[bu]
            # f = (z_l − ζ)/(z_l − z_l+1) from the bin's own coefficients
            flev[v] = min(max(lab[bu, 0] - zc * lab[bu, 1], 0.0), 1.0)
        else:
            l = _bracket(zc, z_levels, lbin, inv_bin)
            flev[v] = min(max((z_levels[np.uint64(l)] - zc) * inv_dz[np.uint64(l)], 0.0), 1.0)
        loff[v] = 1 + l  # the head's column in the table's row
    # the head, the pressure and the bounds of the cut scan
    wet_hi = -1
    dry_lo = n
    for v in range(n):
        r0 = np.uint64(roff[v])
        r1 = r0 + np.uint64(n_lc)
        c1 = np.uint64(loff[v])
        c2 = c1 + np.uint64(1)
        w = wrow[v]
        w1 = 1.0 - w
        f = flev[v]
        z = zabs[v]
        ze = zeta[v]
        hd = (1.0 - f) * (tf[r0 + c1] * w1 + tf[r1 + c1] * w) + f * (
            tf[r0 + c2] * w1 + tf[r1 + c2] * w)
        # (above eta_max ζ > _EPS_Z > 0: dry, and its ζ is taken as +inf like the rest's)
        pres[v] = rg * (hd - z) if ze < 0.0 else 0.0
        zeta[v] = np.inf if z > lim else ze
        wet_hi = v if ze < 0.0 else wet_hi
        dry_lo = v if (ze > 0.0 and v < dry_lo) else dry_lo
    return wet_hi, dry_lo


# Vertices past the last wet one have p = 0; the sum stops at a multiple of this many terms
# past it (a multiple of the vectorised loop's block, so every nonzero term goes to the same
# lane as in the full sum and the skipped terms would only have added zeros: same values).
_SUM_BLOCK = 64


@nb.njit(cache=True, fastmath=True, error_model="numpy")
def _hull_sum(pres: np.ndarray, wvt: np.ndarray, n_wet: int, out: np.ndarray) -> None:
    """out ← Σ_v p_v W_v (six dot products; vectorised) given p_v = 0 for v ≥ n_wet."""
    a0 = a1 = a2 = a3 = a4 = a5 = 0.0
    w0, w1, w2, w3, w4, w5 = wvt[0], wvt[1], wvt[2], wvt[3], wvt[4], wvt[5]
    n = min(pres.shape[0], (n_wet + _SUM_BLOCK - 1) // _SUM_BLOCK * _SUM_BLOCK)
    for v in range(n):
        p = pres[v]
        a0 += p * w0[v]
        a1 += p * w1[v]
        a2 += p * w2[v]
        a3 += p * w3[v]
        a4 += p * w4[v]
        a5 += p * w5[v]
    out[0] = a0
    out[1] = a1
    out[2] = a2
    out[3] = a3
    out[4] = a4
    out[5] = a5


@nb.njit(cache=True, error_model="numpy")
def _hull_cut(verts, faces, span, wf, wet_hi, dry_lo, zabs, xv, j0, tab, n_rows, zeta,
              pres, poly, ppoly, out):
    """The cut-triangle corrections of :func:`_hull_core`, added to ``out``.

    A cut face has a vertex with ζ < 0, so index ≤ ``wet_hi``, and one with ζ > 0, index
    ≥ ``dry_lo``: only the faces between the bisected bounds of :func:`face_span` are looked
    at, and of those only the ones whose own index span passes the same test (no look-ups of
    ζ for the rest). A saving of the scan only: the same faces are clipped, in the same order.

    The wetted part (ζ ≤ 0) of a cut triangle, in the triangle's vertex order and fanned from
    its first vertex exactly as :func:`~shipstab_cli.hydrostatics.kernel.clip_triangle`
    orders it (the fan's diagonal matters for a pressure linear per sub-triangle). With no
    vertex on the surface (ζ ≠ 0, the usual case) the one or two sub-triangles are fractions
    of the face (t₁, t₂ the cut parameters) and their points combinations of its corners, so
    the correction (clipped integral minus the corner terms Σ p_v W_v counted for the face) is
    four scalars times the face's constants of :func:`face_weights`: no branch on which
    corner is the odd one out (indexed loads instead), the same integral to round-off. A
    vertex on the surface takes the general clip loop.
    """
    f0, f1, f2, f3, f4, f5 = out[0], out[1], out[2], out[3], out[4], out[5]
    # the face constants through one flat view: where this is compiled with numba's reference
    # counting (called from Python, :func:`hull_forces`), a row view per cut face would cost
    # an increment and a decrement each (~4 % of a damaged Ro-Ro step when the time loop
    # counted; its stages no longer do, :func:`~.motion._rhs`)
    wfl = wf.reshape(wf.size)
    f_lo = _first_at_least(span[2], dry_lo)
    f_hi = _first_at_least(span[3], wet_hi + 1)
    for fc in range(f_lo, f_hi):
        if span[1, fc] < dry_lo or span[0, fc] > wet_hi:
            continue
        i0, i1, i2 = faces[fc, 0], faces[fc, 1], faces[fc, 2]
        z0, z1, z2 = zeta[i0], zeta[i1], zeta[i2]
        if not (min(z0, min(z1, z2)) < 0.0 and max(z0, max(z1, z2)) > 0.0):
            continue
        # a cut triangle: the dry corners' ζ (for the cut points), then clip
        if z0 == np.inf:
            z0 = zabs[i0] - _interp_rows(tab, n_rows, xv[i0] - j0, 0)
            zeta[i0] = z0
        if z1 == np.inf:
            z1 = zabs[i1] - _interp_rows(tab, n_rows, xv[i1] - j0, 0)
            zeta[i1] = z1
        if z2 == np.inf:
            z2 = zabs[i2] - _interp_rows(tab, n_rows, xv[i2] - j0, 0)
            zeta[i2] = z2
        wb = fc * 12
        if z0 != 0.0 and z1 != 0.0 and z2 != 0.0:
            # O the odd corner (the wet one of one, the dry one of two), Q next, R previous;
            # cut points xq = O + t1 (Q − O) and xr = R + t2 (O − R). (p = 0 where dry.)
            one = int(z0 < 0.0) + int(z1 < 0.0) + int(z2 < 0.0) == 1
            k = 0 if (z0 < 0.0) == one else (1 if (z1 < 0.0) == one else 2)
            kq = 1 if k == 0 else (2 if k == 1 else 0)
            kr = 2 if k == 0 else (0 if k == 1 else 1)
            # the corners' ζ and p by selection (not reloaded through the picked indices)
            q0 = pres[i0]
            q1 = pres[i1]
            q2 = pres[i2]
            zo = z0 if k == 0 else (z1 if k == 1 else z2)
            zq = z1 if k == 0 else (z2 if k == 1 else z0)
            zr = z2 if k == 0 else (z0 if k == 1 else z1)
            po = q0 if k == 0 else (q1 if k == 1 else q2)
            pq = q1 if k == 0 else (q2 if k == 1 else q0)
            pr = q2 if k == 0 else (q0 if k == 1 else q1)
            t1 = zo / (zo - zq)
            t2 = zr / (zr - zo)
            # weights of the points O, Q, R, xq, xr in 12 ∫ p r dS / |N| and β = 3 ∫ p dS / |N|
            # of the sub-triangles (fractions of the face): one wet: (O, xq, xr), fraction
            # t1 (1 − t2); two wet: [Q, R, xr, xq] fanned from Q if O is corner 2, (Q, R, xr)
            # and (Q, xr, xq), fractions t2 and (1 − t1)(1 − t2), else from xq, (xq, Q, R)
            # and (xq, R, xr), fractions 1 − t1 and t1 t2.
            sp = pq + pr
            fan_q = k == 2
            g = t2 if fan_q else 1.0 - t1
            h = (1.0 - t1) * (1.0 - t2) if fan_q else t1 * t2
            ph = pq if fan_q else pr
            hp = h * ph
            gs = g * sp
            f1w = t1 * (1.0 - t2) * po
            wo = 2.0 * f1w if one else 0.0
            wq = 0.0 if one else g * (sp + pq) + (2.0 * hp if fan_q else 0.0)
            wr = 0.0 if one else g * (sp + pr) + (0.0 if fan_q else 2.0 * hp)
            wxq = f1w if one else (hp if fan_q else gs + hp)
            wxr = f1w if one else (gs + hp if fan_q else hp)
            beta = f1w if one else gs + hp
            spf = po + sp
            ao = wo + wxq * (1.0 - t1) + wxr * t2 - spf - po
            aq = wq + wxq * t1 - spf - pq
            ar = wr + wxr * (1.0 - t2) - spf - pr
            db = (beta - spf) * _THIRD
            co = wb + 3 + 3 * k
            cq = wb + 3 + 3 * kq
            cr = wb + 3 + 3 * kr
            f0 -= db * wfl[wb]
            f1 -= db * wfl[wb + 1]
            f2 -= db * wfl[wb + 2]
            f3 -= (ao * wfl[co] + aq * wfl[cq] + ar * wfl[cr]) * _TWELFTH
            f4 -= (ao * wfl[co + 1] + aq * wfl[cq + 1]
                   + ar * wfl[cr + 1]) * _TWELFTH
            f5 -= (ao * wfl[co + 2] + aq * wfl[cq + 2]
                   + ar * wfl[cr + 2]) * _TWELFTH
            continue
        p0 = pres[i0] if z0 < 0.0 else 0.0
        p1 = pres[i1] if z1 < 0.0 else 0.0
        p2 = pres[i2] if z2 < 0.0 else 0.0
        ax, ay, az = verts[i0, 0], verts[i0, 1], verts[i0, 2]
        bx, by, bz = verts[i1, 0], verts[i1, 1], verts[i1, 2]
        cx, cy, cz = verts[i2, 0], verts[i2, 1], verts[i2, 2]
        # remove the corner terms Σ p_v W_v counted for this triangle
        spf = p0 + p1 + p2
        db = spf * _THIRD
        a0 = (spf + p0) * _TWELFTH
        a1 = (spf + p1) * _TWELFTH
        a2 = (spf + p2) * _TWELFTH
        f0 += db * wfl[wb]
        f1 += db * wfl[wb + 1]
        f2 += db * wfl[wb + 2]
        f3 += a0 * wfl[wb + 3] + a1 * wfl[wb + 6] + a2 * wfl[wb + 9]
        f4 += a0 * wfl[wb + 4] + a1 * wfl[wb + 7] + a2 * wfl[wb + 10]
        f5 += a0 * wfl[wb + 5] + a1 * wfl[wb + 8] + a2 * wfl[wb + 11]
        # a vertex on the surface: the general clip (original vertices keep their pressure,
        # cut points are on the surface, p = 0)
        m = 0
        for a in range(3):
            if a == 0:
                za, zb, pa = z0, z1, p0
                px, py, pz, qx, qy, qz = ax, ay, az, bx, by, bz
            elif a == 1:
                za, zb, pa = z1, z2, p1
                px, py, pz, qx, qy, qz = bx, by, bz, cx, cy, cz
            else:
                za, zb, pa = z2, z0, p2
                px, py, pz, qx, qy, qz = cx, cy, cz, ax, ay, az
            if za <= 0.0:
                poly[m, 0] = px
                poly[m, 1] = py
                poly[m, 2] = pz
                ppoly[m] = pa
                m += 1
            if (za < 0.0 and zb > 0.0) or (za > 0.0 and zb < 0.0):
                t = za / (za - zb)
                poly[m, 0] = px + t * (qx - px)
                poly[m, 1] = py + t * (qy - py)
                poly[m, 2] = pz + t * (qz - pz)
                ppoly[m] = 0.0
                m += 1
        for tt in range(1, m - 1):
            g = _tri6(poly[0, 0], poly[0, 1], poly[0, 2], poly[tt, 0], poly[tt, 1],
                      poly[tt, 2], poly[tt + 1, 0], poly[tt + 1, 1], poly[tt + 1, 2],
                      ppoly[0], ppoly[tt], ppoly[tt + 1])
            f0 += g[0]
            f1 += g[1]
            f2 += g[2]
            f3 += g[3]
            f4 += g[4]
            f5 += g[5]
    out[0] = f0
    out[1] = f1
    out[2] = f2
    out[3] = f3
    out[4] = f4
    out[5] = f5


@nb.njit(cache=True, error_model="numpy")
def hull_forces(
    faces: np.ndarray,
    pos: np.ndarray,
    rho: float,
    g: float,
    table: np.ndarray,
    s0: float,
    ds: float,
    n_used: int,
    z_levels: np.ndarray,
    work_e: np.ndarray,
    work_s: np.ndarray,
    work_z: np.ndarray,
    work_p: np.ndarray,
    p3: np.ndarray,
    z3: np.ndarray,
    poly: np.ndarray,
    ppoly: np.ndarray,
    out: np.ndarray,
) -> None:
    """Hydrostatic + Froude–Krylov force and moment about the CoG, earth axes.

    work_e (n_v, 3), work_s (n_v,) : vertices from :func:`place_vertices` (relative to G).
    pos : (3,) CoG in earth axes.
    table, s0, ds, n_used, z_levels : the wave table of :func:`wave_table` (z_levels (n_l,)
        ≤ 0, decreasing, the z′ of table columns 1..n_l).
    work_z (n_v,), work_p (n_v,), p3 (3, 3), z3 (3,), poly (4, 3), ppoly (4,) : scratch.
    out : (6,) ← [F_x, F_y, F_z, M_x, M_y, M_z] in N and N·m (earth axes, about the CoG).

    Stand-alone evaluation of :func:`_hull_core` (the time loop's integration) in earth axes;
    it allocates its per-vertex weights and level index.
    """
    n_v = work_e.shape[0]
    if z_levels.shape[0] < 2:
        raise ValueError("hull_forces: at least two z' levels")
    wv = np.empty((6, n_v))
    hull_weights(work_e, faces, wv)
    zabs = np.empty(n_v)
    for v in range(n_v):
        zabs[v] = work_e[v, 2] + pos[2]
    lbin = np.empty(_n_bins(z_levels), dtype=np.int64)
    inv_dz = np.empty(max(z_levels.shape[0] - 1, 1))
    inv_bin = level_bins(z_levels, lbin, inv_dz)
    eta_max = -np.inf
    for j in range(n_used):
        eta_max = max(eta_max, table[j, 0])
    span = np.empty((4, faces.shape[0]), dtype=np.int64)
    face_span(faces, span)
    wf = np.empty((faces.shape[0], 12))
    face_weights(work_e, faces, wf)
    xv = np.empty(n_v)
    for v in range(n_v):
        xv[v] = (work_s[v] - s0) * (1.0 / ds)
    _hull_core(work_e, faces.astype(np.uint32), span, wf, wv, zabs, xv, 0.0, False,
               np.ascontiguousarray(table), n_used, eta_max, z_levels, lbin, inv_bin,
               _aligned(z_levels, inv_bin), inv_dz, level_affine(z_levels, lbin, inv_dz),
               rho * g, work_z, work_p, np.empty((2, n_v), dtype=np.int64), np.empty((2, n_v)),
               poly, ppoly, out)


@nb.njit(cache=True, error_model="numpy")
def _hydro(t, y, par, verts_b, omega, k, phase, depth_amp_t, z_levels, work) -> tuple:
    """Rotation, wave table and hull pressure forces of one stage.

    Fills rot and fh (earth axes, about G) of ``work``; returns (table slot, s_G, ramp).
    """
    misc, hw, tw = work
    rot, fh, fb, nu_dot, amat, f6, _, _ = misc
    (faces, wv, zabs, xv, zeta, pres, poly, ppoly, lbin, inv_dz, wpar, span, wf, lab, verts_t,
     pidx, pwork) = hw
    rho, g = par[P_RHO], par[P_G]
    cos_b, sin_b, ds = par[P_COSB], par[P_SINB], par[P_DS]
    rotation_matrix(y[3], y[4], y[5], rot)
    ramp_t = par[P_RAMP]
    ramp = 1.0 if t >= ramp_t or ramp_t <= 0.0 else 0.5 * (1.0 - math.cos(math.pi * t / ramp_t))
    s_g = y[0] * cos_b + y[1] * sin_b
    xmin, xmax, zlow = _place_zs(verts_t, y[0:3], rot, cos_b, sin_b, 1.0 / ds, zabs, xv)
    # the cached wave table at t spanning the hull's current extent along s
    inv_bin = wpar[0]
    slot = _update_table(t, ramp, xmin, xmax, zlow, ds, omega, k, phase, depth_amp_t,
                         z_levels, lbin, inv_bin, tw)
    j0, n_rows = tw[2][slot, 0], tw[2][slot, 1]
    # the brackets as they are unless the table was cut short (n_s rows, extreme yaw)
    exact = math.floor(xmin) >= j0 and math.floor(xmax) + 1 <= j0 + n_rows - 1
    _hull_core(verts_b, faces, span, wf, wv, zabs, xv, float(j0), exact, tw[0][slot], n_rows,
               tw[1][slot, 1], z_levels, lbin, inv_bin,
               wpar[1] != 0.0, inv_dz, lab, rho * g, zeta, pres, pidx, pwork, poly, ppoly, f6)
    # body → earth axes
    for a in range(3):
        fh[a] = rot[a, 0] * f6[0] + rot[a, 1] * f6[1] + rot[a, 2] * f6[2]
        fh[3 + a] = rot[a, 0] * f6[3] + rot[a, 1] * f6[4] + rot[a, 2] * f6[5]
    return slot, s_g, ramp


def make_work(n_v: int, n_s: int, n_comp: int, n_levels: int) -> tuple:
    """Scratch arrays of the stand-alone kernels (:func:`place_vertices`, :func:`wave_table`,
    :func:`hull_forces`): (rot, table, cos_work, work_e, work_s, work_z, work_p, p3, z3, poly,
    ppoly, out6, f6, nu6, a66). :func:`simulate` takes :func:`make_sim_work`."""
    return (np.empty((3, 3)), np.zeros((n_s, n_levels + 1)), np.empty((n_s, max(n_comp, 1))),
            np.empty((n_v, 3)), np.empty(n_v), np.empty(n_v), np.empty(n_v), np.empty((3, 3)),
            np.empty(3), np.empty((4, 3)), np.empty(4), np.empty(6), np.empty(6), np.empty(6),
            np.empty((6, 6)))


def hull_order(verts_b: np.ndarray, faces: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The hull mesh renumbered for the time loop: vertices by height (body z), faces by
    their lowest vertex. The same mesh (each face keeps its corner order, hence its
    orientation); results change only by the summation order (round-off). Sorted, the wet/dry
    tests of neighbouring vertices and faces mostly agree, which the branch predictor and the
    caches reward (~5 % on the pressure integration of the DTMB 5415 mesh)."""
    verts_b = np.asarray(verts_b, dtype=np.float64)
    faces = np.asarray(faces, dtype=np.int64)
    order = np.lexsort((verts_b[:, 1], verts_b[:, 0], verts_b[:, 2]))
    new = np.empty_like(order)
    new[order] = np.arange(order.size)
    f = new[faces]
    forder = np.lexsort((f.max(axis=1), f.min(axis=1)))
    return np.ascontiguousarray(verts_b[order]), np.ascontiguousarray(f[forder])
