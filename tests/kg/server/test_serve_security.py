"""`activitykg serve` under attack and load: tokens for writes, the query timeout, the result-size limit,
SERVICE only when allowed, and 1,000 requests from a bounded client on 127.0.0.1, none lost."""

from __future__ import annotations

import sys
import threading
import time
from concurrent.futures import ThreadPoolExecutor

import httpx
import pytest

from activitykg.kg.pipeline import install_ontology
from activitykg.kg.remote import RemoteStore
from activitykg.kg.store import GraphData, GraphStore, StoreError
from tests.support import example_graphs, free_port

TOKEN = "a-test-token-that-is-long-enough"
CUP = "https://w3id.org/activitykg/recording/pass-the-cup-full-over/entity/cup"
GRAPH = "https://example.org/recording/extra"
EXPENSIVE = "SELECT (COUNT(*) AS ?n) WHERE { ?a ?b ?c . ?d ?e ?f . ?g ?h ?i }"
TIMEOUT = 2.0


@pytest.fixture(scope="module")
def server(start_server, tmp_path_factory) -> str:
    """A writable server (token, short timeout, 1 MB results, SERVICE allowed) on a store of the examples."""
    path = tmp_path_factory.mktemp("writable") / "store"
    store = GraphStore(path)
    store.replace_graphs(example_graphs())
    install_ontology(store)
    del store
    port = free_port()
    url = f"http://127.0.0.1:{port}"
    start_server([sys.executable, "-m", "activitykg", "serve", "--store", str(path), "--port", str(port), "--allow-update",
                  "--timeout", str(TIMEOUT), "--max-result-mb", "1", "--workers", "2", "--allow-service"],
                 url, "/query", env={"ACTIVITYKG_TOKEN": TOKEN})
    return url


def authorised(token: str = TOKEN) -> dict[str, str]:
    return {"Authorization": f"Bearer {token}"}


def count(server: str, graph: str) -> int:
    response = httpx.get(f"{server}/query", params={"query": f"SELECT (COUNT(*) AS ?n) WHERE {{ GRAPH <{graph}> "
                                                              "{ ?s ?p ?o } }"})
    return int(response.json()["results"]["bindings"][0]["n"]["value"])


def test_writes_without_the_token_are_refused(server):
    update = f"INSERT DATA {{ GRAPH <{GRAPH}> {{ <urn:a> <urn:b> <urn:c> }} }}"
    missing = httpx.post(f"{server}/update", data={"update": update})
    assert missing.status_code == 401 and missing.headers["www-authenticate"].startswith("Bearer")
    wrong = httpx.post(f"{server}/update", data={"update": update}, headers=authorised("not-the-token"))
    assert wrong.status_code == 401
    put = httpx.put(f"{server}/store", params={"graph": GRAPH}, content=b"<urn:a> <urn:b> <urn:c> .",
                    headers={"Content-Type": "application/n-triples"})
    assert put.status_code == 401
    assert count(server, GRAPH) == 0


def test_updates_with_the_token_are_seen_by_later_queries(server):
    update = f"INSERT DATA {{ GRAPH <{GRAPH}> {{ <urn:a> <urn:b> <urn:c>, <urn:d> }} }}"
    response = httpx.post(f"{server}/update", content=update, headers={**authorised(),
                                                                       "Content-Type": "application/sparql-update"})
    assert response.status_code == 204, response.text
    assert count(server, GRAPH) == 2
    bad = httpx.post(f"{server}/update", data={"update": "INSERT DATUM {}"}, headers=authorised())
    assert bad.status_code == 400 and "not valid SPARQL" in bad.text
    httpx.post(f"{server}/update", data={"update": f"DROP GRAPH <{GRAPH}>"}, headers=authorised())
    assert count(server, GRAPH) == 0


def test_graph_store_protocol_writes(server):
    turtle = b"@prefix ex: <https://example.org/> . ex:s ex:p 1, 2 ."
    store = f"{server}/store"
    headers = {**authorised(), "Content-Type": "text/turtle"}
    assert httpx.put(store, params={"graph": GRAPH}, content=turtle, headers=headers).status_code == 201
    assert httpx.put(store, params={"graph": GRAPH}, content=turtle, headers=headers).status_code == 204
    more = b"<https://example.org/s> <https://example.org/p> \"3\" ."
    added = httpx.post(store, params={"graph": GRAPH}, content=more,
                       headers={**authorised(), "Content-Type": "application/n-triples"})
    assert added.status_code == 204 and count(server, GRAPH) == 3
    broken = httpx.put(store, params={"graph": GRAPH}, content=b"ex:s ex:p", headers=headers)
    assert broken.status_code == 400 and count(server, GRAPH) == 3
    got = httpx.get(store, params={"graph": GRAPH}, headers={"Accept": "application/n-triples"})
    assert got.text.count("\n") == 3
    assert httpx.delete(store, params={"graph": GRAPH}, headers=authorised()).status_code == 204
    assert httpx.delete(store, params={"graph": GRAPH}, headers=authorised()).status_code == 404


