"""Abduction where the sensor is blind: a handover with a hypothesised object (``queries/rules/handover.rq``).

NTU RGB+D has skeletons but no objects. On ``S001C001P001R001A056`` ("giving something to other
person") the knowledge graph holds exactly one handover, between the two people, of an
``akg:HypothesisedObject`` — through ``activitykg build``, ``query interactions`` and ``explain``,
with its class and provenance in the graph, and consistent with DUL + SOMA under HermiT. The
single-person clips A005 (drop) and A006 (pick up) hold none. Who gives is checked against the
skeletons themselves: the giver is the person whose hands reach out towards the other.

Recordings not in ``../shared`` (:mod:`tests.kg.two_people`, the two people of A056 with scripted
arms and sensor jitter): a handover in either direction is found with its giver, hand and time; a
handshake and a high five are not, nor are hands that pass by each other. The generated
pass-the-cup scene without its cup is the pass abduced; with its cup, the observed pass explains
the hands and nothing is abduced.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from rdflib import Graph, URIRef

from activitykg.grounding.readers import read
from activitykg.grounding.recording import Recording
from activitykg.grounding.scenes import pass_the_cup
from activitykg.kg.cli import main
from activitykg.kg.locations import open_store
from activitykg.kg.pipeline import Built, Settings, build
from activitykg.kg.store import GraphStore
from activitykg.ontology import hermit, merged
from activitykg.ontology.namespaces import AKG, DUL, PROV, RDF, RDFS, SOMA, RecordingIRIs, inferred_graph
from activitykg.skeletons import joint_index
from tests import shared
from tests.kg import two_people

A056, A005, A006 = (f"S001C001P001R001{a}" for a in ("A056", "A005", "A006"))
#: Boundaries within 0.2 s (six frames at 30 Hz), as the scene's interactions are scored.
TOLERANCE = 0.2 + 1e-6
PREFIXES = f"""PREFIX akg: <{AKG}> PREFIX dul: <{DUL}> PREFIX prov: <{PROV}> PREFIX rdfs: <{RDFS}>
PREFIX soma: <{SOMA}>"""
#: Each abduced handover: giver, recipient, hands, time.
HANDOVERS = PREFIXES + """
SELECT ?action ?giver ?recipient (GROUP_CONCAT(?handName; separator=" ") AS ?hands) ?begin ?end WHERE {
  ?action akg:hasPatient ?object ; akg:hasRecipient/rdfs:label ?recipient ; soma:isPerformedBy/rdfs:label ?giver ;
      soma:involvesEffector/rdfs:label ?handName ; akg:occursIn [ soma:hasIntervalBegin ?begin ; soma:hasIntervalEnd ?end ] .
  ?object a akg:HypothesisedObject .
} GROUP BY ?action ?giver ?recipient ?begin ?end"""


@pytest.fixture(scope="module")
def ntu_store(tmp_path_factory, ntu_dir) -> str:
    """The three NTU clips built by ``activitykg build FOLDER --store`` into one store on disk."""
    store = str(tmp_path_factory.mktemp("ntu") / "kg")
    with pytest.raises(SystemExit) as exited:
        main(["build", str(ntu_dir), "--store", store])
    assert exited.value.code == 0
    return store


def interactions(cli, store: str, recording: str) -> list[dict[str, str]]:
    code, out, err = cli("query", "interactions", "--store", store, "--format", "json", "--param",
                         f"recording={recording}")
    assert code == 0, err
    return [{k: v["value"] for k, v in row.items()} for row in json.loads(out)["results"]["bindings"]]


def select(store, query: str, graph: str) -> list[dict[str, str]]:
    """The solutions of ``query`` on one recording's graph, as dicts of lexical values."""
    solutions = store.query(query, graphs=[graph])
    names = [variable.value for variable in solutions.variables]
    return [{name: row[name].value for name in names if row[name] is not None} for row in solutions]


def test_a056_is_one_handover_between_the_two_people_of_a_hypothesised_object(cli, ntu_store):
    rows = interactions(cli, ntu_store, A056)
    assert {row["interaction"] for row in rows} and all(row["task"] == str(AKG.Passing) for row in rows)
    (action,) = {row["interaction"] for row in rows}  # one row per hand: both of the giver's hands gave
    assert {row["effector"] for row in rows} == {"person_2.left_hand", "person_2.right_hand"}
    assert {(row["agent"], row["patient"], row["label"]) for row in rows} == {
        ("person_2", "hypothesised object", "person_2 passes the hypothesised object to person_1")}
    code, out, err = cli("explain", action, "--store", ntu_store)
    assert code == 0, err
    assert "person_2 passes the hypothesised object to person_1" in out and "akg:Passing" in out
    assert "akg:AbducedInteraction" in out  # what the reasoner (rl, by default) classified it as
    assert "hypothesised object" in out and "person_1" in out and "akg:Motion_approaching" in out
    assert "akg:Motion_receding" in out and "akg:QDC_near" in out and "akg:Motion_moving-down" in out


