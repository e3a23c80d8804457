r"""The analyses of continuous members: ``modes`` (closed form or finite elements) and
``response`` (harmonic point load, by modal superposition).

Forced response. A harmonic force F (or moment M_0, or torque) at x = a excites

.. math::

    w(x) = w_s(x) + \sum_n \phi_n(x)\,f_n\left[\frac{1}{\omega_n^2 - \Omega^2 +
    2 i \zeta \omega_n \Omega} - \frac{1}{\omega_n^2}\right],\qquad
    f_n = F \phi_n(a) + M_0 \phi_n'(a)

with mass-normalized modes phi_n (Rao, *Mechanical Vibrations*, 6th ed., section 8.5.4;
Meirovitch, *Fundamentals of Vibrations*, 2001, section 8.13). w_s is the exact static
deflection: the mode-acceleration form (Craig & Kurdila, *Fundamentals of Structural
Dynamics*, 2nd ed., section 14.5) whose truncated terms fall off like Omega^2 / omega_n^4,
so that a few dozen modes converge where the plain modal sum needs thousands (for a rod).
The static deflection under point loads is piecewise cubic (beam) or linear (rod), which
Hermite (linear) elements reproduce exactly: it comes from a small finite-element model with
a node at the load. A member with rigid-body modes has no static solution and takes the
plain sum. The convergence check compares the sum over all modes with the sum over half
of them.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Annotated, Any, Literal

import numpy as np
import pydantic
import scipy.sparse.linalg as spla
from pydantic import Field

from ..budget import require_memory
from ..errors import AnalysisError, ModelError, Problem
from ..results import Result, new_axes, value
from ..schema import CONFIG, analysis
from ..units import quantity
from .fem import (
    ROUNDOFF_LIMIT,
    AccuracyWarning,
    Attachment,
    ConvergedModes,
    converged_modes,
    roundoff_estimate,
    single_mesh,
)

__all__ = [
    "Convergence",
    "Member",
    "MemberModes",
    "MemberProperties",
    "MemberResponse",
    "PointMass",
    "Segment",
    "Spring",
    "convergence",
    "modes",
    "response",
]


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
class Spring:
    """A spring from the member to ground: translational and/or rotational."""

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
        return modes(self, **settings)

    def response(self, **settings: Any) -> MemberResponse:
        """Harmonic response to a point load; see :func:`aerovib.continuous.response`."""
        return response(self, **settings)

    def properties(self) -> MemberProperties:
        """Length, mass, wave speed and the lowest five natural frequencies."""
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


# -- a modal basis, whatever its source ----------------------------------------------------


@dataclass(frozen=True)
class _Basis:
    omega: np.ndarray
    shape: Any  # shape(x) -> (modes, points)
    slope: Any
    method: str
    beta: np.ndarray | None = None
    errors: np.ndarray | None = None
    meshes: list[int] | None = None
    rigid: int = 0
    nodes: Any = None  # nodes(i) -> positions (closed form), else found from samples
    pairs: Any = None  # pairs(index, x) -> mode index[i] at x[i]


def _method_problems(
    system: Member, method: str | None, elements: int | None, tolerance: float | None, lumped: bool
) -> list[Problem]:
    """``method = "analytic"``: a closed form exists, and no finite-element settings."""
    if method != "analytic":
        return []
    given = (("elements", elements), ("tolerance", tolerance), ("mass_matrix", lumped))
    bad = [key for key, v in given if v]
    if bad:
        return [Problem(bad[0], "is used only with method = 'fem'")]
    reason = system.analytic_reason()
    if reason is not None:
        return [Problem("method", f"'analytic': {reason}; use method = 'fem'")]
    return []


def _basis(
    system: Member,
    count: int,
    method: str | None,
    elements: int | None,
    tolerance: float | None,
    lumped: bool,
) -> _Basis:
    reason = system.analytic_reason()
    if method is None:
        method = "analytic" if reason is None and not (elements or tolerance or lumped) else "fem"
    if method == "analytic":
        m = system.analytic_modes(count)
        w = system.frequencies(m)
        return _Basis(
            w,
            m.shape,
            m.slope,
            "analytic",
            system.analytic_beta(m),
            rigid=int(np.count_nonzero(w == 0)),
            nodes=getattr(m, "closed_form_nodes", None),
            pairs=getattr(m, "pairs", None),
        )

    def build(n: int, base: int) -> Any:
        return system.fe_model(n, lumped, base=base)

    rate = system.fe_rate(lumped)
    if tolerance is None and elements is not None:
        found: ConvergedModes = single_mesh(build, elements, count, rate)
    else:
        start = elements or system.fe_start()
        found = converged_modes(build, count, tolerance or 1e-6, rate, start, 0.5)
    model, vectors = found.model, found.vectors
    if found.rigid_body_modes == 2:
        vectors = _canonical_rigid(model, vectors)
    lam = np.maximum(found.eigenvalues, 0.0)
    return _Basis(
        np.sqrt(lam),
        lambda x: model.interpolate(vectors, x),
        lambda x: model.interpolate(vectors, x, derivative=2 if model.dofs_per_node == 2 else 1),
        "fem",
        errors=found.errors,
        meshes=found.meshes,
        rigid=found.rigid_body_modes,
        pairs=lambda index, x: model.pairs(vectors, index, x),
    )


def _unresolved(system: Member, count: int, elements: int, lumped: bool) -> Problem | None:
    """A single mesh that cannot estimate the error of every mode asked for.

    The estimate compares the mesh with one of half as many elements; a mode that mesh
    does not have has no estimate, and a frequency from the mesh alone is no answer."""
    if elements > 4 * count + 8:  # half of it has more than 2 count + 4 elements: enough
        return None
    available = system.fe_model(max(1, elements // 2), lumped).free.size
    if available >= count:
        return None
    need = elements
    while need < 4 * count + 8:  # the fewest elements whose companion mesh has them all
        need += 1
        if system.fe_model(max(1, need // 2), lumped).free.size >= count:
            break
    plural = "s resolve" if elements > 1 else " resolves"
    return Problem(
        "elements",
        f"{elements} element{plural} {available} of the {count} modes asked for with an error "
        f"estimate; give elements >= {need}, or leave elements out to refine the mesh to a "
        "tolerance",
    )


def _too_fine(system: Member, elements: int, lumped: bool) -> Problem | None:
    """A mesh so fine that float64 round-off can take every digit of its lowest frequency.

    The a-priori bound ROUNDOFF_FACTOR eps kappa / 2 of :func:`fem.roundoff_estimate`
    (kappa = lambda_max / lambda_1, growing as N^4 for beam elements) above ROUNDOFF_LIMIT:
    no significant digit is guaranteed, whatever the discretization error."""
    fine = system.fe_model(elements, lumped)
    coarse = system.fe_model(max(16, system.fe_start()), lumped)
    kappa, bound = roundoff_estimate(fine, coarse)
    if bound <= ROUNDOFF_LIMIT:
        return None
    order = 4 if fine.dofs_per_node == 2 else 2  # kappa ~ N^4 (beam) or N^2 (wave)
    most = max(1, math.floor(elements * (ROUNDOFF_LIMIT / bound) ** (1 / order)))
    return Problem(
        "elements",
        f"a mesh of {elements:,} elements is too fine for double precision: its condition "
        f"number lambda_max / lambda_1 is about {kappa:.1e}, and round-off bounds its lowest "
        f"frequency only to {bound:.2g} (relative); give elements <= {most:,}, or leave "
        "elements out to refine the mesh to a tolerance",
    )


def _canonical_rigid(model: Any, vectors: np.ndarray) -> np.ndarray:
    """A free-free beam's two rigid-body modes as the closed form has them: a translation and
    a rotation about the centre of mass (M-orthonormal), not the solver's arbitrary pair."""
    translation = np.zeros(vectors.shape[0])
    translation[0::2] = 1.0
    rotation = np.zeros(vectors.shape[0])
    rotation[0::2], rotation[1::2] = model.nodes[-1] - model.nodes, -1.0  # w(0) > 0
    mass = model.mass
    out = vectors.copy()
    t, r = translation[model.free], rotation[model.free]
    t = t / math.sqrt(t @ (mass @ t))
    r = r - (t @ (mass @ r)) * t
    out[:, 0], out[:, 1] = 0.0, 0.0
    out[model.free, 0], out[model.free, 1] = t, r / math.sqrt(r @ (mass @ r))
    return out


