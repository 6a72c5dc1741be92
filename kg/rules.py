"""Interactions from declarative rules: the SPARQL updates of ``queries/rules/`` run inside one recording's graph.

Each rule file is one SPARQL 1.1 ``INSERT { … } WHERE { … }`` with a header (``# name:``,
``# description:``, ``# order:``; see :mod:`activitykg.kg.named_queries`). :func:`run` evaluates the rules of
:func:`activitykg.kg.named_queries.rules` in their stated order, each scoped to the one graph by a ``WITH <graph>``
clause placed after the rule's prologue (the ``PREFIX`` lines) — so a rule reads and writes only
that recording, which keeps its joins small (an Allen join across every graph of a large store is
two orders of magnitude slower than inside one) — and repeats the sequence until a round
adds no triple: a fixpoint, so rules may build on what later rules derive.

Rules are idempotent because they mint every IRI from their grounding (the action of an
interaction is ``<recording>/action/<label>-<hash of the grounding fluents' IRIs>``, its task,
interval and roles lie below it), never from blank nodes or the clock: a rule that runs again
inserts triples that are already there. A rule set that keeps adding triples round after round
is stopped after :data:`MAX_ROUNDS` with an error naming the rules that still add.

A rule that deletes (``DELETE { … } INSERT { … } WHERE { … }``, such as ``merge``, which makes the
overlapping stirs or pours of one hand one) cannot take part in a fixpoint: the rules it runs after would
derive again what it deletes. So it closes a *stage*: the rules before it run to their fixpoint, it runs
once, and the rules after it start from its result. Running the rules again still changes nothing, as long
as what the deleting rule inserts is made from the same grounding.
"""

from __future__ import annotations

import re
import time
from collections.abc import Sequence
from dataclasses import dataclass, field

from activitykg.errors import ActivityKGError
from activitykg.kg.named_queries import NamedQuery
from activitykg.kg.named_queries import rules as rule_library
from activitykg.kg.store import GraphStore, StoreError, solutions
from activitykg.ontology.iris import DUL, RDF, TASKS

#: Rounds after which a rule set that still adds triples is a bug in a rule (a chain of rules
#: building on each other needs one round per link, plus one that adds nothing).
MAX_ROUNDS = 10

#: The prologue of a SPARQL text: comments, ``PREFIX`` and ``BASE`` declarations.
_NAMES_A_GRAPH = re.compile(r"\b(WITH|GRAPH|USING)\b", re.IGNORECASE)

#: Interaction label of each task class: its first label in :data:`activitykg.ontology.namespaces.TASKS` (``pick_up``,
#: not ``pick``), so the reversed pass lets the first overwrite the others.
_LABELS: dict[str, str] = {str(task): label for label, task in reversed(TASKS.items())}


class RuleError(ActivityKGError):
    """A rule is no SPARQL update that can be scoped to a graph, fails to run, or the rules reach no fixpoint."""


@dataclass
class RulesReport:
    """What one :func:`run` derived and what it took.

    ``per_rule`` counts the interactions in the graph per interaction label (``reach_for``, …)
    after the run; an action a later rule refines (a pass found to carry its object over
    something) counts for both labels. ``added`` is the number of triples the run added (0 when
    the rules had run on the graph before), ``rule_seconds`` the time of each rule summed over the
    rounds.
    """

    per_rule: dict[str, int]
    rounds: int
    seconds: float
    added: int
    rule_seconds: dict[str, float] = field(default_factory=dict)


def scoped(rule: NamedQuery, graph: str) -> str:
    """The rule's text with ``WITH <graph>`` after its prologue, so it reads and writes only that graph."""
    where = rule.path or rule.name
    body = rule.body
    prologue = len(rule.text) - len(body)
    if not re.match(r"(INSERT|DELETE)\b", body, re.IGNORECASE):
        raise RuleError(f"{where}: is not a SPARQL update (a rule is one INSERT {{ … }} WHERE {{ … }})")
    if _NAMES_A_GRAPH.search(re.sub(r"#[^\n]*|\"[^\"\n]*\"|<[^>\s]*>|[?$]\w+", "", body)):
        raise RuleError(f"{where}: names a graph (WITH, GRAPH or USING); rules run inside the recording's graph, "
                        "which activitykg chooses")
    return f"{rule.text[:prologue]}\nWITH <{graph}>\n{body}"


def run(store: GraphStore, graph: str, rules: Sequence[NamedQuery] | None = None) -> RulesReport:
    """Run the interaction rules (by default :func:`activitykg.kg.named_queries.rules`) on one graph of
    ``store``: each stage of them to its fixpoint, and each rule that deletes once, between the stages."""
    rules = rule_library() if rules is None else list(rules)
    texts = [(rule, scoped(rule, graph)) for rule in rules]
    start = time.perf_counter()
    rule_seconds = {rule.name: 0.0 for rule in rules}
    before = store.triples(graph)
    rounds = 0
    stage: list[tuple[NamedQuery, str]] = []
    for rule, text in texts:
        if _deletes(rule):
            rounds += _fixpoint(store, graph, stage, rule_seconds)
            _apply(store, rule, text, rule_seconds)
            stage = []
        else:
            stage.append((rule, text))
    rounds += _fixpoint(store, graph, stage, rule_seconds)
    return RulesReport(interactions(store, graph), rounds, time.perf_counter() - start,
                       store.triples(graph) - before, rule_seconds)


def _deletes(rule: NamedQuery) -> bool:
    """Whether the rule deletes (``DELETE … INSERT … WHERE``): such a rule closes a stage of the rules."""
    return re.match(r"DELETE\b", rule.body, re.IGNORECASE) is not None


def _fixpoint(store: GraphStore, graph: str, stage: Sequence[tuple[NamedQuery, str]],
              rule_seconds: dict[str, float]) -> int:
    """Run a stage of inserting rules, in order, round after round until a round adds nothing; the rounds."""
    count, rounds = store.triples(graph), 0
    while stage:
        rounds += 1
        for rule, text in stage:
            _apply(store, rule, text, rule_seconds)
        now = store.triples(graph)
        if now == count:
            break
        count = now
        if rounds == MAX_ROUNDS:
            raise RuleError(f"the rules still add triples after {MAX_ROUNDS} rounds on {graph}: a rule mints new "
                            "IRIs each time it runs (use IRIs made from the grounding, never BNODE(), UUID() "
                            "or NOW())")
    return rounds


def _apply(store: GraphStore, rule: NamedQuery, text: str, rule_seconds: dict[str, float]) -> None:
    tick = time.perf_counter()
    try:
        store.update(text)
    except StoreError as err:
        raise RuleError(f"{rule.path or rule.name}: {err}") from None
    rule_seconds[rule.name] += time.perf_counter() - tick


def interactions(store: GraphStore, graph: str) -> dict[str, int]:
    """Interactions in one graph per interaction label (a task class's label of :data:`TASKS`)."""
    rows = solutions(store, f"""
        SELECT ?class (COUNT(DISTINCT ?action) AS ?n) WHERE {{
          GRAPH <{graph}> {{ ?action <{RDF.type}> <{DUL.Action}> ; <{DUL.executesTask}> ?task .
                             ?task <{RDF.type}> ?class }}
        }} GROUP BY ?class""")
    counts = {_LABELS[row["class"].value]: int(row["n"].value) for row in rows if row["class"].value in _LABELS}
    return dict(sorted(counts.items()))
