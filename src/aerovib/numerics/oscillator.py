r"""The closed-form free motion of m x'' + c x' + k x = 0, for every damping class.

Viscous damping (Rao, *Mechanical Vibrations*, 6th ed., section 2.6; Inman, *Engineering
Vibration*, 4th ed., section 1.3). With sigma = c / 2m and beta^2 = k/m - sigma^2, the
solution of m x'' + c x' + k x = 0 from x(0) = x0, x'(0) = v0 is, for every case at once,

.. math::

    x(t) = e^{-\sigma t}\,[x_0\,C(t) + (v_0 + \sigma x_0)\,S(t)],\qquad
    v(t) = e^{-\sigma t}\,[v_0\,C(t) - (\sigma v_0 + \omega_n^2 x_0)\,S(t)]

with C = cos(omega_d t), S = sin(omega_d t)/omega_d when beta^2 > 0 (underdamped, omega_d =
beta), C = 1, S = t at beta^2 = 0 (critical), and C = cosh(mu t), S = sinh(mu t)/mu when
beta^2 = -mu^2 < 0 (overdamped). S is evaluated as ``t * sinc`` and through ``expm1``, so
the curve is continuous and exact through zeta = 1: no division by omega_d or by the
difference of the roots, and no overflow of cosh.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["free_response", "real_roots", "transition"]


def real_roots(m: float, c: float, k: float) -> tuple[float, float, float]:
    """The real roots s1 > s2 of m s^2 + c s + k (when c^2 > 4mk), each without
    cancellation, and mu = (s1 - s2) / 2."""
    sigma = c / (2.0 * m)
    mu = math.sqrt(sigma * sigma - k / m)
    s_fast = -sigma - math.copysign(mu, sigma) if sigma != 0 else -mu
    s_slow = (k / m) / s_fast if s_fast != 0 else 0.0
    return max(s_fast, s_slow), min(s_fast, s_slow), mu


def transition(m: float, c: float, k: float, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """e^{-sigma t} C(t) and e^{-sigma t} S(t) of the module docstring, for t >= 0."""
    sigma = c / (2.0 * m)
    beta2 = k / m - sigma * sigma
    if beta2 >= 0:
        wd = math.sqrt(beta2)
        decay = np.exp(-sigma * t)
        return decay * np.cos(wd * t), decay * t * np.sinc(wd * t / np.pi)
    s1, s2, mu = real_roots(m, c, k)
    e1 = np.exp(s1 * t)
    cosh_part = 0.5 * (e1 + np.exp(s2 * t))
    sinh_part = e1 * (-np.expm1(-2.0 * mu * t)) / (2.0 * mu)
    return cosh_part, sinh_part


@np.errstate(over="ignore", invalid="ignore")
def free_response(
    m: float, c: float, k: float, x0: float, v0: float, t: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Displacement and velocity of m x'' + c x' + k x = 0 at times ``t`` (closed form).

    Valid for every m > 0 and any real c and k: undamped, under-, critically and overdamped,
    negative damping and negative stiffness (growing solutions). See the module docstring.
    Once the two real roots of an overdamped system have drifted apart (2 mu t >= 1) the
    response is summed root by root, x = C1 e^{s1 t} + C2 e^{s2 t} (Rao eq. 2.82), so that a
    root the initial conditions leave unexcited (C = 0) stays so instead of cancelling two
    large terms; before that the form of the module docstring is the accurate one. A growing
    solution may exceed the float range over a long time; it is then inf (null in
    results.json), without a warning.
    """
    t = np.asarray(t, dtype=float)
    sigma, wn2 = c / (2.0 * m), k / m
    ec, es = transition(m, c, k, t)
    x = x0 * ec + (v0 + sigma * x0) * es
    v = v0 * ec - (sigma * v0 + wn2 * x0) * es
    if wn2 - sigma * sigma < 0:
        s1, s2, mu = real_roots(m, c, k)
        apart = 2.0 * mu * t >= 1.0
        if np.any(apart):
            c1, c2 = (v0 - s2 * x0) / (2 * mu), (s1 * x0 - v0) / (2 * mu)
            e1, e2 = np.exp(s1 * t[apart]), np.exp(s2 * t[apart])
            x[apart] = c1 * e1 + c2 * e2
            v[apart] = c1 * s1 * e1 + c2 * s2 * e2
    return x, v
