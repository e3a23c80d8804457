"""``aerovib sweep`` through its real entry point: outputs, errors, Ctrl-C, a kill and resume.

The kill test kills a real ``aerovib sweep`` process mid-sweep (SIGKILL: no clean-up at
all), checks that its workers go with it and that every record it wrote is whole, then
resumes: each point must be in sweep.jsonl exactly once, the records from before the kill
unchanged, and the resumed ones equal to the points computed alone in this process.
"""

import json
import os
import shlex
import shutil
import signal
import socket
import subprocess
import sys
import time
from contextlib import suppress
from pathlib import Path

import pytest

import aerovib
from aerovib.sweeps import read_records, spec_of
from aerovib.sweeps.point import PointContext, evaluate

EXE = Path(sys.executable).with_name("aerovib")

SMALL = """
[model]
title = "Isolator map <b>"
reference = "Rao, Mechanical Vibrations, 6th ed., chapter 9"
[system]
kind = "sdof"
mass = "10 kg"
stiffness = "4 kN/m"
damping_ratio = 0.1
[[analysis]]
kind = "harmonic"
force_amplitude = "10 N"
frequency = "20 rad/s"
[sweep]
backend = "serial"
outputs = ["analysis.0.transmissibility", "system.natural_frequency_rad_s"]
[[sweep.parameter]]
path = "analysis.0.frequency"
start = "5 rad/s"
stop = "60 rad/s"
num = 12
[[sweep.parameter]]
path = "system.damping_ratio"
values = [0.05, 0.2, 0.5]
"""

# 150 points of about 7 ms each: long enough to be stopped in the middle
SLOW = """
[model]
title = "flutter over mass ratio"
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
points = 51
[sweep]
outputs = ["analysis.0.flutter_speed"]
[[sweep.parameter]]
path = "system.mu"
start = 5
stop = 100
num = 150
"""
POINTS = 150


INTERRUPTIBLE = (
    "import os, signal, sys; signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGINT}); "
    "signal.signal(signal.SIGINT, signal.SIG_DFL); os.execv(sys.argv[1], sys.argv[1:])"
)
"""Runs the command it is given (exec: the same process) with Ctrl-C as a terminal gives it.
A child inherits an ignored or blocked SIGINT, and the test process can have either from
the tests that ran before it in the same worker: a sweep started from there once finished
all its points with SIGINT pending (``SigBlk`` in /proc)."""


def start(*args: str, cwd: Path) -> subprocess.Popen:
    env = {**os.environ, "MPLBACKEND": "Agg"}
    return subprocess.Popen(
        [sys.executable, "-S", "-c", INTERRUPTIBLE, str(EXE), *args], cwd=cwd, env=env,
        text=True, start_new_session=True, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
    )  # fmt: skip


def signal_state(pid: int) -> str:
    """The signals ``pid`` blocks and ignores (/proc/PID/status, hexadecimal masks)."""
    with suppress(OSError):
        lines = Path(f"/proc/{pid}/status").read_text().splitlines()
        return " ".join(line for line in lines if line.startswith(("SigBlk", "SigIgn")))
    return "unknown"


def finish(process: subprocess.Popen, timeout: float = 120) -> tuple[int, str, str]:
    try:
        out, err = process.communicate(timeout=timeout)
    finally:
        with suppress(ProcessLookupError):  # whatever of its session is left: ours to end
            os.killpg(process.pid, signal.SIGKILL)
    return process.returncode, out, err


def wait_for_records(path: Path, count: int, process: subprocess.Popen) -> None:
    """Wait until ``path`` (a sweep.jsonl, or a sweep's folder) holds ``count`` records."""
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline:
        if path.is_file() and path.read_bytes().count(b"\n") >= count:
            return
        if path.is_dir() and len(read_records(path)) >= count:
            return
        assert process.poll() is None, process.communicate()
        time.sleep(0.02)
    raise AssertionError("no records in time")


def session_alive(pgid: int) -> bool:
    try:
        os.killpg(pgid, 0)
    except ProcessLookupError:
        return False
    return True


