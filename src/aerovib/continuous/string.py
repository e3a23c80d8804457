r"""The taut string in transverse vibration: fixed ends, or ends on sliding rings.

::

    x = 0          T ->                 x = L
      o----------------------------------o    T w'' = rho_l w_tt,  c = sqrt(T / rho_l)
    fixed                          ring on a frictionless rod (sliding end), mass M

It is the second-order wave equation of :mod:`aerovib.continuous.rod` with s = T and
mu = rho_l: a fixed-fixed string has omega_n = n pi c / L (Rao, *Mechanical Vibrations*, 6th
ed., section 8.2, eq. 8.17); an end on a massless sliding ring has w' = 0 (a free end of the
wave equation, omega_n = (2n - 1) pi c / 2L), and a ring of mass M gives
T w'(L) = -M w_tt(L), i.e. beta tan beta = rho_l L / M (section 8.2, the string with a mass
at its end).
"""

from __future__ import annotations

from typing import Any, Literal

from ..errors import ModelError, Problem
from ..schema import system
from ..units import quantity
from .analysis import GroundSpring, PointMass, Segment
from .rod import WaveMember

__all__ = ["String"]

_ENDS = {"fixed": "fixed", "free": "free", "sliding": "free"}


@system
class String(WaveMember):
    """A taut string (a guitar string, a cable) in transverse vibration.

    Parameters
    ----------
    length : float or str [m]
        Total length (the sum of the segments' lengths when ``segments`` are given).
    boundary : {"fixed-fixed", "fixed-free", "free-fixed", "free-free", "fixed-sliding", ...}
        Ends at x = 0 and x = L; ``free`` and ``sliding`` both mean a ring sliding on a
        frictionless rod (w' = 0).
    tension : float or str [N]
        Tension T (the same along the string).
    mass_per_length : float or str [kg/m]
        Mass per unit length rho_l.
    tip_mass : float or str [kg], optional
        Mass of the sliding ring at x = L.
    segments : list of tables, optional
        Pieces of different ``mass_per_length`` (the tension is the same throughout).
    point_masses : list of tables, optional
        ``{ position, mass }``: beads on the string.
    springs : list of tables, optional
        ``{ position, stiffness }``: transverse springs to ground.

    Examples
    --------
    >>> s = String(length="0.65 m", tension="70 N", mass_per_length="0.4 g/m")
    >>> round(float(s.modes(count=1).natural_frequencies_hz[0]), 3)  # f1 = sqrt(T/rho)/2L
    321.792
    """

    kind = "string"
    length: quantity("length", "positive") | None = None
    boundary: Literal[
        "fixed-fixed",
        "fixed-free",
        "free-fixed",
        "free-free",
        "fixed-sliding",
        "sliding-fixed",
        "sliding-sliding",
    ] = "fixed-fixed"
    tension: quantity("force", "positive")
    mass_per_length: quantity("mass_per_length", "positive") | None = None
    tip_mass: quantity("mass", "nonnegative") = 0.0
    segments: list[Segment] | None = None
    point_masses: list[PointMass] | None = None
    springs: list[GroundSpring] | None = None

    def __post_init__(self) -> None:
        problems = self.check_wave("tip_mass")
        problems += self.require(("mass_per_length",), ())
        problems += self.check_attachments(("mass",), ("stiffness",))
        for i, p in enumerate(self.segments or []):
            for key in ("youngs_modulus", "shear_modulus", "area", "second_moment"):
                if getattr(p, key) is not None:
                    problems.append(
                        Problem(
                            f"segments[{i}].{key}", "is not used by a string (give mass_per_length)"
                        )
                    )
        if problems:
            raise ModelError(problems)

    def ends(self) -> tuple[str, str]:
        left, right = self.boundary.split("-")
        return _ENDS[left], _ENDS[right]

    def _stiffness(self, p: Any | None) -> float:
        return self.tension

    def _mass(self, p: Any | None) -> float:
        return self.value(p, "mass_per_length")

    def _tip(self) -> float:
        return self.tip_mass
