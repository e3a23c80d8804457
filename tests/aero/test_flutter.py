"""The flutter solver (p, k, p-k) against closed forms, published cases and each other.

References:
- Hodges & Pierce, Introduction to Structural Dynamics and Aeroelasticity, 2nd ed. (2011),
  chapter 5: the typical section a = -1/5, e = -1/10 (x_theta = 1/10), mu = 20, r^2 = 6/25,
  sigma = 2/5. Steady aerodynamics: the characteristic equation is a
  quadratic in p^2, A P^2 + B P + C = 0 with A = r^2 - x^2, B = r^2 (1 + sigma^2) - W (1/2 +
  a + x), C = sigma^2 (r^2 - W (1/2 + a)), W = 2 V^2 / mu: flutter where B^2 = 4 A C (two
  frequencies merge), divergence where C = 0. Their p-k result with Theodorsen's
  aerodynamics: U_F / (b omega_theta) ~ 2.17 (read from their V-g figure).
- Lee, Price & Wong, Nonlinear aeroelastic analysis of airfoils: bifurcation and chaos,
  Progress in Aerospace Sciences 35 (1999) 205-334: a = -1/2, x_alpha = 1/4, r_alpha^2 =
  1/4, mu = 100, omega-bar = 0.2, Wagner function by R.T. Jones's approximation: linear
  flutter speed U* = U / (b omega_alpha) = 6.2851.
"""

import json
import math
import warnings

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from shipped import GOLAND

from aerovib import ModelError, loads, run
from aerovib.aero import (
    Aerodynamics,
    AeroelasticSystem,
    FlutterConvergenceWarning,
    TypicalSection,
    pk_sweep,
    solve_flutter,
)
from aerovib.aero.flutter import flutter

HP = {
    "semichord": 1,
    "a": -0.2,
    "x_theta": 0.1,
    "mu": 20,
    "r2": 0.24,
    "sigma": 0.4,
    "omega_theta": 1,
}
HUMP = {
    "semichord": 1,
    "a": -0.25,
    "x_theta": 0.236,
    "mu": 40,
    "r2": 0.311,
    "sigma": 0.295,
    "omega_theta": 1,
    "flap_hinge": 0.481,
}


def hump_section():
    m = 40 * math.pi * 1.225
    return TypicalSection(
        **HUMP,
        flap_inertia=m * 0.0196,
        flap_static_moment=m * 0.0061,
        flap_stiffness=m * 0.0196 * 0.958**2,
    )


def steady_flutter_ratio(a, x, mu, r2, sigma):
    """U_F / (b omega_theta) from the discriminant of the quadratic in p^2 (None: no root)."""
    big_a, e0, e1, s2 = r2 - x * x, 0.5 + a, 0.5 + a + x, sigma * sigma
    coeffs = [
        e1 * e1,
        4 * big_a * s2 * e0 - 2 * r2 * (1 + s2) * e1,
        r2 * r2 * (1 + s2) ** 2 - 4 * big_a * s2 * r2,
    ]
    roots = [w.real for w in np.roots(coeffs) if abs(w.imag) < 1e-12 and w.real > 0]
    roots = [w for w in sorted(roots) if r2 * (1 + s2) - w * e1 > 0]
    return math.sqrt(mu * roots[0] / 2) if roots else None


def test_steady_p_method_closed_form_hodges_pierce():
    r = flutter(TypicalSection(**HP), method="p", aerodynamics="steady", speed_max=3)
    expected = steady_flutter_ratio(-0.2, 0.1, 20, 0.24, 0.4)
    assert expected == pytest.approx(1.8425, abs=5e-5)
    assert r.flutter_speed_ratio == pytest.approx(expected, rel=1e-6)
    assert r.divergence_speed_ratio == pytest.approx(math.sqrt(20 * 0.24 / 0.6), rel=1e-9)
    assert r.flutter_mode_name == "pitch"
    types = [(c["type"], c["direction"]) for c in r.crossings]
    assert types == [("flutter", "unstable"), ("divergence", "unstable")]


@settings(max_examples=20, deadline=None)
@given(
    a=st.floats(-0.4, 0.2),
    x=st.floats(0.02, 0.3),
    mu=st.floats(5, 100),
    r2=st.floats(0.1, 0.5),
    sigma=st.floats(0.1, 0.8),
)
def test_steady_p_method_closed_form_everywhere(a, x, mu, r2, sigma):
    assume(r2 > x * x + 0.02)
    v_f = steady_flutter_ratio(a, x, mu, r2, sigma)
    v_d = math.sqrt(mu * r2 / (1 + 2 * a))
    assume(v_f is not None and v_f < 0.95 * v_d)
    s = TypicalSection(semichord=0.5, a=a, x_theta=x, mu=mu, r2=r2, sigma=sigma, omega_theta=20)
    r = flutter(s, method="p", aerodynamics="steady", speed_max=1.3 * v_f * 10, points=60)
    assert r.flutter_speed_ratio == pytest.approx(v_f, rel=1e-6)
    assert r.flutter_speed == pytest.approx(v_f * 10, rel=1e-6)


