"""``activitykg ontology``: publish the ontology as Turtle, RDF/XML, JSON-LD, N-Triples or HTML."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Annotated

import typer

from activitykg.ontology import VERSION
from activitykg.ontology.publish import FORMATS, PublishError, publish, serialise
from activitykg.outputs import checked_output, written


def ontology(
    format: Annotated[str, typer.Option(
        "--format", "-f", help=f"One of {', '.join(FORMATS)} (owl is RDF/XML).")] = "ttl",
    out: Annotated[Path | None, typer.Option("--out", "-o", help="File to write (a folder for html); "
                                                 "standard output when omitted.")] = None,
) -> None:
    """Write the whole ontology (all modules in one document), or its HTML documentation."""
    if format not in FORMATS:
        raise PublishError(f"--format {format!r}: expected one of {', '.join(FORMATS)}")
    if out is None:
        if format == "html":
            raise PublishError("--format html writes a folder: give it with --out DIR")
        sys.stdout.buffer.write(serialise(format))
        return
    if format == "html":  # a folder of pages
        done = publish(format, out)
    else:
        done = checked_output(out, "--out")
        with written(out) as (partial,):
            publish(format, partial)
    typer.echo(f"wrote {done} (activitykg ontology {VERSION}, {format})", err=True)


def register(app: typer.Typer) -> None:
    """Add ``activitykg ontology`` to the CLI."""
    app.command()(ontology)
