r"""The beam system: Euler-Bernoulli or Timoshenko, uniform or stepped, with a tip body,
point masses, springs, a Winkler foundation and an axial force.

The closed forms of the uniform Euler-Bernoulli beam are in :mod:`.euler_bernoulli`, the
Timoshenko ones in :mod:`.timoshenko`; everything else goes to finite elements (:mod:`.fem`).

A Winkler foundation k_f [N/m^2] and an axial force P [N] (tension positive, a dead load)
make it EI w'''' - P w'' + k_f w + m w_tt = 0 (Timoshenko, Young & Weaver, *Vibration
Problems in Engineering*, 4th ed., chapter 5). With pinned and sliding ends the modes stay
sin k x or cos k x and omega^2 = (EI k^4 + P k^2 + k_f) / m; a foundation alone leaves every
shape of the bare beam and adds k_f / m to every omega^2 (its stiffness is proportional to
the mass). Other cases go to finite elements. The buckling load is the
least compression with a nonzero static solution (:meth:`Beam.buckling`).
"""

from __future__ import annotations

import math
from typing import Any, Literal

import numpy as np

from ..errors import ModelError, Problem
from ..schema import system
from ..units import quantity
from .euler_bernoulli import (
    ENDS,
    SPLIT,
    BeamModes,
    beam_modes,
    beta_roots,
    bisect,
    rigid_body_count,
    timoshenko_pinned_frequencies,
)
from .fem import Attachment, Interval, beam_model
from .member import GroundSpring, Member, PointMass, Segment

__all__ = [
    "ENDS",
    "SPLIT",
    "Beam",
    "BeamModes",
    "beam_modes",
    "beta_roots",
    "bisect",
    "parse_boundary",
    "rigid_body_count",
    "timoshenko_pinned_frequencies",
]

# -- the system -------------------------------------------------------------------------------

_ALIASES = {"fixed": "clamped", "guided": "sliding"}


def parse_boundary(text: str) -> tuple[str, str] | None:
    """``"clamped-free"`` -> ("clamped", "free"); None if it is not two known ends."""
    parts = [_ALIASES.get(p.strip(), p.strip()) for p in str(text).split("-")]
    if len(parts) != 2 or any(p not in ENDS for p in parts):
        return None
    return parts[0], parts[1]


