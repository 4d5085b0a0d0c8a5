"""Tests of shipstab_cli.case: YAML case file -> validated Case, and its error messages."""

from __future__ import annotations

import hashlib
import math
import textwrap
from pathlib import Path

import pytest

from shipstab_cli.case import (
    Case,
    CaseError,
    Expression,
    ExpressionError,
    Issue,
    load_case,
    parse_expression,
)

MINIMAL = """\
schema_version: 1
name: minimal
hull:
  box: {length: 100, breadth: 20, depth: 14}
loading:
  draft: 5.0
  kg: 7.0
  radii_of_gyration: {roll: 7.6, pitch: 25.0, yaw: 25.0}
"""

FULL = """\
schema_version: 1
name: roro-demo
description: every section given
environment: {water_density: 1025.0, gravity: 9.81, water_depth: .inf}
hull:
  box: {length: 100, breadth: 20, depth: 14}
  panel_size: 1.5
loading:
  displacement: 10250
  lcg: 50.0
  tcg: 0.1
  kg: {start: 6.0, stop: 9.0, step: 0.5}
  radii_of_gyration: {roll: 7.6, pitch: 25.0, yaw: 25.0}
compartments:
  - {name: engine_room, box: {x: [40, 60], y: [-10, 10], z: [1, 8]}, permeability: 0.85}
  - name: vehicle_deck
    hull_bounded: {x: [5, 95], z: [8, 14]}
openings:
  - name: damage
    res14: {x_centre: 50.0, side: starboard, width: 3.0}
    discharge_coefficient: 0.6
  - {name: hole, rectangle: {side: port, x: [29, 31], z: [0.5, 0.7]}}
  - name: duct
    between: [engine_room, vehicle_deck]
    rectangle: {x: 40.0, y: [-1, 1], z: [1, 2]}
  - {name: vent, polygon: {side: starboard, points: [[10, 1], [12, 1], [11, 2]]}}
seaway:
  spectrum: jonswap
  gamma: 3.3
  hs: [4.0, 1.0, 2.0, 3.0]
  tp: 4*sqrt(hs)
  heading: damage-facing
  components: 120
hydrodynamics:
  radiation: {file: data/db.nc}
  roll_damping: {linear: 1.0e6, quadratic: 2.0e7}
simulation:
  start: intact
  duration: 1200
  time_step: 0.1
  ramp: 20
  realisations: 12
  capsize: {roll: 35, mean_heel: 22, mean_heel_window: 120}
  heading_lines: {period: 100, yaw_period: 30, damping: 0.3}
"""


def write(tmp_path: Path, text: str, name: str = "case.yaml") -> Path:
    path = tmp_path / name
    path.write_text(textwrap.dedent(text))
    return path


def errors_of(path: Path) -> CaseError:
    with pytest.raises(CaseError) as info:
        load_case(path)
    return info.value


def line_containing(path: Path, needle: str) -> int:
    for number, line in enumerate(path.read_text().splitlines(), start=1):
        if needle in line:
            return number
    raise AssertionError(f"{needle!r} not in {path}")


def with_seaway(tp: str, hs: str = "[1.0, 4.0]") -> str:
    return MINIMAL + f"seaway:\n  hs: {hs}\n  tp: {tp}\n"


# -- valid cases ------------------------------------------------------------------------------


