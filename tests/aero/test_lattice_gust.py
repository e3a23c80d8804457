"""Gusts, control surfaces, root loads and the state space of the lifting-surface wing
(aerovib.aero.lattice_loads, aerovib.aero.gust_loads, the gust/servo analyses on
``lifting_surface_wing``), against Sears' function, the vortex lattice's reversal, the p-k
method and one another.

Sign conventions as tests/aero/test_lattice.py: normalwash w = -dz/dx - i (k/b) z (z up),
Delta c_p = Q w, a gust w_g / U = e^{-i k x / b} (phase at x = 0, the leading edge)."""

from __future__ import annotations

import dataclasses
import math
import sys
from pathlib import Path

import numpy as np
import pytest

from aerovib.aero.gust_loads import (
    _output_peaks,
    design_gust_velocity,
    discrete_gust,
    reference_gust_velocity,
)
from aerovib.aero.lifting_surface import LiftingSurfaceWing
from aerovib.aero.planform import PlanformSegment, Surface
from aerovib.aero.spectra import sears_function
from aerovib.numerics.lattice import unsteady_aic

sys.path.insert(0, str(Path(__file__).parent))
from shipped import example_system

pytestmark = pytest.mark.slow  # the lattice at several reduced frequencies


@pytest.fixture(scope="module")
def goland_dlm():
    """The Goland wing of examples/goland_wing.toml at rho = 1.02 kg/m^3, 8 x 16 boxes (the
    model of examples/goland_wing_dlm.toml)."""
    wing = dataclasses.replace(example_system("goland_wing"), air_density=1.02)
    return LiftingSurfaceWing(wing=wing)


@pytest.fixture(scope="module")
def aileron_dlm():
    """The wing of examples/wing_aileron_reversal.toml (aileron 60-90 % span, 20 % chord),
    8 x 16 boxes, the lattice at four k."""
    wing = example_system("wing_aileron_reversal")
    return LiftingSurfaceWing(wing=wing, reduced_frequencies=[0.0, 0.1, 0.3, 0.6])


def test_gust_tends_to_sears_as_the_aspect_ratio_grows():
    """Strip theory is the limit of the lifting surface: at mid-span of a rectangular wing in
    a sinusoidal gust the lattice's lift per unit span, per unit q w_g / U, tends to Sears'
    2 pi c S(k) e^{-ik} (phase at the leading edge; Sears, J. Aeronaut. Sci. 8, 1941). Seen,
    aspect ratios 4, 8, 16: 22 %, 8.8 %, 3.0 % at k = 0.1 and 8.9 %, 2.3 %, 1.5 % at k = 0.5
    (a floor near 1.5 % from 8 chordwise boxes). The test: the error falls at each doubling
    (halves at k = 0.1), and below 4 % / 2 % at A = 16."""
    b = 0.5
    for k, floor in ((0.1, 0.04), (0.5, 0.02)):
        errors = []
        for aspect, spanwise in ((4.0, 16), (8.0, 24), (16.0, 32)):
            seg = PlanformSegment(
                span=aspect * b, root_chord=2 * b, spanwise_panels=spanwise,
                spanwise_spacing="cosine",
            )  # fmt: skip
            p = Surface(segments=[seg], chordwise_panels=8).panels()
            q = unsteady_aic(p, 0.0, [k], b, "symmetric")[0]
            w = np.exp(-1j * k * p.collocation_points[:, 0] / b)
            lift = (p.areas[:8] * (q @ w)[:8]).sum() / p.widths[0]
            sears = 2 * math.pi * 2 * b * sears_function(k, reference="leading_edge")
            errors.append(abs(lift - sears) / abs(sears))
        assert errors[1] < errors[0] and errors[2] < errors[1]
        if k == 0.1:
            assert errors[1] < 0.5 * errors[0] and errors[2] < 0.5 * errors[1]
        assert errors[2] < floor


