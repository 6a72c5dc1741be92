"""A SPARQL 1.1 endpoint as the knowledge-graph store: the :class:`activitykg.kg.store.Store` API over HTTP.

:class:`RemoteStore` lets ``activitykg build --store URL`` publish into an existing triple store
(``oxigraph serve``, ``activitykg serve --allow-update``, Fuseki, GraphDB) with the meaning the
embedded :class:`activitykg.kg.store.GraphStore` has:

- writes go through the SPARQL 1.1 Update endpoint as **one request** per call:
  :meth:`RemoteStore.replace_graphs` sends ``DROP SILENT GRAPH …; INSERT DATA { GRAPH … }`` for all
  its graphs together, and SPARQL 1.1 Update asks a service to apply a request atomically, so the
  replacement is all or nothing. (A Graph Store Protocol ``PUT`` per graph is atomic per graph
  only, and was no faster on ``oxigraph serve``: ``docs/benchmarks/knowledge-graph.md``.)
- reads of whole graphs (:meth:`RemoteStore.dump`) use the Graph Store Protocol ``GET``;
- :meth:`RemoteStore.query` sees the union of the named graphs as its default graph, as the
  embedded store does: it names them with ``default-graph-uri`` (and every graph with
  ``named-graph-uri``), which every SPARQL 1.1 Protocol service understands.

Which URLs serve query, update and the graph store follows from the one URL given
(:meth:`RemoteStore.from_url`). A bearer token, when given, is sent with every request.
Custom SPARQL functions exist only in the embedded store.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from typing import Any
from urllib.parse import urlsplit

import httpx
import pyoxigraph as ox

from activitykg.kg.locations import is_endpoint
from activitykg.kg.store import Function, GraphData, QueryResult, StoreError

#: What a query asks for: SPARQL JSON results for SELECT/ASK, N-Triples for CONSTRUCT/DESCRIBE.
_QUERY_ACCEPT = f"{ox.QueryResultsFormat.JSON.media_type}, {ox.RdfFormat.N_TRIPLES.media_type};q=0.9"
#: The last path segment that names a query endpoint whose siblings are ``update`` and ``store``.
_QUERY_SEGMENTS = ("query", "sparql")


class RemoteStore:
    """A triple store reached through the SPARQL 1.1 Protocol, Update and Graph Store Protocol."""

    def __init__(self, query_url: str, update_url: str, graph_store_url: str, *, token: str | None = None,
                 timeout: float = 600.0) -> None:
        """Use the three endpoints; ``timeout`` bounds each request in seconds (large loads take a while)."""
        self.query_url, self.update_url, self.graph_store_url = query_url, update_url, graph_store_url
        headers = {"Authorization": f"Bearer {token}"} if token else {}
        self.client = httpx.Client(headers=headers, timeout=httpx.Timeout(timeout, connect=10.0))

    @classmethod
    def from_url(cls, url: str, *, token: str | None = None) -> RemoteStore:
        """The endpoints a URL stands for.

        ``http://host:7878/`` (ending in ``/``): a server root with Oxigraph's layout, which
        ``activitykg serve`` shares: ``query``, ``update`` and ``store`` below it.
        ``http://host/ds/query`` or ``…/sparql``: that query endpoint, with ``update`` and ``store``
        beside it. Any other URL serves all three itself (a Fuseki dataset URL such as ``…/ds``).
        """
        parts = urlsplit(url)
        if parts.scheme not in ("http", "https") or not parts.netloc:
            raise StoreError(f"--store {url!r}: a SPARQL endpoint is an http(s) URL, e.g. http://127.0.0.1:7878/")
        if parts.query or parts.fragment:
            raise StoreError(f"--store {url!r}: give the endpoint without a query string or fragment")
        if url.endswith("/"):
            return cls(f"{url}query", f"{url}update", f"{url}store", token=token)
        folder, _, last = url.rpartition("/")
        if last in _QUERY_SEGMENTS:
            return cls(url, f"{folder}/update", f"{folder}/store", token=token)
        return cls(url, url, url, token=token)

    def __repr__(self) -> str:
        return f"RemoteStore({self.query_url!r})"

    def __enter__(self) -> RemoteStore:
        return self

    def __exit__(self, *exc_info: object) -> None:
        self.close()

    def close(self) -> None:
        """Close the HTTP connections."""
        self.client.close()

    # -- HTTP ----------------------------------------------------------------------------------------

    def _send(self, method: str, url: str, what: str, *, data: Mapping[str, Any] | None = None,
              content: bytes | None = None, params: Mapping[str, str] | None = None,
              headers: Mapping[str, str] | None = None) -> httpx.Response:
        """One request, with a form (``data``) or a body (``content``); connection failures and error statuses
        become a :class:`StoreError` saying ``what``."""
        try:
            response = self.client.request(method, url, data=data, content=content, params=params, headers=headers)
        except httpx.HTTPError as err:
            raise StoreError(f"{what}: cannot reach the SPARQL endpoint {url}: {err}") from None
        if response.status_code in (401, 403):
            raise StoreError(f"{what}: {url} refused the request ({response.status_code}: {_message(response)}); "
                             "give the endpoint's bearer token in ACTIVITYKG_TOKEN") from None
        if response.status_code >= 400 and not (method == "GET" and response.status_code == 404):
            raise StoreError(f"{what}: {url} answered {response.status_code}: {_message(response)}")
        return response

    def _select(self, sparql: str) -> list[ox.QuerySolution]:
        """Solutions of a SELECT over the endpoint's own dataset (for the store's bookkeeping)."""
        response = self._send("POST", self.query_url, "query", data={"query": sparql},
                              headers={"Accept": ox.QueryResultsFormat.JSON.media_type})
        results = ox.parse_query_results(response.content, format=ox.QueryResultsFormat.JSON)
        if not isinstance(results, ox.QuerySolutions):
            raise StoreError(f"query: {self.query_url} answered a SELECT query with a boolean")
        return list(results)

    # -- the Store API -------------------------------------------------------------------------------

    def graphs(self) -> list[str]:
        """IRIs of the named graphs, sorted."""
        rows = self._select("SELECT DISTINCT ?g WHERE { GRAPH ?g { } }")
        return sorted(row["g"].value for row in rows if isinstance(row["g"], ox.NamedNode))

    def has_graph(self, graph: str) -> bool:
        """True if the named graph exists and holds at least one triple."""
        response = self._send("POST", self.query_url, "query",
                              data={"query": f"ASK {{ GRAPH <{graph}> {{ ?s ?p ?o }} }}"},
                              headers={"Accept": ox.QueryResultsFormat.JSON.media_type})
        return bool(ox.parse_query_results(response.content, format=ox.QueryResultsFormat.JSON))

    def triples(self, graph: str | None = None) -> int:
        """Number of triples in one named graph, or in all the named graphs together (where activitykg keeps
        its data). The endpoint's default graph is not counted: on a server whose default graph is the
        union of its named graphs (``activitykg serve``, Fuseki's ``unionDefaultGraph``) it holds the same
        triples again."""
        pattern = f"GRAPH <{graph}> {{ ?s ?p ?o }}" if graph else "GRAPH ?g { ?s ?p ?o }"
        (row,) = self._select(f"SELECT (COUNT(*) AS ?n) WHERE {{ {pattern} }}")
        return int(row["n"].value)

    def replace_graphs(self, data: Iterable[GraphData]) -> None:
        """Replace each named graph by the given triples, all or nothing, in one SPARQL update request."""
        data = list(data)
        if not data:
            return
        drops = b"".join(f"DROP SILENT GRAPH <{d.graph}> ;\n".encode() for d in data)
        inserts = b"".join(b"GRAPH <" + d.graph.encode() + b"> {\n" + d.ntriples + b"}\n" for d in data)
        what = f"loading {', '.join(d.graph for d in data)} (the store is unchanged)"
        self._send("POST", self.update_url, what, content=drops + b"INSERT DATA {\n" + inserts + b"}",
                   headers={"Content-Type": "application/sparql-update"})

    def drop_graphs(self, graphs: Iterable[str]) -> None:
        """Remove named graphs (missing ones are ignored), in one update request."""
        graphs = list(graphs)
        if graphs:
            self.update(" ; ".join(f"DROP SILENT GRAPH <{g}>" for g in graphs))

    def query(self, sparql: str, *, graphs: list[str] | None = None,
              functions: Mapping[ox.NamedNode, Function] | None = None,
              substitutions: Mapping[str, ox.NamedNode | ox.Literal] | None = None,
              prefixes: Mapping[str, str] | None = None) -> QueryResult:
        """Run a SPARQL query. Without ``graphs`` the default graph is the union of all named graphs;
        with them, it is their union (``GRAPH`` patterns see every named graph either way).
        ``prefixes`` are declared before the text (a declaration in the text wins); the SPARQL
        protocol has no substitutions."""
        if functions:
            raise StoreError("custom SPARQL functions run only in the embedded store, not through a SPARQL endpoint")
        if substitutions:
            raise StoreError("query parameters are substituted only in the embedded store, not through a SPARQL "
                             "endpoint: write the values into the query")
        sparql = "".join(f"PREFIX {name}: <{iri}>\n" for name, iri in (prefixes or {}).items()) + sparql
        every = self.graphs()
        form = {"query": sparql, "default-graph-uri": every if graphs is None else graphs, "named-graph-uri": every}
        response = self._send("POST", self.query_url, "query", data=form, headers={"Accept": _QUERY_ACCEPT})
        media_type = response.headers.get("content-type", "").split(";")[0].strip()
        results_format = ox.QueryResultsFormat.from_media_type(media_type)
        if results_format is not None:
            return ox.parse_query_results(response.content, format=results_format)
        rdf_format = ox.RdfFormat.from_media_type(media_type)
        if rdf_format is None:
            raise StoreError(f"query: {self.query_url} answered in {media_type or 'no media type'}, "
                             "neither SPARQL results nor RDF")
        return [quad.triple for quad in ox.parse(response.content, format=rdf_format)]

    def update(self, sparql: str, *, functions: Mapping[ox.NamedNode, Function] | None = None) -> None:
        """Run a SPARQL update (one request, which the service applies atomically)."""
        if functions:
            raise StoreError("custom SPARQL functions run only in the embedded store, not through a SPARQL endpoint")
        self._send("POST", self.update_url, "update", content=sparql.encode(),
                   headers={"Content-Type": "application/sparql-update"})

    def dump(self, graph: str, format: ox.RdfFormat = ox.RdfFormat.N_TRIPLES) -> bytes:
        """One named graph serialised (N-Triples by default), fetched with a Graph Store Protocol GET."""
        response = self._send("GET", self.graph_store_url, f"reading graph {graph}", params={"graph": graph},
                              headers={"Accept": format.media_type})
        return b"" if response.status_code == 404 else response.content


def _message(response: httpx.Response) -> str:
    """The first lines of an error response, enough to act on."""
    text = " ".join(response.text.split())
    return text[:500] + ("…" if len(text) > 500 else "") if text else response.reason_phrase


__all__ = ["RemoteStore", "is_endpoint"]
