"""Kinematic coupling: one entity moves with another — a hand carrying what it holds — seen from positions alone.

Box contact tells whether a hand touches an object only when the boxes are the things' extents.
Whatever the sensor, though, an object a hand holds moves *with* the hand: while it is carried
their distance stays the same (a rigid grasp keeps it, however the hand turns) and both travel.
That is what :func:`coupled` finds, pair by pair over whole arrays:

1. candidate frames: the pair's distance is steady (QTC's *stable*: it changes by less than a
   speed threshold, with hysteresis);
2. a maximal stretch of them is a coupling when the two are adjacent in one of its frames (their
   regions' gap within the adjacency distance: a hand takes what is next to it — and keeps the
   distance it took it at, whatever fixed-size boxes around tracked centres make of the gap while
   the hand turns), both move in one of its frames, and each travels at least ``carry`` within it
   (a carried object goes somewhere; a bowl jostled while stirring, or a tracker's drift, does not
   go far).

The stretch includes its still frames: the moment the hand closes on the object before lifting
it, and the moment before it lets go, are part of the coupling as long as the distance holds.
"""

from __future__ import annotations

import numpy as np

from activitykg.families import UNKNOWN
from activitykg.grounding.fluents import Runs


def travelled(positions: np.ndarray, first: np.ndarray, last: np.ndarray) -> np.ndarray:
    """``(R,)`` the farthest an entity gets from where each run starts (NaN frames ignored).

    ``positions`` is ``(F, D)``, e.g. ``(T * P, D)`` pair-major so that frame ``t`` of pair ``p`` is
    row ``p * T + t``; ``first``/``last`` ``(R,)`` are the runs' first and last rows, inclusive.
    """
    if not len(first):
        return np.zeros(0)
    lengths = last - first + 1
    offsets = np.concatenate([[0], np.cumsum(lengths)[:-1]])
    rows = np.arange(lengths.sum()) - np.repeat(offsets, lengths) + np.repeat(first, lengths)
    away = np.linalg.norm(positions[rows] - np.repeat(positions[first], lengths, axis=0), axis=-1)
    return np.maximum.reduceat(np.where(np.isnan(away), 0.0, away), offsets)


def coupled(steady: np.ndarray, adjacent: np.ndarray, a_moving: np.ndarray, b_moving: np.ndarray,
            a_position: np.ndarray, b_position: np.ndarray, carry: float) -> np.ndarray:
    """``(T, P)`` int8: 1 where a and b move as one (see the module docstring), 0 where not, UNKNOWN where unseen.

    ``steady`` ``(T, P)`` int8 are the pair's *stable* codes (debounced), ``adjacent`` ``(T, P)`` bool
    whether their regions are within the adjacency gap, ``a_moving``/``b_moving`` ``(T, P)`` int8 the
    entities' moving codes, ``a_position``/``b_position`` ``(T, P, D)`` their smoothed positions, and
    ``carry`` the distance (recording units) both must travel together.
    """
    n_frames, n_pairs = steady.shape
    runs = Runs.of((steady == 1).astype(np.int8))
    on = runs.code == 1
    first = runs.pair[on] * n_frames + runs.first[on]
    last = runs.pair[on] * n_frames + runs.last[on]

    def somewhere(frames: np.ndarray) -> np.ndarray:
        seen = np.concatenate([[0], np.cumsum(frames.T.reshape(-1))])
        return seen[last + 1] - seen[first] > 0

    moved = somewhere((a_moving == 1) & (b_moving == 1)) & somewhere(adjacent)
    dims = a_position.shape[-1]
    far = np.minimum(travelled(np.moveaxis(a_position, 1, 0).reshape(-1, dims), first, last),
                     travelled(np.moveaxis(b_position, 1, 0).reshape(-1, dims), first, last))
    keep = moved & (far >= carry)
    marks = np.zeros(n_frames * n_pairs + 1, dtype=np.int64)
    np.add.at(marks, first[keep], 1)
    np.add.at(marks, last[keep] + 1, -1)
    out = (np.cumsum(marks[:-1]) > 0).reshape(n_pairs, n_frames).T
    unseen = (steady == UNKNOWN) | (a_moving == UNKNOWN) | (b_moving == UNKNOWN)
    return np.where(unseen, np.int8(UNKNOWN), out).astype(np.int8)
