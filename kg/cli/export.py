"""``activitykg export``: recordings' knowledge graphs as one document, or as a NEEM for KnowRob / openEASE.

``--format neem`` writes RDF/XML that a KnowRob knowledge base loads (:mod:`activitykg.kg.export` says what is
translated and why); ``owl`` (RDF/XML), ``ttl`` and ``jsonld`` write the graphs as the store holds
them. ``--tf RECORDING`` also writes the recording's poses per frame beside the document, as the JSON
lines of KnowRob's MongoDB ``tf`` collection (``mongoimport --collection tf --file OUT.tf.json``).
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from activitykg.kg.cli.common import RateOption, StoreOption, console, load_recording
from activitykg.kg.export import FORMATS, ExportError, export, select_graphs, tf_documents, write_tf
from activitykg.kg.locations import DEFAULT_STORE, open_store
from activitykg.outputs import checked_output, written


def tf_path(out: Path) -> Path:
    """Where the tf stream of an export to ``out`` goes: beside it, ``<stem>.tf.json``."""
    return out.with_name(f"{out.stem}.tf.json")


def export_command(
    format: Annotated[str, typer.Option("--format", "-f", help=f"One of {', '.join(FORMATS)}.")],
    out: Annotated[Path, typer.Option("--out", "-o", help="The file to write.")],
    graph: Annotated[str | None, typer.Option(
        "--graph", help="The recording to export: its id or graph IRI (default: every recording).")] = None,
    store: StoreOption = str(DEFAULT_STORE),
    tf: Annotated[Path | None, typer.Option(
        "--tf", help="The recording file the graph was built from: also write its poses per frame as "
                     "KnowRob tf documents to OUT's stem + .tf.json.")] = None,
    rate: RateOption = None,
) -> None:
    """Export recordings' knowledge graphs (neem: for KnowRob / openEASE)."""
    if format not in FORMATS:
        raise ExportError(f"--format {format!r}: expected one of {', '.join(FORMATS)}")
    checked_output(out, "--out")
    with open_store(store, read_only=True) as source:
        graphs = select_graphs(source, graph)
        if tf is not None and len(graphs) != 1:
            raise ExportError("--tf writes the poses of one recording: choose it with --graph")
        result = export(source, graphs, format)
    # The document and its tf stream are moved into place together, once both are written.
    outputs = (out,) if tf is None else (out, tf_path(out))
    with written(*outputs) as partial:
        partial[0].write_bytes(result.data)
        if tf is not None:
            from activitykg.kg.pipeline import KG_GROUNDING  # the grounding: heavy, and only for the tf stream

            recording = load_recording(tf, None, rate)
            poses = write_tf(tf_documents(recording, graphs[0], KG_GROUNDING), partial[1])
    console.print(f"wrote {out} ({format}: {len(graphs)} recording(s), {result.actions} actions, "
                  f"{result.triples} triples)", soft_wrap=True)
    if tf is not None:
        console.print(f"wrote {tf_path(out)} ({poses} poses; mongoimport --collection tf --file {tf_path(out)})",
                      soft_wrap=True)


def register(app: typer.Typer) -> None:
    """Add ``activitykg export`` to the CLI."""
    app.command("export")(export_command)
