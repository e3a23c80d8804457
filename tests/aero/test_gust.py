"""Gust spectra, the Sears function and random response against closed forms.

References:
- Dryden and von Karman vertical-gust spectra: MIL-HDBK-1797 (1997) section 4.9.3; Hoblit,
  Gust Loads on Aircraft (AIAA, 1988) chapter 2: one-sided, integral over omega = sigma^2;
  Dryden Phi(0) = sigma^2 L / (pi U); von Karman Phi ~ (8/3) a^(-5/3) sigma^2 L/(pi U)
  (L omega / U)^(-5/3) at high frequency.
- Sears function: S = C (J0 - i J1) + i J1 = 1 / (ik (K0(ik) + K1(ik))) (Sears 1941;
  Bisplinghoff, Ashley & Halfman 1955 section 5-7); S(0) = 1, |S| -> 1/sqrt(2 pi k).
- SDOF under white noise (Crandall & Mark, Random Vibration in Mechanical Systems, 1963;
  Newland, An Introduction to Random Vibrations, 3rd ed., chapter 7): with the TWO-SIDED
  force PSD S0 [N^2/(rad/s)] (E[f(t) f(t + tau)] = 2 pi S0 delta(tau)),
  sigma_x^2 = pi S0 / (2 zeta w_n^3 m^2), sigma_v^2 = w_n^2 sigma_x^2, so Rice's N0 = w_n/2pi.
- Polynomial (quasi-steady) aerodynamics with the Dryden spectrum form a finite
  linear system whose output variance is the Lyapunov solution A P + P A^T + B W B^T = 0
  (white-noise intensity W = pi for a unit one-sided PSD): an independent exact check.
"""

import math
import sys
from pathlib import Path

import numpy as np
import pytest
import scipy.integrate
import scipy.linalg
import scipy.special

from aerovib import AnalysisError, ModelError, loads, run
from aerovib.aero import TypicalSection, Wing
from aerovib.aero.random import buffet, gust
from aerovib.aero.spectra import (
    VON_KARMAN_A,
    dryden_psd,
    frequency_quadrature,
    gust_psd,
    rice_exceedance,
    sears_function,
    spectral_moments,
    von_karman_psd,
)
from aerovib.cli import examples_dir

sys.path.insert(0, str(Path(__file__).parent))
from shipped import GOLAND

HP = {"semichord": 0.5, "a": -0.2, "x_theta": 0.1, "mu": 20, "r2": 0.24, "sigma": 0.4}


@pytest.mark.parametrize("spectrum", ["dryden", "von_karman"])
def test_gust_spectra_integrate_to_the_variance(spectrum):
    sigma, length, speed = 2.5, 300.0, 80.0
    corner = speed / length / (VON_KARMAN_A if spectrum == "von_karman" else 1)
    x, w = frequency_quadrature([-corner + 0j], frequency_max=50.0)
    assert w @ gust_psd(spectrum, x, sigma, length, speed) == pytest.approx(sigma**2, rel=1e-12)
    # and independently of our quadrature (scipy's QUADPACK, substitution omega = tan t)
    f = {"dryden": dryden_psd, "von_karman": von_karman_psd}[spectrum]
    value, _ = scipy.integrate.quad(
        lambda t: f(math.tan(t) * corner, sigma, length, speed) * corner / math.cos(t) ** 2,
        0,
        math.pi / 2,
        epsabs=0,
        epsrel=1e-12,
        limit=200,
    )
    assert value == pytest.approx(sigma**2, rel=1e-10)


def test_gust_spectra_closed_form_values():
    sigma, length, speed = 2.0, 500.0, 100.0
    assert float(dryden_psd(0.0, sigma, length, speed)) == pytest.approx(
        sigma**2 * length / (math.pi * speed), rel=1e-15
    )
    # von Karman's constant makes the spectrum integrate to sigma^2: Gamma(1/3)/(sqrt(pi)
    # Gamma(5/6)) = 1.33898..., the handbook's 1.339
    assert VON_KARMAN_A == pytest.approx(1.339, abs=2e-4)
    omega = 1e6
    asymptote = (
        sigma**2
        * length
        / (math.pi * speed)
        * 8
        / 3
        * (VON_KARMAN_A * length * omega / speed) ** (-5 / 3)
    )
    assert float(von_karman_psd(omega, sigma, length, speed)) == pytest.approx(asymptote, rel=1e-6)
    # Dryden's high-frequency slope is -2: 3 sigma^2 L/(pi U) (L omega/U)^-2
    assert float(dryden_psd(omega, sigma, length, speed)) == pytest.approx(
        3 * sigma**2 * length / (math.pi * speed) * (length * omega / speed) ** -2, rel=1e-6
    )


