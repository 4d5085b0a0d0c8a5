"""Let pyarrow's worker threads finish before the interpreter shuts down.

The abort: a script that reads Parquet with pandas (``pd.read_parquet(path)``) sometimes dies
at exit with "terminate called without an active exception" (SIGABRT, exit status 134;
apache/arrow#34314, pyarrow 21–26 here). Cause, from a core dump of the abort: pandas opens a
local path as a Python file object, which Arrow wraps as ``PyReadableFile``; the dataset
scanner's worker thread drops the last reference to the scanned fragment *after* the read has
returned, and ``~PyReadableFile`` takes the GIL (``PyGILState_Ensure``) to close the Python
file. When that happens while the interpreter is finalising, CPython ends the thread with
``pthread_exit`` from inside ``take_gil``; the forced unwind passes through a ``noexcept``
C++ destructor and libstdc++ calls ``std::terminate``.

The guard: an ``atexit`` handler (atexit handlers run before finalisation starts) that
releases the GIL for a moment when pyarrow has been imported, so a worker thread waiting for
it finishes its destructor while that is still allowed. shipstab's own readers also avoid the
race altogether: they pass paths (Arrow's native files, no Python object to release) and read
single-threaded (``use_threads=False``).
"""

from __future__ import annotations

import atexit
import sys
import time

__all__ = ["GRACE_S", "install"]

GRACE_S = 0.05
"""How long the exit handler releases the GIL (s), only in processes that imported pyarrow."""

_installed = False


def _release_gil_for_arrow() -> None:
    if "pyarrow" in sys.modules:
        time.sleep(GRACE_S)


def install() -> None:
    """Register the exit handler once per process."""
    global _installed
    if not _installed:
        atexit.register(_release_gil_for_arrow)
        _installed = True
