"""Running a sweep: each point is the model with its parameter values put in, loaded and run.

A point goes through the normal loader (so every rule of a model file applies to it) and
:func:`aerovib.model.loader.run`; a point whose input is invalid or whose analysis fails is
recorded with its error, and the sweep goes on (:mod:`aerovib.sweeps.point`). Points run in
chunks on one of three backends (:mod:`aerovib.sweeps.backends`), which give the same
numbers to the bit (each point is computed alone, with one BLAS thread, from the same
inputs):

- ``serial``: in this process;
- ``processes`` (the default): a :class:`concurrent.futures.ProcessPoolExecutor` on all
  local cores, its workers forked from a forkserver that has imported aerovib once
  (:data:`~aerovib.sweeps.backends.PRELOAD`), so that no worker pays for the imports again,
  and kept for the next sweep;
- ``dask``: a :mod:`dask.distributed` cluster, a ``LocalCluster`` started here (its workers
  forked from the same forkserver, without Dask's sampling profiler, each chunk a call to
  an actor on a worker) or an existing one at a scheduler address (each chunk a task,
  results streaming back as they finish).

Chunks are sized as the sweep goes: a share of the points left, so that the chunks get
smaller towards the end and the workers finish together, of at least 10 ms of work (a
chunk's messages stay a small part of it; 20 ms on a ``LocalCluster``) and at most a
quarter of a second (0.1 s and a second on a cluster at an address, whose tasks cost some
milliseconds each), so that a sweep of cheap points is not swamped by messages and one of
costly points still reports often. What a point costs is learnt from one point per worker
and, on the pools of this machine, from one point computed here (with one BLAS thread, as
in a worker: the same numbers), which answers without the workers' round trip. The next
chunks go out before the records of the last are made, so that no worker waits for them.
A worker that dies loses no point: the backend replaces it and the chunks lost with it go
again. A chunk goes out as arrays (:class:`~aerovib.sweeps.point.PointChunk`) and comes
back as one (:class:`~aerovib.sweeps.point.ChunkResult`); each worker unpickles the model
once per sweep.
The process pool and a Dask ``LocalCluster`` are kept for the next sweep of the process
(:func:`~aerovib.sweeps.backends.close_pools` ends them). Records are written as chunks
arrive, one record per point, each batch atomically (see :mod:`aerovib.sweeps.store`):
``DIR/sweep.jsonl`` (JSON Lines, the default) or ``DIR/records/part-*.parquet`` (``format =
"parquet"``). A sweep stopped by Ctrl-C, a crash or a killed worker loses no finished point.
``resume`` reads the records back (dropping a partial last line), checks that they belong to
the same sweep (the fingerprint in ``DIR/sweep.json``) and computes only the points that are
missing.

A record::

    {"index": 3, "parameters": {"system.mass": 2.0}, "outputs": {"system.natural_frequency_rad_s":
     44.72}, "status": "ok", "error": null}
"""

from __future__ import annotations

import contextlib
import json
import math
import operator
import os
import time
from collections.abc import Callable, Mapping, Sequence
from concurrent.futures import BrokenExecutor
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from .. import __version__
from ..errors import AnalysisError, ModelError, Problem
from ..model.loader import Model
from ..model.sweep import SweepSpec
from ..numerics.collector import only_new_objects
from ..numerics.threads import available_cores, on_one_core
from ..report.output import atomic_write
from ..results import Result, jsonable, value
from .backends import _pool
from .point import PointChunk, PointContext, evaluate, parsed_once
from .store import PARTS, RECORDS, clear, pyarrow_modules, read_records, stored_format, writer

__all__ = [
    "DEFINITION",
    "PARTS",
    "RECORDS",
    "SweepResult",
    "evaluate",
    "read_records",
    "read_table",
    "run_sweep",
]

DEFINITION = "sweep.json"
MAX_CHUNK = 5000
MAX_RESTARTS = 3
"""How often a process pool whose worker died is started again before the sweep stops."""


# -- records on disk ----------------------------------------------------------------------
def _definition(
    model: Model, spec: SweepSpec, data: Mapping[str, Any], form: str
) -> dict[str, Any]:
    return {
        "aerovib_version": __version__,
        "model": {"title": model.title, "source": model.source},
        "fingerprint": spec.fingerprint(data),
        "format": form,
        "sweep": spec.definition(),
    }


