"""Case-file input errors in plain words (issue "A naval architect's first hour", item 7).

Binary files, control characters, empty files, YAML alias bombs and YAML syntax errors each give
one line ``file:line[:column]: message`` on stderr and exit status 2 from ``shipstab validate``,
without a traceback and without writing anything; issues about a named list item show its name
(``openings[0] 'damage': cuts no compartment``).
"""

from __future__ import annotations

import random
import re
import struct
import subprocess
import sys
import time
from itertools import pairwise
from pathlib import Path

import pytest
import yaml
from click.testing import CliRunner

from shipstab_cli.case import CaseError, load_case
from shipstab_cli.case.errors import Issue, named_path
from shipstab_cli.case.loader import MAX_ALIAS_NODES, AliasError, CaseLoader
from shipstab_cli.cli import main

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

BOX = """\
schema_version: 1
name: box
hull:
  box: {length: 100.0, breadth: 20.0, depth: 10.0}
  panel_size: 2.5
loading:
  displacement: 10250.0
  lcg: 50.0
  kg: 5.0
  radii_of_gyration: {roll: 7.0, pitch: 25.0, yaw: 25.0}
compartments:
  - {name: mid, box: {x: [40.0, 60.0], y: [-10.0, 10.0], z: [0.0, 10.0]}, permeability: 1.0}
openings:
  - name: damage
    res14: {x_centre: 10.0, side: starboard}
"""

BOMB = "a: &a [lol, lol, lol, lol, lol, lol, lol, lol, lol, lol]\n" + "".join(
    f"{c}: &{c} [{', '.join([f'*{p}'] * 10)}]\n" for p, c in pairwise("abcdefghi")
)
"""A "billion laughs" of about 350 bytes: 10^9 scalars once expanded."""


def write(tmp_path: Path, content: str | bytes, name: str = "case.yaml") -> Path:
    path = tmp_path / name
    if isinstance(content, bytes):
        path.write_bytes(content)
    else:
        path.write_text(content, newline="")
    return path


def validate(path: Path) -> str:
    """``shipstab validate path``: asserts exit status 2, one stderr line, no traceback and no
    file written; returns the line."""
    before = sorted(path.parent.iterdir())
    r = CliRunner().invoke(main, ["validate", str(path)])
    assert r.exit_code == 2, (r.exit_code, r.output, r.exception)
    assert isinstance(r.exception, SystemExit), r.exception
    assert "Traceback" not in r.output
    lines = r.stderr.splitlines()
    assert len(lines) == 1, r.stderr
    assert r.stdout == ""
    assert sorted(path.parent.iterdir()) == before
    return lines[0]


def where(line: str) -> tuple[int, int | None]:
    """(line, column) of a printed issue ``file:line[:column]: ...``."""
    m = re.match(r".*?\.yaml:(\d+)(?::(\d+))?: ", line)
    assert m, line
    return int(m.group(1)), int(m.group(2)) if m.group(2) else None


# -- control characters and binary files ----------------------------------------------------------


@pytest.mark.parametrize(
    ("char", "shown", "hint"),
    [
        ("\x00", "U+0000 (NUL)", "is this a binary file?"),
        ("\x1b", "U+001B (ESC)", "remove it"),
        ("\x07", "U+0007 (BEL)", "remove it"),
        ("\x7f", "U+007F (DEL)", "remove it"),
        ("\x9b", "U+009B", "remove it"),
    ],
)
def test_control_character(tmp_path: Path, char: str, shown: str, hint: str) -> None:
    path = write(tmp_path, MINIMAL.replace("name: minimal", f"name: mini{char}mal"))
    line = validate(path)
    assert line.startswith(f"{path}:2:11: control character {shown} is not allowed in a case "
                           "file; "), line
    assert hint in line


def test_nul_in_a_crlf_file_after_a_comment(tmp_path: Path) -> None:
    text = "# a comment\r\nschema_version: 1\r\nname: x\x00y\r\n"
    line = validate(write(tmp_path, text))
    assert where(line) == (3, 8) and "U+0000 (NUL)" in line


def test_nul_byte_through_the_installed_command(tmp_path: Path) -> None:
    """The real ``shipstab`` entry point, not CliRunner: status 2, one line, no traceback."""
    path = write(tmp_path, MINIMAL.replace("kg: 7.0", "kg: 7\x00.0").encode())
    exe = Path(sys.executable).with_name("shipstab")
    cmd = [str(exe)] if exe.exists() else [sys.executable, "-m", "shipstab_cli.cli"]
    r = subprocess.run([*cmd, "validate", str(path)], capture_output=True, text=True,
                       timeout=120, check=False)
    assert r.returncode == 2, r.stderr
    assert "Traceback" not in r.stderr
    assert r.stderr.splitlines() == [
        f"{path}:7:8: control character U+0000 (NUL) is not allowed in a case file; is this a "
        "binary file?"
    ]


