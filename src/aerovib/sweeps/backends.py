"""Where a sweep's chunks of points run: ``serial``, ``processes`` or ``dask``.

Each backend has ``submit(chunk)`` (a future of :func:`aerovib.sweeps.point.run_chunk`'s
records), ``collect(futures)`` (the finished ones), ``restart(in_flight)`` (after a worker
died: the chunks lost with it) and ``close()``; the scheduler in :mod:`aerovib.sweeps.run`
keeps them busy. Every backend computes each point with one BLAS thread, so that they give
the same numbers to the bit.

- ``serial``: in this process;
- ``processes``: a :class:`concurrent.futures.ProcessPoolExecutor`, its workers forked from a
  forkserver that has imported aerovib once (:data:`PRELOAD`); the model is pickled once per
  sweep and unpickled once per sweep in each worker, a chunk carries its points as arrays;
- ``dask`` on a ``LocalCluster`` started here (:class:`_LocalDask`): its workers forked from
  the same forkserver, without Dask's sampling profiler, one thread each, and one actor on
  each worker; a chunk is a call from this process to an actor, which the scheduler does
  not see (a call costs the cluster about a fifth of what a task does), the model goes with
  the calls to a worker until it has returned one;
- ``dask`` on an existing cluster at an address (:class:`_Dask`): each chunk a task; the
  model goes with each (scattered to the workers once when it is big,
  :data:`DASK_INLINE_BYTES`); results stream back as they finish.

The process pool and the LocalCluster are kept for the next sweep of this process (with the
same number of workers): only the first sweep pays for starting them. They end with the
process, or with :func:`close_pools`; a sweep stopped by Ctrl-C or an error ends them at once.
"""

from __future__ import annotations

import atexit
import collections
import concurrent.futures
import itertools
import multiprocessing
import os
import pickle
import signal
import threading
import time
from collections.abc import Mapping, Sequence
from typing import Any

from ..errors import AnalysisError, ModelError, Problem
from ..numerics.collector import collect_less_often
from ..numerics.threads import available_cores, keep_to_one_core
from .point import ChunkResult, PointChunk, PointContext, run_chunk

TARGET_SECONDS = 0.25
"""The most work per chunk the scheduler gives on this machine (serial, processes and a Dask
``LocalCluster`` started here): progress is written often."""
LEAST_SECONDS = 0.01
"""The least work per chunk, once a point's cost is known (serial and processes): a chunk's
messages cost about 1 ms. The chunks shrink to it at a sweep's end, so that the workers end
within about that of each other: chunks of at least 50 ms, the last points split in one
chunk per worker, left them 0-32 ms apart on the 10,000-point Monte Carlo (the pool's
workers 86 % busy), 1-8 ms with these (89 %; benchmarks/bench_sweep.py)."""
DASK_ACTOR_LEAST_SECONDS = 0.02
"""The least work per chunk on a Dask ``LocalCluster`` started here, whose chunks are calls
to an actor on each worker: a call costs about 2 ms of CPU in the event loops, here and in
the worker, against 0.6 ms on processes (benchmarks/bench_sweep.py)."""
DASK_TARGET_SECONDS = 1.0
DASK_LEAST_SECONDS = 0.1
"""The most and least work per chunk on a Dask cluster at an address, whose chunks are
tasks of its scheduler: a task cost a ``LocalCluster`` about 10 ms of CPU in its event loops
(client, scheduler, the worker's), on the cores the points run on
(benchmarks/bench_sweep.py gives the figures)."""
DASK_REPLACE_SECONDS = 30.0
"""How long a sweep on a Dask ``LocalCluster`` waits for the worker its nanny starts in place
of one that died (0.6 s on this project's machine) before it goes on with those left."""
DASK_INLINE_BYTES = 64 * 1024
"""The largest pickled model that Dask sends with each chunk; a larger one is scattered to
every worker once per sweep. A model file's tables pickle to a few kilobytes (2.4 kB for the
Monte Carlo), and scattering them cost a sweep 12-14 ms before its first chunk could go: a
round trip to every worker through the scheduler, whose messages wait up to 10 ms to be
batched (benchmarks/bench_sweep.py)."""
QUIET_DASK = {
    "distributed.admin.tick.interval": "500ms",
    "distributed.admin.system-monitor.interval": "2s",
    "distributed.worker.memory.monitor-interval": "1s",
    "distributed.scheduler.work-stealing": False,
}
"""The periodic work of a LocalCluster started here, made rarer: Dask's defaults (an event
loop tick every 20 ms in the scheduler, each worker and each nanny, the system monitor every
0.5 s, the nannies' memory check every 0.1 s) cost its processes about 90 ms of CPU per
second, idle or not, on the 2 cores the points run on; with these, about a quarter of that
(benchmarks/bench_sweep.py gives the figures). They only slow the detection of a blocked
event loop and of a worker over its memory limit. And no work stealing: the sweep's own
scheduler (:mod:`aerovib.sweeps.run`) keeps two chunks in flight per worker, each a share of
the points left, so the workers end together; Dask's stealing only moved those queued
chunks between workers (round trips in the scheduler, which runs in the sweep's process,
and a worker left waiting), about a third of the 10,000-point Monte Carlo's wall time
(benchmarks/bench_sweep.py)."""
PRELOAD = ("aerovib.sweeps.run", "aerovib.model.registry", "threadpoolctl")
"""What the forkserver imports once before it forks workers (numpy, pydantic, the loader),
with the modules of the first swept model's system and analyses (:func:`model_modules`),
which no worker then repeats; a later sweep of other kinds in the same process has its
workers import theirs on first use. The last module it imports,
:mod:`aerovib.sweeps._preloaded`, freezes them for the garbage collector (``gc.freeze``), so
that the workers do not copy them page by page."""
_CONTEXT: tuple[int, PointContext] | None = None
"""The context of the sweep a process worker serves (its key and itself)."""


