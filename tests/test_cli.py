"""Command line: validate and hydrostatics, including every class of bad input."""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from shipstab_cli.cli import main
from shipstab_cli.geometry.boxes import box_mesh
from shipstab_cli.geometry.mesh import TriMesh
from shipstab_cli.geometry.stl import write_stl_binary

ROOT = Path(__file__).resolve().parents[1]
CASES = ROOT / "cases"

BOX = """\
schema_version: 1
name: box
hull:
  box: {{length: 100.0, breadth: {breadth}, depth: 10.0}}
  panel_size: 2.5
loading:
  displacement: {displacement}
  lcg: 50.0
  kg: {kg}
  radii_of_gyration: {{roll: 7.0, pitch: 25.0, yaw: 25.0}}
compartments:
  - {{name: mid, box: {{x: [40.0, 60.0], y: {comp_y}, z: [0.0, 10.0]}}, permeability: 1.0}}
openings:
  - name: damage
    res14: {{x_centre: {x_centre}, side: starboard}}
"""


def write_box(tmp_path: Path, **kw) -> Path:
    values = dict(breadth=20.0, displacement=10250.0, kg="[5.0, 6.0]", comp_y="[-10.0, 10.0]",
                  x_centre=50.0)
    values.update(kw)
    p = tmp_path / "box.yaml"
    p.write_text(BOX.format(**values))
    return p


def run(*args: str):
    return CliRunner().invoke(main, [str(a) for a in args])


def line_of(path: Path, text: str) -> int:
    return next(i for i, line in enumerate(path.read_text().splitlines(), 1) if text in line)


def test_validate_box_summary(tmp_path):
    p = write_box(tmp_path)
    r = run("validate", p)
    assert r.exit_code == 0, r.output
    assert "10250.00 t at draft 5.000 m" in r.output
    assert "mid" in r.output and "open to the sea" in r.output
    assert "res14" in r.output


def test_hydrostatics_json_box_exact(tmp_path):
    p = write_box(tmp_path)
    r = run("hydrostatics", p, "--kg", "6", "--heel", "0,10,30", "--json")
    assert r.exit_code == 0, r.output
    d = json.loads(r.output)
    assert set(d) == {"displacement_t", "draft_m", "trim_deg", "heel_deg", "kb_m", "bm_m",
                      "kmt_m", "gm_m", "floodwater_t", "gz", "gml_m", "awp_m2",
                      "wetted_area_m2", "upright_stable", "loll_deg", "loll_angles_deg",
                      "gm_loll_m", "loll_search_deg", "status"}
    assert d["status"] == "stable" and d["loll_deg"] is None
    assert d["draft_m"] == pytest.approx(5.0, abs=1e-9)
    assert d["gm_m"] == pytest.approx(2.5 + 400 / 60 - 6.0, abs=1e-9)
    assert d["kmt_m"] == pytest.approx(2.5 + 400 / 60, abs=1e-9)
    assert [g["heel_deg"] for g in d["gz"]] == [0.0, 10.0, 30.0]
    assert d["gz"][2]["gz_m"] == pytest.approx(2.02591, abs=5e-6)
    assert d["floodwater_t"] == 0.0


def test_hydrostatics_damaged_json_lost_buoyancy(tmp_path):
    p = write_box(tmp_path)
    r = run("hydrostatics", p, "--kg", "6", "--damaged", "--json")
    assert r.exit_code == 0, r.output
    d = json.loads(r.output)
    t2 = 5.0 * 100.0 / 80.0
    assert d["draft_m"] == pytest.approx(t2, abs=1e-9)
    assert d["gm_m"] == pytest.approx(t2 / 2 + 80 * 20**3 / 12 / 10_000 - 6.0, abs=1e-9)
    assert d["floodwater_t"] == pytest.approx(1.025 * 20 * 20 * t2, rel=1e-12)


def test_hydrostatics_readable_table(tmp_path):
    r = run("hydrostatics", write_box(tmp_path), "--kg", "6")
    assert r.exit_code == 0
    assert "GM transverse" in r.output and "3.1667 m" in r.output


