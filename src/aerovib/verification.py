"""The verification manual: textbook and published cases, each computed through the public API.

Every case states its problem, its source, the reference value (as printed there, or its
closed form), and the tolerance that value supports: half a unit of the last printed digit,
or 1e-9 relative for a closed form; a looser one only with its reason in the source (a
finite-element or integration accuracy, the spread between published models). The areas
follow the course: harmonic motion and elements, sdof, mdof and absorbers, strings, rods,
shafts and beams, Lagrange's equations, the approximate methods, Theodorsen's function, the
typical section, the wing, gusts and aeroservoelasticity. Each case also says whether
aerovib's value is exact (a closed form, or its defining equation solved to round-off) or
approximate (a mesh, assumed modes, a truncation, a fit or an approximate method by design),
and how it is computed (:attr:`Case.value`, :attr:`Case.method`). The test suite runs every case
(``tests/test_verification.py``) and ``make verify`` writes ``docs/verification.md`` from the
same list, so the two cannot drift apart::

    python -m aerovib.verification --write docs/verification.md

>>> case = next(c for c in CASES if c.id == "elements-helical")
>>> outcome = verify(case)
>>> outcome.passed, round(outcome.value, 6)   # G d^4 / (8 n D^3)
(True, 5000.0)
>>> case.value, case.method
('exact', 'closed form')
"""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from functools import cache
from pathlib import Path
from typing import Any, Literal

import numpy as np

__all__ = ["CASES", "Case", "Outcome", "manual", "verify"]

VALUE_KINDS = ("exact", "approximate")
"""What aerovib's value of a case is (:attr:`Case.value`)."""

CLOSED_FORM = 1e-9
"""Relative tolerance of a closed-form reference (round-off of a few operations)."""


@dataclass(frozen=True)
class Case:
    """One reference case.

    Attributes
    ----------
    id : str
        Short unique name (test ids, anchors).
    area : str
        The part of aerovib it checks (``"sdof forced"``, ``"typical section"``...).
    problem : str
        What is computed, with its data.
    source : str
        Book, section, table or equation; or the closed form.
    reference : float
        The reference value.
    compute : callable
        ``compute()`` returns aerovib's value (through the public API).
    tolerance : float
        The largest error accepted: relative, or absolute when ``absolute``.
    unit : str
        Unit of the values (SI).
    absolute : bool
        Compare absolute errors (tables given to a fixed number of decimals).
    value : {"exact", "approximate"}
        What aerovib's value is: ``"exact"`` when it is a closed form, or the root of the
        defining equation found to round-off or to an iteration tolerance far below
        ``tolerance``; ``"approximate"`` when it carries a truncation, mesh, fit or
        approximate-theory error by design (finite elements, assumed modes, modal truncation,
        Rayleigh, Dunkerley, Ritz, matrix iteration, equivalent viscous damping, rational-
        function fits). Every case states it (keyword only, no default).
    method : str
        How aerovib gets its value, in a few words (``"closed form"``, ``"root of the
        frequency equation"``, ``"finite elements, 40 elements"``...).
    """

    id: str
    area: str
    problem: str
    source: str
    reference: float
    compute: Callable[[], float]
    tolerance: float
    unit: str = ""
    absolute: bool = False
    value: Literal["exact", "approximate"] = field(kw_only=True)
    method: str = field(kw_only=True)

    def __post_init__(self) -> None:
        if self.value not in VALUE_KINDS:
            raise ValueError(f"case {self.id}: value must be one of {VALUE_KINDS}")
        if not self.method.strip():
            raise ValueError(f"case {self.id}: method must say how the value is computed")


@dataclass(frozen=True)
class Outcome:
    """A case run: aerovib's value, its error (relative or absolute) and the verdict."""

    case: Case
    value: float | None
    error: float | None
    passed: bool
    message: str = ""


def verify(case: Case) -> Outcome:
    """Run one case; an exception is a failed case with its message, not a crash."""
    try:
        value = float(case.compute())
    except Exception as error:  # the manual reports it
        return Outcome(case, None, None, False, f"{type(error).__name__}: {error}")
    diff = abs(value - case.reference)
    error = diff if case.absolute or case.reference == 0 else diff / abs(case.reference)
    return Outcome(case, value, error, bool(error <= case.tolerance))


# -- the cases ------------------------------------------------------------------------------
def _aerovib() -> Any:
    import aerovib

    return aerovib


def _flutter_function() -> Any:
    from .aero.flutter import flutter

    return flutter


def _sdof(**kwargs: Any) -> Any:
    return _aerovib().SDOF(**kwargs)


def _harmonic_motion() -> Any:
    return _aerovib().HarmonicMotion(cos_amplitude=0.03, sin_amplitude=0.4, frequency=30)


def _rao_1_18() -> Any:
    motion = _aerovib().HarmonicMotion(cos_amplitude=10, frequency=3.0)
    return motion.harmonic_sum(cos_amplitude=15 * math.cos(2), sin_amplitude=-15 * math.sin(2))


def _beats() -> Any:
    from .harmonic import beats

    return beats(_aerovib().HarmonicMotion(cos_amplitude=0.01, frequency=20.0), frequency=21.0)


def _step() -> Any:
    return _aerovib().step_response(
        _sdof(mass="10 kg", stiffness="4 kN/m", damping_ratio=0.1), force_amplitude="100 N"
    )


def _impulse() -> Any:
    return _aerovib().impulse_response(
        _sdof(mass="10 kg", stiffness="4 kN/m", damping_ratio=0.1), impulse="5 N s"
    )


def _blast() -> Any:
    force = {"table": {"time": [0, 0.1], "value": ["100 kN", "0 kN"]}}
    return _aerovib().forced_response(
        _sdof(mass="10 t", stiffness="4 MN/m"), force=force, duration="1 s", time_step="1 ms"
    )


def _shock() -> Any:
    system = _sdof(mass="2 kg", stiffness=2 * (2 * math.pi * 25) ** 2)
    pulse = {"pulse": "half_sine", "amplitude": "30 g_n", "duration": "11 ms"}
    return _aerovib().shock_spectrum(
        system, base_acceleration=pulse, frequency_min="1 Hz", frequency_max="1 kHz"
    )


def _square_wave() -> Any:
    force = {
        "periodic": {"wave": "square", "amplitude": "10 N", "period": "1 s", "tolerance": 1e-8}
    }
    return _aerovib().forced_response(
        _sdof(mass="1 kg", stiffness="400 N/m", damping_ratio=0.05), force=force
    )


def _road(speed_kmh: float) -> Any:
    w = 2 * math.pi * (speed_kmh / 3.6) / 6.0
    system = _sdof(mass="1200 kg", stiffness="400 kN/m", damping_ratio=0.5)
    return _aerovib().harmonic_response(system, base_amplitude="0.05 m", frequency=w)


def _fan() -> Any:
    system = _sdof(mass="380 kg", stiffness=380 * 9.81 / 0.045)
    return _aerovib().harmonic_response(system, unbalance="0.15 kg m", frequency="1750 rpm")


def _accelerometer() -> Any:
    system = _sdof(mass="10 g", stiffness="1159796.97087 N/m", damping_ratio=0.6556024858190288)
    return _aerovib().design_instrument(
        system, type="accelerometer", max_error="1 %", frequency_max="1 kHz"
    )


def _vibrometer() -> Any:
    return _aerovib().instrument_response(
        _sdof(mass=1, stiffness=16, damping_ratio=0.2),
        type="seismometer",
        max_error="1 %",
        frequency="40 rad/s",
        recorded_amplitude="4 mm",
    )


def _section(**changes: Any) -> Any:
    data = {
        "semichord": 1,
        "a": -0.2,
        "x_theta": 0.1,
        "mu": 20,
        "r2": 0.24,
        "sigma": 0.4,
        "omega_theta": 1,
    } | changes
    return _aerovib().TypicalSection(**data)


def _flutter(**settings: Any) -> float:
    return _flutter_function()(_section(), speed_max=3.2, **settings).flutter_speed_ratio


def _reversal_closed_form() -> float:
    c, b = 0.6, 0.5
    m = 20 * math.pi * 1.225 * b * b
    k_theta = m * b * b * 0.24 * (2 * math.pi * 10) ** 2
    cl_beta = 2 * (math.sqrt(1 - c * c) + math.acos(c))
    cm_beta = -(1 + c) * math.sqrt(1 - c * c) / 2
    return -k_theta * cl_beta / (2 * b * 2 * b * 2 * math.pi * cm_beta)


def _reversal() -> float:
    section = _section(semichord="0.5 m", omega_theta="10 Hz", flap_hinge=0.6)
    return _aerovib().reversal(section, speed_max="120 m/s").reversal_dynamic_pressure


def _theodorsen(k: float, part: str) -> Callable[[], float]:
    def compute() -> float:
        c = complex(_aerovib().theodorsen(k))
        return c.real if part == "F" else c.imag

    return compute


def _coulomb_forced(key: str = "amplitude") -> Callable[[], float]:
    def compute() -> float:
        system = _sdof(mass=10, stiffness=1000, friction_force=20)
        return getattr(_aerovib().harmonic_response(system, force_amplitude=100, frequency=6), key)

    return compute


def _elements() -> Any:
    return _aerovib().elements


def _digits(value: float, significant: int) -> float:
    """Half a unit in the last of ``significant`` printed digits of ``value`` (absolute)."""
    return 0.5 * 10.0 ** (math.floor(math.log10(abs(value))) - significant + 1)


# -- mdof ---------------------------------------------------------------------------------------
def _mdof(**kwargs: Any) -> Any:
    return _aerovib().MDOF(**kwargs)


def _modes(system: Any, **settings: Any) -> Any:
    return _aerovib().modal_analysis(system, **settings)


def _spring(i: int | str, j: int | str, k: Any) -> dict[str, Any]:
    return {"between": [i, j], "stiffness": k}


def _walls(m: float, k: float) -> Any:
    """Rao section 5.3 / example 5.1: masses m, m between walls on springs k, k, k."""
    return _mdof(
        masses=[m, m],
        springs=[_spring("ground", 0, k), _spring(0, 1, k), _spring(1, "ground", k)],
    )


@cache
def _rao_5_3() -> Any:
    return _modes(_mdof(masses=[10, 1], springs=[_spring(0, "ground", 30), _spring(0, 1, 5)]))


@cache
def _rao_torsional() -> np.ndarray:
    system = _mdof(
        masses=[0.2, 0.4], springs=[_spring("ground", 0, "500 N*m/rad"), _spring(0, 1, 500)]
    )
    return _modes(system).natural_frequencies_rad_s / math.sqrt(500 / 0.2)


@cache
def _car() -> Any:
    system = _mdof(
        mass_matrix=[["1000 kg", 0], [0, "810 kg*m^2"]],
        stiffness_matrix=[["40 kN/m", "15 kN"], ["15 kN", "67.5 kN*m"]],
    )
    return _modes(system)


def _car_node(mode: int) -> float:
    shape = _car().mode_shapes[mode]
    return shape[0] / shape[1]  # x / theta [m]


_CHOPRA_M, _CHOPRA_K = 1e4, 2e7  # 10 t and 20 MN/m
_CHOPRA_W = (math.sqrt(_CHOPRA_K / (2 * _CHOPRA_M)), math.sqrt(2 * _CHOPRA_K / _CHOPRA_M))


@cache
def _chopra() -> Any:
    m, k = _CHOPRA_M, _CHOPRA_K
    system = _mdof(
        masses=[2 * m, m],
        springs=[_spring("ground", 0, 2 * k), _spring(0, 1, k)],
        damping={"rayleigh": {"ratios": [0.02, 0.05], "frequencies": list(_CHOPRA_W)}},
    )
    return _modes(system)


def _chopra_shape(mode: int) -> float:
    shape = _chopra().mode_shapes[mode]
    return shape[0] / shape[1]


def _chain_closed_form(count: int, ends: str, j: int, k: float, m: float) -> float:
    """w_j = 2 sqrt(k/m) sin(theta_j / 2) of an equal-mass chain (Yueh 2005)."""
    theta = {
        "fixed-free": (2 * j - 1) * math.pi / (2 * count + 1),
        "fixed-fixed": j * math.pi / (count + 1),
        "free-free": (j - 1) * math.pi / count,
    }[ends]
    return 2 * math.sqrt(k / m) * math.sin(theta / 2)


def _chain(ends: str, j: int, count: int = 12, k: float = 250.0, m: float = 2.5) -> float:
    system = _mdof(chain={"count": count, "mass": m, "stiffness": k, "ends": ends})
    frequencies = _modes(system, count=j).natural_frequencies_rad_s
    return frequencies[j - 1]


def _three_springs() -> Any:
    """Rao section 5.3: 2 kg, 2 kg between walls on 800 N/m springs (w = 20, 34.64 rad/s)."""
    return _mdof(mass_matrix=[[2, 0], [0, 2]], stiffness_matrix=[[1600, -800], [-800, 1600]])


def _rao_5_6(dof: int) -> float:
    return _three_springs().harmonic(force=[10.0, 0.0], frequency=25.0).amplitudes[dof]


def _rao_5_6_closed_form(dof: int) -> float:
    m, k, f, w = 2.0, 800.0, 10.0, 25.0
    d = (k - m * w * w) * (3 * k - m * w * w)
    return abs(((2 * k - m * w * w) * f if dof == 0 else k * f) / d)


def _two_mass_release() -> float:
    r = _three_springs().free(initial_displacement=[1.0, 0.0], duration=0.3, points=2)
    return r.displacement[0][-1]


def _two_mass_step() -> float:
    force = [{"dof": 0, "time": [0, 0.5], "value": [10.0, 10.0]}]
    return _aerovib().time_response(_three_springs(), force=force, points=201).displacement[0][-1]


def _two_mass_step_closed_form() -> float:
    # x1 = sum_r phi_r1^2 F (1 - cos w_r t) / w_r^2, phi_r1^2 = 1 / (2 m) for both modes
    t, f, m = 0.5, 10.0, 2.0
    return sum(f / (2 * m) * (1 - math.cos(w * t)) / w**2 for w in (20.0, math.sqrt(2400 / m)))


_NONPROPORTIONAL = (2.0, 1.0, 300.0, 100.0, 4.0, 0.5)  # m1, m2, k1, k2, c1, c2


def _complex_modes() -> Any:
    m1, m2, k1, k2, c1, c2 = _NONPROPORTIONAL
    system = _mdof(
        masses=[m1, m2],
        springs=[_spring(0, "ground", k1), _spring(0, 1, k2)],
        dampers=[
            {"between": [0, "ground"], "damping": c1},
            {"between": [0, 1], "damping": c2},
        ],
    )
    return system.complex_modes()


def _characteristic_pole() -> complex:
    """The slower pole of det(M s^2 + C s + K) = 0, a quartic in s."""
    m1, m2, k1, k2, c1, c2 = _NONPROPORTIONAL
    p = np.polynomial.Polynomial
    quartic = p([k1 + k2, c1 + c2, m1]) * p([k2, c2, m2]) - p([k2, c2]) ** 2
    upper = [s for s in quartic.roots() if s.imag > 0]
    return complex(min(upper, key=abs))


def _two_mass_w1(m1: float, m2: float, k_ground: float, k_joint: float) -> float:
    """sqrt of the small root of m1 m2 x^2 - ((k_g + k_j) m2 + k_j m1) x + k_g k_j = 0, taken
    as the product of the roots over the large one (no cancellation)."""
    a = m1 * m2
    b = (k_ground + k_joint) * m2 + k_joint * m1
    c = k_ground * k_joint
    big = (b + math.sqrt(b * b - 4 * a * c)) / (2 * a)
    return math.sqrt(c / (a * big))


def _stiff_pair_w1(m1: float, m2: float, k_ground: float, k_joint: float) -> float:
    springs = [_spring(0, "ground", k_ground), _spring(0, 1, k_joint)]
    return _modes(_mdof(masses=[m1, m2], springs=springs)).natural_frequencies_rad_s[0]


def _ground_motion(dof: int) -> Callable[[], float]:
    """Two-storey frame on moving ground (example two_storey_ground_motion): |X_dof|."""

    def compute() -> float:
        from .cli import examples_dir

        path = examples_dir() / "two_storey_ground_motion.toml"
        return float(_aerovib().run(path).analyses[0].result.amplitudes[dof])

    return compute


def _ground_motion_closed_form(dof: int) -> float:
    """Cramer's rule on Z X = ((k1 + i w c1) Y, 0), Z = K - w^2 M + i w C (Chopra 9.4)."""
    w, y, m, k, c = 10.0, 5e-3, 1e4, 4e6, 2e4
    z11 = 2 * k - w * w * m + 2j * w * c
    z22 = k - w * w * m + 1j * w * c
    z12 = -k - 1j * w * c
    det = z11 * z22 - z12 * z12
    g = (k + 1j * w * c) * y
    return abs((z22 * g if dof == 0 else -z12 * g) / det)


# -- absorbers ------------------------------------------------------------------------------
def _absorber(system: Any, **settings: Any) -> Any:
    return _aerovib().vibration_absorber(system, **settings)


def _primary(m: float = 100.0, k: float = 1e6) -> Any:
    return _mdof(masses=[m], springs=[_spring(0, "ground", k)])


_DIESEL_W = 200 * math.pi  # 6000 rpm
_DIESEL_M = 3000 / 9.81  # a 3000 N engine


@cache
def _diesel() -> Any:
    engine = _primary(_DIESEL_M, _DIESEL_M * _DIESEL_W**2)  # resonant at 6000 rpm
    return _absorber(
        engine, absorber_amplitude="2 mm", force_amplitude="250 N", frequency="6000 rpm"
    )


def _diesel_closed_form(mode: int) -> float:
    mu = 125e3 / _DIESEL_W**2 / _DIESEL_M
    sign = -1 if mode == 0 else 1
    return _DIESEL_W * math.sqrt(1 + mu / 2 + sign * math.sqrt(mu + mu * mu / 4))


@cache
def _den_hartog() -> Any:
    return _absorber(_primary(), mass_ratio=0.25, damped=True)


