"""Capytaine adapter: the mean wetted mesh, its lid, and the radiation/diffraction solve.

Axes (design §4). The BEM problem is posed in *earth axes at the mean position*: the ship is
placed in its equilibrium pose (heel φ, trim θ, G at earth (0, 0, z_G)), so the earth origin
lies on the calm surface straight below (or above) G, z up, x along the ship's +x (no yaw), y to
port. The six rigid-body modes are Surge, Sway, Heave (translations along earth x, y, z) and
Roll, Pitch, Yaw (right-handed rotations about earth axes through the rotation centre, normally
G = (0, 0, z_G)). Positive Roll turns +y (port) up, i.e. starboard down — the project's sign —
and positive Pitch turns the bow down.

Wave direction. Capytaine's incident wave (``capytaine.bem.airy_waves``) has the potential
φ₀ = −(i g/ω) e^{kz} e^{ik(x cos β + y sin β)} with time factor e^{−iωt}, hence the elevation
η = Re(a e^{i(k(x cos β + y sin β) − ωt)}): β is the angle from +x to the direction the waves
*travel*. That is exactly the project's heading (design §4), so ``wave_direction = radians(
heading)`` with no offset. β = 90° sends waves toward +y (port): they arrive from starboard.

Frequency-domain results are those of Capytaine (Babarit & Delhommeau 2015, Ancellin & Dias
2019): for a motion ξ_j(t) = Re(ξ̂_j e^{−iωt}) the radiation force is
F_i = Re((ω² A_ij − iω B_ij) ξ̂_j e^{−iωt}), i.e. F = −A ẍ − B ẋ; A∞ is the ω = ∞ solve
(free-surface condition φ = 0). Diffraction (scattering only) and Froude–Krylov forces are per
unit wave amplitude a for η = Re(a e^{−iωt}) at the origin (see :mod:`.database`).

Irregular frequencies are removed with a lid (Capytaine's extended boundary integral equation;
Malenica & Chen 1998): a mesh of the whole interior waterplane (:func:`waterplane_lid`: the
section of the wetted hull, any number of polygons, meshed up to the waterline; normals down)
on the free surface (see :data:`LID_DEPTH_FRACTION`). Capytaine's own ``Mesh.generate_lid``
keeps only the grid panels lying wholly inside the waterline; it covered 32–93 % of the
waterplanes of the project's triangle meshes, which left irregular frequencies in the band.
"""

from __future__ import annotations

import logging
import math
import time
from dataclasses import dataclass

import numba as nb
import numpy as np

from .. import _jitcache  # noqa: F401  (numba's cache: stamped by every kernel source)
from ..geometry.mesh import TriMesh, merge_vertices
from ..hydrostatics.kernel import clip_triangle, pose_vertices
from .green_tabulation import green_function

DOFS: tuple[str, ...] = ("Surge", "Sway", "Heave", "Roll", "Pitch", "Yaw")
"""Capytaine's rigid-body DOF names in the project's order (index 0..5)."""

SLIVER_AREA = 1e-8
"""Clipped triangles smaller than this (m²) are dropped from the wetted mesh."""

LID_DEPTH_FRACTION = 0.0
"""Default lid depth below the calm surface as a fraction of the draft: 0, the lid lies on the
free surface.

Capytaine's documentation on lids (user manual, "Extracting or generating a lid"; body.rst,
"Lid mesh") allows the lid on the free surface — ``generate_lid``'s default ``z = 0`` — or a
little below; panels on the free surface are called experimental there, and "the lower the lid,
the more robust the computation, but also the less irregular frequencies are removed". They
need Capytaine's ``gf_singularities="low_freq"`` Green function, the default since 2.2 (and the
only variant in finite depth), which :func:`run_capytaine` uses. With the full lid of
:func:`waterplane_lid` the free surface was the better choice in every case measured:

* a lid at depth d < h/4 (h its panel size) gives spurious rows of its own near ω √(h/g) ≈ 1,
  the top of the project's band (2 × 1 × 0.4 m box, 0.2 m panels: d = 0.01 T, B33 < 0 at 7.0 and
  8.25 rad/s; d = 0.05 T at 9.0; 60 × 12 × 8 m box at T = 4 m, 3 m panels: d = 0.05 T, a spike
  at 2.4 rad/s); lid panels of 0.1 m at d = 0.05 T removed the small box's (d/h, not d/T,
  matters), which would make lids 2–5 times finer than the hull;
* a deeper lid leaves the irregular frequencies of the layer above it, ω² = g k coth(k d)
  (10.25 rad/s at d = 0.25 T on the small box; formula 10.1), and a lid near the hull's first
  row of collocation points spoils the whole band (the 162-panel 100 m barge of
  tests/test_hydrodynamics.py, d = 1.72 m next to collocation points at 1.67 m: A33 −4.7 % at
  ω → 0, B44 < 0 at 0.5 rad/s);
* on the free surface: no spurious row on the small box up to 11.5 rad/s nor on the 60 m box up
  to 3.4 rad/s (1.8 × its band), A(ω → 0) and A∞ identical to the run without lid (at ω = ∞,
  φ = 0 on the free surface, a lid there has no effect), and within 1 % of a submerged fine
  lid elsewhere (0.1 m quadrilateral box at 3 and 4 rad/s).
"""

LID_SCHEME = "waterplane-fit-v2;z=0"
"""Identifies the lid construction and its default height; part of what a cached BEM result
depends on (for :func:`~shipstab_cli.hydrodynamics.database.cache_key`)."""

SLIVER_LID = 0.05
"""Lid triangles thinner than this fraction of the lid panel size (twice the area over the
longest edge) are dropped."""

LOG = logging.getLogger(__name__)


@dataclass(frozen=True)
class WettedMesh:
    """Open triangle mesh of the mean wetted surface (earth axes, z ≤ 0), normals out of the hull
    into the water.

    Attributes
    ----------
    vertices : float64 (n_vertices, 3), m, earth axes at the mean position (origin on the calm
        surface below G).
    faces : int64 (n_faces, 3), counter-clockwise seen from the water.
    """

    vertices: np.ndarray
    faces: np.ndarray

    @property
    def n_faces(self) -> int:
        return int(self.faces.shape[0])

    def areas(self) -> np.ndarray:
        """Face areas, shape (n_faces,), m²."""
        v = self.vertices[self.faces]
        return 0.5 * np.linalg.norm(np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0]), axis=1)

    @property
    def draft(self) -> float:
        """Deepest point below the calm surface, m (positive)."""
        return float(-self.vertices[:, 2].min()) if self.vertices.size else 0.0


