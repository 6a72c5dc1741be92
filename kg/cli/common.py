"""What the CLI's commands share: consoles, common options, loading a recording."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Optional

import typer
from rich.console import Console

from grounding.readers import FORMATS, read
from grounding.recording import Recording

console = Console()
errors = Console(stderr=True)

FormatOption = Annotated[
    Optional[str],
    typer.Option("--format", "-f", help=f"Recording format ({', '.join(FORMATS)}); detected when omitted."),
]
RateOption = Annotated[
    Optional[float],
    typer.Option("--rate", help="Frame rate in Hz for formats without timestamps (kit: 30, OptiTrack takes: 60)."),
]


def load_recording(path: Path, format: str | None, rate: float | None) -> Recording:
    """Read a recording with the options the user gave (only those the format takes)."""
    options = {} if rate is None else {"rate": rate}
    return read(path, format, **options)


class NotBuiltYet(typer.Exit):
    """Raised by commands whose implementation has not landed: says so on stderr, exit status 2."""

    def __init__(self, command: str, what: str) -> None:
        errors.print(f"activitykg {command}: not built yet ({what}).")
        super().__init__(code=2)
