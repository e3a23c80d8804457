r"""Admissible functions and the energy integrals of a member: the basis of the Rayleigh-Ritz
method (and of Rayleigh's quotient on an expression).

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

The method itself, with the load-dependent Ritz vectors of an mdof system, is
:mod:`aerovib.approx.ritz`.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.polynomial.legendre as leg

from ..continuous.fem import Attachment

__all__ = [
    "FAMILIES",
    "AdmissibleFunctions",
    "MemberForms",
    "admissible_functions",
    "member_forms",
    "monomial_derivatives",
]

FAMILIES = ("polynomial", "trigonometric")
"""Admissible-function families for strings, rods, shafts and beams."""

_CONSTRAINED = {
    # end -> (value fixed, slope fixed)
    "clamped": (True, True),
    "pinned": (True, False),
    "sliding": (False, True),
    "fixed": (True, False),
    "free": (False, False),
}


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


def monomial_derivatives(xi: np.ndarray, count: int, derivative: int) -> np.ndarray:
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
            mono = monomial_derivatives(xi, self.end.shape[0], derivative)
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
        rows.append(monomial_derivatives(np.array([x / forms.length]), p, d)[:, 0])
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
