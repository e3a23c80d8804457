r"""Springs of elastic elements: beams, axial bars, torsion shafts and helical coils.

Each stiffness is that of a massless element at its load point (Rao, *Mechanical
Vibrations*, 6th ed., section 1.7.3 and Table 1.1)::

    cantilever            simply supported          fixed-fixed
    |                           |  P                       |  P
    |=========== <- P     ======v======             |======v======|
    |                     ^           o             |             |
    k = 3 E I / L^3       k = 48 E I / L^3          k = 192 E I / L^3

    axial bar k = E A / L,  torsion shaft k_t = G J / L,  helical coil k = G d^4 / (8 n D^3)

Each formula reads its parameters (:class:`aerovib.elements.inputs.Parameters`) and is
called two ways: by the plain functions here, and by the element forms of a model file
(:mod:`aerovib.elements.grammar`).
"""

from __future__ import annotations

from collections.abc import Callable

from .inputs import Parameters, Reading, Result, Value, call, show
from .sections import SECTION_KEYS, circle_area, circle_polar_moment, read_second_moment, section

__all__ = [
    "AXIAL_BAR_KEYS",
    "BEAM_FACTORS",
    "BEAM_KEYS",
    "BEAM_READINGS",
    "HELICAL_KEYS",
    "TORSION_SHAFT_KEYS",
    "axial_bar",
    "cantilever",
    "fixed_fixed_center",
    "helical",
    "read_axial_bar",
    "read_helical",
    "read_torsion_shaft",
    "simply_supported_center",
    "torsion_shaft",
]

BEAM_FACTORS = {"cantilever": 3.0, "simply_supported_center": 48.0, "fixed_fixed_center": 192.0}
"""Stiffness at the load point of a massless beam, k = factor E I / L^3."""

BEAM_KEYS = ("youngs_modulus", "length", *SECTION_KEYS)
AXIAL_BAR_KEYS = ("youngs_modulus", "length", "area", "diameter", "inner_diameter")
TORSION_SHAFT_KEYS = ("shear_modulus", "length", "polar_moment", "diameter", "inner_diameter")
HELICAL_KEYS = ("shear_modulus", "wire_diameter", "coil_diameter", "active_turns")


def _beam_reading(factor: float) -> Reading:
    def read_beam(t: Parameters) -> Result:
        modulus = t.get("youngs_modulus", "modulus")
        length = t.get("length", "length")
        inertia = read_second_moment(t)
        if not t.ok or None in (modulus, length, inertia):
            return None, None
        return factor * modulus * inertia / length**3, "stiffness"

    return read_beam


BEAM_READINGS: dict[str, Reading] = {
    name: _beam_reading(factor) for name, factor in BEAM_FACTORS.items()
}
"""k = factor E I / L^3 of each beam of :data:`BEAM_FACTORS`, on its parameters."""


def read_axial_bar(t: Parameters) -> Result:
    """k = E A / L on its parameters (:data:`AXIAL_BAR_KEYS`)."""
    modulus = t.get("youngs_modulus", "modulus")
    length = t.get("length", "length")
    area = section(t, "area", "area", circle_area)
    if not t.ok or None in (modulus, length, area):
        return None, None
    return modulus * area / length, "stiffness"


def read_torsion_shaft(t: Parameters) -> Result:
    """k_t = G J / L on its parameters (:data:`TORSION_SHAFT_KEYS`)."""
    modulus = t.get("shear_modulus", "modulus")
    length = t.get("length", "length")
    polar = section(t, "polar_moment", "second_moment", circle_polar_moment)
    if not t.ok or None in (modulus, length, polar):
        return None, None
    return modulus * polar / length, "rotational_stiffness"


def read_helical(t: Parameters) -> Result:
    """k = G d^4 / (8 n D^3) on its parameters (:data:`HELICAL_KEYS`)."""
    modulus = t.get("shear_modulus", "modulus")
    wire = t.get("wire_diameter", "length")
    coil = t.get("coil_diameter", "length")
    turns = t.get("active_turns", "dimensionless")
    if wire is not None and coil is not None and coil <= wire:
        given = f"{show(t.table['coil_diameter'])} <= {show(t.table['wire_diameter'])}"
        t.fault("coil_diameter", f"must be larger than wire_diameter (got {given})")
        return None, None
    if not t.ok or None in (modulus, wire, coil, turns):
        return None, None
    return modulus * wire**4 / (8.0 * turns * coil**3), "stiffness"


