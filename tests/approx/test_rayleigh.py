"""Rayleigh's method against closed forms and the exact frequencies.

References: Rao, Mechanical Vibrations, 6th ed., section 2.5 (the cantilever's equivalent
mass M + 33/140 m L), section 7.3 (omega^2 = g sum m y / sum m y^2 with the static deflection),
section 8.7 (beams); Roark's Formulas for Stress and Strain, 8th ed., table 8.1 (static
deflections); Blevins, Formulas for Natural Frequency and Mode Shape, Table 8-3 (cantilever
with a tip mass).
"""

import math

import numpy as np
import pytest
import sympy
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import brentq

from aerovib import ModelError, loads, run
from aerovib.approx import rayleigh, rayleigh_quotient
from aerovib.continuous import Beam, Rod, Shaft
from aerovib.mdof import MDOF, undamped_modes

X = sympy.Symbol("x")


def static_quotient(w, q, L, masses=()):
    """omega^2 = (int q w + sum P w) / (int m w^2 + sum M w^2), g = 1, in exact arithmetic."""
    top = sympy.integrate(q * w, (X, 0, L)) + sum(M * w.subs(X, a) for a, M in masses)
    bottom = sympy.integrate(q * w**2, (X, 0, L)) + sum(M * w.subs(X, a) ** 2 for a, M in masses)
    return float(sympy.sqrt(top / bottom))


def cantilever(**extra):
    return Beam(length=2, youngs_modulus=3.5, second_moment=1, mass_per_length=1.5, **extra)


def test_cantilever_tip_mass_static_shape_against_closed_form_and_bounds():
    # Roark table 8.1 cases 1a and 2a: w = q x^2 (6L^2 - 4Lx + x^2)/(24EI) + P x^2 (3L - x)/(6EI)
    EI, m, L, M = sympy.Rational(7, 2), sympy.Rational(3, 2), 2, 1
    w = m * X**2 * (6 * L**2 - 4 * L * X + X**2) / (24 * EI) + M * X**2 * (3 * L - X) / (6 * EI)
    r = rayleigh(cantilever(tip_mass=1))
    assert r.natural_frequency_rad_s == pytest.approx(static_quotient(w, m, L, [(L, M)]), rel=1e-12)
    # Blevins Table 8-3: 1 + cos b cosh b + mu b (cos b sinh b - sin b cosh b) = 0, mu = M/(mL)
    mu = 1 / 3.0

    def blevins(b):
        return (
            1
            + math.cos(b) * math.cosh(b)
            + mu * b * (math.cos(b) * math.sinh(b) - math.sin(b) * math.cosh(b))
        )

    b1 = brentq(blevins, 0.5, 1.875)
    exact = b1**2 * math.sqrt(3.5 / (1.5 * 2**4))
    assert r.exact_natural_frequency_rad_s == pytest.approx(exact, rel=1e-10)
    assert r.exact_method == "analytic"
    # Rao 2.5: w^2 = (3 EI / L^3) / (M + 33/140 m L), itself an upper bound
    classic = math.sqrt(3 * 3.5 / 2**3 / (1 + 33 / 140 * 3.0))
    assert exact < r.natural_frequency_rad_s and exact < classic
    assert r.relative_error == pytest.approx(r.natural_frequency_rad_s / exact - 1, rel=1e-12)
    assert r.bound == "upper" and r.relative_error > 0


def test_tip_load_shape_gives_the_33_140_equivalent_mass():
    r = rayleigh(cantilever(tip_mass=1), shape="x^2*(3*L - x)")
    k, mass = 3 * 3.5 / 2**3, 1 + 33 / 140 * 1.5 * 2
    assert r.natural_frequency_rad_s == pytest.approx(math.sqrt(k / mass), rel=1e-12)
    assert r.generalized_mass == pytest.approx(mass, rel=1e-12)  # peak 1 at the tip
    assert r.generalized_stiffness == pytest.approx(k, rel=1e-12)
    assert r.trial_shape[-1] == pytest.approx(1.0) and r.shape == "x^2*(3*L - x)"


