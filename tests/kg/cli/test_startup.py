"""What the CLI's start leaves out: no pydantic, httpx, rdflib or shapely for a build, and the app of the one
command run (:func:`activitykg.kg.cli._app_for`) answering as the whole app does."""

from __future__ import annotations

import subprocess
import sys

import pytest
from typer.testing import CliRunner

from activitykg.kg import cli

NAMES = ("info", "demo", "ground", "build", "query", "explain", "evaluate", "ontology", "export", "serve")


@pytest.mark.parametrize("args", [[name, "--help"] for name in NAMES] + [["build", "--workers", "0"],
                                  ["build", "--no-such-option"], ["query", "no-such-query"], ["info"]], ids=" ".join)
def test_the_app_of_one_command_answers_as_the_whole_app(args):
    alone = cli._app_for(args)
    assert alone is not cli.app
    runner = CliRunner()
    ours, whole = runner.invoke(alone, args, prog_name="activitykg"), runner.invoke(cli.app, args, prog_name="activitykg")
    assert (ours.exit_code, ours.output) == (whole.exit_code, whole.output)


@pytest.mark.parametrize("args", [[], ["--help"], ["constraints", "--help"], ["plot", "--help"], ["no-such-command"],
                                  ["--build"]], ids=" ".join)
def test_groups_and_the_rest_go_to_the_whole_app(args):
    assert cli._app_for(args) is cli.app


def test_a_build_imports_no_pydantic(kit_takes_dir, tmp_path):
    take, store = kit_takes_dir / "take_0", tmp_path / "kg"
    script = ("import sys\nfrom activitykg.kg.cli import main\ntry:\n    main(sys.argv[1:])\nexcept SystemExit as e:\n"
              "    assert not e.code, e.code\nprint(sorted({'pydantic', 'httpx', 'rdflib', 'shapely'} & set(sys.modules)))")
    result = subprocess.run([sys.executable, "-c", script, "build", str(take), "--store", str(store)],
                            capture_output=True, text=True, timeout=300, check=True)
    assert result.stdout.splitlines()[-1] == "[]", result.stdout
