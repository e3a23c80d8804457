"""Harmonically forced sdof systems against closed forms and the exact matrix exponential.

References: Rao, Mechanical Vibrations, 6th ed. (SI), section 3.3 (undamped: X = delta_st /
(1 - r^2), resonance x = (delta_st w_n t / 2) sin w_n t), section 3.4 (damped: M, phi, the
peak w_n sqrt(1 - 2 zeta^2) and 1 / (2 zeta sqrt(1 - zeta^2)), Q and the half-power
bandwidth 2 zeta w_n), section 3.6 (base motion: X / Y, its phase, F_T / kY, z = x - y),
section 3.7 (rotating unbalance: m X / (m0 e) = r^2 M), the section on forced vibration with
Coulomb damping (X = (F0/k) sqrt(1 - (4 mu N / pi F0)^2) / |1 - r^2|, Den Hartog's
equivalent damping), chapter 9 (vibration isolation: TR, isolation efficiency 1 - TR).
"""

import json
import math
from fractions import Fraction

import numpy as np
import pytest
import scipy.integrate
import scipy.linalg
import scipy.optimize
from hypothesis import example, given, settings
from hypothesis import strategies as st

from aerovib import SDOF, AnalysisError, ModelError, loads, run
from aerovib.numerics.oscillator import harmonic_from_rest
from aerovib.sdof.forced import (
    harmonic_response,
    magnification_factor,
    phase_lag,
    transmissibility,
)

REL = 1e-6


def closed_m(r, zeta):
    return 1.0 / math.sqrt((1 - r**2) ** 2 + (2 * zeta * r) ** 2)


def expm_forced(m, c, k, fs, fc, w, x0, v0, t):
    """Exact solution of m x'' + c x' + k x = fs sin wt + fc cos wt: the exponential of the
    state matrix of (x, v, sin wt, cos wt), independent of the closed forms under test."""
    a = np.array(
        [
            [0.0, 1.0, 0.0, 0.0],
            [-k / m, -c / m, fs / m, fc / m],
            [0.0, 0.0, 0.0, w],
            [0.0, 0.0, -w, 0.0],
        ]
    )
    return np.array([scipy.linalg.expm(a * ti) @ [x0, v0, 0.0, 1.0] for ti in t]).T[:2]


# -- force excitation (Rao 3.3, 3.4) -------------------------------------------------------
@pytest.mark.parametrize("r", [0.0 + 1e-3, 0.3, 0.9, 1.0, 1.1, 2.0, 7.5])
@pytest.mark.parametrize("zeta", [0.0, 0.02, 0.3, 1 / math.sqrt(2), 1.0, 3.0])
def test_force_steady_state_closed_form(r, zeta):
    if zeta == 0 and r == 1.0:
        return  # undamped resonance: test_undamped_resonance
    m, k, f0 = 2.0, 800.0, 50.0
    wn = 20.0
    res = harmonic_response(
        SDOF(mass=m, stiffness=k, damping_ratio=zeta), force_amplitude=f0, frequency=r * wn
    )
    mf = closed_m(r, zeta)  # Rao eq. (3.30)
    assert res.frequency_ratio == pytest.approx(r, rel=1e-14)
    assert res.magnification_factor == pytest.approx(mf, rel=1e-12)
    assert res.amplitude == pytest.approx(f0 / k * mf, rel=1e-12)
    assert res.phase == pytest.approx(math.atan2(2 * zeta * r, 1 - r * r), rel=1e-12, abs=1e-15)
    tr = math.sqrt(1 + (2 * zeta * r) ** 2) * mf  # Rao chapter 9, force transmissibility
    assert res.transmissibility == pytest.approx(tr, rel=1e-12)
    assert res.transmitted_force == pytest.approx(f0 * tr, rel=1e-12)
    # 1 - tr cancels near tr = 1: 4.4e-16 seen (2 ulp of 1)
    assert res.isolation_efficiency == pytest.approx(1 - tr, rel=1e-12, abs=1e-14)
    assert res.force_amplitude == f0
    assert res.displacement_transmissibility is None and res.relative_amplitude is None


def test_undamped_steady_state_is_delta_over_one_minus_r2():
    # Rao eq. (3.6): X = delta_st / (1 - r^2), in phase below resonance, opposite above
    s = SDOF(mass=1, stiffness=100)
    below, above = (
        s.harmonic(force_amplitude=5, frequency=5),
        s.harmonic(force_amplitude=5, frequency=20),
    )
    assert below.amplitude == pytest.approx(0.05 / (1 - 0.25), rel=1e-14) and below.phase == 0.0
    assert above.amplitude == pytest.approx(0.05 / (4 - 1), rel=1e-14)
    assert above.phase == pytest.approx(math.pi, rel=1e-15)


def test_public_dimensionless_functions_match_closed_forms():
    r = np.array([0.0, 0.5, 1.0, math.sqrt(2), 3.0])
    zeta = np.array([[0.05], [0.5]])
    expected = 1 / np.sqrt((1 - r**2) ** 2 + (2 * zeta * r) ** 2)
    np.testing.assert_allclose(magnification_factor(r, zeta), expected, rtol=1e-14)
    np.testing.assert_allclose(
        transmissibility(r, zeta), np.sqrt(1 + (2 * zeta * r) ** 2) * expected, rtol=1e-14
    )
    np.testing.assert_allclose(phase_lag(r, zeta), np.arctan2(2 * zeta * r, 1 - r**2), rtol=1e-14)
    assert magnification_factor(1.0, 0.0) == np.inf and phase_lag(1.0, 0.0) == math.pi / 2


def test_near_resonance_keeps_its_digits():
    # 1 - r^2 formed as (1 - r)(1 + r) keeps its digits where 1 - r*r would lose 9 of them;
    # the reference is 1 - r^2 of the same float r in exact rational arithmetic
    r, zeta = 1 - 1e-9, 1e-10
    d = float(1 - Fraction(r) ** 2)
    assert float(magnification_factor(r, zeta)) == pytest.approx(
        1 / math.hypot(d, 2 * zeta * r), rel=1e-14
    )