@nb.njit(cache=True, error_model="numpy")
def _clip_all(verts: np.ndarray, faces: np.ndarray, out: np.ndarray) -> int:
    """Clip every triangle of a posed mesh to z ≤ 0; fan the 3- or 4-gons into triangles.

    verts : (n, 3) earth positions; faces : (m, 3); out : (2 m, 3, 3) receives triangles.
    Returns the number of triangles written (before the sliver filter).
    """
    p = np.empty((3, 3))
    zeta = np.empty(3)
    poly = np.empty((4, 3))
    k = 0
    for f in range(faces.shape[0]):
        zmax = -np.inf
        for i in range(3):
            vi = faces[f, i]
            for d in range(3):
                p[i, d] = verts[vi, d]
            zeta[i] = verts[vi, 2]
            zmax = max(zmax, zeta[i])
        if zmax <= 0.0:
            for i in range(3):
                for d in range(3):
                    out[k, i, d] = p[i, d]
            k += 1
            continue
        n = clip_triangle(p, zeta, poly)
        for t in range(1, n - 1):
            for d in range(3):
                out[k, 0, d] = poly[0, d]
                out[k, 1, d] = poly[t, d]
                out[k, 2, d] = poly[t + 1, d]
            k += 1
    return k


def wetted_mesh(
    hull: TriMesh,
    origin_body: np.ndarray,
    z_origin: float,
    phi: float,
    theta: float,
) -> WettedMesh:
    """The hull's part below the calm surface z = 0 in a pose, clipped exactly at z = 0.

    Parameters
    ----------
    hull : closed outward hull mesh, body axes (m).
    origin_body : shape (3,), body point that lands on the earth z axis — normally G (m).
    z_origin : earth height of that point, m (``Pose.z_g``).
    phi, theta : heel (starboard down +) and trim (bow down +), radians.

    The pose is :func:`~shipstab_cli.hydrostatics.kernel.pose_vertices`:
    x_e = R_y(θ) R_x(φ)(x_b − origin_body) + (0, 0, z_origin). Each triangle is clipped with
    :func:`~shipstab_cli.hydrostatics.kernel.clip_triangle`; quadrilaterals are split into two
    triangles, triangles below :data:`SLIVER_AREA` are dropped, coincident vertices (within
    1e-9 m) merged. Cut points get z = 0 exactly, so the waterline lies on the free surface.
    """
    posed = np.empty_like(hull.vertices)
    pose_vertices(hull.vertices, np.asarray(origin_body, dtype=np.float64), float(z_origin),
                  float(phi), float(theta), posed)
    tris = np.empty((2 * hull.n_faces, 3, 3))
    k = _clip_all(posed, hull.faces, tris)
    tris = tris[:k]
    area = 0.5 * np.linalg.norm(np.cross(tris[:, 1] - tris[:, 0], tris[:, 2] - tris[:, 0]), axis=1)
    tris = tris[area >= SLIVER_AREA]
    if tris.shape[0] == 0:
        raise ValueError("the hull has no wetted surface in this pose")
    verts = tris.reshape(-1, 3).copy()
    scale = max(1.0, float(np.abs(verts).max()))
    verts[np.abs(verts[:, 2]) <= 1e-12 * scale, 2] = 0.0
    verts[:, 2] = np.minimum(verts[:, 2], 0.0)
    faces = np.arange(verts.shape[0], dtype=np.int64).reshape(-1, 3)
    merged = merge_vertices(verts, faces, tol=1e-9)
    return WettedMesh(merged.vertices, merged.faces)


def _cpt_mesh(vertices: np.ndarray, faces: np.ndarray, name: str | None = None):
    """A Capytaine ``Mesh`` of triangles (Capytaine 3 skips its quality report; 2.x has no
    ``auto_check``)."""
    import capytaine as cpt

    v = np.asarray(vertices, dtype=np.float64)
    f = np.asarray(faces, dtype=np.int64)
    try:
        return cpt.Mesh(v, f, name=name, auto_check=False)
    except TypeError:
        return cpt.Mesh(v, f, name=name)


# ---------------------------------------------------------------------------------------------
# Lid: the interior waterplane, fitted to the waterline section
# ---------------------------------------------------------------------------------------------
def _as_triangles(faces: np.ndarray) -> np.ndarray:
    """Triangles (k, 3) of a face array of triangles (m, 3) or quadrilaterals (m, 4) (Capytaine
    pads triangles by repeating a vertex); faces with a repeated index are dropped."""
    f = np.asarray(faces, dtype=np.int64)
    if f.ndim != 2 or f.shape[1] not in (3, 4):
        raise ValueError(f"faces must have shape (m, 3) or (m, 4), got {f.shape}")
    t = np.concatenate([f[:, [0, 1, 2]], f[:, [0, 2, 3]]]) if f.shape[1] == 4 else f
    ok = (t[:, 0] != t[:, 1]) & (t[:, 1] != t[:, 2]) & (t[:, 0] != t[:, 2])
    return t[ok]


def _section_segments(vertices: np.ndarray, tris: np.ndarray, z: float):
    """Oriented segments where the plane z cuts the triangles.

    A vertex with z_v ≥ z counts as above (symbolic perturbation), so every cut triangle has one
    edge crossed downward (above → below) and one upward; the segment runs from the first cut to
    the second. For counter-clockwise (outward) faces this leaves the hull's inside on the
    segment's left seen from above. Returns (start, end, points): per segment the indices of
    its two ends in ``points`` (k, 2), one point per cut edge (computed once per edge, so that
    neighbouring triangles share it exactly).
    """
    above = vertices[:, 2] >= z
    a = above[tris]
    n_above = a.sum(axis=1)
    cut = (n_above == 1) | (n_above == 2)
    t, a = tris[cut], a[cut]
    m = t.shape[0]
    start = np.empty((m, 2), dtype=np.int64)
    end = np.empty((m, 2), dtype=np.int64)
    for k in range(3):
        i, j = t[:, k], t[:, (k + 1) % 3]
        ai, aj = a[:, k], a[:, (k + 1) % 3]
        pair = np.stack([np.minimum(i, j), np.maximum(i, j)], axis=1)
        down, up = ai & ~aj, ~ai & aj
        start[down] = pair[down]
        end[up] = pair[up]
    keys, inv = np.unique(np.concatenate([start, end]), axis=0, return_inverse=True)
    inv = inv.reshape(-1)
    lo, hi = vertices[keys[:, 0]], vertices[keys[:, 1]]
    s = (z - lo[:, 2]) / (hi[:, 2] - lo[:, 2])
    points = lo[:, :2] + s[:, None] * (hi[:, :2] - lo[:, :2])
    return inv[:m], inv[m:], points


