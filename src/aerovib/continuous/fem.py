r"""One-dimensional finite elements for strings, rods, shafts and beams, and their round-off.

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
the mesh, stops a mode short of the tolerance. No bound is claimed below
:data:`aerovib.continuous.accuracy.FLOOR`. A mesh
whose a-priori round-off bound on the lowest elastic frequency exceeds :data:`ROUNDOFF_LIMIT`
(:func:`roundoff_estimate`) is refused before it is solved.

The accuracy control over a sequence of meshes is in :mod:`.accuracy`, the buckling load in
:mod:`.buckling`.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
import scipy.linalg as la
import scipy.sparse as sp

from ..numerics.deflation import NULL_TOLERANCE
from ..numerics.eigen import RigidMotions, eigensolve
from ..numerics.threads import one_blas_thread
from .accuracy import (  # re-exported: they lived here
    FLOOR,
    MAX_DOF,
    SAFETY,
    AccuracyWarning,
    ConvergedModes,
    converged_modes,
    single_mesh,
)
from .buckling import buckling_load

__all__ = [
    "FLOOR",
    "MAX_DOF",
    "SAFETY",
    "AccuracyWarning",
    "Attachment",
    "ConvergedModes",
    "FEModel",
    "Interval",
    "beam_model",
    "buckling_load",
    "converged_modes",
    "roundoff_estimate",
    "single_mesh",
    "wave_model",
]

EPS = np.finfo(float).eps
ROUNDOFF_FACTOR = 0.05
"""Factor on the worst-case first-order round-off bound eps ||K|| ||phi||^2 / lambda.

