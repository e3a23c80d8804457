"""The Rayleigh-Ritz method against closed-form Ritz solutions and exact frequencies.

References: Meirovitch, Fundamentals of Vibrations (2001), chapter 8, and Rao, Mechanical
Vibrations, 6th ed., section 8.8 (the cantilever with x^2 and x^3: omega_1 = 3.533 and
omega_2 = 34.81 sqrt(EI/(m L^4)), against the exact 3.516 and 22.03); Blevins, Formulas for
Natural Frequency and Mode Shape, Table 8-1 (beam roots); Rao eq. 8.72 (the rod with a tip
mass, beta tan beta = m/M); Wilson, Yuan & Dickens, Earthquake Eng. Struct. Dyn. 10 (1982)
813 (load-dependent Ritz vectors).
"""

import json
import math

import numpy as np
import pytest
import scipy.linalg as la
import sympy
from hypothesis import given, settings
from hypothesis import strategies as st

from aerovib import ModelError, loads, run
from aerovib.approx import admissible_functions, rayleigh, rayleigh_ritz
from aerovib.continuous import Beam, Rod, Shaft, String, beta_roots, wave_roots
from aerovib.mdof import MDOF, undamped_modes

X = sympy.Symbol("x")


def unit_beam(boundary="clamped-free", **extra):
    return Beam(
        length=1, youngs_modulus=1, second_moment=1, mass_per_length=1, boundary=boundary, **extra
    )


def closed_form_ritz(functions, order=2, L=1):
    """Ritz frequencies from the exact (rational) K and M of the given sympy functions."""
    n = len(functions)
    K = [
        [
            sympy.integrate(sympy.diff(f, X, order) * sympy.diff(g, X, order), (X, 0, L))
            for g in functions
        ]
        for f in functions
    ]
    M = [[sympy.integrate(f * g, (X, 0, L)) for g in functions] for f in functions]
    K = np.array(K, dtype=float).reshape(n, n)
    M = np.array(M, dtype=float).reshape(n, n)
    return np.sqrt(la.eigh(K, M, eigvals_only=True))


def test_cantilever_with_two_and_three_polynomial_terms():
    two = rayleigh_ritz(unit_beam(), terms=2)
    np.testing.assert_allclose(
        two.natural_frequencies_rad_s, closed_form_ritz([X**2, X**3]), rtol=1e-12
    )
    assert [round(w, 3) for w in two.natural_frequencies_rad_s] == [3.533, 34.807]
    three = rayleigh_ritz(unit_beam(), terms=3)
    np.testing.assert_allclose(
        three.natural_frequencies_rad_s, closed_form_ritz([X**2, X**3, X**4]), rtol=1e-12
    )
    exact = beta_roots(3) ** 2  # 3.5160, 22.0345, 61.6972
    np.testing.assert_allclose(three.exact_natural_frequency_rad_s, exact, rtol=1e-12)
    assert np.all(three.natural_frequencies_rad_s >= exact)
    assert np.all(np.asarray(three.relative_error) > 0) and three.bound == "upper"
    # the first row of the table is Rayleigh with x^2: w^2 = 4 / (1/5) = 20
    assert three.convergence_frequencies_rad_s[0, 0] == pytest.approx(math.sqrt(20), rel=1e-12)
    np.testing.assert_allclose(
        three.convergence_frequencies_rad_s[1, :2], two.natural_frequencies_rad_s, rtol=1e-12
    )
    assert np.isnan(three.convergence_frequencies_rad_s[0, 1])


def test_convergence_is_monotone_and_reaches_the_exact_roots():
    r = rayleigh_ritz(unit_beam(), terms=14, count=4)
    table = r.convergence_frequencies_rad_s
    exact = beta_roots(4) ** 2
    for j in range(4):
        column = table[j:, j]  # the inclusion principle: each step lowers every estimate
        assert np.all(np.diff(column) <= 1e-12 * column[:-1])
        assert np.all(column >= exact[j] * (1 - 1e-13))
    np.testing.assert_allclose(r.natural_frequencies_rad_s[:3], exact[:3], rtol=1e-10)


def test_many_terms_stay_stable():
    # the integrated Legendre basis keeps full precision at 60 terms (exponential convergence)
    r = rayleigh_ritz(unit_beam(), terms=60, count=5)
    np.testing.assert_allclose(r.natural_frequencies_rad_s, beta_roots(5) ** 2, rtol=1e-11)


def test_trigonometric_cantilever_converges_algebraically():
    # (1 - cos k pi x/L) bubbles: psi'' = cos, but the exact W''' is not 0 at the ends: n^-3
    e20, e60 = (
        rayleigh_ritz(unit_beam(), terms=n, count=5, family="trigonometric").relative_error
        for n in (20, 60)
    )
    assert np.all(e60 > 0) and np.all(e60 < 1e-5)
    np.testing.assert_allclose(e60 / e20, (20 / 60) ** 3, rtol=0.2)


