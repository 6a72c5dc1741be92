"""QDC distance, qualitative size and vertical order: bins, hysteresis, converses, the up axis."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from activitykg.families import UNKNOWN, family
from activitykg.grounding.recording import Space
from activitykg.grounding.relations.codes import converse
from activitykg.grounding.relations.qdc import qdc
from activitykg.grounding.relations.size import size_relation
from activitykg.grounding.relations.vertical import above, footprints_overlap, in_or_over, over
from activitykg.grounding.signals import hysteresis, quantise

QDC, SIZE = family("qdc"), family("size")


def test_qdc_bins_and_hysteresis():
    gap = np.array([0.0, 0.049, 0.055, 0.2, 0.61, 0.595, 0.585, np.nan])[:, None]
    assert [QDC.symbols[c] if c >= 0 else "?" for c in qdc(gap, 0.05, 0.6)[:, 0]] == [
        "adjacent", "adjacent", "near", "near", "far", "near", "near", "?"]
    # With 1 cm of hysteresis, 5.5 cm is not yet near and 59.5 cm still far.
    assert [QDC.symbols[c] if c >= 0 else "?" for c in qdc(gap, 0.05, 0.6, 0.01)[:, 0]] == [
        "adjacent", "adjacent", "adjacent", "near", "far", "far", "near", "?"]


@given(st.floats(1e-3, 1e3), st.floats(1e-3, 1e3))
def test_size_is_jepd_and_its_converse_is_swapping(a, b):
    forward, backward = int(size_relation(np.array(a), np.array(b))), int(size_relation(np.array(b), np.array(a)))
    assert 0 <= forward < 3 and SIZE.converse_codes()[forward] == backward


def test_size_tolerance_and_degenerate_sizes():
    assert SIZE.symbols[int(size_relation(np.array(1.2), np.array(1.0), 0.25))] == "equi-sized"
    assert SIZE.symbols[int(size_relation(np.array(1.3), np.array(1.0), 0.25))] == "larger"
    assert SIZE.symbols[int(size_relation(np.array(0.0), np.array(1.0)))] == "smaller"
    assert SIZE.symbols[int(size_relation(np.array(0.0), np.array(0.0)))] == "equi-sized"
    assert int(size_relation(np.array(np.nan), np.array(1.0))) == UNKNOWN


def test_quantise_is_monotone_and_needs_separated_boundaries():
    values = np.linspace(-1, 1, 101)[:, None]
    codes = quantise(values, (-0.5, 0.5), 0.1)[:, 0]
    assert (np.diff(codes) >= 0).all() and codes[0] == 0 and codes[-1] == 2
    with pytest.raises(ValueError, match="twice the margin"):
        quantise(values, (0.0, 0.1), 0.1)
    with pytest.raises(ValueError, match="low"):
        hysteresis(values, 1.0, 0.0)


def cup_over(space: Space, height: float) -> tuple[np.ndarray, np.ndarray]:
    """A 10 cm cup box ``height`` m above a table box, both written in ``space``'s axes."""
    table = np.array([[-0.5, -0.5, 0.70], [0.5, 0.5, 0.75]])
    cup = np.array([[-0.05, -0.05, 0.75 + height], [0.05, 0.05, 0.85 + height]])
    if space.up == "-y":  # camera frame: y down, so heights are negated y
        table, cup = (np.stack([b[:, 0], -b[::-1, 2], b[:, 1]], axis=1) for b in (table, cup))
    return cup, table


@pytest.mark.parametrize("space", [Space(3, "m", "+z", "world"), Space(3, "m", "-y", "camera")])
def test_above_and_over_use_the_up_axis(space):
    cup, table = cup_over(space, 0.0)
    assert above(cup, table, space, tolerance=0.01) == 1 and above(table, cup, space, tolerance=0.01) == 0
    assert over(above(cup, table, space, 0.01), cup, table, space, 0.01) == 1
    moved = cup.copy()
    moved[:, 0] += 2.0  # beside the table: still higher, but not over it
    assert above(moved, table, space, 0.01) == 1 and not footprints_overlap(moved, table, space)
    assert over(above(moved, table, space, 0.01), moved, table, space, 0.01) == 0


@pytest.mark.parametrize("space", [Space(3, "m", "+z", "world"), Space(3, "m", "-y", "camera")])
def test_in_or_over_a_bowl_is_where_the_middle_is_higher_and_the_footprints_meet(space):
    bowl, _ = cup_over(space, 0.0)  # a 10 cm box standing on the table
    low, high = cup_over(space, 0.03)[0], cup_over(space, 0.10)[0]
    whisk = np.stack([np.minimum(low[0], high[0]), np.maximum(low[1], high[1])])  # from 3 cm in the bowl to 10 cm above
    whisk[:, 0] += 0.02
    assert in_or_over(whisk, bowl, space) == 1 and above(whisk, bowl, space, 0.01) == 0
    assert in_or_over(bowl, whisk, space) == 0  # the bowl's middle is the lower one
    beside = whisk.copy()
    beside[:, 0] += 0.13  # a bottle tipped beside the bowl: 5 cm apart, within a tolerance of 6 cm only
    assert in_or_over(beside, bowl, space, 0.01) == 0 and in_or_over(beside, bowl, space, 0.06) == 1
    assert in_or_over(np.full((2, 3), np.nan), bowl, space) == UNKNOWN


def test_resting_on_counts_as_above_only_within_the_tolerance():
    space = Space(3, "m", "+z", "world")
    sunk, table = cup_over(space, -0.02)  # 2 cm into the table: a loose box
    assert above(sunk, table, space, tolerance=0.01) == 0 and above(sunk, table, space, tolerance=0.03) == 1
    nan = np.full((2, 3), np.nan)
    assert above(nan, table, space) == UNKNOWN
    assert over(np.array(UNKNOWN, np.int8), nan, table, space) == UNKNOWN


def test_converse_relabelling_of_qdc_is_identity():
    codes = np.array([0, 1, 2, UNKNOWN], np.int8)
    assert np.array_equal(converse(codes, QDC), codes)
