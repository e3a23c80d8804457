r"""The uniform Timoshenko beam in closed form, for every combination of end conditions.

::

    kappa G A (w'' - psi') = rho A w_tt            (shear force)
    E I psi'' + kappa G A (w' - psi) = rho I psi_tt (bending moment)

w the deflection, psi the rotation of the section (Timoshenko 1921; Huang, *J. Appl. Mech.*
28 (1961) 579; Han, Benaroya & Wei, *J. Sound Vib.* 225 (1999) 935, sections 5-6). With
xi = x / L, w = L W(xi) cos(omega t), psi = Psi(xi) cos(omega t) and

.. math::

    \Omega^2 = \frac{\rho A \omega^2 L^4}{EI},\quad r^2 = \frac{\rho I}{\rho A L^2},\quad
    s^2 = \frac{EI}{\kappa G A L^2},\quad R = \Omega^2 s^2,

solutions exp(sqrt(sigma) xi) need s^2 sigma^2 + R (r^2 + s^2) sigma + R (r^2 R - 1) = 0:
two real roots sigma_1 < 0 (a travelling wave, cos and sin) and sigma_2, positive (decaying,
cosh and sinh) below the cutoff omega_c = sqrt(kappa G A / rho I) (r^2 R = 1) and negative
above it: there the second (shear) spectrum begins (Traill-Nash & Collar, *Q. J. Mech. Appl.
Math.* 6 (1953) 186). For each root the pair

    A:  Psi = C(u),  W = q S(u);       B:  Psi = S(u),  W = Q C(u)

with u = xi - 1/2, C = cosh(sqrt(sigma) u), S = sinh(sqrt(sigma) u) / sqrt(sigma) (cos and
sin / sqrt(-sigma) for sigma < 0), Q = r^2 + s^2 sigma / R = 1 / (sigma + R) and q = sigma Q
solves both equations, and stays independent through sigma = 0 (at the cutoff it is
Psi = 1, W = 0 and Psi = u, W = r^2). Centred on the mid-span and divided by cosh(sqrt(sigma)
/ 2), every member is bounded at any mode number. Each end gives two conditions:

    clamped  W = 0, Psi = 0        pinned   W = 0, Psi' = 0 (no moment)
    free     Psi' = 0, W' = Psi    sliding  Psi = 0, W' = Psi (no shear force)

and the determinant of the 4 x 4 matrix they make (each column divided by its solution's
size along the span, a positive factor that moves no root) is the frequency equation of
Huang (1961) and Han, Benaroya & Wei (1999, section 6) in a form free of overflow. Its
roots are bracketed on a grid in omega that steps each travelling wavenumber by at most
pi / 64 (both branches of the dispersion relation
r^2 s^2 Omega^4 - (1 + (r^2 + s^2) beta^2) Omega^2 + beta^4 = 0, Han et al. eq. 53), and
each local minimum of |det| between brackets is searched for a close pair of roots; then
refined by bisection. The pinned-pinned beam has W = sin(n pi xi) and the dispersion
relation at beta = n pi gives both spectra in closed form, including the n = 0 mode at the
cutoff (W = 0, Psi uniform: the section rocks in pure shear, which the pinned ends allow).
Shapes are normalized to int (rho A w^2 + rho I psi^2) dx = 1.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .euler_bernoulli import _quadrature, bisect, rigid_body_count

__all__ = ["TimoshenkoModes", "timoshenko_modes", "timoshenko_pinned_spectrum"]

# condition rows on (W, W', Psi, Psi') at an end
_ROWS = {
    "clamped": ((1, 0, 0, 0), (0, 0, 1, 0)),
    "pinned": ((1, 0, 0, 0), (0, 0, 0, 1)),
    "free": ((0, 0, 0, 1), (0, 1, -1, 0)),
    "sliding": ((0, 0, 1, 0), (0, 1, -1, 0)),
}
_GRID_STEP = math.pi / 64


@dataclass(frozen=True)
class _Parameters:
    r2: float  # rho I / (rho A L^2)
    s2: float  # EI / (kappa G A L^2)

    def roots(self, omega2: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """sigma_1 < sigma_2 at Omega^2 (stable quadratic), and R = Omega^2 s^2."""
        r = omega2 * self.s2
        a, b, c = self.s2, r * (self.r2 + self.s2), r * (self.r2 * r - 1)
        disc = np.sqrt(b * b - 4 * a * c)
        first = (-b - disc) / (2 * a)
        return first, c / (a * first), r

    def branches(self, beta: np.ndarray) -> tuple[np.ndarray, np.ndarray | None]:
        """Omega^2 of a travelling wave of wavenumber beta: flexural and shear branches."""
        b = 1 + (self.r2 + self.s2) * beta**2
        d = np.sqrt(b * b - 4 * self.r2 * self.s2 * beta**4)
        low = 2 * beta**4 / (b + d)
        high = (b + d) / (2 * self.r2 * self.s2) if self.r2 > 0 else None
        return low, high


def _pair(sigma: np.ndarray, u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """C(u) and S(u) of one root, divided by cosh(sqrt(sigma) / 2) when sigma > 0."""
    sigma, u = np.broadcast_arrays(np.asarray(sigma, float), np.asarray(u, float))
    c, s = np.empty(sigma.shape), np.empty(sigma.shape)
    grows = sigma > 0
    alpha, v = np.sqrt(sigma[grows]), u[grows]
    au = np.abs(v)
    grow = np.exp(alpha * (au - 0.5))  # <= 1
    den = 1 + np.exp(-alpha)
    c[grows] = grow * (1 + np.exp(-2 * alpha * au)) / den
    s[grows] = np.sign(v) * grow * -np.expm1(-2 * alpha * au) / (alpha * den)
    waves = ~grows
    beta, v = np.sqrt(-sigma[waves]), u[waves]
    c[waves] = np.cos(beta * v)
    small = beta * np.abs(v) < 1e-8  # sin(beta u) / beta -> u (sigma = 0 at the cutoff)
    s[waves] = np.where(small, v, np.sin(beta * v) / np.where(small, 1.0, beta))
    return c, s


def _fields(p: _Parameters, omega2: np.ndarray, u: np.ndarray) -> np.ndarray:
    """(W, W', Psi, Psi') of the four basis solutions: shape (..., 4 fields, 4 solutions)."""
    s1, s2, r = p.roots(omega2)
    columns = []
    for sigma in (s1, s2):
        big_q = p.r2 + p.s2 * sigma / r
        q = sigma * big_q
        c, s = _pair(sigma, u)
        columns.append(np.stack([q * s, q * c, c, sigma * s], -1))  # A
        columns.append(np.stack([big_q * c, q * s, s, c], -1))  # B
    return np.stack(columns, -1)


def _raw_matrix(p: _Parameters, omega2: np.ndarray, left: str, right: str) -> np.ndarray:
    f0 = _fields(p, omega2, np.full(omega2.shape, -0.5))
    f1 = _fields(p, omega2, np.full(omega2.shape, 0.5))
    return np.concatenate(
        [np.array(_ROWS[left], float) @ f0, np.array(_ROWS[right], float) @ f1], axis=-2
    )


def _column_scale(p: _Parameters, omega2: np.ndarray) -> np.ndarray:
    """A size of each basis solution over the span (|W| + |W'| + |Psi| + |Psi'| at most),
    independent of its end values: the end values vanish at the roots where that solution
    is the mode, so they cannot scale it."""
    s1, s2, r = p.roots(omega2)
    out = []
    for sigma in (s1, s2):
        big_q = np.abs(p.r2 + p.s2 * sigma / r)
        q = np.abs(sigma) * big_q
        smax = np.minimum(0.5, 1 / np.sqrt(np.maximum(np.abs(sigma), 1e-300)))
        out += [1 + q * (1 + smax) + np.abs(sigma) * smax, big_q + q * smax + smax + 1]
    return np.stack(out, -1)


def _matrix(p: _Parameters, omega2: np.ndarray, left: str, right: str) -> np.ndarray:
    """The 4 x 4 end-condition matrix, each column divided by its solution's size."""
    omega2 = np.asarray(omega2, float)
    return _raw_matrix(p, omega2, left, right) / _column_scale(p, omega2)[..., None, :]


