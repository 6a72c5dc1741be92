"""The ontology's terms and the IRIs of recording data as plain strings: the vocabularies without rdflib.

What :mod:`activitykg.ontology.namespaces` offers as rdflib terms, for code that writes N-Triples and
SPARQL text and never needs an rdflib object: building a recording's graphs (:mod:`activitykg.kg.populate`,
the rules, the classifier, loading) imports this module and not rdflib, whose import took a good
part of the CLI's start-up. The vocabularies are declared once, here; ``namespaces`` makes rdflib's
``DefinedNamespace`` classes of them, so that both hold the same terms, and its functions are these
returning ``URIRef``.

A :class:`Vocabulary` is closed like rdflib's: ``AKG.Cup`` is the IRI string of a declared term, an
unknown name raises ``AttributeError``. The external vocabularies (RDF, RDFS, OWL, XSD, OWL-Time,
GeoSPARQL, PROV-O, SOSA, …) declare the terms the project uses (``tests/ontology/test_terms.py`` finds
each in rdflib's own namespace of it); ``str(RDF)`` is a vocabulary's namespace IRI.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from typing import Any
from urllib.parse import quote, urlsplit

from activitykg.errors import ActivityKGError, ConfigError
from activitykg.families import FAMILIES, GROUNDED, Relation, all_relations
from activitykg.families import family as catalogue_family
from activitykg.families import relation as catalogue_relation
from activitykg.skeletons import JOINT_MODELS


class _Closed(type):
    """A vocabulary class: its annotated names (and ``_extras``) are its terms, ``_NS`` + name each."""

    _NS: str
    _terms: dict[str, str]

    def __new__(mcs, name: str, bases: tuple[type, ...], namespace: dict[str, Any]) -> _Closed:
        cls = super().__new__(mcs, name, bases, namespace)
        base = namespace.get("_NS", "")
        cls._terms = {term: base + term for term in (*namespace.get("__annotations__", ()),
                                                     *namespace.get("_extras", ()))}
        for term, iri in cls._terms.items():
            if term.isidentifier():
                setattr(cls, term, iri)
        return cls

    def __getattr__(cls, name: str) -> str:  # only for names that are no term
        if name.startswith("__"):
            raise AttributeError(name)
        raise AttributeError(f"term '{name}' not in namespace '{cls._NS}'")

    def __getitem__(cls, name: str) -> str:
        try:
            return cls._terms[name]
        except KeyError:
            raise AttributeError(f"term '{name}' not in namespace '{cls._NS}'") from None

    def __contains__(cls, item: object) -> bool:
        """A term's name or IRI."""
        return item in cls._terms or (isinstance(item, str) and item.startswith(cls._NS)
                                      and item[len(cls._NS):] in cls._terms)

    def __iter__(cls) -> Iterator[str]:
        """The terms' IRIs."""
        return iter(cls._terms.values())

    def __str__(cls) -> str:
        return cls._NS

    def terms(cls) -> tuple[str, ...]:
        """The names of the terms, as declared."""
        return tuple(cls._terms)


class Vocabulary(metaclass=_Closed):
    """Base of a closed vocabulary: ``_NS`` its namespace IRI, annotated names (``Cup: str``) and
    ``_extras`` its terms."""

    _NS = ""


# -- the external vocabularies: the terms the project uses --------------------------------------------

class RDF(Vocabulary):
    _NS = "http://www.w3.org/1999/02/22-rdf-syntax-ns#"
    type: str
    first: str
    rest: str
    nil: str


class RDFS(Vocabulary):
    _NS = "http://www.w3.org/2000/01/rdf-schema#"
    label: str
    comment: str
    subClassOf: str
    subPropertyOf: str
    domain: str
    range: str
    Datatype: str
    Literal: str