def test_remote_store_publishes_into_the_server(server):
    with RemoteStore(f"{server}/query", f"{server}/update", f"{server}/store", token=TOKEN) as remote:
        remote.replace_graphs([GraphData(GRAPH, b"<urn:a> <urn:b> <urn:c> .\n")])
        assert remote.has_graph(GRAPH) and remote.triples(GRAPH) == 1
        with pytest.raises(StoreError):
            remote.replace_graphs([GraphData(GRAPH, b""), GraphData(GRAPH + "/2", b"not N-Triples\n")])
        assert remote.triples(GRAPH) == 1 and GRAPH + "/2" not in remote.graphs()
        with pytest.raises(StoreError, match="ACTIVITYKG_TOKEN"), \
                RemoteStore(f"{server}/query", f"{server}/update", f"{server}/store") as anonymous:
            anonymous.drop_graphs([GRAPH])
        remote.drop_graphs([GRAPH])
        assert not remote.has_graph(GRAPH)


def test_an_expensive_query_is_stopped_while_others_are_answered(server):
    outcome: dict[str, object] = {}

    def expensive() -> None:
        started = time.monotonic()
        response = httpx.post(f"{server}/query", data={"query": EXPENSIVE}, timeout=60)
        outcome["status"], outcome["seconds"], outcome["text"] = response.status_code, time.monotonic() - started, \
            response.text

    thread = threading.Thread(target=expensive)
    thread.start()
    time.sleep(0.3)
    slowest = 0.0
    answered = 0
    while thread.is_alive() and answered < 200:
        started = time.monotonic()
        response = httpx.get(f"{server}/query", params={"query": f"ASK {{ <{CUP}> ?p ?o }}"}, timeout=10)
        slowest = max(slowest, time.monotonic() - started)
        assert response.json()["boolean"] is True
        answered += 1
    thread.join()
    assert outcome["status"] == 503 and "--timeout" in outcome["text"]
    assert TIMEOUT <= outcome["seconds"] < TIMEOUT + 2.5
    assert answered >= 5 and slowest < 1.0
    assert httpx.get(f"{server}/query", params={"query": f"ASK {{ <{CUP}> ?p ?o }}"}).status_code == 200


def test_results_over_the_size_limit_are_refused(server):
    response = httpx.post(f"{server}/query", data={"query": "SELECT * WHERE { ?a ?b ?c . ?d ?e ?f } LIMIT 200000"})
    assert response.status_code == 422 and "1 MB" in response.text
    assert httpx.get(f"{server}/query", params={"query": "SELECT * WHERE { ?a ?b ?c } LIMIT 5"}).status_code == 200


def test_service_federation_when_allowed(server):
    query = f"SELECT ?class WHERE {{ SERVICE <{server}/query> {{ <{CUP}> a ?class }} }}"
    response = httpx.get(f"{server}/query", params={"query": query}, timeout=30)
    assert response.status_code == 200, response.text
    assert "https://w3id.org/activitykg/ontology#Cup" in response.text


def test_a_thousand_requests_all_answered(server):
    """16 client threads share one connection pool (a bounded client): every request gets its own right answer."""
    queries = [f"SELECT ?p WHERE {{ <{CUP}> ?p ?o }} LIMIT {n % 5 + 1}" for n in range(1000)]
    with httpx.Client(limits=httpx.Limits(max_connections=16), timeout=60) as client:
        def ask(query: str) -> httpx.Response:
            return client.get(f"{server}/query", params={"query": query})

        started = time.monotonic()
        with ThreadPoolExecutor(max_workers=16) as pool:
            responses = list(pool.map(ask, queries))
        seconds = time.monotonic() - started
    assert [r.status_code for r in responses] == [200] * 1000
    assert [len(r.json()["results"]["bindings"]) for r in responses] == [n % 5 + 1 for n in range(1000)]
    print(f"1000 requests from 16 threads: {seconds:.2f} s")
