"""Theodorsen's function and the flap T functions against tables, closed forms and identities.

References: Theodorsen, NACA Report 496 (1935); Bisplinghoff, Ashley & Halfman, Aeroelasticity
(1955), chapter 5 and Table 5-1 (F and G to four decimals); R.T. Jones, NACA Report 681
(1940) (Wagner-function approximation); W.P. Jones, ARC R&M 2117 (1945); Glauert's thin-airfoil
flap derivatives (Abbott & von Doenhoff, Theory of Wing Sections, chapter 4).
"""

import math

import numpy as np
import pytest
import scipy.integrate
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.special import jv, yv

from aerovib.aero.theodorsen import SERIES_BELOW, FlapGeometry, theodorsen

# Bisplinghoff, Ashley & Halfman Table 5-1 (also Fung, An Introduction to the Theory of
# Aeroelasticity, Table 6.1), four decimals: k, F, G
TABLE = [
    (0.0, 1.0, 0.0),
    (0.05, 0.9090, -0.1306),
    (0.1, 0.8319, -0.1723),
    (0.2, 0.7276, -0.1886),
    (0.3, 0.6650, -0.1793),
    (0.4, 0.6250, -0.1650),
    (0.5, 0.5979, -0.1507),
    (0.6, 0.5788, -0.1378),
    (0.8, 0.5541, -0.1165),
    (1.0, 0.5394, -0.1003),
    (2.0, 0.5130, -0.0577),
    (4.0, 0.5037, -0.0305),
    (10.0, 0.5006, -0.0124),
]


@pytest.mark.parametrize(("k", "f", "g"), TABLE)
def test_against_the_table(k, f, g):
    c = complex(theodorsen(k))
    assert c.real == pytest.approx(f, abs=5e-5)
    assert c.imag == pytest.approx(g, abs=5e-5)


def real_bessel_form(k):
    """F and G from Bessel functions of the first and second kind (BAH chapter 5)."""
    j0, j1, y0, y1 = jv(0, k), jv(1, k), yv(0, k), yv(1, k)
    d = (j1 + y0) ** 2 + (y1 - j0) ** 2
    return (j1 * (j1 + y0) + y1 * (y1 - j0)) / d, -(y1 * y0 + j1 * j0) / d


@settings(max_examples=80, deadline=None)
@given(st.floats(1e-6, 1e3))
def test_equals_the_real_bessel_form(k):
    f, g = real_bessel_form(k)
    c = complex(theodorsen(k))
    assert c.real == pytest.approx(f, rel=1e-12)
    assert c.imag == pytest.approx(g, rel=1e-10, abs=1e-15)


@settings(max_examples=40, deadline=None)
@given(st.floats(1e-8, 1e4))
def test_symmetry_and_bounds(k):
    c = complex(theodorsen(k))
    assert complex(theodorsen(-k)) == c.conjugate()
    assert 0.5 < c.real <= 1.0 and c.imag < 0


def test_zero_and_small_k_without_loss_of_accuracy():
    # C(0) = 1; for small k, C = 1 - pi k / 2 + i k (ln(k/2) + gamma) + O(k^2 ln^2 k)
    assert complex(theodorsen(0.0)) == 1.0
    for k in [1e-300, 1e-100, 1e-12, 1e-9]:
        c = complex(theodorsen(k))
        assert c.real == pytest.approx(1 - math.pi * k / 2, rel=1e-14)
        assert c.imag == pytest.approx(k * (math.log(k / 2) + np.euler_gamma), rel=1e-6)
    # the series and the Hankel functions meet without a step
    below = complex(theodorsen(SERIES_BELOW * (1 - 1e-12)))
    above = complex(theodorsen(SERIES_BELOW * (1 + 1e-12)))
    assert abs(below - above) <= 1e-11 * abs(above.imag)  # the slope over dk = 2e-20


def test_large_k_tends_to_one_half():
    # C -> 1/2 - i/(8k) as k -> oo (asymptotic Hankel ratio)
    c = complex(theodorsen(1e4))
    assert c.real == pytest.approx(0.5, abs=1e-8)
    assert c.imag == pytest.approx(-1 / (8e4), rel=1e-3)


def test_vectorized_shape():
    k = np.linspace(0, 2, 12).reshape(3, 4)
    assert theodorsen(k).shape == (3, 4)


