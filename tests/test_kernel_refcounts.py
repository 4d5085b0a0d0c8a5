"""The time loop's stages run without numba's reference counting (motion._rhs, ``_nrt=False``).

That is safe only while no function compiled for a stage returns an array: a function compiled
first for the stage has no reference counting, and numba reuses that compilation (same
signature) for an ordinary caller, which would then release a reference it was never given.
(An allocation under a stage cannot slip in: numba refuses to compile it.) The test compiles
the time loop from an empty cache in a subprocess, walks the typed call tree below ``_rhs``
and checks every function's return type, and that ``_rhs`` itself counts no references.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

CASE = """\
schema_version: 1
name: refcounts
hull:
  box: {length: 100.0, breadth: 20.0, depth: 10.0}
  panel_size: 5.0
loading:
  displacement: 10250.0
  lcg: 50.0
  kg: [6.0]
  radii_of_gyration: {roll: 7.0, pitch: 25.0, yaw: 25.0}
compartments:
  - {name: deck, box: {x: [40.0, 60.0], y: [-9.0, 9.0], z: [6.0, 10.0]},
     permeability: 1.0, floodwater: {model: shallow-water}}
  - {name: hold, box: {x: [20.0, 35.0], y: [-10.0, 10.0], z: [0.5, 6.0]}, permeability: 1.0}
openings:
  - {name: hole, rectangle: {side: starboard, x: [25.0, 28.0], z: [2.0, 4.0]}}
seaway: {spectrum: jonswap, gamma: 3.3, hs: [2.0], tp: [8.0], heading: 90, components: 20}
hydrodynamics: {radiation: none}
"""

SCRIPT = r"""
import json, sys
from numba.core import types
from shipstab_cli import api
from shipstab_cli.dynamics import motion

case = api.load_case(sys.argv[1])
api.run_one(case, 6.0, hs=2.0, duration=1.0)

def holds_array(t):
    if isinstance(t, types.Array):
        return True
    return isinstance(t, types.BaseTuple) and any(holds_array(x) for x in t.types)

seen, todo = {}, [(motion._rhs, sig) for sig in motion._rhs.overloads]
while todo:
    disp, sig = todo.pop()
    name = disp.py_func.__module__ + "." + disp.py_func.__qualname__
    if (name, sig) in seen:
        continue
    cres = disp.overloads[sig]
    seen[(name, sig)] = str(cres.signature.return_type) if holds_array(
        cres.signature.return_type) else ""
    for t in cres.type_annotation.typemap.values():
        if isinstance(t, types.Dispatcher):
            todo += [(t.dispatcher, s) for s in t.dispatcher.overloads]
ir = "".join(motion._rhs.inspect_llvm().values())
calls = [line for line in ir.splitlines() if "call" in line and "@NRT_" in line and "cref" in line]
print(json.dumps({"functions": sorted({n for n, _ in seen}),
                  "array_returns": sorted(f"{n} -> {r}" for (n, _), r in seen.items() if r),
                  "refcount_calls": len(calls), "overloads": len(motion._rhs.overloads)}))
"""


def test_no_function_under_a_stage_returns_an_array(tmp_path):
    """From an empty numba cache: the stage's call tree holds the physics (hull pressure, wave
    table, quasi-static and shallow-water floodwater, ≥ 30 functions), none of them returns an
    array or a tuple holding one, and the stage's own code makes no NRT_incref/NRT_decref call
    (the option took effect)."""
    case = tmp_path / "refcounts.yaml"
    case.write_text(CASE)
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "numba"),
           "PYTHONPATH": str(ROOT)}
    out = subprocess.run([sys.executable, "-c", SCRIPT, str(case)], capture_output=True,
                         text=True, env=env, cwd=tmp_path, timeout=900)
    assert out.returncode == 0, out.stderr[-3000:]
    got = json.loads(out.stdout.strip().splitlines()[-1])
    assert got["overloads"] == 1
    names = set(got["functions"])
    for must in ("dynamics.hull_pressure._hull_pressure", "dynamics.hull_pressure._hull_cut",
                 "waves.table._update_table", "flooding.shallow_water.substep",
                 "flooding.quasi_static.free_surface",
                 "flooding.shallow_water_room.flood_advance_layers"):
        assert "shipstab_cli." + must in names, sorted(names)
    assert len(names) >= 30, sorted(names)
    assert got["array_returns"] == []
    assert got["refcount_calls"] == 0
