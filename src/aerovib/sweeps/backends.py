"""Where a sweep's chunks of points run: ``serial``, ``processes`` or ``dask``.

Each backend has ``submit(chunk)`` (a future of :func:`aerovib.sweeps.point.run_chunk`'s
records), ``collect(futures)`` (the finished ones), ``restart()`` and ``close()``; the
scheduler in :mod:`aerovib.sweeps.run` keeps them busy. Every backend computes each point
with one BLAS thread, so that they give the same numbers to the bit.

- ``serial``: in this process;
- ``processes``: a :class:`concurrent.futures.ProcessPoolExecutor`, its workers forked from a
  forkserver that has imported aerovib once (:data:`PRELOAD`); the model goes to each worker
  once, with its initializer, and a chunk carries only its points;
- ``dask``: a :mod:`dask.distributed` cluster, a ``LocalCluster`` started here (its workers
  forked from the same forkserver, without Dask's sampling profiler) or an existing one; the
  model is scattered to the workers once and results stream back as they finish.
"""

from __future__ import annotations

import concurrent.futures
import multiprocessing
import os
import signal
import threading
from collections.abc import Sequence
from typing import Any

from ..errors import ModelError, Problem
from .point import PointContext, run_chunk

TARGET_SECONDS = 0.25
"""Work per chunk the scheduler aims for (serial and processes)."""
DASK_TARGET_SECONDS = 1.0
"""Work per chunk on Dask: a chunk costs it several times more in messages and scheduling
than on processes (benchmarks/bench_sweep.py gives the figures)."""
PRELOAD = ("aerovib.sweeps.run", "aerovib.model.registry", "threadpoolctl")
"""What the forkserver imports once before it forks workers: the registry imports every
analysis (numpy, scipy, sympy, pint, pydantic), which no worker then repeats.
The last module it imports, :mod:`aerovib.sweeps._preloaded`, freezes them for the garbage
collector (``gc.freeze``), so that the workers do not copy them page by page."""
_LIMITED = False
_CONTEXT: PointContext | None = None


def _one_blas_thread() -> None:
    """One BLAS thread in this process from now on (the same numbers on every backend)."""
    global _LIMITED
    if not _LIMITED:
        from threadpoolctl import threadpool_limits

        threadpool_limits(limits=1)
        _LIMITED = True


def _init_worker(context: PointContext, parent_alive: Any) -> None:
    global _CONTEXT
    _CONTEXT = context
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is the parent's to handle
    threading.Thread(target=_exit_with_parent, args=(parent_alive,), daemon=True).start()
    _one_blas_thread()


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


def _run_in_worker(
    chunk: Sequence[tuple[int, Sequence[Any]]],
) -> tuple[list[dict[str, Any]], float, float]:
    assert _CONTEXT is not None, "the worker was not initialized"
    return run_chunk(_CONTEXT, chunk)


def _run_dask_chunk(
    context: PointContext, chunk: Sequence[tuple[int, Sequence[Any]]]
) -> tuple[list[dict[str, Any]], float, float]:
    _one_blas_thread()
    return run_chunk(context, chunk)


# -- backends -----------------------------------------------------------------------------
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


class _Serial:
    """Points computed here, one chunk at a time."""

    name, target = "serial", TARGET_SECONDS

    def __init__(self, context: PointContext) -> None:
        self.context, self.workers = context, 1

    def submit(self, chunk: list) -> concurrent.futures.Future:
        future: concurrent.futures.Future = concurrent.futures.Future()
        future.set_result(run_chunk(self.context, chunk))
        return future

    def collect(self, futures: Any) -> list[tuple[Any, Any, BaseException | None]]:
        return _outcomes(futures)

    def restart(self) -> None:  # pragma: no cover - nothing can break
        pass

    def close(self, cancel: bool = False) -> None:
        pass