def _init_worker(parent_alive: Any) -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is the parent's to handle
    collect_less_often()  # as the forkserver's children do (spawned ones too)
    threading.Thread(target=_exit_with_parent, args=(parent_alive,), daemon=True).start()
    keep_to_one_core()  # the pool fills the cores; one BLAS thread: the same numbers


def _exit_with_parent(parent_alive: Any) -> None:
    """Wait until the sweep's process is gone (its end of the pipe closed), then exit.

    A killed sweep (SIGKILL, a crash) runs no clean-up; without this its workers would wait
    for chunks forever.
    """
    try:
        parent_alive.recv()
    except (EOFError, OSError):
        pass
    os._exit(1)


def _run_in_worker(key: int, payload: bytes | None, chunk: PointChunk) -> ChunkResult:
    """A chunk of the sweep ``key``, whose pickled context is ``payload`` (unpickled once per
    sweep in each worker: the model is not pickled per point, nor per chunk; None where this
    worker has it already)."""
    global _CONTEXT
    keep_to_one_core()  # the pool fills the cores; one BLAS thread: the same numbers
    context = _CONTEXT  # this thread's, whatever another thread of a Dask worker sets
    if context is None or context[0] != key:
        context = _CONTEXT = (key, pickle.loads(payload))
    return run_chunk(context[1], chunk)


class _Runner:
    """The actor on each worker of a :class:`_LocalDask`: a chunk is one call to it."""

    def __init__(self) -> None:
        # as the forkserver's children do: a worker the nanny starts in place of a lost one
        # is spawned (Dask reads its start method when it starts one)
        collect_less_often()

    def run(self, key: int, payload: bytes | None, chunk: PointChunk) -> ChunkResult:
        return _run_in_worker(key, payload, chunk)


class WorkerLost(concurrent.futures.BrokenExecutor):
    """A worker died with a chunk in flight (a process pool's is ``BrokenProcessPool``): the
    backend's ``restart`` replaces it and the chunk goes again."""


