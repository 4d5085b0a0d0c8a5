"""The sweep: tasks → batches → workers → part files → runs / cells / boundary tables.

:func:`run_sweep` is what ``shipstab sweep`` calls. Design §2: the resolved case goes to the
workers (:mod:`.worker`), each finished batch lands in a part file at once (:mod:`.store`), and
the tables are assembled from the part files at the end, sorted by task coordinates, so an
interrupted sweep resumed with ``resume=True`` ends with the same tables as one that was not.

Settings that do not change any result (jobs, backend, batch size, progress) are not part of
the resolved settings, so -j 1, -j 2 and dask give identical files, and a sweep may be resumed
with other jobs or another backend.
"""

from __future__ import annotations

import contextlib
import hashlib
import math
import time
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from .. import __version__
from ..results.hs_crit import hs_crit_table
from ..results.parquet_io import write_table_atomic
from ..results.schema import RUN_KEY, settings_json
from ..results.stats import boundary_table, cell_table
from .adaptive import SeriesPlan
from .backends import Executor, WorkerLostError, make_executor
from .progress import Progress
from .store import OutputDir, StoreError, sort_unique
from .tasks import Task, auto_batch_size, make_batches, series_of, sweep_tasks, task_key
from .worker import WorkerSpec, run_batch, warm

__all__ = ["SweepOptions", "SweepSummary", "SweepWorkerError", "SweepWriteError",
           "gm_function", "resolved_settings", "run_sweep", "static_s_function",
           "table_metadata", "write_results"]


@dataclass
class SweepOptions:
    """How to run a sweep (none of it changes the results)."""

    jobs: int = 1
    backend: str = "loky"
    scheduler: str | None = None
    adaptive: bool = False
    resume: bool = False
    force: bool = False
    batch_size: int | None = None
    progress: str = "plain"  # tty | plain | quiet
    use_cache: bool = True
    variants: tuple[str, ...] | None = None  # the variants to run now (None: every one)


@dataclass
class SweepSummary:
    """What a sweep did."""

    n_tasks: int
    n_grid: int
    n_run: int
    n_resumed: int
    n_capsize: int
    n_diverged: int
    wall_s: float
    boundary: dict[str, np.ndarray]
    warnings: list[str] = field(default_factory=list)
    hs_crit: dict[str, np.ndarray] = field(default_factory=dict)


def resolved_settings(case: Any, preset: Any, adaptive: bool) -> dict[str, Any]:
    """The settings every table carries: the merged case, the preset, the task grid (and,
    for a case with ``variants``, each variant's grid). Which variants a sweep runs now
    (``--variant``) is not a setting: a sweep of one variant may be resumed with the rest."""
    dump = case.model_dump(mode="json")
    if not case.variants:
        dump.pop("variants", None)  # the settings (and their hash) of a case as before variants
    sweep: dict[str, Any] = {"mode": "adaptive" if adaptive else "grid",
                             "kg_m": [float(k) for k in case.loading.kg],
                             "series": [list(s) for s in series_of(case)],
                             "realisations": case.simulation.realisations}
    if case.variants:
        sweep["variants"] = [{"name": c.variant_name, "kg_m": [float(k) for k in c.loading.kg],
                              "series": [list(s) for s in series_of(c)],
                              "realisations": c.simulation.realisations}
                             for c in case.variant_cases()]
    return {
        "case": dump,
        "case_file": str(case.source_path),
        "preset": None if preset is None else {"name": preset.name, "path": str(preset.path),
                                               "data": preset.data},
        "sweep": sweep,
    }


def settings_hash(settings: dict[str, Any]) -> str:
    """SHA-256 of what decides the results: the merged case and the sweep grid (not where the
    case file or preset file lie)."""
    core = {"case": settings["case"], "sweep": settings["sweep"]}
    return hashlib.sha256(settings_json(core).encode()).hexdigest()


def table_metadata(case: Any, settings: dict[str, Any], table: str) -> dict[str, Any]:
    """Parquet key-value metadata of a table (design §7)."""
    return {"shipstab_version": __version__, "case_sha256": case.sha256,
            "case_name": case.name, "settings": settings_json(settings),
            "settings_sha256": settings_hash(settings), "table": table}


