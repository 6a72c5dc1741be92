"""``activitykg constraints``: qualitative (calculus) reasoning — closure and consistency of constraint networks.

Not to be confused with OWL classification (``build --classifier``). ``activitykg reason`` is the
old name of this group and still works in this release, with a note.

``constraints networks FILE.csp --calculus C [--consistency]`` runs on networks in GQR's file format
(the usual benchmarks of qualitative reasoners): one tab-separated line per network on stdout,
``INDEX  HEADER  closed|not-closed`` (or ``consistent|inconsistent``), and a summary with the
time taken on stderr, so that stdout stays a clean table.

``constraints consistency`` and ``constraints closure`` reason over a knowledge graph (:mod:`activitykg.kg.constraints`,
:mod:`activitykg.kg.qualitative`): the constraints asserted in it together with the relations grounded from
data (and the constraints ``constraints assert`` keeps in ``<graph>/asserted``). ``consistency``
prints one line per graph and calculus, ``GRAPH  CALCULUS  consistent|inconsistent SUMMARY``, each
conflict below its line, and exits with status 1 when any graph is inconsistent;
``closure`` writes what follows into ``<graph>/closure`` (replacing what an earlier run wrote).
"""

from __future__ import annotations

import sys
import time
from enum import StrEnum
from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer
from rich.progress import Progress, SpinnerColumn, TextColumn, TimeElapsedColumn

from activitykg.errors import ConfigError
from activitykg.kg.cli.common import StoreOption, errors
from activitykg.kg.locations import DEFAULT_STORE, open_store
from activitykg.kg.named_queries import graphs_named
from activitykg.kg.store import GraphData, Store, StoreError, solutions
from activitykg.ontology.iris import PREFIXES, asserted_graph

if TYPE_CHECKING:
    from activitykg.kg.constraints import GraphFacts
    from activitykg.kg.qualitative import Conflict, Report

constraints_app = typer.Typer(
    name="constraints",
    help="Qualitative (calculus) reasoning: closure and consistency of GQR networks, and of the constraints "
         "asserted in a knowledge graph with the relations grounded from data.",
    no_args_is_help=True,
)


@constraints_app.callback()
def _group(context: typer.Context) -> None:
    if context.info_name == "reason":
        errors.print("activitykg: note: `activitykg reason` is `activitykg constraints` now (the old name goes in the "
                     "next release)", markup=False, highlight=False, soft_wrap=True)


class GQRCalculus(StrEnum):
    """The calculi GQR's files are written in (its names of base relations are mapped to ours)."""

    rcc8 = "rcc8"
    rcc5 = "rcc5"
    allen = "allen"
    point = "point"


TimeoutOption = Annotated[
    float | None,
    typer.Option("--timeout", min=0.0, help="Give up a consistency search after this many seconds: the verdict is "
                 "'unknown', with the search statistics so far."),
]


