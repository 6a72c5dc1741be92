"""HermiT (the OWL 2 DL reasoner owlready2 ships) on rdflib graphs: consistency, unsatisfiable classes, types.

Consistency and unsatisfiable classes run HermiT's command line on an N-Triples file, with only the
action asked for (``-k`` or ``-U``): owlready2's ``sync_reasoner`` always classifies everything,
which takes minutes for DUL + SOMA. HermiT refuses literals outside the OWL 2 datatype map (such as
GeoSPARQL's ``geo:wktLiteral`` of keyframe geometries) unless told to ignore them, so every run
passes ``--ignoreUnsupportedDatatypes``: those literals then take no part in reasoning. :func:`inferred_types` goes through owlready2 and returns, for
each individual, the named classes HermiT infers for it. :func:`soma` reads DUL, SOMA and SOMA-HOME
from the shared folder (``grounding.datasets``).
"""

from __future__ import annotations

import shutil
import subprocess
import tempfile
from collections import defaultdict
from pathlib import Path

import owlready2
from rdflib import Graph, URIRef
from rdflib.namespace import OWL

from grounding import datasets
from grounding.errors import ActivityKGError

_HERMIT = Path(owlready2.__file__).resolve().parent / "hermit"
#: The SOMA files, in import order (SOMA imports DUL, SOMA-HOME imports both).
SOMA_FILES = ("DUL.owl", "SOMA.owl", "SOMA-HOME.owl")
#: Java heap for HermiT, in MB.
JAVA_MEMORY = 4000


class ReasonerError(ActivityKGError):
    """HermiT could not be run, or failed on its input."""


def soma(files: tuple[str, ...] = SOMA_FILES) -> Graph:
    """DUL, SOMA and SOMA-HOME (RDF/XML in the shared folder) in one graph, without their imports."""
    folder = datasets.dataset(datasets.SOMA)
    graph = Graph()
    for name in files:
        graph.parse(folder / name, format="xml")
    graph.remove((None, OWL.imports, None))
    return graph


def _write_ntriples(graph: Graph, path: Path) -> None:
    """Write the graph without ``owl:imports``: HermiT and owlready2 would fetch imports from the web,
    and everything they need is in the graph."""
    without_imports = Graph()
    without_imports += graph
    without_imports.remove((None, OWL.imports, None))
    without_imports.serialize(path, format="nt", encoding="utf-8")


def _failure(result: subprocess.CompletedProcess) -> ReasonerError:
    lines = (result.stderr or result.stdout).strip().splitlines()
    return ReasonerError(f"HermiT failed: {lines[-1] if lines else f'exit status {result.returncode}'}")


def _hermit(graph: Graph, *action: str) -> subprocess.CompletedProcess:
    java = shutil.which(owlready2.JAVA_EXE) or shutil.which("java")
    if java is None:
        raise ReasonerError("HermiT needs Java: no 'java' on PATH (install a JRE 11 or newer)")
    with tempfile.TemporaryDirectory(prefix="activitykg-hermit-") as tmp:
        path = Path(tmp) / "input.nt"
        _write_ntriples(graph, path)
        command = [java, f"-Xmx{JAVA_MEMORY}M", "-cp", f"{_HERMIT}:{_HERMIT / 'HermiT.jar'}",
                   "org.semanticweb.HermiT.cli.CommandLine", "--ignoreUnsupportedDatatypes", *action, path.as_uri()]
        return subprocess.run(command, capture_output=True, text=True, check=False)


def is_consistent(graph: Graph) -> bool:
    """True when HermiT finds the graph (an ontology with or without individuals) consistent."""
    result = _hermit(graph, "-k")
    if result.returncode == 0:
        return True
    if "InconsistentOntologyException" in result.stderr:
        return False
    raise _failure(result)


def unsatisfiable_classes(graph: Graph) -> set[URIRef]:
    """The named classes HermiT finds equivalent to ``owl:Nothing`` (the graph must be consistent)."""
    result = _hermit(graph, "-N", "-U")
    if result.returncode != 0:
        raise _failure(result)
    # With -N the output is "Classes equivalent to '<owl:Nothing IRI>':" and then one full IRI per line.
    lines = (line.strip() for line in result.stdout.splitlines()[1:])
    return {URIRef(line) for line in lines if line and line != str(OWL.Nothing)}


def unsatisfiable_among(graph: Graph, classes: list[URIRef]) -> set[URIRef]:
    """Those of ``classes`` that HermiT finds unsatisfiable in the graph, checked one by one in one run.

    Cheaper than :func:`unsatisfiable_classes` when the graph holds a large ontology such as SOMA.
    """
    result = _hermit(graph, *(f"--consistency=<{cls}>" for cls in classes))
    if result.returncode != 0:
        raise _failure(result)
    return {cls for cls in classes if f"<{cls}> is not satisfiable" in result.stdout}


def inferred_types(graph: Graph) -> dict[URIRef, set[URIRef]]:
    """For each named individual of the graph, every named class HermiT infers it to belong to.

    Runs owlready2's ``sync_reasoner`` (HermiT, classifying and realising) in a world of its own.
    """
    world = owlready2.World()
    with tempfile.TemporaryDirectory(prefix="activitykg-owlready-") as tmp:
        path = Path(tmp) / "input.nt"
        _write_ntriples(graph, path)
        world.get_ontology(path.as_uri()).load(format="ntriples")
        try:
            owlready2.sync_reasoner_hermit(world, infer_property_values=False, debug=0,
                                           ignore_unsupported_datatypes=True)
        except owlready2.OwlReadyInconsistentOntologyError:
            raise ReasonerError("HermiT finds the data inconsistent with the ontology") from None
    # Superclasses by subClassOf and equivalentClass (HermiT reports equivalences as the latter),
    # closed here: owlready2's SPARQL has no alternative paths.
    supers: dict[str, set[str]] = defaultdict(set)
    for sub, sup in world.sparql("SELECT ?a ?b WHERE { ?a rdfs:subClassOf ?b . FILTER(isIRI(?b)) }"):
        supers[sub.iri].add(sup.iri)
    for one, other in world.sparql("SELECT ?a ?b WHERE { ?a owl:equivalentClass ?b . FILTER(isIRI(?b)) }"):
        supers[one.iri].add(other.iri)
        supers[other.iri].add(one.iri)
    types: dict[URIRef, set[URIRef]] = defaultdict(set)
    for individual, cls in world.sparql("SELECT ?i ?c WHERE { ?i a owl:NamedIndividual . ?i a ?c . "
                                        "FILTER(isIRI(?c)) }"):
        todo, seen = [cls.iri], set()
        while todo:
            iri = todo.pop()
            if iri not in seen:
                seen.add(iri)
                todo.extend(supers[iri])
        types[URIRef(individual.iri)] |= {URIRef(iri) for iri in seen}
    return dict(types)
