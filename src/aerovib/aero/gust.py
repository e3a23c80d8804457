r"""Random gusts and buffeting: gust spectra, the Sears function, response PSDs and RMS values.

**Gust spectra** of the vertical gust velocity w_g, one-sided and in the temporal frequency
omega [rad/s] seen by an aircraft at speed U (Omega = omega / U is the spatial frequency),
normalized so that their integral over 0 < omega < infinity is the gust variance sigma^2
(MIL-HDBK-1797, *Flying Qualities of Piloted Aircraft*, 1997, section 4.9.3, the vertical
components; Hoblit, *Gust Loads on Aircraft: Concepts and Applications*, AIAA, 1988,
chapter 2):

.. math::

    \Phi_{Dryden}(\omega) = \sigma^2 \frac{L}{\pi U}
        \frac{1 + 3 (L\omega/U)^2}{[1 + (L\omega/U)^2]^2},\qquad
    \Phi_{von\,Karman}(\omega) = \sigma^2 \frac{L}{\pi U}
        \frac{1 + \frac{8}{3} (a L\omega/U)^2}{[1 + (a L\omega/U)^2]^{11/6}}

with the scale length L and a = Gamma(1/3) / (sqrt(pi) Gamma(5/6)) = 1.33898 (the handbooks'
1.339, here exact, so that the von Karman spectrum integrates to sigma^2 to round-off).

**The Sears function** (Sears, J. Aeronaut. Sci. 8, 1941; Bisplinghoff, Ashley & Halfman,
*Aeroelasticity*, 1955, section 5-7; Fung, *An Introduction to the Theory of
Aeroelasticity*, 1955, section 6.11) weights the lift of a thin airfoil in a sinusoidal gust
w_g e^{i omega (t - x/U)} whose phase is taken at mid-chord:

.. math:: S(k) = C(k)\,[J_0(k) - i J_1(k)] + i J_1(k) = \frac{1}{ik\,[K_0(ik) + K_1(ik)]}

so that L = 2 pi rho U b w_g S(k) (circulatory, at the quarter chord). With the phase taken
at the leading edge instead, S_LE(k) = S(k) e^{-ik}. The approximation ``kussner`` is the
transform of Sears & Sparks' fit of Kussner's function, psi(s) = 1 - 0.5 e^{-0.13 s} -
0.5 e^{-s} (s in semichords; J. Aeronaut. Sci. 8, 1941): S_LE(k) ~ 1 - 0.5 ik/(ik + 0.13) -
0.5 ik/(ik + 1), which the time-domain model of :mod:`aerovib.aero.servo` uses;
``quasi_steady`` is S = 1.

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

**Integration**: the frequency integrals are Gauss-Legendre quadrature on panels graded
geometrically towards each aeroelastic pole (its half-width |Re s| sets the finest panel),
towards the gust spectrum's corner U/L and between the table's frequencies, plus the tail
beyond the last panel mapped by omega = omega_max / t^3 onto 0 < t <= 1: the integrals
converge exponentially, and an SDOF under white noise gives Crandall's closed form to 1e-10.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Annotated, Any, Literal

import numpy as np
import scipy.special
from pydantic import Field

from ..errors import AnalysisError, Problem
from ..results import Result, new_axes, value
from ..schema import analysis
from ..units import quantity
from .flutter import AeroelasticSystem, pk_sweep
from .section import TypicalSection
from .theodorsen import theodorsen
from .wing import Wing

__all__ = [
    "KUSSNER",
    "VON_KARMAN_A",
    "BuffetResponse",
    "GustResponse",
    "dryden_psd",
    "frequency_quadrature",
    "gust_psd",
    "rice_exceedance",
    "sears_function",
    "section_buffet",
    "section_gust",
    "spectral_moments",
    "von_karman_psd",
    "wing_buffet",
    "wing_gust",
]

VON_KARMAN_A = scipy.special.gamma(1 / 3) / (math.sqrt(math.pi) * scipy.special.gamma(5 / 6))
"""a = Gamma(1/3) / (sqrt(pi) Gamma(5/6)) = 1.33898 of the von Karman spectrum."""

KUSSNER = ((0.5, 0.13), (0.5, 1.0))
"""(A_j, b_j) of Sears & Sparks' Kussner function psi(s) = 1 - sum A_j e^{-b_j s}."""