def le_exact(k):
    return sears_function(k, reference="leading_edge")


def test_sears_function():
    k = np.geomspace(1e-7, 60, 40)
    s = sears_function(k)
    bessel_k = 1 / (1j * k * (scipy.special.kv(0, 1j * k) + scipy.special.kv(1, 1j * k)))
    assert s == pytest.approx(bessel_k, rel=1e-12)
    assert complex(sears_function(0.0)) == 1
    big = np.array([1e4, 1e5])
    assert np.abs(sears_function(big)) * np.sqrt(2 * math.pi * big) == pytest.approx(1, rel=1e-4)
    assert sears_function(-k) == pytest.approx(np.conj(s), rel=1e-15)
    le = sears_function(k, reference="leading_edge")
    assert le == pytest.approx(s * np.exp(-1j * k), rel=1e-14)
    # Sears & Sparks' Kussner fit (a coarse one): its transform, exact at k = 0, is within
    # 0.05 of the exact function (leading-edge phase) up to k = 0.3 and 0.12 up to k = 2
    kk = np.linspace(0, 2, 81)
    error = np.abs(sears_function(kk, "kussner", "leading_edge") - le_exact(kk))
    assert np.max(error[kk <= 0.3]) < 0.05 and np.max(error) < 0.12
    assert complex(sears_function(0.0, "kussner")) == 1
    assert sears_function(kk, "quasi_steady") == pytest.approx(np.ones(kk.size))


@pytest.mark.parametrize("stations", [None, {"position": [0, 1], "chord": [2.0, 1.2]}])
def test_strip_gust_forces_use_each_strips_own_sears_function(stations):
    """The strips' gust forces take the Sears function once per distinct chord: the same
    numbers, to the bit, as each strip's r S(k c / (2 b_ref)) e^{-ik...} computed strip by
    strip, on a wing of constant chord (one distinct) and on a tapered one (one per strip)."""
    keys = {**GOLAND, "chord": None, "stations": stations} if stations else GOLAND
    wing = Wing(**keys)
    k = np.geomspace(1e-3, 30, 17)
    _, _, _, r, _, _ = wing._strip_terms
    beta = wing.strips.chord / 2 / wing.reference_semichord
    assert len(np.unique(beta)) == (1 if stations is None else len(beta))
    one_by_one = np.stack(
        [
            sears_function(k * b, reference="leading_edge")[:, None] * r[g]
            for g, b in enumerate(beta)
        ],
        axis=1,
    )
    assert np.array_equal(wing.gust_strips(k), one_by_one)


def test_sdof_under_white_noise():
    m, wn, zeta, s0 = 2.0, 10.0, 0.02, 3.0  # S0 two-sided, N^2 / (rad/s)
    pole = complex(-zeta * wn, wn * math.sqrt(1 - zeta**2))
    x, w = frequency_quadrature([pole])
    h = 1 / (m * (wn**2 - x**2 + 2j * zeta * wn * x))
    one_sided = 2 * s0 * np.abs(h) ** 2
    rms, n0 = spectral_moments(x, w, one_sided)
    assert rms**2 == pytest.approx(math.pi * s0 / (2 * zeta * wn**3 * m**2), rel=1e-10)
    assert n0 == pytest.approx(wn / (2 * math.pi), rel=1e-10)
    assert float(rice_exceedance(2 * rms, rms, n0)) == pytest.approx(n0 * math.exp(-2), rel=1e-15)


