"""Discrete springs kept as their strain factor B (K = B^T B), and the accuracy measures of
the strain-factor route: the scaled condition number and the componentwise backward error."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.linalg as la
import scipy.sparse as sp

__all__ = ["Springs", "backward_errors"]


@dataclass(frozen=True)
class Springs:
    """Discrete springs, K = sum_e k_e b_e b_e^T = B^T B with the strain factor B.

    Row e of B is sqrt(k_e) (e_i - e_j) for a spring between DOFs i and j, sqrt(k_e) e_i for
    one from DOF i to ground: B x is sqrt(k_e) times each spring's extension, and
    x^T K x = |B x|^2 its strain energy (times two). Kept apart from K, the springs keep what
    assembling K loses: 1 + 1e16 is 1e16 in float64, but sqrt(1) and sqrt(1e16) are both
    rows of B.

    Attributes
    ----------
    first, second : ndarray of int, shape (e,)
        The DOFs each spring joins; ``second`` is -1 for ground.
    stiffness : ndarray, shape (e,)
        k_e [N/m or N m/rad], >= 0.
    """

    first: np.ndarray
    second: np.ndarray
    stiffness: np.ndarray

    def factor(self, n: int) -> np.ndarray:
        """B, shape (e, n): K = B^T B."""
        rows = np.arange(len(self.stiffness))
        root = np.sqrt(self.stiffness)
        B = np.zeros((len(rows), n))
        B[rows, self.first] = root
        tied = self.second >= 0
        B[rows[tied], self.second[tied]] = -root[tied]
        return B

    def floating_parts(self, n: int) -> int:
        """Connected parts of the spring graph with no spring to ground: the rigid-body modes.

        A DOF without springs is a part of its own. This is the dimension of the null space of
        B (each floating part translates freely), exactly, from the graph alone.
        """
        from scipy.sparse.csgraph import connected_components

        live = self.stiffness > 0
        a, b = self.first[live], self.second[live]
        ground = b < 0
        b = np.where(ground, n, b)  # ground is node n
        graph = sp.coo_matrix((np.ones(len(a)), (a, b)), shape=(n + 1, n + 1))
        parts = connected_components(graph, directed=False, return_labels=False)
        return parts - 1  # every part but the one holding ground


def _scaled_condition(A: np.ndarray, rank: int) -> float:
    """kappa of A once its rows and then its columns are equilibrated (LAPACK geequ's scaling).

    D1 A D2 with each row's, then each column's, largest entry 1; kappa = s_1 / s_rank of
    its singular values (rank: the number of elastic modes; the rigid-body null space is
    exact and left out). The SVD of A = D1^-1 C D2^-1 is accurate to about eps cond(C)
    relative (Demmel et al., Linear Algebra Appl. 299 (1999) 21, section 5), and
    equilibration brings cond(C) within a factor sqrt(n) of its best scaling (van der Sluis,
    Numer. Math. 14 (1969) 14).
    """
    if rank == 0:
        return 1.0
    size = np.max(np.abs(A), axis=1)
    A = A / np.where(size > 0, size, 1.0)[:, None]
    size = np.max(np.abs(A), axis=0)
    A = A / np.where(size > 0, size, 1.0)
    s = la.svdvals(A, check_finite=False)
    return float(s[0] / s[rank - 1]) if s[rank - 1] > 0 else math.inf


def backward_errors(
    B: np.ndarray, M: np.ndarray, eigenvalues: np.ndarray, vectors: np.ndarray
) -> np.ndarray:
    """omega_j = max_i |r_i| / (|B|^T |B| |phi_j| + |lambda_j| |M| |phi_j|)_i, one per mode.

    The componentwise backward error of the residual r = B^T (B phi) - lambda M phi (Oettli &
    Prager, Numer. Math. 6 (1964) 405; Higham, *Accuracy and Stability of Numerical
    Algorithms*, 2nd ed., theorem 7.3): about eps for an exact pair, however the entries are
    graded. The normwise ||K phi - lambda M phi|| / ||K phi|| of a graded pencil measures the
    round-off in K phi instead (a coupling of 1e16 beside a spring of 1: about 1).
    """
    absB = np.abs(B)
    r = B.T @ (B @ vectors) - (M @ vectors) * eigenvalues
    size = absB.T @ (absB @ np.abs(vectors)) + (np.abs(M) @ np.abs(vectors)) * np.abs(eigenvalues)
    ratio = np.divide(np.abs(r), size, out=np.zeros_like(r), where=size > 0)
    return np.max(ratio, axis=0, initial=0.0)
