"""The paper's spatial primitives per frame, as arrays: points, oriented points, segments, boxes, spheres, polygons.

Every function works on whole arrays with any leading shape ``...`` (typically ``(T,)`` frames or
``(T, P)`` frames × pairs) and lets NaN (not observed) propagate. The conventions:

- a point is ``(..., D)``; an oriented point is a point plus a unit direction ``(..., D)``;
- a segment is ``(..., 2, D)``: start and end (an oriented line from start to end);
- an axis-aligned box (cuboid in 3D, rectangle in 2D) is ``(..., 2, D)``: minimum and maximum corner;
- a sphere (circle in 2D) is a centre ``(..., D)`` and a radius ``(...)``;
- 2D polygons are shapely geometry arrays (``numpy`` object arrays), built by :func:`box_polygons`,
  :func:`hull_polygons` and :func:`footprint_polygons`.

"Up" comes from the recording's :class:`~activitykg.grounding.recording.Space`, never from a fixed axis:
KIT and CAD-120 have y pointing down, NTU has y up, the generated scenes have z up.
"""

from __future__ import annotations

import numpy as np

from activitykg.grounding.recording import Space


def norm(vectors: np.ndarray) -> np.ndarray:
    """``(...)`` Euclidean lengths of ``(..., D)`` vectors."""
    return np.sqrt(np.einsum("...d,...d->...", vectors, vectors))


def unit(vectors: np.ndarray) -> np.ndarray:
    """``(..., D)`` vectors scaled to length 1; NaN where a vector is NaN or of length (near) zero."""
    length = norm(vectors)[..., None]
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(length > 1e-12, vectors / length, np.nan)


def up_vector(space: Space) -> np.ndarray:
    """``(D,)`` unit vector pointing up (against gravity) in the recording's frame."""
    up = np.zeros(space.dims)
    up[space.up_axis] = space.up_sign
    return up


def horizontal_axes(space: Space) -> tuple[int, ...]:
    """Indices of the axes other than the vertical one: the ground plane (3D) or the image's width (2D)."""
    return tuple(axis for axis in range(space.dims) if axis != space.up_axis)


def horizontal(vectors: np.ndarray, space: Space) -> np.ndarray:
    """``(..., D)`` vectors with their vertical component removed (projected on the ground plane)."""
    out = np.array(vectors, dtype=np.float64, copy=True)
    out[..., space.up_axis] = 0.0
    return out


# --- boxes ----------------------------------------------------------------------------------------

def box_centres(boxes: np.ndarray) -> np.ndarray:
    """``(..., 2, D)`` boxes -> ``(..., D)`` centres."""
    return 0.5 * (boxes[..., 0, :] + boxes[..., 1, :])


def box_extents(boxes: np.ndarray) -> np.ndarray:
    """``(..., 2, D)`` boxes -> ``(..., D)`` side lengths."""
    return boxes[..., 1, :] - boxes[..., 0, :]


def box_sizes(boxes: np.ndarray) -> np.ndarray:
    """``(..., 2, D)`` boxes -> ``(...)`` volume (3D) or area (2D)."""
    return np.prod(box_extents(boxes), axis=-1)


def inflate(boxes: np.ndarray, margin: float | np.ndarray) -> np.ndarray:
    """Boxes grown by ``margin`` on every side (a scalar or an array broadcasting against ``(...)``)."""
    m = np.asarray(margin, dtype=np.float64)[..., None, None] * np.array([[-1.0], [1.0]])
    return boxes + m


def bounding_boxes(points: np.ndarray, radius: float | np.ndarray = 0.0) -> np.ndarray:
    """``(..., J, D)`` point sets -> ``(..., 2, D)`` their bounding boxes grown by ``radius``.

    A box is NaN when any of its points is: a region is observed only when all of it is.
    """
    boxes = inflate(np.stack([points.min(axis=-2), points.max(axis=-2)], axis=-2), radius)
    unseen = np.isnan(points).any(axis=(-1, -2))
    return np.where(unseen[..., None, None], np.nan, boxes)


def sphere_boxes(centres: np.ndarray, radius: float | np.ndarray) -> np.ndarray:
    """``(..., D)`` centres and radii -> ``(..., 2, D)`` bounding boxes of the spheres (circles)."""
    return bounding_boxes(centres[..., None, :], radius)


def segment_boxes(segments: np.ndarray, radius: float | np.ndarray = 0.0) -> np.ndarray:
    """``(..., 2, D)`` segments -> ``(..., 2, D)`` bounding boxes of the capsules of ``radius`` around them."""
    return bounding_boxes(segments, radius)