def test_gust_forces_are_the_box_sums_and_interpolate(goland_dlm):
    """G(k) = (G T)^T diag(A n_z) Q_AIC(k) e^{-i k x / b}: at a tabulated k the model's gust
    forces are that sum (1e-12), between two (k = 0.7) the interpolation with the mean phase
    removed is within 1e-3 of the lattice run at 0.7 (of the largest entry); at k = 0 it is
    the rigid unit angle of attack (w = 1), the static model's f_alpha."""
    m = goland_dlm
    maps = m._maps
    forces = (maps["z_force"] * maps["weights"][:, None]).T
    b = m.reference_semichord
    x = m.boxes.panels().collocation_points[:, 0]
    k_tab, aic = m.aic_table
    direct = np.einsum("ia,mab,mb->mi", forces, aic, np.exp(-1j * k_tab[:, None] * x / b))
    assert m.gust_force(k_tab) == pytest.approx(direct, rel=1e-12, abs=1e-12 * abs(direct).max())
    p = m.boxes.panels()
    one = unsteady_aic(p, m.mach, [0.7], b, m.boxes.symmetry)[0]
    exact = forces @ (one @ np.exp(-0.7j * x / b))
    err = np.abs(m.gust_force([0.7])[0] - exact).max() / np.abs(exact).max()
    assert err < 1e-3
    assert m.gust_force([0.0])[0].real == pytest.approx(m.static.forces_per_angle, rel=1e-10)
    # conjugate symmetry and the continuation beyond k_max (Sears' k^-1/2 decay)
    assert m.gust_force([-0.3])[0] == pytest.approx(np.conj(m.gust_force([0.3])[0]))
    far = np.abs(m.gust_force([8.0])[0]) / np.abs(m.gust_force([2.0])[0])
    assert far == pytest.approx(np.full(far.size, 0.5), rel=1e-12)


def test_root_loads_by_force_summation_are_the_lattice_lift(goland_dlm):
    """The summed root shear of the box forces is minus the lift (the load on w is down):
    at k = 0 the shear rows of the motion and of the gust are -lift rows of the vortex
    lattice (static model) and -(rigid lift per angle), exactly; the torque of a rigid angle
    about the elastic axis (33 % chord) is nose up (lift at the quarter chords ahead)."""
    m = goland_dlm
    st = m.static
    rows = m.loads.root_motion([0.0])[0]
    assert rows[0].real == pytest.approx(-st.lift[: m.wing.n], abs=1e-10 * abs(st.lift).max())
    gust = m.loads.root_gust([0.0])[0].real
    assert gust[0] == pytest.approx(-st.lift_per_angle, rel=1e-10)
    assert gust[2] > 0
    assert gust[1] / gust[0] == pytest.approx(0.45 * m.wing.semispan, rel=0.1)  # centre of lift


def test_control_column_at_k_zero_is_the_vortex_lattice_reversal(aileron_dlm):
    """The aileron's normalwash w = 1 + i (k/b)(x - x_h) on its boxes: at k = 0 the doublet
    lattice's control column of Q equals the vortex lattice's (Q_DLM(0) = Q_VLM), and the
    reversal solved on the k = 0 columns of the unsteady forces is the vortex lattice's
    17849.09 Pa (tests/aero/test_lifting_surface.py). At k = 0.3 the column has the lag of
    the circulation (a nonzero imaginary part) and its apparent-mass continuation."""
    m = aileron_dlm
    st = m.static
    full = m.aerodynamics(control=True)
    q0 = full(np.zeros(1))[0]
    n = m.wing.n
    assert q0.shape == (n, n + 1)
    assert q0[:, n].real == pytest.approx(st.a0_control, rel=1e-9, abs=1e-9)
    dlm = dataclasses.replace(st, a0=q0[:, :n].real, a0_control=q0[:, n].real)
    assert dlm.reversal(st.roll) == pytest.approx(17849.09, rel=1e-5)
    assert dlm.reversal(st.roll) == pytest.approx(st.reversal(st.roll), rel=1e-8)
    q3 = full(np.array([0.3]))[0]
    assert np.abs(q3[:, n].imag).max() > 0.05 * np.abs(q3[:, n].real).max()
    # the steady model with the control column: the vortex lattice's
    steady = m.aerodynamics("steady", control=True)(np.zeros(1))[0]
    assert steady[:, n] == pytest.approx(st.a0_control, rel=1e-12)


def test_state_space_flutter_against_pk_on_the_goland_dlm(goland_dlm):
    """The servo analysis on the lifting-surface wing: the eigenvalues of the aeroelastic
    state matrix against U (the rational fit of the doublet lattice's Q(k)) against p-k on
    the same Q(k) (166.08 m/s). Roger, 4 lags (32 lag states): 166.35 m/s, 0.16 % (fit
    error 2.7 %); minimum state, 4 lags (4 lag states): 164.98 m/s, 0.66 % (fit error
    3.8 %). The bound: 0.5 % and 1 %."""
    r = goland_dlm.servo(speed_min=100, speed_max=250, points=61, gain_points=2)
    assert r.pk_flutter_speed == pytest.approx(166.08, rel=1e-4)
    assert r.rfa_flutter_error < 0.005
    assert r.open_loop_flutter_speed == pytest.approx(166.35, rel=1e-3)
    assert r.fit_error == pytest.approx(0.0267, abs=5e-4)
    ms = goland_dlm.servo(
        speed_min=100, speed_max=250, points=61, gain_points=2, approximation="minimum_state"
    )
    assert ms.lag_states == 4 and r.lag_states == 32
    assert ms.rfa_flutter_error < 0.01


