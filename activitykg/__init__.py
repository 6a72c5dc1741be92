"""activitykg: knowledge graphs of everyday human activities, from recordings of people and objects.

The handful of things a user needs, as functions and types of this module::

    import activitykg as akg

    recording = akg.read("take_3")            # or akg.scene(): the paper's "pass a cup"
    fluents = akg.ground(recording)           # qualitative relations as intervals (a FluentTable)
    store = akg.open_store("activitykg-store")
    built = akg.build(recording)              # fluents, interactions and classes as RDF
    akg.load(store, built)                    # into the store, replacing that recording's graphs
    akg.query(store, "interactions")          # a named query of the library, or SPARQL text

Everything else lives in the layers: :mod:`activitykg.grounding` (recordings to fluents, no RDF),
:mod:`activitykg.kg` (store, rules, classification, export, server, CLI) and
:mod:`activitykg.ontology` (the OWL sources and the vocabularies). Importing this module is cheap:
each function imports its layer when it is first called.
"""

from __future__ import annotations

import importlib
from pathlib import Path
from typing import TYPE_CHECKING, Any

from activitykg.errors import ActivityKGError, ConfigError, RecordingError

#: The release (the package's version: ``pyproject.toml`` reads it from here; the ontology's ``owl:versionInfo``).
__version__ = "0.1.0"

if TYPE_CHECKING:
    import pyoxigraph as ox

    from activitykg.grounding.config import GroundingConfig
    from activitykg.grounding.fluents import FluentTable
    from activitykg.grounding.recording import Recording
    from activitykg.kg.pipeline import Built
    from activitykg.kg.store import Store

__all__ = [
    "AKG", "DUL", "ONTOLOGY", "SOMA", "ActivityKGError", "Built", "ConfigError", "FluentTable", "GroundingConfig",
    "Recording", "RecordingError", "Store", "build", "config", "ground", "load", "open_store", "query", "read", "scene",
]

#: Types and vocabularies this module offers, and where they are defined (imported on first use).
_LAZY = {
    "Built": "activitykg.kg.pipeline",
    "FluentTable": "activitykg.grounding.fluents",
    "GroundingConfig": "activitykg.grounding.config",
    "Recording": "activitykg.grounding.recording",
    "Store": "activitykg.kg.store",
    "AKG": "activitykg.ontology.namespaces",
    "DUL": "activitykg.ontology.namespaces",
    "SOMA": "activitykg.ontology.namespaces",
    "ONTOLOGY": "activitykg.ontology.namespaces",
}


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        value = getattr(importlib.import_module(_LAZY[name]), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'activitykg' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))


def read(path: str | Path, *, format: str | None = None, **options: Any) -> Recording:
    """Read a recording: a KIT take folder, an NTU ``.skeleton`` file, a CAD-120 evar file, or the native format.

    The format is detected when not given. ``options`` go to the format's reader (``rate=60.0``
    for a KIT-layout take without timestamps); an option the reader does not take is an error.

    >>> import activitykg as akg
    >>> akg.read("no/such/take")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    activitykg.errors.RecordingError: no/such/take: does not exist
    """
    from activitykg.grounding.readers import read as read_recording

    return read_recording(path, format, **options)


def scene(*, route: str = "over", cup: str = "full", seed: int = 0, noise: float = 0.0, drop: float = 0.0) -> Recording:
    """The paper's running example, generated: Person1 passes a cup to Person2, over or around a laptop.

    ``noise`` is the standard deviation (m) of tracking noise, ``drop`` the fraction of dropped
    frames; the same arguments always give the same recording, with its ground truth.

    >>> import activitykg as akg
    >>> recording = akg.scene()
    >>> recording.id, recording.source.rate
    ('pass-the-cup-over-full-seed0', 30.0)
    >>> sorted({s.label for s in recording.ground_truth.segments})
    ['passing_over', 'pick_up', 'put_down', 'reach_for', 'retreat']
    """
    from activitykg.grounding.scenes import pass_the_cup

    return pass_the_cup(seed, route=route, cup=cup, noise=noise, drop=drop)


def config(file: str | Path | None = None, **changes: Any) -> GroundingConfig:
    """A grounding configuration: the defaults, or a TOML file over them, with top-level ``changes``.

    >>> import activitykg as akg
    >>> akg.config().topology.touch_tolerance
    0.01
    >>> akg.config(families=("rcc8", "qdc")).families
    ('rcc8', 'qdc')
    >>> akg.config(families=("nine-intersection",))  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    activitykg.errors.ConfigError: config: families: unknown family 'nine-intersection' (expected some of rcc8, ...)
    """
    from activitykg.grounding import config as grounding_config

    base = grounding_config.load(file) if file is not None else grounding_config.GroundingConfig()
    return grounding_config.replace(base, **changes) if changes else base