def _beam_stiffness(
    name: str,
    youngs_modulus: Value,
    second_moment: Value | None,
    length: Value | None,
    diameter: Value | None,
    inner_diameter: Value | None,
    width: Value | None,
    height: Value | None,
) -> float:
    """The plain-function path of the beam ``name`` of :data:`BEAM_READINGS`."""
    return call(
        BEAM_READINGS[name],
        youngs_modulus=youngs_modulus,
        second_moment=second_moment,
        length=length,
        diameter=diameter,
        inner_diameter=inner_diameter,
        width=width,
        height=height,
    )


def _beam_doc(function: Callable[..., float]) -> Callable[..., float]:
    function.__doc__ = (function.__doc__ or "") + _BEAM_PARAMETERS
    return function


_BEAM_PARAMETERS = """
    Parameters
    ----------
    youngs_modulus : float or str [Pa]
        Young's modulus E.
    second_moment : float or str [m^4], optional
        Second moment of area I of the section about the bending axis.
    length : float or str [m]
        Length L (between supports).
    diameter : float or str [m], optional
        Instead of ``second_moment``: a circular section, I = pi (d^4 - d_i^4) / 64.
    inner_diameter : float or str [m], optional
        The bore of a hollow circular section (default 0, solid); smaller than ``diameter``.
    width, height : float or str [m], optional
        Instead of ``second_moment``: a rectangle, I = b h^3 / 12 (``height`` in the plane of
        bending).

    Returns
    -------
    float
        Stiffness [N/m].

    Raises
    ------
    ModelError
        Every value not positive, a wrong unit, a missing key, or the section given in none
        or more than one of the three ways.
"""


@_beam_doc
def cantilever(
    youngs_modulus: Value,
    second_moment: Value | None = None,
    length: Value | None = None,
    *,
    diameter: Value | None = None,
    inner_diameter: Value | None = None,
    width: Value | None = None,
    height: Value | None = None,
) -> float:
    """Stiffness of a cantilever under a tip load: k = 3 E I / L^3.

    Rao, *Mechanical Vibrations*, 6th ed., section 1.7.3, Table 1.1 (tip deflection of a
    cantilever, delta = P L^3 / (3 E I)).

    Examples
    --------
    >>> cantilever("200 GPa", "1e-8 m^4", "1 m")
    6000.0
    """
    return _beam_stiffness(
        "cantilever", youngs_modulus, second_moment, length, diameter, inner_diameter, width, height
    )


@_beam_doc
def simply_supported_center(
    youngs_modulus: Value,
    second_moment: Value | None = None,
    length: Value | None = None,
    *,
    diameter: Value | None = None,
    inner_diameter: Value | None = None,
    width: Value | None = None,
    height: Value | None = None,
) -> float:
    """Stiffness at mid-span of a simply supported beam under a central load: k = 48 E I / L^3.

    Rao, *Mechanical Vibrations*, 6th ed., section 1.7.3, Table 1.1 (central deflection
    delta = P L^3 / (48 E I)).

    Examples
    --------
    >>> simply_supported_center(200e9, 1e-8, 2.0)
    12000.0
    """
    return _beam_stiffness(
        "simply_supported_center",
        youngs_modulus,
        second_moment,
        length,
        diameter,
        inner_diameter,
        width,
        height,
    )


@_beam_doc
def fixed_fixed_center(
    youngs_modulus: Value,
    second_moment: Value | None = None,
    length: Value | None = None,
    *,
    diameter: Value | None = None,
    inner_diameter: Value | None = None,
    width: Value | None = None,
    height: Value | None = None,
) -> float:
    """Stiffness at mid-span of a fixed-fixed beam under a central load: k = 192 E I / L^3.

    Rao, *Mechanical Vibrations*, 6th ed., section 1.7.3, Table 1.1 (central deflection
    delta = P L^3 / (192 E I)).

    Examples
    --------
    >>> fixed_fixed_center(200e9, 1e-8, 2.0)
    48000.0
    """
    return _beam_stiffness(
        "fixed_fixed_center",
        youngs_modulus,
        second_moment,
        length,
        diameter,
        inner_diameter,
        width,
        height,
    )


