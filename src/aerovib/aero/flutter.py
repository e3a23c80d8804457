r"""The flutter solver: p, k and p-k methods on a generalized aerodynamic matrix Q(k).

One solver for every aeroelastic model, in any coordinates x (the plunge and pitch of a
typical section, or the modal coordinates of a wing)::

    M x'' + C x' + K x = q Q(k) x        q = rho U^2 / 2,  k = omega b / U

Q(k) is the generalized aerodynamic matrix per unit dynamic pressure for harmonic motion
x = x_0 e^(i omega t) at reduced frequency k (b: the reference semichord). When the forces
are polynomial in the Laplace variable, Q = A0 + p A1 + p^2 A2 with p = s b / U (steady and
quasi-steady aerodynamics), the **p method** is exact: the eigenvalues s of

.. math:: [(M - \tfrac{\rho b^2}{2} A_2) s^2 + (C - \tfrac{\rho U b}{2} A_1) s
          + (K - q A_0)]\,\bar x = 0 .

The **k method** (V-g) adds artificial structural damping g to make the motion harmonic,
K (1 + i g) x = omega^2 [M + rho b^2 Q(k) / (2 k^2)] x, one complex eigenproblem per k
(Hodges & Pierce, *Introduction to Structural Dynamics and Aeroelasticity*, 2nd ed., 2011,
chapter 5; Bisplinghoff, Ashley & Halfman, *Aeroelasticity*, 1955, chapter 9): a mode
flutters where its g crosses zero, at U = omega b / k.

The **p-k method** (Hassig, J. Aircraft 8(11), 1971) writes Q = Q_R + i Q_I and, per speed
and per mode, iterates on k until the root s of

.. math:: [M s^2 + (C - \tfrac{\rho U b}{2} Q_I(k)/k)\,s + (K - q Q_R(k))]\,\bar x = 0

satisfies k = Im(s) b / U. At g = 0 this is the k method's equation, so the two agree at the
flutter point. Here all speeds and modes iterate at once (stacked eigenproblems), each from
the frequency and shape that a coarse continuation over 32 speeds predicts for it (the sweep
starts at U = 0 from the still-air modes: the apparent mass stays as U -> 0). Each keeps its
root by eigenvector correlation (MAC), converges by secant steps to ``tolerance`` in k, and
modes are tracked from speed to speed by MAC, not by sorting frequencies; a speed whose
roots do not continue those before it (low MAC, a jump, two modes on one root, no
convergence) is solved again by continuation. Aperiodic roots (Im s = 0) take Q_R(0) and
Q_I/k at k = 1e-6.

Every zero crossing of a mode's real part is found between the grid speeds and refined to
machine precision (Brent's method on the continued root): onsets and restabilizations, so
hump modes and several crossings are all reported. A real root through zero is divergence:
its speeds are the roots of det(K - q Q(0)) = 0, found exactly, and told apart from flutter.

Damping is reported as g = 2 Re(s) / |s| (= -2 zeta: positive is unstable), which equals the
k method's g at g = 0.
"""

from __future__ import annotations

import itertools
import math
import warnings
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np
import scipy.linalg
import scipy.optimize
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from ..results import Result, new_axes, value

__all__ = [
    "K_FLOOR",
    "Aerodynamics",
    "AeroelasticSystem",
    "FlutterConvergenceWarning",
    "FlutterResult",
    "RootSweep",
    "divergence_pressures",
    "flutter_point",
    "hysteretic_damping",
    "k_grid",
    "k_sweep",
    "p_sweep",
    "pk_sweep",
    "solve_flutter",
]

K_FLOOR = 1e-6
"""Reduced frequency at which an aperiodic root (Im s = 0) takes its aerodynamic damping."""

UNSTABLE = 1e-7
"""A root is unstable when Re s > UNSTABLE |s| (g > 2e-7): round-off is not instability.

Near a coalescence (a double eigenvalue) the round-off in s is of order sqrt(eps) |s|, so
the threshold sits above it. It only classifies the grid points: a crossing is refined to
the exact zero of Re s (or g) when that is transversal, and to the threshold only at a
coalescence, where Re s grows like sqrt(U - U_F) and the threshold moves U_F by ~1e-14.
"""

MAC_MIN = 0.9
"""Two roots at neighbouring speeds are the same mode when their MAC is at least this."""

JUMP_MAX = 0.25
"""...and when |s_i - s_{i-1}| is at most this fraction of |s|."""

COARSE = 32
"""Speeds of the sequential continuation that predicts the vectorized p-k sweep."""


FLUTTER_NOTE = (
    "dynamic (Collar's triangle: aerodynamic, elastic and inertial forces): above the flutter "
    "speed a mode draws energy from the flow and its oscillation grows (g > 0); a hump mode "
    "does so over a range of speeds only; divergence, a real root through zero, is the static "
    "limit of the same equations (no inertia)"
)


class FlutterConvergenceWarning(UserWarning):
    """A p-k point did not converge to the requested tolerance."""


@dataclass(frozen=True, eq=False)
class Aerodynamics:
    """Generalized aerodynamic forces f = q Q(k) x, per unit dynamic pressure.

    Parameters
    ----------
    matrix : callable
        ``matrix(k)`` with ``k`` an array of shape (m,) returns Q, complex, shape (m, n, n).
    polynomial : (A0, A1, A2), optional
        When Q = A0 + p A1 + p^2 A2 exactly, with p = s b / U (then Q(k) = A0 + ik A1 -
        k^2 A2): the p method can use it.
    label : str
        A name for reports (``"Theodorsen"``).
    apparent_mass : array (n, n), optional
        A2 = -lim Q(k) / k^2 as k -> oo: the still-air added mass is -rho b^2 A2 / 2, the
        limit of the aerodynamic forces as U -> 0 at a fixed frequency. Default: A2 of
        ``polynomial``, else estimated from Q(1e7).
    """

    matrix: Callable[[np.ndarray], np.ndarray]
    polynomial: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None
    label: str = ""
    apparent_mass: np.ndarray | None = None

    def still_air(self) -> np.ndarray:
        """A2, the apparent-mass matrix (see ``apparent_mass``)."""
        if self.apparent_mass is not None:
            return np.asarray(self.apparent_mass, dtype=float)
        if self.polynomial is not None:
            return self.polynomial[2]
        big = 1e7
        return -self(np.array([big]))[0].real / big**2

    @classmethod
    def from_polynomial(cls, a0: Any, a1: Any, a2: Any, label: str = "") -> Aerodynamics:
        """Aerodynamics Q(p) = A0 + p A1 + p^2 A2 (real matrices)."""
        a0, a1, a2 = (np.asarray(a, dtype=float) for a in (a0, a1, a2))

        def matrix(k: np.ndarray) -> np.ndarray:
            k = np.asarray(k, dtype=float)[..., None, None]
            return a0 + 1j * k * a1 - k**2 * a2

        return cls(matrix, (a0, a1, a2), label)

    def __call__(self, k: Any) -> np.ndarray:
        return self.matrix(np.atleast_1d(np.asarray(k, dtype=float)))


