"""The relation families of the paper's QS ontology (Table 1, Fig. 3): the one catalogue of them.

Every relation a fluent can carry is written ``family:symbol`` (``rcc8:ec``, ``qdc:near``,
``motion:approaching``). This module is the one list of them, and of what each layer needs to know
about a family: its :attr:`Family.kind` (spatial, motion or temporal), the :attr:`Family.tag` its
ontology terms are named with (``RCC8_ec``, ``RCC8Calculus``, ``RCC8Fluent``), the
:attr:`Family.label` that names it in their labels, the :attr:`Family.section` of the grounding
configuration that holds its thresholds, the grounding :attr:`Family.steps` that compute it, and the
dimensions it applies to. The grounding layer computes exactly these relations; the ontology has a
term for each whose ``skos:notation`` is the symbol and whose calculus is the family (a test holds
the two together); the qualitative-reasoning tables use the same order. A new family is an entry
here, a relation module in ``grounding/relations/`` and a step in ``grounding/ground.py``; the
ontology's terms follow by ``python -m activitykg.ontology.generate``.

For a family whose ``base`` relations are jointly exhaustive and pairwise disjoint (JEPD: exactly
one holds for a pair in a frame), the integer code of a base relation is its index in ``base``, so
a ``(T, P) int8`` array of codes decodes as ``family.base[code]``; :data:`UNKNOWN` (-1) marks a
frame where an input was not observed. ``derived`` relations are unions of base relations
(RCC-8's *part of* = tpp ∨ ntpp ∨ eq). Families without base relations (motion, orientation of
oriented points, vertical order) list their relations in ``derived`` with no base: each is a
separate yes/no property of a pair (or of one entity, for ``arity == 1``) in a frame.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from enum import StrEnum
from types import MappingProxyType

#: Code of "unknown": some input of the pair was NaN (not observed) in that frame.
UNKNOWN = -1


class FamilyKind(StrEnum):
    """What a family relates: regions and positions, motion over time, or time itself."""

    #: Qualitative spatial relations of entities in one frame (topology, orientation, distance …).
    SPATIAL = "spatial"
    #: Relations of entities' motion over their space-time histories (QTC, the paper's dynamics).
    MOTION = "motion"
    #: Relations between time intervals or time points (Allen, point algebra): never grounded from
    #: geometry, they relate the fluents' own intervals.
    TEMPORAL = "temporal"


@dataclass(frozen=True)
class Relation:
    """One relation: ``family:symbol``, how many entities it relates, its converse and meaning."""

    family: str
    symbol: str
    arity: int
    definition: str
    converse: str | None = None
    members: tuple[str, ...] = ()

    @property
    def name(self) -> str:
        """``family:symbol``, the name used in fluent tables and queries."""
        return f"{self.family}:{self.symbol}"

    @property
    def symmetric(self) -> bool:
        """True when r(a, b) ⇔ r(b, a)."""
        return self.converse == self.symbol


@dataclass(frozen=True)
class Family:
    """A relation family (a calculus or a group of motion predicates), its relations, and what each
    layer needs to know of it."""

    name: str
    title: str
    base: tuple[Relation, ...] = ()
    derived: tuple[Relation, ...] = ()
    parameters: Mapping[str, str] = field(default_factory=dict)
    #: What the family relates.
    kind: FamilyKind = FamilyKind.SPATIAL
    #: The family in ontology term names: ``RCC8`` gives ``akg:RCC8_ec``, ``akg:RCC8Calculus``, ``akg:RCC8Fluent``.
    tag: str = ""
    #: How the ontology's labels name the family: ``"disconnected (RCC-8)"``.
    label: str = ""
    #: The section of the grounding configuration holding the family's thresholds (None: it has none).
    section: str | None = None
    #: The grounding steps the family's relations need (``grounding/ground.py`` runs them in its order):
    #: the motion family's *attached* and *merging* read the topology step's codes.
    steps: tuple[str, ...] = ()
    #: Dimensions of the recordings the family can be computed for (none for temporal families).
    dims: tuple[int, ...] = (2, 3)
    #: Dimensions in which grounding computes it when the configuration names no families.
    default_dims: tuple[int, ...] = (2, 3)

    @property
    def grounded(self) -> bool:
        """True when grounding computes the family from geometry (spatial and motion families)."""
        return self.kind is not FamilyKind.TEMPORAL

    @property
    def relations(self) -> tuple[Relation, ...]:
        """Base relations first (in code order), then derived ones."""
        return self.base + self.derived

    @property
    def symbols(self) -> tuple[str, ...]:
        """Symbols of the base relations, in code order."""
        return tuple(r.symbol for r in self.base)

    @property
    def jepd(self) -> bool:
        """True when the family has base relations, exactly one of which holds per pair and frame."""
        return bool(self.base)

    def code(self, symbol: str) -> int:
        """Integer code of a base relation."""
        try:
            return self.symbols.index(symbol)
        except ValueError:
            raise KeyError(f"{symbol!r} is not a base relation of {self.name} ({', '.join(self.symbols)})") from None

    @property
    def has_converses(self) -> bool:
        """True when every base relation has a converse in the family (LR's point-vs-facing has none)."""
        return all(r.converse is not None for r in self.base)

    def converse_codes(self) -> tuple[int, ...]:
        """``c[code]`` is the code of the converse base relation: r(a, b) = base[code] ⇔ r(b, a) = base[c[code]]."""
        if not self.has_converses:
            raise ValueError(f"{self.name} relations have no converses: compute both directions")
        return tuple(self.code(r.converse) for r in self.base if r.converse is not None)

    def relation(self, symbol: str) -> Relation:
        """The relation with this symbol (base or derived)."""
        for r in self.relations:
            if r.symbol == symbol:
                return r
        raise KeyError(f"no relation {self.name}:{symbol}")


def _base(family: str, arity: int, rows: Sequence[tuple[str, str | None, str]]) -> tuple[Relation, ...]:
    return tuple(Relation(family, s, arity, d, converse=c) for s, c, d in rows)


def _derived(family: str, arity: int, rows: list[tuple[str, str | None, tuple[str, ...], str]]) -> tuple[Relation, ...]:
    return tuple(Relation(family, s, arity, d, converse=c, members=m) for s, c, m, d in rows)


_RCC8_BASE = _base("rcc8", 2, [
    ("dc", "dc", "disconnected: the regions share no point"),
    ("ec", "ec", "externally connected: the regions touch at their boundaries only (within the touching tolerance)"),
    ("po", "po", "partially overlapping: the interiors overlap, neither region is part of the other"),
    ("eq", "eq", "equal: the regions coincide"),
    ("tpp", "tppi", "tangential proper part: the first region is inside the second and touches its boundary"),
    ("ntpp", "ntppi", "non-tangential proper part: the first region is inside the second's interior"),
    ("tppi", "tpp", "tangential proper part inverse: the second region is a tangential proper part of the first"),
    ("ntppi", "ntpp",
     "non-tangential proper part inverse: the second region is a non-tangential proper part of the first"),
])

_RCC8_DERIVED = _derived("rcc8", 2, [
    ("c", "c", ("ec", "po", "eq", "tpp", "ntpp", "tppi", "ntppi"), "contact (connected): the regions share a point"),
    ("dr", "dr", ("dc", "ec"), "discrete: the interiors of the regions do not overlap"),
    ("o", "o", ("po", "eq", "tpp", "ntpp", "tppi", "ntppi"), "overlap: the interiors of the regions overlap"),
    ("p", "pi", ("eq", "tpp", "ntpp"), "part of: every point of the first region is in the second"),
    ("pi", "p", ("eq", "tppi", "ntppi"), "has part: the second region is part of the first"),
    ("pp", "ppi", ("tpp", "ntpp"), "proper part: part of and not equal"),
    ("ppi", "pp", ("tppi", "ntppi"), "has proper part: the second region is a proper part of the first"),
])

_RCC5_BASE = _base("rcc5", 2, [
    ("dr", "dr", "discrete (RCC-5): the interiors do not overlap (RCC-8 dc or ec)"),
    ("po", "po", "partially overlapping (RCC-5)"),
    ("eq", "eq", "equal (RCC-5)"),
    ("pp", "ppi", "proper part (RCC-5): RCC-8 tpp or ntpp"),
    ("ppi", "pp", "proper part inverse (RCC-5): RCC-8 tppi or ntppi"),
])

#: Allen's 13 interval relations ordered by (start, end) comparison so that converse(i) == 12 - i.
_ALLEN_ROWS = [
    ("b", "bi", "before: the first interval ends before the second starts"),
    ("m", "mi", "meets: the first interval ends where the second starts"),
    ("o", "oi", "overlaps: the first starts first, the second starts inside the first and ends after it"),
    ("fi", "f", "finished by: both end together, the first starts first"),
    ("di", "d", "contains: the second lies strictly inside the first"),
    ("s", "si", "starts: both start together, the first ends first"),
    ("eq", "eq", "equals: same start and same end"),
    ("si", "s", "started by: both start together, the second ends first"),
    ("d", "di", "during: the first lies strictly inside the second"),
    ("f", "fi", "finishes: both end together, the first starts later"),
    ("oi", "o", "overlapped by: the second overlaps the first"),
    ("mi", "m", "met by: the second ends where the first starts"),
    ("bi", "b", "after: the first interval starts after the second ends"),
]

ALLEN_SYMBOLS: tuple[str, ...] = tuple(s for s, _, _ in _ALLEN_ROWS)


def _block_axis(axis: str) -> Family:
    """The block algebra on one axis: Allen's relation of the boxes' projections (computed in 2D on request)."""
    return Family(f"block-{axis}", f"Block algebra: Allen relation of the projections on the {axis} axis",
                  _base(f"block-{axis}", 2, _ALLEN_ROWS), tag=f"Block{axis.upper()}",
                  label=f"block algebra, {axis} axis", section="topology", steps=("block_algebra",),
                  dims=(3,) if axis == "z" else (2, 3), default_dims=(3,))


def _rectangle_algebra() -> Family:
    """RA: the 169 products of Allen relations on the x and the y axis of 2D boxes, symbol ``X-Y``."""
    rows = []
    for x, cx, dx in _ALLEN_ROWS:
        for y, cy, dy in _ALLEN_ROWS:
            rows.append((f"{x}-{y}", f"{cx}-{cy}", f"x axis: {dx.split(':')[0]}; y axis: {dy.split(':')[0]}"))
    return Family("ra", "Rectangle algebra (2D boxes: Allen x Allen)", _base("ra", 2, rows), tag="RA",
                  label="rectangle algebra", section="topology", steps=("block_algebra",), dims=(2,),
                  default_dims=(2,))


FAMILIES: tuple[Family, ...] = (
    Family("rcc8", "Region Connection Calculus RCC-8", _RCC8_BASE, _RCC8_DERIVED,
           {"touch_tolerance": "gap in metres (or pixels) below which boundaries count as touching"},
           tag="RCC8", label="RCC-8", section="topology", steps=("topology",)),
    Family("rcc5", "Region Connection Calculus RCC-5", _RCC5_BASE, tag="RCC5", label="RCC-5", section="topology",
           steps=("topology",)),
    Family("allen", "Allen's interval algebra (time intervals)", _base("allen", 2, _ALLEN_ROWS),
           kind=FamilyKind.TEMPORAL, tag="Allen", label="Allen", dims=(), default_dims=()),
    _block_axis("x"),
    _block_axis("y"),
    _block_axis("z"),
    _rectangle_algebra(),
    Family("point", "Point algebra", _base("point", 2, [
        ("<", ">", "before: the first point precedes the second"),
        ("=", "=", "equals: the points coincide"),
        (">", "<", "after: the first point follows the second"),
    ]), kind=FamilyKind.TEMPORAL, tag="Point", label="point algebra", dims=(), default_dims=()),
    # A point relative to b's facing says nothing of b relative to a's facing: LR has no converses.
    Family("lr", "LR calculus: a point relative to an oriented line or a person's facing", _base("lr", 2, [
        ("left", None, "the point lies left of the oriented reference line (or the person's facing)"),
        ("right", None, "the point lies right of the oriented reference line (or the person's facing)"),
        ("front", None, "the point is collinear with the reference, ahead of its end (in front of the person)"),
        ("back", None, "the point is collinear with the reference, behind its start (behind the person)"),
        ("on", None, "the point is collinear with the reference and lies on it"),
    ]), _derived("lr", 2, [
        ("collinear", None, ("front", "back", "on"), "the point lies on the line through the reference"),
    ]), {"angle_tolerance": "degrees within which a point counts as collinear"}, tag="LR", label="LR",
        section="orientation", steps=("orientation",)),
    Family("opra", "Oriented point relations (OPRA-style)", derived=_derived("opra", 2, [
        ("facing-towards", None, (), "the first oriented point faces towards the second's position"),
        ("facing-away", None, (), "the first oriented point faces away from the second's position"),
        ("same-direction", "same-direction", (), "both oriented points face the same direction"),
        ("opposite-direction", "opposite-direction", (), "the oriented points face opposite directions"),
    ]), parameters={"granularity": "OPRA granularity m: 4m sectors around each oriented point"}, tag="OPRA",
        label="OPRA", section="orientation", steps=("orientation",)),
    Family("qdc", "Qualitative distance (QDC)", _base("qdc", 2, [
        ("adjacent", "adjacent", "the entities are adjacent: closer than the adjacency threshold"),
        ("near", "near", "the entities are near each other: between the adjacency and the far threshold"),
        ("far", "far", "the entities are far from each other: beyond the far threshold"),
    ]), parameters={"adjacent": "metres", "far": "metres"}, tag="QDC", label="QDC", section="distance",
        steps=("distance_and_size",)),
    Family("size", "Qualitative size", _base("size", 2, [
        ("smaller", "larger", "the first entity is smaller than the second (beyond the size tolerance)"),
        ("equi-sized", "equi-sized", "the entities are of equal size within the size tolerance"),
        ("larger", "smaller", "the first entity is larger than the second (beyond the size tolerance)"),
    ]), parameters={"tolerance": "relative size difference counted as equal"}, tag="Size", label="qualitative size",
        section="size", steps=("distance_and_size",)),
    Family("qtcb", "Qualitative trajectory calculus QTC_B (3D)", _base("qtcb", 2, [
        (f"{a}{b}", f"{b}{a}", f"first entity {da}, second entity {db}")
        for a, da in (("-", "moves towards the other"), ("0", "keeps its distance"), ("+", "moves away"))
        for b, db in (("-", "moves towards the other"), ("0", "keeps its distance"), ("+", "moves away"))
    ]), kind=FamilyKind.MOTION, tag="QTCB", label="QTC_B", section="motion", steps=("relative_motion",)),
    Family("vertical", "Vertical order (from the block algebra on the up axis)", derived=_derived("vertical", 2, [
        ("above", "below", (), "the first entity is entirely higher than the second"),
        ("below", "above", (), "the first entity is entirely lower than the second"),
        ("over", "under", (), "the first entity is above the second and their footprints overlap"),
        ("under", "over", (), "the first entity is below the second and their footprints overlap"),
        ("in-or-over", None, (), ("the first entity is in or over the second: their footprints meet and the first's "
                                  "middle is higher than the second's (a whisk in a bowl, a bottle tipped over it)")),
    ]), tag="Vertical", label="vertical order", section="topology", steps=("vertical",)),
    Family("motion", "Dynamics: motion of one entity, and of a pair, over their space-time histories",
           derived=_derived("motion", 1, [
        ("moving", None, (), "the entity moves (speed above the motion threshold)"),
        ("stationary", None, (), "the entity does not move (speed below the motion threshold)"),
        ("growing", None, (), "the entity's extent grows"),
        ("shrinking", None, (), "the entity's extent shrinks"),
        ("growing-vertically", None, (), "the entity's vertical extent grows"),
        ("shrinking-vertically", None, (), "the entity's vertical extent shrinks"),
        ("growing-horizontally", None, (), "the entity's horizontal extent grows"),
        ("shrinking-horizontally", None, (), "the entity's horizontal extent shrinks"),
        ("rotating-left", None, (), "the entity turns to its left (yaw, about the up axis)"),
        ("rotating-right", None, (), "the entity turns to its right (yaw, about the up axis)"),
        ("rotating-up", None, (), "the entity pitches up"),
        ("rotating-down", None, (), "the entity pitches down"),
        ("rotating-clockwise", None, (), "the entity rolls clockwise about its viewing axis"),
        ("rotating-counter-clockwise", None, (), "the entity rolls counter-clockwise about its viewing axis"),
        ("tilted", None, (), "the entity leans: its upright axis is further from the world's up than the tilt angle"),
        ("moving-up", None, (), "the entity moves upwards"),
        ("moving-down", None, (), "the entity moves downwards"),
        ("curved", None, (), "the entity moves along a curved path"),
        ("cyclic", None, (), "the entity moves back and forth or round and round (periodic path)"),
    ]) + _derived("motion", 2, [
        ("approaching", None, (), "the first entity moves towards the second (QTC_B: -)"),
        ("receding", None, (), "the first entity moves away from the second (QTC_B: +)"),
        ("stable", "stable", (), "the distance between the entities stays the same"),
        ("parallel", "parallel", (), "both entities move in the same direction"),
        ("moving-together", "moving-together", (), "both entities move with the same velocity"),
        ("attached", "attached", (), "the entities move together while in contact"),
        ("coupled", "coupled", (), ("the entities move as one (one carries the other): adjacent, at a steady "
                                    "distance, travelling together")),
        ("passing-in-front", None, (), "the first entity passes in front of the second, seen from the observer"),
        ("passing-behind", None, (), "the first entity passes behind the second, seen from the observer"),
        ("merging", "merging", (), "the entities come into contact (their regions merge)"),
        ("splitting", "splitting", (), "the entities lose contact (their region splits)"),
        ("moving-into", None, (), "the first entity moves into the second (becomes its part)"),
        ("moving-out-of", None, (), "the first entity moves out of the second (ceases to be its part)"),
    ]), kind=FamilyKind.MOTION, tag="Motion", label="motion", section="motion",
        steps=("entity_motion", "topology", "relative_motion", "transitions")),
)

_BY_NAME: Mapping[str, Family] = MappingProxyType({f.name: f for f in FAMILIES})


def family(name: str) -> Family:
    """The family with this name; :class:`KeyError` lists the known families otherwise."""
    try:
        return _BY_NAME[name]
    except KeyError:
        raise KeyError(f"unknown relation family {name!r} (known: {', '.join(_BY_NAME)})") from None


def relation(name: str) -> Relation:
    """The relation named ``family:symbol``, e.g. ``relation("rcc8:ec")``."""
    prefix, sep, symbol = name.partition(":")
    if not sep:
        raise KeyError(f"relation name {name!r} is not of the form family:symbol")
    return family(prefix).relation(symbol)


def names(*kinds: FamilyKind) -> tuple[str, ...]:
    """The names of the families of these kinds (all families without kinds), in catalogue order."""
    return tuple(f.name for f in FAMILIES if not kinds or f.kind in kinds)


#: The families grounding computes from geometry, in catalogue order.
GROUNDED: tuple[str, ...] = names(FamilyKind.SPATIAL, FamilyKind.MOTION)
#: The families of relations between time intervals or points: never computed from geometry.
TEMPORAL: tuple[str, ...] = names(FamilyKind.TEMPORAL)


def all_relations() -> Iterator[Relation]:
    """Every relation of every family, families in catalogue order."""
    for fam in FAMILIES:
        yield from fam.relations
