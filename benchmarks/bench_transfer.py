"""Tuning that cannot fool itself: grounding thresholds tuned on one sensor's KIT takes, scored on the other's.

The two KIT-layout sets of ``../shared``: ZED subject 2 (RGB-D, 30 Hz, segmented boxes, 10 takes)
and OptiTrack subject 0 (motion capture, 60 Hz, fixed boxes around tracked bodies; 8 of its 10
takes, two ground-truth files being faulty). Tuning is a coordinate search over physical
thresholds (:data:`GRID`): starting from the defaults, each parameter in turn takes the value of its
grid that gives the best frame-level macro-F1 on the tuning set, the others kept (one pass; ties
keep the default). The tuned configuration is then scored on the *other* set. Both directions are
run; the defaults are scored on each set and on both pooled.

Rows: macro-F1 of the defaults per set and pooled, of each tuning on its own set and on the other
(targets: ZED ≥ 0.85, OptiTrack ≥ 0.80 with the defaults; ≥ 0.78 after transfer), then F1 per
class and macro-F1 per hand of each. The tuned configurations are written to
``build/transfer/tuned-on-<set>.toml`` (``tests/kg/tuned/`` holds the ones the test suite scores).
About ten minutes on two cores.
"""

from __future__ import annotations

import dataclasses
import os
from pathlib import Path
from typing import Any

from activitykg.grounding import config as grounding_config
from activitykg.grounding.config import GroundingConfig
from activitykg.grounding.readers import discover
from activitykg.kg.evaluate import Evaluation, HandLabels, Take, evaluate_files, load_mapping, score
from activitykg.kg.pipeline import KG_GROUNDING
from benchmarks.harness import Report
from tests import shared

#: The thresholds searched, each with the values tried (the default among them): physical quantities.
GRID: dict[str, tuple[float, ...]] = {
    "topology.touch_tolerance": (0.005, 0.01, 0.02),
    "distance.adjacent": (0.03, 0.05, 0.08),
    "motion.speed": (0.03, 0.05, 0.08),
    "motion.approach_speed": (0.03, 0.05, 0.08),
    "motion.smoothing": (0.3, 0.5, 0.8),
    "motion.carry_distance": (0.05, 0.1, 0.15),
    "motion.cyclic_ratio": (2.0, 2.5, 3.5),
    "fluents.min_duration": (0.1, 0.2, 0.3),
}
#: The two sets: folder in the shared data and the reader options they need.
SETS: dict[str, tuple[Path, dict[str, object]]] = {
    "zed": (shared.KIT, {}),
    "optitrack": (shared.OPTITRACK / "optitrack_derived_data", {"rate": 60.0}),
}
OUT = Path("build/transfer")


def with_value(config: GroundingConfig, key: str, value: float) -> GroundingConfig:
    """``config`` with one ``section.field`` threshold changed."""
    section, name = key.split(".")
    return dataclasses.replace(config, **{section: dataclasses.replace(getattr(config, section), **{name: value})})


def value_of(config: GroundingConfig, key: str) -> Any:
    section, name = key.split(".")
    return getattr(getattr(config, section), name)


def takes_of(name: str, config: GroundingConfig) -> list[Take]:
    """The scored takes of one set under a grounding configuration (faulty takes left out)."""
    folder, options = SETS[name]
    paths = discover(shared.dataset(folder), "kit")
    takes, _ = evaluate_files(paths, "kit", options, load_mapping("kit"), workers=os.cpu_count() or 1,
                              grounding=config)
    return takes


def tune(name: str) -> tuple[GroundingConfig, list[str]]:
    """The coordinate search on one set: the tuned configuration and what it changed."""
    mapping = load_mapping("kit")
    best = KG_GROUNDING
    best_f1 = score(takes_of(name, best), mapping).macro_f1
    changed = []
    for key, values in GRID.items():
        start = value_of(best, key)
        for value in values:
            if value == start:
                continue
            candidate = with_value(best, key, value)
            f1 = score(takes_of(name, candidate), mapping).macro_f1
            if f1 > best_f1:
                best, best_f1 = candidate, f1
        if value_of(best, key) != start:
            changed.append(f"{key} = {value_of(best, key)}")
    return best, changed


def by_hand(takes: list[Take], side: str) -> list[Take]:
    """The takes with only the hands of one side (``left`` or ``right``)."""
    def keep(h: HandLabels) -> bool:
        return side in h.hand.lower()
    return [dataclasses.replace(t, hands=[h for h in t.hands if keep(h)]) for t in takes]


def add_scores(report: Report, label: str, takes: list[Take], at_least: float | None = None) -> Evaluation:
    mapping = load_mapping("kit")
    evaluation = score(takes, mapping)
    report.add("transfer", f"{label}: macro-F1", evaluation.macro_f1, "", at_least=at_least)
    for c in evaluation.classes:
        if c.support:
            report.add("transfer", f"{label}: F1 {c.action}", c.f1, "")
    for side in ("left", "right"):
        report.add("transfer", f"{label}: macro-F1 {side} hand", score(by_hand(takes, side), mapping).macro_f1, "")
    return evaluation


def run(report: Report) -> None:
    defaults = {name: takes_of(name, KG_GROUNDING) for name in SETS}
    add_scores(report, "defaults on zed", defaults["zed"], at_least=0.85)
    add_scores(report, "defaults on optitrack", defaults["optitrack"], at_least=0.80)
    add_scores(report, "defaults pooled", defaults["zed"] + defaults["optitrack"])
    OUT.mkdir(parents=True, exist_ok=True)
    for tuned_on, scored_on in (("zed", "optitrack"), ("optitrack", "zed")):
        config, changed = tune(tuned_on)
        (OUT / f"tuned-on-{tuned_on}.toml").write_text(
            f"# Tuned on {tuned_on} by `python -m benchmarks transfer`: {'; '.join(changed) or 'the defaults'}\n"
            + grounding_config.to_toml(config), encoding="utf-8")
        print(f"tuned on {tuned_on}: {', '.join(changed) or 'the defaults kept'}")
        add_scores(report, f"tuned on {tuned_on}, on {tuned_on}", takes_of(tuned_on, config))
        add_scores(report, f"tuned on {tuned_on}, on {scored_on}", takes_of(scored_on, config), at_least=0.78)
