"""The interaction rules: scoped to one graph, idempotent, to a fixpoint, and what they write follows the ABox pattern.

The scene's acceptance figures are in ``test_rules_scene.py``; the KIT figures in ``test_evaluate.py``.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

from activitykg.grounding.abstraction import abstract
from activitykg.grounding.ground import ground_histories
from activitykg.grounding.recording import Entity, Kind, Recording, Source, Space
from activitykg.grounding.scenes import pass_the_cup
from activitykg.kg import rules
from activitykg.kg.named_queries import parse, queries_dir
from activitykg.kg.named_queries import rules as rule_library
from activitykg.kg.pipeline import KG_GROUNDING, Settings, build
from activitykg.kg.populate import populate
from activitykg.kg.store import GraphData, GraphStore
from activitykg.ontology.namespaces import AKG, DUL, OWL, PROV, RDF, RDFS, SOMA, TASKS, RecordingIRIs

PARTICIPANTS = {  # participant property -> (role name, role class), as ontology/README.md has them
    SOMA.isPerformedBy: ("agent", SOMA.AgentRole), SOMA.involvesEffector: ("effector", AKG.EffectorRole),
    AKG.hasPatient: ("patient", SOMA.Patient), AKG.hasRecipient: ("recipient", SOMA.RecipientRole),
    AKG.hasDestination: ("destination", SOMA.Destination), AKG.hasObjectPassedOver: ("passed-over", AKG.PassedOverRole),
}


@pytest.fixture(scope="module")
def scene() -> tuple[GraphStore, str]:
    """The paper's scene, grounded and populated as the pipeline does, with the rules not yet run."""
    recording = pass_the_cup(0)
    iris = RecordingIRIs(recording.id)
    histories = abstract(recording, KG_GROUNDING)
    fluents = ground_histories(histories, KG_GROUNDING)
    store = GraphStore(None)
    store.replace_graphs([GraphData(str(iris.graph), populate(recording, fluents, histories, iris))])
    return store, str(iris.graph)


def fresh(scene: tuple[GraphStore, str]) -> tuple[GraphStore, str]:
    """A private copy of the scene's graph (tests that write must not share a store)."""
    store, graph = scene
    copy = GraphStore(None)
    copy.replace_graphs([GraphData(graph, store.dump(graph))])
    return copy, graph


def objects(store: GraphStore, subject: str, predicate: str) -> set[str]:
    return {row["o"].value for row in store.query(f"SELECT ?o WHERE {{ <{subject}> <{predicate}> ?o }}")}


# -- the library ----------------------------------------------------------------------------------------

def test_every_rule_file_has_a_header_and_declares_only_the_projects_prefixes():
    known = {"akg": str(AKG), "dul": str(DUL), "owl": str(OWL), "prov": str(PROV), "rdfs": str(RDFS),
             "soma": str(SOMA)}
    library = rule_library()
    assert len({r.name for r in library}) == len(library) == len(list((queries_dir() / "rules").glob("*.rq")))
    for rule in library:
        assert rule.name == rule.path.stem and rule.description and rule.order > 0, rule.path
        for prefix, iri in re.findall(r"PREFIX\s+(\w+):\s*<([^>]+)>", rule.text):
            assert known[prefix] == iri, (rule.path, prefix)
    # Every interaction rule makes a task class of the ontology; evidence rules (below 10: grip) type fluents
    # for them, rules that delete (merge) run after all of them and before the completion rules (90+).
    deleting = [r for r in library if r.body.upper().startswith("DELETE")]
    assert [r.name for r in deleting] == ["merge"] and all(80 < r.order < 90 for r in deleting)
    interaction_rules = [r for r in library if 10 <= r.order < 90 and r not in deleting]
    for rule in interaction_rules:
        assert rule.name in TASKS, rule.name
    for rule in (r for r in library if r.order < 10):
        assert "dul:Action" not in rule.body, rule.name
    assert [r.order for r in library] == sorted(r.order for r in library)


def test_scoping_puts_with_after_the_prologue_and_refuses_what_is_no_rule(tmp_path):
    rule = parse("# name: r\n# order: 1\nPREFIX akg: <https://w3id.org/activitykg/ontology#>\n"
                 "INSERT { ?s akg:p 1 } WHERE { ?s a akg:Recording }", path=tmp_path / "r.rq")
    text = rules.scoped(rule, "https://example.org/recording/x")
    assert re.search(r"ontology#>\s*\nWITH <https://example.org/recording/x>\s*\nINSERT", text)
    for body, problem in (("SELECT * WHERE { ?s ?p ?o }", "is not a SPARQL update"),
                          ("INSERT { GRAPH <https://e/g> { ?s ?p ?o } } WHERE { ?s ?p ?o }", "names a graph")):
        with pytest.raises(rules.RuleError, match=rf"{tmp_path / 'q.rq'}: {problem}"):
            rules.scoped(parse(body, path=tmp_path / "q.rq"), "https://e/g")


