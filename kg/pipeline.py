"""From a recording to its knowledge graph: ground, populate, derive interactions, classify.

:func:`build` does all of it for one recording in a private in-memory store and returns the
N-Triples of the recording's two graphs (``<base>recording/<id>`` and its ``…/inferred`` graph),
so that a worker process can build and the parent only loads: the on-disk store is opened by one
process. :func:`load_into` replaces the graphs in the target store atomically.

:func:`build_all` dispatches many recordings, one unit of work (:func:`build_file`) each, to local
worker processes or to a Dask cluster (:mod:`activitykg.kg.distributed`). With a SPARQL endpoint as
the store, a worker may write its recording's graphs itself (:func:`publish`, one atomic update).
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import TYPE_CHECKING

from activitykg import ontology
from activitykg.errors import ActivityKGError
from activitykg.grounding import config as grounding_config
from activitykg.grounding.abstraction import abstract, length_scale
from activitykg.grounding.calibration import calibrate
from activitykg.grounding.config import GroundingConfig
from activitykg.grounding.fluents import FluentTable
from activitykg.grounding.ground import ground_histories
from activitykg.grounding.readers import read
from activitykg.grounding.recording import Recording
from activitykg.kg import classification, rules
from activitykg.kg.populate import populate
from activitykg.kg.store import GraphData, GraphStore, Store, ask
from activitykg.kg.tbox import ontology_ntriples
from activitykg.ontology.iris import DEFAULT_BASE, ONTOLOGY, OWL, RecordingIRIs

if TYPE_CHECKING:
    from activitykg.kg.distributed import DaskCluster

#: What the knowledge graph holds by default: the relations the interaction rules and the named
#: queries use, between the pairs that matter for manipulation (``activitykg ground``
#: writes every family; ``--config`` chooses for the graph too).
KG_GROUNDING = grounding_config.from_mapping({
    "families": ["rcc8", "qdc", "vertical", "motion", "opra", "lr"],
    "pairs": [["hand", "object"], ["object", "object"], ["hand", "hand"], ["person", "person"],
              ["person", "object"]],
}, source="kg.pipeline.KG_GROUNDING")

Progress = Callable[[str], None]


@dataclass(frozen=True)
class Settings:
    """How a recording becomes a knowledge graph: grounding configuration, data base IRI, reasoner."""

    grounding: GroundingConfig = KG_GROUNDING
    base: str = DEFAULT_BASE
    classifier: str = classification.DEFAULT


@dataclass(frozen=True)
class Endpoint:
    """A SPARQL endpoint the workers write into themselves (``--publish-from workers``), with its bearer token."""

    url: str
    token: str | None = None


@dataclass(frozen=True)
class Publication:
    """Graphs a worker wrote into an :class:`Endpoint` itself: how many triples, in how many seconds."""

    triples: int
    seconds: float


@dataclass
class Built:
    """The graphs of one recording, and what it took to make them.

    Once a worker has published them (:func:`publish`), ``graphs`` is empty and ``published`` says
    how many triples it wrote and in how long: nothing is left to load.
    """

    recording: str
    graph: str
    graphs: list[GraphData]
    fluent_table: FluentTable | None = None
    entities: int = 0
    fluents: int = 0
    interactions: dict[str, int] = field(default_factory=dict)
    inferred: int = 0
    seconds: dict[str, float] = field(default_factory=dict)
    published: Publication | None = None

    @property
    def triples(self) -> int:
        """Triples of all its graphs."""
        if self.published is not None:
            return self.published.triples
        return sum(g.triples for g in self.graphs)


def build(recording: Recording, settings: Settings = Settings(), *, progress: Progress | None = None) -> Built:
    """Ground, populate, run the interaction rules and the reasoner for one recording."""
    clock: dict[str, float] = {}
    step = time.perf_counter()

    def lap(name: str) -> None:
        nonlocal step
        now = time.perf_counter()
        clock[name] = now - step
        step = now
        if progress:
            progress(name)

    iris = RecordingIRIs(recording.id, settings.base)
    histories = abstract(recording, settings.grounding)
    calibration = calibrate(histories, settings.grounding,
                            length_scale(histories.space, settings.grounding, recording.source.path))
    fluents = ground_histories(histories, settings.grounding, source=recording.source.path, calibration=calibration)
    lap("ground")
    data = populate(recording, fluents, histories, iris, calibration)
    lap("populate")
    work = GraphStore(None)
    graph = str(iris.graph)
    work.replace_graphs([GraphData(graph, data)])
    derived = rules.run(work, graph)
    stated = GraphData(graph, work.dump(graph))
    lap("rules")
    inferred = classification.inferred(graph, stated.ntriples, settings.classifier)
    lap("classify")
    graphs = [stated, inferred]
    return Built(recording.id, graph, graphs, fluents, len(set(fluents.entity_names)), len(fluents),
                 derived.per_rule, inferred.triples, clock)


def load_into(store: Store, built: Built) -> None:
    """Replace the recording's graphs in ``store`` (all or nothing); add the ontology graph if it is missing."""
    install_ontology(store)
    store.replace_graphs(built.graphs)


