"""Figures for the report: a plot callable in, an inline SVG and a PNG out, drawn once.

Every plot a result offers (``Result.figures()``, ``{name: plot(ax)}``) is drawn on a
:class:`matplotlib.figure.Figure` created directly, without pyplot, so rendering touches no
GUI backend and no global figure list. The SVG is deterministic (fixed hash salt, no date)
and draws its text as paths, so the report page needs no fonts; the PNG is 120 dpi.

A line of more points than the figure has pixel columns (the mode shapes of a 1e6-DOF
chain) is drawn as its envelope (:func:`envelope`): in each pixel column, the points where
the curve is lowest and highest, in their order along it, and its first and last points.
Each column's vertical span is drawn as before, every extreme exactly, and the SVG stays
small.

A base-10 log axis is labelled in plain text with superscripts (10⁻¹, 2×10⁻¹) instead of
matplotlib's mathtext, which costs a parse per label (:func:`_plain_log_labels`).

A plot may carry a ``figure_key`` attribute (a tuple; arrays in it compared by identity,
else by value): two plots of equal keys draw the same picture, so a run's figures draw
it once (:func:`render_figures`), the system's mode shapes and those of its ``modes``
analysis for example. The layout is computed once per figure and not again by each save.

A run's figures may come from another process: ``aerovib run`` sends the plots that pickle
small to its figure process (:mod:`.figure_process`, :func:`submit_figures`), which draws
them as :func:`render` does here, to the byte.

A plot that raises does not stop the report: its :class:`Figure` records the failure in
one line, and the report shows that line where the figure would have been.

>>> fig = render(lambda ax: ax.plot([0, 1], [0, 1]), "A straight line")
>>> fig.ok, fig.svg.startswith("<svg"), fig.png[:4] == b"\\x89PNG"
(True, True, True)
>>> bad = render(lambda ax: 1 / 0, "Broken")
>>> bad.ok, bad.error
(False, 'ZeroDivisionError: division by zero')
"""

from __future__ import annotations

import copy
import functools
import io
import re
import warnings
from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from ..model.loader import RunResult
    from .figure_process import FigureProcess

__all__ = [
    "DPI",
    "FIGSIZE",
    "FORMATS",
    "SYSTEM",
    "Figure",
    "envelope",
    "failures",
    "figure_path",
    "prepare",
    "render",
    "render_figures",
    "same_key",
    "submit_figures",
]

DPI = 120
"""Resolution of the PNG files [dots per inch]."""

FIGSIZE = (6.4, 4.0)
"""Size of every figure [inch]."""

FORMATS = ("svg", "png")
"""What a figure is saved as by default: inline SVG for the page, PNG for figures/."""

COLUMNS = round(FIGSIZE[0] * DPI)
"""Pixel columns of a figure's PNG: a line of more points is drawn as its envelope."""

SYSTEM = "system"
"""Key of the system's figures in the mapping returned by :func:`render_figures`."""

_RC = {
    "svg.hashsalt": "aerovib",  # fixed ids: the same plot gives the same SVG
    "svg.fonttype": "path",  # text as paths: the page needs no fonts
    "svg.image_inline": True,
    "figure.dpi": DPI,
    "savefig.dpi": DPI,
    "savefig.bbox": None,
    "figure.autolayout": False,
}

_MAX_MESSAGE = 300


@dataclass(frozen=True)
class Figure:
    """One rendered figure of a report.

    Attributes
    ----------
    name : str
        The key the result gave the plot (``"plot"``, ``"bode"``...).
    title : str
        Caption shown under the figure (may come from the model file: escape it).
    svg : str or None
        The figure as an inline-able ``<svg ...>`` element (no XML prolog), or None if failed
        or not asked for.
    png : bytes or None
        The figure as PNG, or None if it failed or was not asked for.
    error : str or None
        One-line message when the plot raised, else None.
    notes : tuple of str
        Warnings the plot emitted while drawing (one line each).
    """

    name: str
    title: str
    svg: str | None = None
    png: bytes | None = None
    error: str | None = None
    notes: tuple[str, ...] = ()

    @property
    def ok(self) -> bool:
        """True when the figure rendered."""
        return self.error is None


