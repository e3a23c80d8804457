"""Free vibration of an sdof system against closed forms and the exact matrix exponential.

References: Rao, Mechanical Vibrations, 6th ed. (SI), section 2.6 (viscous damping, eqs for
the underdamped, critically damped and overdamped cases) and section 2.9 (Coulomb damping);
Inman, Engineering Vibration, 4th ed., section 1.3.
"""

import json
import math

import numpy as np
import pytest
import scipy.linalg
from hypothesis import example, given, settings
from hypothesis import strategies as st

from aerovib import SDOF, ModelError
from aerovib.sdof import coulomb_response, free_response, free_vibration

REL = 1e-6


def expm_response(m, c, k, x0, v0, t):
    """The exact solution of m x'' + c x' + k x = 0: the matrix exponential of the state matrix."""
    a = np.array([[0.0, 1.0], [-k / m, -c / m]])
    return np.array([scipy.linalg.expm(a * ti) @ [x0, v0] for ti in t]).T


def test_undamped_closed_form():
    # Rao eq. (2.18): x = x0 cos wn t + (v0/wn) sin wn t, amplitude sqrt(x0^2 + (v0/wn)^2)
    m, k, x0, v0 = 2.0, 800.0, 0.01, 0.3
    wn = math.sqrt(k / m)
    r = free_vibration(SDOF(mass=m, stiffness=k), initial_displacement=x0, initial_velocity=v0)
    t = r.time
    np.testing.assert_allclose(  # round-off: 1.1e-16 seen
        r.displacement, x0 * np.cos(wn * t) + v0 / wn * np.sin(wn * t), rtol=0, atol=1e-14
    )
    assert r.amplitude == pytest.approx(math.hypot(x0, v0 / wn), rel=1e-12)
    assert r.phase == pytest.approx(math.atan2(v0 / wn, x0), rel=1e-12)
    assert r.damping_class == "undamped"


def test_underdamped_closed_form():
    # Rao eq. (2.70): x = e^{-zeta wn t} (x0 cos wd t + (v0 + zeta wn x0)/wd sin wd t)
    m, k, zeta, x0, v0 = 10.0, 4000.0, 0.1, 0.01, 0.1
    wn = 20.0
    wd = wn * math.sqrt(1 - zeta**2)
    r = free_vibration(
        SDOF(mass=m, stiffness=k, damping_ratio=zeta), initial_displacement=x0, initial_velocity=v0
    )
    t = r.time
    expected = np.exp(-zeta * wn * t) * (
        x0 * np.cos(wd * t) + (v0 + zeta * wn * x0) / wd * np.sin(wd * t)
    )
    np.testing.assert_allclose(r.displacement, expected, rtol=0, atol=1e-15)
    # amplitude and phase: x = X e^{-zeta wn t} cos(wd t - phi)
    recon = r.amplitude * np.exp(-zeta * wn * t) * np.cos(wd * t - r.phase)
    np.testing.assert_allclose(recon, expected, rtol=0, atol=1e-15)


@pytest.mark.parametrize("zeta", [1.0, 1.0 + 1e-9, 1.0 - 1e-9, 1.0 + 1e-15, 1.0 - 1e-13])
def test_critical_damping_is_exact_and_continuous(zeta):
    # Rao eq. (2.80): x = (x0 + (v0 + wn x0) t) e^{-wn t}
    m, k, x0, v0 = 1.0, 100.0, 0.02, -0.5
    wn = 10.0
    r = free_vibration(
        SDOF(mass=m, stiffness=k, damping_ratio=zeta),
        initial_displacement=x0,
        initial_velocity=v0,
        duration=2.0,
    )
    t = r.time
    expected = (x0 + (v0 + wn * x0) * t) * np.exp(-wn * t)
    assert np.all(np.isfinite(r.displacement))
    np.testing.assert_allclose(r.displacement, expected, rtol=0, atol=2e-9 * abs(x0) + 1e-12)
    if zeta == 1.0:
        np.testing.assert_allclose(r.displacement, expected, rtol=1e-12, atol=1e-17)
        assert r.damping_class == "critically_damped"
        assert r.phase is None  # no oscillation; the amplitude is the peak |x(t)|
        assert r.amplitude == pytest.approx(abs(r.peak_displacement), rel=1e-15)