def _resume(
    out: Path, model: Model, spec: SweepSpec, data: Mapping[str, Any]
) -> tuple[list[dict], str]:
    """The records already computed for this sweep in ``out`` (checked to be this sweep's),
    and the format to go on in: the records', or the one asked for when there are none."""
    stored, definition_path = stored_format(out), out / DEFINITION
    if stored is None:
        try:  # a sweep stopped before its first records: its format, unless one is asked
            saved = json.loads(definition_path.read_text(encoding="utf-8")).get("format")
        except (OSError, ValueError, AttributeError):
            saved = None
        return [], spec.format or (saved if saved in ("jsonl", "parquet") else "jsonl")
    name = RECORDS if stored == "jsonl" else f"{PARTS}/"
    try:
        saved = json.loads(definition_path.read_text(encoding="utf-8"))
        fingerprint = saved["fingerprint"]
    except (OSError, ValueError, KeyError, TypeError):
        problem = Problem("", f"no readable {DEFINITION} beside {name}: cannot resume")
        raise ModelError(problem, file=str(out)) from None
    if fingerprint != spec.fingerprint(data):
        text = (
            f"{name} holds another sweep (the model or its [sweep] changed): "
            "run without --resume to start again, or choose another --out"
        )
        raise ModelError(text, file=str(out))
    if spec.format is not None and spec.format != stored:
        text = (
            f"{out} holds the {stored} records of this sweep ({name}): resume with "
            f"format = {stored!r}, or run without --resume to start again"
        )
        raise ModelError(Problem("[sweep].format", text))
    kept: dict[int, dict] = {}
    points = spec.points
    records_path = out / (RECORDS if stored == "jsonl" else PARTS)
    for record in read_records(records_path, truncate=True):
        i = record["index"]
        if not 0 <= i < len(points):
            text = f"record of index {i}: the sweep has {len(points)} points"
            raise ModelError(text, file=str(records_path))
        expected = {p: jsonable(v) for p, v in zip(spec.paths, points[i], strict=True)}
        if record.get("parameters") != expected:
            text = f"record of index {i} has other parameter values than the sweep gives"
            raise ModelError(text, file=str(records_path))
        kept.setdefault(i, record)
    return list(kept.values()), stored


def _columns(
    records: Sequence[Mapping[str, Any]], paths: Sequence[str], outputs: Sequence[str]
) -> dict[str, list[Any]]:
    """The table of records as plain lists: index, parameters, outputs, status, error."""
    table: dict[str, list[Any]] = {"index": [r["index"] for r in records]}
    for path in paths:
        table[path] = [r["parameters"].get(path) for r in records]
    for path in outputs:
        name = f"{path} (output)" if path in table else path
        table[name] = [r["outputs"].get(path) for r in records]
    table["status"] = [r["status"] for r in records]
    table["error"] = [r["error"] for r in records]
    return table


def _frame(columns: dict[str, list[Any]]) -> Any:
    """A pandas DataFrame indexed by the points' index (the columns themselves without)."""
    try:
        import pandas as pd
    except ImportError:
        return columns
    return pd.DataFrame(columns).set_index("index")


def read_table(folder: str | os.PathLike[str]) -> Any:
    """The table of the sweep written in ``folder``, as far as it has got.

    Reads ``sweep.json`` (the parameters and outputs) and the records in either format
    (``sweep.jsonl`` or the Parquet parts), during a sweep or after it; the same table as
    :attr:`SweepResult.table`.

    Returns
    -------
    pandas.DataFrame or dict
        One row per recorded point, indexed by the point's index (a dict of columns when
        pandas is not installed).

    Raises
    ------
    ModelError
        No readable ``sweep.json`` in ``folder``, or records that are not sweep records.
    """
    folder = Path(folder)
    try:
        definition = json.loads((folder / DEFINITION).read_text(encoding="utf-8"))["sweep"]
        paths = [p["path"] for p in definition["parameters"]]
        outputs = list(definition["outputs"])
    except (OSError, ValueError, KeyError, TypeError):
        problem = Problem("", f"no readable {DEFINITION}: not the folder of a sweep")
        raise ModelError(problem, file=str(folder)) from None
    records = sorted(read_records(folder), key=lambda r: r["index"])
    return _frame(_columns(records, paths, outputs))


