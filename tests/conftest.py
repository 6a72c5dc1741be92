"""Shared fixtures: the real datasets in ../shared (or $ACTIVITYKG_SHARED).

Without the shared folder the tests that need it are skipped locally, and fail under ``CI=true``:
CI must never pass by skipping the real data.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from tests import shared
from tests.support import RunningServer, free_port, require_program


@pytest.fixture(scope="session")
def kit_takes_dir() -> Path:
    """The folder of the ten KIT cooking takes (subject 2)."""
    return shared.require(shared.KIT_TAKES)


@pytest.fixture(scope="session")
def kit_dir() -> Path:
    return shared.require(shared.KIT)


@pytest.fixture(scope="session")
def ntu_dir() -> Path:
    return shared.require(shared.NTU)


@pytest.fixture(scope="session")
def cad120_evar_dir() -> Path:
    return shared.require(shared.CAD120_EVAR)


@pytest.fixture(scope="session")
def qcsp_dir() -> Path:
    """GQR's qualitative constraint networks and calculus tables, with ``answers.tsv``."""
    return shared.require(shared.QCSP)


@pytest.fixture(scope="session")
def owl_time_dir() -> Path:
    """The W3C OWL-Time ontology and its test suite (``test-suite/``)."""
    return shared.require(shared.OWL_TIME)


@pytest.fixture(scope="session")
def cad120_qsr_dir() -> Path:
    """QSR_Detector's hand-made RCC/QTC ground truth on CAD-120 2D object boxes."""
    return shared.require(shared.CAD120_QSR)


@pytest.fixture
def cli(capsys):
    """Run the ``activitykg`` command line in-process: ``cli("ground", path)`` → ``(exit status, stdout, stderr)``."""
    from activitykg.kg.cli import main

    def run(*args: str) -> tuple[int, str, str]:
        with pytest.raises(SystemExit) as exited:
            main(list(args))
        captured = capsys.readouterr()
        return exited.value.code, captured.out, captured.err

    return run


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


@pytest.fixture(scope="module")
def oxigraph_url(start_server, tmp_path_factory) -> str:
    """A fresh `oxigraph serve` (the PyPI package's server) on a free loopback port."""
    program = require_program("oxigraph")
    port = free_port()
    location = tmp_path_factory.mktemp("oxigraph-store")
    url = f"http://127.0.0.1:{port}/"
    start_server([program, "serve", "--location", str(location), "--bind", f"127.0.0.1:{port}"], url, "query")
    return url
