"""The ``shipstab`` command line: parse, call, print. No physics here.

Input problems print one line each on stderr (``file:line: yaml.path: message``) and exit
with status 2, without a traceback and without writing anything.
"""

from __future__ import annotations

import contextlib
import functools
import gc
import json
import math
import sys
from collections.abc import Callable, Iterator
from typing import Any

import click

from . import __version__

EXIT_INPUT = 2


def _fail(lines: list[str]) -> None:
    for line in lines:
        click.echo(line, err=True)
    sys.exit(EXIT_INPUT)


_HELD = [0, True]  # depth of _collector_held, and whether the collector ran before it


@contextlib.contextmanager
def _collector_held() -> Iterator[None]:
    """Hold the cyclic garbage collector off while a command starts, then freeze what the
    start-up built.

    The start-up (numpy, numba and its type registries, scipy, the case schema's validators,
    the kernels from numba's cache: ~10⁶ objects, next to none of them garbage) ran ~300
    collections that traversed them again and again: 150–200 ms of a ~1-s ``shipstab
    simulate`` on the 2-core CI machine (timed with ``gc.callbacks``, 2026-12-22). On leaving
    the outermost hold, what was built goes to the permanent generation (``gc.freeze``), so
    that the rest of the command's collections traverse only what it makes, and the collector
    is enabled again if it was. Re-entrant; the time loop itself allocates no Python objects.
    Called in-process (``CliRunner``, a notebook calling :func:`main`), the freeze also keeps
    whatever cyclic garbage the caller held at that moment: harmless for a command's process,
    a little memory for a long-lived caller.
    """
    if _HELD[0] == 0:
        _HELD[1] = gc.isenabled()
        gc.disable()
    _HELD[0] += 1
    try:
        yield
    finally:
        _HELD[0] -= 1
        if _HELD[0] == 0:
            gc.freeze()
            if _HELD[1]:
                gc.enable()


def _held(command: Callable[..., None]) -> Callable[..., None]:
    """Run a one-shot command (one case, one run or table) under :func:`_collector_held`,
    its imports included. Not the sweeps: their parent process lives on for hours."""
    @functools.wraps(command)
    def run(*args: Any, **kwargs: Any) -> None:
        with _collector_held():
            command(*args, **kwargs)
    return run


def _load(case_path: str, variant: str | None = None):
    """Load and build a case -- or its variant ``variant`` -- (through the API, so that the
    ship is built once); on bad input print every problem and exit 2."""
    from .api import _ship, case_warnings, load_case
    from .case import CaseError

    try:
        case = load_case(case_path)
    except CaseError as exc:
        _fail([str(i) for i in exc.issues])
    if variant is not None:
        try:
            case = case.variant(variant)
        except KeyError as exc:
            _fail([f"{case_path}: --variant: {exc.args[0]}"])
    for w in case_warnings(case):
        click.echo(f"warning: {w}", err=True)
    return case, _ship(case)


def _parse_heels(text: str) -> list[float]:
    try:
        return [float(t) for t in text.split(",") if t.strip()]
    except ValueError:
        raise click.BadParameter(
            f"expected comma-separated angles in degrees (got {text!r})"
        ) from None


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, prog_name="shipstab")
def main() -> None:
    """shipstab: Res.14 / MSC.141(76) survival of damaged ships in beam seas."""
    import logging

    # Log to stderr before any library sets up its own handler (Capytaine would install one
    # on stdout), so that stdout carries only results (e.g. ``--json``).
    if not logging.root.handlers:
        logging.basicConfig(stream=sys.stderr, level=logging.WARNING,
                            format="%(levelname)s %(name)s: %(message)s")
    logging.getLogger("capytaine").setLevel(logging.ERROR)
    _freeze_at_exit()


_FREEZE_REGISTERED = False


def _freeze_at_exit() -> None:
    """Spare the command's exit the interpreter's last garbage collections.

    A ``shipstab simulate`` ends with ~10⁶ objects alive (numba's type registries, the case
    schema's validators, scipy), and the collections the interpreter runs while it shuts down
    traverse them all: 0.3–0.4 s of a 1.5-s command on the 2-core CI machine. Moving them to
    the permanent generation (``gc.freeze``) in an exit handler skips that; the modules are
    still torn down and every file is already closed (outputs are written atomically before
    the command returns), so only the traversal goes. Registered once per process.
    """
    global _FREEZE_REGISTERED
    if not _FREEZE_REGISTERED:
        import atexit
        import gc

        atexit.register(gc.freeze)
        _FREEZE_REGISTERED = True