@pytest.mark.parametrize(
    ("aerodynamics", "methods"), [("steady", ["pk"]), ("quasi_steady", ["k", "pk"])]
)
def test_p_k_and_k_agree_at_the_flutter_point(aerodynamics, methods):
    # at g = 0 all three solve the same harmonic problem (k needs forces that depend on k)
    s = TypicalSection(**HP)
    out = {
        m: flutter(s, method=m, aerodynamics=aerodynamics, speed_max=3.2) for m in ["p", *methods]
    }
    for m in methods:
        assert out[m].flutter_speed == pytest.approx(out["p"].flutter_speed, rel=1e-6)
        assert out[m].flutter_frequency_rad_s == pytest.approx(
            out["p"].flutter_frequency_rad_s, rel=1e-6
        )


def test_k_and_p_k_agree_with_theodorsen():
    s = TypicalSection(**HP)
    pk = flutter(s, speed_max=3.2, tolerance=1e-12)
    k = flutter(s, method="k", speed_max=3.2, points=150)
    assert k.flutter_speed == pytest.approx(pk.flutter_speed, rel=1e-6)
    assert k.flutter_frequency_rad_s == pytest.approx(pk.flutter_frequency_rad_s, rel=1e-6)
    assert k.reduced_frequency == pytest.approx(pk.reduced_frequency, rel=1e-6)
    assert pk.flutter_mode_name == k.flutter_mode_name == "pitch"


def test_hodges_pierce_p_k_flutter_speed():
    # H&P ch. 5: U_F / (b omega_theta) ~ 2.17, omega_F / omega_theta ~ 0.65 (from their figure).
    # Exact Theodorsen gives 2.1839 here; R.T. Jones's approximation 2.1704.
    exact = flutter(TypicalSection(**HP), speed_max=3.2)
    jones = flutter(TypicalSection(**HP), speed_max=3.2, theodorsen_function="rt_jones")
    assert exact.flutter_speed_ratio == pytest.approx(2.17, rel=0.01)
    assert jones.flutter_speed_ratio == pytest.approx(2.17, abs=0.005)
    assert exact.flutter_frequency_ratio == pytest.approx(0.65, abs=0.005)
    assert exact.divergence_speed_ratio == pytest.approx(math.sqrt(8), rel=1e-9)


def test_lee_price_wong_linear_flutter_speed():
    # Lee, Price & Wong (1999): U* = 6.2851 with R.T. Jones's Wagner approximation
    s = TypicalSection(semichord=1, a=-0.5, x_theta=0.25, mu=100, r2=0.25, sigma=0.2, omega_theta=1)
    r = flutter(s, speed_max=8, theodorsen_function="rt_jones")
    assert r.flutter_speed_ratio == pytest.approx(6.2851, abs=5e-5)
    assert r.divergence_speed is None  # a = -1/2: the elastic axis at the aerodynamic centre


def test_hump_mode_and_several_crossings():
    s = hump_section()
    pk = flutter(s, speed_max=6, points=241)
    k = flutter(s, method="k", speed_max=6, points=241)
    assert pk.mode_names == ["plunge", "flap", "pitch"]
    onsets = [(c["direction"], c["mode_name"]) for c in pk.crossings if c["type"] == "flutter"]
    assert onsets == [("unstable", "pitch"), ("stable", "pitch"), ("unstable", "flap")]
    assert pk.hump_modes == [2]
    assert pk.flutter_mode_name == "pitch"
    assert [c["type"] for c in pk.crossings][-1] == "divergence"
    # the hump is mild: max g a little above zero, between the two crossings
    pitch = np.asarray(pk.damping)[2]
    assert 0 < pitch.max() < 0.05
    for a, b in zip(pk.crossings, k.crossings, strict=True):
        assert (a["type"], a["direction"], a["mode"]) == (b["type"], b["direction"], b["mode"])
        assert a["speed"] == pytest.approx(b["speed"], rel=1e-6)
        assert a["frequency_rad_s"] == pytest.approx(b["frequency_rad_s"], rel=1e-6)


def test_modes_are_tracked_through_a_frequency_crossing():
    # a = -0.3, x_theta = 0, steady: the equations are triangular, so the roots are exactly
    # omega_h and omega_theta sqrt(1 - q/q_D): the pitch branch crosses below the plunge one
    s = TypicalSection(semichord=1, a=-0.3, x_theta=0.0, mu=20, r2=0.25, sigma=0.5, omega_theta=1)
    r = flutter(s, method="p", aerodynamics="steady", speed_max=2.9, points=300)
    q_d = 0.5 * 1.225 * (20 * 0.25 / 0.4)
    pitch = np.sqrt(1 - 0.5 * 1.225 * np.asarray(r.speeds) ** 2 / q_d)
    freqs = np.asarray(r.frequencies_rad_s)
    np.testing.assert_allclose(freqs[1], pitch, rtol=1e-9)
    np.testing.assert_allclose(freqs[0], 0.5, rtol=1e-9)
    assert r.flutter_speed is None and r.crossings == []  # no flutter is a result


def test_vectorized_sweep_equals_continuation():
    system = TypicalSection(**HP).aeroelastic_system()
    speeds = np.linspace(0, 3.5, 300)
    fast = pk_sweep(system, speeds)
    slow = pk_sweep(system, speeds, vectorized=False)
    np.testing.assert_allclose(fast.roots, slow.roots, rtol=0, atol=1e-8)
    assert fast.converged.all()


