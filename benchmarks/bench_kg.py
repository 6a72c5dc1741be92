"""The knowledge graph on the ten real KIT takes: each stage per take, the classifier against the rules,
loading against raw ``bulk_load``, and the CLI's wall time against the sum of its stages.

1. **Stages** of :func:`activitykg.kg.pipeline.build` per take (read, ground, populate, rules,
   classify) and the triples of its graphs; per take the classify / rules ratio of the same run
   (target ≤ 1).
2. **Loading** into an on-disk store: :func:`activitykg.kg.pipeline.load_into` of every take (with the
   ontology it installs) against pyoxigraph's own ``bulk_load`` of the very same N-Triples (the
   ontology's included) into a fresh on-disk store, take by take, alternating which goes first, in
   five runs; the ratio bulk_load time / load_into time of each run, the smallest reported (target
   ≥ 0.8).
   Then the transactional path of a store that holds the graphs already (replacing them).
3. **The classifier alone** on the first take, and on four renamed copies of it in one graph: the
   compiled OWL 2 RL closure (:func:`activitykg.kg.classification.inferred`) against the general OWL
   2 RL reasoner it replaced (``reasonable``, the TBox it read then: :func:`tests.support.reasonable_closure`,
   the closure's classes kept), best of 3 / 1 runs in the same process.
4. **The CLI**: ``activitykg build TAKE --store S`` in a fresh process, its wall time against the sum
   of the same stages (read, ground, populate, rules, classify, load into a new store: open, load, close)
   timed one by one in a fresh process without the CLI (``python -m benchmarks.kg_stages TAKE STORE``,
   which imports only what the command imports before its first stage, so that both pay the same
   first-call costs inside the stages). The package is byte-compiled first (as an installed wheel is:
   with ``PYTHONDONTWRITEBYTECODE`` an editable install would compile its modules on every start), one
   untimed run of each warms the file cache, then seven alternating pairs; the target is the smallest wall
   over the smallest sum (≤ 1.3), the median of the pairs' own ratios beside it. The start-up alone is
   ``python -c "import activitykg.kg.cli"`` and ``activitykg --help``, smallest of seven.
"""

from __future__ import annotations

import compileall
import importlib
import json
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pyoxigraph as ox

from activitykg.grounding.readers import kit, read
from activitykg.kg.classification import inferred
from activitykg.kg.pipeline import Built, Settings, build, load_into
from activitykg.kg.store import GraphStore
from activitykg.kg.tbox import ontology_ntriples
from activitykg.ontology.namespaces import ONTOLOGY, RDF
from benchmarks.harness import Report, measure
from tests import shared
from tests.support import reasonable_closure

STAGES = ("ground", "populate", "rules", "classify")
LOAD_RUNS = 5
CLI_RUNS = 7


def run(report: Report) -> None:
    takes = kit.find_takes(shared.dataset(shared.KIT_TAKES))
    settings = Settings()
    totals = dict.fromkeys(("read", *STAGES), 0.0)
    builts: list[Built] = []
    for take in takes:
        started = time.perf_counter()
        recording = read(take)
        totals["read"] += time.perf_counter() - started
        built = build(recording, settings)
        for step in STAGES:
            totals[step] += built.seconds[step]
        builts.append(built)
        report.add("kg", f"{take.name}: triples (recording + inferred graph)", built.triples, "")
        report.add("kg", f"{take.name}: classify / rules", built.seconds["classify"] / built.seconds["rules"], "×",
                   at_most=1.0)
    n = len(takes)
    for step in ("read", *STAGES):
        label = f"KIT per take: {step} ({settings.classifier} classifier)" if step == "classify" else \
            f"KIT per take: {step}"
        report.add("kg", label, totals[step] / n, "s")
    _loading(report, builts)
    _classifiers(report, builts[0])
    _cli(report, takes[0])


