"""Modal superposition in time: the modal equations of an mdof system under forces linear
between samples, uncoupled (proportional damping) or coupled by their damping (general
damping), discretized exactly, plus the static correction of the modes left out.

The coupled path (general damping) solves the modes, block-diagonalizes the modal state matrix
and sums its poles with BLAS on one thread: at these sizes threads gain little on a quiet
machine and lose several times over on a busy one (``benchmarks/bench_mdof_transient.py``)."""

from __future__ import annotations

import numpy as np
import scipy.linalg
import scipy.sparse
import scipy.sparse.linalg

from ..errors import Problem
from ..numerics.discretize import second_order_response
from ..numerics.statespace import block_diagonalize, state_space_convolution
from ..numerics.threads import one_blas_thread
from .basis import MODAL_START, _solver, _undamped_basis, modal_basis, residual_flexibility
from .statespace import DENSE_LIMIT as STATE_SPACE_LIMIT
from .system import MDOF

__all__ = ["coupled_modal_response"]


def _time_modes(system: MDOF, modes: int | None) -> int | None:
    """The modes :func:`time_response` superposes: ``modes``, or 20 of a sparse model, or all."""
    return modes if modes is not None else (MODAL_START if system.is_sparse else None)


def _time_coupled(system: MDOF, method: str) -> bool:
    """Whether :func:`time_response` couples the modal equations by their damping matrix."""
    return method == "state_space" or (method == "auto" and system.damping_kind == "general")


def _superpose(
    system: MDOF,
    forced: np.ndarray,
    load: np.ndarray,
    dt: float,
    x0: np.ndarray,
    v0: np.ndarray,
    outputs: np.ndarray,
    count: int | None,
    method: str,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, int, bool, bool]:
    """x, x' at ``outputs`` from forces ``load`` (rows: the DOFs ``forced``) linear between
    samples dt apart, by the modal equations discretized exactly (coupled by their damping
    for general damping), plus the static correction of the modes left out. Also the poles,
    the modes kept, whether the correction was added and whether the modes were coupled."""
    steps = load.shape[1]
    coupled = _time_coupled(system, method)
    if coupled:
        # dense solves of at most a few thousand rows: one BLAS thread (module docstring)
        with one_blas_thread():
            wr, shapes, complete, shift = _undamped_basis(system, count)
            x, v, poles = coupled_modal_response(
                system, wr, shapes, forced, load, dt, x0, v0, outputs, steps
            )
    else:
        basis = modal_basis(system, count)
        wr, shapes, complete, shift = basis.frequencies, basis.shapes, basis.complete, basis.shift
        mass = system.M
        q, qd = second_order_response(
            wr**2,
            basis.damping,
            shapes[forced].T @ load,
            dt,
            initial_displacement=shapes.T @ (mass @ x0),
            initial_velocity=shapes.T @ (mass @ v0),
        )
        rows = shapes[outputs]
        x, v = rows @ q, rows @ qd
        poles = _mode_poles(wr, basis.damping)
    correct = not complete and forced.size > 0
    if correct:
        r = residual_flexibility(
            system.M,
            system.K,
            shapes,
            forced,
            outputs,
            shift,
            _solver(system, shift),
        )
        x += r[0] @ load
        v += r[0] @ np.gradient(load, dt, axis=1)
    return x, v, poles, wr.size, correct, coupled


