r"""Identification of an sdof system from measured data: a free decay or a receptance FRF.

**Free decay** (:func:`decay`). Two independent estimates, both reported:

* the logarithmic decrement (Rao, *Mechanical Vibrations*, 6th ed., section 2.6): successive
  extrema of x(t) - x_offset shrink by e^{-delta/2} every half cycle, so

  .. math:: \delta = \frac{1}{n}\ln\frac{x_0}{x_n},\qquad
            \zeta = \frac{\delta}{\sqrt{4\pi^2 + \delta^2}}.

  The extrema are read from the data: about each one, c0 + c1 cos(omega_d u) + c2 sin(omega_d u)
  is fitted by least squares to the samples within a quarter period, with Hann weights
  (noise is averaged, the extremum is interpolated between samples; omega_d comes from the fit
  below, the heights only from the data). For a damped record these local extrema differ
  from the true ones by a factor common to all, which cancels. Peak-to-trough heights
  h_j = |x_j - x_{j+1}| are used, so an offset cancels exactly (h_{j+1}/h_j = e^{-delta/2}
  holds for the heights as for the amplitudes). delta is the slope of ln h_j against the
  half-cycle count, by least squares weighted by the inverse standard errors; on noise-free
  data it equals the two-point formula above (to 1e-8 at 200 samples per cycle). Only the
  extrema that stand clear of the noise are used (``cycles_used``). The damped frequency from
  the spacing of the extrema is pi over the mean half period.
* a nonlinear least-squares fit (:func:`scipy.optimize.least_squares`) of the free response

  .. math:: x(t) = A e^{-\sigma\tau}\cos(\omega_d\tau - \phi) + x_{offset},\qquad
            \tau = t - t_0

  (t_0 the first sample), started from the strongest spectral line and the best decay rate on
  a grid; then zeta = sigma / omega_n and omega_n = sqrt(sigma^2 + omega_d^2). This uses
  every sample and is the more precise under noise: it gives the headline values.

**Receptance** (:func:`frf`), H = X/F = 1/(k - m w^2 + i c w) (Rao section 3.4):

* peak picking with the half-power points: the peak |H|_max at w_peak, the frequencies w_1 < w_2
  where |H| = |H|_max / sqrt(2), and zeta = (w_2 - w_1) / (2 w_n) with w_n = w_peak (Rao's
  light-damping result, error about 2 zeta^2). 1/|H|^2 = (k - m w^2)^2 + (c w)^2 is a quadratic
  in w^2, so the peak and the crossings are read on local quadratics in w^2 (through three
  samples, then by least squares over 1/8 of the bandwidth against noise): exact for an sdof
  receptance. Peak picking uses a few samples only and so carries their noise.
* a least-squares fit of H (complex when the phase is given, the magnitude otherwise) with
  relative residuals H_fit/H - 1, giving k, m, c and so w_n = sqrt(k/m), zeta = c / 2 sqrt(k m).
  It starts from the linear least-squares solution of 1/H = k - m w^2 + i c w (Levy's method)
  or of 1/|H|^2, so it needs no guess.

Data files are CSV with a header row, read by :func:`aerovib.io.tables.read_csv` (also
``aerovib.sdof.identify.read_csv``); the model-file analysis is
:func:`identification` (``kind = "identify"``).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Annotated, Any, Literal

import numpy as np
from pydantic import Field

from ..errors import AnalysisError, ModelError, Problem
from ..io.tables import describe_header, read_columns, read_csv
from ..results import Result, new_axes, value
from ..schema import DataFile, analysis
from ..units import to_si
from .system import SDOF, rotational_rows

__all__ = [
    "DecayFit",
    "FrfFit",
    "Identification",
    "decay",
    "fit_file",
    "frf",
    "identification",
    "read_csv",
]

MIN_SAMPLES = 8
MIN_SAMPLES_PER_CYCLE = 10
MIN_SNR = 5.0
"""A peak-to-trough height is used while it is at least this many standard errors."""

FRF_FIT_LIMIT = 0.25
"""An FRF fit whose RMS relative residual exceeds this is refused (AnalysisError)."""

_TOL = {"ftol": 1e-12, "xtol": 1e-12, "gtol": 1e-12}


@dataclass(frozen=True)
class Identification(Result):
    """What every identification gives (docs/model-reference.md, sdof ``identify``)."""

    natural_frequency_rad_s: float = value("rad/s", "identified omega_n (least-squares fit)")
    natural_frequency_hz: float = value("Hz", "omega_n / 2 pi")
    damped_frequency_rad_s: float | None = value("rad/s", "omega_d = omega_n sqrt(1 - zeta^2)")
    damped_frequency_hz: float | None = value("Hz", "omega_d / 2 pi")
    damping_ratio: float = value("", "identified zeta (least-squares fit)")
    fit_error: float = value("", "normalized RMS residual of the fit (0: a perfect fit)")


def _frequencies(wn: float, zeta: float) -> dict[str, float | None]:
    wd = wn * math.sqrt((1 - zeta) * (1 + zeta)) if abs(zeta) < 1 else None
    return {
        "natural_frequency_rad_s": wn,
        "natural_frequency_hz": wn / (2 * math.pi),
        "damped_frequency_rad_s": wd,
        "damped_frequency_hz": wd / (2 * math.pi) if wd is not None else None,
    }


# -- free decay -------------------------------------------------------------------------------


@dataclass(frozen=True)
class DecayFit(Identification):
    """Natural frequency and damping identified from a free decay (see :func:`decay`)."""

    damping_ratio_fit: float = value("", "zeta = sigma / omega_n of the least-squares fit")
    damping_ratio_log_decrement: float = value("", "zeta = delta / sqrt(4 pi^2 + delta^2)")
    log_decrement: float = value("", "delta = (1/n) ln(x_0 / x_n), from the extrema")
    cycles_used: float = value("", "n: cycles spanned by the extrema used for delta")
    damped_frequency_peaks_rad_s: float = value("rad/s", "omega_d from the spacing of extrema")
    decay_rate: float = value("1/s", "sigma = zeta omega_n of the fit")
    amplitude: float = value("m", "A of the fit, at the first sample")
    phase: float = value("rad", "phi of the fit, at the first sample")
    offset: float = value("m", "x_offset of the fit (the rest position)")
    noise_rms: float = value("m", "RMS of the fit residual")
    mass: float | None = value("kg", "the known mass (when given)")
    stiffness: float | None = value("N/m", "k = m omega_n^2 (when the mass is given)")
    damping: float | None = value("N s/m", "c = 2 zeta m omega_n (when the mass is given)")
    coordinate: str = value("", "translation or rotation", default="translation", table=False)
    time: np.ndarray = value("s", "sample times", table=False)
    displacement: np.ndarray = value("m", "measured x(t)", table=False)
    fitted_displacement: np.ndarray = value("m", "x(t) of the fit", table=False)
    peak_times: np.ndarray = value("s", "times of the extrema used", table=False)
    peak_values: np.ndarray = value(
        "m", "the extrema used, interpolated by local sinusoid fits", table=False
    )

    def summary(self) -> list[tuple[str, str, str]]:
        rows = super().summary()
        return rotational_rows(rows) if self.coordinate == "rotation" else rows

    def figures(self) -> dict[str, Any]:
        return {"fit": self.plot, "log_decrement": self.plot_log_decrement}

    def plot(self, ax: Any = None) -> Any:
        """The record, the fitted decay with its envelope, and the extrema used."""
        ax = new_axes(ax)
        unit = "rad" if self.coordinate == "rotation" else "m"
        t0 = self.time[0]
        env = self.amplitude * np.exp(-self.decay_rate * (self.time - t0))
        ax.plot(self.time, self.displacement, ".", ms=2.5, color="0.45", label="data")
        ax.plot(self.time, self.fitted_displacement, color="C0", lw=1.2, label="fit")
        ax.plot(self.time, self.offset + env, "--", color="C1", lw=0.9, label="envelope")
        ax.plot(self.time, self.offset - env, "--", color="C1", lw=0.9)
        ax.plot(self.peak_times, self.peak_values, "o", ms=4, mfc="none", color="C3",
                label="extrema used")  # fmt: skip
        ax.set_xlabel("time [s]")
        ax.set_ylabel(f"displacement [{unit}]")
        ax.set_title(
            f"Free decay: ζ = {self.damping_ratio:.4g} (fit), "
            f"{self.damping_ratio_log_decrement:.4g} (log decrement)"
        )
        ax.legend(loc="best")
        return ax

    def plot_log_decrement(self, ax: Any = None) -> Any:
        """ln of the peak-to-trough heights against cycles: a line of slope -delta."""
        ax = new_axes(ax)
        heights = np.abs(np.diff(self.peak_values))
        cycles = 0.5 * np.arange(heights.size)
        ax.plot(cycles, np.log(heights), "o", color="C3", label="ln |x_j - x_{j+1}|")
        intercept = np.average(np.log(heights) + self.log_decrement * cycles, weights=heights**2)
        ax.plot(cycles, intercept - self.log_decrement * cycles, color="C0",
                label=f"slope -δ = {-self.log_decrement:.4g}")  # fmt: skip
        ax.set_xlabel("cycles")
        ax.set_ylabel("ln(peak-to-trough height)")
        ax.set_title("Logarithmic decrement")
        ax.legend(loc="best")
        return ax


def _as_series(values: Any, key: str) -> np.ndarray:
    try:
        array = np.asarray(values, dtype=float)
    except (TypeError, ValueError):
        raise ModelError(Problem(key, "must be an array of numbers")) from None
    if array.ndim != 1:
        raise ModelError(Problem(key, f"must be one-dimensional (got shape {array.shape})"))
    bad = np.flatnonzero(~np.isfinite(array))
    if bad.size:
        raise ModelError(Problem(key, f"must be finite (sample {bad[0]} is {array[bad[0]]})"))
    return array


def _check_series(
    abscissa: np.ndarray, ordinate: np.ndarray, names: tuple[str, str], minimum: int
) -> None:
    if abscissa.size != ordinate.size:
        raise ModelError(
            Problem(names[1], f"has {ordinate.size} samples, {names[0]} has {abscissa.size}")
        )
    if abscissa.size < minimum:
        raise ModelError(
            Problem(names[0], f"needs at least {minimum} samples (got {abscissa.size})")
        )
    step = np.diff(abscissa)
    bad = np.flatnonzero(step <= 0)
    if bad.size:
        i = bad[0] + 1
        raise ModelError(
            Problem(
                names[0],
                f"must increase from sample to sample (sample {i}: {abscissa[i]:g} "
                f"after {abscissa[i - 1]:g})",
            )
        )


def _dominant_frequency(tau: np.ndarray, x: np.ndarray) -> float:
    """The strongest spectral line of x [rad/s] (zero-padded FFT, parabolic peak)."""
    n = tau.size
    grid = np.linspace(0.0, tau[-1], n)
    y = np.interp(grid, tau, x) - np.mean(x)
    import scipy.fft  # imported here: checking a model needs no FFT

    n_fft = scipy.fft.next_fast_len(4 * n, real=True)
    spectrum = np.abs(scipy.fft.rfft(y, n_fft))
    df = (n - 1) / (tau[-1] * n_fft)  # cycles/s per bin
    lowest = max(1, math.ceil(0.5 / (tau[-1] * df)))  # half a cycle per record
    i = lowest + int(np.argmax(spectrum[lowest:-1]))
    a, b, c = spectrum[i - 1 : i + 2]
    shift = 0.5 * (a - c) / (a - 2 * b + c) if a - 2 * b + c != 0 else 0.0
    return 2 * math.pi * (i + shift) * df


def _damped_cosine(p: np.ndarray, tau: np.ndarray) -> np.ndarray:
    amplitude, sigma, wd, phi, offset = p
    return amplitude * np.exp(-sigma * tau) * np.cos(wd * tau - phi) + offset


def _fit_decay(tau: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Least-squares (A, sigma, omega_d, phi, offset) of the damped cosine."""
    wd = _dominant_frequency(tau, x)
    # best decay rate on a grid, the linear parameters by linear least squares
    stride = max(1, tau.size // 20_000)
    ts, xs = tau[::stride], x[::stride]
    best = (math.inf, 0.0, np.zeros(3))
    for zeta in np.concatenate([[0.0], np.geomspace(1e-4, 0.6, 40)]):
        sigma = zeta * wd / math.sqrt(1 - zeta**2)
        e = np.exp(-sigma * ts)
        basis = np.column_stack([np.ones_like(ts), e * np.cos(wd * ts), e * np.sin(wd * ts)])
        coef, *_ = np.linalg.lstsq(basis, xs, rcond=None)
        cost = float(np.sum((basis @ coef - xs) ** 2))
        if cost < best[0]:
            best = (cost, sigma, coef)
    _, sigma, (offset, a, b) = best
    p0 = np.array([math.hypot(a, b), sigma, wd, math.atan2(b, a), offset])

    def jacobian(p: np.ndarray) -> np.ndarray:
        amplitude, sigma, wd, phi, _ = p
        e = np.exp(-sigma * tau)
        c, s = e * np.cos(wd * tau - phi), e * np.sin(wd * tau - phi)
        return np.column_stack(
            [c, -tau * amplitude * c, -tau * amplitude * s, amplitude * s, np.ones_like(tau)]
        )

    from scipy.optimize import least_squares  # imported where it is used: start-up

    fit = least_squares(
        lambda p: _damped_cosine(p, tau) - x, p0, jac=jacobian, method="lm", x_scale="jac", **_TOL
    )
    p = fit.x
    if p[0] < 0:  # the same curve with a positive amplitude
        p[0], p[3] = -p[0], p[3] + math.pi
    p[3] = (p[3] + math.pi) % (2 * math.pi) - math.pi
    return p


def _local_extrema(
    tau: np.ndarray, x: np.ndarray, centres: np.ndarray, half: float, wd: float, sign: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The extremum of c0 + c1 cos(wd u) + c2 sin(wd u), u = tau - centre, fitted by weighted
    least squares to the samples within ``half`` of each centre.

    ``sign`` is +1 for a maximum, -1 for a minimum. Returns the extremum's time, its value and
    the standard error of the value per unit noise (NaN when a window has under 5 samples).
    Exact for a sinusoid with an offset; vectorized over the windows (``bincount`` sums).
    """
    lo = np.searchsorted(tau, centres - half, side="left")
    hi = np.searchsorted(tau, centres + half, side="right")
    k, size = centres.size, hi - lo
    window = np.repeat(np.arange(k), size)
    sample = lo[window] + np.arange(window.size) - (np.cumsum(size) - size)[window]
    u = tau[sample] - centres[window]
    # Hann weights: a sample entering or leaving a window counts for nothing, so the estimate
    # varies smoothly with where the samples fall (noise-free error ~1e-8 at 200 per cycle)
    weight = np.cos(0.5 * np.pi * u / half) ** 2
    basis = [np.ones_like(u), np.cos(wd * u), np.sin(wd * u)]
    normal, spread = np.empty((k, 3, 3)), np.empty((k, 3, 3))
    for a in range(3):
        for b in range(a, 3):
            ab = basis[a] * basis[b]
            normal[:, a, b] = normal[:, b, a] = np.bincount(window, weight * ab, k)
            spread[:, a, b] = spread[:, b, a] = np.bincount(window, weight**2 * ab, k)
    rhs = np.stack([np.bincount(window, weight * f * x[sample], k) for f in basis], -1)
    ok = size >= 5
    inverse = np.full((k, 3, 3), np.nan)
    inverse[ok] = np.linalg.inv(normal[ok])
    c0, c1, c2 = np.einsum("kab,kb->ka", inverse, rhs).T
    # c1 cos + c2 sin = R cos(wd u - psi): a maximum at psi, a minimum at psi + pi
    radius, psi = np.hypot(c1, c2), np.arctan2(c2, c1)
    shift = np.angle(np.exp(1j * (psi + np.where(sign > 0, 0.0, np.pi))))
    grad = np.stack([np.ones(k), sign * c1 / radius, sign * c2 / radius], -1)
    covariance = inverse @ spread @ inverse  # of (c0, c1, c2), per unit noise variance
    stderr = np.sqrt(np.einsum("ka,kab,kb->k", grad, covariance, grad))
    return centres + shift / wd, c0 + sign * radius, stderr


def _extrema(
    tau: np.ndarray, x: np.ndarray, p: np.ndarray, noise: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The successive extrema that stand clear of the noise: times, values, standard errors."""
    _, sigma, wd, phi, _ = p
    period = 2 * math.pi / wd
    half = max(period / 4, 2.5 * float(np.median(np.diff(tau))))
    # x' = 0 where tan(wd tau - phi) = -sigma / wd; extremum j is a maximum for even j
    first = phi - math.atan2(sigma, wd)
    j_first = math.ceil((half * wd - first) / math.pi)
    j_last = math.floor(((tau[-1] - half) * wd - first) / math.pi)
    j = np.arange(j_first, max(j_first, j_last + 1))
    empty = np.zeros(0)
    if j.size < 2:
        return empty, empty, empty
    centres = (first + j * math.pi) / wd
    sign = np.where(j % 2 == 0, 1.0, -1.0)
    for _ in range(2):  # centre each window on the data's own extremum
        times, values, stderr = _local_extrema(tau, x, centres, half, wd, sign)
        good = np.abs(times - centres) <= half / 2
        centres = np.where(good, times, centres)
    good &= np.isfinite(stderr)
    n = j.size if good.all() else int(np.argmin(good))
    times, values, stderr = times[:n], values[:n], noise * stderr[:n]
    heights = np.abs(np.diff(values))
    clear = heights >= MIN_SNR * np.hypot(stderr[:-1], stderr[1:])
    n = heights.size if clear.all() else int(np.argmin(clear))
    return times[: n + 1], values[: n + 1], stderr[: n + 1]


def decay(
    time: Any,
    displacement: Any,
    *,
    mass: float | str | None = None,
    cycles: int | None = None,
) -> DecayFit:
    """Natural frequency and damping ratio from a free-decay record.

    Parameters
    ----------
    time : array_like [s]
        Sample times, strictly increasing (uniform sampling is not required).
    displacement : array_like [m or rad]
        x(t) of the decaying oscillation; it may carry an offset and start anywhere in a cycle.
    mass : float or str [kg], optional
        The known mass (or inertia): gives k = m omega_n^2 and c = 2 zeta m omega_n.
    cycles : int, optional
        Use the first ``cycles`` cycles for the logarithmic decrement (default: every cycle
        whose extrema stand clear of the noise).

    Returns
    -------
    DecayFit
        ``natural_frequency_rad_s``, ``damped_frequency_rad_s``, ``damping_ratio`` and
        ``fit_error`` (rms residual / rms of x - mean x) of the least-squares fit;
        ``damping_ratio_log_decrement``, ``log_decrement``, ``cycles_used`` and
        ``damped_frequency_peaks_rad_s`` of the logarithmic decrement.

    Raises
    ------
    ModelError
        Fewer than 8 samples, a value that is not finite, time not increasing, fewer than 10
        samples per cycle, or less than one cycle of oscillation clear of the noise.

    Notes
    -----
    See the module docstring for the two methods (Rao, *Mechanical Vibrations*, 6th ed.,
    section 2.6).

    Examples
    --------
    >>> import numpy as np
    >>> from aerovib.sdof.free import free_response
    >>> t = np.linspace(0, 5, 1001)
    >>> x, _ = free_response(1.0, 2 * 0.02 * 10.0, 100.0, 0.01, 0.0, t)
    >>> r = decay(t, x)
    >>> round(r.natural_frequency_rad_s, 6), round(r.damping_ratio, 6)
    (10.0, 0.02)
    >>> round(r.damping_ratio_log_decrement, 4)
    0.02
    """
    t = _as_series(time, "time")
    x = _as_series(displacement, "displacement")
    _check_series(t, x, ("time", "displacement"), MIN_SAMPLES)
    if np.ptp(x) == 0:
        raise ModelError(Problem("displacement", "is constant: there is no oscillation"))
    if cycles is not None and (
        isinstance(cycles, bool) or not isinstance(cycles, int | np.integer) or cycles < 1
    ):
        raise ModelError(Problem("cycles", f"must be an integer of at least 1 (got {cycles!r})"))
    if mass is not None:
        mass = to_si(mass, "mass", key="mass", rule="positive")
    tau = t - t[0]
    # fitted in units of a power of two near max |x| (exact): amplitudes from 1e-300 to 1e300
    # neither underflow nor overflow in the squares of the fit and the noise estimate
    scale = math.ldexp(1.0, math.frexp(float(np.max(np.abs(x))))[1])
    data, x = x, x / scale
    p = _fit_decay(tau, x)
    amplitude, sigma, wd, phi, offset = (float(v) for v in p)
    fitted = _damped_cosine(p, tau)
    residual = fitted - x
    noise = math.sqrt(float(residual @ residual) / max(x.size - 5, 1))

    times, values, stderr = _extrema(tau, x, p, noise)
    available = (values.size - 1) / 2  # cycles from the first extremum to the last
    if available < 1:
        raise ModelError(
            Problem(
                "displacement",
                f"too few cycles: only {max(available, 0):g} cycle(s) of oscillation stand clear "
                "of the noise; identification needs at least 1 (three successive extrema)",
            )
        )
    per_cycle = 2 * math.pi / wd / float(np.median(np.diff(tau)))
    if per_cycle < MIN_SAMPLES_PER_CYCLE:
        raise ModelError(
            Problem(
                "time",
                f"sampled too coarsely: {per_cycle:.3g} samples per cycle; "
                f"needs at least {MIN_SAMPLES_PER_CYCLE}",
            )
        )
    if cycles is not None:
        if cycles > available:
            raise ModelError(
                Problem(
                    "cycles",
                    f"is {cycles}, but the record has {available:g} cycles clear of the noise",
                )
            )
        times, values, stderr = (a[: 2 * cycles + 1] for a in (times, values, stderr))
    heights = np.abs(np.diff(values))
    # weights 1 / standard error of ln h (uniform when noise-free)
    weights = heights / np.maximum(np.hypot(stderr[:-1], stderr[1:]), 1e-300) if noise > 0 else None
    slope = np.polyfit(np.arange(heights.size), np.log(heights), 1, w=weights)[0]
    delta = -2.0 * float(slope)
    half_period = float(np.polyfit(np.arange(times.size), times, 1)[0])

    wn = math.hypot(sigma, wd)
    zeta = sigma / wn
    spread = x - np.mean(x)
    return DecayFit(
        **_frequencies(wn, zeta),
        damping_ratio=zeta,
        fit_error=math.sqrt(float(residual @ residual) / float(spread @ spread)),
        damping_ratio_fit=zeta,
        damping_ratio_log_decrement=delta / math.sqrt(4 * math.pi**2 + delta**2),
        log_decrement=delta,
        cycles_used=(values.size - 1) / 2,
        damped_frequency_peaks_rad_s=math.pi / half_period,
        decay_rate=sigma,
        amplitude=amplitude * scale,
        phase=phi,
        offset=offset * scale,
        noise_rms=noise * scale,
        mass=mass,
        stiffness=mass * wn**2 if mass is not None else None,
        damping=2 * zeta * mass * wn if mass is not None else None,
        time=t,
        displacement=data,
        fitted_displacement=fitted * scale,
        peak_times=times + t[0],
        peak_values=values * scale,
    )


# -- receptance FRF ---------------------------------------------------------------------------


@dataclass(frozen=True)
class FrfFit(Identification):
    """Natural frequency, damping, stiffness and mass identified from a receptance FRF."""

    damping_ratio_fit: float = value("", "zeta = c / 2 sqrt(k m) of the least-squares fit")
    damping_ratio_half_power: float = value("", "alias of damping_ratio_peak_half_power")
    damping_ratio_peak_half_power: float = value(
        "", "zeta = (w_2 - w_1) / (2 w_peak) at the amplitude half-power points |H|max / sqrt 2"
    )
    natural_frequency_peak_rad_s: float = value("rad/s", "w_n = w_peak, by peak picking")
    half_power_frequencies_rad_s: np.ndarray = value(
        "rad/s", "alias of peak_half_power_frequencies_rad_s", table=False
    )
    peak_half_power_frequencies_rad_s: np.ndarray = value(
        "rad/s",
        "w_1, w_2 where the amplitude |H| = |H|_max / sqrt(2) (not the damper-power points)",
        table=False,
    )
    peak_magnitude: float = value("m/N", "|H|_max")
    stiffness: float = value("N/m", "k of the fit")
    mass: float = value("kg", "m of the fit")
    damping: float = value("N s/m", "c of the fit")
    frequency_rad_s: np.ndarray = value("rad/s", "measured frequencies", table=False)
    magnitude: np.ndarray = value("m/N", "measured |H|", table=False)
    phase: np.ndarray | None = value("rad", "measured arg H (when given)", table=False)
    fitted_magnitude: np.ndarray = value("m/N", "|H| of the fit", table=False)
    fitted_phase: np.ndarray = value("rad", "arg H of the fit", table=False)

    def figures(self) -> dict[str, Any]:
        plots = {"magnitude": self.plot}
        if self.phase is not None:
            plots["phase"] = self.plot_phase
        return plots

    def plot(self, ax: Any = None) -> Any:
        """|H| of the data and of the fit, with the peak and the half-power points."""
        ax = new_axes(ax)
        w = self.frequency_rad_s
        ax.semilogy(w, self.magnitude, ".", ms=3, color="0.45", label="data")
        ax.semilogy(w, self.fitted_magnitude, color="C0", lw=1.2, label="fit")
        level = self.peak_magnitude / math.sqrt(2)
        ax.axhline(level, color="C1", lw=0.8, ls="--", label="|H|max / √2")
        ax.plot(self.half_power_frequencies_rad_s, [level, level], "o", color="C1")
        ax.plot([self.natural_frequency_peak_rad_s], [self.peak_magnitude], "v", color="C3",
                label="peak")  # fmt: skip
        ax.set_xlabel("frequency [rad/s]")
        ax.set_ylabel("|H| [m/N]")
        ax.set_title(
            f"Receptance: ζ = {self.damping_ratio:.4g} (fit), "
            f"{self.damping_ratio_half_power:.4g} (half power)"
        )
        ax.legend(loc="best")
        return ax

    def plot_phase(self, ax: Any = None) -> Any:
        """arg H of the data and of the fit."""
        ax = new_axes(ax)
        ax.plot(self.frequency_rad_s, self.phase, ".", ms=3, color="0.45", label="data")
        ax.plot(self.frequency_rad_s, self.fitted_phase, color="C0", lw=1.2, label="fit")
        ax.axvline(self.natural_frequency_rad_s, color="C3", lw=0.8, ls=":", label="ω_n")
        ax.set_xlabel("frequency [rad/s]")
        ax.set_ylabel("arg H [rad]")
        ax.set_title("Receptance phase")
        ax.legend(loc="best")
        return ax


def _local_quadratic(u: np.ndarray, g: np.ndarray, centre: float, half: float) -> np.ndarray:
    """Least-squares a v^2 + b v + c, v = u - centre, through the samples within ``half`` of
    ``centre`` (the three nearest when fewer)."""
    near = np.flatnonzero(np.abs(u - centre) <= half)
    if near.size < 3:
        near = np.argsort(np.abs(u - centre))[:3]
    return np.polyfit(u[near] - centre, g[near], 2)


def _half_power(w: np.ndarray, mag: np.ndarray) -> tuple[float, float, float, float]:
    """Peak frequency, peak magnitude and the two half-power frequencies.

    g = 1/|H|^2 is a quadratic in u = w^2 for an sdof receptance, so the peak (the vertex) and
    the crossings g = 2 g_peak are read on local quadratics of g in u: first through three
    samples, then, against noise, by least squares through the samples within 1/8 of the
    half-power bandwidth. Both are exact for an sdof receptance.
    """
    u, g = w**2, mag**-2.0
    i = int(np.argmax(mag))
    if i == 0 or i == w.size - 1:
        raise ModelError(
            Problem(
                "magnitude",
                "peaks at the end of the frequency range: the resonance must lie inside the data",
            )
        )

    def crossing(j: int, k: int, level: float, half: float) -> float:
        """u where g = level, between sample j (outside the band) and k (inside)."""
        centre = 0.5 * (u[j] + u[k])
        a, b, c = _local_quadratic(u, g, centre, half)
        reach = max(half, 0.5 * abs(u[k] - u[j]))
        roots = [r.real for r in np.roots([a, b, c - level]) if r.imag == 0 and abs(r) <= reach]
        if roots:
            return centre + min(roots, key=abs)
        return u[k] + (level - g[k]) * (u[j] - u[k]) / (g[j] - g[k])  # linear, when noisy

    u_peak, g_peak, half = u[i], g[i], 0.0
    for _ in range(2):
        a, b, c = _local_quadratic(u, g, u[i], half)
        v = -b / (2 * a) if a > 0 else 0.0
        if abs(v) > max(half, u[i + 1] - u[i - 1]):  # no vertex near the peak sample: noise
            v = 0.0
        u_peak, g_peak = u[i] + v, float(np.polyval([a, b, c], v))
        level = 2.0 * g_peak
        below = np.flatnonzero(g[:i] >= level)
        above = np.flatnonzero(g[i + 1 :] >= level)
        if not below.size or not above.size:
            side = "below" if not below.size else "above"
            raise ModelError(
                Problem(
                    "frequency",
                    f"the data do not reach the half-power level {side} the peak: "
                    "extend the frequency range",
                )
            )
        j1, j2 = int(below[-1]), i + 1 + int(above[0])
        u1 = crossing(j1, j1 + 1, level, half)
        u2 = crossing(j2, j2 - 1, level, half)
        half = (u2 - u1) / 8
    return math.sqrt(u_peak), 1.0 / math.sqrt(g_peak), math.sqrt(u1), math.sqrt(u2)


def _receptance(p: np.ndarray, w: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """H = 1/(k D), D = 1 - r^2 + 2 i zeta r, r = w / w_n, for p = ln(k, w_n, zeta);
    and d ln H / dp (one column per parameter)."""
    k, wn, zeta = np.exp(p)
    r = w / wn
    d = 1 - r**2 + 2j * zeta * r
    h = 1.0 / (k * d)
    dlog = np.column_stack([-np.ones_like(d), -(2 * r**2 - 2j * zeta * r) / d, -2j * zeta * r / d])
    return h, dlog


def _initial_receptance(w: np.ndarray, mag: np.ndarray, h: np.ndarray | None) -> np.ndarray | None:
    """ln(k, w_n, zeta) by linear least squares, or None when it gives no positive k, m, c.

    With the phase, 1/H = k - m w^2 + i c w is linear in (k, m, c) (Levy's method), fitted
    with relative residuals (k - m w^2 + i c w) H - 1. Without it, 1/|H|^2 = m^2 w^4 +
    (c^2 - 2 k m) w^2 + k^2 is linear in (m^2, c^2 - 2 k m, k^2).
    """
    if h is not None:
        rows = np.concatenate(
            [
                np.column_stack([h.real, -(w**2) * h.real, -w * h.imag]),
                np.column_stack([h.imag, -(w**2) * h.imag, w * h.real]),
            ]
        )
        rhs = np.concatenate([np.ones(w.size), np.zeros(w.size)])
        k, m, c = np.linalg.lstsq(rows, rhs, rcond=None)[0]
    else:
        g = mag**-2.0
        rows = np.column_stack([w**4, w**2, np.ones_like(w)]) / g[:, None]
        m2, b, k2 = np.linalg.lstsq(rows, np.ones(w.size), rcond=None)[0]
        if m2 <= 0 or k2 <= 0:
            return None
        k, m = math.sqrt(k2), math.sqrt(m2)
        c2 = b + 2 * k * m
        c = math.sqrt(c2) if c2 > 0 else math.nan
    if not (k > 0 and m > 0 and c > 0):
        return None
    return np.log([k, math.sqrt(k / m), c / (2 * math.sqrt(k * m))])


def _poor_fit(w: np.ndarray, mag: np.ndarray, fit_error: float) -> str:
    """Why an sdof fit of a receptance failed: several resonance peaks, or a poor fit."""
    # a resonance stands at least 3 dB (|H| ratio sqrt 2) above the valleys beside it
    import scipy.signal

    peaks, _ = scipy.signal.find_peaks(np.log(mag), prominence=0.5 * math.log(2.0))
    where = ", ".join(f"{w[i]:.6g}" for i in peaks[:6])
    reason = (
        f"|H| has {peaks.size} resonance peaks in the band (at {where} rad/s): the data hold "
        "more than one mode; give a frequency band around one peak"
        if peaks.size > 1
        else "the data are not an sdof receptance (or are too noisy) in this band"
    )
    return (
        f"the sdof fit does not represent the data (fit_error {fit_error:.3g}, the RMS of "
        f"H_fit / H - 1, exceeds {FRF_FIT_LIMIT:g}): {reason}"
    )


def frf(
    frequency: Any,
    magnitude: Any,
    phase: Any = None,
    *,
    frequency_unit: Literal["rad_s", "hz"] = "rad_s",
) -> FrfFit:
    """Natural frequency, damping ratio, stiffness and mass from a measured receptance.

    Parameters
    ----------
    frequency : array_like [rad/s or Hz]
        Frequencies, strictly increasing, in the unit ``frequency_unit``.
    magnitude : array_like [m/N]
        |H| = |X/F| of the receptance.
    phase : array_like [rad], optional
        arg H, from 0 through -pi/2 at resonance towards -pi (the response lags the force). A
        phase lag given as a positive angle (0 to pi, as Rao writes it) is recognized too.
        With the phase the complex H is fitted; without it, |H|.
    frequency_unit : {"rad_s", "hz"}
        Unit of ``frequency``: rad/s (the SI default) or Hz (cycles per second).

    Returns
    -------
    FrfFit
        ``natural_frequency_rad_s``, ``damped_frequency_rad_s``, ``damping_ratio``,
        ``stiffness``, ``mass``, ``damping`` and ``fit_error`` (RMS of H_fit/H - 1) of the
        least-squares fit; ``natural_frequency_peak_rad_s``, ``damping_ratio_half_power`` and
        ``half_power_frequencies_rad_s`` of peak picking.

    Raises
    ------
    ModelError
        Fewer than 8 points, a value that is not finite, frequencies not increasing or
        negative, a magnitude not positive, a peak at the end of the data, or no half-power
        point on one side of the peak.
    AnalysisError
        A fit whose ``fit_error`` exceeds 0.25 (:data:`FRF_FIT_LIMIT`): more than one mode in
        the band (the message names the peaks), or data that are not an sdof receptance.

    Notes
    -----
    Rao, *Mechanical Vibrations*, 6th ed., section 3.4 (half-power points); see the module
    docstring.

    Examples
    --------
    >>> import numpy as np
    >>> w = np.linspace(5, 15, 401)
    >>> h = 1 / (100 - 1.0 * w**2 + 1j * 0.4 * w)        # k = 100, m = 1, c = 0.4
    >>> r = frf(w, abs(h), np.angle(h))
    >>> round(r.natural_frequency_rad_s, 6), round(r.damping_ratio, 6), round(r.stiffness, 6)
    (10.0, 0.02, 100.0)
    """
    f = _as_series(frequency, "frequency")
    mag = _as_series(magnitude, "magnitude")
    _check_series(f, mag, ("frequency", "magnitude"), MIN_SAMPLES)
    if frequency_unit not in ("rad_s", "hz"):
        raise ModelError(
            Problem("frequency_unit", f"must be 'rad_s' or 'hz' (got {frequency_unit!r})")
        )
    if f[0] < 0:
        raise ModelError(Problem("frequency", f"must not be negative (got {f[0]:g})"))
    bad = np.flatnonzero(mag <= 0)
    if bad.size:
        raise ModelError(
            Problem("magnitude", f"must be positive (sample {bad[0]} is {mag[bad[0]]:g})")
        )
    w = f * (2 * math.pi if frequency_unit == "hz" else 1.0)
    ph = None
    if phase is not None:
        ph = _as_series(phase, "phase")
        if ph.size != w.size:
            raise ModelError(Problem("phase", f"has {ph.size} samples, frequency has {w.size}"))
        if np.median(np.sin(ph)) > 0:  # a lag given as a positive angle
            ph = -ph
        h_data = mag * np.exp(1j * ph)

    w_peak, h_max, w1, w2 = _half_power(w, mag)
    zeta_hp = (w2 - w1) / (2 * w_peak)

    p0 = _initial_receptance(w, mag, h_data if ph is not None else None)
    if p0 is None:  # from the peak: |H|max = 1 / (2 zeta sqrt(1 - zeta^2) k)
        z0 = min(max(zeta_hp, 1e-6), 0.5)
        k0 = 1 / (2 * z0 * math.sqrt(1 - z0**2) * h_max)
        p0 = np.log([k0, w_peak / math.sqrt(1 - 2 * z0**2), z0])
    if ph is not None:

        def residual(p: np.ndarray) -> np.ndarray:
            e = _receptance(p, w)[0] / h_data - 1
            return np.concatenate([e.real, e.imag])

        def jacobian(p: np.ndarray) -> np.ndarray:
            h, dlog = _receptance(p, w)
            d = (h / h_data)[:, None] * dlog
            return np.concatenate([d.real, d.imag])
    else:

        def residual(p: np.ndarray) -> np.ndarray:
            return np.abs(_receptance(p, w)[0]) / mag - 1

        def jacobian(p: np.ndarray) -> np.ndarray:
            h, dlog = _receptance(p, w)
            return (np.abs(h) / mag)[:, None] * dlog.real

    from scipy.optimize import least_squares

    fit = least_squares(residual, p0, jac=jacobian, method="lm", x_scale="jac", **_TOL)
    k, wn, zeta = np.exp(fit.x)
    h_fit = _receptance(fit.x, w)[0]
    relative = h_fit / h_data - 1 if ph is not None else np.abs(h_fit) / mag - 1
    fit_error = float(np.sqrt(np.mean(np.abs(relative) ** 2)))
    if not fit_error <= FRF_FIT_LIMIT:
        raise AnalysisError(_poor_fit(w, mag, fit_error))
    mass = k / wn**2
    return FrfFit(
        **_frequencies(float(wn), float(zeta)),
        damping_ratio=float(zeta),
        fit_error=fit_error,
        damping_ratio_fit=float(zeta),
        damping_ratio_half_power=zeta_hp,
        damping_ratio_peak_half_power=zeta_hp,
        natural_frequency_peak_rad_s=w_peak,
        half_power_frequencies_rad_s=np.array([w1, w2]),
        peak_half_power_frequencies_rad_s=np.array([w1, w2]),
        peak_magnitude=h_max,
        stiffness=float(k),
        mass=float(mass),
        damping=float(2 * zeta * math.sqrt(k * mass)),
        frequency_rad_s=w,
        magnitude=mag,
        phase=ph,
        fitted_magnitude=np.abs(h_fit),
        fitted_phase=np.angle(h_fit),
    )


# -- data files -------------------------------------------------------------------------------

TITLES = {"decay": "free decay", "frf": "receptance FRF"}
COLUMNS = {
    "decay": "a decay record needs columns time, displacement",
    "frf": "an FRF needs columns frequency_hz or frequency_rad_s, magnitude, optional phase",
}


def _columns(names: list[str], type: str) -> dict[str, str]:
    """The columns to read, by the argument of :func:`decay` or :func:`frf` they give."""
    found = describe_header(names)

    def missing(what: str) -> ModelError:
        return ModelError(f"missing column {what} (the header row has {found}; {COLUMNS[type]})")

    if type == "decay":
        for name in ("time", "displacement"):
            if name not in names:
                raise missing(repr(name))
        return {"time": "time", "displacement": "displacement"}
    units = [u for u in ("hz", "rad_s") if f"frequency_{u}" in names]
    if not units:
        raise missing("'frequency_hz' or 'frequency_rad_s'")
    if len(units) == 2:
        raise ModelError("has both frequency_hz and frequency_rad_s: give one")
    if "magnitude" not in names:
        raise missing("'magnitude'")
    picked = {"frequency": f"frequency_{units[0]}", "magnitude": "magnitude"}
    return picked | ({"phase": "phase"} if "phase" in names else {})


def fit_file(
    path: str | Path,
    type: Literal["decay", "frf"],
    *,
    mass: float | None = None,
    cycles: int | None = None,
) -> DecayFit | FrfFit:
    """Identify from a CSV file: :func:`decay` or :func:`frf` on its columns.

    Errors name the file: ``decay.csv: time: must increase from sample to sample (...)``.
    """
    try:
        picked: dict[str, str] = {}

        def pick(names: list[str]) -> list[str]:
            picked.update(_columns(names, type))
            return list(picked.values())

        _, values = read_columns(path, pick)
        args = {arg: values[name] for arg, name in picked.items()}
        if type == "decay":
            return decay(**args, mass=mass, cycles=cycles)
        return frf(**args, frequency_unit=picked["frequency"].removeprefix("frequency_"))
    except ModelError as error:
        raise error.within(file=str(path)) from None


def _identification_problems(system: SDOF, settings: Mapping[str, Any]) -> list[Problem]:
    """``cycles`` only with a decay."""
    if settings["cycles"] is not None and settings["type"] != "decay":
        return [Problem("cycles", "is used with type = 'decay' only")]
    return []


@analysis(check=_identification_problems)
def identification(
    system: SDOF,
    *,
    data: DataFile,
    type: Literal["decay", "frf"],
    cycles: Annotated[int, Field(ge=1)] | None = None,
) -> Identification:
    """Natural frequency and damping identified from measured data (a CSV file).

    The system's mass (or inertia) is taken as known: a decay then also gives
    k = m omega_n^2 and c = 2 zeta m omega_n. The system's stiffness and damping are not
    used (nominal values will do). A receptance gives k, m and c itself.

    Parameters
    ----------
    system : SDOF
    data : str
        CSV file with a header row, relative to the model file: columns ``time`` [s] and
        ``displacement`` [m] for a decay; ``frequency_hz`` or ``frequency_rad_s``,
        ``magnitude`` [m/N] and optional ``phase`` [rad] for a receptance FRF.
    type : {"decay", "frf"}
        ``decay``: log decrement and a fit of a damped cosine (Rao section 2.6); ``frf``:
        half-power points and a fit of the sdof receptance (Rao section 3.4).
    cycles : int, optional
        Cycles used for the logarithmic decrement (decay; default: all clear of the noise).

    Returns
    -------
    Identification
        :class:`DecayFit` or :class:`FrfFit`.
    """
    try:
        result = fit_file(data, type, mass=system.m, cycles=cycles)
    except ModelError as error:
        raise ModelError(
            [
                p if p.key == "cycles" else Problem("data", f"{Path(data).name}: {p}")
                for p in error.problems
            ]
        ) from None
    if type == "decay":
        result = replace(result, coordinate=system.coordinate)
    return result