def _polylines(start: np.ndarray, end: np.ndarray, points: np.ndarray, join_tol: float):
    """Closed polygons and open polylines (lists of point indices) from an oriented segment soup.

    Points closer than 1e-9 of the section's size are merged first (the cuts of one hull edge
    computed in two triangles, duplicated waterline vertices) and zero-length segments dropped.
    Segments are then followed while the next one is unique; the open pieces left (a saddle
    vertex on the plane, a hole where a sliver triangle was dropped, a non-manifold mesh) are
    joined end to start when their ends lie within ``join_tol``, and closed likewise.
    """
    from scipy.spatial import cKDTree

    n = points.shape[0]
    root = np.arange(n)
    size = float(np.ptp(points, axis=0).max()) if n else 0.0
    pairs = cKDTree(points).query_pairs(1e-9 * max(size, 1e-300), output_type="ndarray")

    def find(i: int) -> int:
        while root[i] != i:
            root[i] = root[root[i]]
            i = int(root[i])
        return i

    for a, b in pairs:
        ra, rb = find(int(a)), find(int(b))
        if ra != rb:
            root[max(ra, rb)] = min(ra, rb)
    root = np.array([find(i) for i in range(n)], dtype=np.int64)
    s, e = root[start], root[end]
    keep = s != e
    s, e = s[keep], e[keep]
    n_out = np.bincount(s, minlength=n)
    n_in = np.bincount(e, minlength=n)
    seg_of_start = np.full(n, -1, dtype=np.int64)
    seg_of_start[s] = np.arange(s.size)
    used = np.zeros(s.size, dtype=bool)
    closed: list[list[int]] = []
    open_: list[list[int]] = []
    # start open paths where a point has no unique predecessor, then the rest (cycles)
    order = np.concatenate([np.flatnonzero(n_in[s] != 1), np.arange(s.size)])
    for k0 in order:
        if used[k0]:
            continue
        path, k = [int(s[k0])], int(k0)
        while True:
            used[k] = True
            nxt_pt = int(e[k])
            if nxt_pt == path[0] and n_out[nxt_pt] == 1 and n_in[nxt_pt] == 1:
                closed.append(path)
                break
            path.append(nxt_pt)
            nxt = seg_of_start[nxt_pt]
            if n_out[nxt_pt] != 1 or n_in[nxt_pt] != 1 or nxt < 0 or used[nxt]:
                open_.append(path)
                break
            k = int(nxt)
    # join open pieces whose ends meet
    changed = True
    while changed and open_:
        changed = False
        for i, pi in enumerate(open_):
            if np.linalg.norm(points[pi[-1]] - points[pi[0]]) <= join_tol and len(pi) > 2:
                closed.append(pi[:-1] if pi[-1] == pi[0] else pi)
                open_.pop(i)
                changed = True
                break
            d = [np.linalg.norm(points[pi[-1]] - points[pj[0]]) if j != i else np.inf
                 for j, pj in enumerate(open_)]
            j = int(np.argmin(d))
            if d[j] <= join_tol:
                pj = open_[j]
                merged = pi + (pj[1:] if pj[0] == pi[-1] else pj)
                open_ = [q for m, q in enumerate(open_) if m not in (i, j)] + [merged]
                changed = True
                break
    return closed, open_


def _point_segment_distance(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Distance (n, k) from points p (n, 2) to segments a→b (k, 2)."""
    d = b - a
    dd = np.maximum(np.einsum("ij,ij->i", d, d), 1e-300)
    w = p[:, None, :] - a[None, :, :]
    s = np.clip(np.einsum("nkj,kj->nk", w, d) / dd, 0.0, 1.0)
    return np.linalg.norm(w - s[..., None] * d[None], axis=-1)


def _simplify_loop(p: np.ndarray, tol: float, min_gap: float) -> np.ndarray:
    """Douglas–Peucker simplification of a closed polygon (n, 2) to within ``tol``, then removal
    of vertices closer than ``min_gap`` to the previous kept one. Straight runs (the cuts of the
    hull's panel diagonals) and near-zero segments (cuts next to a vertex) disappear; every
    dropped vertex lies within ``tol`` (resp. ``min_gap``) of the result."""
    n = p.shape[0]
    if n <= 3:
        return p
    i1 = int(np.argmax(np.linalg.norm(p - p[0], axis=1)))
    if i1 == 0:
        return p[:1]
    ext = np.vstack([p, p[:1]])
    keep = np.zeros(n + 1, dtype=bool)
    keep[[0, i1, n]] = True
    stack = [(0, i1), (i1, n)]
    while stack:
        lo, hi = stack.pop()
        if hi - lo < 2:
            continue
        d = _point_segment_distance(ext[lo + 1:hi], ext[lo:lo + 1], ext[hi:hi + 1])[:, 0]
        j = int(np.argmax(d))
        if d[j] > tol:
            keep[lo + 1 + j] = True
            stack += [(lo, lo + 1 + j), (lo + 1 + j, hi)]
    q = p[keep[:n]]
    out = [q[0]]
    for v in q[1:]:
        if np.linalg.norm(v - out[-1]) >= min_gap:
            out.append(v)
    while len(out) > 1 and np.linalg.norm(out[-1] - out[0]) < min_gap:
        out.pop()
    return np.array(out)


def _resample(a: np.ndarray, b: np.ndarray, h: float) -> np.ndarray:
    """Points splitting the segment a→b into ceil(|ab|/h) equal parts, b excluded, shape (n, 2)."""
    n = max(1, int(math.ceil(float(np.linalg.norm(b - a)) / h - 1e-9)))
    s = np.arange(n)[:, None] / n
    return a[None] + s * (b - a)[None]


def _winding(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Winding number (n,) of points p (n, 2) about oriented segments a→b (k, 2)."""
    w = np.zeros(p.shape[0], dtype=np.int64)
    for c0 in range(0, p.shape[0], 2048):
        px, py = p[c0:c0 + 2048, 0:1], p[c0:c0 + 2048, 1:2]
        left = (b[:, 0] - a[:, 0]) * (py - a[:, 1]) - (px - a[:, 0]) * (b[:, 1] - a[:, 1])
        up = (a[:, 1] <= py) & (b[:, 1] > py) & (left > 0.0)
        down = (b[:, 1] <= py) & (a[:, 1] > py) & (left < 0.0)
        w[c0:c0 + 2048] = up.sum(axis=1) - down.sum(axis=1)
    return w


def waterline_section(vertices: np.ndarray, faces: np.ndarray, z: float) -> list[np.ndarray]:
    """Closed section polygons of a mesh in the plane z (earth axes), before any simplification.

    Parameters
    ----------
    vertices : (n, 3) m; faces : (m, 3) or (m, 4) int, outward (counter-clockwise from outside).
    z : plane height, m.

    Returns a list of (k, 2) arrays of (x, y): counter-clockwise seen from above around the
    hull's inside (a hole, e.g. a moonpool, runs clockwise). Empty when the plane misses the
    mesh. Segments that do not close (non-manifold or open meshes) are left out here.
    """
    v = np.asarray(vertices, dtype=np.float64)
    start, end, pts = _section_segments(v, _as_triangles(faces), float(z))
    if start.size == 0:
        return []
    size = float(np.ptp(pts, axis=0).max())
    loops, _ = _polylines(start, end, pts, 1e-9 * size)
    return [pts[lp] for lp in loops]


def polygon_area(p: np.ndarray) -> float:
    """Signed area (shoelace) of a closed polygon (k, 2), m², positive counter-clockwise."""
    x, y = p[:, 0], p[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))


def default_panel_size(vertices: np.ndarray, faces: np.ndarray) -> float:
    """A mesh's characteristic panel size, m: √2 × the mean face radius (largest distance from a
    face's centroid to its vertices, Capytaine's ``faces_radiuses``), i.e. the side of the
    square whose radius is that mean. Capytaine's ``generate_lid`` sizes its lid panels by the
    same mean radius; for a grid of h-squares cut in two it gives 1.05 h."""
    v = np.asarray(vertices, dtype=np.float64)[_as_triangles(faces)]
    c = v.mean(axis=1, keepdims=True)
    r = np.linalg.norm(v - c, axis=2).max(axis=1)
    r = r[r > 0.0]
    return float(math.sqrt(2.0) * r.mean()) if r.size else 0.0


@dataclass(frozen=True)
class Lid:
    """Panels of the interior waterplane at z (earth axes), normals down (−z, into the hull's
    inside toward the fluid below: Capytaine's convention for lids).

    Attributes
    ----------
    vertices : (n, 3) m, all at z.
    faces : (m, 4) int; triangles repeat their last vertex (Capytaine's padded layout); vertex
        order clockwise seen from above.
    z : lid height, m (≤ 0; 0 by default). panel_size : target panel side, m.
    """

    vertices: np.ndarray
    faces: np.ndarray
    z: float
    panel_size: float

    @property
    def n_faces(self) -> int:
        return int(self.faces.shape[0])

    def areas(self) -> np.ndarray:
        """Face areas (m,), m² (a quadrilateral as its two triangles 0-1-2 and 0-2-3)."""
        v = self.vertices[self.faces]
        a1 = np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0])[:, 2]
        a2 = np.cross(v[:, 2] - v[:, 0], v[:, 3] - v[:, 0])[:, 2]
        return -0.5 * (a1 + a2)

    @property
    def area(self) -> float:
        return float(self.areas().sum())