def test_random_bytes(tmp_path: Path) -> None:
    data = random.Random(7).randbytes(400)
    line = validate(write(tmp_path, data))
    assert where(line)[1] is not None
    assert "is this a binary file?" in line


@pytest.mark.parametrize(
    ("content", "kind"),
    [
        (b"\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR" + bytes(range(256)), "a PNG image"),
        (b"solid hull" + b" " * 70 + struct.pack("<I", 2) + bytes(100), "a binary STL mesh"),
        (b"%PDF-1.7\n%\xe2\xe3\xcf\xd3\n", "a PDF document"),
        (b"solid hull\n  facet normal 0 0 1\n    outer loop\n      vertex 0 0 0\n",
         "an ASCII STL mesh"),
    ],
)
def test_a_known_binary_or_mesh_file(tmp_path: Path, content: bytes, kind: str) -> None:
    line = validate(write(tmp_path, content, "given.yaml"))
    assert line == (f"{tmp_path / 'given.yaml'}:1: this is {kind}, not a case file (a case file "
                    "is YAML text)" + ("; give a hull mesh in a case as hull: {mesh: {file: "
                                       "hull.stl}}" if "STL" in kind else ""))


def test_not_utf8_text(tmp_path: Path) -> None:
    path = write(tmp_path, (MINIMAL + "description: heel 10 \xb0\n").encode("latin-1"))
    line = validate(path)
    assert line == (f"{path}:9:22: byte 0xB0 is not UTF-8; save the case file as UTF-8 (it may "
                    "be in Latin-1 or Windows-1252)")
    line = validate(write(tmp_path, MINIMAL.encode("utf-16"), "utf16.yaml"))
    assert line.endswith(":1: the case file is UTF-16 text; save it as UTF-8")


# -- empty files ----------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("content", "what"),
    [
        ("", "is empty (0 bytes)"),
        ("  \n\n\t\n   ", "holds only blank lines"),
        ("# a case\n\n   # to be written\n", "holds only comments"),
        ("---\n", "holds no keys (its YAML document is empty)"),
        ("# nothing\n~\n", "holds no keys (its YAML document is empty)"),
    ],
)
def test_empty_case_file(tmp_path: Path, content: str, what: str) -> None:
    path = write(tmp_path, content)
    line = validate(path)
    assert line == (f"{path}:1: the case file {what}; expected YAML keys starting with "
                    "'schema_version: 1'")


# -- alias bombs ----------------------------------------------------------------------------------


def test_alias_bomb_is_refused_at_the_limit(tmp_path: Path) -> None:
    path = write(tmp_path, BOMB)
    t0 = time.perf_counter()
    line = validate(path)
    assert time.perf_counter() - t0 < 5.0  # expanded, it would hold 10^9 nodes
    assert line == (f"{path}:4:36: alias *c would copy 1111 YAML nodes, taking the nodes "
                    f"copied by aliases past {MAX_ALIAS_NODES}, the limit for a case file (is "
                    "this an alias bomb?)")


def test_alias_bomb_never_composes_more_than_the_limit(tmp_path: Path) -> None:
    """The loader stops at the first alias past the limit: it copies at most the limit plus
    that alias's own size, not the 10^9 nodes the file would expand to."""
    loader = CaseLoader(BOMB)
    try:
        with pytest.raises(AliasError) as info:
            loader.get_single_node()
        assert info.value.size is not None
        assert loader.alias_nodes - info.value.size <= MAX_ALIAS_NODES < loader.alias_nodes
    finally:
        loader.dispose()
    path = write(tmp_path, BOMB)
    t0 = time.perf_counter()
    with pytest.raises(CaseError):
        load_case(path)
    assert time.perf_counter() - t0 < 1.0  # the limit is 10^5 times below the bomb


def test_one_huge_alias_is_refused_too(tmp_path: Path) -> None:
    """Not only deep bombs: a flat list of 20 000 scalars copied once is past the limit."""
    text = MINIMAL + "description: &big [" + ", ".join(["1"] * 20_000) + "]\nname2: *big\n"
    line = validate(write(tmp_path, text))
    assert where(line) == (10, 8) and "alias *big would copy 20001 YAML nodes" in line


def test_recursive_alias(tmp_path: Path) -> None:
    path = write(tmp_path, MINIMAL.replace("kg: 7.0", "kg: &k [7.0, *k]"))
    line = validate(path)
    assert line == (f"{path}:7:16: alias *k is inside its own anchor &k; a case file cannot "
                    "hold a recursive structure")