def lyapunov_gust_rms(aero, gust_vector, speed, sigma, length):
    """RMS of each coordinate: polynomial aerodynamics + Dryden filter, by Lyapunov."""
    a0, a1, a2 = aero.aerodynamics.polynomial
    rho, b = aero.air_density, aero.semichord
    q = 0.5 * rho * speed**2
    m = aero.mass - 0.5 * rho * b * b * a2
    k = aero.stiffness - q * a0
    c = aero.damping_matrix - 0.5 * rho * speed * b * a1
    n = m.shape[0]
    t, g = length / speed, sigma * math.sqrt(length / (math.pi * speed))
    # w = g (1 + sqrt(3) T s) / (1 + T s)^2 n(t): states x1' = x2, T^2 x2' = n - x1 - 2T x2
    big = np.zeros((2 * n + 2, 2 * n + 2))
    inp = np.zeros(2 * n + 2)
    minv = np.linalg.inv(m)
    f = minv @ (q / speed * gust_vector)
    big[:n, n : 2 * n] = np.eye(n)
    big[n : 2 * n, :n], big[n : 2 * n, n : 2 * n] = -minv @ k, -minv @ c
    big[n : 2 * n, 2 * n], big[n : 2 * n, 2 * n + 1] = g * f, g * math.sqrt(3) * t * f
    big[2 * n, 2 * n + 1] = 1
    big[2 * n + 1, 2 * n], big[2 * n + 1, 2 * n + 1] = -1 / t**2, -2 / t
    inp[2 * n + 1] = 1 / t**2
    p = scipy.linalg.solve_continuous_lyapunov(big, -math.pi * np.outer(inp, inp))
    return np.sqrt(np.diag(p)[:n]), p[: 2 * n, : 2 * n]


def test_typical_section_gust_response_against_the_lyapunov_solution():
    section = TypicalSection(**HP, omega_theta="10 Hz")
    speed, sigma, length = 20.0, 1.5, 50.0
    r = gust(
        section,
        speed=speed,
        intensity=sigma,
        scale_length=length,
        spectrum="dryden",
        sears="quasi_steady",
        aerodynamics="quasi_steady",
    )
    aero = section.aeroelastic_system(model="quasi_steady")
    rms, _ = lyapunov_gust_rms(aero, section.aerodynamic_terms()["r"][:2], speed, sigma, length)
    assert r.rms_plunge == pytest.approx(rms[0], rel=1e-9)
    assert r.rms_pitch == pytest.approx(rms[1], rel=1e-9)
    assert r.input_rms == pytest.approx(sigma, rel=1e-12)


def test_wing_gust_response_against_the_lyapunov_solution():
    wing = Wing(**GOLAND, modes=(3, 2), damping_ratio=0.02)
    speed, sigma, length = 80.0, 2.0, 300.0
    r = gust(
        wing,
        speed=speed,
        intensity=sigma,
        scale_length=length,
        spectrum="dryden",
        sears="quasi_steady",
        aerodynamics="quasi_steady",
    )
    aero = wing.aeroelastic_system(model="quasi_steady")
    force = wing.gust_force(np.array([0.0]), "quasi_steady")[0].real
    _, p = lyapunov_gust_rms(aero, force, speed, sigma, length)
    for name in ("tip_displacement", "tip_twist"):  # the root loads: force summation, below
        row = wing.outputs()[name][0]
        assert r.rms[name] == pytest.approx(math.sqrt(row @ p[:5, :5] @ row), rel=1e-8)
    assert r.rms_tip_displacement == r.rms["tip_displacement"]
    assert r.rms_root_moment == r.rms["root_moment"]
    # rigid-wing check of the gust force: uniform lift 2 pi c q w/U on the bending modes
    # int_0^L phi_i dy = 2 sigma_i / beta_i (tip-normalized cantilever modes)
    from aerovib.aero.wing_structure import bending_shapes

    y, wy = np.polynomial.legendre.leggauss(40)
    y = (y + 1) * 3.048
    phi, _ = bending_shapes(3, 6.096, y)
    expected = -2 * math.pi * 1.8288 * (3.048 * wy) @ phi
    assert force[:3] == pytest.approx(expected, rel=1e-10)


def test_unsteady_gust_response_quadrature_converges():
    # the exact Sears function and Theodorsen: refining the panels changes nothing
    section = TypicalSection(**HP, omega_theta="10 Hz", plunge_damping_ratio=0.01)
    r = gust(section, speed=50.0)
    assert r.input_rms == pytest.approx(1.0, rel=1e-10)
    assert r.rms_plunge > 0 and r.rms_pitch > 0
    # gust response is linear in the intensity
    r3 = gust(section, speed=50.0, intensity="3 m/s")
    assert r3.rms_pitch == pytest.approx(3 * r.rms_pitch, rel=1e-12)
    # and the von Karman's default scale is 2500 ft
    assert r.scale_length == pytest.approx(2500 * 0.3048, rel=1e-12)