@pytest.mark.parametrize("speed", [0.0, 1.3, 2.9, 4.4])
def test_a_p_k_root_is_the_same_solved_alone(speed):
    # the crossings are refined on their own mode only (aerovib.aero.crossings): that is
    # exact because each root iterates on its own k and keeps its own shape; the hump
    # section's three modes, from the still-air roots, at speeds up to past its flutter
    from aerovib.aero.sweeps import _pk_from

    system = hump_section().aeroelastic_system()
    s0, v0 = 1j * system.still_air_modes()[0], system._reference_shapes()
    every = _pk_from(system, speed, s0, v0, 1e-10, 100, True)
    for j in range(system.n):
        alone = _pk_from(system, speed, s0[j : j + 1], v0[j : j + 1], 1e-10, 100, True)
        for all_modes, one in zip(every, alone, strict=True):
            np.testing.assert_array_equal(one[0], all_modes[j])  # to the bit


def test_any_coordinates_give_the_same_flutter():
    # x = T y: M' = T^T M T, K' = T^T K T, Q' = T^T Q T (a wing in modal coordinates, say)
    s = TypicalSection(**HP)
    base = s.aeroelastic_system()
    t = np.array([[0.3, 1.2], [-0.7, 0.4]])
    q = base.aerodynamics
    other = AeroelasticSystem(
        mass=t.T @ base.mass @ t,
        stiffness=t.T @ base.stiffness @ t,
        aerodynamics=Aerodynamics(lambda k: t.T @ q(k) @ t, label="Theodorsen"),
        semichord=1.0,
        air_density=1.225,
        reference_frequency=1.0,
    )
    speeds = np.linspace(0, 3.2, 161)
    a = solve_flutter(base, speeds=speeds)
    b = solve_flutter(other, speeds=speeds)
    assert b.flutter_speed == pytest.approx(a.flutter_speed, rel=1e-8)
    assert b.divergence_speed == pytest.approx(a.divergence_speed, rel=1e-9)
    assert b.mode_names == ["mode 1", "mode 2"]


def test_unstable_from_the_first_speed_is_reported_there():
    r = flutter(TypicalSection(**HP), speed_min=2.5, speed_max=3, points=11)
    first = r.crossings[0]
    assert first["at_speed_min"] and first["mode_name"] == "pitch"
    assert r.flutter_speed == 2.5 and r.flutter_mode == 1


def test_unconverged_points_warn():
    with pytest.warns(FlutterConvergenceWarning, match="did not converge"):
        r = flutter(TypicalSection(**HP), speed_max=3, points=21, max_iterations=1)
    assert r.unconverged_points > 0


def test_structural_damping_enters_p_k():
    damped = TypicalSection(**HP, pitch_damping_ratio=0.02, plunge_damping_ratio=0.02)
    r = flutter(damped, speed_max=3.2, points=11)
    free = flutter(TypicalSection(**HP), speed_max=3.2, points=11)
    assert r.flutter_speed > free.flutter_speed
    g0 = np.asarray(r.damping)[:, 0]  # at U = 0: g = -2 zeta of each (nearly uncoupled) mode
    assert np.all(g0 < 0)


@pytest.mark.parametrize(
    ("settings", "extra", "pattern"),
    [
        ({"method": "p"}, {}, r"^method: 'p' needs aerodynamics = 'steady' or 'quasi_steady'"),
        (
            {"method": "k"},
            {"pitch_damping_ratio": 0.01},
            r"^method: 'k' takes no structural damping",
        ),
        (
            {"method": "k", "aerodynamics": "steady"},
            {},
            r"^method: 'k' needs forces that depend on k",
        ),
        ({"speed_min": 5, "speed_max": 4}, {}, r"^speed_max: must exceed speed_min"),
        ({"method": "q"}, {}, r"^method: must be one of"),
        ({"points": 1}, {}, r"^points: must be at least 2"),
        ({"speed_max": "4 kg"}, {}, r"^speed_max: must be a velocity"),
        ({}, {"flap_hinge": 0.5, "flap_stiffness": 2}, r"^flap_inertia: is required for flutter"),
    ],
)
def test_bad_settings_name_the_key(settings, extra, pattern):
    with pytest.raises(ModelError, match=pattern):
        flutter(TypicalSection(**HP, **extra), **settings)


MODEL = """
[model]
title = "Hodges & Pierce typical section"
reference = "Hodges & Pierce, 2nd ed., chapter 5"
[system]
kind = "typical_section"
semichord = "0.5 m"
a = -0.2
x_theta = 0.1
mu = 20
r2 = 0.24
sigma = 0.4
omega_theta = "10 Hz"
flap_hinge = 0.6
[[analysis]]
kind = "flutter"
speed_max = "100 m/s"
points = 41
[[analysis]]
kind = "divergence"
[[analysis]]
kind = "reversal"
"""


def test_model_file_runs_and_round_trips():
    result = run(loads(MODEL, source="hp.toml"))
    d = json.loads(json.dumps(result.to_dict()))
    flutter, div, rev = (a["results"] for a in d["analyses"])
    u_ref = 0.5 * 2 * math.pi * 10
    assert flutter["flutter_speed"] == pytest.approx(2.1839 * u_ref, rel=1e-4)
    assert flutter["flutter_speed_ratio"] == pytest.approx(flutter["flutter_speed"] / u_ref)
    assert len(flutter["damping"]) == 2 and len(flutter["damping"][0]) == 41
    assert div["divergence_speed"] == pytest.approx(math.sqrt(8) * u_ref, rel=1e-9)
    assert rev["reversal_speed"] < div["divergence_speed"]
    assert d["system"]["properties"]["reference_speed"] == pytest.approx(u_ref)
    shape = flutter["flutter_mode_shape"]
    assert len(shape) == 2 and len(shape[0]) == 2  # complex as [re, im]


