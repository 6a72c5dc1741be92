"""``activitykg query`` and ``activitykg explain`` through the command line, on a store on disk.

The store holds the ontology, the example ABoxes of ``ontology/examples`` (each in its own graph,
with the rl reasoner's inferred graph) and the generated "pass a cup" scene grounded by the
pipeline. Every named query of the library is checked (a query without a check fails the suite);
the fluent queries are also compared with the scene's fluent table, computed without SPARQL.
"""

from __future__ import annotations

import csv
import io
import json

import pyoxigraph as ox
import pytest

from activitykg import ontology
from activitykg.grounding.scenes import pass_the_cup
from activitykg.kg import classification
from activitykg.kg.named_queries import library, parameter_value
from activitykg.kg.pipeline import Built, Settings, build, install_ontology, load_into
from activitykg.kg.store import GraphData, GraphStore
from activitykg.ontology.namespaces import AKG, RecordingIRIs, inferred_graph, relation_term

SCENE = "pass-the-cup-over-full-seed0"
FULL_OVER = str(RecordingIRIs("pass-the-cup-full-over").graph)
UNSAFE = f"{FULL_OVER}/action/3"


@pytest.fixture(scope="module")
def scene() -> Built:
    return build(pass_the_cup(0), Settings(classifier="rl"))


@pytest.fixture(scope="module")
def store(tmp_path_factory, scene) -> str:
    """A store folder with the ontology, the examples (and what rl infers from them) and the scene."""
    path = tmp_path_factory.mktemp("query") / "kg"
    with GraphStore(path) as target:
        install_ontology(target)
        for example in sorted((ontology.SOURCES / "examples").glob("*.ttl")):
            quads = list(ox.parse(path=str(example), format=ox.RdfFormat.TURTLE))
            graph = next(q.subject.value for q in quads if q.object == ox.NamedNode(AKG.Recording))
            target.replace_graphs([GraphData(graph, ox.serialize(quads, format=ox.RdfFormat.N_TRIPLES))])
            target.replace_graphs([classification.classify(target, graph, "rl")])
        load_into(target, scene)
    return str(path)


def rows(cli, store: str, name: str, *params: str, graph: str | None = None) -> list[dict[str, str]]:
    """The solutions of a query through the CLI (SPARQL JSON results), as dicts of lexical values."""
    args = ["query", name, "--store", store, "--format", "json", *(a for p in params for a in ("--param", p))]
    code, out, err = cli(*args, *(("--graph", graph) if graph else ()))
    assert code == 0, err
    return [{key: value["value"] for key, value in row.items()} for row in json.loads(out)["results"]["bindings"]]


def ask(cli, store: str, name: str, *params: str) -> bool:
    code, out, err = cli("query", name, "--store", store, "--format", "json",
                         *(a for p in params for a in ("--param", p)))
    assert code == 0, err
    return json.loads(out)["boolean"]


# -- one check per named query --------------------------------------------------------------------------

def check_recordings(cli, store, scene):
    found = {row["recording"]: row for row in rows(cli, store, "recordings")}
    assert set(found) == {"take_0", "pass-the-cup-empty-over", "pass-the-cup-full-around", "pass-the-cup-full-over",
                          SCENE}
    full = found["pass-the-cup-full-over"]
    assert (full["entities"], full["fluents"], full["interactions"], full["frames"]) == ("7", "4", "4", "241")
    with GraphStore(store, read_only=True) as source:
        assert int(full["triples"]) == source.triples(FULL_OVER)
        assert int(full["inferred"]) == source.triples(str(inferred_graph(FULL_OVER))) > 0
    assert int(found[SCENE]["fluents"]) == scene.fluents and found[SCENE]["graph"] == scene.graph
    assert [row["recording"] for row in rows(cli, store, "recordings", "recording=take_0")] == ["take_0"]


def check_entities(cli, store, scene):
    found = {row["entity"]: row for row in rows(cli, store, "entities", "recording=pass-the-cup-full-over")}
    assert set(found) == {"Person1", "Person2", "Person1.right_hand", "Person2.right_hand", "cup", "laptop", "table"}
    assert found["Person1.right_hand"]["class"] == str(AKG.RightHand)
    assert found["Person1.right_hand"]["person"] == "Person1" and found["cup"]["fluents"] == "4"


