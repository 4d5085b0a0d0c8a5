"""What the tables' verdicts and statuses mean, in one place, for every output that shows them.

The terminal table of ``shipstab sweep`` / ``boundary``, ``shipstab sweep --help``, the
figures (``shipstab plot``) and the report (``shipstab report``) all take their words from
here, so a cell or a limit reads the same everywhere.

**Cell verdict** (MSC.141(76) §5: a condition survives when the ship does not capsize in at
least 10 runs):

* ``pass`` — no capsize in ≥ 10 runs;
* ``fail`` — at least one capsize (however many runs: one capsize already decides it);
* ``no verdict (n < 10)`` — no capsize, but fewer than 10 runs: not evidence either way.

**Intervals** print as ``[low, high]`` with ``+inf`` / ``-inf`` and a round bracket where
they are open: ``[7.50, +inf)`` is "at least 7.50 m, no upper bound from these runs".
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

__all__ = [
    "FAIL",
    "MSC141_MIN_RUNS",
    "NO_VERDICT",
    "PASS",
    "STATUS_TEXT",
    "VERDICT_TEXT",
    "cell_verdict",
    "cell_verdicts",
    "format_interval",
    "format_value",
    "status_help",
]

MSC141_MIN_RUNS = 10
"""MSC.141(76) §5: runs per condition without a capsize for it to pass."""

PASS = "pass"
FAIL = "fail"
NO_VERDICT = f"no verdict (n < {MSC141_MIN_RUNS})"

VERDICT_TEXT = {
    PASS: f"no capsize in ≥ {MSC141_MIN_RUNS} runs (passes MSC.141)",
    FAIL: "at least one capsize (fails MSC.141)",
    NO_VERDICT: f"no capsize, but fewer than {MSC141_MIN_RUNS} runs: no MSC.141 verdict",
}
"""The cell verdicts and what each means (legends, help, report)."""

STATUS_TEXT: dict[tuple[str, str], str] = {
    ("logistic", "ok"): "fitted p(capsize) = 0.5 inside the KG range tested",
    ("logistic", "extrapolated"): "fitted limit outside the KG range tested (read with care)",
    ("logistic", "separated"): "every capsize at a higher KG than every survival: the limit "
                               "is the middle of the gap, the interval from the likelihood",
    ("logistic", "all-survive"): "no capsize at any KG tested: the limit lies above the grid "
                                 "(interval open above, +inf)",
    ("logistic", "all-capsize"): "capsize at every KG tested: the limit lies below the grid "
                                 "(interval open below, -inf)",
    ("logistic", "no-trend"): "capsizes do not become more likely with KG: no limit",
    ("logistic", "no-runs"): "no finished runs at this sea",
    ("msc141", "ok"): f"highest KG whose cell and every lower one pass (no capsize in "
                      f"≥ {MSC141_MIN_RUNS} runs); interval up to the next KG tested",
    ("msc141", "all-pass"): "every KG tested passes: the limit is at least the highest KG "
                            "(interval open above)",
    ("msc141", "none-pass"): "the lowest KG tested already fails: the limit lies below the grid",
    ("msc141", "too-few-runs"): f"no cell has {MSC141_MIN_RUNS} runs: no MSC.141 reading "
                                "(use --preset res14, or more realisations)",
    ("msc141", "no-runs"): "no finished runs at this sea",
}
"""``(method, status)`` of a boundary row → what it means."""


def cell_verdict(n_runs: int, n_capsize: int) -> str:
    """The MSC.141 verdict of a cell with ``n_runs`` finished runs (capsize or survive) of
    which ``n_capsize`` capsized: :data:`PASS`, :data:`FAIL` or :data:`NO_VERDICT`."""
    if n_capsize > 0:
        return FAIL
    return PASS if n_runs >= MSC141_MIN_RUNS else NO_VERDICT


def cell_verdicts(n_runs: Any, n_capsize: Any) -> np.ndarray:
    """:func:`cell_verdict` of arrays of counts (same shape) → array of str."""
    n = np.asarray(n_runs, dtype=float)
    c = np.asarray(n_capsize, dtype=float)
    out = np.full(n.shape, NO_VERDICT, dtype=object)
    out[c > 0] = FAIL
    out[(c <= 0) & (n >= MSC141_MIN_RUNS)] = PASS
    return out.astype(str)


def format_value(x: Any, digits: int = 2) -> str:
    """A number with ``digits`` decimals, ``+inf``/``-inf``, ``–`` for NaN or None; never
    ``-0.00``."""
    if x is None:
        return "–"
    v = float(x)
    if math.isnan(v):
        return "–"
    if math.isinf(v):
        return "+inf" if v > 0 else "-inf"
    text = f"{v:.{digits}f}"
    return text[1:] if text.startswith("-") and float(text) == 0.0 else text


def format_interval(low: Any, high: Any, digits: int = 2) -> str:
    """``[low, high]`` with open ends as ``+inf)`` / ``(-inf``; ``–`` when both are NaN."""
    lo = math.nan if low is None else float(low)
    hi = math.nan if high is None else float(high)
    if math.isnan(lo) and math.isnan(hi):
        return "–"
    left = "(" if math.isinf(lo) else "["
    right = ")" if math.isinf(hi) else "]"
    return f"{left}{format_value(lo, digits)}, {format_value(hi, digits)}{right}"


def status_help(width: int = 0) -> str:
    """The verdicts and statuses as plain text, one per line (``--help``, README, report);
    ``width`` > 0 wraps each entry to that many columns, continuation lines indented."""
    import textwrap

    def entry(key: str, text: str) -> list[str]:
        line = f"  {key:<22s}{text}"
        if width <= 0:
            return [line]
        return textwrap.wrap(line, width, subsequent_indent=" " * 24)

    lines = ["Cell verdicts (MSC.141(76): no capsize in at least 10 runs):"]
    for k, v in VERDICT_TEXT.items():
        lines += entry(k, v)
    lines.append("Boundary status, method logistic (KG at p(capsize) = 0.5, 95 % profile-"
                 "likelihood interval):")
    for (m, st), t in STATUS_TEXT.items():
        if m == "logistic":
            lines += entry(st, t)
    lines.append("Boundary status, method msc141 (the highest KG that passes, every lower "
                 "KG passing):")
    for (m, st), t in STATUS_TEXT.items():
        if m == "msc141":
            lines += entry(st, t)
    lines.append("Intervals: [low, high]; an open end prints as +inf) or (-inf.")
    return "\n".join(lines)
