r"""The Rayleigh-Ritz method: admissible functions, energy integrals, and the exact references.

A continuous member (string, rod, shaft, Euler-Bernoulli beam) with point masses, rotary
inertias and springs to ground has the energy functionals

.. math::

    U[w] = \tfrac12 \int_0^L s(x)\,(w^{(r)})^2\,dx + \tfrac12 \sum_i k_i w(a_i)^2
           + \tfrac12 \sum_i k_{\theta i} w'(a_i)^2, \qquad
    T^*[w] = \tfrac12 \int_0^L \mu(x)\,w^2\,dx + \tfrac12 \sum_i M_i w(a_i)^2
             + \tfrac12 \sum_i J_i w'(a_i)^2

with r = 2, s = EI, mu = m for a beam and r = 1, s = T, EA or GJ, mu = rho_l, rho A or
rho I_p for a string, rod or shaft (for which M_i is a mass or a disk's inertia and k_i a
spring of the matching kind). With w = sum_j q_j phi_j over n *admissible* functions (each
satisfying the geometric boundary conditions: w = 0 at a clamped, pinned or fixed end,
w' = 0 at a clamped or sliding end) the stationary values of U / T* solve

.. math::

    K q = \omega^2 M q, \qquad K_{ij} = 2U[\phi_i, \phi_j], \quad M_{ij} = 2T^*[\phi_i, \phi_j]

and each Ritz frequency omega_j^(n) is an upper bound of the exact omega_j that falls
monotonically as functions are added to a nested family (the inclusion principle: Rao,
*Mechanical Vibrations*, 6th ed., section 8.8; Meirovitch, *Fundamentals of Vibrations*,
2001, chapter 8). The integrals are Gauss-Legendre sums on each uniform segment,
exact for the polynomial family.

Families (xi = x / L), each hierarchical (n terms are the first n of n + 1 terms):

* ``polynomial``: all polynomials satisfying the geometric conditions, nested by degree. The
  lowest are the admissible cubics (beams) or straight lines (second-order members), built
  from monomials by a nested null space of the end conditions; above them come *bubbles*
  with zero end values (and slopes): psi_j'' proportional to the Legendre polynomial
  P_j(2 xi - 1) for beams, psi_k' proportional to P_(k-1) for the others -- the integrated
  Legendre functions of the p-version of finite elements (Szabo & Babuska, *Finite Element
  Analysis*, 1991, section 3.1). For a uniform member their stiffness matrix is diagonal,
  so any number of terms stays well conditioned. For a cantilever, n terms span
  {xi^2, ..., xi^(n+1)}, the textbook choice.
* ``trigonometric``: for strings, rods and shafts, and for beams whose ends are all pinned
  or sliding, the modes of the uniform string with the same geometric conditions
  (sin k pi xi, sin (k - 1/2) pi xi, cos (k - 1/2) pi xi or cos k pi xi); otherwise the
  admissible cubics followed by psi_k = (1 - cos k pi xi) / (k pi)^2 plus, for odd k, the
  cubic 24 (xi^3 / 6 - xi^2 / 4) / (k pi)^2 that makes psi_k(1) = psi_k'(1) = 0
  (psi_k'' = cos k pi xi minus its projection on {1, xi}: complete in the admissible space).

An mdof system takes *load-dependent Ritz vectors* (Wilson, Yuan & Dickens, *Earthquake
Eng. Struct. Dyn.* 10 (1982) 813): x_1 = K^-1 M 1 (the static deflection under the weights),
x_(j+1) = K^-1 M x_j, M-orthonormalized (a Krylov sequence), or the user's vectors.

The exact references (:func:`reference_modes`) are the closed-form modes of a uniform member
(:mod:`aerovib.continuous`), its finite-element modes converged to 1e-9 otherwise, and the
modal analysis of an mdof system.
"""

from __future__ import annotations

import itertools
import math
import warnings
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Annotated, Any, Literal

import numpy as np
import numpy.polynomial.legendre as leg
from pydantic import Field

from ..continuous import AccuracyWarning, Beam, Rod, Shaft, String
from ..continuous import modes as member_modes
from ..continuous.fem import Attachment
from ..errors import AnalysisError, ModelError, Problem
from ..mdof import MDOF, undamped_modes
from ..numerics import eigen
from ..results import Result, new_axes, value
from ..schema import analysis

ApproximableSystem = MDOF | String | Rod | Shaft | Beam
"""The systems every approximate method takes (the first parameter's annotation, which
:mod:`aerovib.schema` checks): an mdof system or a continuous member."""

