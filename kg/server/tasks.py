"""What the worker processes of :mod:`activitykg.kg.server.executor` do: queries, descriptions and writes on the store.

Readers hold the store open read-only, one handle per process, and reopen it when the server's
write generation has moved on (a read-only RocksDB handle does not see later writes). Writes open
the store read-write for the one operation and close it explicitly before returning or raising, so
that no write handle stays open beside the readers' (Oxigraph leaves reading while another process
writes undefined; the executor lets no read run during a write) nor beside the next write's (an
exception's traceback, which pebble keeps until the next task, would otherwise keep it open: a
failed update followed by a ``DROP`` lost the ``DROP``).

Every answer is serialised here, into a buffer that refuses to grow past the configured result
size, so an oversized result is stopped where it is produced.
"""

from __future__ import annotations

import io
import signal
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from http import HTTPStatus
from multiprocessing.sharedctypes import Synchronized
from typing import Any, TypeVar

import pyoxigraph as ox

from activitykg.kg.server.errors import EndpointError
from activitykg.kg.server.negotiation import GRAPHS, RESULTS
from activitykg.kg.server.update_dataset import with_dataset
from activitykg.kg.store import GraphData, GraphStore, StoreError
from activitykg.ontology.namespaces import RDFS

T = TypeVar("T")


@dataclass(frozen=True)
class QueryTask:
    """A SPARQL query and how to answer it.

    ``results_type`` / ``graph_type``: the negotiated media type for SELECT/ASK and for
    CONSTRUCT/DESCRIBE answers (``None``: the client accepts none). ``default_graphs``: the
    ``default-graph-uri``s (their union is the default graph; none: the union of all graphs);
    ``named_graphs``: the ``named-graph-uri``s (none: every named graph). ``bindings``: variables
    bound to IRIs before evaluation (how descriptions name their resource without building text).
    """

    sparql: str
    results_type: str | None
    graph_type: str | None
    max_bytes: int
    default_graphs: tuple[str, ...] = ()
    named_graphs: tuple[str, ...] = ()
    bindings: tuple[tuple[str, str], ...] = ()


@dataclass(frozen=True)
class Answer:
    """A serialised answer, its media type, and whether it is a graph (else SELECT/ASK results)."""

    media_type: str
    body: bytes
    is_graph: bool


class _Bounded(io.BytesIO):
    """A binary output that refuses (422) to grow past ``limit`` bytes."""

    def __init__(self, limit: int) -> None:
        super().__init__()
        self.limit = limit

    def write(self, data: Any, /) -> int:  # any buffer, as BytesIO takes
        written = super().write(data)
        if self.tell() > self.limit:
            raise EndpointError(f"the result is larger than this server's limit of {self.limit // 2**20} MB "
                                 "(narrow the query, add LIMIT/OFFSET to page through it, or start the server "
                                 "with a larger --max-result-mb)", HTTPStatus.UNPROCESSABLE_ENTITY)
        return written


# -- readers -------------------------------------------------------------------------------------------

class _Reader:
    """This process's read-only handle on the store, reopened when the write generation changes."""

    def __init__(self, path: str, generation: Synchronized) -> None:
        self.path, self.generation = path, generation
        self.seen = -1
        self.store: ox.Store | None = None

    def get(self) -> ox.Store:
        current = self.generation.value
        if self.store is None or current != self.seen:
            self.store = None  # close the stale handle first
            self.store = ox.Store.read_only(self.path)
            self.seen = current
        return self.store


_READER: _Reader | None = None


def _die_on_sigterm() -> None:
    # pebble stops a worker with SIGTERM and a Python handler, which cannot run while Oxigraph
    # evaluates (the GIL is held), so it would wait 3 s before SIGKILL; die at once instead.
    signal.signal(signal.SIGTERM, signal.SIG_DFL)


def start_reader(path: str, generation: Synchronized) -> None:
    """Initialise a reader process (pebble's ``initializer``)."""
    global _READER  # noqa: PLW0603 - one reader per worker process, made by pebble's initializer
    _die_on_sigterm()
    _READER = _Reader(path, generation)


def start_writer() -> None:
    """Initialise the writer process (pebble's ``initializer``)."""
    _die_on_sigterm()


def ready() -> None:
    """Nothing, in a started worker: the server runs it on each at start-up, so that workers (and the
    readers' store handles) are up before the first request."""
    if _READER is not None:
        _READER.get()


def in_time(deadline: float, function: Callable[..., T], *args: Any) -> T | None:
    """``function(*args)``, unless the request's ``deadline`` (``time.time()``) has passed while the task
    waited for this worker: its answer has been given up already."""
    if time.time() > deadline:
        return None
    return function(*args)


def _store() -> ox.Store:
    if _READER is None:
        raise EndpointError("worker process not initialised (start_reader was not run)")
    return _READER.get()


