"""Sparse symmetric factorizations behind one interface: SuperLU in symmetric mode, or CHOLMOD.

The pivots of the symmetric-mode factorization are those of an L D L^T factorization under a
symmetric permutation, so their signs count the eigenvalues below a shift (Sylvester's law of
inertia); :class:`aerovib.numerics.eigen.Pencil` reads them.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

__all__ = ["Factorization", "Matrix", "factorize"]

Matrix = np.ndarray | sp.sparray | sp.spmatrix


@dataclass(frozen=True)
class Factorization:
    """A factorization of a sparse symmetric matrix A, behind one interface.

    Attributes
    ----------
    solve : callable
        ``solve(b)`` returns A^{-1} b for a vector or a (n, k) block.
    backend : str
        ``"superlu"`` or ``"cholmod"``.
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
    backend : {"auto", "superlu", "cholmod"}
        ``auto``: CHOLMOD when scikit-sparse is importable, else SuperLU in symmetric mode
        (``permc_spec="MMD_AT_PLUS_A"``, ``diag_pivot_thresh=0``, so that the pivots are those
        of A = L D L^T under a symmetric permutation and their signs give the inertia).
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
    A = sp.csc_matrix(matrix, dtype=float)
    n = A.shape[0]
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


def _failed(n: int, backend: str) -> Factorization:
    def solve(b: np.ndarray) -> np.ndarray:
        raise np.linalg.LinAlgError("the matrix is singular or not positive definite")

    return Factorization(solve, backend, (n, n), False, 0.0)
