"""The notebooks run top to bottom on a fresh kernel (a cell that raises fails the suite); they are
committed without outputs."""

from __future__ import annotations

from pathlib import Path

import nbformat
import pytest
from nbclient import NotebookClient

NOTEBOOKS = sorted((Path(__file__).resolve().parent.parent / "notebooks").glob("*.ipynb"))

#: Notebooks that read the real datasets, and the fixture that finds them (skipped locally without
#: ../shared, a failure under CI=true).
SHARED_DATA = {"02_kit_cooking.ipynb": "kit_takes_dir"}


def test_there_are_notebooks():
    assert [p.name for p in NOTEBOOKS] == ["01_pass_the_cup.ipynb", "02_kit_cooking.ipynb",
                                           "03_query_the_graph.ipynb"]


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_committed_without_outputs(path):
    notebook = nbformat.read(path, as_version=4)
    nbformat.validate(notebook)
    for cell in notebook.cells:
        if cell.cell_type == "code":
            assert cell.outputs == [] and cell.execution_count is None, f"{path.name}: strip the outputs"


@pytest.mark.parametrize("path", [pytest.param(p, marks=pytest.mark.shared) if p.name in SHARED_DATA else p
                                  for p in NOTEBOOKS], ids=lambda p: p.stem)
def test_runs_top_to_bottom(path, request):
    if path.name in SHARED_DATA:
        request.getfixturevalue(SHARED_DATA[path.name])
    notebook = nbformat.read(path, as_version=4)
    client = NotebookClient(notebook, timeout=120, kernel_name="python3",
                            resources={"metadata": {"path": str(path.parent)}})
    client.execute()  # raises CellExecutionError, with the cell and its traceback, if a cell raises
    images = sum("image/png" in output.get("data", {}) for cell in notebook.cells if cell.cell_type == "code"
                 for output in cell.outputs)
    assert images >= 1, f"{path.name}: shows no picture"