# -- backends -----------------------------------------------------------------------------
def model_modules(context: PointContext) -> tuple[str, ...]:
    """The modules of the model's system class and analysis functions (registry paths, none
    imported here): what the forkserver preloads for the workers."""
    from ..model.registry import ANALYSES, SYSTEMS

    system = context.data.get("system")
    kind = system.get("kind") if isinstance(system, Mapping) else None
    if not isinstance(kind, str) or kind not in SYSTEMS:
        return ()
    paths = [SYSTEMS.path(kind)]
    tables = context.data.get("analysis")
    for table in tables if isinstance(tables, list) else ():
        name = table.get("kind") if isinstance(table, Mapping) else None
        if isinstance(name, str) and name in ANALYSES.get(kind, {}):
            paths.append(ANALYSES[kind].path(name))
    return tuple(dict.fromkeys(path.partition(":")[0] for path in paths))


def _forkserver(*extra: str) -> Any:
    """The forkserver context, its server importing :data:`PRELOAD` (and ``extra``) once
    when it starts; None where there is no forkserver (Windows)."""
    if "forkserver" not in multiprocessing.get_all_start_methods():
        return None  # pragma: no cover - Windows
    mp = multiprocessing.get_context("forkserver")
    # no effect once the server runs; the freezing module last, after every import
    mp.set_forkserver_preload([*PRELOAD, *extra, "aerovib.sweeps._preloaded"])
    return mp


def _outcomes(done: Any) -> list[tuple[Any, Any, BaseException | None]]:
    """``(future, result, error)`` of finished concurrent.futures futures."""
    out = []
    for future in done:
        error = future.exception()
        out.append((future, None if error is not None else future.result(), error))
    return out


def _first_done(futures: Any) -> list[tuple[Any, Any, BaseException | None]]:
    """:func:`_outcomes` of the futures that have finished, once one has."""
    done, _ = concurrent.futures.wait(futures, return_when=concurrent.futures.FIRST_COMPLETED)
    return _outcomes(done)


class _Here:
    """A backend that can compute a chunk of the sweep it serves in this process."""

    context: PointContext | None = None

    def begin(self, context: PointContext) -> None:
        """Serve the sweep of ``context`` from now on: pickled once, here, under a key of
        its own (a worker unpickles it once per sweep)."""
        self.key, self.payload = next(_SWEEPS), pickle.dumps(context, pickle.HIGHEST_PROTOCOL)
        self.context = context

    def compute_here(self, chunk: PointChunk) -> ChunkResult:
        """A chunk computed in this process (the serial sweep's chunks; a pool's first
        point, whose cost sizes its chunks)."""
        return run_chunk(self.context, chunk)

    def restart(self, in_flight: dict[Any, PointChunk]) -> list[PointChunk]:  # pragma: no cover
        """The chunks lost with a worker that died: none here (serial has no workers, and a
        cluster at an address computes a lost worker's tasks again itself)."""
        return []


class _Kept(_Here):
    """A pool of this machine that is kept for the next sweep of this process
    (:func:`close_pools`)."""

    busy = False  # serving a sweep (another thread's sweep then starts a pool of its own)

    def close(self, cancel: bool = False) -> None:
        """The sweep is over: the pool waits for the next one (its context released), unless
        ``cancel`` (stopped by Ctrl-C or an error), which ends its workers now."""
        self.payload, self.context, self.busy = None, None, False
        if cancel or not self.usable or _KEPT.get(self.name) is not self:
            _forget(self)
            self.shutdown(cancel=cancel or not self.usable)


class _Serial(_Here):
    """Points computed here, one chunk at a time."""

    name, target, least, here = "serial", TARGET_SECONDS, LEAST_SECONDS, False

    def __init__(self, context: PointContext) -> None:
        self.context, self.workers = context, 1

    def submit(self, chunk: PointChunk) -> concurrent.futures.Future:
        future: concurrent.futures.Future = concurrent.futures.Future()
        future.set_result(self.compute_here(chunk))
        return future

    def collect(self, futures: Any) -> list[tuple[Any, Any, BaseException | None]]:
        return _outcomes(futures)

    def close(self, cancel: bool = False) -> None:
        pass


