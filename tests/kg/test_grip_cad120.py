"""The grip evidence of the interaction rules on a sensor and a person they were not tuned on: CAD-120's
Kinect v1 2D image boxes of Subject1, against the annotators' per-frame ``holding`` of each hand and object.

The rules were written and tuned on the KIT takes (3D boxes, a camera and motion capture). An
``akg:Grip`` is a hand's contact with an object (RCC-8 connected) or the two moving as one
(``motion:coupled``). On the eight evar recordings, pooled over every annotated hand–object pair
and frame, the grips give::

    evidence            precision   recall   F1
    contact or coupled     0.60      0.77    0.68
    coupled alone          1.00      0.35    0.51

Image boxes overlap whenever a hand passes in front of an object, so contact says "holding" too
often in 2D. Coupling, which any sensor that tracks positions shows, is never wrong here but
sees only the grips in which the object is carried. The bounds below sit a little under these
figures, so a change to the grounding or the rules that loses what transfers fails here.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from activitykg.grounding.readers import read
from activitykg.grounding.recording import Recording
from activitykg.kg.pipeline import Settings, build
from activitykg.kg.store import GraphStore, solutions
from activitykg.ontology.namespaces import AKG, RDFS

HANDS = ("hand_1", "hand_2")


def _grip_rows(path: Path) -> tuple[Recording, list[tuple[str, str, str, int, int]]]:
    """The recording and its grips: ``(hand, object, kind, first frame, last frame)``."""
    recording = read(path)
    built = build(recording, Settings(classifier="none"))
    store = GraphStore(None)
    store.replace_graphs(built.graphs[:1])
    rows = solutions(store, f"""
        SELECT ?hand ?object ?kind ?first ?last WHERE {{ GRAPH <{built.graph}> {{
          ?grip a <{AKG.Grip}>, ?kind ; <{AKG.hasSubject}>/<{RDFS.label}> ?hand ;
              <{AKG.hasObject}>/<{RDFS.label}> ?object ;
              <{AKG.holdsIn}> [ <{AKG.startFrame}> ?first ; <{AKG.endFrame}> ?last ] .
          FILTER (?kind IN (<{AKG.RCC8_c}>, <{AKG.Motion_coupled}>))
        }} }}""")
    return recording, [(r["hand"].value, r["object"].value, r["kind"].value, int(r["first"].value),
                        int(r["last"].value)) for r in rows]


@pytest.fixture(scope="module")
def counts(cad120_evar_dir) -> dict[str, np.ndarray]:
    """Per evidence, ``(true positive, false positive, false negative)`` frames over every annotated hand–object pair."""
    evidence = {"contact or coupled": {str(AKG.RCC8_c), str(AKG.Motion_coupled)}, "coupled": {str(AKG.Motion_coupled)}}
    totals = {name: np.zeros(3, dtype=int) for name in evidence}
    paths = sorted((cad120_evar_dir / "all").rglob("*.json"))
    assert len(paths) == 8
    for path in paths:
        recording, grips = _grip_rows(path)
        for track in recording.ground_truth.relations:
            if track.subject not in HANDS or track.object is None:
                continue
            labelled = np.isin(track.labels, ["holding", "not_holding"])
            holding = track.labels == "holding"
            for name, kinds in evidence.items():
                found = np.zeros(recording.n_frames, dtype=bool)
                for hand, obj, kind, first, last in grips:
                    if (hand, obj) == (track.subject, track.object) and kind in kinds:
                        found |= (recording.frames >= first) & (recording.frames <= last)
                truth, said = holding[labelled], found[labelled]
                totals[name] += [(truth & said).sum(), (~truth & said).sum(), (truth & ~said).sum()]
    return totals


def _scores(tp: int, fp: int, fn: int) -> tuple[float, float, float]:
    precision, recall = tp / max(tp + fp, 1), tp / max(tp + fn, 1)
    return precision, recall, 2 * precision * recall / max(precision + recall, 1e-9)


@pytest.mark.shared
def test_grips_find_most_of_what_the_annotators_call_holding(counts):
    precision, recall, f1 = _scores(*counts["contact or coupled"])
    assert counts["contact or coupled"].sum() > 2000  # the annotated frames were read
    assert recall >= 0.70 and precision >= 0.55 and f1 >= 0.62, (precision, recall, f1)


@pytest.mark.shared
def test_coupling_is_a_grip_on_any_sensor(counts):
    precision, recall, _ = _scores(*counts["coupled"])
    assert precision >= 0.95 and recall >= 0.25, (precision, recall)