def test_model_file_errors_name_the_key():
    bad = MODEL.replace("mu = 20", "mu = 20\nmass = 3").replace("points = 41", "pionts = 41")
    with pytest.raises(ModelError) as info:
        loads(bad, source="hp.toml")
    text = str(info.value)
    assert "hp.toml: [system].mu: give nondimensional or dimensional inputs, not both" in text
    assert "hp.toml: [analysis.0].pionts: unknown key (did you mean 'points'?)" in text


def test_plots():
    r = flutter(TypicalSection(**HP), speed_max=3, points=31)
    figs = r.figures()
    assert set(figs) == {"v_g", "v_f", "root_locus", "flutter_mode"}
    for plot in figs.values():
        ax = plot()
        assert ax.get_lines() or ax.patches
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        k = flutter(TypicalSection(**HP), method="k", speed_max=3, points=31)
    assert set(k.figures()) == {"v_g", "v_f", "flutter_mode"}
    assert k.plot().get_lines()


def _vg_flutter_mode_g(system, k):
    """The k method's largest g at reduced frequency k, computed here from M, K and Q(k):
    K x (1 + i g) / omega^2 = [M + rho b^2 Q(k) / (2 k^2)] x (H&P chapter 5, the V-g method)."""
    rho, b = system.air_density, system.semichord
    a = system.mass + 0.5 * rho * b * b / k**2 * system.aerodynamics(np.array([k]))[0]
    lam = np.linalg.eigvals(np.linalg.solve(system.stiffness, a))
    lam = lam[lam.real > 0]
    j = np.argmax(lam.imag / lam.real)
    return lam.imag[j] / lam.real[j], 1 / math.sqrt(lam.real[j])


@pytest.mark.parametrize("g", [0.01, 0.03, 0.05])
def test_structural_damping_in_the_k_method_is_the_v_g_crossing_at_g(g):
    # with K (1 + i g_s) the k method's eigenvalue (1 + i g') / omega'^2 is the undamped one
    # divided by (1 + i g_s), so g' = (g - g_s) / (1 + g g_s): the flutter point is where the
    # undamped V-g curve of the flutter mode reaches g = g_s (Bisplinghoff, Ashley & Halfman
    # 1955, chapter 9), found here by Brent's method on the undamped eigenvalues, U = omega b / k
    import scipy.linalg
    import scipy.optimize

    s = TypicalSection(**HP)
    damped = flutter(s, method="k", speed_max=3.2, points=150, structural_damping=g)
    system = s.aeroelastic_system()
    k_f = scipy.optimize.brentq(
        lambda k: _vg_flutter_mode_g(system, k)[0] - g, 0.2, 0.5, xtol=1e-15, rtol=1e-15
    )
    omega = _vg_flutter_mode_g(system, k_f)[1]
    assert damped.reduced_frequency == pytest.approx(k_f, rel=1e-9)
    assert damped.flutter_speed == pytest.approx(omega * system.semichord / k_f, rel=1e-9)
    assert damped.flutter_frequency_rad_s == pytest.approx(omega, rel=1e-9)
    free = flutter(s, method="k", speed_max=3.2, points=150)
    assert damped.flutter_speed > free.flutter_speed  # g stabilizes this flutter


@pytest.mark.parametrize("g", [0.02, [0.01, 0.04]])
def test_structural_damping_in_p_k_against_the_complex_stiffness_determinant(g):
    # p-k takes g as the equivalent viscous damping G / omega; at the flutter point s = i omega
    # this is the harmonic equation [-omega^2 M + K + iG - q Q(k)] x = 0 with complex
    # stiffness, solved here directly for the two real unknowns (U, omega): det = 0
    import scipy.linalg
    import scipy.optimize

    s = TypicalSection(**HP)
    r = flutter(s, speed_max=3.2, structural_damping=g)
    system = s.aeroelastic_system()
    m, k_mat = system.mass, system.stiffness
    g_j = np.broadcast_to(np.asarray(g, dtype=float), (2,))
    lam, vec = scipy.linalg.eigh(k_mat, m)
    hyst = (m @ vec) @ np.diag(g_j * lam) @ (m @ vec).T  # sum_j g_j omega_j^2 M phi phi^T M
    rho, b = system.air_density, system.semichord

    def det(z):
        u, omega = z
        q = 0.5 * rho * u * u
        d = np.linalg.det(
            -(omega**2) * m
            + k_mat
            + 1j * hyst
            - q * system.aerodynamics(np.array([omega * b / u]))[0]
        )
        return [d.real, d.imag]

    u, omega = scipy.optimize.fsolve(
        det, [r.flutter_speed * 1.001, r.flutter_frequency_rad_s], xtol=1e-14
    )
    assert r.flutter_speed == pytest.approx(u, rel=1e-8)
    assert r.flutter_frequency_rad_s == pytest.approx(omega, rel=1e-8)
    k = flutter(s, method="k", speed_max=3.2, points=150, structural_damping=g)
    assert k.flutter_speed == pytest.approx(u, rel=1e-8)


