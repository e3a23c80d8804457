"""The typical section: inputs in both forms, matrices, Theodorsen's loads, bad input.

References: Hodges & Pierce, Introduction to Structural Dynamics and Aeroelasticity, 2nd ed.
(2011), chapter 5 (equations of motion, mu, r, sigma, x_theta) and the Theodorsen loads
in their form L = 2 pi rho U b C(k) [h' + U theta + b (1/2 - a) theta'] + pi rho b^2 (h'' +
U theta' - b a theta''), M_1/4 = -pi rho b^3 [h''/2 + U theta' + b (1/8 - a/2) theta'']
(chapter 5); Theodorsen, NACA Report 496 (the flap terms).
"""

import json
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from aerovib import ModelError
from aerovib.aero import TypicalSection
from aerovib.aero.section import aerodynamic_terms
from aerovib.aero.theodorsen import FlapGeometry, theodorsen

HP = {"a": -0.2, "x_theta": 0.1, "mu": 20, "r2": 0.24, "sigma": 0.4}


def section(**kw):
    return TypicalSection(**({"semichord": 1, "omega_theta": 1} | HP | kw))


def test_nondimensional_inputs_give_the_matrices():
    # m = mu pi rho b^2, S = m b x_theta, I = m b^2 r^2, k_h = m (sigma w_theta)^2
    s = section(semichord=0.5, omega_theta="50 rad/s", air_density=1.2)
    m = 20 * math.pi * 1.2 * 0.25
    np.testing.assert_allclose(
        s.mass_matrix, [[m, m * 0.5 * 0.1], [m * 0.5 * 0.1, m * 0.25 * 0.24]], rtol=1e-14
    )
    np.testing.assert_allclose(
        np.diag(s.stiffness_matrix), [m * (0.4 * 50) ** 2, m * 0.25 * 0.24 * 2500], rtol=1e-14
    )
    p = s.properties()
    assert p.mu == pytest.approx(20, rel=1e-14) and p.sigma == pytest.approx(0.4, rel=1e-14)
    assert p.reference_speed == pytest.approx(25.0, rel=1e-14)
    assert p.mode_names == ["plunge", "pitch"]
    assert p.coordinates == ["plunge", "pitch"]


def test_dimensional_inputs_are_the_same_section():
    nd = section(semichord=0.5, omega_theta=50)
    m, b, span = nd.m, 0.5, 2.0
    dim = TypicalSection(
        semichord=0.5,
        a=-0.2,
        span=f"{span} m",
        mass=m * span,
        static_moment=m * b * 0.1 * span,
        inertia=f"{m * b * b * 0.24 * span} kg m^2",
        plunge_stiffness=m * (0.4 * 50) ** 2 * span,
        pitch_stiffness=f"{m * b * b * 0.24 * 2500 * span} N m/rad",
    )
    np.testing.assert_allclose(dim.mass_matrix, nd.mass_matrix, rtol=1e-13)
    np.testing.assert_allclose(dim.stiffness_matrix, nd.stiffness_matrix, rtol=1e-13)
    pd, pn = dim.properties(), nd.properties()
    for key in ("mu", "r2", "sigma", "x_theta", "omega_theta_rad_s"):
        assert getattr(pd, key) == pytest.approx(getattr(pn, key), rel=1e-13)


def test_coupled_in_vacuo_frequencies():
    # det(K - w^2 M) = 0: (sigma^2 - W)(r^2 - r^2 W) - x^2 W^2 = 0 in W = (w / w_theta)^2
    p = section().properties()
    a_, b_, c_ = 0.24 - 0.01, -(0.24 * (1 + 0.16)), 0.16 * 0.24
    w2 = np.sort(np.roots([a_, b_, c_]))
    np.testing.assert_allclose(p.natural_frequencies_rad_s, np.sqrt(w2), rtol=1e-12)


@settings(max_examples=30, deadline=None)
@given(
    k=st.floats(1e-4, 20),
    a=st.floats(-0.9, 0.9),
    b=st.floats(0.1, 3),
    speed=st.floats(1, 300),
)
def test_loads_equal_hodges_and_pierce_form(k, a, b, speed):
    """q Q(k) x equals H&P's Theodorsen lift and quarter-chord moment, for h and theta."""
    rho = 1.1
    sec = section(a=a, semichord=b, omega_theta=10, air_density=rho)
    q_matrix = sec.aerodynamics("unsteady")(k)[0]
    w, c, q = k * speed / b, complex(theodorsen(k)), 0.5 * rho * speed**2
    for x in (np.array([1.0, 0.0]), np.array([0.0, 1.0])):
        h, th = x
        hd, thd, hdd, thdd = 1j * w * h, 1j * w * th, -w * w * h, -w * w * th
        lift = 2 * math.pi * rho * speed * b * c * (hd + speed * th + b * (0.5 - a) * thd)
        lift += math.pi * rho * b * b * (hdd + speed * thd - b * a * thdd)
        m4 = -math.pi * rho * b**3 * (hdd / 2 + speed * thd + b * (1 / 8 - a / 2) * thdd)
        expected = np.array([-lift, m4 + b * (0.5 + a) * lift])
        np.testing.assert_allclose(q * q_matrix @ x, expected, rtol=1e-12, atol=1e-12 * abs(lift))


