r"""The linear time integrator of aerovib: exact discretization of uncoupled second-order equations.

Every linear time response (an sdof under an arbitrary force, the modal coordinates of an
mdof system, the oscillators of a shock response spectrum) is a set of uncoupled equations

.. math::

    \ddot q_j + 2\zeta_j\omega_j\,\dot q_j + \omega_j^2\,q_j = f_j(t),\qquad j = 1 \dots n

sampled at t_k = k dt. Between two samples the input is held constant (zero-order hold,
``"zoh"``: f = f_k on [t_k, t_{k+1})) or varies linearly (first-order hold, ``"foh"``: the
piecewise-linear interpolant of the samples). For an input of that form the step from one
sample to the next is *exact* (Franklin, Powell & Workman, *Digital Control of Dynamic
Systems*, 3rd ed., sections 4.3 and 6.3.2): with the state x = [q, q'] and A = [[0, 1],
[-omega^2, -2 zeta omega]],

.. math::

    x_{k+1} = \Phi x_k + \Gamma_0 f_k + \Gamma_1 (f_{k+1} - f_k)/dt,\qquad
    \Phi = e^{A\,dt},\quad
    \Gamma_0 = \int_0^{dt} e^{A s} b\,ds,\quad
    \Gamma_1 = \int_0^{dt} e^{A s} b\,(dt - s)\,ds

(b = [0, 1]; ZOH drops the Gamma_1 term). The three blocks are read off one matrix
exponential of the augmented 4 x 4 matrix [[A, b, 0], [0, 0, 1], [0, 0, 0]] dt (Van Loan,
*IEEE Trans. Autom. Control* 23, 1978), stacked over the modes (one ``scipy.linalg.expm``
call) and taken in time units of dt, so that every entry is of order one whatever dt: no
cancellation for small omega dt, and nothing special about zeta = 1, zeta > 1 or a rigid-body
mode omega = 0. The recurrence then runs per mode as a second-order IIR filter
(``scipy.signal.lfilter``), the initial conditions entering as the filter's initial state.

``method="duhamel"`` evaluates the same discrete response as a convolution (Duhamel's
integral, Rao, *Mechanical Vibrations*, 6th ed., section 4.5): the discrete impulse
response Phi^m (Gamma_0 - Gamma_1/dt + Phi Gamma_1/dt) is taken at every m from the closed
form of free vibration (:func:`aerovib.numerics.oscillator.free_response`) and convolved with the
input by FFT (``scipy.signal.fftconvolve``). It gives the same numbers to round-off; its
round-off does not accumulate from step to step, at O(n log n) cost instead of O(n).

:func:`peak` and :func:`settling_time` read a sampled response between its samples with the
cubic Hermite interpolant of the exact (q, q') samples, accurate to O((omega dt)^4).

Coupled first-order systems z' = A z + B u (the state form of M x'' + C x' + K x = f under
general damping) are :mod:`aerovib.numerics.statespace`; its names stay importable from here.

>>> q, v = modal_response([10.0], [0.0], np.ones(1001), dt=0.01 * np.pi)  # unit force, 10 rad/s
>>> round(float(q[0, 10]), 12)   # half a period: x = (1 - cos wt)/w^2 = 2/w^2
0.02
"""

from __future__ import annotations

import math
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike

from ..errors import ModelError, Problem
from .threads import concurrently, one_blas_thread

__all__ = [
    "modal_response",
    "peak",
    "second_order_response",
    "settling_time",
]

Hold = Literal["foh", "zoh"]
Method = Literal["exact", "duhamel"]
CONCURRENT_FILTERS = 50_000
"""Samples from which the two filters of a mode (its q and q' rows) run side by side
(:func:`aerovib.numerics.threads.concurrently`); below it, handing one to a thread costs more
than it saves."""