def test_overdamped_closed_form():
    # Rao eq. (2.82): x = C1 e^{s1 t} + C2 e^{s2 t}, s_1,2 = (-zeta +- sqrt(zeta^2 - 1)) wn
    m, k, zeta, x0, v0 = 1.0, 100.0, 2.0, 0.02, 0.3
    wn = 10.0
    s1 = (-zeta + math.sqrt(zeta**2 - 1)) * wn
    s2 = (-zeta - math.sqrt(zeta**2 - 1)) * wn
    c1 = (v0 - s2 * x0) / (s1 - s2)
    c2 = (s1 * x0 - v0) / (s1 - s2)
    r = free_vibration(
        SDOF(mass=m, stiffness=k, damping_ratio=zeta), initial_displacement=x0, initial_velocity=v0
    )
    expected = c1 * np.exp(s1 * r.time) + c2 * np.exp(s2 * r.time)
    np.testing.assert_allclose(r.displacement, expected, rtol=1e-12, atol=1e-16)
    assert r.damping_class == "overdamped"


def test_heavily_overdamped_does_not_overflow():
    # zeta = 1e4: cosh(mu t) alone would overflow at t = 10 s; the slow root is -wn/(2 zeta)
    r = free_vibration(
        SDOF(mass=1, stiffness=1, damping_ratio=1e4), initial_displacement=1.0, duration=1000.0
    )
    assert np.all(np.isfinite(r.displacement))
    slow = -1.0 / (1e4 + math.sqrt(1e8 - 1))
    assert r.displacement[-1] == pytest.approx(math.exp(slow * 1000.0), rel=1e-6)


def test_negative_damping_grows():
    r = free_vibration(
        SDOF(mass=1, stiffness=100, damping=-0.4), initial_displacement=0.01, duration=20
    )
    # envelope X e^{+0.2 t}
    assert r.damping_class == "negatively_damped"
    assert r.decay_rate == pytest.approx(-0.2)
    assert np.max(np.abs(r.displacement[-100:])) > 0.01 * math.exp(0.2 * 19)


@settings(max_examples=60, deadline=None)
@given(
    m=st.floats(0.1, 100),
    c=st.floats(-5, 50),
    k=st.floats(-50, 1e4),
    x0=st.floats(-1, 1),
    v0=st.floats(-10, 10),
)
@example(m=0.109375, c=-2.0, k=0.0, x0=1.0, v0=0.0)  # an unexcited growing root stays at 0
@example(m=1.0, c=0.0, k=-2.5266836401809386e-222, x0=0.0, v0=1.0)  # roots 1e-111 apart
def test_every_response_solves_the_equation_of_motion(m, c, k, x0, v0):
    """x(t), v(t) equal exp(A t) [x0, v0], the exact solution of m x'' + c x' + k x = 0."""
    t = np.linspace(0, 2.0, 7)
    x, v = free_response(m, c, k, x0, v0, t)
    ref = expm_response(m, c, k, x0, v0, t)
    scale = np.maximum(np.abs(ref).max(axis=0), 1e-300)
    np.testing.assert_allclose(x, ref[0], rtol=0, atol=1e-9 * scale.max() + 1e-14)
    np.testing.assert_allclose(
        v,
        ref[1],
        rtol=0,
        atol=1e-9 * np.abs(ref[1]).max()
        + 1e-9 * scale.max() * math.sqrt(abs(k) / m + (c / m) ** 2)
        + 1e-14,
    )


@settings(max_examples=40, deadline=None)
@given(m=st.floats(0.1, 100), k=st.floats(1, 1e5), x0=st.floats(-1, 1), v0=st.floats(-10, 10))
def test_undamped_free_response_conserves_energy(m, k, x0, v0):
    """T + V = (m v0^2 + k x0^2)/2 at every instant (conservative system)."""
    t = np.linspace(0, 10 * 2 * math.pi / math.sqrt(k / m), 501)
    x, v = free_response(m, 0.0, k, x0, v0, t)
    energy = 0.5 * m * v**2 + 0.5 * k * x**2
    e0 = 0.5 * m * v0**2 + 0.5 * k * x0**2
    np.testing.assert_allclose(energy, e0, rtol=1e-10, atol=1e-300)


