"""Qualitative constraints in RDF: reading a graph's asserted and grounded relations, writing derived ones.

A user (or a rule) asserts a constraint in a graph as an ``akg:QualitativeConstraint`` (see
``ontology/README.md``)::

    <c> a akg:QualitativeConstraint ;
        akg:constraintSubject <spoon> ; akg:constraintObject <cup> ;
        akg:allowsRelation akg:RCC8_tpp, akg:RCC8_ntpp ;      # one of them holds (a disjunction)
        akg:appliesIn <c/interval> .                          # optional: else throughout

Relations are RCC-8 or RCC-5 classes (derived ones such as ``akg:RCC8_c`` stand for their
members) between entities, OWL-Time interval properties between intervals, point-algebra
properties between time points. A temporal constraint may name an action or fluent for its time.
:func:`read` turns a graph into :class:`activitykg.kg.qualitative.Fact` s; :func:`derived_graph` writes what
:mod:`activitykg.kg.qualitative` derived into ``<graph>/closure`` as ``akg:InferredConstraint`` s with
``prov:wasDerivedFrom`` their premises.
"""

from __future__ import annotations

import hashlib
from collections import defaultdict
from collections.abc import Iterable, Iterator, Sequence
from dataclasses import dataclass, field

import pyoxigraph as ox

from activitykg.errors import ActivityKGError
from activitykg.families import family
from activitykg.grounding.calculi import calculus as named_calculus
from activitykg.grounding.calculi.rcc import RCC5_OF_RCC8
from activitykg.kg.ntriples import double, integer, iri, lines
from activitykg.kg.populate import BEGIN, END, END_FRAME, INDIVIDUAL, START_FRAME, A
from activitykg.kg.qualitative import SPATIAL, TEMPORAL, Derived, Fact, Times
from activitykg.kg.store import GraphData, GraphStore, Store, solutions
from activitykg.kg.tbox import Term
from activitykg.ontology.namespaces import AKG, PREFIXES, PROV, UnknownTerm, closure_graph, relation_name, relation_term


class ConstraintError(ActivityKGError):
    """A constraint in a graph is malformed; the message names the constraint and what is expected."""


#: The calculi whose relations a constraint may allow, and the network each goes into.
_NETWORK_OF_FAMILY = {"rcc8": SPATIAL, "rcc5": SPATIAL, "allen": "allen", "point": "point"}

_CONSTRAINTS = """
SELECT ?c ?s ?o ?r ?when ?b ?e WHERE {
  ?c a akg:QualitativeConstraint .
  FILTER NOT EXISTS { ?c a akg:InferredConstraint }
  OPTIONAL { ?c akg:constraintSubject ?s }
  OPTIONAL { ?c akg:constraintObject ?o }
  OPTIONAL { ?c akg:allowsRelation ?r }
  OPTIONAL { ?c akg:appliesIn|akg:appliesAt ?when
             OPTIONAL { ?when soma:hasIntervalBegin ?b } OPTIONAL { ?when soma:hasIntervalEnd ?e } }
}"""

_FLUENTS = """
SELECT ?f ?class ?s ?o ?b ?e ?bf ?ef WHERE {{
  VALUES ?class {{ {classes} }}
  ?f a ?class ; akg:hasSubject ?s ; akg:hasObject ?o ; akg:holdsIn|akg:holdsAt ?t .
  ?t soma:hasIntervalBegin ?b ; soma:hasIntervalEnd ?e .
  OPTIONAL {{ ?t akg:startFrame ?bf ; akg:endFrame ?ef }}
}}"""

# A node's times: its own, or those of the interval an action or fluent occurs or holds in.
_TIMES = """
SELECT ?node ?b ?e WHERE {{
  VALUES ?node {{ {nodes} }}
  OPTIONAL {{ ?node (akg:occursIn|akg:occursAt|akg:holdsIn|akg:holdsAt)? ?t .
             OPTIONAL {{ ?t soma:hasIntervalBegin ?b }} OPTIONAL {{ ?t soma:hasIntervalEnd ?e }} }}
}}"""

# The interactions of a graph: intervals every Allen network includes, so that closure relates
# asserted intervals to what happened.
_ACTIONS = """
SELECT ?action WHERE { ?action a dul:Action ; akg:occursIn ?interval }"""

