"""Clean readers: what each format's file *says*, read the plain way, to hold the project's readers to.

Each function reads a file by its format's definition (``../shared/README.md``, the modules' docs) with
no shortcut, and raises :class:`Invalid` where the definition says the file is wrong. They are slow,
short and obviously right; the fuzz tests compare the project's fast readers with them: whenever a
project reader accepts a file, a clean reader must accept it too and find the same values.
"""

from __future__ import annotations

import json
import math
import re
from pathlib import Path

import numpy as np

from activitykg.grounding.recording import COORDINATE_BOUNDS


class Invalid(Exception):
    """The file breaks its format's definition."""


def _number(value: object, bound: float = math.inf) -> float:
    if type(value) not in (int, float):  # JSON numbers only: true and "0.3" are not
        raise Invalid(f"{value!r} is no number")
    try:
        number = float(value)
    except OverflowError:
        raise Invalid(f"{value!r} overflows") from None
    if not math.isfinite(number) or abs(number) > bound:
        raise Invalid(f"{value!r} is out of bounds")
    return number


def _json(path: Path) -> object:
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except (ValueError, UnicodeDecodeError, RecursionError) as err:
        raise Invalid(str(err)) from None


def kit_boxes(objects_dir: Path) -> dict[str, np.ndarray]:
    """Per instance name, ``(T, 2, 3)`` boxes of a KIT take's frames (metres; NaN where not listed); an
    instance listed twice in a frame keeps its most certain box, the first of equals."""
    files = sorted(objects_dir.glob("frame_*.json"), key=lambda f: int(f.stem.split("_")[1]))
    frames: list[dict[str, tuple[float, list[float]]]] = []
    classes: dict[str, str] = {}
    for file in files:
        listed = _json(file)
        if not isinstance(listed, list):
            raise Invalid(f"{file}: not a list")
        kept: dict[str, tuple[float, list[float]]] = {}
        for obj in listed:
            if not isinstance(obj, dict) or not isinstance(obj.get("bounding_box"), dict):
                raise Invalid(f"{file}: no bounding_box")
            name, cls = obj.get("instance_name"), obj.get("class_name")
            if not isinstance(name, str) or not isinstance(cls, str) or classes.setdefault(name, cls) != cls:
                raise Invalid(f"{file}: bad name or class")
            box = obj["bounding_box"]
            corners = [_number(box.get(k), COORDINATE_BOUNDS["m"]) for k in ("x0", "y0", "z0", "x1", "y1", "z1")]
            if any(corners[a + 3] < corners[a] for a in range(3)):
                raise Invalid(f"{file}: negative box")
            certainty = _number(obj.get("certainty", 1.0))
            if not 0 <= certainty <= 1:
                raise Invalid(f"{file}: certainty")
            if name not in kept or certainty > kept[name][0]:
                kept[name] = (certainty, corners)
        frames.append(kept)
    if not classes:
        raise Invalid("no objects in any frame")
    boxes = {}
    for name in classes:
        track = np.full((len(frames), 2, 3), np.nan)
        for t, kept in enumerate(frames):
            if name in kept:
                track[t] = np.reshape(kept[name][1], (2, 3))
        boxes[name] = track
    return boxes


def ntu_joints(path: Path) -> list[np.ndarray]:
    """Per body (in order of first appearance of its bodyID), ``(T, 25, 3)`` joint positions (NaN where absent)."""
    try:
        lines = path.read_text(encoding="ascii").splitlines()
    except UnicodeDecodeError as err:
        raise Invalid(str(err)) from None
    at = 0

    def line() -> list[str]:
        nonlocal at
        if at >= len(lines):
            raise Invalid("ends early")
        at += 1
        return lines[at - 1].split()

    def count(low: int, high: int) -> int:
        fields = line()
        if len(fields) != 1 or not re.fullmatch(r"[0-9]+", fields[0]) or not low <= int(fields[0]) <= high:
            raise Invalid("bad count")
        return int(fields[0])

    frames = count(1, 10**7)
    bodies: dict[str, int] = {}
    seen: list[dict[int, np.ndarray]] = []
    for _ in range(frames):
        present: dict[int, np.ndarray] = {}
        for _ in range(count(0, 6)):
            info = line()
            if len(info) != 10:
                raise Invalid("body info")
            count(25, 25)
            joints = []
            for _ in range(25):
                fields = line()
                if len(fields) != 12:
                    raise Invalid("joint line")
                try:
                    values = [float(f) for f in fields]
                except ValueError:
                    raise Invalid("joint value") from None
                if not all(math.isfinite(v) for v in values) or values[11] not in (0.0, 1.0, 2.0) or \
                        any(abs(v) > COORDINATE_BOUNDS["m"] for v in values[:3]):
                    raise Invalid("joint value")
                joints.append(values[:3])
            body = bodies.setdefault(info[0], len(bodies))
            if body in present:
                raise Invalid("body twice")
            present[body] = np.array(joints)
        seen.append(present)
    if any(text.strip() for text in lines[at:]):
        raise Invalid("data after the frames")
    tracks = [np.full((frames, 25, 3), np.nan) for _ in bodies]
    for t, present in enumerate(seen):
        for body, joints in present.items():
            tracks[body][t] = joints
    return tracks