def test_the_single_person_clips_hold_no_handover(cli, ntu_store):
    for clip in (A005, A006):
        assert [row for row in interactions(cli, ntu_store, clip) if row.get("patient") == "hypothesised object"] == []
    with open_store(ntu_store, read_only=True) as store:
        for clip in (A005, A006):
            graph = str(RecordingIRIs(clip).graph)
            assert select(store, PREFIXES + "SELECT ?o WHERE { ?o a akg:HypothesisedObject }", graph) == []
            assert select(store, PREFIXES + "SELECT ?t WHERE { ?t a akg:Passing }", graph) == []


def test_the_giver_is_the_one_whose_hands_reach_out_to_the_other(ntu_dir, ntu_store):
    """From the skeletons, not the graph: how far each person's hands come out towards the other
    (along the line between their spines), at most; the giver reaches out, the recipient barely."""
    people = read(ntu_dir / f"{A056}.skeleton").entities
    spine, hands = joint_index("kinect_v2", "SpineMid"), [joint_index("kinect_v2", h) for h in ("HandLeft", "HandRight")]
    reach, apart = {}, 0.0
    for me, other in ((0, 1), (1, 0)):
        towards = people[other].points[:, spine] - people[me].points[:, spine]
        apart = float(np.median(np.linalg.norm(towards, axis=1)))
        towards /= np.linalg.norm(towards, axis=1, keepdims=True)
        out = np.einsum("thd,td->th", people[me].points[:, hands] - people[me].points[:, spine, None], towards)
        reach[people[me].id] = float(out.max())
    giver, recipient = max(reach, key=reach.__getitem__), min(reach, key=reach.__getitem__)
    with open_store(ntu_store, read_only=True) as store:
        (found,) = select(store, HANDOVERS, str(RecordingIRIs(A056).graph))
    assert (found["giver"], found["recipient"]) == (giver, recipient)
    # The giver's hands come out past half-way between the two (where people hand over), the
    # recipient's stay on its own side.
    assert reach[giver] > apart / 2 > reach[recipient]
    assert 0.0 < float(found["begin"]) < float(found["end"]) < people[0].points.shape[0] / 30.0


def test_the_hypothesis_is_marked_and_grounded_in_the_graph(ntu_store):
    """The object is an akg:HypothesisedObject (a dul:PhysicalObject, no tracked akg:Entity); it and
    the handover are akg:wasAbducedFrom — and prov:wasDerivedFrom — fluents between the giver's hands
    and the recipient's; a query keeps or drops hypotheses by that mark."""
    graph = str(RecordingIRIs(A056).graph)
    with open_store(ntu_store, read_only=True) as store:
        (found,) = select(store, HANDOVERS, graph)
        action = found["action"]
        (thing,) = select(store, PREFIXES + f"SELECT ?o ?label WHERE {{ <{action}> akg:hasPatient ?o . ?o rdfs:label ?label }}",
                          graph)
        assert thing["label"] == "hypothesised object"
        types = {row["c"] for row in select(store, f"SELECT ?c WHERE {{ <{thing['o']}> a ?c }}", graph)}
        assert str(AKG.HypothesisedObject) in types and str(AKG.Entity) not in types
        for node in (action, thing["o"]):
            abduced = {row["f"] for row in select(store, PREFIXES + f"SELECT ?f WHERE {{ <{node}> akg:wasAbducedFrom ?f }}",
                                                  graph)}
            derived = {row["f"] for row in select(store, PREFIXES + f"SELECT ?f WHERE {{ <{node}> prov:wasDerivedFrom ?f }}",
                                                  graph)}
            assert len(abduced) >= 4 and abduced <= derived
            grounds = select(store, PREFIXES + f"""
                SELECT ?f ?subject ?object WHERE {{
                  <{node}> akg:wasAbducedFrom ?f . ?f akg:holdsIn ?t ; akg:hasSubject/rdfs:label ?subject .
                  OPTIONAL {{ ?f akg:hasObject/rdfs:label ?object }} }}""", graph)
            assert {row["f"] for row in grounds} == abduced  # every one a fluent
            assert {row["subject"] for row in grounds} <= {"person_2.left_hand", "person_2.right_hand"}
            assert {row["object"] for row in grounds if "object" in row} <= {"person_1.left_hand", "person_1.right_hand"}
        every = PREFIXES + "SELECT DISTINCT ?a WHERE { ?a a dul:Action ; dul:executesTask/a akg:Passing }"
        observed = every[:-1] + " FILTER NOT EXISTS { ?a akg:wasAbducedFrom ?evidence } }"
        assert len(select(store, every, graph)) == 1 and select(store, observed, graph) == []
        classified = select(store, PREFIXES + "SELECT ?a WHERE { ?a a akg:AbducedInteraction }", str(inferred_graph(graph)))
        assert [row["a"] for row in classified] == [action]