def check_interactions(cli, store, scene):
    found = rows(cli, store, "interactions", "recording=pass-the-cup-full-over")
    assert [(row["task"].split("#")[1], row["begin"]) for row in found] == [
        ("ReachingFor", "0.5"), ("PickingUp", "1.5"), ("PassingOver", "2.4"), ("PuttingDown", "6.2")]
    assert [row.get("agent") for row in found] == ["Person1", "Person1", "Person1", "Person2"]
    assert {row["patient"] for row in found} == {"cup"} and found[2]["interaction"] == UNSAFE
    # The generated scene in the order of its ground truth (a pass refined to a passing-over counts once).
    # (KIT's approach and lift, the same movements in the vocabulary of another dataset, are left aside.)
    tasks = [row["task"].split("#")[1] for row in rows(cli, store, "interactions", f"recording={SCENE}")]
    paper = [task for task in tasks if task not in ("Approaching", "Lifting")]
    assert paper[:2] == ["ReachingFor", "PickingUp"] and "PassingOver" in tasks and "Passing" not in tasks
    picks = rows(cli, store, "interactions", "task=akg:PickingUp")
    assert {row["recording"] for row in picks} == {"pass-the-cup-full-over", SCENE}


def check_interaction(cli, store, scene):
    found = rows(cli, store, "interaction", f"interaction={UNSAFE}")
    assert {row["task"] for row in found} == {str(AKG.PassingOver)}
    roles = [(row["role"].rsplit("#", 1)[1], row["participant"]) for row in found]
    assert roles == [("AgentRole", "Person1"), ("EffectorRole", "Person1.right_hand"), ("Patient", "cup"),
                     ("RecipientRole", "Person2"), ("PassedOverRole", "laptop")]
    assert (found[0]["begin"], found[0]["end"], found[0]["startFrame"], found[0]["endFrame"]) == ("2.4", "5.9", "72", "177")


def check_grounding(cli, store, scene):
    found = rows(cli, store, "grounding", f"interaction={UNSAFE}")
    assert [(row["relation"], row["subject"], row["object"], float(row["begin"]), float(row["end"]))
            for row in found] == [(str(AKG.RCC8_ec), "Person1.right_hand", "cup", 4 / 3, 5.9),
                                  (str(AKG.Vertical_over), "cup", "laptop", 3.0, 3.5)]


def check_classes(cli, store, scene):
    found = {(row["class"], row["inferred"]) for row in rows(cli, store, "classes", f"individual={UNSAFE}")}
    assert ("http://www.ontologydesignpatterns.org/ont/dul/DUL.owl#Action", "false") in found
    assert (str(AKG.UnsafePassingOver), "true") in found


def check_touched(cli, store, scene):
    table = scene.fluent_table
    relation, subject, obj = (table.column(name) for name in ("relation", "subject", "object"))
    expected = set()
    for k in range(len(table)):
        if relation[k] == "rcc8:c":
            hand_first = subject[k].endswith("_hand")
            if hand_first != obj[k].endswith("_hand"):
                hand, other = (subject[k], obj[k]) if hand_first else (obj[k], subject[k])
                expected.add((hand, other, float(table.start_time[k]), float(table.end_time[k])))
    found = {(row["hand"], row["object"], float(row["begin"]), float(row["end"]))
             for row in rows(cli, store, "touched", f"recording={SCENE}")}
    assert found == expected and ("Person1.right_hand", "cup") in {(h, o) for h, o, _, _ in found}
    one = rows(cli, store, "touched", "hand=Person2.left_hand")
    assert one and {row["hand"] for row in one} == {"Person2.left_hand"}


