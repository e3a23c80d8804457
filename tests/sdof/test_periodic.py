"""Fourier series of periodic forces and the steady state by superposition.

References: Rao, Mechanical Vibrations, 6th ed. (SI), section 1.11 (Fourier series, eq. 1.70;
example 1.19, the sawtooth x = A t / tau with a_0 = A, b_n = -A/(n pi)) and section 4.2
(response to a general periodic force: the sum of harmonic responses X_n = (F_n / k) /
sqrt((1 - r_n^2)^2 + (2 zeta r_n)^2)); Kreyszig, Advanced Engineering Mathematics, 10th ed.,
section 11.1 (square and triangle waves; Parseval's identity, section 11.6). The exact periodic
solution under a square wave is built here independently: free vibration about +-F0/k on each
half period (the state propagated with scipy.linalg.expm), made periodic by solving
x(tau) = x(0).
"""

import math

import numpy as np
import pytest
import scipy.linalg
import scipy.optimize
from hypothesis import given, settings
from hypothesis import strategies as st
from threadpoolctl import threadpool_limits

from aerovib import SDOF, AnalysisError, ModelError, run
from aerovib.cli import examples_dir
from aerovib.numerics.discretize import second_order_response
from aerovib.sdof.periodic import (
    fourier_series,
    periodic_steady_state,
    table_fourier_series,
    wave,
)
from aerovib.sdof.transient import forced_response


@threadpool_limits.wrap(limits=1)  # 2 x 2 blocks: BLAS threads would only slow them down
def square_wave_exact(m, c, k, f0, period, t):
    """Exact periodic response (x, x') to F = +f0 on [0, tau/2), -f0 on [tau/2, tau)."""
    a = np.array([[0.0, 1.0], [-k / m, -c / m]])
    half = scipy.linalg.expm(a * period / 2)
    e = np.array([f0 / k, 0.0])
    # x(T/2) = E (x0 - e) + e ;  x(T) = E (x(T/2) + e) - e = x0
    x0 = np.linalg.solve(np.eye(2) - half @ half, -half @ half @ e + 2 * half @ e - e)
    x_half = half @ (x0 - e) + e
    u = np.mod(t, period)
    first = u < period / 2
    since = np.where(first, u, u - period / 2)
    start = np.where(first[:, None], x0 - e, x_half + e)
    shift = np.where(first[:, None], e, -e)
    transition = scipy.linalg.expm(a * since[:, None, None])
    return (np.einsum("nij,nj->ni", transition, start) + shift).T


def l2_error(series, name, amplitude, period):
    """sqrt(mean of (f - S_N)^2) by Gauss-Legendre quadrature on pieces free of jumps."""
    nodes, weights = np.polynomial.legendre.leggauss(8)
    edges = np.linspace(0, period, 4 * series.coefficients.size + 1)
    mid, half = (edges[1:] + edges[:-1]) / 2, np.diff(edges) / 2
    t = (mid[:, None] + half[:, None] * nodes).ravel()
    w = (half[:, None] * weights).ravel()
    return math.sqrt(np.sum(w * (wave(name, amplitude, period, t) - series(t)) ** 2) / period)


def test_wave_coefficients():
    n = np.arange(8)
    odd = n % 2 == 1
    sq = fourier_series("square", 2.0, 1.0, 7)
    np.testing.assert_allclose(
        sq.sin_coefficients, np.where(odd, 8 / (np.pi * np.maximum(n, 1)), 0), atol=1e-15
    )
    np.testing.assert_allclose(sq.cos_coefficients, 0, atol=0)
    tri = fourier_series("triangle", 1.0, 1.0, 7)
    sign = np.array([0, 1, 0, -1, 0, 1, 0, -1])
    np.testing.assert_allclose(
        tri.sin_coefficients, sign * 8 / (np.pi * np.maximum(n, 1)) ** 2, atol=1e-15
    )
    # Rao example 1.19: x = A t / tau is a sawtooth of amplitude A/2 and mean A/2
    saw = fourier_series("sawtooth", 0.5, 1.0, 7, mean=0.5)
    assert saw.cos_coefficients[0] == 1.0  # a_0 = A
    np.testing.assert_allclose(saw.sin_coefficients[1:], -1 / (np.pi * n[1:]), rtol=1e-15)


