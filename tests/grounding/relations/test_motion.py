"""Motion relations on trajectories with known answers: moving, up/down, growing, curved, cyclic, rotating, pairs."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from activitykg.families import UNKNOWN, family
from activitykg.grounding.fluents import Runs
from activitykg.grounding.geometry import unit
from activitykg.grounding.recording import Space
from activitykg.grounding.relations import motion, pair_motion, qtc, transitions
from activitykg.grounding.relations.codes import converse
from activitykg.grounding.signals import derivative, local_fit, settle, split_at_pauses

RATE = 30.0
T = np.arange(90) / RATE  # three seconds
WORLD = Space(3, "m", "+z", "world")
CAMERA = Space(3, "m", "-y", "camera")
RCC8, QTCB = family("rcc8"), family("qtcb")


def track(*columns: np.ndarray) -> np.ndarray:
    """``(T, 1, D)`` a single entity's track from per-axis functions of time."""
    return np.stack(columns, axis=-1)[:, None, :]


def test_velocity_is_exact_on_lines_and_handles_dropped_frames_and_nan():
    times = np.delete(T, [10, 11, 40])  # dropped frames: the times say so
    x = track(0.3 * times, -0.1 * times, np.full_like(times, 1.0))
    value, slope = local_fit(times, x, 0.5)
    assert np.allclose(slope[:, 0], [0.3, -0.1, 0.0]) and np.allclose(value, x)
    x[20] = np.nan
    v = derivative(times, x, 0.5)
    assert np.isnan(v[20]).all() and np.isfinite(v[19]).all() and np.isfinite(v[21]).all()


def test_moving_and_stationary_with_hysteresis():
    speed = np.array([0.0, 0.03, 0.08, 0.06, 0.04, 0.02, 0.05, 0.08])[:, None]
    codes = motion.moving(speed, 0.05, 0.02)[:, 0]
    assert codes.tolist() == [0, 0, 1, 1, 1, 0, 0, 1]
    assert motion.moving(np.array([[np.nan]]), 0.05)[0, 0] == UNKNOWN


@pytest.mark.parametrize("space", [WORLD, CAMERA])
def test_moving_up_and_down_follow_the_up_axis(space):
    up = np.zeros(3)
    up[space.up_axis] = space.up_sign
    rising = 0.2 * T[:, None] * up
    v = derivative(T, rising[:, None, :], 0.5)
    speed_up = motion.vertical_speed(v, space)
    assert np.allclose(speed_up, 0.2)
    assert motion.above_threshold(speed_up, 0.05, 0.02).all() and not motion.above_threshold(-speed_up, 0.05).any()


def test_growing_and_shrinking():
    extent = np.exp(np.concatenate([np.zeros(30), 0.8 * (T[:30]), np.full(30, 0.8 * T[29])]))[:, None]
    codes = motion.growth(T, extent, 0.3, 0.4, 0.1)[:, 0]
    assert (codes[35:55] == 2).all() and (codes[:20] == 1).all() and (codes[-20:] == 1).all()
    assert (motion.growth(T, extent[::-1], 0.3, 0.4, 0.1)[35:55] == 0).all()


def test_curved_and_cyclic_paths():
    angle = 2 * np.pi * T  # one turn per second on a 10 cm circle: stirring
    circle = track(0.1 * np.cos(angle), 0.1 * np.sin(angle), np.zeros_like(T))
    line = track(0.3 * T, np.zeros_like(T), np.zeros_like(T))
    for path, bent in ((circle, True), (line, False)):
        position, velocity = local_fit(T, path, 0.2)
        moving = motion.moving(np.linalg.norm(velocity, axis=-1), 0.05)
        curved = motion.curved(T, velocity, moving, 0.2, np.radians(90))
        cyclic = motion.cyclic(T, position, moving, 1.0, 2.5, 0.05)
        assert curved[10:-10].all() == bent and cyclic[20:-20].all() == bent
        assert curved[10:-10].any() == bent and cyclic[20:-20].any() == bent