SCALE_LENGTH = {"dryden": 533.4, "von_karman": 762.0}
"""Default scale lengths [m]: 1750 ft and 2500 ft (MIL-HDBK-1797, above 2000 ft)."""


# -- spectra and the Sears function ----------------------------------------------------------
def dryden_psd(frequency: Any, intensity: float, scale_length: float, speed: float) -> np.ndarray:
    """One-sided Dryden PSD of the vertical gust velocity [(m/s)^2 / (rad/s)].

    Parameters
    ----------
    frequency : array_like [rad/s]
        omega, the temporal frequency at speed U.
    intensity : float [m/s]
        sigma_w, the RMS gust velocity.
    scale_length : float [m]
        L.
    speed : float [m/s]
        U.

    Examples
    --------
    >>> float(dryden_psd(0.0, 1.0, 100.0, 50.0)) * math.pi   # sigma^2 L / U at omega = 0
    2.0
    """
    x = np.asarray(frequency, dtype=float) * scale_length / speed
    base = intensity**2 * scale_length / (math.pi * speed)
    return base * (1 + 3 * x * x) / (1 + x * x) ** 2


def von_karman_psd(
    frequency: Any, intensity: float, scale_length: float, speed: float
) -> np.ndarray:
    """One-sided von Karman PSD of the vertical gust velocity [(m/s)^2 / (rad/s)].

    Parameters as :func:`dryden_psd`.
    """
    x = VON_KARMAN_A * np.asarray(frequency, dtype=float) * scale_length / speed
    base = intensity**2 * scale_length / (math.pi * speed)
    return base * (1 + 8 / 3 * x * x) / (1 + x * x) ** (11 / 6)


def gust_psd(
    spectrum: Literal["dryden", "von_karman"],
    frequency: Any,
    intensity: float,
    scale_length: float,
    speed: float,
) -> np.ndarray:
    """The Dryden or von Karman one-sided vertical-gust PSD (module docstring)."""
    if spectrum == "dryden":
        return dryden_psd(frequency, intensity, scale_length, speed)
    if spectrum == "von_karman":
        return von_karman_psd(frequency, intensity, scale_length, speed)
    raise ValueError(f"unknown spectrum {spectrum!r}")


def sears_function(
    k: Any,
    approximation: Literal["exact", "kussner", "quasi_steady"] = "exact",
    reference: Literal["midchord", "leading_edge"] = "midchord",
) -> np.ndarray:
    """The Sears function S(k), gust phase at mid-chord (or at the leading edge).

    Parameters
    ----------
    k : float or array_like
        Reduced frequency omega b / U (S(-k) = conj S(k)).
    approximation : {"exact", "kussner", "quasi_steady"}
        Bessel functions and Theodorsen's C(k); the transform of Sears & Sparks' Kussner
        function; or S = 1.
    reference : {"midchord", "leading_edge"}
        Where the gust's phase is taken: S_LE = S e^{-ik}.

    Examples
    --------
    >>> complex(sears_function(0.0))
    (1+0j)
    >>> s = sears_function(np.array([0.5]))
    >>> round(float(s.real[0]), 4), round(float(s.imag[0]), 4)
    (0.5246, -0.044)
    """
    k = np.asarray(k, dtype=float)
    x = np.abs(k)
    if approximation == "quasi_steady":
        s = np.ones(k.shape, dtype=complex)
    elif approximation == "kussner":
        ik = 1j * x
        le = np.ones(k.shape, dtype=complex)
        for a, b in KUSSNER:
            le = le - a * ik / (ik + b)
        s = le if reference == "leading_edge" else le * np.exp(1j * x)
        return np.where(k < 0, np.conj(s), s)
    elif approximation == "exact":
        j0, j1 = scipy.special.j0(x), scipy.special.j1(x)
        s = theodorsen(x) * (j0 - 1j * j1) + 1j * j1
    else:
        raise ValueError(f"unknown approximation {approximation!r}")
    if reference == "leading_edge" and approximation == "exact":
        s = s * np.exp(-1j * x)
    return np.where(k < 0, np.conj(s), s)


