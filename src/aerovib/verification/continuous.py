"""Verification cases of continuous systems: strings, rods, shafts and beams.

Wave solutions and the roots of the frequency equations against their printed tables
(Blevins; Abramowitz & Stegun), beams with tip masses, foundations and axial loads,
Timoshenko beams (Han, Benaroya & Wei), receptances (Bishop & Johnson), the finite-element
convergence rates, and buckling loads (Timoshenko & Gere).
"""

from __future__ import annotations

import math
from functools import cache
from typing import Any

import numpy as np

from .case import CLOSED_FORM, Case, digits
from .models import aerovib, aluminium_strip, example_system, unit_beam
from .sources import RAO

__all__ = ["CASES"]


def _continuous() -> Any:
    from .. import continuous

    return continuous


_STEEL_ROD = {"youngs_modulus": "200 GPa", "density": "7800 kg/m^3", "area": "2 cm^2"}
_C_STEEL = math.sqrt(200e9 / 7800)


def _rod(boundary: str, mode: int) -> float:
    rod = aerovib().Rod(length="1.5 m", boundary=boundary, **_STEEL_ROD)
    return rod.modes(count=mode).natural_frequencies_rad_s[mode - 1]


@cache
def _rod_tip_mass() -> np.ndarray:
    # a tip mass equal to the rod's own: beta tan beta = m / M = 1
    rod = aerovib().Rod(length="1.5 m", tip_mass=1.5 * 7800 * 2e-4, **_STEEL_ROD)
    return rod.modes(count=3).beta_l


@cache
def _stepped_shaft() -> Any:
    return example_system("stepped_shaft_disk").modes(count=2, tolerance=1e-8)


def _rod_end_force() -> float:
    rod = aerovib().Rod(
        length=2.0, boundary="fixed-free", youngs_modulus=70e9, density=2700.0, area=1e-4
    )
    return rod.response(frequency=5000.0, force="10 N", modes=200).response_amplitude[0]


def _rod_end_force_closed_form() -> float:
    # u(L) = F sin(kL) / (E A k cos kL), k = w / c
    k = 5000.0 / math.sqrt(70e9 / 2700.0)
    return abs(10 * math.tan(k * 2.0) / (70e9 * 1e-4 * k))


@cache
def _beta_l(boundary: str) -> np.ndarray:
    return unit_beam(boundary=boundary).modes(count=4).beta_l


@cache
def _cantilever_nodes() -> list:
    return unit_beam().modes(count=3).nodal_points


@cache
def _aluminium_strip() -> Any:
    return aluminium_strip().modes(count=1)


def _girder(mode: int) -> float:
    beam = example_system("bridge_girder")
    return beam.modes(count=mode).natural_frequencies_hz[mode - 1]


_RECEPTANCE = (1.5, 2e4, 3.0)  # L [m], EI [N m^2], m [kg/m]


def _tip_receptance(frequency: float) -> float:
    length, ei, m = _RECEPTANCE
    beam = aerovib().Beam(length=length, youngs_modulus=ei, second_moment=1, mass_per_length=m)
    return beam.response(frequency=frequency, force=1.0).response_amplitude[0]


def _bishop_johnson(frequency: float) -> float:
    # L^3 (cosh b sin b - sinh b cos b) / (EI b^3 (1 + cos b cosh b)), b = beta L
    length, ei, m = _RECEPTANCE
    b = (frequency**2 * m / ei) ** 0.25 * length
    top = math.cosh(b) * math.sin(b) - math.sinh(b) * math.cos(b)
    return abs(length**3 * top / (ei * b**3 * (1 + math.cos(b) * math.cosh(b))))


def _rate(system: Any, elements: tuple[int, ...]) -> float:
    study = _continuous().convergence(system, count=1, elements=elements)
    return study.observed_rates[-1][0]


_STOCKY = {  # steel, 0.1 m square, L = 0.5 m, pinned-pinned: L/h = 5
    "length": 0.5,
    "second_moment": 0.1**4 / 12,
    "boundary": "pinned-pinned",
    "youngs_modulus": 210e9,
    "density": 7850.0,
    "area": 0.01,
}


