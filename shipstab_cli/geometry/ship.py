"""Case → Ship: meshes, mass, compartments and openings, with the physical input checks.

:func:`build_ship` turns a validated :class:`~shipstab_cli.case.Case` into a :class:`Ship`
(everything in SI: kg are not used here, masses stay in tonnes at this level and volumes in m³).
Problems that only geometry can reveal — a displacement the hull cannot float, a compartment not
inside the hull, an opening that cuts no compartment, a mesh that is not closed, KG values with
negative intact GM — are reported as :class:`~shipstab_cli.case.Issue` with the YAML path and
line of the input that causes them (:meth:`Case.issue <shipstab_cli.case.Case.issue>` prints a
named compartment or opening with its name: ``openings[0] 'hole': cuts no compartment``, so the
messages here need not repeat it); errors are raised together as one
:class:`~shipstab_cli.case.CaseError`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..case import Case, CaseError, Issue
from ..hydrostatics.equilibrium import (
    Condition,
    FloodedSpace,
    Hull,
    HydrostaticsError,
    Pose,
    condition,
    gz_curve,
)
from .boxes import box_mesh
from .compartments import (
    Compartment,
    box_compartment,
    hull_bounded_compartment,
    outside_fraction,
)
from .mesh import MeshError, TriMesh
from .openings import Opening, compartments_cut, internal_sides, res14_polygon, res14_width
from .query import y_extent


@dataclass
class Ship:
    """A ship ready for hydrostatics and dynamics (body axes, m; masses t; ρ kg/m³)."""

    name: str
    hull: TriMesh
    rho: float
    gravity: float
    displacement_t: float
    lcg: float
    tcg: float
    kg_values: tuple[float, ...]
    radii_of_gyration: tuple[float, float, float]
    design_draft: float
    length: float
    breadth: float
    depth: float
    compartments: list[Compartment] = field(default_factory=list)
    openings: list[Opening] = field(default_factory=list)

    @property
    def volume(self) -> float:
        """Intact displaced volume, m³."""
        return self.displacement_t * 1000.0 / self.rho

    def g(self, kg: float) -> np.ndarray:
        """Centre of gravity in body axes for this KG (m), shape (3,)."""
        return np.array([self.lcg, self.tcg, float(kg)])

    def intact(self) -> Hull:
        return Hull(self.hull, self.rho)

    def flooded_compartments(self) -> list[Compartment]:
        """Compartments open to the sea: cut by a shell opening, or joined to one that is
        through internal openings (transitively)."""
        open_names = {n for o in self.openings if o.side is not None for n in o.connects}
        changed = True
        while changed:
            changed = False
            for o in self.openings:
                if o.side is None and len(o.connects) == 2:
                    a, b = o.connects
                    if (a in open_names) != (b in open_names):
                        open_names |= {a, b}
                        changed = True
        return [c for c in self.compartments if c.name in open_names]

    def damaged(self) -> Hull:
        return self.intact().with_flooding(
            [FloodedSpace(c.name, c.mesh, c.permeability) for c in self.flooded_compartments()]
        )

    def condition(self, kg: float, damaged: bool = False) -> Condition:
        """Free-floating equilibrium and stability figures at this KG (m)."""
        hull = self.damaged() if damaged else self.intact()
        g = self.g(kg)
        start = None
        if damaged:
            start = self.intact().equilibrium(self.volume, g)
        pose = hull.equilibrium(self.volume, g, start=start)
        return condition(hull, self.volume, g, pose)

    def gz(self, kg: float, heels_deg, damaged: bool = False):
        """GZ curve (free trim, constant displacement) at these heels (degrees)."""
        hull = self.damaged() if damaged else self.intact()
        g = self.g(kg)
        start = hull.equilibrium(self.volume, g)
        return gz_curve(hull, self.volume, g, list(heels_deg), start=Pose(start.z_g, 0.0,
                                                                           start.theta))


def build_hull_mesh(
    case: Case, errors: list[Issue], panel_size: float | None = None
) -> tuple[TriMesh | None, dict]:
    """The hull mesh of a case and its known particulars (``{"length": Lpp}`` where the hull
    kind defines one). Generated hulls use ``panel_size`` (m; default the case's); a mesh file is
    read as it is. Problems are appended to ``errors`` and the mesh is then ``None``."""
    h = case.hull
    ps = h.panel_size if panel_size is None else panel_size
    try:
        if h.box is not None:
            b = h.box
            mesh = box_mesh((0.0, b.length), (-b.breadth / 2, b.breadth / 2), (0.0, b.depth), ps)
            return mesh, {"length": b.length}
        if h.wigley is not None:
            from .wigley import wigley_hull

            w = h.wigley
            return wigley_hull(w.length, w.breadth, w.draft, w.depth, panel_size=ps), {
                "length": w.length}
        if h.parametric is not None:
            from .mesh_cache import cached_mesh
            from .parametric import parametric_hull

            p = h.parametric
            params = {**p.model_dump(mode="json"), "panel_size": ps}
            mesh = cached_mesh("parametric", params, lambda: parametric_hull(
                p.length_bp, p.breadth, p.depth, p.draft, p.block_coefficient,
                p.midship_coefficient, parallel_midbody=p.parallel_midbody,
                stem_rake=p.stem_rake, transom_immersion=p.transom_immersion,
                bilge_radius=p.bilge_radius, panel_size=ps,
                flare_fullness=p.flare_fullness, flare_height=p.flare_height,
            ))
            return mesh, {"length": p.length_bp}
        if h.offsets is not None:
            from .offsets import offsets_hull

            return offsets_hull(h.offsets.file, panel_size=ps), {}
        if h.mesh is not None:
            from .stl import read_stl

            m = h.mesh
            return read_stl(m.file, scale=m.scale, translate=tuple(m.translate)), {}
    except MeshError as exc:
        errors.append(case.issue("hull.mesh.file", str(exc)))
    except ValueError as exc:  # GeometryError of offsets, parametric form not reachable
        kind = next(k for k in ("parametric", "offsets", "wigley", "box")
                    if getattr(h, k) is not None)
        errors.append(case.issue(f"hull.{kind}", str(exc)))
    return None, {}


def _waterline_extent(hull: TriMesh, draft: float) -> tuple[float, float]:
    """Waterline length and breadth (m) at an even-keel draft, from rays across the hull at
    2001 stations (length resolved to 0.05 % of the hull's)."""
    lo, hi = hull.bounds()
    xs = np.linspace(lo[0], hi[0], 2001)
    ylo, yhi = y_extent(hull, xs, np.full_like(xs, draft))
    hit = ~np.isnan(yhi)
    if not hit.any():
        return float(hi[0] - lo[0]), float(hi[1] - lo[1])
    return float(np.ptp(xs[hit])), float(np.max(yhi[hit] - ylo[hit]))


def _plan_area(mesh) -> float:
    """Plan area (m²) of a closed mesh: the upward-facing part of its surface projected."""
    nz = mesh.area_vectors()[:, 2]
    return float(nz[nz > 0].sum())


def build_ship(case: Case) -> tuple[Ship, list[Issue]]:
    """Build the ship of a case; returns it with its warnings, or raises :class:`CaseError`."""
    errors: list[Issue] = []
    warnings: list[Issue] = []
    rho = case.environment.water_density
    mesh, particulars = build_hull_mesh(case, errors)
    if mesh is None:
        raise CaseError(errors)
    lo, hi = mesh.bounds()
    depth = float(hi[2])
    lo_ = case.loading
    probe = Hull(mesh, rho)

    # -- displacement and LCG -------------------------------------------------------------
    g0 = np.array([0.5 * (lo[0] + hi[0]), lo_.tcg, lo_.kg[0]])
    if lo_.draft is not None:
        if not (float(lo[2]) < lo_.draft < depth):
            errors.append(case.issue("loading.draft", f"must lie between the keel and the deck "
                                     f"({lo[2]:.3f} < draft < {depth:.3f} m) (got {lo_.draft})"))
            raise CaseError(errors)
        trim = math.radians(lo_.trim or 0.0)
        xm = 0.5 * (lo[0] + hi[0])
        # plane through (xm, draft) at trim θ: place the body so that point is at z = 0
        g_ref = np.array([xm, 0.0, lo_.draft])
        it = probe.integrals(g_ref, Pose(0.0, 0.0, trim))
        volume = it.volume
        lcb = float(xm + it.centroid[0] * math.cos(trim) - it.centroid[2] * math.sin(trim))
        displacement = rho * volume / 1000.0
        lcg = lo_.lcg if lo_.lcg is not None else lcb
    else:
        displacement = lo_.displacement
        volume = displacement * 1000.0 / rho
        lcg = lo_.lcg
    try:
        design_draft = probe.draft_for_volume(volume, g0)
    except HydrostaticsError as exc:
        path = "loading.displacement" if lo_.displacement is not None else "loading.draft"
        full = probe.integrals(g0, Pose(g0[2] - depth, 0.0, 0.0)).volume * rho / 1000.0
        errors.append(case.issue(path, f"the hull cannot float {displacement:.1f} t: fully "
                                 f"immersed it displaces {full:.1f} t"))
        del exc
        raise CaseError(errors) from None
    if lcg is None:  # trim given with a displacement: G over the LCB at that trim
        trim = math.radians(lo_.trim or 0.0)
        it = probe.integrals(np.array([g0[0], 0.0, design_draft]), Pose(0.0, 0.0, trim))
        lcg = float(g0[0] + it.centroid[0])
    length_wl, breadth_wl = _waterline_extent(mesh, design_draft)
    length = particulars.get("length", length_wl)

    ship = Ship(
        name=case.name, hull=mesh, rho=rho, gravity=case.environment.gravity,
        displacement_t=float(displacement), lcg=float(lcg), tcg=float(lo_.tcg),
        kg_values=tuple(lo_.kg),
        radii_of_gyration=(lo_.radii_of_gyration.roll, lo_.radii_of_gyration.pitch,
                           lo_.radii_of_gyration.yaw),
        design_draft=float(design_draft), length=float(length), breadth=float(breadth_wl),
        depth=depth,
    )

    # -- compartments ---------------------------------------------------------------------
    ps = case.hull.panel_size
    for i, c in enumerate(case.compartments):
        if c.box is not None:
            cm = box_compartment(tuple(c.box.x), tuple(c.box.y), tuple(c.box.z), ps)
        else:
            hb = c.hull_bounded
            cm = hull_bounded_compartment(mesh, tuple(hb.x), tuple(hb.z),
                                          tuple(hb.y) if hb.y is not None else None, ps)
        vol = cm.volume()
        if vol <= 1e-9:
            errors.append(case.issue(f"compartments[{i}]", "encloses no volume inside the hull"))
            continue
        frac = outside_fraction(mesh, cm)
        if frac > 0.0:
            errors.append(case.issue(f"compartments[{i}]", f"not inside the hull "
                                     f"({100 * frac:.0f} % of its boundary lies outside)"))
            continue
        fw = c.floodwater
        if fw.model == "shallow-water":
            ext = np.ptp(cm.vertices, axis=0)
            if fw.cell_size is not None and fw.cell_size > min(ext[0], ext[1]):
                errors.append(case.issue(
                    f"compartments[{i}].floodwater.cell_size",
                    f"cell_size {fw.cell_size:g} m is larger than the room "
                    f"({ext[0]:.3g} x {ext[1]:.3g} m in plan)"))
                continue
            room_depth = vol / max(_plan_area(cm), 1e-12)
            if room_depth > 0.1 * max(ext[0], ext[1]):
                warnings.append(case.issue(
                    f"compartments[{i}].floodwater.model",
                    f"{room_depth:.3g} m deep on average over a plan {max(ext[0], ext[1]):.3g} "
                    "m long (more than a tenth): shallow-water flow is a poor model of a deep "
                    "room", severity="warning"))
        ship.compartments.append(Compartment(c.name, cm, c.permeability, fw.model,
                                             fw.cell_size, fw.friction))

    # -- openings -------------------------------------------------------------------------
    by_name = {c.name: c for c in ship.compartments}
    for i, o in enumerate(case.openings):
        cd = o.discharge_coefficient
        if o.between is not None:
            a, b = o.between
            if a not in by_name or b not in by_name:
                continue  # the compartment itself was reported
            r = o.rectangle
            poly = np.array([[r.y[0], r.z[0]], [r.y[1], r.z[0]], [r.y[1], r.z[1]],
                             [r.y[0], r.z[1]]], float)
            if not internal_sides(poly, float(r.x), by_name[a], by_name[b]):
                errors.append(case.issue(f"openings[{i}]", f"the rectangle at x = {r.x} m does "
                                         f"not join {a} and {b} (one on each side)"))
                continue
            ship.openings.append(Opening(o.name, "internal", poly, None, float(r.x), cd, (a, b)))
            continue
        if o.res14 is not None:
            r = o.res14
            width = r.width if r.width is not None else res14_width(length)
            pen = r.penetration if r.penetration is not None else breadth_wl / 5.0
            poly = res14_polygon(r.x_centre, width, design_draft, depth)
            op = Opening(o.name, "res14", poly, r.side, None, cd, (), pen)
        elif o.rectangle is not None:
            r = o.rectangle
            poly = np.array([[r.x[0], r.z[0]], [r.x[1], r.z[0]], [r.x[1], r.z[1]],
                             [r.x[0], r.z[1]]], float)
            op = Opening(o.name, "rectangle", poly, r.side, None, cd, ())
        else:
            p = o.polygon
            op = Opening(o.name, "polygon", np.asarray(p.points, float), p.side, None, cd, ())
        cut = compartments_cut(mesh, op, ship.compartments)
        if not cut:
            errors.append(case.issue(f"openings[{i}]", "cuts no compartment"))
            continue
        ship.openings.append(Opening(op.name, op.kind, op.polygon, op.side, None, cd, cut,
                                     op.penetration))
    if errors:
        raise CaseError(errors)

    # -- intact GM of the KG grid ----------------------------------------------------------
    negative = []
    km = math.nan  # KMT does not depend on KG: from the first KG with an equilibrium
    for kg in ship.kg_values:
        try:
            cond = ship.condition(kg)
            gm = cond.gm_m
            if not math.isfinite(km):
                km = cond.kmt_m
        except HydrostaticsError:
            gm = -1.0
        if gm < 0.0:
            negative.append(kg)
    if negative:
        what = f"KMT = {km:.3f} m" if math.isfinite(km) else \
            "no upright intact equilibrium at any KG of the grid"
        warnings.append(case.issue("loading.kg", "KG " + ", ".join(f"{k:g}" for k in negative)
                                   + f" m give{'s' if len(negative) == 1 else ''} negative "
                                   f"intact GM ({what}): the ship lolls "
                                   "or capsizes (shipstab hydrostatics --kg K tells which)",
                                   severity="warning"))
    return ship, warnings
