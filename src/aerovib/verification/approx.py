"""Verification cases of the approximate methods (Rao, chapter 7): Rayleigh's quotient,
Dunkerley's formula, Rayleigh-Ritz and matrix iteration.

Each is approximate by design, and said so (:attr:`Case.value`). The reference is the
method's own closed form (the quotient of the assumed shape, Dunkerley's sum), so the case
checks the method's implementation to round-off; its distance from the exact frequency is
the method's, and the problem states it where the source prints it.
"""

from __future__ import annotations

import math
from functools import cache
from typing import Any

import numpy as np

from .case import CLOSED_FORM, Case
from .models import aerovib, aluminium_strip, example_system, mdof_system, unit_beam
from .sources import RAO

__all__ = ["CASES"]


def _rayleigh(system: Any, **settings: Any) -> float:
    return aerovib().rayleigh(system, **settings).natural_frequency_rad_s


def _dunkerley(system: Any) -> float:
    return aerovib().dunkerley(system).natural_frequency_rad_s


def _three_masses() -> Any:
    """Rao sections 7.2-7.5: three unit masses on unit springs, fixed-free."""
    return mdof_system(masses=[1, 1, 1], stiffness_matrix=[[2, -1, 0], [-1, 2, -1], [0, -1, 1]])


_FLEX = np.array([[9, 11, 7], [11, 16, 11], [7, 11, 9]]) / 768  # l^3 / EI = 1


def _rao_7_1() -> float:
    return _dunkerley(mdof_system(masses=[1, 1, 1], stiffness_matrix=np.linalg.inv(_FLEX).tolist()))


_PULLEYS = (210e9 * 1.2566370614e-7, 9.8646009, 1.2, 20.0)
"""EI [N m^2], m [kg/m], L [m] and the pulleys' M [kg] of
examples/dunkerley_shaft_three_pulleys.toml (pulleys at L/4, L/2, 3L/4), for the closed form."""


def _pulleys() -> float:
    return _dunkerley(example_system("dunkerley_shaft_three_pulleys"))


def _pulleys_closed_form() -> float:
    ei, m, length, mass = _PULLEYS
    return (m * length**4 / (math.pi**4 * ei) + 34 / 768 * mass * length**3 / ei) ** -0.5


_TWO_MASS_CANTILEVER = (1.5, 3.0, 0.4, 2.0)  # L, EI, m, M


def _cantilever_two_masses() -> float:
    length, ei, m, mass = _TWO_MASS_CANTILEVER
    beam = aerovib().Beam(
        length=length,
        youngs_modulus=ei,
        second_moment=1,
        mass_per_length=m,
        point_masses=[{"position": length / 2, "mass": mass}],
        tip_mass=mass,
    )
    return _dunkerley(beam)


def _cantilever_two_masses_closed_form() -> float:
    # 1/w^2 = 1/w_b^2 + M (a(L/2) + a(L)), a(L/2) = L^3/(24 EI), a(L) = L^3/(3 EI)
    length, ei, m, mass = _TWO_MASS_CANTILEVER
    wb = 1.8751040687119611**2 * math.sqrt(ei / (m * length**4))
    return (1 / wb**2 + mass * length**3 / ei * (1 / 24 + 1 / 3)) ** -0.5


def _shaft_disks() -> float:
    shaft = aerovib().Shaft(
        length=1.0,
        shear_modulus=2.0,
        density=3.0,
        polar_moment=1.0,
        point_masses=[{"position": 0.5, "inertia": 0.2}],
        tip_inertia=0.4,
    )
    return _dunkerley(shaft)


def _shaft_disks_closed_form() -> float:
    # 1/w^2 = (2 L / (pi c))^2 + sum J_i x_i / (G J)
    c = math.sqrt(2.0 / 3.0)
    return ((2 / (math.pi * c)) ** 2 + (0.2 * 0.5 + 0.4 * 1.0) / 2.0) ** -0.5


def _ritz(system: Any, terms: int, mode: int = 1, **settings: Any) -> float:
    r = aerovib().rayleigh_ritz(system, terms=terms, **settings)
    return r.natural_frequencies_rad_s[mode - 1]


@cache
def _shear_frame() -> Any:
    return aerovib().matrix_iteration(example_system("matrix_iteration_shear_frame"), modes=3)


