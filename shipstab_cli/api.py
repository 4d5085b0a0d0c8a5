"""The Python API (design §9): what the ``shipstab`` commands do, for notebooks and scripts.

::

    import shipstab_cli as ss
    case = ss.load_case("cases/roro_ntua.yaml")            # validated; raises CaseError
    h = ss.hydrostatics(case, kg=6.914, damaged=True)      # dict, as `hydrostatics --json`
    row, ts = ss.simulate(case, kg=6.914, hs=2.5, seed=1)  # dict as `simulate --json`, DataFrame
    res = ss.sweep(case, preset="quick", jobs=2, out="out/roro")   # res.runs, .cells, .boundary

The CLI is a thin layer over these functions: ``shipstab hydrostatics --json`` prints
:func:`hydrostatics`'s dict, ``shipstab simulate --json`` :func:`simulate`'s row, ``shipstab
sweep`` runs :func:`sweep`. Units and names are those of the CLI and the tables (design §4,
§7): SI, angles in degrees, masses in tonnes, KG from the baseline.

Errors: bad input raises :class:`~shipstab_cli.case.CaseError` (``.issues``: one
``file:line: path: message`` each, what the CLI prints before exiting with status 2);
:class:`~shipstab_cli.sweep.presets.PresetError`, :class:`~shipstab_cli.sweep.store.StoreError`
(an output directory that cannot be used) and
:class:`~shipstab_cli.sweep.backends.BackendError` for the sweep's other inputs — all
``ValueError`` subclasses. :class:`~shipstab_cli.hydrostatics.equilibrium.HydrostaticsError`
when the hull has no equilibrium at all.

Reading Parquet: :func:`read_table` reads without Arrow's thread pool (``use_threads=False``).
pyarrow 21–26 can abort a script at interpreter exit ("terminate called without an active
exception", SIGABRT, exit status 134) when its scanner threads are still being torn down
(apache/arrow#34314); reading single-threaded avoids it and costs nothing on tables this size.
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:  # pragma: no cover
    import pandas as pd

    from .case.schema import Case
    from .geometry.ship import Ship
    from .sweep.engine import SweepSummary

__all__ = [
    "DEFAULT_HEELS",
    "SweepResult",
    "hydrostatics",
    "load_case",
    "open_sweep",
    "read_table",
    "simulate",
    "sweep",
]

DEFAULT_HEELS: tuple[float, ...] = tuple(float(h) for h in range(0, 65, 5))
"""GZ heel angles of :func:`hydrostatics` (deg): 0, 5, …, 60 (the CLI's ``--heel`` default)."""

# The ship built from each loaded case (id(case) → (case, ship, warnings)), so that the API's
# calls on one case build its meshes once. Entries hold the case itself, so an id is never
# reused while its entry lives; the table is small (one entry per case loaded).
_SHIPS: dict[int, tuple[Any, Any, list[str]]] = {}


# -- cases ------------------------------------------------------------------------------------


def load_case(path: str | os.PathLike[str]) -> Case:
    """Read, validate and build the case file at ``path`` (YAML, design §5).

    Returns the validated :class:`~shipstab_cli.case.schema.Case`; its ship (hull and
    compartment meshes, openings) is built and checked here too, so that every input error the
    CLI reports is raised now: :class:`~shipstab_cli.case.CaseError` with one issue per problem.
    Warnings (e.g. a compartment too deep for the shallow-water model) are in
    :func:`case_warnings`.
    """
    from .case import load_case as _load_yaml

    case = _load_yaml(path)
    _ship(case)
    return case


def _ship(case: Case) -> Ship:
    """The built :class:`~shipstab_cli.geometry.ship.Ship` of ``case`` (built once)."""
    entry = _SHIPS.get(id(case))
    if entry is None or entry[0] is not case:
        from .geometry.ship import build_ship

        ship, warnings = build_ship(case)
        entry = (case, ship, list(warnings))
        _SHIPS[id(case)] = entry
    return entry[1]


def case_warnings(case: Case) -> list[Any]:
    """The warnings of building ``case``'s ship (as the CLI prints them: ``str()`` of each);
    for a case with several ``variants``, those of every variant's ship, each a sentence led
    by ``variant V:``."""
    cases = case.variant_cases()
    if len(cases) == 1:
        _ship(cases[0])
        return list(_SHIPS[id(cases[0])][2])
    out: list[Any] = []
    for c in cases:
        _ship(c)
        out += [f"variant {c.variant_name}: {w}" for w in _SHIPS[id(c)][2]]
    return out


def _case(case: Case | str | os.PathLike[str]) -> Case:
    return case if not isinstance(case, str | os.PathLike) else load_case(case)


# -- hydrostatics -----------------------------------------------------------------------------


def hydrostatics(case: Case | str | os.PathLike[str], kg: float | None = None,
                 damaged: bool = False, heels: Sequence[float] = DEFAULT_HEELS, *,
                 variant: str | None = None) -> dict[str, Any]:
    """Equilibrium, GM and GZ curve of the intact (or ``damaged``) ship at ``kg`` (m above the
    baseline; default the first KG of the case's grid): the dict ``shipstab hydrostatics
    --json`` prints (keys ``displacement_t, draft_m, trim_deg, heel_deg, kb_m, bm_m, kmt_m,
    gm_m, floodwater_t, gz: [{heel_deg, gz_m}]`` and the rest of
    :func:`~shipstab_cli.hydrostatics.summary.hydrostatics_summary`). ``heels`` in degrees,
    starboard down positive.

    ``variant``: one of the case's ``variants`` (``KeyError`` naming them if there is no
    such one). Raises :class:`~shipstab_cli.case.CaseError` when ``damaged`` is asked of a
    case without an opening to the sea.
    """
    from .case import CaseError, Issue
    from .hydrostatics.summary import hydrostatics_summary

    case = _case(case)
    if variant is not None:
        case = case.variant(variant)
    ship = _ship(case)
    kg = float(ship.kg_values[0] if kg is None else kg)
    if damaged and not ship.flooded_compartments():
        raise CaseError([Issue(case.file, None, "openings",
                               "damaged hydrostatics need an opening to the sea; the case has "
                               "none")])
    return hydrostatics_summary(ship, kg, [float(h) for h in heels], damaged=damaged)


# -- one run ----------------------------------------------------------------------------------


def run_one(case: Case, kg: float, *, hs: float | None = None, tp: float | None = None,
            seed: int = 0, regular: tuple[float, float] | None = None,
            initial_heel: float = 0.0, duration: float | None = None, captive: bool = False,
            use_cache: bool = True, progress: bool = False, deck_snapshots: int = 0):
    """One run of ``case`` (the engine of :func:`simulate` and ``shipstab simulate``).

    Returns ``(result, row)``: the :class:`~shipstab_cli.dynamics.model.RunResult` (time
    series as numpy columns, deck snapshots) and the run row (design §7 columns). ``tp``
    defaults to the case's first Tp for ``hs``. Raises
    :class:`~shipstab_cli.case.CaseError` for options the case cannot take.
    """
    from .case import CaseError, Issue
    from .dynamics.simulate import prepare, run_case

    ship = _ship(case)
    if regular is not None and hs is not None:
        raise CaseError([Issue(case.file, None, "", "give either hs (an irregular sea) or "
                               "regular=(height, period), not both")])
    if hs is not None and tp is None:
        if case.seaway is None:
            raise CaseError([Issue(case.file, None, "seaway", "the case has no seaway "
                                   "section; give tp")])
        tp = case.seaway.tp_values(hs)[0]
    if deck_snapshots and not any(c.floodwater == "shallow-water" for c in ship.compartments):
        raise CaseError([Issue(case.file, None, "compartments", "deck snapshots need a "
                               "compartment with floodwater: {model: shallow-water}")])
    prep = prepare(case, ship, kg, use_cache=use_cache, progress=progress, captive=captive)
    return run_case(case, ship, kg, hs=hs, tp=tp, index=seed, regular=regular,
                    initial_heel_deg=initial_heel, duration=duration, captive=captive,
                    prepared=prep, deck_snapshots=deck_snapshots)


def json_row(row: dict[str, Any]) -> dict[str, Any]:
    """A run row with NaN as ``None`` (strict JSON: the row ``simulate --json`` prints)."""
    return {k: (None if isinstance(v, float) and math.isnan(v) else v) for k, v in row.items()}


def _json_safe(value: Any) -> Any:
    """Nested dicts/lists with non-finite floats as ``None`` (strict JSON)."""
    if isinstance(value, dict):
        return {k: _json_safe(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_json_safe(v) for v in value]
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def json_output(row: dict[str, Any], result: Any) -> dict[str, Any]:
    """What ``simulate --json`` prints: the run row (design §7 columns, NaN as ``None``) and,
    under ``"model"``, the run's model constants: ``roll_damping`` (``method``,
    ``b44_linear_Nms``, ``b44_quadratic_Nms2``, ``omega_roll_rad_s`` and for Ikeda the
    ``ikeda_hull`` with the source of each parameter) and ``heading_lines`` (per mode
    ``surge``/``sway``/``yaw``: ``period_s``, ``stiffness`` N/m or N m/rad, ``damping`` N s/m
    or N m s/rad, ``fraction_of_critical``, ``settling_time_s``) and, when there are any,
    ``warnings``: what the run's user should know of the model built (a radiation pair left
    out of the memory: :func:`~shipstab_cli.dynamics.simulate.radiation_warnings`; the CLI
    prints them on stderr too)."""
    model = dict(getattr(result, "info", None) or {})
    if getattr(result, "warnings", None):
        model["warnings"] = list(result.warnings)
    return {**json_row(row), "model": _json_safe(model)}


def simulate(case: Case | str | os.PathLike[str], kg: float, hs: float | None = None,
             tp: float | None = None, seed: int = 0, duration: float | None = None, *,
             regular: tuple[float, float] | None = None, initial_heel: float = 0.0,
             captive: bool = False, use_cache: bool = True, progress: bool = False,
             variant: str | None = None) -> tuple[dict[str, Any], pd.DataFrame]:
    """One run at ``kg`` (m): calm water, realisation ``seed`` of the irregular sea ``hs``
    (m), ``tp`` (s; default the case's first Tp for that Hs), or ``regular=(H, T)`` (m, s).

    The run starts from the case's ``simulation.start`` (damaged equilibrium plus 1° toward
    the damage when it floats upright, MSC.141(76)), ``initial_heel`` (deg) added; it lasts
    ``duration`` s (default the case's). Returns ``(row, series)``: what ``shipstab simulate
    --json`` prints (the design §7 columns, NaN as ``None``, and the run's model constants
    under ``"model"``, :func:`json_output`) and the time series as a DataFrame
    (``t_s``, ``x_m``, ``y_m``, ``z_m`` — the centre of gravity in earth axes, z up from the
    calm surface, ``roll_deg``, ``pitch_deg``, ``yaw_deg``, ``wave_m``, and per flooded room
    ``water_<room>_t`` and its centroid ``water_<room>_{x,y,z}_m`` in body axes), ≤ 10 Hz.
    ``variant``: run one of the case's ``variants`` (the row's ``variant``; the sea is the
    same realisation for every variant).
    """
    import pandas as pd

    case = _case(case)
    if variant is not None:
        case = case.variant(variant)
    res, row = run_one(case, kg, hs=hs, tp=tp, seed=seed, regular=regular,
                       initial_heel=initial_heel, duration=duration, captive=captive,
                       use_cache=use_cache, progress=progress)
    return json_output(row, res), pd.DataFrame(res.series)


# -- sweeps -----------------------------------------------------------------------------------


@dataclass
class SweepResult:
    """A sweep's output directory and its tables (design §7) as DataFrames.

    ``runs``: one row per realisation; ``cells``: one per (variant, KG, Hs, Tp) with
    p(capsize) and its Wilson interval; ``boundary``: one per (variant, Hs, Tp, method) with
    the limiting KG and GM and its ``status``; ``hs_crit``: one per (variant, KG) with the
    critical Hs, s_dyn and the static s (None for a directory written before it existed).
    ``summary``: what the sweep did (None when only read back). Each frame's ``attrs`` hold
    the file's provenance (shipstab version, case SHA-256, settings).
    """

    path: Path
    runs: pd.DataFrame
    cells: pd.DataFrame
    boundary: pd.DataFrame
    summary: SweepSummary | None = None
    warnings: list[str] = field(default_factory=list)
    hs_crit: pd.DataFrame | None = None


def read_table(path: str | os.PathLike[str]) -> pd.DataFrame:
    """A Parquet table written by shipstab as a DataFrame, read single-threaded (module
    docstring: pyarrow's exit abort), with its provenance in ``attrs``."""
    import json

    import pyarrow.parquet as pq

    table = pq.read_table(path, use_threads=False)
    df = table.to_pandas(use_threads=False)
    meta = {k.decode(): v.decode() for k, v in (table.schema.metadata or {}).items()
            if k != b"pandas"}
    for key, value in meta.items():
        if key not in df.attrs:
            try:
                df.attrs[key] = json.loads(value) if key == "settings" else value
            except ValueError:
                df.attrs[key] = value
    return df


def open_sweep(directory: str | os.PathLike[str]) -> SweepResult:
    """The tables of a finished sweep's output directory (``runs``, ``cells``,
    ``boundary.parquet``). Raises ``FileNotFoundError`` naming the missing table."""
    path = Path(directory)
    frames = {}
    for name in ("runs", "cells", "boundary"):
        p = path / f"{name}.parquet"
        if not p.is_file():
            raise FileNotFoundError(f"{path}: no {name}.parquet (not a finished sweep)")
        frames[name] = read_table(p)
    crit = path / "hs_crit.parquet"
    return SweepResult(path, frames["runs"], frames["cells"], frames["boundary"],
                       hs_crit=read_table(crit) if crit.is_file() else None)


def sweep(case: Case | str | os.PathLike[str], preset: str | None = None, jobs: int = 1,
          out: str | os.PathLike[str] | None = None, *, resume: bool = False,
          force: bool = False, adaptive: bool = False, backend: str = "loky",
          scheduler: str | None = None, batch_size: int | None = None,
          progress: str = "quiet", use_cache: bool = True,
          on_start: Callable[[Case, Any], None] | None = None,
          variant: str | Sequence[str] | None = None) -> SweepResult:
    """Run the KG × Hs (× Tp) × realisation matrix of ``case`` into the directory ``out``
    (default ``out/<case name>``) with ``jobs`` worker processes; returns its tables.

    ``preset``: a preset name (``res14``, ``quick``, … in ``configs/``) or a YAML file merged
    into the case (:mod:`~shipstab_cli.sweep.presets`). ``resume``: continue the sweep in
    ``out``; ``force``: replace what ``out`` holds. ``backend``: ``loky`` or ``dask``
    (``scheduler``: a running dask scheduler's address). ``progress``: ``quiet``, ``plain``
    or ``tty`` (lines on stderr). ``on_start(case, preset)`` is called once the output
    directory has passed its checks, before anything is written, with the merged case.
    ``variant``: the name (or names) of the variants to run now (default: every one); the
    tables then hold those and whatever other variants' runs ``out`` already holds, and a
    later sweep with ``resume`` adds the rest. Results depend only on the case, the preset
    and each task's coordinates (not on ``jobs``, the backend, a resume or the variants run
    together).
    """
    from .sweep.engine import SweepOptions, run_sweep
    from .sweep.presets import apply_preset, load_preset
    from .sweep.store import OutputDir

    if resume and force:
        raise ValueError("give either resume (continue the sweep in out) or force (start "
                         "again), not both")
    case = _case(case)
    chosen = load_preset(preset) if preset is not None else None
    merged = apply_preset(case, chosen)
    if merged.seaway is None:
        from .case import CaseError, Issue

        raise CaseError([Issue(case.file, None, "seaway", "the case has no seaway section; a "
                               "sweep needs seaway.hs (or a preset that gives it)")])
    wanted = None if variant is None else ((variant,) if isinstance(variant, str)
                                           else tuple(variant))
    if wanted is not None:
        from .case import CaseError, Issue

        known = merged.variant_names()
        unknown = [v for v in wanted if v not in known]
        if unknown:
            raise CaseError([Issue(case.file, case.line_of("variants"), "variants",
                                   f"no variant {', '.join(map(repr, unknown))} (variants: "
                                   f"{', '.join(known)})")])
    ships = {c.variant_name: _ship(c) for c in merged.variant_cases()
             if wanted is None or c.variant_name in wanted}
    if backend == "loky" and scheduler is not None:
        raise ValueError("a scheduler address is for backend 'dask'")
    target = OutputDir(out if out is not None else Path("out") / merged.name)
    options = SweepOptions(jobs=jobs, backend=backend, scheduler=scheduler, adaptive=adaptive,
                           resume=resume, force=force, batch_size=batch_size,
                           progress=progress, use_cache=use_cache, variants=wanted)
    summary = run_sweep(merged, ships, target, options, chosen,
                        (lambda: on_start(merged, chosen)) if on_start is not None else None)
    result = open_sweep(target.path)
    result.summary = summary
    result.warnings = list(case_warnings(merged)) + list(summary.warnings)
    return result
