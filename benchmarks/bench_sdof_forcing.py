"""Response of an sdof system to a 1,000,000-sample arbitrary force: the exact discretization
(``forced_response`` with a table) against ``solve_ivp`` (RK45, rtol 1e-8) and ``lsim``.

The force is a sum of three sines, so that the true response is known in closed form (each
harmonic's steady state plus the free response that starts the motion at rest) and every
method's error is measured against it, not against another method.

Goal: the exact discretization at least 100x faster than RK45, at its accuracy (1.7e-7 of
the peak) or better. Its time is the table's validation (times increasing, evenly spaced),
the two second-order filters of the recurrence (``scipy.signal.lfilter``, one per row of the
state, with the input's direct term folded into their numerators; run side by side on two
cores, 6.6 ms instead of 15 ms, as ``aerovib.numerics.threads.concurrently``) and the peak search
between samples (screened by the largest slope); an even record on its own grid is read
without resampling. ``scipy.signal`` is imported by the filters only, not by ``import
aerovib``: it is one of scipy's dearest imports (see ``bench_startup.py``).
"""

import numpy as np
import scipy.signal
from run import Row, best_of
from scipy.integrate import solve_ivp

import aerovib
from aerovib.sdof import free_response
from aerovib.sdof.transient import forced_response

AMPLITUDES = np.array([30.0, 10.0, 4.0])  # N
FREQUENCIES = np.array([3.0, 17.0, 45.0])  # rad/s


def force(t):
    return np.sin(np.multiply.outer(t, FREQUENCIES)) @ AMPLITUDES


def exact(m, c, k, t):
    """Closed form from rest: sum of A |G| sin(W t - phi) plus the free response."""
    g = 1.0 / (k - m * FREQUENCIES**2 + 1j * c * FREQUENCIES)
    phase = np.multiply.outer(t, FREQUENCIES)
    steady = (AMPLITUDES * g * np.exp(1j * phase) / 1j).real.sum(axis=-1)
    x0 = float((AMPLITUDES * g / 1j).real.sum())
    v0 = float((AMPLITUDES * g * FREQUENCIES).real.sum())
    free, _ = free_response(m, c, k, -x0, -v0, t)
    return steady + free


def run(quick: bool = False) -> list[Row]:
    n = 30_000 if quick else 1_000_000
    duration = 100.0
    system = aerovib.SDOF(mass=1.0, stiffness=400.0, damping_ratio=0.02)
    m, c, k = system.m, system.c, system.stiffness
    t = np.linspace(0.0, duration, n)
    f = force(t)
    reference = exact(m, c, k, t)
    scale = np.max(np.abs(reference))

    def error(x):
        return f"max error {np.max(np.abs(x - reference)) / scale:.1e} of the peak"

    table = {"table": {"time": t, "value": f}}

    def ours(method="exact"):
        return forced_response(system, force=table, duration=duration, method=method)

    def ivp():
        return solve_ivp(
            lambda s, y: [y[1], (force(np.array([s]))[0] - c * y[1] - k * y[0]) / m],
            (0.0, duration),
            [0.0, 0.0],
            t_eval=t,
            rtol=1e-8,
            atol=1e-12 * scale,
        )

    def lsim():
        return scipy.signal.lsim(([1.0 / m], [1.0, c / m, k / m]), f, t)

    t_ours, r = best_of(ours)
    t_duhamel, d = best_of(lambda: ours("duhamel"))
    t_ivp, b = best_of(ivp, repeat=1)
    t_lsim, s = best_of(lsim, repeat=1)
    task = f"sdof, {n:,}-sample force"
    ours_error = error(r.displacement)
    return [
        Row(
            f"{task} (exact)",
            t_ours,
            "solve_ivp RK45 rtol 1e-8",
            t_ivp,
            f"aerovib {ours_error}; solve_ivp {error(b.y[0])}",
        ),
        Row(
            f"{task} (exact)",
            t_ours,
            "scipy.signal.lsim",
            t_lsim,
            f"aerovib {ours_error}; lsim {error(s[1])}",
        ),
        Row(
            f"{task} (duhamel)",
            t_duhamel,
            "solve_ivp RK45 rtol 1e-8",
            t_ivp,
            f"aerovib {error(d.displacement)}",
        ),
    ]


if __name__ == "__main__":  # pragma: no cover
    for row in run(quick=True):
        print(row, f"{row.speedup:.1f}x")
