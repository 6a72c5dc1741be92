"""ROS bags: small ROS 1 and ROS 2 bags written with rosbags' writers read back exactly; bad bags in one line;
the shared OptiTrack bags against the KIT-layout frames made from them (1e-6 m)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from activitykg.errors import ConfigError, RecordingError
from activitykg.grounding.readers import bodies as bodies_file
from activitykg.grounding.readers import detect_format, discover, read
from activitykg.grounding.recording import Kind
from activitykg.kg.evaluate import bag_ground_truth
from tests import shared

rosbags = pytest.importorskip("rosbags")
from rosbags.rosbag1 import Writer as Writer1  # noqa: E402
from rosbags.rosbag2 import StoragePlugin  # noqa: E402
from rosbags.rosbag2 import Writer as Writer2  # noqa: E402
from rosbags.typesys import Stores, get_types_from_msg, get_typestore  # noqa: E402

#: A mocap bridge's frame of named rigid bodies, as a custom type no typestore knows.
BODIES_MSG = """std_msgs/Header header
Body[] bodies
================================================================================
MSG: mocap_msgs/Body
string name
geometry_msgs/Pose pose
float32 error
bool track_valid
"""
BODY_MSG = "string name\ngeometry_msgs/Pose pose\nfloat32 error\nbool track_valid\n"
T0 = 1_700_000_000  # seconds since the epoch of the first stamp
#: Quaternions (w, x, y, z) that are exactly unit in floating point.
QUATS = [(1.0, 0.0, 0.0, 0.0), (0.5, 0.5, 0.5, 0.5), (0.0, 0.0, 0.0, 1.0), (0.5, -0.5, 0.5, -0.5)]


def _typestore(ros: int):
    store = get_typestore(Stores.ROS1_NOETIC if ros == 1 else Stores.ROS2_HUMBLE)
    if ros == 1:
        store.register(get_types_from_msg(BODIES_MSG, "mocap_msgs/msg/Bodies"))
        if "tf2_msgs/msg/TFMessage" not in store.fielddefs:  # not in rosbags' Noetic store
            store.register(get_types_from_msg("geometry_msgs/TransformStamped[] transforms", "tf2_msgs/msg/TFMessage"))
    else:  # a ROS 2 .msg names nested types with their package
        store.register(get_types_from_msg(BODY_MSG, "mocap_msgs/msg/Body"))
        store.register(get_types_from_msg("std_msgs/Header header\nmocap_msgs/Body[] bodies\n",
                                          "mocap_msgs/msg/Bodies"))
    return store


def _header(t, ros: int, stamp_ns: int, frame: str):
    time = t["builtin_interfaces/msg/Time"](sec=stamp_ns // 10**9, nanosec=stamp_ns % 10**9)
    if ros == 1:
        return t["std_msgs/msg/Header"](seq=0, stamp=time, frame_id=frame)
    return t["std_msgs/msg/Header"](stamp=time, frame_id=frame)


def _pose(t, x, q):
    return t["geometry_msgs/msg/Pose"](position=t["geometry_msgs/msg/Point"](x=x[0], y=x[1], z=x[2]),
                                       orientation=t["geometry_msgs/msg/Quaternion"](w=q[0], x=q[1], y=q[2], z=q[3]))


def _transform(t, ros, stamp, parent, child, x, q):
    return t["geometry_msgs/msg/TransformStamped"](
        header=_header(t, ros, stamp, parent), child_frame_id=child,
        transform=t["geometry_msgs/msg/Transform"](translation=t["geometry_msgs/msg/Vector3"](x=x[0], y=x[1], z=x[2]),
                                                   rotation=t["geometry_msgs/msg/Quaternion"](w=q[0], x=q[1], y=q[2],
                                                                                              z=q[3])))


#: Per frame: stamp (ns), the mocap bodies (name, position, quaternion, error, valid), the cup's pose, the tf pose.
FRAMES = [
    (T0 * 10**9 + 0, [("HandRight", (0.1, 0.2, 0.3), QUATS[0], 0.001, True),
                      ("Bottle_1", (-0.5, 0.25, 0.75), QUATS[1], 0.002, True)], (1.0, 2.0, 3.0), QUATS[2]),
    (T0 * 10**9 + 16_666_667, [("HandRight", (0.125, 0.25, 0.375), QUATS[3], 0.0005, True),
                               ("Bottle_1", (0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 0.0), 0.0, False)],
     (1.5, 2.5, 3.5), QUATS[1]),
    (T0 * 10**9 + 33_333_334, [("HandRight", (0.5, 0.5, 0.5), QUATS[1], 0.25, True),
                               ("Bottle_1", (-0.5, 0.5, 0.875), QUATS[0], 0.003, True),
                               ("Bottle_1", (-0.4, 0.4, 0.8), QUATS[0], 0.004, True)],  # listed twice: less certain
     (2.0, 3.0, 4.0), QUATS[0]),
]


def _messages(store, ros: int):
    """``(topic, msgtype, receive time, message)`` of a small recording: mocap frames, a PoseStamped, tf."""
    t = store.types
    out = []
    static = t["tf2_msgs/msg/TFMessage"](transforms=[
        _transform(t, ros, FRAMES[0][0], "world", "table", (0.0, 0.0, 0.5), QUATS[0])])
    out.append(("/tf_static", "tf2_msgs/msg/TFMessage", FRAMES[0][0], static))
    for stamp, bodies, cup, q in FRAMES:
        frame = t["mocap_msgs/msg/Bodies"](header=_header(t, ros, stamp, "world"), bodies=[
            t["mocap_msgs/msg/Body"](name=n, pose=_pose(t, x, qq), error=e, track_valid=v) for n, x, qq, e, v in bodies])
        out.append(("/mocap/bodies", "mocap_msgs/msg/Bodies", stamp + 1000, frame))
        out.append(("/cup/pose", "geometry_msgs/msg/PoseStamped", stamp + 2000,
                    t["geometry_msgs/msg/PoseStamped"](header=_header(t, ros, stamp, "world"), pose=_pose(t, cup, q))))
        # a spoon on the table, relative to the table frame of /tf_static
        out.append(("/tf", "tf2_msgs/msg/TFMessage", stamp + 3000, t["tf2_msgs/msg/TFMessage"](transforms=[
            _transform(t, ros, stamp, "table", "spoon", (cup[0] / 10, 0.0, 0.0), q)])))
    return out


def write_bag(path: Path, ros: int, storage: str = "sqlite3") -> Path:
    """A small bag of every supported kind of pose topic, with rosbags' own writer."""
    store = _typestore(ros)
    messages = _messages(store, ros)
    if ros == 1:
        with Writer1(path) as writer:
            connections = {}
            for topic, msgtype, received, message in messages:
                if topic not in connections:
                    connections[topic] = writer.add_connection(topic, msgtype, typestore=store)
                writer.write(connections[topic], received, store.serialize_ros1(message, msgtype))
        return path
    plugin = StoragePlugin.MCAP if storage == "mcap" else StoragePlugin.SQLITE3
    with Writer2(path, version=9, storage_plugin=plugin) as writer:
        connections = {}
        for topic, msgtype, received, message in messages:
            if topic not in connections:
                connections[topic] = writer.add_connection(topic, msgtype, typestore=store)
            writer.write(connections[topic], received, store.serialize_cdr(message, msgtype))
    return path