def render(
    plotter: Callable[[Any], Any],
    title: str,
    name: str = "plot",
    formats: tuple[str, ...] = FORMATS,
) -> Figure:
    """Draw ``plotter(ax)`` once on a new figure and save it as SVG and/or PNG.

    Parameters
    ----------
    plotter : callable
        ``plotter(ax)`` draws on a matplotlib axes (its return value is ignored).
    title : str
        Caption of the figure in the report.
    name : str, optional
        Name of the plot (used in file names).
    formats : tuple of str, optional
        ``("svg", "png")`` (the default), ``("svg",)`` or ``("png",)``: the one drawing is
        saved in each.

    Returns
    -------
    Figure
        The rendered figure; if ``plotter`` (or saving) raised, ``error`` holds a one-line
        message and ``svg``/``png`` are None. Nothing is raised for an ``Exception``.
    """
    import matplotlib
    from matplotlib.figure import Figure as MplFigure

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            with matplotlib.rc_context(_RC):
                fig = MplFigure(figsize=FIGSIZE, dpi=DPI)
                ax = fig.add_subplot()
                plotter(ax)
                _thin_lines(fig)
                _plain_log_labels(fig)
                _tight_layout(fig)
                svg = _svg(fig) if "svg" in formats else None
                png = _png(fig) if "png" in formats else None
        except Exception as error:
            return Figure(name, title, error=_one_line(error), notes=_notes(caught))
    return Figure(name, title, svg=svg, png=png, notes=_notes(caught))


def render_figures(
    run: RunResult, formats: tuple[str, ...] = FORMATS, process: FigureProcess | None = None
) -> dict[str | int, list[Figure]]:
    """Render every figure of a run: the system's and each analysis's, each drawn once.

    Parameters
    ----------
    run : RunResult
        The run whose results offer figures (``Result.figures()``).
    formats : tuple of str, optional
        What each drawing is saved as (see :func:`render`); empty: nothing is drawn and
        every section has no figures.
    process : FigureProcess, optional
        A started :class:`~aerovib.report.figure_process.FigureProcess`: it draws the plots
        that pickle small, this process the others (the same figures either way).

    Returns
    -------
    dict
        ``{SYSTEM: [...], 0: [...], 1: [...]}``: the system's figures under :data:`SYSTEM`,
        then each analysis's under its index (0-based, as in results.json). Every key is
        present, with an empty list when the result has no figures.
    """
    return submit_figures(run, formats, process)()


def submit_figures(
    run: RunResult, formats: tuple[str, ...] = FORMATS, process: FigureProcess | None = None
) -> Callable[[], dict[str | int, list[Figure]]]:
    """:func:`render_figures` in two steps: send ``process`` what it can draw now, and
    return the function that draws the rest here, waits for the process's figures and
    gives them all, so that the caller works between the two."""
    kind = run.model.system_kind
    if not formats:
        empty: dict[str | int, list[Figure]] = {SYSTEM: []}
        empty |= {i: [] for i in range(len(run.analyses))}
        return lambda: empty
    # each section's figures, in order: a Figure already (a failed figures()), or the index
    # of its drawing in `jobs`, under its own name and caption
    entries: dict[str | int, list[Figure | tuple[int, str, str]]] = {}
    jobs: list[tuple[str, str, Any]] = []
    keys: list[tuple[tuple, int]] = []  # (figure_key, job) of the keyed drawings
    results = [(SYSTEM, run.properties, f"System ({kind})")]
    results += [(i, a.result, f"{i + 1}. {a.kind}") for i, a in enumerate(run.analyses)]
    for section, result, label in results:
        entries[section] = []
        try:
            plots = dict(result.figures())
        except Exception as error:
            entries[section].append(Figure("figures", f"{label}: figures", error=_one_line(error)))
            continue
        for name, plotter in plots.items():
            title = f"{label}: {name.replace('_', ' ')}"
            key = getattr(plotter, "figure_key", None)
            same = next((j for k, j in keys if key is not None and same_key(k, key)), None)
            if same is None:  # a new picture
                same = len(jobs)
                jobs.append((name, title, plotter))
                if key is not None:
                    keys.append((key, same))
            entries[section].append((same, name, title))
    sent = process.submit(jobs) if process is not None else []

    def here(i: int) -> Figure:
        name, title, plotter = jobs[i]
        return render(plotter, title, name, formats)

    def figures() -> dict[str | int, list[Figure]]:
        # what the process does not draw first, here, while it draws the rest
        drawn = {i: here(i) for i in sorted(set(range(len(jobs))) - set(sent))}
        for i, figure in zip(sent, process.figures() if sent else [], strict=True):
            drawn[i] = figure if figure is not None else here(i)
        out: dict[str | int, list[Figure]] = {}
        for section, items in entries.items():
            out[section] = [
                item if isinstance(item, Figure) else _named(drawn[item[0]], *item[1:])
                for item in items
            ]
        return out

    return figures


