"""A parametric Ro-Ro / ferry hull family from main particulars.

Body axes (design §4): x forward from the aft perpendicular (AP, x = 0), y to port, z up from
the baseline; metres. The forward perpendicular (FP) is at x = Lpp, where the stem meets the
design waterline z = T.

The surface is a structured grid: u along the length, a girth index j along the sections. Every
section derives from the discretised *midship section* (keel point, flat bottom, circular bilge
of radius r, vertical side with a node exactly at the waterline z = T, deck edge at z = D), so
all sections have the same number of points and :func:`~.loft.loft_sections` closes the mesh.
Write y_m(j), z_m(j) for the midship half-breadth and height of girth node j.

* **Midship section**: r from Cm = 1 − (2 − π/2) r² / (B T) unless ``bilge_radius`` is given;
  the arc is split into at least 8 chords (area error < 0.05 % of B·T).
* **Parallel midbody** of length ``parallel_midbody``·Lpp, from x_am to x_fm, centred
  MIDBODY_SHIFT·Lpp (2 %) aft of midship, but always containing x = Lpp/2 (so that the
  midship section is a midbody section).
All longitudinal laws use h(t; a) = (1 − t)^a (1 + a t) (:func:`fullness_law`): h = 1 with
zero slope at t = 0 (a smooth shoulder into the midbody), h = 0 at t = 1, mean 2 / (a + 2).

* **Forebody** (u = 0 at x_fm, u = 1 at the stem): with w = 1 − h(u; n_f),
  y = y_m(j)(1 − w), z = z_m(j)(1 − w) + z_s(j) w, x = x_fm + u (x_stem(z) − x_fm), where
  x_stem(z) = Lpp + (z − T) tan(stem_rake) is the raked stem line and z_s(j) spreads the girth
  nodes along it (z_s = T at the waterline node). Below the waterline the flat bottom lifts into
  a rising V toward the stem and the bilge narrows with the local half-breadth; above it the
  sides stay vertical (the deck-edge plan tapers like the waterline). The last section is the
  stem line (y = 0); the waterline ends at the FP with zero breadth.
* **Afterbody** (u = 0 at the transom x = 0, u = 1 at x_am): with h = h(1 − u; n_a),
  y = y_m(j)(b_t + (1 − b_t) h), where b_t = ``transom_breadth``; the keel rises aft along
  z_k = z_t (1 − h) to the transom's lower edge z_t = T (1 − transom_immersion) (a buttock-flow
  run) and the part of each section below the waterline is compressed from [0, T] into
  [z_k, T]. Sections are planar (x = u·x_am); the transom at x = 0 is a planar cap whose
  half-breadth is b_t·B/2 from the waterline up.
* **Flare**: above the waterline the plan laws take the exponents f(z)·n_f and f(z)·n_a,
  f = 1 − (1 − ``flare_fullness``)·clip((z − T)/``flare_height``, 0, 1): with
  ``flare_fullness`` < 1 the ends flare out above T to a fuller deck plan (midship section
  and the underwater body unchanged, so Cb and the design waterplane are unchanged); the
  waterplane grows with draft as a ferry's does (KMT rising with sinkage).
* **Fullness**: n_f = FORE_EXPONENT·c and n_a = AFT_EXPONENT·c with one scale c in
  SCALE_RANGE (larger = finer), solved by Brent's method so that the mesh's displaced volume at
  z = T gives the requested Cb = V / (Lpp B T) (to about 1e-6 relative).

Nodes: about ``panel_size`` apart along the length (clustered toward the stem) and the girth
(bilge chords at most panel_size/2, at least 8); the deck has about B / panel_size panels
across.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

from ..hydrostatics.kernel import MX, N_OUT, VOL, clip_integrate, pose_vertices
from .boxes import divisions
from .loft import loft_sections
from .mesh import TriMesh

#: Centre of the parallel midbody, aft of midship, as a fraction of Lpp.
MIDBODY_SHIFT = 0.02
#: Base forebody and afterbody shape exponents (multiplied by the fullness scale c).
FORE_EXPONENT = 1.0
AFT_EXPONENT = 1.0
#: Bracket of the fullness scale c searched by the Cb solver.
SCALE_RANGE = (0.02, 30.0)
#: Minimum number of chords on the bilge arc.
MIN_BILGE_CHORDS = 8


@dataclass(frozen=True)
class ParametricHullInfo:
    """What :func:`parametric_hull_with_info` achieved (lengths m, volume m³).

    cb, cm : achieved block and midship coefficients at the design draft (mesh values).
    lcb : longitudinal centre of buoyancy, m from the AP.
    volume : displaced volume at the design draft, m³.
    fore_exponent, aft_exponent : the solved shape exponents n_f, n_a.
    bilge_radius : midship bilge radius r, m.
    midbody_start, midbody_end : x of the parallel midbody ends, m.
    transom_lower_edge : z of the transom's lower edge, m.
    transom_half_breadth : half-breadth of the transom at the waterline, m.
    n_faces : number of triangles of the mesh.
    """

    cb: float
    cm: float
    lcb: float
    volume: float
    fore_exponent: float
    aft_exponent: float
    bilge_radius: float
    midbody_start: float
    midbody_end: float
    transom_lower_edge: float
    transom_half_breadth: float
    n_faces: int

    def as_dict(self) -> dict[str, float]:
        """The fields as a plain dictionary."""
        return asdict(self)


def midship_section(
    breadth: float, depth: float, draft: float, r: float, panel_size: float
) -> tuple[np.ndarray, np.ndarray, int]:
    """Discretised midship half-section.

    Returns ``(y, z, j_t)``: half-breadths and heights (m) of the girth nodes from the keel
    point (0, 0) over the flat bottom, the bilge arc of radius ``r`` (centre (B/2 − r, r)) and
    the vertical side to the deck edge (B/2, D), shape (n_v,) each; ``j_t`` is the index of the
    node on the waterline z = T.
    """
    h = 0.5 * breadth
    pts: list[tuple[float, float]] = []
    flat = h - r
    if flat > 1e-9:
        n = divisions(flat, panel_size)
        pts += [(flat * k / n, 0.0) for k in range(n)]
    else:
        pts.append((0.0, 0.0))
    if r > 1e-9:
        n = max(MIN_BILGE_CHORDS, divisions(0.5 * math.pi * r, 0.5 * panel_size))
        for k in range(n):
            a = -0.5 * math.pi + 0.5 * math.pi * k / n
            pts.append((flat + r * math.cos(a), r + r * math.sin(a)))
    if draft - r > 1e-9:
        n = divisions(draft - r, panel_size)
        pts += [(h, r + (draft - r) * k / n) for k in range(n)]
    j_t = len(pts)
    pts.append((h, draft))
    if depth - draft > 1e-9:
        n = divisions(depth - draft, panel_size)
        pts += [(h, draft + (depth - draft) * k / n) for k in range(1, n + 1)]
    arr = np.array(pts)
    if flat <= 1e-9:
        arr[0] = (0.0, 0.0)
    return arr[:, 0].copy(), arr[:, 1].copy(), j_t


def _stations(a: float, b: float, panel_size: float, cluster_end: bool) -> np.ndarray:
    """Parameter values u in [0, 1] for a body of length b − a (m), optionally clustered at 1."""
    n = divisions(b - a, panel_size, minimum=4)
    t = np.linspace(0.0, 1.0, n + 1)
    if cluster_end:
        t = 0.5 * t + 0.5 * np.sin(0.5 * np.pi * t)
        t[-1] = 1.0
    return t


def fullness_law(t: np.ndarray | float, a: float) -> np.ndarray:
    """h(t) = (1 − t)^a (1 + a t) for t in [0, 1]: 1 at t = 0 with zero slope, 0 at t = 1.

    Its mean over [0, 1] is 2 / (a + 2): the larger the exponent a, the finer the body.
    """
    t = np.clip(np.asarray(t, dtype=float), 0.0, 1.0)
    return (1.0 - t) ** a * (1.0 + a * t)


class _Builder:
    """Holds the fixed geometry; :meth:`sections` builds the lofting sections for (n_f, n_a)."""

    def __init__(
        self,
        length_bp: float,
        breadth: float,
        depth: float,
        draft: float,
        r: float,
        parallel_midbody: float,
        stem_rake: float,
        transom_immersion: float,
        transom_breadth: float,
        panel_size: float,
        flare_fullness: float = 1.0,
        flare_height: float = 0.0,
    ) -> None:
        self.L, self.B, self.D, self.T = length_bp, breadth, depth, draft
        self.tan_rake = math.tan(math.radians(stem_rake))
        self.y_m, self.z_m, self.j_t = midship_section(breadth, depth, draft, r, panel_size)
        g = np.concatenate([[0.0], np.cumsum(np.hypot(np.diff(self.y_m), np.diff(self.z_m)))])
        gt = g[self.j_t]
        # Stem-line heights: girth length mapped linearly onto [0, T] and [T, D].
        self.z_s = np.where(
            np.arange(g.size) <= self.j_t,
            draft * g / gt,
            draft + (depth - draft) * (g - gt) / max(g[-1] - gt, 1e-300),
        )
        self.z_s[self.j_t] = draft
        centre = 0.5 * length_bp - min(MIDBODY_SHIFT, 0.5 * parallel_midbody) * length_bp
        self.x_am = centre - 0.5 * parallel_midbody * length_bp
        self.x_fm = centre + 0.5 * parallel_midbody * length_bp
        self.z_t = draft * (1.0 - transom_immersion)
        self.b_t = transom_breadth
        self.u_aft = _stations(0.0, self.x_am, panel_size, cluster_end=False)
        self.u_fore = _stations(self.x_fm, length_bp, panel_size, cluster_end=True)
        n_mid = divisions(self.x_fm - self.x_am, panel_size, minimum=0)
        self.x_mid = np.linspace(self.x_am, self.x_fm, n_mid + 1)[1:-1] if n_mid else np.zeros(0)
        self.deck_panels = divisions(breadth, panel_size)
        # Exponent factor per girth node: 1 up to the waterline, flare_fullness from
        # T + flare_height up, linear in between (see the module docstring, "Flare").
        if flare_height > 0.0:
            ramp = np.clip((self.z_m - draft) / flare_height, 0.0, 1.0)
        else:
            ramp = (self.z_m > draft + 1e-9).astype(float)
        self.f_j = 1.0 - (1.0 - flare_fullness) * ramp

    def x_stem(self, z: np.ndarray) -> np.ndarray:
        return self.L + (z - self.T) * self.tan_rake

    def sections(self, n_f: float, n_a: float) -> list[np.ndarray]:
        y_m, z_m, T = self.y_m, self.z_m, self.T
        below = z_m <= T
        out: list[np.ndarray] = []
        f = self.f_j
        for u in self.u_aft:
            h = fullness_law(1.0 - u, n_a)
            hy = np.array([fullness_law(1.0 - u, n_a * fj) for fj in f])
            y = y_m * (self.b_t + (1.0 - self.b_t) * hy)
            zk = self.z_t * (1.0 - h)
            z = np.where(below, zk + z_m * (T - zk) / T, z_m)
            out.append(np.column_stack([np.full_like(z, u * self.x_am), y, z]))
        for x in self.x_mid:
            out.append(np.column_stack([np.full_like(z_m, x), y_m, z_m]))
        fore = self.u_fore if self.x_fm > self.x_am else self.u_fore[1:]
        for u in fore:
            w = 1.0 - np.array([fullness_law(u, n_f * fj) for fj in f])
            y = y_m * (1.0 - w)
            z = z_m * (1.0 - w) + self.z_s * w
            x = self.x_fm + u * (self.x_stem(z) - self.x_fm)
            out.append(np.column_stack([x, y, z]))
        out[-1][:, 1] = 0.0  # the stem line
        return out

    def mesh(self, n_f: float, n_a: float) -> TriMesh:
        return loft_sections(self.sections(n_f, n_a), deck_panels=self.deck_panels)


def _immersed(mesh: TriMesh, draft: float) -> np.ndarray:
    """Kernel integrals (see :func:`clip_integrate`) of the mesh upright at ``draft`` (m)."""
    v = np.empty_like(mesh.vertices)
    out = np.empty(N_OUT)
    pose_vertices(mesh.vertices, np.array([0.0, 0.0, draft]), 0.0, 0.0, 0.0, v)
    clip_integrate(v, mesh.faces, out)
    return out


def parametric_hull_with_info(
    length_bp: float,
    breadth: float,
    depth: float,
    draft: float,
    block_coefficient: float,
    midship_coefficient: float,
    parallel_midbody: float = 0.3,
    stem_rake: float = 20.0,
    transom_immersion: float = 0.2,
    bilge_radius: float | None = None,
    panel_size: float = 2.0,
    transom_breadth: float = 0.8,
    flare_fullness: float = 1.0,
    flare_height: float = 0.0,
) -> tuple[TriMesh, ParametricHullInfo]:
    """Parametric Ro-Ro hull and what it achieved (see the module docstring for the form).

    Parameters
    ----------
    length_bp, breadth, depth, draft : Lpp, B, D (deck edge height, > T) and design draft T, m.
    block_coefficient : requested Cb = V / (Lpp B T) at draft T (the mesh hits it to 0.02 %).
    midship_coefficient : Cm, sets the bilge radius unless ``bilge_radius`` is given.
    parallel_midbody : midbody length / Lpp, in [0, 0.8).
    stem_rake : stem angle to the vertical, degrees, in [0, 60].
    transom_immersion : immersed depth of the transom at the AP / T, in (0, 1].
    bilge_radius : midship bilge radius r, m (<= min(B/2, T)); overrides ``midship_coefficient``.
    panel_size : target panel size, m.
    transom_breadth : transom half-breadth / midship half-breadth, in (0, 1].
    flare_fullness : factor (0, 1] on the plan exponents above the waterline (1: wall-sided
        ends; smaller: the ends flare out to a fuller deck plan).
    flare_height : height above T over which the flare develops, m (0: at once).

    Returns
    -------
    (mesh, info): a closed TriMesh symmetric about y = 0 and a :class:`ParametricHullInfo`.

    Raises
    ------
    ValueError
        for inconsistent particulars or a Cb outside what the family reaches with them.
    """
    L, B, D, T = length_bp, breadth, depth, draft
    if min(L, B, D, T, panel_size) <= 0.0 or D <= T:
        raise ValueError(
            f"parametric hull needs positive dimensions and depth > draft "
            f"(got Lpp={L}, B={B}, D={D}, T={T}, panel_size={panel_size})"
        )
    if not 0.0 < midship_coefficient <= 1.0:
        raise ValueError(f"midship_coefficient must be in (0, 1] (got {midship_coefficient})")
    if not 0.0 < block_coefficient < 1.0:
        raise ValueError(f"block_coefficient must be in (0, 1) (got {block_coefficient})")
    if not 0.0 <= parallel_midbody < 0.8:
        raise ValueError(f"parallel_midbody must be in [0, 0.8) (got {parallel_midbody})")
    if not 0.0 <= stem_rake <= 60.0:
        raise ValueError(f"stem_rake must be in [0, 60] degrees (got {stem_rake})")
    if not 0.0 < transom_immersion <= 1.0:
        raise ValueError(f"transom_immersion must be in (0, 1] (got {transom_immersion})")
    if not 0.0 < transom_breadth <= 1.0:
        raise ValueError(f"transom_breadth must be in (0, 1] (got {transom_breadth})")
    if not 0.0 < flare_fullness <= 1.0:
        raise ValueError(f"flare_fullness must be in (0, 1] (got {flare_fullness})")
    if flare_height < 0.0:
        raise ValueError(f"flare_height must be >= 0 (got {flare_height})")
    if bilge_radius is None:
        r = math.sqrt((1.0 - midship_coefficient) * B * T / (2.0 - 0.5 * math.pi))
        if r > min(0.5 * B, T) + 1e-12:
            raise ValueError(
                f"midship_coefficient {midship_coefficient} needs a bilge radius {r:.3f} m "
                f"larger than min(B/2, T) = {min(0.5 * B, T):.3f} m"
            )
    else:
        r = float(bilge_radius)
        if not 0.0 <= r <= min(0.5 * B, T):
            raise ValueError(f"bilge_radius must be in [0, min(B/2, T)] (got {bilge_radius})")
    r = min(r, 0.5 * B, T)
    b = _Builder(
        L, B, D, T, r, parallel_midbody, stem_rake, transom_immersion, transom_breadth, panel_size,
        flare_fullness, flare_height,
    )
    if b.x_fm >= b.x_stem(np.array(0.0)) - panel_size:
        raise ValueError(
            "parallel midbody reaches the forefoot: reduce parallel_midbody or stem_rake"
        )
    lbt = L * B * T

    def cb_of(c: float) -> float:
        mesh = b.mesh(FORE_EXPONENT * c, AFT_EXPONENT * c)
        return float(_immersed(mesh, T)[VOL]) / lbt

    lo, hi = SCALE_RANGE
    cb_hi, cb_lo = cb_of(lo), cb_of(hi)  # the larger the exponents, the finer the hull
    if not cb_lo <= block_coefficient <= cb_hi:
        raise ValueError(
            f"block_coefficient {block_coefficient} is out of reach: with Cm "
            f"{midship_coefficient}, parallel_midbody {parallel_midbody}, transom_immersion "
            f"{transom_immersion} and transom_breadth {transom_breadth} this hull family spans "
            f"Cb {cb_lo:.3f} to {cb_hi:.3f}"
        )
    from scipy.optimize import brentq  # here: a cached hull never needs scipy (mesh_cache)

    c = brentq(lambda s: cb_of(s) - block_coefficient, lo, hi, xtol=1e-6, rtol=1e-6)
    n_f, n_a = FORE_EXPONENT * c, AFT_EXPONENT * c
    mesh = b.mesh(n_f, n_a)
    o = _immersed(mesh, T)
    # Midship section area below T from the discretised section polygon (closed on y = 0).
    ys, zs = b.y_m[: b.j_t + 1], b.z_m[: b.j_t + 1]
    yp = np.concatenate([ys, [0.0]])
    zp = np.concatenate([zs, [T]])
    half = 0.5 * abs(float(np.sum(yp * np.roll(zp, -1) - np.roll(yp, -1) * zp)))
    info = ParametricHullInfo(
        cb=float(o[VOL]) / lbt,
        cm=2.0 * half / (B * T),
        lcb=float(o[MX] / o[VOL]),
        volume=float(o[VOL]),
        fore_exponent=n_f,
        aft_exponent=n_a,
        bilge_radius=r,
        midbody_start=b.x_am,
        midbody_end=b.x_fm,
        transom_lower_edge=b.z_t,
        transom_half_breadth=0.5 * B * transom_breadth,
        n_faces=mesh.n_faces,
    )
    return mesh, info


def parametric_hull(
    length_bp: float,
    breadth: float,
    depth: float,
    draft: float,
    block_coefficient: float,
    midship_coefficient: float,
    parallel_midbody: float = 0.3,
    stem_rake: float = 20.0,
    transom_immersion: float = 0.2,
    bilge_radius: float | None = None,
    panel_size: float = 2.0,
    transom_breadth: float = 0.8,
    flare_fullness: float = 1.0,
    flare_height: float = 0.0,
) -> TriMesh:
    """Closed mesh of the parametric Ro-Ro hull; see :func:`parametric_hull_with_info`."""
    mesh, _ = parametric_hull_with_info(
        length_bp,
        breadth,
        depth,
        draft,
        block_coefficient,
        midship_coefficient,
        parallel_midbody=parallel_midbody,
        stem_rake=stem_rake,
        transom_immersion=transom_immersion,
        bilge_radius=bilge_radius,
        panel_size=panel_size,
        transom_breadth=transom_breadth,
        flare_fullness=flare_fullness,
        flare_height=flare_height,
    )
    return mesh