class OWL(Vocabulary):
    _NS = "http://www.w3.org/2002/07/owl#"
    Ontology: str
    Class: str
    Thing: str
    NamedIndividual: str
    ObjectProperty: str
    DatatypeProperty: str
    SymmetricProperty: str
    equivalentClass: str
    equivalentProperty: str
    hasValue: str
    intersectionOf: str
    unionOf: str
    inverseOf: str
    onProperty: str
    someValuesFrom: str
    imports: str
    versionInfo: str


class XSD(Vocabulary):
    _NS = "http://www.w3.org/2001/XMLSchema#"
    string: str
    boolean: str
    integer: str
    decimal: str
    double: str
    float: str


class TIME(Vocabulary):
    _NS = "http://www.w3.org/2006/time#"
    intervalBefore: str
    intervalMeets: str
    intervalOverlaps: str
    intervalFinishedBy: str
    intervalContains: str
    intervalStarts: str
    intervalEquals: str
    intervalStartedBy: str
    intervalDuring: str
    intervalFinishes: str
    intervalOverlappedBy: str
    intervalMetBy: str
    intervalAfter: str


class GEO(Vocabulary):
    _NS = "http://www.opengis.net/ont/geosparql#"
    hasGeometry: str
    asWKT: str
    wktLiteral: str


class PROV(Vocabulary):
    _NS = "http://www.w3.org/ns/prov#"
    Entity: str
    wasDerivedFrom: str


class SOSA(Vocabulary):
    _NS = "http://www.w3.org/ns/sosa/"
    Sensor: str


class SSN(Vocabulary):
    _NS = "http://www.w3.org/ns/ssn/"


class SKOS(Vocabulary):
    _NS = "http://www.w3.org/2004/02/skos/core#"


class DCTERMS(Vocabulary):
    _NS = "http://purl.org/dc/terms/"


class VANN(Vocabulary):
    _NS = "http://purl.org/vocab/vann/"


# -- the ontology and its modules -----------------------------------------------------------------------

#: The ontology's IRI; its modules are ``<ONTOLOGY>/<module>``, its terms ``<ONTOLOGY>#<name>``.
ONTOLOGY = "https://w3id.org/activitykg/ontology"
#: Default base of recording data: graphs and individuals of recording ``R`` are ``<base>recording/R…``.
DEFAULT_BASE = "https://w3id.org/activitykg/"


def module_iri(module: str) -> str:
    """IRI of an ontology module, e.g. ``module_iri("core")``."""
    return f"{ONTOLOGY}/{module}"


def version_iri(version: str) -> str:
    """The ``owl:versionIRI`` of a release: ``<ONTOLOGY>/<version>``."""
    return f"{ONTOLOGY}/{version}"


class UnknownTerm(ActivityKGError, KeyError):
    """A relation, calculus or label has no term in the ontology; the message lists what is known."""

    def __str__(self) -> str:  # KeyError would quote the message
        return str(self.args[0])


# -- relations of the grounding catalogue -------------------------------------------------------------

#: Allen's relations are OWL-Time's interval relations (same meaning, same converses).
ALLEN_PROPERTIES: dict[str, str] = {
    "b": TIME.intervalBefore, "m": TIME.intervalMeets, "o": TIME.intervalOverlaps,
    "fi": TIME.intervalFinishedBy, "di": TIME.intervalContains, "s": TIME.intervalStarts,
    "eq": TIME.intervalEquals, "si": TIME.intervalStartedBy, "d": TIME.intervalDuring,
    "f": TIME.intervalFinishes, "oi": TIME.intervalOverlappedBy, "mi": TIME.intervalMetBy,
    "bi": TIME.intervalAfter,
}
#: The point algebra's relations between time points.
POINT_PROPERTIES: dict[str, str] = {"<": "pointBefore", "=": "pointEquals", ">": "pointAfter"}
#: QTC_B symbols are made of ``-``, ``0`` and ``+``; in IRIs they are spelt ``m``, ``0``, ``p``.
_QTC_LETTERS = str.maketrans({"-": "m", "0": "0", "+": "p"})


