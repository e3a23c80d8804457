"""One BLAS thread for small and thin work, through one thread-pool controller.

OpenBLAS starts a thread per core. Small blocks and thin products (4 x 4 matrix
exponentials, a few long columns, the vector updates of a Lanczos iteration on a big model)
gain nothing from them, and on a busy machine the threads spin-wait for a core and lose
several times over (``benchmarks/bench_mdof_transient.py``, ``bench_mdof_modal.py``).

The exception is the Lanczos of a very big model (``eigen.WIDE_LANCZOS``, 500,000 DOFs and
more), memory-bound on one core's bandwidth: it runs on the threads the environment allows.
Tried and dropped there first: BLAS on the cores idle at the time (read from
``/proc/loadavg``), which changes the numbers' last digits from run to run with the load
(and inside ``aerovib run`` on the loaded machine, 6.15-6.81 s against 5.82-6.80 s).

Independent compiled loops that release the GIL (the two filters of an exact discretization)
run side by side on the cores the process may use (:func:`concurrently`), unless the process
is one of a pool that already fills them (:func:`keep_to_one_core`, a sweep's worker) or the
thread is inside :func:`on_one_core` (a serial sweep, whose points are timed by their
thread's CPU clock). They compute the same numbers either way.

After each call OpenBLAS's threads spin for about 2^28 CPU cycles (0.1 s) before they sleep,
and a Lanczos calls BLAS more often than that: its threads hold both cores the whole solve,
also while SuperLU or Python runs on one. ``aerovib`` lets them sleep after 2^20 cycles
(:func:`let_idle_blas_threads_sleep`, about 0.3 ms), so that the report's figure process gets
the core they leave (:mod:`aerovib.report.figure_process`). On the 1e6-DOF chain the solve
took the same time (1.38-1.84 s beside that process, 1.34-1.78 s alone), and the process,
importing matplotlib at nice 19, was ready after 1.16-1.45 s instead of 2.0-2.2 s, after the
solve.
"""

from __future__ import annotations

import contextlib
import functools
import os
import sys
import threading
from collections.abc import Callable, Iterator
from concurrent.futures import ThreadPoolExecutor
from typing import Any, TypeVar

__all__ = [
    "IDLE_SPIN",
    "available_cores",
    "concurrently",
    "keep_to_one_core",
    "let_idle_blas_threads_sleep",
    "on_one_core",
    "one_blas_thread",
]

T = TypeVar("T")

IDLE_SPIN = "20"
"""``OPENBLAS_THREAD_TIMEOUT`` of the ``aerovib`` command: OpenBLAS's idle threads sleep
after 2^20 cycles of spinning (its default: 2^28)."""

_ONE_CORE = False
_IN_TURN = threading.local()
"""``depth`` > 0: this thread runs :func:`concurrently`'s calls in turn (a pool thread, or
inside :func:`on_one_core`)."""


def let_idle_blas_threads_sleep() -> None:
    """Have OpenBLAS's idle threads sleep after :data:`IDLE_SPIN` (unless the environment
    says otherwise). It works only before numpy is first imported: the ``aerovib`` command
    calls it first."""
    os.environ.setdefault("OPENBLAS_THREAD_TIMEOUT", IDLE_SPIN)


def one_blas_thread() -> Any:
    """A context in which BLAS and OpenMP run one thread (``threadpool_limits(1)``)."""
    return _controller(len(sys.modules)).limit(limits=1)


@functools.lru_cache(maxsize=1)
def _controller(modules: int) -> Any:
    """The controller of the thread pools loaded now, rebuilt after an import (which may load
    another: scipy's OpenBLAS is not numpy's), else reused: building one inspects every loaded
    library."""
    from threadpoolctl import ThreadpoolController

    return ThreadpoolController()


def keep_to_one_core() -> None:
    """From now on this process runs on one core: one BLAS thread, and :func:`concurrently`
    calls one after the other (a sweep's worker, one of a pool that fills the cores)."""
    global _ONE_CORE
    if not _ONE_CORE:
        _controller(len(sys.modules)).limit(limits=1)  # not undone: the process's setting
        _ONE_CORE = True


@contextlib.contextmanager
def on_one_core() -> Iterator[None]:
    """Inside, this thread's work stays on it: one BLAS thread, :func:`concurrently`'s calls in
    turn (a serial sweep: every point's CPU time is its thread's, as in a worker)."""
    _IN_TURN.depth = getattr(_IN_TURN, "depth", 0) + 1
    try:
        with one_blas_thread():
            yield
    finally:
        _IN_TURN.depth -= 1


def concurrently(*calls: Callable[[], T]) -> list[T]:
    """The results of ``calls``, run side by side on the cores this process may use.

    For calls that spend their time in compiled code that releases the GIL (scipy's
    ``lfilter``, LAPACK). Each must be independent of the others: the results are then the
    same to the bit as when the calls run one after the other, which they do on one core,
    after :func:`keep_to_one_core`, inside :func:`on_one_core`, and inside a call made here
    (no pool waits on itself).
    """
    if len(calls) < 2 or _ONE_CORE or getattr(_IN_TURN, "depth", 0) or available_cores() < 2:
        return [call() for call in calls]
    pending = [_pool().submit(_in_pool, call) for call in calls[1:]]
    return [calls[0](), *(future.result() for future in pending)]


def _in_pool(call: Callable[[], T]) -> T:
    _IN_TURN.depth = 1
    return call()


@functools.lru_cache(maxsize=1)
def available_cores() -> int:
    """The cores this process may run on (its CPU affinity, else the machine's count)."""
    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count() or 1


@functools.lru_cache(maxsize=1)
def _pool() -> ThreadPoolExecutor:
    """The threads beside the caller's, started on first use (a forked child starts its own)."""
    return ThreadPoolExecutor(max_workers=available_cores() - 1, thread_name_prefix="aerovib")


def _forget_pool() -> None:
    available_cores.cache_clear()  # a child may be bound to fewer cores
    _pool.cache_clear()


if hasattr(os, "register_at_fork"):
    os.register_at_fork(after_in_child=_forget_pool)
