"""The grounding configuration: which relation families, which pairs, every threshold — typed, loadable from TOML.

One :class:`GroundingConfig` holds everything :func:`activitykg.grounding.ground.ground` needs; its defaults
are documented on each field and are one set for every sensor: they were chosen on the KIT
Bimanual Actions takes of two sensors (``../shared/data/kit_bimacs_zed``, an RGB-D camera, and
``../shared/data/kit_bimacs_optitrack``, motion capture) and the generated "pass the cup" scene,
and what differs between recordings — their noise, what their boxes are — each recording measures
of itself (:mod:`activitykg.grounding.calibration`), the reader infers its units and rate. Lengths are metres,
speeds metres per second, angles degrees, durations seconds; for 2D recordings in pixels, lengths
and speeds are scaled by ``regions.pixels_per_metre``.

A TOML file sets any subset, e.g.::

    families = ["rcc8", "qdc", "motion"]
    pairs = [["hand", "object"], ["object", "object"]]

    [topology]
    touch_tolerance = 0.02

    [fluents]
    min_duration = 0.2

:func:`load` reads it (every unknown key or ill-typed value is a :class:`ConfigError` naming the
file and the key), :func:`to_toml` writes a configuration back, e.g. to show the defaults
(``activitykg ground --show-config``).

How the defaults were chosen:

- contact (``topology``) and ``fluents.min_duration``: a grid over touch 0–4 cm, release and
  minimum duration 0–0.3 s on the ten ZED takes; 1 cm / 2 cm / 0.2 s recall every hold, lift, stir
  and pour of the ground truth with 98 % of its frames in contact and 84 % of contact frames
  inside a manipulation (``tests/grounding/test_ground_kit.py`` has the figures per take); larger
  tolerances add contacts of hands resting beside the bowl, smaller ones split holds. These are
  the least tolerances: a noisier recording widens them (``noise_multiple``);
- the tuning that matters across sensors, tuned on one set and scored on the other (both ways,
  ``python -m benchmarks transfer``; ``docs/evaluation.md`` has the figures), left the defaults
  within a point of the tuned optimum on each;
- ``motion``: a 0.5 s window and 0.05 ± 0.02 m/s keep still objects still under 1 cm of tracking
  noise on the generated scene while approach, lift and put-down start within 0.2 s of its ground
  truth (``tests/test_grounding_scene.py``); shorter windows made the laptop and table "move";
- ``distance``: adjacent within 5 cm (a hand about to grasp), far beyond 60 cm (out of reach).
"""

from __future__ import annotations

import dataclasses
import tomllib
import typing
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from activitykg.errors import ConfigError
from activitykg.families import FAMILIES, GROUNDED, TEMPORAL

#: The largest magnitude of a number in a configuration: no length, speed, angle or duration of a
#: recording's grounding comes near it, while nan, inf and 1e300 (which TOML lets a file write) would
#: pass comparisons and overflow the arithmetic built on them.
MAX_NUMBER = 1e6

#: What a pair selector may name besides ``*``, an entity id (``id:NAME``) or a label (``label:NAME``).
KIND_SELECTORS = ("person", "hand", "body_part", "object")


@dataclass(frozen=True)
class Regions:
    """The spatial abstraction: how entities become regions."""

    #: Radius (m) of the sphere that stands for an entity tracked as a point only.
    point_radius: float = 0.03
    #: Pixels per metre for 2D image recordings (about right for a 640×480 Kinect image at 2 m):
    #: every length and speed threshold is multiplied by it when the recording is in pixels.
    pixels_per_metre: float = 250.0
    #: Derive body parts (hands, forearms, head, …) from skeletons with the body model.
    body_model: bool = True


