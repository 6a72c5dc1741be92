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
   of the same stages (read, ground, populate, rules, classify, load into a new store) timed in a
   fresh process without the CLI (``python -m benchmarks.bench_kg stages TAKE STORE``), so that both
   pay the same first-call costs; three alternating runs, the smallest of each (target ≤ 1.3).
"""

from __future__ import annotations

import json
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
CLI_RUNS = 3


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
    walls, sums = [], []
    for attempt in range(CLI_RUNS):
        with tempfile.TemporaryDirectory() as tmp:
            for what in (("cli", "stages") if attempt % 2 == 0 else ("stages", "cli")):
                if what == "cli":
                    started = time.perf_counter()
                    subprocess.run([sys.executable, "-m", "activitykg", "build", str(take), "--store",
                                    str(Path(tmp) / "cli")], check=True, capture_output=True)
                    walls.append(time.perf_counter() - started)
                else:
                    out = subprocess.run([sys.executable, "-m", "benchmarks.bench_kg", "stages", str(take),
                                          str(Path(tmp) / "stages")], check=True, capture_output=True, text=True)
                    sums.append(sum(json.loads(out.stdout).values()))
    started = time.perf_counter()
    subprocess.run([sys.executable, "-c", "import activitykg.kg.cli"], check=True)
    start_up = time.perf_counter() - started
    report.add("kg", f"CLI build {take.name}: wall (fresh process, new store), best of {CLI_RUNS}", min(walls), "s")
    report.add("kg", f"CLI build {take.name}: sum of its stages (read … load), best of {CLI_RUNS}", min(sums), "s")
    report.add("kg", "CLI: start-up (interpreter and `import activitykg.kg.cli`)", start_up, "s")
    report.add("kg", "CLI wall / sum of stages", min(walls) / min(sums), "×", at_most=1.3)


def stages(take: Path, folder: Path) -> dict[str, float]:
    """The stages of ``activitykg build TAKE --store FOLDER``, timed one by one in this process."""
    started = time.perf_counter()
    recording = read(take)
    seconds = {"read": time.perf_counter() - started}
    built = build(recording, Settings())
    seconds |= {step: built.seconds[step] for step in STAGES}
    store = GraphStore(folder)
    started = time.perf_counter()
    load_into(store, built)
    seconds["load"] = time.perf_counter() - started
    store.close()
    return seconds


if __name__ == "__main__" and sys.argv[1:2] == ["stages"]:
    print(json.dumps(stages(Path(sys.argv[2]), Path(sys.argv[3]))))
