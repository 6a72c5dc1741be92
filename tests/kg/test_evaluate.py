"""Scoring interactions against ground truth: the resolution rule, frame- and segment-level scores, the
mapping file, and ``activitykg evaluate`` on the real KIT takes (the issue's acceptance figure)."""

from __future__ import annotations

import json

import numpy as np
import pytest

from activitykg.errors import ConfigError
from activitykg.grounding.readers import native
from activitykg.grounding.scenes import pass_the_cup
from activitykg.kg.evaluate import (
    MAPPINGS,
    Detected,
    HandLabels,
    Take,
    load_mapping,
    predicted_labels,
    runs,
    score,
    segment_hits,
)
from activitykg.ontology.namespaces import AKG

KIT_CLASSES = ("approach", "lift", "place", "hold", "pour", "stir", "retreat", "idle")


def test_the_interaction_that_began_last_wins_a_frame():
    found = [Detected("h", "lift", 0, 5), Detected("h", "stir", 3, 8), Detected("h", "hold", 3, 4)]
    labels = predicted_labels(np.arange(10), found, "idle")
    # stir and hold begin together at 3: the shorter (hold) wins while it lasts; nothing covers frame 9.
    assert labels.tolist() == ["lift"] * 3 + ["hold"] * 2 + ["stir"] * 4 + ["idle"]
    assert predicted_labels(np.array([10, 11, 13]), [Detected("h", "pour", 11, 12)], "idle").tolist() == [
        "idle", "pour", "idle"]


def test_segments_match_once_at_an_iou_of_one_half():
    assert runs(["a", "a", "b", "a"]) == [("a", 0, 1), ("b", 2, 2), ("a", 3, 3)]
    truth = ["a"] * 4 + ["b"] * 4
    assert segment_hits(truth, ["a", "a"] + ["b"] * 6) == {"a": 1, "b": 1}  # IoU 2/4 and 4/6
    assert segment_hits(truth, ["a"] + ["b"] * 7) == {"b": 1}  # a: IoU 1/4
    assert segment_hits(["a"] * 4, ["a", "a", "x", "a"]) == {"a": 1}  # the true run is matched once
    assert segment_hits(["a", "a", "b", "b", "a", "a"], ["a"] * 6) == {}  # IoU 2/6 with either


def test_scores_per_class_and_macro_over_the_classes_of_the_ground_truth():
    mapping = load_mapping("kit")
    hands = [HandLabels("r", "left", ["approach", "approach", "lift", "lift"], ["approach", "lift", "lift", "lift"]),
             HandLabels("r", "right", ["idle", "idle"], ["idle", "pour"])]
    evaluation = score([Take("r", hands, 3)], mapping)
    scores = {c.action: c for c in evaluation.classes}
    assert list(scores) == ["idle", "approach", "lift", "pour"]  # the dataset's order
    assert (scores["approach"].precision, scores["approach"].recall) == (1.0, 0.5)
    assert scores["lift"].precision == pytest.approx(2 / 3) and scores["lift"].f1 == pytest.approx(0.8)
    assert scores["pour"].support == 0 and scores["pour"].f1 == 0.0
    assert evaluation.macro_f1 == pytest.approx((2 / 3 + 2 / 3 + 0.8) / 3)  # pour is not in the truth
    assert evaluation.accuracy == pytest.approx(4 / 6) and evaluation.frames == 6
    # Segments: the predicted approach run covers half the true one (IoU 1/2), the lift run 2 of its 3 frames.
    assert scores["approach"].segment_hits == 1 and scores["lift"].segment_hits == 1
    assert json.loads(evaluation.to_json())["macro_f1"] == pytest.approx(evaluation.macro_f1)


