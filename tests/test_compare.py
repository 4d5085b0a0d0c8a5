"""``shipstab compare`` and the CI gates: two sweeps of a case compared limit by limit and cell
by cell, the verdicts, the paired bootstrap, the gates' exit statuses, refusals of sweeps that
differ in more than the case, the Markdown / JSON outputs and the example CI job end to end.

Cases are 40 x 10 x 5 m box barges (T 2.5 m, KMT 4.58 m intact) without radiation, 60 s runs,
10 realisations: KG 3.8-5.0 m (step 0.2) x Hs 1, 2 m, whose logistic limits lie inside the grid
(about 4.8 m at both Hs). A run takes ~0.1 s, a sweep ~10-20 s on 2 cores.
"""

from __future__ import annotations

import json
import math
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq
import pytest
from click.testing import CliRunner

from shipstab_cli.cli import main
from shipstab_cli.results.compare import (
    Limit,
    compare_sweeps,
    holm,
    limit_verdict,
    mcnemar_exact,
    msc141_verdict,
    read_sweep,
)
from shipstab_cli.results.schema import RUN_COLUMNS
from shipstab_cli.results.stats import (
    boundary_table,
    cell_table,
    logistic_estimate,
    logistic_limit,
)

ROOT = Path(__file__).resolve().parents[1]
SHIPSTAB = Path(sys.executable).with_name("shipstab")

BARGE = """\
schema_version: 1
name: {name}
hull:
  box: {{length: 40, breadth: {breadth}, depth: 5}}
  panel_size: 2.5
loading:
  displacement: 1025
  lcg: 20
  kg: {kg}
  radii_of_gyration: {{roll: 3.5, pitch: 10, yaw: 10}}
{damage}seaway:
  hs: {hs}
  tp: 4*sqrt(hs)
hydrodynamics: {{radiation: none, roll_damping: {{fraction_of_critical: 0.05}}}}
simulation: {{duration: {duration}, time_step: 0.1, ramp: 10, realisations: {n}}}
"""

GRID = "{start: 3.8, stop: 5.0, step: 0.2}"
SHIFTED = "{start: 3.9, stop: 5.1, step: 0.2}"  # the same ship, its grid half a step higher

# two rooms amidships; the small opening floods room a, the enlarged one a and b
DAMAGE = """\
compartments:
  - {{name: a, box: {{x: [14, 20], y: [-5, 5], z: [0, 5]}}, permeability: 0.95}}
  - {{name: b, box: {{x: [20, 26], y: [-5, 5], z: [0, 5]}}, permeability: 0.95}}
openings:
  - {{name: hole, rectangle: {{side: starboard, x: [16, {x_aft}], z: [0.5, 3.5]}},
     discharge_coefficient: 0.6}}
"""


def write_case(folder: Path, file: str, *, name: str = "cmp-barge", breadth: float = 10,
               kg: str = GRID, hs: str = "[1.0, 2.0]", n: int = 10, duration: float = 60,
               opening_to: float | None = None) -> Path:
    damage = "" if opening_to is None else DAMAGE.format(x_aft=opening_to)
    p = folder / file
    p.write_text(BARGE.format(name=name, breadth=breadth, kg=kg, hs=hs, n=n,
                              duration=duration, damage=damage))
    return p


def cli(*args: object):
    return CliRunner().invoke(main, [str(a) for a in args])


def run_sweep(case: Path, out: Path, *extra: object) -> Path:
    res = cli("sweep", case, "-o", out, "-j", "2", "--quiet", *extra)
    assert res.exit_code == 0, res.output + res.stderr
    return out


def compare_json(*args: object) -> tuple[int, dict]:
    res = cli("compare", *args, "--json")
    assert res.exit_code in (0, 1), res.output + res.stderr
    return res.exit_code, json.loads(res.stdout, parse_constant=_no_constant)


def _no_constant(name: str) -> float:
    raise AssertionError(f"non-strict JSON constant {name}")


def limits(doc: dict) -> dict[float, dict]:
    return {row["hs_m"]: row for row in doc["limits"]}


def as_float(x) -> float:
    return math.nan if x is None else float(x)