@dataclass(frozen=True)
class Topology:
    """RCC-8 / RCC-5: when regions touch."""

    #: Least gap (m) up to which two regions count as touching (externally connected), whatever the
    #: recording's noise: box looseness. Also the depth a region may poke into another and still only
    #: touch. A noisier recording gets more (``noise_multiple``; :mod:`activitykg.grounding.calibration`).
    touch_tolerance: float = 0.01
    #: Gap (m) above which touching regions count as disconnected again (hysteresis); a recording whose
    #: noise widens the touch tolerance keeps this band above it.
    release_tolerance: float = 0.02
    #: Standard deviations of a recording's measured gap noise (two box faces, each with the noise of
    #: boxes at rest) that touching allows for: 3 leaves about one frame in 400 of a touching pair
    #: read apart by noise alone.
    noise_multiple: float = 1.0


@dataclass(frozen=True)
class Distance:
    """QDC: adjacent / near / far, from the gap between the regions."""

    #: Gap (m) below which entities are adjacent.
    adjacent: float = 0.05
    #: Gap (m) beyond which entities are far; between the two they are near (within arm's reach).
    far: float = 0.6
    #: Hysteresis (m) around both boundaries.
    hysteresis: float = 0.01


@dataclass(frozen=True)
class Size:
    """Qualitative size: smaller / equi-sized / larger, from volumes (areas in 2D)."""

    #: Relative difference up to which sizes are equal (0.25: within 25 %).
    tolerance: float = 0.25
    #: Hysteresis, as a relative difference, around the tolerance.
    hysteresis: float = 0.05


@dataclass(frozen=True)
class Orientation:
    """LR and OPRA: points relative to oriented lines and oriented points."""

    #: Angle (degrees) within which a point counts as collinear with an oriented line.
    angle_tolerance: float = 10.0
    #: OPRA granularity m: 4m sectors around each oriented point; "facing towards" means within
    #: 180/m degrees of the facing direction (45° for m = 4).
    granularity: int = 4
    #: From where "passing in front of / behind" is seen: ``"auto"`` (the camera for camera and
    #: image frames, else the first person), ``"camera"`` (the origin), or an entity id.
    observer: str = "auto"


@dataclass(frozen=True)
class Motion:
    """Dynamics, from positions and extents smoothed over a window."""

    #: Window (s) of the local line fits that smooth positions and give velocities.
    smoothing: float = 0.5
    #: Speed (m/s) between stationary and moving; hysteresis below.
    speed: float = 0.05
    #: Hysteresis (m/s) around ``speed``.
    speed_hysteresis: float = 0.02
    #: Speed (m/s) towards (or away from) the other entity at which approaching (receding) starts
    #: to count, and around which the distance counts as stable; hysteresis below.
    approach_speed: float = 0.05
    #: Hysteresis (m/s) around ``approach_speed``.
    approach_hysteresis: float = 0.02
    #: Relative growth rate (1/s) of an extent above which it grows (below minus it, shrinks).
    growth_rate: float = 0.4
    #: Hysteresis (1/s) around ``growth_rate``.
    growth_hysteresis: float = 0.1
    #: Turning rate (degrees/s) of the direction of motion above which a moving path is curved.
    turning_rate: float = 90.0
    #: Angular speed (degrees/s) above which an oriented entity rotates; hysteresis below.
    rotation_rate: float = 45.0
    #: Hysteresis (degrees/s) around ``rotation_rate``.
    rotation_hysteresis: float = 15.0
    #: Angle (degrees) between an oriented entity's upright axis and the world's up beyond which it is
    #: tilted (a poured-from bottle leans 45–120°; one carried upright wobbles within 20°); hysteresis below.
    tilt_angle: float = 40.0
    #: Hysteresis (degrees) around ``tilt_angle``.
    tilt_hysteresis: float = 10.0
    #: Largest angle (degrees) between two moving entities' directions that counts as parallel.
    parallel_angle: float = 20.0
    #: Largest relative speed (m/s) of two moving entities that counts as moving together.
    together_speed: float = 0.08
    #: Window (s) over which a path is cyclic when it is ``cyclic_ratio`` times longer than the
    #: net displacement (stirring, wiping, waving).
    cyclic_window: float = 1.0
    #: Path length over displacement above which a moving path is cyclic.
    cyclic_ratio: float = 2.5
    #: Standard deviations of the speed that a recording's measured noise gives a still entity (the slope
    #: noise of the smoothing fit, :mod:`activitykg.grounding.calibration`) that the still threshold
    #: (``speed - speed_hysteresis``) keeps above. With 1, a generated scene with 1 cm of noise keeps
    #: "moving" a quarter of a second after a hand stops; with 2 it does not.
    noise_multiple: float = 2.0
    #: Length (s) of the events merging / splitting around the moment two regions meet / part.
    event_window: float = 0.2
    #: Distance (m) two entities must travel together, at a steady distance from each other, to count as
    #: coupled (one carrying the other): more than an object jostled in passing or a tracker's drift
    #: (a bowl the hand stirs in wanders 2–5 cm in the ZED takes) and less than any lift (15–35 cm in
    #: the KIT takes; ``grounding/relations/coupling.py``).
    carry_distance: float = 0.1


