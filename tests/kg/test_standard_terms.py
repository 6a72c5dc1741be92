"""The store answers in SOMA/DUL terms: one KnowRob-style query gives the same actions, tasks, times and
participants from the store, from ``activitykg serve``'s endpoint and from the NEEM export — on a KIT
take and on the generated scene, each built by ``activitykg build`` into one store."""

from __future__ import annotations

import sys
from pathlib import Path

import httpx
import pyoxigraph as ox
import pytest

from activitykg.grounding.readers import native
from activitykg.grounding.scenes import pass_the_cup
from activitykg.kg.cli import main
from activitykg.kg.store import GraphStore
from activitykg.ontology.namespaces import AKG, DUL, SOMA, RecordingIRIs
from tests import shared
from tests.support import free_port

#: KnowRob's view of an action (its model/DUL/Event.pl and occurs/2): the action executes a task whose
#: class is a SOMA task, has a time interval with a begin and an end, and has participants.
ACTIONS = f"""SELECT ?action ?task ?begin ?end ?participant WHERE {{
  ?action a <{DUL.Action}> ; <{DUL.executesTask}> ?t ; <{DUL.hasTimeInterval}> ?interval ;
      <{DUL.hasParticipant}> ?participant .
  ?interval <{SOMA.hasIntervalBegin}> ?begin ; <{SOMA.hasIntervalEnd}> ?end .
  ?t a <{SOMA.PhysicalTask}>, <{DUL.Task}>, ?task . FILTER (STRSTARTS(STR(?task), "{SOMA}"))
}}"""
#: The same actions in the project's own terms, as the recording graph states them.
OWN_TERMS = f"""SELECT DISTINCT ?action WHERE {{
  ?action a <{DUL.Action}> ; <{DUL.executesTask}> ?t ; <{AKG.occursIn}>|<{AKG.occursAt}> ?interval }}"""

Answer = tuple[str, str, float, float, str]


def _answers(rows: ox.QuerySolutions) -> set[Answer]:
    return {(r["action"].value, r["task"].value, float(r["begin"].value), float(r["end"].value),
             r["participant"].value) for r in rows}


def _run(*args: str) -> None:
    with pytest.raises(SystemExit) as exited:
        main(list(args))
    assert exited.value.code in (0, None), args


@pytest.fixture(scope="module")
def store(tmp_path_factory) -> tuple[Path, list[str]]:
    """A store folder with a KIT take and the generated scene, built through the CLI; their graphs."""
    folder = tmp_path_factory.mktemp("standard-terms")
    scene = pass_the_cup(0)
    recordings = [shared.require(shared.KIT_TAKES) / "take_3", native.write(scene, folder / "scene.json")]
    for recording in recordings:
        _run("build", str(recording), "--store", str(folder / "store"))
    graphs = [str(RecordingIRIs(name).graph) for name in ("subject_2-task_1_k_cooking-take_3", scene.id)]
    return folder / "store", graphs


@pytest.fixture(scope="module")
def from_store(store) -> set[Answer]:
    with GraphStore(store[0], read_only=True) as kg:
        found = _answers(kg.query(ACTIONS))
        actions = {row["action"].value for row in kg.query(OWN_TERMS)}
    assert {a for a, *_ in found} == actions  # every action, not some
    return found


def test_the_store_answers_in_soma_and_dul_terms_for_both_recordings(store, from_store):
    _, graphs = store
    for graph in graphs:
        mine = {answer for answer in from_store if answer[0].startswith(f"{graph}/")}
        assert len({a for a, *_ in mine}) >= 5, graph
        assert all(begin <= end for _, _, begin, end, _ in mine)
    tasks = {task for _, task, *_ in from_store}
    assert {str(SOMA.Pouring), str(SOMA.Reaching), str(SOMA.Delivering), str(SOMA.PickingUp)} <= tasks
    participants = {p for *_, p in from_store}
    assert any(p.endswith("/entity/bottel_1") for p in participants)  # KIT (its spelling): the poured bottle
    assert any(p.endswith("/entity/Person2") for p in participants)  # the scene: the recipient of the pass


def test_the_endpoint_gives_the_same_answers(store, from_store, start_server):
    port = free_port()
    url = f"http://127.0.0.1:{port}"
    start_server([sys.executable, "-m", "activitykg", "serve", "--store", str(store[0]), "--port", str(port)],
                 url, "/query")
    response = httpx.post(f"{url}/query", data={"query": ACTIONS},
                          headers={"Accept": "application/sparql-results+json"}, timeout=60)
    assert response.status_code == 200, response.text
    rows = ox.parse_query_results(response.content, format=ox.QueryResultsFormat.JSON)
    assert _answers(rows) == from_store


def test_the_neem_export_gives_the_same_answers(store, from_store, tmp_path):
    out = tmp_path / "recordings.owl"
    _run("export", "--store", str(store[0]), "--format", "neem", "--out", str(out))
    neem = ox.Store()
    neem.load(path=str(out), format=ox.RdfFormat.RDF_XML)
    assert _answers(neem.query(ACTIONS)) == from_store