@dataclass(frozen=True, eq=False)
class AeroelasticSystem:
    """M x'' + C x' + K x = q Q(k) x: what the flutter solver needs, in any coordinates.

    Parameters
    ----------
    mass, stiffness : array (n, n)
        Structural mass (positive definite) and stiffness matrices.
    aerodynamics : Aerodynamics
        Q(k).
    semichord : float [m]
        The reference length b of k = omega b / U.
    air_density : float [kg/m^3]
    damping : array (n, n), optional
        Structural viscous damping C.
    coordinates : tuple of str
        Names of the coordinates x.
    scales : array (n,), optional
        Typical sizes of the coordinates, so that mode shapes are compared (MAC) in
        comparable units: ``(b, 1)`` for plunge [m] and pitch [rad].
    reference_frequency : float [rad/s], optional
        omega_ref of the speed ratio U / (b omega_ref); default the highest in-vacuo one.
    mode_names : tuple of str, optional
        A name per in-vacuo mode (lowest first).
    hysteretic : array (n, n), optional
        Structural (hysteretic) damping G: the stiffness is K + iG in harmonic motion
        (:func:`hysteretic_damping`); the k method takes it as it is, the p-k method as the
        equivalent viscous damping G / omega at the root's frequency.
    """

    mass: np.ndarray
    stiffness: np.ndarray
    aerodynamics: Aerodynamics
    semichord: float
    air_density: float
    damping: np.ndarray | None = None
    coordinates: tuple[str, ...] = ()
    scales: np.ndarray | None = None
    reference_frequency: float | None = None
    mode_names: tuple[str, ...] = ()
    hysteretic: np.ndarray | None = None
    _cache: dict = field(default_factory=dict, repr=False)

    @property
    def n(self) -> int:
        return self.mass.shape[0]

    @property
    def damping_matrix(self) -> np.ndarray:
        return np.zeros((self.n, self.n)) if self.damping is None else np.asarray(self.damping)

    @property
    def coordinate_scales(self) -> np.ndarray:
        return np.ones(self.n) if self.scales is None else np.asarray(self.scales, dtype=float)

    def vacuum_modes(self) -> tuple[np.ndarray, np.ndarray]:
        """In-vacuo natural frequencies [rad/s] (ascending) and mode shapes (columns)."""
        if "modes" not in self._cache:
            w2, phi = scipy.linalg.eigh(self.stiffness, self.mass)
            self._cache["modes"] = (np.sqrt(np.clip(w2, 0, None)), phi)
        return self._cache["modes"]

    @property
    def still_air_mass(self) -> np.ndarray:
        """M - rho b^2 A2 / 2: the structure with the air's apparent mass (the U -> 0 limit)."""
        a2 = self.aerodynamics.still_air()
        return self.mass - 0.5 * self.air_density * self.semichord**2 * a2

    def still_air_modes(self) -> tuple[np.ndarray, np.ndarray]:
        """Natural frequencies [rad/s] and mode shapes at U -> 0 (apparent mass included).

        The sweeps start from these: at a small speed the forces keep the apparent mass
        (q k^2 = rho omega^2 b^2 / 2), so a light structure is far from its in-vacuo modes.
        """
        if "still" not in self._cache:
            w2, phi = scipy.linalg.eigh(self.stiffness, self.still_air_mass)
            self._cache["still"] = (np.sqrt(np.clip(w2, 0, None)), phi)
        return self._cache["still"]

    @property
    def omega_ref(self) -> float:
        return self.reference_frequency or float(self.vacuum_modes()[0][-1])

    @property
    def names(self) -> list[str]:
        return list(self.mode_names) or [f"mode {j + 1}" for j in range(self.n)]

    def _minv(self, still: bool = False) -> np.ndarray:
        key = "minv_still" if still else "minv"
        if key not in self._cache:
            self._cache[key] = np.linalg.inv(self.still_air_mass if still else self.mass)
        return self._cache[key]

    def _reference_shapes(self) -> np.ndarray:
        """Still-air mode shapes, scaled, one row per mode: where the tracking starts."""
        return (self.still_air_modes()[1] / self.coordinate_scales[:, None]).T.astype(complex)


def hysteretic_damping(
    mass: np.ndarray, stiffness: np.ndarray, g: float | Any
) -> np.ndarray | None:
    """G with K + iG = sum_j (1 + i g_j) omega_j^2 M phi_j phi_j^T M: the structural
    (hysteretic) damping g_j of every in-vacuo mode (Bisplinghoff, Ashley & Halfman,
    *Aeroelasticity*, 1955, chapter 9; H&P chapter 5). One number g gives G = g K.

    Returns None when every g_j is zero.
    """
    g_j = np.atleast_1d(np.asarray(g, dtype=float))
    if not np.any(g_j):
        return None
    if g_j.size == 1:
        return float(g_j[0]) * np.asarray(stiffness, dtype=float)
    w2, phi = scipy.linalg.eigh(stiffness, mass)
    if g_j.size != w2.size:
        raise ValueError(f"structural_damping needs one value per mode ({w2.size})")
    mp = mass @ phi
    return (mp * (g_j * w2)) @ mp.T


def k_grid(system: AeroelasticSystem, speed_min: float, speed_max: float, points: int):
    """Reduced frequencies of a k-method sweep, decreasing: from the highest still-air mode
    at the lowest speed (max(speed_min, speed_max / 50)) to the lowest mode at twice
    ``speed_max``. Points outside the speeds are left out of the curves
    (:func:`solve_flutter`)."""
    w = system.still_air_modes()[0]
    b = system.semichord
    lo = max(speed_min, speed_max / 50)
    return np.geomspace(2 * w[-1] * b / lo, 0.5 * max(w[0], 1e-3 * w[-1]) * b / speed_max, points)