@dataclass(frozen=True)
class Fluents:
    """Per-frame relations into intervals."""

    #: Shortest interval (s) a relation holds: shorter runs (flicker) are absorbed by the run before.
    min_duration: float = 0.2
    #: Also emit each pair's converse rows (r(b, a) for r(a, b)), so queries need not try both orders.
    both_directions: bool = True
    #: Also emit the derived relations (``rcc8:c``, ``rcc8:pp``, ``lr:collinear``, …).
    derived: bool = True


@dataclass(frozen=True)
class GroundingConfig:
    """Everything grounding needs. ``families`` empty = all that apply to the recording's dimension."""

    #: Relation families to compute (catalogue names: rcc8, rcc5, block-x, block-y, block-z, ra,
    #: lr, opra, qdc, size, qtcb, vertical, motion). Empty: every spatial family that applies
    #: (``ra`` for 2D recordings, ``block-x/y/z`` for 3D).
    families: tuple[str, ...] = ()
    #: Only these relations (``family:symbol``, or ``family:*`` for all of one family) are emitted
    #: and, where possible, computed. Empty: all relations of the families.
    relations: tuple[str, ...] = ()
    #: Which pairs of entities: selectors ``*``, a kind (person, hand, body_part, object),
    #: ``id:NAME`` or ``label:NAME``; a pair is kept when it matches one entry in either order.
    pairs: tuple[tuple[str, str], ...] = (("*", "*"),)
    #: Pairs of one person's own body parts that are kept (others always touch or never change).
    within_person: tuple[tuple[str, str], ...] = (("hand", "hand"),)
    regions: Regions = field(default_factory=Regions)
    topology: Topology = field(default_factory=Topology)
    distance: Distance = field(default_factory=Distance)
    size: Size = field(default_factory=Size)
    orientation: Orientation = field(default_factory=Orientation)
    motion: Motion = field(default_factory=Motion)
    fluents: Fluents = field(default_factory=Fluents)

    def __post_init__(self) -> None:
        validate(self)