def run_query(task: QueryTask) -> Answer:
    """Evaluate a query and serialise its answer in the negotiated media type."""
    options: dict[str, Any] = {}
    if task.default_graphs:
        options["default_graph"] = [ox.NamedNode(g) for g in task.default_graphs]
    else:
        options["use_default_graph_as_union"] = True
    if task.named_graphs:
        options["named_graphs"] = [ox.NamedNode(g) for g in task.named_graphs]
    if task.bindings:
        options["substitutions"] = {ox.Variable(name): ox.NamedNode(value) for name, value in task.bindings}
    try:
        result = _store().query(task.sparql, **options)
    except SyntaxError as err:
        raise EndpointError(f"the query is not valid SPARQL: {_flat(err)}", HTTPStatus.BAD_REQUEST) from None
    is_graph = isinstance(result, ox.QueryTriples)
    media_type = task.graph_type if is_graph else task.results_type
    offers: Mapping[str, ox.RdfFormat | ox.QueryResultsFormat | None] = GRAPHS if is_graph else RESULTS
    if media_type is None or offers.get(media_type) is None:
        kind = "CONSTRUCT/DESCRIBE" if is_graph else "SELECT/ASK"
        available = ", ".join(m for m, f in offers.items() if f is not None)
        raise EndpointError(f"a {kind} answer is available as {available}; the request's Accept allows none",
                            HTTPStatus.NOT_ACCEPTABLE)
    out = _Bounded(task.max_bytes)
    try:
        if isinstance(result, ox.QueryTriples):
            result.serialize(out, format=GRAPHS[media_type])
        else:
            result.serialize(out, format=RESULTS[media_type])
    except OSError as err:
        raise EndpointError(f"evaluating the query failed: {err}") from None
    return Answer(media_type, out.getvalue(), is_graph)


def exists(iri: str) -> bool:
    """True if some triple of any graph has ``iri`` as its subject or object."""
    query = "ASK { { ?x ?p ?o } UNION { ?s ?q ?x } }"
    return bool(_store().query(query, use_default_graph_as_union=True,
                               substitutions={ox.Variable("x"): ox.NamedNode(iri)}))


def list_graphs() -> list[tuple[str, str | None]]:
    """The named graphs, each with the ``rdfs:label`` of the recording it holds (if it holds one)."""
    query = (f"SELECT ?g (SAMPLE(?l) AS ?label) WHERE {{ GRAPH ?g {{ }} "
             f"OPTIONAL {{ GRAPH ?g {{ ?g <{RDFS.label}> ?l }} }} }} GROUP BY ?g ORDER BY ?g")
    rows = _store().query(query)
    assert isinstance(rows, ox.QuerySolutions)  # a SELECT
    return [(row["g"].value, row["label"].value if row["label"] else None) for row in rows]


def dump_graph(graph: str, media_type: str, max_bytes: int) -> Answer | None:
    """A named graph serialised (Graph Store Protocol GET), or ``None`` if there is no such graph."""
    store = _store()
    node = ox.NamedNode(graph)
    if not store.contains_named_graph(node):
        return None
    out = _Bounded(max_bytes)
    store.dump(out, format=GRAPHS[media_type], from_graph=node)
    return Answer(media_type, out.getvalue(), True)


# -- writers: each opens the store read-write for one operation --------------------------------------

def apply_update(path: str, sparql: str, default_graphs: tuple[str, ...] = (),
                 named_graphs: tuple[str, ...] = ()) -> None:
    """Run a SPARQL update as one transaction, its ``WHERE`` reading the union of the graphs as queries do
    (or the ``using-graph-uri`` / ``using-named-graph-uri`` graphs given): see
    :mod:`activitykg.kg.server.update_dataset`."""
    with GraphStore(path) as store:
        given = bool(default_graphs or named_graphs)
        text = with_dataset(sparql, default_graphs, named_graphs, [] if given else store.graphs(),
                            from_request=given)
        try:
            store.update(text)
        except StoreError as err:
            if text == sparql:
                raise EndpointError(_flat(err), HTTPStatus.BAD_REQUEST) from None
            problem = _problem_of(sparql)  # the message about the client's text, not the one with USING added
            if problem is None:
                raise EndpointError(f"adding the union dataset to this update broke it ({err}); give the graphs with "
                                    "USING or using-graph-uri") from None
            raise EndpointError(_flat(problem), HTTPStatus.BAD_REQUEST) from None


def _flat(message: object) -> str:
    """A parser's message on one line (Oxigraph lays out its lists of expected tokens over several)."""
    return " ".join(str(message).split())


def _problem_of(sparql: str) -> str | None:
    """What is wrong with an update, found by running it on an empty scratch store (None if nothing is)."""
    try:
        GraphStore(None).update(sparql)
    except StoreError as err:
        return str(err)
    return None


def store_graph(path: str, graph: str, body: bytes, media_type: str, replace: bool) -> bool:
    """Put (``replace``) or add (merge) an RDF document into a named graph; True if the graph is new."""
    syntax = GRAPHS[media_type]
    if syntax is None:
        raise EndpointError(f"{media_type} is not an RDF syntax this store reads", HTTPStatus.UNSUPPORTED_MEDIA_TYPE)
    try:
        triples = ox.serialize((quad.triple for quad in ox.parse(body, format=syntax, base_iri=graph)),
                               format=ox.RdfFormat.N_TRIPLES) or b""
    except SyntaxError as err:
        raise EndpointError(f"the {syntax.name} document is not valid: {err}", HTTPStatus.BAD_REQUEST) from None
    with GraphStore(path) as store:
        created = not store.store.contains_named_graph(ox.NamedNode(graph))
        if replace:
            store.replace_graphs([GraphData(graph, triples)])
        else:
            store.update(f"INSERT DATA {{ GRAPH <{graph}> {{ {triples.decode()} }} }}")
    return created


def delete_graph(path: str, graph: str) -> bool:
    """Remove a named graph; True if it existed."""
    with GraphStore(path) as store:
        existed = store.store.contains_named_graph(ox.NamedNode(graph))
        if existed:
            store.drop_graphs([graph])
    return existed
