"""The ontology's Turtle, checked as text and as RDF: catalogue coverage, labels, the namespace module,
the IRIs it borrows from SOMA, DUL, OWL-Time and GeoSPARQL, module metadata, and the queries' terms."""

from __future__ import annotations

import ast
import re
from pathlib import Path

import pytest
from rdflib import Graph, Literal, URIRef
from rdflib.collection import Collection
from rdflib.namespace import DCTERMS, OWL, RDF, RDFS, SKOS

from activitykg import families, ontology, skeletons
from activitykg.errors import ActivityKGError, ConfigError
from activitykg.grounding import scenes
from activitykg.grounding.readers import kit
from activitykg.ontology import generate, iris
from activitykg.ontology import namespaces as ns
from activitykg.ontology.namespaces import (
    AKG,
    DUL,
    KIND_CLASSES,
    OBJECT_CLASSES,
    SOMA,
    TASKS,
    RecordingIRIs,
    UnknownTerm,
    calculus_term,
    joint_term,
    module_iri,
    relation_name,
    relation_term,
    task_class,
)
from tests import shared

ROOT = Path(__file__).resolve().parent.parent.parent


@pytest.fixture(scope="module")
def onto() -> Graph:
    return ontology.merged()


def _akg_terms(graph: Graph) -> set[URIRef]:
    return {s for s in graph.subjects(RDF.type, None) if isinstance(s, URIRef) and s in AKG}


def test_generated_modules_are_up_to_date():
    for name, text in generate.modules().items():
        assert (ontology.SOURCES / name).read_text(encoding="utf-8") == text, (
            f"ontology/{name} differs from what ontology/generate.py writes: run `python -m ontology.generate`")


@pytest.mark.parametrize("fam", families.FAMILIES, ids=lambda f: f.name)
def test_every_catalogue_relation_has_exactly_one_term(onto, fam):
    scheme = calculus_term(fam.name)
    assert (scheme, RDF.type, AKG.Calculus) in onto and (scheme, SKOS.notation, Literal(fam.name)) in onto
    for rel in fam.relations:
        terms = {s for s in onto.subjects(SKOS.notation, Literal(rel.symbol)) if (s, SKOS.inScheme, scheme) in onto}
        assert terms == {relation_term(rel.name)}, rel.name
        assert relation_name(relation_term(rel.name)) == rel.name


def test_converses_follow_the_catalogue(onto):
    for rel in families.all_relations():
        if rel.converse is None:
            continue
        term, converse = relation_term(rel.name), relation_term(f"{rel.family}:{rel.converse}")
        if rel.family in ("allen", "point"):
            assert (term, OWL.inverseOf, converse) in onto or (converse, OWL.inverseOf, term) in onto or (
                rel.symmetric and (term, RDF.type, OWL.SymmetricProperty) in onto), rel.name
        else:
            assert set(onto.objects(term, AKG.converse)) == {converse}, rel.name


def test_derived_relations_are_unions_and_base_relations_disjoint(onto):
    for fam in families.FAMILIES:
        for rel in fam.derived:
            if rel.members:
                unions = [Collection(onto, u) for eq in onto.objects(relation_term(rel.name), OWL.equivalentClass)
                          for u in onto.objects(eq, OWL.unionOf)]
                assert [set(u) for u in unions] == [{relation_term(f"{fam.name}:{m}") for m in rel.members}]
        if fam.jepd and fam.name not in ("allen", "point"):
            base = {relation_term(r.name) for r in fam.base}
            groups = [set(Collection(onto, m)) for d in onto.subjects(RDF.type, OWL.AllDisjointClasses)
                      for m in onto.objects(d, OWL.members)]
            assert base in groups, fam.name


def test_rcc8_relations_match_geosparql(onto):
    for symbol in families.family("rcc8").symbols:
        assert (relation_term(f"rcc8:{symbol}"), SKOS.closeMatch, ns.GEO[f"rcc8{symbol}"]) in onto


def test_every_term_has_an_english_label_and_definition(onto):
    for term in _akg_terms(onto):
        for prop in (RDFS.label, SKOS.definition):
            texts = [o for o in onto.objects(term, prop) if isinstance(o, Literal) and o.language == "en"]
            assert len(texts) == 1 and str(texts[0]).strip(), (term, prop)


def test_labels_are_unique(onto):
    labels = [str(onto.value(t, RDFS.label)) for t in _akg_terms(onto)]
    assert len(labels) == len(set(labels)), sorted(label for label in labels if labels.count(label) > 1)


