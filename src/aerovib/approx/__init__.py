"""Approximate methods for natural frequencies: Rayleigh's quotient (an upper bound),
Dunkerley's formula (a lower bound), the Rayleigh-Ritz method and matrix iteration (Stodola),
on mdof systems and on strings, rods, shafts and beams with attachments.

>>> from aerovib.mdof import MDOF
>>> from aerovib.approx import dunkerley, rayleigh
>>> s = MDOF(masses=[1, 1, 1], stiffness_matrix=[[2, -1, 0], [-1, 2, -1], [0, -1, 1]])
>>> low, high = dunkerley(s), rayleigh(s)
>>> low.natural_frequency_rad_s < low.exact_natural_frequency_rad_s < high.natural_frequency_rad_s
True
"""

from .admissible import AdmissibleFunctions, admissible_functions
from .compare import ComparisonResult, compare_methods
from .dunkerley import (
    DunkerleyResult,
    StaticDeflection,
    dunkerley,
    influence_coefficients,
    static_deflection,
)
from .iteration import IterationResult, matrix_iteration, sturm_count
from .rayleigh import RayleighResult, rayleigh, rayleigh_quotient
from .reference import Reference, reference_modes
from .ritz import RitzResult, rayleigh_ritz

__all__ = [
    "AdmissibleFunctions",
    "ComparisonResult",
    "DunkerleyResult",
    "IterationResult",
    "RayleighResult",
    "Reference",
    "RitzResult",
    "StaticDeflection",
    "admissible_functions",
    "compare_methods",
    "dunkerley",
    "influence_coefficients",
    "matrix_iteration",
    "rayleigh",
    "rayleigh_quotient",
    "rayleigh_ritz",
    "reference_modes",
    "static_deflection",
    "sturm_count",
]
