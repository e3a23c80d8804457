"""The report of a sweep: ``DIR/report.html``, one self-contained page, and ``figures/*.png``.

The page has the style of a run's report (:mod:`aerovib.report.html`: no scripts, nothing
loaded from the network, inline SVG figures): the sweep's settings, a table per parameter,
a summary of each output over the points, the failed points with their errors, and plots
of each output that varies against each parameter that varies:

- a grid of one parameter: a line;
- a grid of two: a contour map, and a family of lines when one parameter has few values;
- a bigger grid, or a sampled design: a scatter of the points;
- a sampled design (Monte Carlo) also: a histogram of each output, and its sensitivity to
  each parameter as correlation coefficients (Pearson's linear r and Spearman's rank rho).

A point without a value (failed, or ``null`` as "no flutter in the range") is left out of
a plot; on a contour map it is a grey hole.
"""

from __future__ import annotations

import os
import re
from collections.abc import Callable
from datetime import UTC, datetime
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from .. import __version__
from ..report.figures import Figure, render
from ..report.html import _scoped_svg, _text, figure_element, page
from ..report.output import atomic_write, write_folder
from ..units import format_value

if TYPE_CHECKING:
    from .run import SweepResult

__all__ = ["correlations", "render_sweep_report", "sweep_figures", "write_report"]

REPORT = "report.html"
MAX_FIGURES = 60
"""Figures in one report at most (the first ones, in the order outputs x parameters)."""
MAX_FAILED_ROWS = 50
FAMILY_LINES = 10
"""A 2-D grid also gets a family of lines when one parameter has at most this many values."""

Plotter = Callable[[Any], Any]


def write_report(result: SweepResult, out_dir: str | os.PathLike[str]) -> dict[str, Path]:
    """Render the figures and the page, then write ``figures/*.png`` and ``report.html``.

    Returns
    -------
    dict of str to Path
        The files written, by name relative to ``out_dir``.
    """
    out = Path(out_dir)
    figures = [render(plot, title, name) for name, title, plot in _plots(result)]
    page = render_sweep_report(result, figures)
    out.mkdir(parents=True, exist_ok=True)
    written: dict[str, Path] = {}
    pngs = {_png_name(f.name): f.png for f in figures if f.ok and f.png is not None}
    if pngs or (out / "figures").is_dir():  # replaced as a whole: none of an earlier sweep stays
        pngs = {name.removeprefix("figures/"): png for name, png in pngs.items()}
        found = write_folder(out / "figures", pngs, carry=False)
        written |= {f"figures/{name}": path for name, path in found.items()}
    written[REPORT] = atomic_write(out / REPORT, page)
    return written


def sweep_figures(result: SweepResult) -> dict[str, Plotter]:
    """The plots of a sweep's report by name: ``{name: plot(ax)}``."""
    return {name: plot for name, _, plot in _plots(result)}


def correlations(x: np.ndarray, y: np.ndarray) -> tuple[float, float]:
    """Pearson's r and Spearman's rho of ``x`` and ``y`` over the pairs where both are finite.

    >>> x = np.array([1.0, 2.0, 3.0, 4.0, np.nan])
    >>> [round(c, 12) for c in correlations(x, x**3)]   # monotone: rho = 1, r < 1
    [0.951369855792, 1.0]
    """
    from scipy.stats import rankdata

    keep = np.isfinite(x) & np.isfinite(y)
    x, y = x[keep], y[keep]
    if x.size < 3 or np.ptp(x) == 0 or np.ptp(y) == 0:
        return float("nan"), float("nan")
    return float(np.corrcoef(x, y)[0, 1]), float(np.corrcoef(rankdata(x), rankdata(y))[0, 1])


# -- what to plot --------------------------------------------------------------------------
def _varying_parameters(result: SweepResult) -> list[Any]:
    out = []
    for p in result.spec.parameters:
        x = result.column(p.path)
        if x.dtype != object and np.unique(x[np.isfinite(x)]).size >= 2:
            out.append(p)
    return out


def _varying_outputs(result: SweepResult) -> list[str]:
    out = []
    for path in result.spec.outputs:
        y = result.column(path)
        if y.dtype != object and np.isfinite(y).sum() >= 2 and np.nanmax(y) > np.nanmin(y):
            out.append(path)
    return out