def test_the_namespace_module_and_the_turtle_name_the_same_terms(onto):
    in_module = {AKG[name] for name in AKG.__annotations__} | {AKG[name] for name in AKG._extras}
    assert in_module == _akg_terms(onto)
    with pytest.raises(AttributeError):
        _ = AKG.NoSuchTerm


def test_the_plain_vocabularies_are_the_namespace_modules_terms():
    """:mod:`activitykg.ontology.iris` (strings, no rdflib) and the namespace module (rdflib terms) agree:
    the project's vocabularies term by term, the external ones as rdflib's own namespaces have them."""
    for name in ("AKG", "SOMA", "DUL", "SD", "FORMAT"):
        plain, defined = getattr(iris, name), getattr(ns, name)
        names = set(defined.__annotations__) | set(defined._extras)
        assert set(plain.terms()) == names and str(plain) == str(defined), name
        assert all(plain[term] == str(defined[term]) and type(plain[term]) is str for term in names), name
    for name in ("RDF", "RDFS", "OWL", "XSD", "TIME", "GEO", "PROV", "SOSA", "SSN", "SKOS", "DCTERMS", "VANN"):
        plain, rdflib_namespace = getattr(iris, name), getattr(ns, name)
        assert str(plain) == str(rdflib_namespace), name
        for term in plain.terms():
            assert plain[term] == getattr(plain, term) == str(getattr(rdflib_namespace, term)), (name, term)
    assert {prefix: str(getattr(ns, prefix.upper())) for prefix in iris.PREFIXES} == iris.PREFIXES
    with pytest.raises(AttributeError, match="not in namespace"):
        _ = iris.RDF.NoSuchTerm
    with pytest.raises(AttributeError, match="not in namespace"):
        _ = iris.AKG["NoSuchTerm"]
    assert "Cup" in iris.AKG and iris.AKG.Cup in iris.AKG and "NoSuchTerm" not in iris.AKG


def test_the_code_uses_only_terms_the_plain_vocabularies_declare():
    """``RDF.type`` in a module importing :mod:`activitykg.ontology.iris` is a declared term (an undeclared one
    raises only when the line runs): every ``VOCABULARY.name`` and ``VOCABULARY["name"]`` of the sources."""
    undeclared = []
    for path in sorted(p for folder in ("activitykg", "grounding", "kg", "ontology", "benchmarks")
                       for p in (ROOT / folder).rglob("*.py")):
        tree = ast.parse(path.read_text(encoding="utf-8"))
        vocabularies = {alias.asname or alias.name: getattr(iris, alias.name) for node in ast.walk(tree)
                        if isinstance(node, ast.ImportFrom) and node.module == "activitykg.ontology.iris"
                        for alias in node.names if isinstance(getattr(iris, alias.name), iris._Closed)}
        for node in ast.walk(tree):
            if isinstance(node, ast.Attribute | ast.Subscript) and isinstance(node.value, ast.Name) \
                    and node.value.id in vocabularies:
                name = node.attr if isinstance(node, ast.Attribute) else getattr(node.slice, "value", None)
                if isinstance(name, str) and name not in vocabularies[node.value.id].terms():
                    undeclared.append(f"{path.relative_to(ROOT)}:{node.lineno}: {node.value.id}.{name}")
    assert not undeclared


def test_the_plain_iris_and_functions_are_the_namespace_modules_as_strings():
    for relation in families.all_relations():
        term = relation_term(relation.name)
        assert iris.relation_term(relation.name) == str(term) and type(iris.relation_term(relation.name)) is str
        assert iris.relation_name(str(term)) == relation_name(term) == relation.name
    assert {label: str(term) for label, term in TASKS.items()} == iris.TASKS
    assert {label: str(term) for label, term in OBJECT_CLASSES.items()} == iris.OBJECT_CLASSES
    assert {kind: str(term) for kind, term in KIND_CLASSES.items()} == iris.KIND_CLASSES
    assert str(ontology.ONTOLOGY) == iris.ONTOLOGY and iris.module_iri("core") == str(module_iri("core"))
    plain, terms = iris.RecordingIRIs("take 0"), RecordingIRIs("take 0")
    for made, expected in ((plain.entity("right hand_1"), terms.entity("right hand_1")),
                           (plain.keyframe("cup", 3), terms.keyframe("cup", 3)), (plain.inferred, terms.inferred),
                           (iris.RecordingIRIs.role(plain.action("pass-1"), "passed-over"),
                            RecordingIRIs.role(terms.action("pass-1"), "passed-over"))):
        assert made == str(expected) and type(made) is str and isinstance(expected, URIRef)


