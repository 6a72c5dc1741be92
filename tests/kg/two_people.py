"""Two people's hands meeting, generated from the real geometry of NTU RGB+D A056.

No real handshake or clap is in ``../shared``, so the tests of the handover abduction generate them:
the two people of ``S001C001P001R001A056`` as the Kinect v2 saw them standing (their joints at rest,
the median of the first frames: body sizes, arm lengths, how far apart they stand, the camera frame
with y up), and their arms moved by a script. A hand follows its keyframes with minimum-jerk
movements (Flash & Hogan, as :mod:`activitykg.grounding.scenes`); the shoulder stays, the elbow and
wrist follow by two-bone inverse kinematics with the person's own arm lengths, and the hand's
joints (hand, tip, thumb) turn with the forearm. Gaussian noise on every joint stands for the
sensor's jitter.

Scripts, each about 4 s at 30 Hz like the real clip:

- :func:`handover`: the giver holds out a hand between the two, where both arms reach (people hand
  over about half-way, Hansen et al. 2017), the receiver's hand closes to a palm's width of it (the
  object between them), the giver lets go and withdraws, the receiver brings the object to its chest;
- :func:`handshake`: both right hands meet palm to palm, pump three times, and part together;
- :func:`high_five`: both right hands swing up above the heads, clap together once and drop (a fast
  swing's contact is shorter than a fluent can be, a slow one's is seen);
- :func:`clapping`: one person claps three times in front of the chest, facing the other.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from itertools import pairwise
from pathlib import Path

import numpy as np

from activitykg.grounding.readers import read
from activitykg.grounding.recording import Entity, Kind, Recording, Source, Space
from activitykg.grounding.scenes import minimum_jerk
from activitykg.skeletons import joint_index

RATE = 30.0
#: Standard deviation (m) of the joints' jitter: Kinect v2 joints of a person standing still wobble
#: by about a centimetre (the hands of A056 at rest move 1–2 cm from frame to frame).
NOISE = 0.005
#: Distance (m) between the palm centres of two hands that hold one object between them (a bottle,
#: a phone, a book: 5–10 cm across, plus the palms' thickness).
OBJECT_GAP = 0.10
#: Distance (m) between the palm centres of two hands pressed together (two palms' thickness).
PALMS_TOGETHER = 0.03
#: How far (of its length) the shorter arm stretches where two hands meet at waist height: arms
#: held out, not locked.
REACH = 0.85

Key = tuple[float, np.ndarray]


def _j(name: str) -> int:
    return joint_index("kinect_v2", name)


@dataclass(frozen=True)
class Pair:
    """The two people of A056 at rest: joints ``(25, 3)`` each and the up direction (the camera's +y);
    from them each one's forward (towards the other) and right directions and arm lengths."""

    rest: tuple[np.ndarray, np.ndarray]
    up: np.ndarray

    def forward(self, who: int) -> np.ndarray:
        """Unit vector from person ``who`` towards the other, horizontal."""
        d = self.rest[1 - who][_j("SpineMid")] - self.rest[who][_j("SpineMid")]
        d = d - (d @ self.up) * self.up
        return d / np.linalg.norm(d)

    def right(self, who: int) -> np.ndarray:
        """Unit vector to person ``who``'s right, horizontal."""
        r = self.rest[who][_j("ShoulderRight")] - self.rest[who][_j("ShoulderLeft")]
        r = r - (r @ self.up) * self.up - (r @ self.forward(who)) * self.forward(who)
        return r / np.linalg.norm(r)

    def joint(self, who: int, name: str) -> np.ndarray:
        """Person ``who``'s joint ``name`` at rest."""
        return self.rest[who][_j(name)]

    def arm(self, who: int, side: str = "Right") -> float:
        """Length (m) of an arm from the shoulder to the palm's centre."""
        chain = [self.joint(who, f"{part}{side}") for part in ("Shoulder", "Elbow", "Wrist", "Hand")]
        return float(sum(np.linalg.norm(b - a) for a, b in pairwise(chain)))

    def meeting_point(self, extension: float, above: bool = False) -> np.ndarray:
        """Where both right hands can meet: on the line between the right shoulders, each arm's share
        of it in proportion to its length, and below (or above) the shoulders so far that the shorter
        arm is stretched to ``extension`` of its length."""
        s0, s1 = self.joint(0, "ShoulderRight"), self.joint(1, "ShoulderRight")
        l0, l1 = self.arm(0), self.arm(1)
        point = s0 + l0 / (l0 + l1) * (s1 - s0)
        share = np.linalg.norm(s1 - s0) / (l0 + l1)  # the part of its length each arm covers across
        drop = min(l0, l1) * np.sqrt(max(extension**2 - share**2, 0.0))
        return point + (drop if above else -drop) * self.up


def a056_pair(ntu_dir: Path, frames: int = 10) -> Pair:
    """The two people of A056 standing still: the median of each joint over the first ``frames``."""
    recording = read(ntu_dir / "S001C001P001R001A056.skeleton")
    rest = tuple(np.median(person.points[:frames], axis=0) for person in recording.entities[:2])
    return Pair((rest[0], rest[1]), np.array([0.0, 1.0, 0.0]))


def _path(times: np.ndarray, start: np.ndarray, keys: Sequence[Key]) -> np.ndarray:
    """``(T, 3)``: at ``start`` until the first key's time, then a minimum-jerk move to each key's
    point, reached at its time (each move starts where the previous one ended, at that time)."""
    out = np.repeat(start[None, :], len(times), axis=0)
    t0, p0 = float(times[0]), start
    for t1, p1 in keys:
        if t1 > t0:
            s = minimum_jerk((times - t0) / (t1 - t0))[:, None]
            during = times >= t0
            out[during] = (p0 + (p1 - p0) * s)[during]
        t0, p0 = t1, p1
    return out


def _rotation(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``(T, 3, 3)`` rotations turning unit vectors ``a`` ``(3,)`` onto ``b`` ``(T, 3)`` (Rodrigues)."""
    v = np.cross(a, b)
    c = b @ a
    k = np.zeros((len(b), 3, 3))
    k[:, 0, 1], k[:, 0, 2], k[:, 1, 2] = -v[:, 2], v[:, 1], -v[:, 0]
    k[:, 1, 0], k[:, 2, 0], k[:, 2, 1] = v[:, 2], -v[:, 1], v[:, 0]
    return np.eye(3) + k + k @ k / (1.0 + c)[:, None, None]


def _two_bone(shoulder: np.ndarray, target: np.ndarray, upper: float, fore: float, pole: np.ndarray
              ) -> tuple[np.ndarray, np.ndarray]:
    """``(T, 3)`` elbow and wrist putting the wrist at ``target`` (or as near as the arm reaches),
    the elbow bent towards ``pole``."""
    reach = target - shoulder
    dist = np.linalg.norm(reach, axis=1, keepdims=True)
    d = np.clip(dist, 1e-6, upper + fore - 1e-4)
    u = reach / dist
    a = (upper**2 - fore**2 + d**2) / (2 * d)
    height = np.sqrt(np.maximum(upper**2 - a**2, 0.0))
    v = pole - (u @ pole)[:, None] * u
    v /= np.linalg.norm(v, axis=1, keepdims=True)
    return shoulder + a * u + height * v, shoulder + d * u


def _arm(joints: np.ndarray, rest: np.ndarray, side: str, hand: np.ndarray, up: np.ndarray) -> None:
    """Place one arm of ``joints`` ``(T, 25, 3)`` so that its hand joint follows ``hand`` ``(T, 3)``."""
    s, e, w, h = (_j(f"{part}{side}") for part in ("Shoulder", "Elbow", "Wrist", "Hand"))
    upper, fore = np.linalg.norm(rest[e] - rest[s]), np.linalg.norm(rest[w] - rest[e])
    rest_forearm = (rest[w] - rest[e]) / fore
    outward = rest[s] - rest[_j("SpineShoulder")]
    pole = -up + 0.5 * outward / np.linalg.norm(outward)  # elbows hang down and out
    # The hand hangs off the wrist at its rest offset, turned with the forearm: aim the wrist, see
    # where the hand lands, and correct the aim (a few rounds settle to well under a millimetre).
    target = hand - (rest[h] - rest[w])
    for _ in range(4):
        elbow, wrist = _two_bone(rest[s], target, upper, fore, pole)
        forearm = (wrist - elbow) / np.linalg.norm(wrist - elbow, axis=1, keepdims=True)
        turn = _rotation(rest_forearm, forearm)
        target = target + hand - (wrist + np.einsum("tij,j->ti", turn, rest[h] - rest[w]))
    joints[:, e], joints[:, w] = elbow, wrist
    for part in ("Hand", "HandTip", "Thumb"):
        k = _j(f"{part}{side}")
        joints[:, k] = wrist + np.einsum("tij,j->ti", turn, rest[k] - rest[w])


def _person(pair: Pair, who: int, times: np.ndarray, hands: dict[str, np.ndarray]) -> np.ndarray:
    """``(T, 25, 3)`` joints of person ``who`` at rest, with the arms of ``hands`` (``"Left"``/``"Right"``
    → hand path) moved."""
    rest = pair.rest[who]
    joints = np.repeat(rest[None], len(times), axis=0)
    for side, hand in hands.items():
        _arm(joints, rest, side, hand, pair.up)
    return joints


def _recording(name: str, times: np.ndarray, people: tuple[np.ndarray, np.ndarray], *, seed: int,
               noise: float) -> Recording:
    rng = np.random.default_rng(seed)
    entities = tuple(
        Entity(f"person_{i + 1}", Kind.PERSON, "person",
               points=joints + rng.normal(0.0, noise, joints.shape), skeleton="kinect_v2")
        for i, joints in enumerate(people))
    frames = np.arange(len(times))
    return Recording(name, times, frames, entities, Space(3, "m", "+y", "camera"),
                     Source(None, "synthetic", "Kinect v2 skeletons generated from NTU RGB+D A056", RATE))


def _times(duration: float) -> np.ndarray:
    return np.arange(round(duration * RATE) + 1) / RATE


@dataclass(frozen=True)
class HandoverScript:
    """When (s) the people of :func:`handover` move: the giver's hand sets off (``reach``), holds the
    object out (``present``), lets go and withdraws (``release``) and is back at rest (``rest``); the
    receiver's hand sets off (``take``), closes on the object (``grip``), brings it to its chest
    (``carry`` to ``kept``)."""

    reach: float = 0.5
    present: float = 1.5
    release: float = 2.1
    rest: float = 2.9
    take: float = 1.0
    grip: float = 1.8
    carry: float = 2.3
    kept: float = 3.1


HANDOVER = HandoverScript()


def handover(pair: Pair, *, giver: int = 1, seed: int = 0, noise: float = NOISE,
             script: HandoverScript = HANDOVER) -> Recording:
    """The giver's right hand holds an object out half-way; the receiver's right hand takes it from a
    palm's width away (:data:`OBJECT_GAP`); the giver withdraws, then the receiver brings it to its chest."""
    times = _times(4.0)
    taker = 1 - giver
    towards = pair.forward(giver)
    middle = pair.meeting_point(REACH)
    exchange, grip = middle - 0.5 * OBJECT_GAP * towards, middle + 0.5 * OBJECT_GAP * towards
    chest = pair.joint(taker, "SpineMid") + 0.25 * pair.forward(taker)
    giver_rest, taker_rest = pair.joint(giver, "HandRight"), pair.joint(taker, "HandRight")
    giving = _path(times, giver_rest, [(script.reach, giver_rest), (script.present, exchange),
                                       (script.release, exchange), (script.rest, giver_rest)])
    taking = _path(times, taker_rest, [(script.take, taker_rest), (script.grip, grip), (script.carry, grip),
                                       (script.kept, chest)])
    people = [np.empty(0), np.empty(0)]
    people[giver] = _person(pair, giver, times, {"Right": giving})
    people[taker] = _person(pair, taker, times, {"Right": taking})
    return _recording(f"generated-handover-giver{giver + 1}-seed{seed}", times, (people[0], people[1]),
                      seed=seed, noise=noise)


def handshake(pair: Pair, *, seed: int = 0, noise: float = NOISE) -> Recording:
    """Both right hands meet palm to palm half-way at waist height, pump three times (2.5 Hz, ±4 cm) and
    return to rest together."""
    times = _times(4.0)
    meet = pair.meeting_point(REACH)
    pump = 0.04 * np.sin(2 * np.pi * 2.5 * (times - 1.4)) * ((times >= 1.4) & (times <= 2.6))
    people = []
    for who in (0, 1):
        rest = pair.joint(who, "HandRight")
        palm = meet - 0.5 * PALMS_TOGETHER * pair.forward(who)
        hand = _path(times, rest, [(0.6, rest), (1.4, palm), (2.6, palm), (3.4, rest)]) + pump[:, None] * pair.up
        people.append(_person(pair, who, times, {"Right": hand}))
    return _recording(f"generated-handshake-seed{seed}", times, (people[0], people[1]), seed=seed, noise=noise)


def high_five(pair: Pair, *, swing: float = 0.4, seed: int = 0, noise: float = NOISE) -> Recording:
    """Both right hands swing up to meet above the heads half-way and clap: each swings (in ``swing``
    seconds) towards a point 15 cm past the other's palm; where the palms collide both stop and drop
    back to rest (0.6 s)."""
    times = _times(3.0)
    top = pair.meeting_point(0.95, above=True)
    rests = [pair.joint(who, "HandRight") for who in (0, 1)]
    paths = [_path(times, rests[who], [(0.8, rests[who]), (0.8 + swing, top + 0.15 * pair.forward(who))])
             for who in (0, 1)]
    gap = np.linalg.norm(paths[0] - paths[1], axis=1)
    hit = int(np.argmax(gap <= PALMS_TOGETHER)) if (gap <= PALMS_TOGETHER).any() else int(np.argmin(gap))
    people = []
    for who in (0, 1):
        back = _path(times, paths[who][hit], [(times[hit], paths[who][hit]), (times[hit] + 0.6, rests[who])])
        hand = np.where((np.arange(len(times)) < hit)[:, None], paths[who], back)
        people.append(_person(pair, who, times, {"Right": hand}))
    return _recording(f"generated-high-five-{swing:g}s-seed{seed}", times, (people[0], people[1]),
                      seed=seed, noise=noise)


def clapping(pair: Pair, *, clapper: int = 0, seed: int = 0, noise: float = NOISE) -> Recording:
    """One person raises both hands in front of the chest, towards the other, and claps three times
    (hands 30 cm apart between claps, 0.4 s a clap); the other stands still."""
    times = _times(4.0)
    centre = pair.joint(clapper, "SpineMid") + 0.30 * pair.forward(clapper) + 0.1 * pair.up
    side = pair.right(clapper)
    paths = {}
    for name, sign in (("Left", -1.0), ("Right", 1.0)):
        rest = pair.joint(clapper, f"Hand{name}")
        apart, together = centre + sign * 0.15 * side, centre + sign * 0.5 * PALMS_TOGETHER * side
        keys: list[Key] = [(0.6, rest), (1.2, apart)]
        for k in range(3):
            start = 1.2 + 0.4 * k
            keys += [(start + 0.2, together), (start + 0.4, apart)]
        keys += [(3.2, rest)]
        paths[name] = _path(times, rest, keys)
    people = [np.repeat(pair.rest[who][None], len(times), axis=0) for who in (0, 1)]
    people[clapper] = _person(pair, clapper, times, paths)
    return _recording(f"generated-clapping-person{clapper + 1}-seed{seed}", times, (people[0], people[1]),
                      seed=seed, noise=noise)
