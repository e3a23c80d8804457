"""The exact discretization of q'' + 2 zeta w q' + w^2 q = f against closed forms.

References: the step, ramp and free responses of a second-order system (Rao, Mechanical
Vibrations, 6th ed. (SI), sections 2.6, 4.5 and 4.7; Inman, Engineering Vibration, 4th ed.,
section 3.2); exactness of the zero- and first-order holds for piecewise-constant and
piecewise-linear inputs (Franklin, Powell & Workman, Digital Control of Dynamic Systems, 3rd
ed., sections 4.3 and 6.3.2); the Hermite interpolation error bound h^4/384 max|f''''| (de Boor,
A Practical Guide to Splines, ch. IV).
"""

import math

import numpy as np
import pytest
import scipy.linalg
from hypothesis import given, settings
from hypothesis import strategies as st

from aerovib import ModelError
from aerovib.numerics.discretize import (
    block_diagonalize,
    modal_response,
    peak,
    second_order_response,
    settling_time,
    state_space_response,
)
from aerovib.sdof import free_response


def step_closed_form(w, zeta, t):
    """Unit step per unit mass, x = (1/w^2)[1 - e^{-zeta w t}(cos wd t + zeta/sqrt(1-zeta^2) sin wd t)]
    (Rao section 4.7), its critically damped and overdamped forms, and t^2/2 at w = 0."""
    if w == 0:
        return t**2 / 2
    if zeta < 1:
        wd = w * math.sqrt(1 - zeta**2)
        return (
            1
            - np.exp(-zeta * w * t)
            * (np.cos(wd * t) + zeta / math.sqrt(1 - zeta**2) * np.sin(wd * t))
        ) / w**2
    if zeta == 1:
        return (1 - (1 + w * t) * np.exp(-w * t)) / w**2
    s1 = (-zeta + math.sqrt(zeta**2 - 1)) * w
    s2 = (-zeta - math.sqrt(zeta**2 - 1)) * w
    # x = 1/w^2 + C1 e^{s1 t} + C2 e^{s2 t} with x(0) = x'(0) = 0
    c1 = s2 / (w**2 * (s1 - s2))
    c2 = -s1 / (w**2 * (s1 - s2))
    return 1 / w**2 + c1 * np.exp(s1 * t) + c2 * np.exp(s2 * t)


def ramp_closed_form(w, zeta, t):
    """Unit-slope ramp per unit mass (Rao section 4.5, ramp input): the particular solution
    (t - 2 zeta/w)/w^2 plus the free part that starts the motion at rest, for zeta < 1."""
    wd = w * math.sqrt(1 - zeta**2)
    return (
        t
        - 2 * zeta / w
        + np.exp(-zeta * w * t)
        * (2 * zeta / w * np.cos(wd * t) - (1 - 2 * zeta**2) / wd * np.sin(wd * t))
    ) / w**2


@pytest.mark.parametrize("method", ["exact", "duhamel"])
@pytest.mark.parametrize("hold", ["foh", "zoh"])
@pytest.mark.parametrize(
    "w, zeta", [(20.0, 0.0), (20.0, 0.05), (20.0, 1.0), (20.0, 3.0), (0.0, 0.0), (300.0, 0.2)]
)
def test_step_is_exact_for_every_damping_class(w, zeta, hold, method):
    # a constant input is exactly represented by both holds: the samples are the closed form
    dt, n = 2e-3, 1500
    t = dt * np.arange(n)
    q, v = modal_response(w, zeta, np.ones(n), dt, hold=hold, method=method)
    expected = step_closed_form(w, zeta, t)
    np.testing.assert_allclose(q[0], expected, rtol=0, atol=1e-10 * np.abs(expected).max())
    # velocity: the derivative of the step response is the impulse response
    x_h, _ = free_response(1.0, 2 * zeta * w, w * w, 0.0, 1.0, t)
    np.testing.assert_allclose(v[0], x_h, rtol=0, atol=1e-10 * np.abs(x_h).max())


@pytest.mark.parametrize("zeta", [0.0, 0.02, 0.7])
def test_first_order_hold_is_exact_for_a_ramp(zeta):
    w, dt, n = 15.0, 1e-2, 400
    t = dt * np.arange(n)
    q, _ = modal_response(w, zeta, t, dt, hold="foh")
    expected = ramp_closed_form(w, zeta, t)
    np.testing.assert_allclose(q[0], expected, rtol=0, atol=1e-11 * np.abs(expected).max())


