r"""Periodic forcing by Fourier series: the waves, a tabulated period, and the steady state.

A periodic force of period tau is the series (Rao, *Mechanical Vibrations*, 6th ed.,
section 1.11, eq. 1.70; section 4.2, eqs. 4.1-4.9)

.. math::

    F(t) = \frac{a_0}{2} + \sum_{n \ge 1} a_n \cos n\omega t + b_n \sin n\omega t
         = \mathrm{Re} \sum_{n \ge 0} C_n e^{i n\omega t},\qquad \omega = 2\pi/\tau,

with C_0 = a_0/2 and C_n = a_n - i b_n. The steady state of m x'' + c x' + k x = F(t) is the
sum of the harmonic responses

.. math::

    x(t) = \mathrm{Re} \sum_{n \ge 0}
           \frac{C_n\, e^{i n\omega t}}{k - m (n\omega)^2 + i c\, n\omega},

each harmonic magnified and lagged by its own frequency ratio r_n = n omega / omega_n.

The waves, over one period from t = 0 (amplitude A, mean value added on top):

============  ==========================================  ==================================
wave          F(t) - mean                                 coefficients (n >= 1)
============  ==========================================  ==================================
square        A on [0, tau/2), -A on [tau/2, tau)         b_n = 4A/(n pi), n odd
triangle      (2A/pi) arcsin(sin omega t)                 b_n = 8A (-1)^((n-1)/2)/(n pi)^2, n odd
sawtooth      A (2t/tau - 1), rising, then a jump         b_n = -2A/(n pi)
============  ==========================================  ==================================

(Kreyszig, *Advanced Engineering Mathematics*, 10th ed., section 11.1; Rao example 1.19 for
the sawtooth A t/tau, which is amplitude A/2 with mean A/2.) A tabulated period is the
piecewise-linear curve through its samples, repeated; its coefficients are the exact
integrals of that curve (the trapezoid rule made exact), by FFT when the samples are evenly
spaced. The mean square of every function is known exactly, so the error of a truncated
series follows from Parseval's theorem without sampling anything.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike

from ..errors import AnalysisError, ModelError, Problem

__all__ = [
    "WAVES",
    "FourierSeries",
    "SteadyState",
    "fourier_series",
    "periodic_force",
    "periodic_steady_state",
    "periodic_steady_state_of",
    "table_fourier_series",
    "wave",
]

WAVES = ("square", "triangle", "sawtooth")

MAX_HARMONICS = 65_536
"""Harmonics computed to judge the truncation error (the tail beyond is below 1e-20)."""

_CHUNK = 4_000_000  # numbers per block when a series is summed over many times


def _synthesize(coefficients: np.ndarray, omega: float, t: np.ndarray) -> np.ndarray:
    """Re sum_n C_n e^{i n omega t} at the times t, summed in blocks to bound the memory."""
    t = np.asarray(t, dtype=float)
    out = np.empty(t.size)
    flat = t.reshape(-1)
    n = np.arange(coefficients.size)
    rows = max(1, _CHUNK // max(coefficients.size, 1))
    for start in range(0, flat.size, rows):
        phase = np.outer(flat[start : start + rows], n * omega)
        out[start : start + rows] = np.cos(phase) @ coefficients.real - (
            np.sin(phase) @ coefficients.imag
        )
    return out.reshape(t.shape)


@dataclass(frozen=True)
class FourierSeries:
    """A truncated Fourier series F(t) = Re sum_{n=0}^{N} C_n e^{i n omega t}.

    Attributes
    ----------
    period : float
        tau [s].
    coefficients : ndarray of complex, shape (N + 1,)
        C_0 = a_0/2 (the mean), C_n = a_n - i b_n.
    mean_square : float
        Mean square of the function the series stands for (exact), for Parseval's error.
    label : str
        What the function is (``"square wave"``, ``"table of 9 samples"``).

    Examples
    --------
    >>> s = fourier_series("square", amplitude=1.0, period=2.0, harmonics=3)
    >>> s.sin_coefficients.round(6).tolist()   # b_n = 4/(n pi), n odd
    [0.0, 1.27324, 0.0, 0.424413]
    """

    period: float
    coefficients: np.ndarray
    mean_square: float
    label: str = ""

    @property
    def harmonics(self) -> np.ndarray:
        """n = 0 .. N."""
        return np.arange(self.coefficients.size)

    @property
    def frequency_rad_s(self) -> float:
        """omega = 2 pi / tau."""
        return 2.0 * np.pi / self.period

    @property
    def frequencies_rad_s(self) -> np.ndarray:
        """n omega for n = 0 .. N."""
        return self.harmonics * self.frequency_rad_s

    @property
    def cos_coefficients(self) -> np.ndarray:
        """a_n of Rao eq. 1.70 (a_0 is twice the mean)."""
        a = self.coefficients.real.copy()
        a[0] *= 2.0
        return a

    @property
    def sin_coefficients(self) -> np.ndarray:
        """b_n of Rao eq. 1.70 (b_0 = 0)."""
        return 0.0 - self.coefficients.imag  # (0.0 - x, not -x: no negative zeros)

    @property
    def amplitudes(self) -> np.ndarray:
        """sqrt(a_n^2 + b_n^2) (the mean for n = 0)."""
        return np.abs(self.coefficients)

    @property
    def synthesis_error(self) -> float:
        """RMS error of the truncated series relative to the RMS of the function (Parseval)."""
        kept = self.coefficients[0].real ** 2 + 0.5 * np.sum(np.abs(self.coefficients[1:]) ** 2)
        if self.mean_square <= 0:
            return 0.0
        return float(np.sqrt(max(self.mean_square - kept, 0.0) / self.mean_square))

    def truncated(self, harmonics: int) -> FourierSeries:
        """The same series with harmonics 0 .. ``harmonics`` only."""
        return FourierSeries(
            self.period, self.coefficients[: harmonics + 1], self.mean_square, self.label
        )

    def __call__(self, t: ArrayLike) -> np.ndarray:
        """The synthesis at the times ``t``."""
        return _synthesize(self.coefficients, self.frequency_rad_s, np.asarray(t, dtype=float))


def _check_wave(name: str, amplitude: float, period: float) -> None:
    problems = []
    if name not in WAVES:
        problems.append(Problem("wave", f"must be one of {', '.join(WAVES)} (got {name!r})"))
    if not (np.isfinite(period) and period > 0):
        problems.append(Problem("period", f"must be positive (got {period!r})"))
    if not np.isfinite(amplitude):
        problems.append(Problem("amplitude", f"must be finite (got {amplitude!r})"))
    if problems:
        raise ModelError(problems)


def fourier_series(
    name: str, amplitude: float, period: float, harmonics: int, mean: float = 0.0
) -> FourierSeries:
    """The Fourier series of a square, triangle or sawtooth wave (table in the module docstring).

    Parameters
    ----------
    name : {"square", "triangle", "sawtooth"}
    amplitude : float
        A (half the peak-to-peak value).
    period : float [s]
    harmonics : int
        N, the highest harmonic kept.
    mean : float, optional
        Constant added to the wave (a_0 / 2).

    Examples
    --------
    >>> s = fourier_series("sawtooth", amplitude=1.0, period=1.0, harmonics=2000)
    >>> round(float(s(0.25)), 3)   # A (2 t/tau - 1) at t = tau/4
    -0.5
    """
    _check_wave(name, amplitude, period)
    n = np.arange(harmonics + 1, dtype=float)
    b = np.zeros(harmonics + 1)
    odd = n % 2 == 1
    if name == "square":
        b[odd] = 4.0 * amplitude / (np.pi * n[odd])
        mean_square = amplitude**2
    elif name == "triangle":
        sign = np.where(((n[odd] - 1) / 2) % 2 == 0, 1.0, -1.0)
        b[odd] = 8.0 * amplitude * sign / (np.pi * n[odd]) ** 2
        mean_square = amplitude**2 / 3.0
    else:
        b[1:] = -2.0 * amplitude / (np.pi * n[1:])
        mean_square = amplitude**2 / 3.0
    coefficients = -1j * b
    coefficients[0] = mean
    return FourierSeries(period, coefficients, mean_square + mean**2, f"{name} wave")


def wave(name: str, amplitude: float, period: float, t: ArrayLike, mean: float = 0.0) -> np.ndarray:
    """The wave itself at the times ``t`` (the function :func:`fourier_series` expands).

    >>> wave("triangle", 2.0, 4.0, [0.0, 1.0, 2.0, 3.0]).tolist()
    [0.0, 2.0, 0.0, -2.0]
    """
    _check_wave(name, amplitude, period)
    u = np.mod(np.asarray(t, dtype=float) / period, 1.0)  # phase in [0, 1)
    if name == "square":
        shape = np.where(u < 0.5, 1.0, -1.0)
    elif name == "triangle":
        shape = np.where(u < 0.25, 4 * u, np.where(u < 0.75, 2 - 4 * u, 4 * u - 4))
    else:
        shape = 2.0 * u - 1.0
    return mean + amplitude * shape


def table_fourier_series(time: ArrayLike, value: ArrayLike, harmonics: int) -> FourierSeries:
    r"""The Fourier series of one tabulated period (the polyline through the samples, repeated).

    The period is time[-1] - time[0]. On a segment of length h_j with the value rising by
    Delta f_j, the exact integral gives, with Omega = n omega and theta_j = Omega h_j,

    .. math::

        \int_{t_0}^{t_0+\tau} f e^{-i\Omega t} dt = \frac{i}{\Omega} \Big[(f_M - f_0)
        e^{-i\Omega t_0} - \sum_j \Delta f_j\,\frac{\sin(\theta_j/2)}{\theta_j/2}\,
        e^{-i\Omega (t_j + h_j/2)}\Big]

    (integration by parts; the sum is an FFT of Delta f when the spacing is even), and
    C_n = 2/tau times that integral. A last value different from the first is a jump at the
    end of each period.

    Parameters
    ----------
    time : array_like [s]
        Strictly increasing sample times covering one period.
    value : array_like
        The samples.
    harmonics : int
        N, the highest harmonic kept.

    Examples
    --------
    A triangle wave given by its four corners has the triangle wave's coefficients:

    >>> s = table_fourier_series([0, 1, 3, 4], [0, 1, -1, 0], harmonics=3)
    >>> (s.sin_coefficients.round(6) + 0.0).tolist()   # 8/(n pi)^2 (-1)^((n-1)/2)
    [0.0, 0.810569, 0.0, -0.090063]
    """
    t = np.asarray(time, dtype=float)
    f = np.asarray(value, dtype=float)
    if t.ndim != 1 or t.size < 2 or f.shape != t.shape or np.any(np.diff(t) <= 0):
        raise ModelError(
            "a tabulated period needs at least 2 samples, strictly increasing times and one "
            "value per time"
        )
    period = float(t[-1] - t[0])
    h, df = np.diff(t), np.diff(f)
    mean = float(np.sum(h * (f[:-1] + f[1:])) / (2 * period))
    mean_square = float(np.sum(h * (f[:-1] ** 2 + f[:-1] * f[1:] + f[1:] ** 2)) / (3 * period))
    n = np.arange(1, harmonics + 1)
    big_omega = 2 * np.pi * n / period
    jump = (f[-1] - f[0]) * np.exp(-1j * big_omega * t[0])
    if np.allclose(h, h[0], rtol=1e-9, atol=0):
        m = h.size
        spectrum = np.fft.fft(df)[n % m]
        mid = np.exp(-1j * big_omega * (t[0] + h[0] / 2))
        total = np.sinc(big_omega * h[0] / (2 * np.pi)) * mid * spectrum
    else:
        total = np.zeros(n.size, dtype=complex)
        rows = max(1, _CHUNK // h.size)
        mids = t[:-1] + h / 2
        for start in range(0, n.size, rows):
            w = big_omega[start : start + rows, None]
            total[start : start + rows] = (
                np.sinc(w * h / (2 * np.pi)) * np.exp(-1j * w * mids)
            ) @ df
    integral = 1j / big_omega * (jump - total)
    coefficients = np.concatenate([[mean], 2.0 / period * integral])
    return FourierSeries(period, coefficients, mean_square, f"table of {t.size} samples")


@dataclass(frozen=True)
class SteadyState:
    """The periodic steady state of an sdof system, harmonic by harmonic.

    Attributes
    ----------
    series : FourierSeries
        The force series as used (truncated to the harmonics kept).
    response : ndarray of complex
        X_n: x(t) = Re sum X_n e^{i n omega t}.
    response_error : float
        RMS error of the truncated response series relative to the RMS of the full one.
    """

    series: FourierSeries
    response: np.ndarray
    response_error: float

    @property
    def amplitudes(self) -> np.ndarray:
        """|X_n| [m] (the mean displacement for n = 0)."""
        return np.abs(self.response)

    @property
    def phases(self) -> np.ndarray:
        """Lag of each harmonic of the response behind the same harmonic of the force [rad]."""
        lag = np.angle(self.series.coefficients) - np.angle(self.response)
        lag = np.mod(lag + np.pi, 2 * np.pi) - np.pi
        return np.where(np.abs(self.series.coefficients) > 0, lag, 0.0)

    @property
    def _rate(self) -> np.ndarray:
        return 1j * self.series.frequencies_rad_s * self.response

    def displacement(self, t: ArrayLike) -> np.ndarray:
        """x at the times ``t``."""
        return _synthesize(self.response, self.series.frequency_rad_s, np.asarray(t, float))

    def velocity(self, t: ArrayLike) -> np.ndarray:
        """x' at the times ``t``."""
        return _synthesize(self._rate, self.series.frequency_rad_s, np.asarray(t, float))

    def sampled(self, per_period: int, count: int) -> tuple[np.ndarray, np.ndarray]:
        """x and x' at t_k = k tau / per_period, k < count, by one inverse FFT of a period.

        On such a grid e^{i n omega t_k} depends on n mod per_period only, so folding the
        harmonics into per_period bins and transforming is the exact sum, at
        O(M log M + N) instead of O(M N).
        """
        n = self.series.harmonics % per_period
        values = []
        for coefficients in (self.response, self._rate):
            bins = np.zeros(per_period, dtype=complex)
            np.add.at(bins, n, coefficients)
            period = (per_period * np.fft.ifft(bins)).real
            values.append(np.resize(period, count))
        return values[0], values[1]