def waterplane_lid(
    vertices: np.ndarray,
    faces: np.ndarray,
    z: float | None = None,
    panel_size: float | None = None,
) -> Lid | None:
    """Mesh the whole interior waterplane of a wetted mesh at the height z (pure numpy/scipy).

    Parameters
    ----------
    vertices, faces : the wetted mesh (earth axes, m), (n, 3) and (m, 3) or (m, 4).
    z : lid height, m (≤ 0). Default −:data:`LID_DEPTH_FRACTION` × draft (on the surface).
    panel_size : target side of the lid panels, m; default :func:`default_panel_size` of the
        wetted mesh.

    Method. (1) The section of the wetted mesh at z (at z = 0 its waterline; a mesh top within
    1e-9 of its size below z counts as reaching it): every triangle crossing the plane gives an
    oriented segment (hull inside on its left), the segments are chained into closed polygons —
    any number: none (nothing crosses: ``None``), one, two for a catamaran, holes for a moonpool —
    and each polygon is simplified (Douglas–Peucker to 0.2 % of a panel, then vertices closer
    than 10 % of a panel to the previous one dropped: straight runs and the near-zero segments
    next to hull vertices go) and resampled to edges ≤ one panel. (2) A
    structured grid of about panel_size squares over the section's bounding box; the cells
    farther than half a panel from the waterline and inside (winding number > 0) are kept as
    quadrilateral panels. (3) The band between those cells and the waterline is triangulated:
    a Delaunay triangulation (scipy) of the waterline points, the band's grid nodes and the
    grid nodes further than half a panel from the waterline, made conforming to the waterline
    and to the cells' outline by splitting missing constraint edges at their midpoints, of which
    the triangles inside the section and outside the cells are kept. The lid thus fills the
    section polygon exactly (to the 0.2 % simplification; slivers thinner than
    :data:`SLIVER_LID` of a panel are left out), overlaps nothing and reaches the
    waterline all round; panels need not be conforming (Capytaine's constant panels).
    """
    from scipy.spatial import Delaunay, QhullError

    v = np.asarray(vertices, dtype=np.float64)
    tris = _as_triangles(faces)
    if tris.shape[0] == 0:
        return None
    h = float(panel_size) if panel_size else default_panel_size(v, tris)
    z = (-LID_DEPTH_FRACTION * float(-v[:, 2].min()) if z is None else float(z)) + 0.0
    # a waterline a hair below the plane (round-off in a user's mesh) still gives the section
    z_top = float(v[:, 2].max())
    z_cut = z_top if z - 1e-9 * max(1.0, float(np.abs(v).max())) <= z_top < z else z
    if not (h > 0.0 and math.isfinite(h)):
        return None
    start, end, pts = _section_segments(v, tris, z_cut)
    if start.size == 0:
        return None
    loops, paths = _polylines(start, end, pts, 1e-3 * h)

    # (1) waterline: simplified, resampled, oriented constraint segments
    seg_a: list[np.ndarray] = []
    seg_b: list[np.ndarray] = []
    for lp in loops:
        p = _simplify_loop(pts[lp], 0.002 * h, 0.1 * h)
        if p.shape[0] < 3 or abs(polygon_area(p)) < 1e-6 * h * h:
            continue
        q = np.concatenate([_resample(p[i], p[(i + 1) % len(p)], h) for i in range(len(p))])
        seg_a.append(q)
        seg_b.append(np.roll(q, -1, axis=0))
    for path in paths:  # open pieces (non-manifold or holed meshes): not simplified, but
        keep = [path[0]]  # points closer than 10 % of a panel dropped
        for k in path[1:-1]:
            if np.linalg.norm(pts[k] - pts[keep[-1]]) >= 0.1 * h:
                keep.append(k)
        path = keep + [path[-1]]
        q = np.concatenate([_resample(pts[a], pts[b], h) for a, b in zip(path[:-1], path[1:],
                                                                          strict=True)])
        seg_a.append(q)
        seg_b.append(np.vstack([q[1:], pts[path[-1]][None]]))
    if not seg_a:
        return None
    A, B = np.concatenate(seg_a), np.concatenate(seg_b)

    # (2) grid cells clear of the waterline
    lo_xy = np.minimum(A.min(axis=0), B.min(axis=0))
    hi_xy = np.maximum(A.max(axis=0), B.max(axis=0))
    span = hi_xy - lo_xy
    nx, ny = (max(1, int(round(s / h))) for s in span)
    hx, hy = span[0] / nx, span[1] / ny
    if not (hx > 0.0 and hy > 0.0):
        return None
    margin = 0.5 * h
    near = np.zeros((nx, ny), dtype=bool)
    smin, smax = np.minimum(A, B) - margin, np.maximum(A, B) + margin
    i0 = np.clip(np.floor((smin[:, 0] - lo_xy[0]) / hx).astype(int), 0, nx - 1)
    i1 = np.clip(np.floor((smax[:, 0] - lo_xy[0]) / hx).astype(int), 0, nx - 1)
    j0 = np.clip(np.floor((smin[:, 1] - lo_xy[1]) / hy).astype(int), 0, ny - 1)
    j1 = np.clip(np.floor((smax[:, 1] - lo_xy[1]) / hy).astype(int), 0, ny - 1)
    for k in range(A.shape[0]):
        near[i0[k]:i1[k] + 1, j0[k]:j1[k] + 1] = True
    ci, cj = np.meshgrid(np.arange(nx), np.arange(ny), indexing="ij")
    centres = np.stack([lo_xy[0] + (ci + 0.5) * hx, lo_xy[1] + (cj + 0.5) * hy], -1)
    cell = ~near
    cell[cell] = _winding(centres[cell], A, B) > 0

    # (3) the band: conforming Delaunay of waterline points and band grid nodes
    node_xy = np.stack(np.meshgrid(lo_xy[0] + hx * np.arange(nx + 1),
                                   lo_xy[1] + hy * np.arange(ny + 1), indexing="ij"), -1)
    padded = np.zeros((nx + 2, ny + 2), dtype=bool)
    padded[1:-1, 1:-1] = cell
    # cells around node (i, j): (i-1, j-1), (i, j-1), (i-1, j), (i, j) -> padded offsets
    around = np.stack([padded[:-1, :-1], padded[1:, :-1], padded[:-1, 1:], padded[1:, 1:]])
    corner = around.any(axis=0)
    rim = corner & ~around.all(axis=0)
    free = ~corner
    free_idx = np.flatnonzero(free.ravel())
    fill = np.zeros(free.size, dtype=bool)
    if free_idx.size:
        fp = node_xy.reshape(-1, 2)[free_idx]
        ok = _winding(fp, A, B) > 0
        if ok.any():
            dmin = np.full(fp.shape[0], np.inf)
            for c0 in range(0, fp.shape[0], 512):
                sl = slice(c0, c0 + 512)
                if ok[sl].any():
                    dmin[sl] = _point_segment_distance(fp[sl], A, B).min(axis=1)
            fill[free_idx] = ok & (dmin >= 0.5 * h)
    band_nodes = np.flatnonzero(rim.ravel() | fill)
    # waterline constraints A[k] -> B[k] on deduplicated points
    wl_xy, wl_id = np.unique(np.concatenate([A, B]), axis=0, return_inverse=True)
    wl_id = wl_id.reshape(-1)
    n_wl = wl_xy.shape[0]
    points = np.concatenate([wl_xy, node_xy.reshape(-1, 2)[band_nodes]])
    node_map = np.full((nx + 1) * (ny + 1), -1, dtype=np.int64)
    node_map[band_nodes] = n_wl + np.arange(band_nodes.size)
    cons = list(zip(wl_id[:A.shape[0]].tolist(), wl_id[A.shape[0]:].tolist(), strict=True))
    # the cells' outline: grid edges with an interior cell on one side only
    nid = np.arange((nx + 1) * (ny + 1)).reshape(nx + 1, ny + 1)
    horiz = padded[1:-1, :-1] ^ padded[1:-1, 1:]  # edge (i, j)-(i+1, j): cells (i, j-1), (i, j)
    for i, j in zip(*np.nonzero(horiz), strict=True):
        cons.append((int(node_map[nid[i, j]]), int(node_map[nid[i + 1, j]])))
    vert = padded[:-1, 1:-1] ^ padded[1:, 1:-1]  # edge (i, j)-(i, j+1): cells (i-1, j), (i, j)
    for i, j in zip(*np.nonzero(vert), strict=True):
        cons.append((int(node_map[nid[i, j]]), int(node_map[nid[i, j + 1]])))
    cons_arr = np.array([c for c in cons if c[0] != c[1]], dtype=np.int64).reshape(-1, 2)

    tri_xy = np.empty((0, 3, 2))
    simplices = None
    n_start = points.shape[0]
    for _ in range(40):
        if points.shape[0] > 4 * n_start + 100:
            break
        try:
            simplices = Delaunay(points).simplices
        except (QhullError, ValueError):
            simplices = None
            break
        n = points.shape[0]
        e = np.concatenate([simplices[:, [0, 1]], simplices[:, [1, 2]], simplices[:, [2, 0]]])
        ekey = np.minimum(e[:, 0], e[:, 1]) * n + np.maximum(e[:, 0], e[:, 1])
        ckey = np.minimum(cons_arr[:, 0], cons_arr[:, 1]) * n + np.maximum(cons_arr[:, 0],
                                                                           cons_arr[:, 1])
        missing = ~np.isin(ckey, ekey)
        if not missing.any():
            break
        miss = cons_arr[missing]
        mid = 0.5 * (points[miss[:, 0]] + points[miss[:, 1]])
        new = n + np.arange(miss.shape[0])
        points = np.concatenate([points, mid])
        cons_arr = np.concatenate([cons_arr[~missing], np.stack([miss[:, 0], new], 1),
                                   np.stack([new, miss[:, 1]], 1)])
    else:
        LOG.debug("lid: waterline constraints not all recovered; centroid filter only")
    if simplices is not None and simplices.shape[0]:
        tri_xy = points[simplices]
        c = tri_xy.mean(axis=1)
        ic = np.floor((c[:, 0] - lo_xy[0]) / hx).astype(int)
        jc = np.floor((c[:, 1] - lo_xy[1]) / hy).astype(int)
        in_grid = (ic >= 0) & (ic < nx) & (jc >= 0) & (jc < ny)
        in_cell = np.zeros(c.shape[0], dtype=bool)
        in_cell[in_grid] = cell[ic[in_grid], jc[in_grid]]
        d1, d2 = tri_xy[:, 1] - tri_xy[:, 0], tri_xy[:, 2] - tri_xy[:, 0]
        signed = 0.5 * (d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0])
        edge = np.maximum(np.maximum(np.linalg.norm(d1, axis=1), np.linalg.norm(d2, axis=1)),
                          np.linalg.norm(tri_xy[:, 2] - tri_xy[:, 1], axis=1))
        # drop slivers thinner than 5 % of a panel (e.g. inside a knife-edge stem): they add
        # no area and would put collocation points on the hull
        keep = ~in_cell & (2.0 * np.abs(signed) > SLIVER_LID * h * edge)
        keep[keep] = _winding(c[keep], A, B) > 0
        simplices = simplices[keep]
        ccw = signed[keep] > 0.0
        simplices[ccw] = simplices[ccw][:, ::-1]  # clockwise from above: normal −z
    else:
        simplices = np.empty((0, 3), dtype=np.int64)

    # assemble: band triangles + cell quadrilaterals (clockwise from above)
    qi, qj = np.nonzero(cell)
    quad_nodes = np.stack([nid[qi, qj], nid[qi, qj + 1], nid[qi + 1, qj + 1], nid[qi + 1, qj]], 1)
    all_xy = np.concatenate([points, node_xy.reshape(-1, 2)])
    quads = np.where(node_map[quad_nodes] >= 0, node_map[quad_nodes],
                     quad_nodes + points.shape[0])
    tri4 = np.concatenate([simplices, simplices[:, 2:3]], axis=1)
    f = np.concatenate([tri4, quads]).astype(np.int64)
    if f.shape[0] == 0:
        return None
    used, f_new = np.unique(f, return_inverse=True)
    verts = np.column_stack([all_xy[used], np.full(used.size, z)])
    return Lid(verts, f_new.reshape(f.shape), z, h)


