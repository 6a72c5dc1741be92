"""The store replaces recording graphs all-or-nothing and queries one graph or their union."""

from __future__ import annotations

from types import MappingProxyType

import pytest

from activitykg.kg.store import GraphData, GraphStore, StoreError, ask, solutions

G1, G2 = "https://example.org/recording/a", "https://example.org/recording/b"


def triples(graph_tag: str, n: int) -> bytes:
    return "".join(f'<https://example.org/{graph_tag}/s{i}> <https://example.org/p> "{i}" .\n'
                   for i in range(n)).encode()


@pytest.fixture(params=["memory", "disk"])
def store(request, tmp_path):
    return GraphStore(None if request.param == "memory" else tmp_path / "store")


def test_new_and_replaced_graphs(store):
    store.replace_graphs([GraphData(G1, triples("a", 5)), GraphData(G2, triples("b", 3))])
    assert store.graphs() == [G1, G2] and store.triples(G1) == 5 and store.triples() == 8
    store.replace_graphs([GraphData(G1, triples("a2", 2))])
    assert store.triples(G1) == 2 and store.triples(G2) == 3
    (row,) = store.query("SELECT (COUNT(*) AS ?n) WHERE { ?s ?p ?o FILTER(CONTAINS(STR(?s), '/a2/')) }")
    assert int(row["n"].value) == 2


@pytest.mark.parametrize("existing", [True, False])
def test_failed_load_leaves_the_store_as_it_was(store, existing):
    store.replace_graphs([GraphData(G2, triples("b", 3))])
    if existing:
        store.replace_graphs([GraphData(G1, triples("a", 4))])
    broken = triples("x", 10) + b"<https://example.org/oops> not-a-triple .\n"
    with pytest.raises(StoreError, match="store is unchanged"):
        store.replace_graphs([GraphData(G1, broken)])
    assert store.triples(G1) == (4 if existing else 0) and store.triples(G2) == 3
    assert store.has_graph(G1) is existing


def test_queries_over_the_union_or_one_graph(store):
    store.replace_graphs([GraphData(G1, triples("a", 5)), GraphData(G2, triples("b", 3))])
    count = "SELECT (COUNT(*) AS ?n) WHERE { ?s ?p ?o }"
    assert int(next(iter(store.query(count)))["n"].value) == 8
    assert int(next(iter(store.query(count, graphs=[G2])))["n"].value) == 3
    with pytest.raises(StoreError, match="not valid SPARQL"):
        store.query("SELECT WHERE {")


def test_solutions_and_ask_take_the_form_they_expect(store):
    store.replace_graphs([GraphData(G1, triples("a", 5))])
    prefixes = MappingProxyType({"ex": "https://example.org/"})  # any mapping, not only a dict
    (row,) = solutions(store, "SELECT (COUNT(*) AS ?n) WHERE { ?s ex:p ?o }", graphs=[G1], prefixes=prefixes)
    assert int(row["n"].value) == 5
    assert ask(store, "ASK { ?s ex:p ?o }", prefixes=prefixes)
    assert not ask(store, "ASK { ?s ex:q ?o }", prefixes=prefixes)
    with pytest.raises(StoreError, match="expected a SELECT query, got an ASK query: ASK"):
        solutions(store, "ASK { ?s ?p ?o }")
    with pytest.raises(StoreError, match="expected an ASK query, got a CONSTRUCT or DESCRIBE query"):
        ask(store, "CONSTRUCT WHERE { ?s ?p ?o }")


def test_a_closed_store_says_so(store):
    store.close()
    with pytest.raises(StoreError, match="is closed"):
        store.graphs()


def test_drop_and_dump(store):
    store.replace_graphs([GraphData(G1, triples("a", 5))])
    assert store.dump(G1).count(b"\n") == 5
    store.drop_graphs([G1, G2])
    assert store.graphs() == []


def test_a_second_writer_is_told_who_holds_the_store(tmp_path):
    """Issue 17: not RocksDB's "LOCK: Resource temporarily unavailable", but who has the store."""
    import subprocess
    import sys

    GraphStore(tmp_path / "kg").close()
    holds = "import sys, pyoxigraph; s = pyoxigraph.Store(sys.argv[1]); print('open', flush=True); sys.stdin.read()"
    holder = subprocess.Popen([sys.executable, "-c", holds, str(tmp_path / "kg")],
                              stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
    try:
        assert holder.stdout.readline() == "open\n"
        with pytest.raises(StoreError) as refused:
            GraphStore(tmp_path / "kg")
        assert str(refused.value) == (
            f"cannot open the store at {tmp_path / 'kg'}: the store is in use by another process (pid {holder.pid}), "
            "which writes to it (a build, or `activitykg serve --allow-update`); wait for it to finish or stop it, "
            "or read the store through that server")
        GraphStore(tmp_path / "kg", read_only=True).close()  # readers are not kept out
    finally:
        holder.communicate("")
    GraphStore(tmp_path / "kg").close()


def test_disk_store_persists(tmp_path):
    GraphStore(tmp_path / "s").replace_graphs([GraphData(G1, triples("a", 5))])
    assert GraphStore(tmp_path / "s", read_only=True).triples(G1) == 5


def test_named_query_kind_survives_hash_iris_in_prefixes():
    from activitykg.kg.named_queries import parse

    update = parse("# name: r\nPREFIX akg: <https://w3id.org/activitykg/ontology#>\nINSERT { ?a a akg:X } WHERE { ?a a akg:Y }")
    query = parse("PREFIX akg: <https://w3id.org/activitykg/ontology#>\nSELECT * WHERE { ?a a akg:Y }")
    assert update.is_update and not query.is_update and query.body.startswith("SELECT")