def test_zero_order_hold_is_the_staircase():
    # ZOH of a ramp is the response to the staircase f_k on [t_k, t_k+1): a sum of delayed steps
    w, zeta, dt, n = 12.0, 0.1, 0.05, 60
    t = dt * np.arange(n)
    f = np.sin(3 * t) + 0.3
    q, _ = modal_response(w, zeta, f, dt, hold="zoh")
    jumps = np.diff(np.concatenate([[0.0], f]))
    expected = sum(
        df * np.where(t >= tk, step_closed_form(w, zeta, np.maximum(t - tk, 0)), 0.0)
        for tk, df in zip(t, jumps, strict=True)
    )
    np.testing.assert_allclose(q[0], expected, rtol=0, atol=1e-12)
    foh, _ = modal_response(w, zeta, f, dt, hold="foh")
    assert np.max(np.abs(foh[0] - expected)) > 1e-3 * np.max(np.abs(expected))  # they differ


def test_first_order_hold_converges_at_second_order_for_a_smooth_force():
    # f = sin(2t) is not a polyline: the FOH error is (dt^2/12) x (response to f'') to leading order
    w, zeta = 10.0, 0.05

    def error(n):
        t = np.linspace(0, 3.0, n + 1)
        q, _ = modal_response(w, zeta, np.sin(2 * t), t[1])
        # exact: steady state X sin(2t - phi) plus the free response from the matching state
        r = 2 / w
        h = 1 / (w**2 * complex(1 - r**2, 2 * zeta * r))
        xs, vs = (h * np.exp(2j * t) / 1j).real, (2 * h * np.exp(2j * t)).real
        xf, _ = free_response(1.0, 2 * zeta * w, w**2, -xs[0], -vs[0], t)
        return np.max(np.abs(q[0] - xs - xf))

    e1, e2 = error(200), error(400)
    assert e2 < 1e-5
    assert e1 / e2 == pytest.approx(4.0, rel=0.05)


def test_undamped_resonance_grows_linearly():
    # f = sin(w t) at w = wn, zeta = 0: x = (sin wt - wt cos wt)/(2 w^2) (Rao section 3.3)
    w = 5.0
    t = np.linspace(0, 20, 40001)
    q, _ = modal_response(w, 0.0, np.sin(w * t), t[1])
    expected = (np.sin(w * t) - w * t * np.cos(w * t)) / (2 * w**2)
    np.testing.assert_allclose(q[0], expected, rtol=0, atol=1e-6 * np.abs(expected).max())


@settings(max_examples=40, deadline=None)
@given(
    w=st.floats(0.0, 500.0),
    zeta=st.one_of(st.just(1.0), st.floats(0.0, 5.0)),
    dt=st.floats(1e-4, 0.05),
    q0=st.floats(-1, 1),
    v0=st.floats(-10, 10),
)
def test_free_motion_equals_the_closed_form(w, zeta, dt, q0, v0):
    """Zero input from (q0, v0): the samples are the closed-form free response (sdof.free)."""
    t = dt * np.arange(200)
    q, v = modal_response(w, zeta, np.zeros(200), dt, q0, v0)
    x, xd = free_response(1.0, 2 * zeta * w, w * w, q0, v0, t)
    scale = abs(q0) + abs(v0) * max(t[-1], 1 / max(w, 1e-9))
    np.testing.assert_allclose(q[0], x, rtol=0, atol=1e-9 * scale + 1e-14)
    np.testing.assert_allclose(v[0], xd, rtol=0, atol=1e-9 * (abs(v0) + w * scale) + 1e-14)


def test_negative_stiffness_and_a_damped_free_mass():
    # q'' + c q' + k q = 1 per unit mass for k < 0 and for k = 0, c > 0: the closed form of the
    # free response about the static point (k < 0), and (t - (1 - e^{-ct})/c)/c (k = 0)
    dt, n = 1e-2, 300
    t = dt * np.arange(n)
    q, _ = second_order_response(-4.0, 0.5, np.ones(n), dt)
    x, _ = free_response(1.0, 0.5, -4.0, 0.25, 0.0, t)  # about the static point -1/k = 0.25
    np.testing.assert_allclose(q[0], x - 0.25, rtol=1e-10, atol=1e-12)
    q, _ = second_order_response(0.0, 2.0, np.ones(n), dt)
    np.testing.assert_allclose(q[0], (t - (1 - np.exp(-2 * t)) / 2) / 2, rtol=1e-11, atol=1e-13)


