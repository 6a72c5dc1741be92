"""What the ontology says between SOMA and DUL terms (``ontology/external.ttl``) is what SOMA and DUL say.

Those axioms make the store answer in SOMA/DUL terms (a task of ``akg:PickingUp`` is a ``dul:Task``),
so each must follow from SOMA + DUL + SOMA-HOME as published: by their named sub-class and
sub-property chains, or an ``owl:inverseOf`` either way round.
"""

from __future__ import annotations

import pytest
from rdflib import Graph, URIRef
from rdflib.namespace import OWL, RDFS

from activitykg import ontology
from activitykg.ontology.namespaces import DUL, SOMA
from tests import shared


@pytest.fixture(scope="module")
def soma() -> Graph:
    shared.require(shared.SOMA)
    return shared.soma()


def _borrowed(term: object) -> bool:
    return isinstance(term, URIRef) and (term in SOMA or term in DUL)


def _between_borrowed_terms(predicate: URIRef) -> list[tuple[URIRef, URIRef]]:
    external = ontology.load(("external",))
    return sorted((a, b) for a, b in external.subject_objects(predicate) if _borrowed(a) and _borrowed(b))


def _above(graph: Graph, term: URIRef, predicate: URIRef) -> set[URIRef]:
    """The named terms above ``term`` along ``predicate`` (and named equivalences, for classes)."""
    seen, todo = set(), [term]
    while todo:
        current = todo.pop()
        steps = set(graph.objects(current, predicate))
        if predicate == RDFS.subClassOf:
            steps |= set(graph.objects(current, OWL.equivalentClass)) | set(graph.subjects(OWL.equivalentClass, current))
        for step in steps:
            if isinstance(step, URIRef) and step not in seen:
                seen.add(step)
                todo.append(step)
    return seen


def test_the_alignment_states_the_hierarchy_of_the_standard_terms():
    classes = dict(_between_borrowed_terms(RDFS.subClassOf))
    assert classes[SOMA.PickingUp] == SOMA.PhysicalTask and classes[SOMA.PhysicalTask] == DUL.Task
    assert (SOMA.isPerformedBy, DUL.involvesAgent) in _between_borrowed_terms(RDFS.subPropertyOf)


@pytest.mark.shared
@pytest.mark.parametrize("predicate", [RDFS.subClassOf, RDFS.subPropertyOf])
def test_each_subsumption_between_soma_and_dul_terms_is_theirs(soma, predicate):
    pairs = _between_borrowed_terms(predicate)
    assert len(pairs) >= (30 if predicate == RDFS.subClassOf else 5)
    wrong = [(a, b) for a, b in pairs if b not in _above(soma, a, predicate)]
    assert not wrong, f"not entailed by SOMA and DUL: {wrong}"


@pytest.mark.shared
def test_each_inverse_between_soma_and_dul_terms_is_theirs(soma):
    pairs = _between_borrowed_terms(OWL.inverseOf)
    assert pairs
    wrong = [(a, b) for a, b in pairs if (a, OWL.inverseOf, b) not in soma and (b, OWL.inverseOf, a) not in soma]
    assert not wrong, f"not inverses in SOMA and DUL: {wrong}"
