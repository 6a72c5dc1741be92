"""`activitykg build --scheduler` (kg.distributed) on real Dask clusters and a real `oxigraph serve`: the same store
as local worker processes, whether the parent loads or the workers publish; a worker killed mid-task loses and
doubles nothing; a worker that cannot see the recordings is named before anything runs."""

from __future__ import annotations

import logging
import os
import signal
import subprocess
import time
from collections.abc import Iterator

import dask
import pyoxigraph as ox
import pytest
from distributed import Client, LocalCluster

from activitykg.grounding.readers import native
from activitykg.grounding.scenes import pass_the_cup
from activitykg.kg import distributed as kg_distributed
from activitykg.kg.distributed import EVENTS
from activitykg.kg.locations import open_store
from activitykg.kg.pipeline import Endpoint
from activitykg.kg.remote import RemoteStore
from activitykg.kg.store import Store
from activitykg.ontology.namespaces import ONTOLOGY
from tests.support import free_port, require_program

FAST = ("--classifier", "none")
Contents = dict[str, tuple[int, frozenset[ox.Triple]]]


def contents(store: Store) -> Contents:
    """Every named graph of a store: how many triples, and those without blank nodes (whose labels are each
    store's own: the ontology's OWL lists have them, the recordings' graphs do not)."""
    graphs = {}
    for graph in store.graphs():
        triples = [q.triple for q in ox.parse(store.dump(graph), format=ox.RdfFormat.N_TRIPLES)]
        ground = frozenset(t for t in triples if not isinstance(t.subject, ox.BlankNode)
                           and not isinstance(t.object, ox.BlankNode))
        graphs[graph] = (len(triples), ground)
    return graphs


def activitykg(*args: str, timeout: float = 600) -> subprocess.CompletedProcess[str]:
    """The console script in its own process."""
    return subprocess.run([require_program("activitykg"), *args], capture_output=True, text=True, timeout=timeout,
                          check=False)


@pytest.fixture
def remote(oxigraph_url: str) -> Iterator[RemoteStore]:
    """The test's endpoint, all its graphs dropped; its connections closed after the test."""
    with RemoteStore.from_url(oxigraph_url) as store:
        store.drop_graphs(store.graphs())
        yield store


def recording_rows(stdout: str) -> list[str]:
    """The recordings named in the summary table, one entry per row (a long name folds over lines of its own)."""
    names: list[str] = []
    for line in stdout.splitlines():
        if "│" not in line:
            continue
        first, *rest = line.split("│")
        if any(cell.strip() for cell in rest):
            names.append(first.strip())
        elif names:
            names[-1] += first.strip()
    return names


TAKES = sorted(f"subject_2-task_1_k_cooking-take_{i}" for i in range(10))


@pytest.fixture(scope="module")
def cluster():
    """A Dask LocalCluster of two worker processes with one thread each (what `--scheduler local:2` starts)."""
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0",
                      silence_logs=logging.ERROR) as local:
        yield local


@pytest.fixture(scope="module")
def reference(kit_takes_dir, tmp_path_factory) -> Contents:
    """The ten ZED takes built by two local worker processes (`--workers 2`) into a folder store."""
    folder = tmp_path_factory.mktemp("reference") / "kg"
    done = activitykg("build", str(kit_takes_dir), "--store", str(folder), "--workers", "2", *FAST)
    assert done.returncode == 0, done.stderr
    with open_store(folder, read_only=True) as store:
        built = contents(store)
    assert len([g for g in built if "/recording/" in g]) == 10 and str(ONTOLOGY) in built
    return built


@pytest.mark.parametrize("publish_from", ["parent", "workers"])
def test_a_cluster_builds_the_store_local_workers_build(cli, cluster, oxigraph_url, remote, kit_takes_dir, reference,
                                                        publish_from):
    code, stdout, stderr = cli("build", str(kit_takes_dir), "--scheduler", cluster.scheduler_address,
                               "--store", oxigraph_url, "--publish-from", publish_from, *FAST)
    assert code in (0, None), stderr
    assert f"Dask scheduler {cluster.scheduler_address}: 2 worker(s)" in stdout
    assert "dashboard http://" in stdout
    assert sorted(recording_rows(stdout)) == TAKES
    assert f"load: by {'the worker' if publish_from == 'workers' else 'this process'}" in stdout
    assert "retried" not in stdout
    assert contents(remote) == reference