def lid_mesh(
    vertices: np.ndarray,
    faces: np.ndarray,
    z: float | None = None,
    panel_size: float | None = None,
):
    """A lid on the interior waterplane for irregular-frequency removal (a Capytaine ``Mesh``).

    Parameters
    ----------
    vertices, faces : the wetted mesh (earth axes, m), shapes (n, 3) and (m, 3) (or Capytaine's
        (m, 4)).
    z : lid height, m (≤ 0). Default −:data:`LID_DEPTH_FRACTION` × draft (on the surface).
    panel_size : target side of the lid panels, m; default the wetted mesh's panel size
        (:func:`default_panel_size`).

    The lid is :func:`waterplane_lid`: the whole section of the wetted hull at z, fitted to
    the waterline polygon(s), normals down. Returns ``None`` when the plane misses the hull
    (e.g. a fully submerged body).
    """
    lid = waterplane_lid(vertices, faces, z=z, panel_size=panel_size)
    if lid is None or lid.n_faces == 0:
        return None
    return _cpt_mesh(lid.vertices, lid.faces, name="shipstab_lid")


def run_capytaine(
    vertices: np.ndarray,
    faces: np.ndarray,
    omegas: np.ndarray,
    headings_rad: np.ndarray,
    rho: float,
    g: float,
    depth: float,
    rotation_centre: np.ndarray,
    lid: bool = True,
    progress: bool = True,
    infinite_frequency: bool = True,
    n_threads: int | None = None,
    symmetric: bool = False,
    n_jobs: int | None = None,
    precision: str = "float64",
):
    """Solve radiation (6 rigid-body DOF) and diffraction problems with Capytaine.

    Parameters
    ----------
    vertices, faces : wetted mesh, shapes (n, 3) m and (m, 3) int; earth axes at the mean
        position, every face at z ≤ 0, normals into the water.
    omegas : shape (nω,), wave (= encounter, zero speed) frequencies, rad/s, finite and > 0.
    headings_rad : shape (nβ,), wave headings, radians: angle from +x to the direction the waves
        travel (the project's and Capytaine's ``wave_direction``, identical).
    rho, g : water density kg/m³, gravity m/s².
    depth : water depth, m (``math.inf`` for deep water).
    rotation_centre : shape (3,), centre of Roll/Pitch/Yaw (normally G), earth axes, m.
    lid : add a lid (:func:`lid_mesh`, on the free surface) for irregular-frequency removal.
    progress : show Capytaine's progress bar (rich) while solving.
    infinite_frequency : also solve radiation at ω = ∞ for A∞ (zero damping there).
    n_threads : threads per problem for Capytaine (``None``: Capytaine's default; 1 when
        ``n_jobs`` > 1).
    symmetric : the wetted hull is symmetric about the plane y = 0 (an upright ship, see
        :func:`mirror_symmetric`): Capytaine solves it as a ``ReflectionSymmetricMesh`` —
        one half of the hull and of its lid (clipped at y = 0 with ``Mesh.clipped``) and
        their mirror images — so that it evaluates the Green function for half the source
        panels and factorises two half-size blocks instead of the whole matrix (Capytaine 3's
        ``DefaultMatrixEngine`` with block-circulant matrices, capytaine/bem/engines.py):
        Ro-Ro, one thread, float64, 7 problems of one frequency: 3.1 against 4.3 CPU s. The
        y > 0 half of ``faces`` is replaced by the mirror image of the y ≤ 0 half, which is
        the same surface for a symmetric hull (other triangles only where the two sides'
        panels were split along different diagonals: on the Ro-Ro's mesh up to 1.6 % in its
        coefficients, tests/test_bem_speed_accuracy.py). ``rotation_centre`` must lie on
        y = 0.
    n_jobs : processes (joblib's loky; :func:`solve_in_processes`: each takes every n_jobs-th
        frequency, and the problems of one frequency reuse its matrices and their LU
        decomposition for the 6 radiation and the diffraction problems); ``None``:
        :func:`default_bem_jobs`. With n_jobs > 1 each process runs one thread, so the numbers
        do not depend on the machine's thread count (and equal one process's bit for bit); they
        are started first (:func:`start_processes`), while this process builds the body. The Green
        function's tabulation, when Capytaine's cache lacks it, is computed in as many
        processes first (:mod:`.green_tabulation`; the same table); ``shipstab_solve_seconds``
        includes it.
    precision : ``"float64"`` or ``"float32"``: Capytaine's ``Delhommeau(
        floating_point_precision=...)``, the precision of the influence matrices and of their
        LU decomposition. float32 takes ~3/4 of the CPU time (Ro-Ro, 2.4 against 3.1 s per
        frequency, symmetric, one thread) and changed its coefficients by ≤ 1.2e-5 relative
        (A33, A44, B44, B24, |X4| at 1.06 rad/s): far below the discretisation error.

    Returns
    -------
    xarray.Dataset of Capytaine's ``assemble_dataset`` layout (complex values merged):
    ``added_mass``, ``radiation_damping`` (omega, radiating_dof, influenced_dof), omega including
    ``inf`` when ``infinite_frequency``; ``diffraction_force``, ``Froude_Krylov_force``,
    ``excitation_force`` (omega, wave_direction, influenced_dof). The attribute
    ``shipstab_solve_seconds`` holds the wall time, ``shipstab_n_panels`` the hull panel count,
    ``shipstab_n_lid_panels``, ``shipstab_lid_z`` (m), ``shipstab_lid_area`` (m²) and
    ``shipstab_lid_scheme`` (:data:`LID_SCHEME`) describe the lid.
    """
    omegas = np.asarray(omegas, dtype=np.float64)
    if np.any(~np.isfinite(omegas)) or np.any(omegas <= 0.0):
        raise ValueError("omegas must be finite and positive (ω = ∞ is added separately)")
    rad_omegas = list(omegas) + ([np.inf] if infinite_frequency else [])
    jobs = default_bem_jobs(len(rad_omegas)) if n_jobs is None else max(1, int(n_jobs))
    threads = 1 if n_threads is None else int(n_threads)  # per process, when jobs > 1
    # the processes start (and import Capytaine, ~3 s) while this one builds the body; no
    # more than the frequencies can occupy (:func:`frequency_chunks`)
    warming = start_processes(min(jobs, len(rad_omegas)), threads) if jobs > 1 else None
    import capytaine as cpt

    # Capytaine warns of the mesh resolution at the highest frequencies on every run (expected:
    # panels are sized for the wave-frequency band); keep it off the output, also in workers.
    logging.getLogger("capytaine").setLevel(logging.ERROR)
    headings_rad = np.atleast_1d(np.asarray(headings_rad, dtype=np.float64))
    rc = np.asarray(rotation_centre, dtype=np.float64)
    mesh = _cpt_mesh(vertices, faces, name="shipstab_wetted_hull")
    lid_m = lid_mesh(np.asarray(vertices, dtype=np.float64),
                     np.asarray(faces, dtype=np.int64)) if lid else None
    if symmetric:
        if abs(float(rc[1])) > 1e-9:
            raise ValueError("a symmetric solve needs the rotation centre on y = 0")
        from capytaine.meshes.symmetric_meshes import ReflectionSymmetricMesh

        def mirrored(m):  # one half (Capytaine's clip keeps y ≤ 0) and its mirror image
            half = m.clipped(origin=np.zeros(3), normal=np.array([0.0, 1.0, 0.0]),
                             name=f"{m.name}_half")
            return ReflectionSymmetricMesh(half=half, plane="xOz", name=m.name)

        mesh = mirrored(mesh)
        lid_m = mirrored(lid_m) if lid_m is not None else None
    body = cpt.FloatingBody(mesh=mesh, lid_mesh=lid_m, dofs=cpt.rigid_body_dofs(rotation_center=rc),
                            name="hull")
    depth_c = np.inf if not math.isfinite(depth) else float(depth)
    problems = []
    for w in rad_omegas:
        for dof in DOFS:
            problems.append(cpt.RadiationProblem(body=body, omega=float(w), radiating_dof=dof,
                                                 rho=rho, g=g, water_depth=depth_c))
    for w in omegas:
        for beta in headings_rad:
            problems.append(cpt.DiffractionProblem(body=body, omega=float(w),
                                                   wave_direction=float(beta), rho=rho, g=g,
                                                   water_depth=depth_c))
    t0 = time.perf_counter()
    # the Green function's tabulation (once per machine) in ``jobs`` processes, not one
    solver = cpt.BEMSolver(green_function=green_function(precision, jobs))
    if jobs > 1:
        list(warming)  # the processes are up
        results = solve_in_processes(solver, problems, jobs, threads, progress)
    else:
        kwargs = {} if n_threads is None else {"n_threads": n_threads}
        results = solver.solve_all(problems, progress_bar=progress, n_jobs=1, **kwargs)
    elapsed = time.perf_counter() - t0
    ds = cpt.assemble_dataset(results, hydrostatics=False)
    ds = ds.sel(radiating_dof=list(DOFS), influenced_dof=list(DOFS))
    ds.attrs["shipstab_solve_seconds"] = float(elapsed)
    ds.attrs["shipstab_n_panels"] = int(mesh.nb_faces)
    ds.attrs["shipstab_n_lid_panels"] = 0 if lid_m is None else int(lid_m.nb_faces)
    ds.attrs["shipstab_lid_z"] = (float(lid_m.vertices[:, 2].mean()) if lid_m is not None
                                  else float("nan"))
    ds.attrs["shipstab_lid_area"] = 0.0 if lid_m is None else float(lid_m.faces_areas.sum())
    ds.attrs["shipstab_lid_scheme"] = LID_SCHEME if lid_m is not None else ""
    ds.attrs["shipstab_n_problems"] = len(problems)
    ds.attrs["shipstab_symmetric"] = int(bool(symmetric))
    ds.attrs["shipstab_precision"] = str(precision)
    ds.attrs["shipstab_n_jobs"] = int(jobs)
    return ds