def test_full_case_round_trips(tmp_path: Path) -> None:
    (tmp_path / "data").mkdir()
    (tmp_path / "data" / "db.nc").write_bytes(b"x")
    path = write(tmp_path, FULL)
    case = load_case(path)

    assert case.name == "roro-demo" and case.description == "every section given"
    assert case.environment.water_depth == math.inf
    assert case.hull.kind == "box" and case.hull.spec.breadth == 20.0
    assert case.hull.panel_size == 1.5
    assert case.loading.displacement == 10250.0 and case.loading.draft is None
    assert case.loading.lcg == 50.0 and case.loading.trim is None and case.loading.tcg == 0.1
    assert case.loading.kg == (6.0, 6.5, 7.0, 7.5, 8.0, 8.5, 9.0)
    assert case.loading.radii_of_gyration.roll == 7.6
    assert [c.name for c in case.compartments] == ["engine_room", "vehicle_deck"]
    assert case.compartments[0].box.x == (40.0, 60.0)
    assert case.compartments[0].permeability == 0.85
    assert case.compartments[1].kind == "hull_bounded"
    assert case.compartments[1].hull_bounded.y is None
    assert case.compartments[1].permeability == 0.95
    damage, hole, duct, vent = case.openings
    assert damage.kind == "res14" and damage.res14.width == 3.0 and not damage.internal
    assert hole.rectangle.side == "port" and hole.rectangle.x == (29.0, 31.0)
    assert duct.internal and duct.between == ("engine_room", "vehicle_deck")
    assert duct.rectangle.x == 40.0 and duct.rectangle.y == (-1.0, 1.0)
    assert duct.discharge_coefficient == 0.6
    assert vent.polygon.points == [(10.0, 1.0), (12.0, 1.0), (11.0, 2.0)]
    assert case.seaway is not None
    assert case.seaway.hs == (1.0, 2.0, 3.0, 4.0)
    assert isinstance(case.seaway.tp, Expression) and str(case.seaway.tp) == "4*sqrt(hs)"
    assert case.seaway.tp_values(4.0) == (8.0,)
    assert case.seaway.heading == "damage-facing" and case.seaway.components == 120
    assert case.hydrodynamics.radiation.file == (tmp_path / "data" / "db.nc").resolve()
    assert case.hydrodynamics.roll_damping.kind == "linear"
    assert case.hydrodynamics.roll_damping.quadratic == 2.0e7
    assert case.simulation.start == "intact" and case.simulation.realisations == 12
    assert case.simulation.capsize.mean_heel_window == 120.0
    hl = case.simulation.heading_lines
    assert (hl.period, hl.yaw_period, hl.damping) == (100.0, 30.0, 0.3)

    assert case.source_path == path.resolve() and case.source_path.is_absolute()
    assert case.sha256 == hashlib.sha256(path.read_bytes()).hexdigest()

    # what model_dump(mode="json") gives (e.g. into Parquet metadata) validates back to the same
    again = Case.model_validate(case.model_dump(mode="json"))
    assert again.model_dump() == case.model_dump()


def test_defaults_of_optional_sections(tmp_path: Path) -> None:
    case = load_case(write(tmp_path, MINIMAL))
    assert case.seaway is None
    assert case.compartments == [] and case.openings == []
    assert case.environment.water_density == 1025.0 and case.environment.gravity == 9.81
    assert case.hull.panel_size == 2.0
    assert case.loading.kg == (7.0,) and case.loading.tcg == 0.0
    assert case.hydrodynamics.radiation == "capytaine"
    assert case.hydrodynamics.roll_damping.fraction_of_critical == 0.05
    assert case.hydrodynamics.roll_damping.kind == "fraction_of_critical"
    sim = case.simulation
    assert (sim.start, sim.duration, sim.time_step, sim.ramp, sim.realisations) == (
        "damaged-equilibrium",
        1800.0,
        0.1,  # dynamics.model.DEFAULT_TIME_STEP
        30.0,
        10,
    )
    assert (sim.capsize.roll, sim.capsize.mean_heel) == (30.0, 20.0)


def test_seaway_default_tp_expression(tmp_path: Path) -> None:
    case = load_case(write(tmp_path, MINIMAL + "seaway: {hs: 4.0}\n"))
    assert case.seaway.spectrum == "jonswap" and case.seaway.gamma == 3.3
    assert str(case.seaway.tp) == "4*sqrt(hs)"
    assert case.seaway.tp_values(4.0) == pytest.approx((8.0,))
    assert case.seaway.tp_values(1.0) == pytest.approx((4.0,))


# -- ranges -----------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("7.5", (7.5,)),
        ("8", (8.0,)),
        ("[8.0, 6.0, 7.0]", (6.0, 7.0, 8.0)),
        ("{start: 6.0, stop: 7.0, step: 0.25}", (6.0, 6.25, 6.5, 6.75, 7.0)),
        ("{start: 0.1, stop: 0.3, step: 0.1}", (0.1, 0.2, 0.3)),  # stop kept despite rounding
        ("{start: 6.0, stop: 6.9, step: 0.5}", (6.0, 6.5)),  # stop not on the grid
        ("{start: 6.0, stop: 6.0, step: 1.0}", (6.0,)),
    ],
)
def test_range_forms(tmp_path: Path, text: str, expected: tuple[float, ...]) -> None:
    case = load_case(write(tmp_path, MINIMAL.replace("kg: 7.0", f"kg: {text}")))
    assert case.loading.kg == pytest.approx(expected)
    assert isinstance(case.loading.kg, tuple)