def _quat_matrix(q):
    w, x, y, z = q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


@pytest.mark.parametrize(("ros", "storage"), [(1, ""), (2, "sqlite3"), (2, "mcap")])
def test_a_written_bag_reads_back_exactly(tmp_path, ros, storage):
    path = write_bag(tmp_path / ("take.bag" if ros == 1 else f"take_{storage}"), ros, storage)
    assert detect_format(path) == "rosbag" and discover(tmp_path) == [path]
    rec = read(path)
    assert rec.n_frames == 3 and rec.frames.tolist() == [0, 1, 2] and rec.space.up == "+z"
    stamps = np.array([f[0] for f in FRAMES])
    np.testing.assert_array_equal(rec.times, (stamps - stamps[0]) / 1e9)  # header stamps, not receive times
    assert rec.source.origin == "2023-11-14T22:13:20.000000000Z"
    assert set(rec.ids) == {"HandRight", "Bottle_1", "cup/pose", "table", "spoon"}
    hand, bottle, cup = rec.entity("HandRight"), rec.entity("Bottle_1"), rec.entity("cup/pose")
    assert (hand.kind, hand.label, bottle.kind, bottle.label) == (Kind.HAND, "right hand", Kind.OBJECT, "bottle")
    np.testing.assert_array_equal(hand.points, [b[0][1] for _, b, _, _ in [(0, [f[1][0]], 0, 0) for f in FRAMES]])
    np.testing.assert_array_equal(hand.orientation, [f[1][0][2] for f in FRAMES])
    # float32 errors become confidences 1 - error
    np.testing.assert_allclose(hand.confidence, [1 - f[1][0][3] for f in FRAMES], atol=1e-7)
    # the invalid sample is NaN, not its placeholder; the duplicate keeps the more certain sample
    np.testing.assert_array_equal(bottle.points, [[-0.5, 0.25, 0.75], [np.nan] * 3, [-0.5, 0.5, 0.875]])
    assert np.isnan(bottle.orientation[1]).all() and bottle.confidence[1] == 0.0
    np.testing.assert_array_equal(cup.points, [f[2] for f in FRAMES])
    np.testing.assert_array_equal(cup.orientation, [f[3] for f in FRAMES])
    assert cup.confidence is None  # a PoseStamped has no error estimate
    # /tf_static holds for every frame; the spoon's tf pose is composed onto it
    np.testing.assert_array_equal(rec.entity("table").points, [[0.0, 0.0, 0.5]] * 3)
    np.testing.assert_allclose(rec.entity("spoon").points, [[f[2][0] / 10, 0.0, 0.5] for f in FRAMES])
    notes = " | ".join(rec.source.notes)
    assert "Bottle_1 not tracked (invalid) in 1 frame(s)" in notes and "Bottle_1 listed more than once" in notes