__all__ = [
    "FAMILIES",
    "REFERENCE_TOLERANCE",
    "AdmissibleFunctions",
    "ApproximableSystem",
    "MemberForms",
    "Reference",
    "RitzResult",
    "admissible_functions",
    "member_forms",
    "rayleigh_ritz",
    "reference_modes",
]

FAMILIES = ("polynomial", "trigonometric")
"""Admissible-function families for strings, rods, shafts and beams."""

REFERENCE_TOLERANCE = 1e-9
"""Relative accuracy asked of the finite elements when a member has no closed form."""

TABLE_MODES = 10
"""Modes followed in the convergence table."""

MAX_FEM_REFERENCE = 20
"""Modes of a member without a closed form given an exact (finite-element) reference."""

_CONSTRAINED = {
    # end -> (value fixed, slope fixed)
    "clamped": (True, True),
    "pinned": (True, False),
    "sliding": (False, True),
    "fixed": (True, False),
    "free": (False, False),
}


# -- which systems, and the exact references ------------------------------------------------


def is_member(system: Any) -> bool:
    """True for a string, rod, shaft or beam (a continuous member)."""
    return hasattr(system, "intervals") and hasattr(system, "attachments")


def system_problems(system: Any, method: str) -> list[Problem]:
    """Empty when ``system`` is an mdof system or an Euler-Bernoulli member, else why not.

    Every approximate method's cross-key check starts with it (:mod:`aerovib.schema`).
    """
    if isinstance(system, MDOF):
        return []
    if not is_member(system):
        return [Problem("kind", f"{method} is for mdof systems, strings, rods, shafts and beams")]
    if getattr(system, "theory", "euler_bernoulli") != "euler_bernoulli":
        return [
            Problem(
                "kind",
                f"{method} uses Euler-Bernoulli beam theory "
                f"(the beam has theory = {system.theory!r})",
            )
        ]
    return []


@dataclass(frozen=True)
class Reference:
    """The exact modes an approximation is compared with.

    Attributes
    ----------
    frequencies_rad_s : ndarray
        The lowest natural frequencies, rigid-body modes (0) first.
    rigid_body_modes : int
    method : str
        ``analytic`` (closed form), ``fem`` (finite elements converged to
        :data:`REFERENCE_TOLERANCE`) or ``modal`` (mdof modal analysis).
    shapes : ndarray
        Mode shapes, one row per mode: sampled at ``positions`` (members, unit modal mass) or
        per DOF (mdof, mass-normalized).
    positions : ndarray or None
        Where member shapes are sampled [m].
    """

    frequencies_rad_s: np.ndarray
    rigid_body_modes: int
    method: str
    shapes: np.ndarray
    positions: np.ndarray | None = None

    def elastic(self, index: int = 0) -> float | None:
        """The ``index``-th nonzero frequency, or None when not computed."""
        w = self.frequencies_rad_s[self.rigid_body_modes :]
        return float(w[index]) if index < w.size else None

    def elastic_shape(self, index: int = 0) -> np.ndarray | None:
        i = self.rigid_body_modes + index
        return self.shapes[i] if i < self.shapes.shape[0] else None


def reference_modes(system: Any, count: int, points: int = 201) -> Reference:
    """The lowest ``count`` exact modes of an mdof system or a member (module docstring).

    Raises
    ------
    AnalysisError
        The eigen-solver or the finite elements failed.
    """
    if isinstance(system, MDOF):
        big = system.is_sparse and system.dof > eigen.DENSE_SIZE
        modes = undamped_modes(system, count=min(count, system.dof) if big else None)
        k = min(count, modes.count)
        return Reference(
            modes.frequencies_rad_s[:k],
            min(modes.rigid_body_modes, k),
            "modal",
            modes.shapes[:, :k].T,
        )
    analytic = system.analytic_reason() is None
    if not analytic:
        count = min(count, MAX_FEM_REFERENCE)
    with warnings.catch_warnings():  # round-off may stop a mode short of 1e-9: still exact enough
        warnings.simplefilter("ignore", AccuracyWarning)
        found = member_modes.function(
            system,
            count=count,
            method="analytic" if analytic else "fem",
            tolerance=None if analytic else REFERENCE_TOLERANCE,
            points=points,
        )
    return Reference(
        found.natural_frequencies_rad_s,
        found.rigid_body_modes,
        found.method,
        found.mode_shapes,
        found.positions,
    )


def rigid_body_count(system: Any) -> int:
    """How many rigid-body modes an mdof system or a member has (its K is singular)."""
    if isinstance(system, MDOF):
        if system.pencil.shift() == 0:
            return 0
        big = system.is_sparse and system.dof > eigen.DENSE_SIZE
        return undamped_modes(system, count=min(10, system.dof) if big else None).rigid_body_modes
    return int(system.fe_model(1).rigid_body_modes)


