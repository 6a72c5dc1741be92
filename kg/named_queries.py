"""The SPARQL library: named queries (``queries/*.rq``) and interaction rules (``queries/rules/*.rq``).

Every file starts with a comment header of ``# key: value`` lines::

    # name: interactions
    # description: Interactions of the recordings in time order, with task, agent and patient.
    # param: recording — IRI of a recording graph (optional)
    # order: 30            (rules only: rules run in ascending order)

The text is shipped in the wheel as ``kg/queries/``; in a source checkout it is the top-level
``queries/`` folder.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

import pyoxigraph as ox

import activitykg.queries
from activitykg.errors import ActivityKGError
from activitykg.kg.store import QueryResult, Store, StoreError, solutions
from activitykg.ontology.iris import PREFIXES, XSD, UnknownTerm, relation_term

_HEADER = re.compile(r"^#\s*([a-z]+)\s*:\s*(.*?)\s*$")
#: The prologue of a SPARQL text: whitespace, comments, ``PREFIX`` and ``BASE`` declarations (IRIs may hold ``#``).
PROLOGUE = re.compile(r"(?:\s+|#[^\n]*|PREFIX\s+[^\s:]*:\s*<[^>]*>|BASE\s*<[^>]*>)*", re.IGNORECASE)


#: A number as SPARQL writes one (integer, decimal or double).
NUMBER = re.compile(r"[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?")
_ROUNDED = {str(XSD.double), str(XSD.float), str(XSD.decimal)}


class QueryError(ActivityKGError):
    """A named query is unknown, or a query file or its header is malformed."""


@dataclass(frozen=True)
class NamedQuery:
    """A SPARQL text with the metadata of its header."""

    name: str
    description: str
    text: str
    path: Path | None = None
    params: dict[str, str] = field(default_factory=dict)
    order: int = 0

    @property
    def body(self) -> str:
        """The text after its prologue (comments, ``PREFIX`` and ``BASE`` declarations)."""
        # PROLOGUE matches at the start of every text (an empty prologue at least): its first match is the prologue.
        return PROLOGUE.sub("", self.text, count=1)

    @property
    def is_update(self) -> bool:
        """True for SPARQL updates (rules), false for queries."""
        return re.match(r"(INSERT|DELETE|WITH|LOAD|CLEAR|DROP|CREATE|ADD|MOVE|COPY)\b", self.body,
                        re.IGNORECASE) is not None


def queries_dir() -> Path:
    """The folder of the SPARQL library: the ``activitykg.queries`` package data (``queries/`` of a checkout)."""
    return Path(activitykg.queries.__file__).resolve().parent


def parse(text: str, *, path: Path | None = None, default_name: str = "query") -> NamedQuery:
    """Read the header of a SPARQL text."""
    meta: dict[str, str] = {}
    params: dict[str, str] = {}
    for line in text.splitlines():
        if not line.startswith("#"):
            break
        match = _HEADER.match(line)
        if not match:
            continue
        key, value = match.groups()
        if key == "param":
            name, _, meaning = value.partition("—")
            params[name.strip()] = meaning.strip()
        else:
            meta[key] = value
    order = meta.get("order", "0")
    if not order.lstrip("-").isdigit():
        raise QueryError(f"{path or default_name}: header 'order' is {order!r} (expected an integer)")
    return NamedQuery(meta.get("name", default_name), meta.get("description", ""), text, path, params, int(order))


def load(path: Path) -> NamedQuery:
    """Read one ``.rq`` file."""
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as err:
        raise QueryError(f"{path}: cannot be read ({err})") from None
    return parse(text, path=path, default_name=path.stem)


def library() -> dict[str, NamedQuery]:
    """The named queries by name, in file-name order."""
    return {q.name: q for q in (load(p) for p in sorted(queries_dir().glob("*.rq")))}


def rules() -> list[NamedQuery]:
    """The interaction rules in the order they run (their ``order`` header, then file name)."""
    found = [load(p) for p in sorted((queries_dir() / "rules").glob("*.rq"))]
    return sorted(found, key=lambda q: (q.order, q.name))


def resolve(name_or_file: str, stdin_text: str | None = None) -> NamedQuery:
    """A named query, a ``.rq`` file, or (``-``) the text read from stdin."""
    if name_or_file == "-":
        return parse(stdin_text or "", default_name="stdin")
    path = Path(name_or_file)
    if path.suffix == ".rq" or path.is_file():
        if not path.is_file():
            raise QueryError(f"{path}: no such query file")
        return load(path)
    known = library()
    if name_or_file not in known:
        raise QueryError(f"no named query {name_or_file!r} (known: {', '.join(known) or 'none'})")
    return known[name_or_file]


def readable(term: ox.NamedNode | ox.BlankNode | ox.Literal | ox.Triple | None) -> str:
    """A term as a table shows it: a prefixed name for the project's vocabularies, the IRI otherwise;
    a literal's value (numbers with fractions rounded to milliseconds); nothing for unbound."""
    if term is None:
        return ""
    if isinstance(term, ox.NamedNode):
        for prefix, namespace in PREFIXES.items():
            local = term.value.removeprefix(namespace)
            if local != term.value and re.fullmatch(r"[\w.-]*", local):
                return f"{prefix}:{local}"
        return term.value
    if isinstance(term, ox.Literal) and term.datatype.value in _ROUNDED and NUMBER.fullmatch(term.value):
        return f"{round(float(term.value), 3) + 0.0:.3f}".rstrip("0").rstrip(".")  # + 0.0: no "-0"
    if isinstance(term, ox.Literal):
        return term.value
    return str(term)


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
    recordings = {row["name"].value: row["graph"].value for row in solutions(
        store, "SELECT ?graph ?name WHERE { GRAPH ?graph { ?graph a akg:Recording ; rdfs:label ?name } }",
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
        graphs: list[str] | None = None) -> QueryResult:
    """Evaluate a query of the library (or a file) on the store; a bad query is a :class:`QueryError`."""
    if query.is_update:
        raise QueryError(f"{query.path or query.name}: is a SPARQL update; `activitykg query` only reads "
                         "(interaction rules run in `activitykg build`)")
    try:
        return store.query(query.text, graphs=graphs, substitutions=values, prefixes=PREFIXES)
    except StoreError as err:  # the parser's message, on one line
        raise QueryError(f"{query.path or query.name}: {' '.join(str(err).split())}") from None
