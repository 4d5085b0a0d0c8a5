"""Where batches run: joblib's loky process pool, or a dask.distributed cluster.

Both give :meth:`Executor.map_unordered`: call ``fn(spec, item)`` for every item and yield the
results as they finish (so the caller can write each batch's part file at once). The pool (or
the dask client) lives as long as the executor, so workers, their numba code and their
prepared loading conditions are reused across calls (the rounds of an adaptive sweep).

* ``loky``: ``joblib.Parallel(n_jobs=jobs, backend="loky", return_as="generator_unordered")``,
  items dispatched lazily (two per worker ahead). ``jobs == 1`` runs in this process.
* ``dask``: ``dask.distributed.Client(address)`` for an existing scheduler, or a
  ``LocalCluster(n_workers=jobs, threads_per_worker=1, processes=True)`` started (and closed)
  here. The spec is scattered to every worker once; each item is one future. Workers must
  import the same shipstab version, and see the case's files (mesh, netCDF) at the same paths.
"""

from __future__ import annotations

import logging
import warnings
from abc import ABC, abstractmethod
from collections.abc import Callable, Iterable, Iterator
from typing import Any

__all__ = ["BackendError", "DaskExecutor", "Executor", "LokyExecutor", "make_executor"]


class BackendError(RuntimeError):
    """The backend cannot be started (dask missing, scheduler unreachable, ...)."""


class Executor(ABC):
    """Runs ``fn(spec, item)`` over items; results in completion order."""

    jobs: int = 1

    @abstractmethod
    def map_unordered(self, fn: Callable[[Any, Any], Any], spec: Any,
                      items: Iterable[Any]) -> Iterator[Any]:
        """Yield ``fn(spec, item)`` for every item, as each finishes."""

    def close(self) -> None:  # noqa: B027 - a no-op by default: not every backend starts any
        """Stop the workers this executor started."""

    def __enter__(self) -> Executor:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


class LokyExecutor(Executor):
    """joblib with the loky backend (``jobs`` processes; in-process for ``jobs == 1``)."""

    def __init__(self, jobs: int):
        from joblib import Parallel

        self.jobs = jobs
        self._parallel = Parallel(n_jobs=jobs, backend="loky", return_as="generator_unordered",
                                  batch_size=1, pre_dispatch="2*n_jobs")
        self._parallel.__enter__()

    def map_unordered(self, fn: Callable[[Any, Any], Any], spec: Any,
                      items: Iterable[Any]) -> Iterator[Any]:
        from joblib import delayed

        call = delayed(fn)
        with warnings.catch_warnings():
            # on Ctrl-C joblib reports the batches it drops; the interrupt message says it
            warnings.filterwarnings("ignore", message=".*successfully executed",
                                    category=UserWarning)
            # loky replaces a worker that grew by more than ~300 MB between tasks (its leak
            # guard) — the one that solved a Capytaine database; the tasks it held are re-run
            # and no result is lost, so the warning would only alarm
            warnings.filterwarnings("ignore", message="A worker stopped while some jobs",
                                    category=UserWarning)
            yield from self._parallel(call(spec, item) for item in items)

    def close(self) -> None:
        self._parallel.__exit__(None, None, None)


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

    def close(self) -> None:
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
