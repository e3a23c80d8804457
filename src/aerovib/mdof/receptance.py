"""The receptance H(w) = (K - w^2 M + i w C)^-1 of an mdof system between chosen DOFs: by a
direct solve per frequency or by modal superposition with the residual of the truncated modes,
and the bound on the truncation error (Ewins, *Modal Testing*, 2nd ed., sections 2.3-2.4)."""

from __future__ import annotations

from typing import Any, Literal, NamedTuple

import numpy as np
import scipy.linalg
import scipy.sparse
import scipy.sparse.linalg

from ..errors import AnalysisError, ModelError, Problem
from .basis import (
    MODAL_MAX,
    ModalBasis,
    _dense,
    _dynamic_stiffness,
    _factorize,
    _operator,
    _projected_solutions,
    _solver,
    _spd_solver,
    modal_basis,
    residual_flexibility,
)
from .system import MDOF

__all__ = [
    "Receptance",
    "receptance",
    "receptance_direct",
    "receptance_estimated",
    "receptance_modal",
    "truncation_bound",
]


DIRECT_LIMIT = 50
"""``method = "auto"``: a damped dense system of at most this many DOFs is solved directly."""


_CHUNK = 1 << 21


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


def _worst_relative(error: np.ndarray, h: np.ndarray) -> float:
    """The largest error / |h| (0 where the error is 0, also where h is 0 there): the
    relative error estimate of a response; inf where h vanishes and the error does not."""
    with np.errstate(invalid="ignore", divide="ignore"):
        ratio = np.where(error == 0, 0.0, error / np.abs(h))
    return float(np.nanmax(ratio)) if ratio.size else 0.0