def _characteristic(p: _Parameters, omega2: np.ndarray, left: str, right: str) -> np.ndarray:
    return np.linalg.det(_matrix(p, omega2, left, right))


def _grid(p: _Parameters, beta_max: float) -> tuple[np.ndarray, float]:
    """Omega^2 stepping both wavenumbers by at most _GRID_STEP, and the largest Omega^2 where
    that holds."""
    beta = np.concatenate([np.geomspace(2e-2, 0.5, 12)[:-1], np.arange(0.5, beta_max, _GRID_STEP)])
    low, high = p.branches(beta)
    top = float(low[-1])
    points = [low] + ([high[high < top]] if high is not None else [])
    return np.unique(np.concatenate(points)), top


def _close_pairs(f, grid: np.ndarray, values: np.ndarray) -> list[tuple[float, float]]:
    """Brackets of two roots within one grid step: local minima of |f| (no sign change)
    where a golden-section search of f * sign finds the other sign."""
    v = values * np.sign(values)
    inner = (
        np.flatnonzero(
            (v[1:-1] < v[:-2])
            & (v[1:-1] < v[2:])
            & (np.sign(values[:-2]) == np.sign(values[1:-1]))
            & (np.sign(values[2:]) == np.sign(values[1:-1]))
        )
        + 1
    )
    if inner.size == 0:
        return []
    sign = np.sign(values[inner])
    a, b = grid[inner - 1], grid[inner + 1]
    g = (math.sqrt(5) - 1) / 2
    for _ in range(60):
        c, d = b - g * (b - a), a + g * (b - a)
        fc, fd = sign * f(c), sign * f(d)
        a, b = np.where(fc < fd, a, c), np.where(fc < fd, d, b)
    mid = 0.5 * (a + b)
    crossed = sign * f(mid) < 0
    out = []
    for lo, m, hi in zip(
        grid[inner - 1][crossed], mid[crossed], grid[inner + 1][crossed], strict=True
    ):
        out += [(lo, m), (m, hi)]
    return out