def frequency_chunks(problems: list, jobs: int) -> list[list[int]]:
    """The positions of ``problems`` split into at most ``jobs`` lists for
    :func:`solve_in_processes`: the finite frequencies in increasing order dealt out in turn,
    then ω = ∞ (the cheapest: no wave part) to the shortest list — each list holds every
    problem of its frequencies (a process builds each frequency's matrices once) and about the
    same number of frequencies (their costs are about equal; the split is fixed, so a slower
    core holds the solve up, as it would hold up its own last frequency). Empty lists are
    dropped; within a frequency the problems keep their order."""
    by_omega: dict[float, list[int]] = {}
    for i, pb in enumerate(problems):
        by_omega.setdefault(float(pb.omega), []).append(i)
    chunks: list[list[int]] = [[] for _ in range(max(1, int(jobs)))]
    finite = sorted(w for w in by_omega if math.isfinite(w))
    for n, w in enumerate(finite):
        chunks[n % len(chunks)].extend(by_omega[w])
    for w in (w for w in by_omega if not math.isfinite(w)):
        min(chunks, key=len).extend(by_omega[w])
    return [c for c in chunks if c]


def _solve_chunk(solver, problems: list) -> list:
    """Solve ``problems`` in this (worker) process with Capytaine's sequential ``solve_all``
    (its warnings of the mesh resolution kept off the output as in :func:`run_capytaine`);
    the results in the order of ``problems`` (``solve_all`` returns them grouped, each holding
    its problem object)."""
    logging.getLogger("capytaine").setLevel(logging.ERROR)
    results = solver.solve_all(problems, n_jobs=1, progress_bar=False)
    at = {id(r.problem): r for r in results}
    return [at[id(pb)] for pb in problems]


