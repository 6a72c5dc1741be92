"""Fuzzing the text inputs: grounding configurations and evaluation mappings (TOML), GQR networks
(``.csp``), asserted constraints (Turtle) and SPARQL queries through ``activitykg query``.

The property, for every mutated input: an :class:`~activitykg.errors.ActivityKGError` of one line
naming the file (the CLI's exit status 2), or a result equal to what a clean reading of the input
gives (tomllib, a plain parse of the GQR format, rdflib, pyoxigraph evaluating the text directly).
"""

from __future__ import annotations

import contextlib
import dataclasses
import io
import math
import tempfile
import tomllib
from pathlib import Path

import pyoxigraph as ox
import pytest
from hypothesis import given
from hypothesis import strategies as st

from activitykg.errors import ActivityKGError
from activitykg.grounding import config as grounding_config
from activitykg.grounding.calculi import calculus
from activitykg.grounding.calculi.gqr import catalogue_to_gqr, read_networks
from activitykg.kg.cli import main
from activitykg.kg.constraints import parse_assertions
from activitykg.kg.evaluate import MAPPINGS, load_mapping
from activitykg.kg.named_queries import library
from activitykg.kg.pipeline import install_ontology
from activitykg.kg.store import GraphStore
from activitykg.ontology.namespaces import AKG, PREFIXES
from tests import shared
from tests.fuzz import reference
from tests.fuzz.mutations import FUZZ, mutated_bytes, mutated_lines
from tests.support import example_graphs


def clear_error(error: BaseException, *names: str) -> None:
    """What the CLI shows as ``activitykg: error: …``: the project's error, naming the input (the CLI
    prints it as one line whatever it quotes: :func:`activitykg.errors.one_line`)."""
    assert isinstance(error, ActivityKGError), repr(error)
    assert any(name in str(error) for name in names), str(error)


def run_cli(*args: str) -> tuple[int, str, str]:
    """The CLI in-process, its output captured (the ``cli`` fixture is per test, not per example)."""
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            main(list(args))
            code = 0
        except SystemExit as exited:
            code = exited.code
    return code, out.getvalue(), err.getvalue()


def written(folder: str, name: str, data: str | bytes) -> Path:
    path = Path(folder) / name
    if isinstance(data, str):
        data = data.encode("utf-8", "surrogatepass")
    path.write_bytes(data)
    return path


# -- grounding configuration ----------------------------------------------------------------------

DEFAULTS = grounding_config.to_toml(grounding_config.GroundingConfig())


def _leaves(table: dict, prefix: tuple = ()) -> list[tuple[tuple, object]]:
    return [leaf for key, value in table.items()
            for leaf in (_leaves(value, (*prefix, key)) if isinstance(value, dict) else [((*prefix, key), value)])]


def _as_config(value: object) -> object:
    return tuple(_as_config(v) for v in value) if isinstance(value, list) else value


@FUZZ
@given(text=mutated_lines(DEFAULTS))
def test_grounding_configurations(text):
    with tempfile.TemporaryDirectory() as folder:
        path = written(folder, "grounding.toml", text)
        try:
            config = grounding_config.load(path)
        except Exception as error:  # the property is about which exceptions there are
            clear_error(error, str(path))
            return
        for keys, value in _leaves(tomllib.loads(text)):
            held = config
            for key in keys:
                held = getattr(held, key)
            assert held == _as_config(value), keys
        numbers = [v for f in dataclasses.fields(config) if dataclasses.is_dataclass(getattr(config, f.name))
                   for v in dataclasses.astuple(getattr(config, f.name)) if isinstance(v, float)]
        assert all(math.isfinite(v) for v in numbers), numbers  # nan or inf is no threshold
        assert grounding_config.load(written(folder, "again.toml", grounding_config.to_toml(config))) == config


# -- evaluation mappings --------------------------------------------------------------------------

@FUZZ
@given(text=mutated_lines((MAPPINGS / "kit.toml").read_text(encoding="utf-8")))
def test_evaluation_mappings(text):
    with tempfile.TemporaryDirectory() as folder:
        path = written(folder, "mapping.toml", text)
        try:
            mapping = load_mapping(path)
        except Exception as error:  # the property is about which exceptions there are
            clear_error(error, str(path))
            return
        clean = tomllib.loads(text)
        assert mapping.dataset == clean["dataset"] == "kit" and mapping.unassigned == clean["unassigned"]
        assert mapping.actions == {str(AKG[key.removeprefix("akg:")]): value for key, value in clean["actions"].items()}


