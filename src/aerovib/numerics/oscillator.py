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

Harmonic forcing from rest. With s1, s2 the roots of m s^2 + c s + k and a = i omega, the
response of m x'' + c x' + k x = Im(F e^{i omega t}) (F = F_s + i F_c for F_s sin + F_c
cos) from x(0) = x'(0) = 0 is Duhamel's integral of the impulse response
h = (e^{s1 t} - e^{s2 t}) / (m (s1 - s2)), which is a divided difference of z -> e^{z t}
(de Boor, *A Practical Guide to Splines*, chapter I; Higham, *Functions of Matrices*,
section 10.4 for the exponential):

.. math::

    x(t) = \operatorname{Im} \frac{F}{m}\, e[a, s_1, s_2](t),\qquad
    v(t) = \operatorname{Im} \frac{F}{m}\, \big(a\, e[a, s_1, s_2](t) + e[s_1, s_2](t)\big)

(the velocity by Leibniz's rule for the divided differences of z e^{z t}). Each first
difference is e^{h t}\, t\, \varphi_1((l - h) t), h the node of the larger real part,
\varphi_1(z) = (e^z - 1)/z through ``expm1``; the second divides by the two nodes farthest
apart. So no 1 - r^2 and no 1/zeta appears: the form is exact through resonance at any
damping, down to none (where it is the growing solution (F_0/2k)(sin omega_n t - omega_n t
cos omega_n t), Rao section 3.3), and through zeta = 1. The usual split into the steady
state and a free response that cancels it would lose a digit for each factor of 10 by
which the steady amplitude F_0 / (2 zeta k) exceeds the response so far.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["free_response", "harmonic_from_rest", "real_roots", "transition"]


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


def _first_difference(x: complex, y: complex, t: np.ndarray) -> np.ndarray:
    """(e^{x t} - e^{y t}) / (x - y), t e^{x t} where x = y, without cancellation or overflow."""
    high, low = (x, y) if np.real(x) >= np.real(y) else (y, x)
    z = (low - high) * t
    with np.errstate(invalid="ignore", divide="ignore"):
        phi = np.where(z == 0, 1.0, np.expm1(z) / np.where(z == 0, 1.0, z))
    return np.exp(high * t) * t * phi


def harmonic_from_rest(
    m: float, c: float, k: float, force: complex, w: float, t: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Displacement and velocity of m x'' + c x' + k x = Im(force e^{i w t}) from rest.

    Parameters
    ----------
    m, c, k : float
        Mass, viscous damping and stiffness (m > 0, c >= 0, k > 0).
    force : complex
        F_s + i F_c for the force F_s sin(w t) + F_c cos(w t).
    w : float
        Forcing frequency [rad/s].
    t : ndarray
        Times, t >= 0.

    Returns
    -------
    x, v : ndarray
        The total response from x(0) = x'(0) = 0 (module docstring): exact at and near
        resonance for any damping, none included, and through critical damping.
    """
    t = np.asarray(t, dtype=float)
    sigma = c / (2.0 * m)
    beta2 = k / m - sigma * sigma
    if beta2 >= 0:
        wd = math.sqrt(beta2)
        s1, s2 = complex(-sigma, wd), complex(-sigma, -wd)
    else:
        s1, s2, _ = real_roots(m, c, k)
    a, roots = complex(0.0, w), {complex(s1), complex(s2)}
    _, e12 = transition(m, c, k, t)  # e[s1, s2]: e^{-sigma t} S(t), real

    def first(x: complex, y: complex) -> np.ndarray:  # e[s1, s2] is e12, already computed
        return e12 if {x, y} == roots else _first_difference(x, y, t)

    # e[a, s1, s2] = (e[x1, x2] - e[x0, x1]) / (x2 - x0), x0 and x2 the farthest pair
    nodes = [a, complex(s1), complex(s2)]
    x0, x1, x2 = max(
        ((nodes[i], nodes[3 - i - j], nodes[j]) for i, j in ((0, 1), (0, 2), (1, 2))),
        key=lambda n: abs(n[2] - n[0]),
    )
    if x0 == x2:  # three equal nodes: w = 0 and a double root at 0 (excluded by k > 0)
        raise ValueError("harmonic_from_rest needs k > 0")
    e_a12 = (first(x1, x2) - first(x0, x1)) / (x2 - x0)
    scaled = force / m
    return np.imag(scaled * e_a12), np.imag(scaled * (a * e_a12 + e12))