# -- resonance, peak, half power (Rao 3.4) -------------------------------------------------
@pytest.mark.parametrize("zeta", [0.01, 0.1, 0.3, 0.7])
def test_resonance_peak_and_half_power(zeta):
    m, k, f0 = 4.0, 1600.0, 10.0
    wn = 20.0
    res = SDOF(mass=m, stiffness=k, damping_ratio=zeta).harmonic(force_amplitude=f0, frequency=7)
    # Rao eqs. (3.33), (3.34)
    assert res.resonance_frequency_rad_s == pytest.approx(
        wn * math.sqrt(1 - 2 * zeta**2), rel=1e-14
    )
    assert res.peak_magnification == pytest.approx(
        1 / (2 * zeta * math.sqrt(1 - zeta**2)), rel=1e-14
    )
    assert res.peak_amplitude == pytest.approx(f0 / k * res.peak_magnification, rel=1e-12)
    # the peak is a maximum of M: a dense grid does not exceed it
    grid = np.linspace(0, 3, 300_001)
    assert magnification_factor(grid, zeta).max() <= res.peak_magnification * (1 + 1e-12)
    # Rao eqs. (3.37), (3.38): Q = 1/(2 zeta), w2 - w1 = 2 zeta w_n
    assert res.quality_factor == pytest.approx(1 / (2 * zeta), rel=1e-14)
    assert res.bandwidth_rad_s == pytest.approx(2 * zeta * wn, rel=1e-14)
    w1, w2 = res.half_power_frequency_low_rad_s, res.half_power_frequency_high_rad_s
    assert w2 - w1 == pytest.approx(res.bandwidth_rad_s, rel=1e-12)
    # half power: the damper's power c w^2 X^2 / 2 is half its peak, F0^2 / 2c at w = w_n
    c = 2 * zeta * math.sqrt(k * m)
    for w in (w1, w2):
        x = f0 / k * closed_m(w / wn, zeta)
        assert 0.5 * c * w**2 * x**2 == pytest.approx(0.5 * f0**2 / (2 * c), rel=1e-12)
    # for small zeta these agree with Rao eq. (3.36), R^2 = 1 - 2 zeta^2 -+ 2 zeta sqrt(1 + zeta^2)
    if zeta <= 0.01:
        rao = math.sqrt(1 - 2 * zeta**2 - 2 * zeta * math.sqrt(1 + zeta**2))
        assert w1 / wn == pytest.approx(rao, rel=3 * zeta**2)


@pytest.mark.parametrize("zeta", [0.01, 0.1, 0.3, 1 / math.sqrt(8) - 1e-9, 0.5, 2.0])
def test_damper_and_amplitude_half_power_bands_are_distinct(zeta):
    # damper power c w^2 X^2 / 2 = F0^2 / 4c at w_n (sqrt(1 + zeta^2) -+ zeta); amplitude
    # X = X(w_n) / sqrt 2 at w^2 = w_n^2 (1 - 2 zeta^2 -+ 2 zeta sqrt(1 + zeta^2)) (Rao eq. 3.36)
    m, k, f0 = 4.0, 1600.0, 10.0
    wn, c = 20.0, 2 * zeta * math.sqrt(1600.0 * 4.0)
    res = SDOF(mass=m, stiffness=k, damping_ratio=zeta).harmonic(force_amplitude=f0, frequency=7)
    assert res.damper_half_power_frequency_low_rad_s == res.half_power_frequency_low_rad_s
    assert res.damper_half_power_frequency_high_rad_s == res.half_power_frequency_high_rad_s
    for w in (
        res.damper_half_power_frequency_low_rad_s,
        res.damper_half_power_frequency_high_rad_s,
    ):
        x = f0 / k * closed_m(w / wn, zeta)
        assert 0.5 * c * w**2 * x**2 == pytest.approx(f0**2 / (4 * c), rel=1e-12)
    x_wn = f0 / k / (2 * zeta)
    low, high = (
        res.amplitude_half_power_frequency_low_rad_s,
        res.amplitude_half_power_frequency_high_rad_s,
    )
    assert f0 / k * closed_m(high / wn, zeta) == pytest.approx(x_wn / math.sqrt(2), rel=1e-12)
    assert high**2 == pytest.approx(
        wn**2 * (1 - 2 * zeta**2 + 2 * zeta * math.sqrt(1 + zeta**2)), rel=1e-14
    )
    if zeta < 1 / math.sqrt(8):
        assert f0 / k * closed_m(low / wn, zeta) == pytest.approx(x_wn / math.sqrt(2), rel=1e-9)
        exact = (
            Fraction(1)
            - 2 * Fraction(zeta) ** 2
            - 2 * Fraction(zeta) * Fraction(math.sqrt(1 + zeta**2))
        )
        assert low**2 == pytest.approx(wn**2 * float(exact), rel=1e-9)
    else:
        assert low is None  # 1 - 2 zeta^2 - 2 zeta sqrt(1 + zeta^2) <= 0
    if zeta >= 0.1:  # beyond light damping the two bands differ
        assert abs((high - (low or 0.0)) - res.bandwidth_rad_s) > 1e-3 * res.bandwidth_rad_s


@pytest.mark.parametrize("zeta", [1 / math.sqrt(2) + 1e-12, 0.8, 1.0, 2.5])
def test_no_resonant_peak_above_one_over_root_two(zeta):
    res = SDOF(mass=1, stiffness=100, damping_ratio=zeta).harmonic(force_amplitude=1, frequency=10)
    assert res.resonance_frequency_rad_s is None and res.peak_magnification is None
    # no resonant peak: the largest amplitude is the static F0 / k, at w = 0
    assert res.peak_amplitude == pytest.approx(1 / 100, rel=1e-14)
    assert res.peak_amplitude_frequency_rad_s == 0.0
    out = res.to_dict()
    assert out["resonance_frequency_rad_s"] is None and out["peak_magnification"] is None


@pytest.mark.parametrize("zeta", [0.7, 1 / math.sqrt(2), 0.8, 2.0])
def test_peak_amplitude_over_frequency_at_and_above_one_over_root_two(zeta):
    # Rao eqs. (3.33)-(3.34): below zeta = 1/sqrt 2 the peak of M is 1 / (2 zeta sqrt(1 -
    # zeta^2)) at r = sqrt(1 - 2 zeta^2); at and above it dM/dr < 0 for r > 0, so the largest
    # X is F0 / k at w = 0 (both forms meet at zeta = 1/sqrt 2, where the peak is 1 at r = 0).
    # The unbalance's r^2 M rises to 1 as r -> infinity (Rao sec. 3.7) when zeta^2 >= 1/2.
    m, k, f0, me = 2.0, 800.0, 5.0, 0.01
    wn = 20.0
    system = SDOF(mass=m, stiffness=k, damping_ratio=zeta)
    res = system.harmonic(force_amplitude=f0, frequency=7)
    if zeta * zeta < 0.5:
        expected_r = math.sqrt(1 - 2 * zeta**2)
        expected = f0 / k / (2 * zeta * math.sqrt(1 - zeta**2))
    else:
        expected_r, expected = 0.0, f0 / k
    assert res.peak_amplitude == pytest.approx(expected, rel=1e-12)
    assert res.peak_amplitude_frequency_rad_s == pytest.approx(expected_r * wn, abs=1e-12)
    grid = np.linspace(0, 5, 500_001)
    assert f0 / k * magnification_factor(grid, zeta).max() <= res.peak_amplitude * (1 + 1e-12)
    sweep = system.frequency_sweep(force_amplitude=f0, points=11)
    assert sweep.peak_amplitude == pytest.approx(expected, rel=1e-12)
    unb = system.harmonic(unbalance=me, frequency=7)
    if zeta * zeta >= 0.5:
        assert unb.peak_amplitude == pytest.approx(me / m, rel=1e-14)
        assert unb.peak_amplitude_frequency_rad_s is None  # approached as w -> infinity
        curve = me / m * (grid * grid) * magnification_factor(grid, zeta)
        assert curve.max() <= unb.peak_amplitude


