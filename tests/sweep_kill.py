"""Test helper: start ``shipstab sweep`` in its own process group and SIGKILL it mid-way."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

PACED = Path(__file__).parent / "paced"


def paced_env(batch_s: float) -> dict[str, str]:
    """The environment of a sweep process whose every batch (in it or in its workers) lasts at
    least ``batch_s`` seconds (``tests/paced/sitecustomize.py``): a signal sent after its first
    part files then finds it still running, however fast the runs and busy the machine."""
    path = os.environ.get("PYTHONPATH")
    return {**os.environ, "SHIPSTAB_TEST_BATCH_S": str(batch_s),
            "PYTHONPATH": str(PACED) + (os.pathsep + path if path else "")}


def sigkill_sweep(case: Path, out: Path, n_parts: int, timeout_s: float,
                  batch_s: float = 0.2) -> int:
    """Run ``shipstab sweep CASE -o OUT -j 1 --batch-size 1 --quiet`` and kill its whole process
    group with SIGKILL once ``OUT/parts`` holds ``n_parts`` part files (one run each, lasting
    at least ``batch_s`` seconds: :func:`paced_env`); returns the sweep's exit status
    (−SIGKILL). Fails if the sweep ends on its own first."""
    cmd = [sys.executable, "-m", "shipstab_cli.cli", "sweep", str(case), "-o", str(out),
           "-j", "1", "--batch-size", "1", "--quiet"]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                            start_new_session=True, env=paced_env(batch_s))
    parts = out / "parts"
    deadline = time.monotonic() + timeout_s
    try:
        while time.monotonic() < deadline and proc.poll() is None:
            if parts.is_dir() and len(list(parts.glob("part-*.parquet"))) >= n_parts:
                break
            time.sleep(0.02)
        assert proc.poll() is None, "the sweep ended before it could be killed: " + \
            proc.stderr.read().decode()
        os.killpg(proc.pid, signal.SIGKILL)
    finally:
        proc.wait(timeout=30)
    return proc.returncode
