"""A grounded recording as RDF: entities, fluents as reified states, metadata and keyframes.

Follows the ABox patterns of ``ontology/README.md`` exactly. The output is N-Triples text of the
recording's named graph, built column by column from the fluent table; per-frame geometry is never
exploded into triples: each entity's space-time history is summarised by keyframes at the frames
where one of its fluents starts or ends, linked to the source recording.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, field

import numpy as np

from activitykg.grounding.calibration import Calibration
from activitykg.grounding.fluents import FluentTable
from activitykg.grounding.histories import Histories
from activitykg.grounding.recording import Kind, Recording
from activitykg.kg.ntriples import boolean, double, integer, iri, lines, text, typed
from activitykg.ontology import container_classes
from activitykg.ontology.iris import (
    AKG,
    DUL,
    GEO,
    KIND_CLASSES,
    OBJECT_CLASSES,
    OWL,
    PROV,
    RDF,
    RDFS,
    SOMA,
    SOSA,
    RecordingIRIs,
    relation_term,
)
from activitykg.skeletons import split_body_part_id

Triple = tuple[str, str, str]

A, LABEL, INDIVIDUAL = iri(RDF.type), iri(RDFS.label), iri(OWL.NamedIndividual)
BEGIN, END = iri(SOMA.hasIntervalBegin), iri(SOMA.hasIntervalEnd)
START_FRAME, END_FRAME = iri(AKG.startFrame), iri(AKG.endFrame)


@dataclass(frozen=True)
class KGEntity:
    """An entity as the knowledge graph holds it (body parts derived from skeletons included)."""

    id: str
    kind: Kind
    label: str
    parent: str | None = None
    properties: dict[str, str] = field(default_factory=dict)


def kg_entities(recording: Recording, histories: Histories) -> list[KGEntity]:
    """The recording's entities, then the body parts the body model derived, each once."""
    found = {e.id: KGEntity(e.id, e.kind, e.label, e.parent, dict(e.properties)) for e in recording.entities}
    for i, entity_id in enumerate(histories.ids):
        if entity_id not in found:
            found[entity_id] = KGEntity(entity_id, histories.kinds[i], histories.labels[i], histories.parents[i])
    return list(found.values())


def entity_class(entity: KGEntity) -> str:
    """The most specific ontology class of an entity: ``akg:RightHand``, ``akg:Head``, ``akg:Cup``, …"""
    if entity.kind is Kind.OBJECT:
        return OBJECT_CLASSES.get(entity.label, AKG.Object)
    if entity.kind in (Kind.HAND, Kind.BODY_PART):
        derived = split_body_part_id(entity.id)
        part = derived[1] if derived else entity.label.replace(" ", "_")
        name = "".join(word.capitalize() for word in part.split("_"))
        try:
            return AKG[name]
        except AttributeError:
            pass
    return KIND_CLASSES[str(entity.kind)]


def interval_triples(owner: str, start_frame: int, end_frame: int, start_time: float, end_time: float, *,
                     action: bool = False) -> Iterator[Triple]:
    """The time of a fluent (``holdsIn``/``holdsAt``) or an action (``occursIn``/``occursAt``): a
    ``TimeInterval``, or a ``TimePoint`` when it spans one frame, at ``<owner>/interval``."""
    node = iri(RecordingIRIs.interval(owner))
    point = start_frame == end_frame
    link = (AKG.occursAt if point else AKG.occursIn) if action else (AKG.holdsAt if point else AKG.holdsIn)
    yield iri(owner), iri(link), node
    yield node, A, iri(AKG.TimePoint if point else AKG.TimeInterval)
    yield node, A, INDIVIDUAL
    yield node, BEGIN, double(start_time)
    yield node, END, double(end_time)
    yield node, START_FRAME, integer(start_frame)
    yield node, END_FRAME, integer(end_frame)


