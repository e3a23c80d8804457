"""`make bench`: each benchmarks/bench_*.py task timed against the baseline a user would write.

Each module has ``run(quick: bool) -> list[Row]``; a row times aerovib and its baseline in the
same run and reports the ratio and the accuracy. ``python benchmarks/run.py [--quick] [NAME ...]``.
Benchmarks are not tests: nothing here asserts a time.

``--quick`` runs every benchmark at reduced sizes (each module's own ``quick`` sizes, every row
still measured). The whole run should take under 10 minutes on 2 quiet cores, ``--quick``
under 2 minutes (:data:`BUDGET`); the last lines give each benchmark's wall time, its CPU
time and the total against that budget.
"""

from __future__ import annotations

import argparse
import importlib.util
import logging
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

HERE = Path(__file__).resolve().parent
BUDGET = {False: 600.0, True: 120.0}
"""The wall time [s] a whole ``make bench`` (False) and ``--quick`` (True) should take."""


@dataclass
class Row:
    """One task: aerovib's time, the baseline's time, their ratio and an accuracy note."""

    task: str
    aerovib_s: float
    baseline: str
    baseline_s: float
    accuracy: str = ""

    @property
    def speedup(self) -> float:
        return self.baseline_s / self.aerovib_s if self.aerovib_s > 0 else float("inf")


def best_of(
    function: Callable[[], object], repeat: int = 3, within: float | None = None
) -> tuple[float, object]:
    """The shortest wall time of ``repeat`` calls, and that call's value; with ``within``,
    the calls after the first only while they all take under ``within`` seconds."""

    def wall() -> tuple[float, object]:
        start = time.perf_counter()
        value = function()
        return time.perf_counter() - start, value

    return least_of(wall, repeat, within)


def least_of(
    measure: Callable[[], tuple[float, object]], repeat: int = 3, within: float | None = None
) -> tuple[float, object]:
    """The least of the seconds that ``measure()`` returns with a value (a time it measures
    itself), repeated as :func:`best_of` repeats; and the value of that run (what it reports
    beside the time, the CPU a sweep's points took say, is then of the same run)."""
    best, spent, value = float("inf"), 0.0, None
    for run in range(repeat):
        if run and within is not None and spent + best >= within:
            break
        seconds, result = measure()
        if seconds < best:
            best, value = seconds, result
        spent += seconds
    return best, value


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("names", nargs="*", help="bench_<name>.py modules to run (default: all)")
    parser.add_argument("--quick", action="store_true", help="smaller sizes, for a smoke run")
    args = parser.parse_args(argv)
    sys.path.insert(0, str(HERE))
    # warnings to stderr, as with no logging configured; and no basicConfig from the first
    # baseline that logs through the logging module's functions (PanelAero's), after which
    # every library's INFO records printed (Dask's, in the sweep rows)
    logging.getLogger().addHandler(logging.lastResort)
    from rich.console import Console
    from rich.table import Table
    from threadpoolctl import threadpool_info

    console = Console(width=None if sys.stdout.isatty() else 160)
    blas = {(i["internal_api"], i.get("num_threads")) for i in threadpool_info()}
    console.print(f"BLAS: {sorted(blas)}")
    table = Table("task", "aerovib [s]", "baseline", "baseline [s]", "speed-up", "accuracy")
    spent: dict[str, tuple[float, float]] = {}
    for path in sorted(HERE.glob("bench_*.py")):
        name = path.stem.removeprefix("bench_")
        if args.names and name not in args.names:
            continue
        spec = importlib.util.spec_from_file_location(path.stem, path)
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
        with console.status(f"benchmark {name}"):
            start, cpu = time.perf_counter(), _cpu_seconds()
            rows = module.run(quick=args.quick)
            spent[name] = (time.perf_counter() - start, _cpu_seconds() - cpu)
        for r in rows:
            table.add_row(
                r.task,
                f"{r.aerovib_s:.4g}",
                r.baseline,
                f"{r.baseline_s:.4g}",
                f"{r.speedup:.1f}x",
                r.accuracy,
            )
    console.print(table)
    for name, (wall, cpu) in spent.items():
        console.print(f"{name}: {wall:.1f} s wall, {cpu:.1f} s CPU (this process and its children)")
    total, budget = sum(wall for wall, _ in spent.values()), BUDGET[args.quick]
    verdict = "within" if total <= budget else "OVER"
    console.print(f"total {total:.1f} s wall: {verdict} the {budget:.0f} s budget")
    return 0


def _cpu_seconds() -> float:
    """CPU time [s] of this process and of its finished children (the benchmarks' processes)."""
    import resource

    own = resource.getrusage(resource.RUSAGE_SELF)
    children = resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime


if __name__ == "__main__":
    sys.exit(main())
