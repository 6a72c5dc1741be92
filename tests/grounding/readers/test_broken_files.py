"""A corpus of corrupt, truncated and inconsistent recordings, each with the error it must give.

Every case writes a small broken file (derived from a valid one) and checks that reading it raises
:class:`RecordingError` whose message names the file and the place and field that are wrong, and
that the CLI reports it as one line on stderr with exit status 2.
"""

from __future__ import annotations

import json
import shutil
from collections.abc import Callable
from pathlib import Path

import pytest

from activitykg.errors import RecordingError
from activitykg.grounding.readers import native, read
from activitykg.grounding.scenes import pass_the_cup
from activitykg.kg.cli import main

_KIT_OBJECT = {"bounding_box": {"x0": 0.0, "x1": 0.1, "y0": 0.0, "y1": 0.1, "z0": 1.0, "z1": 1.1},
               "certainty": 1, "class_index": 4, "class_name": "whisk", "colour": [0, 0, 0],
               "instance_name": "whisk_1"}
_KIT_HAND = {**_KIT_OBJECT, "class_name": "right hand", "instance_name": "right hand_1"}


def kit_take(root: Path, frames: list[list[dict]] | None = None, gt: object | None = None) -> Path:
    """A KIT layout with one take (and optionally its ground truth); returns the take folder."""
    take = root / "derived" / "subject_1" / "task_1" / "take_0"
    (take / "3d_objects").mkdir(parents=True)
    for k, objects in enumerate(frames or [[_KIT_OBJECT, _KIT_HAND]] * 3):
        (take / "3d_objects" / f"frame_{k}.json").write_text(json.dumps(objects))
    if gt is not None:
        gt_dir = root / "ground_truth" / "subject_1" / "task_1"
        gt_dir.mkdir(parents=True)
        (gt_dir / "take_0.json").write_text(json.dumps(gt))
    return take


def with_box(**box) -> dict:
    return {**_KIT_OBJECT, "bounding_box": {**_KIT_OBJECT["bounding_box"], **box}}


def ntu_file(root: Path, edit: Callable[[list[str]], list[str]]) -> Path:
    joint = "0.1 0.2 3.0 200 200 800 500 1 0 0 0 2"
    frame = ["1", "72057594037931327 0 1 1 1 1 0 0.0 0.0 2", "25"] + [joint] * 25
    lines = edit(["2", *frame, *frame])
    path = root / "S001C001P001R001A005.skeleton"
    path.write_text("\n".join(lines) + "\n")
    return path


def evar_file(root: Path, **changes) -> Path:
    doc = {"person_id": "Subject1", "video_label": "x", "video_id": "123",
           "locations": [{"obj_id": "hand_1", "loc_list": [[1, 1, 5, 5]] * 3},
                         {"obj_id": "cup_1", "loc_list": [[3, 3, 5, 5]] * 3}],
           "relations": [{"obj_ids": ["hand_1", "cup_1"], "rel_list": ["holding"] * 3}], "attributes": []}
    doc.update(changes)
    path = root / "123.json"
    path.write_text(json.dumps(doc))
    return path


def native_file(root: Path, edit: Callable[[dict], None]) -> Path:
    path = native.write(pass_the_cup(0), root / "scene.json")
    doc = json.loads(path.read_text())
    edit(doc)
    path.write_text(json.dumps(doc))
    return path


def _set_box(doc: dict, entity: int, index: int, value: float) -> None:
    doc["entities"][entity]["tracks"]["boxes"]["values"][index] = value


GOOD_GT = {"right_hand": [0, [1, 4, "whisk_1"], 2]}