@main.command()
@click.argument("case_file", metavar="CASE")
@click.option("--preset", default=None, metavar="res14|quick|demo|FILE",
              help="Also merge this sweep preset and print the matrix the sweep would run.")
@_held
def validate(case_file: str, preset: str | None) -> None:
    """Check a case file and print a short summary (or every error, exit status 2)."""
    case, ship = _load(case_file)
    chosen = None
    if preset is not None:
        from .sweep.presets import PresetError, apply_preset, grid_changes, load_preset

        try:
            chosen = load_preset(preset)
            merged = apply_preset(case, chosen)
        except PresetError as exc:
            _fail(exc.lines)
        for line in grid_changes(case, chosen):
            click.echo(f"note: {line}", err=True)
        case = merged
    h = case.hull
    kind = next(k for k in ("box", "wigley", "parametric", "offsets", "mesh")
                if getattr(h, k) is not None)
    click.echo(f"{case_file}: valid (schema_version {case.schema_version})"
               + (f", with preset {chosen.name} ({chosen.path})" if chosen else ""))
    click.echo(f"  case          {case.name}")
    click.echo(f"  hull          {kind}, {ship.hull.n_faces} triangles, "
               f"L {ship.length:.2f} m, B(wl) {ship.breadth:.2f} m, depth {ship.depth:.2f} m")
    click.echo(f"  displacement  {ship.displacement_t:.2f} t at draft {ship.design_draft:.3f} m, "
               f"LCG {ship.lcg:.3f} m")
    flooded = {c.name for c in ship.flooded_compartments()}
    click.echo(f"  compartments  {len(ship.compartments)}")
    for c in ship.compartments:
        tag = "  open to the sea" if c.name in flooded else ""
        click.echo(f"    {c.name:<20s} {c.volume():9.1f} m3  permeability {c.permeability:.2f}"
                   f"{tag}")
    click.echo(f"  openings      {len(ship.openings)}")
    for o in ship.openings:
        what = "joins" if o.side is None else f"{o.side}, opens"
        click.echo(f"    {o.name:<20s} {o.kind:<9s} {o.area():7.2f} m2  {what} "
                   + ", ".join(o.connects))
    kgs = list(case.loading.kg)
    click.echo(f"  KG grid       {len(kgs)} values: " + ", ".join(f"{k:g}" for k in kgs) + " m")
    if case.seaway is not None:
        from .sweep.tasks import series_of

        series = series_of(case)
        hs = case.seaway.hs
        n_runs = len(kgs) * len(series) * case.simulation.realisations
        click.echo(f"  Hs grid       {len(hs)} values: " + ", ".join(f"{h:g}" for h in hs)
                   + f" m; {len(series)} (Hs, Tp) pairs: "
                   + ", ".join(f"({h:g}, {t:.3g})" for h, t in series))
        sim = case.simulation
        click.echo(f"  runs          {n_runs} = {len(kgs)} KG x {len(series)} (Hs, Tp) x "
                   f"{sim.realisations} realisations, {sim.duration:g} s each "
                   f"({n_runs * sim.duration / 3600.0:.1f} h simulated)")
        click.echo("  start         damaged equilibrium, + 1 deg of heel toward the damage "
                   "when it floats upright (MSC.141(76))"
                   if sim.start == "damaged-equilibrium" and ship.flooded_compartments()
                   else "  start         the intact equilibrium" + (
                       "; the damage opens at t = 0" if ship.flooded_compartments() else
                       " (no opening to the sea)"))
    if case.variants:
        _echo_variants(case)