def fundamental_reference(system: Any, points: int = 2) -> Reference:
    """The exact modes up to the first elastic one (rigid-body modes first)."""
    count = rigid_body_count(system) + 1
    if isinstance(system, MDOF):
        count = min(count, system.dof)
    return reference_modes(system, count, points)


def padded(values: np.ndarray, size: int) -> np.ndarray:
    """``values`` cut or padded with NaN (null: not computed) to ``size`` entries."""
    out = np.full(size, np.nan)
    k = min(size, np.size(values))
    out[:k] = np.asarray(values, float)[:k]
    return out


def relative_errors(estimate: np.ndarray, exact: np.ndarray | None) -> np.ndarray | None:
    """(estimate - exact) / exact, NaN where the exact value is 0 or unknown."""
    if exact is None:
        return None
    estimate = np.asarray(estimate, float)
    out = np.full(estimate.shape, np.nan)
    k = min(estimate.size, np.size(exact))
    ex = np.asarray(exact, float)[:k]
    with np.errstate(divide="ignore", invalid="ignore"):
        out[:k] = np.where(ex > 0, (estimate[:k] - ex) / ex, np.nan)
    return out


# -- energy integrals of a member -------------------------------------------------------------


@dataclass(frozen=True)
class MemberForms:
    """What the energy functionals of a member need (module docstring).

    Attributes
    ----------
    length : float [m]
    order : int
        Highest derivative in the strain energy: 2 (beam) or 1 (string, rod, shaft).
    ends : (str, str)
        ``clamped | pinned | sliding | free`` (beam) or ``fixed | free`` (others).
    breaks : ndarray
        Segment boundaries 0 = b_0 < ... < b_p = L [m].
    stiffness, mass : ndarray
        s and mu of each segment.
    attachments : list of Attachment
        Point masses, inertias and springs (tip bodies included).
    symbol : str
        The displacement's letter in messages: w (beam, string), u (rod), theta (shaft).
    """

    length: float
    order: int
    ends: tuple[str, str]
    breaks: np.ndarray
    stiffness: np.ndarray
    mass: np.ndarray
    attachments: tuple[Attachment, ...]
    symbol: str

    def quadrature(
        self, points: int, panels: int = 1, extra: Sequence[float] = ()
    ) -> tuple[np.ndarray, ...]:
        """Gauss-Legendre nodes and weights on every segment (split into ``panels``, and at the
        positions ``extra``), with s and mu at each node."""
        cuts = np.unique(np.concatenate([self.breaks, np.asarray(extra, float)]))
        cuts = cuts[(cuts >= 0) & (cuts <= self.length)]
        edges = np.concatenate(
            [np.linspace(a, b, panels + 1)[:-1] for a, b in itertools.pairwise(cuts)]
            + [[self.length]]
        )
        t, w = np.polynomial.legendre.leggauss(points)
        half = np.diff(edges)[:, None] / 2
        x = (edges[:-1, None] + half * (t[None, :] + 1)).ravel()
        weights = (half * w[None, :]).ravel()
        seg = np.clip(np.searchsorted(self.breaks, x, side="right") - 1, 0, self.stiffness.size - 1)
        return x, weights, self.stiffness[seg], self.mass[seg]

    def gram(
        self,
        evaluate: Callable[[np.ndarray, int], np.ndarray],
        points: int,
        panels: int = 1,
        extra: Sequence[float] = (),
    ) -> tuple[np.ndarray, np.ndarray]:
        """K and M of the functions ``evaluate(x, derivative) -> (functions, len(x))``, by
        Gauss-Legendre on each segment (split into ``panels`` and at ``extra``)."""
        x, w, s, mu = self.quadrature(points, panels, extra)
        values = evaluate(x, 0)
        strains = evaluate(x, self.order)
        K = (strains * (w * s)) @ strains.T
        M = (values * (w * mu)) @ values.T
        for a in self.attachments:
            at = np.array([a.position])
            v = evaluate(at, 0)[:, 0]
            if self.order == 2:
                slope = evaluate(at, 1)[:, 0]
                K += a.stiffness * np.outer(v, v) + a.rotational_stiffness * np.outer(slope, slope)
                M += a.mass * np.outer(v, v) + a.inertia * np.outer(slope, slope)
            else:  # a shaft's disks and torsional springs sit in the same slots (fem.py)
                K += (a.stiffness + a.rotational_stiffness) * np.outer(v, v)
                M += (a.mass + a.inertia) * np.outer(v, v)
        return (K + K.T) / 2, (M + M.T) / 2

    def constraints(self) -> list[tuple[float, int, str]]:
        """The geometric conditions as (position, derivative, text): w(0) = 0, w'(L) = 0, ..."""
        out = []
        for end, x, name in ((self.ends[0], 0.0, "0"), (self.ends[1], self.length, "L")):
            fixed_value, fixed_slope = _CONSTRAINED[end]
            if fixed_value:
                out.append((x, 0, f"{self.symbol}({name}) = 0"))
            if fixed_slope and self.order == 2:
                out.append((x, 1, f"{self.symbol}'({name}) = 0"))
        return out


