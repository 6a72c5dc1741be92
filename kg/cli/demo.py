"""``activitykg demo``: the paper's "pass a cup" scene, end to end, told as the paper tells it.

Generates the scene (:func:`activitykg.grounding.scenes.pass_the_cup`), grounds it, derives its interactions
and classifies them (:func:`activitykg.kg.pipeline.build`), loads the graphs into a store (in memory unless
``--store`` is given), and prints what the knowledge graph says happened — "Person1 reaches for the
cup, picks up the cup, …" — next to the scene's ground truth, and whether the reasoner found an
unsafe passing-over (a liquid-filled object carried over an electronic device).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Annotated

import pyoxigraph as ox
import typer
from rich.table import Table

from activitykg.errors import ConfigError
from activitykg.kg import classification
from activitykg.kg.cli.common import ClassifierOption, console, show_table
from activitykg.kg.locations import open_store
from activitykg.kg.named_queries import library, readable
from activitykg.kg.store import GraphStore, Store, solutions
from activitykg.ontology.iris import AKG, ONTOLOGY, RDF, RDFS, TASKS, inferred_graph

if TYPE_CHECKING:
    from activitykg.grounding.recording import Recording


def narrative(rows: list[tuple[str, str | None]]) -> str:
    """The story of ``(label, agent)`` rows in time order: one sentence per run of one agent's actions.

    ``[("Person1 reaches for the cup", "Person1"), ("Person1 picks up the cup", "Person1")]`` →
    ``"Person1 reaches for the cup and picks up the cup."``
    """
    sentences: list[list[str]] = []
    previous = None
    for label, agent in rows:
        if agent and agent == previous and label.startswith(agent + " "):
            sentences[-1].append(label[len(agent) + 1:])
        else:
            sentences.append([label])
        previous = agent
    joined = (", ".join(parts[:-1]) + " and " + parts[-1] if len(parts) > 1 else parts[0] for parts in sentences)
    return " ".join(sentence + "." for sentence in joined)


def demo(
    route: Annotated[str, typer.Option(help="Carry the cup 'over' or 'around' the laptop.")] = "over",
    cup: Annotated[str, typer.Option(help="The cup is 'full' (of liquid) or 'empty'.")] = "full",
    seed: Annotated[int, typer.Option(help="Seed of the scene's timing jitter and noise.")] = 0,
    noise: Annotated[float, typer.Option(help="Tracking noise, metres (standard deviation).")] = 0.0,
    drop: Annotated[float, typer.Option(help="Fraction of frames the sensor drops.")] = 0.0,
    store: Annotated[str | None, typer.Option(
        "--store", help="Also keep the graphs in this store (folder or SPARQL endpoint); default: in memory.")] = None,
    classifier: ClassifierOption = classification.DEFAULT,
) -> None:
    """Generate the paper's scene, build its knowledge graph and tell what happened in it."""
    from activitykg.grounding.scenes import pass_the_cup
    from activitykg.kg.pipeline import Settings, build, load_into

    if route not in ("over", "around") or cup not in ("full", "empty"):
        raise ConfigError("expected --route over|around and --cup full|empty")
    if classifier not in classification.CLASSIFIERS:
        raise ConfigError(f"--classifier: {classifier!r} is not one of {', '.join(classification.CLASSIFIERS)}")
    recording = pass_the_cup(seed, route=route, cup=cup, noise=noise, drop=drop)
    with console.status(f"building the knowledge graph of {recording.id} …"):
        built = build(recording, Settings(classifier=classifier))
    with (open_store(store) if store else GraphStore(None)) as target:
        load_into(target, built)
        report(target, built.graph, recording, seconds=sum(built.seconds.values()), fluents=built.fluents,
               reasoned=classifier != "none", variant=f"the cup is {cup}, carried {route} the laptop")


def report(store: Store, graph: str, recording: Recording, *, seconds: float, fluents: int, reasoned: bool,
           variant: str) -> None:
    """Print the narrative, the interactions against the ground truth, and the unsafe passing-overs."""
    rows = list(solutions(store, library()["interactions"].text, graphs=[graph],
                          substitutions={"recording": ox.Literal(recording.id)}))
    console.print(f"[bold]{recording.id}[/bold]: {len(recording.entities)} tracked entities, {recording.n_frames} "
                  f"frames ({recording.duration:.1f} s); {fluents} fluents and {len(rows)} interactions in "
                  f"{seconds:.1f} s")
    console.print()
    console.print(narrative([(r["label"].value, r["agent"].value if r["agent"] else None) for r in rows
                             if r["label"]]), soft_wrap=True)
    console.print()
    table = Table(show_edge=False, header_style="bold", title="interactions (knowledge graph vs. ground truth)")
    for column in ("interaction", "from (s)", "to (s)", "ground truth (s)"):
        table.add_column(column, justify="left" if column == "interaction" else "right")
    rate = recording.source.rate or 30.0
    narrower = _narrower_tasks(store)
    segments = recording.ground_truth.segments if recording.ground_truth is not None else []
    for r in rows:
        begin, end = float(r["begin"].value), float(r["end"].value)
        # A ground-truth passing-over is a passing: compare with every segment of the task or a narrower one.
        kinds = {r["task"].value} | narrower.get(r["task"].value, set())
        same = [s for s in segments if str(TASKS.get(s.label)) in kinds]
        closest = min(same, key=lambda s: abs(s.start_frame / rate - begin) + abs(s.end_frame / rate - end),
                      default=None)
        truth = f"{closest.start_frame / rate:.2f}–{closest.end_frame / rate:.2f}" if closest else "—"
        table.add_row(r["label"].value if r["label"] else readable(r["task"]), f"{begin:.2f}", f"{end:.2f}", truth)
    show_table(table)
    if not reasoned:
        console.print("(no classifier: run with --classifier rl to classify unsafe passing-overs)")
        return
    unsafe = list(solutions(store, f"SELECT ?label WHERE {{ GRAPH <{inferred_graph(graph)}> {{ ?a <{RDF.type}> "
                            f"<{AKG.UnsafePassingOver}> }} GRAPH <{graph}> {{ ?a <{RDFS.label}> ?label }} }}"))
    for r in unsafe:
        console.print(f"[bold red]unsafe passing-over:[/bold red] {r['label'].value} — the cup is full of liquid "
                      "and passes over the laptop")
    if not unsafe:
        console.print(f"no unsafe passing-over ({variant})")


def _narrower_tasks(store: Store) -> dict[str, set[str]]:
    """Task class → its subclasses, from the ontology's graph."""
    found: dict[str, set[str]] = {}
    for row in solutions(store, f"SELECT ?narrow ?broad WHERE {{ GRAPH <{ONTOLOGY}> {{ ?narrow <{RDFS.subClassOf}>+ "
                                f"?broad }} }}"):
        found.setdefault(row["broad"].value, set()).add(row["narrow"].value)
    return found


def register(app: typer.Typer) -> None:
    """Add ``activitykg demo`` to the CLI."""
    app.command()(demo)