@pytest.mark.parametrize("name", ["square", "triangle", "sawtooth"])
def test_synthesis_converges_to_the_wave(name):
    # pointwise away from the jumps (O(1/N) for square and sawtooth, O(1/N^2) for the triangle)
    # and in the mean square: the Parseval error equals the RMS of f - S_N, which tends to 0
    period, amplitude = 2.0, 1.5
    t = np.linspace(0, period, 4001)[:-1]
    u = np.mod(t / period, 1.0)
    jumps = {"square": [0.0, 0.5, 1.0], "triangle": [], "sawtooth": [0.0, 1.0]}[name]
    away = np.all([np.abs(u - j) > 0.05 for j in jumps], axis=0) if jumps else np.ones_like(u, bool)
    exact = wave(name, amplitude, period, t)
    errors, l2 = [], []
    for harmonics in (20, 80, 320):
        s = fourier_series(name, amplitude, period, harmonics)
        errors.append(np.max(np.abs(s(t) - exact)[away]))
        l2.append(l2_error(s, name, amplitude, period) / math.sqrt(s.mean_square))
        assert s.synthesis_error == pytest.approx(l2[-1], rel=1e-6)  # Parseval
    # pointwise: O(1/N) away from the jumps, and the triangle's uniform bound
    # |f - S_N| <= (8A/pi^2) sum_{odd n > N} 1/n^2 < 4A / (pi^2 (N - 1))
    assert errors[0] > 10 * errors[2] and errors[1] > 2 * errors[2]
    if name == "triangle":
        assert errors[2] < 4 * amplitude / (math.pi**2 * 319)
    assert l2[2] < l2[1] < l2[0] < 0.2


def test_table_of_corners_gives_the_exact_coefficients():
    # the triangle wave is the polyline through its corners: its series is exact
    tri = fourier_series("triangle", 2.0, 4.0, 40)
    table = table_fourier_series([0, 1, 3, 4], [0, 2, -2, 0], 40)
    np.testing.assert_allclose(table.coefficients, tri.coefficients, rtol=0, atol=1e-14)
    assert table.mean_square == pytest.approx(tri.mean_square, rel=1e-14)
    # the same polyline on an even grid goes through the FFT: the same numbers
    t = np.linspace(0, 4, 17)
    even = table_fourier_series(t, wave("triangle", 2.0, 4.0, t), 40)
    np.testing.assert_allclose(even.coefficients, tri.coefficients, rtol=0, atol=1e-14)


@settings(max_examples=25, deadline=None)
@given(
    values=st.lists(st.floats(-10, 10), min_size=3, max_size=12),
    gaps=st.lists(st.floats(0.05, 1.0), min_size=11, max_size=11),
)
def test_table_coefficients_are_the_integrals_of_the_polyline(values, gaps):
    """C_n = (2/tau) int f e^{-i n w t} dt of the polyline, by Gauss-Legendre on each segment."""
    t = np.concatenate([[0.3], 0.3 + np.cumsum(gaps[: len(values) - 1])])
    f = np.asarray(values)
    s = table_fourier_series(t, f, 5)
    period = t[-1] - t[0]
    nodes, weights = np.polynomial.legendre.leggauss(64)
    mid, half = (t[1:] + t[:-1]) / 2, np.diff(t) / 2
    x = (mid[:, None] + half[:, None] * nodes).ravel()
    w = (half[:, None] * weights).ravel()
    fx = np.interp(x, t, f)
    for n in range(6):
        integral = np.sum(w * fx * np.exp(-1j * 2 * np.pi * n * x / period)) / period
        expected = integral if n == 0 else 2 * integral
        assert abs(s.coefficients[n] - expected) < 1e-12 * (1 + np.max(np.abs(f)))
    assert s.mean_square == pytest.approx(np.sum(w * fx**2) / period, rel=1e-12, abs=1e-14)