def _import_capytaine() -> None:
    import capytaine  # noqa: F401


def start_processes(jobs: int, n_threads: int = 1):
    """Start the ``jobs`` loky processes of :func:`solve_in_processes` (``n_threads`` threads
    each) and import Capytaine in each, without waiting: returns the generator of those tasks
    (iterate it to wait). The solve then finds them running (joblib's reusable executor, the
    same settings): a Ro-Ro's first solve no longer waits ~3 s for them after building its
    body."""
    import joblib

    with _process_pool(n_threads):
        return joblib.Parallel(n_jobs=jobs, return_as="generator")(
            joblib.delayed(_import_capytaine)() for _ in range(jobs))


def stop_processes() -> None:
    """Shut down the processes of :func:`start_processes` and :func:`solve_in_processes`
    (joblib's reusable loky executor), if this process has them, and wait for them to exit.

    Left running they would idle up to loky's timeout (300 s). A sweep's worker calls this
    after preparing a loading condition: loky retires a worker that has grown by more than
    ~300 MB between tasks (its leak guard; a first BEM solve with numba's first compile does),
    and such a worker does not tell the executors it started itself that it is leaving, so it
    waited on exit for its idle BEM processes' timeout while holding the other workers up
    (measured: a first `make demo` idle for 3.5 of its 7.5 minutes)."""
    from joblib.externals.loky import reusable_executor

    executor = getattr(reusable_executor, "_executor", None)
    if executor is not None:
        executor.shutdown(wait=True)


