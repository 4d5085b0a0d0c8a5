"""What ``shipstab compare`` shows: the terminal table, the Markdown summary for a CI job
(GitHub job summary, GitLab merge-request comment) and the comparison figure.

The statistics are :mod:`shipstab_cli.results.compare`'s; this module only formats them.

* :func:`comparison_lines` — the terminal table (one line per (variant, Hs, Tp)).
* :func:`comparison_markdown` — GitHub-flavoured Markdown: the verdict, the table of limits
  and verdicts, the cells whose p(capsize) differ, the gates, the figure by relative path and
  the method in a ``<details>`` block. No links to anything outside the file and its figure.
* :func:`plot_comparison` — both sweeps' limiting KG against Hs with their 95 % bands (base:
  blue, dashed, hollow circles, hatched band; new: red, solid, filled diamonds, plain band),
  the MSC.141 readings as squares (hollow base, filled new) and each Hs's verdict above the
  axes; a limit beyond the KG grid is a caret at the axis edge on its side. Drawn like
  :mod:`.figures` (an Agg :class:`~matplotlib.figure.Figure`, no pyplot) and written
  atomically (:func:`shipstab_cli.results.parquet_io.write_file_atomic`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path

import numpy as np
import pandas as pd
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from ..results.compare import MARGIN_M, Comparison, GateResult, Limit, LimitComparison
from ..results.verdicts import MSC141_MIN_RUNS, format_interval, format_value
from .figures import _envelopes, _new_figure, _padded

__all__ = ["BASE_STYLE", "NEW_STYLE", "comparison_lines", "comparison_markdown", "figure_path",
           "plot_comparison", "render_comparison_png"]

BASE_STYLE = {"color": "#1f77b4", "linestyle": "--", "marker": "o", "face": "none",
              "hatch": "//"}
NEW_STYLE = {"color": "#d62728", "linestyle": "-", "marker": "D", "face": "#d62728",
             "hatch": ""}
VERDICT_COLOUR = {"worse": "#b2182b", "better": "#2166ac", "same": "0.35",
                  "undecided": "#8c6d1f"}
_VERDICT_RANK = {"worse": 0, "undecided": 1, "better": 2, "same": 3}


def figure_path(markdown: str | Path) -> Path:
    """The figure written beside a Markdown summary: ``<stem>_boundary.png``."""
    md = Path(markdown)
    return md.with_name(f"{md.stem}_boundary.png")


# ---------------------------------------------------------------------------------------------
# text


def _limit_text(lim: Limit) -> str:
    """A logistic limit: ``4.78`` or ``4.40 (separated)``; ``above the grid`` and so on."""
    if math.isfinite(lim.kg):
        return format_value(lim.kg) + ("" if lim.status in ("ok", "") else f" ({lim.status})")
    return {"all-survive": "above the grid", "all-capsize": "below the grid",
            "no-trend": "no trend", "no-runs": "no runs"}.get(lim.status, lim.status or "–")


def _reading_text(lim: Limit) -> str:
    """An MSC.141 reading: ``4.20``, ``≥ 4.40 (all pass)``, ``none passes``, ``no reading``."""
    if lim.status == "ok":
        return format_value(lim.kg)
    if lim.status == "all-pass":
        return f"≥ {format_value(lim.kg)} (all pass)"
    if lim.status == "none-pass":
        return f"< {format_value(lim.high)} (none passes)"
    if lim.status == "too-few-runs":
        return f"no reading (n < {MSC141_MIN_RUNS})"
    return "no runs" if lim.status == "no-runs" else (lim.status or "–")


def _delta_text(r: LimitComparison) -> str:
    return format_value(r.delta_m) if math.isfinite(r.delta_m) else "–"


def _sea(r: LimitComparison, variants: bool) -> str:
    head = f"{r.variant}  " if variants else ""
    return f"{head}Hs {r.hs_m:g} m Tp {r.tp_s:.3g} s"


def _several_variants(comp: Comparison) -> bool:
    return len({r.variant for r in comp.limits}) > 1


def _columns(rows: list[list[str]], right: set[int]) -> list[str]:
    """Rows of text cells padded to a common width per column (``right``: right-aligned)."""
    widths = [max(len(r[i]) for r in rows) for i in range(len(rows[0]))]
    return ["  " + "  ".join(c.rjust(w) if i in right else c.ljust(w)
                             for i, (c, w) in enumerate(zip(r, widths, strict=True))).rstrip()
            for r in rows]


def comparison_lines(comp: Comparison) -> list[str]:
    """The terminal table of a comparison, its verdict line first."""
    c = comp.counts()
    out = [f"{comp.new_label} against {comp.base_label}: {comp.overall()} "
           f"({len(comp.limits)} sea(s): {c['worse']} worse, {c['better']} better, "
           f"{c['same']} same, {c['undecided']} undecided; Δ = KG limit new - base, 95 % "
           f"bootstrap interval, margin ±{comp.margin_m:g} m)"]
    several = _several_variants(comp)
    rows = [["variant"] * several + ["Hs m", "Tp s", "base KG limit m", "new KG limit m",
                                     "Δ m", "Δ 95 %", "pairing", "verdict",
                                     "MSC.141 base / new", "MSC.141"]]
    for r in comp.limits:
        rows.append([r.variant] * several + [
            f"{r.hs_m:.2f}", f"{r.tp_s:.3f}",
            f"{_limit_text(r.base)} {format_interval(r.base.low, r.base.high)}",
            f"{_limit_text(r.new)} {format_interval(r.new.low, r.new.high)}",
            _delta_text(r), format_interval(r.delta_low_m, r.delta_high_m), r.pairing,
            r.verdict, f"{_reading_text(r.msc141_base)} / {_reading_text(r.msc141_new)}",
            r.msc141_verdict])
    out += _columns(rows, {several + 0, several + 1, several + 4})
    sig = comp.significant_cells()
    out.append(f"cells whose p(capsize) differ (exact McNemar paired / Fisher unpaired, Holm "
               f"5 % over {len(comp.cells)} cells): {len(sig) or 'none'}")
    for cell in sig:
        out.append(f"  KG {cell.kg_m:g} m, Hs {cell.hs_m:g} m, Tp {cell.tp_s:.3g} s: "
                   f"{cell.capsize_base}/{cell.n_base} -> {cell.capsize_new}/{cell.n_new} "
                   f"capsized, p {cell.p_value:.2g} (Holm {cell.p_holm:.2g}, {cell.test})")
    for d in comp.accepted:
        out.append(f"accepted: {d.line()}")
    out += [f"note: {s}" for s in comp.skipped]
    return out


def _md_escape(text: str) -> str:
    return text.replace("|", "\\|")


def comparison_markdown(comp: Comparison, gates: Sequence[GateResult] = (),
                        figure: str | None = None, *, command: str | None = None) -> str:
    """The Markdown summary (GitHub-flavoured) of a comparison; ``figure`` is the relative
    path of its PNG (left out when None), ``command`` the command line shown."""
    c = comp.counts()
    overall = comp.overall()
    failed = [g for g in gates if not g.passed]
    lines = [f"## shipstab compare: {comp.new_case or comp.new_label} — **{overall}**", ""]
    if gates:
        lines += [f"**Gates: {'FAIL' if failed else 'pass'}** ({len(gates) - len(failed)} of "
                  f"{len(gates)} passed)", ""]
    bp, np_ = comp.base_provenance, comp.new_provenance
    lines += [f"- base: `{comp.base_label}` — case {comp.base_case}, case SHA-256 "
              f"`{bp.get('case_sha256', '')[:12]}`, shipstab {bp.get('shipstab_version', '?')}",
              f"- new: `{comp.new_label}` — case {comp.new_case}, case SHA-256 "
              f"`{np_.get('case_sha256', '')[:12]}`, shipstab {np_.get('shipstab_version', '?')}",
              f"- {len(comp.limits)} sea(s) compared: {c['worse']} worse, {c['better']} better, "
              f"{c['same']} same, {c['undecided']} undecided", ""]
    if command:
        lines += [f"`{command}`", ""]
    several = _several_variants(comp)
    head = ["Hs (m)", "Tp (s)", "KG limit base (m)", "95 % base", "KG limit new (m)",
            "95 % new", "Δ (m)", "Δ 95 %", "pairing", "verdict", "MSC.141 base (m)",
            "MSC.141 new (m)", "MSC.141"]
    if several:
        head = ["variant", *head]
    lines.append("| " + " | ".join(head) + " |")
    align = ["---:", "---:", "---:", ":---", "---:", ":---", "---:", ":---", ":---", ":---",
             "---:", "---:", ":---"]
    lines.append("|" + "|".join(([":---"] if several else []) + align) + "|")
    for r in comp.limits:
        cells = [f"{r.hs_m:g}", f"{r.tp_s:.3g}", _limit_text(r.base),
                 format_interval(r.base.low, r.base.high), _limit_text(r.new),
                 format_interval(r.new.low, r.new.high), _delta_text(r),
                 format_interval(r.delta_low_m, r.delta_high_m), r.pairing,
                 f"**{r.verdict}**" if r.verdict in ("worse", "better") else r.verdict,
                 _reading_text(r.msc141_base), _reading_text(r.msc141_new), r.msc141_verdict]
        if several:
            cells = [r.variant, *cells]
        lines.append("| " + " | ".join(_md_escape(x) for x in cells) + " |")
    lines.append("")
    sig = comp.significant_cells()
    lines.append(f"**Cells whose p(capsize) differ** (exact McNemar test on paired runs, "
                 f"Fisher's exact test otherwise; Holm–Bonferroni, family-wise 5 %, over "
                 f"{len(comp.cells)} cells): {len(sig) if sig else 'none'}")
    if sig:
        lines += ["", "| " + " | ".join((["variant"] if several else [])
                                        + ["KG (m)", "Hs (m)", "Tp (s)", "capsized base",
                                           "capsized new", "test", "p", "p (Holm)"]) + " |",
                  "|" + "|".join(([":---"] if several else [])
                                 + ["---:"] * 5 + [":---", "---:", "---:"]) + "|"]
        for cell in sig:
            row = [f"{cell.kg_m:g}", f"{cell.hs_m:g}", f"{cell.tp_s:.3g}",
                   f"{cell.capsize_base}/{cell.n_base}", f"{cell.capsize_new}/{cell.n_new}",
                   cell.test, f"{cell.p_value:.2g}", f"{cell.p_holm:.2g}"]
            lines.append("| " + " | ".join(([cell.variant] if several else []) + row) + " |")
    lines.append("")
    if gates:
        lines += ["**Gates**", ""] + [f"- `{g.line}`" for g in gates] + [""]
    notes = [f"accepted: {d.line()}" for d in comp.accepted] + list(comp.skipped)
    few = min(comp.realisations) if all(comp.realisations) else 0
    if few and few < MSC141_MIN_RUNS:
        notes.append(f"{few} realisations per cell: no cell can pass MSC.141 (it needs "
                     f"{MSC141_MIN_RUNS} runs without a capsize), so the MSC.141 columns have "
                     "no verdict, and the logistic intervals are wide: a small change of the "
                     "limit reads `undecided`, not `same`")
        notes.append(f"with {few} realisations the bootstrap has only {math.comb(2 * few - 1, few)}"
                     " distinct resamples: its intervals are rough (too narrow where those few "
                     "seas agree); and the smallest exact p-value of a cell is "
                     f"{min(1.0, 2 * 0.5 ** few):.2g} paired, "
                     f"{2 / math.comb(2 * few, few):.2g} unpaired, so a cell difference can "
                     "reach 5 % only with more realisations")
    if notes:
        lines += ["**Notes**", ""] + [f"- {_md_escape(n)}" for n in notes] + [""]
    if figure is not None:
        lines += [f"![limiting KG against Hs, base and new]({figure})", ""]
    lines += [
        "<details><summary>Method</summary>", "",
        f"- Δ = logistic limiting KG new − base (KG at p(capsize) = 0.5 of a logistic fit over "
        "all runs of a sea; > 0: the new ship tolerates a higher KG). 95 % interval: bootstrap "
        f"over realisations ({comp.n_boot} replicates, seed {comp.boot_seed}, percentile "
        "interval); *paired* where both sweeps ran the same seas (same seeds: one resample "
        "serves both), *unpaired* otherwise. A limit beyond the KG grid opens the interval on "
        "its side.",
        f"- Verdict: **worse** if the Δ interval lies below 0, **better** if above, **same** if "
        f"it holds 0 and lies within ±{comp.margin_m:g} m (`--margin`, default {MARGIN_M:g} m), "
        "else **undecided**.",
        "- MSC.141 reading: the highest KG whose cell and every lower one have no capsize in "
        "≥ 10 runs; compared as read (worse: new fails at a KG where base passed).",
        "- Cells: exact McNemar test of the discordant paired runs (same sea, one capsized) or "
        "Fisher's exact test; Holm–Bonferroni over all compared cells.",
        "", "</details>", ""]
    return "\n".join(lines)


# ---------------------------------------------------------------------------------------------
# figure


def _frame(rows: Sequence[LimitComparison], which: str) -> pd.DataFrame:
    """A boundary-like table (hs_m, kg_limit_m, low, high, method) of one sweep's rows."""
    records = []
    for r in rows:
        for method, lim in (("logistic", getattr(r, which)),
                            ("msc141", getattr(r, f"msc141_{which}"))):
            records.append({"hs_m": r.hs_m, "tp_s": r.tp_s, "kg_limit_m": lim.kg,
                            "kg_limit_low_m": lim.low, "kg_limit_high_m": lim.high,
                            "method": method})
    return pd.DataFrame.from_records(
        records, columns=["hs_m", "tp_s", "kg_limit_m", "kg_limit_low_m", "kg_limit_high_m",
                          "method"])