def test_steady_and_quasi_steady_are_the_limits():
    s = section(flap_hinge=0.5, flap_stiffness=1, flap_inertia=0.05)
    exact = s.aerodynamics("unsteady")
    steady = s.aerodynamics("steady")
    np.testing.assert_allclose(exact(0.0), steady(0.0), atol=1e-15)
    # steady lift 2 pi rho U^2 b theta: -L per q is -4 pi b on theta
    assert steady(0.3)[0][0, 1] == pytest.approx(-4 * math.pi, rel=1e-14)
    assert steady(0.3)[0][1, 1] == pytest.approx(4 * math.pi * 0.3, rel=1e-14)  # e = b (1/2 + a)
    # quasi-steady = Theodorsen with C = 1
    t = s.aerodynamic_terms()
    k = 0.37
    qs = s.aerodynamics("quasi_steady")(k)[0]
    manual = (
        t["n0"] + 1j * k * t["n1"] - k * k * t["n2"] + np.outer(t["r"], t["w0"] + 1j * k * t["w1"])
    )
    np.testing.assert_allclose(qs, manual, rtol=1e-13)  # round-off: 1.3e-15 seen
    no_am = s.aerodynamics("quasi_steady", apparent_mass=False)(k)[0]
    np.testing.assert_allclose(qs - no_am, -k * k * t["n2"], rtol=1e-13)


def test_flap_terms_reduce_to_pitch_about_the_leading_edge():
    # hinge at the leading edge (c = -1) and a = -1: the flap is the airfoil pitching about
    # its leading edge, so its column and hinge-moment row equal pitch's (NACA Report 496)
    t = aerodynamic_terms(-1.0, 0.7, FlapGeometry(-1.0, -1.0))
    for key in ("n0", "n1", "n2"):
        np.testing.assert_allclose(t[key][:, 2], t[key][:, 1], atol=1e-14)
        np.testing.assert_allclose(t[key][2], t[key][1], atol=1e-14)
    np.testing.assert_allclose(t["r"][2], t["r"][1], rtol=1e-14)
    np.testing.assert_allclose(t["w0"][2], t["w0"][1], rtol=1e-14)
    np.testing.assert_allclose(t["w1"][2], t["w1"][1], rtol=1e-14)
    # for any elastic axis, the lift of the flap column is the lift of pitch about x = -b
    ta, tle = aerodynamic_terms(0.3, 0.7, FlapGeometry(-1.0, 0.3)), aerodynamic_terms(-1, 0.7)
    for key in ("n1", "n2"):
        assert ta[key][0, 2] == pytest.approx(tle[key][0, 1], rel=1e-14)


def test_apparent_mass_is_symmetric_and_positive():
    t = aerodynamic_terms(-0.3, 0.5, FlapGeometry(0.6, -0.3))
    np.testing.assert_allclose(t["n2"], t["n2"].T, rtol=1e-14)
    assert np.all(np.linalg.eigvalsh(-t["n2"]) > 0)  # the air's kinetic energy


def test_flexible_flap_coordinates_and_mass_matrix():
    s = section(
        flap_hinge=0.6, flap_stiffness="3 N m/rad", flap_inertia=0.2, flap_static_moment=0.1
    )
    assert s.coordinates == ("plunge", "pitch", "flap")
    m = s.mass_matrix
    assert m[1, 2] == pytest.approx(0.2 + 1 * (0.6 + 0.2) * 0.1, rel=1e-14)  # I_b + b (c - a) S_b
    assert m[0, 2] == 0.1 and m[2, 2] == 0.2 and s.stiffness_matrix[2, 2] == 3.0
    assert s.properties().flap_lift_slope == pytest.approx(FlapGeometry(0.6, -0.2).cl_beta)


def test_properties_json_and_plot():
    p = section(flap_hinge=0.5).properties()
    d = json.loads(json.dumps(p.to_dict()))
    assert d["divergence_speed_ratio"] == pytest.approx(math.sqrt(20 * 0.24 / 0.6), rel=1e-12)
    assert "nose up" in d["conventions"]
    assert p.plot().get_lines()


@pytest.mark.parametrize(
    ("kwargs", "pattern"),
    [
        ({"mass": 10}, r"^mu: give nondimensional or dimensional inputs, not both \(mass\)$"),
        ({"mu": None}, r"^mu: is required with the nondimensional inputs$"),
        ({"r2": 0.01}, r"^r2: must exceed x_theta\^2"),
        ({"a": 1.5}, r"^a: must be at most 1"),
        ({"mu": -2}, r"^mu: must be positive"),
        ({"semichord": "1 kg"}, r"^semichord: must be a length"),
        ({"flap_stiffness": 2}, r"^flap_stiffness: needs flap_hinge$"),
        ({"flap_hinge": 0.5, "flap_inertia": 2}, r"^flap_inertia: needs flap_stiffness"),
        ({"flap_hinge": 1.0}, r"^flap_hinge: must be less than 1"),
        (
            {"flap_hinge": 0.5, "flap_stiffness": 1, "flap_inertia": 1e-4, "flap_static_moment": 9},
            r"^flap_inertia: makes the mass matrix not positive definite$",
        ),
    ],
)
def test_bad_input_names_the_key(kwargs, pattern):
    with pytest.raises(ModelError, match=pattern):
        section(**kwargs)


def test_dimensional_form_missing_keys():
    with pytest.raises(ModelError) as info:
        TypicalSection(semichord=1, mass=10)
    keys = [p.key for p in info.value.problems]
    assert keys == ["inertia", "plunge_stiffness", "pitch_stiffness"]