def test_a_bodies_file_gives_ids_classes_parents_and_extents_that_turn_with_the_body(tmp_path):
    path = write_bag(tmp_path / "take.bag", 1)
    spec = tmp_path / "bodies.toml"
    spec.write_text("""
ignore = ["table", "spoon"]
[world]
up = "+z"
[bodies.HandRight]
id = "RightHand_1"
parent = "Person1"
box = [0.1, 0.2, 0.4]
[bodies."Bottle*"]
class = "bottle"
radius = 0.05
up = "initial"
[bodies."cup/pose"]
id = "cup_1"
class = "cup"
properties = { contents = "liquid" }
up = [0.0, 1.0, 0.0]
""", encoding="utf-8")
    rec = read(path, bodies=spec)
    assert rec.ids == ("Person1", "RightHand_1", "Bottle_1", "cup_1")
    person, hand, bottle, cup = rec.entities
    assert person.kind is Kind.PERSON and person.points is None and hand.parent == "Person1"
    assert hand.properties["tracked_name"] == "HandRight" and cup.properties["contents"] == "liquid"
    for t, (_, bodies, _, _) in enumerate(FRAMES):
        x, q = np.array(bodies[0][1]), bodies[0][2]
        half = 0.5 * np.abs(_quat_matrix(q)) @ np.array([0.1, 0.2, 0.4])
        np.testing.assert_allclose(hand.boxes[t], [x - half, x + half], atol=1e-12)
    # frame 1: QUATS[3] turns the box: its 0.4 m side no longer stands along z
    assert hand.boxes[1, 1, 2] - hand.boxes[1, 0, 2] != pytest.approx(0.4)
    np.testing.assert_allclose(bottle.boxes[0], [np.array(FRAMES[0][1][1][1]) - 0.05,
                                                 np.array(FRAMES[0][1][1][1]) + 0.05])
    assert cup.boxes is None and cup.points is not None  # no extent: a point entity
    # "initial": the world's up as the bottle saw it first (QUATS[1] maps its y axis to up)
    np.testing.assert_allclose([float(v) for v in bottle.properties["upright"].split()], [0, 1, 0], atol=1e-12)
    assert cup.properties["upright"] == "0 1 0"


def test_bodies_files_are_checked_key_by_key(tmp_path):
    cases = {
        '[bodies.a]\nkind = "robot"\n': r"bodies\.a\.kind: is 'robot' \(expected one of hand, object, person\)",
        '[bodies.a]\nbox = [0.1, 0.2]\n': r"bodies\.a\.box: is \[0\.1, 0\.2\] \(expected three positive",
        '[bodies.a]\nradius = -1\n': r"bodies\.a\.radius: is -1",
        '[bodies.a]\nbox = [1, 1, 1]\nradius = 1\n': "has both box and radius",
        '[bodies.a]\ncolour = "red"\n': r"bodies\.a\.colour: unknown key",
        '[world]\nup = "up"\n': r"world\.up: is 'up'",
        '[bodies.a]\nup = [0, 0, 0]\n': r"bodies\.a\.up: is \[0, 0, 0\]",
        'frame = "map"\n': "frame: is not a key of a bodies file",
    }
    for text, problem in cases.items():
        spec = tmp_path / "b.toml"
        spec.write_text(text, encoding="utf-8")
        with pytest.raises(ConfigError, match=problem):
            bodies_file.load(spec)
    with pytest.raises(ConfigError, match="no bodies file 'mocap' ships with activitykg \\(known: kit-optitrack"):
        bodies_file.load("mocap")
    assert bodies_file.load("kit-optitrack").body("HandRight").id == "RightHand_4"


