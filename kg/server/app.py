"""The Starlette application of ``activitykg serve``, and :func:`serve`, which runs it with uvicorn.

| path | what |
|---|---|
| ``/`` | start page (HTML) or, for RDF clients, the service description |
| ``/query``, ``/sparql`` | SPARQL 1.1 Protocol queries (GET, POST); without one, the Service Description |
| ``/update`` | SPARQL 1.1 Update, POST, with ``--allow-update`` and the bearer token; its ``WHERE`` reads the union |
| ``/store?graph=IRI`` | SPARQL 1.1 Graph Store Protocol: GET/HEAD; PUT, POST, DELETE as updates are |
| ``/ontology`` | the ontology: pyLODE documentation for browsers, the OWL document as RDF otherwise |
| anything else | the resource ``<base><path>``: its statements, as HTML or RDF by ``Accept`` |

The layout of query, update and store endpoints is Oxigraph's, so ``--store http://host:port/``
reaches an ``activitykg serve`` and an ``oxigraph serve`` alike. Every answer varies by ``Accept``;
every error is one line of text with its status (see :mod:`activitykg.kg.server.errors`); a method a
path does not take is 405 with ``Allow``. Request bodies over ``--max-request-mb`` are refused
before they are read (:mod:`activitykg.kg.server.body_limit`); ``--cors ORIGIN`` lets browser
clients on those origins (YASGUI) call the endpoint.

The service description names the endpoint by ``--public-url`` when the server is reached through
a proxy; otherwise by the request's ``Host`` only when it names this server (its listening address,
the machine's name, or a loopback name on a loopback address), never by whatever a client sends.
"""

from __future__ import annotations

import asyncio
import hmac
import ipaddress
import json
import re
import socket
import tempfile
from collections.abc import AsyncIterator, Awaitable, Callable
from contextlib import asynccontextmanager
from dataclasses import dataclass
from functools import cache
from http import HTTPStatus
from pathlib import Path

import pyoxigraph as ox
import uvicorn
from starlette.applications import Starlette
from starlette.middleware import Middleware
from starlette.middleware.cors import CORSMiddleware
from starlette.requests import Request
from starlette.responses import HTMLResponse, PlainTextResponse, Response
from starlette.routing import Route

from activitykg.errors import ConfigError, one_line
from activitykg.kg.server import pages, tasks
from activitykg.kg.server.body_limit import BodyLimit
from activitykg.kg.server.errors import EndpointError
from activitykg.kg.server.executor import Executor
from activitykg.kg.server.negotiation import FORMAT_IRIS, GRAPHS, HTML, RESULTS, canonical, negotiate
from activitykg.kg.server.protocol import (
    checked_iris,
    media_type_of,
    query_fields,
    read_operation,
    refuse_network_access,
)
from activitykg.kg.store import GraphStore, StoreError
from activitykg.ontology.namespaces import DEFAULT_BASE, RDF, SD
from activitykg.ontology.publish import serialise, write_html

#: The ontology document in each RDF syntax, by the name :func:`activitykg.ontology.publish.serialise` knows it.
_ONTOLOGY_SYNTAXES = {ox.RdfFormat.TURTLE: "ttl", ox.RdfFormat.RDF_XML: "owl", ox.RdfFormat.JSON_LD: "jsonld",
                      ox.RdfFormat.N_TRIPLES: "nt"}

_DESCRIBE = "CONSTRUCT { ?x ?p ?o . ?s ?q ?x } WHERE { { ?x ?p ?o } UNION { ?s ?q ?x } }"
_DESCRIPTION_ROWS = f"""SELECT ?x ?direction ?property ?value ?graph WHERE {{
  {{ GRAPH ?graph {{ ?x ?property ?value }} BIND ("out" AS ?direction) }}
  UNION {{ GRAPH ?graph {{ ?value ?property ?x }} BIND ("in" AS ?direction) }}
}} ORDER BY DESC(?direction) ?property ?value LIMIT {pages.MAX_ROWS}"""


