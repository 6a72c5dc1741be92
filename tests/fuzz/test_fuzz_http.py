"""Fuzzing ``activitykg serve`` with HTTP requests a careless or hostile client sends: any method on any
path, dataset parameters that are no IRIs, queries with broken syntax, percent-encoding and bodies that
are not UTF-8, odd ``Accept`` and ``Content-Type`` headers, bodies over the limit.

The property, for every request: no 5xx but a 503 for a query stopped at the timeout; every error is
one line of text; and a well-formed query, however it is sent, is answered exactly as the store
answers it directly.
"""

from __future__ import annotations

import sys
from urllib.parse import quote, quote_from_bytes

import httpx
import pyoxigraph as ox
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

from activitykg.kg.named_queries import library
from activitykg.kg.pipeline import install_ontology
from activitykg.kg.store import GraphStore
from tests.fuzz import reference
from tests.fuzz.mutations import FUZZ, HOSTILE_TOKENS, mutated_bytes, mutated_lines
from tests.support import example_graphs, free_port

CUP = "/recording/pass-the-cup-full-over/entity/cup"
PATHS = ["/", "/query", "/sparql", "/update", "/store", "/ontology", "/ontology/", "/ontology/x", CUP, f"{CUP}%ff",
         "/%00", "/..%2f..%2fetc%2fpasswd", "/query/", "//query", "/recording/", "/%F0%9F%98%80"]
METHODS = ["GET", "GET", "POST", "POST", "HEAD", "PUT", "DELETE", "OPTIONS", "PATCH"]
NAMES = ["query", "query", "update", "default-graph-uri", "named-graph-uri", "graph", "default", "using-graph-uri"]
ACCEPTS = [None, "*/*", "application/sparql-results+json", "text/csv", "text/turtle", "application/ld+json",
           "text/html", "application/xml", "text/*;q=0", "image/png", "garbage", "", "*/*;q=x", ",,,;"]
CONTENT_TYPES = [None, "application/x-www-form-urlencoded", "application/sparql-query",
                 "application/sparql-query; charset=iso-8859-1", "application/sparql-query; charset=utf-16",
                 "application/sparql-query; charset=klingon", "application/sparql-update", "text/turtle",
                 "application/n-triples", "multipart/form-data", "", ";;;"]
QUERIES = [q.text for q in library().values() if not q.params] + ["ASK { ?s ?p ?o }",
                                                                   "SELECT (COUNT(*) AS ?n) WHERE { ?s ?p ?o }"]
LIMIT_MB = 0.05


@pytest.fixture(scope="module")
def store_path(tmp_path_factory):
    path = tmp_path_factory.mktemp("fuzz-http") / "store"
    with GraphStore(path) as store:
        store.replace_graphs(example_graphs())
        install_ontology(store)
    return path


@pytest.fixture(scope="module")
def server(start_server, store_path) -> str:
    port = free_port()
    url = f"http://127.0.0.1:{port}"
    start_server([sys.executable, "-m", "activitykg", "serve", "--store", str(store_path), "--port", str(port),
                  "--workers", "2", "--timeout", "5", "--max-request-mb", str(LIMIT_MB)], url, "/query")
    return url


@pytest.fixture(scope="module")
def client():
    with httpx.Client(timeout=60) as session:
        yield session


def _value() -> st.SearchStrategy[bytes]:
    """A parameter value as bytes: a broken query, a hostile token, an IRI, or any bytes at all."""
    return st.one_of(st.sampled_from(QUERIES).flatmap(mutated_lines).map(lambda t: t.encode("utf-8", "surrogatepass")),
                     st.sampled_from([*HOSTILE_TOKENS, "not an iri", "urn:x", "http://[::1", "https://w3id.org/"])
                     .map(str.encode), st.binary(max_size=12))


@st.composite
def requests(draw: st.DrawFn) -> dict:
    fields = draw(st.lists(st.tuples(st.sampled_from(NAMES), _value()), max_size=4))
    # A body over the limit is drawn as its size in units of 40 kB (built in the test: an 80 kB repr of each
    # example would be of no use).
    body = draw(st.none() | _value() | st.sampled_from(QUERIES).map(str.encode).flatmap(mutated_bytes)
                | st.integers(1, 4))
    headers = {}
    for name, choices in (("Accept", ACCEPTS), ("Content-Type", CONTENT_TYPES)):
        chosen = draw(st.sampled_from(choices))
        if chosen is not None:
            headers[name] = chosen
    if draw(st.booleans()):
        headers["Host"] = draw(st.sampled_from(["evil.example", "localhost", "[::1", "a b", "x:99999"]))
    return {"method": draw(st.sampled_from(METHODS)), "path": draw(st.sampled_from(PATHS)),
            "query": "&".join(f"{quote(n)}={quote_from_bytes(v)}" for n, v in fields), "headers": headers,
            "body": body}


def assert_answered_properly(response: httpx.Response) -> None:
    status = response.status_code
    if status == 503:
        assert "--timeout" in response.text or "kept for short queries" in response.text, response.text
    else:
        assert status < 500, (status, response.text)
    if status >= 400:
        assert response.headers["content-type"].startswith("text/plain"), response.headers
        assert response.text.rstrip("\n").count("\n") == 0, response.text
    assert "access-control-allow-origin" not in response.headers  # CORS is off unless --cors


@FUZZ
@given(request=requests())
def test_any_request_gets_a_proper_answer(server, client, request):
    url = f"{server}{request['path']}" + (f"?{request['query']}" if request["query"] else "")
    body = b"#" * (request["body"] * 40_000) if isinstance(request["body"], int) else request["body"]
    try:
        response = client.request(request["method"], url, headers=request["headers"], content=body)
    except (httpx.RemoteProtocolError, httpx.WriteError, httpx.ReadError):
        # Over the limit, the server answers 413 and closes the connection without reading the rest: the
        # client, still sending, may see the connection reset instead of the answer (HTTP allows both).
        assert len(body or b"") > LIMIT_MB * 2**20
        return
    assert_answered_properly(response)


@FUZZ
@given(query=st.sampled_from(QUERIES), how=st.sampled_from(["get", "form", "direct", "latin-1"]),
       path=st.sampled_from(["/query", "/sparql"]))
def test_a_well_formed_query_is_answered_as_the_store_answers_it(server, client, store_path, query, how, path):
    accept = {"Accept": "application/sparql-results+json"}
    if how == "get":
        response = client.get(f"{server}{path}", params={"query": query}, headers=accept)
    elif how == "form":
        response = client.post(f"{server}{path}", data={"query": query}, headers=accept)
    else:
        charset = "; charset=iso-8859-1" if how == "latin-1" else ""
        assume(not charset or all(ord(c) < 256 for c in query))
        response = client.post(f"{server}{path}", content=query.encode("latin-1" if charset else "utf-8"),
                               headers={**accept, "Content-Type": f"application/sparql-query{charset}"})
    assert response.status_code == 200, response.text
    with GraphStore(store_path, read_only=True) as direct:
        answer = direct.store.query(query, use_default_graph_as_union=True)
        assert reference.result_rows(response.content) == reference.result_rows(answer.serialize(format=ox.QueryResultsFormat.JSON))