@pytest.fixture(scope="module")
def work(tmp_path_factory) -> Path:
    return tmp_path_factory.mktemp("compare")


@pytest.fixture(scope="module")
def base_case(work) -> Path:
    return write_case(work, "base.yaml")


@pytest.fixture(scope="module")
def base(work, base_case) -> Path:
    return run_sweep(base_case, work / "base")


@pytest.fixture(scope="module")
def again(work) -> Path:
    """The same case from another file, swept into another directory."""
    return run_sweep(write_case(work, "again.yaml"), work / "again")


@pytest.fixture(scope="module")
def narrow(work) -> Path:
    """Breadth 9.5 m, same displacement: KMT 4.17 m instead of 4.58 m (same seeds)."""
    return run_sweep(write_case(work, "narrow.yaml", breadth=9.5), work / "narrow")


@pytest.fixture(scope="module")
def shifted(work) -> Path:
    return run_sweep(write_case(work, "shifted.yaml", kg=SHIFTED), work / "shifted")


@pytest.fixture(scope="module")
def renamed(work) -> Path:
    """The narrow ship under another case name: other seeds, so unpaired."""
    return run_sweep(write_case(work, "renamed.yaml", name="cmp-barge-b", breadth=9.5),
                     work / "renamed")


@pytest.fixture(scope="module")
def damaged(work) -> tuple[Path, Path]:
    """A damaged barge with the opening into room a, and with it enlarged into room b."""
    kg = "[3.4, 3.6, 3.8, 4.0, 4.2, 4.4]"
    small = run_sweep(write_case(work, "small.yaml", name="dmg-barge", kg=kg, opening_to=19),
                      work / "small")
    big = run_sweep(write_case(work, "big.yaml", name="dmg-barge", kg=kg, opening_to=23),
                    work / "big")
    return small, big


def clone(src: Path, dst: Path, edit=None, keep=None) -> Path:
    """A copy of a sweep directory's tables with ``edit(settings)`` applied to the settings
    metadata and only the rows ``keep(frame)`` of each table."""
    dst.mkdir()
    for name in ("runs", "cells", "boundary"):
        table = pq.read_table(src / f"{name}.parquet", use_threads=False)
        meta = dict(table.schema.metadata)
        settings = json.loads(meta[b"settings"])
        if edit is not None:
            edit(settings)
        meta[b"settings"] = json.dumps(settings).encode()
        if keep is not None:
            frame = table.to_pandas()
            table = pa.Table.from_pandas(frame[keep(frame)], preserve_index=False)
        pq.write_table(table.replace_schema_metadata(meta), dst / f"{name}.parquet")
    return dst


# -- pure functions ----------------------------------------------------------------------------


def test_logistic_estimate_is_logistic_limit_without_interval():
    rng = np.random.default_rng(7)
    statuses = set()
    for _ in range(150):
        kg = np.repeat(np.round(np.sort(rng.uniform(3, 6, int(rng.integers(1, 7)))), 2),
                       int(rng.integers(1, 10)))
        y = rng.random(kg.size) < 1 / (1 + np.exp(-rng.choice([0.5, 3, 40, -2])
                                                  * (kg - rng.uniform(3, 6))))
        fit = logistic_limit(kg, y)
        m, status = logistic_estimate(kg, y)
        statuses.add(status)
        assert status == fit.status
        assert (math.isnan(m) and math.isnan(fit.kg)) or m == fit.kg
        # weights count runs: the same as repeating them
        w = rng.integers(0, 3, kg.size)
        if w.sum():
            mw, sw = logistic_estimate(kg, y, w)
            mr, sr = logistic_estimate(np.repeat(kg, w), np.repeat(y, w))
            assert sw == sr
            assert (math.isnan(mw) and math.isnan(mr)) or mw == pytest.approx(mr, abs=1e-9)
    assert {"ok", "separated", "all-survive", "all-capsize", "no-trend"} <= statuses


