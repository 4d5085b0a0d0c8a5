"""Case → one time-domain run: the glue between the case, the ship, the seaway, the
hydrodynamic database and the numba kernel (design §2). Returns the run row of design §7.

A case with openings is the damaged ship: its compartments reached by openings carry
floodwater (:mod:`shipstab_cli.flooding`). ``simulation.start``:

* ``damaged-equilibrium`` (default): floodwater and attitude of the damaged hydrostatics
  (lost buoyancy ≡ added weight at the outside waterline), plus 1° of heel toward the damage if
  the ship floats upright (MSC.141(76) §4.4). No damaged equilibrium → a capsize at t = 0 with
  ``capsize_mode = static`` (``sink`` when the hull cannot float the flooded ship); an
  equilibrium heel beyond the roll criterion is a static capsize too.
* ``intact``: the intact equilibrium, dry compartments; the damage opens at t = 0.

A case without openings is the intact ship from its free-floating equilibrium.

An intact start with KG above the metacentre (GM < 0: the upright state is unstable) and no
angle of loll (:func:`~shipstab_cli.hydrostatics.equilibrium.loll_search`) within the roll
criterion (none within ±90°, or beyond the criterion) is a static capsize too; with one, the
run starts upright, as before, and the ship falls off it toward its loll as the sea (in calm
water, round-off) disturbs it.

A static capsize is not integrated: ``duration_s`` = ``time_to_capsize_s`` = 0, and
``max_abs_roll_deg`` / ``mean_heel_final_deg`` give the heel it reaches statically: its stable
equilibrium beyond the criterion, or 90° toward the side it falls to when it has none within
±90° (the damage side, or the side of a heeled unstable equilibrium); for ``sink`` the heel of
the intact equilibrium.
"""

from __future__ import annotations

import logging
import math
import time
from dataclasses import dataclass, field

import numpy as np

from ..geometry.ship import Ship
from .model import (
    DEFAULT_TIME_STEP,
    Flooding,
    Radiation,
    RigidBody,
    RunResult,
    Settings,
    Waves,
    heading_line_coefficients,
    run,
)

LOG = logging.getLogger(__name__)


@dataclass
class Prepared:
    """Everything of one loading condition that does not depend on the seaway."""

    body: RigidBody
    start: tuple[float, float, float]
    gm_intact: float
    gm_damaged: float
    radiation: Radiation
    database: object | None
    settings: Settings
    radiation_report: dict
    flooding: Flooding | None = None
    initial_heel_deg: float = 0.0
    static: str = ""  # "static" or "sink" when the ship has no stable equilibrium to start from
    damage: str = ""
    static_heel_deg: float = 0.0  # a static capsize's heel, degrees (module docstring)
    info: dict = field(default_factory=dict)
    """The run's model constants as ``simulate --json`` reports them under ``"model"``:
    ``roll_damping`` (method, b1, b2, the Ikeda hull and its sources) and ``heading_lines``
    (per mode: period, stiffness, damping, fraction of critical)."""
    warnings: list[str] = field(default_factory=list)
    """What the run's user should know of the model built (:func:`radiation_warnings`)."""


def _radiation_cache_path(db, time_step: float | None):
    """Where the fitted memory model of ``db`` at ``time_step`` is cached: a key of the
    coefficient arrays themselves (A(ω), B(ω), A∞, ω, about the rotation centre the run uses),
    the step and the sources of the fit, so a changed database, step or fitting code misses."""
    import hashlib

    from ..diskcache import code_digest
    from ..hydrodynamics import retardation
    from ..hydrodynamics.database import default_cache_dir

    h = hashlib.sha256(b"shipstab-radiation-v1;")
    for arr in (db.omega, db.added_mass, db.damping, db.added_mass_inf):
        h.update(np.ascontiguousarray(arr, dtype=np.float64).tobytes())
    h.update(repr(time_step).encode())
    h.update(code_digest(retardation.__file__, __file__).encode())
    return default_cache_dir() / "radiation" / f"{h.hexdigest()}.npz"