ANCHORS = MINIMAL + """\
compartments:
  - &room {name: engine_room, box: {x: [40, 60], y: &beam [-10, 10], z: [1, 8]},
           permeability: 0.85}
  - <<: *room
    name: aux_room
    box: {x: [30, 40], y: *beam, z: [1, 8]}
  - {<<: *room, name: store, permeability: 0.6}
"""


def test_anchors_and_merge_keys_still_work(tmp_path: Path) -> None:
    case = load_case(write(tmp_path, ANCHORS))
    rooms = {c.name: c for c in case.compartments}
    assert list(rooms) == ["engine_room", "aux_room", "store"]
    assert rooms["aux_room"].box.x == (30.0, 40.0) and rooms["aux_room"].box.y == (-10.0, 10.0)
    assert rooms["aux_room"].permeability == 0.85  # merged
    assert rooms["store"].permeability == 0.6  # given over the merge: no duplicate key
    assert rooms["store"].box.x == (40.0, 60.0)
    # keys taken from a merge are at the line of the '<<'
    assert case.line_of("compartments[2].box.x") == 15
    assert case.line_of("compartments[1].permeability") == 12


def test_many_merges_of_a_real_size_are_far_below_the_limit(tmp_path: Path) -> None:
    rooms = "".join(
        f"  - {{<<: *room, name: r{i}, box: {{x: [{i}, {i + 1}], y: [-10, 10], z: [1, 8]}}}}\n"
        for i in range(1, 90)
    )
    text = MINIMAL + (
        "compartments:\n  - &room {name: r0, box: {x: [0, 1], y: [-10, 10], z: [1, 8]}, "
        "permeability: 0.9, floodwater: {model: quasi-static}}\n" + rooms
    )
    case = load_case(write(tmp_path, text))
    assert len(case.compartments) == 90
    assert all(c.permeability == 0.9 for c in case.compartments)


def test_an_error_in_a_merged_item_names_it(tmp_path: Path) -> None:
    path = write(tmp_path, ANCHORS.replace("permeability: 0.85", "permeability: 1.5"))
    with pytest.raises(CaseError) as info:
        load_case(path)
    assert [str(i) for i in info.value.issues] == [
        f"{path}:11: compartments[0] 'engine_room'.permeability: must be > 0 and <= 1 (got 1.5)",
        f"{path}:12: compartments[1] 'aux_room'.permeability: must be > 0 and <= 1 (got 1.5)",
    ]


# -- YAML syntax errors ---------------------------------------------------------------------------


SYNTAX = [
    ("tab", MINIMAL.replace("  draft: 5.0", "\tdraft: 5.0"), (6, 1),
     "tab characters are not allowed for indentation; use spaces"),
    ("tab after a value", MINIMAL.replace("kg: 7.0", "kg: 7.0\t# m"), (7, 10),
     "a tab character here is not allowed; use spaces (tabs may appear only inside quoted text "
     "and comments)"),
    ("less indented", MINIMAL.replace("  kg: 7.0", " kg: 7.0"), (7, 2),
     "the indentation of this line does not match the lines above (a key is indented more or "
     "less than its siblings)"),
    ("more indented", MINIMAL.replace("  kg: 7.0", "    kg: 7.0"), (7, 7),
     "this line is indented more than the line above, so it reads as part of that line's "
     "value; indent sibling keys equally"),
    ("a: b: c", MINIMAL.replace("name: minimal", "name: a: b"), (2, 8),
     "a second ': ' on one line; a value that contains ': ' must be quoted (e.g. name: \"a: b\")"),
    ("no colon", MINIMAL.replace("  kg: 7.0", "  kg 7.0"), (7, 3),
     "this line has no ':' after its key (expected 'key: value')"),
    ("unclosed quote", MINIMAL.replace("name: minimal", "name: 'minimal"), (2, 7),
     "this quote (') is never closed"),
    ("unclosed bracket", MINIMAL.replace("kg: 7.0", "kg: [7.0, 8.0"), (7, 7),
     "this '[' is not closed with ']' before line 8 (a ']', or a ',' between two items, is "
     "missing)"),
    ("unclosed brace", MINIMAL.replace("yaw: 25.0}", "yaw: 25.0"), (8, 22),
     "this '{' is not closed with '}' before line 9 (a '}', or a ',' between two items, is "
     "missing)"),
    ("missing value", MINIMAL.replace("kg: 7.0", "kg: [7.0, , 8.0]"), (7, 13),
     "a value is missing here (found ',')"),
    ("backslash", MINIMAL.replace("name: minimal", 'name: "C:\\data"'), (2, 11),
     "unknown escape '\\d' in a double-quoted string; use single quotes ('C:\\data') or write "
     "'\\\\' for a backslash"),
    ("undefined alias", MINIMAL.replace("kg: 7.0", "kg: &kg 7.0\n  lcg: *kgg"), (8, 8),
     "alias *kgg is used but no anchor &kgg is defined above (did you mean *kg?)"),
    ("duplicate anchor", MINIMAL.replace("draft: 5.0", "draft: &x 5.0").replace(
        "kg: 7.0", "kg: &x 7.0"), (7, 7),
     "anchor &x is defined a second time (first on line 6); give each anchor its own name"),
    ("two documents", MINIMAL + "---\nname: other\n", (9, 1),
     "a second YAML document starts here; a case file holds exactly one (remove this '---' or "
     "what follows it)"),
]