def test_cell_tests_and_verdict_rules():
    # McNemar: 0 against 10 discordant pairs, two-sided 2 / 2^10
    assert mcnemar_exact(0, 10) == pytest.approx(2 / 1024, rel=1e-12)
    assert mcnemar_exact(3, 3) == 1.0 and mcnemar_exact(0, 0) == 1.0
    assert mcnemar_exact(1, 7) == pytest.approx(2 * 9 / 256, rel=1e-12)
    # Holm: p sorted 0.01, 0.02, 0.04 over m = 3 -> 0.03, 0.04, 0.04 (monotone)
    assert holm([0.04, 0.01, 0.02]) == pytest.approx([0.04, 0.03, 0.04])
    assert holm([0.5, 0.9]) == pytest.approx([1.0, 1.0])
    assert limit_verdict(-0.4, -0.1) == "worse" and limit_verdict(0.05, 0.3) == "better"
    assert limit_verdict(0.0, 0.0) == "same" and limit_verdict(-0.08, 0.1) == "same"
    assert limit_verdict(-0.2, 0.05) == "undecided" and limit_verdict(-math.inf, 0.1) == \
        "undecided"
    assert limit_verdict(-math.inf, -0.2) == "worse"
    assert limit_verdict(-0.2, 0.05, margin=0.25) == "same"
    assert limit_verdict(math.nan, math.nan) == "undecided"
    ok = Limit(4.2, 4.2, 4.4, "ok")
    assert msc141_verdict(ok, Limit(4.0, 4.0, 4.2, "ok")) == "worse"
    assert msc141_verdict(ok, Limit(4.4, 4.4, math.inf, "all-pass")) == "better"
    assert msc141_verdict(ok, ok) == "same"
    assert msc141_verdict(ok, Limit(math.nan, -math.inf, 3.4, "none-pass")) == "worse"
    assert msc141_verdict(ok, Limit(4.3, 4.3, math.inf, "all-pass")) == "undecided"  # grids
    assert msc141_verdict(ok, Limit(math.nan, math.nan, math.nan, "too-few-runs")) == \
        "no verdict"


def _shifted_tables(src: Path, shift: float, dst: Path) -> Path:
    """The sweep of ``src`` with every KG moved by ``shift`` (m) and the outcomes kept: a ship
    whose capsizes all happen ``shift`` higher in KG."""
    sweep = read_sweep(src)
    runs = sweep.runs.copy()
    runs["kg_m"] = runs["kg_m"] + shift
    cols = {c: runs[c].to_numpy() for c in RUN_COLUMNS}
    cols = {k: (v.astype(str) if v.dtype == object else v) for k, v in cols.items()}
    cells = cell_table(cols)
    bound = boundary_table(cols, cells)
    meta = {b"settings": json.dumps({**sweep.settings, "sweep": {
        **sweep.settings["sweep"], "kg_m": [k + shift for k in sweep.settings["sweep"]["kg_m"]]}})}
    dst.mkdir()
    for name, table in (("runs", cols), ("cells", cells), ("boundary", bound)):
        arrow = pa.table({k: pa.array(v) for k, v in table.items()})
        pq.write_table(arrow.replace_schema_metadata(meta), dst / f"{name}.parquet")
    return dst


def test_outcomes_moved_down_the_grid_are_worse_by_the_shift(work, base):
    """Outcomes moved 0.3 m down in KG (the ship capsizes 0.3 m lower): the paired
    bootstrap gives Δ = -0.3 m in every replicate (the logistic fit moves with its data), so
    the interval is [-0.3, -0.3] and the verdict worse; moved up: better by +0.3 m."""
    b = read_sweep(base)
    for shift, verdict in ((-0.3, "worse"), (0.3, "better")):
        moved = read_sweep(_shifted_tables(base, shift, work / f"moved{shift:+.1f}"))
        comp = compare_sweeps(b, moved)
        assert len(comp.limits) == 2
        for row in comp.limits:
            assert row.pairing == "paired"
            assert row.verdict == verdict
            assert row.delta_m == pytest.approx(shift, abs=1e-9)
            assert row.delta_low_m == pytest.approx(shift, abs=1e-6)
            assert row.delta_high_m == pytest.approx(shift, abs=1e-6)
            print(f"moved {shift:+.1f} m, Hs {row.hs_m:g}: Δ {row.delta_m:+.6f} "
                  f"[{row.delta_low_m:+.6f}, {row.delta_high_m:+.6f}] {row.verdict}")


