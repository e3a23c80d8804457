"""The report's figures drawn in a Python process of their own, beside the analyses.

Drawing needs matplotlib, which takes 0.3-0.6 s to import. A thread importing it while the
analyses run shares the interpreter with their Python: on a 1e6-DOF chain the eigen-solve
took 2.1-2.9 s beside it, 1.7-1.9 s alone. So ``aerovib run``, once its analyses have run
:data:`START_AFTER` seconds on a machine of two cores or more, starts a process for the
figures (:func:`start_after`):

1. It imports matplotlib and the backends of the formats asked for, and draws a first small
   figure (the fonts' and renderers' first use), in a thread of the lowest priority (nice
   19, on Linux). Beside the analyses' BLAS threads even a second process at the normal
   priority costs them: the chain's solve took 2.3-2.5 s beside one, 1.7-1.9 s beside one
   at nice 19. Then it says it is ready (one byte on stdout).
2. When the analyses end, the figures' plots are sent to it pickled, if it is ready; its main
   thread, at the normal priority, draws them and sends back each
   :class:`~aerovib.report.figures.Figure`, while this process writes the JSON and the arrays.
   On Linux a fork of it draws every second figure, on the core this process leaves while it
   waits.

A process that is not ready by then (a loaded machine leaves a nice-19 thread little) is
ended, and the figures are drawn here. A plot is sent when it pickles to at most
:data:`SEND_LIMIT` bytes. A bound method pickles its whole result, so a plot of a big
model's arrays pickles as the points it draws (the mode shapes of
:class:`aerovib.mdof.mode_shape_plots.ModeShapesPlot`, the MAC matrix). Every other plot,
and each plot the process did not draw (it died, or could not unpickle it), is drawn here,
as without the process: the figures are the same either way, to the byte.

The process reads one list of pickled plots on stdin and writes one list of figures on
stdout; it exits when its stdin closes.
"""

from __future__ import annotations

import contextlib
import io
import os
import pickle
import subprocess
import sys
import threading
from collections.abc import Callable, Iterator, Sequence
from pathlib import Path
from typing import Any

from ..numerics.collector import collect_less_often
from ..numerics.threads import available_cores
from .figures import FORMATS, Figure, prepare, render

__all__ = [
    "IMPORT_NICE",
    "READY_WAIT",
    "SEND_LIMIT",
    "START_AFTER",
    "FigureProcess",
    "pickled",
    "start_after",
]

START_AFTER = 0.25
"""Seconds of analyses after which ``aerovib run`` starts the figure process [s].

Analyses this short end long before a process could import matplotlib, and the figures are
drawn here: the process costs an interpreter and numpy (about 0.2 s of CPU), which a small
model's run should not pay."""

READY_WAIT = 0.5
"""Longest wait for a figure process not yet ready when the analyses end [s]: about what
importing matplotlib here would take. Once the analyses end, the process has a core to
itself unless the machine is loaded; else it is ended and the figures are drawn here."""

SEND_LIMIT = 16 * 2**20
"""Largest pickled plot sent to the figure process [bytes]: bigger ones are drawn here."""

IMPORT_NICE = 19
"""The niceness of the thread in which the figure process imports matplotlib (Linux): the
lowest priority, so that it takes only what the analyses leave. A test on a loaded machine
may give 0 (the same figures, sooner)."""

READY = b"R"
"""What the figure process writes on stdout once it can draw."""

Job = tuple[str, str, Any]
"""A figure to draw: ``(name, title, plot)``, as :func:`~aerovib.report.figures.render`
takes them."""