@dataclass(frozen=True)
class ServerSettings:
    """What ``activitykg serve`` was started with."""

    store: Path
    base: str = DEFAULT_BASE
    timeout: float = 30.0
    max_result_mb: int = 100
    workers: int = 2
    allow_update: bool = False
    token: str | None = None
    allow_service: bool = False
    max_request_mb: float = 16.0
    public_url: str | None = None
    cors: tuple[str, ...] = ()

    @property
    def max_bytes(self) -> int:
        """The result-size limit in bytes."""
        return self.max_result_mb * 2**20

    @property
    def max_request_bytes(self) -> int:
        """The request-body limit in bytes."""
        return int(self.max_request_mb * 2**20)


def check_store(settings: ServerSettings) -> None:
    """Fail early, with the path, if the store cannot be served (created when updates are allowed)."""
    if settings.allow_update:
        GraphStore(settings.store).close()  # creates it if missing; closed, as only the writer process writes
        return
    if not settings.store.is_dir():
        raise StoreError(f"no store at {settings.store} (build one with "
                         f"`activitykg build RECORDING --store {settings.store}`, or serve with --allow-update)")
    try:
        GraphStore(settings.store, read_only=True).close()
    except StoreError as err:
        raise StoreError(f"{settings.store} is not an Oxigraph store: {err}") from None