def test_structural_damping_settings_and_the_wing():
    with pytest.raises(ModelError, match=r"^method: 'p' takes no structural_damping"):
        flutter(TypicalSection(**HP), method="p", aerodynamics="steady", structural_damping=0.02)
    with pytest.raises(ModelError, match=r"^structural_damping: must be one number or one per"):
        flutter(TypicalSection(**HP), structural_damping=[0.01, 0.02, 0.03])
    from aerovib.aero import Wing

    goland = {
        "semispan": 6.096,
        "chord": 1.8288,
        "mass_per_length": 35.71,
        "inertia_per_length": 8.64,
        "bending_stiffness": 9.77e6,
        "torsional_stiffness": 0.987e6,
        "elastic_axis": 0.33,
        "center_of_gravity": 0.43,
        "modes": [2, 2],
    }
    pk = flutter(Wing(**goland), speed_max=200, points=41, structural_damping=0.03)
    k = flutter(
        Wing(**goland), method="k", speed_max=200, convergence=False, structural_damping=0.03
    )
    free = flutter(Wing(**goland), speed_max=200, points=41, convergence=False)
    assert k.flutter_speed == pytest.approx(pk.flutter_speed, rel=1e-7)
    assert pk.flutter_speed > free.flutter_speed


def test_k_method_curves_stay_inside_the_requested_speeds():
    # the V-g curves of every mode end at speed_max (they ran to U/(b w_ref) = 320 on a wing
    # whose speed_max was 4.6 b w_ref)
    from aerovib.aero import Wing

    wing = Wing(**GOLAND)
    r = flutter(wing, method="k", speed_max=200.0, convergence=False)
    speeds = np.asarray(r.speeds, dtype=float)
    assert np.nanmax(speeds) <= 200.0 and np.nanmin(speeds) >= 0.0
    assert np.all(np.isfinite(speeds).sum(axis=1) > 0)  # every mode has points inside
    assert np.nanmax(np.asarray(r.speed_ratios, dtype=float)) <= 200.0 / r.reference_speed


def test_newton_flutter_point_is_the_p_k_crossing():
    # flutter_point solves [K + iG - w^2 M - q Q(k)] x = 0 by Newton's method in (x, U, w):
    # from a guess 2 % off it lands on the p-k sweep's crossing (H&P's typical section,
    # Theodorsen), also with structural damping and viscous damping ratios
    from aerovib.aero.aerodynamics import with_structural_damping
    from aerovib.aero.sweeps import flutter_point

    for keys, g in (({}, 0.0), ({"pitch_damping_ratio": 0.01}, 0.02)):
        s = TypicalSection(**HP, **keys)
        pk = flutter(s, speed_max=3.2, tolerance=1e-12, structural_damping=g)
        system = with_structural_damping(s.aeroelastic_system(), g)
        u, w, x = flutter_point(
            system,
            1.02 * pk.flutter_speed,
            0.98 * pk.flutter_frequency_rad_s,
            np.asarray(pk.flutter_mode_shape) + 0.05,
        )
        assert u == pytest.approx(pk.flutter_speed, rel=1e-9)
        assert w == pytest.approx(pk.flutter_frequency_rad_s, rel=1e-9)
        shape = x / x[np.argmax(np.abs(x))]
        assert shape == pytest.approx(np.asarray(pk.flutter_mode_shape), abs=1e-7)


def test_structural_damping_and_accuracy_from_a_model_file():
    text = MODEL.replace("points = 41", "points = 41\nstructural_damping = [0.01, 0.03]")
    r = run(loads(text, source="hp.toml"))
    direct = flutter(
        TypicalSection(
            semichord=0.5,
            a=-0.2,
            x_theta=0.1,
            mu=20,
            r2=0.24,
            sigma=0.4,
            omega_theta="10 Hz",
            flap_hinge=0.6,
        ),
        speed_max="100 m/s",
        points=41,
        structural_damping=[0.01, 0.03],
    )
    assert r.analyses[0].result.flutter_speed == direct.flutter_speed
    with pytest.raises(ModelError) as info:
        loads(text.replace("[0.01, 0.03]", "[0.01, 0.03, 0.1]"), source="hp.toml")
    assert str(info.value) == (
        "hp.toml: [analysis.0].structural_damping: must be one number or one per mode "
        "(2 modes, got 3)"
    )
    wing = """
[system]
kind = "wing"
semispan = "6.096 m"
chord = "1.8288 m"
mass_per_length = "35.71 kg/m"
inertia_per_length = "8.64 kg*m"
bending_stiffness = "9.77e6 N*m^2"
torsional_stiffness = "0.987e6 N*m^2"
elastic_axis = 0.33
center_of_gravity = 0.43
[[analysis]]
kind = "divergence"
accuracy = 0.5
"""
    with pytest.raises(ModelError, match=r"^w.toml: \[analysis.0\].accuracy: "):
        loads(wing, source="w.toml")
    r = run(loads(wing.replace("accuracy = 0.5", "accuracy = 1e-9"), source="w.toml"))
    assert r.analyses[0].result.accuracy == 1e-9


# -- the plots and the V-g-f table, read back from the drawn axes ---------------------------
# Conversions computed here from their definitions: EAS = TAS sqrt(rho / 1.225); 1 knot =
# 1852/3600 m/s; 1 km/h = 1/3.6 m/s; Mach = TAS / a; CAS from the impact pressure, subsonic
# (Anderson, Introduction to Flight, "Measurement of airspeed"):
# q_c = p ((1 + 0.2 M^2)^3.5 - 1), CAS = a0 sqrt(5 ((q_c / p0 + 1)^(2/7) - 1)).
DIMENSIONAL = {**HP, "semichord": 0.5, "omega_theta": "10 Hz", "air_density": 1.02}
UNIT = {"m/s": 1.0, "knots": 3600 / 1852, "km/h": 3.6}


