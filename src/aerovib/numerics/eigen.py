r"""The one generalized eigen-solver front of aerovib: K phi = lambda M phi.

K and M are real symmetric, M positive definite, K positive semi-definite (rigid-body modes
allowed). Every modal analysis in aerovib (mdof systems, beam finite elements, flutter
structures) goes through :func:`eigensolve` or :class:`Pencil`, which choose the method:

* **dense** (:func:`scipy.linalg.eigh`) for dense matrices and small sparse ones. The lowest
  modes come from the *inverted* pair, M v = mu (K - sigma M) v with lambda = sigma + 1/mu:
  its absolute error is eps/(lambda_1 - sigma) in mu, so the lowest modes keep full relative
  accuracy on stiff models where ``eigh(K, M)`` loses them (on a 1,000-element beam, 8e-7
  against 7e-4, as benchmarks/bench_continuous.py shows). The highest modes are more
  accurate from the direct pair ``eigh(K, M)`` (error eps lambda_max / lambda_j); when the
  modes asked for span more than a factor 1e4, those above sqrt(lambda_max (lambda_1 - sigma))
  are taken from it.
* **shift-invert Lanczos** (ARPACK's, as :func:`scipy.sparse.linalg.eigsh` runs it with
  ``sigma``) for the lowest ``count`` modes of big sparse models (Ericsson & Ruhe, *Math.
  Comp.* 35 (1980) 1251; the ARPACK users' guide, Lehoucq, Sorensen & Yang, 1998, section
  4.3). The factorization of K - sigma M is the operator: SuperLU in symmetric mode
  (``permc_spec = "MMD_AT_PLUS_A"``, diagonal pivots) by default, CHOLMOD (scikit-sparse) when
  importable. The Ritz vectors come from the Lanczos factorization by one matrix product
  (:func:`.arpack.shift_invert_lanczos`), not from ``dseupd``'s reflectors.
* **strain-factor** for a dense problem whose K was assembled from springs (:class:`Springs`, K
  = B^T B) and is singular or too ill-conditioned for the dense route to keep 1e-10 relative
  accuracy (:attr:`Pencil._assembly_loses_digits`): the SVD of the scaled factor B S (S =
  M^-1/2) by LAPACK's gejsv, accurate to relative round-off times the condition number of B S
  with its rows and columns scaled (:meth:`Pencil._strain_modes`). Masses [1, 1], a spring of 1
  to ground and a coupling of 1e16: K holds 1 + 1e16 = 1e16 and is singular in float64, but
  lambda_1 = 1/2 (the masses move together on the ground spring, k / (m1 + m2)) comes out to
  eps. The rigid-body modes are the parts of the spring graph with no spring to ground; a model
  whose scaled condition number leaves the eigenvalues less than 1e-6 relative accuracy is
  refused (:class:`IllConditionedError`), as is an eigenvalue outside float64's range.

The shift. sigma = 0 when K factors with pivots well above round-off (K positive definite).
Otherwise K is singular (rigid-body modes, or a floating part) and the shift is negative,
sigma = -1e-10 s with the stiffness scale s = max_i K_ii / M_ii: K - sigma M is then positive
definite, its rigid-body modes are the largest mu = 1/(0 - sigma), and an elastic lambda keeps
a relative error of eps |sigma| / lambda. A pivot that stays zero or negative with that shift
means an eigenvalue below sigma: K is not positive semi-definite (:meth:`Pencil.shift` raises).
With symmetric (diagonal) pivoting the pivots are those of an LDL^T factorization, whose signs
count the eigenvalues below the shift (Sylvester's law of inertia).

Every mode is M-normalized (phi^T M phi = 1); a repeated eigenvalue gives an M-orthonormal
basis of its subspace. Each mode carries its residual

    r_j = ||K phi_j - lambda_j M phi_j|| / ||K phi_j||

(2-norms), and for a rigid-body mode (|lambda| <= 1e-14 s), where K phi is itself the error,
r_j = ||K phi_j|| / (s ||M phi_j||). Round-off alone makes r_j about eps lambda_max / lambda_j.
A small lambda is a rigid-body mode only when K is singular (the shift is negative): a
positive definite K has none, however heavy a mass makes lambda_1. The strain-factor route
reports the componentwise backward error instead (:func:`backward_errors`).

>>> import numpy as np
>>> K = np.array([[2.0, -1.0], [-1.0, 1.0]])
>>> pairs = eigensolve(K, np.eye(2))
>>> np.round(pairs.eigenvalues, 6)  # (3 -+ sqrt 5) / 2
array([0.381966, 2.618034])
>>> pairs.method
'dense'
"""

from __future__ import annotations

import contextlib
import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np
import scipy.linalg as la
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from ..errors import AnalysisError
from .arpack import shift_invert_lanczos
from .checks import _m_normalize, orthogonality, residuals, stiffness_scale
from .deflation import RigidMotions, pseudo_inverse
from .factorization import Factorization, Matrix, factorize, is_diagonal
from .springs import Springs, _scaled_condition, backward_errors
from .threads import one_blas_thread

