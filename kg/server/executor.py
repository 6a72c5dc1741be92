"""Where the server's queries and writes run: worker processes, each request bounded by a deadline.

pyoxigraph evaluates a query in Rust while holding the GIL and offers no way to interrupt it, so a
query in a thread of the server would freeze the event loop and could never be stopped. Tasks run
instead in pools of worker processes (pebble's ``ProcessPool``, started with ``spawn``), and a task
past its time has its process ended by pebble, which starts a fresh one.

The deadline is the server's own: ``--timeout`` seconds from the moment the request asks for a
worker (waiting for one, or for a write to end, counts). At the deadline a query is answered 503 at
once, whatever its worker is doing. The worker is ended by pebble's timeout, given as the time left
when the task is handed over, so it falls due at the deadline (plus pebble's 0.1 s polling); a task
that a worker picks up only after its deadline (behind a worker still starting) returns at once
(:func:`activitykg.kg.server.tasks.in_time`) rather than being killed. Counting pebble's timeout
from the moment a worker picks the task up instead would answer late by as long as the task waited
for a worker, and longer for updates, whose worker ignores SIGTERM while Rust runs (the figures:
``docs/benchmarks/index.md``, ``serve``). Cancelling pebble's
future instead would end a worker that picks the task up later, even one still starting: under load,
every worker was killed while it started, and nothing was answered any more.

A pool's task is handed to pebble only when one of its workers is free (:class:`_Slots`; a slot is
given back when pebble's future is done, i.e. when the worker has finished, or, for a worker that
was ended, once its replacement has started), so pebble never queues a task, and a request is not
handed to a worker still starting while another one is up.

One reader is kept for short queries: with ``workers`` ≥ 2, ``workers - 1`` readers take queries as
long as their ``--timeout``, and the last one takes a query only when all the others are busy, and
only for :data:`RESERVED_SECONDS`; past that it answers 503 (every worker busy, retry). So runaway
queries, however many, never hold every worker.

Writes (only with ``--allow-update``) run in a pool of one process, one at a time, and exclude reads
while they run (a readers-writer lock, writers first): Oxigraph does not define what a read-only
handle sees while another process writes. A write past its deadline is answered 503 only once its
process has been ended, so no read runs beside a dying write. After each write the *generation*
shared with the readers moves on, and each reader reopens its handle before its next task.
"""

from __future__ import annotations

import asyncio
import contextlib
import multiprocessing
import time
from collections import deque
from collections.abc import AsyncIterator, Awaitable, Callable
from concurrent.futures import Future
from contextlib import asynccontextmanager
from http import HTTPStatus
from typing import Any, TypeVar, cast

from pebble import ProcessExpired, ProcessPool

from activitykg.kg.server import tasks
from activitykg.kg.server.errors import EndpointError

T = TypeVar("T")

#: How long a query may run on the reader kept for short queries (only ever used when every other
#: reader is busy): long enough for the lookups of pages and SPARQL clients, short enough that a
#: waiting user barely notices.
RESERVED_SECONDS = 1.0
#: The longest wait for a stopped writer's process to end before reads resume anyway (pebble ends it
#: within its 0.1 s poll; this only bounds a pathological case).
_WRITER_EXIT_SECONDS = 5.0


class ReadWriteLock:
    """Many readers or one writer; a waiting writer holds back new readers (so writes are not starved)."""

    def __init__(self) -> None:
        self._changed = asyncio.Condition()
        self._readers = 0
        self._writing = False
        self._waiting_writers = 0

    @asynccontextmanager
    async def shared(self) -> AsyncIterator[None]:
        async with self._changed:
            await self._changed.wait_for(lambda: not self._writing and not self._waiting_writers)
            self._readers += 1
        try:
            yield
        finally:
            async with self._changed:
                self._readers -= 1
                self._changed.notify_all()

    @asynccontextmanager
    async def exclusive(self) -> AsyncIterator[None]:
        async with self._changed:
            self._waiting_writers += 1
            try:
                await self._changed.wait_for(lambda: not self._writing and not self._readers)
            finally:
                self._waiting_writers -= 1
            self._writing = True
        try:
            yield
        finally:
            async with self._changed:
                self._writing = False
                self._changed.notify_all()


class _Slots:
    """Free workers per pool, handed out first come, first served."""

    def __init__(self, sizes: dict[str, int]) -> None:
        self.free = dict(sizes)
        self._waiting: deque[asyncio.Future[None]] = deque()

    def _take(self, order: tuple[str, ...]) -> str | None:
        for name in order:
            if self.free.get(name, 0) > 0:
                self.free[name] -= 1
                return name
        return None

    async def acquire(self, order: tuple[str, ...]) -> str:
        """The first pool of ``order`` with a free worker, waiting (in arrival order) until there is one."""
        while True:
            if not self._waiting:
                taken = self._take(order)
                if taken is not None:
                    return taken
            waiter = asyncio.get_running_loop().create_future()
            self._waiting.append(waiter)
            try:
                await waiter
            except asyncio.CancelledError:
                if waiter.done() and not waiter.cancelled():
                    self._wake()  # woken and cancelled at once: pass the wake-up on
                raise
            finally:
                if waiter in self._waiting:
                    self._waiting.remove(waiter)
            taken = self._take(order)
            if taken is not None:
                if self._waiting and any(self.free.values()):
                    self._wake()
                return taken

    def release(self, name: str) -> None:
        """Give a worker of pool ``name`` back."""
        self.free[name] += 1
        self._wake()

    def _wake(self) -> None:
        for waiter in self._waiting:
            if not waiter.done():
                waiter.set_result(None)
                return


