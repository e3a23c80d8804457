r"""Harmonically forced vibration of an sdof system at one frequency: steady state and
total response.

The steady state of each forcing (force, support motion, unbalance; viscous and Coulomb
damping) is :mod:`aerovib.sdof.steady`; the curves against frequency are
:mod:`aerovib.sdof.sweep`. Their public names stay importable from here.

The total response from x(0), x'(0) is the free response from them
(:func:`aerovib.numerics.oscillator.free_response`) plus the forced response from rest
(:func:`aerovib.numerics.oscillator.harmonic_from_rest`), written with divided differences
of the exponential: exact through resonance at any damping, none included, where it is the
growing solution (F0 / 2k) (sin w_n t - w_n t cos w_n t) (Rao section 3.3), and with no
cancellation of a steady amplitude F0 / (2 zeta k) against a transient that starts equal
to it.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import AnalysisError, Problem
from ..numerics.oscillator import free_response, harmonic_from_rest
from ..results import new_axes, value
from ..schema import analysis
from ..units import quantity
from .steady import (
    FORCINGS,  # noqa: F401 (re-exported)
    NORMALIZED,
    RESONANCE_TOLERANCE,  # noqa: F401 (re-exported)
    BaseAmplitude,
    ForceAmplitude,
    Points,
    Unbalance,
    _amplitude_half_power,
    _coulomb_history,
    _forcing,
    _forcing_keys,
    _forcing_problems,
    _half_power,
    _length_scale,
    _peak,
    _plot_curves,
    _resonance,
    _resonant,
    _scalar,
    _steady_state,
    magnification_factor,
    phase_lag,
    transmissibility,
)
from .sweep import FrequencySweep, frequency_sweep
from .system import SDOF, CoordinateResult

__all__ = [
    "FrequencySweep",
    "HarmonicResponse",
    "frequency_sweep",
    "harmonic_response",
    "magnification_factor",
    "phase_lag",
    "transmissibility",
]


def _harmonic_problems(system: SDOF, settings: Mapping[str, Any]) -> list[Problem]:
    """The forcing, and no initial conditions with friction (the result is the steady state)."""
    problems = _forcing_problems(system, settings)
    if system.friction > 0:
        for key in ("initial_displacement", "initial_velocity"):
            if settings[key] != 0:
                message = "is not used with Coulomb friction: the result is the steady state alone"
                problems.append(Problem(key, message))
                break
    return problems


# -- time response ---------------------------------------------------------------------------
def _time_grid(w: float, wn: float, duration: float | None, points: int | None) -> np.ndarray:
    """Default: ten periods of the slower of w and w_n, 20 samples in the faster period."""
    end = duration or 10.0 * 2.0 * math.pi / min(w, wn)
    if points is None:
        points = int(min(max(1001, 20.0 * end * max(w, wn) / (2.0 * math.pi) + 1), 50_001))
    return np.linspace(0.0, end, points)


# -- harmonic: one frequency ------------------------------------------------------------------
@dataclass(frozen=True)
class HarmonicResponse(CoordinateResult):
    """Response of an sdof system to a harmonic forcing (sdof ``harmonic``)."""

    headline = ("amplitude", "phase", "transmitted_force", "transmissibility")

    coordinate: str = value("", "translation or rotation")
    excitation: str = value("", "force, base (support motion) or unbalance")
    frequency_rad_s: float = value("rad/s", "forcing frequency w")
    frequency_hz: float = value("Hz", "w / 2 pi")
    frequency_ratio: float = value("", "r = w / w_n")
    natural_frequency_rad_s: float = value("rad/s", "w_n = sqrt(k/m)")
    damping_ratio: float = value("", "zeta = c / c_c (viscous)")
    force_amplitude: float | None = value("N", "applied force amplitude: F0, or m0 e w^2")
    amplitude: float | None = value(
        "m", "steady-state amplitude X of x = X sin(wt - phi) (null at undamped resonance)"
    )
    phase: float = value(
        "rad",
        "phase lag phi of x behind the forcing (behind y for the base); with friction, of the "
        "displacement's peak behind the force's",
    )
    magnification_factor: float | None = value(
        "", "M = 1 / sqrt((1 - r^2)^2 + (2 zeta r)^2); X k / F0 with friction"
    )
    normalized_amplitude: float | None = value(
        "", "X / (F0/k) (force), X / Y (base), m X / (m0 e) (unbalance)"
    )
    transmissibility: float | None = value(
        "", "force transmissibility F_T / F0 (force, unbalance), X / Y (base)"
    )
    force_transmissibility: float | None = value(
        "", "F_T / F0 (force, unbalance); F_T / (k Y) = r^2 X / Y (base)"
    )
    displacement_transmissibility: float | None = value("", "X / Y (base excitation)")
    transmitted_force: float | None = value("N", "amplitude F_T of the force on the base")
    isolation_efficiency: float | None = value(
        "", "1 - transmissibility (negative: the mounting amplifies)"
    )
    relative_amplitude: float | None = value("m", "amplitude of z = x - y (base excitation)")
    relative_phase: float | None = value("rad", "phase lag of z behind y (base excitation)")
    resonance_frequency_rad_s: float | None = value(
        "rad/s", "peak of M, w_n sqrt(1 - 2 zeta^2) (null when zeta >= 1/sqrt 2)"
    )
    peak_magnification: float | None = value(
        "", "1 / (2 zeta sqrt(1 - zeta^2)) (null undamped or when zeta >= 1/sqrt 2)"
    )
    peak_amplitude_frequency_rad_s: float | None = value(
        "rad/s",
        "where this forcing's amplitude X is largest (viscous damping only): 0 for a force "
        "when zeta >= 1/sqrt 2, null for an unbalance then (the largest is approached as "
        "w -> infinity)",
    )
    peak_amplitude: float | None = value(
        "m", "the largest steady amplitude X over frequency (F0 / k, m0 e / m without a peak)"
    )
    half_power_frequency_low_rad_s: float | None = value(
        "rad/s", "the damper-power half-power point (alias of damper_half_power_frequency_low)"
    )
    half_power_frequency_high_rad_s: float | None = value(
        "rad/s", "alias of damper_half_power_frequency_high_rad_s"
    )
    damper_half_power_frequency_low_rad_s: float | None = value(
        "rad/s", "w_1 = w_n (sqrt(1 + zeta^2) - zeta): the damper's power is half its peak"
    )
    damper_half_power_frequency_high_rad_s: float | None = value(
        "rad/s", "w_2 = w_n (sqrt(1 + zeta^2) + zeta)"
    )
    amplitude_half_power_frequency_low_rad_s: float | None = value(
        "rad/s",
        "where the force's X = X(w_n) / sqrt 2 (Rao eq. 3.36): w^2 = w_n^2 (1 - 2 zeta^2 - "
        "2 zeta sqrt(1 + zeta^2)); null for zeta >= 1/sqrt 8",
    )
    amplitude_half_power_frequency_high_rad_s: float | None = value(
        "rad/s", "w^2 = w_n^2 (1 - 2 zeta^2 + 2 zeta sqrt(1 + zeta^2))"
    )
    bandwidth_rad_s: float = value(
        "rad/s", "damper-power half-power bandwidth w_2 - w_1 = 2 zeta w_n (exact)"
    )
    quality_factor: float | None = value("", "Q = 1 / (2 zeta) = w_n / (w_2 - w_1)")
    resonant: bool = value("", "undamped resonance: the amplitude grows without bound")
    resonant_growth_rate: float | None = value(
        "m/s", "at undamped resonance, the growth of x = -(F0 w_n / 2k) t cos w_n t"
    )
    friction_force: float | None = value("N", "Coulomb friction F")
    equivalent_viscous_amplitude: float | None = value(
        "m",
        "Coulomb friction: the approximate X of equivalent viscous damping (Rao); "
        "`amplitude` is Den Hartog's exact continuous motion",
    )
    equivalent_damping: float | None = value(
        "N s/m", "c_eq = 4 F / (pi w X_eq), X_eq the equivalent viscous amplitude"
    )
    friction_force_limit: float | None = value(
        "N", "pi F0 / 4: above it neither the exact nor the approximate motion is continuous"
    )
    includes_transient: bool = value(
        "", "x(t) is transient + steady state (false with friction: steady state only)"
    )
    time: np.ndarray = value("s", "sample times", axis="time")
    displacement: np.ndarray = value("m", "total response x(t)")
    velocity: np.ndarray = value("m/s", "x'(t)")
    steady_state: np.ndarray = value("m", "the steady-state (particular) part of x(t)")
    reference_amplitude: float = value("m", "L = F0/k, Y or m0 e/m", table=False)
    stiffness: float = value("N/m", "k", table=False)

    def figures(self) -> dict[str, Any]:
        return {"response": self.plot, "frequency_response": self.plot_frequency_response}

    def plot(self, ax: Any = None) -> Any:
        """x(t) (total) and its steady-state part; the growth envelope at resonance."""
        ax = new_axes(ax)
        unit = "rad" if self.coordinate == "rotation" else "m"
        ax.plot(self.time, self.displacement, color="C0", label="x(t)")
        ax.plot(self.time, self.steady_state, "--", color="C1", lw=1, label="steady state")
        if self.resonant_growth_rate:
            envelope = self.resonant_growth_rate * self.time
            ax.plot(self.time, envelope, ":", color="C3", lw=1, label="growth envelope")
            ax.plot(self.time, -envelope, ":", color="C3", lw=1)
        ax.axhline(0, color="0.6", lw=0.6)
        ax.set_xlabel("time [s]")
        ax.set_ylabel(f"displacement [{unit}]")
        resonance = " (undamped resonance)" if self.resonant else ""
        ax.set_title(
            f"{self.excitation.capitalize()} excitation at r = {self.frequency_ratio:.4g}"
            f"{resonance}"
        )
        ax.legend(loc="best")
        return ax

    def plot_frequency_response(self, ax: Any = None) -> Any:
        """This forcing's normalized amplitude against r, with the operating point marked."""
        ax = new_axes(ax)
        r = np.linspace(0.0, max(3.0, 1.3 * self.frequency_ratio), 601)
        friction = (
            4 * (self.friction_force or 0.0) / (math.pi * self.stiffness * self.reference_amplitude)
        )
        curve = _steady_state(self.excitation, r, self.damping_ratio, friction).normalized
        _plot_curves(ax, r, curve[None, :], np.array([self.damping_ratio]), log=False)
        if self.normalized_amplitude is not None:
            ax.plot(
                [self.frequency_ratio],
                [self.normalized_amplitude],
                "o",
                color="C3",
                label=f"operating point r = {self.frequency_ratio:.4g}",
            )
        ax.set_ylabel(NORMALIZED[self.excitation])
        ax.set_title("Steady-state amplitude against frequency ratio")
        ax.legend(loc="best")
        return ax


