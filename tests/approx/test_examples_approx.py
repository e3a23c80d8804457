"""The approximate-method examples give the answers their comments name."""

import math

import numpy as np
import pytest

from aerovib.continuous import beta_roots


@pytest.fixture
def result(shipped_example):
    """``result(name)``: the shared run of a shipped example (tests/conftest.py)."""
    return shipped_example


def test_rayleigh_cantilever_tip_mass(result):
    # Rao section 2.5: (3 EI / L^3) / (M + 33/140 m L); Blevins Table 8-3: f_1 = 4.8395 Hz
    static, tip = (a.result for a in result("rayleigh_cantilever_tip_mass").analyses)
    EI = 70e9 * 3.3333333333e-9
    assert tip.natural_frequency_rad_s == pytest.approx(
        math.sqrt(3 * EI / (0.5 + 33 / 140 * 1.08)), rel=1e-12
    )
    assert tip.natural_frequency_hz == pytest.approx(4.8475, abs=5e-5)
    assert static.natural_frequency_hz == pytest.approx(4.8479, abs=5e-5)
    assert static.exact_natural_frequency_rad_s / (2 * math.pi) == pytest.approx(4.8395, abs=5e-5)


def test_dunkerley_shaft_three_pulleys(result):
    r = result("dunkerley_shaft_three_pulleys").analyses[0].result
    EI, m, L, M = 210e9 * 1.2566370614e-7, 9.8646009, 1.2, 20.0
    inverse = m * L**4 / (math.pi**4 * EI) + 34 / 768 * M * L**3 / EI
    assert r.natural_frequency_rad_s == pytest.approx(inverse**-0.5, rel=1e-12)
    assert r.natural_frequency_hz == pytest.approx(19.600, abs=5e-4)
    assert r.exact_natural_frequency_rad_s / (2 * math.pi) == pytest.approx(20.251, abs=5e-4)


def test_ritz_cantilever(result):
    two, six, trig = (a.result for a in result("ritz_cantilever").analyses)
    assert [round(w, 4) for w in two.natural_frequencies_rad_s] == [3.5327, 34.8069]
    assert six.relative_error[0] == pytest.approx(8.1e-11, rel=0.05)
    np.testing.assert_allclose(six.exact_natural_frequency_rad_s, beta_roots(3) ** 2, rtol=1e-12)
    assert np.all(trig.natural_frequencies_rad_s > six.natural_frequencies_rad_s)


def test_matrix_iteration_shear_frame(result):
    r = result("matrix_iteration_shear_frame").analyses[0].result
    closed = 2 * math.sqrt(1500) * np.sin((2 * np.arange(1, 4) - 1) * math.pi / 14)
    np.testing.assert_allclose(r.natural_frequencies_rad_s, closed, rtol=1e-12)
    np.testing.assert_allclose(closed, [17.2364, 48.2953, 69.7887], atol=5e-5)
    assert r.highest_natural_frequency_rad_s == pytest.approx(closed[-1], rel=1e-12)


def test_approximate_methods_comparison(result):
    r = result("approximate_methods_comparison").analyses[0].result
    low, high, ritz, _ = r.natural_frequency_rad_s
    assert low == pytest.approx(27.708, abs=5e-4) and high == pytest.approx(28.094, abs=5e-4)
    assert r.exact_natural_frequency_rad_s == pytest.approx(27.9963, abs=5e-5)
    assert ritz == pytest.approx(27.9965, abs=5e-5)
    assert low < r.exact_natural_frequency_rad_s < ritz < high