# -- the sweep ------------------------------------------------------------------------------
@dataclass(frozen=True)
class SweepResult(Result):
    """The records of a sweep, its table, summary and plots.

    ``table`` is a pandas DataFrame (when pandas is installed; otherwise the dict of
    columns that ``to_dict()["table"]`` also holds): one row per point, indexed by the
    point's index, with a column per parameter path and per output path, ``status`` and
    ``error``.
    """

    model: Any = value("", "the model swept", table=False)
    spec: Any = value("", "the sweep's parameters, design and outputs", table=False)
    records: list = value("", "one record per point, by index", table=False)
    backend: str = value("", "serial, processes or dask")
    workers: int = value("", "workers the points ran on")
    design: str = value("", "grid, latin_hypercube or random")
    points: int = value("", "points in the sweep")
    succeeded: int = value("", "points whose analyses ran")
    failed_points: int = value("", "points recorded as failed (with their error)")
    computed: int = value("", "points computed in this run (the rest were resumed)")
    elapsed: float = value("s", "wall time of this run")
    cpu_time: float = value("s", "CPU time of the points computed in this run, summed over "
                            "the workers", table=False)  # fmt: skip
    out: Path | None = value("", "the folder of sweep.json and the records", table=False)
    format: str | None = value("", "how the records in out are stored: jsonl or parquet",
                               table=False)  # fmt: skip

    @property
    def failed(self) -> list[dict[str, Any]]:
        """The records of the failed points."""
        return [r for r in self.records if r["status"] != "ok"]

    def column(self, path: str) -> np.ndarray:
        """The values of a parameter or output path over the points (NaN where missing)."""
        where = "parameters" if path in self.spec.paths else "outputs"
        values = [r[where].get(path) for r in self.records]
        if all(
            v is None or (isinstance(v, int | float) and not isinstance(v, bool)) for v in values
        ):
            return np.array([np.nan if v is None else v for v in values], dtype=float)
        return np.array(values, dtype=object)

    def columns(self) -> dict[str, list[Any]]:
        """The table as plain lists: index, parameters, outputs, status, error."""
        return _columns(self.records, self.spec.paths, self.spec.outputs)

    @property
    def table(self) -> Any:
        """A pandas DataFrame of the points (a dict of columns without pandas).

        :func:`read_table` gives the same table from the records on disk.
        """
        return _frame(self.columns())

    def to_dict(self, path: str = "", arrays: dict | None = None) -> dict[str, Any]:
        """The sweep's definition, counts and table (columns), JSON-ready."""
        return {
            "aerovib_version": __version__,
            "model": {"title": self.model.title, "source": self.model.source},
            "sweep": self.spec.definition(),
            "backend": self.backend,
            "workers": self.workers,
            "succeeded": self.succeeded,
            "failed": self.failed_points,
            "table": jsonable(self.columns()),
        }

    def summary(self) -> list[tuple[str, str, str]]:
        """The counts, then one row per numeric output: its range over the points."""
        rows = super().summary()
        for path in self.spec.outputs:
            x = self.column(path)
            if x.dtype != object and np.isfinite(x).any():
                unit = self.spec.output_units.get(path, "")
                lo, hi = np.nanmin(x), np.nanmax(x)
                text = f"{lo:.6g} to {hi:.6g} {unit}".strip() if lo != hi else f"{lo:.6g} {unit}"
                rows.append((path, text.strip(), f"over {np.isfinite(x).sum()} points"))
        return rows

    def figures(self) -> dict[str, Callable[[Any], Any]]:
        """The plots of the report: each output against each parameter (see report)."""
        from .report import sweep_figures

        return sweep_figures(self)

    def plot(self, ax: Any = None) -> Any:
        """The first plot of the report on ``ax``."""
        from ..results import new_axes

        plots = self.figures()
        if not plots:
            raise ValueError("this sweep has nothing to plot (no numeric output varies)")
        return next(iter(plots.values()))(new_axes(ax))

    def write_report(self, out_dir: str | os.PathLike[str] | None = None) -> dict[str, Path]:
        """Write ``report.html`` (and ``figures/*.png``) into ``out_dir`` (default ``out``)."""
        from .report import write_report

        folder = out_dir if out_dir is not None else self.out
        if folder is None:
            raise ValueError("give the folder to write the report into")
        return write_report(self, folder)