def test_duhamel_convolution_equals_the_recurrence():
    rng = np.random.default_rng(3)
    w = np.array([0.0, 3.0, 40.0, 200.0])
    zeta = np.array([0.0, 1.0, 0.02, 2.0])
    force = rng.normal(size=(4, 3000))
    args = (w, zeta, force, 1e-3, [0.1, -0.2, 0.0, 0.01], [1.0, 0.0, -3.0, 0.0])
    for hold in ("foh", "zoh"):
        q1, v1 = modal_response(*args, hold=hold, method="exact")
        q2, v2 = modal_response(*args, hold=hold, method="duhamel")
        np.testing.assert_allclose(q1, q2, rtol=0, atol=1e-9 * np.abs(q1).max())
        np.testing.assert_allclose(v1, v2, rtol=0, atol=1e-9 * np.abs(v1).max())


def test_modes_at_once_equal_modes_one_by_one():
    rng = np.random.default_rng(7)
    w, zeta = np.array([5.0, 50.0, 0.0]), np.array([0.1, 0.01, 0.0])
    force = rng.normal(size=(3, 500))
    q, v = modal_response(w, zeta, force, 2e-3, initial_velocity=[1.0, 2.0, 3.0])
    for j in range(3):
        qj, vj = modal_response(w[j], zeta[j], force[j], 2e-3, initial_velocity=j + 1.0)
        np.testing.assert_array_equal(q[j], qj[0])
        np.testing.assert_array_equal(v[j], vj[0])
    shared, _ = modal_response(w, zeta, force[0], 2e-3)  # one input for every mode
    assert shared.shape == (3, 500)
    np.testing.assert_array_equal(shared[1], modal_response(w[1], zeta[1], force[0], 2e-3)[0][0])


def test_a_long_record_keeps_its_accuracy():
    # 200,000 steps at w dt = 1e-3: the recurrence's round-off stays far below 1e-6
    w, zeta, dt, n = 10.0, 0.01, 1e-4, 200_000
    t = dt * np.arange(n)
    q, _ = modal_response(w, zeta, np.ones(n), dt)
    expected = step_closed_form(w, zeta, t)
    assert np.max(np.abs(q[0] - expected)) < 1e-8 * np.abs(expected).max()


@pytest.mark.parametrize(
    "kwargs, key",
    [
        ({"frequencies_rad_s": [-1.0]}, "frequencies_rad_s"),
        ({"frequencies_rad_s": [np.nan]}, "frequencies_rad_s"),
        ({"damping_ratios": [0.1, 0.2, 0.3]}, "damping_ratios"),
        ({"dt": 0.0}, "dt"),
        ({"dt": -1e-3}, "dt"),
        ({"force": np.ones((3, 10))}, "force"),
        ({"force": [1.0, np.nan]}, "force"),
        ({"hold": "cubic"}, "hold"),
        ({"method": "rk4"}, "method"),
        ({"initial_displacement": [1.0, 2.0, 3.0]}, "initial_displacement"),
    ],
)
def test_bad_arguments_name_the_key(kwargs, key):
    args = {"frequencies_rad_s": [1.0, 2.0], "damping_ratios": 0.1, "force": np.ones(10), "dt": 0.1}
    args.update(kwargs)
    with pytest.raises(ModelError) as info:
        modal_response(**args)
    assert info.value.problems[0].key == key


def test_peak_between_samples_meets_the_hermite_bound():
    # sin(w t) sampled 8 times a period: the interpolant's error is below (w dt)^4 / 384
    w, dt = 2 * math.pi, 1 / 8
    t = 0.03 + dt * np.arange(20)
    time, top = peak(np.sin(w * t), w * np.cos(w * t), dt, t0=t[0])
    assert abs(top - 1.0) <= (w * dt) ** 4 / 384
    assert abs(np.max(np.sin(w * t)) - 1.0) > (w * dt) ** 4 / 384  # the samples alone miss it
    assert time == pytest.approx(0.25, abs=5e-3)


def test_peak_of_rows_and_ties():
    t = np.linspace(0, 4, 401)
    rows = np.stack([np.cos(2 * np.pi * t), -2 * np.exp(-t)])
    slopes = np.stack([-2 * np.pi * np.sin(2 * np.pi * t), 2 * np.exp(-t)])
    time, top = peak(rows, slopes, 0.01)
    assert time.tolist() == [0.0, 0.0]  # equal peaks of the cosine: the first one
    assert top.tolist() == [1.0, -2.0]


def test_settling_time_cases():
    t = np.linspace(0, 10, 1001)
    x, v = 1 - np.exp(-t), np.exp(-t)
    assert settling_time(x, v, 0.01, 1.0, 0.02) == pytest.approx(math.log(50), rel=1e-9)
    assert settling_time(x[:300], v[:300], 0.01, 1.0, 0.02) is None  # not settled by t = 3
    assert settling_time(np.ones(5), np.zeros(5), 0.1, 1.0, 0.02, t0=2.0) == 2.0