def _nodal_points(
    basis: _Basis, length: float, count: int, sturm: bool = False, gyration: float | None = None
) -> list[np.ndarray]:
    """Interior zeros (0 < x < L) of each mode shape (a rigid-body rotation's pivot too).

    A closed form where the member has one (``basis.nodes``); otherwise the roots of the
    shape function itself (the closed form's, or the finite-element interpolant, Hermite for
    beams), bracketed on a grid and refined by bisection. A zero that falls on a grid point
    is caught: the brackets join successive samples that are clearly nonzero, so a run of
    samples at round-off level between two of opposite sign is one root. With ``sturm`` (a
    member whose mode n has n - 1 interior nodes, counting its rigid-body modes: see
    :meth:`Member.oscillatory`) the count is checked, and the grid refined until it holds.
    """
    if basis.nodes is not None:
        return [np.asarray(basis.nodes(i), float) for i in range(count)]
    index = np.arange(count)
    points = max(2001, 40 * count + 1)
    for _ in range(3):
        roots = _shape_roots(basis, length, index, points, gyration)
        if not sturm or all(roots[i].size == i for i in index):
            break
        points = 8 * points + 1
    else:
        bad = next(i for i in index if roots[i].size != i)
        raise AnalysisError(
            f"nodal points: mode {bad + 1} shows {roots[bad].size} interior nodes, where "
            f"Sturm's oscillation theorem requires {bad}"
        )
    return [roots.get(i, np.empty(0)) for i in range(count)]