def _expected_axis(r, plot_speed, tas):
    from aerovib.aero.atmosphere import density_altitude, isa

    air = isa(density_altitude(r.air_density))
    kind, _, unit = plot_speed.partition(" ")
    if kind == "reduced":
        return tas / r.reference_speed
    if kind == "Mach":
        return tas / air.a
    if kind == "EAS":
        v = tas * math.sqrt(r.air_density / 1.225)
    elif kind == "CAS":
        qc = air.p * ((1 + 0.2 * (tas / air.a) ** 2) ** 3.5 - 1)
        v = 340.29399 * np.sqrt(5 * ((qc / 101325 + 1) ** (2 / 7) - 1))
    else:
        v = tas
    return v * UNIT[unit]


def _mode_lines(ax, names):
    return {line.get_label(): line for line in ax.get_lines() if line.get_label() in names}


@pytest.fixture(scope="module")
def dimensional_result():
    return flutter(TypicalSection(**DIMENSIONAL), speed_max="120 m/s", points=61)


@pytest.mark.parametrize(
    "plot_speed",
    [
        "TAS m/s",
        "TAS knots",
        "TAS km/h",
        "EAS m/s",
        "EAS knots",
        "EAS km/h",
        "CAS knots",
        "CAS km/h",
        "Mach",
        "reduced",
    ],
)
@pytest.mark.parametrize("plot_frequency", ["Hz", "rad/s"])
def test_v_g_and_v_f_in_the_chosen_units(dimensional_result, plot_speed, plot_frequency):
    import dataclasses

    r = dataclasses.replace(
        dimensional_result, plot_speed=plot_speed, plot_frequency=plot_frequency
    )
    x = _expected_axis(r, plot_speed, np.asarray(r.speeds))
    label = {
        "TAS": "true airspeed TAS [",
        "EAS": "equivalent airspeed EAS [",
        "CAS": "calibrated airspeed CAS [",
        "Mach": "Mach number M\n(a = 333.05 m/s: ISA at the density altitude 1868 m)",
        "reduced": "U / (b ω_ref)",
    }[plot_speed.split()[0]]
    scale = 1 / (2 * math.pi) if plot_frequency == "Hz" else 1.0
    s = np.asarray(r.eigenvalues)
    real = np.abs(s.imag) <= 1e-6 * np.maximum(np.abs(s), r.reference_frequency_rad_s)
    for ax, y, ylabel in (
        (r.plot(), np.asarray(r.damping), "damping g"),
        (
            r.plot_frequencies(),
            np.asarray(r.frequencies_rad_s) * scale,
            f"frequency [{plot_frequency}]",
        ),
    ):
        assert ax.get_xlabel().startswith(label)
        if " " in plot_speed and plot_speed != "reduced":
            unit = {"m/s": "m/s", "knots": "kt", "km/h": "km/h"}[plot_speed.split()[1]]
            assert ax.get_xlabel().split("[")[1].startswith(unit + "]")
        assert ax.get_ylabel() == ylabel
        if plot_speed.startswith("CAS"):
            p = r.static_pressure
            assert ax.get_xlabel().endswith(
                f"\n(p = {p / 1000:.4g} kPa: ISA at the density altitude 1868 m)"
            )
        lines = _mode_lines(ax, r.mode_names)
        assert list(lines) == r.mode_names
        for j, name in enumerate(r.mode_names):
            assert lines[name].get_xdata() == pytest.approx(x, rel=1e-6)
            expected = np.where(real[j], np.nan, y[j])  # aperiodic roots are not curves
            assert lines[name].get_ydata() == pytest.approx(expected, rel=1e-12, nan_ok=True)
        texts = [t.get_text() for t in ax.get_legend().get_texts()]
        onset = float(_expected_axis(r, plot_speed, np.array(r.flutter_speed)))
        shown = [t for t in texts if t.startswith("flutter onset (")]
        assert len(shown) == 1
        inner = shown[0][len("flutter onset (") : -1]
        number = float(inner.split("=")[-1] if "=" in inner else inner.split()[0])
        assert number == pytest.approx(onset, rel=5e-4)  # printed to 4 digits
        marks = [ln for ln in ax.get_lines() if ln.get_label().startswith("flutter onset")]
        assert marks[0].get_xdata()[0] == pytest.approx(onset, rel=1e-6)


def test_mach_from_the_given_speed_of_sound_or_the_altitude(dimensional_result):
    from aerovib.aero.atmosphere import isa
    from aerovib.aero.flutter import with_air

    r = flutter(
        TypicalSection(**DIMENSIONAL),
        speed_max="120 m/s",
        points=21,
        plot_speed="Mach",
        speed_of_sound="300 m/s",
    )
    ax = r.plot()
    assert ax.get_xlabel() == "Mach number M\n(a = 300 m/s: speed_of_sound given)"
    assert _mode_lines(ax, r.mode_names)["pitch"].get_xdata() == pytest.approx(
        np.asarray(r.speeds) / 300, rel=1e-12
    )
    assert r.flutter_mach_number == pytest.approx(r.flutter_speed / 300, rel=1e-12)
    high = with_air(dimensional_result, 1.02, altitude=5000.0, plot_speed="Mach")
    assert high.speed_of_sound == isa(5000.0).a
    assert high.plot().get_xlabel().endswith("ISA at 5000 m)")


