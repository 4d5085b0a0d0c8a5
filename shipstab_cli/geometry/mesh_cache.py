"""A disk cache of generated hull meshes, so that a run does not re-loft its hull each start.

Lofting a parametric hull solves for its block coefficient by lofting the mesh a dozen times
(about 0.1 s each for the Ro-Ro example); a ``shipstab simulate`` builds the hull twice (the
hydrostatic mesh and the coarser BEM mesh). The cache stores each generated mesh, exactly as
built (float64 vertices, int64 faces, ``.npz``), under a key of:

* the hull kind and every parameter of the build, panel size included;
* the bytes of the source files that build meshes (``geometry/*.py``) and numpy's version —
  a changed generator or numpy misses the cache instead of returning a stale hull.

So a hit returns the same arrays, bit for bit, as building would. The folder is
``$SHIPSTAB_CACHE_DIR/meshes`` or ``platformdirs.user_cache_dir("shipstab")/meshes``; a cache
that cannot be read or written is ignored (the mesh is then built, as without it).
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from ..diskcache import cache_root, code_digest, save_npz
from .mesh import TriMesh

__all__ = ["cache_folder", "cached_mesh"]

def cache_folder() -> Path:
    """Where meshes are cached (see the module docstring)."""
    return cache_root("meshes")


def _sources_digest() -> str:
    return code_digest(*sorted(Path(__file__).parent.glob("*.py")))


def _key(kind: str, params: dict[str, Any]) -> str:
    text = json.dumps({"kind": kind, "params": params}, sort_keys=True, default=repr)
    return hashlib.sha256((_sources_digest() + text).encode()).hexdigest()


def cached_mesh(kind: str, params: dict[str, Any], build: Callable[[], TriMesh],
                use_cache: bool = True) -> TriMesh:
    """The mesh ``build()`` makes for hull ``kind`` with ``params`` (JSON-able values), from
    the disk cache when it holds it (module docstring), else built and stored."""
    if not use_cache or os.environ.get("SHIPSTAB_NO_MESH_CACHE"):
        return build()
    path = cache_folder() / f"{kind}-{_key(kind, params)}.npz"
    with contextlib.suppress(OSError, ValueError, KeyError), np.load(path) as data:
        return TriMesh(data["vertices"], data["faces"])
    mesh = build()
    save_npz(path, vertices=mesh.vertices, faces=mesh.faces)
    return mesh
