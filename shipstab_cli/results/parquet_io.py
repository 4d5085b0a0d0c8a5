"""Parquet writing with provenance metadata, atomically (design §7).

Every table carries, in its Parquet key-value metadata, the shipstab version, the case file's
SHA-256 and the resolved settings (the caller passes them in ``metadata``). The same provenance
is also stored where pandas looks for it, so ``pd.read_parquet(path).attrs`` (and
``pq.read_table(path).to_pandas().attrs``) hold it as plain JSON values::

    df = pd.read_parquet("runs.parquet")
    df.attrs["shipstab_version"], df.attrs["case_sha256"]
    df.attrs["settings"]["case"]["environment"]["water_depth"]   # "inf" for deep water

Non-finite numbers: every JSON text shipstab writes is strict JSON (no ``NaN``/``Infinity``,
which jq, JavaScript and ``json.loads(..., parse_constant=...)`` readers reject). An infinite
or undefined float is written as the *string* ``"inf"``, ``"-inf"`` or ``"nan"`` (the same
convention as :func:`shipstab_cli.results.schema.settings_json`); the case schema reads
``"inf"`` back as a number (``water_depth: "inf"`` is deep water), and ``float(s)`` reads all
three.
"""

from __future__ import annotations

import contextlib
import json
import math
import os
import tempfile
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq

__all__ = ["PANDAS_KEYS", "provenance_attrs", "strict_json_dumps", "strict_json_value",
           "write_file_atomic", "write_table_atomic"]

#: Key-value metadata keys that :func:`write_table_atomic` generates itself (pyarrow's pandas
#: metadata, whose ``"attributes"`` field pyarrow >= 22 restores as ``DataFrame.attrs``, and
#: pandas' own ``PANDAS_ATTRS``, which ``pd.read_parquet`` (pandas >= 2.1) restores with any
#: pyarrow). Values passed in under these keys (or ``ARROW:*``) are dropped.
PANDAS_KEYS: tuple[str, ...] = ("pandas", "PANDAS_ATTRS")


