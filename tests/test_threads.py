"""The one thread-pool controller behind every ``one_blas_thread`` (aerovib.numerics.threads)."""

import sys

import numpy as np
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
