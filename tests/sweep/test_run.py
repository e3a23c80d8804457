"""Running sweeps: every backend, the same numbers to the bit, failures recorded, resume.

The reference values are closed forms: w_n = sqrt(k / m) (Rao, Mechanical Vibrations, 6th
ed., section 2.2) and the steady amplitude F0/k / sqrt((1 - r^2)^2 + (2 zeta r)^2) (Rao eq.
3.30); the flutter points are compared between backends, not with a book.
"""

import json
import math
import sys

import numpy as np
import pytest

import aerovib
from aerovib import ModelError
from aerovib.sweeps import read_records
from aerovib.sweeps.point import extract, substitute
from aerovib.sweeps.run import DEFINITION, RECORDS

SDOF = """
[model]
title = "machine"
reference = "Rao 3.4"
[system]
kind = "sdof"
mass = "10 kg"
stiffness = "4 kN/m"
damping_ratio = 0.1
[[analysis]]
kind = "harmonic"
force_amplitude = "10 N"
frequency = "20 rad/s"
"""

# a p-method flutter sweep: eigenvalues, tracking and root finding, cheap per point; the
# last x_theta breaks r2 > x_theta^2, so those points fail validation
SECTION = """
[model]
title = "section"
[system]
kind = "typical_section"
semichord = "0.5 m"
a = -0.2
x_theta = 0.1
mu = 20
r2 = 0.24
sigma = 0.4
omega_theta = "10 Hz"
[[analysis]]
kind = "flutter"
method = "p"
aerodynamics = "quasi_steady"
speed_max = "80 m/s"
points = 41
[sweep]
outputs = ["analysis.0.flutter_speed", "analysis.0.flutter_frequency_rad_s",
           "analysis.0.damping.max", "system.natural_frequencies_rad_s.1"]
[[sweep.parameter]]
path = "system.mu"
values = [10, 20, 40]
[[sweep.parameter]]
path = "system.x_theta"
values = [0.05, 0.1, 0.6]
"""


@pytest.fixture(scope="module")
def section():
    return aerovib.loads(SECTION, source="section.toml")


@pytest.fixture(scope="module")
def serial(section):
    return aerovib.sweep(section, backend="serial")


def test_points_are_the_closed_forms_and_failures_are_recorded():
    model = aerovib.loads(SDOF, source="machine.toml")
    r = aerovib.sweep(
        model,
        {"system.mass": ["10 kg", "-1 kg", "40 kg"], "analysis.0.frequency": ["10 rad/s", "1 Hz"]},
        ["analysis.0.amplitude", "system.natural_frequency_rad_s"],
        backend="serial",
    )
    assert r.points == 6 and r.succeeded == 4 and r.failed_points == 2
    assert [x["index"] for x in r.records] == list(range(6))
    for rec in r.records:
        m, w = rec["parameters"]["system.mass"], rec["parameters"]["analysis.0.frequency"]
        if m < 0:
            assert rec["status"] == "failed"
            assert rec["error"] == "machine.toml: [system].mass: must be positive (got -1.0)"
            assert rec["outputs"] == dict.fromkeys(r.spec.outputs)
            continue
        wn = math.sqrt(4000 / m)
        ratio = w / wn
        x = 10 / 4000 / math.sqrt((1 - ratio**2) ** 2 + (2 * 0.1 * ratio) ** 2)
        assert rec["status"] == "ok" and rec["error"] is None
        assert rec["outputs"]["analysis.0.amplitude"] == pytest.approx(x, rel=1e-12)
        assert rec["outputs"]["system.natural_frequency_rad_s"] == pytest.approx(wn, rel=1e-12)
    assert r.column("analysis.0.frequency")[1] == 2 * math.pi  # "1 Hz" in rad/s
    assert np.isnan(r.column("analysis.0.amplitude")[2])


def test_a_point_whose_analysis_fails_is_recorded_and_the_sweep_goes_on():
    model = aerovib.loads(SDOF, source="machine.toml")
    r = aerovib.sweep(model, {"system.damping_ratio": [0.1, -0.5, 0.2]}, backend="serial")
    assert [x["status"] for x in r.records] == ["ok", "failed", "ok"]
    assert "negative damping" in r.records[1]["error"]
    assert r.failed == [r.records[1]]