def test_rotating_left_and_right_about_the_up_axis_and_roll():
    yaw = np.radians(90) * T  # turning left at 90°/s
    forward = track(np.cos(yaw), np.sin(yaw), np.zeros_like(T))
    side = track(-np.sin(yaw), np.cos(yaw), np.zeros_like(T))
    omega = np.cross(forward, derivative(T, forward, 0.3))
    r = motion.rotations(T, forward, side, omega, WORLD, 0.3, np.radians(45), np.radians(15))
    assert r["rotating-left"][5:-5].all() and not r["rotating-right"].any()
    assert not r["rotating-up"].any() and not r["rotating-clockwise"].any()
    roll_side = track(np.zeros_like(T), np.cos(yaw), np.sin(yaw))  # rolling about a fixed +x forward
    fixed = track(np.ones_like(T), np.zeros_like(T), np.zeros_like(T))
    spin = 0.5 * (np.cross(roll_side, derivative(T, roll_side, 0.3))
                  + np.cross(np.cross(fixed, roll_side), derivative(T, np.cross(fixed, roll_side), 0.3)))
    rolled = motion.rotations(T, fixed, roll_side, spin, WORLD, 0.3, np.radians(45))
    assert rolled["rotating-clockwise"][5:-5].all() and not rolled["rotating-left"].any()
    no_side = motion.rotations(T, fixed, np.full_like(fixed, np.nan), spin, WORLD, 0.3, np.radians(45))
    assert (no_side["rotating-clockwise"] == UNKNOWN).all()  # roll cannot be seen without a side direction


def test_qtc_b_of_a_hand_reaching_a_still_cup():
    hand = track(0.4 * T, np.zeros_like(T), np.zeros_like(T))
    cup = track(np.full_like(T, 2.0), np.zeros_like(T), np.zeros_like(T))
    v_hand, v_cup = derivative(T, hand, 0.3), derivative(T, cup, 0.3)
    codes = qtc.qtcb(hand, v_hand, cup, v_cup, 0.05, 0.02)
    assert {QTCB.symbols[c] for c in codes[:, 0]} == {"-0"}
    assert np.array_equal(qtc.qtcb(cup, v_cup, hand, v_hand, 0.05, 0.02), converse(codes, QTCB))
    assert qtc.stable(*qtc.closing_speeds(hand, v_hand, cup, v_cup), 0.05)[:, 0].sum() == 0
    assert qtc.stable(*qtc.closing_speeds(cup, v_cup, cup + 1.0, v_cup), 0.05)[:, 0].all()


@settings(max_examples=50)
@given(st.lists(st.floats(-1, 1), min_size=12, max_size=12))
def test_qtc_converse_by_relabelling(values):
    pa, va, pb, vb = (np.array(values[i:i + 3])[None, :] for i in range(0, 12, 3))
    if np.linalg.norm(pa - pb) < 1e-3:
        return
    assert np.array_equal(qtc.qtcb(pb, vb, pa, va, 0.1), converse(qtc.qtcb(pa, va, pb, vb, 0.1), QTCB))


def test_parallel_together_and_attached():
    v = np.array([[[0.2, 0.0, 0.0]], [[0.2, 0.0, 0.0]], [[0.0, 0.0, 0.0]]])
    w = np.array([[[0.2, 0.01, 0.0]], [[0.1, 0.1, 0.0]], [[0.0, 0.0, 0.0]]])
    moving_v = np.array([[1], [1], [0]], dtype=np.int8)
    moving_w = np.array([[1], [1], [0]], dtype=np.int8)
    assert pair_motion.parallel(v, w, moving_v, moving_w, np.radians(20))[:, 0].tolist() == [1, 0, 0]
    together = pair_motion.moving_together(v, w, moving_v, moving_w, 0.08)
    assert together[:, 0].tolist() == [1, 0, 0]
    contact = np.array([[1], [1], [1]], dtype=np.int8)
    assert pair_motion.attached(together, contact)[:, 0].tolist() == [1, 0, 0]
    assert pair_motion.attached(together, np.array([[UNKNOWN]] * 3, np.int8))[0, 0] == UNKNOWN


def test_passing_in_front_of_and_behind_seen_from_the_camera():
    observer = np.zeros((len(T), 3))
    across = track(-0.6 + 0.4 * T, np.zeros_like(T), np.full_like(T, 1.0))  # crosses the line of sight at 1 m
    far = track(np.zeros_like(T), np.zeros_like(T), np.full_like(T, 2.0))   # a still object 2 m away
    still = np.zeros_like(across)
    radius = np.full((len(T), 1), 0.05)
    front, behind = pair_motion.passing(observer, across, derivative(T, across, 0.3), radius, far, still, radius, 0.05)
    crossing = np.flatnonzero(front[:, 0])
    assert len(crossing) and T[crossing].min() < 1.5 < T[crossing].max() and not behind.any()
    front_back, behind_back = pair_motion.passing(observer, far, still, radius, across, derivative(T, across, 0.3),
                                                  radius, 0.05)
    assert not front_back.any() and behind_back.any()


