"""Symbolic mechanics: a safe expression parser and equations of motion from Lagrange's equations.

A :class:`LagrangeSystem` takes generalized coordinates, parameters and the energies as text
(or sympy expressions), derives the equations of motion with sympy, finds and classifies the
equilibrium, linearizes about it (mass, damping and stiffness matrices handed to the mdof
modal analysis) and integrates the full nonlinear equations (:func:`simulate`).

The names are imported when first used: importing this package loads neither sympy (that
happens when a system is built or an expression parsed) nor scipy.integrate (when a
simulation starts). :mod:`aerovib.symbolic.lagrange` lists the modules.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from ..lazy import lazy_attributes

if TYPE_CHECKING:
    from ..units import to_base_si
    from .expressions import check_expression, parse_expression
    from .modes import lagrange_modes
    from .results import LagrangeProperties, Simulation
    from .simulation import simulate
    from .system import LagrangeSystem

__all__ = [
    "LagrangeProperties",
    "LagrangeSystem",
    "Simulation",
    "check_expression",
    "lagrange_modes",
    "parse_expression",
    "simulate",
    "to_base_si",
]

_WHERE = {
    "LagrangeProperties": "aerovib.symbolic.results",
    "LagrangeSystem": "aerovib.symbolic.system",
    "Simulation": "aerovib.symbolic.results",
    "check_expression": "aerovib.symbolic.expressions",
    "lagrange_modes": "aerovib.symbolic.modes",
    "parse_expression": "aerovib.symbolic.expressions",
    "simulate": "aerovib.symbolic.simulation",
    "to_base_si": "aerovib.units",
}


__getattr__, __dir__ = lazy_attributes(globals(), _WHERE)
