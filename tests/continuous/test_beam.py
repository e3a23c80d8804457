"""The Euler-Bernoulli beam in closed form against tabulated roots and high-precision solutions.

References: Blevins, Formulas for Natural Frequency and Mode Shape (1979), Table 8-1 (beta_n L
for every combination of free, sliding, clamped and pinned ends, to the printed digits);
Blevins Table 8-3 / Laura, Pombo & Susemihl, J. Sound Vib. 37 (1974) 161 (cantilever with a
tip mass: 1 + cos b cosh b + mu b (cos b sinh b - sin b cosh b) = 0); Rao, Mechanical
Vibrations, 6th ed., section 8.5 (characteristic equations, orthogonality).
"""

import math

import mpmath as mp
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from aerovib import ModelError
from aerovib.continuous import Beam, beam_modes, beta_roots, timoshenko_pinned_frequencies
from aerovib.continuous.euler_bernoulli import _quadrature, rigid_body_count

# Blevins Table 8-1: the first five beta_n L, as printed, and the rigid-body modes.
BLEVINS = {
    ("free", "free"): ([4.73004074, 7.85320462, 10.9956078, 14.1371655, 17.2787597], 2),
    ("free", "sliding"): ([2.36502037, 5.49780392, 8.63937983, 11.7809725, 14.9225651], 1),
    ("clamped", "free"): ([1.87510407, 4.69409113, 7.85475744, 10.9955407, 14.1371684], 0),
    ("free", "pinned"): ([3.92660231, 7.06858275, 10.2101761, 13.3517688, 16.4933614], 1),
    ("pinned", "pinned"): ([math.pi * i for i in range(1, 6)], 0),
    ("clamped", "pinned"): ([3.92660231, 7.06858275, 10.2101761, 13.3517688, 16.4933614], 0),
    ("clamped", "clamped"): ([4.73004074, 7.85320462, 10.9956078, 14.1371655, 17.2787597], 0),
    ("clamped", "sliding"): ([2.36502037, 5.49780392, 8.63937983, 11.7809725, 14.9225651], 0),
    ("sliding", "pinned"): ([(2 * i - 1) * math.pi / 2 for i in range(1, 6)], 0),
    ("sliding", "sliding"): ([math.pi * i for i in range(1, 6)], 1),
}


def printed_tolerance(value: float) -> float:
    """Half a unit in the last of the nine significant digits Blevins prints."""
    return 0.5 * 10.0 ** (math.floor(math.log10(value)) - 8)


@pytest.mark.parametrize(
    ("ends", "table"),
    BLEVINS.items(),
    ids=lambda v: "-".join(v) if isinstance(v, tuple) and isinstance(v[0], str) else "",
)
def test_beta_l_matches_blevins_table_8_1(ends, table):
    values, rigid = table
    left, right = ends
    got = beta_roots(5, left, right)
    for g, v in zip(got, values, strict=True):
        assert abs(g - v) <= printed_tolerance(v), (ends, g, v)
    # the same beam reversed end to end has the same roots
    np.testing.assert_allclose(beta_roots(5, right, left), got, rtol=1e-13)
    assert rigid_body_count(left, right) == rigid


def cantilever_root(n: int) -> float:
    """The n-th root of cos x cosh x + 1 = 0 to 30 digits (mpmath), near (2n - 1) pi / 2."""
    mp.mp.dps = 40
    guess = mp.mpf(2 * n - 1) * mp.pi / 2 if n > 2 else [1.875, 4.694][n - 1]
    return float(mp.findroot(lambda x: mp.cos(x) + 1 / mp.cosh(x), guess))


def test_cantilever_modes_1_to_100_to_1e_12():
    got = beta_roots(100)
    exact = np.array([cantilever_root(n) for n in range(1, 101)])
    np.testing.assert_allclose(got, exact, rtol=1e-13)
    # mode 100 at the asymptote (2n - 1) pi / 2 (the correction ~ 2 e^-312 is far below eps)
    assert got[99] == pytest.approx(199 * math.pi / 2, rel=1e-15)


def test_kept_roots_are_handed_out_as_copies():
    # beta_roots keeps each search in the process; a caller that writes into its roots must
    # not change what the next caller gets (cantilever, Blevins Table 8-1)
    first = beta_roots(3, "clamped", "free", mu=0.25)
    first[:] = 0.0
    again = beta_roots(3, "clamped", "free", mu=0.25)
    assert again is not first and np.all(again > 0)
    np.testing.assert_array_equal(beta_roots(3)[:2], beta_roots(2))
    assert beta_roots(3)[0] == pytest.approx(1.87510407, abs=5e-9)