def run_sweep(
    model: Model,
    spec: SweepSpec,
    *,
    out: str | os.PathLike[str] | None = None,
    resume: bool = False,
    progress: bool = False,
) -> SweepResult:
    """Compute every point of ``spec`` (those not yet in ``out`` when resuming).

    Parameters
    ----------
    model : Model
        The base model (a loaded model file).
    spec : SweepSpec
        The sweep (its backend, workers and scheduler say where it runs).
    out : path-like, optional
        Folder for ``sweep.json`` and the records (created): ``sweep.jsonl``, or the Parquet
        parts in ``records/`` with ``spec.format = "parquet"``; None keeps the records in
        memory only.
    resume : bool
        Keep the records already in ``out`` and compute only the missing points (in the
        format of those records).
    progress : bool
        Show a progress bar (on stderr) with the rate and the time left.

    Returns
    -------
    SweepResult

    Raises
    ------
    ModelError
        ``resume`` without ``out``, records in ``out`` of another sweep or in another format
        than ``spec.format``, or ``format = "parquet"`` without pyarrow.
    KeyboardInterrupt
        After stopping the workers and closing the records file: every finished point is
        in it.
    """
    import tomllib

    started = time.perf_counter()
    data = tomllib.loads(model.text) if model.text else {}
    data = {k: v for k, v in data.items() if k != "sweep"}
    context = PointContext(
        parsed_once(data, model),
        model.text,
        model.source,
        spec.paths,
        spec.outputs,
        model.allow_paths,
    )
    folder = Path(out) if out is not None else None
    if resume and folder is None:
        raise ModelError(Problem("resume", "needs an output folder (out) to resume from"))
    done: list[dict[str, Any]] = []
    store, form = None, None
    if folder is not None:
        form = spec.format or "jsonl"
        if form == "parquet":
            pyarrow_modules()  # a clear error before anything is written
        folder.mkdir(parents=True, exist_ok=True)
        if resume:
            done, form = _resume(folder, model, spec, data)
        if not done:
            clear(folder, form)
        text = json.dumps(_definition(model, spec, data, form), indent=1, default=str) + "\n"
        atomic_write(folder / DEFINITION, text)
        store = writer(folder, form, spec.paths, spec.outputs)
    finished = {r["index"] for r in done}
    todo = PointChunk.of([(i, p) for i, p in enumerate(spec.points) if i not in finished])

    records = list(done)
    bar = _Bar(spec.size, len(finished), sum(r["status"] != "ok" for r in done), progress)
    pool, workers, cpu = None, pool_workers(spec), 0.0
    try:
        with bar, only_new_objects():
            if todo:
                pool = _pool(spec.backend, context, spec.workers, spec.scheduler)
                workers = pool.workers
                alone = on_one_core() if spec.backend == "serial" else contextlib.nullcontext()
                with alone:
                    cpu = _schedule(pool, todo, records, store, bar)
        if store is not None and len(records) == spec.size:
            store.finish(records)  # every point is in: the store may tidy up (merge parts)
    except BaseException:
        if pool is not None:
            pool.close(cancel=True)
            pool = None
        raise
    finally:
        if pool is not None:
            pool.close()
        if store is not None:
            store.close()
    records.sort(key=operator.itemgetter("index"))
    ok = len(records) - bar.failed
    return SweepResult(
        model=model,
        spec=spec,
        records=records,
        backend=spec.backend,
        workers=workers,
        design=spec.design,
        points=spec.size,
        succeeded=ok,
        failed_points=len(records) - ok,
        computed=len(records) - len(done),
        elapsed=time.perf_counter() - started,
        cpu_time=cpu,
        out=folder,
        format=form,
    )


def pool_workers(spec: SweepSpec) -> int:
    """The workers a sweep runs on (1 for serial; the cores unless ``workers`` is given)."""
    if spec.backend == "serial":
        return 1
    return spec.workers or available_cores()


