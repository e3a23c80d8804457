"""What strings, rods, shafts and beams share: their segments, point masses and springs,
and the :class:`Member` base with its geometry, validation helpers and analysis methods."""

from __future__ import annotations

import math
from typing import Any

import pydantic

from ..errors import Problem
from ..lazy import moved
from ..schema import CONFIG
from ..units import quantity
from .member_results import MemberModes, MemberProperties, MemberResponse

__all__ = ["GroundSpring", "Member", "PointMass", "Segment"]


def _nested(cls: type) -> type:
    return pydantic.dataclasses.dataclass(cls, frozen=True, kw_only=True, config=CONFIG)


@_nested
class Segment:
    """One stretch of a stepped member; section and material keys left out take the member's."""

    length: quantity("length", "positive")
    youngs_modulus: quantity("modulus", "positive") | None = None
    shear_modulus: quantity("modulus", "positive") | None = None
    density: quantity("density", "positive") | None = None
    area: quantity("area", "positive") | None = None
    diameter: quantity("length", "positive") | None = None
    inner_diameter: quantity("length", "nonnegative") | None = None
    polar_moment: quantity("second_moment", "positive") | None = None
    torsion_constant: quantity("second_moment", "positive") | None = None
    second_moment: quantity("second_moment", "positive") | None = None
    mass_per_length: quantity("mass_per_length", "positive") | None = None


@_nested
class PointMass:
    """A rigid body on the member: mass (translation) and inertia (rotation or twist)."""

    position: quantity("length", "nonnegative")
    mass: quantity("mass", "nonnegative") = 0.0
    inertia: quantity("inertia", "nonnegative") = 0.0


@_nested
class GroundSpring:
    """A spring from the member to ground: translational and/or rotational (the mdof
    :class:`aerovib.mdof.system.Spring` joins two DOFs)."""

    position: quantity("length", "nonnegative")
    stiffness: quantity("stiffness", "nonnegative") = 0.0
    rotational_stiffness: quantity("rotational_stiffness", "nonnegative") = 0.0


