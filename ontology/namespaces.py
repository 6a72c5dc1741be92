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
"""

from __future__ import annotations

from urllib.parse import quote, urlsplit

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
    Namespace,
)

from activitykg.errors import ActivityKGError, ConfigError
from activitykg.families import FAMILIES, GROUNDED, Relation, all_relations
from activitykg.families import family as catalogue_family
from activitykg.families import relation as catalogue_relation
from activitykg.skeletons import JOINT_MODELS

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
ONTOLOGY = URIRef("https://w3id.org/activitykg/ontology")
#: Default base of recording data: graphs and individuals of recording ``R`` are ``<base>recording/R…``.
DEFAULT_BASE = "https://w3id.org/activitykg/"


def module_iri(module: str) -> URIRef:
    """IRI of an ontology module, e.g. ``module_iri("core")``."""
    return URIRef(f"{ONTOLOGY}/{module}")


def version_iri(version: str) -> URIRef:
    """The ``owl:versionIRI`` of a release: ``<ONTOLOGY>/<version>``."""
    return URIRef(f"{ONTOLOGY}/{version}")


class UnknownTerm(ActivityKGError, KeyError):
    """A relation, calculus or label has no term in the ontology; the message lists what is known."""

    def __str__(self) -> str:  # KeyError would quote the message
        return str(self.args[0])


# -- relations of the grounding catalogue -------------------------------------------------------------

#: Allen's relations are OWL-Time's interval relations (same meaning, same converses).
ALLEN_PROPERTIES: dict[str, URIRef] = {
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


class AKG(DefinedNamespace):
    """The activitykg ontology (``akg:``). Hand-written terms are listed here; :attr:`_extras` adds
    the generated ones (one class per spatial or motion relation, calculi, joint types)."""

    _NS = Namespace(f"{ONTOLOGY}#")
    _fail = True
    _extras = _generated_names()

    # core: things tracked in a recording
    Entity: URIRef
    Person: URIRef
    BodyPart: URIRef
    Object: URIRef
    isBodyPartOf: URIRef
    hasBodyPart: URIRef
    # core: the body model
    Head: URIRef
    Neck: URIRef
    Torso: URIRef
    UpperArm: URIRef
    Forearm: URIRef
    Hand: URIRef
    Thigh: URIRef
    Shin: URIRef
    Foot: URIRef
    LeftBodyPart: URIRef
    RightBodyPart: URIRef
    LeftUpperArm: URIRef
    RightUpperArm: URIRef
    LeftForearm: URIRef
    RightForearm: URIRef
    LeftHand: URIRef
    RightHand: URIRef
    LeftThigh: URIRef
    RightThigh: URIRef
    LeftShin: URIRef
    RightShin: URIRef
    LeftFoot: URIRef
    RightFoot: URIRef
    SkeletonJoint: URIRef
    JointModel: URIRef
    KinectV2: URIRef
    KinectV1: URIRef
    spannedByJoint: URIRef
    # core: kinds of object in the scene and the KIT data
    Cup: URIRef
    Bowl: URIRef
    Bottle: URIRef
    Knife: URIRef
    CuttingBoard: URIRef
    Whisk: URIRef
    Hammer: URIRef
    Screwdriver: URIRef
    Saw: URIRef
    Sponge: URIRef
    Banana: URIRef
    Cereals: URIRef
    Wood: URIRef
    HardDrive: URIRef
    Laptop: URIRef
    Table: URIRef
    ElectronicDevice: URIRef
    Liquid: URIRef
    # core: spatial entities
    SpatialEntity: URIRef
    Point: URIRef
    OrientedPoint: URIRef
    LineSegment: URIRef
    PolyLine: URIRef
    Polygon: URIRef
    Circle: URIRef
    Rectangle: URIRef
    Cuboid: URIRef
    Sphere: URIRef
    # core: temporal entities
    TimePoint: URIRef
    TimeInterval: URIRef
    startFrame: URIRef
    endFrame: URIRef
    # core: space-time histories
    SpaceTimeHistory: URIRef
    Keyframe: URIRef
    hasSpaceTimeHistory: URIRef
    hasKeyframe: URIRef
    atTime: URIRef
    # core: the functions of Section 3 as quantities
    Quantity: URIRef
    Position: URIRef
    Size: URIRef
    Distance: URIRef
    Angle: URIRef
    Velocity: URIRef
    MovementDirection: URIRef
    Rotation: URIRef
    # core: recordings and calculi
    Recording: URIRef
    recordedBy: URIRef
    frameRate: URIRef
    frameCount: URIRef
    sourceFormat: URIRef
    positionNoise: URIRef
    touchTolerance: URIRef
    releaseTolerance: URIRef
    boxKind: URIRef
    showsTilt: URIRef
    Calculus: URIRef
    converse: URIRef
    # fluents
    Fluent: URIRef
    UnaryFluent: URIRef
    BinaryFluent: URIRef
    SpatialFluent: URIRef
    hasSubject: URIRef
    hasObject: URIRef
    isSubjectOf: URIRef
    isObjectOf: URIRef
    holdsIn: URIRef
    holdsAt: URIRef
    # fluents: qualitative constraints
    QualitativeConstraint: URIRef
    InferredConstraint: URIRef
    constraintSubject: URIRef
    constraintObject: URIRef
    allowsRelation: URIRef
    appliesIn: URIRef
    appliesAt: URIRef
    # interactions
    InteractionTask: URIRef
    Interaction: URIRef
    ReachingFor: URIRef
    PickingUp: URIRef
    PuttingDown: URIRef
    Passing: URIRef
    PassingOver: URIRef
    Retreating: URIRef
    Approaching: URIRef
    Lifting: URIRef
    Placing: URIRef
    Holding: URIRef
    Pouring: URIRef
    Cutting: URIRef
    Hammering: URIRef
    Sawing: URIRef
    Stirring: URIRef
    Screwing: URIRef
    Drinking: URIRef
    Wiping: URIRef
    Idling: URIRef
    EffectorRole: URIRef
    PassedOverRole: URIRef
    hasPatient: URIRef
    hasRecipient: URIRef
    hasDestination: URIRef
    hasObjectPassedOver: URIRef
    isPatientOf: URIRef
    isRecipientOf: URIRef
    isDestinationOf: URIRef
    isPassedOverIn: URIRef
    occursIn: URIRef
    occursAt: URIRef
    # interactions: evidence the rules derive, and defined classes for the reasoner
    Grip: URIRef
    HandObjectContact: URIRef
    ManipulatedObject: URIRef
    Container: URIRef
    LiquidFilledObject: URIRef
    UnsafePassingOver: URIRef
    # interactions: abduction
    HypothesisedObject: URIRef
    wasAbducedFrom: URIRef
    AbducedInteraction: URIRef


class SOMA(DefinedNamespace):
    """The SOMA terms the project uses (``http://www.ease-crc.org/ont/SOMA.owl#``).

    ``Cup``, ``Bowl``, ``Bottle``, ``Knife`` and ``Table`` are declared only in ``SOMA-HOME.owl``.
    """

    _NS = Namespace("http://www.ease-crc.org/ont/SOMA.owl#")
    _fail = True

    State: URIRef
    Episode: URIRef
    Hand: URIRef
    Head: URIRef
    Fluid: URIRef
    Appliance: URIRef
    DesignedContainer: URIRef
    Cup: URIRef
    Bowl: URIRef
    Bottle: URIRef
    Knife: URIRef
    Table: URIRef
    PhysicalTask: URIRef
    Reaching: URIRef
    Retracting: URIRef
    PickingUp: URIRef
    PuttingDown: URIRef
    Lifting: URIRef
    Placing: URIRef
    Holding: URIRef
    Pouring: URIRef
    Cutting: URIRef
    Stirring: URIRef
    Delivering: URIRef
    Actuating: URIRef
    Cleaning: URIRef
    AgentRole: URIRef
    Patient: URIRef
    RecipientRole: URIRef
    Destination: URIRef
    Instrument: URIRef
    Location: URIRef
    hasIntervalBegin: URIRef
    hasIntervalEnd: URIRef
    isPerformedBy: URIRef
    involvesEffector: URIRef
    containsObject: URIRef


class DUL(DefinedNamespace):
    """The DOLCE+DnS Ultralite terms the project uses (``http://www.ontologydesignpatterns.org/ont/dul/DUL.owl#``)."""

    _NS = Namespace("http://www.ontologydesignpatterns.org/ont/dul/DUL.owl#")
    _fail = True

    Action: URIRef
    Event: URIRef
    Task: URIRef
    Role: URIRef
    NaturalPerson: URIRef
    PhysicalObject: URIRef
    PhysicalBody: URIRef
    DesignedArtifact: URIRef
    TimeInterval: URIRef
    SpaceRegion: URIRef
    Region: URIRef
    Quality: URIRef
    Object: URIRef
    Description: URIRef
    Situation: URIRef
    executesTask: URIRef
    isTaskOf: URIRef
    classifies: URIRef
    hasParticipant: URIRef
    isParticipantIn: URIRef
    hasTimeInterval: URIRef
    hasPart: URIRef
    isPartOf: URIRef
    hasRegion: URIRef
    hasQuality: URIRef
    includesObject: URIRef
    includesEvent: URIRef
    includesAction: URIRef
    includesAgent: URIRef
    involvesAgent: URIRef
    hasConstituent: URIRef


#: The ontology documents of SOMA and DUL as KnowRob and openEASE import them (the IRIs the files in
#: ``../shared/ontologies/soma`` declare; DUL's document IRI differs from its terms' namespace).
SOMA_ONTOLOGY = URIRef("http://www.ease-crc.org/ont/SOMA.owl")
DUL_ONTOLOGY = URIRef("http://www.ease-crc.org/ont/DUL.owl")
SOMA_HOME_ONTOLOGY = URIRef("http://www.ease-crc.org/ont/SOMA-HOME.owl")


class SD(DefinedNamespace):
    """The SPARQL 1.1 Service Description terms a SPARQL endpoint describes itself with."""

    _NS = Namespace("http://www.w3.org/ns/sparql-service-description#")
    _fail = True

    Service: URIRef
    Dataset: URIRef
    Graph: URIRef
    NamedGraph: URIRef
    endpoint: URIRef
    supportedLanguage: URIRef
    SPARQL11Query: URIRef
    SPARQL11Update: URIRef
    resultFormat: URIRef
    feature: URIRef
    UnionDefaultGraph: URIRef
    BasicFederatedQuery: URIRef
    defaultDataset: URIRef
    defaultGraph: URIRef
    namedGraph: URIRef
    name: URIRef
    graph: URIRef


class FORMAT(DefinedNamespace):
    """W3C's unique IRIs of file formats (https://www.w3.org/ns/formats/), as service descriptions name
    result formats; ``FORMAT["JSON-LD"]`` and ``FORMAT["N-Triples"]`` for the names with a hyphen."""

    _NS = Namespace("http://www.w3.org/ns/formats/")
    _fail = True
    _extras = ("JSON-LD", "N-Triples")

    Turtle: URIRef
    RDF_XML: URIRef
    SPARQL_Results_JSON: URIRef
    SPARQL_Results_XML: URIRef
    SPARQL_Results_CSV: URIRef
    SPARQL_Results_TSV: URIRef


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


def relation_term(name: str) -> URIRef:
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


def _terms_by_name() -> dict[URIRef, str]:
    return {relation_term(r.name): r.name for r in all_relations()}


_NAMES: dict[URIRef, str] = _terms_by_name()


def relation_name(term: URIRef | str) -> str:
    """The grounding name ``family:symbol`` of a relation term (the inverse of :func:`relation_term`)."""
    try:
        return _NAMES[URIRef(term)]
    except KeyError:
        raise UnknownTerm(f"{term} is not the term of a relation of the grounding catalogue") from None


def calculus_term(family: str) -> URIRef:
    """The calculus (``skos:ConceptScheme``) of a relation family, e.g. ``akg:RCC8Calculus``."""
    if family not in (f.name for f in FAMILIES):
        known = ", ".join(f.name for f in FAMILIES)
        raise UnknownTerm(f"no calculus {family!r} in the ontology (known: {known})")
    return AKG[calculus_local_name(family)]


def fluent_group(family: str) -> URIRef:
    """The class of all fluents of a spatial or motion family, e.g. ``akg:RCC8Fluent``."""
    if family not in GROUNDED:
        raise UnknownTerm(f"family {family!r} has no fluent class (fluent families: {', '.join(GROUNDED)})")
    return AKG[fluent_group_local_name(family)]


def joint_term(joint: str) -> URIRef:
    """The class of a skeleton joint type named as the Kinect SDK names it (``HandRight``)."""
    if not any(joint in joints for joints in JOINT_MODELS.values()):
        raise UnknownTerm(f"no joint {joint!r} in the joint models ({', '.join(JOINT_MODELS)})")
    return AKG[joint_local_name(joint)]


#: Interaction labels of the ground truth (the generated scene, KIT, the paper's Table 3) → task classes;
#: ``handover`` names the pass abduced where no object was tracked (``queries/rules/handover.rq``).
TASKS: dict[str, URIRef] = {
    "reach_for": AKG.ReachingFor, "pick_up": AKG.PickingUp, "pick": AKG.PickingUp,
    "put_down": AKG.PuttingDown, "put": AKG.PuttingDown, "pass": AKG.Passing, "handover": AKG.Passing,
    "passing_over": AKG.PassingOver, "retreat": AKG.Retreating, "approach": AKG.Approaching,
    "lift": AKG.Lifting, "place": AKG.Placing, "hold": AKG.Holding, "pour": AKG.Pouring, "cut": AKG.Cutting,
    "hammer": AKG.Hammering, "saw": AKG.Sawing, "stir": AKG.Stirring, "screw": AKG.Screwing,
    "drink": AKG.Drinking, "wipe": AKG.Wiping, "idle": AKG.Idling,
}

#: Class labels of objects in the generated scene and the KIT data → object classes.
OBJECT_CLASSES: dict[str, URIRef] = {
    "cup": AKG.Cup, "bowl": AKG.Bowl, "bottle": AKG.Bottle, "knife": AKG.Knife,
    "cutting board": AKG.CuttingBoard, "whisk": AKG.Whisk, "hammer": AKG.Hammer,
    "screwdriver": AKG.Screwdriver, "saw": AKG.Saw, "sponge": AKG.Sponge, "banana": AKG.Banana,
    "cereals": AKG.Cereals, "wood": AKG.Wood, "hard drive": AKG.HardDrive, "laptop": AKG.Laptop,
    "table": AKG.Table,
}

#: Entity kinds of :class:`activitykg.grounding.recording.Kind` → classes.
KIND_CLASSES: dict[str, URIRef] = {
    "person": AKG.Person, "hand": AKG.Hand, "body_part": AKG.BodyPart, "object": AKG.Object,
}


def task_class(label: str) -> URIRef:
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


def inferred_graph(graph: str) -> URIRef:
    """The inferred graph of a recording graph: ``<graph>/inferred`` (dropped and recomputed on its own)."""
    return URIRef(f"{graph}/inferred")


def asserted_graph(graph: str) -> URIRef:
    """The graph of the constraints a user asserted about a graph: ``<graph>/asserted`` (kept when it is rebuilt)."""
    return URIRef(f"{graph}/asserted")


def closure_graph(graph: str) -> URIRef:
    """The graph of what ``activitykg constraints closure`` inferred from a graph's constraints: ``<graph>/closure``."""
    return URIRef(f"{graph}/closure")


class RecordingIRIs:
    """The IRIs of one recording's data: ``<base>recording/<id>`` and what lies below it.

    The graph holding the recording and the recording individual (``akg:Recording``) share one IRI;
    entities, fluents, actions and their parts follow the patterns of ``ontology/README.md``.
    Names from the source data are percent-encoded into single path segments.
    """

    def __init__(self, recording_id: str, base: str = DEFAULT_BASE) -> None:
        if not recording_id:
            raise ConfigError("recording id is empty (it names the recording's graph)")
        self.base = checked_base(base)
        self.recording = URIRef(f"{self.base}recording/{_segment(recording_id)}")

    @property
    def graph(self) -> URIRef:
        """The named graph of the recording (the same IRI as the recording individual)."""
        return self.recording

    @property
    def inferred(self) -> URIRef:
        """The named graph of what a reasoner inferred from the recording graph: ``…/inferred``."""
        return inferred_graph(self.recording)

    @property
    def asserted(self) -> URIRef:
        """The named graph of the constraints ``activitykg constraints assert`` added: ``…/asserted``."""
        return asserted_graph(self.recording)

    @property
    def closure(self) -> URIRef:
        """The named graph of the constraints ``activitykg constraints closure`` inferred: ``…/closure``."""
        return closure_graph(self.recording)

    def entity(self, entity_id: str) -> URIRef:
        """A tracked entity: ``…/entity/<id>``."""
        return URIRef(f"{self.recording}/entity/{_segment(entity_id)}")

    def contents(self, entity_id: str) -> URIRef:
        """What an entity contains (e.g. the liquid in a full cup): ``…/entity/<id>/contents``."""
        return URIRef(f"{self.entity(entity_id)}/contents")

    def history(self, entity_id: str) -> URIRef:
        """An entity's space-time history: ``…/entity/<id>/history``."""
        return URIRef(f"{self.entity(entity_id)}/history")

    def keyframe(self, entity_id: str, frame: int) -> URIRef:
        """An entity's keyframe at a source frame number: ``…/entity/<id>/history/<frame>``."""
        return URIRef(f"{self.history(entity_id)}/{int(frame)}")

    def fluent(self, number: int) -> URIRef:
        """The ``number``-th fluent (row of the fluent table): ``…/fluent/<n>``."""
        return URIRef(f"{self.recording}/fluent/{int(number)}")

    def action(self, name: str | int) -> URIRef:
        """An interaction: ``…/action/<name>`` (the rules name it ``<label>-<digest of its grounding>``)."""
        return URIRef(f"{self.recording}/action/{_segment(str(name))}")

    @staticmethod
    def interval(owner: URIRef) -> URIRef:
        """The time interval (or point) of a fluent or action: ``<owner>/interval``."""
        return URIRef(f"{owner}/interval")

    @staticmethod
    def task(action: URIRef) -> URIRef:
        """The task individual an action executes: ``<action>/task``."""
        return URIRef(f"{action}/task")

    @staticmethod
    def role(action: URIRef, role: str) -> URIRef:
        """A role in an action's task (``agent``, ``effector``, ``patient``, ``recipient``, ``destination``,
        ``passed-over``): ``<action>/role/<role>``."""
        return URIRef(f"{action}/role/{_segment(role)}")
