"""FRF of mdof systems: aerovib's modal superposition (with the residual) against a direct solve.

Two tasks, each timed against what a user would otherwise write, in the same run:

* a 10,000-DOF sparse chain (Rayleigh damping) at 2,000 frequencies up to 1.5 times its tenth
  natural frequency, tip force, tip and mid-chain responses: ``scipy.sparse.linalg.spsolve``
  of (K - w^2 M + i w C) x = f at each frequency;
* a 100-DOF dense model at 10,000 frequencies, the response of every DOF to a force at one,
  against a ``numpy.linalg.solve`` per frequency.

The accuracy is the largest difference from the baseline over each curve's peak.
"""

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from run import Row, best_of

from aerovib.mdof import MDOF
from aerovib.mdof.response import frequency_response


def _error(ours: np.ndarray, reference: np.ndarray) -> float:
    scale = np.max(np.abs(reference), axis=-1, keepdims=True)
    return float(np.max(np.abs(ours - reference) / scale))


def sparse_chain(quick: bool) -> Row:
    n, points = (1_000, 200) if quick else (10_000, 2_000)
    system = MDOF(chain={"count": n, "mass": 1.0, "stiffness": 1e4, "damping": 2.0})
    outputs = [n // 2, n - 1]

    def ours():
        return frequency_response(system, input=n - 1, output=outputs, points=points)

    t_ours, r = best_of(ours)
    w = r.frequency_rad_s
    M, K, C = (sp.csc_matrix(a) for a in (system.M, system.K, system.C))
    f = np.zeros(n)
    f[-1] = 1.0

    def baseline():
        return np.array([spla.spsolve(K - x * x * M + 1j * x * C, f)[outputs] for x in w]).T

    t_base, h = best_of(baseline, repeat=1)
    return Row(
        f"FRF {n:,} DOF x {points:,} freq ({r.modes} modes + residual)",
        t_ours,
        "spsolve per frequency",
        t_base,
        f"max diff {_error(r.values, h):.1e} of peak",
    )


def dense_model(quick: bool) -> Row:
    n, points = (100, 500) if quick else (100, 10_000)
    rng = np.random.default_rng(0)
    a = rng.standard_normal((n, n))
    M = np.diag(rng.uniform(1.0, 2.0, n))
    K = 1e4 * (np.diag(np.full(n, 2.0)) - np.diag(np.ones(n - 1), 1) - np.diag(np.ones(n - 1), -1))
    K += 10.0 * (a @ a.T) / n
    damping = {"rayleigh": {"alpha": 0.5, "beta": 1e-4}}
    C = MDOF(mass_matrix=M, stiffness_matrix=K, damping=damping).C

    def ours():  # a new system each time: its modes are not cached between calls
        system = MDOF(mass_matrix=M, stiffness_matrix=K, damping=damping)
        return frequency_response(system, input=0, output="all", points=points)

    t_ours, r = best_of(ours)
    w = r.frequency_rad_s

    def baseline():
        f = np.eye(n)[:, 0]
        return np.array([np.linalg.solve(K - x * x * M + 1j * x * C, f) for x in w]).T

    t_base, h = best_of(baseline, repeat=1)
    return Row(
        f"FRF {n} DOF x {points:,} freq, all outputs ({r.modes} modes)",
        t_ours,
        "numpy solve per frequency",
        t_base,
        f"max diff {_error(r.values, h):.1e} of peak",
    )


def run(quick: bool = False) -> list[Row]:
    return [sparse_chain(quick), dense_model(quick)]