def test_square_wave_steady_state_is_the_exact_periodic_solution():
    m, k, zeta, f0, period = 1.0, 400.0, 0.05, 10.0, 1.0
    system = SDOF(mass=m, stiffness=k, damping_ratio=zeta)
    r = forced_response(
        system,
        force={
            "periodic": {"wave": "square", "amplitude": f0, "period": period, "tolerance": 1e-9}
        },
        time_step=1e-3,
    )
    exact = square_wave_exact(m, system.c, k, f0, period, r.time)
    scale = np.abs(exact[0]).max()
    np.testing.assert_allclose(r.displacement, exact[0], rtol=0, atol=1e-8 * scale)
    # the velocity series converges as 1/N next to the jumps (coefficients ~ 1/n^2)
    np.testing.assert_allclose(r.velocity, exact[1], rtol=0, atol=5e-4 * np.abs(exact[1]).max())
    assert r.response_synthesis_error <= 1e-9
    # Rao section 4.2: the harmonic amplitudes X_n
    n = r.harmonics
    ratio = n * 2 * np.pi / period / 20.0
    b = np.where(n % 2 == 1, 4 * f0 / (np.pi * np.maximum(n, 1)), 0.0)
    expected = b / k / np.sqrt((1 - ratio**2) ** 2 + (2 * zeta * ratio) ** 2)
    np.testing.assert_allclose(r.response_amplitudes, expected, rtol=1e-12, atol=1e-18)
    # and the phase lag of each harmonic: atan2(2 zeta r, 1 - r^2)
    odd = n % 2 == 1
    np.testing.assert_allclose(
        r.response_phases[odd], np.arctan2(2 * zeta * ratio, 1 - ratio**2)[odd], rtol=1e-12
    )


def test_steady_state_is_the_limit_of_the_exact_integration_from_rest():
    # the square wave jumps on samples, so the zero-order hold integrates it exactly; after
    # 30 s the transient has decayed by e^{-zeta wn t} = e^{-60}: what is left is the steady state
    m, k, c, f0, period = 2.0, 800.0, 8.0, 5.0, 0.4  # wn = 20 rad/s, zeta = 0.1
    system = SDOF(mass=m, stiffness=k, damping=c)
    dt = period / 400
    steps = 75 * 400
    f = np.where(np.arange(steps + 401) % 400 < 200, f0, -f0)
    q, _ = second_order_response(k / m, c / m, f / m, dt, hold="zoh")
    r = forced_response(
        system,
        force={
            "periodic": {"wave": "square", "amplitude": f0, "period": period, "tolerance": 1e-10}
        },
        duration=period,
        time_step=dt,
    )
    last = q[0, steps:]
    np.testing.assert_allclose(r.displacement, last, rtol=0, atol=1e-9 * np.abs(last).max())


def test_initial_conditions_are_refused_with_a_periodic_force():
    with pytest.raises(ModelError, match="initial_velocity: is not used with a periodic force"):
        forced_response(
            SDOF(mass=1, stiffness=100),
            force={"periodic": {"wave": "square", "amplitude": 1, "period": 1}},
            initial_velocity=1.0,
        )


def test_tolerance_and_harmonics_keys():
    system = SDOF(mass=1, stiffness=400, damping_ratio=0.05)
    force = {"wave": "sawtooth", "amplitude": 1.0, "period": 0.7}
    loose = forced_response(system, force={"periodic": {**force, "tolerance": 1e-3}})
    tight = forced_response(system, force={"periodic": {**force, "tolerance": 1e-7}})
    assert loose.response_synthesis_error <= 1e-3 and tight.response_synthesis_error <= 1e-7
    assert loose.harmonics.size < tight.harmonics.size
    fixed = forced_response(system, force={"periodic": {**force, "harmonics": 12}})
    assert fixed.harmonics.tolist() == list(range(13))
    assert fixed.force_coefficients.shape == (13, 2)
    assert fixed.force_synthesis_error == pytest.approx(
        fourier_series("sawtooth", 1.0, 0.7, 12).synthesis_error, rel=1e-14
    )