def _plots(result: SweepResult) -> list[tuple[str, str, Plotter]]:
    """``(name, title, plot)`` for every figure of the report, in order."""
    spec = result.spec
    params, outputs = _varying_parameters(result), _varying_outputs(result)
    grid, shape = spec.design == "grid", spec.shape
    plots: list[tuple[str, str, Plotter]] = []

    def add(name: str, title: str, function: Callable[..., Any], *args: Any) -> None:
        plots.append((name, title, _bind(function, result, *args)))

    for o in outputs:
        if grid and len(params) == 1:
            p = params[0]
            add(f"{o}_vs_{p.path}", f"{o} against {p.path}", _line, p, o)
        elif grid and len(spec.parameters) == len(params) == 2 and min(shape) >= 2:
            p0, p1 = spec.parameters
            add(f"{o}_map", f"{o} over {p0.path} and {p1.path}", _contour, p0, p1, o)
            if min(shape) <= FAMILY_LINES:
                across, along = (p1, p0) if shape[1] <= shape[0] else (p0, p1)
                title = f"{o} against {along.path}, one line per {across.path}"
                add(f"{o}_vs_{along.path}", title, _family, along, across, o)
        else:
            for p in params:
                add(f"{o}_vs_{p.path}", f"{o} against {p.path}", _scatter, p, o)
        if not grid:
            add(f"{o}_histogram", f"distribution of {o}", _histogram, o)
            if params:
                add(
                    f"{o}_sensitivity", f"sensitivity of {o} (correlation)", _sensitivity, params, o
                )
    return plots[:MAX_FIGURES]


def _bind(function: Callable[..., Any], *args: Any) -> Plotter:
    return lambda ax: function(ax, *args)


# -- the plots -----------------------------------------------------------------------------
def _label(result: SweepResult, path: str) -> str:
    units = {p.path: p.unit for p in result.spec.parameters} | result.spec.output_units
    unit = units.get(path, "")
    return f"{path} [{unit}]" if unit else path


def _axis_scale(ax: Any, parameter: Any, axis: str = "x") -> None:
    """A log axis for a range with log spacing, labelled in plain numbers (60, not 6x10^1)."""
    if parameter.spacing != "log" or parameter.values is not None or parameter.distribution:
        return
    from matplotlib.ticker import FuncFormatter

    (ax.set_xscale if axis == "x" else ax.set_yscale)("log")
    which = ax.xaxis if axis == "x" else ax.yaxis
    lo, hi = sorted(abs(v) for v in (parameter.start, parameter.stop))
    few = hi / lo < 100  # under two decades: label 2 and 5 of each decade too

    def minor(v: float, _: Any) -> str:
        mantissa = round(v / 10 ** np.floor(np.log10(v)), 6)
        return f"{v:g}" if few and mantissa in (2, 5) else ""

    which.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
    which.set_minor_formatter(FuncFormatter(minor))


def _line(ax: Any, result: SweepResult, p: Any, o: str) -> Any:
    x, y = result.column(p.path), result.column(o)
    order = np.argsort(x, kind="stable")
    ax.plot(x[order], y[order], marker="o" if x.size <= 40 else None, markersize=4)
    _axis_scale(ax, p)
    ax.set_xlabel(_label(result, p.path))
    ax.set_ylabel(_label(result, o))
    ax.grid(True, alpha=0.3)
    return ax


def _grid_values(result: SweepResult, o: str) -> np.ndarray:
    """The output on the grid, shape (n0, n1); NaN where a point has no value (or none yet)."""
    z = np.full(result.spec.size, np.nan)
    index = np.array([r["index"] for r in result.records], dtype=int)
    z[index] = result.column(o)
    return z.reshape(result.spec.shape)


def _contour(ax: Any, result: SweepResult, p0: Any, p1: Any, o: str) -> Any:
    x, y = np.asarray(p0.grid(), float), np.asarray(p1.grid(), float)
    z = np.ma.masked_invalid(_grid_values(result, o)).T
    ax.set_facecolor("0.85")  # grey: no value there
    filled = ax.contourf(x, y, z, levels=14, cmap="viridis")
    lines = ax.contour(x, y, z, levels=filled.levels[::2], colors="k", linewidths=0.5)
    ax.clabel(lines, fontsize=7, fmt="%.4g")
    ax.figure.colorbar(filled, ax=ax, label=_label(result, o))
    _axis_scale(ax, p0, "x")
    _axis_scale(ax, p1, "y")
    ax.set_xlabel(_label(result, p0.path))
    ax.set_ylabel(_label(result, p1.path))
    return ax


def _family(ax: Any, result: SweepResult, along: Any, across: Any, o: str) -> Any:
    spec = result.spec
    z = _grid_values(result, o)
    if spec.parameters[0] is across:
        z = z.T  # rows: along, columns: across
    x = np.asarray(along.grid(), float)
    for j, value in enumerate(across.grid()):
        marker = "o" if x.size <= 40 else None
        ax.plot(x, z[:, j], marker=marker, markersize=3, label=format_value(value, across.unit))
    _axis_scale(ax, along)
    ax.set_xlabel(_label(result, along.path))
    ax.set_ylabel(_label(result, o))
    ax.legend(title=across.path, fontsize=7, title_fontsize=7)
    ax.grid(True, alpha=0.3)
    return ax


