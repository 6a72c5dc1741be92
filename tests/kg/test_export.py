"""`activitykg export`: the NEEM translation KnowRob needs, the as-stored formats, and the tf stream."""

from __future__ import annotations

import json

import numpy as np
import pytest
from rdflib import Graph, URIRef

from activitykg.grounding.abstraction import abstract
from activitykg.grounding.ground import ground_histories
from activitykg.grounding.readers import native
from activitykg.grounding.scenes import pass_the_cup
from activitykg.kg.export import SOMA_HOME_CLASSES, export, select_graphs, tf_documents
from activitykg.kg.pipeline import KG_GROUNDING
from activitykg.kg.populate import populate
from activitykg.kg.store import GraphData, GraphStore
from activitykg.ontology import merged
from activitykg.ontology.namespaces import (
    AKG,
    DUL,
    DUL_ONTOLOGY,
    ONTOLOGY,
    OWL,
    PROV,
    RDF,
    SOMA,
    SOMA_HOME_ONTOLOGY,
    SOMA_ONTOLOGY,
    XSD,
    RecordingIRIs,
)
from tests import shared
from tests.support import example_graphs

CUP_GRAPH = "https://w3id.org/activitykg/recording/pass-the-cup-full-over"
PICK_UP, PASS = URIRef(f"{CUP_GRAPH}/action/2"), URIRef(f"{CUP_GRAPH}/action/3")


@pytest.fixture(scope="module")
def store() -> GraphStore:
    """The example recordings; the pass is built on the pick-up (as the rules derive composite interactions)."""
    store = GraphStore(None)
    store.replace_graphs(example_graphs())
    store.update(f"INSERT DATA {{ GRAPH <{CUP_GRAPH}> {{ <{PASS}> <{PROV.wasDerivedFrom}> <{PICK_UP}> ; "
                 f"<{DUL.hasConstituent}> <{PICK_UP}> }} }}")
    return store


@pytest.fixture(scope="module")
def neem(store) -> Graph:
    return Graph().parse(data=export(store, [CUP_GRAPH], "neem").data, format="xml")


def test_neem_header_imports_soma_dul_and_the_ontology(neem):
    (document,) = neem.subjects(RDF.type, OWL.Ontology)
    assert set(neem.objects(document, OWL.imports)) == {ONTOLOGY, SOMA_ONTOLOGY, DUL_ONTOLOGY, SOMA_HOME_ONTOLOGY}
    assert (document, PROV.wasDerivedFrom, URIRef(CUP_GRAPH)) in neem


def test_neem_episode_includes_actions_agents_and_objects(neem):
    episode = URIRef(CUP_GRAPH)
    assert (episode, RDF.type, SOMA.Episode) in neem
    actions = set(neem.subjects(RDF.type, DUL.Action))
    assert len(actions) == 4 and set(neem.objects(episode, DUL.includesAction)) == actions
    people = {URIRef(f"{CUP_GRAPH}/entity/Person1"), URIRef(f"{CUP_GRAPH}/entity/Person2")}
    assert set(neem.objects(episode, DUL.includesAgent)) == people
    assert URIRef(f"{CUP_GRAPH}/entity/cup") in set(neem.objects(episode, DUL.includesObject))


def test_neem_actions_in_knowrobs_pattern(neem):
    for action in neem.subjects(RDF.type, DUL.Action):
        (interval,) = neem.objects(action, DUL.hasTimeInterval)
        assert (interval, RDF.type, DUL.TimeInterval) in neem
        begin, end = neem.value(interval, SOMA.hasIntervalBegin), neem.value(interval, SOMA.hasIntervalEnd)
        assert begin.datatype == end.datatype == XSD.double and begin.toPython() < end.toPython()
        (task,) = neem.objects(action, DUL.executesTask)
        assert any(str(c).startswith(str(SOMA)) for c in neem.objects(task, RDF.type))  # SOMA's task class
        participants = set(neem.objects(action, DUL.hasParticipant))
        assert neem.value(action, SOMA.isPerformedBy) in participants
        roles = set(neem.objects(task, DUL.isTaskOf))
        for participant in participants:
            assert any((role, DUL.classifies, participant) in neem for role in roles), participant
    assert (PASS, DUL.hasConstituent, PICK_UP) in neem
    pick_up_task = neem.value(PICK_UP, DUL.executesTask)
    assert {(pick_up_task, RDF.type, AKG.PickingUp), (pick_up_task, RDF.type, SOMA.PickingUp)} <= set(neem)


def test_neem_fluents_are_states_and_histories_are_left_to_tf(store, neem):
    fluent = URIRef(f"{CUP_GRAPH}/fluent/2")
    assert {(fluent, RDF.type, SOMA.State), (fluent, RDF.type, AKG.RCC8_ec)} <= set(neem)
    assert set(neem.objects(fluent, DUL.hasParticipant)) == {URIRef(f"{CUP_GRAPH}/entity/Person1.right_hand"),
                                                             URIRef(f"{CUP_GRAPH}/entity/cup")}
    assert neem.value(fluent, DUL.hasTimeInterval) is not None
    assert not list(neem.subjects(RDF.type, AKG.Keyframe))
    assert bool(store.query(f"ASK {{ GRAPH <{CUP_GRAPH}> {{ ?k a <{AKG.Keyframe}> }} }}"))