def test_undamped_system_has_resonance_at_wn_without_a_finite_peak():
    res = SDOF(mass=1, stiffness=100).harmonic(force_amplitude=1, frequency=3)
    assert res.resonance_frequency_rad_s == 10.0
    assert res.peak_magnification is None and res.quality_factor is None
    assert res.bandwidth_rad_s == 0.0


# -- undamped resonance (Rao 3.3) ----------------------------------------------------------
@pytest.mark.parametrize("offset", [0.0, 1e-13, -5e-13])
def test_undamped_resonance_grows_linearly(offset):
    m, k, f0 = 2.0, 200.0, 3.0
    wn = 10.0
    res = harmonic_response(
        SDOF(mass=m, stiffness=k), force_amplitude=f0, frequency=wn * (1 + offset), duration=5.0
    )
    assert res.resonant
    assert res.amplitude is None and res.magnification_factor is None
    assert res.phase == pytest.approx(math.pi / 2, rel=1e-15)
    assert res.resonant_growth_rate == pytest.approx(f0 * wn / (2 * k), rel=1e-12)
    # from rest: x = (F0 / 2k) (sin wn t - wn t cos wn t) (Rao eq. 3.15 for sin forcing)
    t = res.time
    expected = f0 / (2 * k) * (np.sin(wn * t) - wn * t * np.cos(wn * t))
    # an offset within the tolerance shifts the phase by |offset| w_n t at most
    tol = (1e-11 + 2 * abs(offset) * wn * t[-1]) * np.abs(expected).max()
    np.testing.assert_allclose(res.displacement, expected, rtol=0, atol=tol)
    np.testing.assert_allclose(
        res.steady_state,
        -res.resonant_growth_rate * t * np.cos(res.frequency_rad_s * t),
        atol=1e-12,
    )
    out = res.to_dict()
    json.dumps(out, allow_nan=False)
    assert out["amplitude"] is None and out["resonant_growth_rate"] == pytest.approx(0.075)


@pytest.mark.parametrize("offset", [1e-10, -1e-7, 1e-4])
def test_response_is_continuous_through_undamped_resonance(offset):
    """Near resonance the beat response tends to the resonant one, without cancellation."""
    s = SDOF(mass=1, stiffness=100)
    exact = s.harmonic(force_amplitude=1, frequency=10, duration=3.0, points=301)
    near = s.harmonic(force_amplitude=1, frequency=10 * (1 + offset), duration=3.0, points=301)
    assert not near.resonant and near.amplitude == pytest.approx(0.01 / abs(offset * (2 + offset)))
    scale = np.abs(exact.displacement).max()
    np.testing.assert_allclose(near.displacement, exact.displacement, atol=50 * abs(offset) * scale)
    ref = expm_forced(1, 0, 100, 1, 0, 10 * (1 + offset), 0, 0, near.time[::30])
    np.testing.assert_allclose(near.displacement[::30], ref[0], rtol=0, atol=1e-11 * scale)


@pytest.mark.parametrize("zeta", [0.0, 0.3, 1 - 1e-9, 1.0, 1 + 1e-9, 3.0, 50.0])
@pytest.mark.parametrize("r", [1e-3, 0.5, 1.0, 2.0, 10.0])
def test_forced_response_from_rest_for_every_damping_class(zeta, r):
    """harmonic_from_rest: F_s sin wt + F_c cos wt from rest, against the matrix exponential
    of the state equations (expm_forced), through resonance and critical damping, to 1e-9
    of the largest value: scipy's expm is itself 1e-11 off at w t = 630 (zeta = 3, r = 10,
    against mpmath below)."""
    m, k = 2.0, 800.0
    c, w = 2 * zeta * math.sqrt(k * m), r * 20.0
    t = np.linspace(0.0, 10 * 2 * math.pi / min(w, 20.0) if r > 0.01 else 5.0, 201)
    x, v = harmonic_from_rest(m, c, k, 3.0 + 1.5j, w, t)
    ref = expm_forced(m, c, k, 3.0, 1.5, w, 0.0, 0.0, t)
    np.testing.assert_allclose(x, ref[0], rtol=0, atol=1e-9 * np.abs(ref[0]).max())
    np.testing.assert_allclose(v, ref[1], rtol=0, atol=1e-9 * np.abs(ref[1]).max())


def test_forced_response_from_rest_to_round_off():
    """The case where scipy's expm is least accurate, against a 40-digit matrix exponential
    (mpmath): within 1e-12 of the largest value (3e-14 and 7e-14 seen)."""
    mp = pytest.importorskip("mpmath")
    m, k, c, w = 2.0, 800.0, 2 * 3.0 * math.sqrt(1600.0), 200.0
    t = np.linspace(0.0, 10 * 2 * math.pi / 20.0, 21)
    x, v = harmonic_from_rest(m, c, k, 3.0 + 1.5j, w, t)
    a = mp.matrix([[0, 1, 0, 0], [-k / m, -c / m, 3.0 / m, 1.5 / m], [0, 0, 0, w], [0, 0, -w, 0]])
    with mp.workdps(40):
        ref = np.array(
            [[float(e) for e in (mp.expm(a * ti) * mp.matrix([0, 0, 0, 1]))[:2]] for ti in t]
        ).T
    np.testing.assert_allclose(x, ref[0], rtol=0, atol=1e-12 * np.abs(ref[0]).max())
    np.testing.assert_allclose(v, ref[1], rtol=0, atol=1e-12 * np.abs(ref[1]).max())