_LABELS = """
SELECT ?node ?label WHERE {{ VALUES ?node {{ {nodes} }} ?node rdfs:label ?label }}"""


@dataclass
class GraphFacts:
    """What a graph (or a union of graphs) holds for qualitative reasoning."""

    spatial: list[Fact] = field(default_factory=list)
    temporal: dict[str, list[Fact]] = field(default_factory=lambda: {c: [] for c in TEMPORAL})
    times: dict[str, dict[str, Times]] = field(default_factory=lambda: {c: {} for c in TEMPORAL})
    frames: dict[float, int] = field(default_factory=dict)


def relation_bits(term: str, where: str) -> tuple[str, int]:
    """The network (``rcc8``, ``allen``, ``point``) and bitset of a relation term a constraint allows."""
    try:
        name = relation_name(term)
    except UnknownTerm:
        raise ConstraintError(f"{where}: akg:allowsRelation <{term}> is not a relation term of the ontology "
                              "(expected e.g. akg:RCC8_dc, akg:RCC5_pp, time:intervalBefore, akg:pointBefore)"
                              ) from None
    fam, symbol = name.split(":", 1)
    network = _NETWORK_OF_FAMILY.get(fam)
    if network is None:
        raise ConstraintError(f"{where}: <{term}> is a relation of {fam}, which has no composition table; "
                              f"constraints may use {', '.join(_NETWORK_OF_FAMILY)}")
    if fam == "rcc5":
        members = tuple(s for s, coarse in RCC5_OF_RCC8.items() if coarse == symbol)
    else:
        members = family(fam).relation(symbol).members or (symbol,)
    return network, named_calculus(network).relation(members)


def _number(term: Term | None, where: str = "") -> float | None:
    """Seconds as a float; a value that is no number is an error naming where it is."""
    if term is None:
        return None
    try:
        return float(term.value)
    except (AttributeError, ValueError):
        raise ConstraintError(f"{where or 'a time'}: {term} is not a number of seconds") from None


def _asserted(store: Store, graphs: list[str]) -> list[tuple[str, Fact]]:
    """The asserted constraints of the graphs, each with the network it belongs to."""
    found: dict[str, dict[str, set]] = defaultdict(lambda: defaultdict(set))
    for row in solutions(store, _CONSTRAINTS, graphs=graphs, prefixes=PREFIXES):
        seen = found[row["c"].value]
        for key in ("s", "o", "when", "b", "e", "r"):
            if row[key] is not None:
                seen[key].add(row[key])
    facts = []
    for name, values in sorted(found.items()):
        where = f"constraint <{name}>"
        c: dict[str, Term] = {}
        for key, prop in (("s", "akg:constraintSubject"), ("o", "akg:constraintObject"),
                          ("when", "akg:appliesIn / akg:appliesAt"), ("b", "soma:hasIntervalBegin"),
                          ("e", "soma:hasIntervalEnd")):
            if len(values[key]) > 1:
                raise ConstraintError(f"{where}: has {len(values[key])} values of {prop} (expected one)")
            if values[key]:
                (c[key],) = values[key]
        for key, prop in (("s", "akg:constraintSubject"), ("o", "akg:constraintObject")):
            if key not in c:
                raise ConstraintError(f"{where}: has no {prop}")
        relations = {r.value for r in values["r"]}
        if not relations:
            raise ConstraintError(f"{where}: has no akg:allowsRelation (give the relations that may hold)")
        parts = [relation_bits(r, where) for r in sorted(relations)]
        networks = {n for n, _ in parts}
        if len(networks) > 1:
            raise ConstraintError(f"{where}: mixes relations of {' and '.join(sorted(networks))}; "
                                  "one constraint allows relations of one calculus")
        (network,) = networks
        begin, end = _number(c.get("b"), where), _number(c.get("e"), where)
        if network != SPATIAL and "when" in c:
            raise ConstraintError(f"{where}: a {network} constraint relates times and has no time of its own "
                                  "(drop akg:appliesIn / akg:appliesAt)")
        if "when" in c and (begin is None or end is None or end < begin):
            raise ConstraintError(f"{where}: its time <{c['when'].value}> needs soma:hasIntervalBegin ≤ "
                                  "soma:hasIntervalEnd in seconds")
        relation = 0
        for _, bits in parts:
            relation |= bits
        facts.append((network, Fact(c["s"].value, c["o"].value, network, relation, True, (name,), begin, end)))
    return facts


