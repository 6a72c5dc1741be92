"""Issue 12's acceptance figures: the same defaults on two sensors, and tuning on one scored on the other.

ZED subject 2 (an RGB-D camera: segmented boxes, 30 Hz, metres) and OptiTrack subject 0 (motion
capture: fixed boxes around tracked centres, 60 Hz, millimetres) are scored by ``activitykg
evaluate`` with no flag but ``--rate 60`` for OptiTrack. ``tests/kg/tuned/`` holds the
configurations ``python -m benchmarks transfer`` tuned on each set; each is scored on the *other*
set. The bounds are the issue's; ``docs/evaluation.md`` has the figures per class and per hand.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from tests import shared

TUNED = Path(__file__).parent / "tuned"
KIT_CLASSES = ("approach", "lift", "place", "hold", "pour", "stir", "retreat", "idle")
#: Per set: its folder, the flags it needs, how many takes are scored and how many skipped (two of
#: OptiTrack's ground-truth files are faulty: one names a whisk the take lacks, one goes backwards).
SETS = {
    "zed": (shared.KIT, (), 10, 0),
    "optitrack": (shared.OPTITRACK / "optitrack_derived_data", ("--rate", "60"), 8, 2),
}
CASES = {
    # scored on, tuned on (None: the defaults), lower bound of the frame-level macro-F1
    "zed-defaults": ("zed", None, 0.85),
    "optitrack-defaults": ("optitrack", None, 0.80),
    "zed-tuned-on-optitrack": ("zed", "optitrack", 0.78),
    "optitrack-tuned-on-zed": ("optitrack", "zed", 0.78),
}


@pytest.mark.shared
@pytest.mark.parametrize("case", list(CASES))
def test_the_interactions_hold_on_both_sensors_and_across_them(cli, tmp_path, case):
    scored_on, tuned_on, bound = CASES[case]
    folder, flags, scored, skipped = SETS[scored_on]
    config = () if tuned_on is None else ("--config", str(TUNED / f"tuned-on-{tuned_on}.toml"))
    out = tmp_path / "evaluation.json"
    status, stdout, stderr = cli("evaluate", str(shared.require(folder)), "--format", "kit", "--workers", "2",
                                 *flags, *config, "--out", str(out))
    assert status == (1 if skipped else 0), stderr
    assert len([line for line in stderr.splitlines() if line.startswith("activitykg: skipped: ")]) == skipped
    result = json.loads(out.read_text(encoding="utf-8"))
    assert len(result["recordings"]) == scored and len(result["skipped"]) == skipped
    assert result["macro_f1"] >= bound, stdout
    classes = {c["action"]: c["f1"] for c in result["classes"]}
    for action in KIT_CLASSES:  # no class is given up for the mean
        assert classes[action] >= 0.6, (action, stdout)