def cached_radiation(db, time_step: float | None = DEFAULT_TIME_STEP, use_cache: bool = True
                     ) -> tuple[Radiation, dict]:
    """:func:`radiation_from_database`, from a disk cache beside the hydrodynamic databases
    when it holds this fit (the same arrays, bit for bit: the fit takes about 1 s per start)."""
    import contextlib
    import json

    from ..diskcache import save_npz

    if not use_cache:
        return radiation_from_database(db, time_step)
    path = _radiation_cache_path(db, time_step)
    with contextlib.suppress(OSError, ValueError, KeyError), np.load(path) as data:
        rad = Radiation(data["added_mass_inf"], data["a"], data["b"], data["c"])
        return rad, json.loads(str(data["report"]))
    rad, report = radiation_from_database(db, time_step)
    try:
        text = json.dumps(report)
    except (TypeError, ValueError):  # a report that JSON cannot hold: not cached
        return rad, report
    save_npz(path, added_mass_inf=rad.added_mass_inf, a=rad.a, b=rad.b, c=rad.c,
             report=np.array(text))
    return rad, report


def radiation_from_database(db, time_step: float | None = DEFAULT_TIME_STEP
                            ) -> tuple[Radiation, dict]:
    """A∞ and the fitted state-space memory of a :class:`HydroDatabase`, in kernel layout.

    With ``time_step`` (s; default the default RK4 step) the memory poles are bounded,
    |λ| ≤ RK4_MEMORY_RADIUS / time_step, so that RK4 at that step integrates them stably (see
    ``retardation.fit_state_space``).

    Pairs whose kernel could not be fitted within tolerance are left out of the memory (their
    A∞ stays) and named in the report.
    """
    from threadpoolctl import threadpool_limits

    from ..hydrodynamics.retardation import RK4_MEMORY_RADIUS, build_radiation_model

    rate = None if time_step is None else RK4_MEMORY_RADIUS / time_step
    # One BLAS thread: the fits' SVD and least squares round differently with the thread
    # count (residues differ by ~1e-4 relative between 1 and 2 OpenBLAS threads), and a
    # sweep's workers run with other thread counts than a -j 1 run; a result must depend on
    # the case and the task only. (The fits are small: no speed is lost.)
    with threadpool_limits(limits=1):
        rm = build_radiation_model(db, max_rate=rate)
    ns = rm.n_states
    b = np.zeros((ns, 6))
    c = np.zeros((6, ns))
    for s in range(ns):
        b[s, rm.ss_in[s]] = rm.ss_b[s]
        c[rm.ss_out[s], s] = rm.ss_c[s]
    return Radiation(np.array(rm.a_inf), np.ascontiguousarray(rm.ss_a), b, c), rm.fit_report()


def passive_radiation(db, time_step: float | None, use_cache: bool = True) -> tuple:
    """(db, radiation, report) of a :class:`HydroDatabase` as a run takes it: without the
    frequencies whose damping is not passive (irregular frequencies; logged, their ω in the
    report's ``dropped_omega``), then :func:`cached_radiation` at ``time_step`` (s)."""
    from ..hydrodynamics.database import non_passive_frequencies, without_frequencies

    bad = non_passive_frequencies(db)
    if bad.any():
        LOG.info("hydrodynamic database: dropped %d frequencies with non-passive "
                 "damping (irregular frequencies?): %s rad/s", int(bad.sum()),
                 ", ".join(f"{w:.3f}" for w in db.omega[bad]))
        db = without_frequencies(db, bad)
    rad, report = cached_radiation(db, time_step, use_cache=use_cache)
    report["dropped_omega"] = db.meta.get("dropped_omega", [])
    return db, rad, report


def radiation_warnings(report: dict) -> list[str]:
    """One sentence per radiation pair that :func:`radiation_from_database` left out of the
    memory (its best state-space fit above the time-domain tolerance, the report's
    ``"convolution"`` flag), for the run's warnings: without it the run has that pair's A∞ but
    none of its wave damping, a change of the physics no result column shows. ``report`` is
    the fit report (``Prepared.radiation_report``); the pair (i, j) and (j, i) share one fit
    and one sentence."""
    out: list[str] = []
    seen: set[frozenset[str]] = set()
    rate = report.get("max_rate_rad_s")
    for name, pair in report.get("pairs", {}).items():
        key = frozenset(name.split(","))
        if not pair.get("convolution") or key in seen:
            continue
        seen.add(key)
        bound = (f", its poles bounded at {rate:g} rad/s by the time step (RK4_MEMORY_RADIUS "
                 "/ simulation.time_step: a shorter step allows faster ones)") if rate else ""
        out.append(f"radiation: the {name.replace(',', '-')} retardation function is left out "
                   f"of the memory (its best state-space fit misses the tolerance: L2 error "
                   f"{pair.get('l2_time', float('nan')):.4f} > "
                   f"{report.get('tol_l2_time', float('nan')):g}{bound}); the run has its "
                   "added mass at infinite frequency but none of its wave damping")
    return out


