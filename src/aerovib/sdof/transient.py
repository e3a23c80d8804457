r"""Transient and arbitrary forcing of an sdof system: step, impulse, pulses, tables, periodic.

Step and impulse are closed forms (Rao, *Mechanical Vibrations*, 6th ed., sections 4.5.1
and 4.7; Inman, *Engineering Vibration*, 4th ed., sections 3.2 and 3.3). From rest, with zeta < 1,

.. math::

    x_{step}(t) = \frac{F_0}{k}\Big[1 - e^{-\zeta\omega_n t}\big(\cos\omega_d t
        + \frac{\zeta}{\sqrt{1-\zeta^2}}\sin\omega_d t\big)\Big],\qquad
    x_{impulse}(t) = \frac{I}{m\omega_d} e^{-\zeta\omega_n t}\sin\omega_d t,

the step peaking at t_p = pi / omega_d with the overshoot e^{-zeta pi / sqrt(1 - zeta^2)}
(Ogata, *Modern Control Engineering*, 5th ed., section 5-3). Both are the free response
(:func:`aerovib.sdof.free.free_response`) from the right initial state, so that every damping
class, zeta = 1 exactly and zeta > 1 included, is exact.

Every other force (:mod:`aerovib.sdof.signals`: a pulse, a table, a CSV record or a
periodic force) goes through the one integrator,
:func:`aerovib.numerics.discretize.second_order_response` (exact for a force that is
piecewise linear between samples); a periodic force's steady state is the sum of its
harmonic responses (:mod:`aerovib.sdof.periodic`).

Peaks and the 2 % settling time are read between samples on the cubic Hermite interpolant of
the exact samples (:func:`aerovib.numerics.discretize.peak`).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Annotated, Any, Literal

import numpy as np
from pydantic import Field

from ..budget import require_memory
from ..errors import ModelError, Problem
from ..numerics.discretize import peak, second_order_response, settling_time
from ..results import new_axes, value
from ..schema import analysis
from ..units import quantity
from .free import _time_to_rest, free_response
from .periodic import SteadyState, periodic_force, periodic_steady_state
from .signals import (
    PULSES,
    SMOOTH_PULSE_SAMPLES,  # noqa: F401 (re-exported)
    Excitation,
    aligned_time_step,
    excitation,
    read_table_file,  # noqa: F401 (re-exported)
    signal,
)
from .system import SDOF, CoordinateResult

__all__ = [
    "PULSES",
    "Excitation",
    "TimeResponse",
    "aligned_time_step",
    "excitation",
    "forced_response",
    "impulse_response",
    "signal",
    "step_response",
]

SETTLING_BAND = 0.02
"""The 2 % criterion of the settling time."""

SAMPLES_PER_PERIOD = 50
"""Default time step: a fiftieth of the damped (or natural) period."""

MAX_STEPS = 20_000_000

BYTES_PER_SAMPLE = 160
"""Peak memory of one time sample of a response [bytes]: time, force, x, v and the
recurrence's temporaries (measured: 94 for a force history, 130 for a step)."""


def _period(system: SDOF) -> float | None:
    """The time scale of the system: damped or natural period, else the time constant."""
    p = system.properties()
    return p.damped_period or p.period or p.time_constant


def _steps(duration: float, dt: float, key: str) -> int:
    n = math.ceil(duration / dt - 1e-9)
    if n > MAX_STEPS:
        raise ModelError(
            Problem(
                key,
                f"needs {n:,} time steps, more than {MAX_STEPS:,}; shorten the "
                "duration or give a longer time_step",
            )
        )
    require_memory(BYTES_PER_SAMPLE * n, f"{n:,} time steps", key)
    return n


def _sample_problems(system: SDOF, settings: Mapping[str, Any]) -> list[Problem]:
    """The memory of ``points`` samples."""
    points = settings["points"]
    try:
        require_memory(BYTES_PER_SAMPLE * points, f"{points:,} samples", "points")
    except ModelError as error:
        return error.problems
    return []


