"""``activitykg explain INTERACTION_IRI``: an interaction, and the fluents it was derived from.

Everything it prints comes from the named queries ``interaction`` (task, description, time,
participants in their roles), ``classes`` (what the reasoner inferred the interaction to be, e.g.
``akg:UnsafePassingOver``) and ``grounding`` (the fluents of ``prov:wasDerivedFrom``), so the same
answers are one ``activitykg query`` away in csv or json.
"""

from __future__ import annotations

from typing import Annotated

import pyoxigraph as ox
import typer

from activitykg.kg.cli.common import StoreOption, console
from activitykg.kg.cli.query import print_table
from activitykg.kg.locations import DEFAULT_STORE, open_store
from activitykg.kg.named_queries import QueryError, library, parameter_value, readable, run
from activitykg.kg.store import Store


def _rows(store: Store, name: str, interaction: ox.NamedNode) -> list[ox.QuerySolution]:
    """The solutions of the named query ``name`` (a SELECT) for one interaction."""
    query = library()[name]
    (parameter,) = query.params
    result = run(store, query, {parameter: interaction})
    if not isinstance(result, ox.QuerySolutions):
        raise QueryError(f"{query.path or query.name}: is not a SELECT query, whose solutions explain lists")
    return list(result)


def explain_command(
    interaction: Annotated[str, typer.Argument(
        help="The interaction's IRI (activitykg query interactions lists them).", show_default=False)],
    store: StoreOption = str(DEFAULT_STORE),
) -> None:
    """Print an interaction (task, participants, time) and the fluents that ground it."""
    iri = parameter_value(interaction)
    if not isinstance(iri, ox.NamedNode):
        raise QueryError(f"{interaction!r} is not an IRI (activitykg query interactions lists the interactions' IRIs)")
    with open_store(store, read_only=True) as source:
        about = _rows(source, "interaction", iri)
        if not about:
            raise QueryError(f"no interaction {iri.value} in the store {store} "
                             "(activitykg query interactions lists them)")
        inferred = [row["class"] for row in _rows(source, "classes", iri) if row["inferred"].value == "true"]
        fluents = _rows(source, "grounding", iri)
    first = about[0]
    label = readable(first["label"]) or f"{readable(first['task'])} in {readable(first['recording'])}"
    console.print(label, style="bold", markup=False, highlight=False)
    frames = f" (frames {readable(first['startFrame'])}–{readable(first['endFrame'])})" if first["startFrame"] else ""
    lines = [("interaction", iri.value), ("recording", readable(first["recording"])),
             ("task", readable(first["task"])),
             ("time", f"{readable(first['begin'])} – {readable(first['end'])} s{frames}")]
    lines += [(readable(row["role"]), readable(row["participant"])) for row in about if row["participant"]]
    if inferred:
        lines.append(("inferred", ", ".join(sorted(readable(cls) for cls in inferred))))
    width = max(len(key) for key, _ in lines)
    for key, value in lines:
        console.print(f"  {key:<{width}}  {value}", markup=False, highlight=False, soft_wrap=True)
    # The fluents' IRIs are left out here for width: `activitykg query grounding` lists them.
    console.print(f"derived from {len(fluents)} fluent{'' if len(fluents) == 1 else 's'}:", markup=False)
    print_table(["relation", "subject", "object", "begin", "end", "frames"],
                [[readable(row["relation"]), readable(row["subject"]), readable(row["object"]),
                  readable(row["begin"]), readable(row["end"]),
                  f"{readable(row['startFrame'])}–{readable(row['endFrame'])}"] for row in fluents])


def register(app: typer.Typer) -> None:
    """Add ``activitykg explain`` to the CLI."""
    app.command("explain")(explain_command)
