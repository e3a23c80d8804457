"""Equations of motion from Lagrange's equations: the names of the lagrange system in one place.

The work is done in one module per step, each importing only the ones before it:

========================================  =================================================
:mod:`aerovib.symbolic.names`             the names and limits the parser and system share
:mod:`aerovib.symbolic.expressions`       the whitelist parser: text to sympy
:mod:`aerovib.symbolic.derivation`        Lagrange's equations in sympy
:mod:`aerovib.symbolic.compiled`          their numeric functions (:func:`sympy.lambdify`)
:mod:`aerovib.symbolic.linearization`     equilibrium, linearization, stability (numerics)
:mod:`aerovib.symbolic.results`           ``LagrangeProperties`` and ``Simulation``
:mod:`aerovib.symbolic.system`            ``LagrangeSystem``: the declaration and its checks
:mod:`aerovib.symbolic.simulation`        ``simulate``: the nonlinear motion
:mod:`aerovib.symbolic.modes`             ``lagrange_modes``: the modes of the linearization
========================================  =================================================

Every name this module held before the split is still importable from it; each is imported
from its module when first asked for, so that importing this module loads neither sympy nor
scipy.integrate.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from ..lazy import lazy_attributes

if TYPE_CHECKING:
    from ..units import to_base_si
    from .modes import lagrange_modes
    from .results import LagrangeProperties, Simulation
    from .simulation import simulate
    from .system import LagrangeSystem

__all__ = [
    "LagrangeProperties",
    "LagrangeSystem",
    "Simulation",
    "lagrange_modes",
    "simulate",
    "to_base_si",
]

_HOMES = {
    "aerovib.units": ("to_base_si",),
    "aerovib.symbolic.names": (
        "ACCELERATION",
        "MAX_COORDINATES",
        "MAX_NAME",
        "RESERVED",
        "TIME",
        "VELOCITY",
    ),
    "aerovib.symbolic.derivation": ("MAX_EXPANDED_TERMS", "Derivation", "derive"),
    "aerovib.symbolic.compiled": ("Compiled",),
    "aerovib.symbolic.linearization": ("RANGE_SAMPLES", "Linearization"),
    "aerovib.symbolic.results": ("LagrangeProperties", "Simulation"),
    "aerovib.symbolic.system": ("MAX_TOTAL_WORK", "Expression", "LagrangeSystem", "Value"),
    "aerovib.symbolic.simulation": (
        "MAX_STEPS",
        "STEPS_PER_PERIOD",
        "simulate",
    ),
    "aerovib.symbolic.modes": ("lagrange_modes",),
}
_WHERE = {name: module for module, names in _HOMES.items() for name in names}


__getattr__, __dir__ = lazy_attributes(globals(), _WHERE)