def _frequency_roots(p: _Parameters, left: str, right: str, count: int) -> np.ndarray:
    """The lowest ``count`` elastic Omega^2 (module docstring)."""

    def f(x):
        return _characteristic(p, x, left, right)

    beta_max = (count + 3) * math.pi
    while True:
        grid, top = _grid(p, beta_max)
        values = f(grid)
        sign = np.where(values >= 0, 1, -1)
        change = np.flatnonzero(sign[:-1] != sign[1:])
        brackets = [(grid[i], grid[i + 1]) for i in change]
        brackets += _close_pairs(f, grid, values)
        brackets = [b for b in sorted(brackets) if b[1] <= top]
        if len(brackets) >= count:
            break
        beta_max *= 2
    lo, hi = (np.array(v) for v in zip(*brackets[:count], strict=True))
    return bisect(f, lo, hi)


def timoshenko_pinned_spectrum(count: int, r2: float, s2: float) -> tuple[np.ndarray, np.ndarray]:
    r"""Omega^2 of the pinned-pinned beam, both spectra sorted, and each mode's n.

    For beta = n pi both roots of r^2 s^2 Omega^4 - (1 + (r^2 + s^2) beta^2) Omega^2 +
    beta^4 = 0 (Han, Benaroya & Wei 1999, eq. 53) are modes; so is n = 0 of the second
    spectrum, Omega^2 = 1 / (r^2 s^2) (the cutoff), when there is rotary inertia.
    """
    p = _Parameters(r2, s2)
    n = np.arange(1, count + 1)
    low, high = p.branches(n * math.pi)
    values, index = [low], [n]
    if high is not None:
        values += [[1 / (r2 * s2)], high]
        index += [[0], n]
    values, index = np.concatenate(values), np.concatenate(index)
    order = np.argsort(values, kind="stable")[:count]
    return values[order], index[order]


@dataclass(frozen=True)
class TimoshenkoModes:
    """Closed-form modes of a uniform Timoshenko beam (module docstring).

    ``shape(x)`` is the deflection w [1/sqrt(kg)] and ``slope(x)`` the section rotation psi
    (what a moment works on), both mass-normalized, one row per mode.
    """

    omega: np.ndarray  # [rad/s]
    omega2: np.ndarray  # nondimensional Omega^2 (0 for a rigid-body mode)
    length: float
    parameters: _Parameters
    coefficients: np.ndarray  # (modes, 4) on the basis of _fields
    rigid: np.ndarray  # (modes, 2): w = L (a + b xi), psi = b for rigid-body modes
    wavenumber: np.ndarray | None = None  # pinned-pinned: n of each mode (w = sin n pi xi)

    def _evaluate(self, index: np.ndarray, x: np.ndarray, field: int) -> np.ndarray:
        xi = np.asarray(x, float) / self.length
        om2 = self.omega2[index]
        elastic = om2 > 0
        out = np.zeros(xi.shape)
        if np.any(elastic):
            # W (field 0) or Psi (field 2) alone, the roots once per mode (not per point)
            p = self.parameters
            s1, s2, r = p.roots(np.where(self.omega2 > 0, self.omega2, 1.0))
            pick, u = index[elastic], xi[elastic] - 0.5
            columns = []
            for sigma in (s1[pick], s2[pick]):
                big_q = p.r2 + p.s2 * sigma / r[pick]
                c, sh = _pair(sigma, u)
                columns += [sigma * big_q * sh, big_q * c] if field == 0 else [c, sh]
            f = np.stack(columns, -1)
            out[elastic] = np.sum(f * self.coefficients[pick], axis=-1)
            if field == 0:
                out[elastic] *= self.length
        a, b = self.rigid[index, 0], self.rigid[index, 1]
        rigid = ~elastic
        out[rigid] = (self.length * (a + b * xi) if field == 0 else b)[rigid]
        return out

    def pairs(self, index: np.ndarray, x: np.ndarray) -> np.ndarray:
        """w of mode ``index[i]`` at ``x[i]``, for every i."""
        return self._evaluate(np.asarray(index), np.asarray(x, float), 0)

    def _rows(self, x: np.ndarray, field: int) -> np.ndarray:
        x = np.asarray(x, float)
        n = self.omega.size
        index = np.repeat(np.arange(n), x.size)
        return self._evaluate(index, np.tile(x, n), field).reshape(n, x.size)

    def shape(self, x: np.ndarray) -> np.ndarray:
        """Deflections w_n(x)."""
        return self._rows(x, 0)

    def slope(self, x: np.ndarray) -> np.ndarray:
        """Section rotations psi_n(x)."""
        return self._rows(x, 2)

    @property
    def closed_form_nodes(self):
        """Pinned-pinned: w = sin(n pi x / L), nodes at j L / n (none for n = 0, w = 0)."""
        if self.wavenumber is None:
            return None
        from .rod import sine_nodes

        return lambda i: sine_nodes(float(self.wavenumber[i]) * math.pi, 0.0, self.length)


