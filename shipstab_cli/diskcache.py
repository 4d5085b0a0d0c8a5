"""The one way shipstab's disk caches write a file: ``.npz`` arrays through a temporary file in
the same folder and a rename, so a reader never sees half a file; a cache that cannot be
written is skipped (the caller has its result anyway). Used by the hull-mesh cache, the
database's .npz twin, the fitted radiation memory and the merged compartment meshes; it imports
nothing of shipstab, so every layer may use it.

Where: :func:`cache_root` — ``$SHIPSTAB_CACHE_DIR/<kind>`` when that environment variable is
set and not empty (a CI job points it at a folder it keeps between jobs), else
``platformdirs.user_cache_dir("shipstab")/<kind>``."""

from __future__ import annotations

import contextlib
import os
import tempfile
from pathlib import Path

import numpy as np

__all__ = ["cache_root", "save_npz"]


def cache_root(kind: str) -> Path:
    """The folder of one of shipstab's disk caches (``kind``: ``hydrodb``, ``meshes``, ...;
    module docstring)."""
    env = os.environ.get("SHIPSTAB_CACHE_DIR")
    if env:
        return Path(env).expanduser() / kind
    import platformdirs

    return Path(platformdirs.user_cache_dir("shipstab")) / kind


def save_npz(path: Path, **arrays: np.ndarray) -> bool:
    """Write ``arrays`` to ``path`` (``np.savez``) atomically; False if it could not."""
    tmp = None
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
        with os.fdopen(fd, "wb") as fh:
            np.savez(fh, **arrays)
        os.replace(tmp, path)
        return True
    except (OSError, TypeError, ValueError):
        return False
    finally:
        if tmp is not None:
            with contextlib.suppress(OSError):
                Path(tmp).unlink(missing_ok=True)