def _named(figure: Figure, name: str, title: str) -> Figure:
    """A drawing under one of its names and captions (a failed drawing is failed under each:
    its plot raised, whichever result offered it)."""
    if figure.name == name and figure.title == title:
        return figure
    return replace(figure, name=name, title=title)


def prepare(formats: tuple[str, ...] = FORMATS) -> None:
    """Import matplotlib and the backends of ``formats``: what a first :func:`render`
    would import. Never raises: what fails here fails again, and is reported, in
    :func:`render`."""
    try:
        if formats:
            import matplotlib.figure
            import matplotlib.layout_engine
        if "svg" in formats:
            import matplotlib.backends.backend_svg
        if "png" in formats:
            import matplotlib.backends.backend_agg  # noqa: F401
            import PIL.PngImagePlugin  # noqa: F401
    except Exception:
        pass


def failures(figures: dict[str | int, list[Figure]]) -> list[tuple[str | int, Figure]]:
    """The figures that failed, as ``(section key, figure)`` pairs in report order."""
    return [(key, f) for key, figs in figures.items() for f in figs if not f.ok]


def figure_path(section: str | int, kind: str, name: str) -> str:
    """Where a figure's PNG goes, relative to the output directory.

    >>> figure_path(0, "free", "plot"), figure_path(SYSTEM, "sdof", "frf")
    ('figures/0_free_plot.png', 'figures/system_frf.png')
    """
    stem = SYSTEM if section == SYSTEM else f"{int(section)}_{_safe(kind)}"
    return f"figures/{stem}_{_safe(name)}.png"


def _safe(text: str) -> str:
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", str(text)).strip("._") or "figure"


def same_key(a: Any, b: Any) -> bool:
    """Whether two ``figure_key`` tuples are equal: arrays the same object or equal in shape,
    type and every value; other parts by ``==``.

    >>> import numpy as np
    >>> x = np.arange(3.0)
    >>> same_key(("shapes", x, ("a",)), ("shapes", x.copy(), ("a",)))
    True
    >>> same_key(("shapes", x), ("shapes", x + 1)), same_key(("a",), ("a", "b"))
    (False, False)
    """
    import numpy as np

    if isinstance(a, tuple) and isinstance(b, tuple):
        return len(a) == len(b) and all(same_key(x, y) for x, y in zip(a, b, strict=True))
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        if not (isinstance(a, np.ndarray) and isinstance(b, np.ndarray)):
            return False
        return a is b or (a.shape == b.shape and a.dtype == b.dtype and bool(np.array_equal(a, b)))
    try:
        return type(a) is type(b) and bool(a == b)
    except (TypeError, ValueError):
        return False