# -- coupled first-order systems: z' = A z + B u ------------------------------------------------
# References: exactness of the holds for z' = A z + B u and Van Loan's block exponential (Franklin,
# Powell & Workman, sections 4.3 and 6.3.2; Van Loan, IEEE Trans. Autom. Control 23, 1978); the
# exponential of a Jordan block, e^{J t} = e^{lambda t} sum_k (N t)^k / k! (Golub & Van Loan,
# Matrix Computations, 4th ed., section 9.1); block diagonalization (Bavely & Stewart, SIAM J.
# Numer. Anal. 16, 1979). The independent references are scipy.signal.lsim (the same holds,
# its own implementation) and scipy.linalg.expm.


def lsim_reference(a, b, u, t, z0, c, interp):
    import scipy.signal

    d = np.zeros((c.shape[0], b.shape[1]))
    _, y, _ = scipy.signal.lsim((a, b, c, d), u.T, t, X0=z0, interp=interp)
    return np.atleast_2d(y.T) if c.shape[0] > 1 else y[None]


@pytest.mark.parametrize("hold, interp", [("foh", True), ("zoh", False)])
def test_state_space_equals_lsim_for_both_holds(hold, interp):
    rng = np.random.default_rng(11)
    a = rng.standard_normal((7, 7)) - 2.5 * np.eye(7)
    b, c = rng.standard_normal((7, 2)), rng.standard_normal((3, 7))
    t = np.linspace(0.0, 4.0, 1601)
    u = rng.standard_normal((2, t.size))
    z0 = rng.standard_normal(7)
    y = state_space_response(a, b, u, t[1], z0, c, hold=hold)
    ref = lsim_reference(a, b, u, t, z0, c, interp)
    np.testing.assert_allclose(y, ref, rtol=0, atol=1e-10 * np.abs(ref).max())


def test_state_space_is_exact_for_a_ramp_and_a_step():
    # z' = A z + b (p + q t): z = -A^-1 b (p + q t) - A^-2 b q + e^{At}(z0 + A^-1 b p + A^-2 b q)
    # (the particular solution of a linear input plus the free part); FOH is exact for it
    a = np.array([[0.0, 1.0, 0.0], [-40.0, -0.4, 2.0], [1.0, 0.0, -3.0]])
    b = np.array([[0.0], [1.0], [0.5]])
    p, q, z0 = 2.0, -0.7, np.array([0.1, 0.0, -0.2])
    t = np.linspace(0.0, 3.0, 61)
    y = state_space_response(a, b, (p + q * t)[None], t[1], z0)
    ai = np.linalg.inv(a)
    part = -(ai @ b) * (p + q * t) - (ai @ ai @ b) * q
    start = z0 + (ai @ b)[:, 0] * p + (ai @ ai @ b)[:, 0] * q
    free = np.array([scipy.linalg.expm(a * x) @ start for x in t]).T
    np.testing.assert_allclose(y, part + free, rtol=0, atol=3e-13)  # round-off: 1.1e-14 seen


@pytest.mark.parametrize("lam", [-2.0, 0.0, 0.3])
def test_a_jordan_block_is_one_block_and_exact(lam):
    # A = S J S^-1, J a 3 x 3 Jordan block:
    # z = S e^{lam t} [[1, t, t^2/2], [0, 1, t], [0, 0, 1]] S^-1 z0
    rng = np.random.default_rng(5)
    s = rng.standard_normal((3, 3)) + 2 * np.eye(3)
    j = lam * np.eye(3) + np.diag([1.0, 1.0], 1)
    a = s @ j @ np.linalg.inv(s)
    dec = block_diagonalize(a)
    assert dec.blocks == ((0, 3),)  # never split across a defective eigenvalue
    t = np.linspace(0.0, 4.0, 81)
    z0 = np.array([1.0, -2.0, 0.5])
    y = state_space_response(a, None, None, t[1], z0, n_steps=t.size)
    w = np.linalg.solve(s, z0)
    ejt = np.exp(lam * t) * np.array(
        [w[0] + w[1] * t + w[2] * t**2 / 2, w[1] + w[2] * t, w[2] + 0 * t]
    )
    expected = s @ ejt
    # round-off through the ill-conditioned s: 3.7e-13 of the largest value seen
    np.testing.assert_allclose(y, expected, rtol=0, atol=5e-12 * np.abs(expected).max())


