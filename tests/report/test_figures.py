"""Lines of big models are drawn as their min/max envelope per pixel column (report.figures)."""

import numpy as np
import pytest

from aerovib.report.figures import COLUMNS, envelope, render


def column_extremes(x, y, columns):
    """Per column of the x range, the lowest and highest y (a plain loop: the reference)."""
    low, span = x.min(), x.max() - x.min()
    column = np.minimum(((x - low) / span * columns).astype(int), columns - 1)
    return {c: (y[column == c].min(), y[column == c].max()) for c in np.unique(column)}


@pytest.mark.parametrize("decreasing", [False, True])
def test_the_envelope_keeps_each_columns_extremes_exactly(decreasing):
    rng = np.random.default_rng(7)
    n, columns = 200_000, 300
    x = np.sort(rng.uniform(0, 5, n))
    y = np.cumsum(rng.standard_normal(n))  # a random walk: extremes anywhere
    if decreasing:
        x, y = x[::-1].copy(), y[::-1].copy()
    ex, ey = envelope(x, y, columns)
    assert len(ex) <= 2 * columns + 2
    assert (ex[0], ey[0], ex[-1], ey[-1]) == (x[0], y[0], x[-1], y[-1])
    # only points of the curve, in its order
    where = np.searchsorted(x, ex) if not decreasing else n - 1 - np.searchsorted(x[::-1], ex)
    assert np.array_equal(x[where], ex) and np.array_equal(y[where], ey)
    assert np.all(np.diff(where) > 0)
    kept = column_extremes(ex, ey, columns)
    assert kept == column_extremes(x, y, columns)  # every column's span, to the bit


def test_curves_it_cannot_thin_are_kept_whole():
    x = np.linspace(0, 1, 5_000)
    short = envelope(x[:100], x[:100], 100)
    assert len(short[0]) == 100
    loop = np.cos(40 * x), np.sin(40 * x)  # a phase plane: x goes back and forth
    assert len(envelope(*loop, 100)[0]) == 5_000
    gap = np.where(x > 0.5, np.nan, x)
    assert len(envelope(x, gap, 100)[0]) == 5_000


def test_a_million_point_line_is_drawn_small():
    x = np.linspace(0, 1, 1_000_000)
    y = np.sin(2 * np.pi * 3 * x) + 1e-3 * np.cos(2 * np.pi * 4000 * x)
    seen = {}

    def plot(ax):
        ax.plot(x, y)
        ax.plot([0.5], [0.5], "x")  # a marker is left alone
        seen["ax"] = ax

    figure = render(plot, "big")
    assert figure.ok and len(figure.svg) < 300_000
    line, marker = seen["ax"].get_lines()
    assert len(line.get_xdata()) <= 2 * COLUMNS + 2 and len(marker.get_xdata()) == 1
    assert line.get_ydata().max() == y.max() and line.get_ydata().min() == y.min()


def test_plots_of_one_figure_key_are_drawn_once(monkeypatch):
    """The system's mode shapes and those of its modes analysis are one drawing: rendered
    once, shown once in the report (the second a note), written under both file names."""
    from aerovib.model.loader import loads, run
    from aerovib.report import figures
    from aerovib.report.html import render_report

    drawn = []
    real = figures.render

    def counting(plotter, title, name="plot", formats=figures.FORMATS):
        drawn.append(title)
        return real(plotter, title, name, formats)

    monkeypatch.setattr(figures, "render", counting)
    model = loads(
        '[system]\nkind = "mdof"\nmasses = [2.0, 1.0]\n'
        "stiffness_matrix = [[3.0, -1.0], [-1.0, 1.0]]\n"
        '[[analysis]]\nkind = "modes"\n'
    )
    result = run(model)
    rendered = figures.render_figures(result)
    assert drawn == ["System (mdof): plot", "1. modes: mac"]
    (system,), (shapes, mac) = rendered[figures.SYSTEM], rendered[0]
    assert (shapes.name, shapes.title) == ("mode_shapes", "1. modes: mode shapes")
    assert (shapes.svg, shapes.png) == (system.svg, system.png) and mac.svg != system.svg
    page = render_report(result, rendered)
    assert page.count("<svg") == 2 and "drawn in Figure 1, above" in page
    # a plot of another key (other shapes) is drawn
    other = {"mode_shapes": result.analyses[0].result.mode_shapes[:, ::-1].copy()}
    assert not figures.same_key(
        result.properties.figures()["plot"].figure_key,
        ("mode_shapes", result.properties.natural_frequencies_rad_s, other["mode_shapes"], ()),
    )


