"""``activitykg ground RECORDING``: the recording's qualitative space-time facts, as fluent intervals.

Reads the recording, runs the grounding layer (:func:`grounding.ground.ground`) with a progress
bar, and either writes the fluent table (``--fluents-out FILE.csv`` or ``.parquet``) or prints how
many intervals of each relation were found. Loading the fluents into the knowledge-graph store
and running the interaction rules come with the knowledge-graph issue, as further options here.
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Optional

import typer
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn
from rich.table import Table

from grounding import config as grounding_config
from grounding.config import GroundingConfig
from grounding.errors import ConfigError
from grounding.fluents import FluentTable
from grounding.ground import ground
from kg.cli.common import FormatOption, RateOption, console, errors, load_recording

FLUENT_SUFFIXES = (".csv", ".parquet")


def parse_pairs(text: str) -> tuple[tuple[str, str], ...]:
    """``"hand-object,object-object"`` → ``(("hand", "object"), ("object", "object"))``."""
    pairs = []
    for item in (t.strip() for t in text.split(",") if t.strip()):
        parts = item.split("-")
        if len(parts) != 2 or not all(parts):
            raise ConfigError(f"--pairs: {item!r} is not A-B (e.g. hand-object, or *-*); for ids or labels "
                              "containing '-', set pairs in a --config TOML file")
        pairs.append((parts[0], parts[1]))
    return tuple(pairs)


def effective_config(config_file: Path | None, families: str | None, pairs: str | None) -> GroundingConfig:
    """The configuration from ``--config`` (or the defaults), with ``--families`` and ``--pairs`` applied."""
    config = grounding_config.load(config_file) if config_file else GroundingConfig()
    changes: dict[str, object] = {}
    if families:
        changes["families"] = tuple(f.strip() for f in families.split(",") if f.strip())
    if pairs:
        changes["pairs"] = parse_pairs(pairs)
    if not changes:
        return config
    try:
        return grounding_config.replace(config, **changes)
    except ConfigError as err:
        raise ConfigError(str(err).replace("config: ", "--", 1)) from None


def summary(table: FluentTable) -> Table:
    """Per relation: intervals and their total duration."""
    out = Table(show_edge=False, header_style="bold")
    for column, justify in (("relation", "left"), ("intervals", "right"), ("total s", "right")):
        out.add_column(column, justify=justify)
    for name, (count, seconds) in sorted(table.counts().items()):
        out.add_row(name, str(count), f"{seconds:.1f}")
    return out


def ground_command(
    recording: Annotated[Path, typer.Argument(help="Recording file or KIT take folder.")],
    format: FormatOption = None,
    rate: RateOption = None,
    config_file: Annotated[Optional[Path], typer.Option(
        "--config", help="TOML grounding configuration (families, pairs, thresholds); see --show-config.")] = None,
    fluents_out: Annotated[Optional[Path], typer.Option(
        "--fluents-out", help="Write the fluent table here (.csv, or .parquet with activitykg[parquet]).")] = None,
    families: Annotated[Optional[str], typer.Option(
        "--families", help="Comma-separated relation families, e.g. rcc8,qdc,motion (default: all).")] = None,
    pairs: Annotated[Optional[str], typer.Option(
        "--pairs", help="Comma-separated pairs of kinds to relate, e.g. hand-object,object-object (default: *-*).")
    ] = None,
    show_config: Annotated[bool, typer.Option(
        "--show-config", help="Print the effective configuration as TOML (with every default) and exit.")] = False,
) -> None:
    """Ground a recording: qualitative relations of its entities as fluent intervals."""
    config = effective_config(config_file, families, pairs)
    if show_config:
        console.print(grounding_config.to_toml(config), markup=False, highlight=False)
        return
    if fluents_out is not None and fluents_out.suffix not in FLUENT_SUFFIXES:
        raise ConfigError(f"--fluents-out: {fluents_out} has suffix {fluents_out.suffix!r} "
                          f"(expected {' or '.join(FLUENT_SUFFIXES)})")
    rec = load_recording(recording, format, rate)
    with Progress(TextColumn("grounding {task.description}"), BarColumn(), MofNCompleteColumn(),
                  TimeElapsedColumn(), console=errors, transient=True) as bar:
        task = bar.add_task(rec.id, total=None)

        def advance(done: int, total: int) -> None:
            bar.update(task, completed=done, total=total)

        table = ground(rec, config, progress=advance)
    if fluents_out is not None:
        table.write(fluents_out)
        console.print(f"{len(table)} fluent intervals of {len(table.relation_names)} relations → {fluents_out}")
        return
    console.print(f"[bold]{rec.id}[/bold]: {len(table)} fluent intervals over {rec.duration:.1f} s "
                  f"({rec.n_frames} frames)")
    console.print(summary(table))


def register(app: typer.Typer) -> None:
    """Add ``activitykg ground`` to the CLI."""
    app.command("ground")(ground_command)
