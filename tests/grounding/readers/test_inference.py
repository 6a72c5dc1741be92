"""What readers infer from coordinates: millimetres from the box sizes, the up axis from how things move, fixed boxes."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from activitykg.grounding.readers.inference import MILLIMETRE_SIDE, fixed_boxes, units_of, up_axis
from activitykg.grounding.recording import AXES


@settings(max_examples=50, deadline=None)
@given(st.floats(0.01, 1.0), st.floats(0.3, 3.0), st.integers(0, 2**32 - 1))
def test_a_scene_in_metres_reads_as_metres_and_the_same_scene_in_millimetres_as_millimetres(side, spread, seed):
    rng = np.random.default_rng(seed)
    centres = rng.uniform(-spread, spread, (40, 5, 3))
    sizes = side * rng.uniform(0.5, 1.0, (1, 5, 3))
    boxes = np.stack([centres - sizes / 2, centres + sizes / 2], axis=2)
    assert units_of(boxes)[0] == "m"
    unit, median = units_of(boxes * 1000)
    assert unit == "mm" and median >= MILLIMETRE_SIDE
    boxes[3] = np.nan  # missing objects do not count
    assert units_of(boxes)[0] == "m" and units_of(np.full((2, 2, 2, 3), np.nan))[0] == "m"


def lifts(up: str, seed: int) -> np.ndarray:
    """``(T, N, 3)`` things that rest, are lifted along ``up`` by 10–30 cm and put back, wandering sideways both ways."""
    rng = np.random.default_rng(seed)
    t = np.linspace(0.0, 1.0, 200)
    axis = np.zeros(3)
    axis["xyz".index(up[1])] = 1.0 if up[0] == "+" else -1.0
    tracks = []
    for _ in range(4):
        start, stop = sorted(rng.uniform(0.1, 0.9, 2))
        bump = np.clip(np.sin(np.pi * (t - start) / max(stop - start, 0.05)), 0.0, None) * ((t > start) & (t < stop))
        side = rng.normal(0.0, 1.0, 3)
        side -= (side @ axis) * axis  # sideways: in the horizontal plane
        sway = np.sin(2 * np.pi * rng.uniform(1, 3) * t)[:, None] * 0.1 * side / np.linalg.norm(side)
        tracks.append(rng.uniform(-0.5, 0.5, 3) + rng.uniform(0.1, 0.3) * bump[:, None] * axis + sway)
    return np.stack(tracks, axis=1)


@settings(max_examples=30, deadline=None)
@given(st.sampled_from(AXES), st.integers(0, 2**32 - 1))
def test_the_up_axis_is_where_things_go_from_rest_and_come_back(up, seed):
    found, share = up_axis(lifts(up, seed))
    assert found == up and share > 0.9


def test_no_motion_says_nothing_of_up():
    still = np.zeros((50, 3, 3)) + np.array([0.1, 0.2, 0.3])
    assert up_axis(still)[0] is None
    assert up_axis(np.full((5, 2, 3), np.nan))[0] is None


def test_fixed_boxes_keep_one_size_segmented_ones_do_not():
    rng = np.random.default_rng(2)
    centres = rng.normal(0.0, 0.2, (30, 3))
    size = np.array([0.1, 0.2, 0.05])
    fixed = np.stack([centres - size / 2, centres + size / 2], axis=1)
    assert fixed_boxes(fixed)
    fixed[4] = np.nan
    assert fixed_boxes(fixed)
    segmented = fixed.copy()
    segmented[10, 1, 2] += 0.003
    assert not fixed_boxes(segmented) and not fixed_boxes(fixed[:1])