def check_holds_at(cli, store, scene):
    at = lambda *params: {(row["relation"].rsplit("#", 1)[1], row["subject"], row["object"])  # noqa: E731
                          for row in rows(cli, store, "holds-at", "recording=pass-the-cup-full-over", *params)}
    assert at("time=3.2") == {("RCC8_ec", "Person1.right_hand", "cup"), ("Vertical_over", "cup", "laptop")}
    assert at("time=5.9") == {("RCC8_ec", "Person1.right_hand", "cup")}  # the end is included
    assert at("time=3.2", "relation=rcc8:ec") == {("RCC8_ec", "Person1.right_hand", "cup")}
    assert at("time=3.2", "subject=cup", "object=laptop") == {("Vertical_over", "cup", "laptop")}
    assert at("time=7", "subject=cup") == {("Motion_stationary", "cup", "")}  # a unary fluent has no object
    assert at("time=7", "object=laptop") == set()
    # On the grounded scene: exactly the fluent table's rows that contain the time.
    table, t = scene.fluent_table, 3.2
    relation, subject, obj = (table.column(name) for name in ("relation", "subject", "object"))
    expected = {(str(relation_term(relation[k])), subject[k], obj[k]) for k in range(len(table))
                if table.start_time[k] <= t <= table.end_time[k]}
    found = {(row["relation"], row["subject"], row["object"])
             for row in rows(cli, store, "holds-at", f"recording={SCENE}", f"time={t}")}
    # The rules add one fluent class of their own: a grip (queries/rules/grip.rq), on a contact or a coupling.
    grips = {(h, o) for r, h, o in found if r == str(AKG.Grip)}
    assert grips and grips <= {(h, o) for r, h, o in expected if r in (str(AKG.RCC8_c), str(AKG.Motion_coupled))}
    assert {row for row in found if row[0] != str(AKG.Grip)} == expected and len(found) > 50


def check_fluents(cli, store, scene):
    found = rows(cli, store, "fluents", "entity=laptop", "recording=pass-the-cup-full-over")
    assert [(row["relation"], row["subject"], row["object"]) for row in found] == [(str(AKG.Vertical_over), "cup", "laptop")]
    table = scene.fluent_table
    expected = sum(1 for s, o in zip(table.column("subject"), table.column("object"), strict=True) if "laptop" in (s, o))
    assert len(rows(cli, store, "fluents", "entity=laptop", f"recording={SCENE}")) == expected > 0


def check_passed_over(cli, store, scene):
    found = {(row["recording"], row["object"], row["over"], row.get("agent"), row.get("recipient"))
             for row in rows(cli, store, "passed-over")}
    assert found == {("pass-the-cup-full-over", "cup", "laptop", "Person1", "Person2"),
                     ("pass-the-cup-empty-over", "cup", "laptop", "Person1", "Person2"),
                     (SCENE, "cup", "laptop", "Person1", "Person2")}


def check_constraints(cli, store, scene):
    # The contents rule asserted that the full cup's liquid is inside it; closure places the liquid.
    (found,) = rows(cli, store, "constraints", f"graph={scene.graph}")
    assert (found["kind"], found["subject"], found["object"], set(found["relation"].split("|"))) == (
        "asserted", "contents of cup", "cup", {"tpp", "ntpp"}) and "begin" not in found
    assert cli("constraints", "closure", "--graph", scene.graph, "--store", store)[0] == 0
    inferred = rows(cli, store, "constraints", f"graph={scene.graph}/closure", "kind=inferred")
    assert ("contents of cup", "dc", "laptop") in {(r["subject"], r["relation"], r["object"]) for r in inferred}
    assert all(int(r["premises"]) >= 2 and float(r["begin"]) <= float(r["end"]) for r in inferred)


def check_cup_over_laptop(cli, store, scene):
    assert ask(cli, store, "cup-over-laptop") is True
    assert ask(cli, store, "cup-over-laptop", "recording=pass-the-cup-empty-over") is True
    assert ask(cli, store, "cup-over-laptop", "recording=pass-the-cup-full-around") is False


def check_unsafe_passing_overs(cli, store, scene):
    found = {(row["recording"], row["object"], row["over"]) for row in rows(cli, store, "unsafe-passing-overs")}
    assert found == {("pass-the-cup-full-over", "cup", "laptop"), (SCENE, "cup", "laptop")}  # the scene's cup is full


def check_before(cli, store, scene):
    found = {(row["kind"], row["what"].rsplit("#", 1)[1]) for row in rows(cli, store, "before", f"interaction={UNSAFE}")}
    assert found == {("interaction", "PickingUp")}  # ended at 2.4, when the passing began
    wider = {(row["kind"], row["what"].rsplit("#", 1)[1])
             for row in rows(cli, store, "before", f"interaction={UNSAFE}", "within=1.2")}
    assert wider == {("interaction", "PickingUp"), ("interaction", "ReachingFor"), ("fluent", "Motion_approaching")}