def test_flutter_speed_as_eas_and_mach(dimensional_result):
    r = dimensional_result
    assert r.flutter_equivalent_airspeed == pytest.approx(
        r.flutter_speed * math.sqrt(1.02 / 1.225), rel=1e-12
    )
    assert r.air_density == 1.02
    assert r.atmosphere == "ISA at the density altitude 1868 m"  # SHARPy's Goland density


def test_aperiodic_roots_are_marked_not_drawn_as_g_2():
    """Steady aerodynamics, p method: beyond divergence (U/(b w) = sqrt 8) the pitch root is
    real; its g = 2 Re s / |s| = +-2 is no damping."""
    r = flutter(TypicalSection(**HP), method="p", aerodynamics="steady", speed_max=3.2, points=81)
    s = np.asarray(r.eigenvalues)
    real = np.abs(s.imag) <= 1e-6 * np.maximum(np.abs(s), 1.0)
    assert real.any() and (real & (s.real > 0)).any() and (real & (s.real < 0)).any()
    ax = r.plot()
    lines = _mode_lines(ax, r.mode_names)
    for j, name in enumerate(r.mode_names):
        y = np.asarray(lines[name].get_ydata(), dtype=float)
        assert np.all(np.isnan(y[real[j]])) and np.all(np.isfinite(y[~real[j]]))
        assert np.all(np.abs(y[~real[j]]) < 2 - 1e-9)
    edge = {ln.get_label(): ln for ln in ax.get_lines() if ln.get_label().startswith("aperiodic")}
    assert set(edge) == {"aperiodic root (stable)", "aperiodic root (unstable)"}
    assert set(edge["aperiodic root (stable)"].get_ydata()) == {0.02}  # axes fraction
    assert set(edge["aperiodic root (unstable)"].get_ydata()) == {0.98}
    texts = [t.get_text() for t in ax.get_legend().get_texts()]
    assert "aperiodic root (stable)" in texts and any(t.startswith("divergence (") for t in texts)
    lo, hi = ax.get_ylim()
    g = np.asarray(r.damping)[~real]
    assert lo <= max(g.min(), -1.0) and hi >= g.max()
    assert lo == pytest.approx(-1.0 - 0.08 * (max(g.max(), 0.0) + 1.0), rel=1e-12)  # g >= -1
    vf = r.plot_frequencies()
    assert "aperiodic root (f = 0)" in [t.get_text() for t in vf.get_legend().get_texts()]


def test_v_f_is_zoomed_to_the_coalescing_modes(goland_wing):
    """Goland: torsion 1 (95.7 rad/s in vacuo) meets bending 1 (48.2 rad/s) at 70 rad/s;
    the five higher modes (up to 1700 rad/s) are above the zoomed axis."""
    r = flutter(goland_wing, speed_max="200 m/s", points=61, convergence=False, accuracy=0.01)
    ax = r.plot_frequencies()
    w = np.asarray(r.frequencies_rad_s)
    inside = np.asarray(r.speeds) <= 1.2 * r.flutter_speed
    top = 1.12 * max(w[0][inside].max(), w[1][inside].max()) / (2 * math.pi)
    assert ax.get_ylim() == pytest.approx((0.0, top), rel=1e-12)
    assert top < 17.5 < w.max() / (2 * math.pi)
    legend = ax.get_legend()
    assert legend.get_title().get_text() == "5 higher modes above the axis"
    texts = [t.get_text() for t in legend.get_texts()]
    assert texts[:2] == ["bending 1", "torsion 1"]
    assert "torsion 2" not in texts
    assert "flutter onset (137.0 m/s TAS)" in texts


def test_required_damping_and_the_design_speed_lines():
    """V_D = 180 knots EAS; the clearance 1.15 V_D of CS-25.629 / FAR 25.629."""
    r = flutter(
        TypicalSection(**DIMENSIONAL),
        speed_max="120 m/s",
        points=41,
        plot_speed="EAS knots",
        required_damping=0.03,
        design_speed="180 knots",
    )
    v_d = 180 * 1852 / 3600 * math.sqrt(1.225 / 1.02)
    assert r.design_true_airspeed == pytest.approx(v_d, rel=1e-12)
    assert r.clearance_speed == pytest.approx(1.15 * v_d, rel=1e-12)
    assert r.flutter_margin == pytest.approx(r.flutter_speed / v_d - 1, rel=1e-12)
    assert r.clearance_met is (r.flutter_speed > 1.15 * v_d)
    for ax in (r.plot(), r.plot_frequencies()):
        lines = {ln.get_label(): ln for ln in ax.get_lines()}
        assert lines["V_D (180.0 kt EAS)"].get_xdata()[0] == pytest.approx(180, rel=1e-9)
        assert lines["1.15 V_D (CS/FAR 25.629)"].get_xdata()[0] == pytest.approx(207, rel=1e-9)
    g_line = {ln.get_label(): ln for ln in r.plot().get_lines()}["required damping g = 0.03"]
    assert set(g_line.get_ydata()) == {0.03}
    tas = flutter(
        TypicalSection(**DIMENSIONAL),
        speed_max="120 m/s",
        points=41,
        design_speed="250 km/h",
        design_speed_type="TAS",
    )
    assert tas.design_true_airspeed == pytest.approx(250 / 3.6, rel=1e-12)
    assert tas.flutter_speed < tas.clearance_speed and tas.clearance_met is False
    from aerovib.aero.speeds import calibrated_airspeed

    cas = flutter(
        TypicalSection(**DIMENSIONAL),
        speed_max="120 m/s",
        points=11,
        design_speed="60 m/s",
        design_speed_type="CAS",
    )
    v = cas.design_true_airspeed
    assert calibrated_airspeed(v, cas.static_pressure, cas.speed_of_sound) == pytest.approx(60)
    assert 60 < v < 60 * math.sqrt(1.225 / 1.02)  # EAS < CAS at altitude: compressibility

    def clear(design_speed):  # no flutter below 50 m/s (U_F = 68.6 m/s)
        r = flutter(
            TypicalSection(**DIMENSIONAL),
            speed_max="50 m/s",
            points=11,
            design_speed=design_speed,
            design_speed_type="TAS",
        )
        return r.clearance_met

    assert clear("40 m/s") is True  # 1.15 V_D = 46 m/s: inside the sweep, no flutter
    assert clear("45 m/s") is None  # 1.15 V_D = 51.75 m/s: the sweep stops short of it


