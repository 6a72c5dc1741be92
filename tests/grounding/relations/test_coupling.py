"""Kinematic coupling: a carried object is coupled to its hand whatever the boxes; things that merely move nearby are not."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from activitykg.grounding.geometry import box_gap
from activitykg.grounding.relations import coupling, motion, qtc
from activitykg.grounding.signals import local_fit

RATE = 60.0
T = np.arange(360) / RATE  # six seconds


def minimum_jerk(t: np.ndarray, t0: float, t1: float) -> np.ndarray:
    tau = np.clip((t - t0) / (t1 - t0), 0.0, 1.0)
    return tau**3 * (10 - 15 * tau + 6 * tau**2)


def couple(hand: np.ndarray, thing: np.ndarray, carry: float = 0.1) -> np.ndarray:
    """``(T,)`` coupled codes of a hand and a thing, from raw ``(T, 3)`` tracks, as grounding computes them."""
    points = np.stack([hand, thing], axis=1)
    position, velocity = local_fit(T, points, 0.5)
    moving = motion.moving(np.linalg.norm(velocity, axis=-1), 0.05, 0.02)
    pa, va, pb, vb = (x[:, None] for x in (position[:, 0], velocity[:, 0], position[:, 1], velocity[:, 1]))
    steady = qtc.stable(*qtc.closing_speeds(pa, va, pb, vb), 0.05, 0.02)
    boxes = np.stack([points - 0.05, points + 0.05], axis=2)  # 10 cm cubes around the tracked points
    adjacent = box_gap(boxes[:, 0], boxes[:, 1])[:, None] <= 0.05
    return coupling.coupled(steady, adjacent, moving[:, :1], moving[:, 1:], pa, pb, carry)[:, 0]


def carried_scene(offset: np.ndarray, turn: float) -> tuple[np.ndarray, np.ndarray]:
    """A hand that reaches the object (1–2 s), grasps it, carries it 30 cm up and across while turning
    (2.5–4 s), and leaves it (4.5–5.5 s); the object rides at a fixed offset in the hand's frame."""
    rest, grasp = np.array([0.0, -0.4, 0.8]), np.array([0.0, 0.0, 0.8]) - offset
    goal = grasp + np.array([0.2, 0.1, 0.2])
    reach = minimum_jerk(T, 1.0, 2.0)[:, None]
    carry = minimum_jerk(T, 2.5, 4.0)[:, None]
    leave = minimum_jerk(T, 4.5, 5.5)[:, None]
    hand = rest + reach * (grasp - rest) + carry * (goal - grasp) + leave * (rest - goal)
    angle = turn * minimum_jerk(T, 2.5, 4.0)
    c, s = np.cos(angle), np.sin(angle)
    held = np.stack([c * offset[0] - s * offset[1], s * offset[0] + c * offset[1], np.full_like(c, offset[2])], axis=1)
    thing = np.where((T < 4.3)[:, None], hand + held, (goal + held[-1]))
    thing[T < 2.3] = grasp + offset
    return hand, thing


@settings(max_examples=25, deadline=None)
@given(st.floats(0.06, 0.14), st.floats(-np.pi / 2, np.pi / 2), st.floats(0.0, 2 * np.pi))
def test_an_object_carried_at_a_fixed_offset_is_coupled_while_it_travels(distance, turn, bearing):
    offset = distance * np.array([np.cos(bearing), np.sin(bearing), 0.0])
    hand, thing = carried_scene(offset, turn)
    codes = couple(hand, thing)
    carrying = (T > 2.6) & (T < 3.9)
    assert (codes[carrying] == 1).all()
    assert (codes[(T < 1.5) | (T > 5.2)] == 0).all()  # not while the hand reaches or after it has left


def test_a_hand_moving_past_a_still_object_or_a_jittering_one_is_not_coupled():
    rng = np.random.default_rng(0)
    hand, _ = carried_scene(np.array([0.1, 0.0, 0.0]), 0.0)
    still = np.repeat(np.array([[0.05, 0.0, 0.8]]), len(T), axis=0)
    assert (couple(hand, still) == 0).all()
    # A bowl a stirring hand jostles: it wanders 3 cm beside the hand, at a steady distance.
    jostled = hand + np.array([0.08, 0.0, 0.0])
    jostled = hand[:1] + 0.1 * (jostled - hand[:1]) + rng.normal(0.0, 0.001, hand.shape)
    assert (couple(hand, jostled) == 0).all()


def test_travelled_is_the_farthest_distance_from_each_runs_start():
    rng = np.random.default_rng(1)
    positions = rng.normal(0.0, 1.0, (50, 3))
    positions[7] = np.nan
    first, last = np.array([0, 5, 30]), np.array([4, 12, 49])
    expected = [np.nanmax(np.linalg.norm(positions[a:b + 1] - positions[a], axis=1)) for a, b in zip(first, last, strict=True)]
    assert np.allclose(coupling.travelled(positions, first, last), expected)
    assert coupling.travelled(positions, first[:0], last[:0]).shape == (0,)