def _fluents(store: Store, graphs: list[str], frames: dict[float, int]) -> list[Fact]:
    """The grounded RCC-8 fluents of the graphs as timed facts (``frames``: filled with time → frame)."""
    calc = named_calculus(SPATIAL)
    # Derived relations (dr, c, pp, …) are fluents of their own, with their own hysteresis: grounded facts too.
    classes = {str(relation_term(r.name)): calc.relation(r.members or (r.symbol,)) for r in family(SPATIAL).relations}
    facts = []
    query = _FLUENTS.format(classes=" ".join(iri(c) for c in classes))
    for row in solutions(store, query, graphs=graphs, prefixes=PREFIXES):
        begin, end = float(row["b"].value), float(row["e"].value)
        if row["bf"] is not None:
            frames[begin], frames[end] = int(row["bf"].value), int(row["ef"].value)
        facts.append(Fact(row["s"].value, row["o"].value, SPATIAL, classes[row["class"].value], False,
                          (row["f"].value,), begin, end))
    return facts


def _times(store: Store, graphs: list[str], nodes: Iterable[str], network: str) -> dict[str, Times]:
    """Known ``(begin, end)`` of temporal nodes (for a time point, its time twice)."""
    nodes = sorted(set(nodes))
    times: dict[str, Times] = dict.fromkeys(nodes, (None, None))
    if not nodes:
        return times
    for row in solutions(store, _TIMES.format(nodes=" ".join(iri(n) for n in nodes)), graphs=graphs,
                         prefixes=PREFIXES):
        node = row["node"].value
        begin, end = _number(row["b"], f"<{node}>"), _number(row["e"], f"<{node}>")
        if begin is None and end is None:
            continue
        if network == "point":
            if begin is not None and end is not None and begin != end:
                raise ConstraintError(f"<{node}>: a point-algebra constraint names it, but it spans "
                                      f"{begin}–{end} s (expected a time point: begin = end)")
            begin = end = begin if begin is not None else end
        elif begin is not None and end is not None and not begin < end:
            raise ConstraintError(f"<{node}>: an Allen constraint names it, but it is no proper interval "
                                  f"(begin {begin} s, end {end} s; Allen's relations need begin < end)")
        times[node] = (begin, end)
    return times


def parse_assertions(data: bytes, source: str, graph: str) -> tuple[bytes, list[Fact]]:
    """N-Triples of a Turtle document asserting constraints about ``graph``, and the constraints, checked.

    The document may use the prefixes of :data:`activitykg.ontology.namespaces.PREFIXES` without declaring
    them, and IRIs relative to the graph (``<entity/cup>``). Errors name ``source``.
    """
    # One line of prefixes in front, so that the document's line numbers stay what its author sees.
    prologue = " ".join(f"@prefix {name}: <{namespace}> ." for name, namespace in PREFIXES.items()) + " "
    try:
        triples = list(ox.parse(prologue.encode() + data, format=ox.RdfFormat.TURTLE, base_iri=f"{graph}/"))
    except SyntaxError as err:
        raise ConstraintError(f"{source}: not valid Turtle: {err}") from None
    # pyoxigraph's stub: serialize returns bytes when given no output (None only after writing to one)
    ntriples: bytes = ox.serialize(triples, format=ox.RdfFormat.N_TRIPLES)  # type: ignore[assignment]
    with GraphStore(None) as scratch:
        scratch.replace_graphs([GraphData(graph, ntriples)])
        try:
            asserted = [fact for _, fact in _asserted(scratch, [graph])]
        except ConstraintError as err:
            raise ConstraintError(f"{source}: {err}") from None
    if not asserted:
        raise ConstraintError(f"{source}: holds no akg:QualitativeConstraint "
                              "(see `activitykg constraints assert --help`)")
    return ntriples, asserted


