"""Building recordings on a Dask cluster: ``activitykg build FOLDER --scheduler tcp://HOST:PORT`` (or ``local:N``).

:class:`DaskCluster` submits one task per recording, which runs :func:`activitykg.kg.pipeline.build_file`
on a worker (read, ground, populate, rules, classify) and returns the recording's summary with its
N-Triples compressed; the parent loads each into the store as it arrives, exactly as with local worker
processes. With ``--publish-from workers`` the task writes the graphs into the SPARQL endpoint itself
(:func:`activitykg.kg.pipeline.publish`: one atomic update) and returns the summary alone.

What a user has to know:

- Recordings are read **by the workers**, at the absolute paths the parent found: every worker needs the
  data folder at the same path (a shared file system). :meth:`DaskCluster.check` asks every worker
  before anything is submitted, and names the worker and the path it cannot see.
- A worker that dies mid-task (killed, out of memory, its host gone) loses nothing: the scheduler runs
  the task again on another worker, up to ``distributed.scheduler.allowed-failures`` times (3 by
  default), after which the recording is reported as failed. Each task announces its start on the event
  topic :data:`EVENTS`, so the parent knows which recordings ran more than once
  (:attr:`DaskCluster.retried`). Loading replaces a recording's graphs, so a recording built twice is
  still in the store once.
- Dask is an optional dependency (``pip install 'activitykg[dask]'``), imported only by this module's
  functions: ``--workers`` needs none of it.
"""

from __future__ import annotations

import importlib.util
import logging
import multiprocessing
import multiprocessing.context
import multiprocessing.forkserver
import os
import warnings
import zlib
from collections import defaultdict
from collections.abc import Iterator
from contextlib import suppress
from dataclasses import dataclass, replace
from importlib.metadata import version
from pathlib import Path
from types import ModuleType
from typing import TYPE_CHECKING, Any
from urllib.parse import urlsplit
from uuid import uuid4

from activitykg.errors import ActivityKGError, ConfigError
from activitykg.kg.pipeline import Built, Endpoint, Settings, build_file
from activitykg.kg.store import GraphData, StoreError

if TYPE_CHECKING:
    from distributed import Client, Future, LocalCluster

#: The event topic on which every task announces its start: ``{"run", "path", "worker"}``.
EVENTS = "activitykg-build"
#: Address schemes of Dask's comms (``tcp://HOST:8786`` is the usual one).
SCHEMES = ("tcp", "tls", "ws", "wss", "ucx")
#: Seconds to wait for a scheduler to answer, and for it to have at least one worker.
CONNECT_SECONDS = 30
WORKERS_SECONDS = 120
#: zlib level of the N-Triples a task returns: level 1 makes them about 10× smaller at some 100 MB/s.
COMPRESSION = 1
#: The dashboard's usual port; if it is taken Dask picks another, and the link printed says which.
DASHBOARD = ":8787"
#: Seconds the client and a local cluster get to close, once every result is in (they take a fraction of one).
CLOSE_SECONDS = 10
#: The configuration of a ``local:N`` cluster. Its workers are forked from one server process that has imported
#: :data:`PRELOAD` (Dask's default, ``spawn``, starts a fresh interpreter per worker, which imports everything
#: anew, this command's own modules included: seconds per worker); and they run without Dask's statistical
#: profiler, which samples each task's stack 100 times a second: 15 % of a build's CPU.
LOCAL_CONFIG = {"distributed.worker.multiprocessing-method": "forkserver", "distributed.worker.profile.enabled": False}
#: What the fork server of a ``local:N`` cluster imports before it forks the workers: what a task needs.
PRELOAD = ("__main__", "distributed", "activitykg.kg.distributed", "activitykg.kg.pipeline", "activitykg.kg.rl")
SCHEDULER_FORMS = ("local:N (a Dask cluster of N worker processes on this machine), a scheduler address such as "
                   "tcp://HOST:8786, or the JSON file `dask scheduler --scheduler-file` writes")


class ClusterError(ActivityKGError):
    """The Dask cluster cannot be used, or lost a recording's task; the message says which and what to do."""


