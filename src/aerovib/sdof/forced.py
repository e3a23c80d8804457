r"""Harmonically forced vibration of an sdof system: steady state, total response, sweeps.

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

The total response from x(0), x'(0) is the steady state plus the free response from the
remaining initial conditions (:func:`aerovib.sdof.free.free_response`). Undamped, the
response from rest, (F0 / k) (sin wt - r sin w_n t) / (1 - r^2), is written as

    (F0 / k) [sin w_n t - w_n t cos((w + w_n) t / 2) sinc((1 - r) w_n t / 2)] / (1 + r),

which stays exact through resonance, where it becomes the growing solution
(F0 / 2k) (sin w_n t - w_n t cos w_n t) (Rao section 3.3): no division by 1 - r^2.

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
from typing import Annotated, Any, Literal

import numpy as np
from pydantic import Field

from ..errors import AnalysisError, Problem
from ..results import Result, new_axes, value
from ..schema import analysis
from ..units import quantity
from .free import free_response
from .system import SDOF, rotational_rows

__all__ = [
    "FrequencySweep",
    "HarmonicResponse",
    "frequency_sweep",
    "harmonic_response",
    "magnification_factor",
    "phase_lag",
    "transmissibility",
]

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
    return {"force": size / system.k, "base": size, "unbalance": size / system.m}[excitation]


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
    if system.k <= 0:
        problems.append(
            Problem("", f"needs a system with a positive stiffness (got k = {system.k:g})")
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


def _harmonic_problems(system: SDOF, settings: Mapping[str, Any]) -> list[Problem]:
    """The forcing, and no initial conditions with friction (the result is the steady state)."""
    problems = _forcing_problems(system, settings)
    if system.friction > 0:
        for key in ("initial_displacement", "initial_velocity"):
            if settings[key] != 0:
                message = "is not used with Coulomb friction: the result is the steady state alone"
                problems.append(Problem(key, message))
                break
    return problems


def _sweep_range(system: SDOF, settings: Mapping[str, Any]) -> tuple[float, float]:
    """(low, high) of a frequency sweep: given, or 0 (0.1 w_n log) to 3 w_n (10 w_n log)."""
    wn, log = system.natural_frequency_rad_s, settings["spacing"] == "log"
    low, high = settings["frequency_min"], settings["frequency_max"]
    low = low if low is not None else (0.1 * wn if log else 0.0)
    high = high if high is not None else (10.0 * wn if log else 3.0 * wn)
    return low, high


def _sweep_problems(system: SDOF, settings: Mapping[str, Any]) -> list[Problem]:
    """The forcing, and a frequency range low < high (low > 0 when log-spaced)."""
    problems = _forcing_problems(system, settings)
    if system.k <= 0:
        return problems  # no w_n: the default range does not exist
    low, high = _sweep_range(system, settings)
    if settings["spacing"] == "log" and low <= 0:
        problems.append(
            Problem("frequency_min", f"must be positive with spacing = 'log' (got {low:g} rad/s)")
        )
    if high <= low:
        problems.append(
            Problem(
                "frequency_max",
                f"must be greater than frequency_min ({low:.6g} rad/s) (got {high:.6g} rad/s)",
            )
        )
    return problems


# -- time response ---------------------------------------------------------------------------
def _undamped_from_rest(
    delta: float, r: float, wn: float, t: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """x, v of x'' + wn^2 x = wn^2 delta sin(r wn t) from rest (module docstring), any r >= 0."""
    sinc = np.sinc((1.0 - r) * wn * t / (2.0 * math.pi))  # sin(a) / a, a = (1 - r) wn t / 2
    half = 0.5 * (1.0 + r) * wn * t
    x = delta / (1.0 + r) * (np.sin(wn * t) - wn * t * np.cos(half) * sinc)
    v = delta * r * wn * wn * t * np.sin(half) * sinc / (1.0 + r)
    return x, v


def _time_grid(w: float, wn: float, duration: float | None, points: int | None) -> np.ndarray:
    """Default: ten periods of the slower of w and w_n, 20 samples in the faster period."""
    end = duration or 10.0 * 2.0 * math.pi / min(w, wn)
    if points is None:
        points = int(min(max(1001, 20.0 * end * max(w, wn) / (2.0 * math.pi) + 1), 50_001))
    return np.linspace(0.0, end, points)


# -- harmonic: one frequency ------------------------------------------------------------------
@dataclass(frozen=True)
class HarmonicResponse(Result):
    """Response of an sdof system to a harmonic forcing (sdof ``harmonic``)."""

    coordinate: str = value("", "translation or rotation")
    excitation: str = value("", "force, base (support motion) or unbalance")
    frequency_rad_s: float = value("rad/s", "forcing frequency w")
    frequency_hz: float = value("Hz", "w / 2 pi")
    frequency_ratio: float = value("", "r = w / w_n")
    natural_frequency_rad_s: float = value("rad/s", "w_n = sqrt(k/m)")
    damping_ratio: float = value("", "zeta = c / c_c (viscous)")
    force_amplitude: float | None = value("N", "applied force amplitude: F0, or m0 e w^2")
    amplitude: float | None = value(
        "m", "steady-state amplitude X of x = X sin(wt - phi) (null at undamped resonance)"
    )
    phase: float = value(
        "rad",
        "phase lag phi of x behind the forcing (behind y for the base); with friction, of the "
        "displacement's peak behind the force's",
    )
    magnification_factor: float | None = value(
        "", "M = 1 / sqrt((1 - r^2)^2 + (2 zeta r)^2); X k / F0 with friction"
    )
    normalized_amplitude: float | None = value(
        "", "X / (F0/k) (force), X / Y (base), m X / (m0 e) (unbalance)"
    )
    transmissibility: float | None = value(
        "", "force transmissibility F_T / F0 (force, unbalance), X / Y (base)"
    )
    force_transmissibility: float | None = value(
        "", "F_T / F0 (force, unbalance); F_T / (k Y) = r^2 X / Y (base)"
    )
    displacement_transmissibility: float | None = value("", "X / Y (base excitation)")
    transmitted_force: float | None = value("N", "amplitude F_T of the force on the base")
    isolation_efficiency: float | None = value(
        "", "1 - transmissibility (negative: the mounting amplifies)"
    )
    relative_amplitude: float | None = value("m", "amplitude of z = x - y (base excitation)")
    relative_phase: float | None = value("rad", "phase lag of z behind y (base excitation)")
    resonance_frequency_rad_s: float | None = value(
        "rad/s", "peak of M, w_n sqrt(1 - 2 zeta^2) (null when zeta >= 1/sqrt 2)"
    )
    peak_magnification: float | None = value(
        "", "1 / (2 zeta sqrt(1 - zeta^2)) (null undamped or when zeta >= 1/sqrt 2)"
    )
    peak_amplitude_frequency_rad_s: float | None = value(
        "rad/s",
        "where this forcing's amplitude X is largest (viscous damping only): 0 for a force "
        "when zeta >= 1/sqrt 2, null for an unbalance then (the largest is approached as "
        "w -> infinity)",
    )
    peak_amplitude: float | None = value(
        "m", "the largest steady amplitude X over frequency (F0 / k, m0 e / m without a peak)"
    )
    half_power_frequency_low_rad_s: float | None = value(
        "rad/s", "the damper-power half-power point (alias of damper_half_power_frequency_low)"
    )
    half_power_frequency_high_rad_s: float | None = value(
        "rad/s", "alias of damper_half_power_frequency_high_rad_s"
    )
    damper_half_power_frequency_low_rad_s: float | None = value(
        "rad/s", "w_1 = w_n (sqrt(1 + zeta^2) - zeta): the damper's power is half its peak"
    )
    damper_half_power_frequency_high_rad_s: float | None = value(
        "rad/s", "w_2 = w_n (sqrt(1 + zeta^2) + zeta)"
    )
    amplitude_half_power_frequency_low_rad_s: float | None = value(
        "rad/s",
        "where the force's X = X(w_n) / sqrt 2 (Rao eq. 3.36): w^2 = w_n^2 (1 - 2 zeta^2 - "
        "2 zeta sqrt(1 + zeta^2)); null for zeta >= 1/sqrt 8",
    )
    amplitude_half_power_frequency_high_rad_s: float | None = value(
        "rad/s", "w^2 = w_n^2 (1 - 2 zeta^2 + 2 zeta sqrt(1 + zeta^2))"
    )
    bandwidth_rad_s: float = value(
        "rad/s", "damper-power half-power bandwidth w_2 - w_1 = 2 zeta w_n (exact)"
    )
    quality_factor: float | None = value("", "Q = 1 / (2 zeta) = w_n / (w_2 - w_1)")
    resonant: bool = value("", "undamped resonance: the amplitude grows without bound")
    resonant_growth_rate: float | None = value(
        "m/s", "at undamped resonance, the growth of x = -(F0 w_n / 2k) t cos w_n t"
    )
    friction_force: float | None = value("N", "Coulomb friction F")
    equivalent_viscous_amplitude: float | None = value(
        "m",
        "Coulomb friction: the approximate X of equivalent viscous damping (Rao); "
        "`amplitude` is Den Hartog's exact continuous motion",
    )
    equivalent_damping: float | None = value(
        "N s/m", "c_eq = 4 F / (pi w X_eq), X_eq the equivalent viscous amplitude"
    )
    friction_force_limit: float | None = value(
        "N", "pi F0 / 4: above it neither the exact nor the approximate motion is continuous"
    )
    includes_transient: bool = value(
        "", "x(t) is transient + steady state (false with friction: steady state only)"
    )
    time: np.ndarray = value("s", "sample times")
    displacement: np.ndarray = value("m", "total response x(t)")
    velocity: np.ndarray = value("m/s", "x'(t)")
    steady_state: np.ndarray = value("m", "the steady-state (particular) part of x(t)")
    reference_amplitude: float = value("m", "L = F0/k, Y or m0 e/m", table=False)
    stiffness: float = value("N/m", "k", table=False)

    def summary(self) -> list[tuple[str, str, str]]:
        rows = super().summary()
        return rotational_rows(rows) if self.coordinate == "rotation" else rows

    def figures(self) -> dict[str, Any]:
        return {"response": self.plot, "frequency_response": self.plot_frequency_response}

    def plot(self, ax: Any = None) -> Any:
        """x(t) (total) and its steady-state part; the growth envelope at resonance."""
        ax = new_axes(ax)
        unit = "rad" if self.coordinate == "rotation" else "m"
        ax.plot(self.time, self.displacement, color="C0", label="x(t)")
        ax.plot(self.time, self.steady_state, "--", color="C1", lw=1, label="steady state")
        if self.resonant_growth_rate:
            envelope = self.resonant_growth_rate * self.time
            ax.plot(self.time, envelope, ":", color="C3", lw=1, label="growth envelope")
            ax.plot(self.time, -envelope, ":", color="C3", lw=1)
        ax.axhline(0, color="0.6", lw=0.6)
        ax.set_xlabel("time [s]")
        ax.set_ylabel(f"displacement [{unit}]")
        resonance = " (undamped resonance)" if self.resonant else ""
        ax.set_title(
            f"{self.excitation.capitalize()} excitation at r = {self.frequency_ratio:.4g}"
            f"{resonance}"
        )
        ax.legend(loc="best")
        return ax

    def plot_frequency_response(self, ax: Any = None) -> Any:
        """This forcing's normalized amplitude against r, with the operating point marked."""
        ax = new_axes(ax)
        r = np.linspace(0.0, max(3.0, 1.3 * self.frequency_ratio), 601)
        friction = (
            4 * (self.friction_force or 0.0) / (math.pi * self.stiffness * self.reference_amplitude)
        )
        curve = _steady_state(self.excitation, r, self.damping_ratio, friction).normalized
        _plot_curves(ax, r, curve[None, :], np.array([self.damping_ratio]), log=False)
        if self.normalized_amplitude is not None:
            ax.plot(
                [self.frequency_ratio],
                [self.normalized_amplitude],
                "o",
                color="C3",
                label=f"operating point r = {self.frequency_ratio:.4g}",
            )
        ax.set_ylabel(NORMALIZED[self.excitation])
        ax.set_title("Steady-state amplitude against frequency ratio")
        ax.legend(loc="best")
        return ax


