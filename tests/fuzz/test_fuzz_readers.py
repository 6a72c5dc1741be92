"""Fuzzing the readers with mutated real recordings: KIT takes, NTU ``.skeleton`` files, CAD-120 evar
annotations, the native format, ROS bags and the bodies files read with them.

The property, for every mutated file: the reader raises an :class:`~activitykg.errors.ActivityKGError`
whose message is one line naming the file (what the CLI prints, with exit status 2), or it returns a
recording whose geometry is what the clean reader of :mod:`tests.fuzz.reference` finds in the file:
never another exception, a warning (they are errors in the suite) or a silently different value.
"""

from __future__ import annotations

import json
import tempfile
import tomllib
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from activitykg.errors import ActivityKGError
from activitykg.grounding.readers import native, read
from activitykg.grounding.readers.bodies import SHIPPED
from activitykg.grounding.recording import Kind
from activitykg.grounding.scenes import pass_the_cup
from tests import shared
from tests.fuzz import reference
from tests.fuzz.mutations import FUZZ, json_text, mutated_bytes, mutated_json, mutated_lines

pytestmark = pytest.mark.shared

#: Frames of the real take each example starts from (the take's first ones: hands and objects enter).
KIT_FRAMES = 12


def clear_error(error: BaseException, *names: str) -> None:
    """What the CLI shows as ``activitykg: error: …``: the project's error, one line, naming the input."""
    assert isinstance(error, ActivityKGError), repr(error)
    assert any(name in str(error) for name in names), str(error)  # one line as printed: errors.one_line


def same(a: np.ndarray, b: np.ndarray) -> bool:
    return a.shape == b.shape and bool(np.array_equal(a, b, equal_nan=True))


def outcome(path: Path, **options: object):
    """The recording, or the error (which must be a clear one) and ``None``."""
    try:
        return read(path, **options)
    except Exception as error:  # the property is about which exceptions there are
        clear_error(error, str(path))
        return None


# -- KIT ------------------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def kit_frames() -> list[list]:
    objects = shared.require(shared.KIT_TAKES) / "take_0" / "3d_objects"
    return [json.loads((objects / f"frame_{k}.json").read_text()) for k in range(KIT_FRAMES)]


@FUZZ
@given(data=st.data())
def test_kit_takes(kit_frames, data):
    frames = list(kit_frames)
    for _ in range(data.draw(st.integers(1, 3))):
        k = data.draw(st.integers(0, len(frames) - 1))
        frames[k] = data.draw(mutated_json(frames[k]))
    with tempfile.TemporaryDirectory() as folder:
        take = Path(folder) / "subject_1" / "task_1" / "take_0"
        (take / "3d_objects").mkdir(parents=True)
        for k, frame in enumerate(frames):
            (take / "3d_objects" / f"frame_{k}.json").write_text(json_text(frame))
        recording = outcome(take)
        if recording is None:
            return
        expected = reference.kit_boxes(take / "3d_objects")
        found = {e.id: e.boxes for e in recording.entities if e.boxes is not None}
        assert found.keys() == expected.keys()
        assert all(same(found[name], expected[name]) for name in expected)


# -- NTU ------------------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def ntu_text() -> str:
    """The two-person take (A056), cut to its first 4 frames."""
    lines = (shared.require(shared.NTU) / "S001C001P001R001A056.skeleton").read_text().splitlines()
    at, frames = 1, 4
    for _ in range(frames):
        bodies = int(lines[at])
        at += 1 + bodies * 27
    return "\n".join([str(frames), *lines[1:at]]) + "\n"


@FUZZ
@given(data=st.data())
def test_ntu_skeletons(ntu_text, data):
    text = data.draw(mutated_lines(ntu_text))
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "S001C001P001R001A056.skeleton"
        path.write_bytes(text.encode("utf-8", "surrogatepass"))
        recording = outcome(path)
        if recording is None:
            return
        expected = reference.ntu_joints(path)
        people = [e for e in recording.entities if e.kind is Kind.PERSON]
        assert len(people) == len(expected)
        assert all(same(person.points, joints) for person, joints in zip(people, expected, strict=True))


