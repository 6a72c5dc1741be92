"""The ontology as the knowledge graph reads it (pyoxigraph) is the published one (rdflib), triple for triple."""

from __future__ import annotations

import pyoxigraph as ox
from rdflib import Graph
from rdflib.compare import isomorphic

from activitykg import ontology
from activitykg.kg.tbox import TBox, ontology_ntriples
from activitykg.ontology.namespaces import AKG, OWL, RDFS


def test_the_ontology_graph_is_the_merged_ontology():
    loaded = Graph().parse(data=ontology_ntriples(), format="nt")
    assert isomorphic(loaded, ontology.merged())


def test_the_tbox_reads_statements_lists_and_pairs():
    tbox = TBox.of_ontology()
    rcc8_c = ox.NamedNode(str(AKG.RCC8_c))
    (union,) = [tbox.value(same, OWL.unionOf) for same in tbox.values(rcc8_c, OWL.equivalentClass)]
    assert {m.value for m in tbox.members(union)} >= {str(AKG.RCC8_ec), str(AKG.RCC8_ntppi)}
    assert (ox.NamedNode(str(AKG.Hand)), ox.NamedNode(str(AKG.BodyPart))) in set(tbox.pairs(RDFS.subClassOf))
    assert ox.NamedNode(str(AKG.Hand)) in set(tbox.subjects(RDFS.subClassOf, AKG.BodyPart))
