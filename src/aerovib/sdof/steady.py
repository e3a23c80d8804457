r"""The steady state of an sdof system under harmonic forcing: force, support motion
and unbalance, with viscous and Coulomb damping; resonance, peaks and half power.

Three forcings, written with r = w / w_n and zeta the damping ratio::

    force       m x'' + c x' + k x = F0 sin wt                         (F0: force_amplitude)
    base        m x'' + c (x' - y') + k (x - y) = 0,  y = Y sin wt     (Y: base_amplitude)
    unbalance   m x'' + c x' + k x = m0 e w^2 sin wt                   (m0 e: unbalance)

          F0 sin wt  |                x             |  x             ||  x
                +----v----+      +---------+        +------(o)------+ m0 at e
                |    m    |      |    m    |        |    m, total   |
                +--+---+--+      +--+---+--+        +---+-------+---+
                 k |   | c        k |   | c             k |       | c
               ////////////      ===========  y = Y sin wt  ////////////

The steady state is x = X sin(wt - phi) with the phase lag phi in [0, pi] behind the
forcing (behind y for the base), and, with M = 1 / sqrt((1 - r^2)^2 + (2 zeta r)^2) the
magnification factor (Rao, *Mechanical Vibrations*, 6th ed. in SI units, sections 3.4, 3.6,
3.7; Inman, *Engineering Vibration*, 4th ed., sections 2.2-2.4):

=========  ======================  ============================  ==============================
forcing    amplitude X             phase lag phi                 force transmitted to the base
=========  ======================  ============================  ==============================
force      (F0 / k) M              atan2(2 zeta r, 1 - r^2)      F0 T
base       Y T                     phi_force - atan(2 zeta r)    k Y r^2 T
unbalance  (m0 e / m) r^2 M        phi_force                     m0 e w^2 T
=========  ======================  ============================  ==============================

with the transmissibility T = sqrt(1 + (2 zeta r)^2) M: the force transmissibility of a
machine on an isolator and the displacement transmissibility X / Y of a supported mass are
the same function, equal to 1 at r = sqrt 2 for every zeta (Rao, chapter 9, vibration
isolation). For the base the relative motion z = x - y has amplitude Y r^2 M and lags y by
phi_force.

Coulomb friction F, m x'' + c x' + k x + F sign(x') = F0 sin wt, exactly (Den Hartog,
"Forced vibrations with combined Coulomb and viscous friction", Trans. ASME APM-53-9, 1931):
the steady motion without stops is symmetric over the half period, and on each half cycle
it is the viscous steady state, a constant -+F/k and a free response, fixed by the symmetry
and the turning point (:func:`_coulomb_steady`). Without viscous damping, with beta = F / F0,

    X k / F0 = sqrt(1 / (1 - r^2)^2 - beta^2 tan^2(pi / 2r) / r^2).

The motion is continuous while the velocity keeps its sign on each half cycle and the mass
leaves each turning point (F0 sin wt_0 + k X > F, static and kinetic friction equal); outside
that region (low r, large F, near r = 1/3, 1/5, ...) the mass sticks during part of the
cycle, and the exact stick-slip steady state is not computed: ``harmonic`` refuses and a
sweep gives null with ``stick_slip`` true. The approximation of equivalent viscous damping
(Rao, 6th ed., chapter 3, forced vibration with Coulomb damping; Den Hartog, *Mechanical
Vibrations*, 4th ed.) is kept as ``equivalent_viscous_amplitude``: the friction is replaced
by the viscous damper that dissipates the same energy per cycle, c_eq = 4 F / (pi w X). With
b = 4 F / (pi F0), the balance X^2 (k - m w^2)^2 + (c w X + 4 F / pi)^2 = F0^2 gives,
written without cancellation,

    X k / F0 = (1 - b^2) / (2 zeta r b + sqrt((2 zeta r b)^2 + (1 - b^2) / M^2)),

which for c = 0 is Rao's X = (F0 / k) sqrt(1 - b^2) / |1 - r^2| (0.151099 m against the
exact 0.155060 m for 10 kg, 1 kN/m, F = 20 N, F0 = 100 N at 6 rad/s). Both need
F < pi F0 / 4; at resonance without viscous damping both are unbounded.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Annotated, Any

import numpy as np
from pydantic import Field

from ..errors import Problem
from ..units import quantity
from .free import free_response
from .system import SDOF

__all__ = ["magnification_factor", "phase_lag", "transmissibility"]

RESONANCE_TOLERANCE = 1e-12
"""Undamped, |w / w_n - 1| at or below this is resonance (the steady state does not exist)."""

FORCINGS = {"force_amplitude": "force", "base_amplitude": "base", "unbalance": "unbalance"}

NORMALIZED = {"force": "X k / F0", "base": "X / Y", "unbalance": "m X / (m0 e)"}

ForceAmplitude = quantity("force", "positive", rotational="torque")
BaseAmplitude = quantity("length", "positive", rotational="angle")
Unbalance = quantity("mass_length", "positive")
Points = Annotated[int, Field(ge=2, le=10_000_000)]


def _scalar(a: Any) -> float | None:
    """A float, or None where it is not finite (JSON null)."""
    x = float(a)
    return x if math.isfinite(x) else None


# -- the dimensionless closed forms, vectorized ---------------------------------------------
def _resonant(r: Any, zeta: Any) -> np.ndarray:
    return (np.asarray(zeta) == 0) & (np.abs(np.asarray(r) - 1.0) <= RESONANCE_TOLERANCE)


def magnification_factor(frequency_ratio: Any, damping_ratio: Any) -> np.ndarray:
    """M = 1 / sqrt((1 - r^2)^2 + (2 zeta r)^2), the dynamic magnification X k / F0.

    Rao, 6th ed., section 3.4, eq. (3.30). Vectorized (numpy broadcasting); ``inf`` at
    undamped resonance (zeta = 0, |r - 1| <= 1e-12). 1 - r^2 is formed as (1 - r)(1 + r)
    so that it keeps its digits near resonance.

    >>> float(magnification_factor(1.0, 0.05))
    10.0
    >>> magnification_factor([0.0, 2.0], 0.0).tolist()
    [1.0, 0.3333333333333333]
    """
    r, zeta = np.asarray(frequency_ratio, float), np.asarray(damping_ratio, float)
    den = np.hypot((1.0 - r) * (1.0 + r), 2.0 * zeta * r)
    with np.errstate(divide="ignore", over="ignore"):
        return np.where(_resonant(r, zeta), np.inf, 1.0 / den)


def phase_lag(frequency_ratio: Any, damping_ratio: Any) -> np.ndarray:
    """phi = atan2(2 zeta r, 1 - r^2) in [0, pi]: the lag of x behind F0 sin wt.

    Rao, 6th ed., section 3.4, eq. (3.31); pi / 2 at resonance, also undamped.

    >>> round(float(phase_lag(1.0, 0.0)), 6), float(phase_lag(2.0, 0.0))
    (1.570796, 3.141592653589793)
    """
    r, zeta = np.asarray(frequency_ratio, float), np.asarray(damping_ratio, float)
    phi = np.arctan2(2.0 * zeta * r, (1.0 - r) * (1.0 + r))
    return np.where(_resonant(r, zeta), 0.5 * math.pi, phi)


def transmissibility(frequency_ratio: Any, damping_ratio: Any) -> np.ndarray:
    """T = sqrt(1 + (2 zeta r)^2) / sqrt((1 - r^2)^2 + (2 zeta r)^2).

    The force transmissibility F_T / F0 of a machine on an isolator and the displacement
    transmissibility X / Y of a base-excited mass (Rao, 6th ed., section 3.6 and chapter 9,
    vibration isolation). T = 1 at r = sqrt 2 for every zeta; T < 1 (isolation) above.

    >>> round(float(transmissibility(math.sqrt(2), 0.3)), 12)
    1.0
    """
    r, zeta = np.asarray(frequency_ratio, float), np.asarray(damping_ratio, float)
    return np.hypot(1.0, 2.0 * zeta * r) * magnification_factor(r, zeta)


def _friction_magnification(r: Any, zeta: Any, b: Any) -> np.ndarray:
    """X k / F0 with Coulomb friction ratio b = 4 F / (pi F0) (module docstring); NaN if b >= 1."""
    with np.errstate(divide="ignore", invalid="ignore"):
        qb = 2.0 * zeta * r * b
        one_b2 = (1.0 - b) * (1.0 + b)
        root = np.hypot(qb, np.sqrt(np.maximum(one_b2, 0.0)) / magnification_factor(r, zeta))
        x = np.where(b < 1.0, one_b2 / (qb + root), np.nan)
        return np.where(_resonant(r, zeta) & (b < 1.0), np.inf, x)


_TURN_SAMPLES = 256
"""Samples per half period on which the continuous (non-stop) motion is checked."""


@dataclass(frozen=True)
class _Coulomb:
    """The exact steady motion with Coulomb friction, in units of F0 / k (module docstring).

    Arrays over the frequency ratios; NaN (and ``sticks`` true) where the mass sticks.
    """

    amplitude: np.ndarray  # X k / F0
    phase: np.ndarray  # lag of the displacement's peak behind the force's peak
    transmitted: np.ndarray  # max |x + 2 zeta x' + beta sign x'| over the cycle
    sticks: np.ndarray  # no continuous motion: the mass sticks during part of the cycle
    turn: np.ndarray  # r tau_0: the force's phase where x = -X, x' = 0
    start: np.ndarray  # (h, h') at tau_0: the homogeneous part of the half cycle


def _rise(
    r: Any, zeta: float, beta: Any, m: Any, theta: Any, h0: Any, h1: Any, u: Any
) -> tuple[np.ndarray, np.ndarray]:
    """x, x' of the rising half cycle at u = tau - tau_0 (:func:`_coulomb_steady`), broadcast."""
    x_h, v_h = free_response(1.0, 2.0 * zeta, 1.0, h0, h1, u)
    arg = theta + r * u
    return m * np.sin(arg) - beta + x_h, m * r * np.cos(arg) + v_h


