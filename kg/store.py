"""The embedded Oxigraph store: named graphs per recording, replaced atomically, queried with SPARQL.

One thin class, :class:`GraphStore`, over :class:`pyoxigraph.Store` (on disk by default, in memory on
request). Its one way to write a recording is :meth:`GraphStore.replace_graphs`: the named graphs
given are replaced as a whole, and if anything fails the store is left exactly as it was.

How it writes: a graph that does not exist yet is bulk-loaded (the fast path; on failure the
partial graph is removed again, which restores the previous state: no graph); a graph that exists
is replaced by one SPARQL update ``DROP …; INSERT DATA …``, which Oxigraph applies as one
transaction (slower, as it parses the data as SPARQL; staging the data in a temporary graph and
``MOVE``-ing it was slower still, and a ``remove_graph`` followed by a load is not atomic). The
figures: ``docs/benchmarks/knowledge-graph.md``.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Protocol

import pyoxigraph as ox

from activitykg.errors import ActivityKGError


class StoreError(ActivityKGError):
    """The store cannot be opened, or a load or query on it failed; the message says which and why."""


#: What a query answers: solutions (SELECT), a boolean (ASK) or triples (CONSTRUCT, DESCRIBE; a list
#: when they came from a SPARQL endpoint). :func:`solutions` and :func:`ask` take the form they expect.
QueryResult = ox.QuerySolutions | ox.QueryBoolean | ox.QueryTriples | list[ox.Triple]
#: A custom SPARQL function: RDF terms in, an RDF term out (``None`` for an error, as SPARQL's own do).
Function = Callable[..., ox.NamedNode | ox.BlankNode | ox.Literal | ox.Triple | None]


def _in_use(folder: Path) -> str:
    """Why RocksDB's ``LOCK`` of a store folder is taken: by which process, from ``/proc/locks`` (Linux)."""
    holder = None
    try:
        status = (folder / "LOCK").stat()
        lock = f"{os.major(status.st_dev):02x}:{os.minor(status.st_dev):02x}:{status.st_ino}"
        for line in Path("/proc/locks").read_text().splitlines():
            fields = line.replace("->", "").split()  # "1: POSIX  ADVISORY  WRITE 4242 fe:00:2155237 0 EOF"
            if len(fields) > 5 and fields[5] == lock:
                holder = int(fields[4])
                break
    except (OSError, ValueError):
        pass
    if holder == os.getpid():
        return "the store is already open for writing in this process"
    who = f" (pid {holder})" if holder else ""
    return (f"the store is in use by another process{who}, which writes to it (a build, or `activitykg serve "
            "--allow-update`); wait for it to finish or stop it, or read the store through that server")


@dataclass(frozen=True)
class GraphData:
    """The N-Triples of one named graph, ready to load."""

    graph: str
    ntriples: bytes

    @property
    def triples(self) -> int:
        """Number of triples (one per line)."""
        return self.ntriples.count(b"\n")


class Store(Protocol):
    """The store API every command uses: :class:`GraphStore` (embedded) and :class:`activitykg.kg.remote.RemoteStore`
    (a SPARQL 1.1 endpoint) implement it with the same meaning, including all-or-nothing replacement."""

    def __enter__(self) -> Store: ...
    def __exit__(self, *exc_info: object) -> None: ...
    def close(self) -> None: ...
    def graphs(self) -> list[str]: ...
    def has_graph(self, graph: str) -> bool: ...
    def triples(self, graph: str | None = None) -> int: ...
    def replace_graphs(self, data: Iterable[GraphData]) -> None: ...
    def drop_graphs(self, graphs: Iterable[str]) -> None: ...
    def query(self, sparql: str, *, graphs: list[str] | None = None,
              functions: Mapping[ox.NamedNode, Function] | None = None,
              substitutions: Mapping[str, ox.NamedNode | ox.Literal] | None = None,
              prefixes: Mapping[str, str] | None = None) -> QueryResult: ...
    def update(self, sparql: str, *, functions: Mapping[ox.NamedNode, Function] | None = None) -> None: ...
    def dump(self, graph: str, format: ox.RdfFormat = ox.RdfFormat.N_TRIPLES) -> bytes: ...


