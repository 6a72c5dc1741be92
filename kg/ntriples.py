"""Writing N-Triples text: terms and lines, for building a recording's graph without per-triple objects.

N-Triples is what the store bulk-loads fastest, and its terms are valid SPARQL terms too, so the
same text serves ``INSERT DATA``. Only plain RDF 1.1 is written (no RDF 1.2 triple terms), so
rdflib and SWI-Prolog read every export.
"""

from __future__ import annotations

import math
from collections.abc import Iterable

from activitykg.ontology.iris import XSD

_ESCAPES = str.maketrans({"\\": "\\\\", '"': '\\"', "\n": "\\n", "\r": "\\r", "\t": "\\t"})


def iri(value: str) -> str:
    """``<value>``; the IRI must already be valid (minted by :class:`activitykg.ontology.namespaces.RecordingIRIs`)."""
    return f"<{value}>"


def text(value: str, language: str | None = None) -> str:
    """A string literal (``xsd:string``, or language-tagged)."""
    quoted = f'"{str(value).translate(_ESCAPES)}"'
    return f"{quoted}@{language}" if language else quoted


def double(value: float) -> str:
    """An ``xsd:double`` literal in Python's shortest exact form (``"1.5"^^xsd:double``)."""
    if not math.isfinite(value):
        raise ValueError(f"{value} is not a finite number; write no triple for a value not observed")
    return f'"{float(value)!r}"^^<{XSD.double}>'


def boolean(value: bool) -> str:
    """An ``xsd:boolean`` literal."""
    return f'"{"true" if value else "false"}"^^<{XSD.boolean}>'


def integer(value: int) -> str:
    """An ``xsd:integer`` literal."""
    return f'"{int(value)}"^^<{XSD.integer}>'


def typed(lexical: str, datatype: str) -> str:
    """A literal of any datatype (e.g. ``geo:wktLiteral``)."""
    return f'"{lexical.translate(_ESCAPES)}"^^<{datatype}>'


def lines(triples: Iterable[tuple[str, str, str]]) -> bytes:
    """N-Triples text of ``(subject, predicate, object)`` terms, one triple per line."""
    return "".join(f"{s} {p} {o} .\n" for s, p, o in triples).encode("utf-8")