@dataclass(frozen=True)
class Delivered:
    """A recording built on a worker, as its task returns it: its summary, its graphs' N-Triples compressed
    (none once the worker published them), and the worker's address."""

    built: Built
    graphs: tuple[tuple[str, bytes], ...]
    worker: str

    @classmethod
    def pack(cls, built: Built, worker: str, *, fluent_table: bool) -> Delivered:
        """``built`` ready to travel; its fluent table only if asked for (it is large and seldom used)."""
        graphs = tuple((g.graph, zlib.compress(g.ntriples, COMPRESSION)) for g in built.graphs)
        summary = replace(built, graphs=[], fluent_table=built.fluent_table if fluent_table else None)
        return cls(summary, graphs, worker)

    def unpack(self) -> Built:
        """The recording as :func:`activitykg.kg.pipeline.build` made it (less the fluent table, unless kept)."""
        return replace(self.built, graphs=[GraphData(g, zlib.decompress(data)) for g, data in self.graphs])


def build_task(path: str, format: str | None, options: dict[str, object], settings: Settings,
               publish_to: Endpoint | None, run: str, fluent_table: bool) -> Delivered | ActivityKGError:
    """One recording on a Dask worker: announce the start, build (and publish), pack the result.

    Errors in the recording are returned, not raised: they are the same on every worker, so Dask must
    not try again; anything else raised is a bug and reaches the parent with its traceback.
    """
    from distributed import get_worker

    worker = get_worker()
    worker.log_event(EVENTS, {"run": run, "path": path, "worker": worker.address})
    try:
        built = build_file(Path(path), format, options, settings, publish_to)
    except ActivityKGError as err:
        return err
    return Delivered.pack(built, worker.address, fluent_table=fluent_table)


def worker_problems(paths: list[str], publish_to: Endpoint | None, expected_version: str) -> list[str]:
    """What keeps this worker from building ``paths`` (run on every worker by :meth:`DaskCluster.check`)."""
    problems = []
    here = version("activitykg")
    if here != expected_version:
        problems.append(f"runs activitykg {here}, the parent {expected_version}: install the same version on every "
                        "worker")
    missing = [p for p in paths if not os.path.exists(p)]
    if missing:
        problems.append(f"cannot see {len(missing)} of the {len(paths)} recordings, e.g. {missing[0]}: recordings "
                        "are read where the workers run, so every worker needs the data folder at the same path")
    if publish_to is not None:
        from activitykg.kg.remote import RemoteStore
        from activitykg.ontology.namespaces import ONTOLOGY

        try:
            with RemoteStore.from_url(publish_to.url, token=publish_to.token) as store:
                store.has_graph(str(ONTOLOGY))
        except StoreError as err:
            problems.append(f"cannot publish: {err}")
    return problems


def _distributed(scheduler: str) -> ModuleType:
    """The ``distributed`` package, or the one line that says how to install it."""
    try:
        import distributed
    except ImportError:
        raise ConfigError(f"--scheduler {scheduler}: building on a Dask cluster needs Dask; install it with "
                          "pip install 'activitykg[dask]'") from None
    return distributed


def checked_scheduler(scheduler: str) -> None:
    """A :class:`ConfigError` if ``scheduler`` is malformed or Dask is not installed: what can be said before
    anything starts, without importing Dask."""
    if local_workers(scheduler) is None:
        checked_address(scheduler)
    if importlib.util.find_spec("distributed") is None:
        _distributed(scheduler)


def _start_forkserver() -> None:
    """Start the fork server that ``local:N``'s workers come from, importing :data:`PRELOAD`, while this
    process starts the scheduler (it would start with the first worker, which would then wait for it).

    Through Python's ``multiprocessing`` API: Dask's own preload list, set on first use, would import Dask's
    optional packages instead. A forked worker has the server's environment, so the server gets what Dask's
    nanny sets before it starts a worker (``distributed.nanny.pre-spawn-environ``, a fixed ``PYTHONHASHSEED``).
    """
    import dask
    from distributed.utils import get_mp_context

    context = get_mp_context()
    if not isinstance(context, multiprocessing.context.ForkServerContext):
        return
    config = dask.config.get("distributed.nanny.pre-spawn-environ")  # as the nanny reads it: ours overrides
    environ = {name: str(value) for name, value in ((n, os.environ.get(n, v)) for n, v in config.items())
               if value is not None}
    if environ.get("PYTHONHASHSEED") in (None, "0"):
        environ["PYTHONHASHSEED"] = "6640"  # the nanny's: the same hashes on every worker
    os.environ.update(environ)
    context.set_forkserver_preload(list(PRELOAD))
    multiprocessing.forkserver.ensure_running()