def test_draft_instead_of_displacement():
    r = run("hydrostatics", CASES / "wigley.yaml", "--kg", "4", "--heel", "0", "--json")
    assert r.exit_code == 0, r.output
    d = json.loads(r.output)
    assert d["draft_m"] == pytest.approx(6.25, abs=1e-6)
    assert abs(d["trim_deg"]) < 1e-6


@pytest.mark.parametrize("name", ["box_barge", "wigley", "roro_ntua", "dtmb5415"])
def test_example_cases_validate(name):
    r = run("validate", CASES / f"{name}.yaml")
    assert r.exit_code == 0, r.output
    assert "valid" in r.output


# -- bad input: file, YAML path, line, what was expected; exit 2; no traceback -------------


def test_schema_error_names_file_line_and_path(tmp_path):
    p = write_box(tmp_path, breadth=-20.0)
    r = run("validate", p)
    assert r.exit_code == 2
    assert f"{p}:{line_of(p, 'breadth')}: hull.box.breadth: must be > 0 (got -20.0)" in r.output


def test_all_errors_of_a_file_at_once(tmp_path):
    p = write_box(tmp_path, breadth=-20.0, kg="[-1.0]")
    text = p.read_text().replace("panel_size: 2.5", "panel_size: 2.5\n  colour: red")
    p.write_text(text)
    r = run("validate", p)
    assert r.exit_code == 2
    lines = [ln for ln in r.output.splitlines() if ln.startswith(str(p))]
    assert len(lines) == 3
    assert any("hull.colour: unknown key" in ln for ln in lines)
    assert any("loading.kg" in ln for ln in lines)


def test_displacement_the_hull_cannot_float(tmp_path):
    p = write_box(tmp_path, displacement=30000.0)
    r = run("validate", p)
    assert r.exit_code == 2
    assert (f"{p}:{line_of(p, 'displacement')}: loading.displacement: the hull cannot float "
            "30000.0 t: fully immersed it displaces 20500.0 t") in r.output


def test_compartment_not_inside_the_hull(tmp_path):
    p = write_box(tmp_path, comp_y="[-10.0, 14.0]")
    r = run("validate", p)
    assert r.exit_code == 2
    assert f"{p}:{line_of(p, 'name: mid')}: compartments[0] 'mid': not inside the hull" in r.output


def test_opening_that_cuts_no_compartment(tmp_path):
    p = write_box(tmp_path, x_centre=10.0)
    r = run("validate", p)
    assert r.exit_code == 2
    line = line_of(p, '- name: damage')
    assert f"{p}:{line}: openings[0] 'damage': cuts no compartment" in r.output


def _mesh_case(tmp_path: Path, mesh: TriMesh) -> Path:
    write_stl_binary(mesh, tmp_path / "hull.stl")
    p = tmp_path / "mesh.yaml"
    p.write_text("schema_version: 1\nname: m\nhull:\n  mesh: {file: hull.stl}\nloading:\n"
                 "  draft: 1.0\n  kg: 1.0\n  radii_of_gyration: {roll: 1, pitch: 3, yaw: 3}\n")
    return p


def test_mesh_not_closed(tmp_path):
    m = box_mesh((0, 10), (-1, 1), (0, 2), 1.0)
    p = _mesh_case(tmp_path, TriMesh(m.vertices, m.faces[3:]))
    r = run("validate", p)
    assert r.exit_code == 2
    assert f"{p}:4: hull.mesh.file:" in r.output and "is not closed" in r.output


def test_mesh_not_oriented(tmp_path):
    m = box_mesh((0, 10), (-1, 1), (0, 2), 1.0)
    f = m.faces.copy()
    f[:5] = f[:5, ::-1]
    p = _mesh_case(tmp_path, TriMesh(m.vertices, f))
    r = run("validate", p)
    assert r.exit_code == 2
    assert "hull.mesh.file:" in r.output and "not consistently oriented" in r.output


def test_negative_intact_gm_is_a_warning_listing_the_kgs(tmp_path):
    # box: KMT = 2.5 + 6.667 = 9.167 m
    p = write_box(tmp_path, kg="[6.0, 9.5, 10.0]")
    r = run("validate", p)
    assert r.exit_code == 0
    assert (f"warning: {p}:{line_of(p, 'kg:')}: loading.kg: KG 9.5, 10 m give negative intact "
            "GM (KMT = 9.167 m)") in r.output


