"""`activitykg serve` under runaway queries: how far past ``--timeout`` a 503 comes, for queries and
updates, and how long a short query waits while every worker runs a runaway (issue 17, item 3).

A real server process on 127.0.0.1 with two workers (one kept for short queries) and a 5 s timeout,
over the example recordings; a 300 MB request body refused before it is read (only its headers are
sent: a server that waited for the body would never answer), with the server's memory before and after.
"""

from __future__ import annotations

import os
import socket
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

import httpx

from activitykg.kg.pipeline import install_ontology
from activitykg.kg.server.executor import RESERVED_SECONDS
from activitykg.kg.store import GraphStore
from benchmarks.harness import Report
from tests.support import example_graphs, free_port

TOKEN = "a-benchmark-token-long-enough"
TIMEOUT = 5.0
#: Seconds for a stopped worker's replacement to start (spawn, imports, the store opened) on a loaded machine.
RESPAWN = 3.0
EXPENSIVE = "SELECT (COUNT(*) AS ?n) WHERE { ?a ?b ?c . ?d ?e ?f . ?g ?h ?i }"
RUNAWAY_UPDATE = ("INSERT { GRAPH <urn:runaway> { ?a <urn:n> ?n } } WHERE { SELECT ?a (COUNT(*) AS ?n) "
                  "WHERE { ?a ?b ?c . ?d ?e ?f . ?g ?h ?i } GROUP BY ?a }")
SHORT = "ASK { ?s ?p ?o }"


def _rss_mb(pid: int) -> float:
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024
    return float("nan")


def _timed(send) -> tuple[int, float]:
    started = time.monotonic()
    status = send().status_code
    return status, time.monotonic() - started


def run(report: Report) -> None:
    with tempfile.TemporaryDirectory(prefix="bench-serve-") as folder:
        path = Path(folder) / "store"
        store = GraphStore(path)
        store.replace_graphs(example_graphs())
        install_ontology(store)
        store.close()
        port = free_port()
        url = f"http://127.0.0.1:{port}"
        server = subprocess.Popen([sys.executable, "-m", "activitykg", "serve", "--store", str(path), "--port",
                                   str(port), "--allow-update", "--timeout", str(TIMEOUT), "--workers", "2"],
                                  env={**os.environ, "ACTIVITYKG_TOKEN": TOKEN}, stdout=subprocess.DEVNULL,
                                  stderr=subprocess.DEVNULL)
        try:
            _wait(url)
            _measure(report, url, server.pid)
        finally:
            server.terminate()
            server.wait(timeout=30)


def _wait(url: str) -> None:
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline:
        try:
            httpx.get(f"{url}/query", params={"query": SHORT}, timeout=5)
            return
        except httpx.HTTPError:
            time.sleep(0.2)
    raise RuntimeError(f"the server at {url} did not come up")


def _measure(report: Report, url: str, pid: int) -> None:
    over = []
    for _ in range(3):
        status, seconds = _timed(lambda: httpx.post(f"{url}/query", data={"query": EXPENSIVE}, timeout=60))
        assert status == 503
        over.append(seconds - TIMEOUT)
        time.sleep(RESPAWN)
    report.add("serve", f"runaway query: 503 past --timeout {TIMEOUT:g} s (median of 3)", statistics.median(over),
               "s", at_most=0.5)
    report.add("serve", "runaway query: 503 past --timeout (worst of 3)", max(over), "s")
    over = []
    for _ in range(3):
        status, seconds = _timed(lambda: httpx.post(f"{url}/update", data={"update": RUNAWAY_UPDATE}, timeout=60,
                                                    headers={"Authorization": f"Bearer {TOKEN}"}))
        assert status == 503
        over.append(seconds - TIMEOUT)
        time.sleep(RESPAWN)
    report.add("serve", "runaway update: 503 past --timeout (median of 3)", statistics.median(over), "s",
               at_most=0.5)

    runaways = [threading.Thread(target=lambda: httpx.post(f"{url}/query", data={"query": EXPENSIVE}, timeout=60))
                for _ in range(2)]
    for thread in runaways:
        thread.start()
        time.sleep(0.1)
    waits = []
    while any(thread.is_alive() for thread in runaways):
        status, seconds = _timed(lambda: httpx.get(f"{url}/query", params={"query": SHORT}, timeout=60))
        if status == 200:
            waits.append(seconds)
    for thread in runaways:
        thread.join()
    report.add("serve", "short query beside 2 runaways on 2 workers: slowest answer", max(waits or [float("inf")]),
               "s", at_most=RESERVED_SECONDS + RESPAWN)
    report.add("serve", "short queries answered while the runaways ran", len(waits), "")

    time.sleep(RESPAWN)
    before = _rss_mb(pid)
    with socket.create_connection(("127.0.0.1", int(url.rsplit(":", 1)[1]))) as connection:
        started = time.monotonic()
        connection.sendall(b"POST /query HTTP/1.1\r\nHost: x\r\nContent-Type: application/sparql-query\r\n"
                           b"Content-Length: 314572800\r\n\r\n")
        answer = connection.recv(4096)
        refused = time.monotonic() - started
    assert answer.startswith(b"HTTP/1.1 413")
    report.add("serve", "300 MB body: 413 after", refused, "s", at_most=0.5)
    report.add("serve", "300 MB body: server memory growth", _rss_mb(pid) - before, "MB", at_most=5)