# -- sweeps of real cases ----------------------------------------------------------------------


def test_same_case_twice_is_same_everywhere(base, again):
    b = read_sweep(base)
    fits = b.boundary[b.boundary["method"] == "logistic"]
    assert set(fits["status"]) <= {"ok", "separated"}  # finite limits inside the grid
    assert np.all((fits["kg_limit_m"] > 4.2) & (fits["kg_limit_m"] < 5.0))
    code, doc = compare_json(base, again, "--fail-on", "worse")
    assert code == 0
    assert doc["verdict"] == "same" and doc["counts"]["same"] == 2
    for row in doc["limits"]:
        lg = row["logistic"]
        assert row["pairing"] == "paired" and lg["verdict"] == "same"
        assert lg["delta_m"] == 0.0 and lg["delta_low_m"] == 0.0 and lg["delta_high_m"] == 0.0
        assert lg["base"]["kg"] == lg["new"]["kg"]
        assert row["msc141"]["verdict"] == "same"
    assert doc["significant_cells"] == [] and doc["cells_compared"] == 14
    assert all(c["p_value"] == 1.0 for c in doc["cells"])  # no discordant pair anywhere
    assert doc["gates"][0]["passed"] is True


def test_narrower_ship_is_worse(base, narrow):
    """B 9.5 m instead of 10 m at the same displacement lowers KMT by 0.41 m: the limit
    falls by about that, significantly (the whole paired interval below 0)."""
    code, doc = compare_json(base, narrow, "--fail-on", "worse")
    assert code == 1
    assert doc["verdict"] == "worse"
    for hs, row in limits(doc).items():
        lg = row["logistic"]
        print(f"narrow, Hs {hs:g}: base {lg['base']['kg']:.3f}, new {lg['new']['kg']:.3f}, "
              f"Δ {lg['delta_m']:+.3f} [{as_float(lg['delta_low_m']):+.3f}, "
              f"{as_float(lg['delta_high_m']):+.3f}] {row['pairing']}")
        assert lg["verdict"] == "worse"
        assert -0.7 < lg["delta_m"] < -0.2  # ΔKMT = -0.41 m
        assert as_float(lg["delta_high_m"]) < 0.0
        assert row["msc141"]["verdict"] in ("worse", "undecided")
    sig = doc["significant_cells"]
    assert sig and all(c["capsize_new"] > c["capsize_base"] for c in sig)
    assert all(c["test"] == "mcnemar-exact" and c["p_holm"] <= 0.05 for c in sig)
    assert "gate fail-on worse: FAIL" in doc["gates"][0]["line"]


def test_enlarged_opening_is_worse(damaged):
    """The opening enlarged from room a into room b too: damaged KMT 4.32 -> 4.13 m, lower
    freeboard; the limits fall (worse), and read the other way round, rise (better)."""
    small, big = damaged
    code, doc = compare_json(small, big, "--fail-on", "worse")
    assert code == 1 and doc["verdict"] == "worse"
    for hs, row in limits(doc).items():
        lg = row["logistic"]
        print(f"opening enlarged, Hs {hs:g}: base {lg['base']['status']} "
              f"[{as_float(lg['base']['low']):.3f}, {as_float(lg['base']['high']):.3f}], "
              f"new {as_float(lg['new']['kg']):.3f}, Δ [{as_float(lg['delta_low_m']):+.3f}, "
              f"{as_float(lg['delta_high_m']):+.3f}]")
        assert lg["verdict"] == "worse"
        assert as_float(lg["delta_high_m"]) < -0.1
    code, doc = compare_json(big, small, "--fail-on", "worse")
    assert code == 0 and doc["verdict"] == "better"
    assert all(r["logistic"]["verdict"] == "better" for r in doc["limits"])


