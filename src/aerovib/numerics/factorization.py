"""Sparse symmetric factorizations behind one interface: LAPACK's banded ones, SuperLU in
symmetric mode, or CHOLMOD.

The pivots of each are those of an L D L^T factorization under a symmetric permutation (the
identity for the banded ones), so their signs count the eigenvalues below a shift (Sylvester's
law of inertia); :class:`aerovib.numerics.eigen.Pencil` reads them.

A tridiagonal matrix (chains, rods, strings, shafts: a one-dimensional mesh of one DOF per
node, numbered along its length) takes LAPACK's tridiagonal L D L^T (``pttrf``, ``pttrs``;
Anderson et al., *LAPACK Users' Guide*, 3rd ed., 1999, section 2.4.3): no ordering and no
fill, where SuperLU's ordering alone costs more than the whole factorization, and each solve
takes half SuperLU's time (benchmarks/bench_mdof_modal.py). Wider bands stay with SuperLU:
the banded Cholesky of a Hermite beam mesh in its natural order (``pbtrf``) left its lowest
eigenvalue 1e-5 off, against round-off (1e-7 to 7e-7) for SuperLU's ordering.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.linalg as la
import scipy.sparse as sp
import scipy.sparse.linalg as spla

__all__ = ["Factorization", "Matrix", "factorize", "is_diagonal"]

Matrix = np.ndarray | sp.sparray | sp.spmatrix


@dataclass(frozen=True)
class Factorization:
    """A factorization of a sparse symmetric matrix A, behind one interface.

    Attributes
    ----------
    solve : callable
        ``solve(b)`` returns A^{-1} b for a vector or a (n, k) block.
    backend : str
        ``"banded"``, ``"superlu"`` or ``"cholmod"``.
    positive_definite : bool or None
        Whether every pivot is positive (None when the pivoting left that unknown).
    pivot_ratio : float
        The smallest pivot over its diagonal entry (NaN when not known): near round-off for
        a singular matrix.
    """

    solve: Callable[[np.ndarray], np.ndarray]
    backend: str
    shape: tuple[int, int]
    positive_definite: bool | None
    pivot_ratio: float

    def operator(self) -> spla.LinearOperator:
        """A^{-1} as a :class:`scipy.sparse.linalg.LinearOperator` (for ``OPinv``)."""
        return spla.LinearOperator(self.shape, matvec=self.solve, matmat=self.solve, dtype=float)


def _cholmod() -> Any:
    try:
        from sksparse import cholmod
    except ImportError:
        return None
    return cholmod


def factorize(matrix: Matrix, backend: str = "auto", *, pivoting: bool = False) -> Factorization:
    """Factor a sparse symmetric matrix for repeated solves.

    Parameters
    ----------
    matrix : scipy.sparse matrix, shape (n, n)
        Symmetric.
    backend : {"auto", "banded", "superlu", "cholmod"}
        ``auto``: LAPACK's tridiagonal L D L^T for a tridiagonal matrix (module docstring),
        else CHOLMOD when scikit-sparse is importable, else SuperLU in symmetric mode
        (``permc_spec="MMD_AT_PLUS_A"``, ``diag_pivot_thresh=0``, so that the pivots are
        those of A = L D L^T under a symmetric permutation and their signs give the
        inertia). ``banded``: the tridiagonal route, for a tridiagonal matrix only.
    pivoting : bool
        For an indefinite A (an interior shift): SuperLU with threshold pivoting
        (``diag_pivot_thresh=0.1``), stable, whatever ``backend`` says; the inertia is then
        not read (``positive_definite`` None unless no row was exchanged).

    Returns
    -------
    Factorization
        A failed factorization (an exactly zero pivot; for CHOLMOD, any non-positive pivot)
        is returned with ``positive_definite=False`` and a ``solve`` that raises.

    Examples
    --------
    >>> import scipy.sparse as sp
    >>> f = factorize(sp.diags([[-1.0], [2.0, 2.0], [-1.0]], [-1, 0, 1]), "superlu")
    >>> f.solve(np.array([1.0, 1.0])), f.positive_definite
    (array([1., 1.]), True)
    """
    n = matrix.shape[0]
    if not pivoting and backend in ("auto", "banded") and n:
        if _is_tridiagonal(matrix):
            A = sp.csr_matrix(matrix, dtype=float)
            return _tridiagonal(A.diagonal(1), A.diagonal())
        if backend == "banded":
            raise ValueError("backend='banded' needs a tridiagonal matrix")
    A = sp.csc_matrix(matrix, dtype=float)
    diagonal = A.diagonal()
    cholmod = _cholmod() if backend in ("auto", "cholmod") and not pivoting else None
    if backend == "cholmod" and cholmod is None:
        raise ImportError("backend='cholmod' needs scikit-sparse (pip install scikit-sparse)")
    if cholmod is not None:
        try:
            factor = cholmod.cholesky(A, mode="supernodal")
        except cholmod.CholmodNotPositiveDefiniteError:
            return _failed(n, "cholmod")
        pivots = factor.D()  # LDL^T pivots, in the permuted order
        ratio = float(np.min(pivots / diagonal[factor.P()])) if n else math.nan
        return Factorization(factor, "cholmod", (n, n), True, ratio)
    try:
        lu = spla.splu(
            A,
            permc_spec="MMD_AT_PLUS_A",
            diag_pivot_thresh=0.1 if pivoting else 0.0,
            options={"SymmetricMode": True},
        )
    except RuntimeError:  # "Factor is exactly singular"
        return _failed(n, "superlu")
    pivots = lu.U.diagonal()
    if np.array_equal(lu.perm_r, lu.perm_c):
        # row k of the factor is column perm_c^{-1}(k): pivots[k] belongs to that DOF
        order = np.argsort(lu.perm_c)
        ratio = float(np.min(pivots / diagonal[order])) if n else math.nan
        definite: bool | None = bool(np.all(pivots > 0))
    else:  # off-diagonal pivoting happened: the inertia is not read from these pivots
        ratio, definite = math.nan, None
    return Factorization(lu.solve, "superlu", (n, n), definite, ratio)


def is_diagonal(matrix: Matrix) -> bool:
    """Whether ``matrix`` (dense or sparse) has no nonzero entry off its diagonal (a stored
    zero is a zero).

    >>> is_diagonal(sp.diags([[1.0, 2.0]], [0])), is_diagonal(np.array([[1.0, 0.5], [0.5, 1.0]]))
    (True, False)
    """
    nonzero = matrix.count_nonzero() if sp.issparse(matrix) else np.count_nonzero(matrix)
    return bool(nonzero == np.count_nonzero(matrix.diagonal()))


def _is_tridiagonal(matrix: Matrix) -> bool:
    """Whether every stored entry of ``matrix`` lies within one place of the diagonal.

    A CSR or CSC matrix is read as it is (the test is the same on rows and on columns, and a
    symmetric matrix has one pattern either way); any other storage is converted first."""
    A = matrix if sp.issparse(matrix) and matrix.format in ("csr", "csc") else sp.csr_matrix(matrix)
    counts = np.diff(A.indptr)
    if counts.max(initial=0) > 3:
        return False
    offsets = A.indices - np.repeat(np.arange(A.shape[0], dtype=A.indices.dtype), counts)
    return bool(offsets.min(initial=0) >= -1 and offsets.max(initial=0) <= 1)


def _tridiagonal(e: np.ndarray, diagonal: np.ndarray) -> Factorization:
    """LAPACK's L D L^T of a tridiagonal A (``pttrf``; ``e`` its off-diagonal), eliminated from
    the better end.

    Elimination from one end of a chain fixed at the other cancels in every pivot (the
    unit chain's pivots run 2, 3/2, ..., 1/(n+1) from the fixed end) and from the other end
    in none (all 1). Both orders are factored and the one whose smallest pivot ratio
    D_i / A_ii is larger is kept: it has lost the fewer digits. ``pttrf`` stops at the first
    pivot that is not positive: A is then not positive definite, and the factorization is
    returned failed.
    """
    n = len(diagonal)
    best = None
    for reverse in (False, True):
        d_in, e_in = (diagonal[::-1], e[::-1]) if reverse else (diagonal, e)
        d, e_out, info = la.lapack.dpttrf(d_in, e_in)
        if info != 0:
            return _failed(n, "banded")
        ratio = float(np.min(d / d_in))
        if best is None or ratio > best[0]:
            best = ratio, reverse, d, e_out
    ratio, reverse, d, e_out = best

    def solve(b: np.ndarray) -> np.ndarray:
        if reverse:  # a reversed copy (always a copy), which dpttrs overwrites
            x, _ = la.lapack.dpttrs(d, e_out, np.array(b[::-1], order="F"), overwrite_b=True)
            return x[::-1]
        x, _ = la.lapack.dpttrs(d, e_out, b if b.ndim == 1 else np.asfortranarray(b))
        return x

    return Factorization(solve, "banded", (n, n), True, ratio)


def _failed(n: int, backend: str) -> Factorization:
    def solve(b: np.ndarray) -> np.ndarray:
        raise np.linalg.LinAlgError("the matrix is singular or not positive definite")

    return Factorization(solve, backend, (n, n), False, 0.0)