def _shape_roots(
    basis: _Basis, length: float, index: np.ndarray, points: int, gyration: float | None
) -> dict[int, np.ndarray]:
    """Sign changes of each shape between clearly nonzero samples, refined by bisection.

    A mode without transverse motion (a Timoshenko beam's pure shear mode, w = 0, psi
    uniform, whose finite-element w is a discretization residue) has none: its kinetic
    energy in w is below 1e-9 of that in psi, rho A w^2 < 1e-9 rho I psi^2 (``gyration`` is
    rho I / rho A; None where there is no such mode). Modes are sampled a block at a time
    (memory stays bounded for thousands of modes)."""
    grid = np.linspace(0.0, length, points)
    moving = np.ones(index.size, bool)
    if gyration:
        coarse = np.linspace(0.0, length, max(201, 4 * index.size + 1))
        w2 = np.mean(basis.shape(coarse)[index] ** 2, axis=1)
        moving = w2 >= 1e-9 * gyration * np.mean(basis.slope(coarse)[index] ** 2, axis=1)
    mode, lo, hi = [], [], []
    for start in range(0, index.size, 32):
        block = index[start : start + 32]
        values = basis.pairs(np.repeat(block, points), np.tile(grid, block.size))
        values = values.reshape(block.size, points)
        peak = np.max(np.abs(values), axis=1, keepdims=True)
        clear = (np.abs(values) > 1e-9 * peak) & moving[start : start + 32, None]
        for row, (v, keep) in enumerate(zip(values, clear, strict=True)):
            where = np.flatnonzero(keep)
            change = np.flatnonzero(np.sign(v[where[:-1]]) != np.sign(v[where[1:]]))
            mode.append(np.full(change.size, block[row]))
            lo.append(grid[where[change]])
            hi.append(grid[where[change + 1]])
    mode, lo, hi = np.concatenate(mode), np.concatenate(lo), np.concatenate(hi)
    f_lo = basis.pairs(mode, lo)
    for _ in range(60):  # bisection, every bracket of every mode at once
        mid = 0.5 * (lo + hi)
        if np.all((mid == lo) | (mid == hi)):
            break
        f_mid = basis.pairs(mode, mid)
        same = np.sign(f_mid) == np.sign(f_lo)
        lo, f_lo = np.where(same, mid, lo), np.where(same, f_mid, f_lo)
        hi = np.where(same, hi, mid)
    roots = 0.5 * (lo + hi)
    return {int(i): np.sort(roots[mode == i]) for i in index}


# -- results ------------------------------------------------------------------------------


def _plot_shapes(ax: Any, positions: np.ndarray, shapes: np.ndarray, omega: np.ndarray) -> Any:
    for i, shape in enumerate(shapes[:6]):
        peak = np.max(np.abs(shape))
        label = f"mode {i + 1}: {omega[i] / (2 * math.pi):.4g} Hz"
        ax.plot(positions, shape / peak if peak else shape, label=label)
    ax.axhline(0, color="0.6", lw=0.6)
    ax.set_xlabel("position x [m]")
    ax.set_ylabel("mode shape (scaled to peak 1)")
    ax.legend(loc="best", fontsize="small")
    return ax


