"""Building on a Dask cluster against local worker processes: the ten real ZED takes, end to end through the CLI.

``activitykg build TAKES --workers 2`` (the baseline) and ``activitykg build TAKES --scheduler local:2`` (a Dask
``LocalCluster`` of two worker processes, started by the command) build the same takes with the default
classifier into fresh on-disk stores, in the same run: three rounds, the order of the two swapped every round
(the machine is shared: its load drifts), best of three each. Each time is the whole command, start-up and
shut-down of the cluster included: what a user waits for. The target is the Dask path within 1.25× of the local
time.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from benchmarks.harness import Report
from tests import shared

#: The two ways of building, as ``activitykg build`` options.
WAYS = {"--workers 2": ("--workers", "2"), "--scheduler local:2": ("--scheduler", "local:2")}
REPEAT = 3


def _command() -> str:
    found = shutil.which("activitykg", path=os.path.dirname(sys.executable))
    if found is None:
        raise RuntimeError("the activitykg console script is not installed beside this Python (make bench installs it)")
    return found


def _seconds(command: list[str]) -> float:
    """Wall seconds of one build, which must succeed."""
    started = time.perf_counter()
    done = subprocess.run(command, capture_output=True, text=True, check=False)
    seconds = time.perf_counter() - started
    if done.returncode != 0:
        raise RuntimeError(f"{' '.join(command)} failed ({done.returncode}): {done.stderr[-2000:]}")
    return seconds


def run(report: Report) -> None:
    takes = shared.dataset(shared.KIT_TAKES)
    count = len([p for p in takes.iterdir() if p.name.startswith("take_")])
    best = dict.fromkeys(WAYS, float("inf"))
    with tempfile.TemporaryDirectory() as tmp:
        for attempt in range(REPEAT):
            order = list(WAYS.items()) if attempt % 2 == 0 else list(reversed(WAYS.items()))
            for index, (way, options) in enumerate(order):
                store = Path(tmp) / f"kg-{attempt}-{index}"
                seconds = _seconds([_command(), "build", str(takes), "--store", str(store), *options])
                best[way] = min(best[way], seconds)
    for way, seconds in best.items():
        report.add("cluster", f"{count} ZED takes, build {way}", count / seconds, "takes/s")
    local, dask = best["--workers 2"], best["--scheduler local:2"]
    report.add("cluster", "baseline: --workers 2, whole command", local, "s")
    report.add("cluster", "--scheduler local:2, whole command", dask, "s")
    report.add("cluster", "--scheduler local:2 time / --workers 2 time", dask / local, "×", at_most=1.25)
