"""The coupled modal transient summed pole by pole (numerics.discretize.state_space_convolution).

References:
- a constant force F from rest: z(t) = z_s + e^{At} (z0 - z_s), z_s = -A^{-1} B F (the exact
  solution of z' = A z + B F; Franklin, Powell & Workman, Digital Control of Dynamic Systems,
  3rd ed., section 4.3), with scipy.linalg.expm;
- a ramp force, linear between samples, is held exactly by the first-order hold: the same
  discretization as state_space_response, which the sum must reproduce to round-off.
"""

import numpy as np
import pytest
import scipy.linalg

from aerovib.mdof import MDOF
from aerovib.mdof.statespace import state_matrices
from aerovib.numerics.statespace import (
    block_diagonalize,
    state_space_convolution,
    state_space_response,
)


def _chain(n=6, tip=3.0, root=0.5):
    springs = [{"between": [0, "ground"], "stiffness": 400.0}]
    springs += [{"between": [i, i + 1], "stiffness": 400.0} for i in range(n - 1)]
    dampers = [
        {"between": [n - 1, "ground"], "damping": tip},
        {"between": [0, 1], "damping": root},
    ]
    return MDOF(masses=[1.0 + 0.1 * i for i in range(n)], springs=springs, dampers=dampers)


def test_a_step_force_matches_the_matrix_exponential():
    s = _chain()
    assert s.damping_kind == "general"
    n, force, dt, steps = s.dof, 10.0, 0.01, 2001
    f = np.zeros(n)
    f[-1] = force
    step = [{"dof": n - 1, "time": [0.0, dt * (steps - 1)], "value": [force, force]}]
    r = s.time_response(force=step, duration=dt * (steps - 1), points=steps, output="all")
    a = state_matrices(s.M, s.C, s.K).A
    xs = np.linalg.solve(s.K, f)
    dz = np.concatenate([-xs, np.zeros(n)])
    times = np.arange(0, steps, 100)
    exact = np.array([scipy.linalg.expm(a * dt * k) @ dz for k in times]).T[:n] + xs[:, None]
    error = np.max(np.abs(r.displacement[:, times] - exact)) / np.max(np.abs(exact))
    assert error < 1e-11  # round-off seen: 2e-14