# (case id, writer of the broken file, text the error must contain)
CASES: list[tuple[str, Callable[[Path], Path], list[str]]] = [
    ("kit-truncated-json", lambda d: _truncate(kit_take(d) / "3d_objects" / "frame_1.json"),
     ["frame_1.json", "line 1", "not valid JSON"]),
    ("kit-frame-not-a-list", lambda d: _write(kit_take(d) / "3d_objects" / "frame_2.json", "{}").parent.parent,
     ["frame_2.json", "not a list"]),
    ("kit-missing-box", lambda d: kit_take(d, [[{k: v for k, v in _KIT_OBJECT.items() if k != "bounding_box"}]]),
     ["frame_0.json", "object 0", "bounding_box", "missing"]),
    ("kit-negative-size", lambda d: kit_take(d, [[_KIT_OBJECT], [with_box(x1=-0.5)]]),
     ["frame_1.json", "object 0 (whisk_1)", "bounding_box.x1", "negative box size"]),
    ("kit-coordinate-not-number", lambda d: kit_take(d, [[with_box(y0="0.3")]]),
     ["frame_0.json", "bounding_box.y0", "expected a number"]),
    ("kit-certainty-out-of-range", lambda d: kit_take(d, [[{**_KIT_OBJECT, "certainty": 1.5}]]),
     ["frame_0.json", "certainty", "expected 0..1"]),
    ("kit-class-changes", lambda d: kit_take(d, [[_KIT_OBJECT], [{**_KIT_OBJECT, "class_name": "bowl"}]]),
     ["frame_1.json", "class_name", "was 'whisk' before"]),
    ("kit-no-frames", lambda d: _only_dir(d / "take_9" / "3d_objects"), ["3d_objects", "no frame_K.json"]),
    ("kit-gt-unknown-entity", lambda d: kit_take(d, gt={"right_hand": [0, [1, 4, "spoon_1"], 2]}),
     ["take_0.json", "right_hand segment 0", "instance_name", "unknown entity 'spoon_1'"]),
    ("kit-gt-unknown-hand", lambda d: kit_take(d, gt={**GOOD_GT, "third_hand": [0, [0, None, None], 2]}),
     ["take_0.json", "third_hand", "which the recording lacks"]),
    ("kit-gt-boundaries-decrease", lambda d: kit_take(d, gt={"right_hand": [0, [1, 4, "whisk_1"], 2, [0, None, None], 1]}),
     ["take_0.json", "segment boundary 1 follows 2 (boundaries go backwards"]),
    ("kit-gt-bad-action", lambda d: kit_take(d, gt={"right_hand": [0, [99, 4, "whisk_1"], 2]}),
     ["take_0.json", "action_id", "expected 0..13"]),
    ("kit-gt-beyond-recording", lambda d: kit_take(d, gt={"right_hand": [0, [1, 4, "whisk_1"], 9]}),
     ["take_0.json", "frames 0..9 are not within 0..2"]),
    # Issue 17: a coordinate no scene has (it overflowed float32), one bad value in an otherwise good take,
    # a take of empty frames (it blamed the ground truth), an object id outside the ground truth's list.
    ("kit-coordinate-beyond-any-scene", lambda d: kit_take(d, [[_KIT_OBJECT], [with_box(z0=-1e300)]]),
     ["frame_1.json", "object 0 (whisk_1)", "bounding_box.z0", "is -1e+300", "expected within"]),
    ("kit-one-value-of-one-frame-not-a-number", lambda d: kit_take(d, [[_KIT_OBJECT], [with_box(z0="high")],
                                                                      [_KIT_OBJECT]]),
     ["frame_1.json", "object 0 (whisk_1)", "bounding_box.z0", 'is "high" (expected a number)']),
    ("kit-certainty-not-a-number", lambda d: kit_take(d, [[_KIT_OBJECT], [_KIT_OBJECT, {**_KIT_HAND, "certainty": "x"}]]),
     ["frame_1.json", "object 1 (right hand_1)", "certainty"]),
    ("kit-every-frame-empty", lambda d: kit_take(d, [[], [], []], gt=GOOD_GT),
     ["3d_objects", "lists no objects in any of its 3 frames"]),
    ("kit-gt-object-id-out-of-range", lambda d: kit_take(d, gt={"right_hand": [0, [1, 40, "whisk_1"], 2]}),
     ["take_0.json", "right_hand segment 0", "object_id", "is 40 (expected 0..15 or null)"]),
    ("ntu-wrong-joint-count", lambda d: ntu_file(d, lambda ls: [*ls[:3], "24", *ls[4:]]),
     ["A005.skeleton", "line 4", "joint count"]),
    ("ntu-truncated", lambda d: ntu_file(d, lambda ls: ls[:40]), ["A005.skeleton", "ends early"]),
    ("ntu-not-a-number", lambda d: ntu_file(d, lambda ls: [*ls[:10], "0.1 0.2 x 1 1 1 1 1 0 0 0 2", *ls[11:]]),
     ["A005.skeleton", "line 11", "expected 12 numbers"]),
    ("ntu-extra-data", lambda d: ntu_file(d, lambda ls: [*ls, "1"]), ["A005.skeleton", "data after the 2 frames"]),
    ("ntu-bad-frame-count", lambda d: ntu_file(d, lambda ls: ["two", *ls[1:]]), ["A005.skeleton", "line 1", "frame count"]),
    ("evar-negative-width", lambda d: evar_file(d, locations=[{"obj_id": "hand_1", "loc_list": [[1, 1, -5, 5]]}]),
     ["123.json", "locations[0] (hand_1) frame 1", "negative"]),
    ("evar-frame-count-mismatch", lambda d: evar_file(d, locations=[{"obj_id": "hand_1", "loc_list": [[1, 1, 5, 5]] * 3},
                                                                  {"obj_id": "cup_1", "loc_list": [[1, 1, 5, 5]] * 2}]),
     ["123.json", "locations[1] (cup_1)", "has 2 frames but hand_1 has 3"]),
    ("evar-relation-unknown-entity", lambda d: evar_file(d, relations=[{"obj_ids": ["hand_1", "bowl_9"], "rel_list": ["apart"] * 3}]),
     ["123.json", "relations[0]", "unknown entity 'bowl_9'"]),
    ("native-times-not-increasing", lambda d: native_file(d, lambda doc: doc["times"]["values"].__setitem__(5, 0.0)),
     ["scene.json", "frame 5", "times", "strictly increasing"]),
    ("native-newer-version", lambda d: native_file(d, lambda doc: doc.update(version=2)),
     ["scene.json", "version", "reads version 1"]),
    ("native-negative-box", lambda d: native_file(d, lambda doc: _set_box(doc, 2, 0, 9.0)),
     ["scene.json", "cup.boxes", "negative box size", "frame 0"]),
    ("native-wrong-joint-count", lambda d: native_file(d, lambda doc: doc["entities"][0]["tracks"]["points"].update(
        shape=[doc["entities"][0]["tracks"]["points"]["shape"][0], 75, 1])),
     ["scene.json", "entity 'Person1'", "points", "expected"]),
    ("native-unknown-kind", lambda d: native_file(d, lambda doc: doc["entities"][2].update(kind="robot")),
     ["scene.json", "entities[2]", "kind", "'robot'"]),
    ("native-gt-unknown-entity", lambda d: native_file(d, lambda doc: doc["ground_truth"]["segments"][0].update(object="mug")),
     ["scene.json", "segment 0 (reach_for)", "object", "unknown entity 'mug'"]),
    ("native-coordinate-beyond-any-scene", lambda d: native_file(d, lambda doc: _set_box(doc, 2, 3, 2.5e4)),
     ["scene.json", "frame 0", "cup.boxes", "is 25000 (expected within ±10000 m"]),
    ("native-unknown-units", lambda d: native_file(d, lambda doc: doc["space"].update(units="furlongs")),
     ["scene.json", "space.units", "'furlongs'", "expected one of m, cm, mm, px"]),
    ("native-shape-mismatch", lambda d: native_file(d, lambda doc: doc["frames"]["values"].pop()),
     ["scene.json", "frames", "does not fit"]),
    ("empty-json", lambda d: _write(d / "x.json", ""), ["x.json", "is empty"]),
    ("unknown-suffix", lambda d: _write(d / "notes.txt", "hello"), ["notes.txt", "unknown suffix"]),
    ("unknown-json", lambda d: _write(d / "other.json", '{"a": 1}'), ["other.json", "no known recording format"]),
]


