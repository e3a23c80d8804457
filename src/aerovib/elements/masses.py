"""Equivalent masses: the share of a distributed mass that moves with a load point, and a
rotating inertia referred to a translation.

Rayleigh's energy method: with the element's velocity taken along its static deflection
curve, its kinetic energy is that of a mass factor x m at the load point (Rao, *Mechanical
Vibrations*, 6th ed., section 2.5).
"""

from __future__ import annotations

from ..units import to_si
from .inputs import Parameters, Result, Value, call

__all__ = [
    "INERTIA_AT_RADIUS_KEYS",
    "MASS_FACTORS",
    "cantilever_equivalent_mass",
    "equivalent_mass",
    "fixed_fixed_equivalent_mass",
    "inertia_at_radius",
    "read_inertia_at_radius",
    "simply_supported_equivalent_mass",
    "spring_equivalent_mass",
]

MASS_FACTORS = {
    "spring": (1, 3),
    "cantilever": (33, 140),
    "simply_supported": (17, 35),
    "fixed_fixed": (13, 35),
}
"""The fraction (numerator, denominator) of a distributed mass that moves with the load point."""

INERTIA_AT_RADIUS_KEYS = ("inertia", "radius")


def equivalent_mass(factor: tuple[int, int], mass: float) -> float:
    """``mass`` [kg] times the fraction ``factor`` of :data:`MASS_FACTORS`."""
    numerator, denominator = factor
    return mass * numerator / denominator


def read_inertia_at_radius(t: Parameters) -> Result:
    """m_eq = J / r^2 on its parameters (:data:`INERTIA_AT_RADIUS_KEYS`)."""
    inertia = t.get("inertia", "inertia")
    radius = t.get("radius", "length")
    if not t.ok or inertia is None or radius is None:
        return None, None
    return inertia / radius**2, "mass"


def _equivalent_mass(factor: tuple[int, int], mass: Value, key: str) -> float:
    return equivalent_mass(factor, to_si(mass, "mass", key=key, rule="positive"))


def spring_equivalent_mass(spring_mass: Value) -> float:
    """The share of a uniform spring's mass that moves with its end: m_eq = m_s / 3.

    Rayleigh's energy method with the spring's velocity varying linearly along it,
    v(y) = v_end y / l, so T = (1/2) (m_s / l) int_0^l v(y)^2 dy = (1/2) (m_s / 3) v_end^2
    (Rao, *Mechanical Vibrations*, 6th ed., section 2.5, the example on the effect of the
    mass of a spring).

    Parameters
    ----------
    spring_mass : float or str [kg]
        The spring's own mass m_s.

    Returns
    -------
    float
        The mass to add to the end mass [kg].

    Examples
    --------
    >>> spring_equivalent_mass("1.5 kg")
    0.5
    """
    return _equivalent_mass(MASS_FACTORS["spring"], spring_mass, "spring_mass")


def cantilever_equivalent_mass(beam_mass: Value) -> float:
    """The share of a uniform cantilever's mass that moves with its tip: m_eq = 33/140 m.

    Rayleigh's energy method with the static deflection curve under a tip load,
    y(x) = y_tip (3 x^2 L - x^3) / (2 L^3): T = (1/2) (m / L) int_0^L y'(x)^2 dx with
    int_0^1 ((3 s^2 - s^3) / 2)^2 ds = 33/140 (Rao, *Mechanical Vibrations*, 6th ed.,
    section 2.5, the example on the effect of the mass of a beam; Thomson & Dahleh, *Theory
    of Vibration with Applications*, 5th ed., chapter 2, Rayleigh method: effective mass).

    Parameters
    ----------
    beam_mass : float or str [kg]
        The beam's mass m.

    Returns
    -------
    float
        The mass to add to a tip mass [kg].

    Examples
    --------
    >>> cantilever_equivalent_mass("140 kg")
    33.0
    """
    return _equivalent_mass(MASS_FACTORS["cantilever"], beam_mass, "beam_mass")


def simply_supported_equivalent_mass(beam_mass: Value) -> float:
    """The share of a simply supported beam's mass that moves with mid-span: 17/35 m.

    Rayleigh's energy method with the static deflection curve under a central load,
    y(x) = y_mid (3 x L^2 - 4 x^3) / L^3 for 0 <= x <= L/2 (and its mirror image):
    2 int_0^(1/2) (3 s - 4 s^3)^2 ds = 17/35 (Rao, *Mechanical Vibrations*, 6th ed.,
    problems of chapter 2 on Rayleigh's energy method).

    Parameters
    ----------
    beam_mass : float or str [kg]
        The beam's mass m.

    Returns
    -------
    float
        The mass to add to a central mass [kg].

    Examples
    --------
    >>> simply_supported_equivalent_mass("35 kg")
    17.0
    """
    return _equivalent_mass(MASS_FACTORS["simply_supported"], beam_mass, "beam_mass")


def fixed_fixed_equivalent_mass(beam_mass: Value) -> float:
    """The share of a fixed-fixed beam's mass that moves with mid-span: 13/35 m.

    Rayleigh's energy method with the static deflection curve under a central load,
    y(x) = y_mid 4 x^2 (3 L - 4 x) / L^3 for 0 <= x <= L/2 (and its mirror image):
    2 int_0^(1/2) (12 s^2 - 16 s^3)^2 ds = 13/35 (Rao, *Mechanical Vibrations*, 6th ed.,
    problems of chapter 2 on Rayleigh's energy method).

    Parameters
    ----------
    beam_mass : float or str [kg]
        The beam's mass m.

    Returns
    -------
    float
        The mass to add to a central mass [kg].

    Examples
    --------
    >>> fixed_fixed_equivalent_mass("35 kg")
    13.0
    """
    return _equivalent_mass(MASS_FACTORS["fixed_fixed"], beam_mass, "beam_mass")


def inertia_at_radius(inertia: Value, radius: Value) -> float:
    """A rotating inertia referred to a translation at a radius: m_eq = J / r^2.

    A pulley or gear of inertia J turning with x = r theta has kinetic energy
    (1/2) J theta'^2 = (1/2) (J / r^2) x'^2 (Rao, *Mechanical Vibrations*, 6th ed., section
    1.8.1, translational and rotational masses coupled together).

    Parameters
    ----------
    inertia : float or str [kg m^2]
        Mass moment of inertia J about the axis of rotation.
    radius : float or str [m]
        Radius r at which the translation x is taken.

    Returns
    -------
    float
        Equivalent mass [kg].

    Examples
    --------
    >>> inertia_at_radius("0.5 kg*m^2", "0.5 m")
    2.0
    """
    return call(read_inertia_at_radius, inertia=inertia, radius=radius)