def populate(recording: Recording, fluents: FluentTable, histories: Histories, iris: RecordingIRIs,
             calibration: Calibration | None = None) -> bytes:
    """N-Triples of the recording's graph: metadata, entities, fluents, histories.

    With the ``calibration`` the histories were grounded with, the recording states its measured noise
    and contact tolerances, and each entity what its boxes are (``akg:boxKind``) and whether it can be
    seen to tilt (``akg:showsTilt``).
    """
    entities = kg_entities(recording, histories)
    triples: list[Triple] = []
    triples += _metadata(recording, iris, entities, len(fluents))
    if calibration is not None:
        triples += _calibration(calibration, histories, iris)
    triples += _entities(entities, iris)
    triples += _fluents(fluents, iris)
    triples += _histories(fluents, histories, iris)
    return lines(triples)


def _metadata(rec: Recording, iris: RecordingIRIs, entities: list[KGEntity], n_fluents: int) -> Iterator[Triple]:
    node, src = iri(iris.recording), rec.source
    yield node, A, iri(AKG.Recording)
    yield node, A, INDIVIDUAL
    yield node, LABEL, text(rec.id)
    yield node, iri(AKG.sourceFormat), text(src.format)
    yield node, iri(AKG.frameCount), integer(rec.n_frames)
    if src.rate:
        yield node, iri(AKG.frameRate), double(src.rate)
    sensor = iri(f"{iris.recording}/sensor")
    yield node, iri(AKG.recordedBy), sensor
    yield sensor, A, iri(SOSA.Sensor)
    yield sensor, A, INDIVIDUAL
    yield sensor, LABEL, text(src.sensor)
    source = iri(f"{iris.recording}/source")
    yield node, iri(PROV.wasDerivedFrom), source
    yield source, A, iri(PROV.Entity)
    yield source, LABEL, text(src.path or f"{src.format} recording {rec.id}")
    for entity in entities:
        yield node, iri(DUL.includesObject), iri(iris.entity(entity.id))
        if entity.kind is Kind.PERSON:  # KnowRob lists an episode's people by dul:includesAgent
            yield node, iri(DUL.includesAgent), iri(iris.entity(entity.id))
    for n in range(1, n_fluents + 1):
        yield node, iri(DUL.includesEvent), iri(iris.fluent(n))


def _calibration(calibration: Calibration, h: Histories, iris: RecordingIRIs) -> Iterator[Triple]:
    node = iri(iris.recording)
    if np.isfinite(calibration.noise):
        yield node, iri(AKG.positionNoise), double(calibration.noise)
    yield node, iri(AKG.touchTolerance), double(calibration.touch)
    yield node, iri(AKG.releaseTolerance), double(calibration.release)
    for i, entity_id in enumerate(h.ids):
        if np.isfinite(h.boxes[:, i]).any():
            yield iri(iris.entity(entity_id)), iri(AKG.boxKind), text(calibration.box_kind(i))
            yield iri(iris.entity(entity_id)), iri(AKG.showsTilt), boolean(calibration.shows_tilt[i])


def _entities(entities: list[KGEntity], iris: RecordingIRIs) -> Iterator[Triple]:
    containers = container_classes()
    for entity in entities:
        node = iri(iris.entity(entity.id))
        cls = entity_class(entity)
        yield node, A, iri(cls)
        if cls in containers:  # what the rules need of the class hierarchy, without a reasoner
            yield node, A, iri(SOMA.DesignedContainer)
        yield node, A, INDIVIDUAL
        yield node, LABEL, text(entity.id)
        if entity.parent is not None:
            yield node, iri(AKG.isBodyPartOf), iri(iris.entity(entity.parent))
            yield iri(iris.entity(entity.parent)), iri(AKG.hasBodyPart), node
        if entity.properties.get("contents") == "liquid":
            contents = iri(iris.contents(entity.id))
            yield node, iri(SOMA.containsObject), contents
            yield contents, A, iri(AKG.Liquid)
            yield contents, A, INDIVIDUAL
            yield contents, LABEL, text(f"contents of {entity.id}")