@dataclass(frozen=True)
class MemberModes(Result):
    """Natural frequencies and mode shapes of a string, rod, shaft or beam."""

    method: str = value("", "analytic (closed form) or fem (finite elements)")
    natural_frequencies_rad_s: np.ndarray = value("rad/s", "omega_n, rigid-body modes (0) first")
    natural_frequencies_hz: np.ndarray = value("Hz", "f_n = omega_n / 2 pi")
    fundamental_frequency_hz: float | None = value("Hz", "lowest nonzero natural frequency")
    rigid_body_modes: int = value("", "modes of zero frequency")
    positions: np.ndarray = value("m", "where the mode shapes are sampled")
    mode_shapes: np.ndarray = value("1/sqrt(kg)", "unit modal mass, one list per mode")
    nodal_points: list = value(
        "m",
        "interior zeros (0 < x < L) of each mode shape, one list per mode (ends are not "
        "listed; a free-free rigid-body rotation turns about the centre of mass)",
    )
    beta_l: np.ndarray | None = value(
        "", "beta_n L = (m omega_n^2 L^4 / EI)^(1/4) (beam) or omega_n L / c (closed form)"
    )
    error_estimates: np.ndarray | None = value(
        "", "bound on the relative error of each frequency (fem)"
    )
    elements: int | None = value("", "elements of the finest mesh (fem)")
    meshes: list | None = value("", "elements of each mesh solved (fem)", table=False)
    buckling_load: float | None = value(
        "N", "critical axial compression P_cr of the beam (given with axial_force)"
    )
    buckling_load_error: float | None = value(
        "", "bound on the relative error of buckling_load (0: closed form)"
    )

    def plot(self, ax: Any = None) -> Any:
        """The first six mode shapes, each scaled to a peak of 1."""
        ax = new_axes(ax)
        _plot_shapes(ax, self.positions, self.mode_shapes, self.natural_frequencies_rad_s)
        ax.set_title(f"Mode shapes ({self.method})")
        return ax


@dataclass(frozen=True)
class MemberProperties(Result):
    """The properties of a string, rod, shaft or beam."""

    kind: str = value("", "string, rod, shaft or beam")
    length: float = value("m", "total length")
    mass: float = value("kg", "mass of the member (without point masses)")
    wave_speed: float | None = value("m/s", "c = sqrt(s / mu) (uniform second-order members)")
    method: str = value("", "how the frequencies below were found")
    natural_frequencies_rad_s: np.ndarray = value("rad/s", "the lowest five omega_n")
    natural_frequencies_hz: np.ndarray = value("Hz", "the lowest five f_n")
    fundamental_frequency_hz: float | None = value("Hz", "lowest nonzero natural frequency")
    modes: Any = value("", "the lowest five modes", table=False)

    def to_dict(self, path: str = "", arrays: dict | None = None) -> dict:
        d = super().to_dict(path, arrays)
        d.pop("modes")
        return d

    def plot(self, ax: Any = None) -> Any:
        """The lowest five mode shapes."""
        ax = new_axes(ax)
        m = self.modes
        _plot_shapes(ax, m.positions, m.mode_shapes, m.natural_frequencies_rad_s)
        ax.set_title(f"{self.kind}: lowest modes ({self.method})")
        return ax


Count = Annotated[int, Field(ge=1, le=100_000)]


SAMPLE_BYTES = 21 * 8
"""Peak memory per mode per sampled point of a mode shape [bytes] (measured: 20.3 x 8 for
the beam's closed form, about 7 x 8 for finite elements)."""


MESH_BYTES = 4000
"""Peak memory per element of a mesh given by ``elements`` [bytes], with its companion meshes
of half and a quarter as many elements (measured: 2.6 kB per element for a 20,000-element
beam, 5 modes: matrices, factorization, eigenvectors)."""


def _memory_problems(
    system: Member,
    count: int,
    points: int,
    key: str,
    fem: bool,
    nodal: bool = True,
    elements: int | None = None,
) -> list[Problem]:
    """Mode shapes sampled at ``points``, (``nodal``) the nodal-point search of
    _nodal_points (all but the closed forms of strings, rods and shafts, whose nodes are
    known), and the mesh of ``elements`` when it is given."""
    searched = nodal and (fem or system.analytic_reason() is not None or system.kind == "beam")
    grid = max(2001, 40 * count + 1) if searched else 0
    try:
        what = f"{count:,} modes sampled at {points + grid:,} points"
        require_memory(SAMPLE_BYTES * count * (points + grid), what, key)
        if elements is not None:
            mesh = f"a mesh of {elements:,} elements (with its half and quarter meshes)"
            require_memory(MESH_BYTES * elements, mesh, "elements")
    except ModelError as error:
        return error.problems
    return []


