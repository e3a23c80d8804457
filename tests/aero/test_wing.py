"""The cantilever wing against closed forms, exact solutions and the Goland wing.

References:
- Divergence of a uniform wing, q_D = pi^2 GJ / (4 e c a0 L^2): Hodges & Pierce, Introduction
  to Structural Dynamics and Aeroelasticity, 2nd ed. (2011), chapter 3 (the first torsion
  mode sin(pi y / 2L) is the exact divergence shape).
- Uncoupled frequencies: clamped-free beam omega_n = (beta_n L)^2 sqrt(EI / (m L^4)) (Blevins,
  Formulas for Natural Frequency and Mode Shape, Table 8-1) and fixed-free shaft
  omega_n = (2n - 1) pi / (2L) sqrt(GJ / I) (Rao, Mechanical Vibrations, section 8.4).
- Coupled bending-torsion frequencies of a uniform cantilever: the exact solution of
  EI w'''' = omega^2 (m w + S theta), GJ theta'' = -omega^2 (S w + I theta) with clamped-free
  ends (the frequency equation of Banerjee, J. Sound Vib. 129(3), 1989), here as the
  determinant of the 6 x 6 transfer matrix expm(A L).
- Aileron reversal of a uniform wing: GJ theta'' + q c [e a0 theta + (e c_lb + c c_mb) beta] = 0
  on the aileron's span, theta(0) = theta'(L) = 0 (H&P chapter 3), solved in closed form on
  each piece; reversal where the rolling moment int y (a0 theta + c_lb beta) c dy vanishes.
- The Goland wing: Goland, J. Appl. Mech. 12(4), A197-A208 (1945): flutter 445 ft/s
  (135.6 m/s) at 70.7 rad/s; Patil, Hodges & Cesnik, J. Aircraft 38(1), 2001: 137 m/s,
  70.7 rad/s; divergence 252 m/s. The published values carry about 1 % (strip theory,
  rounding), the tolerance used.
"""

import json
import math
import sys
from pathlib import Path

import numpy as np
import pytest
import scipy.integrate
import scipy.linalg
import scipy.optimize

from aerovib import ModelError, loads, run
from aerovib.aero import AeroelasticSystem, TypicalSection, Wing, solve_flutter
from aerovib.aero.aerodynamics import Aerodynamics
from aerovib.aero.flutter import flutter
from aerovib.aero.static import divergence, reversal
from aerovib.aero.theodorsen import FlapGeometry
from aerovib.cli import examples_dir

sys.path.insert(0, str(Path(__file__).parent))
from shipped import GOLAND

BETA_L = [1.8751040687119611, 4.694091132974175, 7.854757438237613, 10.995540734875467]


def closed_form_divergence(gj, e, c, a0, length):
    return math.pi**2 * gj / (4 * e * c * a0 * length**2)


@pytest.mark.parametrize(
    ("changes", "a0"),
    [({}, 2 * math.pi), ({"elastic_axis": 0.4, "lift_curve_slope": 5.5}, 5.5)],
)
def test_uniform_wing_divergence_closed_form(changes, a0):
    wing = Wing(**(GOLAND | changes))
    r = divergence(wing)
    e = (wing.elastic_axis - 0.25) * wing.chord
    q_d = closed_form_divergence(wing.torsional_stiffness, e, wing.chord, a0, wing.semispan)
    assert r.divergence_dynamic_pressure == pytest.approx(q_d, rel=1e-10)
    assert r.closed_form_dynamic_pressure == pytest.approx(q_d, rel=1e-14)
    assert r.divergence_speed == pytest.approx(math.sqrt(2 * q_d / 1.225), rel=1e-10)
    y = r.positions
    assert r.divergence_twist == pytest.approx(np.sin(math.pi * y / (2 * wing.semispan)), abs=1e-9)
    # lift effectiveness 1 / (1 - q / q_D) holds for the first-mode shape only; it grows
    below = r.dynamic_pressures < 0.9 * q_d
    assert np.all(np.diff(r.lift_effectiveness[below]) > 0) and r.lift_effectiveness[0] == 1