def modal_response(
    frequencies_rad_s: ArrayLike,
    damping_ratios: ArrayLike,
    force: ArrayLike,
    dt: float,
    initial_displacement: ArrayLike | None = None,
    initial_velocity: ArrayLike | None = None,
    hold: Hold = "foh",
    method: Method = "exact",
) -> tuple[np.ndarray, np.ndarray]:
    r"""Response of uncoupled modal equations q'' + 2 zeta w q' + w^2 q = f(t), exactly discretized.

    Parameters
    ----------
    frequencies_rad_s : array_like, shape (n_modes,)
        Undamped natural frequencies omega_j [rad/s], >= 0 (0: a rigid-body mode).
    damping_ratios : array_like, shape (n_modes,) or scalar
        Modal damping ratios zeta_j (any real value: 0, 1 and > 1 are exact).
    force : array_like, shape (n_modes, n_steps) or (n_steps,)
        Modal force per unit modal mass f_j(t_k) [m/s^2 for q in m] at t_k = k dt; a 1-D
        array is the same input for every mode.
    dt : float
        Sample interval [s], > 0.
    initial_displacement, initial_velocity : array_like, shape (n_modes,) or scalar, optional
        q_j(0) and q_j'(0); default 0.
    hold : {"foh", "zoh"}
        Input between samples: piecewise linear (first-order hold, exact for a force given
        as a polyline) or piecewise constant (zero-order hold, f_k on [t_k, t_{k+1})).
    method : {"exact", "duhamel"}
        The exact recurrence (O(n)) or the same response as an FFT convolution (O(n log n)).

    Returns
    -------
    displacement, velocity : ndarray, shape (n_modes, n_steps)
        q_j(t_k) and q_j'(t_k).

    Raises
    ------
    ModelError
        A negative or non-finite frequency, dt <= 0, or arrays of the wrong shape.

    Examples
    --------
    A critically damped mode under a unit step, x = (1 - (1 + w t) e^{-w t}) / w^2:

    >>> q, _ = modal_response(2.0, 1.0, np.ones(11), dt=0.1)
    >>> t = 1.0
    >>> bool(abs(q[0, -1] - (1 - (1 + 2 * t) * np.exp(-2 * t)) / 4) < 1e-15)
    True
    """
    w = np.atleast_1d(np.asarray(frequencies_rad_s, dtype=float))
    problems = []
    if w.ndim != 1 or not np.all(np.isfinite(w)) or np.any(w < 0):
        problems.append(Problem("frequencies_rad_s", "must be a 1-D array of finite values >= 0"))
    zeta = np.asarray(damping_ratios, dtype=float)
    if not np.all(np.isfinite(zeta)) or zeta.ndim > 1 or zeta.size not in (1, w.size):
        problems.append(
            Problem("damping_ratios", f"must be a finite scalar or {w.size} values (one per mode)")
        )
    if problems:
        raise ModelError(problems)
    zeta = np.broadcast_to(zeta, w.shape)
    return second_order_response(
        w * w, 2.0 * zeta * w, force, dt, initial_displacement, initial_velocity, hold, method
    )