@pytest.mark.shared
def test_hermit_finds_the_abduced_handover_consistent_with_dul_and_soma(ntu_store):
    """The handover's individuals (action, task, roles, time, hypothesised object, the people and
    their hands, the fluents it was abduced from and their times) with the ontology and DUL + SOMA +
    SOMA-HOME: the pattern (an action executing a task, a hypothesised dul:PhysicalObject as its
    patient) is one SOMA accepts."""
    try:
        soma = shared.soma()
    except shared.SharedDataMissing as missing:
        pytest.skip(str(missing))
    graph = str(RecordingIRIs(A056).graph)
    with open_store(ntu_store, read_only=True) as store:
        (found,) = select(store, HANDOVERS, graph)
        recording = Graph().parse(data=store.dump(graph).decode(), format="nt")
    action = URIRef(found["action"])
    near = {action} | {o for o in recording.objects(action, None) if isinstance(o, URIRef)}
    links = (AKG.holdsIn, DUL.isTaskOf, AKG.isBodyPartOf, AKG.hasSubject, AKG.hasObject)
    near |= {o for n in set(near) for link in links for o in recording.objects(n, link)}
    handover = Graph()
    for node in near:
        handover += ((node, p, o) for p, o in recording.predicate_objects(node) if p != AKG.hasSpaceTimeHistory)
    assert (None, RDF.type, AKG.HypothesisedObject) in handover and (None, RDF.type, SOMA.Patient) in handover
    assert hermit.is_consistent(soma + merged() + handover)


# -- generated recordings (tests/kg/two_people.py) ------------------------------------------------------

@pytest.fixture(scope="module")
def pair(ntu_dir) -> two_people.Pair:
    return two_people.a056_pair(ntu_dir)


def abduced(recording: Recording) -> tuple[list[dict[str, str]], Built]:
    """The abduced handovers of a recording built by the pipeline (no classifier: rules only)."""
    built = build(recording, Settings(classifier="none"))
    store = GraphStore(None)
    store.replace_graphs(built.graphs[:1])
    return select(store, HANDOVERS, built.graph), built


@pytest.mark.parametrize("seed", range(4))
@pytest.mark.parametrize("giver", [0, 1], ids=["person_1-gives", "person_2-gives"])
def test_a_generated_handover_is_found_with_its_giver_hand_and_time(pair, giver, seed):
    found, _ = abduced(two_people.handover(pair, giver=giver, seed=seed))
    (one,) = found
    name, other = f"person_{giver + 1}", f"person_{2 - giver}"
    assert (one["giver"], one["recipient"], one["hands"]) == (name, other, f"{name}.right_hand")
    script = two_people.HANDOVER
    assert abs(float(one["begin"]) - script.reach) <= TOLERANCE and abs(float(one["end"]) - script.release) <= TOLERANCE


def palms_touch(built: Built) -> bool:
    """Whether the grounding saw the two right hands in contact (RCC-8 connected) at all."""
    contact = built.fluent_table.select("rcc8:c", "person_1.right_hand", "person_2.right_hand")
    return len(contact) > 0


@pytest.mark.parametrize("seed", range(4))
def test_a_handshake_is_no_handover(pair, seed):
    found, built = abduced(two_people.handshake(pair, seed=seed))
    assert palms_touch(built)  # the palms' contact is what tells it from a handover
    assert found == []


@pytest.mark.parametrize("swing", [0.4, 1.0], ids=["fast", "slow"])
@pytest.mark.parametrize("seed", range(4))
def test_a_high_five_is_no_handover(pair, swing, seed):
    """A fast clap's contact is too short to be a fluent (under fluents.min_duration): the hands that
    bounce off each other tell it from a handover; a slow one's contact is seen."""
    found, built = abduced(two_people.high_five(pair, swing=swing, seed=seed))
    assert palms_touch(built) == (swing > 0.5)
    assert found == []


@pytest.mark.xfail(strict=True, reason="known limit (docs/abduction.md): one person clapping with the hands held "
                   "out towards another looks like a two-handed handover to the hand-hand relations — the claps "
                   "(2.5 Hz) are faster than the 0.5 s motion smoothing window and A056's giver reaches no farther")
def test_one_person_clapping_before_another_is_no_handover(pair):
    found, _ = abduced(two_people.clapping(pair))
    assert found == []


def _without_the_cup(recording: Recording) -> Recording:
    return Recording(f"{recording.id}-no-cup", recording.times, recording.frames,
                     tuple(e for e in recording.entities if e.id != "cup"), recording.space, recording.source)


@pytest.mark.parametrize("seed", [0, 1, 3, 4])
def test_the_scene_without_its_cup_is_the_pass_abduced(seed):
    recording = pass_the_cup(seed)
    (truth,) = [s for s in recording.ground_truth.segments if s.label == "passing_over"]
    found, _ = abduced(_without_the_cup(recording))
    (one,) = found
    assert (one["giver"], one["recipient"], one["hands"]) == ("Person1", "Person2", truth.actor)
    rate = recording.source.rate
    begin, end = float(one["begin"]), float(one["end"])
    assert abs(end - truth.end_frame / rate) <= TOLERANCE  # the release
    # It begins once the giver's hand heads for the recipient's, during the true pass (its carry).
    assert truth.start_frame / rate <= begin < end


def test_with_its_cup_the_observed_pass_leaves_nothing_to_abduce():
    found, built = abduced(pass_the_cup(0))
    assert found == [] and built.interactions["pass"] == 1
