"""Free-floating equilibrium, metacentric heights and GZ curves, intact and damaged.

A *pose* places the body in earth axes (z up, calm water at z = 0) by rotating it about its
centre of gravity G: ``x_e = R_y(θ) R_x(φ) (x_b − G) + (0, 0, z_G)`` (see
:func:`~shipstab_cli.hydrostatics.kernel.pose_vertices`). Heel φ > 0 is starboard down, trim
θ > 0 bow down. In a pose G sits at (0, 0, z_G) in earth axes, so equilibrium means: displaced
volume = Δ/ρ and the centre of buoyancy B straight below or above G (x_B = y_B = 0 in earth axes).

The righting lever is GZ = y_G − y_B = −y_B (earth axes), positive when the moment restores
the ship toward upright, at constant displacement with free trim.

Damage (lost-buoyancy method): a compartment open to the sea floods to the outside waterline,
whatever the attitude; its permeable volume below that waterline, μ·V_c, is removed from the
buoyant volume and μ times its waterplane from the waterplane. The ship's weight and G stay those
of the intact ship. GM_damaged = KB' + I'_T/V − KG, with B' the centroid of the remaining
buoyant volume and I'_T the remaining waterplane's second moment about its own centroidal
axis, V the intact displaced volume (e.g. Biran & López-Pulido, *Ship Hydrostatics and
Stability*, 2nd ed., ch. 11).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..geometry.mesh import TriMesh
from .kernel import (
    AREA,
    AWP,
    IXX,
    IYY,
    MX,
    MY,
    MZ,
    N_OUT,
    SX,
    SY,
    VOL,
    clip_integrate,
    pose_vertices,
    rotation,
)


class HydrostaticsError(RuntimeError):
    """No equilibrium: the ship sinks, or the solver cannot find a floating position."""


@dataclass(frozen=True)
class FloodedSpace:
    """A compartment open to the sea: its closed mesh (body axes) and permeability (0–1]."""

    name: str
    mesh: TriMesh
    permeability: float


@dataclass
class Integrals:
    """Hydrostatic integrals of a pose, earth axes, origin at (0, 0, 0) below G."""

    volume: float  # m³
    centroid: np.ndarray  # (3,), m
    awp: float  # m²
    centre_of_flotation: np.ndarray  # (2,), m
    i_t: float  # m⁴, waterplane about its centroidal longitudinal axis (roll)
    i_l: float  # m⁴, waterplane about its centroidal transverse axis (pitch)
    wetted_area: float  # m²
    flooded_volume: float  # m³ of floodwater (μ applied) in the open compartments


@dataclass
class Pose:
    """Earth height of G, heel and trim (radians)."""

    z_g: float
    phi: float
    theta: float


@dataclass
class Hull:
    """The hydrostatic model of a ship: hull mesh, flooded spaces, water.

    Parameters
    ----------
    mesh : closed outward hull mesh, body axes, m.
    rho : water density, kg/m³.
    flooded : compartments open to the sea (empty for the intact ship).
    """

    mesh: TriMesh
    rho: float = 1025.0
    flooded: list[FloodedSpace] = field(default_factory=list)

    def __post_init__(self) -> None:
        self._buf = np.empty_like(self.mesh.vertices)
        self._out = np.empty(N_OUT)
        self._cbuf = [np.empty_like(c.mesh.vertices) for c in self.flooded]

    def with_flooding(self, flooded: list[FloodedSpace]) -> Hull:
        """The same hull with these compartments open to the sea."""
        return Hull(self.mesh, self.rho, list(flooded))

    # -- integrals -------------------------------------------------------------------------
    def _raw(self, verts: np.ndarray, buf: np.ndarray, faces: np.ndarray, g: np.ndarray,
             pose: Pose) -> np.ndarray:
        pose_vertices(verts, g, pose.z_g, pose.phi, pose.theta, buf)
        clip_integrate(buf, faces, self._out)
        return self._out.copy()

    def integrals(self, g: np.ndarray, pose: Pose) -> Integrals:
        """Integrals of the buoyant volume for G at body point ``g`` (shape (3,), m) in ``pose``.

        With flooded spaces, μ × each space's integrals are subtracted (lost buoyancy).
        """
        g = np.asarray(g, dtype=np.float64)
        tot = self._raw(self.mesh.vertices, self._buf, self.mesh.faces, g, pose)
        flooded = 0.0
        for space, buf in zip(self.flooded, self._cbuf, strict=True):
            c = self._raw(space.mesh.vertices, buf, space.mesh.faces, g, pose)
            flooded += space.permeability * c[VOL]
            wet = tot[AREA]
            tot -= space.permeability * c
            tot[AREA] = wet  # the hull's wetted area is not reduced by inner spaces
        vol = tot[VOL]
        centroid = np.zeros(3) if vol <= 0.0 else np.array([tot[MX], tot[MY], tot[MZ]]) / vol
        awp = tot[AWP]
        if awp > 0.0:
            xf, yf = tot[SX] / awp, tot[SY] / awp
            i_t = tot[IXX] - awp * yf * yf
            i_l = tot[IYY] - awp * xf * xf
        else:
            xf = yf = i_t = i_l = 0.0
        return Integrals(vol, centroid, awp, np.array([xf, yf]), i_t, i_l, tot[AREA], flooded)

    # -- equilibrium -----------------------------------------------------------------------
    def equilibrium(
        self,
        volume: float,
        g: np.ndarray,
        heel: float | None = None,
        trim: float | None = None,
        start: Pose | None = None,
        vol_tol: float = 1e-12,
        lever_tol: float = 1e-9,
        max_iter: int = 60,
    ) -> Pose:
        """Pose in which the buoyant volume is ``volume`` (m³) with B below G.

        ``heel`` / ``trim`` (radians) fix that angle instead of solving for its moment balance
        (free trim GZ: heel fixed). Newton's method on (z_G, φ, θ) with a finite-difference
        Jacobian and step halving; residuals are volume error (relative) and the earth-axis
        lever x_B, y_B (m).
        """
        g = np.asarray(g, dtype=np.float64)
        free = [True, heel is None, trim is None]
        pose = start or Pose(g[2] - self.draft_for_volume(volume, g), 0.0, 0.0)
        x = np.array([pose.z_g, heel if heel is not None else pose.phi,
                      trim if trim is not None else pose.theta])
        length = float(np.ptp(self.mesh.vertices[:, 0]))

        def residual(xv: np.ndarray) -> np.ndarray:
            it = self.integrals(g, Pose(*xv))
            return np.array([(it.volume - volume) / volume, it.centroid[1] * it.volume / volume,
                             it.centroid[0] * it.volume / volume])

        idx = [i for i in range(3) if free[i]]
        # Residual rows: relative volume error ↔ z_G, lever y_B ↔ φ, lever x_B ↔ θ.
        tols = np.array([vol_tol, lever_tol, lever_tol])[idx]
        r = residual(x)
        for _ in range(max_iter):
            rr = r[idx]
            if np.all(np.abs(rr) < tols):
                return Pose(*x)
            jac = np.empty((len(idx), len(idx)))
            for col, j in enumerate(idx):
                h = 1e-6 if j == 0 else 1e-7
                xp = x.copy()
                xp[j] += h
                jac[:, col] = (residual(xp)[idx] - rr) / h
            try:
                step = np.linalg.solve(jac, -rr)
            except np.linalg.LinAlgError:
                raise HydrostaticsError("singular hydrostatic stiffness: no equilibrium") from None
            # Limit the first steps: draft by 5 % of the length, angles by 0.2 / 0.05 rad.
            lim = np.array([max(length * 0.05, 0.5), 0.2, 0.05])[idx]
            step *= min(1.0, float(np.min(lim / np.maximum(np.abs(step), 1e-300))))
            norm0 = np.linalg.norm(rr / tols)
            for _half in range(30):
                xn = x.copy()
                xn[idx] += step
                rn = residual(xn)
                if np.linalg.norm(rn[idx] / tols) < norm0:
                    break
                step *= 0.5
            x, r = xn, rn
        if np.all(np.abs(r[idx]) < 1e3 * tols):  # converged to within round-off noise
            return Pose(*x)
        raise HydrostaticsError(
            f"no equilibrium found (volume residual {r[0]:.2e}, lever residuals "
            f"{r[1]:.2e}, {r[2]:.2e} m)"
        )

    def draft_for_volume(self, volume: float, g: np.ndarray) -> float:
        """Even-keel upright draft (m above the baseline z = 0) with buoyant volume ``volume``.

        Raises :class:`HydrostaticsError` when the hull cannot float that volume.
        """
        g = np.asarray(g, dtype=np.float64)
        zmin = float(self.mesh.vertices[:, 2].min())
        zmax = float(self.mesh.vertices[:, 2].max())

        def vol_at(t: float) -> float:
            return self.integrals(g, Pose(g[2] - t, 0.0, 0.0)).volume

        vmax = vol_at(zmax)
        if volume >= vmax:
            raise HydrostaticsError(
                f"the hull cannot float {volume:.1f} m³: its whole volume is {vmax:.1f} m³"
            )
        lo, hi = zmin, zmax
        t = 0.5 * (lo + hi)
        for _ in range(200):  # bisection with secant acceleration (volume is monotone in t)
            t = 0.5 * (lo + hi)
            it = self.integrals(g, Pose(g[2] - t, 0.0, 0.0))
            if it.volume > volume:
                hi = t
            else:
                lo = t
            if it.awp > 0:
                tn = t + (volume - it.volume) / it.awp
                if lo < tn < hi:
                    it2 = self.integrals(g, Pose(g[2] - tn, 0.0, 0.0)).volume
                    if it2 > volume:
                        hi = tn
                    else:
                        lo = tn
            if hi - lo < 1e-12 * max(1.0, zmax - zmin):
                break
        return 0.5 * (lo + hi)


@dataclass
class Condition:
    """A floating condition and its stability figures (SI, angles in degrees, masses in t)."""

    displacement_t: float
    draft_m: float  # mean draft: height of the waterplane above the baseline at mid-length
    trim_deg: float  # bow down positive
    heel_deg: float  # starboard down positive
    kb_m: float
    bm_m: float
    kmt_m: float
    gm_m: float
    gml_m: float
    floodwater_t: float
    awp_m2: float
    wetted_area_m2: float
    lcb_m: float
    pose: Pose


def condition(hull: Hull, volume: float, g: np.ndarray, pose: Pose) -> Condition:
    """Stability figures of ``hull`` with G at body point ``g`` in equilibrium ``pose``.

    KB is the body-axis height of B above the baseline; BM = I_T/V with V the buoyant volume
    that carries the ship (``volume``); GM = z_B − z_G (earth) + BM, KMT = KG + GM.
    """
    g = np.asarray(g, dtype=np.float64)
    it = hull.integrals(g, pose)
    rot = rotation(pose.phi, pose.theta)
    b_body = rot.T @ (it.centroid - np.array([0.0, 0.0, pose.z_g])) + g
    bm = it.i_t / volume
    bml = it.i_l / volume
    dz = it.centroid[2] - pose.z_g  # z_B − z_G in earth axes
    gm = dz + bm
    gml = dz + bml
    # Mean draft: waterplane height above the baseline at mid-length on the centreline.
    xs = hull.mesh.vertices[:, 0]
    xm = 0.5 * (xs.min() + xs.max())
    draft = _waterplane_height(np.array([xm, 0.0, 0.0]), g, pose)
    return Condition(
        displacement_t=hull.rho * volume / 1000.0,
        draft_m=draft,
        trim_deg=math.degrees(pose.theta),
        heel_deg=math.degrees(pose.phi),
        kb_m=float(b_body[2]),
        bm_m=bm,
        kmt_m=float(g[2] + gm),
        gm_m=gm,
        gml_m=gml,
        floodwater_t=hull.rho * it.flooded_volume / 1000.0,
        awp_m2=it.awp,
        wetted_area_m2=it.wetted_area,
        lcb_m=float(b_body[0]),
        pose=pose,
    )


def _waterplane_height(p_body: np.ndarray, g: np.ndarray, pose: Pose) -> float:
    """Height above the body point ``p_body`` (along body z) at which the body's vertical line
    through it meets the calm water plane, plus p_body's own z: a local draft (m)."""
    rot = rotation(pose.phi, pose.theta)
    p_e = rot @ (p_body - g) + np.array([0.0, 0.0, pose.z_g])
    ez = rot @ np.array([0.0, 0.0, 1.0])
    if abs(ez[2]) < 1e-12:
        return float("nan")
    return float(p_body[2] - p_e[2] / ez[2])


