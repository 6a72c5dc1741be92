"""What the CLI's commands share: consoles, common options, loading a recording, the grounding options."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Annotated

import typer
from rich.console import Console
from rich.table import Table

from activitykg.errors import ConfigError
from activitykg.grounding import config as grounding_config
from activitykg.grounding.config import GroundingConfig
from activitykg.grounding.readers import FORMATS, read
from activitykg.grounding.recording import Recording
from activitykg.kg.classification import CLASSIFIERS
from activitykg.kg.locations import TOKEN_ENV

console = Console()
errors = Console(stderr=True)

FormatOption = Annotated[
    str | None,
    typer.Option("--format", "-f", help=f"Recording format ({', '.join(FORMATS)}); detected when omitted."),
]
RateOption = Annotated[
    float | None,
    typer.Option("--rate", help="Frame rate in Hz for formats without timestamps (kit: 30, OptiTrack takes: 60)."),
]
BodiesOption = Annotated[
    str | None,
    typer.Option("--bodies", help="ROS bags: TOML file of the bodies' classes, kinds, parents and extents, or the "
                 "name of a shipped one (kit-optitrack); without it every body is a point named by its pose."),
]
UnitsOption = Annotated[
    str | None,
    typer.Option("--units", help="Units of the coordinates of formats that do not say (kit: m or mm); inferred from "
                 "the box sizes when omitted."),
]
StoreOption = Annotated[
    str,
    typer.Option("--store", help="The knowledge-graph store: an Oxigraph folder (build and demo create one), or a "
                 f"SPARQL 1.1 endpoint URL such as http://127.0.0.1:7878/ (bearer token from ${TOKEN_ENV})."),
]
ClassifierOption = Annotated[
    str,
    typer.Option("--classifier", "--reasoner", help=f"OWL classifier for the inferred graph: {', '.join(CLASSIFIERS)} "
                 "(--reasoner is the old spelling)."),
]
ConfigOption = Annotated[
    Path | None,
    typer.Option("--config", help="TOML grounding configuration (families, pairs, thresholds); see --show-config."),
]
FamiliesOption = Annotated[
    str | None, typer.Option("--families", help="Comma-separated relation families, e.g. rcc8,qdc,motion."),
]
PairsOption = Annotated[
    str | None,
    typer.Option("--pairs", help="Comma-separated pairs of kinds to relate, e.g. hand-object,object-object."),
]
ShowConfigOption = Annotated[
    bool, typer.Option("--show-config", help="Print the effective configuration as TOML (every default) and exit."),
]


def reader_options(rate: float | None, bodies: str | None = None, units: str | None = None) -> dict[str, object]:
    """The reader options the user gave: ``--rate``, ``--bodies`` and ``--units`` when set."""
    return {key: value for key, value in (("rate", rate), ("bodies", bodies), ("units", units)) if value is not None}


def show_table(table: Table) -> None:
    """Print a table on stdout: folded to a terminal's width, but into a file or a pipe as wide as it is,
    so that IRIs and recording names stay whole on one line (rich would fold them at 80 columns)."""
    if console.is_terminal:
        console.print(table, markup=False, highlight=False)
        return
    # A console wider than any table: rich lays the table out at its natural width (one pass, not a measure first).
    Console(file=sys.stdout, width=1_000_000).print(table, markup=False, highlight=False)


def load_recording(path: Path, format: str | None, rate: float | None, bodies: str | None = None,
                   units: str | None = None) -> Recording:
    """Read a recording with the options the user gave (only those the format takes)."""
    return read(path, format, **reader_options(rate, bodies, units))


def parse_pairs(text: str) -> tuple[tuple[str, str], ...]:
    """``"hand-object,object-object"`` → ``(("hand", "object"), ("object", "object"))``."""
    pairs = []
    for item in (t.strip() for t in text.split(",") if t.strip()):
        parts = item.split("-")
        if len(parts) != 2 or not all(parts):
            raise ConfigError(f"--pairs: {item!r} is not A-B (e.g. hand-object, or *-*); for ids or labels "
                              "containing '-', set pairs in a --config TOML file")
        pairs.append((parts[0], parts[1]))
    return tuple(pairs)


def effective_config(config_file: Path | None, families: str | None, pairs: str | None,
                     default: GroundingConfig) -> GroundingConfig:
    """The configuration from ``--config`` (or ``default``), with ``--families`` and ``--pairs`` applied."""
    config = grounding_config.load(config_file, default) if config_file else default
    changes: dict[str, object] = {}
    if families:
        changes["families"] = tuple(f.strip() for f in families.split(",") if f.strip())
    if pairs:
        changes["pairs"] = parse_pairs(pairs)
    if not changes:
        return config
    try:
        return grounding_config.replace(config, **changes)
    except ConfigError as err:
        raise ConfigError(str(err).replace("config: ", "--", 1)) from None