def create_app(settings: ServerSettings) -> Starlette:
    """The application serving one store (its workers start with the application's lifespan)."""
    if settings.allow_update and not settings.token:
        raise EndpointError("updates need a bearer token (ACTIVITYKG_TOKEN)")
    linker = pages.Linker(settings.base)
    state: dict[str, Executor] = {}

    @asynccontextmanager
    async def lifespan(_app: Starlette) -> AsyncIterator[None]:
        state["executor"] = Executor(str(settings.store), workers=settings.workers, timeout=settings.timeout,
                                     writable=settings.allow_update)
        await state["executor"].start()
        try:
            yield
        finally:
            state.pop("executor").stop()

    def executor() -> Executor:
        return state["executor"]

    def authorise(request: Request) -> None:
        if not settings.allow_update or settings.token is None:
            raise EndpointError("this endpoint is read-only (start `activitykg serve --allow-update` with "
                            "ACTIVITYKG_TOKEN set to accept updates)", HTTPStatus.FORBIDDEN)
        scheme, _, token = request.headers.get("authorization", "").partition(" ")
        if scheme.lower() != "bearer" or not token:
            raise EndpointError("updates need the header 'Authorization: Bearer <token>'", HTTPStatus.UNAUTHORIZED)
        if not hmac.compare_digest(token.strip().encode(), settings.token.encode()):
            raise EndpointError("the bearer token is not this server's", HTTPStatus.UNAUTHORIZED)

    async def service_description(request: Request, media_type: str) -> Response:
        graphs = await executor().read(tasks.list_graphs)
        triples = _service_description(public_base(request, settings.public_url) + "query", graphs, settings)
        body = ox.serialize(sorted(triples, key=str), format=GRAPHS[media_type], prefixes={"sd": str(SD)})
        return Response(body, media_type=canonical(media_type, GRAPHS), headers={"Vary": "Accept"})

    async def query(request: Request) -> Response:
        operation = await read_operation(request, "query")
        accept = request.headers.get("accept")
        if operation.text is None:
            if request.method == "POST":
                raise EndpointError("the request has no 'query'", HTTPStatus.BAD_REQUEST)
            media_type = _graph_type(accept)
            if media_type == HTML:
                return HTMLResponse(pages.page("SPARQL query", pages.query_form()))
            return await service_description(request, media_type)
        if not settings.allow_service:
            refuse_network_access(operation.text)
        results_type, graph_type = negotiate(accept, list(RESULTS)), negotiate(accept, list(GRAPHS))
        task = tasks.QueryTask(
            operation.text,
            ox.QueryResultsFormat.JSON.media_type if results_type == HTML else results_type,
            ox.RdfFormat.TURTLE.media_type if graph_type == HTML else graph_type,
            settings.max_bytes, operation.default_graphs, operation.named_graphs)
        answer = await executor().read(tasks.run_query, task)
        if answer.is_graph and graph_type == HTML:
            return HTMLResponse(pages.text_page("SPARQL query", answer.body.decode()), headers={"Vary": "Accept"})
        if not answer.is_graph and results_type == HTML:
            page = pages.results_page(json.loads(answer.body), linker, operation.text)
            return HTMLResponse(page, headers={"Vary": "Accept"})
        offers = GRAPHS if answer.is_graph else RESULTS
        return Response(answer.body, media_type=canonical(answer.media_type, offers), headers={"Vary": "Accept"})

    async def update(request: Request) -> Response:
        authorise(request)
        operation = await read_operation(request, "update")
        if operation.text is None:
            raise EndpointError("the request has no 'update'", HTTPStatus.BAD_REQUEST)
        if not settings.allow_service:
            refuse_network_access(operation.text)
        await executor().write(tasks.apply_update, operation.text, operation.default_graphs, operation.named_graphs)
        return Response(status_code=204)

    async def graph_store(request: Request) -> Response:
        graph = _graph_parameter(request)
        if request.method in ("GET", "HEAD"):
            media_type = _graph_type(request.headers.get("accept"))
            syntax = ox.RdfFormat.TURTLE.media_type if media_type == HTML else media_type
            answer = await executor().read(tasks.dump_graph, graph, syntax, settings.max_bytes)
            if answer is None:
                raise EndpointError(f"no graph <{graph}> in this store", HTTPStatus.NOT_FOUND)
            if media_type == HTML:
                return HTMLResponse(pages.text_page(graph, answer.body.decode()))
            return Response(answer.body, media_type=canonical(media_type, GRAPHS), headers={"Vary": "Accept"})
        authorise(request)
        if request.method == "DELETE":
            if not await executor().write(tasks.delete_graph, graph):
                raise EndpointError(f"no graph <{graph}> in this store", HTTPStatus.NOT_FOUND)
            return Response(status_code=204)
        media_type = media_type_of(request)[0]
        if GRAPHS.get(media_type) is None:
            readable = ", ".join(m for m, f in GRAPHS.items() if f is not None)
            raise EndpointError(f"send the graph as one of {readable} (got {media_type or 'no Content-Type'})",
                                HTTPStatus.UNSUPPORTED_MEDIA_TYPE)
        replace = request.method == "PUT"  # POST merges
        created = await executor().write(tasks.store_graph, graph, await request.body(), media_type, replace)
        return Response(status_code=201 if created else 204)

    async def ontology_document(request: Request) -> Response:
        media_type = _graph_type(request.headers.get("accept"))
        if media_type == HTML:
            return HTMLResponse(await asyncio.to_thread(_ontology_html), headers={"Vary": "Accept"})
        syntax = GRAPHS[media_type]
        assert syntax is not None  # every offer but HTML is an RDF syntax
        body = await asyncio.to_thread(serialise, _ONTOLOGY_SYNTAXES[syntax])
        return Response(body, media_type=canonical(media_type, GRAPHS), headers={"Vary": "Accept"})

    async def start(request: Request) -> Response:
        media_type = negotiate(request.headers.get("accept"), [HTML, *(m for m in GRAPHS if m != HTML)])
        if media_type is None:
            raise _not_acceptable()
        if media_type != HTML:
            return await service_description(request, media_type)
        graphs = await executor().read(tasks.list_graphs)
        return HTMLResponse(pages.start_page(graphs, linker, writable=settings.allow_update),
                            headers={"Vary": "Accept"})

    async def resource(request: Request) -> Response:
        # The raw path keeps the percent-encoding the IRIs were minted with (``right%20hand_1``).
        iri = settings.base + request.scope["raw_path"].decode("latin-1").lstrip("/")
        try:
            ox.NamedNode(iri)
        except ValueError:
            raise EndpointError(f"{iri} is not an IRI", HTTPStatus.NOT_FOUND) from None
        if not await executor().read(tasks.exists, iri):
            raise EndpointError(f"this store says nothing about <{iri}>", HTTPStatus.NOT_FOUND)
        media_type = _graph_type(request.headers.get("accept"))
        if media_type == HTML:
            task = tasks.QueryTask(_DESCRIPTION_ROWS, ox.QueryResultsFormat.JSON.media_type, None, settings.max_bytes,
                                   bindings=(("x", iri),))
            answer = await executor().read(tasks.run_query, task)
            return HTMLResponse(pages.description_page(iri, json.loads(answer.body), linker),
                                headers={"Vary": "Accept"})
        task = tasks.QueryTask(_DESCRIBE, None, media_type, settings.max_bytes, bindings=(("x", iri),))
        answer = await executor().read(tasks.run_query, task)
        return Response(answer.body, media_type=canonical(media_type, GRAPHS), headers={"Vary": "Accept"})

    async def endpoint_error(request: Request, error: Exception) -> Response:
        assert isinstance(error, EndpointError)  # the one exception type this handler is registered for
        headers = {"WWW-Authenticate": 'Bearer realm="activitykg"'} if error.status == 401 else {}
        line = one_line(str(error))  # one line, even when a message quotes a line break from the request
        return PlainTextResponse(f"{line}\n", status_code=error.status, headers={**headers, **error.headers})

    routes = [
        _route("/", start, "GET", "HEAD"),
        _route("/query", query, "GET", "HEAD", "POST"),
        _route("/sparql", query, "GET", "HEAD", "POST"),
        _route("/update", update, "POST"),
        _route("/store", graph_store, "GET", "HEAD", "PUT", "POST", "DELETE"),
        _route("/ontology", ontology_document, "GET", "HEAD"),
        Route("/{path:path}", resource, methods=["GET", "HEAD"]),
    ]
    middleware = [Middleware(BodyLimit, limit=settings.max_request_bytes)]
    if settings.cors:
        # Outermost, so that errors (a 413 included) carry the CORS headers too and browsers show them.
        methods = ["GET", "HEAD", "POST", *(("PUT", "DELETE") if settings.allow_update else ())]
        middleware.insert(0, Middleware(CORSMiddleware, allow_origins=list(settings.cors), allow_methods=methods,
                                        allow_headers=["Accept", "Content-Type", "Authorization"]))
    return Starlette(routes=routes, middleware=middleware, lifespan=lifespan,
                     exception_handlers={EndpointError: endpoint_error})