def relation_local_name(relation: Relation) -> str:
    """Local name of a spatial or motion relation's fluent class: ``RCC8_ec``, ``QTCB_mp``, ``RA_b-m``."""
    symbol = relation.symbol.translate(_QTC_LETTERS) if relation.family == "qtcb" else relation.symbol
    return f"{catalogue_family(relation.family).tag}_{symbol}"


def calculus_local_name(family: str) -> str:
    """Local name of a family's calculus (a ``skos:ConceptScheme`` of its relations): ``RCC8Calculus``."""
    return f"{catalogue_family(family).tag}Calculus"


def fluent_group_local_name(family: str) -> str:
    """Local name of the class of all fluents of a spatial or motion family: ``RCC8Fluent``."""
    return f"{catalogue_family(family).tag}Fluent"


def joint_local_name(joint: str) -> str:
    """Local name of a skeleton joint type: ``HandRightJoint`` for the SDK's ``HandRight``."""
    return f"{joint}Joint"


def _generated_names() -> list[str]:
    """Terms that follow from the catalogues: relation classes, calculi, fluent groups, joint types."""
    names = [relation_local_name(r) for r in all_relations() if r.family in GROUNDED]
    names += list(POINT_PROPERTIES.values())
    names += [calculus_local_name(f.name) for f in FAMILIES]
    names += [fluent_group_local_name(f) for f in GROUNDED]
    names += sorted({joint_local_name(j) for joints in JOINT_MODELS.values() for j in joints})
    return names


class AKG(Vocabulary):
    """The activitykg ontology (``akg:``). Hand-written terms are listed here; :attr:`_extras` adds
    the generated ones (one class per spatial or motion relation, calculi, joint types)."""

    _NS = f"{ONTOLOGY}#"
    _extras = _generated_names()

    # core: things tracked in a recording
    Entity: str
    Person: str
    BodyPart: str
    Object: str
    isBodyPartOf: str
    hasBodyPart: str
    # core: the body model
    Head: str
    Neck: str
    Torso: str
    UpperArm: str
    Forearm: str
    Hand: str
    Thigh: str
    Shin: str
    Foot: str
    LeftBodyPart: str
    RightBodyPart: str
    LeftUpperArm: str
    RightUpperArm: str
    LeftForearm: str
    RightForearm: str
    LeftHand: str
    RightHand: str
    LeftThigh: str
    RightThigh: str
    LeftShin: str
    RightShin: str
    LeftFoot: str
    RightFoot: str
    SkeletonJoint: str
    JointModel: str
    KinectV2: str
    KinectV1: str
    spannedByJoint: str
    # core: kinds of object in the scene and the KIT data
    Cup: str
    Bowl: str
    Bottle: str
    Knife: str
    CuttingBoard: str
    Whisk: str
    Hammer: str
    Screwdriver: str
    Saw: str
    Sponge: str
    Banana: str
    Cereals: str
    Wood: str
    HardDrive: str
    Laptop: str
    Table: str
    ElectronicDevice: str
    Liquid: str
    # core: spatial entities
    SpatialEntity: str
    Point: str
    OrientedPoint: str
    LineSegment: str
    PolyLine: str
    Polygon: str
    Circle: str
    Rectangle: str
    Cuboid: str
    Sphere: str
    # core: temporal entities
    TimePoint: str
    TimeInterval: str
    startFrame: str
    endFrame: str
    # core: space-time histories
    SpaceTimeHistory: str
    Keyframe: str
    hasSpaceTimeHistory: str
    hasKeyframe: str
    atTime: str
    # core: the functions of Section 3 as quantities
    Quantity: str
    Position: str
    Size: str
    Distance: str
    Angle: str
    Velocity: str
    MovementDirection: str
    Rotation: str
    # core: recordings and calculi
    Recording: str
    recordedBy: str
    frameRate: str
    frameCount: str
    sourceFormat: str
    positionNoise: str
    touchTolerance: str
    releaseTolerance: str
    boxKind: str
    showsTilt: str
    Calculus: str
    converse: str
    # fluents
    Fluent: str
    UnaryFluent: str
    BinaryFluent: str
    SpatialFluent: str
    hasSubject: str
    hasObject: str
    isSubjectOf: str
    isObjectOf: str
    holdsIn: str
    holdsAt: str
    # fluents: qualitative constraints
    QualitativeConstraint: str
    InferredConstraint: str
    constraintSubject: str
    constraintObject: str
    allowsRelation: str
    appliesIn: str
    appliesAt: str
    # interactions
    InteractionTask: str
    Interaction: str
    ReachingFor: str
    PickingUp: str
    PuttingDown: str
    Passing: str
    PassingOver: str
    Retreating: str
    Approaching: str
    Lifting: str
    Placing: str
    Holding: str
    Pouring: str
    Cutting: str
    Hammering: str
    Sawing: str
    Stirring: str
    Screwing: str
    Drinking: str
    Wiping: str
    Idling: str
    EffectorRole: str
    PassedOverRole: str
    hasPatient: str
    hasRecipient: str
    hasDestination: str
    hasObjectPassedOver: str
    isPatientOf: str
    isRecipientOf: str
    isDestinationOf: str
    isPassedOverIn: str
    occursIn: str
    occursAt: str
    # interactions: evidence the rules derive, and defined classes for the reasoner
    Grip: str
    HandObjectContact: str
    ManipulatedObject: str
    Container: str
    LiquidFilledObject: str
    UnsafePassingOver: str
    # interactions: abduction
    HypothesisedObject: str
    wasAbducedFrom: str
    AbducedInteraction: str