@pytest.mark.parametrize("zeta", [1e-300, 1e-12, 1e-9, 1e-6])
@pytest.mark.parametrize("r", [1.0, 1 - 1e-9, 1 + 1e-5])
def test_light_damping_near_resonance_keeps_every_digit(zeta, r):
    """With zeta -> 0 the steady amplitude F0 / (2 zeta k) dwarfs the response of the first
    periods, which tends to the undamped growth (F0 / 2k)(sin w_n t - w_n t cos w_n t) (Rao
    section 3.3). Split into steady state and transient, the two cancel: at zeta = 1e-12 only
    about 5 digits were left, at 1e-300 the steady state overflowed. Against the matrix
    exponential of the state equations (expm_forced), to 1e-10 of the amplitude (1.4e-13 seen)."""
    s = SDOF(mass=1.0, stiffness=100.0, damping_ratio=zeta)
    res = s.harmonic(
        force_amplitude=1.0, frequency=10.0 * r, duration=3.0, initial_velocity=0.1, points=301
    )
    ref = expm_forced(1.0, s.c, 100.0, 1.0, 0.0, 10.0 * r, 0.0, 0.1, res.time)
    scale = np.abs(ref[0]).max()
    np.testing.assert_allclose(res.displacement, ref[0], rtol=0, atol=1e-10 * scale)
    np.testing.assert_allclose(res.velocity, ref[1], rtol=0, atol=1e-10 * scale * 10.0)
    if zeta <= 1e-12 and r == 1.0:  # the damping changes it by zeta w_n t <= 3e-11 (1.4e-11 seen)
        t = res.time
        undamped = 0.01 / 2 * (np.sin(10 * t) - 10 * t * np.cos(10 * t)) + 0.01 * np.sin(10 * t)
        np.testing.assert_allclose(res.displacement, undamped, rtol=0, atol=1e-9 * scale)


# -- total response solves the equation of motion ------------------------------------------
EXCITATION = st.sampled_from(["force", "base", "unbalance"])


@settings(max_examples=40, deadline=None)
@given(
    m=st.floats(0.5, 50),
    k=st.floats(10, 1e4),
    zeta=st.one_of(st.just(0.0), st.just(1.0), st.floats(0, 3).filter(lambda z: z > 1e-300)),
    ratio=st.floats(0.05, 4),
    x0=st.floats(-0.1, 0.1),
    v0=st.floats(-1, 1),
    kind=EXCITATION,
)
# found by hypothesis: every sample near a zero of the free response (failed with the
# samples' largest value as the scale); resonance with the least damping the strategy draws
# (the steady state plus a cancelling transient overflowed)
@example(m=17.75, k=10.0, zeta=0.0, ratio=0.05, x0=0.0, v0=1.0, kind="unbalance")
@example(m=1.0, k=10.0, zeta=1.0000000000000002e-300, ratio=1.0, x0=0.0, v0=0.0, kind="force")
def test_total_response_solves_the_equation_of_motion(m, k, zeta, ratio, x0, v0, kind):
    """x(t) equals the exact matrix exponential of the forced state equations, from x0, v0."""
    system = SDOF(mass=m, stiffness=k, damping_ratio=zeta)
    wn, c = math.sqrt(k / m), system.c
    w = ratio * wn
    size = {"force": 2.0, "base": 0.01, "unbalance": 0.05}[kind]
    key = {"force": "force_amplitude", "base": "base_amplitude", "unbalance": "unbalance"}[kind]
    periods = 2 * math.pi / min(w, wn)
    res = system.harmonic(
        **{key: size},
        frequency=w,
        initial_displacement=x0,
        initial_velocity=v0,
        duration=3 * periods,
        points=9,
    )
    fs, fc = {
        "force": (size, 0.0),
        "base": (k * size, c * w * size),
        "unbalance": (size * w * w, 0.0),
    }[kind]
    ref = expm_forced(m, c, k, fs, fc, w, x0, v0, res.time)
    # the response's amplitude, from 8 points a natural period: the 9 samples can all fall
    # near its zeros (w = wn / 20: 7.5 periods apart), and round-off scales with the amplitude
    dense = np.linspace(0.0, res.time[-1], 8 * math.ceil(res.time[-1] * wn / (2 * math.pi)) + 1)
    scale = np.abs(expm_forced(m, c, k, fs, fc, w, x0, v0, dense)[0]).max() + 1e-300
    np.testing.assert_allclose(
        res.displacement, ref[0], rtol=0, atol=1e-8 * scale
    )  # expm reference: ~1e-9 of the amplitude
    np.testing.assert_allclose(
        res.velocity, ref[1], rtol=0, atol=1e-8 * np.abs(ref[1]).max() + 1e-8 * scale * wn
    )
    assert res.displacement[0] == pytest.approx(x0, abs=1e-12 * scale + 1e-15)
    assert res.velocity[0] == pytest.approx(v0, abs=1e-12 * scale * wn + 1e-15)


def test_steady_state_is_what_remains_after_the_transient():
    res = SDOF(mass=1, stiffness=100, damping_ratio=0.2).harmonic(
        force_amplitude=1, frequency=7, initial_displacement=0.05, duration=20, points=2001
    )
    assert abs(res.displacement[-1] - res.steady_state[-1]) < 1e-15
    assert res.includes_transient


# -- base excitation (Rao 3.6) -------------------------------------------------------------
@pytest.mark.parametrize("r", [0.2, 0.9, 1.0, math.sqrt(2), 2.5])
@pytest.mark.parametrize("zeta", [0.0, 0.05, 0.4, 1.5])
def test_base_excitation_closed_forms(r, zeta):
    if zeta == 0 and r == 1.0:
        return
    m, k, y = 1200.0, 4.0e5, 0.05
    wn = math.sqrt(k / m)
    res = SDOF(mass=m, stiffness=k, damping_ratio=zeta).harmonic(base_amplitude=y, frequency=r * wn)
    q = 2 * zeta * r
    td = math.sqrt((1 + q * q) / ((1 - r * r) ** 2 + q * q))  # Rao eq. (3.68)
    assert res.displacement_transmissibility == pytest.approx(td, rel=1e-12)
    assert res.amplitude == pytest.approx(y * td, rel=1e-12)
    # Rao eq. (3.69): phi = atan(2 zeta r^3 / (1 - r^2 + (2 zeta r)^2)), in [0, pi]
    assert res.phase == pytest.approx(
        math.atan2(2 * zeta * r**3, 1 - r * r + q * q), rel=1e-12, abs=1e-14
    )
    # Rao eq. (3.73): F_T / (k Y) = r^2 X / Y; eq. (3.75): Z = Y r^2 M
    assert res.force_transmissibility == pytest.approx(r * r * td, rel=1e-12)
    assert res.transmitted_force == pytest.approx(k * y * r * r * td, rel=1e-12)
    assert res.transmitted_force == pytest.approx(m * (r * wn) ** 2 * res.amplitude, rel=1e-12)
    assert res.relative_amplitude == pytest.approx(y * r * r * closed_m(r, zeta), rel=1e-12)
    assert res.relative_phase == pytest.approx(math.atan2(q, 1 - r * r), rel=1e-12, abs=1e-15)
    assert res.force_amplitude is None


