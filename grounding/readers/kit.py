"""KIT Bimanual Actions layout: one take folder with ``3d_objects/frame_K.json`` per frame.

Each frame file is a list of axis-aligned 3D boxes, hands included as objects (``left hand_1``,
``right hand_1``; ``RightHand_4`` in the OptiTrack takes). Objects are joined across frames by
``instance_name``, never by list index; an object missing from a frame is NaN there, and one listed
twice keeps its most certain box (the first on a tie; the recording's notes say how often). Class
names are read as words (``RightHand`` → ``right hand``, KIT's ``bottel`` → ``bottle``).

The layout states neither units nor axes, so the reader infers them from the data
(:mod:`activitykg.grounding.readers.inference`) and says so in the recording's notes:
millimetres (the OptiTrack takes) from the median box side, converted to metres, unless ``units``
says which; the up axis from how things move (``-y`` for the ZED camera frame, ``+z`` for the
OptiTrack world); whether boxes are segmented extents (a camera) or fixed-size boxes around
tracked rigid bodies (motion capture, in its world frame).

The takes carry no timestamps: frame K is at K / ``rate`` seconds (30 Hz for the RGB-D/ZED
recordings, 60 Hz for the OptiTrack variant of the layout).

Ground truth lives in a sibling tree: for ``<root>/<derived>/<subject>/<task>/<take>/`` it is
``<root>/<…ground_truth…>/<subject>/<task>/<take>.json``, found automatically (folder names compared
without case and punctuation: ``subject0`` finds ``subject_0``); it lists, per hand, segment
boundaries (frame numbers) alternating with ``[action_id, object_id, instance_name]``.
"""

from __future__ import annotations

import re
from itertools import pairwise
from pathlib import Path
from typing import NoReturn

import numpy as np

from activitykg.errors import RecordingError
from activitykg.grounding.readers.fields import get, load_json
from activitykg.grounding.readers.inference import MILLIMETRE_SIDE, fixed_boxes, units_of, up_axis
from activitykg.grounding.recording import Entity, GroundTruth, Kind, Recording, Segment, Source, Space

DEFAULT_RATE = 30.0
#: Units the ``units`` option names, and their length in metres.
UNITS = {"m": 1.0, "mm": 0.001}
#: The up axis of a take whose data do not show it: the camera frame's (y down).
CAMERA_UP = "-y"

#: Action ids of the KIT Bimanual Actions ground truth.
ACTIONS: tuple[str, ...] = ("idle", "approach", "retreat", "lift", "place", "hold", "pour", "cut", "hammer",
                            "saw", "stir", "screw", "drink", "wipe")

#: Object ids of the ground truth (the object named in an action is its third field, ``instance_name``).
OBJECTS: tuple[str, ...] = ("bowl", "knife", "screwdriver", "cutting board", "whisk", "hammer", "bottle", "cup",
                            "banana", "cereals", "sponge", "wood", "saw", "hard drive", "left hand", "right hand")

#: Class names the recordings spell differently from the ground truth and from English.
CLASS_SPELLING = {"bottel": "bottle"}

#: The largest coordinate the reader accepts, whatever the unit (the ZED takes are in metres, the
#: OptiTrack ones in millimetres): a kilometre in millimetres. The recording's own check then holds
#: the coordinates to the bound of its unit (:data:`activitykg.grounding.recording.COORDINATE_BOUNDS`);
#: this one names the frame file, object and field. A box at ±1e300 once passed, and overflowed float32.
MAX_COORDINATE = 1e6
#: The frame rates the reader takes, in Hz (an infinite or vanishing rate makes every time the same).
RATES = (1e-3, 1e6)

_FRAME = re.compile(r"frame_(\d+)\.json$")
_BOX_KEYS = ("x0", "y0", "z0", "x1", "y1", "z1")


def is_take(path: Path) -> bool:
    """True for a take folder (one that holds ``3d_objects/``)."""
    return path.is_dir() and (path / "3d_objects").is_dir()