def test_sweep_writes_records_and_a_report(tmp_path):
    (tmp_path / "iso.toml").write_text(SMALL)
    code, out, err = finish(start("sweep", "iso.toml", cwd=tmp_path))
    assert code == 0, err
    folder = tmp_path / "out" / "iso" / "sweep"
    records = read_records(folder / "sweep.jsonl")
    assert sorted(r["index"] for r in records) == list(range(36))
    assert all(r["status"] == "ok" for r in records)
    definition = json.loads((folder / "sweep.json").read_text())
    assert definition["sweep"]["points"] == 36 and definition["model"]["source"] == "iso.toml"
    html = (folder / "report.html").read_text()
    assert "Isolator map &lt;b&gt;" in html and "<svg" in html
    assert "analysis.0.transmissibility over analysis.0.frequency and system.damping_ratio" in html
    assert list((folder / "figures").glob("*.png"))
    assert "report.html" in out
    assert not [p for p in folder.rglob("*") if ".tmp" in p.name]


@pytest.mark.parametrize(
    ("change", "message"),
    [
        (lambda t: t.split("[sweep]")[0], "m.toml: [sweep]: is required by 'aerovib sweep'"),
        (
            lambda t: t.replace('path = "system.damping_ratio"', 'path = "system.damping_ration"'),
            "m.toml: [sweep.parameter.1].path: 'system.damping_ration': 'damping_ration' is not "
            "a key of [system] (did you mean 'damping_ratio'?)",
        ),
        (
            lambda t: t.replace("values = [0.05, 0.2, 0.5]", 'values = [0.05, "0.2 m"]'),
            "m.toml: [sweep.parameter.1].values[1]: must be dimensionless (got 0.2 m)",
        ),
    ],
)
def test_bad_input_exits_with_2_and_one_line_per_problem(
    aerovib_main, tmp_path, monkeypatch, change, message
):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "m.toml").write_text(change(SMALL))
    code, captured = aerovib_main("sweep", "m.toml")
    assert code == 2
    assert captured.err.strip().startswith(message)
    assert len(captured.err.strip().splitlines()) == 1


def test_bad_backend_and_every_point_failing(aerovib_main, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "m.toml").write_text(SMALL)
    code, captured = aerovib_main("sweep", "m.toml", "--backend", "gpu")
    assert code == 2
    assert captured.err.strip() == (
        "m.toml: [sweep].backend: must be one of serial, processes, dask (got 'gpu')"
    )
    (tmp_path / "f.toml").write_text(SMALL.replace("values = [0.05, 0.2, 0.5]", "values = [-0.5]"))
    code, captured = aerovib_main("sweep", "f.toml", "--out", "f")
    assert code == 3
    assert "every point failed; the first: f.toml: [analysis.0]" in captured.err
    assert len(read_records(tmp_path / "f" / "sweep.jsonl")) == 12  # recorded all the same


def test_check_and_run_tell_of_the_sweep(aerovib_main, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "m.toml").write_text(SMALL)
    code, captured = aerovib_main("check", "m.toml")
    assert code in (0, None)
    assert captured.out.strip() == "m.toml: ok (sdof system, 1 analysis, a sweep of 36 points)"
    code, captured = aerovib_main("run", "m.toml")
    assert code in (0, None)
    assert "this model defines a [sweep]: run it with 'aerovib sweep m.toml'" in captured.out


