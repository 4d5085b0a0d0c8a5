"""Sweep progress on stderr: a one-line bar on a terminal, plain lines otherwise, or nothing.

Terminal: ``\\r``-redrawn ``[#####.....] 1234/5000 runs  capsizes 321  elapsed 1m02s  ETA 3m10s``
(at most 10 redraws a second; an adaptive sweep counts against the full grid, without ETA).
Not a terminal (CI logs, pipes): one plain line per ~10 % of the
runs or per 30 s, whichever comes first. ``--quiet``: nothing.

ETA: the runs left times the time per run over the workers. Once ``workers`` more batches have
come in after the first one, the time per run is measured from that first finished batch on
(each worker's first batch carries its start-up — loading or compiling the kernel, ~1.5 min on
a fresh installation — which would otherwise count as run time). Until then it is the mean of
the finished runs' own wall times (``wall_s``) but the ``workers`` longest (the runs that
compiled), over the workers; with no run times, the rate since the start of the runs.
"""

from __future__ import annotations

import math
import sys
import time
from collections.abc import Callable, Sequence
from typing import TextIO

__all__ = ["Progress", "format_seconds"]


def format_seconds(seconds: float) -> str:
    """``75`` → ``1m15s``; ``3725`` → ``1h02m``."""
    s = int(round(max(seconds, 0.0)))
    if s < 60:
        return f"{s}s"
    if s < 3600:
        return f"{s // 60}m{s % 60:02d}s"
    return f"{s // 3600}h{(s % 3600) // 60:02d}m"


class Progress:
    """Counts runs and capsizes; draws them in ``mode`` ``tty`` | ``plain`` | ``quiet``.

    ``workers``: the processes running batches (the ETA's rate waits for that many batches
    after the first); ``clock``: seconds, monotonic (a test passes its own)."""

    def __init__(self, total: int, *, done: int = 0, capsizes: int = 0, mode: str = "plain",
                 stream: TextIO | None = None, label: str = "runs", eta: bool = True,
                 workers: int = 1, clock: Callable[[], float] = time.monotonic):
        self.total = total
        self.done = done
        self.capsizes = capsizes
        self.mode = mode
        self.stream = stream if stream is not None else sys.stderr
        self.label = label
        self.show_eta = eta
        self.workers = max(1, int(workers))
        self._clock = clock
        self._t0 = clock()
        self._last_draw = 0.0
        self._last_plain_done = done
        self._last_plain_t = self._t0
        self._drawn = False
        self._first: tuple[float, int] | None = None
        self._batches = 0
        self._rate_ref = (self._t0, done)
        self._run_s: list[float] = []

    def start_runs(self) -> None:
        """The runs begin (after any preparation): the ETA's rate is measured from here."""
        if self._first is None:
            self._rate_ref = (self._clock(), self.done)

    def add(self, runs: int, capsizes: int, run_seconds: Sequence[float] = ()) -> None:
        """Count a finished batch; ``run_seconds``: its runs' own wall times (s), if known."""
        # the rate is measured from the first batch on (worker start-up is not in it) once
        # every worker can have delivered a batch after it (module docstring)
        if self._first is None:
            self._first = (self._clock(), self.done + runs)
        self._batches += 1
        if self._batches <= self.workers:  # the ETA reads them only until then
            self._run_s.extend(x for x in map(float, run_seconds) if math.isfinite(x))
        self.done += runs
        self.capsizes += capsizes
        self._draw()

    def message(self, text: str) -> None:
        """A line of its own (the bar is redrawn below it)."""
        if self.mode == "quiet":
            return
        if self.mode == "tty" and self._drawn:
            self.stream.write("\r\x1b[2K")
        self.stream.write(text + "\n")
        self.stream.flush()
        if self.mode == "tty" and self._drawn:
            self._draw(force=True)

    def _eta(self, now: float) -> str:
        if self.total <= self.done or not self.show_eta:
            return "--"
        left = self.total - self.done
        if (self._first is not None and self._batches > self.workers
                and self.done > self._first[1]):
            t_ref, done_ref = self._first
        elif len(self._run_s) > self.workers:
            kept = sorted(self._run_s)[:-self.workers]
            return format_seconds(sum(kept) / len(kept) * left / self.workers)
        else:
            t_ref, done_ref = self._rate_ref
        ran = self.done - done_ref
        if ran <= 0:
            return "--"
        return format_seconds((now - t_ref) / ran * left)

    def _text(self, now: float) -> str:
        frac = self.done / self.total if self.total else 1.0
        return (f"{self.done}/{self.total} {self.label} ({100 * frac:.0f} %)  capsizes "
                f"{self.capsizes}  elapsed {format_seconds(now - self._t0)}  "
                f"ETA {self._eta(now)}")

    def _draw(self, force: bool = False) -> None:
        now = self._clock()
        if self.mode == "tty":
            if not force and now - self._last_draw < 0.1 and self.done < self.total:
                return
            frac = min(self.done / self.total, 1.0) if self.total else 1.0
            bar = "#" * int(round(24 * frac))
            self.stream.write(f"\r\x1b[2K[{bar:<24s}] {self._text(now)}")
            self.stream.flush()
            self._last_draw = now
            self._drawn = True
        elif self.mode == "plain":
            step = max(1, self.total // 10)
            if (self.done - self._last_plain_done >= step or now - self._last_plain_t >= 30.0
                    or (self.done >= self.total and self._last_plain_done < self.total)):
                self.stream.write(self._text(now) + "\n")
                self.stream.flush()
                self._last_plain_done = self.done
                self._last_plain_t = now

    def close(self) -> None:
        """End the bar's line."""
        if self.mode == "tty" and self._drawn:
            self._draw(force=True)
            self.stream.write("\n")
            self.stream.flush()
            self._drawn = False
