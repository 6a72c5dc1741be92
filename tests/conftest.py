"""Shared fixtures: the real datasets in ../shared (or $ACTIVITYKG_SHARED).

Without the shared folder the tests that need it are skipped locally, and fail under ``CI=true``:
CI must never pass by skipping the real data.
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from grounding import datasets


def _require(relative: Path) -> Path:
    try:
        return datasets.dataset(relative)
    except datasets.SharedDataMissing as missing:
        if os.environ.get("CI", "").lower() == "true":
            pytest.fail(f"CI=true and the shared data are missing: {missing}")
        pytest.skip(str(missing))


@pytest.fixture(scope="session")
def kit_takes_dir() -> Path:
    """The folder of the ten KIT cooking takes (subject 2)."""
    return _require(datasets.KIT_TAKES)


@pytest.fixture(scope="session")
def kit_dir() -> Path:
    return _require(datasets.KIT)


@pytest.fixture(scope="session")
def ntu_dir() -> Path:
    return _require(datasets.NTU)


@pytest.fixture(scope="session")
def cad120_evar_dir() -> Path:
    return _require(datasets.CAD120_EVAR)


@pytest.fixture(scope="session")
def qcsp_dir() -> Path:
    """GQR's qualitative constraint networks and calculus tables, with ``answers.tsv``."""
    return _require(datasets.QCSP)


@pytest.fixture(scope="session")
def owl_time_dir() -> Path:
    """The W3C OWL-Time ontology and its test suite (``test-suite/``)."""
    return _require(datasets.OWL_TIME)


@pytest.fixture(scope="session")
def cad120_qsr_dir() -> Path:
    """QSR_Detector's hand-made RCC/QTC ground truth on CAD-120 2D object boxes."""
    return _require(datasets.CAD120_QSR)


@pytest.fixture
def cli(capsys):
    """Run the ``activitykg`` command line in-process: ``cli("ground", path)`` → ``(exit status, stdout, stderr)``."""
    from kg.cli import main  # noqa: PLC0415 - only the tests of commands need the CLI

    def run(*args: str) -> tuple[int, str, str]:
        with pytest.raises(SystemExit) as exited:
            main(list(args))
        captured = capsys.readouterr()
        return exited.value.code, captured.out, captured.err

    return run


# -- servers the tests start on 127.0.0.1 and always stop ----------------------------------------------

def free_port() -> int:
    """A TCP port on 127.0.0.1 that nothing listens on right now."""
    import socket  # noqa: PLC0415

    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


def require_program(name: str) -> str:
    """The path of a program the tests run (skipped locally when missing, a failure under CI=true)."""
    import shutil  # noqa: PLC0415
    import sys  # noqa: PLC0415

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
        import subprocess  # noqa: PLC0415

        self.url, self.log = url, log
        self._out = open(log, "wb")
        self.process = subprocess.Popen(command, stdout=self._out, stderr=subprocess.STDOUT,
                                        env={**os.environ, **(env or {})})

    def wait_until_up(self, probe: str, seconds: float = 30.0) -> None:
        """Wait until ``GET url + probe`` answers (any status), or fail with the server's log."""
        import time  # noqa: PLC0415

        import httpx  # noqa: PLC0415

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
        import subprocess  # noqa: PLC0415

        if self.process.poll() is None:
            self.process.terminate()
            try:
                self.process.wait(timeout=10)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait()
        self._out.close()


@pytest.fixture(scope="module")
def start_server(tmp_path_factory):
    """Start server processes for a test module: ``start_server(command, url, probe)``; all are stopped after it."""
    started: list[RunningServer] = []

    def start(command: list[str], url: str, probe: str = "", env: dict[str, str] | None = None) -> RunningServer:
        log = tmp_path_factory.mktemp("server") / "server.log"
        server = RunningServer(command, url, log, env)
        started.append(server)
        server.wait_until_up(probe)
        return server

    yield start
    for server in started:
        server.stop()


def example_graphs() -> list:
    """The worked example ABoxes of ``ontology/examples`` as :class:`kg.store.GraphData`, one graph per recording."""
    from rdflib import Graph  # noqa: PLC0415

    from kg.store import GraphData  # noqa: PLC0415
    from ontology.namespaces import AKG, RDF  # noqa: PLC0415

    graphs = []
    for path in sorted((Path(__file__).resolve().parent.parent / "ontology" / "examples").glob("*.ttl")):
        graph = Graph().parse(path)
        recording = next(graph.subjects(RDF.type, AKG.Recording))
        graphs.append(GraphData(str(recording), graph.serialize(format="nt", encoding="utf-8")))
    return graphs
