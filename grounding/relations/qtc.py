"""QTC_B (3D or 2D): does each of two entities move towards the other, away from it, or neither?

For a pair (a, b), ``k`` describes a's motion relative to b's position: ``-`` when a moves towards
b faster than ``threshold`` (the component of a's velocity along a→b), ``+`` when it moves away,
``0`` otherwise; ``l`` likewise for b relative to a. The QTC_B relation is ``kl`` with code
``3·k + l`` in ``family("qtcb")`` order (``--``, ``-0``, ``-+``, ``0-``, …). The catalogue's
motion relations come from the same measures: approaching(a, b) is ``k = -``, receding(a, b)
``k = +``; stable(a, b) means their distance changes by less than ``threshold`` per second.
"""

from __future__ import annotations

import numpy as np

from activitykg.families import UNKNOWN
from activitykg.grounding.geometry import norm
from activitykg.grounding.signals import quantise


def closing_speeds(a_position: np.ndarray, a_velocity: np.ndarray, b_position: np.ndarray, b_velocity: np.ndarray
                   ) -> tuple[np.ndarray, np.ndarray]:
    """``(T, ...)`` speed of a towards b and of b towards a (negative: moving away)."""
    offset = b_position - a_position
    with np.errstate(invalid="ignore", divide="ignore"):
        inverse = 1.0 / norm(offset)
    inverse = np.where(np.isinf(inverse), np.nan, inverse)  # coinciding points: no direction
    return (np.einsum("...d,...d->...", a_velocity, offset) * inverse,
            -np.einsum("...d,...d->...", b_velocity, offset) * inverse)


def components(a_closing: np.ndarray, b_closing: np.ndarray, threshold: float, hysteresis: float = 0.0
               ) -> tuple[np.ndarray, np.ndarray]:
    """``(k, l)``, each ``(T, ...)`` int8 from the :func:`closing_speeds`: 0 moving towards the other, 1 neither,
    2 away; UNKNOWN if NaN."""
    return (quantise(-a_closing, (-threshold, threshold), hysteresis),
            quantise(-b_closing, (-threshold, threshold), hysteresis))


def combine(k: np.ndarray, l: np.ndarray) -> np.ndarray:  # noqa: E741 - QTC's name for it
    """``(...)`` int8 QTC_B codes ``3·k + l`` of the two components (UNKNOWN if either is)."""
    return np.where((k < 0) | (l < 0), np.int8(UNKNOWN), 3 * k + l).astype(np.int8)


def qtcb(a_position: np.ndarray, a_velocity: np.ndarray, b_position: np.ndarray, b_velocity: np.ndarray,
         threshold: float, hysteresis: float = 0.0) -> np.ndarray:
    """``(T, ...)`` int8 QTC_B codes ``3·k + l`` (k, l: 0 towards, 1 neither, 2 away)."""
    return combine(*components(*closing_speeds(a_position, a_velocity, b_position, b_velocity), threshold, hysteresis))


def stable(a_closing: np.ndarray, b_closing: np.ndarray, threshold: float, hysteresis: float = 0.0) -> np.ndarray:
    """``(T, ...)`` int8 1 where the pair's distance changes by less than ``threshold`` per second (from the
    :func:`closing_speeds`)."""
    codes = quantise(-(a_closing + b_closing), (-threshold, threshold), hysteresis)
    return np.where(codes < 0, np.int8(UNKNOWN), codes == 1).astype(np.int8)