def periodic_steady_state(
    m: float,
    c: float,
    k: float,
    series: FourierSeries,
    harmonics: int | None = None,
    tolerance: float = 1e-6,
) -> SteadyState:
    """The steady state of m x'' + c x' + k x = F(t) for a periodic F, by superposition.

    Parameters
    ----------
    m, c, k : float
        Mass, damping and stiffness (SI).
    series : FourierSeries
        The force, with enough harmonics to judge the truncation (e.g. ``MAX_HARMONICS``).
    harmonics : int, optional
        Keep exactly this many harmonics.
    tolerance : float
        Otherwise keep the fewest harmonics whose response series has a relative RMS error
        (the dropped tail, by Parseval) at most this.

    Raises
    ------
    AnalysisError
        No steady state: a harmonic of the force at an undamped resonance, or a mean force
        on a system without stiffness.
    """
    big_omega = series.frequencies_rad_s
    dynamic = (k - m * big_omega**2) + 1j * c * big_omega
    forced = np.abs(series.coefficients) > 0
    singular = forced & (
        np.abs(dynamic) <= 1e-12 * (abs(k) + m * big_omega**2 + abs(c) * big_omega)
    )
    if np.any(singular):
        n = int(np.flatnonzero(singular)[0])
        if n == 0:
            raise AnalysisError("a mean force on a system without stiffness has no steady state")
        raise AnalysisError(
            f"harmonic {n} of the force ({big_omega[n]:.6g} rad/s) is at the undamped natural "
            "frequency: the response grows without bound and there is no steady state"
        )
    with np.errstate(divide="ignore", invalid="ignore"):
        response = np.where(forced, series.coefficients / dynamic, 0.0)
    return periodic_steady_state_of(series, response, harmonics, tolerance)


