r"""The straight cantilever wing: bending and torsion, assumed modes, strip theory.

Conventions (the typical section's, :mod:`aerovib.aero.section`, at every strip)::

      y = 0 (root, clamped)                                        y = L (tip)
      +-------------------------------------------------------------+  leading edge
      | - - - - - - - - - - - - - - - - - - - - - - - - - - - - - - |  elastic axis x_ea c
      | . . . . . . . . . . . . . . . . . . . . . . . . . . . . . . |  centre of gravity x_cg c
      |                                  +--------------------------+
      |                                  |        aileron           |  hinge (1 - c_a) c
      +----------------------------------+--------------------------+  trailing edge
      U ---> (chordwise)      w(y): bending deflection, down;  theta(y): twist, nose up;
                              lift per unit span up;  the aileron angle beta, trailing edge down

x_ea and x_cg are fractions of the chord c from the leading edge; at each strip the section's
nondimensional elastic axis is a = 2 x_ea - 1 (aft of mid-chord, in semichords b = c/2).

**Structure** (Rayleigh-Ritz with assumed modes; Bisplinghoff, Ashley & Halfman,
*Aeroelasticity*, 1955, chapters 7 and 9; Hodges & Pierce, *Introduction to Structural
Dynamics and Aeroelasticity*, 2nd ed., 2011, chapters 3 and 5). The deflection and twist are

.. math::

    w(y, t) = \sum_i \phi_i(y)\, q_i(t),\qquad \theta(y, t) = \sum_j \psi_j(y)\, p_j(t)

with the bending modes phi_i of the uniform clamped-free Euler-Bernoulli beam (the closed
form of :func:`aerovib.continuous.beam.beam_modes`, bounded at any mode number, scaled to
phi_i(L) = 1) and the fixed-free torsion modes psi_j = sin((2j - 1) pi y / (2L)). With
T(y) = [[phi^T, 0], [0, psi^T]], mapping the coordinates to the strip's (w, theta):

.. math::

    M = \int_0^L T^T \begin{bmatrix} m & S \\ S & I_{EA}\end{bmatrix} T\,dy,\qquad
    K = \int_0^L \begin{bmatrix} EI\,\phi''\phi''^T & 0\\ 0 & GJ\,\psi'\psi'^T\end{bmatrix}dy

(S = m d, d = (x_cg - x_ea) c: the centre of gravity aft of the elastic axis couples bending
and torsion through the inertia; I_EA = I_cg + m d^2; point masses add T^T M_p T at their
stations). Structural damping, when given, is a damping ratio on every coupled in-vacuo mode.

With ``structure = "finite_elements"`` the coordinates are instead the lowest coupled in-vacuo
modes of the bending-torsion finite-element model (:mod:`aerovib.continuous.bending_torsion`,
Hermite cubic w, quadratic theta, h^4 convergence, a node at every station and point mass),
each scaled to max(|w|/b_ref, |theta|) = 1: T(y) holds their w and theta, and the same
integrals give M and K (diagonal to round-off). The smooth assumed modes cannot follow the
kinks of a stepped wing's exact shapes and converge like 1/n there; the elements can.

**Aerodynamics** (strip theory): each strip carries the typical section's Theodorsen forces
per unit span, Q_s(k_s; a, b), at its own reduced frequency k_s = k b / b_ref, so that

.. math:: Q(k) = \int_0^L T^T\, Q_s(k\,b(y)/b_{ref};\ a(y), b(y))\, T\,dy

with the reference semichord b_ref the mean semichord. The circulatory part is scaled by
a_0 / (2 pi) (``lift_curve_slope``), and with ``tip_loss`` by sqrt(1 - (y/L)^2), the
elliptic spanwise shape of lifting-line theory, which takes the lift to zero at the tip.
All spanwise integrals are Gauss-Legendre quadrature (10 points per panel) on panels that
break at the stations and the aileron ends and are shorter than a quarter wave of the
highest mode, so they are exact to round-off for the piecewise-smooth integrands.

**Static aeroelasticity** (steady aerodynamics A0 = Q(0); H&P chapter 3): divergence where
det(K - q A0) = 0, for the uniform wing the closed form

.. math:: q_D = \frac{\pi^2\,GJ}{4\,e\,c\,a_0\,L^2},\qquad e = (x_{ea} - 1/4)\,c

(the first torsion mode is then the exact divergence shape); aileron reversal where the
rolling moment about the root of the lift due to a rigid aileron deflection vanishes, a
generalized eigenvalue of the bordered pencil as in :mod:`aerovib.aero.static`. With finite
elements both use every DOF of the mesh, not the truncated modes (:class:`StaticModel`:
sparse beyond :data:`STATIC_DENSE` DOFs, ARPACK on K^-1 A0 and a sparse LU per q).

**Flutter**: the one flutter solver, :func:`aerovib.aero.flutter.solve_flutter`, on M, K and
Q(k); the same Ritz basis with fewer modes (assumed: 1+1, 2+2, ...; FE: the lowest 2, 3, ...)
gives the convergence of the flutter speed.
"""

from __future__ import annotations

import abc
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, fields
from functools import cached_property
from typing import Annotated, Any, Literal

import numpy as np
import pydantic
import scipy.linalg
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from pydantic import BeforeValidator, Field

from ..continuous.bending_torsion import (
    BendingTorsionModel,
    PointInertia,
    bending_torsion_model,
    mesh_nodes,
)
from ..errors import ModelError, Problem
from ..results import Result, new_axes, value
from ..schema import CONFIG, analysis, system
from ..units import quantity
from .flutter import (
    Aerodynamics,
    AeroelasticSystem,
    FlutterResult,
    flutter_point,
    k_grid,
    solve_flutter,
)
from .section import (
    StructuralDamping,
    aerodynamic_terms,
    flutter_setting_problems,
    with_structural_damping,
)
from .theodorsen import FlapGeometry, theodorsen

__all__ = [
    "PointMass",
    "Stations",
    "Wing",
    "WingDivergenceResult",
    "WingFlutterResult",
    "WingProperties",
    "WingReversalResult",
    "wing_divergence",
    "wing_flutter",
    "wing_reversal",
]

GAUSS_POINTS = 10
"""Gauss-Legendre points per spanwise panel."""

ACCURACY = 1e-6
"""Default relative accuracy of the flutter and divergence results (``accuracy``)."""

CONVENTIONS = (
    "y from the root (0) to the tip (L); w bending deflection down, theta twist nose up, "
    "lift up, aileron angle trailing edge down; x_ea, x_cg fractions of chord from the "
    "leading edge"
)

SPANWISE = (
    "chord",
    "mass_per_length",
    "inertia_per_length",
    "inertia_per_length_cg",
    "bending_stiffness",
    "torsional_stiffness",
    "elastic_axis",
    "center_of_gravity",
    "lift_curve_slope",
)
Fraction = Annotated[float, Field(ge=0, le=1)]


def _nested(cls: type) -> type:
    return pydantic.dataclasses.dataclass(cls, frozen=True, kw_only=True, config=CONFIG)


def _mode_counts(value: Any) -> Any:
    """``modes``: [bending, torsion] assumed modes (1 to 40 each), or one integer, the coupled
    finite-element modes kept (1 to 60)."""
    rule = "must be [bending, torsion] (1 to 40 each) or a number of FE modes (1 to 60)"
    if value is None:
        return None
    if isinstance(value, int) and not isinstance(value, bool) and 1 <= value <= 60:
        return value
    if (
        isinstance(value, list | tuple)
        and len(value) == 2
        and all(isinstance(v, int) and not isinstance(v, bool) and 1 <= v <= 40 for v in value)
    ):
        return tuple(value)
    raise ModelError([Problem("", f"{rule} (got {value!r})")])


@_nested
class Stations:
    """Spanwise stations: properties that vary along the span.

    Parameters
    ----------
    position : list of float
        Fractions of the semispan, increasing from 0; ``linear``: the last is 1.
    interpolation : {"linear", "step"}
        ``linear`` between stations, or ``step``: each station's value holds up to the next
        station (the last one's to the tip).
    chord, mass_per_length, inertia_per_length, inertia_per_length_cg : list
        One value per station, in the units of the wing's key of the same name; a key left
        out takes the wing's uniform value.
    bending_stiffness, torsional_stiffness, elastic_axis, center_of_gravity : list
        Likewise.
    lift_curve_slope : list
        Likewise.
    """

    position: list[Fraction]
    interpolation: Literal["linear", "step"] = "linear"
    chord: list[quantity("length", "positive")] | None = None
    mass_per_length: list[quantity("mass_per_length", "positive")] | None = None
    inertia_per_length: list[quantity("mass_length", "positive")] | None = None
    inertia_per_length_cg: list[quantity("mass_length", "positive")] | None = None
    bending_stiffness: list[quantity("flexural_rigidity", "positive")] | None = None
    torsional_stiffness: list[quantity("flexural_rigidity", "positive")] | None = None
    elastic_axis: list[Fraction] | None = None
    center_of_gravity: list[Fraction] | None = None
    lift_curve_slope: list[quantity("dimensionless", "positive")] | None = None

    def __post_init__(self) -> None:
        problems = []
        p = np.asarray(self.position, dtype=float)
        if p.size < 2 or np.any(np.diff(p) <= 0) or p[0] != 0:
            problems.append(
                Problem("position", "must be at least two increasing fractions starting at 0")
            )
        elif self.interpolation == "linear" and p[-1] != 1:
            problems.append(Problem("position", "must end at 1 (the tip) with linear stations"))
        elif self.interpolation == "step" and p[-1] >= 1:
            problems.append(Problem("position", "step stations start segments: all below 1"))
        for key in SPANWISE:
            values = getattr(self, key)
            if values is not None and len(values) != p.size:
                problems.append(
                    Problem(key, f"must have one value per station ({p.size}, got {len(values)})")
                )
        if problems:
            raise ModelError(problems)

    def sample(self, key: str, xi: np.ndarray) -> np.ndarray | None:
        """The property ``key`` at span fractions xi (None when the stations do not give it)."""
        values = getattr(self, key)
        if values is None:
            return None
        p, v = np.asarray(self.position), np.asarray(values, dtype=float)
        if self.interpolation == "linear":
            return np.interp(xi, p, v)
        return v[np.clip(np.searchsorted(p, xi, side="right") - 1, 0, p.size - 1)]


@_nested
class PointMass:
    """A point mass on the wing: a tip store, an engine, a balance weight.

    Parameters
    ----------
    position : float
        Span fraction (0 root, 1 tip).
    mass : float or str [kg]
    inertia : float or str [kg m^2]
        Pitch inertia about its own centre of gravity (default 0).
    offset : float or str [m]
        Chordwise distance of its centre of gravity aft of the elastic axis (negative:
        ahead of it; default 0).
    """

    position: Fraction
    mass: quantity("mass", "positive")
    inertia: quantity("inertia", "nonnegative") = 0.0
    offset: quantity("length") = 0.0