def _timoshenko(method: str) -> float:
    beam = aerovib().Beam(
        **_STOCKY, theory="timoshenko", shear_modulus=80e9, shear_coefficient=5 / 6
    )
    tolerance = {"tolerance": 1e-8} if method == "fem" else {}
    return beam.modes(count=1, method=method, **tolerance).natural_frequencies_rad_s[0]


def _han_benaroya_wei(shear_modulus: float) -> tuple[float, float]:
    """The two roots w of Han, Benaroya & Wei's eq. 53 for n = 1 (a quadratic in w^2) of the
    stocky beam: the bending one, and the upper one of the second spectrum."""
    e, g, rho, kappa = 210e9, shear_modulus, 7850.0, 5 / 6
    area, inertia, k = 0.01, 0.1**4 / 12, math.pi / 0.5
    kga = kappa * g * area
    a = rho * area * rho * inertia
    b = rho * area * (e * inertia * k**2 + kga) + rho * inertia * kga * k**2
    c = kga * e * inertia * k**4
    root = math.sqrt(b * b - 4 * a * c)
    return math.sqrt(2 * c / (b + root)), math.sqrt((b + root) / (2 * a))


_STOCKY_TIMOSHENKO = {**_STOCKY, "theory": "timoshenko", "shear_coefficient": 5 / 6}


def _timoshenko_mode(boundary: str, mode: int, **changes: Any) -> float:
    beam = aerovib().Beam(
        **(_STOCKY_TIMOSHENKO | {"boundary": boundary, "shear_modulus": 210e9 / 2.6} | changes)
    )
    return beam.modes(count=mode).natural_frequencies_rad_s[mode - 1]


def _cutoff() -> float:
    """omega_c = sqrt(kappa G A / rho I) of the stocky beam, G = E / 2.6."""
    return math.sqrt(5 / 6 * 210e9 / 2.6 * 0.01 / (7850.0 * 0.1**4 / 12))


def _rail(**changes: Any) -> Any:
    """The UIC 60 rail of examples/rail_on_elastic_foundation.toml (10 m, pinned-pinned), off
    its foundation unless ``changes`` put it back."""
    return example_system("rail_on_elastic_foundation", without=["foundation_stiffness"], **changes)


def _loaded_beam(mode: int, settings: dict | None = None, **changes: Any) -> Any:
    return _rail(**changes).modes(count=mode, **(settings or {}))


def _loaded_closed_form(n: int, foundation: float, axial: float) -> float:
    """omega_n^2 = (EI k^4 + P k^2 + k_f) / m, k = n pi / L."""
    k = n * math.pi / 10.0
    return math.sqrt((210e9 * 30.55e-6 * k**4 + axial * k**2 + foundation) / 60.2)


def _buckling(boundary: str) -> float:
    return unit_beam(boundary=boundary, axial_force=-1e-3).modes(count=1).buckling_load