def test_the_one_pass_layout_gives_tight_layouts_margins():
    # figures._tight_layout runs the first of TightLayoutEngine's two passes; for the whole
    # figure the second gives the same margins (checked on every figure of the examples when
    # it was written); here on figures with long tick labels, a legend and a title
    import matplotlib
    from matplotlib.figure import Figure
    from matplotlib.layout_engine import TightLayoutEngine

    from aerovib.report import figures

    def plot(ax):
        ax.semilogy(np.linspace(0, 1e4, 50), np.logspace(-9, 3, 50), label="a long label")
        ax.set(xlabel="frequency [rad/s]", ylabel="amplitude [m]", title="a title")
        ax.legend()

    margins = []
    for layout in (lambda fig: TightLayoutEngine().execute(fig), figures._tight_layout):
        with matplotlib.rc_context(figures._RC):
            fig = Figure(figsize=figures.FIGSIZE, dpi=figures.DPI)
            plot(fig.add_subplot())
            layout(fig)
            p = fig.subplotpars
            margins.append((p.left, p.bottom, p.right, p.top))
            assert fig.get_layout_engine() is None  # no layout again at each save
    assert margins[1] == pytest.approx(margins[0], rel=1e-12, abs=1e-12)
    assert margins[0] != pytest.approx((0.125, 0.11, 0.9, 0.88))  # the layout moved them


def test_log_axes_are_labelled_in_plain_text_with_superscripts():
    """figures._plain_log_labels: a base-10 log axis's labels are plain text (10⁻¹, 2×10⁻¹,
    −10²), as matplotlib's mathtext labels read, so that drawing parses no mathtext; a
    linear axis and another base keep their labels."""
    import matplotlib
    from matplotlib.figure import Figure

    from aerovib.report import figures

    with matplotlib.rc_context(figures._RC):
        fig = Figure(figsize=figures.FIGSIZE, dpi=figures.DPI)
        log, short, other = fig.add_subplot(131), fig.add_subplot(132), fig.add_subplot(133)
        log.loglog([1e-2, 1e3], [1e-1, 10.0])
        short.semilogx([0.15, 0.45], [-3.0, 2.0])  # within a decade: minor labels 2×10⁻¹...
        short.set_yscale("symlog")
        other.semilogy([1.0, 100.0], [1.0, 1e4], base=2)
        before = {id(a): type(a.yaxis.get_major_formatter()) for a in (short, other)}
        figures._plain_log_labels(fig)
        fig.canvas.draw()

    def labels(axis):
        return [t.get_text() for t in axis.get_ticklabels(which="both") if t.get_text()]

    assert {"10⁻²", "10⁰", "10²"} <= set(labels(log.xaxis))
    assert "10⁻¹" in labels(log.yaxis) and not any("$" in t for t in labels(log.yaxis))
    assert {"2×10⁻¹", "3×10⁻¹", "4×10⁻¹"} <= set(labels(short.xaxis))
    assert "−10⁰" in labels(short.yaxis)  # symlog: negative powers with a minus sign
    assert type(short.yaxis.get_major_formatter()) is not before[id(short)]
    assert type(other.yaxis.get_major_formatter()) is before[id(other)]  # base 2: as it was
    assert all(t.startswith("$") for t in labels(other.yaxis))