def validate(config: GroundingConfig, source: str = "config") -> None:
    """Check values beyond their types (positive lengths, ordered thresholds, known names)."""
    def fail(key: str, problem: str) -> None:
        raise ConfigError(f"{source}: {key}: {problem}")

    for name in config.families:
        if name in TEMPORAL:
            fail("families", f"{name!r} relates time intervals, not entities (use it on fluent intervals)")
        if name not in GROUNDED:
            fail("families", f"unknown family {name!r} (expected some of {', '.join(GROUNDED)})")
    known = {r.name for f in FAMILIES for r in f.relations}
    for name in config.relations:
        if name not in known and not (name.endswith(":*") and name[:-2] in GROUNDED):
            fail("relations", f"unknown relation {name!r} (expected family:symbol of the catalogue, e.g. rcc8:ec)")
    for key in ("pairs", "within_person"):
        for pair in getattr(config, key):
            for selector in pair:
                if not (selector == "*" or selector in KIND_SELECTORS or selector.startswith(("id:", "label:"))):
                    fail(key, f"selector {selector!r} is not '*', a kind ({', '.join(KIND_SELECTORS)}), "
                              "'id:NAME' or 'label:NAME'")
    positive = {
        "regions.point_radius": config.regions.point_radius,
        "regions.pixels_per_metre": config.regions.pixels_per_metre,
        "distance.adjacent": config.distance.adjacent, "size.tolerance": config.size.tolerance,
        "orientation.granularity": config.orientation.granularity, "motion.smoothing": config.motion.smoothing,
        "motion.speed": config.motion.speed, "motion.approach_speed": config.motion.approach_speed,
        "motion.growth_rate": config.motion.growth_rate, "motion.turning_rate": config.motion.turning_rate,
        "motion.rotation_rate": config.motion.rotation_rate, "motion.parallel_angle": config.motion.parallel_angle,
        "motion.together_speed": config.motion.together_speed, "motion.cyclic_window": config.motion.cyclic_window,
        "motion.cyclic_ratio": config.motion.cyclic_ratio, "motion.event_window": config.motion.event_window,
        "motion.carry_distance": config.motion.carry_distance,
    }
    for key, value in positive.items():
        if not value > 0:
            fail(key, f"is {value} (expected a positive number)")
    non_negative = {
        "topology.touch_tolerance": config.topology.touch_tolerance,
        "topology.noise_multiple": config.topology.noise_multiple,
        "motion.noise_multiple": config.motion.noise_multiple, "distance.hysteresis": config.distance.hysteresis,
        "size.hysteresis": config.size.hysteresis, "orientation.angle_tolerance": config.orientation.angle_tolerance,
        "fluents.min_duration": config.fluents.min_duration,
    }
    for key, value in non_negative.items():
        if not value >= 0:
            fail(key, f"is {value} (expected a number >= 0)")
    if config.topology.release_tolerance < config.topology.touch_tolerance:
        fail("topology.release_tolerance", "must be at least topology.touch_tolerance")
    d = config.distance
    if d.far - d.adjacent <= 2 * d.hysteresis:
        fail("distance.far", "must exceed distance.adjacent by more than twice distance.hysteresis")
    m = config.motion
    for key, margin, value in (("motion.speed_hysteresis", m.speed_hysteresis, m.speed),
                               ("motion.approach_hysteresis", m.approach_hysteresis, m.approach_speed),
                               ("motion.growth_hysteresis", m.growth_hysteresis, m.growth_rate),
                               ("motion.rotation_hysteresis", m.rotation_hysteresis, m.rotation_rate),
                               ("size.hysteresis", config.size.hysteresis, config.size.tolerance)):
        if not 0 <= margin < value:
            fail(key, f"is {margin} (expected >= 0 and below its threshold {value})")
    if config.orientation.angle_tolerance >= 90:
        fail("orientation.angle_tolerance", f"is {config.orientation.angle_tolerance} (expected below 90 degrees)")


# --- TOML -----------------------------------------------------------------------------------------

def read_toml(path: str | Path, expected: str) -> dict[str, Any]:
    """The tables of a TOML file; a missing or malformed file is a :class:`ConfigError` naming it and ``expected``."""
    path = Path(path)
    try:
        return tomllib.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise ConfigError(f"{path}: does not exist (expected {expected})") from None
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as err:
        raise ConfigError(f"{path}: is not valid TOML ({err})") from None


def load(path: str | Path, base: GroundingConfig | None = None) -> GroundingConfig:
    """Read a TOML configuration file; unset keys keep their values in ``base`` (default: the library defaults)."""
    return from_mapping(read_toml(path, "a TOML grounding configuration"), str(path), base)


