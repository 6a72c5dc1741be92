"""``activitykg query``: run a named query of the library, a ``.rq`` file, or SPARQL from stdin on the store.

The default graph is the union of every graph in the store (recordings, their inferred graphs, the
ontology) unless ``--graph`` restricts it; ``GRAPH`` patterns see every named graph either way.
``--param NAME=VALUE`` gives a query variable its value before the query runs (see
:func:`parameter_value` for how values are read). Output is a table for reading — IRIs of the
project's vocabularies as prefixed names, times rounded to milliseconds — or one of the SPARQL 1.1
result formats (csv, tsv, json, xml) exactly as the store answers; a CONSTRUCT or DESCRIBE query
prints its triples as a table or as N-Triples / Turtle. The text may use the prefixes of
:data:`ontology.namespaces.PREFIXES` without declaring them.
"""

from __future__ import annotations

import re
import sys
from typing import Annotated, Optional

import pyoxigraph as ox
import typer
from rich.console import Console
from rich.table import Table

from kg.cli.common import DEFAULT_STORE, StoreOption, console, open_store
from kg.queries import NUMBER, NamedQuery, QueryError, library, readable, resolve
from kg.store import Store, StoreError
from ontology.namespaces import PREFIXES, XSD, UnknownTerm, relation_term

#: ``--format`` for solutions (SELECT, ASK): a table, or a SPARQL 1.1 result format.
RESULT_FORMATS: dict[str, ox.QueryResultsFormat] = {
    "csv": ox.QueryResultsFormat.CSV, "tsv": ox.QueryResultsFormat.TSV,
    "json": ox.QueryResultsFormat.JSON, "xml": ox.QueryResultsFormat.XML,
}
#: ``--format`` for triples (CONSTRUCT, DESCRIBE): a table, or an RDF format.
TRIPLE_FORMATS: dict[str, ox.RdfFormat] = {"nt": ox.RdfFormat.N_TRIPLES, "ttl": ox.RdfFormat.TURTLE}
FORMATS = ("table", *RESULT_FORMATS, *TRIPLE_FORMATS)

#: How a parameter's meaning in a query header says that it must be given.
REQUIRED = "(required)"



def _iri(text: str) -> ox.NamedNode:
    try:
        return ox.NamedNode(text)
    except ValueError as err:
        raise QueryError(f"{text!r} is not an IRI: {err}") from None


def parameter_value(text: str) -> ox.NamedNode | ox.Literal:
    """The RDF term a ``--param`` value stands for.

    ``<IRI>`` or an ``http(s)://`` IRI; a prefixed name of :data:`PREFIXES` (``akg:Cup``); a relation
    of the grounding catalogue (``rcc8:ec`` → ``akg:RCC8_ec``); a number (integer → ``xsd:integer``,
    otherwise ``xsd:double``); ``"quoted"`` text; anything else is a plain string (a name from the
    source data such as ``right hand_1``).
    """
    if text.startswith("<") and text.endswith(">"):
        return _iri(text[1:-1])
    if re.match(r"https?://", text):
        return _iri(text)
    if len(text) >= 2 and text[0] == text[-1] == '"':
        return ox.Literal(text[1:-1])
    prefix, colon, local = text.partition(":")
    if colon and prefix in PREFIXES:
        return ox.NamedNode(PREFIXES[prefix] + local)
    if colon:
        try:
            return ox.NamedNode(relation_term(text))
        except UnknownTerm:
            pass
    if NUMBER.fullmatch(text):
        integer = text.lstrip("+-").isdigit()
        return ox.Literal(text, datatype=ox.NamedNode(XSD.integer if integer else XSD.double))
    return ox.Literal(text)


def parameters(query: NamedQuery, given: list[str]) -> dict[str, ox.NamedNode | ox.Literal]:
    """The ``--param NAME=VALUE`` values, checked against the parameters the query's header declares."""
    values: dict[str, ox.NamedNode | ox.Literal] = {}
    for item in given:
        name, equals, value = item.partition("=")
        name = name.strip()
        if not equals or not name:
            raise QueryError(f"--param {item!r}: expected NAME=VALUE")
        if query.params and name not in query.params:
            raise QueryError(f"query {query.name!r} has no parameter {name!r} (parameters: {', '.join(query.params)})")
        values[name] = parameter_value(value)
    missing = [name for name, meaning in query.params.items() if REQUIRED in meaning and name not in values]
    if missing:
        needs = "; ".join(f"--param {name}=… ({query.params[name].replace(REQUIRED, '').strip()})"
                          for name in missing)
        raise QueryError(f"query {query.name!r} needs {needs}")
    return values