def gm_function(ship: Any) -> Callable[[float, bool], float]:
    """GM (m) of the intact or damaged ship at a KG, from the hydrostatics (NaN without a
    damaged condition)."""
    has_damage = bool(ship.flooded_compartments())

    def gm(kg: float, damaged: bool) -> float:
        if damaged and not has_damage:
            return math.nan
        return float(ship.condition(kg, damaged=damaged).gm_m)

    return gm


def static_s_function(ship: Any) -> Callable[[float], float]:
    """The SOLAS 2009 s of the ship's damage at a KG, from its damaged GZ curve
    (:func:`~shipstab_cli.post_pro.static_criteria.ship_s_factor`; NaN without damage)."""
    from ..post_pro.static_criteria import ship_s_factor

    def s(kg: float) -> float:
        return ship_s_factor(ship, kg)

    return s


def write_results(out: OutputDir, runs: dict[str, np.ndarray],
                  metadata: Callable[[str], dict[str, Any]],
                  gm: Any, s_static: Any = None
                  ) -> tuple[dict[str, np.ndarray], dict[str, np.ndarray]]:
    """Write the runs, cells, boundary and hs_crit tables; returns the boundary and hs_crit
    columns. ``gm`` / ``s_static``: a function (or a mapping variant -> function) giving GM
    at a KG (see :func:`gm_function`) / the static SOLAS s at a KG."""
    cells = cell_table(runs)
    boundary = boundary_table(runs, cells, gm=gm)
    crit = hs_crit_table(runs, s_static=s_static)
    write_table_atomic(runs, out.path / "runs.parquet", metadata("runs"))
    write_table_atomic(cells, out.path / "cells.parquet", metadata("cells"))
    write_table_atomic(boundary, out.path / "boundary.parquet", metadata("boundary"))
    write_table_atomic(crit, out.path / "hs_crit.parquet", metadata("hs_crit"))
    return boundary, crit


Key = tuple[str, float, float, float, int]


def _keys(columns: dict[str, np.ndarray]) -> set[Key]:
    cols = [columns[k].tolist() for k in RUN_KEY]
    return {(str(v), a, b, c, int(d)) for v, a, b, c, d in zip(*cols, strict=True)}


