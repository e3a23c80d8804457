r"""Coupled bending-torsion beam finite elements: the cantilever wing's structure.

A straight beam along y with deflection w(y) (down), twist theta(y) (nose up) about its
elastic axis, and its centre of gravity a distance d(y) aft of that axis, so that inertia
couples the two (Bisplinghoff, Ashley & Halfman, *Aeroelasticity*, 1955, section 3-4;
Hodges & Pierce, *Introduction to Structural Dynamics and Aeroelasticity*, 2nd ed., 2011,
section 5.1). Its energies per unit span,

.. math::

    T = \tfrac12 \left(m \dot w^2 + 2 S \dot w \dot\theta + I_{EA} \dot\theta^2\right),
    \qquad U = \tfrac12 \left(EI\, w''^2 + GJ\, \theta'^2\right),\qquad S = m d,

are discretized with Hermite cubic elements for w (DOFs w, w' at each node: C1, as the
fourth-order bending operator needs) and quadratic Lagrange elements for theta (theta at
both nodes and at mid-element: C0 suffices for the second-order torsion operator). Both
give frequency errors of order h^4 (Strang & Fix, *An Analysis of the Finite Element
Method*, 1973, section 6.3: degree p, operator order 2m, h^(2(p + 1 - m))): cubic bending
p = 3, m = 2 and quadratic torsion p = 2, m = 1. The element matrices

.. math::

    m_e = \int_e \left(m N_w^T N_w + S (N_w^T N_\theta + N_\theta^T N_w)
          + I_{EA} N_\theta^T N_\theta\right) dy,\qquad
    k_e = \int_e \left(EI\, N_w''^T N_w'' + GJ\, N_\theta'^T N_\theta'\right) dy

are integrated by 5-point Gauss-Legendre quadrature with the properties sampled at the
Gauss points: exact for properties that vary linearly inside an element (the integrands are
polynomials of degree at most 7), and the mesh puts a node at every station, so a stepped
wing is piecewise constant on every element. Point masses (tip stores, engines) add to the
nodes they sit on: m on w, m d on (w, theta) and I_cg + m d^2 on theta.

DOFs are interleaved for a narrow band: node i carries w, w', theta at 4i, 4i + 1, 4i + 2,
element i's mid-element twist sits at 4i + 3. The root (y = 0) is clamped: w = w' = theta = 0.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from ..numerics.eigen import eigensolve

__all__ = ["BendingTorsionModel", "PointInertia", "bending_torsion_model", "mesh_nodes"]

GAUSS_POINTS = 5
"""Gauss-Legendre points per element: exact for linearly varying properties."""

Section = Callable[[np.ndarray], dict[str, np.ndarray]]
"""Section properties at positions y [m]: ``mass``, ``static_moment``, ``inertia`` (about the
elastic axis), ``bending_stiffness``, ``torsional_stiffness``, arrays like y."""


@dataclass(frozen=True)
class PointInertia:
    """A point mass at ``position`` [m]: mass [kg], pitch inertia about its own centre of
    gravity [kg m^2], and the chordwise offset of that centre aft of the elastic axis [m]."""

    position: float
    mass: float
    inertia: float = 0.0
    offset: float = 0.0


def mesh_nodes(breaks: Sequence[float], elements: int) -> np.ndarray:
    """Nodes from 0 to breaks[-1]: a node at every break, about ``elements`` elements in all,
    shared out between the pieces in proportion to their length (at least one each)."""
    breaks = np.unique(np.asarray(breaks, dtype=float))
    total = breaks[-1] - breaks[0]
    pieces = [
        np.linspace(a, b, max(1, round(elements * (b - a) / total)) + 1)[:-1]
        for a, b in itertools.pairwise(breaks)
    ]
    return np.append(np.concatenate(pieces), breaks[-1])


def _hermite(s: np.ndarray, h: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Hermite cubics (w_a, w'_a, w_b, w'_b) and their second derivatives in y, (..., 4)."""
    n = np.stack(
        [
            1 - 3 * s**2 + 2 * s**3,
            h * (s - 2 * s**2 + s**3),
            3 * s**2 - 2 * s**3,
            h * (s**3 - s**2),
        ],
        axis=-1,
    )
    d2 = np.stack(
        [(12 * s - 6) / h**2, (6 * s - 4) / h, (6 - 12 * s) / h**2, (6 * s - 2) / h], axis=-1
    )
    return n, d2