CHECKS = {name.removeprefix("check_").replace("_", "-"): check for name, check in globals().items()
          if name.startswith("check_")}


@pytest.mark.parametrize("name", sorted(library()))
def test_every_named_query(cli, store, scene, name):
    assert name in CHECKS, f"named query {name!r} has no check in this module"
    CHECKS[name](cli, store, scene)


def test_every_named_query_has_a_header():
    for name, query in library().items():
        assert query.path.stem == name and query.description and not query.is_update


# -- formats, graphs, parameters ------------------------------------------------------------------------

def test_table_shows_prefixed_names_and_rounded_times(cli, store):
    code, out, _ = cli("query", "interactions", "--store", store, "--param", "recording=pass-the-cup-full-over")
    assert code == 0 and "akg:PassingOver" in out and "1.333" in out and str(AKG) not in out and "4 rows" in out


def test_csv_tsv_and_xml_are_the_sparql_result_formats(cli, store):
    code, out, _ = cli("query", "grounding", "--store", store, "-f", "csv", "-p", f"interaction={UNSAFE}")
    table = list(csv.reader(io.StringIO(out)))
    assert code == 0 and table[0] == ["interaction", "relation", "subject", "object", "begin", "end", "startFrame",
                                      "endFrame", "fluent"]
    assert table[1][1] == str(AKG.RCC8_ec) and len(table) == 3
    code, out, _ = cli("query", "grounding", "--store", store, "-f", "tsv", "-p", f"interaction={UNSAFE}")
    assert code == 0 and out.startswith("?interaction\t?relation") and f"<{AKG.Vertical_over}>" in out
    code, out, _ = cli("query", "cup-over-laptop", "--store", store, "-f", "xml")
    assert code == 0 and "<boolean>true</boolean>" in out


def test_ask_and_construct_from_stdin(cli, store, monkeypatch):
    code, out, _ = cli("query", "cup-over-laptop", "--store", store)
    assert code == 0 and out.strip() == "yes"
    construct = "CONSTRUCT { ?a akg:hasObjectPassedOver ?o } WHERE { ?a akg:hasObjectPassedOver ?o }"
    monkeypatch.setattr("sys.stdin", io.StringIO(construct))
    code, out, _ = cli("query", "-", "--store", store, "-f", "nt")
    assert code == 0 and len(out.strip().splitlines()) == 3 and f"<{AKG.hasObjectPassedOver}>" in out
    monkeypatch.setattr("sys.stdin", io.StringIO(construct))
    code, _, err = cli("query", "-", "--store", store, "-f", "csv")
    assert code == 2 and "CONSTRUCT" in err and "nt" in err


def test_graph_restricts_the_default_graph(cli, store):
    every = rows(cli, store, "interactions")
    one = rows(cli, store, "interactions", graph=FULL_OVER)
    by_name = rows(cli, store, "interactions", graph="pass-the-cup-full-over")
    assert {row["recording"] for row in one} == {"pass-the-cup-full-over"} and one == by_name
    assert len(every) > len(one) == 4
    assert rows(cli, store, "interactions", graph=str(inferred_graph(FULL_OVER))) == []


def test_list_shows_the_library(cli):
    code, out, _ = cli("query", "--list")
    assert code == 0 and all(name in out for name in library()) and "time*" in out


def test_parameter_values():
    from activitykg.ontology.namespaces import XSD

    assert parameter_value("<https://example.org/a>") == ox.NamedNode("https://example.org/a")
    assert parameter_value("https://example.org/a") == ox.NamedNode("https://example.org/a")
    assert parameter_value("akg:Cup") == ox.NamedNode(AKG.Cup)
    assert parameter_value("rcc8:ec") == ox.NamedNode(AKG.RCC8_ec)
    assert parameter_value("qtcb:-+") == ox.NamedNode(AKG["QTCB_mp"])
    assert parameter_value("3") == ox.Literal("3", datatype=ox.NamedNode(XSD.integer))
    assert parameter_value("3.2") == ox.Literal("3.2", datatype=ox.NamedNode(XSD.double))
    assert parameter_value('"12"') == ox.Literal("12")
    assert parameter_value("right hand_1") == ox.Literal("right hand_1")
    assert parameter_value("cup:1") == ox.Literal("cup:1")


