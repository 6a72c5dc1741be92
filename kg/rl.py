"""OWL 2 RL over one recording's graph, compiled from the ontology once per process.

The ontology is fixed for a release, so what an OWL 2 RL reasoner derives from it for a recording
can be worked out once from the TBox (:class:`Closure`, from :func:`compiled`), leaving for each
recording only look-ups and joins with its own data (:meth:`Closure.infer`):

1. **stated types and their classes** (RL's cax-sco, cax-eqc, scm-*): every named class above a
   stated class, through ``rdfs:subClassOf``, equivalences, the members of intersections and the
   unions above their members (plus the subsumptions between unions of named classes that RL cannot
   find by itself and HermiT finds by cases, :func:`union_subsumptions`);
2. **domains and ranges** (prp-dom, prp-rng) of every property a stated fact entails, through the
   property hierarchy and inverses, with their classes;
3. **defined classes** (cls-int1, cls-uni, cls-svf1/2, cls-hv1): each class expression that implies a
   named class (an ``owl:equivalentClass`` or a general subclass axiom) as a SPARQL graph pattern, a
   property in it matched by every property that entails it (``akg:hasPatient|^akg:isPatientOf``),
   run in the order in which definitions depend on each other, so one pass reaches the fixpoint;
4. **super-properties** (prp-spo1, prp-eqp, scm-spo): each stated fact also in the terms of every
   property above its own, ``akg:occursIn`` → ``dul:hasTimeInterval``, ``akg:hasSubject`` →
   ``dul:hasParticipant`` — how the store answers in SOMA/DUL terms (``docs/soma-dul.md``).

Steps 1, 2 and 4 are table look-ups over the graph's N-Triples; step 3 runs in Oxigraph, in a
private store holding only the lines its patterns read. A general reasoner (``reasonable``, which
this replaced) spent most of its time reading the whole TBox with every recording and building
Python objects for the whole closure, of which only these parts are kept
(``docs/benchmarks/knowledge-graph.md``).

What it leaves out, on purpose: the facts of inverse properties (``dul:isParticipantIn`` of every
fluent's subject would double the graph, and a SPARQL query reads them as ``^dul:hasParticipant``),
``owl:sameAs`` (the rules for functional properties: every one has one value per individual in a
recording graph, so they could only equate a value with itself), transitive and chained
properties (no recording graph states facts of one: relations between times are constraint values,
not predicates), and inconsistency (OWL 2 RL's ``false``; HermiT reports it, ``--classifier hermit``).
Expressions OWL 2 RL cannot use to derive a class (``owl:allValuesFrom``, cardinalities, complements
on the left of an implication) derive nothing here either.

``tests/kg/test_classification.py`` checks the result against ``reasonable``, a general OWL 2 RL
reasoner, and the classes against HermiT's.
"""

from __future__ import annotations

import functools
import itertools
from collections import defaultdict
from collections.abc import Iterable, Iterator, Mapping
from dataclasses import dataclass
from typing import Any

import pyoxigraph as ox

from activitykg.errors import ActivityKGError
from activitykg.kg.tbox import TBox, Term
from activitykg.ontology.iris import OWL, RDF, RDFS, XSD

#: Classes every individual has, which say nothing about it.
UNINFORMATIVE = frozenset({str(OWL.Thing), str(OWL.NamedIndividual)})

#: A property as a closure step uses it: its IRI, and whether it is read backwards (its inverse).
Direction = tuple[str, bool]


class CompileError(ActivityKGError):
    """The ontology has axioms the compiled closure cannot evaluate in one pass (the message names them)."""


@dataclass(frozen=True)
class Definition:
    """A class expression that implies named classes: its graph pattern over ``?x``, what it derives
    (the class and those above it that an instance of the pattern does not have already), and the
    named classes and the properties its pattern reads."""

    target: str
    pattern: str
    derives: frozenset[str]
    reads: frozenset[str]
    properties: frozenset[str]