def test_uniform_cantilever_and_simply_supported_static_shapes():
    # own weight only: w^2 = 162/13 EI/(m L^4) (cantilever) and 3024/31 (simply supported)
    b = Beam(length=1, youngs_modulus=1, second_moment=1, mass_per_length=1)
    assert rayleigh(b).natural_frequency_rad_s == pytest.approx(math.sqrt(162 / 13), rel=1e-12)
    ss = Beam(
        length=1, youngs_modulus=1, second_moment=1, mass_per_length=1, boundary="pinned-pinned"
    )
    w = X * (1 - 2 * X**2 + X**3) / 24  # Roark table 8.1 case 2e
    r = rayleigh(ss)
    assert r.natural_frequency_rad_s == pytest.approx(static_quotient(w, 1, 1), rel=1e-12)
    assert r.natural_frequency_rad_s == pytest.approx(math.sqrt(3024 / 31), rel=1e-12)
    assert r.exact_natural_frequency_rad_s == pytest.approx(math.pi**2, rel=1e-12)


@pytest.mark.parametrize(
    ("shape", "expected"),
    [("x^2*(L - x)^2", math.sqrt(504)), ("1 - cos(2*pi*x/L)", (2 * math.pi) ** 2 / math.sqrt(3))],
)
def test_clamped_clamped_beam_user_shapes(shape, expected):
    # Rao section 8.7: int (w'')^2 / int w^2 of the two classic shapes; exact 4.7300^2
    beam = Beam(
        length=1, youngs_modulus=1, second_moment=1, mass_per_length=1, boundary="clamped-clamped"
    )
    r = rayleigh(beam, shape=shape)
    assert r.natural_frequency_rad_s == pytest.approx(expected, rel=1e-12)
    assert r.exact_natural_frequency_rad_s == pytest.approx(4.73004074**2, rel=1e-8)


def test_rod_with_tip_mass_static_shape():
    # axial: u = (q (L x - x^2/2) + P x) / EA, q = rho A, P = M (g = 1)
    EA, q, L, M = 4, 2, 3, 5
    u = (q * (L * X - X**2 / 2) + M * X) / EA
    rod = Rod(length=L, youngs_modulus=EA, density=q, area=1, tip_mass=M)
    r = rayleigh(rod)
    assert r.natural_frequency_rad_s == pytest.approx(static_quotient(u, q, L, [(L, M)]), rel=1e-12)
    # exact: beta tan beta = m / M (Rao eq. 8.72)
    beta = brentq(lambda b: b * math.tan(b) - q * L / M, 1e-6, math.pi / 2 - 1e-9)
    assert r.exact_natural_frequency_rad_s == pytest.approx(beta * math.sqrt(EA / q) / L, rel=1e-10)
    assert r.natural_frequency_rad_s >= r.exact_natural_frequency_rad_s


def test_shaft_with_disk_is_loaded_by_torques():
    # the torsional analogue: theta = (rho Ip (L x - x^2/2) + J x) / GJ; a disk J at x = 0.6
    shaft = Shaft(
        length=1,
        shear_modulus=2,
        density=3,
        polar_moment=1,
        point_masses=[{"position": 0.6, "inertia": 0.5}],
    )
    theta = sympy.Piecewise(
        ((3 * (X - X**2 / 2) + sympy.Rational(1, 2) * X) / 2, X <= sympy.Rational(3, 5)),
        ((3 * (X - X**2 / 2) + sympy.Rational(3, 10)) / 2, True),
    )
    expected = static_quotient(theta, 3, 1, [(sympy.Rational(3, 5), sympy.Rational(1, 2))])
    assert rayleigh(shaft).natural_frequency_rad_s == pytest.approx(expected, rel=1e-12)


