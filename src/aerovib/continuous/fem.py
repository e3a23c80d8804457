r"""One-dimensional finite elements for strings, rods, shafts and beams, and accuracy control.

Elements (h the element length; all assembled sparse, vectorized over elements)::

    wave (string, rod, shaft), linear:        k = s/h [[1, -1], [-1, 1]]
        s = T, EA or GJ;                       m = mu h/6 [[2, 1], [1, 2]]  (lumped: mu h/2 I)
    Euler-Bernoulli beam, Hermite cubic,      k = EI/h^3 [[12, 6h, -12, 6h], ...]
        DOFs (w, theta) per node:              m = m h/420 [[156, 22h, 54, -13h], ...]
                                               (lumped: m h/2 on w, m h^3/78 on theta: HRZ)
    Timoshenko beam, interdependent interpolation (exact static stiffness, no shear locking):
        k = EI/((1 + Phi) h^3) [[12, 6h, -12, 6h], [6h, (4 + Phi) h^2, -6h, (2 - Phi) h^2], ...]
        Phi = 12 EI / (kappa G A h^2); consistent mass with rotary inertia rho I
        (Friedman & Kosmatka, *Computers & Structures* 47 (1993) 473; Reddy, *An Introduction
        to the Finite Element Method*, 3rd ed., section 5.3).

The Hermite and linear matrices are in Petyt, *Introduction to Finite Element Vibration
Analysis*, 2nd ed., sections 3.3 and 3.4; HRZ lumping is Hinton, Rock & Zienkiewicz,
*Earthquake Eng. Struct. Dyn.* 4 (1976) 245. Point masses and inertias, and grounded springs,
add to the diagonal at their node (the mesh has a node at every one of them and at every step
of a stepped member). Boundary conditions remove DOFs by sparse row and column selection.

Accuracy control (:func:`converged_modes`). A conforming element of degree p for an
operator of order 2m has eigenvalue errors lambda_h - lambda = C lambda^{(p+1)/m} h^{2(p+1-m)}
(Strang & Fix, *An Analysis of the Finite Element Method*, 1973, section 6.3): h^2 for linear
rod elements, h^4 for cubic Hermite beam elements (p = 3, m = 2). So a sequence of meshes
h, h/2, h/4, ... gives, for every mode, Richardson's extrapolation
R_j = lambda_j + (lambda_j - lambda_{j-1}) / (2^r - 1), whose own error is of the next
order (h^6 for cubic elements), and an error estimate from the last two extrapolations,
|R_j - R_{j-1}|, which in the asymptotic range over-states the error of R_j by 2^(r+2) (64
for cubic elements): a bound, not a guess. The observed rate
log2((lambda_{j-2} - lambda_{j-1}) / (lambda_{j-1} - lambda_j)) must be near r for a mode to
count as converged.

Round-off. A factorization of K is backward stable: the solver's eigenvalues are exact for
K + dK with ||dK|| ~ eps ||K||, so lambda_n moves by up to eps ||K|| ||phi_n||^2 (phi_n
M-normalized), i.e. relatively by eps ||K|| ||phi_n||^2 / lambda_n. For a fourth-order
(beam) mesh that grows like N^4 and ruins the lowest modes of fine meshes
(benchmarks/bench_continuous.py) when the eigenvalues are the solver's Ritz values. Here they
are the Rayleigh quotients of the solver's eigenvectors computed from the element strains,
||G phi||^2 / phi^T M phi with K = G^T G, a sum of squares without that cancellation: mode 1
of a 1,000-element cantilever comes out to 1e-12 instead of 2e-6. The machinery still
charges every mode on every mesh the (pessimistic) first-order bound, takes each mode from
the mesh pair where discretization plus round-off is smallest, and warns when round-off, not
the mesh, stops a mode short of the tolerance. No bound is claimed below :data:`FLOOR`. A mesh
whose a-priori round-off bound on the lowest elastic frequency exceeds :data:`ROUNDOFF_LIMIT`
(:func:`roundoff_estimate`) is refused before it is solved.
"""

from __future__ import annotations

import itertools
import math
import sys
import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import scipy.linalg
import scipy.sparse as sp

from ..errors import AnalysisError
from ..numerics.eigen import eigensolve

__all__ = [
    "AccuracyWarning",
    "ConvergedModes",
    "FEModel",
    "Interval",
    "beam_model",
    "buckling_load",
    "converged_modes",
    "wave_model",
]

EPS = np.finfo(float).eps
ROUNDOFF_FACTOR = 0.05
"""Factor on the worst-case first-order round-off bound eps ||K|| ||phi||^2 / lambda.

Measured on cantilevers of 20 to 5,000 Hermite elements (SuperLU in symmetric mode), the
actual round-off of the solver's Ritz values was at most 7e-3 of the worst-case bound (0.05
keeps a margin of 7); the strain Rayleigh quotients used here are more accurate still."""
SAFETY = 4.0
"""Factor on the next-order estimate |R_j - R_(j-1)| / (2^(r+2) - 1) of an extrapolation's error."""
FLOOR = 1e-11
"""Smallest relative error bound claimed: below it, round-off in assembly and solver dominates."""
MAX_DOF = 2_000_000
"""Largest model the adaptive refinement builds."""


ROUNDOFF_LIMIT = 1.0
"""A mesh whose a-priori round-off bound on its lowest elastic frequency exceeds this is refused."""