class _Runner:
    """Runs task lists through one executor, writing part files and counting progress."""

    def __init__(self, case: Any, out: OutputDir, options: SweepOptions, spec: WorkerSpec,
                 metadata: dict[str, Any], progress: Progress, executor: Executor | None):
        self.case, self.out, self.options, self.spec = case, out, options, spec
        self.metadata = metadata
        self.progress = progress
        self.executor = executor
        self.warned: list[str] = []
        self.warm_kgs: set[tuple[str, float]] = set()
        self.several = len(case.variant_cases()) > 1
        self.n_run = 0

    def _executor(self) -> Executor:
        if self.executor is None:
            o = self.options
            self.executor = make_executor(o.backend, o.jobs, o.scheduler)
        return self.executor

    def close(self, kill: bool = False) -> None:
        if self.executor is not None:
            self.executor.close(kill=kill)
            self.executor = None

    def _warn(self, text: str) -> None:
        self.warned.append(text)
        self.progress.message(f"warning: {text}")

    def _warm(self, kgs: Iterable[tuple[str, float]]) -> None:
        """Prepare each new (variant, KG) once, in parallel, before its runs: the workers then
        load the Capytaine databases from the disk cache instead of all computing the same
        one."""
        new = sorted(set(kgs) - self.warm_kgs)
        ex = self._executor()
        capytaine = any(c.hydrodynamics.radiation == "capytaine"
                        for c in self.case.variant_cases())
        if not new or not capytaine or ex.jobs < 2:
            return
        self.progress.message(f"preparing {len(new)} loading condition(s) (hydrostatics, "
                              "hydrodynamic databases) ...")
        # The first KG alone: KGs whose equilibria agree share one database (one BEM run per
        # case pose), so the others then mostly load it from the cache instead of all solving
        # the same problem at once.
        for group in (new[:1], new[1:]):
            for res in ex.map_unordered(warm, self.spec, group):
                self.warm_kgs.add((res.variant, res.kg))
                if not res.error:
                    who = f"variant {res.variant}, " if self.several else ""
                    self.progress.message(f"  {who}KG {res.kg:g} m ready in "
                                          f"{res.seconds:.1f} s")

    def run(self, tasks: list[Task]) -> list[dict[str, Any]]:
        """Run ``tasks``, writing each batch's rows to a part file as it finishes. An adaptive
        sweep gets back the rows' coordinates and outcomes (its plans need them); a grid sweep
        gets ``[]`` and keeps nothing per row here (its tables are read from the part files)."""
        if not tasks:
            return []
        ex = self._executor()
        self._warm((t.variant, t.kg) for t in tasks)
        sim = self.case.simulation
        size = self.options.batch_size or auto_batch_size(len(tasks), ex.jobs, sim.duration,
                                                          sim.time_step)
        rows: list[dict[str, Any]] = []
        keep_rows = self.options.adaptive
        self.progress.start_runs()
        for res in ex.map_unordered(run_batch, self.spec, make_batches(
                tasks, size, 1 if self.options.batch_size else ex.jobs)):
            self.out.write_part(res.rows, self.metadata)
            self.n_run += len(res.rows)
            for w in res.warnings:
                if w not in self.warned:
                    self._warn(w)
            if keep_rows:
                rows.extend({k: r[k] for k in ("variant", "kg_m", "hs_m", "tp_s",
                                               "realisation", "outcome")} for r in res.rows)
            self.progress.add(len(res.rows), sum(r["outcome"] == "capsize" for r in res.rows),
                              [r["wall_s"] for r in res.rows])
        return rows


class SweepWriteError(StoreError):
    """A write into the output directory failed mid-sweep (no space, no permission, a
    read-only or vanished directory). ``path`` is what could not be written, ``reason`` the
    system's words; every batch finished before is kept, and a resume continues."""

    def __init__(self, directory: Path, path: str, reason: str):
        self.directory, self.path, self.reason = directory, path, reason
        super().__init__(f"{directory}: cannot write {path} ({reason}); the runs finished so "
                         "far are kept: free the space or fix the permission, then resume "
                         "the sweep")


class SweepWorkerError(RuntimeError):
    """A worker process died mid-sweep; the batches finished before it are kept."""

    def __init__(self, directory: Path, reason: str, batches: list[Any]):
        self.directory, self.reason, self.batches = directory, reason, batches
        what = "; ".join(_describe_batch(b) for b in batches[:4]) + (
            f"; and {len(batches) - 4} more batch(es)" if len(batches) > 4 else "")
        super().__init__(f"{directory}: a worker process died ({reason}) while running or "
                         f"holding: {what}. The batches finished before are kept; resume the "
                         "sweep to run the rest")


def _describe_batch(batch: Any) -> str:
    tasks = getattr(batch, "tasks", [])
    if not tasks:
        return str(batch)
    seas = sorted({(t.hs, t.tp) for t in tasks})
    sea = ", ".join(f"Hs {h:g} m Tp {p:.3g} s" for h, p in seas[:2]) + (
        ", ..." if len(seas) > 2 else "")
    return f"KG {tasks[0].kg:g} m, {sea}, {len(tasks)} run(s)"