class _Processes:
    """A process pool on the local cores (forkserver where there is one, else spawn)."""

    name, target = "processes", TARGET_SECONDS

    def __init__(self, context: PointContext, workers: int) -> None:
        self.context, self.workers = context, workers
        self.executor = self._start()

    def _start(self) -> concurrent.futures.ProcessPoolExecutor:
        mp = _forkserver() or multiprocessing.get_context("spawn")
        # the workers hold the reading end: it closes for them when this process ends
        self._alive, keep = multiprocessing.Pipe(duplex=False)
        self._keep = keep
        return concurrent.futures.ProcessPoolExecutor(
            self.workers,
            mp_context=mp,
            initializer=_init_worker,
            initargs=(self.context, self._alive),
        )

    def submit(self, chunk: list) -> concurrent.futures.Future:
        return self.executor.submit(_run_in_worker, chunk)

    def collect(self, futures: Any) -> list[tuple[Any, Any, BaseException | None]]:
        done, _ = concurrent.futures.wait(futures, return_when=concurrent.futures.FIRST_COMPLETED)
        return _outcomes(done)

    def restart(self) -> None:
        self.close(cancel=True)
        self.executor = self._start()

    def close(self, cancel: bool = False) -> None:
        if cancel:  # stop now: the points in flight are not finished, none is lost
            for process in list(getattr(self.executor, "_processes", {}).values()):
                process.terminate()
        self.executor.shutdown(wait=True, cancel_futures=cancel)
        self._alive.close()
        self._keep.close()


class _Dask:
    """A dask.distributed cluster: a LocalCluster started here, or one at an address."""

    name, target = "dask", DASK_TARGET_SECONDS

    def __init__(self, context: PointContext, workers: int, scheduler: str | None) -> None:
        import logging

        import dask
        from dask.distributed import Client, LocalCluster, as_completed

        self.cluster = None
        if scheduler is None:
            # workers forked from a server that has imported aerovib and distributed once
            # (spawned ones import both before their first chunk), and
            # without the sampling profiler, which takes the GIL every 10 ms for a
            # dashboard that is not shown
            settings: dict[str, Any] = {"distributed.worker.profile.enabled": False}
            if _forkserver("distributed") is not None:
                from multiprocessing import forkserver

                forkserver.ensure_running()  # with this preload, whoever asks next
                settings["distributed.worker.multiprocessing-method"] = "forkserver"
            with dask.config.set(settings):
                self.cluster = LocalCluster(
                    n_workers=workers,
                    threads_per_worker=1,
                    processes=True,
                    dashboard_address=None,
                    silence_logs=logging.ERROR,
                )
            self.client = Client(self.cluster)
        else:
            try:
                self.client = Client(scheduler, timeout="10s")
            except (OSError, TimeoutError, ValueError) as error:
                problem = Problem("scheduler", f"cannot reach {scheduler!r} ({error})")
                raise ModelError(problem) from None
        self.workers = max(1, len(self.client.scheduler_info().get("workers", {})) or workers)
        self.context = self.client.scatter(context, broadcast=True, hash=False)
        # results come back with their futures as they finish: one message, not a round
        # trip per chunk to ask for it
        self.finished = as_completed(with_results=True, raise_errors=False)

    def submit(self, chunk: list) -> Any:
        future = self.client.submit(_run_dask_chunk, self.context, chunk, pure=False)
        self.finished.add(future)
        return future

    def collect(self, futures: Any) -> list[tuple[Any, Any, BaseException | None]]:
        from concurrent.futures import CancelledError

        out = []
        for future, result in self.finished.next_batch(block=True):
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
        self.client.close()
        if self.cluster is not None:
            self.cluster.close()


def _pool(backend: str, context: PointContext, workers: int | None, scheduler: str | None) -> Any:
    cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()
    n = workers or cores or 1
    if backend == "serial":
        return _Serial(context)
    if backend == "processes":
        return _Processes(context, n)
    return _Dask(context, n, scheduler)


class _nothing:
    def __enter__(self) -> None:
        return None

    def __exit__(self, *exc: object) -> None:
        return None


def _single_blas_thread() -> Any:
    from threadpoolctl import threadpool_limits

    return threadpool_limits(limits=1)
