r"""The Euler-Bernoulli beam, in closed form: every combination of end conditions, and a tip body.

::

    x = 0                                   x = L
      |==================================| <- tip mass M, tip inertia J (at x = L)
      EI w'''' + m w'' = 0        w(x, t) = W(x) cos(omega t)

The mode shapes solve W'''' = beta^4 W with beta^4 = omega^2 m / EI (Rao, *Mechanical
Vibrations*, 6th ed., section 8.5; Blevins, *Formulas for Natural Frequency and Mode Shape*,
Table 8-1). Each end is ``clamped`` (W = W' = 0), ``pinned`` (W = W'' = 0), ``free``
(W'' = W''' = 0) or ``sliding`` (guided: W' = W''' = 0). A tip body at x = L enters through
the natural conditions of the energy functional (variations of w(L) and w'(L)):

.. math::

    EI\,W'''(L) = -\omega^2 M\,W(L), \qquad EI\,W''(L) = \omega^2 J\,W'(L)

which in the nondimensional form (xi = x/L, mu = M/(mL), eta = J/(mL^3)) read
W'''(1) = -mu beta^4 W(1) and W''(1) = eta beta^4 W'(1). For the cantilever they give the
textbook equation 1 + cos b cosh b + mu b (cos b sinh b - sin b cosh b) = 0 (Blevins Table
8-3; Laura, Pombo & Susemihl, *J. Sound Vib.* 37 (1974) 161).

Numerics that stay bounded at any mode number. With t = beta xi the general solution is
written in the basis {cos t, sin t, e^{-t}, e^{-(beta - t)}}, every member and every
derivative (in units of beta^k) of magnitude at most 1 on [0, 1]: the four end conditions
make a 4 x 4 matrix of order-one entries, whose determinant is the characteristic function,
free of cosh overflow (for the cantilever it is proportional to cos b + 1/cosh b). For small
beta (below :data:`SPLIT`) that basis degenerates, and the Krylov-Duncan functions
S, T, U, V = (cosh t +- cos t)/2, (sinh t +- sin t)/2 take over, evaluated by their power
series to full relative precision: the left end conditions pick two of them, and the
characteristic function is a 2 x 2 determinant, exact even near the rigid-body roots
beta = 0. Roots are bracketed on a grid much finer than their spacing (about pi) and refined
by bisection to the last bits, all modes at once. A mode shape is the null vector of the
matrix in the same basis, normalized to unit modal mass,
int m W^2 dx + M W(L)^2 + J W'(L)^2 = 1, by Gauss-Legendre quadrature on panels shorter
than a half wave.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

__all__ = [
    "ENDS",
    "SPLIT",
    "BeamModes",
    "beam_modes",
    "beta_roots",
    "bisect",
    "rigid_body_count",
    "timoshenko_pinned_frequencies",
]

ENDS = ("clamped", "pinned", "free", "sliding")
"""End conditions of a beam (``fixed`` means clamped and ``guided`` means sliding)."""

SPLIT = 4.0
"""beta below which the Krylov-Duncan basis is used, above which the bounded one."""

# Each end condition as two rows of coefficients of (W, W', W'', W''') / beta^k.
_CONDITIONS = {
    "clamped": ((1, 0, 0, 0), (0, 1, 0, 0)),
    "pinned": ((1, 0, 0, 0), (0, 0, 1, 0)),
    "free": ((0, 0, 1, 0), (0, 0, 0, 1)),
    "sliding": ((0, 1, 0, 0), (0, 0, 0, 1)),
}
# At xi = 0 the Krylov-Duncan function number k is the only one with a nonzero k-th
# derivative, so the left end fixes two coefficients to zero and leaves these two.
_KD_LEFT = {"clamped": (2, 3), "pinned": (1, 3), "free": (0, 1), "sliding": (0, 2)}
_KD_TERMS = 12
_GAUSS = np.polynomial.legendre.leggauss(10)


def rigid_body_count(left: str, right: str) -> int:
    """How many rigid-body modes (w = a + b x) the two end conditions allow: 0, 1 or 2."""
    rows = []
    for end, x in ((left, 0.0), (right, 1.0)):
        if end in ("clamped", "pinned"):
            rows.append((1.0, x))  # w = 0
        if end in ("clamped", "sliding"):
            rows.append((0.0, 1.0))  # w' = 0
    return 2 - (np.linalg.matrix_rank(np.array(rows)) if rows else 0)


def _kd(t: np.ndarray) -> np.ndarray:
    """Krylov-Duncan S, T, U, V of t by their power series (|t| <= SPLIT): shape (..., 4)."""
    t = np.asarray(t, dtype=float)
    t4 = t**4
    out = []
    for j in range(4):  # sum_k t^(4k+j) / (4k+j)!, by Horner in t^4
        acc = np.zeros_like(t)
        for k in range(_KD_TERMS - 1, -1, -1):
            acc = 1.0 / math.factorial(4 * k + j) + acc * t4
        out.append(acc * t**j)
    return np.stack(out, axis=-1)


def _kd_derivatives(t: np.ndarray) -> np.ndarray:
    """D^k of (S, T, U, V) at t, in units of beta^k: shape (..., 4 derivatives, 4 functions).

    D S = V, D T = S, D U = T, D V = U, so D^k of function j is function (j - k) mod 4.
    """
    f = _kd(t)
    index = (np.arange(4)[None, :] - np.arange(4)[:, None]) % 4  # [k, j] -> (j - k) mod 4
    return f[..., index]


def _bounded_derivatives(beta: np.ndarray, xi: np.ndarray) -> np.ndarray:
    """D^k of (cos t, sin t, e^-t, e^-(beta - t)) at t = beta xi: shape (..., 4, 4)."""
    t = beta * xi
    c, s = np.cos(t), np.sin(t)
    e, f = np.exp(-t), np.exp(-(beta - t))
    return np.stack(
        [
            np.stack([c, s, e, f], -1),
            np.stack([-s, c, -e, f], -1),
            np.stack([-c, -s, e, f], -1),
            np.stack([s, -c, -e, f], -1),
        ],
        axis=-2,
    )


def _end_rows(end: str, beta: np.ndarray, mu: float, eta: float) -> np.ndarray:
    """The two condition rows of the right end (with a tip body), scaled to order one."""
    b = beta[..., None]
    rows = np.broadcast_to(np.array(_CONDITIONS[end], float), (*beta.shape, 2, 4)).copy()
    for r in range(2):
        row = _CONDITIONS[end][r]
        if row == (0, 0, 0, 1) and mu:  # W''' + mu beta^4 W = 0, over beta^3
            rows[..., r, :] = np.concatenate([mu * b, 0 * b, 0 * b, 1 + 0 * b], -1) / (1 + mu * b)
        if row == (0, 0, 1, 0) and eta:  # W'' - eta beta^4 W' = 0, over beta^2
            rows[..., r, :] = np.concatenate([0 * b, -eta * b**3, 1 + 0 * b, 0 * b], -1) / (
                1 + eta * b**3
            )
    return rows


def _matrix(
    beta: np.ndarray, left: str, right: str, mu: float, eta: float, small: bool
) -> np.ndarray:
    """The characteristic matrix: Krylov-Duncan basis (2 x 2) if ``small``, else bounded (4 x 4)."""
    beta = np.asarray(beta, dtype=float)
    right_rows = _end_rows(right, beta, mu, eta)
    if small:
        d1 = _kd_derivatives(beta)[..., :, list(_KD_LEFT[left])]  # (..., 4, 2)
        return right_rows @ d1
    d0 = _bounded_derivatives(beta[..., None], np.zeros(4))[..., 0, :, :]
    d1 = _bounded_derivatives(beta[..., None], np.ones(4))[..., 0, :, :]
    left_rows = np.broadcast_to(np.array(_CONDITIONS[left], float), (*beta.shape, 2, 4))
    return np.concatenate([left_rows @ d0, right_rows @ d1], axis=-2)


def _characteristic(
    beta: np.ndarray, left: str, right: str, mu: float, eta: float, small: bool
) -> np.ndarray:
    """The characteristic function (a determinant of order-one entries) in one basis."""
    return np.linalg.det(_matrix(beta, left, right, mu, eta, small))


def bisect(function, lower: np.ndarray, upper: np.ndarray, iterations: int = 64) -> np.ndarray:
    """Roots of ``function`` in the brackets [lower, upper] (sign change), all at once.

    Each step halves every bracket; 64 steps reach the spacing of doubles from any bracket
    narrower than ~1e3 times the root.
    """
    lo, hi = np.array(lower, dtype=float), np.array(upper, dtype=float)
    f_lo = function(lo)
    for _ in range(iterations):
        mid = 0.5 * (lo + hi)
        done = (mid == lo) | (mid == hi)
        if np.all(done):
            break
        f_mid = function(mid)
        left = np.sign(f_mid) == np.sign(f_lo)
        lo = np.where(left, mid, lo)
        f_lo = np.where(left, f_mid, f_lo)
        hi = np.where(left, hi, mid)
    return 0.5 * (lo + hi)


def beta_roots(
    count: int, left: str = "clamped", right: str = "free", mu: float = 0.0, eta: float = 0.0
) -> np.ndarray:
    """The first ``count`` nonzero roots beta_n L of a beam's characteristic equation.

    Parameters
    ----------
    count : int
        Number of elastic modes (rigid-body modes, beta = 0, are not counted).
    left, right : {"clamped", "pinned", "free", "sliding"}
        End conditions at x = 0 and x = L.
    mu, eta : float
        Tip mass over beam mass, M / (m L), and tip inertia over m L^3, at x = L.

    Returns
    -------
    ndarray, shape (count,)
        beta_n L, ascending (omega_n = (beta_n L)^2 sqrt(EI / (m L^4))).

    Examples
    --------
    >>> np.round(beta_roots(3), 8)  # cantilever, Blevins Table 8-1
    array([1.87510407, 4.69409113, 7.85475744])
    """
    return _beta_roots(int(count), left, right, float(mu), float(eta)).copy()


@functools.lru_cache(maxsize=256)
def _beta_roots(count: int, left: str, right: str, mu: float, eta: float) -> np.ndarray:
    """:func:`beta_roots`, kept per process: a model rebuilt (a wing's basis at each Mach
    number, each point of a sweep) asks for the same roots again, and each search costs
    about 64 bisection steps of small determinants."""
    # a grid much finer than the root spacing: geometric near 0, then pi/32 steps; each side
    # of SPLIT in its own basis (their characteristic functions differ by a factor)
    low = np.concatenate([np.geomspace(1e-6, 0.25, 40), np.arange(0.25, SPLIT, math.pi / 32)])
    low = np.append(low[low < SPLIT], SPLIT)
    top = (count + 3) * math.pi
    while True:
        brackets = []
        high = np.arange(SPLIT, top, math.pi / 32)
        for small, grid in ((True, low), (False, high)):
            values = _characteristic(grid, left, right, mu, eta, small)
            sign = np.where(values >= 0, 1, -1)
            change = np.nonzero(sign[:-1] != sign[1:])[0]
            brackets += [(grid[i], grid[i + 1], small) for i in change]
        if len(brackets) >= count:
            break
        top *= 2
    lo, hi, small = (np.array(v) for v in zip(*brackets[:count], strict=True))
    roots = np.empty(lo.size)
    for side in (True, False):
        pick = small == side
        if np.any(pick):
            roots[pick] = bisect(
                lambda b, s=side: _characteristic(b, left, right, mu, eta, s), lo[pick], hi[pick]
            )
    return roots


@dataclass(frozen=True)
class BeamModes:
    """Closed-form modes of a uniform beam: roots, and the shapes' coefficients.

    ``shape(x)`` and ``slope(x)`` give the mass-normalized mode shapes [1/sqrt(kg)] and their
    slopes [1/(m sqrt(kg))] at positions x [m], one row per mode.
    """

    beta_l: np.ndarray
    length: float
    mass_per_length: float
    left: str
    right: str
    tip_mass: float
    tip_inertia: float
    coefficients: np.ndarray  # (modes, 4): bounded basis, or Krylov-Duncan for beta <= SPLIT
    rigid: np.ndarray  # (modes, 2): a + b xi for rigid-body modes (zero rows otherwise)

    def pairs(self, index: np.ndarray, x: np.ndarray, order: int = 0) -> np.ndarray:
        """The ``order``-th derivative of mode ``index[i]`` at ``x[i]``, for every i."""
        index = np.asarray(index)
        xi = np.asarray(x, dtype=float) / self.length
        beta = self.beta_l[index]
        c = self.coefficients[index]
        t = beta * xi
        small = beta <= SPLIT
        out = np.empty(t.shape)
        # bounded basis: D^k cos t = cos(t + k pi/2), D^k sin t = sin(t + k pi/2)
        big = ~small
        tb, cb, bb = t[big], c[big], beta[big]
        shift = order * math.pi / 2
        out[big] = (
            cb[:, 0] * np.cos(tb + shift)
            + cb[:, 1] * np.sin(tb + shift)
            + cb[:, 2] * (-1) ** order * np.exp(-tb)
            + cb[:, 3] * np.exp(tb - bb)
        )
        if np.any(small):
            d = _kd_derivatives(t[small])[:, order, :]
            out[small] = np.sum(d * c[small], axis=1)
        out *= (np.where(beta > 0, beta, 1.0) / self.length) ** order
        rigid = beta == 0
        if np.any(rigid):
            a, b = self.rigid[index[rigid], 0], self.rigid[index[rigid], 1]
            out[rigid] = [a + b * xi[rigid], b / self.length, 0.0 * a][min(order, 2)]
        return out

    @property
    def closed_form_nodes(self) -> Any:
        """``nodes(i)`` for ends pinned or sliding without a tip body (modes sin or cos of
        beta x / L), else None: the nodes are then found as roots of the shape."""
        ends = (self.left, self.right)
        if self.tip_mass or self.tip_inertia or any(e not in ("pinned", "sliding") for e in ends):
            return None
        from .rod import sine_nodes

        phase = 0.0 if self.left == "pinned" else math.pi / 2  # sin, or cos
        return lambda i: sine_nodes(float(self.beta_l[i]), phase, self.length)

    def _values(self, x: np.ndarray, order: int) -> np.ndarray:
        x = np.asarray(x, dtype=float)
        index = np.repeat(np.arange(self.beta_l.size), x.size)
        return self.pairs(index, np.tile(x, self.beta_l.size), order).reshape(
            self.beta_l.size, x.size
        )

    def select(self, index: int | np.ndarray) -> BeamModes:
        """Mode ``index`` alone, or the modes at an array of indices, in its order."""
        part = slice(index, index + 1) if np.ndim(index) == 0 else index
        return replace(
            self,
            beta_l=self.beta_l[part],
            coefficients=self.coefficients[part],
            rigid=self.rigid[part],
        )

    def shape(self, x: np.ndarray) -> np.ndarray:
        """Mode shapes W_n(x), mass-normalized: rows are modes."""
        return self._values(x, 0)

    def slope(self, x: np.ndarray) -> np.ndarray:
        """Slopes W_n'(x)."""
        return self._values(x, 1)

    def curvature(self, x: np.ndarray) -> np.ndarray:
        """Curvatures W_n''(x) (bending moment / EI)."""
        return self._values(x, 2)