class SOMA(Vocabulary):
    """The SOMA terms the project uses (``http://www.ease-crc.org/ont/SOMA.owl#``).

    ``Cup``, ``Bowl``, ``Bottle``, ``Knife`` and ``Table`` are declared only in ``SOMA-HOME.owl``.
    """

    _NS = "http://www.ease-crc.org/ont/SOMA.owl#"

    State: str
    Episode: str
    Hand: str
    Head: str
    Fluid: str
    Appliance: str
    DesignedContainer: str
    Cup: str
    Bowl: str
    Bottle: str
    Knife: str
    Table: str
    PhysicalTask: str
    Reaching: str
    Retracting: str
    PickingUp: str
    PuttingDown: str
    Lifting: str
    Placing: str
    Holding: str
    Pouring: str
    Cutting: str
    Stirring: str
    Delivering: str
    Actuating: str
    Cleaning: str
    AgentRole: str
    Patient: str
    RecipientRole: str
    Destination: str
    Instrument: str
    Location: str
    hasIntervalBegin: str
    hasIntervalEnd: str
    isPerformedBy: str
    involvesEffector: str
    containsObject: str


class DUL(Vocabulary):
    """The DOLCE+DnS Ultralite terms the project uses (``http://www.ontologydesignpatterns.org/ont/dul/DUL.owl#``)."""

    _NS = "http://www.ontologydesignpatterns.org/ont/dul/DUL.owl#"

    Action: str
    Event: str
    Task: str
    Role: str
    NaturalPerson: str
    PhysicalObject: str
    PhysicalBody: str
    DesignedArtifact: str
    TimeInterval: str
    SpaceRegion: str
    Region: str
    Quality: str
    Object: str
    Description: str
    Situation: str
    executesTask: str
    isTaskOf: str
    classifies: str
    hasParticipant: str
    isParticipantIn: str
    hasTimeInterval: str
    hasPart: str
    isPartOf: str
    hasRegion: str
    hasQuality: str
    includesObject: str
    includesEvent: str
    includesAction: str
    includesAgent: str
    involvesAgent: str
    hasConstituent: str