@pytest.mark.parametrize(("format", "syntax"), [("owl", "xml"), ("ttl", "turtle"), ("jsonld", "json-ld")])
def test_as_stored_formats_keep_every_triple(store, format, syntax):
    graphs = select_graphs(store, None)
    result = export(store, graphs, format)
    parsed = Graph().parse(data=result.data, format=syntax)
    (document,) = parsed.subjects(RDF.type, OWL.Ontology)
    assert set(parsed.objects(document, OWL.imports)) == {ONTOLOGY}
    stored = sum(store.triples(g) for g in graphs)
    assert len(parsed) == result.triples == stored + len(list(parsed.triples((document, None, None))))


@pytest.mark.shared
def test_soma_home_classes_are_those_only_soma_home_declares():
    folder = shared.require(shared.SOMA)
    soma, home = Graph().parse(folder / "SOMA.owl", format="xml"), Graph().parse(folder / "SOMA-HOME.owl", format="xml")
    declared_in_soma = set(soma.subjects(RDF.type, OWL.Class))
    assert all(c in set(home.subjects(RDF.type, OWL.Class)) and c not in declared_in_soma for c in SOMA_HOME_CLASSES)
    used = {c for c in merged().objects(None, None) if isinstance(c, URIRef) and c in SOMA}
    used_classes = {c for c in used if (c, RDF.type, OWL.Class) in home or c in declared_in_soma}
    assert used_classes - declared_in_soma <= SOMA_HOME_CLASSES


@pytest.fixture(scope="module")
def scene():
    return pass_the_cup(0)


def test_tf_documents_are_the_poses_of_every_entity(scene):
    graph = str(RecordingIRIs(scene.id).graph)
    documents = list(tf_documents(scene, graph, KG_GROUNDING))
    histories = abstract(scene, KG_GROUNDING)
    observed = np.isfinite(histories.points).all(axis=-1)
    assert len(documents) == int(observed.sum())
    first = documents[0]
    assert set(first) == {"header", "child_frame_id", "transform", "__recorded", "__topic"}
    assert first["header"]["frame_id"] == scene.space.frame and first["header"]["stamp"]["$date"].endswith("Z")
    frames = {d["child_frame_id"] for d in documents}
    iris = RecordingIRIs(scene.id)
    assert frames == {str(iris.entity(e)).rsplit("/", 1)[1] for e, seen in zip(histories.ids, observed.any(axis=0), strict=True)
                      if seen}
    for d in documents[:: max(1, len(documents) // 200)]:
        q = d["transform"]["rotation"]
        assert abs(np.linalg.norm([q["x"], q["y"], q["z"], q["w"]]) - 1) < 1e-6
    t, i = np.argwhere(observed)[len(documents) // 2]
    middle = documents[len(documents) // 2]
    position = middle["transform"]["translation"]
    assert np.allclose([position["x"], position["y"], position["z"]], histories.points[t, i])
    assert middle["child_frame_id"] == str(iris.entity(histories.ids[i])).rsplit("/", 1)[1]


def test_export_command_writes_a_neem_and_its_tf_stream(cli, scene, tmp_path):
    histories = abstract(scene, KG_GROUNDING)
    fluents = ground_histories(histories, KG_GROUNDING)
    iris = RecordingIRIs(scene.id)
    folder = tmp_path / "store"
    with GraphStore(folder) as built:
        built.replace_graphs([GraphData(str(iris.graph), populate(scene, fluents, histories, iris))])
    recording = native.write(scene, tmp_path / "scene.json")
    out = tmp_path / "scene.owl"
    code, stdout, stderr = cli("export", "--store", str(folder), "--format", "neem", "--out", str(out),
                               "--tf", str(recording))
    assert code in (0, None), stderr
    lines = (tmp_path / "scene.tf.json").read_text().splitlines()
    assert len(lines) == int(np.isfinite(histories.points).all(axis=-1).sum()) and f"{len(lines)} poses" in stdout
    assert json.loads(lines[0])["__topic"] == "tf"
    neem = Graph().parse(out, format="xml")
    assert (iris.graph, RDF.type, SOMA.Episode) in neem
    assert (iris.fluent(1), RDF.type, SOMA.State) in neem


def test_export_command_errors_are_one_line(cli, tmp_path):
    folder = tmp_path / "store"
    with GraphStore(folder) as built:
        built.replace_graphs(example_graphs())
    for args, message in ((["--format", "xml"], "--format 'xml'"), (["--format", "ttl", "--graph", "take_9"], "take_9"),
                          (["--format", "neem", "--tf", str(tmp_path)], "--tf writes the poses of one recording")):
        code, _, stderr = cli("export", "--store", str(folder), "--out", str(tmp_path / "x"), *args)
        assert code == 2 and message in stderr and len(stderr.strip().splitlines()) == 1, stderr
