"""``python -m benchmarks [NAME ...] [--json FILE]``: run the benchmarks and print their figures."""

from __future__ import annotations

import argparse
import importlib
import json
import sys
from dataclasses import asdict
from pathlib import Path

from rich.console import Console
from rich.table import Table

from benchmarks.harness import Report

HERE = Path(__file__).parent


def main() -> int:
    names = sorted(p.stem.removeprefix("bench_") for p in HERE.glob("bench_*.py"))
    parser = argparse.ArgumentParser(prog="python -m benchmarks", description=__doc__)
    parser.add_argument("only", nargs="*", metavar="NAME", help=f"benchmarks to run: {', '.join(names)} (default: all)")
    parser.add_argument("--json", type=Path, help="also write the figures as JSON")
    args = parser.parse_args()
    unknown = sorted(set(args.only) - set(names))
    if unknown:
        parser.error(f"unknown benchmark(s) {', '.join(unknown)} (known: {', '.join(names)})")
    console = Console(width=max(Console().width, 120))  # rows of figures read badly folded
    report = Report()
    for name in args.only or names:
        console.print(f"[bold]{name}[/bold] …")
        importlib.import_module(f"benchmarks.bench_{name}").run(report)
    table = Table(show_edge=False, header_style="bold")
    for column in ("benchmark", "measure", "value", "unit", "target", ""):
        table.add_column(column, justify="right" if column == "value" else "left")
    for row in report.rows:
        mark = "" if row.ok is None else ("[green]met[/green]" if row.ok else "[red]MISSED[/red]")
        table.add_row(row.benchmark, row.measure, f"{row.value:.4g}", row.unit, row.target, mark)
    console.print(table)
    if args.json:
        args.json.write_text(json.dumps([asdict(r) for r in report.rows], indent=1))
    return 1 if report.missed else 0


if __name__ == "__main__":
    sys.exit(main())
