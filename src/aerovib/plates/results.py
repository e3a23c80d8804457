"""The result of the plate modal analysis: frequencies with error bounds, and mode shapes."""

from __future__ import annotations

import functools
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..results import Result, new_axes, value

__all__ = ["PlateModes", "PlateProperties"]

FIGURES = 4
"""How many mode shapes a report draws."""


@dataclass(frozen=True)
class PlateModes(Result):
    """Natural frequencies and mode shapes of a plate, by finite elements."""

    element: str = value("", "argyris (quintic, C1) or morley (quadratic, nonconforming)")
    natural_frequencies_rad_s: np.ndarray = value("rad/s", "omega_n, rigid-body modes (0) first")
    natural_frequencies_hz: np.ndarray = value("Hz", "f_n = omega_n / 2 pi")
    fundamental_frequency_hz: float | None = value("Hz", "lowest nonzero natural frequency")
    rigid_body_modes: int = value("", "modes of zero frequency")
    error_estimates: np.ndarray = value("", "bound on the relative error of each frequency")
    frequency_parameters: np.ndarray | None = value(
        "",
        "lambda_n = omega_n a^2 sqrt(rho h / D), a the root chord (the rectangle's length); "
        "isotropic plates of constant thickness",
    )
    elements: int = value("", "cells along the longer side of the finest mesh")
    meshes: list = value("", "cells along the longer side of each mesh solved", table=False)
    triangles: int = value("", "triangles of the finest mesh")
    dofs: int = value("", "degrees of freedom of the finest mesh (after the supports)")
    x: np.ndarray = value("m", "chordwise positions where the mode shapes are sampled")
    y: np.ndarray = value("m", "spanwise positions where the mode shapes are sampled")
    mesh_triangles: np.ndarray = value("", "triangles of the sample points (indices)", table=False)
    mode_shapes: np.ndarray = value(
        "1/sqrt(kg)",
        "w at (x, y), unit modal mass, one list per mode (Python: a column each, [:, j])",
        rows=True,
        dims=("point", "mode"),
    )

    def plot(self, ax: Any = None, mode: int | None = None) -> Any:
        """Contours of a mode shape over the planform (default: the first elastic mode)."""
        ax = new_axes(ax)
        index = self.rigid_body_modes if mode is None else mode - 1
        index = min(index, self.mode_shapes.shape[1] - 1)
        shape = np.asarray(self.mode_shapes[:, index])
        peak = float(np.max(np.abs(shape))) or 1.0
        levels = np.linspace(-1.0, 1.0, 21)
        filled = ax.tricontourf(
            self.x, self.y, self.mesh_triangles, shape / peak, levels=levels, cmap="RdBu_r"
        )
        ax.tricontour(
            self.x,
            self.y,
            self.mesh_triangles,
            shape / peak,
            levels=[0.0],
            colors="k",
            linewidths=0.8,
        )  # the nodal lines
        ax.figure.colorbar(filled, ax=ax, label="w (scaled to peak 1)")
        f = self.natural_frequencies_hz[index]
        ax.set_title(f"Mode {index + 1}: {f:.4g} Hz ({self.element}, nodal lines black)")
        ax.set_xlabel("x (chordwise) [m]")
        ax.set_ylabel("y (spanwise) [m]")
        ax.set_aspect("equal")
        return ax

    def figures(self) -> dict[str, Callable[[Any], Any]]:
        """The first few elastic mode shapes, one figure each."""
        first = self.rigid_body_modes
        last = min(self.mode_shapes.shape[1], first + FIGURES)
        modes = range(first + 1, last + 1)
        return {f"mode_{n}": functools.partial(self.plot, mode=n) for n in modes}

    def summary(self) -> list[tuple[str, str, str]]:
        rows = super().summary()
        for i, (f, e) in enumerate(
            zip(self.natural_frequencies_hz, self.error_estimates, strict=True)
        ):
            rows.append((f"mode {i + 1}", f"{f:.6g} Hz", f"relative error below {e:.1e}"))
        return rows


@dataclass(frozen=True)
class PlateProperties(Result):
    """The properties of a plate and its lowest five modes."""

    kind: str = value("", "plate")
    planform_area: float = value("m^2", "area of the planform")
    mass: float = value("kg", "mass of the plate (without point masses)")
    flexural_rigidity: float | None = value(
        "N*m", "D = E h^3 / (12 (1 - nu^2)) (isotropic, constant thickness)"
    )
    natural_frequencies_rad_s: np.ndarray = value("rad/s", "the lowest five omega_n")
    natural_frequencies_hz: np.ndarray = value("Hz", "the lowest five f_n")
    fundamental_frequency_hz: float | None = value("Hz", "lowest nonzero natural frequency")
    error_estimates: np.ndarray = value("", "bound on the relative error of each frequency")
    modes: Any = value("", "the lowest five modes", table=False)

    def to_dict(self, path: str = "", arrays: dict | None = None) -> dict:
        d = super().to_dict(path, arrays)
        d.pop("modes")
        return d

    def plot(self, ax: Any = None) -> Any:
        """The first elastic mode shape."""
        return self.modes.plot(ax)
