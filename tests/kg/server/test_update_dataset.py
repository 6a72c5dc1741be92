"""The dataset an update's WHERE reads (issue 17, item 5): the union of the store's graphs, as for queries.

The property, checked on Oxigraph itself: an update given its dataset by
:func:`activitykg.kg.server.update_dataset.with_dataset` over data in named graphs writes exactly what
the same update writes when the data sit in the default graph (where SPARQL 1.1 Update reads them).
"""

from __future__ import annotations

import pyoxigraph as ox
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from activitykg.kg.server.errors import EndpointError
from activitykg.kg.server.update_dataset import where_positions, with_dataset

GRAPHS = ["urn:g1", "urn:g2", "urn:g3"]
OUT = "urn:out"
TRIPLES = [("urn:a", "urn:p", "urn:b"), ("urn:b", "urn:p", "urn:c"), ("urn:c", "urn:q", '"x"'),
           ("urn:a", "urn:q", '"y ; { WHERE } #"')]

#: Updates whose WHERE reads the default graph, in the shapes SPARQL 1.1 Update allows; each writes into OUT.
UPDATES = [
    "INSERT { GRAPH <urn:out> { ?s ?p ?o } } WHERE { ?s ?p ?o }",
    "PREFIX ex: <urn:> INSERT { GRAPH <urn:out> { ?s ex:r ?o } } WHERE { ?s ex:p ?m . ?m ex:p ?o }",
    ("INSERT { GRAPH <urn:out> { ?s <urn:r> ?n } } WHERE { { SELECT ?s (COUNT(*) AS ?n) WHERE { ?s ?p ?o } "
     "GROUP BY ?s } }"),
    ("# a comment with WHERE { and ;\nINSERT { GRAPH <urn:out> { ?s <urn:label> \"WHERE ; }\" } } "
     "WHERE { ?s <urn:q> ?o FILTER (?o != \"WHERE\") }"),
    ("INSERT { GRAPH <urn:out> { ?s ?p ?o } } WHERE { ?s ?p ?o } ; "
     "DELETE { GRAPH <urn:out> { ?s <urn:q> ?o } } WHERE { ?s <urn:q> ?o FILTER (isLiteral(?o)) }"),
    "INSERT { GRAPH <urn:out> { ?g <urn:holds> ?s } } WHERE { GRAPH ?g { ?s ?p ?o } }",
    "insert { graph <urn:out> { ?s ?p ?o } } where { ?s ?p ?o }",
    ("INSERT DATA { GRAPH <urn:out> { <urn:d> <urn:e> <urn:f> } } ; "
     "INSERT { GRAPH <urn:out> { ?o <urn:back> ?s } } WHERE { ?s <urn:p> ?o }"),
]


def quads(store: ox.Store, graph: str) -> set[str]:
    return {str(q.triple) for q in store.quads_for_pattern(None, None, None, ox.NamedNode(graph))}


def stores(placement: list[int]) -> tuple[ox.Store, ox.Store]:
    """The triples spread over the named graphs (``placement``: the graph of each), and in the default graph
    (with the same named graphs beside it, so that GRAPH patterns see the same in both)."""
    spread, together = ox.Store(), ox.Store()
    for (s, p, o), where in zip(TRIPLES, placement, strict=True):
        text = f"<{s}> <{p}> {o if o.startswith(chr(34)) else f'<{o}>'}"
        spread.update(f"INSERT DATA {{ GRAPH <{GRAPHS[where]}> {{ {text} }} }}")
        together.update(f"INSERT DATA {{ {text} . GRAPH <{GRAPHS[where]}> {{ {text} }} }}")
    return spread, together


@settings(max_examples=40, deadline=None)
@given(update=st.sampled_from(UPDATES), placement=st.lists(st.integers(0, 2), min_size=len(TRIPLES),
                                                           max_size=len(TRIPLES)))
def test_the_union_is_read_as_if_it_were_the_default_graph(update, placement):
    spread, together = stores(placement)
    named = sorted({GRAPHS[i] for i in placement})
    spread.update(with_dataset(update, (), (), named, from_request=False))
    together.update(update)
    assert quads(spread, OUT) == quads(together, OUT)
    assert quads(spread, OUT)  # every update writes something: the property is not vacuous


@pytest.mark.parametrize("update", [
    "INSERT DATA { <urn:a> <urn:b> <urn:c> }",
    "DELETE DATA { GRAPH <urn:g1> { <urn:a> <urn:b> <urn:c> } }",
    "DELETE WHERE { ?s <urn:p> ?o }",
    "WITH <urn:g1> INSERT { ?s <urn:r> ?o } WHERE { ?s <urn:p> ?o }",
    "INSERT { GRAPH <urn:out> { ?s ?p ?o } } USING <urn:g2> WHERE { ?s ?p ?o }",
    "DROP SILENT GRAPH <urn:g1> ; CLEAR ALL",
])
def test_what_names_its_dataset_or_has_no_where_is_left_as_it_is(update):
    assert with_dataset(update, (), (), GRAPHS, from_request=False) == update


def test_the_protocols_using_graphs_replace_the_union():
    spread, _ = stores([0, 1, 2, 0])
    spread.update(with_dataset(UPDATES[0], ("urn:g2",), (), GRAPHS, from_request=True))
    assert quads(spread, OUT) == {"<urn:b> <urn:p> <urn:c>"}


def test_using_graphs_beside_a_dataset_in_the_text_are_a_400():
    with pytest.raises(EndpointError, match="give one of them") as refused:
        with_dataset("WITH <urn:g1> DELETE { ?s ?p ?o } WHERE { ?s ?p ?o }", ("urn:g2",), (), GRAPHS,
                     from_request=True)
    assert refused.value.status == 400


def test_each_operation_gets_its_own_clauses():
    update = UPDATES[4]
    assert len(where_positions(update)[0]) == 2
    rewritten = with_dataset(update, (), (), ["urn:g1"], from_request=False)
    assert rewritten.count("USING <urn:g1> USING NAMED <urn:g1> WHERE") == 2
