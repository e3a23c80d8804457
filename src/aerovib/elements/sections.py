"""Section properties of beams, shafts and bars: given directly, by diameter(s), or as a
rectangle.

Circle (solid, d_i = 0, or hollow): I = pi (d^4 - d_i^4) / 64, J = pi (d^4 - d_i^4) / 32,
A = pi (d^2 - d_i^2) / 4; rectangle: I = b h^3 / 12, ``h`` in the plane of bending (Gere &
Goodno, *Mechanics of Materials*, Appendix E).
"""

from __future__ import annotations

import math
from collections.abc import Callable

from .inputs import Parameters, Result, Value, call, show

__all__ = [
    "SECTION_KEYS",
    "beam_second_moment",
    "circle_area",
    "circle_polar_moment",
    "circle_second_moment",
    "read_second_moment",
    "read_section",
    "rectangle_second_moment",
    "section",
]

SECTION_KEYS = ("second_moment", "diameter", "inner_diameter", "width", "height")
"""The keys that give a beam's section, one way of three."""


def circle_second_moment(d: float, di: float) -> float:
    """I = pi (d^4 - d_i^4) / 64 [m^4] of a circle of diameter ``d`` and bore ``di`` [m]."""
    return math.pi * (d**4 - di**4) / 64.0


def circle_polar_moment(d: float, di: float) -> float:
    """J = pi (d^4 - d_i^4) / 32 [m^4] of a circle of diameter ``d`` and bore ``di`` [m]."""
    return math.pi * (d**4 - di**4) / 32.0


def circle_area(d: float, di: float) -> float:
    """A = pi (d^2 - d_i^2) / 4 [m^2] of a circle of diameter ``d`` and bore ``di`` [m]."""
    return math.pi * (d**2 - di**2) / 4.0


def rectangle_second_moment(width: float, height: float) -> float:
    """I = b h^3 / 12 [m^4], ``height`` h in the plane of bending [m]."""
    return width * height**3 / 12.0


def _inner_diameter(t: Parameters, outer: float | None) -> float | None:
    """The bore of a hollow circular section: 0 if absent, and smaller than ``diameter``."""
    inner = t.get("inner_diameter", "length", rule="nonnegative", required=False)
    if inner is None:
        return None if t.given("inner_diameter") else 0.0
    if outer is not None and inner >= outer:
        given = f"{show(t.table['inner_diameter'])} >= {show(t.table['diameter'])}"
        t.fault("inner_diameter", f"must be smaller than diameter (got {given})")
        return None
    return inner


def section(
    t: Parameters,
    direct: str,
    dimension: str,
    circle: Callable[[float, float], float],
    rectangle: bool = False,
) -> float | None:
    """A section property given directly (``direct``), by diameter(s) or by width x height.

    Exactly one way must be used; ``circle(d, d_i)`` computes the property of a solid
    (``d_i = 0``) or hollow circular section.
    """
    ways: dict[str, tuple[str, ...]] = {
        direct: (direct,),
        "diameter": ("diameter", "inner_diameter"),
    }
    if rectangle:
        ways["width and height"] = ("width", "height")
    used = [way for way, names in ways.items() if any(t.given(n) for n in names)]
    if not used:
        others = "diameter, or width and height" if rectangle else "diameter"
        t.fault(direct, f"is required (or give {others})")
        return None
    if len(used) > 1:
        first = next(n for n in ways[used[0]] if t.given(n))
        later = next(n for n in ways[used[1]] if t.given(n))
        t.fault(later, f"conflicts with {first}; give only one of {', '.join(ways)}")
        return None
    if used[0] == direct:
        return t.get(direct, dimension)
    if used[0] == "diameter":
        outer = t.get("diameter", "length")
        inner = _inner_diameter(t, outer)
        return None if outer is None or inner is None else circle(outer, inner)
    width, height = t.get("width", "length"), t.get("height", "length")
    return None if width is None or height is None else rectangle_second_moment(width, height)


def read_second_moment(t: Parameters) -> float | None:
    """A beam's I from its parameters (:data:`SECTION_KEYS`, one way of three)."""
    return section(t, "second_moment", "second_moment", circle_second_moment, rectangle=True)


def read_section(t: Parameters) -> Result:
    """The section alone, as :func:`beam_second_moment` reads it."""
    inertia = read_second_moment(t)
    return (inertia, "second_moment") if t.ok else (None, None)


def beam_second_moment(
    second_moment: Value | None = None,
    *,
    diameter: Value | None = None,
    inner_diameter: Value | None = None,
    width: Value | None = None,
    height: Value | None = None,
) -> float:
    """Second moment of area of a beam section, given exactly one way.

    ``second_moment`` as it is; or a circle, I = pi (d^4 - d_i^4) / 64; or a rectangle,
    I = b h^3 / 12 (Gere & Goodno, *Mechanics of Materials*, Appendix E).

    Parameters
    ----------
    second_moment : float or str [m^4], optional
    diameter, inner_diameter : float or str [m], optional
        Outer diameter and the bore (default 0) of a circular section.
    width, height : float or str [m], optional
        A rectangle, ``height`` in the plane of bending.

    Returns
    -------
    float
        I [m^4].

    Examples
    --------
    >>> beam_second_moment(width="30 mm", height="20 mm")  # 0.03 * 0.02**3 / 12
    2.0000000000000004e-08
    """

    return call(
        read_section,
        second_moment=second_moment,
        diameter=diameter,
        inner_diameter=inner_diameter,
        width=width,
        height=height,
    )