def _coulomb_steady(r: np.ndarray, zeta: float, beta: np.ndarray) -> _Coulomb:
    r"""Den Hartog's exact continuous steady motion with Coulomb and viscous friction.

    x'' + 2 zeta x' + x = sin(r tau) - beta sign(x'), tau = w_n t, x in units of F0 / k and
    beta = F / F0. A motion symmetric over the half period, x(tau + pi / r) = -x(tau), rising
    from x = -X, x' = 0 at tau_0 to x = X, x' = 0 at tau_0 + pi / r, is
    x = M sin(r tau - phi_v) - beta + h(tau - tau_0) on the rising half, with the viscous
    steady state M, phi_v and a free response h. Symmetry gives (Phi + I) h(0) = (2 beta, 0),
    Phi the free response's transition matrix over pi / r; x'(tau_0) = 0 then fixes tau_0
    (Den Hartog 1931, Trans. ASME APM-53-9; without viscous damping h(0) = (beta,
    beta tan(pi / 2r)) and X = sqrt(M^2 - beta^2 tan^2(pi / 2r) / r^2)). The motion is
    continuous when x' > 0 inside the half cycle and the mass leaves the turning point,
    sin(r tau_0) + X > beta (static and kinetic friction equal); otherwise ``sticks``.
    """
    r, beta = np.broadcast_arrays(np.asarray(r, float), np.asarray(beta, float))
    shape = r.shape
    r, beta = r.ravel(), beta.ravel()
    n = r.size
    out = {key: np.full(n, np.nan) for key in ("amplitude", "phase", "transmitted", "turn")}
    start = np.full((2, n), np.nan)
    sticks = np.ones(n, bool)
    m = magnification_factor(r, zeta)
    phi_v = phase_lag(r, zeta)
    with np.errstate(divide="ignore"):
        half = math.pi / r
    ok = np.isfinite(half) & np.isfinite(m) & (beta >= 0)
    for lo in range(0, n, 4096):
        idx = np.flatnonzero(ok[lo : lo + 4096]) + lo
        if not idx.size:
            continue
        ri, bi, mi, hi = r[idx], beta[idx], m[idx], half[idx]
        # Phi columns: the free response from (1, 0) and from (0, 1) over half a period
        a11, a21 = free_response(1.0, 2.0 * zeta, 1.0, 1.0, 0.0, hi)
        a12, a22 = free_response(1.0, 2.0 * zeta, 1.0, 0.0, 1.0, hi)
        det = (a11 + 1.0) * (a22 + 1.0) - a12 * a21
        with np.errstate(divide="ignore", invalid="ignore"):
            h0 = 2.0 * bi * (a22 + 1.0) / det
            h1 = -2.0 * bi * a21 / det
            c = -h1 / (mi * ri)  # cos(theta), theta = r tau_0 - phi_v
        for sign in (-1.0, 1.0):
            todo = sticks[idx] & (np.abs(c) <= 1.0)
            if not todo.any():
                continue
            j = idx[todo]
            cj = c[todo]
            theta = np.arctan2(sign * np.sqrt((1.0 - cj) * (1.0 + cj)), cj)
            rj, bj, mj, hj = ri[todo], bi[todo], mi[todo], hi[todo]
            amplitude = -(mj * np.sin(theta) - bj + h0[todo])
            turn = theta + phi_v[j]
            leaves = np.sin(turn) + amplitude - bj > 0.0
            u = hj[:, None] * np.linspace(0.0, 1.0, _TURN_SAMPLES + 1)[None, 1:-1]
            col = (rj[:, None], zeta, bj[:, None], mj[:, None], theta[:, None])
            start_j = (h0[todo][:, None], h1[todo][:, None])
            x, v = _rise(*col, *start_j, u)
            rising = np.all(v > 0.0, axis=1)
            good = leaves & rising & (amplitude > 0)
            # the force on the base, k x + c x' + F sign x', is largest at a turning point
            # (X + beta) or where g' = x' + 2 zeta x'' = 0: sampled, then Newton on g'
            g = x + 2.0 * zeta * v + bj[:, None]
            best = np.argmax(np.abs(g), axis=1)
            peak = np.abs(g[np.arange(best.size), best])
            if zeta > 0:
                uk = u[np.arange(best.size), best][:, None]
                step = (hj / _TURN_SAMPLES)[:, None]
                lo_k, hi_k = uk - step, uk + step
                for _ in range(4):
                    xk, vk = _rise(*col, *start_j, uk)
                    force = np.sin(theta[:, None] + phi_v[j][:, None] + rj[:, None] * uk)
                    ak = force - xk - 2.0 * zeta * vk - bj[:, None]
                    jk = rj[:, None] * np.cos(theta[:, None] + phi_v[j][:, None] + rj[:, None] * uk)
                    jk = jk - vk - 2.0 * zeta * ak
                    with np.errstate(divide="ignore", invalid="ignore"):
                        uk = np.clip(
                            uk - (vk + 2.0 * zeta * ak) / (ak + 2.0 * zeta * jk), lo_k, hi_k
                        )
                xk, vk = _rise(*col, *start_j, uk)
                refined = np.abs(xk + 2.0 * zeta * vk + bj[:, None])[:, 0]
                peak = np.fmax(peak, refined)
            peak = np.maximum(amplitude + bj, peak)
            keep = j[good]
            sticks[keep] = False
            out["amplitude"][keep] = amplitude[good]
            out["phase"][keep] = np.mod(turn[good] + 1.5 * math.pi, 2.0 * math.pi) - math.pi
            out["transmitted"][keep] = peak[good]
            out["turn"][keep] = turn[good]
            start[:, keep] = np.vstack([h0[todo][good], h1[todo][good]])
    return _Coulomb(
        *(out[key].reshape(shape) for key in ("amplitude", "phase", "transmitted")),
        sticks.reshape(shape),
        out["turn"].reshape(shape),
        start.reshape(2, *shape),
    )


