"""``activitykg reason``: algebraic closure and consistency of qualitative constraint networks.

``reason networks FILE.csp --calculus C [--consistency]`` runs on networks in GQR's file format
(the usual benchmarks of qualitative reasoners): one tab-separated line per network on stdout,
``INDEX  HEADER  closed|not-closed`` (or ``consistent|inconsistent``), and a summary with the
time taken on stderr, so that stdout stays a clean table. ``reason consistency`` and ``reason
closure`` over a knowledge graph need the store (the knowledge-graph issue) and say so.
"""

from __future__ import annotations

import time
from enum import Enum
from pathlib import Path
from typing import Annotated

import typer
from rich.progress import Progress, SpinnerColumn, TextColumn, TimeElapsedColumn

from kg.cli.common import errors

reason_app = typer.Typer(
    name="reason",
    help="Qualitative reasoning: algebraic closure and consistency of constraint networks.",
    no_args_is_help=True,
)


class GQRCalculus(str, Enum):
    """The calculi GQR's files are written in (its names of base relations are mapped to ours)."""

    rcc8 = "rcc8"
    rcc5 = "rcc5"
    allen = "allen"
    point = "point"


@reason_app.command("networks")
def networks(
    file: Annotated[Path, typer.Argument(help="GQR network file (.csp): one or more networks.",
                                         exists=True, dir_okay=False, readable=True)],
    calculus: Annotated[GQRCalculus, typer.Option("--calculus", "-c", help="Calculus the networks are in.")],
    consistency: Annotated[bool, typer.Option("--consistency", help="Decide consistency (backtracking search) "
                                              "instead of algebraic closure only.")] = False,
) -> None:
    """Algebraic closure (or consistency) of every network in a GQR file, one line per network in file order."""
    from grounding.calculi import calculus as named_calculus
    from grounding.calculi.closure import closure
    from grounding.calculi.consistency import consistency as decide
    from grounding.calculi.gqr import read_networks

    started = time.perf_counter()
    nets = read_networks(file, named_calculus(calculus.value))
    reasoning = 0.0
    verdicts: list[bool] = []
    closed_but_inconsistent = choices = 0
    with Progress(SpinnerColumn(), TextColumn("{task.description}"), TimeElapsedColumn(),
                  console=errors, transient=True) as progress:
        task = progress.add_task(f"{file.name}: 0/{len(nets)}", total=len(nets))
        for index, network in enumerate(nets, start=1):
            def searched(tried: int, index: int = index) -> None:
                progress.update(task, description=f"{file.name}: {index - 1}/{len(nets)}, "
                                                  f"searching ({tried:,} choices)")

            t0 = time.perf_counter()
            if consistency:
                result = decide(network, progress=searched)
                verdict, word = result.consistent, ("consistent" if result.consistent else "inconsistent")
                closed_but_inconsistent += result.closed and not result.consistent
                choices += result.choices
            else:
                verdict = closure(network).closed
                word = "closed" if verdict else "not-closed"
            reasoning += time.perf_counter() - t0
            verdicts.append(verdict)
            print(f"{index}\t{network.name}\t{word}", flush=True)
            progress.update(task, advance=1, description=f"{file.name}: {index}/{len(nets)}")
    yes = sum(verdicts)
    if consistency:
        counts = (f"{yes} consistent, {len(nets) - yes} inconsistent ({closed_but_inconsistent} of them "
                  f"algebraically closed), {choices:,} choices searched")
    else:
        counts = f"{yes} closed, {len(nets) - yes} not closed"
    errors.print(f"{file.name}: {len(nets)} {calculus.value} network{'s' * (len(nets) != 1)}: {counts}; "
                 f"{reasoning:.3f} s reasoning, {time.perf_counter() - started:.3f} s in all",
                 markup=False, highlight=False, soft_wrap=True)


#: The knowledge-graph commands of the reasoning issue, and what each will do.
_ON_THE_GRAPH = {
    "consistency": "check the asserted and grounded qualitative relations of a graph ([--graph IRI]) together "
                   "and report a minimal set of asserted relations that conflict",
    "closure": "write the relations that follow from a graph's qualitative relations ([--graph IRI]) back into it, "
               "each with prov:wasDerivedFrom links to its premises",
}


def _not_built_yet(command: str, what: str) -> None:
    @reason_app.command(command, help=f"(not built yet: needs the knowledge-graph store) {what[0].upper()}{what[1:]}.",
                        context_settings={"allow_extra_args": True, "ignore_unknown_options": True})
    def not_built_yet() -> None:
        errors.print(f"activitykg reason {command}: not built yet (it needs the knowledge-graph store of the "
                     f"knowledge-graph issue; it will {what}).", markup=False, highlight=False, soft_wrap=True)
        raise typer.Exit(code=2)


for _command, _what in _ON_THE_GRAPH.items():
    _not_built_yet(_command, _what)


def register(app: typer.Typer) -> None:
    """Add ``activitykg reason`` (a command group) to the CLI."""
    app.add_typer(reason_app)
