"""``activitykg demo``: the paper's "pass a cup" scene, generated and described."""

from __future__ import annotations

from typing import Annotated

import typer
from rich.table import Table

from grounding.scenes import pass_the_cup
from kg.cli.common import console
from kg.cli.info import show


def demo(
    route: Annotated[str, typer.Option(help="Carry the cup 'over' or 'around' the laptop.")] = "over",
    cup: Annotated[str, typer.Option(help="The cup is 'full' (of liquid) or 'empty'.")] = "full",
    seed: Annotated[int, typer.Option(help="Seed of the scene's timing jitter and noise.")] = 0,
    noise: Annotated[float, typer.Option(help="Tracking noise, metres (standard deviation).")] = 0.0,
    drop: Annotated[float, typer.Option(help="Fraction of frames the sensor drops.")] = 0.0,
) -> None:
    """Generate the paper's scene and print its entities and ground-truth interactions."""
    if route not in ("over", "around") or cup not in ("full", "empty"):
        raise typer.BadParameter("expected --route over|around and --cup full|empty")
    rec = pass_the_cup(seed, route=route, cup=cup, noise=noise, drop=drop)
    show(rec)
    table = Table(title="ground-truth interactions", show_edge=False, header_style="bold")
    for column in ("interaction", "from (s)", "to (s)", "actor", "object", "roles"):
        table.add_column(column)
    rate = rec.source.rate or 30.0
    for seg in rec.ground_truth.segments:
        roles = ", ".join(f"{k}={v}" for k, v in seg.roles.items())
        table.add_row(seg.label, f"{seg.start_frame / rate:.2f}", f"{seg.end_frame / rate:.2f}", seg.actor or "",
                      seg.object or "", roles)
    console.print(table)


def register(app: typer.Typer) -> None:
    """Add ``activitykg demo`` to the CLI."""
    app.command()(demo)