def _fluents(table: FluentTable, iris: RecordingIRIs) -> Iterator[Triple]:
    classes = [iri(relation_term(name)) for name in table.relation_names]
    entities = [iri(iris.entity(name)) for name in table.entity_names]
    subject, obj = iri(AKG.hasSubject), iri(AKG.hasObject)
    columns = zip(table.relation.tolist(), table.subject.tolist(), table.object.tolist(), table.start_frame.tolist(),
                  table.end_frame.tolist(), table.start_time.tolist(), table.end_time.tolist(), strict=True)
    for n, (r, s, o, f0, f1, t0, t1) in enumerate(columns, start=1):
        fluent = iris.fluent(n)
        node = iri(fluent)
        yield node, A, classes[r]
        yield node, A, INDIVIDUAL
        yield node, subject, entities[s]
        if o >= 0:
            yield node, obj, entities[o]
        yield from interval_triples(fluent, f0, f1, t0, t1)


def _wkt(box: np.ndarray) -> tuple[str, str]:
    """The ontology class and WKT of a ``(2, D)`` box: a 2D rectangle, or a 3D cuboid as a polyhedral surface."""
    (x0, y0, *z0), (x1, y1, *z1) = box.tolist()
    if not z0:
        return AKG.Rectangle, f"POLYGON(({x0} {y0}, {x1} {y0}, {x1} {y1}, {x0} {y1}, {x0} {y0}))"
    za, zb = z0[0], z1[0]
    corner = {(i, j, k): f"{(x0, x1)[i]} {(y0, y1)[j]} {(za, zb)[k]}" for i in (0, 1) for j in (0, 1) for k in (0, 1)}
    faces = [((0, 0, 0), (0, 1, 0), (1, 1, 0), (1, 0, 0)), ((0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1)),
             ((0, 0, 0), (1, 0, 0), (1, 0, 1), (0, 0, 1)), ((0, 1, 0), (0, 1, 1), (1, 1, 1), (1, 1, 0)),
             ((0, 0, 0), (0, 0, 1), (0, 1, 1), (0, 1, 0)), ((1, 0, 0), (1, 1, 0), (1, 1, 1), (1, 0, 1))]
    rings = ", ".join("((" + ", ".join(corner[c] for c in (*face, face[0])) + "))" for face in faces)
    return AKG.Cuboid, f"POLYHEDRALSURFACE Z ({rings})"


def _histories(table: FluentTable, h: Histories, iris: RecordingIRIs) -> Iterator[Triple]:
    """Per entity with geometry, keyframes at the frames where one of its fluents starts or ends."""
    position = {name: h.ids.index(name) for name in table.entity_names if name in h.ids}
    frame_index = {int(f): t for t, f in enumerate(h.frames.tolist())}
    for name, i in position.items():
        code = table.entity_names.index(name)
        mine = (table.subject == code) | (table.object == code)
        frames = np.unique(np.concatenate([table.start_frame[mine], table.end_frame[mine]]))
        boxes = h.boxes[[frame_index[int(f)] for f in frames], i]
        observed = np.isfinite(boxes).all(axis=(1, 2))
        if not observed.any():
            continue
        history = iri(iris.history(name))
        yield iri(iris.entity(name)), iri(AKG.hasSpaceTimeHistory), history
        yield history, A, iri(AKG.SpaceTimeHistory)
        yield history, A, INDIVIDUAL
        yield history, iri(PROV.wasDerivedFrom), iri(iris.recording)
        for frame, box in zip(frames[observed].tolist(), boxes[observed], strict=True):
            keyframe = iris.keyframe(name, frame)
            node, time, geometry = iri(keyframe), iri(f"{keyframe}/time"), iri(f"{keyframe}/geometry")
            seconds = float(h.times[frame_index[frame]])
            kind, wkt = _wkt(box)
            yield history, iri(AKG.hasKeyframe), node
            yield node, A, iri(AKG.Keyframe)
            yield node, A, INDIVIDUAL
            yield node, iri(AKG.atTime), time
            yield time, A, iri(AKG.TimePoint)
            yield time, A, INDIVIDUAL
            yield time, BEGIN, double(seconds)
            yield time, END, double(seconds)
            yield time, START_FRAME, integer(frame)
            yield time, END_FRAME, integer(frame)
            yield node, iri(GEO.hasGeometry), geometry
            yield geometry, A, iri(kind)
            yield geometry, A, INDIVIDUAL
            yield geometry, iri(GEO.asWKT), typed(wkt, GEO.wktLiteral)