@pytest.mark.parametrize(
    ("text", "path", "message"),
    [
        ("[]", "loading.kg", "must not be empty"),
        ("{start: 6.0, stop: 9.0, step: 0}", "loading.kg.step", "must be > 0 (got 0.0)"),
        ("{start: 6.0, stop: 9.0, step: -1}", "loading.kg.step", "must be > 0 (got -1.0)"),
        ("{start: 9.0, stop: 6.0, step: 0.5}", "loading.kg.stop", "must be >= start"),
        ("{start: 1.0, stop: 2.0, step: 1.0e-5}", "loading.kg", "more than 10000 values"),
        ("{start: 1.0, stop: 2.0}", "loading.kg.step", "required"),
        ("{start: 1, stop: 2, step: 1, by: 3}", "loading.kg.by", "unknown key"),
        ("[6.0, -1.0]", "loading.kg[1]", "must be > 0 (got -1.0)"),
        ("[6.0, abc]", "loading.kg[1]", "must be a number (got 'abc')"),
        ("0", "loading.kg", "must be > 0 (got 0.0)"),
        ("abc", "loading.kg", "must be a number, a list of numbers or {start, stop, step}"),
    ],
)
def test_bad_ranges(tmp_path: Path, text: str, path: str, message: str) -> None:
    case_path = write(tmp_path, MINIMAL.replace("kg: 7.0", f"kg: {text}"))
    err = errors_of(case_path)
    assert len(err.issues) == 1, str(err)
    issue = err.issues[0]
    assert issue.path == path
    assert message in issue.message
    assert issue.line == line_containing(case_path, "kg:")


def test_range_of_exactly_max_values_is_allowed(tmp_path: Path) -> None:
    text = MINIMAL.replace("kg: 7.0", "kg: {start: 1, stop: 10000, step: 1}")
    assert len(load_case(write(tmp_path, text)).loading.kg) == 10000


# -- tp expressions ---------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("tp", "expected"),
    [
        ("4*sqrt(hs)", (8.0,)),
        ("'2 + 3 * hs ^ 2 / 8'", (8.0,)),
        ("12.5", (12.5,)),
        ("[10, 8]", (8.0, 10.0)),
        ("{start: 8, stop: 10, step: 1}", (8.0, 9.0, 10.0)),
    ],
)
def test_tp_forms(tmp_path: Path, tp: str, expected: tuple[float, ...]) -> None:
    case = load_case(write(tmp_path, with_seaway(tp)))
    assert case.seaway.tp_values(4.0) == pytest.approx(expected)


@pytest.mark.parametrize(
    ("tp", "fragment"),
    [
        ("4*sqrt(hs", "expected ')' but found end of expression at column 10"),
        ("\"__import__('os')\"", "unknown function '__import__'"),
        ("4*sqrt(hz)", "unknown name 'hz'"),
        ("hs; 3", "unexpected character ';' at column 3"),
        ("10 - 3*hs", "gives -2.0 s at hs = 4.0 (must be > 0)"),
        ("sqrt(hs - 2)", "cannot evaluate"),
    ],
)
def test_bad_tp_expression(tmp_path: Path, tp: str, fragment: str) -> None:
    path = write(tmp_path, with_seaway(tp))
    err = errors_of(path)
    assert [i.path for i in err.issues] == ["seaway.tp"], str(err)
    assert fragment in err.issues[0].message
    assert err.issues[0].line == line_containing(path, "tp:")


def test_expression_parser() -> None:
    e = parse_expression("4*sqrt(hs)")
    assert e.evaluate(hs=4.0) == 8.0 and str(e) == "4*sqrt(hs)"
    assert parse_expression("-2**2").evaluate() == -4.0
    assert parse_expression("2^3^2").evaluate() == 512.0  # right-associative
    assert parse_expression("2**-1 + 1e-3").evaluate() == pytest.approx(0.501)
    assert parse_expression("abs(-hs) + exp(0) + log(1)").evaluate(hs=2) == 3.0
    assert parse_expression("(1 + 2) * 3 - 4 / 2").evaluate() == 7.0
    with pytest.raises(ExpressionError) as info:
        parse_expression("4*sqrt(hs")
    assert info.value.column == 10
    with pytest.raises(ExpressionError) as info:
        parse_expression("1 + __import__('os').system('true')")
    assert info.value.column == 5 and "__import__" in info.value.message
    for bad in ["", "hs +", "4 hs", "()", "sqrt", "hs(2)", "1 ** ", "2 $ 3"]:
        with pytest.raises(ExpressionError):
            parse_expression(bad)
    with pytest.raises(ExpressionError):
        parse_expression("1/(hs - 1)").evaluate(hs=1.0)


