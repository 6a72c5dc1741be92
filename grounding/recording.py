"""What RGB-D perception delivers, held as arrays: a recording of entities with geometry tracks.

A :class:`Recording` is ``T`` frames (timestamps in seconds, strictly increasing, with the source's
frame numbers kept) and a tuple of :class:`Entity`. Each entity carries its geometry as numpy arrays
over the frames:

- ``points``: ``(T, D)`` one point per frame, or ``(T, J, D)`` skeleton joints (``skeleton`` names
  the joint model, see :mod:`activitykg.skeletons`);
- ``boxes``: ``(T, 2, D)`` axis-aligned boxes, ``[:, 0]`` the minimum and ``[:, 1]`` the maximum corner;
- ``orientation``: ``(T, 4)`` or ``(T, J, 4)`` unit quaternions ``(w, x, y, z)``;
- ``confidence``: ``(T,)`` or ``(T, J)`` tracker confidence in ``[0, 1]``.

``D`` is the recording's :class:`Space` dimension: 3 for RGB-D tracks in metres, 2 for image boxes
in pixels (never faked into 3D). **NaN means "not observed in this frame"**: readers write NaN for a
missing object, a dropped body or an invisible box, and nothing in the project turns it into a
position. Constructing a recording validates it; every problem raises :class:`RecordingError`
naming the source file, the frame and the field.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from enum import StrEnum
from types import MappingProxyType

import numpy as np

from activitykg.errors import RecordingError
from activitykg.skeletons import BODY_PARTS, JOINT_MODELS, body_part_id, joint_count


class Kind(StrEnum):
    """What an entity is. A hand is a body part that the grounding layer treats as an effector."""

    PERSON = "person"
    HAND = "hand"
    BODY_PART = "body_part"
    OBJECT = "object"


AXES = ("+x", "-x", "+y", "-y", "+z", "-z")

#: The largest coordinate a recording may hold, per unit: 10 km (or a million pixels) from the origin,
#: beyond any scene a camera or tracker records, and far below where arithmetic on it fails (a box at
#: ±1e300 once passed, and overflowed the float32 histories of the grounding layer).
COORDINATE_BOUNDS: dict[str, float] = {"m": 1e4, "cm": 1e6, "mm": 1e7, "px": 1e6}


@dataclass(frozen=True)
class Space:
    """The coordinate frame of a recording's geometry.

    ``dims`` is 3 (metres) or 2 (image pixels); ``up`` is the axis pointing against gravity in that
    frame (``"+z"`` for a world frame, ``"-y"`` for camera and image frames whose y axis points down);
    ``frame`` says what the origin is attached to (``"world"``, ``"camera"``, ``"image"``).
    """

    dims: int
    units: str
    up: str
    frame: str
    image_size: tuple[int, int] | None = None

    def __post_init__(self) -> None:
        if self.dims not in (2, 3):
            raise RecordingError(None, f"is {self.dims} (expected 2 or 3)", field="space.dims")
        if self.units not in COORDINATE_BOUNDS:
            raise RecordingError(None, f"is {self.units!r} (expected one of {', '.join(COORDINATE_BOUNDS)})",
                                 field="space.units")
        if self.up not in AXES[: 2 * self.dims]:
            raise RecordingError(
                None, f"is {self.up!r} (expected one of {', '.join(AXES[: 2 * self.dims])})", field="space.up"
            )

    @property
    def up_axis(self) -> int:
        """Index of the vertical axis (0, 1 or 2)."""
        return "xyz".index(self.up[1])

    @property
    def up_sign(self) -> float:
        """+1.0 when larger coordinates along :attr:`up_axis` are higher, else -1.0."""
        return 1.0 if self.up[0] == "+" else -1.0


@dataclass(frozen=True)
class Source:
    """Where a recording came from: file or folder, reader format, sensor, nominal frame rate (Hz).

    ``notes`` are the reader's remarks on the data (objects missing in some frames, duplicates
    resolved, gaps). ``origin`` is the absolute time of the first frame (ISO 8601, UTC, to the
    nanosecond) for sources with real timestamps, such as ROS bags: the recording's ``times`` are
    seconds from it. A recording saved in the native format keeps its original source.
    """

    path: str | None
    format: str
    sensor: str
    rate: float | None = None
    notes: tuple[str, ...] = ()
    origin: str | None = None


def _frozen(array: np.ndarray | None, dtype: type) -> np.ndarray | None:
    if array is None:
        return None
    out: np.ndarray = np.array(array, dtype=dtype, copy=True)
    out.flags.writeable = False
    return out


@dataclass(frozen=True, eq=False)
class Entity:
    """One tracked thing: a person, a hand or other body part, or an object.

    ``id`` is the name the source data uses (``"right hand_1"``, ``"whisk_1"``), ``label`` the class
    (``"right hand"``, ``"whisk"``), ``parent`` the id of the entity it belongs to (a hand's person).
    ``properties`` holds static facts a tracker or annotator knows (e.g. ``{"contents": "liquid"}``).
    """

    id: str
    kind: Kind
    label: str
    parent: str | None = None
    points: np.ndarray | None = None
    boxes: np.ndarray | None = None
    orientation: np.ndarray | None = None
    confidence: np.ndarray | None = None
    skeleton: str | None = None
    properties: Mapping[str, str] = field(default_factory=dict)

    def __post_init__(self) -> None:
        object.__setattr__(self, "kind", Kind(self.kind))
        for name in ("points", "boxes", "orientation", "confidence"):
            object.__setattr__(self, name, _frozen(getattr(self, name), np.float64))
        object.__setattr__(self, "properties", MappingProxyType(dict(self.properties)))

    @property
    def is_skeleton(self) -> bool:
        """True when ``points`` holds joints ``(T, J, D)``."""
        return self.points is not None and self.points.ndim == 3

    @property
    def geometry(self) -> str:
        """A short description of the tracks, e.g. ``"box"``, ``"25 joints"``, ``"point + box"``."""
        parts = []
        if self.points is not None:
            parts.append(f"{self.points.shape[1]} joints" if self.is_skeleton else "point")
        if self.boxes is not None:
            parts.append("box")
        if self.orientation is not None:
            parts.append("orientation")
        return " + ".join(parts) or "none"


@dataclass(frozen=True)
class Segment:
    """A ground-truth action segment: ``label`` holds over frames ``start_frame..end_frame`` (inclusive).

    ``actor`` is the performing entity (a hand where the data says which), ``object`` the object the
    annotation names, ``roles`` further participants by role (e.g. ``{"recipient": "Person2"}``).
    Names are entity ids, or ids of body parts derived from a skeleton (``"Person1.right_hand"``).
    """

    label: str
    start_frame: int
    end_frame: int
    actor: str | None = None
    object: str | None = None
    roles: Mapping[str, str] = field(default_factory=dict)


@dataclass(frozen=True, eq=False)
class RelationTrack:
    """Per-frame annotated labels of a pair (a relation) or of one entity (an attribute, ``object`` None).

    ``labels`` is ``(T,)`` str, ``""`` where nothing is annotated.
    """

    subject: str
    object: str | None
    labels: np.ndarray

    def __post_init__(self) -> None:
        labels = np.asarray(self.labels, dtype=str)
        labels.flags.writeable = False
        object.__setattr__(self, "labels", labels)


@dataclass(frozen=True)
class GroundTruth:
    """Human (or generator) annotations of a recording: action segments and per-frame relations."""

    segments: tuple[Segment, ...] = ()
    relations: tuple[RelationTrack, ...] = ()
    source: str | None = None


@dataclass(frozen=True, eq=False)
class Recording:
    """Timestamps, frame numbers, entities, their frame of reference, origin and ground truth."""

    id: str
    times: np.ndarray
    frames: np.ndarray
    entities: tuple[Entity, ...]
    space: Space
    source: Source
    ground_truth: GroundTruth | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "times", _frozen(self.times, np.float64))
        object.__setattr__(self, "frames", _frozen(self.frames, np.int64))
        object.__setattr__(self, "entities", tuple(self.entities))
        validate(self)

    @property
    def n_frames(self) -> int:
        """Number of frames ``T``."""
        return len(self.times)

    @property
    def duration(self) -> float:
        """Seconds from the first to the last frame."""
        return float(self.times[-1] - self.times[0]) if self.n_frames else 0.0

    def entity(self, entity_id: str) -> Entity:
        """The entity with this id; :class:`KeyError` names the known ids otherwise."""
        for entity in self.entities:
            if entity.id == entity_id:
                return entity
        raise KeyError(f"no entity {entity_id!r} in recording {self.id!r} (has {', '.join(self.ids)})")

    @property
    def ids(self) -> tuple[str, ...]:
        """Entity ids in recording order."""
        return tuple(e.id for e in self.entities)

    def observed(self, entity_id: str) -> np.ndarray:
        """``(T,) bool``: frames in which any geometry of the entity is observed (not NaN).

        An entity without geometry tracks (e.g. the person a KIT hand belongs to) is never observed.
        """
        entity = self.entity(entity_id)
        seen = np.zeros(self.n_frames, dtype=bool)
        for track in (entity.points, entity.boxes):
            if track is not None:
                seen |= np.isfinite(track.reshape(self.n_frames, -1)).any(axis=1)
        return seen

    def frame_index(self, frame: int) -> int:
        """Position ``0..T-1`` of a source frame number; :class:`KeyError` if the frame is absent."""
        i = int(np.searchsorted(self.frames, frame))
        if i == self.n_frames or self.frames[i] != frame:
            raise KeyError(f"frame {frame} is not in recording {self.id!r}")
        return i


def _fail(rec: Recording, problem: str, *, where: str | None = None, field: str | None = None) -> None:
    raise RecordingError(rec.source.path, problem, where=where, field=field)


def _first_bad_frame(rec: Recording, bad: np.ndarray) -> str:
    index = int(np.flatnonzero(bad.reshape(len(bad), -1).any(axis=1))[0])
    return f"frame {int(rec.frames[index])}"


def validate(rec: Recording) -> None:
    """Check every invariant of a recording; raise :class:`RecordingError` at the first violation."""
    times, frames, dims = rec.times, rec.frames, rec.space.dims
    if times.ndim != 1 or frames.shape != times.shape:
        _fail(rec, f"times {times.shape} and frames {frames.shape} must both be (T,)", field="times")
    if rec.n_frames == 0:
        _fail(rec, "has no frames (expected at least one)", field="frames")
    if not np.isfinite(times).all():
        _fail(rec, "is not finite", where=_first_bad_frame(rec, ~np.isfinite(times)), field="times")
    for name, values in (("times", times), ("frames", frames)):
        step = np.diff(values)
        if (step <= 0).any():
            at = int(np.flatnonzero(step <= 0)[0]) + 1
            _fail(rec, f"{values[at]} does not increase after {values[at - 1]} (expected strictly increasing)",
                  where=f"frame {int(frames[at])}", field=name)
    seen: set[str] = set()
    for entity in rec.entities:
        if entity.id in seen:
            _fail(rec, "appears twice (expected unique entity ids)", where=f"entity {entity.id!r}", field="id")
        seen.add(entity.id)
        _validate_entity(rec, entity, dims)
    for entity in rec.entities:
        if entity.parent is not None and entity.parent not in seen:
            _fail(rec, f"names unknown entity {entity.parent!r}", where=f"entity {entity.id!r}", field="parent")
    if rec.ground_truth is not None:
        skeletons = {e.id for e in rec.entities if e.is_skeleton}
        derived = {body_part_id(p, part) for p in skeletons for part in BODY_PARTS}
        _validate_ground_truth(rec, rec.ground_truth, seen | derived)


def _validate_entity(rec: Recording, entity: Entity, dims: int) -> None:
    where = f"entity {entity.id!r}"
    n = rec.n_frames
    expected: dict[str, list[tuple[int | None, ...]]] = {
        "points": [(n, dims), (n, None, dims)],
        "boxes": [(n, 2, dims)],
        "orientation": [(n, 4), (n, None, 4)],
        "confidence": [(n,), (n, None)],
    }
    for name, shapes in expected.items():
        track = getattr(entity, name)
        if track is None:
            continue
        if not any(len(s) == track.ndim and all(a in (None, b) for a, b in zip(s, track.shape, strict=True))
                   for s in shapes):
            wanted = " or ".join(str(s).replace("None", "J") for s in shapes)
            _fail(rec, f"has shape {track.shape} (expected {wanted})", where=where, field=name)
        if np.isinf(track).any():
            _fail(rec, "is infinite (use NaN for 'not observed')", where=_first_bad_frame(rec, np.isinf(track)),
                  field=f"{entity.id}.{name}")
        bound = COORDINATE_BOUNDS[rec.space.units]
        if name in ("points", "boxes") and (far := np.abs(np.nan_to_num(track)) > bound).any():
            value = track[np.unravel_index(int(np.flatnonzero(far)[0]), track.shape)]
            _fail(rec, f"is {value:g} (expected within ±{bound:g} {rec.space.units} of the origin: no recorded "
                       "scene is that large)", where=_first_bad_frame(rec, far), field=f"{entity.id}.{name}")
    if entity.is_skeleton:
        if entity.skeleton not in JOINT_MODELS:
            _fail(rec, f"is {entity.skeleton!r} for a (T, J, D) joint track (expected one of "
                       f"{', '.join(JOINT_MODELS)})", where=where, field="skeleton")
        if entity.points is not None and entity.points.shape[1] != joint_count(entity.skeleton):
            _fail(rec, f"has {entity.points.shape[1]} joints (expected {joint_count(entity.skeleton)} "
                       f"for {entity.skeleton})", where=where, field="points")
    if entity.boxes is not None:
        boxes = entity.boxes
        nan = np.isnan(boxes).reshape(n, -1)
        partial = nan.any(axis=1) & ~nan.all(axis=1)
        if partial.any():
            _fail(rec, "is partly NaN (a box is observed whole or not at all)",
                  where=_first_bad_frame(rec, partial), field=f"{entity.id}.boxes")
        negative = boxes[:, 1] < boxes[:, 0]
        if negative.any():
            _fail(rec, "has a maximum corner below its minimum corner (negative box size)",
                  where=_first_bad_frame(rec, negative), field=f"{entity.id}.boxes")
    if entity.confidence is not None:
        c = entity.confidence
        if ((c < 0) | (c > 1)).any():
            _fail(rec, "is outside [0, 1]", where=_first_bad_frame(rec, (c < 0) | (c > 1)),
                  field=f"{entity.id}.confidence")


def _validate_ground_truth(rec: Recording, gt: GroundTruth, ids: set[str]) -> None:
    path = gt.source or rec.source.path
    first, last = int(rec.frames[0]), int(rec.frames[-1])
    for i, seg in enumerate(gt.segments):
        where = f"segment {i} ({seg.label})"
        for role, name in [("actor", seg.actor), ("object", seg.object), *seg.roles.items()]:
            if name is not None and name not in ids:
                raise RecordingError(path, f"names unknown entity {name!r} (known: {', '.join(sorted(ids))})",
                                     where=where, field=role)
        if not first <= seg.start_frame <= seg.end_frame <= last:
            raise RecordingError(path, f"frames {seg.start_frame}..{seg.end_frame} are not within "
                                       f"{first}..{last} in order", where=where, field="frames")
    for track in gt.relations:
        for role, name in (("subject", track.subject), ("object", track.object)):
            if name is not None and name not in ids:
                raise RecordingError(path, f"names unknown entity {name!r}", where="relations", field=role)
        if track.labels.shape != (rec.n_frames,):
            raise RecordingError(path, f"has {track.labels.shape} labels (expected ({rec.n_frames},))",
                                 where=f"relation {track.subject}-{track.object}", field="labels")