def _modes_problems(system: Member, settings: Mapping[str, Any]) -> list[Problem]:
    """The method's settings (see _method_problems), a mesh fine enough for count, and the
    memory of the modes."""
    lumped = settings["mass_matrix"] == "lumped"
    elements = settings["elements"]
    problems = _method_problems(system, settings["method"], elements, settings["tolerance"], lumped)
    if not problems and elements is not None:
        unresolved = _unresolved(system, settings["count"], elements, lumped)
        problems += [unresolved] if unresolved else []
    problems = problems or _memory_problems(
        system,
        settings["count"],
        settings["points"],
        "count",
        settings["method"] == "fem" or bool(elements or settings["tolerance"]),
        elements=elements,
    )
    if not problems and elements is not None:
        fine = _too_fine(system, elements, lumped)
        problems += [fine] if fine else []
    return problems


@analysis(check=_modes_problems)
def modes(
    system: Member,
    *,
    count: Count = 5,
    method: Literal["analytic", "fem"] | None = None,
    elements: Annotated[int, Field(ge=1, le=5_000_000)] | None = None,
    tolerance: Annotated[float, Field(gt=0, lt=0.1)] | None = None,
    mass_matrix: Literal["consistent", "lumped"] = "consistent",
    points: Annotated[int, Field(ge=2, le=100_001)] = 201,
) -> MemberModes:
    """Natural frequencies, mode shapes and nodal points, in closed form or by finite elements.

    Parameters
    ----------
    system : String, Rod, Shaft or Beam
    count : int
        Number of modes, rigid-body modes included.
    method : {"analytic", "fem"}, optional
        Default: the closed form where one exists (uniform member), else finite elements.
    elements : int, optional
        Finite elements of one mesh (with ``tolerance``: of the first mesh).
    tolerance : float, optional
        Relative accuracy wanted on every frequency (finite elements; default 1e-6): meshes
        are refined and extrapolated until each frequency's error bound meets it.
    mass_matrix : {"consistent", "lumped"}
        Finite-element mass matrix.
    points : int
        Samples of each mode shape along the member.

    Returns
    -------
    MemberModes

    Examples
    --------
    >>> from aerovib.continuous import Beam
    >>> beam = Beam(length=1, youngs_modulus=1, second_moment=1, mass_per_length=1)
    >>> [round(float(b), 6) for b in beam.modes(count=2).beta_l]  # clamped-free
    [1.875104, 4.694091]
    """
    lumped = mass_matrix == "lumped"
    basis = _basis(system, count, method, elements, tolerance, lumped)
    n = basis.omega.size
    x = np.linspace(0.0, system.total_length, points)
    elastic = basis.omega[basis.omega > 0]
    return MemberModes(
        method=basis.method,
        natural_frequencies_rad_s=basis.omega,
        natural_frequencies_hz=basis.omega / (2 * math.pi),
        fundamental_frequency_hz=float(elastic[0] / (2 * math.pi)) if elastic.size else None,
        rigid_body_modes=basis.rigid,
        positions=x,
        mode_shapes=basis.shape(x),
        nodal_points=_nodal_points(
            basis, system.total_length, n, system.oscillatory(), system.gyration()
        ),
        beta_l=basis.beta,
        error_estimates=basis.errors,
        elements=basis.meshes[-1] if basis.meshes else None,
        meshes=basis.meshes,
        **_buckling(system),
    )


def _buckling(system: Member) -> dict[str, float | None]:
    """buckling_load and its error, for a beam given an axial force."""
    if not getattr(system, "axial_force", 0.0):
        return {"buckling_load": None, "buckling_load_error": None}
    load, error, _ = system.buckling()
    return {"buckling_load": load, "buckling_load_error": error}


# -- forced response -----------------------------------------------------------------------


