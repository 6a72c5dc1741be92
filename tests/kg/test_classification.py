"""The classifiers write a recording's inferred graph: its individuals' classes, its facts in the terms above.

``rl`` (OWL 2 RL compiled into SPARQL, :mod:`activitykg.kg.rl`) must derive what a general OWL 2 RL
reasoner (``reasonable``) derives from the ontology and the data — every class of every individual,
and each stated fact in the terms of the properties above its own — and ``hermit`` (OWL 2 DL) the
same classes: on the example ABoxes of ``ontology/examples`` (where the defined classes follow from
the data), on an ABox with one individual of every class a recording's graph can state, on the
generated scene and on a KIT take. HermiT is the slow part: one run, shared by the module.
"""

from __future__ import annotations

import tempfile

import numpy as np
import pyoxigraph as ox
import pytest
from rdflib import BNode, Literal, URIRef
from rdflib.namespace import OWL, RDF

from activitykg import ontology
from activitykg.errors import ConfigError
from activitykg.grounding.readers import native
from activitykg.grounding.recording import Entity, Kind, Recording, Source, Space
from activitykg.grounding.scenes import pass_the_cup
from activitykg.kg import classification, rl
from activitykg.kg.pipeline import Settings, build, build_all
from activitykg.kg.store import GraphData, GraphStore
from activitykg.ontology.hermit import ReasonerError
from activitykg.ontology.namespaces import AKG, DUL, SOMA, RecordingIRIs, inferred_graph
from tests.support import reasonable_closure

EXAMPLES = sorted((ontology.SOURCES / "examples").glob("*.ttl"))
ALL = "https://example.org/recording/examples-and-probes"


def _defined_by_restrictions(tbox, cls: URIRef) -> bool:
    """True if an equivalent class expression of ``cls`` has an existential restriction inside."""
    todo = [node for node in tbox.objects(cls, OWL.equivalentClass) if isinstance(node, BNode)]
    seen = set()
    while todo:
        node = todo.pop()
        seen.add(node)
        for predicate, value in tbox.predicate_objects(node):
            if predicate == OWL.someValuesFrom:
                return True
            if isinstance(value, BNode) and value not in seen:
                todo.append(value)
    return False


def _probes() -> bytes:
    """One individual of each named class that data can state; the defined classes (those defined by
    what their instances are related to) are inferred from data, never stated."""
    tbox = ontology.merged()
    classes = sorted(c for c in tbox.subjects(RDF.type, OWL.Class)
                     if isinstance(c, URIRef) and not _defined_by_restrictions(tbox, c))
    assert AKG.RCC8_o in classes and AKG.UnsafePassingOver not in classes
    return "".join(f"<{ALL}/probe/{n}> <{RDF.type}> <{cls}> .\n" for n, cls in enumerate(classes)).encode()


def _examples() -> bytes:
    return b"".join(ox.serialize(ox.parse(path=str(path), format=ox.RdfFormat.TURTLE), format=ox.RdfFormat.N_TRIPLES)
                    for path in EXAMPLES)


@pytest.fixture(scope="module")
def store() -> GraphStore:
    """The examples and the probes in one graph, and each example in a graph of its own."""
    work = GraphStore(None)
    work.replace_graphs([GraphData(ALL, _examples() + _probes())])
    return work


@pytest.fixture(scope="module")
def inferred(store) -> dict[str, set[bytes]]:
    """The inferred graph of the examples and probes, by classifier (one HermiT run)."""
    return {name: set(classification.classify(store, ALL, name).ntriples.splitlines()) for name in ("rl", "hermit")}


Fact = tuple[str, str, str]


def _facts(ntriples: bytes) -> set[Fact]:
    """The triples whose object is an IRI (literals are compared by value elsewhere, if at all)."""
    return {(t.subject.value, t.predicate.value, t.object.value)
            for t in ox.parse(ntriples, format=ox.RdfFormat.N_TRIPLES) if isinstance(t.object, ox.NamedNode)}


def _reasonable(abox: bytes) -> set[Fact]:
    """What reasonable (a general OWL 2 RL reasoner, in Rust) should have us write for the ABox: the new
    classes of its individuals and its facts in the terms of super-properties.

    Its TBox: :func:`tests.support.reasonable_closure`.
    """
    tbox, closure = reasonable_closure(abox)
    stated = _facts(abox)
    terms = {t.subject.value for t in tbox if isinstance(t.subject, ox.NamedNode)}  # classes as values: no individuals
    individuals = ({s for s, _, _ in stated} | {o for _, p, o in stated if p != str(RDF.type)}) - terms
    linked = {(s, o) for s, p, o in stated if p != str(RDF.type)}
    facts = {(str(s), str(p), str(o)) for s, p, o in closure
             if isinstance(s, URIRef) and isinstance(o, URIRef) and not isinstance(o, Literal)}
    types = {f for f in facts if f[1] == str(RDF.type) and f[0] in individuals and f[2] not in rl.UNINFORMATIVE}
    above = {f for f in facts if f[1] not in (str(RDF.type), str(OWL.sameAs)) and (f[0], f[2]) in linked}
    return (types | above) - stated


