"""The merge rule: overlapping stirs (pours) of one hand, patient and destination become one, over the union of
their times, derived from everything they were; the rule closes a stage, and running the rules again changes nothing."""

from __future__ import annotations

import pytest

from activitykg.kg import rules
from activitykg.kg.named_queries import parse
from activitykg.kg.named_queries import rules as rule_library
from activitykg.kg.store import GraphData, GraphStore, solutions
from activitykg.ontology.namespaces import AKG, DUL, PROV, RDF, SOMA

GRAPH = "https://e/recording/g"
MERGE = next(r for r in rule_library() if r.name == "merge")


def _action(name: str, task: str, hand: str, begin: float, end: float, patient: str = "whisk") -> str:
    """N-Triples of one action as the stir and pour rules state it, derived from a fluent named after it."""
    a, e = f"<{GRAPH}/action/{name}>", f"<{GRAPH}/entity/"
    return "\n".join([
        f"{a} <{RDF.type}> <{DUL.Action}> .", f"{a} <{DUL.executesTask}> <{GRAPH}/action/{name}/task> .",
        f"<{GRAPH}/action/{name}/task> <{RDF.type}> <{task}> .", f"{a} <{AKG.occursIn}> <{GRAPH}/action/{name}/i> .",
        f'<{GRAPH}/action/{name}/i> <{SOMA.hasIntervalBegin}> "{begin}"^^<http://www.w3.org/2001/XMLSchema#double> .',
        f'<{GRAPH}/action/{name}/i> <{SOMA.hasIntervalEnd}> "{end}"^^<http://www.w3.org/2001/XMLSchema#double> .',
        f"{a} <{SOMA.involvesEffector}> {e}{hand}> .", f"{a} <{AKG.hasPatient}> {e}{patient}> .",
        f"{a} <{AKG.hasDestination}> {e}bowl> .", f"{a} <{PROV.wasDerivedFrom}> <{GRAPH}/fluent/{name}> .", ""])


@pytest.fixture
def store() -> GraphStore:
    stirs = [("a", "right", 0, 5), ("b", "right", 4, 9), ("c", "right", 8, 12),  # a chain: one stir, 0-12 s
             ("d", "right", 20, 25), ("e", "right", 25, 30),  # touching, not overlapping: two
             ("f", "left", 1, 3)]  # the other hand: its own
    data = "".join(_action(n, str(AKG.Stirring), hand, b, e) for n, hand, b, e in stirs)
    data += _action("g", str(AKG.Pouring), "right", 2, 6, patient="bottle")  # another task: untouched by the stirs
    data += f"<{GRAPH}> <{RDF.type}> <{AKG.Recording}> .\n"
    s = GraphStore(None)
    s.replace_graphs([GraphData(GRAPH, data.encode())])
    return s


def _actions(store: GraphStore) -> list[tuple[str, str, float, float, frozenset[str]]]:
    rows = solutions(store, f"""
        SELECT ?class ?hand ?begin ?end (GROUP_CONCAT(STR(?f); separator=" ") AS ?from) WHERE {{ GRAPH <{GRAPH}> {{
          ?a a <{DUL.Action}> ; <{DUL.executesTask}>/a ?class ; <{SOMA.involvesEffector}> ?hand ;
              <{AKG.occursIn}> [ <{SOMA.hasIntervalBegin}> ?begin ; <{SOMA.hasIntervalEnd}> ?end ] ;
              <{PROV.wasDerivedFrom}> ?f }} }}
        GROUP BY ?a ?class ?hand ?begin ?end ORDER BY ?class ?hand ?begin""")
    return [(r["class"].value.rsplit("#")[-1], r["hand"].value.rsplit("/")[-1], float(r["begin"].value),
             float(r["end"].value), frozenset(f.rsplit("/")[-1] for f in r["from"].value.split())) for r in rows]


def test_overlapping_stirs_of_one_hand_become_one_over_their_union(store):
    rules.run(store, GRAPH, [MERGE])
    assert _actions(store) == [
        ("Pouring", "right", 2.0, 6.0, frozenset("g")),
        ("Stirring", "left", 1.0, 3.0, frozenset("f")),
        ("Stirring", "right", 0.0, 12.0, frozenset("abc")),
        ("Stirring", "right", 20.0, 25.0, frozenset("d")),
        ("Stirring", "right", 25.0, 30.0, frozenset("e")),
    ]
    intervals = solutions(store, f"SELECT ?i (COUNT(?b) AS ?n) WHERE {{ GRAPH <{GRAPH}> {{ ?i <{SOMA.hasIntervalBegin}> ?b }} }}"
                                 " GROUP BY ?i")
    assert all(int(r["n"].value) == 1 for r in intervals)  # what was merged is gone: no second begin anywhere


def test_merging_again_changes_nothing(store):
    rules.run(store, GRAPH, [MERGE])
    once = sorted(store.dump(GRAPH).splitlines())
    report = rules.run(store, GRAPH, [MERGE])
    assert report.added == 0 and sorted(store.dump(GRAPH).splitlines()) == once


def test_a_deleting_rule_closes_a_stage(store):
    """A rule after ``merge`` sees the merged stirs (four, not six); each stage runs to its own fixpoint."""
    later = parse("# name: count\n# order: 90\n"
                  f"INSERT {{ ?r <https://e/stirsSeen> ?n }} WHERE {{ ?r a <{AKG.Recording}> . "
                  f"{{ SELECT (COUNT(?a) AS ?n) WHERE {{ ?a <{DUL.executesTask}>/a <{AKG.Stirring}> }} }} }}")
    report = rules.run(store, GRAPH, [MERGE, later])
    seen = solutions(store, f"SELECT ?n WHERE {{ GRAPH <{GRAPH}> {{ ?r <https://e/stirsSeen> ?n }} }}")
    assert [int(r["n"].value) for r in seen] == [4] and report.rounds == 2  # the count's stage: adds, then not
