"""How near counts as touching in one recording: contact tolerances from its own noise and from what its boxes are.

One touch tolerance does not fit every sensor: an RGB-D camera's segmented boxes jitter by
millimetres from frame to frame, a motion-capture system's by hundredths of a millimetre, and a
generated scene's by whatever noise it was given. So each recording is measured before its
relations are grounded (:func:`calibrate`):

- **noise**: the robust standard deviation (1.4826 × the median absolute deviation) of the box
  faces of the entities at rest — their residual from the smoothing fit of
  :func:`activitykg.grounding.signals.local_fit`, over the frames in which the entity's smoothed speed
  is below the stationary threshold;
- **boxes**: how many entities have segmented extents (boxes whose size changes with what the
  sensor sees) and how many fixed-size boxes around a tracked centre
  (:func:`activitykg.grounding.readers.inference.fixed_boxes`), or a declared extent turned with a
  tracked orientation (a motion-capture body read with a bodies file).

Where the noise sets the touch tolerance (it is more than the configured one), a box's faces jitter
from frame to frame by as much as things touch within: a cup standing on a table would be lifted
off it and put back every few frames. Such a recording's pair relations are decided on its boxes
smoothed by the local line fits that smooth its positions (``smooth_boxes``), which keep a
movement's timing (a line fit follows a steady movement exactly) and cut the jitter to a quarter;
the tolerances stay those of the raw noise. A recording whose noise is below the configured
tolerance (the KIT takes, by a factor of three) keeps its boxes as they are.

The gap between two boxes carries the noise of two faces, so touching allows for
``topology.noise_multiple`` standard deviations of it: the touch tolerance is the larger of the
configured ``topology.touch_tolerance`` (the least gap that counts as touching whatever the
noise) and ``noise_multiple × √2 × noise``; release keeps the configured hysteresis band above
it. Likewise the noise gives a still entity a smoothed velocity (:func:`slope_noise`): the speed
above which things move is raised, where it must be, so that a still entity's noise keeps its
``motion.noise_multiple`` standard deviations below the still threshold, and so is the speed
towards or away from another entity at which nearing and receding start (a still entity's
velocity along one direction). The :class:`Calibration`
is written into the recording's metadata in the knowledge graph, so a user sees which tolerances
a recording was grounded with, and why.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from activitykg.grounding.config import GroundingConfig
from activitykg.grounding.histories import Histories
from activitykg.grounding.readers.inference import fixed_boxes
from activitykg.grounding.signals import frame_period, local_fit, window_frames

#: Converts a median absolute deviation into the standard deviation of normally distributed noise.
MAD_TO_SIGMA = 1.4826


@dataclass(frozen=True)
class Calibration:
    """A recording's measured noise and box kinds, and the contact tolerances they give (recording units)."""

    #: Robust standard deviation of box faces of entities at rest (NaN when no entity rests).
    noise: float
    #: Per entity of the histories (in their order): True for a fixed-size box around a tracked centre,
    #: False for segmented extents.
    fixed: tuple[bool, ...]
    #: Per entity: whether the recording can show it tilt — its upright axis is tracked (an orientation),
    #: or its box is a segmented extent whose height changes as it tips.
    shows_tilt: tuple[bool, ...]
    #: Gap up to which regions touch, and beyond which touching regions are apart again.
    touch: float
    release: float
    #: Speed above which an entity moves (with the configured hysteresis below it): the configured one, or
    #: more where the noise makes still things seem to move that fast.
    speed: float
    #: Speed towards or away from another entity at which nearing or receding starts (with the configured hysteresis
    #: below it): the configured one, or more where the noise of a still entity's velocity along one direction (the
    #: slope noise of one axis) would come within ``motion.noise_multiple`` standard deviations of the threshold
    #: below which nearing and receding end.
    approach: float = 0.0
    #: Whether the boxes' noise is what sets the touch tolerance (it is more than the configured one): then their
    #: gaps jitter by as much as things touch within, and the pair relations are decided on the boxes smoothed
    #: like the positions (the local line fits of ``motion.smoothing``), whose faces jitter by a quarter of that.
    smooth_boxes: bool = False

    def box_kind(self, i: int) -> str:
        """``"fixed"`` or ``"segmented"``: what the boxes of the histories' entity ``i`` are."""
        return "fixed" if self.fixed[i] else "segmented"


