"""The clip-and-integrate kernel: the part of a closed mesh below a surface.

Every triangle of a closed, outward-oriented mesh is clipped against a surface given by its
signed vertical distance ζ at each vertex (ζ = z − η(x, y): negative below the surface). The
clipped polygon (0, 3 or 4 vertices) is fanned into triangles and integrated with the
three-edge-midpoint rule, exact for polynomials of degree 2 over a flat triangle.

For a flat, earth-horizontal surface at z = 0 (ζ = z in earth axes) the divergence theorem turns
volume integrals into integrals over the wetted surface S_w alone, because every integrand below
vanishes on the waterplane cap (z = 0)::

    V        =  ∫ z n_z dS                 (F = (0, 0, z))
    V x_B    =  ∫ x z n_z dS               (F = (0, 0, x z))
    V y_B    =  ∫ y z n_z dS
    V z_B    =  ∫ ½ z² n_z dS              (F = (0, 0, z²/2))
    A_wp     = −∫ n_z dS                   (closed surface: ∮ n dS = 0)
    A_wp x_F = −∫ x n_z dS,  A_wp y_F = −∫ y n_z dS
    I_yy     = −∫ x² n_z dS,  I_xx = −∫ y² n_z dS,  I_xy = −∫ x y n_z dS   (about the origin)

All integrands are polynomials of degree ≤ 2 in position, so the results are exact to
round-off for any plane position, including a plane through a row of vertices (a vertex with
ζ = 0 belongs to the wetted polygon; an edge is cut only where ζ changes sign strictly).

Kernels take and return plain float64 arrays (design §2); they are compiled with
``cache=True``.
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np

from .. import _jitcache  # noqa: F401  (numba's cache: stamped by every kernel source)

# Indices of the output vector of :func:`clip_integrate`.
VOL, MX, MY, MZ, AWP, SX, SY, IXX, IYY, IXY, AREA = range(11)
N_OUT = 11


@nb.njit(cache=True, inline="always", error_model="numpy")
def clip_triangle(p: np.ndarray, zeta: np.ndarray, out: np.ndarray) -> int:
    """Clip one triangle to its part with ζ ≤ 0.

    Parameters
    ----------
    p : shape (3, 3), the triangle's vertices (rows), m.
    zeta : shape (3,), ζ at those vertices, m (negative below the surface).
    out : shape (4, 3), receives the polygon's vertices in the triangle's order.

    Returns the number of polygon vertices (0, 3 or 4; 1 or 2 for degenerate touching, which
    carry no area).
    """
    n = 0
    for i in range(3):
        j = (i + 1) % 3
        zi = zeta[i]
        zj = zeta[j]
        if zi <= 0.0:
            out[n, 0] = p[i, 0]
            out[n, 1] = p[i, 1]
            out[n, 2] = p[i, 2]
            n += 1
        if (zi < 0.0 and zj > 0.0) or (zi > 0.0 and zj < 0.0):
            s = zi / (zi - zj)
            out[n, 0] = p[i, 0] + s * (p[j, 0] - p[i, 0])
            out[n, 1] = p[i, 1] + s * (p[j, 1] - p[i, 1])
            out[n, 2] = p[i, 2] + s * (p[j, 2] - p[i, 2])
            n += 1
    return n


@nb.njit(cache=True, inline="always", error_model="numpy")
def _accumulate(ax, ay, az, bx, by, bz, cx, cy, cz, acc: np.ndarray) -> None:
    """Add one flat triangle's contribution to the hydrostatic integrals (earth axes, plane z=0).

    Scalars in, so that no array views are made per triangle (they dominate otherwise).
    """
    ux, uy, uz = bx - ax, by - ay, bz - az
    vx, vy, vz = cx - ax, cy - ay, cz - az
    nx = 0.5 * (uy * vz - uz * vy)
    ny = 0.5 * (uz * vx - ux * vz)
    nz = 0.5 * (ux * vy - uy * vx)  # n_z dS of the whole triangle
    area = math.sqrt(nx * nx + ny * ny + nz * nz)
    # edge midpoints (three-point rule, exact for degree 2)
    x0, y0, z0 = 0.5 * (ax + bx), 0.5 * (ay + by), 0.5 * (az + bz)
    x1, y1, z1 = 0.5 * (bx + cx), 0.5 * (by + cy), 0.5 * (bz + cz)
    x2, y2, z2 = 0.5 * (cx + ax), 0.5 * (cy + ay), 0.5 * (cz + az)
    w = nz / 3.0
    acc[VOL] += w * (z0 + z1 + z2)
    acc[MX] += w * (x0 * z0 + x1 * z1 + x2 * z2)
    acc[MY] += w * (y0 * z0 + y1 * z1 + y2 * z2)
    acc[MZ] += w * 0.5 * (z0 * z0 + z1 * z1 + z2 * z2)
    acc[AWP] -= nz
    acc[SX] -= w * (x0 + x1 + x2)
    acc[SY] -= w * (y0 + y1 + y2)
    acc[IYY] -= w * (x0 * x0 + x1 * x1 + x2 * x2)
    acc[IXX] -= w * (y0 * y0 + y1 * y1 + y2 * y2)
    acc[IXY] -= w * (x0 * y0 + x1 * y1 + x2 * y2)
    acc[AREA] += area


@nb.njit(cache=True, error_model="numpy")
def clip_integrate(verts: np.ndarray, faces: np.ndarray, out: np.ndarray) -> None:
    """Hydrostatic integrals of the part of a closed mesh below the earth plane z = 0.

    Parameters
    ----------
    verts : shape (n_vertices, 3), vertex positions in earth axes (z up, plane at z = 0), m.
    faces : shape (n_faces, 3), int64, outward counter-clockwise triangles.
    out : shape (N_OUT,), overwritten with [V, V·x_B, V·y_B, V·z_B, A_wp, A_wp·x_F, A_wp·y_F,
        I_xx, I_yy, I_xy, S_wet] in earth axes about the earth origin (m³, m⁴, m², m³, m⁴, m²).
    """
    for k in range(N_OUT):
        out[k] = 0.0
    p = np.empty((3, 3))
    zeta = np.empty(3)
    poly = np.empty((4, 3))
    for f in range(faces.shape[0]):
        i0, i1, i2 = faces[f, 0], faces[f, 1], faces[f, 2]
        z0, z1, z2 = verts[i0, 2], verts[i1, 2], verts[i2, 2]
        if z0 > 0.0 and z1 > 0.0 and z2 > 0.0:
            continue
        if z0 <= 0.0 and z1 <= 0.0 and z2 <= 0.0:
            _accumulate(verts[i0, 0], verts[i0, 1], z0, verts[i1, 0], verts[i1, 1], z1,
                        verts[i2, 0], verts[i2, 1], z2, out)
            continue
        for d in range(3):
            p[0, d] = verts[i0, d]
            p[1, d] = verts[i1, d]
            p[2, d] = verts[i2, d]
        zeta[0], zeta[1], zeta[2] = z0, z1, z2
        n = clip_triangle(p, zeta, poly)
        for t in range(1, n - 1):
            _accumulate(poly[0, 0], poly[0, 1], poly[0, 2], poly[t, 0], poly[t, 1], poly[t, 2],
                        poly[t + 1, 0], poly[t + 1, 1], poly[t + 1, 2], out)


@nb.njit(cache=True, error_model="numpy")
def pose_vertices(
    verts_body: np.ndarray,
    origin_body: np.ndarray,
    z_origin: float,
    phi: float,
    theta: float,
    out: np.ndarray,
) -> None:
    """Place body vertices in earth axes for heel φ and trim θ (radians).

    x_earth = R_y(θ) R_x(φ) (x_body − origin_body) + (0, 0, z_origin). Positive φ turns port up
    (starboard down); positive θ turns the bow down (y points to port). The earth plane z = 0
    is the calm water surface.

    verts_body : shape (n, 3); origin_body : shape (3,); out : shape (n, 3).
    """
    cf = math.cos(phi)
    sf = math.sin(phi)
    ct = math.cos(theta)
    st = math.sin(theta)
    for i in range(verts_body.shape[0]):
        x = verts_body[i, 0] - origin_body[0]
        y = verts_body[i, 1] - origin_body[1]
        z = verts_body[i, 2] - origin_body[2]
        # R_x(φ): heel about x
        y1 = cf * y - sf * z
        z1 = sf * y + cf * z
        # R_y(θ): trim about y
        out[i, 0] = ct * x + st * z1
        out[i, 1] = y1
        out[i, 2] = -st * x + ct * z1 + z_origin


def rotation(phi: float, theta: float) -> np.ndarray:
    """The 3×3 matrix R_y(θ) R_x(φ) of :func:`pose_vertices` (radians)."""
    cf, sf, ct, st = math.cos(phi), math.sin(phi), math.cos(theta), math.sin(theta)
    rx = np.array([[1.0, 0.0, 0.0], [0.0, cf, -sf], [0.0, sf, cf]])
    ry = np.array([[ct, 0.0, st], [0.0, 1.0, 0.0], [-st, 0.0, ct]])
    return ry @ rx
