"""The pydantic field type of an element: a system field that holds a value or an element form."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Annotated, Any

import pydantic
from pydantic import BeforeValidator, WithJsonSchema

from ..errors import ModelError
from ..schema import fail
from ..units import DIMENSIONS
from .grammar import FORMS, description, evaluate
from .inputs import IS, QUANTITY_DIMENSIONS

__all__ = ["ElementSpec", "element_quantity"]

_NEEDS = {
    "stiffness": "a translational one (N/m)",
    "rotational_stiffness": "a rotational one (N m/rad)",
    "damping": "a translational one (N s/m)",
    "rotational_damping": "a rotational one (N m s/rad)",
    "mass": "a mass (kg)",
    "inertia": "a mass moment of inertia (kg m^2)",
}
"""What a coordinate needs, in messages."""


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
    if quantity not in FORMS:
        raise ValueError(f"quantity must be one of {', '.join(FORMS)} (got {quantity!r})")
    spec = ElementSpec(quantity, rotational_field, allow_negative)
    translational, rotational = QUANTITY_DIMENSIONS[quantity]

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
                source = f"{description(quantity, name)} gives"
            else:
                source = f"{value!r} is"
            raise fail(
                f"{source} {IS[dimension]}; {rotational_field} = {coordinate!r} "
                f"needs {_NEEDS[wanted]}"
            )
        return number

    units = [DIMENSIONS[d].si_unit for d in QUANTITY_DIMENSIONS[quantity]]
    schema = {
        "type": ["number", "string", "object"],
        "x-element": quantity,
        "x-dimension": list(QUANTITY_DIMENSIONS[quantity]),
        "x-unit": units,
        "x-forms": list(FORMS[quantity]),
    }
    return Annotated[float, BeforeValidator(validate), WithJsonSchema(schema), spec]