class _Processes(_Kept):
    """A process pool on the local cores (forkserver where there is one, else spawn), kept
    for the next sweep of this process (:func:`close_pools`)."""

    name, target, least, here = "processes", TARGET_SECONDS, LEAST_SECONDS, True

    def __init__(self, workers: int, modules: Sequence[str] = ()) -> None:
        self.workers = self.requested = workers
        self.modules = tuple(modules)
        self.executor = self._start()

    def _start(self) -> concurrent.futures.ProcessPoolExecutor:
        mp = _forkserver(*self.modules) or multiprocessing.get_context("spawn")
        # the workers hold the reading end: it closes for them when this process ends
        self._alive, keep = multiprocessing.Pipe(duplex=False)
        self._keep = keep
        return concurrent.futures.ProcessPoolExecutor(
            self.workers, mp_context=mp, initializer=_init_worker, initargs=(self._alive,)
        )

    @property
    def usable(self) -> bool:
        return not getattr(self.executor, "_broken", False) and not getattr(
            self.executor, "_shutdown_thread", False
        )

    def submit(self, chunk: PointChunk) -> concurrent.futures.Future:
        return self.executor.submit(_run_in_worker, self.key, self.payload, chunk)

    def collect(self, futures: Any) -> list[tuple[Any, Any, BaseException | None]]:
        return _first_done(futures)

    def restart(self, in_flight: dict[Any, PointChunk]) -> list[PointChunk]:
        """A worker died: the pool is broken, every chunk in flight is lost (returned to go
        again) and a new pool starts."""
        self.shutdown(cancel=True)
        self.executor = self._start()
        lost = list(in_flight.values())
        in_flight.clear()
        return lost

    def shutdown(self, cancel: bool = False) -> None:
        if cancel:  # stop now: the points in flight are not finished, none is lost
            for process in list((getattr(self.executor, "_processes", None) or {}).values()):
                process.terminate()
        self.executor.shutdown(wait=True, cancel_futures=cancel)
        self._alive.close()
        self._keep.close()


class _Dask(_Here):
    """A dask.distributed cluster at an address: each chunk a task of its scheduler."""

    name, target, least, here = "dask", DASK_TARGET_SECONDS, DASK_LEAST_SECONDS, False

    def __init__(self, workers: int, scheduler: str) -> None:
        from dask.distributed import Client

        try:
            self.client = Client(scheduler, timeout="10s")
        except (OSError, TimeoutError, ValueError) as error:
            problem = Problem("scheduler", f"cannot reach {scheduler!r} ({error})")
            raise ModelError(problem) from None
        self.workers = max(1, len(self.client.scheduler_info().get("workers", {})) or workers)

    def begin(self, context: PointContext) -> None:
        """Serve the sweep of ``context``: pickled once, here; sent with each chunk, or
        scattered to every worker once when it is over :data:`DASK_INLINE_BYTES`."""
        from dask.distributed import as_completed

        super().begin(context)
        if len(self.payload) > DASK_INLINE_BYTES:
            self.payload = self.client.scatter(self.payload, broadcast=True, hash=False)
        # results come back with their futures as they finish: one message, not a round
        # trip per chunk to ask for it
        self.finished = as_completed(with_results=True, raise_errors=False)

    def submit(self, chunk: PointChunk) -> Any:
        future = self.client.submit(_run_in_worker, self.key, self.payload, chunk, pure=False)
        self.finished.add(future)
        return future

    def collect(self, futures: Any) -> list[tuple[Any, Any, BaseException | None]]:
        out = []
        for future, result in self.finished.next_batch(block=True):
            if future.status == "error":
                out.append((future, None, future.exception()))
            elif future.status == "cancelled":
                error = concurrent.futures.CancelledError(f"chunk {future.key} was cancelled")
                out.append((future, None, error))
            else:
                out.append((future, result, None))
        return out

    def close(self, cancel: bool = False) -> None:
        """The sweep is over: the client closes (a cluster at an address is not kept)."""
        self.client.close()