CASES: tuple[Case, ...] = (
    Case(
        id="rayleigh-cantilever-static",
        area="approximate methods",
        problem="uniform cantilever, Rayleigh's quotient with its static deflection: "
        "w^2 = 162/13 EI / (m L^4)",
        source=f"{RAO}, section 8.7, with Roark's Formulas for Stress and Strain, 8th ed., Table "
        "8.1 (closed form)",
        reference=math.sqrt(162 / 13),
        compute=lambda: _rayleigh(unit_beam()),
        tolerance=CLOSED_FORM,
        unit="rad/s",
        value="approximate",
        method="Rayleigh quotient, static deflection",
    ),
    Case(
        id="rayleigh-pinned-static",
        area="approximate methods",
        problem="uniform simply supported beam, static deflection: w^2 = 3024/31 EI / (m L^4)",
        source=f"{RAO}, section 8.7, with Roark's Formulas for Stress and Strain, 8th ed., Table "
        "8.1, case 2e (closed form)",
        reference=math.sqrt(3024 / 31),
        compute=lambda: _rayleigh(unit_beam(boundary="pinned-pinned")),
        tolerance=CLOSED_FORM,
        unit="rad/s",
        value="approximate",
        method="Rayleigh quotient, static deflection",
    ),
    Case(
        id="rayleigh-clamped-polynomial",
        area="approximate methods",
        problem="clamped-clamped beam, shape x^2 (L - x)^2: w^2 = 504 EI / (m L^4)",
        source=f"{RAO}, section 8.7",
        reference=math.sqrt(504),
        compute=lambda: _rayleigh(unit_beam(boundary="clamped-clamped"), shape="x^2*(L - x)^2"),
        tolerance=CLOSED_FORM,
        unit="rad/s",
        value="approximate",
        method="Rayleigh quotient, assumed shape",
    ),
    Case(
        id="rayleigh-clamped-cosine",
        area="approximate methods",
        problem="the same beam, shape 1 - cos(2 pi x / L): w = (2 pi)^2 / sqrt 3",
        source=f"{RAO}, section 8.7",
        reference=(2 * math.pi) ** 2 / math.sqrt(3),
        compute=lambda: _rayleigh(unit_beam(boundary="clamped-clamped"), shape="1 - cos(2*pi*x/L)"),
        tolerance=CLOSED_FORM,
        unit="rad/s",
        value="approximate",
        method="Rayleigh quotient, assumed shape",
    ),
    Case(
        id="rayleigh-tip-load-shape",
        area="approximate methods",
        problem="the aluminium strip with 0.5 kg at the tip, shape x^2 (3L - x): "
        "w^2 = (3 EI / L^3) / (M + 33/140 m L) (4.8475 Hz)",
        source=f"{RAO}, section 2.5",
        reference=math.sqrt(3 * 70e9 * 3.3333333333e-9 / (0.5 + 33 / 140 * 1.08)),
        compute=lambda: _rayleigh(aluminium_strip(), shape="x^2*(3*L - x)"),
        tolerance=CLOSED_FORM,
        unit="rad/s",
        value="approximate",
        method="Rayleigh quotient, assumed shape",
    ),
    Case(
        id="rayleigh-mdof-static",
        area="approximate methods",
        problem="three unit masses on unit springs, fixed-free, static shape (3, 5, 6): w^2 = 1/5",
        source=f"{RAO}, section 7.3",
        reference=math.sqrt(1 / 5),
        compute=lambda: _rayleigh(_three_masses()),
        tolerance=CLOSED_FORM,
        unit="rad/s",
        value="approximate",
        method="Rayleigh quotient, static deflection",
    ),
    Case(
        id="rayleigh-mdof-shape",
        area="approximate methods",
        problem="the same masses, shape (1, 2, 3): w^2 = 3/14",
        source=f"{RAO}, section 7.3",
        reference=math.sqrt(3 / 14),
        compute=lambda: _rayleigh(_three_masses(), shape=[1, 2, 3]),
        tolerance=CLOSED_FORM,
        unit="rad/s",
        value="approximate",
        method="Rayleigh quotient, assumed shape",
    ),
    Case(
        id="dunkerley-rao-7-1",
        area="approximate methods",
        problem="three equal masses at the quarter points of a massless simply supported beam: "
        "w / sqrt(EI / (m l^3))",
        source=f"{RAO}, example 7.1 (4.7527)",
        reference=4.7527,
        compute=_rao_7_1,
        tolerance=5e-5,
        absolute=True,
        value="approximate",
        method="Dunkerley's formula",
    ),
    Case(
        id="dunkerley-mdof",
        area="approximate methods",
        problem="three unit masses on unit springs, fixed-free: 1 / w^2 = tr(K^-1 M) = 6",
        source=f"{RAO}, section 7.2",
        reference=1 / math.sqrt(6),
        compute=lambda: _dunkerley(_three_masses()),
        tolerance=CLOSED_FORM,
        unit="rad/s",
        value="approximate",
        method="Dunkerley's formula",
    ),
    Case(
        id="dunkerley-pulleys",
        area="approximate methods",
        problem="steel shaft 40 mm, 1.2 m, pinned, three 20 kg pulleys at the quarter points: "
        "1/w^2 = m L^4 / (pi^4 EI) + (34/768) M L^3 / EI (19.600 Hz)",
        source=f"{RAO}, section 7.2 and example 7.1; Dunkerley, Phil. Trans. R. Soc. A 185 (1894) "
        "279",
        reference=_pulleys_closed_form(),
        compute=_pulleys,
        tolerance=CLOSED_FORM,
        unit="rad/s",
        value="approximate",
        method="Dunkerley's formula",
    ),
    Case(
        id="dunkerley-cantilever",
        area="approximate methods",
        problem="cantilever 1.5 m, EI = 3, 0.4 kg/m, 2 kg at mid-span and at the tip: "
        "1/w^2 = 1/w_b^2 + M (L^3/24 + L^3/3) / EI",
        source="Roark's Formulas for Stress and Strain, 8th ed., Table 8.1, case 1a; Blevins, "
        "Table 8-1 (w_b)",
        reference=_cantilever_two_masses_closed_form(),
        compute=_cantilever_two_masses,
        tolerance=CLOSED_FORM,
        unit="rad/s",
        value="approximate",
        method="Dunkerley's formula",
    ),
    Case(
        id="dunkerley-shaft",
        area="approximate methods",
        problem="fixed-free shaft (GJ = 2, rho J = 3, L = 1) with disks 0.2 at L/2 and 0.4 at L: "
        "1/w^2 = (2L / pi c)^2 + sum J x / GJ",
        source=f"{RAO}, section 7.2 (closed form)",
        reference=_shaft_disks_closed_form(),
        compute=_shaft_disks,
        tolerance=CLOSED_FORM,
        unit="rad/s",
        value="approximate",
        method="Dunkerley's formula",
    ),
    Case(
        id="ritz-cantilever-1",
        area="approximate methods",
        problem="uniform cantilever, Rayleigh-Ritz with x^2 and x^3: w_1^2 = 612 - sqrt(359424) "
        "(3.533)",
        source=f"{RAO}, section 8.8; Meirovitch, Fundamentals of Vibrations (2001), chapter 8: "
        "K = [[4, 6], [6, 12]], M = [[1/5, 1/6], [1/6, 1/7]]",
        reference=math.sqrt(612 - math.sqrt(359424)),
        compute=lambda: _ritz(unit_beam(), 2),
        tolerance=CLOSED_FORM,
        unit="rad/s",
        value="approximate",
        method="Rayleigh-Ritz, 2 terms",
    ),
    Case(
        id="ritz-cantilever-2",
        area="approximate methods",
        problem="the same: w_2^2 = 612 + sqrt(359424) (34.81, against the exact 22.03)",
        source=f"{RAO}, section 8.8; Meirovitch, Fundamentals of Vibrations (2001), chapter 8",
        reference=math.sqrt(612 + math.sqrt(359424)),
        compute=lambda: _ritz(unit_beam(), 2, mode=2),
        tolerance=CLOSED_FORM,
        unit="rad/s",
        value="approximate",
        method="Rayleigh-Ritz, 2 terms",
    ),
    Case(
        id="ritz-pinned-one-term",
        area="approximate methods",
        problem="simply supported beam, one term x (L - x): w^2 = 120 EI / (m L^4)",
        source=f"{RAO}, section 8.7",
        reference=math.sqrt(120),
        compute=lambda: _ritz(unit_beam(boundary="pinned-pinned"), 1),
        tolerance=CLOSED_FORM,
        unit="rad/s",
        value="approximate",
        method="Rayleigh-Ritz, 1 term",
    ),
    Case(
        id="ritz-string-one-term",
        area="approximate methods",
        problem="string fixed at x = 0, sliding at x = L, one term x: w^2 = 3 T / (rho L^2) "
        "(exact: pi / 2)",
        source="closed form of Rayleigh's quotient T int 1 dx / (rho int x^2 dx)",
        reference=math.sqrt(3),
        compute=lambda: _ritz(
            aerovib().String(length=1, tension=1, mass_per_length=1, boundary="fixed-sliding"),
            1,
        ),
        tolerance=CLOSED_FORM,
        unit="rad/s",
        value="approximate",
        method="Rayleigh-Ritz, 1 term",
    ),
    Case(
        id="ritz-trigonometric-exact",
        area="approximate methods",
        problem="simply supported beam, five sine terms (the exact modes): w_3 = (3 pi)^2",
        source=f"{RAO}, section 8.5 (closed form)",
        reference=(3 * math.pi) ** 2,
        compute=lambda: _ritz(
            unit_beam(boundary="pinned-pinned"), 5, mode=3, family="trigonometric"
        ),
        tolerance=CLOSED_FORM,
        unit="rad/s",
        value="exact",
        method="Rayleigh-Ritz, 5 sine terms: the exact modes",
    ),
    *(
        Case(
            id=f"iteration-shear-frame-{j}",
            area="approximate methods",
            problem=f"matrix iteration with sweeping, three-storey shear frame 1000 kg / 1.5 MN/m: "
            f"w_{j} = 2 sqrt(k/m) sin({angle} / 14) ({printed})",
            source=f"{RAO}, section 7.5",
            reference=2 * math.sqrt(1500) * math.sin((2 * j - 1) * math.pi / 14),
            compute=(lambda j=j: _shear_frame().natural_frequencies_rad_s[j - 1]),
            tolerance=CLOSED_FORM,
            unit="rad/s",
            value="approximate",
            method="matrix iteration with sweeping to 1e-10",
        )
        for j, angle, printed in (
            (1, "pi", "17.2364"),
            (2, "3 pi", "48.2953"),
            (3, "5 pi", "69.7887"),
        )
    ),
)