def local_workers(scheduler: str) -> int | None:
    """N for ``local:N`` (``local`` alone: the number of cores); None for a scheduler elsewhere."""
    if scheduler == "local":
        return os.cpu_count() or 1
    if not scheduler.startswith("local:"):
        return None
    count = scheduler.removeprefix("local:")
    if not count.isdigit() or int(count) < 1:
        raise ConfigError(f"--scheduler {scheduler}: in local:N, N is the number of worker processes, a whole "
                          f"number of at least 1, not {count!r}")
    return int(count)


def checked_address(scheduler: str) -> str:
    """A scheduler address ``SCHEME://HOST:PORT``, or the scheduler file at that path, checked."""
    parts = urlsplit(scheduler)
    if parts.scheme in SCHEMES:
        if not parts.hostname:
            raise ConfigError(f"--scheduler {scheduler}: the address names no host; expected e.g. tcp://HOST:8786")
        return scheduler
    if scheduler.endswith(".json"):
        if not Path(scheduler).is_file():
            raise ConfigError(f"--scheduler {scheduler}: no scheduler file there (`dask scheduler --scheduler-file "
                              f"{scheduler}` writes it)")
        return scheduler
    raise ConfigError(f"--scheduler {scheduler!r}: expected {SCHEDULER_FORMS}")