def test_trigonometric_family_is_exact_for_the_uniform_string_modes():
    # pinned-pinned beam: sin(k pi x/L) are the modes, w_k = (k pi)^2 sqrt(EI/(m L^4))
    r = rayleigh_ritz(unit_beam("pinned-pinned"), terms=5, family="trigonometric")
    np.testing.assert_allclose(
        r.natural_frequencies_rad_s, (np.arange(1, 6) * math.pi) ** 2, rtol=1e-12
    )
    # fixed-free rod: sin((k - 1/2) pi x / L), w_k = (k - 1/2) pi c / L
    rod = Rod(length=2, youngs_modulus=4, density=1, area=1)
    r = rayleigh_ritz(rod, terms=4, family="trigonometric")
    np.testing.assert_allclose(
        r.natural_frequencies_rad_s, (np.arange(1, 5) - 0.5) * math.pi * 2 / 2, rtol=1e-12
    )
    assert r.admissible_functions == "sin((k - 1/2) pi x/L), k = 1..4"
    # free-free shaft: cos(k pi x/L), k = 0.. (a rigid rotation first)
    shaft = Shaft(length=1, shear_modulus=1, density=1, polar_moment=1, boundary="free-free")
    r = rayleigh_ritz(shaft, terms=3, family="trigonometric")
    np.testing.assert_allclose(r.natural_frequencies_rad_s, [0, math.pi, 2 * math.pi], atol=1e-12)


def test_rod_with_tip_mass_converges_to_beta_tan_beta():
    rod = Rod(length=1, youngs_modulus=1, density=1, area=1, tip_mass=0.5)
    r = rayleigh_ritz(rod, terms=14, count=3)
    exact = wave_roots(3, "fixed", "free", mass_ratio=1 / 0.5)  # beta tan beta = 2
    assert exact[0] * math.tan(exact[0]) == pytest.approx(2.0, rel=1e-12)
    np.testing.assert_allclose(r.natural_frequencies_rad_s, exact, rtol=1e-9)
    np.testing.assert_allclose(r.exact_natural_frequency_rad_s, exact, rtol=1e-12)


def test_one_polynomial_term_is_the_lowest_admissible_polynomial():
    # pinned-pinned: x (L - x), w^2 = int 4 / int x^2 (1 - x)^2 = 120 (Rao section 8.7)
    r = rayleigh_ritz(unit_beam("pinned-pinned"), terms=1)
    assert r.natural_frequencies_rad_s[0] == pytest.approx(math.sqrt(120), rel=1e-12)
    # a fixed-free string: x, w^2 = T int 1 / (rho int x^2) = 3
    string = String(length=1, tension=1, mass_per_length=1, boundary="fixed-sliding")
    assert rayleigh_ritz(string, terms=1).natural_frequencies_rad_s[0] == pytest.approx(
        math.sqrt(3), rel=1e-12
    )


def test_free_free_beam_has_two_rigid_body_modes():
    r = rayleigh_ritz(unit_beam("free-free"), terms=14, count=4)
    np.testing.assert_allclose(r.natural_frequencies_rad_s[:2], 0.0, atol=1e-9)
    assert r.rigid_body_modes == 2
    exact = beta_roots(2, "free", "free") ** 2
    np.testing.assert_allclose(r.natural_frequencies_rad_s[2:], exact, rtol=1e-8)
    data = json.loads(json.dumps(r.to_dict()))
    assert data["relative_error"][:2] == [None, None]


ENDS = ["clamped", "pinned", "sliding", "free"]


@pytest.mark.parametrize("family", ["polynomial", "trigonometric"])
@pytest.mark.parametrize("left", ENDS)
@pytest.mark.parametrize("right", ENDS)
def test_every_function_satisfies_the_geometric_conditions(family, left, right):
    b = Beam(
        length=2.5, youngs_modulus=1, second_moment=1, mass_per_length=1, boundary=f"{left}-{right}"
    )
    f = admissible_functions(b, 12, family)
    values = np.vstack([f(np.array([0.0, 2.5]), 0), f(np.array([0.0, 2.5]), 1)])
    scale = np.max(np.abs(f(np.linspace(0, 2.5, 101), 0)), axis=1)
    checks = {"clamped": (0, 1), "pinned": (0,), "sliding": (1,), "free": ()}
    for end, column in ((left, 0), (right, 1)):
        for d in checks[end]:
            assert np.all(np.abs(values[:, column][d * 12 : (d + 1) * 12]) <= 1e-12 * scale)
    # independent functions: a positive definite mass matrix
    assert f.count == 12 and len(f.conditions) == sum(len(checks[e]) for e in (left, right))


def test_beam_with_a_point_mass_and_a_spring():
    b = unit_beam(
        "pinned-pinned",
        point_masses=[{"position": 0.3, "mass": 0.5}],
        springs=[{"position": 0.7, "stiffness": 100}],
    )
    r = rayleigh_ritz(b, terms=20, count=1)
    assert r.exact_method == "fem"
    error = r.relative_error[0]
    assert 0 < error < 1e-4  # the jump in the shear force at the mass: algebraic convergence


