"""Helpers of the tests: servers they start on 127.0.0.1 and always stop, programs they need, example graphs."""

from __future__ import annotations

import os
import shutil
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

from activitykg import ontology


def free_port() -> int:
    """A TCP port on 127.0.0.1 that nothing listens on right now."""
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


def require_program(name: str) -> str:
    """The path of a program the tests run (skipped locally when missing, a failure under CI=true)."""
    found = shutil.which(name, path=os.path.dirname(sys.executable)) or shutil.which(name)
    if found is None:
        message = f"{name} is not installed (.ci/run installs it)"
        if os.environ.get("CI", "").lower() == "true":
            pytest.fail(f"CI=true: {message}")
        pytest.skip(message)
    return found


class RunningServer:
    """A server process started by a test: its base URL, its log, and a way to stop it."""

    def __init__(self, command: list[str], url: str, log: Path, env: dict[str, str] | None = None) -> None:
        self.url, self.log = url, log
        self._out = open(log, "wb")  # noqa: SIM115 - closed by stop()
        self.process = subprocess.Popen(command, stdout=self._out, stderr=subprocess.STDOUT,
                                        env={**os.environ, **(env or {})})

    def wait_until_up(self, probe: str, seconds: float = 30.0) -> None:
        """Wait until ``GET url + probe`` answers (any status), or fail with the server's log."""
        import httpx

        deadline = time.monotonic() + seconds
        while time.monotonic() < deadline:
            if self.process.poll() is not None:
                break
            try:
                httpx.get(self.url + probe, timeout=2.0)
                return
            except httpx.HTTPError:
                time.sleep(0.1)
        self.stop()
        pytest.fail(f"server {self.url} did not come up: {self.log.read_text(errors='replace')[-2000:]}")

    def stop(self) -> None:
        """Terminate the process (kill it if it does not end in 10 s)."""
        if self.process.poll() is None:
            self.process.terminate()
            try:
                self.process.wait(timeout=10)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait()
        self._out.close()


def example_graphs() -> list:
    """The worked example ABoxes of ``ontology/examples`` as :class:`activitykg.kg.store.GraphData`, one per recording."""
    from rdflib import Graph

    from activitykg.kg.store import GraphData
    from activitykg.ontology.namespaces import AKG, RDF

    graphs = []
    for path in sorted((ontology.SOURCES / "examples").glob("*.ttl")):
        graph = Graph().parse(path)
        recording = next(graph.subjects(RDF.type, AKG.Recording))
        graphs.append(GraphData(str(recording), graph.serialize(format="nt", encoding="utf-8")))
    return graphs


def reasonable_closure(abox: bytes) -> tuple[list, list]:
    """The ontology as ``reasonable`` (a general OWL 2 RL reasoner, in Rust) reads it, and its OWL 2 RL
    closure with the N-Triples ``abox``: ``(TBox triples, closure triples as rdflib terms)``.

    The TBox is the ontology without ``owl:FunctionalProperty`` (reasonable's rule for them needs memory
    quadratic in their values; in a recording graph they only equate a value with itself) and with the
    subsumptions between unions of named classes, which HermiT finds by cases and RL cannot — what the
    ``rl`` classifier read when it was reasonable, and the oracle of the compiled closure now.
    """
    import tempfile

    import pyoxigraph as ox
    import reasonable

    from activitykg.kg import rl
    from activitykg.kg.tbox import ontology_ntriples
    from activitykg.ontology.namespaces import OWL, RDF, RDFS

    tbox = [t for t in ox.parse(ontology_ntriples(), format=ox.RdfFormat.N_TRIPLES)
            if not (t.predicate.value == str(RDF.type) and t.object.value == str(OWL.FunctionalProperty))]
    unions = "".join(f"<{c}> <{RDFS.subClassOf}> <{s}> .\n" for c, supers in rl.compiled().class_supers.items()
                     for s in supers)
    with tempfile.TemporaryDirectory() as tmp:
        # reasonable reads files by their suffix, .ttl or .n3 only; N-Triples is valid Turtle.
        files = [Path(tmp) / name for name in ("ontology.ttl", "unions.ttl", "recording.ttl")]
        for file, data in zip(files, (ox.serialize(tbox, format=ox.RdfFormat.N_TRIPLES), unions.encode(), abox),
                              strict=True):
            file.write_bytes(data or b"")
        reasoner = reasonable.PyReasoner()
        for file in files:
            reasoner.load_file(str(file))
        return tbox, reasoner.reason()