class DaskCluster:
    """A Dask client that builds recordings: on the scheduler at an address, or on a ``LocalCluster`` it starts.

    Use it as a context manager; leaving it closes the client (and stops the local cluster).
    """

    def __init__(self, scheduler: str) -> None:
        """Connect to ``scheduler`` (see :data:`SCHEDULER_FORMS`) and wait until it has a worker (``local:N``:
        until its N workers run)."""
        checked_scheduler(scheduler)
        distributed = _distributed(scheduler)
        self.scheduler = scheduler
        self.local: LocalCluster | None = None
        self._config: Any = None
        self._run = uuid4().hex
        self._attempts: dict[str, list[str]] = defaultdict(list)
        count = local_workers(scheduler)
        if count is not None:
            import dask

            # Held while the cluster runs: a nanny restarting a killed worker forks it from the same server.
            self._config = dask.config.set(LOCAL_CONFIG)
            _start_forkserver()
            # "Port 8787 is in use, hosting on another": the link printed names the port the dashboard got.
            warnings.filterwarnings("ignore", message=r"Port \d+ is already in use", category=UserWarning)
            try:
                self.local = distributed.LocalCluster(n_workers=count, threads_per_worker=1, processes=True,
                                                      dashboard_address=DASHBOARD, silence_logs=logging.CRITICAL)
            except BaseException:
                self._config.__exit__(None, None, None)
                raise
            self.client: Client = distributed.Client(self.local)
        else:
            address = checked_address(scheduler)
            where = {"scheduler_file": address} if address.endswith(".json") else {"address": address}
            try:
                self.client = distributed.Client(**where, timeout=CONNECT_SECONDS)
            except OSError as err:
                raise ClusterError(f"--scheduler {scheduler}: no Dask scheduler answers ({err}); start one with "
                                   "`dask scheduler` and workers with `dask worker ADDRESS`") from None
        try:
            self.client.wait_for_workers(1, timeout=WORKERS_SECONDS)
        except TimeoutError:
            self.close()
            raise ClusterError(f"--scheduler {scheduler}: no worker joined the scheduler within {WORKERS_SECONDS} s; "
                               "start some with `dask worker ADDRESS` on hosts that see the recordings") from None
        self.client.subscribe_topic(EVENTS, self._started)

    def __enter__(self) -> DaskCluster:
        return self

    def __exit__(self, *exc_info: object) -> None:
        self.close()

    def close(self) -> None:
        """Close the client, and stop the local cluster if this object started it (by then every result is in,
        so nothing is waited for longer than :data:`CLOSE_SECONDS`)."""
        try:
            with suppress(TimeoutError):  # the results are in: a straggling goodbye loses nothing
                self.client.close(timeout=CLOSE_SECONDS)
            if self.local is not None:
                with suppress(TimeoutError):  # the workers are daemons of this process: they end with it
                    self.local.close(timeout=CLOSE_SECONDS)
        finally:
            if self._config is not None:
                self._config.__exit__(None, None, None)
                self._config = None

    @property
    def address(self) -> str:
        """The scheduler's address."""
        scheduler = self.client.scheduler
        assert scheduler is not None  # the client is connected: it waited for a worker
        return str(scheduler.address)

    @property
    def workers(self) -> dict[str, int]:
        """Each worker's address and its threads, as the scheduler knows them now."""
        return dict(self.client.nthreads())

    @property
    def dashboard(self) -> str | None:
        """The address of the scheduler's dashboard (None when it serves none: bokeh is not installed there)."""
        try:
            link = self.client.dashboard_link
        except (KeyError, AttributeError):
            return None
        return str(link) if link else None

    def describe(self) -> str:
        """One line: the scheduler, its workers, the dashboard, and where the recordings are read."""
        workers = self.workers
        dashboard = self.dashboard or "none (install bokeh where the scheduler runs)"
        return (f"Dask scheduler {self.address}: {len(workers)} worker(s), {sum(workers.values())} thread(s); "
                f"dashboard {dashboard}; the workers read the recordings, at the paths found here")

    def check(self, paths: list[Path], publish_to: Endpoint | None = None) -> None:
        """Ask every worker whether it can build ``paths`` (and reach ``publish_to``); a :class:`ClusterError`
        naming the first worker that cannot, and why."""
        problems = []
        answers = self.client.run(worker_problems, [str(p.absolute()) for p in paths], publish_to,
                                  version("activitykg"), on_error="return")
        for worker, answer in sorted(answers.items()):
            if isinstance(answer, BaseException):
                problems.append(f"worker {worker} cannot run activitykg ({type(answer).__name__}: {answer}): "
                                f"install activitykg {version('activitykg')} on every worker")
            else:
                problems += [f"worker {worker} {problem}" for problem in answer]
        if problems:
            more = f" (and {len(problems) - 1} more problem(s) on the workers)" if len(problems) > 1 else ""
            raise ClusterError(f"--scheduler {self.scheduler}: {problems[0]}{more}")

    def build_all(self, paths: list[Path], format: str | None, options: dict[str, object], settings: Settings, *,
                  publish_to: Endpoint | None = None) -> Iterator[tuple[Path, Built | ActivityKGError]]:
        """Submit one task per recording; yield each result (or its error) as its task completes."""
        from distributed import as_completed

        futures = {}
        for path in paths:
            # A key must be new to the scheduler: one it knows already would answer with that task's result.
            key = f"activitykg-build-{path.name}-{uuid4().hex[:12]}"
            future = self.client.submit(build_task, str(path.absolute()), format, options, settings, publish_to,
                                        self._run, len(paths) == 1, key=key, pure=False)
            futures[future] = path
        for future in as_completed(futures):
            path = futures.pop(future)
            yield path, self._outcome(path, future)

    @property
    def retried(self) -> dict[str, list[str]]:
        """Recordings whose task started more than once (its worker died, or was lost, under it): the
        workers it started on, in order."""
        return {path: workers for path, workers in self._attempts.items() if len(workers) > 1}

    def _started(self, event: tuple[float, Any]) -> None:
        """Note a task's start (called by the client for every event on :data:`EVENTS`, of any run)."""
        message = event[1]
        if isinstance(message, dict) and message.get("run") == self._run:
            self._attempts[message["path"]].append(message["worker"])

    def _outcome(self, path: Path, future: Future) -> Built | ActivityKGError:
        """A completed task's result as :func:`activitykg.kg.pipeline.build_all` yields it."""
        from distributed import KilledWorker

        if future.cancelled():
            return ClusterError(f"{path}: the scheduler {self.address} cancelled its task (was the scheduler "
                                "restarted, or the task cancelled from another client?)")
        if future.status == "error" and isinstance(error := future.exception(), KilledWorker):
            workers = ", ".join(self._attempts.get(str(path.absolute()), [])) or "unknown workers"
            return ClusterError(f"{path}: every worker that built it died ({workers}), so Dask gave up after "
                                f"{error.allowed_failures + 1} tries (distributed.scheduler.allowed-failures); "
                                "see those workers' logs: a recording that needs more memory than a worker has "
                                "kills it")
        result = future.result()  # anything else raised in the task is a bug: its traceback, raised here
        if isinstance(result, Delivered):
            return result.unpack()
        if isinstance(result, ActivityKGError):
            return result
        raise TypeError(f"{path}: a build task returned {type(result).__name__}")


__all__ = ["EVENTS", "ClusterError", "DaskCluster", "Delivered", "build_task"]