def test_frequencies_of_mode_1_and_100_to_1e_9():
    # omega_n = (beta_n L)^2 sqrt(EI / (m L^4))
    beam = Beam(length=2.0, youngs_modulus=70e9, second_moment=2e-7, mass_per_length=5.4)
    w = beam.modes(count=100, points=11).natural_frequencies_rad_s
    scale = math.sqrt(70e9 * 2e-7 / (5.4 * 2.0**4))
    assert w[0] == pytest.approx(cantilever_root(1) ** 2 * scale, rel=1e-12)
    assert w[99] == pytest.approx(cantilever_root(100) ** 2 * scale, rel=1e-12)


@pytest.mark.parametrize("mu", [0.1, 1.0, 10.0, 1e4])
def test_cantilever_with_tip_mass_solves_the_textbook_equation(mu):
    mp.mp.dps = 40

    def f(b):
        return (
            1 + mp.cos(b) * mp.cosh(b) + mu * b * (mp.cos(b) * mp.sinh(b) - mp.sin(b) * mp.cosh(b))
        )

    got = beta_roots(4, "clamped", "free", mu=mu)
    for g in got:
        root = mp.findroot(f, g)
        assert g == pytest.approx(float(root), rel=1e-12)
    if mu == 1.0:  # Laura et al. (1974), Table 1: beta_1 L = 1.2479 for M / m L = 1
        assert round(got[0], 4) == 1.2479
    # heavy tip mass: omega^2 -> k / (M + 33/140 m) with k = 3 EI / L^3 (Rayleigh)
    if mu == 1e4:
        assert got[0] ** 4 == pytest.approx(3 / (mu + 33 / 140), rel=1e-8)


CASES = [
    ("clamped", "free", 0.0, 0.0),
    ("free", "free", 0.0, 0.0),
    ("pinned", "free", 0.0, 0.0),
    ("sliding", "sliding", 0.0, 0.0),
    ("clamped", "free", 2.0, 0.3),
    ("clamped", "sliding", 5.0, 0.0),
    ("pinned", "pinned", 0.0, 0.0),
    ("free", "free", 1.5, 0.2),
]


@pytest.mark.parametrize("case", CASES, ids=lambda c: f"{c[0]}-{c[1]}-M{c[2]}-J{c[3]}")
def test_modes_are_mass_orthonormal_up_to_mode_100(case):
    left, right, tip_mass, tip_inertia = case
    L, m = 2.0, 3.0
    modes = beam_modes(100, L, m, left, right, tip_mass, tip_inertia)
    x, w = _quadrature(modes.beta_l.max())
    shapes = modes.shape(x * L)
    tip = modes.shape(np.array([L]))[:, 0]
    slope = modes.slope(np.array([L]))[:, 0]
    gram = m * L * (shapes * w) @ shapes.T + tip_mass * np.outer(tip, tip)
    gram += tip_inertia * np.outer(slope, slope)
    np.testing.assert_allclose(gram, np.eye(100), atol=1e-10)
    assert np.all(np.isfinite(shapes)) and np.max(np.abs(shapes)) < 10


def test_mode_shapes_satisfy_the_end_conditions():
    modes = beam_modes(50, 1.0, 1.0, "clamped", "pinned")
    zero, one = np.array([0.0]), np.array([1.0])
    scale = modes.beta_l**2
    assert np.max(np.abs(modes.shape(zero))) < 1e-12
    assert np.max(np.abs(modes.slope(zero)[:, 0] / modes.beta_l)) < 1e-12
    assert np.max(np.abs(modes.shape(one))) < 1e-12
    assert np.max(np.abs(modes.curvature(one)[:, 0] / scale)) < 1e-12


def test_cantilever_nodal_points():
    # Blevins Table 8-1: nodes of the cantilever at x/L = 0.783 (mode 2), 0.504 and 0.868 (mode 3)
    r = Beam(length=1, youngs_modulus=1, second_moment=1, mass_per_length=1).modes(count=3)
    assert r.nodal_points[0].size == 0
    np.testing.assert_allclose(r.nodal_points[1], [0.783], atol=5e-4)
    np.testing.assert_allclose(r.nodal_points[2], [0.504, 0.868], atol=5e-4)


