"""Verification cases of gusts and buffet: the Dryden and von Karman spectra (MIL-HDBK-1797;
Hoblit), Sears's function (Bisplinghoff, Ashley & Halfman), the response of an oscillator to
white noise (Crandall & Mark; Rice) and a buffet table integrated exactly.
"""

from __future__ import annotations

import math
from functools import cache
from types import ModuleType

from .case import CLOSED_FORM, Case
from .models import goland_wing, sdof_system

__all__ = ["CASES"]


def _spectra() -> ModuleType:
    """The gust spectra and Sears's function (:mod:`aerovib.aero.spectra`), imported when a case
    runs."""
    from ..aero import spectra

    return spectra


def _spectrum_variance(spectrum: str) -> float:
    g = _spectra()
    sigma, length, speed = 2.5, 300.0, 80.0
    corner = speed / length / (g.VON_KARMAN_A if spectrum == "von_karman" else 1)
    x, w = g.frequency_quadrature([-corner + 0j], frequency_max=50.0)
    return float(w @ g.gust_psd(spectrum, x, sigma, length, speed))


def _sears(part: str) -> float:
    s = complex(_spectra().sears_function(0.5))
    return s.real if part == "real" else s.imag


def _sears_bessel(part: str) -> float:
    """S(k) = 1 / (ik [K_0(ik) + K_1(ik)]) at k = 0.5, the modified Bessel functions."""
    from scipy.special import kv

    k = 0.5
    s = complex(1 / (1j * k * (kv(0, 1j * k) + kv(1, 1j * k))))
    return s.real if part == "real" else s.imag


_WHITE_NOISE = (2.0, 10.0, 0.02, 3.0)  # m [kg], w_n [rad/s], zeta, S0 two-sided [N^2/(rad/s)]


@cache
def _white_noise() -> tuple[float, float]:
    """RMS and N_0 of an sdof under white noise, by the gust module's frequency quadrature."""
    from ..sdof import magnification_factor

    m, wn, zeta, s0 = _WHITE_NOISE
    p = sdof_system(mass=m, stiffness=m * wn**2, damping_ratio=zeta).properties()
    g = _spectra()
    wd = p.damped_frequency_rad_s
    x, w = g.frequency_quadrature([complex(-zeta * wn, wd)])
    receptance = magnification_factor(x / p.natural_frequency_rad_s, p.damping_ratio) / (m * wn**2)
    rms, n0 = g.spectral_moments(x, w, 2 * s0 * receptance**2)  # one-sided: 2 S0 |H|^2
    return float(rms), float(n0)


def _buffet_table() -> float:
    from ..aero import buffet  # the one buffet of every model

    wing = goland_wing(modes=(2, 2), damping_ratio=0.02)
    r = buffet(wing, speed=60.0, frequencies=[5.0, 40.0, 100.0], psd=[50, 50, 0])
    return r.input_rms


_A_VON_KARMAN = math.gamma(1 / 3) / (math.sqrt(math.pi) * math.gamma(5 / 6))


