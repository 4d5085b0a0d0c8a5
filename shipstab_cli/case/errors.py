"""Input problems of a case file: :class:`Issue` and :class:`CaseError`.

An :class:`Issue` names the file (as the user spelled it), the 1-based line in that file when it
is known (and the column, for problems with the YAML text itself), the dotted YAML path of the
offending key (``compartments[1].box.x``) and a plain message. Physical checks made later
(``severity="warning"`` or ``"error"``) use the same type via
:meth:`shipstab_cli.case.Case.issue`, so every problem with the input reads the same way::

    case.yaml:12: openings[0] 'hole': cuts no compartment
    case.yaml:3:7: control character U+0000 (NUL) is not allowed in a case file; ...

List items that have a ``name`` are shown with it (:func:`named_path`) in the printed line,
while :attr:`Issue.path` keeps the plain dotted path (``openings[0]``) for programs.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import Any

__all__ = ["CaseError", "Issue", "Loc", "format_path", "line_of", "named_path", "parse_path"]


@dataclass(frozen=True)
class Issue:
    """One problem with a case file.

    Attributes:
        file: the case file's path as the user gave it (not resolved).
        line: 1-based line number, or ``None`` when unknown.
        path: dotted YAML path (``hull.box.breadth``, ``openings[0].between``); ``""`` for a
            problem with the file as a whole.
        message: what is wrong and what was expected.
        severity: ``"error"`` or ``"warning"``.
        column: 1-based column (characters) of a problem with the YAML text itself (syntax,
            control characters, alias limits), else ``None``. Printed as ``file:line:column:``.
        display_path: ``path`` as printed, with the names of named list items
            (``openings[0] 'hole'``; see :func:`named_path`); ``""`` prints ``path``. Not part
            of equality: it is derived from ``path`` and the case's data.
    """

    file: str
    line: int | None
    path: str
    message: str
    severity: str = "error"
    column: int | None = None
    display_path: str = field(default="", compare=False)

    def __str__(self) -> str:
        where = self.file
        if self.line is not None:
            where += f":{self.line}"
            if self.column is not None:
                where += f":{self.column}"
        shown = self.display_path or self.path
        if shown:
            return f"{where}: {shown}: {self.message}"
        return f"{where}: {self.message}"


class CaseError(Exception):
    """A case file could not be loaded; ``issues`` lists every problem found.

    ``str(err)`` is one line per issue, in the order of :attr:`issues`.
    """

    def __init__(self, issues: Iterable[Issue]) -> None:
        self.issues: list[Issue] = list(issues)
        super().__init__("\n".join(str(issue) for issue in self.issues))

    def __str__(self) -> str:
        return "\n".join(str(issue) for issue in self.issues)


# -- YAML paths -----------------------------------------------------------------------------------

Loc = tuple[str | int, ...]
"""A YAML path as a tuple: ``("compartments", 1, "box", "x")``."""


def format_path(loc: Loc) -> str:
    """``("compartments", 1, "box", "x")`` -> ``"compartments[1].box.x"``; ``()`` -> ``""``."""
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += f".{part}" if out else str(part)
    return out


def parse_path(path: str) -> Loc:
    """Inverse of :func:`format_path`: ``"compartments[1].box.x"`` -> the tuple form.

    Raises ``ValueError`` for a malformed path (unbalanced or non-integer brackets).
    """
    loc: list[str | int] = []
    for chunk in path.split(".") if path else []:
        name, _, rest = chunk.partition("[")
        if name:
            loc.append(name)
        if not rest:
            continue
        for index in ("[" + rest).split("[")[1:]:
            if not index.endswith("]") or not index[:-1].strip().isdigit():
                raise ValueError(f"malformed YAML path {path!r}")
            loc.append(int(index[:-1]))
    return tuple(loc)


def line_of(lines: dict[Loc, int], loc: Loc) -> int | None:
    """The line of ``loc`` in ``lines``, else that of its nearest existing parent, else None."""
    for n in range(len(loc), 0, -1):
        line = lines.get(loc[:n])
        if line is not None:
            return line
    return lines.get(())


_MAX_NAME = 40  # longest item name quoted in full in a path


def _child(obj: Any, part: str | int) -> Any:
    """One step down a YAML path in raw data (dicts and lists) or in validated models."""
    if isinstance(part, int):
        if isinstance(obj, list | tuple) and -len(obj) <= part < len(obj):
            return obj[part]
        return None
    if isinstance(obj, dict):
        return obj.get(part)
    fields = getattr(type(obj), "model_fields", None)  # a pydantic model: YAML keys are aliases
    if isinstance(fields, dict):
        for attr, info in fields.items():
            if part in (attr, getattr(info, "alias", None)):
                return getattr(obj, attr, None)
    return None


def _name_of(item: Any) -> str | None:
    """The ``name`` of a list item (a mapping or a model with a ``name`` field), else None."""
    if isinstance(item, dict):
        name = item.get("name")
    elif isinstance(getattr(type(item), "model_fields", None), dict) and (
        "name" in type(item).model_fields
    ):
        name = getattr(item, "name", None)
    else:
        return None
    if not isinstance(name, str) or not name:
        return None
    return name if len(name) <= _MAX_NAME else name[: _MAX_NAME - 3] + "..."


def named_path(loc: Loc, root: Any) -> str:
    """:func:`format_path` with every named list item followed by its name.

    ``root`` is the case's data: the raw YAML (dicts and lists) or the validated
    :class:`~shipstab_cli.case.Case`. ``("openings", 0, "rectangle", "x")`` with an opening
    named ``hole`` -> ``"openings[0] 'hole'.rectangle.x"``. The name is left out when the path
    goes on to the item's own ``name`` key (the message is about the name), and when the item
    has no string ``name``.
    """
    out = ""
    obj = root
    for n, part in enumerate(loc):
        obj = _child(obj, part) if obj is not None else None
        if isinstance(part, int):
            out += f"[{part}]"
            name = _name_of(obj) if loc[n + 1 :] != ("name",) else None
            if name is not None:
                out += f" {name!r}"
        else:
            out += f".{part}" if out else str(part)
    return out
