"""The modal basis of the mdof response analyses: the undamped modes kept (all for a dense
system, the lowest for a big sparse one, enough to cover a band), their damping, and the static
correction of the modes left out (residual flexibility; Craig & Kurdila, *Fundamentals of
Structural Dynamics*, 2nd ed., section 14.3)."""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.linalg
import scipy.sparse
import scipy.sparse.linalg

from ..errors import ModelError
from ..numerics.eigen import DENSE_SIZE, factorize
from .system import MDOF

__all__ = ["ModalBasis", "modal_basis", "residual_flexibility"]


DENSE_MODES = 2000
"""A dense system of at most this many DOFs keeps all its modes (no truncation)."""


MODAL_START, MODAL_MAX = 20, 1024
"""Automatic truncation: start with this many modes, double until the band is covered."""


COVER = 2.0
"""Automatic truncation keeps modes up to COVER times the highest frequency asked for."""


def _dense(matrix: Any) -> np.ndarray:
    return matrix.toarray() if scipy.sparse.issparse(matrix) else np.asarray(matrix, dtype=float)


def _factorize(matrix: Any) -> Any:
    """A solver ``f(b)`` for a sparse or dense square matrix (real or complex)."""
    if scipy.sparse.issparse(matrix):
        lu = scipy.sparse.linalg.splu(scipy.sparse.csc_matrix(matrix), permc_spec="MMD_AT_PLUS_A")
        return lu.solve
    with warnings.catch_warnings():
        warnings.simplefilter("error", scipy.linalg.LinAlgWarning)
        try:
            lu = scipy.linalg.lu_factor(np.asarray(matrix))
        except scipy.linalg.LinAlgWarning as warning:
            raise np.linalg.LinAlgError(str(warning)) from None
    return lambda b: scipy.linalg.lu_solve(lu, b)


def _spd_solver(matrix: Any) -> Any:
    """b -> A^{-1} b for a symmetric positive definite A: sparse LDL^T (or CHOLMOD), or dense
    Cholesky."""
    if scipy.sparse.issparse(matrix):
        return factorize(matrix).solve
    factor = scipy.linalg.cho_factor(matrix)
    return lambda b: scipy.linalg.cho_solve(factor, b)


def _operator(matrix: Any) -> bool:
    return isinstance(matrix, scipy.sparse.linalg.LinearOperator)


def _dynamic_stiffness(mass: Any, damping: Any, stiffness: Any, w: float) -> Any:
    z = stiffness - (w * w) * mass
    if damping is not None:
        z = z + (1j * w) * damping
    return z


def residual_flexibility(
    mass: Any,
    stiffness: Any,
    shapes: np.ndarray,
    inputs: np.ndarray,
    outputs: np.ndarray,
    shift: float = 0.0,
    solve: Any = None,
) -> tuple[np.ndarray, np.ndarray]:
    r"""(R_0, R_2)[o, i]: the residual of the modes not in ``shapes`` (module docstring).

    R_0 = sum_{r>m} phi_r phi_r^T / w_r^2 is the static correction (residual flexibility),
    R_2 = sum_{r>m} phi_r phi_r^T / w_r^4 its first inertia term, both to O(s^2) at the
    shift s. One sparse (or dense Cholesky) factorization of K - sM (or the given
    ``solve(b) = (K - sM)^{-1} b``) and two solves per input DOF; s must make K - sM positive
    definite (s = 0 needs K positive definite, s < 0 always works).

    The solves are of loads orthogonal to the kept modes, and each solution is M-orthogonalized
    against them again (Craig & Kurdila, section 14.3): the round-off of the solve in the kept
    modes' directions, which would swamp a small R_2 once many modes are kept, is removed.
    """
    x = _projected_solutions(mass, shapes, inputs, shift, stiffness, solve)
    n = mass.shape[0]
    solve = solve or _spd_solver(stiffness - shift * mass if shift else stiffness)
    y = _m_orthogonal(mass, shapes, np.asarray(solve(mass @ x)).reshape(n, -1))
    first, second = x[outputs], y[outputs]
    return first - shift * second, second


def _m_orthogonal(mass: Any, shapes: np.ndarray, x: np.ndarray) -> np.ndarray:
    """x - Phi Phi^T M x: the part of x in the modes left out (Phi mass-normalized)."""
    return x - shapes @ (shapes.T @ np.asarray(mass @ x))


