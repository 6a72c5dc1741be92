"""The wheel holds the packages and the SPARQL text, and nothing of the tests or the shared data."""

from __future__ import annotations

import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture(scope="module")
def wheel_names(tmp_path_factory) -> list[str]:
    out = tmp_path_factory.mktemp("wheel")
    subprocess.run([sys.executable, "-m", "pip", "wheel", "--quiet", "--no-deps", "-w", str(out), str(ROOT)],
                   check=True, timeout=600)
    (wheel,) = out.glob("activitykg-*.whl")
    return zipfile.ZipFile(wheel).namelist()


def test_wheel_holds_the_packages_and_queries(wheel_names):
    assert "grounding/recording.py" in wheel_names and "kg/cli/__init__.py" in wheel_names
    assert "ontology/__init__.py" in wheel_names
    queries = ROOT / "queries"
    for path in queries.rglob("*"):
        if path.is_file():
            assert f"kg/queries/{path.relative_to(queries).as_posix()}" in wheel_names
    assert not any(n.startswith(("queries/", "tests/", "benchmarks/")) for n in wheel_names)


def test_wheel_declares_the_console_script(wheel_names):
    assert any(n.endswith("entry_points.txt") for n in wheel_names)