def test_processes_give_the_same_records_to_the_bit(section, serial):
    r = aerovib.sweep(section, backend="processes", workers=2)
    assert r.backend == "processes" and r.workers == 2
    assert r.records == serial.records  # every float identical
    # the workers' CPU time comes back with the chunks; each point costs some (p-k flutter)
    assert 0 < serial.cpu_time and 0 < r.cpu_time <= r.workers * r.elapsed


def test_a_dask_local_cluster_gives_the_same_records_to_the_bit(section, serial, tmp_path):
    r = aerovib.sweep(section, backend="dask", workers=2, out=tmp_path)
    assert r.backend == "dask" and r.workers == 2
    assert r.records == serial.records
    on_disk = sorted(read_records(tmp_path / RECORDS), key=lambda x: x["index"])
    assert on_disk == serial.records


def test_an_existing_dask_scheduler_by_its_address(section, serial, monkeypatch):
    # the model goes with each chunk, or is scattered once when it is big (a threshold of
    # 0 bytes here), to two threads of one worker that share its cached context
    from dask.distributed import Client, LocalCluster

    from aerovib.sweeps import backends

    scattered = []
    scatter = Client.scatter
    monkeypatch.setattr(Client, "scatter", lambda *a, **k: scattered.append(1) or scatter(*a, **k))
    with LocalCluster(
        n_workers=1, threads_per_worker=2, processes=False, dashboard_address=None,
        protocol="tcp", host="127.0.0.1",
    ) as cluster:  # fmt: skip
        assert cluster.scheduler_address.startswith("tcp://127.0.0.1:")
        inline = aerovib.sweep(section, backend="dask", scheduler=cluster.scheduler_address)
        assert not scattered
        monkeypatch.setattr(backends, "DASK_INLINE_BYTES", 0)
        big = aerovib.sweep(section, backend="dask", scheduler=cluster.scheduler_address)
        assert scattered == [1]
    assert inline.records == serial.records and big.records == serial.records


def test_failed_points_of_the_section(serial):
    failed = [x for x in serial.records if x["status"] == "failed"]
    assert len(failed) == 3
    assert all(x["parameters"]["system.x_theta"] == 0.6 for x in failed)
    assert all("[system].r2: must exceed x_theta^2" in x["error"] for x in failed)
    ok = [x for x in serial.records if x["status"] == "ok"]
    assert all(x["outputs"]["analysis.0.flutter_speed"] > 0 for x in ok)


def test_records_are_written_as_they_come_and_resume_computes_only_the_missing(
    section, serial, tmp_path
):
    first = aerovib.sweep(section, backend="serial", out=tmp_path)
    path = tmp_path / RECORDS
    lines = path.read_bytes().splitlines(keepends=True)
    assert len(lines) == 9 and all(line.endswith(b"\n") for line in lines)
    assert json.loads((tmp_path / DEFINITION).read_text())["sweep"]["points"] == 9
    # a crash after four records, in the middle of writing the fifth
    path.write_bytes(b"".join(lines[:4]) + lines[4][:17])
    again = aerovib.sweep(section, backend="serial", out=tmp_path, resume=True)
    assert again.computed == 5 and again.records == first.records == serial.records
    on_disk = read_records(path)
    assert sorted(x["index"] for x in on_disk) == list(range(9))  # none lost, none twice
    assert path.read_bytes().startswith(b"".join(lines[:4]))
    # nothing left to do
    assert aerovib.sweep(section, backend="serial", out=tmp_path, resume=True).computed == 0


def test_resume_refuses_the_records_of_another_sweep(section, tmp_path):
    aerovib.sweep(section, backend="serial", out=tmp_path)
    changed = aerovib.loads(SECTION.replace("sigma = 0.4", "sigma = 0.5"), source="section.toml")
    with pytest.raises(ModelError, match=r"sweep\.jsonl holds another sweep"):
        aerovib.sweep(changed, backend="serial", out=tmp_path, resume=True)
    (tmp_path / DEFINITION).unlink()
    with pytest.raises(ModelError, match=r"no readable sweep\.json beside sweep\.jsonl"):
        aerovib.sweep(section, backend="serial", out=tmp_path, resume=True)
    with pytest.raises(ModelError, match=r"^resume: needs an output folder"):
        aerovib.sweep(section, backend="serial", resume=True)


def test_a_record_that_is_not_one(tmp_path):
    (tmp_path / RECORDS).write_text('{"index": 0}\nnot json\n')
    with pytest.raises(ModelError, match=r"sweep\.jsonl: line 2: is not a sweep record$"):
        read_records(tmp_path / RECORDS)