class AccuracyWarning(UserWarning):
    """Round-off (not the mesh) keeps a frequency from the requested tolerance."""


def roundoff_estimate(fine: FEModel, coarse: FEModel) -> tuple[float, float]:
    """The condition number kappa = lambda_max / lambda_1 of a mesh, and the round-off bound
    it puts on the lowest elastic frequency, ROUNDOFF_FACTOR eps kappa / 2 (module docstring).

    lambda_max is estimated by s = max K_ii / M_ii of ``fine``, lambda_1 by the lowest elastic
    eigenvalue of ``coarse`` (a Rayleigh-Ritz upper bound): kappa grows as N^2 on a
    second-order (string, rod, shaft) mesh and as N^4 on a beam mesh.
    """
    top = float(np.max(fine.stiffness.diagonal() / fine.mass.diagonal()))
    lam = coarse.solve(min(coarse.rigid_body_modes + 1, coarse.free.size))[0][-1]
    if not lam > 0:
        return math.inf, math.inf
    kappa = top / lam
    return kappa, ROUNDOFF_FACTOR * EPS * kappa / 2


def _caller() -> int:
    """The ``stacklevel`` of the first frame outside the aerovib package (the user's call)."""
    package = str(Path(__file__).resolve().parents[1])
    frame, level = sys._getframe(1), 1
    while frame is not None and str(Path(frame.f_code.co_filename).resolve()).startswith(package):
        frame, level = frame.f_back, level + 1
    return level


@dataclass(frozen=True)
class Interval:
    """A stretch of uniform member between two breakpoints, with its section properties.

    ``stiffness`` is T, EA or GJ (wave) or EI (beam); ``mass`` the mass (or polar mass
    inertia) per unit length; ``shear`` kappa G A and ``rotary`` rho I for Timoshenko beams;
    ``foundation`` the Winkler modulus and ``axial`` the axial force of a beam.
    """

    length: float
    stiffness: float
    mass: float
    shear: float | None = None
    rotary: float = 0.0
    foundation: float = 0.0  # Winkler modulus k_f [N/m^2] (beam)
    axial: float = 0.0  # axial force P [N], positive in tension (beam)


@dataclass(frozen=True)
class Attachment:
    """Lumped items at a position: a mass (or disk inertia), a rotary inertia, grounded springs."""

    position: float
    mass: float = 0.0
    inertia: float = 0.0
    stiffness: float = 0.0
    rotational_stiffness: float = 0.0


@dataclass
class FEModel:
    """An assembled 1-D finite-element model.

    Attributes
    ----------
    nodes : ndarray, shape (n,)
        Node positions [m].
    dofs_per_node : int
        1 (wave: displacement or twist) or 2 (beam: w, theta).
    stiffness, mass : scipy.sparse.csr_array
        K and M on the free DOFs.
    free : ndarray
        Indices of the free DOFs among all ``dofs_per_node * n``.
    phi : ndarray, shape (elements,)
        Timoshenko shear parameter of each element (zeros: Euler-Bernoulli or wave).
    """

    nodes: np.ndarray
    dofs_per_node: int
    stiffness: sp.csr_array
    mass: sp.csr_array
    free: np.ndarray
    phi: np.ndarray = field(default_factory=lambda: np.zeros(0))
    rigid_body_modes: int = 0
    strain: sp.csr_array | None = (
        None  # G with K = G^T G (free DOFs): energies without cancellation
    )
    softening: sp.csr_array | None = None  # H with K = G^T G - H^T H (axial compression)
    geometric: sp.csr_array | None = None  # int N'^T N' dx (free DOFs): K = K_0 + P K_g

    @property
    def elements(self) -> int:
        return self.nodes.size - 1

    def solve(self, count: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, int]:
        """The lowest ``count`` eigenpairs: lambda, full vectors (all DOFs), round-off, rigid.

        The eigenvectors come from :func:`aerovib.numerics.eigen.eigensolve`; each eigenvalue is
        their Rayleigh quotient from the element strains, ||G phi||^2 / phi^T M phi with K = G^T G:
        a sum of squares, free of the cancellation in phi^T K phi and of the ill-conditioned
        Ritz values of a stiff mesh (on a 5,000-element cantilever, mode 1 to 3e-8 where the
        Ritz value is 5e-4 off). The round-off is the first-order bound of the module
        docstring, relative to lambda (0 for a rigid-body mode, whose lambda = 0 is exact).
        """
        count = min(count, self.free.size)
        # the mesh knows whether K is definite: a fine mesh's small pivots do not make it singular
        pairs = eigensolve(self.stiffness, self.mass, count, rigid_body_modes=self.rigid_body_modes)
        # sign: the first clearly nonzero DOF from x = 0 positive (as the closed forms)
        v = pairs.vectors
        first = np.argmax(np.abs(v) > 1e-6 * np.max(np.abs(v), axis=0), axis=0)
        v = v * np.where(v[first, np.arange(v.shape[1])] < 0, -1.0, 1.0)
        vectors = np.zeros((self.nodes.size * self.dofs_per_node, v.shape[1]))
        vectors[self.free] = v
        energy = np.sum((self.strain @ v) ** 2, axis=0)
        if self.softening is not None:
            energy = energy - np.sum((self.softening @ v) ** 2, axis=0)
        lam = energy / np.sum(v * (self.mass @ v), axis=0)
        rigid = min(self.rigid_body_modes, lam.size)
        lam[:rigid] = 0.0
        norm_k = float(abs(self.stiffness).sum(axis=1).max())
        size = np.sum(v**2, axis=0)
        roundoff = np.divide(
            ROUNDOFF_FACTOR * EPS * norm_k * size, lam, out=np.zeros_like(lam), where=lam > 0
        )
        return lam, vectors, roundoff, rigid

    def interpolate(self, vectors: np.ndarray, x: np.ndarray, derivative: int = 0) -> np.ndarray:
        """Values (``derivative`` 0), slopes (1) or section rotations (2) of modes at x.

        Linear interpolation for wave elements; for beams the element's own fields (Hermite
        cubic, or the Timoshenko interdependent ones, where the rotation psi is not w').
        """
        x = np.asarray(x, dtype=float)
        e = np.clip(np.searchsorted(self.nodes, x, side="right") - 1, 0, self.elements - 1)
        h = self.nodes[e + 1] - self.nodes[e]
        s = (x - self.nodes[e]) / h
        if self.dofs_per_node == 1:
            if derivative:
                return ((vectors[e + 1] - vectors[e]) / h[:, None]).T
            return (vectors[e] * (1 - s)[:, None] + vectors[e + 1] * s[:, None]).T
        n = _beam_shapes(s, h, self.phi[e], derivative)  # (points, 4)
        if derivative == 2:  # the section rotation (Timoshenko psi; w' for Euler-Bernoulli)
            n = _rotation_shapes(s, h, self.phi[e])
        dofs = np.stack([2 * e, 2 * e + 1, 2 * e + 2, 2 * e + 3], axis=1)
        return np.einsum("pk,pkm->mp", n, vectors[dofs])

    def pairs(self, vectors: np.ndarray, index: np.ndarray, x: np.ndarray) -> np.ndarray:
        """Mode ``index[i]`` (a column of ``vectors``) at ``x[i]``, for every i."""
        x = np.asarray(x, dtype=float)
        e = np.clip(np.searchsorted(self.nodes, x, side="right") - 1, 0, self.elements - 1)
        h = self.nodes[e + 1] - self.nodes[e]
        s = (x - self.nodes[e]) / h
        if self.dofs_per_node == 1:
            return vectors[e, index] * (1 - s) + vectors[e + 1, index] * s
        n = _beam_shapes(s, h, self.phi[e], 0)
        dofs = np.stack([2 * e, 2 * e + 1, 2 * e + 2, 2 * e + 3], axis=1)
        return np.sum(n * vectors[dofs, index[:, None]], axis=1)