def box_separation(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``(..., D)`` signed separation per axis of two boxes: the gap (> 0) or the overlap depth (< 0)."""
    return np.maximum(a[..., 0, :] - b[..., 1, :], b[..., 0, :] - a[..., 1, :])


def box_gap(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``(...)`` Euclidean distance between two boxes: 0 when they touch or overlap."""
    return norm(np.maximum(box_separation(a, b), 0.0))


def point_box_distance(points: np.ndarray, boxes: np.ndarray) -> np.ndarray:
    """``(...)`` distance from points ``(..., D)`` to boxes ``(..., 2, D)``: 0 inside."""
    return box_gap(points[..., None, :].repeat(2, axis=-2), boxes)


# --- spheres --------------------------------------------------------------------------------------

def sphere_gap(a_centre: np.ndarray, a_radius: np.ndarray, b_centre: np.ndarray, b_radius: np.ndarray) -> np.ndarray:
    """``(...)`` signed distance between sphere surfaces: > 0 apart, < 0 overlapping."""
    return np.linalg.norm(a_centre - b_centre, axis=-1) - a_radius - b_radius


# --- segments -------------------------------------------------------------------------------------

def plane_coordinates(vectors: np.ndarray, space: Space) -> tuple[np.ndarray, np.ndarray]:
    """``(x, y)``, each ``(...)``: vectors ``(..., D)`` in the plane where orientation is judged.

    3D vectors are projected on the ground plane and seen from above; 2D vectors stay in the image,
    whose y axis may point down (``space.up == "-y"``: what looks counter-clockwise on screen is
    counter-clockwise here). In both, counter-clockwise (left) is positive, as in the standard plane.
    """
    if space.dims == 2:
        return vectors[..., 0], space.up_sign * vectors[..., 1]
    first, second = horizontal_axes(space)
    e1, e2 = np.eye(3)[first], np.eye(3)[second]
    sign = float(np.cross(e1, e2) @ up_vector(space))
    return vectors[..., first], sign * vectors[..., second]


def along_and_across(start: np.ndarray, direction: np.ndarray, points: np.ndarray, space: Space
                     ) -> tuple[np.ndarray, np.ndarray]:
    """Where points lie relative to oriented lines through ``start`` along ``direction``: ``(s, h)``.

    ``s`` ``(...)`` is the coordinate along the line (0 at ``start``), ``h`` ``(...)`` the signed
    perpendicular offset, positive to the left, both in the plane of :func:`plane_coordinates`.
    NaN where the direction has no extent in that plane.
    """
    dx, dy = plane_coordinates(direction, space)
    ox, oy = plane_coordinates(points - start, space)
    length = np.hypot(dx, dy)
    with np.errstate(invalid="ignore", divide="ignore"):
        scale = np.where(length > 1e-12, 1.0 / length, np.nan)
    return (dx * ox + dy * oy) * scale, (dx * oy - dy * ox) * scale


# --- oriented points ------------------------------------------------------------------------------

def facing(left: np.ndarray, right: np.ndarray, space: Space) -> np.ndarray:
    """``(..., D)`` unit facing direction of a body whose left and right markers (shoulders, hips) are given.

    The facing is horizontal and perpendicular to the right→left line: ``left_dir × up`` in a
    right-handed frame. In 2D (an image) a body's facing cannot be seen, so it is NaN.
    """
    if space.dims == 2:
        return np.full(left.shape, np.nan)
    across = unit(horizontal(left - right, space))
    return unit(np.cross(across, up_vector(space)))


def angle_between(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """``(...)`` angle in radians, 0..π, between direction vectors ``(..., D)`` (NaN if one is zero)."""
    with np.errstate(invalid="ignore", divide="ignore"):
        cos = np.einsum("...d,...d->...", u, v) / (norm(u) * norm(v))
    return np.arccos(np.clip(cos, -1.0, 1.0))


def signed_angle(u: np.ndarray, v: np.ndarray, space: Space) -> np.ndarray:
    """``(...)`` angle in radians, -π..π, from direction ``u`` to ``v``, counter-clockwise positive.

    Seen from above for 3D vectors (NaN for a vertical one), in the image for 2D ones; see
    :func:`plane_coordinates`.
    """
    ux, uy = plane_coordinates(u, space)
    vx, vy = plane_coordinates(v, space)
    angle = np.arctan2(ux * vy - uy * vx, ux * vx + uy * vy)
    flat = (np.hypot(ux, uy) <= 1e-12) | (np.hypot(vx, vy) <= 1e-12)
    return np.where(flat, np.nan, angle)


def heights(boxes: np.ndarray, space: Space) -> tuple[np.ndarray, np.ndarray]:
    """``(bottom, top)``, each ``(...)``: boxes ``(..., 2, D)`` as heights along the up direction (higher = larger)."""
    lo, hi = boxes[..., 0, space.up_axis], boxes[..., 1, space.up_axis]
    return (lo, hi) if space.up_sign > 0 else (-hi, -lo)


def quaternion_axes(quaternions: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``(..., 4)`` unit quaternions ``(w, x, y, z)`` -> the rotated local x and y axes, each ``(..., 3)``.

    An oriented object's local x axis is taken as its forward direction, its y axis as its side.
    """
    w, x, y, z = (quaternions[..., i] for i in range(4))
    forward = np.stack([1 - 2 * (y * y + z * z), 2 * (x * y + w * z), 2 * (x * z - w * y)], axis=-1)
    side = np.stack([2 * (x * y - w * z), 1 - 2 * (x * x + z * z), 2 * (y * z + w * x)], axis=-1)
    return forward, side


def quaternion_matrices(quaternions: np.ndarray) -> np.ndarray:
    """``(..., 4)`` unit quaternions ``(w, x, y, z)`` -> ``(..., 3, 3)`` rotation matrices (columns: the local axes)."""
    w, x, y, z = (quaternions[..., i] for i in range(4))
    rows = [[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]]
    return np.stack([np.stack(row, axis=-1) for row in rows], axis=-2)


def quaternion_product(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``(..., 4)`` Hamilton products ``a ⊗ b`` of quaternions ``(w, x, y, z)``: rotation ``b`` first, then ``a``."""
    aw, ax, ay, az = (a[..., i] for i in range(4))
    bw, bx, by, bz = (b[..., i] for i in range(4))
    return np.stack([aw * bw - ax * bx - ay * by - az * bz, aw * bx + ax * bw + ay * bz - az * by,
                     aw * by - ax * bz + ay * bw + az * bx, aw * bz + ax * by - ay * bx + az * bw], axis=-1)


def rotate(quaternions: np.ndarray, vectors: np.ndarray) -> np.ndarray:
    """``(..., 3)`` vectors ``(..., 3)`` rotated by unit quaternions ``(..., 4)`` ``(w, x, y, z)``."""
    return np.einsum("...ij,...j->...i", quaternion_matrices(quaternions), vectors)


def oriented_box_bounds(centres: np.ndarray, quaternions: np.ndarray, size: np.ndarray) -> np.ndarray:
    """``(..., 2, 3)`` axis-aligned bounds of boxes of side lengths ``(3,)`` along the axes of their bodies.

    ``centres`` ``(..., 3)``, ``quaternions`` ``(..., 4)``: the box turns with its body, so its
    world-axis extent along axis ``i`` is ``Σ_j |R_ij| size_j``. NaN where the pose is.
    """
    half = 0.5 * np.einsum("...ij,j->...i", np.abs(quaternion_matrices(quaternions)), np.asarray(size, float))
    return np.stack([centres - half, centres + half], axis=-2)


# --- polygons (shapely) ---------------------------------------------------------------------------

def box_polygons(boxes: np.ndarray) -> np.ndarray:
    """``(..., 2, 2)`` 2D boxes -> ``(...)`` shapely rectangles (None where a box is NaN)."""
    import shapely  # only where polygons are: a build of boxes never loads it
    lo, hi = boxes[..., 0, :], boxes[..., 1, :]
    polygons = np.asarray(shapely.box(lo[..., 0], lo[..., 1], hi[..., 0], hi[..., 1]), dtype=object)
    polygons[np.isnan(boxes).any(axis=(-1, -2))] = None
    return polygons


def hull_polygons(points: np.ndarray) -> np.ndarray:
    """``(N, J, 2)`` point sets (e.g. 2D skeleton joints) -> ``(N,)`` shapely convex hulls (None if any is NaN).

    Two points give a line segment (a limb's core), more a polygon.
    """
    import shapely  # only where polygons are: a build of boxes never loads it
    n, j = points.shape[:2]
    seen = ~np.isnan(points).any(axis=(1, 2))
    hulls = np.full(n, None, dtype=object)
    if seen.any():
        flat = points[seen].reshape(-1, 2)
        groups = np.repeat(np.arange(int(seen.sum())), j)
        hulls[seen] = shapely.convex_hull(shapely.multipoints(flat, indices=groups))
    return hulls


def footprint_polygons(boxes: np.ndarray, space: Space) -> np.ndarray:
    """``(..., 2, 3)`` 3D boxes -> ``(...)`` shapely rectangles of their footprints on the ground plane."""
    return box_polygons(boxes[..., list(horizontal_axes(space))])