def test_bad_input_from_the_shell_has_no_traceback(tmp_path):
    p = write_box(tmp_path, breadth=-20.0)
    out = tmp_path / "should_not_exist.json"
    proc = subprocess.run([sys.executable, "-m", "shipstab_cli.cli", "hydrostatics", str(p),
                           "--json"], capture_output=True, text=True, cwd=tmp_path)
    assert proc.returncode == 2
    assert "Traceback" not in proc.stderr
    assert "hull.box.breadth: must be > 0 (got -20.0)" in proc.stderr
    assert proc.stdout == ""
    assert not out.exists()


def test_missing_case_file(tmp_path):
    r = run("validate", tmp_path / "nope.yaml")
    assert r.exit_code == 2
    assert "nope.yaml" in r.output


def test_roro_damaged_condition_matches_seed_table_3():
    """Seed 001 Table 3 (damaged, KG 6.914 m): KMT 9.166 m, GM 2.252 m — matched within 0.02 m
    by the example's flare (cases/roro_ntua.yaml explains the choice). The damaged draft,
    5.67 m, is 0.43 m below Table 3's mean 6.10 m (FP 5.768, AP 6.44): the rooms are sized
    within the hull's wing tanks, so this is a known departure, bounded here at 0.5 m."""
    r = run("hydrostatics", CASES / "roro_ntua.yaml", "--kg", "6.914", "--damaged", "--heel",
            "0", "--json")
    assert r.exit_code == 0, r.output
    d = json.loads(r.output)
    assert d["kmt_m"] == pytest.approx(9.166, abs=0.02)
    assert d["gm_m"] == pytest.approx(2.252, abs=0.02)
    assert d["draft_m"] == pytest.approx(6.10, abs=0.5)
    assert d["floodwater_t"] > 0.2 * 4538.56
    assert math.isfinite(d["gz"][0]["gz_m"]) and abs(np.asarray(d["gz"][0]["gz_m"])) < 1e-6


def test_offsets_hull_case(tmp_path):
    """An offsets hull read from a CSV path relative to the case file."""
    src = CASES / "geometry" / "roro_offsets_example.csv"
    (tmp_path / "geo").mkdir()
    (tmp_path / "geo" / "ship.csv").write_text(src.read_text())
    p = tmp_path / "offsets.yaml"
    p.write_text("schema_version: 1\nname: offsets-ship\nhull:\n  offsets: {file: geo/ship.csv}\n"
                 "  panel_size: 1.0\nloading:\n  draft: 3.4\n  kg: 4.0\n"
                 "  radii_of_gyration: {roll: 5, pitch: 15, yaw: 15}\n")
    r = run("hydrostatics", p, "--heel", "0,10", "--json")
    assert r.exit_code == 0, r.output
    d = json.loads(r.output)
    assert d["draft_m"] == pytest.approx(3.4, abs=1e-6)
    assert d["gz"][1]["gz_m"] > 0.0


RUN_COLUMNS = {"case", "variant", "damage", "kg_m", "gm_intact_m", "gm_damaged_m", "hs_m",
               "tp_s", "gamma", "heading_deg", "realisation", "seed", "duration_s", "outcome",
               "capsize_mode",
               "time_to_capsize_s", "max_abs_roll_deg", "mean_heel_final_deg",
               "max_floodwater_t", "final_floodwater_t", "wall_s"}


def _sim_case(tmp_path: Path, radiation: str = "none") -> Path:
    p = tmp_path / "sim.yaml"
    p.write_text(
        "schema_version: 1\nname: sim-box\nhull:\n  box: {length: 40.0, breadth: 10.0, depth: 5.0}"
        "\n  panel_size: 2.5\nloading:\n  displacement: 1025.0\n  lcg: 20.0\n  kg: [3.0]\n"
        "  radii_of_gyration: {roll: 3.5, pitch: 10.0, yaw: 10.0}\n"
        "compartments:\n  - {name: mid, box: {x: [15.0, 25.0], y: [-5.0, 5.0], z: [0.5, 5.0]}}\n"
        "openings:\n  - {name: hole, rectangle: {side: starboard, x: [19.0, 21.0], "
        "z: [0.5, 1.0]}}\n"
        "seaway: {hs: [1.0], tp: 6.0}\n"
        f"hydrodynamics: {{radiation: {radiation}, roll_damping: {{fraction_of_critical: 0.05}}}}\n"
        "simulation: {duration: 30, time_step: 0.05, ramp: 5, start: intact}\n")
    return p