def test_a_long_chain_keeps_its_accuracy_through_the_scaled_state():
    """120 unit masses on 10 kN/m springs (omega from 0.65 to 200 rad/s), a step at the tip.

    The modal state [omega q; q'] has entries of the size of the frequencies; the plain
    [q; q'] has their squares (4e4), and its Schur form lost a digit: 1.7e-12 of the peak
    against 1.2e-13 now (against the matrix exponential)."""
    n, force, duration, points = 120, 100.0, 20.0, 40_001
    springs = [{"between": [0, "ground"], "stiffness": 1e4}]
    springs += [{"between": [i, i + 1], "stiffness": 1e4} for i in range(n - 1)]
    dampers = [{"between": [n - 1, "ground"], "damping": 50.0}, {"between": [0, 1], "damping": 5.0}]
    s = MDOF(masses=[1.0] * n, springs=springs, dampers=dampers)
    outputs = [n - 1, n // 2]
    step = [{"dof": n - 1, "time": [0.0, duration], "value": [force, force]}]
    r = s.time_response(force=step, duration=duration, points=points, output=outputs)
    f = np.zeros(n)
    f[-1] = force
    xs = np.linalg.solve(s.K.toarray() if hasattr(s.K, "toarray") else s.K, f)
    a = state_matrices(s.M, s.C, s.K).A
    dz = np.concatenate([-xs, np.zeros(n)])
    times = np.linspace(0, points - 1, 11).astype(int)
    dt = duration / (points - 1)
    exact = np.array([scipy.linalg.expm(a * dt * k) @ dz for k in times]).T[outputs]
    exact += xs[outputs, None]
    error = np.max(np.abs(r.displacement[:, times] - exact)) / np.max(np.abs(exact))
    assert error < 1.2e-12


@pytest.mark.parametrize("hold", ["foh", "zoh"])
def test_the_sum_reproduces_the_recurrence(hold):
    rng = np.random.default_rng(3)
    s = _chain(8)
    a = state_matrices(s.M, s.C, s.K).A
    m = a.shape[0]
    b = rng.standard_normal((m, 2))
    u = np.cumsum(rng.standard_normal((2, 3000)), axis=1)
    c = rng.standard_normal((3, m))
    z0 = rng.standard_normal(m)
    dec = block_diagonalize(a)
    ours = state_space_convolution(dec, b, u, 0.005, z0, c, hold)
    theirs = state_space_response(dec, b, u, 0.005, z0, c, hold)
    assert np.max(np.abs(ours - theirs)) <= 1e-11 * np.max(np.abs(theirs))  # seen: 9e-15
    free = state_space_convolution(dec, None, None, 0.005, z0, c, n_steps=500)
    recurrence = state_space_response(dec, None, None, 0.005, z0, c, n_steps=500)
    assert np.max(np.abs(free - recurrence)) <= 1e-11 * np.max(np.abs(recurrence))  # seen: 1e-14


def test_a_critically_damped_mode_and_many_outputs_take_the_recurrence():
    """A double pole (x'' + 2 x' + x = 0, x = (1 + t) e^{-t}) is one 2 x 2 block with real
    eigenvalues: no simple pole, so the blocks run as filters, exact as before."""
    t = 0.5 * np.arange(5)
    y = state_space_convolution([[0.0, 1.0], [-1.0, -2.0]], None, None, 0.5, [1.0, 0.0],
                                output=[[1.0, 0.0]], n_steps=5)  # fmt: skip
    assert np.max(np.abs(y[0] - (1 + t) * np.exp(-t))) < 1e-15
    a = state_matrices(np.eye(5), np.diag([0.1, 0, 0, 0, 0.2]), 4 * np.eye(5) - np.eye(5, k=1)
                       - np.eye(5, k=-1)).A  # fmt: skip
    u = np.ones((5, 50))
    b = np.vstack([np.zeros((5, 5)), np.eye(5)])
    many = state_space_convolution(a, b, u, 0.1, output=np.eye(10))  # 50 products > 16
    assert np.array_equal(many, state_space_response(a, b, u, 0.1, output=np.eye(10)))


def test_bad_arguments_get_the_recurrences_errors():
    from aerovib.errors import ModelError

    with pytest.raises(ModelError, match="dt: must be a positive number"):
        state_space_convolution([[0.0, 1.0], [-1.0, -0.1]], None, None, -1.0, n_steps=3)


def test_the_pole_powers_from_two_tables_are_the_exponentials():
    # e^{lambda j} from e^{lambda B j1} e^{lambda j2} against mpmath at 30 digits: the error
    # of either form is that of rounding lambda j, about eps |lambda j| (relative)
    import mpmath

    from aerovib.numerics.statespace import _powers

    lam = np.array([-0.01 + 2.0j, -0.5 + 0.0j, 0.3j, -3.0 + 40.0j])
    count = 5000
    table = _powers(lam, count)
    assert table.shape == (lam.size, count)
    eps = np.finfo(float).eps
    mpmath.mp.dps = 30
    worst = 0.0
    for j in (0, 1, 70, 71, 999, 2345, 4999):
        for i, value in enumerate(lam):
            exact = complex(mpmath.exp(mpmath.mpc(value.real, value.imag) * j))
            if abs(exact) < 1e-300:
                continue
            error = abs(table[i, j] - exact) / abs(exact)
            worst = max(worst, error / (eps * (1 + abs(value) * j)))
    assert worst <= 4.0  # seen: 0.30 of eps (1 + |lambda| j)
