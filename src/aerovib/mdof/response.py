r"""Response of an mdof system M x'' + C x' + K x = f(t): free, harmonic, FRF, time histories.

Modal superposition (Rao, *Mechanical Vibrations*, 6th ed., sections 6.12-6.14; Inman,
*Engineering Vibration*, 4th ed., sections 4.4-4.6). With the undamped modes
K phi_r = w_r^2 M phi_r, mass-normalized (Phi^T M Phi = I), x = Phi q uncouples the
equations when the damping is proportional (Phi^T C Phi diagonal, c_r = 2 zeta_r w_r):

.. math::

    \ddot q_r + c_r \dot q_r + \omega_r^2 q_r = \phi_r^T f(t),\qquad
    q_r(0) = \phi_r^T M x_0,\quad \dot q_r(0) = \phi_r^T M v_0 .

* Free response: each q_r in closed form (:func:`aerovib.sdof.free_response`, every damping
  class; a rigid-body mode, w_r = 0, moves as q0 + qd0 t). General (non-proportional)
  damping: the state-space form's matrix exponential (:mod:`aerovib.mdof.statespace`).
* Harmonic steady state: X = (K - w^2 M + i w C)^{-1} F, x_j(t) = |X_j| cos(w t - phase_j)
  for a force F cos(w t) (Rao section 5.6, eq. 5.26 ff.).
* Frequency response (receptance; Ewins, *Modal Testing*, 2nd ed., sections 2.3-2.4):

  .. math::

      H(\omega) = (K - \omega^2 M + i\omega C)^{-1}
               = \sum_{r \le m} \frac{\phi_r \phi_r^T}{\omega_r^2 - \omega^2 + i\omega c_r}
                 + \sum_{r > m} \frac{\phi_r \phi_r^T}{\omega_r^2 - \omega^2 + i\omega c_r}

  by a direct solve per frequency, or by superposition of the m lowest modes plus the
  residual of the truncated ones. Below their frequencies the residual is
  R_0 + omega^2 R_2 + O(omega^4 / omega_r^6): the static correction (residual flexibility)
  R_0 = sum_{r>m} phi_r phi_r^T / omega_r^2 and its first inertia term
  R_2 = sum_{r>m} phi_r phi_r^T / omega_r^4, both found without the truncated modes
  (Craig & Kurdila, *Fundamentals of Structural Dynamics*, 2nd ed., section 14.3):

  .. math::

      F_1 = (K - sM)^{-1} - \sum_{r \le m} \frac{\phi_r \phi_r^T}{\omega_r^2 - s},\quad
      F_2 = (K - sM)^{-1} M (K - sM)^{-1} - \sum_{r \le m}
            \frac{\phi_r \phi_r^T}{(\omega_r^2 - s)^2},\quad
      R_0 = F_1 - s F_2,\ R_2 = F_2

  with s = 0, or s = -omega_1^2 (the lowest elastic mode) when rigid-body modes make K
  singular. The truncated modes' damping is left out. Mobility is i w H, accelerance -w^2 H.
* Time response to arbitrary forces: the modal equations discretized exactly
  (:func:`aerovib.numerics.discretize.second_order_response` with k = w_r^2, c = c_r, so that a
  damped rigid-body mode is exact too; force linear between samples), plus R_0 f(t)
  for the truncated modes (the mode-acceleration correction).
* General (non-proportional) damping: the modal equations stay coupled through the full
  modal damping matrix Phi^T C Phi; their first-order form is discretized exactly as a whole
  (:func:`coupled_modal_response`, :func:`aerovib.numerics.discretize.state_space_response`: a
  well-conditioned block diagonalization, so that critically damped and repeated poles are
  exact too). Dense systems keep every mode (exact); a sparse model keeps the lowest
  ``modes`` (default 20), with the static correction of the others and without their
  damping coupling.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Any, Literal, NamedTuple

import numpy as np
import pydantic
import scipy.linalg
import scipy.sparse
import scipy.sparse.linalg
from pydantic import AfterValidator, BeforeValidator, ConfigDict, Field, WithJsonSchema

from ..elements import _Problems, _value_in
from ..errors import AnalysisError, ModelError, Problem
from ..io.tables import describe_header, read_columns
from ..numerics.discretize import (
    block_diagonalize,
    peak,
    second_order_response,
    state_space_response,
)
from ..numerics.eigen import DENSE_SIZE, factorize
from ..results import Result, new_axes, value
from ..schema import DataFile, analysis, fail
from ..sdof.free import free_response
from ..sdof.periodic import periodic_force, periodic_steady_state_of
from ..sdof.transient import aligned_time_step, excitation, signal
from ..units import QuantitySpec, format_value, quantity
from .statespace import DENSE_LIMIT as STATE_SPACE_LIMIT
from .system import MDOF

__all__ = [
    "BaseAcceleration",
    "DofSelection",
    "ForceHistory",
    "ForcedResponse",
    "FrequencyResponse",
    "HarmonicResponse",
    "MDOFFreeResponse",
    "Receptance",
    "TimeResponse",
    "dof_indices",
    "dof_values",
    "forced_response",
    "free_vibration",
    "frequency_response",
    "harmonic_response",
    "harmonic_solve",
    "modal_free_response",
    "receptance",
    "receptance_direct",
    "receptance_estimated",
    "receptance_modal",
    "residual_flexibility",
    "support_load",
    "support_motion",
    "time_response",
    "truncation_bound",
]

DIRECT_LIMIT = 50
"""``method = "auto"``: a damped dense system of at most this many DOFs is solved directly."""

DENSE_MODES = 2000
"""A dense system of at most this many DOFs keeps all its modes (no truncation)."""

MODAL_START, MODAL_MAX = 20, 1024
"""Automatic truncation: start with this many modes, double until the band is covered."""

COVER = 2.0
"""Automatic truncation keeps modes up to COVER times the highest frequency asked for."""

SUMMARY_DOFS = 10
"""Summary tables list per-DOF values of at most this many DOFs."""

MAX_NUMBERS = 50_000_000
"""Largest result array (DOFs x samples) an analysis builds."""

_CHUNK = 1 << 21


# -- settings types ----------------------------------------------------------------------------

_DIMENSIONS = {
    "displacement": ("length", "angle"),
    "velocity": ("velocity", "frequency"),
    "force": ("force", "torque"),
    "angle": ("angle",),
    "number": ("dimensionless",),
}


def _read_values(values: Any, dimensions: tuple[str, ...]) -> np.ndarray:
    """One SI float per entry of ``values`` (a list of numbers or ``"value unit"`` strings)."""
    if isinstance(values, np.ndarray):
        array = np.asarray(values, dtype=float)
        if array.ndim != 1 or not np.all(np.isfinite(array)):
            raise fail("must be a list of finite numbers, one per DOF")
        return array
    if isinstance(values, str | bytes | dict) or not hasattr(values, "__len__"):
        raise fail(f"must be a list of values, one per DOF (got {values!r})")
    out = _Problems()
    numbers = [_value_in(v, dimensions, f"[{i}]", None, out)[0] for i, v in enumerate(values)]
    if out.items:
        problem = out.items[0]
        raise fail(f"item {problem.key} {problem.message}")
    return np.array(numbers, dtype=float)


def dof_values(kind: Literal["displacement", "velocity", "force", "angle", "number"]) -> Any:
    """A settings type: a list with one value per DOF, translational or rotational.

    ``"displacement"`` takes lengths or angles, ``"velocity"`` velocities or angular
    velocities, ``"force"`` forces or torques, ``"angle"`` angles (``"90 deg"``),
    ``"number"`` plain numbers (a plain number is SI). None stays None.
    """
    dimensions = _DIMENSIONS[kind]

    def validate(values: Any) -> np.ndarray | None:
        return None if values is None else _read_values(values, dimensions)

    schema = {"type": "array", "items": {"type": ["number", "string"]}}
    return Annotated[
        Any, BeforeValidator(validate), WithJsonSchema(schema), QuantitySpec(dimensions[0])
    ]


def _selection(value: Any) -> Any:
    ok_int = isinstance(value, int | np.integer) and not isinstance(value, bool) and value >= 0
    if ok_int:
        return int(value)
    if isinstance(value, str) and value == "all":
        return value
    if isinstance(value, list | tuple | np.ndarray) and len(value) > 0:
        items = list(value)
        if all(isinstance(v, int | np.integer) and not isinstance(v, bool) for v in items):
            if min(items) >= 0:
                return [int(v) for v in items]
    raise fail(f'must be a DOF index (from 0), a list of them, or "all" (got {value!r})')


DofSelection = Annotated[
    Any,
    BeforeValidator(_selection),
    WithJsonSchema({"type": ["integer", "array", "string"]}),
]
"""A DOF index, a list of DOF indices, or ``"all"``."""


def dof_indices(selection: Any, n: int, key: str, default: Any = None) -> np.ndarray:
    """The DOF indices of ``selection`` (int, list, ``"all"`` or None for ``default``).

    Raises ModelError naming ``key`` when an index is not below ``n``.
    """
    if selection is None:
        selection = default
    if isinstance(selection, str) and selection == "all":
        return np.arange(n)
    indices = np.atleast_1d(np.asarray(selection, dtype=int))
    bad = indices[(indices < 0) | (indices >= n)]
    if bad.size:
        raise ModelError(Problem(key, _out_of_range(int(bad[0]), n)))
    return indices


def _out_of_range(dof: int, n: int) -> str:
    return f"DOF {dof} is out of range: the system has {n} DOFs (0 to {n - 1})"


def _selected(selection: Any, n: int, key: str, problems: list[Problem]) -> int | None:
    """How many DOFs ``selection`` names, or None after adding its problem to ``problems``."""
    try:
        return dof_indices(selection, n, key).size
    except ModelError as error:
        problems += error.problems
        return None


def _per_dof_problems(settings: Mapping[str, Any], n: int, *keys: str) -> list[Problem]:
    """A problem for each list of ``keys`` given without one value per DOF."""
    return [
        Problem(key, f"must have one value per DOF ({n}), got {settings[key].size}")
        for key in keys
        if settings[key] is not None and settings[key].size != n
    ]


def _per_dof(values: np.ndarray | None, n: int) -> np.ndarray:
    """The per-DOF values (checked by the analysis's rules), zeros when not given."""
    return np.zeros(n) if values is None else values


Count = Annotated[int, Field(ge=1)]


# -- matrices and modes ---------------------------------------------------------------------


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


def receptance_direct(
    mass: Any,
    damping: Any,
    stiffness: Any,
    frequencies: np.ndarray,
    inputs: np.ndarray,
    outputs: np.ndarray,
) -> np.ndarray:
    """H[f, o, i] = (K - w_f^2 M + i w_f C)^{-1}[o, i] by a direct solve per frequency.

    Dense matrices are solved in stacked batches (LAPACK ``gesv`` over an array of
    frequencies); sparse ones by a sparse LU factorization at each frequency.

    Raises
    ------
    AnalysisError
        A frequency at which the dynamic stiffness is singular (an undamped resonance).
    """
    w = np.asarray(frequencies, dtype=float)
    n = mass.shape[0]
    rhs = np.zeros((n, len(inputs)))
    rhs[inputs, np.arange(len(inputs))] = 1.0
    out = np.empty((w.size, len(outputs), len(inputs)), dtype=complex)
    try:
        if scipy.sparse.issparse(mass) or scipy.sparse.issparse(stiffness):
            m, k = scipy.sparse.csc_matrix(mass), scipy.sparse.csc_matrix(stiffness)
            c = None if damping is None else scipy.sparse.csc_matrix(damping)
            for f, wf in enumerate(w):
                out[f] = _factorize(_dynamic_stiffness(m, c, k, wf))(rhs)[outputs]
        else:
            m, k = _dense(mass), _dense(stiffness)
            c = np.zeros_like(m) if damping is None else _dense(damping)
            step = max(1, _CHUNK // (n * n))
            for start in range(0, w.size, step):
                ws = w[start : start + step, None, None]
                z = k - ws**2 * m + 1j * ws * c
                x = np.linalg.solve(z, np.broadcast_to(rhs, (ws.shape[0], *rhs.shape)))
                out[start : start + step] = x[:, outputs]
    except (np.linalg.LinAlgError, RuntimeError) as error:
        raise AnalysisError(
            f"the dynamic stiffness is singular ({error}): a frequency equals a natural "
            "frequency of an undamped system, where the response is unbounded"
        ) from None
    return out


def receptance_modal(
    frequencies: np.ndarray,
    natural_frequencies: np.ndarray,
    shapes: np.ndarray,
    modal_damping: np.ndarray,
    inputs: np.ndarray,
    outputs: np.ndarray,
    residual: tuple[np.ndarray, np.ndarray] | None = None,
) -> np.ndarray:
    r"""H[f, o, i] = sum_r phi_or phi_ir / (w_r^2 - w^2 + i w c_r) (+ R_0 + w^2 R_2).

    Parameters
    ----------
    frequencies : array (nf,) [rad/s]
    natural_frequencies : array (m,) [rad/s]
    shapes : array (n, m)
        Mass-normalized mode shapes, one column per mode.
    modal_damping : array (m,) [1/s]
        c_r = phi_r^T C phi_r = 2 zeta_r w_r.
    inputs, outputs : arrays of int
    residual : (R_0, R_2), optional
        The residual of the modes left out, arrays (len(outputs), len(inputs))
        (:func:`residual_flexibility`).

    Notes
    -----
    Vectorized over frequency: two real matrix products (real and imaginary parts) per
    chunk of frequencies, O(nf m (n_in + n_out) n_in) operations.
    """
    w = np.asarray(frequencies, dtype=float)
    wr, cr = np.asarray(natural_frequencies, float), np.asarray(modal_damping, float)
    pin, pout = shapes[inputs], shapes[outputs]  # (i, m), (o, m)
    ni, no, nm = pin.shape[0], pout.shape[0], wr.size
    out = np.empty((w.size, no, ni), dtype=complex)
    step = max(1, _CHUNK // max(1, ni * max(nm, no)))
    for start in range(0, w.size, step):
        ws = w[start : start + step, None]
        den = wr**2 - ws**2 + 1j * ws * cr
        with np.errstate(divide="ignore", invalid="ignore"):
            g = 1.0 / den  # (f, m)
        g[den == 0] = np.inf  # an undamped resonance: real infinity, not inf + nan i
        # real and imaginary parts apart: an infinite g times a real shape stays real
        a_re = (g.real[:, None, :] * pin[None, :, :]).reshape(-1, nm)  # (f * i, m)
        a_im = (g.imag[:, None, :] * pin[None, :, :]).reshape(-1, nm)
        h = np.empty((a_re.shape[0], no), dtype=complex)
        with np.errstate(invalid="ignore"):
            h.real, h.imag = a_re @ pout.T, a_im @ pout.T
        out[start : start + step] = h.reshape(-1, ni, no).transpose(0, 2, 1)
    if residual is not None:
        static, inertia = residual
        out += static[None] + (w**2)[:, None, None] * inertia[None]
    return out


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


_DIRECT_NEEDS_MATRIX = (
    "direct needs a damping matrix; the modal damping of a sparse model is known through its "
    "modes: use method = 'modal'"
)
_MODAL_NEEDS_PROPORTIONAL = (
    "modal superposition needs proportional damping; this system's damping is general "
    "(non-proportional): use method = "
)


FRF_TOLERANCE = 1e-6
"""``method = "auto"``: the FRF's bound on its error, relative to |H|, at every frequency."""


BOUND_DOFS = 4096
"""The truncation bound needs two solves per input and output DOF: at most this many."""


class Receptance(NamedTuple):
    """H[f, o, i] with the method used, the modes kept and a bound on its error.

    ``error[f, o, i]`` bounds |H - H_exact| (m/N): 0 where every mode is kept or H was
    solved directly (round-off only), ``inf`` where no bound is known. ``direct`` counts the
    frequencies solved directly.
    """

    values: np.ndarray
    method: str
    modes: int | None
    error: np.ndarray
    direct: int


def receptance(
    system: MDOF,
    frequencies: np.ndarray,
    inputs: np.ndarray,
    outputs: np.ndarray,
    method: Literal["auto", "direct", "modal"] = "auto",
    modes: int | None = None,
) -> tuple[np.ndarray, str, int | None]:
    """The receptance H[f, o, i] of ``system``, the method used and the number of modes kept.

    See :func:`receptance_estimated`, which also gives the error bound.
    """
    found = receptance_estimated(system, frequencies, inputs, outputs, method, modes)
    return found.values, found.method, found.modes


def receptance_estimated(
    system: MDOF,
    frequencies: np.ndarray,
    inputs: np.ndarray,
    outputs: np.ndarray,
    method: Literal["auto", "direct", "modal"] = "auto",
    modes: int | None = None,
    tolerance: float = FRF_TOLERANCE,
) -> Receptance:
    """The receptance of ``system`` with a bound on its error (:class:`Receptance`).

    ``auto`` solves directly a system with general damping or a damped dense one of at most
    :data:`DIRECT_LIMIT` DOFs, and superposes modes otherwise: all of them for a dense
    system of at most :data:`DENSE_MODES` DOFs, else the lowest ones up to :data:`COVER`
    times the highest frequency, with the residual (R_0 + w^2 R_2) of the rest. Where the
    truncation bound (:func:`truncation_bound`) exceeds ``tolerance`` |H|, ``auto`` solves
    those frequencies directly (a damping matrix, or none), or doubles the modes (modal
    damping of a sparse model, up to :data:`MODAL_MAX`) and reports what remains.
    """
    kind = system.damping_kind
    auto = method == "auto"
    if auto:
        small = not system.is_sparse and system.dof <= DIRECT_LIMIT
        damped = system.C is not None
        method = "direct" if kind == "general" or (small and damped) else "modal"
    w = np.asarray(frequencies, dtype=float)
    shape = (w.size, len(outputs), len(inputs))
    if method == "direct":
        if _operator(system.C):
            raise ModelError(Problem("method", _DIRECT_NEEDS_MATRIX))
        return Receptance(
            _direct(system, w, inputs, outputs), "direct", None, np.zeros(shape), w.size
        )
    if kind == "general":
        raise ModelError(Problem("method", _MODAL_NEEDS_PROPORTIONAL + "'direct'"))
    count = modes
    while True:
        basis = modal_basis(system, count, float(w.max()) if w.size else 0.0)
        h, error = _modal_receptance(system, basis, w, inputs, outputs)
        bad = np.any(error > tolerance * np.abs(h), axis=(1, 2))
        kept = basis.frequencies.size
        more = _operator(system.C) and kept < min(system.dof, MODAL_MAX)
        if not (auto and bad.any() and more):
            break
        count = min(system.dof, 2 * kept, MODAL_MAX)
    used, direct = "modal", 0
    if auto and bad.any() and not _operator(system.C):
        h[bad] = _direct(system, w[bad], inputs, outputs)
        error[bad] = 0.0
        direct = int(bad.sum())
        used = "direct" if direct == w.size else "modal+direct"
    return Receptance(h, used, kept, error, direct)


def _direct(system: MDOF, w: np.ndarray, inputs: np.ndarray, outputs: np.ndarray) -> np.ndarray:
    return receptance_direct(
        system.M,
        system.C,
        system.K,
        w,
        inputs,
        outputs,
    )


def _modal_receptance(
    system: MDOF, basis: ModalBasis, w: np.ndarray, inputs: np.ndarray, outputs: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Modal superposition (with the residual of the modes left out) and its error bound."""
    residual = None
    shape = (w.size, len(outputs), len(inputs))
    if not basis.complete:
        solve = _solver(system, basis.shift)
        if solve is None:
            k = system.K
            solve = _spd_solver(k - basis.shift * system.M if basis.shift else k)
        residual = residual_flexibility(
            system.M,
            system.K,
            basis.shapes,
            inputs,
            outputs,
            basis.shift,
            solve,
        )
    h = receptance_modal(
        w, basis.frequencies, basis.shapes, basis.damping, inputs, outputs, residual
    )
    if basis.complete:
        return h, np.zeros(shape)
    return h, truncation_bound(system, basis, w, inputs, outputs, solve)


def _damping_slope(system: MDOF, basis: ModalBasis) -> float | None:
    """sup c_r / w_r^2 over the modes left out (above w_top), or None when unknown."""
    top = float(basis.frequencies.max())
    if system.C is None:
        return 0.0
    rayleigh = system.rayleigh
    if rayleigh is not None:
        return max(rayleigh.alpha, 0.0) / top**2 + max(rayleigh.beta, 0.0)
    ratios = system.modal_damping
    if ratios is not None:
        rest = ratios[basis.frequencies.size :]
        return 2.0 * max(rest) / top if rest else 0.0
    return None


def truncation_bound(
    system: MDOF,
    basis: ModalBasis,
    frequencies: np.ndarray,
    inputs: np.ndarray,
    outputs: np.ndarray,
    solve: Any,
) -> np.ndarray:
    r"""A bound on |H - H_exact|[f, o, i] of modal superposition with the residual R_0 + w^2 R_2.

    Per mode left out (d_r = w_r^2 - s, W = w^2 - s, s the shift), the residual's two terms
    are 1/d_r + W/d_r^2, short of 1/(w_r^2 - w^2) by W^2 / (d_r^2 (w_r^2 - w^2)); its damping,
    left out, changes the term by at most w c_r / (w_r^2 - w^2)^2. With every w_r >= w_top
    (the highest mode kept), c_r <= kappa w_r^2 and Cauchy-Schwarz over the modes,

    .. math::

        |E| \le \frac{W^2}{w_{top}^2 - w^2}\sqrt{F_{2,oo} F_{2,ii}}
            + \frac{w\,\kappa\,(1 - s / w_{top}^2)}{(1 - w^2 / w_{top}^2)^2}
              \sqrt{F_{1,oo} F_{1,ii}},

    F_1 = sum phi_r^2 / d_r and F_2 = sum phi_r^2 / d_r^2 over the modes left out, at each
    DOF (found by two solves per DOF, without those modes). ``inf`` at and above w_top, and
    where the damping of the modes left out is unknown (a damping matrix of a sparse model:
    ``auto`` then solves directly).
    """
    w = np.asarray(frequencies, dtype=float)
    top = float(basis.frequencies.max())
    s = basis.shift
    dofs, where = np.unique(np.concatenate([outputs, inputs]), return_inverse=True)
    if dofs.size > BOUND_DOFS:  # two solves per DOF: not worth it; no bound
        return np.full((w.size, len(outputs), len(inputs)), np.inf)
    f1, f2 = _residual_diagonals(system, basis, dofs, solve)
    f1o, f1i = f1[where[: len(outputs)]], f1[where[len(outputs) :]]
    f2o, f2i = f2[where[: len(outputs)]], f2[where[len(outputs) :]]
    kappa = _damping_slope(system, basis)
    big = w[:, None, None]
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        gap = top**2 - big**2
        bound = (big**2 - s) ** 2 / gap * np.sqrt(np.outer(f2o, f2i))[None]
        if kappa is None:
            bound = np.full_like(bound, np.inf)
        elif kappa > 0:
            rho = gap / top**2
            bound = (
                bound + big * kappa * (1 - s / top**2) / rho**2 * np.sqrt(np.outer(f1o, f1i))[None]
            )
        return np.where(gap > 0, bound, np.inf)


def _residual_diagonals(
    system: MDOF, basis: ModalBasis, dofs: np.ndarray, solve: Any
) -> tuple[np.ndarray, np.ndarray]:
    """F_1 and F_2 of :func:`truncation_bound` at ``dofs``, in batches of 256 solves.

    With x_j = sum_{r>m} phi_r phi_r[j] / d_r (:func:`_projected_solutions`), F_1 = x_j[j] and
    F_2 = x_j^T M x_j >= 0; 16 eps of the full flexibility is added for their round-off.
    """
    eps = np.finfo(float).eps
    m = system.M
    a = 1.0 / (basis.frequencies**2 - basis.shift)
    f1, f2 = np.empty(dofs.size), np.empty(dofs.size)
    batch = max(1, min(256, _CHUNK // system.dof))
    for lo in range(0, dofs.size, batch):
        part = dofs[lo : lo + batch]
        x = _projected_solutions(m, basis.shapes, part, basis.shift, None, solve)
        phi2 = basis.shapes[part] ** 2
        rows = np.arange(part.size)
        f1[lo : lo + part.size] = np.abs(x[part, rows]) + 16 * eps * (phi2 @ a)
        f2[lo : lo + part.size] = np.einsum("ij,ij->j", x, np.asarray(m @ x)) + 16 * eps * (
            phi2 @ a**2
        )
    return f1, f2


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


# -- free response ---------------------------------------------------------------------------


def modal_free_response(
    natural_frequencies: np.ndarray,
    shapes: np.ndarray,
    modal_damping: np.ndarray,
    mass: Any,
    x0: np.ndarray,
    v0: np.ndarray,
    t: np.ndarray,
    outputs: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """x(t), x'(t) at ``outputs`` (rows) from x0, v0 by modal superposition (closed form).

    q_r(0) = phi_r^T M x0, q_r'(0) = phi_r^T M v0, and each q_r is the closed-form free
    motion of q'' + c_r q' + w_r^2 q = 0 (:func:`aerovib.sdof.free_response`).
    """
    t = np.asarray(t, dtype=float)
    q0, qd0 = shapes.T @ (mass @ x0), shapes.T @ (mass @ v0)
    rows = shapes if outputs is None else shapes[outputs]
    q, qd = np.zeros((q0.size, t.size)), np.zeros((q0.size, t.size))
    for r in np.flatnonzero((q0 != 0) | (qd0 != 0)):  # each mode vectorized over time
        q[r], qd[r] = free_response(
            1.0, modal_damping[r], natural_frequencies[r] ** 2, q0[r], qd0[r], t
        )
    return rows @ q, rows @ qd


def _default_duration(system: MDOF, periods: float = 10.0) -> float:
    wr, _, _, _ = _undamped_basis(system, min(system.dof, 6) if system.is_sparse else None)
    elastic = wr[~_rigid(wr)]
    return periods * 2 * math.pi / float(elastic.min()) if elastic.size else periods


def _size_problems(rows: int | None, points: int) -> list[Problem]:
    """At most :data:`MAX_NUMBERS` numbers in a result array (``rows`` None: not known)."""
    if rows is None or rows * points <= MAX_NUMBERS:
        return []
    return [
        Problem(
            "output",
            f"{rows} DOFs x {points} points is more than {MAX_NUMBERS:,} numbers: "
            "choose fewer DOFs (output = [...]) or fewer points",
        )
    ]


@dataclass(frozen=True)
class MDOFFreeResponse(Result):
    """Free vibration of an mdof system (docs/model-reference.md, mdof ``free``)."""

    method: str = value("", "modal (closed form per mode) or state_space (matrix exponential)")
    modes: int | None = value("", "modes superposed (modal method)")
    output: np.ndarray = value("", "the DOFs reported, one row each", table=False)
    time: np.ndarray = value("s", "sample times")
    displacement: np.ndarray = value("m", "x_j(t), one list per output DOF (rad for rotations)")
    velocity: np.ndarray = value("m/s", "x_j'(t), one list per output DOF")
    peak_displacement: np.ndarray = value("m", "max |x_j(t)| over the samples, per output DOF")

    def summary(self) -> list[tuple[str, str, str]]:
        return super().summary() + _peak_rows(self.output, self.peak_displacement)

    def plot(self, ax: Any = None) -> Any:
        """x_j(t) of the output DOFs (the first ten)."""
        return _plot_histories(ax, self.time, self.displacement, self.output, "Free vibration")


def _peak_rows(dofs: np.ndarray, peaks: np.ndarray) -> list[tuple[str, str, str]]:
    return [
        (f"peak_displacement[{j}]", format_value(p), f"max |x_{j}| [m or rad]")
        for j, p in zip(dofs[:SUMMARY_DOFS], peaks, strict=False)
    ]


def _plot_histories(ax: Any, t: np.ndarray, x: np.ndarray, dofs: np.ndarray, title: str) -> Any:
    ax = new_axes(ax)
    for row, dof in list(zip(x, dofs, strict=True))[:10]:
        ax.plot(t, row, lw=1, label=f"DOF {dof}")
    ax.axhline(0, color="0.6", lw=0.6)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("displacement [m or rad]")
    more = f" (first 10 of {len(dofs)} DOFs)" if len(dofs) > 10 else ""
    ax.set_title(title + more)
    ax.legend(loc="best", fontsize="small")
    return ax


def _free_coupled_modes(system: MDOF, modes: int | None) -> int | None:
    """The modes :func:`free_vibration` couples by their damping matrix, None when it does not.

    General damping with ``modes`` given, or on more DOFs than the dense state space takes
    (then the lowest :data:`MODAL_START`); otherwise the closed form per mode or e^{At}.
    """
    if system.damping_kind != "general":
        return None
    if modes is None and system.dof <= STATE_SPACE_LIMIT:
        return None
    return min(modes if modes is not None else MODAL_START, system.dof)


def _free_problems(system: MDOF, settings: Mapping[str, Any]) -> list[Problem]:
    """Initial values one per DOF; outputs in range; the size limit; the coupled modes."""
    n = system.dof
    problems = _per_dof_problems(settings, n, "initial_displacement", "initial_velocity")
    rows = _selected(settings["output"], n, "output", problems)
    problems += _size_problems(rows, settings["points"])
    problems += _coupled_problems(_free_coupled_modes(system, settings["modes"]))
    return problems


@analysis(check=_free_problems)
def free_vibration(
    system: MDOF,
    *,
    initial_displacement: dof_values("displacement") = None,
    initial_velocity: dof_values("velocity") = None,
    duration: quantity("time", "positive") | None = None,
    points: Annotated[int, Field(ge=2, le=10_000_000)] = 1001,
    output: DofSelection = "all",
    modes: Count | None = None,
) -> MDOFFreeResponse:
    """Free vibration from initial displacements and velocities (modal superposition).

    Parameters
    ----------
    system : MDOF
    initial_displacement : list [m or rad], optional
        x(0), one value per DOF (default all zero).
    initial_velocity : list [m/s or rad/s], optional
        x'(0), one value per DOF (default all zero).
    duration : float or str [s], optional
        Default: ten periods of the lowest elastic mode.
    points : int
        Number of samples, 2 to 10,000,000.
    output : int, list of int or "all"
        The DOFs reported (default all).
    modes : int, optional
        Superpose only the lowest ``modes`` modes (default all for a dense system, 20 for a
        big sparse one); the initial state's part in the other modes is left out.

    Returns
    -------
    MDOFFreeResponse
        ``time``, ``displacement`` and ``velocity`` (one list per output DOF). Proportional
        damping (or none): exact closed form per mode; general damping: the exact state-space
        solution e^{At} z(0), or, with ``modes`` (default 20 beyond
        :data:`aerovib.mdof.statespace.DENSE_LIMIT` DOFs), the lowest modes coupled by their
        damping matrix Phi^T C Phi (:func:`coupled_modal_response`).

    Examples
    --------
    >>> from aerovib.mdof import MDOF
    >>> s = MDOF(mass_matrix=[[1.0, 0], [0, 1]], stiffness_matrix=[[2.0, -1], [-1, 2]])
    >>> r = free_vibration(s, initial_displacement=[1, 1], duration=2 * 3.141592653589793)
    >>> np.round(r.displacement[:, -1], 9).tolist()  # mode 1 (w = 1): one period
    [1.0, 1.0]
    """
    n = system.dof
    x0 = _per_dof(initial_displacement, n)
    v0 = _per_dof(initial_velocity, n)
    outputs = dof_indices(output, n, "output")
    t = np.linspace(0.0, duration or _default_duration(system), points)
    count = _free_coupled_modes(system, modes)
    if count is not None:
        wr, shapes, _, _ = _undamped_basis(system, count)
        unforced = np.zeros(0, dtype=int), np.zeros((0, points))
        dt = float(t[1] - t[0])
        x, v, _ = coupled_modal_response(system, wr, shapes, *unforced, dt, x0, v0, outputs, points)
        return MDOFFreeResponse("state_space", wr.size, outputs, t, x, v, _peaks(x))
    if system.damping_kind == "general":
        from .statespace import state_space_free_response

        x, v = state_space_free_response(
            system.M,
            system.C,
            system.K,
            x0,
            v0,
            float(t[1] - t[0]),
            points,
        )
        x, v = x[outputs], v[outputs]
        return MDOFFreeResponse("state_space", None, outputs, t, x, v, _peaks(x))
    basis = modal_basis(system, modes)
    x, v = modal_free_response(
        basis.frequencies, basis.shapes, basis.damping, system.M, x0, v0, t, outputs
    )
    return MDOFFreeResponse("modal", basis.frequencies.size, outputs, t, x, v, _peaks(x))


# -- harmonic response -------------------------------------------------------------------------


def harmonic_solve(
    mass: Any, damping: Any, stiffness: Any, force: np.ndarray, frequency: float
) -> np.ndarray:
    """The complex amplitudes X = (K - w^2 M + i w C)^{-1} F (dense or sparse).

    Raises AnalysisError when w is a natural frequency of an undamped system.
    """
    try:
        return np.asarray(
            _factorize(_dynamic_stiffness(mass, damping, stiffness, frequency))(
                np.asarray(force, dtype=complex)
            )
        )
    except (np.linalg.LinAlgError, RuntimeError) as error:
        raise AnalysisError(
            f"the dynamic stiffness is singular at {frequency:g} rad/s ({error}): a natural "
            "frequency of an undamped system, where the response is unbounded"
        ) from None


@dataclass(frozen=True)
class HarmonicResponse(Result):
    """Steady-state response to harmonic forces and support motion (mdof ``harmonic``).

    x_j(t) = amplitudes_j cos(w t - phases_j); the phases are lags behind cos(w t), the
    reference of a force with zero ``force_phase`` and of the support motion y = Y cos(w t).
    """

    frequency_rad_s: float = value("rad/s", "forcing frequency w")
    frequency_hz: float = value("Hz", "w / 2 pi")
    amplitudes: np.ndarray = value("m", "|X_j|, one per DOF (rad for rotations; absolute motion)")
    phases: np.ndarray = value("rad", "phase lag phi_j of x_j = |X_j| cos(w t - phi_j)")
    complex_amplitudes: np.ndarray = value("m", "X_j = |X_j| e^{-i phi_j}", table=False)
    force: np.ndarray = value("N", "applied force amplitudes F_j", table=False)
    force_phase: np.ndarray = value(
        "rad", "phase psi_j of each applied force F_j cos(w t + psi_j)", table=False
    )
    base_amplitude: float | None = value("m", "Y of the support motion y = Y cos(w t)")
    relative_amplitudes: np.ndarray | None = value(
        "m", "|Z_j| of the motion relative to the support, z_j = x_j - r_j y", table=False
    )
    relative_phases: np.ndarray | None = value("rad", "phase lag of z_j behind y", table=False)
    transmissibility: np.ndarray | None = value(
        "", "|X_j| / Y, the absolute motion per unit support motion", table=False
    )
    support_force: np.ndarray | None = value(
        "N",
        "K_g Y + i w C_g Y: the complex force the support motion applies through the "
        "ground springs and dampers",
        table=False,
    )

    def summary(self) -> list[tuple[str, str, str]]:
        rows = super().summary()
        for j, x in enumerate(self.amplitudes[:SUMMARY_DOFS]):
            rows.append((f"amplitudes[{j}]", format_value(x), f"|X_{j}| [m or rad]"))
        for j, phi in enumerate(self.phases[:SUMMARY_DOFS]):
            rows.append((f"phases[{j}]", format_value(phi, "rad"), f"phase lag of x_{j}"))
        if self.relative_amplitudes is not None:
            for j, z in enumerate(self.relative_amplitudes[:SUMMARY_DOFS]):
                rows.append((f"relative_amplitudes[{j}]", format_value(z), f"|x_{j} - r_{j} y|"))
        return rows

    def plot(self, ax: Any = None) -> Any:
        """The amplitude of every DOF (the forced deflection shape), signed by phase."""
        ax = new_axes(ax)
        signed = self.amplitudes * np.where(np.abs(self.phases) > math.pi / 2, -1.0, 1.0)
        dofs = np.arange(self.amplitudes.size)
        ax.bar(dofs, signed, color="C0", width=0.6)
        ax.axhline(0, color="0.6", lw=0.6)
        ax.set_xlabel("DOF")
        ax.set_ylabel("amplitude [m or rad] (negative: in antiphase)")
        ax.set_title(f"Steady-state amplitudes at {self.frequency_rad_s:.4g} rad/s")
        return ax


def _harmonic_problems(system: MDOF, settings: Mapping[str, Any]) -> list[Problem]:
    """One force, phase and influence value per DOF; a force or a support motion."""
    problems = _per_dof_problems(settings, system.dof, "force", "force_phase", "base_influence")
    if settings["force"] is None and settings["base_amplitude"] is None:
        problems.append(Problem("force", "is required: give force, base_amplitude or both"))
    if settings["force_phase"] is not None and settings["force"] is None:
        problems.append(Problem("force_phase", "needs force"))
    if settings["base_influence"] is not None and settings["base_amplitude"] is None:
        problems.append(Problem("base_influence", "needs base_amplitude"))
    return problems


def support_load(system: MDOF, influence: np.ndarray) -> tuple[np.ndarray, np.ndarray | None]:
    """(K r, C r): the loads per unit support displacement and velocity.

    With every DOF moving r_j y with the support, the springs and dampers to ground carry the
    support motion: M x'' + C x' + K x = K r y + C r y' (Chopra, *Dynamics of Structures*, 4th
    ed., section 9.4, support excitation; for a spring network K r is each mass's ground
    stiffness, the springs between masses cancelling). C r is None without damping.
    """
    k_r = np.asarray(system.K @ influence, dtype=float)
    c = system.C
    return k_r, None if c is None else np.asarray(c @ influence, dtype=float)


@analysis(check=_harmonic_problems)
def harmonic_response(
    system: MDOF,
    *,
    force: dof_values("force") = None,
    frequency: quantity("frequency", "nonnegative"),
    force_phase: dof_values("angle") = None,
    base_amplitude: quantity("length", "positive", rotational="angle") | None = None,
    base_influence: dof_values("number") = None,
) -> HarmonicResponse:
    """Steady-state response to harmonic forces F_j cos(w t + psi_j) and support motion.

    Parameters
    ----------
    system : MDOF
    force : list [N or N m], optional
        Force (torque) amplitudes, one per DOF (a negative value is in antiphase).
    frequency : float or str [rad/s]
        The forcing frequency w (``"10 Hz"`` is 2 pi 10 rad/s).
    force_phase : list [rad], optional
        The phase psi_j of each force, one per DOF (``"90 deg"``; default all 0): the complex
        amplitude F_j e^{i psi_j}. A positive phase leads.
    base_amplitude : float or str [m or rad], optional
        Y of the support motion y = Y cos(w t), carried by the springs and dampers to ground:
        the load K r Y + i w C r Y (:func:`support_load`).
    base_influence : list, optional
        r_j, how far each DOF moves with a unit support motion when the springs are
        unstretched (default 1 for every DOF: a rigid translation; 0 for a rotation).

    Returns
    -------
    HarmonicResponse
        ``amplitudes`` and ``phases`` (lags) of every DOF: X = (K - w^2 M + i w C)^{-1} F,
        the absolute motion; with a support motion ``relative_amplitudes`` and
        ``relative_phases`` of z = x - r y and ``transmissibility`` |X_j| / Y.

    Examples
    --------
    >>> from aerovib.mdof import MDOF
    >>> s = MDOF(mass_matrix=[[1.0, 0], [0, 1]], stiffness_matrix=[[2.0, -1], [-1, 2]])
    >>> r = harmonic_response(s, force=[1, 0], frequency=0)  # static: K^-1 F
    >>> np.round(r.amplitudes, 12).tolist()
    [0.666666666667, 0.333333333333]
    """
    n = system.dof
    f_real = _per_dof(force, n)
    psi = _per_dof(force_phase, n)
    f = f_real * np.exp(1j * psi)
    ground = None
    if base_amplitude is not None:
        influence = np.ones(n) if base_influence is None else base_influence
        k_r, c_r = support_load(system, influence)
        ground = base_amplitude * (k_r + (0.0 if c_r is None else 1j * frequency * c_r))
        f = f + ground
    if _operator(system.C):  # modal damping of a sparse model: by its modes
        forced = np.flatnonzero(f)
        h, _, _ = receptance(system, np.array([frequency]), forced, np.arange(n), "modal")
        x = h[0] @ f[forced]
    else:
        x = harmonic_solve(system.M, system.C, system.K, f, frequency)
    relative = None
    if base_amplitude is not None:
        relative = x - influence * base_amplitude
    return HarmonicResponse(
        frequency_rad_s=frequency,
        frequency_hz=frequency / (2 * math.pi),
        amplitudes=np.abs(x),
        phases=-np.angle(x),
        complex_amplitudes=x,
        force=f_real,
        force_phase=psi,
        base_amplitude=base_amplitude,
        relative_amplitudes=None if relative is None else np.abs(relative),
        relative_phases=None if relative is None else -np.angle(relative),
        transmissibility=None if relative is None else np.abs(x) / base_amplitude,
        support_force=ground,
    )


# -- frequency response function ---------------------------------------------------------------

_FACTOR = {"receptance": 0, "mobility": 1, "accelerance": 2}
_UNITS = {"receptance": "m/N", "mobility": "m/(s N)", "accelerance": "m/(s^2 N)"}


@dataclass(frozen=True)
class FrequencyResponse(Result):
    """A frequency response function (docs/model-reference.md, mdof ``frf``).

    Arrays run over frequency last: ``magnitude[k]`` for one input and output, one list per
    output DOF (``magnitude[o][k]``) for a list of outputs, ``magnitude[o][i][k]`` for lists
    of both.
    """

    type: str = value("", "receptance (x/F), mobility (v/F) or accelerance (a/F)")
    method: str = value(
        "",
        "direct, modal (superposition) or modal+direct (direct where modal missed the tolerance)",
    )
    modes: int | None = value("", "modes superposed (modal method)")
    tolerance: float = value("", "the error bound asked for, relative to |H| (method = 'auto')")
    error_estimate: np.ndarray = value(
        "",
        "a bound on |H - H_exact| at each point, H's unit (0: every mode kept or solved "
        "directly, round-off only; null: no bound known)",
        table=False,
    )
    relative_error_estimate: float | None = value(
        "", "the largest error_estimate / |H| over the points (null: no bound known)"
    )
    direct_frequencies: int = value("", "frequencies solved directly")
    input: Any = value("", "input DOF(s)", table=False)
    output: Any = value("", "output DOF(s)", table=False)
    frequency_rad_s: np.ndarray = value("rad/s", "frequencies")
    frequency_hz: np.ndarray = value("Hz", "frequencies / 2 pi")
    magnitude: np.ndarray = value("", "|H|: m/N, m/(s N) or m/(s^2 N) by type")
    phase: np.ndarray = value("rad", "arg H in (-pi, pi] (response relative to the force)")
    values: np.ndarray = value("", "H itself, complex ([re, im] pairs in JSON)", table=False)

    def figures(self) -> dict[str, Any]:
        return {"bode": self.plot_bode, "nyquist": self.plot_nyquist}

    def summary(self) -> list[tuple[str, str, str]]:
        rows = super().summary()
        w = self.frequency_rad_s
        for label, h in self._curves()[:SUMMARY_DOFS]:
            k = int(np.nanargmax(np.where(np.isfinite(h), np.abs(h), np.nan)))
            rows.append(
                (
                    f"peak {label}",
                    f"{format_value(abs(h[k]), _UNITS[self.type])} at "
                    f"{format_value(w[k], 'rad/s')}",
                    "largest |H| on the grid",
                )
            )
        return rows

    def plot(self, ax: Any = None) -> Any:
        """The Bode plot (see :meth:`plot_bode`)."""
        return self.plot_bode(ax)

    def _curves(self) -> list[tuple[str, np.ndarray]]:
        h = np.asarray(self.values)
        ins = np.atleast_1d(self.input)
        outs = np.atleast_1d(self.output)
        h = h.reshape(outs.size, ins.size, -1)
        return [(f"H[{o},{i}]", h[a, b]) for a, o in enumerate(outs) for b, i in enumerate(ins)][
            :12
        ]

    def plot_bode(self, ax: Any = None) -> tuple[Any, Any]:
        """Magnitude (log scale) and phase [deg] against frequency; returns both axes.

        Given an ``ax``, its place in the figure is split into the two panels.
        """
        top, bottom = _two_panels(ax)
        w = self.frequency_rad_s
        for label, h in self._curves():
            top.plot(w, np.abs(h), lw=1.2, label=label)
            bottom.plot(w, np.degrees(np.unwrap(np.angle(h))), lw=1.2)
        top.set_yscale("log")
        top.set_ylabel(f"|H| [{_UNITS[self.type]}]")
        top.set_title(f"Bode plot ({self.type})")
        top.legend(loc="best", fontsize="small")
        top.tick_params(labelbottom=False)
        bottom.set_xlabel("frequency [rad/s]")
        bottom.set_ylabel("phase [deg]")
        return top, bottom

    def plot_nyquist(self, ax: Any = None) -> Any:
        """Im H against Re H, the Nyquist (Argand) plot."""
        ax = new_axes(ax)
        for label, h in self._curves():
            ax.plot(h.real, h.imag, lw=1.2, label=label)
        ax.axhline(0, color="0.6", lw=0.6)
        ax.axvline(0, color="0.6", lw=0.6)
        ax.set_xlabel(f"Re H [{_UNITS[self.type]}]")
        ax.set_ylabel(f"Im H [{_UNITS[self.type]}]")
        ax.set_title(f"Nyquist plot ({self.type})")
        ax.set_aspect("equal", adjustable="datalim")
        ax.legend(loc="best", fontsize="small")
        return ax


def _two_panels(ax: Any) -> tuple[Any, Any]:
    if ax is None:
        import matplotlib.pyplot as plt

        _, (top, bottom) = plt.subplots(2, 1, sharex=True)
        return top, bottom
    spec = ax.get_subplotspec()
    if spec is None:
        return ax, ax.twinx()
    fig = ax.figure
    ax.remove()
    grid = spec.subgridspec(2, 1, hspace=0.08)
    top = fig.add_subplot(grid[0])
    return top, fig.add_subplot(grid[1], sharex=top)


def _frf_problems(system: MDOF, settings: Mapping[str, Any]) -> list[Problem]:
    """DOFs in range, an ordered band (positive for a log sweep), the size limit, a method
    the damping allows."""
    n, problems = system.dof, []
    ins = _selected(settings["input"], n, "input", problems)
    outs = (
        ins if settings["output"] is None else _selected(settings["output"], n, "output", problems)
    )
    low, high = settings["frequency_min"], settings["frequency_max"]
    if low is not None and high is not None and low > high:
        problems.append(Problem("frequency_min", "must not exceed frequency_max"))
    if settings["spacing"] == "log" and low is not None and low <= 0:
        problems.append(Problem("frequency_min", "must be positive with spacing = 'log'"))
    if ins is not None and outs is not None:
        problems += _size_problems(ins * outs, settings["points"])
    method = settings["method"]
    if method == "direct" and _operator(system.C):
        problems.append(Problem("method", _DIRECT_NEEDS_MATRIX))
    if method == "modal" and system.damping_kind == "general":
        problems.append(Problem("method", _MODAL_NEEDS_PROPORTIONAL + "'direct'"))
    return problems


@analysis(check=_frf_problems)
def frequency_response(
    system: MDOF,
    *,
    input: DofSelection = 0,
    output: DofSelection | None = None,
    type: Literal["receptance", "mobility", "accelerance"] = "receptance",
    frequency_min: quantity("frequency", "nonnegative") | None = None,
    frequency_max: quantity("frequency", "positive") | None = None,
    points: Annotated[int, Field(ge=2, le=1_000_000)] = 1001,
    spacing: Literal["linear", "log"] = "linear",
    method: Literal["auto", "direct", "modal"] = "auto",
    modes: Count | None = None,
    tolerance: Annotated[float, Field(gt=0, lt=0.1)] = FRF_TOLERANCE,
) -> FrequencyResponse:
    """The frequency response function between input and output DOFs.

    Parameters
    ----------
    system : MDOF
    input : int, list of int or "all"
        DOF(s) where the harmonic force acts (default 0).
    output : int, list of int or "all", optional
        DOF(s) whose response is measured (default: the input, the driving-point FRF).
        ``input = "all"`` and ``output = "all"`` give the full matrix.
    type : {"receptance", "mobility", "accelerance"}
        Displacement, velocity (i w H) or acceleration (-w^2 H) per unit force.
    frequency_min, frequency_max : float or str [rad/s], optional
        Default: 0 (linear) or frequency_max / 1000 (log) to 1.5 x the tenth natural
        frequency (the highest, for fewer DOFs).
    points : int
        Number of frequencies.
    spacing : {"linear", "log"}
    method : {"auto", "direct", "modal"}
        ``direct`` solves (K - w^2 M + i w C) x = f at each frequency; ``modal`` superposes
        modes, with the residual of those left out (static correction and its first inertia
        term); ``auto`` chooses (direct for general damping and small damped systems), and
        solves directly (or adds modes) where the modal error bound exceeds ``tolerance``.
    modes : int, optional
        Modes superposed (default: all for a dense system, else up to twice frequency_max).
    tolerance : float
        ``method = "auto"``: the bound on the error relative to |H| that every point meets
        (default 1e-6). ``error_estimate`` reports the bound at each point, for every method.

    Returns
    -------
    FrequencyResponse
        ``frequency_rad_s``, ``magnitude``, ``phase`` (and ``values``, complex).

    Examples
    --------
    >>> from aerovib.mdof import MDOF
    >>> s = MDOF(mass_matrix=[[1.0]], stiffness_matrix=[[4.0]])
    >>> r = frequency_response(s, frequency_min=1, frequency_max=1, points=2)
    >>> r.magnitude.tolist()  # 1 / (k - w^2 m)
    [0.3333333333333333, 0.3333333333333333]
    """
    n = system.dof
    ins = dof_indices(input, n, "input")
    outs = dof_indices(output, n, "output", default=input)
    if frequency_max is None:  # from the modes: the rules could not see it
        wr, _, _, _ = _undamped_basis(system, min(n, 10) if system.is_sparse else None)
        frequency_max = 1.5 * float(np.sort(wr)[: min(n, 10)].max())
        if frequency_max <= 0:
            raise ModelError(
                Problem("frequency_max", "is required for a system with no elastic modes")
            )
        if frequency_min is not None and frequency_min > frequency_max:
            raise ModelError(
                Problem(
                    "frequency_min",
                    "must not exceed frequency_max (by default 1.5 x the highest of the "
                    f"lowest ten natural frequencies: {frequency_max:.6g} rad/s)",
                )
            )
    if frequency_min is None:
        frequency_min = frequency_max / 1000 if spacing == "log" else 0.0
    if spacing == "log":
        w = np.geomspace(frequency_min, frequency_max, points)
    else:
        w = np.linspace(frequency_min, frequency_max, points)
    found = receptance_estimated(system, w, ins, outs, method, modes, tolerance)
    factor = (1j * w[:, None, None]) ** _FACTOR[type]
    h, error = found.values * factor, found.error * np.abs(factor)
    output_given = output if output is not None else input
    keep = [outs.size] if _many(output_given) else []
    keep += [ins.size] if _many(input) else []
    h = np.moveaxis(h, 0, -1).reshape(*keep, w.size)  # (o, i, f), scalar axes dropped
    error = np.moveaxis(error, 0, -1).reshape(*keep, w.size)
    phase = np.angle(h)
    worst = _worst_relative(error, h)
    return FrequencyResponse(
        type=type,
        method=found.method,
        modes=found.modes,
        tolerance=tolerance,
        error_estimate=error,
        relative_error_estimate=worst if math.isfinite(worst) else None,
        direct_frequencies=found.direct,
        input=ins.tolist() if _many(input) else int(ins[0]),
        output=outs.tolist() if _many(output_given) else int(outs[0]),
        frequency_rad_s=w,
        frequency_hz=w / (2 * math.pi),
        magnitude=np.abs(h),
        phase=phase,
        values=h,
    )


def _many(selection: Any) -> bool:
    return not isinstance(selection, int | np.integer)


# -- time response ---------------------------------------------------------------------------


def _table_or_csv(history: Any) -> Any:
    """A history is a CSV file or a table of ``time`` and ``value`` (lists of equal length)."""
    if history.csv is not None:
        if history.time is not None or history.value is not None:
            raise fail("give csv or time and value, not both", key="csv")
        return history
    if history.time is None or history.value is None:
        raise fail("needs time and value (lists of equal length) or csv", key="time")
    _check_table(np.asarray(history.time), np.asarray(history.value), "time")
    return history


class ForceHistory(pydantic.BaseModel):
    """A force history at one DOF: a table (``time``, ``value``) or a CSV file.

    Between the points the force is linear; before the first and after the last it keeps
    the end value.
    """

    model_config = ConfigDict(extra="forbid")

    dof: Annotated[int, Field(ge=0)]
    time: list[quantity("time")] | None = None
    value: dof_values("force") = None
    csv: DataFile | None = None
    column: str = "value"

    _check = pydantic.model_validator(mode="after")(lambda self: _table_or_csv(self))


class BaseAcceleration(pydantic.BaseModel):
    """The support's acceleration history y''(t): a table (``time``, ``value``) or a CSV file.

    Linear between the points, the end values outside them; the support starts at rest at
    y = 0.
    """

    model_config = ConfigDict(extra="forbid")

    time: list[quantity("time")] | None = None
    value: list[quantity("acceleration", rotational="angular_acceleration")] | None = None
    csv: DataFile | None = None
    column: str = "value"

    _check = pydantic.model_validator(mode="after")(lambda self: _table_or_csv(self))


def _as_table(entry: BaseAcceleration | None) -> dict[str, Any] | None:
    return None if entry is None else entry.model_dump()


BaseTable = Annotated[BaseAcceleration | None, AfterValidator(_as_table)]


def support_motion(a: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """y, y' from y'' linear between samples, from rest at y = 0 (exact: the cubic and its slope).

    v_{k+1} = v_k + dt (a_k + a_{k+1}) / 2,  y_{k+1} = y_k + dt v_k + dt^2 (2 a_k + a_{k+1}) / 6.
    """
    v = np.concatenate([[0.0], np.cumsum(0.5 * dt * (a[:-1] + a[1:]))])
    y = np.concatenate([[0.0], np.cumsum(dt * v[:-1] + dt * dt * (2 * a[:-1] + a[1:]) / 6)])
    return y, v


def _as_tables(entries: list[ForceHistory] | None) -> list[dict[str, Any]] | None:
    """Validated force histories as plain tables (JSON-ready settings)."""
    return None if entries is None else [e.model_dump() for e in entries]


ForceTables = Annotated[list[ForceHistory] | None, AfterValidator(_as_tables)]
"""A list of force histories (:class:`ForceHistory`), validated into plain tables."""


def _history(entry: dict[str, Any]) -> tuple[np.ndarray, np.ndarray]:
    """The (time, value) arrays of a force table, read from its CSV file if that is the source."""
    if entry.get("csv") is None:
        return np.asarray(entry["time"], dtype=float), np.asarray(entry["value"], dtype=float)
    return _read_csv(Path(entry["csv"]), entry.get("column", "value"))


def _worst_relative(error: np.ndarray, h: np.ndarray) -> float:
    """The largest error / |h| (0 where the error is 0, also where h is 0 there): the
    relative error estimate of a response; inf where h vanishes and the error does not."""
    with np.errstate(invalid="ignore", divide="ignore"):
        ratio = np.where(error == 0, 0.0, error / np.abs(h))
    return float(np.nanmax(ratio)) if ratio.size else 0.0


def _check_table(time: np.ndarray, values: np.ndarray, key: str) -> None:
    if time.size == 0 or time.size != values.size:
        raise fail(
            f"time and value must be lists of equal length (got {time.size} and {values.size})",
            key=key,
        )
    if np.any(np.diff(time) < 0):
        raise fail("must not decrease", key=key)


def _read_csv(path: Path, column: str) -> tuple[np.ndarray, np.ndarray]:
    """The ``time`` and ``column`` columns of a CSV file with a header row (the rules of
    :func:`aerovib.io.tables.read_columns`); time must not decrease."""
    wanted = ["time", column.strip().lower()]

    def pick(names: list[str]) -> list[str]:
        for name in wanted:
            if name not in names:
                header = describe_header(names)
                raise ModelError(f"has no column {name!r} in its header (it has {header})")
        return wanted

    def problem(text: str) -> ModelError:
        return ModelError(Problem("csv", f"{path.name}: {text}"))

    try:
        _, columns = read_columns(path, pick)
    except ModelError as error:
        text = error.problems[0].message
        if text.startswith("line ") and ", column " in text:
            text = f"every row needs numbers ({text})"
        raise problem(text) from None
    time, values = columns[wanted[0]], columns[wanted[1]]
    if np.any(np.diff(time) < 0):
        raise problem("time must not decrease")
    return time, values


@dataclass(frozen=True)
class TimeResponse(Result):
    """Response to force histories (docs/model-reference.md, mdof ``time_response``)."""

    method: str = value(
        "",
        "modal: exact discretization of each modal equation; state_space: of the coupled "
        "modal equations' state-space form (general damping)",
    )
    modes: int = value("", "modes superposed")
    residual: bool = value("", "static correction of the truncated modes added")
    output: np.ndarray = value("", "the DOFs reported, one row each", table=False)
    time: np.ndarray = value("s", "sample times")
    displacement: np.ndarray = value("m", "x_j(t), one list per output DOF")
    velocity: np.ndarray = value("m/s", "x_j'(t), one list per output DOF")
    forced: np.ndarray = value("", "the DOFs with a force, one row each", table=False)
    force: np.ndarray = value("N", "f_j(t) at the forced DOFs, one list each", table=False)
    peak_displacement: np.ndarray = value("m", "max |x_j(t)| over the samples, per output DOF")
    relative_displacement: np.ndarray | None = value(
        "m", "support motion: z_j = x_j - r_j y, one list per output DOF", table=False
    )
    relative_velocity: np.ndarray | None = value("m/s", "z_j'(t)", table=False)
    base_displacement: np.ndarray | None = value("m", "the support's y(t)", table=False)
    base_velocity: np.ndarray | None = value("m/s", "y'(t)", table=False)
    base_acceleration: np.ndarray | None = value("m/s^2", "y''(t) at the samples", table=False)
    poles: np.ndarray = value(
        "1/s",
        "eigenvalues lambda of the modes superposed (two per mode, conjugates adjacent, upper "
        "first), by increasing |lambda|",
        table=False,
    )

    def summary(self) -> list[tuple[str, str, str]]:
        return super().summary() + _peak_rows(self.output, self.peak_displacement)

    def plot(self, ax: Any = None) -> Any:
        """x_j(t) of the output DOFs (the first ten)."""
        return _plot_histories(ax, self.time, self.displacement, self.output, "Time response")


def _time_modes(system: MDOF, modes: int | None) -> int | None:
    """The modes :func:`time_response` superposes: ``modes``, or 20 of a sparse model, or all."""
    return modes if modes is not None else (MODAL_START if system.is_sparse else None)


def _time_coupled(system: MDOF, method: str) -> bool:
    """Whether :func:`time_response` couples the modal equations by their damping matrix."""
    return method == "state_space" or (method == "auto" and system.damping_kind == "general")


def _time_problems(system: MDOF, settings: Mapping[str, Any]) -> list[Problem]:
    """Forces at DOFs in range; a method the damping allows; initial values one per DOF;
    outputs in range; the size limit; the coupled modes."""
    n, method = system.dof, settings["method"]
    problems = [
        Problem(f"force[{i}].dof", _out_of_range(entry["dof"], n))
        for i, entry in enumerate(settings["force"] or [])
        if entry["dof"] >= n
    ]
    if method == "modal" and system.damping_kind == "general":
        problems.append(Problem("method", _MODAL_NEEDS_PROPORTIONAL + "'state_space' (or 'auto')"))
    problems += _per_dof_problems(
        settings, n, "initial_displacement", "initial_velocity", "base_influence"
    )
    if settings["base_influence"] is not None and settings["base_acceleration"] is None:
        problems.append(Problem("base_influence", "needs base_acceleration"))
    rows = _selected(settings["output"], n, "output", problems)
    problems += _size_problems(rows, settings["points"])
    if _time_coupled(system, method):
        problems += _coupled_problems(min(_time_modes(system, settings["modes"]) or n, n))
    return problems


@analysis(check=_time_problems)
def time_response(
    system: MDOF,
    *,
    force: ForceTables = None,
    duration: quantity("time", "positive") | None = None,
    points: Annotated[int, Field(ge=2, le=10_000_000)] = 1001,
    initial_displacement: dof_values("displacement") = None,
    initial_velocity: dof_values("velocity") = None,
    output: DofSelection = "all",
    modes: Count | None = None,
    method: Literal["auto", "modal", "state_space"] = "auto",
    base_acceleration: BaseTable = None,
    base_influence: dof_values("number") = None,
) -> TimeResponse:
    """Response to arbitrary force histories by exact discretization in modal coordinates.

    Parameters
    ----------
    system : MDOF
    force : list of tables
        One table per loaded DOF: ``{ dof = 0, time = [...], value = [...] }`` or
        ``{ dof = 0, csv = "force.csv", column = "value" }`` (a header row with ``time`` and
        the column; a relative path is from the model file's folder). The force is linear between
        its points and keeps its end values outside them; it is sampled at the output times.
    duration : float or str [s], optional
        Default: the last time of the force tables, or ten periods of the lowest mode.
    points : int
        Number of samples (the time step is duration / (points - 1)).
    initial_displacement, initial_velocity : list, optional
        x(0) [m or rad] and x'(0) [m/s or rad/s], one value per DOF.
    output : int, list of int or "all"
        The DOFs reported.
    modes : int, optional
        Modes superposed (default all for a dense system, 20 for a sparse one); the static
        response of the others is added (mode-acceleration correction).
    method : {"auto", "modal", "state_space"}
        ``modal``: each modal equation on its own (proportional damping or none).
        ``state_space``: the modal equations coupled by the modal damping matrix
        Phi^T C Phi, q'' + Phi^T C Phi q' + Omega^2 q = Phi^T f, exactly discretized in
        their first-order form as a whole, for any damping matrix (critically damped and
        repeated poles included). ``auto`` (default): ``state_space`` for general
        (non-proportional) damping, else ``modal``. With all the modes (a dense system) both
        are exact for a force linear between samples; for a truncated basis (a sparse
        model) the damping coupling to the modes left out is neglected and their static
        response added.
    base_acceleration : table, optional
        The support's acceleration y''(t) [m/s^2]: ``{ time = [...], value = [...] }`` or
        ``{ csv = "ground.csv", column = "value" }``, linear between its points; the
        support starts at rest at y = 0. The springs and dampers to ground carry it, M x'' +
        C x' + K x = K r y + C r y' (Chopra, *Dynamics of Structures*, 4th ed., section 9.4),
        solved in the motion relative to the support, M z'' + C z' + K z = -M r y'', z = x - r
        y (exact for y'' linear between samples; y and y' are its exact integrals).
        ``displacement`` and ``velocity`` are then absolute, ``relative_displacement`` and
        ``relative_velocity`` relative; ``initial_displacement`` and ``initial_velocity``
        are x(0) and x'(0).
    base_influence : list, optional
        r_j, each DOF's motion per unit support motion (default 1 for every DOF).

    Returns
    -------
    TimeResponse
        ``time``, ``displacement`` and ``velocity`` (one list per output DOF), ``poles``.

    Examples
    --------
    >>> from aerovib.mdof import MDOF
    >>> s = MDOF(mass_matrix=[[1.0]], stiffness_matrix=[[1.0]])
    >>> step = [{"dof": 0, "time": [0, 1], "value": [1, 1]}]
    >>> r = time_response(s, force=step, duration=3.141592653589793, points=3)
    >>> (np.round(r.displacement[0], 9) + 0.0).tolist()  # 1 - cos t
    [0.0, 1.0, 2.0]
    """
    n = system.dof
    forces = force or []
    histories = []
    for i, entry in enumerate(forces):
        try:
            histories.append(_history(entry))
        except ModelError as error:
            raise error.within(f"force[{i}]") from None
    x0 = _per_dof(initial_displacement, n)
    v0 = _per_dof(initial_velocity, n)
    outputs = dof_indices(output, n, "output")
    base_history = None
    if base_acceleration is not None:
        try:
            base_history = _history(base_acceleration)
        except ModelError as error:
            raise error.within("base_acceleration") from None
    if duration is None:
        tables = histories + ([base_history] if base_history is not None else [])
        end = max((float(h[0][-1]) for h in tables), default=0.0)
        duration = end if end > 0 else _default_duration(system)
    t = np.linspace(0.0, duration, points)
    dt = float(t[1] - t[0])

    ground = None
    if base_history is not None:
        times, values = base_history
        influence = np.ones(n) if base_influence is None else base_influence
        ground_a = np.interp(t, times, values)
        inertia = np.asarray(system.M @ influence, dtype=float)
        ground = (influence, ground_a, *support_motion(ground_a, dt))
    forced_dofs = {e["dof"] for e in forces}
    if ground is not None:
        forced_dofs |= set(np.flatnonzero(inertia).tolist())
    forced = np.array(sorted(forced_dofs), dtype=int)
    load = np.zeros((forced.size, t.size))
    for entry, (times, values) in zip(forces, histories, strict=True):
        load[np.searchsorted(forced, entry["dof"])] += np.interp(t, times, values)
    if ground is not None:  # the effective load -M r y'' of the relative motion
        load -= inertia[forced, None] * ground_a[None, :]

    x, v, poles, count, correct, coupled = _superpose(
        system, forced, load, dt, x0, v0, outputs, _time_modes(system, modes), method
    )
    relative = {}
    if ground is not None:
        influence, ground_a, y, yd = ground
        relative = {
            "relative_displacement": x,
            "relative_velocity": v,
            "base_displacement": y,
            "base_velocity": yd,
            "base_acceleration": ground_a,
        }
        x = x + influence[outputs, None] * y[None, :]
        v = v + influence[outputs, None] * yd[None, :]
    return TimeResponse(
        **relative,
        method="state_space" if coupled else "modal",
        modes=count,
        residual=correct,
        output=outputs,
        time=t,
        displacement=x,
        velocity=v,
        forced=forced,
        force=load,
        peak_displacement=_peaks(x),
        poles=poles,
    )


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

    is similar (by x = Phi q) to A = [[0, I], [-M^-1 K, -M^-1 C]] when every mode is kept, and
    is discretized exactly for a force linear between samples
    (:func:`aerovib.numerics.discretize.state_space_response`).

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
        The eigenvalues of the state matrix (see :class:`TimeResponse`).
    """
    from .statespace import state_matrices

    m = frequencies.size
    damping = system.C
    modal_damping = np.zeros((m, m)) if damping is None else shapes.T @ np.asarray(damping @ shapes)
    a = state_matrices(np.eye(m), modal_damping, np.diag(frequencies**2)).A
    decoupled = block_diagonalize(a)
    b = np.vstack([np.zeros((m, forced.size)), shapes[forced].T])
    rows = shapes[outputs]
    c = scipy.linalg.block_diag(rows, rows)
    mass = system.M
    z0 = np.concatenate([shapes.T @ (mass @ x0), shapes.T @ (mass @ v0)])
    given = forced.size > 0
    y = state_space_response(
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


def _peaks(x: np.ndarray) -> np.ndarray:
    return np.max(np.abs(x), axis=1) if x.shape[1] else np.zeros(x.shape[0])


# -- pulses, records and periodic forces (as the sdof ``forcing`` analysis) ---------------------


@dataclass(frozen=True)
class ForcedResponse(Result):
    """Response to a pulse, a record or a periodic force (mdof ``forcing``).

    The force is f(t) = b F(t): the signal F(t) times the distribution b over the DOFs.
    """

    excitation: str = value("", "the force signal")
    method: str = value("", "modal or state_space (as time_response); periodic: the FRF's")
    modes: int | None = value("", "modes superposed")
    output: np.ndarray = value("", "the DOFs reported, one row each", table=False)
    distribution: np.ndarray = value("", "b: the force at each DOF per unit signal", table=False)
    time: np.ndarray = value("s", "sample times")
    force: np.ndarray = value("N", "the signal F(t) at the samples")
    displacement: np.ndarray = value("m", "x_j(t), one list per output DOF")
    velocity: np.ndarray = value("m/s", "x_j'(t), one list per output DOF")
    peak_displacement: np.ndarray = value(
        "m", "the largest |x_j| (signed), read between samples, per output DOF"
    )
    peak_time: np.ndarray = value("s", "when each peak occurs", table=False)
    period: float | None = value("s", "periodic force: its period (the response is steady)")
    harmonics: np.ndarray | None = value("", "periodic: the harmonics kept", table=False)
    response_amplitudes: np.ndarray | None = value(
        "m", "periodic: |X_jn| per output DOF and harmonic", table=False
    )
    response_synthesis_error: float | None = value(
        "", "periodic: RMS error of the truncated response series / its RMS (Parseval), worst DOF"
    )
    frf_error_estimate: float | None = value(
        "", "periodic: the FRF's bound on its error relative to |H| at the harmonics"
    )

    def summary(self) -> list[tuple[str, str, str]]:
        return super().summary() + _peak_rows(self.output, np.abs(self.peak_displacement))

    def plot(self, ax: Any = None) -> Any:
        """x_j(t) of the output DOFs (the first ten)."""
        return _plot_histories(ax, self.time, self.displacement, self.output, self.excitation)


def _forcing_problems(system: MDOF, settings: Mapping[str, Any]) -> list[Problem]:
    """A DOF in range or a distribution with one value per DOF; initial values one per DOF;
    outputs in range; a method the damping allows."""
    n, problems = system.dof, []
    if settings["dof"] >= n:
        problems.append(Problem("dof", _out_of_range(settings["dof"], n)))
    problems += _per_dof_problems(
        settings, n, "distribution", "initial_displacement", "initial_velocity"
    )
    periodic = "periodic" in settings["force"]
    for key in ("initial_displacement", "initial_velocity"):
        if periodic and settings[key] is not None:
            problems.append(Problem(key, "is not used with a periodic force (steady state)"))
    _selected(settings["output"], n, "output", problems)
    if settings["method"] == "modal" and system.damping_kind == "general":
        problems.append(Problem("method", _MODAL_NEEDS_PROPORTIONAL + "'state_space' (or 'auto')"))
    return problems


def _time_scale(system: MDOF) -> float:
    """A fiftieth of the period of the tenth mode (the highest, for fewer): the default step."""
    wr, _, _, _ = _undamped_basis(system, min(system.dof, 10))
    elastic = wr[~_rigid(wr)]
    return 2 * math.pi / float(elastic.max()) / 50 if elastic.size else 1.0


@analysis(check=_forcing_problems)
def forced_response(
    system: MDOF,
    *,
    force: signal("force", rotational="torque"),
    dof: Annotated[int, Field(ge=0)] = 0,
    distribution: dof_values("number") = None,
    duration: quantity("time", "positive") | None = None,
    time_step: quantity("time", "positive") | None = None,
    initial_displacement: dof_values("displacement") = None,
    initial_velocity: dof_values("velocity") = None,
    output: DofSelection = "all",
    modes: Count | None = None,
    method: Literal["auto", "modal", "state_space"] = "auto",
) -> ForcedResponse:
    """Response to a pulse, a table, a CSV record or a periodic force, by modal superposition.

    Parameters
    ----------
    system : MDOF
    force : table
        As the sdof ``forcing`` analysis: ``{ pulse = "half_sine", amplitude = F0,
        duration = t_d }`` (rectangular, half_sine, triangular, sawtooth, ramp), ``{ table =
        { time = [...], value = [...] } }``, ``{ file = "force.csv" }`` or ``{ periodic =
        { wave = "square", amplitude = F0, period = tau } }`` (or a tabulated period).
    dof : int
        The DOF the force acts on (default 0), unless ``distribution`` is given.
    distribution : list, optional
        b_j, the force on each DOF per unit signal: f(t) = b F(t).
    duration : float or str [s], optional
        Default: the force's span plus ten periods of the lowest mode (two periods of a
        periodic force).
    time_step : float or str [s], optional
        Default: a fiftieth of the tenth mode's period, made to divide the pulse (its
        corners are samples; at least 2000 steps across a half-sine), or the period.
    initial_displacement, initial_velocity : list, optional
        x(0), x'(0) at the start of the force, one per DOF (not with a periodic force).
    output : int, list of int or "all"
    modes : int, optional
        As ``time_response``.
    method : {"auto", "modal", "state_space"}
        As ``time_response``.

    Returns
    -------
    ForcedResponse
        ``time``, ``force``, ``displacement``, ``velocity``, ``peak_displacement``; periodic:
        ``period``, ``harmonics``, ``response_amplitudes``, ``response_synthesis_error``.

    Notes
    -----
    Transient: the modal equations discretized exactly for the force linear between
    samples (:func:`time_response`); the pulse's corners are samples, so a polyline pulse is
    exact, and a jump at its end is the response to a constant force from that sample on,
    added (linearity). Periodic: x(t) = Re sum_n H(n w) b C_n e^{i n w t} with the force's
    Fourier coefficients C_n (:mod:`aerovib.sdof.periodic`), H from :func:`frequency_response`
    (so to its error bound), harmonics kept until the response's tail is below the force's
    ``tolerance`` (Parseval, at every output DOF).
    """
    n = system.dof
    outputs = dof_indices(output, n, "output")
    b = distribution
    if b is None:
        b = np.zeros(n)
        b[dof] = 1.0
    unit = "N"
    if "periodic" in force:
        return _periodic_forcing(system, force["periodic"], b, outputs, duration, time_step)
    exc = excitation(force, unit)
    wanted = time_step or _time_scale(system)
    dt = aligned_time_step(exc, wanted, smooth_floor=time_step is None)
    end = duration if duration is not None else exc.end + _default_duration(system)
    n_force = math.ceil((exc.end - exc.start) / dt - 1e-9)
    n_total = max(math.ceil((end - exc.start) / dt - 1e-9), n_force)
    _size_problems_raise(outputs.size, n_total + 1)
    t = exc.start + dt * np.arange(n_total + 1)
    t[n_force] = exc.end
    signal_values = np.empty(t.size)
    signal_values[: n_force + 1] = exc.function(t[: n_force + 1])
    jump = exc.after - signal_values[n_force]
    signal_values[n_force + 1 :] = exc.after
    forced = np.flatnonzero(b)
    count = _time_modes(system, modes)
    x0, v0 = _per_dof(initial_displacement, n), _per_dof(initial_velocity, n)
    # the polyline through the samples, holding the end value; then the jump to `after`
    held = signal_values.copy()
    held[n_force + 1 :] = signal_values[n_force]
    x, v, _, kept, _, coupled = _superpose(
        system, forced, b[forced, None] * held[None, :], dt, x0, v0, outputs, count, method
    )
    if jump != 0 and n_total > n_force:
        steps = n_total - n_force + 1
        step_load = np.full((forced.size, steps), jump) * b[forced, None]
        xs, vs, *_ = _superpose(
            system, forced, step_load, dt, np.zeros(n), np.zeros(n), outputs, count, method
        )
        # the jump at t_e: the response from rest to a constant load from that sample on
        x[:, n_force:] += xs
        v[:, n_force:] += vs
    tp, xp = peak(x, v, dt, t0=t[0]) if t.size > 1 else (t[:1], x[:, 0])
    return ForcedResponse(
        excitation=exc.label,
        method="state_space" if coupled else "modal",
        modes=kept,
        output=outputs,
        distribution=b,
        time=t,
        force=signal_values,
        displacement=x,
        velocity=v,
        peak_displacement=np.atleast_1d(xp),
        peak_time=np.atleast_1d(tp),
    )


def _size_problems_raise(rows: int, points: int) -> None:
    problems = _size_problems(rows, points)
    if problems:
        raise ModelError(problems[0])


def _periodic_forcing(
    system: MDOF,
    spec: Mapping[str, Any],
    b: np.ndarray,
    outputs: np.ndarray,
    duration: float | None,
    time_step: float | None,
) -> ForcedResponse:
    """The periodic steady state by harmonics through the FRF (see :func:`forced_response`)."""
    full, label, force_of = periodic_force(spec)
    period = full.period
    forced = np.flatnonzero(b)
    method = "auto"  # to the FRF's tolerance: direct solves above the modes kept
    top = full.coefficients.size - 1
    count = spec["harmonics"] or min(256, top)
    while True:  # harmonics doubled until those above half of them are below the tolerance
        series = full.truncated(count)
        found = receptance_estimated(system, series.frequencies_rad_s, forced, outputs, method)
        with np.errstate(invalid="ignore"):
            h = found.values @ b[forced]  # (harmonic, output): H b
        if not np.all(np.isfinite(h[np.abs(series.coefficients) > 0])):
            raise AnalysisError(
                "a harmonic of the force is at an undamped natural frequency: the response "
                "grows without bound and there is no steady state"
            )
        response = h.T * series.coefficients[None, :]  # (output, harmonic)
        if spec["harmonics"] or count >= top:
            break
        half = [periodic_steady_state_of(series, row, count // 2) for row in response]
        if max(x.response_error for x in half) <= spec["tolerance"]:
            break
        count = min(4 * count, top)
    steady = [
        periodic_steady_state_of(series, row, spec["harmonics"], spec["tolerance"])
        for row in response
    ]
    keep = max(x.series.harmonics.size for x in steady) - 1
    steady = [periodic_steady_state_of(series, row, keep) for row in response]
    wanted = time_step or min(period / 200, _time_scale(system))
    per_period = math.ceil(period / wanted - 1e-9)
    dt = period / per_period
    end = duration or 2 * period
    steps = math.ceil(end / dt - 1e-9) + 1
    _size_problems_raise(outputs.size, steps)
    t = np.arange(steps) * dt
    sampled = [s.sampled(per_period, t.size) for s in steady]
    x = np.array([a for a, _ in sampled]).reshape(outputs.size, t.size)
    v = np.array([c for _, c in sampled]).reshape(outputs.size, t.size)
    tp, xp = peak(x, v, dt)
    error = found.error[: keep + 1] @ np.abs(b[forced])
    worst = _worst_relative(error, h[: keep + 1])
    return ForcedResponse(
        excitation=label,
        method=found.method,
        modes=found.modes,
        output=outputs,
        distribution=b,
        time=t,
        force=force_of(t),
        displacement=x,
        velocity=v,
        peak_displacement=np.atleast_1d(xp),
        peak_time=np.atleast_1d(tp),
        period=period,
        harmonics=steady[0].series.harmonics,
        response_amplitudes=np.array([s.amplitudes for s in steady]),
        response_synthesis_error=max(s.response_error for s in steady),
        frf_error_estimate=worst if math.isfinite(worst) else None,
    )
