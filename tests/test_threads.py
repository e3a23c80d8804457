"""The one thread-pool controller behind every ``one_blas_thread``, and the calls run side by side
(aerovib.numerics.threads)."""

import sys

import numpy as np
import pytest
import scipy.linalg  # noqa: F401  # scipy's own OpenBLAS, loaded
from threadpoolctl import threadpool_info, threadpool_limits

from aerovib.numerics import threads


def _blas_threads() -> set[int]:
    return {pool["num_threads"] for pool in threadpool_info() if pool["user_api"] == "blas"}


def test_one_blas_thread_limits_every_loaded_blas_and_restores_it():
    with threadpool_limits(limits=2, user_api="blas"):  # make test runs one thread already
        assert _blas_threads() == {2}
        with threads.one_blas_thread():
            assert _blas_threads() == {1}
            assert np.array_equal(np.ones((50, 50)) @ np.ones(50), np.full(50, 50.0))
        assert _blas_threads() == {2}


def test_the_controller_is_rebuilt_after_an_import_and_reused_otherwise():
    """A controller built before scipy's OpenBLAS was loaded would not limit it: a new
    controller after any import, the same one while nothing new is imported."""
    first = threads._controller(len(sys.modules))
    assert threads._controller(len(sys.modules)) is first
    assert threads._controller(len(sys.modules) + 1) is not first


def test_a_library_loaded_after_the_first_use_is_limited_too():
    """In a fresh interpreter: one_blas_thread used with numpy's OpenBLAS alone, then scipy
    imported (its own OpenBLAS), then one_blas_thread again limits scipy's too."""
    import subprocess

    code = """
import numpy
from threadpoolctl import threadpool_info, threadpool_limits
from aerovib.numerics.threads import one_blas_thread
with one_blas_thread():
    pass
import scipy.linalg
blas = lambda: [p for p in threadpool_info() if p["user_api"] == "blas"]
assert len({p["filepath"] for p in blas()}) >= 2, blas()  # numpy's and scipy's own
with threadpool_limits(limits=2, user_api="blas"):
    with one_blas_thread():
        assert {p["num_threads"] for p in blas()} == {1}, blas()
"""
    subprocess.run([sys.executable, "-c", code], check=True)


@pytest.fixture
def two_cores(monkeypatch):
    """Two cores, and this process not kept to one (a test's in-process Dask worker thread
    may have kept it so, as a sweep's worker does)."""
    monkeypatch.setattr(threads, "available_cores", lambda: 2)
    monkeypatch.setattr(threads, "_ONE_CORE", False)


def _where() -> str:
    import threading

    return threading.current_thread().name


def test_concurrently_runs_the_calls_beside_the_caller_and_keeps_their_order(two_cores):
    first, second, third = threads.concurrently(_where, _where, lambda: 3)
    assert first == _where()
    assert second != first and second.startswith("aerovib")
    assert third == 3


def test_a_call_made_from_a_pool_thread_runs_there_and_does_not_wait_on_the_pool(two_cores):
    """The pool has one thread on 2 cores: a nested call handed to it would wait forever."""

    def nested():
        return threads.concurrently(_where, _where)

    outer, (inner_a, inner_b) = threads.concurrently(_where, nested)
    assert inner_a == inner_b != outer


def test_concurrently_on_one_core_runs_the_calls_in_turn(monkeypatch):
    monkeypatch.setattr(threads, "available_cores", lambda: 1)
    assert set(threads.concurrently(_where, _where)) == {_where()}


def test_inside_on_one_core_this_thread_runs_one_blas_thread_and_its_calls_in_turn(two_cores):
    """A serial sweep's points: their CPU time is their thread's (aerovib.sweeps.run)."""
    import threading

    with threadpool_limits(limits=2, user_api="blas"):
        with threads.on_one_core():
            assert _blas_threads() == {1}
            assert set(threads.concurrently(_where, _where)) == {_where()}
            with threads.on_one_core():  # nested: still in turn, and after the inner one
                pass
            assert set(threads.concurrently(_where, _where)) == {_where()}
            beside = []  # another thread of the program is not held to one core
            other = threading.Thread(
                target=lambda: beside.extend(threads.concurrently(_where, _where))
            )
            other.start()
            other.join()
            assert len(set(beside)) == 2
        assert _blas_threads() == {2}
        assert len(set(threads.concurrently(_where, _where))) == 2


def test_a_serial_sweep_computes_its_points_on_one_core(monkeypatch):
    import contextlib

    import aerovib
    from aerovib.sweeps import run

    entered = []

    @contextlib.contextmanager
    def spy():
        entered.append(True)
        with threads.on_one_core():
            yield

    monkeypatch.setattr(run, "on_one_core", spy)
    model = aerovib.loads(
        '[system]\nkind = "sdof"\nmass = "1 kg"\nstiffness = "100 N/m"\n'
        '[[analysis]]\nkind = "free"\ninitial_displacement = "1 mm"\n',
        source="sweep.toml",
    )
    result = aerovib.sweep(model, {"system.mass": [1.0, 2.0]}, backend="serial")
    assert entered == [True] and result.computed == 2


def test_a_process_kept_to_one_core_runs_one_blas_thread_and_its_calls_in_turn():
    """What a sweep's worker does (aerovib.sweeps.backends), in a fresh interpreter."""
    import subprocess

    code = """
import threading
import scipy.linalg
from threadpoolctl import threadpool_info
from aerovib.numerics import threads
threads.available_cores = lambda: 2
where = lambda: threading.current_thread().name
assert len(set(threads.concurrently(where, where))) == 2
threads.keep_to_one_core()
assert {p["num_threads"] for p in threadpool_info() if p["user_api"] == "blas"} == {1}
assert set(threads.concurrently(where, where)) == {where()}
"""
    subprocess.run([sys.executable, "-c", code], check=True)


def test_the_filters_run_side_by_side_give_the_same_bits(two_cores, monkeypatch):
    """The q and q' rows of an exact discretization, in two threads and in one."""
    import scipy.signal

    from aerovib.numerics import discretize

    lfilter, used = scipy.signal.lfilter, {}

    def spy(*args, **kwargs):
        used.setdefault(limit, set()).add(_where())
        return lfilter(*args, **kwargs)

    monkeypatch.setattr(scipy.signal, "lfilter", spy)
    force = np.sin(np.linspace(0.0, 40.0, 3000)) + 0.1
    rows = {}
    for limit in (10**9, 1):
        monkeypatch.setattr(discretize, "CONCURRENT_FILTERS", limit)
        rows[limit] = discretize.second_order_response([4.0], [0.1], force, 0.01, 0.2, -1.0)
    assert len(used[10**9]) == 1 and len(used[1]) == 2
    assert all(np.array_equal(a, b) for a, b in zip(rows[1], rows[10**9], strict=True))
