"""Continuous systems: strings, rods, shafts and beams, in closed form and by finite elements.

>>> from aerovib.continuous import Rod
>>> rod = Rod(length=1, youngs_modulus=1, density=1, area=1, boundary="fixed-fixed")
>>> [round(float(w) / 3.141592653589793, 12) for w in rod.modes(count=3).natural_frequencies_rad_s]
[1.0, 2.0, 3.0]
"""

from .accuracy import AccuracyWarning, converged_modes
from .analysis import Convergence, MemberModes, MemberProperties, convergence, modes
from .beam import Beam
from .euler_bernoulli import beam_modes, beta_roots, timoshenko_pinned_frequencies
from .fem import beam_model, wave_model
from .response import MemberResponse, response
from .rod import Rod, Shaft, wave_modes, wave_roots
from .string import String
from .timoshenko import TimoshenkoModes, timoshenko_modes

__all__ = [
    "AccuracyWarning",
    "Beam",
    "Convergence",
    "MemberModes",
    "MemberProperties",
    "MemberResponse",
    "Rod",
    "Shaft",
    "String",
    "TimoshenkoModes",
    "beam_model",
    "beam_modes",
    "beta_roots",
    "converged_modes",
    "convergence",
    "modes",
    "response",
    "timoshenko_modes",
    "timoshenko_pinned_frequencies",
    "wave_model",
    "wave_modes",
    "wave_roots",
]