CASES: tuple[Case, ...] = (
    Case(
        id="gust-dryden-variance",
        area="gusts",
        problem="Dryden vertical-gust PSD, sigma = 2.5 m/s, L = 300 m, U = 80 m/s: int_0^oo Phi d "
        "omega",
        source="MIL-HDBK-1797 (1997), section 4.9.3; Hoblit, Gust Loads on Aircraft (1988), "
        "chapter 2: one-sided, integrating to sigma^2",
        reference=2.5**2,
        compute=lambda: _spectrum_variance("dryden"),
        tolerance=CLOSED_FORM,
        unit="m^2/s^2",
        value="exact",
        method="numerical quadrature to round-off",
    ),
    Case(
        id="gust-von-karman-variance",
        area="gusts",
        problem="von Karman vertical-gust PSD, the same sigma, L and U: int_0^oo Phi d omega",
        source="MIL-HDBK-1797 (1997), section 4.9.3; Hoblit, Gust Loads on Aircraft (1988), "
        "chapter 2: one-sided, integrating to sigma^2",
        reference=2.5**2,
        compute=lambda: _spectrum_variance("von_karman"),
        tolerance=CLOSED_FORM,
        unit="m^2/s^2",
        value="exact",
        method="numerical quadrature to round-off",
    ),
    Case(
        id="gust-dryden-zero",
        area="gusts",
        problem="Dryden PSD at zero frequency, sigma = 2 m/s, L = 500 m, U = 100 m/s: sigma^2 L / "
        "(pi U)",
        source="MIL-HDBK-1797 (1997), section 4.9.3",
        reference=4 * 500 / (math.pi * 100),
        compute=lambda: float(_spectra().dryden_psd(0.0, 2.0, 500.0, 100.0)),
        tolerance=CLOSED_FORM,
        unit="m^2/s",
        value="exact",
        method="closed form",
    ),
    Case(
        id="gust-von-karman-constant",
        area="gusts",
        problem="von Karman's constant a = Gamma(1/3) / (sqrt(pi) Gamma(5/6))",
        source="MIL-HDBK-1797 (1997), section 4.9.3 (1.339)",
        reference=1.339,
        compute=lambda: _spectra().VON_KARMAN_A,
        tolerance=5e-4,
        absolute=True,
        value="exact",
        method="closed form",
    ),
    Case(
        id="gust-von-karman-asymptote",
        area="gusts",
        problem="von Karman PSD at omega = 1e6 rad/s (sigma = 2, L = 500, U = 100): "
        "(8/3) a^(-5/3) sigma^2 L / (pi U) (L omega / U)^(-5/3)",
        source="MIL-HDBK-1797 (1997), section 4.9.3 (the -5/3 law; the next term is "
        "O((L omega / U)^-2) = 1e-14)",
        reference=4 * 500 / (math.pi * 100) * 8 / 3 * (_A_VON_KARMAN * 500 * 1e6 / 100) ** (-5 / 3),
        compute=lambda: float(_spectra().von_karman_psd(1e6, 2.0, 500.0, 100.0)),
        tolerance=CLOSED_FORM,
        unit="m^2/s",
        value="exact",
        method="closed form",
    ),
    Case(
        id="gust-sears-real",
        area="gusts",
        problem="Sears function S(k) = C(k) [J0(k) - i J1(k)] + i J1(k) at k = 0.5: real part",
        source="Sears, J. Aeronaut. Sci. 8 (1941); Bisplinghoff, Ashley & Halfman, Aeroelasticity, "
        "section 5-7: S = 1 / (ik [K0(ik) + K1(ik)])",
        reference=_sears_bessel("real"),
        compute=lambda: _sears("real"),
        tolerance=CLOSED_FORM,
        value="exact",
        method="closed form, Bessel functions",
    ),
    Case(
        id="gust-sears-imaginary",
        area="gusts",
        problem="the same: imaginary part",
        source="Sears, J. Aeronaut. Sci. 8 (1941); Bisplinghoff, Ashley & Halfman, Aeroelasticity, "
        "section 5-7: S = 1 / (ik [K0(ik) + K1(ik)])",
        reference=_sears_bessel("imaginary"),
        compute=lambda: _sears("imaginary"),
        tolerance=CLOSED_FORM,
        value="exact",
        method="closed form, Bessel functions",
    ),
    Case(
        id="gust-sears-asymptote",
        area="gusts",
        problem="Sears function at k = 1e5: |S| sqrt(2 pi k)",
        source="Bisplinghoff, Ashley & Halfman, Aeroelasticity, section 5-7 (|S| -> 1 / sqrt(2 pi "
        "k); the next term is O(k^-2) = 1e-10)",
        reference=1.0,
        compute=lambda: abs(complex(_spectra().sears_function(1e5))) * math.sqrt(2 * math.pi * 1e5),
        tolerance=CLOSED_FORM,
        value="exact",
        method="closed form, Bessel functions",
    ),
    Case(
        id="gust-white-noise-rms",
        area="gusts",
        problem="sdof 2 kg, w_n = 10 rad/s, zeta = 0.02 under white-noise force, two-sided S0 = 3 "
        "N^2/(rad/s) (E[f(t) f(t + tau)] = 2 pi S0 delta(tau)): "
        "sigma_x^2 = pi S0 / (2 zeta w_n^3 m^2)",
        source="Crandall & Mark, Random Vibration in Mechanical Systems (1963); Newland, An "
        "Introduction to Random Vibrations, 3rd ed., chapter 7",
        reference=math.sqrt(math.pi * 3 / (2 * 0.02 * 10**3 * 2**2)),
        compute=lambda: _white_noise()[0],
        tolerance=CLOSED_FORM,
        unit="m",
        value="exact",
        method="numerical quadrature to round-off",
    ),
    Case(
        id="gust-white-noise-n0",
        area="gusts",
        problem="the same: Rice's zero up-crossing rate N_0 = sigma_v / (2 pi sigma_x) = w_n / 2 "
        "pi",
        source="Rice, Bell Syst. Tech. J. 23-24 (1944-45); Newland, 3rd ed., chapter 7",
        reference=10 / (2 * math.pi),
        compute=lambda: _white_noise()[1],
        tolerance=CLOSED_FORM,
        unit="Hz",
        value="exact",
        method="numerical quadrature to round-off",
    ),
    Case(
        id="gust-buffet-table",
        area="gusts",
        problem="buffet pressure PSD table 50, 50, 0 Pa^2/(rad/s) at 5, 40, 100 rad/s on the "
        "Goland wing: input RMS = sqrt(50 x 35 + 25 x 60)",
        source="closed form: the piecewise-linear table integrated exactly",
        reference=math.sqrt(50 * 35 + 25 * 60),
        compute=_buffet_table,
        tolerance=CLOSED_FORM,
        unit="Pa",
        value="exact",
        method="closed-form integral of the piecewise-linear table",
    ),
)