class _LocalDask(_Kept):
    """A dask.distributed ``LocalCluster`` started here, kept for the next sweep of this
    process (:func:`close_pools`), with one :class:`_Runner` actor per worker: each chunk is
    a call from this process to a worker, as on the process pool, not a task of the
    scheduler."""

    name, target, least, here = "dask", TARGET_SECONDS, DASK_ACTOR_LEAST_SECONDS, True

    def __init__(self, workers: int, modules: Sequence[str] = ()) -> None:
        import logging

        import dask
        from dask.distributed import Client, LocalCluster

        self.requested = self.workers = workers
        # workers forked from a server that has imported aerovib and distributed once
        # (spawned ones import both before their first chunk), and without the sampling
        # profiler, which takes the GIL every 10 ms for a dashboard that is not shown
        settings: dict[str, Any] = {"distributed.worker.profile.enabled": False, **QUIET_DASK}
        if _forkserver("distributed", *modules) is not None:
            from multiprocessing import forkserver

            forkserver.ensure_running()  # with this preload, whoever asks next
            settings["distributed.worker.multiprocessing-method"] = "forkserver"
        with dask.config.set(settings):
            self.cluster = LocalCluster(
                n_workers=workers,
                threads_per_worker=1,
                processes=True,
                dashboard_address=None,
                # its HTTP server on a free port, not Dask's default 8787 (the cluster is
                # kept: a LocalCluster started later would find 8787 taken)
                scheduler_kwargs={"dashboard_address": "127.0.0.1:0"},
                silence_logs=logging.ERROR,
            )
        # the actors' calls go to the workers directly, not through the scheduler: the
        # workers are on this machine
        self.client = Client(self.cluster, direct_to_workers=True)
        self.actors: dict[str, tuple[Any, Any]] = {}  # address: (its future, the actor)
        self.lost: set[str] = set()  # the workers that died (the scheduler may list them)
        self.client.wait_for_workers(workers, timeout=DASK_REPLACE_SECONDS)
        self._place_actors(set(self.client.scheduler_info().get("workers", {})))

    def _place_actors(self, addresses: set[str]) -> None:
        """A :class:`_Runner` actor on each live worker of ``addresses`` that has none."""
        for address in sorted(addresses - set(self.actors) - self.lost):
            future = self.client.submit(_Runner, workers=[address], actor=True, pure=False)
            try:
                self.actors[address] = (future, future.result(timeout=DASK_REPLACE_SECONDS))
            except Exception:  # the worker is gone too
                self.lost.add(address)

    @property
    def usable(self) -> bool:
        return (
            self.client.status == "running"
            and self.cluster.status.name == "running"
            and len(self.actors) == self.workers
            and all(future.status == "finished" for future, _ in self.actors.values())
        )

    def begin(self, context: PointContext) -> None:
        """Serve the sweep of ``context``: pickled once, here; sent with each call to a
        worker until that worker has returned one (it is unpickled once per sweep there)."""
        super().begin(context)
        self.placed: dict[Any, tuple[str, int]] = {}  # a call in flight: (worker, points)
        self.served: set[str] = set()  # the workers that hold this sweep's model

    def submit(self, chunk: PointChunk) -> concurrent.futures.Future:
        """A chunk to the worker with the fewest points in flight: the worker that has
        just finished one, as a process pool's idle worker takes the next call. A count of
        chunks in flight, not of points, gave one worker the larger of each pair of the
        shrinking chunks, up to a tenth of a second more work at the end of a sweep
        (benchmarks/bench_sweep.py)."""
        in_flight = self.points_in_flight()
        address = min(self.actors, key=in_flight.__getitem__)
        actor = self.actors[address][1]
        payload = None if address in self.served else self.payload
        future: concurrent.futures.Future = concurrent.futures.Future()
        key = self.key

        async def call() -> None:  # on the client's event loop
            try:
                result = await actor.run(key, payload, chunk)
            except OSError as error:  # its worker is gone
                future.set_exception(WorkerLost(f"the Dask worker {address} was lost ({error})"))
            except BaseException as error:
                future.set_exception(error)
            else:
                future.set_result(result)

        self.client.loop.add_callback(call)
        self.placed[future] = (address, len(chunk))
        return future

    def points_in_flight(self) -> collections.Counter[str]:
        """The points each worker has in flight, by its address."""
        in_flight: collections.Counter[str] = collections.Counter()
        for address, points in self.placed.values():
            in_flight[address] += points
        return in_flight

    def collect(self, futures: Any) -> list[tuple[Any, Any, BaseException | None]]:
        outcomes = _first_done(futures)
        for future, _, error in outcomes:
            address, _ = self.placed.pop(future)
            if error is None:
                self.served.add(address)
        return outcomes

    def restart(self, in_flight: dict[Any, PointChunk]) -> list[PointChunk]:
        """A worker died: its actor and the chunks in flight on it are dropped (returned to
        go again), and the worker that the cluster's nanny starts in its place gets an
        actor; the other workers' chunks go on. The dead worker is the one the scheduler
        reports lost (14 ms after a SIGKILL here; a call to its actor could wait 30 s for a
        connection first). Waits up to :data:`DASK_REPLACE_SECONDS` in all; without a new
        worker by then, the sweep goes on with the workers left."""
        deadline = time.monotonic() + DASK_REPLACE_SECONDS
        while not (dead := {a for a, (f, _) in self.actors.items() if f.status != "finished"}):
            if time.monotonic() > deadline:
                break
            time.sleep(0.01)
        for address in dead:
            del self.actors[address]
        self.lost |= dead
        while len(self.actors) < self.workers:
            self._place_actors(set(self.client.scheduler_info().get("workers", {})))
            if len(self.actors) >= self.workers or time.monotonic() > deadline:
                break
            time.sleep(0.05)
        if not self.actors:
            raise AnalysisError(
                f"the Dask LocalCluster lost its workers and started none in their place "
                f"within {DASK_REPLACE_SECONDS:g} s"
            )
        lost = [future for future in in_flight if self.placed[future][0] in dead]
        for future in lost:
            del self.placed[future]
        return [in_flight.pop(future) for future in lost]

    def shutdown(self, cancel: bool = False) -> None:
        """End the cluster (its workers stop, whatever they were computing)."""
        self.client.close()
        self.cluster.close()


