"""`activitykg serve` against what a careless or hostile client sends (issue 17, items 1–5), through real
server processes on 127.0.0.1: request-body limits, 400 for malformed parameters and bodies, the
timeout's precision and the worker kept for short queries, 405 with ``Allow``, the ontology's one path,
W3C format IRIs and a service description that names this server, CORS for browser clients, and the
union default graph of updates."""

from __future__ import annotations

import socket
import sys
import threading
import time

import httpx
import pytest
from rdflib import Graph, URIRef

from activitykg.kg.pipeline import install_ontology
from activitykg.kg.store import GraphStore
from activitykg.ontology.namespaces import AKG, FORMAT, RDF, SD
from tests.support import example_graphs, free_port

TOKEN = "a-test-token-that-is-long-enough"
TIMEOUT = 5.0
#: How far past --timeout a 503 may come in these tests. The promise is 0.5 s (measured in
#: benchmarks/bench_serve.py); the test machines are shared 2-core VMs where a process can stall for
#: a few hundred milliseconds, so the bound here is twice that.
SLACK = 1.0
EXPENSIVE = "SELECT (COUNT(*) AS ?n) WHERE { ?a ?b ?c . ?d ?e ?f . ?g ?h ?i }"
SHORT = "ASK { ?s ?p ?o }"
YASGUI = "https://yasgui.triply.cc"
PUBLIC = "https://kg.example.org/activities/"


@pytest.fixture(scope="module")
def store_path(tmp_path_factory):
    path = tmp_path_factory.mktemp("hardened") / "store"
    store = GraphStore(path)
    store.replace_graphs(example_graphs())
    install_ontology(store)
    store.close()
    return path


@pytest.fixture(scope="module")
def server(start_server, store_path) -> str:
    """Writable, a 1 MB request limit, a short timeout, two workers, CORS for YASGUI."""
    port = free_port()
    url = f"http://127.0.0.1:{port}"
    start_server([sys.executable, "-m", "activitykg", "serve", "--store", str(store_path), "--port", str(port),
                  "--allow-update", "--timeout", str(TIMEOUT), "--workers", "2", "--max-request-mb", "1",
                  "--cors", YASGUI], url, "/query", env={"ACTIVITYKG_TOKEN": TOKEN})
    return url


@pytest.fixture(scope="module")
def public_server(start_server, store_path) -> str:
    """Read-only, with the defaults but a public URL."""
    port = free_port()
    url = f"http://127.0.0.1:{port}"
    start_server([sys.executable, "-m", "activitykg", "serve", "--store", str(store_path), "--port", str(port),
                  "--public-url", PUBLIC.rstrip("/")], url, "/query")
    return url


def authorised() -> dict[str, str]:
    return {"Authorization": f"Bearer {TOKEN}"}


def raw(server: str, request: bytes, body_chunks: list[bytes] = ()) -> tuple[str, float]:
    """Send a raw HTTP request (and chunks after it, as long as the server reads) and return its answer's
    text and the seconds it took."""
    host, port = server.removeprefix("http://").split(":")
    with socket.create_connection((host, int(port)), timeout=30) as connection:
        started = time.monotonic()
        connection.sendall(request)
        try:
            for chunk in body_chunks:
                connection.sendall(chunk)
        except OSError:
            pass  # the server answered and closed the connection without reading on: what is tested
        answer = b""
        while b"\r\n\r\n" not in answer or len(answer.partition(b"\r\n\r\n")[2]) < _length(answer):
            received = connection.recv(65536)
            if not received:
                break
            answer += received
        return answer.decode("latin-1"), time.monotonic() - started


def _length(answer: bytes) -> int:
    head = answer.partition(b"\r\n\r\n")[0].lower()
    for line in head.split(b"\r\n"):
        if line.startswith(b"content-length:"):
            return int(line.split(b":")[1])
    return 0


# -- 1. the request-body limit --------------------------------------------------------------------

def test_a_body_over_the_limit_is_refused_before_it_is_sent(server):
    head = (b"POST /query HTTP/1.1\r\nHost: x\r\nContent-Type: application/sparql-query\r\n"
            b"Content-Length: 314572800\r\n\r\n")
    answer, seconds = raw(server, head)  # the 300 MB are never sent: a server that waits for them never answers
    assert answer.startswith("HTTP/1.1 413") and "limit of 1 MB (--max-request-mb)" in answer
    assert "300.0 MB" in answer and seconds < 5