@dataclass(frozen=True, eq=False)
class Closure:
    """What OWL 2 RL derives from the ontology for any data, ready to join with one recording's graph.

    ``class_supers[c]``: the named classes above ``c`` (not ``c``); ``subject_classes[p]`` and
    ``object_classes[p]``: the classes (with those above them) of the subject and the object of a
    fact ``s p o``; ``property_supers[p]``: the properties above ``p``, read forwards;
    ``definitions``: in dependency order. Classes and properties are IRIs.
    """

    class_supers: Mapping[str, frozenset[str]]
    subject_classes: Mapping[str, frozenset[str]]
    object_classes: Mapping[str, frozenset[str]]
    property_supers: Mapping[str, frozenset[str]]
    definitions: tuple[Definition, ...]

    def infer(self, ntriples: bytes, *, types: bool = True) -> bytes:
        """What the closure derives from a graph and the graph does not state, as N-Triples.

        ``ntriples`` is the graph as :meth:`activitykg.kg.store.GraphStore.dump` writes it: one triple
        a line, terms separated by one space. Steps 1, 2 and 4 are table look-ups per line and per
        individual: an individual's classes follow from its *keys* — its stated classes and the
        properties it is the subject or the object of — so they are looked up once per distinct set
        of keys (a recording has thousands of fluents and a few dozen such sets). Step 3 runs the
        definitions as one SPARQL update in a private store that holds only what their patterns read.
        ``types=False``: the facts in the terms of super-properties only (step 4).
        """
        lookup = _Lookup.of(self)
        keys: dict[bytes, set[bytes]] = defaultdict(set)
        stated_types: dict[bytes, set[bytes]] = defaultdict(set)
        facts: list[bytes] = []
        stated_facts: set[bytes] = set()
        read: list[bytes] = []  # the lines the definitions' patterns read
        for line in ntriples.splitlines():
            if not line:
                continue
            subject, predicate, obj = line[:-2].split(b" ", 2)
            if predicate == _TYPE:
                stated_types[subject].add(obj)
                keys[subject].add(obj)
                if obj in lookup.read_classes:
                    read.append(line)
                continue
            if types:
                keys[subject].add(predicate)
                if obj[:1] == b"<":
                    keys[obj].add(b"^" + predicate)
                if predicate in lookup.read_properties:
                    read.append(line)
            for sup in lookup.property_supers.get(predicate, ()):
                facts.append(b"%s %s %s ." % (subject, sup, obj))
            if predicate in lookup.super_properties:
                stated_facts.add(line)
        out = [fact for fact in facts if fact not in stated_facts] if stated_facts else facts
        if types:
            derived: dict[frozenset[bytes], frozenset[bytes]] = {}
            for individual, found in keys.items():
                if individual[:1] != b"<":
                    continue
                key = frozenset(found)
                classes = derived.get(key)
                if classes is None:
                    classes = derived[key] = lookup.classes(key)
                for cls in classes - stated_types.get(individual, set()):
                    line = b"%s %s %s ." % (individual, _TYPE, cls)
                    out.append(line)
                    if cls in lookup.read_classes:
                        read.append(line)
            out += self._defined(read, stated_types, set(out))
        return b"".join(line + b"\n" for line in out)

    def _defined(self, read: list[bytes], stated_types: Mapping[bytes, set[bytes]], derived: set[bytes]
                 ) -> list[bytes]:
        """Step 3: the defined classes of the individuals, from the lines the patterns read (the graph's
        and steps 1 and 2's), as type lines that neither the graph states nor steps 1 and 2 derived."""
        if not self.definitions or not read:
            return []
        given = set(read)
        scratch = ox.Store()
        scratch.bulk_load(b"\n".join(given) + b"\n", ox.RdfFormat.N_TRIPLES)
        scratch.update(" ;\n".join(
            f"INSERT {{ ?x a ?class }} WHERE {{ {d.pattern} FILTER isIRI(?x) VALUES ?class {{ "
            + " ".join(f"<{c}>" for c in sorted(d.derives)) + " } FILTER NOT EXISTS { ?x a ?class } }"
            for d in self.definitions))
        found = []
        for line in (scratch.dump(format=ox.RdfFormat.N_TRIPLES, from_graph=ox.DefaultGraph()) or b"").splitlines():
            if line not in given and line not in derived:
                individual, _, cls = line[:-2].split(b" ", 2)
                if cls not in stated_types.get(individual, ()):
                    found.append(line)
        return found


_TYPE = f"<{RDF.type}>".encode()