def test_goland_divergence_speed():
    # Patil et al. (2001): 252 m/s
    r = divergence(Wing(**GOLAND))
    assert r.divergence_speed == pytest.approx(252.0, rel=2e-3)


def test_uncoupled_frequencies_are_the_beam_and_shaft_closed_forms():
    wing = Wing(**(GOLAND | {"center_of_gravity": 0.33}), modes=(4, 3))
    w = wing.properties().natural_frequencies_rad_s
    bending = [b**2 * math.sqrt(9.77e6 / (35.71 * 6.096**4)) for b in BETA_L]
    torsion = [(2 * j - 1) * math.pi / (2 * 6.096) * math.sqrt(0.987e6 / 8.64) for j in (1, 2, 3)]
    assert w == pytest.approx(sorted(bending + torsion), rel=1e-10)
    p = wing.properties()
    assert p.uncoupled_bending_frequency_rad_s == pytest.approx(bending[0], rel=1e-12)
    assert p.uncoupled_torsion_frequency_rad_s == pytest.approx(torsion[0], rel=1e-12)


def exact_coupled_frequencies(estimates, length, m, s, i, ei, gj):
    """Roots of the clamped-free frequency determinant of the coupled equations (module doc)."""

    def det(w):
        a = np.zeros((6, 6))
        a[0, 1] = a[1, 2] = a[2, 3] = a[4, 5] = 1
        a[3, 0], a[3, 4] = w * w * m / ei, w * w * s / ei
        a[5, 0], a[5, 4] = -w * w * s / gj, -w * w * i / gj
        e = scipy.linalg.expm(a * length)
        return np.linalg.det(e[np.ix_([2, 3, 5], [2, 3, 5])])

    roots = []
    for w0 in estimates:
        grid = np.linspace(0.98 * w0, w0 * (1 + 1e-9), 80)  # Ritz is an upper bound
        d = np.array([det(x) for x in grid])
        j = np.flatnonzero(np.sign(d[1:]) != np.sign(d[:-1]))[-1]
        roots.append(scipy.optimize.brentq(det, grid[j], grid[j + 1], xtol=1e-13, rtol=1e-15))
    return np.array(roots)


def test_coupled_frequencies_converge_to_the_exact_solution():
    s = 35.71 * 0.1 * 1.8288
    ritz = Wing(**GOLAND, modes=(12, 12)).properties().natural_frequencies_rad_s[:3]
    exact = exact_coupled_frequencies(ritz, 6.096, 35.71, s, 8.64, 9.77e6, 0.987e6)
    assert ritz == pytest.approx(exact, rel=1e-7)
    assert np.all(ritz >= exact * (1 - 1e-12))  # Rayleigh-Ritz: from above
    coarse = Wing(**GOLAND).properties().natural_frequencies_rad_s[:3]
    assert coarse == pytest.approx(exact, rel=2e-5)
    # the Goland wing's exact 7.6637, 15.2315, 38.7916 Hz
    assert exact / (2 * math.pi) == pytest.approx([7.6637, 15.2315, 38.7916], abs=1e-4)


def single_mode_integrals(length):
    """A = int phi^2, B = int psi^2, C = int phi psi, and the stiffness integrals, by quad."""
    from aerovib.aero.wing_structure import bending_shapes, torsion_shapes

    y = np.linspace(0, length, 20001)
    phi, phi2 = bending_shapes(1, length, y)
    psi, psi1 = torsion_shapes(1, length, y)
    integrate = scipy.integrate.simpson
    return (
        integrate(phi[:, 0] ** 2, x=y),
        integrate(psi[:, 0] ** 2, x=y),
        integrate(phi[:, 0] * psi[:, 0], x=y),
        integrate(phi2[:, 0] ** 2, x=y),
        integrate(psi1[:, 0] ** 2, x=y),
    )