#: Every method a request may name; the endpoints answer those they do not take with 405 and ``Allow``.
_METHODS = ("GET", "HEAD", "POST", "PUT", "DELETE", "PATCH", "OPTIONS")


def _route(path: str, endpoint: Callable[[Request], Awaitable[Response]], *allowed: str) -> Route:
    """A route taking ``allowed`` methods and answering any other with 405 and ``Allow`` (RFC 9110 §15.5.6)."""
    async def checked(request: Request) -> Response:
        if request.method not in allowed:
            raise EndpointError(f"{path} does not take {request.method} (it takes {', '.join(allowed)})",
                                HTTPStatus.METHOD_NOT_ALLOWED, {"Allow": ", ".join(allowed)})
        return await endpoint(request)

    return Route(path, checked, methods=list(_METHODS))


def _not_acceptable() -> EndpointError:
    offers = ", ".join(GRAPHS)
    return EndpointError(f"this resource is available as {offers}; the request's Accept allows none",
                         HTTPStatus.NOT_ACCEPTABLE)


def _graph_type(accept: str | None) -> str:
    """The negotiated media type of a graph answer (a 406 :class:`EndpointError` if there is none)."""
    media_type = negotiate(accept, list(GRAPHS))
    if media_type is None:
        raise _not_acceptable()
    return media_type


def _graph_parameter(request: Request) -> str:
    """The ``graph`` of a Graph Store Protocol request (named graphs only: see the message)."""
    fields = query_fields(request)
    if any(name == "default" for name, _ in fields):
        raise EndpointError("this store keeps its data in named graphs, one per recording; the default graph of its "
                            "SPARQL endpoint is their union (read it with a query); name a graph with ?graph=IRI",
                            HTTPStatus.BAD_REQUEST)
    graphs = checked_iris(fields, "graph")
    if len(graphs) != 1:
        raise EndpointError("name exactly one graph with ?graph=IRI", HTTPStatus.BAD_REQUEST)
    return graphs[0]


# A URI authority as a Host header carries it: a name or IPv4 address, or an IPv6 address in brackets; a port.
_AUTHORITY = re.compile(r"(?P<host>[A-Za-z0-9](?:[A-Za-z0-9.-]{0,252})|\[[0-9A-Fa-f:.]+\])(?::(?P<port>\d{1,5}))?")