def test_table_with_and_without_pandas(serial, monkeypatch):
    pd = pytest.importorskip("pandas")
    frame = serial.table
    assert isinstance(frame, pd.DataFrame) and list(frame.index) == list(range(9))
    assert frame.loc[4, "system.mu"] == 20.0 and frame.loc[4, "status"] == "ok"
    monkeypatch.setitem(sys.modules, "pandas", None)  # as if pandas were not installed
    table = serial.table
    assert isinstance(table, dict) and table["system.x_theta"][:3] == [0.05, 0.1, 0.6]
    assert serial.to_dict()["table"]["index"] == list(range(9))
    json.dumps(serial.to_dict(), allow_nan=False)
    assert dict((k, v) for k, v, _ in serial.summary())["failed_points"] == "3"


def test_substitute_copies_only_the_path():
    data = {"system": {"springs": [{"stiffness": 1}, {"stiffness": 2}]}, "other": {"x": 1}}
    new = substitute(data, ["system", "springs", "1", "stiffness"], 5.0)
    assert new["system"]["springs"][1]["stiffness"] == 5.0
    assert data["system"]["springs"][1]["stiffness"] == 2
    assert (
        new["other"] is data["other"]
        and new["system"]["springs"][0] is data["system"]["springs"][0]
    )


def test_extract_indices_tables_and_reductions(serial):
    result = aerovib.run(aerovib.loads(SECTION, source="s.toml"))
    damping = np.asarray(result.analyses[0].result.damping)
    assert extract(result, "analysis.0.damping.max") == float(damping.max())
    assert extract(result, "analysis.0.damping.min") == float(damping.min())
    assert extract(result, "analysis.0.damping.0.-1") == float(damping[0, -1])
    assert extract(result, "analysis.0.damping.7") is None  # two modes: no eighth
    assert extract(result, "analysis.0.crossings.0.type") == "flutter"
    assert extract(result, "system.mode_names") == ["plunge", "pitch"]
    with pytest.raises(ModelError, match="'x' is not a key or index of its value"):
        extract(result, "analysis.0.flutter_speed.x")


def test_warnings_of_a_point_are_recorded_not_raised():
    model = aerovib.loads(
        SECTION.replace('method = "p"\naerodynamics = "quasi_steady"', "max_iterations = 1"),
        source="s.toml",
    )
    r = aerovib.sweep(
        model, {"system.mu": [20]}, ["analysis.0.unconverged_points"], backend="serial"
    )
    assert r.records[0]["status"] == "ok"
    assert any("did not converge" in w for w in r.records[0]["warnings"])


def test_units_parsed_once_give_the_numbers_the_strings_give():
    from aerovib.sweeps.point import PointContext, evaluate, parsed_once

    text = SDOF.replace('frequency = "20 rad/s"', 'frequency = "3 Hz"\nduration = "2 s"')
    model = aerovib.loads(text, source="m.toml")
    import tomllib

    data = tomllib.loads(text)
    fast = parsed_once(data, model)
    assert fast["system"]["stiffness"] == 4000.0 and fast["analysis"][0]["frequency"] == 6 * math.pi
    assert fast["system"]["kind"] == "sdof" and data["system"]["stiffness"] == "4 kN/m"
    paths, outputs = ("system.mass",), ("analysis.0.amplitude", "analysis.0.phase")
    for m in (5.0, 10.0):
        slow = evaluate(PointContext(data, text, "m.toml", paths, outputs), 0, (m,))
        assert evaluate(PointContext(fast, text, "m.toml", paths, outputs), 0, (m,)) == slow


class FlakyPool:
    """A stand-in for the process pool whose workers die on the submits listed in ``breaks``."""

    name, workers, target, least, here = "processes", 1, 0.25, 0.05, False
    point_seconds = 0.25  # what each point is said to take

    def __init__(self, context, breaks=(), error=None):
        self.context, self.breaks, self.error = context, set(breaks), error
        self.submits = self.restarts = 0
        self.sizes = []  # the points of each chunk submitted

    def submit(self, chunk):
        import dataclasses
        from concurrent.futures import Future
        from concurrent.futures.process import BrokenProcessPool

        from aerovib.sweeps.point import run_chunk

        self.submits += 1
        future = Future()
        if self.submits in self.breaks:
            future.set_exception(BrokenProcessPool("a worker died"))
        elif self.error is not None and self.submits > 1:
            future.set_exception(self.error)
        else:  # each point said to take point_seconds (a quarter of a second: chunks of one)
            result = run_chunk(self.context, chunk)
            future.set_result(dataclasses.replace(result, seconds=self.point_seconds * len(chunk)))
        self.sizes.append(len(chunk))
        return future

    def collect(self, futures):
        from aerovib.sweeps.backends import _outcomes

        return _outcomes(futures)

    def restart(self, in_flight):
        self.restarts += 1  # as the process pool: every chunk in flight is lost
        lost = list(in_flight.values())
        in_flight.clear()
        return lost


