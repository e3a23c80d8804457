"""The figure process (aerovib.report.figure_process): the figures it draws are the ones
drawn here, to the byte, and every way it can fail leaves them to this process."""

from __future__ import annotations

import functools
import json
import os
import pickle
import subprocess
import sys
import time
import types
from pathlib import Path

import numpy as np
import pytest

from aerovib.mdof.mode_shape_plots import ModeShapeLines, mode_shapes_plot
from aerovib.model.loader import loads, run
from aerovib.numerics.assurance import plot_mac
from aerovib.report import figure_process
from aerovib.report.figure_process import FigureProcess, pickled, start_after
from aerovib.report.figures import FORMATS, render, render_figures, same_key

READY = 120.0  # seconds a process may take to import matplotlib on a loaded CI machine

MODEL = """
[system]
kind = "mdof"
masses = [2.0, 1.0, 1.5]
stiffness_matrix = [[3.0, -1.0, 0.0], [-1.0, 2.0, -1.0], [0.0, -1.0, 1.0]]
[[analysis]]
kind = "modes"
[[analysis]]
kind = "frf"
input = 0
output = 2
frequency_min = "0.1 rad/s"
frequency_max = "3 rad/s"
points = 400
"""


@pytest.fixture(autouse=True)
def _import_at_normal_priority(monkeypatch):
    """The suite loads every core: a nice-19 import thread would wait for the others' tests
    (85 s for this file beside another run). The same figures come at any priority."""
    monkeypatch.setattr(figure_process, "IMPORT_NICE", 0)


@pytest.fixture(scope="module")
def result():
    return run(loads(MODEL))


def ready_process(formats=FORMATS) -> FigureProcess:
    process = FigureProcess(formats)
    assert process.wait_ready(READY), "the figure process never got ready"
    return process


def same(a, b):
    """Two figure sets alike, to the byte: SVG, PNG, names, captions, errors and notes."""
    assert a.keys() == b.keys()
    for key in a:
        assert a[key] == b[key], key


def test_the_process_draws_the_figures_drawn_here(result, monkeypatch):
    here = render_figures(result)
    drawn = []
    real = FigureProcess.figures

    def counting(self):
        figures = real(self)
        drawn.extend(f is not None for f in figures)
        return figures

    monkeypatch.setattr(FigureProcess, "figures", counting)
    there = render_figures(result, process=ready_process())
    same(there, here)
    # every drawing came from the process (the system's mode shapes are the modes' ones)
    assert drawn == [True] * 4 and sum(len(v) for v in here.values()) == 5
    assert all(f.ok and f.svg.startswith("<svg") for v in here.values() for f in v)


def test_some_plots_there_the_others_here(result, monkeypatch):
    """A limit that keeps the FRF's plots (their whole result) here and sends the modes'
    ones: each figure in its place and order, the same as all drawn here."""
    monkeypatch.setattr(figure_process, "SEND_LIMIT", 20_000)
    process = ready_process()
    sent = []
    real = process.submit

    def recording(jobs):
        sent.extend(real(jobs))
        return sent

    monkeypatch.setattr(process, "submit", recording)
    same(render_figures(result, process=process), render_figures(result))
    assert sent == [0, 1]  # the mode shapes and the MAC; not the FRF's Bode and Nyquist


def test_a_plot_the_process_cannot_unpickle_comes_back_as_none(monkeypatch):
    """A plot of a module only this process has: None, which render_figures draws here."""
    here_only = types.ModuleType("aerovib_test_here_only")

    def plot(count, ax):
        ax.plot(range(count))

    plot.__module__, plot.__qualname__ = here_only.__name__, "plot"
    here_only.plot = plot
    monkeypatch.setitem(sys.modules, here_only.__name__, here_only)
    process = ready_process()
    assert process.submit([("a", "t", functools.partial(plot, 3))]) == [0]
    assert process.figures() == [None]


def test_one_format_only(result):
    there = render_figures(result, ("svg",), process=ready_process(("svg",)))
    same(there, render_figures(result, ("svg",)))
    assert all(f.png is None for v in there.values() for f in v)


def test_what_does_not_pickle_or_pickles_too_big_is_drawn_here(monkeypatch):
    small = functools.partial(np.asarray, 1.0)
    assert pickled(small) is not None
    assert pickled(lambda ax: ax) is None  # a lambda does not pickle
    monkeypatch.setattr(figure_process, "SEND_LIMIT", 10_000)
    assert pickled(np.zeros(2_000)) is None  # 16 kB against a limit of 10 kB
    assert pickled(np.zeros(100)) is not None
    jobs = [  # the process imports what it unpickles: aerovib's functions, not this file's
        ("a", "a lambda", lambda ax: plot_mac(np.eye(3), ax)),
        ("b", "too big", functools.partial(plot_mac, np.eye(40))),  # 12.8 kB
        ("c", "sent", functools.partial(plot_mac, np.eye(3))),
    ]
    process = ready_process()
    assert process.submit(jobs) == [2]
    (figure,) = process.figures()
    assert figure == render(jobs[2][2], "sent", "c")


def test_the_working_folder_cannot_stand_in_for_a_library(result, tmp_path, monkeypatch):
    """A model's folder holding a matplotlib.py of its own: the process imports the real
    one (its working folder is not put first on sys.path) and draws the same figures."""
    (tmp_path / "matplotlib.py").write_text("raise SystemExit('not the library')\n")
    monkeypatch.chdir(tmp_path)
    same(render_figures(result, process=ready_process()), render_figures(result))


def test_a_dead_process_leaves_its_figures_here(result):
    process = ready_process()
    process._process.kill()
    process._process.wait()
    same(render_figures(result, process=process), render_figures(result))


