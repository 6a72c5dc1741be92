"""The HTML pages browsers get: the start page with a query form, results tables, resource descriptions.

Plain HTML, every value escaped. IRIs of the served data and of the ontology link to this server
(so one can browse a recording from entity to action to fluent); other IRIs link out. Names are
shortened with the project's prefixes (``akg:``, ``dul:``, ``soma:`` …).
"""

from __future__ import annotations

from html import escape
from urllib.parse import quote

from activitykg.ontology.namespaces import (
    AKG,
    DCTERMS,
    DUL,
    GEO,
    ONTOLOGY,
    OWL,
    PROV,
    RDF,
    RDFS,
    SKOS,
    SOMA,
    SOSA,
    TIME,
    XSD,
)

#: Rows of a table shown in a page; the machine-readable answers have all of them.
MAX_ROWS = 2000

_PREFIXES = {"akg": AKG, "dul": DUL, "soma": SOMA, "rdf": RDF, "rdfs": RDFS, "owl": OWL, "xsd": XSD,
             "prov": PROV, "time": TIME, "geo": GEO, "sosa": SOSA, "skos": SKOS, "dcterms": DCTERMS}

_STYLE = """body{font-family:system-ui,sans-serif;margin:2em auto;max-width:75em;padding:0 1em;color:#222}
table{border-collapse:collapse;width:100%}td,th{border-bottom:1px solid #ddd;padding:.3em .5em;text-align:left;
vertical-align:top}th{background:#f4f4f4}code,textarea,pre{font-family:ui-monospace,monospace}
textarea{width:100%;height:12em}.note{color:#666}a{color:#0645ad;text-decoration:none}"""

EXAMPLE_QUERY = f"""PREFIX akg: <{AKG}>
PREFIX dul: <{DUL}>
PREFIX soma: <{SOMA}>
PREFIX rdfs: <{RDFS}>
SELECT ?action ?label ?task ?begin ?end WHERE {{
  ?action a dul:Action ; rdfs:label ?label ; dul:executesTask/a ?task ;
          (akg:occursIn|akg:occursAt) [ soma:hasIntervalBegin ?begin ; soma:hasIntervalEnd ?end ] .
  FILTER (STRSTARTS(STR(?task), STR(akg:)))
}} ORDER BY ?begin"""


class Linker:
    """Turns IRIs into links: data under ``base`` and ontology terms to this server, others as they are."""

    def __init__(self, base: str) -> None:
        self.base = base

    def href(self, iri: str) -> str:
        """Where a link to ``iri`` points."""
        if iri.startswith(str(ONTOLOGY)):
            return "/ontology" + iri[len(str(ONTOLOGY)):]
        if iri.startswith(self.base):
            return "/" + iri[len(self.base):]
        return iri

    @staticmethod
    def short(iri: str) -> str:
        """``akg:Cup`` for an IRI in a known namespace, else the IRI."""
        for prefix, namespace in _PREFIXES.items():
            if iri.startswith(str(namespace)) and len(iri) > len(str(namespace)):
                return f"{prefix}:{iri[len(str(namespace)):]}"
        return iri

    def term(self, value: dict) -> str:
        """One RDF term of SPARQL JSON results as HTML."""
        kind, text = value["type"], value["value"]
        if kind == "uri":
            return f'<a href="{escape(self.href(text))}">{escape(self.short(text))}</a>'
        if kind == "bnode":
            return f"<code>_:{escape(text)}</code>"
        if "xml:lang" in value:
            return f'{escape(text)} <span class="note">@{escape(value["xml:lang"])}</span>'
        datatype = value.get("datatype")
        suffix = f' <span class="note">{escape(self.short(datatype))}</span>' if datatype else ""
        return escape(text) + suffix


def page(title: str, body: str) -> str:
    """A whole HTML document."""
    return (f'<!DOCTYPE html><html lang="en"><head><meta charset="utf-8"><title>{escape(title)}</title>'
            f'<style>{_STYLE}</style></head><body><nav><a href="/">activitykg</a> · <a href="/query">SPARQL</a>'
            f' · <a href="/ontology">ontology</a></nav><h1>{escape(title)}</h1>{body}</body></html>')