@dataclass
class GZPoint:
    heel_deg: float
    gz_m: float
    trim_deg: float


def gz_curve(
    hull: Hull, volume: float, g: np.ndarray, heels_deg, start: Pose | None = None
) -> list[GZPoint]:
    """GZ at constant displacement with free trim for each heel (degrees), in the given order.

    Continuation: each angle's Newton solve starts from the previous solution.
    """
    g = np.asarray(g, dtype=np.float64)
    out: list[GZPoint] = []
    pose = start
    order = np.argsort(np.abs(np.asarray(heels_deg, dtype=float)), kind="stable")
    results: dict[int, GZPoint] = {}
    prev_sign = None
    for i in order:
        h = float(heels_deg[i])
        phi = math.radians(h)
        sign = math.copysign(1.0, h) if h != 0 else prev_sign
        if pose is not None and prev_sign is not None and sign != prev_sign:
            pose = start
        prev_sign = sign
        guess = Pose(pose.z_g, phi, pose.theta) if pose is not None else None
        pose = hull.equilibrium(volume, g, heel=phi, start=guess)
        it = hull.integrals(g, pose)
        results[int(i)] = GZPoint(h, float(-it.centroid[1]), math.degrees(pose.theta))
    for i in range(len(heels_deg)):
        out.append(results[i])
    return out


