"""Imported last by the forkserver of the sweep's workers: freezes what it has imported, and
has the workers collect less often.

:func:`gc.freeze` moves every object the forkserver holds (the modules it preloaded, see
:data:`aerovib.sweeps.backends.PRELOAD`) to the permanent generation, which the collector never
scans. Without it the first full collection in each worker forked from the server walks all
those objects, writing to their pages: copy-on-write page faults in every worker before its
first chunk is done (benchmarks/bench_sweep.py). Python's documentation of ``gc.freeze``
recommends exactly this before ``fork()``.

The workers forked from the server inherit its collector's thresholds:
:func:`aerovib.numerics.collector.collect_less_often`, as in the ``aerovib`` command. With
CPython's, each worker of a new pool ran 125-129 young collections in its first Monte Carlo
sweep (48-64 ms of its 0.24-0.35 s of CPU) and a full one in its second (26-32 ms); with
these, none (``benchmarks/bench_sweep.py``). Only the forkserver imports this module.
"""

import gc

from aerovib.numerics.collector import collect_less_often

gc.freeze()
collect_less_often()