def _forcing_keys(force_amplitude: Any, base_amplitude: Any, unbalance: Any) -> dict[str, Any]:
    return {
        "force_amplitude": force_amplitude,
        "base_amplitude": base_amplitude,
        "unbalance": unbalance,
    }


@analysis(check=_harmonic_problems)
def harmonic_response(
    system: SDOF,
    *,
    force_amplitude: ForceAmplitude | None = None,
    base_amplitude: BaseAmplitude | None = None,
    unbalance: Unbalance | None = None,
    frequency: quantity("frequency", "positive"),
    initial_displacement: quantity("length", rotational="angle") = 0.0,
    initial_velocity: quantity("velocity", rotational="frequency") = 0.0,
    duration: quantity("time", "positive") | None = None,
    points: Points | None = None,
) -> HarmonicResponse:
    """Steady state and total response to a harmonic force, support motion or unbalance.

    Parameters
    ----------
    system : SDOF
        Positive stiffness, non-negative damping; Coulomb friction with ``force_amplitude``
        or ``unbalance`` (Den Hartog's exact continuous motion, steady state only).
    force_amplitude : float or str [N or N m], optional
        F0 of the force F0 sin wt (a torque for ``coordinate = "rotation"``).
    base_amplitude : float or str [m or rad], optional
        Y of the support motion y = Y sin wt.
    unbalance : float or str [kg m], optional
        m0 e, eccentric mass times eccentricity: the force m0 e w^2 sin wt. The system's
        mass is the total mass, eccentric mass included. Give exactly one of the three.
    frequency : float or str [rad/s]
        The forcing frequency w; ``"1750 rpm"`` and ``"10 Hz"`` convert.
    initial_displacement : float or str [m or rad]
        x(0) of the total response (default 0: from rest).
    initial_velocity : float or str [m/s or rad/s]
        x'(0).
    duration : float or str [s], optional
        Default: ten periods of the slower of w and w_n.
    points : int, optional
        Samples of the time response, 2 to 10,000,000 (default: 20 in the faster period,
        at least 1001, at most 50,001).

    Returns
    -------
    HarmonicResponse
        ``amplitude``, ``phase``, ``magnification_factor``; ``transmissibility``,
        ``transmitted_force``, ``isolation_efficiency``; base: ``displacement_transmissibility``,
        ``relative_amplitude``; ``resonance_frequency_rad_s``, ``peak_magnification``,
        half-power points, ``bandwidth_rad_s``, ``quality_factor``; ``time``, ``displacement``.

    Raises
    ------
    ModelError
        No forcing or more than one; unbalance on a rotational system; base excitation or
        initial conditions with friction; a stiffness <= 0 or a negative damping.
    AnalysisError
        Coulomb friction under which the mass sticks during part of the cycle (outside
        Den Hartog's continuous motion, always when F >= pi F0 / 4).

    Notes
    -----
    The closed forms are in the module docstring (Rao, 6th ed., sections 3.3-3.7 and
    chapter 9; Den Hartog for friction). At undamped resonance (zeta = 0 and |r - 1| <=
    1e-12) there is no steady state: ``amplitude`` is null and ``resonant_growth_rate``
    gives the growth of the envelope (with friction, by the same energy balance,
    (F0 - 4 F / pi) w_n / 2k).

    Examples
    --------
    Rao's vehicle on a sinusoidal road (section 3.6): 1200 kg, 400 kN/m, zeta = 0.5, road
    amplitude 0.05 m and wavelength 6 m at 20 km/h (w = 2 pi v / lambda).

    >>> from aerovib import SDOF
    >>> car = SDOF(mass=1200, stiffness="400 kN/m", damping_ratio=0.5)
    >>> r = car.harmonic(base_amplitude="0.05 m", frequency=2 * math.pi * (20 / 3.6) / 6)
    >>> round(r.amplitude, 4), round(r.displacement_transmissibility, 4)
    (0.055, 1.101)
    """
    excitation, size = _forcing(_forcing_keys(force_amplitude, base_amplitude, unbalance))
    friction = system.friction
    x0, v0 = initial_displacement, initial_velocity
    m, c, k = system.m, system.c, system.k
    wn, zeta, w = system.natural_frequency_rad_s, system.zeta, frequency
    r = w / wn
    scale = _length_scale(system, excitation, size)
    s = _steady_state(excitation, r, zeta, 4 * friction / (math.pi * k * scale))
    f0 = None if excitation == "base" else k * scale * (1.0 if excitation == "force" else r * r)
    b = float(s.friction_ratio) if s.friction_ratio is not None else 0.0
    if s.sticks is not None and bool(s.sticks):
        approximate = _scalar(scale * s.equivalent_viscous)
        hint = (
            f"; the equivalent viscous approximation gives X = {approximate:.6g}"
            if approximate is not None
            else f"; the equivalent viscous approximation needs F < pi F0 / 4 = "
            f"{math.pi * f0 / 4:.6g} and has no steady motion either"
        )
        raise AnalysisError(
            f"with Coulomb friction F = {friction:.6g} under F0 = {f0:.6g} at r = {r:.6g} the "
            "mass sticks during part of each cycle (outside Den Hartog's region of continuous "
            "motion): the exact stick-slip steady state is not computed" + hint
        )
    amplitude, phi = _scalar(scale * s.normalized), float(s.phase)
    approximate = None if s.equivalent_viscous is None else _scalar(scale * s.equivalent_viscous)
    resonant = bool(_resonant(r, zeta))
    # the static deflection of the undamped forcing: F0 / k, m0 e w^2 / k, or Y (k Y / k)
    delta = scale * (r * r if excitation == "unbalance" else 1.0)
    growth = (1.0 - b) * delta * wn / 2.0 if resonant else None

    t = _time_grid(w, wn, duration, points)
    if resonant:
        steady = -growth * t * np.cos(w * t)
        steady_v = -growth * (np.cos(w * t) - w * t * np.sin(w * t))
    else:
        steady = amplitude * np.sin(w * t - phi)
        steady_v = amplitude * w * np.cos(w * t - phi)
    if friction > 0:
        if not resonant:
            beta = friction / f0
            steady, steady_v = _coulomb_history(r, zeta, beta, wn * t)
            steady, steady_v = (f0 / k) * steady, (f0 / k) * wn * steady_v
        x, v = steady, steady_v
    elif c == 0:
        xh, vh = free_response(m, 0.0, k, x0, v0, t)
        xf, vf = _undamped_from_rest(delta, r, wn, t)
        x, v = xh + xf, vh + vf
    else:
        xh, vh = free_response(m, c, k, x0 - steady[0], v0 - steady_v[0], t)
        x, v = xh + steady, vh + steady_v

    w_res, peak_m = _resonance(wn, zeta)
    w_peak, peak = _peak(excitation, zeta, wn, scale) if friction == 0 else (None, None)
    low, high = _half_power(wn, zeta)
    amplitude_low, amplitude_high = _amplitude_half_power(wn, zeta)
    tr = _scalar(s.transmissibility)
    base = excitation == "base"
    return HarmonicResponse(
        coordinate=system.coordinate,
        excitation=excitation,
        frequency_rad_s=w,
        frequency_hz=w / (2 * math.pi),
        frequency_ratio=r,
        natural_frequency_rad_s=wn,
        damping_ratio=zeta,
        force_amplitude=f0,
        amplitude=amplitude,
        phase=phi,
        magnification_factor=_scalar(s.magnification),
        normalized_amplitude=_scalar(s.normalized),
        transmissibility=tr,
        force_transmissibility=_scalar(s.transmitted) if base else tr,
        displacement_transmissibility=tr if base else None,
        transmitted_force=_scalar(k * scale * s.transmitted),
        isolation_efficiency=1.0 - tr if tr is not None else None,
        relative_amplitude=_scalar(scale * s.relative) if base else None,
        relative_phase=float(s.relative_phase) if base else None,
        resonance_frequency_rad_s=w_res,
        peak_magnification=peak_m,
        peak_amplitude_frequency_rad_s=w_peak,
        peak_amplitude=peak,
        half_power_frequency_low_rad_s=low,
        half_power_frequency_high_rad_s=high,
        damper_half_power_frequency_low_rad_s=low,
        damper_half_power_frequency_high_rad_s=high,
        amplitude_half_power_frequency_low_rad_s=amplitude_low,
        amplitude_half_power_frequency_high_rad_s=amplitude_high,
        bandwidth_rad_s=2.0 * zeta * wn,  # = high - low exactly, without the cancellation
        quality_factor=_scalar(1.0 / (2.0 * zeta)) if zeta > 0 else None,
        resonant=resonant,
        resonant_growth_rate=growth,
        friction_force=friction or None,
        equivalent_viscous_amplitude=approximate,
        equivalent_damping=4 * friction / (math.pi * w * approximate)
        if friction and approximate
        else None,
        friction_force_limit=math.pi * f0 / 4 if friction else None,
        includes_transient=friction == 0,
        time=t,
        displacement=x,
        velocity=v,
        steady_state=steady,
        reference_amplitude=scale,
        stiffness=k,
    )