def test_mdof_krylov_vectors():
    s = MDOF(
        masses=[1, 2, 1.5, 1],
        springs=[
            {"between": [0, "ground"], "stiffness": 4},
            {"between": [0, 1], "stiffness": 3},
            {"between": [1, 2], "stiffness": 2},
            {"between": [2, 3], "stiffness": 5},
        ],
    )
    exact = undamped_modes(s).frequencies_rad_s
    # one vector: the static deflection under the weights, Rayleigh's quotient
    one = rayleigh_ritz(s, terms=1)
    assert one.natural_frequencies_rad_s[0] == pytest.approx(
        rayleigh(s).natural_frequency_rad_s, rel=1e-12
    )
    full = rayleigh_ritz(s, terms=4)  # the whole Krylov space: the exact modes
    np.testing.assert_allclose(full.natural_frequencies_rad_s, exact, rtol=1e-10)
    assert full.family == "krylov" and full.exact_method == "modal"


def test_mdof_given_vectors():
    s = MDOF(masses=[1, 1, 1], stiffness_matrix=[[2, -1, 0], [-1, 2, -1], [0, -1, 1]])
    V = np.array([[1, 2, 3], [1, 0, -1]], float).T
    Kr = V.T @ s.K @ V
    Mr = V.T @ s.M @ V
    r = rayleigh_ritz(s, vectors=V.T.tolist())
    np.testing.assert_allclose(
        r.natural_frequencies_rad_s, np.sqrt(la.eigh(Kr, Mr, eigvals_only=True)), rtol=1e-12
    )
    assert r.family == "vectors" and r.terms == 2


@st.composite
def chains(draw):
    n = draw(st.integers(2, 8))
    masses = draw(st.lists(st.floats(0.1, 10), min_size=n, max_size=n))
    k = draw(st.lists(st.floats(0.1, 100), min_size=n, max_size=n))
    springs = [{"between": [0, "ground"], "stiffness": k[0]}]
    springs += [{"between": [i, i + 1], "stiffness": k[i + 1]} for i in range(n - 1)]
    return MDOF(masses=masses, springs=springs), draw(st.integers(1, n))


@settings(max_examples=40, deadline=None)
@given(chains())
def test_ritz_frequencies_bound_the_exact_ones_on_random_chains(case):
    system, terms = case
    exact = undamped_modes(system).frequencies_rad_s
    r = rayleigh_ritz(system, terms=terms)
    n = r.natural_frequencies_rad_s.size
    assert np.all(r.natural_frequencies_rad_s >= exact[:n] * (1 - 1e-9))


@pytest.mark.parametrize(
    ("system", "settings", "message"),
    [
        (unit_beam(), {"family": "krylov"}, "^family: krylov is for mdof systems"),
        (unit_beam(), {"vectors": [[1, 2]]}, "^vectors: are for mdof systems"),
        (unit_beam(), {"terms": 2, "count": 3}, "^count: must be at most the 2 terms"),
        (unit_beam(), {"terms": 0}, "^terms: must be at least 1"),
        (
            MDOF(masses=[1, 1], stiffness_matrix=[[2, -1], [-1, 1]]),
            {"family": "polynomial"},
            "^family: 'polynomial' is for members",
        ),
        (
            MDOF(masses=[1, 1], stiffness_matrix=[[2, -1], [-1, 1]]),
            {"terms": 3},
            "^terms: must be at most the 2 DOFs",
        ),
        (
            MDOF(masses=[1, 1], stiffness_matrix=[[2, -1], [-1, 1]]),
            {"vectors": [[1, 2], [2, 4]]},
            "^vectors: are linearly dependent",
        ),
        (
            MDOF(masses=[1, 1], stiffness_matrix=[[2, -1], [-1, 1]]),
            {"vectors": [[1, 2, 3]]},
            "^vectors: each vector must have 2 values",
        ),
        (
            MDOF(masses=[1, 1], stiffness_matrix=[[1, -1], [-1, 1]]),
            {"terms": 2},
            "^kind: rayleigh_ritz needs a supported system",
        ),
    ],
)
def test_bad_settings_are_model_errors(system, settings, message):
    with pytest.raises(ModelError, match=message) as error:
        rayleigh_ritz(system, **settings)
    assert "\n" not in str(error.value)


def test_from_a_model_file_with_figures():
    text = """
    [system]
    kind = "beam"
    length = 1
    youngs_modulus = 1
    second_moment = 1
    mass_per_length = 1
    [[analysis]]
    kind = "rayleigh_ritz"
    terms = 3
    family = "trigonometric"
    """
    r = run(loads(text)).analyses[0].result
    assert r.family == "trigonometric" and r.terms == 3
    assert sorted(r.figures()) == ["convergence", "mode_shapes"]
    for figure in r.figures().values():
        figure(None)
    assert any(row[0] == "3 terms" for row in r.summary())
    with pytest.raises(ModelError, match=r"family: must be one of"):
        loads(text.replace('"trigonometric"', '"chebyshev"'))