def coupled_modal_response(
    system: MDOF,
    frequencies: np.ndarray,
    shapes: np.ndarray,
    forced: np.ndarray,
    load: np.ndarray,
    dt: float,
    x0: np.ndarray,
    v0: np.ndarray,
    outputs: np.ndarray,
    steps: int,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    r"""x, x' at ``outputs`` and the poles, from the modal equations coupled by their damping.

    With x = Phi q (mass-normalized undamped modes, the columns of ``shapes``), any damping
    matrix C gives q'' + C_q q' + Omega^2 q = Phi^T f with the full C_q = Phi^T C Phi
    (diagonal only for proportional damping; Chopra, *Dynamics of Structures*, 4th ed.,
    chapter 14, nonclassically damped systems). Its state form z = [q; q'],

    .. math::

        z' = \begin{bmatrix} 0 & I \\ -\Omega^2 & -C_q \end{bmatrix} z
             + \begin{bmatrix} 0 \\ \Phi_f^T \end{bmatrix} f(t),

    is similar (by x = Phi q) to A = [[0, I], [-M^-1 K, -M^-1 C]] when every mode is kept. It
    is taken in the scaled state [Omega q; q'] (1 in place of omega for a rigid-body mode),
    whose matrix [[0, Omega], [-Omega, -C_q]] has entries of the size of the frequencies,
    not of their squares: its Schur form kept a digit more on a long chain (1.2e-13 of the
    peak against 1.7e-12 on 120 DOFs, 8.2e-13 against 6.1e-12 on 200) in a fifth less time,
    and the eigenvector basis that now serves distinct poles keeps the 1.2e-13 (the test of
    the 120-DOF chain). It is discretized exactly for a force linear between samples:
    block-diagonalized once, then summed pole by pole with one convolution per output and input
    (:func:`aerovib.numerics.discretize.state_space_convolution`; the blocks run as filters,
    :func:`aerovib.numerics.discretize.state_space_response`, when there are many outputs and
    inputs or close poles).

    Parameters
    ----------
    system : MDOF
    frequencies, shapes : ndarray
        omega_r [rad/s] (m,) and Phi (n, m).
    forced : array of int
        DOFs of the rows of ``load``.
    load : ndarray, shape (len(forced), steps)
        f(t_k) [N].
    dt : float
        Sample interval [s].
    x0, v0 : ndarray, shape (n,)
        x(0), x'(0).
    outputs : array of int
    steps : int
        Number of samples.

    Returns
    -------
    displacement, velocity : ndarray, shape (len(outputs), steps)
    poles : ndarray, complex, shape (2 m,)
        The eigenvalues of the state matrix (see :class:`aerovib.mdof.transient.MDOFTimeResponse`).
    """
    m = frequencies.size
    damping = system.C
    # the scaled state [s q; q'], s = omega (docstring): each mode's displacement in the units
    # of its velocity
    s = np.where(frequencies > 0, frequencies, 1.0)
    a = np.zeros((2 * m, 2 * m))
    a[:m, m:] = np.diag(s)
    a[m:, :m] = -np.diag(frequencies**2 / s)
    if damping is not None:
        a[m:, m:] = -(shapes.T @ np.asarray(damping @ shapes))
    decoupled = block_diagonalize(a)
    b = np.vstack([np.zeros((m, forced.size)), shapes[forced].T])
    rows = shapes[outputs]
    c = scipy.linalg.block_diag(rows / s, rows)
    mass = system.M
    z0 = np.concatenate([s * (shapes.T @ (mass @ x0)), shapes.T @ (mass @ v0)])
    given = forced.size > 0
    # few outputs and inputs (the usual case): the poles' exponentials and one convolution per
    # output and input; many: the blocks run as filters
    y = state_space_convolution(
        decoupled, b if given else None, load if given else None, dt, z0, c, n_steps=steps
    )
    return y[: outputs.size], y[outputs.size :], _sorted_poles(decoupled.poles)


def _coupled_problems(count: int | None) -> list[Problem]:
    """At most STATE_SPACE_LIMIT modes coupled by their damping (``count`` None: none)."""
    if count is None or count <= STATE_SPACE_LIMIT:
        return []
    return [
        Problem(
            "modes",
            f"general damping couples the modes in a dense state space of twice their "
            f"number: at most {STATE_SPACE_LIMIT} modes (this would take {count}); "
            "give modes = ... (the static correction covers the rest)",
        )
    ]


def _sorted_poles(poles: np.ndarray) -> np.ndarray:
    """By increasing |lambda|, a conjugate pair adjacent with its upper member first."""
    poles = np.asarray(poles, dtype=complex)
    return poles[np.lexsort((-poles.imag, np.abs(poles)))]


def _mode_poles(frequencies: np.ndarray, damping: np.ndarray) -> np.ndarray:
    """The roots of s^2 + c_r s + w_r^2 for every mode (the real ones without cancellation)."""
    w2, half = np.asarray(frequencies, float) ** 2, 0.5 * np.asarray(damping, float)
    disc = half * half - w2
    root = np.sqrt(np.abs(disc))
    with np.errstate(divide="ignore", invalid="ignore"):
        far = -(half + np.copysign(root, half))  # the larger real root in size
        near = np.where(far != 0, w2 / far, 0.0)
    upper = np.where(disc < 0, -half + 1j * root, far + 0j)
    lower = np.where(disc < 0, -half - 1j * root, near + 0j)
    return _sorted_poles(np.concatenate([upper, lower]))
