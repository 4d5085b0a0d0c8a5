"""Where batches run: joblib's loky process pool, or a dask.distributed cluster.

Both give :meth:`Executor.map_unordered`: call ``fn(spec, item)`` for every item and yield the
results as they finish (so the caller can write each batch's part file at once). The pool (or
the dask client) lives as long as the executor, so workers, their numba code and their
prepared loading conditions are reused across calls (the rounds of an adaptive sweep).

* ``loky``: loky's ``ProcessPoolExecutor(max_workers=jobs)`` (the pool joblib uses), items
  submitted lazily (two per worker ahead), joblib's thread limits in the workers, a watchdog
  in each worker that ends it when this process dies. ``jobs == 1`` runs in this process.
* ``dask``: ``dask.distributed.Client(address)`` for an existing scheduler, or a
  ``LocalCluster(n_workers=jobs, threads_per_worker=1, processes=True)`` started (and closed)
  here. The spec is scattered to every worker once; each item is one future. Workers must
  import the same shipstab version, and see the case's files (mesh, netCDF) at the same paths.
"""

from __future__ import annotations

import logging
import os
import warnings
from abc import ABC, abstractmethod
from collections.abc import Callable, Iterable, Iterator
from typing import Any

__all__ = ["BackendError", "DaskExecutor", "Executor", "LokyExecutor", "WorkerLostError",
           "make_executor"]


# loky retires a worker that grew by more than ~300 MB between tasks (its leak guard) — the
# one that solved a Capytaine database — and warns from its manager thread; the tasks it held
# go to the other workers and nothing is lost, so the warning would only alarm.
warnings.filterwarnings("ignore", message="A worker stopped while some jobs",
                        category=UserWarning)


class BackendError(RuntimeError):
    """The backend cannot be started (dask missing, scheduler unreachable, ...)."""


class Executor(ABC):
    """Runs ``fn(spec, item)`` over items; results in completion order."""

    jobs: int = 1

    @abstractmethod
    def map_unordered(self, fn: Callable[[Any, Any], Any], spec: Any,
                      items: Iterable[Any]) -> Iterator[Any]:
        """Yield ``fn(spec, item)`` for every item, as each finishes."""

    def close(self, kill: bool = False) -> None:  # noqa: B027 - no-op: not every backend
        """Stop the workers this executor started (``kill``: at once, after an interrupt)."""

    def __enter__(self) -> Executor:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


class WorkerLostError(RuntimeError):
    """A worker process died mid-batch (killed by the OOM killer or a signal, a segfault).

    ``in_flight`` are the items (batches) that were running or queued when it died; every
    batch that had finished before is kept by the caller.
    """

    def __init__(self, reason: str, in_flight: list[Any]):
        self.reason = reason
        self.in_flight = in_flight
        super().__init__(reason)