@cache
def _band() -> Any:
    return _absorber(_primary(), mass_ratio=0.2, force_amplitude=100.0, amplitude_limit=1e-4)


def _band_closed_form(end: int) -> float:
    # |X1| = X_st with y = (w / w1)^2: below w1, y^2 - (3 + mu) y + 2 = 0; above, y = 1 + mu
    mu = 0.2
    if end == 1:
        return 100 * math.sqrt(1 + mu)
    return 100 * math.sqrt(((3 + mu) - math.sqrt((3 + mu) ** 2 - 8)) / 2)


# -- strings, rods, shafts ------------------------------------------------------------------
def _continuous() -> Any:
    from . import continuous

    return continuous


_STEEL_ROD = {"youngs_modulus": "200 GPa", "density": "7800 kg/m^3", "area": "2 cm^2"}
_C_STEEL = math.sqrt(200e9 / 7800)


def _rod(boundary: str, mode: int) -> float:
    rod = _aerovib().Rod(length="1.5 m", boundary=boundary, **_STEEL_ROD)
    return rod.modes(count=mode).natural_frequencies_rad_s[mode - 1]


@cache
def _rod_tip_mass() -> np.ndarray:
    # a tip mass equal to the rod's own: beta tan beta = m / M = 1
    rod = _aerovib().Rod(length="1.5 m", tip_mass=1.5 * 7800 * 2e-4, **_STEEL_ROD)
    return rod.modes(count=3).beta_l


@cache
def _stepped_shaft() -> Any:
    shaft = _aerovib().Shaft(
        boundary="fixed-free",
        shear_modulus="80 GPa",
        density="7850 kg/m^3",
        segments=[
            {"length": "600 mm", "diameter": "50 mm"},
            {"length": "400 mm", "diameter": "30 mm"},
        ],
        point_masses=[{"position": "600 mm", "inertia": "0.02 kg m^2"}],
        tip_inertia="0.05 kg m^2",
    )
    return shaft.modes(count=2, tolerance=1e-8)


def _rod_end_force() -> float:
    rod = _aerovib().Rod(
        length=2.0, boundary="fixed-free", youngs_modulus=70e9, density=2700.0, area=1e-4
    )
    return rod.response(frequency=5000.0, force="10 N", modes=200).response_amplitude[0]


def _rod_end_force_closed_form() -> float:
    # u(L) = F sin(kL) / (E A k cos kL), k = w / c
    k = 5000.0 / math.sqrt(70e9 / 2700.0)
    return abs(10 * math.tan(k * 2.0) / (70e9 * 1e-4 * k))


# -- beams ----------------------------------------------------------------------------------
_UNIT_BEAM = {"length": 1, "youngs_modulus": 1, "second_moment": 1, "mass_per_length": 1}


def _beam(**changes: Any) -> Any:
    return _aerovib().Beam(**(_UNIT_BEAM | changes))


@cache
def _beta_l(boundary: str) -> np.ndarray:
    return _beam(boundary=boundary).modes(count=4).beta_l


@cache
def _cantilever_nodes() -> list:
    return _beam().modes(count=3).nodal_points


def _aluminium_strip_system() -> Any:
    """The cantilever of the tip-mass examples: 70 GPa, 40 x 10 mm, 1 m, 1.08 kg; 0.5 kg."""
    return _aerovib().Beam(
        length="1 m",
        youngs_modulus="70 GPa",
        second_moment="3.3333333333e-9 m^4",
        mass_per_length="1.08 kg/m",
        tip_mass="0.5 kg",
    )


@cache
def _aluminium_strip() -> Any:
    return _aluminium_strip_system().modes(count=1)


def _girder(mode: int) -> float:
    beam = _aerovib().Beam(
        length="30 m",
        boundary="pinned-pinned",
        youngs_modulus="210 GPa",
        second_moment="0.095 m^4",
        mass_per_length="6000 kg/m",
    )
    return beam.modes(count=mode).natural_frequencies_hz[mode - 1]


_RECEPTANCE = (1.5, 2e4, 3.0)  # L [m], EI [N m^2], m [kg/m]


def _tip_receptance(frequency: float) -> float:
    length, ei, m = _RECEPTANCE
    beam = _aerovib().Beam(length=length, youngs_modulus=ei, second_moment=1, mass_per_length=m)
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
    beam = _aerovib().Beam(
        **_STOCKY, theory="timoshenko", shear_modulus=80e9, shear_coefficient=5 / 6
    )
    tolerance = {"tolerance": 1e-8} if method == "fem" else {}
    return beam.modes(count=1, method=method, **tolerance).natural_frequencies_rad_s[0]


def _timoshenko_closed_form() -> float:
    """The lower root of Han, Benaroya & Wei's eq. 53 for n = 1 (a quadratic in w^2)."""
    e, g, rho, kappa = 210e9, 80e9, 7850.0, 5 / 6
    area, inertia, k = 0.01, 0.1**4 / 12, math.pi / 0.5
    kga = kappa * g * area
    a = rho * area * rho * inertia
    b = rho * area * (e * inertia * k**2 + kga) + rho * inertia * kga * k**2
    c = kga * e * inertia * k**4
    return math.sqrt(2 * c / (b + math.sqrt(b * b - 4 * a * c)))


_ISSUE_BEAM = {**_STOCKY, "theory": "timoshenko", "shear_coefficient": 5 / 6}


def _timoshenko_mode(boundary: str, mode: int, **changes: Any) -> float:
    beam = _aerovib().Beam(
        **(_ISSUE_BEAM | {"boundary": boundary, "shear_modulus": 210e9 / 2.6} | changes)
    )
    return beam.modes(count=mode).natural_frequencies_rad_s[mode - 1]


def _timoshenko_upper_root() -> float:
    """The upper root of Han, Benaroya & Wei's eq. 53 for n = 1, G = E / 2.6."""
    e, g, rho, kappa = 210e9, 210e9 / 2.6, 7850.0, 5 / 6
    area, inertia, k = 0.01, 0.1**4 / 12, math.pi / 0.5
    kga = kappa * g * area
    a = rho * area * rho * inertia
    b = rho * area * (e * inertia * k**2 + kga) + rho * inertia * kga * k**2
    c = kga * e * inertia * k**4
    return math.sqrt((b + math.sqrt(b * b - 4 * a * c)) / (2 * a))


def _cutoff() -> float:
    """omega_c = sqrt(kappa G A / rho I) of the stocky beam, G = E / 2.6."""
    return math.sqrt(5 / 6 * 210e9 / 2.6 * 0.01 / (7850.0 * 0.1**4 / 12))


_RAIL = {  # UIC 60 rail, 10 m pinned-pinned, on k_f = 40 MN/m^2
    "length": "10 m",
    "boundary": "pinned-pinned",
    "youngs_modulus": "210 GPa",
    "second_moment": "30.55e-6 m^4",
    "mass_per_length": "60.2 kg/m",
}


def _loaded_beam(mode: int, settings: dict | None = None, **changes: Any) -> Any:
    return _aerovib().Beam(**(_RAIL | changes)).modes(count=mode, **(settings or {}))


def _loaded_closed_form(n: int, foundation: float, axial: float) -> float:
    """omega_n^2 = (EI k^4 + P k^2 + k_f) / m, k = n pi / L."""
    k = n * math.pi / 10.0
    return math.sqrt((210e9 * 30.55e-6 * k**4 + axial * k**2 + foundation) / 60.2)


def _buckling(boundary: str) -> float:
    return _beam(boundary=boundary, axial_force=-1e-3).modes(count=1).buckling_load


# -- Lagrange's equations --------------------------------------------------------------------
_G = 9.81
"""The gravity of the Lagrange cases [m/s^2]."""


def _lagrange(**kwargs: Any) -> Any:
    return _aerovib().LagrangeSystem(**kwargs)


def _pendulum(length: float) -> Any:
    return _lagrange(
        coordinates=["theta"],
        parameters={"m": "1.5 kg", "L": f"{length} m", "g": f"{_G} m/s^2"},
        kinetic_energy="m*L^2*theta_dot^2/2",
        potential_energy="-m*g*L*cos(theta)",
    )


def _pendulum_period() -> float:
    from .symbolic import simulate

    r = simulate(_pendulum(1.0), initial={"theta": "90 deg"}, duration="4 s", points=401)
    return r.period


@cache
def _double_pendulum() -> np.ndarray:
    system = _lagrange(
        coordinates=["theta1", "theta2"],
        parameters={"m1": 1.0, "m2": 1.0, "l1": 1.0, "l2": 1.0, "g": _G},
        kinetic_energy=(
            "m1*l1^2*theta1_dot^2/2 + m2/2*(l1^2*theta1_dot^2 + l2^2*theta2_dot^2"
            " + 2*l1*l2*theta1_dot*theta2_dot*cos(theta1 - theta2))"
        ),
        potential_energy="-(m1 + m2)*g*l1*cos(theta1) - m2*g*l2*cos(theta2)",
    )
    return system.natural_frequencies_rad_s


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
    system = _lagrange(
        coordinates=["theta"],
        parameters={"m": 2.0, "L": 1.0, "k": 50.0, "a": 0.6, "g": _G},
        kinetic_energy="(m*L^2/3)*theta_dot^2/2",
        potential_energy="m*g*(L/2)*(1 - cos(theta)) + k*(a*sin(theta))^2/2",
    )
    return system.natural_frequencies_rad_s[0]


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
    from .symbolic import lagrange_modes

    system = _lagrange(
        coordinates=["x"],
        parameters={"m": 2.0, "k": 800.0, "c": 8.0},
        kinetic_energy="m*x_dot^2/2",
        potential_energy="k*x^2/2",
        dissipation="c*x_dot^2/2",
    )
    return lagrange_modes(system).damping_ratios[0]


def _forced_lagrange() -> float:
    from .symbolic import simulate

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


# -- approximate methods ---------------------------------------------------------------------
def _rayleigh(system: Any, **settings: Any) -> float:
    return _aerovib().rayleigh(system, **settings).natural_frequency_rad_s


def _dunkerley(system: Any) -> float:
    return _aerovib().dunkerley(system).natural_frequency_rad_s


def _three_masses() -> Any:
    """Rao sections 7.2-7.5: three unit masses on unit springs, fixed-free."""
    return _mdof(masses=[1, 1, 1], stiffness_matrix=[[2, -1, 0], [-1, 2, -1], [0, -1, 1]])


_FLEX = np.array([[9, 11, 7], [11, 16, 11], [7, 11, 9]]) / 768  # l^3 / EI = 1


def _rao_7_1() -> float:
    return _dunkerley(_mdof(masses=[1, 1, 1], stiffness_matrix=np.linalg.inv(_FLEX).tolist()))


_PULLEYS = (210e9 * 1.2566370614e-7, 9.8646009, 1.2, 20.0)  # EI, m, L, M


def _pulleys() -> float:
    ei, m, length, mass = _PULLEYS
    beam = _aerovib().Beam(
        length=length,
        boundary="pinned-pinned",
        youngs_modulus=ei,
        second_moment=1,
        mass_per_length=m,
        point_masses=[{"position": p * length, "mass": mass} for p in (0.25, 0.5, 0.75)],
    )
    return _dunkerley(beam)


def _pulleys_closed_form() -> float:
    ei, m, length, mass = _PULLEYS
    return (m * length**4 / (math.pi**4 * ei) + 34 / 768 * mass * length**3 / ei) ** -0.5


_TWO_MASS_CANTILEVER = (1.5, 3.0, 0.4, 2.0)  # L, EI, m, M