def test_a_process_not_ready_in_time_is_ended_and_sent_nothing(monkeypatch):
    monkeypatch.setattr(figure_process, "READY_WAIT", 0.0)
    process = FigureProcess(FORMATS)
    assert process.submit([("a", "t", functools.partial(plot_mac, np.eye(2)))]) == []
    assert process._process.poll() is not None  # ended
    assert process.figures() == []
    with pytest.raises(RuntimeError, match="one set"):
        process.submit([])


def test_a_plot_that_raises_fails_there_as_here():
    job = ("a", "broken", functools.partial(plot_mac, np.array([["no data"]])))
    process = ready_process()
    assert process.submit([job]) == [0]
    (figure,) = process.figures()
    assert not figure.ok and figure == render(job[2], "broken", "a")
    assert figure.error.startswith("ValueError: could not convert string to float")


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="a thread's niceness: Linux")
def test_the_process_imports_in_a_thread_of_the_niceness_asked_for():
    """Its import thread runs at the niceness given (19 in aerovib run), its main thread,
    which draws, at the normal one: seen in /proc while it imports."""
    process = FigureProcess(FORMATS, nice=7)
    pid, seen = process._process.pid, set()
    while not process.wait_ready(0.002):
        for stat in Path(f"/proc/{pid}/task").glob("*/stat"):
            try:
                fields = stat.read_text().rpartition(")")[2].split()
            except OSError:  # the thread ended
                continue
            seen.add(int(fields[16]))  # field 19 of stat: nice
    process.close()
    assert seen == {0, 7}


def test_start_after_starts_a_process_only_once_the_delay_is_over(monkeypatch):
    with start_after(60.0) as started:
        assert started() is None  # stopped before the delay: no process
    with start_after(0.0, ()) as started:
        time.sleep(0.2)
        assert started() is None  # no formats: no figures to draw
    with monkeypatch.context() as patch:
        patch.setattr(figure_process, "available_cores", lambda: 1)
        with start_after(0.0) as started:
            time.sleep(0.2)
            assert started() is None  # one core: nothing to draw on beside the analyses
    with start_after(0.0) as started:
        time.sleep(1.0)  # the timer fires at once, in its thread
        process = started()
        assert isinstance(process, FigureProcess)
    assert process._process.poll() is not None  # ended with the block


def test_mode_shapes_pickle_as_the_lines_they_draw():
    """A 200,000-DOF model's plot pickles to its envelopes (kB, not the 16 MB of shapes),
    and the unpickled lines draw the same figure; the figure key stays the inputs'."""
    n = 200_000
    x = np.linspace(0.0, 1.0, n)
    shapes = np.sin(np.outer(x, [0.5, 1.5, 2.5, 3.5]) * np.pi)
    w = np.array([1.0, 3.0, 5.0, 7.0])
    plot = mode_shapes_plot(w, shapes, None)
    blob = pickle.dumps(plot)
    assert len(blob) < 200_000 < shapes.nbytes
    drawn = pickle.loads(blob)
    assert isinstance(drawn, ModeShapeLines) and len(drawn.lines) == 4
    assert render(drawn, "t") == render(plot, "t")
    assert same_key(plot.figure_key, mode_shapes_plot(w, shapes.copy(), None).figure_key)


def test_aerovib_run_draws_its_figures_in_the_process(aerovib_main, tmp_path, monkeypatch):
    """Through the command line, with the delay at 0: the figures come from the process,
    and the files are those of a run that draws them here."""
    (tmp_path / "m.toml").write_text(MODEL, encoding="utf-8")
    monkeypatch.chdir(tmp_path)
    code, captured = aerovib_main("run", "m.toml", "--out", "here", "--quiet")
    assert code == 0, captured.err
    monkeypatch.setattr(figure_process, "START_AFTER", 0.0)
    monkeypatch.setattr(figure_process, "READY_WAIT", READY)
    monkeypatch.setattr(figure_process, "available_cores", lambda: 2)  # any machine
    sent = []
    real = FigureProcess.submit

    def recording(self, jobs):
        sent.extend(real(self, jobs))
        return sent

    monkeypatch.setattr(FigureProcess, "submit", recording)
    code, captured = aerovib_main("run", "m.toml", "--out", "there", "--quiet")
    assert code == 0, captured.err
    assert sent == [0, 1, 2, 3]
    pngs = sorted(p.name for p in (tmp_path / "here" / "figures").iterdir())
    assert pngs == sorted(p.name for p in (tmp_path / "there" / "figures").iterdir())
    for name in pngs:
        assert (tmp_path / "here/figures" / name).read_bytes() == (
            tmp_path / "there/figures" / name
        ).read_bytes()
    results = [json.loads((tmp_path / d / "results.json").read_text()) for d in ("here", "there")]
    assert results[0] == results[1]


def test_the_command_lets_idle_blas_threads_sleep_before_numpy_loads():
    code = (  # the command's module imports no numpy: main sets the variable first
        "import os, sys\n"
        "from aerovib.cli import main\n"
        "loaded = 'numpy' in sys.modules\n"
        "sys.argv = ['aerovib', '--version']\n"
        "try:\n    main()\nexcept SystemExit:\n    pass\n"
        "print(os.environ['OPENBLAS_THREAD_TIMEOUT'], loaded)\n"
    )
    env = {k: v for k, v in os.environ.items() if k != "OPENBLAS_THREAD_TIMEOUT"}
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env)
    assert done.stdout.split()[-2:] == ["20", "False"], done.stderr
    env["OPENBLAS_THREAD_TIMEOUT"] = "7"  # the user's own setting is kept
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env)
    assert done.stdout.split()[-2] == "7", done.stderr