def test_critically_damped_oscillator_and_its_step():
    # x'' + 2 w x' + w^2 x = f: free x = (x0 + (v0 + w x0) t) e^{-w t}; unit step
    # x = (1 - (1 + w t) e^{-w t}) / w^2 (Rao section 2.6 and 4.7)
    w, x0, v0 = 7.0, 0.02, -0.3
    a = np.array([[0.0, 1.0], [-(w**2), -2 * w]])
    t = np.linspace(0.0, 2.0, 401)
    y = state_space_response(a, [[0.0], [1.0]], np.ones((1, t.size)), t[1], [x0, v0])
    free = (x0 + (v0 + w * x0) * t) * np.exp(-w * t)
    step = (1 - (1 + w * t) * np.exp(-w * t)) / w**2
    np.testing.assert_allclose(y[0], free + step, rtol=0, atol=1e-15)
    assert [size for _, size in block_diagonalize(a).blocks] == [2]


@pytest.mark.parametrize("zeta", [1 - 1e-12, 1 - 1e-6, 1 - 1e-3, 0.3, 1 + 1e-6])
def test_nearly_critical_pairs_equal_the_closed_form(zeta):
    # a pair of poles close to coalescing (nearly real, ill-conditioned eigenvectors) or
    # just split on the real axis: free motion plus a unit step, against sdof.free_response
    # (exact through zeta = 1), Rao sections 2.6 and 4.7
    w, x0, v0 = 7.0, 0.02, -0.3
    a = np.array([[0.0, 1.0], [-(w**2), -2 * zeta * w]])
    t = np.linspace(0.0, 2.0, 401)
    y = state_space_response(a, [[0.0], [1.0]], np.ones((1, t.size)), t[1], [x0, v0])
    x, v = free_response(1.0, 2 * zeta * w, w * w, x0 - 1 / w**2, v0, t)
    # round-off of the 400 steps: 7.2e-16 and 2.4e-15 seen
    np.testing.assert_allclose(y[0], x + 1 / w**2, rtol=0, atol=1e-14)
    np.testing.assert_allclose(y[1], v, rtol=0, atol=5e-14)


def test_repeated_semisimple_eigenvalues_two_equal_oscillators():
    # two identical uncoupled oscillators (a double complex pair with two eigenvectors), mixed
    # by a rotation of coordinates: each stays x = e^{-zeta w t}(cos wd t + ...) exactly
    w, zeta = 5.0, 0.1
    osc = np.array([[0.0, 1.0], [-(w**2), -2 * zeta * w]])
    a0 = scipy.linalg.block_diag(osc, osc)
    rot = np.array([[0.6, -0.8], [0.8, 0.6]])
    # (x_a, v_a, x_b, v_b) -> (x_1, x_2, v_1, v_2) = (R [x_a, x_b], R [v_a, v_b])
    s = np.kron(np.eye(2), rot) @ np.eye(4)[[0, 2, 1, 3]]
    a = s @ a0 @ s.T
    t = np.linspace(0.0, 6.0, 601)
    z0 = s @ np.array([1.0, 0.0, 0.5, -1.0])
    y = state_space_response(a, None, None, t[1], z0, n_steps=t.size)
    x_a, v_a = free_response(1.0, 2 * zeta * w, w * w, 1.0, 0.0, t)
    x_b, v_b = free_response(1.0, 2 * zeta * w, w * w, 0.5, -1.0, t)
    expected = s @ np.array([x_a, v_a, x_b, v_b])
    # round-off: 6.8e-14 of the largest value seen
    np.testing.assert_allclose(y, expected, rtol=0, atol=1e-12 * np.abs(expected).max())


def test_rigid_body_and_unstable_modes():
    # a free mass under a unit force: x = t^2/2 (the double zero eigenvalue, defective);
    # x'' = x from x = 1: x = cosh t (an eigenvalue +1)
    t = np.linspace(0.0, 3.0, 31)
    y = state_space_response([[0.0, 1.0], [0.0, 0.0]], [[0.0], [1.0]], np.ones((1, 31)), t[1])
    np.testing.assert_allclose(y, [t**2 / 2, t], rtol=0, atol=3e-14)  # 1.3e-15 seen
    y = state_space_response([[0.0, 1.0], [1.0, 0.0]], None, None, t[1], [1.0, 0.0], n_steps=31)
    np.testing.assert_allclose(y, [np.cosh(t), np.sinh(t)], rtol=1e-13, atol=1e-15)


def test_state_space_long_record_keeps_its_accuracy():
    # 200,000 steps at w dt = 1e-3, light damping: the unit-step closed form to 1e-8
    w, zeta, dt, n = 10.0, 0.01, 1e-4, 200_000
    a = np.array([[0.0, 1.0], [-(w**2), -2 * zeta * w]])
    y = state_space_response(a, [[0.0], [1.0]], np.ones((1, n)), dt, output=[[1.0, 0.0]])
    expected = step_closed_form(w, zeta, dt * np.arange(n))
    assert np.max(np.abs(y[0] - expected)) < 1e-8 * np.abs(expected).max()