def _write(path: Path, text: str) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    return path


def _truncate(path: Path) -> Path:
    path.write_text(path.read_text()[:57])
    return path.parent.parent


def _only_dir(path: Path) -> Path:
    path.mkdir(parents=True)
    return path.parent


def test_the_corpus_is_large_enough():
    assert len(CASES) >= 15


@pytest.mark.parametrize("case", CASES, ids=[c[0] for c in CASES])
def test_broken_file_gives_its_error(tmp_path, case):
    _, write, expected = case
    path = write(tmp_path)
    with pytest.raises(RecordingError) as raised:
        read(path)
    message = str(raised.value)
    for text in expected:
        assert text in message, f"{text!r} not in {message!r}"


@pytest.mark.parametrize("case", CASES, ids=[c[0] for c in CASES])
def test_cli_prints_one_line_and_exits_2(tmp_path, case, capsys):
    path = case[1](tmp_path)
    with pytest.raises(SystemExit) as exited:
        main(["info", str(path)])
    assert exited.value.code == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("activitykg: error: ") and "\n" not in err and "Traceback" not in err


def test_a_good_kit_take_passes(tmp_path):
    rec = read(kit_take(tmp_path, gt=GOOD_GT))
    assert rec.n_frames == 3 and rec.ground_truth.segments[0].object == "whisk_1"