@pytest.mark.parametrize("zeta", [0.05, 0.2, 0.5, 1.0])
def test_base_peak(zeta):
    # Rao section 3.6: the peak of X/Y is at r = (1 / 2 zeta) sqrt(sqrt(1 + 8 zeta^2) - 1)
    res = SDOF(mass=1, stiffness=1, damping_ratio=zeta).harmonic(base_amplitude=1, frequency=0.5)
    rp = math.sqrt(math.sqrt(1 + 8 * zeta**2) - 1) / (2 * zeta)
    assert res.peak_amplitude_frequency_rad_s == pytest.approx(rp, rel=1e-12)
    grid = np.linspace(0.01, 3, 200_001)
    assert transmissibility(grid, zeta).max() <= res.peak_amplitude * (1 + 1e-12)
    assert res.peak_amplitude == pytest.approx(float(transmissibility(rp, zeta)), rel=1e-12)


# -- rotating unbalance (Rao 3.7) ----------------------------------------------------------
@pytest.mark.parametrize("r", [0.3, 1.0, 3.0])
@pytest.mark.parametrize("zeta", [0.1, 0.6])
def test_unbalance_closed_forms(r, zeta):
    m, k, me = 250.0, 1e6, 0.005
    wn = math.sqrt(k / m)
    res = SDOF(mass=m, stiffness=k, damping_ratio=zeta).harmonic(unbalance=me, frequency=r * wn)
    norm = r * r * closed_m(r, zeta)  # Rao eq. (3.80): M X / (m e)
    assert res.normalized_amplitude == pytest.approx(norm, rel=1e-12)
    assert res.amplitude == pytest.approx(me / m * norm, rel=1e-12)
    assert res.force_amplitude == pytest.approx(me * (r * wn) ** 2, rel=1e-12)
    assert res.phase == pytest.approx(math.atan2(2 * zeta * r, 1 - r * r), rel=1e-12)
    tr = math.sqrt(1 + (2 * zeta * r) ** 2) * closed_m(r, zeta)
    assert res.transmitted_force == pytest.approx(me * (r * wn) ** 2 * tr, rel=1e-12)
    # the peak of r^2 M: r = 1 / sqrt(1 - 2 zeta^2), value 1 / (2 zeta sqrt(1 - zeta^2))
    if zeta < 1 / math.sqrt(2):
        assert res.peak_amplitude_frequency_rad_s == pytest.approx(
            wn / math.sqrt(1 - 2 * zeta**2), rel=1e-12
        )
        assert res.peak_amplitude == pytest.approx(
            me / m / (2 * zeta * math.sqrt(1 - zeta**2)), rel=1e-12
        )


def test_machine_on_isolator_efficiency():
    # Rao chapter 9: undamped isolator, TR = 1 / (r^2 - 1); r^2 = 11 gives TR = 0.1, 90 %
    res = SDOF(mass=1, stiffness=1).harmonic(force_amplitude=200, frequency=math.sqrt(11))
    assert res.transmissibility == pytest.approx(0.1, rel=1e-12)
    assert res.isolation_efficiency == pytest.approx(0.9, rel=1e-12)
    assert res.transmitted_force == pytest.approx(20.0, rel=1e-12)


# -- Coulomb friction (Den Hartog 1931, exact; Rao, equivalent viscous damping) -------------
def stick_slip(m, c, k, friction, f0, w, periods):
    """An event-driven simulation, independent of aerovib: m x'' + c x' + k x + F sgn x' =
    f0 sin(w t) from rest, DOP853 between the stops x' = 0; at a stop the mass sticks while
    |f0 sin(w t) - k x| <= F (static and kinetic friction equal). Returns the last period's
    samples (t, x, x') and the time it spent stuck during that period."""
    period = 2 * math.pi / w
    end, t, x, v, direction, stuck = periods * period, 0.0, 0.0, 0.0, 0, 0.0
    ts, xs, vs = [], [], []
    while t < end - 1e-12:
        if direction == 0:  # stuck: until the applied force overcomes the friction
            grid = np.linspace(t, min(end, t + period), 4001)
            g = np.abs(f0 * np.sin(w * grid) - k * x) - friction
            over = np.flatnonzero(g > 0)
            if not over.size:
                stuck += grid[-1] - max(t, end - period) if grid[-1] > end - period else 0.0
                t = grid[-1]
                continue
            i = over[0]
            before = t
            if i > 0:
                t = scipy.optimize.brentq(
                    lambda s, x=x: abs(f0 * math.sin(w * s) - k * x) - friction,
                    grid[i - 1],
                    grid[i],
                    xtol=1e-15,
                )
            if t > end - period:
                stuck += t - max(before, end - period)
            direction = 1 if f0 * math.sin(w * t) - k * x > 0 else -1
            continue
        s = direction

        def rhs(tt, y, s=s):
            return [y[1], (f0 * math.sin(w * tt) - k * y[0] - c * y[1] - s * friction) / m]

        def stop(tt, y):
            return y[1]

        stop.terminal, stop.direction = True, -s
        sol = scipy.integrate.solve_ivp(
            rhs, (t, end), [x, v], method="DOP853", events=stop, rtol=1e-13, atol=1e-16,
            dense_output=True,
        )  # fmt: skip
        last = sol.t_events[0][0] if sol.t_events[0].size else sol.t[-1]
        if last > end - period:
            sample = np.linspace(max(t, end - period), last, 400)
            y = sol.sol(sample)
            ts.append(sample), xs.append(y[0]), vs.append(y[1])
        x, v = sol.sol(last)
        t = last
        if sol.t_events[0].size:
            v = 0.0
            f = f0 * math.sin(w * t) - k * x
            direction = 0 if abs(f) <= friction else (1 if f > 0 else -1)
    return np.concatenate(ts), np.concatenate(xs), np.concatenate(vs), stuck


def den_hartog(r, beta):
    """Den Hartog (1931), continuous motion without viscous damping: X k / F0 =
    sqrt(V0^2 - beta^2 U^2), V0 = 1 / (1 - r^2), U = sin(pi/r) / (r (1 + cos(pi/r)))."""
    u = math.sin(math.pi / r) / (r * (1 + math.cos(math.pi / r)))
    return math.sqrt(1 / (1 - r * r) ** 2 - beta**2 * u**2)