@dataclass(frozen=True)
class _Lookup:
    """A :class:`Closure`'s tables keyed by N-Triples terms (``b"<iri>"``, ``b"^<iri>"`` for the object of a
    property), as :meth:`Closure.infer` reads the graph."""

    by_key: Mapping[bytes, frozenset[bytes]]
    property_supers: Mapping[bytes, tuple[bytes, ...]]
    super_properties: frozenset[bytes]
    read_classes: frozenset[bytes]
    read_properties: frozenset[bytes]

    @staticmethod
    @functools.cache
    def of(closure: Closure) -> _Lookup:
        def term(iri: str) -> bytes:
            return f"<{iri}>".encode()

        def terms(iris: Iterable[str]) -> frozenset[bytes]:
            return frozenset(term(i) for i in iris)

        by_key = {term(c): terms(s) for c, s in closure.class_supers.items()}
        by_key |= {term(p): terms(c) for p, c in closure.subject_classes.items()}
        by_key |= {b"^" + term(p): terms(c) for p, c in closure.object_classes.items()}
        supers = {term(p): tuple(sorted(terms(s))) for p, s in closure.property_supers.items()}
        definitions = closure.definitions
        return _Lookup(by_key, supers, frozenset(itertools.chain.from_iterable(supers.values())),
                       terms(itertools.chain.from_iterable(d.reads for d in definitions)),
                       terms(itertools.chain.from_iterable(d.properties for d in definitions)))

    def classes(self, keys: frozenset[bytes]) -> frozenset[bytes]:
        """The classes that follow for an individual with these keys (its stated ones among them only if
        they also follow from another key)."""
        found: set[bytes] = set()
        for key in keys:
            found |= self.by_key.get(key, frozenset())
        return frozenset(found - _UNINFORMATIVE_TERMS)


_UNINFORMATIVE_TERMS = frozenset(f"<{c}>".encode() for c in UNINFORMATIVE)


@functools.cache
def compiled() -> Closure:
    """The closure of the project's ontology (compiled once per process)."""
    return compile_closure(TBox.of_ontology())


# -- compiling ------------------------------------------------------------------------------------------

def _iri(term: Term) -> str | None:
    return term.value if isinstance(term, ox.NamedNode) else None


def compile_closure(tbox: TBox) -> Closure:
    """Compile a TBox (see the module docstring for what each part derives)."""
    edges = _class_edges(tbox)
    for cls, sup in union_subsumptions(tbox, edges):
        edges[cls].add(sup)
    supers = {cls: frozenset(_reachable(edges, cls) - {cls} - UNINFORMATIVE) for cls in list(edges)}
    above = _property_hierarchy(tbox)

    def with_supers(classes: Iterable[str]) -> frozenset[str]:
        out = set()
        for cls in classes:
            out |= {cls} | supers.get(cls, frozenset())
        return frozenset(out - UNINFORMATIVE)

    domains, ranges = _named_bounds(tbox, RDFS.domain), _named_bounds(tbox, RDFS.range)
    subject_classes: dict[str, frozenset[str]] = {}
    object_classes: dict[str, frozenset[str]] = {}
    property_supers: dict[str, frozenset[str]] = {}
    for prop in {p for p, _ in above}:
        reached = _reachable(above, (prop, False))
        subject_classes[prop] = with_supers(itertools.chain.from_iterable(
            (ranges if backwards else domains).get(q, ()) for q, backwards in reached))
        object_classes[prop] = with_supers(itertools.chain.from_iterable(
            (domains if backwards else ranges).get(q, ()) for q, backwards in reached))
        property_supers[prop] = frozenset(q for q, backwards in reached if not backwards and q != prop)
    below: dict[Direction, set[Direction]] = defaultdict(set)
    for start in list(above):
        for reached in _reachable(above, start):
            below[reached].add(start)
    compiler = _PatternCompiler(tbox, below)
    definitions = []
    for expression, target in _implications(tbox):
        pattern = compiler.pattern(expression, "?x")
        # An instance of the pattern has the classes of its named conjuncts already (and those above them).
        new = with_supers([target]) - with_supers(_named_conjuncts(tbox, expression))
        if pattern is not None and new:
            definitions.append(Definition(target, pattern, new, frozenset(compiler.read),
                                          frozenset(compiler.read_properties)))
        compiler.read, compiler.read_properties = set(), set()
    return Closure(supers, {p: c for p, c in subject_classes.items() if c},
                   {p: c for p, c in object_classes.items() if c},
                   {p: s for p, s in property_supers.items() if s}, _in_dependency_order(definitions))


def _reachable(edges: Mapping[Any, Iterable[Any]], start: Any) -> set[Any]:
    """``start`` and everything reachable from it along ``edges``."""
    seen, todo = {start}, [start]
    while todo:
        for nxt in edges.get(todo.pop(), ()):
            if nxt not in seen:
                seen.add(nxt)
                todo.append(nxt)
    return seen


def _named_conjuncts(tbox: TBox, expression: Term) -> set[str]:
    """The named classes an expression implies by itself: itself, or the members of its intersections."""
    name = _iri(expression)
    if name is not None:
        return {name}
    found: set[str] = set()
    for members in tbox.values(expression, OWL.intersectionOf):
        for member in tbox.members(members):
            found |= _named_conjuncts(tbox, member)
    return found