def test_simulate_json_is_one_run_row_and_timeseries_has_the_columns(tmp_path):
    p = _sim_case(tmp_path)
    ts = tmp_path / "out" / "run.parquet"
    r = run("simulate", p, "--kg", "3", "--hs", "1", "--seed", "2", "--timeseries", ts,
            "--json")
    assert r.exit_code == 0, r.output
    row = json.loads(r.output)
    model = row.pop("model")
    assert set(row) == RUN_COLUMNS
    assert row["outcome"] == "survive" and row["duration_s"] == pytest.approx(30.0)
    # the run's model constants: heading lines per mode (k = M ω_n², c = 2 ζ M ω_n with the
    # case's default 120 s / 40 s, ζ 0.7) and the roll damping (5 % of critical, linear)
    lines = model["heading_lines"]
    assert set(lines) == {"surge", "sway", "yaw"}
    for mode, period in (("surge", 120.0), ("sway", 120.0), ("yaw", 40.0)):
        d = lines[mode]
        wn = 2 * math.pi / period
        assert d["period_s"] == period and d["fraction_of_critical"] == 0.7
        assert d["damping"] == pytest.approx(2 * 0.7 * d["stiffness"] / wn, rel=1e-12)
        assert d["settling_time_s"] == pytest.approx(math.log(100) / (0.7 * wn), rel=1e-12)
    assert lines["sway"]["stiffness"] == pytest.approx(1025.0e3 * (2 * math.pi / 120) ** 2)
    rd = model["roll_damping"]
    assert rd["method"] == "fraction_of_critical" and rd["b44_linear_Nms"] > 0.0
    assert row["damage"] == "hole" and row["final_floodwater_t"] > 0.0
    import pyarrow.parquet as pq

    t = pq.read_table(ts)
    assert {"t_s", "x_m", "y_m", "z_m", "roll_deg", "pitch_deg", "yaw_deg", "wave_m",
            "water_mid_t"} <= set(t.column_names)
    assert t.num_rows == 301  # 10 Hz over 30 s
    assert t.schema.metadata[b"case_sha256"].decode() == __import__("hashlib").sha256(
        p.read_bytes()).hexdigest()


def test_simulate_same_seed_same_result(tmp_path):
    p = _sim_case(tmp_path)
    a = json.loads(run("simulate", p, "--kg", "3", "--hs", "1", "--seed", "4", "--json").output)
    b = json.loads(run("simulate", p, "--kg", "3", "--hs", "1", "--seed", "4", "--json").output)
    a.pop("wall_s"), b.pop("wall_s")
    assert a == b


@pytest.mark.parametrize("args", [["--regular-height", "1"], ["--hs", "1", "--regular-height",
                                                              "1", "--period", "6"]])
def test_simulate_bad_wave_options(tmp_path, args):
    r = run("simulate", _sim_case(tmp_path), "--kg", "3", *args)
    assert r.exit_code == 2
    assert "regular" in r.output


def test_commands_give_the_garbage_collector_back(tmp_path):
    """The one-shot commands run with the cyclic collector held off (cli._held): afterwards
    it is enabled again if it was -- after a run, after bad input (exit 2), after another
    command -- and left off if the caller had it off."""
    import gc

    p = _sim_case(tmp_path)
    assert gc.isenabled()
    r = run("simulate", p, "--kg", "3", "--duration", "1", "--json")
    assert r.exit_code == 0, r.output
    assert gc.isenabled()
    r = run("simulate", p, "--kg", "3", "--regular-height", "1")
    assert r.exit_code == 2
    assert gc.isenabled()
    r = run("hydrostatics", p, "--kg", "3", "--json")
    assert r.exit_code == 0, r.output
    assert gc.isenabled()
    gc.disable()
    try:
        r = run("simulate", p, "--kg", "3", "--duration", "1", "--json")
        assert r.exit_code == 0, r.output
        assert not gc.isenabled()
    finally:
        gc.enable()
