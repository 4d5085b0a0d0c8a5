"""The Python API (design §9) against the CLI it underlies: the same case, the same numbers.

A 40 x 10 x 5 m box barge (T 2.5 m), no radiation, 60 s runs. Each API call is compared
with the CLI command that prints or writes the same thing; the tables of ``ss.sweep`` must
equal those ``shipstab sweep`` writes, bit for bit (``wall_s`` aside).
"""

from __future__ import annotations

import json
import math
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pandas as pd
import pyarrow.parquet as pq
import pytest
from click.testing import CliRunner

import shipstab_cli as ss
from shipstab_cli.cli import main

BARGE = """\
schema_version: 1
name: api-barge
hull:
  box: {length: 40, breadth: 10, depth: 5}
  panel_size: 2.5
loading:
  displacement: 1025
  lcg: 20
  kg: [3.0, 4.5, 5.5]
  radii_of_gyration: {roll: 3.5, pitch: 10, yaw: 10}
seaway:
  hs: [1.0, 2.0]
  tp: 4*sqrt(hs)
hydrodynamics: {radiation: none, roll_damping: {fraction_of_critical: 0.05}}
simulation: {duration: 60, time_step: 0.1, ramp: 10, realisations: 2}
"""


def strict(text: str):
    """json.loads that refuses NaN / Infinity tokens."""
    def bad(token: str):
        raise ValueError(f"not strict JSON: {token}")
    return json.loads(text, parse_constant=bad)


@pytest.fixture(scope="module")
def case_file(tmp_path_factory) -> Path:
    p = tmp_path_factory.mktemp("api") / "barge.yaml"
    p.write_text(BARGE)
    return p


def test_names_of_the_contract():
    for name in ("load_case", "hydrostatics", "simulate", "sweep", "CaseError"):
        assert callable(getattr(ss, name)), name
    assert ss.__version__


def test_load_case_raises_the_cli_error(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text(BARGE.replace("displacement: 1025", "displacement: -5"))
    with pytest.raises(ss.CaseError) as err:
        ss.load_case(bad)
    cli = CliRunner().invoke(main, ["validate", str(bad)])
    assert cli.exit_code == 2
    assert cli.stderr.strip().splitlines() == [str(i) for i in err.value.issues]


def test_load_case_raises_the_geometry_checks_too(tmp_path):
    # an opening that cuts no compartment is found when the ship is built, not by the schema
    bad = tmp_path / "hole.yaml"
    bad.write_text(BARGE + textwrap.dedent("""\
        compartments:
          - {name: mid, box: {x: [15, 25], y: [-4, 4], z: [0.5, 4]}, permeability: 0.9}
        openings:
          - {name: hole, rectangle: {side: starboard, x: [2, 3], z: [0.5, 1.0]}}
        """))
    with pytest.raises(ss.CaseError, match="hole"):
        ss.load_case(bad)


def test_hydrostatics_is_the_json_of_the_cli(case_file):
    case = ss.load_case(case_file)
    h = ss.hydrostatics(case, kg=3.0)
    cli = CliRunner().invoke(main, ["hydrostatics", str(case_file), "--kg", "3.0", "--json"])
    assert cli.exit_code == 0, cli.output
    assert strict(cli.stdout) == h
    # a box barge: KB = T/2, BM = B²/12T, T = 1025 t / (1.025 t/m³ · 40 · 10 m²) = 2.5 m
    assert h["draft_m"] == pytest.approx(2.5, abs=1e-6)
    assert h["kb_m"] == pytest.approx(1.25, abs=1e-6)
    assert h["bm_m"] == pytest.approx(100.0 / (12 * 2.5), abs=1e-6)
    assert h["gm_m"] == pytest.approx(1.25 + 100.0 / 30.0 - 3.0, abs=1e-6)


def test_simulate_is_the_cli_run(case_file, tmp_path):
    case = ss.load_case(case_file)
    row, ts = ss.simulate(case, kg=4.5, hs=2.0, seed=1)
    out = tmp_path / "run.parquet"
    cli = CliRunner().invoke(main, ["simulate", str(case_file), "--kg", "4.5", "--hs", "2.0",
                                    "--seed", "1", "--json", "--timeseries", str(out)])
    assert cli.exit_code == 0, cli.output
    cli_row = strict(cli.stdout)
    assert {k: v for k, v in row.items() if k != "wall_s"} == \
        {k: v for k, v in cli_row.items() if k != "wall_s"}
    written = pq.read_table(out, use_threads=False).to_pandas()
    pd.testing.assert_frame_equal(ts, written, check_exact=True)
    assert row["hs_m"] == 2.0 and row["tp_s"] == pytest.approx(4.0 * math.sqrt(2.0))
    assert row["outcome"] in ("survive", "capsize")
    assert np.isfinite(ts["roll_deg"]).all() and ts["t_s"].iloc[-1] == pytest.approx(60.0)


def test_sweep_tables_equal_the_clis(case_file, tmp_path):
    res = ss.sweep(case_file, jobs=1, out=tmp_path / "api")
    cli = CliRunner().invoke(main, ["sweep", str(case_file), "-j", "1", "-o",
                                    str(tmp_path / "cli"), "--quiet"])
    assert cli.exit_code == 0, cli.output
    for name in ("runs", "cells", "boundary"):
        got = getattr(res, name)
        want = pq.read_table(tmp_path / "cli" / f"{name}.parquet", use_threads=False).to_pandas()
        if name == "runs":
            got, want = got.drop(columns=["wall_s"]), want.drop(columns=["wall_s"])
        pd.testing.assert_frame_equal(got, want, check_exact=True)
    assert len(res.runs) == 3 * 2 * 2
    assert res.summary is not None and res.summary.n_tasks == 12
    assert res.runs.attrs["case_sha256"] == ss.load_case(case_file).sha256
    # read back later
    again = ss.open_sweep(tmp_path / "api")
    pd.testing.assert_frame_equal(again.cells, res.cells)


def test_sweep_refuses_a_busy_result_directory(case_file, tmp_path):
    from shipstab_cli.sweep.store import StoreError

    ss.sweep(case_file, out=tmp_path / "d")
    with pytest.raises(StoreError):
        ss.sweep(case_file, out=tmp_path / "d")  # neither resume nor force


SCRIPT = """\
import sys
import pandas as pd
import pyarrow.parquet as pq
import shipstab_cli as ss
df = pd.read_parquet(sys.argv[1])
t = pq.read_table(sys.argv[1])
r = ss.read_table(sys.argv[1])
assert len(df) == len(r) == t.num_rows > 0
"""


def test_scripts_reading_the_tables_exit_cleanly(case_file, tmp_path):
    """A script that imports shipstab and reads a table with plain pandas must exit 0.

    Without the exit guard (shipstab_cli/_exit_guard.py) such a script aborted at exit in
    ~5-10 % of runs here (SIGABRT, status 134, "terminate called without an active
    exception"); 20 clean runs in a row would happen by chance with probability < 0.36 at
    5 %, < 0.13 at 10 %.
    """
    res = ss.sweep(case_file, out=tmp_path / "s")
    script = tmp_path / "read.py"
    script.write_text(SCRIPT)
    runs = str(res.path / "runs.parquet")
    for _ in range(20):
        p = subprocess.run([sys.executable, str(script), runs], capture_output=True,
                           text=True, timeout=120)
        assert p.returncode == 0, (p.returncode, p.stderr[-500:])
        assert "terminate called" not in p.stderr