def _echo_variants(case) -> None:
    """One line per variant of ``case``: its ship, KG grid and runs (``validate``)."""
    from .api import _ship
    from .sweep.tasks import task_matrix

    cases = case.variant_cases()
    total = 0
    click.echo(f"  variants      {len(cases)} (each the case with its keys deep-merged in; "
               "one sweep runs them all)")
    for c in cases:
        sh = _ship(c)
        n = len(task_matrix(c)) if c.seaway is not None else 0
        total += n
        flooded = ", ".join(x.name for x in sh.flooded_compartments()) or "none"
        click.echo(f"    {c.variant_name:<14s} {sh.displacement_t:9.1f} t, draft "
                   f"{sh.design_draft:.3f} m, KG {', '.join(f'{k:g}' for k in c.loading.kg)} m, "
                   f"{n} runs; open to the sea: {flooded}")
    click.echo(f"  runs, all variants  {total}")


@main.command()
@click.argument("case_file", metavar="CASE")
@click.option("--kg", type=float, default=None,
              help="Vertical centre of gravity above the baseline, m (default: first of the grid).")
@click.option("--damaged", is_flag=True, help="Compartments cut by openings open to the sea.")
@click.option("--heel", "heel_text", default="0,5,10,15,20,25,30,35,40,45,50,55,60",
              show_default=True, help="GZ heel angles, degrees, comma-separated.")
@click.option("--json", "as_json", is_flag=True, help="Print one JSON object on stdout.")
@click.option("--plot", "plot_path", default=None, metavar="PNG",
              help="Also write the intact and damaged GZ curves (0-90 deg) to this PNG.")
@click.option("--variant", default=None, metavar="NAME",
              help="One of the case's variants (default: the case itself).")
@_held
def hydrostatics(case_file: str, kg: float | None, damaged: bool, heel_text: str,
                 as_json: bool, plot_path: str | None, variant: str | None) -> None:
    """Equilibrium, GM and GZ curve of the intact or damaged ship; with KG above the
    metacentre, the angle of loll (or that there is no stable equilibrium)."""
    from .hydrostatics.equilibrium import HydrostaticsError
    from .hydrostatics.summary import hydrostatics_summary, summary_lines

    heels = _parse_heels(heel_text)
    case, ship = _load(case_file, variant)
    kg = ship.kg_values[0] if kg is None else kg
    if damaged and not ship.flooded_compartments():
        _fail([f"{case_file}: openings: --damaged needs an opening to the sea; the case has "
               "none"])
    try:
        result = hydrostatics_summary(ship, kg, heels, damaged=damaged)
        if plot_path is not None:
            from .report.figures import plot_gz

            click.echo(f"wrote {plot_gz(ship, kg, plot_path)}", err=True)
    except HydrostaticsError as exc:
        what = "damaged" if damaged else "intact"
        click.echo(f"{case_file}: no {what} equilibrium at KG {kg:g} m: {exc}", err=True)
        sys.exit(1)
    if as_json:
        click.echo(json.dumps(result, allow_nan=False))
        return
    what = "damaged (" + ", ".join(c.name for c in ship.flooded_compartments()) + " open)" \
        if damaged else "intact"
    who = f"{case.name}, variant {case.variant_name}" if variant else case.name
    click.echo(f"{who}: {what}, KG {kg:g} m")
    for line in summary_lines(result):
        click.echo(line)


@main.command()
@click.argument("case_file", metavar="CASE")
@click.option("--hs", type=click.FloatRange(min=0.0, min_open=True), required=True,
              help="Significant wave height, m (wave height H for a regular sea).")
@click.option("--tp", type=click.FloatRange(min=0.0, min_open=True), default=None,
              help="Peak period, s (default: the case's first tp for this Hs).")
@click.option("--seed", type=click.IntRange(min=0), required=True,
              help="Realisation index N: the sea that realisation N of the sweep meets.")
@click.option("--duration", type=click.FloatRange(min=0.0, min_open=True), default=None,
              help="Record length, s (default: the case's simulation.duration).")
@click.option("--dt", type=click.FloatRange(min=0.0, min_open=True), default=0.1,
              show_default=True, help="Sampling interval, s.")
@click.option("--method", type=click.Choice(["randomised", "randomised-equal-width", "equal-energy",
                                              "equal-spacing"]),
              default="randomised", show_default=True, help="Placement of the frequencies.")
@click.option("-o", "--output", "output", required=True, metavar="FILE",
              help="Parquet file to write (columns t_s, eta_m).")