def find_takes(folder: Path) -> list[Path]:
    """Every take below ``folder`` (or ``folder`` itself), in natural order of their paths."""
    if is_take(folder):
        return [folder]
    takes = [p.parent for p in folder.rglob("3d_objects") if p.is_dir()]
    return sorted(takes, key=lambda p: [int(t) if t.isdigit() else t for t in re.split(r"(\d+)", str(p))])


def read(path: Path, *, rate: float = DEFAULT_RATE, units: str | None = None,
         ground_truth: Path | None = None) -> Recording:
    """Read one take folder (or its ``3d_objects`` folder) into a :class:`Recording` in metres.

    ``units`` (``"m"`` or ``"mm"``) says what the coordinates are; without it they are inferred
    (:func:`~activitykg.grounding.readers.inference.units_of`). ``ground_truth`` overrides where the
    per-hand action file is looked for; without it the sibling ground-truth tree is searched and the
    recording has no ground truth if none is found.
    """
    take = path.parent if path.name == "3d_objects" else path
    objects_dir = take / "3d_objects"
    if not objects_dir.is_dir():
        raise RecordingError(take, "has no 3d_objects/ folder (expected a KIT take folder)")
    if not RATES[0] <= rate <= RATES[1]:
        raise RecordingError(take, f"is {rate} (expected a frame rate in Hz from {RATES[0]:g} to {RATES[1]:g})",
                             field="rate")
    if units is not None and units not in UNITS:
        raise RecordingError(take, f"is {units!r} (expected one of {', '.join(UNITS)})", field="units")
    numbered = []
    for file in objects_dir.iterdir():
        match = _FRAME.match(file.name)
        if match:
            numbered.append((int(match.group(1)), file))
    if not numbered:
        raise RecordingError(objects_dir, "holds no frame_K.json files")
    numbered.sort()
    frames = np.array([k for k, _ in numbered], dtype=np.int64)
    if len(set(frames.tolist())) != len(frames):
        dup = frames[np.flatnonzero(np.diff(frames) == 0)[0]]
        raise RecordingError(objects_dir, f"holds frame {dup} twice (e.g. frame_{dup}.json and a zero-padded name)")

    # Fast path: gather every listed object, then check all of them at once with numpy. Only when a
    # check fails is the offending object re-read field by field, to say exactly what is wrong.
    names: dict[str, int] = {}
    classes: dict[str, str] = {}
    origin: list[tuple[int, int]] = []  # (frame position, index in that frame's list) per row
    entity: list[int] = []
    corners: list[list[float]] = []
    certainty: list[float] = []
    for t, (_, file) in enumerate(numbered):
        listed = load_json(file)
        if not isinstance(listed, list):
            raise RecordingError(file, "is not a list of objects (expected the KIT 3d_objects layout)")
        for i, obj in enumerate(listed):
            try:
                box, name, cls = obj["bounding_box"], obj["instance_name"], obj["class_name"]
                row = [box["x0"], box["y0"], box["z0"], box["x1"], box["y1"], box["z1"]]
                score = obj.get("certainty", 1.0)
                index = names.setdefault(name, len(names))
            except (KeyError, TypeError, AttributeError):
                _check_object(obj, file, i, classes)
            if classes.setdefault(name, cls) != cls or not isinstance(name, str) or not isinstance(cls, str):
                _check_object(obj, file, i, classes)
            origin.append((t, i))
            entity.append(index)
            corners.append(row)
            certainty.append(score)
    if not corners:
        raise RecordingError(objects_dir, f"lists no objects in any of its {len(numbered)} frames (every frame_K.json "
                                          "is [])")
    # JSON numbers only: numpy would take true as 1.0 and "0.3" as 0.3 (and a huge integer overflows).
    numeric = np.fromiter((all(type(v) in _NUMBERS for v in row) and type(score) in _NUMBERS
                           for row, score in zip(corners, certainty, strict=True)), dtype=bool, count=len(corners))
    values = scores = None
    if numeric.all():
        try:
            values = np.array(corners, dtype=np.float64).reshape(-1, 2, 3)
            scores = np.array(certainty, dtype=np.float64)
        except OverflowError:  # an integer beyond any float: found row by row below
            numeric[:] = [all(_fits(v) for v in (*row, score)) for row, score in zip(corners, certainty, strict=True)]
    with np.errstate(invalid="ignore"):  # NaN compares false and is reported as not finite below
        bad = ~numeric if values is None or scores is None else (
            ~np.isfinite(values).all(axis=(1, 2)) | (np.abs(values) > MAX_COORDINATE).any(axis=(1, 2))
            | (values[:, 1] < values[:, 0]).any(axis=1) | ~((scores >= 0) & (scores <= 1)))
    for bad_row in np.flatnonzero(bad):
        t, i = origin[bad_row]
        _check_object(load_json(numbered[t][1])[i], numbered[t][1], i, classes)
    assert values is not None and scores is not None  # None only if some row is bad, for which _check_object raised

    n, k = len(frames), len(names)
    pos = np.array([t for t, _ in origin], dtype=np.int64)
    ent = np.array(entity, dtype=np.int64)
    # A name listed twice in a frame keeps its most certain box: write rows in rising certainty
    # (stable, so the first listing wins a tie) and let later writes overwrite earlier ones.
    order = np.lexsort((-np.arange(len(ent)), scores))
    boxes = np.full((k, n, 2, 3), np.nan)
    confidence = np.zeros((k, n))
    boxes[ent[order], pos[order]] = values[order]
    confidence[ent[order], pos[order]] = scores[order]
    slots = pos * max(k, 1) + ent
    listed_twice = np.bincount(slots, minlength=n * k) > 1
    duplicates = {name: int(listed_twice.reshape(n, k)[:, i].sum()) for name, i in names.items()}

    found_units, side = units_of(boxes)
    chosen = units or found_units
    notes: tuple[str, ...] = ()
    if units is None and chosen != "m":
        notes += ((f"coordinates read as millimetres (median box side {side:.4g}, at least {MILLIMETRE_SIDE:g}) "
                   "and converted to metres"),)
    boxes = boxes * UNITS[chosen]
    # Segmented extents come from a camera's images, in the frame the layout defines (y down); fixed boxes
    # around tracked rigid bodies come from motion capture, whose world frame states no up axis.
    fixed = bool(k) and all(fixed_boxes(boxes[i]) for i in range(k))
    up = CAMERA_UP
    if fixed:
        notes += ("every box keeps one size: fixed boxes around tracked centres (motion capture), not segmented boxes",)
        found, share = up_axis(0.5 * (boxes[:, :, 0] + boxes[:, :, 1]).transpose(1, 0, 2))
        if found is None:
            notes += (f"up axis not evident from the motion (best share {share:.2f}); assumed {CAMERA_UP}",)
        else:
            up = found
            notes += ((f"up axis {up}: {share:.0%} of the moving entities' displacement from where they rest "
                       "points that way"),)

    subject, task = take.parent.parent.name, take.parent.name
    person = subject if subject else "subject"
    entities = [Entity(person, Kind.PERSON, "person")]
    for name, index in names.items():
        cls = class_label(classes[name])
        is_hand = cls in ("left hand", "right hand")
        props = {"source_class": classes[name]} if cls != classes[name] else {}
        entities.append(Entity(name, Kind.HAND if is_hand else Kind.OBJECT, cls, parent=person if is_hand else None,
                               boxes=boxes[index], confidence=confidence[index],
                               properties=props))

    notes += tuple(f"{name} listed more than once in {count} frame(s); kept the most certain box"
                   for name, count in duplicates.items() if count)
    missing = [(name, int(np.isnan(boxes[i, :, 0, 0]).sum())) for name, i in names.items()]
    notes += tuple(f"{name} missing in {count} of {n} frames" for name, count in missing if count)
    gap = int((np.diff(frames) > 1).sum())
    if gap:
        notes += (f"{gap} gap(s) in the frame numbers",)
    sensor = ("motion capture (KIT bimanual layout, fixed boxes around tracked rigid bodies)" if fixed
              else "RGB-D camera (KIT bimanual layout)")
    gt_file = ground_truth or find_ground_truth(take)
    gt_notes: list[str] = []
    gt = None if gt_file is None else read_ground_truth(gt_file, entities, gt_notes)
    source = Source(str(take), "kit", sensor, rate, notes=(*notes, *gt_notes))
    rec_id = "-".join(p for p in (subject, task, take.name) if p)
    space = Space(3, "m", up, "world" if fixed else "camera")
    return Recording(rec_id, frames / rate, frames, tuple(entities), space, source, gt)