@constraints_app.command("networks")
def networks(
    file: Annotated[Path, typer.Argument(help="GQR network file (.csp): one or more networks.",
                                         exists=True, dir_okay=False, readable=True)],
    calculus: Annotated[GQRCalculus, typer.Option("--calculus", "-c", help="Calculus the networks are in.")],
    consistency: Annotated[bool, typer.Option("--consistency", help="Decide consistency (refinement search over the "
                                              "calculus's tractable subalgebra) instead of algebraic closure only.")
                           ] = False,
    timeout: Annotated[float | None, typer.Option("--timeout", min=0.0, help="With --consistency: give up on a "
                                                  "network after this many seconds of search (verdict 'unknown').")
                       ] = None,
) -> None:
    """Algebraic closure (or consistency) of every network in a GQR file, one line per network in file order."""
    from activitykg.grounding.calculi import calculus as named_calculus
    from activitykg.grounding.calculi.closure import closure
    from activitykg.grounding.calculi.consistency import SearchStatistics, Verdict
    from activitykg.grounding.calculi.consistency import consistency as decide
    from activitykg.grounding.calculi.gqr import read_networks

    if timeout is not None and not consistency:
        raise ConfigError("--timeout limits the consistency search: add --consistency")
    started = time.perf_counter()
    nets = read_networks(file, named_calculus(calculus.value))
    reasoning = 0.0
    verdicts: list[str] = []
    closed_but_inconsistent = 0
    searched = SearchStatistics()
    with Progress(SpinnerColumn(), TextColumn("{task.description}"), TimeElapsedColumn(),
                  console=errors, transient=True) as progress:
        task = progress.add_task(f"{file.name}: 0/{len(nets)}", total=len(nets))
        for index, network in enumerate(nets, start=1):
            def searching(statistics: SearchStatistics, index: int = index) -> None:
                progress.update(task, description=f"{file.name}: {index - 1}/{len(nets)}, network {index}: "
                                                  f"{statistics}")

            t0 = time.perf_counter()
            if consistency:
                result = decide(network, timeout=timeout, scenario=False, progress=searching)
                word = result.verdict.value
                closed_but_inconsistent += result.closed and result.verdict is Verdict.inconsistent
                searched += result.statistics
            else:
                word = "closed" if closure(network).closed else "not-closed"
            reasoning += time.perf_counter() - t0
            verdicts.append(word)
            print(f"{index}\t{network.name}\t{word}", flush=True)
            progress.update(task, advance=1, description=f"{file.name}: {index}/{len(nets)}")
    if consistency:
        unknown = verdicts.count("unknown")
        counts = (f"{verdicts.count('consistent')} consistent, {verdicts.count('inconsistent')} inconsistent "
                  f"({closed_but_inconsistent} of them algebraically closed)"
                  f"{f', {unknown} unknown (search stopped at the timeout of {timeout:g} s)' if unknown else ''}; "
                  f"search: {searched.decisions:,} decisions, {searched.backtracks:,} backtracks")
    else:
        yes = verdicts.count("closed")
        counts = f"{yes} closed, {len(nets) - yes} not closed"
    errors.print(f"{file.name}: {len(nets)} {calculus.value} network{'s' * (len(nets) != 1)}: {counts}; "
                 f"{reasoning:.3f} s reasoning, {time.perf_counter() - started:.3f} s in all",
                 markup=False, highlight=False, soft_wrap=True)


GraphOption = Annotated[
    list[str] | None,
    typer.Option("--graph", "-g", help="A graph to reason over (an IRI, or a recording's name), with its "
                 "<graph>/asserted constraints (repeat for their union); default: each recording graph, and each "
                 "other graph holding constraints, on its own."),
]


def _datasets(store: Store, graphs: list[str] | None) -> list[list[str]]:
    """The graphs to reason over: lists whose union is one dataset, the first naming it (and its results)."""
    present = set(store.graphs())

    def with_asserted(chosen: list[str]) -> list[str]:
        return chosen + [a for g in chosen if (a := str(asserted_graph(g))) in present and a not in chosen]

    if graphs:
        return [with_asserted(list(dict.fromkeys(graphs_named(store, graphs) or [])))]
    found = [row["g"].value for row in solutions(store, _REASONABLE_GRAPHS, prefixes=PREFIXES)]
    kept_with_their_recording = {str(asserted_graph(g)) for g in found}
    return [with_asserted([g]) for g in found if g not in kept_with_their_recording]


_REASONABLE_GRAPHS = """
SELECT DISTINCT ?g WHERE {
  GRAPH ?g {
    { ?g a akg:Recording } UNION { ?c a akg:QualitativeConstraint FILTER NOT EXISTS { ?c a akg:InferredConstraint } }
  }
} ORDER BY ?g"""


def _reason(store: Store, graphs: list[str], *, derive: bool, from_data: bool = False,
            timeout: float | None = None) -> tuple[GraphFacts, list[Report]]:
    """Read the graphs' facts and check or close them in every calculus that has some (a check's
    searches stopping at ``timeout`` seconds per calculus)."""
    from activitykg.kg import constraints, qualitative

    facts = constraints.read(store, graphs)
    reports = [qualitative.spatial(facts.spatial, derive=derive, from_data=from_data, timeout=timeout)]
    reports += [qualitative.temporal(c, facts.temporal[c], facts.times[c], derive=derive, from_data=from_data,
                                     timeout=timeout)
                for c in qualitative.TEMPORAL]
    return facts, [r for r in reports if r.asserted or r.grounded]


class _Names:
    """Short names for nodes in messages: labels, else IRIs relative to the first graph."""

    def __init__(self, store: Store, graphs: list[str], nodes: set[str]) -> None:
        from activitykg.kg.constraints import labels

        self.labels = labels(store, graphs, nodes)
        self.prefix = f"{graphs[0]}/"

    def node(self, iri: str) -> str:
        return self.labels.get(iri) or iri.removeprefix(self.prefix)

    def relation(self, calculus: str, source: str, relation: int, target: str) -> str:
        from activitykg.kg.constraints import describe

        return f"{self.node(source)} {describe(calculus, relation)} {self.node(target)}"