def test_single_mode_wing_is_the_typical_section_weighted_by_the_mode_integrals():
    # one bending + one torsion mode: each strip is the typical section with the same m, S,
    # I, a, b; the wing's matrices are the section's weighted elementwise by
    # G = [[int phi^2, int phi psi], [int phi psi, int psi^2]], and K = diag(EI int phi''^2,
    # GJ int psi'^2). The flutter speeds of the two models agree.
    wing = Wing(**GOLAND, modes=(1, 1))
    L = GOLAND["semispan"]
    big_a, big_b, big_c, kb, kt = single_mode_integrals(L)
    b = GOLAND["chord"] / 2
    m = GOLAND["mass_per_length"]
    s = m * 0.1 * GOLAND["chord"]
    section = TypicalSection(
        semichord=b,
        a=2 * 0.33 - 1,
        mass=m,
        static_moment=s,
        inertia=8.64,
        plunge_stiffness=9.77e6 * kb / big_a,
        pitch_stiffness=0.987e6 * kt / big_b,
    )
    g = np.array([[big_a, big_c], [big_c, big_b]])
    assert wing.mass_matrix == pytest.approx(g * section.mass_matrix, rel=1e-9)
    assert wing.stiffness_matrix == pytest.approx(
        np.diag([big_a, big_b]) * section.stiffness_matrix, rel=1e-9
    )
    k = np.array([0.0, 0.05, 0.4675, 2.0])
    q_wing = wing.aerodynamics()(k)
    q_section = section.aerodynamics()(k)
    assert q_wing == pytest.approx(g * q_section, rel=1e-9, abs=1e-12)
    sec = section.aeroelastic_system()
    weighted = AeroelasticSystem(
        mass=g * sec.mass,
        stiffness=np.diag([big_a, big_b]) * sec.stiffness,
        aerodynamics=Aerodynamics(lambda kk: g * sec.aerodynamics(kk), None, "weighted"),
        semichord=b,
        air_density=1.225,
        scales=sec.scales,
    )
    speeds = np.linspace(0, 200, 201)
    reference = solve_flutter(weighted, speeds=speeds)
    result = flutter(wing, speed_max=200, convergence=False)
    # the model's own sweep (flutter_speed itself is refined on more modes)
    assert result.modal_flutter_speed == pytest.approx(reference.flutter_speed, rel=1e-8)
    crossing = next(c for c in result.crossings if c["type"] == "flutter")
    assert crossing["frequency_rad_s"] == pytest.approx(reference.flutter_frequency_rad_s, rel=1e-8)


@pytest.fixture(scope="module")
def goland_example(shipped_example):
    return [a.result for a in shipped_example("goland_wing").analyses]


def test_goland_wing_flutter_against_published_values(goland_example):
    r, _ = goland_example  # p-k, 4 bending + 3 torsion modes
    assert r.flutter_speed == pytest.approx(137.0, rel=0.01)  # Patil et al.
    assert r.flutter_speed == pytest.approx(445 * 0.3048, rel=0.015)  # Goland
    assert r.flutter_frequency_rad_s == pytest.approx(70.7, rel=0.015)
    assert r.flutter_mode_name == "torsion 1"
    # converged in the modes: 3+3 and 4+3 agree to 1e-6, 1+1 is within 0.2 %
    speeds = {(c["bending_modes"], c["torsion_modes"]): c["flutter_speed"] for c in r.convergence}
    assert speeds[(1, 1)] == pytest.approx(r.modal_flutter_speed, rel=2e-3)
    assert speeds[(3, 3)] == pytest.approx(r.modal_flutter_speed, rel=1e-6)
    assert speeds[(4, 3)] == r.modal_flutter_speed
    assert r.convergence_change < 1e-6
    # refined on 8+6 and 16+12 modes to the accuracy asked (1e-6): 136.950431 m/s
    assert [(c["bending_modes"], c["torsion_modes"]) for c in r.refinement] == [
        (4, 3),
        (8, 6),
        (16, 12),
    ]
    assert r.accuracy_met and r.flutter_speed_error_estimate < 1e-6 * r.flutter_speed
    # the flutter mode along the span, normalized
    w, t = np.asarray(r.flutter_deflection), np.asarray(r.flutter_twist)
    assert max(np.abs(w).max() / r.semichord, np.abs(t).max()) == pytest.approx(1.0, rel=1e-12)
    assert abs(w[0]) < 1e-12 and abs(t[0]) < 1e-12  # clamped root
    # the k method finds the same point (g = 0 there)
    k = flutter(Wing(**GOLAND), method="k", speed_max=200, convergence=False)
    assert k.flutter_speed == pytest.approx(r.flutter_speed, rel=1e-6)
    assert k.flutter_frequency_rad_s == pytest.approx(r.flutter_frequency_rad_s, rel=1e-6)


