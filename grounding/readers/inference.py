"""What a reader infers from the coordinates when the files do not say it: units, the up axis, the kind of boxes.

Layouts such as KIT's carry no header: the same ``3d_objects`` files hold metres from an RGB-D
camera or millimetres from motion capture, in a camera frame (y down) or a world frame whose up
axis nobody wrote down. These rules read it off the data, and each is documented where a user can
check it (``docs/readers.md``):

- **units** (:func:`units_of`): the median box side. Hand-held objects and hands are between about
  a centimetre and a metre wide: 0.01–1 in metres, 10–1000 in millimetres. A median side of
  :data:`MILLIMETRE_SIDE` or more is millimetres.
- **up axis** (:func:`up_axis`, for a world frame that does not say it): things rest on a table
  and hands lift them, so from where an entity rests it moves up and comes back, never down through
  the table. For each signed axis the share of every moving entity's displacement from its first
  position that points that way; up is the axis where the share, averaged over the entities, is
  largest — when it reaches :data:`UP_CONFIDENCE`. (A camera looking down at a table sees lifts
  come towards it as much as up: there the camera frame's own convention decides.)
- **box kind** (:func:`fixed_boxes`): a tracker that segments objects reports boxes whose extents
  change from frame to frame; a motion-capture layout puts a fixed-size box around each rigid
  body's centre. A box whose extents never change (to a millionth of their size) is a fixed box:
  its faces are not the object's surfaces.
"""

from __future__ import annotations

import numpy as np

from activitykg.grounding.recording import AXES

#: Median box side (recording units) from which coordinates are millimetres (the geometric middle of
#: 1 — a metre-wide object in metres — and 10 — a centimetre-wide one in millimetres).
MILLIMETRE_SIDE = 3.0
#: Share of the entities' displacement along the up axis that must point up for the axis to be trusted.
UP_CONFIDENCE = 0.6
#: An entity counts as moving when it gets this far from its first position, relative to the entity that
#: moves farthest (so that still objects and their jitter do not vote).
MOVING_SHARE = 0.1


def units_of(boxes: np.ndarray) -> tuple[str, float]:
    """``("m" | "mm", median side)`` of boxes ``(..., 2, D)`` (NaN boxes ignored); ``("m", nan)`` with none."""
    sides = (boxes[..., 1, :] - boxes[..., 0, :]).max(axis=-1)
    sides = sides[np.isfinite(sides)]
    if not len(sides):
        return "m", float("nan")
    median = float(np.median(sides))
    return ("mm" if median >= MILLIMETRE_SIDE else "m"), median


def up_axis(positions: np.ndarray) -> tuple[str | None, float]:
    """``(axis, share)``: the signed axis (``"+z"``, ``"-y"``, …) things move up along, from positions ``(T, N, D)``.

    ``share`` is the mean share of the moving entities' displacement that points along the axis;
    the axis is None when no entity moves or the share is below :data:`UP_CONFIDENCE`.
    """
    shares, reaches = [], []
    for track in np.moveaxis(positions, 1, 0):
        seen = track[np.isfinite(track).all(axis=-1)]
        if len(seen) < 2:
            continue
        displacement = seen - seen[0]
        magnitude = np.abs(displacement).sum(axis=0)
        if not (magnitude > 0).any():
            continue
        # An axis the entity never moves along gives it no vote there (NaN), rather than a vote for neither way.
        with np.errstate(invalid="ignore", divide="ignore"):
            up = np.clip(displacement, 0.0, None).sum(axis=0) / np.where(magnitude > 0, magnitude, np.nan)
        shares.append(np.stack([up, 1.0 - up], axis=-1).reshape(-1))
        reaches.append(float(np.linalg.norm(displacement, axis=-1).max()))
    if not shares:
        return None, float("nan")
    moving = np.array(reaches) >= MOVING_SHARE * max(reaches)
    votes = np.array(shares)[moving]
    counted = np.isfinite(votes).sum(axis=0)
    mean = np.where(counted > 0, np.nansum(votes, axis=0) / np.maximum(counted, 1), -1.0)
    best = int(np.argmax(mean))
    # Interleaved as (+x, -x, +y, -y, ...), the order of recording.AXES.
    return (AXES[best] if mean[best] >= UP_CONFIDENCE else None), float(max(mean[best], 0.0))


def fixed_boxes(boxes: np.ndarray) -> bool:
    """True when boxes ``(T, 2, D)`` keep one size in every observed frame (a box placed around a tracked centre)."""
    extents = boxes[:, 1] - boxes[:, 0]
    extents = extents[np.isfinite(extents).all(axis=-1)]
    if len(extents) < 2:
        return False
    return bool(np.all(np.abs(extents - extents[0]) <= 1e-6 * np.maximum(np.abs(extents[0]), 1e-12)))