def _quadrature(beta_max: float) -> tuple[np.ndarray, np.ndarray]:
    """Gauss-Legendre nodes and weights on [0, 1], panels no longer than a half wave / 2."""
    panels = max(4, math.ceil(2 * beta_max / math.pi))
    edges = np.linspace(0.0, 1.0, panels + 1)
    x, w = _GAUSS
    half = np.diff(edges)[:, None] / 2
    nodes = (edges[:-1, None] + half * (x[None, :] + 1)).ravel()
    return nodes, (half * w[None, :]).ravel()


def beam_modes(
    count: int,
    length: float,
    mass_per_length: float,
    left: str = "clamped",
    right: str = "free",
    tip_mass: float = 0.0,
    tip_inertia: float = 0.0,
) -> BeamModes:
    """The lowest ``count`` modes of a uniform Euler-Bernoulli beam, rigid-body modes first.

    Parameters
    ----------
    count : int
        Number of modes, rigid-body ones included.
    length : float [m]
    mass_per_length : float [kg/m]
    left, right : {"clamped", "pinned", "free", "sliding"}
    tip_mass : float [kg], tip_inertia : float [kg m^2]
        A rigid body at x = L (its inertia about the beam's axis of bending).

    Returns
    -------
    BeamModes
        beta_n L and the mass-normalized shapes (module docstring). A free-free beam's two
        rigid-body modes are a translation and a rotation about the centre of mass.
    """
    m_beam = mass_per_length * length
    mu, eta = tip_mass / m_beam, tip_inertia / (m_beam * length**2)
    rigid = min(rigid_body_count(left, right), count)
    betas = beta_roots(count - rigid, left, right, mu, eta) if count > rigid else np.empty(0)
    coefficients = np.zeros((betas.size, 4))
    for small in (True, False):
        side = (betas <= SPLIT) == small
        if np.any(side):
            a = _matrix(betas[side], left, right, mu, eta, small)
            if small:  # Krylov-Duncan: the two free coefficients
                pick = np.argmax(np.linalg.norm(a, axis=-1), axis=-1)
                row = a[np.arange(a.shape[0]), pick]
                c = np.zeros((a.shape[0], 4))
                c[:, list(_KD_LEFT[left])] = np.stack([row[:, 1], -row[:, 0]], -1)
            else:
                c = np.linalg.svd(a)[2][:, -1, :]
            coefficients[side] = c
    beta_l = np.concatenate([np.zeros(rigid), betas])
    coefficients = np.concatenate([np.zeros((rigid, 4)), coefficients])
    rigid_shapes = np.zeros((beta_l.size, 2))
    if rigid == 1:  # w = 1 (translation) or w = xi - xi_0 (rotation about the one pin)
        pin = 0.0 if left in ("pinned", "clamped") else 1.0
        translation = left in ("free", "sliding") and right in ("free", "sliding")
        rigid_shapes[0] = (1.0, 0.0) if translation else (-pin, 1.0)
    elif rigid == 2:
        rigid_shapes[:2] = ((1.0, 0.0), (0.0, 1.0))
    modes = BeamModes(
        beta_l,
        length,
        mass_per_length,
        left,
        right,
        tip_mass,
        tip_inertia,
        coefficients,
        rigid_shapes,
    )
    # unit modal mass (and, for two rigid modes, M-orthogonal: Gram-Schmidt)
    nodes, weights = _quadrature(float(beta_l.max(initial=0.0)))
    shapes = modes.shape(nodes * length)
    tip = modes.shape(np.array([length]))[:, 0]
    tip_slope = modes.slope(np.array([length]))[:, 0]

    def inner(i: int, j: int) -> float:
        return (
            mass_per_length * length * np.sum(weights * shapes[i] * shapes[j])
            + tip_mass * tip[i] * tip[j]
            + tip_inertia * tip_slope[i] * tip_slope[j]
        )

    if rigid == 2:  # rotation about the centre of mass: orthogonal to the translation
        c = inner(1, 0) / inner(0, 0)
        for array in (rigid_shapes, shapes, tip, tip_slope):
            array[1] -= c * array[0]
    masses = (
        mass_per_length * length * (shapes**2 @ weights)
        + tip_mass * tip**2
        + tip_inertia * tip_slope**2
    )
    sign = _sign_at_left(modes)
    scale = sign / np.sqrt(masses)
    return BeamModes(
        beta_l,
        length,
        mass_per_length,
        left,
        right,
        tip_mass,
        tip_inertia,
        coefficients * scale[:, None],
        rigid_shapes * scale[:, None],
    )


