"""Verification cases of Lagrange's equations from symbolic energies (aerovib.symbolic).

Each system is given by its kinetic and potential energies (and a dissipation function or
generalized forces): linearized frequencies, damping, equilibria, gyroscopic coupling and
nonlinear periods against their closed forms.
"""

from __future__ import annotations

import math
from functools import cache
from typing import Any

import numpy as np

from .case import CLOSED_FORM, Case
from .models import aerovib, example_system
from .sources import RAO

__all__ = ["CASES"]


_G = 9.81
"""The gravity of the Lagrange cases [m/s^2]."""


def _lagrange(**kwargs: Any) -> Any:
    return aerovib().LagrangeSystem(**kwargs)


def _pendulum(length: float) -> Any:
    return _lagrange(
        coordinates=["theta"],
        parameters={"m": "1.5 kg", "L": f"{length} m", "g": f"{_G} m/s^2"},
        kinetic_energy="m*L^2*theta_dot^2/2",
        potential_energy="-m*g*L*cos(theta)",
    )


def _pendulum_period() -> float:
    from ..symbolic import simulate

    r = simulate(_pendulum(1.0), initial={"theta": "90 deg"}, duration="4 s", points=401)
    return r.period


@cache
def _double_pendulum() -> np.ndarray:
    return example_system("double_pendulum").natural_frequencies_rad_s


@cache
def _cart_pendulum() -> np.ndarray:
    system = _lagrange(
        coordinates=["x", "theta"],
        parameters={"M": 1.0, "m": 1.0, "L": 1.0, "k": 1.5, "g": 1.0},
        kinetic_energy="(M + m)*x_dot^2/2 + m*L*x_dot*theta_dot*cos(theta) + m*L^2*theta_dot^2/2",
        potential_energy="k*x^2/2 - m*g*L*cos(theta)",
    )
    return system.natural_frequencies_rad_s


def _rolling_cylinder() -> float:
    system = _lagrange(
        coordinates=["x"],
        parameters={"m": "4 kg", "r": "0.15 m", "k": "4 kN/m"},
        kinetic_energy="m*x_dot^2/2 + (m*r^2/2)*(x_dot/r)^2/2",
        potential_energy="k*x^2/2",
    )
    return system.natural_frequencies_rad_s[0]


def _compound_pendulum() -> float:
    return example_system("compound_pendulum_rayleigh").natural_frequencies_rad_s[0]


@cache
def _hoop() -> Any:
    system = _lagrange(
        coordinates=["theta"],
        parameters={"m": 0.1, "R": 0.5, "W": 10.0, "g": _G},
        kinetic_energy="m*R^2*(theta_dot^2 + W^2*sin(theta)^2)/2",
        potential_energy="-m*g*R*cos(theta)",
        equilibrium_range=[-3.5, 3.5],
        equilibrium_guess={"theta": 1.0},
    )
    return system.properties()


def _damped_lagrange() -> float:
    from ..symbolic import lagrange_modes

    return lagrange_modes(example_system("damped_oscillator_lagrange")).damping_ratios[0]


def _forced_lagrange() -> float:
    from ..symbolic import simulate

    system = _lagrange(
        coordinates=["x"],
        parameters={"m": 1.0, "k": 100.0, "F": 2.0, "W": 4.0},
        kinetic_energy="m*x_dot^2/2",
        potential_energy="k*x^2/2",
        generalized_forces={"x": "F*cos(W*t)"},
    )
    return simulate(system, duration=3.0, points=301).coordinates[0][-1]


def _hanging_spring() -> float:
    system = _lagrange(
        coordinates=["x"],
        parameters={"m": 2.0, "k": 500.0, "g": _G},
        kinetic_energy="m*x_dot^2/2",
        potential_energy="k*x^2/2 - m*g*x",
    )
    return system.equilibrium_point["x"]


@cache
def _gyroscopic() -> np.ndarray:
    system = _lagrange(
        coordinates=["x", "y"],
        parameters={"W": 1.0, "a": 0.3, "b": 0.1},
        kinetic_energy="((x_dot - W*y)^2 + (y_dot + W*x)^2)/2",
        potential_energy="(a*x^2 + b*y^2)/2",
    )
    return np.sort(np.abs(system.properties().poles.imag))


