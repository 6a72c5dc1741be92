"""The command line end to end: help, info on every dataset, the demo and its story, usage errors."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from activitykg.kg.cli import main

COMMANDS = ("demo", "ground", "build", "query", "export", "serve", "ontology", "evaluate", "info", "constraints")


def run_cli(*args: str) -> subprocess.CompletedProcess:
    """Run the installed console script (or ``python -m activitykg`` when not installed) in a subprocess."""
    script = Path(sys.executable).parent / "activitykg"
    command = [str(script)] if script.exists() else [sys.executable, "-m", "activitykg"]
    env = {**os.environ, "COLUMNS": "200"}
    return subprocess.run([*command, *args], capture_output=True, text=True, timeout=120, env=env, check=False)


def test_help_lists_every_command():
    result = run_cli("--help")
    assert result.returncode == 0
    for command in COMMANDS:
        assert command in result.stdout


def test_info_on_each_real_dataset(kit_takes_dir, ntu_dir, cad120_evar_dir):
    for path, expected in ((kit_takes_dir / "take_0", "right hand_1"),
                           (ntu_dir / "S001C001P001R001A006.skeleton", "person_1"),
                           (next((cad120_evar_dir / "all").rglob("0510182019.json")), "apple_1")):
        result = run_cli("info", str(path))
        assert result.returncode == 0, result.stderr
        assert expected in result.stdout and "ground truth" in result.stdout


def test_info_with_explicit_format_and_rate(kit_takes_dir, capsys):
    with pytest.raises(SystemExit) as exited:
        main(["info", str(kit_takes_dir / "take_0"), "--format", "kit", "--rate", "60"])
    assert exited.value.code == 0
    assert "9.78 s" in capsys.readouterr().out  # 587 frames at 60 Hz


def test_wrong_format_is_one_line_and_exit_2(ntu_dir):
    result = run_cli("info", str(ntu_dir / "S001C001P001R001A006.skeleton"), "--format", "cad120-evar")
    assert result.returncode == 2 and "Traceback" not in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1


def test_demo_tells_the_story_and_flags_the_unsafe_passing_over():
    result = run_cli("demo")
    assert result.returncode == 0, result.stderr
    story = " ".join(result.stdout.split())
    # The paper's interactions in its order (KIT's approach and lift of the same movements are told too).
    told = [story.find(words) for words in ("Person1 reaches for the cup", "picks up the cup",
                                            "passes the cup over the laptop to Person2")]
    assert -1 not in told and told == sorted(told)
    assert "passes the cup over the laptop to Person2" in story and "Person2 puts the cup down on the table" in story
    assert "unsafe passing-over: Person1 passes the cup over the laptop to Person2" in story


@pytest.mark.parametrize(("route", "cup"), [("around", "full"), ("over", "empty")])
def test_demo_no_unsafe_passing_over_unless_full_and_over(route, cup):
    result = run_cli("demo", "--route", route, "--cup", cup)
    assert result.returncode == 0, result.stderr
    assert "no unsafe passing-over" in result.stdout and "Person2 reaches for the cup" in result.stdout


def test_usage_error_exits_2(capsys):
    with pytest.raises(SystemExit) as exited:
        main(["info"])
    assert exited.value.code == 2