@dataclass(frozen=True)
class MemberResponse(Result):
    """Steady harmonic response of a member to a point load, by modal superposition."""

    frequency_rad_s: np.ndarray = value("rad/s", "forcing frequencies Omega")
    frequency_hz: np.ndarray = value("Hz", "Omega / 2 pi")
    load_position: float = value("m", "where the load acts")
    positions: np.ndarray = value("m", "where the response is sampled")
    amplitude: np.ndarray = value("m", "|w(x)|, one list per frequency")
    phase: np.ndarray = value("rad", "phase lag of w(x) behind the load, one list per frequency")
    response_position: float = value("m", "the point of response_amplitude")
    response_amplitude: np.ndarray = value("m", "|w| at response_position, per frequency")
    response_phase: np.ndarray = value("rad", "phase lag at response_position, per frequency")
    modes_used: int = value("", "modes in the superposition")
    truncation_error: float = value("", "relative change from half as many modes")
    static_correction: bool = value("", "whether the exact static deflection was added")
    natural_frequencies_rad_s: np.ndarray = value("rad/s", "omega_n of the modes used")
    unit: str = value("", "unit of the displacement (m, or rad for a shaft)", table=False)

    def plot(self, ax: Any = None) -> Any:
        """The FRF at response_position (a sweep), or the deflection shape (one frequency)."""
        ax = new_axes(ax)
        if self.frequency_rad_s.size > 1:
            ax.semilogy(self.frequency_hz, self.response_amplitude, color="C0")
            for w in self.natural_frequencies_rad_s:
                f = w / (2 * math.pi)
                if self.frequency_hz[0] <= f <= self.frequency_hz[-1]:
                    ax.axvline(f, color="0.7", lw=0.6, ls=":")
            ax.set_xlabel("frequency [Hz]")
            ax.set_ylabel(f"amplitude at x = {self.response_position:.4g} m [{self.unit}]")
            ax.set_title("Frequency response (modal superposition)")
        else:
            ax.plot(self.positions, self.amplitude[0], color="C0")
            ax.axvline(self.load_position, color="C3", lw=0.8, ls="--", label="load")
            ax.set_xlabel("position x [m]")
            ax.set_ylabel(f"amplitude [{self.unit}]")
            ax.set_title(f"Deflection at {self.frequency_hz[0]:.4g} Hz")
            ax.legend(loc="best")
        return ax


def _static(system: Member, position: float, force: float, moment: float) -> Any:
    """The exact static deflection under the point load (a FE model with a node there)."""
    if not hasattr(system, "fe_model"):
        return None
    model = system.fe_model(64, False, extra=(Attachment(position),))
    if model.rigid_body_modes:
        return None
    load = np.zeros(model.nodes.size * model.dofs_per_node)
    node = int(np.argmin(np.abs(model.nodes - position)))
    load[model.dofs_per_node * node] += force
    if model.dofs_per_node == 2:
        load[2 * node + 1] += moment
    u = np.zeros_like(load)
    u[model.free] = spla.spsolve(model.stiffness.tocsc(), load[model.free])
    return lambda x: model.interpolate(u[:, None], x)[0]


def _response_problems(system: Member, settings: Mapping[str, Any]) -> list[Problem]:
    """The load of this kind of member, one frequency or a range, positions on the member."""
    problems = []
    get = settings.__getitem__
    force, moment, torque = get("force"), get("moment"), get("torque")
    frequency, low, high = get("frequency"), get("frequency_min"), get("frequency_max")
    shaft = system.kind == "shaft"
    if shaft and force:
        problems.append(Problem("force", "is not used by a shaft (give torque)"))
    if not shaft and torque:
        problems.append(Problem("torque", f"is for shafts; a {system.kind} takes force"))
    if system.kind != "beam" and moment:
        problems.append(Problem("moment", f"is for beams; a {system.kind} takes force"))
    load = torque if shaft else force
    if not load and not moment:
        problems.append(Problem("torque" if shaft else "force", "give a nonzero load"))
    if frequency is not None and (low is not None or high is not None):
        problems.append(Problem("frequency", "give frequency or frequency_min/max, not both"))
    if frequency is None and high is None:
        problems.append(Problem("frequency", "is required (or frequency_min and frequency_max)"))
    if high is not None and (low or 0.0) >= high:
        problems.append(Problem("frequency_max", "must exceed frequency_min"))
    length = system.total_length
    for key in ("position", "response_position"):
        x = get(key)
        if x is not None and x > length * (1 + 1e-12):
            problems.append(Problem(key, f"must lie on the member, 0 to {length:g} m (got {x:g})"))
    problems += _method_problems(system, get("method"), get("elements"), None, False)
    modes, points = get("modes") or 2000, 1 if frequency is not None else get("points")
    samples = get("samples") + 1
    try:  # complex sums over modes x frequencies, responses over frequencies x samples
        what = f"{modes:,} modes at {points:,} frequencies and {samples:,} positions"
        require_memory(16 * 4 * points * (modes + samples), what, "points")
    except ModelError as error:
        problems += error.problems
    fem = get("method") == "fem"
    return problems + _memory_problems(system, modes, samples, "modes", fem, nodal=False)