# -- angle of loll ---------------------------------------------------------------------------
#: Upright (or free-floating) GM below this (m) is searched for an angle of loll.
GM_SEARCH_BELOW = 1e-6

#: Heel offsets (degrees) from the unstable equilibrium at which GZ is sampled to bracket a
#: loll: fine near it (a GM of −1e-7 m lolls at ~0.01°), then every degree.
_LOLL_FINE_DEG = (0.01, 0.03, 0.1, 0.3)


@dataclass
class Loll:
    """A stable equilibrium beside an unstable one: the angle of loll.

    ``heel_deg`` is signed (starboard down +); ``gm_m`` the slope dGZ/dφ there (m/rad), the
    effective metacentric height about the loll; ``pose`` the free-trim equilibrium.
    """

    heel_deg: float
    gm_m: float
    pose: Pose


@dataclass
class LollSearch:
    """Stable equilibria found on either side of an equilibrium whose GM is not positive.

    ``lolls``: the nearest stable equilibrium on each side that has one (starboard first).
    ``reach_deg``: (starboard, port) heels (signed) up to which GZ was searched: the search
    limit, or the last heel the equilibrium solver could place the ship at.
    ``restoring``: (starboard, port) — True where GZ already rights the ship at the first
    sample (0.01° off), i.e. the equilibrium is not unstable toward that side (GM ≈ 0).
    """

    lolls: list[Loll]
    reach_deg: tuple[float, float]
    restoring: tuple[bool, bool]