def test_the_kit_mapping_is_data_checked_against_the_ontology_and_the_dataset(tmp_path):
    mapping = load_mapping("kit")
    assert mapping.action(str(AKG.Pouring)) == "pour" and mapping.unassigned == "idle"
    assert mapping.action(str(AKG.PassingOver)) is None
    assert (MAPPINGS / "kit.toml").is_file()
    cases = {
        'dataset = "kit"\nunassigned = "idle"\n[actions]\n"akg:Flying" = "approach"\n': r"actions\.akg:Flying: is not a task class",
        'dataset = "kit"\nunassigned = "idle"\n[actions]\n"akg:Pouring" = "spill"\n': r"actions\.akg:Pouring: is 'spill' \(expected a kit action: idle, approach",
        'dataset = "kit"\nunassigned = "nothing"\n[actions]\n"akg:Pouring" = "pour"\n': "unassigned: is 'nothing'",
        'dataset = "cooking"\n': "dataset: is 'cooking'",
        'dataset = "kit"\nunassigned = "idle"\n': "actions: missing",
        'dataset = kit\n': "is not valid TOML",
        "": r'dataset: missing \(expected dataset = "kit"',  # an empty file once said "dataset: is None"
        'dataset = "kit"\n[actions]\n"akg:Pouring" = "pour"\n': r"unassigned: missing \(expected a kit action",
    }
    for text, problem in cases.items():
        path = tmp_path / "m.toml"
        path.write_text(text, encoding="utf-8")
        with pytest.raises(ConfigError, match=f"{path}: .*{problem}"):
            load_mapping(path)
    with pytest.raises(ConfigError, match="no mapping for dataset 'ntu' \\(known: kit"):
        load_mapping("ntu")


@pytest.mark.shared
def test_evaluate_on_the_kit_takes_reaches_the_acceptance_figure(cli, kit_dir, tmp_path):
    out = tmp_path / "kit.json"
    status, stdout, stderr = cli("evaluate", str(kit_dir), "--format", "kit", "--workers", "2", "--out", str(out))
    assert status == 0, stderr
    assert "10 recordings" in stdout and "macro-F1" in stdout
    result = json.loads(out.read_text(encoding="utf-8"))
    assert len(result["recordings"]) == 10 and result["frames"] == 11832
    classes = {c["action"]: c for c in result["classes"]}
    assert set(KIT_CLASSES) <= set(classes)
    # The bounds of the frame-level figure on both sensors: tests/kg/test_evaluate_sensors.py.
    assert result["segment_f1"] >= 0.75
    for action in KIT_CLASSES:
        assert classes[action]["f1"] >= 0.6, action
        assert action in stdout


def test_evaluate_reports_bad_input_in_one_line(cli, tmp_path):
    status, _, stderr = cli("evaluate", str(tmp_path), "--format", "kit")
    assert status == 2 and "holds no kit recordings" in stderr and len(stderr.strip().splitlines()) == 1
    status, _, stderr = cli("evaluate", str(tmp_path), "--format", "ntu")
    assert status == 2 and "no mapping for dataset 'ntu'" in stderr
    recording = pass_the_cup(0)
    native.write(type(recording)(recording.id, recording.times, recording.frames, recording.entities,
                                 recording.space, recording.source, None), tmp_path / "scene.json")
    status, _, stderr = cli("evaluate", str(tmp_path), "--format", "native", "--mapping",
                            str(MAPPINGS / "kit.toml"), "--workers", "1")
    assert status == 2 and "has no ground truth to evaluate against" in stderr


def test_evaluate_checks_its_output_before_the_work(cli, kit_dir, tmp_path):
    """Issue 17: --out in a missing folder is the first thing said, not a traceback after the evaluation."""
    status, stdout, stderr = cli("evaluate", str(kit_dir), "--format", "kit", "--out", str(tmp_path / "no" / "e.json"))
    assert status == 2 and stdout == "" and len(stderr.strip().splitlines()) == 1
    assert f"--out: {tmp_path / 'no' / 'e.json'}: the folder {tmp_path / 'no'} does not exist" in stderr