def strict_json_value(value: Any) -> Any:
    """``value`` with every non-finite float replaced by ``"inf"``, ``"-inf"`` or ``"nan"``,
    numpy scalars and arrays as Python numbers and lists, tuples as lists, mapping keys as
    ``str``; anything else unchanged. The result dumps with ``json.dumps(allow_nan=False)``."""
    if isinstance(value, bool | np.bool_):
        return bool(value)
    if isinstance(value, float | np.floating):
        x = float(value)
        if math.isfinite(x):
            return x
        return "nan" if math.isnan(x) else ("inf" if x > 0 else "-inf")
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, np.ndarray):
        return strict_json_value(value.tolist())
    if isinstance(value, Mapping):
        return {str(k): strict_json_value(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [strict_json_value(v) for v in value]
    return value


def strict_json_dumps(value: Any, **kwargs: Any) -> str:
    """``json.dumps`` of :func:`strict_json_value` ``(value)`` with ``allow_nan=False``;
    ``kwargs`` go to ``json.dumps`` (``indent``, ``sort_keys``, ...)."""
    return json.dumps(strict_json_value(value), allow_nan=False, **kwargs)


def _parse_json(text: str) -> tuple[Any, bool] | None:
    """``(value, had_non_finite)`` if ``text`` is a JSON object or array, else None."""
    if not text.lstrip().startswith(("{", "[")):
        return None
    found = False

    def constant(name: str) -> float:
        nonlocal found
        found = True
        return float(name)  # "NaN", "Infinity", "-Infinity"

    try:
        return json.loads(text, parse_constant=constant), found
    except ValueError:
        return None


def _strict_text(text: str) -> str:
    """A string metadata value: JSON text holding ``NaN``/``Infinity`` re-encoded strictly;
    any other string (strict JSON included) byte for byte as it was."""
    parsed = _parse_json(text)
    if parsed is None or not parsed[1]:
        return text
    return strict_json_dumps(parsed[0])


def _meta_value(value: Any) -> bytes:
    if isinstance(value, str):
        return _strict_text(value).encode()
    return strict_json_dumps(value, sort_keys=True).encode()


def _own_key(key: str) -> bool:
    return key not in PANDAS_KEYS and not key.startswith("ARROW:")


def provenance_attrs(metadata: Mapping[str, Any]) -> dict[str, Any]:
    """The ``DataFrame.attrs`` of a table with key-value ``metadata``: every key, a string
    value that is JSON text of an object (``settings``) parsed, other strings as they are,
    other values as plain JSON values; non-finite floats as ``"inf"``/``"-inf"``/``"nan"``.
    Keys that :func:`write_table_atomic` generates (:data:`PANDAS_KEYS`, ``ARROW:*``) are left
    out. Accepts ``str`` or ``bytes`` keys and values (as Arrow's metadata has them)."""
    attrs: dict[str, Any] = {}
    for k, v in metadata.items():
        key = k.decode(errors="replace") if isinstance(k, bytes) else str(k)
        if not _own_key(key):
            continue
        if isinstance(v, bytes):
            v = v.decode(errors="replace")
        if isinstance(v, str):
            parsed = _parse_json(v)
            attrs[key] = (strict_json_value(parsed[0])
                          if parsed is not None and isinstance(parsed[0], dict) else v)
        else:
            attrs[key] = strict_json_value(v)
    return attrs


def _pandas_metadata(arrow: pa.Table, attrs: dict[str, Any]) -> bytes:
    """pyarrow's own ``pandas`` metadata for the columns of ``arrow`` (built from a zero-row
    frame, converted back with ``arrow``'s schema so nothing about the columns changes), its
    ``attributes`` set to ``attrs``."""
    frame = arrow.slice(0, 0).to_pandas()
    frame.attrs = {}  # set below: older pyarrow versions do not write attrs themselves
    meta = pa.Table.from_pandas(frame, schema=arrow.schema.remove_metadata(),
                                preserve_index=False).schema.metadata or {}
    doc = json.loads(meta[b"pandas"]) if b"pandas" in meta else {
        "index_columns": [], "column_indexes": [], "columns": []}
    doc["attributes"] = attrs
    return json.dumps(doc, allow_nan=False).encode()


def write_table_atomic(
    table: dict[str, np.ndarray], path: str | os.PathLike[str], metadata: dict[str, Any]
) -> None:
    """Write columns ``table`` (name → 1-D array, equal lengths) to the Parquet file ``path``.

    ``metadata`` becomes the file's key-value metadata: ``str`` values as they are (except
    JSON text holding ``NaN``/``Infinity``, re-encoded as strict JSON with those numbers as
    ``"nan"``/``"inf"``/``"-inf"``), anything else as strict JSON. The same provenance goes to
    the ``pandas`` and ``PANDAS_ATTRS`` keys (see :func:`provenance_attrs`), so
    ``pd.read_parquet(path).attrs`` holds it; any such keys in ``metadata`` (copied from
    another file) are replaced. The column types are those of ``pa.array`` of each column.

    The file is written to a temporary file in the same directory and moved into place with
    ``os.replace``, so a reader never sees a half-written file and a failure leaves nothing
    behind. Raises ``OSError`` if the directory cannot be written.
    """
    target = Path(path)
    lengths = {len(v) for v in table.values()}
    if len(lengths) > 1:
        raise ValueError(f"columns have different lengths: {sorted(lengths)}")
    arrow = pa.table({name: pa.array(np.asarray(col)) for name, col in table.items()})
    own = {k: v for k, v in metadata.items() if _own_key(k)}
    raw = {k: _meta_value(v) for k, v in own.items()}
    attrs = provenance_attrs(own)
    raw["pandas"] = _pandas_metadata(arrow, attrs)
    raw["PANDAS_ATTRS"] = json.dumps(attrs, allow_nan=False).encode()
    arrow = arrow.replace_schema_metadata(raw)
    try:
        fd, tmp = tempfile.mkstemp(dir=target.parent, prefix=f".{target.name}.", suffix=".tmp")
    except OSError as exc:  # no permission, a vanished or read-only directory
        raise OSError(exc.errno, exc.strerror or str(exc), str(target)) from exc
    try:
        with os.fdopen(fd, "wb") as fh:
            pq.write_table(arrow, fh)
            fh.flush()
            os.fsync(fh.fileno())
        os.chmod(tmp, 0o644)  # mkstemp makes 0600; results are meant to be shared
        os.replace(tmp, target)
    except OSError as exc:
        with contextlib.suppress(OSError):
            Path(tmp).unlink(missing_ok=True)
        # name the file the caller asked for (Arrow's write errors carry no file name)
        raise OSError(exc.errno, exc.strerror or str(exc), str(target)) from exc
    except BaseException:
        with contextlib.suppress(OSError):
            Path(tmp).unlink(missing_ok=True)
        raise


def write_file_atomic(path: str | os.PathLike[str], data: bytes | str) -> None:
    """Write ``data`` (text as UTF-8) to ``path`` through a temporary file in the same
    directory and a rename: a reader never sees a half-written file, a failure (no space, no
    permission) leaves nothing behind. Raises ``OSError`` naming ``path``."""
    target = Path(path)
    raw = data.encode("utf-8") if isinstance(data, str) else data
    try:
        fd, tmp = tempfile.mkstemp(dir=target.parent, prefix=f".{target.name}.", suffix=".tmp")
    except OSError as exc:
        raise OSError(exc.errno, exc.strerror or str(exc), str(target)) from exc
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(raw)
            fh.flush()
            os.fsync(fh.fileno())
        os.chmod(tmp, 0o644)
        os.replace(tmp, target)
    except BaseException as exc:
        with contextlib.suppress(OSError):
            Path(tmp).unlink(missing_ok=True)
        if isinstance(exc, OSError):
            raise OSError(exc.errno, exc.strerror or str(exc), str(target)) from exc
        raise
