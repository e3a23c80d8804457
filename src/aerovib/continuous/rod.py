r"""Second-order members: the longitudinal rod and the torsional shaft (and, through string.py,
the taut string), in closed form.

::

    x = 0                                  x = L
      |==================================|[M]   u(x, t) = U(x) cos(omega t)
      s u'' = mu u_tt,   c = sqrt(s / mu)        (a tip mass M, or a disk of inertia J)

    rod:    s = E A,  mu = rho A,    c = sqrt(E / rho)
    shaft:  s = G J,  mu = rho I_p,  c = sqrt(G / rho) (circular section, J = I_p)
    string: s = T,    mu = rho_l,    c = sqrt(T / rho_l)

With beta = omega L / c every mode is U = sin(beta x / L + phi_0): phi_0 = 0 at a fixed left
end, pi/2 at a free one. At x = L a fixed end needs sin(beta + phi_0) = 0; a free end
carrying a mass M needs s U'(L) = omega^2 M U(L), i.e. cot(beta + phi_0) = beta M / m with
m = mu L the member's mass; for the fixed-free rod that is the textbook beta tan beta = m / M
(Rao, *Mechanical Vibrations*, 6th ed., section 8.3, eq. 8.72; Inman, *Engineering
Vibration*, 4th ed., section 6.3). All cases are one monotone equation,

.. math::

    \beta = n\pi - \phi_0 + \operatorname{arctan2}(m, M \beta)

(arctan2 = pi/2 without a tip mass: beta = (n - 1/2) pi for fixed-free; 0 for a fixed right
end), solved by bisection in the bracket [n pi - phi_0, n pi - phi_0 + pi/2] for any n.
Modes are normalized to unit modal mass, int mu U^2 dx + M U(L)^2 = 1, in closed form.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np

from ..errors import ModelError, Problem
from ..schema import system
from ..units import quantity
from .analysis import GroundSpring, Member, PointMass, Segment
from .euler_bernoulli import bisect
from .fem import Attachment, Interval, wave_model

__all__ = ["Rod", "Shaft", "WaveModes", "wave_modes", "wave_roots"]

WaveBoundary = Literal["fixed-fixed", "fixed-free", "free-fixed", "free-free"]


def wave_roots(count: int, left: str, right: str, mass_ratio: float = math.inf) -> np.ndarray:
    """beta_n = omega_n L / c of the first ``count`` modes, rigid-body mode (0) included.

    Parameters
    ----------
    count : int
    left, right : {"fixed", "free"}
    mass_ratio : float
        m / M, the member's mass over the tip mass at a free right end (inf: no tip mass).

    Examples
    --------
    >>> np.round(wave_roots(3, "fixed", "free", 1.0), 4)  # x tan x = 1: A&S Table 4.19
    array([0.8603, 3.4256, 6.4373])
    """
    phi0 = 0.0 if left == "fixed" else math.pi / 2
    rigid = left == "free" and right == "free"
    n0 = 0 if left == "fixed" and right == "free" else 1
    n = np.arange(n0, n0 + count - int(rigid))
    base = n * math.pi - phi0
    if right == "fixed":
        roots = base
    elif math.isinf(mass_ratio):
        roots = base + math.pi / 2
    else:

        def g(b: np.ndarray) -> np.ndarray:
            return b - base - np.arctan2(mass_ratio, b)

        roots = bisect(g, np.maximum(base, 0.0), base + math.pi / 2)
    return np.concatenate([[0.0] if rigid else [], roots])[:count]


@dataclass(frozen=True)
class WaveModes:
    """Closed-form modes of a uniform second-order member (module docstring)."""

    beta: np.ndarray
    length: float
    mass_per_length: float
    phase: float
    amplitude: np.ndarray
    rotation: np.ndarray | None = None  # Timoshenko: Psi_n = rotation_n U_n' (else U_n')

    def shape(self, x: np.ndarray) -> np.ndarray:
        """U_n(x), unit modal mass: one row per mode."""
        t = self.beta[:, None] * np.asarray(x, float)[None, :] / self.length
        return self.amplitude[:, None] * np.sin(t + self.phase)

    def slope(self, x: np.ndarray) -> np.ndarray:
        """U_n'(x); for a Timoshenko beam the section rotation Psi_n(x), which a moment works on."""
        t = self.beta[:, None] * np.asarray(x, float)[None, :] / self.length
        k = self.beta[:, None] / self.length
        factor = 1.0 if self.rotation is None else self.rotation[:, None]
        return factor * self.amplitude[:, None] * k * np.cos(t + self.phase)

    def nodes(self, index: int) -> np.ndarray:
        """Interior zeros of mode ``index``: x = (j pi - phi_0) L / beta."""
        return sine_nodes(self.beta[index], self.phase, self.length)

    @property
    def closed_form_nodes(self) -> Any:
        """``nodes``: every mode is a sine."""
        return self.nodes