def _process_pool(n_threads: int):
    """joblib's configuration of the BEM processes: loky, ``n_threads`` threads each. One
    place for :func:`start_processes` and :func:`solve_in_processes`: the solve reuses the
    started processes only when the two agree."""
    import joblib

    return joblib.parallel_config(backend="loky", inner_max_num_threads=n_threads)


def solve_in_processes(solver, problems: list, jobs: int, n_threads: int = 1,
                       progress: bool = False) -> list:
    """Capytaine's ``solver.solve_all(problems)`` in ``jobs`` loky processes of ``n_threads``
    threads each, one :func:`frequency_chunks` list per process; the results in the order of
    ``problems``.

    Capytaine's own ``solve_all(n_jobs=...)`` sends each frequency to a process as a task of
    its own; the body arrives with every task anew, and the first matrix build of a
    ``ReflectionSymmetricMesh`` body merges its halves into a plain mesh (Capytaine's
    ``merged``, cached on the mesh object only): with the lid, 0.6 s of Python mesh cleaning
    per frequency on the Ro-Ro, a fifth of its solve. One task per process merges once. Each
    frequency is solved as there (its own matrices, one LU decomposition for its radiation and
    diffraction problems, one thread): the same results bit for bit
    (tests/test_bem_speed_accuracy.py). ``progress``: a bar over the processes' lists (it
    moves when a process has solved all of its frequencies)."""
    import joblib

    chunks = frequency_chunks(problems, jobs)
    with _process_pool(n_threads):
        parts = joblib.Parallel(n_jobs=len(chunks), return_as="generator")(
            joblib.delayed(_solve_chunk)(solver, [problems[i] for i in chunk])
            for chunk in chunks)
        if progress:
            from rich.progress import track

            parts = track(parts, total=len(chunks),
                          description=f"Solving BEM problems with {len(chunks)} processes:")
        out: list = [None] * len(problems)
        for chunk, part in zip(chunks, parts, strict=True):
            for i, r in zip(chunk, part, strict=True):
                out[i] = r
    return out


def default_bem_jobs(n_groups: int | None = None) -> int:
    """Processes for a Capytaine solve: the cores this process may use (``os.sched_getaffinity``,
    else ``os.cpu_count()``), at most ``n_groups`` (the frequencies: one process per frequency
    at most), at least 1. ``SHIPSTAB_BEM_JOBS`` overrides it (e.g. 1 on a machine shared with
    a sweep's other workers)."""
    import os

    env = os.environ.get("SHIPSTAB_BEM_JOBS", "").strip()
    if env:
        return max(1, int(env))
    try:
        cores = len(os.sched_getaffinity(0))
    except (AttributeError, OSError):
        cores = os.cpu_count() or 1
    return max(1, min(cores, n_groups if n_groups else cores))


def mirror_symmetric(mesh: TriMesh, tol: float = 1e-9) -> bool:
    """True when the vertices of a closed hull mesh (body axes, m) are their own mirror image
    in the plane y = 0, to ``tol`` × the mesh's size: the hull surface is then symmetric (the
    panels need not be: a quadrilateral may be split along either diagonal on the two sides),
    and an upright pose of it can be solved as a symmetric body (:func:`run_capytaine`).

    First without scipy (its spatial package is a twentieth of a ``shipstab simulate``
    start-up): the vertices and their mirror images sorted alike pair off within the
    tolerance — then each image has a vertex that near, and the answer is True. Otherwise (a
    near-tie in the sort, a hull that is not symmetric) the nearest-neighbour distance of each
    image decides (``cKDTree``), as it always did."""
    v = np.asarray(mesh.vertices, dtype=np.float64)
    if v.size == 0:
        return False
    scale = max(1.0, float(np.ptp(v, axis=0).max()))
    m = v * np.array([1.0, -1.0, 1.0])
    a = v[np.lexsort((v[:, 1], v[:, 2], v[:, 0]))]
    b = m[np.lexsort((m[:, 1], m[:, 2], m[:, 0]))]
    if float(np.sqrt(((a - b) ** 2).sum(axis=1)).max()) <= tol * scale:
        return True
    from scipy.spatial import cKDTree

    dist, _ = cKDTree(v).query(m)
    return bool(dist.max() <= tol * scale)