def _cantilever_two_masses() -> float:
    length, ei, m, mass = _TWO_MASS_CANTILEVER
    beam = _aerovib().Beam(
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
    shaft = _aerovib().Shaft(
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
    r = _aerovib().rayleigh_ritz(system, terms=terms, **settings)
    return r.natural_frequencies_rad_s[mode - 1]


@cache
def _shear_frame() -> Any:
    frame = _mdof(
        chain={"count": 3, "mass": "1000 kg", "stiffness": "1.5 MN/m", "ends": "fixed-free"}
    )
    return _aerovib().matrix_iteration(frame, modes=3)


# -- wing -----------------------------------------------------------------------------------
_GOLAND = {
    "semispan": "20 ft",
    "chord": "6 ft",
    "mass_per_length": "35.71 kg/m",
    "inertia_per_length": "8.64 kg*m",
    "bending_stiffness": "9.77e6 N*m^2",
    "torsional_stiffness": "0.987e6 N*m^2",
    "elastic_axis": 0.33,
    "center_of_gravity": 0.43,
}
"""The Goland wing (Goland 1945), SI in the wing's keys."""


def _wing(**changes: Any) -> Any:
    return _aerovib().Wing(**(_GOLAND | changes))


def _wing_divergence(**changes: Any) -> float:
    from .aero.static import divergence as wing_divergence

    return wing_divergence(_wing(**changes)).divergence_dynamic_pressure


def _wing_divergence_closed_form(elastic_axis: float = 0.33, a0: float = 2 * math.pi) -> float:
    # q_D = pi^2 GJ / (4 e c a0 L^2), e = (x_ea - 1/4) c
    length, chord, gj = 6.096, 1.8288, 0.987e6
    e = (elastic_axis - 0.25) * chord
    return math.pi**2 * gj / (4 * e * chord * a0 * length**2)


def _goland_speed() -> float:
    from .aero.static import divergence as wing_divergence

    return wing_divergence(_wing()).divergence_speed


@cache
def _uncoupled_wing() -> np.ndarray:
    return _wing(center_of_gravity=0.33, modes=(4, 3)).properties().natural_frequencies_rad_s


@cache
def _coupled_wing() -> np.ndarray:
    return _wing(modes=(12, 12)).properties().natural_frequencies_rad_s


@cache
def _goland_flutter() -> Any:
    return _flutter_function()(_wing(modes=(4, 3)), speed_max="200 m/s", convergence=False)


def _aileron_reversal() -> float:
    from .aero.static import reversal as wing_reversal

    wing = _wing(modes=(2, 24), aileron_start=0.6, aileron_end=0.9, aileron_chord=0.2)
    return wing_reversal(wing, speed_max="300 m/s").reversal_dynamic_pressure


@cache
def _fe_goland() -> np.ndarray:
    return _wing(structure="finite_elements").properties().natural_frequencies_rad_s


@cache
def _stepped_wing() -> np.ndarray:
    from .cli import examples_dir

    wing = _aerovib().load(examples_dir() / "wing_tip_store.toml").system
    return wing.properties().natural_frequencies_rad_s


def _stepped_divergence_exact() -> float:
    # GJ_1 on [0, L/2], GJ_2 on [L/2, L]: theta = A sin(l1 y), then B cos(l2 (L - y)), with
    # theta and GJ theta' continuous: GJ2 l2 sin(l1 L/2) sin(l2 L/2) = GJ1 l1 cos cos
    import scipy.optimize

    length, c, a0, gj1, gj2 = 6.096, 1.8288, 2 * math.pi, 1.2e6, 0.6e6
    e = 0.08 * c

    def f(q: float) -> float:
        l1, l2 = math.sqrt(q * c * e * a0 / gj1), math.sqrt(q * c * e * a0 / gj2)
        h = length / 2
        return gj2 * l2 * math.sin(l1 * h) * math.sin(l2 * h) - gj1 * l1 * math.cos(
            l1 * h
        ) * math.cos(l2 * h)

    return scipy.optimize.brentq(f, 1000, 40000, xtol=1e-12, rtol=1e-15)


def _stepped_divergence() -> float:
    stations = {
        "position": [0, 0.5],
        "torsional_stiffness": [1.2e6, 0.6e6],
        "interpolation": "step",
    }
    keys = {k: v for k, v in _GOLAND.items() if k != "torsional_stiffness"}
    wing = _aerovib().Wing(**keys, structure="finite_elements", elements=20, stations=stations)
    return wing.divergence_dynamic_pressure()


_HALE = {
    "semispan": 16.0,
    "chord": 1.0,
    "mass_per_length": 0.75,
    "inertia_per_length": 0.1,
    "bending_stiffness": 2e4,
    "torsional_stiffness": 1e4,
    "elastic_axis": 0.5,
    "center_of_gravity": 0.5,
    "air_density": 0.0889,
}
"""The HALE wing of Patil, Hodges & Cesnik (2001), at 20 km."""


@cache
def _hale_flutter() -> Any:
    return _flutter_function()(_aerovib().Wing(**_HALE), speed_max=45, convergence=False)


def _hale_divergence() -> float:
    from .aero.static import divergence as wing_divergence

    return wing_divergence(_aerovib().Wing(**_HALE)).divergence_speed


_STORE = {"position": 1.0, "mass": 40.0, "inertia": 1.0, "offset": 0.2}
"""A 40 kg store at the Goland wing's tip, 0.2 m aft of the elastic axis, 1 kg m^2."""

STRIP_EXACT = (
    "exact strip theory: the transfer matrices of the wing's pieces in harmonic motion with "
    "Theodorsen's lift and moment (NACA Report 496, 1935) and the store's jumps, det = 0 in "
    "(U, omega) by Newton's method (tests/aero/test_wing_fe.py, flutter_determinant)"
)


@cache
def _store_flutter(structure: str) -> Any:
    modes = 10 if structure == "finite_elements" else (8, 8)
    wing = _wing(structure=structure, modes=modes, point_masses=[_STORE])
    return _flutter_function()(wing, speed_max="300 m/s", points=61, convergence=False)


@cache
def _tip_store_example_flutter() -> Any:
    from .cli import examples_dir

    wing = _aerovib().load(examples_dir() / "wing_tip_store.toml").system
    return _flutter_function()(wing, speed_max="400 m/s", points=81, convergence=False)


def _tip_loss_divergence_exact() -> float:
    # GJ theta'' + q e c a0 sqrt(1 - xi^2) theta = 0, theta(0) = theta'(L) = 0: shooting
    import scipy.integrate
    import scipy.optimize

    def tip_slope(lam: float) -> float:
        sol = scipy.integrate.solve_ivp(
            lambda x, z: [z[1], -lam * math.sqrt(max(1 - x * x, 0.0)) * z[0]],
            (0.0, 1.0),
            [0.0, 1.0],
            method="DOP853",
            rtol=1e-13,
            atol=1e-15,
        )
        return float(sol.y[1, -1])

    lam = scipy.optimize.brentq(tip_slope, 3.0, 4.5, xtol=1e-15, rtol=1e-15)
    wing = _wing()
    e = 0.08 * wing.chord
    return lam * wing.torsional_stiffness / (e * wing.chord * 2 * math.pi * wing.semispan**2)


# -- gusts ----------------------------------------------------------------------------------
def _gust() -> Any:
    from types import SimpleNamespace

    from .aero import random, spectra

    return SimpleNamespace(
        **{k: getattr(spectra, k) for k in spectra.__all__}, buffet=random.buffet
    )


def _spectrum_variance(spectrum: str) -> float:
    g = _gust()
    sigma, length, speed = 2.5, 300.0, 80.0
    corner = speed / length / (g.VON_KARMAN_A if spectrum == "von_karman" else 1)
    x, w = g.frequency_quadrature([-corner + 0j], frequency_max=50.0)
    return float(w @ g.gust_psd(spectrum, x, sigma, length, speed))


def _sears(part: str) -> float:
    s = complex(_gust().sears_function(0.5))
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
    from .sdof import magnification_factor

    m, wn, zeta, s0 = _WHITE_NOISE
    p = _sdof(mass=m, stiffness=m * wn**2, damping_ratio=zeta).properties()
    g = _gust()
    wd = p.damped_frequency_rad_s
    x, w = g.frequency_quadrature([complex(-zeta * wn, wd)])
    receptance = magnification_factor(x / p.natural_frequency_rad_s, p.damping_ratio) / (m * wn**2)
    rms, n0 = g.spectral_moments(x, w, 2 * s0 * receptance**2)  # one-sided: 2 S0 |H|^2
    return float(rms), float(n0)


def _buffet_table() -> float:
    wing = _wing(modes=(2, 2), damping_ratio=0.02)
    r = _gust().buffet(wing, speed=60.0, frequencies=[5.0, 40.0, 100.0], psd=[50, 50, 0])
    return r.input_rms


_A_VON_KARMAN = math.gamma(1 / 3) / (math.sqrt(math.pi) * math.gamma(5 / 6))


# -- servo ----------------------------------------------------------------------------------
def _servo(system: Any, **settings: Any) -> Any:
    return _aerovib().servo_analysis(system, **settings)


def _servo_section() -> Any:
    return _aerovib().TypicalSection(
        semichord="0.5 m",
        a=-0.2,
        x_theta=0.1,
        mu=20,
        r2=0.24,
        sigma=0.4,
        omega_theta="10 Hz",
        flap_hinge=0.6,
    )


@cache
def _servo_jones() -> Any:
    return _servo(
        _servo_section(),
        theodorsen_function="rt_jones",
        lag_roots=[0.0455, 0.3],
        speed_max="100 m/s",
    )


def _rfa_ratio(system: str) -> float:
    if system == "section":
        r = _servo(_servo_section(), speed_max="100 m/s")
    else:
        wing = _wing(aileron_start=0.6, aileron_end=0.9, aileron_chord=0.2)
        r = _servo(wing, speed_max="200 m/s", gain_points=2)
    return r.open_loop_flutter_speed / r.pk_flutter_speed


RAO = "Rao, Mechanical Vibrations, 6th ed. (SI)"
HP = "Hodges & Pierce, Introduction to Structural Dynamics and Aeroelasticity, 2nd ed."
BAH = "Bisplinghoff, Ashley & Halfman, Aeroelasticity, Table 5-1 (four decimals)"

_THEODORSEN = [
    (0.1, 0.8319, -0.1723),
    (0.3, 0.6650, -0.1793),
    (0.5, 0.5979, -0.1507),
    (1.0, 0.5394, -0.1003),
]
_B = 4 * 20 / (math.pi * 100)  # Coulomb: 4 F_friction / (pi F0)


def _den_hartog_coulomb(r: float, beta: float) -> float:
    """Den Hartog (1931): X k / F0 of the continuous motion without viscous damping."""
    u = math.sin(math.pi / r) / (r * (1 + math.cos(math.pi / r)))
    return math.sqrt(1 / (1 - r * r) ** 2 - (beta * u) ** 2)


CASES: tuple[Case, ...] = (
    # -- harmonic motion -------------------------------------------------------------------
    Case(
        "harmonic-amplitude",
        "harmonic motion",
        "x = 0.03 cos 30t + 0.4 sin 30t: amplitude X",
        f"{RAO}, section 1.10",
        0.401123,
        lambda: _harmonic_motion().properties().amplitude,
        5e-7 / 0.401123,
        "m",
        value="exact",
        method="closed form",
    ),
    Case(
        "harmonic-hz",
        "harmonic motion",
        "the same motion: frequency",
        f"{RAO}, section 1.10",
        4.77465,
        lambda: _harmonic_motion().properties().frequency_hz,
        5e-6 / 4.77465,
        "Hz",
        value="exact",
        method="closed form",
    ),
    Case(
        "harmonic-rpm",
        "harmonic motion",
        "the same motion: frequency in rpm",
        f"{RAO}, section 1.10",
        286.479,
        lambda: _harmonic_motion().properties().frequency_rpm,
        5e-4 / 286.479,
        "rpm",
        value="exact",
        method="closed form",
    ),
    Case(
        "harmonic-sum-amplitude",
        "harmonic motion",
        "10 cos wt + 15 cos(wt + 2) = X cos(wt + alpha): X",
        f"{RAO}, Example 1.18 (from rounded intermediates)",
        14.1477,
        lambda: _rao_1_18().amplitude,
        1e-5,
        value="exact",
        method="closed form, phasor sum",
    ),
    Case(
        "harmonic-sum-phase",
        "harmonic motion",
        "the same sum: alpha",
        f"{RAO}, Example 1.18 (from rounded intermediates)",
        74.5963,
        lambda: math.degrees(-_rao_1_18().cosine_phase),
        1e-5,
        "deg",
        value="exact",
        method="closed form, phasor sum",
    ),
    Case(
        "harmonic-beats",
        "harmonic motion",
        "beats of 1 cm at 20 and 21 rad/s: beat period 2 pi / (w2 - w1)",
        f"{RAO}, Example 1.22 (closed form)",
        2 * math.pi,
        lambda: _beats().beat_period,
        CLOSED_FORM,
        "s",
        value="exact",
        method="closed form",
    ),
    # -- elements --------------------------------------------------------------------------
    Case(
        "elements-helical",
        "elements",
        "helical spring G = 80 GPa, d = 5 mm, D = 50 mm, n = 10: k = G d^4 / (8 n D^3)",
        f"{RAO}, Table 1.1",
        5000.0,
        lambda: _elements().helical("80 GPa", "5 mm", "50 mm", 10),
        CLOSED_FORM,
        "N/m",
        value="exact",
        method="closed form",
    ),
    Case(
        "elements-axial-bar",
        "elements",
        "bar E = 200 GPa, A = 1 cm^2, L = 2 m: k = E A / L",
        f"{RAO}, Table 1.1",
        1e7,
        lambda: _elements().axial_bar("200 GPa", "2 m", area="1 cm^2"),
        CLOSED_FORM,
        "N/m",
        value="exact",
        method="closed form",
    ),
    Case(
        "elements-cantilever",
        "elements",
        "cantilever E I = 2000 N m^2, L = 1 m, tip load: k = 3 E I / L^3",
        f"{RAO}, Table 1.1",
        6000.0,
        lambda: _elements().cantilever("200 GPa", "1e-8 m^4", "1 m"),
        CLOSED_FORM,
        "N/m",
        value="exact",
        method="closed form",
    ),
    Case(
        "elements-simply-supported",
        "elements",
        "simply supported beam E I = 2000 N m^2, L = 2 m, central load: k = 48 E I / L^3",
        f"{RAO}, Table 1.1",
        12000.0,
        lambda: _elements().simply_supported_center(200e9, 1e-8, 2.0),
        CLOSED_FORM,
        "N/m",
        value="exact",
        method="closed form",
    ),
    Case(
        "elements-torsion-shaft",
        "elements",
        "solid shaft G = 80 GPa, d = 10 mm, L = 1 m: k_t = G pi d^4 / (32 L)",
        f"{RAO}, Table 1.1 and section 2.3",
        25 * math.pi,
        lambda: _elements().torsion_shaft("80 GPa", "1 m", diameter="10 mm"),
        CLOSED_FORM,
        "N m/rad",
        value="exact",
        method="closed form",
    ),
    Case(
        "elements-series",
        "elements",
        "two springs of 8 kN/m in series",
        f"{RAO}, section 1.7.4",
        4000.0,
        lambda: _elements().evaluate({"series": ["8 kN/m", "8 kN/m"]}, "stiffness")[0],
        CLOSED_FORM,
        "N/m",
        value="exact",
        method="closed form",
    ),
    # -- sdof properties and free vibration ------------------------------------------------
    Case(
        "sdof-natural-frequency",
        "sdof free",
        "10 kg on 4 kN/m: w_n = sqrt(k / m)",
        f"{RAO}, section 2.2",
        20.0,
        lambda: _sdof(mass="10 kg", stiffness="4 kN/m").natural_frequency_rad_s,
        CLOSED_FORM,
        "rad/s",
        value="exact",
        method="closed form",
    ),
    Case(
        "sdof-static-deflection",
        "sdof free",
        "10 kg on 4 kN/m: static deflection m g / k",
        f"{RAO}, section 2.2",
        10 * 9.81 / 4000,
        lambda: _sdof(mass=10, stiffness=4000, gravity="9.81 m/s^2").properties().static_deflection,
        CLOSED_FORM,
        "m",
        value="exact",
        method="closed form",
    ),
    Case(
        "sdof-torsional-pendulum",
        "sdof free",
        "disc J = 0.05 kg m^2 on a steel wire G = 80 GPa, d = 3 mm, L = 1 m: w_n",
        f"{RAO}, section 2.3 (closed form)",
        math.sqrt(80e9 * math.pi * 0.003**4 / 32 / 0.05),
        lambda: (
            _sdof(
                coordinate="rotation",
                inertia="0.05 kg m^2",
                stiffness={
                    "torsion_shaft": {
                        "shear_modulus": "80 GPa",
                        "diameter": "3 mm",
                        "length": "1 m",
                    }
                },
            ).natural_frequency_rad_s
        ),
        CLOSED_FORM,
        "rad/s",
        value="exact",
        method="closed form",
    ),
    Case(
        "sdof-rayleigh-cantilever",
        "sdof free",
        "50 kg on the tip of a 42.4 kg steel cantilever (60 x 60 mm, 1.5 m): "
        "w_n with m_eq = M + 33/140 m_beam",
        f"{RAO}, section 2.5 (Rayleigh)",
        math.sqrt(3 * 210e9 * (0.06**4 / 12) / 1.5**3 / (50 + 33 / 140 * 42.4)),
        lambda: (
            _sdof(
                mass={"sum": ["50 kg", {"cantilever": "42.4 kg"}]},
                stiffness={
                    "cantilever": {
                        "youngs_modulus": "210 GPa",
                        "width": "60 mm",
                        "height": "60 mm",
                        "length": "1.5 m",
                    }
                },
            ).natural_frequency_rad_s
        ),
        CLOSED_FORM,
        "rad/s",
        value="approximate",
        method="Rayleigh's effective mass, 33/140 of the beam's",
    ),
    Case(
        "sdof-critical-damping",
        "sdof free",
        "gun barrel 500 kg, recoil spring 10 kN/m: c_c",
        f"{RAO}, section 2.6 (gun recoil example)",
        2 * math.sqrt(10_000 * 500),
        lambda: (
            _sdof(mass="500 kg", stiffness="10 kN/m", damping_ratio=1.0)
            .properties()
            .critical_damping
        ),
        CLOSED_FORM,
        "N s/m",
        value="exact",
        method="closed form",
    ),
    Case(
        "sdof-log-decrement",
        "sdof free",
        "zeta = 0.1: log decrement 2 pi zeta / sqrt(1 - zeta^2)",
        f"{RAO}, section 2.6",
        2 * math.pi * 0.1 / math.sqrt(0.99),
        lambda: _sdof(mass=10, stiffness=4000, damping_ratio=0.1).properties().log_decrement,
        CLOSED_FORM,
        value="exact",
        method="closed form",
    ),
    Case(
        "sdof-gun-recoil",
        "sdof free",
        "the barrel returns critically damped from v0 = 4.86261 m/s: x at t = 1 / w_n",
        f"{RAO}, section 2.6 (gun recoil example: recoil 0.4 m)",
        0.4,
        lambda: (
            _aerovib()
            .free_vibration(
                _sdof(mass="500 kg", stiffness="10 kN/m", damping_ratio=1.0),
                initial_velocity="4.86261 m/s",
                duration=1 / math.sqrt(20),
                points=2,
            )
            .displacement[-1]
        ),
        1e-5,
        "m",
        value="exact",
        method="closed form, critically damped free vibration",
    ),
    Case(
        "sdof-coulomb-half-cycles",
        "sdof free",
        "Coulomb friction F/k = 1.25 mm, x0 = 10 cm: half cycles until it stops",
        f"{RAO}, section 2.9",
        40,
        lambda: (
            _aerovib()
            .free_vibration(
                _sdof(mass=1, stiffness="157.913670417 N/m", friction_force="0.197392088 N"),
                initial_displacement="10 cm",
                points=4001,
            )
            .half_cycles
        ),
        0.0,
        value="exact",
        method="closed form, half cycle by half cycle",
    ),
    Case(
        "sdof-gun-recoil-peak",
        "sdof free",
        "the barrel recoils critically damped from v0 = 4.86261 m/s: the peak of x(t)",
        f"{RAO}, section 2.6 (gun recoil example: maximum recoil 0.4 m)",
        0.4,
        lambda: (
            _aerovib()
            .free_vibration(
                _sdof(mass="500 kg", stiffness="10 kN/m", damping_ratio=1.0),
                initial_velocity="4.86261 m/s",
            )
            .peak_displacement
        ),
        1e-5,
        "m",
        value="exact",
        method="closed form, critically damped free vibration",
    ),
    # -- sdof forced -----------------------------------------------------------------------
    Case(
        "forced-peak",
        "sdof forced",
        "zeta = 0.1: peak magnification 1 / (2 zeta sqrt(1 - zeta^2))",
        f"{RAO}, eq. 3.34",
        1 / (2 * 0.1 * math.sqrt(0.99)),
        lambda: (
            _aerovib()
            .harmonic_response(
                _sdof(mass=4, stiffness=1600, damping_ratio=0.1), force_amplitude=10, frequency=7
            )
            .peak_magnification
        ),
        CLOSED_FORM,
        value="exact",
        method="closed form",
    ),
    Case(
        "forced-isolator",
        "sdof forced",
        "fan of 40 kg at 1000 rpm on springs with r^2 = 11: transmissibility",
        f"{RAO}, chapter 9 (exhaust-fan isolation)",
        0.1,
        lambda: (
            _aerovib()
            .harmonic_response(
                _sdof(mass="40 kg", stiffness=40 * (1000 * 2 * math.pi / 60) ** 2 / 11),
                force_amplitude="500 N",
                frequency="1000 rpm",
            )
            .transmissibility
        ),
        CLOSED_FORM,
        value="exact",
        method="closed form",
    ),
    Case(
        "forced-road-20",
        "sdof forced",
        "car 1200 kg, 400 kN/m, zeta = 0.5 on a road of Y = 5 cm, wavelength 6 m, 20 km/h: X",
        f"{RAO}, section 3.6 (vehicle on a rough road)",
        0.0550,
        lambda: _road(20).amplitude,
        5e-5 / 0.0550,
        "m",
        value="exact",
        method="closed form",
    ),
    Case(
        "forced-road-100",
        "sdof forced",
        "the same car at 100 km/h: X",
        f"{RAO}, section 3.6 (closed form 0.0424660 m)",
        0.0424660,
        lambda: _road(100).amplitude,
        5e-7 / 0.0424660,
        "m",
        value="exact",
        method="closed form",
    ),
    Case(
        "forced-fan-amplitude",
        "sdof forced",
        "fan 380 kg, static deflection 45 mm, unbalance 0.15 kg m at 1750 rpm: X",
        f"{RAO}, chapter 3 problems (rotating unbalance)",
        0.3973e-3,
        lambda: _fan().amplitude,
        5e-8 / 0.3973e-3,
        "m",
        value="exact",
        method="closed form",
    ),
    Case(
        "forced-fan-force",
        "sdof forced",
        "the same fan: force transmitted",
        f"{RAO}, chapter 3 problems (rotating unbalance; rounded intermediates)",
        32.92,
        lambda: _fan().transmitted_force,
        5e-4,
        "N",
        value="exact",
        method="closed form",
    ),
    Case(
        "forced-coulomb",
        "sdof forced",
        "10 kg, 1000 N/m, Coulomb 20 N, F0 = 100 N at r = 0.6: X, exact (continuous motion)",
        "Den Hartog, Trans. ASME APM-53-9 (1931), closed form X k / F0 = sqrt(V0^2 - "
        "(F/F0)^2 U^2), V0 = 1/(1 - r^2), U = sin(pi/r) / (r (1 + cos(pi/r)))",
        100 / 1000 * _den_hartog_coulomb(0.6, 0.2),
        _coulomb_forced(),
        CLOSED_FORM,
        "m",
        value="exact",
        method="Den Hartog's exact solution",
    ),
    Case(
        "forced-coulomb-equivalent-viscous",
        "sdof forced",
        "the same: X of the equivalent viscous approximation (equivalent_viscous_amplitude; "
        "2.6 % below the exact X)",
        f"{RAO}, forced vibration with Coulomb damping (closed form of the approximation)",
        100 / 1000 * math.sqrt(1 - _B**2) / (1 - 0.36),
        _coulomb_forced("equivalent_viscous_amplitude"),
        CLOSED_FORM,
        "m",
        value="approximate",
        method="equivalent viscous damping",
    ),
    # -- instruments -----------------------------------------------------------------------
    Case(
        "instrument-vibrometer",
        "sdof instruments",
        "vibrometer w_n = 4 rad/s, zeta = 0.2, record 8 mm peak to peak at 40 rad/s: Y",
        f"{RAO}, section 10.3 (vibrometer example)",
        3.96e-3,
        lambda: _vibrometer().vibration_amplitude,
        5e-6 / 3.96e-3,
        "m",
        value="exact",
        method="closed form",
    ),
    Case(
        "instrument-accelerometer-zeta",
        "sdof instruments",
        "accelerometer for 0-1 kHz within 1 %: the damping ratio of the widest range",
        f"{RAO}, section 10.3 (zeta 0.65-0.7); the peak touching 1 + e",
        0.655602,
        lambda: _accelerometer().damping_ratio,
        5e-7 / 0.655602,
        value="exact",
        method="closed form of the optimum damping",
    ),
    Case(
        "instrument-accelerometer-fn",
        "sdof instruments",
        "the same design: natural frequency",
        f"{RAO}, section 10.3 (closed form 1714.00 Hz)",
        1714.00,
        lambda: _accelerometer().natural_frequency_hz,
        5e-3 / 1714.0,
        "Hz",
        value="exact",
        method="closed form",
    ),
    Case(
        "instrument-accelerometer-c",
        "sdof instruments",
        "the same design with a 10 g seismic mass: damping c",
        f"{RAO}, section 10.3 (closed form)",
        141.209,
        lambda: _accelerometer().damping,
        5e-4 / 141.209,
        "N s/m",
        value="exact",
        method="closed form",
    ),
    # -- transient -------------------------------------------------------------------------
    Case(
        "step-peak-time",
        "sdof transient",
        "10 kg, 4 kN/m, zeta = 0.1, step of 100 N: peak time pi / w_d",
        f"{RAO}, section 4.7",
        0.157871,
        lambda: _step().peak_time,
        5e-7 / 0.157871,
        "s",
        value="exact",
        method="closed form",
    ),
    Case(
        "step-overshoot",
        "sdof transient",
        "the same step: overshoot e^(-zeta pi / sqrt(1 - zeta^2))",
        f"{RAO}, section 4.7",
        0.729248,
        lambda: _step().overshoot,
        5e-7 / 0.729248,
        value="exact",
        method="closed form",
    ),
    Case(
        "step-peak",
        "sdof transient",
        "the same step: peak displacement",
        f"{RAO}, section 4.7",
        0.0432312,
        lambda: _step().peak_displacement,
        5e-8 / 0.0432312,
        "m",
        value="exact",
        method="closed form",
    ),
    Case(
        "impulse-peak-time",
        "sdof transient",
        "the same system, impulse 5 N s: peak time",
        f"{RAO}, section 4.5.1",
        0.0739019,
        lambda: _impulse().peak_time,
        5e-8 / 0.0739019,
        "s",
        value="exact",
        method="closed form",
    ),
    Case(
        "impulse-peak",
        "sdof transient",
        "the same impulse: peak displacement",
        f"{RAO}, section 4.5.1",
        0.0215650,
        lambda: _impulse().peak_displacement,
        5e-8 / 0.021565,
        "m",
        value="exact",
        method="closed form",
    ),
    Case(
        "transient-blast",
        "sdof transient",
        "frame 10 t, 4 MN/m, blast decaying from 100 kN to 0 in 0.1 s: peak displacement",
        f"{RAO}, section 4.5.2; Biggs, Introduction to Structural Dynamics, ch. 2",
        0.022344,
        lambda: abs(_blast().peak_displacement),
        5e-7 / 0.022344,
        "m",
        value="exact",
        method="exact discretization, first-order hold; peak between samples to 4e-10",
    ),
    Case(
        "shock-amplification",
        "sdof transient",
        "25 Hz isolator, half-sine base shock 30 g_n, 11 ms: residual amplification",
        f"{RAO}, section 4.6; Harris' Shock and Vibration Handbook, 5th ed., ch. 8",
        1.024219,
        lambda: _shock().system_amplification,
        5e-7 / 1.024219,
        value="exact",
        method="exact discretization, peak between samples to 1e-13",
    ),
    Case(
        "shock-acceleration",
        "sdof transient",
        "the same shock: peak absolute acceleration",
        f"{RAO}, section 4.6",
        301.325,
        lambda: _shock().system_max_absolute_acceleration,
        5e-4 / 301.325,
        "m/s^2",
        value="exact",
        method="exact discretization, peak between samples to 1e-13",
    ),
    Case(
        "shock-deflection",
        "sdof transient",
        "the same shock: peak isolator deflection",
        f"{RAO}, section 4.6",
        0.0122122,
        lambda: _shock().system_max_relative_displacement,
        5e-8 / 0.0122122,
        "m",
        value="exact",
        method="exact discretization, peak between samples to 1e-13",
    ),
    Case(
        "periodic-x1",
        "sdof transient",
        "1 kg, 400 N/m, zeta = 0.05, square wave +-10 N of period 1 s: harmonic X_1",
        f"{RAO}, section 4.2",
        0.0352952,
        lambda: _square_wave().response_amplitudes[1],
        5e-8 / 0.0352952,
        "m",
        value="exact",
        method="closed form of each harmonic",
    ),
    Case(
        "periodic-x3",
        "sdof transient",
        "the same forcing: harmonic X_3 (near resonance)",
        f"{RAO}, section 4.2",
        0.0725859,
        lambda: _square_wave().response_amplitudes[3],
        5e-8 / 0.0725859,
        "m",
        value="exact",
        method="closed form of each harmonic",
    ),
    Case(
        "periodic-x5",
        "sdof transient",
        "the same forcing: harmonic X_5",
        f"{RAO}, section 4.2",
        0.00431377,
        lambda: _square_wave().response_amplitudes[5],
        5e-9 / 0.00431377,
        "m",
        value="exact",
        method="closed form of each harmonic",
    ),
    Case(
        "periodic-peak",
        "sdof transient",
        "the same forcing: peak of the periodic response",
        f"{RAO}, section 4.2 (exact periodic solution)",
        0.100248,
        lambda: abs(_square_wave().peak_displacement),
        5e-7 / 0.100248,
        "m",
        value="exact",
        method="Fourier series summed to 1e-8, peak read between samples",
    ),
    # -- mdof modes ------------------------------------------------------------------------
    Case(
        "mdof-rao-5-1-w1",
        "mdof modes",
        "3 kg, 3 kg between walls on springs of 1200 N/m: w_1 = sqrt(k / m)",
        f"{RAO}, example 5.1",
        20.0,
        lambda: _modes(_walls(3.0, 1200.0)).natural_frequencies_rad_s[0],
        CLOSED_FORM,
        "rad/s",
        value="exact",
        method="eigenvalues of K and M",
    ),
    Case(
        "mdof-rao-5-1-w2",
        "mdof modes",
        "the same system: w_2 = sqrt(3 k / m)",
        f"{RAO}, example 5.1",
        math.sqrt(3 * 1200 / 3),
        lambda: _modes(_walls(3.0, 1200.0)).natural_frequencies_rad_s[1],
        CLOSED_FORM,
        "rad/s",
        value="exact",
        method="eigenvalues of K and M",
    ),
    Case(
        "mdof-rao-5-3-w1",
        "mdof modes",
        "m1 = 10 kg, m2 = 1 kg, k1 = 30 N/m (ground), k2 = 5 N/m: w_1 (w_1^2 = 2.5)",
        f"{RAO}, example 5.3",
        math.sqrt(2.5),
        lambda: _rao_5_3().natural_frequencies_rad_s[0],
        CLOSED_FORM,
        "rad/s",
        value="exact",
        method="eigenvalues of K and M",
    ),
    Case(
        "mdof-rao-5-3-w2",
        "mdof modes",
        "the same system: w_2 (w_2^2 = 6)",
        f"{RAO}, example 5.3",
        math.sqrt(6.0),
        lambda: _rao_5_3().natural_frequencies_rad_s[1],
        CLOSED_FORM,
        "rad/s",
        value="exact",
        method="eigenvalues of K and M",
    ),
    Case(
        "mdof-rao-5-3-shape1",
        "mdof modes",
        "the same system: mode 1, X2 / X1",
        f"{RAO}, example 5.3",
        2.0,
        lambda: _rao_5_3().mode_shapes[0, 1] / _rao_5_3().mode_shapes[0, 0],
        CLOSED_FORM,
        value="exact",
        method="eigenvalues of K and M",
    ),
    Case(
        "mdof-rao-5-3-shape2",
        "mdof modes",
        "the same system: mode 2, X2 / X1",
        f"{RAO}, example 5.3",
        -5.0,
        lambda: _rao_5_3().mode_shapes[1, 1] / _rao_5_3().mode_shapes[1, 0],
        CLOSED_FORM,
        value="exact",
        method="eigenvalues of K and M",
    ),
    Case(
        "mdof-rao-torsional-1",
        "mdof modes",
        "discs J0, 2 J0 on shafts kt, kt (grounded): w_1 / sqrt(kt / J0)",
        f"{RAO}, chapter 5, torsional system (four decimals; (5 - sqrt 17) / 4 under the root)",
        0.4682,
        lambda: _rao_torsional()[0],
        5e-5,
        absolute=True,
        value="exact",
        method="eigenvalues of K and M",
    ),
    Case(
        "mdof-rao-torsional-2",
        "mdof modes",
        "the same system: w_2 / sqrt(kt / J0)",
        f"{RAO}, chapter 5, torsional system (four decimals; (5 + sqrt 17) / 4 under the root)",
        1.5102,
        lambda: _rao_torsional()[1],
        5e-5,
        absolute=True,
        value="exact",
        method="eigenvalues of K and M",
    ),
    Case(
        "mdof-car-w1",
        "mdof modes",
        "car 1000 kg, J = 810 kg m^2, axles 1 m / 1.5 m, springs 18 / 22 kN/m: w_1 (bounce-pitch)",
        f"{RAO}, section 5.6 (the automobile example)",
        5.8593,
        lambda: _car().natural_frequencies_rad_s[0],
        5e-5,
        "rad/s",
        absolute=True,
        value="exact",
        method="eigenvalues of K and M",
    ),
    Case(
        "mdof-car-w2",
        "mdof modes",
        "the same car: w_2",
        f"{RAO}, section 5.6 (the automobile example)",
        9.4341,
        lambda: _car().natural_frequencies_rad_s[1],
        5e-5,
        "rad/s",
        absolute=True,
        value="exact",
        method="eigenvalues of K and M",
    ),
    Case(
        "mdof-car-node1",
        "mdof modes",
        "the same car: mode 1, x / theta (the node 2.6461 m behind the centre of gravity)",
        f"{RAO}, section 5.6 (the automobile example)",
        -2.6461,
        lambda: _car_node(0),
        5e-5,
        "m",
        absolute=True,
        value="exact",
        method="eigenvalues of K and M",
    ),
    Case(
        "mdof-car-node2",
        "mdof modes",
        "the same car: mode 2, x / theta",
        f"{RAO}, section 5.6 (the automobile example)",
        0.3061,
        lambda: _car_node(1),
        5e-5,
        "m",
        absolute=True,
        value="exact",
        method="eigenvalues of K and M",
    ),
    Case(
        "mdof-chopra-w1",
        "mdof modes",
        "shear frame m1 = 2m, m2 = m, k1 = 2k, k2 = k (m = 10 t, k = 20 MN/m): w_1 = sqrt(k/2m)",
        "Chopra, Dynamics of Structures, 4th ed., chapter 10 (two-storey shear frame)",
        _CHOPRA_W[0],
        lambda: _chopra().natural_frequencies_rad_s[0],
        CLOSED_FORM,
        "rad/s",
        value="exact",
        method="eigenvalues of K and M",
    ),
    Case(
        "mdof-chopra-w2",
        "mdof modes",
        "the same frame: w_2 = sqrt(2k/m)",
        "Chopra, Dynamics of Structures, 4th ed., chapter 10 (two-storey shear frame)",
        _CHOPRA_W[1],
        lambda: _chopra().natural_frequencies_rad_s[1],
        CLOSED_FORM,
        "rad/s",
        value="exact",
        method="eigenvalues of K and M",
    ),
    Case(
        "mdof-chopra-shape1",
        "mdof modes",
        "the same frame: mode 1, floor 1 / floor 2 (phi_1 = (1/2, 1))",
        "Chopra, Dynamics of Structures, 4th ed., chapter 10 (two-storey shear frame)",
        0.5,
        lambda: _chopra_shape(0),
        CLOSED_FORM,
        value="exact",
        method="eigenvalues of K and M",
    ),
    Case(
        "mdof-chopra-shape2",
        "mdof modes",
        "the same frame: mode 2, floor 1 / floor 2 (phi_2 = (-1, 1))",
        "Chopra, Dynamics of Structures, 4th ed., chapter 10 (two-storey shear frame)",
        -1.0,
        lambda: _chopra_shape(1),
        CLOSED_FORM,
        value="exact",
        method="eigenvalues of K and M",
    ),
    Case(
        "mdof-rayleigh-damping-1",
        "mdof modes",
        "the same frame, Rayleigh damping fitted to 2 % at w_1 and 5 % at w_2: zeta_1",
        "Chopra, Dynamics of Structures, 4th ed., section 11.4.1, eqs. 11.4.3 and 11.4.9",
        0.02,
        lambda: _chopra().damping_ratios[0],
        CLOSED_FORM,
        value="exact",
        method="closed form, Rayleigh damping fitted at two modes",
    ),
    Case(
        "mdof-rayleigh-damping-2",
        "mdof modes",
        "the same damping: zeta_2",
        "Chopra, Dynamics of Structures, 4th ed., section 11.4.1, eqs. 11.4.3 and 11.4.9",
        0.05,
        lambda: _chopra().damping_ratios[1],
        CLOSED_FORM,
        value="exact",
        method="closed form, Rayleigh damping fitted at two modes",
    ),
    Case(
        "mdof-chain-fixed-free-1",
        "mdof modes",
        "12 masses of 2.5 kg on 250 N/m, fixed-free: w_1 = 2 sqrt(k/m) sin(pi / (2 (2n + 1)))",
        "Yueh, Eigenvalues of several tridiagonal matrices, Appl. Math. E-Notes 5 (2005) 66-74",
        _chain_closed_form(12, "fixed-free", 1, 250.0, 2.5),
        lambda: _chain("fixed-free", 1),
        CLOSED_FORM,
        "rad/s",
        value="exact",
        method="eigenvalues of K and M",
    ),
    Case(
        "mdof-chain-fixed-free-12",
        "mdof modes",
        "the same chain: w_12, theta = 23 pi / 25",
        "Yueh, Eigenvalues of several tridiagonal matrices, Appl. Math. E-Notes 5 (2005) 66-74",
        _chain_closed_form(12, "fixed-free", 12, 250.0, 2.5),
        lambda: _chain("fixed-free", 12),
        CLOSED_FORM,
        "rad/s",
        value="exact",
        method="eigenvalues of K and M",
    ),
    Case(
        "mdof-chain-fixed-fixed-1",
        "mdof modes",
        "the same masses and springs, fixed-fixed: w_1, theta = pi / (n + 1)",
        "Yueh, Eigenvalues of several tridiagonal matrices, Appl. Math. E-Notes 5 (2005) 66-74",
        _chain_closed_form(12, "fixed-fixed", 1, 250.0, 2.5),
        lambda: _chain("fixed-fixed", 1),
        CLOSED_FORM,
        "rad/s",
        value="exact",
        method="eigenvalues of K and M",
    ),
    Case(
        "mdof-chain-free-free-2",
        "mdof modes",
        "the same masses and springs, free-free: first elastic mode w_2, theta = pi / n",
        "Yueh, Eigenvalues of several tridiagonal matrices, Appl. Math. E-Notes 5 (2005) 66-74",
        _chain_closed_form(12, "free-free", 2, 250.0, 2.5),
        lambda: _chain("free-free", 2),
        CLOSED_FORM,
        "rad/s",
        value="exact",
        method="eigenvalues of K and M",
    ),
    Case(
        "mdof-chain-20000",
        "mdof modes",
        "20,000 masses of 1 kg on 1 MN/m, fixed-free (sparse, shift-invert): w_1",
        "Yueh, Appl. Math. E-Notes 5 (2005) 66-74; tolerance: the round-off bound of the "
        "solve, eps (2n / pi)^2 = 4e-8",
        _chain_closed_form(20_000, "fixed-free", 1, 1e6, 1.0),
        lambda: _chain("fixed-free", 1, count=20_000, k=1e6, m=1.0),
        1e-7,
        "rad/s",
        value="exact",
        method="sparse shift-invert eigensolver",
    ),
    Case(
        "mdof-free-free-pair",
        "mdof modes",
        "2 kg and 3 kg joined by 600 N/m, no ground: w = sqrt(k (m1 + m2) / (m1 m2))",
        f"{RAO}, chapter 5 (semi-definite systems; closed form)",
        math.sqrt(600 * 5 / 6),
        lambda: _modes(
            _mdof(masses=[2, 3], springs=[_spring(0, 1, 600)])
        ).natural_frequencies_rad_s[1],
        CLOSED_FORM,
        "rad/s",
        value="exact",
        method="eigenvalues of K and M",
    ),
    Case(
        "mdof-complex-frequency",
        "mdof modes",
        "2 kg / 1 kg on 300 / 100 N/m, dampers 4 / 0.5 N s/m (non-proportional): |lambda_1|",
        "closed form: the roots of det(M s^2 + C s + K) = 0 (a quartic in s)",
        abs(_characteristic_pole()),
        lambda: _complex_modes().natural_frequencies_rad_s[0],
        CLOSED_FORM,
        "rad/s",
        value="exact",
        method="eigenvalues of the state matrix",
    ),
    Case(
        "mdof-complex-damping",
        "mdof modes",
        "the same system: zeta_1 = -Re(lambda_1) / |lambda_1|",
        "closed form: the roots of det(M s^2 + C s + K) = 0 (a quartic in s)",
        -_characteristic_pole().real / abs(_characteristic_pole()),
        lambda: _complex_modes().damping_ratios[0],
        CLOSED_FORM,
        value="exact",
        method="eigenvalues of the state matrix",
    ),
    Case(
        "mdof-stiff-joint-w1",
        "mdof modes",
        "50 kg on 20 kN/m to ground, 30 kg joined to it by 2e15 N/m (K keeps the 20 kN/m only "
        "to 2e-5): w_1",
        "closed form: the small root of m1 m2 w^4 - ((k_g + k_j) m2 + k_j m1) w^2 + k_g k_j = 0 "
        "(Rao, 6th ed., section 5.3); examples/stiff_joint_modes.toml",
        _two_mass_w1(50.0, 30.0, 2e4, 2e15),
        lambda: _stiff_pair_w1(50.0, 30.0, 2e4, 2e15),
        CLOSED_FORM,
        "rad/s",
        value="exact",
        method="eigenvalues of K and M",
    ),
    Case(
        "mdof-rigid-coupling-w1",
        "mdof modes",
        "1 kg on 1 N/m to ground, 1 kg joined to it by 1e16 N/m (1 + 1e16 = 1e16: K is "
        "singular in float64): w_1, no rigid-body mode",
        "closed form as above; the coupling's limit is sqrt(k_g / (m1 + m2)) = 0.70711 rad/s",
        _two_mass_w1(1.0, 1.0, 1.0, 1e16),
        lambda: _stiff_pair_w1(1.0, 1.0, 1.0, 1e16),
        CLOSED_FORM,
        "rad/s",
        value="exact",
        method="eigenvalues of K and M",
    ),
    # -- mdof response ---------------------------------------------------------------------
    Case(
        "mdof-harmonic-x1",
        "mdof response",
        "2 kg, 2 kg between walls on 800 N/m, F1 = 10 N at 25 rad/s: "
        "X1 = (2k - m w^2) F / ((k - m w^2)(3k - m w^2))",
        f"{RAO}, section 5.6",
        _rao_5_6_closed_form(0),
        lambda: _rao_5_6(0),
        CLOSED_FORM,
        "m",
        value="exact",
        method="direct solution of Z(w) X = F",
    ),
    Case(
        "mdof-harmonic-x2",
        "mdof response",
        "the same forcing: X2 = k F / ((k - m w^2)(3k - m w^2))",
        f"{RAO}, section 5.6",
        _rao_5_6_closed_form(1),
        lambda: _rao_5_6(1),
        CLOSED_FORM,
        "m",
        value="exact",
        method="direct solution of Z(w) X = F",
    ),
    Case(
        "mdof-free-release",
        "mdof response",
        "the same system released from x = (1, 0): x1(0.3 s) = (cos w1 t + cos w2 t) / 2",
        f"{RAO}, section 5.3",
        (math.cos(20 * 0.3) + math.cos(math.sqrt(1200) * 0.3)) / 2,
        _two_mass_release,
        CLOSED_FORM,
        "m",
        value="exact",
        method="modal superposition, every mode",
    ),
    Case(
        "mdof-step",
        "mdof response",
        "the same system, a 10 N step on mass 1 from rest: x1(0.5 s) = "
        "sum phi_r1^2 F (1 - cos w_r t) / w_r^2",
        f"{RAO}, sections 6.12-6.14 (modal superposition; exact for a constant force)",
        _two_mass_step_closed_form(),
        _two_mass_step,
        CLOSED_FORM,
        "m",
        value="exact",
        method="exact discretization in modal coordinates, every mode",
    ),
    Case(
        "mdof-support-motion",
        "mdof response",
        "two-storey frame (10 t, 4 MN/m, 20 kN s/m per storey), ground motion 5 mm at "
        "10 rad/s: |X2| of the top floor, exact (Cramer's rule on the 2 x 2 dynamic stiffness)",
        "Chopra, Dynamics of Structures, 4th ed., section 9.4 (support excitation, closed form)",
        _ground_motion_closed_form(1),
        _ground_motion(1),
        CLOSED_FORM,
        "m",
        value="exact",
        method="direct solution of the complex frequency response",
    ),
    # -- absorbers -------------------------------------------------------------------------
    Case(
        "absorber-diesel-stiffness",
        "absorbers",
        "diesel engine 3000 N, 250 N at 6000 rpm, absorber amplitude 2 mm: k2 = F / X2",
        f"{RAO}, section 9.11.1 (the diesel-engine absorber)",
        125_000.0,
        lambda: _diesel().absorber_stiffness,
        CLOSED_FORM,
        "N/m",
        value="exact",
        method="closed form",
    ),
    Case(
        "absorber-diesel-mass",
        "absorbers",
        "the same absorber: m2 = k2 / w^2",
        f"{RAO}, section 9.11.1 (the diesel-engine absorber)",
        0.3166,
        lambda: _diesel().absorber_mass,
        5e-5,
        "kg",
        absolute=True,
        value="exact",
        method="closed form",
    ),
    Case(
        "absorber-diesel-w1",
        "absorbers",
        "the same engine resonant at 6000 rpm: lower natural frequency "
        "w sqrt(1 + mu/2 - sqrt(mu + mu^2/4))",
        f"{RAO}, eq. 9.166",
        _diesel_closed_form(0),
        lambda: _diesel().natural_frequencies_rad_s[0],
        CLOSED_FORM,
        "rad/s",
        value="exact",
        method="eigenvalues of K and M",
    ),
    Case(
        "absorber-diesel-w2",
        "absorbers",
        "the same: upper natural frequency w sqrt(1 + mu/2 + sqrt(mu + mu^2/4))",
        f"{RAO}, eq. 9.166",
        _diesel_closed_form(1),
        lambda: _diesel().natural_frequencies_rad_s[1],
        CLOSED_FORM,
        "rad/s",
        value="exact",
        method="eigenvalues of K and M",
    ),
    Case(
        "absorber-band-low",
        "absorbers",
        "undamped absorber, mu = 0.2 on 100 kg / 1 MN/m: lower end of the band where X1 <= "
        "F / k1 (the smaller root of y^2 - (3 + mu) y + 2)",
        f"{RAO}, section 9.11.1, eq. 9.159 solved for |X1| = F / k1",
        _band_closed_form(0),
        lambda: _band().operating_band_rad_s[0],
        CLOSED_FORM,
        "rad/s",
        value="exact",
        method="closed form, roots of |X1| = limit",
    ),
    Case(
        "absorber-band-high",
        "absorbers",
        "the same band: upper end w1 sqrt(1 + mu)",
        f"{RAO}, section 9.11.1, eq. 9.159 solved for |X1| = F / k1",
        _band_closed_form(1),
        lambda: _band().operating_band_rad_s[1],
        CLOSED_FORM,
        "rad/s",
        value="exact",
        method="closed form, roots of |X1| = limit",
    ),
    Case(
        "absorber-den-hartog-tuning",
        "absorbers",
        "damped absorber, mu = 1/4: optimum tuning f = 1 / (1 + mu)",
        "Den Hartog, Mechanical Vibrations, 4th ed., section 3.3",
        0.8,
        lambda: _den_hartog().optimal_frequency_ratio,
        CLOSED_FORM,
        value="exact",
        method="Den Hartog's closed form",
    ),
    Case(
        "absorber-den-hartog-damping",
        "absorbers",
        "the same: optimum damping zeta^2 = 3 mu / (8 (1 + mu)^3)",
        "Den Hartog, Mechanical Vibrations, 4th ed., section 3.3",
        math.sqrt(3 * 0.25 / (8 * 1.25**3)),
        lambda: _den_hartog().optimal_damping_ratio,
        CLOSED_FORM,
        value="exact",
        method="Den Hartog's closed form",
    ),
    Case(
        "absorber-den-hartog-p",
        "absorbers",
        "the same: height of the fixed point P, sqrt(1 + 2/mu)",
        "Den Hartog, Mechanical Vibrations, 4th ed., section 3.3",
        3.0,
        lambda: _den_hartog().fixed_point_magnifications[0],
        CLOSED_FORM,
        value="exact",
        method="Den Hartog's closed form",
    ),
    Case(
        "absorber-den-hartog-q",
        "absorbers",
        "the same: height of the fixed point Q (equal to P at the optimum tuning)",
        "Den Hartog, Mechanical Vibrations, 4th ed., section 3.3",
        3.0,
        lambda: _den_hartog().fixed_point_magnifications[1],
        CLOSED_FORM,
        value="exact",
        method="Den Hartog's closed form",
    ),
    Case(
        "absorber-den-hartog-p-frequency",
        "absorbers",
        "the same: frequency of P, w1 sqrt((1 - sqrt(mu / (2 + mu))) / (1 + mu))",
        "Den Hartog, Mechanical Vibrations, 4th ed., section 3.3",
        100 * math.sqrt((1 - math.sqrt(0.25 / 2.25)) / 1.25),
        lambda: _den_hartog().fixed_point_frequencies_rad_s[0],
        CLOSED_FORM,
        "rad/s",
        value="exact",
        method="Den Hartog's closed form",
    ),
    # -- strings, rods, shafts -------------------------------------------------------------
    Case(
        "string-guitar",
        "strings, rods, shafts",
        "guitar string 648 mm, 73.2 N, 0.401 g/m, fixed-fixed: f_1 = sqrt(T / rho) / 2L",
        f"{RAO}, section 8.2, eq. 8.17 (329.67 Hz)",
        329.67,
        lambda: (
            _aerovib()
            .String(length="648 mm", tension="73.2 N", mass_per_length="0.401 g/m")
            .modes(count=1)
            .natural_frequencies_hz[0]
        ),
        5e-3,
        "Hz",
        absolute=True,
        value="exact",
        method="closed form, wave solution",
    ),
    Case(
        "rod-fixed-free",
        "strings, rods, shafts",
        "steel rod 1.5 m (200 GPa, 7800 kg/m^3), fixed-free: w_1 = pi c / 2L",
        f"{RAO}, section 8.4, Table 8.1",
        math.pi * _C_STEEL / 3.0,
        lambda: _rod("fixed-free", 1),
        CLOSED_FORM,
        "rad/s",
        value="exact",
        method="closed form, wave solution",
    ),
    Case(
        "rod-fixed-fixed",
        "strings, rods, shafts",
        "the same rod, fixed-fixed: w_2 = 2 pi c / L",
        f"{RAO}, section 8.4, Table 8.1",
        2 * math.pi * _C_STEEL / 1.5,
        lambda: _rod("fixed-fixed", 2),
        CLOSED_FORM,
        "rad/s",
        value="exact",
        method="closed form, wave solution",
    ),
    Case(
        "rod-free-free",
        "strings, rods, shafts",
        "the same rod, free-free: first elastic mode w_2 = pi c / L",
        f"{RAO}, section 8.4, Table 8.1",
        math.pi * _C_STEEL / 1.5,
        lambda: _rod("free-free", 2),
        CLOSED_FORM,
        "rad/s",
        value="exact",
        method="closed form, wave solution",
    ),
    *(
        Case(
            f"rod-tip-mass-{n + 1}",
            "strings, rods, shafts",
            f"the same rod, fixed-free, tip mass = rod mass (beta tan beta = 1): beta_{n + 1}",
            "Abramowitz & Stegun, Handbook of Mathematical Functions, Table 4.19 (ten decimals)",
            root,
            (lambda n=n: _rod_tip_mass()[n]),
            5e-11,
            absolute=True,
            value="exact",
            method="root of the frequency equation",
        )
        for n, root in enumerate((0.8603335890, 3.4256184595, 6.4372981792))
    ),
    Case(
        "shaft-fixed-free",
        "strings, rods, shafts",
        "steel shaft 2 m, 50 mm, G = 80 GPa, fixed-free: w_1 = (pi / 2L) sqrt(G / rho)",
        f"{RAO}, section 8.5 (torsional vibration of shafts)",
        math.pi / 4 * math.sqrt(80e9 / 7800),
        lambda: (
            _aerovib()
            .Shaft(length=2.0, shear_modulus=80e9, density=7800.0, diameter=0.05)
            .modes(count=1)
            .natural_frequencies_rad_s[0]
        ),
        CLOSED_FORM,
        "rad/s",
        value="exact",
        method="closed form, wave solution",
    ),
    Case(
        "shaft-stepped-f1",
        "strings, rods, shafts",
        "stepped steel shaft 600 mm x 50 mm + 400 mm x 30 mm, disks 0.02 and 0.05 kg m^2 "
        "(finite elements, tolerance 1e-8): f_1",
        f"{RAO}, section 8.5; Pestel & Leckie, Matrix Methods in Elastomechanics (1963): the "
        "exact transfer-matrix frequency equation, 81.573 Hz",
        81.573,
        lambda: _stepped_shaft().natural_frequencies_hz[0],
        5e-4,
        "Hz",
        absolute=True,
        value="approximate",
        method="finite elements refined to 1e-8",
    ),
    Case(
        "shaft-stepped-f2",
        "strings, rods, shafts",
        "the same shaft: f_2",
        f"{RAO}, section 8.5; Pestel & Leckie (1963): the transfer-matrix solution, 344.91 Hz",
        344.91,
        lambda: _stepped_shaft().natural_frequencies_hz[1],
        5e-3,
        "Hz",
        absolute=True,
        value="approximate",
        method="finite elements refined to 1e-8",
    ),
    Case(
        "rod-end-force",
        "strings, rods, shafts",
        "aluminium rod 2 m, 1 cm^2, fixed-free, 10 N at the free end at 5000 rad/s: "
        "u(L) = F tan(kL) / (E A k)",
        f"{RAO}, sections 8.3-8.4 (forced longitudinal vibration); tolerance: 200 modes with "
        "the static correction",
        _rod_end_force_closed_form(),
        _rod_end_force,
        1e-6,
        "m",
        value="approximate",
        method="modal superposition, 200 modes with static correction",
    ),
    Case(
        "rod-fem-rate",
        "strings, rods, shafts",
        "fixed-free rod, linear elements, 8-16-32 elements: observed convergence rate of w_1",
        "Strang & Fix, An Analysis of the Finite Element Method (1973), section 6.3 "
        "(eigenvalue error O(h^2) for linear elements)",
        2.0,
        lambda: _rate(_aerovib().Rod(length=1, youngs_modulus=1, density=1, area=1), (8, 16, 32)),
        0.05,
        absolute=True,
        value="approximate",
        method="finite elements, 8, 16 and 32 elements",
    ),
    # -- beams -----------------------------------------------------------------------------
    *(
        Case(
            f"beam-{boundary}-{n + 1}",
            "beams",
            f"Euler-Bernoulli beam, {boundary}: beta_{n + 1 - rigid} L"
            + (f" (after {rigid} rigid-body mode{'s' if rigid > 1 else ''})" if rigid else ""),
            "Blevins, Formulas for Natural Frequency and Mode Shape (1979), Table 8-1 "
            "(nine digits)",
            root,
            (lambda boundary=boundary, n=n: _beta_l(boundary)[n]),
            _digits(root, 9),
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
            f"beam-cantilever-node-{mode + 1}-{i + 1}",
            "beams",
            f"cantilever, mode {mode + 1}: nodal point {i + 1} at x / L",
            "Blevins, Formulas for Natural Frequency and Mode Shape (1979), Table 8-1",
            node,
            (lambda mode=mode, i=i: _cantilever_nodes()[mode][i]),
            5e-4,
            absolute=True,
            value="exact",
            method="root of the mode shape",
        )
        for mode, i, node in ((1, 0, 0.783), (2, 0, 0.504), (2, 1, 0.868))
    ),
    Case(
        "beam-tip-mass-laura",
        "beams",
        "cantilever with a tip mass M = m L: beta_1 L",
        "Laura, Pombo & Susemihl, J. Sound Vib. 37 (1974) 161, Table 1",
        1.2479,
        lambda: _beam(tip_mass=1).modes(count=1).beta_l[0],
        5e-5,
        absolute=True,
        value="exact",
        method="root of the frequency equation",
    ),
    Case(
        "beam-tip-mass-beta",
        "beams",
        "aluminium strip 1 m, 1.08 kg, EI = 233.3 N m^2, 0.5 kg at the tip (M / mL = 0.46296): "
        "beta_1 L",
        "Blevins, Formulas for Natural Frequency and Mode Shape, Table 8-3 (its frequency "
        "equation, solved: 1.43830)",
        1.43830,
        lambda: _aluminium_strip().beta_l[0],
        5e-6,
        absolute=True,
        value="exact",
        method="root of the frequency equation",
    ),
    Case(
        "beam-tip-mass-f1",
        "beams",
        "the same strip: f_1",
        "Blevins, Formulas for Natural Frequency and Mode Shape, Table 8-3 (4.8395 Hz)",
        4.8395,
        lambda: _aluminium_strip().natural_frequencies_hz[0],
        5e-5,
        "Hz",
        absolute=True,
        value="exact",
        method="root of the frequency equation",
    ),
    Case(
        "beam-girder-f1",
        "beams",
        "bridge girder 30 m, EI = 210 GPa x 0.095 m^4, 6 t/m, pinned-pinned: "
        "f_1 = (pi / L)^2 sqrt(EI / m) / 2 pi",
        f"{RAO}, section 8.5, Table 8.3 (3.1825 Hz)",
        3.1825,
        lambda: _girder(1),
        5e-5,
        "Hz",
        absolute=True,
        value="exact",
        method="closed form",
    ),
    Case(
        "beam-girder-f3",
        "beams",
        "the same girder: f_3",
        f"{RAO}, section 8.5, Table 8.3 (28.643 Hz)",
        28.643,
        lambda: _girder(3),
        5e-4,
        "Hz",
        absolute=True,
        value="exact",
        method="closed form",
    ),
    Case(
        "beam-tip-receptance",
        "beams",
        "cantilever 1.5 m, EI = 2e4 N m^2, 3 kg/m: tip receptance at 80 rad/s",
        "Bishop & Johnson, The Mechanics of Vibration (1960), Table 5.3(b); tolerance: the "
        "modal sum with the static correction",
        _bishop_johnson(80.0),
        lambda: _tip_receptance(80.0),
        1e-7,
        "m/N",
        value="approximate",
        method="modal superposition with static correction",
    ),
    Case(
        "beam-tip-static",
        "beams",
        "the same cantilever at zero frequency: L^3 / 3 EI",
        "Roark's Formulas for Stress and Strain, 8th ed., Table 8.1, case 1a",
        1.5**3 / (3 * 2e4),
        lambda: _tip_receptance(0.0),
        CLOSED_FORM,
        "m/N",
        value="exact",
        method="static correction, closed form",
    ),
    Case(
        "beam-fem-pinned",
        "beams",
        "pinned-pinned beam by Hermite finite elements (tolerance 1e-8): w_3 = (3 pi)^2 "
        "sqrt(EI / (m L^4))",
        f"{RAO}, section 8.5 (closed form); tolerance: the finite-element accuracy asked",
        (3 * math.pi) ** 2,
        lambda: (
            _beam(boundary="pinned-pinned")
            .modes(count=3, method="fem", tolerance=1e-8)
            .natural_frequencies_rad_s[2]
        ),
        1e-8,
        "rad/s",
        value="approximate",
        method="finite elements refined to 1e-8",
    ),
    Case(
        "beam-fem-rate",
        "beams",
        "cantilever, Hermite elements, 10-20-40 elements: observed convergence rate of w_1",
        "Strang & Fix, An Analysis of the Finite Element Method (1973), section 6.3 "
        "(eigenvalue error O(h^4) for cubic elements)",
        4.0,
        lambda: _rate(_beam(), (10, 20, 40)),
        0.1,
        absolute=True,
        value="approximate",
        method="finite elements, 10, 20 and 40 elements",
    ),
    Case(
        "beam-timoshenko",
        "beams",
        "stocky steel beam 0.5 m, 0.1 m square (L/h = 5), pinned-pinned, Timoshenko "
        "(kappa = 5/6): w_1",
        "Han, Benaroya & Wei, J. Sound Vib. 225 (1999) 935, eq. 53 (lower root)",
        _timoshenko_closed_form(),
        lambda: _timoshenko("analytic"),
        CLOSED_FORM,
        "rad/s",
        value="exact",
        method="closed form",
    ),
    Case(
        "beam-timoshenko-fem",
        "beams",
        "the same beam by Timoshenko finite elements (tolerance 1e-8): w_1",
        "Han, Benaroya & Wei, J. Sound Vib. 225 (1999) 935, eq. 53; Friedman & Kosmatka, "
        "Comput. Struct. 47 (1993) 473 (the element); tolerance: the accuracy asked",
        _timoshenko_closed_form(),
        lambda: _timoshenko("fem"),
        1e-8,
        "rad/s",
        value="approximate",
        method="finite elements refined to 1e-8",
    ),
    Case(
        "beam-timoshenko-cutoff",
        "beams",
        "the stocky beam with G = E / 2.6, pinned-pinned, Timoshenko: w_7 is the second "
        "spectrum's n = 0 mode at the cutoff sqrt(kappa G A / rho I) (w = 0, uniform rotation)",
        "Han, Benaroya & Wei, J. Sound Vib. 225 (1999) 935, eq. 53; Traill-Nash & Collar, "
        "Q. J. Mech. Appl. Math. 6 (1953) 186 (exact: closed form)",
        _cutoff(),
        lambda: _timoshenko_mode("pinned-pinned", 7),
        CLOSED_FORM,
        "rad/s",
        value="exact",
        method="closed form",
    ),
    Case(
        "beam-timoshenko-pinned-upper",
        "beams",
        "the same beam: w_8, the upper root of the n = 1 quadratic (second spectrum)",
        "Han, Benaroya & Wei, J. Sound Vib. 225 (1999) 935, eq. 53, upper root (exact: "
        "closed form)",
        _timoshenko_upper_root(),
        lambda: _timoshenko_mode("pinned-pinned", 8),
        CLOSED_FORM,
        "rad/s",
        value="exact",
        method="closed form",
    ),
    Case(
        "beam-timoshenko-cantilever-1",
        "beams",
        "the same beam clamped-free, Timoshenko: w_1 (closed form, the frequency determinant)",
        "Huang, J. Appl. Mech. 28 (1961) 579, frequency equation solved in 40-digit "
        "arithmetic (mpmath, tests/continuous/test_timoshenko.py): 2036.43685364; tolerance: "
        "the printed digits",
        2036.43685364,
        lambda: _timoshenko_mode("clamped-free", 1),
        1e-11,
        "rad/s",
        value="exact",
        method="root of the frequency determinant",
    ),
    Case(
        "beam-timoshenko-cantilever-8",
        "beams",
        "the same cantilever: w_8, its first mode above the cutoff (second spectrum)",
        "Huang, J. Appl. Mech. 28 (1961) 579, solved in 40-digit arithmetic (mpmath): "
        "106433.089051; tolerance: the printed digits",
        106433.089051,
        lambda: _timoshenko_mode("clamped-free", 8),
        1e-11,
        "rad/s",
        value="exact",
        method="root of the frequency determinant",
    ),
    Case(
        "beam-winkler-rail",
        "beams",
        "UIC 60 rail, 10 m pinned-pinned, EI = 210 GPa x 30.55e-6 m^4, 60.2 kg/m, on a "
        "Winkler foundation k_f = 40 MN/m^2: w_1 = sqrt((EI (pi / L)^4 + k_f) / m)",
        "Timoshenko, Young & Weaver, Vibration Problems in Engineering, 4th ed., chapter 5 "
        "(exact: closed form)",
        _loaded_closed_form(1, 40e6, 0.0),
        lambda: _loaded_beam(1, foundation_stiffness="40 MN/m^2").natural_frequencies_rad_s[0],
        CLOSED_FORM,
        "rad/s",
        value="exact",
        method="closed form",
    ),
    Case(
        "beam-winkler-cantilever-fem",
        "beams",
        "the rail clamped-free on the same foundation by finite elements (tolerance 1e-9): "
        "w_2^2 = w_2,bare^2 + k_f / m",
        "Blevins, Formulas for Natural Frequency and Mode Shape (1979), chapter 8 (a uniform "
        "foundation shifts omega^2 by k_f / m); tolerance: the finite-element accuracy asked",
        math.sqrt((4.69409113 / 10.0) ** 4 * 210e9 * 30.55e-6 / 60.2 + 40e6 / 60.2),
        lambda: _loaded_beam(
            2,
            boundary="clamped-free",
            foundation_stiffness="40 MN/m^2",
            settings={"method": "fem", "tolerance": 1e-9},
        ).natural_frequencies_rad_s[1],
        1e-8,
        "rad/s",
        value="approximate",
        method="finite elements refined to 1e-9",
    ),
    Case(
        "beam-axial-tension",
        "beams",
        "the rail pinned-pinned under 300 kN of tension: w_1^2 = (EI k^4 + P k^2) / m",
        f"{RAO}, section 8.5 (effect of axial force; exact: closed form)",
        _loaded_closed_form(1, 0.0, 3e5),
        lambda: _loaded_beam(1, axial_force="300 kN").natural_frequencies_rad_s[0],
        CLOSED_FORM,
        "rad/s",
        value="exact",
        method="closed form",
    ),
    Case(
        "beam-axial-compression-fem",
        "beams",
        "the rail pinned-pinned under 30 kN of compression, by finite elements (tolerance "
        "1e-8): w_2^2 = (EI k^4 - P k^2) / m",
        f"{RAO}, section 8.5 (effect of axial force); tolerance: the finite-element accuracy asked",
        _loaded_closed_form(2, 0.0, -3e4),
        lambda: (
            _aerovib()
            .Beam(**(_RAIL | {"axial_force": "-30 kN"}))
            .modes(count=2, method="fem", tolerance=1e-8)
            .natural_frequencies_rad_s[1]
        ),
        1e-8,
        "rad/s",
        value="approximate",
        method="finite elements refined to 1e-8",
    ),
    *(
        Case(
            f"beam-euler-{boundary}",
            "beams",
            f"unit beam (EI = 1, L = 1), {boundary}: buckling load P_cr"
            + (" by finite elements (extrapolated)" if fem else ""),
            "Timoshenko & Gere, Theory of Elastic Stability, 2nd ed. (1961), chapter 2: "
            f"{text}" + ("; tolerance: the finite-element error estimate (1e-8)" if fem else ""),
            load,
            (lambda boundary=boundary: _buckling(boundary)),
            1e-8 if fem else CLOSED_FORM,
            "N",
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
        "beam-nodes-pinned-10",
        "beams",
        "pinned-pinned beam, mode 10: its fifth nodal point, at mid-span x / L = 1/2",
        "Blevins, Formulas for Natural Frequency and Mode Shape (1979), Table 8-1 "
        "(sin(n pi x / L); exact)",
        0.5,
        lambda: _beam(boundary="pinned-pinned").modes(count=10).nodal_points[9][4],
        CLOSED_FORM,
        "m",
        value="exact",
        method="root of the mode shape",
    ),
    # -- Lagrange's equations --------------------------------------------------------------
    Case(
        "lagrange-pendulum",
        "Lagrange (symbolic)",
        "pendulum L = 2 m from T = m L^2 theta'^2 / 2, V = -m g L cos theta: w = sqrt(g / L)",
        "Thornton & Marion, Classical Dynamics, 5th ed., section 4.4",
        math.sqrt(_G / 2),
        lambda: _pendulum(2.0).natural_frequencies_rad_s[0],
        CLOSED_FORM,
        "rad/s",
        value="exact",
        method="linearized Lagrange equations, eigenvalues",
    ),
    Case(
        "lagrange-pendulum-period",
        "Lagrange (symbolic)",
        "pendulum L = 1 m released from 90 degrees (nonlinear): period 4 sqrt(L / g) K(1/2)",
        "Thornton & Marion, Classical Dynamics, 5th ed., section 4.4; K(1/2) = 1.854074677 "
        "(Abramowitz & Stegun, Table 17.1); tolerance: the period event's acceptance, 1e-6",
        4 * math.sqrt(1 / _G) * 1.8540746773013719,
        _pendulum_period,
        1e-6,
        "s",
        value="exact",
        method="numerical integration, rtol 1e-10",
    ),
    Case(
        "lagrange-double-pendulum-1",
        "Lagrange (symbolic)",
        "double pendulum, equal masses and lengths 1 m: w_1^2 = (g / l)(2 - sqrt 2)",
        "Kibble & Berkshire, Classical Mechanics, 5th ed., eq. 11.21",
        math.sqrt(_G * (2 - math.sqrt(2))),
        lambda: _double_pendulum()[0],
        CLOSED_FORM,
        "rad/s",
        value="exact",
        method="linearized Lagrange equations, eigenvalues",
    ),
    Case(
        "lagrange-double-pendulum-2",
        "Lagrange (symbolic)",
        "the same: w_2^2 = (g / l)(2 + sqrt 2)",
        "Kibble & Berkshire, Classical Mechanics, 5th ed., eq. 11.21",
        math.sqrt(_G * (2 + math.sqrt(2))),
        lambda: _double_pendulum()[1],
        CLOSED_FORM,
        "rad/s",
        value="exact",
        method="linearized Lagrange equations, eigenvalues",
    ),
    Case(
        "lagrange-cart-1",
        "Lagrange (symbolic)",
        "pendulum on a spring-mounted cart, M = m = 1, L = 1, g = 1, k = 1.5: w_1^2 = 1/2",
        "Goldstein, Poole & Safko, Classical Mechanics, 3rd ed., chapter 6 (closed form of the "
        "2 x 2 eigenproblem)",
        math.sqrt(0.5),
        lambda: _cart_pendulum()[0],
        CLOSED_FORM,
        "rad/s",
        value="exact",
        method="linearized Lagrange equations, eigenvalues",
    ),
    Case(
        "lagrange-cart-2",
        "Lagrange (symbolic)",
        "the same: w_2^2 = 3",
        "Goldstein, Poole & Safko, Classical Mechanics, 3rd ed., chapter 6 (closed form of the "
        "2 x 2 eigenproblem)",
        math.sqrt(3.0),
        lambda: _cart_pendulum()[1],
        CLOSED_FORM,
        "rad/s",
        value="exact",
        method="linearized Lagrange equations, eigenvalues",
    ),
    Case(
        "lagrange-rolling-cylinder",
        "Lagrange (symbolic)",
        "solid cylinder 4 kg rolling without slip, 4 kN/m spring at its centre: w = sqrt(2k / 3m)",
        f"{RAO}, section 2.5 (energy method)",
        math.sqrt(2 * 4000 / 12),
        _rolling_cylinder,
        CLOSED_FORM,
        "rad/s",
        value="exact",
        method="linearized Lagrange equations, eigenvalues",
    ),
    Case(
        "lagrange-compound-pendulum",
        "Lagrange (symbolic)",
        "uniform bar 2 kg, 1 m, pivoted at its end, spring 50 N/m at 0.6 m: "
        "w^2 = (m g L/2 + k a^2) / (m L^2 / 3)",
        f"{RAO}, section 2.5 (Rayleigh's energy method)",
        math.sqrt((2 * _G / 2 + 50 * 0.36) / (2 / 3)),
        _compound_pendulum,
        CLOSED_FORM,
        "rad/s",
        value="exact",
        method="linearized Lagrange equations, eigenvalues",
    ),
    Case(
        "lagrange-hoop-equilibrium",
        "Lagrange (symbolic)",
        "bead on a hoop R = 0.5 m spinning at 10 rad/s: equilibrium cos theta* = g / (R W^2)",
        "closed form of the effective potential -m g R cos theta - m R^2 W^2 sin^2 theta / 2",
        math.acos(_G / 50),
        lambda: _hoop().equilibrium["theta"],
        CLOSED_FORM,
        "rad",
        value="exact",
        method="root of the effective potential's slope",
    ),
    Case(
        "lagrange-hoop-frequency",
        "Lagrange (symbolic)",
        "the same bead about theta*: w = W sin theta*",
        "closed form of the effective potential -m g R cos theta - m R^2 W^2 sin^2 theta / 2",
        10 * math.sin(math.acos(_G / 50)),
        lambda: _hoop().natural_frequencies_rad_s[0],
        CLOSED_FORM,
        "rad/s",
        value="exact",
        method="linearized Lagrange equations, eigenvalues",
    ),
    Case(
        "lagrange-dissipation",
        "Lagrange (symbolic)",
        "2 kg on 800 N/m with Rayleigh's dissipation c x'^2 / 2, c = 8 N s/m: "
        "zeta = c / 2 sqrt(k m)",
        f"{RAO}, section 2.6",
        8 / (2 * math.sqrt(1600)),
        _damped_lagrange,
        CLOSED_FORM,
        value="exact",
        method="linearized Lagrange equations, eigenvalues",
    ),
    Case(
        "lagrange-forced",
        "Lagrange (symbolic)",
        "1 kg on 100 N/m, generalized force 2 cos 4t from rest: "
        "x(3 s) = F (cos W t - cos w_n t) / (k - m W^2)",
        f"{RAO}, section 3.3; tolerance: the integration (rtol 1e-10) over five periods",
        2 / (100 - 16) * (math.cos(12) - math.cos(30)),
        _forced_lagrange,
        1e-6,
        "m",
        value="exact",
        method="numerical integration, rtol 1e-10",
    ),
    Case(
        "lagrange-equilibrium",
        "Lagrange (symbolic)",
        "2 kg hanging on 500 N/m (V = k x^2/2 - m g x): equilibrium x* = m g / k",
        "closed form (dV/dx = 0)",
        2 * _G / 500,
        _hanging_spring,
        CLOSED_FORM,
        "m",
        value="exact",
        method="root of dV/dx",
    ),
    Case(
        "lagrange-gyroscopic-1",
        "Lagrange (symbolic)",
        "particle on a potential hill (a = 0.3, b = 0.1) in a frame turning at W = 1: "
        "slow pole, |s| = sqrt 0.3",
        "closed form: s^4 + (4 W^2 + A + B) s^2 + A B = 0; gyroscopic stabilization "
        "(Kelvin-Tait-Chetaev)",
        math.sqrt(0.3),
        lambda: _gyroscopic()[0],
        CLOSED_FORM,
        "rad/s",
        value="exact",
        method="linearized Lagrange equations, eigenvalues",
    ),
    Case(
        "lagrange-gyroscopic-2",
        "Lagrange (symbolic)",
        "the same frame: fast pole, |s| = sqrt 2.1",
        "closed form: s^4 + (4 W^2 + A + B) s^2 + A B = 0; gyroscopic stabilization "
        "(Kelvin-Tait-Chetaev)",
        math.sqrt(2.1),
        lambda: _gyroscopic()[-1],
        CLOSED_FORM,
        "rad/s",
        value="exact",
        method="linearized Lagrange equations, eigenvalues",
    ),
    # -- approximate methods ---------------------------------------------------------------
    Case(
        "rayleigh-cantilever-static",
        "approximate methods",
        "uniform cantilever, Rayleigh's quotient with its static deflection: "
        "w^2 = 162/13 EI / (m L^4)",
        f"{RAO}, section 8.7, with Roark's Formulas for Stress and Strain, 8th ed., Table 8.1 "
        "(closed form)",
        math.sqrt(162 / 13),
        lambda: _rayleigh(_beam()),
        CLOSED_FORM,
        "rad/s",
        value="approximate",
        method="Rayleigh quotient, static deflection",
    ),
    Case(
        "rayleigh-pinned-static",
        "approximate methods",
        "uniform simply supported beam, static deflection: w^2 = 3024/31 EI / (m L^4)",
        f"{RAO}, section 8.7, with Roark's Formulas for Stress and Strain, 8th ed., Table 8.1, "
        "case 2e (closed form)",
        math.sqrt(3024 / 31),
        lambda: _rayleigh(_beam(boundary="pinned-pinned")),
        CLOSED_FORM,
        "rad/s",
        value="approximate",
        method="Rayleigh quotient, static deflection",
    ),
    Case(
        "rayleigh-clamped-polynomial",
        "approximate methods",
        "clamped-clamped beam, shape x^2 (L - x)^2: w^2 = 504 EI / (m L^4)",
        f"{RAO}, section 8.7",
        math.sqrt(504),
        lambda: _rayleigh(_beam(boundary="clamped-clamped"), shape="x^2*(L - x)^2"),
        CLOSED_FORM,
        "rad/s",
        value="approximate",
        method="Rayleigh quotient, assumed shape",
    ),
    Case(
        "rayleigh-clamped-cosine",
        "approximate methods",
        "the same beam, shape 1 - cos(2 pi x / L): w = (2 pi)^2 / sqrt 3",
        f"{RAO}, section 8.7",
        (2 * math.pi) ** 2 / math.sqrt(3),
        lambda: _rayleigh(_beam(boundary="clamped-clamped"), shape="1 - cos(2*pi*x/L)"),
        CLOSED_FORM,
        "rad/s",
        value="approximate",
        method="Rayleigh quotient, assumed shape",
    ),
    Case(
        "rayleigh-tip-load-shape",
        "approximate methods",
        "the aluminium strip with 0.5 kg at the tip, shape x^2 (3L - x): "
        "w^2 = (3 EI / L^3) / (M + 33/140 m L) (4.8475 Hz)",
        f"{RAO}, section 2.5",
        math.sqrt(3 * 70e9 * 3.3333333333e-9 / (0.5 + 33 / 140 * 1.08)),
        lambda: _rayleigh(_aluminium_strip_system(), shape="x^2*(3*L - x)"),
        CLOSED_FORM,
        "rad/s",
        value="approximate",
        method="Rayleigh quotient, assumed shape",
    ),
    Case(
        "rayleigh-mdof-static",
        "approximate methods",
        "three unit masses on unit springs, fixed-free, static shape (3, 5, 6): w^2 = 1/5",
        f"{RAO}, section 7.3",
        math.sqrt(1 / 5),
        lambda: _rayleigh(_three_masses()),
        CLOSED_FORM,
        "rad/s",
        value="approximate",
        method="Rayleigh quotient, static deflection",
    ),
    Case(
        "rayleigh-mdof-shape",
        "approximate methods",
        "the same masses, shape (1, 2, 3): w^2 = 3/14",
        f"{RAO}, section 7.3",
        math.sqrt(3 / 14),
        lambda: _rayleigh(_three_masses(), shape=[1, 2, 3]),
        CLOSED_FORM,
        "rad/s",
        value="approximate",
        method="Rayleigh quotient, assumed shape",
    ),
    Case(
        "dunkerley-rao-7-1",
        "approximate methods",
        "three equal masses at the quarter points of a massless simply supported beam: "
        "w / sqrt(EI / (m l^3))",
        f"{RAO}, example 7.1 (4.7527)",
        4.7527,
        _rao_7_1,
        5e-5,
        absolute=True,
        value="approximate",
        method="Dunkerley's formula",
    ),
    Case(
        "dunkerley-mdof",
        "approximate methods",
        "three unit masses on unit springs, fixed-free: 1 / w^2 = tr(K^-1 M) = 6",
        f"{RAO}, section 7.2",
        1 / math.sqrt(6),
        lambda: _dunkerley(_three_masses()),
        CLOSED_FORM,
        "rad/s",
        value="approximate",
        method="Dunkerley's formula",
    ),
    Case(
        "dunkerley-pulleys",
        "approximate methods",
        "steel shaft 40 mm, 1.2 m, pinned, three 20 kg pulleys at the quarter points: "
        "1/w^2 = m L^4 / (pi^4 EI) + (34/768) M L^3 / EI (19.600 Hz)",
        f"{RAO}, section 7.2 and example 7.1; Dunkerley, Phil. Trans. R. Soc. A 185 (1894) 279",
        _pulleys_closed_form(),
        _pulleys,
        CLOSED_FORM,
        "rad/s",
        value="approximate",
        method="Dunkerley's formula",
    ),
    Case(
        "dunkerley-cantilever",
        "approximate methods",
        "cantilever 1.5 m, EI = 3, 0.4 kg/m, 2 kg at mid-span and at the tip: "
        "1/w^2 = 1/w_b^2 + M (L^3/24 + L^3/3) / EI",
        "Roark's Formulas for Stress and Strain, 8th ed., Table 8.1, case 1a; Blevins, "
        "Table 8-1 (w_b)",
        _cantilever_two_masses_closed_form(),
        _cantilever_two_masses,
        CLOSED_FORM,
        "rad/s",
        value="approximate",
        method="Dunkerley's formula",
    ),
    Case(
        "dunkerley-shaft",
        "approximate methods",
        "fixed-free shaft (GJ = 2, rho J = 3, L = 1) with disks 0.2 at L/2 and 0.4 at L: "
        "1/w^2 = (2L / pi c)^2 + sum J x / GJ",
        f"{RAO}, section 7.2 (closed form)",
        _shaft_disks_closed_form(),
        _shaft_disks,
        CLOSED_FORM,
        "rad/s",
        value="approximate",
        method="Dunkerley's formula",
    ),
    Case(
        "ritz-cantilever-1",
        "approximate methods",
        "uniform cantilever, Rayleigh-Ritz with x^2 and x^3: w_1^2 = 612 - sqrt(359424) (3.533)",
        f"{RAO}, section 8.8; Meirovitch, Fundamentals of Vibrations (2001), chapter 8: "
        "K = [[4, 6], [6, 12]], M = [[1/5, 1/6], [1/6, 1/7]]",
        math.sqrt(612 - math.sqrt(359424)),
        lambda: _ritz(_beam(), 2),
        CLOSED_FORM,
        "rad/s",
        value="approximate",
        method="Rayleigh-Ritz, 2 terms",
    ),
    Case(
        "ritz-cantilever-2",
        "approximate methods",
        "the same: w_2^2 = 612 + sqrt(359424) (34.81, against the exact 22.03)",
        f"{RAO}, section 8.8; Meirovitch, Fundamentals of Vibrations (2001), chapter 8",
        math.sqrt(612 + math.sqrt(359424)),
        lambda: _ritz(_beam(), 2, mode=2),
        CLOSED_FORM,
        "rad/s",
        value="approximate",
        method="Rayleigh-Ritz, 2 terms",
    ),
    Case(
        "ritz-pinned-one-term",
        "approximate methods",
        "simply supported beam, one term x (L - x): w^2 = 120 EI / (m L^4)",
        f"{RAO}, section 8.7",
        math.sqrt(120),
        lambda: _ritz(_beam(boundary="pinned-pinned"), 1),
        CLOSED_FORM,
        "rad/s",
        value="approximate",
        method="Rayleigh-Ritz, 1 term",
    ),
    Case(
        "ritz-string-one-term",
        "approximate methods",
        "string fixed at x = 0, sliding at x = L, one term x: w^2 = 3 T / (rho L^2) "
        "(exact: pi / 2)",
        "closed form of Rayleigh's quotient T int 1 dx / (rho int x^2 dx)",
        math.sqrt(3),
        lambda: _ritz(
            _aerovib().String(length=1, tension=1, mass_per_length=1, boundary="fixed-sliding"),
            1,
        ),
        CLOSED_FORM,
        "rad/s",
        value="approximate",
        method="Rayleigh-Ritz, 1 term",
    ),
    Case(
        "ritz-trigonometric-exact",
        "approximate methods",
        "simply supported beam, five sine terms (the exact modes): w_3 = (3 pi)^2",
        f"{RAO}, section 8.5 (closed form)",
        (3 * math.pi) ** 2,
        lambda: _ritz(_beam(boundary="pinned-pinned"), 5, mode=3, family="trigonometric"),
        CLOSED_FORM,
        "rad/s",
        value="exact",
        method="Rayleigh-Ritz, 5 sine terms: the exact modes",
    ),
    *(
        Case(
            f"iteration-shear-frame-{j}",
            "approximate methods",
            f"matrix iteration with sweeping, three-storey shear frame 1000 kg / 1.5 MN/m: "
            f"w_{j} = 2 sqrt(k/m) sin({angle} / 14) ({printed})",
            f"{RAO}, section 7.5",
            2 * math.sqrt(1500) * math.sin((2 * j - 1) * math.pi / 14),
            (lambda j=j: _shear_frame().natural_frequencies_rad_s[j - 1]),
            CLOSED_FORM,
            "rad/s",
            value="approximate",
            method="matrix iteration with sweeping to 1e-10",
        )
        for j, angle, printed in (
            (1, "pi", "17.2364"),
            (2, "3 pi", "48.2953"),
            (3, "5 pi", "69.7887"),
        )
    ),
    # -- Theodorsen's function -------------------------------------------------------------
    *(
        Case(
            f"theodorsen-{part.lower()}-{k:g}",
            "Theodorsen function",
            f"C(k) = F + iG at k = {k:g}: {part}",
            BAH,
            ref,
            _theodorsen(k, part),
            5e-5,
            absolute=True,
            value="exact",
            method="closed form, Bessel functions",
        )
        for k, f, g in _THEODORSEN
        for part, ref in (("F", f), ("G", g))
    ),
    # -- typical section -------------------------------------------------------------------
    Case(
        "section-divergence",
        "typical section",
        "a = -1/5, mu = 20, r^2 = 6/25: U_D / (b w_theta) = sqrt(mu r^2 / (1 + 2a))",
        f"{HP}, chapter 5",
        math.sqrt(8),
        lambda: _section().properties().divergence_speed_ratio,
        CLOSED_FORM,
        value="exact",
        method="closed form",
    ),
    Case(
        "section-reversal",
        "typical section",
        "the same section, b = 0.5 m, w_theta = 10 Hz, flap hinge at 0.6 b: reversal q_R",
        f"{HP}, chapter 3 (closed form, thin-airfoil flap derivatives)",
        _reversal_closed_form(),
        _reversal,
        CLOSED_FORM,
        "Pa",
        value="exact",
        method="closed form",
    ),
    Case(
        "section-flutter-steady",
        "typical section",
        "the same section (sigma = 2/5, x_theta = 1/10), steady aerodynamics, p method: U_F",
        f"{HP}, chapter 5 (frequency coalescence of the quadratic in p^2)",
        1.8425,
        lambda: _flutter(method="p", aerodynamics="steady"),
        5e-5 / 1.8425,
        value="exact",
        method="p method eigenvalues, crossing by Brent's method",
    ),
    Case(
        "section-flutter-pk",
        "typical section",
        "the same section, Theodorsen aerodynamics, p-k method: U_F / (b w_theta)",
        f"{HP}, chapter 5 (about 2.17, read from the V-g figure)",
        2.17,
        _flutter,
        0.01,
        value="exact",
        method="p-k iteration to 1e-10, crossing by Brent's method",
    ),
    Case(
        "section-flutter-k",
        "typical section",
        "the same section, Theodorsen aerodynamics, k method (V-g): U_F / (b w_theta)",
        f"{HP}, chapter 5 (about 2.17, read from the V-g figure)",
        2.17,
        lambda: _flutter(method="k", points=150),
        0.01,
        value="exact",
        method="k method, crossing by Brent's method",
    ),
    Case(
        "section-flutter-frequency",
        "typical section",
        "the same flutter point: omega_F / omega_theta",
        f"{HP}, chapter 5 (about 0.65, read from the figure)",
        0.65,
        lambda: _flutter_function()(_section(), speed_max=3.2).flutter_frequency_ratio,
        0.005 / 0.65,
        value="exact",
        method="p-k iteration to 1e-10, crossing by Brent's method",
    ),
    Case(
        "section-flutter-lpw",
        "typical section",
        "a = -1/2, x = 1/4, r^2 = 1/4, mu = 100, sigma = 0.2, R.T. Jones's C(k): U*",
        "Lee, Price & Wong, Prog. Aerospace Sci. 35 (1999) 205-334",
        6.2851,
        lambda: (
            _flutter_function()(
                _section(a=-0.5, x_theta=0.25, mu=100, r2=0.25, sigma=0.2),
                speed_max=8,
                theodorsen_function="rt_jones",
            ).flutter_speed_ratio
        ),
        5e-5 / 6.2851,
        value="exact",
        method="p-k iteration to 1e-10, crossing by Brent's method",
    ),
    # -- the wing --------------------------------------------------------------------------
    Case(
        "wing-divergence",
        "wing",
        "Goland wing (uniform cantilever, e = 0.08 c, a0 = 2 pi): q_D = pi^2 GJ / (4 e c a0 L^2)",
        f"{HP}, chapter 3 (sin(pi y / 2L) is the exact divergence shape)",
        _wing_divergence_closed_form(),
        _wing_divergence,
        CLOSED_FORM,
        "Pa",
        value="exact",
        method="assumed modes, the first torsion mode the exact shape",
    ),
    Case(
        "wing-divergence-a0",
        "wing",
        "the same wing, elastic axis at 40 % chord, lift-curve slope a0 = 5.5: q_D",
        f"{HP}, chapter 3",
        _wing_divergence_closed_form(0.4, 5.5),
        lambda: _wing_divergence(elastic_axis=0.4, lift_curve_slope=5.5),
        CLOSED_FORM,
        "Pa",
        value="exact",
        method="assumed modes, the first torsion mode the exact shape",
    ),
    Case(
        "wing-goland-divergence",
        "wing",
        "the Goland wing at sea level: divergence speed",
        "Patil, Hodges & Cesnik, J. Aircraft 38(1), 2001 (252 m/s)",
        252.0,
        _goland_speed,
        0.5 / 252,
        "m/s",
        value="exact",
        method="assumed modes, the first torsion mode the exact shape",
    ),
    Case(
        "wing-uncoupled-bending",
        "wing",
        "the Goland wing with its centre of gravity on the elastic axis: first bending "
        "w = (beta_1 L)^2 sqrt(EI / (m L^4))",
        "Blevins, Formulas for Natural Frequency and Mode Shape, Table 8-1",
        1.8751040687119611**2 * math.sqrt(9.77e6 / (35.71 * 6.096**4)),
        lambda: _uncoupled_wing()[0],
        CLOSED_FORM,
        "rad/s",
        value="exact",
        method="assumed modes 4+3, the exact uncoupled modes",
    ),
    Case(
        "wing-uncoupled-torsion",
        "wing",
        "the same wing: first torsion w = (pi / 2L) sqrt(GJ / I)",
        f"{RAO}, section 8.4 (the fixed-free shaft)",
        math.pi / (2 * 6.096) * math.sqrt(0.987e6 / 8.64),
        lambda: _uncoupled_wing()[1],
        CLOSED_FORM,
        "rad/s",
        value="exact",
        method="assumed modes 4+3, the exact uncoupled modes",
    ),
    *(
        Case(
            f"wing-coupled-{n + 1}",
            "wing",
            f"the Goland wing in vacuo, bending-torsion coupled (12 + 12 assumed modes): w_{n + 1}",
            "the exact clamped-free frequency equation of the coupled beam (Banerjee, J. Sound "
            "Vib. 129(3), 1989): 48.1523, 95.7026, 243.735 rad/s (7.66, 15.23, 38.79 Hz)",
            printed,
            (lambda n=n: _coupled_wing()[n]),
            _digits(printed, digits),
            "rad/s",
            absolute=True,
            value="approximate",
            method="assumed modes 12+12",
        )
        for n, printed, digits in ((0, 48.1523, 6), (1, 95.7026, 6), (2, 243.735, 6))
    ),
    Case(
        "wing-goland-flutter-patil",
        "wing",
        "the Goland wing, strip theory with Theodorsen's aerodynamics, p-k (4 + 3 modes): "
        "flutter speed",
        "Patil, Hodges & Cesnik, J. Aircraft 38(1), 2001 (137 m/s); tolerance: about 1 % "
        "between strip-theory models",
        137.0,
        lambda: _goland_flutter().flutter_speed,
        0.01,
        "m/s",
        value="approximate",
        method="strip theory, p-k, assumed modes 4+3",
    ),
    Case(
        "wing-goland-flutter-goland",
        "wing",
        "the same: flutter speed",
        "Goland, J. Appl. Mech. 12(4), A197-A208, 1945 (445 ft/s); tolerance: 1.5 % (his "
        "series solution, rounding)",
        445 * 0.3048,
        lambda: _goland_flutter().flutter_speed,
        0.015,
        "m/s",
        value="approximate",
        method="strip theory, p-k, assumed modes 4+3",
    ),
    Case(
        "wing-goland-flutter-frequency",
        "wing",
        "the same: flutter frequency",
        "Goland (1945); Patil, Hodges & Cesnik (2001): 70.7 rad/s; tolerance 1.5 %",
        70.7,
        lambda: _goland_flutter().flutter_frequency_rad_s,
        0.015,
        "rad/s",
        value="approximate",
        method="strip theory, p-k, assumed modes 4+3",
    ),
    Case(
        "wing-aileron-reversal",
        "wing",
        "the Goland wing's structure, aileron on 60-90 % of the span, 20 % chord "
        "(2 + 24 modes): reversal q_R",
        f"{HP}, chapter 3: GJ theta'' + q c [e a0 theta + (e c_l_beta + c c_m_beta) beta] = 0 "
        "solved exactly piece by piece (tests/aero/test_wing.py): 16914.2 Pa",
        16914.2,
        _aileron_reversal,
        0.05,
        "Pa",
        absolute=True,
        value="approximate",
        method="assumed modes 2+24",
    ),
    *(
        Case(
            f"wing-fe-goland-{n + 1}",
            "wing",
            f"the Goland wing in vacuo by 40 coupled bending-torsion finite elements: w_{n + 1}",
            "the exact clamped-free frequency equation of the coupled beam (Banerjee, J. Sound "
            "Vib. 129(3), 1989): 48.1523, 95.7026, 243.735 rad/s",
            printed,
            (lambda n=n: _fe_goland()[n]),
            _digits(printed, digits),
            "rad/s",
            absolute=True,
            value="approximate",
            method="finite elements, 40 elements",
        )
        for n, printed, digits in ((0, 48.1523, 6), (1, 95.7026, 6), (2, 243.735, 6))
    ),
    *(
        Case(
            f"wing-fe-stepped-{n + 1}",
            "wing",
            "a three-piece stepped wing with a 30 kg tip store (examples/wing_tip_store.toml), "
            f"40 finite elements: w_{n + 1}; tolerance 2e-6, the h^4 error of that mesh",
            "the exact frequencies of the stepped coupled cantilever with the store, from the "
            "transfer matrices of its pieces (tests/aero/test_wing_fe.py; Bisplinghoff, Ashley "
            "& Halfman, Aeroelasticity, 1955, section 3-4)",
            exact,
            (lambda n=n: _stepped_wing()[n]),
            2e-6,
            "rad/s",
            value="approximate",
            method="finite elements, 40 elements",
        )
        for n, exact in ((0, 33.590215), (1, 104.913710), (2, 158.594752))
    ),
    Case(
        "wing-fe-stepped-divergence",
        "wing",
        "the Goland wing with GJ stepping from 1.2e6 to 0.6e6 N m^2 at mid-span, 20 finite "
        "elements (every DOF, no modal truncation): q_D; tolerance 1e-7 (h^4 at 20 elements)",
        "GJ2 l2 sin(l1 L/2) sin(l2 L/2) = GJ1 l1 cos(l1 L/2) cos(l2 L/2), l_i^2 = q c e a0 / "
        f"GJ_i ({HP}, chapter 3, piece by piece)",
        _stepped_divergence_exact(),
        _stepped_divergence,
        1e-7,
        "Pa",
        value="approximate",
        method="finite elements, 20 elements",
    ),
    Case(
        "wing-hale-flutter",
        "wing",
        "the HALE wing (L = 16 m, c = 1 m, EI = 2e4, GJ = 1e4 N m^2, rho = 0.0889 kg/m^3), "
        "p-k with Theodorsen strips: flutter speed",
        "Patil, Hodges & Cesnik, J. Aircraft 38(1), 2001: 32.21 m/s (finite-state inflow); "
        "tolerance 1 % between the aerodynamic models",
        32.21,
        lambda: _hale_flutter().flutter_speed,
        0.01,
        "m/s",
        value="approximate",
        method="strip theory, p-k, assumed modes, default counts",
    ),
    Case(
        "wing-hale-flutter-frequency",
        "wing",
        "the same: flutter frequency",
        "Patil, Hodges & Cesnik (2001): 22.61 rad/s; tolerance 1.2 %",
        22.61,
        lambda: _hale_flutter().flutter_frequency_rad_s,
        0.012,
        "rad/s",
        value="approximate",
        method="strip theory, p-k, assumed modes, default counts",
    ),
    Case(
        "wing-hale-divergence",
        "wing",
        "the same wing: divergence speed sqrt(2 q_D / rho), q_D = pi^2 GJ / (4 e c a0 L^2)",
        "Patil, Hodges & Cesnik (2001): 37.29 m/s; tolerance 0.5 %",
        37.29,
        _hale_divergence,
        0.005,
        "m/s",
        value="exact",
        method="assumed modes, the first torsion mode the exact shape",
    ),
    Case(
        "wing-flutter-store-fe",
        "wing",
        "Goland wing with a 40 kg tip store (0.2 m aft of the elastic axis, 1 kg m^2), 10 FE "
        "modes refined on every DOF of 40 and 80 elements (accuracy 1e-6): flutter speed; "
        "tolerance 1e-8 (the 10 modes alone give 154.30703, 9.5e-6 high)",
        STRIP_EXACT + ": 154.3058388 m/s",
        154.3058388,
        lambda: _store_flutter("finite_elements").flutter_speed,
        1e-8,
        "m/s",
        value="approximate",
        method="p-k on 10 finite-element modes",
    ),
    Case(
        "wing-flutter-store-assumed",
        "wing",
        "the same wing, 8+8 assumed modes refined to 16+16 and 32+32 (a point mass: about "
        "n^-1.5): flutter speed, approximate; tolerance 3e-6, its error estimate 2.5e-6",
        STRIP_EXACT + ": 154.3058388 m/s",
        154.3058388,
        lambda: _store_flutter("assumed_modes").flutter_speed,
        3e-6,
        "m/s",
        value="approximate",
        method="p-k on assumed modes 8+8, refined to 32+32",
    ),
    Case(
        "wing-flutter-tip-store-example",
        "wing",
        "the stepped wing with a 30 kg tip store (examples/wing_tip_store.toml), 10 FE modes "
        "refined on every DOF of 40 and 80 elements: flutter speed; tolerance 1e-8 (the 10 "
        "modes alone give 256.0800, 2.4e-4 high)",
        STRIP_EXACT + ": 256.0176191 m/s",
        256.0176191,
        lambda: _tip_store_example_flutter().flutter_speed,
        1e-8,
        "m/s",
        value="approximate",
        method="p-k on 10 finite-element modes",
    ),
    Case(
        "wing-divergence-tip-loss",
        "wing",
        "Goland wing with tip loss (lift scaled by sqrt(1 - (y/L)^2)), 4+3 assumed modes "
        "refined to 32+24 (accuracy 1e-6): q_D; tolerance 1e-7 (4+3 alone: 59884.89, 1.5e-4 "
        "high)",
        "the torsion equation GJ theta'' + q e c a0 sqrt(1 - xi^2) theta = 0 "
        f"({HP}, chapter 3), solved by shooting (DOP853 at rtol 1e-13, Brent on q)",
        _tip_loss_divergence_exact(),
        lambda: _wing_divergence(tip_loss=True),
        1e-7,
        "Pa",
        value="approximate",
        method="assumed modes 4+3, refined to 1e-6",
    ),
    # -- gusts -----------------------------------------------------------------------------
    Case(
        "gust-dryden-variance",
        "gusts",
        "Dryden vertical-gust PSD, sigma = 2.5 m/s, L = 300 m, U = 80 m/s: int_0^oo Phi d omega",
        "MIL-HDBK-1797 (1997), section 4.9.3; Hoblit, Gust Loads on Aircraft (1988), "
        "chapter 2: one-sided, integrating to sigma^2",
        2.5**2,
        lambda: _spectrum_variance("dryden"),
        CLOSED_FORM,
        "m^2/s^2",
        value="exact",
        method="numerical quadrature to round-off",
    ),
    Case(
        "gust-von-karman-variance",
        "gusts",
        "von Karman vertical-gust PSD, the same sigma, L and U: int_0^oo Phi d omega",
        "MIL-HDBK-1797 (1997), section 4.9.3; Hoblit, Gust Loads on Aircraft (1988), "
        "chapter 2: one-sided, integrating to sigma^2",
        2.5**2,
        lambda: _spectrum_variance("von_karman"),
        CLOSED_FORM,
        "m^2/s^2",
        value="exact",
        method="numerical quadrature to round-off",
    ),
    Case(
        "gust-dryden-zero",
        "gusts",
        "Dryden PSD at zero frequency, sigma = 2 m/s, L = 500 m, U = 100 m/s: sigma^2 L / (pi U)",
        "MIL-HDBK-1797 (1997), section 4.9.3",
        4 * 500 / (math.pi * 100),
        lambda: float(_gust().dryden_psd(0.0, 2.0, 500.0, 100.0)),
        CLOSED_FORM,
        "m^2/s",
        value="exact",
        method="closed form",
    ),
    Case(
        "gust-von-karman-constant",
        "gusts",
        "von Karman's constant a = Gamma(1/3) / (sqrt(pi) Gamma(5/6))",
        "MIL-HDBK-1797 (1997), section 4.9.3 (1.339)",
        1.339,
        lambda: _gust().VON_KARMAN_A,
        5e-4,
        absolute=True,
        value="exact",
        method="closed form",
    ),
    Case(
        "gust-von-karman-asymptote",
        "gusts",
        "von Karman PSD at omega = 1e6 rad/s (sigma = 2, L = 500, U = 100): "
        "(8/3) a^(-5/3) sigma^2 L / (pi U) (L omega / U)^(-5/3)",
        "MIL-HDBK-1797 (1997), section 4.9.3 (the -5/3 law; the next term is "
        "O((L omega / U)^-2) = 1e-14)",
        4 * 500 / (math.pi * 100) * 8 / 3 * (_A_VON_KARMAN * 500 * 1e6 / 100) ** (-5 / 3),
        lambda: float(_gust().von_karman_psd(1e6, 2.0, 500.0, 100.0)),
        CLOSED_FORM,
        "m^2/s",
        value="exact",
        method="closed form",
    ),
    Case(
        "gust-sears-real",
        "gusts",
        "Sears function S(k) = C(k) [J0(k) - i J1(k)] + i J1(k) at k = 0.5: real part",
        "Sears, J. Aeronaut. Sci. 8 (1941); Bisplinghoff, Ashley & Halfman, Aeroelasticity, "
        "section 5-7: S = 1 / (ik [K0(ik) + K1(ik)])",
        _sears_bessel("real"),
        lambda: _sears("real"),
        CLOSED_FORM,
        value="exact",
        method="closed form, Bessel functions",
    ),
    Case(
        "gust-sears-imaginary",
        "gusts",
        "the same: imaginary part",
        "Sears, J. Aeronaut. Sci. 8 (1941); Bisplinghoff, Ashley & Halfman, Aeroelasticity, "
        "section 5-7: S = 1 / (ik [K0(ik) + K1(ik)])",
        _sears_bessel("imaginary"),
        lambda: _sears("imaginary"),
        CLOSED_FORM,
        value="exact",
        method="closed form, Bessel functions",
    ),
    Case(
        "gust-sears-asymptote",
        "gusts",
        "Sears function at k = 1e5: |S| sqrt(2 pi k)",
        "Bisplinghoff, Ashley & Halfman, Aeroelasticity, section 5-7 (|S| -> 1 / sqrt(2 pi k); "
        "the next term is O(k^-2) = 1e-10)",
        1.0,
        lambda: abs(complex(_gust().sears_function(1e5))) * math.sqrt(2 * math.pi * 1e5),
        CLOSED_FORM,
        value="exact",
        method="closed form, Bessel functions",
    ),
    Case(
        "gust-white-noise-rms",
        "gusts",
        "sdof 2 kg, w_n = 10 rad/s, zeta = 0.02 under white-noise force, two-sided S0 = 3 "
        "N^2/(rad/s) (E[f(t) f(t + tau)] = 2 pi S0 delta(tau)): "
        "sigma_x^2 = pi S0 / (2 zeta w_n^3 m^2)",
        "Crandall & Mark, Random Vibration in Mechanical Systems (1963); Newland, An "
        "Introduction to Random Vibrations, 3rd ed., chapter 7",
        math.sqrt(math.pi * 3 / (2 * 0.02 * 10**3 * 2**2)),
        lambda: _white_noise()[0],
        CLOSED_FORM,
        "m",
        value="exact",
        method="numerical quadrature to round-off",
    ),
    Case(
        "gust-white-noise-n0",
        "gusts",
        "the same: Rice's zero up-crossing rate N_0 = sigma_v / (2 pi sigma_x) = w_n / 2 pi",
        "Rice, Bell Syst. Tech. J. 23-24 (1944-45); Newland, 3rd ed., chapter 7",
        10 / (2 * math.pi),
        lambda: _white_noise()[1],
        CLOSED_FORM,
        "Hz",
        value="exact",
        method="numerical quadrature to round-off",
    ),
    Case(
        "gust-buffet-table",
        "gusts",
        "buffet pressure PSD table 50, 50, 0 Pa^2/(rad/s) at 5, 40, 100 rad/s on the Goland "
        "wing: input RMS = sqrt(50 x 35 + 25 x 60)",
        "closed form: the piecewise-linear table integrated exactly",
        math.sqrt(50 * 35 + 25 * 60),
        _buffet_table,
        CLOSED_FORM,
        "Pa",
        value="exact",
        method="closed-form integral of the piecewise-linear table",
    ),
    # -- aeroservoelasticity ---------------------------------------------------------------
    Case(
        "servo-rfa-section",
        "servo",
        "Hodges & Pierce's section (b = 0.5 m, 10 Hz, flap at 0.6 b), Roger's approximation "
        "of Theodorsen (4 lags): state-space flutter speed / p-k flutter speed",
        "Roger, AGARD CP-228 (1977); the reference is the p-k solution (exact at g = 0; checked "
        "above against Hodges & Pierce), to the 1 % asked of the approximation",
        1.0,
        lambda: _rfa_ratio("section"),
        0.01,
        value="approximate",
        method="Roger's rational-function fit",
    ),
    Case(
        "servo-rfa-wing",
        "servo",
        "the Goland wing with an aileron on 60-90 % of the span, Roger's approximation: "
        "state-space flutter speed / p-k flutter speed",
        "Roger, AGARD CP-228 (1977); the reference is the p-k solution (checked above against "
        "Goland and Patil et al.), to the 1 % asked of the approximation",
        1.0,
        lambda: _rfa_ratio("wing"),
        0.01,
        value="approximate",
        method="Roger's rational-function fit",
    ),
    Case(
        "servo-jones-fit",
        "servo",
        "the section with R.T. Jones's C(k), Roger lags 0.0455 and 0.3: relative fit error",
        "R.T. Jones, NACA Report 681 (1940); Karpel, J. Aircraft 19(3), 1982: Theodorsen's "
        "forces with Jones's C(k) are exactly of Roger's form",
        0.0,
        lambda: _servo_jones().fit_error,
        1e-12,
        value="exact",
        method="least-squares fit, exact for R.T. Jones's C(k) and its lags",
    ),
    Case(
        "servo-jones-flutter",
        "servo",
        "the same exact fit: state-space flutter speed / p-k flutter speed",
        "R.T. Jones, NACA Report 681 (1940); Roger, AGARD CP-228 (1977): equal to round-off",
        1.0,
        lambda: _servo_jones().open_loop_flutter_speed / _servo_jones().pk_flutter_speed,
        CLOSED_FORM,
        value="exact",
        method="state space with the exact fit of R.T. Jones's C(k)",
    ),
)
"""Every reference case, in the order of the manual."""

AREAS_LEFT = (
    "the test modules also check, outside this list: benchmark-size cases, too slow for a "
    "manual that runs in seconds (modes of a million-DOF chain, 100 cantilever modes by finite "
    "elements to 1e-6, a stepped beam against 40-digit transfer matrices); comparisons with a "
    "second solution built inside a test rather than with a printed or closed-form value (the "
    "gust RMS of the typical section and of the wing against the Lyapunov equation, the "
    "closed-loop flutter speed against p-k with the ideal control law, time responses against "
    "the matrix exponential or an ODE integration); identification from synthetic records "
    "(tests/sdof/test_identify.py); the properties checked on random inputs (orthogonality, "
    "reciprocity, energy conservation, the bounds of the approximate methods); and the "
    "examples' regression values, which are aerovib's own results, not references"
)


# -- the manual -----------------------------------------------------------------------------
def manual(outcomes: Sequence[Outcome]) -> str:
    """docs/verification.md: one table row per case, and the verdict."""
    from . import __version__

    failed = [o for o in outcomes if not o.passed]
    lines = [
        "# Verification manual",
        "",
        "Generated by `make verify` (`python -m aerovib.verification`); do not edit by hand.",
        f"aerovib {__version__}: {len(outcomes)} cases, {len(outcomes) - len(failed)} passed, "
        f"{len(failed)} failed.",
        "",
        "Each case is a textbook or published problem computed through aerovib's public API, "
        "compared with the value its source prints (or its closed form) within the tolerance "
        "that value supports: half a unit of the last printed digit, 1e-9 for a closed form, "
        "the reading precision for a value read off a figure, or the bound the source column "
        "states (a finite-element or integration accuracy, the spread between published "
        "models). The test suite runs the same list (`tests/test_verification.py`).",
        "",
        "The column *aerovib value* says what aerovib's number is, and how it is computed: "
        "*exact* when it is a closed form or the root of its defining equation found to "
        "round-off (or to an iteration tolerance far below the case's tolerance: a frequency "
        "equation, an eigenvalue problem, an exact discretization); *approximate* when it "
        "carries an error by design (a finite-element mesh, assumed modes, a truncated modal "
        "sum, the Rayleigh, Dunkerley, Ritz or matrix-iteration estimate, an equivalent "
        "viscous damping, a rational-function fit, strip theory against another theory). A "
        "case passing says that error is within its tolerance, not that it is zero.",
        "",
        "| # | area | problem | source | reference | aerovib | aerovib value | error "
        "| tolerance | result |",
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    for n, o in enumerate(outcomes, 1):
        c = o.case
        unit = f" {c.unit}" if c.unit else ""
        value = "—" if o.value is None else f"{o.value:.10g}{unit}"
        kind = "abs." if c.absolute or c.reference == 0 else "rel."
        error = "—" if o.error is None else f"{o.error:.1e} {kind}"
        verdict = "pass" if o.passed else f"**FAIL** {o.message}".strip()
        cells = [
            str(n),
            c.area,
            c.problem,
            c.source,
            f"{c.reference:.10g}{unit}",
            value,
            f"{c.value} ({c.method})",
            error,
            f"{c.tolerance:.1e} {kind}",
            verdict,
        ]
        lines.append("| " + " | ".join(_cell(x) for x in cells) + " |")
    lines += ["", f"Left for later: {AREAS_LEFT}.", ""]
    return "\n".join(lines)


def _cell(text: str) -> str:
    return text.replace("|", "\\|")


def main(argv: Sequence[str] | None = None) -> int:
    """Run every case, print a summary, write the manual with ``--write PATH``."""
    parser = argparse.ArgumentParser(description="aerovib's verification manual")
    parser.add_argument("--write", type=Path, help="write the manual (Markdown) to this file")
    args = parser.parse_args(argv)
    outcomes = [verify(c) for c in CASES]
    failed = [o for o in outcomes if not o.passed]
    for o in failed:
        print(f"FAIL {o.case.id}: {o.message or f'{o.value!r} vs {o.case.reference!r}'}")
    print(f"{len(outcomes)} cases: {len(outcomes) - len(failed)} passed, {len(failed)} failed")
    if args.write is not None:
        from .report.output import atomic_write

        atomic_write(args.write, manual(outcomes))
        print(f"wrote {args.write}")
    return 1 if failed else 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