def face_noise(h: Histories, smoothing: float, still_speed: float) -> float:
    """Robust standard deviation of the box faces of entities at rest (recording units; NaN when none rests).

    ``still_speed`` is the smoothed speed below which an entity counts as at rest.
    """
    residuals = []
    for entities in h.entity_blocks(2 * h.space.dims):  # a block at a time: residuals, not whole-hour temporaries
        faces = h.boxes[:, entities].reshape(h.n_frames, entities.stop - entities.start, -1)
        fitted, _ = local_fit(h.times, faces, smoothing)
        _, velocity = local_fit(h.times, h.points[:, entities], smoothing)
        residual = (faces - fitted)[np.linalg.norm(velocity, axis=-1) < still_speed]
        residuals.append(residual[np.isfinite(residual)])
    residual = np.concatenate(residuals) if residuals else np.empty(0)
    if not len(residual):
        return float("nan")
    return float(MAD_TO_SIGMA * np.median(np.abs(residual - np.median(residual))))


def calibrate(h: Histories, config: GroundingConfig, scale: float = 1.0) -> Calibration:
    """The :class:`Calibration` of a recording's histories; ``scale`` is recording units per metre."""
    t, m = config.topology, config.motion
    noise = face_noise(h, m.smoothing, (m.speed - m.speed_hysteresis) * scale)
    # A box turned with a tracked orientation (a pose and a declared extent: a motion-capture rigid body) is
    # no surface either, though its axis-aligned bounds change as the body turns; a skeleton's parts, also
    # oriented, have outlines of tracked joints instead.
    posed = np.isfinite(h.side).all(axis=-1).any(axis=0) & ~h.has_outline(np.arange(h.n_entities))
    fixed = tuple(bool(posed[i]) or fixed_boxes(h.boxes[:, i]) for i in range(h.n_entities))
    upright = np.isfinite(h.upright).all(axis=-1).any(axis=0)
    shows_tilt = tuple(bool(upright[i]) or not fixed[i] for i in range(h.n_entities))
    noise = noise if math.isfinite(noise) else 0.0
    noisy_gap = t.noise_multiple * math.sqrt(2.0) * noise
    touch = max(t.touch_tolerance * scale, noisy_gap)
    # The still threshold (speed minus its hysteresis) stays above the speed noise gives a still entity (the
    # slope noise of three axes).
    slope = noise * slope_noise(h.times, m.smoothing)
    speed = max(m.speed * scale, m.noise_multiple * math.sqrt(3.0) * slope + m.speed_hysteresis * scale)
    approach = max(m.approach_speed * scale, m.noise_multiple * slope + m.approach_hysteresis * scale)
    release = touch + (t.release_tolerance - t.touch_tolerance) * scale
    return Calibration(float(noise), fixed, shows_tilt, touch, release, speed, approach,
                       noisy_gap > t.touch_tolerance * scale)


def slope_noise(times: np.ndarray, smoothing: float) -> float:
    """Standard deviation of a smoothing fit's slope (per second) for unit noise on the positions.

    The least-squares slope over ``n`` frames ``dt`` apart has variance ``12 / (n (n² − 1) dt²)`` times
    the positions' variance (:func:`activitykg.grounding.signals.local_fit` fits ``n = 2·half + 1``).
    """
    if len(times) < 2:
        return 0.0
    n = 2 * window_frames(times, smoothing) + 1
    return math.sqrt(12.0 / (n * (n * n - 1))) / frame_period(times)