def _projected_solutions(
    mass: Any, shapes: np.ndarray, dofs: np.ndarray, shift: float, stiffness: Any, solve: Any
) -> np.ndarray:
    """Columns (K - sM)^{-1} P e_j of the modes left out, P = I - M Phi Phi^T, M-orthogonal to
    the kept modes: sum_{r>m} phi_r phi_r[j] / (w_r^2 - s)."""
    n = mass.shape[0]
    if solve is None:
        solve = _spd_solver(stiffness - shift * mass if shift else stiffness)
    rhs = np.zeros((n, len(dofs)))
    rhs[dofs, np.arange(len(dofs))] = 1.0
    rhs = rhs - np.asarray(mass @ shapes) @ shapes[dofs].T
    return _m_orthogonal(mass, shapes, np.asarray(solve(rhs)).reshape(n, -1))


def _solver(system: MDOF, shift: float) -> Any:
    """The system's cached sparse factorization of K - sM (shared with the eigen-solver)."""
    return system.pencil.factor(shift).solve if system.is_sparse else None


@dataclass(frozen=True)
class ModalBasis:
    """The modes an analysis superposes, with their modal damping c_r = 2 zeta_r w_r [1/s]."""

    frequencies: np.ndarray
    shapes: np.ndarray
    damping: np.ndarray
    complete: bool
    shift: float


def modal_basis(system: MDOF, modes: int | None = None, frequency: float = 0.0) -> ModalBasis:
    """The undamped modes of ``system`` and their modal damping, for superposition.

    ``modes`` modes when given; else all of them for a dense system of at most
    :data:`DENSE_MODES` DOFs (or a sparse one the eigen-solver treats as dense), else the
    lowest ones up to COVER x ``frequency`` (at least :data:`MODAL_START`, doubling, at most
    :data:`MODAL_MAX`).
    """
    wr, shapes, complete, shift = _undamped_basis(system, modes, frequency)
    return ModalBasis(wr, shapes, _modal_damping(system, wr, shapes), complete, shift)


def _undamped_basis(
    system: MDOF, modes: int | None = None, frequency: float = 0.0
) -> tuple[np.ndarray, np.ndarray, bool, float]:
    """The frequencies, shapes, completeness and shift of :func:`modal_basis`, any damping."""
    from .modal import undamped_modes

    n = system.dof
    if modes is not None:
        found = undamped_modes(system, count=min(modes, n))
    elif n <= DENSE_MODES and (not system.is_sparse or n <= DENSE_SIZE):
        found = undamped_modes(system, count=n)
    else:
        count = min(n, MODAL_START)
        while True:
            found = undamped_modes(system, count=count)
            top = float(np.max(found.frequencies_rad_s)) if count else 0.0
            if count >= n or count >= MODAL_MAX or top >= COVER * frequency:
                break
            count = min(n, 2 * count, MODAL_MAX)
    wr = np.asarray(found.frequencies_rad_s, dtype=float)
    shapes = np.asarray(found.shapes, dtype=float)
    rigid = _rigid(wr)
    shift = 0.0
    if rigid.any():
        elastic = wr[~rigid]
        shift = -(float(elastic.min()) ** 2) if elastic.size else -1.0
    return wr, shapes, wr.size == n, shift


def _rigid(wr: np.ndarray) -> np.ndarray:
    """Rigid-body modes: the eigen-solver front sets their frequency to exactly 0."""
    return wr == 0


def _modal_damping(system: MDOF, wr: np.ndarray, shapes: np.ndarray) -> np.ndarray:
    """c_r = phi_r^T C phi_r = 2 zeta_r w_r (0 undamped); C is diagonal in the modes."""
    if system.C is None:
        return np.zeros(wr.size)
    if system.damping_kind == "general":
        raise ModelError(
            "modal superposition needs proportional damping; this system's damping is "
            "general (non-proportional)"
        )
    return np.einsum("ir,ir->r", shapes, np.asarray(system.C @ shapes))


def _default_duration(system: MDOF, periods: float = 10.0) -> float:
    wr, _, _, _ = _undamped_basis(system, min(system.dof, 6) if system.is_sparse else None)
    elastic = wr[~_rigid(wr)]
    return periods * 2 * math.pi / float(elastic.min()) if elastic.size else periods


def _time_scale(system: MDOF) -> float:
    """A fiftieth of the period of the tenth mode (the highest, for fewer): the default step."""
    wr, _, _, _ = _undamped_basis(system, min(system.dof, 10))
    elastic = wr[~_rigid(wr)]
    return 2 * math.pi / float(elastic.max()) / 50 if elastic.size else 1.0