def test_coulomb_friction_closed_form():
    # Rao section 2.9: amplitude drops 2F/k per half cycle; it stops after
    # r = ceil((x0 - F/k) / (2F/k)) half cycles, here (0.1 - 0.01)/0.02 -> 5, at x = 0.
    m, k, F = 1.0, 100.0, 1.0  # F/k = 0.01 m
    wn = 10.0
    sdof = SDOF(mass=m, stiffness=k, friction_force=F)
    r = free_vibration(sdof, initial_displacement=0.1, points=20001)
    assert r.half_cycles == 5
    assert r.stop_time == pytest.approx(5 * math.pi / wn, rel=1e-12)
    assert r.rest_position == pytest.approx(0.0, abs=1e-15)
    assert r.amplitude_loss_per_cycle == pytest.approx(4 * F / k, rel=1e-12)
    motion = coulomb_response(m, 0.0, k, F, 0.1, 0.0, np.array([0.0]), horizon=math.inf)
    np.testing.assert_allclose(
        motion.turning_points, [0.1, -0.08, 0.06, -0.04, 0.02, 0.0], atol=1e-15
    )
    # within the first half cycle x = F/k + (x0 - F/k) cos wn t
    t = r.time[r.time < math.pi / wn]
    np.testing.assert_allclose(r.displacement[: t.size], 0.01 + 0.09 * np.cos(wn * t), atol=1e-15)


def test_coulomb_with_coefficient_and_initial_velocity():
    # mu N = 0.2 * 49.05 N; start at x = 0 moving right: first half cycle about -F/k
    sdof = SDOF(mass=5, stiffness=2000, friction_coefficient=0.2, normal_force="49.05 N")
    r = free_vibration(sdof, initial_velocity="1 m/s", points=5001)
    F, k = 0.2 * 49.05, 2000.0
    assert r.rest_position is not None and abs(k * r.rest_position) <= F
    # the first turning point: centre -F/k, amplitude sqrt((F/k)^2 + (v0/wn)^2)
    wn = math.sqrt(k / 5)
    motion = coulomb_response(5, 0, k, F, 0.0, 1.0, np.array([0.0]), horizon=math.inf)
    assert motion.turning_points[1] == pytest.approx(-F / k + math.hypot(F / k, 1 / wn), rel=1e-12)


def test_coulomb_starts_stuck():
    r = free_vibration(SDOF(mass=1, stiffness=100, friction_force=5), initial_displacement=0.04)
    assert r.half_cycles == 0 and r.stop_time == 0 and r.rest_position == 0.04
    assert np.all(r.displacement == 0.04)


def test_rotational_system_units_and_summary():
    shaft = {"torsion_shaft": {"shear_modulus": "80 GPa", "diameter": "10 mm", "length": "1 m"}}
    s = SDOF(coordinate="rotation", inertia="0.05 kg m^2", stiffness=shaft)
    kt = 80e9 * math.pi * 0.01**4 / 32
    assert s.stiffness == pytest.approx(kt, rel=1e-12)
    r = free_vibration(s, initial_displacement="2 deg")
    assert r.amplitude == pytest.approx(math.radians(2), rel=1e-12)
    assert any(row[1].endswith("rad") for row in r.summary() if row[0] == "amplitude")


def test_settings_errors_name_the_key():
    s = SDOF(mass=1, stiffness=1)
    with pytest.raises(ModelError, match=r"initial_displacement: must be a length"):
        free_vibration(s, initial_displacement="3 kg")
    with pytest.raises(ModelError, match=r"points: must be at least 2"):
        free_vibration(s, points=1)
    with pytest.raises(ModelError, match=r"duraton: unknown key \(did you mean 'duration'\?\)"):
        free_vibration(s, duraton=1)


def test_result_round_trips_through_json():
    r = free_vibration(
        SDOF(mass=1, stiffness=100, damping_ratio=0.05), initial_displacement=0.01, points=11
    )
    d = json.loads(json.dumps(r.to_dict()))
    assert d["time"] == pytest.approx(r.time.tolist())
    assert d["amplitude"] == pytest.approx(r.amplitude)
    assert d["rest_position"] is None


def test_plots_return_axes():
    r = free_vibration(SDOF(mass=1, stiffness=100, friction_force=0.5), initial_displacement=0.1)
    for plotter in r.figures().values():
        ax = plotter()
        assert ax.get_lines()