def hydro_mesh(case, ship: Ship):
    """The hull mesh for the BEM: generated hulls rebuilt with panels of at least L/40 (a few
    hundred to ~2000 wetted panels), a mesh file as it is."""
    from ..geometry.ship import build_hull_mesh

    if case.hull.mesh is not None:
        return ship.hull
    mesh, _ = build_hull_mesh(case, [], panel_size=max(case.hull.panel_size, ship.length / 40.0))
    return mesh if mesh is not None else ship.hull


def prepare(case, ship: Ship, kg: float, *, use_cache: bool = True, progress: bool = False,
            captive: bool = False) -> Prepared:
    """Mass, hull, starting state, radiation, viscous roll damping and floodwater model of one
    loading condition (KG, m)."""
    from ..flooding.model import damaged_water, flooding_model
    from ..hydrodynamics.roll_damping import roll_damping_from_case
    from ..hydrostatics.equilibrium import GM_SEARCH_BELOW, HydrostaticsError, loll_search

    g_body = ship.g(kg)
    from ..hydrostatics.equilibrium import condition

    intact_pose = ship.intact().equilibrium(ship.volume, g_body)
    gm = condition(ship.intact(), ship.volume, g_body, intact_pose).gm_m
    damaged = bool(ship.openings)
    damaged_start = damaged and case.simulation.start == "damaged-equilibrium"
    static = ""
    static_heel = 0.0
    pose = intact_pose
    gm_d = math.nan
    if damaged and ship.flooded_compartments():
        try:
            damaged_hull = ship.damaged()
            dpose = damaged_hull.equilibrium(ship.volume, g_body, start=intact_pose)
            gm_d = condition(damaged_hull, ship.volume, g_body, dpose).gm_m
            if damaged_start:
                pose = _stable(ship, g_body, dpose, gm_d, case.simulation.capsize.roll)
                if pose is None:
                    static, pose = "static", dpose
                    static_heel = _static_heel(ship, damaged_hull, g_body, dpose, gm_d)
        except HydrostaticsError:
            if damaged_start:
                static = "sink" if _sinks(ship, g_body) else "static"
                static_heel = (math.degrees(intact_pose.phi) if static == "sink"
                               else 90.0 * _fall_side(ship, intact_pose))
    if pose is intact_pose and not static and not captive and gm < GM_SEARCH_BELOW:
        # KG above the metacentre, intact start: no angle of loll within the roll criterion
        # is a static capsize, as for the damaged start. (With one, the run starts upright as
        # before and falls off it toward the loll.)
        found = loll_search(ship.intact(), ship.volume, g_body, intact_pose)
        lolls = sorted(found.lolls, key=lambda lo: (round(abs(lo.heel_deg), 6), -lo.heel_deg))
        within = bool(lolls) and abs(lolls[0].heel_deg) <= case.simulation.capsize.roll
        if not within and (lolls or not all(found.restoring)):
            static = "static"
            static_heel = lolls[0].heel_deg if lolls else 90.0 * _fall_side(ship, intact_pose)
    mass = ship.displacement_t * 1000.0
    body = RigidBody(ship.hull.vertices, ship.hull.faces, g_body, mass, ship.radii_of_gyration,
                     ship.rho, ship.gravity)
    hd = case.hydrodynamics
    db = None
    report: dict = {}
    if hd.radiation == "none" or static:
        rad = Radiation()
    else:
        from ..hydrodynamics.database import HydroDatabase, database_for_ship

        if hd.radiation == "capytaine":
            db = database_for_ship(ship, kg, damaged=damaged_start,
                                   panel_size=max(case.hull.panel_size, ship.length / 40.0),
                                   headings_deg=(_heading(case, ship),),
                                   hull_mesh=hydro_mesh(case, ship), use_cache=use_cache,
                                   depth=case.environment.water_depth, progress=progress)
        else:
            db = HydroDatabase.load_netcdf(hd.radiation.file)
        db, rad, report = passive_radiation(db, case.simulation.time_step, use_cache=use_cache)
    # Roll stiffness of the starting condition (damaged GM for a damaged start) sets the
    # critical damping; for GM ≤ 0 its magnitude (GM = 0: 1 cm) keeps the damping defined.
    i44 = mass * ship.radii_of_gyration[0] ** 2 + rad.added_mass_inf[3, 3]
    gm_start = gm_d if (damaged_start and math.isfinite(gm_d)) else gm
    c44 = ship.rho * ship.gravity * ship.volume * max(abs(gm_start), 0.01)
    omega_roll = math.sqrt(c44 / i44)
    roll_info: dict = {"method": hd.roll_damping.kind}
    if hd.roll_damping.kind != "ikeda":
        rdm = roll_damping_from_case(hd.roll_damping, i44_total=i44, c44=c44,
                                     omega_roll=omega_roll, hull_params=None, rho=ship.rho,
                                     g=ship.gravity)
    else:
        rdm, ikeda_report = _ikeda(case, ship, kg, intact_pose, i44, c44, omega_roll)
        roll_info["ikeda_hull"] = ikeda_report.as_dict()
    roll_info.update(b44_linear_Nms=rdm.b1, b44_quadratic_Nms2=rdm.b2,
                     omega_roll_rad_s=omega_roll)
    sim = case.simulation
    settings = Settings(duration=sim.duration, time_step=sim.time_step, ramp=sim.ramp,
                        capsize_roll_deg=sim.capsize.roll,
                        capsize_mean_heel_deg=sim.capsize.mean_heel,
                        capsize_window_s=sim.capsize.mean_heel_window,
                        b44_linear=rdm.b1, b44_quadratic=rdm.b2, captive=captive,
                        spring_period=sim.heading_lines.period,
                        yaw_spring_period=sim.heading_lines.yaw_period,
                        spring_damping=sim.heading_lines.damping,
                        yaw_spring_damping=sim.heading_lines.yaw_damping)
    flooding = None
    heel0 = 0.0
    damage = ""
    if damaged:
        flooding = flooding_model(ship)
        if damaged_start and not static:
            flooding.water0[:] = damaged_water(ship, flooding, kg, pose)
            if abs(math.degrees(pose.phi)) < 0.5:  # upright: 1° toward the damage
                sides = [o.side for o in ship.openings if o.side is not None]
                heel0 = 1.0 if (sides and sides[0] == "starboard") else -1.0
        damage = ",".join(o.name for o in ship.openings if o.side is not None)
    info = {"roll_damping": roll_info,
            "heading_lines": heading_line_coefficients(mass, body.inertia()[2, 2],
                                                       rad.added_mass_inf, settings)}
    return Prepared(body, (pose.z_g, pose.phi, pose.theta), gm, gm_d, rad, db, settings, report,
                    flooding, heel0, static, damage, static_heel, info,
                    radiation_warnings(report))