def sine_nodes(beta: float, phase: float, length: float) -> np.ndarray:
    """The zeros of sin(beta x / L + phase) in 0 < x < L: x = (j pi - phase) L / beta.

    Those within a few ulps of an end are the end's own zero (a support), not listed.
    """
    if beta == 0:
        return np.empty(0)
    j = np.arange(1, math.floor((beta + phase) / math.pi) + 1)
    x = (j * math.pi - phase) / beta
    return x[(x > 1e-12) & (x < 1 - 1e-12)] * length


def wave_modes(
    count: int, length: float, mass_per_length: float, left: str, right: str, tip: float = 0.0
) -> WaveModes:
    """Mass-normalized modes of a uniform rod, shaft or string; ``tip`` is M (or J) at x = L."""
    m = mass_per_length * length
    beta = wave_roots(count, left, right, m / tip if tip else math.inf)
    phase = 0.0 if left == "fixed" else math.pi / 2
    with np.errstate(divide="ignore", invalid="ignore"):
        integral = np.where(
            beta > 0,
            0.5
            - (np.sin(2 * (beta + phase)) - math.sin(2 * phase)) / np.where(beta > 0, 4 * beta, 1),
            1.0,
        )
    modal = m * integral + tip * np.sin(beta + phase) ** 2
    return WaveModes(beta, length, mass_per_length, phase, 1.0 / np.sqrt(modal))


class WaveMember(Member):
    """What rods, shafts and strings share: two ends fixed or free, a tip body, segments."""

    dimension_unit = "m"
    rate = 2  # linear elements: eigenvalue error O(h^2)

    def ends(self) -> tuple[str, str]:
        left, right = self.boundary.split("-")
        return left, right

    def _stiffness(self, segment: Any | None) -> float:  # s = EA, GJ or T
        raise NotImplementedError

    def _mass(self, segment: Any | None) -> float:  # mu
        raise NotImplementedError

    def _tip(self) -> float:
        raise NotImplementedError

    def wave_speed(self) -> float | None:
        """c = sqrt(s / mu) [m/s] of a uniform member (None when stepped)."""
        if self.segments:
            return None
        return math.sqrt(self._stiffness(None) / self._mass(None))

    def intervals(self) -> list[Interval]:
        pieces = self.segments or [None]
        return [
            Interval(
                self.total_length if p is None else p.length, self._stiffness(p), self._mass(p)
            )
            for p in pieces
        ]

    def attachments(self) -> list[Attachment]:
        out = [Attachment(self.total_length, mass=self._tip())] if self._tip() else []
        for p in self.point_masses or []:
            out.append(Attachment(p.position, mass=self._lumped(p)))
        for s in self.springs or []:
            out.append(Attachment(s.position, stiffness=self._spring(s)))
        return out

    def _lumped(self, p: PointMass) -> float:
        return p.mass

    def _spring(self, s: GroundSpring) -> float:
        return s.stiffness

    def analytic_reason(self) -> str | None:
        if self.segments or self.point_masses or self.springs:
            return "a stepped member or point masses or springs have no closed form"
        return None

    def analytic_modes(self, count: int) -> WaveModes:
        left, right = self.ends()
        return wave_modes(count, self.total_length, self._mass(None), left, right, self._tip())

    def analytic_beta(self, modes: WaveModes) -> np.ndarray:
        return modes.beta

    def frequencies(self, modes: WaveModes) -> np.ndarray:
        return modes.beta * self.wave_speed() / self.total_length

    def fe_model(
        self, elements: int, lumped: bool = False, extra: tuple = (), base: int | None = None
    ) -> Any:
        """The finite-element model on about ``elements`` elements (see fem.py)."""
        left, right = self.ends()
        items = [*self.attachments(), *extra]
        return wave_model(self.intervals(), elements, left, right, items, lumped, base)

    def check_wave(self, tip_key: str) -> list[Problem]:
        problems = self.check_common()
        if self._tip() and self.ends()[1] == "fixed":
            problems.append(
                Problem(tip_key, f"needs a free end at x = L (boundary is {self.boundary!r})")
            )
        return problems


