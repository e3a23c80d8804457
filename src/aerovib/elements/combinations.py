"""Combinations of springs, dampers and masses: in series, in parallel, summed.

Springs and dampers combine alike (Rao, *Mechanical Vibrations*, 6th ed., section 1.7.4 for
springs, 1.9 for dampers): in series the reciprocals add, in parallel the values add; masses
at one coordinate add. The items of one combination must share one dimension (translational
or rotational).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

from .inputs import IS, QUANTITY_DIMENSIONS, Problems, Value, value_in

__all__ = ["combine", "common_dimension", "parallel", "series"]


def combine(kind: str, values: Sequence[float]) -> float:
    """``series``: (sum 1 / v_i)^-1; ``parallel`` or ``sum``: sum v_i (both to round-off)."""
    if kind == "series":
        return 1.0 / math.fsum(1.0 / v for v in values)
    return math.fsum(values)


def common_dimension(
    dimensions: Sequence[str | None], key: str, out: Problems, what: str
) -> str | bool | None:
    """The common dimension of combined items (None: all unitless); False if they mix, with
    the problem recorded (``what`` names the mix: ``mixes {what} ({parts}); use one kind``)."""
    found = {d for d in dimensions if d is not None}
    if len(found) > 1:
        parts = ", ".join(f"[{i}] is {IS[d]}" for i, d in enumerate(dimensions) if d)
        out.add(key, f"mixes {what} ({parts}); use one kind")
        return False
    return found.pop() if found else None


def _combine_values(kind: str, values: Sequence[Any]) -> float:
    out = Problems()
    if not values:
        out.add("values", "needs at least one value")
    dimensions = (*QUANTITY_DIMENSIONS["stiffness"], *QUANTITY_DIMENSIONS["damping"])
    results = [
        value_in(v, dimensions, f"values[{i}]", "positive", out) for i, v in enumerate(values)
    ]
    common_dimension([d for _, d in results], "values", out, "dimensions")
    out.raise_if_any()
    return combine(kind, [v for v, _ in results])  # type: ignore[misc]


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
