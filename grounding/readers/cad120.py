"""CAD-120 annotations of the evar project: per-frame 2D boxes of head, hands and objects.

One JSON per recording: ``{person_id, video_label, video_id, locations, relations, attributes}``;
``locations[i].loc_list`` is one ``[x, y, w, h]`` pixel box per frame (640×480 Kinect v1 images,
y down). A box with zero width or height means "not visible" and becomes NaN. ``relations``
(``holding``, ``contacting``, ``containing``, …) and ``attributes`` (``open``, ``closed``) are
per-frame human labels; the action clips of ``video_clips.txt`` (found in the folder above the
``all/`` tree) become ground-truth segments. Frames are numbered from 1, at 30 Hz.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from activitykg.errors import RecordingError
from activitykg.grounding.readers.fields import get, load_json
from activitykg.grounding.recording import Entity, GroundTruth, Kind, Recording, RelationTrack, Segment, Source, Space

RATE = 30.0
IMAGE_SIZE = (640, 480)
#: Integers beyond this are no pixel coordinate (and beyond float64's range some cannot even be converted).
IMAGE_LIMIT = 10**9
#: The labels of the evar annotations (``knowledge/relation_list.txt``, ``attribute_list.txt``); ``""`` is
#: a frame without a label. Others are kept, with a note: the rules and the evaluation know only these.
RELATIONS = ("holding", "not_holding", "contacting", "apart", "containing", "separate")
ATTRIBUTES = ("closed", "open")


def looks_like(data: object) -> bool:
    """True for a parsed evar annotation (used by format detection)."""
    return isinstance(data, dict) and "locations" in data and "video_id" in data


def read(path: Path, *, clips: Path | None = None) -> Recording:
    """Read one evar annotation file; ``clips`` overrides where ``video_clips.txt`` is looked for."""
    data = load_json(path)
    if not looks_like(data):
        raise RecordingError(path, "is not a CAD-120 evar annotation (expected keys video_id, locations, ...)")
    person = get(data, "person_id", str, path, "top level")
    video = get(data, "video_id", str, path, "top level")
    locations = get(data, "locations", list, path, "top level")
    if not locations:
        raise RecordingError(path, "is empty (expected one entry per tracked entity)", field="locations")

    ids: list[str] = []
    tracks: list[np.ndarray] = []
    for i, loc in enumerate(locations):
        where = f"locations[{i}]"
        obj_id = get(loc, "obj_id", str, path, where)
        boxes = get(loc, "loc_list", list, path, where)
        # JSON numbers only: numpy would take true as 1.0 and "3" as 3.0 (and a huge integer overflows).
        bad = next((j for j, b in enumerate(boxes) if not (type(b) is list and len(b) == 4 and all(
            type(v) is float or (type(v) is int and abs(v) <= IMAGE_LIMIT) for v in b))), None)
        values = np.empty((0,)) if bad is not None else np.array(boxes, dtype=np.float64)
        if values.ndim != 2 or values.shape[1] != 4 or not np.isfinite(values).all():
            if bad is None:
                bad = next((j for j, b in enumerate(values) if not np.isfinite(b).all()), 0)
            raise RecordingError(path, f"is {str(boxes[bad] if boxes else boxes)[:40]} (expected [x, y, w, h] numbers)",
                                 where=f"{where} ({obj_id}) frame {bad + 1}", field="loc_list")
        negative = (values[:, 2:] < 0).any(axis=1)
        if negative.any():
            frame = int(np.flatnonzero(negative)[0]) + 1
            raise RecordingError(path, "has a negative width or height (negative box size)",
                                 where=f"{where} ({obj_id}) frame {frame}", field="loc_list")
        if ids and len(values) != len(tracks[0]):
            raise RecordingError(path, f"has {len(values)} frames but {ids[0]} has {len(tracks[0])}",
                                 where=f"{where} ({obj_id})", field="loc_list")
        if obj_id in ids:
            raise RecordingError(path, f"lists {obj_id!r} twice", where=where, field="obj_id")
        ids.append(obj_id)
        tracks.append(values)

    n = len(tracks[0])
    frames = np.arange(1, n + 1, dtype=np.int64)
    entities = [Entity(person, Kind.PERSON, "person")]
    for obj_id, values in zip(ids, tracks, strict=True):
        boxes = np.stack([values[:, :2], values[:, :2] + values[:, 2:]], axis=1)
        boxes[(values[:, 2] == 0) | (values[:, 3] == 0)] = np.nan  # zero-size box: not visible
        label = obj_id.rsplit("_", 1)[0]
        kind = {"hand": Kind.HAND, "head": Kind.BODY_PART}.get(label, Kind.OBJECT)
        entities.append(Entity(obj_id, kind, label, parent=person if kind is not Kind.OBJECT else None, boxes=boxes))

    relations = [_track(path, f"relations[{i}]", rel, "rel_list", n, ids)
                 for i, rel in enumerate(get(data, "relations", list, path, "top level", optional=True) or [])]
    relations += [_track(path, f"attributes[{i}]", attr, "attr_list", n, ids)
                  for i, attr in enumerate(get(data, "attributes", list, path, "top level", optional=True) or [])]
    clip_file = clips or _find_clips(path)
    segments = () if clip_file is None else read_clips(clip_file, video, person, n)
    gt = GroundTruth(segments, tuple(relations), str(path))
    return Recording(video, (frames - 1) / RATE, frames, tuple(entities), Space(2, "px", "-y", "image", IMAGE_SIZE),
                     Source(str(path), "cad120-evar", "Microsoft Kinect v1 (RGB image)", RATE,
                            notes=_unknown_labels(relations)), gt)


def _unknown_labels(tracks: list[RelationTrack]) -> tuple[str, ...]:
    """A note per track holding labels outside the evar vocabulary (a typo, or another annotation scheme)."""
    notes = []
    for track in tracks:
        known = RELATIONS if track.object is not None else ATTRIBUTES
        labels, counts = np.unique(track.labels, return_counts=True)
        unknown = [(str(label), int(count)) for label, count in zip(labels, counts, strict=True)
                   if label and label not in known]
        if unknown:
            what = f"{track.subject}–{track.object}" if track.object is not None else track.subject
            kind = "relation" if track.object is not None else "attribute"
            listed = ", ".join(f"{label!r} ({count} frames)" for label, count in unknown)
            notes.append(f"{what}: {listed} not a CAD-120 {kind} label (known: {', '.join(known)})")
    return tuple(notes)


def _track(path: Path, where: str, item: object, key: str, n: int, ids: list[str]) -> RelationTrack:
    """A per-frame relation (two ``obj_ids``) or attribute (one ``obj_id``) as a :class:`RelationTrack`."""
    labels = get(item, key, list, path, where)
    if len(labels) != n or not all(isinstance(v, str) for v in labels):
        raise RecordingError(path, f"has {len(labels)} labels (expected {n} strings, one per frame)", where=where,
                             field=key)
    if key == "rel_list":
        pair = get(item, "obj_ids", list, path, where)
        if len(pair) != 2:
            raise RecordingError(path, f"is {pair} (expected two ids)", where=where, field="obj_ids")
        subject, obj = pair
    else:
        subject, obj = get(item, "obj_id", str, path, where), None
    for name in (subject, obj):
        if name is not None and name not in ids:
            raise RecordingError(path, f"names unknown entity {name!r} (known: {', '.join(ids)})", where=where,
                                 field="obj_ids" if key == "rel_list" else "obj_id")
    return RelationTrack(subject, obj, np.array(labels))


def _find_clips(path: Path) -> Path | None:
    """``video_clips.txt`` next to the ``all/<subject>/<activity>/`` tree the annotation sits in."""
    for folder in list(path.parents)[:4]:
        candidate = folder / "video_clips.txt"
        if candidate.is_file():
            return candidate
    return None


def read_clips(path: Path, video: str, person: str, n: int) -> tuple[Segment, ...]:
    """The action clips of one video from ``video_clips.txt`` (``subject, activity, id, start, end, action``)."""
    segments = []
    for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), start=1):
        if not line.strip():
            continue
        parts = [p.strip() for p in line.split(",")]
        if len(parts) != 6:
            raise RecordingError(path, f"has {len(parts)} fields (expected subject, activity, id, start, end, action)",
                                 where=f"line {number}")
        if parts[2] != video:
            continue
        if not (parts[3].isdigit() and parts[4].isdigit()):
            raise RecordingError(path, f"start {parts[3]!r} / end {parts[4]!r} are not frame numbers",
                                 where=f"line {number}")
        start, end = int(parts[3]), int(parts[4])
        if not 1 <= start <= end:
            raise RecordingError(path, f"frames {start}..{end} are not within 1..{n}", where=f"line {number}")
        segments.append(Segment(parts[5], start, end, actor=person))
    return tuple(sorted(segments, key=lambda s: s.start_frame))
