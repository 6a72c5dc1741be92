"""Grounding: a recording and a configuration in, the fluent table of every relation out.

:func:`ground` runs the whole of the paper's Section 3 over a recording:

1. spatial abstraction (:func:`activitykg.grounding.abstraction.abstract`): entities, body parts from
   skeletons, their regions, positions and orientations as space-time histories;
2. the paper's functions (:mod:`activitykg.grounding.functions`): smoothed positions and velocities, sizes,
   rotations, once per entity;
3. one-place motion relations per entity, then every two-place relation family for the selected
   pairs (:mod:`activitykg.grounding.pairs`), in chunks of pairs so that memory stays bounded for long
   recordings;
4. per-frame codes into fluent intervals (:class:`activitykg.grounding.fluents.FluentBuilder`).

Thresholds are metres in the configuration and scaled to the recording's units. ``progress`` is
called as ``progress(done, total)`` after each step, for a progress bar.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from activitykg.errors import ConfigError
from activitykg.families import FAMILIES, GROUNDED, UNKNOWN, family
from activitykg.grounding.abstraction import abstract, length_scale
from activitykg.grounding.calibration import Calibration, calibrate
from activitykg.grounding.config import GroundingConfig
from activitykg.grounding.fluents import FluentBuilder, FluentTable, debounce
from activitykg.grounding.functions import rotation
from activitykg.grounding.geometry import (
    box_extents,
    box_gap,
    box_polygons,
    box_sizes,
    horizontal_axes,
    hull_polygons,
    norm,
    plane_coordinates,
)
from activitykg.grounding.histories import Histories, PairGather
from activitykg.grounding.pairs import select_pairs
from activitykg.grounding.recording import Kind, Recording
from activitykg.grounding.relations import coupling, motion, orientation, pair_motion, qtc, transitions, vertical
from activitykg.grounding.relations.block import block
from activitykg.grounding.relations.block import combine as combine_axes
from activitykg.grounding.relations.codes import converse, holds, rcc5_from_rcc8
from activitykg.grounding.relations.qdc import qdc
from activitykg.grounding.relations.rcc import rcc8_boxes, stabilise
from activitykg.grounding.relations.size import size_relation
from activitykg.grounding.signals import local_fit, settle, split_at_pauses

Progress = Callable[[int, int], None]

#: Pair-frames per chunk: bounds the memory of the pair computations (about 0.8 kB each at the peak:
#: some 100 MB, docs/benchmarks/grounding.md).
CHUNK_PAIR_FRAMES = 1 << 17


def families_for(config: GroundingConfig, dims: int) -> tuple[str, ...]:
    """The families to compute for a recording of ``dims`` dimensions: the configured ones, or the default set.

    Which dimensions a family applies to is the catalogue's (:attr:`~activitykg.families.Family.dims`,
    :attr:`~activitykg.families.Family.default_dims`): by default 2D recordings get the rectangle
    algebra (``ra``) and 3D ones the block algebra per axis; ``ra`` on 3D boxes and ``block-z`` on
    2D ones are configuration errors.
    """
    possible = [f.name for f in FAMILIES if dims in f.dims]
    bad = sorted(set(config.families) - set(possible))
    if bad:
        alternatives = ", ".join(f.name for f in FAMILIES if dims in f.dims and f.steps == family(bad[0]).steps)
        raise ConfigError(f"families: {', '.join(bad)} cannot be computed for a {dims}D recording (use {alternatives})")
    if config.families:
        return tuple(f for f in GROUNDED if f in config.families)
    if config.relations:
        named = {r.split(":")[0] for r in config.relations}
        return tuple(f for f in possible if f in named)
    return tuple(f.name for f in FAMILIES if dims in f.default_dims)


def _wanted(config: GroundingConfig, families: tuple[str, ...]) -> Callable[[str], bool]:
    chosen = set(config.relations)

    def wanted(name: str) -> bool:
        fam = name.split(":", maxsplit=1)[0]
        return fam in families and (not chosen or name in chosen or f"{fam}:*" in chosen)

    return wanted


@dataclass(frozen=True)
class _Thresholds:
    """The configuration's thresholds in the recording's units (lengths scaled, angles in radians)."""

    touch: float
    release: float
    adjacent: float
    far: float
    distance_margin: float
    speed: float
    speed_margin: float
    approach: float
    approach_margin: float
    together: float
    carry: float
    smooth_boxes: bool

    @staticmethod
    def of(config: GroundingConfig, scale: float, calibration: Calibration) -> _Thresholds:
        m, d = config.motion, config.distance
        return _Thresholds(calibration.touch, calibration.release, d.adjacent * scale,
                           d.far * scale, d.hysteresis * scale, calibration.speed, m.speed_hysteresis * scale,
                           calibration.approach or m.approach_speed * scale, m.approach_hysteresis * scale,
                           m.together_speed * scale,
                           m.carry_distance * scale, calibration.smooth_boxes)


@dataclass(frozen=True, eq=False)
class _Kinematics:
    """Per-entity functions computed once: smoothed positions, velocities, speeds, moving codes."""

    position: np.ndarray  # (T, N, D)
    velocity: np.ndarray  # (T, N, D)
    moving: np.ndarray    # (T, N) int8, debounced


def ground(recording: Recording, config: GroundingConfig | None = None, *, progress: Progress | None = None
           ) -> FluentTable:
    """The fluent table of a recording: every configured relation's intervals."""
    config = config or GroundingConfig()
    return ground_histories(abstract(recording, config), config, progress=progress,
                            source=recording.source.path)