class GraphStore:
    """A pyoxigraph store holding the ontology graph and, per recording, its data and inferred graphs."""

    def __init__(self, path: Path | str | None, *, read_only: bool = False) -> None:
        """Open (creating if needed) the store at ``path``; ``None`` makes an in-memory store."""
        self.path = None if path is None else Path(path)
        self._store: ox.Store | None
        try:
            if self.path is None:
                self._store = ox.Store()
            elif read_only:
                self._store = ox.Store.read_only(str(self.path))
            else:
                self.path.mkdir(parents=True, exist_ok=True)
                self._store = ox.Store(str(self.path))
        except OSError as err:
            if self.path is not None and "LOCK" in str(err):
                raise StoreError(f"cannot open the store at {self.path}: {_in_use(self.path)}") from None
            raise StoreError(f"cannot open the store at {self.path}: {err}") from None

    @property
    def store(self) -> ox.Store:
        """The pyoxigraph store; once :meth:`close` has released it, asking for it is a :class:`StoreError`."""
        if self._store is None:
            raise StoreError(f"the store at {self.path or 'memory'} is closed")
        return self._store

    def __enter__(self) -> GraphStore:
        return self

    def __exit__(self, *exc_info: object) -> None:
        self.close()

    def close(self) -> None:
        """Release the store's files (RocksDB's lock included) now, not whenever the object is collected:
        an exception's traceback can keep the object alive, and a second handle in the same process on a
        folder still open for writing is not safe. The object is unusable afterwards."""
        self._store = None

    def graphs(self) -> list[str]:
        """IRIs of the named graphs, sorted."""
        return sorted(g.value for g in self.store.named_graphs() if isinstance(g, ox.NamedNode))

    def has_graph(self, graph: str) -> bool:
        """True if the named graph exists and holds at least one triple."""
        return bool(self.store.query(f"ASK {{ GRAPH <{graph}> {{ ?s ?p ?o }} }}"))

    def triples(self, graph: str | None = None) -> int:
        """Number of triples in one named graph, or of quads in the whole store."""
        if graph is None:
            return len(self.store)
        (row,) = solutions(self, f"SELECT (COUNT(*) AS ?n) WHERE {{ GRAPH <{graph}> {{ ?s ?p ?o }} }}")
        return int(row["n"].value)

    def replace_graphs(self, data: Iterable[GraphData]) -> None:
        """Replace each named graph by the given triples, all or nothing.

        Graphs not named here are untouched. On any failure the store is as it was before the call,
        and :class:`StoreError` names the graph and the reason.
        """
        data = list(data)
        existing = set(self.graphs())
        fresh = [d for d in data if d.graph not in existing]
        replaced = [d for d in data if d.graph in existing]
        loaded: list[str] = []
        try:
            for d in fresh:
                loaded.append(d.graph)
                self.store.bulk_load(d.ntriples, ox.RdfFormat.N_TRIPLES, to_graph=ox.NamedNode(d.graph))
            if replaced:
                drops = " ".join(f"DROP SILENT GRAPH <{d.graph}> ;" for d in replaced)
                inserts = " ".join(f"GRAPH <{d.graph}> {{ {d.ntriples.decode()} }}" for d in replaced)
                self.store.update(f"{drops} INSERT DATA {{ {inserts} }}")
        except (OSError, SyntaxError, ValueError) as err:
            for graph in loaded:
                self.store.remove_graph(ox.NamedNode(graph))
            what = ", ".join(d.graph for d in data)
            raise StoreError(f"loading {what} failed, the store is unchanged: {err}") from None
        if self.path is not None:
            self.store.flush()

    def drop_graphs(self, graphs: Iterable[str]) -> None:
        """Remove named graphs (missing ones are ignored), in one transaction."""
        graphs = list(graphs)
        if graphs:
            self.store.update(" ; ".join(f"DROP SILENT GRAPH <{g}>" for g in graphs))

    def query(self, sparql: str, *, graphs: list[str] | None = None,
              functions: Mapping[ox.NamedNode, Function] | None = None,
              substitutions: Mapping[str, ox.NamedNode | ox.Literal] | None = None,
              prefixes: Mapping[str, str] | None = None) -> QueryResult:
        """Run a SPARQL query. Without ``graphs`` the default graph is the union of all graphs;
        with them, it is their union (``GRAPH`` patterns see every named graph either way).

        ``substitutions`` give variables (by name) their values before the query runs, as if the
        text had them in their place (pyoxigraph's SEP-0007 substitution; a SELECT must select
        each of them); ``prefixes`` are prefixes the text may use without declaring them.
        """
        values: dict[ox.Variable, ox.NamedNode | ox.BlankNode | ox.Literal | ox.Triple] = {
            ox.Variable(name): term for name, term in (substitutions or {}).items()}
        # pyoxigraph takes dicts only (a mappingproxy, say, is a TypeError)
        custom = None if functions is None else dict(functions)
        declared = None if prefixes is None else dict(prefixes)
        try:
            if graphs is None:
                return self.store.query(sparql, use_default_graph_as_union=True, custom_functions=custom,
                                        substitutions=values, prefixes=declared)
            return self.store.query(sparql, default_graph=[ox.NamedNode(g) for g in graphs],
                                    custom_functions=custom, substitutions=values, prefixes=declared)
        except SyntaxError as err:
            raise StoreError(f"the query is not valid SPARQL: {err}") from None
        except RuntimeError as err:  # pyoxigraph's answer to a substitution the query cannot take
            raise StoreError(f"the query cannot take these parameters: {err}") from None

    def update(self, sparql: str, *, functions: Mapping[ox.NamedNode, Function] | None = None) -> None:
        """Run a SPARQL update as one transaction."""
        try:
            self.store.update(sparql, custom_functions=None if functions is None else dict(functions))
        except SyntaxError as err:
            raise StoreError(f"the update is not valid SPARQL: {err}") from None

    def dump(self, graph: str, format: ox.RdfFormat = ox.RdfFormat.N_TRIPLES) -> bytes:
        """One named graph serialised (N-Triples by default)."""
        # pyoxigraph's stub: dump returns bytes when given no output (None only after writing to one)
        return self.store.dump(format=format, from_graph=ox.NamedNode(graph))  # type: ignore[return-value]