@pytest.mark.parametrize("r", [0.5, 0.6, 0.8, 1.5, 3.0])
def test_coulomb_friction_exact_and_equivalent_viscous(r):
    m, k, f0, friction = 10.0, 1000.0, 100.0, 20.0
    wn = 10.0
    res = SDOF(mass=m, stiffness=k, friction_force=friction).harmonic(
        force_amplitude=f0, frequency=r * wn
    )
    assert res.amplitude == pytest.approx(f0 / k * den_hartog(r, friction / f0), rel=1e-12)
    assert res.magnification_factor == pytest.approx(res.amplitude * k / f0, rel=1e-14)
    # the equivalent viscous approximation, under its own name (Rao, forced vibration with
    # Coulomb damping): X = (F0/k) sqrt(1 - b^2) / |1 - r^2|, b = 4F / (pi F0)
    b = 4 * friction / (math.pi * f0)
    x_eq = f0 / k * math.sqrt(1 - b * b) / abs(1 - r * r)
    assert res.equivalent_viscous_amplitude == pytest.approx(x_eq, rel=1e-12)
    ceq = 4 * friction / (math.pi * r * wn * x_eq)
    assert res.equivalent_damping == pytest.approx(ceq, rel=1e-12)
    viscous = SDOF(mass=m, stiffness=k, damping=ceq).harmonic(force_amplitude=f0, frequency=r * wn)
    assert viscous.amplitude == pytest.approx(x_eq, rel=1e-10)
    assert res.friction_force_limit == pytest.approx(math.pi * f0 / 4, rel=1e-14)
    # without viscous damping the force on the base peaks at a turning point: k X + F
    assert res.transmitted_force == pytest.approx(k * res.amplitude + friction, rel=1e-12)
    assert not res.includes_transient
    np.testing.assert_array_equal(res.displacement, res.steady_state)
    assert np.max(np.abs(res.displacement)) <= res.amplitude * (1 + 1e-12)


def test_coulomb_issue_case_is_den_hartogs_not_the_approximation():
    # 10 kg, 1 kN/m, 20 N friction, 100 N at 6 rad/s: exact 0.155060 m, approximate 0.151099
    # r = 6/10 = 0.6, F/F0 = 0.2: exact X = (F0/k) den_hartog(0.6, 0.2) (Den Hartog 1931, above);
    # approximate X = (F0/k) sqrt(1 - b^2)/(1 - r^2), b = 4F/(pi F0) = 0.8/pi (Rao, equivalent
    # viscous damping for Coulomb friction) = 0.1 sqrt(1 - 0.0648)/0.64 = 0.151099
    res = SDOF(mass=10, stiffness=1000, friction_force=20).harmonic(
        force_amplitude=100, frequency=6
    )
    assert res.amplitude == pytest.approx(0.1550602854686835, rel=1e-12)
    assert res.equivalent_viscous_amplitude == pytest.approx(0.151099037076973, rel=1e-12)


@pytest.mark.parametrize(("zeta", "w"), [(0.0, 6.0), (0.1, 6.0), (0.2, 14.0)])
def test_coulomb_friction_against_an_event_driven_simulation(zeta, w):
    m, k, f0, friction = 10.0, 1000.0, 100.0, 20.0
    s = SDOF(mass=m, stiffness=k, damping_ratio=zeta, friction_force=friction)
    res = s.harmonic(force_amplitude=f0, frequency=w, points=4001)
    t, x, v, stuck = stick_slip(m, s.c, k, friction, f0, w, 30)
    assert stuck == 0.0
    assert np.max(x) == pytest.approx(res.amplitude, rel=1e-9)
    assert -np.min(x) == pytest.approx(res.amplitude, rel=1e-9)
    # the phase: the displacement's peak (a stop, x' = 0) lags the force's peak by phi
    lag = (w * t[np.argmax(x)] - math.pi / 2) % (2 * math.pi)
    assert lag == pytest.approx(res.phase % (2 * math.pi), abs=1e-7)
    # the whole steady history, and the force on the base k x + c x' + F sgn x'
    period = 2 * math.pi / w
    shifted = s.harmonic(force_amplitude=f0, frequency=w, duration=t[-1], points=2)
    assert shifted.amplitude == res.amplitude
    from aerovib.sdof.forced import _coulomb_history

    xs, vs = _coulomb_history(w / 10.0, zeta, friction / f0, 10.0 * t)
    np.testing.assert_allclose(f0 / k * xs, x, rtol=0, atol=1e-9 * res.amplitude)
    np.testing.assert_allclose(f0 / k * 10.0 * vs, v, rtol=0, atol=1e-9 * res.amplitude * w)
    force = k * x + s.c * v + friction * np.sign(v)
    assert np.max(np.abs(force)) <= res.transmitted_force * (1 + 1e-9)
    assert np.max(np.abs(force)) == pytest.approx(res.transmitted_force, rel=1e-4)
    assert t[-1] - t[0] == pytest.approx(period, rel=1e-9)


def test_coulomb_stick_slip_region_is_refused_and_the_simulation_sticks():
    m, k, f0, friction = 10.0, 1000.0, 100.0, 20.0
    s = SDOF(mass=m, stiffness=k, friction_force=friction)
    # at 3 rad/s (r = 0.3) the mass sticks during part of each cycle
    with pytest.raises(AnalysisError, match=r"sticks during part of each cycle.*equivalent"):
        s.harmonic(force_amplitude=f0, frequency=3)
    assert stick_slip(m, 0.0, k, friction, f0, 3.0, 20)[3] > 0.1
    # Den Hartog's boundary lies between r = 0.425 and 0.43 for beta = 0.2: the simulation
    # sticks just below it and moves without stopping just above
    sweep = s.frequency_sweep(force_amplitude=f0, frequency_min=4.25, frequency_max=4.3, points=2)
    assert sweep.stick_slip.tolist() == [True, False]
    assert math.isnan(sweep.amplitude[0]) and np.isfinite(sweep.amplitude[1])
    assert stick_slip(m, 0.0, k, friction, f0, 4.25, 30)[3] > 0.01
    _, x, _, stuck = stick_slip(m, 0.0, k, friction, f0, 4.3, 30)
    assert stuck == 0.0 and np.max(x) == pytest.approx(sweep.amplitude[1], rel=1e-8)
    # F >= pi F0 / 4: neither motion exists
    with pytest.raises(AnalysisError, match=r"needs F < pi F0 / 4 = 7\.85398"):
        SDOF(mass=1, stiffness=100, friction_force=8).harmonic(force_amplitude=10, frequency=5)


def test_coulomb_with_viscous_damping_balances_energy():
    # the equivalent viscous approximation: X^2 (k - m w^2)^2 + (c w X + 4F/pi)^2 = F0^2
    m, k, zeta, f0, friction, w = 2.0, 800.0, 0.05, 40.0, 6.0, 20.0
    s = SDOF(mass=m, stiffness=k, damping_ratio=zeta, friction_force=friction)
    res = s.harmonic(force_amplitude=f0, frequency=w)
    x = res.equivalent_viscous_amplitude
    assert (x * (k - m * w * w)) ** 2 + (
        s.c * w * x + 4 * friction / math.pi
    ) ** 2 == pytest.approx(f0**2, rel=1e-12)
    # the exact motion's energy balance over a cycle: the force's work pi F0 X sin(phi_1)
    # equals friction 4 F X plus the damper's c w^2 int x'^2; checked on the history
    t = np.linspace(0, 2 * math.pi / w, 20001)
    from aerovib.sdof.forced import _coulomb_history

    xs, vs = _coulomb_history(w / 20.0, zeta, friction / f0, 20.0 * t)
    xs, vs = f0 / k * xs, f0 / k * 20.0 * vs
    work = scipy.integrate.simpson(f0 * np.sin(w * t) * vs, x=t)
    loss = 4 * friction * res.amplitude + s.c * scipy.integrate.simpson(vs * vs, x=t)
    assert work == pytest.approx(loss, rel=1e-6)
    assert np.max(np.abs(xs)) == pytest.approx(res.amplitude, rel=1e-6)