def ground_histories(h: Histories, config: GroundingConfig, *, progress: Progress | None = None,
                     source: str | None = None, calibration: Calibration | None = None) -> FluentTable:
    """The fluent table of space-time histories (see :func:`ground`); contact tolerances from ``calibration``
    (:func:`activitykg.grounding.calibration.calibrate` of the histories when None)."""
    families = families_for(config, h.space.dims)
    wanted = _wanted(config, families)
    scale = length_scale(h.space, config, source)
    limits = _Thresholds.of(config, scale, calibration or calibrate(h, config, scale))
    pairs = select_pairs(h, config.pairs, config.within_person)
    per_chunk = max(1, CHUNK_PAIR_FRAMES // max(h.n_frames, 1))
    chunks = [pairs[i:i + per_chunk] for i in range(0, len(pairs), per_chunk)]
    total = len(chunks) + 1
    builder = FluentBuilder(h.ids, h.times, h.frames, config.fluents.min_duration, wanted=wanted,
                            both_directions=config.fluents.both_directions, derived=config.fluents.derived)
    kin = _kinematics(h, config, limits)
    if any(ENTITY_STEP in family(name).steps for name in families):
        _entity_relations(h, config, limits, kin, builder, wanted)
    if progress:
        progress(1, total)
    observer = _observer(h, config)
    boxes = _smoothed_boxes(h, config) if limits.smooth_boxes else h.boxes
    gather = PairGather({"boxes": boxes, "points": h.points, "forward": h.forward, "segments": h.segments,
                         "position": kin.position, "velocity": kin.velocity})
    for done, chunk in enumerate(chunks, start=2):
        _pair_relations(_Chunk(h, config, limits, kin, gather, builder, wanted, families, observer,
                               chunk[:, 0], chunk[:, 1]))
        if progress:
            progress(done, total)
    return builder.table()


def _some(h: Histories, entities: slice) -> Histories:
    """The histories of a block of entities: every ``(T, N, ...)`` track and per-entity tuple cut (views)."""
    changes: dict[str, object] = {}
    for name in (f.name for f in dataclasses.fields(h)):
        value = getattr(h, name)
        if isinstance(value, tuple) and len(value) == h.n_entities:
            changes[name] = value[entities]
        elif isinstance(value, np.ndarray) and value.ndim >= 2 and value.shape[1] == h.n_entities:
            changes[name] = value[:, entities]
    return dataclasses.replace(h, **changes)  # type: ignore[arg-type]


def _kinematics(h: Histories, config: GroundingConfig, limits: _Thresholds) -> _Kinematics:
    position, velocity = local_fit(h.times, h.points, config.motion.smoothing)
    speed = norm(velocity)
    moving = debounce(motion.moving(speed, limits.speed, limits.speed_margin), h.times, config.fluents.min_duration)
    return _Kinematics(position, velocity, moving)


def _settled(codes: np.ndarray, code: int, rest: int, rate: np.ndarray, times: np.ndarray,
             config: GroundingConfig) -> np.ndarray:
    """Debounced codes whose runs of ``code`` (movements found by a threshold on ``rate``) begin and end where the
    movement does (:func:`activitykg.grounding.signals.settle`), debounced again.

    The rise and fall are fitted over ``fluents.min_duration`` (the shortest stretch fluents resolve), and a
    boundary moves by at most half of ``motion.smoothing``: the smoothing fit that gives the rates lets a
    movement show that much before it starts and after it ends.
    """
    short = config.fluents.min_duration
    settled = settle(codes, code, rest, rate, times, short, config.motion.smoothing / 2, short, shrink=True)
    return debounce(settled, times, short)


def _smoothed_boxes(h: Histories, config: GroundingConfig) -> np.ndarray:
    """``(T, N, 2, D)`` the boxes smoothed by the local line fits that smooth positions (a face fitted below the
    opposite one meets it halfway)."""
    boxes = local_fit(h.times, h.boxes, config.motion.smoothing)[0]
    low, high = boxes[..., 0, :], boxes[..., 1, :]
    middle = 0.5 * (low + high)
    crossed = low > high
    return np.stack([np.where(crossed, middle, low), np.where(crossed, middle, high)], axis=-2)


def _entity_relations(h: Histories, config: GroundingConfig, limits: _Thresholds, kin: _Kinematics,
                      builder: FluentBuilder, wanted: Callable[[str], bool]) -> None:
    """The one-place motion relations of every entity, a block of entities at a time (bounded memory)."""
    if not any(wanted(name) for name in _ONE_PLACE):
        return
    for entities in h.entity_blocks(h.space.dims):
        some = _Kinematics(kin.position[:, entities], kin.velocity[:, entities], kin.moving[:, entities])
        _block_relations(_some(h, entities), config, limits, some, builder, wanted,
                         np.arange(entities.start, entities.stop))


def _block_relations(h: Histories, config: GroundingConfig, limits: _Thresholds, kin: _Kinematics,
                     builder: FluentBuilder, wanted: Callable[[str], bool], everyone: np.ndarray) -> None:
    """The one-place motion relations of the entities of ``h``, which are ``everyone`` of the recording's."""
    m = config.motion
    add = lambda symbol, codes, **kw: builder.relation(f"motion:{symbol}", codes, everyone, **kw)  # noqa: E731
    add("moving", kin.moving, debounced=True)
    add("stationary", np.where(kin.moving == UNKNOWN, kin.moving, 1 - kin.moving).astype(np.int8), debounced=True)
    up_speed = motion.vertical_speed(kin.velocity, h.space)
    for symbol, rate in (("moving-up", up_speed), ("moving-down", -up_speed)):
        codes = debounce(motion.above_threshold(rate, limits.speed, limits.speed_margin), h.times,
                         config.fluents.min_duration)
        # A rise (a fall) ends where the movement pauses before going on (a lift, then the carrying).
        add(symbol, split_at_pauses(codes, rate, motion.PAUSE_RATIO), debounced=True)
    extents = box_extents(h.boxes)
    for suffix, measure in (("", box_sizes(h.boxes)), ("-vertically", extents[..., h.space.up_axis]),
                            ("-horizontally", np.prod(extents[..., list(horizontal_axes(h.space))], axis=-1))):
        if wanted(f"motion:growing{suffix}") or wanted(f"motion:shrinking{suffix}"):
            codes = debounce(motion.growth(h.times, measure, m.smoothing, m.growth_rate, m.growth_hysteresis),
                             h.times, config.fluents.min_duration)
            for symbol, value in ((f"growing{suffix}", 2), (f"shrinking{suffix}", 0)):
                add(symbol, np.where(codes == UNKNOWN, codes, codes == value).astype(np.int8), debounced=True)
    if wanted("motion:curved"):
        add("curved", motion.curved(h.times, kin.velocity, kin.moving, m.smoothing, np.radians(m.turning_rate)))
    if wanted("motion:cyclic"):
        add("cyclic", motion.cyclic(h.times, kin.position, kin.moving, m.cyclic_window, m.cyclic_ratio,
                                    limits.speed * m.cyclic_window))
    if wanted("motion:tilted"):
        add("tilted", debounce(motion.tilted(h.upright, h.space, np.radians(m.tilt_angle),
                                             np.radians(m.tilt_hysteresis)), h.times, config.fluents.min_duration),
            debounced=True)
    if any(wanted(f"motion:rotating-{s}") for s in ("left", "right", "up", "down", "clockwise", "counter-clockwise")):
        spin = rotation(h, m.smoothing)
        for symbol, codes in motion.rotations(h.times, h.forward, h.side, spin, h.space, m.smoothing,
                                              np.radians(m.rotation_rate), np.radians(m.rotation_hysteresis)).items():
            add(symbol, codes)


def _observer(h: Histories, config: GroundingConfig) -> np.ndarray | None:
    """``(T, D)`` where passing in front / behind is seen from, or None (2D images have no depth)."""
    choice = config.orientation.observer
    if h.space.dims == 2:
        return None
    if choice == "camera" or (choice == "auto" and h.space.frame in ("camera", "image")):
        return np.zeros((h.n_frames, h.space.dims))
    if choice == "auto":
        people = [i for i, k in enumerate(h.kinds) if k is Kind.PERSON and not np.isnan(h.points[:, i]).all()]
        return h.points[:, people[0]] if people else None
    try:
        return h.points[:, h.index(choice)]
    except KeyError as missing:
        raise ConfigError(f"orientation.observer: {missing.args[0]}") from None


@dataclass(eq=False)
class _Chunk:
    """One chunk of pairs ``i[p] – j[p]`` and what its relation families share, computed once."""

    h: Histories
    config: GroundingConfig
    limits: _Thresholds
    kin: _Kinematics
    gather: PairGather
    builder: FluentBuilder
    wanted: Callable[[str], bool]
    families: tuple[str, ...]
    observer: np.ndarray | None
    i: np.ndarray
    j: np.ndarray
    rcc8: np.ndarray | None = None  # (T, P) debounced RCC-8 codes, once topology has run

    def wants(self, *names: str) -> bool:
        return any(self.wanted(n) for n in names)

    def steady(self, codes: np.ndarray) -> np.ndarray:
        return debounce(codes, self.h.times, self.config.fluents.min_duration)

    def boxes(self) -> tuple[np.ndarray, np.ndarray]:
        return self.gather("boxes", self.i), self.gather("boxes", self.j)

    def motion(self) -> tuple[np.ndarray, ...]:
        """Positions and velocities of both sides: ``(pa, va, pb, vb)``."""
        g, i, j = self.gather, self.i, self.j
        return g("position", i), g("velocity", i), g("position", j), g("velocity", j)


def _topology(c: _Chunk, a: np.ndarray, b: np.ndarray, gap: np.ndarray) -> None:
    """RCC-8 (and RCC-5 by coarsening) of the boxes, contact debounced first."""
    if not c.wants(*_names("rcc8"), *_names("rcc5"), "motion:attached", "motion:merging", "motion:splitting",
                   "motion:moving-into", "motion:moving-out-of"):
        return
    limits = c.limits
    c.rcc8 = stabilise(rcc8_boxes(a, b, limits.touch, limits.release, gap=gap), c.h.times,
                       c.config.fluents.min_duration)
    c.builder.family(family("rcc8"), c.rcc8, c.i, c.j, debounced=True)
    if "rcc5" in c.families:
        c.builder.family(family("rcc5"), rcc5_from_rcc8(c.rcc8), c.i, c.j, debounced=True)


def _block_algebra(c: _Chunk, a: np.ndarray, b: np.ndarray, gap: np.ndarray) -> None:
    """Allen per axis (block algebra) and, in 2D, their product (rectangle algebra)."""
    axes = [name for name in ("block-x", "block-y", "block-z")[:c.h.space.dims] if name in c.families]
    if not axes and "ra" not in c.families:
        return
    # Each axis debounced on its own: a product of flickering axes would flicker more.
    allen_axes = [c.steady(codes) for codes in np.moveaxis(block(a, b, c.limits.touch), -1, 0)]
    for name in axes:
        c.builder.family(family(name), allen_axes["xyz".index(name[-1])], c.i, c.j, debounced=True)
    if "ra" in c.families:
        c.builder.family(family("ra"), combine_axes(allen_axes[0], allen_axes[1]), c.i, c.j, debounced=True)


def _distance_and_size(c: _Chunk, a: np.ndarray, b: np.ndarray, gap: np.ndarray) -> None:
    """QDC from the gap between the regions; qualitative size from their volumes (areas)."""
    limits, size = c.limits, c.config.size
    if "qdc" in c.families:
        c.builder.family(family("qdc"), qdc(gap, limits.adjacent, limits.far, limits.distance_margin), c.i, c.j)
    if "size" in c.families:
        c.builder.family(family("size"), size_relation(box_sizes(a), box_sizes(b), size.tolerance, size.hysteresis),
                         c.i, c.j)


def _orientation(c: _Chunk, a: np.ndarray, b: np.ndarray, gap: np.ndarray) -> None:
    """LR of each side's position relative to the other's oriented line or facing; OPRA of facings."""
    if "lr" in c.families:
        for subject, reference in ((c.i, c.j), (c.j, c.i)):
            c.builder.family(family("lr"), _lr(c, subject, reference), subject, reference, converse=False)
    if "opra" in c.families:
        _opra(c)


def _vertical(c: _Chunk, a: np.ndarray, b: np.ndarray, gap: np.ndarray) -> None:
    """Above / below and over / under along the recording's up axis, both ways."""
    if "vertical" not in c.families:
        return
    limits, space = c.limits, c.h.space
    for upper, lower, ua, la in ((c.i, c.j, a, b), (c.j, c.i, b, a)):
        above = c.steady(vertical.above(ua, la, space, limits.touch, limits.release))
        c.builder.relation("vertical:above", above, upper, lower, converse="vertical:below", debounced=True)
        over = vertical.over(above, ua, la, space, limits.touch)
        if space.dims == 3:
            _outline_footprints(c, over, upper, lower)
        c.builder.relation("vertical:over", over, upper, lower, converse="vertical:under")
        if c.wanted("vertical:in-or-over"):
            c.builder.relation("vertical:in-or-over", c.steady(vertical.in_or_over(ua, la, space, limits.touch)),
                               upper, lower, debounced=True)


def _outline_footprints(c: _Chunk, over: np.ndarray, upper: np.ndarray, lower: np.ndarray) -> None:
    """Narrow ``over`` ``(T, P)`` in place where an entity has an outline: its box's footprint contains
    the true one, so only the pair-frames the boxes call *over* are decided again, on the footprints
    of the outlines (shapely; boxes' footprints for the side without one)."""
    outlined = c.h.has_outline(upper) | c.h.has_outline(lower)
    frames, pairs = np.nonzero((over == 1) & outlined[None, :])
    if len(frames) == 0:
        return
    over[frames, pairs] = vertical.grown_footprints_overlap(*_footprints(c.h, upper[pairs], frames),
                                                             *_footprints(c.h, lower[pairs], frames), c.limits.touch)


def _footprints(h: Histories, entities: np.ndarray, frames: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The footprints of entities ``(K,)`` at frame positions ``(K,)`` as shapely cores ``(K,)`` and the
    radii ``(K,)`` they grow by: the ground-plane hull of the outline, or the box's rectangle (radius 0)."""
    axes = list(horizontal_axes(h.space))
    cores, radii = np.empty(len(entities), dtype=object), np.zeros(len(entities))
    for entity in np.unique(entities).tolist():  # per entity, not per frame: each call is vectorised
        rows = np.flatnonzero(entities == entity)
        outline = h.outlines[entity] if h.outlines else None
        if outline is None:
            cores[rows] = box_polygons(h.boxes[frames[rows], entity][..., axes])
        else:
            cores[rows], radii[rows] = hull_polygons(outline[frames[rows]][..., axes]), h.outline_radii[entity]
    return cores, radii


def _relative_motion(c: _Chunk, a: np.ndarray, b: np.ndarray, gap: np.ndarray) -> None:
    """QTC_B and the motion relations of pairs: approaching, stable, parallel, together, attached, passing."""
    i, j, limits, md = c.i, c.j, c.limits, c.config.motion
    if not ("qtcb" in c.families or c.wants(*(n for n in _names("motion") if n not in _ONE_PLACE))):
        return
    pa, va, pb, vb = c.motion()
    a_closing, b_closing = qtc.closing_speeds(pa, va, pb, vb)
    if "qtcb" in c.families or c.wants("motion:approaching", "motion:receding"):
        first, second = (c.steady(x) for x in qtc.components(a_closing, b_closing, limits.approach,
                                                               limits.approach_margin))
        # Nearing and receding begin and end where the movement towards or away from the other does.
        first, second = (_settled(_settled(x, 0, 1, closing, c.h.times, c.config), 2, 1, -closing, c.h.times,
                                  c.config) for x, closing in ((first, a_closing), (second, b_closing)))
        c.builder.family(family("qtcb"), qtc.combine(first, second), i, j, debounced=True)
        for symbol, value in (("approaching", 0), ("receding", 2)):
            for subject, other, component in ((i, j, first), (j, i, second)):
                flags = np.where(component == UNKNOWN, component, component == value).astype(np.int8)
                c.builder.relation(f"motion:{symbol}", flags, subject, other, debounced=True)
    ma, mb = c.kin.moving[:, i], c.kin.moving[:, j]
    if c.wants("motion:stable", "motion:coupled"):
        steady = qtc.stable(a_closing, b_closing, limits.approach, limits.approach_margin)
        c.builder.relation("motion:stable", steady, i, j, converse="motion:stable")
        if c.wanted("motion:coupled"):
            carried = coupling.coupled(c.steady(steady), gap <= limits.adjacent, ma, mb, pa, pb, limits.carry)
            c.builder.relation("motion:coupled", carried, i, j, converse="motion:coupled", debounced=True)
    if c.wanted("motion:parallel"):
        c.builder.relation("motion:parallel", pair_motion.parallel(va, vb, ma, mb, np.radians(md.parallel_angle)),
                           i, j, converse="motion:parallel")
    if c.wants("motion:moving-together", "motion:attached"):
        together = c.steady(pair_motion.moving_together(va, vb, ma, mb, limits.together))
        c.builder.relation("motion:moving-together", together, i, j, converse="motion:moving-together",
                           debounced=True)
        if c.rcc8 is not None:
            c.builder.relation("motion:attached", pair_motion.attached(together, holds(c.rcc8, "rcc8", "c")), i, j,
                               converse="motion:attached")
    if c.observer is not None and c.wants("motion:passing-in-front", "motion:passing-behind"):
        ra, rb = pair_motion.lateral_radius(a, c.h.space), pair_motion.lateral_radius(b, c.h.space)
        for s, o, ps, po, vs, vo, rs, ro in ((i, j, pa, pb, va, vb, ra, rb), (j, i, pb, pa, vb, va, rb, ra)):
            front, behind = pair_motion.passing(c.observer, ps, vs, rs, po, vo, ro, limits.speed)
            c.builder.relation("motion:passing-in-front", front, s, o)
            c.builder.relation("motion:passing-behind", behind, s, o)


def _transitions(c: _Chunk, a: np.ndarray, b: np.ndarray, gap: np.ndarray) -> None:
    """Merging / splitting and moving into / out of, read off the debounced RCC-8 codes."""
    if c.rcc8 is None:
        return
    i, j = c.i, c.j
    if c.wants("motion:merging", "motion:splitting"):
        merging, splitting = transitions.merging_splitting(c.rcc8, c.h.times, c.config.motion.event_window)
        c.builder.relation("motion:merging", merging, i, j, converse="motion:merging", debounced=True)
        c.builder.relation("motion:splitting", splitting, i, j, converse="motion:splitting", debounced=True)
    if c.wants("motion:moving-into", "motion:moving-out-of"):
        for s, o, codes in ((i, j, c.rcc8), (j, i, converse(c.rcc8, "rcc8"))):
            into, out_of = transitions.moving_into_out_of(codes)
            c.builder.relation("motion:moving-into", into, s, o, debounced=True)
            c.builder.relation("motion:moving-out-of", out_of, s, o, debounced=True)


PairStep = Callable[[_Chunk, np.ndarray, np.ndarray, np.ndarray], None]

#: The steps over pairs, by the names the catalogue gives them (:attr:`activitykg.families.Family.steps`),
#: in the order they run (topology first: attached and the transitions read its codes).
PAIR_STEPS: dict[str, PairStep] = {
    "topology": _topology, "block_algebra": _block_algebra, "distance_and_size": _distance_and_size,
    "orientation": _orientation, "vertical": _vertical, "relative_motion": _relative_motion,
    "transitions": _transitions,
}
#: The step over single entities (one-place motion relations), computed before the pairs.
ENTITY_STEP = "entity_motion"

_ONE_PLACE = frozenset(r.name for r in family("motion").derived if r.arity == 1)


def _pair_relations(c: _Chunk) -> None:
    """Every two-place relation family for one chunk of pairs: the steps its families need, in order."""
    a, b = c.boxes()
    gap = box_gap(a, b)
    needed = {step for name in c.families for step in family(name).steps}
    for name, step in PAIR_STEPS.items():
        if name in needed:
            step(c, a, b, gap)


def _names(fam: str) -> list[str]:
    return [r.name for r in family(fam).relations]


def _lr(c: _Chunk, subject: np.ndarray, reference: np.ndarray) -> np.ndarray:
    """LR codes of the subjects' positions relative to the references' oriented lines (limbs) or facings."""
    gather, space = c.gather, c.h.space
    segment = gather("segments", reference)
    is_line = ~np.isnan(segment[..., 0, 0])
    start = np.where(is_line[..., None], segment[..., 0, :], gather("points", reference))
    vector = segment[..., 1, :] - segment[..., 0, :]
    direction = np.where(is_line[..., None], vector, gather("forward", reference))
    length = np.where(is_line, np.hypot(*plane_coordinates(vector, space)), 0.0)
    return orientation.lr(gather("points", subject), start, direction, length, space,
                          c.config.orientation.angle_tolerance, c.limits.touch)


def _opra(c: _Chunk) -> None:
    """Facing towards / away each way; same and opposite direction (symmetric)."""
    m, space, g, i, j = c.config.orientation.granularity, c.h.space, c.gather, c.i, c.j
    fa, fb, pa, pb = g("forward", i), g("forward", j), g("points", i), g("points", j)
    for s, o, ps, fs, po in ((i, j, pa, fa, pb), (j, i, pb, fb, pa)):
        angle = orientation.bearing(ps, fs, po, space)
        c.builder.relation("opra:facing-towards", orientation.facing_towards(angle, m), s, o)
        c.builder.relation("opra:facing-away", orientation.facing_away(angle, m), s, o)
    difference = orientation.heading_difference(fa, fb, space)
    c.builder.relation("opra:same-direction", orientation.same_direction(difference, m), i, j,
                       converse="opra:same-direction")
    c.builder.relation("opra:opposite-direction", orientation.opposite_direction(difference, m), i, j,
                       converse="opra:opposite-direction")