@system
class Rod(WaveMember):
    """A rod in longitudinal vibration (uniform, stepped, with a tip mass).

    Parameters
    ----------
    length : float or str [m]
        Total length (the sum of the segments' lengths when ``segments`` are given).
    boundary : {"fixed-fixed", "fixed-free", "free-fixed", "free-free"}
        Ends at x = 0 and x = L.
    youngs_modulus : float or str [Pa]
        Young's modulus E.
    density : float or str [kg/m^3]
        Density rho of the material.
    area : float or str [m^2]
        Cross-section (or give ``diameter``).
    diameter : float or str [m], optional
        Solid circular section, instead of ``area``.
    tip_mass : float or str [kg], optional
        A rigid mass at x = L (a free end).
    segments : list of tables, optional
        Stepped rod: each ``{ length, area (or diameter), youngs_modulus, density }``; keys
        left out take the rod's values. Solved by finite elements.
    point_masses : list of tables, optional
        ``{ position, mass }``: rigid masses on the rod.
    springs : list of tables, optional
        ``{ position, stiffness }``: axial springs to ground.

    Examples
    --------
    >>> rod = Rod(length="1 m", youngs_modulus="200 GPa", density="7800 kg/m^3",
    ...           area="1 cm^2", boundary="fixed-free")
    >>> w1 = rod.modes(count=1).natural_frequencies_rad_s[0]
    >>> round(float(w1) / (np.pi / 2 * rod.wave_speed()), 9)
    1.0
    """

    kind = "rod"
    length: quantity("length", "positive") | None = None
    boundary: WaveBoundary = "fixed-free"
    youngs_modulus: quantity("modulus", "positive") | None = None
    density: quantity("density", "positive") | None = None
    area: quantity("area", "positive") | None = None
    diameter: quantity("length", "positive") | None = None
    tip_mass: quantity("mass", "nonnegative") = 0.0
    segments: list[Segment] | None = None
    point_masses: list[PointMass] | None = None
    springs: list[GroundSpring] | None = None

    def __post_init__(self) -> None:
        problems = self.check_wave("tip_mass")
        problems += self.require(("youngs_modulus", "density"), ("area", "diameter"))
        problems += self.check_attachments(("mass",), ("stiffness",))
        if problems:
            raise ModelError(problems)

    def _stiffness(self, p: Any | None) -> float:
        return self.value(p, "youngs_modulus") * self.section_area(p)

    def _mass(self, p: Any | None) -> float:
        return self.value(p, "density") * self.section_area(p)

    def _tip(self) -> float:
        return self.tip_mass


@system
class Shaft(WaveMember):
    """A shaft in torsional vibration (uniform, stepped, with a disk at the end or anywhere).

    Parameters
    ----------
    length : float or str [m]
        Total length (the sum of the segments' lengths when ``segments`` are given).
    boundary : {"fixed-fixed", "fixed-free", "free-fixed", "free-free"}
    shear_modulus : float or str [Pa]
        Shear modulus G.
    density : float or str [kg/m^3]
        Density rho of the material.
    polar_moment : float or str [m^4]
        Polar second moment of area I_p (or give ``diameter`` and ``inner_diameter``).
    torsion_constant : float or str [m^4], optional
        J of G J for a non-circular section (default: ``polar_moment``).
    diameter, inner_diameter : float or str [m], optional
        Circular (hollow) section: I_p = pi (d^4 - d_i^4) / 32.
    tip_inertia : float or str [kg m^2], optional
        A disk at x = L (a free end).
    segments : list of tables, optional
        Stepped shaft: each ``{ length, diameter (or polar_moment), ... }``.
    point_masses : list of tables, optional
        ``{ position, inertia }``: disks on the shaft.
    springs : list of tables, optional
        ``{ position, rotational_stiffness }``: torsional springs to ground.
    """

    kind = "shaft"
    dimension_unit = "rad"
    length: quantity("length", "positive") | None = None
    boundary: WaveBoundary = "fixed-free"
    shear_modulus: quantity("modulus", "positive") | None = None
    density: quantity("density", "positive") | None = None
    polar_moment: quantity("second_moment", "positive") | None = None
    torsion_constant: quantity("second_moment", "positive") | None = None
    diameter: quantity("length", "positive") | None = None
    inner_diameter: quantity("length", "nonnegative") | None = None
    tip_inertia: quantity("inertia", "nonnegative") = 0.0
    segments: list[Segment] | None = None
    point_masses: list[PointMass] | None = None
    springs: list[GroundSpring] | None = None

    def __post_init__(self) -> None:
        problems = self.check_wave("tip_inertia")
        problems += self.require(("shear_modulus", "density"), ("polar_moment", "diameter"))
        problems += self.check_attachments(("inertia",), ("rotational_stiffness",))
        if problems:
            raise ModelError(problems)

    def _stiffness(self, p: Any | None) -> float:
        j = self.value(p, "torsion_constant") or self.polar(p)
        return self.value(p, "shear_modulus") * j

    def _mass(self, p: Any | None) -> float:
        return self.value(p, "density") * self.polar(p)

    def _tip(self) -> float:
        return self.tip_inertia

    def _lumped(self, p: PointMass) -> float:
        return p.inertia

    def _spring(self, s: GroundSpring) -> float:
        return s.rotational_stiffness
