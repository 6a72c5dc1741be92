"""The ontology as the knowledge graph reads it: parsed once per process by pyoxigraph, indexed by subject.

rdflib takes about ten times as long to parse the Turtle sources, which a command that builds one
recording pays on every start; pyoxigraph parses them in a few tens of milliseconds. Two uses:

- :func:`ontology_ntriples`: the whole ontology as one document (the module headers and the imports
  between modules dropped, as :func:`activitykg.ontology.merged` does), for the store's ontology graph;
- :class:`TBox`: its axioms by subject, with RDF lists read, for :mod:`activitykg.kg.rl` to compile.
"""

from __future__ import annotations

import functools
from collections import defaultdict
from collections.abc import Iterator
from dataclasses import dataclass

import pyoxigraph as ox

from activitykg import ontology
from activitykg.ontology.iris import ONTOLOGY, OWL, RDF, module_iri

Term = ox.NamedNode | ox.BlankNode | ox.Literal


@functools.cache
def ontology_triples() -> tuple[ox.Triple, ...]:
    """Every axiom of every module, with one ontology header: ``<ONTOLOGY>``'s (no imports between modules)."""
    headers = {str(module_iri(m)) for m in ontology.MODULES if m != "activitykg"}
    imports, root = str(OWL.imports), str(ONTOLOGY)
    triples = []
    for module in ontology.MODULES:
        for triple in ox.parse(path=str(ontology.source_file(module)), format=ox.RdfFormat.TURTLE):
            subject = triple.subject.value if isinstance(triple.subject, ox.NamedNode) else None
            if subject in headers or (subject == root and triple.predicate.value == imports):
                continue
            triples.append(triple)
    return tuple(triples)


@functools.cache
def ontology_ntriples() -> bytes:
    """:func:`ontology_triples` as N-Triples, ready to bulk-load."""
    return ox.serialize(ontology_triples(), format=ox.RdfFormat.N_TRIPLES) or b""


@dataclass(frozen=True, eq=False)
class TBox:
    """The ontology's statements by subject and predicate (``values(s, p)`` are the objects of ``s p ?``)
    and by predicate (``pairs(p)``)."""

    statements: dict[Term, dict[str, list[Term]]]
    by_predicate: dict[str, list[tuple[Term, Term]]]

    @staticmethod
    @functools.cache
    def of_ontology() -> TBox:
        """The project's ontology (once per process)."""
        return TBox.of(ontology_triples())

    @staticmethod
    def of(triples: tuple[ox.Triple, ...] | list[ox.Triple]) -> TBox:
        """The statements of any triples (tests add axioms to the ontology's)."""
        statements: dict[Term, dict[str, list[Term]]] = defaultdict(lambda: defaultdict(list))
        by_predicate: dict[str, list[tuple[Term, Term]]] = defaultdict(list)
        for triple in triples:
            subject, obj = triple.subject, triple.object
            if isinstance(subject, ox.Triple) or isinstance(obj, ox.Triple):
                continue  # RDF 1.2 triple terms: no ontology of the project's has them
            statements[subject][triple.predicate.value].append(obj)
            by_predicate[triple.predicate.value].append((subject, obj))
        return TBox({s: dict(p) for s, p in statements.items()}, dict(by_predicate))

    def values(self, subject: Term, predicate: object) -> list[Term]:
        """The objects of ``subject predicate ?`` (``predicate`` an IRI, as a string or rdflib term)."""
        return self.statements.get(subject, {}).get(str(predicate), [])

    def value(self, subject: Term, predicate: object) -> Term | None:
        """The one object of ``subject predicate ?``, or None."""
        found = self.values(subject, predicate)
        return found[0] if found else None

    def subjects(self, predicate: object, obj: object) -> Iterator[Term]:
        """Subjects of ``predicate`` with the value ``obj`` (an IRI)."""
        value = str(obj)
        for subject, found in self.pairs(predicate):
            if isinstance(found, ox.NamedNode) and found.value == value:
                yield subject

    def pairs(self, predicate: object) -> Iterator[tuple[Term, Term]]:
        """Every ``(subject, object)`` of ``predicate``."""
        yield from self.by_predicate.get(str(predicate), ())

    def members(self, head: Term) -> list[Term]:
        """The items of the RDF list starting at ``head``."""
        items, node = [], head
        nil = str(RDF.nil)
        while not (isinstance(node, ox.NamedNode) and node.value == nil):
            first = self.value(node, RDF.first)
            if first is None:
                raise ValueError(f"{node} is not an RDF list node")
            items.append(first)
            node = self.value(node, RDF.rest) or ox.NamedNode(nil)
        return items
