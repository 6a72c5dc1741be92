"""Motion of one entity, from its velocity, extent and orientation over time (Fig. 3's dynamics).

Every function returns ``(T, N)`` int8: 1 where the relation holds, 0 where it does not,
UNKNOWN where the input is NaN; thresholds have hysteresis along axis 0 (time). Speeds are
recording units per second, angular rates radians per second, growth rates 1/s (relative).

- moving / stationary: speed above / below ``speed`` (with ``margin``);
- moving up / down: the velocity's component along ``Space.up``;
- growing / shrinking (overall, vertically, horizontally): the rate of change of the log of the
  extent (volume, height, footprint area);
- curved: moving, with the direction of motion turning faster than ``turning_rate``;
- cyclic: moving, along a path ``ratio`` times longer than the net displacement over a window;
- rotating left / right (yaw about up), up / down (pitch of the facing), clockwise /
  counter-clockwise (roll about the facing, as seen from behind the entity: its own view);
- tilted: the angle between the entity's upright axis (its orientation applied to the axis that
  points up when it stands upright) and the world's up beyond a tilt angle, with hysteresis.
"""

from __future__ import annotations

import numpy as np

from activitykg.families import UNKNOWN
from activitykg.grounding.geometry import angle_between, unit, up_vector
from activitykg.grounding.recording import Space
from activitykg.grounding.signals import derivative, hysteresis, quantise, window_frames

#: Where a movement's rate falls below this fraction of its peaks on both sides, one movement has ended and the next
#: begun (a lift and the carrying after it): movements are segmented at such speed minima. A half is far below any
#: wobble of a steady movement's smoothed speed and far above the dip between two separate movements.
PAUSE_RATIO = 0.5


def above_threshold(values: np.ndarray, threshold: float, margin: float = 0.0) -> np.ndarray:
    """``(T, ...)`` int8 1 where values reach ``threshold + margin``, until they fall below ``threshold - margin``."""
    return hysteresis(values, threshold - margin, threshold + margin)


def moving(speed: np.ndarray, threshold: float, margin: float = 0.0) -> np.ndarray:
    """``(T, N)`` int8: 1 moving, 0 stationary (speed ``(T, N)`` against ``threshold`` ± ``margin``)."""
    return above_threshold(speed, threshold, margin)


def vertical_speed(velocity: np.ndarray, space: Space) -> np.ndarray:
    """``(T, N)`` speed upwards (negative: downwards) of velocities ``(T, N, D)``."""
    return velocity @ up_vector(space)


def growth(times: np.ndarray, extent: np.ndarray, smoothing: float, rate: float, margin: float = 0.0) -> np.ndarray:
    """``(T, N)`` int8: 0 shrinking, 1 steady, 2 growing, from an extent measure ``(T, N)`` (volume, height, area)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        log_extent = np.where(extent > 0, np.log(extent), np.nan)
    rates = derivative(times, log_extent, smoothing)
    return quantise(rates, (-rate, rate), margin)


def turning_rate(times: np.ndarray, velocity: np.ndarray, smoothing: float) -> np.ndarray:
    """``(T, N)`` radians per second at which the direction of motion turns: ``|v × a| / |v|²``."""
    acceleration = derivative(times, velocity, smoothing)
    if velocity.shape[-1] == 2:
        cross = np.abs(velocity[..., 0] * acceleration[..., 1] - velocity[..., 1] * acceleration[..., 0])
    else:
        cross = np.linalg.norm(np.cross(velocity, acceleration), axis=-1)
    with np.errstate(invalid="ignore", divide="ignore"):
        return cross / np.einsum("...d,...d->...", velocity, velocity)


def curved(times: np.ndarray, velocity: np.ndarray, moving_codes: np.ndarray, smoothing: float,
           rate: float) -> np.ndarray:
    """``(T, N)`` int8 1 where a moving entity's path turns faster than ``rate`` radians per second."""
    turning = turning_rate(times, velocity, smoothing)
    bent = (moving_codes == 1) & (turning > rate)
    return np.where(moving_codes == UNKNOWN, np.int8(UNKNOWN), bent).astype(np.int8)


