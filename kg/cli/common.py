"""What the CLI's commands share: consoles, common options, loading a recording."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Annotated, Optional

import typer
from rich.console import Console

from grounding.readers import FORMATS, read
from grounding.recording import Recording
from kg.remote import RemoteStore, is_endpoint
from kg.store import GraphStore, Store, StoreError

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


#: Where the CLI keeps its knowledge graph unless told otherwise.
DEFAULT_STORE = Path("activitykg-store")

#: The environment variable holding the bearer token of a SPARQL endpoint's updates: the one
#: ``activitykg serve --allow-update`` accepts, and the one ``--store URL`` sends.
TOKEN_ENV = "ACTIVITYKG_TOKEN"

StoreOption = Annotated[
    str,
    typer.Option("--store", help="The knowledge-graph store: an Oxigraph folder (ground and demo create one), or a "
                 f"SPARQL 1.1 endpoint URL such as http://127.0.0.1:7878/ (bearer token from ${TOKEN_ENV})."),
]


def open_store(location: str | Path, *, read_only: bool = False, existing: bool = False) -> Store:
    """The store at ``location``: a folder, or a SPARQL endpoint URL (:meth:`kg.remote.RemoteStore.from_url`).

    Reading (or, with ``existing``, writing to) a folder that does not exist is an error naming the path.
    """
    if is_endpoint(str(location)):
        return RemoteStore.from_url(str(location), token=os.environ.get(TOKEN_ENV) or None)
    path = Path(location)
    if (read_only or existing) and not path.exists():
        raise StoreError(f"no store at {path} (build one with `activitykg ground RECORDING --store {path}`)")
    return GraphStore(path, read_only=read_only)


def load_recording(path: Path, format: str | None, rate: float | None) -> Recording:
    """Read a recording with the options the user gave (only those the format takes)."""
    options = {} if rate is None else {"rate": rate}
    return read(path, format, **options)