# -- errors: one line, exit status 2 --------------------------------------------------------------------

def one_line_error(result: tuple[int, str, str], *expected: str) -> str:
    code, _, err = result
    assert code == 2 and len(err.strip().splitlines()) == 1, err
    assert err.startswith("activitykg: error: ") and all(text in err for text in expected), err
    return err


def test_errors(cli, store, tmp_path, monkeypatch):
    one_line_error(cli("query", "no-such-query", "--store", store), "no named query 'no-such-query'", "interactions")
    bad = tmp_path / "bad.rq"
    bad.write_text("SELECT ?x WHERE { ?x a akg:Cup \n")
    one_line_error(cli("query", str(bad), "--store", store), "bad.rq", "not valid SPARQL", "error at 2:1")
    one_line_error(cli("query", "interactions", "--store", str(tmp_path / "nowhere")), "no store at")
    one_line_error(cli("query", str(tmp_path / "missing.rq"), "--store", store), "no such query file")
    one_line_error(cli("query", "holds-at", "--store", store), "needs --param time=")
    one_line_error(cli("query", "interactions", "--store", store, "-p", "hand=x"), "no parameter 'hand'", "recording")
    one_line_error(cli("query", "interactions", "--store", store, "-p", "recording"), "expected NAME=VALUE")
    one_line_error(cli("query", "interaction", "--store", store, "-p", "interaction=<not an iri>"), "is not an IRI")
    one_line_error(cli("query", "interactions", "--store", store, "--graph", "nope"), "--graph 'nope'", "take_0")
    one_line_error(cli("query", "interactions", "--store", store, "-f", "yaml"), "--format 'yaml'")
    one_line_error(cli("query", "--store", store), "named query", "--list")
    monkeypatch.setattr("sys.stdin", io.StringIO("INSERT DATA { <a:b> <a:c> <a:d> }"))
    one_line_error(cli("query", "-", "--store", store), "SPARQL update")
    monkeypatch.setattr("sys.stdin", io.StringIO("SELECT ?x WHERE { ?x a akg:Cup }"))
    one_line_error(cli("query", "-", "--store", store, "-p", "y=1"), "cannot take these parameters")


# -- explain ----------------------------------------------------------------------------------------------

def test_explain_prints_the_interaction_and_its_grounding(cli, store):
    code, out, err = cli("explain", UNSAFE, "--store", store)
    assert code == 0, err
    lines = out.splitlines()
    assert lines[0] == "Person1 passes the cup over the laptop to Person2"
    assert "akg:PassingOver" in out and "2.4 – 5.9 s (frames 72–177)" in out
    assert any("soma:RecipientRole" in line and "Person2" in line for line in lines)
    assert any("inferred" in line and "akg:UnsafePassingOver" in line for line in lines)
    assert "derived from 2 fluents" in out and "akg:RCC8_ec" in out and "akg:Vertical_over" in out


def test_explain_errors(cli, store, tmp_path):
    one_line_error(cli("explain", f"{FULL_OVER}/action/99", "--store", store), "no interaction", "action/99")
    one_line_error(cli("explain", "action/3", "--store", store), "is not an IRI")
    one_line_error(cli("explain", UNSAFE, "--store", str(tmp_path / "nowhere")), "no store at")


@pytest.mark.shared
def test_queries_on_a_grounded_kit_take(cli, kit_takes_dir, tmp_path):
    """A real recording through the CLI: interactions in time order, explained by their fluents."""
    path = str(tmp_path / "kg")
    code, _, err = cli("build", str(kit_takes_dir / "take_0"), "--store", path)
    assert code == 0, err
    found = rows(cli, path, "interactions")
    begins = [float(row["begin"]) for row in found]
    assert len(found) > 10 and begins == sorted(begins)
    touched = rows(cli, path, "touched", "hand=right hand_1")
    assert {"bowl_1", "whisk_1"} <= {row["object"] for row in touched}
    stir = next(row for row in found if row["task"] == str(AKG.Stirring))
    code, out, err = cli("explain", stir["interaction"], "--store", path)
    assert code == 0 and "akg:Stirring" in out and "derived from" in out, err
