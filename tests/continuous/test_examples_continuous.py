"""The continuous-system examples give the closed-form answers their comments name."""

import math

import numpy as np
import pytest
from scipy.optimize import brentq


@pytest.fixture
def result(shipped_example):
    """``result(name)``: the shared run of a shipped example (tests/conftest.py)."""
    return shipped_example


def test_guitar_string(result):
    # Rao eq. 8.17: f_n = n sqrt(T / rho) / 2L; the 5th harmonic has a node at L/5
    r = result("guitar_string")
    f = r.analyses[0].result.natural_frequencies_hz
    np.testing.assert_allclose(
        f, np.arange(1, 7) * math.sqrt(73.2 / 0.401e-3) / (2 * 0.648), rtol=1e-12
    )
    assert f[0] == pytest.approx(329.67, abs=0.005)
    sweep = r.analyses[1].result
    assert sweep.static_correction


def test_stepped_shaft_with_disks_against_transfer_matrices(result):
    G, rho = 80e9, 7850.0
    c = math.sqrt(G / rho)
    pieces = [(0.6, math.pi * 0.05**4 / 32, 0.02), (0.4, math.pi * 0.03**4 / 32, 0.05)]

    def residual(w):
        theta, torque = 0.0, 1.0  # fixed at x = 0
        for length, ip, disk in pieces:
            k, gj = w / c, G * ip
            theta, torque = (
                math.cos(k * length) * theta + math.sin(k * length) / (gj * k) * torque,
                -gj * k * math.sin(k * length) * theta + math.cos(k * length) * torque,
            )
            torque -= w**2 * disk * theta  # a disk: T jumps by -J w^2 theta
        return torque  # free end (past the last disk): T = 0

    modes = result("stepped_shaft_disk").analyses[0].result
    for w, bound in zip(modes.natural_frequencies_rad_s, modes.error_estimates, strict=True):
        exact = brentq(residual, w * (1 - 1e-6), w * (1 + 1e-6), xtol=1e-13)
        assert abs(w / exact - 1) <= bound <= 1e-8
    assert modes.natural_frequencies_hz[:2] == pytest.approx([81.573, 344.91], abs=5e-3)


def test_cantilever_with_tip_mass(result):
    # Blevins Table 8-3: 1 + cos b cosh b + mu b (cos b sinh b - sin b cosh b) = 0, mu = 0.5 / 1.08
    r = result("cantilever_beam_tip_mass")
    exact, fem = r.analyses[0].result, r.analyses[1].result
    mu = 0.5 / 1.08
    b = exact.beta_l
    residual = (
        1 + np.cos(b) * np.cosh(b) + mu * b * (np.cos(b) * np.sinh(b) - np.sin(b) * np.cosh(b))
    )
    assert np.max(np.abs(residual) / np.cosh(b) / (1 + mu * b)) < 1e-13
    assert b[0] == pytest.approx(1.43830, abs=5e-6)
    assert exact.natural_frequencies_hz[0] == pytest.approx(4.8395, abs=5e-5)
    err = np.abs(fem.natural_frequencies_rad_s / exact.natural_frequencies_rad_s - 1)
    assert np.all(err <= fem.error_estimates) and np.all(fem.error_estimates <= 1e-8)


def test_bridge_girder(result):
    # Rao section 8.5: omega_n = (n pi / L)^2 sqrt(EI / m)
    r = result("bridge_girder")
    w = r.analyses[0].result.natural_frequencies_rad_s
    np.testing.assert_allclose(
        w, (np.arange(1, 5) * math.pi / 30) ** 2 * math.sqrt(210e9 * 0.095 / 6000), rtol=1e-12
    )
    sweep = r.analyses[1].result
    static = 1000 * 30**3 / (48 * 210e9 * 0.095)
    # peak near f_1 about static * 96/pi^4 / (2 zeta) (first-mode share of the static deflection)
    assert sweep.response_amplitude.max() == pytest.approx(
        static * 96 / math.pi**4 / 0.04, rel=0.03
    )


def test_rail_on_elastic_foundation(result):
    # omega_n^2 = EI (n pi / L)^4 / m + k_f / m (Timoshenko, Young & Weaver, chapter 5)
    modes = result("rail_on_elastic_foundation").analyses[0].result
    ei, m, kf, length = 210e9 * 30.55e-6, 60.2, 40e6, 10.0
    k = np.arange(1, 11) * math.pi / length
    exact = np.sqrt((ei * k**4 + kf) / m) / (2 * math.pi)
    np.testing.assert_allclose(modes.natural_frequencies_hz, exact, rtol=1e-12)
    assert modes.natural_frequencies_hz[0] == pytest.approx(129.83, abs=0.005)
    assert modes.natural_frequencies_hz[9] == pytest.approx(528.94, abs=0.005)


def test_pretensioned_beam(result):
    # omega_n = (n pi / L)^2 sqrt(EI / m) sqrt(1 + P L^2 / (n^2 pi^2 EI)) (Rao section 8.5)
    modes = result("pretensioned_beam").analyses[0].result
    ei, m, p, length = 210e9 * 7.853982e-9, 7850 * 3.141593e-4, 5e4, 2.0
    n = np.arange(1, 5)
    k = n * math.pi / length
    exact = k**2 * math.sqrt(ei / m) * np.sqrt(1 + p / (ei * k**2)) / (2 * math.pi)
    np.testing.assert_allclose(modes.natural_frequencies_hz, exact, rtol=1e-12)
    assert modes.natural_frequencies_hz[0] == pytest.approx(37.017, abs=5e-4)
    assert modes.buckling_load == pytest.approx((math.pi / length) ** 2 * ei, rel=1e-12)


def test_column_near_buckling(result):
    # P_cr = pi^2 EI / (2 L)^2; omega_1 near Galef's omega_0 sqrt(1 - P / P_cr)
    modes = result("column_near_buckling").analyses[0].result
    ei = 210e9 * 2.1333333e-7
    p_cr = math.pi**2 * ei / (2 * 3.0) ** 2
    assert abs(modes.buckling_load / p_cr - 1) <= modes.buckling_load_error < 1e-8
    assert modes.natural_frequencies_hz[0] == pytest.approx(1.2442, abs=5e-5)
    assert modes.error_estimates[0] < 1e-8
    galef = 3.7134 * math.sqrt(1 - 11e3 / p_cr)
    assert modes.natural_frequencies_hz[0] == pytest.approx(galef, rel=0.05)