def aileron_reversal_exact(y1, y2, chord_fraction):
    """q_R of the uniform Goland wing with a rigid aileron on y1 < y < y2 (module doc)."""
    L, c, gj, a0 = GOLAND["semispan"], GOLAND["chord"], GOLAND["torsional_stiffness"], 2 * math.pi
    x_ea = GOLAND["elastic_axis"]
    e = (x_ea - 0.25) * c
    flap = FlapGeometry(1 - 2 * chord_fraction, 2 * x_ea - 1)
    clb, cmb = flap.cl_beta, flap.cm_beta
    xg, wg = np.polynomial.legendre.leggauss(30)

    def integral(f, lo, hi):
        return (hi - lo) / 2 * np.sum(wg * f((hi - lo) / 2 * (xg + 1) + lo))

    def roll(q):
        lam = math.sqrt(q * c * e * a0 / gj)
        force = q * c * (e * clb + c * cmb) / gj  # theta'' + lam^2 theta = -force on [y1, y2]

        def particular(y):
            y = np.asarray(y)
            inside = np.cos(lam * (y - np.minimum(y, y2))) - np.cos(lam * (y - y1))
            return np.where(y > y1, -force / lam**2 * inside, 0.0)

        slope = -force / lam * (math.sin(lam * (L - y1)) - math.sin(lam * (L - y2)))
        amp = -slope / (lam * math.cos(lam * L))  # theta'(L) = 0

        def twist(y):
            return amp * np.sin(lam * y) + particular(y)

        pieces = [(0, y1), (y1, y2), (y2, L)]
        total = sum(integral(lambda y: y * twist(y), lo, hi) for lo, hi in pieces if hi > lo)
        return a0 * total + clb * (y2**2 - y1**2) / 2

    q = np.linspace(100, 38000, 200)
    v = np.array([roll(x) for x in q])
    j = np.flatnonzero(np.sign(v[1:]) != np.sign(v[:-1]))[0]
    return scipy.optimize.brentq(roll, q[j], q[j + 1], xtol=1e-9, rtol=1e-14)


@pytest.mark.parametrize(("start", "end"), [(0.0, 1.0), (0.6, 0.9)])
def test_aileron_reversal_against_the_exact_solution(start, end):
    exact = aileron_reversal_exact(start * 6.096, end * 6.096, 0.2)
    wing = Wing(**GOLAND, modes=(1, 24), aileron_start=start, aileron_end=end, aileron_chord=0.2)
    r = reversal(wing)
    assert r.reversal_dynamic_pressure == pytest.approx(exact, rel=1e-7)
    # the effectiveness falls from 1 through 0 at q_R
    assert r.aileron_effectiveness[0] == 1.0
    q = r.dynamic_pressures
    assert np.interp(exact, q, r.aileron_effectiveness) == pytest.approx(0.0, abs=2e-3)
    assert r.divergence_dynamic_pressure == pytest.approx(38982.05, rel=1e-6)


def test_reversal_example_and_its_closed_form():
    rev = run(examples_dir() / "wing_aileron_reversal.toml").analyses[0].result
    assert rev.reversal_dynamic_pressure == pytest.approx(16914.2, abs=0.05)
    assert rev.reversal_speed == pytest.approx(166.18, abs=0.005)
    assert rev.divergence_speed == pytest.approx(252.28, abs=0.005)


def test_goland_example(goland_example):
    pk, div = goland_example
    assert pk.flutter_speed == pytest.approx(136.95, abs=0.005)
    assert pk.flutter_frequency_rad_s == pytest.approx(70.02, abs=0.005)
    assert pk.reduced_frequency == pytest.approx(0.4675, abs=5e-5)
    assert [round(c["flutter_speed"], 2) for c in pk.convergence] == [
        136.81,
        136.95,
        136.95,
        136.95,
    ]
    assert div.divergence_dynamic_pressure == pytest.approx(38982, abs=0.5)
    assert div.divergence_speed == pytest.approx(252.28, abs=0.005)


