r"""Springs, dampers and equivalent masses: the elements a lumped model is built from.

Two ways in, one set of formulas:

* plain functions (:func:`series`, :func:`cantilever`, :func:`helical`, ...) that take SI
  floats or ``"value unit"`` strings and return an SI float;
* :func:`evaluate`, which reads the *element forms* of a model file (docs/user-guide.md),
  e.g. ``{"series": ["8 kN/m", {"cantilever": {...}}]}``, and :func:`element_quantity`, the
  pydantic field type that system dataclasses use for ``stiffness``, ``damping`` and ``mass``.

One module per family, the formulas apart from the model-file grammar:

================================  ===========================================================
:mod:`.inputs`                    values with units, parameter tables, problems collected
:mod:`.sections`                  I, J and A of circles and rectangles
:mod:`.springs`                   beams, axial bars, torsion shafts, helical coils
:mod:`.masses`                    equivalent masses, an inertia at a radius
:mod:`.combinations`              springs and dampers in series and parallel, masses summed
:mod:`.grammar`                   the element forms of a model file (:func:`evaluate`)
:mod:`.field`                     the pydantic field type (:func:`element_quantity`)
================================  ===========================================================

The formulas import neither pydantic nor the schema; the grammar and the field type import
the formulas.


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

from .combinations import parallel, series
from .field import ElementSpec, element_quantity
from .grammar import FORMS, evaluate
from .inputs import Value as Value
from .masses import (
    cantilever_equivalent_mass,
    fixed_fixed_equivalent_mass,
    inertia_at_radius,
    simply_supported_equivalent_mass,
    spring_equivalent_mass,
)
from .sections import beam_second_moment
from .springs import (
    axial_bar,
    cantilever,
    fixed_fixed_center,
    helical,
    simply_supported_center,
    torsion_shaft,
)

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