# -- frequency integration ---------------------------------------------------------------------
def frequency_quadrature(
    poles: Any = (),
    *,
    frequency_max: float | None = None,
    frequency_min: float = 0.0,
    breakpoints: Any = (),
    tail: bool = True,
    order: int = 8,
) -> tuple[np.ndarray, np.ndarray]:
    """Nodes and weights for int_{frequency_min}^{oo} f(omega) domega of a spectrum with peaks.

    Panels are graded geometrically (doubling) away from each pole s (centre |Im s|,
    half-width |Re s|), so that each panel is short against its distance to the nearest pole
    and ``order``-point Gauss-Legendre converges exponentially; ``breakpoints`` (and a
    logarithmic grid, 4 panels per decade) add edges; beyond ``frequency_max`` the tail is
    mapped by omega = omega_max / t^3 (exact for f ~ omega^-2, smooth for omega^-5/3 and
    faster decay). Without ``tail`` the integral stops at ``frequency_max`` (band-limited).

    Parameters
    ----------
    poles : array_like of complex [1/s]
        Poles of the integrand (lightly damped modes, the spectrum's corner i U / L).
    frequency_max : float [rad/s], optional
        End of the panels (default 4 max |s|).
    frequency_min : float [rad/s]
        Start (default 0).
    breakpoints : array_like [rad/s]
        More panel edges (where the integrand has a kink, as a tabulated PSD).
    tail : bool
        Integrate beyond ``frequency_max`` to infinity.
    order : int
        Gauss-Legendre points per panel.

    Returns
    -------
    nodes, weights : ndarray
        Increasing nodes [rad/s] and their weights.

    Examples
    --------
    A Lorentzian of half-width 0.01 at omega = 1, whose integral over omega > 0 is
    1/2 + arctan(100) / pi:

    >>> x, w = frequency_quadrature([-0.01 + 1j])
    >>> value = w @ (0.01 / np.pi / ((x - 1) ** 2 + 1e-4))
    >>> round(float(value / (0.5 + math.atan(100) / math.pi)), 12)
    1.0
    """
    poles = np.atleast_1d(np.asarray(poles, dtype=complex))
    centers, widths = np.abs(poles.imag), np.abs(poles.real)
    extent = np.abs(poles)
    top = frequency_max if frequency_max is not None else 4.0 * float(extent.max(initial=1.0))
    lo = float(frequency_min)
    if top <= lo:
        raise ValueError("frequency_max must exceed frequency_min")
    edges = [np.array([lo, top]), np.asarray(breakpoints, dtype=float).ravel()]
    for c, g in zip(centers, widths, strict=True):
        g = max(g, 1e-9 * max(c, top))
        steps = g * 2.0 ** np.arange(-2, 80)
        steps = steps[steps < 2 * top]
        edges += [np.array([c]), c + steps, c - steps]
    first = max(lo, 1e-6 * top) if lo > 0 else 1e-6 * top
    decades = max(1, math.ceil(math.log10(top / first)))
    edges.append(np.geomspace(first, top, 4 * decades + 1))
    e = np.concatenate(edges)
    e = np.unique(e[(e >= lo) & (e <= top)])
    e = e[np.concatenate([[True], np.diff(e) > 1e-13 * top])]
    x, w = np.polynomial.legendre.leggauss(order)
    half = np.diff(e)[:, None] / 2
    nodes = (e[:-1, None] + half * (x[None, :] + 1)).ravel()
    weights = (half * w[None, :]).ravel()
    if tail:  # omega = top / t^3, d omega = 3 top t^-4 dt on 0 < t <= 1, in four panels
        t_edges = np.linspace(0.0, 1.0, 5)
        th = np.diff(t_edges)[:, None] / 2
        t = (t_edges[:-1, None] + th * (x[None, :] + 1)).ravel()
        wt = (th * w[None, :]).ravel()
        nodes = np.concatenate([nodes, top / t**3])
        weights = np.concatenate([weights, wt * 3 * top / t**4])
    order_ = np.argsort(nodes)
    return nodes[order_], weights[order_]


