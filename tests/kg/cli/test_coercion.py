"""The CLI's coercion of plain option values (:mod:`activitykg.kg.cli.coercion`) against Typer's own, through pydantic:
the same values, the same errors."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import pytest
import typer
from typer import _coercion, core
from typer.testing import CliRunner

import activitykg.kg.cli  # noqa: F401 -- installs the coercion
from activitykg.kg.cli import coercion

app = typer.Typer(add_completion=False, pretty_exceptions_enable=False)


@app.command()
def show(
    text: Annotated[str, typer.Option("--text")] = "default",
    maybe: Annotated[str | None, typer.Option("--maybe")] = None,
    count: Annotated[int, typer.Option("--count")] = 3,
    workers: Annotated[int | None, typer.Option("--workers", min=1, max=64)] = None,
    rate: Annotated[float | None, typer.Option("--rate")] = None,
    scale: Annotated[float, typer.Option("--scale", min=0.0)] = 1,
    flag: Annotated[bool, typer.Option("--flag")] = False,
    path: Annotated[Path | None, typer.Option("--path")] = None,
    existing: Annotated[Path | None, typer.Option("--existing", exists=True, dir_okay=False)] = None,
    folder: Annotated[Path, typer.Option("--folder", file_okay=False)] = Path("here"),
    where: Annotated[Path | None, typer.Argument()] = None,
) -> None:
    print(repr((text, maybe, count, workers, rate, scale, flag, path, existing, folder, where)))


def _run(args: list[str], monkeypatch: pytest.MonkeyPatch, *, plain: bool) -> tuple[int, str]:
    with monkeypatch.context() as patched:
        if not plain:
            patched.setattr(core, "build_runtime_param", _coercion.build_runtime_param)
        result = CliRunner().invoke(app, args)
    return result.exit_code, result.output


CASES = [
    [], ["where"], ["--text", ""], ["--text", "a b"], ["--maybe", "x"],
    *(["--count", value] for value in ("0", "-7", "+4", " 5 ", "1_000", "007", "1.0", "1e3", "", "x",
                                       "123456789012345678901234")),
    *(["--workers", value] for value in ("1", "64", "0", "65", "-1", "2.0", "two")),
    *(["--rate", value] for value in ("60", "-3", "1.5", ".5", "1.", "1e3", "inf", "nan", " 2 ", "fast")),
    *(["--scale", value] for value in ("0", "0.5", "-0.5", "-1")),
    ["--flag"], ["--path", "a/b"], ["--path", ""], ["--path", "~/x"], ["--path", "  "],
    ["--existing", "pyproject.toml"], ["--existing", "no/such/file"], ["--existing", "tests"],
    ["--folder", "pyproject.toml"], ["--folder", "tests"], ["--folder", "new"],
]


@pytest.mark.parametrize("args", CASES, ids=" ".join)
def test_plain_values_coerce_as_typer_does(args, monkeypatch):
    assert coercion.install() is False  # installed once already, by the CLI
    assert _run(args, monkeypatch, plain=True) == _run(args, monkeypatch, plain=False)


def test_values_coerced_have_their_types(monkeypatch):
    code, output = _run(["--count", "-7", "--rate", "60", "--path", "a", "--workers", "2"], monkeypatch, plain=True)
    assert code == 0
    assert output.strip() == repr(("default", None, -7, 2, 60.0, 1.0, False, Path("a"), None, Path("here"), None))