def graphs_named(store: Store, names: list[str]) -> list[str] | None:
    """The graphs ``--graph`` names (graph IRIs, or recordings' names), or ``None`` for the union of all."""
    if not names:
        return None
    existing = store.graphs()
    recordings = {row["name"].value: row["graph"].value for row in store.query(
        "SELECT ?graph ?name WHERE { GRAPH ?graph { ?graph a akg:Recording ; rdfs:label ?name } }",
        prefixes=PREFIXES)}
    chosen = []
    for name in names:
        if name in existing:
            chosen.append(name)
        elif name in recordings:
            chosen.append(recordings[name])
        else:
            known = ", ".join(sorted(recordings)) or "none"
            raise QueryError(f"--graph {name!r}: no such graph or recording in the store (recordings: {known})")
    return chosen


def run(store: Store, query: NamedQuery, values: dict[str, ox.NamedNode | ox.Literal],
        graphs: list[str] | None = None) -> ox.QuerySolutions | ox.QueryBoolean | ox.QueryTriples | list[ox.Triple]:
    """Evaluate a query of the library (or a file) on the store; a bad query is a :class:`QueryError`."""
    if query.is_update:
        raise QueryError(f"{query.path or query.name}: is a SPARQL update; `activitykg query` only reads "
                         "(interaction rules run in `activitykg ground`)")
    try:
        return store.query(query.text, graphs=graphs, substitutions=values, prefixes=PREFIXES)
    except StoreError as err:  # the parser's message, on one line
        raise QueryError(f"{query.path or query.name}: {' '.join(str(err).split())}") from None


def print_result(result: ox.QuerySolutions | ox.QueryBoolean | ox.QueryTriples | list[ox.Triple], format: str) -> None:
    """Write a query's answer to stdout in ``format``."""
    if isinstance(result, (ox.QuerySolutions, ox.QueryBoolean)):
        if format in TRIPLE_FORMATS:
            answer = "an ASK query returns true or false" if isinstance(result, ox.QueryBoolean) else \
                "a SELECT query returns solutions"
            raise QueryError(f"--format {format}: {answer} (formats: table, {', '.join(RESULT_FORMATS)})")
        if format in RESULT_FORMATS:
            sys.stdout.write(result.serialize(format=RESULT_FORMATS[format]).decode("utf-8"))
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
        sys.stdout.write(ox.serialize(triples, format=TRIPLE_FORMATS[format], prefixes=PREFIXES).decode("utf-8"))
        return
    print_table(["subject", "predicate", "object"],
                [[readable(t.subject), readable(t.predicate), readable(t.object)] for t in triples])


def print_table(columns: list[str], rows: list[list[str]]) -> None:
    """A table of strings on stdout, with the number of rows under it.

    A terminal folds what does not fit its width; into a file or a pipe the table is written as
    wide as it is, so that IRIs and names stay on one line.
    """
    table = Table(show_edge=False, header_style="bold")
    for column in columns:
        table.add_column(column, overflow="fold")
    for row in rows:
        table.add_row(*row)
    natural = console.measure(table, options=console.options.update_width(1_000_000)).maximum
    out = console if console.is_terminal else Console(width=max(console.width, natural))
    out.print(table, markup=False, highlight=False)
    console.print(f"{len(rows)} row{'' if len(rows) == 1 else 's'}", style="dim")


def print_library() -> None:
    """The named queries: name, parameters, description."""
    table = Table(show_edge=False, header_style="bold", show_lines=False)
    for column in ("query", "parameters", "description"):
        table.add_column(column, overflow="fold")
    for query in library().values():
        params = ", ".join(f"{name}*" if REQUIRED in meaning else name for name, meaning in query.params.items())
        table.add_row(query.name, params, query.description)
    console.print(table, markup=False, highlight=False)
    console.print("* required. `activitykg query NAME --param NAME=VALUE …`; each query's file in "
                  "queries/ explains its parameters.", style="dim")


def query_command(
    query: Annotated[Optional[str], typer.Argument(
        help="A named query (see --list), a .rq file, or - to read SPARQL from stdin.", show_default=False)] = None,
    store: StoreOption = str(DEFAULT_STORE),
    format: Annotated[str, typer.Option(
        "--format", "-f", help="table, or csv|tsv|json|xml (SPARQL 1.1 results), or nt|ttl (CONSTRUCT).")] = "table",
    graph: Annotated[Optional[list[str]], typer.Option(
        "--graph", help="Query only this graph (an IRI, or a recording's name); repeat for several. "
                        "Default: the union of all graphs.")] = None,
    param: Annotated[Optional[list[str]], typer.Option(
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
