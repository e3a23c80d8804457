"""Roger's approximation, the aeroservoelastic state-space model, feedback and simulation.

References:
- Roger, AGARD CP-228 (1977); Karpel, J. Aircraft 19(3), 1982: the form
  Q(p) = A0 + A1 p + A2 p^2 + sum A_l p / (p + gamma_l). R.T. Jones's C(k) (NACA Report 681,
  lags 0.0455 and 0.3) makes Theodorsen's forces exactly of that form: then the fit is exact
  and the state-space flutter speed equals the p-k one (p-k is exact at g = 0) to round-off.
- With the exact C(k) the issue asks the RFA model to reproduce the p-k flutter speed within
  1 %: Hodges & Pierce's section (U_F / (b omega_theta) = 2.1839, chapter 5) and the Goland
  wing.
- Closed loop with an ideal actuator and beta = g theta: Theodorsen's forces with the flap
  column folded into the pitch column, Q_eff = Q_xx + g Q_xbeta e_theta^T, solved by p-k.
- Exact discretization (Franklin, Powell & Workman, Digital Control of Dynamic Systems, 3rd
  ed., section 6.3): free response x(t) = expm(A t) x0; forced response against a tight ODE
  integration.
"""

import math
import sys
from pathlib import Path

import numpy as np
import pytest
import scipy.integrate
import scipy.linalg

from aerovib import ModelError, loads, run
from aerovib.aero import AeroelasticSystem, TypicalSection, Wing, solve_flutter
from aerovib.aero.aerodynamics import Aerodynamics
from aerovib.aero.control import (
    Controller,
    Gains,
    control_plant,
    roger_fit,
    simulate,
    state_space,
    to_statespace,
)
from aerovib.aero.servo import servo_analysis, simulate_analysis
from aerovib.cli import examples_dir

sys.path.insert(0, str(Path(__file__).parent))
from shipped import GOLAND

HP = {"semichord": 0.5, "a": -0.2, "x_theta": 0.1, "mu": 20, "r2": 0.24, "sigma": 0.4}
U_REF = 0.5 * 2 * math.pi * 10


def section(**extra):
    return TypicalSection(**HP, omega_theta="10 Hz", **extra)


@pytest.mark.parametrize(
    "system",
    [section(flap_hinge=0.6), Wing(**GOLAND, modes=(2, 2))],
    ids=["section", "wing"],
)
def test_rational_aerodynamics_are_fitted_exactly(system):
    plant = control_plant(system, theodorsen_function="rt_jones")
    rfa = roger_fit(plant, [0.0455, 0.3])
    assert rfa.fit_error < 1e-12
    assert rfa.gust_fit_error < 1e-12  # Kussner's function is rational too (uniform chord)
    k = np.array([0.0, 0.03, 0.7, 5.0])  # beyond the fitted range as well
    assert rfa(k) == pytest.approx(plant.aerodynamics(k), rel=1e-10, abs=1e-12)
    assert rfa.matrices[0] == pytest.approx(plant.aerodynamics(np.zeros(1))[0].real, rel=1e-14)
    speed_max = 100 if isinstance(system, TypicalSection) else 200
    r = servo_analysis(
        system, theodorsen_function="rt_jones", lag_roots=[0.0455, 0.3], speed_max=speed_max
    )
    assert r.open_loop_flutter_speed == pytest.approx(r.pk_flutter_speed, rel=1e-9)


def test_section_rfa_flutter_within_one_percent_of_pk():
    r = servo_analysis(section(flap_hinge=0.6), speed_max=100)
    assert r.pk_flutter_speed == pytest.approx(2.1839 * U_REF, abs=5e-5 * U_REF)
    assert r.rfa_flutter_error < 0.01
    assert r.open_loop_flutter_speed == pytest.approx(r.pk_flutter_speed, rel=0.01)
    assert r.fit_error < 0.02
    assert r.open_loop_instability == "flutter"
    # without a flap the same open loop
    bare = servo_analysis(section(), speed_max=100)
    assert bare.open_loop_flutter_speed == pytest.approx(r.open_loop_flutter_speed, rel=1e-9)


