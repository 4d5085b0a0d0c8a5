"""What runs in a worker process: batches of tasks of one (variant, KG).

Each worker process keeps, per sweep (``WorkerSpec.token``), the built ship of each variant
(built when its first batch comes) and the last few
:class:`~shipstab_cli.dynamics.simulate.Prepared` loading conditions keyed by (variant, KG),
so that ``prepare`` (hydrostatics, maybe a Capytaine database) runs once per (worker, variant,
KG) and numba
compiles once per worker (its ``cache=True`` makes later processes load from disk). Workers
return only the rows (design §7 columns), never time series, so memory stays flat.

A loading condition that cannot be prepared, or a run that raises, gives ``diverged`` rows
(never counted as survive or capsize) and a warning that names the KG and the error.
"""

from __future__ import annotations

import contextlib
import math
import multiprocessing
import os
import signal
import threading
import time
from collections import OrderedDict
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .tasks import Batch, Task

__all__ = ["BatchResult", "WarmResult", "WorkerSpec", "run_batch", "warm", "watch_parent"]

_PREPARED_KEEP = 8


@dataclass(frozen=True)
class WorkerSpec:
    """What a worker needs: the resolved case (its :meth:`~shipstab_cli.case.Case.
    variant_cases` are the variants a task may name) and a token naming the sweep."""

    token: str
    case: Any
    use_cache: bool = True


@dataclass
class BatchResult:
    """Rows of a batch, warnings, and where the time went (s)."""

    kg: float
    rows: list[dict[str, Any]]
    warnings: list[str] = field(default_factory=list)
    prepare_s: float = 0.0
    run_s: float = 0.0


@dataclass
class WarmResult:
    """A loading condition prepared ahead of the runs (fills the on-disk database cache)."""

    kg: float
    seconds: float
    error: str = ""
    variant: str = ""


class _State:
    def __init__(self, spec: WorkerSpec):
        self.token = spec.token
        self.cases = {c.variant_name: c for c in spec.case.variant_cases()}
        self.default = spec.case.variant_cases()[0].variant_name
        self.use_cache = spec.use_cache
        self.ships: dict[str, Any] = {}
        self.prepared: OrderedDict[tuple[str, float], tuple[Any, str]] = OrderedDict()

    def case(self, variant: str) -> Any:
        """The case of ``variant`` ("" = the first)."""
        return self.cases[variant or self.default]

    def ship(self, variant: str) -> Any:
        """The ship of ``variant``, built on first use."""
        name = variant or self.default
        if name not in self.ships:
            from ..geometry.ship import build_ship

            self.ships[name], _ = build_ship(self.cases[name])
        return self.ships[name]

    def prepare(self, variant: str, kg: float) -> tuple[Any, str]:
        """(Prepared or None, error text) for (variant, KG), from the cache or computed."""
        key = (variant or self.default, kg)
        if key in self.prepared:
            self.prepared.move_to_end(key)
            return self.prepared[key]
        from ..dynamics.simulate import prepare

        try:
            value: tuple[Any, str] = (prepare(self.case(variant), self.ship(variant), kg,
                                              use_cache=self.use_cache), "")
        except Exception as exc:  # noqa: BLE001 - reported as diverged runs with a warning
            value = (None, f"{type(exc).__name__}: {exc}")
        finally:
            if multiprocessing.parent_process() is not None:
                # a worker process: its BEM solve's processes are done with (a worker that
                # leaves with them still idle waits for them: bem.stop_processes)
                from ..hydrodynamics.bem import stop_processes

                stop_processes()
        self.prepared[key] = value
        while len(self.prepared) > _PREPARED_KEEP:
            self.prepared.popitem(last=False)
        return value


_STATE: _State | None = None
_LOCK = threading.Lock()


def _state(spec: WorkerSpec) -> _State:
    global _STATE
    if _STATE is None or _STATE.token != spec.token:
        _STATE = None  # free the previous sweep's ship first
        _STATE = _State(spec)
    return _STATE


def _diverged_row(state: _State, task: Task) -> dict[str, Any]:
    """The row of a task that could not be run: outcome ``diverged``."""
    from ..waves.realisation import realisation_seed, resolve_heading

    case, ship = state.case(task.variant), state.ship(task.variant)
    try:
        gm = float(ship.condition(task.kg).gm_m)
    except Exception:  # noqa: BLE001 - no intact equilibrium either
        gm = math.nan
    seed = realisation_seed(case.name, task.hs, task.tp, task.realisation)
    nan = math.nan
    return {
        "case": case.name, "variant": case.variant_name,
        "damage": ",".join(o.name for o in ship.openings
                                              if o.side is not None),
        "kg_m": task.kg, "gm_intact_m": gm, "gm_damaged_m": nan, "hs_m": task.hs,
        "tp_s": task.tp, "gamma": float(case.seaway.gamma),
        "heading_deg": float(resolve_heading(case.seaway.heading, ship)),
        "realisation": task.realisation,
        "seed": int(seed.generate_state(1, dtype=np.uint32)[0]), "duration_s": 0.0,
        "outcome": "diverged", "capsize_mode": "", "time_to_capsize_s": nan,
        "max_abs_roll_deg": nan, "mean_heel_final_deg": nan, "max_floodwater_t": nan,
        "final_floodwater_t": nan, "wall_s": 0.0,
    }


