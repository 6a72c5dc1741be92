"""``activitykg ground RECORDING``: the fluents of one recording, as a table, without a knowledge graph.

Grounding (:func:`activitykg.grounding.ground.ground`) computes every relation family of the
configuration (by default every spatial family, for every pair) and turns each relation's maximal
runs into fluent intervals. ``--fluents-out FILE.csv|.parquet`` writes them; without it a summary
per relation is printed. Building the knowledge graph is ``activitykg build``; the older spelling
``ground --store`` (or ``ground`` without ``--fluents-out``) still builds it, with a note, for this
release.
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

from activitykg.errors import ConfigError
from activitykg.grounding import config as grounding_config
from activitykg.grounding.config import GroundingConfig
from activitykg.kg.cli import build
from activitykg.kg.cli.common import (
    BodiesOption,
    ConfigOption,
    FamiliesOption,
    FormatOption,
    PairsOption,
    RateOption,
    ShowConfigOption,
    UnitsOption,
    console,
    effective_config,
    errors,
    load_recording,
)
from activitykg.outputs import checked_output, written

FLUENT_SUFFIXES = (".csv", ".parquet")


def checked_fluents_out(path: Path | None) -> Path | None:
    """``--fluents-out``: a ``.csv`` or ``.parquet`` file in a writable folder (checked before any work)."""
    return None if path is None else checked_output(path, "--fluents-out", FLUENT_SUFFIXES)


def ground_command(
    recording: Annotated[Path | None, typer.Argument(
        help="Recording file or KIT take folder (not needed with --show-config).", show_default=False)] = None,
    format: FormatOption = None,
    rate: RateOption = None,
    bodies: BodiesOption = None,
    units: UnitsOption = None,
    fluents_out: Annotated[Path | None, typer.Option(
        "--fluents-out", help="Write the fluent table here (.csv, or .parquet with activitykg\\[parquet]).")] = None,
    config_file: ConfigOption = None,
    families: FamiliesOption = None,
    pairs: PairsOption = None,
    show_config: ShowConfigOption = False,
    store: Annotated[str | None, typer.Option(
        "--store", hidden=True, help="Old spelling of `activitykg build --store`.")] = None,
    workers: Annotated[int | None, typer.Option("--workers", hidden=True, min=1)] = None,
    base: Annotated[str | None, typer.Option("--base", hidden=True)] = None,
    classifier: Annotated[str | None, typer.Option("--classifier", "--reasoner", hidden=True)] = None,
) -> None:
    """Ground a recording into fluents: every relation family, as intervals (a table, not a graph)."""
    if store is not None or (fluents_out is None and not show_config and recording is not None) or \
            workers is not None or base is not None or classifier is not None:
        errors.print("activitykg: note: building the knowledge graph is `activitykg build` now; "
                     "`ground` without --fluents-out (or with --store) still builds it in this release",
                     markup=False, highlight=False, soft_wrap=True)
        build.build_command(recording, format=format, rate=rate, bodies=bodies, units=units,
                            store=store or str(build.DEFAULT_STORE),
                            config_file=config_file, fluents_out=fluents_out, families=families, pairs=pairs,
                            workers=workers or build.default_workers(), base=base or build.DEFAULT_BASE,
                            classifier=classifier or build.classification.DEFAULT, show_config=show_config)
        return
    config = effective_config(config_file, families, pairs, GroundingConfig())
    if show_config:
        print(grounding_config.to_toml(config), end="")  # not through rich: it would wrap long lines of TOML
        return
    if recording is None:
        raise ConfigError("give a RECORDING: a recording file or a KIT take folder")
    out = checked_fluents_out(fluents_out)
    assert out is not None  # without --fluents-out, the old spelling above builds the graph
    rec = load_recording(recording, format, rate, bodies, units)
    with Progress(TextColumn("grounding {task.description}"), BarColumn(), MofNCompleteColumn(),
                  TimeElapsedColumn(), console=errors, transient=True) as bar:
        task = bar.add_task(rec.id, total=None)

        def advance(done: int, total: int) -> None:
            bar.update(task, completed=done, total=total)

        from activitykg.grounding.ground import ground

        table = ground(rec, config, progress=advance)
    with written(out) as (partial,):
        table.write(partial)
    console.print(f"{rec.id}: {len(table)} fluent intervals of {len(table.relation_names)} relations → {out}")


def register(app: typer.Typer) -> None:
    """Add ``activitykg ground`` to the CLI."""
    app.command("ground")(ground_command)