def test_a_chunked_body_is_cut_off_at_the_limit(server):
    head = (b"POST /update HTTP/1.1\r\nHost: x\r\nContent-Type: application/sparql-update\r\n"
            b"Authorization: Bearer " + TOKEN.encode() + b"\r\nTransfer-Encoding: chunked\r\n\r\n")
    chunk = b"#" * 65536
    answer, _ = raw(server, head, [b"%x\r\n%s\r\n" % (len(chunk), chunk)] * 64)  # 4 MB of comment
    assert answer.startswith("HTTP/1.1 413") and "--max-request-mb" in answer


def test_bodies_under_the_limit_are_read(server):
    padded = "#" * 900_000 + "\nASK { ?s ?p ?o }"
    response = httpx.post(f"{server}/query", content=padded, headers={"Content-Type": "application/sparql-query"})
    assert response.status_code == 200 and response.json()["boolean"] is True


# -- 2. 400, not 500, for malformed parameters and bodies -----------------------------------------

@pytest.mark.parametrize("name", ["default-graph-uri", "named-graph-uri"])
def test_a_dataset_graph_that_is_no_iri_is_a_400_naming_it(server, name):
    response = httpx.get(f"{server}/query", params={"query": SHORT, name: "not an iri"})
    assert response.status_code == 400 and response.text.startswith(f"{name}='not an iri' is not an IRI")
    form = httpx.post(f"{server}/query", data={"query": SHORT, name: "not an iri"})
    assert form.status_code == 400 and name in form.text


def test_using_graph_uri_that_is_no_iri_is_a_400(server):
    response = httpx.post(f"{server}/update", data={"update": "CLEAR SILENT GRAPH <urn:x>", "using-graph-uri": "a b"},
                          headers=authorised())
    assert response.status_code == 400 and "using-graph-uri='a b' is not an IRI" in response.text


def test_a_body_that_is_not_utf8_is_a_400(server):
    body = 'ASK { ?s ?p "\xff" }'.encode("latin-1")
    response = httpx.post(f"{server}/query", content=body, headers={"Content-Type": "application/sparql-query"})
    assert response.status_code == 400 and "not UTF-8" in response.text and "0xff" in response.text


def test_a_declared_charset_is_honoured(server):
    body = 'ASK { ?s ?p "\xff" }'.encode("latin-1")
    response = httpx.post(f"{server}/query", content=body,
                          headers={"Content-Type": "application/sparql-query; charset=iso-8859-1"})
    assert response.status_code == 200 and response.json()["boolean"] is False
    unknown = httpx.post(f"{server}/query", content=b"ASK {}",
                         headers={"Content-Type": "application/sparql-query; charset=klingon"})
    assert unknown.status_code == 415 and "charset=klingon" in unknown.text


def test_percent_encoding_that_is_not_utf8_is_a_400_not_replaced(server):
    answer, _ = raw(server, b"GET /query?query=ASK%7B%3Fs%20%3Fp%20%22%FF%22%7D HTTP/1.1\r\nHost: x\r\n\r\n")
    assert answer.startswith("HTTP/1.1 400") and "not utf-8 once percent-decoded" in answer
    form = httpx.post(f"{server}/query", content=b"query=ASK%7B%22%FF%22%7D",
                      headers={"Content-Type": "application/x-www-form-urlencoded"})
    assert form.status_code == 400 and "form body" in form.text


def test_errors_are_one_line(server):
    response = httpx.post(f"{server}/update", data={"update": "INSERT { GRAPH <urn:x> { ?s ?p ?o } } WHERE {"},
                          headers=authorised())
    assert response.status_code == 400 and response.text.count("\n") == 1


# -- 3. the timeout, and the worker kept for short queries ----------------------------------------

def timed(send) -> tuple[httpx.Response, float]:
    started = time.monotonic()
    response = send()
    return response, time.monotonic() - started