def test_gust_above_flutter_is_an_analysis_error():
    section = TypicalSection(**HP, omega_theta="10 Hz")
    with pytest.raises(AnalysisError, match="unstable at 80 m/s"):
        gust(section, speed=80.0)


def test_buffet_band_limited_table():
    wing = Wing(**GOLAND, modes=(2, 2), damping_ratio=0.02)
    f = [5.0, 40.0, 100.0]
    p = [50.0, 50.0, 0.0]
    r = buffet(wing, speed=60.0, frequencies=f, psd=p)
    # the piecewise-linear table integrates exactly: 50 x 35 + 25 x 60
    assert r.input_rms == pytest.approx(math.sqrt(50 * 35 + 25 * 60), rel=1e-12)
    # per Hz: the same table divided by 2 pi
    hz = buffet(
        wing, speed=60.0, frequencies=f, psd=[v * 2 * math.pi for v in p], psd_unit="Pa^2/Hz"
    )
    assert hz.rms == pytest.approx(r.rms, rel=1e-12)
    # brute force: a fine trapezoid over the band of |H|^2 Phi
    from aerovib.aero.random import _frf

    system = wing.aeroelastic_system(model="unsteady", apparent_mass=True)
    omega = np.linspace(5.0, 100.0, 40001)
    force = np.broadcast_to(wing.buffet_force(0.5), (omega.size, 4))
    x = _frf(system, 60.0, omega, force)
    row = wing.outputs()["tip_displacement"][0]
    psd = np.abs(x @ row) ** 2 * np.interp(omega, f, p)
    assert r.rms_tip_displacement == pytest.approx(
        math.sqrt(scipy.integrate.simpson(psd, x=omega)), rel=1e-8
    )


def test_section_buffet_and_errors():
    section = TypicalSection(**HP, omega_theta="10 Hz")
    r = buffet(section, speed=20.0, frequencies=["1 Hz", "20 Hz"], psd=[10.0, 10.0])
    assert r.input_rms == pytest.approx(math.sqrt(10 * 19 * 2 * math.pi), rel=1e-12)
    assert r.rms_plunge > 0
    with pytest.raises(ModelError, match="frequencies: must be at least two increasing"):
        buffet(section, speed=20.0, frequencies=[2.0, 1.0], psd=[1.0, 1.0])
    with pytest.raises(ModelError, match="psd: must have one value per frequency"):
        buffet(section, speed=20.0, frequencies=[1.0, 2.0], psd=[1.0])
    with pytest.raises(ModelError, match="speed: must be positive"):
        gust(section, speed=-1)
    with pytest.raises(ModelError, match="spectrum: must be one of"):
        gust(section, speed=10, spectrum="kaimal")


def test_gust_example_and_model_file():
    gust, encounter = (a.result for a in run(examples_dir() / "wing_gust.toml").analyses)
    assert gust.input_rms == pytest.approx(3.0, rel=1e-10)
    assert gust.rms_tip_displacement == pytest.approx(0.0440, abs=5e-5)
    # by force summation (the mode-displacement EI w''(0) of the 4+3 modes gave 45.4 kN m)
    assert gust.rms_root_moment == pytest.approx(45.73e3, abs=5)
    assert gust.rms_error_estimates["root_moment"] < 5
    assert gust.zero_crossing_rates_hz["tip_displacement"] == pytest.approx(0.93, abs=5e-3)
    # the 1 - cos gust: the peak tip deflection exceeds the static one under the peak angle
    # (p L^4 / 8 EI, p = q c 2 pi w0 / U) by the dynamic overshoot
    q = 0.5 * 1.225 * 100**2
    static = q * 1.8288 * 2 * math.pi * 0.1 * 6.096**4 / (8 * 9.77e6)
    assert encounter.peaks["tip_displacement"] == pytest.approx(0.1385, abs=5e-4)
    assert 1.0 < encounter.peaks["tip_displacement"] / static < 1.3
    for result in (gust, encounter):
        for plot in result.figures().values():
            assert plot(None) is not None
    text = """
[system]
kind = "typical_section"
semichord = 0.5
a = -0.2
x_theta = 0.1
mu = 20
r2 = 0.24
sigma = 0.4
omega_theta = "10 Hz"
[[analysis]]
kind = "gust"
speed = "30 m/s"
spectrum = "dryden"
scale_length = "1750 ft"
[[analysis]]
kind = "buffet"
speed = "30 m/s"
frequencies = ["2 Hz", "30 Hz"]
psd = [1.0, 1.0]
psd_unit = "Pa^2/Hz"
"""
    r = run(loads(text))
    doc = r.to_dict()
    assert doc["analyses"][0]["results"]["scale_length"] == pytest.approx(533.4, rel=1e-12)
    assert set(doc["analyses"][0]["results"]["psd"]) == {"plunge", "pitch"}
    assert doc["analyses"][1]["results"]["input_rms"] == pytest.approx(math.sqrt(28), rel=1e-12)