@pytest.mark.parametrize("records_format", ["jsonl", "parquet"])
def test_a_killed_sweep_loses_nothing_and_resumes_what_is_missing(
    aerovib_main, tmp_path, monkeypatch, records_format
):
    if records_format == "parquet":
        pytest.importorskip("pyarrow")
    (tmp_path / "slow.toml").write_text(SLOW)
    folder = tmp_path / "out" / "slow" / "sweep"
    records = folder / "sweep.jsonl"
    watched = records if records_format == "jsonl" else folder
    args = ("--workers", "2", "--format", records_format)
    for _ in range(3):  # a kill that lands after the last point (a starved poll) tests nothing
        shutil.rmtree(tmp_path / "out", ignore_errors=True)
        process = start("sweep", "slow.toml", *args, cwd=tmp_path)
        try:
            wait_for_records(watched, 3, process)
            os.kill(process.pid, signal.SIGKILL)  # a crash: no handler runs
            process.wait(timeout=30)
            deadline = time.monotonic() + 30
            while session_alive(process.pid) and time.monotonic() < deadline:
                time.sleep(0.05)  # its workers see their parent gone and exit
            assert not session_alive(process.pid), "workers outlived the killed sweep"
        finally:
            finish(process)
        done = read_records(folder)  # every part whole: each one reads
        if len(done) < POINTS:
            break
    if records_format == "jsonl":
        before = records.read_bytes()
        kept = before[: before.rfind(b"\n") + 1]
    else:
        assert not records.exists()
        parts = sorted((folder / "records").glob("part-*.parquet"))
        assert parts, "no part written before the kill"
    assert 3 <= len(done) < POINTS, "the kill came too late to test anything"
    assert len({r["index"] for r in done}) == len(done)

    # resumed without --format: in the format of the records there (and in this process:
    # what resumes is the same whichever backend computes the rest)
    monkeypatch.chdir(tmp_path)
    code, captured = aerovib_main("sweep", "slow.toml", "--resume", "--backend", "serial")
    assert code == 0, captured.err
    after = read_records(folder)
    if records_format == "jsonl":
        assert records.read_bytes().startswith(kept)  # what was written stays as it was
    else:
        assert [p.name for p in (folder / "records").iterdir()] != [p.name for p in parts]
        assert len(list((folder / "records").iterdir())) == 1  # merged, no temporary file
        assert not records.exists()
    assert sorted(r["index"] for r in after) == list(range(POINTS))  # each point exactly once
    by_index = {r["index"]: r for r in after}
    assert all(by_index[r["index"]] == r for r in done)  # the records from before, unchanged
    # the resumed points are the points themselves, to the bit
    model = aerovib.load(tmp_path / "slow.toml")
    spec = spec_of(model)
    import tomllib

    data = {k: v for k, v in tomllib.loads(model.text).items() if k != "sweep"}
    context = PointContext(data, model.text, model.source, spec.paths, spec.outputs)
    for i in (0, len(done), POINTS - 1):
        assert by_index[i] == evaluate(context, i, spec.points[i])


def test_ctrl_c_stops_the_workers_and_keeps_every_finished_point(tmp_path):
    (tmp_path / "slow.toml").write_text(SLOW)
    records = tmp_path / "elsewhere" / "sweep.jsonl"
    args = ("sweep", "slow.toml", "--workers", "2", "--out", "elsewhere")
    late = []
    for _ in range(3):  # a signal that lands after the last point has nothing to stop
        shutil.rmtree(records.parent, ignore_errors=True)
        process = start(*args, cwd=tmp_path)
        wait_for_records(records, 3, process)
        seen, state = len(read_records(records)), signal_state(process.pid)
        os.kill(process.pid, signal.SIGINT)
        code, _, err = finish(process, timeout=60)
        if not (code == 0 and len(read_records(records)) == POINTS):
            break
        late.append((seen, state))
    assert code == 130, f"{err}\n(signalled at (records, signal masks) {late} of {POINTS})"
    done = read_records(records)
    assert records.read_bytes().endswith(b"\n")  # whole lines only
    assert f"interrupted: {len(done):,} of {POINTS} points are in" in err
    assert len(done) < POINTS
    # issue 22.9: the command printed keeps --out and the options; run as printed, it resumes
    hint = err.split("interrupted: ")[1]
    command = hint.split("; '")[1].removesuffix("' computes the rest\n")
    assert command == "aerovib sweep slow.toml --out elsewhere --workers 2 --resume"
    code, _, err = finish(start(*shlex.split(command)[1:], cwd=tmp_path))
    assert code == 0, err
    assert sorted(r["index"] for r in read_records(records)) == list(range(POINTS))
    assert not (tmp_path / "out").exists()  # nothing started again elsewhere


