"""Test helper, imported at the start of every Python process whose PYTHONPATH begins with
this folder (see :func:`sweep_kill.paced_env`): when ``SHIPSTAB_TEST_BATCH_S`` is set, every
sweep batch this process or its worker processes run (``shipstab_cli.sweep.worker.run_batch``)
lasts at least that many seconds.

The fault tests signal or kill a sweep after its first part files: with a barge run done in
a few hundredths of a second, a sweep could otherwise end before the signal arrives (seen in
CI, where the other test process keeps a core busy). Pacing only adds a sleep after each batch:
the rows, and so the tables, are the ones the sweep computes without it.
"""

import os

_BATCH_S = os.environ.get("SHIPSTAB_TEST_BATCH_S")

if _BATCH_S:
    import importlib
    import time

    # (not ``import shipstab_cli.sweep.worker as ...``: the package's ``sweep`` is the API's
    # function, which the attribute look-up of that form would find)
    _worker = importlib.import_module("shipstab_cli.sweep.worker")

    _run_batch = _worker.run_batch

    def run_batch(spec, batch):
        t0 = time.monotonic()
        result = _run_batch(spec, batch)
        time.sleep(max(0.0, float(_BATCH_S) - (time.monotonic() - t0)))
        return result

    # pickled by reference (loky, dask) as the module's own run_batch, which it now is
    run_batch.__module__ = _worker.__name__
    run_batch.__qualname__ = "run_batch"
    _worker.run_batch = run_batch