def _borrowed(graph: Graph) -> dict[URIRef, set[URIRef]]:
    """Every IRI of another vocabulary the ontology uses (anywhere in a triple), with its declared types."""
    used = {node for triple in graph for node in triple if isinstance(node, URIRef)}
    return {iri: set(graph.objects(iri, RDF.type)) for iri in used
            if iri not in AKG and not str(iri).startswith((str(RDF), str(RDFS), str(OWL), "http://www.w3.org/2001/XMLSchema#"))
            and iri not in (ontology.ONTOLOGY, URIRef(ontology.LICENSE))
            and not str(iri).startswith(f"{ontology.ONTOLOGY}/")}


@pytest.mark.shared
def test_soma_dul_and_owl_time_terms_exist_with_the_same_type(onto):
    sources = Graph()
    try:
        for name in ("DUL.owl", "SOMA.owl", "SOMA-HOME.owl"):
            sources.parse(shared.require(shared.SOMA) / name, format="xml")
        sources.parse(shared.require(shared.OWL_TIME) / "rdf" / "time.ttl", format="turtle")
    except shared.SharedDataMissing as missing:
        pytest.skip(str(missing))
    checked = 0
    for iri, types in _borrowed(onto).items():
        if iri in SOMA or iri in DUL or iri in ns.TIME:
            assert types, f"{iri} is used but not declared"
            assert types <= set(sources.objects(iri, RDF.type)), f"{iri}: declared {types}, its ontology says otherwise"
            checked += 1
    assert checked >= 75  # the alignment's SOMA, DUL and OWL-Time terms


@pytest.mark.shared
def test_which_objects_are_containers_is_what_soma_home_says():
    home = shared.soma()
    stated = {(c, sup) for c, sup in ontology.load(("external",)).subject_objects(RDFS.subClassOf)
              if c in SOMA and sup in SOMA}
    assert (SOMA.Bowl, SOMA.DesignedContainer) in stated and (SOMA.Bottle, SOMA.DesignedContainer) in stated
    for cls, sup in stated:
        assert sup in set(home.transitive_objects(cls, RDFS.subClassOf)), f"SOMA-HOME does not make {cls} a {sup}"
    containers = ontology.container_classes()
    assert {str(AKG.Bowl), str(AKG.Bottle), str(AKG.Cup)} <= containers
    assert not {str(AKG.Whisk), str(AKG.Knife), str(AKG.Table)} & containers


def test_other_borrowed_terms_are_standard_terms(onto):
    for iri in _borrowed(onto):
        for vocabulary in (ns.GEO, ns.PROV, ns.SOSA, ns.SSN, SKOS, DCTERMS, ns.VANN):
            if str(iri).startswith(str(vocabulary)):
                assert iri in vocabulary, f"{iri} is not a term of {vocabulary}"
                break
        else:
            assert iri in SOMA or iri in DUL or iri in ns.TIME, f"{iri}: not in any vocabulary the project uses"


def test_modules_carry_metadata_and_import_only_earlier_modules():
    graph = ontology.load()
    for position, module in enumerate(ontology.MODULES):
        iri = ontology.ontology_iri(module)
        assert (iri, RDF.type, OWL.Ontology) in ontology.load((module,))
        for prop in (DCTERMS.title, DCTERMS.description, DCTERMS.creator, DCTERMS.license, DCTERMS.created):
            assert graph.value(iri, prop) is not None, (module, prop)
        assert str(graph.value(iri, OWL.versionInfo)) == ontology.VERSION
        assert graph.value(iri, OWL.versionIRI) == URIRef(f"{iri}/{ontology.VERSION}")
        earlier = {module_iri(m) for m in ontology.MODULES[:position]}
        assert set(graph.objects(iri, OWL.imports)) <= earlier, module
    assert set(graph.objects(ontology.ONTOLOGY, OWL.imports)) == {module_iri(m) for m in ontology.MODULES[:-1]}


