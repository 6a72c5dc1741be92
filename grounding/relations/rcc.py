"""RCC-8 of regions over whole arrays: axis-aligned boxes (2D or 3D), spheres, 2D polygons (shapely).

Every classifier reduces its geometry to the same five tests and :func:`rcc8_from_tests` picks
the one base relation they imply, so the three region types agree by construction:

- *touching*: the regions are at most ``tolerance`` apart (sensor noise, loose boxes);
- *overlapping*: their interiors overlap by more than ``tolerance`` (touching with a slight
  interpenetration is still only ``ec``);
- *a in b*, *b in a*: one lies within the other grown by ``tolerance``;
- *tangential*: the inner one's boundary comes within ``tolerance`` of the outer one's.

With ``release`` (box and sphere classifiers, arrays ``(T, ...)`` along time), touching has
hysteresis: it starts at a gap of ``tolerance`` and ends only beyond ``release``. Codes are those
of ``family("rcc8")`` (``dc ec po eq tpp ntpp tppi ntppi``), UNKNOWN where an input is NaN.
With ``tolerance = 0`` the boxes', spheres' and polygons' relations are the exact RCC-8 relations
of those closed regions.
"""

from __future__ import annotations

import numpy as np

from activitykg.families import UNKNOWN, family
from activitykg.grounding.fluents import debounce
from activitykg.grounding.geometry import sphere_gap
from activitykg.grounding.signals import hysteresis

_RCC8 = family("rcc8")
DC, EC, PO, EQ, TPP, NTPP, TPPI, NTPPI = (np.int8(_RCC8.code(s)) for s in _RCC8.symbols)


def rcc8_from_tests(touching: np.ndarray, overlapping: np.ndarray, a_in_b: np.ndarray, b_in_a: np.ndarray,
                    tangential: np.ndarray, unknown: np.ndarray) -> np.ndarray:
    """``int8`` RCC-8 codes from the five region tests (bool arrays of one shape) and an unknown mask."""
    inside = np.where(a_in_b & b_in_a, EQ,
                      np.where(a_in_b, np.where(tangential, TPP, NTPP),
                               np.where(b_in_a, np.where(tangential, TPPI, NTPPI), PO)))
    code = np.where(~touching, DC, np.where(~overlapping, EC, inside))
    return np.where(unknown, np.int8(UNKNOWN), code).astype(np.int8)


def _touching(gap: np.ndarray, tolerance: float, release: float | None) -> np.ndarray:
    if release is None:
        return gap <= tolerance
    return hysteresis(-gap, -release, -tolerance) == 1


def _axis_tests(a: np.ndarray, b: np.ndarray, k: int, tolerance: float) -> tuple[np.ndarray, ...]:
    """Along axis ``k`` of boxes ``(..., 2, D)``: squared separation, overlap, a within b, b within a,
    a face shared, unknown — each ``(...)``."""
    lo_a, hi_a, lo_b, hi_b = a[..., 0, k], a[..., 1, k], b[..., 0, k], b[..., 1, k]
    separation = np.maximum(lo_a - hi_b, lo_b - hi_a)
    lo, hi = lo_a - lo_b, hi_a - hi_b  # how far a's faces lie out from b's
    return (np.square(np.maximum(separation, 0.0)), separation < -tolerance,
            (lo >= -tolerance) & (hi <= tolerance), (lo <= tolerance) & (hi >= -tolerance),
            (np.abs(lo) <= tolerance) | (np.abs(hi) <= tolerance), np.isnan(separation))


def rcc8_boxes(a: np.ndarray, b: np.ndarray, tolerance: float = 0.0, release: float | None = None,
               gap: np.ndarray | None = None) -> np.ndarray:
    """RCC-8 codes ``(...)`` of axis-aligned boxes ``(..., 2, D)`` (cuboids or rectangles).

    ``release`` (≥ ``tolerance``) adds hysteresis to touching along axis 0 (time). ``gap`` may
    pass :func:`~activitykg.grounding.geometry.box_gap` of the boxes when it is at hand.
    """
    # One axis at a time: whole (T, P) planes, no reductions over the short last axis.
    gap2, overlapping, a_in_b, b_in_a, faces, unknown = _axis_tests(a, b, 0, tolerance)
    for k in range(1, a.shape[-1]):
        tests = _axis_tests(a, b, k, tolerance)
        gap2 += tests[0]
        overlapping &= tests[1]
        a_in_b &= tests[2]
        b_in_a &= tests[3]
        faces |= tests[4]
        unknown |= tests[5]
    gap = np.sqrt(gap2) if gap is None else gap
    return rcc8_from_tests(_touching(gap, tolerance, release), overlapping, a_in_b, b_in_a, faces, unknown)