#: The ontology documents of SOMA and DUL as KnowRob and openEASE import them (the IRIs the files in
#: ``../shared/ontologies/soma`` declare; DUL's document IRI differs from its terms' namespace).
SOMA_ONTOLOGY = "http://www.ease-crc.org/ont/SOMA.owl"
DUL_ONTOLOGY = "http://www.ease-crc.org/ont/DUL.owl"
SOMA_HOME_ONTOLOGY = "http://www.ease-crc.org/ont/SOMA-HOME.owl"


class SD(Vocabulary):
    """The SPARQL 1.1 Service Description terms a SPARQL endpoint describes itself with."""

    _NS = "http://www.w3.org/ns/sparql-service-description#"

    Service: str
    Dataset: str
    Graph: str
    NamedGraph: str
    endpoint: str
    supportedLanguage: str
    SPARQL11Query: str
    SPARQL11Update: str
    resultFormat: str
    feature: str
    UnionDefaultGraph: str
    BasicFederatedQuery: str
    defaultDataset: str
    defaultGraph: str
    namedGraph: str
    name: str
    graph: str


class FORMAT(Vocabulary):
    """W3C's unique IRIs of file formats (https://www.w3.org/ns/formats/), as service descriptions name
    result formats; ``FORMAT["JSON-LD"]`` and ``FORMAT["N-Triples"]`` for the names with a hyphen."""

    _NS = "http://www.w3.org/ns/formats/"
    _extras = ("JSON-LD", "N-Triples")

    Turtle: str
    RDF_XML: str
    SPARQL_Results_JSON: str
    SPARQL_Results_XML: str
    SPARQL_Results_CSV: str
    SPARQL_Results_TSV: str


#: Prefix names of the vocabularies the project uses: readable names in query results, and SPARQL
#: that may use them without declaring them (``activitykg query``).
PREFIXES: dict[str, str] = {
    "akg": str(AKG), "dul": str(DUL), "soma": str(SOMA), "time": str(TIME), "geo": str(GEO), "prov": str(PROV),
    "sosa": str(SOSA), "ssn": str(SSN), "skos": str(SKOS), "dcterms": str(DCTERMS), "rdf": str(RDF),
    "rdfs": str(RDFS), "owl": str(OWL), "xsd": str(XSD),
}


def _family_relation(name: str) -> Relation:
    try:
        return catalogue_relation(name)
    except KeyError as missing:
        raise UnknownTerm(f"no ontology term for relation {name!r}: {missing.args[0]}") from None


def relation_term(name: str) -> str:
    """The ontology term of a grounding relation ``family:symbol``.

    Spatial and motion relations are fluent classes (``rcc8:ec`` → ``akg:RCC8_ec``); Allen's relations
    are OWL-Time's interval properties (``allen:m`` → ``time:intervalMeets``); the point algebra's are
    properties between time points (``point:<`` → ``akg:pointBefore``).
    """
    relation = _family_relation(name)
    if relation.family == "allen":
        return ALLEN_PROPERTIES[relation.symbol]
    if relation.family == "point":
        return AKG[POINT_PROPERTIES[relation.symbol]]
    return AKG[relation_local_name(relation)]


def _terms_by_name() -> dict[str, str]:
    return {relation_term(r.name): r.name for r in all_relations()}


_NAMES: dict[str, str] = _terms_by_name()


def relation_name(term: str) -> str:
    """The grounding name ``family:symbol`` of a relation term (the inverse of :func:`relation_term`)."""
    try:
        return _NAMES[str(term)]
    except KeyError:
        raise UnknownTerm(f"{term} is not the term of a relation of the grounding catalogue") from None


def calculus_term(family: str) -> str:
    """The calculus (``skos:ConceptScheme``) of a relation family, e.g. ``akg:RCC8Calculus``."""
    if family not in (f.name for f in FAMILIES):
        known = ", ".join(f.name for f in FAMILIES)
        raise UnknownTerm(f"no calculus {family!r} in the ontology (known: {known})")
    return AKG[calculus_local_name(family)]