def _coulomb_history(
    r: float, zeta: float, beta: float, tau: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """x(tau), x'(tau) of the continuous motion of :func:`_coulomb_steady` (units F0 / k).

    Rising half cycles from tau_0 + 2 n pi / r, falling ones (x -> -x) between them.
    """
    exact = _coulomb_steady(np.array([r]), zeta, np.array([beta]))
    turn = float(exact.turn[0])
    m, phi_v = float(magnification_factor(r, zeta)), float(phase_lag(r, zeta))
    h0, h1 = (float(a[0]) for a in exact.start)
    half = math.pi / r
    u = np.mod(tau - turn / r, 2.0 * half)
    falling = u >= half
    u = np.where(falling, u - half, u)
    x, v = _rise(r, zeta, beta, m, turn - phi_v, h0, h1, u)
    sign = np.where(falling, -1.0, 1.0)
    return sign * x, sign * v


@dataclass(frozen=True)
class _Steady:
    """The dimensionless steady state of one forcing, broadcast over r and zeta.

    Lengths are in units of L (F0/k, Y or m0 e/m) and forces in units of k L (F0, k Y or
    m0 e w_n^2).
    """

    magnification: np.ndarray  # X k / F_applied (M without friction)
    normalized: np.ndarray  # X / L
    phase: np.ndarray  # lag behind the forcing (behind y for the base)
    transmissibility: np.ndarray  # F_T / F_applied, or X / Y for the base
    transmitted: np.ndarray  # F_T / (k L)
    relative: np.ndarray | None  # Z / Y (base)
    relative_phase: np.ndarray | None  # lag of z behind y (base)
    friction_ratio: np.ndarray | None  # b = 4 F / (pi F_applied)
    equivalent_viscous: np.ndarray | None = None  # X / L of the equivalent viscous damping
    sticks: np.ndarray | None = None  # friction: the mass sticks during part of the cycle


def _steady_state(excitation: str, r: Any, zeta: Any, friction: float = 0.0) -> _Steady:
    """Closed-form steady state of the module docstring, broadcast over r and zeta.

    ``friction`` is 4 F / (pi k L): the friction ratio b at r = 1 (b = friction / r^2 for
    the unbalance, whose force grows as w^2). With friction the amplitude, phase and
    transmitted force are Den Hartog's exact continuous motion (:func:`_coulomb_steady`),
    NaN where the mass sticks; ``equivalent_viscous`` keeps the approximation.
    """
    r, zeta = np.asarray(r, float), np.asarray(zeta, float)
    q = 2.0 * zeta * r
    M = magnification_factor(r, zeta)
    phi = phase_lag(r, zeta)
    r2 = r * r
    if excitation == "base":
        T = np.hypot(1.0, q) * M
        with np.errstate(invalid="ignore"):
            return _Steady(M, T, phi - np.arctan(q), T, r2 * T, r2 * M, phi, None)
    b = approximate = sticks = None
    if friction > 0:
        with np.errstate(divide="ignore"):
            b = friction * np.ones_like(r) if excitation == "force" else friction / r2
        approximate = _friction_magnification(r, zeta, b)
        r, zeta, b = np.broadcast_arrays(r, zeta, b)
        x, phi, tr = (np.empty(r.shape) for _ in range(3))
        sticks = np.empty(r.shape, bool)
        for z in np.unique(zeta):
            at = zeta == z
            exact = _coulomb_steady(r[at], float(z), 0.25 * math.pi * b[at])
            x[at], phi[at], tr[at], sticks[at] = (
                exact.amplitude,
                exact.phase,
                exact.transmitted,
                exact.sticks,
            )
        # undamped resonance: unbounded below pi F0 / 4, as for the equivalent damping
        resonant = _resonant(r, zeta) & (b < 1.0)
        x, phi, tr = (
            np.where(resonant, np.inf, x),
            np.where(resonant, 0.5 * math.pi, phi),
            np.where(resonant, np.inf, tr),
        )
        sticks = sticks & ~resonant
        r2 = r * r
    else:
        x, tr = M, np.hypot(1.0, q) * M
    with np.errstate(invalid="ignore"):
        if excitation == "force":
            return _Steady(x, x, phi, tr, tr, None, None, b, approximate, sticks)
        ev = None if approximate is None else r2 * approximate
        return _Steady(x, r2 * x, phi, tr, r2 * tr, None, None, b, ev, sticks)


def _length_scale(system: SDOF, excitation: str, size: float) -> float:
    """L: F0 / k (force), Y (base) or m0 e / m (unbalance)."""
    scales = {"force": size / system.stiffness, "base": size, "unbalance": size / system.m}
    return scales[excitation]


# -- resonance, peaks and half power (Rao sections 3.4, 3.6, 3.7) ---------------------------
def _resonance(wn: float, zeta: float) -> tuple[float | None, float | None]:
    """Peak of M: w_n sqrt(1 - 2 zeta^2) and 1 / (2 zeta sqrt(1 - zeta^2)) (Rao eq. 3.33-3.34)."""
    if zeta * zeta >= 0.5:
        return None, None
    peak = 1.0 / (2.0 * zeta * math.sqrt((1 - zeta) * (1 + zeta))) if zeta > 0 else math.inf
    return wn * math.sqrt(1.0 - 2.0 * zeta * zeta), _scalar(peak)


def _peak_ratio(excitation: str, zeta: float) -> float:
    """Frequency ratio at which this forcing's steady amplitude is largest.

    Without a resonant peak (zeta^2 >= 1/2) the force's X falls monotonically from F0 / k
    at r = 0, and the unbalance's r^2 M rises monotonically to 1 as r -> infinity (Rao
    section 3.7): the ratio is then 0, or ``inf``.
    """
    if excitation == "base":
        # d(T^2)/d(r^2) = 0: 4 zeta^2 u^2 + 2 u - 2 = 0, u = 2 / (1 + sqrt(1 + 8 zeta^2))
        return math.sqrt(2.0 / (1.0 + math.sqrt(1.0 + 8.0 * zeta * zeta)))
    if zeta * zeta >= 0.5:
        return 0.0 if excitation == "force" else math.inf
    s = math.sqrt(1.0 - 2.0 * zeta * zeta)
    return s if excitation == "force" else 1.0 / s  # unbalance: the peak of r^2 M


def _peak(
    excitation: str, zeta: float, wn: float, scale: float
) -> tuple[float | None, float | None]:
    """(frequency [rad/s], amplitude [m]) of the largest steady amplitude (viscous damping).

    The frequency is null (JSON) where the largest amplitude is approached as w -> infinity
    (unbalance, zeta^2 >= 1/2): the amplitude is then its limit m0 e / m.
    """
    r = _peak_ratio(excitation, zeta)
    if math.isinf(r):
        return None, scale
    return r * wn, _scalar(scale * _steady_state(excitation, r, zeta).normalized)


def _half_power(wn: float, zeta: float) -> tuple[float, float]:
    """w_n (sqrt(1 + zeta^2) -+ zeta): where the damper's power c w^2 X^2 / 2 is half its peak."""
    s = math.sqrt(1.0 + zeta * zeta) + zeta
    return wn / s, wn * s


def _amplitude_half_power(wn: float, zeta: float) -> tuple[float | None, float | None]:
    """Where X = X(w_n) / sqrt 2 for a force (Rao eq. 3.36):
    w^2 = w_n^2 (1 - 2 zeta^2 -+ 2 zeta sqrt(1 + zeta^2)); the low one only for zeta < 1/sqrt 8.

    The low root is written as (1 - 8 zeta^2) / (1 - 2 zeta^2 + 2 zeta sqrt(1 + zeta^2)),
    without the cancellation. Undamped there is no band (null).
    """
    if zeta <= 0:
        return None, None
    high = 1.0 - 2.0 * zeta * zeta + 2.0 * zeta * math.sqrt(1.0 + zeta * zeta)
    low = (1.0 - 8.0 * zeta * zeta) / high
    return (wn * math.sqrt(low) if low > 0 else None), wn * math.sqrt(high)


# -- input checks shared by the analyses (their cross-key rules, see model.schema) ----------
def _forcing_problems(system: SDOF, settings: Mapping[str, Any]) -> list[Problem]:
    """Exactly one of the three forcing keys, and a system with a steady state for it."""
    keys = [key for key in FORCINGS if settings[key] is not None]
    problems = []
    if not keys:
        problems.append(
            Problem(
                "force_amplitude",
                "is required: give one of force_amplitude, base_amplitude or unbalance",
            )
        )
    elif len(keys) > 1:
        problems.append(
            Problem(keys[1], f"give one forcing only ({' and '.join(keys)} are both given)")
        )
    if system.stiffness <= 0:
        problems.append(
            Problem("", f"needs a system with a positive stiffness (got k = {system.stiffness:g})")
        )
    if system.c < 0:
        problems.append(
            Problem(
                "",
                "needs a system with non-negative damping: with negative damping "
                f"there is no steady state (got c = {system.c:g})",
            )
        )
    if settings["unbalance"] is not None and system.coordinate == "rotation":
        problems.append(Problem("unbalance", "needs coordinate = 'translation'"))
    if settings["base_amplitude"] is not None and system.friction > 0:
        problems.append(
            Problem(
                "base_amplitude",
                "is not supported with Coulomb friction: give force_amplitude or unbalance",
            )
        )
    return problems


def _forcing(settings: Mapping[str, Any]) -> tuple[str, float]:
    """(excitation, its amplitude) of the one forcing given (checked by _forcing_problems)."""
    key = next(key for key in FORCINGS if settings[key] is not None)
    return FORCINGS[key], float(settings[key])


def _forcing_keys(force_amplitude: Any, base_amplitude: Any, unbalance: Any) -> dict[str, Any]:
    return {
        "force_amplitude": force_amplitude,
        "base_amplitude": base_amplitude,
        "unbalance": unbalance,
    }


def _plot_curves(ax: Any, r: np.ndarray, curves: np.ndarray, zetas: np.ndarray, log: bool) -> None:
    """One line per damping ratio; an undamped curve's infinite peak is clipped to the view."""
    for zeta, y in zip(zetas, curves, strict=True):
        ax.plot(r, np.where(np.isfinite(y), y, np.nan), label=f"ζ = {zeta:.4g}")
    if log:
        ax.set_xscale("log")
        ax.set_yscale("log")
    ax.set_xlabel("frequency ratio r = w / w_n")
    if np.any(zetas == 0):
        damped = [y[np.isfinite(y)] for zeta, y in zip(zetas, curves, strict=True) if zeta > 0]
        tops = [d.max() for d in damped if d.size]
        top = max(3.0, 1.3 * max(tops)) if tops else 10.0
        ax.set_ylim(top=top) if log else ax.set_ylim(0.0, top)
