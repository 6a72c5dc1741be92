"""The command line as a user finds it (issue 17, items 8–11 and 14): ``--graph`` takes the same forms
everywhere, ``build --store URL`` counts what it stored, outputs appear whole or not at all and are
checked before the work, and tables keep their rows whole when stdout is not a terminal."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

from activitykg.grounding.readers import native
from activitykg.grounding.scenes import pass_the_cup
from activitykg.kg.pipeline import Settings, build, install_ontology, load_into
from activitykg.kg.store import GraphStore
from activitykg.ontology.namespaces import RecordingIRIs
from tests.support import free_port

TOKEN = "a-test-token-that-is-long-enough"
SCENE = "pass-the-cup-over-full-seed0"
GRAPH = str(RecordingIRIs(SCENE).graph)
CONSTRAINT = """
<constraint/1> a akg:QualitativeConstraint ; akg:constraintSubject <entity/cup> ;
    akg:constraintObject <entity/laptop> ; akg:allowsRelation akg:RCC8_dc .
"""


@pytest.fixture(scope="module")
def scene_file(tmp_path_factory) -> Path:
    path = tmp_path_factory.mktemp("scene") / "scene.json"
    native.write(pass_the_cup(0), path)
    return path


@pytest.fixture(scope="module")
def store(tmp_path_factory) -> str:
    path = tmp_path_factory.mktemp("hardening") / "kg"
    with GraphStore(path) as target:
        install_ontology(target)
        load_into(target, build(pass_the_cup(0), Settings(classifier="none")))
    return str(path)


def one_line(result: tuple[int, str, str], *expected: str) -> str:
    code, _, err = result
    assert code == 2 and err.startswith("activitykg: error: ") and err.count("\n") == 1, err
    assert all(text in err for text in expected), err
    return err


# -- 8. every --graph takes a graph IRI or a recording's name ------------------------------------

def test_constraints_take_a_recordings_name_as_graph(cli, store, tmp_path):
    constraint = tmp_path / "c.ttl"
    constraint.write_text(CONSTRAINT)
    code, _, err = cli("constraints", "assert", str(constraint), "--graph", SCENE, "--store", store)
    assert code == 0 and f"added to {GRAPH}/asserted" in err, err
    by_name = cli("constraints", "consistency", "--graph", SCENE, "--store", store)
    by_iri = cli("constraints", "consistency", "--graph", GRAPH, "--store", store)
    assert by_name == by_iri and by_name[0] in (0, 1) and by_name[1].startswith(f"{GRAPH}\t")
    assert cli("constraints", "closure", "--graph", SCENE, "--store", store)[0] == 0


@pytest.mark.parametrize("command", [
    ["constraints", "assert", "{constraint}", "--graph"], ["constraints", "consistency", "--graph"],
    ["constraints", "closure", "--graph"], ["query", "recordings", "--graph"],
])
def test_an_unknown_graph_is_the_same_line_everywhere(cli, store, command, tmp_path):
    (tmp_path / "c.ttl").write_text(CONSTRAINT)
    command = [part.format(constraint=tmp_path / "c.ttl") for part in command]
    one_line(cli(*command, "no-such-take", "--store", store),
             "--graph 'no-such-take': no such graph or recording in the store", f"recordings: {SCENE}")


def test_export_takes_the_same_forms(cli, store, tmp_path):
    for name in (SCENE, GRAPH):
        code, _, err = cli("export", "-f", "ttl", "-o", str(tmp_path / "x.ttl"), "--graph", name, "--store", store)
        assert code == 0, err


# -- 9. build --store URL counts what the endpoint stored, once ----------------------------------

def test_build_into_activitykg_serve_counts_each_triple_once(cli, scene_file, tmp_path, start_server, monkeypatch):
    local = tmp_path / "local"
    code, out, err = cli("build", str(scene_file), "--store", str(local), "--classifier", "none")
    assert code == 0, err
    (summary,) = [line for line in out.splitlines() if line.startswith("store ")]
    local_count = summary.split(": ")[1]
    port = free_port()
    url = f"http://127.0.0.1:{port}/"
    start_server([sys.executable, "-m", "activitykg", "serve", "--store", str(tmp_path / "served"), "--port",
                  str(port), "--allow-update", "--workers", "2"], url, "query", env={"ACTIVITYKG_TOKEN": TOKEN})
    monkeypatch.setenv("ACTIVITYKG_TOKEN", TOKEN)
    code, out, err = cli("build", str(scene_file), "--store", url, "--classifier", "none")
    assert code == 0, err
    (summary,) = [line for line in out.splitlines() if line.startswith("store ")]
    assert summary == f"store {url}: {local_count}"  # e.g. "24068 triples in 2 graphs", not twice that


# -- 10. outputs appear whole, or not at all ------------------------------------------------------

def test_a_failed_tf_export_leaves_neither_file(cli, store, tmp_path):
    other = tmp_path / "other.json"
    native.write(pass_the_cup(1), other)  # another recording than the graph's
    out = tmp_path / "scene.owl"
    one_line(cli("export", "-f", "neem", "-o", str(out), "--graph", SCENE, "--tf", str(other), "--store", store),
             "is not the one of graph")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["other.json"]
    out.write_text("the export of yesterday")
    one_line(cli("export", "-f", "neem", "-o", str(out), "--graph", SCENE, "--tf", str(other), "--store", store))
    assert out.read_text() == "the export of yesterday" and sorted(p.name for p in tmp_path.iterdir()) == \
        ["other.json", "scene.owl"]


def test_a_failed_fluent_table_leaves_the_old_one(cli, scene_file, tmp_path, monkeypatch):
    from activitykg.grounding.fluents import FluentTable

    out = tmp_path / "fluents.csv"
    out.write_text("yesterday's table")

    def fails(self, path):
        Path(path).write_text("half a tab")
        raise OSError("No space left on device")

    monkeypatch.setattr(FluentTable, "write_csv", fails)
    with pytest.raises(OSError, match="No space"):
        cli("ground", str(scene_file), "--fluents-out", str(out), "--families", "rcc8")
    assert out.read_text() == "yesterday's table" and [p.name for p in tmp_path.iterdir()] == ["fluents.csv"]


# -- 11. outputs are checked before the work ------------------------------------------------------

@pytest.mark.parametrize("command", [
    ["ground", "{scene}", "--fluents-out", "{missing}/x.csv"],
    ["build", "{scene}", "--fluents-out", "{missing}/x.csv", "--store", "{tmp}/kg"],
    ["plot", "trajectory", "{scene}", "--out", "{missing}/x.png"],
    ["export", "-f", "ttl", "--out", "{missing}/x.ttl", "--store", "{store}"],
    ["ontology", "-f", "ttl", "--out", "{missing}/x.ttl"],
    ["evaluate", "{tmp}", "--format", "kit", "--out", "{missing}/x.json"],
])
def test_an_output_in_a_missing_folder_is_said_first(cli, scene_file, store, tmp_path, command):
    names = {"scene": str(scene_file), "missing": str(tmp_path / "missing" / "dir"), "tmp": str(tmp_path),
             "store": store}
    err = one_line(cli(*(part.format(**names) for part in command)), f"the folder {tmp_path / 'missing' / 'dir'} "
                   "does not exist")
    assert "Traceback" not in err and not (tmp_path / "kg").exists()


def test_an_output_that_is_a_folder_is_refused(cli, scene_file, tmp_path):
    one_line(cli("ground", str(scene_file), "--fluents-out", str(tmp_path)), "has suffix ''")
    (tmp_path / "t.csv").mkdir()
    one_line(cli("ground", str(scene_file), "--fluents-out", str(tmp_path / "t.csv")), "is a folder")


# -- 14. tables into a file or a pipe keep their rows on one line ---------------------------------

def test_tables_are_full_width_without_a_terminal(cli, tmp_path):
    recording = pass_the_cup(0)
    long_id = "a-recording-whose-name-is-far-longer-than-eighty-columns-of-a-terminal-would-ever-hold-in-one-row"
    path = tmp_path / "long.json"
    native.write(type(recording)(long_id, recording.times, recording.frames, recording.entities, recording.space,
                                 recording.source, recording.ground_truth), path)
    code, out, err = cli("build", str(path), "--store", str(tmp_path / "kg"), "--classifier", "none")
    assert code == 0, err
    assert any(long_id in line and line.split()[-1].replace(".", "").isdigit() for line in out.splitlines())
    code, out, _ = cli("query", "--list")
    lines = out.splitlines()
    assert code == 0 and any("What happened right before an interaction: the fluents and interactions" in line
                             for line in lines)
    code, out, _ = cli("query", "recordings", "--store", str(tmp_path / "kg"))
    assert code == 0 and any(long_id in line and "https://w3id.org/activitykg/recording/" in line
                             for line in out.splitlines())


def test_an_error_quoting_a_line_break_is_still_one_line(cli, store, tmp_path):
    """A parser's message may quote the input's control characters: the CLI escapes them."""
    broken = tmp_path / "c.ttl"
    broken.write_text("<\n> a akg:QualitativeConstraint .")
    err = one_line(cli("constraints", "assert", str(broken), "--graph", SCENE, "--store", store), "c.ttl")
    assert "'\\n'" in err