def _rl_matches_reasonable(store: GraphStore, graph: str) -> set[Fact]:
    """Classify ``graph`` with ``rl``, check the result against reasonable, and return it."""
    result = classification.classify(store, graph, "rl").ntriples
    ours, theirs = _facts(result), _reasonable(store.dump(graph))
    assert ours == theirs, f"rl only: {sorted(ours - theirs)[:5]}, reasonable only: {sorted(theirs - ours)[:5]}"
    assert result.count(b"\n") == len(ours)  # no literal-valued facts to compare by value
    return ours


def test_rl_derives_what_a_general_owl_rl_reasoner_derives(store):
    facts = _rl_matches_reasonable(store, ALL)
    predicates = {p for _, p, _ in facts}
    assert {str(RDF.type), str(DUL.hasParticipant), str(DUL.hasTimeInterval)} <= predicates


def test_rl_on_the_generated_scene_matches_a_general_owl_rl_reasoner():
    built = build(pass_the_cup(0), Settings(classifier="none"))
    work = GraphStore(None)
    work.replace_graphs(built.graphs[:1])
    facts = _rl_matches_reasonable(work, built.graph)
    tasks = {s for s, p, o in facts if p == str(RDF.type) and o == str(SOMA.Delivering)}
    assert tasks and all((t, str(RDF.type), str(DUL.Task)) in facts for t in tasks)


def _types(lines: set[bytes], recording: str, path: str) -> set[URIRef]:
    subject = f"<{RecordingIRIs(recording).graph}/{path}>".encode()
    return {URIRef(line.split(b" ")[2][1:-1].decode()) for line in lines if line.startswith(subject + b" ")}


def test_rl_and_hermit_infer_the_same_types(inferred):
    assert inferred["rl"] == inferred["hermit"], (
        f"hermit only: {sorted(inferred['hermit'] - inferred['rl'])[:5]}, "
        f"rl only: {sorted(inferred['rl'] - inferred['hermit'])[:5]}")


@pytest.mark.parametrize("name", ["rl", "hermit"])
def test_the_full_cup_over_the_laptop_is_unsafe_and_the_counter_examples_are_not(inferred, name):
    assert AKG.UnsafePassingOver in _types(inferred[name], "pass-the-cup-full-over", "action/3")
    for action in ("action/1", "action/2", "action/4"):
        assert AKG.UnsafePassingOver not in _types(inferred[name], "pass-the-cup-full-over", action)
    for recording in ("pass-the-cup-empty-over", "pass-the-cup-full-around"):
        assert AKG.Interaction in _types(inferred[name], recording, "action/1")
        assert AKG.UnsafePassingOver not in _types(inferred[name], recording, "action/1")


@pytest.mark.parametrize("name", ["rl", "hermit"])
def test_contact_manipulated_objects_containers_and_liquid(inferred, name):
    lines, kit = inferred[name], "kit-subject-2-take-0"
    assert {AKG.ManipulatedObject, AKG.LiquidFilledObject} <= _types(lines, "pass-the-cup-full-over", "entity/cup")
    assert AKG.HandObjectContact in _types(lines, "pass-the-cup-full-over", "fluent/2")
    assert {AKG.Container, AKG.ManipulatedObject} <= _types(lines, kit, "entity/bottle_1")
    assert AKG.Container in _types(lines, kit, "entity/bowl_1")
    assert AKG.ManipulatedObject not in _types(lines, kit, "entity/bowl_1")
    assert AKG.HandObjectContact in _types(lines, kit, "fluent/1")  # bottle ec hand: either order
    assert not {AKG.HandObjectContact} & (_types(lines, kit, "fluent/2") | _types(lines, kit, "fluent/3"))


def test_a_derived_relation_gets_its_union_superclasses_under_rl(inferred):
    """An overlap state is a contact state: HermiT reasons by cases over the unions, RL needs the
    subsumption among the classes above (kg.rl.union_subsumptions)."""
    assert str(AKG.RCC8_c) in rl.compiled().class_supers[str(AKG.RCC8_o)]
    probe = next(line for line in _probes().splitlines() if line.endswith(f"<{AKG.RCC8_o}> .".encode()))
    subject = probe.split(b" ")[0].decode()
    assert f"{subject} <{RDF.type}> <{AKG.RCC8_c}> .".encode() in inferred["rl"]