def member_forms(system: Any) -> MemberForms:
    """The :class:`MemberForms` of a string, rod, shaft or beam."""
    pieces = system.intervals()
    breaks = np.concatenate([[0.0], np.cumsum([p.length for p in pieces])])
    beam = system.kind == "beam"
    symbol = {"beam": "w", "string": "w", "rod": "u", "shaft": "theta"}.get(system.kind, "w")
    return MemberForms(
        length=float(breaks[-1]),
        order=2 if beam else 1,
        ends=tuple(system.ends()),
        breaks=breaks,
        stiffness=np.array([p.stiffness for p in pieces], float),
        mass=np.array([p.mass for p in pieces], float),
        attachments=tuple(system.attachments()),
        symbol=symbol,
    )


# -- admissible functions ---------------------------------------------------------------------


def _nested_null_space(rows: np.ndarray) -> np.ndarray:
    """Columns c_j with rows @ c_j = 0, orthonormal, nested: c_j uses only the first m_j
    coordinates, m_j nondecreasing, and the first j columns span every admissible c that
    uses no more coordinates than c_j does."""
    n = rows.shape[1]
    norms = np.linalg.norm(rows, axis=1, keepdims=True)
    rows = rows / np.where(norms > 0, norms, 1.0)
    basis = np.zeros((n, 0))
    for m in range(1, n + 1):
        a = rows[:, :m]
        if a.shape[0]:
            _, s, vt = np.linalg.svd(a)
            rank = int(np.sum(s > 1e-10))
            null = vt[rank:].T
        else:
            null = np.eye(m)
        if null.shape[1] == 0:
            continue
        current = basis[:m]
        residual = null - current @ (current.T @ null)
        u, s, _ = np.linalg.svd(residual, full_matrices=False)
        new = u[:, s > 1e-8]
        if new.shape[1]:
            basis = np.hstack([basis, np.vstack([new, np.zeros((n - m, new.shape[1]))])])
    return basis


def _monomial_derivatives(xi: np.ndarray, count: int, derivative: int) -> np.ndarray:
    """d^k/dxi^k of xi^j, j = 0..count-1: shape (count, len(xi))."""
    out = np.zeros((count, xi.size))
    for j in range(derivative, count):
        out[j] = math.perm(j, derivative) * xi ** (j - derivative)
    return out


