r"""Theodorsen's function C(k) and the T functions of an airfoil with a trailing-edge flap.

Theodorsen's function (T. Theodorsen, *General Theory of Aerodynamic Instability and the
Mechanism of Flutter*, NACA Report 496, 1935) weights the circulatory lift of a harmonically
oscillating thin airfoil at reduced frequency k = omega b / U:

.. math::

    C(k) = F(k) + i\,G(k) = \frac{H_1^{(2)}(k)}{H_1^{(2)}(k) + i\,H_0^{(2)}(k)}
         = \frac{K_1(ik)}{K_0(ik) + K_1(ik)}

(Bisplinghoff, Ashley & Halfman, *Aeroelasticity*, 1955, chapter 5 and Table 5-1; the
second form, with modified Bessel functions, follows from H_n^(2)(x) = (2i^(n+1)/pi) K_n(ix)).
It is evaluated here as C = 1 / (1 + K_0(ik)/K_1(ik)): no difference of large numbers
appears, and below k = 1e-8 the ratio's series K_0/K_1 = ik (-ln(ik/2) - gamma) (exact to
double precision there) avoids the overflow of K_1(ik) ~ 1/(ik). So C(0) = 1 exactly and
C(-k) = conj C(k); C tends to 1/2 as k grows.

Rational approximations, both exact at k = 0 and tending to 1/2:

* R.T. Jones (NACA Report 681, 1940), the transform of his Wagner-function fit
  phi(s) = 1 - 0.165 e^(-0.0455 s) - 0.335 e^(-0.3 s):
  C(k) ~ 1 - 0.165/(1 - 0.0455 i/k) - 0.335/(1 - 0.3 i/k);
* W.P. Jones (ARC R&M 2117, 1945): C(k) ~ 1 - 0.165/(1 - 0.041 i/k) - 0.335/(1 - 0.32 i/k).

Both are evaluated as 1 - sum A_j ik/(ik + b_j), with no division by k.

>>> c = theodorsen(np.array([0.0, 0.1, 1.0]))
>>> np.round(c, 4)
array([1.    +0.j    , 0.8319-0.1723j, 0.5394-0.1003j])
"""

from __future__ import annotations

import math
from typing import Literal

import numpy as np
import scipy.special

__all__ = [
    "APPROXIMATIONS",
    "FlapGeometry",
    "theodorsen",
    "theodorsen_rt_jones",
    "theodorsen_wp_jones",
]

SERIES_BELOW = 1e-8
"""Below this k, K_0(ik)/K_1(ik) is its two-term series (relative error < 1e-15)."""
ASYMPTOTIC_ABOVE = 1e4
"""Above this k, K_0(ik)/K_1(ik) is the ratio of their asymptotic series: scipy's K_nu of
an imaginary argument loses all digits past k ~ 1e9 (NaN), which a gust integral's tail
reaches; C(k) -> 1/2 - i/(8k) there."""

APPROXIMATIONS = {
    "rt_jones": ((0.165, 0.0455), (0.335, 0.3)),
    "wp_jones": ((0.165, 0.041), (0.335, 0.32)),
}
"""(A_j, b_j) of C(k) ~ 1 - sum A_j ik / (ik + b_j)."""


def theodorsen(
    k: float | np.ndarray, approximation: Literal["exact", "rt_jones", "wp_jones"] = "exact"
) -> np.ndarray:
    """Theodorsen's function C(k) = F(k) + i G(k), vectorized over k.

    Parameters
    ----------
    k : float or array_like
        Reduced frequency omega b / U (any sign; C(-k) = conj C(k)).
    approximation : {"exact", "rt_jones", "wp_jones"}
        The exact function (Hankel functions) or one of the rational approximations of the
        module docstring.

    Returns
    -------
    numpy.ndarray
        Complex array of the shape of ``k``.

    Examples
    --------
    >>> complex(theodorsen(0.0))
    (1+0j)
    >>> round(float(theodorsen(0.5).real), 4), round(float(theodorsen(0.5).imag), 4)
    (0.5979, -0.1507)
    """
    k = np.asarray(k, dtype=float)
    if approximation != "exact":
        if approximation not in APPROXIMATIONS:
            raise ValueError(f"unknown approximation {approximation!r}")
        ik = 1j * k
        c = np.ones(k.shape, dtype=complex)
        for a, b in APPROXIMATIONS[approximation]:
            c = c - a * ik / (ik + b)
        return c
    x = np.abs(k)
    ratio = np.zeros(x.shape, dtype=complex)  # K_0(ik) / K_1(ik)
    tiny = (x > 0) & (x < SERIES_BELOW)
    big = x >= SERIES_BELOW
    z = 1j * x[tiny]
    ratio[tiny] = z * (-np.log(z / 2) - np.euler_gamma)
    z = 1j * x[big & (x < ASYMPTOTIC_ABOVE)]
    ratio[big & (x < ASYMPTOTIC_ABOVE)] = scipy.special.kv(0, z) / scipy.special.kv(1, z)
    far = x[x >= ASYMPTOTIC_ABOVE]
    inv = np.where(np.isinf(far), 0.0, -1j / np.where(np.isinf(far), 1.0, far))  # 1/z
    ratio[x >= ASYMPTOTIC_ABOVE] = _asymptotic(0, inv) / _asymptotic(1, inv)
    c = 1.0 / (1.0 + ratio)
    return np.where(k < 0, np.conj(c), c)


