"""A newcomer's first hour: honest verdicts and labels, presets that say what they change,
the start state, and the figures a user looks at first.

Sweeps run a 40 x 10 x 5 m box barge (T 2.5 m, KMT 4.58 m), no radiation, 60 s runs: KG
3.0 m (GM 1.58 m) survives every sea, KG 5.5 m (GM < 0) capsizes at once, so a sweep of 10
realisations straddles the boundary the way the demo's does.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from click.testing import CliRunner
from matplotlib.collections import PathCollection, PolyCollection

from shipstab_cli.cli import main
from shipstab_cli.results.verdicts import (
    FAIL,
    NO_VERDICT,
    PASS,
    STATUS_TEXT,
    cell_verdict,
    cell_verdicts,
    format_interval,
    format_value,
    status_help,
)

BARGE = """\
schema_version: 1
name: first-hour
hull:
  box: {{length: 40, breadth: 10, depth: 5}}
  panel_size: 2.5
loading:
  displacement: 1025
  lcg: 20
  kg: {kg}
  radii_of_gyration: {{roll: 3.5, pitch: 10, yaw: 10}}
seaway:
  hs: {hs}
  tp: 4*sqrt(hs)
hydrodynamics: {{radiation: none, roll_damping: {{fraction_of_critical: 0.05}}}}
simulation: {{duration: 60, time_step: 0.1, ramp: 10, realisations: {n}}}
"""


def write(folder: Path, kg: str = "[3.0, 4.0, 5.5]", hs: str = "[1.0, 2.0]", n: int = 10,
          name: str = "barge.yaml") -> Path:
    p = folder / name
    p.write_text(BARGE.format(kg=kg, hs=hs, n=n))
    return p


def run(*args: object):
    return CliRunner().invoke(main, [str(a) for a in args])


# -- verdicts and intervals ------------------------------------------------------------------


def test_cell_verdicts_follow_msc141():
    assert cell_verdict(10, 0) == PASS
    assert cell_verdict(3, 0) == NO_VERDICT  # 0 of 3 is no evidence: never "fail"
    assert cell_verdict(3, 1) == FAIL  # one capsize already fails, however few the runs
    assert cell_verdict(40, 2) == FAIL
    assert list(cell_verdicts([10, 9, 2, 0], [0, 0, 1, 0])) == [PASS, NO_VERDICT, FAIL,
                                                                 NO_VERDICT]


def test_intervals_print_the_same_way():
    assert format_interval(6.92, 8.371, 2) == "[6.92, 8.37]"
    assert format_interval(7.5, math.inf, 2) == "[7.50, +inf)"
    assert format_interval(-math.inf, 6.0, 2) == "(-inf, 6.00]"
    assert format_interval(math.nan, math.nan) == "–"
    assert format_value(-0.00001, 4) == "0.0000"  # never "-0.0000"


def test_every_status_the_code_can_give_is_explained():
    from shipstab_cli.results import stats

    src = Path(stats.__file__).read_text()
    for status in ("ok", "extrapolated", "separated", "all-survive", "all-capsize", "no-trend",
                   "no-runs"):
        assert f'"{status}"' in src and ("logistic", status) in STATUS_TEXT
    for status in ("ok", "all-pass", "none-pass", "too-few-runs", "no-runs"):
        assert f'"{status}"' in src and ("msc141", status) in STATUS_TEXT
    text = status_help()
    assert NO_VERDICT in text and "too-few-runs" in text and "+inf)" in text
    help_text = run("sweep", "--help").output
    assert NO_VERDICT in help_text and "all-survive" in help_text and "separated" in help_text


# -- a sweep that straddles the boundary -----------------------------------------------------


@pytest.fixture(scope="module")
def straddling(tmp_path_factory) -> Path:
    d = tmp_path_factory.mktemp("fh")
    case = write(d)
    res = run("sweep", case, "-j", "1", "-o", d / "out", "--quiet")
    assert res.exit_code == 0, res.output
    # --quiet hides the progress, not the result
    assert "runs" in res.stdout and "logistic" in res.stdout and "MSC.141 verdicts" in res.stdout
    return d / "out"


@pytest.fixture(scope="module")
def too_few(tmp_path_factory) -> Path:
    d = tmp_path_factory.mktemp("fh3")
    case = write(d, kg="[3.0, 3.5]", hs="[0.5, 1.0]", n=3)
    res = run("sweep", case, "-j", "1", "-o", d / "out", "--quiet")
    assert res.exit_code == 0, res.output
    return d / "out"


def drawn(plot, *args):
    """Call a figure function of report/figures.py; return (its Figure, the PNG written)."""
    from shipstab_cli.report import figures

    kept = []
    real_save = figures._save

    def keep(fig, out):
        kept.append(fig)
        return real_save(fig, out)

    figures._save = keep
    try:
        path = plot(*args)
    finally:
        figures._save = real_save
    return kept[0], path


def _boundary_figure(directory: Path):
    from shipstab_cli.report.figures import plot_boundary

    return drawn(plot_boundary, directory)


def test_boundary_figure_draws_the_limit_and_its_band(straddling):
    cells = pd.read_parquet(straddling / "cells.parquet", use_threads=False)
    bound = pd.read_parquet(straddling / "boundary.parquet", use_threads=False)
    logistic = bound[bound["method"] == "logistic"]
    assert np.isfinite(logistic["kg_limit_m"]).all()  # the barge's sweep has a limit per Hs
    assert (cells["n_capsize"] == 0).any() and (cells["n_capsize"] == cells["n_runs"]).any()
    fig, path = _boundary_figure(straddling)
    ax = fig.axes[0]
    # the limiting-KG line through the fitted limits, at every Hs
    lines = [ln for ln in ax.get_lines() if ln.get_color() == "#d62728"
             and np.isfinite(np.asarray(ln.get_ydata(), float)).sum() >= 2]
    assert lines, "no limiting-KG line drawn"
    y = np.asarray(lines[0].get_ydata(), float)
    assert y == pytest.approx(logistic.sort_values("hs_m")["kg_limit_m"].to_numpy(), abs=1e-9)
    assert any(isinstance(c, PolyCollection) for c in ax.collections), "no interval band"
    # the PNG itself holds the line's colour (the red of the logistic limit)
    import matplotlib.image as mpimg

    img = mpimg.imread(path)[..., :3]
    red = np.all(np.abs(img - np.array([0xD6, 0x27, 0x28]) / 255.0) < 0.02, axis=-1)
    assert red.sum() > 200
    # every marker is in the legend
    labels = [t.get_text() for t in fig.legends[0].get_texts()]
    assert any("passes MSC.141" in t for t in labels)
    assert any("fails MSC.141" in t for t in labels)
    assert any("limiting KG (logistic)" in t for t in labels)


def test_no_zero_capsize_cell_is_drawn_as_failing(too_few):
    cells = pd.read_parquet(too_few / "cells.parquet", use_threads=False)
    assert (cells["n_capsize"] == 0).all() and (cells["n_runs"] < 10).all()
    fig, _ = _boundary_figure(too_few)
    labels = [t.get_text() for t in fig.legends[0].get_texts()]
    assert not any("fails" in t for t in labels)
    assert any("no MSC.141 verdict" in t for t in labels)
    n_markers = sum(len(c.get_offsets()) for c in fig.axes[0].collections
                    if isinstance(c, PathCollection))
    assert n_markers == len(cells)

    from shipstab_cli.report.figures import plot_cells

    fig, _ = drawn(plot_cells, too_few)
    texts = [t.get_text() for t in fig.axes[0].texts]
    assert texts and all("fail" not in t for t in texts)
    assert all("no verdict" in t for t in texts if t.startswith("0/"))


def test_report_and_terminal_say_no_verdict(too_few):
    res = run("report", too_few)
    assert res.exit_code == 0, res.output
    md = (too_few / "report.md").read_text()
    assert "0 fail" in md and f"{NO_VERDICT}" in md and "cells pass" not in md
    cells_rows = [ln for ln in md.splitlines() if ln.startswith("| 3.") or ln.startswith("| 3 ")]
    assert cells_rows and not any("| fail |" in ln for ln in cells_rows)
    term = run("boundary", too_few)
    assert term.exit_code == 0 and "too-few-runs" in term.output


# -- presets ----------------------------------------------------------------------------------


def test_quick_keeps_the_case_grid_and_says_nothing(tmp_path):
    case = write(tmp_path, kg="[3.0]", hs="[2.0, 3.0, 4.0]", n=1)
    res = run("validate", case, "--preset", "quick")
    assert res.exit_code == 0, res.output
    assert "replaces" not in res.stderr
    assert "Hs grid       3 values: 2, 3, 4 m" in res.stdout
    assert "runs          9 = 1 KG x 3 (Hs, Tp) x 3 realisations, 120 s each" in res.stdout


def test_a_preset_that_sets_a_grid_says_so(tmp_path):
    case = write(tmp_path, kg="[3.0, 4.0]", hs="[2.0, 3.0, 4.0]", n=1)
    preset = tmp_path / "mine.yaml"
    preset.write_text("seaway: {hs: [1.0], tp: [4.5]}\nsimulation: {duration: 5}\n")
    res = run("validate", case, "--preset", preset)
    assert res.exit_code == 0, res.output
    notes = [ln for ln in res.stderr.splitlines() if ln.startswith("note:")]
    assert len(notes) == 2
    assert "preset mine replaces the case's seaway.hs ([2, 3, 4]) with [1]" in notes[0]
    assert "seaway.tp (4*sqrt(hs)) with [4.5]" in notes[1]
    assert "runs          2 = 2 KG x 1 (Hs, Tp) x 1 realisations, 5 s each" in res.stdout
    swept = run("sweep", case, "--preset", preset, "-j", "1", "-o", tmp_path / "o", "--quiet")
    assert swept.exit_code == 0, swept.output
    assert "note: preset mine replaces the case's seaway.hs" in swept.stderr
    # a preset may not change the ship or its KG grid
    bad = tmp_path / "bad.yaml"
    bad.write_text("loading: {kg: [3.5]}\n")
    res = run("validate", case, "--preset", bad)
    assert res.exit_code == 2 and "loading: unknown key" in res.stderr


# -- the start state and what a run reports -----------------------------------------------------


def test_max_roll_is_that_of_the_motion_not_the_start(tmp_path):
    case = write(tmp_path, kg="[3.0]", n=1)
    res = run("simulate", case, "--kg", "3.0", "--initial-heel", "5", "--duration", "40",
              "--json")
    assert res.exit_code == 0, res.output
    row = json.loads(res.stdout)
    # calm water: a 5° start decays (5 % of critical) and the ramp-in (10 s) is left out
    assert 0.0 < row["max_abs_roll_deg"] < 5.0
    help_text = run("simulate", "--help").output
    assert "1 deg of heel toward" in help_text and "calm-water surface" in help_text


def test_roll_figure_draws_the_capsize_thresholds(tmp_path):
    from shipstab_cli.report import figures

    case = write(tmp_path, kg="[3.0]", n=1)
    ts = tmp_path / "run.parquet"
    res = run("simulate", case, "--kg", "3.0", "--hs", "2", "--duration", "30",
              "--timeseries", ts)
    assert res.exit_code == 0, res.output
    fig, _ = drawn(figures.plot_run, ts)
    roll_ax = fig.axes[0]
    levels = sorted({round(float(ln.get_ydata()[0]), 6) for ln in roll_ax.get_lines()
                     if len(set(np.asarray(ln.get_ydata(), float))) == 1})
    assert {-30.0, -20.0, 20.0, 30.0} <= set(levels)


def test_plot_takes_a_seaway_file(tmp_path):
    case = write(tmp_path, kg="[3.0]", n=1)
    eta = tmp_path / "eta.parquet"
    assert run("seaway", case, "--hs", "2", "--seed", "1", "-o", eta).exit_code == 0
    res = run("plot", eta)
    assert res.exit_code == 0, res.output
    assert (tmp_path / "eta.png").is_file()


def test_capsize_time_histogram_counts_whole_runs(straddling):
    from shipstab_cli.report import figures

    fig, _ = drawn(figures.plot_capsize_times, straddling)
    ticks = fig.axes[0].get_yticks()
    assert np.allclose(ticks, np.round(ticks))
