"""The dask worker plugin of a sweep's own LocalCluster (imported only with ``--backend dask``).

:class:`ParentWatch` runs :func:`~shipstab_cli.sweep.worker.watch_parent` on every worker when
it registers (and on workers that join later, a restarted one included): a worker and its
nanny end within a second of the sweep's main process's death, SIGKILL included.
"""

from __future__ import annotations

from typing import Any

from distributed.diagnostics.plugin import WorkerPlugin

from .worker import watch_parent

__all__ = ["ParentWatch"]


class ParentWatch(WorkerPlugin):
    """End the worker (and its nanny) when the process ``main_pid`` is gone."""

    def __init__(self, main_pid: int):
        self.main_pid = main_pid

    def setup(self, worker: Any) -> None:
        watch_parent(self.main_pid, end_parent=True)