@_held
def seaway(case_file: str, hs: float, tp: float | None, seed: int, duration: float | None,
           dt: float, method: str, output: str) -> None:
    """Write one realisation's wave elevation at the ship's origin and check its moments."""
    import math
    from pathlib import Path

    import numpy as np

    from .results.parquet_io import write_table_atomic
    from .waves import spectra
    from .waves.realisation import make_realisation, realisation_seed, resolve_heading

    case, ship = _load(case_file)
    sw = case.seaway
    if sw is None and tp is None:
        _fail([f"{case_file}: seaway: the case has no seaway section; give both --hs and --tp "
               "(then JONSWAP gamma 3.3, 120 components, damage-facing)"])
    if tp is None:
        tp = sw.tp_values(hs)[0]
    spectrum, gamma, n, heading = ("jonswap", 3.3, 120, "damage-facing") if sw is None else (
        sw.spectrum, sw.gamma, sw.components, sw.heading)
    duration = case.simulation.duration if duration is None else duration
    if dt >= duration:
        _fail([f"--dt {dt:g} s must be shorter than the duration {duration:g} s"])
    out = Path(output)
    if out.is_dir():
        _fail([f"{output}: is a directory; give a file name for the Parquet output"])
    env = case.environment
    beta = resolve_heading(heading, ship)
    real, warnings = make_realisation(
        spectrum, hs, tp, gamma, n, realisation_seed(case.name, hs, tp, seed), beta,
        depth=env.water_depth, duration=duration, method=method, g=env.gravity)
    for w in warnings:
        click.echo(f"warning: {w}", err=True)
    t = np.arange(int(math.floor(duration / dt + 1e-9)) + 1) * dt
    eta = real.elevation_series(t)
    settings = {"case": case.name, "spectrum": spectrum, "hs_m": hs, "tp_s": tp, "gamma": gamma,
                "components": n, "heading_deg": beta,
                "water_depth_m": env.water_depth if math.isfinite(env.water_depth) else "inf",
                "gravity": env.gravity, "realisation": seed, "duration_s": duration, "dt_s": dt,
                "method": method, "x_m": 0.0, "y_m": 0.0}
    meta = {"shipstab_version": __version__, "case_sha256": case.sha256,
            "settings": json.dumps(settings)}
    try:
        out.parent.mkdir(parents=True, exist_ok=True)
        write_table_atomic({"t_s": t, "eta_m": eta}, out, meta)
    except OSError as exc:
        _fail([f"{output}: cannot write the output: {exc.strerror or exc}"])
    m = real.moments((0, 1, 2))
    rows = [("m0 (m2)", m[0]), ("m1 (m2 rad/s)", m[1]), ("m2 (m2 rad2/s2)", m[2]),
            ("Hs = 4 sqrt(m0) (m)", 4.0 * math.sqrt(m[0])), ("Tp (s)", real.peak_period()),
            ("Tz = 2 pi sqrt(m0/m2) (s)", 2.0 * math.pi * math.sqrt(m[0] / m[2]))]
    target: list[float | None] = [None] * len(rows)
    if spectrum != "regular":
        c = spectra.moments(spectrum, hs, tp, gamma, orders=(0, 1, 2))
        target = [c[0], c[1], c[2], 4.0 * math.sqrt(c[0]), tp, spectra.t_m02(c[0], c[2])]
    click.echo(f"{case.name}: {spectrum} Hs {hs:g} m, Tp {tp:g} s, heading {beta:g} deg, "
               f"realisation {seed}, {real.n_components} components ({method})")
    click.echo(f"  {'':<26s}{'components':>12s}{'target':>12s}{'diff %':>9s}")
    for (name, value), ref in zip(rows, target, strict=True):
        tail = "" if ref is None else f"{ref:12.5g}{100.0 * (value / ref - 1.0):9.3f}"
        click.echo(f"  {name:<26s}{value:12.5g}{tail}")
    hs_ts = 4.0 * float(np.std(eta))
    ref_hs = 4.0 * math.sqrt(m[0])
    click.echo(f"  {'Hs = 4 std(eta) (m)':<26s}{hs_ts:12.5g}{'':12s}"
               f"{100.0 * (hs_ts / ref_hs - 1.0):9.3f}  (vs the components)")
    click.echo(f"  wrote {output}: {t.size} samples, dt {dt:g} s, eta at x = y = 0")


