r"""Springs, dampers and equivalent masses: the elements a lumped model is built from.

Two ways in, one set of formulas:

* plain functions (:func:`series`, :func:`cantilever`, :func:`helical`, ...) that take SI
  floats or ``"value unit"`` strings and return an SI float;
* :func:`evaluate`, which reads the *element forms* of a model file (docs/user-guide.md),
  e.g. ``{"series": ["8 kN/m", {"cantilever": {...}}]}``, and :func:`element_quantity`, the
  pydantic field type that system dataclasses use for ``stiffness``, ``damping`` and ``mass``.

The beam stiffnesses are those of a massless beam at the load point (the tip, or mid-span
under a central load)::

    cantilever            simply supported          fixed-fixed
    |                           |  P                       |  P
    |=========== <- P     ======v======             |======v======|
    |                     ^           o             |             |
    k = 3 E I / L^3       k = 48 E I / L^3          k = 192 E I / L^3

Every input is checked at once: a form with three mistakes raises one
:class:`aerovib.errors.ModelError` with three problems, each keyed by its place inside the
form (``series[1].cantilever.length``).

>>> series("8 kN/m", "8 kN/m")
4000.0
>>> round(helical("80 GPa", "5 mm", "50 mm", 10), 9)
5000.0
>>> evaluate({"parallel": ["1 kN/m", {"series": [2000, 2000]}]}, "stiffness")
(2000.0, 'stiffness')
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Annotated, Any

import pydantic
from pydantic import BeforeValidator, WithJsonSchema

from .errors import ModelError, Problem
from .schema import fail, suggest
from .units import DIMENSIONS, to_si

__all__ = [
    "FORMS",
    "ElementSpec",
    "axial_bar",
    "beam_second_moment",
    "cantilever",
    "cantilever_equivalent_mass",
    "element_quantity",
    "evaluate",
    "fixed_fixed_center",
    "fixed_fixed_equivalent_mass",
    "helical",
    "inertia_at_radius",
    "parallel",
    "series",
    "simply_supported_center",
    "simply_supported_equivalent_mass",
    "spring_equivalent_mass",
    "torsion_shaft",
]

Value = float | str
"""A number (SI) or a ``"value unit"`` string (a ``pint.Quantity`` is accepted too)."""

# The dimensions each quantity may take: (translational, rotational).
_DIMENSIONS: dict[str, tuple[str, str]] = {
    "stiffness": ("stiffness", "rotational_stiffness"),
    "damping": ("damping", "rotational_damping"),
    "mass": ("mass", "inertia"),
}

# What a value of a dimension is, and what a coordinate needs, in messages.
_IS = {
    "stiffness": "a translational stiffness (N/m)",
    "rotational_stiffness": "a rotational stiffness (N m/rad)",
    "damping": "a translational damping coefficient (N s/m)",
    "rotational_damping": "a rotational damping coefficient (N m s/rad)",
    "mass": "a mass (kg)",
    "inertia": "a mass moment of inertia (kg m^2)",
}
_NEEDS = {
    "stiffness": "a translational one (N/m)",
    "rotational_stiffness": "a rotational one (N m/rad)",
    "damping": "a translational one (N s/m)",
    "rotational_damping": "a rotational one (N m s/rad)",
    "mass": "a mass (kg)",
    "inertia": "a mass moment of inertia (kg m^2)",
}

# Rayleigh's energy method: the fraction of a distributed mass that moves with the load point.
_MASS_FACTORS = {
    "spring": (1, 3),
    "cantilever": (33, 140),
    "simply_supported": (17, 35),
    "fixed_fixed": (13, 35),
}

# Stiffness at the load point of a massless beam, k = factor E I / L^3.
_BEAM_FACTORS = {"cantilever": 3.0, "simply_supported_center": 48.0, "fixed_fixed_center": 192.0}


# -- collecting problems ---------------------------------------------------------------------


class _Problems:
    """The problems found so far while reading one input tree."""

    def __init__(self) -> None:
        self.items: list[Problem] = []

    def add(self, key: str, message: str) -> None:
        self.items.append(Problem(key, message))

    def quantity(self, value: Any, dimension: str, key: str, rule: str | None) -> float | None:
        """``to_si`` that records its problem and returns None instead of raising."""
        try:
            return to_si(value, dimension, key=key, rule=rule)
        except ModelError as error:
            self.items.extend(error.problems)
            return None

    def raise_if_any(self) -> None:
        if self.items:
            raise ModelError(self.items)


def _join(path: str, name: str) -> str:
    if not path:
        return name
    return f"{path}{name}" if name.startswith("[") else f"{path}.{name}"


def _show(value: Any) -> str:
    return value if isinstance(value, str) else repr(value)


def _either(words: Sequence[str]) -> str:
    """``a, b or c``."""
    words = list(words)
    return words[0] if len(words) == 1 else f"{', '.join(words[:-1])} or {words[-1]}"


def _dimension_text(dimension: str) -> str:
    d = DIMENSIONS[dimension]
    return f"a {d.label} in {d.si_unit.replace('*', ' ')}"


def _value_in(
    value: Any, dimensions: Sequence[str], key: str, rule: str | None, out: _Problems
) -> tuple[float | None, str | None]:
    """Read a value that may have any of ``dimensions``; a unitless number has dimension None.

    The dimension is the one whose unit check passes (the candidates are mutually exclusive,
    so a value with a unit passes exactly one, and a plain number passes all). When none
    passes, a wrong unit is reported with every accepted dimension; any other fault (unknown
    unit, not a number, not finite) is reported as :func:`aerovib.units.to_si` words it.
    """
    fits, errors = [], []
    for dimension in dimensions:
        try:
            to_si(value, dimension)
            fits.append(dimension)
        except ModelError as error:
            errors.append((dimension, error.problems[0].message))
    if not fits:
        other = [m for d, m in errors if not m.startswith(f"must be {_dimension_text(d)} ")]
        if other:
            out.add(key, other[0])
        else:
            alternatives = _either([_dimension_text(d) for d in dimensions])
            out.add(key, f"must be {alternatives} (got {_show(value)})")
        return None, None
    dimension = fits[0] if len(fits) == 1 else None
    return out.quantity(value, dimension or dimensions[0], key, rule), dimension


# -- parameter tables ------------------------------------------------------------------------


class _Table:
    """The parameters of one form (a model-file table or a function's keyword arguments)."""

    def __init__(self, body: Any, key: str, keys: Sequence[str], out: _Problems):
        self.key, self.out, self.ok = key, out, True
        if not isinstance(body, Mapping):
            out.add(key, f"must be a table of {', '.join(keys)} (got {_show(body)})")
            self.table: Mapping[str, Any] = {}
            self.ok = False
            return
        self.table = body
        for name in body:
            if name not in keys:
                out.add(_join(key, str(name)), "unknown key" + suggest(str(name), keys))
                self.ok = False

    def given(self, name: str) -> bool:
        return name in self.table

    def get(
        self, name: str, dimension: str, rule: str | None = "positive", required: bool = True
    ) -> float | None:
        key = _join(self.key, name)
        if name not in self.table:
            if required:
                self.out.add(key, "is required")
                self.ok = False
            return None
        number = self.out.quantity(self.table[name], dimension, key, rule)
        if number is None:
            self.ok = False
        return number


def _inner_diameter(t: _Table, outer: float | None) -> float | None:
    """The bore of a hollow circular section: 0 if absent, and smaller than ``diameter``."""
    inner = t.get("inner_diameter", "length", rule="nonnegative", required=False)
    if inner is None:
        return None if t.given("inner_diameter") else 0.0
    if outer is not None and inner >= outer:
        given = f"{_show(t.table['inner_diameter'])} >= {_show(t.table['diameter'])}"
        t.out.add(_join(t.key, "inner_diameter"), f"must be smaller than diameter (got {given})")
        t.ok = False
        return None
    return inner


def _section(
    t: _Table,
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
        t.out.add(_join(t.key, direct), f"is required (or give {others})")
        t.ok = False
        return None
    if len(used) > 1:
        first = next(n for n in ways[used[0]] if t.given(n))
        later = next(n for n in ways[used[1]] if t.given(n))
        t.out.add(
            _join(t.key, later),
            f"conflicts with {first}; give only one of {', '.join(ways)}",
        )
        t.ok = False
        return None
    if used[0] == direct:
        return t.get(direct, dimension)
    if used[0] == "diameter":
        outer = t.get("diameter", "length")
        inner = _inner_diameter(t, outer)
        return None if outer is None or inner is None else circle(outer, inner)
    width, height = t.get("width", "length"), t.get("height", "length")
    return None if width is None or height is None else width * height**3 / 12.0


def _second_moment(t: _Table) -> float | None:
    return _section(t, "second_moment", "second_moment", _circle_second_moment, rectangle=True)


def _circle_second_moment(d: float, di: float) -> float:
    return math.pi * (d**4 - di**4) / 64.0


def _circle_polar_moment(d: float, di: float) -> float:
    return math.pi * (d**4 - di**4) / 32.0


def _circle_area(d: float, di: float) -> float:
    return math.pi * (d**2 - di**2) / 4.0


# -- the forms -------------------------------------------------------------------------------

_Result = tuple[float | None, str | None]
_SECTION_KEYS = ("second_moment", "diameter", "inner_diameter", "width", "height")


@dataclass(frozen=True)
class _Form:
    """One element form: what it is called in messages and how it evaluates."""

    description: str
    evaluate: Callable[[Any, str, _Problems], _Result]


def _beam_form(factor: float) -> Callable[[Any, str, _Problems], _Result]:
    keys = ("youngs_modulus", "length", *_SECTION_KEYS)

    def evaluate_beam(body: Any, key: str, out: _Problems) -> _Result:
        t = _Table(body, key, keys, out)
        if not t.ok and not t.table:
            return None, None
        modulus = t.get("youngs_modulus", "modulus")
        length = t.get("length", "length")
        inertia = _second_moment(t)
        if not t.ok or None in (modulus, length, inertia):
            return None, None
        return factor * modulus * inertia / length**3, "stiffness"

    return evaluate_beam


def _axial_bar_form(body: Any, key: str, out: _Problems) -> _Result:
    t = _Table(body, key, ("youngs_modulus", "length", "area", "diameter", "inner_diameter"), out)
    if not t.ok and not t.table:
        return None, None
    modulus = t.get("youngs_modulus", "modulus")
    length = t.get("length", "length")
    area = _section(t, "area", "area", _circle_area)
    if not t.ok or None in (modulus, length, area):
        return None, None
    return modulus * area / length, "stiffness"


def _torsion_shaft_form(body: Any, key: str, out: _Problems) -> _Result:
    keys = ("shear_modulus", "length", "polar_moment", "diameter", "inner_diameter")
    t = _Table(body, key, keys, out)
    if not t.ok and not t.table:
        return None, None
    modulus = t.get("shear_modulus", "modulus")
    length = t.get("length", "length")
    polar = _section(t, "polar_moment", "second_moment", _circle_polar_moment)
    if not t.ok or None in (modulus, length, polar):
        return None, None
    return modulus * polar / length, "rotational_stiffness"


def _helical_form(body: Any, key: str, out: _Problems) -> _Result:
    keys = ("shear_modulus", "wire_diameter", "coil_diameter", "active_turns")
    t = _Table(body, key, keys, out)
    if not t.ok and not t.table:
        return None, None
    modulus = t.get("shear_modulus", "modulus")
    wire = t.get("wire_diameter", "length")
    coil = t.get("coil_diameter", "length")
    turns = t.get("active_turns", "dimensionless")
    if wire is not None and coil is not None and coil <= wire:
        given = f"{_show(t.table['coil_diameter'])} <= {_show(t.table['wire_diameter'])}"
        out.add(_join(key, "coil_diameter"), f"must be larger than wire_diameter (got {given})")
        return None, None
    if not t.ok or None in (modulus, wire, coil, turns):
        return None, None
    return modulus * wire**4 / (8.0 * turns * coil**3), "stiffness"


def _equivalent_mass_form(factor: tuple[int, int]) -> Callable[[Any, str, _Problems], _Result]:
    numerator, denominator = factor

    def evaluate_mass(body: Any, key: str, out: _Problems) -> _Result:
        mass = out.quantity(body, "mass", key, "positive")
        return (None, None) if mass is None else (mass * numerator / denominator, "mass")

    return evaluate_mass


def _inertia_at_radius_form(body: Any, key: str, out: _Problems) -> _Result:
    t = _Table(body, key, ("inertia", "radius"), out)
    if not t.ok and not t.table:
        return None, None
    inertia = t.get("inertia", "inertia")
    radius = t.get("radius", "length")
    if not t.ok or inertia is None or radius is None:
        return None, None
    return inertia / radius**2, "mass"


def _combine(kind: str, values: Sequence[float]) -> float:
    if kind == "series":
        return 1.0 / math.fsum(1.0 / v for v in values)
    return math.fsum(values)


def _check_mixed(dimensions: Sequence[str | None], key: str, out: _Problems) -> str | bool | None:
    """The common dimension of combined items (None: all unitless); False if they mix."""
    found = {d for d in dimensions if d is not None}
    if len(found) > 1:
        parts = ", ".join(f"[{i}] is {_IS[d]}" for i, d in enumerate(dimensions) if d)
        out.add(key, f"mixes translational and rotational items ({parts}); use one kind")
        return False
    return found.pop() if found else None


def _combination_form(kind: str, quantity: str) -> Callable[[Any, str, _Problems], _Result]:
    def evaluate_combination(body: Any, key: str, out: _Problems) -> _Result:
        if not isinstance(body, list | tuple):
            out.add(key, f"must be a list of {quantity} values or forms (got {_show(body)})")
            return None, None
        if not body:
            out.add(key, "needs at least one item (got an empty list)")
            return None, None
        results = [_evaluate(item, quantity, f"{key}[{i}]", out) for i, item in enumerate(body)]
        dimension = _check_mixed([d for _, d in results], key, out)
        values = [v for v, _ in results]
        if dimension is False or any(v is None for v in values):
            return None, None
        return _combine(kind, values), dimension  # type: ignore[arg-type]

    return evaluate_combination


_FORM_TABLE: dict[str, dict[str, _Form]] = {
    "stiffness": {
        "series": _Form("a series combination", _combination_form("series", "stiffness")),
        "parallel": _Form("a parallel combination", _combination_form("parallel", "stiffness")),
        "cantilever": _Form("a cantilever", _beam_form(_BEAM_FACTORS["cantilever"])),
        "simply_supported_center": _Form(
            "a simply supported beam", _beam_form(_BEAM_FACTORS["simply_supported_center"])
        ),
        "fixed_fixed_center": _Form(
            "a fixed-fixed beam", _beam_form(_BEAM_FACTORS["fixed_fixed_center"])
        ),
        "axial_bar": _Form("an axial bar", _axial_bar_form),
        "helical": _Form("a helical spring", _helical_form),
        "torsion_shaft": _Form("a torsion shaft", _torsion_shaft_form),
    },
    "damping": {
        "series": _Form("a series combination", _combination_form("series", "damping")),
        "parallel": _Form("a parallel combination", _combination_form("parallel", "damping")),
    },
    "mass": {
        "sum": _Form("a sum", _combination_form("sum", "mass")),
        "spring": _Form(
            "a spring's equivalent mass", _equivalent_mass_form(_MASS_FACTORS["spring"])
        ),
        "cantilever": _Form(
            "a cantilever's equivalent mass", _equivalent_mass_form(_MASS_FACTORS["cantilever"])
        ),
        "simply_supported": _Form(
            "a simply supported beam's equivalent mass",
            _equivalent_mass_form(_MASS_FACTORS["simply_supported"]),
        ),
        "fixed_fixed": _Form(
            "a fixed-fixed beam's equivalent mass",
            _equivalent_mass_form(_MASS_FACTORS["fixed_fixed"]),
        ),
        "inertia_at_radius": _Form("an inertia referred to a radius", _inertia_at_radius_form),
    },
}

FORMS: dict[str, tuple[str, ...]] = {q: tuple(forms) for q, forms in _FORM_TABLE.items()}
"""The element-form names each quantity accepts (``FORMS["damping"] == ("series", "parallel")``)."""


def _evaluate(
    form: Any, quantity: str, key: str, out: _Problems, rule: str | None = "positive"
) -> _Result:
    forms = _FORM_TABLE[quantity]
    if isinstance(form, Mapping):
        names = list(form)
        if len(names) != 1:
            got = "an empty table" if not names else "keys " + ", ".join(map(repr, names))
            out.add(
                key,
                f"a {quantity} form is a table with exactly one key, one of "
                f"{', '.join(forms)} (got {got})",
            )
            return None, None
        name = names[0]
        where = _join(key, str(name))
        if name not in forms:
            elsewhere = [q for q, table in _FORM_TABLE.items() if q != quantity and name in table]
            if elsewhere:
                out.add(
                    where,
                    f"{name!r} is a {elsewhere[0]} form, not a {quantity} one; "
                    f"a {quantity} form is one of {', '.join(forms)}",
                )
            else:
                hint = (
                    suggest(str(name), forms) or f"; a {quantity} form is one of {', '.join(forms)}"
                )
                out.add(where, "unknown key" + hint)
            return None, None
        return forms[name].evaluate(form[name], where, out)
    if isinstance(form, list | tuple):
        combine = "sum" if quantity == "mass" else "series or parallel"
        out.add(
            key,
            f"must be a value or a one-key table (got a list {form!r}); "
            f"put a list inside a form: {combine}",
        )
        return None, None
    return _value_in(form, _DIMENSIONS[quantity], key, rule, out)


def evaluate(form: Any, quantity: str, *, allow_negative: bool = False) -> tuple[float, str | None]:
    """Evaluate a model-file element form (docs/user-guide.md, element forms) to an SI float.

    Parameters
    ----------
    form : float or str or dict
        A number (SI), a ``"value unit"`` string, or a one-key table naming a form:

        * ``quantity="stiffness"``: ``series`` and ``parallel`` (lists of forms, nestable),
          ``cantilever``, ``simply_supported_center``, ``fixed_fixed_center`` (keys
          ``youngs_modulus``, ``length`` and the section: ``second_moment``, or ``diameter``
          with an optional ``inner_diameter``, or ``width`` and ``height``), ``axial_bar``
          (``youngs_modulus``, ``length``, ``area`` or ``diameter``), ``helical``
          (``shear_modulus``, ``wire_diameter``, ``coil_diameter``, ``active_turns``) and,
          rotational, ``torsion_shaft`` (``shear_modulus``, ``length``, ``polar_moment`` or
          ``diameter``);
        * ``quantity="damping"``: ``series``, ``parallel``;
        * ``quantity="mass"``: ``sum`` (a list), ``spring``, ``cantilever``,
          ``simply_supported``, ``fixed_fixed`` (each the mass of that element, turned into
          its equivalent mass), ``inertia_at_radius`` (``inertia``, ``radius``).
    quantity : {"stiffness", "damping", "mass"}
        What the form describes.
    allow_negative : bool, optional
        Accept a plain value (not a form) that is zero or negative, e.g. the negative
        stiffness of an unstable system. Values inside forms must always be positive.

    Returns
    -------
    value : float
        The value in SI units.
    dimension : str or None
        ``"stiffness"`` or ``"rotational_stiffness"``, ``"damping"`` or
        ``"rotational_damping"``, ``"mass"`` or ``"inertia"``; None for a plain number (or
        forms made only of plain numbers), which fits either.

    Raises
    ------
    ModelError
        Every problem in the tree, each keyed by its place inside the form (empty for the
        top level), e.g. ``series[1].cantilever.length: must be positive (got -1 m)``.

    Examples
    --------
    >>> evaluate("4 kN/m", "stiffness")
    (4000.0, 'stiffness')
    >>> evaluate({"series": [3000, 6000]}, "stiffness")
    (2000.0, None)
    >>> k, dim = evaluate(
    ...     {"torsion_shaft": {"shear_modulus": "80 GPa", "diameter": "10 mm", "length": "1 m"}},
    ...     "stiffness",
    ... )
    >>> round(k, 6), dim
    (78.539816, 'rotational_stiffness')
    >>> evaluate({"sum": ["10 kg", {"spring": "3 kg"}]}, "mass")
    (11.0, 'mass')
    """
    if quantity not in _FORM_TABLE:
        raise ValueError(f"quantity must be one of {', '.join(_FORM_TABLE)} (got {quantity!r})")
    out = _Problems()
    value, dimension = _evaluate(
        form, quantity, "", out, rule=None if allow_negative else "positive"
    )
    out.raise_if_any()
    assert value is not None
    return value, dimension


# -- plain functions -------------------------------------------------------------------------


def _call(form: Callable[[Any, str, _Problems], _Result], **params: Any) -> float:
    out = _Problems()
    value, _ = form({k: v for k, v in params.items() if v is not None}, "", out)
    out.raise_if_any()
    assert value is not None
    return value


def _combine_values(kind: str, values: Sequence[Any]) -> float:
    out = _Problems()
    if not values:
        out.add("values", "needs at least one value")
    dimensions = (*_DIMENSIONS["stiffness"], *_DIMENSIONS["damping"])
    results = [
        _value_in(v, dimensions, f"values[{i}]", "positive", out) for i, v in enumerate(values)
    ]
    found = {d for _, d in results if d is not None}
    if len(found) > 1:
        parts = ", ".join(f"[{i}] is {_IS[d]}" for i, (_, d) in enumerate(results) if d)
        out.add("values", f"mixes dimensions ({parts}); use one kind")
    out.raise_if_any()
    return _combine(kind, [v for v, _ in results])  # type: ignore[misc]


def series(*values: Value) -> float:
    r"""Springs (or dampers) in series: the same force through each, deflections add.

    .. math:: k_{eq} = \left(\sum_i 1 / k_i\right)^{-1}

    Rao, *Mechanical Vibrations*, 6th ed., section 1.7.4 (springs) and 1.9 (dampers)::

        --/\/\/\--/\/\/\--  ->  --/\/\/\--
           k1       k2           k1 k2 / (k1 + k2)

    Parameters
    ----------
    *values : float or str [N/m, N m/rad, N s/m or N m s/rad]
        One or more positive stiffnesses (or damping coefficients) of one dimension.

    Returns
    -------
    float
        The equivalent value, SI.

    Raises
    ------
    ModelError
        No value, a value not positive, a wrong unit, or values of different dimensions.

    Examples
    --------
    >>> series(3000, 6000)
    2000.0
    >>> series("100 N*s/m", "100 N*s/m")
    50.0
    """
    return _combine_values("series", values)


def parallel(*values: Value) -> float:
    r"""Springs (or dampers) in parallel: the same deflection of each, forces add.

    .. math:: k_{eq} = \sum_i k_i

    Rao, *Mechanical Vibrations*, 6th ed., section 1.7.4 (springs) and 1.9 (dampers).

    Parameters
    ----------
    *values : float or str [N/m, N m/rad, N s/m or N m s/rad]
        One or more positive stiffnesses (or damping coefficients) of one dimension.

    Returns
    -------
    float
        The equivalent value, SI.

    Raises
    ------
    ModelError
        No value, a value not positive, a wrong unit, or values of different dimensions.

    Examples
    --------
    >>> parallel("4 kN/m", 1000)
    5000.0
    """
    return _combine_values("parallel", values)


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
    return _call(
        _FORM_TABLE["stiffness"]["cantilever"].evaluate,
        youngs_modulus=youngs_modulus,
        second_moment=second_moment,
        length=length,
        diameter=diameter,
        inner_diameter=inner_diameter,
        width=width,
        height=height,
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
    return _call(
        _FORM_TABLE["stiffness"]["simply_supported_center"].evaluate,
        youngs_modulus=youngs_modulus,
        second_moment=second_moment,
        length=length,
        diameter=diameter,
        inner_diameter=inner_diameter,
        width=width,
        height=height,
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
    return _call(
        _FORM_TABLE["stiffness"]["fixed_fixed_center"].evaluate,
        youngs_modulus=youngs_modulus,
        second_moment=second_moment,
        length=length,
        diameter=diameter,
        inner_diameter=inner_diameter,
        width=width,
        height=height,
    )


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

    def evaluate_section(body: Any, key: str, out: _Problems) -> _Result:
        t = _Table(body, key, _SECTION_KEYS, out)
        inertia = _second_moment(t)
        return (inertia, "second_moment") if t.ok else (None, None)

    return _call(
        evaluate_section,
        second_moment=second_moment,
        diameter=diameter,
        inner_diameter=inner_diameter,
        width=width,
        height=height,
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
    return _call(
        _torsion_shaft_form,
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
    return _call(
        _helical_form,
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
    return _call(
        _axial_bar_form,
        youngs_modulus=youngs_modulus,
        length=length,
        area=area,
        diameter=diameter,
        inner_diameter=inner_diameter,
    )


def _equivalent_mass(factor: tuple[int, int], mass: Value, key: str) -> float:
    numerator, denominator = factor
    return to_si(mass, "mass", key=key, rule="positive") * numerator / denominator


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
    return _equivalent_mass(_MASS_FACTORS["spring"], spring_mass, "spring_mass")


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
    return _equivalent_mass(_MASS_FACTORS["cantilever"], beam_mass, "beam_mass")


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
    return _equivalent_mass(_MASS_FACTORS["simply_supported"], beam_mass, "beam_mass")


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
    return _equivalent_mass(_MASS_FACTORS["fixed_fixed"], beam_mass, "beam_mass")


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
    return _call(_inertia_at_radius_form, inertia=inertia, radius=radius)


# -- the pydantic field type -----------------------------------------------------------------


@dataclass(frozen=True)
class ElementSpec:
    """Metadata of an element field: its quantity and the field naming the coordinate."""

    quantity: str
    rotational_field: str = "coordinate"
    allow_negative: bool = False


def element_quantity(
    quantity: str, rotational_field: str = "coordinate", *, allow_negative: bool = False
) -> Any:
    """An annotated float type for a system field holding a value or an element form.

    ``stiffness: element_quantity("stiffness")`` accepts ``4000``, ``"4 kN/m"`` or a form
    such as ``{"series": ["8 kN/m", "8 kN/m"]}`` (see :func:`evaluate`) and stores the SI
    float.

    The field named ``rotational_field`` (default ``coordinate``) must be declared *before*
    this one, since pydantic validates fields in order: ``"translation"`` (the default, also
    when that field is absent) requires a translational dimension (N/m, N s/m, kg),
    ``"rotation"`` a rotational one (N m/rad, N m s/rad, kg m^2). A plain number fits both.
    Any other value of that field is left to its own validation and not checked here.

    Parameters
    ----------
    quantity : {"stiffness", "damping", "mass"}
        What the field holds.
    rotational_field : str, optional
        The name of the field that says ``"translation"`` or ``"rotation"``.
    allow_negative : bool, optional
        Accept a plain value that is zero or negative (see :func:`evaluate`).

    Returns
    -------
    typing.Annotated
        ``Annotated[float, BeforeValidator(...), WithJsonSchema(...), ElementSpec(...)]``.

    Notes
    -----
    A problem is raised as :func:`aerovib.schema.fail` with the key of the *first*
    problem (its sub-path inside the form, empty at the top level), so that the model loader
    reports ``[system].stiffness.series[1].cantilever.length``. When the form has several
    problems, the others follow the first message, separated by ``"; "``, each prefixed with
    its own sub-path: ``must be positive (got -1 m); series[2]: is required``.

    Examples
    --------
    >>> from pydantic.dataclasses import dataclass
    >>> @dataclass
    ... class Shaft:
    ...     coordinate: str = "rotation"
    ...     stiffness: element_quantity("stiffness") = 1.0
    >>> Shaft(stiffness="2 N*m/rad").stiffness
    2.0
    """
    if quantity not in _FORM_TABLE:
        raise ValueError(f"quantity must be one of {', '.join(_FORM_TABLE)} (got {quantity!r})")
    spec = ElementSpec(quantity, rotational_field, allow_negative)
    translational, rotational = _DIMENSIONS[quantity]

    def validate(value: Any, info: pydantic.ValidationInfo) -> float:
        try:
            number, dimension = evaluate(value, quantity, allow_negative=allow_negative)
        except ModelError as error:
            first, *others = error.problems
            raise fail("; ".join([first.message, *map(str, others)]), key=first.key) from None
        data = info.data if isinstance(info.data, Mapping) else {}
        coordinate = data.get(rotational_field, "translation")
        wanted = {"translation": translational, "rotation": rotational}.get(coordinate)
        if dimension is not None and wanted is not None and dimension != wanted:
            if isinstance(value, Mapping):
                name = next(iter(value))
                source = f"{_FORM_TABLE[quantity][name].description} gives"
            else:
                source = f"{value!r} is"
            raise fail(
                f"{source} {_IS[dimension]}; {rotational_field} = {coordinate!r} "
                f"needs {_NEEDS[wanted]}"
            )
        return number

    units = [DIMENSIONS[d].si_unit for d in _DIMENSIONS[quantity]]
    schema = {
        "type": ["number", "string", "object"],
        "x-element": quantity,
        "x-dimension": list(_DIMENSIONS[quantity]),
        "x-unit": units,
        "x-forms": list(FORMS[quantity]),
    }
    return Annotated[float, BeforeValidator(validate), WithJsonSchema(schema), spec]
