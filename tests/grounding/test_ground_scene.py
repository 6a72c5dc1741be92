"""Grounding the generated "pass the cup" scene end to end: the fluents tell its story, in time.

The scene's ground truth says when each hand reaches, holds, carries and releases the cup; the
fluents that the interaction rules will read (contact, attached, approaching / receding, moving up
/ down, over) must agree with it — also with 1 cm tracking noise and 10 % dropped frames. The
time bounds below are what the defaults achieve with margin (measured over seeds 0–3, both routes):
contact starts 0.0–0.3 s before the hand stops at the cup (its palm touches while still closing)
and ends 0.0–0.4 s after the scene's release (the hand withdraws slowly at first) — or, with noise, up to
0.1 s before it: boxes whose noise sets the touch tolerance are smoothed (grounding/calibration.py), and
the smoothing fit centred on the release sees the hand leave a few frames early.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from activitykg.families import FAMILIES, family, relation
from activitykg.grounding.abstraction import abstract
from activitykg.grounding.config import GroundingConfig
from activitykg.grounding.ground import ground, ground_histories
from activitykg.grounding.readers import read
from activitykg.grounding.scenes import pass_the_cup

STORY = GroundingConfig(families=("rcc8", "vertical", "motion", "qtcb"),
                        pairs=(("hand", "object"), ("object", "object")))
HANDS = ("Person1.right_hand", "Person2.left_hand")


def seconds(rec, frame: int) -> float:
    """Time of a ground-truth frame number (which may be a frame the sensor dropped)."""
    return frame / rec.source.rate


def story(seed: int, **variant):
    rec = pass_the_cup(seed, **variant)
    return rec, ground(rec, STORY), {(s.label, s.actor): s for s in rec.ground_truth.segments}


@pytest.mark.parametrize(("seed", "route", "noise", "drop"),
                         [(0, "over", 0.0, 0.0), (1, "around", 0.0, 0.0), (2, "over", 0.01, 0.1),
                          (3, "around", 0.01, 0.1)])
def test_the_fluents_tell_the_story_in_time(seed, route, noise, drop):
    rec, table, segs = story(seed, route=route, noise=noise, drop=drop)
    for hand in HANDS:
        reach, retreat = segs[("reach_for", hand)], segs[("retreat", hand)]
        arrive, release = seconds(rec, reach.end_frame), seconds(rec, retreat.start_frame)
        contact = table.holds_in("rcc8:c", hand, "cup")
        assert len(contact) == 1, contact  # one unbroken contact while holding
        assert -0.35 <= contact[0, 0] - arrive <= 0.1 and -0.1 <= contact[0, 1] - release <= 0.45
        approach = table.holds_in("motion:approaching", hand, "cup")
        first = approach[approach[:, 1] >= seconds(rec, reach.start_frame)][0]
        assert abs(first[0] - seconds(rec, reach.start_frame)) <= 0.2 and abs(first[1] - arrive) <= 0.2
        recede = table.holds_in("motion:receding", hand, "cup")
        assert np.abs(recede[:, 0] - release).min() <= 0.2 + 1e-6  # within 0.2 s, whatever the rounding of the times
    pick, put = segs[("pick_up", HANDS[0])], segs[("put_down", HANDS[1])]
    up = table.holds_in("motion:moving-up", "cup")
    assert abs(up[0, 0] - seconds(rec, pick.start_frame)) <= 0.1
    down = table.holds_in("motion:moving-down", "cup")
    assert len(down) == 1 and down[0, 1] - seconds(rec, put.end_frame) <= 0.2
    carried = table.holds_in("motion:attached", HANDS[0], "cup")
    assert (carried[:, 1] - carried[:, 0]).sum() > 1.0  # hand and cup move together while carrying
    assert table.holds_at("vertical:above", "cup", "table", seconds(rec, pick.start_frame) - 0.2)
    over = table.holds_in("vertical:over", "cup", "laptop")
    passing = segs[("passing_over", HANDS[0])]
    if route == "over":  # carried over the laptop to the hand-over point above it, then put down beyond it
        handover = seconds(rec, segs[("reach_for", HANDS[1])].end_frame)
        assert len(over) == 1 and seconds(rec, passing.start_frame) < over[0, 0] < handover < over[0, 1]
        assert over[0, 1] < seconds(rec, put.end_frame)
    else:
        assert len(over) == 0


def test_every_row_is_a_catalogue_relation_between_known_entities():
    rec = pass_the_cup(0)
    h = abstract(rec)
    table = ground_histories(h, GroundingConfig())
    names = {r.name for f in FAMILIES for r in f.relations}
    assert set(table.relation_names) <= names
    assert set(table.column("subject")) <= set(h.ids) and set(table.column("object")) <= set(h.ids) | {""}
    one_place = {r.name for r in family("motion").derived if r.arity == 1}
    objects = table.column("object")
    for name in set(table.relation_names):
        rows = table.column("relation") == name
        assert (objects[rows] == "").all() == (name in one_place), name
    # Every family the issue names turns up in a scene with people, a cup, a laptop and a table.
    assert {n.split(":")[0] for n in table.relation_names} == {f.name for f in FAMILIES} - {"allen", "point", "ra"}


@pytest.mark.parametrize("name", ["rcc8", "rcc5", "block-z", "qdc", "size", "qtcb", "lr"])
def test_jepd_families_tile_every_observed_frame_once(name):
    rec = pass_the_cup(1, noise=0.01, drop=0.05)
    table = ground(rec, GroundingConfig(families=(name,), pairs=(("hand", "*"), ("object", "object"))))
    fam = family(name)
    base = {f"{name}:{s}" for s in fam.symbols}
    rows = np.isin(table.column("relation"), list(base))
    subjects, objects = table.column("subject")[rows], table.column("object")[rows]
    first, last = table.start_frame[rows], table.end_frame[rows]
    for s, o in set(zip(subjects, objects, strict=True)):
        mine = (subjects == s) & (objects == o)
        order = np.argsort(first[mine])
        starts, ends = first[mine][order], last[mine][order]
        assert (starts[1:] > ends[:-1]).all(), (s, o)  # never two base relations at once
        if name != "lr":  # LR needs an oriented reference; boxes are always there in this scene
            covered = sum(rec.frame_index(e) - rec.frame_index(b) + 1 for b, e in zip(starts, ends, strict=True))
            assert covered == rec.n_frames, (s, o)


def test_converse_rows_mirror_each_other():
    table = ground(pass_the_cup(2), GroundingConfig(families=("rcc8", "vertical")))
    for name, back in (("rcc8:ec", "rcc8:ec"), ("rcc8:tpp", "rcc8:tppi"), ("vertical:over", "vertical:under"),
                       ("rcc8:p", "rcc8:pi")):
        forward, backward = table.select(name), table.select(back)
        rows = set(zip(forward.column("subject"), forward.column("object"), forward.start_frame, forward.end_frame, strict=True))
        mirrored = set(zip(backward.column("object"), backward.column("subject"), backward.start_frame,
                           backward.end_frame, strict=True))
        assert rows == mirrored and (rows or name in ("rcc8:tpp", "rcc8:p")), name
    assert relation("rcc8:tpp").converse == "tppi"


def test_relation_filter_progress_and_keyframes():
    rec = pass_the_cup(0)
    calls = []
    config = GroundingConfig(relations=("rcc8:c", "motion:moving"), fluents=GroundingConfig().fluents)
    table = ground(rec, config, progress=lambda done, total: calls.append((done, total)))
    assert set(table.relation_names) == {"rcc8:c", "motion:moving"}
    assert calls and calls[-1][0] == calls[-1][1] and [d for d, _ in calls] == sorted(d for d, _ in calls)
    h = abstract(rec)
    rows = table.select("rcc8:c", "Person1.right_hand", "cup")
    ids = np.array([h.index(s) for s in rows.column("subject")])
    start = h.keyframes(ids, rows.start_frame)
    assert np.allclose(start, h.points[rec.frame_index(int(rows.start_frame[0])), h.index("Person1.right_hand")][None])
    assert np.isnan(h.keyframes(np.array([-1]), rows.start_frame[:1])).all()
    with pytest.raises(KeyError, match="frame number"):
        h.keyframes(ids[:1], np.array([10_000]))


def test_a_2d_image_recording_gets_the_rectangle_algebra(cad120_evar_dir):
    path = next((cad120_evar_dir / "all").rglob("0510182019.json"))
    rec = read(path)
    table = ground(rec, GroundingConfig(families=("rcc8", "ra", "qdc", "motion")))
    families = {n.split(":")[0] for n in table.relation_names}
    assert {"rcc8", "ra", "qdc", "motion"} == families
    assert not any(n.startswith("motion:passing") for n in table.relation_names)  # no depth in an image
    hand_rows = [s for s in set(table.column("subject")) if s.startswith("hand")]
    assert hand_rows


def test_both_directions_off_halves_the_rows():
    rec = pass_the_cup(0)
    config = GroundingConfig(families=("rcc8",))
    both = ground(rec, config)
    one = ground(rec, dataclasses.replace(config, fluents=dataclasses.replace(config.fluents, both_directions=False)))
    assert len(both) == 2 * len(one)
    rows = set(zip(both.column("relation"), both.column("subject"), both.column("object"), both.start_frame, strict=True))
    assert set(zip(one.column("relation"), one.column("subject"), one.column("object"), one.start_frame, strict=True)) <= rows
