"""Signals along the time axis against plain references: windowed line fits (dense and at chosen frames),
the Schmitt trigger, the frame period."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from activitykg.families import UNKNOWN
from activitykg.grounding import signals
from activitykg.grounding.signals import frame_period, hysteresis, local_fit, local_fit_at, window_frames


@st.composite
def signal(draw: st.DrawFn) -> tuple[np.ndarray, np.ndarray]:
    """``(times (T,), values (T, C))``: 30 Hz timestamps with dropped frames, values with NaN gaps."""
    n_frames = draw(st.integers(1, 40))
    steps = draw(hnp.arrays(np.float64, n_frames, elements=st.sampled_from([1 / 30, 1 / 30, 1 / 30, 2 / 30])))
    values = draw(hnp.arrays(np.float64, (n_frames, draw(st.integers(1, 3))),
                             elements=st.floats(-5, 5) | st.just(np.nan)))
    return np.cumsum(steps), values


def _reference_fit(times: np.ndarray, values: np.ndarray, half: int) -> tuple[np.ndarray, np.ndarray]:
    """Frame by frame, column by column: the least-squares line through each frame's window."""
    n_frames = len(times)
    value, slope = np.full(values.shape, np.nan), np.full(values.shape, np.nan)
    for t in range(n_frames):
        first = min(max(t - half, 0), max(n_frames - 1 - 2 * half, 0))
        window = np.arange(first, min(first + 2 * half, n_frames - 1) + 1)
        for c in range(values.shape[1]):
            seen = window[np.isfinite(values[window, c])]
            if not np.isfinite(values[t, c]) or len(seen) < 2:
                continue
            b, a = np.polyfit(times[seen] - times[t], values[seen, c], 1)
            value[t, c], slope[t, c] = a, b
    return value, slope


@settings(max_examples=60, deadline=None)
@given(signal(), st.floats(0.05, 0.6))
def test_local_fit_is_the_least_squares_line_of_each_window(data, seconds):
    times, values = data
    expected = _reference_fit(times, values, window_frames(times, seconds))
    for got, want in zip(local_fit(times, values, seconds), expected, strict=True):
        assert np.array_equal(np.isnan(got), np.isnan(want))
        assert np.allclose(got, want, rtol=1e-7, atol=1e-7, equal_nan=True)


@settings(max_examples=60, deadline=None)
@given(signal(), st.floats(0.05, 0.6), st.data())
def test_local_fit_at_chosen_frames_is_local_fit_there(data, seconds, draw):
    times, values = data
    frames = draw.draw(hnp.arrays(np.int64, st.integers(0, 12), elements=st.integers(0, len(times) - 1)))
    columns = draw.draw(hnp.arrays(np.int64, len(frames), elements=st.integers(0, values.shape[1] - 1)))
    dense = local_fit(times, values, seconds)
    sparse = local_fit_at(times, values, frames, columns, window_frames(times, seconds))
    for got, want in zip(sparse, (d[frames, columns] for d in dense), strict=True):
        assert got.shape == frames.shape
        assert np.allclose(got, want, rtol=1e-7, atol=1e-7, equal_nan=True)


def test_local_fit_in_blocks_of_columns_is_the_same_as_at_once(monkeypatch):
    rng = np.random.default_rng(0)
    times = np.arange(200) / 30.0
    values = np.cumsum(rng.normal(0, 0.01, (200, 4, 3)), axis=0)
    values[rng.random(values.shape) < 0.1] = np.nan
    at_once = local_fit(times, values, 0.3)
    monkeypatch.setattr(signals, "BLOCK_VALUES", 1)  # one column at a time
    for blocked, whole in zip(local_fit(times, values, 0.3), at_once, strict=True):
        assert np.array_equal(blocked, whole, equal_nan=True)


def _reference_trigger(values: np.ndarray, low: float, high: float) -> np.ndarray:
    """A Schmitt trigger frame by frame: the first observed value decides by the midpoint."""
    out = np.full(values.shape, UNKNOWN, dtype=np.int8)
    for c in range(values.shape[1]):
        state = None
        for t, v in enumerate(values[:, c]):
            if np.isnan(v):
                continue
            if state is None:
                state = v >= 0.5 * (low + high)
            elif v >= high:
                state = True
            elif v < low:
                state = False
            out[t, c] = state
    return out


@settings(max_examples=100, deadline=None)
@given(signal(), st.floats(-3, 3), st.floats(0, 2))
def test_hysteresis_is_a_schmitt_trigger(data, low, band):
    _, values = data
    assert np.array_equal(hysteresis(values, low, low + band), _reference_trigger(values, low, low + band))


def test_frame_period_is_the_usual_step_despite_dropped_frames():
    times = np.delete(np.arange(100) / 30.0, [10, 11, 12, 50])
    assert np.isclose(frame_period(times), 1 / 30)