def _sign_at_left(modes: BeamModes) -> np.ndarray:
    """+1 or -1 per mode: the first nonzero of W(0), W'(0), W''(0), W'''(0) made positive."""
    zero = np.array([0.0])
    values = np.stack([modes._values(zero, k)[:, 0] for k in range(4)], axis=1)
    values = values / np.maximum(1.0, modes.beta_l / modes.length)[:, None] ** np.arange(4)
    scale = np.max(np.abs(values), axis=1, keepdims=True)
    first = np.argmax(np.abs(values) > 1e-8 * scale, axis=1)
    sign = np.sign(values[np.arange(values.shape[0]), first])
    return np.where(sign == 0, 1.0, sign)


def timoshenko_pinned_frequencies(
    count: int,
    length: float,
    bending_stiffness: float,
    shear_stiffness: float,
    mass_per_length: float,
    rotary_inertia: float,
) -> np.ndarray:
    r"""Bending frequencies of a pinned-pinned Timoshenko beam, in closed form [rad/s].

    With w = W sin(k x), psi = Psi cos(k x), k = n pi / L, the two Timoshenko equations
    kGA (w'' - psi') = rho A w_tt and EI psi'' + kGA (w' - psi) = rho I psi_tt give

    .. math::

        (\rho A\,\omega^2 - \kappa G A\,k^2)(\rho I\,\omega^2 - EI\,k^2 - \kappa G A)
        = (\kappa G A\,k)^2

    a quadratic in omega^2 whose lower root is the bending mode n (Han, Benaroya & Wei,
    *J. Sound Vib.* 225 (1999) 935, eq. 53; Rao, *Vibration of Continuous Systems*, 2007,
    section 11.12).

    Parameters
    ----------
    count : int
    length : float [m]
    bending_stiffness : float [N m^2] (EI)
    shear_stiffness : float [N] (kappa G A)
    mass_per_length : float [kg/m] (rho A)
    rotary_inertia : float [kg m] (rho I, mass moment of inertia per unit length)

    Examples
    --------
    >>> w = timoshenko_pinned_frequencies(1, 1.0, 1.0, 1e12, 1.0, 1e-12)
    >>> round(float(w[0] / np.pi**2), 6)  # slender: the Euler-Bernoulli (pi/L)^2 sqrt(EI/m)
    1.0
    """
    k = np.arange(1, count + 1) * math.pi / length
    a = mass_per_length * rotary_inertia
    b = -(
        mass_per_length * (bending_stiffness * k**2 + shear_stiffness)
        + rotary_inertia * shear_stiffness * k**2
    )
    c = shear_stiffness * bending_stiffness * k**4
    if a == 0:  # no rotary inertia: the equation is linear in omega^2
        return np.sqrt(-c / b)
    disc = np.sqrt(b * b - 4 * a * c)
    lower = 2 * c / (-b + disc)  # the smaller root, without cancellation
    return np.sqrt(lower)
