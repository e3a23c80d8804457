"""Sweeps at scale: serial against local processes and a two-worker Dask LocalCluster.

Two studies, the shipped examples, each run on the three backends in this one run:

- ``examples/typical_section_flutter_map.toml``, a flutter map of the typical section
  (Hodges & Pierce's, p-k with Theodorsen's function): 117 points over x_theta and mu (20
  with ``--quick``), about 0.1 s each: the parallel backends should approach the number of
  workers;
- ``examples/monte_carlo_natural_frequency.toml``, a Monte Carlo of an sdof system with a
  lognormal stiffness: 10,000 samples (1,000 with ``--quick``) of well under 0.1 ms each,
  where the per-point overhead (validating each point's values, making its record) and the
  messages of the chunks are what is measured.

Goals on 2 cores: ``processes`` at least 1.7x faster than ``serial`` on both, Dask's time
at most 1.2x that of ``processes``; each row says whether it met its goal. Every sweep row
also gives the CPU time its points took in the workers (per point and in all,
``SweepResult.cpu_time``): on a loaded machine the wall-clock speed-ups are noisy, the CPU
time per point much less so.

The serial sweep and each parallel one are timed in :data:`ROUNDS` rounds, each of serial,
processes and Dask back to back, in that order and then in the reverse one, and each
parallel ratio is the median of the rounds' own (every round's is printed beside it; the
serial row against the plain loop takes the shortest serial sweep): this VM's
speed moves by a quarter from minute to minute (the flutter map's serial sweep took 10.7 to
16.1 s in four runs in one process; the same flutter point took 72 to 119 ms of CPU in a
worker within ten minutes on an otherwise idle machine, 82 to 129 ms in another hour), so
that two sweeps timed a minute apart compare the minutes as much as the backends. One round
let a slow minute on one side decide a ratio (2.6x and 2.9x for processes on the flutter map
in two runs, 1.73-1.9x alternating by hand), and so did each side's shortest of three
rounds: Dask's flutter map at 1.30x and 1.33x the time of processes in two runs (105-112 ms
of CPU per point against 82-89 ms: the points, not the messages), where six rounds back to
back gave 0.88-1.13x, median 1.05x. The order is reversed every other round, so that a
steady drift of the machine's speed favours neither side.

Each parallel row is timed against the serial sweep (speed-up) and checked against it record
by record (bit-identical), and gives the fixed cost any sweep pays on the kept pool,
whatever its points (a two-point sweep timed after the study: sending the model, the
first point per worker, the last results); the Dask row also gives its ratio to processes
with each one's fixed cost taken off, which is what a longer sweep tends to. A process
pool and a Dask LocalCluster are kept between the sweeps of one process
(``aerovib.sweeps.close_pools`` ends them): the row's sweep runs on the workers that a
two-point sweep, timed just before on a fresh pool, has started; its note
gives that start-up and the workers' time per point beyond the serial work,
``(workers x t - t_serial) / points``. The serial rows are timed against a plain
Python loop over the same points that calls the analysis directly (no model file, no
validation, no records): the difference per point is what the sweep machinery costs. The
"ceiling" rows run that plain loop in two interpreters at once, each on half the points:
the speed-up two workers can reach on this machine as loaded at the time, against which
each parallel row's speed-up is also given (as a percentage of it).

The first rows time the start-up in a fresh interpreter, as ``aerovib sweep`` pays it: the
processes' forkserver imports aerovib once (the loader, numpy, pydantic and the modules of
the swept model's kinds), the Dask LocalCluster starts a scheduler and forks its workers
from that same server. Later sweeps in one process reuse the forkserver (and the
kept pool), so the study rows start warm. Every note carries the 1-minute load average of
the machine when the row started: other work on the machine slows the parallel rows first.

Figures measured once on 2 cores, moved here from comments in ``aerovib.sweeps``: a chunk
as a task costs Dask about 10 ms of CPU in its event loops (the 10,000-point Monte Carlo,
ten sweeps on a kept cluster, CPU per sweep from ``/proc``: 6.7 chunks, 40 ms in the sweep's
event-loop thread (client, scheduler and nannies), 13-15 ms in each worker's; its main
thread 52 ms), against 0.6 ms on processes (17.4 chunks, 10 ms in the executor's threads;
main thread 47 ms), hence the larger chunks on a cluster at an address. On a
``LocalCluster`` started here each chunk is a call to an actor on its worker, which the
scheduler does not see: 1.9-2.1 ms of CPU beyond its work against 8.0-9.5 ms for a task, a
round trip of 3.3 ms against 16-17 ms (5-ms chunks, two workers); with tasks, chunks of
0.1 to 1 s and no one-point probes, Dask's Monte Carlo took 1.215x the time of processes
(median of eight rounds back to back; 1.26x and 1.38x in two runs of this benchmark), with
actors, chunks of 0.02 to 0.25 s and probes 1.08x (eight rounds; 1.07x and 1.09x in two
runs of this benchmark, the flutter map 1.05x in both) (and Dask
walked a chunk given as a list of point tuples value by value for futures, about a fifth of
a second of the sweep's CPU on the 10,000-point Monte Carlo, before the points went as
arrays); a Monte Carlo point cost 189 us of CPU through the loader and 75 us through the
validated base model, against 47 us for the plain loop (one process, ``time.process_time``,
on the loaded machine); the forkserver's preload took about 2 s when it imported every
analysis of the registry (1.3 s of CPU on the loaded machine, against 0.43 s for the modules
of an sdof model and 1.0 s for those of the typical section's flutter, which it now imports
instead), and each spawned Dask worker would pay about 3 s of imports before its first
chunk; without ``gc.freeze`` in the forkserver, each worker's first full collection makes
about 10,000 copy-on-write page faults and takes about 0.25 s.

Dask's work stealing, off on the LocalCluster a sweep starts (``QUIET_DASK`` in
``aerovib.sweeps.backends``): the 10,000-point Monte Carlo on a kept two-worker cluster,
alternating with ``processes`` in one script on the loaded machine (load 5), took 1.22-2.54 s
(median of six 1.7 s) with stealing and 1.13-1.63 s (median 1.2 s) without, ``processes``
0.90-1.31 s (median 1.2 s); smaller Dask chunks (0.5 s or 0.25 s of work at most, against
1 s) were slower at load 7 (medians 2.98 and 3.07 s against 2.73 s, ``processes`` 2.52 s).
"""