# -- CAD-120 evar ---------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def evar_doc() -> dict:
    """A real annotation cut to its first 20 frames (every per-frame list alike)."""
    path = next((shared.require(shared.CAD120_EVAR) / "all").rglob("0510175411.json"))
    doc = json.loads(path.read_text())
    for item in doc["locations"]:
        item["loc_list"] = item["loc_list"][:20]
    for key, field in (("relations", "rel_list"), ("attributes", "attr_list")):
        for item in doc.get(key, []):
            item[field] = item[field][:20]
    return doc


@FUZZ
@given(data=st.data())
def test_cad120_evar_annotations(evar_doc, data):
    doc = data.draw(mutated_json(evar_doc))
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "0510175411.json"
        path.write_text(json_text(doc))
        recording = outcome(path, format="cad120-evar")
        if recording is None:
            return
        expected = reference.evar_boxes(path)
        found = {e.id: e.boxes for e in recording.entities if e.boxes is not None}
        assert found.keys() == expected.keys()
        assert all(same(found[name], expected[name]) for name in expected)


# -- native ---------------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def native_doc() -> dict:
    with tempfile.TemporaryDirectory() as folder:
        return json.loads(native.write(pass_the_cup(0), Path(folder) / "scene.json").read_text())


def _values(spec: dict) -> np.ndarray:
    """An inline track as the format defines it: the flat values (null is NaN) in the given shape."""
    return np.array([np.nan if v is None else v for v in spec["values"]], dtype=float).reshape(spec["shape"])


def _focus(path: tuple) -> bool:
    """Mutate the header, the entities and the first few track values (the arrays are long)."""
    return not (len(path) > 4 and path[-2] == "values" and isinstance(path[-1], int) and path[-1] > 6)


@FUZZ
@given(data=st.data())
def test_native_recordings(native_doc, data):
    doc = data.draw(mutated_json(native_doc, focus=_focus))
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "scene.json"
        path.write_text(json_text(doc))
        recording = outcome(path)
        if recording is None:
            return
        assert same(recording.times, _values(doc["times"]))
        for entity, described in zip(recording.entities, doc["entities"], strict=True):
            assert entity.id == described["id"]
            for track, spec in described["tracks"].items():
                assert same(getattr(entity, track), _values(spec)), (entity.id, track)
        again = native.write(recording, Path(folder) / "again.json")  # what was read is what is written back
        assert same(read(again).times, recording.times)



# -- ROS bags -------------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def bag_bytes() -> bytes:
    """The first OptiTrack bag of the shared data (ROS 1, NatNet frames, 14 s at 60 Hz)."""
    bags = shared.require(shared.OPTITRACK) / "downsampled_60" / "downsampled_subject0"
    return min(bags.glob("*.bag")).read_bytes()


@FUZZ
@given(data=st.data())
def test_ros_bags(bag_bytes, data):
    damaged = data.draw(mutated_bytes(bag_bytes))
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "take.bag"
        path.write_bytes(damaged)
        recording = outcome(path)
        if recording is None:
            return
        stamps, expected = reference.natnet_points(path)
        assert recording.n_frames == len(stamps)
        assert same(recording.times, (np.array(stamps) - stamps[0]) / 1e9)
        found = {e.id: e.points for e in recording.entities if e.points is not None}
        assert found.keys() == expected.keys()
        assert all(same(found[name], expected[name]) for name in expected)


@pytest.fixture(scope="module")
def bag_path() -> Path:
    bags = shared.require(shared.OPTITRACK) / "downsampled_60" / "downsampled_subject0"
    return min(bags.glob("*.bag"))


@FUZZ
@given(text=mutated_lines((SHIPPED / "kit-optitrack.toml").read_text(encoding="utf-8")))
def test_bodies_files(bag_path, text):
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "bodies.toml"
        path.write_bytes(text.encode("utf-8", "surrogatepass"))
        try:
            recording = read(bag_path, bodies=str(path))
        except Exception as error:  # the property is about which exceptions there are
            clear_error(error, str(path), str(bag_path))
            return
        described = tomllib.loads(text).get("bodies", {})
        entities = {e.id: e for e in recording.entities}
        for name, entry in described.items():
            if any(c in name for c in "*?[") or name in tomllib.loads(text).get("ignore", []):
                continue
            entity = entities[entry.get("id", name)]  # each body the file names exactly is in the recording
            assert entity.label == entry.get("class", entity.label)
            assert entity.kind.value == entry.get("kind", entity.kind.value)
            assert entity.parent == entry.get("parent", entity.parent)