def test_tabulated_period_from_a_table_and_a_file(tmp_path):
    # one period of a triangle wave given by its corners: the same as the wave itself
    system = SDOF(mass=1, stiffness=400, damping_ratio=0.05)
    wave_r = forced_response(
        system, force={"periodic": {"wave": "triangle", "amplitude": 2.0, "period": 4.0}}
    )
    table = {"time": [0, 1, 3, 4], "value": [0, 2, -2, 0]}
    table_r = forced_response(system, force={"periodic": {"table": table}})
    np.testing.assert_allclose(table_r.displacement, wave_r.displacement, rtol=0, atol=1e-12)
    (tmp_path / "period.csv").write_text("time,value\n0,0\n1,2\n3,-2\n4,0\n")
    file_r = forced_response(system, force={"periodic": {"file": str(tmp_path / "period.csv")}})
    np.testing.assert_array_equal(file_r.displacement, table_r.displacement)


def test_no_steady_state_at_an_undamped_resonance():
    # square wave, period 1 s, on wn = 6 pi: harmonic 3 resonates; wn = 4 pi (harmonic 2, whose
    # coefficient is 0) is fine
    force = {"periodic": {"wave": "square", "amplitude": 1.0, "period": 1.0}}
    with pytest.raises(AnalysisError, match="harmonic 3"):
        forced_response(SDOF(mass=1, stiffness=(6 * np.pi) ** 2), force=force)
    r = forced_response(SDOF(mass=1, stiffness=(4 * np.pi) ** 2), force=force)
    assert np.all(np.isfinite(r.displacement))
    with pytest.raises(AnalysisError, match="mean force"):
        forced_response(
            SDOF(mass=1, stiffness=0.0, damping=1.0),
            force={"periodic": {"wave": "square", "amplitude": 1, "period": 1, "mean": 1}},
        )


def test_spectrum_plot():
    r = forced_response(
        SDOF(mass=1, stiffness=400, damping_ratio=0.05),
        force={"periodic": {"wave": "square", "amplitude": 10, "period": 1}},
    )
    assert set(r.figures()) == {"response", "force", "spectrum"}
    assert r.plot_spectrum() is not None


def test_square_wave_example():
    # the comment of examples/square_wave_forcing.toml (Rao section 4.2)
    r = run(examples_dir() / "square_wave_forcing.toml").analyses[0].result
    for n, rounded in ((1, 0.0352952), (3, 0.0725859), (5, 0.00431377)):
        ratio = n * 2 * math.pi / 20.0
        exact = 4 * 10 / (n * math.pi * 400) / math.hypot(1 - ratio**2, 2 * 0.05 * ratio)
        assert r.response_amplitudes[n] == pytest.approx(exact, rel=1e-12)
        assert exact == pytest.approx(rounded, rel=5e-6)  # as the comment gives it
    assert abs(r.peak_displacement) == pytest.approx(0.100248, rel=5e-6)  # as rounded there
    best = scipy.optimize.minimize_scalar(
        lambda t: -abs(square_wave_exact(1.0, 2.0, 400.0, 10.0, 1.0, np.array([t]))[0, 0]),
        bracket=(r.peak_time - 1e-3, r.peak_time, r.peak_time + 1e-3),
        tol=1e-10,
    )
    assert abs(r.peak_displacement) == pytest.approx(-best.fun, rel=1e-6)
    assert r.peak_time == pytest.approx(best.x, abs=1e-5)


def test_fft_synthesis_on_a_grid_equals_the_direct_sum():
    # on t_k = k tau / M the harmonics fold into M bins: the same sum, by one inverse FFT
    series = fourier_series("sawtooth", 1.0, 0.5, 700)
    steady = periodic_steady_state(1.0, 0.4, 300.0, series, harmonics=700)
    t = np.arange(250) * 0.5 / 100
    x, v = steady.sampled(100, t.size)
    np.testing.assert_allclose(x, steady.displacement(t), rtol=0, atol=1e-13)
    np.testing.assert_allclose(v, steady.velocity(t), rtol=0, atol=1e-11)