import math
import os
import subprocess
import sys
from pathlib import Path
from typing import NamedTuple

from run import Row, best_of, least_of

import aerovib
from aerovib.aero import TypicalSection, flutter_analysis
from aerovib.sweeps import close_pools, spec_of

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
FLUTTER = EXAMPLES / "typical_section_flutter_map.toml"  # 13 x 9 = 117 points
MONTE_CARLO = EXAMPLES / "monte_carlo_natural_frequency.toml"  # 10,000 samples
QUICK = {  # the same studies, smaller: 4 x 5 = 20 points, 1,000 samples
    FLUTTER: (("num = 13", "num = 4"), ("num = 9", "num = 5")),
    MONTE_CARLO: (("samples = 10000", "samples = 1000"),),
}
GOALS = {"processes": 1.7}
"""The least speed-up of ``processes`` over ``serial`` on 2 cores; Dask within 20 % of
``processes`` (its time at most 1.2 times theirs)."""


def study_model(path: Path, quick: bool) -> tuple[str, object]:
    """The example's text (reduced with ``quick``) and its model."""
    text = path.read_text(encoding="utf-8")
    for old, new in QUICK[path] if quick else ():
        assert old in text, (path, old)
        text = text.replace(old, new)
    return text, aerovib.loads(text, source=path.name)


WORKERS = 2
PARALLEL = ("processes", "dask")

# the start-up of a backend in a fresh interpreter: a two-point sweep, timed inside it
COLD = """
import time, aerovib
model = aerovib.loads('''{model}''', source="cold.toml")
if __name__ == "__main__":
    start = time.perf_counter()
    aerovib.sweep(model, {{"system.mass": [9.0, 11.0]}}, backend="{backend}", workers={workers})
    print(time.perf_counter() - start)
"""


# the machine's own ceiling: the plain loop in WORKERS independent interpreters at once, each
# on its share of the points; each says "ready" once imported and warm, and all start when
# told "go" (so that a slow import on a loaded machine is not counted)
CEILING = """
import gc, sys, time
sys.path.insert(0, {here!r})
import bench_sweep
points = {points!r}
bench_sweep.{loop}(points[:3])  # warm, and the imports out of the collector's way
gc.collect()
gc.freeze()
print("ready", flush=True)
sys.stdin.readline()
start = time.time()
bench_sweep.{loop}(points)
print(start, time.time(), flush=True)
"""


def flutter_loop(points):
    """The baseline: the analysis called directly for each point, results in a list."""
    out = []
    for x, mu in points:
        s = TypicalSection(
            semichord=0.5, a=-0.2, x_theta=x, mu=mu, r2=0.24, sigma=0.4,
            omega_theta=2 * math.pi * 10,
        )  # fmt: skip
        r = flutter_analysis(s, speed_max=250.0)
        out.append((r.flutter_speed, r.flutter_frequency_hz))
    return out


def sdof_loop(points):
    out = []
    for (k,) in points:
        p = aerovib.SDOF(mass=10.0, stiffness=k, damping_ratio=0.02).properties()
        out.append((p.natural_frequency_rad_s, p.natural_frequency_hz, p.static_deflection))
    return out


