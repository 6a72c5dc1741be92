"""The activitykg OWL 2 ontology: Turtle sources in modules that import each other, and their loading.

The modules (``<name>.ttl`` beside this file, each an ``owl:Ontology`` ``<ONTOLOGY>/<name>``) are the
source of truth; ``activitykg.ttl`` is the ontology ``<ONTOLOGY>`` itself, importing all of them.
:func:`load` reads them as they are; :func:`merged` is the one-document form that is published
(one ontology header, no imports between the project's own modules). ``README.md`` beside this file
describes the modules and the patterns recording data follows.
"""

from __future__ import annotations

import functools
from collections import defaultdict
from pathlib import Path
from typing import TYPE_CHECKING, Any

from activitykg import __version__

if TYPE_CHECKING:  # rdflib is imported by what returns its objects: a build never loads it
    from rdflib import Graph, URIRef

    from activitykg.ontology.namespaces import ONTOLOGY

__all__ = ["CREATED", "CREATOR", "LICENSE", "MODULES", "ONTOLOGY", "SOURCES", "VERSION", "container_classes", "load",
           "merged", "ontology_iri", "source_file"]

#: Folder of the Turtle sources.
SOURCES = Path(__file__).resolve().parent
#: The modules, each importing only modules before it; ``activitykg`` is the whole ontology.
MODULES: tuple[str, ...] = ("external", "core", "body", "fluents", "spatial", "motion", "temporal", "interactions",
                            "activitykg")
#: The release the sources describe (``owl:versionInfo``): the package's version.
VERSION = __version__
CREATOR = "activitykg developers"
LICENSE = "https://spdx.org/licenses/MIT"
CREATED = "2026-12-14"


def source_file(module: str) -> Path:
    """The Turtle file of a module."""
    if module not in MODULES:
        raise KeyError(f"no ontology module {module!r} (modules: {', '.join(MODULES)})")
    return SOURCES / f"{module}.ttl"


def __getattr__(name: str) -> Any:
    if name == "ONTOLOGY":  # the ontology's IRI as an rdflib term (a string: activitykg.ontology.iris.ONTOLOGY)
        from activitykg.ontology.namespaces import ONTOLOGY

        return ONTOLOGY
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def ontology_iri(module: str) -> URIRef:
    """The ``owl:Ontology`` IRI of a module (the whole ontology for ``activitykg``)."""
    from activitykg.ontology.namespaces import ONTOLOGY, module_iri

    return ONTOLOGY if module == "activitykg" else module_iri(module)


def load(modules: tuple[str, ...] = MODULES) -> Graph:
    """The given modules (all by default) parsed into one rdflib graph, headers and imports included."""
    from rdflib import Graph

    graph = Graph()
    for module in modules:
        graph.parse(source_file(module), format="turtle")
    return graph


def merged() -> Graph:
    """The whole ontology as one document: the ontology header of ``<ONTOLOGY>`` and every axiom.

    The modules' own ``owl:Ontology`` statements and the imports between them are dropped (their
    content is all here), so that Protégé, owlready2 or KnowRob load one file without looking up
    module IRIs; ``dcterms:hasPart`` still names the modules.
    """
    from rdflib.namespace import OWL

    from activitykg.ontology.namespaces import ONTOLOGY, module_iri

    graph = load()
    for module in MODULES:
        if module != "activitykg":
            graph.remove((module_iri(module), None, None))
    graph.remove((ONTOLOGY, OWL.imports, None))
    return graph


@functools.cache
def container_classes() -> frozenset[str]:
    """IRIs of the object classes of the ontology that are containers: subclasses of ``soma:DesignedContainer``.

    Read from the Turtle (``external.ttl`` states which SOMA-HOME classes are containers, ``core.ttl``
    which of the project's classes specialise them), so a recording's graph can say which of its
    objects are containers without a reasoner. Parsed by pyoxigraph: a build never loads rdflib.
    """
    import pyoxigraph as ox

    from activitykg.ontology.iris import RDFS, SOMA

    narrower: dict[str, set[str]] = defaultdict(set)
    for module in ("external", "core"):
        for triple in ox.parse(path=str(source_file(module)), format=ox.RdfFormat.TURTLE):
            if (triple.predicate.value == str(RDFS.subClassOf) and isinstance(triple.subject, ox.NamedNode)
                    and isinstance(triple.object, ox.NamedNode)):
                narrower[triple.object.value].add(triple.subject.value)
    found: set[str] = set()
    frontier = [str(SOMA.DesignedContainer)]
    while frontier:
        for cls in narrower[frontier.pop()] - found:
            found.add(cls)
            frontier.append(cls)
    return frozenset(found)