@pytest.mark.parametrize(("text", "at", "message"), [s[1:] for s in SYNTAX],
                         ids=[s[0] for s in SYNTAX])
def test_yaml_syntax_error_in_plain_words(
    tmp_path: Path, text: str, at: tuple[int, int], message: str
) -> None:
    path = write(tmp_path, text)
    line = validate(path)
    assert line == f"{path}:{at[0]}:{at[1]}: YAML syntax error: {message}"
    assert "<block" not in line and "found character" not in line


def test_constructor_errors(tmp_path: Path) -> None:
    line = validate(write(tmp_path, MINIMAL.replace("kg: 7.0", "kg: !!python/object:os.system 7")))
    assert line.endswith(":7:7: the YAML tag !!python/object:os.system is not allowed in a case "
                         "file (write plain values)")
    line = validate(write(tmp_path, MINIMAL + "compartments:\n  - {<<: 3, name: a}\n"))
    assert ":10:5: the '<<' merge key of this mapping must merge a mapping" in line


def test_issue_column_format() -> None:
    assert str(Issue("f.yaml", 3, "", "m", column=7)) == "f.yaml:3:7: m"
    assert str(Issue("f.yaml", 3, "a.b", "m")) == "f.yaml:3: a.b: m"
    assert Issue("f.yaml", 3, "a", "m") == Issue("f.yaml", 3, "a", "m", display_path="a 'x'")


# -- names of list items in paths -----------------------------------------------------------------


def test_named_path() -> None:
    data = {"openings": [{"name": "hole", "rectangle": {"x": [1, 2]}}, {"rectangle": {}},
                         {"name": 3}], "compartments": [{"name": "deck"}]}
    assert named_path(("openings", 0), data) == "openings[0] 'hole'"
    assert named_path(("openings", 0, "rectangle", "x", 1), data) == (
        "openings[0] 'hole'.rectangle.x[1]")
    assert named_path(("openings", 1, "rectangle"), data) == "openings[1].rectangle"
    assert named_path(("openings", 2), data) == "openings[2]"  # not a string name
    assert named_path(("openings", 0, "name"), data) == "openings[0].name"
    assert named_path(("openings", 9), data) == "openings[9]"
    assert named_path(("compartments", 0, "box"), data) == "compartments[0] 'deck'.box"


def test_schema_errors_name_the_item(tmp_path: Path) -> None:
    text = BOX.replace("z: [0.0, 10.0]}, permeability: 1.0", "z: [0.0, 10.0]}, permeability: 2")
    path = write(tmp_path, text)
    with pytest.raises(CaseError) as info:
        load_case(path)
    (issue,) = info.value.issues
    assert issue.path == "compartments[0].permeability"  # the plain path for programs
    assert str(issue) == (f"{path}:12: compartments[0] 'mid'.permeability: must be > 0 and "
                          "<= 1 (got 2.0)")


def test_geometry_errors_name_the_item(tmp_path: Path) -> None:
    path = write(tmp_path, BOX)
    line = validate(path)
    assert line == f"{path}:14: openings[0] 'damage': cuts no compartment"
    case = load_case(path)
    issue = case.issue("openings[0].res14.x_centre", "m")
    assert issue.path == "openings[0].res14.x_centre"
    assert str(issue) == f"{path}:15: openings[0] 'damage'.res14.x_centre: m"


def test_validate_still_accepts_a_good_case(tmp_path: Path) -> None:
    path = write(tmp_path, BOX.replace("x_centre: 10.0", "x_centre: 50.0"))
    r = CliRunner().invoke(main, ["validate", str(path)])
    assert r.exit_code == 0, r.output


def test_other_text_pyyaml_refuses(tmp_path: Path) -> None:
    """A non-character PyYAML refuses (U+FFFE) gives one line too, with line and column."""
    with pytest.raises(yaml.YAMLError):
        yaml.safe_load("a: \ufffe")
    path = write(tmp_path, "a: \ufffe\n")
    line = validate(path)
    assert where(line) == (1, 4) and "non-character U+FFFE" in line