def class_label(name: str) -> str:
    """A KIT class name as words: ``RightHand`` → ``right hand``, ``cutting_board`` → ``cutting board``, ``bottel`` →
    ``bottle``."""
    words = re.sub(r"(?<=[a-z0-9])(?=[A-Z])", " ", name).replace("_", " ").lower()
    return CLASS_SPELLING.get(words, words)


def _check_object(obj: object, file: Path, i: int, classes: dict[str, str]) -> NoReturn:
    """Check one listed object field by field; raise the :class:`RecordingError` that says what is wrong."""
    where = f"object {i}"
    if not isinstance(obj, dict):
        raise RecordingError(file, "is not an object", where=where)
    name = get(obj, "instance_name", str, file, where)
    cls = get(obj, "class_name", str, file, where)
    where = f"object {i} ({name})"
    if classes.get(name, cls) != cls:
        raise RecordingError(file, f"is {cls!r} but {name!r} was {classes[name]!r} before", where=where,
                             field="class_name")
    certainty = get(obj, "certainty", float, file, where, optional=True)
    if certainty is not None and not 0 <= certainty <= 1:
        raise RecordingError(file, f"is {certainty} (expected 0..1)", where=where, field="certainty")
    box = get(obj, "bounding_box", dict, file, where)
    corners = [get(box, key, float, file, where, f"bounding_box.{key}") for key in _BOX_KEYS]
    for key, value in zip(_BOX_KEYS, corners, strict=True):
        if abs(value) > MAX_COORDINATE:
            raise RecordingError(file, f"is {value:g} (expected within ±{MAX_COORDINATE:g}: a coordinate beyond a "
                                       "kilometre, in millimetres, is no position in a room)", where=where,
                                 field=f"bounding_box.{key}")
    for axis in range(3):
        if corners[axis + 3] < corners[axis]:
            raise RecordingError(file, f"is smaller than {_BOX_KEYS[axis]} ({corners[axis + 3]} < {corners[axis]}: "
                                       "negative box size)", where=where, field=f"bounding_box.{_BOX_KEYS[axis + 3]}")
    raise RecordingError(file, "cannot be read as a KIT object", where=where)


