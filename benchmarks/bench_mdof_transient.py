"""Time response of an mdof chain with non-proportional damping: aerovib's state-space path
(``time_response``, exact discretization of the block-diagonalized first-order form) against
``solve_ivp`` (RK45, rtol 1e-8) and ``scipy.signal.lsim`` on the same state matrices.

A 200-DOF fixed-free chain (1 kg, 10 kN/m) with two dampers that make the damping general: the
tip to ground (50 N s/m) and between the first two masses (5 N s/m); a 100 N step at the tip
held for 20 s, 100,001 samples, the tip and mid-chain DOFs reported. The reference is the exact
solution for a constant force, x_s + [I 0] e^{At} (z0 - z_s), with ``scipy.linalg.expm`` at 41
of the sample times: every method's error is measured against it, not against another method.

Measured on 2 cores with other work loading the machine (load average 10 to 12), one run each:

- before (one complex filter per mode pair, ``state_space_response``; two BLAS threads):
  aerovib 4.13 s against solve_ivp 39.4 s, 9.5x, max error 6.9e-12 of peak;
- after (the poles' exponentials summed in closed form and one FFT convolution per output and
  input, ``state_space_convolution``; the modes, the block diagonalization and the sums on one
  BLAS thread): aerovib 2.26 s against solve_ivp 50.0 s, 22.1x, max error 6.8e-12 of peak.
- BLAS threads alone, same code, same load: the whole ``time_response`` took 4.3 to 5.8 s with
  two OpenBLAS threads and 1.5 to 2.4 s with one (the 200 x 200 eigensolution and products
  spin-wait for a core). The block diagonalization (the real Schur form of the 400 x 400 modal
  state matrix and its Sylvester sweeps) is now the largest part, about 60 %.
- The modal state scaled to [Omega q; q'] (``coupled_modal_response``), whose matrix has
  entries of the size of the frequencies and not of their squares: its Schur form took 0.111
  s against 0.135 s, and the max error fell from 6.8e-12 to 1.9e-12 of the peak (aerovib
  0.339 and 0.343 s against 0.419 and 0.362 s before, alternating, on the quieter machine).
- The block diagonalization from A's eigenvectors (``dgeev``) where every pole is well
  conditioned, in place of the Schur form and its Sylvester sweeps: 0.14-0.21 s against
  0.21-0.30 s for the 400 x 400 modal state, the same 1.9e-12 of the peak; and the pole sums'
  powers e^{lambda j} from two tables of sqrt(count) exponentials (8 ms against 77 ms for the
  complex exponentials). The whole ``time_response``: 0.25-0.38 s against 0.39-0.59 s,
  alternating from two worktrees in three rounds.
"""

import numpy as np
import scipy.linalg
import scipy.signal
from run import Row, best_of
from scipy.integrate import solve_ivp

from aerovib.mdof import MDOF
from aerovib.mdof.response import time_response
from aerovib.mdof.statespace import state_matrices

FORCE = 100.0  # N, at the tip
DURATION = 20.0  # s


def chain(n: int) -> MDOF:
    springs = [{"between": [0, "ground"], "stiffness": 1e4}]
    springs += [{"between": [i, i + 1], "stiffness": 1e4} for i in range(n - 1)]
    dampers = [
        {"between": [n - 1, "ground"], "damping": 50.0},
        {"between": [0, 1], "damping": 5.0},
    ]
    return MDOF(masses=[1.0] * n, springs=springs, dampers=dampers)


def run(quick: bool = False) -> list[Row]:
    n, points = (30, 5_001) if quick else (200, 100_001)
    system = chain(n)
    assert system.damping_kind == "general"
    outputs = [n - 1, n // 2]
    t = np.linspace(0.0, DURATION, points)
    ss = state_matrices(system.M, system.C, system.K, [n - 1])
    a, b = ss.A, ss.B[:, 0]

    # the exact solution at a few times: x_s + [I 0] e^{At} (z0 - z_s)
    f = np.zeros(n)
    f[-1] = FORCE
    xs = np.linalg.solve(system.K, f)
    check = np.linspace(0, points - 1, 41).astype(int)
    dz = np.concatenate([-xs, np.zeros(n)])
    reference = np.array([scipy.linalg.expm(a * t[k]) @ dz for k in check]).T[outputs]
    reference += xs[outputs, None]
    scale = np.max(np.abs(reference))

    def error(x: np.ndarray) -> str:
        return f"{np.max(np.abs(x[:, check] - reference)) / scale:.1e}"

    def ours():
        step = [{"dof": n - 1, "time": [0.0, DURATION], "value": [FORCE, FORCE]}]
        # a new system each time: its modes are not cached between calls
        return time_response(chain(n), force=step, duration=DURATION, points=points, output=outputs)

    def ivp():
        forcing = b * FORCE
        return solve_ivp(
            lambda _, z: a @ z + forcing,
            (0.0, DURATION),
            np.zeros(2 * n),
            t_eval=t,
            rtol=1e-8,
            atol=1e-12 * scale,
        )

    def lsim():
        c = np.eye(2 * n)[outputs]
        u = np.full(points, FORCE)
        return scipy.signal.lsim((a, b[:, None], c, np.zeros((2, 1))), u, t)

    t_ours, r = best_of(ours)
    t_ivp, sol = best_of(ivp, repeat=1)
    t_lsim, (_, y_lsim, _) = best_of(lsim, repeat=1)
    task = f"mdof {n}-DOF chain, general damping, {points - 1:,} steps"
    ours_error = error(r.displacement)
    return [
        Row(
            task,
            t_ours,
            "solve_ivp RK45 rtol 1e-8",
            t_ivp,
            f"max error: aerovib {ours_error}, solve_ivp {error(sol.y[outputs])} of peak",
        ),
        Row(
            task,
            t_ours,
            f"scipy.signal.lsim ({2 * n} states)",
            t_lsim,
            f"max error: aerovib {ours_error}, lsim {error(y_lsim.T)} of peak",
        ),
    ]