def spectral_moments(
    nodes: np.ndarray, weights: np.ndarray, psd: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """RMS sigma = (int Phi)^(1/2) and Rice's N_0 = sqrt(int omega^2 Phi / int Phi) / 2 pi [Hz].

    ``psd`` (..., m) one-sided, on the ``nodes`` [rad/s] of :func:`frequency_quadrature`.
    """
    m0 = psd @ weights
    m2 = psd @ (weights * nodes**2)
    with np.errstate(invalid="ignore", divide="ignore"):
        n0 = np.sqrt(m2 / m0) / (2 * math.pi)
    return np.sqrt(m0), n0


def rice_exceedance(level: Any, rms: float, zero_crossing_rate: float) -> np.ndarray:
    """Rice's rate of up-crossings of ``level``, N = N_0 exp(-level^2 / (2 sigma^2)) [1/s].

    >>> round(float(rice_exceedance(0.0, 2.0, 3.0)), 12)
    3.0
    """
    level = np.asarray(level, dtype=float)
    return zero_crossing_rate * np.exp(-(level**2) / (2 * rms**2))


# -- the aeroelastic plant ----------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class _Plant:
    """What a random-response analysis needs of a typical section or a wing."""

    system: AeroelasticSystem
    gust: Any  # gust(k, sears) -> (m, n): forces per unit q and unit w_g / U
    buffet: Any  # buffet(center_of_pressure) -> (n,): forces per unit pressure
    outputs: dict  # name -> (row (n,), unit)
    loads: Any = None  # loads(omega, k, x, applied, q) -> {name: (m,)}: force summation
    gust_strips: Any = None  # gust_strips(k, sears) -> (m, G, 2) per strip
    buffet_strips: Any = None  # buffet_strips(center_of_pressure) -> (G, 2)


def _section_plant(section: TypicalSection, aerodynamics: str, apparent_mass: bool) -> _Plant:
    n = len(section.coordinates)
    r = section.aerodynamic_terms()["r"][:n]

    def gust(k: np.ndarray, sears: str) -> np.ndarray:
        return sears_function(k, sears, "leading_edge")[:, None] * r

    def buffet(center_of_pressure: float) -> np.ndarray:
        b = section.b
        arm = ((section.a + 1) / 2 - center_of_pressure) * 2 * b
        f = np.zeros(n)
        f[:2] = [-2 * b, 2 * b * arm]  # (-L, M_EA) per unit pressure; no hinge moment
        return f

    units = {"plunge": "m", "pitch": "rad", "flap": "rad"}
    outputs = {name: (np.eye(n)[i], units[name]) for i, name in enumerate(section.coordinates)}
    system = section.aeroelastic_system(model=aerodynamics, apparent_mass=apparent_mass)
    return _Plant(system, gust, buffet, outputs)


def _wing_plant(wing: Wing, aerodynamics: str, apparent_mass: bool) -> _Plant:
    """The wing: tip deflection and twist from the modes, root shear, moment and torque by
    force summation (:meth:`aerovib.aero.wing.Wing.root_loads`)."""
    system = wing.aeroelastic_system(model=aerodynamics, apparent_mass=apparent_mass)
    outputs = wing.outputs()
    outputs["root_shear"] = (None, "N")
    outputs["root_moment"] = (None, "N m")
    outputs["root_torque"] = (None, "N m")

    def loads(omega, k, x, applied, q) -> dict:
        aero = wing.strip_matrices(k, aerodynamics, apparent_mass)
        return wing.root_loads(omega, x, q, aero, applied)

    return _Plant(
        system,
        wing.gust_force,
        wing.buffet_force,
        outputs,
        loads,
        wing.gust_strips,
        wing.buffet_strips,
    )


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


def _random(plant: _Plant, speed: float, excitation, poles_extra, breakpoints, band):
    """PSDs, RMS values and N_0 of every output under one excitation.

    ``excitation(omega, k) -> (forces (m, n), input psd (m,), strip forces (m, G, 2) or
    None)``; ``band`` (lo, hi) limits the integral to a band (buffet) or is None (to
    infinity). An output whose row is None is a root load by force summation
    (``plant.loads``).
    """
    system = plant.system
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
    if plant.loads is not None:
        q = 0.5 * system.air_density * speed**2
        for lo in range(0, nodes.size, 256):  # the strips of 256 frequencies at a time
            part = slice(lo, lo + 256)
            chunk = plant.loads(nodes[part], k[part], x[part], applied[part], q)
            for name, v in chunk.items():
                summed.setdefault(name, []).append(v)
        summed = {name: np.concatenate(v) for name, v in summed.items()}
    psd, rms, n0, units = {}, {}, {}, {}
    for name, (row, unit) in plant.outputs.items():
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
class GustResponse(_RandomPlots, Result):
    """Response to continuous random turbulence (docs/model-reference.md, ``gust``)."""

    speed: float = value("m/s", "U")
    dynamic_pressure: float = value("Pa", "rho U^2 / 2")
    spectrum: str = value("", "dryden or von_karman")
    intensity: float = value("m/s", "sigma_w, the RMS vertical gust velocity")
    scale_length: float = value("m", "L")
    sears: str = value("", "the Sears function: exact, kussner or quasi_steady")
    input_rms: float = value("m/s", "the gust RMS by the same quadrature (= intensity)")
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
    frequencies_rad_s: np.ndarray = value("rad/s", "quadrature nodes of the PSD curves")
    input_psd: np.ndarray = value("(m/s)^2/(rad/s)", "one-sided gust PSD")
    psd: dict = value("", "one-sided PSD of every output [unit^2 / (rad/s)]")
    plot_frequency_max: float = value("rad/s", "end of the plotted band", table=False)
    input_label = "gust PSD [(m/s)² / (rad/s)]"


@dataclass(frozen=True)
class BuffetResponse(_RandomPlots, Result):
    """Response to a band-limited buffet pressure spectrum (``buffet``)."""

    speed: float = value("m/s", "U")
    dynamic_pressure: float = value("Pa", "rho U^2 / 2")
    center_of_pressure: float = value("", "fraction of chord from the leading edge")
    input_rms: float = value("Pa", "RMS buffet pressure (integral of the table)")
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
    frequencies_rad_s: np.ndarray = value("rad/s", "quadrature nodes of the PSD curves")
    input_psd: np.ndarray = value("Pa^2/(rad/s)", "one-sided buffet pressure PSD")
    psd: dict = value("", "one-sided PSD of every output [unit^2 / (rad/s)]")
    plot_frequency_max: float = value("rad/s", "end of the plotted band", table=False)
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
    plant: _Plant,
    speed: float,
    spectrum: str,
    intensity: float,
    scale_length: float | None,
    sears: str,
) -> GustResponse:
    scale = scale_length if scale_length is not None else SCALE_LENGTH[spectrum]
    q = 0.5 * plant.system.air_density * speed**2
    corner = speed / scale / (VON_KARMAN_A if spectrum == "von_karman" else 1.0)

    def excitation(omega, k):
        force = q / speed * plant.gust(k, sears)
        strips = None if plant.gust_strips is None else q / speed * plant.gust_strips(k, sears)
        return force, gust_psd(spectrum, omega, intensity, scale, speed), strips

    nodes, psd_in, rms_in, psd, rms, n0, units, top = _random(
        plant, speed, excitation, [complex(-corner, 0.0)], (), None
    )
    return GustResponse(
        speed=speed,
        dynamic_pressure=q,
        spectrum=spectrum,
        intensity=intensity,
        scale_length=scale,
        sears=sears,
        input_rms=rms_in,
        **_named_rms(rms),
        rms=rms,
        zero_crossing_rates_hz=n0,
        units=units,
        frequencies_rad_s=nodes,
        input_psd=psd_in,
        psd=psd,
        plot_frequency_max=top,
    )