def test_coulomb_with_negative_damping_is_followed_only_over_the_duration():
    """Negative damping feeds energy faster than friction takes it: it never stops, and only
    the half cycles within the duration are computed (Rao section 2.9 and 2.6 combined)."""
    s = SDOF(mass=1, stiffness=100, damping=-0.5, friction_force=0.01)
    r = free_vibration(s, initial_displacement=0.1, duration=5.0)
    assert r.stop_time is None and r.rest_position is None
    assert r.half_cycles == int(5.0 / (math.pi / s.properties().damped_frequency_rad_s))
    assert np.abs(r.displacement[-200:]).max() > 0.1


def test_coulomb_too_many_half_cycles_is_refused_before_it_starts():
    # half period pi / wn = 3.1 us, and 1e3 s of motion: the amplitude 0.1 m drops by 2F/k =
    # 2e-15 m a half cycle (Rao section 2.9), so it moves for min(3.2e8, 5e13) half cycles
    s = SDOF(mass=1, stiffness=1e12, friction_force=1e-3)
    with pytest.raises(ModelError, match=r"^duration: Coulomb friction: about 318,309,88\d half"):
        free_vibration(s, initial_displacement=0.1, duration=1e3)
    from aerovib.sdof.free import free_vibration as analysis

    problems = analysis.problems(
        s, {"points": 1001, "initial_displacement": 0.1, "initial_velocity": 0.0, "duration": 1e3}
    )
    assert [p.key for p in problems] == ["duration"]  # also in 'aerovib check'
    # no duration: followed for 1000 periods at most, then ten periods are sampled
    assert free_vibration(s, initial_displacement=0.1).half_cycles <= 20
    # a motion that stops within the bound runs: 0.1 / (2 * 1e-3 / 1) = 50 half cycles
    r = free_vibration(SDOF(mass=1, stiffness=1, friction_force=1e-3), initial_displacement=0.1)
    assert r.half_cycles <= _half_cycles_bound(0.1, 1e-3, 1.0)


def _half_cycles_bound(x0, friction, k):
    return (x0 + friction / k) / (2 * friction / k) + 2


# -- the peak of the motion, and near-critical damping ------------------------------------


def _critical_peak(wn, x0, v0):
    """Rao eq. (2.80), x = (x0 + (v0 + wn x0) t) e^{-wn t}: v = 0 at t* = v0 / (wn (v0 +
    wn x0)) (derivative of eq. 2.80); the peak |x| is at t* when t* > 0, else at t = 0."""
    t_star = v0 / (wn * (v0 + wn * x0)) if v0 + wn * x0 != 0 else -1.0
    x_star = (x0 + (v0 + wn * x0) * t_star) * math.exp(-wn * t_star) if t_star > 0 else x0
    return (t_star, x_star) if t_star > 0 and abs(x_star) > abs(x0) else (0.0, x0)


def test_near_critical_amplitude_is_the_peak_not_one_over_omega_d():
    # reported: zeta = 0.999999999999999, classed critically damped, gave X = 2.2e7 m for
    # x0 = 1 m (X = x0 / sqrt(1 - zeta^2)); the motion never exceeds its start (Rao 2.80)
    s = SDOF(mass=1, stiffness=1, damping_ratio=0.999999999999999)
    r = free_vibration(s, initial_displacement=1.0)
    assert r.damping_class == "critically_damped"
    assert r.amplitude == pytest.approx(1.0, rel=1e-12) and r.phase is None
    assert r.peak_time == 0.0 and r.peak_displacement == 1.0
    # at exactly 1 the amplitude was null: now the same peak
    r1 = free_vibration(SDOF(mass=1, stiffness=1, damping_ratio=1.0), initial_displacement=1.0)
    assert r1.amplitude == 1.0 and r1.peak_displacement == 1.0


@pytest.mark.parametrize("x0, v0", [(0.0, 1.0), (0.01, 1.0), (0.02, -0.5), (-0.3, 4.0)])
def test_critical_peak_against_the_closed_form(x0, v0):
    wn = 10.0
    r = free_vibration(
        SDOF(mass=1, stiffness=100, damping_ratio=1.0),
        initial_displacement=x0,
        initial_velocity=v0,
        points=200_001,
        duration=2.0,
    )
    t_star, x_star = _critical_peak(wn, x0, v0)
    assert r.peak_time == pytest.approx(t_star, rel=1e-12, abs=1e-15)
    assert r.peak_displacement == pytest.approx(x_star, rel=1e-12)
    assert r.amplitude == pytest.approx(abs(x_star), rel=1e-12)
    # the largest sample of x(t) lies just below the peak (dense sampling, 1e-5 s apart)
    assert abs(r.displacement).max() == pytest.approx(abs(x_star), rel=1e-8)
    assert abs(r.displacement).max() <= abs(x_star) * (1 + 1e-14)