@dataclass(frozen=True)
class AdmissibleFunctions:
    """n admissible functions of a member (module docstring), callable as ``f(x, derivative)``.

    Attributes
    ----------
    family : str
    length : float [m]
    count : int
        Number of functions.
    description : str
        What they are, in words.
    conditions : list of str
        The geometric conditions they satisfy.
    """

    family: str
    length: float
    count: int
    description: str
    conditions: list[str]
    end: np.ndarray  # monomial coefficients of the end functions (columns)
    interior: str  # "legendre-wave" | "legendre-beam" | "cosine-bubble" | "string"
    start: int  # first index (k or j) of the interior functions
    shift: float = 0.0  # string family: argument (k - shift) pi xi
    sine: bool = True  # string family: sin (True) or cos

    def __call__(self, x: np.ndarray, derivative: int = 0) -> np.ndarray:
        """The ``derivative``-th derivative [per m^k] of every function at x: (count, len(x))."""
        xi = np.asarray(x, float).ravel() / self.length
        parts = []
        n_end = min(self.end.shape[1], self.count)
        if n_end:
            mono = _monomial_derivatives(xi, self.end.shape[0], derivative)
            parts.append(self.end[:, :n_end].T @ mono)
        n_int = self.count - n_end
        if n_int:
            parts.append(self._interior(xi, n_int, derivative))
        out = np.vstack(parts) if parts else np.zeros((0, xi.size))
        return out / self.length**derivative

    def _interior(self, xi: np.ndarray, n: int, d: int) -> np.ndarray:
        k = np.arange(self.start, self.start + n)
        if self.interior == "string":
            a = (k - self.shift) * math.pi
            phase = d * math.pi / 2
            arg = a[:, None] * xi[None, :] + phase
            return a[:, None] ** d * (np.sin(arg) if self.sine else np.cos(arg))
        if self.interior == "cosine-bubble":
            a = k * math.pi
            c = np.where(k % 2 == 1, 24.0 / a**2, 0.0)[:, None]
            x = xi[None, :]
            if d == 0:
                f = (1 - np.cos(a[:, None] * x)) / a[:, None] ** 2 + c * (x**3 / 6 - x**2 / 4)
            elif d == 1:
                f = np.sin(a[:, None] * x) / a[:, None] + c * (x**2 / 2 - x / 2)
            else:
                f = np.cos(a[:, None] * x) + c * (x - 0.5)
            return math.sqrt(2) * f
        # integrated Legendre functions in t = 2 xi - 1 (d/dxi = 2 d/dt)
        size = self.start + n + 2
        coefficients = np.zeros((size + 1, n))
        for i, j in enumerate(k):
            if self.interior == "legendre-wave":  # (P_j - P_(j-2)) / sqrt(2 (2j - 1))
                coefficients[j, i] = 1.0
                coefficients[j - 2, i] = -1.0
                coefficients[:, i] /= math.sqrt(2 * (2 * j - 1))
            else:  # psi_j'' = sqrt((2j + 1) / 2) P_j, psi = psi' = 0 at t = -1
                coefficients[j, i] = math.sqrt((2 * j + 1) / 2)
        if self.interior == "legendre-beam":
            coefficients = leg.legint(coefficients, m=2, lbnd=-1, axis=0)
        if d:
            coefficients = leg.legder(coefficients, m=d, axis=0) * 2.0**d
        return leg.legval(2 * xi - 1, coefficients)


def admissible_functions(
    system: Any, terms: int, family: str = "polynomial"
) -> AdmissibleFunctions:
    """``terms`` admissible functions of the ``family`` for a member (module docstring).

    Examples
    --------
    >>> from aerovib.continuous import Beam
    >>> beam = Beam(length=2, youngs_modulus=1, second_moment=1, mass_per_length=1)
    >>> f = admissible_functions(beam, 3)          # a cantilever: x^2, x^3, x^4 (combined)
    >>> print(", ".join(f.conditions))
    w(0) = 0, w'(0) = 0
    >>> bool(np.allclose(f(np.array([0.0]), 0), 0) and np.allclose(f(np.array([0.0]), 1), 0))
    True
    """
    forms = member_forms(system) if not isinstance(system, MemberForms) else system
    conditions = forms.constraints()
    texts = [c[2] for c in conditions]
    beam = forms.order == 2
    value_ends = [_CONSTRAINED[e][0] for e in forms.ends]
    string_like = not beam or all(e in ("pinned", "sliding") for e in forms.ends)
    if family == "trigonometric" and string_like:
        left, right = value_ends
        shift, sine, start = {
            (True, True): (0.0, True, 1),
            (True, False): (0.5, True, 1),
            (False, True): (0.5, False, 1),
            (False, False): (0.0, False, 0),
        }[(left, right)]
        name = "sin" if sine else "cos"
        arg = "k pi x/L" if shift == 0 else "(k - 1/2) pi x/L"
        return AdmissibleFunctions(
            family,
            forms.length,
            terms,
            f"{name}({arg}), k = {start}..{start + terms - 1}",
            texts,
            np.zeros((2, 0)),
            "string",
            start,
            shift,
            sine,
        )
    p = 2 * forms.order  # end functions: polynomials of degree < p (cubics or lines)
    rows = []
    for x, d, _ in conditions:
        rows.append(_monomial_derivatives(np.array([x / forms.length]), p, d)[:, 0])
    end = _nested_null_space(np.array(rows).reshape(len(rows), p))
    if family == "polynomial":
        interior, start = ("legendre-beam", 2) if beam else ("legendre-wave", 2)
        n_int = max(0, terms - end.shape[1])
        degree = (p - 1 if n_int else _degree(end[:, :terms])) + n_int
        text = (
            f"the polynomials of degree <= {degree} in x/L satisfying the geometric conditions "
            "(admissible cubics and integrated Legendre bubbles)"
            if beam
            else f"the polynomials of degree <= {degree} in x/L satisfying the geometric "
            "conditions (lines and integrated Legendre bubbles)"
        )
    else:
        interior, start = "cosine-bubble", 1
        n_int = max(0, terms - end.shape[1])
        text = (
            f"admissible cubics and (1 - cos(k pi x/L)) / (k pi)^2 with a cubic correction "
            f"for odd k, k = 1..{n_int}"
            if n_int
            else "admissible cubics"
        )
    return AdmissibleFunctions(family, forms.length, terms, text, texts, end, interior, start)


