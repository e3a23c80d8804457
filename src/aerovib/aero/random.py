r"""Random response of every aeroelastic model: continuous turbulence (``gust``) and buffeting
(``buffet``), with PSDs, RMS values and Rice's exceedance rates.

**Response** (Hoblit chapter 3; Wright & Cooper, *Introduction to Aircraft Aeroelasticity and
Loads*, 2nd ed., 2015, chapter 16): at speed U and q = rho U^2 / 2 the coordinates answer a
unit harmonic gust with

.. math::

    x(\omega) = [K - \omega^2 M + i\omega C - q\,Q(k)]^{-1}\,\frac{q}{U}\,G(k),\qquad
    k = \frac{\omega b}{U}

(G: the generalized gust forces of the Sears-weighted lift), an output y = c . x has the PSD
Phi_y = |c . x|^2 Phi_wg and the RMS sigma_y = (int_0^oo Phi_y domega)^(1/2); Rice's formula
(Rice, Bell Syst. Tech. J. 23-24, 1944-45) gives the rate of up-crossings of a level y,

.. math:: N(y) = N_0\, e^{-y^2 / (2\sigma_y^2)},\qquad
          N_0 = \frac{1}{2\pi}\frac{\sigma_{\dot y}}{\sigma_y}
          = \frac{1}{2\pi}\sqrt{\frac{\int \omega^2 \Phi_y\,d\omega}{\int \Phi_y\,d\omega}}.

**Buffeting**: a band-limited PSD of a pressure acting on the whole wing (a table, zero
outside it) replaces the gust: x = [...]^{-1} B p with B the generalized forces of a unit
pressure (lift p c per unit span at a given centre of pressure).


The spectra, the Sears function and the frequency quadrature are in
:mod:`aerovib.aero.spectra`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Annotated, Any, Literal

import numpy as np
from pydantic import Field

from ..errors import AnalysisError, Problem
from ..results import Result, new_axes, value
from ..schema import analysis
from ..units import quantity
from .aerodynamics import AeroelasticSystem
from .lifting_surface import LiftingSurfaceWing
from .modal_lifting_surface import LiftingSurface
from .modal_lifting_surface_loads import noted_rows, why_no_root_loads
from .section import TypicalSection
from .spectra import (
    SCALE_LENGTH,
    VON_KARMAN_A,
    frequency_quadrature,
    gust_psd,
    rice_exceedance,
    spectral_moments,
)
from .sweeps import pk_sweep
from .wing import Wing

__all__ = ["BuffetResponse", "GustResponse", "RandomResponse", "buffet", "gust"]


# -- the response ---------------------------------------------------------------------------
def _poles(system: AeroelasticSystem, speed: float) -> np.ndarray:
    """The aeroelastic roots at ``speed`` (p-k, continued from still air); unstable: error."""
    sweep = pk_sweep(system, np.linspace(0.0, speed, 25))
    s = sweep.roots[-1]
    if np.any(s.real > 1e-9 * np.abs(s)):
        raise AnalysisError(
            f"the system is unstable at {speed:g} m/s (above its flutter or divergence speed): "
            "a random response has no stationary statistics there"
        )
    return s


def _frf(system: AeroelasticSystem, speed: float, omega: np.ndarray, force: np.ndarray):
    """Coordinates x(omega) answering the generalized forces ``force`` (m, n)."""
    q = 0.5 * system.air_density * speed**2
    k = omega * system.semichord / speed
    w = omega[:, None, None]
    a = system.stiffness - w**2 * system.mass + 1j * w * system.damping_matrix
    a = a - q * system.aerodynamics(k)
    return np.linalg.solve(a, force[..., None])[..., 0]


def _random(model, system, speed, excitation, poles_extra, breakpoints, band, aero_model):
    """PSDs, RMS values and N_0 of every output of ``model`` (its aeroelastic ``system``)
    under one excitation.

    ``excitation(omega, k) -> (forces (m, n), input psd (m,), strip forces (m, G, 2) or
    None)``; ``band`` (lo, hi) limits the integral to a band (buffet) or is None (to
    infinity). An output whose row is None is a load by force summation
    (``model.summed_loads``, with the motion's aerodynamics ``aero_model``).
    """
    poles = np.concatenate([_poles(system, speed), np.asarray(poles_extra, dtype=complex)])
    if band is None:
        nodes, weights = frequency_quadrature(poles, breakpoints=breakpoints)
    else:
        nodes, weights = frequency_quadrature(
            poles,
            frequency_min=band[0],
            frequency_max=band[1],
            breakpoints=breakpoints,
            tail=False,
        )
    k = nodes * system.semichord / speed
    force, input_psd, applied = excitation(nodes, k)
    x = _frf(system, speed, nodes, force)
    summed = {}
    outputs = model.response_outputs()
    if any(row is None for row, _ in outputs.values()):
        q = 0.5 * system.air_density * speed**2
        for lo in range(0, nodes.size, 256):  # the strips of 256 frequencies at a time
            part = slice(lo, lo + 256)
            chunk = model.summed_loads(nodes[part], k[part], x[part], applied[part], q, *aero_model)
            for name, v in chunk.items():
                summed.setdefault(name, []).append(v)
        summed = {name: np.concatenate(v) for name, v in summed.items()}
    psd, rms, n0, units = {}, {}, {}, {}
    for name, (row, unit) in outputs.items():
        y = summed[name] if row is None else x @ row
        p = np.abs(y) ** 2 * input_psd
        sigma, rate = spectral_moments(nodes, weights, p)
        psd[name], rms[name], n0[name], units[name] = p, float(sigma), float(rate), unit
    input_rms, _ = spectral_moments(nodes, weights, input_psd)
    top = 3.0 * float(np.max(np.abs(poles)))  # the plotted band
    return nodes, input_psd, float(input_rms), psd, rms, n0, units, top


# -- results ------------------------------------------------------------------------------------
class _RandomPlots:
    """Plots shared by the gust and buffet results."""

    input_label = "input PSD"

    def figures(self) -> dict[str, Any]:
        return {"input_psd": self.plot_input, "psd": self.plot, "exceedance": self.plot_exceedance}

    def _band(self) -> np.ndarray:
        x = np.asarray(self.frequencies_rad_s)
        return x <= self.plot_frequency_max

    def plot_input(self, ax: Any = None) -> Any:
        """The input PSD against frequency (log-log)."""
        ax = new_axes(ax)
        sel = self._band()
        ax.loglog(self.frequencies_rad_s[sel], self.input_psd[sel], "C0")
        ax.set_xlabel("ω [rad/s]")
        ax.set_ylabel(self.input_label)
        ax.set_title(f"{self.input_label} (RMS {self.input_rms:.4g})")
        return ax

    def plot(self, ax: Any = None) -> Any:
        """Each output's PSD, divided by its largest value, against frequency."""
        ax = new_axes(ax)
        sel = self._band()
        for name, p in self.psd.items():
            p = np.asarray(p)[sel]
            if p.max() > 0:
                label = f"{name} (RMS {self.rms[name]:.4g} {self.units[name]})"
                ax.loglog(self.frequencies_rad_s[sel], p / p.max(), label=label)
        ax.set_ylim(1e-6, 2)
        ax.set_xlabel("ω [rad/s]")
        ax.set_ylabel("PSD / max")
        ax.set_title(f"Response PSDs at {self.speed:.4g} m/s")
        ax.legend(loc="best", fontsize="small")
        return ax

    def plot_exceedance(self, ax: Any = None) -> Any:
        """Rice's exceedance rate N(y) = N_0 exp(-y^2 / 2 sigma^2) of each output."""
        ax = new_axes(ax)
        ratio = np.linspace(0, 5, 101)
        for name in self.psd:
            if self.rms[name] > 0:
                ax.semilogy(
                    ratio,
                    rice_exceedance(ratio, 1.0, self.zero_crossing_rates_hz[name]),
                    label=f"{name} (N0 = {self.zero_crossing_rates_hz[name]:.3g}/s)",
                )
        ax.set_xlabel("level y / σ_y")
        ax.set_ylabel("exceedances per second")
        ax.set_title("Rice's formula")
        ax.legend(loc="best", fontsize="small")
        return ax

    def summary(self) -> list[tuple[str, str, str]]:
        rows = Result.summary(self)
        for name, rate in self.zero_crossing_rates_hz.items():
            rows.append((f"N0 {name}", f"{rate:.6g} 1/s", "Rice: zero up-crossings per second"))
        return rows


@dataclass(frozen=True)
class RandomResponse(_RandomPlots, Result):
    """The keys that the gust and buffet responses share: the RMS values of every output,
    their error estimates (a wing), Rice's N_0 and the PSD curves."""

    headline = ("rms", "rms_tip_displacement", "rms_tip_twist", "rms_root_moment")

    speed: float = value("m/s", "U")
    dynamic_pressure: float = value("Pa", "rho U^2 / 2")
    rms_tip_displacement: float | None = value("m", "wing: RMS tip deflection")
    rms_tip_twist: float | None = value("rad", "wing: RMS tip twist")
    rms_root_moment: float | None = value(
        "N m", "wing: RMS root bending moment EI w''(0), by force summation"
    )
    rms_root_torque: float | None = value(
        "N m", "wing: RMS root torque GJ theta'(0), by force summation"
    )
    rms_root_shear: float | None = value("N", "wing: RMS root shear, by force summation")
    rms_plunge: float | None = value("m", "section: RMS plunge")
    rms_pitch: float | None = value("rad", "section: RMS pitch")
    rms: dict = value("", "RMS of every output")
    rms_error_estimates: dict | None = value(
        "", "wing: bound on each RMS's modal-truncation error, 2 |RMS(2n modes) - RMS|"
    )
    estimate_modes: int | None = value("", "wing: the modes of the estimate's finer model")
    accuracy: float | None = value("", "wing: relative accuracy asked of every RMS (refines)")
    accuracy_met: bool | None = value(
        "", "wing: every rms_error_estimate <= accuracy times its RMS (null: no target)"
    )
    zero_crossing_rates_hz: dict = value("1/s", "Rice's N_0 of every output")
    units: dict = value("", "unit of every output")
    frequencies_rad_s: np.ndarray = value(
        "rad/s", "quadrature nodes of the PSD curves", axis="frequency"
    )
    psd: dict = value("", "one-sided PSD of every output [unit^2 / (rad/s)]")
    plot_frequency_max: float = value("rad/s", "end of the plotted band", table=False)
    root_loads_note: str | None = value(
        "", "why the root loads are null (a mode set without grid masses)", table=False
    )

    def summary(self) -> list[tuple[str, str, str]]:
        keys = ("rms_root_moment", "rms_root_torque", "rms_root_shear")
        return noted_rows(super().summary(), keys, self.root_loads_note)


@dataclass(frozen=True)
class GustResponse(RandomResponse):
    """Response to continuous random turbulence (docs/model-reference.md, ``gust``)."""

    spectrum: str = value("", "dryden or von_karman")
    intensity: float = value("m/s", "sigma_w, the RMS vertical gust velocity")
    scale_length: float = value("m", "L")
    sears: str = value("", "the Sears function: exact, kussner or quasi_steady")
    input_rms: float = value("m/s", "the gust RMS by the same quadrature (= intensity)")
    a_bar: dict = value(
        "", "A-bar of every output, RMS per unit RMS gust velocity [unit/(m/s)] (CS-25.341(b))"
    )
    input_psd: np.ndarray = value("(m/s)^2/(rad/s)", "one-sided gust PSD")
    input_label = "gust PSD [(m/s)² / (rad/s)]"


@dataclass(frozen=True)
class BuffetResponse(RandomResponse):
    """Response to a band-limited buffet pressure spectrum (``buffet``)."""

    center_of_pressure: float = value("", "fraction of chord from the leading edge")
    input_rms: float = value("Pa", "RMS buffet pressure (integral of the table)")
    input_psd: np.ndarray = value("Pa^2/(rad/s)", "one-sided buffet pressure PSD")
    input_label = "buffet pressure PSD [Pa² / (rad/s)]"


def _named_rms(rms: dict) -> dict[str, float | None]:
    keys = (
        "tip_displacement",
        "tip_twist",
        "root_moment",
        "root_torque",
        "root_shear",
        "plunge",
        "pitch",
    )
    return {f"rms_{k}": rms.get(k) for k in keys}


# -- analyses -----------------------------------------------------------------------------------
def _gust(
    model: TypicalSection | Wing,
    speed: float,
    spectrum: str,
    intensity: float,
    scale_length: float | None,
    sears: str,
    aerodynamics: str,
    apparent_mass: bool,
) -> GustResponse:
    system = model.aeroelastic_system(model=aerodynamics, apparent_mass=apparent_mass)
    scale = scale_length if scale_length is not None else SCALE_LENGTH[spectrum]
    q = 0.5 * system.air_density * speed**2
    corner = speed / scale / (VON_KARMAN_A if spectrum == "von_karman" else 1.0)
    summed = any(row is None for row, _ in model.response_outputs().values())

    def excitation(omega, k):
        force = q / speed * model.gust_force(k, sears)
        strips = q / speed * model.gust_strips(k, sears) if summed else None
        return force, gust_psd(spectrum, omega, intensity, scale, speed), strips

    nodes, psd_in, rms_in, psd, rms, n0, units, top = _random(
        model,
        system,
        speed,
        excitation,
        [complex(-corner, 0.0)],
        (),
        None,
        (aerodynamics, apparent_mass),
    )
    return GustResponse(
        speed=speed,
        dynamic_pressure=q,
        spectrum=spectrum,
        intensity=intensity,
        scale_length=scale,
        sears=sears,
        input_rms=rms_in,
        a_bar={name: v / intensity for name, v in rms.items()},
        **_named_rms(rms),
        rms=rms,
        zero_crossing_rates_hz=n0,
        units=units,
        frequencies_rad_s=nodes,
        input_psd=psd_in,
        psd=psd,
        plot_frequency_max=top,
        root_loads_note=why_no_root_loads(model, rms),
    )


Spectrum = Literal["dryden", "von_karman"]
Sears = Literal["exact", "kussner", "quasi_steady"]
Aero = Literal["unsteady", "quasi_steady"]


def _gust_problems(
    system: TypicalSection | Wing | LiftingSurfaceWing | LiftingSurface, settings: Mapping[str, Any]
) -> list[Problem]:
    """The model's own rules (a section takes no ``accuracy``)."""
    return system.analysis_problems("gust", settings)


@analysis(check=_gust_problems)
def gust(
    system: TypicalSection | Wing | LiftingSurfaceWing | LiftingSurface,
    *,
    speed: quantity("velocity", "positive"),
    intensity: quantity("velocity", "positive") = 1.0,
    spectrum: Spectrum = "von_karman",
    scale_length: quantity("length", "positive") | None = None,
    sears: Sears = "exact",
    aerodynamics: Aero = "unsteady",
    apparent_mass: bool = True,
    accuracy: Annotated[float, Field(gt=0, lt=0.1)] | None = None,
) -> GustResponse:
    """Response to continuous vertical turbulence (PSDs, RMS, Rice), of a section or a wing.

    A wing's gust is uniform along the span (a one-dimensional spectrum, its front parallel
    to the leading edge); each strip carries Sears-weighted lift.

    Parameters
    ----------
    system : TypicalSection or Wing
    speed : float or str [m/s]
        U, below the flutter and divergence speeds.
    intensity : float or str [m/s]
        sigma_w, RMS vertical gust velocity (default 1 m/s: the responses per unit RMS).
    spectrum : {"von_karman", "dryden"}
        The gust spectrum (:mod:`aerovib.aero.spectra`).
    scale_length : float or str [m], optional
        L (default 762 m for von Karman, 533.4 m for Dryden: MIL-HDBK-1797 above 2000 ft).
    sears : {"exact", "kussner", "quasi_steady"}
        The Sears function, its Kussner-function approximation, or S = 1.
    aerodynamics : {"unsteady", "quasi_steady"}
        Motion-induced forces: Theodorsen (strips), or C = 1.
    apparent_mass : bool
        Keep the apparent-mass terms.
    accuracy : float, optional
        Wing: a relative accuracy asked of every RMS: the modes are doubled until each
        ``rms_error_estimates`` entry is at most ``accuracy`` times its RMS, or no more modes
        are available (``accuracy_met`` says which). Without it the wing's own modes are used
        and the estimates only reported.

    Returns
    -------
    GustResponse
        ``rms_plunge``, ``rms_pitch`` (a section) or ``rms_tip_displacement``,
        ``rms_root_moment``, tip twist, root torque and shear (a wing); PSD curves and Rice's
        N_0 of each output.
    """
    return system.refine_response(
        lambda model: _gust(
            model, speed, spectrum, intensity, scale_length, sears, aerodynamics, apparent_mass
        ),
        accuracy,
    )


def _buffet_problems(
    system: TypicalSection | Wing | LiftingSurfaceWing | LiftingSurface, settings: Mapping[str, Any]
) -> list[Problem]:
    """A buffet PSD table: increasing frequencies >= 0, one finite value >= 0 at each; the
    model's own rules."""
    f = np.asarray(settings["frequencies"], dtype=float)
    p = np.asarray(settings["psd"], dtype=float)
    problems = []
    if f.size < 2 or np.any(np.diff(f) <= 0) or f[0] < 0:
        problems.append(Problem("frequencies", "must be at least two increasing values >= 0"))
    if p.shape != f.shape:
        problems.append(Problem("psd", f"must have one value per frequency ({f.size})"))
    elif np.any(p < 0) or not np.all(np.isfinite(p)):
        problems.append(Problem("psd", "must be finite values >= 0"))
    return problems + system.analysis_problems("buffet", settings)


def _buffet(
    model, speed, frequencies, psd, psd_unit, center_of_pressure, aerodynamics, apparent_mass
) -> BuffetResponse:
    system = model.aeroelastic_system(model=aerodynamics, apparent_mass=apparent_mass)
    f = np.asarray(frequencies, dtype=float)
    p = np.asarray(psd, dtype=float)
    if psd_unit == "Pa^2/Hz":
        p = p / (2 * math.pi)  # per rad/s
    q = 0.5 * system.air_density * speed**2
    unit_force = model.buffet_force(center_of_pressure)
    summed = any(row is None for row, _ in model.response_outputs().values())
    strips = model.buffet_strips(center_of_pressure) if summed else None

    def excitation(omega, k):
        force = np.broadcast_to(unit_force, (omega.size, unit_force.size))
        applied = None if strips is None else np.broadcast_to(strips, (omega.size, *strips.shape))
        return force, np.interp(omega, f, p), applied

    nodes, psd_in, rms_in, out, rms, n0, units, _ = _random(
        model,
        system,
        speed,
        excitation,
        [],
        f,
        (float(f[0]), float(f[-1])),
        (aerodynamics, apparent_mass),
    )
    return BuffetResponse(
        speed=speed,
        dynamic_pressure=q,
        center_of_pressure=center_of_pressure,
        input_rms=rms_in,
        **_named_rms(rms),
        rms=rms,
        zero_crossing_rates_hz=n0,
        units=units,
        frequencies_rad_s=nodes,
        input_psd=psd_in,
        psd=out,
        plot_frequency_max=float(f[-1]),
        root_loads_note=why_no_root_loads(model, rms),
    )


@analysis(check=_buffet_problems)
def buffet(
    system: TypicalSection | Wing | LiftingSurfaceWing | LiftingSurface,
    *,
    speed: quantity("velocity", "positive"),
    frequencies: list[quantity("frequency", "nonnegative")],
    psd: list[float],
    psd_unit: Literal["Pa^2/(rad/s)", "Pa^2/Hz"] = "Pa^2/(rad/s)",
    center_of_pressure: Annotated[float, Field(ge=0, le=1)] = 0.5,
    aerodynamics: Aero = "unsteady",
    apparent_mass: bool = True,
    accuracy: Annotated[float, Field(gt=0, lt=0.1)] | None = None,
) -> BuffetResponse:
    """Buffeting: a tabulated buffet pressure PSD, band-limited, on a section or on the whole
    wing (fully correlated).

    Parameters
    ----------
    system : TypicalSection or Wing
    speed : float or str [m/s]
        U (sets the aerodynamic damping and stiffness).
    frequencies : list [rad/s]
        Frequencies of the table (``"10 Hz"`` is 62.8 rad/s); the PSD is zero outside.
    psd : list of float
        One-sided PSD of the pressure at those frequencies, in ``psd_unit``; linear between.
    psd_unit : {"Pa^2/(rad/s)", "Pa^2/Hz"}
        Per rad/s or per Hz (divided by 2 pi).
    center_of_pressure : float
        Where the buffet lift acts, fraction of chord from the leading edge (0.5: a pressure
        uniform over the chord).
    aerodynamics : {"unsteady", "quasi_steady"}
        Motion-induced forces.
    apparent_mass : bool
        Keep the apparent-mass terms.
    accuracy : float, optional
        Wing: a relative accuracy asked of every RMS, met by doubling the modes (as in
        :func:`gust`).

    Returns
    -------
    BuffetResponse
        ``rms_plunge``, ``rms_pitch`` or ``rms_tip_displacement``, ``rms_root_moment`` ...,
        PSDs.
    """
    return system.refine_response(
        lambda model: _buffet(
            model,
            speed,
            frequencies,
            psd,
            psd_unit,
            center_of_pressure,
            aerodynamics,
            apparent_mass,
        ),
        accuracy,
    )