def test_underdamped_and_overdamped_peaks_against_closed_forms():
    # from x0 = 0: underdamped x = (v0/wd) e^{-sigma t} sin(wd t) (Rao 2.70) peaks at
    # tan(wd t) = wd / sigma, x* = (v0/wn) e^{-sigma t*}; overdamped x = v0 (e^{s1 t} -
    # e^{s2 t}) / (s1 - s2) (Rao 2.82) peaks at t* = ln(s2/s1) / (s1 - s2)
    wn, v0 = 10.0, 2.0
    for zeta in (0.05, 0.7):
        sigma, wd = zeta * wn, wn * math.sqrt(1 - zeta**2)
        r = free_vibration(SDOF(mass=1, stiffness=100, damping_ratio=zeta), initial_velocity=v0)
        t_star = math.atan2(wd, sigma) / wd
        assert r.peak_time == pytest.approx(t_star, rel=1e-12)
        assert r.peak_displacement == pytest.approx(v0 / wn * math.exp(-sigma * t_star), rel=1e-12)
    zeta = 3.0
    s1, s2 = (-zeta + math.sqrt(zeta**2 - 1)) * wn, (-zeta - math.sqrt(zeta**2 - 1)) * wn
    r = free_vibration(SDOF(mass=1, stiffness=100, damping_ratio=zeta), initial_velocity=v0)
    t_star = math.log(s2 / s1) / (s1 - s2)
    x_star = v0 * (math.exp(s1 * t_star) - math.exp(s2 * t_star)) / (s1 - s2)
    assert r.peak_time == pytest.approx(t_star, rel=1e-12)
    assert r.peak_displacement == pytest.approx(x_star, rel=1e-12)
    assert r.amplitude == pytest.approx(x_star, rel=1e-12) and r.phase is None
    # undamped: the peak is X itself (Rao eq. 2.18)
    r = free_vibration(SDOF(mass=1, stiffness=100), initial_displacement=0.1, initial_velocity=v0)
    assert abs(r.peak_displacement) == pytest.approx(math.hypot(0.1, v0 / wn), rel=1e-12)
    # growing motion: no peak
    r = free_vibration(SDOF(mass=1, stiffness=100, damping=-0.1), initial_displacement=0.1)
    assert r.peak_displacement is None and r.peak_time is None


@pytest.mark.parametrize("eps", [1e-15, 1e-9, 1e-6])
@pytest.mark.parametrize("x0, v0", [(1.0, 0.0), (0.0, 1.0), (0.01, 1.0)])
def test_peak_is_continuous_through_critical_damping(eps, x0, v0):
    # the motion, hence its peak, is continuous in zeta: within O(eps) of Rao eq. (2.80)
    wn = 10.0
    t_star, x_star = _critical_peak(wn, x0, v0)
    for zeta in (1 - eps, 1 + eps):
        r = free_vibration(
            SDOF(mass=1, stiffness=100, damping_ratio=zeta),
            initial_displacement=x0,
            initial_velocity=v0,
            duration=2.0,
            points=401,
        )
        assert r.peak_displacement == pytest.approx(x_star, rel=10 * eps + 1e-13)
        assert r.peak_time == pytest.approx(t_star, rel=10 * eps + 1e-12, abs=1e-15)
        t = r.time
        exact = (x0 + (v0 + wn * x0) * t) * np.exp(-wn * t)
        np.testing.assert_allclose(r.displacement, exact, rtol=0, atol=10 * eps + 1e-15)
        if r.damping_class != "underdamped":  # not oscillatory: amplitude = the peak
            assert r.amplitude == pytest.approx(abs(x_star), rel=10 * eps + 1e-13)
            assert r.phase is None
        else:  # X of x = X e^{-sigma t} cos(wd t - phi) still reproduces the motion
            wd = wn * math.sqrt((1 - zeta) * (1 + zeta))
            recon = r.amplitude * np.exp(-zeta * wn * t) * np.cos(wd * t - r.phase)
            np.testing.assert_allclose(recon, exact, rtol=0, atol=1e-6 * r.amplitude)