def _degree(columns: np.ndarray) -> int:
    nonzero = np.flatnonzero(np.any(np.abs(columns) > 1e-12, axis=1))
    return int(nonzero[-1]) if nonzero.size else 0


# -- the analysis -----------------------------------------------------------------------------


@dataclass(frozen=True)
class RitzResult(Result):
    """Rayleigh-Ritz estimates of the lowest natural frequencies, with their convergence."""

    natural_frequencies_rad_s: np.ndarray = value(
        "rad/s", "Ritz estimates omega_j, each an upper bound of the exact omega_j"
    )
    natural_frequencies_hz: np.ndarray = value("Hz", "omega_j / 2 pi")
    exact_natural_frequency_rad_s: np.ndarray | None = value(
        "rad/s", "exact omega_j (closed form, converged finite elements, or modal); null if unknown"
    )
    relative_error: np.ndarray | None = value(
        "", "(omega_Ritz - omega) / omega per mode (positive: an upper bound)"
    )
    bound: str = value("", "upper: every Ritz frequency bounds the exact one from above")
    terms: int = value("", "admissible functions (or Ritz vectors) used")
    family: str = value("", "polynomial, trigonometric, krylov (mdof) or vectors (given)")
    admissible_functions: str = value("", "the functions, in words")
    geometric_conditions: list = value("", "the conditions every function satisfies", table=False)
    exact_method: str | None = value("", "analytic, fem or modal: where the exact values come from")
    rigid_body_modes: int = value("", "zero frequencies among the estimates")
    convergence_terms: np.ndarray = value("", "the numbers of terms of the convergence table")
    convergence_frequencies_rad_s: np.ndarray = value(
        "rad/s", "Ritz frequencies with each number of terms: one list per row (null: none yet)"
    )
    positions: np.ndarray = value("m", "where the mode shapes are sampled (mdof: DOF index)")
    mode_shapes: np.ndarray = value("", "Ritz mode shapes, unit modal mass, one list per mode")

    def summary(self) -> list[tuple[str, str, str]]:
        rows = []
        for j, w in enumerate(self.natural_frequencies_rad_s[:20]):
            doc = "Ritz estimate (upper bound)"
            ex = _item(self.exact_natural_frequency_rad_s, j)
            err = _item(self.relative_error, j)
            if ex is not None:
                doc += f"; exact {ex:.6g} rad/s"
                if err is not None:
                    doc += f", error {err:+.3e}"
            rows.append((f"mode {j + 1}", f"{w:.6g} rad/s ({w / (2 * math.pi):.6g} Hz)", doc))
        for n, row in zip(self.convergence_terms, self.convergence_frequencies_rad_s, strict=True):
            shown = ", ".join(f"{w:.6g}" for w in row[: min(5, len(row))] if np.isfinite(w))
            rows.append((f"{n} terms", f"{shown} rad/s", "convergence table (lowest modes)"))
        scalars = ("terms", "family", "admissible_functions", "bound", "exact_method")
        return rows + [r for r in super().summary() if r[0] in scalars]

    def figures(self) -> dict[str, Callable[[Any], Any]]:
        return {"convergence": self.plot, "mode_shapes": self.plot_mode_shapes}

    def plot(self, ax: Any = None) -> Any:
        """Each Ritz frequency against the number of terms; the exact values dashed."""
        ax = new_axes(ax)
        table = np.asarray(self.convergence_frequencies_rad_s, float)
        n = np.asarray(self.convergence_terms)
        for j in range(min(table.shape[1], 6)):
            line = ax.plot(n, table[:, j], "o-", ms=4, label=f"mode {j + 1}")[0]
            ex = _item(self.exact_natural_frequency_rad_s, j)
            if ex is not None and ex > 0:
                ax.axhline(ex, color=line.get_color(), ls="--", lw=0.8)
        if np.nanmin(table[table > 0], initial=np.inf) < np.inf:
            ax.set_yscale("log")
        ax.set_xlabel("number of terms")
        ax.set_ylabel("natural frequency [rad/s]")
        ax.set_title(f"Rayleigh-Ritz ({self.family}) convergence; dashed: exact")
        ax.legend(loc="best", fontsize="small")
        return ax

    def plot_mode_shapes(self, ax: Any = None) -> Any:
        """The Ritz mode shapes, each scaled to a peak of 1."""
        ax = new_axes(ax)
        for j, shape in enumerate(np.atleast_2d(self.mode_shapes)[:6]):
            peak = np.max(np.abs(shape))
            ax.plot(self.positions, shape / (peak or 1.0), label=f"mode {j + 1}")
        ax.axhline(0, color="0.6", lw=0.6)
        ax.set_xlabel("DOF" if self.family in ("krylov", "vectors") else "position x [m]")
        ax.set_ylabel("mode shape (peak 1)")
        ax.set_title("Rayleigh-Ritz mode shapes")
        ax.legend(loc="best", fontsize="small")
        return ax