# -- GQR networks ---------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def networks_text() -> str:
    """Two real RCC-8 networks of GQR's benchmark set."""
    text = (shared.require(shared.QCSP) / "data" / "rcc8" / "csp" / "example-10x10.csp").read_text()
    return "\n.\n".join(text.split("\n.\n")[:2]) + "\n.\n"


@FUZZ
@given(data=st.data())
def test_gqr_networks(networks_text, data):
    text = data.draw(mutated_lines(networks_text) | mutated_bytes(networks_text.encode()).map(
        lambda b: b.decode("latin-1")))
    rcc8 = calculus("rcc8")
    with tempfile.TemporaryDirectory() as folder:
        path = written(folder, "nets.csp", text)
        try:
            networks = read_networks(path, rcc8)
        except Exception as error:  # the property is about which exceptions there are
            clear_error(error, str(path))
            return
        names = catalogue_to_gqr("rcc8")
        found = [(len(n), n.name, [(c.source, c.target, frozenset(names[s] for s in rcc8.symbols_of(c.relation)))
                                   for c in n.constraints]) for n in networks]
        assert found == reference.gqr_networks(path)


# -- asserted constraints (Turtle) ----------------------------------------------------------------

GRAPH = "https://w3id.org/activitykg/recording/fuzz"
CONSTRAINTS = """# the cup is never inside the laptop; the spoon is in the cup while stirring
<constraint/1> a akg:QualitativeConstraint ; akg:constraintSubject <entity/cup> ;
    akg:constraintObject <entity/laptop> ; akg:allowsRelation akg:RCC8_dc, akg:RCC8_ec .
<constraint/2> a akg:QualitativeConstraint ; akg:constraintSubject <entity/spoon> ;
    akg:constraintObject <entity/cup> ; akg:allowsRelation akg:RCC8_tpp, akg:RCC8_ntpp ;
    akg:appliesIn <interval/stir> .
<interval/stir> soma:hasIntervalBegin 2.0e0 ; soma:hasIntervalEnd 3.5e0 .
<constraint/3> a akg:QualitativeConstraint ; akg:constraintSubject <action/1> ;
    akg:constraintObject <action/2> ; akg:allowsRelation time:intervalBefore, time:intervalMeets .
"""


@FUZZ
@given(data=st.data())
def test_asserted_constraints(data):
    document = data.draw(mutated_lines(CONSTRAINTS).map(str.encode) | mutated_bytes(CONSTRAINTS.encode()))
    try:
        _, asserted = parse_assertions(document, "constraints.ttl", GRAPH)
    except Exception as error:  # the property is about which exceptions there are
        clear_error(error, "constraints.ttl")
        return
    # The clean reading: the same Turtle parsed on its own, and the constraints' ends asked for directly.
    prologue = "".join(f"@prefix {name}: <{iri}> .\n" for name, iri in PREFIXES.items()).encode()
    clean = ox.Store()
    clean.load(prologue + document, format=ox.RdfFormat.TURTLE, base_iri=f"{GRAPH}/")
    ends = clean.query(f"SELECT ?s ?o WHERE {{ ?c a <{AKG.QualitativeConstraint}> ; <{AKG.constraintSubject}> ?s ; "
                       f"<{AKG.constraintObject}> ?o }}")
    assert {(f.source, f.target) for f in asserted} == {(row["s"].value, row["o"].value) for row in ends}


# -- SPARQL through `activitykg query` ------------------------------------------------------------

@pytest.fixture(scope="module")
def store(tmp_path_factory) -> str:
    path = tmp_path_factory.mktemp("fuzz-sparql") / "kg"
    with GraphStore(path) as target:
        target.replace_graphs(example_graphs())
        install_ontology(target)
    return str(path)


QUERIES = [q.text for q in library().values()]


@FUZZ
@given(data=st.data())
def test_sparql_queries(store, data):
    text = data.draw(st.sampled_from(QUERIES).flatmap(mutated_lines))
    with tempfile.TemporaryDirectory() as folder:
        path = written(folder, "query.rq", text)
        code, out, err = run_cli("query", str(path), "--store", store, "--format", "json")
        if code != 0:
            assert code == 2 and err.startswith("activitykg: error: ") and err.count("\n") == 1, err
            return
        with GraphStore(Path(store), read_only=True) as clean:
            answer = clean.store.query(text, use_default_graph_as_union=True, prefixes=PREFIXES)
            if isinstance(answer, ox.QueryTriples):
                return  # a CONSTRUCT: --format json is refused above, so this is not reached
            direct = answer.serialize(format=ox.QueryResultsFormat.JSON)
        assert reference.result_rows(out.encode()) == reference.result_rows(direct)
        code, _, err = run_cli("query", str(path), "--store", store)  # the table of the same answer
        assert code == 0, err
