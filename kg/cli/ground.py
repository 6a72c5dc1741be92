"""``activitykg ground RECORDING``: a recording (or a folder of them) into the knowledge graph.

Reads each recording, grounds it (:mod:`grounding.ground`), turns it into RDF, derives its
interactions with the rules and classifies it with the reasoner (:mod:`kg.pipeline`), and loads its
graphs into the store (``--store``, default ``./activitykg-store``), replacing what the store held of
that recording. A folder is built by parallel worker processes (``--workers``), each recording in
its own graph. With ``--fluents-out FILE.csv|.parquet`` and no ``--store``, it only writes the fluent
table of one recording (every relation family by default) and touches no store.
"""

from __future__ import annotations

import os
import time
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Optional

import typer
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn
from rich.table import Table

from grounding import config as grounding_config
from grounding.config import GroundingConfig
from grounding.errors import ActivityKGError, ConfigError, RecordingError
from grounding.fluents import FluentTable
from grounding.ground import ground
from grounding.readers import discover
from grounding.recording import Recording
from kg import reasoner
from kg.cli.common import DEFAULT_STORE, FormatOption, RateOption, console, errors, load_recording, open_store
from kg.store import Store
from ontology.namespaces import DEFAULT_BASE, checked_base

if TYPE_CHECKING:
    from kg.pipeline import Settings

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


def effective_config(config_file: Path | None, families: str | None, pairs: str | None,
                     default: GroundingConfig = GroundingConfig()) -> GroundingConfig:
    """The configuration from ``--config`` (or ``default``), with ``--families`` and ``--pairs`` applied."""
    config = grounding_config.load(config_file, default) if config_file else default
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
    recording: Annotated[Optional[Path], typer.Argument(
        help="Recording file, KIT take folder, or a folder of recordings (not needed with --show-config).",
        show_default=False)] = None,
    format: FormatOption = None,
    rate: RateOption = None,
    store: Annotated[Optional[str], typer.Option(
        "--store", help=f"The knowledge-graph store: a folder (default ./{DEFAULT_STORE}) or a SPARQL endpoint URL.")
    ] = None,
    config_file: Annotated[Optional[Path], typer.Option(
        "--config", help="TOML grounding configuration (families, pairs, thresholds); see --show-config.")] = None,
    fluents_out: Annotated[Optional[Path], typer.Option(
        "--fluents-out", help="Write the fluent table here (.csv, or .parquet with activitykg\\[parquet]).")] = None,
    families: Annotated[Optional[str], typer.Option(
        "--families", help="Comma-separated relation families, e.g. rcc8,qdc,motion.")] = None,
    pairs: Annotated[Optional[str], typer.Option(
        "--pairs", help="Comma-separated pairs of kinds to relate, e.g. hand-object,object-object.")] = None,
    workers: Annotated[int, typer.Option(
        "--workers", min=1, help="Worker processes for a folder of recordings (default: the number of cores).")
    ] = os.cpu_count() or 1,
    base: Annotated[str, typer.Option("--base", help="Base IRI of the recording data.")] = DEFAULT_BASE,
    reasoner_name: Annotated[str, typer.Option(
        "--reasoner", help=f"Reasoner for the inferred graph: {', '.join(reasoner.REASONERS)}.")] = reasoner.DEFAULT,
    show_config: Annotated[bool, typer.Option(
        "--show-config", help="Print the effective configuration as TOML (with every default) and exit.")] = False,
) -> None:
    """Ground recordings into the knowledge graph: fluents, interactions, inferred classes."""
    from kg.pipeline import KG_GROUNDING, Settings  # noqa: PLC0415 - the pipeline's imports are heavy; --help is not

    fluents_only = fluents_out is not None and store is None
    config = effective_config(config_file, families, pairs, GroundingConfig() if fluents_only else KG_GROUNDING)
    if show_config:
        print(grounding_config.to_toml(config), end="")  # not through rich: it would wrap long lines of TOML
        return
    if recording is None:
        raise ConfigError("give a RECORDING: a recording file, a KIT take folder or a folder of recordings")
    if fluents_out is not None and fluents_out.suffix not in FLUENT_SUFFIXES:
        raise ConfigError(f"--fluents-out: {fluents_out} has suffix {fluents_out.suffix!r} "
                          f"(expected {' or '.join(FLUENT_SUFFIXES)})")
    if fluents_only:
        _write_fluents(load_recording(recording, format, rate), config, fluents_out)
        return
    if reasoner_name not in reasoner.REASONERS:
        raise ConfigError(f"--reasoner: {reasoner_name!r} is not one of {', '.join(reasoner.REASONERS)}")
    settings = Settings(config, checked_base(base), reasoner_name)
    paths = discover(recording, format)
    if not paths:
        raise RecordingError(recording, "holds no recordings of a known format")
    if fluents_out is not None and len(paths) > 1:
        raise ConfigError("--fluents-out takes one recording; give a recording, not a folder")
    options = {} if rate is None else {"rate": rate}
    with open_store(store or DEFAULT_STORE) as target:
        failed = _build_into(target, paths, format, options, settings, workers, fluents_out)
        console.print(f"store {store or DEFAULT_STORE}: {target.triples()} triples in {len(target.graphs())} "
                      "graphs", soft_wrap=True)
    if failed:
        raise typer.Exit(code=2)


