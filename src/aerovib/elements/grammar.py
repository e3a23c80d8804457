"""The element forms of a model file: the grammar of ``{"series": [...]}``, ``{"cantilever":
{...}}`` and their kin, and its reading into SI values.

A form is a one-key table naming the element; its body is a table of the element's
parameters (a spring of :mod:`aerovib.elements.springs`, an inertia at a radius), a value (an
equivalent mass of :mod:`aerovib.elements.masses`) or a list of values and forms (a
combination of :mod:`aerovib.elements.combinations`). The grammar checks the names (forms,
keys) and the shape of each body; the element's module reads and computes the rest.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from ..schema import suggest
from .combinations import combine, common_dimension
from .inputs import QUANTITY_DIMENSIONS, Parameters, Problems, Reading, Result, join, show, value_in
from .masses import INERTIA_AT_RADIUS_KEYS, MASS_FACTORS, equivalent_mass, read_inertia_at_radius
from .springs import (
    AXIAL_BAR_KEYS,
    BEAM_KEYS,
    BEAM_READINGS,
    HELICAL_KEYS,
    TORSION_SHAFT_KEYS,
    read_axial_bar,
    read_helical,
    read_torsion_shaft,
)

__all__ = ["FORMS", "description", "evaluate"]

_Evaluate = Callable[[Any, str, Problems], Result]


@dataclass(frozen=True)
class _Form:
    """One element form: what it is called in messages and how it evaluates."""

    description: str
    evaluate: _Evaluate


def _table_form(keys: Sequence[str], read: Reading) -> _Evaluate:
    """A form whose body is a table of ``keys``: unknown keys are problems, then ``read``."""

    def evaluate_table(body: Any, key: str, out: Problems) -> Result:
        if not isinstance(body, Mapping):
            out.add(key, f"must be a table of {', '.join(keys)} (got {show(body)})")
            return None, None
        unknown = [name for name in body if name not in keys]
        for name in unknown:
            out.add(join(key, str(name)), "unknown key" + suggest(str(name), keys))
        value, dimension = read(Parameters(body, key, out))
        return (None, None) if unknown else (value, dimension)

    return evaluate_table


def _equivalent_mass_form(factor: tuple[int, int]) -> _Evaluate:
    def evaluate_mass(body: Any, key: str, out: Problems) -> Result:
        mass = out.quantity(body, "mass", key, "positive")
        return (None, None) if mass is None else (equivalent_mass(factor, mass), "mass")

    return evaluate_mass


def _combination_form(kind: str, quantity: str) -> _Evaluate:
    def evaluate_combination(body: Any, key: str, out: Problems) -> Result:
        if not isinstance(body, list | tuple):
            out.add(key, f"must be a list of {quantity} values or forms (got {show(body)})")
            return None, None
        if not body:
            out.add(key, "needs at least one item (got an empty list)")
            return None, None
        results = [_evaluate(item, quantity, f"{key}[{i}]", out) for i, item in enumerate(body)]
        mixed = "translational and rotational items"
        dimension = common_dimension([d for _, d in results], key, out, mixed)
        values = [v for v, _ in results]
        if dimension is False or any(v is None for v in values):
            return None, None
        return combine(kind, values), dimension  # type: ignore[arg-type]

    return evaluate_combination


def _beam(name: str) -> _Evaluate:
    return _table_form(BEAM_KEYS, BEAM_READINGS[name])


_FORM_TABLE: dict[str, dict[str, _Form]] = {
    "stiffness": {
        "series": _Form("a series combination", _combination_form("series", "stiffness")),
        "parallel": _Form("a parallel combination", _combination_form("parallel", "stiffness")),
        "cantilever": _Form("a cantilever", _beam("cantilever")),
        "simply_supported_center": _Form(
            "a simply supported beam", _beam("simply_supported_center")
        ),
        "fixed_fixed_center": _Form("a fixed-fixed beam", _beam("fixed_fixed_center")),
        "axial_bar": _Form("an axial bar", _table_form(AXIAL_BAR_KEYS, read_axial_bar)),
        "helical": _Form("a helical spring", _table_form(HELICAL_KEYS, read_helical)),
        "torsion_shaft": _Form(
            "a torsion shaft", _table_form(TORSION_SHAFT_KEYS, read_torsion_shaft)
        ),
    },
    "damping": {
        "series": _Form("a series combination", _combination_form("series", "damping")),
        "parallel": _Form("a parallel combination", _combination_form("parallel", "damping")),
    },
    "mass": {
        "sum": _Form("a sum", _combination_form("sum", "mass")),
        "spring": _Form(
            "a spring's equivalent mass", _equivalent_mass_form(MASS_FACTORS["spring"])
        ),
        "cantilever": _Form(
            "a cantilever's equivalent mass", _equivalent_mass_form(MASS_FACTORS["cantilever"])
        ),
        "simply_supported": _Form(
            "a simply supported beam's equivalent mass",
            _equivalent_mass_form(MASS_FACTORS["simply_supported"]),
        ),
        "fixed_fixed": _Form(
            "a fixed-fixed beam's equivalent mass",
            _equivalent_mass_form(MASS_FACTORS["fixed_fixed"]),
        ),
        "inertia_at_radius": _Form(
            "an inertia referred to a radius",
            _table_form(INERTIA_AT_RADIUS_KEYS, read_inertia_at_radius),
        ),
    },
}

FORMS: dict[str, tuple[str, ...]] = {q: tuple(forms) for q, forms in _FORM_TABLE.items()}
"""The element-form names each quantity accepts (``FORMS["damping"] == ("series", "parallel")``)."""


def description(quantity: str, name: str) -> str:
    """How messages call form ``name`` of ``quantity`` (``"a cantilever"``)."""
    return _FORM_TABLE[quantity][name].description


def _evaluate(
    form: Any, quantity: str, key: str, out: Problems, rule: str | None = "positive"
) -> Result:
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
        where = join(key, str(name))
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
    return value_in(form, QUANTITY_DIMENSIONS[quantity], key, rule, out)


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
    out = Problems()
    value, dimension = _evaluate(
        form, quantity, "", out, rule=None if allow_negative else "positive"
    )
    out.raise_if_any()
    assert value is not None
    return value, dimension