REPEAT_WITHIN = 3.0
"""Seconds of repeats a timing may take: a sweep shorter than that runs again, up to
:data:`REPEATS` times, and its shortest run counts (the same rule on every side). A
sub-second sweep timed once moves by 15 % from run to run on a quiet machine (the 10,000-point
Monte Carlo on processes: 0.408-0.484 s in five runs, against serial 0.750-0.765 s)."""
REPEATS = 5
ROUNDS = 5
"""Rounds of serial, processes and Dask back to back (in turn forwards and backwards); each
ratio is the median of the rounds' (module docstring)."""


def timed(function, repeat: bool = True):
    """The shortest wall time of ``function()``: once, or up to :data:`REPEATS` times while
    the runs take under :data:`REPEAT_WITHIN` seconds in all (``repeat``); and that run's
    value."""
    return best_of(function, REPEATS if repeat else 1, within=REPEAT_WITHIN)


def cpu(result) -> str:
    """The CPU time the points took in the workers, per point and in all."""
    per_point = result.cpu_time / max(result.computed, 1) * 1e3
    return f"CPU {per_point:.3g} ms/point, {result.cpu_time:.3g} s in all"


def load() -> str:
    return f"load {os.getloadavg()[0]:.1f}"


def ceiling(loop, points) -> float:
    """Seconds for the plain loop over ``points`` split over WORKERS interpreters at once
    (the shortest of repeats, as :func:`timed` gives)."""
    return least_of(lambda: (_ceiling_once(loop, points), None), REPEATS, REPEAT_WITHIN)[0]


def _ceiling_once(loop, points) -> float:
    import tempfile
    from pathlib import Path

    here = str(Path(__file__).resolve().parent)
    with tempfile.TemporaryDirectory() as folder:
        children = []
        for k in range(WORKERS):
            script = Path(folder) / f"ceiling_{k}.py"
            share = points[k::WORKERS]
            script.write_text(CEILING.format(here=here, points=share, loop=loop.__name__))
            children.append(subprocess.Popen(
                [sys.executable, "-W", "ignore", str(script)],
                stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True,
            ))  # fmt: skip
        for child in children:  # every interpreter imported and warm
            assert child.stdout.readline().strip() == "ready"
        for child in children:
            child.stdin.write("go\n")
            child.stdin.flush()
        spans = [tuple(map(float, child.communicate()[0].split()[-2:])) for child in children]
    return max(end for _, end in spans) - min(start for start, _ in spans)


def cold_start_rows(model_text: str) -> list[Row]:
    """The start-up of each backend in a fresh interpreter, against serial there."""
    import tempfile
    from pathlib import Path

    seconds = {}
    with tempfile.TemporaryDirectory() as folder:
        for backend in ("serial", *PARALLEL):
            script = Path(folder) / f"cold_{backend}.py"
            script.write_text(COLD.format(model=model_text, backend=backend, workers=WORKERS))
            note = load()
            done = subprocess.run(
                [sys.executable, "-W", "ignore", str(script)],
                capture_output=True, text=True, check=True, cwd=folder,
            )  # fmt: skip
            seconds[backend] = (float(done.stdout.split()[-1]), note)
    rows = []
    for backend in PARALLEL:
        t, note = seconds[backend]
        rows.append(
            Row(
                f"start-up, fresh interpreter: {backend}, {WORKERS} workers (2-point sweep)",
                t,
                "serial, 2-point sweep",
                seconds["serial"][0],
                f"{t:.2f} s before the first point; {note}",
            )
        )
    return rows


def two_points(model, spec, backend):
    """A two-point sweep of ``model`` on ``backend``: the time is the start-up and close."""
    if spec.design == "grid":
        first = spec.points[0][0]
        return aerovib.sweep(model, {spec.paths[0]: [first, first]}, backend=backend,
                             workers=WORKERS)  # fmt: skip
    return aerovib.sweep(model, backend=backend, workers=WORKERS, samples=2)


class Timing(NamedTuple):
    """One side's sweep in a round: its time and result, the load when it started, and for a
    parallel one the start-up of a fresh pool and the fixed cost of a sweep on it."""

    seconds: float
    result: object
    note: str
    start: float | None = None
    fixed: float | None = None