def second_order_response(
    stiffness: ArrayLike,
    damping: ArrayLike,
    force: ArrayLike,
    dt: float,
    initial_displacement: ArrayLike | None = None,
    initial_velocity: ArrayLike | None = None,
    hold: Hold = "foh",
    method: Method = "exact",
    force_scale: float = 1.0,
) -> tuple[np.ndarray, np.ndarray]:
    r"""Response of q'' + c q' + k q = s f(t) (per unit mass, any real k, c), exactly discretized.

    The same integrator as :func:`modal_response`, with the coefficients per unit mass
    (an sdof ``m x'' + c x' + k x = F`` gives ``k/m``, ``c/m`` and ``F/m``), so that it also
    takes negative stiffness (an unstable system), negative damping, and a damped free mass
    (k = 0, c != 0).

    Parameters
    ----------
    stiffness : array_like, shape (n_modes,)
        k/m [1/s^2] (omega^2 of a mode).
    damping : array_like, shape (n_modes,) or scalar
        c/m [1/s] (2 zeta omega of a mode).
    force, dt, initial_displacement, initial_velocity, hold, method
        As :func:`modal_response`.
    force_scale : float, optional
        s, a factor on the force (1/m for a force in newtons), folded into the filters: no
        pass over the force.

    Returns
    -------
    displacement, velocity : ndarray, shape (n_modes, n_steps)
    """
    k = np.atleast_1d(np.asarray(stiffness, dtype=float))
    problems = []
    if k.ndim != 1 or not np.all(np.isfinite(k)):
        problems.append(Problem("stiffness", "must be a 1-D array of finite values"))
    c = np.asarray(damping, dtype=float)
    if not np.all(np.isfinite(c)) or c.ndim > 1 or c.size not in (1, k.size):
        problems.append(Problem("damping", f"must be a finite scalar or {k.size} values"))
    f = np.asarray(force, dtype=float)
    if f.ndim not in (1, 2) or f.shape[-1] < 1 or (f.ndim == 2 and f.shape[0] not in (1, k.size)):
        problems.append(
            Problem("force", f"must have shape (n_steps,) or ({k.size}, n_steps) (got {f.shape})")
        )
    elif not _all_finite(f):
        problems.append(Problem("force", "must be finite (no NaN or inf)"))
    if not (isinstance(dt, int | float | np.floating) and np.isfinite(dt) and dt > 0):
        problems.append(Problem("dt", f"must be a positive number (got {dt!r})"))
    if hold not in ("foh", "zoh"):
        problems.append(Problem("hold", f"must be 'foh' or 'zoh' (got {hold!r})"))
    if method not in ("exact", "duhamel"):
        problems.append(Problem("method", f"must be 'exact' or 'duhamel' (got {method!r})"))
    if not (isinstance(force_scale, int | float | np.floating) and np.isfinite(force_scale)):
        problems.append(Problem("force_scale", f"must be a finite number (got {force_scale!r})"))
    initial = []
    for name, given in (
        ("initial_displacement", initial_displacement),
        ("initial_velocity", initial_velocity),
    ):
        x = np.zeros(k.size) if given is None else np.asarray(given, dtype=float)
        if x.ndim > 1 or x.size not in (1, k.size) or not np.all(np.isfinite(x)):
            problems.append(Problem(name, f"must be a finite scalar or {k.size} values"))
        initial.append(np.broadcast_to(x, k.shape) if x.size in (1, k.size) else x)
    if problems:
        raise ModelError(problems)
    c = np.broadcast_to(c, k.shape)
    dt = float(dt)
    phi, p, q = _blocks(k, c, dt, hold)
    n_steps = f.shape[-1]
    s = float(force_scale)
    gain = dt * dt * s  # u = s f dt^2 is the input in time units of dt
    y0 = np.stack([initial[0], initial[1] * dt], axis=-1)  # state [q, dq/dtau]
    disp = vel = None
    # xi_k = y_k - Q u_k obeys xi_{k+1} = Phi xi_k + R u_k with R = Phi Q + P (plain ZOH form)
    r = np.einsum("nij,nj->ni", phi, q) + p
    for j in range(k.size):
        fj = np.ascontiguousarray(f[j] if f.ndim == 2 and f.shape[0] > 1 else f.reshape(-1))
        xi0 = y0[j] - q[j] * (fj[0] * gain)
        direct = (q[j, 0] * gain, q[j, 1] * dt * s)  # y = xi + Q u, in q and dq/dt
        if method == "exact":
            # the rows of q and dq/dt straight from the filters, fed f itself: no pass over f
            # or the output besides the filters'
            d, v = _recurrence(phi[j], r[j] * gain, xi0, fj, (1.0, 1.0 / dt), direct)
        else:
            d, v = _convolution(k[j] * dt * dt, c[j] * dt, r[j], xi0, fj * gain)
            d += direct[0] * fj
            v /= dt
            v += direct[1] * fj
        if k.size == 1:
            return d[None], v[None]
        if disp is None:
            disp, vel = np.empty((k.size, n_steps)), np.empty((k.size, n_steps))
        disp[j], vel[j] = d, v
    return disp, vel


def _all_finite(a: np.ndarray) -> bool:
    """No NaN or inf in ``a``: its sum is finite (one pass, no temporary), else checked
    element by element (a finite sum of huge values may overflow)."""
    with np.errstate(over="ignore", invalid="ignore"):
        if math.isfinite(float(np.sum(a))):
            return True
    return bool(np.all(np.isfinite(a)))