def _who(variant: str, state: _State) -> str:
    """``variant V, `` for the warnings of a case with several variants, else ""."""
    return f"variant {variant}, " if variant and len(state.cases) > 1 else ""


def run_batch(spec: WorkerSpec, batch: Batch) -> BatchResult:
    """Run every task of ``batch`` (one variant and KG) and return their rows in task
    order."""
    from ..dynamics.simulate import run_case

    with _LOCK:
        state = _state(spec)
        t0 = time.perf_counter()
        prepared, error = state.prepare(batch.variant, batch.kg)
        case, ship = state.case(batch.variant), state.ship(batch.variant)
        who = _who(batch.variant, state)
        t1 = time.perf_counter()
        result = BatchResult(batch.kg, [], prepare_s=t1 - t0)
        if prepared is None:
            result.warnings.append(f"{who}KG {batch.kg:g} m: cannot prepare the loading "
                                   f"condition ({error}); its runs are reported as diverged")
        else:
            result.warnings += [f"{who}KG {batch.kg:g} m: {w}" for w in prepared.warnings]
        for task in batch.tasks:
            if prepared is None:
                result.rows.append(_diverged_row(state, task))
                continue
            try:
                _, row = run_case(case, ship, task.kg, hs=task.hs, tp=task.tp,
                                  index=task.realisation, prepared=prepared)
            except Exception as exc:  # noqa: BLE001 - one failed run must not end the sweep
                result.warnings.append(
                    f"{who}KG {task.kg:g} m, Hs {task.hs:g} m, Tp {task.tp:g} s, realisation "
                    f"{task.realisation}: the run failed ({type(exc).__name__}: {exc}); "
                    "reported as diverged")
                row = _diverged_row(state, task)
            result.rows.append(row)
        result.run_s = time.perf_counter() - t1
    return result


def warm(spec: WorkerSpec, kg: float | tuple[str, float]) -> WarmResult:
    """Prepare KG (or (variant, KG)) in this worker (and so fill the on-disk hydrodynamic
    database cache)."""
    variant, value = kg if isinstance(kg, tuple) else ("", kg)
    with _LOCK:
        t0 = time.perf_counter()
        _, error = _state(spec).prepare(variant, value)
        return WarmResult(value, time.perf_counter() - t0, error, variant)


# -- the end of the sweep's main process ends its workers --------------------------------------

WATCH_INTERVAL_S = 0.5
"""How often a worker looks whether the sweep's main process is still there (s)."""


def _alive(pid: int) -> bool:
    """True while process ``pid`` runs (a zombie — dead, not yet reaped — counts as gone)."""
    try:
        with open(f"/proc/{pid}/stat", "rb") as fh:
            state = fh.read().rsplit(b")", 1)[1].split()[0]
        return state not in (b"Z", b"X")
    except FileNotFoundError:
        return False
    except (OSError, IndexError):  # no /proc (not Linux): ask the kernel
        try:
            os.kill(pid, 0)
        except ProcessLookupError:
            return False
        except PermissionError:
            return True
        return True


def watch_parent(main_pid: int, end_parent: bool = False) -> None:
    """Start (once per process) a daemon thread that ends this worker when the sweep's main
    process ``main_pid`` is gone — killed with SIGKILL it cannot stop its workers itself, and
    idle loky or dask workers would otherwise linger for minutes, holding their memory.

    ``end_parent``: also end this process's parent first (a dask nanny, which would otherwise
    restart the worker). Checks every :data:`WATCH_INTERVAL_S`.
    """
    global _WATCHING
    with _LOCK_WATCH:
        if _WATCHING:
            return
        _WATCHING = True
    parent = os.getppid()

    def main_alive() -> bool:
        # a loky worker is the main process's child: its parent changes the moment the main
        # process dies (before anyone reaps it); a dask worker's parent is its nanny
        if parent == main_pid and os.getppid() != main_pid:
            return False
        return _alive(main_pid)

    def watch() -> None:
        while main_alive():
            time.sleep(WATCH_INTERVAL_S)
        if end_parent and parent not in (main_pid, 1):
            with contextlib.suppress(OSError):
                os.kill(parent, signal.SIGKILL)
        os._exit(70)  # EX_SOFTWARE: the sweep it served is gone

    threading.Thread(target=watch, name="shipstab-parent-watch", daemon=True).start()


_WATCHING = False
_LOCK_WATCH = threading.Lock()