def test_shifted_grid_is_not_worse(base, shifted):
    """The same ship with its KG grid half a step higher: the physics is the same, so the
    limit must not move — the verdict is same or undecided (never worse), Δ near 0."""
    code, doc = compare_json(base, shifted, "--fail-on", "worse")
    assert code == 0
    for hs, row in limits(doc).items():
        lg = row["logistic"]
        low, high = as_float(lg["delta_low_m"]), as_float(lg["delta_high_m"])
        print(f"shifted grid, Hs {hs:g}: Δ {lg['delta_m']:+.3f} [{low:+.3f}, {high:+.3f}] "
              f"{lg['verdict']}")
        assert row["pairing"] == "paired"
        assert lg["verdict"] in ("same", "undecided")
        assert low <= 0.0 <= high
        assert abs(lg["delta_m"]) < 0.15


def test_paired_interval_narrower_than_unpaired(base, narrow, shifted, renamed):
    """Common seeds: the paired bootstrap interval is narrower than the unpaired one of the
    same two sweeps where the capsizes are random in KG (both fits ``ok``), and no wider
    where the outcome is nearly fixed by KG (``separated``: the limits take only mid-gap
    values, so both intervals are a grid step wide); a renamed case has other seeds and is
    compared unpaired."""
    for other in (narrow, shifted):
        _, paired = compare_json(base, other)
        _, unpaired = compare_json(base, other, "--unpaired")
        random_seas = 0
        for hs in limits(paired):
            p, u = limits(paired)[hs], limits(unpaired)[hs]
            assert p["pairing"] == "paired" and u["pairing"] == "unpaired"
            wp = as_float(p["logistic"]["delta_high_m"]) - as_float(p["logistic"]["delta_low_m"])
            wu = as_float(u["logistic"]["delta_high_m"]) - as_float(u["logistic"]["delta_low_m"])
            fits = (p["logistic"]["base"]["status"], p["logistic"]["new"]["status"])
            print(f"{other.name}, Hs {hs:g} ({fits[0]}, {fits[1]}): paired width {wp:.3f} m, "
                  f"unpaired {wu:.3f} m")
            assert math.isfinite(wp) and math.isfinite(wu)
            assert wp <= wu + 1e-9
            if fits == ("ok", "ok"):
                random_seas += 1
                assert wp < wu
                if other == shifted:  # the same ship: most of the scatter is the seas'
                    assert wp < 0.7 * wu
        assert random_seas >= 1
    _, doc = compare_json(base, renamed)
    assert all(r["pairing"] == "unpaired" for r in doc["limits"])
    assert doc["new"]["case"] == "cmp-barge-b"
    assert all(c["test"] == "fisher-exact" for c in doc["cells"])
    seeds_b = set(read_sweep(base).runs["seed"])
    assert not seeds_b & set(read_sweep(renamed).runs["seed"])


def test_gates_exit_statuses(base, again):
    """--require-kg/--require-gm on the new sweep: 0 when they pass, 1 when one fails (a line
    per gate), 2 for an Hs the sweep lacks or options that do not go together."""
    b = read_sweep(base).boundary
    low2 = float(b[(b.method == "logistic") & (b.hs_m == 2.0)]["kg_limit_low_m"].iloc[0])
    msc2 = float(b[(b.method == "msc141") & (b.hs_m == 2.0)]["kg_limit_m"].iloc[0])
    gm_low = 4.583 - low2  # intact KMT of the barge, GM = KMT - KG
    cases = [
        (("--require-kg", round(low2 - 0.05, 2), "--at-hs", 2), 0, ["require-kg"]),
        (("--require-kg", round(low2 + 0.05, 2), "--at-hs", 2), 1, ["require-kg"]),
        (("--require-gm", round(gm_low + 0.05, 2), "--at-hs", 2), 0, ["require-gm"]),
        (("--require-gm", round(gm_low - 0.05, 2), "--at-hs", 2), 1, ["require-gm"]),
        (("--require-kg", msc2, "--at-hs", 2, "--gate-method", "msc141"), 0, ["require-kg"]),
        (("--require-kg", msc2 + 0.1, "--at-hs", 2, "--gate-method", "msc141"), 1,
         ["require-kg"]),
        # several gates: one failing fails the job, every gate prints its line
        (("--fail-on", "worse", "--require-kg", 4.0, "--at-hs", 1, "--at-hs", 2,
          "--require-gm", -5.0), 1, ["fail-on", "require-kg", "require-kg", "require-gm",
                                     "require-gm"]),
    ]
    for args, status, names in cases:
        res = cli("compare", base, again, *args)
        assert res.exit_code == status, (args, res.output, res.stderr)
        lines = [x for x in res.stdout.splitlines() if x.startswith("gate ")]
        assert [x.split()[1] for x in lines] == names
        assert all(x.endswith(")") and (": pass (" in x or ": FAIL (" in x) for x in lines)
        assert (": FAIL (" in res.stdout) == (status == 1)
    for args, needle in ((("--require-kg", 4.0, "--at-hs", 3), "no Hs 3 m (its Hs: 1, 2 m)"),
                         (("--require-kg", 4.0), "needs --at-hs"),
                         (("--at-hs", 2), "--at-hs is for")):
        res = cli("compare", base, again, *args)
        assert res.exit_code == 2 and needle in res.stderr, res.stderr
        assert "Traceback" not in res.output + res.stderr and not res.stdout