def test_a_finished_sweep_is_not_overwritten_without_overwrite(aerovib_main, tmp_path, monkeypatch):
    """Issue 22.9: re-running without --resume refuses instead of emptying the records."""
    monkeypatch.chdir(tmp_path)
    (tmp_path / "m.toml").write_text(SMALL.replace("Isolator map <b>", "[/bold red] map [/]"))
    code, captured = aerovib_main("sweep", "m.toml", "--out", "s")
    assert code in (0, None), captured.err
    assert "sweep of [/bold red] map [/]" in captured.out  # markup in the title: shown as text
    before = (tmp_path / "s" / "sweep.jsonl").read_bytes()
    code, captured = aerovib_main("sweep", "m.toml", "--out", "s")
    assert code == 2
    assert captured.err.strip() == (
        "m.toml: --out: s holds the records of a sweep: give --resume to compute only the "
        "points missing, or --overwrite to start again"
    )
    assert (tmp_path / "s" / "sweep.jsonl").read_bytes() == before
    code, captured = aerovib_main("sweep", "m.toml", "--out", "s", "--overwrite")
    assert code in (0, None), captured.err
    assert len(read_records(tmp_path / "s")) == 36
    code, captured = aerovib_main("sweep", "m.toml", "--out", "s", "--overwrite", "--resume")
    assert code == 2 and "give --resume (go on) or --overwrite (start again), not both" in (
        captured.err
    )


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_an_unreachable_scheduler_fails_before_anything_is_written(
    aerovib_main, tmp_path, monkeypatch
):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "m.toml").write_text(SMALL)
    address = f"tcp://127.0.0.1:{free_port()}"
    code, captured = aerovib_main("sweep", "m.toml", "--scheduler", address, "--out", "s")
    assert code == 2
    assert captured.err.strip() == (
        f"m.toml: [sweep].scheduler: cannot reach '{address}' (Connection refused)"
    )
    assert not (tmp_path / "s").exists()


def test_option_values_and_folders_are_checked_first(aerovib_main, tmp_path, monkeypatch):
    """--workers 0 is a rule, said as one; a sweep.jsonl that is a folder, or an --out that
    is a file, stops the sweep before it starts."""
    monkeypatch.chdir(tmp_path)
    (tmp_path / "m.toml").write_text(SMALL)
    code, captured = aerovib_main("sweep", "m.toml", "--workers", "0")
    assert code == 2 and captured.err.strip() == "m.toml: --workers: must be at least 1 (got 0)"
    (tmp_path / "s" / "sweep.jsonl").mkdir(parents=True)
    code, captured = aerovib_main("sweep", "m.toml", "--out", "s")
    assert code == 2
    assert captured.err.strip() == "s/sweep.jsonl: is a folder, where the sweep's sweep.jsonl goes"
    (tmp_path / "f").write_text("a file")
    code, captured = aerovib_main("sweep", "m.toml", "--out", "f")
    assert code == 2 and captured.err.strip() == "f: is a file, where the sweep's folder goes"


def test_a_later_report_leaves_no_figure_of_an_earlier_sweep(tmp_path):
    """Issue 22.8: the report's figures/ is replaced as a whole."""
    model = aerovib.loads(SMALL, source=str(tmp_path / "m.toml"))
    two = aerovib.sweep(model, backend="serial")
    one = aerovib.sweep(model, outputs=["system.natural_frequency_rad_s"], backend="serial")
    two.write_report(tmp_path / "s")
    before = {p.name for p in (tmp_path / "s" / "figures").iterdir()}
    written = one.write_report(tmp_path / "s")
    after = {p.name for p in (tmp_path / "s" / "figures").iterdir()}
    assert after == {Path(n).name for n in written if n.startswith("figures/")}
    assert after < before and all(p.is_file() for p in written.values())
    assert not [p for p in tmp_path.rglob("*") if p.name.startswith(".")]
