"""The generated pass-the-cup scene under tracking noise and dropped frames: how often the interactions fail.

Cells: Gaussian tracking noise of 0, 1, 2 and 3 cm on joints and boxes × 0, 10 and 20 % of the frames
dropped; in each, seeds 0–49 of :func:`activitykg.grounding.scenes.pass_the_cup`, both routes (over
and around the laptop): 100 recordings, each built through the real pipeline. A recording fails
when :func:`activitykg.kg.matching.mismatches` finds anything: an interaction of the ground truth
missing (or found twice), a boundary more than 0.2 s off, wrong participants, or an interaction of
the scored labels that did not happen. Rows: the failure rate per cell (targets: 0 clean, at most
5 % at 2 cm and 10 %), and per cell the commonest kinds of mismatch: 1,200 builds, the longest benchmark.
"""

from __future__ import annotations

import multiprocessing
import os
import re
from collections import Counter
from concurrent.futures import ProcessPoolExecutor

from benchmarks.harness import Report

NOISE = (0.0, 0.01, 0.02, 0.03)
DROP = (0.0, 0.1, 0.2)
SEEDS = range(50)
ROUTES = ("over", "around")
LABELS = ("reach_for", "pick_up", "passing_over", "retreat", "put_down")


def failures(seed: int, route: str, noise: float, drop: float) -> list[str]:
    """The mismatches of one generated recording (the unit of work of a worker process)."""
    from activitykg.grounding.scenes import pass_the_cup
    from activitykg.kg.matching import found_interactions, mismatches
    from activitykg.kg.pipeline import Settings, build
    from activitykg.kg.store import GraphStore

    recording = pass_the_cup(seed, route=route, noise=noise, drop=drop)
    built = build(recording, Settings(classifier="none"))
    store = GraphStore(None)
    store.replace_graphs(built.graphs[:1])
    return mismatches(recording, found_interactions(store, built.graph), LABELS)


def kind(problem: str) -> str:
    """A mismatch without its numbers: what kind of failure it is."""
    problem = re.sub(r"found at [\d.]+–[\d.]+ s", "a boundary more than 0.2 s off", problem)
    return re.sub(r"\s*\([\d.]+–[\d.]+ s\)|\s*\[[^]]*\]", "", problem).strip()


def run(report: Report) -> None:
    cells = [(noise, drop) for noise in NOISE for drop in DROP]
    jobs = [(seed, route, noise, drop) for noise, drop in cells for seed in SEEDS for route in ROUTES]
    context = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(max_workers=os.cpu_count() or 1, mp_context=context) as pool:
        results = list(pool.map(failures, *zip(*jobs, strict=True), chunksize=8))
    print("failures per cell (recordings with any mismatch, of", len(SEEDS) * len(ROUTES), "):")
    print("noise \\ dropped " + "".join(f"{drop:>8.0%}" for drop in DROP))
    for noise in NOISE:
        rates = []
        for drop in DROP:
            cell = [r for (s, ro, n, d), r in zip(jobs, results, strict=True) if (n, d) == (noise, drop)]
            rate = 100.0 * sum(bool(r) for r in cell) / len(cell)
            rates.append(rate)
            target = {"at_most": 0.0} if (noise, drop) == (0.0, 0.0) else \
                {"at_most": 5.0} if (noise, drop) == (0.02, 0.1) else {}
            report.add("scene sweep", f"failures, noise {noise * 100:g} cm, {drop:.0%} dropped", rate, "%", **target)
            kinds = Counter(kind(p) for r in cell for p in r)
            for what, count in kinds.most_common(3):
                report.add("scene sweep", f"  noise {noise * 100:g} cm, {drop:.0%} dropped: {what}", count, "times")
        print(f"{noise * 100:>5g} cm        " + "".join(f"{rate:>7.0f}%" for rate in rates))