def test_refusals_name_what_differs(work, base, again, base_case):
    # another preset (quick: 3 realisations of 120 s): refused, every difference one line
    quick = run_sweep(base_case, work / "quick", "--preset", "quick")
    res = cli("compare", base, quick)
    assert res.exit_code == 2 and not res.stdout
    lines = res.stderr.splitlines()
    assert "sweeps differ in preset: none (base) vs quick (new)" in lines
    assert "sweeps differ in simulation.duration: 60 (base) vs 120 (new)" in lines
    assert "sweeps differ in sweep.realisations: 10 (base) vs 3 (new)" in lines
    assert "sweeps differ in simulation.realisations: 10 (base) vs 3 (new)" in lines
    assert "sweeps differ in simulation.capsize.mean_heel_window: 180 (base) vs 60 (new)" in lines
    assert "--accept preset" in lines[-1] and "Traceback" not in res.stderr
    res = cli("compare", base, quick, "--accept", "preset", "--accept", "simulation",
              "--accept", "sweep.realisations")
    assert res.exit_code == 0, res.stderr
    assert "accepted: sweeps differ in simulation.duration" in res.stdout
    # only the duration differs
    longer = clone(base, work / "longer",
                   edit=lambda s: s["case"]["simulation"].update(duration=90.0))
    res = cli("compare", base, longer)
    assert res.exit_code == 2
    assert res.stderr.splitlines()[0] == ("sweeps differ in simulation.duration: 60 (base) vs "
                                          "90 (new)")
    assert len(res.stderr.splitlines()) == 2
    assert cli("compare", base, longer, "--accept", "simulation.duration").exit_code == 0
    # a series only in the base sweep: refused; accepted, the common series are compared
    def one_sea(s):
        s["case"]["seaway"]["hs"] = [2.0]
        s["sweep"]["series"] = [x for x in s["sweep"]["series"] if x[0] == 2.0]
    hs2 = clone(base, work / "hs2", edit=one_sea, keep=lambda f: f["hs_m"] == 2.0)
    res = cli("compare", base, hs2)
    assert res.exit_code == 2
    assert any(x.startswith("sweeps differ in sweep.series: [(1, 4), (2, 5.66)] (base) vs "
                            "[(2, 5.66)] (new); only in base: [(1, 4)]")
               for x in res.stderr.splitlines())
    code, doc = compare_json(base, hs2, "--accept", "sweep.series", "--accept", "seaway.hs")
    assert code == 0 and [r["hs_m"] for r in doc["limits"]] == [2.0]
    assert doc["skipped"] == ["Hs 1 m, Tp 4 s: only in the base sweep, not compared"]
    # not sweeps, unfinished, busy
    (work / "empty").mkdir()
    for other, needle in ((work / "nowhere", "no such directory"),
                          (work / "empty", "no runs.parquet")):
        res = cli("compare", base, other)
        assert res.exit_code == 2 and needle in res.stderr and len(res.stderr.splitlines()) == 1
    from shipstab_cli.sweep.lock import hold

    with hold(again) as claim:
        claim()
        res = cli("compare", base, again)
    assert res.exit_code == 2 and "its sweep is still running" in res.stderr


