r"""Exact discretization of coupled first-order systems z' = A z + B u, for any real A.

A is any real matrix, such as the state form of M x'' + C x' + K x = f under general
(non-proportional) damping. The hold of :mod:`aerovib.numerics.discretize` and its Van Loan
blocks apply to A itself, but a 2n x 2n recurrence costs O(n^2) per step. Instead A is split
into small uncoupled blocks by a well-conditioned similarity, A = V diag(T_1, ..., T_p) V^{-1}
(Bavely & Stewart, *SIAM J. Numer. Anal.* 16, 1979; Golub & Van Loan, *Matrix Computations*,
4th ed., section 7.6.3, block diagonalization). Where every eigenvalue is well conditioned, V
is A's eigenvectors (a complex pair as the real and imaginary parts of its own). Otherwise
the real Schur form T = Q^T A Q (quasi-triangular: 1 x 1 blocks for real eigenvalues, 2 x 2
for complex pairs) is decoupled block by block, solving the Sylvester equation T_11 X - X
T_22 = -T_12 for the next diagonal block against the rest; when ||X|| exceeds a bound
(eigenvalues that nearly or exactly coincide: a critically damped mode, a repeated or
defective eigenvalue), the nearest eigenvalue of the rest is moved next to the block by a
Schur reordering (LAPACK ``dtrexc``) and joins it.
So each block is a complex pair (a mode), a real pole, or a cluster of close poles; V stays
well conditioned (||X|| <= 100), and nothing is ever divided by a difference of nearly equal
eigenvalues. Each block T_i is discretized exactly with its own Van Loan exponential. A complex
pair runs as one complex first-order filter in its eigenvector basis, with its pole e^{lambda
dt} in closed form: exact however small omega dt (a second-order filter's coefficient 2 r
cos(omega dt) keeps omega only to eps / (omega dt)^2, 1e-9 after 1e5 steps of a slow mode). A
nearly real pair (ill-conditioned eigenvectors) and a cluster are solved by back substitution
over their 1 x 1 and 2 x 2 diagonal parts (e^{T_i dt} is block upper triangular like T_i), each
a first- or second-order IIR filter: a Jordan block (t e^{lambda t}) is a cascade of two
first-order filters, exact to round-off. Cost: O(n^3) once, then O(n) per step for the states
and one matrix product for the outputs.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
import scipy.fft
import scipy.linalg
from numpy.typing import ArrayLike

from ..errors import ModelError, Problem
from .discretize import Hold
from .threads import one_blas_thread

__all__ = [
    "BLOCK_BOUND",
    "PAIR_CONDITION",
    "Decoupling",
    "block_diagonalize",
    "state_space_convolution",
    "state_space_response",
]


BLOCK_BOUND = 100.0
"""Largest ||X||_F of a decoupling step before the nearest eigenvalue joins the block."""

_ROWS = 64
"""Block states gathered before one output matrix product."""


class Decoupling(NamedTuple):
    """A = V T V^{-1} with T block diagonal and each block quasi-upper-triangular.

    ``blocks`` lists (first row, size) of the diagonal blocks of T; ``vectors`` is V and
    ``inverse`` V^{-1}.
    """

    schur: np.ndarray
    vectors: np.ndarray
    inverse: np.ndarray
    blocks: tuple[tuple[int, int], ...]

    @property
    def poles(self) -> np.ndarray:
        """The eigenvalues of A, block by block (complex pairs as computed by the Schur form)."""
        t = self.schur
        return np.concatenate(
            [np.linalg.eigvals(t[p : p + s, p : p + s]) for p, s in self.blocks] or [np.zeros(0)]
        ).astype(complex)


def _parts(t: np.ndarray, start: int = 0, stop: int | None = None) -> list[tuple[int, int]]:
    """(first row, size) of the 1 x 1 and 2 x 2 diagonal blocks of a quasi-triangular T."""
    stop = t.shape[0] if stop is None else stop
    parts, p = [], start
    while p < stop:
        size = 2 if p + 1 < stop and t[p + 1, p] != 0.0 else 1
        parts.append((p, size))
        p += size
    return parts


def _part_eigenvalues(t: np.ndarray, p: int, size: int) -> np.ndarray:
    return np.linalg.eigvals(t[p : p + size, p : p + size])


def block_diagonalize(a: ArrayLike, bound: float = BLOCK_BOUND) -> Decoupling:
    r"""A well-conditioned block diagonalization A = V T V^{-1} (Bavely & Stewart, 1979).

    When every eigenvalue of A is well conditioned (distinct poles, the usual case), V is
    made of A's eigenvectors: a real pole is a 1 x 1 block and a complex pair the real 2 x 2
    block on the real and imaginary parts of its eigenvector (LAPACK ``dgeev``). It is taken
    when each block's columns V_i and rows W_i of V^{-1} have ||V_i||_F ||W_i||_F <=
    ``bound``; that is cheaper than the route below, and as accurate or more (a 40-DOF chain
    in the plain state [x; x']: 2.5e-12 of the peak against 1.0e-10).

    Otherwise the real Schur form is decoupled one diagonal block at a time by the Sylvester
    equation T_11 X - X T_22 = -T_12 (LAPACK ``dtrsyl``), V <- V [[I, X], [0, I]]. When
    ||X||_F > ``bound`` the eigenvalue of the rest nearest to the block's is moved next to it
    (``dtrexc``) and joins it, so that close or coincident eigenvalues (a defective
    eigenvalue: a critically damped mode) share one block instead of an ill-conditioned V
    (Golub & Van Loan, *Matrix Computations*, 4th ed., section 7.6.3).

    Parameters
    ----------
    a : array_like, shape (m, m)
        A real square matrix.
    bound : float
        The largest ||X||_F accepted (and ||V_i||_F ||W_i||_F of an eigenvector block); the
        condition number of V grows with it.

    Returns
    -------
    Decoupling
        T (block diagonal), V, V^{-1} and the blocks.

    Examples
    --------
    A Jordan block stays one block; two distinct eigenvalues split:

    >>> block_diagonalize([[-1.0, 1.0], [0.0, -1.0]]).blocks
    ((0, 2),)
    >>> block_diagonalize([[-1.0, 1.0], [0.0, -3.0]]).blocks
    ((0, 1), (1, 1))
    """
    a = np.asarray(a, dtype=float)
    if a.ndim != 2 or a.shape[0] != a.shape[1] or not np.all(np.isfinite(a)):
        raise ModelError(Problem("a", f"must be a finite square matrix (got shape {a.shape})"))
    # one BLAS thread: the QR sweeps gain little from threads and lose badly on a busy machine
    with one_blas_thread():
        found = _eigenvector_basis(a, bound)
        return found if found is not None else _block_diagonalize(a, bound)


def _eigenvector_basis(a: np.ndarray, bound: float) -> Decoupling | None:
    """A = V T V^{-1} from A's eigenvectors, or None when a block's are ill-conditioned.

    Each real eigenvalue is a 1 x 1 block; each complex pair lambda = alpha + i beta with
    eigenvector x = x_r + i x_i is the 2 x 2 block [[alpha, beta], [-beta, alpha]] on the
    columns [x_r, x_i] (A x_r = alpha x_r - beta x_i, A x_i = beta x_r + alpha x_i), x
    turned in phase so that x_r is orthogonal to x_i. A block whose columns V_i and rows
    W_i of V^{-1} have ||V_i||_F ||W_i||_F > ``bound`` (an eigenvalue condition number:
    close or defective eigenvalues, a nearly real pair) sends the whole matrix to the Schur
    route, whose blocks join such eigenvalues. Where every block passes, the two routes give
    the same decoupling up to a basis within each block, and LAPACK's ``dgeev`` costs about
    two thirds of the Schur form and its Sylvester sweeps (benchmarks/bench_mdof_transient.py).
    """
    lam, x = scipy.linalg.eig(a, check_finite=False)
    if not np.all(np.isfinite(lam)):
        return None
    n = a.shape[0]
    t, v = np.zeros((n, n)), np.empty((n, n))
    blocks, i = [], 0
    while i < n:  # LAPACK gives a conjugate pair side by side, its upper member first
        if lam[i].imag == 0.0:
            v[:, i], t[i, i] = x[:, i].real, lam[i].real
            blocks.append((i, 1))
            i += 1
            continue
        if i + 1 == n or lam[i + 1] != lam[i].conjugate() or lam[i].imag < 0:
            return None
        z = x[:, i] * np.exp(-0.5j * np.angle(x[:, i] @ x[:, i]))  # z^T z real: Re z _|_ Im z
        v[:, i], v[:, i + 1] = z.real, z.imag
        t[i, i] = t[i + 1, i + 1] = lam[i].real
        t[i, i + 1], t[i + 1, i] = lam[i].imag, -lam[i].imag
        blocks.append((i, 2))
        i += 2
    try:
        inverse = np.linalg.inv(v)
    except np.linalg.LinAlgError:  # exactly singular: a defective eigenvalue
        return None
    if not np.all(np.isfinite(inverse)):
        return None
    starts = np.array([p for p, _ in blocks])
    with np.errstate(over="ignore"):  # an overflow is an ill-conditioned block: refused
        columns = np.add.reduceat(np.sum(v * v, axis=0), starts)
        rows = np.add.reduceat(np.sum(inverse * inverse, axis=1), starts)
        if not np.max(columns * rows) <= bound * bound:
            return None
    return Decoupling(t, v, inverse, tuple(blocks))


def _block_diagonalize(a: np.ndarray, bound: float) -> Decoupling:
    from scipy.linalg.lapack import dtrexc, dtrsyl

    n = a.shape[0]
    t, v = scipy.linalg.schur(a, output="real")
    t, v = np.asfortranarray(t), np.asfortranarray(v)
    blocks = []
    p = 0
    while p < n:
        size = _parts(t, p, n)[0][1]
        x = None
        while p + size < n:
            c = -t[p : p + size, p + size :]
            head, tail = t[p : p + size, p : p + size], t[p + size :, p + size :]
            x, scale, info = dtrsyl(head, tail, c, isgn=-1)  # head X - X tail = scale c
            if info == 0 and scale > 0:
                x = x / scale
                if np.all(np.isfinite(x)) and np.linalg.norm(x) <= bound:
                    break
            # the part of the rest nearest (in eigenvalue) to the block joins it
            own = _part_eigenvalues(t, p, size)
            rest = _parts(t, p + size, n)
            gaps = [np.min(np.abs(_part_eigenvalues(t, j, s)[:, None] - own)) for j, s in rest]
            j, s = rest[int(np.argmin(gaps))]
            if j > p + size:
                moved_t, moved_v, info = dtrexc(t, v, j + 1, p + size + 1)
                if info == 0:
                    t, v = np.asfortranarray(moved_t), np.asfortranarray(moved_v)
                else:  # too close to swap: take everything up to that part into the block
                    s = j + s - (p + size)
            size = _block_end(t, p + size + s, n) - p
            x = None
        if p + size < n and x is not None:
            v[:, p + size :] += v[:, p : p + size] @ x
            t[p : p + size, p + size :] = 0.0
        blocks.append((p, size))
        p += size
    inverse = scipy.linalg.lu_solve(scipy.linalg.lu_factor(v), np.eye(n))
    return Decoupling(np.ascontiguousarray(t), np.ascontiguousarray(v), inverse, tuple(blocks))


def _block_end(t: np.ndarray, end: int, n: int) -> int:
    """``end``, moved past the second row of a 2 x 2 part if it falls inside one."""
    return end + 1 if 0 < end < n and t[end, end - 1] != 0.0 else end


def _cascade(phi: np.ndarray, e: np.ndarray, xi0: np.ndarray, parts: list[tuple[int, int]]):
    """xi_{k+1} = phi xi_k + e_k from xi_0, phi block upper triangular over ``parts``.

    Back substitution from the last part: each part is a first- or second-order IIR filter
    driven by its own input and the parts below it, which are already known. The initial
    state enters as the input one step before the first sample (xi_{-1} = 0).
    """
    import scipy.signal

    s, n = e.shape
    xi = np.empty((s, n))
    for q, size in reversed(parts):
        rows, below = slice(q, q + size), slice(q + size, s)
        f = e[rows] if q + size == s else e[rows] + phi[rows, below] @ xi[below]
        g = np.empty((size, n))
        g[:, 0] = xi0[rows]
        g[:, 1:] = f[:, :-1]
        if size == 1:
            xi[q] = scipy.signal.lfilter([1.0], [1.0, -phi[q, q]], g[0])
            continue
        # (I - phi z^-1)^-1 = adj(I - phi z^-1) / det(I - phi z^-1)
        (p11, p12), (p21, p22) = phi[rows, rows]
        h = g.copy()
        h[0, 1:] += p12 * g[1, :-1] - p22 * g[0, :-1]
        h[1, 1:] += p21 * g[0, :-1] - p11 * g[1, :-1]
        den = [1.0, -(p11 + p22), p11 * p22 - p12 * p21]
        xi[rows] = scipy.signal.lfilter([1.0], den, h, axis=-1)
    return xi


def _discretize_blocks(
    t: np.ndarray, starts: list[int], s: int, dt: float, hold: Hold
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Phi, Q and R of the s x s diagonal blocks of t starting at ``starts``, each (len, s, s).

    One batched Van Loan exponential [[T_i dt, I, 0], [0, 0, I], [0, 0, 0]]; in time units of
    dt (input dt B u): y_{k+1} = Phi y_k + P v_k + Q v_{k+1}, and xi = y - Q v obeys
    xi_{k+1} = Phi xi_k + R v_k with R = Phi Q + P.
    """
    aug = np.zeros((len(starts), 3 * s, 3 * s))
    for i, p in enumerate(starts):
        aug[i, :s, :s] = t[p : p + s, p : p + s] * dt
    aug[:, :s, s : 2 * s] = np.eye(s)
    aug[:, s : 2 * s, 2 * s :] = np.eye(s)
    with one_blas_thread():
        e = scipy.linalg.expm(aug)
    phis, g0, g1 = e[:, :s, :s], e[:, :s, s : 2 * s], e[:, :s, 2 * s :]
    p_mat, q_mat = (g0, np.zeros_like(g0)) if hold == "zoh" else (g0 - g1, g1)
    return phis, q_mat, phis @ q_mat + p_mat


def _arguments(
    m: int,
    b: ArrayLike | None,
    force: ArrayLike | None,
    dt: float,
    initial_state: ArrayLike | None,
    output: ArrayLike | None,
    hold: Hold,
    n_steps: int | None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, list[Problem]]:
    """B, u, z0 and C as arrays (the defaults filled in) and what is wrong with the arguments
    of :func:`state_space_response` for m states."""
    problems = []
    if b is None or force is None:
        b, u = np.zeros((m, 0)), np.zeros((0, n_steps if n_steps is not None else 1))
        if n_steps is None or n_steps < 1:
            problems.append(Problem("n_steps", "must be a positive integer when there is no input"))
    else:
        b, u = np.asarray(b, dtype=float), np.asarray(force, dtype=float)
        if b.ndim != 2 or b.shape[0] != m or not np.all(np.isfinite(b)):
            problems.append(Problem("b", f"must be a finite ({m}, inputs) matrix (got {b.shape})"))
        if u.ndim != 2 or u.shape[0] != b.shape[-1] or u.shape[1] < 1:
            problems.append(
                Problem("force", f"must have shape ({b.shape[-1]}, n_steps) (got {u.shape})")
            )
        elif not np.all(np.isfinite(u)):
            problems.append(Problem("force", "must be finite (no NaN or inf)"))
    z0 = np.zeros(m) if initial_state is None else np.asarray(initial_state, dtype=float)
    if z0.shape != (m,) or not np.all(np.isfinite(z0)):
        problems.append(Problem("initial_state", f"must be {m} finite values"))
    c = np.eye(m) if output is None else np.asarray(output, dtype=float)
    if c.ndim != 2 or c.shape[1] != m or not np.all(np.isfinite(c)):
        problems.append(Problem("output", f"must be a finite (outputs, {m}) matrix"))
    if not (isinstance(dt, int | float | np.floating) and np.isfinite(dt) and dt > 0):
        problems.append(Problem("dt", f"must be a positive number (got {dt!r})"))
    if hold not in ("foh", "zoh"):
        problems.append(Problem("hold", f"must be 'foh' or 'zoh' (got {hold!r})"))
    return b, u, z0, c, problems


def state_space_response(
    a: ArrayLike | Decoupling,
    b: ArrayLike | None,
    force: ArrayLike | None,
    dt: float,
    initial_state: ArrayLike | None = None,
    output: ArrayLike | None = None,
    hold: Hold = "foh",
    n_steps: int | None = None,
) -> np.ndarray:
    r"""Outputs y = C z of z' = A z + B u(t) at t_k = k dt, exactly discretized, for any A.

    The input is held between samples as in
    :func:`aerovib.numerics.discretize.modal_response` (``"foh"``: linear, ``"zoh"``:
    constant), and the step is exact for such an input, for every A: defective
    (repeated eigenvalues with one eigenvector: a critically damped mode), singular (rigid
    body), unstable. A is block-diagonalized once (:func:`block_diagonalize`), each block
    discretized with Van Loan's exponential [[T_i dt, I, 0], [0, 0, I], [0, 0, 0]] and run
    as IIR filters (module docstring).

    Parameters
    ----------
    a : array_like, shape (m, m), or Decoupling
        The state matrix A [1/s] (real), or its :func:`block_diagonalize` (to reuse it).
    b : array_like, shape (m, r), optional
        The input matrix B; None: no input.
    force : array_like, shape (r, n_steps), optional
        u(t_k), one row per input.
    dt : float
        Sample interval [s], > 0.
    initial_state : array_like, shape (m,), optional
        z(0); default 0.
    output : array_like, shape (p, m), optional
        C; default the identity (y = z).
    hold : {"foh", "zoh"}
    n_steps : int, optional
        Number of samples when there is no input (default: the force's).

    Returns
    -------
    ndarray, shape (p, n_steps)
        y(t_k).

    Raises
    ------
    ModelError
        Arrays of the wrong shape or not finite, dt <= 0, an unknown hold.

    Examples
    --------
    A critically damped oscillator, x'' + 2 x' + x = 0 from x = 1 (a double pole at -1):
    x = (1 + t) e^{-t}.

    >>> y = state_space_response([[0.0, 1.0], [-1.0, -2.0]], None, None, 0.5, [1.0, 0.0],
    ...                          output=[[1.0, 0.0]], n_steps=5)
    >>> t = 0.5 * np.arange(5)
    >>> bool(np.max(np.abs(y[0] - (1 + t) * np.exp(-t))) < 1e-15)
    True
    """
    dec = a if isinstance(a, Decoupling) else block_diagonalize(a)
    b, u, z0, c, problems = _arguments(
        dec.schur.shape[0], b, force, dt, initial_state, output, hold, n_steps
    )
    if problems:
        raise ModelError(problems)
    dt = float(dt)
    t, steps = dec.schur, u.shape[1]
    cv = c @ dec.vectors
    wb = dec.inverse @ b  # the inputs of the blocks, per unit u
    w0 = dec.inverse @ z0
    y = np.zeros((c.shape[0], steps))
    direct = np.zeros((c.shape[0], u.shape[0]))  # sum over blocks of C V Q W B dt
    by_size: dict[int, list[tuple[int, int]]] = {}
    for p, s in dec.blocks:
        by_size.setdefault(s, []).append((p, s))
    n_in = u.shape[0]
    largest = max(size for _, size in dec.blocks)
    states = np.empty((_ROWS + largest, steps))  # block states gathered for one product
    coefs: list[np.ndarray] = []  # their columns of the output matrix
    used = 0
    for s, group in by_size.items():
        phis, q_mat, r_mat = _discretize_blocks(t, [p for p, _ in group], s, dt, hold)
        for i, (p, _) in enumerate(group):
            rows = slice(p, p + s)
            inp_q = (q_mat[i] @ wb[rows]) * dt
            inp_r = (r_mat[i] @ wb[rows]) * dt
            xi0 = w0[rows] - inp_q @ u[:, 0]
            out = states[used : used + s]
            parts = [(q - p, size) for q, size in _parts(t, p, p + s)]
            basis = _complex_pair(t[rows, rows]) if s == 2 and len(parts) == 1 else None
            if basis is not None:
                eta, to_block = _pair(*basis, dt, inp_r, u, xi0)
                out[:] = eta
                coefs.append(cv[:, rows] @ to_block)
            else:
                if len(parts) == 1:
                    out[:] = _one_part(phis[i], inp_r, u, xi0)
                else:
                    out[:] = _cascade(phis[i], inp_r @ u, xi0, parts)
                coefs.append(cv[:, rows])
            used += s
            direct += cv[:, rows] @ inp_q
            if used >= _ROWS:
                y += np.hstack(coefs) @ states[:used]
                coefs, used = [], 0
    if used:
        y += np.hstack(coefs) @ states[:used]
    if n_in:
        y += direct @ u
    return y


PAIR_CONDITION = 1e3
"""Largest condition number of a complex pair's eigenvectors for its complex filter."""


def _complex_pair(block: np.ndarray) -> tuple[complex, np.ndarray, np.ndarray] | None:
    """lambda, S = [v, conj v] and S^-1 of a real 2 x 2 block with complex eigenvalues, or
    None when they are real or S is ill-conditioned (a nearly real pair)."""
    (a, b), (c, d) = block
    half = 0.5 * (a - d)
    disc = half * half + b * c
    if disc >= 0 or b == 0:
        return None
    omega = math.sqrt(-disc)
    lam = complex(0.5 * (a + d), omega)
    v = np.array([b, complex(-half, omega)])  # (block - lam I) v = 0
    v = v / np.linalg.norm(v)
    basis = np.column_stack([v, v.conj()])
    if np.linalg.cond(basis) > PAIR_CONDITION:
        return None
    return lam, basis, np.linalg.inv(basis)


def _pair(
    lam: complex,
    basis: np.ndarray,
    inverse: np.ndarray,
    dt: float,
    inp: np.ndarray,
    u: np.ndarray,
    xi0: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """A complex pair's xi_{k+1} = Phi xi_k + inp u_k as one complex first-order filter.

    xi = v eta + conj(v eta) = M [Re eta; Im eta] with eta_{k+1} = mu eta_k + (S^-1 inp u_k)_0
    and mu = e^{lambda dt} in closed form: the pole is exact to round-off however small
    omega dt (the second-order filter's coefficient 2 r cos(omega dt) loses it as
    (omega dt)^2), and its rows are returned with M.
    """
    import scipy.signal

    left = inverse[0] @ inp  # (n_in,) complex
    g = np.empty(u.shape[1], dtype=complex)
    if u.shape[0] == 1:  # one input: a complex scalar times it, in one pass
        np.multiply(u[0, :-1], left[0], out=g[1:])
    else:
        g.real[1:] = left.real @ u[:, :-1]
        g.imag[1:] = left.imag @ u[:, :-1]
    g[0] = inverse[0] @ xi0
    mu = np.exp(lam * dt)
    eta = scipy.signal.lfilter([1.0], [1.0, -mu], g)
    v = basis[:, 0]
    to_block = 2.0 * np.column_stack([v.real, -v.imag])
    return eta.view(float).reshape(-1, 2).T, to_block  # rows Re eta, Im eta: a view


def _one_part(phi: np.ndarray, inp: np.ndarray, u: np.ndarray, xi0: np.ndarray):
    """:func:`_cascade` for a single 1 x 1 or 2 x 2 part with e = inp @ u: the filter's input
    is built from u one and two steps late by matrix products."""
    import scipy.signal

    h = np.empty((phi.shape[0], u.shape[1]))
    h[:, 0] = xi0
    h[:, 1:] = inp @ u[:, :-1]
    if phi.shape[0] == 1:
        return scipy.signal.lfilter([1.0], [1.0, -phi[0, 0]], h, axis=-1)
    (p11, p12), (p21, p22) = phi
    adj = np.array([[-p22, p12], [p21, -p11]])  # adj(I - phi z^-1) = I + adj z^-1
    if u.shape[1] > 1:
        h[:, 1] += adj @ xi0
        h[:, 2:] += (adj @ inp) @ u[:, :-2]
    den = [1.0, -(p11 + p22), p11 * p22 - p12 * p21]
    return scipy.signal.lfilter([1.0], den, h, axis=-1)


CONVOLUTION_PRODUCTS = 16
""":func:`state_space_convolution` takes this many outputs x inputs at most (else recurrence)."""

_POWERS = 1 << 21
"""Complex entries of one chunk of pole powers e^{lambda k dt} (32 MB)."""


def state_space_convolution(
    a: ArrayLike | Decoupling,
    b: ArrayLike | None,
    force: ArrayLike | None,
    dt: float,
    initial_state: ArrayLike | None = None,
    output: ArrayLike | None = None,
    hold: Hold = "foh",
    n_steps: int | None = None,
) -> np.ndarray:
    r"""The outputs of :func:`state_space_response`, by the poles' exponentials and Duhamel's sum.

    The same exact discretization (the blocks' Van Loan exponentials, the same hold), evaluated
    for few outputs and inputs without running a filter per block. When every block of the
    decoupling is a simple pole lambda_i (a real one, or a well-conditioned complex pair in its
    eigenvector basis), its discrete state is eta_i(k) = mu_i^k eta_i(0) + sum_{j<k}
    mu_i^{k-1-j} g_i u_j with mu_i^k = e^{lambda_i k dt} in closed form, so that

    .. math::

        y_k = \mathrm{Re} \sum_i c_i \eta_i(0) \mu_i^k
              + \sum_{j<k} H_{k-1-j} u_j + D u_k, \qquad
        H_m = \mathrm{Re} \sum_i c_i g_i^T \mu_i^m :

    the free part and the discrete impulse responses H (one per output and input) are matrix
    products with the pole powers, and the forced part is one convolution per output and input
    (by FFT, ``scipy.fft``), as ``method="duhamel"`` of :func:`modal_response`. The powers come
    from the closed form, not from repeated products, so that the round-off does not grow with
    k. Anything else (a cluster of close poles, a nearly real pair, more than
    :data:`CONVOLUTION_PRODUCTS` outputs x inputs, an argument that
    :func:`state_space_response` refuses) is passed to :func:`state_space_response`.

    Parameters and returns as :func:`state_space_response`.

    Examples
    --------
    A damped oscillator x'' + 0.2 x' + x = 1 from rest, x = 1 - e^{-0.1 t} (cos w t +
    0.1 / w sin w t) with w = sqrt(0.99), at the samples (Rao, 6th ed., section 4.3):

    >>> t = 0.25 * np.arange(41)
    >>> y = state_space_convolution([[0.0, 1.0], [-1.0, -0.2]], [[0.0], [1.0]],
    ...                             np.ones((1, 41)), 0.25, output=[[1.0, 0.0]])
    >>> w = math.sqrt(0.99)
    >>> x = 1 - np.exp(-0.1 * t) * (np.cos(w * t) + 0.1 / w * np.sin(w * t))
    >>> bool(np.max(np.abs(y[0] - x)) < 1e-14)
    True
    """
    dec = a if isinstance(a, Decoupling) else block_diagonalize(a)

    def recurrence() -> np.ndarray:
        return state_space_response(dec, b, force, dt, initial_state, output, hold, n_steps)

    if (b is None or force is None) and not isinstance(n_steps, int | np.integer):
        return recurrence()  # it says what is wrong with n_steps
    bb, u, z0, c, problems = _arguments(
        dec.schur.shape[0], b, force, dt, initial_state, output, hold, n_steps
    )
    fine = not problems and c.shape[0] * u.shape[0] <= CONVOLUTION_PRODUCTS
    t = dec.schur
    pairs = {}
    for p, s in dec.blocks if fine else ():
        basis = _complex_pair(t[p : p + 2, p : p + 2]) if s == 2 else None
        if s == 2 and basis is not None and len(_parts(t, p, p + 2)) == 1:
            pairs[p] = basis
        elif s != 1:
            fine = False
            break
    if not fine:
        return recurrence()
    return _pole_sums(dec, pairs, bb, u, float(dt), z0, c, hold)


def _powers(lam: np.ndarray, count: int) -> np.ndarray:
    """e^{lambda_i j}, j < ``count``, as e^{lambda_i B j_1} e^{lambda_i j_2} (j = B j_1 + j_2).

    Two tables of about sqrt(count) exponentials each and one product per entry: a tenth of
    the time of ``count`` complex exponentials per pole, and as accurate, since either way
    the error is that of rounding lambda j (mpmath: 1.5e-12 against 1.8e-12 relative at j
    = 1e4 and |lambda| = 2).
    """
    step = max(1, math.isqrt(count - 1) + 1)
    fine = np.exp(lam[:, None] * np.arange(step))
    coarse = np.exp(lam[:, None] * (step * np.arange(-(-count // step))))
    return (coarse[:, :, None] * fine[:, None, :]).reshape(lam.size, -1)[:, :count]


def _pole_sums(
    dec: Decoupling,
    pairs: dict[int, tuple[complex, np.ndarray, np.ndarray]],
    b: np.ndarray,
    u: np.ndarray,
    dt: float,
    z0: np.ndarray,
    c: np.ndarray,
    hold: Hold,
) -> np.ndarray:
    """:func:`state_space_convolution` for simple poles (``pairs``: the complex ones' bases)."""
    t, (n_in, steps), n_out = dec.schur, u.shape, c.shape[0]
    cv, wb, w0 = c @ dec.vectors, dec.inverse @ b, dec.inverse @ z0
    exponents, gains, inputs, starts = [], [], [], []
    direct = np.zeros((n_out, n_in))
    for s in (1, 2):
        group = [p for p, size in dec.blocks if size == s]
        if not group:
            continue
        _, q_mat, r_mat = _discretize_blocks(t, group, s, dt, hold)
        for i, p in enumerate(group):
            rows = slice(p, p + s)
            inp_q = (q_mat[i] @ wb[rows]) * dt
            inp_r = (r_mat[i] @ wb[rows]) * dt
            xi0 = w0[rows] - inp_q @ u[:, 0]
            direct += cv[:, rows] @ inp_q
            if s == 1:
                exponents.append(t[p, p] * dt)
                gains.append(cv[:, p])
                inputs.append(inp_r[0])
                starts.append(xi0[0])
            else:
                lam, basis, inverse = pairs[p]
                exponents.append(lam * dt)
                gains.append(2.0 * (cv[:, rows] @ basis[:, 0]))  # xi = 2 Re(v eta)
                inputs.append(inverse[0] @ inp_r)
                starts.append(inverse[0] @ xi0)
    lam = np.array(exponents, dtype=complex)
    gain = np.array(gains, dtype=complex).T  # (outputs, poles)
    rows = np.vstack(
        [
            gain * np.array(starts, dtype=complex),
            (gain[:, None, :] * np.array(inputs, dtype=complex).T[None]).reshape(-1, lam.size),
        ]
    )
    sums = np.empty((rows.shape[0], steps))
    chunk = max(1, min(steps, _POWERS // max(lam.size, 1)))
    powers = _powers(lam, chunk)
    real, imag = np.ascontiguousarray(powers.real), np.ascontiguousarray(powers.imag)
    with one_blas_thread():  # thin products: threads only contend on a busy machine
        for k in range(0, steps, chunk):
            size = min(chunk, steps - k)
            scaled = rows * np.exp(lam * k)  # e^{lambda (k + j) dt} = e^{lambda k dt} e^{...}
            sums[:, k : k + size] = scaled.real @ real[:, :size] - scaled.imag @ imag[:, :size]
    y = sums[:n_out]
    if n_in and steps > 1:
        from scipy import fft

        impulse = sums[n_out:].reshape(n_out, n_in, steps)[:, :, : steps - 1]
        size = fft.next_fast_len(2 * steps - 3, real=True) if steps > 2 else 1
        spectrum = fft.rfft(impulse, size, axis=-1)
        load = fft.rfft(u[:, : steps - 1], size, axis=-1)
        forced = fft.irfft(np.einsum("oif,if->of", spectrum, load), size, axis=-1)
        y[:, 1:] += forced[:, : steps - 1]
    if n_in:
        y += direct @ u
    return y