def run_sweep(case: Any, ship: Any, out: OutputDir, options: SweepOptions,
              preset: Any = None, announce: Callable[[], None] | None = None) -> SweepSummary:
    """Run (or resume) the sweep of ``case`` into ``out``, holding the directory's lock
    (:mod:`~shipstab_cli.sweep.lock`) throughout; ``announce()`` is called once the output
    directory has passed its checks, before anything is written.

    Raises :class:`~shipstab_cli.sweep.store.StoreError` before writing anything if the
    directory cannot be used (another sweep running there among the reasons),
    :class:`~shipstab_cli.sweep.backends.BackendError` if the backend cannot start,
    :class:`SweepWriteError` when a write fails mid-sweep and :class:`SweepWorkerError` when a
    worker process dies (both keep the finished batches for a resume); ``KeyboardInterrupt``
    kills the workers at once and leaves the finished part files for a resume.
    """
    from .lock import DirectoryBusyError, hold

    created = not out.path.exists()
    if not created and not out.path.is_dir():
        raise StoreError(f"{out.path}: exists and is not a directory")
    try:
        out.path.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise StoreError(f"{out.path}: cannot create the output directory "
                         f"({exc.strerror or exc})") from None
    try:
        with hold(out.path) as claim:
            return _run_sweep(case, ship, out, options, preset, announce, claim)
    except DirectoryBusyError as exc:
        raise StoreError(str(exc)) from None
    except OSError as exc:
        where = exc.filename or "the results"
        raise SweepWriteError(out.path, str(where), exc.strerror or str(exc)) from None
    except WorkerLostError as exc:
        raise SweepWorkerError(out.path, exc.reason, exc.in_flight) from None
    finally:
        _tidy_new_directory(out.path, created)


def _tidy_new_directory(path: Path, created: bool) -> None:
    """Remove a directory this sweep created if it holds nothing but the lock file (the
    sweep stopped before writing anything)."""
    from .lock import LOCK_NAME

    if not created:
        return
    with contextlib.suppress(OSError):
        if {p.name for p in path.iterdir()} <= {LOCK_NAME}:
            (path / LOCK_NAME).unlink(missing_ok=True)
            path.rmdir()


def _ship_map(case: Any, ship: Any) -> dict[str, Any]:
    """Each variant's ship: ``ship`` may be a mapping variant -> ship, or the ship of a case
    with one variant; missing ones are built here."""
    from ..geometry.ship import build_ship

    given = dict(ship) if isinstance(ship, dict) else {}
    cases = case.variant_cases()
    if not isinstance(ship, dict) and ship is not None:
        given[cases[0].variant_name] = ship
    for c in cases:
        if c.variant_name not in given:
            given[c.variant_name], _ = build_ship(c)
    return given


