"""Reading the inputs of an element: values with units, parameter tables, problems collected.

What the formulas (springs, masses, combinations) and the model-file grammar share: a value
is a number (SI) or ``"value unit"``; every problem of one input is collected, keyed by its
place, and raised at once as one :class:`aerovib.errors.ModelError`. Nothing here knows the
model-file grammar (which forms exist, which keys a table may hold).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from typing import Any

from ..errors import ModelError, Problem
from ..units import dimension_text, to_si, written_in_si

__all__ = [
    "IS",
    "QUANTITY_DIMENSIONS",
    "Parameters",
    "Problems",
    "Reading",
    "Value",
    "call",
    "join",
    "show",
    "value_in",
]

Value = float | str
"""A number (SI) or a ``"value unit"`` string (a ``pint.Quantity`` is accepted too)."""

QUANTITY_DIMENSIONS: dict[str, tuple[str, str]] = {
    "stiffness": ("stiffness", "rotational_stiffness"),
    "damping": ("damping", "rotational_damping"),
    "mass": ("mass", "inertia"),
}
"""The dimensions each quantity may take: (translational, rotational)."""

IS = {
    "stiffness": "a translational stiffness (N/m)",
    "rotational_stiffness": "a rotational stiffness (N m/rad)",
    "damping": "a translational damping coefficient (N s/m)",
    "rotational_damping": "a rotational damping coefficient (N m s/rad)",
    "mass": "a mass (kg)",
    "inertia": "a mass moment of inertia (kg m^2)",
}
"""What a value of a dimension is, in messages."""

Result = tuple[float | None, str | None]
"""A value read (SI, None after a problem) and its dimension (None: a plain number)."""


class Problems:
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


def join(path: str, name: str) -> str:
    """The key of ``name`` inside ``path``: ``a.b``, or ``a[1]`` for an index."""
    if not path:
        return name
    return f"{path}{name}" if name.startswith("[") else f"{path}.{name}"


def show(value: Any) -> str:
    """A value as a message quotes it: text as it is, anything else by its repr."""
    return value if isinstance(value, str) else repr(value)


def _either(words: Sequence[str]) -> str:
    """``a, b or c``."""
    words = list(words)
    return words[0] if len(words) == 1 else f"{', '.join(words[:-1])} or {words[-1]}"


def _dimension_text(dimension: str) -> str:
    return dimension_text(dimension)


def value_in(
    value: Any, dimensions: Sequence[str], key: str, rule: str | None, out: Problems
) -> Result:
    """Read a value that may have any of ``dimensions``; a unitless number has dimension None.

    The dimension is the one whose unit check passes (the candidates are mutually exclusive,
    so a value with a unit passes exactly one, and a plain number passes all). When none
    passes, a wrong unit is reported with every accepted dimension; any other fault (unknown
    unit, not a number, not finite) is reported as :func:`aerovib.units.to_si` words it.
    """
    fits, errors = [], []
    # a value in the SI unit of one of them has that dimension alone (pint not needed)
    for dimension in [d for d in dimensions if written_in_si(value, d)] or dimensions:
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
            out.add(key, f"must be {alternatives} (got {show(value)})")
        return None, None
    dimension = fits[0] if len(fits) == 1 else None
    return out.quantity(value, dimension or dimensions[0], key, rule), dimension


class Parameters:
    """The parameters of one element (a model-file table or a function's keyword arguments),
    each read on request; ``ok`` turns False at the first problem."""

    def __init__(self, table: Mapping[str, Any], key: str, out: Problems):
        self.table, self.key, self.out, self.ok = table, key, out, True

    def given(self, name: str) -> bool:
        return name in self.table

    def get(
        self, name: str, dimension: str, rule: str | None = "positive", required: bool = True
    ) -> float | None:
        key = join(self.key, name)
        if name not in self.table:
            if required:
                self.out.add(key, "is required")
                self.ok = False
            return None
        number = self.out.quantity(self.table[name], dimension, key, rule)
        if number is None:
            self.ok = False
        return number

    def fault(self, name: str, message: str) -> None:
        """Record a problem of parameter ``name`` that no single value shows."""
        self.out.add(join(self.key, name), message)
        self.ok = False


Reading = Callable[[Parameters], Result]
"""An element's formula on its parameters: the value and its dimension (None, None after a
problem, which is recorded)."""


def call(read: Reading, **params: Any) -> float:
    """The plain-function path: ``read`` on the keyword arguments given (None: not given)."""
    out = Problems()
    value, _ = read(Parameters({k: v for k, v in params.items() if v is not None}, "", out))
    out.raise_if_any()
    assert value is not None
    return value
