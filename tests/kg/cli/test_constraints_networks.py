"""``activitykg reason`` end to end: GQR benchmark files in, one verdict line per network out."""

from __future__ import annotations

import csv
import os
import subprocess
import sys
from pathlib import Path

import pytest

from activitykg.grounding.calculi import calculus as named_calculus
from activitykg.grounding.calculi import consistency as consistency_module
from activitykg.grounding.calculi.generate import renz_nebel
from activitykg.grounding.calculi.gqr import write_networks
from activitykg.kg.store import GraphStore

WORDS = {"closure": ("not-closed", "closed"), "consistency": ("inconsistent", "consistent")}
COLUMNS = {"closure": "gqr_pc(1=a-closed)", "consistency": "gqr_consistency(1=consistent)"}


def expected_lines(qcsp_dir: Path, mode: str) -> dict[tuple[str, str], list[str]]:
    """Per (calculus, file): the lines ``INDEX<TAB>HEADER<TAB>verdict`` GQR's answers call for."""
    out: dict[tuple[str, str], list[str]] = {}
    with open(qcsp_dir / "answers.tsv", newline="") as f:
        for row in csv.DictReader(f, delimiter="\t"):
            word = WORDS[mode][int(row[COLUMNS[mode]])]
            out.setdefault((row["calculus"], row["file"]), []).append(f"{row['index']}\t{row['header']}\t{word}")
    return out


@pytest.mark.shared
@pytest.mark.parametrize("mode", ["closure", "consistency"])
def test_every_shipped_file_gets_gqr_verdicts_in_file_order(qcsp_dir, cli, mode):
    flags = ["--consistency"] if mode == "consistency" else []
    for (calculus, file), lines in expected_lines(qcsp_dir, mode).items():
        code, out, err = cli("constraints", "networks", str(qcsp_dir / file), "--calculus", calculus, *flags)
        assert code == 0, err
        assert out.splitlines() == lines, file
        summary = err.strip().splitlines()[-1]
        assert f"{len(lines)} {calculus} network" in summary and " s reasoning" in summary, summary
        yes = sum(line.split("\t")[-1] == WORDS[mode][1] for line in lines)
        assert f": {yes} {WORDS[mode][1]}, {len(lines) - yes} " in summary, summary


@pytest.mark.shared
def test_console_script_runs_a_benchmark_file(qcsp_dir):
    """The installed ``activitykg`` in a fresh process (loading the compiled kernel from its cache)."""
    script = Path(sys.executable).parent / "activitykg"
    command = [str(script)] if script.exists() else [sys.executable, "-m", "activitykg"]
    file = "data/allen/csp/example-10x10.csp"
    result = subprocess.run([*command, "constraints", "networks", str(qcsp_dir / file), "-c", "allen", "--consistency"],
                            capture_output=True, text=True, timeout=300, env={**os.environ, "COLUMNS": "200"}, check=False)
    assert result.returncode == 0, result.stderr
    assert result.stdout.splitlines() == expected_lines(qcsp_dir, "consistency")["allen", file]
    assert "example-10x10.csp: 10 allen networks: 9 consistent, 1 inconsistent (1 of them algebraically closed)" \
        in result.stderr


@pytest.mark.shared
def test_a_hard_file_gets_gqrs_verdicts(qcsp_dir, cli):
    """Random RCC-8 networks near the phase transition, made by GQR's generator, decided as GQR decides them."""
    file = "hard/rcc8-n50-d11-s4.csp"
    with open(qcsp_dir / "hard-answers.tsv", newline="") as f:
        rows = [r for r in csv.DictReader(f, delimiter="\t") if r["file"] == file]
    code, out, err = cli("constraints", "networks", str(qcsp_dir / file), "-c", "rcc8", "--consistency", "--timeout", "60")
    assert code == 0, err
    assert out.splitlines() == [f"{r['index']}\t{r['header'].partition(' ')[2]}\t"
                                f"{WORDS['consistency'][int(r['gqr_consistency'])]}" for r in rows]
    assert "50 rcc8 networks: 10 consistent, 40 inconsistent (0 of them algebraically closed); search: " in err


