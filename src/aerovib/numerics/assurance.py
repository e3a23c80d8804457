"""The modal assurance criterion: how alike two sets of mode shapes are."""

from __future__ import annotations

from typing import Any

import numpy as np

from ..results import new_axes
from .threads import one_blas_thread

__all__ = ["mac", "plot_mac"]

LABELLED_CELLS = 144
"""A MAC matrix of at most this many cells (12 modes by 12) has its values printed."""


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


def plot_mac(
    matrix: np.ndarray,
    ax: Any = None,
    *,
    rows: str = "mode (this set)",
    columns: str = "mode (other set)",
    title: str | None = "Modal assurance criterion",
) -> Any:
    """Draw a MAC matrix (:func:`mac`): a cell per pair of modes, numbered from 1.

    A matrix of at most :data:`LABELLED_CELLS` cells has each value printed in its cell to two
    decimals, except those that round to 0.00: the cell's colour, against the colour bar,
    says that (a set against itself is mostly such cells, and each printed value costs the
    figure as much as the rest of it).

    Examples
    --------
    >>> ax = plot_mac(np.array([[1.0, 0.001], [0.2, 0.9]]))
    >>> [t.get_text() for t in ax.texts]
    ['1.00', '0.20', '0.90']
    """
    m = np.asarray(matrix, dtype=float)
    ax = new_axes(ax)
    image = ax.imshow(m, vmin=0, vmax=1, cmap="Blues", origin="lower")
    ax.figure.colorbar(image, ax=ax, label="MAC")
    if m.size <= LABELLED_CELLS:
        for (i, j), v in np.ndenumerate(m):
            if round(v, 2) != 0:
                color = "white" if v > 0.6 else "black"
                ax.text(j, i, f"{v:.2f}", ha="center", va="center", fontsize=7, color=color)
    ticks_a, ticks_b = np.arange(m.shape[0]), np.arange(m.shape[1])
    ax.set_yticks(ticks_a, [str(i + 1) for i in ticks_a])
    ax.set_xticks(ticks_b, [str(j + 1) for j in ticks_b])
    ax.set_ylabel(rows)
    ax.set_xlabel(columns)
    if title:
        ax.set_title(title)
    return ax