def envelope(x: Any, y: Any, columns: int = COLUMNS) -> tuple[Any, Any]:
    """The points of a curve that its min/max envelope over ``columns`` columns keeps.

    The x range is cut into ``columns`` equal columns; in each, the points where ``y`` is
    lowest and highest are kept, in their order along the curve, with the curve's first and
    last points. Drawn at one column per pixel, the kept points trace what all of them
    would: each column's vertical span exactly. ``x`` must be monotonic (a curve over
    position, time or frequency) and ``y`` finite; otherwise, or when there are at most
    ``2 * columns + 2`` points, the curve is returned whole.

    >>> import numpy as np
    >>> x = np.linspace(0, 1, 10_001); y = np.sin(40 * x)
    >>> ex, ey = envelope(x, y, 100)
    >>> len(ex) <= 202, bool(ey.max() == y.max() and ey.min() == y.min()), (ex[0], ex[-1])
    (True, True, (np.float64(0.0), np.float64(1.0)))
    """
    import numpy as np

    x, y = np.asarray(x), np.asarray(y)
    n = len(x)
    if n <= 2 * columns + 2 or x.ndim != 1 or y.shape != x.shape:
        return x, y
    xf, yf = x.astype(float, copy=False), y.astype(float, copy=False)
    if not (np.all(np.isfinite(xf)) and np.all(np.isfinite(yf))):
        return x, y
    step = np.diff(xf)
    if not (np.all(step >= 0) or np.all(step <= 0)) or xf[0] == xf[-1]:
        return x, y
    low, span = min(xf[0], xf[-1]), abs(xf[-1] - xf[0])
    # x is monotonic, so each column is a run of consecutive points: one pass per extreme
    column = np.minimum(((xf - low) / span * columns).astype(np.int64), columns - 1)
    new = column[1:] != column[:-1]
    starts = np.flatnonzero(np.r_[True, new])
    run = np.cumsum(np.r_[False, new])  # the column run of each point
    lowest = np.flatnonzero(yf == np.minimum.reduceat(yf, starts)[run])
    highest = np.flatnonzero(yf == np.maximum.reduceat(yf, starts)[run])
    # of equal extremes in a column, the first lowest and the last highest
    lowest = lowest[np.r_[True, run[lowest][1:] != run[lowest][:-1]]]
    highest = highest[np.r_[run[highest][1:] != run[highest][:-1], True]]
    keep = np.unique(np.r_[0, n - 1, lowest, highest])
    return x[keep], y[keep]


def _thin_lines(fig: Any) -> None:
    """Each drawn line of more points than the figure has pixel columns, as its envelope
    (markers are left whole: each is a point to see)."""
    for ax in fig.axes:
        for line in ax.get_lines():
            if line.get_marker() not in ("", "None", None, " "):
                continue
            x, y = line.get_xdata(orig=False), line.get_ydata(orig=False)
            if len(x) > 2 * COLUMNS + 2:
                line.set_data(*envelope(x, y))


_SUPERSCRIPT = str.maketrans("-0123456789", "⁻⁰¹²³⁴⁵⁶⁷⁸⁹")
_POWER = re.compile(r"\$\\mathdefault\{(-?)(?:([\d.]+)\\times)?10\^\{(-?\d+)\}\}\$")


def _plain_log_labels(fig: Any) -> None:
    """The tick labels of each base-10 log axis as plain text with superscripts (10³,
    2×10⁻¹), not mathtext.

    matplotlib's default log formatter writes each label as mathtext
    (``$\\mathdefault{10^{3}}$``), parsed once per label and renderer: about 14 ms a label
    with pyparsing, a third or more of a log-log figure's drawing time (a 2,000-point FRF on
    log-log axes: 0.56-0.76 s to 0.39-0.46 s as SVG and PNG). The plain labels look the same
    (the figure font's superscript digits) and take a text layout each. A label the pattern
    does not match (another base, a fractional exponent) is left as matplotlib writes it.
    """
    from matplotlib.ticker import LogFormatterSciNotation

    for ax in fig.axes:
        for axis in (ax.xaxis, ax.yaxis):
            for formatter, use in (
                (axis.get_major_formatter(), axis.set_major_formatter),
                (axis.get_minor_formatter(), axis.set_minor_formatter),
            ):
                if type(formatter) is LogFormatterSciNotation and formatter._base == 10:
                    plain = copy.copy(formatter)  # every setting kept: only its class changes
                    plain.__class__ = _plain_formatter()
                    use(plain)