@analysis(check=_response_problems)
def response(
    system: Member,
    *,
    frequency: quantity("frequency", "nonnegative") | None = None,
    frequency_min: quantity("frequency", "nonnegative") | None = None,
    frequency_max: quantity("frequency", "positive") | None = None,
    points: Annotated[int, Field(ge=2, le=100_000)] = 400,
    force: quantity("force") = 0.0,
    moment: quantity("torque") = 0.0,
    torque: quantity("torque") = 0.0,
    position: quantity("length", "nonnegative") | None = None,
    response_position: quantity("length", "nonnegative") | None = None,
    damping_ratio: Annotated[float, Field(ge=0, lt=1)] = 0.0,
    modes: Annotated[int, Field(ge=1, le=20_000)] | None = None,
    method: Literal["analytic", "fem"] | None = None,
    elements: Annotated[int, Field(ge=1, le=5_000_000)] | None = None,
    samples: Annotated[int, Field(ge=2, le=10_001)] = 101,
) -> MemberResponse:
    """Steady response to a harmonic point force (moment, torque), by modal superposition.

    Parameters
    ----------
    system : String, Rod, Shaft or Beam
    frequency : float or str [rad/s], optional
        One forcing frequency; or a sweep from ``frequency_min`` to ``frequency_max``.
    frequency_min, frequency_max : float or str [rad/s], optional
    points : int
        Frequencies in a sweep.
    force : float or str [N]
        Transverse (string, beam) or axial (rod) force amplitude.
    moment : float or str [N m]
        Bending moment amplitude (beam).
    torque : float or str [N m]
        Torque amplitude (shaft).
    position : float or str [m], optional
        Where the load acts; default the free end x = L if it is free, else mid-span.
    response_position : float or str [m], optional
        The point of the FRF; default the load position.
    damping_ratio : float
        Modal damping ratio zeta, the same for every mode.
    modes : int, optional
        Modes in the sum; default every mode up to 4 times the highest forcing frequency
        (at least 40).
    method : {"analytic", "fem"}, optional
    elements : int, optional
        Finite elements (method = "fem").
    samples : int
        Positions where the response is sampled.

    Returns
    -------
    MemberResponse
    """
    shaft = system.kind == "shaft"
    load = torque if shaft else force
    length = system.total_length
    if frequency is not None:
        omega = np.array([frequency])
    else:
        omega = np.linspace(frequency_min or 0.0, frequency_max, points)
    if position is None:
        position = length if system.ends()[1] in ("free", "sliding") else length / 2
    if response_position is None:
        response_position = position

    count = modes or 40
    if elements is None and (method == "fem" or system.analytic_reason() is not None):
        elements = 400  # one mesh (the modes' errors matter less than the truncation here)
    while True:
        basis = _basis(system, count, method, elements, None, False)
        if modes or basis.omega[-1] >= 4 * omega.max() or count >= 2000:
            break
        count *= 2
    if basis.rigid and omega.min() == 0:
        key = "frequency" if frequency is not None else "frequency_min"
        raise ModelError(
            Problem(key, "must be above 0: the member has rigid-body modes (no static solution)")
        )
    n = basis.omega.size
    x = np.linspace(0.0, length, samples)
    at = np.array([position])
    f_n = load * basis.shape(at)[:, 0] + moment * basis.slope(at)[:, 0]
    where = np.concatenate([x, [response_position]])
    shapes = basis.shape(where)  # (modes, points)
    static = _static(system, position, load, moment) if basis.rigid == 0 else None
    w2 = basis.omega**2

    def superpose(k: int) -> np.ndarray:
        denom = (
            w2[:k, None]
            - omega[None, :] ** 2
            + 2j * damping_ratio * basis.omega[:k, None] * omega[None, :]
        )
        with np.errstate(divide="ignore", invalid="ignore"):
            h = 1.0 / denom
            if static is not None:
                h = h - 1.0 / w2[:k, None]
        out = np.einsum("mp,m,mf->fp", shapes[:k], f_n[:k], h)
        if static is not None:
            out = out + static(where)[None, :]
        return out

    full = superpose(n)
    half = superpose(max(1, n // 2))
    scale = np.nanmax(np.abs(full)) if np.any(np.isfinite(full)) else 1.0
    with np.errstate(invalid="ignore"):
        change = np.abs(full - half)
        trunc = float(np.nanmax(change[np.isfinite(change)]) / scale) if scale else 0.0
    phase = -np.angle(full)
    return MemberResponse(
        frequency_rad_s=omega,
        frequency_hz=omega / (2 * math.pi),
        load_position=position,
        positions=x,
        amplitude=np.abs(full[:, :-1]),
        phase=phase[:, :-1],
        response_position=response_position,
        response_amplitude=np.abs(full[:, -1]),
        response_phase=phase[:, -1],
        modes_used=n,
        truncation_error=trunc,
        static_correction=static is not None,
        natural_frequencies_rad_s=basis.omega,
        unit=system.dimension_unit,
    )


# -- convergence of the finite elements ----------------------------------------------------


@dataclass(frozen=True)
class Convergence(Result):
    """Finite-element frequencies against the reference on a sequence of meshes."""

    elements: np.ndarray = value("", "elements of each mesh")
    relative_errors: np.ndarray = value("", "|omega_h / omega - 1|, one list per mesh")
    observed_rates: np.ndarray = value("", "log2 of successive error ratios, one list per step")
    theoretical_rate: int = value("", "the eigenvalue error order of the element, h^r")
    reference: str = value("", "closed form, or a finite-element run to 1e-10")

    def plot(self, ax: Any = None) -> Any:
        """Relative error of each frequency against the number of elements (log-log)."""
        ax = new_axes(ax)
        n = self.elements.astype(float)
        for i in range(self.relative_errors.shape[1]):
            ax.loglog(n, self.relative_errors[:, i], "o-", label=f"mode {i + 1}")
        e0 = np.nanmax(self.relative_errors[0])
        ax.loglog(
            n,
            e0 * (n / n[0]) ** -self.theoretical_rate,
            "k--",
            lw=0.8,
            label=f"h^{self.theoretical_rate}",
        )
        ax.set_xlabel("elements")
        ax.set_ylabel("relative error of the frequency")
        ax.set_title(f"Finite-element convergence (reference: {self.reference})")
        ax.legend(loc="best", fontsize="small")
        return ax


def convergence(
    system: Member,
    count: int = 3,
    elements: tuple[int, ...] = (4, 8, 16, 32, 64),
    mass_matrix: str = "consistent",
) -> Convergence:
    """How the finite-element frequencies of ``system`` converge as its mesh is refined.

    Parameters
    ----------
    system : String, Rod, Shaft or Beam
    count : int
        Modes compared.
    elements : tuple of int
        The meshes (nested: each a multiple of the first).
    mass_matrix : {"consistent", "lumped"}

    Returns
    -------
    Convergence
        Errors against the closed form (or, without one, a run to a tolerance of 1e-10, or
        as close as round-off allows),
        the observed rates and the theoretical one; ``plot()`` draws them.

    Examples
    --------
    >>> from aerovib.continuous import Beam
    >>> study = convergence(Beam(length=1, youngs_modulus=1, second_moment=1, mass_per_length=1))
    >>> bool(abs(study.observed_rates[-1][0] - 4) < 0.1)  # Hermite elements: h^4
    True
    """
    lumped = mass_matrix == "lumped"
    if system.analytic_reason() is None:
        exact = _basis(system, count, "analytic", None, None, False).omega
        reference = "closed form"
    else:
        with warnings.catch_warnings():  # as close to 1e-10 as round-off allows
            warnings.simplefilter("ignore", AccuracyWarning)
            exact = _basis(system, count, "fem", None, 1e-10, False).omega
        reference = "fem, tolerance 1e-10"
    base = min(elements)
    errors = []
    for n in elements:
        lam = system.fe_model(n, lumped, base=base).solve(count)[0]
        with np.errstate(divide="ignore", invalid="ignore"):
            errors.append(np.abs(np.sqrt(np.maximum(lam, 0)) / exact - 1))
    errors = np.array(errors)
    ratio = np.array(elements[1:], float) / np.array(elements[:-1], float)
    with np.errstate(divide="ignore", invalid="ignore"):
        rates = np.log(errors[:-1] / errors[1:]) / np.log(ratio)[:, None]
    return Convergence(
        elements=np.array(elements),
        relative_errors=errors,
        observed_rates=rates,
        theoretical_rate=system.fe_rate(lumped),
        reference=reference,
    )
