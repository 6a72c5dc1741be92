"""Exports of recordings' knowledge graphs: as the store holds them, or as a NEEM for KnowRob / openEASE.

:func:`export` reads each recording's graph and its inferred graph from any :class:`activitykg.kg.store.Store`
(a folder or a SPARQL endpoint) and writes one document with an ``owl:Ontology`` header:

- ``ttl``, ``jsonld``, ``owl`` (RDF/XML): the graphs as they are, the header importing the project's
  ontology (for Protégé, owlready2, rdflib);
- ``neem``: RDF/XML that a KnowRob knowledge base loads (SWI-Prolog's ``load_rdf/3``): the header
  imports SOMA, DUL (and SOMA-HOME where household object classes are used) besides the project's
  ontology, and the data are what the store holds, in SOMA/DUL terms.

KnowRob asks asserted triples (``holds(A, dul:hasParticipant, P)``, ``has_type(T, dul:'Task')`` over
the class hierarchy it has loaded, which is SOMA's and DUL's, not ours), so every statement it reads
must be explicit in SOMA/DUL terms. The store's inferred graphs hold those statements already
(:mod:`activitykg.kg.classification`: ``dul:hasTimeInterval`` for ``akg:occursIn``,
``dul:hasParticipant`` for ``akg:hasPatient`` and ``soma:isPerformedBy``, ``soma:PickingUp`` and
``dul:Task`` for a task of ``akg:PickingUp``, …), and the rules and the recording state the
episode's ``dul:includesAction``, ``dul:includesAgent`` and an interaction's ``dul:hasConstituent``
(KnowRob's sub-actions), so the NEEM is the recording's graph and its inferred graph — the graph a
SPARQL client of the store sees — with the OWL 2 RL closure recomputed on top (:func:`neem_graph`),
so that a store built with ``--classifier none`` exports a NEEM in SOMA/DUL terms too. Space-time
histories (keyframes with WKT geometry) are left out: KnowRob reads poses from its ``tf`` collection,
which :func:`tf_documents` writes from the recording (JSON lines in the documents' shape that KnowRob's
TF logger stores: ``header.stamp`` / ``frame_id``, ``child_frame_id``, ``transform.translation`` /
``rotation``; the child frame is the entity IRI's last segment, as KnowRob's ``rdf_split_url`` names it).
Times stay on the recording's clock (seconds from its first frame; tf stamps are that many
milliseconds after the Unix epoch).
"""

from __future__ import annotations

import json
from collections.abc import Iterator
from dataclasses import dataclass
from datetime import UTC, datetime, timedelta
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import pyoxigraph as ox

from activitykg import ontology
from activitykg.errors import ActivityKGError
from activitykg.kg.classification import inferred
from activitykg.kg.store import Store, solutions
from activitykg.ontology.iris import (
    AKG,
    DUL,
    DUL_ONTOLOGY,
    GEO,
    ONTOLOGY,
    OWL,
    PROV,
    RDF,
    RDFS,
    SOMA,
    SOMA_HOME_ONTOLOGY,
    SOMA_ONTOLOGY,
    RecordingIRIs,
    inferred_graph,
)

if TYPE_CHECKING:
    from activitykg.grounding.config import GroundingConfig
    from activitykg.grounding.recording import Recording

#: ``--format`` names and the RDF syntax each writes.
FORMATS: dict[str, ox.RdfFormat] = {
    "neem": ox.RdfFormat.RDF_XML, "owl": ox.RdfFormat.RDF_XML, "ttl": ox.RdfFormat.TURTLE,
    "jsonld": ox.RdfFormat.JSON_LD,
}
#: SOMA classes declared only in SOMA-HOME.owl (a test checks this against ../shared/ontologies/soma); the module's
#: ``SOMA_HOME_CLASSES`` are these as rdflib terms.
_SOMA_HOME = frozenset({SOMA.Cup, SOMA.Bowl, SOMA.Bottle, SOMA.Knife, SOMA.Table})


def __getattr__(name: str) -> Any:
    if name == "SOMA_HOME_CLASSES":  # rdflib terms: rdflib is imported when they are asked for, not by the CLI
        from rdflib import URIRef

        return frozenset(URIRef(c) for c in _SOMA_HOME)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")

_PREFIXES = {"akg": str(AKG), "dul": str(DUL), "soma": str(SOMA), "prov": str(PROV), "rdfs": str(RDFS),
             "owl": str(OWL), "geo": str(GEO)}
_PROLOGUE = "".join(f"PREFIX {name}: <{iri}>\n" for name, iri in _PREFIXES.items())

#: What a NEEM leaves out, as a SPARQL update on one recording's data (the default graph of a scratch
#: store): space-time histories, which are KnowRob's tf stream, not RDF.
WITHOUT_HISTORIES = """
    DELETE { ?x ?p ?o } WHERE {
      ?history a akg:SpaceTimeHistory ; akg:hasKeyframe? ?keyframe .
      ?keyframe (akg:atTime|geo:hasGeometry)? ?x . ?x ?p ?o } ;
    DELETE WHERE { ?entity akg:hasSpaceTimeHistory ?history }"""

