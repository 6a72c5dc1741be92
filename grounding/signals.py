"""Per-frame signals along the time axis: windowed fits, derivatives, hysteresis thresholds.

Every function takes arrays whose first axis is the ``T`` frames (any trailing shape: ``(T, N, D)``
entity tracks, ``(T, P)`` pair values) and the ``(T,)`` timestamps, so dropped frames (gaps in the
timestamps) are handled by using the real times, not frame counts. NaN (not observed) frames are
left out of every window and stay NaN themselves.
"""

from __future__ import annotations

import numpy as np

from activitykg.families import UNKNOWN

#: Values (frames × columns) a windowed fit works on at once: it holds some fifteen temporaries of its
#: input's size, which for a whole hour of 20 entities' box faces was 1.4 GB (docs/benchmarks/grounding.md).
BLOCK_VALUES = 1 << 20


def frame_period(times: np.ndarray) -> float:
    """The time between frames: the median of the ``(T,)`` timestamps' steps (seconds; frames may be dropped)."""
    return float(np.median(np.diff(times)))


def window_frames(times: np.ndarray, seconds: float) -> int:
    """Half-width in frames of a centred window of about ``seconds`` (at least 1)."""
    return _half_width(seconds, frame_period(times)) if len(times) >= 2 else 1


def _half_width(seconds: float, period: float) -> int:
    return max(1, round(seconds / (2.0 * period)))


def _window_starts(n_frames: int, half: int) -> np.ndarray:
    """``(T,)`` the first frame of a window of ``2 * half + 1`` frames around each frame, shifted inwards at the ends.

    Keeping the window full-size at the first and last frames keeps estimates there as steady as
    anywhere else (a half window would double the noise of a velocity).
    """
    return np.clip(np.arange(n_frames) - half, 0, max(n_frames - 1 - 2 * half, 0))


def _window_sums(values: np.ndarray, half: int) -> np.ndarray:
    """``(W, C)`` sums of ``(T, C)`` values over the windows of ``2 * half + 1`` frames starting at frames
    ``0 .. W - 1`` (``W = T - 2 * half``; one window of all frames when there are fewer)."""
    n_frames = len(values)
    windows = max(n_frames - 2 * half, 1)
    padded = np.empty((n_frames + 1, values.shape[1]))
    padded[0] = 0.0
    padded[1:] = np.cumsum(values, axis=0)  # summed in the values' own precision
    end = min(2 * half, n_frames - 1) + 1
    return padded[end:end + windows] - padded[:windows]