class Executor:
    """The reader pools (and, for a writable server, the writer pool) of one store."""

    def __init__(self, path: str, *, workers: int, timeout: float, writable: bool) -> None:
        self.path, self.workers, self.timeout, self.writable = path, workers, timeout, writable
        context = multiprocessing.get_context("spawn")  # a fresh interpreter: no forked event loop or threads
        self.generation = context.Value("q", 0)
        sizes = {"readers": max(1, workers - 1), "reserved": 1 if workers > 1 else 0, "writer": 1 if writable else 0}
        self.pools: dict[str, ProcessPool] = {
            name: ProcessPool(max_workers=size, context=context,
                              initializer=tasks.start_writer if name == "writer" else tasks.start_reader,
                              initargs=() if name == "writer" else (path, self.generation))
            for name, size in sizes.items() if size}
        self.sizes = {name: size for name, size in sizes.items() if size}
        self.slots = _Slots(self.sizes)
        self.lock = ReadWriteLock()

    async def start(self) -> None:
        """Start every worker and open the readers' store handles (so that the first requests wait for neither)."""
        pending = [asyncio.wrap_future(pool.schedule(tasks.ready)) for name, pool in self.pools.items()
                   for _ in range(self.sizes[name])]
        await asyncio.gather(*pending)

    async def read(self, function: Callable[..., T], *args: Any) -> T:
        """Run ``function(*args)`` in a reader process, within the timeout."""
        loop = asyncio.get_running_loop()
        deadline = loop.time() + self.timeout
        try:
            async with asyncio.timeout_at(deadline):
                async with self.lock.shared():
                    name = await self.slots.acquire(("readers", "reserved"))
                    if name == "readers":
                        return await self._run(name, deadline, function, args)
                    short = min(deadline, loop.time() + RESERVED_SECONDS)
                    try:
                        async with asyncio.timeout_at(short):
                            return await self._run(name, short, function, args)
                    except TimeoutError:
                        if short >= deadline:
                            raise
                    raise self._busy()
        except TimeoutError:
            raise self._stopped() from None

    async def write(self, function: Callable[..., T], *args: Any) -> T:
        """Run ``function(self.path, *args)`` in the writer process, with no read running, within the timeout."""
        if "writer" not in self.pools:
            raise EndpointError("this server was started read-only")
        loop = asyncio.get_running_loop()
        deadline = loop.time() + self.timeout
        try:
            async with asyncio.timeout_at(deadline):
                async with self.lock.exclusive():
                    name = await self.slots.acquire(("writer",))
                    future = self._hand_over(name, deadline, function, (self.path, *args))
                    try:
                        return await self._result(asyncio.shield(future))
                    except asyncio.CancelledError:
                        # Past the deadline: pebble ends the writer now; keep reads out until it has.
                        await asyncio.wait([future], timeout=_WRITER_EXIT_SECONDS)
                        raise
                    finally:
                        with self.generation.get_lock():
                            self.generation.value += 1
        except TimeoutError:
            raise self._stopped() from None

    def _hand_over(self, name: str, deadline: float, function: Callable[..., T],
                   args: tuple) -> asyncio.Future[T]:
        """Give a task to pool ``name``, whose slot this caller holds; the slot is given back when pebble is done."""
        loop = asyncio.get_running_loop()
        left = max(0.001, deadline - loop.time())  # pebble takes a timeout of 0 for none
        future = self.pools[name].schedule(tasks.in_time, (time.time() + left, function, *args), timeout=left)

        def release(_: object = None) -> None:
            with contextlib.suppress(RuntimeError):  # the loop has closed: the server is stopping
                loop.call_soon_threadsafe(self.slots.release, name)

        def done(finished: Future) -> None:
            ended = not finished.cancelled() and isinstance(finished.exception(), (TimeoutError, ProcessExpired))
            if not ended:
                release()
                return
            # The worker was ended: its slot stays taken until the replacement has started (and opened the
            # store), so that the next request goes to a worker that is up rather than waiting for one.
            try:
                self.pools[name].schedule(tasks.ready).add_done_callback(release)
            except RuntimeError:  # the pool is stopping
                release()

        future.add_done_callback(done)
        # in_time returns None only for a task picked up past its deadline, whose answer nobody awaits.
        return asyncio.wrap_future(cast("Future[T]", future))

    async def _run(self, name: str, deadline: float, function: Callable[..., T], args: tuple) -> T:
        # Only the answer is awaited: at the deadline it is given up (shielded, so pebble's future is
        # not cancelled, see the module docstring) and pebble's timeout ends the worker.
        return await self._result(asyncio.shield(self._hand_over(name, deadline, function, args)))

    @staticmethod
    async def _result(answer: Awaitable[T]) -> T:
        # pebble's TimeoutError (its timeout falls due with ours) goes on as the deadline's.
        try:
            return await answer
        except ProcessExpired as died:
            raise EndpointError(f"the worker process ended while answering (exit code {died.exitcode}); "
                                "the query may need more memory than the machine has") from None

    def _busy(self) -> EndpointError:
        others = "the other worker of this server is" if self.workers == 2 else \
            f"all {self.workers - 1} other workers of this server are"
        return EndpointError(f"{others} busy with long queries, and this one did not finish within "
                             f"{RESERVED_SECONDS:g} s on the worker kept for short queries; retry later",
                             HTTPStatus.SERVICE_UNAVAILABLE, {"Retry-After": "5"})

    def _stopped(self) -> EndpointError:
        return EndpointError(f"stopped after {self.timeout:g} s, this server's --timeout (make the query more "
                             "selective, e.g. scope it to one recording's GRAPH, or page with LIMIT)",
                             HTTPStatus.SERVICE_UNAVAILABLE)

    def stop(self) -> None:
        """End every worker process (running tasks included)."""
        for pool in self.pools.values():
            pool.stop()
            pool.join()