def test_markdown_json_and_figure(work, base, narrow):
    md = work / "ci" / "summary.md"
    res = cli("compare", base, narrow, "--fail-on", "worse", "--require-kg", "4.2", "--at-hs",
              "2", "--markdown", md)
    assert res.exit_code == 1
    text = md.read_text()
    png = md.with_name("summary_boundary.png")
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "![limiting KG against Hs, base and new](summary_boundary.png)" in text
    assert "## shipstab compare: cmp-barge — **worse**" in text
    assert "| Hs (m) | Tp (s) | KG limit base (m) |" in text
    assert text.count("| **worse** |") == 2
    assert "- `gate fail-on worse: FAIL" in text and "- `gate require-kg >= 4.2 m" in text
    assert "http" not in text  # link-free
    assert f"wrote {md}, {png}" in res.stdout
    # the figure: base and new drawn
    from matplotlib.image import imread

    img = imread(png)
    assert img.shape[0] > 400 and img.shape[1] > 600
    red = (img[..., 0] > 0.75) & (img[..., 1] < 0.25) & (img[..., 2] < 0.25)
    blue = (img[..., 2] > 0.6) & (img[..., 0] < 0.25)
    assert red.sum() > 200 and blue.sum() > 200
    # --json: one strict JSON object on stdout, gates on stderr
    res = cli("compare", base, narrow, "--json", "--fail-on", "worse")
    doc = json.loads(res.stdout, parse_constant=_no_constant)
    assert res.exit_code == 1 and doc["verdict"] == "worse"
    assert res.stderr.startswith("gate fail-on worse: FAIL")
    # a write failure: one line, exit 2, nothing written
    blocker = work / "file"
    blocker.write_text("x")
    res = cli("compare", base, narrow, "--markdown", blocker / "summary.md")
    assert res.exit_code == 2 and len(res.stderr.splitlines()) == 1
    assert "cannot write the summary" in res.stderr and "Traceback" not in res.stderr
    assert blocker.read_text() == "x"
    res = cli("compare", base, narrow, "--markdown", work)
    assert res.exit_code == 2 and "is a directory" in res.stderr


def test_sweep_require_kg_gates_its_own_boundary(work, base, base_case):
    """shipstab sweep --require-kg: the gate on the sweep's own boundary (here a finished
    sweep resumed, so nothing runs again), exit 1 when it fails, 2 before running anything
    for an Hs the case lacks."""
    d = work / "gated"
    shutil.copytree(base, d)
    low2 = float(pd.read_parquet(d / "boundary.parquet").query(
        "method == 'logistic' and hs_m == 2.0")["kg_limit_low_m"].iloc[0])
    res = cli("sweep", base_case, "-o", d, "--resume", "--quiet", "--require-kg",
              round(low2 - 0.05, 2), "--at-hs", "2")
    assert res.exit_code == 0, res.output + res.stderr
    assert "0 run now" in res.stdout
    assert [x for x in res.stdout.splitlines() if x.startswith("gate ")] == [
        f"gate require-kg >= {round(low2 - 0.05, 2):g} m at Hs 2 m (logistic limit's lower "
        f"95 % bound): pass (Tp 5.66 s: {low2:.2f} m)"]
    res = cli("sweep", base_case, "-o", d, "--resume", "--quiet", "--require-kg",
              round(low2 + 0.05, 2), "--at-hs", "2", "--require-gm", "1.0")
    assert res.exit_code == 1
    gates = [x for x in res.stdout.splitlines() if x.startswith("gate ")]
    assert len(gates) == 2 and ": FAIL (" in gates[0] and ": pass (" in gates[1]
    fresh = work / "never"
    res = cli("sweep", base_case, "-o", fresh, "--require-kg", "4", "--at-hs", "3")
    assert res.exit_code == 2 and "--at-hs 3: the sweep has no Hs 3 m" in res.stderr
    assert not fresh.exists()


def test_cache_dir_override(monkeypatch, tmp_path):
    from shipstab_cli.hydrodynamics import database

    monkeypatch.delenv("SHIPSTAB_CACHE_DIR", raising=False)
    import platformdirs

    default = Path(platformdirs.user_cache_dir("shipstab")) / "hydrodb"
    assert database.default_cache_dir() == default
    monkeypatch.setenv("SHIPSTAB_CACHE_DIR", str(tmp_path / "c"))
    assert database.default_cache_dir() == tmp_path / "c" / "hydrodb"
    monkeypatch.setenv("SHIPSTAB_CACHE_DIR", "")
    assert database.default_cache_dir() == default