_NUMBERS = (int, float)  # exact types: a JSON true is a bool, which is an int to isinstance


def _fits(value: int | float) -> bool:
    try:
        float(value)
    except OverflowError:
        return False
    return True


def find_ground_truth(take: Path) -> Path | None:
    """The ground-truth file of a take in a sibling ``*ground_truth*`` tree, or None.

    Folder and file names match without regard to case and punctuation, so the OptiTrack takes'
    ``subject0`` finds the ground truth's ``subject_0``.
    """
    task, subject = take.parent, take.parent.parent
    root = subject.parent.parent
    if not root.is_dir():
        return None
    for tree in sorted(p for p in root.iterdir() if p.is_dir() and "ground_truth" in p.name):
        candidate = _matching(_matching(_matching(tree, subject.name), task.name), f"{take.name}.json")
        if candidate is not None and candidate.is_file():
            return candidate
    return None


def _matching(folder: Path | None, name: str) -> Path | None:
    """The entry of ``folder`` called ``name``, or else the one whose name differs only in case and punctuation."""
    if folder is None or not folder.is_dir():
        return None
    if (folder / name).exists():
        return folder / name
    key = _name_key(name)
    found = sorted(p for p in folder.iterdir() if _name_key(p.name) == key)
    return found[0] if found else None