def _fall_side(ship: Ship, pose) -> float:
    """+1 (starboard) or −1 (port): the side a ship without a stable equilibrium falls to —
    the side it already heels to (beyond 0.5°), else the damage side, else starboard."""
    if abs(math.degrees(pose.phi)) > 0.5:
        return math.copysign(1.0, pose.phi)
    sides = [o.side for o in ship.openings if o.side is not None]
    return -1.0 if (sides and sides[0] == "port") else 1.0


def _static_heel(ship: Ship, hull, g_body: np.ndarray, pose, gm: float) -> float:
    """Signed heel (degrees) a damaged ship with no stable equilibrium within the roll
    criterion reaches: its equilibrium ``pose`` when stable (GM ``gm`` > 0, beyond the
    criterion), else the nearest angle of loll within ±90°, else 90° toward its fall side."""
    from ..hydrostatics.equilibrium import GM_SEARCH_BELOW, HydrostaticsError, loll_search

    if gm >= GM_SEARCH_BELOW:
        return math.degrees(pose.phi)
    try:
        lolls = loll_search(hull, ship.volume, g_body, pose).lolls
    except HydrostaticsError:
        lolls = []
    if lolls:
        return min(lolls, key=lambda lo: (round(abs(lo.heel_deg), 6), -lo.heel_deg)).heel_deg
    return 90.0 * _fall_side(ship, pose)