def local_fit(times: np.ndarray, values: np.ndarray, seconds: float) -> tuple[np.ndarray, np.ndarray]:
    """Least-squares line through a window of ``seconds`` centred on each frame: ``(value, slope)``.

    ``values`` is ``(T, ...)``; both results have its shape. The value is the fitted line at the
    frame (a smoothed position), the slope its rate of change per second (a velocity). Frames that
    are NaN, and frames whose window has fewer than two observed frames, are NaN. The columns are
    fitted :data:`BLOCK_VALUES` values at a time (each column's fit is its own, so the result is the
    same): a fit holds some fifteen temporaries of its input's size.
    """
    half = window_frames(times, seconds)
    # Centre the times so the sums of squares stay well conditioned for long recordings.
    t = (times - times.mean())[:, None]
    columns = values.reshape(len(times), int(np.prod(values.shape[1:])))
    per = max(1, BLOCK_VALUES // max(len(times), 1))
    if per >= columns.shape[1]:
        value, slope = _line_fit(t, columns, half)
    else:
        value, slope = np.empty(columns.shape), np.empty(columns.shape)
        for k in range(0, columns.shape[1], per):
            block = slice(k, k + per)
            value[:, block], slope[:, block] = _line_fit(t, columns[:, block], half)
    return value.reshape(values.shape), slope.reshape(values.shape)


def _line_fit(t: np.ndarray, values: np.ndarray, half: int) -> tuple[np.ndarray, np.ndarray]:
    """:func:`local_fit` of ``(T, C)`` values at centred times ``(T, 1)`` over windows of ``2 * half + 1`` frames.

    The sums and the line of each window are computed once, for the ``W`` windows, and only then spread to the
    frames they serve (the first and last windows serve ``half`` frames more each).
    """
    seen = np.isfinite(values)
    x = np.where(seen, values, 0.0)
    tw = np.where(seen, t, 0.0)
    n = _window_sums(seen.astype(np.float64), half)
    st, sx = _window_sums(tw, half), _window_sums(x, half)
    stt, stx = _window_sums(tw * tw, half), _window_sums(tw * x, half)
    start = _window_starts(len(values), half)
    with np.errstate(invalid="ignore", divide="ignore"):
        var = stt - st * st / n
        window_slope = (stx - st * sx / n) / var
        mean_x, mean_t = sx / n, st / n
        slope = window_slope[start]
        value = mean_x[start] + slope * (t - mean_t[start])
    ok = seen & ((n >= 2) & (var > 1e-12))[start]
    return np.where(ok, value, np.nan), np.where(ok, slope, np.nan)


def local_fit_at(times: np.ndarray, values: np.ndarray, frames: np.ndarray, columns: np.ndarray, half: int
                 ) -> tuple[np.ndarray, np.ndarray]:
    """:func:`local_fit` of ``(T, C)`` values at chosen frames only: ``(value, slope)`` at frame ``frames[k]`` of
    column ``columns[k]`` (two integer arrays of one shape, which the results have).

    Where a few frames of a long signal are wanted (those near a movement's boundaries), fitting only their
    windows costs a fraction of fitting every frame. ``half`` is the windows' half-width in frames
    (:func:`window_frames` of the fit's seconds); the window of each frame is :func:`local_fit`'s, its times
    centred on the frame itself.
    """
    n_frames = len(times)
    first = np.clip(frames - half, 0, max(n_frames - 1 - 2 * half, 0))
    window = first[..., None] + np.arange(2 * half + 1)
    inside = window < n_frames  # a recording shorter than one window
    window = np.minimum(window, n_frames - 1)
    x = values[window, columns[..., None]].astype(np.float64)
    seen = inside & np.isfinite(x)
    t = np.where(seen, times[window] - times[frames][..., None], 0.0)
    x = np.where(seen, x, 0.0)
    n, st, sx = seen.sum(axis=-1), t.sum(axis=-1), x.sum(axis=-1)
    stt, stx = (t * t).sum(axis=-1), (t * x).sum(axis=-1)
    with np.errstate(invalid="ignore", divide="ignore"):
        var = stt - st * st / n
        slope = (stx - st * sx / n) / var
        value = sx / n - slope * st / n
    ok = np.isfinite(values[frames, columns]) & (n >= 2) & (var > 1e-12)
    return np.where(ok, value, np.nan), np.where(ok, slope, np.nan)


def derivative(times: np.ndarray, values: np.ndarray, seconds: float) -> np.ndarray:
    """``(T, ...)`` rate of change per second of ``values``, fitted over a centred window of ``seconds``."""
    return local_fit(times, values, seconds)[1]


def hysteresis(values: np.ndarray, low: float, high: float) -> np.ndarray:
    """``(T, ...)`` int8: 1 once a value reaches ``high``, 0 once it falls below ``low``, else unchanged.

    A Schmitt trigger along axis 0, so that a value wobbling around one threshold does not flicker.
    Before the first crossing the state is whether the value is above the midpoint. NaN frames are
    :data:`~activitykg.families.UNKNOWN`; the state carries across them.
    """
    if low > high:
        raise ValueError(f"hysteresis low {low} is above high {high}")
    values = np.asarray(values)
    if values.ndim == 0:  # a single frame
        return hysteresis(values[None], low, high)[0]
    shape = values.shape
    values = values.reshape(len(values), -1)
    unseen = np.isnan(values)
    with np.errstate(invalid="ignore"):
        above = values >= high
        if low == high:  # no band: every frame decides
            return np.where(unseen, np.int8(UNKNOWN), above).astype(np.int8).reshape(shape)
        decides = above | (values < low)
        # Each column's first observed frame decides too, by the side of the midpoint it is on.
        first = np.argmax(~unseen, axis=0) if unseen[0].any() else np.zeros(values.shape[1], dtype=np.intp)
        column = np.arange(values.shape[1])
        above[first, column] = values[first, column] >= 0.5 * (low + high)
        decides[first, column] = True
    # The latest deciding frame carries its verdict in the lowest bit: ``2 t + above`` at frame t, -1 where none
    # decides, so a running maximum along the frames is the state (every observed frame has a decision before it).
    latest = np.where(decides, 2 * np.arange(len(values), dtype=np.int32)[:, None] + above, np.int32(-1))
    np.maximum.accumulate(latest, axis=0, out=latest)
    return np.where(unseen, np.int8(UNKNOWN), latest & 1).astype(np.int8).reshape(shape)


def quantise(values: np.ndarray, boundaries: tuple[float, ...], margin: float = 0.0) -> np.ndarray:
    """``(T, ...)`` int8 bin codes ``0..len(boundaries)`` of values, with hysteresis ``margin`` around each boundary.

    Code ``k`` means the value has reached ``k`` of the boundaries. A value must pass a boundary by
    ``margin`` to change bin; NaN is :data:`~activitykg.families.UNKNOWN`. Boundaries must
    increase by more than ``2 * margin`` so that the bins stay ordered.
    """
    steps = np.diff(boundaries)
    if (steps <= 2 * margin).any():
        raise ValueError(f"boundaries {boundaries} must increase by more than twice the margin {margin}")
    code = np.zeros(values.shape, dtype=np.int8)
    for boundary in boundaries:
        code += hysteresis(values, boundary - margin, boundary + margin)
    return np.where(np.isnan(values), np.int8(UNKNOWN), code).astype(np.int8)


def settle(codes: np.ndarray, code: int, rest: int, values: np.ndarray, times: np.ndarray, window: float,
           reach: float, keep: float = 0.0, shrink: bool = False) -> np.ndarray:
    """``(T, P)`` codes whose runs of ``code`` begin and end where the movement does, not where a threshold is crossed.

    A threshold on a smoothed rate (a speed, a closing speed) finds a movement safely above the
    noise, but late at its start and early — or, where noise keeps the rate up, late — at its end,
    by however long the rate takes to get through the threshold. So each run of ``code`` (a
    movement found by the threshold) is given the onset where the tangent of ``values`` at its
    steepest rise near the run's start meets zero, and the offset where the tangent at its steepest
    fall near the run's end does (the tangent method of biomechanics' movement onsets): the steepest
    part of a rise stands far above any noise, and a minimum-jerk movement's tangent meets zero
    within a fifteenth of its duration of the real start. ``values`` ``(T, P)`` is the rate that is
    positive during the movement (NaN unknown); its rise and fall are the slopes of local line fits
    over ``window`` seconds, looked for within ``reach`` seconds of the run's boundaries, and a
    boundary moves by at most ``reach``. A run grows only into
    neighbouring frames of code ``rest`` (a stationary spell, a pair neither nearing nor receding),
    of which it leaves at least ``keep`` seconds (a pause between two movements stays a pause; the
    runs on both sides of one share what it can spare). A run whose tangent meets zero inside it
    keeps that boundary, or with ``shrink`` has it moved in (keeping ``keep`` seconds of the run).
    Only the frames within ``reach`` of a boundary are fitted (:func:`local_fit_at`).
    """
    n_frames, n_pairs = codes.shape
    if n_frames < 3:
        return codes
    flat_codes = codes.T.reshape(-1)
    r_first, r_last, r_code = _runs(flat_codes, n_frames)
    on = np.flatnonzero(r_code == code)
    if not len(on):
        return codes
    period = frame_period(times)
    bound, half = max(1, round(reach / period)), _half_width(window, period)
    offsets = np.arange(-bound, bound + 1)
    column_start = (r_first[on] // n_frames) * n_frames
    column_end = column_start + n_frames - 1
    # How far a run may grow each way: through the neighbouring run when it is a ``rest`` run (not past
    # it: beyond is another movement or an unknown frame), and at most ``bound`` frames.
    before = np.where(on > 0, on - 1, 0)
    after = np.where(on < len(r_code) - 1, on + 1, len(r_code) - 1)
    grow_back = (on > 0) & (r_code[before] == rest) & (r_first[before] >= column_start)
    grow_on = (on < len(r_code) - 1) & (r_code[after] == rest) & (r_last[after] <= column_end)
    # What a rest run can spare: all but ``keep`` seconds of it, half to each side when runs of ``code`` border
    # it on both.
    kept = int(np.ceil(keep / period - 1e-6)) if keep > 0 else 0
    spare = np.maximum(r_last - r_first + 1 - kept, 0)
    shared = np.zeros(len(r_code), dtype=bool)
    shared[1:-1] = (r_code[:-2] == code) & (r_code[2:] == code) & (r_first[2:] // n_frames == r_first[:-2] // n_frames)
    spare = np.where(shared, spare // 2, spare)
    lo = np.where(grow_back, np.maximum(r_last[before] + 1 - spare[before], r_first[on] - bound), r_first[on])
    hi = np.where(grow_on, np.minimum(r_first[after] - 1 + spare[after], r_last[on] + bound), r_last[on])

    def tangent_zero(anchor: np.ndarray, low: np.ndarray, high: np.ndarray, sign: float) -> np.ndarray:
        """Time where the tangent at the steepest rise (``sign`` 1) or fall (-1) around ``anchor`` meets zero."""
        frames = anchor[:, None] + offsets[None, :]
        inside = (frames >= low[:, None]) & (frames <= high[:, None])
        frames = np.clip(frames, 0, len(flat_codes) - 1)
        fitted, slope = local_fit_at(times, values, frames % n_frames, frames // n_frames, half)
        steep = np.where(inside & np.isfinite(fitted), sign * slope, np.nan)
        steepest = np.argmax(np.where(np.isfinite(steep), steep, -np.inf), axis=1)[:, None]
        k = np.take_along_axis(frames, steepest, axis=1)[:, 0]
        rate = sign * np.take_along_axis(slope, steepest, axis=1)[:, 0]
        level = np.take_along_axis(fitted, steepest, axis=1)[:, 0]
        with np.errstate(invalid="ignore", divide="ignore"):
            zero = times[k % n_frames] - sign * level / rate
        return np.where((rate > 0) & (level > 0), zero, np.nan)

    # The rise is looked for from the farthest the start may move to a window past it; the fall likewise.
    start = tangent_zero(r_first[on], lo, np.minimum(r_last[on], r_first[on] + bound), 1.0)
    end = tangent_zero(r_last[on], np.maximum(r_first[on], r_last[on] - bound), hi, -1.0)
    marks = np.zeros(len(flat_codes) + 1, dtype=np.int64)
    # The frames between a run and its tangent's zero: from the first frame at or after the zero before
    # the run, and up to the last frame at or before the zero after it.
    new_first = np.maximum(lo, column_start + np.minimum(np.searchsorted(times, start, side="left"), n_frames - 1))
    back = grow_back & np.isfinite(start) & (new_first < r_first[on])
    np.add.at(marks, new_first[back], 1)
    np.add.at(marks, r_first[on][back], -1)
    new_last = np.minimum(hi, column_start + np.maximum(np.searchsorted(times, end, side="right") - 1, 0))
    ahead = grow_on & np.isfinite(end) & (new_last > r_last[on])
    np.add.at(marks, r_last[on][ahead] + 1, 1)
    np.add.at(marks, new_last[ahead] + 1, -1)
    grown = np.cumsum(marks[:-1]) > 0
    out = np.where(grown & (flat_codes == rest), np.int8(code), flat_codes).astype(codes.dtype)
    if shrink:
        # A boundary whose tangent meets zero inside the run moves in (noise that kept a rate above the threshold
        # after the movement ended), as long as the run keeps ``keep`` seconds.
        inner_first = np.maximum(r_first[on], column_start + np.minimum(
            np.searchsorted(times, start, side="left"), n_frames - 1))
        inner_last = np.minimum(r_last[on], column_start + np.maximum(np.searchsorted(times, end, side="right") - 1, 0))
        inner_first = np.where(np.isfinite(start), inner_first, r_first[on])
        inner_last = np.where(np.isfinite(end), inner_last, r_last[on])
        fits = inner_last - inner_first + 1 >= max(kept, 1)
        cut = np.zeros(len(flat_codes) + 1, dtype=np.int64)
        late = fits & (inner_first > r_first[on])
        np.add.at(cut, r_first[on][late], 1)
        np.add.at(cut, inner_first[late], -1)
        early = fits & (inner_last < r_last[on])
        np.add.at(cut, inner_last[early] + 1, 1)
        np.add.at(cut, r_last[on][early] + 1, -1)
        out = np.where(np.cumsum(cut[:-1]) > 0, codes.dtype.type(rest), out)
    return out.reshape(n_pairs, n_frames).T.copy()


def _runs(flat: np.ndarray, n_frames: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(first, last, code)`` of the maximal runs of equal codes in ``flat`` (columns of ``n_frames`` one after
    another; a run never spans two columns)."""
    starts = np.ones(flat.shape, dtype=bool)
    np.not_equal(flat[1:], flat[:-1], out=starts[1:])
    starts[::n_frames] = True
    first = np.flatnonzero(starts)
    last = np.append(first[1:], flat.size) - 1
    return first, last, flat[first]


def split_at_pauses(codes: np.ndarray, values: np.ndarray, ratio: float) -> np.ndarray:
    """``(T, P)`` codes whose runs of 1 (movements) are cut where the movement pauses: at the slowest frame of each
    stretch in which ``values`` (the rate, ``(T, P)``) is below ``ratio`` times both the fastest it was before in
    the run and the fastest it is after — two movements one after the other, such as a lift and the carrying
    that follows it, whose speed dips between them without falling below the threshold that found them.

    That frame becomes 0, so the runs on both sides are two intervals; a run without such a dip is kept whole.
    """
    n_frames, n_pairs = codes.shape
    flat = codes.T.reshape(-1)
    rate = values.T.reshape(-1)
    inside = (flat == 1) & np.isfinite(rate)
    if not inside.any():
        return codes
    first, _, _ = _runs(inside.astype(np.int8), n_frames)
    run = np.repeat(np.arange(len(first)), np.diff(np.append(first, flat.size)))
    low = float(np.min(rate[inside]))
    span = float(np.max(rate[inside])) - low + 1.0
    # Running maxima within each run, forwards and backwards: offsets per run keep one run's values from the next.
    shifted = np.where(inside, rate - low, -1.0)
    before = np.maximum.accumulate(shifted + run * span) - run * span
    after = (np.maximum.accumulate((shifted + (len(first) - run) * span)[::-1]) - (len(first) - run)[::-1] * span)[::-1]
    dip = inside & (rate < ratio * (np.minimum(before, after) + low))
    if not dip.any():
        return codes
    members = np.flatnonzero(dip)
    opens = np.ones(len(members), dtype=bool)
    opens[1:] = (np.diff(members) > 1) | (members[1:] % n_frames == 0)
    region = np.cumsum(opens) - 1
    slowest = np.full(region[-1] + 1, np.inf)
    np.minimum.at(slowest, region, rate[members])
    at = members[rate[members] == slowest[region]]
    cut = flat.copy()
    cut[at] = 0
    return cut.reshape(n_pairs, n_frames).T.copy()