def test_lift_curve_slope_and_tip_loss():
    base = Wing(**GOLAND)
    half = Wing(**GOLAND, lift_curve_slope=math.pi)
    assert half.divergence_dynamic_pressure() == pytest.approx(
        2 * base.divergence_dynamic_pressure(), rel=1e-12
    )
    tip = Wing(**GOLAND, tip_loss=True)
    s = tip.strips
    # int_0^L sqrt(1 - (y/L)^2) dy = pi L / 4
    assert s.weight @ s.lift_scale == pytest.approx(math.pi * 6.096 / 4, rel=1e-10)
    assert tip.divergence_dynamic_pressure() > base.divergence_dynamic_pressure()
    assert tip.closed_form_divergence() is None


def test_stations_equal_to_the_uniform_wing_give_the_same_model():
    uniform = Wing(**GOLAND)
    rows = {k: v for k, v in GOLAND.items() if k != "semispan"}
    stations = {k: [v, v, v] for k, v in rows.items()} | {"position": [0, 0.3, 1]}
    wing = Wing(semispan=6.096, stations=stations)
    step = {"interpolation": "step", "position": [0, 0.3, 0.6]}
    for other in (wing, Wing(semispan=6.096, stations=stations | step)):
        # (the quadrature panels differ: the orthogonal terms vanish to round-off only)
        for name in ("mass_matrix", "stiffness_matrix"):
            ref = getattr(uniform, name)
            assert getattr(other, name) == pytest.approx(ref, rel=1e-12, abs=1e-12 * ref.max())
        a0 = uniform.steady()["a0"]
        assert other.steady()["a0"] == pytest.approx(a0, rel=1e-12, abs=1e-12 * abs(a0).max())


def test_model_file_round_trip_and_figures():
    text = """
[model]
title = "wing"
[system]
kind = "wing"
semispan = "20 ft"
chord = "6 ft"
mass_per_length = "35.71 kg/m"
inertia_per_length_cg = "7.4645 kg*m"
bending_stiffness = "9.77e6 N*m^2"
torsional_stiffness = "0.987e6 N*m^2"
elastic_axis = 0.33
center_of_gravity = 0.43
modes = [2, 2]
aileron_start = 0.5
aileron_end = 1.0
aileron_chord = 0.25
[[analysis]]
kind = "flutter"
speed_max = "200 m/s"
points = 41
[[analysis]]
kind = "divergence"
[[analysis]]
kind = "reversal"
"""
    r = run(loads(text))
    doc = json.loads(json.dumps(r.to_dict()))
    props = doc["system"]["properties"]
    # I_EA = I_cg + m d^2 = 7.4645 + 35.71 (0.1 x 1.8288)^2 = 8.6588 kg m
    assert props["natural_frequencies_rad_s"][0] == pytest.approx(48.15, rel=2e-3)
    assert len(props["mode_shapes"]) == 4 and len(props["mode_shapes"][0]) == 2
    flutter = doc["analyses"][0]["results"]
    assert flutter["flutter_speed"] == pytest.approx(137.0, rel=0.01)
    assert len(flutter["convergence"]) == 2
    import matplotlib

    matplotlib.use("Agg")
    for result in [r.properties, *(a.result for a in r.analyses)]:
        for plot in result.figures().values():
            assert plot(None) is not None


def test_wing_methods_are_the_analyses():
    wing = Wing(**GOLAND, modes=(2, 2), aileron_start=0.6, aileron_end=0.9, aileron_chord=0.2)
    assert wing.divergence().divergence_speed == divergence(wing).divergence_speed
    assert wing.reversal().reversal_speed == reversal(wing).reversal_speed
    a = wing.flutter(speed_max=200, convergence=False).flutter_speed
    assert a == flutter(wing, speed_max=200, convergence=False).flutter_speed