def _stable(ship: Ship, g_body: np.ndarray, pose, gm: float, limit_deg: float):
    """The stable damaged equilibrium within ±``limit_deg`` of heel, or ``None``.

    An equilibrium with GM < 0 is unstable: the ship lolls to the first heel (toward the side
    it tends to) where GZ turns from negative to positive, found on the damaged GZ curve at
    0.5° steps and refined by the equilibrium solver; none below the limit is a static capsize.
    """
    if gm > 0.0 and abs(math.degrees(pose.phi)) <= limit_deg:
        return pose
    if gm > 0.0:
        return None
    hull = ship.damaged()
    phi0 = math.degrees(pose.phi)
    for sign in (1.0, -1.0):
        heels = [phi0 + sign * 0.5 * k for k in range(1, int(2 * (limit_deg + abs(phi0))) + 1)
                 if abs(phi0 + sign * 0.5 * k) <= limit_deg]
        if not heels:
            continue
        curve = ship.gz(g_body[2], heels, damaged=True)
        for a, b in zip(curve[:-1], curve[1:], strict=True):
            # restoring toward the root from both sides: GZ has the sign of the heel offset
            if sign * a.gz_m < 0.0 <= sign * b.gz_m:
                try:
                    p = hull.equilibrium(ship.volume, g_body,
                                         start=type(pose)(pose.z_g, math.radians(b.heel_deg),
                                                          pose.theta))
                except Exception:  # noqa: BLE001 - no refined root: try the other side
                    break
                if abs(math.degrees(p.phi)) <= limit_deg and sign * (p.phi - pose.phi) > 0:
                    return p
                break
    return None


def _sinks(ship: Ship, g_body: np.ndarray) -> bool:
    """True when even the fully immersed damaged hull displaces less than the ship weighs."""
    from ..hydrostatics.equilibrium import Pose

    deep = Pose(float(g_body[2]) - float(ship.hull.vertices[:, 2].max()) - 1.0, 0.0, 0.0)
    return ship.damaged().integrals(g_body, deep).volume < ship.volume


def _ikeda(case, ship: Ship, kg: float, intact_pose, i44: float, c44: float,
           omega_roll: float):
    """(b1, b2) fitted to Ikeda's estimate with the hull's own main particulars
    (:func:`~shipstab_cli.hydrodynamics.ikeda_hull.ikeda_hull_for_ship`: midship section of
    the mesh at the intact waterline of this KG, the case's ``roll_damping.hull`` overrides and
    ``bilge_keel``), and the report of where they came from. ``i44`` = I44 + A44∞ (kg m²),
    ``c44`` N m/rad, ``omega_roll`` rad/s (the fit's frequency)."""
    from ..hydrodynamics.ikeda_hull import ikeda_hull_for_ship
    from ..hydrodynamics.roll_damping import roll_damping_from_case

    rd = case.hydrodynamics.roll_damping
    report = ikeda_hull_for_ship(ship, kg, pose=intact_pose, overrides=rd.hull,
                                 bilge_keel=rd.bilge_keel)
    model = roll_damping_from_case(rd, i44_total=i44, c44=c44, omega_roll=omega_roll,
                                   hull_params=report.hull, rho=ship.rho, g=ship.gravity)
    return model, report


def _heading(case, ship: Ship) -> float:
    from ..waves.realisation import resolve_heading

    heading = case.seaway.heading if case.seaway is not None else "damage-facing"
    return resolve_heading(heading, ship)


def incident_waves(case, ship: Ship, hs: float | None, tp: float | None, index: int,
                   regular: tuple[float, float] | None = None) -> tuple[Waves, int, list[str]]:
    """The sea of one run: calm, a regular wave (height m, period s) or realisation ``index``.

    Returns (waves, seed, warnings); ``seed`` is the 32-bit state the realisation's
    :class:`numpy.random.SeedSequence` gives (0 for calm or regular seas).
    """
    from ..waves.realisation import make_realisation, realisation_seed

    heading = _heading(case, ship)
    depth = case.environment.water_depth
    if regular is not None:
        return Waves.regular(regular[0], regular[1], heading, ship.gravity), 0, []
    if hs is None or hs == 0.0:
        return Waves.calm(), 0, []
    sw = case.seaway
    spectrum = sw.spectrum if sw is not None else "jonswap"
    gamma = sw.gamma if sw is not None else 3.3
    n = sw.components if sw is not None else 120
    seq = realisation_seed(case.name, hs, tp, index)
    real, warnings = make_realisation(spectrum, hs, tp, gamma, n, seq, heading, depth=depth,
                                      duration=case.simulation.duration, g=ship.gravity)
    seed = int(seq.generate_state(1, dtype=np.uint32)[0])
    return (Waves(np.array(real.omega), np.array(real.amplitude), np.array(real.phase),
                  np.array(real.wavenumber), heading, depth), seed, warnings)


def diffraction_forces(db, waves: Waves) -> np.ndarray | None:
    """Complex force per component, (n, 6), amplitude folded in, from the database (linear
    interpolation in ω of X_D at the run's heading; zero outside the tabulated range)."""
    if db is None or waves.omega.size == 0:
        return None
    b = db.heading_index(waves.heading_deg)
    x = db.diffraction[b]  # (nω, 6)
    out = np.zeros((waves.omega.size, 6), dtype=complex)
    for d in range(6):
        re = np.interp(waves.omega, db.omega, x[:, d].real, left=0.0, right=0.0)
        im = np.interp(waves.omega, db.omega, x[:, d].imag, left=0.0, right=0.0)
        out[:, d] = waves.amplitude * (re + 1j * im)
    return out


