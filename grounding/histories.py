"""Space-time histories: every entity's primitives over the frames of a recording, stacked as arrays.

The paper grounds relations in the *space-time histories* of entities. Here one entity's history is
an :class:`EntityHistory` (its region, point, orientation and, for limbs, the segment between two
joints, per frame); :class:`Histories` stacks ``N`` of them into ``(T, N, ...)`` arrays, which is
what the relation calculi read (gathered per pair with :meth:`Histories.pair`). NaN means not
observed, as everywhere.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from activitykg.grounding import signals
from activitykg.grounding.recording import Kind, Space


@dataclass(frozen=True, eq=False)
class EntityHistory:
    """One entity's primitives over ``T`` frames.

    ``box`` ``(T, 2, D)`` is its region; ``point`` ``(T, D)`` its position; ``forward`` ``(T, D)`` the
    unit direction it faces or points in (an oriented point; None if it has none); ``side``
    ``(T, D)`` a unit vector perpendicular to ``forward`` fixed to the entity (so that its roll can
    be seen; None if unknown); ``segment`` ``(T, 2, D)`` the oriented line of a limb from its
    proximal to its distal joint (None for entities that are not limbs); ``upright`` ``(T, D)`` the
    world direction of the axis that points up when the entity stands upright (None unless its
    orientation and that axis are known: a bodies file's ``up``). ``outline`` ``(T, J, D)`` are the
    points whose convex hull, grown by ``outline_radius``, is the entity's true extent where its box
    overstates it (a person's joints, a limb's two joints: a capsule); None for entities whose box
    is their region.
    """

    id: str
    kind: Kind
    label: str
    parent: str | None
    box: np.ndarray
    point: np.ndarray
    forward: np.ndarray | None = None
    side: np.ndarray | None = None
    segment: np.ndarray | None = None
    upright: np.ndarray | None = None
    outline: np.ndarray | None = None
    outline_radius: float = 0.0


class PairGather:
    """Tracks of :class:`Histories` copied entity by entity, to gather many pairs fast.

    ``gather("boxes", entities)`` gives the same ``(T, P, ...)`` arrays as ``h.boxes[:, entities]``,
    as float32 views of a copy in which each entity's whole history is one contiguous block: a
    gather copies blocks, and elementwise work over the views streams along time (float32: a
    micrometre at ten metres, half the memory traffic).
    """

    def __init__(self, tracks: dict[str, np.ndarray]) -> None:
        self._tracks = tracks
        self._by_entity: dict[str, np.ndarray] = {}

    def __call__(self, name: str, entities: np.ndarray) -> np.ndarray:
        """``(T, P, ...)`` view of track ``name`` for the entities at positions ``(P,)``."""
        if name not in self._by_entity:  # copied on first use: a grounding that needs no facings copies none
            self._by_entity[name] = np.ascontiguousarray(np.moveaxis(self._tracks[name], 1, 0), dtype=np.float32)
        return np.moveaxis(self._by_entity[name][entities], 0, 1)


def _stack(tracks: Sequence[np.ndarray | None], shape: tuple[int, ...]) -> np.ndarray:
    out = np.full((shape[0], len(tracks), *shape[1:]), np.nan)
    for i, track in enumerate(tracks):
        if track is not None:
            out[:, i] = track
    return out


@dataclass(frozen=True, eq=False)
class Histories:
    """``N`` entities' histories over ``T`` frames: ``(T, N, ...)`` arrays and the entities' identities.

    ``boxes`` ``(T, N, 2, D)``, ``points``/``forward``/``side``/``upright`` ``(T, N, D)``, ``segments``
    ``(T, N, 2, D)``; ``times`` ``(T,)`` seconds and ``frames`` ``(T,)`` source frame numbers.
    ``outlines`` and ``outline_radii`` are each entity's outline points ``(T, J, D)`` (or None) and
    their radius (see :class:`EntityHistory`): point sets of different sizes, so not stacked.
    """

    ids: tuple[str, ...]
    kinds: tuple[Kind, ...]
    labels: tuple[str, ...]
    parents: tuple[str | None, ...]
    times: np.ndarray
    frames: np.ndarray
    space: Space
    boxes: np.ndarray
    points: np.ndarray
    forward: np.ndarray
    side: np.ndarray
    segments: np.ndarray
    upright: np.ndarray
    outlines: tuple[np.ndarray | None, ...] = ()
    outline_radii: tuple[float, ...] = ()

    @staticmethod
    def stack(entities: Sequence[EntityHistory], times: np.ndarray, frames: np.ndarray, space: Space) -> Histories:
        """Stack entity histories (all over the same ``T`` frames) into one :class:`Histories`."""
        t, d = len(times), space.dims
        return Histories(
            ids=tuple(e.id for e in entities), kinds=tuple(e.kind for e in entities),
            labels=tuple(e.label for e in entities), parents=tuple(e.parent for e in entities),
            times=np.asarray(times, dtype=np.float64), frames=np.asarray(frames, dtype=np.int64), space=space,
            boxes=_stack([e.box for e in entities], (t, 2, d)),
            points=_stack([e.point for e in entities], (t, d)),
            forward=_stack([e.forward for e in entities], (t, d)),
            side=_stack([e.side for e in entities], (t, d)),
            segments=_stack([e.segment for e in entities], (t, 2, d)),
            upright=_stack([e.upright for e in entities], (t, d)),
            outlines=tuple(e.outline for e in entities), outline_radii=tuple(e.outline_radius for e in entities),
        )

    @property
    def n_frames(self) -> int:
        """``T``."""
        return len(self.times)

    @property
    def n_entities(self) -> int:
        """``N``."""
        return len(self.ids)

    def entity_blocks(self, values: int) -> list[slice]:
        """Consecutive blocks of entities, each of at most :data:`~activitykg.grounding.signals.BLOCK_VALUES` values
        when an entity has ``values`` per frame: what bounds the memory of per-entity work over long recordings."""
        per = max(1, signals.BLOCK_VALUES // max(self.n_frames * values, 1))
        return [slice(k, min(k + per, self.n_entities)) for k in range(0, self.n_entities, per)]

    def index(self, entity_id: str) -> int:
        """Position of an entity; :class:`KeyError` names the known ids otherwise."""
        try:
            return self.ids.index(entity_id)
        except ValueError:
            raise KeyError(f"no entity {entity_id!r} in the histories (has {', '.join(self.ids)})") from None

    def has_outline(self, entities: np.ndarray) -> np.ndarray:
        """``(P,)`` bool: which of the entities at positions ``(P,)`` have an outline."""
        return np.array([self.outlines[i] is not None for i in np.asarray(entities).tolist()], dtype=bool) \
            if self.outlines else np.zeros(len(entities), dtype=bool)

    def pair(self, name: str, pairs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``(T, P, ...)`` arrays of track ``name`` (e.g. ``"boxes"``) for both entities of ``(P, 2)`` pairs."""
        track = getattr(self, name)
        return track[:, pairs[:, 0]], track[:, pairs[:, 1]]

    def ancestors(self, i: int) -> set[int]:
        """Positions of the entities an entity belongs to (its person, for a body part)."""
        found, parent = set(), self.parents[i]
        while parent is not None and parent in self.ids and self.index(parent) not in found:
            found.add(self.index(parent))
            parent = self.parents[self.index(parent)]
        return found

    def keyframes(self, entity: np.ndarray, frame: np.ndarray) -> np.ndarray:
        """``(K, D)`` positions of entities (``(K,)`` positions in :attr:`ids`) at source frame numbers ``(K,)``.

        For turning fluent intervals into space-time keyframes: e.g. where the subject and the
        object were at the start and the end of each interval. ``entity`` -1 (no object) gives NaN.
        """
        entity, frame = np.asarray(entity), np.asarray(frame)
        t = np.searchsorted(self.frames, frame)
        if (t >= self.n_frames).any() or (self.frames[np.minimum(t, self.n_frames - 1)] != frame).any():
            raise KeyError("keyframes asked for a frame number that is not in the recording")
        out = self.points[t, np.maximum(entity, 0)]
        return np.where((entity >= 0)[:, None], out, np.nan)