def _class_edges(tbox: TBox) -> dict[str, set[str]]:
    """Named class → the named classes directly above it (RL's scm-sco, scm-eqc, scm-int, scm-uni)."""
    edges: dict[str, set[str]] = defaultdict(set)
    for cls in tbox.subjects(RDF.type, OWL.Class):
        if (name := _iri(cls)) is not None:
            edges.setdefault(name, set())  # a class with no superclass is a class too
    for sub, sup in tbox.pairs(RDFS.subClassOf):
        if (name := _iri(sub)) is not None:
            edges[name] |= _named_conjuncts(tbox, sup)
    for cls, same in tbox.pairs(OWL.equivalentClass):
        for a, b in ((cls, same), (same, cls)):
            if (name := _iri(a)) is not None:
                edges[name] |= _named_conjuncts(tbox, b)
                for members in tbox.values(b, OWL.unionOf):
                    for member in tbox.members(members):
                        if (member_name := _iri(member)) is not None:
                            edges[member_name].add(name)
    for named, values in list(edges.items()):
        edges[named] = values - {named}
    return edges


def union_subsumptions(tbox: TBox, edges: Mapping[str, set[str]]) -> set[tuple[str, str]]:
    """``(C, E)`` for each named class C equivalent to a union of named classes that are all below the
    named class E, where ``edges`` do not say C ⊑ E already.

    OWL 2 RL gives an instance of a union's member the union's classes, but never an instance of
    the union its members' common superclasses: a state of ``akg:RCC8_o`` (overlap: po ⊔ eq ⊔ tpp
    ⊔ …) would not be an ``akg:RCC8_c`` (contact), though every member of the one union is a member
    of the other. HermiT finds such subsumptions by reasoning by cases.
    """
    unions: dict[str, list[str]] = {}
    for cls, same in tbox.pairs(OWL.equivalentClass):
        for members in tbox.values(same, OWL.unionOf):
            operands = [name for m in tbox.members(members) if (name := _iri(m)) is not None]
            if (union := _iri(cls)) is not None and len(operands) == len(tbox.members(members)):
                unions[union] = operands
    graph = {cls: set(sups) for cls, sups in edges.items()}
    found: set[tuple[str, str]] = set()
    changed = True
    while changed:  # a union may be a member of another: repeat until nothing is added
        changed = False
        for union, operands in unions.items():
            common = set.intersection(*(_reachable(graph, m) for m in operands)) - _reachable(graph, union)
            graph.setdefault(union, set()).update(common)
            found |= {(union, sup) for sup in common}
            changed = changed or bool(common)
    return found


def _property_hierarchy(tbox: TBox) -> dict[Direction, set[Direction]]:
    """Property, read forwards or backwards → what it implies directly (RL's scm-spo, scm-eqp, prp-inv, prp-symp)."""
    above: dict[Direction, set[Direction]] = defaultdict(set)
    for kind in (OWL.ObjectProperty, OWL.DatatypeProperty):
        for prop in tbox.subjects(RDF.type, kind):
            if (name := _iri(prop)) is not None:
                for backwards in (False, True):
                    above.setdefault((name, backwards), set())  # every property, implied or not

    def implies(a: str, b: str, flip: bool) -> None:
        for backwards in (False, True):
            above[(a, backwards)].add((b, backwards != flip))

    for predicate, flip, both_ways in ((RDFS.subPropertyOf, False, False), (OWL.equivalentProperty, False, True),
                                       (OWL.inverseOf, True, True)):
        for a, b in _named_pairs(tbox, predicate):
            implies(a, b, flip)
            if both_ways:
                implies(b, a, flip)
    for prop in tbox.subjects(RDF.type, OWL.SymmetricProperty):
        if (name := _iri(prop)) is not None:
            implies(name, name, True)
    return above


def _named_pairs(tbox: TBox, predicate: object) -> Iterator[tuple[str, str]]:
    """``(a, b)`` of every ``a predicate b`` between IRIs."""
    for a, b in tbox.pairs(predicate):
        if (first := _iri(a)) is not None and (second := _iri(b)) is not None:
            yield first, second


def _named_bounds(tbox: TBox, bound: object) -> dict[str, set[str]]:
    """Property → the named classes of its ``rdfs:domain`` or ``rdfs:range`` (datatypes left out)."""
    out: dict[str, set[str]] = defaultdict(set)
    datatypes = {_iri(d) for d in tbox.subjects(RDF.type, RDFS.Datatype)} | {str(RDFS.Literal)}
    for prop, cls in tbox.pairs(bound):
        if (name := _iri(prop)) is not None:
            out[name] |= {c for c in _named_conjuncts(tbox, cls) if c not in datatypes and not c.startswith(str(XSD))}
    return out


