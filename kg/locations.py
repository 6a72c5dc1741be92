"""Where a knowledge graph lives: an Oxigraph folder, a SPARQL 1.1 endpoint URL, or memory.

:func:`open_store` is the one way the CLI, the façade and notebooks open a store by its location.
"""

from __future__ import annotations

import os
import re
from pathlib import Path
from urllib.parse import urlsplit

from activitykg.kg.store import GraphStore, Store, StoreError

#: Where the CLI keeps its knowledge graph unless told otherwise.
DEFAULT_STORE = Path("activitykg-store")

#: What a location with a URL scheme starts with (``ftp://``, ``htp://``, ``file:///``): not a folder.
_SCHEME = re.compile(r"[A-Za-z][A-Za-z0-9+.-]*://")

#: The environment variable holding the bearer token of a SPARQL endpoint's updates: the one
#: ``activitykg serve --allow-update`` accepts, and the one ``--store URL`` sends.
TOKEN_ENV = "ACTIVITYKG_TOKEN"


def is_endpoint(location: str) -> bool:
    """True if a ``--store`` value is an http(s) URL rather than a folder."""
    return urlsplit(location).scheme in ("http", "https")


def open_store(location: str | Path | None, *, read_only: bool = False, existing: bool = False) -> Store:
    """The store at ``location``: ``None`` for a new one in memory, a folder, or a SPARQL endpoint URL
    (:meth:`activitykg.kg.remote.RemoteStore.from_url`, with the token of ``$ACTIVITYKG_TOKEN``).

    Reading (or, with ``existing``, writing to) a folder that does not exist is an error naming the path;
    so is a URL of another scheme (``ftp://``, a mistyped ``htp://``), which would otherwise be taken for
    a folder named ``ftp:``, and a malformed http(s) URL.
    """
    if location is None:
        return GraphStore(None)
    text = str(location)
    if _SCHEME.match(text):
        try:
            scheme = urlsplit(text).scheme
        except ValueError as err:  # e.g. http://[::1 (an unclosed IPv6 address)
            raise StoreError(f"--store {text!r}: not a valid URL ({err}); give an Oxigraph folder or an http(s) "
                             "SPARQL endpoint URL such as http://127.0.0.1:7878/") from None
        if scheme not in ("http", "https"):
            raise StoreError(f"--store {text!r}: {scheme}:// is not a store; give an Oxigraph folder or an http(s) "
                             "SPARQL endpoint URL such as http://127.0.0.1:7878/")
    if is_endpoint(text):
        from activitykg.kg.remote import RemoteStore  # httpx: only for stores behind a URL

        return RemoteStore.from_url(text, token=os.environ.get(TOKEN_ENV) or None)
    path = Path(location)
    if (read_only or existing) and not path.exists():
        raise StoreError(f"no store at {path} (build one with `activitykg build RECORDING --store {path}`)")
    return GraphStore(path, read_only=read_only)