@system
class Wing:
    """A straight cantilever wing in bending and torsion, with strip-theory aerodynamics.

    Parameters
    ----------
    semispan : float or str [m]
        L, root (clamped) to tip.
    chord : float or str [m]
        c (or spanwise ``stations``).
    mass_per_length : float or str [kg/m]
        m per unit span.
    inertia_per_length : float or str [kg m]
        Mass moment of inertia per unit span about the elastic axis, I_EA (kg m^2 / m).
    inertia_per_length_cg : float or str [kg m]
        ... or about the centre of gravity, I_cg (then I_EA = I_cg + m d^2).
    bending_stiffness : float or str [N m^2]
        EI (out-of-plane bending).
    torsional_stiffness : float or str [N m^2]
        GJ.
    elastic_axis : float
        x_ea, fraction of chord from the leading edge.
    center_of_gravity : float
        x_cg, fraction of chord from the leading edge.
    air_density : float or str [kg/m^3]
        rho (default sea level, 1.225 kg/m^3).
    lift_curve_slope : float
        a_0 [1/rad] of the strips (default 2 pi, thin-airfoil theory).
    tip_loss : bool
        Scale the circulatory lift by sqrt(1 - (y/L)^2) (elliptic loading, zero at the tip).
    structure : {"assumed_modes", "finite_elements"}
        Structural coordinates: uncoupled assumed modes (the uniform clamped-free beam and
        shaft modes, Rayleigh-Ritz), or the lowest coupled in-vacuo modes of a bending-torsion
        finite-element model (:mod:`aerovib.continuous.bending_torsion`, h^4 convergence; the
        choice for stepped wings and point masses).
    modes : list of two int, or int
        Assumed modes [bending, torsion] (default [4, 3]); with finite elements the number of
        coupled modes kept (default 6).
    elements : int
        Finite elements along the span (default 40; a node at every station and point mass).
    damping_ratio : float
        Structural damping ratio of every coupled in-vacuo mode (default 0).
    aileron_start, aileron_end : float
        Span fractions where a part-span aileron (trailing-edge flap) begins and ends.
    aileron_chord : float
        Aileron chord as a fraction of the chord (hinge at 1 - aileron_chord from the LE).
    point_masses : list of tables, optional
        Tip stores and other point masses (see :class:`PointMass`).
    stations : table, optional
        Spanwise variation: ``position`` (span fractions) and lists of any of the keys above
        (see :class:`Stations`).

    Examples
    --------
    The uniform wing's divergence, q_D = pi^2 GJ / (4 e c a0 L^2):

    >>> w = Wing(semispan=6.096, chord=1.8288, mass_per_length=35.71, inertia_per_length=8.64,
    ...          bending_stiffness=9.77e6, torsional_stiffness=0.987e6, elastic_axis=0.33,
    ...          center_of_gravity=0.43)
    >>> q_d = math.pi**2 * 0.987e6 / (4 * 0.08 * 1.8288**2 * 2 * math.pi * 6.096**2)
    >>> bool(abs(w.properties().divergence_dynamic_pressure / q_d - 1) < 1e-12)
    True
    """

    kind = "wing"

    semispan: quantity("length", "positive")
    chord: quantity("length", "positive") | None = None
    mass_per_length: quantity("mass_per_length", "positive") | None = None
    inertia_per_length: quantity("mass_length", "positive") | None = None
    inertia_per_length_cg: quantity("mass_length", "positive") | None = None
    bending_stiffness: quantity("flexural_rigidity", "positive") | None = None
    torsional_stiffness: quantity("flexural_rigidity", "positive") | None = None
    elastic_axis: Fraction | None = None
    center_of_gravity: Fraction | None = None
    air_density: quantity("density", "positive") = 1.225
    lift_curve_slope: quantity("dimensionless", "positive") = 2 * math.pi
    tip_loss: bool = False
    structure: Literal["assumed_modes", "finite_elements"] = "assumed_modes"
    modes: Annotated[tuple[int, int] | int | None, BeforeValidator(_mode_counts)] = None
    elements: Annotated[int, Field(ge=2, le=2000)] | None = None
    damping_ratio: quantity("dimensionless", "nonnegative") = 0.0
    aileron_start: Fraction | None = None
    aileron_end: Fraction | None = None
    aileron_chord: Annotated[float, Field(gt=0, lt=1)] | None = None
    point_masses: list[PointMass] | None = None
    stations: Stations | None = None

    def __post_init__(self) -> None:
        problems = []
        st = self.stations
        for key in SPANWISE:
            here = getattr(self, key) is not None and not (
                key == "lift_curve_slope" and self.lift_curve_slope == 2 * math.pi
            )
            there = st is not None and getattr(st, key) is not None
            if here and there:
                problems.append(Problem(key, "give it uniform or in stations, not both"))
        for key in ("chord", "mass_per_length", "bending_stiffness", "torsional_stiffness"):
            if getattr(self, key) is None and (st is None or getattr(st, key) is None):
                problems.append(Problem(key, "is required (uniform or in stations)"))
        for key in ("elastic_axis", "center_of_gravity"):
            if getattr(self, key) is None and (st is None or getattr(st, key) is None):
                problems.append(Problem(key, "is required (fraction of chord from the LE)"))
        given = [
            k
            for k in ("inertia_per_length", "inertia_per_length_cg")
            if getattr(self, k) is not None or (st is not None and getattr(st, k) is not None)
        ]
        if not given:
            problems.append(Problem("inertia_per_length", "is required (or inertia_per_length_cg)"))
        elif len(given) == 2:
            problems.append(
                Problem("inertia_per_length_cg", "give inertia_per_length or this, not both")
            )
        if self.finite_elements and isinstance(self.modes, tuple):
            problems.append(
                Problem("modes", "with finite_elements give the number of coupled modes (an int)")
            )
        if not self.finite_elements and isinstance(self.modes, int):
            problems.append(
                Problem("modes", "with assumed_modes give [bending, torsion] (two integers)")
            )
        if not self.finite_elements and self.elements is not None:
            problems.append(Problem("elements", "needs structure = 'finite_elements'"))
        ail = [self.aileron_start, self.aileron_end, self.aileron_chord]
        if any(v is not None for v in ail) and any(v is None for v in ail):
            missing = [
                k
                for k, v in zip(("aileron_start", "aileron_end", "aileron_chord"), ail, strict=True)
                if v is None
            ]
            problems.append(Problem(missing[0], "is required with the other aileron keys"))
        elif self.aileron_start is not None and self.aileron_end <= self.aileron_start:
            problems.append(
                Problem("aileron_end", f"must exceed aileron_start ({self.aileron_start:g})")
            )
        if self.finite_elements and not problems and self.n > 4 * self.mesh_elements:
            problems.append(
                Problem("modes", f"must not exceed the model's {4 * self.mesh_elements} DOFs")
            )
        if not problems:
            xi, _ = self._quadrature
            if np.any(self.section(xi * self.semispan)["inertia_cg"] <= 0):
                problems.append(
                    Problem(
                        given[0],
                        "must exceed m d^2 (a positive inertia about the centre of gravity)",
                    )
                )
        if problems:
            raise ModelError(problems)

    # -- the wing sampled along the span ------------------------------------------------
    def _spanwise(self, key: str, xi: np.ndarray) -> np.ndarray | None:
        if self.stations is not None:
            sampled = self.stations.sample(key, xi)
            if sampled is not None:
                return sampled
        v = getattr(self, key)
        return None if v is None else np.full(xi.shape, float(v))

    @property
    def uniform(self) -> bool:
        """No stations (constant properties along the span)."""
        return self.stations is None

    @property
    def has_aileron(self) -> bool:
        return self.aileron_start is not None

    @property
    def finite_elements(self) -> bool:
        """Structural modes from finite elements (else assumed modes)."""
        return self.structure == "finite_elements"

    @property
    def n(self) -> int:
        """Number of structural coordinates."""
        if self.finite_elements:
            return int(self.modes or FE_MODES)
        return sum(self.modes or ASSUMED_MODES)

    @property
    def bending_modes(self) -> int:
        """Assumed bending modes, or the coupled FE modes named bending."""
        if self.finite_elements:
            return _count(self.mode_names(), "bending")
        return (self.modes or ASSUMED_MODES)[0]

    @property
    def torsion_modes(self) -> int:
        """Assumed torsion modes, or the coupled FE modes named torsion."""
        if self.finite_elements:
            return _count(self.mode_names(), "torsion")
        return (self.modes or ASSUMED_MODES)[1]

    @property
    def mesh_elements(self) -> int | None:
        """Finite elements along the span (None with assumed modes)."""
        return (self.elements or FE_ELEMENTS) if self.finite_elements else None

    def _breaks(self) -> np.ndarray:
        """Span fractions where the structure has a node: ends, stations, point masses."""
        breaks = [np.array([0.0, 1.0])]
        if self.stations is not None:
            breaks.append(np.asarray(self.stations.position, dtype=float))
        if self.point_masses:
            breaks.append(np.array([p.position for p in self.point_masses]))
        return np.unique(np.concatenate(breaks))

    @cached_property
    def nodes(self) -> np.ndarray | None:
        """Finite-element nodes as span fractions (None with assumed modes)."""
        if not self.finite_elements:
            return None
        return mesh_nodes(self._breaks(), self.mesh_elements)

    def _edges(self) -> np.ndarray:
        """Panel edges (span fractions): stations, aileron ends, point masses, element ends,
        and a quarter wave of the highest assumed mode apart."""
        if self.finite_elements:
            edges = [self.nodes]
        else:
            panels = max(8, 2 * (max(self.modes or ASSUMED_MODES) + 1))
            edges = [np.linspace(0.0, 1.0, panels + 1), self._breaks()]
        if self.has_aileron:
            edges.append(np.array([self.aileron_start, self.aileron_end]))
        if self.tip_loss:  # sqrt(1 - xi^2) at the tip: panels halving towards it
            edges.append(1.0 - 2.0 ** -np.arange(3.0, 40.0))
        e = np.unique(np.concatenate(edges))
        return e[np.concatenate([[True], np.diff(e) > 1e-12])]

    @cached_property
    def _quadrature(self) -> tuple[np.ndarray, np.ndarray]:
        """Span fractions and weights [m] of the spanwise Gauss-Legendre quadrature."""
        x, w = np.polynomial.legendre.leggauss(GAUSS_POINTS)
        edges = self._edges()
        half = np.diff(edges)[:, None] / 2
        xi = (edges[:-1, None] + half * (x[None, :] + 1)).ravel()
        return xi, (half * w[None, :]).ravel() * self.semispan

    def section(self, y: np.ndarray) -> dict[str, np.ndarray]:
        """The section properties at positions y [m]: chord, mass, static moment S = m d,
        inertia about the elastic axis and the centre of gravity, EI, GJ, x_ea, a."""
        xi = np.asarray(y, dtype=float) / self.semispan
        chord = self._spanwise("chord", xi)
        m = self._spanwise("mass_per_length", xi)
        x_ea = self._spanwise("elastic_axis", xi)
        d = (self._spanwise("center_of_gravity", xi) - x_ea) * chord
        i_ea = self._spanwise("inertia_per_length", xi)
        if i_ea is None:
            i_cg = self._spanwise("inertia_per_length_cg", xi)
            i_ea = i_cg + m * d * d
        else:
            i_cg = i_ea - m * d * d
        return {
            "chord": chord,
            "mass": m,
            "static_moment": m * d,
            "inertia": i_ea,
            "inertia_cg": i_cg,
            "bending_stiffness": self._spanwise("bending_stiffness", xi),
            "torsional_stiffness": self._spanwise("torsional_stiffness", xi),
            "elastic_axis": x_ea,
        }

    @property
    def reference_semichord(self) -> float:
        """b_ref, the mean semichord [m]: the length of k = omega b_ref / U."""
        xi, weight = self._quadrature
        return float(weight @ self._spanwise("chord", xi) / (2 * self.semispan))

    @cached_property
    def basis(self) -> Basis:
        """The structural coordinates: assumed modes, or coupled finite-element modes."""
        if not self.finite_elements:
            return AssumedModes(self.semispan, *(self.modes or ASSUMED_MODES))
        L = self.semispan
        inertias = [
            PointInertia(p.position * L, p.mass, p.inertia, p.offset)
            for p in self.point_masses or ()
        ]
        model = bending_torsion_model(self.nodes * L, self.section, inertias)
        return FiniteElementModes.build(model, self.n, self.reference_semichord)

    @cached_property
    def strips(self) -> WingStrips:
        """The properties and structural shapes at the Gauss points of the spanwise quadrature."""
        return self._strips_at(*self._quadrature)

    def _strips_at(
        self, xi: np.ndarray, weight: np.ndarray, basis: Basis | None = None
    ) -> WingStrips:
        y = xi * self.semispan
        p = self.section(y)
        slope = self._spanwise("lift_curve_slope", xi) / (2 * math.pi)
        if self.tip_loss:
            slope = slope * np.sqrt(np.clip(1.0 - xi * xi, 0.0, None))
        aileron = np.zeros(xi.shape, bool)
        if self.has_aileron:
            aileron = (xi >= self.aileron_start) & (xi <= self.aileron_end)
        w, w2, theta, theta1 = (basis or self.basis).fields(y)
        return WingStrips(
            y=y,
            weight=weight,
            chord=p["chord"],
            a=2 * p["elastic_axis"] - 1,
            elastic_axis=p["elastic_axis"],
            mass=p["mass"],
            static_moment=p["static_moment"],
            inertia=p["inertia"],
            inertia_cg=p["inertia_cg"],
            ei=p["bending_stiffness"],
            gj=p["torsional_stiffness"],
            lift_scale=slope,
            aileron=aileron,
            w=w,
            w2=w2,
            theta=theta,
            theta1=theta1,
        )

    @property
    def hinge(self) -> float | None:
        """Aileron hinge aft of mid-chord, in semichords: 1 - 2 aileron_chord."""
        return 1.0 - 2.0 * self.aileron_chord if self.has_aileron else None

    # -- structural matrices -------------------------------------------------------------
    @cached_property
    def mass_matrix(self) -> np.ndarray:
        """M = int T^T [[m, S], [S, I_EA]] T dy plus the point masses (module docstring)."""
        s = self.strips
        sm = (s.w * (s.weight * s.static_moment)[:, None]).T @ s.theta
        mat = (
            (s.w * (s.weight * s.mass)[:, None]).T @ s.w
            + sm
            + sm.T
            + (s.theta * (s.weight * s.inertia)[:, None]).T @ s.theta
        )
        for p in self.point_masses or ():
            w, _, t, _ = self.basis.fields(np.array([p.position * self.semispan]))
            w, t = w[0], t[0]
            mat += p.mass * np.outer(w, w) + p.mass * p.offset * (np.outer(w, t) + np.outer(t, w))
            mat += (p.inertia + p.mass * p.offset**2) * np.outer(t, t)
        return mat

    @cached_property
    def stiffness_matrix(self) -> np.ndarray:
        """K = int (EI w''^T w'' + GJ theta'^T theta') dy."""
        return _stiffness(self.strips)

    @cached_property
    def _vacuum(self) -> tuple[np.ndarray, np.ndarray]:
        w2, phi = scipy.linalg.eigh(self.stiffness_matrix, self.mass_matrix)
        return np.sqrt(np.clip(w2, 0.0, None)), phi

    @property
    def damping_matrix(self) -> np.ndarray:
        return _modal_damping(self.mass_matrix, *self._vacuum, self.damping_ratio)

    @property
    def coordinates(self) -> tuple[str, ...]:
        return self.basis.coordinates

    @property
    def scales(self) -> np.ndarray:
        """Typical sizes: assumed tip deflections in reference semichords, twists in radians;
        1 for the FE modes (each scaled to max(|w|/b_ref, |theta|) = 1)."""
        return self.basis.scales(self.reference_semichord)

    def strain_energies(self, phi: np.ndarray, columns: np.ndarray | None = None) -> tuple:
        """Bending and torsion strain energies (x2) of the coordinate vectors phi (n', m) on
        the coordinates ``columns`` (default all): int EI w''^2 and int GJ theta'^2."""
        s = self.strips
        cols = slice(None) if columns is None else columns
        bend = (s.w2[:, cols] @ phi) ** 2
        twist = (s.theta1[:, cols] @ phi) ** 2
        return (s.weight * s.ei) @ bend, (s.weight * s.gj) @ twist

    def mode_names(self) -> list[str]:
        """Each coupled in-vacuo mode named by its larger strain energy, bending or torsion."""
        return _mode_names(*self.strain_energies(self._vacuum[1]))

    @property
    def reference_frequency(self) -> float:
        """omega_ref [rad/s]: the lowest coupled mode with more torsion than bending energy."""
        return _reference_frequency(self._vacuum[0], self.mode_names())

    def disturbance(self, displacement: float, angle: float) -> np.ndarray:
        """Coordinates of a tip deflection in the first bending shape plus a tip twist in the
        first torsion shape (assumed modes: coordinates w_1 and theta_1; FE: the lowest
        coupled modes named bending and torsion, scaled by their tip values)."""
        x = np.zeros(self.n)
        if not self.finite_elements:
            x[0], x[self.bending_modes] = displacement, angle
            return x
        w, _, t, _ = self.basis.fields(np.array([self.semispan]))
        names = _mode_names(*self.strain_energies(np.eye(self.n)))  # each FE coordinate's
        for kind, size, tip in (("bending", displacement, w[0]), ("torsion", angle, t[0])):
            j = next((i for i, name in enumerate(names) if name.startswith(kind)), None)
            if size and j is not None:
                x[j] += size / tip[j]
        return x

    # -- aerodynamics ----------------------------------------------------------------------
    @cached_property
    def _strip_terms(self) -> tuple[np.ndarray, ...]:
        """Each strip's Theodorsen terms (:func:`strip_terms`), for the modal and static models."""
        return strip_terms(self.strips, self.hinge)

    @cached_property
    def _aero(self) -> StripAerodynamics:
        return StripAerodynamics.build(self.strips, self.reference_semichord, self._strip_terms)

    def aerodynamics(
        self,
        model: Literal["steady", "quasi_steady", "unsteady"] = "unsteady",
        *,
        apparent_mass: bool = True,
        theodorsen_function: Literal["exact", "rt_jones", "wp_jones"] = "exact",
        control: bool = False,
    ) -> Aerodynamics:
        """Q(k) on the assumed-mode coordinates (``control``: plus the aileron column)."""
        return self._aero.aerodynamics(model, apparent_mass, theodorsen_function, control)

    def aeroelastic_system(self, **aerodynamics: Any) -> AeroelasticSystem:
        """The wing for :func:`aerovib.aero.flutter.solve_flutter`."""
        return AeroelasticSystem(
            mass=self.mass_matrix,
            stiffness=self.stiffness_matrix,
            damping=self.damping_matrix,
            aerodynamics=self.aerodynamics(**aerodynamics),
            semichord=self.reference_semichord,
            air_density=self.air_density,
            coordinates=self.coordinates,
            scales=self.scales,
            reference_frequency=self.reference_frequency,
            mode_names=tuple(self.mode_names()),
        )

    def gust_force(self, k: np.ndarray, sears: str = "exact") -> np.ndarray:
        """Generalized gust forces per unit dynamic pressure and unit w_g / U, (m, n).

        Each strip's lift is its circulatory lift vector r (2 pi c, acting at the quarter
        chord) times the Sears function, phase at its leading edge: a gust front parallel to
        the (straight, unswept) leading edge.
        """
        return self._aero.gust(np.asarray(k, dtype=float), sears)

    def buffet_force(self, center_of_pressure: float = 0.5) -> np.ndarray:
        """Generalized forces of a unit pressure (1 Pa) on the whole wing, acting at
        ``center_of_pressure`` (fraction of chord from the LE): lift c per unit span, up."""
        s = self.strips
        arm = (s.elastic_axis - center_of_pressure) * s.chord  # M_EA = L (x_ea - x_cp)
        f = np.stack([-s.chord, s.chord * arm], axis=1)  # (-L, M_EA) per unit pressure
        return np.einsum("g,gan,ga->n", s.weight, self._aero.t2, f)

    def outputs(self, position: float | None = None) -> dict[str, tuple[np.ndarray, str]]:
        """Rows c with output = c . x: tip (or ``position``) deflection and twist, and the
        root bending moment EI w''(0) and torque GJ theta'(0) (mode-displacement method)."""
        L = self.semispan
        y = np.array([L if position is None else position * L])
        root = self._strips_at(np.zeros(1), np.zeros(1))
        tip = self._strips_at(y / L, np.zeros(1))
        return {
            "tip_displacement": (tip.w[0], "m"),
            "tip_twist": (tip.theta[0], "rad"),
            "root_moment": (root.ei[0] * root.w2[0], "N m"),
            "root_torque": (root.gj[0] * root.theta1[0], "N m"),
        }

    def shapes(self, x: np.ndarray, y: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
        """Deflection w(y) [m] and twist theta(y) [rad] of coordinate vectors x (..., n)."""
        y = np.linspace(0.0, self.semispan, 41) if y is None else np.asarray(y, dtype=float)
        w, _, theta, _ = self.basis.fields(y)
        x = np.asarray(x)
        return x @ w.T, x @ theta.T

    # -- static aeroelasticity ---------------------------------------------------------------
    def steady(self) -> dict[str, np.ndarray]:
        """Steady pieces on the modal coordinates: A0 (n, n+1), lift and rolling-moment rows."""
        return self._aero.steady()

    @cached_property
    def static(self) -> StaticModel:
        """The model of the static analyses (divergence, reversal): the assumed modes, or with
        finite elements every DOF of the mesh (sparse), so that no modal truncation enters."""
        if self.finite_elements:
            return self._fe_static()
        s, aero, n = self.strips, self._aero, self.n
        steady = aero.steady()
        return StaticModel(
            stiffness=self.stiffness_matrix,
            a0=steady["a0"][:, :n],
            a0_aileron=steady["a0"][:, n],
            lift=steady["lift"],
            roll=steady["roll"],
            forces_per_angle=np.einsum("g,gan,ga->n", s.weight, aero.t2, _pitch_column(s)),
            tip_twist=self.basis.fields(np.array([self.semispan]))[2][0],
            twist=lambda x, y: np.asarray(x) @ self.basis.fields(y)[2].T,
        )

    @cached_property
    def _fe_projection(self) -> tuple[sp.csr_array, Callable[[np.ndarray], sp.csr_array]]:
        """T (2G x N), the sparse interpolation of (w, theta) at the strips on the free DOFs
        of the mesh, and ``blocks(values)``: the block-diagonal (2G x 2G) of the strips'
        2 x 2 matrices ``values`` (G, 2, 2)."""
        model = self.basis.model
        y = self.strips.y
        dofs, (w, _, t, _) = model.local(y)
        g = y.size
        cols = np.concatenate([dofs, dofs], axis=1) - 3  # free DOFs (the root's are < 0)
        rows = np.repeat(np.stack([2 * np.arange(g), 2 * np.arange(g) + 1], axis=1), 7, axis=1)
        vals = np.concatenate([w, t], axis=1)
        keep = cols >= 0
        T = sp.csr_array((vals[keep], (rows[keep], cols[keep])), shape=(2 * g, model.dofs - 3))
        i = 2 * np.arange(g)[:, None, None] + np.arange(2)[None, :, None]
        j = 2 * np.arange(g)[:, None, None] + np.arange(2)[None, None, :]
        i, j = (x.ravel() for x in np.broadcast_arrays(i, j))

        def blocks(values: np.ndarray) -> sp.csr_array:
            return sp.csr_array((values.ravel(), (i, j)), shape=(2 * g,) * 2)

        return T, blocks

    def full_system(
        self,
        structural_damping: float | list[float] = 0.0,
        *,
        model: Literal["steady", "quasi_steady", "unsteady"] = "unsteady",
        apparent_mass: bool = True,
        theodorsen_function: Literal["exact", "rt_jones", "wp_jones"] = "exact",
    ) -> AeroelasticSystem:
        """The finite-element wing on every free DOF of its mesh, sparse, with the strips
        Q(k) = T^T blockdiag(w_g Q_g(k b_g / b_ref)) T (no aileron; the options of
        :meth:`aerodynamics`): for :func:`aerovib.aero.flutter.flutter_point`, free of modal
        truncation. The damping (``damping_ratio``, and ``structural_damping`` given per
        mode) acts on the kept coupled modes as in the modal model; one structural_damping
        g gives G = g K."""
        fe, basis = self.basis.model, self.basis
        T, blocks = self._fe_projection
        weight = self.strips.weight[:, None, None]
        aero = {
            "model": model,
            "apparent_mass": apparent_mass,
            "theodorsen_function": theodorsen_function,
        }

        def matrix(k: np.ndarray) -> list:
            strips = self.strip_matrices(k, **aero)
            return [(T.T @ blocks(q * weight) @ T).tocsr() for q in strips]

        vectors = basis.vectors[3:]  # (N, n) on the free DOFs
        w, phi = self._vacuum
        mv = fe.mass @ (vectors @ phi)  # M V phi, phi mass-normalized on the modes
        damping = None
        if self.damping_ratio:
            damping = sp.csr_array((mv * (2 * self.damping_ratio * w)) @ mv.T)
        g = np.atleast_1d(np.asarray(structural_damping, dtype=float))
        hysteretic = None
        if g.size == 1 and g[0]:
            hysteretic = g[0] * fe.stiffness
        elif g.size > 1 and np.any(g):
            hysteretic = sp.csr_array((mv * (g * w * w)) @ mv.T)
        return AeroelasticSystem(
            mass=fe.mass,
            stiffness=fe.stiffness,
            aerodynamics=Aerodynamics(matrix, None, "strips on every DOF"),
            semichord=self.reference_semichord,
            air_density=self.air_density,
            damping=damping,
            hysteretic=hysteretic,
        )

    def strip_matrices(
        self,
        k: np.ndarray,
        model: Literal["steady", "quasi_steady", "unsteady"] = "unsteady",
        apparent_mass: bool = True,
        theodorsen_function: Literal["exact", "rt_jones", "wp_jones"] = "exact",
    ) -> np.ndarray:
        """Each strip's Q_s (per unit q and unit span) on its (w, theta) at reduced
        frequencies k (of b_ref), (m, G, 2, 2): N0 + ik_s N1 - k_s^2 N2 + C(k_s)
        (r w0^T + ik_s r w1^T), k_s = k b / b_ref (the strips of :meth:`aerodynamics`)."""
        n0, n1, n2, r, w0, w1 = self._strip_terms
        n0, n1, n2, w0, w1 = n0[..., :2], n1[..., :2], n2[..., :2], w0[:, :2], w1[:, :2]
        if model == "steady":
            n1, n2, w1 = 0 * n1, 0 * n2, 0 * w1
        if not apparent_mass:
            n2 = 0 * n2
        beta = self.strips.chord / 2 / self.reference_semichord
        keys, group = np.unique(np.round(beta, 12), return_inverse=True)
        k = np.atleast_1d(np.asarray(k, dtype=float))
        ks = k[:, None] * beta[None, :]  # (m, G)
        c = np.ones((k.size, keys.size), complex)
        if model == "unsteady":
            c = theodorsen(k[:, None] * keys[None, :], theodorsen_function)
        c = c[:, group][:, :, None, None]
        kk = ks[:, :, None, None]
        q = n0 + 1j * kk * n1 - kk**2 * n2
        return q + c * (r[None, :, :, None] * (w0 + 1j * ks[:, :, None] * w1)[:, :, None, :])

    def gust_strips(self, k: np.ndarray, sears: str = "exact") -> np.ndarray:
        """Each strip's gust forces on its (w, theta) per unit q and unit w_g / U, (m, G, 2):
        the circulatory lift vector r times the Sears function at the strip's own k, phase at
        its leading edge (the strips of :meth:`gust_force`)."""
        from .gust import sears_function

        _, _, _, r, _, _ = self._strip_terms
        beta = self.strips.chord / 2 / self.reference_semichord
        k = np.atleast_1d(np.asarray(k, dtype=float))
        s = sears_function(k[:, None] * beta[None, :], sears, reference="leading_edge")
        return s[:, :, None] * r[None]

    def buffet_strips(self, center_of_pressure: float = 0.5) -> np.ndarray:
        """Each strip's forces on its (w, theta) per unit pressure (G, 2): (-c, c (x_ea -
        x_cp) c), the strips of :meth:`buffet_force`."""
        s = self.strips
        arm = (s.elastic_axis - center_of_pressure) * s.chord
        return np.stack([-s.chord, s.chord * arm], axis=1)

    def root_loads(
        self,
        omega: np.ndarray,
        x: np.ndarray,
        q: float,
        aero: np.ndarray,
        applied: np.ndarray,
    ) -> dict[str, np.ndarray]:
        """Root shear, bending moment and torque by force summation (harmonic motion).

        At each frequency omega (m,) with coordinates x (m, n), every strip carries the
        D'Alembert inertia omega^2 [[m, S], [S, I_EA]] (w, theta), the motion's aerodynamic
        forces q Q_s (w, theta) (``aero``: :meth:`strip_matrices`, (m, G, 2, 2)) and the
        ``applied`` forces (m, G, 2), per unit span on (w, theta); the point masses their
        inertia. With f_w the load on w (down) and t the torque (nose up), equilibrium of
        the wing outboard of the root (the tip free) gives

        V(0) = int f_w dy,  M(0) = EI w''(0) = int y f_w dy,  T(0) = GJ theta'(0) = int t dy

        (the force-summation method: Bisplinghoff, Ashley & Halfman, *Aeroelasticity*, 1955;
        Wright & Cooper, *Introduction to Aircraft Aeroelasticity and Loads*, 2nd ed., 2015,
        on internal loads): the loads converge as fast as the displacements, where EI w''
        and GJ theta' of the modes converge like 1/n.
        """
        s = self.strips
        w = x @ s.w.T  # (m, G)
        t = x @ s.theta.T
        motion = np.stack([w, t], axis=-1)
        w2 = (np.asarray(omega, dtype=float) ** 2)[:, None]
        inertia = np.stack(
            [w2 * (s.mass * w + s.static_moment * t), w2 * (s.static_moment * w + s.inertia * t)],
            axis=-1,
        )
        total = inertia + q * np.einsum("mgab,mgb->mga", aero, motion) + applied
        shear = total[..., 0] @ s.weight
        moment = total[..., 0] @ (s.weight * s.y)
        torque = total[..., 1] @ s.weight
        for p in self.point_masses or ():
            y = np.array([p.position * self.semispan])
            pw, _, pt, _ = self.basis.fields(y)
            wp, tp = x @ pw[0], x @ pt[0]
            force = w2[:, 0] * p.mass * (wp + p.offset * tp)
            shear = shear + force
            moment = moment + y[0] * force
            torque = torque + w2[:, 0] * (
                p.mass * p.offset * wp + (p.inertia + p.mass * p.offset**2) * tp
            )
        return {"root_shear": shear, "root_moment": moment, "root_torque": torque}

    def _fe_static(self) -> StaticModel:
        """Strip theory on every free DOF: A0 = T^T blockdiag(w_g A0_g) T with T (2G x N) the
        sparse interpolation of (w, theta) at the strips."""
        model = self.basis.model
        s = self.strips
        y, weight = s.y, s.weight
        T, blocks = self._fe_projection
        n0, _, _, r, w0, _ = self._strip_terms
        a0 = (n0 + r[:, :, None] * w0[:, None, :]) * weight[:, None, None]  # (G, 2, 3)
        blocks = blocks(a0[:, :, :2])
        lift = -a0[:, 0, :]  # per strip, on (w, theta, beta), weighted

        def row(values: np.ndarray) -> np.ndarray:  # (G, 3) -> [x, beta] row
            return np.append(T.T @ values[:, :2].ravel(), values[:, 2].sum())

        tip_dofs, (_, _, tip, _) = model.local(np.array([self.semispan]))
        tip_twist = np.zeros(model.dofs)
        np.add.at(tip_twist, tip_dofs[0], tip[0])

        def twist(x: np.ndarray, at: np.ndarray) -> np.ndarray:
            full = np.zeros(model.dofs)
            full[3:] = x
            return model.fields(full[:, None], at)[2][:, 0]

        return StaticModel(
            stiffness=model.stiffness,
            a0=(T.T @ blocks @ T).tocsr(),
            a0_aileron=T.T @ a0[:, :, 2].ravel(),
            lift=row(lift),
            roll=row(lift * y[:, None]),
            forces_per_angle=T.T @ (weight[:, None] * _pitch_column(s)).ravel(),
            tip_twist=tip_twist[3:],
            twist=twist,
        )

    def divergence_dynamic_pressure(self) -> float | None:
        """q_D: the lowest positive root of det(K - q A0) = 0 (the static model)."""
        q, _ = self.static.divergence()
        return float(q[0]) if q.size else None

    @cached_property
    def _refined(self) -> dict:
        return {}

    def refined_divergence(self, accuracy: float = ACCURACY) -> Refinement | None:
        """q_D on finer static models to ``accuracy`` (:func:`refine_divergence`), once."""
        if accuracy not in self._refined:
            self._refined[accuracy] = refine_divergence(self, accuracy)
        return self._refined[accuracy]

    def closed_form_divergence(self) -> float | None:
        """q_D = pi^2 GJ / (4 e c a0 L^2) of the uniform wing (None: not uniform, no tip loss,
        or e <= 0)."""
        if not self.uniform or self.tip_loss:
            return None
        e = (self.elastic_axis - 0.25) * self.chord
        if e <= 0:
            return None
        return (
            math.pi**2
            * self.torsional_stiffness
            / (4 * e * self.chord * self.lift_curve_slope * self.semispan**2)
        )

    def properties(self) -> WingProperties:
        """The coupled in-vacuo modes, the reference quantities and the divergence speed."""
        w, phi = self._vacuum
        b = self.reference_semichord
        y = np.linspace(0.0, self.semispan, 41)
        if self.stations is not None and self.stations.interpolation == "step":
            steps = np.asarray(self.stations.position[1:]) * self.semispan  # drawn upright
            y = np.unique(np.concatenate([y, steps, steps * (1 - 1e-9)]))
        bend, twist = self.shapes(phi.T, y)
        size = np.maximum(np.max(np.abs(bend), axis=1) / b, np.max(np.abs(twist), axis=1))
        sign = np.sign(bend[:, -1] + b * twist[:, -1])
        sign[sign == 0] = 1.0
        bend, twist = (bend.T * sign / size).T, (twist.T * sign / size).T
        q_d = self.divergence_dynamic_pressure()
        s = self.strips
        uniform = self.uniform
        return WingProperties(
            semispan=self.semispan,
            reference_semichord=b,
            aspect_ratio=float(4 * self.semispan**2 / (s.weight @ s.chord) / 2),
            mass=float(s.weight @ s.mass) + sum(p.mass for p in self.point_masses or ()),
            structure=self.structure,
            elements=self.mesh_elements,
            bending_modes=self.bending_modes,
            torsion_modes=self.torsion_modes,
            coordinates=list(self.coordinates),
            mode_names=self.mode_names(),
            natural_frequencies_rad_s=w,
            natural_frequencies_hz=w / (2 * math.pi),
            reference_frequency_rad_s=self.reference_frequency,
            uncoupled_bending_frequency_rad_s=(
                BETA_1**2
                * math.sqrt(self.bending_stiffness / self.mass_per_length)
                / self.semispan**2
                if uniform
                else None
            ),
            uncoupled_torsion_frequency_rad_s=(
                math.pi / (2 * self.semispan) * math.sqrt(self.torsional_stiffness / s.inertia[0])
                if uniform
                else None
            ),
            divergence_speed=math.sqrt(2 * q_d / self.air_density) if q_d else None,
            divergence_dynamic_pressure=q_d,
            closed_form_divergence_dynamic_pressure=self.closed_form_divergence(),
            positions=y,
            mode_shapes=np.stack([bend, twist], axis=1),
            conventions=CONVENTIONS,
            chord_at_positions=self._spanwise("chord", y / self.semispan),
            elastic_axis_at_positions=self._spanwise("elastic_axis", y / self.semispan),
            center_of_gravity_at_positions=self._spanwise("center_of_gravity", y / self.semispan),
            aileron=(
                [self.aileron_start, self.aileron_end, self.aileron_chord]
                if self.has_aileron
                else None
            ),
            point_masses=(
                [[p.position * self.semispan, p.mass, p.offset] for p in self.point_masses]
                if self.point_masses
                else None
            ),
        )

    # -- analyses as methods ---------------------------------------------------------------
    def divergence(self, **settings: Any) -> WingDivergenceResult:
        """Static divergence; see :func:`wing_divergence`."""
        return wing_divergence(self, **settings)

    def reversal(self, **settings: Any) -> WingReversalResult:
        """Aileron reversal; see :func:`wing_reversal`."""
        return wing_reversal(self, **settings)

    def flutter(self, **settings: Any) -> WingFlutterResult:
        """Flutter; see :func:`wing_flutter`."""
        return wing_flutter(self, **settings)


BETA_1 = 1.8751040687119611
"""beta_1 L of the clamped-free beam: the root of 1 + cos x cosh x = 0."""


def bending_shapes(count: int, length: float, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Clamped-free beam modes phi_i(y) scaled to phi_i(L) = 1, and their curvatures phi_i''.

    Returns arrays (len(y), count); the closed form of
    :func:`aerovib.continuous.beam.beam_modes` (bounded at any mode number).
    """
    from ..continuous.beam import beam_modes

    modes = beam_modes(count, length, 1.0, "clamped", "free")
    tip = modes.shape(np.array([length]))[:, 0]
    y = np.asarray(y, dtype=float)
    return (modes.shape(y) / tip[:, None]).T, (modes.curvature(y) / tip[:, None]).T


def torsion_shapes(count: int, length: float, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Fixed-free torsion modes psi_j = sin((2j - 1) pi y / (2L)) and their slopes, (len(y), n)."""
    g = (2 * np.arange(1, count + 1) - 1) * math.pi / (2 * length)
    y = np.asarray(y, dtype=float)[:, None]
    return np.sin(g * y), g * np.cos(g * y)


def _modal_damping(mass, w, phi, zeta) -> np.ndarray:
    """C = M Phi diag(2 zeta omega) Phi^T M, Phi mass-normalized: zeta on every mode."""
    if not zeta:
        return np.zeros(mass.shape)
    mp = mass @ phi
    return (mp * (2 * zeta * w)) @ mp.T


def _mode_names(energy_bending: np.ndarray, energy_torsion: np.ndarray) -> list[str]:
    kinds = np.where(energy_bending >= energy_torsion, "bending", "torsion")
    return [f"{kind} {list(kinds[: j + 1]).count(kind)}" for j, kind in enumerate(kinds)]


def _stiffness(s: WingStrips) -> np.ndarray:
    """K = int (EI w''^T w'' + GJ theta'^T theta') dy on the strips' coordinates."""
    return (s.w2 * (s.weight * s.ei)[:, None]).T @ s.w2 + (
        s.theta1 * (s.weight * s.gj)[:, None]
    ).T @ s.theta1


STATIC_DENSE = 400
"""Static models up to this many DOFs are solved dense; larger (fine meshes) sparse."""


@dataclass(frozen=True, eq=False)
class StaticModel:
    """The wing for steady aeroelasticity on its static coordinates x (H&P chapter 3):
    (K - q A0) x = q (A0_beta beta + f_alpha alpha_0), with the lift and rolling moment
    L = q (lift . [x, beta] + ...), R = q (roll . [x, beta]).

    K and A0 are dense on assumed modes and sparse on every DOF of a finite-element mesh;
    ``twist(x, y)`` draws a solution along the span.
    """

    stiffness: Any
    a0: Any
    a0_aileron: np.ndarray
    lift: np.ndarray
    roll: np.ndarray
    forces_per_angle: np.ndarray
    tip_twist: np.ndarray
    twist: Callable[[np.ndarray, np.ndarray], np.ndarray]

    @property
    def n(self) -> int:
        return self.stiffness.shape[0]

    def divergence(self) -> tuple[np.ndarray, np.ndarray]:
        """Dynamic pressures q > 0 with det(K - q A0) = 0, ascending, and their shapes."""
        return _static_roots(self.stiffness, self.a0, 1e-12)

    def reversal(self, row: np.ndarray) -> float | None:
        """The lowest q > 0 where the output ``row`` . [x, beta] of a rigid aileron angle
        vanishes: a root of the bordered pencil [[K, 0], [row]] - q [[A0, A0_beta], [0, 0]]."""
        n, dense = self.n, not sp.issparse(self.stiffness)
        last = sp.csr_array(row[None, :])
        a = sp.block_array([[sp.csr_array(self.stiffness), None], [last[:, :n], last[:, n:]]])
        b = sp.block_array(
            [
                [sp.csr_array(self.a0), sp.csr_array(self.a0_aileron[:, None])],
                [sp.csr_array((1, n)), sp.csr_array((1, 1))],
            ]
        )
        q, _ = _static_roots(a.toarray() if dense else a, b.toarray() if dense else b, 1e-9)
        return float(q[0]) if q.size else None

    def solve(self, q: np.ndarray, rhs: np.ndarray) -> np.ndarray:
        """x with (K - q_i A0) x_i = rhs_i for every q_i (NaN rows where singular)."""
        if not sp.issparse(self.stiffness):
            return _solve(self.stiffness - q[:, None, None] * self.a0, rhs)
        out = np.full(rhs.shape, np.nan)
        for i, qi in enumerate(q):
            try:
                out[i] = spla.splu((self.stiffness - qi * self.a0).tocsc()).solve(rhs[i])
            except RuntimeError:  # exactly singular: at a divergence pressure
                pass
        return out


def _static_roots(a: Any, b: Any, tolerance: float) -> tuple[np.ndarray, np.ndarray]:
    """q > 0 with det(a - q b) = 0, ascending, with their vectors: the real positive
    eigenvalues mu = 1/q of a^-1 b (a nonsingular; b may be singular), the lowest
    :data:`REFINED` of them refined by Newton's method (:func:`_refine_root`)."""
    n = a.shape[0]
    if sp.issparse(a) and n > STATIC_DENSE:
        lu = spla.splu(sp.csc_array(a))
        op = spla.LinearOperator((n, n), matvec=lambda x: lu.solve(b @ x), dtype=float)
        mu, vec = spla.eigs(op, k=min(8, n - 2), which="LR")
    else:
        dense = [m.toarray() if sp.issparse(m) else np.asarray(m, dtype=float) for m in (a, b)]
        mu, vec = scipy.linalg.eig(dense[1], dense[0])
        if not sp.issparse(a):  # Newton on the sparse matrices where there are some
            a, b = dense
    ok = np.isfinite(mu) & (np.abs(mu.imag) <= tolerance * np.abs(mu)) & (mu.real > 0)
    q = 1.0 / mu.real[ok]
    order = np.argsort(q)
    q, vec = q[order], vec[:, ok][:, order].real
    for j in range(min(REFINED, q.size)):
        q[j], vec[:, j] = _refine_root(a, b, q[j], vec[:, j])
    order = np.argsort(q)
    return q[order], vec[:, order]


REFINED = 8
"""The lowest roots of a static pencil refined by Newton's method."""


def _refine_root(a: Any, b: Any, q: float, x: np.ndarray) -> tuple[float, np.ndarray]:
    """A simple real root q of det(a - q b) = 0 and its vector x, refined by Newton's method
    on (a - q b) x = 0, c.x = 1 (c = x_0 / |x_0|^2): the bordered system
    [[a - q b, -b x], [c^T, 0]] [dx, dq] = [-(a - q b) x, 0] (Ruhe, SIAM J. Numer. Anal.
    10(4), 1973, section 3). Both the QZ and the ARPACK eigenvalues of the stiff wing pencils
    (K spanning many decades) carry round-off of ~1e-8; two or three steps take q to ~1e-14,
    whichever path found it. Returns the input when a step does not shrink the residual."""
    sparse = sp.issparse(a)
    x = x / np.linalg.norm(x)
    c = x.copy()

    def residual(qq: float, xx: np.ndarray) -> np.ndarray:
        return a @ xx - qq * (b @ xx)

    r = residual(q, x)
    for _ in range(4):
        bx = b @ x
        if sparse:
            mat = sp.block_array(
                [
                    [sp.csc_array(a - q * b), sp.csc_array(-bx[:, None])],
                    [sp.csc_array(c[None, :]), None],
                ],
                format="csc",
            )
            try:
                step = spla.splu(mat).solve(np.append(-r, 0.0))
            except RuntimeError:
                break
        else:
            mat = np.block([[a - q * b, -bx[:, None]], [c[None, :], np.zeros((1, 1))]])
            try:
                step = np.linalg.solve(mat, np.append(-r, 0.0))
            except np.linalg.LinAlgError:
                break
        x_new, q_new = x + step[:-1], q + step[-1]
        r_new = residual(q_new, x_new)
        if not np.linalg.norm(r_new) < np.linalg.norm(r):
            break
        x, q, r = x_new, q_new, r_new
        if abs(step[-1]) <= 1e-15 * abs(q):
            break
    return float(q), x / np.linalg.norm(x)


def _count(names: list[str], kind: str) -> int:
    return sum(name.startswith(kind) for name in names)


def _reference_frequency(w: np.ndarray, names: list[str]) -> float:
    torsion = [j for j, name in enumerate(names) if name.startswith("torsion")]
    return float(w[torsion[0]] if torsion else w[-1])


ASSUMED_MODES = (4, 3)
"""Default assumed modes: [bending, torsion]."""
FE_MODES = 6
"""Default number of coupled finite-element modes kept."""
FE_ELEMENTS = 40
"""Default number of finite elements along the span."""


class Basis(abc.ABC):
    """Structural coordinates of the wing: w, w'', theta, theta' of each at any y."""

    coordinates: tuple[str, ...]

    @abc.abstractmethod
    def fields(self, y: np.ndarray) -> tuple[np.ndarray, ...]:
        """w, w'', theta, theta' of every coordinate at y [m], each (len(y), n)."""

    @abc.abstractmethod
    def scales(self, semichord: float) -> np.ndarray:
        """Typical sizes of the coordinates (for the flutter solver's shape tracking)."""

    @abc.abstractmethod
    def subsets(self) -> list[np.ndarray]:
        """Nested smaller coordinate sets for the convergence of the flutter speed."""

    def counts(self, idx: np.ndarray, names: list[str]) -> tuple[int, int]:
        """Bending and torsion coordinates among ``idx`` (FE: modes by ``names``)."""
        return _count(names, "bending"), _count(names, "torsion")


@dataclass(frozen=True, eq=False)
class AssumedModes(Basis):
    """Uncoupled clamped-free bending modes and fixed-free torsion modes (module docstring)."""

    length: float
    bending: int
    torsion: int

    @property
    def coordinates(self) -> tuple[str, ...]:
        return tuple(f"w_{i + 1}" for i in range(self.bending)) + tuple(
            f"theta_{j + 1}" for j in range(self.torsion)
        )

    def fields(self, y: np.ndarray) -> tuple[np.ndarray, ...]:
        phi, phi2 = bending_shapes(self.bending, self.length, y)
        psi, psi1 = torsion_shapes(self.torsion, self.length, y)
        zb, zt = np.zeros_like(phi), np.zeros_like(psi)
        return (
            np.hstack([phi, zt]),
            np.hstack([phi2, zt]),
            np.hstack([zb, psi]),
            np.hstack([zb, psi1]),
        )

    def scales(self, semichord: float) -> np.ndarray:
        return np.concatenate([np.full(self.bending, semichord), np.ones(self.torsion)])

    def subsets(self) -> list[np.ndarray]:
        nb, nt = self.bending, self.torsion
        sets = sorted({(min(i, nb), min(i, nt)) for i in range(1, max(nb, nt))})
        return [np.concatenate([np.arange(b), nb + np.arange(t)]) for b, t in sets]

    def counts(self, idx: np.ndarray, names: list[str]) -> tuple[int, int]:
        return int(np.sum(idx < self.bending)), int(np.sum(idx >= self.bending))


@dataclass(frozen=True, eq=False)
class FiniteElementModes(Basis):
    """The lowest coupled in-vacuo modes of the bending-torsion finite-element model
    (:mod:`aerovib.continuous.bending_torsion`), each scaled to max(|w|/b_ref, |theta|) = 1
    with its tip w + b_ref theta positive."""

    model: BendingTorsionModel
    vectors: np.ndarray
    frequencies_rad_s: np.ndarray

    @classmethod
    def build(cls, model: BendingTorsionModel, count: int, semichord: float) -> FiniteElementModes:
        w, v = model.modes(count)
        y = np.linspace(model.nodes[0], model.nodes[-1], 8 * model.elements + 1)
        bend, _, twist, _ = model.fields(v, y)
        size = np.maximum(np.max(np.abs(bend), axis=0) / semichord, np.max(np.abs(twist), axis=0))
        tip = bend[-1] + semichord * twist[-1]
        sign = np.where(tip < 0, -1.0, 1.0)
        return cls(model, v * (sign / size), w)

    @property
    def coordinates(self) -> tuple[str, ...]:
        return tuple(f"q_{j + 1}" for j in range(self.vectors.shape[1]))

    def fields(self, y: np.ndarray) -> tuple[np.ndarray, ...]:
        return self.model.fields(self.vectors, np.asarray(y, dtype=float))

    def scales(self, semichord: float) -> np.ndarray:
        return np.ones(self.vectors.shape[1])

    def subsets(self) -> list[np.ndarray]:
        return [np.arange(j) for j in range(2, self.vectors.shape[1])]


@dataclass(frozen=True, eq=False)
class WingStrips:
    """The wing at the spanwise quadrature points: properties (G,) and the structural
    coordinates' w, w'', theta, theta' (G, n)."""

    y: np.ndarray
    weight: np.ndarray
    chord: np.ndarray
    a: np.ndarray
    elastic_axis: np.ndarray
    mass: np.ndarray
    static_moment: np.ndarray
    inertia: np.ndarray
    inertia_cg: np.ndarray
    ei: np.ndarray
    gj: np.ndarray
    lift_scale: np.ndarray
    aileron: np.ndarray
    w: np.ndarray
    w2: np.ndarray
    theta: np.ndarray
    theta1: np.ndarray


def strip_terms(s: WingStrips, hinge: float | None) -> tuple[np.ndarray, ...]:
    """Each strip's Theodorsen terms on its (w, theta, beta): N0, N1, N2 (G, 2, 3), the
    circulatory lift vector r (G, 2, scaled by a0/2pi and the tip loss) and the downwash rows
    w0, w1 (G, 3) of :func:`aerovib.aero.section.aerodynamic_terms`."""
    terms = [
        aerodynamic_terms(float(a), float(bb), FlapGeometry(hinge, float(a)) if on else None, True)
        for a, bb, on in zip(s.a, s.chord / 2, s.aileron, strict=True)
    ]
    n0, n1, n2 = (np.stack([t[key][:2] for t in terms]) for key in ("n0", "n1", "n2"))
    r = np.stack([t["r"][:2] for t in terms]) * s.lift_scale[:, None]
    return n0, n1, n2, r, np.stack([t["w0"] for t in terms]), np.stack([t["w1"] for t in terms])


@dataclass(frozen=True, eq=False)
class StripAerodynamics:
    """Strip theory projected on the assumed modes, split by how each term depends on k.

    On X = [coordinates, aileron angle] (the aileron column is zero without one):
    Q(k) = N0 + ik N1 - k^2 N2 + sum_u C(k beta_u) (R0_u + ik R1_u), beta_u = b_u / b_ref
    over the distinct semichords b_u (one for a uniform wing); gust forces
    G(k) = sum_u S(k beta_u) g_u.
    """

    n0: np.ndarray
    n1: np.ndarray
    n2: np.ndarray
    beta: np.ndarray
    r0: np.ndarray
    r1: np.ndarray
    g: np.ndarray
    lift: np.ndarray
    roll: np.ndarray
    t2: np.ndarray
    semichord: float

    @classmethod
    def build(cls, s: WingStrips, b_ref: float, terms: tuple[np.ndarray, ...]) -> StripAerodynamics:
        G, n = s.w.shape
        t3 = np.zeros((G, 3, n + 1))
        t3[:, 0, :n] = s.w
        t3[:, 1, :n] = s.theta
        t3[:, 2, n] = 1.0
        t2 = t3[:, :2, :n]
        n0, n1, n2, r, w0, w1 = terms
        beta = s.chord / 2 / b_ref
        w = s.weight
        rows = t2.transpose(2, 0, 1).reshape(n, 2 * G)  # T2^T, the strips' (w, theta) side by side

        def project(mat, scale):  # sum_g w_g T2_g^T mat_g T3_g, as one matrix product
            return rows @ np.einsum("gab,gbm->gam", mat * (w * scale)[:, None, None], t3).reshape(
                2 * G, n + 1
            )

        u = np.einsum("gan,ga->gn", t2, r)  # T2^T r
        v0 = np.einsum("gam,ga->gm", t3, w0)
        v1 = np.einsum("gam,ga->gm", t3, w1)
        keys, group = np.unique(np.round(beta, 12), return_inverse=True)
        r0 = np.zeros((keys.size, n, n + 1))
        r1 = np.zeros((keys.size, n, n + 1))
        g = np.zeros((keys.size, n))
        for j in range(keys.size):
            sel = group == j
            r0[j] = (u[sel] * w[sel, None]).T @ v0[sel]
            r1[j] = (u[sel] * (w * beta)[sel, None]).T @ v1[sel]
            g[j] = w[sel] @ u[sel]
        # steady lift and rolling moment per unit q: L = -(row 0 of A0_s) . X_s
        a0_row = n0[:, 0, :] + r[:, 0, None] * w0
        lift_local = -np.einsum("ga,gam->gm", a0_row, t3)
        return cls(
            n0=project(n0, 1.0),
            n1=project(n1, beta),
            n2=project(n2, beta**2),
            beta=keys,
            r0=r0,
            r1=r1,
            g=g,
            lift=w @ lift_local,
            roll=(w * s.y) @ lift_local,
            t2=t2,
            semichord=b_ref,
        )

    def steady(self) -> dict[str, np.ndarray]:
        return {"a0": self.n0 + self.r0.sum(axis=0), "lift": self.lift, "roll": self.roll}

    def aerodynamics(
        self, model: str, apparent_mass: bool, theodorsen_function: str, control: bool
    ) -> Aerodynamics:
        n = self.n0.shape[0]
        cols = slice(0, n + 1 if control else n)
        n0, n1 = self.n0[:, cols], self.n1[:, cols]
        n2 = self.n2[:, cols] if apparent_mass else np.zeros_like(self.n2[:, cols])
        r0, r1 = self.r0[:, :, cols], self.r1[:, :, cols]
        a0 = n0 + r0.sum(axis=0)
        if model == "steady":
            z = np.zeros_like(a0)
            return Aerodynamics.from_polynomial(a0, z, z, "steady strip theory")
        if model == "quasi_steady":
            label = "quasi-steady strips" + ("" if apparent_mass else ", no apparent mass")
            return Aerodynamics.from_polynomial(a0, n1 + r1.sum(axis=0), n2, label)
        beta = self.beta

        def matrix(k: np.ndarray) -> np.ndarray:
            k = np.asarray(k, dtype=float)
            c = theodorsen(k[:, None] * beta[None, :], theodorsen_function)  # (m, U)
            kk = k[:, None, None]
            q = n0 + 1j * kk * n1 - kk**2 * n2
            return q + np.einsum("mu,uij->mij", c, r0) + 1j * kk * np.einsum("mu,uij->mij", c, r1)

        names = {"exact": "Theodorsen", "rt_jones": "R.T. Jones", "wp_jones": "W.P. Jones"}
        label = f"{names[theodorsen_function]} strips" + (
            "" if apparent_mass else ", no apparent mass"
        )
        return Aerodynamics(matrix, None, label, apparent_mass=n2[:, :n] if not control else n2)

    def gust(self, k: np.ndarray, sears: str) -> np.ndarray:
        from .gust import sears_function

        s = sears_function(k[:, None] * self.beta[None, :], sears, reference="leading_edge")
        return s @ self.g


# -- results ------------------------------------------------------------------------------
@dataclass(frozen=True)
class WingProperties(Result):
    """The properties of a cantilever wing (docs/model-reference.md, ``wing``)."""

    semispan: float = value("m", "L")
    reference_semichord: float = value("m", "b_ref, the mean semichord (k = omega b_ref / U)")
    aspect_ratio: float = value("", "(2L)^2 / wing area of both halves")
    mass: float = value("kg", "mass of the semispan, point masses included")
    structure: str = value("", "assumed_modes or finite_elements")
    elements: int | None = value("", "finite elements along the span (null: assumed modes)")
    bending_modes: int = value("", "assumed bending modes (FE: coupled modes named bending)")
    torsion_modes: int = value("", "assumed torsion modes (FE: coupled modes named torsion)")
    coordinates: list = value("", "the assumed-mode coordinates, in order")
    mode_names: list = value("", "coupled modes by their larger strain energy")
    natural_frequencies_rad_s: np.ndarray = value("rad/s", "coupled in-vacuo frequencies")
    natural_frequencies_hz: np.ndarray = value("Hz", "coupled in-vacuo frequencies")
    reference_frequency_rad_s: float = value("rad/s", "omega_ref: the first torsion mode")
    uncoupled_bending_frequency_rad_s: float | None = value(
        "rad/s", "1.8751^2 sqrt(EI / (m L^4)) (uniform wing)"
    )
    uncoupled_torsion_frequency_rad_s: float | None = value(
        "rad/s", "(pi / 2L) sqrt(GJ / I_EA) (uniform wing)"
    )
    divergence_speed: float | None = value("m/s", "U_D, steady strip theory")
    divergence_dynamic_pressure: float | None = value("Pa", "q_D = det(K - q A0) = 0")
    closed_form_divergence_dynamic_pressure: float | None = value(
        "Pa", "pi^2 GJ / (4 e c a0 L^2) (uniform wing)"
    )
    positions: np.ndarray = value("m", "spanwise positions of the mode shapes")
    mode_shapes: np.ndarray = value(
        "", "per mode [w(y) [m], theta(y) [rad]] at positions, max(|w|/b_ref, |theta|) = 1"
    )
    conventions: str = value("", "sign conventions")
    chord_at_positions: np.ndarray = value("m", "chord along the span", table=False)
    elastic_axis_at_positions: np.ndarray = value("", "x_ea along the span", table=False)
    center_of_gravity_at_positions: np.ndarray = value("", "x_cg along the span", table=False)
    aileron: list | None = value("", "aileron start, end (span fractions), chord fraction")
    point_masses: list | None = value(
        "", "point masses: [position [m], mass [kg], offset aft of the elastic axis [m]]"
    )

    def figures(self) -> dict[str, Any]:
        return {"planform": self.plot, "modes": self.plot_modes}

    def plot(self, ax: Any = None) -> Any:
        """The planform: leading and trailing edges, elastic axis, centre of gravity, aileron."""
        ax = new_axes(ax)
        y, c = self.positions, self.chord_at_positions
        ax.plot(y, np.zeros_like(y), "k", lw=2, label="leading edge")
        ax.plot(y, -c, "k", lw=2)
        ax.plot(y, -self.elastic_axis_at_positions * c, "C0--", label="elastic axis")
        ax.plot(y, -self.center_of_gravity_at_positions * c, "C3:", label="centre of gravity")
        if self.aileron is not None:
            start, end, fraction = self.aileron
            ys = np.linspace(start, end, 20) * self.semispan
            cs = np.interp(ys, y, c)
            ax.fill_between(ys, -cs, -(1 - fraction) * cs, color="C1", alpha=0.4, label="aileron")
        for j, (y_p, mass, offset) in enumerate(self.point_masses or []):
            x_p = -(np.interp(y_p, y, self.elastic_axis_at_positions * c) + offset)
            label = "point masses" if j == 0 else None
            ax.plot(
                y_p, x_p, "ks", ms=4 + 4 * math.sqrt(mass / max(self.mass, 1e-300)), label=label
            )
        ax.axvline(0, color="0.3", lw=4)
        ax.set_aspect("equal")
        ax.set_xlabel("span y [m]")
        ax.set_ylabel("chordwise [m]")
        ax.set_title("Wing planform (root clamped at y = 0)")
        ax.legend(loc="lower right", fontsize="small")
        return ax

    def plot_modes(self, ax: Any = None) -> Any:
        """The lowest four coupled modes: w / b_ref (solid) and theta (dashed) along the span."""
        ax = new_axes(ax)
        shapes = np.asarray(self.mode_shapes)
        for j in range(min(4, shapes.shape[0])):
            color = f"C{j}"
            label = f"{self.mode_names[j]}, {self.natural_frequencies_rad_s[j]:.4g} rad/s"
            ax.plot(self.positions, shapes[j, 0] / self.reference_semichord, color, label=label)
            ax.plot(self.positions, shapes[j, 1], color, ls="--")
        ax.axhline(0, color="0.5", lw=0.8)
        ax.set_xlabel("span y [m]")
        ax.set_ylabel("w / b_ref (solid), θ [rad] (dashed)")
        ax.set_title("Coupled in-vacuo modes")
        ax.legend(loc="best", fontsize="small")
        return ax


@dataclass(frozen=True)
class WingDivergenceResult(Result):
    """Static divergence of a wing (docs/model-reference.md, ``divergence``)."""

    divergence_speed: float | None = value("m/s", "U_D (null: no divergence)")
    divergence_dynamic_pressure: float | None = value("Pa", "q_D")
    divergence_speed_ratio: float | None = value("", "U_D / (b_ref omega_ref)")
    divergence_dynamic_pressure_error_estimate: float | None = value(
        "Pa", "bound on the error of q_D against converged strip theory (Richardson)"
    )
    divergence_speed_error_estimate: float | None = value("m/s", "the same for U_D")
    model_divergence_dynamic_pressure: float | None = value(
        "Pa", "q_D of the model's own static coordinates (the curves)"
    )
    divergence_dynamic_pressure_extrapolated: float | None = value(
        "Pa", "Richardson extrapolation of the refinement"
    )
    convergence_rate: float | None = value("", "observed rate per halving of the refinement")
    accuracy: float | None = value("", "relative accuracy asked of q_D")
    accuracy_met: bool | None = value("", "the error estimate <= accuracy q_D")
    refinement: list = value(
        "", "q_D on each finer static model (modes doubled, or elements halved)", default=None
    )
    closed_form_dynamic_pressure: float | None = value(
        "Pa", "pi^2 GJ / (4 e c a0 L^2) (uniform wing)"
    )
    reference_speed: float = value("m/s", "b_ref omega_ref")
    speeds: np.ndarray = value("m/s", "speeds of the curves")
    dynamic_pressures: np.ndarray = value("Pa", "rho U^2 / 2")
    lift_effectiveness: np.ndarray = value("", "elastic lift / rigid lift at a uniform angle")
    tip_twist_per_angle: np.ndarray = value("", "elastic tip twist / alpha_0")
    positions: np.ndarray = value("m", "spanwise positions of the divergence shape")
    divergence_twist: np.ndarray | None = value("", "twist shape at divergence, tip = 1")
    phenomenon: str = value(
        "",
        "which forces, and which way it goes",
        default=(
            "static (Collar's triangle: aerodynamic and elastic forces, no inertia): the lift "
            "at the quarter chord, ahead of the elastic axis, twists the wing nose up and adds "
            "lift; at q_D the torsional stiffness no longer holds it"
        ),
    )

    def figures(self) -> dict[str, Any]:
        figs = {"lift_effectiveness": self.plot}
        if self.divergence_twist is not None:
            figs["divergence_shape"] = self.plot_shape
        return figs

    def plot(self, ax: Any = None) -> Any:
        """Lift effectiveness against speed, with U_D."""
        ax = new_axes(ax)
        ax.plot(self.speeds, _finite(self.lift_effectiveness), "C0")
        _mark(ax, [("U_D", self.divergence_speed)], self.speeds[-1], 5.4)
        ax.axhline(0, color="0.5", lw=0.8)
        ax.set_ylim(-2, 6)
        ax.set_xlabel("U [m/s]")
        ax.set_ylabel("lift effectiveness L / L_rigid")
        ax.set_title("Wing divergence")
        return ax

    def plot_shape(self, ax: Any = None) -> Any:
        """The twist along the span at divergence."""
        ax = new_axes(ax)
        ax.plot(self.positions, self.divergence_twist, "C3")
        ax.set_xlabel("span y [m]")
        ax.set_ylabel("θ / θ_tip")
        ax.set_title("Divergence shape")
        return ax


@dataclass(frozen=True)
class WingReversalResult(Result):
    """Aileron reversal of a wing (docs/model-reference.md, ``reversal``)."""

    reversal_speed: float | None = value("m/s", "U_R: rolling moment of the aileron = 0")
    reversal_dynamic_pressure: float | None = value("Pa", "q_R")
    reversal_speed_ratio: float | None = value("", "U_R / (b_ref omega_ref)")
    lift_reversal_speed: float | None = value("m/s", "where the aileron's total lift = 0")
    divergence_speed: float | None = value("m/s", "U_D of the same wing")
    divergence_dynamic_pressure: float | None = value("Pa", "q_D")
    reference_speed: float = value("m/s", "b_ref omega_ref")
    aileron_start: float = value("", "span fraction")
    aileron_end: float = value("", "span fraction")
    aileron_chord: float = value("", "fraction of chord")
    speeds: np.ndarray = value("m/s", "speeds of the curves")
    dynamic_pressures: np.ndarray = value("Pa", "rho U^2 / 2")
    aileron_effectiveness: np.ndarray = value("", "rolling moment / rigid rolling moment")
    lift_effectiveness: np.ndarray = value("", "lift / rigid lift per aileron angle")
    rolling_moment_per_angle: np.ndarray = value("N m/rad", "root rolling moment / beta")
    phenomenon: str = value(
        "",
        "which forces, and which way it goes",
        default=(
            "static (Collar's triangle: aerodynamic and elastic forces, no inertia): the "
            "aileron's lift comes with a nose-down moment that twists the wing nose down and "
            "takes lift away; the rolling power falls with q, is 0 at q_R and reversed beyond"
        ),
    )

    def plot(self, ax: Any = None) -> Any:
        """Aileron (rolling) and lift effectiveness against speed, with U_R and U_D."""
        ax = new_axes(ax)
        ax.plot(self.speeds, _finite(self.aileron_effectiveness), "C0", label="rolling moment")
        ax.plot(self.speeds, _finite(self.lift_effectiveness), "C1--", label="lift")
        _mark(
            ax,
            [("U_R", self.reversal_speed), ("U_D", self.divergence_speed)],
            self.speeds[-1],
            2.7,
        )
        ax.axhline(0, color="0.5", lw=0.8)
        ax.set_ylim(-3, 3)
        ax.set_xlabel("U [m/s]")
        ax.set_ylabel("effectiveness (elastic / rigid)")
        ax.set_title("Aileron effectiveness")
        ax.legend(loc="best")
        return ax


def _finite(y: np.ndarray, limit: float = 50.0) -> np.ndarray:
    """The curve with its values beyond +-limit (near divergence) left out of the plot."""
    y = np.asarray(y, dtype=float)
    return np.where(np.abs(y) <= limit, y, np.nan)


def _mark(ax: Any, marks: list, top: float, y: float) -> None:
    for name, speed in marks:
        if speed is not None and speed <= top:
            ax.axvline(speed, ls="--", color="C3", lw=1)
            ax.text(speed, y, f" {name}", color="C3")


@dataclass(frozen=True)
class WingFlutterResult(FlutterResult):
    """Flutter of a wing: the flutter result, the flutter mode along the span, convergence."""

    structure: str = value("", "assumed_modes or finite_elements", default="assumed_modes")
    bending_modes: int = value(
        "", "assumed bending modes (FE: coupled modes named bending)", default=0
    )
    torsion_modes: int = value(
        "", "assumed torsion modes (FE: coupled modes named torsion)", default=0
    )
    positions: np.ndarray | None = value("m", "spanwise positions of the flutter mode")
    flutter_deflection: np.ndarray | None = value(
        "m", "complex w(y) of the flutter mode (max(|w|/b_ref, |theta|) = 1)"
    )
    flutter_twist: np.ndarray | None = value("rad", "complex theta(y) of the flutter mode")
    convergence: list = value(
        "",
        "flutter speed and frequency with fewer modes: [bending, torsion] assumed modes, or "
        "the lowest coupled FE modes (``modes``)",
        default=None,
    )
    convergence_change: float | None = value(
        "", "relative change of U_F from the previous mode set to the full one"
    )
    modal_flutter_speed: float | None = value(
        "m/s", "U_F of the sweep on the model's own modes (the curves and crossings)"
    )
    flutter_speed_error_estimate: float | None = value(
        "m/s", "bound on the error of flutter_speed against converged strip theory (Richardson)"
    )
    flutter_speed_extrapolated: float | None = value(
        "m/s", "Richardson extrapolation of the refinement (the error estimate is 2x its step)"
    )
    convergence_rate: float | None = value(
        "", "observed rate of the refinement, per halving (assumed: modes; FE: 2 assumed)"
    )
    accuracy: float | None = value("", "relative accuracy asked of flutter_speed")
    accuracy_met: bool | None = value("", "flutter_speed_error_estimate <= accuracy U_F")
    refinement: list = value(
        "",
        "the flutter point on each finer model: assumed modes doubled, or every DOF of "
        "meshes with the element length halved",
        default=None,
    )
    divergence_speed_error_estimate: float | None = value(
        "m/s", "bound on the error of divergence_speed (refined static models)"
    )

    def summary(self) -> list[tuple[str, str, str]]:
        rows = super().summary()
        for c in self.convergence or []:
            speed = c["flutter_speed"]
            text = "none" if speed is None else f"{speed:.6g} m/s"
            if c["flutter_frequency_rad_s"] is not None:
                text += f", {c['flutter_frequency_rad_s']:.6g} rad/s"
            rows.append((f"modes {self._label(c)}", text, "convergence"))
        for c in self.refinement or []:
            where = (
                f"{c['elements']} elements, every DOF"
                if "elements" in c
                else f"{c['bending_modes']}+{c['torsion_modes']} modes"
            )
            rows.append((f"refined, {where}", f"{c['flutter_speed']:.9g} m/s", "refinement"))
        return rows

    def _label(self, row: dict[str, Any]) -> str:
        if self.structure == "assumed_modes":
            return f"{row['bending_modes']}+{row['torsion_modes']}"
        return str(row["modes"])

    def figures(self) -> dict[str, Any]:
        figs = super().figures()
        figs.pop("flutter_mode", None)  # the modal coordinates: the span plot says more
        if self.flutter_deflection is not None:
            figs["flutter_mode_span"] = self.plot_span_mode
        if self.convergence and len(self.convergence) > 1:
            figs["convergence"] = self.plot_convergence
        return figs

    def plot_span_mode(self, ax: Any = None) -> Any:
        """The flutter mode along the span: amplitude of w / b_ref and theta, with phases."""
        ax = new_axes(ax)
        w = np.asarray(self.flutter_deflection) / self.semichord
        t = np.asarray(self.flutter_twist)
        ax.plot(self.positions, np.abs(w), "C0", label="|w| / b_ref")
        ax.plot(self.positions, np.abs(t), "C3", label="|θ| [rad]")
        tip_phase = math.degrees(np.angle(t[-1] / w[-1])) if abs(w[-1]) > 0 else float("nan")
        ax.set_xlabel("span y [m]")
        ax.set_ylabel("amplitude (scaled)")
        ax.set_title(f"Flutter mode along the span (phase of θ to w at the tip: {tip_phase:.0f}°)")
        ax.legend(loc="best")
        return ax

    def plot_convergence(self, ax: Any = None) -> Any:
        """Flutter speed against the number of assumed modes."""
        ax = new_axes(ax)
        rows = [c for c in self.convergence if c["flutter_speed"] is not None]
        n = [c["modes"] for c in rows]
        ax.plot(n, [c["flutter_speed"] for c in rows], "o-")
        for c, x in zip(rows, n, strict=True):
            ax.annotate(self._label(c), (x, c["flutter_speed"]))
        ax.set_xlabel(
            "assumed modes (bending + torsion)"
            if self.structure == "assumed_modes"
            else "coupled finite-element modes"
        )
        ax.set_ylabel("flutter speed [m/s]")
        ax.set_title("Convergence of the flutter speed")
        return ax


# -- analyses -----------------------------------------------------------------------------
def _default_speed_max(wing: Wing) -> float:
    s = wing.strips
    b = wing.reference_semichord
    m = float(s.weight @ s.mass) / wing.semispan
    i = float(s.weight @ s.inertia) / wing.semispan
    mu = m / (math.pi * wing.air_density * b * b)
    return 3.0 * b * wing.reference_frequency * math.sqrt(mu * i / (m * b * b))


def _static_speeds(wing: Wing, top: float | None, pressures: list, points: int) -> tuple:
    if top is None:
        known = [math.sqrt(2 * q / wing.air_density) for q in pressures if q]
        top = 1.5 * max(known) if known else _default_speed_max(wing)
    speeds = np.linspace(0.0, top, points)
    return speeds, 0.5 * wing.air_density * speeds**2


def _solve(stack: np.ndarray, rhs: np.ndarray) -> np.ndarray:
    from .static import _solve as solve

    return solve(stack, rhs)


@analysis
def wing_divergence(
    system: Wing,
    *,
    speed_max: quantity("velocity", "positive") | None = None,
    points: Annotated[int, Field(ge=2, le=1_000_000)] = 201,
    accuracy: Annotated[float, Field(gt=0, lt=0.1)] = ACCURACY,
) -> WingDivergenceResult:
    """Static divergence of the wing: det(K - q A0) = 0, and the lift effectiveness curve.

    Parameters
    ----------
    system : Wing
    speed_max : float or str [m/s], optional
        End of the curves (default 1.5 U_D).
    points : int
        Points of the curves.
    accuracy : float
        Relative accuracy wanted on q_D (default 1e-6): the static model is refined
        (assumed modes doubled, up to 40 of each kind; finite elements: the element length
        halved) until the Richardson error estimate is within it (:func:`refine_divergence`).

    Returns
    -------
    WingDivergenceResult
        ``divergence_speed``, ``divergence_dynamic_pressure`` (refined to ``accuracy``, with
        ``divergence_dynamic_pressure_error_estimate``), ``divergence_speed_ratio``, the
        closed form of the uniform wing, the lift effectiveness and the divergence shape
        (these on the model's own static coordinates).
    """
    model = system.static
    qs, vectors = model.divergence()
    q_d, shape = None, None
    y = np.linspace(0.0, system.semispan, 41)
    refined = system.refined_divergence(accuracy)
    if qs.size:
        q_d = refined.value
        twist = model.twist(vectors[:, 0], y)
        shape = twist / twist[-1] if twist[-1] != 0 else twist / np.max(np.abs(twist))
    speeds, q = _static_speeds(system, speed_max, [q_d], points)
    s = system.strips  # a rigid angle alpha_0 = 1 rad everywhere
    lift_alpha = float(np.sum(s.weight * 4 * math.pi * (s.chord / 2) * s.lift_scale))
    x = model.solve(q, q[:, None] * model.forces_per_angle)
    lift = q * (x @ model.lift[:-1] + lift_alpha)
    with np.errstate(invalid="ignore", divide="ignore"):
        eff = np.where(q > 0, lift / (q * lift_alpha), 1.0)
    tip = model.tip_twist
    u_d = math.sqrt(2 * q_d / system.air_density) if q_d else None
    u_ref = system.reference_semichord * system.reference_frequency
    estimate = refined.error_estimate if refined else None
    return WingDivergenceResult(
        divergence_speed=u_d,
        divergence_dynamic_pressure=q_d,
        divergence_dynamic_pressure_error_estimate=estimate,
        divergence_speed_error_estimate=u_d * estimate / (2 * q_d) if refined else None,
        model_divergence_dynamic_pressure=float(qs[0]) if qs.size else None,
        divergence_dynamic_pressure_extrapolated=refined.extrapolated if refined else None,
        convergence_rate=refined.rate if refined else None,
        accuracy=accuracy,
        accuracy_met=bool(estimate <= accuracy * q_d) if refined else None,
        refinement=refined.levels if refined else [],
        divergence_speed_ratio=u_d / u_ref if u_d else None,
        closed_form_dynamic_pressure=system.closed_form_divergence(),
        reference_speed=u_ref,
        speeds=speeds,
        dynamic_pressures=q,
        lift_effectiveness=eff,
        tip_twist_per_angle=x @ tip,
        positions=y,
        divergence_twist=shape,
    )


def _pitch_column(s: WingStrips) -> np.ndarray:
    """Each strip's steady (-L, M_EA) per unit q for a unit rigid angle of attack, (G, 2)."""
    b = s.chord / 2
    lift = 4 * math.pi * b * s.lift_scale  # 2 pi c, times a0 / 2 pi
    return np.stack([-lift, lift * b * (s.a + 0.5)], axis=1)


def _reversal_problems(wing: Wing, settings: Mapping[str, Any]) -> list[Problem]:
    if wing.has_aileron:
        return []
    return [Problem("aileron_start", "is required for the reversal analysis")]


@analysis(check=_reversal_problems)
def wing_reversal(
    system: Wing,
    *,
    speed_max: quantity("velocity", "positive") | None = None,
    points: Annotated[int, Field(ge=2, le=1_000_000)] = 201,
) -> WingReversalResult:
    """Aileron reversal and effectiveness of a part-span aileron (rigid, commanded angle).

    The aileron angle beta gives forces q A0_beta beta on the coordinates; the wing twists,
    (K - q A0) x = q A0_beta beta, and the rolling moment about the root
    R = q (r_x . x + r_beta) beta vanishes at q_R: a root of the bordered pencil
    [[K, 0], [r_x^T, r_beta]] - q [[A0, A0_beta], [0, 0]] (H&P chapter 3, here with strip
    theory and the assumed modes; Theodorsen's steady flap derivatives at each strip).

    Parameters
    ----------
    system : Wing
        With ``aileron_start``, ``aileron_end`` and ``aileron_chord``.
    speed_max : float or str [m/s], optional
        End of the curves (default 1.5 times the larger of U_R and U_D).
    points : int
        Points of the curves.

    Returns
    -------
    WingReversalResult
        ``reversal_speed``, ``reversal_dynamic_pressure``, ``aileron_effectiveness`` and
        ``lift_effectiveness`` curves.
    """
    model = system.static
    q_r, q_l = model.reversal(model.roll), model.reversal(model.lift)
    refined = system.refined_divergence()
    q_d = refined.value if refined else None
    speeds, q = _static_speeds(system, speed_max, [q_r, q_d], points)
    x = model.solve(q, q[:, None] * model.a0_aileron)
    roll = q * (x @ model.roll[:-1] + model.roll[-1])
    lift = q * (x @ model.lift[:-1] + model.lift[-1])
    with np.errstate(invalid="ignore", divide="ignore"):
        eff = np.where(q > 0, roll / (q * model.roll[-1]), 1.0)
        lift_eff = np.where(q > 0, lift / (q * model.lift[-1]), 1.0)
    rho = system.air_density
    u_r = math.sqrt(2 * q_r / rho) if q_r else None
    u_ref = system.reference_semichord * system.reference_frequency
    return WingReversalResult(
        reversal_speed=u_r,
        reversal_dynamic_pressure=q_r,
        reversal_speed_ratio=u_r / u_ref if u_r else None,
        lift_reversal_speed=math.sqrt(2 * q_l / rho) if q_l else None,
        divergence_speed=math.sqrt(2 * q_d / rho) if q_d else None,
        divergence_dynamic_pressure=q_d,
        reference_speed=u_ref,
        aileron_start=system.aileron_start,
        aileron_end=system.aileron_end,
        aileron_chord=system.aileron_chord,
        speeds=speeds,
        dynamic_pressures=q,
        aileron_effectiveness=eff,
        lift_effectiveness=lift_eff,
        rolling_moment_per_angle=roll,
    )


def _subsystem(full: AeroelasticSystem, wing: Wing, idx: np.ndarray) -> AeroelasticSystem:
    """The Ritz model on the coordinates ``idx`` (nested bases)."""
    m = full.mass[np.ix_(idx, idx)]
    k = full.stiffness[np.ix_(idx, idx)]
    w2, phi = scipy.linalg.eigh(k, m)
    aero = full.aerodynamics
    poly = aero.polynomial
    sub = Aerodynamics(
        lambda kk: aero.matrix(kk)[:, idx][:, :, idx],
        tuple(p[np.ix_(idx, idx)] for p in poly) if poly is not None else None,
        aero.label,
        apparent_mass=aero.still_air()[np.ix_(idx, idx)],
    )
    names = _mode_names(*wing.strain_energies(phi, idx))
    w = np.sqrt(np.clip(w2, 0, None))
    return AeroelasticSystem(
        mass=m,
        stiffness=k,
        damping=_modal_damping(m, w, phi, wing.damping_ratio),
        aerodynamics=sub,
        semichord=full.semichord,
        air_density=full.air_density,
        coordinates=tuple(np.asarray(full.coordinates)[idx]),
        scales=full.coordinate_scales[idx],
        reference_frequency=_reference_frequency(w, names),
        mode_names=tuple(names),
        hysteretic=None if full.hysteretic is None else full.hysteretic[np.ix_(idx, idx)],
    )


def _flutter_problems(wing: Wing, settings: Mapping[str, Any]) -> list[Problem]:
    top = settings["speed_max"]
    top = top if top is not None else _default_speed_max(wing)
    damping = "structural damping_ratio" if wing.damping_ratio else None
    return flutter_setting_problems(settings, top, damping, wing.n)


@analysis(check=_flutter_problems)
def wing_flutter(
    system: Wing,
    *,
    method: Literal["p", "k", "pk"] = "pk",
    aerodynamics: Literal["steady", "quasi_steady", "unsteady"] = "unsteady",
    apparent_mass: bool = True,
    theodorsen_function: Literal["exact", "rt_jones", "wp_jones"] = "exact",
    speed_min: quantity("velocity", "nonnegative") = 0.0,
    speed_max: quantity("velocity", "positive") | None = None,
    points: Annotated[int, Field(ge=2, le=1_000_000)] = 201,
    tolerance: Annotated[float, Field(gt=0, lt=0.1)] = 1e-10,
    max_iterations: Annotated[int, Field(ge=1, le=10_000)] = 100,
    convergence: bool = True,
    structural_damping: StructuralDamping = 0.0,
    accuracy: Annotated[float, Field(gt=0, lt=0.1)] = ACCURACY,
) -> WingFlutterResult:
    """Flutter (and divergence) of the wing by the p, k or p-k method on its modal Q(k).

    Parameters
    ----------
    system : Wing
    method : {"pk", "p", "k"}
        As for the typical section (:func:`aerovib.aero.section.flutter_analysis`).
    aerodynamics : {"unsteady", "quasi_steady", "steady"}
        Theodorsen strips; C = 1; or steady strips.
    apparent_mass : bool
        Keep the apparent-mass terms.
    theodorsen_function : {"exact", "rt_jones", "wp_jones"}
        C(k) exact or approximated.
    speed_min : float or str [m/s]
        Lowest speed of the sweep (default 0).
    speed_max : float or str [m/s], optional
        Highest speed (default 3 b_ref omega_ref sqrt(mu r^2) with the mean section).
    points : int
        Speeds in the sweep (k method: reduced frequencies).
    tolerance : float
        p-k convergence in k (relative).
    max_iterations : int
        p-k iterations per point.
    convergence : bool
        Also solve with fewer assumed modes (1+1, 2+2, ...) and report the flutter speeds.
    structural_damping : float or list of float
        Structural (hysteretic) damping g of every coupled in-vacuo mode, or one per mode
        (as for the typical section; not with ``p``).
    accuracy : float
        Relative accuracy wanted on the flutter speed and the divergence pressure (default
        1e-6): the flutter point of the sweep is solved again by Newton's method on finer
        models (finite elements: every DOF of the mesh, then meshes of half the element
        length; assumed modes: twice the modes, up to 40 of each kind) until the Richardson
        error estimate is within it (:func:`refine_flutter`).

    Returns
    -------
    WingFlutterResult
        The keys of the typical section's flutter result, the flutter mode along the span
        (``positions``, ``flutter_deflection``, ``flutter_twist``) and ``convergence``.
    """
    top = speed_max if speed_max is not None else _default_speed_max(system)
    full = system.aeroelastic_system(
        model=aerodynamics, apparent_mass=apparent_mass, theodorsen_function=theodorsen_function
    )
    full = with_structural_damping(full, structural_damping)
    speeds = np.linspace(speed_min, top, points)

    def solve(aero: AeroelasticSystem, divergence: np.ndarray | None = None) -> FlutterResult:
        return solve_flutter(
            aero,
            method=method,
            speeds=speeds,
            reduced_frequencies=k_grid(aero, speed_min, top, points) if method == "k" else None,
            tolerance=tolerance,
            max_iterations=max_iterations,
            divergence=divergence,
        )

    divergence = system.static.divergence()[0]
    q_d = system.refined_divergence(accuracy)
    if q_d is not None and divergence.size:
        divergence = np.concatenate([[q_d.value], divergence[1:]])
    result = solve(full, divergence)
    onset = next(
        (c for c in result.crossings if c["type"] == "flutter" and c["direction"] == "unstable"),
        None,
    )
    refined = point = None
    if onset is not None and not onset.get("at_speed_min"):
        # the sweep's crossing polished by Newton's method on the same model (the p-k
        # tolerance in k leaves ~1e-7 in U), then refined on finer models
        point = flutter_point(
            full,
            result.flutter_speed,
            result.flutter_frequency_rad_s,
            np.asarray(result.flutter_mode_shape),
        )
    if point is not None:
        aero = {
            "model": aerodynamics,
            "apparent_mass": apparent_mass,
            "theodorsen_function": theodorsen_function,
        }
        refined = refine_flutter(system, *point, accuracy, structural_damping, **aero)
    table = []
    if convergence and point is not None:
        for idx in system.basis.subsets():  # Newton from the full model's point
            sub = _subsystem(full, system, idx)
            found = flutter_point(sub, point[0], point[1], point[2][idx])
            table.append(_convergence_row(system, idx, sub.mode_names, found))
    table.append(_convergence_row(system, np.arange(system.n), full.mode_names, point))
    change = None
    if len(table) > 1 and table[-1]["flutter_speed"] and table[-2]["flutter_speed"]:
        change = abs(table[-1]["flutter_speed"] / table[-2]["flutter_speed"] - 1)
    y = np.linspace(0.0, system.semispan, 41)
    deflection = twist = None
    if result.flutter_mode_shape is not None:
        deflection, twist = system.shapes(np.asarray(result.flutter_mode_shape), y)
        size = max(np.max(np.abs(deflection)) / system.reference_semichord, np.max(np.abs(twist)))
        deflection, twist = deflection / size, twist / size
    base = {f.name: getattr(result, f.name) for f in fields(FlutterResult)}
    modal = float(point[0]) if point is not None else result.flutter_speed
    if refined is not None:  # the flutter point of the finest model
        u, omega = refined.value, refined.levels[-1]["flutter_frequency_rad_s"]
        base |= {
            "flutter_speed": u,
            "flutter_speed_ratio": u / result.reference_speed,
            "flutter_dynamic_pressure": 0.5 * system.air_density * u * u,
            "flutter_frequency_rad_s": omega,
            "flutter_frequency_hz": omega / (2 * math.pi),
            "flutter_frequency_ratio": omega / result.reference_frequency_rad_s,
            "reduced_frequency": omega * result.semichord / u,
        }
    return WingFlutterResult(
        **base,
        modal_flutter_speed=modal,
        flutter_speed_error_estimate=refined.error_estimate if refined else None,
        flutter_speed_extrapolated=refined.extrapolated if refined else None,
        convergence_rate=refined.rate if refined else None,
        accuracy=accuracy,
        accuracy_met=bool(refined.error_estimate <= accuracy * refined.value) if refined else None,
        refinement=refined.levels if refined else [],
        divergence_speed_error_estimate=(
            result.divergence_speed * q_d.error_estimate / (2 * q_d.value)
            if q_d and result.divergence_speed is not None
            else None
        ),
        structure=system.structure,
        bending_modes=system.bending_modes,
        torsion_modes=system.torsion_modes,
        positions=y,
        flutter_deflection=deflection,
        flutter_twist=twist,
        convergence=table,
        convergence_change=change,
    )


def _convergence_row(
    wing: Wing, idx: np.ndarray, names: tuple[str, ...], point: tuple | None
) -> dict[str, Any]:
    bending, torsion = wing.basis.counts(idx, list(names))
    return {
        "modes": len(names),
        "bending_modes": bending,
        "torsion_modes": torsion,
        "flutter_speed": None if point is None else float(point[0]),
        "flutter_frequency_rad_s": None if point is None else float(point[1]),
    }


# -- refinement to an accuracy ------------------------------------------------------------
SAFETY = 2.0
"""The error estimate is SAFETY times the Richardson correction |extrapolated - finest|."""

RATES = (1.0, 4.0)
"""Bounds of the observed convergence rate (in halvings of the mode spacing or the element
length): below 1 the sequence is not yet asymptotic, above 4 round-off sets the differences."""

MESH_RATE = 2.0
"""The rate assumed from two meshes (finite elements; 3 to 4 is observed): a lower rate than
the true one overestimates the error, so the estimate stays a bound."""

ASSUMED_MAX = 40
"""Most assumed modes of either kind (``modes``)."""


def mesh_roundoff(elements: int) -> float:
    """Relative round-off of a flutter point on every DOF of a mesh: 1e-8 (elements / 80)^4.

    The stiffness grows like h^-4 against the mass, and so does the round-off of the
    Newton solution: observed 1e-10 to 2.4e-9 at 40 to 160 elements (against the exact
    transfer-matrix flutter point, tests/aero/test_wing_fe.py) and 6e-8 at 320; this bound
    enters the error estimate, so that refinement stops where round-off takes over.
    """
    return 1e-8 * (elements / 80.0) ** 4


@dataclass(frozen=True)
class Refinement:
    """A result on a sequence of finer models, with its Richardson extrapolation.

    ``values`` are on models each twice as fine as the one before (modes doubled, or the
    element length halved); the observed rate p = log2(|v_1 - v_0| / |v_2 - v_1|) of the
    last three (bounded by :data:`RATES`; with two values :data:`MESH_RATE` for meshes, 1
    for modes) gives v_oo = v_n + (v_n - v_n-1) / (2^p - 1) and the error estimate of the
    finest, SAFETY |v_oo - v_n| (Richardson; Roache, *Verification and Validation in
    Computational Science and Engineering*, 1998, chapter 5, the grid convergence index).
    """

    values: list[float]
    extrapolated: float
    error_estimate: float
    rate: float
    levels: list[dict]

    @property
    def value(self) -> float:
        return self.values[-1]


def extrapolate(values: list[float], mesh: bool) -> tuple[float, float, float]:
    """(extrapolated value, error estimate of the last value, rate) (:class:`Refinement`)."""
    v = [float(x) for x in values]
    if len(v) < 2:
        return v[-1], math.inf, math.nan
    d = v[-1] - v[-2]
    p = MESH_RATE if mesh else RATES[0]
    if len(v) >= 3:
        d0 = v[-2] - v[-3]
        p = math.log2(abs(d0) / abs(d)) if d and d0 else RATES[1]
        p = min(max(p, RATES[0]), RATES[1])
    correction = d / (2.0**p - 1.0)
    return v[-1] + correction, SAFETY * abs(correction), p


def _finer(wing: Wing) -> Wing | None:
    """The wing with its element length halved (FE) or its assumed modes of both kinds
    doubled (None past 2000 elements or :data:`ASSUMED_MAX` modes)."""
    import dataclasses

    if wing.finite_elements:
        e = 2 * wing.mesh_elements
        return None if e > 2000 else dataclasses.replace(wing, elements=e)
    nb, nt = wing.modes or ASSUMED_MODES
    if 2 * max(nb, nt) > ASSUMED_MAX:  # only whole doublings keep the Richardson ratio
        return None
    return dataclasses.replace(wing, modes=(2 * nb, 2 * nt))


def _level(wing: Wing, **values: Any) -> dict[str, Any]:
    if wing.finite_elements:
        return {"elements": wing.mesh_elements, "every_dof": True, **values}
    nb, nt = wing.modes or ASSUMED_MODES
    return {"bending_modes": nb, "torsion_modes": nt, **values}


def _lift(x: np.ndarray, counts: tuple[int, int], finer: tuple[int, int]) -> np.ndarray:
    """Assumed-mode coordinates on more modes (the new ones zero)."""
    out = np.zeros(sum(finer), complex)
    out[: counts[0]] = x[: counts[0]]
    out[finer[0] : finer[0] + counts[1]] = x[counts[0] :]
    return out


def _per_mode(g: float | list[float], n: int) -> float | list[float]:
    """Structural damping on a model with n modes: a list is extended by its last value."""
    if isinstance(g, list | tuple) and len(g) < n:
        return [*g, *[g[-1]] * (n - len(g))]
    return g


def refine_flutter(
    wing: Wing,
    speed: float,
    frequency: float,
    shape: np.ndarray,
    accuracy: float,
    structural_damping: float | list[float] = 0.0,
    **aerodynamics: Any,
) -> Refinement | None:
    """The flutter point (U, omega, the modal shape) of ``wing`` on finer models until its
    error estimate is within ``accuracy`` (relative), by Newton's method from the coarser
    model's point (:func:`aerovib.aero.flutter.flutter_point`).

    Finite elements: every DOF of the mesh (no modal truncation), then meshes of half the
    element length. Assumed modes: the model itself, then twice the modes of each kind.
    None when Newton's method fails on the first finer model.
    """
    values, levels = [], []
    u, w = speed, frequency
    mesh = wing.finite_elements
    current: Wing | None = wing
    x = np.asarray(shape, dtype=complex)
    if not mesh:
        values.append(u)
        levels.append(_level(wing, flutter_speed=u, flutter_frequency_rad_s=w))
        current = _finer(wing)
    estimate = (math.inf, math.inf, math.nan)
    while current is not None:
        if mesh:
            system = current.full_system(structural_damping, **aerodynamics)
            start = current.basis.vectors[3:] @ np.asarray(shape, dtype=complex)
        else:
            system = with_structural_damping(
                current.aeroelastic_system(**aerodynamics),
                _per_mode(structural_damping, current.n),
            )
            previous = levels[-1]["bending_modes"], levels[-1]["torsion_modes"]
            start = _lift(x, previous, current.modes)
        found = flutter_point(system, u, w, start)
        if found is None:
            break
        u, w, x = found
        values.append(u)
        levels.append(_level(current, flutter_speed=u, flutter_frequency_rad_s=w))
        if len(values) >= 2:
            estimate = extrapolate(values, mesh)
            if mesh:  # the round-off of the finest mesh bounds the estimate from below
                floor = mesh_roundoff(current.mesh_elements) * abs(u)
                estimate = (estimate[0], max(estimate[1], floor), estimate[2])
            if len(values) >= (2 if mesh else 3) and estimate[1] <= accuracy * abs(u):
                break
            if mesh and floor > accuracy * abs(u):  # finer meshes only add round-off
                break
        current = _finer(current)
    if len(values) < 2:
        return None
    return Refinement(values, *estimate, levels)


def refine_divergence(wing: Wing, accuracy: float) -> Refinement | None:
    """The lowest divergence pressure q_D on finer static models (:func:`_finer`) until its
    error estimate is within ``accuracy`` (relative); None without divergence."""
    values, levels = [], []
    mesh = wing.finite_elements
    current: Wing | None = wing
    estimate = (math.inf, math.inf, math.nan)
    while current is not None:
        q = current.divergence_dynamic_pressure()
        if q is None:
            break
        values.append(q)
        levels.append(_level(current, divergence_dynamic_pressure=q))
        if len(values) >= 2:
            estimate = extrapolate(values, mesh)
            if len(values) >= (2 if mesh else 3) and estimate[1] <= accuracy * q:
                break
        current = _finer(current)
    if not values:
        return None
    if len(values) < 2:
        return Refinement(values, values[-1], math.inf, math.nan, levels)
    return Refinement(values, *estimate, levels)
