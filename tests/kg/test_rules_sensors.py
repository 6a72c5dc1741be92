"""What each sensor's graph states of itself, and the evidence the KIT rules take from it: containers from the
ontology, box kinds and tolerances in the metadata, grips from contact only where boxes can show it."""

from __future__ import annotations

import pytest

from activitykg.grounding.readers import read
from activitykg.kg.pipeline import Settings, build
from activitykg.kg.store import GraphStore
from activitykg.ontology.namespaces import AKG, DUL, PROV, RDFS, SOMA
from tests import shared

TAKES = {
    "zed": (shared.KIT_TAKES / "take_0", {}),
    "optitrack": (shared.OPTITRACK / "optitrack_derived_data/subject0/task_1_k_cooking/take_0", {"rate": 60.0}),
}


@pytest.fixture(scope="module", params=list(TAKES))
def built(request):
    path, options = TAKES[request.param]
    recording = read(shared.require(path), "kit", **options)
    result = build(recording, Settings(classifier="none"))
    store = GraphStore(None)
    store.replace_graphs(result.graphs[:1])
    return request.param, store, result.graph


def values(store: GraphStore, graph: str, select: str, query: str) -> list[tuple[str, ...]]:
    rows = store.query(f"SELECT {select} WHERE {{ GRAPH <{graph}> {{ {query} }} }}")
    return [tuple(term.value for term in row) for row in rows]


@pytest.mark.shared
def test_containers_box_kinds_and_tolerances_are_stated(built):
    sensor, store, graph = built
    containers = {label for (label,) in values(store, graph, "?l", f"?e a <{SOMA.DesignedContainer}> ; <{RDFS.label}> ?l")}
    assert {c.split("_")[0] for c in containers} in ({"bowl", "bottle"}, {"bowl", "bottel"})  # never the whisk
    kinds = {kind for (kind,) in values(store, graph, "?k", f"?e <{AKG.boxKind}> ?k")}
    assert kinds == ({"fixed"} if sensor == "optitrack" else {"segmented"})
    ((touch, release),) = values(store, graph, "?t ?u", f"?r a <{AKG.Recording}> ; <{AKG.touchTolerance}> ?t ; "
                                               f"<{AKG.releaseTolerance}> ?u")
    assert 0.01 <= float(touch) < float(release) < 0.05


@pytest.mark.shared
def test_grips_come_from_contact_only_where_a_box_is_segmented(built):
    sensor, store, graph = built
    grips = values(store, graph, "?g ?kind", f"?g a <{AKG.Grip}> ; a ?kind . FILTER (?kind IN (<{AKG.RCC8_c}>, <{AKG.Motion_coupled}>))")
    kinds = {kind for _, kind in grips}
    if sensor == "optitrack":  # fixed boxes touch whenever things are within their nominal sizes
        assert kinds == {str(AKG.Motion_coupled)}
    else:
        assert str(AKG.RCC8_c) in kinds
    # Every interaction the KIT rules derive keeps the fluents it was derived from.
    actions = values(store, graph, "?a", f"?a <{AKG.occursIn}> ?i . FILTER NOT EXISTS {{ ?a <{PROV.wasDerivedFrom}> ?f }}")
    assert actions == []
    stirs = values(store, graph, "?vessel", f"?a <{AKG.hasDestination}>/<{RDFS.label}> ?vessel ; "
                                            f"<{DUL.executesTask}>/a <{AKG.Stirring}>")
    assert stirs and all(vessel.startswith("bowl") for (vessel,) in stirs)


@pytest.mark.shared
def test_one_stir_and_one_pour_however_many_pieces_of_evidence_show_it(built):
    """Each take stirs the bowl once with the whisk, and pours once or twice (the bottle leaves the bowl for a
    moment): never two stirs or pours of one hand, tool and container at the same time (the merge rule)."""
    _, store, graph = built
    per_kind = {}
    for task in (AKG.Stirring, AKG.Pouring):
        overlapping = values(store, graph, "?a ?b", f"""
            ?a <{DUL.executesTask}>/a <{task}> ; <{SOMA.involvesEffector}> ?h ; <{AKG.hasPatient}> ?p ;
                <{AKG.occursIn}> [ <{SOMA.hasIntervalBegin}> ?ab ; <{SOMA.hasIntervalEnd}> ?ae ] .
            ?b <{DUL.executesTask}>/a <{task}> ; <{SOMA.involvesEffector}> ?h ; <{AKG.hasPatient}> ?p ;
                <{AKG.occursIn}> [ <{SOMA.hasIntervalBegin}> ?bb ; <{SOMA.hasIntervalEnd}> ?be ] .
            FILTER (STR(?a) < STR(?b) && ?ab < ?be && ?bb < ?ae)""")
        assert overlapping == [], task
        per_kind[task] = len(values(store, graph, "?a", f"?a <{DUL.executesTask}>/a <{task}>"))
    assert per_kind[AKG.Stirring] == 1 and 1 <= per_kind[AKG.Pouring] <= 2
