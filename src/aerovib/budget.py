"""Bounds on the work of an analysis, checked from its settings before it starts.

An analysis whose size is known from its settings (modes x samples, DOFs x time points, a
chain of a billion masses) estimates the memory it will allocate and calls
:func:`require_memory` before allocating; one that steps through time estimates its steps
and calls :func:`require_steps`. Either raises :class:`aerovib.errors.ModelError` with the
estimate, so that ``aerovib check`` refuses what ``aerovib run`` could not finish::

    beam.toml: [analysis.0].count: 5,000 modes need about 80 GB of memory, more than the
    limit of 12 GB (raise it with --max-memory)

The memory limit defaults to half the machine's physical memory. The command line sets it
with ``--max-memory 20GB``; Python with :func:`set_max_memory` or, for a block,
``with memory_limit("20 GB"): ...``. It is kept in the environment variable
``AEROVIB_MAX_MEMORY`` so that the worker processes of a sweep apply the same limit.

Long work shows its progress (:func:`progress`): a bar on stderr when stderr is a terminal
and the work has lasted a second, nothing otherwise (pipes, ``--json``, tests).
"""

from __future__ import annotations

import contextlib
import math
import os
import re
import sys
import time
from collections.abc import Callable, Iterator
from typing import Any

from .errors import ModelError, Problem

__all__ = [
    "ENVIRONMENT",
    "PROGRESS_ENVIRONMENT",
    "format_bytes",
    "max_memory",
    "memory_limit",
    "parse_bytes",
    "physical_memory",
    "progress",
    "require_memory",
    "require_steps",
    "set_max_memory",
    "set_progress",
]

ENVIRONMENT = "AEROVIB_MAX_MEMORY"
"""The environment variable holding the memory limit [bytes, or a size like ``8GB``]."""

PROGRESS_ENVIRONMENT = "AEROVIB_PROGRESS"
"""``0`` in the environment: no progress bars (set by :func:`set_progress`)."""

FALLBACK_MEMORY = 8 * 2**30
"""Physical memory assumed where the system does not say [bytes]."""

PROGRESS_AFTER = 1.0
"""Seconds of work before a progress bar appears [s]."""

_UNITS = {
    "": 1,
    "b": 1,
    "k": 10**3,
    "kb": 10**3,
    "m": 10**6,
    "mb": 10**6,
    "g": 10**9,
    "gb": 10**9,
    "t": 10**12,
    "tb": 10**12,
    "kib": 2**10,
    "mib": 2**20,
    "gib": 2**30,
    "tib": 2**40,
}
_SIZE = re.compile(r"\s*([0-9]+(?:\.[0-9]*)?(?:[eE][+-]?[0-9]{1,3})?)\s*([A-Za-z]{0,3})\s*")

_progress: dict[str, Any] = {"enabled": True, "console": None}


def physical_memory() -> int:
    """The machine's physical memory [bytes] (8 GiB where the system does not report it)."""
    try:
        pages, size = os.sysconf("SC_PHYS_PAGES"), os.sysconf("SC_PAGE_SIZE")
    except (AttributeError, OSError, ValueError):
        return FALLBACK_MEMORY
    return pages * size if pages > 0 and size > 0 else FALLBACK_MEMORY


def parse_bytes(value: int | float | str, key: str = "--max-memory") -> int:
    """A memory size in bytes from ``8000000000``, ``"8GB"``, ``"512 MiB"`` or ``"1.5 G"``.

    Decimal units (kB, MB, GB, TB, or K, M, G, T) are powers of 1000, binary ones (KiB, MiB,
    GiB, TiB) powers of 1024. A ModelError names ``key`` when the text is not a size.
    """
    if isinstance(value, bool):
        raise ModelError(Problem(key, f"must be a memory size like '8GB' (got {value!r})"))
    if isinstance(value, int | float):
        number, unit = float(value), ""
    else:
        text = str(value)
        match = _SIZE.fullmatch(text) if len(text) <= 40 else None
        if match is None or match.group(2).lower() not in _UNITS:
            shown = str(value)[:40]
            raise ModelError(
                Problem(key, f"must be a memory size like '8GB' or '512MiB' (got {shown!r})")
            )
        number, unit = float(match.group(1)), match.group(2).lower()
    size = number * _UNITS[unit]
    if not math.isfinite(size) or size < 1:
        raise ModelError(Problem(key, f"must be a positive memory size (got {value!r})"))
    return int(size)


def format_bytes(n: float) -> str:
    """``"6.1 GB"``: a memory size with a decimal unit, three significant digits."""
    for unit, scale in (("TB", 1e12), ("GB", 1e9), ("MB", 1e6), ("kB", 1e3)):
        if n >= scale:
            return f"{n / scale:.3g} {unit}"
    return f"{n:.0f} B"


def max_memory() -> int:
    """The memory an analysis may use [bytes]: ``AEROVIB_MAX_MEMORY``, else half of RAM."""
    given = os.environ.get(ENVIRONMENT)
    if given:
        return parse_bytes(given, ENVIRONMENT)
    return physical_memory() // 2


