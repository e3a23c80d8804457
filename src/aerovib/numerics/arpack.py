r"""ARPACK's shift-invert Lanczos with its Ritz vectors formed by one matrix product.

:func:`scipy.sparse.linalg.eigsh` ends its Lanczos iteration with ARPACK's ``dseupd``, which
forms the Ritz vectors x_j = V s_j by applying ncv Householder reflectors to the n-by-ncv
basis V: about 2 n ncv^2 flops in level-2 BLAS, then a zeroed n-by-ncv array and a C-order
copy of the result. :func:`shift_invert_lanczos` runs the same ARPACK iteration
(``dsaupd``, through scipy's own driver) and forms the vectors from the converged Lanczos
factorization itself (the ARPACK users' guide, Lehoucq, Sorensen & Yang, SIAM, 1998, sections
4.2 and 4.5):

    OP V = V T + f e_m^T,   T s_j = theta_j s_j,   x_j = V s_j + f (e_m^T s_j) / theta_j,

with OP = (K - sigma M)^-1 M, T the m-by-m tridiagonal matrix (m = ncv) that ARPACK leaves
in its work array, f its residual vector and lambda_j = sigma + 1 / theta_j. The last term is
``dseupd``'s own purification for the shift-invert mode (its rank-one update with the
residual), so the vectors are the ones ``dseupd`` returns: V S is one BLAS-3 call of
2 n m k flops and the purification one rank-one update in place. On the 1e6-DOF chain
(10 modes, ncv 21) the vectors took 0.03-0.19 s against the 0.5 s that ``dseupd`` and its
copies added to ``eigsh``, and agreed with ``eigsh``'s to 4e-16 (8e-17 on the 2,000-DOF
chains of tests/test_arpack.py).

scipy's driver (``_SymmetricArpackParams``, the C translation of ARPACK in scipy 1.16 and
later) is private. It is used only where it has the interface this module reads, and every
result is checked against what ``dsaupd`` itself left: the eigenvalues of T must be the
converged Ritz values it stores (the first ``nconv`` entries of its ``ritz`` array, found by
its own LAPACK call on the same T), and V must be orthonormal in M's inner product on its
first two columns. Any other scipy, or a failed check, takes ``dseupd``'s vectors as
``eigsh`` does (the checks only read ARPACK's state, so ``dseupd`` still finds it intact).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import scipy.linalg as la
import scipy.linalg.blas as blas
import scipy.sparse.linalg as spla

try:  # scipy's own ARPACK driver, private; the C translation (scipy 1.16 and later)
    from scipy.sparse.linalg._eigen.arpack.arpack import _SymmetricArpackParams
except ImportError:  # pragma: no cover - a scipy that moved it: eigsh's vectors
    _SymmetricArpackParams = None

__all__ = ["shift_invert_lanczos"]

AGREEMENT = 1e-10
"""The eigenvalues of T and ``dsaupd``'s Ritz values may differ by at most this, relative to the
largest |theta| (both come from the same T, by different LAPACK routines: about 1e-15 seen)."""


def shift_invert_lanczos(
    inverse: spla.LinearOperator,
    count: int,
    shift: float,
    *,
    mass: Callable[[np.ndarray], np.ndarray] | None = None,
    v0: np.ndarray,
    tol: float,
    maxiter: int,
    ncv: int | None,
) -> tuple[np.ndarray, np.ndarray]:
    """The ``count`` eigenpairs of K x = lambda M x nearest ``shift``, as ``eigsh`` finds them.

    The same iteration as ``eigsh(K, count, M, sigma=shift, which="LM", OPinv=inverse,
    v0=v0, tol=tol, maxiter=maxiter, ncv=ncv)``; the Ritz vectors from the Lanczos
    factorization by one matrix product (module docstring).

    Parameters
    ----------
    inverse : LinearOperator
        (K - shift M)^-1.
    count : int
        How many eigenpairs (fewer than n).
    shift : float
        sigma.
    mass : callable, optional
        x -> M x; None for M = I (ARPACK's standard inner product).
    v0, tol, maxiter, ncv
        ARPACK's start vector, relative tolerance, restart limit and basis size (None:
        scipy's default).

    Returns
    -------
    values : ndarray, shape (count,)
        lambda_j = shift + 1 / theta_j, in ARPACK's order (largest |theta| first).
    vectors : ndarray, shape (n, count), C order
        The Ritz vectors, one per column, M-orthonormal to ARPACK's tolerance (as
        ``eigsh``'s: its purification does not normalize them again).

    Raises
    ------
    scipy.sparse.linalg.ArpackNoConvergence
        Not converged within ``maxiter`` restarts (as ``eigsh`` raises it).
    """
    n = inverse.shape[0]
    if _SymmetricArpackParams is None:  # pragma: no cover - see the import
        return _eigsh(inverse, count, shift, mass, v0, tol, maxiter, ncv)
    arpack = _SymmetricArpackParams(
        n, count, "d", None, mode=3, M_matvec=mass, Minv_matvec=inverse.matvec,
        sigma=shift, ncv=ncv, v0=v0, maxiter=maxiter, which="LM", tol=tol,
    )  # fmt: skip
    if not _readable(arpack):  # pragma: no cover - a driver of another shape: eigsh's way
        return _eigsh(inverse, count, shift, mass, v0, tol, maxiter, ncv)
    while not arpack.converged:
        arpack.iterate()
    theta, vectors = _ritz_pairs(arpack, count, mass)
    if vectors is None or not _agree(theta, _converged_ritz_values(arpack)):
        return arpack.extract(True)
    return shift + 1.0 / theta, vectors


def _eigsh(inverse, count, shift, mass, v0, tol, maxiter, ncv):  # pragma: no cover
    M = None if mass is None else spla.LinearOperator(inverse.shape, matvec=mass, dtype=float)
    return spla.eigsh(
        inverse, k=count, M=M, sigma=shift, which="LM", OPinv=inverse, v0=v0, tol=tol,
        maxiter=maxiter, ncv=ncv,
    )  # fmt: skip


def _readable(arpack) -> bool:
    """Whether the driver keeps what :func:`_ritz_pairs` reads: the C translation's state."""
    names = ("arpack_dict", "v", "resid", "workl", "ipntr", "ncv", "iterate", "extract")
    return all(hasattr(arpack, name) for name in names) and arpack.v.size == arpack.n * arpack.ncv


def _ritz_pairs(
    arpack, count: int, mass: Callable[[np.ndarray], np.ndarray] | None
) -> tuple[np.ndarray, np.ndarray | None]:
    """theta_j and x_j from the converged factorization (module docstring), largest |theta|
    first; None for the vectors when V is not where it should be."""
    n, m = arpack.n, arpack.ncv
    h = int(arpack.ipntr[4])  # T in workl, ncv by 2: the subdiagonal (from row 2), the diagonal
    theta, S = la.eigh_tridiagonal(arpack.workl[h + m : h + 2 * m], arpack.workl[h + 1 : h + m])
    wanted = np.argsort(-np.abs(theta), kind="stable")[:count]
    theta, S = theta[wanted], S[:, wanted]
    basis = arpack.v.reshape(m, n)  # V^T: ARPACK writes V column-major, n by ncv
    if not _orthonormal(basis[:2].T, mass):
        return theta, None
    # V S in C order (the sparse products downstream would copy any other), then dseupd's
    # purification as a rank-one update in place (BLAS dger on the transpose): no n-by-count
    # temporary, whose page faults cost 0.15-0.25 s on the 1e6-DOF chain where the update
    # itself takes 3-7 ms.
    vectors = basis.T @ S
    blas.dger(1.0, S[-1] / theta, arpack.resid, a=vectors.T, overwrite_a=True)
    return theta, vectors


def _converged_ritz_values(arpack) -> np.ndarray:
    """dsaupd's converged Ritz values of OP: the first ``nconv`` entries of workl's ``ritz``."""
    start = int(arpack.ipntr[5])
    return arpack.workl[start : start + int(arpack.arpack_dict["nconv"])]


def _orthonormal(columns: np.ndarray, mass: Callable[[np.ndarray], np.ndarray] | None) -> bool:
    """Whether ``columns`` are M-orthonormal to 1e-8: ARPACK's basis is to round-off (it
    reorthogonalizes), and any other buffer read as V would be far off."""
    weighted = columns if mass is None else np.column_stack([mass(c) for c in columns.T])
    gram = columns.T @ weighted
    return bool(np.all(np.abs(gram - np.eye(columns.shape[1])) <= 1e-8))


def _agree(theta: np.ndarray, expected: np.ndarray) -> bool:
    """The same Ritz values, within AGREEMENT of the largest |theta|, in any order."""
    if theta.shape != expected.shape:
        return False
    scale = np.max(np.abs(expected), initial=0.0)
    return bool(np.all(np.abs(np.sort(theta) - np.sort(expected)) <= AGREEMENT * scale))