@analysis(check=_harmonic_problems)
def harmonic_response(
    system: SDOF,
    *,
    force_amplitude: ForceAmplitude | None = None,
    base_amplitude: BaseAmplitude | None = None,
    unbalance: Unbalance | None = None,
    frequency: quantity("frequency", "positive"),
    initial_displacement: quantity("length", rotational="angle") = 0.0,
    initial_velocity: quantity("velocity", rotational="frequency") = 0.0,
    duration: quantity("time", "positive") | None = None,
    points: Points | None = None,
) -> HarmonicResponse:
    """Steady state and total response to a harmonic force, support motion or unbalance.

    Parameters
    ----------
    system : SDOF
        Positive stiffness, non-negative damping; Coulomb friction with ``force_amplitude``
        or ``unbalance`` (Den Hartog's exact continuous motion, steady state only).
    force_amplitude : float or str [N or N m], optional
        F0 of the force F0 sin wt (a torque for ``coordinate = "rotation"``).
    base_amplitude : float or str [m or rad], optional
        Y of the support motion y = Y sin wt.
    unbalance : float or str [kg m], optional
        m0 e, eccentric mass times eccentricity: the force m0 e w^2 sin wt. The system's
        mass is the total mass, eccentric mass included. Give exactly one of the three.
    frequency : float or str [rad/s]
        The forcing frequency w; ``"1750 rpm"`` and ``"10 Hz"`` convert.
    initial_displacement : float or str [m or rad]
        x(0) of the total response (default 0: from rest).
    initial_velocity : float or str [m/s or rad/s]
        x'(0).
    duration : float or str [s], optional
        Default: ten periods of the slower of w and w_n.
    points : int, optional
        Samples of the time response, 2 to 10,000,000 (default: 20 in the faster period,
        at least 1001, at most 50,001).

    Returns
    -------
    HarmonicResponse
        ``amplitude``, ``phase``, ``magnification_factor``; ``transmissibility``,
        ``transmitted_force``, ``isolation_efficiency``; base: ``displacement_transmissibility``,
        ``relative_amplitude``; ``resonance_frequency_rad_s``, ``peak_magnification``,
        half-power points, ``bandwidth_rad_s``, ``quality_factor``; ``time``, ``displacement``.

    Raises
    ------
    ModelError
        No forcing or more than one; unbalance on a rotational system; base excitation or
        initial conditions with friction; a stiffness <= 0 or a negative damping.
    AnalysisError
        Coulomb friction under which the mass sticks during part of the cycle (outside
        Den Hartog's continuous motion, always when F >= pi F0 / 4).

    Notes
    -----
    The closed forms are in the module docstring (Rao, 6th ed., sections 3.3-3.7 and
    chapter 9; Den Hartog for friction). At undamped resonance (zeta = 0 and |r - 1| <=
    1e-12) there is no steady state: ``amplitude`` is null and ``resonant_growth_rate``
    gives the growth of the envelope (with friction, by the same energy balance,
    (F0 - 4 F / pi) w_n / 2k).

    Examples
    --------
    Rao's vehicle on a sinusoidal road (section 3.6): 1200 kg, 400 kN/m, zeta = 0.5, road
    amplitude 0.05 m and wavelength 6 m at 20 km/h (w = 2 pi v / lambda).

    >>> from aerovib import SDOF
    >>> car = SDOF(mass=1200, stiffness="400 kN/m", damping_ratio=0.5)
    >>> r = car.harmonic(base_amplitude="0.05 m", frequency=2 * math.pi * (20 / 3.6) / 6)
    >>> round(r.amplitude, 4), round(r.displacement_transmissibility, 4)
    (0.055, 1.101)
    """
    excitation, size = _forcing(_forcing_keys(force_amplitude, base_amplitude, unbalance))
    friction = system.friction
    x0, v0 = initial_displacement, initial_velocity
    m, c, k = system.m, system.c, system.stiffness
    wn, zeta, w = system.natural_frequency_rad_s, system.zeta, frequency
    r = w / wn
    scale = _length_scale(system, excitation, size)
    s = _steady_state(excitation, r, zeta, 4 * friction / (math.pi * k * scale))
    f0 = None if excitation == "base" else k * scale * (1.0 if excitation == "force" else r * r)
    b = float(s.friction_ratio) if s.friction_ratio is not None else 0.0
    if s.sticks is not None and bool(s.sticks):
        approximate = _scalar(scale * s.equivalent_viscous)
        hint = (
            f"; the equivalent viscous approximation gives X = {approximate:.6g}"
            if approximate is not None
            else f"; the equivalent viscous approximation needs F < pi F0 / 4 = "
            f"{math.pi * f0 / 4:.6g} and has no steady motion either"
        )
        raise AnalysisError(
            f"with Coulomb friction F = {friction:.6g} under F0 = {f0:.6g} at r = {r:.6g} the "
            "mass sticks during part of each cycle (outside Den Hartog's region of continuous "
            "motion): the exact stick-slip steady state is not computed" + hint
        )
    amplitude, phi = _scalar(scale * s.normalized), float(s.phase)
    approximate = None if s.equivalent_viscous is None else _scalar(scale * s.equivalent_viscous)
    resonant = bool(_resonant(r, zeta))
    # the static deflection of the undamped forcing: F0 / k, m0 e w^2 / k, or Y (k Y / k)
    delta = scale * (r * r if excitation == "unbalance" else 1.0)
    growth = (1.0 - b) * delta * wn / 2.0 if resonant else None

    t = _time_grid(w, wn, duration, points)
    if resonant:
        steady = -growth * t * np.cos(w * t)
        steady_v = -growth * (np.cos(w * t) - w * t * np.sin(w * t))
    else:
        steady = amplitude * np.sin(w * t - phi)
        steady_v = amplitude * w * np.cos(w * t - phi)
    if friction > 0:
        if not resonant:
            beta = friction / f0
            steady, steady_v = _coulomb_history(r, zeta, beta, wn * t)
            steady, steady_v = (f0 / k) * steady, (f0 / k) * wn * steady_v
        x, v = steady, steady_v
    else:
        # the force k delta sin wt, and c w Y cos wt from the support's velocity
        force = complex(k * delta, c * w * scale if excitation == "base" else 0.0)
        xh, vh = free_response(m, c, k, x0, v0, t)
        xf, vf = harmonic_from_rest(m, c, k, force, w, t)
        x, v = xh + xf, vh + vf

    w_res, peak_m = _resonance(wn, zeta)
    w_peak, peak = _peak(excitation, zeta, wn, scale) if friction == 0 else (None, None)
    low, high = _half_power(wn, zeta)
    amplitude_low, amplitude_high = _amplitude_half_power(wn, zeta)
    tr = _scalar(s.transmissibility)
    base = excitation == "base"
    return HarmonicResponse(
        coordinate=system.coordinate,
        excitation=excitation,
        frequency_rad_s=w,
        frequency_hz=w / (2 * math.pi),
        frequency_ratio=r,
        natural_frequency_rad_s=wn,
        damping_ratio=zeta,
        force_amplitude=f0,
        amplitude=amplitude,
        phase=phi,
        magnification_factor=_scalar(s.magnification),
        normalized_amplitude=_scalar(s.normalized),
        transmissibility=tr,
        force_transmissibility=_scalar(s.transmitted) if base else tr,
        displacement_transmissibility=tr if base else None,
        transmitted_force=_scalar(k * scale * s.transmitted),
        isolation_efficiency=1.0 - tr if tr is not None else None,
        relative_amplitude=_scalar(scale * s.relative) if base else None,
        relative_phase=float(s.relative_phase) if base else None,
        resonance_frequency_rad_s=w_res,
        peak_magnification=peak_m,
        peak_amplitude_frequency_rad_s=w_peak,
        peak_amplitude=peak,
        half_power_frequency_low_rad_s=low,
        half_power_frequency_high_rad_s=high,
        damper_half_power_frequency_low_rad_s=low,
        damper_half_power_frequency_high_rad_s=high,
        amplitude_half_power_frequency_low_rad_s=amplitude_low,
        amplitude_half_power_frequency_high_rad_s=amplitude_high,
        bandwidth_rad_s=2.0 * zeta * wn,  # = high - low exactly, without the cancellation
        quality_factor=_scalar(1.0 / (2.0 * zeta)) if zeta > 0 else None,
        resonant=resonant,
        resonant_growth_rate=growth,
        friction_force=friction or None,
        equivalent_viscous_amplitude=approximate,
        equivalent_damping=4 * friction / (math.pi * w * approximate)
        if friction and approximate
        else None,
        friction_force_limit=math.pi * f0 / 4 if friction else None,
        includes_transient=friction == 0,
        time=t,
        displacement=x,
        velocity=v,
        steady_state=steady,
        reference_amplitude=scale,
        stiffness=k,
    )