def _quadratic(s: np.ndarray, h: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Quadratic Lagrange functions (theta_a, theta_mid, theta_b) and their slopes, (..., 3)."""
    n = np.stack([(1 - s) * (1 - 2 * s), 4 * s * (1 - s), s * (2 * s - 1)], axis=-1)
    d1 = np.stack([(4 * s - 3) / h, (4 - 8 * s) / h, (4 * s - 1) / h], axis=-1)
    return n, d1


_W = [0, 1, 4, 5]  # element DOFs (of 7) carrying the Hermite functions
_THETA = [2, 3, 6]  # ... and the quadratic ones


def _element_rows(s: np.ndarray, h: np.ndarray) -> tuple[np.ndarray, ...]:
    """Rows over the 7 element DOFs of w, w'', theta, theta' at local s, (..., 7) each."""
    s, h = np.broadcast_arrays(s, h)
    nw, nw2 = _hermite(s, h)
    nt, nt1 = _quadratic(s, h)
    shape = (*s.shape, 7)
    w, w2, t, t1 = (np.zeros(shape) for _ in range(4))
    w[..., _W], w2[..., _W] = nw, nw2
    t[..., _THETA], t1[..., _THETA] = nt, nt1
    return w, w2, t, t1


@dataclass(frozen=True, eq=False)
class BendingTorsionModel:
    """An assembled clamped-free bending-torsion model.

    Attributes
    ----------
    nodes : ndarray, shape (N + 1,)
        Node positions [m], root first.
    stiffness, mass : scipy.sparse.csr_array
        K and M on the free DOFs (all but the root's w, w', theta).
    """

    nodes: np.ndarray
    stiffness: sp.csr_array
    mass: sp.csr_array

    @property
    def elements(self) -> int:
        return self.nodes.size - 1

    @property
    def dofs(self) -> int:
        """All DOFs, the clamped root's three included: 4 N + 3."""
        return 4 * self.elements + 3

    def modes(self, count: int) -> tuple[np.ndarray, np.ndarray]:
        """The lowest ``count`` natural frequencies [rad/s] and their vectors on all DOFs
        (M-orthonormal, root DOFs zero), through :func:`aerovib.numerics.eigen.eigensolve`."""
        pairs = eigensolve(self.stiffness, self.mass, min(count, self.stiffness.shape[0]))
        vectors = np.zeros((self.dofs, pairs.vectors.shape[1]))
        vectors[3:] = pairs.vectors
        return np.sqrt(np.clip(pairs.eigenvalues, 0.0, None)), vectors

    def fields(self, vectors: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, ...]:
        """w, w'', theta and theta' of the columns of ``vectors`` at y, each (len(y), m).

        At a node the element to its right is used (the last element at the tip); w, w' and
        theta are continuous there, w'' and theta' jump where the section steps.
        """
        dofs, rows = self.local(y)
        gathered = vectors[dofs]  # (P, 7, m)
        return tuple(np.einsum("pk,pkm->pm", r, gathered) for r in rows)

    def local(self, y: np.ndarray) -> tuple[np.ndarray, tuple[np.ndarray, ...]]:
        """The element DOFs at y (P, 7), of all 4 N + 3, and the rows over them of w, w'',
        theta and theta' (each (P, 7)): the interpolation at y, sparse."""
        y = np.asarray(y, dtype=float)
        e = np.clip(np.searchsorted(self.nodes, y, side="right") - 1, 0, self.elements - 1)
        h = self.nodes[e + 1] - self.nodes[e]
        return 4 * e[:, None] + np.arange(7), _element_rows((y - self.nodes[e]) / h, h)


def bending_torsion_model(
    nodes: np.ndarray, section: Section, point_masses: Sequence[PointInertia] = ()
) -> BendingTorsionModel:
    """Assemble the clamped-free coupled bending-torsion beam on ``nodes`` (module docstring).

    Parameters
    ----------
    nodes : ndarray
        Increasing node positions [m] from the root, 0; a node at every point mass and at
        every place where the section's properties step.
    section : callable
        y -> dict of ``mass``, ``static_moment``, ``inertia``, ``bending_stiffness``,
        ``torsional_stiffness`` at y (arrays).
    point_masses : sequence of PointInertia
        Added at the nodes nearest their positions.

    Examples
    --------
    A uniform cantilever with its centre of gravity on the elastic axis: uncoupled bending,
    (1.8751)^2 sqrt(EI / m L^4), and torsion, (pi / 2L) sqrt(GJ / I):

    >>> import math
    >>> def uniform(y):
    ...     one = np.ones_like(y)
    ...     return {"mass": 2.0 * one, "static_moment": 0 * one, "inertia": 0.5 * one,
    ...             "bending_stiffness": 3.0 * one, "torsional_stiffness": 1.0 * one}
    >>> model = bending_torsion_model(np.linspace(0, 1, 31), uniform)
    >>> w, _ = model.modes(2)
    >>> exact = sorted([1.8751040687**2 * math.sqrt(3 / 2), math.pi / 2 * math.sqrt(2)])
    >>> bool(np.allclose(w, exact, rtol=1e-7))
    True
    """
    nodes = np.asarray(nodes, dtype=float)
    h = np.diff(nodes)
    x, weights = np.polynomial.legendre.leggauss(GAUSS_POINTS)
    s = (x + 1) / 2  # (G,)
    y = nodes[:-1, None] + h[:, None] * s  # (E, G)
    p = {key: np.asarray(v, dtype=float) for key, v in section(y.ravel()).items()}
    p = {key: v.reshape(y.shape) * (h[:, None] * weights / 2) for key, v in p.items()}
    w, w2, t, t1 = _element_rows(s[None, :], h[:, None])  # (E, G, 7)

    def gram(a: np.ndarray, c: np.ndarray, b: np.ndarray) -> np.ndarray:
        return np.einsum("eg,egi,egj->eij", c, a, b)

    coupling = gram(w, p["static_moment"], t)
    me = gram(w, p["mass"], w) + coupling + coupling.transpose(0, 2, 1) + gram(t, p["inertia"], t)
    ke = gram(w2, p["bending_stiffness"], w2) + gram(t1, p["torsional_stiffness"], t1)
    dofs = 4 * np.arange(h.size)[:, None] + np.arange(7)
    rows = np.broadcast_to(dofs[:, :, None], me.shape).ravel()
    cols = np.broadcast_to(dofs[:, None, :], me.shape).ravel()
    n = 4 * h.size + 3
    extra = [], [], []
    for pm in point_masses:
        node = int(np.argmin(np.abs(nodes - pm.position)))
        wdof, tdof = 4 * node, 4 * node + 2
        sm = pm.mass * pm.offset
        for r, c, v in (
            (wdof, wdof, pm.mass),
            (wdof, tdof, sm),
            (tdof, wdof, sm),
            (tdof, tdof, pm.inertia + pm.mass * pm.offset**2),
        ):
            extra[0].append(r), extra[1].append(c), extra[2].append(v)
    M = sp.coo_array(
        (np.concatenate([me.ravel(), extra[2]]), (np.r_[rows, extra[0]], np.r_[cols, extra[1]])),
        shape=(n, n),
    ).tocsr()
    K = sp.coo_array((ke.ravel(), (rows, cols)), shape=(n, n)).tocsr()
    return BendingTorsionModel(nodes=nodes, stiffness=K[3:, 3:], mass=M[3:, 3:])
