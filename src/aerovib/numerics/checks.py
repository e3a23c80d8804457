"""Checks of computed eigenpairs of K phi = lambda M phi: M-normalization, residuals,
orthogonality (:mod:`aerovib.numerics.eigen` gives every mode through them)."""

from __future__ import annotations

import numpy as np
import scipy.linalg as la

from .factorization import Matrix

__all__ = ["orthogonality", "residuals", "stiffness_scale"]


def stiffness_scale(K: Matrix, M: Matrix) -> float:
    """s = max_i K_ii / M_ii, the size of the stiffness (1 when K = 0)."""
    ratio = np.asarray(K.diagonal()) / np.asarray(M.diagonal())
    top = float(np.max(ratio)) if ratio.size else 0.0
    return top if top > 0 else 1.0


def _m_normalize(
    vectors: np.ndarray, M: Matrix, kv: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Columns with phi^T M phi = 1, made M-orthonormal if round-off left them otherwise.

    The eigensolvers return M-orthogonal vectors; an M-Gram matrix further than 1e-12 from
    I (a cluster of close eigenvalues from two solves) is orthonormalized by its Cholesky
    factor, which keeps each vector in the span of those before it. Every step is a
    right-multiplication phi -> phi T, applied to K phi (``kv``) and M phi too, so that the
    residuals and the orthogonality check need no more products with the big matrices.
    ``vectors`` and ``kv`` are scaled in place (the caller's own arrays): on a big model
    each n-by-k temporary costs as much as the work on it.

    Returns
    -------
    vectors, K vectors, M vectors
    """
    mv = M @ vectors
    if vectors.shape[1] == 0:
        return vectors, kv, mv
    gram = vectors.T @ mv
    d = np.sqrt(np.abs(np.diagonal(gram)))
    gram = gram / np.outer(d, d)
    if np.max(np.abs(gram - np.eye(len(gram)))) > 1e-12:
        L = np.linalg.cholesky((gram + gram.T) / 2)
        T = np.diag(1.0 / d) @ la.solve_triangular(L, np.eye(len(L)), lower=True).T
        vectors, kv, mv = vectors @ T, kv @ T, mv @ T  # phi D^-1 L^-T
        scale = np.ones(len(d))
    else:  # already M-orthogonal (the usual case): a column scaling, no product
        scale = 1.0 / d
    # a sign convention: the largest component of each mode is positive (the first of equal
    # largest ones); max and min run along the rows, faster than argmax |phi| on a big model
    top, bottom = np.max(vectors, axis=0), np.min(vectors, axis=0)
    signs = np.where(top >= -bottom, 1.0, -1.0)
    tie = (top == -bottom) & (top != 0)
    if np.any(tie):
        first = np.argmax(np.abs(vectors[:, tie]), axis=0)
        signs[tie] = np.where(vectors[first, np.flatnonzero(tie)] < 0, -1.0, 1.0)
    scale = scale * signs
    for array in (vectors, kv, mv):
        array *= scale
    return vectors, kv, mv


def orthogonality(
    eigenvalues: np.ndarray, vectors: np.ndarray, kv: np.ndarray, mv: np.ndarray
) -> float:
    """max of |Phi^T M Phi - I| and |Phi^T K Phi - diag(lambda)| / max lambda."""
    k = len(eigenvalues)
    top = max(float(np.max(eigenvalues, initial=0.0)), 1e-300)
    return max(
        float(np.max(np.abs(vectors.T @ mv - np.eye(k)), initial=0.0)),
        float(np.max(np.abs(vectors.T @ kv - np.diag(eigenvalues)), initial=0.0)) / top,
    )


def residuals(
    K: Matrix,
    M: Matrix,
    eigenvalues: np.ndarray,
    vectors: np.ndarray,
    scale: float | None = None,
    products: tuple[np.ndarray, np.ndarray] | None = None,
) -> np.ndarray:
    """r_j = ||K phi_j - lambda_j M phi_j|| / ||K phi_j|| (2-norms), one per mode.

    A rigid-body mode (lambda = 0 after rounding, K phi ~ 0) is measured against the stiffness
    scale instead: r_j = ||K phi_j|| / (s ||M phi_j||), s = max K_ii / M_ii. ``products``:
    (K phi, M phi) when already computed.
    """
    if scale is None:
        scale = stiffness_scale(K, M)
    kv, mv = (K @ vectors, M @ vectors) if products is None else products
    rigid = eigenvalues == 0
    error, size, mass = _residual_norms(kv, mv, eigenvalues, bool(np.any(rigid)))
    size = np.where(rigid, scale * mass, size)
    return np.divide(error, size, out=np.zeros_like(error), where=size > 0)


ROWS = 4096
"""Rows per block of :func:`_residual_norms`: its two work arrays stay in cache (4,096 x 10
modes x 8 bytes = 320 kB each) instead of one n-by-k temporary, whose page faults alone
cost as much as the sums on a big model."""


def _residual_norms(
    kv: np.ndarray, mv: np.ndarray, eigenvalues: np.ndarray, masses: bool
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """||K phi_j - lambda_j M phi_j||, ||K phi_j|| and (``masses``) ||M phi_j||, summed by
    blocks of :data:`ROWS` rows (each block's sums of squares added to the totals: a shorter
    chain of additions than one running sum over all the rows)."""
    n, k = kv.shape
    sums = np.zeros((3, k))
    work = np.empty((min(ROWS, n), k))
    squares = np.empty_like(work)
    for start in range(0, n, ROWS):
        a, b = kv[start : start + ROWS], mv[start : start + ROWS]
        w, q = work[: len(a)], squares[: len(a)]
        np.multiply(b, eigenvalues, out=w)
        np.subtract(a, w, out=w)
        sums[0] += np.multiply(w, w, out=q).sum(axis=0)
        sums[1] += np.multiply(a, a, out=q).sum(axis=0)
        if masses:
            sums[2] += np.multiply(b, b, out=q).sum(axis=0)
    return tuple(np.sqrt(sums))
