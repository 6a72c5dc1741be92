"""``activitykg info RECORDING``: what a recording holds, before grounding it."""

from __future__ import annotations

from collections import Counter
from pathlib import Path
from typing import Annotated

import numpy as np
import typer
from rich.table import Table

from activitykg.grounding.recording import Recording
from activitykg.kg.cli.common import (
    BodiesOption,
    FormatOption,
    RateOption,
    UnitsOption,
    console,
    load_recording,
    show_table,
)


def info(
    recording: Annotated[Path, typer.Argument(help="Recording file, KIT take folder or ROS bag.")],
    format: FormatOption = None,
    rate: RateOption = None,
    bodies: BodiesOption = None,
    units: UnitsOption = None,
) -> None:
    """Print a recording's entities, frames, duration, missing data and ground truth."""
    show(load_recording(recording, format, rate, bodies, units))


def show(rec: Recording) -> None:
    """Print the summary of one recording."""
    src, space = rec.source, rec.space
    console.print(f"[bold]{rec.id}[/bold]  ({src.format}, {src.sensor})")
    if src.path:
        console.print(f"source     {src.path}")
    rate = f"{src.rate:g} Hz" if src.rate else "no nominal rate"
    console.print(f"frames     {rec.n_frames} (numbers {rec.frames[0]}..{rec.frames[-1]}), "
                  f"{rec.duration:.2f} s, {rate}")
    if src.origin:
        console.print(f"starts     {src.origin}")
    size = f", image {space.image_size[0]}x{space.image_size[1]}" if space.image_size else ""
    console.print(f"space      {space.dims}D, {space.units}, {space.frame} frame, up {space.up}{size}")

    table = Table(show_edge=False, header_style="bold")
    for column in ("entity", "kind", "label", "parent", "geometry", "missing"):
        table.add_column(column, justify="right" if column == "missing" else "left")
    for entity in rec.entities:
        seen = rec.observed(entity.id)
        has_geometry = entity.points is not None or entity.boxes is not None
        missing = f"{100 * (1 - seen.mean()):.1f} %" if has_geometry else "—"
        table.add_row(entity.id, str(entity.kind), entity.label, entity.parent or "", entity.geometry, missing)
    show_table(table)
    for note in src.notes:
        console.print(f"note       {note}")

    gt = rec.ground_truth
    if gt is None:
        console.print("ground truth: none")
        return
    labels = Counter(s.label for s in gt.segments)
    console.print(f"ground truth: {len(gt.segments)} segments"
                  + (f" ({', '.join(f'{k} {v}' for k, v in sorted(labels.items()))})" if labels else "")
                  + (f", {len(gt.relations)} per-frame relation tracks" if gt.relations else ""))
    if gt.relations:
        counts = Counter(label for track in gt.relations for label in np.unique(track.labels) if label)
        console.print("  relation labels: " + ", ".join(sorted(counts)))


def register(app: typer.Typer) -> None:
    """Add ``activitykg info`` to the CLI."""
    app.command()(info)