__all__ = [
    "DENSE_SIZE",
    "RIGID_TOLERANCE",
    "SHIFT",
    "Eigenpairs",
    "Factorization",
    "IllConditionedError",
    "NotSemidefiniteError",
    "Pencil",
    "RigidMotions",
    "Springs",
    "backward_errors",
    "eigensolve",
    "factorize",
    "orthogonality",
    "residuals",
]

DENSE_SIZE = 300
"""Sparse problems with at most this many DOFs (or asking for half the modes) are solved dense."""

RIGID_TOLERANCE = 1e-14  # 1e-12 took mode 1 of a 1,000-element cantilever for rigid
"""|lambda| at or below this times the stiffness scale is a rigid-body mode (lambda = 0)."""

SHIFT = 1e-10
"""The negative shift for a singular K, as a fraction of the stiffness scale."""

PIVOT_TOLERANCE = 1e-12
"""A pivot at or below this fraction of its diagonal entry is a zero pivot (singular K)."""

WIDE_SPECTRUM = 1e4
"""(lambda_max - sigma) / (lambda_1 - sigma) above which the upper modes are solved directly."""

STRAIN_CONDITION = 1e-10
"""A springs model whose K leaves the dense route less relative accuracy takes the strain factor."""

ARPACK_RESTARTS = 1000
"""Restarts allowed to ARPACK (its default, 10 n, lets an ill-conditioned pencil run for hours)."""

LANCZOS_TOLERANCE = 1e-12
"""ARPACK's relative tolerance on the Ritz residuals, ||OP x - theta x|| <= tol |theta|. A
Ritz value's error is quadratic in that residual (the Kato-Temple inequality, |theta - mu| <=
||r||^2 / gap; Parlett, *The Symmetric Eigenvalue Problem*, SIAM, 1998): about 1e-24 / gap
relative, far below round-off, and the residual itself
sits below the round-off floor of ||K phi - lambda M phi|| that each mode reports. Machine
precision (tol 0) costs a fifth more solves and restarts for nothing measurable (the 1e6-DOF
chain: 40 solves against 34, the same eigenvalues to 1e-14; benchmarks/bench_mdof_modal.py)."""

RELAXED_TOLERANCE = 1e-10
"""ARPACK's relative tolerance on a second try, when LANCZOS_TOLERANCE was not reached (the
Rayleigh-Ritz step that follows refines the values)."""

RESOLVABLE = 1e-6
"""The strain-factor route refuses a model whose eigenvalue error bound exceeds this."""

SMALL_DENSE = 500
"""Problems of at most this many DOFs are solved on one BLAS thread (:meth:`Pencil.solve`)."""

WIDE_LANCZOS = 500_000
"""A sparse Lanczos on at least this many DOFs runs its vector work on the BLAS threads the
environment allows; a smaller one on one thread (:meth:`Pencil._solve`). Its Gram-Schmidt
products read the whole basis (n by ncv) at each step, and above about this size one core's
memory bandwidth is the limit: ``modal_analysis`` of 10 modes of a 1e6-DOF chain took
2.41-2.77 s of wall on two threads against 2.82-3.16 s on one (5 runs each, alternating, a
quiet 2-core machine), 0.58-0.83 s against 0.70-0.93 s at 3e5 DOFs, and at 1e5 DOFs two
threads were slower (0.23-0.30 s against 0.17-0.22 s). The thread count is the
environment's, not the machine's load of the moment, so a given set-up gives the same
numbers on every run (``make test`` and the sweeps' workers run one thread)."""

DENSE_LANCZOS = 1000
"""A dense problem of at least this many DOFs, asking for at most a tenth of its modes, takes
shift-invert Lanczos on the Cholesky factor of K (:meth:`Pencil._dense_lanczos`)."""


class NotSemidefiniteError(ValueError):
    """K - sigma M has a negative pivot: K has an eigenvalue below the (negative) shift."""


class IllConditionedError(ValueError):
    """float64 cannot resolve the modes: the scaled problem's condition number is too large."""


@dataclass(frozen=True)
class Eigenpairs:
    """Eigenvalues and M-orthonormal eigenvectors of K phi = lambda M phi, lowest first.

    Attributes
    ----------
    eigenvalues : ndarray, shape (k,)
        lambda_j = omega_j^2 [rad^2/s^2 for a mechanical model], ascending; rigid-body modes
        exactly 0.
    vectors : ndarray, shape (n, k)
        phi_j in columns, phi^T M phi = I.
    residuals : ndarray, shape (k,)
        ||K phi - lambda M phi|| / ||K phi|| per mode (module docstring).
    rigid_body_modes : int
        How many eigenvalues are zero (|lambda| <= RIGID_TOLERANCE s).
    method : str
        ``"dense"``, ``"strain-factor"`` or ``"shift-invert"``.
    sigma : float
        The shift used.
    scale : float
        The stiffness scale s = max K_ii / M_ii.
    condition : float
        The condition number of the scaled strain factor (``method`` ``"strain-factor"``);
        each eigenvalue's relative error is below 2 n eps times it. NaN for the other methods.
    orthogonality_error : float
        max of |Phi^T M Phi - I| and |Phi^T K Phi - diag(lambda)| / max lambda.
    """

    eigenvalues: np.ndarray
    vectors: np.ndarray
    residuals: np.ndarray
    rigid_body_modes: int
    method: str
    sigma: float
    scale: float
    condition: float = math.nan
    orthogonality_error: float = math.nan


