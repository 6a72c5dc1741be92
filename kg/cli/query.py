"""``activitykg query``: run a named query of the library, a ``.rq`` file, or SPARQL from stdin on the store.

The default graph is the union of every graph in the store (recordings, their inferred graphs, the
ontology) unless ``--graph`` restricts it; ``GRAPH`` patterns see every named graph either way.
``--param NAME=VALUE`` gives a query variable its value before the query runs (see
:func:`activitykg.kg.named_queries.parameter_value` for how values are read). Output is a table for
reading — IRIs of the
project's vocabularies as prefixed names, times rounded to milliseconds — or one of the SPARQL 1.1
result formats (csv, tsv, json, xml) exactly as the store answers; a CONSTRUCT or DESCRIBE query
prints its triples as a table or as N-Triples / Turtle. The text may use the prefixes of
:data:`activitykg.ontology.namespaces.PREFIXES` without declaring them.
"""

from __future__ import annotations

import sys
from typing import Annotated

import pyoxigraph as ox
import typer
from rich.table import Table

from activitykg.kg.cli.common import StoreOption, console, show_table
from activitykg.kg.locations import DEFAULT_STORE, open_store
from activitykg.kg.named_queries import REQUIRED, QueryError, graphs_named, library, parameters, readable, resolve, run
from activitykg.ontology.iris import PREFIXES

#: ``--format`` for solutions (SELECT, ASK): a table, or a SPARQL 1.1 result format.
RESULT_FORMATS: dict[str, ox.QueryResultsFormat] = {
    "csv": ox.QueryResultsFormat.CSV, "tsv": ox.QueryResultsFormat.TSV,
    "json": ox.QueryResultsFormat.JSON, "xml": ox.QueryResultsFormat.XML,
}
#: ``--format`` for triples (CONSTRUCT, DESCRIBE): a table, or an RDF format.
TRIPLE_FORMATS: dict[str, ox.RdfFormat] = {"nt": ox.RdfFormat.N_TRIPLES, "ttl": ox.RdfFormat.TURTLE}
FORMATS = ("table", *RESULT_FORMATS, *TRIPLE_FORMATS)

def print_result(result: ox.QuerySolutions | ox.QueryBoolean | ox.QueryTriples | list[ox.Triple], format: str) -> None:
    """Write a query's answer to stdout in ``format``."""
    if isinstance(result, (ox.QuerySolutions, ox.QueryBoolean)):
        if format in TRIPLE_FORMATS:
            answer = "an ASK query returns true or false" if isinstance(result, ox.QueryBoolean) else \
                "a SELECT query returns solutions"
            raise QueryError(f"--format {format}: {answer} (formats: table, {', '.join(RESULT_FORMATS)})")
        if format in RESULT_FORMATS:
            # pyoxigraph's stub: serialize returns bytes when given no output (None only after writing to one)
            results: bytes = result.serialize(format=RESULT_FORMATS[format])  # type: ignore[assignment]
            sys.stdout.write(results.decode("utf-8"))
        elif isinstance(result, ox.QueryBoolean):
            console.print("yes" if result else "no")
        else:
            columns = [variable.value for variable in result.variables]
            print_table(columns, [[readable(row[column]) for column in columns] for row in result])
        return
    triples = list(result)
    if format in RESULT_FORMATS:
        raise QueryError(f"--format {format}: a CONSTRUCT or DESCRIBE query returns triples "
                         f"(formats: table, {', '.join(TRIPLE_FORMATS)})")
    if format in TRIPLE_FORMATS:
        # pyoxigraph's stub, as above
        document: bytes = ox.serialize(triples, format=TRIPLE_FORMATS[format],  # type: ignore[assignment]
                                       prefixes=PREFIXES)
        sys.stdout.write(document.decode("utf-8"))
        return
    print_table(["subject", "predicate", "object"],
                [[readable(t.subject), readable(t.predicate), readable(t.object)] for t in triples])


def print_table(columns: list[str], rows: list[list[str]]) -> None:
    """A table of strings on stdout (:func:`activitykg.kg.cli.common.show_table`) with the number of rows under it."""
    table = Table(show_edge=False, header_style="bold")
    for column in columns:
        table.add_column(column, overflow="fold")
    for row in rows:
        table.add_row(*row)
    show_table(table)
    console.print(f"{len(rows)} row{'' if len(rows) == 1 else 's'}", style="dim")


def print_library() -> None:
    """The named queries: name, parameters, description."""
    table = Table(show_edge=False, header_style="bold", show_lines=False)
    for column in ("query", "parameters", "description"):
        table.add_column(column, overflow="fold")
    for query in library().values():
        params = ", ".join(f"{name}*" if REQUIRED in meaning else name for name, meaning in query.params.items())
        table.add_row(query.name, params, query.description)
    show_table(table)
    console.print("* required. `activitykg query NAME --param NAME=VALUE …`; each query's file in "
                  "queries/ explains its parameters.", style="dim")


def query_command(
    query: Annotated[str | None, typer.Argument(
        help="A named query (see --list), a .rq file, or - to read SPARQL from stdin.", show_default=False)] = None,
    store: StoreOption = str(DEFAULT_STORE),
    format: Annotated[str, typer.Option(
        "--format", "-f", help="table, or csv|tsv|json|xml (SPARQL 1.1 results), or nt|ttl (CONSTRUCT).")] = "table",
    graph: Annotated[list[str] | None, typer.Option(
        "--graph", help="Query only this graph (an IRI, or a recording's name); repeat for several. "
                        "Default: the union of all graphs.")] = None,
    param: Annotated[list[str] | None, typer.Option(
        "--param", "-p", help="NAME=VALUE: a parameter of the query (IRI, prefixed name, rcc8:ec, number, "
                              "or a name such as 'right hand_1').")] = None,
    list_queries: Annotated[bool, typer.Option("--list", help="List the named queries and exit.")] = False,
) -> None:
    """Run a SPARQL query on the knowledge graph: a named query, a .rq file, or stdin."""
    if list_queries:
        print_library()
        return
    if query is None:
        raise QueryError("give a named query, a .rq file or - for stdin (the named queries: activitykg query --list)")
    if format not in FORMATS:
        raise QueryError(f"--format {format!r}: expected one of {', '.join(FORMATS)}")
    named = resolve(query, sys.stdin.read() if query == "-" else None)
    values = parameters(named, param or [])
    with open_store(store, read_only=True) as source:
        result = run(source, named, values, graphs_named(source, graph or []))
        print_result(result, format)


def register(app: typer.Typer) -> None:
    """Add ``activitykg query`` to the CLI."""
    app.command("query")(query_command)