def test_terms_used_by_queries_exist():
    names = set()
    for path in (ROOT / "queries").rglob("*.rq"):
        text = path.read_text(encoding="utf-8")
        prefixes = re.findall(rf"PREFIX\s+(\w*):\s*<{re.escape(str(AKG))}>", text, re.IGNORECASE)
        for prefix in prefixes:
            names |= set(re.findall(rf"(?<![\w:]){prefix}:([A-Za-z_][\w\-]*)", text))
        names |= set(re.findall(rf"<{re.escape(str(AKG))}([^>]+)>", text))
    assert not {n for n in names if n not in AKG}, "queries/ use terms the ontology does not have"


def test_body_model_and_joint_models_have_one_class_each(onto):
    for model, joints in skeletons.JOINT_MODELS.items():
        scheme = next(onto.subjects(SKOS.notation, Literal(model)))
        in_scheme = {str(onto.value(c, SKOS.notation)) for c in onto.subjects(SKOS.inScheme, scheme)}
        assert in_scheme == set(joints), model
        assert all((joint_term(j), RDFS.subClassOf, AKG.SkeletonJoint) in onto for j in joints)
    for part in skeletons.BODY_PARTS:
        classes = [c for c in onto.subjects(SKOS.notation, Literal(part)) if (c, RDF.type, OWL.Class) in onto]
        assert len(classes) == 1 and list(onto.objects(classes[0], AKG.spannedByJoint)), part


def test_labels_of_the_data_map_to_classes_with_that_notation(onto):
    scene_labels = {s.label for s in scenes.pass_the_cup(0).ground_truth.segments}
    table3 = {"cut", "pour", "pass", "pick", "put"}
    for label in scene_labels | set(kit.ACTIONS) | table3:
        assert (task_class(label), SKOS.notation, Literal(label)) in onto, label
        assert AKG.InteractionTask in onto.transitive_objects(task_class(label), RDFS.subClassOf)
    objects = {e.label for e in scenes.pass_the_cup(0).entities if e.kind == "object"}
    for label in objects | (set(kit.OBJECTS) - {"left hand", "right hand"}):
        assert (OBJECT_CLASSES[label], SKOS.notation, Literal(label)) in onto, label
    for kind, cls in KIND_CLASSES.items():
        assert (cls, SKOS.notation, Literal(kind)) in onto
    assert set(TASKS) >= scene_labels


def test_unknown_names_are_errors_that_say_what_is_known():
    with pytest.raises(UnknownTerm, match="known: rcc8"):
        relation_term("rcc9:ec")
    with pytest.raises(UnknownTerm, match="no relation rcc8:xx"):
        relation_term("rcc8:xx")
    with pytest.raises(ActivityKGError, match=r"known: .*reach_for"):
        task_class("juggle")
    with pytest.raises(UnknownTerm):
        relation_name(AKG.Person)
    assert relation_term("allen:m") == ns.TIME.intervalMeets and relation_term("qtcb:-+") == AKG.QTCB_mp


def test_recording_iris_follow_the_documented_patterns():
    iris = RecordingIRIs("take 3")
    assert iris.graph == URIRef("https://w3id.org/activitykg/recording/take%203")
    assert iris.entity("right hand_1") == URIRef(f"{iris.graph}/entity/right%20hand_1")
    assert RecordingIRIs.interval(iris.fluent(7)) == URIRef(f"{iris.graph}/fluent/7/interval")
    assert RecordingIRIs.role(iris.action(2), "passed-over") == URIRef(f"{iris.graph}/action/2/role/passed-over")
    assert RecordingIRIs("r", base="https://data.example.org/lab/").graph == URIRef(
        "https://data.example.org/lab/recording/r")
    for bad in ("https://example.org/no-slash", "not an iri/", "https://example.org/?q=1/"):
        with pytest.raises(ConfigError, match="base IRI"):
            RecordingIRIs("r", base=bad)


def test_examples_use_the_recording_iri_patterns():
    for path in (ontology.SOURCES / "examples").glob("*.ttl"):
        graph = Graph().parse(path)
        (recording,) = graph.subjects(RDF.type, AKG.Recording)
        rid = str(recording).rsplit("/", 1)[1]
        iris = RecordingIRIs(rid)
        assert iris.graph == recording
        for entity in graph.objects(recording, DUL.includesObject):
            assert entity == iris.entity(str(graph.value(entity, RDFS.label))), entity
        for action in graph.objects(recording, DUL.includesAction):
            assert graph.value(action, DUL.executesTask) == RecordingIRIs.task(action)