_RECORDINGS = f"""{_PROLOGUE}
SELECT ?graph ?label WHERE {{ GRAPH ?graph {{ ?graph a akg:Recording . OPTIONAL {{ ?graph rdfs:label ?label }} }} }}
ORDER BY ?graph"""


class ExportError(ActivityKGError):
    """An export cannot be made as asked: unknown recording or format, a recording without 3D poses."""


@dataclass(frozen=True)
class Export:
    """An export document and what is in it."""

    data: bytes
    format: str
    graphs: tuple[str, ...]
    triples: int
    actions: int


def recordings(store: Store) -> dict[str, str]:
    """The recording graphs of a store: graph IRI → recording id (its ``rdfs:label``)."""
    rows = solutions(store, _RECORDINGS)
    return {row["graph"].value: (row["label"].value if row["label"] else row["graph"].value) for row in rows}


def select_graphs(store: Store, recording: str | None) -> list[str]:
    """The graphs to export: every recording's, or the one named by its id or graph IRI."""
    found = recordings(store)
    if not found:
        raise ExportError("the store holds no recordings (add one with `activitykg build RECORDING`)")
    if recording is None:
        return list(found)
    chosen = [graph for graph, label in found.items() if recording in (graph, label)]
    if not chosen:
        raise ExportError(f"--graph {recording!r}: no such recording in the store "
                          f"(recordings: {', '.join(sorted(found.values()))})")
    return chosen


def export(store: Store, graphs: list[str], format: str) -> Export:
    """The recordings' graphs (with their inferred graphs) as one document in ``format``."""
    if format not in FORMATS:
        raise ExportError(f"--format {format!r}: expected one of {', '.join(FORMATS)}")
    triples: list[ox.Triple] = []
    for graph in graphs:
        data = neem_graph(store, graph) if format == "neem" else ox.Store()
        if format != "neem":
            for name in (graph, str(inferred_graph(graph))):
                data.bulk_load(store.dump(name), ox.RdfFormat.N_TRIPLES)
        triples += (quad.triple for quad in data.quads_for_pattern(None, None, None, ox.DefaultGraph()))
    header = _header(graphs, format, triples)
    a, action = ox.NamedNode(str(RDF.type)), ox.NamedNode(str(DUL.Action))
    actions = sum(1 for t in triples if t.predicate == a and t.object == action)
    # Sorted by subject, so that RDF/XML and Turtle describe each individual in one place.
    triples.sort(key=lambda t: (str(t.subject), str(t.predicate), str(t.object)))
    # pyoxigraph's stub: serialize returns bytes when given no output (None only after writing to one)
    body: bytes = ox.serialize([*header, *triples], format=FORMATS[format],  # type: ignore[assignment]
                               prefixes=_PREFIXES)
    return Export(body, format, tuple(graphs), len(header) + len(triples), actions)


def neem_graph(store: Store, graph: str) -> ox.Store:
    """A scratch store whose default graph is one recording's NEEM: its graph, its inferred graph, the
    OWL 2 RL closure of its graph (what the inferred graph of a store built with the ``rl`` classifier
    holds already), without its space-time histories."""
    data = store.dump(graph)
    closure = inferred(graph, data, "rl").ntriples
    neem = ox.Store()
    for ntriples in (data, store.dump(str(inferred_graph(graph))), closure):
        neem.bulk_load(ntriples, ox.RdfFormat.N_TRIPLES)
    neem.update(_PROLOGUE + WITHOUT_HISTORIES)
    return neem


def data_base(graph: str) -> str:
    """The data base IRI a recording graph was minted under (``<base>recording/<id>``, see
    :class:`activitykg.ontology.namespaces.RecordingIRIs`)."""
    base, found, _id = graph.rpartition("/recording/")
    if not found:
        raise ExportError(f"{graph} is not a recording graph (<base>recording/<id>)")
    return f"{base}/"


def document_iri(graphs: list[str], format: str) -> str:
    """The export document's ontology IRI: ``<recording>/<format>`` for one recording, else
    ``<base>recordings/<format>`` under the data base of the first one."""
    if len(graphs) == 1:
        return f"{graphs[0]}/{format}"
    return f"{data_base(graphs[0])}recordings/{format}"


def _header(graphs: list[str], format: str, triples: list[ox.Triple]) -> list[ox.Triple]:
    """The ``owl:Ontology`` statements: what the document imports and which recordings it holds."""
    doc = ox.NamedNode(document_iri(graphs, format))
    imports = [ONTOLOGY]
    if format == "neem":
        imports += [SOMA_ONTOLOGY, DUL_ONTOLOGY]
        used = {t.object.value for t in triples
                if t.predicate.value == str(RDF.type) and isinstance(t.object, ox.NamedNode)}
        if used & _SOMA_HOME:
            imports.append(SOMA_HOME_ONTOLOGY)
    header = [ox.Triple(doc, ox.NamedNode(str(RDF.type)), ox.NamedNode(str(OWL.Ontology)))]
    header += [ox.Triple(doc, ox.NamedNode(str(OWL.imports)), ox.NamedNode(str(iri))) for iri in imports]
    header += [ox.Triple(doc, ox.NamedNode(str(PROV.wasDerivedFrom)), ox.NamedNode(g)) for g in graphs]
    what = "a NEEM (KnowRob / openEASE)" if format == "neem" else "the knowledge graph"
    header.append(ox.Triple(doc, ox.NamedNode(str(RDFS.comment)), ox.Literal(
        f"{what} of {len(graphs)} recording(s), exported by activitykg {ontology.VERSION}")))
    return header


