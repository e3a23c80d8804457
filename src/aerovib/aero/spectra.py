r"""Gust spectra, the Sears function and the frequency integrals of random responses.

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

**Integration**: the frequency integrals are Gauss-Legendre quadrature on panels graded
geometrically towards each aeroelastic pole (its half-width |Re s| sets the finest panel),
towards the gust spectrum's corner U/L and between the table's frequencies, plus the tail
beyond the last panel mapped by omega = omega_max / t^3 onto 0 < t <= 1: the integrals
converge exponentially, and an SDOF under white noise gives Crandall's closed form to 1e-10.
"""

from __future__ import annotations

import math
from typing import Any, Literal

import numpy as np
import scipy.special

from .theodorsen import theodorsen

__all__ = [
    "KUSSNER",
    "SCALE_LENGTH",
    "VON_KARMAN_A",
    "dryden_psd",
    "frequency_quadrature",
    "gust_psd",
    "rice_exceedance",
    "sears_function",
    "spectral_moments",
    "von_karman_psd",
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