def query_form(query: str = EXAMPLE_QUERY) -> str:
    """A form that sends a query to the endpoint (the answer comes back as a page)."""
    return (f'<form action="/query" method="get"><textarea name="query" aria-label="SPARQL query">{escape(query)}'
            '</textarea><p><button type="submit">Run query</button> <span class="note">Clients get JSON, XML, '
            'CSV or TSV by Accept; CONSTRUCT gives Turtle, N-Triples, JSON-LD or RDF/XML.</span></p></form>')


def start_page(graphs: list[tuple[str, str | None]], linker: Linker, *, writable: bool) -> str:
    """The server's start page: the graphs it holds, links to the ontology, a query form."""
    rows = "".join(f'<tr><td><a href="{escape(linker.href(g))}">{escape(label or g)}</a></td>'
                   f"<td><code>{escape(g)}</code></td></tr>" for g, label in graphs)
    mode = "accepts updates with its bearer token" if writable else "is read-only"
    return page("activitykg knowledge graph", (
        f"<p>{len(graphs)} named graphs: one per recording, its inferred graph, and the ontology. "
        f'The SPARQL 1.1 endpoint is <a href="/query"><code>/query</code></a> (its service description: '
        f'GET it without a query); the Graph Store Protocol is at <code>/store</code>; this server {mode}.</p>'
        f"<table><tr><th>graph</th><th>IRI</th></tr>{rows}</table><h2>Query</h2>{query_form()}"))


def results_page(results: dict, linker: Linker, query: str) -> str:
    """SPARQL JSON results (SELECT or ASK) as a page with the query form above them."""
    if "boolean" in results:
        body = f"<p>ASK: <strong>{'true' if results['boolean'] else 'false'}</strong></p>"
    else:
        names = results["head"]["vars"]
        bindings = results["results"]["bindings"]
        header = "".join(f"<th>{escape(n)}</th>" for n in names)
        rows = "".join("<tr>" + "".join(f"<td>{linker.term(b[n]) if n in b else ''}</td>" for n in names) + "</tr>"
                       for b in bindings[:MAX_ROWS])
        shown = f"the first {MAX_ROWS} of {len(bindings)}" if len(bindings) > MAX_ROWS else str(len(bindings))
        body = f"<p>{shown} results</p><table><tr>{header}</tr>{rows}</table>"
    return page("SPARQL query", query_form(query) + body)


def text_page(title: str, text: str) -> str:
    """A graph answer (Turtle) shown as text."""
    return page(title, f"<pre>{escape(text)}</pre>")


def description_page(iri: str, results: dict, linker: Linker) -> str:
    """A resource's statements (rows ``?direction ?property ?value ?graph``) as a page."""
    out: list[str] = []
    incoming: list[str] = []
    for b in results["results"]["bindings"]:
        row = (f"<tr><td>{linker.term(b['property'])}</td><td>{linker.term(b['value'])}</td>"
               f"<td>{linker.term(b['graph'])}</td></tr>")
        (out if b["direction"]["value"] == "out" else incoming).append(row)
    head = "<tr><th>property</th><th>value</th><th>graph</th></tr>"
    body = (f"<p><code>{escape(iri)}</code> · as RDF: <code>Accept: text/turtle</code> or "
            f'<a href="/query?query={quote(f"DESCRIBE <{iri}>")}">DESCRIBE</a></p>')
    body += f"<table>{head}{''.join(out)}</table>"
    if incoming:
        body += (f"<h2>Referenced by</h2><table><tr><th>property</th><th>subject</th><th>graph</th></tr>"
                 f"{''.join(incoming)}</table>")
    if len(out) + len(incoming) >= MAX_ROWS:
        body += f'<p class="note">The first {MAX_ROWS} statements; the SPARQL endpoint has them all.</p>'
    return page(Linker.short(iri), body)