CASES: tuple[Case, ...] = (
    Case(
        id="lagrange-pendulum",
        area="Lagrange (symbolic)",
        problem="pendulum L = 2 m from T = m L^2 theta'^2 / 2, V = -m g L cos theta: w = sqrt(g / "
        "L)",
        source="Thornton & Marion, Classical Dynamics, 5th ed., section 4.4",
        reference=math.sqrt(_G / 2),
        compute=lambda: _pendulum(2.0).natural_frequencies_rad_s[0],
        tolerance=CLOSED_FORM,
        unit="rad/s",
        value="exact",
        method="linearized Lagrange equations, eigenvalues",
    ),
    Case(
        id="lagrange-pendulum-period",
        area="Lagrange (symbolic)",
        problem="pendulum L = 1 m released from 90 degrees (nonlinear): period 4 sqrt(L / g) "
        "K(1/2)",
        source="Thornton & Marion, Classical Dynamics, 5th ed., section 4.4; K(1/2) = 1.854074677 "
        "(Abramowitz & Stegun, Table 17.1); tolerance: the period event's acceptance, 1e-6",
        reference=4 * math.sqrt(1 / _G) * 1.8540746773013719,
        compute=_pendulum_period,
        tolerance=1e-6,
        unit="s",
        value="exact",
        method="numerical integration, rtol 1e-10",
    ),
    Case(
        id="lagrange-double-pendulum-1",
        area="Lagrange (symbolic)",
        problem="double pendulum, equal masses and lengths 1 m: w_1^2 = (g / l)(2 - sqrt 2)",
        source="Kibble & Berkshire, Classical Mechanics, 5th ed., eq. 11.21",
        reference=math.sqrt(_G * (2 - math.sqrt(2))),
        compute=lambda: _double_pendulum()[0],
        tolerance=CLOSED_FORM,
        unit="rad/s",
        value="exact",
        method="linearized Lagrange equations, eigenvalues",
    ),
    Case(
        id="lagrange-double-pendulum-2",
        area="Lagrange (symbolic)",
        problem="the same: w_2^2 = (g / l)(2 + sqrt 2)",
        source="Kibble & Berkshire, Classical Mechanics, 5th ed., eq. 11.21",
        reference=math.sqrt(_G * (2 + math.sqrt(2))),
        compute=lambda: _double_pendulum()[1],
        tolerance=CLOSED_FORM,
        unit="rad/s",
        value="exact",
        method="linearized Lagrange equations, eigenvalues",
    ),
    Case(
        id="lagrange-cart-1",
        area="Lagrange (symbolic)",
        problem="pendulum on a spring-mounted cart, M = m = 1, L = 1, g = 1, k = 1.5: w_1^2 = 1/2",
        source="Goldstein, Poole & Safko, Classical Mechanics, 3rd ed., chapter 6 (closed form of "
        "the 2 x 2 eigenproblem)",
        reference=math.sqrt(0.5),
        compute=lambda: _cart_pendulum()[0],
        tolerance=CLOSED_FORM,
        unit="rad/s",
        value="exact",
        method="linearized Lagrange equations, eigenvalues",
    ),
    Case(
        id="lagrange-cart-2",
        area="Lagrange (symbolic)",
        problem="the same: w_2^2 = 3",
        source="Goldstein, Poole & Safko, Classical Mechanics, 3rd ed., chapter 6 (closed form of "
        "the 2 x 2 eigenproblem)",
        reference=math.sqrt(3.0),
        compute=lambda: _cart_pendulum()[1],
        tolerance=CLOSED_FORM,
        unit="rad/s",
        value="exact",
        method="linearized Lagrange equations, eigenvalues",
    ),
    Case(
        id="lagrange-rolling-cylinder",
        area="Lagrange (symbolic)",
        problem="solid cylinder 4 kg rolling without slip, 4 kN/m spring at its centre: w = "
        "sqrt(2k / 3m)",
        source=f"{RAO}, section 2.5 (energy method)",
        reference=math.sqrt(2 * 4000 / 12),
        compute=_rolling_cylinder,
        tolerance=CLOSED_FORM,
        unit="rad/s",
        value="exact",
        method="linearized Lagrange equations, eigenvalues",
    ),
    Case(
        id="lagrange-compound-pendulum",
        area="Lagrange (symbolic)",
        problem="uniform bar 2 kg, 1 m, pivoted at its end, spring 50 N/m at 0.6 m: "
        "w^2 = (m g L/2 + k a^2) / (m L^2 / 3)",
        source=f"{RAO}, section 2.5 (Rayleigh's energy method)",
        reference=math.sqrt((2 * _G / 2 + 50 * 0.36) / (2 / 3)),
        compute=_compound_pendulum,
        tolerance=CLOSED_FORM,
        unit="rad/s",
        value="exact",
        method="linearized Lagrange equations, eigenvalues",
    ),
    Case(
        id="lagrange-hoop-equilibrium",
        area="Lagrange (symbolic)",
        problem="bead on a hoop R = 0.5 m spinning at 10 rad/s: equilibrium cos theta* = g / (R "
        "W^2)",
        source="closed form of the effective potential -m g R cos theta - m R^2 W^2 sin^2 theta / "
        "2",
        reference=math.acos(_G / 50),
        compute=lambda: _hoop().equilibrium["theta"],
        tolerance=CLOSED_FORM,
        unit="rad",
        value="exact",
        method="root of the effective potential's slope",
    ),
    Case(
        id="lagrange-hoop-frequency",
        area="Lagrange (symbolic)",
        problem="the same bead about theta*: w = W sin theta*",
        source="closed form of the effective potential -m g R cos theta - m R^2 W^2 sin^2 theta / "
        "2",
        reference=10 * math.sin(math.acos(_G / 50)),
        compute=lambda: _hoop().natural_frequencies_rad_s[0],
        tolerance=CLOSED_FORM,
        unit="rad/s",
        value="exact",
        method="linearized Lagrange equations, eigenvalues",
    ),
    Case(
        id="lagrange-dissipation",
        area="Lagrange (symbolic)",
        problem="2 kg on 800 N/m with Rayleigh's dissipation c x'^2 / 2, c = 8 N s/m: "
        "zeta = c / 2 sqrt(k m)",
        source=f"{RAO}, section 2.6",
        reference=8 / (2 * math.sqrt(1600)),
        compute=_damped_lagrange,
        tolerance=CLOSED_FORM,
        value="exact",
        method="linearized Lagrange equations, eigenvalues",
    ),
    Case(
        id="lagrange-forced",
        area="Lagrange (symbolic)",
        problem="1 kg on 100 N/m, generalized force 2 cos 4t from rest: "
        "x(3 s) = F (cos W t - cos w_n t) / (k - m W^2)",
        source=f"{RAO}, section 3.3; tolerance: the integration (rtol 1e-10) over five periods",
        reference=2 / (100 - 16) * (math.cos(12) - math.cos(30)),
        compute=_forced_lagrange,
        tolerance=1e-6,
        unit="m",
        value="exact",
        method="numerical integration, rtol 1e-10",
    ),
    Case(
        id="lagrange-equilibrium",
        area="Lagrange (symbolic)",
        problem="2 kg hanging on 500 N/m (V = k x^2/2 - m g x): equilibrium x* = m g / k",
        source="closed form (dV/dx = 0)",
        reference=2 * _G / 500,
        compute=_hanging_spring,
        tolerance=CLOSED_FORM,
        unit="m",
        value="exact",
        method="root of dV/dx",
    ),
    Case(
        id="lagrange-gyroscopic-1",
        area="Lagrange (symbolic)",
        problem="particle on a potential hill (a = 0.3, b = 0.1) in a frame turning at W = 1: "
        "slow pole, |s| = sqrt 0.3",
        source="closed form: s^4 + (4 W^2 + A + B) s^2 + A B = 0; gyroscopic stabilization "
        "(Kelvin-Tait-Chetaev)",
        reference=math.sqrt(0.3),
        compute=lambda: _gyroscopic()[0],
        tolerance=CLOSED_FORM,
        unit="rad/s",
        value="exact",
        method="linearized Lagrange equations, eigenvalues",
    ),
    Case(
        id="lagrange-gyroscopic-2",
        area="Lagrange (symbolic)",
        problem="the same frame: fast pole, |s| = sqrt 2.1",
        source="closed form: s^4 + (4 W^2 + A + B) s^2 + A B = 0; gyroscopic stabilization "
        "(Kelvin-Tait-Chetaev)",
        reference=math.sqrt(2.1),
        compute=lambda: _gyroscopic()[-1],
        tolerance=CLOSED_FORM,
        unit="rad/s",
        value="exact",
        method="linearized Lagrange equations, eigenvalues",
    ),
)