def test_example_ci_job_end_to_end(tmp_path):
    """scripts/ci_example.sh as a CI system runs it (sh, environment variables, 2 jobs,
    quick preset): the baseline swept from BASELINE_CASE, an unchanged case passes (exit 0,
    summary written and appended to GITHUB_STEP_SUMMARY), a narrower ship fails (exit 1)."""
    base = write_case(tmp_path, "base.yaml", name="ci-barge", hs="[2.0]")
    narrow = write_case(tmp_path, "narrow.yaml", name="ci-barge", hs="[2.0]", breadth=9.5)
    step = tmp_path / "step_summary.md"
    env = {**os.environ, "PATH": f"{SHIPSTAB.parent}{os.pathsep}{os.environ['PATH']}",
           "BASELINE_DIR": str(tmp_path / "baseline"), "BASELINE_CASE": str(base),
           "JOBS": "2", "SHIPSTAB_CACHE_DIR": str(tmp_path / "cache"),
           "GITHUB_STEP_SUMMARY": str(step)}
    for case, out, status in ((base, "job1", 0), (narrow, "job2", 1)):
        t0 = time.perf_counter()
        proc = subprocess.run(["sh", str(ROOT / "scripts" / "ci_example.sh")],
                              env={**env, "CASE": str(case), "OUT": str(tmp_path / out)},
                              cwd=tmp_path, capture_output=True, text=True, timeout=600)
        wall = time.perf_counter() - t0
        print(f"ci job {out}: exit {proc.returncode} in {wall:.1f} s")
        assert proc.returncode == status, proc.stdout + proc.stderr
        summary = (tmp_path / out / "summary.md").read_text()
        assert (tmp_path / out / "summary_boundary.png").is_file()
        assert ("— **same**" if status == 0 else "— **worse**") in summary
        assert "no reading (n < 10)" in summary  # 3 realisations: no MSC.141 reading
        assert "Traceback" not in proc.stderr
    assert "ci: no baseline sweep" in proc.stdout or (tmp_path / "baseline" / "runs.parquet"
                                                      ).is_file()
    text = step.read_text()
    assert text.count("## shipstab compare: ci-barge") == 2
    assert (tmp_path / "cache").is_dir()


def test_variants_matched_by_name(base, narrow):
    """Sweeps with a ``variant`` column (design §7): variants are compared by name, each with
    its own limits; a variant present in one sweep only is refused unless accepted."""
    from shipstab_cli.results.compare import IncomparableError, SweepTables

    def two(names: tuple[str, str], dirs: tuple[Path, Path]) -> SweepTables:
        parts = [read_sweep(d) for d in dirs]
        tables = {}
        for key in ("runs", "cells", "boundary"):
            frames = [getattr(p, key).assign(variant=n) for p, n in zip(parts, names,
                                                                         strict=True)]
            tables[key] = pd.concat(frames, ignore_index=True)
        return SweepTables(tables["runs"], tables["cells"], tables["boundary"],
                           parts[0].settings, "two")

    old = two(("wide", "slim"), (base, base))
    new = two(("wide", "slim"), (base, narrow))
    comp = compare_sweeps(old, new)
    verdicts = {(r.variant, r.hs_m): r.verdict for r in comp.limits}
    assert verdicts == {("slim", 1.0): "worse", ("slim", 2.0): "worse",
                        ("wide", 1.0): "same", ("wide", 2.0): "same"}
    assert all(c.p_value == 1.0 for c in comp.cells if c.variant == "wide")
    assert min(c.p_value for c in comp.cells if c.variant == "slim") < 0.01
    assert len(comp.cells) == 28  # Holm over both variants' cells
    other = two(("wide", "other"), (base, narrow))
    with pytest.raises(IncomparableError, match="sweeps differ in variants"):
        compare_sweeps(old, other)
    comp = compare_sweeps(old, other, accept=["variants"])
    assert {r.variant for r in comp.limits} == {"wide"}