def _rotation_shapes(s: np.ndarray, h: np.ndarray, phi: np.ndarray) -> np.ndarray:
    """Section-rotation shape functions psi of the interdependent element (Reddy 1997)."""
    a = 1.0 / (1.0 + phi)
    return np.stack(
        [
            6 * a / h * (s**2 - s),
            a * (3 * s**2 - (4 + phi) * s + 1 + phi),
            -6 * a / h * (s**2 - s),
            a * (3 * s**2 - (2 - phi) * s),
        ],
        axis=-1,
    )


def _beam_shapes(s: np.ndarray, h: np.ndarray, phi: np.ndarray, derivative: int) -> np.ndarray:
    """Displacement shape functions of the two-node beam element at s = (x - x_e)/h.

    Interdependent interpolation (Reddy 1997): for Phi = 0 the Hermite cubics.
    """
    a = 1.0 / (1.0 + phi)
    if derivative == 0:
        n = [
            a * (2 * s**3 - 3 * s**2 - phi * s + 1 + phi),
            a * h * (s**3 - (2 + phi / 2) * s**2 + (1 + phi / 2) * s),
            a * (-2 * s**3 + 3 * s**2 + phi * s),
            a * h * (s**3 - (1 - phi / 2) * s**2 - (phi / 2) * s),
        ]
    else:
        n = [
            a * (6 * s**2 - 6 * s - phi) / h,
            a * (3 * s**2 - (4 + phi) * s + 1 + phi / 2),
            a * (-6 * s**2 + 6 * s + phi) / h,
            a * (3 * s**2 - (2 - phi) * s - phi / 2),
        ]
    return np.stack(n, axis=-1)