def timoshenko_modes(
    count: int,
    length: float,
    bending_stiffness: float,
    shear_stiffness: float,
    mass_per_length: float,
    rotary_inertia: float,
    left: str,
    right: str,
) -> TimoshenkoModes:
    """The lowest ``count`` modes (rigid-body ones first) of a uniform Timoshenko beam.

    Parameters
    ----------
    count : int
    length : float [m]
    bending_stiffness : float [N m^2] (EI)
    shear_stiffness : float [N] (kappa G A)
    mass_per_length : float [kg/m] (rho A)
    rotary_inertia : float [kg m] (rho I; 0 leaves it out)
    left, right : {"clamped", "pinned", "free", "sliding"}

    Returns
    -------
    TimoshenkoModes
        Both spectra, sorted by frequency (module docstring).
    """
    p = _Parameters(
        rotary_inertia / (mass_per_length * length**2),
        bending_stiffness / (shear_stiffness * length**2),
    )
    scale = bending_stiffness / (mass_per_length * length**4)  # omega^2 = Omega^2 scale
    rigid = min(rigid_body_count(left, right), count)
    elastic = count - rigid
    wavenumber = None
    if (left, right) == ("pinned", "pinned"):
        omega2, wavenumber = timoshenko_pinned_spectrum(elastic, p.r2, p.s2)
    else:
        omega2 = _frequency_roots(p, left, right, elastic) if elastic else np.empty(0)
    coefficients = np.zeros((elastic, 4))
    if elastic:
        m = _matrix(p, omega2, left, right)
        coefficients = np.linalg.svd(m)[2][:, -1, :] / _column_scale(p, omega2)
    rigid_shapes = np.zeros((count, 2))
    if rigid == 1:  # translation, or rotation about the one pin
        pin = 0.0 if left in ("pinned", "clamped") else 1.0
        translation = left in ("free", "sliding") and right in ("free", "sliding")
        rigid_shapes[0] = (1.0, 0.0) if translation else (-pin, 1.0)
    elif rigid == 2:
        rigid_shapes[:2] = ((1.0, 0.0), (-0.5, 1.0))  # about the centre of mass
    modes = TimoshenkoModes(
        np.sqrt(np.concatenate([np.zeros(rigid), omega2]) * scale),
        np.concatenate([np.zeros(rigid), omega2]),
        length,
        p,
        np.concatenate([np.zeros((rigid, 4)), coefficients]),
        rigid_shapes,
        None if wavenumber is None else np.concatenate([np.zeros(rigid, int), wavenumber]),
    )
    # unit modal mass, and the sign: w just right of x = 0 positive (psi where w is nil)
    waves = math.sqrt(np.max(-p.roots(np.array([omega2.max(initial=1.0)]))[0]))
    nodes, weights = _quadrature(waves)  # panels shorter than the shortest half wave
    nodes, weights = nodes * length, weights * length
    w, psi = modes.shape(nodes), modes.slope(nodes)
    mass = (mass_per_length * w**2 + rotary_inertia * psi**2) @ weights
    near = np.array([1e-3 * length])
    lead = np.where(
        np.abs(modes.shape(near)[:, 0]) > 1e-9 * np.max(np.abs(w), axis=1),
        modes.shape(near)[:, 0],
        modes.slope(near)[:, 0],
    )
    factor = np.where(lead < 0, -1.0, 1.0) / np.sqrt(mass)
    return TimoshenkoModes(
        modes.omega,
        modes.omega2,
        length,
        p,
        modes.coefficients * factor[:, None],
        rigid_shapes * factor[:, None],
        modes.wavenumber,
    )
