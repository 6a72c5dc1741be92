"""The dataset an update's ``WHERE`` reads: the union of the store's graphs, as for queries.

``/query`` answers over the union of every graph (Oxigraph's ``use_default_graph_as_union``), but
pyoxigraph's ``Store.update`` has no such option: the ``WHERE`` of ``INSERT {…} WHERE { ?s ?p ?o }``
would read the store's own default graph, which is empty here (every recording is a named graph),
and the update would silently do nothing. So each ``DELETE``/``INSERT … WHERE`` operation that names
no dataset of its own (no ``WITH``, no ``USING``) gets one, as ``USING`` clauses written before its
``WHERE``: the graphs of the protocol's ``using-graph-uri`` / ``using-named-graph-uri`` when the
request gives them, else every named graph of the store, both as the default graph (their union)
and as named graphs (so ``GRAPH ?g`` patterns see them, as they do in queries).

What this leaves as SPARQL 1.1 Update defines it: ``INSERT DATA``, ``DELETE DATA`` and the
templates, which write where they say (a triple outside ``GRAPH`` goes to the store's own default
graph); ``DELETE WHERE { … }``, whose pattern is also its template and so matches the store's own
default graph; and an operation with ``WITH`` or ``USING``, whose dataset is the one it names.

The operations are found in the text with strings, IRIs and comments blanked out
(:func:`activitykg.kg.server.protocol.code_only`): at brace depth 0 an update is a sequence of
operations separated by ``;``, and a ``DELETE``/``INSERT`` operation's own ``WHERE`` is the first
``WHERE`` at depth 0 (a sub-query's is inside braces).
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from http import HTTPStatus

from activitykg.kg.server.errors import EndpointError
from activitykg.kg.server.protocol import code_only

# Braces and the operation separator on their own, and words (keywords, names, variables, numbers).
_TOKEN = re.compile(r"[{};]|[^\s{};]+")
_OPERATIONS = {"INSERT", "DELETE", "WITH", "LOAD", "CLEAR", "DROP", "CREATE", "ADD", "MOVE", "COPY"}


def _top_level_operations(update: str) -> list[list[tuple[str, int]]]:
    """Per operation, its words at brace depth 0 (upper case) with their offsets in ``update``; a group in
    braces at depth 0 is the word ``{``."""
    operations: list[list[tuple[str, int]]] = [[]]
    depth = 0
    for match in _TOKEN.finditer(code_only(update)):
        token = match.group()
        if token == "{":
            if depth == 0:
                operations[-1].append(("{", match.start()))
            depth += 1
        elif token == "}":
            depth = max(0, depth - 1)
        elif depth == 0 and token == ";":
            operations.append([])
        elif depth == 0:
            operations[-1].append((token.upper(), match.start()))
    return operations


def where_positions(update: str) -> tuple[list[int], bool]:
    """Offsets of the ``WHERE`` of each ``DELETE``/``INSERT … WHERE`` operation without a dataset of its own,
    and whether some operation names its own (``WITH`` or ``USING``)."""
    positions: list[int] = []
    own_dataset = False
    for words in _top_level_operations(update):
        keywords = [(word, at) for word, at in words if word in _OPERATIONS or word in ("{", "DATA", "WHERE", "USING")]
        first = next((i for i, (word, _) in enumerate(keywords) if word in _OPERATIONS), None)
        if first is None:
            continue
        head = keywords[first][0]
        if head == "WITH":
            own_dataset = True
            continue
        following = keywords[first + 1][0] if len(keywords) > first + 1 else None
        if head not in ("INSERT", "DELETE") or following != "{":
            continue  # not a modify (its template in braces): INSERT DATA, DELETE DATA, DELETE WHERE, LOAD, ...
        rest = keywords[first + 1:]
        if any(word == "USING" for word, _ in rest):
            own_dataset = True
            continue
        where = next((at for word, at in rest if word == "WHERE"), None)
        if where is not None:
            positions.append(where)
    return positions, own_dataset


def with_dataset(update: str, default_graphs: Sequence[str], named_graphs: Sequence[str],
                 store_graphs: Sequence[str], *, from_request: bool) -> str:
    """The update with ``USING`` clauses giving each ``DELETE``/``INSERT … WHERE`` its dataset.

    ``from_request``: the request gave ``using-graph-uri`` / ``using-named-graph-uri`` (``default_graphs``,
    ``named_graphs``), which the SPARQL 1.1 Protocol forbids beside a ``WITH`` or ``USING`` in the text;
    otherwise the dataset is the union of ``store_graphs``.
    """
    positions, own_dataset = where_positions(update)
    if from_request and own_dataset:
        raise EndpointError("the request gives using-graph-uri / using-named-graph-uri and the update names its own "
                            "dataset (WITH or USING): give one of them", HTTPStatus.BAD_REQUEST)
    if not positions:
        return update
    defaults, named = (default_graphs, named_graphs) if from_request else (store_graphs, store_graphs)
    if not defaults and not named:
        return update
    clauses = "".join(f"USING <{g}> " for g in defaults) + "".join(f"USING NAMED <{g}> " for g in named)
    pieces, last = [], 0
    for at in positions:
        pieces += [update[last:at], clauses]
        last = at
    return "".join([*pieces, update[last:]])
