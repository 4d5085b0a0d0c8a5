"""The output directory of a sweep: manifest, part files, final tables.

Layout of ``DIR``::

    sweep.json          manifest: shipstab version, case name and SHA-256, resolved settings
                        and their hash, state (running | complete), counts. Strict JSON:
                        non-finite numbers as the strings "inf", "-inf", "nan" (deep water
                        is ``"water_depth": "inf"``, which the case schema reads back);
                        manifests of older versions, with ``Infinity``, are still read
    parts/part-*.parquet  completed batches, written as they finish (temporary file + rename,
                        so a part file is whole or absent); removed once runs.parquet exists
    runs.parquet        every run, sorted by (kg_m, hs_m, tp_s, realisation)
    cells.parquet       per (kg, hs, tp)
    boundary.parquet    per (hs, tp) and method

A directory is *ours* for a sweep if its manifest (or, lacking one, its ``runs.parquet``
metadata) names the same case SHA-256 and the same settings hash. Anything else is refused
unless ``--force``, which removes only the files named above (and the csv/xlsx exports).
"""

from __future__ import annotations

import contextlib
import json
import os
import shutil
import tempfile
import uuid
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq

from ..results.parquet_io import strict_json_dumps, write_table_atomic
from ..results.schema import (
    RUN_COLUMNS,
    RUN_KEY,
    columns_from_rows,
    empty_columns,
    table_to_columns,
)

__all__ = ["OutputDir", "StoreError", "read_columns", "read_metadata"]

MANIFEST = "sweep.json"
PARTS = "parts"
TABLES = ("runs.parquet", "cells.parquet", "boundary.parquet")
EXPORTS = ("runs.csv", "cells.csv", "boundary.csv", "metadata.json", "results.xlsx")


class StoreError(ValueError):
    """The output directory cannot be used as asked (message for the user)."""


def read_metadata(path: Path) -> dict[str, str]:
    """A Parquet file's key-value metadata, decoded."""
    meta = pq.read_schema(path).metadata or {}
    return {k.decode(): v.decode() for k, v in meta.items()}


def read_columns(path: Path) -> dict[str, np.ndarray]:
    """A Parquet table as numpy columns."""
    return table_to_columns(pq.read_table(path))


@dataclass
class Identity:
    """Which sweep a directory holds."""

    case_name: str
    case_sha256: str
    settings_sha256: str
    source: str


