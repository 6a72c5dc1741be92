"""Grounding speed and memory on synthetic random-walk scenes, against a per-pair Python loop (QSRlib's way).

Scenes (30 Hz): 20 entities × 1800 frames (one minute), and 35 entities — one Kinect v2 person's 25
joints as body parts, with facings, plus 10 objects — × 1800 frames; all pairs. Sets:

(a) RCC-8 + QDC distance bins + approaching / receding + moving / stationary (target < 0.5 s;
    QSRlib, looping per frame per pair, needs about 170 s for this work);
(b) every relation family of the catalogue (target < 3 s);

each including the fluent extraction (debouncing and intervals), which is also timed on its own.
The baseline computes set (a) with a straightforward Python loop per frame and pair over a slice
of the frames, extrapolated to the whole scene, in the same run. The cost of 1 to 60 minutes of
recording shows whether grounding is linear in frames (target: 60 minutes ≤ 1.5 × 60 one-minute
runs). Memory: the peak resident set of a fresh process that grounds 60 minutes of 20 entities with
every family (target ≤ 1 GB), beside the size of its input (the histories' arrays) and the resident
set once the input is made (Linux's ``/proc``: the peak is counted from there, since making the
random walks needs more than grounding); the figures of the one-minute scenes are numpy's traced
allocations.
"""

from __future__ import annotations

import dataclasses
import json
import math
import subprocess
import sys
import time

import numpy as np

from activitykg.families import family
from activitykg.grounding.config import GroundingConfig
from activitykg.grounding.fluents import FluentBuilder
from activitykg.grounding.geometry import sphere_boxes
from activitykg.grounding.ground import ground_histories
from activitykg.grounding.histories import EntityHistory, Histories
from activitykg.grounding.recording import Kind, Space
from activitykg.grounding.relations.rcc import rcc8_boxes
from benchmarks.harness import Report, measure

RATE = 30.0
SPACE = Space(3, "m", "+z", "world")
SET_A = GroundingConfig(relations=("rcc8:*", "qdc:*", "motion:approaching", "motion:receding", "motion:moving",
                                   "motion:stationary"), fluents=GroundingConfig().fluents)
SET_B = GroundingConfig()