def _blocks(k: np.ndarray, c: np.ndarray, dt: float, hold: Hold):
    """Phi, P, Q of y_{k+1} = Phi y_k + P u_k + Q u_{k+1}, in time units of dt, per mode.

    y = [q, dq/dtau] and u = f dt^2 with tau = t/dt: the scaled equation is
    q'' + (c dt) q' + (k dt^2) q = u, integrated over one unit of tau.
    """
    n = k.size
    m = np.zeros((n, 4, 4))
    m[:, 0, 1] = 1.0
    m[:, 1, 0] = -k * dt * dt
    m[:, 1, 1] = -c * dt
    m[:, 1, 2] = 1.0
    m[:, 2, 3] = 1.0
    import scipy.linalg  # here: checking a model that integrates in time does not load it

    with one_blas_thread():  # 4 x 4 blocks: BLAS threads only cost (badly so when busy)
        e = scipy.linalg.expm(m)
    phi, gamma0, gamma1 = e[:, :2, :2], e[:, :2, 2], e[:, :2, 3]
    if hold == "zoh":
        return phi, gamma0, np.zeros_like(gamma0)
    return phi, gamma0 - gamma1, gamma1


def _recurrence(
    phi: np.ndarray,
    r: np.ndarray,
    xi0: np.ndarray,
    u: np.ndarray,
    scale: tuple[float, float] = (1.0, 1.0),
    direct: tuple[float, float] = (0.0, 0.0),
):
    """xi_{k+1} = phi xi_k + r u_k from xi_0, as two second-order IIR filters (q and q' rows),
    row i returned as ``scale[i] xi_i + direct[i] u``: both are folded into the filter's
    numerator (direct[i] u = direct[i] A(z) u / A(z)), so no pass is made over the output."""
    import scipy.signal  # here, not at module level: it is the dearest import of scipy's

    a = np.array([1.0, -(phi[0, 0] + phi[1, 1]), phi[0, 0] * phi[1, 1] - phi[0, 1] * phi[1, 0]])
    xi1 = phi @ xi0

    def row(i: int, other: int) -> np.ndarray:
        # row i of adj(zI - phi) r, times z^-2: the input reaches xi_i one step later
        b = np.array([0.0, r[i], phi[i, other] * r[other] - phi[other, other] * r[i]])
        zi = np.array([xi0[i], xi1[i] + a[1] * xi0[i]])  # zero-input part: xi_i(0), xi_i(1)
        # the zero-input part depends on A(z) alone: the same zi serves the new numerator
        return scipy.signal.lfilter(b * scale[i] + direct[i] * a, a, u, zi=zi * scale[i])[0]

    if u.size < CONCURRENT_FILTERS:
        return row(0, 1), row(1, 0)
    q, dq = concurrently(lambda: row(0, 1), lambda: row(1, 0))  # lfilter releases the GIL
    return q, dq


def _convolution(k: float, c: float, r: np.ndarray, xi0: np.ndarray, u: np.ndarray):
    """The same xi as :func:`_recurrence`, by Duhamel's sum: free response + (Phi^m r) * u."""
    import scipy.signal

    from .oscillator import free_response

    n = u.size
    tau = np.arange(n, dtype=float)
    free = free_response(1.0, c, k, xi0[0], xi0[1], tau)
    kernel = free_response(1.0, c, k, r[0], r[1], tau[: max(n - 1, 1)])
    rows = []
    for i in range(2):
        forced = np.zeros(n)
        if n > 1:
            forced[1:] = scipy.signal.fftconvolve(u[:-1], kernel[i][: n - 1])[: n - 1]
        rows.append(free[i] + forced)
    return rows[0], rows[1]


def _cubic(p0, p1, m0, m1):
    """(a, b, c, d) of the Hermite cubic a s^3 + b s^2 + c s + d, s in [0, 1], through
    p0, p1 with end slopes m0, m1 (derivative times dt)."""
    return 2 * p0 + m0 - 2 * p1 + m1, -3 * p0 - 2 * m0 + 3 * p1 - m1, m0, p0