def test_a_worker_killed_mid_task_loses_and_doubles_nothing(cluster, oxigraph_url, remote, kit_takes_dir, reference):
    """The build runs in its own process, the workers publishing, while the test kills (SIGKILL) the worker the
    first task started on, as soon as it started; the nanny starts a new worker, the scheduler runs the task again,
    and the store holds every take once, as `--workers 2` built it."""
    watcher = Client(cluster.scheduler_address)
    try:
        seen = len(watcher.get_events(EVENTS))
        pids = watcher.run(os.getpid)
        build = subprocess.Popen([require_program("activitykg"), "build", str(kit_takes_dir), "--scheduler",
                                  cluster.scheduler_address, "--store", oxigraph_url, "--publish-from", "workers",
                                  *FAST], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        deadline = time.monotonic() + 300
        while len(watcher.get_events(EVENTS)) == seen and time.monotonic() < deadline and build.poll() is None:
            time.sleep(0.05)
        _, first = watcher.get_events(EVENTS)[seen]
        os.kill(pids[first["worker"]], signal.SIGKILL)
        stdout, stderr = build.communicate(timeout=600)
    finally:
        watcher.close()
    assert build.returncode == 0, stderr
    assert f"retried {first['path']}: its task started on {first['worker']}, " in stdout
    assert sorted(recording_rows(stdout)) == TAKES  # each loaded once
    assert contents(remote) == reference


def test_local_cluster_reports_failures_per_recording(cli, tmp_path):
    """`--scheduler local:2` starts its own cluster; a broken recording is one error line and exit 2, the others load."""
    folder = tmp_path / "recordings"
    for seed in (1, 2):
        native.write(pass_the_cup(seed, route="around"), folder / f"scene{seed}.json")
    (folder / "broken.json").write_text('{"format": "activitykg-recording", "version": 1}')
    store = tmp_path / "kg"
    code, stdout, stderr = cli("build", str(folder), "--scheduler", "local:2", "--store", str(store), *FAST)
    assert code == 2 and "broken.json" in stderr and len(stderr.strip().splitlines()) == 1
    assert "Dask scheduler tcp://127.0.0.1:" in stdout and "2 worker(s)" in stdout
    with open_store(store, read_only=True) as built:
        graphs = built.graphs()
    assert {g.rsplit("/", 1)[-1] for g in graphs if "/recording/" in g} == {
        "pass-the-cup-around-full-seed1", "pass-the-cup-around-full-seed2"}


def test_a_worker_that_cannot_see_the_recordings_is_named(cli, tmp_path):
    """A worker in a mount namespace of its own, where the data folder is an empty tmpfs: as on another host
    without the shared file system. The build stops before any task runs, naming the worker and a path."""
    unshare, dask = require_program("unshare"), require_program("dask")
    folder = tmp_path / "recordings"
    native.write(pass_the_cup(1), folder / "scene.json")
    with LocalCluster(n_workers=0, dashboard_address=":0", silence_logs=logging.ERROR) as scheduler_only:
        address = scheduler_only.scheduler_address
        worker = subprocess.Popen(
            [unshare, "--mount", "--propagation", "private", "sh", "-c",
             f'mount -t tmpfs none "{folder}" && exec "{dask}" worker {address} --nthreads 1 --no-nanny'],
            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        try:
            with Client(scheduler_only) as client:
                client.wait_for_workers(1, timeout=60)
                (blind,) = client.nthreads()
            store = tmp_path / "kg"
            code, _, stderr = cli("build", str(folder), "--scheduler", address, "--store", str(store), *FAST)
        finally:
            worker.terminate()
            worker.wait(timeout=30)
    assert code == 2 and len(stderr.strip().splitlines()) == 1
    assert f"worker {blind} cannot see 1 of the 1 recordings, e.g. {folder / 'scene.json'}" in stderr
    assert "same path" in stderr


def test_bad_scheduler_and_publishing_options_are_one_line_each(cli, tmp_path, monkeypatch):
    path = native.write(pass_the_cup(1), tmp_path / "scene.json")
    monkeypatch.setattr(kg_distributed, "CONNECT_SECONDS", 1)
    nobody = f"tcp://127.0.0.1:{free_port()}"
    cases = {
        ("--scheduler", "yarn"): "--scheduler 'yarn': expected local:N",
        ("--scheduler", "local:0"): "in local:N, N is the number of worker processes",
        ("--scheduler", nobody): f"--scheduler {nobody}: no Dask scheduler answers",
        ("--scheduler", str(tmp_path / "scheduler.json")): "no scheduler file there",
        ("--scheduler", "local:1", "--workers", "2"): "--workers and --scheduler: give one",
        ("--publish-from", "workers"): "--store must be an http(s) URL",
        ("--publish-from", "somebody"): "--publish-from: 'somebody' is not one of parent, workers",
    }
    for options, message in cases.items():
        code, _, stderr = cli("build", str(path), "--store", str(tmp_path / "kg"), *options, *FAST)
        assert code == 2 and message in stderr and len(stderr.strip().splitlines()) == 1, (options, stderr)


def test_publishing_from_local_workers(cli, oxigraph_url, remote, tmp_path):
    """`--publish-from workers` without a cluster: each local worker process writes its recording itself."""
    folder = tmp_path / "recordings"
    for seed in (1, 2):
        native.write(pass_the_cup(seed), folder / f"scene{seed}.json")
    code, stdout, stderr = cli("build", str(folder), "--store", oxigraph_url, "--workers", "2",
                               "--publish-from", "workers", *FAST)
    assert code in (0, None), stderr
    assert "load: by the worker" in stdout
    published = contents(remote)
    code, _, stderr = cli("build", str(folder), "--store", str(tmp_path / "kg"), "--workers", "2", *FAST)
    assert code in (0, None), stderr
    with open_store(tmp_path / "kg", read_only=True) as local:
        assert published == contents(local)


def test_a_recording_whose_workers_all_die_fails_alone(tmp_path):
    """With `distributed.scheduler.allowed-failures` at 0, the first worker lost under a task makes Dask give the
    recording up: one error line naming it, the other recording loaded, exit status 2."""
    folder = tmp_path / "recordings"
    for seed in (1, 2):
        native.write(pass_the_cup(seed), folder / f"scene{seed}.json")
    store = tmp_path / "kg"
    with dask.config.set({"distributed.scheduler.allowed-failures": 0}), \
            LocalCluster(n_workers=2, threads_per_worker=1, dashboard_address=":0", silence_logs=logging.ERROR) as local, \
            Client(local) as watcher:
        pids = watcher.run(os.getpid)
        build = subprocess.Popen([require_program("activitykg"), "build", str(folder), "--scheduler",
                                  local.scheduler_address, "--store", str(store), *FAST],
                                 stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        deadline = time.monotonic() + 300
        while not watcher.get_events(EVENTS) and time.monotonic() < deadline and build.poll() is None:
            time.sleep(0.05)
        _, first = watcher.get_events(EVENTS)[0]
        os.kill(pids[first["worker"]], signal.SIGKILL)
        _, stderr = build.communicate(timeout=600)
    assert build.returncode == 2 and len(stderr.strip().splitlines()) == 1, stderr
    assert f"{first['path']}: every worker that built it died ({first['worker']})" in stderr
    with open_store(store, read_only=True) as built:
        recordings = {g.rsplit("/", 1)[-1] for g in built.graphs() if "/recording/" in g}
    survivor = "seed2" if first["path"].endswith("scene1.json") else "seed1"
    assert recordings == {f"pass-the-cup-over-full-{survivor}"}


def test_what_a_worker_checks_before_building(tmp_path):
    """The check each worker runs: activitykg's version, the recordings' paths, the endpoint it would publish to."""
    from importlib.metadata import version

    seen, missing = native.write(pass_the_cup(1), tmp_path / "scene.json"), tmp_path / "elsewhere.json"
    here = version("activitykg")
    assert kg_distributed.worker_problems([str(seen)], None, here) == []
    down = Endpoint(f"http://127.0.0.1:{free_port()}/")
    problems = kg_distributed.worker_problems([str(seen), str(missing)], down, "0.0.0-other")
    assert len(problems) == 3
    assert problems[0].startswith(f"runs activitykg {here}, the parent 0.0.0-other")
    assert problems[1].startswith(f"cannot see 1 of the 2 recordings, e.g. {missing}")
    assert problems[2].startswith("cannot publish: ") and "cannot reach the SPARQL endpoint" in problems[2]
