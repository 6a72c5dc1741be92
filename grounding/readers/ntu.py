"""NTU RGB+D ``.skeleton`` files: Microsoft Kinect v2 skeletons, 25 joints, 0–2 bodies per frame.

Layout: the frame count; per frame the body count; per body a 10-field info line (``bodyID`` first),
the joint count (25), then one line per joint ``x y z depthX depthY colorX colorY orientW orientX
orientY orientZ trackingState`` (metres, camera frame with y up). A body keeps its identity by
``bodyID`` across frames; frames without a body are NaN for it. The action class is in the file
name (``…A056`` = "giving something to other person"); it becomes a whole-clip ground-truth segment.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from activitykg.errors import RecordingError
from activitykg.grounding.recording import Entity, GroundTruth, Kind, Recording, Segment, Source, Space
from activitykg.skeletons import KINECT_V2

RATE = 30.0

#: The 60 action classes of NTU RGB+D, A001 first.
ACTIONS: tuple[str, ...] = (
    "drink water", "eat meal/snack", "brushing teeth", "brushing hair", "drop", "pickup", "throw",
    "sitting down", "standing up", "clapping", "reading", "writing", "tear up paper", "wear jacket",
    "take off jacket", "wear a shoe", "take off a shoe", "wear on glasses", "take off glasses",
    "put on a hat/cap", "take off a hat/cap", "cheer up", "hand waving", "kicking something",
    "reach into pocket", "hopping", "jump up", "make a phone call", "playing with phone/tablet",
    "typing on a keyboard", "pointing to something with finger", "taking a selfie", "check time",
    "rub two hands together", "nod head/bow", "shake head", "wipe face", "salute", "put the palms together",
    "cross hands in front", "sneeze/cough", "staggering", "falling", "touch head", "touch chest",
    "touch back", "touch neck", "nausea or vomiting", "use a fan", "punching/slapping other person",
    "kicking other person", "pushing other person", "pat on back of other person",
    "point finger at the other person", "hugging other person", "giving something to other person",
    "touch other person's pocket", "handshaking", "walking towards each other", "walking apart from each other",
)

_NAME = re.compile(r"S(\d{3})C(\d{3})P(\d{3})R(\d{3})A(\d{3})")
_JOINTS = len(KINECT_V2)


class _Lines:
    """The file's lines with a cursor, so that every error can name its line number."""

    def __init__(self, path: Path) -> None:
        try:
            self.lines = path.read_text(encoding="ascii").splitlines()
        except (OSError, UnicodeDecodeError) as err:
            raise RecordingError(path, f"cannot be read as text ({err})") from None
        self.path, self.at = path, 0

    def fields(self, count: int, what: str) -> list[str]:
        if self.at >= len(self.lines):
            raise RecordingError(self.path, f"ends early (expected {what})", where=f"line {self.at + 1}")
        parts = self.lines[self.at].split()
        self.at += 1
        if len(parts) != count:
            raise RecordingError(self.path, f"has {len(parts)} fields (expected {count}: {what})",
                                 where=f"line {self.at}")
        return parts

    def integer(self, what: str, low: int, high: int) -> int:
        (text,) = self.fields(1, what)
        if not text.isdigit() or not low <= int(text) <= high:
            raise RecordingError(self.path, f"is {text!r} (expected {what}: an integer {low}..{high})",
                                 where=f"line {self.at}")
        return int(text)

    def numbers(self, count: int, what: str) -> np.ndarray:
        start = self.at
        block = self.lines[start:start + count]
        if len(block) < count:
            raise RecordingError(self.path, f"ends early (expected {count} lines of {what})", where=f"line {start + 1}")
        try:
            values = np.array([line.split() for line in block], dtype=np.float64)
        except ValueError:
            for j, line in enumerate(block):
                parts = line.split()
                bad = len(parts) != 12 or any(not _is_number(p) for p in parts)
                if bad:
                    raise RecordingError(self.path, f"is {line.strip()[:60]!r} (expected 12 numbers: {what})",
                                         where=f"line {start + j + 1}") from None
            raise RecordingError(self.path, f"cannot be read as {what}", where=f"line {start + 1}") from None
        if values.shape[1] != 12 or not np.isfinite(values).all():
            j = int(np.flatnonzero(~np.isfinite(values).all(axis=1))[0]) if values.shape[1] == 12 else 0
            raise RecordingError(self.path, "holds a value that is not a finite number", where=f"line {start + j + 1}")
        self.at += count
        return values


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def read(path: Path) -> Recording:
    """Read one ``.skeleton`` file into a recording of one person entity per ``bodyID``."""
    lines = _Lines(path)
    n = lines.integer("the frame count", 1, 10**7)
    bodies: dict[str, int] = {}
    per_frame: list[list[tuple[int, np.ndarray]]] = []
    for t in range(n):
        count = lines.integer(f"the body count of frame {t + 1}", 0, 6)
        present: list[tuple[int, np.ndarray]] = []
        for _ in range(count):
            info = lines.fields(10, "bodyID and 9 body fields")
            joint_count = lines.integer("the joint count (25 for Kinect v2)", _JOINTS, _JOINTS)
            values = lines.numbers(joint_count, "x y z depthX depthY colorX colorY orientW orientX orientY orientZ "
                                           "trackingState")
            untracked = ~np.isin(values[:, 11], (0.0, 1.0, 2.0))
            if untracked.any():
                joint = int(untracked.argmax())
                raise RecordingError(path, f"is {values[joint, 11]:g} (expected 0 not tracked, 1 inferred or 2 "
                                           "tracked)", where=f"line {lines.at - joint_count + joint + 1}",
                                     field="trackingState")
            body = bodies.setdefault(info[0], len(bodies))
            if any(b == body for b, _ in present):
                raise RecordingError(path, f"lists bodyID {info[0]} twice in frame {t + 1}", where=f"line {lines.at}")
            present.append((body, values))
        per_frame.append(present)
    if lines.at < len(lines.lines) and any(line.strip() for line in lines.lines[lines.at:]):
        raise RecordingError(path, f"has data after the {n} frames its first line announces",
                             where=f"line {lines.at + 1}")

    k = len(bodies)
    joints = np.full((k, n, _JOINTS, 3), np.nan)
    orientation = np.full((k, n, _JOINTS, 4), np.nan)
    tracking = np.zeros((k, n, _JOINTS))
    for t, present in enumerate(per_frame):
        for body, values in present:
            joints[body, t] = values[:, 0:3]
            orientation[body, t] = values[:, 7:11]
            tracking[body, t] = values[:, 11] / 2.0  # 0 not tracked, 1 inferred, 2 tracked

    entities = tuple(
        Entity(f"person_{i + 1}", Kind.PERSON, "person", points=joints[i], orientation=orientation[i],
               confidence=tracking[i], skeleton="kinect_v2", properties={"bodyID": body_id})
        for body_id, i in bodies.items()
    )
    frames = np.arange(n, dtype=np.int64)
    match = _NAME.search(path.name)
    gt = None
    if match:
        action = int(match.group(5))
        if 1 <= action <= len(ACTIONS):
            gt = GroundTruth((Segment(ACTIONS[action - 1], 0, n - 1),), (), str(path))
    rec_id = path.name.removesuffix(".skeleton")
    return Recording(rec_id, frames / RATE, frames, entities, Space(3, "m", "+y", "camera"),
                     Source(str(path), "ntu", "Microsoft Kinect v2", RATE), gt)
