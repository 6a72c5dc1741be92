"""The project's own recording format: versioned, documented, exact on round trip.

Two containers hold the same content:

- **JSON** (``.json``) for small recordings and hand-written ones. A top-level object::

    {"format": "activitykg-recording", "version": 1, "id": "scene-1",
     "space": {"dims": 3, "units": "m", "up": "+z", "frame": "world", "image_size": null},
     "source": {"path": null, "format": "synthetic", "sensor": "…", "rate": 30.0, "notes": []},
     "times": [0.0, 0.0333, …], "frames": [0, 1, …],
     "entities": [{"id": "cup", "kind": "object", "label": "cup", "parent": null, "skeleton": null,
                   "properties": {"contents": "liquid"},
                   "tracks": {"boxes": {"shape": [T, 2, 3], "values": [flat, row-major, null = NaN]}}}],
     "ground_truth": {"source": null,
                      "segments": [{"label": "reach_for", "start_frame": 3, "end_frame": 40,
                                    "actor": "Person1.right_hand", "object": "cup", "roles": {}}],
                      "relations": [{"subject": "hand_1", "object": "cup_1", "labels": ["holding", …]}]}}

  ``kind`` is one of ``person``, ``hand``, ``body_part``, ``object``; tracks are any of ``points``
  ``(T, D)`` or ``(T, J, D)``, ``boxes`` ``(T, 2, D)``, ``orientation`` ``(T, 4)`` or ``(T, J, 4)``
  (quaternions w, x, y, z), ``confidence`` ``(T,)`` or ``(T, J)``. Numbers are written with
  Python's shortest exact representation, so float64 values come back bit for bit.
- **NPZ** (``.npz``) for large recordings: the same header as JSON in the array ``header`` with
  each track's ``values`` replaced by the name of an array in the archive (``times``, ``frames``,
  ``entity3.boxes``, ``relation0``); no pickles.

Reading checks every field and the version (this code reads version 1) and raises
:class:`RecordingError` naming the file and field.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np

from activitykg.errors import RecordingError
from activitykg.grounding.readers.fields import get, load_json
from activitykg.grounding.recording import Entity, GroundTruth, Kind, Recording, RelationTrack, Segment, Source, Space

FORMAT = "activitykg-recording"
VERSION = 1
TRACKS = ("points", "boxes", "orientation", "confidence")
#: The JSON types of an inline track's values, by numpy kind (null is NaN in float tracks).
_JSON_TYPES: dict[str, tuple[type, ...]] = {"f": (int, float, type(None)), "i": (int,), "U": (str,)}
_TYPE_NAMES = {"f": "numbers or null", "i": "integers", "U": "strings"}


def looks_like(data: object) -> bool:
    """True for a parsed native JSON document (used by format detection)."""
    return isinstance(data, dict) and data.get("format") == FORMAT


def write(recording: Recording, path: Path) -> Path:
    """Write ``recording`` as ``.json`` or ``.npz`` (by the file's suffix); return the path."""
    path = Path(path)
    if path.suffix not in (".json", ".npz"):
        raise RecordingError(path, "has an unknown suffix (expected .json or .npz)")
    arrays: dict[str, np.ndarray] = {}
    inline = path.suffix == ".json"

    def store(name: str, array: np.ndarray) -> Any:
        if inline:
            flat = array.reshape(-1)
            values = flat.tolist()
            if array.dtype.kind not in "iU":
                values = [None if math.isnan(v) else v for v in values]
            return {"shape": list(array.shape), "values": values}
        arrays[name] = array
        return {"shape": list(array.shape), "values": name}

    header = {
        "format": FORMAT,
        "version": VERSION,
        "id": recording.id,
        "space": {"dims": recording.space.dims, "units": recording.space.units, "up": recording.space.up,
                  "frame": recording.space.frame,
                  "image_size": list(recording.space.image_size) if recording.space.image_size else None},
        "source": {"path": recording.source.path, "format": recording.source.format,
                   "sensor": recording.source.sensor, "rate": recording.source.rate,
                   "notes": list(recording.source.notes), "origin": recording.source.origin},
        "times": store("times", recording.times),
        "frames": store("frames", recording.frames),
        "entities": [
            {"id": e.id, "kind": str(e.kind), "label": e.label, "parent": e.parent, "skeleton": e.skeleton,
             "properties": dict(e.properties),
             "tracks": {t: store(f"entity{i}.{t}", getattr(e, t)) for t in TRACKS if getattr(e, t) is not None}}
            for i, e in enumerate(recording.entities)
        ],
        "ground_truth": None,
    }
    gt = recording.ground_truth
    if gt is not None:
        header["ground_truth"] = {
            "source": gt.source,
            "segments": [{"label": s.label, "start_frame": s.start_frame, "end_frame": s.end_frame,
                          "actor": s.actor, "object": s.object, "roles": dict(s.roles)} for s in gt.segments],
            "relations": [{"subject": r.subject, "object": r.object, "labels": store(f"relation{i}", r.labels)}
                          for i, r in enumerate(gt.relations)],
        }
    path.parent.mkdir(parents=True, exist_ok=True)
    if inline:
        path.write_text(json.dumps(header, allow_nan=False), encoding="utf-8")
    else:
        np.savez_compressed(path, allow_pickle=False, header=np.array(json.dumps(header)), **arrays)
    return path


def read(path: Path) -> Recording:
    """Read a native ``.json`` or ``.npz`` recording; its ``source`` is the one it was saved with.

    Any problem, including one found when the content is validated, names ``path``.
    """
    path = Path(path)
    archive = None
    if path.suffix == ".npz":
        import zipfile  # what np.load reads an .npz with (only then: reading a KIT take needs no zipfile)

        try:
            archive = np.load(path, allow_pickle=False)
            header = json.loads(str(archive["header"]))
        except (OSError, ValueError, KeyError, zipfile.BadZipFile) as err:
            raise RecordingError(path, f"is not a readable activitykg .npz ({err})") from None
    else:
        header = load_json(path)
    try:
        return _parse(header, path, archive)
    except RecordingError as err:
        if err.path == str(path):
            raise
        raise RecordingError(path, err.problem, where=err.where, field=err.field) from None


def _parse(doc: Any, path: Path, archive: Any) -> Recording:
    if not looks_like(doc):
        raise RecordingError(path, f"is not an activitykg recording (expected \"format\": \"{FORMAT}\")",
                             field="format")
    version = get(doc, "version", int, path, "top level")
    if version != VERSION:
        raise RecordingError(path, f"is {version}; this activitykg reads version {VERSION}", field="version")

    def array(spec: Any, where: str, dtype: type) -> np.ndarray:
        shape = get(spec, "shape", list, path, where, "shape")
        values = get(spec, "values", (list, str), path, where, "values")
        if isinstance(values, str):
            if archive is None or values not in archive:
                raise RecordingError(path, f"names array {values!r}, which the archive lacks", where=where,
                                     field="values")
            data = np.asarray(archive[values])
        else:
            # Exact JSON types: numpy would take true as 1.0 and "0.5" as 0.5 without a word.
            allowed = _JSON_TYPES[np.dtype(dtype).kind]
            wrong = next((i for i, v in enumerate(values) if type(v) not in allowed), None)
            if wrong is not None:
                raise RecordingError(path, f"holds {json.dumps(values[wrong])[:40]} at index {wrong} (expected "
                                           f"{_TYPE_NAMES[np.dtype(dtype).kind]})", where=where, field="values")
            try:
                data = np.array([np.nan if v is None else v for v in values], dtype=dtype)
            except (TypeError, ValueError, OverflowError):
                raise RecordingError(path, f"holds a value that is not of type {np.dtype(dtype).name}",
                                     where=where, field="values") from None
        if not all(isinstance(d, int) and d >= 0 for d in shape) or int(np.prod(shape)) != data.size:
            raise RecordingError(path, f"shape {shape} does not fit {data.size} values", where=where, field="shape")
        return data.reshape(shape).astype(dtype, copy=False)

    space_doc = get(doc, "space", dict, path, "top level")
    size = get(space_doc, "image_size", list, path, "space", optional=True)
    space = Space(get(space_doc, "dims", int, path, "space"), get(space_doc, "units", str, path, "space"),
                  get(space_doc, "up", str, path, "space"), get(space_doc, "frame", str, path, "space"),
                  tuple(size) if size else None)
    src = get(doc, "source", dict, path, "top level")
    source = Source(get(src, "path", str, path, "source", optional=True), get(src, "format", str, path, "source"),
                    get(src, "sensor", str, path, "source"), get(src, "rate", float, path, "source", optional=True),
                    notes=tuple(get(src, "notes", list, path, "source", optional=True) or ()),
                    origin=get(src, "origin", str, path, "source", optional=True))
    times = array(get(doc, "times", dict, path, "top level"), "times", np.float64)
    frames = array(get(doc, "frames", dict, path, "top level"), "frames", np.int64)
    entities = []
    for i, e in enumerate(get(doc, "entities", list, path, "top level")):
        where = f"entities[{i}]"
        kind = get(e, "kind", str, path, where)
        if kind not in tuple(Kind):
            raise RecordingError(path, f"is {kind!r} (expected one of {', '.join(Kind)})", where=where, field="kind")
        tracks = get(e, "tracks", dict, path, where)
        unknown = set(tracks) - set(TRACKS)
        if unknown:
            raise RecordingError(path, f"has unknown track(s) {sorted(unknown)} (expected {', '.join(TRACKS)})",
                                 where=where, field="tracks")
        entities.append(Entity(
            get(e, "id", str, path, where), Kind(kind), get(e, "label", str, path, where),
            parent=get(e, "parent", str, path, where, optional=True),
            skeleton=get(e, "skeleton", str, path, where, optional=True),
            properties=get(e, "properties", dict, path, where, optional=True) or {},
            **{t: array(spec, f"{where}.tracks.{t}", np.float64) for t, spec in tracks.items()}))
    gt = None
    gt_doc = get(doc, "ground_truth", dict, path, "top level", optional=True)
    if gt_doc is not None:
        segments = []
        for i, s in enumerate(get(gt_doc, "segments", list, path, "ground_truth")):
            where = f"ground_truth.segments[{i}]"
            segments.append(Segment(get(s, "label", str, path, where), get(s, "start_frame", int, path, where),
                                    get(s, "end_frame", int, path, where),
                                    get(s, "actor", str, path, where, optional=True),
                                    get(s, "object", str, path, where, optional=True),
                                    get(s, "roles", dict, path, where, optional=True) or {}))
        relations = []
        for i, r in enumerate(get(gt_doc, "relations", list, path, "ground_truth")):
            where = f"ground_truth.relations[{i}]"
            relations.append(RelationTrack(get(r, "subject", str, path, where),
                                           get(r, "object", str, path, where, optional=True),
                                           array(get(r, "labels", dict, path, where), where, str)))
        gt = GroundTruth(tuple(segments), tuple(relations), get(gt_doc, "source", str, path, "ground_truth",
                                                                optional=True))
    return Recording(get(doc, "id", str, path, "top level"), times, frames, tuple(entities), space, source, gt)