# -- the tf stream ---------------------------------------------------------------------------------------

def tf_documents(recording: Recording, graph: str, config: GroundingConfig | None = None) -> Iterator[dict]:
    """Every observed pose of every entity (body parts included), frame by frame, as KnowRob's ``tf`` documents.

    ``graph`` is the recording's graph IRI, whose data base names the entities' frames. The position
    is the entity's point (a box's centre, a joint); the rotation comes from its facing and side
    directions where it has them, else it is the identity.
    """
    if recording.space.dims != 3:
        raise ExportError(f"{recording.id}: the tf stream needs 3D poses; the recording is "
                          f"{recording.space.dims}D ({recording.space.units})")
    iris = RecordingIRIs(recording.id, data_base(graph))
    if str(iris.graph) != graph:
        raise ExportError(f"the recording {recording.id!r} is not the one of graph {graph} (its graph would be "
                          f"{iris.graph}); give the recording file that graph was built from")
    from activitykg.grounding.abstraction import abstract  # the body model: only the tf stream needs it

    histories = abstract(recording, config)
    rotations = _quaternions(histories.forward, histories.side)
    epoch = datetime(1970, 1, 1, tzinfo=UTC)
    sequence = 0
    for t, seconds in enumerate(histories.times.tolist()):
        stamp = (epoch + timedelta(seconds=seconds)).isoformat(timespec="milliseconds").replace("+00:00", "Z")
        for i, entity_id in enumerate(histories.ids):
            point = histories.points[t, i]
            if not np.isfinite(point).all():
                continue
            qx, qy, qz, qw = rotations[t, i].tolist()
            x, y, z = point.tolist()
            yield {
                "header": {"seq": sequence, "stamp": {"$date": stamp}, "frame_id": recording.space.frame},
                "child_frame_id": str(iris.entity(entity_id)).rsplit("/", 1)[1],
                "transform": {"translation": {"x": x, "y": y, "z": z},
                              "rotation": {"x": qx, "y": qy, "z": qz, "w": qw}},
                "__recorded": {"$date": stamp},
                "__topic": "tf",
            }
            sequence += 1


def write_tf(documents: Iterator[dict], path: str | Path) -> int:
    """Write tf documents as JSON lines (``mongoimport --collection tf``); return how many."""
    count = 0
    with open(path, "w", encoding="utf-8") as out:
        for document in documents:
            out.write(json.dumps(document, separators=(",", ":")) + "\n")
            count += 1
    return count


def _quaternions(forward: np.ndarray, side: np.ndarray) -> np.ndarray:
    """``(T, N, 4)`` quaternions ``(x, y, z, w)`` of the frames whose x axis is ``forward`` and y axis
    ``side`` (z = x × y); the identity where either is unknown."""
    x, y = forward, side
    z = np.cross(x, y)
    m = np.stack([x, y, z], axis=-1)  # columns are the frame's axes: the rotation matrix
    q = np.empty((*forward.shape[:-1], 4))
    trace = m[..., 0, 0] + m[..., 1, 1] + m[..., 2, 2]
    w = np.sqrt(np.maximum(0.0, 1.0 + trace)) / 2
    q[..., 0] = np.copysign(np.sqrt(np.maximum(0.0, 1 + m[..., 0, 0] - m[..., 1, 1] - m[..., 2, 2])) / 2,
                            m[..., 2, 1] - m[..., 1, 2])
    q[..., 1] = np.copysign(np.sqrt(np.maximum(0.0, 1 - m[..., 0, 0] + m[..., 1, 1] - m[..., 2, 2])) / 2,
                            m[..., 0, 2] - m[..., 2, 0])
    q[..., 2] = np.copysign(np.sqrt(np.maximum(0.0, 1 - m[..., 0, 0] - m[..., 1, 1] + m[..., 2, 2])) / 2,
                            m[..., 1, 0] - m[..., 0, 1])
    q[..., 3] = w
    unknown = ~np.isfinite(q).all(axis=-1)
    q[unknown] = (0.0, 0.0, 0.0, 1.0)
    return q


__all__ = [
    "FORMATS",
    "SOMA_HOME_CLASSES",  # noqa: F822 -- made by __getattr__
    "WITHOUT_HISTORIES",
    "Export",
    "ExportError",
    "data_base",
    "document_iri",
    "export",
    "neem_graph",
    "recordings",
    "select_graphs",
    "tf_documents",
    "write_tf",
]
