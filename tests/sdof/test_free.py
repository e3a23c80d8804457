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

from aerovib import SDOF, ModelError, free_vibration
from aerovib.sdof import coulomb_response, free_response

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
        assert r.amplitude is None and r.phase is None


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
    assert s.k == pytest.approx(kt, rel=1e-12)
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


def test_coulomb_too_many_half_cycles_is_an_analysis_error(monkeypatch):
    import aerovib.sdof.free as free_module
    from aerovib import AnalysisError

    # the bound lowered from 1,000,000 to 1,000: the same rule, without a minute of half cycles
    monkeypatch.setattr(free_module, "MAX_HALF_CYCLES", 1000)
    s = SDOF(mass=1, stiffness=1e12, friction_force=1e-3)  # half period 3 us
    with pytest.raises(AnalysisError, match="more than 1,000 half cycles"):
        free_vibration(s, initial_displacement=0.1, duration=1e3)