def test_merging_splitting_and_moving_into_out_of_from_rcc8_codes():
    dc, ec, po, tpp, ntpp = (RCC8.code(s) for s in ("dc", "ec", "po", "tpp", "ntpp"))
    codes = np.array([dc] * 6 + [ec] * 3 + [po] * 4 + [tpp] * 2 + [ntpp] * 5 + [po] * 3 + [ec] * 2 + [dc] * 6,
                     dtype=np.int8)[:, None]
    times = np.arange(len(codes)) / RATE
    merging, splitting = transitions.merging_splitting(codes, times, 0.1)
    assert np.flatnonzero(merging[:, 0]).tolist() == [3, 4, 5, 6]  # 0.1 s before contact up to its first frame
    assert np.flatnonzero(splitting[:, 0]).tolist() == [24, 25, 26, 27]  # from its last frame to 0.1 s after
    into, out_of = transitions.moving_into_out_of(codes)
    assert np.flatnonzero(into[:, 0]).tolist() == [9, 10, 11, 12, 13]
    assert np.flatnonzero(out_of[:, 0]).tolist() == [19, 20, 21, 22]
    unknown = np.full_like(codes, UNKNOWN)
    assert (transitions.merging_splitting(unknown, times, 0.1)[0] == UNKNOWN).all()


def test_unit_of_zero_is_nan():
    assert np.isnan(unit(np.zeros(3))).all()


def _minimum_jerk_speed(times: np.ndarray, start: float, duration: float, distance: float) -> np.ndarray:
    tau = np.clip((times - start) / duration, 0.0, 1.0)
    return distance / duration * 30.0 * tau**2 * (1.0 - tau) ** 2


def test_settled_movements_begin_and_end_where_the_speed_does_not_where_it_crosses_the_threshold():
    times = np.arange(120) / RATE
    speed = _minimum_jerk_speed(times, 1.0, 1.0, 0.2)[:, None]  # 0.2 m in one second, from 1 s to 2 s
    found = motion.moving(speed, 0.12, 0.02)  # a noisy recording's raised threshold: found late, left early
    settled = settle(found, 1, 0, speed, times, 0.2, 0.25, 0.2, shrink=True)
    begin, end = times[np.flatnonzero(found[:, 0] == 1)[[0, -1]]]
    assert begin >= 1.15 and end <= 1.85
    begin, end = times[np.flatnonzero(settled[:, 0] == 1)[[0, -1]]]
    assert abs(begin - 1.0) <= 0.1 and abs(end - 2.0) <= 0.1
    # A run grows only into rest frames, and keeps the boundary where its tangent meets zero inside it.
    blocked = np.where(times < 1.1, UNKNOWN, found[:, 0]).astype(np.int8)[:, None]
    assert (settle(blocked, 1, 0, speed, times, 0.2, 0.25, 0.2)[times < 1.1] == UNKNOWN).all()


def test_a_lift_and_the_carrying_after_it_are_two_movements_where_the_speed_dips_between_them():
    times = np.arange(120) / RATE
    speed = (_minimum_jerk_speed(times, 0.5, 0.5, 0.12) + _minimum_jerk_speed(times, 0.9, 1.5, 0.3))[:, None]
    speed = speed + 0.03  # the floor noise gives a still entity's smoothed speed
    found = motion.moving(speed, 0.05, 0.02)
    assert len(Runs.of(found).code[Runs.of(found).code == 1]) == 1  # one run: the dip stays above the threshold
    cut = split_at_pauses(found, speed, motion.PAUSE_RATIO)
    runs = Runs.of(cut)
    ends = times[runs.last[runs.code == 1]]
    assert len(ends) == 2 and abs(ends[0] - 1.0) <= 0.1
    steady = 0.2 + 0.02 * np.sin(times * 20.0)[:, None]  # a steady movement's wobble is no pause
    assert (split_at_pauses(np.ones_like(found), steady, motion.PAUSE_RATIO) == 1).all()
