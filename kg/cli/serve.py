"""``activitykg serve``: the store as a SPARQL 1.1 endpoint with dereferenceable IRIs (:mod:`activitykg.kg.server`).

Read-only and on the loopback interface unless told otherwise. ``--allow-update`` accepts SPARQL
Update and Graph Store writes from clients that send the bearer token in ``$ACTIVITYKG_TOKEN`` (read
from the environment, so that it shows in no process list). ``--cors ORIGIN`` (repeatable, off by
default) lets browser SPARQL clients served from those origins (YASGUI) query; ``--public-url`` is the
URL clients use when a proxy stands in front.
"""

from __future__ import annotations

import ipaddress
import os
from pathlib import Path
from typing import Annotated
from urllib.parse import urlsplit

import typer

from activitykg.errors import ConfigError
from activitykg.kg.cli.common import console, errors
from activitykg.kg.locations import DEFAULT_STORE, TOKEN_ENV
from activitykg.ontology.iris import DEFAULT_BASE, checked_base

#: The shortest bearer token accepted (``secrets.token_urlsafe()`` makes 43 characters).
MIN_TOKEN_LENGTH = 16


def _is_loopback(host: str) -> bool:
    if host == "localhost":
        return True
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return False


def checked_public_url(url: str | None) -> str | None:
    """``--public-url``: an http(s) URL without query or fragment, ending in ``/``."""
    if url is None:
        return None
    try:
        parts = urlsplit(url)
    except ValueError as err:
        raise ConfigError(f"--public-url {url!r}: not a URL ({err})") from None
    if parts.scheme not in ("http", "https") or not parts.hostname or parts.query or parts.fragment:
        raise ConfigError(f"--public-url {url!r}: expected the http(s) URL clients reach this server at, e.g. "
                          "https://kg.example.org/sparql-server/ (no query or fragment)")
    return url if url.endswith("/") else f"{url}/"


def checked_origins(origins: list[str]) -> tuple[str, ...]:
    """``--cors``: each an origin ``scheme://host[:port]`` (no path), or ``*`` for any."""
    for origin in origins:
        if origin == "*":
            continue
        try:
            parts = urlsplit(origin)
            port_ok = parts.port is None or parts.port > 0
        except ValueError:
            parts, port_ok = None, False
        if parts is None or not port_ok or parts.scheme not in ("http", "https") or not parts.hostname \
                or parts.path or parts.query or parts.fragment:
            raise ConfigError(f"--cors {origin!r}: expected an origin such as https://yasgui.triply.cc "
                              "(scheme, host and port; no path), or * for any origin")
    return tuple(origins)


def serve_command(
    store: Annotated[Path, typer.Option("--store", help="The Oxigraph store folder to serve.")] = DEFAULT_STORE,
    host: Annotated[str, typer.Option("--host", help="Interface to listen on (loopback by default).")] = "127.0.0.1",
    port: Annotated[int, typer.Option("--port", min=1, max=65535, help="TCP port.")] = 7878,
    base: Annotated[str, typer.Option("--base", help="Base IRI of the served data: request paths are IRIs "
                                      "under it.")] = DEFAULT_BASE,
    timeout: Annotated[float, typer.Option("--timeout", min=0.1, help="Seconds a query or update may run "
                                           "before it is stopped.")] = 30.0,
    max_result_mb: Annotated[int, typer.Option("--max-result-mb", min=1, help="Largest answer, in MB.")] = 100,
    workers: Annotated[int, typer.Option("--workers", min=1, help="Worker processes answering queries (with 2 or "
                                         "more, one is kept for short queries).")
                       ] = max(2, os.cpu_count() or 1),
    allow_update: Annotated[bool, typer.Option("--allow-update", help=f"Accept SPARQL Update and Graph Store "
                                               f"writes with the bearer token in ${TOKEN_ENV}.")] = False,
    allow_service: Annotated[bool, typer.Option("--allow-service", help="Allow SERVICE federation and LOAD "
                                                "(the server then fetches from the network).")] = False,
    max_request_mb: Annotated[float, typer.Option("--max-request-mb", min=0.001, help="Largest request body, in "
                                                  "MB (a larger one is refused with 413 before it is read; a "
                                                  "recording loaded with build --store URL must fit).")] = 16.0,
    public_url: Annotated[str | None, typer.Option("--public-url", help="The URL clients reach this server at "
                                                   "(behind a proxy); the service description names it.")] = None,
    cors: Annotated[list[str] | None, typer.Option("--cors", help="An origin whose browser pages may call the "
                                                   "endpoint (YASGUI: https://yasgui.triply.cc); repeat for "
                                                   "several, * for any. Off by default.")] = None,
) -> None:
    """Serve the knowledge graph: SPARQL endpoint, Graph Store, Linked Data pages, ontology documentation."""
    from activitykg.kg.server.app import ServerSettings, check_store, listen, serve  # starlette, uvicorn: heavy
    token = os.environ.get(TOKEN_ENV) or None
    if allow_update and (token is None or len(token) < MIN_TOKEN_LENGTH):
        import secrets  # only to suggest a token

        suggestion = secrets.token_urlsafe()
        raise ConfigError(f"--allow-update needs a bearer token of at least {MIN_TOKEN_LENGTH} characters in "
                          f"${TOKEN_ENV} (e.g. export {TOKEN_ENV}={suggestion})")
    settings = ServerSettings(store, checked_base(base), timeout, max_result_mb, workers, allow_update,
                              token if allow_update else None, allow_service, max_request_mb,
                              checked_public_url(public_url), checked_origins(cors or []))
    check_store(settings)
    listener = listen(host, port)
    if not _is_loopback(host):
        errors.print(f"activitykg serve: listening on {host}: reachable from other machines", markup=False)
    mode = "updates with the bearer token" if allow_update else "read-only"
    kept = ", 1 kept for short queries" if workers > 1 else ""
    console.print(f"serving {store} at http://{host}:{port}/ (SPARQL endpoint /query; {mode}; {workers} workers"
                  f"{kept}; timeout {timeout:g} s, requests up to {max_request_mb:g} MB, results up to "
                  f"{max_result_mb} MB)", markup=False, highlight=False, soft_wrap=True)
    serve(settings, listener)


def register(app: typer.Typer) -> None:
    """Add ``activitykg serve`` to the CLI."""
    app.command("serve")(serve_command)