def _name_key(name: str) -> str:
    return re.sub(r"[^a-z0-9.]", "", name.lower())


def read_ground_truth(path: Path, entities: list[Entity], notes: list[str] | None = None) -> GroundTruth:
    """Parse a per-hand ground-truth file, joining its hands and objects to ``entities``.

    A segment is scored by its ``instance_name``; where its ``object_id`` names another class, a
    remark saying so is added to ``notes``.
    """
    data = load_json(path)
    if not isinstance(data, dict):
        raise RecordingError(path, "is not an object with per-hand lists (expected {\"right_hand\": [...], ...})")
    hands = {e.label.replace(" ", "_"): e.id for e in entities if e.kind is Kind.HAND}
    known = {e.id for e in entities}
    spelled = {_respell(e.id): e.id for e in entities}
    classes = {e.id: e.label for e in entities}
    segments: list[Segment] = []
    for key, sequence in data.items():
        if key not in hands:
            raise RecordingError(path, f"names hand {key!r}, which the recording lacks (has {', '.join(hands)})",
                                 field=key)
        if not isinstance(sequence, list) or len(sequence) < 3 or len(sequence) % 2 == 0:
            raise RecordingError(path, "is not [frame, [action, object, name], frame, ..., frame]", field=key)
        bounds = [get(sequence, i, int, path, key, f"{key}[{i}]") for i in range(0, len(sequence), 2)]
        for s, (earlier, later) in enumerate(pairwise(bounds)):
            if later <= earlier:
                raise RecordingError(path, f"segment boundary {later} follows {earlier} (boundaries go backwards; "
                                           "expected increasing frame numbers)", field=f"{key}[{2 * s + 2}]")
        for s in range(len(bounds) - 1):
            label = sequence[2 * s + 1]
            where = f"{key} segment {s} (frame {bounds[s]})"
            if not isinstance(label, list) or len(label) != 3:
                raise RecordingError(path, f"is {label!r} (expected [action_id, object_id, instance_name])",
                                     where=where, field="action")
            action = get(label, 0, int, path, where, "action_id")
            if not 0 <= action < len(ACTIONS):
                raise RecordingError(path, f"is {action} (expected 0..{len(ACTIONS) - 1})", where=where,
                                     field="action_id")
            object_id = get(label, 1, int, path, where, "object_id", optional=True)
            if object_id is not None and not 0 <= object_id < len(OBJECTS):
                raise RecordingError(path, f"is {object_id} (expected 0..{len(OBJECTS) - 1} or null)", where=where,
                                     field="object_id")
            name = get(label, 2, str, path, where, "instance_name", optional=True)
            obj = None
            if name is not None:
                obj = name if name in known else spelled.get(_respell(name))
                if obj is None:
                    raise RecordingError(path, f"names unknown entity {name!r} (recording has "
                                               f"{', '.join(sorted(known))})", where=where, field="instance_name")
                if notes is not None and object_id is not None and _bare(OBJECTS[object_id]) != _bare(classes[obj]):
                    notes.append(f"{path.name}: {where}: object_id {object_id} ({OBJECTS[object_id]}) is not the class "
                                 f"of instance_name {name!r} ({classes[obj]}); scored by the instance name")
            end = bounds[s + 1] - 1 if s + 2 < len(bounds) else bounds[s + 1]
            segments.append(Segment(ACTIONS[action], bounds[s], end, hands[key], obj))
    return GroundTruth(tuple(segments), (), str(path))


def _bare(class_name: str) -> str:
    """A class name without case, spaces or punctuation, so that ``RightHand`` and ``right hand`` compare equal."""
    return re.sub(r"[^a-z]", "", _respell(class_name.lower()))


def _respell(name: str) -> str:
    for wrong, right in CLASS_SPELLING.items():
        name = name.replace(wrong, right)
    return name
