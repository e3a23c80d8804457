"""Where a sweep's chunks of points run: ``serial``, ``processes`` or ``dask``.

Each backend has ``submit(chunk)`` (a future of :func:`aerovib.sweeps.point.run_chunk`'s
records), ``collect(futures)`` (the finished ones), ``restart()`` and ``close()``; the
scheduler in :mod:`aerovib.sweeps.run` keeps them busy. Every backend computes each point
with one BLAS thread, so that they give the same numbers to the bit.

- ``serial``: in this process;
- ``processes``: a :class:`concurrent.futures.ProcessPoolExecutor`, its workers forked from a
  forkserver that has imported aerovib once (:data:`PRELOAD`); the model is pickled once per
  sweep and unpickled once per sweep in each worker, a chunk carries its points as arrays;
- ``dask``: a :mod:`dask.distributed` cluster, a ``LocalCluster`` started here (its workers
  forked from the same forkserver, without Dask's sampling profiler, one thread each) or an
  existing one; the model, pickled once per sweep, goes with each chunk (scattered to the
  workers once when it is big, :data:`DASK_INLINE_BYTES`) and is unpickled once per sweep in
  each worker, as on processes; results stream back as they finish (from a LocalCluster's
  workers directly, not through its scheduler).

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
from collections.abc import Mapping, Sequence
from typing import Any

from ..errors import ModelError, Problem
from ..numerics.collector import collect_less_often
from ..numerics.threads import available_cores, keep_to_one_core
from .point import ChunkResult, PointChunk, PointContext, run_chunk

TARGET_SECONDS = 0.25
"""The most work per chunk the scheduler gives (serial and processes): progress is written
often."""
LEAST_SECONDS = 0.01
"""The least work per chunk, once a point's cost is known (serial and processes): a chunk's
messages cost about 1 ms. The chunks shrink to it at a sweep's end, so that the workers end
within about that of each other: chunks of at least 50 ms, the last points split in one
chunk per worker, left them 0-32 ms apart on the 10,000-point Monte Carlo (the pool's
workers 86 % busy), 1-8 ms with these (89 %; benchmarks/bench_sweep.py)."""
DASK_TARGET_SECONDS = 1.0
DASK_LEAST_SECONDS = 0.1
"""The most and least work per chunk on Dask: a chunk costs a ``LocalCluster`` about 10 ms
of CPU in its event loops (client, scheduler and nannies here, each worker's), on the cores
the points run on, against under 1 ms on processes (benchmarks/bench_sweep.py gives the
figures)."""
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


def _run_in_worker(key: int, payload: bytes, chunk: PointChunk) -> ChunkResult:
    """A chunk of the sweep ``key``, whose pickled context is ``payload`` (unpickled once per
    sweep in each worker: the model is not pickled per point, nor per chunk)."""
    global _CONTEXT
    keep_to_one_core()  # the pool fills the cores; one BLAS thread: the same numbers
    context = _CONTEXT  # this thread's, whatever another thread of a Dask worker sets
    if context is None or context[0] != key:
        context = _CONTEXT = (key, pickle.loads(payload))
    return run_chunk(context[1], chunk)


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


class _Serial(_Here):
    """Points computed here, one chunk at a time."""

    name, target, least, here, probes = "serial", TARGET_SECONDS, LEAST_SECONDS, False, True

    def __init__(self, context: PointContext) -> None:
        self.context, self.workers = context, 1

    def submit(self, chunk: PointChunk) -> concurrent.futures.Future:
        future: concurrent.futures.Future = concurrent.futures.Future()
        future.set_result(self.compute_here(chunk))
        return future

    def collect(self, futures: Any) -> list[tuple[Any, Any, BaseException | None]]:
        return _outcomes(futures)

    def restart(self) -> None:  # pragma: no cover - nothing can break
        pass

    def close(self, cancel: bool = False) -> None:
        pass


class _Processes(_Here):
    """A process pool on the local cores (forkserver where there is one, else spawn), kept
    for the next sweep of this process (:func:`close_pools`)."""

    name, target, least, here, probes = "processes", TARGET_SECONDS, LEAST_SECONDS, True, True

    def __init__(self, workers: int, modules: Sequence[str] = ()) -> None:
        self.workers, self.requested, self.key, self.payload = workers, workers, 0, b""
        self.modules, self.busy = tuple(modules), False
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
        done, _ = concurrent.futures.wait(futures, return_when=concurrent.futures.FIRST_COMPLETED)
        return _outcomes(done)

    def restart(self) -> None:
        self.shutdown(cancel=True)
        self.executor = self._start()

    def close(self, cancel: bool = False) -> None:
        """The sweep is over: the pool waits for the next one, unless ``cancel`` (stopped by
        Ctrl-C or an error), which ends its workers now."""
        self.payload, self.context, self.busy = b"", None, False
        if cancel or not self.usable or _KEPT.get(self.name) is not self:
            _forget(self)
            self.shutdown(cancel=cancel or not self.usable)

    def shutdown(self, cancel: bool = False) -> None:
        if cancel:  # stop now: the points in flight are not finished, none is lost
            for process in list((getattr(self.executor, "_processes", None) or {}).values()):
                process.terminate()
        self.executor.shutdown(wait=True, cancel_futures=cancel)
        self._alive.close()
        self._keep.close()


class _Dask(_Here):
    """A dask.distributed cluster: a LocalCluster started here (kept for the next sweep of
    this process, :func:`close_pools`), or one at an address."""

    name, target, least = "dask", DASK_TARGET_SECONDS, DASK_LEAST_SECONDS
    probes = False  # no one-point chunks on a cluster here: DASK_LEAST_SECONDS says why

    def __init__(self, workers: int, scheduler: str | None, modules: Sequence[str] = ()) -> None:
        import logging

        import dask
        from dask.distributed import Client, LocalCluster

        self.cluster, self.payload, self.context, self.busy = None, None, None, False
        self.addresses: list[str] = []
        self.placed: dict[str, tuple[str, int]] = {}
        if scheduler is None:
            # workers forked from a server that has imported aerovib and distributed once
            # (spawned ones import both before their first chunk), and
            # without the sampling profiler, which takes the GIL every 10 ms for a
            # dashboard that is not shown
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
                    # its HTTP server on a free port, not Dask's default 8787 (the cluster
                    # is kept: a LocalCluster started later would find 8787 taken)
                    scheduler_kwargs={"dashboard_address": "127.0.0.1:0"},
                    silence_logs=logging.ERROR,
                )
            # results fetched from the workers, not through the scheduler: the workers are
            # on this machine (the sweep's process spent 14 ms less CPU per Monte Carlo sweep)
            self.client = Client(self.cluster, direct_to_workers=True)
        else:
            try:
                self.client = Client(scheduler, timeout="10s")
            except (OSError, TimeoutError, ValueError) as error:
                problem = Problem("scheduler", f"cannot reach {scheduler!r} ({error})")
                raise ModelError(problem) from None
        self.requested = workers
        self.workers = max(1, len(self.client.scheduler_info().get("workers", {})) or workers)
        # a cluster started here computes the sweep's first point here too (its files are
        # this machine's); one at an address may be elsewhere
        self.here = self.cluster is not None

    @property
    def usable(self) -> bool:
        return self.client.status == "running" and (
            self.cluster is None or self.cluster.status.name == "running"
        )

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
        # the workers of a cluster started here; where each chunk in flight went
        # (the cluster's own copy of the scheduler's record: no round trip)
        workers = self.cluster.scheduler_info.get("workers", {}) if self.cluster else {}
        self.addresses, self.placed = list(workers), {}

    def submit(self, chunk: PointChunk) -> Any:
        """A chunk to the worker with the fewest points in flight, on a cluster started
        here: the worker that has just finished one, as a process pool's idle worker takes
        the next call. Dask's own choice, made when the chunk arrives, left one worker idle
        for up to a fifth of a second at the end of a sweep while the other ran two chunks
        more; a count of chunks in flight, not of points, gave one worker the larger of
        each pair of the shrinking chunks, up to a tenth of a second more work at the end
        (benchmarks/bench_sweep.py). The worker is a preference: were it gone, another
        takes the chunk."""
        where: dict[str, Any] = {}
        if self.addresses:
            in_flight: collections.Counter[str] = collections.Counter()
            for where_to, points in self.placed.values():
                in_flight[where_to] += points
            address = min(self.addresses, key=in_flight.__getitem__)
            where = {"workers": [address], "allow_other_workers": True}
        future = self.client.submit(
            _run_in_worker, self.key, self.payload, chunk, pure=False, **where
        )
        if where:
            self.placed[future.key] = (address, len(chunk))
        self.finished.add(future)
        return future

    def collect(self, futures: Any) -> list[tuple[Any, Any, BaseException | None]]:
        from concurrent.futures import CancelledError

        out = []
        for future, result in self.finished.next_batch(block=True):
            self.placed.pop(future.key, None)
            if future.status == "error":
                out.append((future, None, future.exception()))
            elif future.status == "cancelled":
                out.append((future, None, CancelledError(f"chunk {future.key} was cancelled")))
            else:
                out.append((future, result, None))
        return out

    def restart(self) -> None:  # pragma: no cover - dask reschedules lost tasks itself
        pass

    def close(self, cancel: bool = False) -> None:
        """The sweep is over: a LocalCluster waits for the next one (its context released),
        unless ``cancel``; a client of a cluster at an address closes."""
        self.payload, self.context, self.finished, self.busy = None, None, None, False
        if cancel or not self.usable or _KEPT.get(self.name) is not self:
            _forget(self)
            self.shutdown()

    def shutdown(self, cancel: bool = False) -> None:
        self.client.close()
        if self.cluster is not None:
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
        pool = _Dask(n, scheduler)  # not kept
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
    return _Processes(n, modules) if backend == "processes" else _Dask(n, None, modules)


_CHOOSING = threading.Lock()
