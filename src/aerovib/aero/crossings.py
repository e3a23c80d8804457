"""The changes of stability of a flutter sweep, each refined to machine precision.

:func:`aerovib.aero.flutter.solve_flutter` finds, on a :class:`aerovib.aero.sweeps.RootSweep`,
every interval where a mode's Re s (k method: g) changes sign (:func:`_crossing_speeds`), the
bracket around its exact zero (:func:`_bracket`), and the zero by Brent's method on the
continued root (:func:`_refine`, the root of the method's state matrices: p-k, g, p or k).
"""

from __future__ import annotations

import numpy as np
import scipy.optimize

from . import sweeps as _sweeps
from .sweeps import (
    UNSTABLE,
    _choose,
    _eig_candidates,
    _k_eig,
    _k_values,
    _mac,
    _p_state,
    _pk_from,
    _take,
)


def _crossing_speeds(sweep: _sweeps.RootSweep, method: str) -> list[tuple[int, int, str]]:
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
    sweep: _sweeps.RootSweep, method: str, j: int, i: int, direction: str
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


def _refine(system, sweep, method, j, i, direction, tolerance, max_iterations, state=None):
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
            # mode j alone: each root iterates on its own k, so the others would not change it
            s, v, k, _ = _pk_from(
                system,
                speed,
                sweep.roots[i][j : j + 1],
                v_i[j : j + 1],
                tolerance,
                max_iterations,
                True,
                state,
            )
            return s[0], k[0], v[0]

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


def _unstable_at_start(sweep: _sweeps.RootSweep, method: str, w_ref: float) -> list[int]:
    """Oscillatory modes already unstable at the first point of the sweep."""
    s0 = sweep.roots[0]
    if method == "k":
        bad = sweep.damping[0] > 2 * UNSTABLE
    else:
        bad = s0.real > UNSTABLE * np.abs(s0)
    return [j for j in np.flatnonzero(bad) if abs(s0[j].imag) > 1e-6 * w_ref]
