"""Geometric queries on closed meshes by casting rays along +y.

``y_extent`` gives, for lines parallel to the y axis at given (x, z), the lowest and highest y
at which they meet a mesh: for a hull, the starboard and port half-breadths there.
``points_inside`` counts crossings of a ray from each point toward +y (even-odd rule).
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np

from .. import _jitcache  # noqa: F401  (numba's cache: stamped by every kernel source)
from .mesh import TriMesh

# Query points are nudged by these irrational fractions of a millimetre before ray casting so
# that a ray never runs exactly through a mesh edge or vertex lying on a regular grid.
_NUDGE_X = 1.0e-7 * math.sqrt(2.0)
_NUDGE_Z = 1.0e-7 * math.sqrt(3.0)


@nb.njit(cache=True, error_model="numpy")
def _ray_hits(tri: np.ndarray, x: float, z: float, ys: np.ndarray) -> int:
    """y of each crossing of the line (x, ·, z) with the triangles ``tri`` (n, 3, 3)."""
    n = 0
    for f in range(tri.shape[0]):
        x0 = tri[f, 0, 0]
        z0 = tri[f, 0, 2]
        x1 = tri[f, 1, 0]
        z1 = tri[f, 1, 2]
        x2 = tri[f, 2, 0]
        z2 = tri[f, 2, 2]
        if x < min(x0, x1, x2) or x > max(x0, x1, x2) or z < min(z0, z1, z2) or z > max(z0, z1, z2):
            continue
        det = (x1 - x0) * (z2 - z0) - (x2 - x0) * (z1 - z0)
        if det == 0.0:
            continue
        a = ((x - x0) * (z2 - z0) - (x2 - x0) * (z - z0)) / det
        b = ((x1 - x0) * (z - z0) - (x - x0) * (z1 - z0)) / det
        if a < 0.0 or b < 0.0 or a + b > 1.0:
            continue
        ys[n] = tri[f, 0, 1] + a * (tri[f, 1, 1] - tri[f, 0, 1]) + b * (tri[f, 2, 1] - tri[f, 0, 1])
        n += 1
    return n


@nb.njit(cache=True, error_model="numpy")
def _y_extent(tri: np.ndarray, xz: np.ndarray, out: np.ndarray) -> None:
    ys = np.empty(tri.shape[0])
    for k in range(xz.shape[0]):
        n = _ray_hits(tri, xz[k, 0], xz[k, 1], ys)
        if n == 0:
            out[k, 0] = np.nan
            out[k, 1] = np.nan
        else:
            out[k, 0] = ys[:n].min()
            out[k, 1] = ys[:n].max()


@nb.njit(cache=True, error_model="numpy")
def _inside(tri: np.ndarray, pts: np.ndarray, out: np.ndarray) -> None:
    ys = np.empty(tri.shape[0])
    for k in range(pts.shape[0]):
        n = _ray_hits(tri, pts[k, 0], pts[k, 2], ys)
        c = 0
        for i in range(n):
            if ys[i] > pts[k, 1]:
                c += 1
        out[k] = c % 2 == 1


def y_extent(mesh: TriMesh, x: np.ndarray, z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Lowest and highest y where lines parallel to y at (x, z) meet the mesh (m).

    ``x`` and ``z`` broadcast together; NaN where a line misses the mesh.
    """
    xb, zb = np.broadcast_arrays(np.asarray(x, float), np.asarray(z, float))
    xz = np.stack([xb.ravel() + _NUDGE_X, zb.ravel() + _NUDGE_Z], axis=1)
    out = np.empty((xz.shape[0], 2))
    _y_extent(np.ascontiguousarray(mesh.vertices[mesh.faces]), xz, out)
    return out[:, 0].reshape(xb.shape), out[:, 1].reshape(xb.shape)


def points_inside(mesh: TriMesh, points: np.ndarray) -> np.ndarray:
    """Boolean array, shape (n,), True for points (shape (n, 3), m) inside the closed mesh."""
    pts = np.array(points, dtype=float).reshape(-1, 3)
    pts[:, 0] += _NUDGE_X
    pts[:, 2] += _NUDGE_Z
    out = np.empty(pts.shape[0], dtype=np.bool_)
    _inside(np.ascontiguousarray(mesh.vertices[mesh.faces]), pts, out)
    return out