def test_wing_rfa_flutter_within_one_percent_of_pk():
    wing = Wing(**GOLAND, aileron_start=0.6, aileron_end=0.9, aileron_chord=0.2)
    r = servo_analysis(wing, speed_max=200, gain_points=2)
    assert r.pk_flutter_speed == pytest.approx(136.95, abs=0.005)
    assert r.open_loop_flutter_speed == pytest.approx(r.pk_flutter_speed, rel=0.01)
    assert r.states == 2 * 7 + 2 + 4 * 8 + 2


def test_closed_loop_against_pk_with_the_ideal_law():
    s = section(flap_hinge=0.6)
    g = 5.0
    r = servo_analysis(
        s, gains={"pitch": g}, speed_max=150, actuator_frequency=1e5, points=101, gain_points=2
    )
    full = s.aerodynamics("unsteady", coordinates=3)

    def folded(k):
        q = full.matrix(k)
        return q[:, :2, :2] + g * q[:, :2, 2:3] * np.array([0.0, 1.0])

    base = s.aeroelastic_system()
    ideal = AeroelasticSystem(
        mass=base.mass,
        stiffness=base.stiffness,
        aerodynamics=Aerodynamics(folded, None, "beta = g theta"),
        semichord=base.semichord,
        air_density=base.air_density,
        scales=base.scales,
    )
    pk = solve_flutter(ideal, speeds=np.linspace(0, 150, 301))
    assert r.closed_loop_flutter_speed == pytest.approx(pk.flutter_speed, rel=0.01)
    assert r.closed_loop_flutter_frequency_rad_s == pytest.approx(
        pk.flutter_frequency_rad_s, rel=0.01
    )
    assert r.flutter_speed_increase > 0.2


def test_zero_gains_and_controller_forms():
    s = section(flap_hinge=0.6)
    plant = control_plant(s)
    rfa = roger_fit(plant)
    ss0, states, inputs, outputs = state_space(plant, rfa, 50.0, actuator_frequency=600.0)
    ss1, *_ = state_space(plant, rfa, 50.0, actuator_frequency=600.0, gains=Gains())
    assert np.array_equal(ss0.A, ss1.A)
    assert len(states) == ss0.A.shape[0] and inputs == ["beta_command", "gust_velocity"]
    assert outputs[:3] == ["plunge", "pitch", "beta"]
    # a static law and the same law as a one-state controller with zero output matrix
    gains = Gains(pitch=2.0, pitch_rate=0.01)
    ctrl = Controller(a=[[-1.0]], b=[[0, 0, 0, 0]], c=[[0.0]], d=[[0, 2.0, 0, 0.01]])
    a_g = state_space(plant, rfa, 50.0, actuator_frequency=600.0, gains=gains)[0].A
    a_c = state_space(plant, rfa, 50.0, actuator_frequency=600.0, controller=ctrl)[0].A
    lam_g = np.sort_complex(np.linalg.eigvals(a_g))
    lam_c = np.sort_complex(np.linalg.eigvals(a_c)[np.abs(np.linalg.eigvals(a_c) + 1) > 1e-9])
    assert lam_c == pytest.approx(lam_g, rel=1e-9, abs=1e-9)


def test_to_statespace_and_python_control():
    control = pytest.importorskip("control")
    s = section(flap_hinge=0.6)
    ss = to_statespace(s, "50 m/s", gains={"pitch": 1.0})
    sys = to_statespace(s, 50.0, gains={"pitch": 1.0}, control=True)
    assert isinstance(sys, control.StateSpace)
    assert np.sort_complex(sys.poles()) == pytest.approx(
        np.sort_complex(np.linalg.eigvals(ss.A)), rel=1e-9, abs=1e-9
    )
    assert sys.input_labels == ["beta_command", "gust_velocity"]
    assert "pitch" in sys.output_labels
    # the gust-to-pitch transfer function at omega equals the state-space FRF
    w = 30.0
    h = ss.C @ np.linalg.solve(1j * w * np.eye(ss.A.shape[0]) - ss.A, ss.B) + ss.D
    assert complex(sys(1j * w)[1, 1]) == pytest.approx(h[1, 1], rel=1e-9)