def install_ontology(store: Store) -> bool:
    """Put the ontology in its own named graph unless this version is there already; True if it loaded it.

    The check is one ``ASK`` for the ontology's ``owl:versionInfo``, so every load makes it; the ontology
    comes parsed by pyoxigraph (:func:`activitykg.kg.tbox.ontology_ntriples`), not by rdflib (slower).
    """
    graph = str(ONTOLOGY)
    if ask(store, f"ASK {{ GRAPH <{graph}> {{ <{graph}> <{OWL.versionInfo}> \"{ontology.VERSION}\" }} }}"):
        return False
    store.replace_graphs([GraphData(graph, ontology_ntriples())])
    return True


def publish(built: Built, endpoint: Endpoint) -> Built:
    """Write the recording's graphs into ``endpoint`` from this process, in one SPARQL update (all or
    nothing), and return its summary without the graphs."""
    from activitykg.kg.remote import RemoteStore

    started = time.perf_counter()
    with RemoteStore.from_url(endpoint.url, token=endpoint.token) as store:
        store.replace_graphs(built.graphs)
    done = Publication(built.triples, time.perf_counter() - started)
    return replace(built, graphs=[], published=done)


def build_file(path: Path, format: str | None, options: dict[str, object], settings: Settings,
               publish_to: Endpoint | None = None) -> Built:
    """Read one recording file and :func:`build` it, and :func:`publish` it to ``publish_to`` if given
    (the unit of work of a worker, local or on a cluster)."""
    built = build(read(path, format, **options), settings)
    return built if publish_to is None else publish(built, publish_to)


def build_all(paths: list[Path], format: str | None, options: dict[str, object], settings: Settings, *,
              workers: int = 1, cluster: DaskCluster | None = None, publish_to: Endpoint | None = None,
              ) -> Iterator[tuple[Path, Built | ActivityKGError]]:
    """Build many recordings, one :func:`build_file` each, on a Dask ``cluster`` if given, else in ``workers``
    local processes; yield each result (or its error) as it is done."""
    if cluster is not None:
        yield from cluster.build_all(paths, format, options, settings, publish_to=publish_to)
        return
    if workers <= 1 or len(paths) <= 1:
        for path in paths:
            try:
                yield path, build_file(path, format, options, settings, publish_to)
            except ActivityKGError as err:
                yield path, err
        return
    import multiprocessing  # only for worker processes: one recording is built here
    from concurrent.futures import ProcessPoolExecutor, as_completed

    context = multiprocessing.get_context("spawn")  # a fresh interpreter per worker: no forked JVM or locks
    with ProcessPoolExecutor(max_workers=workers, mp_context=context) as pool:
        futures = {pool.submit(build_file, path, format, options, settings, publish_to): path for path in paths}
        for future in as_completed(futures):
            try:
                yield futures[future], future.result()
            except ActivityKGError as err:
                yield futures[future], err