@pytest.mark.parametrize(
    ("changes", "key", "message"),
    [
        ({"chord": None}, "chord", "is required"),
        ({"inertia_per_length_cg": 7.0}, "inertia_per_length_cg", "not both"),
        ({"inertia_per_length": None}, "inertia_per_length", "is required"),
        ({"inertia_per_length": 1.0}, "inertia_per_length", "must exceed m d^2"),
        ({"aileron_start": 0.5}, "aileron_end", "is required with the other aileron keys"),
        (
            {"aileron_start": 0.5, "aileron_end": 0.4, "aileron_chord": 0.2},
            "aileron_end",
            "must exceed aileron_start",
        ),
        ({"elastic_axis": 1.5}, "elastic_axis", "at most 1"),
        ({"bending_stiffness": "9 kg"}, "bending_stiffness", "N m^2"),
        (
            {"stations": {"position": [0, 1], "chord": [1.0, 2.0, 3.0]}},
            "stations.chord",
            "one value per station",
        ),
        ({"stations": {"position": [0, 0.5]}}, "stations.position", "must end at 1"),
        ({"stations": {"position": [0, 1], "chord": [1, 1]}}, "chord", "not both"),
        ({"modes": [0, 3]}, "modes", "1 to 40 each"),
    ],
)
def test_bad_input_names_the_key_and_the_rule(changes, key, message):
    values = {k: v for k, v in (GOLAND | changes).items() if v is not None}
    with pytest.raises(ModelError) as error:
        Wing(**values)
    text = str(error.value)
    assert key in text and message in text
    assert len(text.splitlines()) == 1


def test_analysis_errors():
    wing = Wing(**GOLAND, damping_ratio=0.01)
    with pytest.raises(ModelError, match="aileron_start: is required for the reversal"):
        reversal(wing)
    with pytest.raises(ModelError, match="method: 'k' takes no structural damping_ratio"):
        flutter(wing, method="k")
    with pytest.raises(ModelError, match="method: 'p' needs aerodynamics"):
        flutter(wing, method="p")
    with pytest.raises(ModelError, match="speed_max: must exceed speed_min"):
        flutter(wing, speed_min=100, speed_max=50)


def test_many_modes_track_by_the_hungarian_method():
    # beyond 7 modes the flutter solver assigns roots by the Hungarian method instead of
    # enumerating permutations: both maximize the summed MAC
    from aerovib.aero.sweeps import _assign, _injective_maps

    rng = np.random.default_rng(3)
    for n, c in ((3, 3), (4, 6), (5, 5)):
        mac = rng.random((20, n, c))
        valid = rng.random((20, c)) > 0.2
        valid[:, :n] = True
        by_enumeration = _assign(mac, _injective_maps(c, n), valid)
        by_hungarian = _assign(mac, None, valid)
        assert np.array_equal(by_enumeration, by_hungarian)
    assert _injective_maps(8, 8) is None
    r = flutter(Wing(**GOLAND, modes=(4, 4)), speed_max=200, convergence=False)
    assert r.flutter_speed == pytest.approx(136.9504, abs=5e-4)