class OutputDir:
    """One sweep's output directory."""

    def __init__(self, path: str | os.PathLike[str]):
        self.path = Path(path)
        self.parts = self.path / PARTS
        self.manifest_path = self.path / MANIFEST

    # -- checks --------------------------------------------------------------------------------

    def identity(self) -> Identity | None:
        """The sweep this directory holds, or None if it holds no sweep results."""
        if self.manifest_path.is_file():
            try:
                m = _load_manifest(self.manifest_path)
                return Identity(m["case_name"], m["case_sha256"], m["settings_sha256"],
                                str(self.manifest_path))
            except (OSError, ValueError, KeyError, TypeError):
                return Identity("?", "?", "?", str(self.manifest_path))
        runs = self.path / "runs.parquet"
        if runs.is_file():
            try:
                meta = read_metadata(runs)
                return Identity(meta.get("case_name", "?"), meta.get("case_sha256", "?"),
                                meta.get("settings_sha256", "?"), str(runs))
            except (OSError, pa.ArrowException):
                return Identity("?", "?", "?", str(runs))
        if self.parts.is_dir() and any(self.parts.glob("part-*.parquet")):
            return Identity("?", "?", "?", str(self.parts))
        return None

    def check(self, case_name: str, case_sha256: str, settings_sha256: str, *,
              resume: bool, force: bool) -> bool:
        """Can a sweep of this case and these settings use the directory?

        Returns True if there are finished runs to resume from. Raises :class:`StoreError`
        (nothing touched) if the directory cannot be used: not a directory, not writable,
        holding another case's or another setting's results without ``force``, holding this
        sweep without ``resume`` or ``force``.
        """
        p = self.path
        if p.exists() and not p.is_dir():
            raise StoreError(f"{p}: exists and is not a directory")
        self._check_writable()
        found = self.identity()
        if found is None or force:
            return False
        if found.case_sha256 != case_sha256 or found.case_name != case_name:
            what = (f"case {found.case_name!r}, SHA-256 {found.case_sha256[:12]}"
                    if found.case_name != "?" else "an unknown case")
            raise StoreError(f"{p}: holds the results of another case ({what}; this is "
                             f"{case_name!r}, {case_sha256[:12]}); choose another -o or "
                             "give --force to replace them")
        if found.settings_sha256 != settings_sha256:
            raise StoreError(f"{p}: holds results of this case with other settings (preset, "
                             "seaway, simulation or --adaptive differ); give --force to replace "
                             "them, or the same settings with --resume")
        if not resume:
            raise StoreError(f"{p}: already holds this sweep; give --resume to continue it or "
                             "--force to start again")
        return True

    def _check_writable(self) -> None:
        p = self.path
        probe_dir = p
        while not probe_dir.exists():
            if probe_dir.parent == probe_dir:
                break
            probe_dir = probe_dir.parent
        if not probe_dir.is_dir():
            raise StoreError(f"{p}: cannot create the output directory ({probe_dir} is not a "
                             "directory)")
        try:
            fd, name = tempfile.mkstemp(dir=probe_dir, prefix=".shipstab-probe-")
            os.close(fd)
            os.unlink(name)
        except OSError as exc:
            raise StoreError(f"{p}: the output directory is not writable "
                             f"({exc.strerror or exc})") from None

    # -- writing -------------------------------------------------------------------------------

    def start(self, manifest: dict[str, Any], *, keep: bool) -> None:
        """Create the directory; without ``keep`` remove earlier results; write the manifest."""
        try:
            self.path.mkdir(parents=True, exist_ok=True)
            if not keep:
                self.clear()
            self.parts.mkdir(exist_ok=True)
            for stale in self.parts.glob(".part-*.tmp"):
                stale.unlink(missing_ok=True)
            self.write_manifest(manifest)
        except OSError as exc:
            raise StoreError(f"{self.path}: cannot write the output directory "
                             f"({exc.strerror or exc})") from None

    def clear(self) -> None:
        """Remove this module's files (manifest, parts, tables, exports) and nothing else."""
        shutil.rmtree(self.parts, ignore_errors=True)
        for name in (MANIFEST, *TABLES, *EXPORTS):
            (self.path / name).unlink(missing_ok=True)

    def write_manifest(self, manifest: dict[str, Any]) -> None:
        """Write ``sweep.json`` atomically, as strict JSON: non-finite floats become the
        strings ``"inf"``, ``"-inf"``, ``"nan"`` (see
        :func:`~shipstab_cli.results.parquet_io.strict_json_value`); ``manifest`` itself is
        not changed."""
        text = strict_json_dumps(manifest, indent=2, sort_keys=True) + "\n"
        fd, tmp = tempfile.mkstemp(dir=self.path, prefix=".sweep.json.", suffix=".tmp")
        try:
            with os.fdopen(fd, "w") as fh:
                fh.write(text)
            os.chmod(tmp, 0o644)
            os.replace(tmp, self.manifest_path)
        except BaseException:
            Path(tmp).unlink(missing_ok=True)
            raise

    def read_manifest(self) -> dict[str, Any]:
        """The manifest (empty if absent or unreadable), as stored: non-finite numbers are
        the strings ``"inf"``/``"-inf"``/``"nan"`` (an older manifest's ``Infinity``/``NaN``
        literals are read as floats)."""
        try:
            m = _load_manifest(self.manifest_path)
        except (OSError, ValueError):
            return {}
        return m if isinstance(m, dict) else {}

    def write_part(self, rows: list[dict[str, Any]], metadata: dict[str, Any]) -> Path:
        """One batch's rows as a new part file (atomic)."""
        path = self.parts / f"part-{uuid.uuid4().hex}.parquet"
        write_table_atomic(columns_from_rows(rows, RUN_COLUMNS), path, metadata)
        return path

    # -- reading -------------------------------------------------------------------------------

    def finished_rows(self) -> dict[str, np.ndarray]:
        """Every run finished so far (``runs.parquet`` and part files), deduplicated by task
        coordinates and sorted by them."""
        tables = []
        runs = self.path / "runs.parquet"
        sources = ([runs] if runs.is_file() else []) + sorted(self.parts.glob("part-*.parquet"))
        for src in sources:
            try:
                tables.append(pq.read_table(src))
            except (OSError, pa.ArrowException):
                # a part file is renamed into place whole; an unreadable one is dropped and
                # its tasks run again
                with contextlib.suppress(OSError):
                    src.unlink()
        if not tables:
            return empty_columns(RUN_COLUMNS)
        table = pa.concat_tables([t.replace_schema_metadata(None) for t in tables],
                                 promote_options="default")
        return sort_unique(table_to_columns(table))

    def remove_parts(self) -> None:
        """Drop the part files (once ``runs.parquet`` holds their rows)."""
        shutil.rmtree(self.parts, ignore_errors=True)


def _load_manifest(path: Path) -> Any:
    """``sweep.json`` parsed; ``Infinity``/``-Infinity``/``NaN`` (written by shipstab before
    the manifest became strict JSON) are accepted as floats."""
    return json.loads(path.read_text(), parse_constant=float)


def sort_unique(columns: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """Rows sorted by the task coordinates, the first of any duplicate kept."""
    n = len(columns["kg_m"])
    if n == 0:
        return columns
    keys = [columns[k] for k in reversed(RUN_KEY)]
    order = np.lexsort(keys)
    sorted_keys = [k[order] for k in reversed(keys)]
    keep = np.ones(n, dtype=bool)
    same = np.ones(n - 1, dtype=bool)
    for k in sorted_keys:
        same &= k[1:] == k[:-1]
    keep[1:] = ~same
    idx = order[keep]
    return {name: col[idx] for name, col in columns.items()}