def test_continuous_turbulence_on_the_lattice(goland_dlm):
    """Von Karman turbulence (L = 762 m, CS-25.341(b)'s 2,500 ft) at 100 m/s, per unit RMS
    gust (A-bar): the root bending moment by force summation and by the mode-displacement
    method agree within 2 % (seen 0.9 %); the torque less well with 3 torsion modes (seen
    5.6 %: the mode-displacement method converges slowly). The 3-D lattice carries less
    gust load than strip theory's Sears strips on the same modes (tip losses)."""
    r = goland_dlm.gust(speed=100.0)
    rms = r.rms
    assert rms["root_moment"] == pytest.approx(rms["root_moment_mode_displacement"], rel=0.02)
    assert rms["root_torque"] == pytest.approx(rms["root_torque_mode_displacement"], rel=0.1)
    assert r.a_bar["root_moment"] == pytest.approx(rms["root_moment"] / r.intensity)
    assert r.rms_root_moment == rms["root_moment"]
    assert r.zero_crossing_rates_hz["root_moment"] > 0
    strips = goland_dlm.wing.gust(speed=100.0)
    assert 0.5 < rms["root_moment"] / strips.rms["root_moment"] < 1.0


def test_discrete_gust_frequency_domain_against_state_space(goland_dlm):
    """The tuned 1-cosine search (CS-25.341(a), H = 30 to 350 ft) on the Goland DLM wing at
    100 m/s: the frequency domain (FFT through the transfer functions) and the Roger state
    space agree on every output row's peak within the fits' errors (seen 1.5 %, the gust
    forces' fit 15 %, Q's 2.7 %); the cantilever's critical H is the longest (no rigid-body
    relief); the summed root moment is within 2 % of the mode-displacement one."""
    r = discrete_gust(goland_dlm, speed=100.0, gradient_points=4)
    assert r.state_space_difference < 0.035  # seen 2.8 % over 8 H (the shortest H worst)
    assert r.state_space_difference < max(r.fit_error, r.gust_fit_error)
    assert r.critical_gradient_length == pytest.approx(350 * 0.3048)
    assert r.peak["root_moment"] == pytest.approx(r.peak["root_moment_mode_displacement"], rel=0.02)
    assert r.peak_root_moment == r.peak["root_moment"]
    assert 0 < r.share_above_table < 1e-3  # the gust's energy above k = 2: continuations
    # the design gust at the critical H: U_ref at the density's ISA altitude, TAS
    ratio = math.sqrt(1.225 / 1.02)
    assert r.design_gust_velocities[-1] == pytest.approx(r.reference_gust_velocity * ratio)
    assert max(r.gust_velocity) == pytest.approx(r.design_gust_velocities[-1], rel=1e-3)


@pytest.mark.parametrize("steps", [1, 2, 64, 65, 1000])
def test_block_output_peaks_are_the_step_by_step_recurrence(steps):
    """The lifted recurrence of the state-space gust peaks (blocks of 64 steps) against the
    recurrence taken one step at a time (its definition), on a random stable system with two
    outputs and three input histories: equal to round-off for any number of steps (one block,
    a block and one step, several blocks with a partial last one)."""
    rng = np.random.default_rng(3)
    n = 12
    q, _ = np.linalg.qr(rng.standard_normal((n, n)))
    phi = q @ np.diag(rng.uniform(0.5, 0.99, n)) @ q.T  # |eigenvalues| < 1
    g0, g1, c = rng.standard_normal(n), rng.standard_normal(n), rng.standard_normal((2, n))
    u = rng.standard_normal((3, steps + 5))
    expected = np.zeros((3, 2))
    x = np.zeros((3, n))
    for k in range(steps - 1):
        x = x @ phi.T + u[:, k, None] * g0 + (u[:, k + 1] - u[:, k])[:, None] * g1
        expected = np.maximum(expected, np.abs(x @ c.T))
    found = _output_peaks(phi, g0, g1, c, u, steps)
    assert found == pytest.approx(expected, rel=1e-12, abs=1e-300)
    assert steps > 1 or not found.any()


def test_discrete_gust_methods_converge_with_the_fit():
    """On the strip-theory Goland wing, with the state space's gust model (Sears & Sparks'
    Kussner form, fitted exactly) in the frequency domain too, the two methods differ by the
    Roger fit of Q alone: 0.15 % with 4 lags (fit 1.4 %), 0.015 % with 8 (fit 0.46 %)."""
    wing = dataclasses.replace(example_system("goland_wing"), air_density=1.02)
    four = discrete_gust(wing, speed=100.0, gradient_points=3, sears="kussner")
    eight = discrete_gust(
        wing, speed=100.0, gradient_points=3, sears="kussner",
        lag_roots=list(np.geomspace(0.02, 2.0, 8)),
    )  # fmt: skip
    assert four.gust_fit_error < 1e-12
    assert four.state_space_difference < 0.003
    assert eight.state_space_difference < 0.2 * four.state_space_difference