def test_mdof_static_and_given_shapes():
    # three unit masses and springs, fixed-free: x = K^-1 M 1 = (3, 5, 6), w^2 = 14/70 = 1/5;
    # the shape (1, 2, 3): w^2 = 3/14 (Rao section 7.3); exact 2 sin(pi/14)
    s = MDOF(masses=[1, 1, 1], stiffness_matrix=[[2, -1, 0], [-1, 2, -1], [0, -1, 1]])
    r = rayleigh(s)
    assert r.natural_frequency_rad_s == pytest.approx(math.sqrt(1 / 5), rel=1e-12)
    np.testing.assert_allclose(r.trial_shape, [0.5, 5 / 6, 1.0], rtol=1e-12)
    assert rayleigh(s, shape=[1, 2, 3]).natural_frequency_rad_s == pytest.approx(
        math.sqrt(3 / 14), rel=1e-12
    )
    assert r.exact_natural_frequency_rad_s == pytest.approx(2 * math.sin(math.pi / 14), rel=1e-12)
    assert r.exact_method == "modal"


def test_rayleigh_quotient_function():
    K = np.array([[2.0, -1.0], [-1.0, 1.0]])
    assert rayleigh_quotient(K, np.eye(2), [1, 1]) == pytest.approx(math.sqrt(1 / 2), rel=1e-15)


def test_rigid_body_modes_are_swept_out():
    # two masses on one spring: any shape, made M-orthogonal to the translation, is the mode
    s = MDOF(masses=[1, 2], stiffness_matrix=[[1, -1], [-1, 1]])
    r = rayleigh(s, shape=[1, 0])
    assert r.natural_frequency_rad_s == pytest.approx(math.sqrt(1 + 1 / 2), rel=1e-12)
    assert r.rigid_body_modes == 1
    with pytest.raises(ModelError, match=r"^shape: is a rigid-body motion"):
        rayleigh(s, shape=[1, 1])
    # free-free beam: x^2 is no mode, but with 1 and x swept out it bounds 4.7300^2 from above
    ff = Beam(length=1, youngs_modulus=1, second_moment=1, mass_per_length=1, boundary="free-free")
    r = rayleigh(ff, shape="x^2")
    exact = 4.73004074**2
    assert r.exact_natural_frequency_rad_s == pytest.approx(exact, rel=1e-8)
    # (x - 1/2)^2 - 1/12 is M-orthogonal to 1 and x: w^2 = int 4 / int ((x - 1/2)^2 - 1/12)^2
    assert r.natural_frequency_rad_s == pytest.approx(math.sqrt(4 / (1 / 180)), rel=1e-12)
    assert r.natural_frequency_rad_s > exact
    with pytest.raises(ModelError, match="rigid-body motion"):
        rayleigh(ff, shape="1 + 2*x")


@pytest.mark.parametrize(
    ("system", "shape", "message"),
    [
        (cantilever(), "x", r"^shape: must satisfy the geometric boundary conditions w\(0\) = 0, "),
        (cantilever(), "x^2 + 1", r"w\(0\) = 1"),
        (cantilever(), [1, 2], "^shape: a list of values is for mdof systems"),
        (cantilever(), "__import__('os')", "^shape: function '__import__' is not allowed"),
        (cantilever(), "y^2", "^shape: name 'y' is not declared"),
        (cantilever(), "0*x", "^shape: is zero everywhere"),
        (cantilever(), "x^2/(x - 1)", "^shape: is not finite"),
        (MDOF(masses=[1, 1], stiffness_matrix=[[2, -1], [-1, 1]]), [1], "^shape: must have 2"),
        (MDOF(masses=[1, 1], stiffness_matrix=[[2, -1], [-1, 1]]), [0, 0], "^shape: must be"),
        (MDOF(masses=[1, 1], stiffness_matrix=[[2, -1], [-1, 1]]), "x^2", "^shape: an mdof"),
        (MDOF(masses=[1, 1], stiffness_matrix=[[1, -1], [-1, 1]]), "static", "^shape: the static"),
    ],
)
def test_bad_shapes_are_model_errors(system, shape, message):
    with pytest.raises(ModelError, match=message) as error:
        rayleigh(system, shape=shape)
    assert "\n" not in str(error.value)


