"""``shipstab plot`` and ``shipstab report``: click commands only (parse, call, print).

Bad input — a missing directory or file, a file that is not shipstab output — prints one line
on stderr and exits with status 2, without a traceback. The commands are plain
``click.command`` functions; :mod:`shipstab_cli.cli` adds them to the ``shipstab`` group.
"""

from __future__ import annotations

import shlex
import sys
from pathlib import Path
from typing import NoReturn

import click

__all__ = ["plot", "report"]

EXIT_INPUT = 2


def _fail(message: str) -> NoReturn:
    click.echo(message, err=True)
    sys.exit(EXIT_INPUT)


@click.command()
@click.argument("path", metavar="DIR|RUN.parquet|SEA.parquet")
@click.option("-o", "--output", default=None, metavar="FILE",
              help="PNG file for a run's figure (default: RUN.png next to RUN.parquet).")
def plot(path: str, output: str | None) -> None:
    """Figures of a sweep directory (boundary.png, cells.png) or of one run's time series.

    DIR: the output directory of "shipstab sweep"; writes DIR/boundary.png (limiting KG and
    GM against Hs, cells coloured by p(capsize)) and DIR/cells.png (p(capsize) heat map).
    RUN.parquet: a file from "shipstab simulate --timeseries"; writes roll, heave, pitch,
    wave and floodwater against time with the capsize instant marked, and the deck figure
    (water depth over each shallow-water room at a few instants) when the run also wrote
    --deck-snapshots. DECK.parquet: a file from "simulate --deck-snapshots"; writes the deck
    figure.
    """
    import pyarrow.parquet as pq

    from .figures import (
        DECK_COLUMNS,
        SEAWAY_COLUMNS,
        plot_boundary,
        plot_cells,
        plot_deck,
        plot_run,
        plot_seaway,
    )
    from .tables import ReportInputError

    p = Path(path)
    if not p.exists():
        _fail(f"{path}: no such file or directory")
    if p.is_dir():
        from ..sweep.lock import busy_message

        busy = busy_message(p)
        if busy:
            _fail(busy)
    try:
        if p.is_dir():
            if output is not None:
                _fail("-o/--output is for a run's figure; a sweep's figures go into DIR "
                      "(boundary.png, cells.png)")
            written = [plot_boundary(p), plot_cells(p)]
        else:
            if output is not None and Path(output).is_dir():
                _fail(f"{output}: is a directory; give a file name for the PNG")
            try:
                schema = pq.read_schema(p)
            except Exception:  # noqa: BLE001  (not Parquet: plot_run says so)
                schema = None
            if schema is not None and all(c in schema.names for c in DECK_COLUMNS):
                written = [plot_deck(p, output)]
            elif schema is not None and set(schema.names) == set(SEAWAY_COLUMNS):
                written = [plot_seaway(p, output)]
            else:
                written = [plot_run(p, output)]
                deck = (schema.metadata or {}).get(b"deck_snapshots") if schema else None
                if deck and Path(deck.decode()).is_file():
                    written.append(plot_deck(Path(deck.decode())))
    except ReportInputError as exc:
        _fail(str(exc))
    except OSError as exc:
        where = f" {exc.filename}" if exc.filename else ""
        _fail(f"cannot write the figure{where}: {exc.strerror or exc}")
    for w in written:
        click.echo(f"wrote {w}")


@click.command()
@click.argument("directory", metavar="DIR")
@click.option("-o", "--output", default=None, metavar="FILE",
              help="HTML file to write (default DIR/report.html); the Markdown twin and its "
                   "figures go next to it.")
@click.option("--case", "case_file", default=None, metavar="CASE",
              help="The case file of the sweep, for the hydrostatics table and GZ figure "
                   "(default: the one recorded in the sweep's settings, if any).")
def report(directory: str, output: str | None, case_file: str | None) -> None:
    """One self-contained HTML report of a sweep directory, and its Markdown twin.

    Case summary, hydrostatics, GZ curves, capsize boundary, cell table, time to capsize,
    settings and provenance. The HTML embeds its figures and style: it needs no network.
    """
    from ..sweep.lock import busy_message
    from .html import write_report
    from .tables import ReportInputError

    busy = busy_message(directory)
    if busy:
        _fail(busy)
    cmd = ["shipstab", "report", directory]
    if output is not None:
        cmd += ["-o", output]
    if case_file is not None:
        cmd += ["--case", case_file]
    try:
        html_path, md_path = write_report(directory, output, case_file,
                                          command_line=shlex.join(cmd))
    except ReportInputError as exc:
        _fail(str(exc))
    except OSError as exc:
        where = f" {exc.filename}" if exc.filename else ""
        _fail(f"cannot write the report{where}: {exc.strerror or exc}")
    click.echo(f"wrote {html_path}")
    click.echo(f"wrote {md_path}")