def _write_fluents(rec: Recording, config: GroundingConfig, out: Path) -> None:
    with Progress(TextColumn("grounding {task.description}"), BarColumn(), MofNCompleteColumn(),
                  TimeElapsedColumn(), console=errors, transient=True) as bar:
        task = bar.add_task(rec.id, total=None)

        def advance(done: int, total: int) -> None:
            bar.update(task, completed=done, total=total)

        table = ground(rec, config, progress=advance)
    table.write(out)
    console.print(f"{rec.id}: {len(table)} fluent intervals of {len(table.relation_names)} relations → {out}")


def _build_into(store: Store, paths: list[Path], format: str | None, options: dict[str, object],
                settings: Settings, workers: int, fluents_out: Path | None) -> int:
    """Build every recording and load it; print a summary row per recording; return how many failed."""
    from kg.pipeline import build_all, load_into  # noqa: PLC0415 - see ground_command
    rows = Table(show_edge=False, header_style="bold", caption="build = ground + populate / rules / reasoner, seconds")
    rows.add_column("recording", overflow="fold")
    for column in ("entities", "fluents", "actions", "triples", "build", "load"):
        rows.add_column(column, justify="right", no_wrap=True)
    failed, last = 0, None
    with Progress(TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(), TimeElapsedColumn(),
                  console=errors, transient=True) as bar:
        task = bar.add_task(f"grounding {len(paths)} recording(s)", total=len(paths))
        for path, result in build_all(paths, format, options, settings, workers=min(workers, len(paths))):
            bar.advance(task)
            if isinstance(result, ActivityKGError):
                failed += 1
                errors.print(f"activitykg: error: {result}", markup=False, highlight=False, soft_wrap=True)
                continue
            started = time.perf_counter()
            load_into(store, result)
            loaded = time.perf_counter() - started
            if fluents_out is not None:
                result.fluent_table.write(fluents_out)
            s, last = result.seconds, result
            rows.add_row(result.recording, str(result.entities), str(result.fluents),
                         str(sum(result.interactions.values())), str(result.triples),
                         f"{s['ground'] + s['populate']:.1f}/{s['rules']:.1f}/{s['reasoner']:.1f}", f"{loaded:.2f}")
    if len(paths) == 1 and last is not None:
        console.print(f"[bold]{last.recording}[/bold]: {last.fluents} fluent intervals in the graph")
        console.print(summary(last.fluent_table))
    console.print(rows)
    return failed


def register(app: typer.Typer) -> None:
    """Add ``activitykg ground`` to the CLI."""
    app.command("ground")(ground_command)
