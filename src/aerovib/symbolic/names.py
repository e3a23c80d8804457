"""The names an expression may use, and the limits on them: what the parser and the system share.

Nothing here imports sympy: a :class:`~aerovib.symbolic.LagrangeSystem` checks its names
(and a model file can be checked that far) before sympy is loaded.
"""

from __future__ import annotations

import keyword
import re
from typing import Any

__all__ = [
    "ACCELERATION",
    "CONSTANT_NAMES",
    "FUNCTION_NAMES",
    "MAX_COORDINATES",
    "MAX_NAME",
    "MAX_WORK",
    "RESERVED",
    "TIME",
    "VELOCITY",
    "name_problem",
]

FUNCTION_NAMES = ("cos", "cosh", "exp", "log", "sin", "sinh", "sqrt", "tan")
"""The functions an expression may call (``log`` is the natural logarithm)."""

CONSTANT_NAMES = ("pi",)
"""Names every expression knows without a declaration."""

VELOCITY = "_dot"
"""Suffix of a velocity: the velocity of ``theta`` is ``theta_dot``."""

ACCELERATION = "_ddot"
"""Suffix of an acceleration in the printed equations (``theta_ddot``)."""

TIME = "t"
"""The name of time in expressions."""

MAX_COORDINATES = 8
"""Most coordinates of one system (the symbolic derivation grows quickly with more)."""

MAX_NAME = 32
"""Longest name of a coordinate or parameter [characters]."""

MAX_WORK = 10_000
"""Largest estimated work of the derivatives of one expression
(:func:`aerovib.symbolic.expressions.derivative_work`). The examples' energies stay below
3,500 (a double pendulum's kinetic energy: 3,174); the work sympy does grows with this
estimate."""

RESERVED = frozenset({TIME, *CONSTANT_NAMES, *FUNCTION_NAMES})
"""Names a coordinate or parameter may not take."""

_NAME = re.compile(rf"^[A-Za-z][A-Za-z0-9_]{{0,{MAX_NAME - 1}}}$")


def name_problem(name: Any) -> str | None:
    """Why ``name`` cannot name a coordinate or parameter, or None when it can."""
    if not isinstance(name, str) or not _NAME.match(name):
        return (
            f"{name!r} is not a name (a letter, then letters, digits or '_', "
            f"at most {MAX_NAME} characters)"
        )
    if keyword.iskeyword(name) or keyword.issoftkeyword(name):
        return f"{name!r} is a reserved word"
    if name in RESERVED:
        return f"{name!r} is reserved (time t, the constant pi, the function names)"
    if name.endswith((VELOCITY, ACCELERATION)):
        return f"{name!r} ends in {VELOCITY} or {ACCELERATION}, which mark velocities"
    return None