def schedule(pool, n, store=None, records=None):
    """The records of ``n`` points scheduled on ``pool`` (into ``records``, if given)."""
    from aerovib.sweeps.point import PointChunk
    from aerovib.sweeps.run import _Bar, _schedule

    records = [] if records is None else records
    todo = PointChunk.of([(i, (10.0 + i,)) for i in range(n)])
    _schedule(pool, todo, records, store, _Bar(n, 0, 0, False))
    return records


@pytest.fixture
def context():
    import tomllib

    from aerovib.sweeps.point import PointContext

    return PointContext(tomllib.loads(SDOF), SDOF, "m.toml", ("system.mass",),
                        ("system.natural_frequency_rad_s",))  # fmt: skip


def test_a_dead_worker_restarts_the_pool_and_its_points_run_again(context):
    pool = FlakyPool(context, breaks={3})
    records = schedule(pool, 8)
    assert pool.restarts == 1
    assert sorted(r["index"] for r in records) == list(range(8))  # none lost, none twice


class LocalPool(FlakyPool):
    """A pool of this machine: the sweep's first point is computed here."""

    here = True

    def compute_here(self, chunk):
        import dataclasses

        from aerovib.sweeps.point import run_chunk

        self.computed_here = [i for i, _ in chunk]
        self.submits_before = self.submits
        result = run_chunk(self.context, chunk)
        return dataclasses.replace(result, seconds=self.point_seconds * len(chunk))


def test_a_local_pool_computes_the_first_point_here_while_its_workers_start(context):
    pool = LocalPool(context)
    pool.workers = 2
    records = schedule(pool, 8)
    # one point per worker went out first, the next point was computed here meanwhile
    assert pool.submits_before == 2 and pool.computed_here == [2]
    assert sorted(r["index"] for r in records) == list(range(8))
    for r in records:  # computed here or there, the same closed form: sqrt(k / m)
        m = r["parameters"]["system.mass"]
        assert r["outputs"]["system.natural_frequency_rad_s"] == pytest.approx(
            (4000 / m) ** 0.5, rel=1e-12
        )


def test_the_chunks_get_smaller_towards_the_end_down_to_the_least(context):
    # points said to take 1 ms: each chunk a window's share (two per worker) of the points
    # left, of at least 10 (least = 0.01 s) and at most 250 (target = 0.25 s), so that the
    # workers end together: what is in flight at the end is a few of the least chunks
    pool = FlakyPool(context)
    pool.workers, pool.point_seconds, pool.least = 2, 1e-3, 0.01
    records = schedule(pool, 400)
    assert sorted(r["index"] for r in records) == list(range(400))
    expected, left = [1, 1], 398  # the two one-point probes, then the shares
    while left:
        expected.append(min(left, 250, max(10, math.ceil(left / 4))))
        left -= expected[-1]
    assert pool.sizes == expected
    assert expected[2:5] == [100, 75, 56] and expected[-4:] == [10, 10, 10, 8]


def test_the_next_chunks_go_out_before_the_records_of_the_last_are_made(context):
    """No worker waits while this process makes records (1-2 us each); and a sweep stopped
    by a lost chunk still records the points that had arrived."""
    from aerovib import AnalysisError

    events = []

    class Logged(FlakyPool):
        def submit(self, chunk):
            events.append("submit")
            return super().submit(chunk)

    class Store:
        def append(self, batch):
            events.append("records")

    pool = Logged(context)
    pool.workers, pool.point_seconds, pool.least = 2, 1e-3, 0.01
    schedule(pool, 400, store=Store())
    # the two probes, then the window refilled (four chunks), then the probes' records
    assert events[:8] == ["submit"] * 6 + ["records"] * 2
    records, broken = [], FlakyPool(context, error=OSError("gone"))
    broken.workers = 2  # the second probe lost in the same batch as the first arrives
    with pytest.raises(AnalysisError, match="lost a chunk"):
        schedule(broken, 400, records=records)
    assert [r["index"] for r in records] == [0]  # the one that had arrived