def study(name, model, loop, baseline_share=1.0):
    """Rows for one study: serial against the plain loop, then processes and Dask."""
    spec = spec_of(model)
    spec_points = spec.points
    n = len(spec_points)

    def on(backend):  # the study's sweep (serial has no workers to give)
        return aerovib.sweep(model, backend=backend, workers=WORKERS)

    # the baseline on every k-th point (it is the slow reference for big studies), k prime
    # to the grid's sizes so that the share samples every value of every parameter
    k = max(1, round(1 / baseline_share))
    while any(math.gcd(k, size) > 1 for size in spec.shape or ()) and k > 1:
        k += 1
    share = spec_points[::k]
    t_loop, _ = timed(lambda: loop(share))
    t_loop *= n / len(share)
    note_ceiling = load()
    t_ceiling = ceiling(loop, share) * n / len(share)
    best = t_loop / t_ceiling

    def parallel(backend):
        # the start-up of a fresh pool or cluster (this process's forkserver is warm); the
        # sweep then runs on it, kept; then what any sweep pays on the kept pool, whatever
        # its points: a two-point sweep
        close_pools()
        t_start, _ = timed(lambda: two_points(model, spec, backend), repeat=False)
        note = load()
        t, result = timed(lambda: on(backend))
        t_fixed, _ = timed(lambda: two_points(model, spec, backend))
        return Timing(t, result, note, t_start, t_fixed)

    def measure(side):
        if side != "serial":
            return parallel(side)
        note = load()
        return Timing(*timed(lambda: on("serial")), note)

    # ROUNDS rounds of the three back to back, forwards and backwards (module docstring)
    sides = ("serial", *PARALLEL)
    rounds = [
        {side: measure(side) for side in (sides if r % 2 == 0 else sides[::-1])}
        for r in range(ROUNDS)
    ]
    t_serial, serial, note_serial, _, _ = min((r["serial"] for r in rounds), key=lambda m: m[0])
    # each round's speed-up of processes over its own serial sweep, and Dask's time over
    # the processes sweep beside it
    ratios = {
        "processes": [r["serial"].seconds / r["processes"].seconds for r in rounds],
        "dask": [r["dask"].seconds / r["processes"].seconds for r in rounds],
    }
    overhead = (t_serial - t_loop) / n * 1e6
    rows = [
        Row(
            f"{name}: {n:,} points, serial sweep",
            t_serial,
            "plain loop calling the analysis",
            t_loop,
            f"{overhead:+.0f} us/point for loading, validating, recording; {cpu(serial)}; "
            f"{note_serial}; shortest of {ROUNDS} rounds",
        ),
        Row(
            f"{name}: the machine's ceiling, plain loop in {WORKERS} interpreters at once",
            t_ceiling,
            "plain loop, one interpreter",
            t_loop,
            f"the most {WORKERS} workers can give here now; {note_ceiling}",
        ),
    ]
    for backend in PARALLEL:
        ratio = ratios[backend]  # the row is the round of the median
        median = sorted(range(ROUNDS), key=ratio.__getitem__)[ROUNDS // 2]
        here = rounds[median]
        t, result, note, t_start, t_fixed = here[backend]
        t_round = here["serial"].seconds
        each = ", ".join(f"{x:.2f}" for x in ratio)
        if backend == "processes":
            goal = GOALS["processes"]
            verdict = (
                f"goal >= {goal:g}x: {'met' if ratio[median] >= goal else 'NOT met'} "
                f"(the median of {ROUNDS} rounds, each against its own serial sweep: {each})"
            )
        else:
            processes = here["processes"]
            points_ratio = (t - t_fixed) / max(processes.seconds - processes.fixed, 1e-9)
            verdict = (
                f"{ratio[median]:.2f}x the time of processes (goal <= 1.2x): "
                + ("met" if ratio[median] <= 1.2 else "NOT met")
                + f" (the median of {ROUNDS} rounds, each against the processes sweep "
                f"beside it: {each}); {points_ratio:.2f}x less each one's fixed cost per sweep"
            )
        same = result.records == serial.records
        beyond = (WORKERS * t - t_round) / n * 1e6
        rows.append(
            Row(
                f"{name}: {backend}, {WORKERS} workers",
                t,
                "the serial sweep of its round",
                t_round,
                f"{verdict}; {'bit-identical' if same else 'DIFFERENT'} to serial; "
                f"{t_round / t / best:.0%} of the ceiling's speed-up; start-up {t_start:.2f} s "
                f"(paid once: the pool is kept); fixed cost per sweep on the kept pool "
                f"{t_fixed:.3f} s (a two-point sweep); "
                f"{beyond:+.0f} us/point beyond the serial work; "
                f"{cpu(result)}; {note}",
            )
        )
    return rows


def run(quick: bool = False) -> list[Row]:
    _, flutter = study_model(FLUTTER, quick)
    mc_text, mc = study_model(MONTE_CARLO, quick)
    rows = [] if quick else cold_start_rows(mc_text.split("[sweep]")[0])
    # this process's forkserver imports aerovib now, with the flutter's modules (the sdof
    # ones the workers import on first use)
    two_points(flutter, spec_of(flutter), "processes")
    rows += study("flutter map", flutter, flutter_loop, baseline_share=1.0 if quick else 0.2)
    rows += study("sdof Monte Carlo", mc, sdof_loop)
    close_pools()
    return rows


if __name__ == "__main__":  # the guard the processes backend needs in a script
    for row in run(quick=True):
        print(row)