def test_names_say_the_class_and_whether_a_body_is_a_hand():
    assert [bodies_file.class_from_name(n) for n in ("RightHand_4", "HandLeft", "left_hand", "whisk_2", "Bowl",
                                                      "cutting_board_1", "base_link")] == [
        "right hand", "left hand", "left hand", "whisk", "bowl", "cutting board", "base link"]
    assert bodies_file.default_body("hand").kind is Kind.HAND
    assert bodies_file.default_body("handle_3").kind is Kind.OBJECT


# -- bad bags ---------------------------------------------------------------------------------------------

def _one_line(err: RecordingError, path: Path) -> str:
    text = str(err)
    assert "\n" not in text and text.startswith(str(path))
    return text


def test_truncated_and_unindexed_bags_are_one_line_each(tmp_path):
    data = write_bag(tmp_path / "good.bag", 1).read_bytes()
    truncated = tmp_path / "truncated.bag"
    truncated.write_bytes(data[: len(data) // 2])
    with pytest.raises(RecordingError) as err:
        read(truncated)
    assert "is truncated or damaged" in _one_line(err.value, truncated)
    # a recording cut short never wrote its index: the bag header's index_pos is 0
    unindexed, at = tmp_path / "unindexed.bag", data.find(b"index_pos=") + len(b"index_pos=")
    unindexed.write_bytes(data[:at] + bytes(8) + data[at + 8:])
    with pytest.raises(RecordingError) as err:
        read(unindexed)
    assert "is not indexed" in _one_line(err.value, unindexed) and "rosbag reindex" in str(err.value)
    empty = tmp_path / "empty.bag"
    empty.write_bytes(b"")
    with pytest.raises(RecordingError, match=r"empty\.bag: cannot be opened as a ROS bag"):
        read(empty)


def test_a_damaged_message_names_its_topic_and_index(tmp_path):
    store = get_typestore(Stores.ROS1_NOETIC)
    path = tmp_path / "damaged.bag"
    with Writer1(path) as writer:
        connection = writer.add_connection("/cup/pose", "geometry_msgs/msg/PoseStamped", typestore=store)
        good = store.serialize_ros1(_messages(_typestore(1), 1)[2][3], "geometry_msgs/msg/PoseStamped")
        writer.write(connection, 1, good)
        writer.write(connection, 2, good[:20])
    with pytest.raises(RecordingError) as err:
        read(path)
    assert "topic /cup/pose message 1: cannot be decoded as geometry_msgs/msg/PoseStamped" in _one_line(err.value,
                                                                                                         path)


def test_a_bag_without_poses_or_with_an_undefined_type_says_so(tmp_path):
    store = get_typestore(Stores.ROS1_NOETIC)
    chatter = tmp_path / "chatter.bag"
    with Writer1(chatter) as writer:
        connection = writer.add_connection("/chatter", "std_msgs/msg/String", typestore=store)
        writer.write(connection, 1, store.serialize_ros1(store.types["std_msgs/msg/String"](data="hi"),
                                                         "std_msgs/msg/String"))
    with pytest.raises(RecordingError) as err:
        read(chatter)
    assert "has no topic with poses (topics: /chatter (std_msgs/msg/String)" in _one_line(err.value, chatter)
    undefined = tmp_path / "undefined.bag"
    with Writer1(undefined) as writer:  # the md5 of an empty definition: a connection that carries none
        connection = writer.add_connection("/things", "my_msgs/msg/Thing", msgdef="",
                                           md5sum="d41d8cd98f00b204e9800998ecf8427e")
        writer.write(connection, 1, bytes(8))
    with pytest.raises(RecordingError) as err:
        read(undefined)
    assert "topic /things: has type my_msgs/msg/Thing without a definition" in _one_line(err.value, undefined)
    with pytest.raises(RecordingError, match=r"has no topic /odom \(topics: "):
        read(write_bag(tmp_path / "t.bag", 1), topics=["/odom"])


def test_a_vanishing_body_is_nan_with_a_note_and_a_missing_described_body_is_an_error(tmp_path):
    store = _typestore(1)
    t, path = store.types, tmp_path / "vanish.bag"
    with Writer1(path) as writer:
        connection = writer.add_connection("/mocap/bodies", "mocap_msgs/msg/Bodies", typestore=store)
        for k in range(5):
            present = [("Cup", (0.0, 0.0, float(k)), QUATS[0], 0.0, True)] + (
                [("Spoon", (1.0, 0.0, 0.0), QUATS[0], 0.0, True)] if k < 2 else [])
            message = t["mocap_msgs/msg/Bodies"](header=_header(t, 1, 10**9 * (k + 1), "world"), bodies=[
                t["mocap_msgs/msg/Body"](name=n, pose=_pose(t, x, q), error=e, track_valid=v)
                for n, x, q, e, v in present])
            writer.write(connection, 10**9 * (k + 1), store.serialize_ros1(message, "mocap_msgs/msg/Bodies"))
    rec = read(path)
    assert np.isnan(rec.entity("Spoon").points[2:]).all() and np.isfinite(rec.entity("Spoon").points[:2]).all()
    assert "Spoon vanishes after frame 1 (/mocap/bodies message 1): NaN for the last 3 frames" in rec.source.notes
    spec = tmp_path / "b.toml"
    spec.write_text('[bodies.Fork]\nclass = "fork"\n', encoding="utf-8")
    with pytest.raises(RecordingError, match=r"vanish\.bag: holds no body 'Fork', which .*b\.toml describes \(the "
                                             r"bag's bodies: Cup, Spoon\)"):
        read(path, bodies=spec)


def test_bodies_in_unconnected_frames_cannot_be_related(tmp_path):
    store = get_typestore(Stores.ROS1_NOETIC)
    t, path = store.types, tmp_path / "frames.bag"
    with Writer1(path) as writer:
        for topic, frame in (("/a/pose", "map"), ("/b/pose", "camera")):
            connection = writer.add_connection(topic, "geometry_msgs/msg/PoseStamped", typestore=store)
            message = t["geometry_msgs/msg/PoseStamped"](header=_header(t, 1, 10**9, frame),
                                                         pose=_pose(t, (0, 0, 0), QUATS[0]))
            writer.write(connection, 10**9, store.serialize_ros1(message, "geometry_msgs/msg/PoseStamped"))
    with pytest.raises(RecordingError, match=r"has bodies in 2 frames that no transform connects \(map: a/pose; "
                                             r"camera: b/pose\)"):
        read(path)
    assert read(path, topics=["/a/pose"]).ids == ("a/pose",)


# -- the shared OptiTrack bags ------------------------------------------------------------------------------

@pytest.mark.shared
def test_bag_positions_equal_the_kit_layout_frame_of_the_same_index():
    bags = discover(shared.require(shared.OPTITRACK_BAGS))
    takes = shared.require(shared.OPTITRACK_TAKES)
    assert len(bags) == 10 and bags == sorted(bags, key=lambda p: p.name)
    for i, bag in enumerate(bags):
        rec = read(bag, bodies="kit-optitrack")
        files = sorted((takes / f"take_{i}" / "3d_objects").glob("frame_*.json"), key=lambda p: int(p.stem[6:]))
        assert rec.n_frames == len(files), bag.name  # one frame per message holding a body
        assert 59.9 < rec.source.rate < 60.1 and rec.source.origin.startswith("2024-09-12T")
        stale = 0
        for k, file in enumerate(files):
            kept: dict[str, tuple[float, np.ndarray]] = {}
            for obj in json.loads(file.read_text(encoding="utf-8")):  # a name listed twice: the more certain
                b = obj["bounding_box"]
                centre = np.array([b["x0"] + b["x1"], b["y0"] + b["y1"], b["z0"] + b["z1"]]) / 2000  # mm -> m
                if obj["instance_name"] not in kept or obj["certainty"] > kept[obj["instance_name"]][0]:
                    kept[obj["instance_name"]] = (obj["certainty"], centre)
            for name, (certainty, centre) in kept.items():
                point = rec.entity(name).points[k]
                if np.isnan(point).all():  # untracked in the bag; the layout kept the stale position, error 0
                    assert certainty == 1.0, (bag.name, k, name)
                    stale += 1
                else:
                    assert np.abs(point - centre).max() <= 1e-6, (bag.name, k, name)
        assert stale < rec.n_frames, bag.name


@pytest.mark.shared
def test_bags_pair_with_the_ground_truth_takes_by_file_name_order(tmp_path):
    bags = discover(shared.require(shared.OPTITRACK_BAGS))
    truth = shared.require(shared.OPTITRACK_TRUTH)
    pairs = bag_ground_truth(list(reversed(bags)), truth)
    assert [pairs[b].name for b in bags] == [f"take_{i}.json" for i in range(10)]
    rec = read(bags[0], bodies="kit-optitrack", ground_truth=pairs[bags[0]])
    assert {s.actor for s in rec.ground_truth.segments} == {"RightHand_4", "LeftHand_5"}
    assert rec.ground_truth.segments[-1].end_frame == rec.n_frames - 1  # the truth counts the bag's frames
    with pytest.raises(RecordingError, match=r"expected take_0 … take_10\.json"):
        bag_ground_truth([*bags, tmp_path / "extra.bag"], truth)


@pytest.mark.shared
def test_info_ground_and_build_work_on_a_shared_bag(cli, tmp_path):
    bag = sorted(shared.require(shared.OPTITRACK_BAGS).glob("*.bag"))[0]
    status, out, err = cli("info", str(bag), "--bodies", "kit-optitrack")
    assert status == 0, err
    assert "RightHand_4" in out and "starts     2024-09-12T11:42:51.312374529Z" in out and "up +z" in out
    fluents = tmp_path / "fluents.csv"
    status, out, err = cli("ground", str(bag), "--bodies", "kit-optitrack", "--fluents-out", str(fluents))
    assert status == 0, err
    assert "motion:tilted" in fluents.read_text(encoding="utf-8")
    status, out, err = cli("build", str(bag), "--bodies", "kit-optitrack", "--store", str(tmp_path / "store"),
                           "--classifier", "none")
    assert status == 0, err
    status, _, err = cli("info", str(bag), "--bodies", "nothing-like-this")
    assert status == 2 and "no bodies file 'nothing-like-this'" in err and len(err.strip().splitlines()) == 1


@pytest.mark.shared
def test_evaluate_scores_a_folder_of_bags_against_their_takes(cli, tmp_path):
    # take_2 and take_5 of the shared ground truth are faulty (names the recording lacks, boundaries going
    # back): the other eight, renumbered so that bag i in file-name order is still take_i.
    bags = sorted(shared.require(shared.OPTITRACK_BAGS).glob("*.bag"))
    truth = shared.require(shared.OPTITRACK_TRUTH)
    (tmp_path / "bags").mkdir()
    (tmp_path / "truth").mkdir()
    for i, k in enumerate(k for k in range(10) if k not in (2, 5)):
        (tmp_path / "bags" / bags[k].name).symlink_to(bags[k])
        (tmp_path / "truth" / f"take_{i}.json").symlink_to(truth / f"take_{k}.json")
    out = tmp_path / "bags.json"
    status, stdout, err = cli("evaluate", str(tmp_path / "bags"), "--format", "rosbag", "--bodies", "kit-optitrack",
                              "--ground-truth", str(tmp_path / "truth"), "--workers", "2", "--out", str(out))
    assert status == 0, err
    result = json.loads(out.read_text(encoding="utf-8"))
    classes = {c["action"]: c for c in result["classes"]}
    assert len(result["recordings"]) == 8 and "8 recordings" in stdout
    # Issue 13: at least what the KIT-layout frames made from the same bags score (the same eight takes).
    layout = tmp_path / "layout.json"
    status, _, err = cli("evaluate", str(shared.require(shared.OPTITRACK / "optitrack_derived_data")), "--format", "kit",
                         "--rate", "60", "--workers", "2", "--out", str(layout))
    assert status == 1, err  # the two faulty takes skipped
    assert result["macro_f1"] >= json.loads(layout.read_text(encoding="utf-8"))["macro_f1"] >= 0.8
    assert classes["pour"]["f1"] > 0.1  # the tilted bottle: 0.00 without the tilt cue
    status, _, err = cli("evaluate", str(tmp_path / "bags"), "--format", "rosbag")
    assert status == 2 and "--ground-truth: missing" in err