def test_timoshenko_beam_is_refused():
    beam = Beam(
        length=1,
        youngs_modulus=1,
        second_moment=1,
        mass_per_length=1,
        area=1,
        theory="timoshenko",
        shear_modulus=1,
        shear_coefficient=0.8,
    )
    with pytest.raises(ModelError, match=r"^kind: rayleigh uses Euler-Bernoulli beam theory"):
        rayleigh(beam)


@st.composite
def chains(draw):
    """Random SPD chains: masses and springs, grounded at one or both ends, plus a brace."""
    n = draw(st.integers(2, 7))
    masses = draw(st.lists(st.floats(0.1, 10), min_size=n, max_size=n))
    k = draw(st.lists(st.floats(0.1, 100), min_size=n + 2, max_size=n + 2))
    springs = [{"between": [0, "ground"], "stiffness": k[0]}]
    springs += [{"between": [i, i + 1], "stiffness": k[i + 1]} for i in range(n - 1)]
    if draw(st.booleans()):
        springs.append({"between": [n - 1, "ground"], "stiffness": k[n]})
    if draw(st.booleans()):
        springs.append({"between": [0, n - 1], "stiffness": k[n + 1]})
    return MDOF(masses=masses, springs=springs)


@settings(max_examples=40, deadline=None)
@given(chains(), st.lists(st.floats(-1, 1), min_size=7, max_size=7))
def test_rayleigh_is_an_upper_bound_on_random_chains(system, vector):
    exact = undamped_modes(system).frequencies_rad_s[0]
    assert rayleigh(system).natural_frequency_rad_s >= exact * (1 - 1e-12)
    shape = vector[: system.dof]
    if any(shape):
        assert rayleigh(system, shape=shape).natural_frequency_rad_s >= exact * (1 - 1e-12)


@settings(max_examples=8, deadline=None)
@given(st.floats(0.5, 5), st.floats(0.5, 5), st.floats(0.5, 3), st.floats(0, 10))
def test_rayleigh_bounds_cantilevers_with_tip_masses(ei, m, length, tip):
    beam = Beam(length=length, youngs_modulus=ei, second_moment=1, mass_per_length=m, tip_mass=tip)
    for shape in ("static", "x^2*(3*L - x)"):
        r = rayleigh(beam, shape=shape)
        assert r.natural_frequency_rad_s >= r.exact_natural_frequency_rad_s * (1 - 1e-12)


MODEL = """
[model]
title = "cantilever"
[system]
kind = "beam"
length = "1 m"
youngs_modulus = "70 GPa"
second_moment = "3.3333333333e-9 m^4"
mass_per_length = "1.08 kg/m"
tip_mass = "0.5 kg"
[[analysis]]
kind = "rayleigh"
shape = "x^2*(3*L - x)"
"""


def test_from_a_model_file():
    r = run(loads(MODEL)).analyses[0].result
    k, mass = 3 * 70e9 * 3.3333333333e-9, 0.5 + 33 / 140 * 1.08
    assert r.natural_frequency_rad_s == pytest.approx(math.sqrt(k / mass), rel=1e-12)
    assert r.to_dict()["bound"] == "upper"
    r.plot()
    with pytest.raises(ModelError, match=r"\[analysis.0\].shap: unknown key"):
        loads(MODEL.replace("shape =", "shap ="))


def test_sympy_is_loaded_for_a_shape_written_as_an_expression_only():
    """``aerovib check`` of an mdof model asking for ``rayleigh`` needs no sympy: importing
    the approximate methods and the static-deflection shape load none; an expression does."""
    import subprocess
    import sys

    code = """
import sys
from aerovib.approx import rayleigh
from aerovib.continuous import Beam
beam = Beam(length=1, youngs_modulus=1, second_moment=1, mass_per_length=1,
            boundary="clamped-clamped")
rayleigh(beam)
print("sympy" in sys.modules, "scipy.integrate" in sys.modules)
rayleigh(beam, shape="x^2*(L - x)^2")
print("sympy" in sys.modules)
"""
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert done.stdout.split() == ["False", "False", "True"]
