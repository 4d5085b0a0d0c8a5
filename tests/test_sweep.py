"""The sweep: presets, tasks, determinism across -j and dask, SIGKILL + --resume, bad input,
``boundary`` recomputation, and the adaptive mode on a small barge.

Cases are a 40 x 10 x 5 m box barge (T 2.5 m, KMT 4.58 m), no radiation, 60 s runs: a run
takes ~0.1 s once numba has compiled.
"""

from __future__ import annotations

import hashlib
import json
import os
import signal
from pathlib import Path

import pandas as pd
import pyarrow.parquet as pq
import pytest
from click.testing import CliRunner
from sweep_kill import sigkill_sweep

from shipstab_cli.case import load_case
from shipstab_cli.cli import main
from shipstab_cli.results.schema import BOUNDARY_COLUMNS, CELL_COLUMNS, RUN_COLUMNS
from shipstab_cli.sweep.presets import (
    PresetError,
    apply_preset,
    grid_changes,
    load_preset,
    preset_names,
)
from shipstab_cli.sweep.tasks import Task, auto_batch_size, make_batches, task_matrix

BARGE = """\
schema_version: 1
name: {name}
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

TABLES = ("runs", "cells", "boundary")


def write_case(folder: Path, name: str = "tiny-barge", kg: str = "[3.0, 4.0, 4.5, 5.0, 5.5]",
               hs: str = "[1.0, 2.0]", n: int = 3, file: str | None = None) -> Path:
    p = folder / (file or f"{name}.yaml")
    p.write_text(BARGE.format(name=name, kg=kg, hs=hs, n=n))
    return p


def sweep(*args) -> object:
    return CliRunner().invoke(main, ["sweep", *[str(a) for a in args]])


def frames(d: Path) -> dict[str, pd.DataFrame]:
    out = {t: pq.read_table(d / f"{t}.parquet").to_pandas() for t in TABLES}
    out["runs"] = out["runs"].drop(columns=["wall_s"])
    return out


def assert_same_tables(a: Path, b: Path) -> None:
    fa, fb = frames(a), frames(b)
    for t in TABLES:
        pd.testing.assert_frame_equal(fa[t], fb[t], check_exact=True)
        ma = pq.read_schema(a / f"{t}.parquet").metadata
        mb = pq.read_schema(b / f"{t}.parquet").metadata
        assert ma == mb


def digest(d: Path) -> dict[str, str]:
    return {str(p.relative_to(d)): hashlib.sha256(p.read_bytes()).hexdigest()
            for p in sorted(d.rglob("*")) if p.is_file()}


@pytest.fixture(scope="module")
def work(tmp_path_factory) -> Path:
    return tmp_path_factory.mktemp("sweep")


@pytest.fixture(scope="module")
def tiny(work) -> Path:
    return write_case(work)


@pytest.fixture(scope="module")
def reference(work, tiny) -> Path:
    """The uninterrupted -j 1 sweep of the tiny case."""
    out = work / "ref"
    res = sweep(tiny, "-o", out, "-j", "1")
    assert res.exit_code == 0, res.output + res.stderr
    return out


# -- presets and tasks -------------------------------------------------------------------------


def test_presets_found_and_merged(tmp_path):
    assert {"quick", "res14"} <= set(preset_names())
    case = load_case(write_case(tmp_path, n=3))
    res14 = apply_preset(case, load_preset("res14"))
    assert res14.simulation.realisations == 10 and res14.simulation.duration == 1800
    assert res14.seaway.gamma == 3.3
    assert res14.seaway.tp_values(4.0) == pytest.approx((8.0,))
    assert res14.seaway.hs == case.seaway.hs  # the case's Hs grid stays
    assert res14.simulation.time_step == case.simulation.time_step  # not in the preset
    assert res14.sha256 == case.sha256 and res14.source_path == case.source_path
    quick = apply_preset(case, load_preset("quick"))
    # quick changes how long and how many, not the grid: the case's Hs, Tp and KG stay
    assert quick.seaway.hs == case.seaway.hs and quick.simulation.realisations == 3
    assert quick.loading.kg == case.loading.kg
    assert quick.simulation.duration == 120
    assert grid_changes(case, load_preset("quick")) == []
    # nested mappings merge key by key
    assert quick.simulation.capsize.mean_heel_window == 60
    assert quick.simulation.capsize.roll == case.simulation.capsize.roll
    assert apply_preset(case, None) is case


def test_preset_errors(tmp_path):
    with pytest.raises(PresetError, match="unknown preset 'nope'"):
        load_preset("nope")
    bad = tmp_path / "bad.yaml"
    bad.write_text("loading: {kg: 3}\n")
    with pytest.raises(PresetError, match="loading: unknown key"):
        load_preset(str(bad))
    worse = tmp_path / "worse.yaml"
    worse.write_text("simulation: {realisations: 0}\n")
    case = load_case(write_case(tmp_path))
    with pytest.raises(PresetError, match="simulation.realisations"):
        apply_preset(case, load_preset(str(worse)))


def test_task_matrix_and_batches(tmp_path):
    case = load_case(write_case(tmp_path, n=2))
    tasks = task_matrix(case)
    assert len(tasks) == 5 * 2 * 2 and tasks == sorted(tasks)
    # a case without variants is one variant named after it
    assert tasks[0] == Task(3.0, 1.0, 4.0, 0, "tiny-barge")
    batches = make_batches(reversed(tasks), 3)
    assert all(len({t.kg for t in b.tasks}) == 1 and b.kg == b.tasks[0].kg for b in batches)
    assert sorted(t for b in batches for t in b.tasks) == tasks
    assert max(len(b.tasks) for b in batches) == 3
    assert auto_batch_size(5000, 2, 60, 0.1) == 64
    assert auto_batch_size(490, 2, 1800, 0.05) == 5  # 36000 steps a run: small batches
    assert auto_batch_size(3, 4, 60, 0.1) == 1
    # guided: for several workers the batches shrink to single runs at the end, every task once
    big = [Task(kg, 2.0, 5.0, r, "v") for kg in (6.0, 6.5, 7.0, 7.5) for r in range(70)]
    sizes = [len(b.tasks) for b in make_batches(big, 22, jobs=2)]
    assert sorted(t for b in make_batches(big, 22, jobs=2) for t in b.tasks) == big
    assert sizes[0] == 22 and max(sizes) == 22 and sizes[-4:] == [1, 1, 1, 1]
    assert all(a >= b for a, b in zip(sizes[-12:], sizes[-11:], strict=False))
    assert [len(b.tasks) for b in make_batches(big, 22)] == [22, 22, 22, 4] * 4


# -- results -----------------------------------------------------------------------------------


def test_reference_tables(reference):
    f = frames(reference)
    runs = pq.read_table(reference / "runs.parquet")
    assert runs.column_names == list(RUN_COLUMNS)
    assert list(f["cells"].columns) == list(CELL_COLUMNS)
    assert list(f["boundary"].columns) == list(BOUNDARY_COLUMNS)
    assert len(f["runs"]) == 30 and len(f["cells"]) == 10 and len(f["boundary"]) == 4
    # design §7: a case without variants is one variant named after the case
    for t in TABLES:
        assert set(f[t]["variant"]) == {"tiny-barge"}
    keys = f["runs"][["kg_m", "hs_m", "tp_s", "realisation"]]
    assert not keys.duplicated().any()
    assert keys.equals(keys.sort_values(list(keys.columns)).reset_index(drop=True))
    assert set(f["runs"]["outcome"]) <= {"capsize", "survive", "diverged"}
    # KG 5.5 m (GM -0.9 m) capsizes, KG 3 m survives these seas
    assert (f["runs"].loc[f["runs"].kg_m == 5.5, "outcome"] == "capsize").all()
    assert (f["runs"].loc[f["runs"].kg_m == 3.0, "outcome"] == "survive").all()
    meta = pq.read_schema(reference / "boundary.parquet").metadata
    case = load_case(reference.parent / "tiny-barge.yaml")
    assert meta[b"case_sha256"].decode() == case.sha256
    assert meta[b"shipstab_version"]
    settings = json.loads(meta[b"settings"])
    assert settings["case"]["simulation"]["realisations"] == 3
    assert settings["sweep"]["kg_m"] == [3.0, 4.0, 4.5, 5.0, 5.5]
    assert not (reference / "parts").exists()


def test_determinism_jobs_and_dask(work, tiny, reference):
    """-j 1, -j 2 (loky) and a real dask LocalCluster of 2 worker processes: same tables."""
    j2 = work / "j2"
    res = sweep(tiny, "-o", j2, "-j", "2", "--quiet")
    assert res.exit_code == 0, res.output + res.stderr
    assert_same_tables(reference, j2)
    pytest.importorskip("distributed")
    dk = work / "dask"
    res = sweep(tiny, "-o", dk, "-j", "2", "--backend", "dask", "--quiet")
    assert res.exit_code == 0, res.output + res.stderr
    assert_same_tables(reference, dk)


def test_boundary_command_recomputes(work, reference):
    d = work / "recompute"
    d.mkdir()
    (d / "runs.parquet").write_bytes((reference / "runs.parquet").read_bytes())
    res = CliRunner().invoke(main, ["boundary", str(d)])
    assert res.exit_code == 0, res.output + res.stderr
    for t in ("cells", "boundary"):
        pd.testing.assert_frame_equal(pq.read_table(d / f"{t}.parquet").to_pandas(),
                                      pq.read_table(reference / f"{t}.parquet").to_pandas())
    res = CliRunner().invoke(main, ["boundary", str(work / "nothing-here")])
    assert res.exit_code == 2 and "no runs.parquet" in res.stderr


def test_sigkill_then_resume(work, tiny, reference):
    out = work / "killed"
    assert sigkill_sweep(tiny, out, 4, 120) == -signal.SIGKILL
    parts = out / "parts"
    assert not (out / "runs.parquet").exists()
    done = sum(pq.read_metadata(p).num_rows for p in parts.glob("part-*.parquet"))
    assert 4 <= done < 30
    res = sweep(tiny, "-o", out, "-j", "2", "--resume")
    assert res.exit_code == 0, res.output + res.stderr
    assert f"({30 - done} run now, {done} resumed)" in res.output
    assert_same_tables(reference, out)
    assert not parts.exists()


def test_bad_input_refused_nothing_overwritten(work, tiny, reference, tmp_path):
    before = digest(reference)
    # another case's results
    other = write_case(tmp_path, name="other-barge", kg="[3.0]", hs="[1.0]", n=1)
    res = sweep(other, "-o", reference)
    assert res.exit_code == 2
    assert "holds the results of another case" in res.stderr
    assert res.stderr.strip().count("\n") == 0  # one message
    assert digest(reference) == before
    # the same sweep again without --resume / --force
    res = sweep(tiny, "-o", reference)
    assert res.exit_code == 2 and "--resume" in res.stderr
    # other settings of the same case
    res = sweep(tiny, "-o", reference, "--preset", "quick", "--resume")
    assert res.exit_code == 2 and "other settings" in res.stderr
    # unknown preset: refused before the directory is even looked at
    fresh = tmp_path / "fresh"
    res = sweep(tiny, "-o", fresh, "--preset", "nope")
    assert res.exit_code == 2 and "unknown preset 'nope'" in res.stderr
    assert res.stderr.strip().count("\n") == 0
    assert not fresh.exists()
    # unwritable output directories
    blocker = tmp_path / "a-file"
    blocker.write_text("x")
    for target in (blocker, blocker / "sub"):
        res = sweep(tiny, "-o", target)
        assert res.exit_code == 2 and str(target) in res.stderr
    assert blocker.read_text() == "x"
    if os.geteuid() != 0:  # root writes anywhere
        locked = tmp_path / "locked"
        locked.mkdir(mode=0o555)
        res = sweep(tiny, "-o", locked / "out")
        assert res.exit_code == 2 and "not writable" in res.stderr
    # contradictory options
    res = sweep(tiny, "-o", fresh, "--resume", "--force")
    assert res.exit_code == 2
    res = sweep(tiny, "-o", fresh, "--backend", "loky", "--scheduler", "tcp://127.0.0.1:1")
    assert res.exit_code == 2
    assert not fresh.exists()
    assert digest(reference) == before


def test_force_replaces_other_results(tmp_path, reference):
    target = tmp_path / "replaced"
    target.mkdir()
    for t in TABLES:
        (target / f"{t}.parquet").write_bytes((reference / f"{t}.parquet").read_bytes())
    (target / "keep-me.txt").write_text("mine")
    other = write_case(tmp_path, name="other-barge", kg="[3.0]", hs="[1.0]", n=1)
    res = sweep(other, "-o", target, "--quiet")
    assert res.exit_code == 2  # identified from runs.parquet's metadata
    res = sweep(other, "-o", target, "--force", "--quiet")
    assert res.exit_code == 0, res.output + res.stderr
    meta = pq.read_schema(target / "runs.parquet").metadata
    assert meta[b"case_name"] == b"other-barge"
    assert len(pq.read_table(target / "runs.parquet")) == 1
    assert (target / "keep-me.txt").read_text() == "mine"


def test_adaptive_beats_the_grid(work):
    """Hs 2 m over 25 KG values 4.0-5.2 m, 10 realisations: the adaptive sweep uses <= 40 %
    of the grid's 250 runs for the grid's precision and lands inside its interval; -j 1 and
    -j 2 give the same adaptive tables."""
    case = write_case(work, name="adapt-barge", kg="{start: 4.0, stop: 5.2, step: 0.05}",
                      hs="[2.0]", n=10)
    full, adaptive = work / "full", work / "adaptive"
    res = sweep(case, "-o", full, "-j", "2", "--quiet")
    assert res.exit_code == 0, res.output + res.stderr
    res = sweep(case, "-o", adaptive, "-j", "2", "--adaptive")
    assert res.exit_code == 0, res.output + res.stderr
    f, a = frames(full), frames(adaptive)
    assert len(f["runs"]) == 250
    assert len(a["runs"]) <= 0.4 * 250
    fb = f["boundary"].set_index("method")
    ab = a["boundary"].set_index("method")
    assert fb.loc["logistic", "status"] == "ok" and ab.loc["logistic", "status"] == "ok"
    low, high = fb.loc["logistic", "kg_limit_low_m"], fb.loc["logistic", "kg_limit_high_m"]
    assert low <= ab.loc["logistic", "kg_limit_m"] <= high
    width_full = high - low
    width_adaptive = ab.loc["logistic", "kg_limit_high_m"] - ab.loc["logistic", "kg_limit_low_m"]
    # the plan stops at the grid's expected precision; 10 % for the scatter of a realised
    # profile interval about its expectation
    assert width_adaptive <= 1.1 * width_full
    # MSC.141 reading (docs/adaptive.md): the plan walks down from the transition and stops
    # at the first cell with no capsize in N runs, so it cannot see an isolated capsize
    # further below: its reading is an upper bound of the grid's, at a KG the grid passes
    # too, and every grid cell in between that capsized got fewer than N adaptive runs
    kg_a, kg_f = ab.loc["msc141", "kg_limit_m"], fb.loc["msc141", "kg_limit_m"]
    assert kg_a >= kg_f
    gc = f["cells"].set_index("kg_m")
    assert gc.loc[kg_a, "n_capsize"] == 0 and gc.loc[kg_a, "n_runs"] == 10
    ac = a["cells"].set_index("kg_m")
    for kg in gc.index[(gc.index > kg_f) & (gc.index < kg_a) & (gc["n_capsize"] > 0)]:
        assert kg not in ac.index or ac.loc[kg, "n_runs"] < 10, kg
    print(f"adaptive {len(a['runs'])} runs, width {width_adaptive:.4f} m vs the grid's "
          f"{width_full:.4f} m")
    # every adaptive run of a grid realisation (< N) is the full grid's run of the same
    # coordinates; the others are further seas of the cells near the limit (up to 3N)
    key = ["kg_m", "hs_m", "tp_s", "realisation"]
    merged = a["runs"].merge(f["runs"], on=key, suffixes=("", "_full"))
    assert len(merged) == int((a["runs"]["realisation"] < 10).sum())
    assert a["runs"]["realisation"].max() < 30
    assert (merged["outcome"] == merged["outcome_full"]).all()
    assert (merged["max_abs_roll_deg"] == merged["max_abs_roll_deg_full"]).all()
    # the plan depends on the finished runs only, not on how many processes ran them
    one_job = work / "adaptive-j1"
    res = sweep(case, "-o", one_job, "-j", "1", "--adaptive", "--quiet")
    assert res.exit_code == 0, res.output + res.stderr
    assert_same_tables(adaptive, one_job)


def test_progress_modes():
    import io

    from shipstab_cli.sweep.progress import Progress, format_seconds

    assert format_seconds(75) == "1m15s" and format_seconds(3725) == "1h02m"
    tty = io.StringIO()
    p = Progress(10, mode="tty", stream=tty)
    for _ in range(5):
        p.add(2, 1)
    p.close()
    text = tty.getvalue()
    assert "\r" in text and "10/10 runs (100 %)" in text and "capsizes 5" in text
    assert text.endswith("\n")
    plain = io.StringIO()
    p = Progress(100, mode="plain", stream=plain)
    for _ in range(100):
        p.add(1, 0)
    lines = plain.getvalue().splitlines()
    assert 5 <= len(lines) <= 11 and "\r" not in plain.getvalue()
    assert lines[-1].startswith("100/100 runs")
    quiet = io.StringIO()
    p = Progress(10, mode="quiet", stream=quiet)
    p.add(10, 3)
    p.message("hello")
    p.close()
    assert quiet.getvalue() == ""


def test_eta_leaves_out_the_workers_start_up():
    """Two workers whose first batches carry a 90-s start-up (a fresh kernel compile), then
    10 s per batch of 5 runs each: the steady rate is 1 run/s. Once both workers can have
    delivered a batch after the first one, the ETA is within 30 % of the true time left (it
    was 10× too long when the rate counted from the start of the runs, compile included)."""
    import io

    from shipstab_cli.sweep.progress import Progress, format_seconds

    now = [0.0]
    p = Progress(120, mode="tty", stream=io.StringIO(), workers=2, clock=lambda: now[0])
    p.start_runs()
    # worker A's and B's first batches (start-up + 10 s), then their next ones every 10 s
    for i, t in enumerate((100.0, 101.0, 110.0, 111.0, 120.0, 121.0, 130.0, 131.0)):
        now[0] = t
        p.add(5, 0)
        left = p.total - p.done  # runs; the true time left is `left` seconds (1 run/s)
        if i < 2:  # only the first batches: from the start of the runs
            assert p._eta(t) == format_seconds(t / p.done * left)
        else:
            eta = (t - 100.0) / (p.done - 5) * left
            assert p._eta(t) == format_seconds(eta) and 0.7 * left <= eta <= 1.1 * left
    assert p._eta(now[0]) == "1m11s"  # 31 s / 35 runs × 80 runs left (80 s in truth)
    # with the runs' own wall times the first batches give the ETA already: the first run of
    # each worker took 90 s (the compile), the others 2 s (one time unknown): 2 s × 110 / 2
    q = Progress(120, mode="quiet", workers=2, clock=lambda: now[0])
    now[0] = 0.0
    q.start_runs()
    for t in (100.0, 101.0):
        now[0] = t
        q.add(5, 0, [90.0, 2.0, 2.0, float("nan"), 2.0])
    assert q._eta(now[0]) == "1m50s"


def _plan_runs(plan, outcome, stop_after=None, partial=0):
    """Drive a SeriesPlan with outcome(kg, j) -> str; with stop_after=R, report only the first
    ``partial`` tasks of round R and stop (an interrupted sweep). Returns the set of runs."""
    done = set()
    for rnd in range(10_000):
        tasks = plan.next_tasks()
        if not tasks:
            return done
        if stop_after is not None and rnd == stop_after:
            tasks = tasks[:partial]
        for t in tasks:
            plan.record(t.kg, t.realisation, outcome(t.kg, t.realisation))
            done.add((t.kg, t.realisation))
        if stop_after is not None and rnd == stop_after:
            return done
    raise AssertionError("plan did not end")


@pytest.mark.parametrize("stop_after, partial", [(0, 3), (5, 10), (6, 30), (7, 3), (9, 4), (11, 2)])
def test_adaptive_plan_resumed_after_a_partial_round_makes_the_same_runs(stop_after, partial):
    """An adaptive series interrupted in the middle of a round (some of its runs finished, the
    others lost) and resumed with a fresh plan fed every finished run ends with exactly the
    runs of the uninterrupted plan: a partial round changes no decision. Outcomes: a broad,
    non-monotone transition (capsize with p rising from 0.3 to 1 over the grid, fixed per
    (KG, realisation)), where the MSC.141 walk and the interval cover both act."""
    from shipstab_cli.sweep.adaptive import SeriesPlan

    kgs = [6.0 + 0.125 * i for i in range(25)]

    def outcome(kg: float, j: int) -> str:
        u = ((int(round(kg * 1000)) * 7919 + j * 104729) % 1000) / 1000.0
        p = 0.0 if kg < 7.1 else min(1.0, 0.3 + max(0.0, kg - 8.0) * 0.8)
        return "capsize" if u < p else "survive"

    full = _plan_runs(SeriesPlan(kgs, 2.5, 6.3, 10), outcome)
    first = _plan_runs(SeriesPlan(kgs, 2.5, 6.3, 10), outcome, stop_after, partial)
    resumed = SeriesPlan(kgs, 2.5, 6.3, 10)
    for kg, j in first:
        resumed.record(kg, j, outcome(kg, j))
    rest = _plan_runs(resumed, outcome)
    assert not (rest & first)  # nothing run twice
    assert first | rest == full
    assert len(full) < 250