_SWEEPS = itertools.count(1)
_KEPT: dict[str, Any] = {}
"""The pools kept between the sweeps of this process, by backend: a process pool and a
Dask LocalCluster (their start-up is paid once, not per sweep)."""


def _forget(pool: Any) -> None:
    if _KEPT.get(pool.name) is pool:
        del _KEPT[pool.name]


def close_pools() -> None:
    """End the worker processes and the Dask LocalCluster kept for the next sweep.

    A sweep on ``processes`` or on a local ``dask`` cluster keeps its workers for the next
    sweep of this process (with the same number of workers), so that only the first pays
    for starting them; they end with the process, or here.
    """
    for pool in list(_KEPT.values()):
        _forget(pool)
        pool.shutdown(cancel=False)


atexit.register(close_pools)


def _pool(backend: str, context: PointContext, workers: int | None, scheduler: str | None) -> Any:
    n = workers or available_cores()
    if backend == "serial":
        return _Serial(context)
    if backend == "dask" and scheduler is not None:
        pool: Any = _Dask(n, scheduler)  # not kept
    else:
        with _CHOOSING:
            pool = _KEPT.get(backend)
            if pool is not None and not pool.busy and (pool.requested != n or not pool.usable):
                _forget(pool)
                pool.shutdown(cancel=True)
                pool = None
            if pool is not None and pool.busy:  # another thread's sweep: one of its own
                pool = _new(backend, n, context)
            elif pool is None:
                pool = _KEPT[backend] = _new(backend, n, context)
                # closed before Dask's and the executor's own exit handlers (registered
                # later, they would run first) stop the workers under it
                atexit.unregister(close_pools)
                atexit.register(close_pools)
            pool.busy = True
    pool.begin(context)
    return pool


def _new(backend: str, n: int, context: PointContext) -> Any:
    modules = model_modules(context)
    return _Processes(n, modules) if backend == "processes" else _LocalDask(n, modules)


_CHOOSING = threading.Lock()