def ground(recording: Recording, config: GroundingConfig | None = None) -> FluentTable:
    """The recording's fluents: every relation of the configured families as maximal intervals.

    Without a configuration every spatial family is computed for every pair of entities.

    >>> import activitykg as akg
    >>> fluents = akg.ground(akg.scene(), akg.config(families=("rcc8",)))
    >>> bool(fluents.holds_at("rcc8:ec", "cup", "table", at=0.5))
    True
    """
    from activitykg.grounding.ground import ground as ground_recording

    return ground_recording(recording, config)


def build(recording: Recording, *, config: GroundingConfig | None = None, classifier: str = "rl",
          base: str | None = None) -> Built:
    """The recording's knowledge graph: its fluents, the interactions the rules derive and the classes
    the OWL classifier (``rl``, ``hermit`` or ``none``) infers, as N-Triples of its named graphs.

    ``config`` defaults to what the knowledge graph holds by default (the families and pairs the
    rules use); ``base`` is the IRI under which the recording's terms are minted.

    >>> import activitykg as akg
    >>> built = akg.build(akg.scene(), classifier="none")
    >>> built.graph
    'https://w3id.org/activitykg/recording/pass-the-cup-over-full-seed0'
    >>> built.interactions["pick_up"]
    1
    """
    from activitykg.kg import pipeline

    settings = pipeline.Settings(config or pipeline.KG_GROUNDING, base or pipeline.DEFAULT_BASE, classifier)
    return pipeline.build(recording, settings)


def open_store(location: str | Path | None = None, *, read_only: bool = False) -> Store:
    """A knowledge-graph store: in memory (no ``location``), an Oxigraph folder, or a SPARQL endpoint URL.

    >>> import activitykg as akg
    >>> with akg.open_store() as store:
    ...     store.graphs()
    []
    """
    from activitykg.kg.locations import open_store as open_location

    return open_location(location, read_only=read_only)


def load(store: Store, built: Built) -> None:
    """Put a built recording into the store, replacing its graphs there all or nothing (and the
    ontology's graph, when the store lacks this version of it).

    >>> import activitykg as akg
    >>> store = akg.open_store()
    >>> akg.load(store, akg.build(akg.scene(), classifier="none"))
    >>> store.graphs()  # the recording's graph and the ontology's (no classifier: no inferred graph)
    ['https://w3id.org/activitykg/ontology', 'https://w3id.org/activitykg/recording/pass-the-cup-over-full-seed0']
    """
    from activitykg.kg.pipeline import load_into

    load_into(store, built)


def query(store: Store, sparql: str, *, graphs: list[str] | None = None,
          **params: str) -> ox.QuerySolutions | ox.QueryBoolean | ox.QueryTriples | list[ox.Triple]:
    """Run a named query of the library (``interactions``, ``fluents`` …) or SPARQL text on the store.

    ``params`` give the query's parameters as ``activitykg query --param`` reads them (an IRI, a
    prefixed name, a relation such as ``rcc8:ec``, a number, or a name from the data). ``graphs``
    (graph IRIs or recordings' names) restrict the default graph, which is otherwise every graph.
    The project's prefixes (``akg:``, ``dul:``, ``soma:`` …) need no declaration.

    >>> import activitykg as akg
    >>> store = akg.open_store()
    >>> akg.load(store, akg.build(akg.scene(), classifier="none"))
    >>> for row in akg.query(store, "interactions", task="akg:PickingUp"):
    ...     print(row["label"].value, "from", round(float(row["begin"].value), 2), "s")
    Person1 picks up the cup from 1.6 s
    >>> len(list(akg.query(store, "fluents", entity="laptop", recording="pass-the-cup-over-full-seed0"))) > 10
    True
    >>> bool(akg.query(store, "ASK { ?pass dul:executesTask/a akg:Passing }"))
    True
    """
    from activitykg.kg import named_queries

    # SPARQL text has white space; a query's name or a .rq file's path has none.
    named = named_queries.parse(sparql) if any(c.isspace() for c in sparql.strip()) else named_queries.resolve(sparql)
    values = named_queries.parameters(named, [f"{key}={value}" for key, value in params.items()])
    return named_queries.run(store, named, values, named_queries.graphs_named(store, graphs or []))
