"""The ontology's terms as named constants, the external vocabularies it uses, and IRIs of recording data.

Modelled on rdflib's namespace modules: :class:`AKG` lists every term of the activitykg ontology
(a test holds it and the Turtle sources together, both ways), and :class:`SOMA` and :class:`DUL` list
the terms of SOMA and DUL the project uses (a test finds each in ``../shared/ontologies/soma``).
OWL-Time, GeoSPARQL, PROV-O, SOSA, SSN, SKOS and DCTERMS are rdflib's own closed namespaces, re-exported
here so that code imports every vocabulary from one place. Unknown names raise ``AttributeError``:
no IRI strings scattered through code.

:func:`relation_term` maps a grounding relation name (``"rcc8:ec"``, ``"qtcb:-+"``, ``"allen:m"``) to
its term: a fluent class for spatial and motion relations, OWL-Time's interval property for Allen's
relations, a point-algebra property for the point algebra. :class:`RecordingIRIs` mints the IRIs of
one recording's data under a configurable base (see ``ontology/README.md`` for the patterns).

The terms and IRIs are declared once, as plain strings, in :mod:`activitykg.ontology.iris` (what the
build of a recording uses, without importing rdflib); this module is their rdflib form.
"""

from __future__ import annotations

from rdflib import URIRef
from rdflib.namespace import (
    DCTERMS,
    GEO,
    OWL,
    PROV,
    RDF,
    RDFS,
    SKOS,
    SOSA,
    SSN,
    TIME,
    VANN,
    XSD,
    DefinedNamespace,
    DefinedNamespaceMeta,
    Namespace,
)

from activitykg.ontology import iris
from activitykg.ontology.iris import (  # noqa: F401 -- names of this module too, strings or functions as they were
    DEFAULT_BASE,
    POINT_PROPERTIES,
    PREFIXES,
    UnknownTerm,
    calculus_local_name,
    checked_base,
    fluent_group_local_name,
    joint_local_name,
    relation_local_name,
    relation_name,
)

__all__ = [
    "AKG",
    "DCTERMS",
    "DEFAULT_BASE",
    "DUL",
    "DUL_ONTOLOGY",
    "FORMAT",
    "GEO",
    "ONTOLOGY",
    "OWL",
    "PREFIXES",
    "PROV",
    "RDF",
    "RDFS",
    "SD",
    "SKOS",
    "SOMA",
    "SOMA_HOME_ONTOLOGY",
    "SOMA_ONTOLOGY",
    "SOSA",
    "SSN",
    "TIME",
    "VANN",
    "XSD",
    "RecordingIRIs",
    "UnknownTerm",
    "calculus_term",
    "checked_base",
    "fluent_group",
    "inferred_graph",
    "joint_term",
    "module_iri",
    "relation_name",
    "relation_term",
    "version_iri",
]

#: The ontology's IRI; its modules are ``<ONTOLOGY>/<module>``, its terms ``<ONTOLOGY>#<name>``.
ONTOLOGY = URIRef(iris.ONTOLOGY)


def module_iri(module: str) -> URIRef:
    """IRI of an ontology module, e.g. ``module_iri("core")``."""
    return URIRef(iris.module_iri(module))


def version_iri(version: str) -> URIRef:
    """The ``owl:versionIRI`` of a release: ``<ONTOLOGY>/<version>``."""
    return URIRef(iris.version_iri(version))


def _defined(vocabulary: type[iris.Vocabulary]) -> type[DefinedNamespace]:
    """rdflib's closed namespace of a vocabulary of :mod:`activitykg.ontology.iris`: the same terms, as
    annotations (the hand-written ones) and ``_extras`` (the generated ones)."""
    extras = tuple(getattr(vocabulary, "_extras", ()))
    members = {"__doc__": vocabulary.__doc__, "__module__": __name__, "__qualname__": vocabulary.__name__,
               "__annotations__": {term: "URIRef" for term in vocabulary.terms() if term not in extras},
               "_NS": Namespace(str(vocabulary)), "_fail": True, "_extras": list(extras)}
    return DefinedNamespaceMeta(vocabulary.__name__, (DefinedNamespace,), members)  # type: ignore[return-value]