@settings(max_examples=40, deadline=None)
@given(
    entries=st.lists(st.integers(-3, 3), min_size=16, max_size=16),
    dt=st.floats(0.01, 0.3),
)
def test_free_motion_of_any_matrix_is_its_exponential(entries, dt):
    """Small integer matrices: many have repeated, defective or zero eigenvalues."""
    a = np.array(entries, dtype=float).reshape(4, 4) * 0.5
    z0 = np.array([1.0, -0.5, 0.25, 2.0])
    y = state_space_response(a, None, None, dt, z0, n_steps=21)
    ref = np.array([scipy.linalg.expm(a * dt * k) @ z0 for k in range(21)]).T
    np.testing.assert_allclose(y, ref, rtol=0, atol=1e-9 * np.abs(ref).max())


def test_block_diagonalization_reproduces_the_matrix():
    # clusters and a defective pair among distinct eigenvalues: V T V^-1 = A, V V^-1 = I,
    # T block diagonal, V well conditioned
    rng = np.random.default_rng(2)
    d = scipy.linalg.block_diag(
        [[-1.0, 1.0], [0.0, -1.0]], [[-0.5, 3.0], [-3.0, -0.5]], [[-4.0]], [[2.0]], [[-1.0 + 1e-12]]
    )
    s = rng.standard_normal((7, 7)) + 3 * np.eye(7)
    a = s @ d @ np.linalg.inv(s)
    dec = block_diagonalize(a)
    v, t, w = dec.vectors, dec.schur, dec.inverse
    np.testing.assert_allclose(v @ t @ w, a, rtol=0, atol=1e-12 * np.abs(a).max())
    np.testing.assert_allclose(w @ v, np.eye(7), rtol=0, atol=1e-12)
    mask = np.zeros((7, 7), dtype=bool)
    for p, size in dec.blocks:
        mask[p : p + size, p : p + size] = True
    assert np.all(t[~mask] == 0)
    # the defective pair at -1 shares a block (two real poles near -1 together)
    eig = [np.linalg.eigvals(t[p : p + k, p : p + k]) for p, k in dec.blocks]
    assert any(e.size >= 2 and np.all(np.abs(e + 1) < 1e-5) for e in eig)
    assert np.linalg.cond(v) < 1e4
    # and the free motion is e^{At} z0
    z0 = np.arange(1.0, 8.0)
    y = state_space_response(dec, None, None, 0.1, z0, n_steps=31)
    ref = np.array([scipy.linalg.expm(a * 0.1 * k) @ z0 for k in range(31)]).T
    np.testing.assert_allclose(y, ref, rtol=0, atol=1e-11 * np.abs(ref).max())
    np.testing.assert_allclose(
        np.sort_complex(dec.poles), np.sort_complex(np.linalg.eigvals(d)), atol=1e-4
    )


@pytest.mark.parametrize(
    "kwargs, key",
    [
        ({"a": np.ones((2, 3))}, "a"),
        ({"a": [[np.nan, 0.0], [0.0, 1.0]]}, "a"),
        ({"b": np.ones((3, 1))}, "b"),
        ({"force": np.ones((2, 5))}, "force"),
        ({"force": np.full((1, 5), np.inf)}, "force"),
        ({"dt": 0.0}, "dt"),
        ({"initial_state": [1.0]}, "initial_state"),
        ({"output": np.ones((1, 3))}, "output"),
        ({"hold": "cubic"}, "hold"),
        ({"b": None, "n_steps": None}, "n_steps"),
    ],
)
def test_state_space_bad_arguments_name_the_key(kwargs, key):
    args = {"a": [[0.0, 1.0], [-1.0, 0.0]], "b": [[0.0], [1.0]], "force": np.ones((1, 5))}
    args.update({"dt": 0.1, **kwargs})
    with pytest.raises(ModelError) as info:
        state_space_response(**args)
    assert info.value.problems[0].key == key