def _worker_env(jobs: int) -> dict[str, str]:
    """Thread limits for the worker processes: cpu_count // jobs threads for OpenMP, BLAS and
    the rest (joblib's loky defaults, so the numbers — a Capytaine solve — do not change)."""
    from joblib import cpu_count

    try:
        from joblib._parallel_backends import LokyBackend

        names = list(LokyBackend.MAX_NUM_THREADS_VARS)
    except (ImportError, AttributeError):  # pragma: no cover - a joblib without it
        names = ["OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS",
                 "BLIS_NUM_THREADS", "VECLIB_MAXIMUM_THREADS", "NUMBA_NUM_THREADS",
                 "NUMEXPR_NUM_THREADS"]
    default = str(max(cpu_count() // jobs, 1))
    env = {name: os.environ.get(name, default) for name in names}
    env.setdefault("ENABLE_IPC", os.environ.get("ENABLE_IPC", "1"))
    return env


class LokyExecutor(Executor):
    """loky's process pool (``jobs`` processes; in this process for ``jobs == 1``).

    Items are submitted lazily, two per worker ahead. Each worker runs
    :func:`~shipstab_cli.sweep.worker.watch_parent` first: it exits within a second of this
    process's death, however that came (SIGKILL included). :meth:`close` after an interrupt
    kills the workers at once; a worker that dies mid-batch raises :class:`WorkerLostError`.
    """

    def __init__(self, jobs: int):
        self.jobs = jobs
        self._pool: Any = None
        if jobs > 1:
            from joblib.externals.loky import ProcessPoolExecutor

            from .worker import watch_parent

            self._pool = ProcessPoolExecutor(max_workers=jobs, initializer=watch_parent,
                                             initargs=(os.getpid(), False),
                                             env=_worker_env(jobs))

    def map_unordered(self, fn: Callable[[Any, Any], Any], spec: Any,
                      items: Iterable[Any]) -> Iterator[Any]:
        if self._pool is None:
            for item in items:
                yield fn(spec, item)
            return
        from concurrent.futures import FIRST_COMPLETED, wait

        from joblib.externals.loky.process_executor import BrokenProcessPool

        todo = iter(items)
        pending: dict[Any, Any] = {}

        def top_up() -> None:
            while len(pending) < 2 * self.jobs:
                item = next(todo, _END)
                if item is _END:
                    return
                try:
                    pending[self._pool.submit(fn, spec, item)] = item
                except BrokenProcessPool as exc:  # a worker died before its future told
                    lost = [*pending.values(), item]
                    pending.clear()
                    raise WorkerLostError(_first_line(exc), lost) from None

        try:
            top_up()
            while pending:
                done, _ = wait(list(pending), return_when=FIRST_COMPLETED)
                for future in done:
                    item = pending.pop(future)
                    try:
                        result = future.result()
                    except BrokenProcessPool as exc:
                        lost = [item, *pending.values()]
                        pending.clear()
                        raise WorkerLostError(_first_line(exc), lost) from None
                    yield result
                top_up()
        finally:
            for future in pending:
                future.cancel()

    def close(self, kill: bool = False) -> None:
        if self._pool is not None:
            self._pool.shutdown(wait=True, kill_workers=kill)
            self._pool = None


_END = object()


def _first_line(exc: BaseException) -> str:
    text = " ".join(str(exc).split())
    return text or type(exc).__name__


class DaskExecutor(Executor):
    """dask.distributed futures on an existing scheduler or a LocalCluster started here."""

    def __init__(self, jobs: int, scheduler: str | None = None):
        try:
            from distributed import Client, LocalCluster
        except ImportError:
            raise BackendError("--backend dask needs dask.distributed: "
                               "pip install 'shipstab-cli[dask]'") from None
        self._cluster = None
        # the scheduler of a LocalCluster lives in this process: keep its INFO chatter out of
        # the progress output (errors still show)
        logging.getLogger("distributed").setLevel(logging.ERROR)
        try:
            if scheduler is None:
                self._cluster = LocalCluster(n_workers=jobs, threads_per_worker=1,
                                             processes=True, dashboard_address=None,
                                             silence_logs=logging.ERROR)
                self._client = Client(self._cluster)
            else:
                self._client = Client(scheduler, timeout="20s")
        except (OSError, TimeoutError, ValueError) as exc:
            self.close()
            where = f"the dask scheduler at {scheduler}" if scheduler else "a dask LocalCluster"
            raise BackendError(f"cannot connect to {where}: {exc}") from None
        if self._cluster is not None:
            # workers of our own LocalCluster end with this process (SIGKILL included);
            # those of an external scheduler are not ours to stop
            from .dask_plugin import ParentWatch

            self._client.register_plugin(ParentWatch(os.getpid()), name="shipstab-watch")
        self.jobs = max(1, sum(self._client.nthreads().values()))
        self._spec_key: Any = None
        self._spec_future: Any = None

    def map_unordered(self, fn: Callable[[Any, Any], Any], spec: Any,
                      items: Iterable[Any]) -> Iterator[Any]:
        from distributed import as_completed

        if self._spec_key is not getattr(spec, "token", spec):
            self._spec_future = self._client.scatter(spec, broadcast=True, hash=False)
            self._spec_key = getattr(spec, "token", spec)
        pending = {self._client.submit(fn, self._spec_future, item, pure=False)
                   for item in items}
        try:
            for future in as_completed(list(pending)):
                pending.discard(future)
                yield future.result()
        finally:
            for future in pending:
                future.cancel()
            pending.clear()

    def close(self, kill: bool = False) -> None:
        client = getattr(self, "_client", None)
        if client is not None:
            client.close()
        if self._cluster is not None:
            self._cluster.close()
            self._cluster = None


def make_executor(backend: str, jobs: int, scheduler: str | None = None) -> Executor:
    """An executor for ``backend`` (``loky`` or ``dask``)."""
    if backend == "dask":
        return DaskExecutor(jobs, scheduler)
    if backend == "loky":
        return LokyExecutor(jobs)
    raise BackendError(f"unknown backend {backend!r} (expected loky or dask)")