class FigureProcess:
    """A started Python process that draws the figures it is sent (module notes).

    Parameters
    ----------
    formats : tuple of str
        What each figure is saved as (``("svg", "png")``...).
    nice : int, optional
        The niceness of its import thread (default :data:`IMPORT_NICE`).

    Raises
    ------
    OSError
        The process could not be started.
    """

    def __init__(self, formats: tuple[str, ...], nice: int | None = None) -> None:
        import aerovib

        nice = IMPORT_NICE if nice is None else int(nice)
        here = str(Path(aerovib.__file__).resolve().parent.parent)  # this aerovib, first
        path = os.pathsep.join([here, *filter(None, [os.environ.get("PYTHONPATH")])])
        one = dict.fromkeys(("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"), "1")
        self._process = subprocess.Popen(
            # -P: not the working folder first on sys.path (it may hold a matplotlib.py)
            [sys.executable, "-P", "-m", __name__, ",".join(formats), str(nice)],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            stderr=subprocess.DEVNULL,
            env={**os.environ, "PYTHONPATH": path, **one},
        )
        self._ready = threading.Event()
        self._count: int | None = None  # the jobs sent, once submitted
        self._sender: threading.Thread | None = None
        threading.Thread(target=self._read_ready, name="aerovib-figures-ready", daemon=True).start()

    def _read_ready(self) -> None:
        with contextlib.suppress(OSError, ValueError):
            if self._process.stdout.read(len(READY)) == READY:
                self._ready.set()

    def wait_ready(self, timeout: float | None = None) -> bool:
        """Whether the process can draw (it has imported what it draws with), waiting at
        most ``timeout`` seconds for it (None: as long as it takes)."""
        return self._ready.wait(timeout)

    def submit(self, jobs: Sequence[Job]) -> list[int]:
        """Send the jobs whose plots pickle within :data:`SEND_LIMIT`, if the process is
        ready or gets so within :data:`READY_WAIT` (else end it and send none). Once only.

        Returns the indexes of the jobs sent, in order: :meth:`figures` gives their figures.
        Sending runs in a thread, so that the caller works meanwhile.
        """
        if self._count is not None:
            raise RuntimeError("a FigureProcess draws one set of figures")
        self._count = 0
        if not self.wait_ready(READY_WAIT):
            self.close()
            return []
        blobs = {i: blob for i, job in enumerate(jobs) if (blob := pickled(job)) is not None}
        data, self._count = list(blobs.values()), len(blobs)
        stdin = self._process.stdin

        def send() -> None:
            with contextlib.suppress(OSError):  # a dead process: its figures are drawn here
                try:
                    pickle.dump(data, stdin, protocol=pickle.HIGHEST_PROTOCOL)
                finally:
                    stdin.close()

        self._sender = threading.Thread(target=send, name="aerovib-figures-send", daemon=True)
        self._sender.start()
        return list(blobs)

    def figures(self) -> list[Figure | None]:
        """The figures of the jobs sent, in order, None for each the process did not draw
        (it died, or could not unpickle the plot). Waits for them; then ends the process."""
        count = self._count
        if count is None:
            raise RuntimeError("submit the jobs first")
        drawn: Any = None
        if self._sender is not None:
            with contextlib.suppress(Exception):  # died, or wrote something else
                drawn = pickle.load(self._process.stdout)
            self._sender.join()
        self.close()
        if not isinstance(drawn, list) or len(drawn) != count:
            return [None] * count
        return [f if isinstance(f, Figure) else None for f in drawn]

    def close(self) -> None:
        """End the process: it has sent its figures, or they are drawn here."""
        process = self._process
        if process.poll() is None:
            process.kill()
        process.wait()
        for stream in (process.stdin, process.stdout):
            with contextlib.suppress(OSError):
                stream.close()


class _Limit(io.BytesIO):
    def write(self, data: Any) -> int:
        if self.tell() + memoryview(data).nbytes > SEND_LIMIT:
            raise _TooBig
        return super().write(data)


class _TooBig(Exception):
    pass


def pickled(job: Any) -> bytes | None:
    """``job`` pickled, or None if it does not pickle (a lambda, an open file) or pickles to
    more than :data:`SEND_LIMIT` bytes (stopped at the first write past it, before a big
    array is copied)."""
    buffer = _Limit()
    try:
        pickle.Pickler(buffer, protocol=pickle.HIGHEST_PROTOCOL).dump(job)
    except Exception:  # whatever does not pickle is drawn here
        return None
    return buffer.getvalue()


@contextlib.contextmanager
def start_after(
    delay: float, formats: tuple[str, ...] = FORMATS
) -> Iterator[Callable[[], FigureProcess | None]]:
    """Start a :class:`FigureProcess` if the block is still running after ``delay`` seconds.

    Yields a function that stops the timer and returns the process if it was started (else
    None). No process is started for no ``formats``, nor on one core, where it could only
    take turns with the analyses; the process is ended when the block is left.
    """
    started: list[FigureProcess] = []

    def start() -> None:
        with contextlib.suppress(OSError):  # no process: the figures are drawn here
            started.append(FigureProcess(formats))

    timer = threading.Timer(delay, start) if formats and available_cores() > 1 else None
    if timer is not None:
        timer.daemon = True
        timer.start()

    def stop() -> FigureProcess | None:
        if timer is not None:
            timer.cancel()
            timer.join()
        return started[0] if started else None

    try:
        yield stop
    finally:
        stop()
        for process in started:
            process.close()