@main.command()
@click.argument("case_file", metavar="CASE")
@click.option("--kg", type=click.FloatRange(min=0.0, min_open=True), required=True,
              help="Vertical centre of gravity above the baseline, m.")
@click.option("--hs", type=click.FloatRange(min=0.0, min_open=True), default=None,
              help="Significant wave height, m (irregular sea; calm water without it).")
@click.option("--tp", type=click.FloatRange(min=0.0, min_open=True), default=None,
              help="Peak period, s (default: the case's first tp for this Hs).")
@click.option("--seed", type=click.IntRange(min=0), default=0, show_default=True,
              help="Realisation index N (the sea of realisation N of a sweep).")
@click.option("--regular-height", type=click.FloatRange(min=0.0, min_open=True), default=None,
              help="Regular wave height H, m (with --period).")
@click.option("--period", type=click.FloatRange(min=0.0, min_open=True), default=None,
              help="Regular wave period, s.")
@click.option("--initial-heel", type=float, default=0.0, show_default=True,
              help="Heel added at t = 0 to the start (the damaged equilibrium plus 1 deg "
                   "toward the damage, MSC.141), degrees, starboard down +.")
@click.option("--duration", type=click.FloatRange(min=0.0, min_open=True), default=None,
              help="Simulated time, s (default: the case's simulation.duration).")
@click.option("--captive", is_flag=True, help="Hold the ship at its initial position.")
@click.option("--timeseries", default=None, metavar="FILE",
              help="Write the time series (<= 10 Hz) to this Parquet file.")
@click.option("--deck-snapshots", default=None, metavar="FILE",
              help="Write the water depth over every shallow-water room at the largest roll, "
                   "at the end and at 4 evenly spaced instants to this Parquet file "
                   "(columns: instant, t_s, roll_deg, room, i, j, x_m, y_m, floor_z_m, "
                   "depth_m; body axes, m).")
@click.option("--json", "as_json", is_flag=True,
              help="Print the run row as one JSON object, with the run's roll damping and "
                   "heading-line constants under \"model\".")
@click.option("--no-cache", is_flag=True, help="Recompute the hydrodynamic database.")
@click.option("--variant", default=None, metavar="NAME",
              help="One of the case's variants (default: the case itself).")