Spectrum = Literal["dryden", "von_karman"]
Sears = Literal["exact", "kussner", "quasi_steady"]
Aero = Literal["unsteady", "quasi_steady"]


@analysis
def section_gust(
    system: TypicalSection,
    *,
    speed: quantity("velocity", "positive"),
    intensity: quantity("velocity", "positive") = 1.0,
    spectrum: Spectrum = "von_karman",
    scale_length: quantity("length", "positive") | None = None,
    sears: Sears = "exact",
    aerodynamics: Aero = "unsteady",
    apparent_mass: bool = True,
) -> GustResponse:
    """Response of a typical section to continuous vertical turbulence (PSDs, RMS, Rice).

    Parameters
    ----------
    system : TypicalSection
    speed : float or str [m/s]
        U, below the flutter and divergence speeds.
    intensity : float or str [m/s]
        sigma_w, RMS vertical gust velocity (default 1 m/s: the responses per unit RMS).
    spectrum : {"von_karman", "dryden"}
        The gust spectrum (module docstring).
    scale_length : float or str [m], optional
        L (default 762 m for von Karman, 533.4 m for Dryden: MIL-HDBK-1797 above 2000 ft).
    sears : {"exact", "kussner", "quasi_steady"}
        The Sears function, its Kussner-function approximation, or S = 1.
    aerodynamics : {"unsteady", "quasi_steady"}
        Motion-induced forces: Theodorsen, or C = 1.
    apparent_mass : bool
        Keep the apparent-mass terms.

    Returns
    -------
    GustResponse
        ``rms_plunge``, ``rms_pitch``, PSD curves, Rice's N_0 of each output.
    """
    plant = _section_plant(system, aerodynamics, apparent_mass)
    return _gust(plant, speed, spectrum, intensity, scale_length, sears)