def motion_max_abs_roll(series: dict[str, np.ndarray], ramp_s: float,
                        whole_run_deg: float) -> float:
    """The largest |roll| (deg) of the motion: over the recorded samples at t ≥ ``ramp_s``
    (the seaway's ramp-in, s), so that the start heel — the damaged equilibrium plus 1°
    toward the damage (MSC.141(76)) and any ``--initial-heel`` — and its first decay are not
    reported as a response. The record is at most 10 Hz and ends with the final (capsize)
    state. A run that ends before the ramp is over, or a record with no sample after it,
    gives ``whole_run_deg`` (the kernel's maximum over every step from t = 0)."""
    t = series.get("t_s")
    roll = series.get("roll_deg")
    if t is None or roll is None or t.size == 0:
        return whole_run_deg
    after = t >= ramp_s - 1e-9
    if ramp_s <= 0.0 or not after.any() or t[-1] < ramp_s:
        return whole_run_deg
    return float(np.max(np.abs(roll[after])))


def run_case(case, ship: Ship, kg: float, *, hs: float | None = None, tp: float | None = None,
             index: int = 0, regular: tuple[float, float] | None = None,
             initial_heel_deg: float = 0.0, duration: float | None = None,
             captive: bool = False, prepared: Prepared | None = None,
             use_cache: bool = True, deck_snapshots: int = 0) -> tuple[RunResult, dict]:
    """One run and its row (design §7 columns); ``deck_snapshots`` > 0 also records the
    shallow-water rooms' depths (RunResult.deck, :func:`~.model.deck_table`)."""
    prep = prepared or prepare(case, ship, kg, use_cache=use_cache, captive=captive)
    waves, seed, _ = incident_waves(case, ship, hs, tp, index, regular)
    s = prep.settings
    if duration is not None or captive != s.captive:
        s = Settings(**{**s.__dict__, "duration": duration or s.duration, "captive": captive})
    t0 = time.perf_counter()
    if prep.static:  # not integrated: the heel it reaches statically
        res = RunResult("capsize", prep.static, 0.0, abs(prep.static_heel_deg),
                        prep.static_heel_deg,
                        {k: np.zeros(0) for k in ("t_s", "x_m", "y_m", "z_m", "roll_deg",
                                                  "pitch_deg", "yaw_deg", "wave_m")})
    else:
        res = run(prep.body, prep.start, waves, s, prep.radiation,
                  diffraction_forces(prep.database, waves),
                  initial_heel_deg=initial_heel_deg + prep.initial_heel_deg,
                  flooding=prep.flooding, deck_snapshots=deck_snapshots)
    wall = time.perf_counter() - t0
    res.info = prep.info
    res.warnings = list(prep.warnings)
    max_roll = res.max_abs_roll_deg if prep.static else motion_max_abs_roll(
        res.series, s.ramp, res.max_abs_roll_deg)
    water = sum((v for k, v in res.series.items()
                 if k.startswith("water_") and k.endswith("_t")),
                start=np.zeros(res.series["t_s"].size))
    sw = case.seaway
    row = {
        "case": case.name,
        "variant": case.variant_name,
        "damage": prep.damage,
        "kg_m": float(kg),
        "gm_intact_m": float(prep.gm_intact),
        "gm_damaged_m": float(prep.gm_damaged),
        "hs_m": float(regular[0] if regular else (hs or 0.0)),
        "tp_s": float(regular[1] if regular else (tp or 0.0)),
        "gamma": float(sw.gamma if (sw is not None and regular is None) else math.nan),
        "heading_deg": float(waves.heading_deg),
        "realisation": int(index),
        "seed": int(seed),
        "duration_s": float(res.t_end),
        "outcome": res.outcome,
        "capsize_mode": res.capsize_mode,
        "time_to_capsize_s": float(res.time_to_capsize_s),
        "max_abs_roll_deg": float(max_roll),
        "mean_heel_final_deg": float(res.mean_heel_final_deg),
        "max_floodwater_t": float(water.max()) if water.size else 0.0,
        "final_floodwater_t": float(water[-1]) if water.size else 0.0,
        "wall_s": float(wall),
    }
    return res, row