def test_workers_that_never_start_or_keep_dying_stop_the_sweep(context):
    from aerovib import AnalysisError
    from aerovib.sweeps.run import MAX_RESTARTS

    with pytest.raises(AnalysisError, match="guard its top level"):
        schedule(FlakyPool(context, breaks=set(range(1, 100))), 4)
    dying = FlakyPool(context, breaks=set(range(2, 100, 2)))  # every second chunk
    with pytest.raises(AnalysisError, match=f"died {MAX_RESTARTS + 1} times"):
        schedule(dying, 50)
    with pytest.raises(AnalysisError, match=r"lost a chunk of 1 points \(OSError: gone\)"):
        schedule(FlakyPool(context, error=OSError("gone")), 4)


def local_dask(actors, scheduler_workers=()):
    """A LocalCluster backend whose actors are ``actors`` (address: actor) and whose calls
    run at once, without a cluster."""
    import asyncio
    from types import SimpleNamespace

    from aerovib.sweeps.backends import _LocalDask

    pool = _LocalDask.__new__(_LocalDask)
    loop = SimpleNamespace(add_callback=lambda call: asyncio.run(call()))
    info = {"workers": dict.fromkeys(scheduler_workers)}
    pool.client = SimpleNamespace(loop=loop, scheduler_info=lambda: info)
    # each actor's own future: "finished" while its worker lives, "error" once it is lost
    pool.actors = {a: (SimpleNamespace(status="finished"), x) for a, x in actors.items()}
    pool.workers, pool.key, pool.payload, pool.placed = len(actors), 1, b"m", {}
    pool.served, pool.lost = set(), set()
    return pool


def points(n):
    from aerovib.sweeps.point import PointChunk

    return PointChunk.of([(i, (1.0,)) for i in range(n)])


class Actor:
    """A stand-in for a worker's actor: records each call."""

    def __init__(self, name, sent):
        self.name, self.sent = name, sent

    async def run(self, key, payload, chunk):
        self.sent.append((len(chunk), self.name, payload))
        return len(chunk)


def test_a_local_cluster_gives_each_chunk_to_the_worker_with_the_fewest_points_in_flight():
    """Counting chunks instead would give worker a the larger of each pair (400 + 200
    against 300 + 100 points here); the model goes with the calls to a worker until it has
    returned one."""
    sent = []
    pool = local_dask({"a": Actor("a", sent), "b": Actor("b", sent)})
    futures = [pool.submit(points(n)) for n in (400, 300)]
    pool.submit(points(200))  # b: 300 < 400
    pool.submit(points(100))  # a: 400 < 500
    assert [s[:2] for s in sent] == [(400, "a"), (300, "b"), (200, "b"), (100, "a")]
    assert {s[2] for s in sent} == {b"m"}
    assert pool.collect([futures[0]]) == [(futures[0], 400, None)]
    pool.submit(points(50))  # a's first chunk done: a holds 100, b 500
    assert sent[-1] == (50, "a", None)  # and a has the model


def test_a_local_cluster_that_loses_every_worker_stops_the_sweep(monkeypatch):
    from aerovib import AnalysisError
    from aerovib.sweeps import backends

    monkeypatch.setattr(backends, "DASK_REPLACE_SECONDS", 0.0)
    sent = []
    pool = local_dask({"a": Actor("a", sent), "b": Actor("b", sent)}, ["a", "b"])
    in_flight = {pool.submit(points(n)): n for n in (30, 20, 10)}  # on a, b, b
    assert pool.restart(in_flight) == [] and len(in_flight) == 3  # no worker lost
    pool.actors["a"][0].status = "error"  # lost (the scheduler still lists it)
    assert pool.restart(in_flight) == [30] and sorted(in_flight.values()) == [10, 20]
    assert list(pool.actors) == ["b"]  # no worker in a's place: the sweep goes on with b
    pool.actors["b"][0].status = "error"
    with pytest.raises(AnalysisError, match="lost its workers and started none"):
        pool.restart(in_flight)