def test_wing_root_loads_by_force_summation_converge_with_their_estimates():
    # force summation (the strips' inertia, motion and gust forces integrated along the
    # span: V = int f, M = int y f, T = int t; the force-summation method of Bisplinghoff,
    # Ashley & Halfman 1955) against a converged reference: 16 coupled FE modes on 40
    # elements. 3+3 assumed modes are within 1e-4 on every load and within their estimates
    # (2 |RMS(6+6) - RMS(3+3)|); the mode-displacement GJ theta'(0) of the same 3+3 modes
    # is percents low (it converges like 1/n: 2.6 % at 6+6, 0.66 % at 24+24)
    from aerovib.aero.random import _gust

    class ModeDisplacement:  # the wing with its loads from the modes' EI w'', GJ theta'
        def __init__(self, wing):
            self.wing = wing

        def __getattr__(self, name):
            return getattr(self.wing, name)

        def response_outputs(self):
            return self.wing.outputs()

    def plain(wing, modal=False):
        model = ModeDisplacement(wing) if modal else wing
        return _gust(model, 100.0, "von_karman", 1.0, None, "exact", "unsteady", True)

    reference = plain(Wing(**GOLAND, structure="finite_elements", modes=16, damping_ratio=0.02))
    wing = Wing(**GOLAND, modes=(3, 3), damping_ratio=0.02)
    r = gust(wing, speed=100.0)
    assert r.estimate_modes == 12
    for name in ("tip_displacement", "tip_twist", "root_shear", "root_moment", "root_torque"):
        error = abs(r.rms[name] - reference.rms[name])
        assert error <= r.rms_error_estimates[name]
        if name.startswith("root"):
            assert error < 1e-4 * reference.rms[name]
    assert r.rms_root_shear == r.rms["root_shear"]
    modal = plain(wing, modal=True)  # EI w''(0), GJ theta'(0)
    assert modal.rms["root_torque"] < 0.98 * reference.rms["root_torque"]


def test_wing_gust_meets_an_accuracy_by_doubling_the_modes():
    # accuracy = 1e-2 from 1+1 assumed modes: the 1+1 estimates (against 2+2) miss it (tip
    # twist 5.8e-2), so the modes double to 2+2, whose estimates against 4+4 meet it. The
    # reference is 16 coupled FE modes on 40 elements (4e-5 from converged on these outputs,
    # test_wing_root_loads_by_force_summation_converge_with_their_estimates): each reported
    # RMS is within its estimate of it, and within the accuracy asked
    import dataclasses

    from aerovib.aero.random import _gust

    reference_wing = Wing(**GOLAND, structure="finite_elements", modes=16, damping_ratio=0.02)
    reference = _gust(reference_wing, 100.0, "von_karman", 1.0, None, "exact", "unsteady", True)
    coarse = Wing(**GOLAND, modes=(1, 1), damping_ratio=0.02)
    plain = gust(coarse, speed=100.0)
    assert plain.accuracy is None and plain.accuracy_met is None
    assert plain.rms_error_estimates["tip_twist"] > 1e-2 * plain.rms["tip_twist"]
    r = gust(coarse, speed=100.0, accuracy=1e-2)
    assert r.accuracy == 1e-2 and r.accuracy_met is True and r.estimate_modes == 8
    for name, rms in r.rms.items():
        error = abs(rms - reference.rms[name])
        assert error <= r.rms_error_estimates[name] <= 1e-2 * rms
    # buffet takes the same target
    f, p = [0.0, 50.0, 100.0], [100.0, 100.0, 0.0]
    b = buffet(dataclasses.replace(coarse), speed=60.0, frequencies=f, psd=p, accuracy=1e-2)
    assert b.accuracy_met is True
    assert all(e <= 1e-2 * b.rms[n] for n, e in b.rms_error_estimates.items())