def evar_boxes(path: Path) -> dict[str, np.ndarray]:
    """Per ``obj_id``, ``(T, 2, 2)`` pixel boxes of a CAD-120 evar annotation (NaN where width or height is 0)."""
    doc = _json(path)
    if not isinstance(doc, dict) or not isinstance(doc.get("locations"), list) or not doc["locations"]:
        raise Invalid("no locations")
    if not isinstance(doc.get("person_id"), str) or not isinstance(doc.get("video_id"), str):
        raise Invalid("person_id / video_id")
    boxes: dict[str, np.ndarray] = {}
    for loc in doc["locations"]:
        if not isinstance(loc, dict) or not isinstance(loc.get("obj_id"), str) or loc["obj_id"] in boxes \
                or not isinstance(loc.get("loc_list"), list):
            raise Invalid("location")
        rows = []
        for box in loc["loc_list"]:
            if not isinstance(box, list) or len(box) != 4:
                raise Invalid("box")
            x, y, w, h = (_number(v, COORDINATE_BOUNDS["px"]) for v in box)
            if w < 0 or h < 0:
                raise Invalid("negative box")
            rows.append([[np.nan] * 2] * 2 if w == 0 or h == 0 else [[x, y], [x + w, y + h]])
        if boxes and len(rows) != len(next(iter(boxes.values()))):
            raise Invalid("frame counts differ")
        boxes[loc["obj_id"]] = np.array(rows, dtype=float).reshape(-1, 2, 2)
    if not next(iter(boxes.values())).size:
        raise Invalid("no frames")
    return boxes


def gqr_networks(path: Path) -> list[tuple[int, str, list[tuple[int, int, frozenset[str]]]]]:
    """Every network of a GQR file as (node count, name, [(i, j, GQR relation names)])."""
    try:
        text = path.read_text(encoding="ascii")
    except UnicodeDecodeError as err:
        raise Invalid(str(err)) from None
    networks, current = [], None
    for raw in text.splitlines():
        line = raw.strip()
        if not line:
            continue
        if current is None:
            size, _, name = line.replace("\t", " ").partition(" ")
            if not re.fullmatch(r"[0-9]+", size):
                raise Invalid("header")
            current = (int(size) + 1, name.strip(), [])
        elif line == ".":
            networks.append(current)
            current = None
        else:
            match = re.fullmatch(r"([0-9]+)\s+([0-9]+)\s*\(([^()]*)\)", line)
            if not match or max(int(match[1]), int(match[2])) >= current[0]:
                raise Invalid("constraint")
            current[2].append((int(match[1]), int(match[2]), frozenset(match[3].split())))
    if current is not None or not networks:
        raise Invalid("unclosed or no network")
    return networks


def natnet_points(path: Path) -> tuple[list[int], dict[str, np.ndarray]]:
    """A ROS 1 bag of ``natnet_bridge/msg/NatNetFrame`` messages decoded directly: the distinct header stamps
    (nanoseconds, sorted) and per rigid body ``(F, 3)`` positions (NaN where it has no valid sample; of
    several at one stamp, the one of least error, the first of equals)."""
    from rosbags.rosbag1 import Reader
    from rosbags.typesys import Stores, get_types_from_msg, get_typestore

    samples: dict[tuple[str, int], tuple[float, list[float]]] = {}
    stamps: set[int] = set()
    with Reader(path) as reader:
        (connection,) = reader.connections
        store = get_typestore(Stores.ROS1_NOETIC)
        store.register(get_types_from_msg(connection.msgdef.data, connection.msgtype))
        for _, _, raw in reader.messages(connections=[connection]):
            message = store.deserialize_ros1(raw, connection.msgtype)
            if not len(message.rigid_bodies):
                continue
            stamp = message.header.stamp.sec * 1_000_000_000 + message.header.stamp.nanosec
            stamps.add(stamp)
            for body in message.rigid_bodies:
                position = [body.pose.position.x, body.pose.position.y, body.pose.position.z]
                error = body.error if math.isfinite(body.error) else math.inf
                if body.track_valid and ((body.name, stamp) not in samples or error < samples[body.name, stamp][0]):
                    samples[body.name, stamp] = (error, position)
                samples.setdefault((body.name, stamp), (math.inf, [math.nan] * 3))
    order = sorted(stamps)
    points = {}
    for name in {name for name, _ in samples}:
        points[name] = np.array([samples.get((name, stamp), (0, [math.nan] * 3))[1] for stamp in order])
    return order, points


def result_rows(results: bytes) -> list:
    """SPARQL JSON results as comparable rows: the boolean of an ASK, or the sorted bindings of a SELECT."""
    parsed = json.loads(results)
    if "boolean" in parsed:
        return [parsed["boolean"]]
    return sorted(json.dumps(row, sort_keys=True) for row in parsed["results"]["bindings"])