# -- frequency_sweep: curves against frequency ------------------------------------------------
@dataclass(frozen=True)
class FrequencySweep(Result):
    """Steady state over a frequency range (docs/model-reference.md, sdof ``frequency_sweep``).

    The curves are one list per damping ratio when a family ``damping_ratios`` was asked for,
    else one list for the system's own damping ratio.
    """

    coordinate: str = value("", "translation or rotation")
    excitation: str = value("", "force, base (support motion) or unbalance")
    spacing: str = value("", "linear or log")
    natural_frequency_rad_s: float = value("rad/s", "w_n = sqrt(k/m)")
    damping_ratio: Any = value("", "zeta of each curve (a list for a family)")
    frequency_rad_s: np.ndarray = value("rad/s", "forcing frequencies w")
    frequency_hz: np.ndarray = value("Hz", "w / 2 pi")
    frequency_ratio: np.ndarray = value("", "r = w / w_n")
    amplitude: np.ndarray = value("m", "steady-state amplitude X (null at undamped resonance)")
    phase: np.ndarray = value("rad", "phase lag behind the forcing (behind y for the base)")
    magnification_factor: np.ndarray = value("", "M = 1 / sqrt((1 - r^2)^2 + (2 zeta r)^2)")
    normalized_amplitude: np.ndarray = value(
        "", "X / (F0/k) (force), X / Y (base), m X / (m0 e) (unbalance)"
    )
    transmissibility: np.ndarray = value(
        "", "F_T / F0 (force, unbalance) or X / Y (base): sqrt(1 + (2 zeta r)^2) M"
    )
    transmitted_force: np.ndarray = value("N", "amplitude of the force on the base")
    relative_amplitude: np.ndarray | None = value("m", "amplitude of z = x - y (base)")
    equivalent_viscous_amplitude: np.ndarray | None = value(
        "m", "Coulomb friction: X of the equivalent viscous approximation (null: F >= pi F0 / 4)"
    )
    stick_slip: np.ndarray | None = value(
        "",
        "Coulomb friction: true where the mass sticks during part of the cycle (outside Den "
        "Hartog's continuous motion; the exact amplitude is null there, not computed)",
    )
    resonance_frequency_rad_s: Any = value(
        "rad/s", "peak of M, w_n sqrt(1 - 2 zeta^2), per curve (null when zeta >= 1/sqrt 2)"
    )
    peak_magnification: Any = value("", "1 / (2 zeta sqrt(1 - zeta^2)), per curve")
    peak_amplitude_frequency_rad_s: Any = value(
        "rad/s", "where this forcing's amplitude peaks, per curve"
    )
    peak_amplitude: Any = value("m", "the peak steady amplitude, per curve")
    isolation_frequency_rad_s: float = value(
        "rad/s", "sqrt 2 w_n: above it the transmissibility is below 1, for every zeta"
    )
    reference_amplitude: float = value("m", "L = F0/k, Y or m0 e/m", table=False)

    def summary(self) -> list[tuple[str, str, str]]:
        rows = super().summary()
        return rotational_rows(rows) if self.coordinate == "rotation" else rows

    def figures(self) -> dict[str, Any]:
        return {
            "amplitude": self.plot,
            "phase": self.plot_phase,
            "transmissibility": self.plot_transmissibility,
        }

    def _zetas(self) -> np.ndarray:
        return np.atleast_1d(np.asarray(self.damping_ratio, float))

    def plot(self, ax: Any = None) -> Any:
        """The normalized amplitude against r, one curve per zeta, peaks and r = 1 marked."""
        ax = new_axes(ax)
        r, zetas = self.frequency_ratio, self._zetas()
        _plot_curves(ax, r, np.atleast_2d(self.normalized_amplitude), zetas, self.spacing == "log")
        peaks_r = np.atleast_1d(np.asarray(self.peak_amplitude_frequency_rad_s, float))
        peaks_x = np.atleast_1d(np.asarray(self.peak_amplitude, float))
        ok = np.isfinite(peaks_r) & np.isfinite(peaks_x)
        if ok.any():
            ax.plot(
                peaks_r[ok] / self.natural_frequency_rad_s,
                peaks_x[ok] / self.reference_amplitude,
                "v",
                color="k",
                ms=5,
                label="peak",
            )
        ax.axvline(1.0, color="0.5", ls=":", lw=0.8, label="resonance r = 1")
        ax.set_ylabel(NORMALIZED[self.excitation])
        ax.set_title(
            f"{self.excitation.capitalize()} excitation: steady-state amplitude "
            f"(w_n = {self.natural_frequency_rad_s:.4g} rad/s)"
        )
        ax.legend(loc="best", fontsize="small")
        return ax

    def plot_phase(self, ax: Any = None) -> Any:
        """The phase lag [deg] against r, one curve per zeta."""
        ax = new_axes(ax)
        degrees = np.degrees(np.atleast_2d(self.phase))
        _plot_curves(ax, self.frequency_ratio, degrees, self._zetas(), False)
        if self.spacing == "log":
            ax.set_xscale("log")
        ax.axhline(90.0, color="0.5", ls=":", lw=0.8)
        ax.axvline(1.0, color="0.5", ls=":", lw=0.8)
        ax.set_ylim(0.0, 180.0)
        ax.set_yticks([0, 45, 90, 135, 180])
        ax.set_ylabel("phase lag [deg]")
        ax.set_title("Phase lag of the response behind the forcing")
        ax.legend(loc="best", fontsize="small")
        return ax

    def plot_transmissibility(self, ax: Any = None) -> Any:
        """The transmissibility against r, with T = 1 and the sqrt 2 crossing marked."""
        ax = new_axes(ax)
        r, zetas = self.frequency_ratio, self._zetas()
        log = self.spacing == "log"
        _plot_curves(ax, r, np.atleast_2d(self.transmissibility), zetas, log)
        ax.axhline(1.0, color="0.4", lw=0.8)
        root2 = math.sqrt(2.0)
        ax.axvline(root2, color="C3", ls="--", lw=0.8, label="r = √2: T = 1 for every ζ")
        if r.max() > root2:
            ax.axvspan(root2, r.max(), color="C2", alpha=0.08, label="isolation (T < 1)")
        name = "X / Y" if self.excitation == "base" else "F_T / F0"
        ax.set_ylabel(f"transmissibility {name}")
        ax.set_title("Transmissibility")
        ax.legend(loc="best", fontsize="small")
        return ax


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