def test_import_does_not_load_scipy_signal():
    # scipy.signal is a dear import: only the filters that use it load it, not the
    # integrator's module nor the modules that use it, nor the public API
    import subprocess
    import sys

    code = (
        "import sys, aerovib, aerovib.numerics.discretize, aerovib.mdof.response, aerovib.sdof.shock; "
        "[getattr(aerovib, name) for name in aerovib.__all__]; "
        "print('scipy.signal' in sys.modules)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


def exhaustive_peak(value, derivative, dt):
    """The largest |Hermite cubic| over every interval of one row (no screening), by the
    same cubics as :func:`peak`: the reference its screening must reproduce."""
    from aerovib.numerics.discretize import _cubic, _extremes

    m = derivative * dt
    best, s = _extremes(*_cubic(value[:-1], value[1:], m[:-1], m[1:]))
    size = np.abs(best)
    k = int(np.flatnonzero(size >= size.max() * (1 - 1e-9))[0])
    return (k + s[k]) * dt, best[k]


@settings(max_examples=40, deadline=None)
@given(
    st.integers(0, 2**32 - 1),
    st.floats(0.05, 3.0),
    st.floats(0.0, 0.5),
)
def test_the_screened_peak_search_equals_the_exhaustive_one(seed, w_dt, noise):
    # a decaying oscillation with noise on its samples: the screening by the largest slope
    # (an interval beyond reach of the top cannot hold it) must keep the interval that does
    rng = np.random.default_rng(seed)
    k = np.arange(400.0)
    x = np.exp(-0.004 * k) * np.cos(w_dt * k) + noise * rng.standard_normal(k.size)
    v = -w_dt * np.exp(-0.004 * k) * np.sin(w_dt * k) + noise * rng.standard_normal(k.size)
    dt = 1.0
    time, top = peak(x, v, dt)
    ref_time, ref_top = exhaustive_peak(x, v, dt)
    assert float(top) == ref_top and float(time) == ref_time


@pytest.mark.parametrize("block", [1, 16, 97, 4096])
def test_the_peak_search_by_blocks_equals_the_exhaustive_one_on_every_row(block, monkeypatch):
    # rows of 3,997 samples (not a whole number of blocks) whose peaks few blocks come near,
    # searched by index: a peak near the start, one sample on a block's last place, two
    # equal pulses far apart (the first counts); rows with a crest in every block, or never
    # leaving zero, where every sample is searched. And the settling time, by the same blocks
    from aerovib.numerics import discretize

    monkeypatch.setattr(discretize, "BLOCK", block)
    rng = np.random.default_rng(7)
    k = np.arange(3997.0)
    pulse = np.exp(-(((k - 500.5) / 9.0) ** 2)) + np.exp(-(((k - 3000.5) / 9.0) ** 2))
    few = [
        np.exp(-0.01 * k) * np.cos(0.3 * k) + 0.05 * rng.standard_normal(k.size),
        np.where(k == 96, 2.0, 0.1 * np.sin(k)),
        pulse,
    ]
    steady = [np.cos(2 * np.pi * k / 8.0), np.sin(2 * np.pi * k / 5.0 + 0.3), np.zeros(k.size)]
    for rows in (few, steady):
        x = np.stack(rows)
        v = np.gradient(x, axis=1)
        time, top = peak(x, v, 1.0)
        for row in range(x.shape[0]):
            ref_time, ref_top = exhaustive_peak(x[row], v[row], 1.0)
            assert float(top[row]) == ref_top and float(time[row]) == ref_time
    decay = 1 - np.exp(-0.02 * k) * np.cos(0.2 * k)
    monkeypatch.setattr(discretize, "BLOCK", 10**6)
    whole = settling_time(decay, np.gradient(decay), 1.0, 1.0, 0.02)
    monkeypatch.setattr(discretize, "BLOCK", block)
    assert settling_time(decay, np.gradient(decay), 1.0, 1.0, 0.02) == whole


@pytest.mark.parametrize("method", ["exact", "duhamel"])
def test_a_force_scale_is_the_scaled_force(method):
    # s folded into the filters (an sdof force in newtons, s = 1/m) against the force times
    # s: the same response to round-off (3.2e-14 of the peak seen: the recurrence carries the
    # inputs' last-digit differences); a scale that is no finite number is refused
    t = np.linspace(0.0, 3.0, 301)
    f = 40.0 * np.sin(5.0 * t) + 3.0
    scaled = second_order_response(9.0, 0.3, f, t[1], 0.02, 0.5, method=method, force_scale=1 / 3)
    plain = second_order_response(9.0, 0.3, f / 3, t[1], 0.02, 0.5, method=method)
    for a, b in zip(scaled, plain, strict=True):
        np.testing.assert_allclose(a, b, rtol=0, atol=1e-12 * np.max(np.abs(b)))
    with pytest.raises(ModelError, match="force_scale"):
        second_order_response(9.0, 0.3, f, t[1], force_scale=float("nan"))


def test_a_huge_but_finite_force_is_accepted_and_nan_refused():
    # the sum of two 1e308 forces overflows; the values are finite all the same
    q, _ = second_order_response(1.0, 0.0, np.array([1e308, 1e308, 0.0]), 1e-200)
    assert np.all(np.isfinite(q))
    with pytest.raises(ModelError, match="finite"):
        second_order_response(1.0, 0.0, np.array([1.0, np.inf, -np.inf]), 0.1)


@pytest.mark.parametrize("method", ["exact", "duhamel"])
def test_one_mode_alone_equals_it_among_many(method):
    # a single mode returns its filters' rows as they are; among others it gets the same
    t = np.linspace(0.0, 2.0, 201)
    f = np.sin(3.0 * t) + t
    one = second_order_response(4.0, 0.2, f, t[1], 0.1, -0.3, method=method)
    many = second_order_response(
        [4.0, 9.0], [0.2, 0.1], np.stack([f, f]), t[1], 0.1, -0.3, method=method
    )
    np.testing.assert_allclose(one[0][0], many[0][0], rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(one[1][0], many[1][0], rtol=1e-12, atol=1e-15)


def test_distinct_poles_take_the_eigenvector_route_and_keep_their_accuracy():
    # a 40-DOF chain with a damper at its tip (general damping: distinct, well-separated
    # poles): A = V T V^-1 from dgeev's eigenvectors. A constant force F from z0 against the
    # exact z(t) = z_s + e^{At} (z0 - z_s), z_s = -A^-1 B F (Franklin, Powell & Workman,
    # Digital Control of Dynamic Systems, 3rd ed., section 4.3), with scipy.linalg.expm
    from aerovib.mdof import MDOF
    from aerovib.mdof.statespace import state_matrices
    from aerovib.numerics.statespace import (
        _block_diagonalize,
        _eigenvector_basis,
        state_space_convolution,
    )

    n = 40
    springs = [{"between": [0, "ground"], "stiffness": 900.0}]
    springs += [{"between": [i, i + 1], "stiffness": 900.0} for i in range(n - 1)]
    system = MDOF(
        masses=[1.0] * n, springs=springs, dampers=[{"between": [n - 1, "ground"], "damping": 4.0}]
    )
    a = state_matrices(system.M, system.C, system.K).A
    fast = _eigenvector_basis(a, 100.0)
    assert fast is not None and block_diagonalize(a).blocks == fast.blocks
    assert all(size == 2 for _, size in fast.blocks)
    v, t, w = fast.vectors, fast.schur, fast.inverse
    np.testing.assert_allclose(v @ t @ w, a, rtol=0, atol=1e-12 * np.abs(a).max())  # seen 2e-15
    np.testing.assert_allclose(w @ v, np.eye(2 * n), rtol=0, atol=1e-12)
    b, c = np.eye(2 * n)[:, [n - 1]], np.eye(2 * n)[[0, n - 1]]
    z0 = np.random.default_rng(4).standard_normal(2 * n)
    dt, steps, force = 0.004, 4000, 3.0
    zs = -np.linalg.solve(a, b[:, 0] * force)
    check = [100, 1000, 2000, 3999]
    exact = np.array([zs + scipy.linalg.expm(a * (k * dt)) @ (z0 - zs) for k in check]).T
    exact = c @ exact
    u = np.full((1, steps), force)
    ours = state_space_convolution(fast, b, u, dt, z0, c)[:, check]
    schur = state_space_convolution(_block_diagonalize(a, 100.0), b, u, dt, z0, c)[:, check]
    size = np.max(np.abs(exact))
    # seen: 2.5e-12 of the peak here; the Schur route's decoupling of this unscaled A 1.0e-10
    assert np.max(np.abs(ours - exact)) <= 3e-11 * size
    assert np.max(np.abs(schur - exact)) <= 2e-9 * size


@pytest.mark.parametrize(
    "a",
    [
        [[0.0, 1.0], [-49.0, -14.0]],  # critically damped: a double real pole, one eigenvector
        [[0.0, 1.0], [-49.0, -14.0 + 1e-6]],  # a nearly real pair (beta = 1.7e-3 of |lambda|)
        [[-1.0, 1e4], [0.0, -1.001]],  # distinct, but eigenvalue condition number 1e7
    ],
)
def test_ill_conditioned_eigenvectors_take_the_schur_route(a):
    # an eigenvalue condition number ||V_i|| ||W_i|| above the bound: the eigenvector basis is
    # refused, and the Schur route keeps the poles together in one block
    from aerovib.numerics.statespace import _eigenvector_basis

    a = np.array(a)
    assert _eigenvector_basis(a, 100.0) is None
    dec = block_diagonalize(a)
    assert dec.blocks == ((0, 2),)
    np.testing.assert_allclose(dec.vectors @ dec.schur @ dec.inverse, a, rtol=0, atol=1e-9)