def gz_at(hull: Hull, volume: float, g: np.ndarray, phi: float, start: Pose
          ) -> tuple[float, Pose]:
    """GZ (m) at heel ``phi`` (radians), constant displacement, free trim; Newton from
    ``start``'s draft and trim. Returns (GZ, pose)."""
    pose = hull.equilibrium(volume, g, heel=phi, start=Pose(start.z_g, phi, start.theta))
    return float(-hull.integrals(g, pose).centroid[1]), pose


def gz_slope(hull: Hull, volume: float, g: np.ndarray, pose: Pose, h: float = 1e-4) -> float:
    """dGZ/dφ (m/rad) of the free-trim GZ curve at ``pose``'s heel: central difference over
    ±``h`` rad (truncation ~h²·GZ'''/6 ≈ 1e-8 m/rad for a hull of BM ~ 10 m)."""
    gp, _ = gz_at(hull, volume, g, pose.phi + h, pose)
    gm, _ = gz_at(hull, volume, g, pose.phi - h, pose)
    return (gp - gm) / (2.0 * h)


def loll_search(hull: Hull, volume: float, g: np.ndarray, pose: Pose,
                max_heel_deg: float = 90.0) -> LollSearch:
    """The angles of loll beside the unstable equilibrium ``pose`` within ±``max_heel_deg``.

    ``pose`` may also be no equilibrium (GZ ≠ 0 there, e.g. the upright ship with G off the
    centreline): the side it falls to is searched the same way, the other is ``restoring``.

    On each side s (starboard +1, port −1) GZ is sampled at heels φ0 + s·d
    (d = 0.01, 0.03, 0.1, 0.3, 1, 2, 3, … degrees, continuation from the previous solve) up to
    the first interval where s·GZ turns from negative to non-negative: there the ship, falling
    toward s, meets a righting lever, and GZ rises through zero (dGZ/dφ > 0: stable). The root
    is refined with Brent's method (|Δφ| < 1e-11 rad) and its slope taken by central
    differences (:func:`gz_slope`).
    """
    from scipy.optimize import brentq

    g = np.asarray(g, dtype=np.float64)
    phi0 = math.degrees(pose.phi)
    lolls: list[Loll] = []
    reach = [phi0, phi0]
    restoring = [False, False]
    for k, s in enumerate((1.0, -1.0)):
        offsets = list(_LOLL_FINE_DEG) + [float(d) for d in range(1, int(2 * max_heel_deg) + 2)]
        heels = [phi0 + s * d for d in offsets if abs(phi0 + s * d) < max_heel_deg]
        heels.append(s * max_heel_deg)
        if s * (heels[-1] - phi0) <= 0.0:
            continue
        prev_phi, prev_pose = math.radians(phi0), pose
        for i, h in enumerate(heels):
            phi = math.radians(h)
            try:
                gz, p = gz_at(hull, volume, g, phi, prev_pose)
            except HydrostaticsError:
                break
            reach[k] = h
            if s * gz >= 0.0:
                if i == 0:
                    restoring[k] = True
                    break
                if gz == 0.0:
                    root, rpose = phi, p
                else:
                    start = prev_pose

                    def f(x: float, start: Pose = start) -> float:
                        return gz_at(hull, volume, g, x, start)[0]

                    try:
                        root = brentq(f, prev_phi, phi, xtol=1e-11, rtol=1e-14, maxiter=200)
                    except ValueError:  # GZ(φ) re-solved from the bracket's start is ~0
                        root = phi
                    _, rpose = gz_at(hull, volume, g, root, start)
                lolls.append(Loll(math.degrees(root), gz_slope(hull, volume, g, rpose), rpose))
                break
            prev_phi, prev_pose = phi, p
    return LollSearch(lolls, (reach[0], reach[1]), (restoring[0], restoring[1]))