@settings(max_examples=25, deadline=None)
@given(
    left=st.sampled_from(["clamped", "pinned", "free", "sliding"]),
    right=st.sampled_from(["clamped", "pinned", "free", "sliding"]),
    n=st.integers(1, 60),
)
def test_roots_solve_the_characteristic_equation(left, right, n):
    """Every root is a zero of the classical form of its characteristic equation."""
    b = beta_roots(n, left, right)[-1]
    c, s, ch, sh = math.cos(b), math.sin(b), 1.0, math.tanh(b)  # divided by cosh b
    forms = {
        frozenset({"clamped", "free"}): c + 1 / math.cosh(b),
        frozenset({"clamped"}): c - 1 / math.cosh(b),
        frozenset({"free"}): c - 1 / math.cosh(b),
        frozenset({"clamped", "pinned"}): s * ch - c * sh,
        frozenset({"free", "pinned"}): s * ch - c * sh,
        frozenset({"clamped", "sliding"}): s * ch + c * sh,
        frozenset({"free", "sliding"}): s * ch + c * sh,
        frozenset({"pinned"}): s,
        frozenset({"sliding"}): s,
        frozenset({"sliding", "pinned"}): c,
    }
    assert abs(forms[frozenset({left, right})]) < 1e-12


def test_timoshenko_closed_form_tends_to_euler_bernoulli():
    # slender steel bar, L/h = 1000: rotary inertia and shear change omega_1 by ~1e-6
    E, G, rho, b, h, L = 210e9, 80e9, 7850.0, 0.01, 0.01, 10.0
    A, Iz = b * h, b * h**3 / 12
    w = timoshenko_pinned_frequencies(3, L, E * Iz, 5 / 6 * G * A, rho * A, rho * Iz)
    eb = (np.arange(1, 4) * math.pi / L) ** 2 * math.sqrt(E * Iz / (rho * A))
    np.testing.assert_allclose(w, eb, rtol=2e-5)
    assert np.all(w < eb)


def test_timoshenko_closed_form_is_the_lower_root_of_the_2x2_determinant():
    # Han, Benaroya & Wei (1999), eq. 53: det [[rhoA w^2 - kGA k^2, kGA k], [kGA k, rhoI w^2 - EI k^2 - kGA]] = 0
    E, G, rho, b, h, L = 210e9, 80e9, 7850.0, 0.1, 0.1, 0.5
    A, Iz, kappa = b * h, b * h**3 / 12, 5 / 6
    w = timoshenko_pinned_frequencies(4, L, E * Iz, kappa * G * A, rho * A, rho * Iz)
    for n, wn in enumerate(w, start=1):
        k = n * math.pi / L
        K = np.array(
            [
                [kappa * G * A * k**2, -kappa * G * A * k],
                [-kappa * G * A * k, E * Iz * k**2 + kappa * G * A],
            ]
        )
        M = np.diag([rho * A, rho * Iz])
        lam = np.sort(np.linalg.eigvals(np.linalg.solve(M, K)).real)
        assert wn == pytest.approx(math.sqrt(lam[0]), rel=1e-12)


def test_beam_errors_name_the_key():
    base = {"length": 1, "youngs_modulus": 1, "second_moment": 1, "mass_per_length": 1}
    with pytest.raises(
        ModelError, match=r"^boundary: must be two of clamped, pinned, free, sliding"
    ):
        Beam(**base, boundary="clamped-fee")
    with pytest.raises(ModelError, match=r"^tip_mass: needs a free or sliding end at x = L"):
        Beam(**base, boundary="clamped-pinned", tip_mass=1)
    with pytest.raises(ModelError, match=r"^tip_inertia: needs a free or pinned end"):
        Beam(**base, boundary="clamped-sliding", tip_inertia=1)
    with pytest.raises(ModelError, match=r"^shear_modulus: is required"):
        Beam(**base, theory="timoshenko", area=1, shear_coefficient=0.8)
    with pytest.raises(
        ModelError, match=r"^shear_coefficient: is used only with theory = 'timoshenko'"
    ):
        Beam(**base, shear_coefficient=0.8)
    with pytest.raises(ModelError, match=r"^mass_per_length: is required \(or density and area\)"):
        Beam(length=1, youngs_modulus=1, second_moment=1)
    with pytest.raises(ModelError, match=r"^second_moment: must be positive"):
        Beam(**{**base, "second_moment": -1})
    with pytest.raises(ModelError, match=r"^length: is required \(or give segments\)"):
        Beam(**{k: v for k, v in base.items() if k != "length"})