@system
class Beam(Member):
    """A beam in bending: Euler-Bernoulli or Timoshenko; uniform, stepped, with a tip body.

    Parameters
    ----------
    length : float or str [m]
        Total length (the sum of the segments' lengths when ``segments`` are given).
    boundary : str
        Ends at x = 0 and x = L joined by ``-``, each ``clamped`` (or ``fixed``), ``pinned``,
        ``free`` or ``sliding`` (or ``guided``): ``clamped-free``, ``pinned-pinned``,
        ``free-free``, ``clamped-sliding``, ...
    youngs_modulus : float or str [Pa]
        Young's modulus E.
    second_moment : float or str [m^4]
        Second moment of area I of the section about the bending axis.
    mass_per_length : float or str [kg/m]
        Or give ``density`` and ``area``.
    density : float or str [kg/m^3], optional
        Density rho, with ``area`` (instead of ``mass_per_length``).
    area : float or str [m^2], optional
        Cross-section (needed for Timoshenko: kappa G A and the rotary inertia rho I).
    tip_mass : float or str [kg], optional
        A rigid body at x = L (a free or sliding end).
    tip_inertia : float or str [kg m^2], optional
        Its rotary inertia about the bending axis (a free or pinned end).
    theory : {"euler_bernoulli", "timoshenko"}
        Timoshenko adds shear deformation and rotary inertia.
    shear_modulus : float or str [Pa], optional
        G (Timoshenko).
    shear_coefficient : float, optional
        kappa (Timoshenko): 5/6 for a rectangle, about 0.9 for a solid circle.
    rotary_inertia : bool
        Include rho I (Timoshenko; the Euler-Bernoulli beam has none).
    foundation_stiffness : float or str [N/m^2], optional
        Winkler foundation modulus k_f: force per unit length per unit deflection (N/m per
        m), along the whole beam.
    axial_force : float or str [N], optional
        Axial force P, positive in tension, negative in compression; constant along the
        beam, its direction fixed (a dead load). A compression at or beyond the buckling
        load is refused.
    segments : list of tables, optional
        Stepped beam: each ``{ length, second_moment, mass_per_length, ... }``; keys left out
        take the beam's values. Solved by finite elements.
    point_masses : list of tables, optional
        ``{ position, mass, inertia }``.
    springs : list of tables, optional
        ``{ position, stiffness, rotational_stiffness }``: supports to ground.

    Examples
    --------
    >>> b = Beam(length="2 m", youngs_modulus="210 GPa", second_moment="8e-6 m^4",
    ...          mass_per_length="30 kg/m", boundary="pinned-pinned")
    >>> w1 = b.modes(count=1).natural_frequencies_rad_s[0]
    >>> round(float(w1 / (np.pi**2 * np.sqrt(210e9 * 8e-6 / 30) / 4)), 12)
    1.0
    """

    kind = "beam"
    length: quantity("length", "positive") | None = None
    boundary: str = "clamped-free"
    youngs_modulus: quantity("modulus", "positive") | None = None
    second_moment: quantity("second_moment", "positive") | None = None
    mass_per_length: quantity("mass_per_length", "positive") | None = None
    density: quantity("density", "positive") | None = None
    area: quantity("area", "positive") | None = None
    tip_mass: quantity("mass", "nonnegative") = 0.0
    tip_inertia: quantity("inertia", "nonnegative") = 0.0
    theory: Literal["euler_bernoulli", "timoshenko"] = "euler_bernoulli"
    shear_modulus: quantity("modulus", "positive") | None = None
    shear_coefficient: quantity("dimensionless", "positive") | None = None
    rotary_inertia: bool = True
    foundation_stiffness: quantity("modulus", "nonnegative") = 0.0
    axial_force: quantity("force") = 0.0
    segments: list[Segment] | None = None
    point_masses: list[PointMass] | None = None
    springs: list[GroundSpring] | None = None

    def __post_init__(self) -> None:
        problems = self.check_common()
        ends = parse_boundary(self.boundary)
        if ends is None:
            problems.append(
                Problem(
                    "boundary",
                    "must be two of clamped, pinned, free, sliding joined by '-', like "
                    f"'clamped-free' (got {self.boundary!r})",
                )
            )
        problems += self.require(("youngs_modulus", "second_moment"), ())
        has_mass = self.mass_per_length is not None or (
            self.density is not None and self.area is not None
        )
        if not has_mass and not (
            self.segments
            and all(
                s.mass_per_length is not None
                or (self.value(s, "density") and (s.area or self.area))
                for s in self.segments
            )
        ):
            problems.append(Problem("mass_per_length", "is required (or density and area)"))
        if ends is not None:
            right = ends[1]
            if self.tip_mass and right not in ("free", "sliding"):
                problems.append(
                    Problem("tip_mass", f"needs a free or sliding end at x = L (got {right})")
                )
            if self.tip_inertia and right not in ("free", "pinned"):
                problems.append(
                    Problem("tip_inertia", f"needs a free or pinned end at x = L (got {right})")
                )
        if self.theory == "timoshenko":
            problems += self.require(("shear_modulus", "shear_coefficient"), ("area", "diameter"))
        else:
            for key in ("shear_modulus", "shear_coefficient"):
                if getattr(self, key) is not None:
                    problems.append(Problem(key, "is used only with theory = 'timoshenko'"))
        if problems:
            raise ModelError(problems)
        if self.axial_force < 0:
            load, error, how = self.buckling()
            if -self.axial_force >= load * (1 - error):
                raise ModelError(
                    Problem(
                        "axial_force",
                        f"a compression of {-self.axial_force:.6g} N reaches the buckling "
                        f"load of this beam, {load:.6g} N ({how}): it has no vibration about "
                        "its straight shape; give less compression",
                    )
                )

    rate = 4

    def buckling(self) -> tuple[float, float, str]:
        """The buckling load P_cr [N] (the critical axial compression), a bound on its
        relative error, and how it was found.

        Closed form for an Euler-Bernoulli beam with pinned and sliding ends (uniform, no
        tip body, point masses or springs): the modes W = sin k x or cos k x with k = n pi / L
        (pinned-pinned, sliding-sliding) or (n - 1/2) pi / L give
        P_cr = min_n (EI k^2 + k_f / k^2) (Timoshenko & Gere, *Theory of Elastic Stability*,
        2nd ed., 1961, chapter 2: pi^2 EI / L^2 without a foundation).
        Otherwise finite elements with the geometric stiffness (see :func:`fem.buckling_load`):
        pi^2 EI / (K L)^2, K = 2 clamped-free, 0.5 clamped-clamped, 0.699 clamped-pinned.
        """
        from .fem import buckling_load

        if self._sine_family() is not None:
            ei, kf, length = self._ei(None), self.foundation_stiffness, self.total_length
            shift = self._sine_family()
            top = math.ceil(length * (kf / ei) ** 0.25 / math.pi) + 3
            k = (np.arange(1, top + 1) - shift) * math.pi / length
            return float(np.min(ei * k**2 + kf / k**2)), 0.0, "closed form"

        def build(n: int, base: int) -> Any:
            return self.fe_model(n, base=base)

        load, error = buckling_load(build, self.axial_force, self.fe_rate(False), 32)
        return load, error, "finite elements"

    def _sine_family(self) -> float | None:
        """0 (k = n pi / L) or 1/2 (k = (n - 1/2) pi / L) when every mode is a sine or cosine
        of k x: Euler-Bernoulli, uniform, no attachments, ends pinned or sliding."""
        ends = self.ends()
        if (
            self.theory != "euler_bernoulli"
            or self.segments
            or self.attachments()
            or any(e not in ("pinned", "sliding") for e in ends)
        ):
            return None
        return 0.0 if ends[0] == ends[1] else 0.5

    def ends(self) -> tuple[str, str]:
        return parse_boundary(self.boundary)

    def _ei(self, p: Any | None) -> float:
        return self.value(p, "youngs_modulus") * self.value(p, "second_moment")

    def _m(self, p: Any | None) -> float:
        own = getattr(p, "mass_per_length", None) if p is not None else None
        if own is not None:
            return own
        if p is not None and (p.area is not None or p.density is not None):
            return self.value(p, "density") * (p.area or self.area)
        if self.mass_per_length is not None:
            return self.mass_per_length
        return self.density * self.area

    def intervals(self) -> list[Interval]:
        out = []
        for p in self.segments or [None]:
            length = self.total_length if p is None else p.length
            ei, m = self._ei(p), self._m(p)
            shear, rotary = None, 0.0
            if self.theory == "timoshenko":
                area = self.section_area(p)
                shear = self.shear_coefficient * self.value(p, "shear_modulus") * area
                rotary = m * self.value(p, "second_moment") / area if self.rotary_inertia else 0.0
            out.append(
                Interval(length, ei, m, shear, rotary, self.foundation_stiffness, self.axial_force)
            )
        return out

    def attachments(self) -> list[Attachment]:
        out = []
        if self.tip_mass or self.tip_inertia:
            out.append(Attachment(self.total_length, self.tip_mass, self.tip_inertia))
        for p in self.point_masses or []:
            out.append(Attachment(p.position, p.mass, p.inertia))
        for s in self.springs or []:
            out.append(
                Attachment(
                    s.position, stiffness=s.stiffness, rotational_stiffness=s.rotational_stiffness
                )
            )
        return out

    def gyration(self) -> float | None:
        """rho I / rho A of the first stretch, for a Timoshenko beam with rotary inertia (its
        shear mode has w = 0: no nodes to list)."""
        piece = self.intervals()[0]
        return piece.rotary / piece.mass if self.theory == "timoshenko" and piece.rotary else None

    def oscillatory(self) -> bool:
        """Mode n has n - 1 interior nodes: the Euler-Bernoulli beam without springs or
        rotary inertias, uniform or stepped, with point masses (Gantmacher & Krein,
        *Oscillation Matrices and Kernels and Small Vibrations of Mechanical Systems*, 2002,
        chapter V: the beam's Green function is an oscillation kernel and the masses a
        measure). The Timoshenko beam's second spectrum, a tip or point inertia (a node
        can move past the end) and intermediate supports break the count."""
        inertia = self.tip_inertia or any(p.inertia for p in self.point_masses or [])
        loaded = self.foundation_stiffness or self.axial_force  # may reorder the modes
        return self.theory == "euler_bernoulli" and not (self.springs or inertia or loaded)

    def analytic_reason(self) -> str | None:
        if self.segments or self.point_masses or self.springs:
            return "a stepped beam or point masses or springs have no closed form"
        if self.theory == "timoshenko" and (self.tip_mass or self.tip_inertia):
            return "the Timoshenko beam with a tip body has no closed form here"
        if self.theory == "timoshenko" and (self.foundation_stiffness or self.axial_force):
            return "the Timoshenko beam on a foundation or under an axial force has none here"
        if self.foundation_stiffness and (self.tip_mass or self.tip_inertia):
            return "a beam on a foundation with a tip body has no closed form"
        if self.axial_force and self._sine_family() is None:
            return "an axial force has a closed form only with pinned and sliding ends"
        return None

    def analytic_modes(self, count: int) -> Any:
        length, m = self.total_length, self._m(None)
        left, right = self.ends()
        if self.theory == "timoshenko":
            from .timoshenko import timoshenko_modes

            (piece,) = self.intervals()
            return timoshenko_modes(
                count, length, piece.stiffness, piece.shear, m, piece.rotary, left, right
            )
        if not (self.foundation_stiffness or self.axial_force):
            return beam_modes(count, length, m, left, right, self.tip_mass, self.tip_inertia)
        # the shapes of the bare beam, with omega^2 = (EI k^4 + P k^2 + k_f) / m (module
        # docstring); compression can reorder them, so enough are found to sort
        extra = math.ceil(
            length * math.sqrt(max(-self.axial_force, 0.0) / self._ei(None)) / math.pi
        )
        modes = beam_modes(count + extra, length, m, left, right)
        return modes.select(np.argsort(self._loaded(modes.beta_l), kind="stable")[:count])

    def _loaded(self, beta_l: np.ndarray) -> np.ndarray:
        """omega^2 of the bare beam's mode beta_l on the foundation, under the axial force."""
        k = beta_l / self.total_length
        ei, m = self._ei(None), self._m(None)
        return (ei * k**4 + self.axial_force * k**2 + self.foundation_stiffness) / m

    def analytic_beta(self, modes: Any) -> np.ndarray:
        if self.theory == "timoshenko":  # the frequency parameter (rho A w^2 L^4 / EI)^(1/4)
            return np.sqrt(np.sqrt(modes.omega2))
        return modes.beta_l

    def frequencies(self, modes: Any) -> np.ndarray:
        if self.theory == "timoshenko":
            return modes.omega
        return np.sqrt(self._loaded(modes.beta_l))

    def fe_rate(self, lumped: bool) -> int:
        # Hermite elements: h^4 consistent, h^2 HRZ-lumped. Timoshenko elements: h^2, since
        # Phi = 12 EI / (kappa G A h^2) grows as h shrinks and the element's w turns linear
        # (all three observed in tests/continuous/test_fem.py)
        return 2 if self.theory == "timoshenko" or lumped else 4

    def fe_start(self) -> int:
        return max(4, len(self.segments or []) + len(self.attachments()))

    def fe_model(
        self, elements: int, lumped: bool = False, extra: tuple = (), base: int | None = None
    ) -> Any:
        """The finite-element model on about ``elements`` elements (see fem.py)."""
        left, right = self.ends()
        items = [*self.attachments(), *extra]
        return beam_model(self.intervals(), elements, left, right, items, lumped, base)
