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
"""

from __future__ import annotations

import functools
import sys
from typing import Any

__all__ = ["one_blas_thread"]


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