@_held
def simulate(case_file: str, kg: float, hs: float | None, tp: float | None, seed: int,
             regular_height: float | None, period: float | None, initial_heel: float,
             duration: float | None, captive: bool, timeseries: str | None,
             deck_snapshots: str | None, as_json: bool, no_cache: bool,
             variant: str | None) -> None:
    """Integrate one run in calm water, a regular or an irregular sea (damaged when the case
    has openings: flooding from its simulation.start).

    \b
    Start: with simulation.start: damaged-equilibrium (the default) the run starts from the
    damaged equilibrium (floodwater in the rooms open to the sea) plus 1 deg of heel toward
    the damage when that equilibrium is upright, as MSC.141(76) asks; --initial-heel adds to
    that. With start: intact, from the intact equilibrium, the damage opening at t = 0.
    \b
    Output: max |roll| is that of the motion after the ramp-in (t >= simulation.ramp), so the
    start heel itself is not counted; z_m (heave) is the height of the centre of gravity
    above the calm-water surface (earth axes, m).
    """
    from pathlib import Path

    from .api import json_output, run_one
    from .case import CaseError
    from .hydrostatics.equilibrium import HydrostaticsError

    if (regular_height is None) != (period is None):
        _fail(["--regular-height and --period go together"])
    if regular_height is not None and hs is not None:
        _fail(["give either --hs (irregular sea) or --regular-height/--period, not both"])
    for out in (timeseries, deck_snapshots):
        if out is not None and Path(out).is_dir():
            _fail([f"{out}: is a directory; give a file name for the Parquet output"])
    case, ship = _load(case_file, variant)
    regular = (regular_height, period) if regular_height is not None else None
    try:
        res, row = run_one(case, kg, hs=hs, tp=tp, seed=seed, regular=regular,
                           initial_heel=initial_heel, duration=duration, captive=captive,
                           use_cache=not no_cache, progress=True,
                           deck_snapshots=4 if deck_snapshots else 0)
    except CaseError as exc:
        _fail([f"{case_file}: {i.path + ': ' if i.path else ''}{i.message}"
               for i in exc.issues])
    except HydrostaticsError as exc:
        click.echo(f"{case_file}: no equilibrium at KG {kg:g} m: {exc}", err=True)
        sys.exit(1)
    for w in res.warnings:
        click.echo(f"warning: {w}", err=True)
    sim = case.simulation
    meta = {"shipstab_version": __version__, "case_sha256": case.sha256,
            "settings": json.dumps({k: v for k, v in row.items() if k != "wall_s"}),
            "capsize": json.dumps({"roll_deg": sim.capsize.roll,
                                   "mean_heel_deg": sim.capsize.mean_heel,
                                   "window_s": sim.capsize.mean_heel_window}),
            "columns": "t_s time; x_m, y_m, z_m centre of gravity in earth axes (z_m: height "
                       "above the calm-water surface); roll/pitch/yaw_deg; wave_m incident "
                       "wave at G; water_<room>_t floodwater (t), water_<room>_x/y/z_m its "
                       "centroid in body axes (from AP, centreline, baseline)"}
    if timeseries is not None or deck_snapshots is not None:
        # pyarrow only when a table is written: its import is a tenth of the start-up
        from .results.parquet_io import write_table_atomic
    if deck_snapshots is not None and res.deck is not None:
        try:
            Path(deck_snapshots).parent.mkdir(parents=True, exist_ok=True)
            write_table_atomic(res.deck, deck_snapshots, meta)
        except OSError as exc:
            _fail([f"{deck_snapshots}: cannot write the output: {exc.strerror or exc}"])
    if timeseries is not None:
        if deck_snapshots is not None and res.deck is not None:
            meta = {**meta, "deck_snapshots": str(Path(deck_snapshots).resolve())}
        try:
            Path(timeseries).parent.mkdir(parents=True, exist_ok=True)
            write_table_atomic(res.series, timeseries, meta)
        except OSError as exc:
            _fail([f"{timeseries}: cannot write the output: {exc.strerror or exc}"])
    if as_json:
        click.echo(json.dumps(json_output(row, res), allow_nan=False))
        return
    tp = row["tp_s"]
    sea = ("calm water" if hs is None and regular is None else
           f"regular H {regular[0]:g} m, T {regular[1]:g} s" if regular else
           f"Hs {hs:g} m, Tp {tp:g} s, realisation {seed}")
    gm = f"GM {row['gm_intact_m']:.3f} m intact"
    if row["damage"] and math.isfinite(row["gm_damaged_m"]):
        gm += f", {row['gm_damaged_m']:.3f} m damaged"
    elif row["damage"]:
        gm += ", no damaged equilibrium"
    click.echo(f"{case.name}: KG {kg:g} m ({gm}), {sea}, heading {row['heading_deg']:g} deg")
    what = row["outcome"] + (f" ({row['capsize_mode']}) at {row['time_to_capsize_s']:.1f} s"
                             if row["outcome"] == "capsize" else "")
    click.echo(f"  outcome            {what}")
    if row["capsize_mode"] in ("static", "sink"):
        click.echo("  simulated          not integrated (static capsize: no stable "
                   "equilibrium to start from)")
    else:
        click.echo(f"  simulated          {row['duration_s']:.1f} s in {row['wall_s']:.2f} s "
                   f"wall ({row['duration_s'] / max(row['wall_s'], 1e-9):.0f}x real time)")
    for name, key in (("max |roll|", "max_abs_roll_deg"),
                      ("mean heel (final)", "mean_heel_final_deg")):
        v = row[key]
        click.echo(f"  {name:<19s}{v:.2f} deg" if math.isfinite(v) else f"  {name:<19s}–")
    if timeseries is not None:
        click.echo(f"  wrote {timeseries}: {res.series['t_s'].size} rows")
    if deck_snapshots is not None and res.deck is not None:
        n = len(set(res.deck["instant"].tolist()))
        click.echo(f"  wrote {deck_snapshots}: {n} instants of the shallow-water deck")


from .report.commands import compare, plot, report  # noqa: E402

main.add_command(plot)
main.add_command(report)
main.add_command(compare)

from .sweep.commands import boundary, export, sweep  # noqa: E402

main.add_command(sweep)
main.add_command(boundary)
main.add_command(export)


if __name__ == "__main__":  # pragma: no cover
    main()