def _seconds(begin: float, end: float, frames: dict[float, int]) -> str:
    """``1.200–3.400 s, frames 36–102`` (frames when the times are bounds of grounded fluents)."""
    at = f"{begin:.3f} s" if begin == end else f"{begin:.3f}–{end:.3f} s"
    if begin in frames and end in frames:
        at += f", frame {frames[begin]}" if begin == end else f", frames {frames[begin]}–{frames[end]}"
    return at


def _count(n: int, what: str) -> str:
    """``1 entity``, ``2 entities``: ``what`` as ``singular/plural``."""
    singular, plural = what.split("/")
    return f"{n} {singular if n == 1 else plural}"


def _summary(report: Report) -> str:
    nodes = {"rcc8": "entity/entities", "allen": "interval/intervals"}.get(report.calculus, "time point/time points")
    grounded = ("grounded fluent/grounded fluents" if report.calculus == "rcc8"
                else "relation given by known times/relations given by known times")
    text = (f"{_count(report.nodes, nodes)}, {_count(report.asserted, 'asserted constraint/asserted constraints')}, "
            f"{_count(report.grounded, grounded)}")
    if report.calculus == "rcc8":
        text += f"; {_count(report.moments, 'moment/moments')}, {_count(report.networks, 'network/networks')}"
    return text


def _line(*fields: object) -> None:
    print("\t".join(str(f) for f in fields), flush=True)


#: Exit status of ``constraints consistency`` when no conflict was found but a search stopped at its timeout.
UNDECIDED_STATUS = 3


@constraints_app.command("consistency")
def consistency_command(graph: GraphOption = None, store: StoreOption = str(DEFAULT_STORE),
                        timeout: TimeoutOption = None) -> None:
    """Check asserted and grounded qualitative relations together; show each minimal conflict.

    Exit status 1 when a graph is inconsistent, 3 when none is but a search stopped at --timeout
    (seconds per graph and calculus), so that part is unknown.
    """
    inconsistent = undecided = False
    with open_store(store, read_only=True) as source:
        for graphs in _datasets(source, graph):
            with errors.status(f"checking {graphs[0]}"):
                facts, reports = _reason(source, graphs, derive=False, timeout=timeout)
            nodes = {n for r in reports for c in r.conflicts for f in (*c.asserted, *c.grounded)
                     for n in (f.source, f.target)}
            names = _Names(source, graphs, nodes)
            for report in reports:
                inconsistent |= bool(report.conflicts)
                undecided |= bool(report.undecided)
                _line(graphs[0], report.calculus, report.verdict, _summary(report))
                for conflict in report.conflicts:
                    _print_conflict(conflict, names, facts.frames)
                if report.undecided:
                    _print_undecided(report, timeout, facts.frames)
            if not reports:
                _line(graphs[0], "-", "consistent", "no qualitative relations")
    if inconsistent or undecided:
        raise typer.Exit(code=1 if inconsistent else UNDECIDED_STATUS)


def _print_undecided(report: Report, timeout: float | None, frames: dict[float, int]) -> None:
    spans = [s for s in report.undecided_spans if s is not None]
    when = ", ".join(_seconds(a, b, frames) for a, b in spans[:SHOWN])
    when = f" at {when}{f' and {len(spans) - SHOWN} more spans' if len(spans) > SHOWN else ''}" if spans else ""
    print(f"  undecided{when}: the search stopped at the timeout of {timeout or 0:g} s with "
          f"{_count(report.undecided, 'network/networks')} left ({report.statistics})")


#: How many spans of a conflict, and derived relations of a calculus, the commands print.
SHOWN = 10


def _print_conflict(conflict: Conflict, names: _Names, frames: dict[float, int]) -> None:
    spans = conflict.spans or ()
    when = ", ".join(_seconds(a, b, frames) for a, b in spans[:SHOWN])
    when = f" at {when}{f' and {len(spans) - SHOWN} more spans' if len(spans) > SHOWN else ''}" if spans else ""
    what = "these asserted constraints cannot all hold" if conflict.asserted else \
        "the grounded relations alone are inconsistent"
    print(f"  conflict{when}: {what}")
    for kind, facts in (("asserted", conflict.asserted), ("grounded", conflict.grounded)):
        for fact in facts:
            timed = "" if fact.begin is None or fact.end is None else f" ({_seconds(fact.begin, fact.end, frames)})"
            evidence = " ".join(f"<{e}>" for e in fact.evidence)
            print(f"    {kind}  {names.relation(fact.calculus, fact.source, fact.relation, fact.target)}"
                  f"{timed}  {evidence}")


