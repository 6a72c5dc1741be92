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
