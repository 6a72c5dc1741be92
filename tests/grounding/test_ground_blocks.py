"""Grounding in blocks of entities, columns and chunks of pairs (what bounds its memory) gives the same fluents as at once."""

from __future__ import annotations

import numpy as np

from activitykg.grounding import ground as grounding
from activitykg.grounding import signals
from activitykg.grounding.config import GroundingConfig
from activitykg.grounding.fluents import COLUMNS, FluentTable
from activitykg.grounding.scenes import pass_the_cup


def _same(a: FluentTable, b: FluentTable) -> None:
    assert len(a) == len(b) > 0
    for column in COLUMNS:
        assert np.array_equal(a.column(column), b.column(column)), column


def test_one_entity_and_one_pair_at_a_time_change_nothing(monkeypatch):
    scene = pass_the_cup(3, noise=0.003)  # people with oriented body parts, objects, tracking noise
    config = GroundingConfig()  # every family, both one-place and pair relations
    at_once = grounding.ground(scene, config)
    monkeypatch.setattr(signals, "BLOCK_VALUES", 1)  # one entity per block, one column per windowed fit
    monkeypatch.setattr(grounding, "CHUNK_PAIR_FRAMES", 1)  # one pair per chunk
    _same(grounding.ground(scene, config), at_once)
