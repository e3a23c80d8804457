r"""Test-analysis correlation: measured modes paired with model modes by MAC.

MAC_ij = |phi_t,i^H phi_m,j|^2 / ((phi_t,i^H phi_t,i)(phi_m,j^H phi_m,j)) (Allemang & Brown,
Proc. IMAC 1, 1982); each test mode is paired with the model mode of highest MAC (pairs
below :data:`PAIRING_MAC` are left unpaired). The coordinate MAC of sensor s over the pairs,

.. math:: \mathrm{CoMAC}_s = \frac{(\sum_r |\phi_{t,sr} \phi_{m,sr}|)^2}
          {\sum_r \phi_{t,sr}^2 \sum_r \phi_{m,sr}^2},

flags the sensors where test and model disagree (Lieven & Ewins, "Spatial correlation of
mode shapes, the coordinate modal assurance criterion", Proc. IMAC 6, 1988).

The model-file analysis of an MDOF model against a test is
:func:`aerovib.mdof.correlation.correlation` (``kind = "correlation"``).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import ModelError
from ..numerics.assurance import mac, plot_mac
from ..results import Result, value
from .modes import IdentifiedModes

__all__ = ["PAIRING_MAC", "Correlation", "correlate_modes"]

PAIRING_MAC = 0.6
"""Least MAC for a test mode and a model mode to be paired."""


@dataclass(frozen=True)
class Correlation(Result):
    """Measured modes against model modes: MAC matrix, pairs, frequency errors, CoMAC."""

    mac: np.ndarray = value("", "MAC[test mode, model mode]", table=False)
    pairs: list = value(
        "", "model mode (from 0) paired with each test mode (null: none)", table=False
    )
    test_frequencies_hz: np.ndarray = value("Hz", "measured natural frequencies")
    model_frequencies_hz: np.ndarray = value("Hz", "paired model natural frequencies")
    frequency_errors: np.ndarray = value("", "(model - test) / test for each pair")
    paired_mac: np.ndarray = value("", "MAC of each pair")
    comac: np.ndarray = value("", "coordinate MAC of each sensor over the pairs")
    sensors: tuple = value("", "the sensors (rows of the shapes)", table=False)
    test_damping_ratios: np.ndarray | None = value("", "measured damping ratios")
    test_modes: IdentifiedModes | None = value("", "the identified test modes", table=False)

    def figures(self) -> dict[str, Any]:
        out = {"MAC matrix": self.plot}
        if self.test_modes is not None:
            out["stabilization diagram"] = self.test_modes.plot
        return out

    def summary(self) -> list[tuple[str, str, str]]:
        rows = []
        for t, (f, m, e, c) in enumerate(
            zip(
                self.test_frequencies_hz,
                self.pairs,
                self.frequency_errors,
                self.paired_mac,
                strict=True,
            )
        ):
            if m is None:
                rows.append(
                    (
                        f"test mode {t + 1}",
                        f"{f:.6g} Hz, unpaired",
                        f"no model mode with MAC >= {PAIRING_MAC}",
                    )
                )
            else:
                rows.append(
                    (
                        f"test mode {t + 1}",
                        f"{f:.6g} Hz: model mode {m + 1} {e:+.2%}, MAC {c:.3f}",
                        "paired model mode, frequency error (model - test) / test, MAC",
                    )
                )
        for name, v in zip(self.sensors, self.comac, strict=True):
            rows.append((f"CoMAC {name}", f"{v:.4f}", "coordinate MAC over the pairs"))
        return rows

    def plot(self, ax: Any = None) -> Any:
        """The MAC matrix, test modes against model modes."""
        return plot_mac(self.mac, ax, rows="test mode", columns="model mode", title=None)


def correlate_modes(
    test_frequencies_hz: np.ndarray,
    test_shapes: np.ndarray,
    model_frequencies_hz: np.ndarray,
    model_shapes: np.ndarray,
    sensors: tuple[str, ...] | None = None,
) -> Correlation:
    """Pair test and model modes by MAC; shapes are columns over the same sensors.

    ``model_shapes`` must already be reduced to the sensors (the rows of ``test_shapes``),
    e.g. ``phi[sensor_dofs, :]``.
    """
    t = np.asarray(test_shapes)
    m = np.asarray(model_shapes)
    if t.ndim != 2 or m.ndim != 2 or t.shape[0] != m.shape[0]:
        raise ModelError(
            f"shapes: test {t.shape} and model {m.shape} must be columns over the same sensors"
        )
    ft = np.asarray(test_frequencies_hz, dtype=float)
    fm = np.asarray(model_frequencies_hz, dtype=float)
    if ft.size != t.shape[1] or fm.size != m.shape[1]:
        raise ModelError("frequencies: one per mode-shape column")
    matrix = mac(t, m)
    best = np.argmax(matrix, axis=1)
    ok = matrix[np.arange(ft.size), best] >= PAIRING_MAC
    pairs = np.where(ok, best, -1)
    paired_f = np.where(ok, fm[best], np.nan)
    errors = np.where(ok, (paired_f - ft) / ft, np.nan)
    paired_mac = np.where(ok, matrix[np.arange(ft.size), best], np.nan)
    tt, mm = t[:, ok], m[:, best[ok]]
    tt = tt / np.linalg.norm(tt, axis=0)  # CoMAC weighs the pairs alike: unit columns
    mm = mm / np.linalg.norm(mm, axis=0)
    if tt.shape[1]:
        with np.errstate(invalid="ignore", divide="ignore"):  # NaN at a sensor at rest
            comac = np.sum(np.abs(tt * np.conj(mm)), axis=1) ** 2 / (
                np.sum(np.abs(tt) ** 2, axis=1) * np.sum(np.abs(mm) ** 2, axis=1)
            )
    else:
        comac = np.full(t.shape[0], np.nan)
    return Correlation(
        mac=matrix,
        pairs=[int(p) if p >= 0 else None for p in pairs],
        test_frequencies_hz=ft,
        model_frequencies_hz=paired_f,
        frequency_errors=errors,
        paired_mac=paired_mac,
        comac=comac,
        sensors=tuple(sensors or (f"sensor {s + 1}" for s in range(t.shape[0]))),
    )