Measured on cantilevers of 20 to 5,000 Hermite elements (SuperLU in symmetric mode), the
actual round-off of the solver's Ritz values was at most 7e-3 of the worst-case bound (0.05
keeps a margin of 7); the strain Rayleigh quotients used here are more accurate still."""

ROUNDOFF_LIMIT = 1.0
"""A mesh whose a-priori round-off bound on its lowest elastic frequency exceeds this is refused."""


def roundoff_estimate(coarse: FEModel, elements: int) -> tuple[float, float]:
    """The condition number kappa = lambda_max / lambda_1 of a mesh of ``elements`` elements,
    and the round-off bound it puts on the lowest elastic frequency, ROUNDOFF_FACTOR eps
    kappa / 2 (module docstring), estimated from the ``coarse`` mesh without building the fine.

    lambda_1 is the coarse mesh's lowest elastic eigenvalue (a Rayleigh-Ritz upper bound);
    lambda_max is s = max K_ii / M_ii, which grows as N^2 on a second-order (string, rod,
    shaft) mesh and as N^4 on a beam mesh, scaled from the coarse mesh by that power.
    """
    top = float(np.max(coarse.stiffness.diagonal() / coarse.mass.diagonal()))
    top *= max(1.0, elements / coarse.elements) ** coarse.spectrum_order
    lam = coarse.solve(min(coarse.rigid_body_modes + 1, coarse.free.size))[0][-1]
    if not lam > 0:
        return math.inf, math.inf
    kappa = top / lam
    return kappa, ROUNDOFF_FACTOR * EPS * kappa / 2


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

    @property
    def spectrum_order(self) -> int:
        """p of lambda_max ~ N^p: 4 on a beam mesh (two DOFs a node), 2 on a wave mesh."""
        return 4 if self.dofs_per_node == 2 else 2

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
        pairs = eigensolve(
            self.stiffness,
            self.mass,
            count,
            rigid_body_modes=self.rigid_body_modes,
            rigid_motions=self.rigid_motions(),
        )
        # sign: the first clearly nonzero DOF from x = 0 positive (as the closed forms)
        # in place where it can be: on a fine mesh each n-by-k temporary costs its page faults
        v = pairs.vectors  # this solve's own array
        clear = 1e-6 * np.maximum(np.max(v, axis=0), -np.min(v, axis=0))  # of max |v|
        first = np.argmax((v > clear) | (v < -clear), axis=0)
        v *= np.where(v[first, np.arange(v.shape[1])] < 0, -1.0, 1.0)
        vectors = np.zeros((self.nodes.size * self.dofs_per_node, v.shape[1]))
        vectors[self.free] = v
        energy = _squares(self.strain @ v)
        if self.softening is not None:
            energy = energy - _squares(self.softening @ v)
        work = self.mass @ v
        work *= v
        lam = energy / np.sum(work, axis=0)
        rigid = min(self.rigid_body_modes, lam.size)
        lam[:rigid] = 0.0
        norm_k = float(abs(self.stiffness).sum(axis=1).max())
        size = np.sum(np.multiply(v, v, out=work), axis=0)
        roundoff = np.divide(
            ROUNDOFF_FACTOR * EPS * norm_k * size, lam, out=np.zeros_like(lam), where=lam > 0
        )
        return lam, vectors, roundoff, rigid

    def ritz_values(self, fine: FEModel, vectors: np.ndarray) -> np.ndarray:
        """Upper bounds of this mesh's lowest eigenvalues from a finer nested mesh's modes.

        ``vectors`` (all DOFs of ``fine``, whose nodes include this mesh's) are restricted to
        this mesh's nodes, the nodal values of their interpolants here; the Rayleigh-Ritz
        values of that subspace, with K's projection in strain form (G V)^T (G V) - (H V)^T
        (H V), satisfy theta_j >= lambda_j of this mesh (Courant-Fischer). Each costs two
        sparse products and a k x k eigenproblem, against a Lanczos solve of the mesh; a
        mode's restricted vector differs from this mesh's mode by the interpolation error, so
        theta_j - lambda_j is of second order in it. This mesh's own :meth:`solve` when the
        subspace is too big for it (more than a tenth of its DOFs) or degenerate.
        """
        count = vectors.shape[1]
        at = np.searchsorted(fine.nodes, self.nodes).clip(0, fine.nodes.size - 1)
        nested = np.allclose(fine.nodes[at], self.nodes, rtol=0, atol=1e-9 * fine.nodes[-1])
        if not nested or 10 * count > self.free.size:
            return self.solve(count)[0]
        per = self.dofs_per_node
        V = vectors[(per * at[:, None] + np.arange(per)).ravel()][self.free]
        with one_blas_thread():  # tall and thin: memory-bound
            GV = self.strain @ V
            Kp = GV.T @ GV
            if self.softening is not None:
                HV = self.softening @ V
                Kp = Kp - HV.T @ HV
            Mp = V.T @ (self.mass @ V)
        try:
            theta = la.eigh((Kp + Kp.T) / 2, (Mp + Mp.T) / 2, eigvals_only=True)
        except la.LinAlgError:  # the restricted vectors are (nearly) dependent
            return self.solve(count)[0]
        theta[: min(self.rigid_body_modes, count)] = 0.0
        return theta

    def rigid_motions(self) -> RigidMotions | None:
        """The rigid-body modes on the free DOFs, and the DOFs of the middle node that hold them.

        u = a (wave), w = a + b x with rotation b (beam): the ``rigid_body_modes``
        combinations of least (scaled) support motion and K Z; None when the supports move
        (and when there are none). K Z at round-off is checked by
        :func:`aerovib.numerics.deflation.pseudo_inverse`, so that a nearly rigid mode is
        never taken for one. The supports are the free
        DOFs of the node nearest mid-span, clamping it (:mod:`aerovib.numerics.deflation`
        says why the middle).
        """
        r = self.rigid_body_modes
        if r == 0 or r > self.dofs_per_node:
            return None
        x = self.nodes - np.mean(self.nodes)
        if self.dofs_per_node == 1:
            shapes = np.ones((x.size, 1))
        else:  # translation (w = 1) and rotation (w = x, theta = 1), node by node
            shapes = np.zeros((2 * x.size, 2))
            shapes[0::2, 0] = 1.0
            shapes[0::2, 1], shapes[1::2, 1] = x, 1.0
        held = np.ones(shapes.shape[0], bool)
        held[self.free] = False
        candidates = shapes[self.free]
        norm_k = float(abs(self.stiffness).sum(axis=1).max())
        A = np.vstack([shapes[held], (self.stiffness @ candidates) / norm_k])
        combination = np.linalg.svd(A, full_matrices=False)[2][-r:].T
        Z = candidates @ combination
        support = np.linalg.norm(shapes[held] @ combination, axis=0)
        if np.any(support > NULL_TOLERANCE * np.linalg.norm(combination, axis=0)):
            return None  # K Z is checked where it is used (numerics.deflation)
        per = self.dofs_per_node
        middle = per * int(np.argmin(np.abs(x)))
        dofs = np.flatnonzero((self.free >= middle) & (self.free < middle + per))
        if dofs.size < r:
            return None
        _, _, pivots = la.qr(Z[dofs].T, mode="economic", pivoting=True)
        supports = dofs[pivots[:r]]
        if np.linalg.matrix_rank(Z[supports]) < r:
            return None
        return RigidMotions(Z, supports)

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


def _squares(x: np.ndarray) -> np.ndarray:
    """The column sums of x**2, squaring x in place (``x`` a temporary)."""
    x *= x
    return np.sum(x, axis=0)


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