def test_cs25_design_gust_velocity():
    """CS-25.341(a)(4)-(5): U_ref 17.07 m/s EAS at sea level, 13.41 at 4,572 m, 6.36 at
    18,288 m, linear between; half at V_D; U_ds = U_ref F_g (H / 350 ft)^(1/6)."""
    assert reference_gust_velocity(0.0) == 17.07
    assert reference_gust_velocity(2286.0) == pytest.approx(0.5 * (17.07 + 13.41))
    assert reference_gust_velocity(18288.0) == 6.36
    assert reference_gust_velocity(20000.0) == 6.36
    assert reference_gust_velocity(0.0, "vd") == pytest.approx(8.535)
    h = np.array([30, 350]) * 0.3048
    assert design_gust_velocity(h, 17.07, 0.8) == pytest.approx(
        [17.07 * 0.8 * (30 / 350) ** (1 / 6), 17.07 * 0.8]
    )


def test_servo_loop_on_the_lattice_against_the_ideal_law():
    """The aileron's column in the servo loop: with a fast actuator (1e5 rad/s) the closed
    loop beta = g theta_tip flutters where p-k does on the folded forces Q_x + g Q_c s_theta
    (s_theta the tip-twist row), the test of tests/aero/test_servo.py on the lattice. The
    Goland wing with an aileron on 60-90 % span, 20 % chord, 2 + 2 modes, 6 x 10 boxes, g =
    -0.5: closed loop 162.13 m/s against the ideal law's p-k 161.68 m/s (0.27 %); open loop
    164.27 against 163.89 m/s (0.23 %)."""
    from aerovib.aero.aerodynamics import Aerodynamics, AeroelasticSystem
    from aerovib.aero.flutter import solve_flutter

    wing = dataclasses.replace(
        example_system("goland_wing"),
        air_density=1.02, modes=(2, 2), aileron_start=0.6, aileron_end=0.9, aileron_chord=0.2,
    )  # fmt: skip
    m = LiftingSurfaceWing(wing=wing, chordwise_panels=6, spanwise_panels=10)
    g = -0.5
    r = m.servo(
        speed_max=250, gains={"pitch": g}, actuator_frequency=1e5, gain_points=2, points=101
    )
    assert r.rfa_flutter_error < 0.01
    full = m.aerodynamics(control=True)
    n = m.wing.n
    theta = m.sensor(1.0)[1]

    def folded(k):
        q = full.matrix(k)
        return q[:, :, :n] + g * q[:, :, n:] * theta

    base = m.aeroelastic_system()
    ideal = AeroelasticSystem(
        mass=base.mass,
        stiffness=base.stiffness,
        aerodynamics=Aerodynamics(folded, None, "beta = g theta", base.aerodynamics.still_air()),
        semichord=base.semichord,
        air_density=base.air_density,
        scales=base.scales,
    )
    pk = solve_flutter(ideal, speeds=np.linspace(0, 250, 251))
    assert r.closed_loop_flutter_speed == pytest.approx(pk.flutter_speed, rel=0.01)
    assert r.closed_loop_flutter_speed != pytest.approx(r.open_loop_flutter_speed, rel=0.005)


def test_gust_phase_follows_the_boxes_position():
    """The gust reaches a box at x_j / U: the same wing moved aft by dx meets it dx / U later,
    G_moved(k) = G(k) e^{-i k dx / b} at every tabulated k (to round-off: the lattice and the
    modes are unchanged by the move). A swept planform's gust forces at k = 0 are its rigid
    unit angle of attack, as the straight wing's."""
    from aerovib.aero.planform import Planform

    wing = dataclasses.replace(example_system("goland_wing"), air_density=1.02, modes=(2, 2))
    k = [0.0, 0.2, 0.5, 1.0]

    def model(dx, sweep=0.0):
        seg = PlanformSegment(
            span=wing.semispan, root_chord=wing.chord, spanwise_panels=8, sweep=sweep
        )
        surface = Surface(segments=[seg], chordwise_panels=4, root_leading_edge=(dx, 0.0, 0.0))
        return LiftingSurfaceWing(
            wing=wing, planform=Planform(surfaces=[surface]), reduced_frequencies=k
        )

    dx = 0.7
    g0, g1 = model(0.0).gust_force(k), model(dx).gust_force(k)
    shift = np.exp(-1j * np.asarray(k) * dx / wing.reference_semichord)[:, None]
    assert g1 == pytest.approx(g0 * shift, rel=1e-9, abs=1e-9 * np.abs(g0).max())
    swept = model(0.0, math.radians(30))
    assert swept.gust_force([0.0])[0].real == pytest.approx(
        swept.static.forces_per_angle, rel=1e-10
    )
