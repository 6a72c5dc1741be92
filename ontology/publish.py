"""Publish the ontology: one RDF document (Turtle, RDF/XML, JSON-LD, N-Triples) or HTML documentation.

Every serialisation is :func:`activitykg.ontology.merged`: the ontology ``<https://w3id.org/activitykg/ontology>``
with its version IRI and all modules' axioms in one document. ``owl`` is RDF/XML, the format Protégé,
owlready2 and KnowRob (SWI-Prolog's ``load_rdf/3``) read. ``html`` is pyLODE's documentation of every
class and property of the akg namespace, one page with in-page links, written to ``DIR/index.html``.
"""

from __future__ import annotations

import logging
from pathlib import Path
from typing import TYPE_CHECKING

from activitykg import ontology
from activitykg.errors import ActivityKGError
from activitykg.ontology.iris import AKG, DCTERMS, DUL, GEO, PROV, SKOS, SOMA, SOSA, TIME, VANN

if TYPE_CHECKING:  # rdflib is imported when a graph is made, not with the CLI's commands
    from rdflib import Graph

#: ``--format`` names and the rdflib serialiser each uses.
RDF_FORMATS: dict[str, str] = {"ttl": "turtle", "owl": "xml", "jsonld": "json-ld", "nt": "nt"}
FORMATS: tuple[str, ...] = (*RDF_FORMATS, "html")

_PREFIXES = {"akg": AKG, "dul": DUL, "soma": SOMA, "time": TIME, "geo": GEO, "prov": PROV, "sosa": SOSA,
             "skos": SKOS, "dcterms": DCTERMS, "vann": VANN}


class PublishError(ActivityKGError):
    """The ontology cannot be published as asked (unknown format, unusable destination)."""


def published_graph() -> Graph:
    """The merged ontology with the project's prefixes bound (for readable Turtle and JSON-LD)."""
    graph = ontology.merged()
    for prefix, namespace in _PREFIXES.items():
        graph.bind(prefix, str(namespace), replace=True)
    return graph


def serialise(format: str) -> bytes:
    """The whole ontology in one RDF format: ``ttl``, ``owl`` (RDF/XML), ``jsonld`` or ``nt``."""
    if format not in RDF_FORMATS:
        raise PublishError(f"format {format!r} is not an RDF format (expected one of {', '.join(RDF_FORMATS)}; "
                           "html writes a folder)")
    return published_graph().serialize(format=RDF_FORMATS[format], encoding="utf-8")


def documented_graph() -> Graph:
    """What the HTML documents: the ontology without the bare declarations of other vocabularies' terms.

    Those declarations (``soma:Cup a owl:Class``) only make the ontology OWL 2 DL on its own; their
    documentation is their vocabularies'. References to them stay and link out.
    """
    from rdflib import URIRef

    from activitykg.ontology.namespaces import AKG as AKG_TERMS
    from activitykg.ontology.namespaces import RDF

    graph = published_graph()
    for subject in set(graph.subjects(RDF.type, None)):
        if isinstance(subject, URIRef) and subject != ontology.ONTOLOGY and subject not in AKG_TERMS:
            graph.remove((subject, None, None))
    return graph


def _pylode_page_maker() -> type:
    """pyLODE's page maker, imported without letting it reconfigure logging.

    Importing pylode runs ``logging.basicConfig(level=DEBUG)`` (in its supermodel profile), which
    would print every later debug message of every library; the root logger is put back as it was.
    """
    root = logging.getLogger()
    handlers, level = list(root.handlers), root.level
    from pylode.profiles.ontpub import OntPub

    for handler in root.handlers[:]:
        if handler not in handlers:
            root.removeHandler(handler)
    root.setLevel(level)
    return OntPub


def write_html(folder: Path) -> Path:
    """Write pyLODE's documentation of the ontology to ``folder/index.html`` and return that path."""
    page_maker = _pylode_page_maker()
    folder = Path(folder)
    if folder.exists() and not folder.is_dir():
        raise PublishError(f"{folder}: is a file (html output is a folder; give a folder to write index.html into)")
    folder.mkdir(parents=True, exist_ok=True)
    page = folder / "index.html"
    page_maker(documented_graph()).make_html(destination=page)
    return page


def publish(format: str, out: Path) -> Path:
    """Write the ontology in ``format`` to ``out`` (a file, or for ``html`` a folder); return what was written."""
    if format == "html":
        return write_html(out)
    data = serialise(format)
    out = Path(out)
    if out.is_dir():
        raise PublishError(f"{out}: is a folder (give a file name, e.g. {out / ('activitykg.' + format)})")
    if not out.parent.is_dir():
        raise PublishError(f"{out.parent}: no such folder")
    out.write_bytes(data)
    return out


__all__ = ["FORMATS", "RDF_FORMATS", "PublishError", "documented_graph", "publish", "published_graph",
           "serialise", "write_html"]