def test_the_inferred_graph_holds_only_what_the_graph_does_not_state(store, inferred):
    graph = str(RecordingIRIs("pass-the-cup-full-over").graph)
    data = next(path for path in EXAMPLES if path.stem == "pass-the-cup-full-over")
    store.replace_graphs([GraphData(graph, ox.serialize(ox.parse(path=str(data), format=ox.RdfFormat.TURTLE),
                                                        format=ox.RdfFormat.N_TRIPLES))])
    result = classification.classify(store, graph, "rl")
    assert result.graph == str(inferred_graph(graph))
    stated = set(store.dump(graph).splitlines())
    lines = set(result.ntriples.splitlines())
    assert lines and not lines & stated
    assert not any(f"<{OWL.Thing}>".encode() in line or f"<{OWL.NamedIndividual}>".encode() in line for line in lines)
    action = f"<{graph}/action/3>"
    facts = {line.split(b" ")[1] for line in lines if line.startswith(action.encode())}
    assert {f"<{DUL.hasTimeInterval}>".encode(), f"<{DUL.hasParticipant}>".encode()} <= facts
    assert lines <= inferred["rl"]  # the same as inside the graph of all examples: graphs do not mix


def test_none_infers_nothing_and_an_unknown_classifier_is_an_error(store):
    assert classification.classify(store, ALL, "none") == GraphData(str(inferred_graph(ALL)), b"")
    with pytest.raises(ConfigError, match=r"unknown classifier 'pellet'.*rl, hermit, none"):
        classification.classify(store, ALL, "pellet")


def _touching(recording_id: str, seed: int) -> Recording:
    """Six frames: a cup comes to touch a still hand from frame 3 on."""
    rng = np.random.default_rng(seed)
    hand = np.repeat(np.array([[[0.0, 0.0, 0.0], [0.1, 0.1, 0.1]]]), 6, axis=0)
    offsets = np.array([0.3, 0.25, 0.2, 0.1, 0.1, 0.1]) + rng.uniform(0, 0.001, 6) * [1, 1, 1, 0, 0, 0]
    cup = np.stack([np.stack([[x, 0.0, 0.0], [x + 0.1, 0.1, 0.1]]) for x in offsets])
    return Recording(recording_id, np.arange(6) / 30.0, np.arange(6),
                     (Entity("right hand_1", Kind.HAND, "right hand", boxes=hand),
                      Entity("cup_1", Kind.OBJECT, "cup", boxes=cup)),
                     Space(3, "m", "+z", "world"), Source(None, "test", "none", 30.0))


def test_hermit_classifies_in_worker_processes_and_leaves_no_temporary_files(tmp_path, monkeypatch):
    temporary = tmp_path / "tmp"
    temporary.mkdir()
    monkeypatch.setenv("TMPDIR", str(temporary))  # the workers' temporary folder
    monkeypatch.setattr(tempfile, "tempdir", str(temporary))  # this process's
    paths = [native.write(_touching(f"touch-{n}", n), tmp_path / f"touch-{n}.json") for n in (1, 2)]
    results = dict(build_all(paths, None, {}, Settings(classifier="hermit"), workers=2))
    assert set(results) == set(paths)
    for built in results.values():
        assert not isinstance(built, Exception), built
        inferred_lines = built.graphs[1].ntriples.decode()
        assert f"<{AKG.HandObjectContact}>" in inferred_lines and f"<{AKG.Hand}>" in inferred_lines
    assert list(temporary.iterdir()) == []


def test_hermit_reports_inconsistent_data_and_leaves_no_temporary_files(tmp_path, monkeypatch):
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))
    graph = "https://example.org/recording/broken"
    state = f"<{graph}/fluent/1>"
    broken = GraphStore(None)
    broken.replace_graphs([GraphData(graph, f"{state} <{RDF.type}> <{AKG.RCC8_ec}> .\n"
                                            f"{state} <{RDF.type}> <{AKG.RCC8_dc}> .\n".encode())])
    with pytest.raises(ReasonerError, match="inconsistent"):
        classification.classify(broken, graph, "hermit")
    assert list(tmp_path.iterdir()) == []


@pytest.mark.shared
def test_rl_on_a_kit_take_classifies_its_contacts_and_containers(kit_takes_dir):
    from activitykg.grounding.readers import read

    built = build(read(kit_takes_dir / "take_0"), Settings(classifier="rl"))
    work = GraphStore(None)
    work.replace_graphs(built.graphs[:1])
    _rl_matches_reasonable(work, built.graph)
    lines = built.graphs[1].ntriples.decode().splitlines()
    contacts = [line for line in lines if line.endswith(f"<{AKG.HandObjectContact}> .")]
    containers = {line.split(" ")[0] for line in lines if line.endswith(f"<{AKG.Container}> .")}
    assert built.interactions.get("pour") and len(contacts) > 10
    assert any(entity.endswith("/entity/bowl_1>") for entity in containers)