def _item(array: Any, j: int) -> float | None:
    if array is None or j >= np.size(array):
        return None
    v = float(np.asarray(array, float)[j])
    return v if math.isfinite(v) else None


def _solve(K: np.ndarray, M: np.ndarray, count: int | None = None) -> eigen.Eigenpairs:
    try:
        return eigen.eigensolve(K, M, count)
    except (np.linalg.LinAlgError, ValueError) as error:
        raise AnalysisError(f"the Ritz eigenproblem could not be solved: {error}") from None


def ritz_solution(K: np.ndarray, M: np.ndarray, count: int) -> tuple[np.ndarray, ...]:
    """Frequencies and eigenvectors of the Ritz problem, and its convergence table.

    Row n of the table holds the lowest min(n, count, :data:`TABLE_MODES`) frequencies of the
    leading n x n blocks (the first n functions of a hierarchical family), NaN beyond.
    """
    n = K.shape[0]
    shown = min(count, TABLE_MODES)
    table = np.full((n, shown), np.nan)
    for m in range(1, n + 1):
        k = min(m, shown)
        pairs = _solve(K[:m, :m], M[:m, :m], k)
        table[m - 1, :k] = np.sqrt(np.maximum(pairs.eigenvalues, 0.0))
    pairs = _solve(K, M, count)
    return np.sqrt(np.maximum(pairs.eigenvalues, 0.0)), pairs.vectors, table


def _krylov(system: MDOF, terms: int) -> np.ndarray:
    """Load-dependent Ritz vectors x_1 = K^-1 M 1, x_(j+1) = K^-1 M x_j, M-orthonormal."""
    from .dunkerley import stiffness_solver

    solve = stiffness_solver(system, "rayleigh_ritz")
    M = system.mass_matrix
    x = solve(M @ np.ones(system.dof))
    vectors = [x / math.sqrt(x @ (M @ x))]
    for _ in range(terms - 1):
        y = solve(M @ vectors[-1])
        size = math.sqrt(y @ (M @ y))
        X = np.column_stack(vectors)
        for _ in range(2):  # Gram-Schmidt, twice
            y = y - X @ (X.T @ (M @ y))
        norm = math.sqrt(max(y @ (M @ y), 0.0))
        if norm <= 1e-10 * size:  # the Krylov space is exhausted: it holds exact modes
            break
        vectors.append(y / norm)
    return np.column_stack(vectors)


def _vector_problems(system: MDOF, vectors: list[list[float]]) -> list[Problem]:
    """At least one Ritz vector, each of one value per DOF, finite."""
    if not vectors:
        return [Problem("vectors", "must hold at least one vector")]
    if any(len(v) != system.dof for v in vectors):
        return [Problem("vectors", f"each vector must have {system.dof} values (one per DOF)")]
    if not np.all(np.isfinite(np.array(vectors, float))):
        return [Problem("vectors", "must hold finite numbers")]
    return []


def _count_problems(count: int | None, n: int) -> list[Problem]:
    """At most as many frequencies as terms."""
    if count is not None and count > n:
        return [Problem("count", f"must be at most the {n} terms (got {count})")]
    return []


def _ritz_problems(system: Any, settings: Mapping[str, Any]) -> list[Problem]:
    """The system; a family (or vectors) of its kind; terms and count within the DOFs."""
    problems = system_problems(system, "rayleigh_ritz")
    if problems:
        return problems
    family, vectors, terms = settings["family"], settings["vectors"], settings["terms"]
    if isinstance(system, MDOF):
        if family not in (None, "krylov"):
            problems.append(Problem("family", f"{family!r} is for members; an mdof uses krylov"))
        if vectors is not None and family is not None:
            problems.append(Problem("vectors", "give vectors or family, not both"))
        if problems:
            return problems
        if vectors is not None:
            problems += _vector_problems(system, vectors)
        elif terms > system.dof:
            problems.append(
                Problem("terms", f"must be at most the {system.dof} DOFs (got {terms})")
            )
    else:
        if family == "krylov":
            problems.append(Problem("family", "krylov is for mdof systems"))
        if vectors is not None:
            problems.append(Problem("vectors", "are for mdof systems (a member takes family)"))
    if not problems:
        problems += _count_problems(settings["count"], terms if vectors is None else len(vectors))
    return problems