def _schedule(
    pool: Any,
    todo: PointChunk,
    records: list[dict[str, Any]],
    store: Any,
    bar: _Bar,
) -> float:
    """Keep two chunks per worker in flight, each a share of the points left (so the
    chunks shrink towards the end), of at least ``pool.least`` and at most ``pool.target``
    seconds of work (``LEAST_SECONDS``, ``TARGET_SECONDS`` and the Dask ones of the
    backends), starting with one point per worker, and one here where ``pool.here``, to
    learn what a point costs; write each batch to ``store`` once the next chunks have gone
    out, and every batch that has arrived when the sweep stops; after a worker died, send
    again the chunks lost with it (``pool.restart``). Returns the CPU seconds the chunks
    took (in the workers, and here)."""
    window = 1 if pool.name == "serial" else 2 * pool.workers
    in_flight: dict[Any, PointChunk] = {}
    finished: list[tuple[PointChunk, Any]] = []  # arrived, not yet recorded
    per_point, taken, restarts, since_start, cpu = None, 0, 0, 0, 0.0
    spent = counted = 0.0

    def take(n: int) -> PointChunk:
        nonlocal taken
        chunk = todo[taken : taken + n]
        taken += len(chunk)
        return chunk

    def size() -> int:
        """The next chunk's points: a share of what is left, so that the chunks get smaller
        towards the end and the workers end together, but at least ``least`` (a chunk's
        messages are then a small part of it) and at most ``most`` (progress is written
        often); one until a point's cost is known."""
        if per_point is None:
            return 1
        # pool.target and pool.least seconds of work, in points
        most = min(MAX_CHUNK, max(1, int(pool.target / max(per_point, 1e-9))))
        least = min(most, max(1, int(pool.least / max(per_point, 1e-9))))
        return min(most, max(least, math.ceil((len(todo) - taken) / window)))

    def learn(chunk: PointChunk, result: Any) -> None:
        """Learn from a finished chunk what a point costs (before its records are made)."""
        nonlocal cpu, spent, counted, per_point
        cpu += result.cpu
        finished.append((chunk, result))
        # weighted by the points of each chunk (a chunk of one point, the first in a
        # worker, weighs little) and leaning to the latest
        spent, counted = 0.5 * spent + result.seconds, 0.5 * counted + len(chunk)
        per_point = spent / counted

    def record() -> None:
        """Make and write the records of the finished chunks."""
        while finished:
            chunk, result = finished.pop(0)
            batch = result.records(chunk)
            if store is not None:
                store.append(batch)
            records.extend(batch)
            bar.advance(len(batch), len(result.errors))

    try:
        while True:
            # one point per worker until the first comes back with its cost, then full
            # chunks; the next chunks go out before the records of the last are made, so
            # that no worker waits for them
            limit = window if per_point is not None else pool.workers
            while len(in_flight) < limit and (chunk := take(size())):
                in_flight[pool.submit(chunk)] = chunk
            record()
            if per_point is None and pool.here and (chunk := take(1)):
                # and one point here meanwhile: its cost sizes the next chunks without
                # waiting for the workers' (while they start, or a round trip); the same
                # numbers
                with on_one_core():
                    learn(chunk, pool.compute_here(chunk))
                continue
            if not in_flight:
                return cpu
            lost: list[PointChunk] = []
            for future, result, error in pool.collect(in_flight):
                chunk = in_flight.pop(future)
                if isinstance(error, BrokenExecutor):  # a worker died with it
                    lost.append(chunk)
                    continue
                if error is not None:  # the cluster, not a point: points catch their own
                    raise AnalysisError(
                        f"the {pool.name} backend lost a chunk of {len(chunk)} points "
                        f"({type(error).__name__}: {error}); the finished points are "
                        "recorded and resume computes the rest"
                    ) from error
                since_start += 1
                learn(chunk, result)
            if not lost:
                continue
            # a worker died: the chunks in flight on it are lost too
            if since_start == 0:
                raise AnalysisError(NO_START)
            restarts += 1
            if restarts > MAX_RESTARTS:
                lost += list(in_flight.values())
                n = sum(len(c) for c in lost)
                raise AnalysisError(
                    f"worker processes died {restarts} times; {n} points in flight were "
                    "not computed (resume computes them)"
                )
            lost += pool.restart(in_flight)
            since_start = 0
            for chunk in lost:
                in_flight[pool.submit(chunk)] = chunk
    finally:
        record()  # a sweep stopped by an error or Ctrl-C keeps every finished point


NO_START = (
    "the worker processes stopped before finishing a point (their messages are above). "
    "A Python script that runs a sweep on processes must guard its top level with "
    "`if __name__ == '__main__':`, since each worker imports it again; or use backend = 'serial'"
)


@dataclass
class _Bar:
    """A rich progress bar on stderr (rate and time left), or nothing."""

    total: int
    completed: int
    failed: int
    show: bool
    _progress: Any = field(default=None, repr=False)
    _task: Any = field(default=None, repr=False)

    def __enter__(self) -> _Bar:
        if self.show:
            from rich.console import Console
            from rich.progress import (
                BarColumn,
                MofNCompleteColumn,
                Progress,
                ProgressColumn,
                TextColumn,
                TimeElapsedColumn,
                TimeRemainingColumn,
            )
            from rich.text import Text

            class Rate(ProgressColumn):
                def render(self, task: Any) -> Text:
                    rate = task.finished_speed or task.speed
                    return Text(f"{rate:,.1f} points/s" if rate else "- points/s")

            self._progress = Progress(
                TextColumn("sweep"),
                BarColumn(),
                MofNCompleteColumn(),
                Rate(),
                TimeElapsedColumn(),
                TextColumn("left"),
                TimeRemainingColumn(),
                TextColumn("{task.fields[failed]} failed"),
                console=Console(stderr=True),
            )
            self._progress.start()
            self._task = self._progress.add_task(
                "sweep", total=self.total, completed=self.completed, failed=self.failed
            )
        return self

    def advance(self, n: int, failed: int) -> None:
        self.failed += failed
        if self._progress is not None:
            self._progress.update(self._task, advance=n, failed=self.failed)

    def __exit__(self, *exc: object) -> None:
        if self._progress is not None:
            self._progress.stop()