def _run_sweep(case: Any, ship: Any, out: OutputDir, options: SweepOptions,
               preset: Any, announce: Callable[[], None] | None,
               claim: Callable[[], Any]) -> SweepSummary:
    t0 = time.perf_counter()
    settings = resolved_settings(case, preset, options.adaptive)
    shash = settings_hash(settings)
    keep = out.check(case.name, case.sha256, shash, resume=options.resume, force=options.force)
    cases = case.variant_cases()
    chosen = [c for c in cases if options.variants is None
              or c.variant_name in options.variants]
    full_grid = sweep_tasks(cases)
    grid = full_grid if len(chosen) == len(cases) else sweep_tasks(chosen)
    rejected: list[str] = []  # files set aside by finished_rows (unreadable, not this sweep's)
    done = out.finished_rows(case.sha256, shash, rejected) if keep else None
    done_keys = _keys(done) if done is not None else set()
    grid_keys = {task_key(t) for t in grid}
    n_resumed = len(done_keys & grid_keys)
    n_done_caps = 0
    if done is not None:
        caps = done["outcome"] == "capsize"
        n_done_caps = sum(1 for k, c in zip(_key_list(done), caps.tolist(), strict=True)
                          if c and k in grid_keys)
    pending = [t for t in grid if task_key(t) not in done_keys]
    # the backend starts (or fails, as bad input) before anything is written
    executor = (make_executor(options.backend, options.jobs, options.scheduler)
                if options.adaptive or pending else None)
    claim()  # the checks passed: this sweep now names itself in the lock file
    if announce is not None:
        announce()
    manifest = {"shipstab_version": __version__, "case_name": case.name,
                "case_sha256": case.sha256, "case_file": str(case.source_path),
                "settings_sha256": shash, "settings": settings, "state": "running",
                "n_grid_tasks": len(full_grid)}
    if case.variants:
        manifest["variants_run"] = [c.variant_name for c in chosen]
    try:
        out.start(manifest, keep=keep)
    except BaseException:
        if executor is not None:
            executor.close()
        raise
    meta = table_metadata(case, settings, "runs")
    progress = Progress(len(grid), done=n_resumed, capsizes=n_done_caps,
                        mode=options.progress,
                        label="runs" if not options.adaptive else "runs of the full grid",
                        eta=not options.adaptive,
                        workers=executor.jobs if executor is not None else options.jobs)
    if n_resumed:
        progress.message(f"resuming: {n_resumed} run(s) already done in {out.path}")
    spec = WorkerSpec(shash, case, options.use_cache)
    runner = _Runner(case, out, options, spec, meta, progress, executor)
    for text in rejected:
        runner._warn(text)  # printed through progress, and in SweepSummary.warnings
    try:
        if options.adaptive:
            plans = [SeriesPlan(c.loading.kg, hs, tp, c.simulation.realisations,
                                c.variant_name)
                     for c in chosen for hs, tp in series_of(c)]
            by_series = {(p.variant, p.hs, p.tp): p for p in plans}

            def feed(rows: Iterable[dict[str, Any]]) -> None:
                for r in rows:
                    p = by_series.get((str(r["variant"]), r["hs_m"], r["tp_s"]))
                    if p is not None:
                        p.record(r["kg_m"], int(r["realisation"]), r["outcome"])

            if done is not None:
                feed(_rows(done))
            while True:
                need = sorted({t for p in plans for t in p.next_tasks()
                               if task_key(t) not in done_keys}, key=task_key)
                if not need:
                    break
                rows = runner.run(need)
                done_keys |= {(str(r["variant"]), r["kg_m"], r["hs_m"], r["tp_s"],
                               int(r["realisation"])) for r in rows}
                feed(rows)
            task_keys = None
        else:
            runner.run(pending)
            task_keys = {task_key(t) for t in full_grid}
    except BaseException:
        runner.close(kill=True)  # interrupted or failed: stop the workers now
        raise
    finally:
        runner.close()
        progress.close()
    rejected.clear()
    runs = out.finished_rows(case.sha256, shash, rejected, rerun=False)
    for text in rejected:
        runner._warn(text)
    if task_keys is not None:
        mask = np.fromiter((k in task_keys for k in _key_list(runs)), dtype=bool,
                           count=len(runs["kg_m"]))
        if not mask.all():  # rows of tasks not in the grid: drop them (no copy otherwise)
            runs = sort_unique({k: v[mask] for k, v in runs.items()})
    ships = _ship_map(case, ship)
    boundary, crit = write_results(
        out, runs, lambda t: table_metadata(case, settings, t),
        {name: gm_function(sh) for name, sh in ships.items()},
        {name: static_s_function(sh) for name, sh in ships.items()})
    out.remove_parts()
    manifest.update(state="complete", n_tasks=int(len(runs["kg_m"])))
    out.write_manifest(manifest)
    outcome = runs["outcome"]
    return SweepSummary(n_tasks=int(len(outcome)), n_grid=len(grid), n_run=runner.n_run,
                        n_resumed=n_resumed, n_capsize=int(np.sum(outcome == "capsize")),
                        n_diverged=int(np.sum(outcome == "diverged")),
                        wall_s=time.perf_counter() - t0, boundary=boundary,
                        warnings=runner.warned, hs_crit=crit)


def _key_list(columns: dict[str, np.ndarray]) -> Iterable[Key]:
    """The task coordinates of each row, in row order (as :func:`_keys` makes them)."""
    cols = [columns[k].tolist() for k in RUN_KEY]
    return ((str(v), a, b, c, int(d)) for v, a, b, c, d in zip(*cols, strict=True))


def _rows(columns: dict[str, np.ndarray]) -> Iterable[dict[str, Any]]:
    names = ("variant", "kg_m", "hs_m", "tp_s", "realisation", "outcome")
    for values in zip(*(columns[n].tolist() for n in names), strict=True):
        yield dict(zip(names, values, strict=True))
