"""The KIT reader on all ten real takes of subject 2, and its ground truth."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from activitykg.errors import RecordingError
from activitykg.grounding.readers import discover, kit, read
from activitykg.grounding.recording import Kind
from tests import shared

FRAMES = {0: 588, 1: 577, 2: 582, 3: 511, 4: 607, 5: 511, 6: 661, 7: 627, 8: 574, 9: 678}
NAMES = {"subject_2", "left hand_1", "right hand_1", "whisk_1", "bowl_1", "bottel_1"}


def box_gap(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """(T,) Euclidean gap between two (T, 2, 3) box tracks; 0 where they touch or overlap."""
    return np.linalg.norm(np.maximum(np.maximum(a[:, 0] - b[:, 1], b[:, 0] - a[:, 1]), 0.0), axis=1)


@pytest.fixture(scope="module")
def takes(kit_takes_dir):
    return {int(p.name.split("_")[1]): read(p) for p in kit.find_takes(kit_takes_dir)}


def test_all_ten_takes_with_their_frame_counts(takes):
    assert {t: r.n_frames for t, r in takes.items()} == FRAMES


def test_entities_hands_and_person(takes):
    for rec in takes.values():
        assert set(rec.ids) == NAMES
        hands = [e for e in rec.entities if e.kind is Kind.HAND]
        assert sorted(e.label for e in hands) == ["left hand", "right hand"]
        assert all(h.parent == "subject_2" for h in hands)
        bottle = rec.entity("bottel_1")
        assert bottle.label == "bottle" and bottle.properties["source_class"] == "bottel"
        assert rec.space.up == "-y" and rec.space.units == "m"


def test_timestamps_are_frame_over_rate(takes, kit_takes_dir):
    rec = takes[0]
    assert rec.times[0] == 0.0 and rec.times[30] == pytest.approx(1.0)
    fast = read(kit_takes_dir / "take_0", rate=60.0)
    assert fast.duration == pytest.approx(587 / 60)


def test_missing_objects_are_nan_not_positions(takes):
    rec = takes[3]  # whisk_1 is absent from frames 418 and 420
    whisk = rec.entity("whisk_1").boxes
    for frame in (418, 420):
        assert np.isnan(whisk[rec.frame_index(frame)]).all()
    assert np.isfinite(whisk[rec.frame_index(419)]).all()
    assert any("whisk_1 missing in 2 of 511" in note for note in rec.source.notes)
    assert (~rec.observed("whisk_1")).sum() == 2


def test_ground_truth_segments_cover_each_hand(takes):
    for rec in takes.values():
        for hand in ("left hand_1", "right hand_1"):
            segs = [s for s in rec.ground_truth.segments if s.actor == hand]
            assert segs[0].start_frame == 0 and segs[-1].end_frame == rec.frames[-1]
            assert all(a.end_frame + 1 == b.start_frame for a, b in itertools.pairwise(segs))
        labels = {s.label for s in rec.ground_truth.segments}
        assert {"approach", "lift", "hold", "pour", "stir", "place", "retreat", "idle"} <= labels
        # The ground truth spells the bottle right; the recording's instance is bottel_1.
        assert any(s.object == "bottel_1" for s in rec.ground_truth.segments)


def test_hand_boxes_touch_the_object_they_hold(takes):
    """While a hand lifts, holds or places an object, its box touches that object's box most of the time."""
    for rec in takes.values():
        for seg in rec.ground_truth.segments:
            if seg.label in ("lift", "hold", "place"):
                span = slice(rec.frame_index(seg.start_frame), rec.frame_index(seg.end_frame) + 1)
                gap = box_gap(rec.entity(seg.actor).boxes[span], rec.entity(seg.object).boxes[span])
                assert np.nanmedian(gap) < 0.01, (rec.id, seg)
                assert np.nanmean(gap < 0.05) > 0.5, (rec.id, seg)


def test_idle_right_hand_is_away_from_the_whisk_it_will_approach(takes):
    for rec in takes.values():
        first = next(s for s in rec.ground_truth.segments if s.actor == "right hand_1")
        assert first.label == "idle"
        span = slice(0, rec.frame_index(first.end_frame) + 1)
        assert np.nanmedian(box_gap(rec.entity("right hand_1").boxes[span], rec.entity("whisk_1").boxes[span])) > 0.03


def test_discover_finds_the_takes(kit_dir):
    assert len([p for p in discover(kit_dir) if kit.is_take(p)]) == 10


# -- the OptiTrack takes in the KIT layout: read as they come ------------------------------------------

OPTITRACK_TAKES = "optitrack_derived_data/subject0/task_1_k_cooking"


@pytest.fixture(scope="module")
def optitrack_dir():
    return shared.require(shared.OPTITRACK)


def test_optitrack_millimetres_classes_axes_and_ground_truth_are_found_from_the_data(optitrack_dir):
    rec = read(optitrack_dir / OPTITRACK_TAKES / "take_0", rate=60.0)
    hand = rec.entity("RightHand_4")
    assert hand.kind is Kind.HAND and hand.label == "right hand" and hand.properties["source_class"] == "RightHand"
    assert rec.entity("LeftHand_5").label == "left hand" and hand.parent == "subject0"
    # 100 x 200 x 50 mm boxes, read as metres.
    assert np.allclose(np.nanmedian(hand.boxes[:, 1] - hand.boxes[:, 0], axis=0), [0.1, 0.2, 0.05])
    assert any("millimetres" in note for note in rec.source.notes)
    assert rec.space.up == "+z" and rec.space.frame == "world" and rec.space.units == "m"
    assert "motion capture" in rec.source.sensor
    # The ground truth of subject0 lives under subject_0.
    assert rec.ground_truth is not None and "subject_0" in rec.ground_truth.source
    assert {s.actor for s in rec.ground_truth.segments} == {"RightHand_4", "LeftHand_5"}
    # Saying the units overrides the inference: the same numbers read as metres.
    as_metres = read(optitrack_dir / OPTITRACK_TAKES / "take_0", rate=60.0, units="m")
    assert np.allclose(as_metres.entity("RightHand_4").boxes, hand.boxes * 1000)
    with pytest.raises(RecordingError, match="units: is 'km' \\(expected one of m, mm\\)"):
        read(optitrack_dir / OPTITRACK_TAKES / "take_0", units="km")


def test_the_zed_takes_stay_metres_in_the_camera_frame(takes):
    rec = takes[0]
    assert rec.space.up == "-y" and rec.space.frame == "camera"
    assert not any("millimetres" in note for note in rec.source.notes) and "RGB-D" in rec.source.sensor


@pytest.mark.parametrize(("take", "problem"), [
    ("take_2", r"take_2\.json: right_hand segment 1 \(frame 25\): instance_name: names unknown entity 'whisk_4'"),
    ("take_5", r"take_5\.json: right_hand\[4\]: segment boundary 96 follows 112 \(boundaries go backwards"),
])
def test_the_faulty_optitrack_ground_truth_is_named_in_one_line(optitrack_dir, take, problem):
    with pytest.raises(RecordingError, match=problem) as raised:
        read(optitrack_dir / OPTITRACK_TAKES / take, rate=60.0)
    assert "\n" not in str(raised.value)
