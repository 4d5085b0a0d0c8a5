"""The one way shipstab's disk caches write a file: ``.npz`` arrays through a temporary file in
the same folder and a rename, so a reader never sees half a file; a cache that cannot be
written is skipped (the caller has its result anyway). Used by the hull-mesh cache, the
database's .npz twin, the fitted radiation memory and the merged compartment meshes; it imports
nothing of shipstab, so every layer may use it.

Where: :func:`cache_root` — ``$SHIPSTAB_CACHE_DIR/<kind>`` when that environment variable is
set and not empty (a CI job points it at a folder it keeps between jobs), else
``platformdirs.user_cache_dir("shipstab")/<kind>``. Keys: :func:`code_digest` makes a cache
miss when the code that fills it (or numpy) changes."""

from __future__ import annotations

import contextlib
import hashlib
import os
import tempfile
from pathlib import Path

import numpy as np

__all__ = ["cache_root", "code_digest", "save_npz"]


def cache_root(kind: str) -> Path:
    """The folder of one of shipstab's disk caches (``kind``: ``hydrodb``, ``meshes``, ...;
    module docstring)."""
    env = os.environ.get("SHIPSTAB_CACHE_DIR")
    if env:
        return Path(env).expanduser() / kind
    import platformdirs

    return Path(platformdirs.user_cache_dir("shipstab")) / kind


_DIGESTS: dict[tuple[str, ...], str] = {}


def code_digest(*sources: str | os.PathLike[str]) -> str:
    """SHA-256 (hex) of numpy's version and the names and bytes of the ``sources`` files, in
    the order given: the part of a cache key that makes a changed generator (or numpy) miss
    instead of returning a stale result. Read once per process for each list of files."""
    names = tuple(os.fspath(p) for p in sources)
    out = _DIGESTS.get(names)
    if out is None:
        h = hashlib.sha256(f"numpy-{np.__version__}".encode())
        for name in names:
            path = Path(name)
            h.update(path.name.encode())
            h.update(path.read_bytes())
        out = _DIGESTS[names] = h.hexdigest()
    return out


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