@constraints_app.command("closure")
def closure_command(
    graph: GraphOption = None,
    store: StoreOption = str(DEFAULT_STORE),
    from_data: Annotated[bool, typer.Option("--from-data", help="Also write what the grounded relations alone give "
                                            "(between pairs never grounded, at every moment).")] = False,
) -> None:
    """Write the relations that follow from asserted and grounded ones into <graph>/closure (replacing it)."""
    from activitykg.kg.constraints import derived_graph

    with open_store(store, existing=True) as target:
        for graphs in _datasets(target, graph):
            with errors.status(f"closing {graphs[0]}"):
                facts, reports = _reason(target, graphs, derive=True, from_data=from_data)
                derived = [d for r in reports for d in r.derived]
                data = derived_graph(graphs[0], derived, facts.frames)
                target.replace_graphs([data])
            names = _Names(target, graphs, {n for d in derived for n in (d.source, d.target)})
            for report in reports:
                _line(graphs[0], report.calculus, f"{len(report.derived)} derived", _summary(report))
                for d in report.derived[:SHOWN]:
                    when = "" if d.begin is None or d.end is None else f"  ({_seconds(d.begin, d.end, facts.frames)})"
                    print(f"  {names.relation(d.calculus, d.source, d.relation, d.target)}{when}")
                if len(report.derived) > SHOWN:
                    print(f"  … and {len(report.derived) - SHOWN} more")
                if report.unclosed:
                    where = (f"at {_count(report.unclosed, 'moment/moments')}; nothing is derived there"
                             if report.calculus == "rcc8" else "; nothing is derived")
                    errors.print(f"{graphs[0]}: {report.calculus}: closure refutes the relations {where} "
                                 "(activitykg constraints consistency shows why)", markup=False, highlight=False,
                                 soft_wrap=True)
            errors.print(f"wrote {_count(len(derived), 'derived relation/derived relations')} "
                         f"({data.triples} triples) to {data.graph}; "
                         f"activitykg query constraints --param graph={data.graph} lists them",
                         markup=False, highlight=False, soft_wrap=True)


@constraints_app.command("assert")
def assert_command(
    file: Annotated[str, typer.Argument(help="Turtle file of akg:QualitativeConstraint s ('-': stdin). It may use "
                                        "the prefixes of `activitykg query` undeclared, and IRIs relative to the "
                                        "graph: <entity/cup>.", show_default=False)],
    graph: Annotated[str, typer.Option("--graph", "-g", help="The recording graph the constraints are about (its "
                                       "IRI, or the recording's name).", show_default=False)],
    store: StoreOption = str(DEFAULT_STORE),
    replace: Annotated[bool, typer.Option("--replace", help="Replace the constraints asserted before "
                                          "instead of adding to them.")] = False,
) -> None:
    """Add qualitative constraints about a graph to <graph>/asserted (kept when the recording is rebuilt)."""
    from activitykg.kg.constraints import parse_assertions, unknown_nodes

    source = "stdin" if file == "-" else file
    try:
        data = sys.stdin.buffer.read() if file == "-" else Path(file).read_bytes()
    except OSError as err:
        raise StoreError(f"cannot read {source}: {err.strerror or err}") from None
    with open_store(store, existing=True) as target:
        graph = (graphs_named(target, [graph]) or [graph])[0]
        if not target.has_graph(graph):
            raise StoreError(f"--graph {graph}: the graph is empty (activitykg query recordings lists the recordings)")
        ntriples, asserted = parse_assertions(data, source, graph)
        target_graph = str(asserted_graph(graph))
        kept = not replace and target.has_graph(target_graph)
        new = unknown_nodes(target, [graph, target_graph] if kept else [graph],
                            {n for f in asserted for n in (f.source, f.target)})
        before = target.dump(target_graph) if kept else b""
        target.replace_graphs([GraphData(target_graph, before + ntriples)])
    errors.print(f"{source}: {_count(len(asserted), 'constraint/constraints')} "
                 f"{'now' if replace else 'added to'} {target_graph}", markup=False, highlight=False, soft_wrap=True)
    for node in new:
        errors.print(f"note: nothing in {graph} is about <{node}> yet (a new node: check its spelling if it should "
                     "be an observed entity or interval)", markup=False, highlight=False, soft_wrap=True)


def register(app: typer.Typer) -> None:
    """Add ``activitykg constraints`` (a command group) to the CLI, and its old name ``reason``."""
    app.add_typer(constraints_app)
    app.add_typer(constraints_app, name="reason", hidden=True)