def _implications(tbox: TBox) -> Iterator[tuple[Term, str]]:
    """``(expression, class)`` for each class expression that implies a named class and is more than a
    union of named classes (those are class edges): equivalences and general subclass axioms."""
    for cls, same in tbox.pairs(OWL.equivalentClass):
        for expression, target in ((same, cls), (cls, same)):
            if (name := _iri(target)) is not None and _iri(expression) is None and not _named_union(tbox, expression):
                yield expression, name
    for sub, sup in tbox.pairs(RDFS.subClassOf):
        if not _iri(sub) and not _named_union(tbox, sub):
            for implied in _named_conjuncts(tbox, sup):
                yield sub, implied


def _named_union(tbox: TBox, expression: Term) -> bool:
    return any(all(_iri(m) for m in tbox.members(members)) for members in tbox.values(expression, OWL.unionOf))


class _PatternCompiler:
    """Class expressions as SPARQL graph patterns over one variable, with fresh variables inside."""

    def __init__(self, tbox: TBox, below: Mapping[Direction, set[Direction]]) -> None:
        self.tbox, self.below = tbox, below
        self.fresh = itertools.count(1)
        self.read: set[str] = set()
        self.read_properties: set[str] = set()

    def pattern(self, expression: Term, var: str) -> str | None:
        """The pattern that ``var`` is an instance of ``expression`` (None: RL derives no instance of it)."""
        tbox, name = self.tbox, _iri(expression)
        if name is not None:
            if name == str(OWL.Thing):
                return ""
            self.read.add(name)
            return f"{var} a <{name}> ."
        for members in tbox.values(expression, OWL.intersectionOf):
            # Named classes first: Oxigraph joins in the order written, and they bind the variable cheaply.
            ordered = sorted(tbox.members(members), key=lambda m: _iri(m) is None)
            parts = [self.pattern(m, var) for m in ordered]
            return " ".join(p for p in parts if p is not None) if None not in parts else None
        for members in tbox.values(expression, OWL.unionOf):
            parts = [p for p in (self.pattern(m, var) for m in tbox.members(members)) if p is not None]
            return " UNION ".join(f"{{ {p} }}" for p in parts) if parts else None
        on = tbox.value(expression, OWL.onProperty)
        if on is None:
            return None
        path = self.path(on)
        for filler in tbox.values(expression, OWL.someValuesFrom):
            inner = f"?v{next(self.fresh)}"
            nested = self.pattern(filler, inner)
            return None if nested is None else f"{var} {path} {inner} . {nested}"
        for value in tbox.values(expression, OWL.hasValue):
            return f"{var} {path} {value} ."
        return None

    def path(self, prop: Term) -> str:
        """The property path of every property that entails ``prop`` (an IRI, or ``[owl:inverseOf p]``)."""
        name, backwards = _iri(prop), False
        if name is None:
            inverse = self.tbox.value(prop, OWL.inverseOf)
            name, backwards = (None if inverse is None else _iri(inverse)), True
            if name is None:
                raise CompileError(f"a restriction on {prop}: expected a property or owl:inverseOf a property")
        sources = self.below.get((name, backwards), {(name, backwards)})
        self.read_properties.update(p for p, _ in sources)
        return "(" + "|".join(("^" if back else "") + f"<{p}>" for p, back in sorted(sources)) + ")"


def _in_dependency_order(definitions: list[Definition]) -> tuple[Definition, ...]:
    """Each definition after those that derive a class it reads (so one pass is a fixpoint)."""
    ordered: list[Definition] = []
    state: dict[int, str] = {}

    def visit(k: int, trail: list[str]) -> None:
        if state.get(k) == "done":
            return
        if state.get(k) == "active" or definitions[k].derives & definitions[k].reads:
            raise CompileError("the ontology defines classes in terms of each other "
                               f"({' → '.join([*trail, definitions[k].target])}); the compiled OWL 2 RL closure "
                               "evaluates definitions in one pass (use --classifier hermit)")
        state[k] = "active"
        for j, other in enumerate(definitions):
            if j != k and other.derives & definitions[k].reads:
                visit(j, [*trail, definitions[k].target])
        state[k] = "done"
        ordered.append(definitions[k])

    for k in range(len(definitions)):
        visit(k, [])
    return tuple(ordered)
