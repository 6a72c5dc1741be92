"""``activitykg build RECORDING|FOLDER``: recordings into the knowledge graph.

Reads each recording, grounds it (:mod:`activitykg.grounding.ground`), turns it into RDF, derives its
interactions with the rules and classifies it with the OWL classifier (:mod:`activitykg.kg.pipeline`),
and loads its graphs into the store (``--store``, default ``./activitykg-store``), replacing what
the store held of that recording. A folder is built by parallel worker processes (``--workers``), or
by the workers of a Dask cluster (``--scheduler``, :mod:`activitykg.kg.distributed`), each recording
in its own graph; with a SPARQL endpoint as the store, ``--publish-from workers`` lets the workers
write their recordings' graphs themselves. ``--fluents-out`` also writes one recording's fluent table.
"""

from __future__ import annotations

import os
import time
from collections.abc import Callable, Iterator
from concurrent.futures import ThreadPoolExecutor
from contextlib import contextmanager
from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn
from rich.table import Table

from activitykg.errors import ActivityKGError, ConfigError, RecordingError, one_line
from activitykg.grounding import config as grounding_config
from activitykg.grounding.fluents import FluentTable
from activitykg.grounding.readers import discover
from activitykg.kg import classification
from activitykg.kg.cli.common import (
    BodiesOption,
    ClassifierOption,
    ConfigOption,
    FamiliesOption,
    FormatOption,
    PairsOption,
    RateOption,
    ShowConfigOption,
    StoreOption,
    UnitsOption,
    console,
    effective_config,
    errors,
    reader_options,
    show_table,
)
from activitykg.kg.locations import DEFAULT_STORE, open_store
from activitykg.kg.store import Store
from activitykg.ontology.iris import DEFAULT_BASE, checked_base
from activitykg.outputs import written

if TYPE_CHECKING:
    from rich.console import JustifyMethod

    from activitykg.kg.distributed import DaskCluster
    from activitykg.kg.pipeline import Endpoint, Settings

#: Who writes a recording's graphs into the store: the parent process, or the worker that built it.
PUBLISHERS = ("parent", "workers")


def default_workers() -> int:
    """Worker processes for a folder: the number of cores."""
    return os.cpu_count() or 1


def summary(table: FluentTable) -> Table:
    """Per relation: intervals and their total duration."""
    out = Table(show_edge=False, header_style="bold")
    justify: JustifyMethod
    for column, justify in (("relation", "left"), ("intervals", "right"), ("total s", "right")):
        out.add_column(column, justify=justify)
    for name, (count, seconds) in sorted(table.counts().items()):
        out.add_row(name, str(count), f"{seconds:.1f}")
    return out


def build_command(
    recording: Annotated[Path | None, typer.Argument(
        help="Recording file, KIT take folder, or a folder of recordings (not needed with --show-config).",
        show_default=False)] = None,
    format: FormatOption = None,
    rate: RateOption = None,
    bodies: BodiesOption = None,
    units: UnitsOption = None,
    store: StoreOption = str(DEFAULT_STORE),
    config_file: ConfigOption = None,
    fluents_out: Annotated[Path | None, typer.Option(
        "--fluents-out", help="Also write the fluent table of the one recording (.csv or .parquet).")] = None,
    families: FamiliesOption = None,
    pairs: PairsOption = None,
    workers: Annotated[int | None, typer.Option(
        "--workers", min=1, help="Worker processes for a folder of recordings (default: the number of cores).",
        show_default=False)] = None,
    scheduler: Annotated[str | None, typer.Option(
        "--scheduler", help="Build on a Dask cluster instead: local:N (N worker processes here), a scheduler "
        "address such as tcp://HOST:8786, or a scheduler file. The workers read the recordings, so they must see "
        "them at the same paths. Needs pip install 'activitykg[dask]'.", show_default=False)] = None,
    publish_from: Annotated[str, typer.Option(
        "--publish-from", help="Who writes each recording's graphs into the store: the parent, or the workers "
        "(with --store http://…: one atomic SPARQL update per recording, straight from the worker).")] = "parent",
    base: Annotated[str, typer.Option("--base", help="Base IRI of the recording data.")] = DEFAULT_BASE,
    classifier: ClassifierOption = classification.DEFAULT,
    show_config: ShowConfigOption = False,
) -> None:
    """Build recordings into the knowledge graph: fluents, interactions, inferred classes."""
    from activitykg.kg.cli.ground import checked_fluents_out
    from activitykg.kg.pipeline import KG_GROUNDING, Settings

    config = effective_config(config_file, families, pairs, KG_GROUNDING)
    if show_config:
        print(grounding_config.to_toml(config), end="")  # not through rich: it would wrap long lines of TOML
        return
    if recording is None:
        raise ConfigError("give a RECORDING: a recording file, a KIT take folder or a folder of recordings")
    fluents_out = checked_fluents_out(fluents_out)
    if classifier not in classification.CLASSIFIERS:
        raise ConfigError(f"--classifier: {classifier!r} is not one of {', '.join(classification.CLASSIFIERS)}")
    settings = Settings(config, checked_base(base), classifier)
    if scheduler is not None and workers is not None:
        raise ConfigError("--workers and --scheduler: give one (--scheduler local:N starts N Dask worker processes)")
    endpoint = _publisher(publish_from, store)
    options = reader_options(rate, bodies, units)
    paths = discover(recording, format)  # before the cluster starts: a wrong folder is said at once
    if not paths:
        raise RecordingError(recording, "holds no recordings of a known format")
    if fluents_out is not None and len(paths) > 1:
        raise ConfigError("--fluents-out takes one recording; give a recording, not a folder")
    # the cluster starts (in a thread) while the store is opened
    with _cluster(scheduler) as started, open_store(store) as target:
        cluster = started()
        if cluster is not None:
            console.print(cluster.describe(), soft_wrap=True, highlight=False)
            cluster.check(paths, endpoint)
        failed = _build_into(target, paths, format, options, settings, workers or default_workers(), fluents_out,
                             cluster, endpoint)
        console.print(f"store {store}: {target.triples()} triples in {len(target.graphs())} graphs",
                      soft_wrap=True)
    if failed:
        raise typer.Exit(code=2)