def _loading(report: Report, builts: list[Built]) -> None:
    triples = sum(b.triples for b in builts) + ontology_ntriples().count(b"\n")
    ratios, ours_best, raw_best = [], float("inf"), float("inf")
    for attempt in range(LOAD_RUNS):
        ours, raw = _load_both(builts, attempt)
        ratios.append(raw / ours)
        ours_best, raw_best = min(ours_best, ours), min(raw_best, raw)
    report.add("kg", "load_into new graphs (on disk), best of 5", triples / ours_best, "triples/s")
    report.add("kg", "baseline: pyoxigraph bulk_load of the same N-Triples, best of 5", triples / raw_best, "triples/s")
    report.add("kg", "load_into / bulk_load speed, smallest of 5 runs", min(ratios), "×", at_least=0.8)
    report.add("kg", "load_into / bulk_load speed, median of 5 runs", sorted(ratios)[len(ratios) // 2], "×")
    with tempfile.TemporaryDirectory() as tmp:
        store = GraphStore(Path(tmp) / "kg")
        for built in builts[:3]:
            load_into(store, built)
        started = time.perf_counter()
        for built in builts[:3]:  # loading again replaces every graph: one transaction per recording
            load_into(store, built)
        replace = time.perf_counter() - started
        store.close()
    report.add("kg", "load_into replacing existing graphs (one transaction)", sum(b.triples for b in builts[:3])
               / replace, "triples/s")


def _load_both(builts: list[Built], attempt: int) -> tuple[float, float]:
    """Seconds of :func:`load_into` and of raw ``bulk_load`` for every take into fresh on-disk stores, take
    by take, which goes first alternating (so that both see the same moments of a shared machine)."""
    with tempfile.TemporaryDirectory() as tmp:
        ours, raw = GraphStore(Path(tmp) / "ours"), ox.Store(str(Path(tmp) / "raw"))
        seconds = [0.0, 0.0]
        for k, built in enumerate(builts):
            for which in ((0, 1) if (k + attempt) % 2 == 0 else (1, 0)):
                started = time.perf_counter()
                if which == 0:
                    load_into(ours, built)
                else:
                    if k == 0:  # what load_into installs into a new store
                        raw.bulk_load(ontology_ntriples(), ox.RdfFormat.N_TRIPLES, to_graph=ox.NamedNode(str(ONTOLOGY)))
                    for graph in built.graphs:
                        raw.bulk_load(graph.ntriples, ox.RdfFormat.N_TRIPLES, to_graph=ox.NamedNode(graph.graph))
                    raw.flush()
                seconds[which] += time.perf_counter() - started
        ours.close()
        del raw
    return seconds[0], seconds[1]


def _classifiers(report: Report, built: Built) -> None:
    graph, data = built.graph, built.graphs[0].ntriples
    copies = b"".join(data.replace(graph.encode(), f"{graph}-copy{k}".encode()) for k in range(4))
    for label, abox in (("KIT take 0", data), ("KIT take 0 ×4 (renamed copies, one graph)", copies)):
        ours = measure(lambda abox=abox: inferred(graph, abox, "rl"), repeat=3, memory=False)
        theirs = measure(lambda abox=abox: _reasonable_types(abox), repeat=1, memory=False)
        triples = abox.count(b"\n")
        report.add("kg", f"classify {label} ({triples} triples): compiled OWL 2 RL", ours.wall, "s")
        report.add("kg", f"classify {label}: baseline reasonable 0.4.4", theirs.wall, "s")
        report.add("kg", f"classify {label}: reasonable / compiled", theirs.wall / ours.wall, "×")


def _reasonable_types(abox: bytes) -> int:
    """What the ``rl`` classifier did before it was compiled: reasonable's closure, its classes kept."""
    _, closure = reasonable_closure(abox)
    return sum(1 for _, predicate, _ in closure if predicate == RDF.type)


def _cli(report: Report, take: Path) -> None:
    _byte_compiled()
    walls, sums = [], []
    with tempfile.TemporaryDirectory() as tmp:  # one of each untimed: the take and the modules in the file cache
        _cli_build(take, Path(tmp) / "warm-cli")
        _stages(take, Path(tmp) / "warm-stages")
    for attempt in range(CLI_RUNS):
        with tempfile.TemporaryDirectory() as tmp:
            for what in (("cli", "stages") if attempt % 2 == 0 else ("stages", "cli")):
                if what == "cli":
                    walls.append(_cli_build(take, Path(tmp) / "cli"))
                else:
                    sums.append(sum(_stages(take, Path(tmp) / "stages").values()))
    pairs = [wall / stages for wall, stages in zip(walls, sums, strict=True)]
    imports = min(_seconds([sys.executable, "-c", "import activitykg.kg.cli"]) for _ in range(CLI_RUNS))
    helps = min(_seconds([sys.executable, "-m", "activitykg", "--help"]) for _ in range(CLI_RUNS))
    report.add("kg", f"CLI build {take.name}: wall (fresh process, new store), best of {CLI_RUNS}", min(walls), "s")
    report.add("kg", f"CLI build {take.name}: sum of its stages (read … load), best of {CLI_RUNS}", min(sums), "s")
    report.add("kg", f"CLI: start-up (interpreter and `import activitykg.kg.cli`), best of {CLI_RUNS}", imports, "s")
    report.add("kg", f"CLI: `activitykg --help`, best of {CLI_RUNS}", helps, "s")
    report.add("kg", f"CLI wall / sum of stages, median of the {CLI_RUNS} alternating pairs", statistics.median(pairs),
               "×")
    report.add("kg", f"CLI wall / sum of stages, best over best of {CLI_RUNS} alternating pairs",
               min(walls) / min(sums), "×", at_most=1.3)


def _byte_compiled() -> None:
    """Byte-compile the package, as installing a wheel does (an editable install under
    ``PYTHONDONTWRITEBYTECODE`` would otherwise compile every module it imports, on every start)."""
    for name in ("activitykg", "activitykg.grounding", "activitykg.kg", "activitykg.ontology"):
        for folder in importlib.import_module(name).__path__:
            compileall.compile_dir(folder, quiet=1)


def _cli_build(take: Path, store: Path) -> float:
    return _seconds([sys.executable, "-m", "activitykg", "build", str(take), "--store", str(store)])


def _stages(take: Path, store: Path) -> dict[str, float]:
    out = subprocess.run([sys.executable, "-m", "benchmarks.kg_stages", str(take), str(store)], check=True,
                         capture_output=True, text=True)
    return json.loads(out.stdout)


def _seconds(command: list[str]) -> float:
    """Wall seconds of a command in a fresh process (its output captured)."""
    started = time.perf_counter()
    subprocess.run(command, check=True, capture_output=True)
    return time.perf_counter() - started


if __name__ == "__main__" and sys.argv[1:2] == ["cli"]:  # ``python -m benchmarks.bench_kg cli``: part 4 alone
    alone = Report()
    _cli(alone, kit.find_takes(shared.dataset(shared.KIT_TAKES))[0])
    for row in alone.rows:
        print(f"{row.measure}: {row.value:.3f} {row.unit} {row.target} {'' if row.ok is None else row.ok}")