def set_max_memory(value: int | float | str | None) -> None:
    """Set the memory limit [bytes, or ``"8GB"``]; None restores the default (half of RAM).

    The limit is kept in ``AEROVIB_MAX_MEMORY``, so worker processes started afterwards
    (a sweep's) inherit it.
    """
    if value is None:
        os.environ.pop(ENVIRONMENT, None)
    else:
        os.environ[ENVIRONMENT] = str(parse_bytes(value))


@contextlib.contextmanager
def memory_limit(value: int | float | str | None) -> Iterator[None]:
    """Apply a memory limit inside a ``with`` block (None: the default), then restore."""
    before = os.environ.get(ENVIRONMENT)
    set_max_memory(value)
    try:
        yield
    finally:
        if before is None:
            os.environ.pop(ENVIRONMENT, None)
        else:
            os.environ[ENVIRONMENT] = before


def require_memory(nbytes: float, what: str, key: str = "") -> None:
    """Refuse work that would allocate more than :func:`max_memory`.

    Parameters
    ----------
    nbytes : float
        The estimate of the memory the work allocates at its peak [bytes].
    what : str
        The work in the user's words, e.g. ``"5,000 modes sampled at 200,001 points"``.
    key : str
        The setting that sets the size (the problem is reported against it).

    Raises
    ------
    ModelError
        ``"<what> need(s) about 80 GB of memory, more than the limit of 12 GB ..."``.
    """
    limit = max_memory()
    if nbytes > limit:
        raise ModelError(
            Problem(
                key,
                f"{what} would need about {format_bytes(nbytes)} of memory, more than the "
                f"limit of {format_bytes(limit)} (raise it with --max-memory, or "
                f"{ENVIRONMENT})",
            )
        )


def require_steps(steps: float, what: str, limit: int, key: str = "max_steps") -> None:
    """Refuse work of more than ``limit`` steps (a setting the user can raise, ``key``).

    Raises
    ------
    ModelError
        ``"<what> takes about 5.3e+07 steps, more than max_steps = 1,000,000 ..."``.
    """
    if steps > limit:
        shown = f"{steps:,.0f}" if steps < 1e9 else f"{steps:.2g}"
        raise ModelError(
            Problem(
                key,
                f"{what} takes about {shown} steps, more than max_steps = {limit:,}; raise "
                "max_steps, or shorten the duration",
            )
        )


def set_progress(enabled: bool, console: Any = None) -> None:
    """Allow (True, the default) or forbid progress bars (``--json`` forbids them).

    ``console``: a rich Console already showing a live status (the command line's); the
    bar then joins its display instead of drawing over it. Default: a console on stderr.
    The choice is kept in ``AEROVIB_PROGRESS`` too, so that a sweep's worker processes,
    whose progress is the sweep's own bar, draw none.
    """
    _progress.update(enabled=bool(enabled), console=console)
    if enabled:
        os.environ.pop(PROGRESS_ENVIRONMENT, None)
    else:
        os.environ[PROGRESS_ENVIRONMENT] = "0"


def _console() -> Any:
    """The console for a progress bar, or None when no bar may be shown."""
    if not _progress["enabled"] or "PYTEST_CURRENT_TEST" in os.environ:
        return None
    if os.environ.get(PROGRESS_ENVIRONMENT) == "0":
        return None
    console = _progress["console"]
    if console is None:
        try:
            if not sys.stderr.isatty():
                return None
        except (AttributeError, ValueError):
            return None
        from rich.console import Console

        console = Console(stderr=True)
    return console if console.is_terminal else None


class _Progress:
    """Reports ``done`` out of ``total``; the bar appears once the work has lasted a while."""

    def __init__(self, total: float, description: str, console: Any):
        self.total, self.description, self.console = float(total), description, console
        self.start = time.monotonic()
        self._bar: Any = None
        self._task: Any = None

    def __call__(self, done: float) -> None:
        if self.console is None:
            return
        if self._bar is None:
            if time.monotonic() - self.start < PROGRESS_AFTER:
                return
            from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn

            self._bar = Progress(
                TextColumn(self.description.replace("[", r"\[")),
                BarColumn(),
                TextColumn("{task.percentage:>3.0f} %"),
                TimeRemainingColumn(),
                console=self.console,
                transient=True,
            )
            self._bar.start()
            self._task = self._bar.add_task("", total=self.total)
        self._bar.update(self._task, completed=min(done, self.total))

    def close(self) -> None:
        if self._bar is not None:
            self._bar.stop()


@contextlib.contextmanager
def progress(total: float, description: str) -> Iterator[Callable[[float], None]]:
    """``with progress(duration, "simulate") as report: ... report(t)``: a progress bar.

    ``report(done)`` tells how far the work has come, out of ``total`` (any unit: time
    simulated, points computed). The bar goes to stderr, only when stderr is a terminal,
    progress is allowed (:func:`set_progress`), no test is running, and the work has lasted
    :data:`PROGRESS_AFTER`; it is removed when the work ends.
    """
    bar = _Progress(total, description, _console())
    try:
        yield bar
    finally:
        bar.close()