def test_duplicated_object_keeps_the_most_certain_box(tmp_path):
    doubtful = {**with_box(x0=0.05), "certainty": 0.4}
    rec = read(kit_take(tmp_path, [[doubtful, _KIT_OBJECT], [_KIT_OBJECT, doubtful], [_KIT_OBJECT]]))
    boxes = rec.entity("whisk_1").boxes
    assert (boxes[:, 0, 0] == 0.0).all()
    assert any("listed more than once in 2 frame(s)" in n for n in rec.source.notes)


def test_a_ground_truth_object_id_of_another_class_is_noted(tmp_path):
    """The object id says bowl (0), the instance name the whisk: scored by the name, and said so (issue 17)."""
    rec = read(kit_take(tmp_path, gt={"right_hand": [0, [1, 0, "whisk_1"], 1, [5, 4, "whisk_1"], 2]}))
    notes = [n for n in rec.source.notes if "object_id" in n]
    assert notes == [("take_0.json: right_hand segment 0 (frame 0): object_id 0 (bowl) is not the class of "
                      "instance_name 'whisk_1' (whisk); scored by the instance name")]
    assert [s.object for s in rec.ground_truth.segments] == ["whisk_1", "whisk_1"]
    assert not [n for n in read(kit_take(tmp_path / "good", gt=GOOD_GT)).source.notes if "object_id" in n]


def test_unknown_cad120_labels_are_noted(tmp_path):
    path = evar_file(tmp_path, relations=[{"obj_ids": ["hand_1", "cup_1"], "rel_list": ["holding", "hodling", ""]}],
                     attributes=[{"obj_id": "cup_1", "attr_list": ["open", "ajar", "ajar"]}])
    notes = read(path).source.notes
    assert notes == (("hand_1–cup_1: 'hodling' (1 frames) not a CAD-120 relation label (known: holding, "
                      "not_holding, contacting, apart, containing, separate)"),
                     "cup_1: 'ajar' (2 frames) not a CAD-120 attribute label (known: closed, open)")
    (tmp_path / "good").mkdir()
    assert read(evar_file(tmp_path / "good")).source.notes == ()


def test_reader_options_are_checked(tmp_path):
    with pytest.raises(RecordingError, match="no option rate"):
        read(ntu_file(tmp_path, lambda ls: ls), rate=60.0)
    take = kit_take(tmp_path / "k")
    for rate in (0.0, -1.0, float("inf"), float("nan"), 1e-300):  # inf once said "times: 0.0 does not increase"
        with pytest.raises(RecordingError, match=r"rate: is .* \(expected a frame rate in Hz from 0.001 to 1e\+06\)"):
            read(take, rate=rate)


def test_missing_path(tmp_path):
    with pytest.raises(RecordingError, match="does not exist"):
        read(tmp_path / "nothing.skeleton")
    shutil.rmtree(tmp_path)


def test_errors_cross_process_boundaries_intact():
    """Worker processes return errors pickled: the rebuilt error says the same."""
    import pickle

    error = RecordingError("take_3/frame_1.json", "is not valid JSON", where="line 1", field="bounding_box")
    back = pickle.loads(pickle.dumps(error))
    assert type(back) is RecordingError and str(back) == str(error) and back.field == "bounding_box"