def test_free_response_is_the_matrix_exponential():
    s = section(flap_hinge=0.6)
    ss = to_statespace(s, 60.0)
    x0 = np.zeros(ss.A.shape[0])
    x0[1] = 0.01
    t = np.linspace(0, 0.5, 501)
    x = simulate(ss, np.zeros((t.size, 2)), t[1] - t[0], x0)
    exact = scipy.linalg.expm(ss.A * t[-1]) @ x0
    assert x[-1] == pytest.approx(exact, rel=1e-9, abs=1e-14)


def test_gust_encounter_against_an_ode_integration():
    s = section(flap_hinge=0.6)
    r = simulate_analysis(
        s, speed=50.0, duration=0.4, points=801, gust_velocity=2.0, gust_length=5.0
    )
    ss = to_statespace(s, 50.0)
    length, w0, speed = 5.0, 2.0, 50.0

    def gust(t):
        x = speed * t
        return 0.5 * w0 * (1 - math.cos(math.pi * x / length)) if x <= 2 * length else 0.0

    def rhs(t, x):
        return ss.A @ x + ss.B[:, 1] * gust(t)

    sol = scipy.integrate.solve_ivp(
        rhs,
        (0, 0.4),
        np.zeros(ss.A.shape[0]),
        t_eval=r.time,
        rtol=1e-11,
        atol=1e-14,
        method="DOP853",
        max_step=2 * length / speed / 20,
    )
    pitch = sol.y.T @ ss.C[1]
    # first-order hold on the smooth 1 - cos: O(dt^2) between samples
    assert r.responses["pitch"] == pytest.approx(pitch, abs=2e-4 * np.abs(pitch).max())
    assert r.gust_velocity.max() == pytest.approx(w0, rel=1e-6)
    assert r.peaks["pitch"] == pytest.approx(np.abs(pitch).max(), rel=1e-3)


def test_flutter_suppression_example():
    servo, open_, closed = (
        a.result for a in run(examples_dir() / "flutter_suppression.toml").analyses
    )
    assert servo.open_loop_flutter_speed == pytest.approx(68.57, abs=0.005)
    assert servo.pk_flutter_speed == pytest.approx(68.61, abs=0.005)
    assert servo.closed_loop_flutter_speed == pytest.approx(86.20, abs=0.005)
    tail = slice(-250, None)
    assert np.abs(open_.responses["pitch"][tail]).max() > 10 * math.radians(1)
    assert np.abs(closed.responses["pitch"][tail]).max() < 3e-3 * math.radians(1)
    for result in (servo, open_, closed):
        for plot in result.figures().values():
            assert plot(None) is not None


def test_bad_input():
    bare = section()
    with pytest.raises(ModelError, match="gains: needs a control surface"):
        servo_analysis(bare, gains={"pitch": 1.0})
    with pytest.raises(ModelError, match="flap_stiffness: must be absent"):
        control_plant(section(flap_hinge=0.6, flap_stiffness=100.0, flap_inertia=0.1))
    with pytest.raises(ModelError, match=r"controller.b: must be 1 x 4"):
        servo_analysis(section(flap_hinge=0.6), controller={"a": [[-1]], "b": [[1, 2]], "c": [[1]]})
    with pytest.raises(ModelError, match=r"lag_roots\[0\]: must be more than 0"):
        servo_analysis(section(flap_hinge=0.6), lag_roots=[-1.0])
    text = """
[system]
kind = "wing"
semispan = 6.096
chord = 1.8288
mass_per_length = 35.71
inertia_per_length = 8.64
bending_stiffness = 9.77e6
torsional_stiffness = 0.987e6
elastic_axis = 0.33
center_of_gravity = 0.43
[[analysis]]
kind = "servo"
gains = { pitch = 1.0, yaw = 2.0 }
"""
    with pytest.raises(ModelError, match=r"\[analysis.0\].gains.yaw: unknown key"):
        loads(text)