def test_a_broken_rule_names_its_file(scene, tmp_path):
    store, graph = fresh(scene)
    broken = parse("INSERT { ?s ?p } WHERE { ?s ?p ?o }", path=tmp_path / "broken.rq")
    with pytest.raises(rules.RuleError, match=r"broken.rq: the update is not valid SPARQL"):
        rules.run(store, graph, [broken])


def test_a_rule_that_mints_new_iris_each_time_is_stopped(scene):
    store, graph = fresh(scene)
    restless = parse("PREFIX akg: <https://w3id.org/activitykg/ontology#>\n"
                     "INSERT { ?r akg:sawAgain ?n } WHERE { ?r a akg:Recording BIND (STRUUID() AS ?n) }")
    with pytest.raises(rules.RuleError, match=f"after {rules.MAX_ROUNDS} rounds"):
        rules.run(store, graph, [restless])


# -- running them ------------------------------------------------------------------------------------------

def test_rules_are_idempotent_and_reach_a_fixpoint(scene):
    store, graph = fresh(scene)
    first = rules.run(store, graph)
    assert first.added > 0 and 4 <= first.rounds <= 6  # two stages (merge closes the first), each adding then not
    assert first.per_rule["reach_for"] == 2 and first.per_rule["passing_over"] == 1
    assert set(first.rule_seconds) == {r.name for r in rule_library()}
    triples = store.triples(graph)
    again = rules.run(store, graph)
    assert again.added == 0 and again.rounds == 2 and store.triples(graph) == triples  # one round per stage
    assert again.per_rule == first.per_rule


def test_rules_read_and_write_only_the_graph_they_are_given(scene):
    store, graph = fresh(scene)
    other = graph.replace("seed0", "copy")
    store.replace_graphs([GraphData(other, store.dump(graph).replace(graph.encode(), other.encode()))])
    before = store.triples(other)
    report = rules.run(store, graph)
    assert report.per_rule and store.triples(other) == before
    assert store.triples() == before + store.triples(graph)  # nothing landed in the default graph
    assert not list(store.query(f"SELECT ?a WHERE {{ GRAPH <{graph}> {{ ?a a <{DUL.Action}> }} "
                                f"FILTER(CONTAINS(STR(?a), 'copy')) }}"))


def test_every_interaction_follows_the_abox_pattern(scene):
    store, graph = fresh(scene)
    rules.run(store, graph)
    actions = [row["a"].value for row in store.query(f"SELECT ?a WHERE {{ ?a a <{DUL.Action}> }}")]
    assert len(actions) >= 7
    assert objects(store, graph, DUL.includesAction) == set(actions)
    for action in actions:
        assert re.fullmatch(rf"{re.escape(graph)}/action/[a-z_]+-[0-9a-f]{{16}}", action)
        assert {str(DUL.Action), str(OWL.NamedIndividual)} <= objects(store, action, RDF.type)
        (label,) = objects(store, action, RDFS.label)
        assert "{" not in label
        (task,) = objects(store, action, DUL.executesTask)
        assert task == f"{action}/task" and objects(store, task, RDF.type) & {str(t) for t in TASKS.values()}
        (interval,) = objects(store, action, AKG.occursIn)
        assert objects(store, interval, RDF.type) == {str(AKG.TimeInterval), str(OWL.NamedIndividual)}
        (begin,), (end,) = objects(store, interval, SOMA.hasIntervalBegin), objects(store, interval, SOMA.hasIntervalEnd)
        (first,), (last,) = objects(store, interval, AKG.startFrame), objects(store, interval, AKG.endFrame)
        assert float(begin) < float(end) and int(first) < int(last)
        assert abs(float(begin) - int(first) / 30) < 1e-9 and abs(float(end) - int(last) / 30) < 1e-9
        roles = objects(store, task, DUL.isTaskOf)
        for prop, (name, role_class) in PARTICIPANTS.items():
            participants = objects(store, action, prop)
            role = f"{action}/role/{name}"
            assert (role in roles) == bool(participants), (action, name)
            if participants:
                assert objects(store, role, DUL.classifies) == participants
                assert objects(store, role, RDF.type) == {str(role_class), str(OWL.NamedIndividual)}
        assert len(roles) == sum(bool(objects(store, action, p)) for p in PARTICIPANTS)
        grounds = objects(store, action, PROV.wasDerivedFrom)
        fluents = {g for g in grounds if "/fluent/" in g}
        assert fluents and grounds - fluents <= set(actions), action
        for fluent in fluents:  # every grounding fluent is a fluent of this recording
            assert objects(store, fluent, AKG.hasSubject) and (objects(store, fluent, AKG.holdsIn)
                                                              or objects(store, fluent, AKG.holdsAt))


def test_an_interaction_built_on_others_is_grounded_by_their_fluents(scene):
    store, graph = fresh(scene)
    rules.run(store, graph)
    (passing,) = [row["a"].value for row in store.query(
        f"SELECT ?a WHERE {{ ?a <{DUL.executesTask}>/a <{AKG.PassingOver}> }}")]
    grounds = objects(store, passing, PROV.wasDerivedFrom)
    built_on = {g for g in grounds if "/action/" in g}
    assert {b.split("/action/")[1].split("-")[0] for b in built_on} == {"pick_up", "retreat"}
    assert objects(store, passing, DUL.hasConstituent) == built_on  # KnowRob's sub-actions
    for base in built_on:
        assert {g for g in objects(store, base, PROV.wasDerivedFrom) if "/fluent/" in g} <= grounds