@analysis(check=_sweep_problems)
def frequency_sweep(
    system: SDOF,
    *,
    force_amplitude: ForceAmplitude | None = None,
    base_amplitude: BaseAmplitude | None = None,
    unbalance: Unbalance | None = None,
    frequency_min: quantity("frequency", "nonnegative") | None = None,
    frequency_max: quantity("frequency", "positive") | None = None,
    points: Points = 1001,
    spacing: Literal["linear", "log"] = "linear",
    damping_ratios: list[quantity("dimensionless", "nonnegative")] | None = None,
) -> FrequencySweep:
    """Amplitude, phase and transmissibility over a range of forcing frequencies.

    Parameters
    ----------
    system : SDOF
        As for :func:`harmonic_response`.
    force_amplitude : float or str [N or N m], optional
        F0 of the force F0 sin wt.
    base_amplitude : float or str [m or rad], optional
        Y of the support motion y = Y sin wt.
    unbalance : float or str [kg m], optional
        m0 e, eccentric mass times eccentricity. Give exactly one of the three.
    frequency_min : float or str [rad/s], optional
        Lowest frequency; default 0 (linear) or 0.1 w_n (log).
    frequency_max : float or str [rad/s], optional
        Highest frequency; default 3 w_n (linear) or 10 w_n (log).
    points : int
        Number of frequencies, 2 to 10,000,000.
    spacing : {"linear", "log"}
        Frequencies evenly or logarithmically spaced; the plots use the same axes.
    damping_ratios : list of float, optional
        A family of curves, one per damping ratio (replacing the system's own).

    Returns
    -------
    FrequencySweep
        ``frequency_rad_s``, ``frequency_ratio``, ``amplitude``, ``phase``,
        ``magnification_factor``, ``normalized_amplitude``, ``transmissibility``,
        ``transmitted_force`` (one list per damping ratio for a family), with the resonance
        and peak values per curve and ``isolation_frequency_rad_s`` = sqrt 2 w_n.

    Notes
    -----
    Every curve is a closed form of :func:`harmonic_response`, evaluated as one array
    operation over frequencies and damping ratios. With Coulomb friction the amplitude is
    Den Hartog's exact continuous motion, null (with ``stick_slip`` true) where the mass
    sticks during part of the cycle; ``equivalent_viscous_amplitude`` is the approximation.

    Examples
    --------
    >>> from aerovib import SDOF
    >>> s = SDOF(mass=1, stiffness=100).frequency_sweep(
    ...     force_amplitude=1, frequency_max=20, points=5, damping_ratios=[0.1, 0.5])
    >>> s.frequency_ratio.tolist()
    [0.0, 0.5, 1.0, 1.5, 2.0]
    >>> s.magnification_factor[:, 2].tolist()  # 1 / (2 zeta) at r = 1
    [5.0, 1.0]
    """
    excitation, size = _forcing(_forcing_keys(force_amplitude, base_amplitude, unbalance))
    wn, k = system.natural_frequency_rad_s, system.k
    log = spacing == "log"
    low, high = _sweep_range(
        system, {"spacing": spacing, "frequency_min": frequency_min, "frequency_max": frequency_max}
    )
    w = np.geomspace(low, high, points) if log else np.linspace(low, high, points)
    family = damping_ratios is not None
    zetas = np.asarray(damping_ratios if family else [system.zeta], float)
    scale = _length_scale(system, excitation, size)
    friction = 4 * system.friction / (math.pi * k * scale)
    s = _steady_state(excitation, w / wn, zetas[:, None], friction)

    def per_curve(values: list[float | None]) -> Any:
        array = np.array([np.nan if v is None else v for v in values])
        return array if family else values[0]

    resonance = [_resonance(wn, z) for z in zetas.tolist()]
    peaks = [
        _peak(excitation, z, wn, scale) if system.friction == 0 else (None, None)
        for z in zetas.tolist()
    ]

    def curves(a: np.ndarray | None) -> np.ndarray | None:
        return None if a is None else (a if family else a[0])

    return FrequencySweep(
        coordinate=system.coordinate,
        excitation=excitation,
        spacing=spacing,
        natural_frequency_rad_s=wn,
        damping_ratio=zetas if family else float(zetas[0]),
        frequency_rad_s=w,
        frequency_hz=w / (2 * math.pi),
        frequency_ratio=w / wn,
        amplitude=curves(scale * s.normalized),
        phase=curves(s.phase),
        magnification_factor=curves(s.magnification),
        normalized_amplitude=curves(s.normalized),
        transmissibility=curves(s.transmissibility),
        transmitted_force=curves(k * scale * s.transmitted),
        relative_amplitude=curves(None if s.relative is None else scale * s.relative),
        equivalent_viscous_amplitude=curves(
            None if s.equivalent_viscous is None else scale * s.equivalent_viscous
        ),
        stick_slip=curves(s.sticks),
        resonance_frequency_rad_s=per_curve([res[0] for res in resonance]),
        peak_magnification=per_curve([res[1] for res in resonance]),
        peak_amplitude_frequency_rad_s=per_curve([p[0] for p in peaks]),
        peak_amplitude=per_curve([p[1] for p in peaks]),
        isolation_frequency_rad_s=math.sqrt(2.0) * wn,
        reference_amplitude=scale,
    )