# -- error messages ---------------------------------------------------------------------------


def test_negative_breadth_exact_message(tmp_path: Path) -> None:
    path = write(tmp_path, MINIMAL.replace("breadth: 20", "breadth: -20"))
    err = errors_of(path)
    assert str(err) == f"{path}:4: hull.box.breadth: must be > 0 (got -20.0)"
    assert err.issues == [Issue(str(path), 4, "hull.box.breadth", "must be > 0 (got -20.0)")]


def test_file_label_is_the_path_as_given(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    (tmp_path / "cases").mkdir()
    write(tmp_path, MINIMAL.replace("breadth: 20", "breadth: -20"), "cases/x.yaml")
    monkeypatch.chdir(tmp_path)
    with pytest.raises(CaseError) as info:
        load_case("cases/x.yaml")
    assert str(info.value) == "cases/x.yaml:4: hull.box.breadth: must be > 0 (got -20.0)"


def test_unknown_key_with_its_line(tmp_path: Path) -> None:
    text = MINIMAL.replace(
        "  box: {length: 100, breadth: 20, depth: 14}",
        "  box:\n    length: 100\n    breadht: 20\n    depth: 14",
    )
    path = write(tmp_path, text)
    messages = {(i.path, i.line): i.message for i in errors_of(path).issues}
    line = line_containing(path, "breadht")
    assert messages[("hull.box.breadht", line)] == (
        "unknown key (expected one of: length, breadth, depth)"
    )
    assert messages[("hull.box.breadth", line_containing(path, "box:"))] == "required"


def test_unknown_top_level_key(tmp_path: Path) -> None:
    path = write(tmp_path, MINIMAL + "seeway: {hs: 1}\n")
    (issue,) = errors_of(path).issues
    assert issue.path == "seeway" and issue.line == line_containing(path, "seeway")
    assert issue.message.startswith("unknown key (expected one of: schema_version, name,")


def test_missing_key_and_wrong_type(tmp_path: Path) -> None:
    text = MINIMAL.replace("  kg: 7.0\n", "").replace("length: 100", "length: abc")
    path = write(tmp_path, text)
    lines = [str(i) for i in errors_of(path).issues]
    assert f"{path}:4: hull.box.length: must be a number (got 'abc')" in lines
    assert f"{path}:5: loading.kg: required" in lines
    assert len(lines) == 2


def test_no_pydantic_noise(tmp_path: Path) -> None:
    text = MINIMAL.replace("draft: 5.0", "draft: [5]") + "compartments: {a: 1}\nopenings: [3]\n"
    err = errors_of(write(tmp_path, text))
    text = "\n".join(i.message for i in err.issues)
    assert "pydantic" not in text and "Input should" not in text and "http" not in text
    assert {i.path for i in err.issues} >= {"loading.draft", "compartments", "openings[0]"}
    assert "must be a list (got a mapping)" in text and "must be a mapping (got 3)" in text


def test_two_hull_kinds(tmp_path: Path) -> None:
    text = MINIMAL.replace(
        "hull:\n", "hull:\n  wigley: {length: 100, breadth: 20, draft: 5, depth: 10}\n"
    )
    path = write(tmp_path, text)
    (issue,) = errors_of(path).issues
    assert issue.path == "hull" and issue.line == 3
    assert issue.message == (
        "exactly one of box, wigley, parametric, offsets, mesh (got box, wigley)"
    )


def test_no_hull_kind(tmp_path: Path) -> None:
    text = MINIMAL.replace("  box: {length: 100, breadth: 20, depth: 14}", "  panel_size: 1.0")
    (issue,) = errors_of(write(tmp_path, text)).issues
    assert issue.path == "hull" and issue.message.endswith("(got none)")


@pytest.mark.parametrize(
    ("replacement", "got"),
    [("draft: 5.0\n  displacement: 10250", "displacement, draft"), ("tcg: 0.0", "none")],
)
def test_displacement_and_draft_both_or_neither(tmp_path: Path, replacement: str, got: str) -> None:
    path = write(tmp_path, MINIMAL.replace("draft: 5.0", replacement))
    (issue,) = errors_of(path).issues
    assert issue.path == "loading" and issue.line == line_containing(path, "loading:")
    assert issue.message == f"exactly one of displacement, draft (got {got})"


def test_lcg_and_trim_at_most_one(tmp_path: Path) -> None:
    path = write(tmp_path, MINIMAL.replace("draft: 5.0", "draft: 5.0\n  lcg: 50\n  trim: 0.5"))
    (issue,) = errors_of(path).issues
    assert (issue.path, issue.message) == ("loading", "at most one of lcg, trim (got lcg, trim)")


COMPARTMENTS = """\
compartments:
  - {name: engine_room, box: {x: [40, 60], y: [-10, 10], z: [1, 8]}}
  - {name: aux_room, box: {x: [30, 40], y: [-10, 10], z: [1, 8]}}
"""


def test_duplicate_compartment_names(tmp_path: Path) -> None:
    text = MINIMAL + COMPARTMENTS.replace("aux_room", "engine_room")
    path = write(tmp_path, text)
    (issue,) = errors_of(path).issues
    assert issue.path == "compartments[1].name"
    assert issue.line == 11
    assert "duplicate compartment name 'engine_room'" in issue.message


def test_between_names_an_unknown_compartment(tmp_path: Path) -> None:
    text = (
        MINIMAL
        + COMPARTMENTS
        + "openings:\n"
        + "  - name: duct\n"
        + "    between: [engine_room, store]\n"
        + "    rectangle: {x: 40.0, y: [-1, 1], z: [1, 2]}\n"
    )
    path = write(tmp_path, text)
    (issue,) = errors_of(path).issues
    assert issue.path == "openings[0].between"
    assert issue.line == line_containing(path, "between:")
    assert issue.message == "unknown compartment 'store' (compartments: engine_room, aux_room)"


def test_between_needs_two_different_compartments_and_a_rectangle(tmp_path: Path) -> None:
    text = (
        MINIMAL
        + COMPARTMENTS
        + "openings:\n"
        + "  - {name: a, between: [aux_room, aux_room], rectangle: {x: 40, y: [0, 1], z: [1, 2]}}\n"
        + "  - {name: b, between: [aux_room, engine_room], res14: {x_centre: 40, side: port}}\n"
        + "  - {name: c, rectangle: {x: 40, z: [1, 2]}}\n"
    )
    issues = errors_of(write(tmp_path, text)).issues
    found = {(i.path, i.message.split(" (")[0]) for i in issues}
    assert ("openings[0].between", "must name two different compartments") in found
    assert any(p == "openings[1].between" and "res14" in m for p, m in found)
    assert ("openings[2].rectangle.side", "required for an opening in the shell") in found
    assert any(p == "openings[2].rectangle.x" for p, _ in found)
    assert len(issues) == 4


def test_relative_file_paths_resolved_against_case_dir(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    (tmp_path / "cases" / "geo").mkdir(parents=True)
    (tmp_path / "cases" / "geo" / "ship.stl").write_text("solid x\nendsolid x\n")
    text = MINIMAL.replace(
        "  box: {length: 100, breadth: 20, depth: 14}",
        "  mesh: {file: geo/ship.stl, scale: 2.0, translate: [1, 0, 0]}",
    )
    write(tmp_path, text, "cases/ship.yaml")
    monkeypatch.chdir(tmp_path)
    case = load_case("cases/ship.yaml")
    assert case.hull.kind == "mesh"
    assert case.hull.mesh.file == (tmp_path / "cases" / "geo" / "ship.stl").resolve()
    assert case.hull.mesh.file.is_absolute()
    assert case.hull.mesh.scale == 2.0 and case.hull.mesh.translate == (1.0, 0.0, 0.0)


def test_missing_referenced_file(tmp_path: Path) -> None:
    text = MINIMAL.replace(
        "  box: {length: 100, breadth: 20, depth: 14}", "  offsets:\n    file: ship.csv"
    )
    path = write(tmp_path, text)
    (issue,) = errors_of(path).issues
    assert issue.path == "hull.offsets.file" and issue.line == line_containing(path, "file:")
    assert issue.message == f"file not found: {(tmp_path / 'ship.csv').resolve()}"


def test_duplicate_yaml_key(tmp_path: Path) -> None:
    text = MINIMAL.replace("  draft: 5.0\n", "  draft: 5.0\n  kg: 6.0\n")
    path = write(tmp_path, text)
    (issue,) = errors_of(path).issues
    assert issue.path == "loading.kg" and issue.line == 8
    assert issue.message == "duplicate key (first given on line 7)"


def test_yaml_syntax_error(tmp_path: Path) -> None:
    path = write(tmp_path, MINIMAL.replace("kg: 7.0", "kg: [7.0, 8.0"))
    (issue,) = errors_of(path).issues
    assert issue.path == "" and issue.line is not None and issue.column is not None
    assert issue.message.startswith("YAML syntax error")
    assert str(issue).startswith(f"{path}:{issue.line}:{issue.column}: YAML syntax error")


def test_case_file_not_found_or_not_a_mapping(tmp_path: Path) -> None:
    missing = tmp_path / "nope.yaml"
    (issue,) = errors_of(missing).issues
    assert str(issue) == f"{missing}: case file not found: {missing.resolve()}"
    (issue,) = errors_of(write(tmp_path, "- 1\n- 2\n", "list.yaml")).issues
    assert "must be a YAML mapping" in issue.message and issue.path == ""
    (issue,) = errors_of(write(tmp_path, "", "empty.yaml")).issues
    assert "empty" in issue.message


def test_schema_version_must_be_one(tmp_path: Path) -> None:
    path = write(tmp_path, MINIMAL.replace("schema_version: 1", "schema_version: 2"))
    (issue,) = errors_of(path).issues
    assert (issue.path, issue.line, issue.message) == ("schema_version", 1, "must be 1 (got 2)")


def test_all_errors_reported_together(tmp_path: Path) -> None:
    text = """\
    schema_version: 1
    name: many-errors
    hull:
      box: {length: 100, breadth: -20, depth: 14, colour: red}
    loading:
      draft: 5.0
      kg: [6.0, -1.0]
      radii_of_gyration: {roll: 7.6, pitch: 25.0}
    compartments:
      - {name: room, box: {x: [60, 40], y: [-10, 10], z: [1, 8]}, permeability: 1.5}
      - {name: room, box: {x: [40, 60], y: [-10, 10], z: [1, 8]}}
    seaway:
      hs: [1, 2]
      tp: 4*sqrt(hz)
      components: 0
    simulation:
      duration: 10
      time_step: 20
    """
    path = write(tmp_path, text)
    err = errors_of(path)
    got = {(i.path, i.line) for i in err.issues}
    assert got == {
        ("hull.box.breadth", 4),
        ("hull.box.colour", 4),
        ("loading.kg[1]", 7),
        ("loading.radii_of_gyration.yaw", 8),
        ("compartments[0].box.x", 10),
        ("compartments[0].permeability", 10),
        ("compartments[1].name", 11),
        ("seaway.tp", 14),
        ("seaway.components", 15),
        ("simulation.time_step", 18),
    }
    assert len(err.issues) == 10
    assert len(str(err).splitlines()) == 10
    assert [i.line for i in err.issues] == sorted(i.line for i in err.issues)


# -- Case.issue ---------------------------------------------------------------------------------


def test_case_issue_finds_the_line(tmp_path: Path) -> None:
    path = write(tmp_path, MINIMAL + COMPARTMENTS)
    case = load_case(path)
    issue = case.issue("compartments[0]", "not inside the hull")
    assert issue == Issue(str(path), 10, "compartments[0]", "not inside the hull", "error")
    assert str(issue) == f"{path}:10: compartments[0] 'engine_room': not inside the hull"
    assert case.issue("compartments[1].box.x", "m").line == 11
    assert case.issue("loading.kg", "m").line == 7
    # falls back to the nearest parent that is in the file
    assert case.issue("compartments[1].permeability", "m").line == 11
    assert case.issue("hydrodynamics.roll_damping", "m").line is None
    warning = case.issue("hull.box", "small GM", severity="warning")
    assert warning.severity == "warning" and warning.line == 4
    assert str(Issue("f.yaml", None, "", "whole file")) == "f.yaml: whole file"
    with pytest.raises(ValueError):
        case.issue("hull", "m", severity="fatal")