def fluent_group(family: str) -> str:
    """The class of all fluents of a spatial or motion family, e.g. ``akg:RCC8Fluent``."""
    if family not in GROUNDED:
        raise UnknownTerm(f"family {family!r} has no fluent class (fluent families: {', '.join(GROUNDED)})")
    return AKG[fluent_group_local_name(family)]


def joint_term(joint: str) -> str:
    """The class of a skeleton joint type named as the Kinect SDK names it (``HandRight``)."""
    if not any(joint in joints for joints in JOINT_MODELS.values()):
        raise UnknownTerm(f"no joint {joint!r} in the joint models ({', '.join(JOINT_MODELS)})")
    return AKG[joint_local_name(joint)]


#: Interaction labels of the ground truth (the generated scene, KIT, the paper's Table 3) → task classes;
#: ``handover`` names the pass abduced where no object was tracked (``queries/rules/handover.rq``).
TASKS: dict[str, str] = {
    "reach_for": AKG.ReachingFor, "pick_up": AKG.PickingUp, "pick": AKG.PickingUp,
    "put_down": AKG.PuttingDown, "put": AKG.PuttingDown, "pass": AKG.Passing, "handover": AKG.Passing,
    "passing_over": AKG.PassingOver, "retreat": AKG.Retreating, "approach": AKG.Approaching,
    "lift": AKG.Lifting, "place": AKG.Placing, "hold": AKG.Holding, "pour": AKG.Pouring, "cut": AKG.Cutting,
    "hammer": AKG.Hammering, "saw": AKG.Sawing, "stir": AKG.Stirring, "screw": AKG.Screwing,
    "drink": AKG.Drinking, "wipe": AKG.Wiping, "idle": AKG.Idling,
}

#: Class labels of objects in the generated scene and the KIT data → object classes.
OBJECT_CLASSES: dict[str, str] = {
    "cup": AKG.Cup, "bowl": AKG.Bowl, "bottle": AKG.Bottle, "knife": AKG.Knife,
    "cutting board": AKG.CuttingBoard, "whisk": AKG.Whisk, "hammer": AKG.Hammer,
    "screwdriver": AKG.Screwdriver, "saw": AKG.Saw, "sponge": AKG.Sponge, "banana": AKG.Banana,
    "cereals": AKG.Cereals, "wood": AKG.Wood, "hard drive": AKG.HardDrive, "laptop": AKG.Laptop,
    "table": AKG.Table,
}

#: Entity kinds of :class:`activitykg.grounding.recording.Kind` → classes.
KIND_CLASSES: dict[str, str] = {
    "person": AKG.Person, "hand": AKG.Hand, "body_part": AKG.BodyPart, "object": AKG.Object,
}


def task_class(label: str) -> str:
    """The task class of an interaction label (``"passing_over"`` → ``akg:PassingOver``)."""
    try:
        return TASKS[label]
    except KeyError:
        raise UnknownTerm(f"no task class for interaction {label!r} (known: {', '.join(sorted(TASKS))})") from None


# -- IRIs of recording data -----------------------------------------------------------------------------

def checked_base(base: str) -> str:
    """``base`` if it can be the base of recording data (absolute, ending in ``/``); :class:`ConfigError` otherwise."""
    parts = urlsplit(base)
    if not (parts.scheme and parts.netloc) or not base.endswith("/") or parts.query or parts.fragment:
        raise ConfigError(f"base IRI {base!r} must be an absolute http(s) IRI ending in '/' "
                          f"(e.g. {DEFAULT_BASE!r})")
    return base


def _segment(name: str) -> str:
    """A source-data name as one IRI path segment (``right hand_1`` → ``right%20hand_1``)."""
    return quote(str(name), safe="")


def inferred_graph(graph: str) -> str:
    """The inferred graph of a recording graph: ``<graph>/inferred`` (dropped and recomputed on its own)."""
    return f"{graph}/inferred"