class Pencil:
    """A pair (K, M) with what the solver learns about it once: its scale, shift, factorization.

    A system keeps its pencil, so that a validation (:meth:`shift`, which also proves K
    positive semi-definite) and later solves share one factorization.

    Parameters
    ----------
    stiffness, mass : ndarray or scipy.sparse matrix, shape (n, n)
        Symmetric K (positive semi-definite) and M (positive definite); both dense or both
        sparse.
    backend : {"auto", "superlu", "cholmod"}
        The sparse factorization (see :func:`factorize`).
    springs : Springs, optional
        The springs that K was assembled from (K = B^T B). A problem solved dense then takes
        the strain-factor route (:meth:`solve`), which keeps the lowest modes of stiff and
        graded models that K itself has lost to round-off.
    rigid_body_modes : int, optional
        The dimension of K's null space, when the caller knows it (a finite-element model
        knows its rigid-body motions). 0 says that K is positive definite however small its
        pivots are: a fine beam mesh factors with pivot ratios near 1e-13, below
        :data:`PIVOT_TOLERANCE`, and the negative shift that a singular K needs would crowd
        the lowest modes together (every lambda << |sigma| maps to mu ~ 1/|sigma|), so that
        the Lanczos iteration stalls.
    rigid_motions : RigidMotions, optional
        K's rigid-body modes and the DOFs that hold them, when the caller knows them. The
        lowest modes of a big sparse singular K then come from the pseudo-inverse
        (:mod:`aerovib.numerics.deflation`) instead of the crowded negative shift.
    """

    def __init__(
        self,
        stiffness: Matrix,
        mass: Matrix,
        backend: str = "auto",
        springs: Springs | None = None,
        rigid_body_modes: int | None = None,
        rigid_motions: RigidMotions | None = None,
    ):
        self.sparse = sp.issparse(stiffness) or sp.issparse(mass)
        if self.sparse:
            self.K, self.M = sp.csr_matrix(stiffness), sp.csr_matrix(mass)
        else:
            self.K, self.M = np.asarray(stiffness, float), np.asarray(mass, float)
        self.n = self.K.shape[0]
        self.backend = backend
        usable = springs is not None and bool(np.all(springs.stiffness >= 0))
        if not usable and self.n <= DENSE_SIZE:  # a small K given as a matrix, maybe of springs
            springs, usable = _matrix_springs(self.K), True
        self.springs = springs if usable else None
        self.rigid_body_modes = rigid_body_modes
        self.rigid_motions = rigid_motions
        self._factors: dict[float, Factorization] = {}
        self._cholesky: np.ndarray | None = None  # upper R, K = R^T R, once the shift proved it

    @cached_property
    def scale(self) -> float:
        """s = max_i K_ii / M_ii, the size of the stiffness (1 when K = 0)."""
        return stiffness_scale(self.K, self.M)

    def factor(self, sigma: float) -> Factorization:
        """The (cached) sparse factorization of K - sigma M (with pivoting for sigma > 0)."""
        if sigma not in self._factors:
            A = self.K - sigma * self.M if sigma else self.K
            self._factors[sigma] = factorize(A, self.backend, pivoting=sigma > 0)
        return self._factors[sigma]

    @cached_property
    def _default_shift(self) -> float:
        if self.sparse:
            f = self.factor(0.0)
            definite = self.rigid_body_modes == 0 or f.pivot_ratio > PIVOT_TOLERANCE
            if f.positive_definite and definite:
                return 0.0
            self._factors.pop(0.0)  # singular: not kept
            sigma = -SHIFT * self.scale
            f = self.factor(sigma)
            if f.positive_definite is False:
                raise NotSemidefiniteError(_NOT_PSD)
            if f.positive_definite is None:
                raise NotSemidefiniteError(_NOT_PSD + " (off-diagonal pivots were needed)")
            return sigma
        try:
            R = la.cholesky(self.K, lower=False, check_finite=False)
            ratio = np.diagonal(R) ** 2 / np.diagonal(self.K)
            if np.min(ratio, initial=np.inf) > PIVOT_TOLERANCE:
                self._cholesky = R  # the inverted pair reuses it
                return 0.0
        except la.LinAlgError:
            pass
        sigma = -SHIFT * self.scale
        try:
            la.cholesky(self.K - sigma * self.M, check_finite=False)
        except la.LinAlgError:
            raise NotSemidefiniteError(_NOT_PSD) from None
        return sigma

    def _rigid(self, values: np.ndarray, vectors: np.ndarray, kv: np.ndarray) -> np.ndarray:
        """Which modes are rigid: lambda negligible on the stiffness scale, and a strain energy
        at K's own round-off, phi^T K phi <= PIVOT_TOLERANCE max|K_ii| phi^T phi.

        The second test keeps the slow mode of a heavy mass elastic (lambda is tiny because M
        is huge, not because K is singular), whether or not K's factorization showed a zero
        pivot: a rank-deficient K assembled in floating point can factor with a small pivot.
        """
        small = np.abs(values) <= RIGID_TOLERANCE * self.scale
        if np.any(small):
            k_max = float(np.max(np.abs(self.K.diagonal()), initial=0.0))
            phi, k_phi = vectors[:, small], np.asarray(kv)[:, small]
            energy = np.abs(np.einsum("ij,ij->j", phi, k_phi))
            small[small] = energy <= PIVOT_TOLERANCE * k_max * np.einsum("ij,ij->j", phi, phi)
        return small

    def shift(self) -> float:
        """The default shift: 0 for positive definite K, else -1e-10 s (module docstring).

        Raises
        ------
        NotSemidefiniteError
            K has an eigenvalue below -1e-10 s: it is not positive semi-definite.
        """
        return self._default_shift

    def solve(self, count: int | None = None, sigma: float | None = None) -> Eigenpairs:
        """The ``count`` eigenpairs nearest ``sigma`` (default: the lowest), or all of them.

        Parameters
        ----------
        count : int, optional
            How many modes; all of them when None (dense only: a sparse problem above
            :data:`DENSE_SIZE` DOFs needs a count).
        sigma : float, optional
            Find the modes with lambda nearest this shift [same units as lambda]; default the
            lowest modes (shift 0, or the negative shift of a singular K).

        Returns
        -------
        Eigenpairs
        """
        # a small problem's LAPACK blocks are too small to share: two OpenBLAS threads only
        # wait for each other, and on a loaded machine for a core (benchmarks/
        # bench_continuous.py gives the figures)
        with one_blas_thread() if self.n <= SMALL_DENSE else contextlib.nullcontext():
            return self._solve(count, sigma)

    def _solve(self, count: int | None, sigma: float | None) -> Eigenpairs:
        n = self.n
        if count is not None and not 1 <= count <= n:
            raise ValueError(f"count must be between 1 and {n} (got {count})")
        lowest = sigma is None
        dense = not self.sparse or n <= DENSE_SIZE or count is None or 2 * count >= n
        if dense and self._dense_lanczos_applies(count, sigma, lowest):
            dense = False
        if dense and self.springs is not None and self._assembly_loses_digits:
            return self._strain_solve(count, sigma)
        shift = self.shift() if lowest else float(sigma)
        if dense:
            if count is None and self.sparse and n > DENSE_SIZE * 20:
                raise ValueError(
                    f"a sparse problem of {n} DOFs needs a count of modes (the lowest ones)"
                )
            return self._pairs(*self._dense(count, shift, lowest), "dense", shift)
        # the vector work on a few modes is memory-bound: one BLAS thread is faster than
        # several, and much faster on a loaded machine (the threads module), up to the size
        # where one core's memory bandwidth is the limit (WIDE_LANCZOS)
        with one_blas_thread() if n < WIDE_LANCZOS else contextlib.nullcontext():
            if self._dense_lanczos_applies(count, shift, lowest):
                values, vectors = self._refine(*self._dense_lanczos(count))
            elif lowest and shift != 0.0 and (deflated := self._deflated(count)) is not None:
                rigid = self.rigid_motions.shapes.shape[1]
                return self._pairs(*deflated, "shift-invert", 0.0, rigid)
            else:
                values, vectors = self._refine(*self._shift_invert(count, shift))
            return self._pairs(values, vectors, "shift-invert", shift)

    def _pairs(
        self,
        values: np.ndarray,
        vectors: np.ndarray,
        method: str,
        shift: float,
        known: int | None = None,
    ) -> Eigenpairs:
        """Sorted, M-normalized pairs with their residuals, rigid modes and orthogonality
        (``known``: the first that many are the rigid-body modes, lambda = 0 exactly)."""
        order = np.argsort(values, kind="stable")
        if np.any(order != np.arange(order.size)):  # most solvers give them sorted
            values, vectors = values[order], vectors[:, order]
        vectors = np.ascontiguousarray(vectors)
        vectors, kv, mv = _m_normalize(vectors, self.M, self.K @ vectors)
        if known is None:
            rigid = self._rigid(values, vectors, kv)
        else:
            rigid = np.arange(values.size) < known
        values = np.where(rigid, 0.0, values)
        return Eigenpairs(
            eigenvalues=values,
            vectors=vectors,
            residuals=residuals(self.K, self.M, values, vectors, self.scale, (kv, mv)),
            rigid_body_modes=int(np.count_nonzero(rigid)),
            method=method,
            sigma=shift,
            scale=self.scale,
            orthogonality_error=orthogonality(values, vectors, kv, mv),
        )

    def _dense_lanczos_applies(self, count: int | None, sigma: float | None, lowest: bool) -> bool:
        """A big dense problem asking for a few of its lowest modes, K positive definite."""
        if self.sparse or not lowest or count is None or self.n < DENSE_LANCZOS:
            return False
        if 10 * count > self.n or (self.springs is not None and self._assembly_loses_digits):
            return False
        return self.shift() == 0.0 and self._cholesky is not None

    def _dense_lanczos(self, count: int) -> tuple[np.ndarray, np.ndarray]:
        """The lowest ``count`` modes of a dense pair by shift-invert Lanczos at shift 0.

        The Cholesky factor K = R^T R that proved K positive definite (:meth:`shift`) serves
        as ``OPinv``: each Lanczos step costs two triangular solves (2 n^2), where ``eigh``
        reduces the whole pencil to tridiagonal form (about 8/3 n^3 with the Cholesky
        factor of M and sygst). The eigenvalues come from mu = 1/lambda, with the relative
        accuracy of the inverted pair (module docstring).
        """
        R = self._cholesky

        def solve(b: np.ndarray) -> np.ndarray:
            return la.cho_solve((R, False), b, check_finite=False)

        inverse = spla.LinearOperator((self.n, self.n), matvec=solve, matmat=solve, dtype=float)
        return self._lanczos(count, 0.0, inverse)

    def _dense(self, count: int | None, shift: float, lowest: bool) -> tuple[np.ndarray, ...]:
        K = self.K.toarray() if self.sparse else self.K
        M = self.M.toarray() if self.sparse else self.M
        n = self.n
        if not lowest:  # the modes nearest an interior shift: all of them, then the nearest
            values, vectors = la.eigh(K, M, check_finite=False)
            keep = np.sort(np.argsort(np.abs(values - shift), kind="stable")[: count or n])
            return values[keep], vectors[:, keep]
        A = K - shift * M if shift else K
        k = count or n
        # inverted pair M v = mu A v, mu = 1/(lambda - shift): the largest mu are the lowest modes
        try:
            mu, v = self._inverted(M, A, k, shift)
        except la.LinAlgError:  # A is not numerically positive definite: solve the direct pair
            return la.eigh(K, M, subset_by_index=_subset(0, k - 1, n), check_finite=False)
        mu, v = mu[::-1], v[:, ::-1]
        if not np.all(np.isfinite(mu)) or mu[0] == 0:
            raise IllConditionedError(_OUT_OF_RANGE)
        if mu[-1] > 0 and mu[0] / mu[-1] <= WIDE_SPECTRUM:
            return shift + 1.0 / mu, v / np.sqrt(mu)  # v^T M v = mu v^T A v = mu
        # a wide spectrum: mode j is taken from the direct pair when that is the more accurate,
        # (lambda_j - shift)^2 > lambda_max (lambda_1 - shift) (module docstring)
        direct, w = la.eigh(K, M, subset_by_index=_subset(0, k - 1, n), check_finite=False)
        top = max(direct[-1] - shift, self.scale)  # about lambda_max
        with np.errstate(divide="ignore"):
            inverted = np.where(mu > 0, shift + 1.0 / np.where(mu > 0, mu, 1.0), np.inf)
        use = (inverted - shift) ** 2 <= top / mu[0]
        values = np.where(use, inverted, direct)
        vectors = np.where(use, v / np.sqrt(np.where(use, mu, 1.0)), w)
        return values, vectors

    def _inverted(
        self, M: np.ndarray, A: np.ndarray, k: int, shift: float
    ) -> tuple[np.ndarray, np.ndarray]:
        """The k largest mu of M v = mu A v, v^T A v = 1 (what ``eigh(M, A)`` gives).

        At shift 0 the Cholesky factor A = K = R^T R that proved K positive definite is
        reused: C = R^-T M R^-1 (LAPACK sygst), C y = mu y, v = R^-1 y. ``eigh(M, A)`` would
        factor K a second time.
        """
        n = self.n
        subset = _subset(n - k, n - 1, n)
        R = self._cholesky if shift == 0.0 else None
        if R is None:
            return la.eigh(M, A, subset_by_index=subset, check_finite=False)
        C, info = la.lapack.dsygst(M, R, itype=1, lower=0)
        if info != 0:
            raise la.LinAlgError(f"sygst failed (info {info})")
        mu, y = la.eigh(C, lower=False, subset_by_index=subset, check_finite=False)
        return mu, la.solve_triangular(R, y, check_finite=False)

    @cached_property
    def _strain_modes(self) -> tuple[np.ndarray, np.ndarray, int, float]:
        """All modes from the strain factor: eigenvalues, vectors, rigid-body modes, condition.

        With M = S^-1 L L^T S^-1 (S = diag(M)^-1/2, L the Cholesky factor of the unit-diagonal
        S M S; L = I for a diagonal M) and K = B^T B, the pencil is the SVD of the scaled
        factor A = B S L^-T: lambda_j = sigma_j^2, phi_j = S L^-T v_j. LAPACK's gejsv
        (Drmac & Veselic, SIAM J. Matrix Anal. Appl. 29 (2008) 1322 and 1348; JOBA = 'F',
        row-pivoted QR then one-sided Jacobi) computes each sigma_j with a relative error
        about eps kappa, kappa the condition number of A once its rows and columns are scaled
        (Demmel et al., Linear Algebra Appl. 299 (1999) 21): stiff springs beside soft ones,
        and light masses beside heavy ones, cost nothing. K = B^T B itself is never
        factored, so the cancellation in its entries (1 + 1e16 = 1e16) never happens. The
        rigid-body modes are counted from the spring graph, never from a small number.
        """
        n = self.n
        B = self.springs.factor(n)
        M = self.M.toarray() if self.sparse else self.M
        scale = 1.0 / np.sqrt(np.diagonal(M))
        if not is_diagonal(M):
            L = la.cholesky(scale[:, None] * M * scale, lower=True, check_finite=False)
            A = la.solve_triangular(L, (B * scale).T, lower=True, check_finite=False).T

            def back(Y: np.ndarray) -> np.ndarray:
                return scale[:, None] * la.solve_triangular(L.T, Y, check_finite=False)
        else:
            A = B * scale

            def back(Y: np.ndarray) -> np.ndarray:
                return scale[:, None] * Y

        if A.shape[0] < n:  # gejsv needs rows >= columns; zero rows change nothing
            A = np.vstack([A, np.zeros((n - A.shape[0], n))])
        rigid = self.springs.floating_parts(n)
        # joba 2 = 'F' (full accuracy for row and column scaled A), jobu 3 = 'N', jobv 0 = 'V'
        sva, _, V, work, _, info = la.lapack.dgejsv(A, joba=2, jobu=3, jobv=0, jobr=0, jobp=0)
        if info != 0:
            raise np.linalg.LinAlgError(f"the SVD of the strain factor failed (info {info})")
        with np.errstate(over="ignore", under="ignore"):
            values = (sva * (work[0] / work[1]))[::-1] ** 2
        vectors = back(V[:, ::-1])
        values[:rigid] = 0.0
        elastic = values[rigid:]
        if np.any(elastic == 0) or not np.all(np.isfinite(elastic)):
            raise IllConditionedError(_OUT_OF_RANGE)
        condition = _scaled_condition(A, n - rigid)
        bound = 2 * n * np.finfo(float).eps * condition
        if bound > RESOLVABLE:
            raise IllConditionedError(
                f"the scaled stiffness has condition number {condition:.3g}: float64 resolves "
                f"its eigenvalues only to {bound:.1g} relative"
            )
        return values, vectors, rigid, condition

    @cached_property
    def _assembly_loses_digits(self) -> bool:
        """Whether the springs' K is too ill-conditioned for the dense route (use B instead).

        True when K is singular to its pivots (rigid-body modes, or a stiff coupling that
        rounding has made singular: 1 + 1e16 = 1e16), or when eps kappa(D^-1/2 K D^-1/2)
        > :data:`STRAIN_CONDITION` (D = diag K), the relative error the dense route can
        leave in the lowest eigenvalue (Demmel & Veselic, SIAM J. Matrix Anal. Appl. 13
        (1992) 1204). A well-conditioned model keeps the faster dense route: the SVD of the
        strain factor costs about ten times ``eigh``.
        """
        try:
            if self.shift() != 0.0:
                return True
        except NotSemidefiniteError:
            return True
        K = self.K.toarray() if self.sparse else self.K
        d = np.sqrt(np.diagonal(K))
        scaled = K / np.outer(d, d)
        try:
            R = la.cholesky(scaled, check_finite=False)
        except la.LinAlgError:
            return True
        rcond, _ = la.lapack.dpocon(R, float(np.max(np.sum(np.abs(scaled), axis=0))))
        return not rcond * STRAIN_CONDITION > np.finfo(float).eps

    def _strain_solve(self, count: int | None, sigma: float | None) -> Eigenpairs:
        values, vectors, rigid, condition = self._strain_modes
        k = count or self.n
        if sigma is None:
            keep = np.arange(k)
        else:
            keep = np.sort(np.argsort(np.abs(values - sigma), kind="stable")[:k])
        B = self.springs.factor(self.n)
        vectors = vectors[:, keep]
        vectors, kv, mv = _m_normalize(vectors, self.M, B.T @ (B @ vectors))
        values = values[keep]
        return Eigenpairs(
            eigenvalues=values,
            vectors=vectors,
            residuals=backward_errors(B, self.M, values, vectors),
            rigid_body_modes=int(np.count_nonzero(keep < rigid)),
            method="strain-factor",
            sigma=0.0 if sigma is None else float(sigma),
            scale=self.scale,
            condition=condition,
            orthogonality_error=orthogonality(values, vectors, kv, mv),
        )

    def _shift_invert(self, count: int, shift: float) -> tuple[np.ndarray, np.ndarray]:
        f = self.factor(shift)
        if f.positive_definite is False and f.pivot_ratio == 0.0:
            raise np.linalg.LinAlgError(
                f"K - sigma M is exactly singular at sigma = {shift:g}: choose another shift"
            )
        return self._lanczos(count, shift, f.operator())

    def _deflated(self, count: int) -> tuple[np.ndarray, np.ndarray] | None:
        """The rigid-body modes given (lambda = 0) and the lowest elastic ones by Lanczos on
        K's pseudo-inverse (:mod:`aerovib.numerics.deflation`); None without a usable null
        space."""
        rigid = self.rigid_motions
        if rigid is None or not 0 < rigid.shapes.shape[1] < count:
            return None
        found = pseudo_inverse(self.K, self.M, rigid, self.backend)
        if found is None:
            return None
        inverse, Z = found
        values, vectors = self._refine(*self._lanczos(count - Z.shape[1], 0.0, inverse))
        return np.r_[np.zeros(Z.shape[1]), values], np.hstack([Z, vectors])

    def _lanczos(
        self, count: int, shift: float, inverse: spla.LinearOperator
    ) -> tuple[np.ndarray, np.ndarray]:
        """ARPACK's shift-invert Lanczos with ``inverse`` = (K - shift M)^-1, bounded restarts
        (:func:`.arpack.shift_invert_lanczos`: the Ritz vectors by one matrix product).

        A diagonal M = D takes ARPACK's standard mode (``bmat = 'I'``) on the equivalent
        symmetric operator D^1/2 (K - shift M)^-1 D^1/2, whose eigenvectors are y = D^1/2 phi
        (phi = D^-1/2 y): the same Krylov space in the M inner product, without the M
        products and M-norms of the generalized mode (benchmarks/bench_mdof_modal.py gives
        the figures). A unit M needs no scaling at all.
        The Lanczos basis is :func:`_lanczos_vectors` long. Called inside :meth:`_solve`'s
        thread limit (one BLAS thread below :data:`WIDE_LANCZOS` DOFs).
        """
        v0 = np.random.default_rng(0).standard_normal(self.n)
        ncv = _lanczos_vectors(count, self.n)
        d = self._mass_diagonal
        mass, root = (self.M, None) if d is None else (None, np.sqrt(d))
        if root is not None and not np.all(root == 1.0):
            inverse = _scaled_inverse(inverse, root)
        else:
            root = None
        for tol in (LANCZOS_TOLERANCE, RELAXED_TOLERANCE):
            try:
                values, vectors = shift_invert_lanczos(
                    inverse,
                    count,
                    shift,
                    mass=None if mass is None else mass.dot,
                    v0=v0 if root is None else v0 * root,
                    tol=tol,
                    maxiter=ARPACK_RESTARTS,
                    ncv=ncv,
                )
            except spla.ArpackNoConvergence:
                continue
            if root is not None:
                vectors /= root[:, None]
            return values, vectors
        raise AnalysisError(
            f"the shift-invert Lanczos iteration found no {count} lowest modes of {self.n:,} DOFs"
            f" within {ARPACK_RESTARTS:,} restarts, even to a relative tolerance of"
            f" {RELAXED_TOLERANCE:g}: the problem is too ill-conditioned for float64 (a"
            " fourth-order mesh much finer than its modes need?)"
        )

    @cached_property
    def _spring_network(self) -> tuple[sp.csr_matrix, np.ndarray, np.ndarray] | None:
        """K as a spring network, x^T K y = sum_i g_i x_i y_i + sum_e w_e (Gx)_e (Gy)_e.

        For any symmetric K: g_i its row sums, one edge e = (i, j) per off-diagonal entry
        i < j with w_e = -K_ij and (Gx)_e = x_i - x_j. None unless every w_e and g_i is
        >= 0 (springs between DOFs and to ground: chains, lumped models), the case where
        every term is nonnegative and x^T K x has no cancellation.
        """
        upper = sp.triu(self.K, k=1, format="coo")
        g = np.asarray(self.K.sum(axis=1)).ravel()
        w = -upper.data
        if np.any(w < 0) or np.any(g < -1e-12 * np.abs(self.K.diagonal())):
            return None
        e = np.arange(len(w))
        G = sp.csr_matrix(
            (np.r_[np.ones(len(w)), -np.ones(len(w))], (np.r_[e, e], np.r_[upper.row, upper.col])),
            shape=(len(w), self.n),
        )
        return G, w, np.maximum(g, 0.0)

    def _refine(self, values: np.ndarray, vectors: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Rayleigh-Ritz on the computed vectors with K's projection in spring-network form.

        phi^T K phi of a low mode of a long chain cancels in K phi (its entries are
        lambda phi, 1e-13 of phi's on a 1e6-DOF chain) but not in the sum of squared spring
        extensions, each term nonnegative. The Ritz values of that projection are the
        Rayleigh quotients of the (M-orthonormalized) vectors, whose error is quadratic in the
        vectors' error: the 1e6-DOF chain's eigenvalues go from 3e-7 (ARPACK's 1/mu) to 1e-13
        relative with SuperLU's factorization (the tridiagonal one of
        :func:`factorize` leaves 4e-14 already). A K that is no spring network keeps ARPACK's
        values.
        """
        network = self._spring_network
        if network is None:
            return values, vectors
        G, w, g = network
        # one n-by-k temporary (the springs' extensions, scaled by sqrt w): the projections
        # are memory-bound, and each temporary of a big model costs its page faults too
        D = G @ vectors
        if not np.all(w == 1.0):
            D *= np.sqrt(w)[:, None]
        ground = np.flatnonzero(g)  # the springs to ground, few on most models
        Vg = vectors[ground]
        Kp = Vg.T @ (g[ground, None] * Vg) + D.T @ D
        del D
        d = self._mass_diagonal
        if d is None:
            Mp = vectors.T @ (self.M @ vectors)
        elif np.all(d == 1.0):
            Mp = vectors.T @ vectors
        else:
            scaled = vectors * np.sqrt(d)[:, None]
            Mp = scaled.T @ scaled
        refined, Y = la.eigh((Kp + Kp.T) / 2, (Mp + Mp.T) / 2, check_finite=False)
        return refined, vectors @ Y

    @cached_property
    def _mass_diagonal(self) -> np.ndarray | None:
        """M's diagonal when M is diagonal (lumped masses), else None."""
        return np.asarray(self.M.diagonal()) if is_diagonal(self.M) else None


def _lanczos_vectors(count: int, n: int) -> int | None:
    """ARPACK's basis size ncv for ``count`` modes of ``n`` DOFs (None: scipy's default).

    scipy's default, max(2k + 1, 20), up to k = 10; above, k + 0.7 k. Each implicit restart
    costs O(n ncv^2): the shorter basis takes a few more restarts and less time in all
    (benchmarks/bench_continuous.py gives the figures).
    """
    if count <= 10:
        return None
    return min(n, count + max(11, round(0.7 * count)))


def _scaled_inverse(inverse: spla.LinearOperator, root: np.ndarray) -> spla.LinearOperator:
    """x -> D^1/2 inverse(D^1/2 x), ``root`` = D^1/2 (a symmetric operator if inverse is)."""

    def apply(x: np.ndarray) -> np.ndarray:
        r = root if x.ndim == 1 else root[:, None]
        return r * inverse.matmat(r * x) if x.ndim == 2 else r * inverse.matvec(r * x)

    return spla.LinearOperator(inverse.shape, matvec=apply, matmat=apply, dtype=float)


def _matrix_springs(K: Matrix) -> Springs | None:
    """The springs of a stiffness matrix that is a spring network, read from its entries.

    A symmetric K with K_ij <= 0 off the diagonal and row sums g_i >= 0 is the stiffness of
    springs -K_ij between DOFs i and j and g_i from DOF i to ground. Read from the entries
    (the row sums exactly, by ``math.fsum``), the springs keep what the matrix's Cholesky
    factor loses: with a coupling of 1e12 beside a spring of 1, the pivot K_22 - K_12^2 / K_11
    cancels to 1e-12 of its terms, while the spring of 1 is just g_1. A row sum at or below
    n eps times the row's largest entry is round-off in an assembled K (a floating part's
    row sums are 0) and counts as no ground spring. None for any other K, and for one with a
    floating part (the dense route's negative shift serves a singular K well): then K is used.
    """
    A = sp.coo_matrix(K)
    n = A.shape[0]
    off = A.row != A.col
    if n == 0 or np.any(A.data[off] > 0):
        return None
    rows = sp.csr_matrix(A)
    sums = np.array([math.fsum(rows.data[rows.indptr[i] : rows.indptr[i + 1]]) for i in range(n)])
    size = np.asarray(abs(rows).max(axis=1).todense()).ravel()
    noise = n * np.finfo(float).eps * size
    if np.any(sums < -noise):
        return None
    upper = off & (A.row < A.col)
    ground = np.flatnonzero(sums > noise)
    springs = Springs(
        first=np.r_[A.row[upper], ground].astype(int),
        second=np.r_[A.col[upper], np.full(ground.size, -1)].astype(int),
        stiffness=np.r_[-A.data[upper], sums[ground]],
    )
    return None if springs.floating_parts(n) else springs


def _subset(first: int, last: int, n: int) -> list[int] | None:
    """``subset_by_index`` for eigh: None for the whole spectrum (the faster driver)."""
    return None if first == 0 and last == n - 1 else [first, last]


_OUT_OF_RANGE = (
    "an elastic eigenvalue lies outside float64's range (below 1e-308 or above 1e308 "
    "rad^2/s^2): rescale the model's units"
)
_NOT_PSD = "must be positive semi-definite (K - sigma M has a negative pivot at a small shift)"


def eigensolve(
    stiffness: Matrix,
    mass: Matrix,
    count: int | None = None,
    sigma: float | None = None,
    *,
    backend: str = "auto",
    rigid_body_modes: int | None = None,
    rigid_motions: RigidMotions | None = None,
) -> Eigenpairs:
    """Solve K phi = lambda M phi: all modes, or the ``count`` lowest (or nearest ``sigma``).

    Parameters
    ----------
    stiffness : ndarray or scipy.sparse matrix, shape (n, n)
        K, symmetric positive semi-definite.
    mass : ndarray or scipy.sparse matrix, shape (n, n)
        M, symmetric positive definite.
    count : int, optional
        Number of modes; default all (a big sparse problem needs a count).
    sigma : float, optional
        Shift: the modes with lambda nearest it. Default: the lowest modes.
    backend : {"auto", "superlu", "cholmod"}
        Sparse factorization.
    rigid_body_modes : int, optional
        The dimension of K's null space when known (0: K is definite; see :class:`Pencil`).
    rigid_motions : RigidMotions, optional
        K's rigid-body modes and supports when known (see :class:`Pencil`).

    Returns
    -------
    Eigenpairs
        Eigenvalues ascending, M-orthonormal vectors, residuals (module docstring).

    Examples
    --------
    >>> import scipy.sparse as sp
    >>> n = 2000  # a fixed-free chain of unit masses and springs
    >>> K = sp.diags([-np.ones(n - 1), np.r_[np.full(n - 1, 2.0), 1.0], -np.ones(n - 1)],
    ...              [-1, 0, 1], format="csr")
    >>> pairs = eigensolve(K, sp.identity(n, format="csr"), count=3)
    >>> exact = 4 * np.sin((2 * np.arange(1, 4) - 1) * np.pi / (2 * (2 * n + 1))) ** 2
    >>> pairs.method, bool(np.allclose(pairs.eigenvalues, exact, rtol=1e-8))
    ('shift-invert', True)
    """
    pencil = Pencil(
        stiffness, mass, backend, rigid_body_modes=rigid_body_modes, rigid_motions=rigid_motions
    )
    return pencil.solve(count, sigma)
