"""Mode shapes drawn as lines over the DOFs, and the report's picklable plot of them.

A plot module apart from :mod:`aerovib.mdof.modal`, without scipy: the report's figure
process (:mod:`aerovib.report.figure_process`) unpickles :class:`ModeShapeLines` in 0.04 s,
where importing the modal analysis takes 0.3 s.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from typing import Any

import numpy as np

from ..results import new_axes

__all__ = [
    "PLOT_POINTS",
    "ModeShapeLines",
    "ModeShapesPlot",
    "mode_shape_lines",
    "mode_shapes_plot",
    "plot_mode_shapes",
]

PLOT_POINTS = 2000
"""At most this many points are drawn per mode shape (its min/max envelope beyond)."""


@dataclass(frozen=True, eq=False)
class ModeShapesPlot:
    """``plot(ax)`` drawing :func:`plot_mode_shapes`.

    Its ``figure_key`` is its inputs, so that the report draws the system's mode shapes and
    those of its ``modes`` analysis once. It pickles as the lines it draws
    (:class:`ModeShapeLines`: each mode's envelope, at most :data:`PLOT_POINTS` points),
    not as the shapes: for the report's figure process, the plot of a 1e6-DOF chain's modes
    pickles to about 0.2 MB instead of 80 MB.
    """

    frequencies_rad_s: np.ndarray
    shapes: np.ndarray
    coordinates: tuple[str, ...] = ()

    @property
    def figure_key(self) -> tuple:
        return ("mode_shapes", self.frequencies_rad_s, self.shapes, self.coordinates)

    def lines(self) -> ModeShapeLines:
        """What the plot draws."""
        return mode_shape_lines(self.frequencies_rad_s, self.shapes, list(self.coordinates))

    def __call__(self, ax: Any = None) -> Any:
        return self.lines()(ax)

    def __reduce__(self) -> tuple:
        drawn = self.lines()
        return ModeShapeLines, tuple(getattr(drawn, f.name) for f in fields(drawn))


def mode_shapes_plot(
    frequencies_rad_s: np.ndarray, shapes: np.ndarray, coordinates: list[str] | None
) -> ModeShapesPlot:
    """The report's ``plot(ax)`` of these mode shapes (:class:`ModeShapesPlot`)."""
    return ModeShapesPlot(frequencies_rad_s, shapes, tuple(coordinates or ()))


@dataclass(frozen=True)
class ModeShapeLines:
    """The lines of a mode-shape plot, ready to draw: ``drawing(ax)`` draws them.

    Attributes
    ----------
    lines : tuple of (x, y, label)
        One per mode drawn: the DOF numbers kept (all of them, or the min/max envelope's),
        the shape there scaled to a peak of 1, and the legend's label.
    dof, count : int
        The model's DOFs and the modes it has (the title says how many are drawn).
    coordinates : tuple of str
        Names of the DOFs (ticks of a small model), or empty.
    """

    lines: tuple[tuple[np.ndarray, np.ndarray, str], ...]
    dof: int
    count: int
    coordinates: tuple[str, ...] = ()

    def __call__(self, ax: Any = None) -> Any:
        ax = new_axes(ax)
        dof = self.dof
        for x, y, label in self.lines:
            ax.plot(x, y, "o-" if dof <= 30 else "-", ms=4, label=label)
        ax.axhline(0, color="0.6", lw=0.8)
        if dof <= 30:
            index = np.arange(dof)
            names = self.coordinates or [str(i) for i in index]
            ax.set_xticks(index, names)
        what = "coordinate" if self.coordinates and dof <= 30 else "DOF"
        enveloped = f"{what} (min/max envelope of all {dof})"
        ax.set_xlabel(what if dof <= PLOT_POINTS else enveloped)
        ax.set_ylabel("mode shape (peak 1)")
        shown = len(self.lines)
        more = f" (first {shown} of {self.count})" if self.count > shown else ""
        ax.set_title("Mode shapes" + more)
        ax.legend(loc="best", fontsize=8)
        return ax


def mode_shape_lines(
    frequencies_rad_s: np.ndarray,
    shapes: np.ndarray,
    coordinates: list[str] | None = None,
    max_modes: int = 6,
) -> ModeShapeLines:
    """The lines :func:`plot_mode_shapes` draws: the first ``max_modes`` modes, each through
    its min/max envelope (:func:`_envelope`) when the model has more than
    :data:`PLOT_POINTS` DOFs, scaled to a peak of 1."""
    shapes = np.asarray(shapes)
    shapes = shapes[:, None] if shapes.ndim == 1 else shapes
    dof, count = shapes.shape  # one column per mode
    lines = []
    for j, (x, y) in enumerate(_envelope(np.real(shapes[:, :max_modes].T), PLOT_POINTS // 2 - 1)):
        peak = np.max(np.abs(y), initial=0.0)  # the envelope keeps each mode's extremes
        w = frequencies_rad_s[j]
        label = f"mode {j + 1}: {w / (2 * math.pi):.4g} Hz" if w > 0 else f"mode {j + 1}: rigid"
        lines.append((x, y / (peak if peak else 1.0), label))
    return ModeShapeLines(tuple(lines), dof, count, tuple(coordinates or ()))


def plot_mode_shapes(
    frequencies_rad_s: np.ndarray,
    shapes: np.ndarray,
    coordinates: list[str] | None = None,
    ax: Any = None,
    max_modes: int = 6,
) -> Any:
    """Mode shapes (one column per mode) as lines over the DOFs, each scaled to a peak of 1.

    Small models get a marker per DOF (named by ``coordinates``); a model of more than
    :data:`PLOT_POINTS` DOFs is drawn through its min/max envelope (:func:`_envelope`), at
    most that many points per line, which traces each column's span exactly.
    """
    return mode_shape_lines(frequencies_rad_s, shapes, coordinates, max_modes)(ax)


def _envelope(rows: np.ndarray, columns: int) -> list[tuple[np.ndarray, np.ndarray]]:
    """Each row's points that its min/max envelope over ``columns`` equal columns keeps.

    The DOFs are cut into at most ``columns`` runs of equal length (the last shorter); in each, the
    lowest and the highest point are kept, in their order, with the first and last DOF:
    at most 2 columns + 2 points, whose line spans in each column exactly what the whole
    row's does. A row of at most :data:`PLOT_POINTS` DOFs is kept whole. One pass over all
    rows (no loop over the DOFs).
    """
    count, dof = rows.shape
    everything = np.arange(dof)
    if dof <= PLOT_POINTS:
        return [(everything, row) for row in rows]
    width = -(-dof // columns)
    columns = -(-dof // width)  # none left empty
    padded = np.empty((count, columns * width))
    padded[:, :dof] = rows
    padded[:, dof:] = rows[:, -1:]  # repeats of the last point change no extreme
    blocks = padded.reshape(count, columns, width)
    start = np.arange(columns) * width
    low = np.minimum(start + np.argmin(blocks, axis=2), dof - 1)
    high = np.minimum(start + np.argmax(blocks, axis=2), dof - 1)
    out = []
    for j in range(count):
        keep = np.unique(np.r_[0, dof - 1, low[j], high[j]])
        out.append((keep, rows[j, keep]))
    return out