def rcc8_spheres(a_centre: np.ndarray, a_radius: np.ndarray, b_centre: np.ndarray, b_radius: np.ndarray,
                 tolerance: float = 0.0, release: float | None = None) -> np.ndarray:
    """RCC-8 codes ``(...)`` of spheres (circles in 2D): centres ``(..., D)``, radii ``(...)``."""
    gap = sphere_gap(a_centre, a_radius, b_centre, b_radius)
    d = gap + a_radius + b_radius  # the centres' distance
    a_in_b = d + a_radius <= b_radius + tolerance
    b_in_a = d + b_radius <= a_radius + tolerance
    tangential = np.where(a_in_b, np.abs(d + a_radius - b_radius), np.abs(d + b_radius - a_radius)) <= tolerance
    unknown = np.isnan(gap)
    return rcc8_from_tests(_touching(np.maximum(gap, 0.0), tolerance, release), gap < -tolerance,
                           a_in_b, b_in_a, tangential, unknown)


def rcc8_polygons(a: np.ndarray, b: np.ndarray, tolerance: float = 0.0) -> np.ndarray:
    """RCC-8 codes ``(...)`` of 2D shapely polygons (object arrays of one shape; None = not observed).

    Rectangles give exactly the codes :func:`rcc8_boxes` gives for the same boxes.
    """
    import shapely  # only where polygons are: a build of boxes never loads it
    a, b = np.broadcast_arrays(np.asarray(a, dtype=object), np.asarray(b, dtype=object))
    unknown = shapely.is_missing(a) | shapely.is_missing(b)
    a, b = a.copy(), b.copy()  # broadcast views are read-only
    a[unknown] = b[unknown] = shapely.Point(0, 0)  # placeholders, coded unknown below
    touching = shapely.distance(a, b) <= tolerance
    if tolerance > 0:
        # Interiors overlap by more than the tolerance iff the shapes shrunk by half of it still do;
        # within-with-tolerance is within the other grown by it (mitred, so rectangles stay rectangles).
        shrunk_a, shrunk_b = shapely.buffer(a, -tolerance / 2, join_style="mitre"), shapely.buffer(
            b, -tolerance / 2, join_style="mitre")
        overlapping = shapely.intersects(shrunk_a, shrunk_b) & ~shapely.touches(shrunk_a, shrunk_b) & ~(
            shapely.is_empty(shrunk_a) | shapely.is_empty(shrunk_b))
        a_in_b = shapely.covered_by(a, shapely.buffer(b, tolerance, join_style="mitre"))
        b_in_a = shapely.covered_by(b, shapely.buffer(a, tolerance, join_style="mitre"))
    else:
        overlapping = shapely.relate_pattern(a, b, "T********")
        a_in_b, b_in_a = shapely.covered_by(a, b), shapely.covered_by(b, a)
    tangential = shapely.distance(shapely.boundary(a), shapely.boundary(b)) <= tolerance
    return rcc8_from_tests(touching, overlapping, a_in_b, b_in_a, tangential, unknown)


def stabilise(codes: np.ndarray, times: np.ndarray, min_duration: float) -> np.ndarray:
    """``(T, P)`` RCC-8 codes without runs shorter than ``min_duration`` s, contact first.

    Debouncing the eight codes directly would let flicker between ec and po (a hand gripping a
    cup) be absorbed by the dc before it, losing the contact. So contact (``c``) is debounced
    first; frames it changes move to the conceptual neighbour across the boundary (dc ↔ ec); then
    the codes are debounced within each stretch of contact or of no contact.
    """
    contact = np.where(codes == UNKNOWN, UNKNOWN, (codes != DC) & (codes != UNKNOWN)).astype(np.int8)
    steady = debounce(contact, times, min_duration)
    codes = np.where((steady == 1) & ((codes == DC) | (codes == UNKNOWN)), EC,
                     np.where((steady == 0) & (codes != DC), DC, codes))
    codes = np.where(steady == UNKNOWN, np.int8(UNKNOWN), codes).astype(np.int8)
    return debounce(codes, times, min_duration, within=steady)
