"""Publishing: every RDF serialisation holds the whole ontology, RDF/XML loads in owlready2, the HTML
documents every class and property with working in-page links, and the CLI writes them all."""

from __future__ import annotations

import re
from pathlib import Path

import owlready2
import pytest
from rdflib import Graph, URIRef
from rdflib.namespace import OWL, RDF

from activitykg import ontology
from activitykg.kg.cli import main
from activitykg.ontology import publish
from activitykg.ontology.namespaces import AKG


@pytest.fixture(scope="module")
def html(tmp_path_factory) -> str:
    page = publish.write_html(tmp_path_factory.mktemp("docs"))
    return page.read_text(encoding="utf-8")


@pytest.mark.parametrize("format", list(publish.RDF_FORMATS))
def test_each_rdf_format_holds_the_merged_ontology(format):
    graph = Graph().parse(data=publish.serialise(format), format=publish.RDF_FORMATS[format])
    merged = ontology.merged()
    assert len(graph) == len(merged)
    assert (ontology.ONTOLOGY, OWL.versionIRI, URIRef(f"{ontology.ONTOLOGY}/{ontology.VERSION}")) in graph
    assert len(list(graph.subjects(RDF.type, OWL.Ontology))) == 1  # one document, one header


def test_rdf_xml_loads_in_owlready2(tmp_path):
    path = publish.publish("owl", tmp_path / "activitykg.owl")
    loaded = owlready2.World().get_ontology(path.as_uri()).load()
    assert loaded.base_iri == f"{ontology.ONTOLOGY}#"
    assert loaded.RCC8_ec is not None and loaded.UnsafePassingOver is not None


def test_html_documents_every_class_and_property(html):
    documented = ontology.merged()
    terms = {s for kind in (OWL.Class, OWL.ObjectProperty, OWL.DatatypeProperty, OWL.AnnotationProperty)
             for s in documented.subjects(RDF.type, kind) if isinstance(s, URIRef) and s in AKG}
    shown = set(re.findall(r"<code>(https://w3id\.org/activitykg/ontology#[^<]+)</code>", html))
    assert len(terms) > 400 and not {str(t) for t in terms} - shown
    assert "activitykg: an ontology of everyday human activities" in html


def test_html_links_resolve_within_the_page(html):
    ids = set(re.findall(r'\sid="([^"]+)"', html))
    targets = re.findall(r'href="#([^"]+)"', html)
    assert targets and not [t for t in targets if t not in ids]


def test_cli_writes_every_format(tmp_path, capsys):
    for format in publish.RDF_FORMATS:
        with pytest.raises(SystemExit) as exited:
            main(["ontology", "--format", format, "--out", str(tmp_path / f"a.{format}")])
        assert exited.value.code == 0 and (tmp_path / f"a.{format}").stat().st_size > 100_000
    assert "wrote" in capsys.readouterr().err


def test_cli_writes_turtle_to_standard_output(capfdbinary):
    with pytest.raises(SystemExit) as exited:
        main(["ontology"])
    assert exited.value.code == 0
    assert len(Graph().parse(data=capfdbinary.readouterr().out, format="turtle")) == len(ontology.merged())


@pytest.mark.parametrize(("args", "message"), [
    (["--format", "pdf"], "expected one of ttl, owl, jsonld, nt, html"),
    (["--format", "html"], "give it with --out DIR"),
    (["--format", "ttl", "--out", "/no/such/folder/a.ttl"], "the folder /no/such/folder does not exist"),
])
def test_cli_errors_are_one_line_and_exit_2(args, message, capsys):
    with pytest.raises(SystemExit) as exited:
        main(["ontology", *args])
    err = capsys.readouterr().err
    assert exited.value.code == 2 and message in err and len(err.strip().splitlines()) == 1


def test_html_into_an_existing_file_is_refused(tmp_path):
    target = Path(tmp_path / "taken")
    target.write_text("x")
    with pytest.raises(publish.PublishError, match="is a file"):
        publish.publish("html", target)
