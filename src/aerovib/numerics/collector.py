"""The garbage collector kept to the objects that can be garbage.

CPython's cyclic collector runs a young collection every 700 new container objects, and a
full one, over every object in the process, once the objects that survived young
collections reach a quarter of the old ones. Importing numpy, scipy, pydantic and
matplotlib makes some 10^5 objects that live as long as the process, and a sweep keeps a
record per point: both set off full collections that walk the whole heap and find nothing.

- :func:`collect_less_often`: the ``aerovib`` command and its figure process, short-lived
  processes that import much and keep what they import, start a young collection every
  100,000 new objects (:data:`YOUNG_OBJECTS`). The collector's CPU in ``aerovib check`` on
  an sdof model went from 47 ms to 4 ms (while aerovib itself imports, before it is set),
  in ``aerovib run`` on it from 131-165 ms (two full collections) to 46-60 ms (one young
  one), of 0.5 and 1.6-1.8 s in all (``benchmarks/bench_startup.py``); in ``aerovib run``
  on the 1e6-DOF chain from 82 ms to 4 ms.
- the workers of a sweep's process pool and Dask ``LocalCluster`` collect less often too
  (:mod:`aerovib.sweeps._preloaded`): each worker of a new pool ran 125-129 young
  collections in its first 10,000-point Monte Carlo, 48-64 ms of its 0.24-0.35 s of CPU, and
  none with it.
- :func:`only_new_objects`: while a sweep runs, the objects that existed before it are
  moved out of the collector's way (:func:`gc.freeze`) and given back at the end. A
  10,000-point Monte Carlo set off one full collection of about 80,000 objects: 60-80 ms of
  its 0.5-0.7 s on ``serial``, and 110-590 ms on ``processes``, where the workers fill both
  cores and wait for the chunks that the sweep's process gives out
  (``benchmarks/bench_sweep.py``).

Either way the garbage made meanwhile is collected: later (at most :data:`YOUNG_OBJECTS`
objects of it), or as before.
"""

from __future__ import annotations

import contextlib
import gc
from collections.abc import Iterator

YOUNG_OBJECTS = 100_000
"""New container objects between two young collections in a process of the ``aerovib``
command (CPython's default: 700). Unreachable cycles among them wait at most that long:
some megabytes."""


def collect_less_often() -> None:
    """Let :data:`YOUNG_OBJECTS` new objects come between young collections, in this process.

    For the ``aerovib`` command's own processes and a sweep's workers, not for a library's
    caller: the older generations' thresholds stay CPython's.
    """
    _, older, oldest = gc.get_threshold()
    gc.set_threshold(YOUNG_OBJECTS, older, oldest)


@contextlib.contextmanager
def only_new_objects() -> Iterator[None]:
    """Let the collector walk only the objects made from now on, until the end.

    What existed before is frozen (:func:`gc.freeze`) and given back at the end
    (:func:`gc.unfreeze`); nothing is done where something else froze objects already (a
    pre-fork server, a sweep in another thread): theirs to give back.
    """
    if gc.get_freeze_count():
        yield
        return
    gc.freeze()
    try:
        yield
    finally:
        gc.unfreeze()