def _serve(formats: tuple[str, ...], nice: int) -> None:
    """The figure process: get ready in a low-priority thread, then draw what stdin sends."""
    collect_less_often()
    out = sys.stdout.buffer

    def get_ready() -> None:
        if sys.platform.startswith("linux"):  # a thread's id is a process id there only
            with contextlib.suppress(OSError):
                os.setpriority(os.PRIO_PROCESS, threading.get_native_id(), nice)
        prepare(formats)
        render(_first_figure, "", formats=formats)
        out.write(READY)
        out.flush()

    ready = threading.Thread(target=get_ready, name="aerovib-figures-import", daemon=True)
    ready.start()
    try:  # sent only once READY is out: the imports are done
        data = pickle.load(sys.stdin.buffer)
    except Exception:  # stdin closed without jobs: nothing to draw
        return
    ready.join()
    pickle.dump(_draw_all(data, formats), out, protocol=pickle.HIGHEST_PROTOCOL)
    out.flush()


def _draw_all(blobs: Sequence[bytes], formats: tuple[str, ...]) -> list[Figure | None]:
    """Draw each pickled job; on Linux, every second one in a fork of this process.

    The parent waits meanwhile, so a core is free: the chain's two figures took 0.30 s one
    after the other. A fork that fails, or dies, leaves its figures to this process.
    """
    theirs = blobs[1::2]
    fork = _fork_drawing(theirs, formats) if len(blobs) > 1 else None
    if fork is None:
        return [_draw(blob, formats) for blob in blobs]
    pid, read = fork
    mine = [_draw(blob, formats) for blob in blobs[0::2]]
    drawn: Any = None
    with os.fdopen(read, "rb") as stream, contextlib.suppress(Exception):
        drawn = pickle.load(stream)
    os.waitpid(pid, 0)
    if not isinstance(drawn, list) or len(drawn) != len(theirs):
        drawn = [_draw(blob, formats) for blob in theirs]
    figures: list[Figure | None] = [None] * len(blobs)
    figures[0::2], figures[1::2] = mine, drawn
    return figures


def _fork_drawing(blobs: Sequence[bytes], formats: tuple[str, ...]) -> tuple[int, int] | None:
    """A fork drawing ``blobs`` and sending its figures down a pipe: its pid and the pipe's
    reading end, or None where there is no fork (not Linux) or it failed."""
    if not sys.platform.startswith("linux"):
        return None
    try:
        read, write = os.pipe()
        pid = os.fork()
    except OSError:
        return None
    if pid == 0:  # pragma: no cover - the fork (coverage does not follow it)
        try:
            os.close(read)
            with os.fdopen(write, "wb") as stream:
                pickle.dump([_draw(blob, formats) for blob in blobs], stream)
        finally:
            os._exit(0)
    os.close(write)
    return pid, read


def _draw(blob: bytes, formats: tuple[str, ...]) -> Figure | None:
    """One pickled job drawn, or None if it does not unpickle here (drawn by the parent)."""
    try:
        name, title, plot = pickle.loads(blob)
    except Exception:
        return None
    return render(plot, title, name, formats)


def _first_figure(ax: Any) -> None:
    """What makes a first figure slow, once: lines on log axes, a legend and text at the
    report's sizes, an image with its colour bar."""
    ax.loglog([1, 10, 100], [1, 0.1, 0.01], label="first")
    ax.set_title("first figure")
    ax.legend(fontsize=8)
    image = ax.imshow([[0.0, 1.0], [1.0, 0.0]], extent=(1, 100, 0.01, 1))
    ax.figure.colorbar(image, ax=ax, label="colour bar")
    ax.text(10, 0.1, "0.00", fontsize=7)


if __name__ == "__main__":  # pragma: no cover - run as a process by FigureProcess
    _serve(tuple(filter(None, sys.argv[1].split(","))), int(sys.argv[2]))