def test_a_dask_worker_killed_mid_sweep_is_replaced_and_no_point_is_lost(section):
    """The worker with the most points in flight is killed (SIGKILL) while the sweep waits
    for its second batch: its chunks go again, on the worker the nanny starts in its place,
    and the records are the serial sweep's."""
    import os
    import signal
    import threading
    import time

    from aerovib.sweeps import backends

    grid = {"system.mu": list(range(10, 40)), "system.x_theta": [0.05, 0.1]}
    reference = aerovib.sweep(section, grid, backend="serial")
    aerovib.sweep(section, {"system.x_theta": [0.2, 0.2]}, backend="dask", workers=2)
    pool = backends._KEPT["dask"]
    pids, killed, calls, collect = pool.client.run(os.getpid), [], [], pool.collect

    def collect_and_kill(futures):
        calls.append(len(futures))
        if len(calls) == 2:
            in_flight = pool.points_in_flight()
            killed.append(max(in_flight, key=in_flight.get))
            os.kill(pids[killed[0]], signal.SIGKILL)
        return collect(futures)

    pool.collect = collect_and_kill
    out = []
    thread = threading.Thread(
        target=lambda: out.append(aerovib.sweep(section, grid, backend="dask", workers=2)),
        daemon=True,
    )
    thread.start()
    thread.join(120)
    del pool.collect
    assert not thread.is_alive(), "the sweep hung on its lost worker"
    assert killed and out and out[0].records == reference.records
    assert killed[0] not in pool.actors and len(pool.actors) == 2 and pool.usable
    assert backends._KEPT["dask"] is pool  # kept for the next sweep, with its new worker
    # a worker that dies between sweeps: the kept cluster is no longer usable, and the next
    # sweep starts another
    os.kill(pool.client.run(os.getpid)[next(iter(pool.actors))], signal.SIGKILL)
    deadline = time.monotonic() + 30
    while pool.usable and time.monotonic() < deadline:
        time.sleep(0.01)
    assert not pool.usable
    again = aerovib.sweep(section, grid, backend="dask", workers=2)
    assert again.records == reference.records and backends._KEPT["dask"] is not pool


def test_the_local_cluster_leaves_the_balance_to_the_sweep(section):
    """The LocalCluster started for a sweep runs without Dask's work stealing (the sweep's
    scheduler sizes and places the chunks: issue 15.4), one thread per worker."""
    from aerovib.sweeps import backends

    aerovib.sweep(section, {"system.x_theta": [0.2, 0.2]}, backend="dask", workers=2)
    cluster = backends._KEPT["dask"].cluster
    assert "stealing" not in cluster.scheduler.extensions
    assert {w.nthreads for w in cluster.scheduler.workers.values()} == {1}
    # its results fetched from the workers, which are on this machine, not through the
    # scheduler
    assert backends._KEPT["dask"].client.direct_to_workers is True


def test_the_workers_collect_less_often(section):
    """Forked from the forkserver (its thresholds) or started by the pool (its initializer):
    a young collection every YOUNG_OBJECTS new objects, the older generations CPython's."""
    import gc

    from aerovib.numerics.collector import YOUNG_OBJECTS
    from aerovib.sweeps import backends

    default = gc.get_threshold()  # this process's: a library's caller keeps its own
    expected = (YOUNG_OBJECTS, *default[1:])
    aerovib.sweep(section, {"system.x_theta": [0.2, 0.2]}, backend="processes", workers=2)
    executor = backends._KEPT["processes"].executor
    assert executor.submit(gc.get_threshold).result() == expected
    aerovib.sweep(section, {"system.x_theta": [0.2, 0.2]}, backend="dask", workers=2)
    client = backends._KEPT["dask"].client
    assert set(client.run(gc.get_threshold).values()) == {expected}
    assert gc.get_threshold() == default


def test_a_sweep_keeps_the_collector_to_its_own_objects(monkeypatch):
    # the objects from before the sweep are frozen while it runs (tests/test_collector.py)
    import gc

    import aerovib.sweeps.run as sweep_run

    model = aerovib.loads(SDOF, source="machine.toml")
    seen = []
    schedule = sweep_run._schedule

    def watched(*args):
        seen.append(gc.get_freeze_count())
        return schedule(*args)

    monkeypatch.setattr(sweep_run, "_schedule", watched)
    gc.unfreeze()  # whatever this test process froze before
    aerovib.sweep(model, {"system.mass": ["10 kg", "20 kg"]}, backend="serial")
    assert seen[0] > 0 and gc.get_freeze_count() == 0