def _publisher(publish_from: str, store: str) -> Endpoint | None:
    """The endpoint the workers write into (``--publish-from workers``), or None when the parent loads."""
    from activitykg.kg.locations import TOKEN_ENV, is_endpoint  # not kg.remote: it imports httpx
    from activitykg.kg.pipeline import Endpoint

    if publish_from not in PUBLISHERS:
        raise ConfigError(f"--publish-from: {publish_from!r} is not one of {', '.join(PUBLISHERS)}")
    if publish_from == "parent":
        return None
    if not is_endpoint(store):
        raise ConfigError(f"--publish-from workers: the workers write into a SPARQL endpoint, so --store must be an "
                          f"http(s) URL such as http://HOST:7878/, not the folder {store}")
    return Endpoint(store, os.environ.get(TOKEN_ENV) or None)


@contextmanager
def _cluster(scheduler: str | None) -> Iterator[Callable[[], DaskCluster | None]]:
    """The Dask cluster of ``--scheduler``, started (or connected to) in a thread of its own while the caller
    goes on: the function yielded waits for it, and returns None without ``--scheduler``. The cluster is
    closed on leaving; if the caller fails first (say, the store is in use), its error is the one raised,
    once the start has ended."""
    if scheduler is None:
        yield lambda: None
        return
    from activitykg.kg.distributed import DaskCluster, checked_scheduler

    checked_scheduler(scheduler)  # a malformed --scheduler or no Dask: said at once, before anything starts
    with ThreadPoolExecutor(max_workers=1, thread_name_prefix="activitykg-dask") as pool:
        starting = pool.submit(DaskCluster, scheduler)
        try:
            yield starting.result
        finally:
            if starting.exception() is None:  # waits for the start to end; its error, if any, the caller raised
                starting.result().close()


def _build_into(store: Store, paths: list[Path], format: str | None, options: dict[str, object],
                settings: Settings, workers: int, fluents_out: Path | None, cluster: DaskCluster | None,
                endpoint: Endpoint | None) -> int:
    """Build every recording and load it (unless its worker published it); print a summary row per recording
    and what was retried; return how many failed."""
    from activitykg.kg.pipeline import build_all, install_ontology, load_into

    if endpoint is not None:
        install_ontology(store)  # once, here: the workers write their recordings' graphs only
    rows = Table(show_edge=False, header_style="bold", caption="build = ground + populate / rules / classify, "
                 "seconds; load: by " + ("the worker" if endpoint else "this process"))
    rows.add_column("recording", overflow="fold")
    for column in ("entities", "fluents", "actions", "triples", "build", "load"):
        rows.add_column(column, justify="right", no_wrap=True)
    failed, last = 0, None
    with Progress(TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(), TimeElapsedColumn(),
                  console=errors, transient=True) as bar:
        task = bar.add_task(f"building {len(paths)} recording(s)", total=len(paths))
        for _, result in build_all(paths, format, options, settings, workers=min(workers, len(paths)),
                                   cluster=cluster, publish_to=endpoint):
            bar.advance(task)
            if isinstance(result, ActivityKGError):
                failed += 1
                errors.print(f"activitykg: error: {one_line(str(result))}", markup=False, highlight=False,
                             soft_wrap=True)
                continue
            if result.published is None:
                started = time.perf_counter()
                load_into(store, result)
                loaded = time.perf_counter() - started
            else:
                loaded = result.published.seconds
            if fluents_out is not None and result.fluent_table is not None:
                with written(fluents_out) as (partial,):
                    result.fluent_table.write(partial)
            s, last = result.seconds, result
            rows.add_row(result.recording, str(result.entities), str(result.fluents),
                         str(sum(result.interactions.values())), str(result.triples),
                         f"{s['ground'] + s['populate']:.1f}/{s['rules']:.1f}/{s['classify']:.1f}", f"{loaded:.2f}")
    if len(paths) == 1 and last is not None and last.fluent_table is not None:
        console.print(f"[bold]{last.recording}[/bold]: {last.fluents} fluent intervals in the graph", soft_wrap=True)
        show_table(summary(last.fluent_table))
    show_table(rows)
    for path, attempts in (cluster.retried if cluster else {}).items():
        console.print(f"retried {path}: its task started on {', '.join(attempts)} (a worker was lost "
                      "under it)", soft_wrap=True, highlight=False)
    return failed


def register(app: typer.Typer) -> None:
    """Add ``activitykg build`` to the CLI."""
    app.command("build")(build_command)