def _draw_sweep(ax, frame: pd.DataFrame, style: dict, label: str, ylim: tuple[float, float],
                handles: list) -> None:
    envs = {e.method: e for e in _envelopes(frame)} if len(frame) else {}
    colour = style["color"]
    y0, y1 = ylim
    env = envs.get("logistic")
    if env is not None:
        ax.plot(env.hs, env.kg, color=colour, linestyle=style["linestyle"], linewidth=2.2,
                marker=style["marker"], markersize=7, markerfacecolor=style["face"],
                markeredgecolor=colour, markeredgewidth=1.6, zorder=5)
        ok = ~(np.isnan(env.low) | np.isnan(env.high))
        if ok.any():
            low = np.clip(env.low, y0, y1)
            high = np.clip(env.high, y0, y1)
            ax.fill_between(env.hs, low, high, where=ok, color=colour, alpha=0.16, linewidth=0,
                            hatch=style["hatch"] or None,
                            edgecolor=colour if style["hatch"] else None, zorder=2)
        for hs, kg, lo, hi in zip(env.hs, env.kg, env.low, env.high, strict=True):
            if math.isfinite(kg):
                continue
            if math.isinf(hi) and hi > 0 and not (math.isinf(lo) and lo < 0):
                ax.plot([hs], [y1], marker="^", color=colour, markerfacecolor=style["face"],
                        markersize=10, markeredgewidth=1.6, clip_on=False, zorder=6)
            elif math.isinf(lo) and lo < 0 and not (math.isinf(hi) and hi > 0):
                ax.plot([hs], [y0], marker="v", color=colour, markerfacecolor=style["face"],
                        markersize=10, markeredgewidth=1.6, clip_on=False, zorder=6)
        handles.append(Line2D([], [], color=colour, linestyle=style["linestyle"], linewidth=2.2,
                              marker=style["marker"], markerfacecolor=style["face"],
                              markeredgecolor=colour, label=f"{label}: limiting KG (logistic)"))
        handles.append(Patch(facecolor=colour, alpha=0.16, hatch=style["hatch"] or None,
                             edgecolor=colour if style["hatch"] else "none",
                             label=f"{label}: 95 % interval (a caret: beyond the KG grid)"))
    env = envs.get("msc141")
    if env is not None and np.isfinite(env.kg).any():
        ax.plot(env.hs, env.kg, linestyle="none", marker="s", markersize=8, color=colour,
                markerfacecolor=style["face"], markeredgewidth=1.6, zorder=4)
        handles.append(Line2D([], [], linestyle="none", marker="s", markersize=8, color=colour,
                              markerfacecolor=style["face"], markeredgewidth=1.6,
                              label=f"{label}: MSC.141 reading"))