def random_walk(rng: np.random.Generator, frames: int, n: int, step: float = 0.004) -> np.ndarray:
    """``(T, n, 3)`` positions wandering on a 2 m table-top scene, with pauses (so motion starts and stops)."""
    moving = rng.random((frames // 30 + 1, n)) < 0.5  # each second, half of the entities move
    steps = rng.normal(0.0, step, (frames, n, 3)) * np.repeat(moving, 30, axis=0)[:frames, :, None]
    return rng.uniform(-1.0, 1.0, (1, n, 3)) + np.cumsum(steps, axis=0)


def scene(n_entities: int, frames: int, *, body_parts: int = 0, seed: int = 0) -> Histories:
    """Random-walk histories: ``body_parts`` small oriented boxes (joints) and the rest objects."""
    rng = np.random.default_rng(seed)
    centres = random_walk(rng, frames, n_entities)
    entities = []
    for i in range(n_entities):
        is_part = i < body_parts
        size = rng.uniform(0.03, 0.06) if is_part else rng.uniform(0.05, 0.3)
        forward = None
        if is_part:
            heading = np.cumsum(rng.normal(0.0, 0.02, frames))
            forward = np.stack([np.cos(heading), np.sin(heading), np.zeros(frames)], axis=1)
        entities.append(EntityHistory(f"part_{i}" if is_part else f"object_{i}", Kind.BODY_PART if is_part
                                      else Kind.OBJECT, "joint" if is_part else "object", None,
                                      sphere_boxes(centres[:, i], size / 2), centres[:, i], forward))
    return Histories.stack(entities, np.arange(frames) / RATE, np.arange(frames), SPACE)


def python_loop_set_a(h: Histories, frames: int) -> int:
    """Set (a) per frame and per pair in plain Python, as QSRlib computes it; returns the relations found."""
    cfg = SET_A
    tol, far, near = cfg.topology.touch_tolerance, cfg.distance.far, cfg.distance.adjacent
    boxes = h.boxes[:frames].tolist()
    points = h.points[:frames].tolist()
    found = 0
    n = h.n_entities
    for t in range(1, frames):
        for i in range(n):
            vi = [(points[t][i][k] - points[t - 1][i][k]) * RATE for k in range(3)]
            found += math.sqrt(sum(v * v for v in vi)) > cfg.motion.speed  # moving / stationary
            for j in range(i + 1, n):
                (alo, ahi), (blo, bhi) = boxes[t][i], boxes[t][j]
                sep = [max(alo[k] - bhi[k], blo[k] - ahi[k]) for k in range(3)]
                gap = math.sqrt(sum(max(s, 0.0) ** 2 for s in sep))
                if gap > tol:
                    rel = "dc"
                elif not all(s < -tol for s in sep):
                    rel = "ec"
                else:
                    a_in = all(alo[k] >= blo[k] - tol and ahi[k] <= bhi[k] + tol for k in range(3))
                    b_in = all(blo[k] >= alo[k] - tol and bhi[k] <= ahi[k] + tol for k in range(3))
                    tangent = any(abs(alo[k] - blo[k]) <= tol or abs(ahi[k] - bhi[k]) <= tol for k in range(3))
                    rel = "eq" if a_in and b_in else ("tpp" if tangent else "ntpp") if a_in else (
                        "tppi" if tangent else "ntppi") if b_in else "po"
                qdc = "adjacent" if gap < near else "near" if gap < far else "far"
                d = [points[t][j][k] - points[t][i][k] for k in range(3)]
                norm = math.sqrt(sum(x * x for x in d)) or 1.0
                closing = sum(vi[k] * d[k] for k in range(3)) / norm
                found += len(rel) + len(qdc) + (closing > cfg.motion.approach_speed)
    return found


def fluent_extraction(h: Histories) -> int:
    """Debounce and cut into intervals RCC-8 codes of every pair and nine more code arrays: rows made."""
    i, j = np.triu_indices(h.n_entities, k=1)
    codes = rcc8_boxes(h.boxes[:, i], h.boxes[:, j], 0.01)
    builder = FluentBuilder(h.ids, h.times, h.frames, 0.2)
    for _ in range(10):
        builder.family(family("rcc8"), codes, i, j)
    return len(builder.table())


#: Frames of the per-pair Python loop actually run; its time is extrapolated to the whole recording.
SLICE_FRAMES = 31


def run(report: Report) -> None:
    twenty = scene(20, 1800)
    body = scene(35, 1800, body_parts=25)
    for label, h in (("20 entities × 1800 frames", twenty), ("35 entities × 1800 frames", body)):
        a = measure(lambda h=h: len(ground_histories(h, SET_A)))
        b = measure(lambda h=h: len(ground_histories(h, SET_B)), repeat=2)
        pairs = h.n_entities * (h.n_entities - 1) // 2
        report.add("grounding", f"{label} ({pairs} pairs): (a) rcc8+qdc+approach+moving, CPU", a.cpu, "s",
                   at_most=0.5)
        report.add("grounding", f"{label}: (a) peak traced memory", a.peak_mb, "MB", at_most=1000)
        report.add("grounding", f"{label}: (b) every family ({b.result} intervals), CPU", b.cpu, "s", at_most=3.0)
        report.add("grounding", f"{label}: (b) peak traced memory", b.peak_mb, "MB", at_most=1000)
        fluents = measure(lambda h=h: fluent_extraction(h))
        report.add("grounding", f"{label}: fluent extraction of 10 × {pairs} pair code arrays, CPU",
                   fluents.cpu, "s")
        loop = measure(lambda h=h: python_loop_set_a(h, SLICE_FRAMES), repeat=1, memory=False)
        extrapolated = loop.cpu * (h.n_frames - 1) / (SLICE_FRAMES - 1)
        report.add("grounding", f"{label}: baseline per-pair Python loop, (a), extrapolated", extrapolated, "s")
        report.add("grounding", f"{label}: baseline / ours, (a)", extrapolated / a.cpu, "×", at_least=5)
        report.add("grounding", f"{label}: baseline per pair-frame", 1e6 * extrapolated / (pairs * h.n_frames),
                   "µs")
    one = scene(20, 1800, seed=1)
    minute = measure(lambda: len(ground_histories(one, SET_A)), repeat=5, memory=False)
    for minutes in (10, 60):
        long = scene(20, 1800 * minutes, seed=1)
        timing = measure(lambda long=long: len(ground_histories(long, SET_A)), repeat=2, memory=False)
        report.add("grounding", f"20 entities, {minutes} min: (a) CPU", timing.cpu, "s")
        report.add("grounding", f"20 entities, {minutes} min / ({minutes} × 1 min)",
                   timing.cpu / (minutes * minute.cpu), "×", at_most=1.5)
        del long
    child = subprocess.run([sys.executable, "-m", "benchmarks.bench_grounding", "rss", "60"], check=True,
                           capture_output=True, text=True)
    rss = json.loads(child.stdout)
    label = "20 entities, 60 min, (b) every family"
    report.add("grounding", f"{label}: input (histories' arrays)", rss["input_mb"], "MB")
    report.add("grounding", f"{label}: resident set with the input made", rss["input_rss_mb"], "MB")
    report.add("grounding", f"{label} ({rss['intervals']} intervals, {rss['seconds']:.0f} s): peak resident set",
               rss["peak_rss_mb"], "MB", at_most=1000)


def peak_resident_set(minutes: int) -> dict[str, float]:
    """Ground ``minutes`` of 20 random-walk entities with every family in this process: the input's size
    (the histories' arrays), the resident set once it is made, and the peak resident set while grounding
    (MB; Linux: the peak is reset after the input is made, whose random walks need more than it keeps)."""
    h = scene(20, 1800 * minutes, seed=1)
    arrays = [getattr(h, f.name) for f in dataclasses.fields(h)]
    arrays += [a for a in h.outlines if a is not None]
    size = sum(a.nbytes for a in arrays if isinstance(a, np.ndarray))
    made = _status_mb("VmRSS")
    with open("/proc/self/clear_refs", "w") as clear:
        clear.write("5")  # resets the peak resident set (VmHWM) to the current one
    started = time.perf_counter()
    intervals = len(ground_histories(h, SET_B))
    return {"input_mb": size / 1e6, "input_rss_mb": made, "peak_rss_mb": _status_mb("VmHWM"),
            "intervals": intervals, "seconds": time.perf_counter() - started}


def _status_mb(field: str) -> float:
    """A memory figure of this process from ``/proc/self/status`` (kB there), in MB."""
    with open("/proc/self/status") as status:
        for line in status:
            if line.startswith(f"{field}:"):
                return int(line.split()[1]) * 1024 / 1e6
    raise KeyError(f"/proc/self/status has no {field}")


if __name__ == "__main__" and sys.argv[1:2] == ["rss"]:
    print(json.dumps(peak_resident_set(int(sys.argv[2]))))