# -- small helpers -------------------------------------------------------------------------
def _mac(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """MAC between the vectors of u (..., a, n) and of v (..., b, n): shape (..., a, b)."""
    num = np.abs(np.einsum("...an,...bn->...ab", u.conj(), v)) ** 2
    nu = np.einsum("...an,...an->...a", u.conj(), u).real
    nv = np.einsum("...bn,...bn->...b", v.conj(), v).real
    return num / np.maximum(nu[..., :, None] * nv[..., None, :], 1e-300)


def _first_order(m_inv: np.ndarray, keff: np.ndarray, ceff: np.ndarray) -> np.ndarray:
    """Stacked state matrices [[0, I], [-M^-1 K, -M^-1 C]], shape (m, 2n, 2n)."""
    m, n = keff.shape[0], keff.shape[-1]
    a = np.zeros((m, 2 * n, 2 * n))
    a[:, :n, n:] = np.eye(n)
    a[:, n:, :n] = -m_inv @ keff
    a[:, n:, n:] = -m_inv @ ceff
    return a


def _eig_candidates(a: np.ndarray, scales: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Eigenvalues, scaled displacement parts of the eigenvectors and the upper-half mask."""
    n = a.shape[-1] // 2
    lam, x = np.linalg.eig(a)
    vec = np.swapaxes(x[:, :n, :], 1, 2) / scales  # (m, 2n, n)
    return lam, vec, lam.imag >= 0


def _choose(
    lam: np.ndarray, vec: np.ndarray, mask: np.ndarray, ref: np.ndarray, prefer_unstable: bool
) -> np.ndarray:
    """Index of the candidate root that continues ``ref`` (best MAC), per row.

    With ``prefer_unstable``, of candidates whose MAC is within 0.02 of the best (two roots
    of one mode, as at a coalescence), the one with the larger real part.
    """
    mac = _mac(ref[:, None, :], vec)[:, 0, :]
    mac = np.where(mask, mac, -1.0)
    if not prefer_unstable:
        return np.argmax(mac, axis=1)
    near = mac >= mac.max(axis=1, keepdims=True) - 0.02
    return np.argmax(np.where(near, lam.real, -np.inf), axis=1)


def _take(lam: np.ndarray, vec: np.ndarray, idx: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    rows = np.arange(lam.shape[0])
    return lam[rows, idx], vec[rows, idx]


# -- p-k -----------------------------------------------------------------------------------
def _pk_state(system: AeroelasticSystem, u: np.ndarray, k: np.ndarray) -> np.ndarray:
    """p-k state matrices at speeds u (m,) and reduced frequencies k (m,)."""
    n, m = system.n, u.size
    keff = np.broadcast_to(system.stiffness, (m, n, n)).copy()
    ceff = np.broadcast_to(system.damping_matrix, (m, n, n)).copy()
    moving = u > 0
    if moving.any():
        um, km = u[moving], k[moving]
        q = system.aerodynamics(km)
        slow = km < K_FLOOR
        d = q.imag / np.where(slow, 1.0, km)[:, None, None]
        if slow.any():
            d[slow] = system.aerodynamics(np.full(slow.sum(), K_FLOOR)).imag / K_FLOOR
        rho, b = system.air_density, system.semichord
        keff[moving] -= (0.5 * rho * um**2)[:, None, None] * q.real
        ceff[moving] -= (0.5 * rho * um * b)[:, None, None] * d
        if system.hysteretic is not None:  # the equivalent viscous damping G / omega
            omega = np.maximum(km, K_FLOOR) * um / b
            ceff[moving] += system.hysteretic[None] / omega[:, None, None]
    a = _first_order(system._minv(), keff, ceff)
    if not moving.all():  # U = 0: still air, the apparent mass only
        a[~moving] = _first_order(system._minv(still=True), keff[~moving], ceff[~moving])
    return a


def _pk_iterate(
    system: AeroelasticSystem,
    u: np.ndarray,
    k0: np.ndarray,
    v0: np.ndarray,
    tolerance: float,
    max_iterations: int,
    prefer_unstable: bool = False,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """p-k roots of many (speed, mode) entries at once.

    Entry j iterates on its own k from ``k0[j]``, keeping the root that best continues the
    shape ``v0[j]`` (updated each iteration). Returns roots s, shapes, k = Im(s) b / U and
    the converged flags.
    """
    m, b = u.size, system.semichord
    scales = system.coordinate_scales
    s = np.zeros(m, complex)
    v = np.array(v0, dtype=complex)
    k = np.array(k0, dtype=float)
    k_out = np.full(m, np.inf)
    done = np.zeros(m, bool)
    still = u <= 0  # U = 0: the structure alone, one solve
    if still.any():
        lam, vec, mask = _eig_candidates(_pk_state(system, u[still], k[still]), scales)
        s[still], v[still] = _take(lam, vec, _choose(lam, vec, mask, v[still], prefer_unstable))
        done[still] = True
    k_prev = np.full(m, np.nan)
    g_prev = np.full(m, np.nan)
    for _ in range(max_iterations):
        act = np.flatnonzero(~done)
        if act.size == 0:
            break
        lam, vec, mask = _eig_candidates(_pk_state(system, u[act], k[act]), scales)
        s_a, v_a = _take(lam, vec, _choose(lam, vec, mask, v[act], prefer_unstable))
        g = np.abs(s_a.imag) * b / u[act]
        ka = k[act]
        ok = np.abs(g - ka) <= tolerance * np.maximum(g, K_FLOOR)
        s[act], v[act], k_out[act] = s_a, v_a, g
        f, f_prev = g - ka, g_prev[act] - k_prev[act]
        with np.errstate(divide="ignore", invalid="ignore"):
            secant = ka - f * (ka - k_prev[act]) / (f - f_prev)
        use = np.isfinite(secant) & (secant > 0) & (np.abs(secant - g) < 0.5 * g)
        k_prev[act], g_prev[act] = ka, g
        k[act] = np.where(use, secant, g)
        done[act] = ok
    if not done.all():
        _pk_bracket(
            system, u, k0, v0, s, v, k_out, done, tolerance, max_iterations, prefer_unstable
        )
    return s, v, k_out, done


BRACKET_GRID = np.geomspace(1e-4, 4.0, 81)
"""Grid of k / k_start on which a stalled p-k entry looks for a sign change of g(k) - k."""


def _pk_bracket(
    system, u, k0, v0, s, v, k_out, done, tolerance, max_iterations, prefer_unstable
) -> None:
    """Entries whose fixed-point iteration stalled, in place: a bracketing search.

    The iteration k <- g(k) = |Im s(k)| b / U crawls, or cycles, where f(k) = g(k) - k only
    touches zero: a heavily damped root whose p-k solution is about to vanish into a pair of
    real (aperiodic) roots. Here f is sampled on a grid from 1e-4 to 4 times the starting k
    (each sample the root continuing the entry's shape); the sign change nearest the start
    is bisected to the tolerance (in at most ``max_iterations`` halvings). Without one,
    f < 0 down to k -> 0 and the root is aperiodic at this speed: it is taken at k = K_FLOOR,
    as the iteration would after many steps.
    """
    bad = np.flatnonzero(~done)
    b = system.semichord
    scales = system.coordinate_scales
    start = np.maximum(np.where(np.isfinite(k0[bad]), k0[bad], 1.0), 1e-3)
    grid = start[:, None] * BRACKET_GRID  # (E, G)
    e, g_n = bad.size, BRACKET_GRID.size
    ref = np.repeat(np.asarray(v0)[bad], g_n, axis=0)
    uu = np.repeat(u[bad], g_n)

    def roots(uk: np.ndarray, kk: np.ndarray, shapes: np.ndarray) -> tuple:
        lam, vec, mask = _eig_candidates(_pk_state(system, uk, kk), scales)
        root, shape = _take(lam, vec, _choose(lam, vec, mask, shapes, prefer_unstable))
        return root, shape, np.abs(root.imag) * b / uk - kk

    root, shape, f = roots(uu, grid.ravel(), ref)
    root, shape, f = root.reshape(e, g_n), shape.reshape(e, g_n, -1), f.reshape(e, g_n)
    change = (np.sign(f[:, :-1]) != np.sign(f[:, 1:])) & (f[:, :-1] != 0)
    nearest = np.argmin(
        np.where(change, np.abs(np.log(BRACKET_GRID[:-1] * BRACKET_GRID[1:]) / 2), np.inf), axis=1
    )
    found = change[np.arange(e), nearest]
    rows = np.flatnonzero(found)
    lo, hi = grid[rows, nearest[rows]], grid[rows, nearest[rows] + 1]
    f_lo = f[rows, nearest[rows]]
    ref_b = shape[rows, nearest[rows]]
    for _ in range(max_iterations):
        if rows.size == 0 or np.all(hi - lo <= tolerance * hi):
            break
        mid = 0.5 * (lo + hi)
        r_m, v_m, f_m = roots(u[bad[rows]], mid, ref_b)
        left = np.sign(f_m) == np.sign(f_lo)
        lo, f_lo = np.where(left, mid, lo), np.where(left, f_m, f_lo)
        hi = np.where(left, hi, mid)
        ref_b = v_m
    if rows.size:
        r_m, v_m, f_m = roots(u[bad[rows]], 0.5 * (lo + hi), ref_b)
        idx = bad[rows]
        s[idx], v[idx], k_out[idx] = r_m, v_m, f_m + 0.5 * (lo + hi)
        done[idx] = hi - lo <= tolerance * hi
    aperiodic = np.flatnonzero(~found & np.all(f < 0, axis=1))
    if aperiodic.size:
        idx = bad[aperiodic]
        r_0, v_0, f_0 = roots(u[idx], np.full(idx.size, K_FLOOR), shape[aperiodic, 0])
        s[idx], v[idx], k_out[idx] = r_0, v_0, f_0 + K_FLOOR
        done[idx] = np.abs(f_0) <= K_FLOOR


def _pk_from(system, speed, s_start, v_start, tolerance, max_iterations, prefer_unstable=False):
    """All modes at one speed, continued from roots s_start and shapes v_start (one per mode).

    Each mode starts from the frequency of its root, k = |Im s| b / U: the frequency, not the
    reduced frequency, is what changes little from one speed to the next.
    """
    u = np.full(len(s_start), float(speed))
    return _pk_iterate(
        system, u, _start_k(system, u, s_start), v_start, tolerance, max_iterations, prefer_unstable
    )


def _start_k(system: AeroelasticSystem, u: np.ndarray, s_start: np.ndarray) -> np.ndarray:
    with np.errstate(divide="ignore"):
        k = np.abs(s_start.imag) * system.semichord / np.where(u > 0, u, 1.0)
    return np.where(u > 0, k, np.inf)


@dataclass(frozen=True, eq=False)
class RootSweep:
    """Roots of every mode along a sweep (speeds for p and p-k, reduced frequencies for k).

    ``roots`` (N, n): s [1/s] (k method: s = i omega with its g in ``damping``); ``shapes``
    (N, n, n) scaled displacement shapes; ``k`` (N, n) reduced frequencies; ``speeds`` (N,)
    or (N, n) for the k method; ``converged`` (N, n).
    """

    parameter: np.ndarray
    roots: np.ndarray
    shapes: np.ndarray
    k: np.ndarray
    speeds: np.ndarray
    damping: np.ndarray
    converged: np.ndarray
    redone: int = 0


def _distinct(r: np.ndarray) -> bool:
    """No two roots equal (to 1e-9 of their size): no two modes on one root."""
    d = np.abs(r[:, None] - r[None, :]) <= 1e-9 * np.maximum(np.abs(r)[:, None], 1e-300)
    return int(d.sum()) == r.size


PERMUTATIONS_MAX = 5040
"""Up to this many injective maps (7 modes) are enumerated; beyond, the Hungarian method."""


def _injective_maps(c: int, n: int) -> np.ndarray | None:
    """Every injective map of n modes to c candidates (None when there are too many)."""
    if math.perm(c, n) > PERMUTATIONS_MAX:
        return None
    return np.array(list(itertools.permutations(range(c), n)), dtype=int).reshape(-1, n)


def _assign(mac: np.ndarray, maps: np.ndarray | None, valid: np.ndarray) -> np.ndarray:
    """Best injective assignment rows -> candidates of MAC matrices (..., n, c).

    Both routes maximize the summed MAC over valid candidates: by enumeration (``maps``) or,
    for many modes, by the Hungarian method (``scipy.optimize.linear_sum_assignment``).
    """
    n = mac.shape[-2]
    if maps is None:
        score = np.where(valid[..., None, :], mac, -1e3)  # an invalid candidate: never chosen
        flat = score.reshape(-1, *score.shape[-2:])
        out = np.empty(flat.shape[:-1], dtype=int)
        for i, m in enumerate(flat):
            rows, cols = scipy.optimize.linear_sum_assignment(m, maximize=True)
            out[i, rows] = cols
        return out.reshape(mac.shape[:-1])
    score = mac[..., np.arange(n), maps].sum(axis=-1)  # (..., P)
    ok = valid[..., maps].all(axis=-1)
    return maps[np.argmax(np.where(ok, score, -np.inf), axis=-1)]


def _track(
    roots: np.ndarray,
    shapes: np.ndarray,
    extra: list[np.ndarray],
    valid: np.ndarray,
    first_ref: np.ndarray,
    redo: Callable[[int, np.ndarray, list[np.ndarray]], tuple] | None = None,
    converged: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray, list[np.ndarray], np.ndarray, int]:
    """Follow n modes through N sets of c candidate roots by MAC.

    ``first_ref`` (n, n) are the reference shapes at the first point (in-vacuo modes).
    ``redo(i, tracked_roots_i-1, tracked_shapes_i-1)`` (p-k only) solves point i again by
    continuation, returning (roots, shapes, extra, converged) already in tracked order.
    """
    npts, c = roots.shape
    n = first_ref.shape[0]
    maps = _injective_maps(c, n)
    conv = np.ones((npts, c), bool) if converged is None else converged
    pair_mac = _mac(shapes[:-1], shapes[1:])  # (N-1, c, c) between raw candidates
    out_r = np.empty((npts, n), complex)
    out_v = np.empty((npts, n, shapes.shape[-1]), complex)
    out_x = [np.empty((npts, n), x.dtype) for x in extra]
    out_c = np.empty((npts, n), bool)
    sel = _assign(_mac(first_ref, shapes[0]), maps, valid[0])
    redone = 0

    def store(i: int, r, v, xs, cv) -> None:
        out_r[i], out_v[i], out_c[i] = r, v, cv
        for o, x in zip(out_x, xs, strict=True):
            o[i] = x

    store(0, roots[0, sel], shapes[0, sel], [x[0, sel] for x in extra], conv[0, sel])
    fresh = False  # point i-1 was solved again: its candidates are out_* (tracked order)
    for i in range(1, npts):
        if fresh:
            mac = _mac(out_v[i - 1], shapes[i])
        else:
            mac = pair_mac[i - 1][sel]
        new = _assign(mac, maps, valid[i])
        r = roots[i, new]
        good = mac[np.arange(n), new].min() >= MAC_MIN
        good &= bool(np.all(np.abs(r - out_r[i - 1]) <= JUMP_MAX * np.maximum(np.abs(r), 1e-300)))
        good &= bool(conv[i, new].all()) and _distinct(r)
        if redo is not None and not good:
            rr, vv, xx, cc = redo(i, out_r[i - 1], out_v[i - 1])
            store(i, rr, vv, xx, cc)
            fresh, redone = True, redone + 1
            continue
        store(i, r, shapes[i, new], [x[i, new] for x in extra], conv[i, new])
        sel, fresh = new, False
    return out_r, out_v, out_x, out_c, redone


def pk_sweep(
    system: AeroelasticSystem,
    speeds: Any,
    *,
    tolerance: float = 1e-10,
    max_iterations: int = 100,
    vectorized: bool = True,
) -> RootSweep:
    """p-k roots of every mode at every speed, tracked by MAC.

    Parameters
    ----------
    system : AeroelasticSystem
    speeds : array_like [m/s]
        Increasing, non-negative.
    tolerance : float
        Convergence of each point: |k_{j+1} - k_j| <= tolerance * k.
    max_iterations : int
        Per point; a point that does not converge gives a FlutterConvergenceWarning.
    vectorized : bool
        False solves speed after speed by continuation (the reference the vectorized path
        is checked against).
    """
    speeds = np.asarray(speeds, dtype=float)
    n, npts = system.n, speeds.size
    ref = system._reference_shapes()

    def redo(i, prev_s, prev_v):
        s, v, k, c = _pk_from(system, speeds[i], prev_s, prev_v, tolerance, max_iterations)
        return s, v, [k], c

    if vectorized:
        # a coarse continuation predicts every speed; all speeds then iterate at once
        stride = max(1, npts // COARSE)
        coarse = _pk_continuation(system, speeds[::stride], ref, tolerance, max_iterations)
        start = np.arange(npts) // stride
        v0 = coarse[1][start].reshape(npts * n, n)
        u = np.repeat(speeds, n)
        k0 = _start_k(system, u, coarse[0][start].ravel())
        s, v, k, conv = _pk_iterate(system, u, k0, v0, tolerance, max_iterations)
        s, v, k = s.reshape(npts, n), v.reshape(npts, n, n), k.reshape(npts, n)
        roots, shapes, (kk,), conv, redone = _track(
            s, v, [k], np.ones((npts, n), bool), ref, redo, conv.reshape(npts, n)
        )
    else:
        roots, shapes, kk, conv = _pk_continuation(system, speeds, ref, tolerance, max_iterations)
        redone = 0
    _warn_unconverged(conv, tolerance)
    return RootSweep(speeds, roots, shapes, kk, speeds, _g(roots), conv, redone)


def _pk_continuation(system, speeds, ref, tolerance, max_iterations):
    """p-k speed after speed, each continued from the one before: roots, shapes, k, flags."""
    npts, n = speeds.size, system.n
    roots = np.empty((npts, n), complex)
    shapes = np.empty((npts, n, n), complex)
    kk = np.empty((npts, n))
    conv = np.empty((npts, n), bool)
    s_prev, v_prev = 1j * system.still_air_modes()[0], ref
    for i in range(npts):
        s, v, k, c = _pk_from(system, speeds[i], s_prev, v_prev, tolerance, max_iterations)
        roots[i], shapes[i], kk[i], conv[i] = s, v, k, c
        s_prev, v_prev = s, v
    return roots, shapes, kk, conv


def _warn_unconverged(conv: np.ndarray, tolerance: float) -> None:
    bad = int((~conv).sum())
    if bad:
        warnings.warn(
            f"p-k: {bad} of {conv.size} points did not converge to tolerance {tolerance:g}",
            FlutterConvergenceWarning,
            stacklevel=3,
        )


def _g(roots: np.ndarray) -> np.ndarray:
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(np.abs(roots) > 0, 2 * roots.real / np.abs(roots), 0.0)


# -- p -------------------------------------------------------------------------------------
def _p_state(system: AeroelasticSystem, u: np.ndarray) -> np.ndarray:
    if system.aerodynamics.polynomial is None:
        raise ValueError("the p method needs aerodynamics polynomial in p (steady, quasi-steady)")
    if system.hysteretic is not None:
        raise ValueError("the p method takes no structural (hysteretic) damping (use pk or k)")
    a0, a1, a2 = system.aerodynamics.polynomial
    rho, b = system.air_density, system.semichord
    m_inv = np.linalg.inv(system.mass - 0.5 * rho * b * b * a2)
    keff = system.stiffness - (0.5 * rho * u**2)[:, None, None] * a0
    ceff = system.damping_matrix - (0.5 * rho * u * b)[:, None, None] * a1
    return _first_order(m_inv, keff, ceff)


def p_sweep(system: AeroelasticSystem, speeds: Any) -> RootSweep:
    """Exact eigenvalues of the first-order system at every speed (polynomial Q), tracked."""
    speeds = np.asarray(speeds, dtype=float)
    n = system.n
    lam, vec, mask = _eig_candidates(_p_state(system, speeds), system.coordinate_scales)
    roots, shapes, _, conv, _ = _track(lam, vec, [], mask, system._reference_shapes())
    with np.errstate(divide="ignore"):
        k = np.abs(roots.imag) * system.semichord / np.where(speeds > 0, speeds, np.nan)[:, None]
    return RootSweep(speeds, roots, shapes, k, speeds, _g(roots), conv[:, :n])


# -- k -------------------------------------------------------------------------------------
def _k_matrices(system: AeroelasticSystem, k: np.ndarray) -> np.ndarray:
    """K^-1 [M + rho b^2 Q(k) / (2 k^2)] at reduced frequencies k (m,)."""
    if np.any(system.damping_matrix):
        raise ValueError("the k method takes no viscous damping")
    rho, b = system.air_density, system.semichord
    a = system.mass + (0.5 * rho * b * b / k**2)[:, None, None] * system.aerodynamics(k)
    stiffness = system.stiffness
    if system.hysteretic is not None:  # K + iG: the structural damping g
        stiffness = stiffness + 1j * system.hysteretic
    return np.linalg.solve(stiffness, a)


def _k_eig(system: AeroelasticSystem, k: np.ndarray):
    lam, x = np.linalg.eig(_k_matrices(system, k))
    vec = np.swapaxes(x, 1, 2) / system.coordinate_scales
    return lam, vec


def _k_values(system: AeroelasticSystem, k: np.ndarray, lam: np.ndarray):
    """omega [rad/s], g and U [m/s] of the k-method eigenvalues lam = (1 + i g) / omega^2."""
    with np.errstate(invalid="ignore", divide="ignore"):
        physical = lam.real > 0
        omega = np.where(physical, 1.0 / np.sqrt(np.where(physical, lam.real, 1.0)), np.nan)
        g = np.where(physical, lam.imag / lam.real, np.nan)
        u = omega * system.semichord / np.reshape(k, k.shape + (1,) * (lam.ndim - k.ndim))
    return omega, g, u


def k_sweep(system: AeroelasticSystem, reduced_frequencies: Any) -> RootSweep:
    """The k method's omega, g and U = omega b / k at each reduced frequency, tracked by MAC.

    ``reduced_frequencies`` should decrease (speed increases along the sweep).
    """
    k = np.asarray(reduced_frequencies, dtype=float)
    lam, vec = _k_eig(system, k)
    omega, g, u = _k_values(system, k, lam)
    ref = system._reference_shapes()
    roots, shapes, (gg, uu), conv, _ = _track(lam, vec, [g, u], np.isfinite(g), ref)
    omega = np.where(roots.real > 0, 1 / np.sqrt(np.abs(roots.real)), np.nan)
    kk = np.broadcast_to(k[:, None], omega.shape).copy()
    return RootSweep(k, 1j * omega, shapes, kk, uu, gg, conv)


# -- one flutter point by Newton's method ----------------------------------------------------
NEWTON_STEP = 1e-10
"""Newton's method on a flutter point stops after a relative step in U and omega below this
(its error then is of order the step squared; the round-off of a stiff mesh is ~1e-11)."""


def flutter_point(
    system: AeroelasticSystem,
    speed: float,
    frequency: float,
    shape: np.ndarray,
    *,
    max_iterations: int = 30,
) -> tuple[float, float, np.ndarray] | None:
    r"""The flutter point (U, omega, x) nearest a guess, by Newton's method on

    .. math:: D(U, \omega)\,x = [K + iG + i\omega C - \omega^2 M - q\,Q(k)]\,x = 0,
              \qquad c^T x = 1

    (k = omega b / U, q = rho U^2 / 2, c = conj(x_0) / |x_0|^2): 2n + 2 real equations in
    x, U and omega (real), the harmonic root s = i omega of the p-k equation with the
    structural damping in its equivalent form, the k method's g = 0 (Hassig 1971). The
    Jacobian takes dQ/dk by central differences (it sets only the rate of convergence).
    ``system`` may hold sparse matrices and an aerodynamic matrix callable that returns a
    list of sparse ones: the flutter point of every DOF of a mesh.

    Returns None when Newton's method does not converge (a step below :data:`NEWTON_STEP`
    of U and omega, the error then of the order of its square, or below 1e-7 when the steps
    stop shrinking quadratically: the round-off floor of a fine mesh).
    """
    sparse = sp.issparse(system.stiffness)
    n = system.stiffness.shape[0]
    # Jacobi scaling x = S y, S = diag(K)^(-1/2): a fine mesh's K spans many decades
    diag = np.abs(system.stiffness.diagonal())
    scale = 1.0 / np.sqrt(np.where(diag > 0, diag, 1.0))
    s_mat = sp.diags_array(scale) if sparse else np.diag(scale)

    def scaled(a: Any) -> Any:
        return None if a is None else s_mat @ a @ s_mat

    m, k_mat = scaled(system.mass), scaled(system.stiffness)
    rho, b = system.air_density, system.semichord
    extra = 0 if system.hysteretic is None else 1j * scaled(system.hysteretic)
    damping = scaled(system.damping)
    x = np.asarray(shape, dtype=complex) / scale
    x = x / np.linalg.norm(x)
    c = np.conj(x)
    u, w = float(speed), float(frequency)
    previous = math.inf

    def q_of(kk: float) -> Any:
        return scaled(system.aerodynamics.matrix(np.array([kk]))[0])

    for _ in range(max_iterations):
        kk = w * b / u
        q = 0.5 * rho * u * u
        qa = q_of(kk)
        dq = (q_of(kk * (1 + 1e-6)) - q_of(kk * (1 - 1e-6))) / (2e-6 * kk)
        d = k_mat + extra - w * w * m - q * qa
        d_w = -2 * w * m - q * dq * (b / u)
        if damping is not None:
            d = d + 1j * w * damping
            d_w = d_w + 1j * damping
        d_u = -rho * u * qa + q * dq * (kk / u)
        r = np.concatenate([d @ x, [c @ x - 1]])
        a_u, a_w = u * (d_u @ x), w * (d_w @ x)  # columns of the relative steps dU/U, dw/w
        if sparse:
            dr, di = sp.csr_array(d.real), sp.csr_array(d.imag)
            jac = sp.block_array(
                [
                    [dr, -di, sp.csr_array(a_u.real[:, None]), sp.csr_array(a_w.real[:, None])],
                    [di, dr, sp.csr_array(a_u.imag[:, None]), sp.csr_array(a_w.imag[:, None])],
                    [sp.csr_array(c.real[None]), sp.csr_array(-c.imag[None]), None, None],
                    [sp.csr_array(c.imag[None]), sp.csr_array(c.real[None]), None, None],
                ],
                format="csc",
            )
        else:
            d = np.asarray(d)
            jac = np.zeros((2 * n + 2, 2 * n + 2))
            jac[:n, :n], jac[:n, n : 2 * n] = d.real, -d.imag
            jac[n : 2 * n, :n], jac[n : 2 * n, n : 2 * n] = d.imag, d.real
            jac[:n, 2 * n], jac[n : 2 * n, 2 * n] = a_u.real, a_u.imag
            jac[:n, 2 * n + 1], jac[n : 2 * n, 2 * n + 1] = a_w.real, a_w.imag
            jac[2 * n, :n], jac[2 * n, n : 2 * n] = c.real, -c.imag
            jac[2 * n + 1, :n], jac[2 * n + 1, n : 2 * n] = c.imag, c.real
        rhs = -np.concatenate([r[:n].real, r[:n].imag, [r[n].real, r[n].imag]])
        try:
            if sparse:
                lu = spla.splu(jac)
                step = lu.solve(rhs)
                step = step + lu.solve(rhs - jac @ step)  # one step of iterative refinement
            else:
                step = np.linalg.solve(jac, rhs)
        except (RuntimeError, np.linalg.LinAlgError):
            return None
        x = x + step[:n] + 1j * step[n : 2 * n]
        u, w = u * (1 + step[2 * n]), w * (1 + step[2 * n + 1])
        if not (u > 0 and w > 0):
            return None
        rel = max(abs(step[2 * n]), abs(step[2 * n + 1]))
        if rel <= NEWTON_STEP or (rel <= 1e-7 and rel > 0.3 * previous):  # round-off floor
            return u, w, x * scale
        previous = rel
    return None


# -- divergence ----------------------------------------------------------------------------
def divergence_pressures(stiffness: np.ndarray, a0: np.ndarray) -> np.ndarray:
    """Dynamic pressures q > 0 with det(K - q A0) = 0, ascending (static divergence).

    The eigenvalues lambda = 1/q of K^-1 A0 (finite, real, positive), so that a singular A0
    (no aerodynamic stiffness on some coordinates) is no trouble.
    """
    lam = scipy.linalg.eigvals(np.asarray(a0, dtype=float), np.asarray(stiffness, dtype=float))
    lam = lam[np.isfinite(lam)]
    real = lam[(np.abs(lam.imag) <= 1e-12 * np.abs(lam)) & (lam.real > 0)].real
    return np.sort(1.0 / real)


# -- the flutter result --------------------------------------------------------------------
@dataclass(frozen=True)
class FlutterResult(Result):
    """Flutter and divergence of an aeroelastic system (docs/model-reference.md, ``flutter``)."""

    method: str = value("", "p, k or pk")
    aerodynamics: str = value("", "the aerodynamic model")
    flutter_speed: float | None = value("m/s", "lowest flutter onset in the speed range")
    flutter_speed_ratio: float | None = value("", "U_F / (b omega_ref)")
    flutter_dynamic_pressure: float | None = value("Pa", "rho U_F^2 / 2")
    flutter_frequency_rad_s: float | None = value("rad/s", "frequency of the flutter mode")
    flutter_frequency_hz: float | None = value("Hz", "flutter frequency / 2 pi")
    flutter_frequency_ratio: float | None = value("", "omega_F / omega_ref")
    reduced_frequency: float | None = value("", "k_F = omega_F b / U_F")
    flutter_mode: int | None = value("", "index of the mode that goes unstable (0: lowest)")
    flutter_mode_name: str | None = value("", "its name")
    divergence_speed: float | None = value("m/s", "lowest divergence speed in the range")
    divergence_speed_ratio: float | None = value("", "U_D / (b omega_ref)")
    hump_modes: list = value("", "modes that go unstable and then stable again")
    crossings: list = value("", "every stability change: type, direction, mode, speed ...")
    reference_speed: float = value("m/s", "b omega_ref, the unit of the speed ratios")
    reference_frequency_rad_s: float = value("rad/s", "omega_ref")
    semichord: float = value("m", "b, the length of k = omega b / U")
    tolerance: float = value("", "convergence tolerance in k (p-k)")
    unconverged_points: int = value("", "p-k points short of the tolerance")
    coordinates: list = value("", "names of the coordinates")
    mode_names: list = value("", "names of the modes (lowest in-vacuo first)")
    speeds: np.ndarray = value("m/s", "sweep speeds (k method: one list per mode)")
    speed_ratios: np.ndarray = value("", "speeds / (b omega_ref)")
    damping: np.ndarray = value("", "g = 2 Re s / |s| (k method: g), one list per mode")
    frequencies_rad_s: np.ndarray = value("rad/s", "Im s, one list per mode")
    reduced_frequencies: np.ndarray = value("", "k = omega b / U, one list per mode")
    eigenvalues: np.ndarray | None = value("1/s", "roots s, one list per mode (p, pk)")
    flutter_mode_shape: np.ndarray | None = value("", "complex shape at flutter, max 1")
    phenomenon: str = value("", "which forces, and which way it goes", default=FLUTTER_NOTE)

    def summary(self) -> list[tuple[str, str, str]]:
        """The scalars, then one row per stability change."""
        rows = super().summary()
        for n, c in enumerate(self.crossings, 1):
            if c["type"] == "divergence":
                text = f"divergence at {c['speed']:.6g} m/s (U/(b w_ref) = {c['speed_ratio']:.6g})"
            else:
                what = "onset" if c["direction"] == "unstable" else "restabilization"
                text = (
                    f"{what} of {c['mode_name']} at {c['speed']:.6g} m/s "
                    f"(U/(b w_ref) = {c['speed_ratio']:.6g}), {c['frequency_hz']:.6g} Hz, "
                    f"k = {c['reduced_frequency']:.4g}"
                )
            rows.append((f"crossing {n}", text, c["type"]))
        return rows

    def figures(self) -> dict[str, Any]:
        figs = {"v_g": self.plot, "v_f": self.plot_frequencies}
        if self.eigenvalues is not None:
            figs["root_locus"] = self.plot_root_locus
        if self.flutter_mode_shape is not None:
            figs["flutter_mode"] = self.plot_mode_shape
        return figs

    def _x(self, j: int) -> np.ndarray:
        x = np.asarray(self.speed_ratios, dtype=float)
        return x[j] if x.ndim == 2 else x

    def _marks(self, ax: Any, y: str) -> None:
        for c in self.crossings:
            yv = c["damping"] if y == "g" else c["frequency_rad_s"]
            style = "o" if c["type"] == "flutter" else "s"
            ax.plot(c["speed_ratio"], yv, style, mfc="none", mec="k", ms=8)

    def plot(self, ax: Any = None) -> Any:
        """V-g: damping g against speed ratio, with the crossings marked."""
        ax = new_axes(ax)
        for j, name in enumerate(self.mode_names):
            ax.plot(self._x(j), np.asarray(self.damping)[j], label=name)
        ax.axhline(0, color="0.4", lw=0.8)
        self._marks(ax, "g")
        ax.set_xlabel("U / (b ω_ref)")
        ax.set_ylabel("damping g")
        ax.set_title(f"V-g ({self.method}, {self.aerodynamics})")
        ax.legend(loc="best")
        return ax

    def plot_frequencies(self, ax: Any = None) -> Any:
        """V-f: frequency against speed ratio."""
        ax = new_axes(ax)
        for j, name in enumerate(self.mode_names):
            ax.plot(self._x(j), np.asarray(self.frequencies_rad_s)[j], label=name)
        self._marks(ax, "f")
        ax.set_xlabel("U / (b ω_ref)")
        ax.set_ylabel("frequency [rad/s]")
        ax.set_title(f"V-f ({self.method}, {self.aerodynamics})")
        ax.legend(loc="best")
        return ax

    def plot_root_locus(self, ax: Any = None) -> Any:
        """Roots s in the complex plane as the speed grows (start o, end x)."""
        ax = new_axes(ax)
        for j, name in enumerate(self.mode_names):
            s = np.asarray(self.eigenvalues)[j]
            (line,) = ax.plot(s.real, s.imag, label=name)
            ax.plot(s.real[:1], s.imag[:1], "o", color=line.get_color())
            ax.plot(s.real[-1:], s.imag[-1:], "x", color=line.get_color())
        ax.axvline(0, color="0.4", lw=0.8)
        ax.set_xlabel("Re s [1/s]")
        ax.set_ylabel("Im s [rad/s]")
        ax.set_title("Root locus")
        ax.legend(loc="best")
        return ax

    def plot_mode_shape(self, ax: Any = None) -> Any:
        """The flutter mode: amplitude and phase of each coordinate (largest = 1)."""
        ax = new_axes(ax)
        shape = np.asarray(self.flutter_mode_shape)
        x = np.arange(shape.size)
        bars = ax.bar(x, np.abs(shape), color="C0")
        for bar, z in zip(bars, shape, strict=True):
            ax.annotate(
                f"{math.degrees(np.angle(z)):.0f}°",
                (bar.get_x() + bar.get_width() / 2, bar.get_height()),
                ha="center",
                va="bottom",
            )
        ax.set_xticks(x, self.coordinates)
        ax.set_ylabel("|amplitude| (scaled), phase in degrees")
        ax.set_title(f"Flutter mode ({self.flutter_mode_name})")
        return ax


def _crossing_speeds(sweep: RootSweep, method: str) -> list[tuple[int, int, str]]:
    """(mode, index i, direction) for each change of stability between points i and i+1."""
    if method == "k":
        unstable = sweep.damping > 2 * UNSTABLE
        known = np.isfinite(sweep.damping)
    else:
        unstable = sweep.roots.real > UNSTABLE * np.abs(sweep.roots)
        known = np.ones(unstable.shape, bool)
    out = []
    for j in range(unstable.shape[1]):
        for i in np.flatnonzero(
            (unstable[1:, j] != unstable[:-1, j]) & known[1:, j] & known[:-1, j]
        ):
            out.append((j, int(i), "unstable" if unstable[i + 1, j] else "stable"))
    return out


def _bracket(
    sweep: RootSweep, method: str, j: int, i: int, direction: str
) -> tuple[int, int, bool]:
    """Grid points around the exact zero of mode j's Re s (k method: g) near interval i.

    A transversal crossing has a clearly stable point (below -UNSTABLE) within a few points:
    the bracket is from it to the first point of the other sign (exact=True). Otherwise the
    stable side is zero to round-off (a coalescence) and the bracket is (i, i+1).
    """
    if method == "k":
        y, scale = sweep.damping[:, j], np.full(sweep.damping.shape[0], 2.0)
    else:
        y, scale = sweep.roots[:, j].real, np.abs(sweep.roots[:, j])
    clear = y < -UNSTABLE * scale
    reach = 6
    if direction == "unstable":
        before = [p for p in range(i, max(-1, i - reach), -1) if clear[p]]
        if before:
            lo = before[0]
            after = [p for p in range(lo + 1, min(y.size, i + 2)) if y[p] > 0]
            if after:
                return lo, after[0], True
    else:
        after = [p for p in range(i + 1, min(y.size, i + 1 + reach)) if clear[p]]
        if after:
            hi = after[0]
            before = [p for p in range(hi - 1, max(-1, i - 1), -1) if y[p] > 0]
            if before:
                return before[0], hi, True
    return i, i + 1, False


def _refine(system, sweep, method, j, i, direction, tolerance, max_iterations):
    """The crossing of mode j near sweep interval i: (speed, s, k, shape) or None.

    The root is continued from the bracket's first point (MAC to its shape; of two
    near-equal candidates, as at a coalescence, the less stable). None when the continued
    root does not change stability there: the grid crossing was an exchange of labels.
    """
    b = system.semichord
    i, i_hi, exact = _bracket(sweep, method, j, i, direction)
    v_i = sweep.shapes[i]
    lo, hi = sweep.parameter[i], sweep.parameter[i_hi]

    if method == "k":

        def root(kk):
            k1 = np.array([kk])
            lam, vec = _k_eig(system, k1)
            omega, g, u = _k_values(system, k1, lam)
            mac = np.where(np.isfinite(g), _mac(v_i[j][None, None], vec)[:, 0], -1.0)[0]
            near = mac >= mac.max() - 0.02
            idx = int(np.argmax(np.where(near & np.isfinite(g[0]), g[0], -np.inf)))
            return omega[0, idx], g[0, idx], u[0, idx], vec[0, idx]

        def val(kk):
            return root(kk)[1], 2.0

    else:

        def root(speed):
            if method == "p":
                lam, vec, mask = _eig_candidates(
                    _p_state(system, np.array([speed])), system.coordinate_scales
                )
                s, v = _take(lam, vec, _choose(lam, vec, mask, v_i[j][None], True))
                return s[0], abs(s[0].imag) * b / speed if speed > 0 else np.inf, v[0]
            s, v, k, _ = _pk_from(
                system, speed, sweep.roots[i], v_i, tolerance, max_iterations, True
            )
            return s[j], k[j], v[j]

        def val(speed):
            s = root(speed)[0]
            return s.real, abs(s)

    if exact and val(lo)[0] * val(hi)[0] < 0:  # transversal: the exact zero
        x = scipy.optimize.brentq(
            lambda z: val(z)[0], lo, hi, xtol=1e-15 * max(lo, hi), rtol=1e-15, maxiter=300
        )
    else:  # at a coalescence Re s is zero to round-off on the stable side

        def f(z):
            y, scale = val(z)
            return y - UNSTABLE * scale

        if np.sign(f(lo)) == np.sign(f(hi)):
            return None
        x = scipy.optimize.brentq(f, lo, hi, xtol=1e-15 * max(lo, hi), rtol=1e-15, maxiter=300)
    if method == "k":
        omega, _, u, vec = root(x)
        return float(u), 1j * float(omega), float(x), vec
    s, k, v = root(x)
    return float(x), complex(s), float(k), v


def solve_flutter(
    system: AeroelasticSystem,
    *,
    method: Literal["p", "k", "pk"] = "pk",
    speeds: Any,
    reduced_frequencies: Any = None,
    tolerance: float = 1e-10,
    max_iterations: int = 100,
    label: str = "",
    divergence: Any = None,
) -> FlutterResult:
    """Flutter and divergence of ``system`` over a speed range.

    Parameters
    ----------
    system : AeroelasticSystem
    method : {"p", "k", "pk"}
        p needs polynomial aerodynamics; k needs no viscous damping.
    speeds : array_like [m/s]
        Increasing speeds of the sweep (p, pk); for k, their range bounds the crossings
        reported.
    reduced_frequencies : array_like, optional
        k method: the reduced frequencies swept (default: 400 points, log-spaced, covering
        the in-vacuo frequencies over the speed range).
    tolerance, max_iterations : float, int
        p-k convergence in k, per point.
    label : str
        Name of the aerodynamic model in the result.
    divergence : array_like [Pa], optional
        Divergence dynamic pressures found on a finer model than ``system`` (a wing's static
        model on every DOF of its mesh), reported in place of the roots of
        det(K - q Q(0)) = 0 on the coordinates of ``system``.

    Returns
    -------
    FlutterResult
    """
    speeds = np.asarray(speeds, dtype=float)
    if speeds.ndim != 1 or speeds.size < 2 or np.any(np.diff(speeds) <= 0) or speeds[0] < 0:
        raise ValueError("speeds must be at least two increasing non-negative values")
    b, rho = system.semichord, system.air_density
    w_ref = system.omega_ref
    u_ref = b * w_ref
    if method == "pk":
        sweep = pk_sweep(system, speeds, tolerance=tolerance, max_iterations=max_iterations)
    elif method == "p":
        sweep = p_sweep(system, speeds)
    elif method == "k":
        if reduced_frequencies is None:
            reduced_frequencies = k_grid(system, speeds[0], speeds[-1], 400)
        sweep = k_sweep(system, np.sort(np.asarray(reduced_frequencies, dtype=float))[::-1])
    else:
        raise ValueError(f"unknown method {method!r}")

    names = system.names
    crossings = []
    for j, i, direction in _crossing_speeds(sweep, method):
        found = _refine(system, sweep, method, j, i, direction, tolerance, max_iterations)
        if found is None:
            continue
        speed, s, k, v = found
        omega = abs(s.imag)
        if omega <= 1e-6 * w_ref or not speeds[0] <= speed <= speeds[-1]:
            continue  # a real root through zero: divergence, found exactly below
        crossings.append(
            {
                "type": "flutter",
                "direction": direction,
                "mode": j,
                "mode_name": names[j],
                "speed": speed,
                "speed_ratio": speed / u_ref,
                "dynamic_pressure": 0.5 * rho * speed**2,
                "frequency_rad_s": omega,
                "frequency_hz": omega / (2 * math.pi),
                "reduced_frequency": k,
                "damping": 0.0,
                "shape": _normalize(v) * system.coordinate_scales,
            }
        )
    if divergence is None:
        divergence = divergence_pressures(
            system.stiffness, system.aerodynamics(np.array([0.0]))[0].real
        )
    for q in np.sort(np.asarray(divergence, dtype=float)):
        speed = math.sqrt(2 * q / rho)
        if speeds[0] <= speed <= speeds[-1]:
            crossings.append(
                {
                    "type": "divergence",
                    "direction": "unstable",
                    "mode": None,
                    "mode_name": None,
                    "speed": speed,
                    "speed_ratio": speed / u_ref,
                    "dynamic_pressure": q,
                    "frequency_rad_s": 0.0,
                    "frequency_hz": 0.0,
                    "reduced_frequency": 0.0,
                    "damping": 0.0,
                    "shape": None,
                }
            )
    crossings.sort(key=lambda c: c["speed"])
    for j in _unstable_at_start(sweep, method, w_ref):  # unstable already at speed_min
        s0 = sweep.roots[0, j]
        crossings.insert(
            0,
            {
                "type": "flutter",
                "direction": "unstable",
                "mode": int(j),
                "mode_name": names[j],
                "speed": float(speeds[0]) if method != "k" else float(sweep.speeds[0, j]),
                "speed_ratio": float(speeds[0]) / u_ref,
                "dynamic_pressure": 0.5 * rho * float(speeds[0]) ** 2,
                "frequency_rad_s": float(abs(s0.imag)),
                "frequency_hz": float(abs(s0.imag)) / (2 * math.pi),
                "reduced_frequency": float(sweep.k[0, j]),
                "damping": float(sweep.damping[0, j]),
                "shape": _normalize(sweep.shapes[0, j]) * system.coordinate_scales,
                "at_speed_min": True,
            },
        )
    onsets = [c for c in crossings if c["type"] == "flutter" and c["direction"] == "unstable"]
    first = onsets[0] if onsets else None
    hump = sorted(
        {
            c["mode"]
            for c in crossings
            if c["type"] == "flutter"
            and c["direction"] == "stable"
            and any(o["mode"] == c["mode"] and o["speed"] < c["speed"] for o in onsets)
        }
    )
    div = [c for c in crossings if c["type"] == "divergence"]
    shape = first["shape"] if first else None
    for c in crossings:
        c.pop("shape", None)

    if method == "k":  # the curves inside the requested speeds only
        inside = (sweep.speeds >= speeds[0]) & (sweep.speeds <= speeds[-1])
        sweep = RootSweep(
            sweep.parameter,
            sweep.roots,
            sweep.shapes,
            np.where(inside, sweep.k, np.nan),
            np.where(inside, sweep.speeds, np.nan),
            np.where(inside, sweep.damping, np.nan),
            sweep.converged,
        )
        sp = sweep.speeds.T
        freqs = np.where(inside, np.abs(sweep.roots.imag), np.nan).T
        eigen = None
    else:
        sp = sweep.speeds
        freqs = np.abs(sweep.roots.imag).T
        eigen = sweep.roots.T
    return FlutterResult(
        method=method,
        aerodynamics=label or system.aerodynamics.label,
        flutter_speed=first["speed"] if first else None,
        flutter_speed_ratio=first["speed_ratio"] if first else None,
        flutter_dynamic_pressure=first["dynamic_pressure"] if first else None,
        flutter_frequency_rad_s=first["frequency_rad_s"] if first else None,
        flutter_frequency_hz=first["frequency_hz"] if first else None,
        flutter_frequency_ratio=first["frequency_rad_s"] / w_ref if first else None,
        reduced_frequency=first["reduced_frequency"] if first else None,
        flutter_mode=first["mode"] if first else None,
        flutter_mode_name=first["mode_name"] if first else None,
        divergence_speed=div[0]["speed"] if div else None,
        divergence_speed_ratio=div[0]["speed_ratio"] if div else None,
        hump_modes=hump,
        crossings=crossings,
        reference_speed=u_ref,
        reference_frequency_rad_s=w_ref,
        semichord=b,
        tolerance=tolerance,
        unconverged_points=int((~sweep.converged).sum()),
        coordinates=list(system.coordinates) or [f"x{j}" for j in range(system.n)],
        mode_names=names,
        speeds=sp,
        speed_ratios=sp / u_ref,
        damping=sweep.damping.T,
        frequencies_rad_s=freqs,
        reduced_frequencies=sweep.k.T,
        eigenvalues=eigen,
        flutter_mode_shape=shape,
    )


def _unstable_at_start(sweep: RootSweep, method: str, w_ref: float) -> list[int]:
    """Oscillatory modes already unstable at the first point of the sweep."""
    s0 = sweep.roots[0]
    if method == "k":
        bad = sweep.damping[0] > 2 * UNSTABLE
    else:
        bad = s0.real > UNSTABLE * np.abs(s0)
    return [j for j in np.flatnonzero(bad) if abs(s0[j].imag) > 1e-6 * w_ref]


def _normalize(v: np.ndarray) -> np.ndarray:
    """A complex shape divided by its largest component (which becomes 1)."""
    return v / v[np.argmax(np.abs(v))]