def asserted_graph(graph: str) -> str:
    """The graph of the constraints a user asserted about a graph: ``<graph>/asserted`` (kept when it is rebuilt)."""
    return f"{graph}/asserted"


def closure_graph(graph: str) -> str:
    """The graph of what ``activitykg constraints closure`` inferred from a graph's constraints: ``<graph>/closure``."""
    return f"{graph}/closure"


class RecordingIRIs:
    """The IRIs of one recording's data: ``<base>recording/<id>`` and what lies below it.

    The graph holding the recording and the recording individual (``akg:Recording``) share one IRI;
    entities, fluents, actions and their parts follow the patterns of ``ontology/README.md``.
    Names from the source data are percent-encoded into single path segments. The IRIs are strings
    here; :class:`activitykg.ontology.namespaces.RecordingIRIs` makes them rdflib terms.
    """

    #: What the IRIs are made as (``str`` here, rdflib's ``URIRef`` in :mod:`activitykg.ontology.namespaces`).
    IRI: Callable[[str], str] = str

    def __init__(self, recording_id: str, base: str = DEFAULT_BASE) -> None:
        if not recording_id:
            raise ConfigError("recording id is empty (it names the recording's graph)")
        self.base = checked_base(base)
        self.recording = self.IRI(f"{self.base}recording/{_segment(recording_id)}")

    @property
    def graph(self) -> str:
        """The named graph of the recording (the same IRI as the recording individual)."""
        return self.recording

    @property
    def inferred(self) -> str:
        """The named graph of what a reasoner inferred from the recording graph: ``…/inferred``."""
        return self.IRI(inferred_graph(self.recording))

    @property
    def asserted(self) -> str:
        """The named graph of the constraints ``activitykg constraints assert`` added: ``…/asserted``."""
        return self.IRI(asserted_graph(self.recording))

    @property
    def closure(self) -> str:
        """The named graph of the constraints ``activitykg constraints closure`` inferred: ``…/closure``."""
        return self.IRI(closure_graph(self.recording))

    def entity(self, entity_id: str) -> str:
        """A tracked entity: ``…/entity/<id>``."""
        return self.IRI(f"{self.recording}/entity/{_segment(entity_id)}")

    def contents(self, entity_id: str) -> str:
        """What an entity contains (e.g. the liquid in a full cup): ``…/entity/<id>/contents``."""
        return self.IRI(f"{self.entity(entity_id)}/contents")

    def history(self, entity_id: str) -> str:
        """An entity's space-time history: ``…/entity/<id>/history``."""
        return self.IRI(f"{self.entity(entity_id)}/history")

    def keyframe(self, entity_id: str, frame: int) -> str:
        """An entity's keyframe at a source frame number: ``…/entity/<id>/history/<frame>``."""
        return self.IRI(f"{self.history(entity_id)}/{int(frame)}")

    def fluent(self, number: int) -> str:
        """The ``number``-th fluent (row of the fluent table): ``…/fluent/<n>``."""
        return self.IRI(f"{self.recording}/fluent/{int(number)}")

    def action(self, name: str | int) -> str:
        """An interaction: ``…/action/<name>`` (the rules name it ``<label>-<digest of its grounding>``)."""
        return self.IRI(f"{self.recording}/action/{_segment(str(name))}")

    @classmethod
    def interval(cls, owner: str) -> str:
        """The time interval (or point) of a fluent or action: ``<owner>/interval``."""
        return cls.IRI(f"{owner}/interval")

    @classmethod
    def task(cls, action: str) -> str:
        """The task individual an action executes: ``<action>/task``."""
        return cls.IRI(f"{action}/task")

    @classmethod
    def role(cls, action: str, role: str) -> str:
        """A role in an action's task (``agent``, ``effector``, ``patient``, ``recipient``, ``destination``,
        ``passed-over``): ``<action>/role/<role>``."""
        return cls.IRI(f"{action}/role/{_segment(role)}")