def _scatter(ax: Any, result: SweepResult, p: Any, o: str) -> Any:
    x, y = result.column(p.path), result.column(o)
    ax.scatter(x, y, s=6, alpha=min(1.0, max(0.15, 300 / max(x.size, 1))), rasterized=True)
    _axis_scale(ax, p)
    ax.set_xlabel(_label(result, p.path))
    ax.set_ylabel(_label(result, o))
    ax.grid(True, alpha=0.3)
    return ax


def _histogram(ax: Any, result: SweepResult, o: str) -> Any:
    y = result.column(o)
    y = y[np.isfinite(y)]
    bins = int(min(60, max(10, np.sqrt(y.size))))
    ax.hist(y, bins=bins, color="#1f5f99", alpha=0.8)
    for q, style in ((5, ":"), (50, "--"), (95, ":")):
        ax.axvline(np.percentile(y, q), color="k", linestyle=style, linewidth=1)
    ax.set_xlabel(_label(result, o))
    ax.set_ylabel("points")
    ax.set_title("dashed: median; dotted: 5 % and 95 %", fontsize=8)
    return ax


def _sensitivity(ax: Any, result: SweepResult, params: list[Any], o: str) -> Any:
    y = result.column(o)
    pairs = [correlations(result.column(p.path), y) for p in params]
    rows = np.arange(len(params))
    ax.barh(rows - 0.2, [r for r, _ in pairs], height=0.4, label="Pearson r")
    ax.barh(rows + 0.2, [rho for _, rho in pairs], height=0.4, label="Spearman rho")
    ax.set_yticks(rows, [p.path for p in params], fontsize=8)
    ax.set_xlim(-1, 1)
    ax.axvline(0, color="k", linewidth=0.8)
    ax.set_xlabel(f"correlation with {o}")
    ax.legend(fontsize=7)
    return ax


# -- the page ------------------------------------------------------------------------------
def render_sweep_report(
    result: SweepResult, figures: list[Figure], *, generated: datetime | None = None
) -> str:
    """The report of a sweep as one self-contained HTML5 page."""
    spec, model = result.spec, result.model
    when = (generated or datetime.now(UTC)).strftime("%Y-%m-%d %H:%M %Z").strip()
    parts = [
        "<header>",
        f"<h1>Sweep: {_text(model.title)}</h1>",
        f'<p class="reference">Reference: {_text(model.reference)}</p>' if model.reference else "",
        '<p class="meta">'
        f"<span>aerovib {_text(__version__)}</span><span>generated {_text(when)}</span>"
        f"<span>model file <code>{_text(model.source)}</code></span></p>",
        "</header>",
        '<section id="sweep"><h2>Sweep</h2>',
        _rows_table(["setting", "value"], _settings(result)),
        "</section>",
        '<section id="parameters"><h2>Parameters</h2>',
        _rows_table(["path", "unit", "values", "min", "max"], _parameter_rows(result)),
        "</section>",
        '<section id="outputs"><h2>Outputs</h2>',
        _rows_table(_output_header(result), _output_rows(result)),
        "</section>",
    ]
    if spec.design != "grid":
        parts += ['<section id="sensitivity"><h2>Sensitivity</h2>', _sensitivity_table(result)]
        parts.append("</section>")
    if result.failed:
        parts += [f'<section id="failed"><h2>Failed points ({len(result.failed):,})</h2>']
        parts.append(_failed_table(result))
        parts.append("</section>")
    parts.append('<section id="figures"><h2>Figures</h2>')
    if not figures:
        parts.append('<p class="empty">No output varies over the points: nothing to plot.</p>')
    for n, fig in enumerate(figures, 1):
        parts.append(_figure(fig, n))
    parts.append("</section>")
    tag = f'<span class="tag">{_text(model.source)}</span>'
    parts.append(f'<section id="model-file"><h2>Model file{tag}</h2>')
    parts.append(f"<pre>{_text(model.text)}</pre></section>")
    parts.append(
        "<footer>Generated by aerovib sweep. All values in SI units; every point's record, "
        f"errors included, is in {_records_name(result)}.</footer>"
    )
    return page(f"Sweep: {_text(model.title)}", parts)


def _settings(result: SweepResult) -> list[list[str]]:
    spec = result.spec
    rows = [
        ["design", spec.design],
        ["points", f"{spec.size:,}"],
        ["backend", f"{result.backend} ({result.workers} worker{'s' * (result.workers != 1)})"],
        ["succeeded", f"{result.succeeded:,}"],
        ["failed", f"{result.failed_points:,}"],
        ["computed in this run", f"{result.computed:,} in {result.elapsed:.3g} s"],
    ]
    if spec.design != "grid":
        rows.insert(2, ["samples, seed", f"{spec.samples:,}, {spec.seed}"])
    else:
        rows.insert(2, ["grid", " x ".join(str(n) for n in spec.shape)])
    return rows