class Member:
    """Behaviour shared by strings, rods, shafts and beams (the systems define the fields)."""

    kind = "member"
    dimension_unit = "m"
    rate = 2

    # -- geometry and properties -------------------------------------------------------
    @property
    def total_length(self) -> float:
        if self.segments:
            return float(sum(s.length for s in self.segments))
        return self.length

    def value(self, segment: Any | None, name: str) -> float | None:
        """A property of ``segment`` (when it gives it) or of the member."""
        own = getattr(segment, name, None) if segment is not None else None
        return own if own is not None else getattr(self, name, None)

    def section_area(self, segment: Any | None) -> float:
        area = getattr(segment, "area", None) if segment is not None else None
        d = getattr(segment, "diameter", None) if segment is not None else None
        if area is None and d is None:
            area, d = getattr(self, "area", None), getattr(self, "diameter", None)
        return area if area is not None else math.pi * d**2 / 4

    def polar(self, segment: Any | None) -> float:
        ip = getattr(segment, "polar_moment", None) if segment is not None else None
        d = getattr(segment, "diameter", None) if segment is not None else None
        di = getattr(segment, "inner_diameter", None) if segment is not None else None
        if ip is None and d is None:
            ip, d = self.polar_moment, self.diameter
            di = self.inner_diameter
        return ip if ip is not None else math.pi * (d**4 - (di or 0.0) ** 4) / 32

    def total_mass(self) -> float:
        pieces = self.intervals()
        return float(sum(p.length * p.mass for p in pieces))

    # -- validation helpers --------------------------------------------------------------
    def check_common(self) -> list[Problem]:
        problems = []
        if self.segments:
            total = sum(s.length for s in self.segments)
            if self.length is not None and not math.isclose(self.length, total, rel_tol=1e-9):
                problems.append(
                    Problem("length", f"must equal the sum of the segments ({total:g} m)")
                )
        elif self.length is None:
            problems.append(Problem("length", "is required (or give segments)"))
        if problems:
            return problems
        length = self.total_length
        for name in ("point_masses", "springs"):
            for i, item in enumerate(getattr(self, name) or []):
                if item.position > length * (1 + 1e-12):
                    problems.append(
                        Problem(
                            f"{name}[{i}].position",
                            f"must lie on the member, 0 to {length:g} m (got {item.position:g})",
                        )
                    )
        return problems

    def require(self, needed: tuple[str, ...], either: tuple[str, ...]) -> list[Problem]:
        """Problems for properties given neither on the member nor on every segment."""
        pieces = self.segments or []
        problems = []
        for name in needed:
            if getattr(self, name) is None and (
                not pieces or any(getattr(p, name) is None for p in pieces)
            ):
                where = " (or on every segment)" if pieces else ""
                problems.append(Problem(name, f"is required{where}"))
        if either:

            def has(obj: Any) -> bool:
                return any(getattr(obj, n, None) is not None for n in either)

            if not has(self) and (not pieces or not all(has(p) for p in pieces)):
                problems.append(Problem(either[0], f"is required (or give {either[1]})"))
        return problems

    def check_attachments(self, masses: tuple[str, ...], springs: tuple[str, ...]) -> list[Problem]:
        """Problems for point-mass or spring keys this member does not use."""
        problems = []
        for name, allowed, keys in (
            ("point_masses", masses, ("mass", "inertia")),
            ("springs", springs, ("stiffness", "rotational_stiffness")),
        ):
            for i, item in enumerate(getattr(self, name) or []):
                for key in keys:
                    if key not in allowed and getattr(item, key):
                        problems.append(
                            Problem(
                                f"{name}[{i}].{key}",
                                f"is not used by a {self.kind} (give {' or '.join(allowed)})",
                            )
                        )
        return problems

    # -- what the analyses need (defined by each member) ---------------------------------
    def analytic_reason(self) -> str | None:
        """Why there is no closed form (None when there is one)."""
        raise NotImplementedError

    def fe_rate(self, lumped: bool) -> int:
        return self.rate

    def gyration(self) -> float | None:
        """rho I / rho A [m^2] where a mode can move without w (a Timoshenko beam), else None."""
        return None

    def oscillatory(self) -> bool:
        """Whether mode n has exactly n - 1 interior nodes (rigid-body modes counted).

        Sturm's oscillation theorem for the second-order members, with any segments, point
        masses and springs; for beams see :meth:`Beam.oscillatory`.
        """
        return True

    def fe_start(self) -> int:
        return max(8, 2 * len(self.segments or []))

    def to_mdof(self, elements: int = 100, mass_matrix: str = "consistent") -> Any:
        """The finite-element model as an :class:`aerovib.mdof.MDOF` (sparse K and M).

        The DOFs are the free ones of the mesh (w, theta per node for beams), left to right;
        the mdof modal analysis and response functions then serve the assembled model.
        """
        from ..mdof import MDOF

        model = self.fe_model(elements, mass_matrix == "lumped")
        return MDOF(mass_matrix=model.mass, stiffness_matrix=model.stiffness)

    # -- analyses as methods (thin calls) ------------------------------------------------
    def modes(self, **settings: Any) -> MemberModes:
        """Natural frequencies and mode shapes; see :func:`aerovib.continuous.modes`."""
        from .analysis import modes

        return modes(self, **settings)

    def response(self, **settings: Any) -> MemberResponse:
        """Harmonic response to a point load; see :func:`aerovib.continuous.response`."""
        from .response import response

        return response(self, **settings)

    def properties(self) -> MemberProperties:
        """Length, mass, wave speed and the lowest five natural frequencies."""
        from .analysis import modes

        method = "analytic" if self.analytic_reason() is None else "fem"
        result = modes.function(self, count=5, method=method, points=101)
        wave = getattr(self, "wave_speed", None)
        return MemberProperties(
            kind=self.kind,
            length=self.total_length,
            mass=self.total_mass(),
            wave_speed=wave() if callable(wave) else None,
            method=method,
            natural_frequencies_rad_s=result.natural_frequencies_rad_s,
            natural_frequencies_hz=result.natural_frequencies_hz,
            fundamental_frequency_hz=result.fundamental_frequency_hz,
            modes=result,
        )


def __getattr__(name: str) -> Any:
    return moved(__name__, name, {"Spring": "aerovib.continuous.member:GroundSpring"})