CASES: tuple[Case, ...] = (
    # -- strings, rods, shafts -------------------------------------------------------------
    Case(
        id="string-guitar",
        area="strings, rods, shafts",
        problem="guitar string 648 mm, 73.2 N, 0.401 g/m, fixed-fixed: f_1 = sqrt(T / rho) / 2L",
        source=f"{RAO}, section 8.2, eq. 8.17 (329.67 Hz)",
        reference=329.67,
        compute=lambda: example_system("guitar_string").modes(count=1).natural_frequencies_hz[0],
        tolerance=5e-3,
        unit="Hz",
        absolute=True,
        value="exact",
        method="closed form, wave solution",
    ),
    Case(
        id="rod-fixed-free",
        area="strings, rods, shafts",
        problem="steel rod 1.5 m (200 GPa, 7800 kg/m^3), fixed-free: w_1 = pi c / 2L",
        source=f"{RAO}, section 8.4, Table 8.1",
        reference=math.pi * _C_STEEL / 3.0,
        compute=lambda: _rod("fixed-free", 1),
        tolerance=CLOSED_FORM,
        unit="rad/s",
        value="exact",
        method="closed form, wave solution",
    ),
    Case(
        id="rod-fixed-fixed",
        area="strings, rods, shafts",
        problem="the same rod, fixed-fixed: w_2 = 2 pi c / L",
        source=f"{RAO}, section 8.4, Table 8.1",
        reference=2 * math.pi * _C_STEEL / 1.5,
        compute=lambda: _rod("fixed-fixed", 2),
        tolerance=CLOSED_FORM,
        unit="rad/s",
        value="exact",
        method="closed form, wave solution",
    ),
    Case(
        id="rod-free-free",
        area="strings, rods, shafts",
        problem="the same rod, free-free: first elastic mode w_2 = pi c / L",
        source=f"{RAO}, section 8.4, Table 8.1",
        reference=math.pi * _C_STEEL / 1.5,
        compute=lambda: _rod("free-free", 2),
        tolerance=CLOSED_FORM,
        unit="rad/s",
        value="exact",
        method="closed form, wave solution",
    ),
    *(
        Case(
            id=f"rod-tip-mass-{n + 1}",
            area="strings, rods, shafts",
            problem="the same rod, fixed-free, tip mass = rod mass (beta tan beta = 1): "
            f"beta_{n + 1}",
            source="Abramowitz & Stegun, Handbook of Mathematical Functions, Table 4.19 (ten "
            "decimals)",
            reference=root,
            compute=(lambda n=n: _rod_tip_mass()[n]),
            tolerance=5e-11,
            absolute=True,
            value="exact",
            method="root of the frequency equation",
        )
        for n, root in enumerate((0.8603335890, 3.4256184595, 6.4372981792))
    ),
    Case(
        id="shaft-fixed-free",
        area="strings, rods, shafts",
        problem="steel shaft 2 m, 50 mm, G = 80 GPa, fixed-free: w_1 = (pi / 2L) sqrt(G / rho)",
        source=f"{RAO}, section 8.5 (torsional vibration of shafts)",
        reference=math.pi / 4 * math.sqrt(80e9 / 7800),
        compute=lambda: (
            aerovib()
            .Shaft(length=2.0, shear_modulus=80e9, density=7800.0, diameter=0.05)
            .modes(count=1)
            .natural_frequencies_rad_s[0]
        ),
        tolerance=CLOSED_FORM,
        unit="rad/s",
        value="exact",
        method="closed form, wave solution",
    ),
    Case(
        id="shaft-stepped-f1",
        area="strings, rods, shafts",
        problem="stepped steel shaft 600 mm x 50 mm + 400 mm x 30 mm, disks 0.02 and 0.05 kg m^2 "
        "(finite elements, tolerance 1e-8): f_1",
        source=f"{RAO}, section 8.5; Pestel & Leckie, Matrix Methods in Elastomechanics (1963): "
        "the exact transfer-matrix frequency equation, 81.573 Hz",
        reference=81.573,
        compute=lambda: _stepped_shaft().natural_frequencies_hz[0],
        tolerance=5e-4,
        unit="Hz",
        absolute=True,
        value="approximate",
        method="finite elements refined to 1e-8",
    ),
    Case(
        id="shaft-stepped-f2",
        area="strings, rods, shafts",
        problem="the same shaft: f_2",
        source=f"{RAO}, section 8.5; Pestel & Leckie (1963): the transfer-matrix solution, 344.91 "
        "Hz",
        reference=344.91,
        compute=lambda: _stepped_shaft().natural_frequencies_hz[1],
        tolerance=5e-3,
        unit="Hz",
        absolute=True,
        value="approximate",
        method="finite elements refined to 1e-8",
    ),
    Case(
        id="rod-end-force",
        area="strings, rods, shafts",
        problem="aluminium rod 2 m, 1 cm^2, fixed-free, 10 N at the free end at 5000 rad/s: "
        "u(L) = F tan(kL) / (E A k)",
        source=f"{RAO}, sections 8.3-8.4 (forced longitudinal vibration); tolerance: 200 modes "
        "with the static correction",
        reference=_rod_end_force_closed_form(),
        compute=_rod_end_force,
        tolerance=1e-6,
        unit="m",
        value="approximate",
        method="modal superposition, 200 modes with static correction",
    ),
    Case(
        id="rod-fem-rate",
        area="strings, rods, shafts",
        problem="fixed-free rod, linear elements, 8-16-32 elements: observed convergence rate of "
        "w_1",
        source="Strang & Fix, An Analysis of the Finite Element Method (1973), section 6.3 "
        "(eigenvalue error O(h^2) for linear elements)",
        reference=2.0,
        compute=lambda: _rate(
            aerovib().Rod(length=1, youngs_modulus=1, density=1, area=1), (8, 16, 32)
        ),
        tolerance=0.05,
        absolute=True,
        value="approximate",
        method="finite elements, 8, 16 and 32 elements",
    ),
    # -- beams -----------------------------------------------------------------------------
    *(
        Case(
            id=f"beam-{boundary}-{n + 1}",
            area="beams",
            problem=f"Euler-Bernoulli beam, {boundary}: beta_{n + 1 - rigid} L"
            + (f" (after {rigid} rigid-body mode{'s' if rigid > 1 else ''})" if rigid else ""),
            source="Blevins, Formulas for Natural Frequency and Mode Shape (1979), Table 8-1 "
            "(nine digits)",
            reference=root,
            compute=(lambda boundary=boundary, n=n: _beta_l(boundary)[n]),
            tolerance=digits(root, 9),
            absolute=True,
            value="exact",
            method="root of the frequency equation",
        )
        for boundary, n, rigid, root in (
            ("clamped-free", 0, 0, 1.87510407),
            ("clamped-free", 1, 0, 4.69409113),
            ("clamped-free", 2, 0, 7.85475744),
            ("clamped-free", 3, 0, 10.9955407),
            ("clamped-clamped", 0, 0, 4.73004074),
            ("clamped-pinned", 0, 0, 3.92660231),
            ("clamped-sliding", 0, 0, 2.36502037),
            ("free-free", 2, 2, 4.73004074),
            ("pinned-free", 1, 1, 3.92660231),
        )
    ),
    *(
        Case(
            id=f"beam-cantilever-node-{mode + 1}-{i + 1}",
            area="beams",
            problem=f"cantilever, mode {mode + 1}: nodal point {i + 1} at x / L",
            source="Blevins, Formulas for Natural Frequency and Mode Shape (1979), Table 8-1",
            reference=node,
            compute=(lambda mode=mode, i=i: _cantilever_nodes()[mode][i]),
            tolerance=5e-4,
            absolute=True,
            value="exact",
            method="root of the mode shape",
        )
        for mode, i, node in ((1, 0, 0.783), (2, 0, 0.504), (2, 1, 0.868))
    ),
    Case(
        id="beam-tip-mass-laura",
        area="beams",
        problem="cantilever with a tip mass M = m L: beta_1 L",
        source="Laura, Pombo & Susemihl, J. Sound Vib. 37 (1974) 161, Table 1",
        reference=1.2479,
        compute=lambda: unit_beam(tip_mass=1).modes(count=1).beta_l[0],
        tolerance=5e-5,
        absolute=True,
        value="exact",
        method="root of the frequency equation",
    ),
    Case(
        id="beam-tip-mass-beta",
        area="beams",
        problem="aluminium strip 1 m, 1.08 kg, EI = 233.3 N m^2, 0.5 kg at the tip (M / mL = "
        "0.46296): beta_1 L",
        source="Blevins, Formulas for Natural Frequency and Mode Shape, Table 8-3 (its frequency "
        "equation, solved: 1.43830)",
        reference=1.43830,
        compute=lambda: _aluminium_strip().beta_l[0],
        tolerance=5e-6,
        absolute=True,
        value="exact",
        method="root of the frequency equation",
    ),
    Case(
        id="beam-tip-mass-f1",
        area="beams",
        problem="the same strip: f_1",
        source="Blevins, Formulas for Natural Frequency and Mode Shape, Table 8-3 (4.8395 Hz)",
        reference=4.8395,
        compute=lambda: _aluminium_strip().natural_frequencies_hz[0],
        tolerance=5e-5,
        unit="Hz",
        absolute=True,
        value="exact",
        method="root of the frequency equation",
    ),
    Case(
        id="beam-girder-f1",
        area="beams",
        problem="bridge girder 30 m, EI = 210 GPa x 0.095 m^4, 6 t/m, pinned-pinned: "
        "f_1 = (pi / L)^2 sqrt(EI / m) / 2 pi",
        source=f"{RAO}, section 8.5, Table 8.3 (3.1825 Hz)",
        reference=3.1825,
        compute=lambda: _girder(1),
        tolerance=5e-5,
        unit="Hz",
        absolute=True,
        value="exact",
        method="closed form",
    ),
    Case(
        id="beam-girder-f3",
        area="beams",
        problem="the same girder: f_3",
        source=f"{RAO}, section 8.5, Table 8.3 (28.643 Hz)",
        reference=28.643,
        compute=lambda: _girder(3),
        tolerance=5e-4,
        unit="Hz",
        absolute=True,
        value="exact",
        method="closed form",
    ),
    Case(
        id="beam-tip-receptance",
        area="beams",
        problem="cantilever 1.5 m, EI = 2e4 N m^2, 3 kg/m: tip receptance at 80 rad/s",
        source="Bishop & Johnson, The Mechanics of Vibration (1960), Table 5.3(b); tolerance: the "
        "modal sum with the static correction",
        reference=_bishop_johnson(80.0),
        compute=lambda: _tip_receptance(80.0),
        tolerance=1e-7,
        unit="m/N",
        value="approximate",
        method="modal superposition with static correction",
    ),
    Case(
        id="beam-tip-static",
        area="beams",
        problem="the same cantilever at zero frequency: L^3 / 3 EI",
        source="Roark's Formulas for Stress and Strain, 8th ed., Table 8.1, case 1a",
        reference=1.5**3 / (3 * 2e4),
        compute=lambda: _tip_receptance(0.0),
        tolerance=CLOSED_FORM,
        unit="m/N",
        value="exact",
        method="static correction, closed form",
    ),
    Case(
        id="beam-fem-pinned",
        area="beams",
        problem="pinned-pinned beam by Hermite finite elements (tolerance 1e-8): w_3 = (3 pi)^2 "
        "sqrt(EI / (m L^4))",
        source=f"{RAO}, section 8.5 (closed form); tolerance: the finite-element accuracy asked",
        reference=(3 * math.pi) ** 2,
        compute=lambda: (
            unit_beam(boundary="pinned-pinned")
            .modes(count=3, method="fem", tolerance=1e-8)
            .natural_frequencies_rad_s[2]
        ),
        tolerance=1e-8,
        unit="rad/s",
        value="approximate",
        method="finite elements refined to 1e-8",
    ),
    Case(
        id="beam-fem-rate",
        area="beams",
        problem="cantilever, Hermite elements, 10-20-40 elements: observed convergence rate of w_1",
        source="Strang & Fix, An Analysis of the Finite Element Method (1973), section 6.3 "
        "(eigenvalue error O(h^4) for cubic elements)",
        reference=4.0,
        compute=lambda: _rate(unit_beam(), (10, 20, 40)),
        tolerance=0.1,
        absolute=True,
        value="approximate",
        method="finite elements, 10, 20 and 40 elements",
    ),
    Case(
        id="beam-timoshenko",
        area="beams",
        problem="stocky steel beam 0.5 m, 0.1 m square (L/h = 5), pinned-pinned, Timoshenko "
        "(kappa = 5/6): w_1",
        source="Han, Benaroya & Wei, J. Sound Vib. 225 (1999) 935, eq. 53 (lower root)",
        reference=_han_benaroya_wei(80e9)[0],
        compute=lambda: _timoshenko("analytic"),
        tolerance=CLOSED_FORM,
        unit="rad/s",
        value="exact",
        method="closed form",
    ),
    Case(
        id="beam-timoshenko-fem",
        area="beams",
        problem="the same beam by Timoshenko finite elements (tolerance 1e-8): w_1",
        source="Han, Benaroya & Wei, J. Sound Vib. 225 (1999) 935, eq. 53; Friedman & Kosmatka, "
        "Comput. Struct. 47 (1993) 473 (the element); tolerance: the accuracy asked",
        reference=_han_benaroya_wei(80e9)[0],
        compute=lambda: _timoshenko("fem"),
        tolerance=1e-8,
        unit="rad/s",
        value="approximate",
        method="finite elements refined to 1e-8",
    ),
    Case(
        id="beam-timoshenko-cutoff",
        area="beams",
        problem="the stocky beam with G = E / 2.6, pinned-pinned, Timoshenko: w_7 is the second "
        "spectrum's n = 0 mode at the cutoff sqrt(kappa G A / rho I) (w = 0, uniform rotation)",
        source="Han, Benaroya & Wei, J. Sound Vib. 225 (1999) 935, eq. 53; Traill-Nash & Collar, "
        "Q. J. Mech. Appl. Math. 6 (1953) 186 (exact: closed form)",
        reference=_cutoff(),
        compute=lambda: _timoshenko_mode("pinned-pinned", 7),
        tolerance=CLOSED_FORM,
        unit="rad/s",
        value="exact",
        method="closed form",
    ),
    Case(
        id="beam-timoshenko-pinned-upper",
        area="beams",
        problem="the same beam: w_8, the upper root of the n = 1 quadratic (second spectrum)",
        source="Han, Benaroya & Wei, J. Sound Vib. 225 (1999) 935, eq. 53, upper root (exact: "
        "closed form)",
        reference=_han_benaroya_wei(210e9 / 2.6)[1],
        compute=lambda: _timoshenko_mode("pinned-pinned", 8),
        tolerance=CLOSED_FORM,
        unit="rad/s",
        value="exact",
        method="closed form",
    ),
    Case(
        id="beam-timoshenko-cantilever-1",
        area="beams",
        problem="the same beam clamped-free, Timoshenko: w_1 (closed form, the frequency "
        "determinant)",
        source="Huang, J. Appl. Mech. 28 (1961) 579, frequency equation solved in 40-digit "
        "arithmetic (mpmath, tests/continuous/test_timoshenko.py): 2036.43685364; tolerance: "
        "the printed digits",
        reference=2036.43685364,
        compute=lambda: _timoshenko_mode("clamped-free", 1),
        tolerance=1e-11,
        unit="rad/s",
        value="exact",
        method="root of the frequency determinant",
    ),
    Case(
        id="beam-timoshenko-cantilever-8",
        area="beams",
        problem="the same cantilever: w_8, its first mode above the cutoff (second spectrum)",
        source="Huang, J. Appl. Mech. 28 (1961) 579, solved in 40-digit arithmetic (mpmath): "
        "106433.089051; tolerance: the printed digits",
        reference=106433.089051,
        compute=lambda: _timoshenko_mode("clamped-free", 8),
        tolerance=1e-11,
        unit="rad/s",
        value="exact",
        method="root of the frequency determinant",
    ),
    Case(
        id="beam-winkler-rail",
        area="beams",
        problem="UIC 60 rail, 10 m pinned-pinned, EI = 210 GPa x 30.55e-6 m^4, 60.2 kg/m, on a "
        "Winkler foundation k_f = 40 MN/m^2: w_1 = sqrt((EI (pi / L)^4 + k_f) / m)",
        source="Timoshenko, Young & Weaver, Vibration Problems in Engineering, 4th ed., chapter 5 "
        "(exact: closed form)",
        reference=_loaded_closed_form(1, 40e6, 0.0),
        compute=lambda: _loaded_beam(1, foundation_stiffness="40 MN/m^2").natural_frequencies_rad_s[
            0
        ],
        tolerance=CLOSED_FORM,
        unit="rad/s",
        value="exact",
        method="closed form",
    ),
    Case(
        id="beam-winkler-cantilever-fem",
        area="beams",
        problem="the rail clamped-free on the same foundation by finite elements (tolerance 1e-9): "
        "w_2^2 = w_2,bare^2 + k_f / m",
        source="Blevins, Formulas for Natural Frequency and Mode Shape (1979), chapter 8 (a "
        "uniform foundation shifts omega^2 by k_f / m); tolerance: the finite-element accuracy "
        "asked",
        reference=math.sqrt((4.69409113 / 10.0) ** 4 * 210e9 * 30.55e-6 / 60.2 + 40e6 / 60.2),
        compute=lambda: _loaded_beam(
            2,
            boundary="clamped-free",
            foundation_stiffness="40 MN/m^2",
            settings={"method": "fem", "tolerance": 1e-9},
        ).natural_frequencies_rad_s[1],
        tolerance=1e-8,
        unit="rad/s",
        value="approximate",
        method="finite elements refined to 1e-9",
    ),
    Case(
        id="beam-axial-tension",
        area="beams",
        problem="the rail pinned-pinned under 300 kN of tension: w_1^2 = (EI k^4 + P k^2) / m",
        source=f"{RAO}, section 8.5 (effect of axial force; exact: closed form)",
        reference=_loaded_closed_form(1, 0.0, 3e5),
        compute=lambda: _loaded_beam(1, axial_force="300 kN").natural_frequencies_rad_s[0],
        tolerance=CLOSED_FORM,
        unit="rad/s",
        value="exact",
        method="closed form",
    ),
    Case(
        id="beam-axial-compression-fem",
        area="beams",
        problem="the rail pinned-pinned under 30 kN of compression, by finite elements (tolerance "
        "1e-8): w_2^2 = (EI k^4 - P k^2) / m",
        source=f"{RAO}, section 8.5 (effect of axial force); tolerance: the finite-element "
        "accuracy asked",
        reference=_loaded_closed_form(2, 0.0, -3e4),
        compute=lambda: (
            _rail(axial_force="-30 kN")
            .modes(count=2, method="fem", tolerance=1e-8)
            .natural_frequencies_rad_s[1]
        ),
        tolerance=1e-8,
        unit="rad/s",
        value="approximate",
        method="finite elements refined to 1e-8",
    ),
    *(
        Case(
            id=f"beam-euler-{boundary}",
            area="beams",
            problem=f"unit beam (EI = 1, L = 1), {boundary}: buckling load P_cr"
            + (" by finite elements (extrapolated)" if fem else ""),
            source="Timoshenko & Gere, Theory of Elastic Stability, 2nd ed. (1961), chapter 2: "
            f"{text}" + ("; tolerance: the finite-element error estimate (1e-8)" if fem else ""),
            reference=load,
            compute=(lambda boundary=boundary: _buckling(boundary)),
            tolerance=1e-8 if fem else CLOSED_FORM,
            unit="N",
            value="approximate" if fem else "exact",
            method="finite elements, extrapolated" if fem else "closed form",
        )
        for boundary, load, text, fem in (
            ("pinned-pinned", math.pi**2, "pi^2 EI / L^2", False),
            ("clamped-free", math.pi**2 / 4, "pi^2 EI / (2 L)^2", True),
            ("clamped-clamped", 4 * math.pi**2, "pi^2 EI / (L / 2)^2", True),
            ("clamped-pinned", 4.493409457909064**2, "(4.4934095 / L)^2 EI, tan kL = kL", True),
        )
    ),
    Case(
        id="beam-nodes-pinned-10",
        area="beams",
        problem="pinned-pinned beam, mode 10: its fifth nodal point, at mid-span x / L = 1/2",
        source="Blevins, Formulas for Natural Frequency and Mode Shape (1979), Table 8-1 "
        "(sin(n pi x / L); exact)",
        reference=0.5,
        compute=lambda: unit_beam(boundary="pinned-pinned").modes(count=10).nodal_points[9][4],
        tolerance=CLOSED_FORM,
        unit="m",
        value="exact",
        method="root of the mode shape",
    ),
)