def test_short_queries_are_answered_while_every_worker_runs_a_runaway(server):
    """First of the runaway tests: a stopped worker's replacement takes a few seconds to start on a loaded
    machine, and the test needs both workers up when it begins."""
    outcomes: list[tuple[int, float, str]] = []

    def runaway() -> None:
        response, seconds = timed(lambda: httpx.post(f"{server}/query", data={"query": EXPENSIVE}, timeout=60))
        outcomes.append((response.status_code, seconds, response.text))

    threads = [threading.Thread(target=runaway) for _ in range(2)]  # as many as the server's workers
    for thread in threads:
        thread.start()
        time.sleep(0.2)
    answered = []
    while any(thread.is_alive() for thread in threads):
        response, seconds = timed(lambda: httpx.get(f"{server}/query", params={"query": SHORT}, timeout=30))
        if response.status_code == 200:
            answered.append(seconds)
    for thread in threads:
        thread.join()
    statuses = sorted(status for status, _, _ in outcomes)
    assert statuses == [503, 503]
    busy = [text for _, _, text in outcomes if "busy" in text]
    assert len(busy) == 1 and "kept for short queries" in busy[0]  # the second runaway did not keep the last worker
    assert answered, "no short query was answered while the runaway queries ran"


def on_a_long_query_worker(send) -> tuple[httpx.Response, float]:
    """``send`` a runaway query once the workers ended by an earlier test are back (until then it runs on the
    worker kept for short queries, which stops it after a second as "busy")."""
    for _ in range(10):
        response, seconds = timed(send)
        if "kept for short queries" not in response.text:
            return response, seconds
        time.sleep(1.0)
    return response, seconds


def test_a_runaway_query_is_stopped_at_the_timeout(server):
    response, seconds = on_a_long_query_worker(lambda: httpx.post(f"{server}/query", data={"query": EXPENSIVE},
                                                                  timeout=60))
    assert response.status_code == 503 and "--timeout" in response.text
    assert TIMEOUT <= seconds < TIMEOUT + SLACK


def test_a_runaway_update_is_stopped_at_the_timeout_and_changes_nothing(server):
    update = ("INSERT { GRAPH <urn:runaway> { ?a <urn:n> ?n } } WHERE { SELECT ?a (COUNT(*) AS ?n) "
              "WHERE { ?a ?b ?c . ?d ?e ?f . ?g ?h ?i } GROUP BY ?a }")
    response, seconds = timed(lambda: httpx.post(f"{server}/update", data={"update": update}, headers=authorised(),
                                                 timeout=60))
    assert response.status_code == 503 and TIMEOUT <= seconds < TIMEOUT + SLACK
    ask = httpx.get(f"{server}/query", params={"query": "ASK { GRAPH <urn:runaway> { ?s ?p ?o } }"}, timeout=30)
    assert ask.json()["boolean"] is False


# -- 4. HTTP semantics and standards --------------------------------------------------------------

@pytest.mark.parametrize(("method", "path", "allowed"), [
    ("GET", "/update", "POST"), ("PUT", "/update", "POST"), ("DELETE", "/query", "GET, HEAD, POST"),
    ("PATCH", "/store", "GET, HEAD, PUT, POST, DELETE"), ("POST", "/ontology", "GET, HEAD"),
])
def test_a_method_a_path_does_not_take_is_405_with_allow(server, method, path, allowed):
    response = httpx.request(method, f"{server}{path}")
    assert response.status_code == 405 and response.headers["allow"] == allowed
    assert response.text.count("\n") == 1


def test_only_ontology_itself_serves_the_ontology(server):
    document = httpx.get(f"{server}/ontology", headers={"Accept": "text/turtle"})
    assert document.status_code == 200 and "owl:Ontology" in document.text
    for path in ("/ontology/", "/ontology/anything", "/ontology/../ontology/x"):
        assert httpx.get(f"{server}{path}", headers={"Accept": "text/turtle"}).status_code == 404, path


def description(server: str, headers: dict[str, str] | None = None) -> Graph:
    response = httpx.get(f"{server}/query", headers={"Accept": "text/turtle", **(headers or {})})
    assert response.status_code == 200
    return Graph().parse(data=response.text, format="turtle")


def endpoint(graph: Graph) -> URIRef:
    (named,) = graph.objects(None, SD.endpoint)
    return named