@functools.cache
def _plain_formatter() -> type:
    """matplotlib's log formatter, its powers of 10 written by :func:`_plain_power`."""
    from matplotlib.ticker import LogFormatterSciNotation

    class PlainLogFormatter(LogFormatterSciNotation):
        def __call__(self, x: float, pos: int | None = None) -> str:
            return _plain_power(super().__call__(x, pos))

    return PlainLogFormatter


def _plain_power(label: str) -> str:
    r"""``$\mathdefault{10^{-2}}$`` -> ``10⁻²``, ``$\mathdefault{2\times10^{3}}$`` -> ``2×10³``
    (a negative value with matplotlib's minus sign, U+2212); any other label unchanged.

    >>> _plain_power(r"$\mathdefault{10^{-2}}$"), _plain_power(r"$\mathdefault{3\times10^{1}}$")
    ('10⁻²', '3×10¹')
    >>> _plain_power(r"$\mathdefault{-2.5\times10^{-1}}$")  # a symlog axis: a minus sign
    '−2.5×10⁻¹'
    >>> _plain_power(r"$\mathdefault{e^{2}}$"), _plain_power("")
    ('$\\mathdefault{e^{2}}$', '')
    """
    match = _POWER.fullmatch(label)
    if match is None:
        return label
    sign, factor, exponent = match.groups()
    power = "10" + exponent.translate(_SUPERSCRIPT)
    return ("\u2212" if sign else "") + (f"{factor}×{power}" if factor else power)


def _tight_layout(fig: Any) -> None:
    """``fig.tight_layout()``'s margins in one pass, and no layout engine left on the figure
    (it would lay the figure out again, a draw, in each savefig).

    ``TightLayoutEngine`` computes the margins twice, the second time to fit them into its
    ``rect``; for the whole figure (our only ``rect``) the second pass gives the same
    margins, to the last digit, on every figure of the shipped examples (362), which one
    pass lays out and draws as SVG in 37.9 s of CPU against 45.7 s for two.
    """
    try:  # matplotlib's own function, private (3.6 and later)
        from matplotlib._tight_layout import get_subplotspec_list, get_tight_layout_figure
    except ImportError:  # pragma: no cover - a matplotlib that moved it: both passes
        from matplotlib.layout_engine import TightLayoutEngine

        TightLayoutEngine().execute(fig)
        return
    axes = fig.axes
    margins = get_tight_layout_figure(
        fig, axes, get_subplotspec_list(axes), fig._get_renderer(), pad=1.08
    )
    if margins:
        fig.subplots_adjust(**margins)


def _svg(fig: Any) -> str:
    buf = io.StringIO()
    fig.savefig(buf, format="svg", metadata={"Date": None})
    text = buf.getvalue()
    start = text.find("<svg")
    if start < 0:  # pragma: no cover - matplotlib always writes an <svg> element
        raise RuntimeError("matplotlib wrote no <svg> element")
    return text[start:].strip()


def _png(fig: Any) -> bytes:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=DPI)
    return buf.getvalue()


def _one_line(error: BaseException) -> str:
    text = " ".join(str(error).split())
    line = f"{type(error).__name__}: {text}" if text else type(error).__name__
    return line if len(line) <= _MAX_MESSAGE else line[: _MAX_MESSAGE - 1] + "…"


def _notes(caught: list[warnings.WarningMessage]) -> tuple[str, ...]:
    seen: dict[str, None] = {}
    for w in caught:
        seen.setdefault(
            _one_line(w.message if isinstance(w.message, Warning) else Warning(w.message))
        )
    return tuple(seen)