@pytest.mark.parametrize(
    ("name", "terms"),
    [("rt_jones", ((0.165, 0.0455), (0.335, 0.3))), ("wp_jones", ((0.165, 0.041), (0.335, 0.32)))],
)
def test_jones_approximations_are_transforms_of_their_wagner_functions(name, terms):
    # C(k) = phi(0) + int_0^oo phi'(s) e^{-iks} ds for phi(s) = 1 - sum A_j e^{-b_j s}
    def dphi(s):
        return sum(a * b * math.exp(-b * s) for a, b in terms)

    for k in [0.02, 0.1, 0.5, 2.0]:
        re = scipy.integrate.quad(dphi, 0, np.inf, weight="cos", wvar=k)[0]
        im = -scipy.integrate.quad(dphi, 0, np.inf, weight="sin", wvar=k)[0]
        expected = 1 - sum(a for a, _ in terms) + re + 1j * im
        assert complex(theodorsen(k, name)) == pytest.approx(expected, rel=1e-8)
    assert complex(theodorsen(0.0, name)) == 1.0
    assert complex(theodorsen(1e9, name)) == pytest.approx(0.5, abs=1e-9)
    # within 2.1 % of the exact function everywhere
    k = np.geomspace(1e-4, 1e3, 500)
    assert np.max(np.abs(theodorsen(k, name) - theodorsen(k))) < 0.021


def test_unknown_approximation():
    with pytest.raises(ValueError, match="unknown approximation"):
        theodorsen(0.1, "nope")


@pytest.mark.parametrize("c", [-0.5, 0.0, 0.4, 0.6, 0.8])
def test_flap_derivatives_are_glauerts(c):
    # hinge at x = c b; Glauert angle theta_f with x/b = -cos theta_f:
    # c_l_beta = 2 (pi - theta_f + sin theta_f), c_m_c/4_beta = -sin theta_f (1 - cos theta_f) / 2
    tf = math.acos(-c)
    f = FlapGeometry(c, -0.3)
    assert f.cl_beta == pytest.approx(2 * (math.pi - tf + math.sin(tf)), rel=1e-12)
    assert f.cm_beta == pytest.approx(-math.sin(tf) * (1 - math.cos(tf)) / 2, rel=1e-12)


def test_flap_at_the_leading_edge_is_the_whole_airfoil():
    # c = -1: T4 = -pi, T10 = pi, T11 = 3 pi, T1 = -pi, T12 = pi, T5 = T4 T10 = -pi^2
    f = FlapGeometry(-1.0, 0.2)
    pi = math.pi
    assert (f.T1, f.T4, f.T10, f.T11, f.T12) == pytest.approx((-pi, -pi, pi, 3 * pi, pi))
    assert f.T5 == pytest.approx(f.T4 * f.T10)
    assert f.T3 == pytest.approx(-(1 / 8 + 1) * pi**2)
    with pytest.raises(ValueError, match="flap hinge"):
        FlapGeometry(1.0, 0.0)


def test_large_k_asymptotics_have_no_nan():
    # Abramowitz & Stegun 9.7.2: K_nu(z) ~ sqrt(pi/2z) e^-z (1 + (4 nu^2 - 1)/(8z) + ...), so
    # C(k) = 1/(1 + K_0/K_1) -> 1/2 - i/(8k) + O(1/k^2); scipy's K_nu(ik) is NaN past 1e9,
    # which the tail of a gust-response integral reaches. Continuous at the switch (1e4)
    # with the Hankel form C = H1(2)/(H1(2) + i H0(2)).
    from scipy.special import hankel2

    from aerovib.aero.theodorsen import ASYMPTOTIC_ABOVE, theodorsen

    k = ASYMPTOTIC_ABOVE * np.array([1 - 1e-12, 1 + 1e-12, 1e2])
    hankel = hankel2(1, k) / (hankel2(1, k) + 1j * hankel2(0, k))
    assert theodorsen(k) == pytest.approx(hankel, rel=1e-14)
    far = np.array([1e9, 1e12, 1e300, np.inf])
    c = theodorsen(far)
    assert np.all(np.isfinite(c))
    assert c == pytest.approx(0.5 - 1j / (8 * far), rel=1e-15, abs=0)