def from_mapping(data: Mapping[str, Any], source: str = "config",
                 base: GroundingConfig | None = None) -> GroundingConfig:
    """Build a configuration from nested mappings (parsed TOML) over ``base``; errors name ``source`` and the key.

    A table sets only the keys it names: the others keep ``base``'s values (the library defaults
    when ``base`` is None), so a file changing one threshold changes nothing else.
    """
    values = _convert(GroundingConfig, data, source, "")
    try:
        if base is None:
            return GroundingConfig(**values)
        for key, value in values.items():
            if dataclasses.is_dataclass(value):
                values[key] = dataclasses.replace(getattr(base, key), **{k: getattr(value, k) for k in data[key]})
        return dataclasses.replace(base, **values)
    except ConfigError as err:
        raise ConfigError(str(err).replace("config:", f"{source}:", 1)) from None


def replace(config: GroundingConfig, **changes: Any) -> GroundingConfig:
    """A copy with top-level fields changed (e.g. ``families=("rcc8",)``), validated."""
    return dataclasses.replace(config, **changes)


def _convert(cls: type, data: Mapping[str, Any], source: str, prefix: str) -> dict[str, Any]:
    if not isinstance(data, Mapping):
        raise ConfigError(f"{source}: {prefix.rstrip('.') or 'top level'}: is {data!r} (expected a table)")
    hints = typing.get_type_hints(cls)
    names = [f.name for f in dataclasses.fields(cls)]
    out: dict[str, Any] = {}
    for key, value in data.items():
        where = f"{prefix}{key}"
        if key not in names:
            raise ConfigError(f"{source}: {where}: unknown key (expected one of {', '.join(names)})")
        out[key] = _value(hints[key], value, source, where)
    return out


def _value(hint: Any, value: Any, source: str, where: str) -> Any:
    def wrong(expected: str) -> ConfigError:
        return ConfigError(f"{source}: {where}: is {value!r} (expected {expected})")

    if isinstance(hint, type) and dataclasses.is_dataclass(hint):  # a dataclass, not an instance of one
        return hint(**_convert(hint, value, source, f"{where}."))
    if hint is bool:
        if not isinstance(value, bool):
            raise wrong("true or false")
        return value
    if hint is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise wrong("an integer")
        if abs(value) > MAX_NUMBER:
            raise wrong(f"an integer within ±{MAX_NUMBER:g}")
        return value
    if hint is float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise wrong("a number")
        if not abs(value) <= MAX_NUMBER:  # also nan, which TOML writes as nan
            raise wrong(f"a finite number within ±{MAX_NUMBER:g}")
        return float(value)
    if hint is str:
        if not isinstance(value, str):
            raise wrong("a string")
        return value
    if typing.get_origin(hint) is tuple:
        item = typing.get_args(hint)[0]
        if item is str:
            if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
                raise wrong("a list of strings")
            return tuple(value)
        if not isinstance(value, list) or not all(
                isinstance(v, list) and len(v) == 2 and all(isinstance(s, str) for s in v) for v in value):
            raise wrong('a list of pairs of selectors, e.g. [["hand", "object"]]')
        return tuple((a, b) for a, b in value)
    raise TypeError(f"config field {where} has an unsupported type {hint}")  # a bug in this module


def to_toml(config: GroundingConfig) -> str:
    """The configuration as TOML text that :func:`load` reads back to an equal configuration."""
    def literal(value: Any) -> str:
        if isinstance(value, bool):
            return "true" if value else "false"
        if isinstance(value, (int, float)):
            return repr(value)
        if isinstance(value, str):
            return '"' + value.replace("\\", "\\\\").replace('"', '\\"') + '"'
        return "[" + ", ".join(literal(v) for v in value) + "]"

    top, tables = [], []
    for f in dataclasses.fields(config):
        value = getattr(config, f.name)
        if dataclasses.is_dataclass(value):
            body = "\n".join(f"{g.name} = {literal(getattr(value, g.name))}" for g in dataclasses.fields(value))
            tables.append(f"[{f.name}]\n{body}")
        else:
            top.append(f"{f.name} = {literal(value)}")
    return "\n".join(top) + "\n\n" + "\n\n".join(tables) + "\n"