@pytest.mark.parametrize("semispan", [6.096, "20 ft"])  # the same length, round-off apart
def test_a_heavily_damped_root_without_a_p_k_match_is_aperiodic(semispan):
    # At 170 m/s the first root of this wing is so damped (zeta ~ 0.85) that
    # f(k) = |Im s(k)| b / U - k stays below zero for every k (its maximum, about -2e-4 near
    # k = 0.17, only grazes zero): the p-k equation has no oscillatory solution there. The
    # fixed-point iteration crawls through that bottleneck; the bracketing search must report
    # the root as aperiodic instead of a convergence failure, whatever the round-off.
    from aerovib.aero.sweeps import _eig_candidates, _pk_state

    wing = Wing(
        **(GOLAND | {"semispan": semispan, "inertia_per_length": None}),
        inertia_per_length_cg=7.4645,
        modes=(2, 2),
        aileron_start=0.5,
        aileron_end=1.0,
        aileron_chord=0.25,
    )
    r = flutter(wing, speed_max=200, points=41)  # warnings are errors here
    assert r.unconverged_points == 0
    # a regression value: this code's own p-k crossing on the 2+2 modes (commit 9284b3a), no
    # independent reference; it pins that the bracketing search lands on the same root
    assert r.modal_flutter_speed == pytest.approx(136.80739223, rel=1e-9)  # 2+2 modes
    i = int(np.argmin(np.abs(r.speeds - 170.0)))
    assert np.asarray(r.frequencies_rad_s)[0, i] == 0.0  # aperiodic
    # independently: f(k) < 0 for the heavily damped root
    aero = wing.aeroelastic_system()
    k = np.linspace(0.12, 0.24, 200)  # where f has its maximum; the root's Im s < 45 rad/s
    u = np.full(k.size, 170.0)
    lam, _, mask = _eig_candidates(_pk_state(aero, u, k), aero.coordinate_scales)
    lam = np.where(mask & (lam.imag > 0) & (lam.imag < 45), lam, np.inf)
    root = lam[np.arange(k.size), np.argmin(lam.real, axis=1)]
    f = root.imag * aero.semichord / u - k
    assert np.all(f < 0) and f.max() > -1e-3  # it grazes zero, never crosses


def tip_loss_divergence_exact():
    """q_D of the uniform Goland wing with tip loss: the lift scaled by s = sqrt(1 - xi^2),
    so that the steady torsion equation (H&P chapter 3) is GJ theta'' + q e c a0 s theta = 0,
    theta(0) = 0, theta'(L) = 0; in xi = y / L, theta'' + lambda s(xi) theta = 0 with
    lambda = q e c a0 L^2 / GJ (pi^2 / 4 without tip loss). Shooting: theta'(0) = 1,
    theta'(1) = 0 by Brent's method on lambda, each solve by DOP853 at rtol 1e-13."""
    import scipy.integrate
    import scipy.optimize

    def tip_slope(lam):
        sol = scipy.integrate.solve_ivp(
            lambda x, z: [z[1], -lam * math.sqrt(max(1 - x * x, 0.0)) * z[0]],
            (0.0, 1.0),
            [0.0, 1.0],
            method="DOP853",
            rtol=1e-13,
            atol=1e-15,
        )
        return sol.y[1, -1]

    lam = scipy.optimize.brentq(tip_slope, 3.0, 4.5, xtol=1e-15, rtol=1e-15)
    c, L, gj = GOLAND["chord"], GOLAND["semispan"], GOLAND["torsional_stiffness"]
    e = (GOLAND["elastic_axis"] - 0.25) * c
    return lam * gj / (e * c * 2 * math.pi * L**2)


@pytest.mark.parametrize("structure", ["assumed_modes", "finite_elements"])
def test_tip_loss_divergence_is_refined_to_its_accuracy(structure):
    # the default 4+3 assumed modes gave 59884.89 Pa, 1.5e-4 above the exact 59875.958 Pa,
    # and said nothing; now the static model is refined until the Richardson estimate is
    # within the accuracy asked, and the estimate bounds the true error
    exact = tip_loss_divergence_exact()
    assert exact == pytest.approx(59875.958, abs=2e-3)
    r = divergence(Wing(**GOLAND, tip_loss=True, structure=structure))
    error = abs(r.divergence_dynamic_pressure - exact)
    assert error <= r.divergence_dynamic_pressure_error_estimate
    assert r.accuracy_met and r.divergence_dynamic_pressure_error_estimate <= 1e-6 * exact
    speed = math.sqrt(2 * exact / 1.225)
    assert abs(r.divergence_speed - speed) <= r.divergence_speed_error_estimate
    if structure == "assumed_modes":
        assert r.model_divergence_dynamic_pressure == pytest.approx(59884.89, abs=0.01)
        assert [c["torsion_modes"] for c in r.refinement] == [3, 6, 12, 24]
    tight = divergence(Wing(**GOLAND, tip_loss=True, structure=structure), accuracy=1e-9)
    assert abs(tight.divergence_dynamic_pressure - exact) <= max(
        tight.divergence_dynamic_pressure_error_estimate, 1e-12 * exact
    )