def solutions(store: Store, sparql: str, *, graphs: list[str] | None = None,
              substitutions: Mapping[str, ox.NamedNode | ox.Literal] | None = None,
              prefixes: Mapping[str, str] | None = None) -> ox.QuerySolutions:
    """The solutions of a SELECT query, run with :meth:`Store.query`'s options; a query of another form
    is a :class:`StoreError` saying which form it is."""
    result = store.query(sparql, graphs=graphs, substitutions=substitutions, prefixes=prefixes)
    if not isinstance(result, ox.QuerySolutions):
        raise StoreError(f"expected a SELECT query, got {_form(result)}: {_abridged(sparql)}")
    return result


def ask(store: Store, sparql: str, *, graphs: list[str] | None = None,
        substitutions: Mapping[str, ox.NamedNode | ox.Literal] | None = None,
        prefixes: Mapping[str, str] | None = None) -> bool:
    """The answer of an ASK query, run with :meth:`Store.query`'s options; a query of another form is a
    :class:`StoreError` saying which form it is."""
    result = store.query(sparql, graphs=graphs, substitutions=substitutions, prefixes=prefixes)
    if not isinstance(result, ox.QueryBoolean):
        raise StoreError(f"expected an ASK query, got {_form(result)}: {_abridged(sparql)}")
    return bool(result)


def _form(result: QueryResult) -> str:
    """The form of query that answers with ``result``, for messages."""
    if isinstance(result, ox.QuerySolutions):
        return "a SELECT query"
    if isinstance(result, ox.QueryBoolean):
        return "an ASK query"
    return "a CONSTRUCT or DESCRIBE query"


def _abridged(sparql: str) -> str:
    """A query's text on one line, cut to what a message can show."""
    text = " ".join(sparql.split())
    return text[:200] + ("…" if len(text) > 200 else "")