def _given_vectors(system: MDOF, vectors: list[list[float]]) -> np.ndarray:
    X = np.array(vectors, float).T
    G = X.T @ (system.mass_matrix @ X)
    eig = np.linalg.eigvalsh((G + G.T) / 2)
    if eig[0] <= 1e-12 * eig[-1]:
        raise ModelError(Problem("vectors", "are linearly dependent (or one is zero)"))
    return X


@analysis(check=_ritz_problems)
def rayleigh_ritz(
    system: ApproximableSystem,
    *,
    terms: Annotated[int, Field(ge=1, le=200)] = 6,
    family: Literal["polynomial", "trigonometric", "krylov"] | None = None,
    count: Annotated[int, Field(ge=1, le=200)] | None = None,
    vectors: list[list[float]] | None = None,
    points: Annotated[int, Field(ge=2, le=10_001)] = 201,
) -> RitzResult:
    r"""Rayleigh-Ritz estimates of the lowest natural frequencies, and their convergence.

    K q = omega^2 M q on ``terms`` admissible functions (members) or Ritz vectors (mdof):
    module docstring; Rao, *Mechanical Vibrations*, 6th ed., sections 7.4 and 8.8.

    Parameters
    ----------
    system : MDOF, String, Rod, Shaft or Beam
    terms : int
        Number of admissible functions or Ritz vectors (1 to 200).
    family : {"polynomial", "trigonometric", "krylov"}, optional
        Members: ``polynomial`` (default) or ``trigonometric``; mdof: ``krylov`` (default,
        load-dependent Ritz vectors), or give ``vectors``.
    count : int, optional
        Frequencies reported (default: all ``terms``).
    vectors : list of lists, optional
        Ritz vectors of an mdof system, one list of DOF values each (instead of ``terms``).
    points : int
        Samples of each mode shape along a member.

    Returns
    -------
    RitzResult

    Examples
    --------
    >>> from aerovib.continuous import Beam
    >>> beam = Beam(length=1, youngs_modulus=1, second_moment=1, mass_per_length=1)
    >>> r = rayleigh_ritz(beam, terms=2)          # x^2 and x^3: the classic two-term result
    >>> [round(float(w), 4) for w in r.natural_frequencies_rad_s]  # exact 3.5160, 22.0345
    [3.5327, 34.8069]
    """
    mdof = isinstance(system, MDOF)
    if mdof:
        if vectors is not None:
            X, name = _given_vectors(system, vectors), "vectors"
        else:
            X, name = _krylov(system, terms), "krylov"
        K = X.T @ (system.stiffness_matrix @ X)
        M = X.T @ (system.mass_matrix @ X)
        K, M = (K + K.T) / 2, (M + M.T) / 2
        description = (
            "the given vectors"
            if name == "vectors"
            else "load-dependent Ritz vectors K^-1 M 1, (K^-1 M)^2 1, ... (M-orthonormal)"
        )
        conditions: list[str] = []
        positions = np.arange(system.dof, dtype=float)
    else:
        name = family or "polynomial"
        forms = member_forms(system)
        functions = admissible_functions(forms, terms, name)
        K, M = forms.gram(functions, points=3 * terms + 20)
        description, conditions = functions.description, functions.conditions
        positions = np.linspace(0.0, forms.length, points)
    n = K.shape[0]
    problems = _count_problems(count, n)  # fewer than asked: the Krylov space was exhausted
    if problems:
        raise ModelError(problems)
    count = count or n
    omega, q, table = ritz_solution(K, M, count)
    shapes = (X @ q).T if mdof else q.T @ functions(positions, 0)
    big = np.argmax(np.abs(shapes), axis=1)  # the largest entry of each shape positive
    shapes = shapes * np.sign(shapes[np.arange(shapes.shape[0]), big])[:, None]
    reference = reference_modes(system, count, points=2)
    exact = padded(reference.frequencies_rad_s, omega.size)
    return RitzResult(
        natural_frequencies_rad_s=omega,
        natural_frequencies_hz=omega / (2 * math.pi),
        exact_natural_frequency_rad_s=exact,
        relative_error=relative_errors(omega, exact),
        bound="upper",
        terms=n,
        family=name,
        admissible_functions=description,
        geometric_conditions=conditions,
        exact_method=reference.method,
        rigid_body_modes=int(np.count_nonzero(omega == 0)),
        convergence_terms=np.arange(1, n + 1),
        convergence_frequencies_rad_s=table,
        positions=positions,
        mode_shapes=shapes,
    )
