"""kg.remote.RemoteStore against a real `oxigraph serve` on 127.0.0.1: the same API and meaning as GraphStore."""

from __future__ import annotations

import pyoxigraph as ox
import pytest

from activitykg.grounding.readers import native
from activitykg.grounding.scenes import pass_the_cup
from activitykg.kg.remote import RemoteStore
from activitykg.kg.store import GraphData, GraphStore, StoreError
from activitykg.ontology.namespaces import DUL, ONTOLOGY, RecordingIRIs
from tests.support import example_graphs, free_port

G1, G2 = "https://example.org/recording/a", "https://example.org/recording/b"
TRIPLES = (b"<https://example.org/s> <https://example.org/p> \"one\" .\n"
           b"<https://example.org/s> <https://example.org/p> \"two\" .\n")


@pytest.fixture(params=["embedded", "remote"])
def store(request, oxigraph_url):
    """Each store implementation, empty."""
    if request.param == "embedded":
        yield GraphStore(None)
        return
    with RemoteStore.from_url(oxigraph_url) as remote:
        remote.drop_graphs(remote.graphs())
        yield remote


def test_replace_read_and_drop_graphs(store):
    store.replace_graphs([GraphData(G1, TRIPLES), GraphData(G2, TRIPLES[: TRIPLES.index(b"\n") + 1])])
    assert store.graphs() == [G1, G2]
    assert store.has_graph(G1) and not store.has_graph("https://example.org/none")
    assert (store.triples(G1), store.triples(G2), store.triples()) == (2, 1, 3)
    dumped = {(q.subject.value, q.object.value) for q in ox.parse(store.dump(G1), format=ox.RdfFormat.N_TRIPLES)}
    assert dumped == {("https://example.org/s", "one"), ("https://example.org/s", "two")}
    store.replace_graphs([GraphData(G1, TRIPLES[: TRIPLES.index(b"\n") + 1])])  # an existing graph replaced
    assert store.triples(G1) == 1
    store.drop_graphs([G1, "https://example.org/missing"])
    assert store.graphs() == [G2]


def test_replace_is_all_or_nothing(store):
    store.replace_graphs([GraphData(G1, TRIPLES)])
    broken = [GraphData(G1, TRIPLES[:20]), GraphData(G2, b"<https://example.org/x> not a triple .\n")]
    with pytest.raises(StoreError) as failed:
        store.replace_graphs(broken)
    assert G1 in str(failed.value) and G2 in str(failed.value)
    assert store.graphs() == [G1] and store.triples(G1) == 2


def test_queries_see_the_union_of_named_graphs(store):
    store.replace_graphs([GraphData(G1, TRIPLES[: TRIPLES.index(b"\n") + 1]),
                          GraphData(G2, TRIPLES[TRIPLES.index(b"\n") + 1:])])
    rows = store.query("SELECT ?o WHERE { ?s ?p ?o } ORDER BY ?o")
    assert [row["o"].value for row in rows] == ["one", "two"]
    only_b = store.query("SELECT ?o WHERE { ?s ?p ?o }", graphs=[G2])
    assert [row["o"].value for row in only_b] == ["two"]
    named = store.query("SELECT ?g WHERE { GRAPH ?g { ?s ?p 'one' } }", graphs=[G2])
    assert [row["g"].value for row in named] == [G1]  # GRAPH patterns see every graph either way
    assert bool(store.query("ASK { ?s ?p 'two' }")) and not bool(store.query("ASK { ?s ?p 'three' }"))
    built = list(store.query("CONSTRUCT { ?s ?p ?o } WHERE { ?s ?p ?o }"))
    assert {t.object.value for t in built} == {"one", "two"}
    store.update(f"INSERT DATA {{ GRAPH <{G2}> {{ <https://example.org/s> <https://example.org/p> 'three' }} }}")
    assert store.triples(G2) == 2


def test_bad_queries_and_updates_are_store_errors(store):
    with pytest.raises(StoreError, match=r"SPARQL|400"):
        store.query("SELEC ?x")
    with pytest.raises(StoreError):
        store.update("INSERT DATUM { }")


def test_remote_refuses_custom_functions_and_reports_unreachable_endpoints(oxigraph_url):
    with RemoteStore.from_url(oxigraph_url) as remote, pytest.raises(StoreError, match="custom SPARQL functions"):
        remote.query("SELECT * WHERE { ?s ?p ?o }", functions={ox.NamedNode("https://example.org/f"): len})
    with RemoteStore.from_url(f"http://127.0.0.1:{free_port()}/") as down, \
            pytest.raises(StoreError, match="cannot reach the SPARQL endpoint"):
        down.graphs()


def test_endpoint_layouts():
    root = RemoteStore.from_url("http://h:7878/")
    assert (root.query_url, root.update_url, root.graph_store_url) == (
        "http://h:7878/query", "http://h:7878/update", "http://h:7878/store")
    fuseki = RemoteStore.from_url("http://h:3030/ds/sparql")
    assert (fuseki.update_url, fuseki.graph_store_url) == ("http://h:3030/ds/update", "http://h:3030/ds/store")
    dataset = RemoteStore.from_url("http://h:3030/ds")
    assert dataset.query_url == dataset.update_url == dataset.graph_store_url == "http://h:3030/ds"
    with pytest.raises(StoreError, match="http"):
        RemoteStore.from_url("ftp://h/")


def test_export_reads_a_remote_store_through_the_cli(cli, oxigraph_url, tmp_path):
    with RemoteStore.from_url(oxigraph_url) as remote:
        remote.drop_graphs(remote.graphs())
        remote.replace_graphs(example_graphs())
    out = tmp_path / "cup.owl"
    code, stdout, stderr = cli("export", "--store", oxigraph_url, "--graph", "pass-the-cup-full-over",
                               "--format", "neem", "--out", str(out))
    assert code in (0, None), stderr
    assert "4 actions" in stdout
    exported = ox.Store()
    exported.load(out.read_bytes(), format=ox.RdfFormat.RDF_XML)
    assert bool(exported.query("ASK { ?e a <http://www.ease-crc.org/ont/SOMA.owl#Episode> }"))
    code, _, stderr = cli("export", "--store", f"http://127.0.0.1:{free_port()}/", "--format", "ttl",
                          "--out", str(tmp_path / "x.ttl"))
    assert code == 2 and "cannot reach the SPARQL endpoint" in stderr and len(stderr.strip().splitlines()) == 1



def test_ground_publishes_into_a_remote_store(cli, oxigraph_url, tmp_path):
    """`build --store URL` builds the recording and loads it (and the ontology graph) into the endpoint,
    triple for triple what it loads into a folder."""
    scene = pass_the_cup(3)
    path = native.write(scene, tmp_path / "scene.json")
    code, _, stderr = cli("build", str(path), "--store", oxigraph_url, "--classifier", "none")
    assert code in (0, None), stderr
    graph = str(RecordingIRIs(scene.id).graph)
    code, _, stderr = cli("build", str(path), "--store", str(tmp_path / "local"), "--classifier", "none")
    assert code in (0, None), stderr
    with RemoteStore.from_url(oxigraph_url) as remote, GraphStore(tmp_path / "local", read_only=True) as local:
        assert {graph, str(ONTOLOGY)} <= set(remote.graphs())
        assert list(remote.query(f"SELECT ?a WHERE {{ ?a a <{DUL.Action}> }}", graphs=[graph]))
        assert remote.triples(graph) == local.triples(graph) > 0