def render_comparison_png(comp: Comparison) -> bytes:
    """The comparison figure as PNG bytes (see the module docstring)."""
    import io

    from .. import __version__
    from .figures import DPI

    variants = list(dict.fromkeys(r.variant for r in comp.limits)) or [comp.new_case or "?"]
    fig = _new_figure(min(4.8 + 4.2 * len(variants), 16.0), 6.0)
    axes = fig.subplots(1, len(variants), sharey=True, squeeze=False)[0]
    kgs = np.array(comp.kg_grids[0] + comp.kg_grids[1], dtype=float)
    ylim = _padded(kgs) if kgs.size else (0.0, 1.0)
    handles: list = []
    for k, (ax, variant) in enumerate(zip(axes, variants, strict=True)):
        rows = [r for r in comp.limits if r.variant == variant]
        hs = np.array([r.hs_m for r in rows], dtype=float)
        ax.set_xlim(*_padded(hs) if hs.size else (0.0, 1.0))
        ax.set_ylim(*ylim)
        ax.grid(True, color="0.88", linewidth=0.6, zorder=0)
        ax.set_axisbelow(True)
        mine: list = []
        _draw_sweep(ax, _frame(rows, "base"), BASE_STYLE, "base", ylim, mine)
        _draw_sweep(ax, _frame(rows, "new"), NEW_STYLE, "new", ylim, mine)
        if k == 0:
            handles = mine
        for h in sorted({r.hs_m for r in rows}):
            at = [r for r in rows if r.hs_m == h]
            verdict = min((r.verdict for r in at), key=lambda v: _VERDICT_RANK[v])
            ax.annotate(verdict, xy=(h, 1.0), xycoords=("data", "axes fraction"),
                        xytext=(0, 4), textcoords="offset points", ha="center", va="bottom",
                        fontsize=9, color=VERDICT_COLOUR[verdict],
                        fontweight="bold" if verdict in ("worse", "better") else "normal")
        ax.set_xlabel("significant wave height Hs (m)")
        if len(variants) > 1:
            ax.set_title(variant, fontsize=10, pad=18)
    axes[0].set_ylabel("KG (m)")
    names = (comp.new_case if comp.new_case == comp.base_case
             else f"{comp.new_case} against {comp.base_case}")
    fig.suptitle(f"{names}: new {Path(comp.new_label).name} against base "
                 f"{Path(comp.base_label).name} — {comp.overall()}\nlimiting KG against Hs "
                 "(verdict per Hs above the axes; lowest limit over Tp where several)",
                 fontsize=11)
    if handles:
        fig.legend(handles=handles, loc="outside lower center", ncol=2, fontsize=8.5,
                   frameon=False)
    buf = io.BytesIO()
    fig.savefig(buf, dpi=DPI, format="png", facecolor="white",
                metadata={"Software": f"shipstab {__version__} (matplotlib)"})
    return buf.getvalue()


def plot_comparison(comp: Comparison, out: str | Path) -> Path:
    """Draw the comparison figure and write it to ``out`` (PNG, atomically); returns it."""
    from ..results.parquet_io import write_file_atomic

    target = Path(out)
    write_file_atomic(target, render_comparison_png(comp))
    return target