def test_a_user_adds_an_interaction_by_adding_a_rule_file(scene, tmp_path):
    """The worked example of docs/rules.md (drinking), on the scene with the cup held at Person1's mouth."""
    page = (Path(__file__).resolve().parents[2] / "docs" / "rules.md").read_text(encoding="utf-8")
    section = page[page.index("## Adding an interaction"):]
    example = re.search(r"```sparql\n(.*?)```", section, re.S).group(1)
    path = tmp_path / "drink.rq"
    path.write_text(example, encoding="utf-8")
    store, graph = fresh(scene)
    # The default grounding relates no head to objects; here the cup is adjacent to the head from 3.0 s to 3.3 s.
    fluent = f"{graph}/fluent/at-mouth"
    store.update(f"""INSERT DATA {{ GRAPH <{graph}> {{
        <{fluent}> a <{AKG.QDC_adjacent}> ; <{AKG.hasSubject}> <{graph}/entity/cup> ;
            <{AKG.hasObject}> <{graph}/entity/Person1.head> ; <{AKG.holdsIn}> <{fluent}/interval> .
        <{fluent}/interval> <{SOMA.hasIntervalBegin}> 3.0e0 ; <{SOMA.hasIntervalEnd}> 3.3e0 ;
            <{AKG.startFrame}> 90 ; <{AKG.endFrame}> 99 . }} }}""")
    library = sorted([*rule_library(), parse(example, path=path)], key=lambda r: r.order)
    report = rules.run(store, graph, library)
    assert report.per_rule["drink"] == 1
    ((label, first, last),) = [(row["l"].value, row["f"].value, row["e"].value) for row in store.query(
        f"SELECT ?l ?f ?e WHERE {{ ?a <{DUL.executesTask}>/a <{AKG.Drinking}> ; <{RDFS.label}> ?l ; "
        f"<{AKG.occursIn}> [ <{AKG.startFrame}> ?f ; <{AKG.endFrame}> ?e ] }}")]
    assert (label, first, last) == ("Person1 drinks from the cup", "90", "99")


def cutting(tool: str) -> Recording:
    """A hand holds a blade-sized tool above a banana on a board, strokes down on it three times (1–3 s), lifts it."""
    times = np.arange(0, 4, 1 / 30)
    n = len(times)

    def boxes(centre: np.ndarray, size: list[float]) -> np.ndarray:
        return np.stack([centre - np.asarray(size) / 2, centre + np.asarray(size) / 2], axis=1)

    strokes = 0.10 - 0.02 * (1 - np.cos(3 * np.pi * (times - 1)))
    z = np.where(times < 1, 0.16 - 0.06 * times, np.where(times < 3, strokes, 0.10 + 0.06 * (times - 3)))
    blade = np.stack([np.zeros(n), np.zeros(n), z], axis=1)
    still = lambda centre: np.repeat(np.asarray(centre, dtype=float)[None], n, axis=0)  # noqa: E731
    return Recording(f"cutting-with-a-{tool}", times, np.arange(n), (
        Entity("person", Kind.PERSON, "person"),
        Entity("right hand", Kind.HAND, "right hand", parent="person",
               boxes=boxes(blade + np.array([-0.13, 0.0, 0.01]), [0.06, 0.08, 0.06])),
        Entity(tool, Kind.OBJECT, tool, boxes=boxes(blade, [0.2, 0.01, 0.04])),
        Entity("banana", Kind.OBJECT, "banana", boxes=boxes(still([0, 0, 0.04]), [0.18, 0.04, 0.04])),
        Entity("board", Kind.OBJECT, "cutting board", boxes=boxes(still([0, 0, 0.01]), [0.3, 0.2, 0.02])),
    ), Space(3, "m", "+z", "world"), Source(None, "synthetic", "boxes", 30.0))


def test_a_knife_stroking_down_on_a_banana_cuts_it_and_a_whisk_does_not():
    built = build(cutting("knife"), Settings(classifier="none"))
    store = GraphStore(None)
    store.replace_graphs(built.graphs[:1])
    ((label, begin, end),) = [(r["l"].value, float(r["b"].value), float(r["e"].value)) for r in store.query(
        f"SELECT ?l ?b ?e WHERE {{ ?a <{DUL.executesTask}>/a <{AKG.Cutting}> ; <{RDFS.label}> ?l ; <{AKG.occursIn}> "
        f"[ <{SOMA.hasIntervalBegin}> ?b ; <{SOMA.hasIntervalEnd}> ?e ] }}")]
    assert label == "person cuts the banana with the knife"
    assert 0.9 <= begin <= 1.3 and 2.8 <= end <= 3.1  # the blade is on the banana from 1 s to 3 s
    assert "cut" not in build(cutting("whisk"), Settings(classifier="none")).interactions