def unknown_nodes(store: Store, graphs: list[str], nodes: Iterable[str]) -> list[str]:
    """The nodes that the graphs say nothing about (typing mistakes, or entities never observed)."""
    nodes = sorted(set(nodes))
    if not nodes:
        return []
    query = f"SELECT DISTINCT ?node WHERE {{ VALUES ?node {{ {' '.join(iri(n) for n in nodes)} }} ?node ?p ?o }}"
    known = {row["node"].value for row in solutions(store, query, graphs=graphs)}
    return [n for n in nodes if n not in known]


def read(store: Store, graphs: list[str]) -> GraphFacts:
    """The asserted constraints and grounded relations of the union of ``graphs``.

    Temporal nodes are those the constraints name and, when there are Allen constraints, every
    interaction of the graphs (``dul:Action`` with ``akg:occursIn``), so that what follows about
    an asserted interval includes its relation to each interaction.
    """
    facts = GraphFacts()
    for network, fact in _asserted(store, graphs):
        if network == SPATIAL:
            facts.spatial.append(fact)
        else:
            facts.temporal[network].append(fact)
    facts.spatial += _fluents(store, graphs, facts.frames)
    for network, asserted in facts.temporal.items():
        nodes = {n for f in asserted for n in (f.source, f.target)}
        if network == "allen" and asserted:
            nodes |= {row["action"].value for row in solutions(store, _ACTIONS, graphs=graphs, prefixes=PREFIXES)}
        facts.times[network] = _times(store, graphs, nodes, network)
    return facts


def labels(store: Store, graphs: list[str], nodes: Iterable[str]) -> dict[str, str]:
    """``rdfs:label`` of the nodes that have one."""
    nodes = sorted(set(nodes))
    if not nodes:
        return {}
    rows = solutions(store, _LABELS.format(nodes=" ".join(iri(n) for n in nodes)), graphs=graphs, prefixes=PREFIXES)
    return {row["node"].value: row["label"].value for row in rows}


def describe(calculus: str, relation: int) -> str:
    """A relation as its symbols: ``tpp|ntpp`` (``∅`` when empty)."""
    return "|".join(named_calculus(calculus).symbols_of(relation)) or "∅"


def _terms(calculus: str, relation: int) -> list[str]:
    return [str(relation_term(f"{calculus}:{s}")) for s in named_calculus(calculus).symbols_of(relation)]


def derived_iri(graph: str, d: Derived) -> str:
    """``<graph>/closure/<16 hex digits>``: stable for the same relation, nodes, time and premises."""
    key = "\n".join([d.calculus, d.source, d.target, str(d.relation), repr(d.begin), repr(d.end), *d.premises])
    return f"{closure_graph(graph)}/{hashlib.sha1(key.encode()).hexdigest()[:16]}"


def _derived_triples(graph: str, derived: Sequence[Derived],
                     frames: dict[float, int]) -> Iterator[tuple[str, str, str]]:
    kinds = (iri(AKG.QualitativeConstraint), iri(AKG.InferredConstraint), INDIVIDUAL)
    for d in derived:
        node = iri(derived_iri(graph, d))
        for kind in kinds:
            yield node, A, kind
        yield node, iri(AKG.constraintSubject), iri(d.source)
        yield node, iri(AKG.constraintObject), iri(d.target)
        for term in _terms(d.calculus, d.relation):
            yield node, iri(AKG.allowsRelation), iri(term)
        for premise in d.premises:
            yield node, iri(PROV.wasDerivedFrom), iri(premise)
        if d.begin is None or d.end is None:  # a relation that holds throughout (both are None then)
            continue
        point = d.begin == d.end
        when = iri(f"{derived_iri(graph, d)}/interval")
        yield node, iri(AKG.appliesAt if point else AKG.appliesIn), when
        yield when, A, iri(AKG.TimePoint if point else AKG.TimeInterval)
        yield when, A, INDIVIDUAL
        yield when, BEGIN, double(d.begin)
        yield when, END, double(d.end)
        if d.begin in frames and d.end in frames:
            yield when, START_FRAME, integer(frames[d.begin])
            yield when, END_FRAME, integer(frames[d.end])


def derived_graph(graph: str, derived: Sequence[Derived], frames: dict[float, int]) -> GraphData:
    """The graph ``<graph>/closure``: every derived relation as an ``akg:InferredConstraint``."""
    return GraphData(str(closure_graph(graph)), lines(_derived_triples(graph, derived, frames)))