@analysis
def wing_gust(
    system: Wing,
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
    """Response of a wing to continuous vertical turbulence: tip deflection, root moment.

    The gust is uniform along the span (a one-dimensional spectrum, its front parallel to
    the leading edge); each strip carries Sears-weighted lift.

    Parameters
    ----------
    system : Wing
    speed : float or str [m/s]
        U, below the flutter and divergence speeds.
    intensity : float or str [m/s]
        sigma_w, RMS vertical gust velocity (default 1 m/s).
    spectrum : {"von_karman", "dryden"}
        The gust spectrum.
    scale_length : float or str [m], optional
        L (default 762 m for von Karman, 533.4 m for Dryden).
    sears : {"exact", "kussner", "quasi_steady"}
        The Sears function, its Kussner-function approximation, or S = 1.
    aerodynamics : {"unsteady", "quasi_steady"}
        Motion-induced forces: Theodorsen strips, or C = 1.
    apparent_mass : bool
        Keep the apparent-mass terms.
    accuracy : float, optional
        A relative accuracy asked of every RMS: the modes are doubled until each
        ``rms_error_estimates`` entry is at most ``accuracy`` times its RMS, or no more modes
        are available (``accuracy_met`` says which). Without it the wing's own modes are used
        and the estimates only reported.

    Returns
    -------
    GustResponse
        ``rms_tip_displacement``, ``rms_root_moment`` (and tip twist, root torque), ``psd``.
    """
    return _wing_estimate(
        system,
        lambda wing: _gust(
            _wing_plant(wing, aerodynamics, apparent_mass),
            speed,
            spectrum,
            intensity,
            scale_length,
            sears,
        ),
        accuracy,
    )


def _buffet_problems(system: TypicalSection | Wing, settings: Mapping[str, Any]) -> list[Problem]:
    """A buffet PSD table: increasing frequencies >= 0, one finite value >= 0 at each."""
    f = np.asarray(settings["frequencies"], dtype=float)
    p = np.asarray(settings["psd"], dtype=float)
    problems = []
    if f.size < 2 or np.any(np.diff(f) <= 0) or f[0] < 0:
        problems.append(Problem("frequencies", "must be at least two increasing values >= 0"))
    if p.shape != f.shape:
        problems.append(Problem("psd", f"must have one value per frequency ({f.size})"))
    elif np.any(p < 0) or not np.all(np.isfinite(p)):
        problems.append(Problem("psd", "must be finite values >= 0"))
    return problems


def _buffet(plant, speed, frequencies, psd, psd_unit, center_of_pressure) -> BuffetResponse:
    f = np.asarray(frequencies, dtype=float)
    p = np.asarray(psd, dtype=float)
    if psd_unit == "Pa^2/Hz":
        p = p / (2 * math.pi)  # per rad/s
    q = 0.5 * plant.system.air_density * speed**2
    unit_force = plant.buffet(center_of_pressure)

    strips = None if plant.buffet_strips is None else plant.buffet_strips(center_of_pressure)

    def excitation(omega, k):
        force = np.broadcast_to(unit_force, (omega.size, unit_force.size))
        applied = None if strips is None else np.broadcast_to(strips, (omega.size, *strips.shape))
        return force, np.interp(omega, f, p), applied

    nodes, psd_in, rms_in, out, rms, n0, units, _ = _random(
        plant, speed, excitation, [], f, (float(f[0]), float(f[-1]))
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
    )


@analysis(check=_buffet_problems)
def section_buffet(
    system: TypicalSection,
    *,
    speed: quantity("velocity", "positive"),
    frequencies: list[quantity("frequency", "nonnegative")],
    psd: list[float],
    psd_unit: Literal["Pa^2/(rad/s)", "Pa^2/Hz"] = "Pa^2/(rad/s)",
    center_of_pressure: Annotated[float, Field(ge=0, le=1)] = 0.5,
    aerodynamics: Aero = "unsteady",
    apparent_mass: bool = True,
) -> BuffetResponse:
    """Buffeting of a typical section: a tabulated buffet pressure PSD, band-limited.

    Parameters
    ----------
    system : TypicalSection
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

    Returns
    -------
    BuffetResponse
    """
    plant = _section_plant(system, aerodynamics, apparent_mass)
    return _buffet(plant, speed, frequencies, psd, psd_unit, center_of_pressure)


@analysis(check=_buffet_problems)
def wing_buffet(
    system: Wing,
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
    """Buffeting of a wing: a tabulated pressure PSD on the whole wing, fully correlated.

    Parameters
    ----------
    system : Wing
    speed : float or str [m/s]
        U (sets the aerodynamic damping and stiffness).
    frequencies : list [rad/s]
        Frequencies of the table; the PSD is zero outside.
    psd : list of float
        One-sided PSD of the pressure at those frequencies, in ``psd_unit``; linear between.
    psd_unit : {"Pa^2/(rad/s)", "Pa^2/Hz"}
        Per rad/s or per Hz.
    center_of_pressure : float
        Where the buffet lift acts, fraction of chord from the leading edge.
    aerodynamics : {"unsteady", "quasi_steady"}
        Motion-induced forces.
    apparent_mass : bool
        Keep the apparent-mass terms.
    accuracy : float, optional
        A relative accuracy asked of every RMS, met by doubling the modes (as in
        :func:`wing_gust`).

    Returns
    -------
    BuffetResponse
        ``rms_tip_displacement``, ``rms_root_moment`` ..., PSDs.
    """
    return _wing_estimate(
        system,
        lambda wing: _buffet(
            _wing_plant(wing, aerodynamics, apparent_mass),
            speed,
            frequencies,
            psd,
            psd_unit,
            center_of_pressure,
        ),
        accuracy,
    )


def _finer_modes(wing: Wing) -> Wing | None:
    """The wing with twice its modes: assumed modes of both kinds doubled (up to 40), or twice
    the coupled FE modes (up to the mesh's DOFs); None when there are no more."""
    import dataclasses

    from .wing import ASSUMED_MAX, ASSUMED_MODES, FE_MODES

    if wing.finite_elements:
        n = 2 * (wing.modes or FE_MODES)
        return None if n > min(60, 4 * wing.mesh_elements) else dataclasses.replace(wing, modes=n)
    nb, nt = wing.modes or ASSUMED_MODES
    if 2 * max(nb, nt) > ASSUMED_MAX:
        return None
    return dataclasses.replace(wing, modes=(2 * nb, 2 * nt))


def _wing_estimate(wing: Wing, analyse: Any, accuracy: float | None = None) -> Any:
    """The response of ``wing`` with error estimates: 2 |rms_2n - rms_n| per output, from the
    same analysis with twice the modes (:func:`_finer_modes`). The error of the n-mode value
    is |rms_n - rms_2n| (1 + 1 / (2^p - 1)) for convergence like n^-p, within the estimate
    for any p >= 1 (the modal truncation of displacements and of loads by force summation
    converges faster than 1/n).

    With ``accuracy``, the modes are doubled (each finer run serving as the next coarse one)
    until every estimate is at most ``accuracy`` times its RMS or no finer model exists."""
    import dataclasses

    result = analyse(wing)
    finer = _finer_modes(wing)
    if finer is None:  # no estimate, so an accuracy asked for is not shown to be met
        return dataclasses.replace(
            result, accuracy=accuracy, accuracy_met=None if accuracy is None else False
        )
    while True:
        fine = analyse(finer)
        estimates = {name: 2.0 * abs(fine.rms[name] - v) for name, v in result.rms.items()}
        met = accuracy is not None and all(
            e <= accuracy * abs(result.rms[name]) for name, e in estimates.items()
        )
        further = _finer_modes(finer)
        if accuracy is None or met or further is None:
            break
        wing, result, finer = finer, fine, further
    return dataclasses.replace(
        result,
        rms_error_estimates=estimates,
        estimate_modes=finer.n,
        accuracy=accuracy,
        accuracy_met=None if accuracy is None else bool(met),
    )
