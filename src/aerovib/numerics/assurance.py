"""The modal assurance criterion: how alike two sets of mode shapes are."""

from __future__ import annotations

import numpy as np

from .threads import one_blas_thread

__all__ = ["mac"]


def mac(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Modal assurance criterion MAC_ij = |a_i^H b_j|^2 / ((a_i^H a_i)(b_j^H b_j)).

    Allemang & Brown, *Proc. 1st IMAC* (1982) 110. ``a`` and ``b`` hold one mode per column
    (``shapes[:, j]``, as every ``mode_shapes`` in Python; a 1-D array is one mode), real or
    complex; MAC is 1 for parallel shapes and 0 for orthogonal ones.

    Examples
    --------
    >>> mac(np.array([[1.0, 1.0], [1.0, -1.0]]), np.array([2.0, 2.0]))
    array([[1.],
           [0.]])
    """
    a, b = np.asarray(a), np.asarray(b)
    a = (a[:, None] if a.ndim == 1 else a).T  # one mode per row from here on
    b = (b[:, None] if b.ndim == 1 else b).T
    if np.iscomplexobj(a) or np.iscomplexobj(b):
        cross = np.abs(np.conj(a) @ b.T) ** 2
        na = np.real(np.sum(np.conj(a) * a, axis=1))
        nb = np.real(np.sum(np.conj(b) * b, axis=1))
        return cross / np.outer(na, nb)
    # real shapes: no conjugate copies; a few long rows are memory-bound (one BLAS thread)
    with one_blas_thread():
        cross = (a @ b.T) ** 2
        na, nb = np.einsum("ij,ij->i", a, a), np.einsum("ij,ij->i", b, b)
    return cross / np.outer(na, nb)