def _parameter_rows(result: SweepResult) -> list[list[str]]:
    rows = []
    for p in result.spec.parameters:
        x = result.column(p.path)
        numeric = x.dtype != object and np.isfinite(x).any()
        lo = format_value(float(np.nanmin(x))) if numeric else "—"
        hi = format_value(float(np.nanmax(x))) if numeric else "—"
        rows.append([p.path, p.unit or "-", p.describe(), lo, hi])
    return rows


def _output_header(result: SweepResult) -> list[str]:
    head = ["path", "unit", "points", "min", "mean", "max", "std"]
    return head + (["5 %", "median", "95 %"] if result.spec.design != "grid" else [])


def _output_rows(result: SweepResult) -> list[list[str]]:
    rows = []
    sampled = result.spec.design != "grid"
    for path in result.spec.outputs:
        unit = result.spec.output_units.get(path, "") or "-"
        y = result.column(path)
        if y.dtype == object:
            shown = sorted({str(v) for v in y if v is not None})
            text = ", ".join(shown[:8]) + (", ..." if len(shown) > 8 else "")
            count = sum(v is not None for v in y)
            rows.append([path, unit, f"{count:,}", text, "", "", ""] + [""] * 3 * sampled)
            continue
        finite = y[np.isfinite(y)]
        if not finite.size:
            rows.append([path, unit, "0", "—", "—", "—", "—"] + ["—"] * 3 * sampled)
            continue
        std = finite.std(ddof=1) if finite.size > 1 else 0.0
        stats = [finite.min(), finite.mean(), finite.max(), std]
        if sampled:
            stats += list(np.percentile(finite, [5, 50, 95]))
        rows.append([path, unit, f"{finite.size:,}"] + [format_value(float(s)) for s in stats])
    return rows


def _sensitivity_table(result: SweepResult) -> str:
    params = _varying_parameters(result)
    outputs = _varying_outputs(result)
    if not params or not outputs:
        return '<p class="empty">No numeric parameter and output vary together.</p>'
    rows = []
    for o in outputs:
        y = result.column(o)
        cells = []
        for p in params:
            r, rho = correlations(result.column(p.path), y)
            cells.append(f"r = {_corr(r)}, rho = {_corr(rho)}")
        rows.append([o, *cells])
    note = (
        "<p class=\"meta\">Pearson's r (linear) and Spearman's rho (rank, any monotone "
        "relation) between each output and each parameter over the points with a value.</p>"
    )
    return _rows_table(["output", *[p.path for p in params]], rows) + note


def _corr(c: float) -> str:
    return "—" if not np.isfinite(c) else f"{c:+.3f}"


def _failed_table(result: SweepResult) -> str:
    rows = []
    for r in result.failed[:MAX_FAILED_ROWS]:
        values = ", ".join(f"{k} = {_short(v)}" for k, v in r["parameters"].items())
        rows.append([str(r["index"]), values, r["error"] or ""])
    more = len(result.failed) - MAX_FAILED_ROWS
    note = f'<p class="meta">and {more:,} more (see {_records_name(result)})</p>'
    return _rows_table(["index", "parameters", "error"], rows) + (note if more > 0 else "")


def _records_name(result: SweepResult) -> str:
    """Where the records are: sweep.jsonl, or the Parquet parts in records/."""
    return "records/*.parquet" if getattr(result, "format", None) == "parquet" else "sweep.jsonl"


def _short(value: Any) -> str:
    return format_value(value) if isinstance(value, float) else str(value)


def _rows_table(head: list[str], rows: list[list[str]]) -> str:
    """A table; the first column (a path or a name) may wrap, the values do not."""
    th = "".join(f"<th>{_text(h)}</th>" for h in head)
    body = "".join(
        f"<tr><td>{_text(row[0])}</td>"
        + "".join(f'<td class="{_cell_class(c)}">{_text(c)}</td>' for c in row[1:])
        + "</tr>"
        for row in rows
    )
    return f"<table><thead><tr>{th}</tr></thead><tbody>{body}</tbody></table>"


def _cell_class(text: str) -> str:
    return "value long" if len(text) > 40 else "value"


def _figure(fig: Figure, n: int) -> str:
    caption = f"<strong>Figure {n}.</strong> {_text(fig.title)}"
    if fig.ok and fig.svg is not None:
        plot, cls = _scoped_svg(fig.svg, f"f{n}-"), "figure"
        caption += f' <span class="file">{_text(_png_name(fig.name))}</span>'
    else:
        plot, cls = f"Figure could not be drawn: {_text(fig.error)}", "figure failed"
    return figure_element(fig, cls, plot, caption)


def _png_name(name: str) -> str:
    safe = re.sub(r"[^A-Za-z0-9_.-]+", "_", name).strip("._") or "figure"
    return f"figures/sweep_{safe}.png"