def periodic_steady_state_of(
    series: FourierSeries,
    response: np.ndarray,
    harmonics: int | None = None,
    tolerance: float = 1e-6,
) -> SteadyState:
    """The steady state of given harmonic responses X_n to the force ``series``, truncated.

    ``response`` holds X_n = H(n omega) C_n for every harmonic of ``series`` (an sdof
    system's, or one DOF of an mdof system's through its FRF). Keeps ``harmonics``, or the
    fewest whose dropped tail has a relative RMS at most ``tolerance`` (Parseval).
    """
    response = np.asarray(response, dtype=complex)
    power = np.abs(response) ** 2
    power[1:] *= 0.5
    tail = np.concatenate([np.cumsum(power[::-1])[::-1][1:], [0.0]])  # sum over n > N
    total = tail[0] + power[0]
    error = np.sqrt(tail / total) if total > 0 else np.zeros_like(tail)
    if harmonics is None:
        harmonics = (
            int(np.argmax(error <= tolerance)) if np.any(error <= tolerance) else error.size - 1
        )
    harmonics = min(harmonics, series.coefficients.size - 1)
    return SteadyState(
        series.truncated(harmonics), response[: harmonics + 1], float(error[harmonics])
    )


def periodic_force(
    spec: dict, unit: str = "N"
) -> tuple[FourierSeries, str, Callable[[np.ndarray], np.ndarray]]:
    """The series (with enough harmonics to judge the truncation), a label and F(t) of a
    validated periodic force table (``wave``, or a ``table`` or ``file`` giving one period)."""
    if "wave" in spec:
        name, amplitude, period, mean = (
            spec["wave"],
            spec["amplitude"],
            spec["period"],
            spec["mean"],
        )
        full = fourier_series(
            name, amplitude, period, max(spec["harmonics"] or 0, MAX_HARMONICS), mean
        )
        label = f"a {name} wave of amplitude {amplitude:.6g} {unit}, period {period:.6g} s"

        def force_of(t: np.ndarray) -> np.ndarray:
            return wave(name, amplitude, period, t, mean)

        return full, label, force_of
    if "table" in spec:
        time, values = spec["table"]["time"], spec["table"]["value"]
        label = f"a periodic table of {time.size} samples"
    else:
        from .signals import read_table_file

        time, values = read_table_file(Path(spec["file"]))
        label = f"the period in {Path(spec['file']).name}"
    period = float(time[-1] - time[0])
    h = (time[-1] - time[0]) / (time.size - 1)
    even = np.max(np.abs(time - (time[0] + h * np.arange(time.size)))) <= 1e-6 * h
    cap = MAX_HARMONICS if even else max(64, min(MAX_HARMONICS, 4_000_000 // time.size))
    full = table_fourier_series(time, values, max(spec["harmonics"] or 0, cap))

    def force_of(t: np.ndarray) -> np.ndarray:
        phase = time[0] + np.mod(t - time[0], period)
        return np.interp(phase, time, values)

    return full, label, force_of