def test_the_service_description_names_formats_by_their_w3c_iris(server):
    formats = set(description(server).objects(None, SD.resultFormat))
    assert URIRef(FORMAT["JSON-LD"]) in formats
    assert formats == {URIRef(FORMAT[name]) for name in ("JSON-LD", "N-Triples", "Turtle", "RDF_XML",
                                                         "SPARQL_Results_JSON", "SPARQL_Results_XML",
                                                         "SPARQL_Results_CSV", "SPARQL_Results_TSV")}


def test_the_service_description_does_not_echo_a_foreign_host(server):
    port = server.rsplit(":", 1)[1]
    for host in ("evil.example", f"evil.example:{port}", "127.0.0.1:1", "x/y?z", "[::1"):
        assert endpoint(description(server, {"Host": host})) == URIRef(f"{server}/query"), host
    named = endpoint(description(server, {"Host": f"localhost:{port}"}))
    assert named == URIRef(f"http://localhost:{port}/query")  # a name of this server is kept


def test_the_service_description_names_the_public_url(public_server):
    assert endpoint(description(public_server, {"Host": "anything.example"})) == URIRef(f"{PUBLIC}query")


def test_cors_lets_the_configured_origin_query(server):
    preflight = httpx.options(f"{server}/query", headers={
        "Origin": YASGUI, "Access-Control-Request-Method": "POST",
        "Access-Control-Request-Headers": "content-type, accept"})
    assert preflight.status_code == 200 and preflight.headers["access-control-allow-origin"] == YASGUI
    assert "POST" in preflight.headers["access-control-allow-methods"]
    answer = httpx.post(f"{server}/query", data={"query": SHORT}, headers={"Origin": YASGUI})
    assert answer.status_code == 200 and answer.headers["access-control-allow-origin"] == YASGUI
    error = httpx.get(f"{server}/query", params={"query": "ASK {"}, headers={"Origin": YASGUI})
    assert error.status_code == 400 and error.headers["access-control-allow-origin"] == YASGUI
    other = httpx.post(f"{server}/query", data={"query": SHORT}, headers={"Origin": "https://evil.example"})
    assert "access-control-allow-origin" not in other.headers


def test_cors_is_off_by_default(public_server):
    answer = httpx.post(f"{public_server}/query", data={"query": SHORT}, headers={"Origin": YASGUI})
    assert answer.status_code == 200 and "access-control-allow-origin" not in answer.headers
    preflight = httpx.options(f"{public_server}/query", headers={"Origin": YASGUI,
                                                                 "Access-Control-Request-Method": "POST"})
    assert "access-control-allow-origin" not in preflight.headers


# -- 5. the default graph of updates is the union, as for queries ---------------------------------

def test_an_update_reads_the_union_of_the_graphs(server):
    copied = f"INSERT {{ GRAPH <urn:found> {{ ?r a <urn:Found> }} }} WHERE {{ ?r a <{AKG.Recording}> }}"
    assert httpx.post(f"{server}/update", data={"update": copied}, headers=authorised()).status_code == 204
    query = "SELECT ?r WHERE { GRAPH <urn:found> { ?r a <urn:Found> } }"
    found = {b["r"]["value"] for b in httpx.get(f"{server}/query", params={"query": query}).json()["results"]
             ["bindings"]}
    recordings = f"SELECT ?r WHERE {{ ?r a <{AKG.Recording}> }}"
    expected = {b["r"]["value"] for b in httpx.get(f"{server}/query", params={"query": recordings}).json()
                ["results"]["bindings"]}
    assert found == expected and len(found) == len(example_graphs())
    one = example_graphs()[0].graph
    only = httpx.post(f"{server}/update", headers=authorised(), data={
        "update": f"INSERT {{ GRAPH <urn:one> {{ ?r a <urn:Found> }} }} WHERE {{ ?r a <{RDF.type}> }} ; "
                  f"INSERT {{ GRAPH <urn:one> {{ ?r a <urn:Found> }} }} WHERE {{ ?r a <{AKG.Recording}> }}",
        "using-graph-uri": one})
    assert only.status_code == 204
    query = "SELECT ?r WHERE { GRAPH <urn:one> { ?r a <urn:Found> } }"
    assert [b["r"]["value"] for b in httpx.get(f"{server}/query", params={"query": query}).json()["results"]
            ["bindings"]] == [one]
    httpx.post(f"{server}/update", data={"update": "DROP GRAPH <urn:found> ; DROP GRAPH <urn:one>"},
               headers=authorised())