def _mesh(
    intervals: Sequence[Interval],
    elements: int,
    attachments: Sequence[Attachment],
    base: int | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Nodes (a node at every interval end and attachment) and each element's interval.

    Elements are shared out in proportion to length on a ``base`` mesh, and every piece's
    count multiplied by ``elements / base``: meshes of 2, 4, ... times the base are nested
    refinements (h halves everywhere), as Richardson's extrapolation needs.
    """
    ends = np.concatenate([[0.0], np.cumsum([i.length for i in intervals])])
    total = ends[-1]
    breaks = np.unique(np.concatenate([ends, [a.position for a in attachments]]))
    base = base or elements
    factor = max(1, round(elements / base))
    pieces, owner = [], []
    for start, stop in itertools.pairwise(breaks):
        n = max(1, round(base * (stop - start) / total)) * factor
        pieces.append(np.linspace(start, stop, n + 1)[:-1])
        mid = 0.5 * (start + stop)
        owner.append(np.full(n, min(np.searchsorted(ends, mid) - 1, len(intervals) - 1)))
    nodes = np.append(np.concatenate(pieces), total)
    return nodes, np.concatenate(owner)


def _assemble(ke: np.ndarray, me: np.ndarray, dofs: np.ndarray, n: int) -> tuple[sp.csr_array, ...]:
    rows = np.broadcast_to(dofs[:, :, None], ke.shape).ravel()
    cols = np.broadcast_to(dofs[:, None, :], ke.shape).ravel()
    K = sp.coo_array((ke.ravel(), (rows, cols)), shape=(n, n)).tocsr()
    M = sp.coo_array((me.ravel(), (rows, cols)), shape=(n, n)).tocsr()
    return K, M


def _strain_rows(rows: np.ndarray, dofs: np.ndarray, n: int) -> sp.csr_array:
    """The sparse G of K = G^T G from element rows (E, r, d) on element DOFs (E, d)."""
    e, r, _ = rows.shape
    row_index = np.broadcast_to((np.arange(e)[:, None] * r + np.arange(r))[:, :, None], rows.shape)
    col_index = np.broadcast_to(dofs[:, None, :], rows.shape)
    shape = (e * r, n)
    return sp.coo_array((rows.ravel(), (row_index.ravel(), col_index.ravel())), shape=shape).tocsr()


def _finish(
    nodes: np.ndarray,
    per_node: int,
    K: sp.csr_array,
    M: sp.csr_array,
    attachments: Sequence[Attachment],
    constrained: list[int],
    phi: np.ndarray,
    strain: sp.csr_array,
    softening: sp.csr_array | None = None,
    geometric: sp.csr_array | None = None,
    restrained: tuple[bool, bool] = (False, False),
) -> FEModel:
    """Attachments, supports and the rigid-body count; ``restrained`` says whether a
    foundation (translation and rotation) or an axial force (rotation) gives the rigid-body
    motions energy."""
    n = K.shape[0]
    extra_k, extra_m = np.zeros(n), np.zeros(n)
    for a in attachments:
        node = int(np.argmin(np.abs(nodes - a.position)))
        extra_m[per_node * node] += a.mass if per_node == 2 else a.mass + a.inertia
        extra_k[per_node * node] += (
            a.stiffness if per_node == 2 else a.stiffness + (a.rotational_stiffness)
        )
        if per_node == 2:
            extra_m[2 * node + 1] += a.inertia
            extra_k[2 * node + 1] += a.rotational_stiffness
    K = (K + sp.diags_array(extra_k)).tocsr()
    M = (M + sp.diags_array(extra_m)).tocsr()
    keep = np.ones(n, bool)
    keep[constrained] = False
    free = np.flatnonzero(keep)
    rigid = _rigid_count(nodes, per_node, constrained, attachments, restrained)
    springs = np.flatnonzero(extra_k)
    grounded = sp.coo_array(
        (np.sqrt(extra_k[springs]), (np.arange(springs.size), springs)), shape=(springs.size, n)
    )
    G = sp.vstack([strain, grounded]).tocsc()[:, free].tocsr()
    H = None if softening is None else softening.tocsc()[:, free].tocsr()
    Kg = None if geometric is None else geometric.tocsc()[free][:, free].tocsr()
    return FEModel(nodes, per_node, K[free][:, free], M[free][:, free], free, phi, rigid, G, H, Kg)


def _rigid_count(
    nodes: np.ndarray,
    per_node: int,
    constrained: list[int],
    attachments: Sequence[Attachment],
    restrained: tuple[bool, bool] = (False, False),
) -> int:
    """Rigid-body modes left by the supports and springs: u = a (wave), w = a + b x (beam).

    ``restrained``: a foundation gives both motions energy, an axial force the rotation."""
    foundation, axial = restrained
    if foundation:
        return 0
    rows = [(0.0, 1.0)] if axial else []
    for dof in constrained:
        node, kind = divmod(dof, per_node)
        rows.append((1.0, nodes[node]) if kind == 0 else (0.0, 1.0))
    for a in attachments:
        if a.stiffness > 0 or (per_node == 1 and a.rotational_stiffness > 0):
            rows.append((1.0, a.position))
        if per_node == 2 and a.rotational_stiffness > 0:
            rows.append((0.0, 1.0))
    unknowns = per_node
    if not rows:
        return unknowns
    matrix = np.array(rows)[:, :unknowns] * np.array([1.0, 1.0 / nodes[-1]])[:unknowns]
    return unknowns - int(np.linalg.matrix_rank(matrix))


def wave_model(
    intervals: Sequence[Interval],
    elements: int,
    left: str,
    right: str,
    attachments: Sequence[Attachment] = (),
    lumped: bool = False,
    base: int | None = None,
) -> FEModel:
    """A string, rod or shaft of linear elements; ends ``fixed`` or ``free``."""
    nodes, owner = _mesh(intervals, elements, attachments, base)
    h = np.diff(nodes)
    s = np.array([i.stiffness for i in intervals])[owner] / h
    mu = np.array([i.mass for i in intervals])[owner] * h
    unit = np.array([[1.0, -1.0], [-1.0, 1.0]])
    ke = s[:, None, None] * unit
    mass = np.eye(2) / 2 if lumped else np.array([[2.0, 1.0], [1.0, 2.0]]) / 6
    me = mu[:, None, None] * mass
    e = np.arange(h.size)
    dofs = np.stack([e, e + 1], axis=1)
    K, M = _assemble(ke, me, dofs, nodes.size)
    constrained = [0] * (left == "fixed") + [nodes.size - 1] * (right == "fixed")
    root = np.sqrt(s)[:, None, None] * np.array([[[-1.0, 1.0]]])  # sqrt(s/h) (u_2 - u_1)
    G = _strain_rows(root, dofs, nodes.size)
    return _finish(nodes, 1, K, M, attachments, constrained, np.zeros(h.size), G)


_BEAM_CONSTRAINTS = {"clamped": (0, 1), "pinned": (0,), "sliding": (1,), "free": ()}


def beam_model(
    intervals: Sequence[Interval],
    elements: int,
    left: str,
    right: str,
    attachments: Sequence[Attachment] = (),
    lumped: bool = False,
    base: int | None = None,
) -> FEModel:
    """A beam of two-node elements (Hermite, or Timoshenko where ``shear`` is given)."""
    nodes, owner = _mesh(intervals, elements, attachments, base)
    h = np.diff(nodes)
    ei = np.array([i.stiffness for i in intervals])[owner]
    m = np.array([i.mass for i in intervals])[owner]
    shear = np.array([i.shear if i.shear is not None else np.inf for i in intervals])[owner]
    rotary = np.array([i.rotary for i in intervals])[owner]
    phi = 12 * ei / (shear * h**2)  # 0 for Euler-Bernoulli (infinite shear stiffness)
    foundation = np.array([i.foundation for i in intervals])[owner]
    axial = np.array([i.axial for i in intervals])[owner]
    ke = _beam_stiffness(ei, h, phi)
    me = _beam_lumped(m, h) if lumped else _beam_mass(m, rotary, h, phi)
    e = np.arange(h.size)
    dofs = np.stack([2 * e, 2 * e + 1, 2 * e + 2, 2 * e + 3], axis=1)
    size = 2 * nodes.size
    rows = _beam_strain(ei, shear, h, phi)
    soft, geometric = None, None
    if np.any(foundation) or np.any(axial):
        spring_rows, slope_rows = _winkler_and_slope_rows(h, phi)  # (E, r, 4), unit weight
        if np.any(foundation):  # int k_f N^T N dx, the foundation's stiffness
            rows = np.concatenate([rows, np.sqrt(foundation)[:, None, None] * spring_rows], 1)
        if np.any(axial):  # int P N'^T N' dx, the geometric stiffness (Petyt section 3.9)
            unit = np.einsum("erk,erl->ekl", slope_rows, slope_rows)
            ke = ke + axial[:, None, None] * unit
            geometric, _ = _assemble(unit, unit, dofs, size)
            weight = np.sqrt(np.abs(axial))[:, None, None] * slope_rows
            if np.any(axial > 0):
                rows = np.concatenate([rows, np.where(axial > 0, 1, 0)[:, None, None] * weight], 1)
            if np.any(axial < 0):
                soft = _strain_rows(np.where(axial < 0, 1, 0)[:, None, None] * weight, dofs, size)
        if np.any(foundation):
            ke = ke + foundation[:, None, None] * np.einsum(
                "erk,erl->ekl", spring_rows, spring_rows
            )
    K, M = _assemble(ke, me, dofs, size)
    last = 2 * (nodes.size - 1)
    constrained = list(_BEAM_CONSTRAINTS[left]) + [last + d for d in _BEAM_CONSTRAINTS[right]]
    G = _strain_rows(rows, dofs, size)
    restrained = (bool(np.any(foundation)), bool(np.any(axial)))
    return _finish(nodes, 2, K, M, attachments, constrained, phi, G, soft, geometric, restrained)


def _winkler_and_slope_rows(h: np.ndarray, phi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Rows sqrt(g h) N(g) at 4 Gauss points and sqrt(g h) N'(g) at 3, per element: their
    products sum to int N^T N dx and int N'^T N' dx exactly (degrees 6 and 4)."""
    out = []
    for points, derivative in ((4, 0), (3, 1)):
        x, w = np.polynomial.legendre.leggauss(points)
        s, g = (x + 1) / 2, w / 2
        rows = [
            np.sqrt(gi * h)[:, None] * _beam_shapes(np.full_like(h, si), h, phi, derivative)
            for si, gi in zip(s, g, strict=True)
        ]
        out.append(np.stack(rows, axis=1))
    return out[0], out[1]


def _beam_strain(ei: np.ndarray, shear: np.ndarray, h: np.ndarray, phi: np.ndarray) -> np.ndarray:
    """Rows of G for each element: sqrt(EI w h/2) psi' at the 2 Gauss points, sqrt(kGA h) gamma.

    psi' is linear along the element and the shear strain gamma = w' - psi constant, so
    the rows reproduce the element stiffness exactly: k_e = G_e^T G_e.
    """
    a = 1.0 / (1.0 + phi)
    rows = []
    for g in (0.5 - 0.5 / math.sqrt(3), 0.5 + 0.5 / math.sqrt(3)):
        d_psi = np.stack(
            [
                6 * a / h**2 * (2 * g - 1),
                a / h * (6 * g - 4 - phi),
                -6 * a / h**2 * (2 * g - 1),
                a / h * (6 * g - 2 + phi),
            ],
            axis=-1,
        )
        rows.append(np.sqrt(ei * h / 2)[:, None] * d_psi)
    if np.any(np.isfinite(shear)):
        half = np.full_like(h, 0.5)
        gamma = _beam_shapes(half, h, phi, 1) - _rotation_shapes(half, h, phi)
        weight = np.sqrt(np.where(np.isfinite(shear), shear * h, 0.0))
        rows.append(weight[:, None] * gamma)
    return np.stack(rows, axis=1)


def _sym(upper: list[list[np.ndarray | float]], shape: tuple[int, ...]) -> np.ndarray:
    """A (E, 4, 4) symmetric array from its upper triangle, given row by row."""
    out = np.zeros((*shape, 4, 4))
    for i in range(4):
        for j in range(i, 4):
            out[..., i, j] = out[..., j, i] = upper[i][j - i]
    return out


def _beam_stiffness(ei: np.ndarray, h: np.ndarray, phi: np.ndarray) -> np.ndarray:
    c = ei / ((1 + phi) * h**3)
    k = _sym(
        [
            [12, 6 * h, -12, 6 * h],
            [(4 + phi) * h**2, -6 * h, (2 - phi) * h**2],
            [12, -6 * h],
            [(4 + phi) * h**2],
        ],
        h.shape,
    )
    return c[:, None, None] * k


def _beam_mass(m: np.ndarray, rotary: np.ndarray, h: np.ndarray, phi: np.ndarray) -> np.ndarray:
    """Consistent mass (Friedman & Kosmatka 1993; the Hermite one at Phi = 0)."""
    p = phi
    t = _sym(
        [
            [
                70 * p**2 + 147 * p + 78,
                (35 * p**2 + 77 * p + 44) * h / 4,
                35 * p**2 + 63 * p + 27,
                -(35 * p**2 + 63 * p + 26) * h / 4,
            ],
            [
                (7 * p**2 + 14 * p + 8) * h**2 / 4,
                (35 * p**2 + 63 * p + 26) * h / 4,
                -(7 * p**2 + 14 * p + 6) * h**2 / 4,
            ],
            [70 * p**2 + 147 * p + 78, -(35 * p**2 + 77 * p + 44) * h / 4],
            [(7 * p**2 + 14 * p + 8) * h**2 / 4],
        ],
        h.shape,
    )
    q = (3 - 15 * p) * h
    r = _sym(
        [
            [36 + 0 * p, q, -36 + 0 * p, q],
            [(10 * p**2 + 5 * p + 4) * h**2, -q, (5 * p**2 - 5 * p - 1) * h**2],
            [36 + 0 * p, -q],
            [(10 * p**2 + 5 * p + 4) * h**2],
        ],
        h.shape,
    )
    a = (m * h / (210 * (1 + p) ** 2))[:, None, None]
    b = (rotary / (30 * (1 + p) ** 2 * h))[:, None, None]
    return a * t + b * r


def _beam_lumped(m: np.ndarray, h: np.ndarray) -> np.ndarray:
    """HRZ lumped mass: m h/2 on each w, m h^3/78 on each theta."""
    d = np.stack([m * h / 2, m * h**3 / 78, m * h / 2, m * h**3 / 78], axis=-1)
    return d[:, :, None] * np.eye(4)


def buckling_load(
    build: Callable[[int, int], FEModel], axial: float, rate: int, start: int
) -> tuple[float, float]:
    """The critical compression P_cr [N] of a beam model, and a bound on its relative error.

    K_0 v = P_cr K_g v, K_0 = K - P K_g the stiffness without the axial force ``axial``
    (bending, foundation, springs), solved densely on meshes of ``start``, 2 and 4 times as
    many elements, and extrapolated (Richardson) at the observed rate, clipped to
    1 ... ``rate`` as in :func:`single_mesh`; the error bound is the extrapolation's own
    correction, which exceeds what is left of the error once the meshes are asymptotic. A
    translation that neither matrix resists (w = const: sliding or free ends, no foundation)
    is removed first; a rigid rotation that the stiffness does not resist gives P_cr = 0 (any
    compression topples it).
    """
    values = []
    for factor in (1, 2, 4):
        model = build(start * factor, start)
        k0 = (model.stiffness - axial * model.geometric).toarray()
        kg = model.geometric.toarray()
        n = model.nodes.size
        translation = np.zeros(2 * n)
        translation[0::2] = 1.0
        rotation = np.zeros(2 * n)
        rotation[0::2], rotation[1::2] = model.nodes, 1.0
        rigid = np.stack([translation[model.free], rotation[model.free]], 1)
        rigid /= np.linalg.norm(rigid, axis=0)
        # the rigid motions K_0 does not resist: their energy, from the element strains (a
        # sum of squares), at round-off level
        strained = model.strain @ rigid
        energy = strained.T @ strained - max(axial, 0.0) * (rigid.T @ (model.geometric @ rigid))
        level, directions = np.linalg.eigh(energy)
        null = directions[:, level <= (1e-9 * abs(model.strain).max()) ** 2].T
        keep = np.ones(k0.shape[0], bool)
        if null.shape[0]:
            z = rigid @ null[0]
            if null.shape[0] > 1 or z @ kg @ z > 1e-12 * np.abs(kg).max():
                return 0.0, 0.0  # a rigid rotation: any compression topples it
            keep[int(np.argmax(np.abs(z)))] = False  # a translation, neutral in both
        last = int(keep.sum()) - 1
        _, vector = scipy.linalg.eigh(
            kg[np.ix_(keep, keep)], k0[np.ix_(keep, keep)], subset_by_index=[last, last]
        )
        v = np.zeros(keep.size)
        v[keep] = vector[:, 0]
        # its Rayleigh quotient from the element strains (a sum of squares: no cancellation
        # in v^T K_0 v, which a stiff mesh's round-off would spoil; module docstring)
        geometric = v @ (model.geometric @ v)
        strain = np.sum((model.strain @ v) ** 2) - max(axial, 0.0) * geometric
        values.append(strain / geometric)
    p0, p1, p2 = values
    step = abs(p1 - p2)
    with np.errstate(divide="ignore", invalid="ignore"):
        observed = math.log(abs(p0 - p1) / step) / math.log(2.0) if step > 0 else rate
    slow = min(max(observed, 1.0), rate) if math.isfinite(observed) else 1.0
    correction = (p2 - p1) / (2.0**slow - 1)
    best = p2 + correction  # Richardson: the error left is of the next order
    return float(best), max(abs(correction) / best, FLOOR)


# -- accuracy control -------------------------------------------------------------------------


@dataclass(frozen=True)
class ConvergedModes:
    """Eigenvalues with error bounds, from a sequence of meshes (module docstring).

    Attributes
    ----------
    eigenvalues : ndarray
        Best estimate of each lambda_n = omega_n^2.
    errors : ndarray
        Relative error bound of each *frequency* omega_n (half that of lambda_n).
    roundoff : ndarray
        The round-off part of ``errors``.
    model : FEModel
        The mesh whose vectors are ``vectors``; ``vectors`` the modes on it (all DOFs).
    meshes : list of int
        Elements of every mesh solved.
    source : ndarray of int
        Which mesh each eigenvalue is taken from (index into ``meshes``).
    extrapolated : ndarray of bool
        Whether each eigenvalue is a Richardson extrapolation.
    rigid_body_modes : int
    """

    eigenvalues: np.ndarray
    errors: np.ndarray
    roundoff: np.ndarray
    model: FEModel
    vectors: np.ndarray
    meshes: list[int]
    source: np.ndarray
    extrapolated: np.ndarray
    rigid_body_modes: int


def single_mesh(
    build: Callable[[int, int], FEModel], elements: int, count: int, rate: int
) -> ConvergedModes:
    """Modes of one mesh, with error estimates from companion meshes of 1/2 and 1/4 the elements.

    ``build(elements, base)`` is as for :func:`converged_modes`. The estimate is the change
    from the half mesh, |lambda_(2h) - lambda_h| / (2^p - 1), at the rate p observed
    from the three meshes (clipped to 1 ... r: never faster than the theoretical rate r, as
    :func:`converged_modes` does): on a coarse mesh, short of the asymptotic range, the
    theoretical rate alone would understate the error. Where the quarter mesh does not
    resolve a mode (half a mode per element), or there is none (fewer than 4 elements, or a
    number not divisible by 4), p = 1: the change itself.
    """
    half = max(1, elements // 2)
    quarter = half // 2 if half % 2 == 0 else 0
    base = quarter or half
    model = build(2 * half, base)
    lam, vectors, roundoff, rigid = model.solve(count)
    count = lam.size
    coarse = build(half, base)
    lam_c = coarse.solve(count)[0]
    n = min(lam.size, lam_c.size)
    disc = np.full(count, np.inf)
    ratio = model.elements / coarse.elements
    step = np.abs(lam_c[:n] - lam[:n])
    slow = np.ones(n)
    meshes = [coarse.elements, model.elements]
    if quarter:
        rough = build(quarter, base)
        lam_q = rough.solve(n)[0]
        k = min(n, lam_q.size, int(0.5 * rough.elements))  # modes the rough mesh resolves
        with np.errstate(divide="ignore", invalid="ignore"):
            observed = np.log(np.abs(lam_q[:k] - lam_c[:k]) / step[:k]) / math.log(
                coarse.elements / rough.elements
            )
        slow[:k] = np.clip(np.nan_to_num(observed, nan=1.0), 1.0, rate)
        meshes.insert(0, rough.elements)
    with np.errstate(divide="ignore", invalid="ignore"):
        disc[:n] = step / (ratio**slow - 1) / np.where(lam[:n] > 0, lam[:n], 1.0)
    errors = np.maximum((disc + roundoff) / 2, FLOOR)
    errors[lam == 0] = 0.0
    return ConvergedModes(
        lam,
        errors,
        roundoff / 2,
        model,
        vectors,
        meshes,
        np.full(count, len(meshes) - 1),
        np.zeros(count, bool),
        rigid,
    )


def converged_modes(
    build: Callable[[int, int], FEModel],
    count: int,
    tolerance: float,
    rate: int,
    start: int,
    resolve: float,
) -> ConvergedModes:
    """The lowest ``count`` eigenvalues, each within ``tolerance`` (relative, on omega).

    Parameters
    ----------
    build : callable
        ``build(elements, base)`` returns the model on a mesh of about that many elements,
        a nested refinement of the mesh built with ``base`` elements.
    count : int
        Number of modes (rigid-body ones included).
    tolerance : float
        Relative error wanted on every frequency.
    rate : int
        The theoretical convergence rate r of the eigenvalues (2: linear, 4: cubic elements).
    start : int
        Elements of the first mesh.
    resolve : float
        Modes per element a mesh is asked for (higher modes are not yet resolved on it).

    Returns
    -------
    ConvergedModes
        Each mode from the mesh pair with the smallest error bound; a warning
        (:class:`AccuracyWarning`) names the modes that round-off keeps above the tolerance.
    """
    meshes: list[int] = []
    values: list[np.ndarray] = []  # eigenvalues per mesh, NaN-padded to count
    offs: list[np.ndarray] = []
    finest: tuple[FEModel, np.ndarray] | None = None
    rigid = 0
    best = np.full(count, np.nan)
    bound = np.full(count, np.inf)
    rnd = np.full(count, np.inf)
    source = np.zeros(count, int)
    extrapolated = np.zeros(count, bool)
    elements = start
    factor = 2.0**rate
    stalled = np.zeros(count, bool)
    extrapolations: list[np.ndarray] = []
    while True:
        model = build(elements, start)
        wanted = min(count, model.free.size, max(4, math.ceil(resolve * model.elements)))
        lam, vectors, roundoff, rigid = model.solve(wanted)
        pad = np.full(count, np.nan)
        pad[: lam.size] = lam
        rpad = np.full(count, np.inf)
        rpad[: lam.size] = roundoff
        meshes.append(model.elements)
        values.append(pad)
        offs.append(rpad)
        finest = (model, vectors)
        j = len(values) - 1
        scale = np.where(pad > 0, pad, 1.0)
        zero = pad == 0
        # raw value with the estimate from the previous mesh
        if j >= 1:
            ratio = (meshes[j] / meshes[j - 1]) ** rate
            step = values[j] - values[j - 1]
            rich = values[j] + step / (ratio - 1)
            disc_raw = np.abs(step) / (ratio - 1) / scale
            cand = []
            if j >= 2:
                ratio_p = (meshes[j - 1] / meshes[j - 2]) ** rate
                prev = values[j - 1] + (values[j - 1] - values[j - 2]) / (ratio_p - 1)
                with np.errstate(divide="ignore", invalid="ignore"):
                    observed = np.log2(np.abs(values[j - 2] - values[j - 1]) / np.abs(step))
                observed *= math.log(2) / math.log(meshes[j] / meshes[j - 1])
                asymptotic = np.abs(observed - rate) <= 1.0
                # the raw value's estimate, at the slower of the theoretical and observed rates
                slow = np.clip(np.nan_to_num(observed, nan=1.0), 1.0, rate)
                disc_raw = np.maximum(disc_raw, np.abs(step) / (ratio ** (slow / rate) - 1) / scale)
                cand.append((values[j], disc_raw + offs[j], offs[j], False))
                disc_rich = np.where(asymptotic, np.abs(rich - prev) / scale, np.inf)
                if j >= 3:  # the extrapolations converge at the next order: a tighter bound
                    older = extrapolations[-1]
                    with np.errstate(divide="ignore", invalid="ignore"):
                        next_order = np.abs(prev - older) >= 2.0 ** (rate + 1) * np.abs(rich - prev)
                    tight = np.abs(rich - prev) / scale * SAFETY / (2.0 ** (rate + 2) - 1)
                    disc_rich = np.where(asymptotic & next_order, tight, disc_rich)
                extrapolations.append(prev)
                rnd_rich = offs[j] * factor / (factor - 1) + offs[j - 1] / (factor - 1)
                cand.append((rich, disc_rich + rnd_rich, rnd_rich, True))
            else:
                cand.append((values[j], disc_raw + offs[j], offs[j], False))
            for value, err, ro, extra in cand:
                # relative error of omega = half that of lambda; never below FLOOR
                err = np.where(zero, 0.0, np.maximum(err / 2, FLOOR))
                better = np.isfinite(err) & (err < bound)
                best = np.where(better, value, best)
                bound = np.where(better, err, bound)
                rnd = np.where(better, np.where(zero, 0.0, ro) / 2, rnd)
                source = np.where(better, j, source)
                extrapolated = np.where(better, extra, extrapolated)
            # a mode stalls when round-off alone on this mesh exceeds its best bound so far:
            # finer meshes only add round-off
            stalled |= np.isfinite(offs[j]) & (offs[j] / 2 >= bound) & (bound > tolerance)
        if np.all((bound <= tolerance) | stalled):
            break
        if 2 * model.free.size > MAX_DOF:  # the next mesh would be too big
            break
        elements *= 2
    short = np.nonzero(bound > tolerance)[0]
    if short.size:
        names = ", ".join(str(i + 1) for i in short[:10]) + (" ..." if short.size > 10 else "")
        cause = (
            "round-off in the factorization of the stiffness (not the mesh) limits"
            if np.all(stalled[short])
            else f"the largest mesh ({meshes[-1]:,} elements) limits"
        )
        warnings.warn(
            f"modes {names}: {cause} the accuracy to {np.max(bound[short]):.1e}, "
            f"above the tolerance {tolerance:g}",
            AccuracyWarning,
            stacklevel=_caller(),
        )
    if np.any(np.isnan(best)):
        raise AnalysisError("the finite-element meshes could not resolve every mode asked for")
    # vectors from the finest mesh
    model, vectors = finest
    if vectors.shape[1] < count:
        raise AnalysisError("the finest mesh did not resolve every mode asked for")
    return ConvergedModes(
        best, bound, rnd, model, vectors[:, :count], meshes, source, extrapolated, rigid
    )