def torsion_shaft(
    shear_modulus: Value,
    length: Value,
    polar_moment: Value | None = None,
    diameter: Value | None = None,
    inner_diameter: Value | None = None,
) -> float:
    """Torsional stiffness of a uniform circular shaft: k_t = G J / L.

    J = pi (d^4 - d_i^4) / 32 for a solid (d_i = 0) or hollow circular section. Rao,
    *Mechanical Vibrations*, 6th ed., section 2.3 and Table 1.1 (hollow shaft under torsion).

    Parameters
    ----------
    shear_modulus : float or str [Pa]
        Shear modulus G.
    length : float or str [m]
        Length L.
    polar_moment : float or str [m^4], optional
        Polar second moment of area J.
    diameter : float or str [m], optional
        Instead of ``polar_moment``: the outer diameter d.
    inner_diameter : float or str [m], optional
        The bore d_i of a hollow shaft (default 0), smaller than ``diameter``.

    Returns
    -------
    float
        Torsional stiffness [N m/rad].

    Raises
    ------
    ModelError
        A value not positive, a wrong unit, neither or both of ``polar_moment`` and
        ``diameter``, or ``inner_diameter`` not smaller than ``diameter``.

    Examples
    --------
    >>> round(torsion_shaft("80 GPa", "1 m", diameter="10 mm"), 6)
    78.539816
    """
    return call(
        read_torsion_shaft,
        shear_modulus=shear_modulus,
        length=length,
        polar_moment=polar_moment,
        diameter=diameter,
        inner_diameter=inner_diameter,
    )


def helical(
    shear_modulus: Value, wire_diameter: Value, coil_diameter: Value, active_turns: Value
) -> float:
    """Axial stiffness of a close-coiled helical spring: k = G d^4 / (8 n D^3).

    Rao, *Mechanical Vibrations*, 6th ed., section 1.7.3 and Table 1.1 (helical spring under
    axial load); shear from the direct force and coil curvature are neglected.

    Parameters
    ----------
    shear_modulus : float or str [Pa]
        Shear modulus G of the wire.
    wire_diameter : float or str [m]
        Wire diameter d.
    coil_diameter : float or str [m]
        Mean coil diameter D, larger than d.
    active_turns : float
        Number of active turns n.

    Returns
    -------
    float
        Stiffness [N/m].

    Examples
    --------
    >>> round(helical(80e9, 0.005, 0.05, 10), 9)
    5000.0
    """
    return call(
        read_helical,
        shear_modulus=shear_modulus,
        wire_diameter=wire_diameter,
        coil_diameter=coil_diameter,
        active_turns=active_turns,
    )


def axial_bar(
    youngs_modulus: Value,
    length: Value,
    area: Value | None = None,
    diameter: Value | None = None,
    inner_diameter: Value | None = None,
) -> float:
    """Axial stiffness of a uniform bar (rod): k = E A / L.

    Rao, *Mechanical Vibrations*, 6th ed., section 1.7.3 and Table 1.1 (rod under axial
    load).

    Parameters
    ----------
    youngs_modulus : float or str [Pa]
        Young's modulus E.
    length : float or str [m]
        Length L.
    area : float or str [m^2], optional
        Cross-section area A.
    diameter : float or str [m], optional
        Instead of ``area``: a circle, A = pi (d^2 - d_i^2) / 4.
    inner_diameter : float or str [m], optional
        The bore of a tube (default 0), smaller than ``diameter``.

    Returns
    -------
    float
        Stiffness [N/m].

    Examples
    --------
    >>> axial_bar("200 GPa", "2 m", area="1 cm^2")
    10000000.0
    """
    return call(
        read_axial_bar,
        youngs_modulus=youngs_modulus,
        length=length,
        area=area,
        diameter=diameter,
        inner_diameter=inner_diameter,
    )