#: The activitykg ontology (``akg:``): its hand-written terms and, in ``_extras``, the generated ones
#: (one class per spatial or motion relation, calculi, joint types).
AKG = _defined(iris.AKG)
#: The SOMA terms the project uses; ``Cup``, ``Bowl``, ``Bottle``, ``Knife`` and ``Table`` are SOMA-HOME's.
SOMA = _defined(iris.SOMA)
#: The DOLCE+DnS Ultralite terms the project uses.
DUL = _defined(iris.DUL)
#: The SPARQL 1.1 Service Description terms a SPARQL endpoint describes itself with.
SD = _defined(iris.SD)
#: W3C's IRIs of file formats; ``FORMAT["JSON-LD"]`` and ``FORMAT["N-Triples"]`` for the names with a hyphen.
FORMAT = _defined(iris.FORMAT)

#: The ontology documents of SOMA and DUL as KnowRob and openEASE import them.
SOMA_ONTOLOGY = URIRef(iris.SOMA_ONTOLOGY)
DUL_ONTOLOGY = URIRef(iris.DUL_ONTOLOGY)
SOMA_HOME_ONTOLOGY = URIRef(iris.SOMA_HOME_ONTOLOGY)

#: Allen's relations are OWL-Time's interval relations (same meaning, same converses).
ALLEN_PROPERTIES: dict[str, URIRef] = {symbol: URIRef(term) for symbol, term in iris.ALLEN_PROPERTIES.items()}
#: Interaction labels of the ground truth → task classes (:data:`activitykg.ontology.iris.TASKS`).
TASKS: dict[str, URIRef] = {label: URIRef(term) for label, term in iris.TASKS.items()}
#: Class labels of objects in the generated scene and the KIT data → object classes.
OBJECT_CLASSES: dict[str, URIRef] = {label: URIRef(term) for label, term in iris.OBJECT_CLASSES.items()}
#: Entity kinds of :class:`activitykg.grounding.recording.Kind` → classes.
KIND_CLASSES: dict[str, URIRef] = {kind: URIRef(term) for kind, term in iris.KIND_CLASSES.items()}


def relation_term(name: str) -> URIRef:
    """The ontology term of a grounding relation ``family:symbol``.

    Spatial and motion relations are fluent classes (``rcc8:ec`` → ``akg:RCC8_ec``); Allen's relations
    are OWL-Time's interval properties (``allen:m`` → ``time:intervalMeets``); the point algebra's are
    properties between time points (``point:<`` → ``akg:pointBefore``).
    """
    return URIRef(iris.relation_term(name))


def calculus_term(family: str) -> URIRef:
    """The calculus (``skos:ConceptScheme``) of a relation family, e.g. ``akg:RCC8Calculus``."""
    return URIRef(iris.calculus_term(family))


def fluent_group(family: str) -> URIRef:
    """The class of all fluents of a spatial or motion family, e.g. ``akg:RCC8Fluent``."""
    return URIRef(iris.fluent_group(family))


def joint_term(joint: str) -> URIRef:
    """The class of a skeleton joint type named as the Kinect SDK names it (``HandRight``)."""
    return URIRef(iris.joint_term(joint))


def task_class(label: str) -> URIRef:
    """The task class of an interaction label (``"passing_over"`` → ``akg:PassingOver``)."""
    return URIRef(iris.task_class(label))


def inferred_graph(graph: str) -> URIRef:
    """The inferred graph of a recording graph: ``<graph>/inferred`` (dropped and recomputed on its own)."""
    return URIRef(iris.inferred_graph(graph))


def asserted_graph(graph: str) -> URIRef:
    """The graph of the constraints a user asserted about a graph: ``<graph>/asserted`` (kept when it is rebuilt)."""
    return URIRef(iris.asserted_graph(graph))


def closure_graph(graph: str) -> URIRef:
    """The graph of what ``activitykg constraints closure`` inferred from a graph's constraints: ``<graph>/closure``."""
    return URIRef(iris.closure_graph(graph))


class RecordingIRIs(iris.RecordingIRIs):
    """The IRIs of one recording's data (:class:`activitykg.ontology.iris.RecordingIRIs`) as rdflib terms."""

    IRI = URIRef
