"""Free vibration of an sdof system over 1,000,000 samples: closed form against solve_ivp."""

import numpy as np
from run import Row, best_of
from scipy.integrate import solve_ivp

import aerovib


def run(quick: bool = False) -> list[Row]:
    n = 100_000 if quick else 1_000_000
    system = aerovib.SDOF(mass=1.0, stiffness=400.0, damping_ratio=0.02)
    m, c, k = system.m, system.c, system.stiffness

    def ours():
        return aerovib.free(system, initial_displacement=0.01, duration=50.0, points=n)

    def baseline():
        t = np.linspace(0, 50.0, n)
        return solve_ivp(
            lambda _t, y: [y[1], -(c * y[1] + k * y[0]) / m],
            (0, 50.0),
            [0.01, 0.0],
            t_eval=t,
            rtol=1e-8,
            atol=1e-12,
        )

    t_ours, r = best_of(ours)
    t_base, b = best_of(baseline, repeat=1)
    error = np.max(np.abs(b.y[0] - r.displacement)) / 0.01
    return [
        Row(
            f"sdof free response, {n:,} samples",
            t_ours,
            "solve_ivp RK45 rtol 1e-8",
            t_base,
            f"max diff {error:.1e} of x0",
        )
    ]