def _asymptotic(order: int, inv: np.ndarray) -> np.ndarray:
    """sqrt(2z/pi) e^z K_nu(z) for large |z|: 1 + sum_j prod_i (4 nu^2 - (2i - 1)^2) /
    (j! (8z)^j) (Abramowitz & Stegun 9.7.2), to (1/z)^5: error below 1e-20 at |z| >= 1e4."""
    mu = 4.0 * order * order
    term = np.ones_like(inv)
    total = np.ones_like(inv)
    for j in range(1, 6):
        term = term * (mu - (2 * j - 1) ** 2) * inv / (8 * j)
        total = total + term
    return total


def theodorsen_rt_jones(k: float | np.ndarray) -> np.ndarray:
    """R.T. Jones's approximation of C(k) (see the module docstring)."""
    return theodorsen(k, "rt_jones")


def theodorsen_wp_jones(k: float | np.ndarray) -> np.ndarray:
    """W.P. Jones's approximation of C(k) (see the module docstring)."""
    return theodorsen(k, "wp_jones")


class FlapGeometry:
    r"""Theodorsen's T functions of a flap hinged at x = c b aft of mid-chord.

    With the elastic axis at x = a b (NACA Report 496, eqs. as tabulated by Theodorsen and
    Garrick, NACA Report 736, and Bisplinghoff, Ashley & Halfman, chapter 5), writing
    ``s = sqrt(1 - c^2)`` and ``ac = arccos c``::

        T1  = -s (2 + c^2)/3 + c ac
        T3  = -(1/8 + c^2) ac^2 + c s ac (7 + 2 c^2)/4 - s^2 (5 c^2 + 4)/8
        T4  = -ac + c s
        T5  = -s^2 - ac^2 + 2 c s ac
        T7  = -(1/8 + c^2) ac + c s (7 + 2 c^2)/8
        T8  = -s (2 c^2 + 1)/3 + c ac
        T9  = (s^3/3 + a T4)/2
        T10 = s + ac
        T11 = ac (1 - 2 c) + s (2 - c)
        T12 = s (2 + c) - ac (2 c + 1)
        T13 = (-T7 - (c - a) T1)/2

    At c = -1 the flap is the whole airfoil, pitching about its leading edge: the flap
    terms then equal the pitch terms of an airfoil with a = -1 (a check in the tests).

    Steady thin-airfoil derivatives per unit flap angle, on the chord 2b (Glauert):
    c_l_beta = 2 T10 and, about the quarter chord, c_m_beta = -(T4 + T10)/2
    = -(1 + c) s / 2.

    >>> f = FlapGeometry(c=0.6, a=-0.4)
    >>> round(f.cl_beta, 6), round(f.cm_beta, 6)
    (3.45459, -0.64)
    """

    def __init__(self, c: float, a: float):
        if not -1.0 <= c < 1.0:
            raise ValueError(f"flap hinge c must be in [-1, 1) (got {c})")
        self.c, self.a = float(c), float(a)
        s = math.sqrt(max(0.0, 1.0 - c * c))
        ac = math.acos(c)
        self.T1 = -s * (2 + c * c) / 3 + c * ac
        self.T3 = (
            -(1 / 8 + c * c) * ac * ac
            + c * s * ac * (7 + 2 * c * c) / 4
            - s * s * (5 * c * c + 4) / 8
        )
        self.T4 = -ac + c * s
        self.T5 = -s * s - ac * ac + 2 * c * s * ac
        self.T7 = -(1 / 8 + c * c) * ac + c * s * (7 + 2 * c * c) / 8
        self.T8 = -s * (2 * c * c + 1) / 3 + c * ac
        self.T9 = (s**3 / 3 + a * self.T4) / 2
        self.T10 = s + ac
        self.T11 = ac * (1 - 2 * c) + s * (2 - c)
        self.T12 = s * (2 + c) - ac * (2 * c + 1)
        self.T13 = (-self.T7 - (c - a) * self.T1) / 2

    @property
    def cl_beta(self) -> float:
        """Steady lift-curve slope per unit flap angle, 2 T10 [1/rad]."""
        return 2.0 * self.T10

    @property
    def cm_beta(self) -> float:
        """Steady quarter-chord moment coefficient per unit flap angle, -(T4 + T10)/2 [1/rad]."""
        return -(self.T4 + self.T10) / 2.0
