"""Each recording's own noise sets its contact and motion tolerances; what its boxes are is measured, not assumed."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from activitykg.grounding.abstraction import abstract
from activitykg.grounding.calibration import calibrate, face_noise, slope_noise
from activitykg.grounding.config import GroundingConfig
from activitykg.grounding.geometry import quaternion_axes, rotate
from activitykg.grounding.histories import EntityHistory, Histories
from activitykg.grounding.recording import Kind, Space
from activitykg.grounding.scenes import pass_the_cup
from activitykg.grounding.signals import local_fit

WORLD = Space(3, "m", "+z", "world")
T = np.arange(300) / 30.0


def still_boxes(noise: float, seed: int, fixed: bool) -> Histories:
    """Three objects at rest whose boxes jitter by ``noise`` (faces each on their own, or the whole box)."""
    rng = np.random.default_rng(seed)
    entities = []
    for i in range(3):
        centre = rng.uniform(-0.5, 0.5, 3)
        size = rng.uniform(0.05, 0.3, 3)
        box = np.repeat(np.stack([centre - size / 2, centre + size / 2])[None], len(T), axis=0)
        shake = rng.normal(0.0, noise, (len(T), 1, 3)) if fixed else rng.normal(0.0, noise, (len(T), 2, 3))
        box = box + shake
        entities.append(EntityHistory(f"o{i}", Kind.OBJECT, "object", None, box, box.mean(axis=1)))
    return Histories.stack(entities, T, np.arange(len(T)), WORLD)


@settings(max_examples=20, deadline=None)
@given(st.floats(0.001, 0.03), st.integers(0, 2**32 - 1))
def test_the_noise_of_boxes_at_rest_is_measured_and_widens_touching(noise, seed):
    h = still_boxes(noise, seed, fixed=False)
    config = GroundingConfig()
    measured = face_noise(h, config.motion.smoothing, 0.03)
    # The residual of a 15-frame line fit keeps about 93 % of the noise's standard deviation.
    assert 0.75 * noise < measured < 1.1 * noise
    calibration = calibrate(h, config)
    expected = max(config.topology.touch_tolerance, config.topology.noise_multiple * math.sqrt(2) * measured)
    assert calibration.touch == pytest.approx(expected)
    assert calibration.release - calibration.touch == pytest.approx(
        config.topology.release_tolerance - config.topology.touch_tolerance)
    assert calibration.fixed == (False, False, False)


def test_a_quiet_recording_keeps_the_configured_tolerances_a_noisy_one_raises_the_speed():
    config = GroundingConfig()
    quiet = calibrate(still_boxes(0.0005, 1, fixed=True), config)
    assert (quiet.touch, quiet.speed) == (config.topology.touch_tolerance, config.motion.speed)
    assert quiet.fixed == (True, True, True) and quiet.shows_tilt == (False, False, False)
    noisy = calibrate(still_boxes(0.03, 1, fixed=True), config)
    # A still entity's smoothed speed keeps noise_multiple standard deviations below the still threshold.
    slope = noisy.noise * slope_noise(T, config.motion.smoothing)
    still = noisy.speed - config.motion.speed_hysteresis
    assert still == pytest.approx(config.motion.noise_multiple * math.sqrt(3) * slope) and still > 0.03


def test_slope_noise_is_that_of_the_smoothing_fit():
    rng = np.random.default_rng(3)
    samples = rng.normal(0.0, 1.0, (len(T), 2000))
    _, slope = local_fit(T, samples, 0.5)
    assert np.std(slope[20:-20]) == pytest.approx(slope_noise(T, 0.5), rel=0.05)


def test_the_generated_scene_shows_its_noise():
    config = GroundingConfig()
    clean = calibrate(abstract(pass_the_cup(0), config), config)
    noisy = calibrate(abstract(pass_the_cup(0, noise=0.02), config), config)
    assert clean.noise < 0.001 and clean.touch == config.topology.touch_tolerance
    assert 0.012 < noisy.noise < 0.025 and noisy.touch > clean.touch and noisy.speed > clean.speed


def test_a_declared_extent_turned_with_a_tracked_orientation_is_a_fixed_box():
    """A rigid body's box turns with it, so its axis-aligned bounds change size, yet its faces are no surfaces."""
    angle = np.linspace(0.0, np.pi / 2, len(T))
    quaternions = np.stack([np.cos(angle / 2), 0 * angle, 0 * angle, np.sin(angle / 2)], axis=-1)  # about z
    forward, side = quaternion_axes(quaternions)
    half = np.array([0.1, 0.02, 0.05])
    corners = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)]) * half
    turned = rotate(quaternions[:, None], np.broadcast_to(corners, (len(T), 8, 3)))
    box = np.stack([turned.min(axis=1), turned.max(axis=1)], axis=1)
    body = EntityHistory("body", Kind.OBJECT, "bottle", None, box, np.zeros((len(T), 3)), forward, side)
    segmented = EntityHistory("segmented", Kind.OBJECT, "bowl", None, box, np.zeros((len(T), 3)))
    found = calibrate(Histories.stack([body, segmented], T, np.arange(len(T)), WORLD), GroundingConfig())
    assert found.fixed == (True, False)
