"""Vertical order from the block algebra on the up axis: above / below, over / under.

``a`` is *above* ``b`` when a's bottom is at least as high as b's top (within the touch tolerance:
a cup standing on a table is above it); *over* when it is above and their footprints overlap
(the cup carried over the laptop); *in or over* when their footprints meet and a's middle is
higher than b's (a whisk in a bowl, a bottle tipped over it: a's bottom may be inside b, below its
rim). Footprints are the boxes' (:func:`footprints_overlap`, numpy);
where an entity's box overstates it — a limb, a hand, a person, whose region is the hull of their
joints — :func:`polygons_overlap` decides over their true footprints (shapely), for the pair-frames
the boxes leave in doubt. "Up" is the recording's ``Space.up`` — y down in KIT and
CAD-120, y up in NTU, z up in the generated scenes. The catalogue relations are one-directional
booleans: above(a, b) ⇔ below(b, a), over(a, b) ⇔ under(b, a); in-or-over has no converse.
"""

from __future__ import annotations

import numpy as np

from activitykg.families import UNKNOWN
from activitykg.grounding.geometry import box_separation, heights, horizontal_axes
from activitykg.grounding.recording import Space
from activitykg.grounding.signals import hysteresis


def above(a: np.ndarray, b: np.ndarray, space: Space, tolerance: float = 0.0, release: float | None = None
          ) -> np.ndarray:
    """``(T, ...)`` int8 1 where box ``a`` ``(..., 2, D)`` is above box ``b``; ``release``: hysteresis along time."""
    a_bottom, _ = heights(a, space)
    _, b_top = heights(b, space)
    clearance = a_bottom - b_top
    code = (clearance >= -tolerance).astype(np.int8) if release is None else hysteresis(clearance, -release, -tolerance)
    return np.where(np.isnan(clearance), np.int8(UNKNOWN), code).astype(np.int8)


def footprints_overlap(a: np.ndarray, b: np.ndarray, space: Space, tolerance: float = 0.0) -> np.ndarray:
    """``(...)`` bool: the boxes' footprints (the image's width in 2D) overlap by more than ``tolerance``."""
    separation = box_separation(a, b)[..., list(horizontal_axes(space))]
    return np.asarray((separation < -tolerance).all(axis=-1))


def grown_footprints_overlap(core_a: np.ndarray, radius_a: np.ndarray, core_b: np.ndarray, radius_b: np.ndarray,
                             tolerance: float = 0.0) -> np.ndarray:
    """``(K,)`` bool: footprints given as shapely cores ``(K,)`` grown by radii ``(K,)`` overlap by more
    than ``tolerance``.

    A limb's footprint is its joints' hull (a segment) grown by its radius, a box's its rectangle
    (radius 0). Two such regions overlap by ``radius_a + radius_b - distance(core_a, core_b)``, so
    no grown polygon is built. At least one radius must exceed the tolerance (two rectangles go
    through :func:`footprints_overlap`).
    """
    import shapely  # only where polygons are: a build of boxes never loads it
    return shapely.distance(core_a, core_b) < radius_a + radius_b - tolerance


def over(above_codes: np.ndarray, a: np.ndarray, b: np.ndarray, space: Space, tolerance: float = 0.0) -> np.ndarray:
    """``(...)`` int8 1 where a is above b (``above_codes``) and their footprints overlap."""
    both = (above_codes == 1) & footprints_overlap(a, b, space, tolerance)
    return np.where(above_codes == UNKNOWN, np.int8(UNKNOWN), both).astype(np.int8)


def in_or_over(a: np.ndarray, b: np.ndarray, space: Space, tolerance: float = 0.0) -> np.ndarray:
    """``(...)`` int8 1 where box ``a`` is in or over box ``b`` ``(..., 2, D)``: footprints within ``tolerance``
    of each other, a's middle higher than b's."""
    a_bottom, a_top = heights(a, space)
    b_bottom, b_top = heights(b, space)
    higher = a_bottom + a_top > b_bottom + b_top
    meet = (box_separation(a, b)[..., list(horizontal_axes(space))] <= tolerance).all(axis=-1)
    unknown = np.isnan(a_bottom) | np.isnan(b_bottom)
    return np.where(unknown, np.int8(UNKNOWN), higher & meet).astype(np.int8)
