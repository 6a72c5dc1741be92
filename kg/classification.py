"""The inferred graph of a recording: its individuals classified by the ontology, its facts in the standard terms.

After the interaction rules, the classifier reads the ontology (TBox) and one recording's graph
(ABox) and makes the recording's inferred graph (``<recording>/inferred``), which is loaded beside
the recording's graph, so that it can be dropped and recomputed without touching the grounded data.
It holds what the graph does not state (``docs/soma-dul.md`` says why in the inferred graph):

- **types**: every named class of every individual, apart from ``owl:Thing`` and
  ``owl:NamedIndividual`` — the superclasses of what the data states (an ``akg:RightHand`` is an
  ``akg:Hand`` and a ``soma:Hand``, an ``akg:RCC8_ec`` state an ``akg:RCC8_c``, a ``soma:State`` and a
  ``dul:Event``, a task of ``akg:PickingUp`` a ``soma:PickingUp`` and a ``dul:Task``) and the defined
  classes of ``ontology/interactions.ttl`` (hand-object contact, manipulated object, container,
  liquid-filled object, unsafe passing-over);
- **facts in the terms above the data's own**: ``dul:hasTimeInterval`` for ``akg:occursIn`` and
  ``akg:holdsIn``, ``dul:hasParticipant`` for ``akg:hasSubject``, ``akg:hasPatient`` or
  ``soma:isPerformedBy``, … — so a SOMA/DUL query (KnowRob's, openEASE's) finds in the store what
  the NEEM export holds (``docs/soma-dul.md``). Inverse facts are left to the query (``^p``).

Three choices:

- ``rl`` (default): OWL 2 RL, compiled from the ontology into table look-ups and SPARQL patterns
  (:mod:`activitykg.kg.rl`); it does not report inconsistencies.
- ``hermit``: OWL 2 DL, complete for the defined classes and checking consistency (an
  inconsistent graph is an error), through HermiT's command line (:mod:`activitykg.ontology.hermit`);
  orders of magnitude slower than ``rl`` on a KIT take, so for small recordings and for checking. The facts in standard
  terms are the compiled closure's (HermiT's command line reports classes only).
- ``none``: no inferred graph; the store then answers in the project's terms only.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from activitykg.errors import ConfigError
from activitykg.kg.store import GraphData

if TYPE_CHECKING:
    from activitykg.kg.store import Store

#: The classifiers to choose from; ``none`` writes an empty inferred graph.
CLASSIFIERS = ("rl", "hermit", "none")
DEFAULT = "rl"


def classify(store: Store, graph: str, classifier: str = DEFAULT) -> GraphData:
    """The inferred graph of the recording graph ``graph`` in ``store`` (see :func:`inferred`)."""
    return inferred(graph, store.dump(graph), classifier)


def inferred(graph: str, ntriples: bytes, classifier: str = DEFAULT) -> GraphData:
    """The inferred graph of the recording graph ``graph`` whose N-Triples (as the store dumps them) are
    ``ntriples``: the types of its individuals and its facts in the terms above its own that the
    classifier infers and the graph does not state."""
    # The CLI reads CLASSIFIERS on start-up, before it knows whether it will classify: import lazily.
    from activitykg.kg import rl
    from activitykg.kg.tbox import ontology_ntriples
    from activitykg.ontology.iris import RDF, inferred_graph

    if classifier not in CLASSIFIERS:
        raise ConfigError(f"unknown classifier {classifier!r} (expected one of {', '.join(CLASSIFIERS)})")
    target = str(inferred_graph(graph))
    if classifier == "none":
        return GraphData(target, b"")
    closure = rl.compiled()
    if classifier == "rl":
        return GraphData(target, closure.infer(ntriples))
    from activitykg.ontology.hermit import realised_types  # needs rdflib, which the rl path does not

    found = realised_types(ontology_ntriples() + ntriples)
    stated = set(ntriples.splitlines()) - {b""}
    individuals = _individuals(stated, f"<{RDF.type}>".encode())  # HermiT classifies the ontology's own too
    types = (f"<{s}> <{RDF.type}> <{c}> .".encode() for s, classes in sorted(found.items())
             if s in individuals for c in sorted(classes - rl.UNINFORMATIVE))
    new = b"".join(line + b"\n" for line in types if line not in stated)
    return GraphData(target, closure.infer(ntriples, types=False) + new)


def _individuals(lines: set[bytes], type_term: bytes) -> set[str]:
    """The IRIs an N-Triples graph states something of or relates something to (not as a class)."""
    found = set()
    for line in lines:
        subject, predicate, obj = line[:-2].split(b" ", 2)
        found.add(subject)
        if obj[:1] == b"<" and predicate != type_term:
            found.add(obj)
    return {term[1:-1].decode() for term in found if term[:1] == b"<"}