def test_timeout_ends_a_search_with_verdict_unknown(tmp_path, cli, monkeypatch):
    allen = named_calculus("allen")
    path = tmp_path / "hard.csp"
    write_networks([renz_nebel(allen, 40, 9.5, 6.5, seed) for seed in range(3)], path)
    monkeypatch.setattr(consistency_module, "FIRST_SLICE", 1)
    code, out, err = cli("constraints", "networks", str(path), "-c", "allen", "--consistency", "--timeout", "0")
    verdicts = [line.split("\t")[-1] for line in out.splitlines()]
    assert code == 0 and len(verdicts) == 3 and "unknown" in verdicts, (out, err)
    summary = err.strip().splitlines()[-1]
    assert f"{verdicts.count('unknown')} unknown (search stopped at the timeout of 0 s)" in summary
    code, _, err = cli("constraints", "networks", str(path), "-c", "allen", "--timeout", "5")
    assert code == 2 and "--timeout limits the consistency search: add --consistency" in err
    assert cli("constraints", "networks", str(path), "-c", "allen", "--consistency", "--timeout", "-1")[0] == 2


def test_written_networks_are_read_by_the_command(tmp_path, cli):
    path = tmp_path / "two.csp"
    path.write_text("2 # chain\n0 1 ( DC )\n1 2 ( NTPP )\n.\n2 # loop\n0 1 ( TPP )\n1 2 ( TPP )\n2 0 ( TPP )\n.\n")
    code, out, err = cli("constraints", "networks", str(path), "--calculus", "rcc8")
    assert (code, out) == (0, "1\t# chain\tclosed\n2\t# loop\tnot-closed\n")
    assert "2 rcc8 networks: 1 closed, 1 not closed" in err


def test_malformed_file_is_one_line_naming_file_and_line(tmp_path, cli):
    path = tmp_path / "bad.csp"
    path.write_text("2 # x\n0 1 ( DC )\n1 2 ( FOO )\n.\n")
    code, out, err = cli("constraints", "networks", str(path), "--calculus", "rcc8")
    assert code == 2 and out == ""
    assert err.strip() == (f"activitykg: error: {path}:3: 'FOO' is not a base relation of GQR's rcc8 calculus "
                           "(expected one of DC EC PO EQ TPP NTPP TPPI NTPPI)")


@pytest.mark.parametrize("command", ["consistency", "closure"])
def test_graph_commands_name_a_missing_store_or_graph(cli, command, tmp_path):
    code, _, err = cli("constraints", command, "--graph", "http://example.org/take1", "--store", str(tmp_path / "none"))
    assert code == 2 and err.count("\n") == 1 and "no store at" in err and not (tmp_path / "none").exists()
    GraphStore(tmp_path / "kg").close()
    code, _, err = cli("constraints", command, "--graph", "http://example.org/take1", "--store", str(tmp_path / "kg"))
    assert code == 2 and err.count("\n") == 1
    assert "--graph 'http://example.org/take1': no such graph or recording in the store" in err


@pytest.mark.parametrize("text", ["", "\n\n  \n"])
def test_a_file_without_networks_is_an_error(tmp_path, cli, text):
    """Issue 17: an empty file once gave "0 networks" and exit 0."""
    path = tmp_path / "empty.csp"
    path.write_text(text)
    code, out, err = cli("constraints", "networks", str(path), "--calculus", "rcc8")
    assert code == 2 and out == "" and err.startswith(f"activitykg: error: {path}: holds no network")


def test_calculus_is_required_and_checked(tmp_path, cli):
    path = tmp_path / "x.csp"
    path.write_text("0 # one node\n.\n")
    assert cli("constraints", "networks", str(path))[0] == 2
    assert cli("constraints", "networks", str(path), "--calculus", "rcc9")[0] == 2
    assert cli("constraints", "networks", str(path), "--calculus", "point")[:2] == (0, "1\t# one node\tclosed\n")


def test_the_old_name_reason_still_works_with_a_note(tmp_path, cli):
    path = tmp_path / "one.csp"
    path.write_text("1 #one\n0 1 ( DC )\n.\n")
    code, out, err = cli("reason", "networks", str(path), "--calculus", "rcc8")
    assert code == 0 and "closed" in out and "`activitykg constraints` now" in err
