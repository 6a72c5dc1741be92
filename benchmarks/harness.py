"""Measuring and reporting for the benchmarks: best-of-N timings, peak memory, targets."""

from __future__ import annotations

import gc
import time
import tracemalloc
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any


@dataclass(frozen=True)
class Timing:
    """Best wall and CPU seconds over the repeats, and the peak of traced memory (MB) of one run."""

    wall: float
    cpu: float
    peak_mb: float
    result: Any = None


def measure(fn: Callable[[], Any], repeat: int = 3, *, memory: bool = True) -> Timing:
    """Run ``fn`` ``repeat`` times; keep the best times. Memory is traced in one extra run."""
    walls, cpus, result = [], [], None
    for _ in range(repeat):
        gc.collect()
        w0, c0 = time.perf_counter(), time.process_time()
        result = fn()
        walls.append(time.perf_counter() - w0)
        cpus.append(time.process_time() - c0)
    peak = 0.0
    if memory:
        gc.collect()
        tracemalloc.start()
        fn()
        peak = tracemalloc.get_traced_memory()[1] / 1e6
        tracemalloc.stop()
    return Timing(min(walls), min(cpus), peak, result)


@dataclass
class Row:
    benchmark: str
    measure: str
    value: float
    unit: str
    target: str = ""
    ok: bool | None = None


@dataclass
class Report:
    """Rows of figures; a row with a target records whether it was met."""

    rows: list[Row] = field(default_factory=list)

    def add(self, benchmark: str, measure: str, value: float, unit: str, *, at_most: float | None = None,
            at_least: float | None = None) -> None:
        ok, target = None, ""
        if at_most is not None:
            ok, target = value <= at_most, f"≤ {at_most:g}"
        if at_least is not None:
            ok, target = value >= at_least, f"≥ {at_least:g}"
        self.rows.append(Row(benchmark, measure, value, unit, target, ok))

    @property
    def missed(self) -> list[Row]:
        return [r for r in self.rows if r.ok is False]