def test_coulomb_friction_at_undamped_resonance_is_unbounded():
    res = SDOF(mass=1, stiffness=100, friction_force=1).harmonic(force_amplitude=10, frequency=10)
    b = 4 / (math.pi * 10)
    assert res.resonant and res.amplitude is None
    assert res.resonant_growth_rate == pytest.approx((1 - b) * 10 * 10 / 200, rel=1e-12)


def test_coulomb_friction_with_unbalance_depends_on_speed():
    s = SDOF(mass=10, stiffness=1e4, friction_force=1.0)
    sweep = s.frequency_sweep(unbalance=0.01, frequency_min=1, frequency_max=100, points=100)
    # the force m0 e w^2 exceeds 4F/pi only above w = sqrt(4F / (pi m0 e)) = 11.28 rad/s:
    # below it neither motion exists; the exact one sticks a little above it too
    w_min = math.sqrt(4 / (math.pi * 0.01))
    w = sweep.frequency_rad_s
    assert np.all(np.isnan(sweep.equivalent_viscous_amplitude[w < w_min]))
    assert np.all(np.isfinite(sweep.equivalent_viscous_amplitude[w > w_min * 1.001]))
    assert np.all(sweep.stick_slip[w < w_min])
    np.testing.assert_array_equal(np.isnan(sweep.amplitude), sweep.stick_slip)
    assert not np.any(sweep.stick_slip[w > 2 * w_min])
    # each exact point is the harmonic analysis at that speed (beta = F / (m0 e w^2))
    j = int(np.flatnonzero(~sweep.stick_slip)[0]) + 3
    one = s.harmonic(unbalance=0.01, frequency=w[j])
    assert one.amplitude == pytest.approx(sweep.amplitude[j], rel=1e-12)


# -- rotational systems --------------------------------------------------------------------
def test_rotational_system_takes_a_torque():
    s = SDOF(
        coordinate="rotation", inertia="0.5 kg m^2", stiffness="200 N m/rad", damping_ratio=0.1
    )
    res = s.harmonic(force_amplitude="10 N m", frequency=10, initial_displacement="0.01 rad")
    assert res.amplitude == pytest.approx(10 / 200 * closed_m(0.5, 0.1), rel=1e-12)
    rows = dict((k, v) for k, v, _ in res.summary())
    # 0.0661 rad with its SI prefix (66.0819 mrad), never a length
    assert rows["amplitude"].endswith(" mrad") and rows["transmitted_force"].endswith(" N m")
    with pytest.raises(ModelError, match="force_amplitude: must be a torque"):
        s.harmonic(force_amplitude="10 N", frequency=10)


# -- frequency sweep -----------------------------------------------------------------------
def test_sweep_equals_harmonic_at_each_frequency():
    s = SDOF(mass=3, stiffness=1200, damping_ratio=0.15)
    for key, size in [("force_amplitude", 5.0), ("base_amplitude", 0.01), ("unbalance", 0.02)]:
        sweep = s.frequency_sweep(**{key: size}, frequency_min=1, frequency_max=60, points=7)
        for i, w in enumerate(sweep.frequency_rad_s):
            one = s.harmonic(**{key: size}, frequency=w)
            assert sweep.amplitude[i] == pytest.approx(one.amplitude, rel=1e-13)
            assert sweep.phase[i] == pytest.approx(one.phase, rel=1e-13)
            assert sweep.transmissibility[i] == pytest.approx(one.transmissibility, rel=1e-13)
            assert sweep.transmitted_force[i] == pytest.approx(one.transmitted_force, rel=1e-13)


def test_sweep_family_shapes_and_json():
    s = SDOF(mass=1, stiffness=100, damping_ratio=0.3)
    sweep = s.frequency_sweep(
        force_amplitude=1, damping_ratios=[0, 0.1, 0.5, 1.0], points=301, spacing="linear"
    )
    assert sweep.amplitude.shape == (4, 301)
    assert sweep.frequency_rad_s[0] == 0 and sweep.frequency_rad_s[-1] == pytest.approx(30)
    out = sweep.to_dict()
    text = json.dumps(out, allow_nan=False)
    assert len(out["amplitude"]) == 4 and len(out["amplitude"][0]) == 301
    assert out["peak_magnification"][0] is None  # undamped: no finite peak
    assert out["resonance_frequency_rad_s"][3] is None  # zeta = 1 > 1/sqrt 2
    assert out["peak_magnification"][1] == pytest.approx(1 / (2 * 0.1 * math.sqrt(0.99)))
    assert "Infinity" not in text
    assert sweep.isolation_frequency_rad_s == pytest.approx(10 * math.sqrt(2), rel=1e-15)


def test_sweep_log_spacing_and_defaults():
    s = SDOF(mass=1, stiffness=100, damping_ratio=0.05)
    sweep = s.frequency_sweep(base_amplitude="1 mm", spacing="log", points=5)
    np.testing.assert_allclose(sweep.frequency_rad_s, [1, math.sqrt(10), 10, math.sqrt(1000), 100])
    assert sweep.relative_amplitude is not None and sweep.damping_ratio == 0.05


@settings(max_examples=50, deadline=None)
@given(zeta=st.floats(0, 20))
def test_transmissibility_is_one_at_root_two_for_every_zeta(zeta):
    s = SDOF(mass=1, stiffness=1, damping_ratio=zeta)
    sweep = s.frequency_sweep(
        force_amplitude=1, frequency_min=1, frequency_max=2, points=3, spacing="log"
    )  # the middle point is sqrt 2
    assert sweep.transmissibility[1] == pytest.approx(1.0, rel=1e-12)
    base = s.harmonic(base_amplitude=1, frequency=math.sqrt(2))
    assert base.displacement_transmissibility == pytest.approx(1.0, rel=1e-12)


@settings(max_examples=50, deadline=None)
@given(zeta=st.floats(1e-3, 0.7))
def test_sweep_peak_equals_peak_magnification(zeta):
    s = SDOF(mass=2, stiffness=50, damping_ratio=zeta)
    wp = 5 * math.sqrt(1 - 2 * zeta**2)
    sweep = s.frequency_sweep(
        force_amplitude=1, frequency_min=wp * (1 - 1e-3), frequency_max=wp * (1 + 1e-3), points=3
    )
    assert sweep.magnification_factor.max() == pytest.approx(sweep.peak_magnification, rel=1e-12)
    assert np.argmax(sweep.magnification_factor) == 1
    assert sweep.resonance_frequency_rad_s == pytest.approx(wp, rel=1e-14)


