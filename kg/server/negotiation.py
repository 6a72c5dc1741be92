"""Content negotiation: which media type answers a request, from its ``Accept`` header (RFC 9110 §12.5.1).

Two sets of offers, in the server's order of preference (the first answers ``*/*`` or no ``Accept``):
:data:`RESULTS` for SELECT and ASK (SPARQL 1.1 Query Results JSON, XML, CSV, TSV) and :data:`GRAPHS`
for CONSTRUCT, DESCRIBE and resource descriptions (Turtle, N-Triples, JSON-LD, RDF/XML). Both offer
``text/html`` too, which browsers put first: they get a page instead of raw results.
"""

from __future__ import annotations

from collections.abc import Mapping

import pyoxigraph as ox

from activitykg.ontology.namespaces import FORMAT

HTML = "text/html"

#: Media types of SELECT/ASK results → their format (aliases included; the answer uses the canonical type).
RESULTS: dict[str, ox.QueryResultsFormat | None] = {
    "application/sparql-results+json": ox.QueryResultsFormat.JSON, "application/json": ox.QueryResultsFormat.JSON,
    "application/sparql-results+xml": ox.QueryResultsFormat.XML, "application/xml": ox.QueryResultsFormat.XML,
    "text/csv": ox.QueryResultsFormat.CSV, "text/tab-separated-values": ox.QueryResultsFormat.TSV,
    HTML: None,
}
#: Media types of RDF graphs → their syntax.
GRAPHS: dict[str, ox.RdfFormat | None] = {
    "text/turtle": ox.RdfFormat.TURTLE, "application/n-triples": ox.RdfFormat.N_TRIPLES,
    "application/ld+json": ox.RdfFormat.JSON_LD, "application/rdf+xml": ox.RdfFormat.RDF_XML,
    "application/xml": ox.RdfFormat.RDF_XML, "text/plain": ox.RdfFormat.N_TRIPLES, HTML: None,
}

#: Each format's W3C IRI, as the service description names it (pyoxigraph's ``RdfFormat.JSON_LD.iri``
#: is not W3C's).
FORMAT_IRIS: dict[ox.QueryResultsFormat | ox.RdfFormat, str] = {
    ox.QueryResultsFormat.JSON: str(FORMAT.SPARQL_Results_JSON),
    ox.QueryResultsFormat.XML: str(FORMAT.SPARQL_Results_XML),
    ox.QueryResultsFormat.CSV: str(FORMAT.SPARQL_Results_CSV),
    ox.QueryResultsFormat.TSV: str(FORMAT.SPARQL_Results_TSV),
    ox.RdfFormat.TURTLE: str(FORMAT.Turtle), ox.RdfFormat.N_TRIPLES: str(FORMAT["N-Triples"]),
    ox.RdfFormat.JSON_LD: str(FORMAT["JSON-LD"]), ox.RdfFormat.RDF_XML: str(FORMAT.RDF_XML),
}


def _ranges(accept: str) -> list[tuple[str, str, float]]:
    """The media ranges of an ``Accept`` header as ``(type, subtype, q)``; malformed parts are skipped."""
    ranges = []
    for part in accept.split(","):
        fields = [f.strip() for f in part.split(";")]
        if "/" not in fields[0]:
            continue
        kind, _, sub = fields[0].lower().partition("/")
        q = 1.0
        for parameter in fields[1:]:
            name, _, value = parameter.partition("=")
            if name.strip().lower() == "q":
                try:
                    q = min(max(float(value), 0.0), 1.0)
                except ValueError:
                    q = 0.0
        ranges.append((kind, sub, q))
    return ranges


def quality(accept: str, media_type: str) -> float:
    """How much ``accept`` wants ``media_type``: the q of the most specific range that matches it."""
    kind, _, sub = media_type.partition("/")
    best, best_q = -1, 0.0
    for r_kind, r_sub, q in _ranges(accept):
        if (r_kind, r_sub) == (kind, sub):
            specificity = 2
        elif r_kind == kind and r_sub == "*":
            specificity = 1
        elif (r_kind, r_sub) == ("*", "*"):
            specificity = 0
        else:
            continue
        if specificity > best:
            best, best_q = specificity, q
    return best_q


def negotiate(accept: str | None, offers: list[str]) -> str | None:
    """The offer the client prefers (ties go to the earlier offer); ``None`` if it accepts none of them."""
    if not accept or not accept.strip():
        return offers[0]
    scored = [(quality(accept, offer), -i, offer) for i, offer in enumerate(offers)]
    q, _, offer = max(scored)
    return offer if q > 0 else None


def canonical(media_type: str, offers: Mapping[str, ox.QueryResultsFormat | ox.RdfFormat | None]) -> str:
    """The media type an answer is labelled with: the format's own, for aliases such as application/json."""
    format = offers.get(media_type)
    return f"{HTML}; charset=utf-8" if format is None else format.media_type