def _extremes(a, b, c, d):
    """Largest |cubic| on [0, 1] and where, for arrays of cubics."""
    # stationary points: 3a s^2 + 2b s + c = 0, roots without cancellation
    qa, qb = 3.0 * a, 2.0 * b
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        disc = qb * qb - 4.0 * qa * c
        root = np.sqrt(np.where(disc >= 0, disc, np.nan))
        half = -0.5 * (qb + np.where(qb >= 0, root, -root))
        s1 = np.where(qa != 0, half / qa, -c / qb)
        s2 = np.where(half != 0, c / half, np.nan)
    best_s, best = np.zeros_like(d), d.copy()
    for s in (np.ones_like(d), s1, s2):
        ok = np.isfinite(s) & (s >= 0) & (s <= 1)
        s = np.where(ok, s, 0.0)
        p = ((a * s + b) * s + c) * s + d
        better = ok & (np.abs(p) > np.abs(best))
        best = np.where(better, p, best)
        best_s = np.where(better, s, best_s)
    return best, best_s


BLOCK = 4096
"""Samples per block of the peak search's screening (:func:`_candidates`)."""


def _block_extremes(a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The largest and smallest value of each :data:`BLOCK` samples of each row (the last
    block of a row shorter): one pass, as long as a row's max and min."""
    starts = np.arange(0, a.shape[1], BLOCK)
    return np.maximum.reduceat(a, starts, axis=1), np.minimum.reduceat(a, starts, axis=1)


def _candidates(
    value: np.ndarray,
    derivative: np.ndarray,
    dt: float,
    level: ArrayLike,
    blocks: tuple[np.ndarray, np.ndarray] | None = None,
):
    """Intervals (row, index) whose cubic may reach |p| >= level, and their cubics.

    On [0, 1] the Hermite basis gives |p| <= max(|p0|, |p1|) + 4/27 (|m0| + |m1|), which
    rules out most intervals before any cubic is solved. The samples near the level are
    looked for only in the blocks whose extremes come near it (``blocks``:
    :func:`_block_extremes` of ``value``, computed here when not given), a few for a peak;
    where they are more than a quarter of the samples, in every sample.
    """
    rows, n = value.shape
    level = np.broadcast_to(np.asarray(level, dtype=float).reshape(-1, 1), (rows, 1))
    steepest = np.maximum(
        np.max(derivative, axis=1, keepdims=True), -np.min(derivative, axis=1, keepdims=True)
    )
    reach = (8.0 / 27.0) * dt * steepest  # how far beyond its ends a cubic may go
    hi, lo = _block_extremes(value) if blocks is None else blocks
    row, block = np.nonzero((hi >= level - reach) | (lo <= reach - level))
    if row.size * BLOCK <= value.size // 4:  # the samples of those blocks, by index
        i = (block[:, None] * BLOCK + np.arange(BLOCK)).ravel()
        row = np.repeat(row, BLOCK)
        inside = i < n
        row, i = row[inside], i[inside]
        x = value[row, i]
        near = (x >= level[row, 0] - reach[row, 0]) | (x <= reach[row, 0] - level[row, 0])
        row, i = row[near], i[near]
        # an interval is near when one of its ends is: sample i ends interval i - 1, starts i
        code = np.unique(np.r_[row * n + i - 1, row * n + i])
        row, i = np.divmod(code, n)
        valid = i < n - 1  # sample n - 1 starts no interval, nor does code -1 (row 0, i 0)
        row, i = row[valid], i[valid]
    else:  # most blocks come near (a steady oscillation): a mask of every sample is cheaper
        near = (value >= level - reach) | (value <= reach - level)
        near[:, :-1] |= near[:, 1:]
        row, i = np.nonzero(near[:, :-1])
    av0, av1 = np.abs(value[row, i]), np.abs(value[row, i + 1])
    ad = (np.abs(derivative[row, i]) + np.abs(derivative[row, i + 1])) * dt
    keep = np.maximum(av0, av1) + (4.0 / 27.0) * ad >= level[row, 0]
    row, i = row[keep], i[keep]
    cubic = _cubic(
        value[row, i], value[row, i + 1], derivative[row, i] * dt, derivative[row, i + 1] * dt
    )
    return row, i, cubic


def peak(
    value: ArrayLike, derivative: ArrayLike, dt: float, t0: float = 0.0
) -> tuple[np.ndarray, np.ndarray]:
    """The largest |value| of each row and its time, read between samples.

    Between samples the signal is taken as the cubic Hermite interpolant of the value and its
    derivative, both exact samples of the response; its error is O((omega dt)^4 / 384)
    of the amplitude (de Boor, *A Practical Guide to Splines*, ch. IV).

    Parameters
    ----------
    value, derivative : array_like, shape (..., n_steps)
        Samples at t_k = t0 + k dt and their time derivative.
    dt : float
        Sample interval [s].
    t0 : float, optional
        Time of the first sample [s].

    Returns
    -------
    time, peak : ndarray, shape (...)
        When the largest |value| occurs (the first time, when peaks tie to 1e-9) and that
        value, with its sign.

    Examples
    --------
    >>> t = np.linspace(0, 1, 11)
    >>> time, top = peak(np.sin(3 * t), 3 * np.cos(3 * t), dt=0.1)
    >>> round(float(time), 3), round(float(top), 4)
    (0.524, 1.0)
    """
    value = np.asarray(value, dtype=float)
    derivative = np.asarray(derivative, dtype=float)
    shape, n = value.shape[:-1], value.shape[-1]
    if n == 1:
        return np.full(shape, t0), value[..., 0]
    rows, slopes = value.reshape(-1, n), derivative.reshape(-1, n)
    blocks = _block_extremes(rows)
    top = np.maximum(np.max(blocks[0], axis=1), -np.min(blocks[1], axis=1))  # max |x|
    row, i, cubic = _candidates(rows, slopes, dt, top, blocks)
    best, s = _extremes(*cubic)
    size = np.abs(best)
    largest = np.zeros(rows.shape[0])
    np.maximum.at(largest, row, size)
    hits = np.flatnonzero(size >= largest[row] * (1 - 1e-9))  # ties (undamped): the first
    _, first = np.unique(row[hits], return_index=True)
    k = hits[first]
    return (t0 + (i[k] + s[k]) * dt).reshape(shape), best[k].reshape(shape)


def settling_time(
    value: ArrayLike,
    derivative: ArrayLike,
    dt: float,
    final: float,
    band: float,
    t0: float = 0.0,
) -> float | None:
    """The time after which a sampled response stays within ``band`` of ``final``.

    The last excursion is found on the cubic Hermite interpolant (see :func:`peak`) and its
    crossing of the band solved to round-off. Returns 0 when the response never leaves the
    band, and None when it has not settled by the last sample.

    Parameters
    ----------
    value, derivative : array_like, shape (n_steps,)
        Samples at t_k = t0 + k dt and their time derivative.
    dt : float
        Sample interval [s].
    final : float
        The value the response settles to.
    band : float
        Half-width of the band (2 % settling: 0.02 |final|, or 0.02 of the peak when final is 0).
    t0 : float, optional
        Time of the first sample [s].

    Examples
    --------
    >>> t = np.linspace(0, 10, 1001)
    >>> x = 1 - np.exp(-t)
    >>> round(settling_time(x, np.exp(-t), 0.01, final=1.0, band=0.02), 6)  # ln 50
    3.912023
    """
    deviation = np.asarray(value, dtype=float) - final
    slope = np.asarray(derivative, dtype=float)
    if abs(deviation[-1]) > band:
        return None
    if deviation.size == 1:
        return t0
    _, i, cubic = _candidates(deviation[None], slope[None], dt, band)
    best, s_out = _extremes(*cubic)
    outside = np.flatnonzero(np.abs(best) > band)
    if outside.size == 0:
        return t0
    j = int(outside[-1])
    a, b, c, d = (x[j] for x in cubic)
    sign = np.sign(best[j])

    def excess(s: float) -> float:
        return sign * (((a * s + b) * s + c) * s + d) - band

    lo = float(s_out[j])
    import scipy.optimize  # only here: a start-up that needs no settling time skips it

    s = 1.0 if excess(1.0) >= 0 else scipy.optimize.brentq(excess, lo, 1.0, xtol=1e-15)
    return t0 + (int(i[j]) + s) * dt


_STATESPACE = (
    "BLOCK_BOUND",
    "PAIR_CONDITION",
    "Decoupling",
    "block_diagonalize",
    "state_space_convolution",
    "state_space_response",
)


def __getattr__(name: str) -> Any:
    """The coupled first-order integrator's names, from :mod:`aerovib.numerics.statespace`
    (imported on first use: it imports this module)."""
    if name in _STATESPACE:
        from . import statespace

        return getattr(statespace, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