def _integrate(
    system: SDOF,
    exc: Excitation,
    dt: float,
    end: float,
    x0: float,
    v0: float,
    hold: str,
    method: str,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Time, force, displacement and velocity from exc.start to ``end`` (or just past it).

    The span of the force and what follows it are two runs of the integrator, the second
    starting from the state the first ends in: a jump at the end of the force is exact.
    """
    m, c, k = system.m, system.c, system.stiffness
    n_force = _steps(exc.end - exc.start, dt, "time_step")
    n_total = _steps(end - exc.start, dt, "duration")
    t = np.arange(max(n_total, n_force) + 1, dtype=float)
    t *= dt
    t += exc.start
    t[n_force] = exc.end
    force = np.empty(t.size)
    force[: n_force + 1] = exc.sampled(t[: n_force + 1], dt)
    force[n_force + 1 :] = exc.after
    x, v = (
        a[0]
        for a in second_order_response(
            k / m, c / m, force[: n_force + 1], dt, x0, v0, hold, method, force_scale=1.0 / m
        )
    )
    if n_total > n_force:
        f_after = np.full(n_total - n_force + 1, exc.after / m)
        x2, v2 = (
            a[0]
            for a in second_order_response(k / m, c / m, f_after, dt, x[-1], v[-1], hold, method)
        )
        x, v = np.concatenate([x, x2[1:]]), np.concatenate([v, v2[1:]])
    keep = n_total + 1
    return t[:keep], force[:keep], x[:keep], v[:keep]


# -- results -----------------------------------------------------------------------------------


@dataclass(frozen=True)
class TimeResponse(CoordinateResult):
    """Response of an sdof system to a step, an impulse or a force history."""

    headline = ("peak_displacement", "peak_time", "overshoot", "settling_time")

    coordinate: str = value("", "translation or rotation")
    excitation: str = value("", "the force applied")
    time: np.ndarray = value("s", "sample times", axis="time")
    force: np.ndarray | None = value(
        "N", "F(t) at the sample times (none for an impulse)", table=False
    )
    displacement: np.ndarray = value("m", "x(t)")
    velocity: np.ndarray = value("m/s", "x'(t)")
    peak_time: float | None = value("s", "when |x| is largest (first peak of a step or impulse)")
    peak_displacement: float | None = value("m", "x at peak_time (the largest |x|)")
    final_displacement: float | None = value("m", "where x settles (F_end / k), when stable")
    overshoot: float | None = value("", "(peak - final) / final, for a nonzero final value")
    settling_time: float | None = value(
        "s", "from then on within 2 % of the final value (of the peak when it is 0)"
    )
    period: float | None = value("s", "period of a periodic force")
    harmonics: np.ndarray | None = value("", "harmonic numbers n = 0 .. N kept", table=False)
    harmonic_frequencies_rad_s: np.ndarray | None = value(
        "rad/s", "n omega of each harmonic", table=False
    )
    force_coefficients: np.ndarray | None = value(
        "N", "rows [a_n, b_n] of F = a_0/2 + sum a_n cos n w t + b_n sin n w t", table=False
    )
    force_amplitudes: np.ndarray | None = value(
        "N", "sqrt(a_n^2 + b_n^2) (n = 0: the mean)", table=False
    )
    response_amplitudes: np.ndarray | None = value(
        "m", "amplitude of each harmonic of x (n = 0: the mean)", table=False
    )
    response_phases: np.ndarray | None = value(
        "rad", "lag of each harmonic of x behind that of F", table=False
    )
    force_synthesis_error: float | None = value(
        "", "relative RMS error of the truncated force series (Parseval)"
    )
    response_synthesis_error: float | None = value(
        "", "relative RMS error of the truncated displacement series"
    )
    stiffness: float = value("N/m", "k", table=False)

    def figures(self) -> dict[str, Any]:
        found = {"response": self.plot}
        if self.force is not None:
            found["force"] = self.plot_force
        if self.harmonics is not None:
            found["spectrum"] = self.plot_spectrum
        return found

    def plot(self, ax: Any = None) -> Any:
        """x(t), with the peak, the final value and its 2 % band."""
        ax = new_axes(ax)
        unit = "rad" if self.coordinate == "rotation" else "m"
        ax.plot(self.time, self.displacement, color="C0", label="x(t)")
        if self.final_displacement is not None and self.settling_time is not None:
            final = self.final_displacement
            band = SETTLING_BAND * (abs(final) or abs(self.peak_displacement or 0.0))
            ax.axhspan(final - band, final + band, color="C2", alpha=0.15, label="±2 % band")
            ax.axvline(self.settling_time, color="C2", lw=0.8, ls="--", label="settling time")
        if self.peak_time is not None and self.time[0] <= self.peak_time <= self.time[-1]:
            ax.plot([self.peak_time], [self.peak_displacement], "o", color="C3", label="peak")
        ax.axhline(0, color="0.6", lw=0.6)
        ax.set_xlabel("time [s]")
        ax.set_ylabel(f"displacement [{unit}]")
        ax.set_title(f"Response to {self.excitation}")
        ax.legend(loc="best")
        return ax

    def plot_force(self, ax: Any = None) -> Any:
        """F(t) at the sample times."""
        ax = new_axes(ax)
        ax.plot(self.time, self.force, color="C1")
        ax.axhline(0, color="0.6", lw=0.6)
        ax.set_xlabel("time [s]")
        ax.set_ylabel("torque [N m]" if self.coordinate == "rotation" else "force [N]")
        ax.set_title(f"Force: {self.excitation}")
        return ax

    def plot_spectrum(self, ax: Any = None) -> Any:
        """Force (as the static displacement |F_n| / k) and response amplitude per harmonic.

        Shown up to the last harmonic whose response is 1e-3 of the largest (at most 60).
        """
        ax = new_axes(ax)
        unit = "rad" if self.coordinate == "rotation" else "m"
        x = self.response_amplitudes
        big = np.flatnonzero(x >= 1e-3 * x.max()) if x.max() > 0 else np.array([0])
        n = self.harmonics[: min(max(int(big[-1]), 10), 60) + 1]
        x = x[n]
        if self.stiffness:
            static = self.force_amplitudes[n] / abs(self.stiffness)
            on = static > 0
            ax.plot(n[on], static[on], "s", mfc="none", color="C1", label="|F_n| / k")
        ax.stem(n[x > 0], x[x > 0], basefmt=" ", label="|X_n|")
        ax.set_yscale("log")
        ax.set_xlabel("harmonic n")
        ax.set_ylabel(f"amplitude [{unit}]")
        ax.set_title("Harmonic spectrum of force and response")
        ax.legend(loc="best")
        return ax


# -- analyses ----------------------------------------------------------------------------------


def _final_and_band(system: SDOF, force_after: float, peak_value: float | None):
    """The value x settles to and the 2 % half-band, or (None, None) when it does not settle."""
    if system.stability != "asymptotically_stable":
        return None, None
    final = force_after / system.stiffness
    band = SETTLING_BAND * (abs(final) if final != 0 else abs(peak_value or 0.0))
    return final, band


def _overshoot(final: float | None, peak_value: float | None) -> float | None:
    if not final or peak_value is None:
        return None
    return max((peak_value - final) / final, 0.0)


def _closed_form_settling(t, x, v, final, band, response):
    """Settling time read on the samples, then solved on the closed form ``response(t)``."""
    dt = t[1] - t[0]
    ts = settling_time(x, v, dt, final, band, t0=t[0])
    if ts is None or ts == t[0]:
        return ts
    import scipy.optimize

    def excess(time: float) -> float:
        return abs(float(response(np.array([time]))[0]) - final) - band

    lo, hi = max(ts - dt, t[0]), min(ts + dt, t[-1])
    if excess(lo) > 0 > excess(hi):
        return scipy.optimize.brentq(excess, lo, hi, xtol=1e-15 * max(ts, 1.0))
    return ts


def _settling_duration(system: SDOF) -> float:
    """Long enough to settle within 2 %: 1.5 times the envelope's settling time."""
    p = system.properties()
    zeta, wn = p.damping_ratio, p.natural_frequency_rad_s
    if zeta is not None and 0 < zeta < 1:
        settle = -math.log(SETTLING_BAND * math.sqrt(1 - zeta * zeta)) / (zeta * wn)
        return max(1.5 * settle, 3 * p.damped_period)
    if p.time_constant and zeta and zeta >= 1:  # x ~ t e^{-t/tau} at worst (critical)
        return 3.0 * math.log(1 / SETTLING_BAND) * p.time_constant
    return 10 * (p.period or p.time_constant or 1.0)


def _step_problems(system: SDOF, settings: Mapping[str, Any]) -> list[Problem]:
    """A positive stiffness: the response tends to F0 / k."""
    if system.stiffness <= 0:
        return [Problem("stiffness", "must be positive for a step response (x -> F0/k)")]
    return _sample_problems(system, settings)


@analysis(check=_step_problems)
def step_response(
    system: SDOF,
    *,
    force_amplitude: quantity("force", "nonzero", rotational="torque"),
    duration: quantity("time", "positive") | None = None,
    points: Annotated[int, Field(ge=2, le=10_000_000)] = 1001,
) -> TimeResponse:
    r"""Response from rest to a step force F0 applied at t = 0, in closed form.

    x = F0/k plus the free response from x(0) = -F0/k, for zeta < 1
    x = F0/k [1 - e^{-zeta wn t}(cos wd t + zeta/sqrt(1-zeta^2) sin wd t)] (Rao section 4.7,
    the step response and its specifications; Inman section 3.2). The first peak is at
    t_p = pi/wd with the overshoot e^{-zeta pi/sqrt(1 - zeta^2)}; a critically damped or
    overdamped system creeps up to F0/k without overshoot.

    Parameters
    ----------
    system : SDOF
        Needs a positive stiffness (the final value F0 / k).
    force_amplitude : float or str [N or N m]
        F0, the height of the step.
    duration : float or str [s], optional
        Default: 1.5 times the 2 % settling time (ten periods when undamped).
    points : int
        Number of samples, 2 to 10,000,000.

    Returns
    -------
    TimeResponse
        ``time``, ``displacement``, ``peak_time``, ``peak_displacement``, ``overshoot``,
        ``settling_time`` (2 % of F0/k), ``final_displacement`` = F0/k.

    Examples
    --------
    >>> from aerovib import SDOF
    >>> r = step_response(SDOF(mass=1, stiffness=100, damping_ratio=0.1), force_amplitude=100)
    >>> round(r.overshoot, 6), round(r.peak_time, 6)   # e^{-0.1 pi/sqrt(0.99)}, pi/wd
    (0.729248, 0.315742)
    """
    m, c, k = system.m, system.c, system.stiffness
    f0 = force_amplitude
    final = f0 / k
    t = np.linspace(0.0, duration or _settling_duration(system), points)

    def response(times: np.ndarray) -> np.ndarray:
        return final + free_response(m, c, k, -final, 0.0, times)[0]

    dx, v = free_response(m, c, k, -final, 0.0, t)
    x = final + dx
    props = system.properties()
    zeta = props.damping_ratio
    peak_time = peak_value = overshoot = settling = None
    if zeta is not None and 0 <= zeta < 1:
        wd = props.damped_frequency_rad_s
        peak_time = math.pi / wd
        overshoot = math.exp(-zeta * math.pi / math.sqrt((1 - zeta) * (1 + zeta)))
        peak_value = final * (1 + overshoot)
    elif zeta is not None and zeta >= 1:
        peak_value, overshoot = final, 0.0  # approached, never passed
    if system.stability == "asymptotically_stable":
        settling = _closed_form_settling(t, x, v, final, SETTLING_BAND * abs(final), response)
    return TimeResponse(
        coordinate=system.coordinate,
        excitation=f"a step of {f0:.6g} {'N m' if system.coordinate == 'rotation' else 'N'}",
        time=t,
        force=np.full(t.size, f0),
        displacement=x,
        velocity=v,
        peak_time=peak_time,
        peak_displacement=peak_value,
        final_displacement=final if system.stability == "asymptotically_stable" else None,
        overshoot=overshoot,
        settling_time=settling,
        stiffness=k,
    )


@analysis(check=_sample_problems)
def impulse_response(
    system: SDOF,
    *,
    impulse: quantity("impulse", "nonzero", rotational="rotational_damping"),
    duration: quantity("time", "positive") | None = None,
    points: Annotated[int, Field(ge=2, le=10_000_000)] = 1001,
) -> TimeResponse:
    r"""Response from rest to an impulse I at t = 0 (a blow), in closed form.

    x = I h(t), with the impulse response function h(t) = e^{-zeta wn t} sin(wd t) / (m wd)
    for zeta < 1 (Rao section 4.5.1, the impulse response function): the free response from
    x(0) = 0, x'(0) = I/m, exact for every damping class. Its peak is the first stationary point,
    t_p = atan2(wd, zeta wn) / wd (pi / (2 wn) undamped, 1/wn at zeta = 1).

    Parameters
    ----------
    system : SDOF
    impulse : float or str [N s, or N m s for rotation]
        I, the time integral of the blow.
    duration : float or str [s], optional
        Default: 1.5 times the 2 % settling time (ten periods when undamped).
    points : int
        Number of samples, 2 to 10,000,000.

    Returns
    -------
    TimeResponse
        ``time``, ``displacement``, ``peak_time``, ``peak_displacement``, ``settling_time``
        (within 2 % of the peak about 0).

    Examples
    --------
    >>> from aerovib import SDOF
    >>> r = impulse_response(SDOF(mass=2, stiffness=200), impulse="1 N s")
    >>> round(r.peak_displacement, 6), round(r.peak_time, 6)   # I/(m wn), pi/(2 wn)
    (0.05, 0.15708)
    """
    m, c, k = system.m, system.c, system.stiffness
    v0 = impulse / m
    t = np.linspace(0.0, duration or _settling_duration(system), points)
    x, v = free_response(m, c, k, 0.0, v0, t)
    stable = system.stability in ("asymptotically_stable", "marginally_stable") and k > 0
    peak_time = peak_value = settling = None
    if stable:
        peak_time = _time_to_rest(m, c, k, 0.0, v0)
        peak_value = float(free_response(m, c, k, 0.0, v0, np.array([peak_time]))[0][0])
    elif t.size > 1:
        peak_time, peak_value = (float(a) for a in peak(x, v, t[1] - t[0]))
    final, band = _final_and_band(system, 0.0, peak_value) if stable else (None, None)
    if final is not None:
        settling = _closed_form_settling(
            t, x, v, final, band, lambda s: free_response(m, c, k, 0.0, v0, s)[0]
        )
    unit = "N m s" if system.coordinate == "rotation" else "N s"
    return TimeResponse(
        coordinate=system.coordinate,
        excitation=f"an impulse of {impulse:.6g} {unit}",
        time=t,
        force=None,
        displacement=x,
        velocity=v,
        peak_time=peak_time,
        peak_displacement=peak_value,
        final_displacement=final,
        settling_time=settling,
        stiffness=k,
    )


def _periodic_response(
    system: SDOF,
    spec: Mapping[str, Any],
    duration: float | None,
    time_step: float | None,
) -> TimeResponse:
    m, c, k = system.m, system.c, system.stiffness
    full, label, force_of = periodic_force(spec, "N m" if system.coordinate == "rotation" else "N")
    period = full.period
    steady: SteadyState = periodic_steady_state(
        m, c, k, full, harmonics=spec["harmonics"], tolerance=spec["tolerance"]
    )
    scale = _period(system)
    wanted = time_step or min(period / 200, scale / SAMPLES_PER_PERIOD if scale else period)
    per_period = math.ceil(period / wanted - 1e-9)  # the step divides the period
    dt = period / per_period
    end = duration or 2 * period
    t = np.arange(_steps(end, dt, "duration") + 1) * dt
    x, v = steady.sampled(per_period, t.size)
    series = steady.series
    tp, xp = peak(x, v, dt)
    return TimeResponse(
        coordinate=system.coordinate,
        excitation=label,
        time=t,
        force=force_of(t),
        displacement=x,
        velocity=v,
        peak_time=float(tp),
        peak_displacement=float(xp),
        period=period,
        harmonics=series.harmonics,
        harmonic_frequencies_rad_s=series.frequencies_rad_s,
        force_coefficients=np.stack([series.cos_coefficients, series.sin_coefficients], axis=1),
        force_amplitudes=series.amplitudes,
        response_amplitudes=steady.amplitudes,
        response_phases=steady.phases,
        force_synthesis_error=series.synthesis_error,
        response_synthesis_error=steady.response_error,
        stiffness=k,
    )


def _forced_problems(system: SDOF, settings: Mapping[str, Any]) -> list[Problem]:
    """No initial conditions with a periodic force (its response is the steady state)."""
    if "periodic" in settings["force"]:
        for key in ("initial_displacement", "initial_velocity"):
            if settings[key] is not None:
                message = (
                    "is not used with a periodic force: the response is its steady "
                    "state (give the force as a table for the start-up)"
                )
                return [Problem(key, message)]
    return []


@analysis(check=_forced_problems)
def forced_response(
    system: SDOF,
    *,
    force: signal("force", rotational="torque"),
    duration: quantity("time", "positive") | None = None,
    time_step: quantity("time", "positive") | None = None,
    initial_displacement: quantity("length", rotational="angle") | None = None,
    initial_velocity: quantity("velocity", rotational="frequency") | None = None,
    hold: Literal["foh", "zoh"] = "foh",
    method: Literal["exact", "duhamel"] = "exact",
) -> TimeResponse:
    """Response to a pulse, a table, a CSV file or a periodic force (see the module docstring).

    Parameters
    ----------
    system : SDOF
    force : table
        One of ``{ pulse = "half_sine", amplitude = F0, duration = t_d }`` (pulses
        rectangular, half_sine, triangular, sawtooth, ramp), ``{ table = { time = [...],
        value = [...] } }``, ``{ file = "force.csv" }`` (columns time, value; relative to the
        model file) or ``{ periodic = { wave = "square", amplitude = F0, period = tau } }``
        (waves square, triangle, sawtooth; optional mean, and harmonics = N or tolerance on
        the displacement, default 1e-6; or table or file giving one period).
    duration : float or str [s], optional
        Default: past the end of the force, 1.5 times the system's 2 % settling time (two
        periods of a periodic force).
    time_step : float or str [s], optional
        Default: a fiftieth of the system's period, made to divide the pulse (or the
        record's own spacing, or the period of a periodic force, of which it is at most
        1/200); at least 2000 steps across a half-sine.
    initial_displacement, initial_velocity : float or str [m, m/s], optional
        Default: at rest. Not used with a periodic force, whose response is the steady state.
    hold : {"foh", "zoh"}
        Force between samples: piecewise linear or held constant.
    method : {"exact", "duhamel"}
        Exact recurrence or the Duhamel convolution (the same numbers; for comparison).

    Returns
    -------
    TimeResponse
        ``time``, ``force``, ``displacement``, ``velocity``, ``peak_time``,
        ``peak_displacement``, ``final_displacement``, ``overshoot``, ``settling_time``;
        periodic: ``harmonics``, ``force_coefficients``, ``response_amplitudes``,
        ``response_phases``, the synthesis errors.

    Examples
    --------
    >>> from aerovib import SDOF
    >>> s = SDOF(mass=1, stiffness=(2 * np.pi) ** 2)           # T = 1 s, undamped
    >>> r = forced_response(s, force={"pulse": "rectangular", "amplitude": 1, "duration": 0.5})
    >>> round(r.peak_displacement * s.stiffness, 9)                    # 2 F0/k for t_d >= T/2
    2.0
    """
    if "periodic" in force:
        return _periodic_response(system, force["periodic"], duration, time_step)
    exc = excitation(force, "N m" if system.coordinate == "rotation" else "N")
    scale = _period(system)
    wanted = time_step or (scale / SAMPLES_PER_PERIOD if scale else (exc.end - exc.start) / 1000)
    dt = aligned_time_step(exc, wanted, smooth_floor=time_step is None)
    end = duration if duration is not None else exc.end + _settling_duration(system)
    x0, v0 = initial_displacement or 0.0, initial_velocity or 0.0
    t, f, x, v = _integrate(system, exc, dt, max(end, exc.start + dt), x0, v0, hold, method)
    tp, xp = (float(a) for a in peak(x, v, dt, t0=t[0]))
    final, band = _final_and_band(system, exc.after, xp)
    settling = None
    if final is not None and t[-1] > exc.end:  # the force has ended: x settles to `final`
        settling = settling_time(x, v, dt, final, band, t0=t[0])
    return TimeResponse(
        coordinate=system.coordinate,
        excitation=exc.label,
        time=t,
        force=f,
        displacement=x,
        velocity=v,
        peak_time=tp,
        peak_displacement=xp,
        final_displacement=final,
        overshoot=_overshoot(final, xp),
        settling_time=settling,
        stiffness=system.stiffness,
    )