def test_vgf_csv_beside_results_json(tmp_path):
    import csv

    from aerovib.report.output import write_outputs

    model = MODEL.replace("points = 41", 'points = 41\nplot_speed = "EAS knots"')
    run_result = run(loads(model, source="hp.toml"))
    out = tmp_path / "out"
    out.mkdir()
    (out / "notes.csv").write_text("mine\n")
    write_outputs(run_result, out, figure_formats="none")
    with open(out / "vgf.csv", newline="") as f:
        rows = list(csv.reader(f))
    r = run_result.analyses[0].result
    head = ["speed [m/s]", "EAS [knots]"]
    for name in r.mode_names:
        head += [f"{name} g", f"{name} frequency [Hz]", f"{name} Re s [1/s]"]
    assert rows[0] == head
    data = np.array([[float(x) for x in row] for row in rows[1:]])
    assert data[:, 0].tolist() == np.asarray(r.speeds).tolist()  # to the last bit
    assert data[:, 1] == pytest.approx(
        np.asarray(r.speeds) * 3600 / 1852,
        rel=1e-12,  # sea level: EAS = TAS
    )
    assert data[:, 2].tolist() == np.asarray(r.damping)[0].tolist()
    assert data[:, 3] == pytest.approx(
        np.asarray(r.frequencies_rad_s)[0] / (2 * math.pi), rel=1e-15
    )
    assert data[:, 4].tolist() == np.asarray(r.eigenvalues)[0].real.tolist()
    # a run without flutter replaces the folder: the old table goes, the user's file stays
    write_outputs(
        run(
            loads(
                MODEL.split("[[analysis]]")[0] + '[[analysis]]\nkind = "divergence"\n',
                source="d.toml",
            )
        ),
        out,
        figure_formats="none",
    )
    assert not (out / "vgf.csv").exists() and (out / "notes.csv").read_text() == "mine\n"


def test_k_method_table_by_reduced_frequency():
    r = flutter(TypicalSection(**DIMENSIONAL), method="k", speed_max="120 m/s", points=31)
    table = r.tables()["vgf"]
    assert table["columns"][:4] == [
        "reduced frequency k",
        "plunge speed [m/s]",
        "plunge g",
        "plunge frequency [Hz]",
    ]
    speeds = np.asarray(r.speeds)
    kept = np.isfinite(speeds).any(axis=0)
    assert table["data"].shape == (kept.sum(), 7)
    assert table["data"][:, 1] == pytest.approx(speeds[0][kept], nan_ok=True, rel=1e-15)


@pytest.mark.parametrize(
    ("extra", "pattern"),
    [
        (
            'plot_speed = "EAS knot"',
            r"\[analysis.0\].plot_speed: must be one of 'TAS m/s', .* \(got 'EAS knot'\)",
        ),
        (
            'plot_frequency = "hz"',
            r"\[analysis.0\].plot_frequency: must be one of 'Hz' or 'rad/s' \(got 'hz'\)",
        ),
        ('design_speed = "-3 knots"', r"\[analysis.0\].design_speed: must be positive"),
    ],
)
def test_bad_plot_settings_are_one_clear_line(extra, pattern):
    with pytest.raises(ModelError, match=pattern):
        loads(MODEL.replace("points = 41", f"points = 41\n{extra}"), source="hp.toml")


def test_mach_outside_the_standard_atmosphere_needs_the_speed_of_sound():
    model = MODEL.replace("mu = 20", "mu = 20\nair_density = 2.5").replace(
        "points = 41", 'points = 41\nplot_speed = "Mach"'
    )
    with pytest.raises(
        ModelError,
        match=(
            r"hp.toml: \[analysis.0\].plot_speed: 'Mach' needs a speed of sound \(give "
            r"speed_of_sound\): rho = 2.5 kg/m\^3 is outside the standard atmosphere"
        ),
    ):
        loads(model, source="hp.toml")
    loads(
        model.replace('plot_speed = "Mach"', 'plot_speed = "Mach"\nspeed_of_sound = 340'),
        source="hp.toml",
    )