def test_sweep_of_a_million_frequencies_is_one_array_operation():
    s = SDOF(mass=1, stiffness=100, damping_ratio=0.02)
    sweep = s.frequency_sweep(force_amplitude=1, frequency_max=100, points=1_000_000)
    assert sweep.amplitude.shape == (1_000_000,)
    assert np.nanmax(sweep.magnification_factor) == pytest.approx(
        sweep.peak_magnification, rel=1e-6
    )


# -- plots ---------------------------------------------------------------------------------
def test_plots_draw():
    s = SDOF(mass=1, stiffness=100, damping_ratio=0.1)
    for res in [
        s.harmonic(force_amplitude=1, frequency=5),
        SDOF(mass=1, stiffness=100).harmonic(force_amplitude=1, frequency=10),
        s.harmonic(base_amplitude=0.01, frequency=30),
        SDOF(mass=1, stiffness=100, friction_force=0.1).harmonic(unbalance=0.01, frequency=20),
        s.frequency_sweep(unbalance=0.01, spacing="log", damping_ratios=[0, 0.2]),
        SDOF(mass=1, stiffness=100).frequency_sweep(base_amplitude=0.01),
    ]:
        for name, plot in res.figures().items():
            ax = plot(None)
            assert ax.has_data(), name


# -- model files and their errors ----------------------------------------------------------
MODEL = """
[model]
title = "t"
[system]
kind = "sdof"
mass = "10 kg"
stiffness = "4 kN/m"
damping_ratio = 0.1
[[analysis]]
kind = "{kind}"
{settings}
"""


def model(settings, kind="harmonic", system=""):
    text = MODEL.format(kind=kind, settings=settings)
    if system:
        text = text.replace("damping_ratio = 0.1", system)
    return loads(text)


def test_model_file_runs_and_gives_the_closed_form():
    m = model('force_amplitude = "100 N"\nfrequency = "10 rad/s"\ninitial_displacement = "1 mm"')
    result = run(m).to_dict()
    res = result["analyses"][0]["results"]
    assert res["amplitude"] == pytest.approx(100 / 4000 * closed_m(0.5, 0.1), rel=1e-12)
    json.dumps(result, allow_nan=False)


@pytest.mark.parametrize(
    ("settings", "kind", "key", "message"),
    [
        ('frequency = "10 rad/s"', "harmonic", "force_amplitude", "is required: give one of"),
        (
            'force_amplitude = 1\nbase_amplitude = "1 mm"\nfrequency = 3',
            "harmonic",
            "base_amplitude",
            "give one forcing only",
        ),
        (
            'force_amplitude = 1\nfrequency = "-3 rad/s"',
            "harmonic",
            "frequency",
            "must be positive",
        ),
        ("force_amplitude = 1\nfrequency = 0", "harmonic", "frequency", "must be positive"),
        ("force_amplitude = 1", "harmonic", "frequency", "is required"),
        (
            'force_amplitude = "1 kg"\nfrequency = 3',
            "harmonic",
            "force_amplitude",
            "must be a force",
        ),
        ("force_amplitude = -1\nfrequency = 3", "harmonic", "force_amplitude", "must be positive"),
        (
            'unbalance = "2 N"\nfrequency = 3',
            "harmonic",
            "unbalance",
            "must be a mass times length",
        ),
        ("force_amplitude = 1\nfrequency = 3\npoints = 1", "harmonic", "points", "at least 2"),
        (
            "force_amplitude = 1\nfrequncy_max = 3",
            "frequency_sweep",
            "frequncy_max",
            "did you mean 'frequency_max'",
        ),
        ("force_amplitude = 1\nspacing = 'cubic'", "frequency_sweep", "spacing", "must be one of"),
        (
            "force_amplitude = 1\ndamping_ratios = [0.1, -0.2]",
            "frequency_sweep",
            "damping_ratios[1]",
            "must not be negative",
        ),
        (
            "force_amplitude = 1\nfrequency_min = -1",
            "frequency_sweep",
            "frequency_min",
            "must not be negative",
        ),
        ("force_amplitude = 1\npoints = 1.5", "frequency_sweep", "points", "must be an integer"),
    ],
)
def test_model_file_errors_name_the_key(settings, kind, key, message):
    with pytest.raises(ModelError) as info:
        run(model(settings, kind))
    problems = info.value.problems
    assert len(problems) == 1, problems
    assert problems[0].key == f"[analysis.0].{key}"
    assert message in problems[0].message
    assert "\n" not in str(info.value)


@pytest.mark.parametrize(
    ("settings", "kind", "system", "key", "message"),
    [
        (
            "force_amplitude = 1\nfrequency_min = 0\nspacing = 'log'",
            "frequency_sweep",
            "",
            "frequency_min",
            "must be positive with spacing = 'log'",
        ),
        (
            "force_amplitude = 1\nfrequency_min = 50\nfrequency_max = 40",
            "frequency_sweep",
            "",
            "frequency_max",
            "must be greater than frequency_min",
        ),
        (
            "force_amplitude = 1\nfrequency_min = 100",
            "frequency_sweep",
            "",
            "frequency_max",
            "must be greater than frequency_min (100 rad/s) (got 60 rad/s)",
        ),
        (
            "force_amplitude = 1\nfrequency = 3",
            "harmonic",
            'damping = "-1 N s/m"',
            "",
            "needs a system with non-negative damping",
        ),
        (
            "base_amplitude = 0.01\nfrequency = 3",
            "harmonic",
            'friction_force = "1 N"',
            "base_amplitude",
            "is not supported with Coulomb friction",
        ),
        (
            "force_amplitude = 100\nfrequency = 3\ninitial_velocity = 1",
            "harmonic",
            'friction_force = "1 N"',
            "initial_velocity",
            "is not used with Coulomb friction",
        ),
    ],
)
def test_cross_key_errors_at_run_time(settings, kind, system, key, message):
    with pytest.raises(ModelError) as info:
        run(model(settings, kind, system))
    (problem,) = info.value.problems
    assert problem.key == (f"[analysis.0].{key}" if key else "[analysis.0]")
    assert message in problem.message


def test_system_rules():
    with pytest.raises(ModelError, match="needs a system with a positive stiffness"):
        SDOF(mass=1, stiffness=-100).harmonic(force_amplitude=1, frequency=3)
    rot = SDOF(coordinate="rotation", inertia=1, stiffness=100)
    with pytest.raises(ModelError, match="unbalance: needs coordinate = 'translation'"):
        rot.harmonic(unbalance=0.1, frequency=3)
    with pytest.raises(ModelError, match="unbalance: give one forcing only"):
        SDOF(mass=1, stiffness=1).frequency_sweep(force_amplitude=1, unbalance=1)
