r"""The positive roots q of det(A - q B) = 0, one routine for every static aeroelastic problem.

Divergence is det(K - q A0) = 0; control reversal a root of a bordered pencil (the output
row appended to K, the control column to A0); the divergence found by the flutter solver the
same pencil on Q(0). The roots are the real positive eigenvalues mu = 1/q of A^-1 B (A
nonsingular; B may be singular: coordinates without aerodynamic stiffness), dense by QZ or,
for a large sparse pencil, ARPACK on a sparse LU of A; the lowest are then refined by
Newton's method on the pencil.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import scipy.linalg
import scipy.sparse as sp
import scipy.sparse.linalg as spla

__all__ = ["DENSE", "REFINED", "positive_roots", "solve_stack"]

DENSE = 400
"""Pencils up to this many rows are solved dense; larger (fine meshes) sparse."""

REFINED = 8
"""The lowest roots of a pencil refined by Newton's method."""


def positive_roots(a: Any, b: Any, tolerance: float = 1e-12) -> tuple[np.ndarray, np.ndarray]:
    """q > 0 with det(a - q b) = 0, ascending, with their vectors: the real positive
    eigenvalues mu = 1/q of a^-1 b (a nonsingular; b may be singular), the lowest
    :data:`REFINED` of them refined by Newton's method (:func:`_refine_root`)."""
    n = a.shape[0]
    if sp.issparse(a) and n > DENSE:
        lu = spla.splu(sp.csc_array(a))
        op = spla.LinearOperator((n, n), matvec=lambda x: lu.solve(b @ x), dtype=float)
        mu, vec = spla.eigs(op, k=min(8, n - 2), which="LR")
    else:
        dense = [m.toarray() if sp.issparse(m) else np.asarray(m, dtype=float) for m in (a, b)]
        mu, vec = scipy.linalg.eig(dense[1], dense[0])
        if not sp.issparse(a):  # Newton on the sparse matrices where there are some
            a, b = dense
    ok = np.isfinite(mu) & (np.abs(mu.imag) <= tolerance * np.abs(mu)) & (mu.real > 0)
    q = 1.0 / mu.real[ok]
    order = np.argsort(q)
    q, vec = q[order], vec[:, ok][:, order].real
    for j in range(min(REFINED, q.size)):
        q[j], vec[:, j] = _refine_root(a, b, q[j], vec[:, j])
    order = np.argsort(q)
    return q[order], vec[:, order]


def _refine_root(a: Any, b: Any, q: float, x: np.ndarray) -> tuple[float, np.ndarray]:
    """A simple real root q of det(a - q b) = 0 and its vector x, refined by Newton's method
    on (a - q b) x = 0, c.x = 1 (c = x_0 / |x_0|^2): the bordered system
    [[a - q b, -b x], [c^T, 0]] [dx, dq] = [-(a - q b) x, 0] (Ruhe, SIAM J. Numer. Anal.
    10(4), 1973, section 3). Both the QZ and the ARPACK eigenvalues of the stiff wing pencils
    (K spanning many decades) carry round-off of ~1e-8; two or three steps take q to ~1e-14,
    whichever path found it. Returns the input when a step does not shrink the residual."""
    sparse = sp.issparse(a)
    x = x / np.linalg.norm(x)
    c = x.copy()

    def residual(qq: float, xx: np.ndarray) -> np.ndarray:
        return a @ xx - qq * (b @ xx)

    r = residual(q, x)
    for _ in range(4):
        bx = b @ x
        if sparse:
            mat = sp.block_array(
                [
                    [sp.csc_array(a - q * b), sp.csc_array(-bx[:, None])],
                    [sp.csc_array(c[None, :]), None],
                ],
                format="csc",
            )
            try:
                step = spla.splu(mat).solve(np.append(-r, 0.0))
            except RuntimeError:
                break
        else:
            mat = np.block([[a - q * b, -bx[:, None]], [c[None, :], np.zeros((1, 1))]])
            try:
                step = np.linalg.solve(mat, np.append(-r, 0.0))
            except np.linalg.LinAlgError:
                break
        x_new, q_new = x + step[:-1], q + step[-1]
        r_new = residual(q_new, x_new)
        if not np.linalg.norm(r_new) < np.linalg.norm(r):
            break
        x, q, r = x_new, q_new, r_new
        if abs(step[-1]) <= 1e-15 * abs(q):
            break
    return float(q), x / np.linalg.norm(x)


def solve_stack(stack: np.ndarray, rhs: np.ndarray) -> np.ndarray:
    """Stacked solves stack_i x_i = rhs_i, with NaN where a matrix is singular (at a root q)."""
    try:
        return np.linalg.solve(stack, rhs[..., None])[..., 0]
    except np.linalg.LinAlgError:
        out = np.full(rhs.shape, np.nan)
        for i in range(stack.shape[0]):
            try:
                out[i] = np.linalg.solve(stack[i], rhs[i])
            except np.linalg.LinAlgError:
                pass
        return out