def public_base(request: Request, public_url: str | None) -> str:
    """The URL clients reach this server at (ending in ``/``): ``--public-url`` when given; else the
    request's ``Host`` if it names this server; else the address the request arrived on."""
    if public_url:
        return public_url
    local_host, local_port = request.scope.get("server") or ("127.0.0.1", 80)
    scheme = request.url.scheme
    arrived = _authority(local_host, local_port)
    match = _AUTHORITY.fullmatch(request.headers.get("host", ""))
    if match is None:
        return f"{scheme}://{arrived}/"
    host = match["host"].strip("[]").lower().rstrip(".")
    port = int(match["port"]) if match["port"] else {"http": 80, "https": 443}.get(scheme, 0)
    if port != local_port or host not in _names_of(local_host):
        return f"{scheme}://{arrived}/"
    return f"{scheme}://{match.group()}/"


def _authority(host: str, port: int) -> str:
    return f"[{host}]:{port}" if ":" in host else f"{host}:{port}"


def _names_of(address: str) -> set[str]:
    """The host names a request arriving on ``address`` may call this server by."""
    names = {address.lower(), socket.gethostname().lower()}
    try:
        loopback = ipaddress.ip_address(address).is_loopback
    except ValueError:
        loopback = False
    if loopback:
        names |= {"localhost", "127.0.0.1", "::1"}
    return names


def _service_description(endpoint: str, graphs: list[tuple[str, str | None]],
                         settings: ServerSettings) -> list[ox.Triple]:
    """The SPARQL 1.1 Service Description of this endpoint: languages, result formats, features, dataset."""
    def node(iri: str) -> ox.NamedNode:
        return ox.NamedNode(str(iri))

    service, dataset, default = ox.BlankNode(), ox.BlankNode(), ox.BlankNode()
    a = node(RDF.type)
    triples = [ox.Triple(service, a, node(SD.Service)), ox.Triple(service, node(SD.endpoint), node(endpoint)),
               ox.Triple(service, node(SD.supportedLanguage), node(SD.SPARQL11Query)),
               ox.Triple(service, node(SD.feature), node(SD.UnionDefaultGraph)),
               ox.Triple(service, node(SD.defaultDataset), dataset), ox.Triple(dataset, a, node(SD.Dataset)),
               ox.Triple(dataset, node(SD.defaultGraph), default), ox.Triple(default, a, node(SD.Graph))]
    if settings.allow_update:
        triples.append(ox.Triple(service, node(SD.supportedLanguage), node(SD.SPARQL11Update)))
    if settings.allow_service:
        triples.append(ox.Triple(service, node(SD.feature), node(SD.BasicFederatedQuery)))
    formats = {FORMAT_IRIS[f] for f in (*RESULTS.values(), *GRAPHS.values()) if f is not None}
    triples += [ox.Triple(service, node(SD.resultFormat), node(iri)) for iri in sorted(formats)]
    for graph, _label in graphs:
        named = ox.BlankNode()
        triples += [ox.Triple(dataset, node(SD.namedGraph), named), ox.Triple(named, a, node(SD.NamedGraph)),
                    ox.Triple(named, node(SD.name), node(graph))]
    return triples


@cache
def _ontology_html() -> str:
    """pyLODE's documentation of the ontology (made once, on the first request: it takes a few seconds)."""
    with tempfile.TemporaryDirectory(prefix="activitykg-docs-") as folder:
        return write_html(Path(folder)).read_text(encoding="utf-8")


def listen(host: str, port: int) -> socket.socket:
    """A socket bound to ``host:port`` (bound here rather than by uvicorn, so that a port in use is one
    clear :class:`ConfigError`, not a log line)."""
    listener = socket.socket(socket.AF_INET6 if ":" in host else socket.AF_INET)
    listener.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    try:
        listener.bind((host, port))
    except OSError as err:
        listener.close()
        raise ConfigError(f"--host {host} --port {port}: cannot listen there ({err.strerror})") from None
    return listener


def serve(settings: ServerSettings, listener: socket.socket) -> None:
    """Run the server on a bound socket until interrupted (call :func:`check_store` first)."""
    config = uvicorn.Config(create_app(settings), log_level="warning", lifespan="on", server_header=False)
    uvicorn.Server(config).run(sockets=[listener])