def path_ratio(times: np.ndarray, positions: np.ndarray, window: float) -> tuple[np.ndarray, np.ndarray]:
    """``(path, displacement)`` ``(T, N)`` over a centred window of ``window`` seconds of positions ``(T, N, D)``."""
    half = window_frames(times, window)
    steps = np.linalg.norm(np.diff(positions, axis=0), axis=-1)
    walked = np.concatenate([np.zeros((1, *steps.shape[1:])), np.cumsum(np.nan_to_num(steps), axis=0)])
    t = np.arange(len(times))
    lo, hi = np.maximum(t - half, 0), np.minimum(t + half, len(times) - 1)
    path = walked[hi] - walked[lo]
    displacement = np.linalg.norm(positions[hi] - positions[lo], axis=-1)
    return path, displacement


def cyclic(times: np.ndarray, positions: np.ndarray, moving_codes: np.ndarray, window: float, ratio: float,
           min_path: float) -> np.ndarray:
    """``(T, N)`` int8 1 where a moving entity's path over ``window`` s is ``ratio`` × longer than its displacement.

    ``positions`` should be smoothed; ``min_path`` (units) keeps jitter of a still entity out.
    """
    path, displacement = path_ratio(times, positions, window)
    loops = (moving_codes == 1) & (path >= min_path) & (path > ratio * displacement)
    return np.where(moving_codes == UNKNOWN, np.int8(UNKNOWN), loops).astype(np.int8)


def rotations(times: np.ndarray, forward: np.ndarray, side: np.ndarray, angular_velocity: np.ndarray, space: Space,
              smoothing: float, rate: float, margin: float = 0.0) -> dict[str, np.ndarray]:
    """The rotating-* relations ``(T, N)`` int8 of oriented entities, by catalogue symbol.

    ``forward``/``side`` are ``(T, N, D)`` (side NaN where the roll cannot be seen, e.g. a limb),
    ``angular_velocity`` ``(T, N, 3)`` (``(T, N)`` in 2D) from :func:`activitykg.grounding.functions.rotation`.
    In 2D only clockwise / counter-clockwise (in the image) are defined.
    """
    if space.dims == 2:
        ccw = space.up_sign * angular_velocity  # y down mirrors the image
        return {"rotating-counter-clockwise": above_threshold(ccw, rate, margin),
                "rotating-clockwise": above_threshold(-ccw, rate, margin)}
    yaw = angular_velocity @ up_vector(space)
    elevation = np.arcsin(np.clip(unit(forward) @ up_vector(space), -1.0, 1.0))
    pitch = derivative(times, elevation, smoothing)
    roll = np.einsum("...d,...d->...", angular_velocity, unit(forward))
    roll = np.where(np.isnan(side).any(axis=-1), np.nan, roll)
    return {
        "rotating-left": above_threshold(yaw, rate, margin), "rotating-right": above_threshold(-yaw, rate, margin),
        "rotating-up": above_threshold(pitch, rate, margin), "rotating-down": above_threshold(-pitch, rate, margin),
        "rotating-clockwise": above_threshold(roll, rate, margin),
        "rotating-counter-clockwise": above_threshold(-roll, rate, margin),
    }


def tilt(upright: np.ndarray, space: Space) -> np.ndarray:
    """``(T, N)`` radians between upright axes ``(T, N, 3)`` (in the world frame) and the world's up; NaN unknown."""
    return angle_between(upright, np.broadcast_to(up_vector(space), upright.shape))


def tilted(upright: np.ndarray, space: Space, angle: float, margin: float = 0.0) -> np.ndarray:
    """``(T, N)`` int8 1 where the tilt exceeds ``angle + margin`` radians, until it falls below ``angle - margin``."""
    return above_threshold(tilt(upright, space), angle, margin)
