"""The task matrix of a sweep: variant × KG × Hs × Tp × realisation, and its batches.

A task is identified by its coordinates ``(variant, kg, hs, tp, realisation)`` alone
(:func:`task_key`); its sea is fixed by (case name, hs, tp, realisation)
(:func:`shipstab_cli.waves.realisation.realisation_seed`) -- not by the variant: every variant
of a case keeps the case's name and so meets the same seas, and a variant's task gives the
same row as the same task of a case file holding the variant's merged keys. A task gives the
same row whatever worker, batch, order or job count runs it. Tasks sort by their
coordinates, and so do the rows of ``runs.parquet``.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from typing import NamedTuple

__all__ = ["Batch", "Task", "auto_batch_size", "make_batches", "series_of", "sweep_tasks",
           "task_key", "task_matrix"]

_MAX_BATCH = 64
_STEPS_PER_BATCH = 200_000  # ~ a minute of kernel time at a few thousand steps per second


class Task(NamedTuple):
    """One run of a sweep: KG (m), Hs (m), Tp (s), realisation index, and the variant's name
    (the case name for a case without variants; "" when it does not matter)."""

    kg: float
    hs: float
    tp: float
    realisation: int
    variant: str = ""


def task_key(task: Task) -> tuple[str, float, float, float, int]:
    """The coordinates a task is known and sorted by, in the order of
    :data:`~shipstab_cli.results.schema.RUN_KEY`: (variant, kg, hs, tp, realisation)."""
    return (task.variant, task.kg, task.hs, task.tp, task.realisation)


class Batch(NamedTuple):
    """Tasks of one (variant, KG) run together by one worker (one ``prepare`` for all)."""

    kg: float
    tasks: tuple[Task, ...]
    variant: str = ""


def series_of(case) -> list[tuple[float, float]]:
    """The (Hs, Tp) pairs of the case's seaway, sorted."""
    sw = case.seaway
    return sorted({(float(hs), float(tp)) for hs in sw.hs for tp in sw.tp_values(hs)})


def task_matrix(case, kgs: Iterable[float] | None = None,
                realisations: int | None = None) -> list[Task]:
    """Every task of the full grid, sorted: ``case.loading.kg`` (or ``kgs``) × the (Hs, Tp)
    pairs × realisations ``0 .. n-1`` (``simulation.realisations`` unless given)."""
    n = case.simulation.realisations if realisations is None else realisations
    grid = case.loading.kg if kgs is None else kgs
    name = case.variant_name
    return sorted((Task(float(kg), hs, tp, r, name) for kg in grid
                   for hs, tp in series_of(case) for r in range(n)), key=task_key)


def sweep_tasks(cases: Iterable) -> list[Task]:
    """Every task of every variant case in ``cases`` (each with its own grid), sorted."""
    return sorted((t for c in cases for t in task_matrix(c)), key=task_key)


def auto_batch_size(n_tasks: int, jobs: int, duration: float, time_step: float) -> int:
    """Tasks per batch: enough batches to keep ``jobs`` workers busy (≥ 4 each), none with
    more than ~2e5 integration steps (so a crash loses little), at most 64."""
    steps = max(duration / time_step, 1.0)
    by_time = max(1, int(_STEPS_PER_BATCH // steps))
    by_count = max(1, math.ceil(n_tasks / (4 * max(jobs, 1))))
    return max(1, min(_MAX_BATCH, by_time, by_count))


def make_batches(tasks: Iterable[Task], size: int, jobs: int = 1) -> list[Batch]:
    """Group sorted tasks by (variant, KG), then cut each group into batches of at most
    ``size``.

    With ``jobs`` ≥ 2 workers the batches shrink toward the end (guided self-scheduling,
    Polychronopoulos & Kuck 1987): each takes at most ⌈R / (2 jobs)⌉ of the R tasks not yet
    batched, so the last batches are single runs and no worker is left waiting for another's
    long last batch (the res14 sweep's 280 runs on 2 workers: batches of 22 down to 1). Which
    batch a task lands in does not change its result (a run depends on its coordinates only).
    """
    by_kg: dict[tuple[str, float], list[Task]] = {}
    for t in sorted(tasks, key=task_key):
        by_kg.setdefault((t.variant, t.kg), []).append(t)
    remaining = sum(len(g) for g in by_kg.values())
    out = []
    for (variant, kg), group in by_kg.items():
        i = 0
        while i < len(group):
            n = size if jobs < 2 else max(1, min(size, math.ceil(remaining / (2 * jobs))))
            batch = tuple(group[i:i + n])
            out.append(Batch(kg, batch, variant))
            i += n
            remaining -= len(batch)
    return out
