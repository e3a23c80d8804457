"""Modal analysis of mdof systems against closed forms and textbook cases.

References (each test names its own):
- equal-mass chains: w_j = 2 sqrt(k/m) sin(theta_j / 2), theta_j = (2j - 1) pi / (2n + 1)
  fixed-free (the issue's formula), j pi / (n + 1) fixed-fixed, (j - 1) pi / n free-free, with
  mode shapes sin(i theta_j) (fixed ends) and cos((i - 1/2) theta_j) (free-free), i = 1..n
  (Yueh, "Eigenvalues of several tridiagonal matrices", Appl. Math. E-Notes 5 (2005) 66-74);
- Rao, Mechanical Vibrations, 6th ed. (SI), chapter 5: example 5.1 (m1 = m2 = m, k1 = k2 = k3
  = k: w = sqrt(k/m), sqrt(3k/m)); example 5.3 (m1 = 10, m2 = 1, k1 = 30, k2 = 5: w^2 = 2.5, 6;
  X2/X1 = 2, -5); the torsional system J1 = J0, J2 = 2 J0, kt1 = kt2 = kt (w^2 = (5 -+ sqrt 17)
  kt / 4 J0: 0.4682 and 1.5102 sqrt(kt/J0)); section 5.6, the automobile (w = 5.8593,
  9.4341 rad/s; x/theta = -2.6461, 0.3061 m);
- Chopra, Dynamics of Structures, 4th ed., chapter 10: two-storey shear frame m1 = 2m, m2 = m,
  k1 = 2k, k2 = k: w1 = sqrt(k/2m), w2 = sqrt(2k/m), phi1 = (1/2, 1), phi2 = (-1, 1);
- two free masses joined by a spring: w = sqrt(k (m1 + m2) / (m1 m2)) and a rigid-body mode;
- complex modes: the roots of det(M s^2 + C s + K) = 0 (the characteristic polynomial), pole
  lambda giving |lambda| and -Re(lambda)/|lambda| (docs/model-reference.md);
- ill-conditioned two-mass models: the exact roots of their characteristic quadratic in
  60-digit arithmetic (mpmath), derived in ``two_mass_exact``.
"""

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import scipy.sparse as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from aerovib.cli import examples_dir
from aerovib.errors import AnalysisError, ModelError
from aerovib.mdof import (
    MDOF,
    complex_modes,
    mac,
    modal_analysis,
    modal_damping_ratios,
    principal_coordinates,
    undamped_modes,
)
from aerovib.model.loader import run
from aerovib.numerics import eigen


def chain_closed_form(n, ends, k=1.0, m=1.0, modes=None):
    j = np.arange(1, (modes or n) + 1)
    i = np.arange(1, n + 1)[:, None]
    if ends == "fixed-free":
        theta = (2 * j - 1) * np.pi / (2 * n + 1)
        shapes = np.sin(i * theta)
    elif ends == "fixed-fixed":
        theta = j * np.pi / (n + 1)
        shapes = np.sin(i * theta)
    else:
        theta = (j - 1) * np.pi / n
        shapes = np.cos((i - 0.5) * theta)
    return 2 * np.sqrt(k / m) * np.sin(theta / 2), shapes  # shapes: one column per mode


@pytest.mark.parametrize("ends", ["fixed-free", "fixed-fixed", "free-free"])
def test_equal_mass_chains(ends):
    n, k, m = 12, 250.0, 2.5
    s = MDOF(chain={"count": n, "mass": m, "stiffness": k, "ends": ends})
    r = modal_analysis(s)
    w, shapes = chain_closed_form(n, ends, k, m)
    assert r.natural_frequencies_rad_s == pytest.approx(w, rel=1e-10, abs=1e-12)
    assert np.diagonal(mac(r.mode_shapes, shapes)) == pytest.approx(np.ones(n), abs=1e-10)
    assert r.rigid_body_modes == (1 if ends == "free-free" else 0)
    assert r.orthogonality_error < 1e-12


@pytest.mark.parametrize("ends", ["fixed-free", "fixed-fixed", "free-free"])
def test_big_sparse_chain_lowest_modes(ends):
    n = 30_000
    s = MDOF(chain={"count": n, "mass": 1.0, "stiffness": 1.0e4, "ends": ends})
    r = modal_analysis(s, count=5)
    w, shapes = chain_closed_form(n, ends, 1.0e4, 1.0, modes=5)
    assert r.method == "shift-invert" and r.mode_count == 5
    start = 1 if ends == "free-free" else 0
    assert r.natural_frequencies_rad_s[start:] == pytest.approx(w[start:5], rel=1e-6)
    assert np.diagonal(mac(r.mode_shapes, shapes[:, :5])) == pytest.approx(np.ones(5), abs=1e-8)
    assert np.all(r.residuals < 1e-5)


def test_rao_example_5_1_fixed_fixed_two_masses():
    m, k = 3.0, 1200.0
    s = MDOF(
        masses=[m, m],
        springs=[
            {"between": ["ground", 0], "stiffness": k},
            {"between": [0, 1], "stiffness": k},
            {"between": [1, "ground"], "stiffness": k},
        ],
    )
    r = modal_analysis(s)
    assert r.natural_frequencies_rad_s == pytest.approx(
        [math.sqrt(k / m), math.sqrt(3 * k / m)], rel=1e-12
    )
    assert r.mode_shapes[1, 0] / r.mode_shapes[0, 0] == pytest.approx(1.0, rel=1e-12)
    assert r.mode_shapes[1, 1] / r.mode_shapes[0, 1] == pytest.approx(-1.0, rel=1e-12)


def test_rao_example_5_3():
    s = MDOF(
        masses=[10, 1],
        springs=[
            {"between": [0, "ground"], "stiffness": 30},
            {"between": [0, 1], "stiffness": 5},
        ],
    )
    r = modal_analysis(s)
    assert r.natural_frequencies_rad_s**2 == pytest.approx([2.5, 6.0], rel=1e-12)
    ratio = r.mode_shapes[1] / r.mode_shapes[0]
    assert ratio == pytest.approx([2.0, -5.0], rel=1e-12)
    # mass-normalized: phi^T M phi = 1, so X1 = 1 / sqrt(10 + 1 * r^2)
    assert abs(r.mode_shapes[0, 0]) == pytest.approx(1 / math.sqrt(10 + 4), rel=1e-12)
    # modal mass of the shape scaled to a largest entry of 1: mode 1 is (1/2, 1) -> 10/4 + 1
    # mode 2 is (1, -5), scaled (-1/5, 1) -> 10/25 + 1
    assert r.modal_masses == pytest.approx([3.5, 1.4], rel=1e-12)
    assert r.modal_stiffnesses == pytest.approx([2.5 * 3.5, 6 * 1.4], rel=1e-12)


def test_rao_torsional_system():
    J0, kt = 0.2, 500.0
    s = MDOF(
        masses=[J0, 2 * J0],
        springs=[
            {"between": ["ground", 0], "stiffness": f"{kt} N*m/rad"},
            {"between": [0, 1], "stiffness": kt},
        ],
    )
    w = s.properties().natural_frequencies_rad_s
    exact = np.sqrt((5 + np.array([-1, 1]) * math.sqrt(17)) * kt / (4 * J0))
    assert w == pytest.approx(exact, rel=1e-12)
    assert w / math.sqrt(kt / J0) == pytest.approx([0.4682, 1.5102], abs=5e-5)  # Rao's 4 digits


def test_rao_automobile_bounce_and_pitch():
    r = run(examples_dir() / "two_dof_car.toml")
    modes = r.analyses[0].result
    assert modes.natural_frequencies_rad_s == pytest.approx([5.8593, 9.4341], abs=5e-5)
    ratio = modes.mode_shapes[0] / modes.mode_shapes[1]  # x / theta [m], per mode
    assert ratio == pytest.approx([-2.6461, 0.3061], abs=5e-5)
    assert r.properties.static_coupling and not r.properties.dynamic_coupling


def test_chopra_two_storey_building_example():
    r = run(examples_dir() / "two_storey_building.toml")
    modes = r.analyses[0].result
    m, k = 10e3, 20e6
    assert modes.natural_frequencies_rad_s == pytest.approx(
        [math.sqrt(k / (2 * m)), math.sqrt(2 * k / m)], rel=1e-12
    )
    ratio = modes.mode_shapes[0] / modes.mode_shapes[1]
    assert ratio == pytest.approx([0.5, -1.0], rel=1e-12)
    # Rayleigh damping fitted to 5 % at (rounded) w1, w2
    assert modes.damping_ratios == pytest.approx([0.05, 0.05], rel=1e-5)
    assert modes.damping_kind == "rayleigh"


def test_large_chain_example_from_matrix_market():
    r = run(examples_dir() / "large_chain_mtx.toml")
    modes = r.analyses[0].result
    w, _ = chain_closed_form(20_000, "fixed-free", 1e6, 1.0, modes=10)
    assert modes.method == "shift-invert" and modes.dof == 20_000
    assert modes.natural_frequencies_rad_s == pytest.approx(w[:10], rel=1e-7)
    assert modes.natural_frequencies_rad_s[0] == pytest.approx(0.0785379, rel=1e-6)


def test_free_free_two_masses_have_a_rigid_body_mode():
    m1, m2, k = 2.0, 3.0, 600.0
    s = MDOF(masses=[m1, m2], springs=[{"between": [0, 1], "stiffness": k}])
    r = modal_analysis(s)
    assert r.rigid_body_modes == 1
    assert r.natural_frequencies_rad_s[0] == 0.0
    assert r.natural_frequencies_rad_s[1] == pytest.approx(
        math.sqrt(k * (m1 + m2) / (m1 * m2)), rel=1e-12
    )
    assert r.mode_shapes[:, 0] == pytest.approx(np.full(2, 1 / math.sqrt(m1 + m2)), rel=1e-12)
    assert r.residuals[0] < 1e-14
    assert json.loads(json.dumps(r.to_dict()))["natural_frequencies_rad_s"][0] == 0.0


def test_two_rigid_body_modes_of_a_torsional_drive():
    # two shafts with free ends, uncoupled: each a free-free rotor pair (two zero frequencies)
    s = MDOF(
        masses=[1, 1, 2, 2],
        springs=[
            {"between": [0, 1], "stiffness": 10},
            {"between": [2, 3], "stiffness": 10},
        ],
    )
    r = modal_analysis(s)
    assert r.rigid_body_modes == 2
    assert r.natural_frequencies_rad_s == pytest.approx([0, 0, math.sqrt(10), math.sqrt(20)])
    assert r.orthogonality_error < 1e-12


def test_repeated_frequencies_give_an_orthonormal_basis():
    # three equal masses on ground springs k, each pair joined by c (a symmetric triangle):
    # w^2 = k/m once (all in phase) and (k + 3c)/m twice
    m, k, c = 2.0, 100.0, 40.0
    springs = [{"between": [i, "ground"], "stiffness": k} for i in range(3)]
    springs += [{"between": [i, j], "stiffness": c} for i, j in ((0, 1), (1, 2), (2, 0))]
    s = MDOF(masses=[m] * 3, springs=springs)
    r = modal_analysis(s)
    assert r.natural_frequencies_rad_s**2 == pytest.approx(
        [k / m, (k + 3 * c) / m, (k + 3 * c) / m]
    )
    phi = r.mode_shapes
    assert phi.T @ s.M @ phi == pytest.approx(np.eye(3), abs=1e-13)
    assert r.orthogonality_error < 1e-13


def test_proportional_damping_in_a_repeated_frequency_is_diagonalized():
    # uncoupled equal oscillators: w = 2 (twice); C = diag(0.2, 0.6) commutes (classical), so
    # the basis of the double frequency must be the one that diagonalizes C
    s = MDOF(
        masses=[1, 1],
        springs=[
            {"between": [0, "ground"], "stiffness": 4},
            {"between": [1, "ground"], "stiffness": 4},
        ],
        dampers=[
            {"between": [0, "ground"], "damping": 0.2},
            {"between": [1, "ground"], "damping": 0.6},
        ],
    )
    assert s.damping_kind == "proportional"
    r = modal_analysis(s)
    assert sorted(r.damping_ratios) == pytest.approx([0.05, 0.15], rel=1e-12)  # c / (2 m w)


def test_proportional_matrix_gives_the_same_ratios_as_the_rayleigh_route():
    alpha, beta = 0.3, 0.002
    base = {
        "masses": [2, 1, 1],
        "springs": [
            {"between": [0, "ground"], "stiffness": 300},
            {"between": [0, 1], "stiffness": 200},
            {"between": [1, 2], "stiffness": 100},
        ],
    }
    rayleigh = MDOF(**base, damping={"rayleigh": {"alpha": alpha, "beta": beta}})
    matrix = MDOF(**base, damping_matrix=rayleigh.C)
    assert matrix.damping_kind == "proportional" and rayleigh.damping_kind == "rayleigh"
    a, b = modal_analysis(rayleigh), modal_analysis(matrix)
    w = a.natural_frequencies_rad_s
    assert a.damping_ratios == pytest.approx(alpha / (2 * w) + beta * w / 2, rel=1e-12)
    assert b.damping_ratios == pytest.approx(a.damping_ratios, rel=1e-10)
    # and the complex modes of either agree: |lambda| = w, -Re/|lambda| = zeta
    c = complex_modes(matrix)
    assert c.natural_frequencies_rad_s == pytest.approx(w, rel=1e-10)
    assert c.damping_ratios == pytest.approx(a.damping_ratios, rel=1e-8)
    assert a.damped_frequencies_rad_s == pytest.approx(c.damped_frequencies_rad_s, rel=1e-8)


def test_modal_damping_list():
    s = MDOF(chain={"count": 4, "mass": 1, "stiffness": 10}, damping={"modal": [0.01, 0.02]})
    r = modal_analysis(s)
    assert r.damping_ratios == pytest.approx([0.01, 0.02, 0, 0], abs=1e-13)  # higher undamped


def test_complex_modes_of_a_non_proportional_system_are_the_polynomial_roots():
    m1, m2, k1, k2, c1, c2 = 2.0, 1.0, 300.0, 100.0, 4.0, 0.5
    s = MDOF(
        masses=[m1, m2],
        springs=[
            {"between": [0, "ground"], "stiffness": k1},
            {"between": [0, 1], "stiffness": k2},
        ],
        dampers=[
            {"between": [0, "ground"], "damping": c1},
            {"between": [0, 1], "damping": c2},
        ],
    )
    assert s.damping_kind == "general"
    # det(M s^2 + C s + K) = (m1 s^2 + (c1 + c2) s + k1 + k2)(m2 s^2 + c2 s + k2) - (c2 s + k2)^2
    P = np.polynomial.Polynomial
    poly = P([k1 + k2, c1 + c2, m1]) * P([k2, c2, m2]) - P([k2, c2]) ** 2
    roots = poly.roots()
    upper = np.sort_complex(roots[roots.imag > 0])
    c = complex_modes(s)
    assert len(c.poles) == 2
    order = np.argsort(np.abs(upper))
    assert c.poles == pytest.approx(upper[order], rel=1e-10)
    assert c.natural_frequencies_rad_s == pytest.approx(np.abs(upper[order]), rel=1e-10)
    assert c.damping_ratios == pytest.approx(-upper[order].real / np.abs(upper[order]), rel=1e-10)
    # each shape solves (M s^2 + C s + K) x = 0
    for lam, x in zip(c.poles, c.mode_shapes.T, strict=True):
        D = s.M * lam**2 + s.C * lam + s.K
        assert np.linalg.norm(D @ x) < 1e-10 * np.linalg.norm(D)
    r = modal_analysis(s)
    assert modal_damping_ratios(s, undamped_modes(s)) is None
    assert r.damping_ratios == pytest.approx(c.damping_ratios) and r.poles is not None


def test_overdamped_mode_gives_real_poles():
    s = MDOF(masses=[1.0], stiffness_matrix=[[1.0]], damping_matrix=[[3.0]])  # zeta = 1.5
    c = complex_modes(s)
    exact = np.sort(np.roots([1.0, 3.0, 1.0]))[::-1]  # the slow root first
    assert c.poles.real == pytest.approx(exact, rel=1e-12) and np.all(c.poles.imag == 0)
    assert c.damping_ratios == pytest.approx([1.0, 1.0])


def test_sparse_complex_modes_agree_with_dense(monkeypatch):
    monkeypatch.setattr(eigen, "DENSE_SIZE", 50)  # a small model through the sparse route
    n = 120
    base = MDOF(chain={"count": n, "mass": 1.0, "stiffness": 100.0})
    tip = sp.csr_matrix(([0.5], ([n - 1], [n - 1])), shape=(n, n))
    s = MDOF(mass_matrix=base.M, stiffness_matrix=base.K, damping_matrix=tip)
    dense = MDOF(
        mass_matrix=base.M.toarray(),
        stiffness_matrix=base.K.toarray(),
        damping_matrix=tip.toarray(),
    )
    a = complex_modes(s, count=4)
    b = complex_modes(dense)
    assert a.poles == pytest.approx(b.poles[:4], rel=1e-8)
    assert np.diagonal(mac(a.mode_shapes, b.mode_shapes[:, :4])) == pytest.approx(
        np.ones(4), abs=1e-8
    )


def test_sparse_proportional_complex_modes_from_the_undamped_modes(monkeypatch):
    monkeypatch.setattr(eigen, "DENSE_SIZE", 50)
    n = 120
    chain = {"count": n, "mass": 1.0, "stiffness": 1e4}
    w1 = 2 * 100 * math.sin(math.pi / (2 * (2 * n + 1)))
    damping = {"rayleigh": {"alpha": 3 * w1, "beta": 1e-3}}  # mode 1 overdamped (zeta ~ 1.5)
    s = MDOF(chain=chain, damping=damping)
    dense = MDOF(
        mass_matrix=s.M.toarray(),
        stiffness_matrix=s.K.toarray(),
        damping=damping,
    )
    a, b = complex_modes(s, count=5), complex_modes(dense)
    assert np.count_nonzero(a.poles.imag == 0) == 2  # the overdamped mode's two real poles
    assert a.poles == pytest.approx(b.poles[:5], rel=1e-9)
    assert a.damping_ratios == pytest.approx(b.damping_ratios[:5], rel=1e-9)


def test_principal_coordinates_diagonalize_m_and_k():
    s = MDOF(
        mass_matrix=[[2, 0.5], [0.5, 1]],
        stiffness_matrix=[[3, -1], [-1, 1]],
        damping_matrix=[[0.3, -0.1], [-0.1, 0.1]],
    )
    p = principal_coordinates(s)
    w2 = undamped_modes(s).eigenvalues
    assert p.mass_matrix == pytest.approx(np.eye(2), abs=1e-13)
    assert p.stiffness_matrix == pytest.approx(np.diag(w2), abs=1e-13)
    x = np.array([0.3, -0.7])
    assert p.to_physical(p.to_principal(x, s.M)) == pytest.approx(x, rel=1e-12)
    assert s.principal_coordinates().natural_frequencies_rad_s == pytest.approx(np.sqrt(w2))


def test_count_and_near():
    s = MDOF(chain={"count": 50, "mass": 1, "stiffness": 1})
    w, _ = chain_closed_form(50, "fixed-free")
    assert modal_analysis(s, count=3).natural_frequencies_rad_s == pytest.approx(w[:3], rel=1e-12)
    near = modal_analysis(s, count=2, near=f"{w[20] / (2 * math.pi)} Hz")
    nearest = np.sort(np.argsort(np.abs(w**2 - w[20] ** 2))[:2])  # nearest in w^2
    assert near.natural_frequencies_rad_s == pytest.approx(w[nearest], rel=1e-10)
    with pytest.raises(ModelError, match=r"^count: must be between 1 and 50 \(got 51\)$"):
        modal_analysis(s, count=51)
    with pytest.raises(ModelError, match=r"^count: must be at least 1"):
        modal_analysis(s, count=0)


def test_result_keys_json_and_summary():
    s = MDOF(chain={"count": 3, "mass": 1, "stiffness": 1, "damping": 0.1})
    r = s.modes()
    d = json.loads(json.dumps(r.to_dict()))
    for key in (
        "natural_frequencies_rad_s",
        "natural_frequencies_hz",
        "mode_shapes",
        "damping_ratios",
        "modal_masses",
        "orthogonality_error",
    ):
        assert key in d
    assert np.array(d["mode_shapes"]).shape == (3, 3)
    rows = dict((k, v) for k, v, _ in r.summary())
    assert rows["mode 1"].startswith(f"{r.natural_frequencies_rad_s[0]:.6g} rad/s")
    assert "poles" not in rows  # absent values are left out


def test_plots_return_axes():
    s = MDOF(chain={"count": 6, "mass": 1, "stiffness": 1})
    r = modal_analysis(s)
    ax = r.plot()
    assert len(ax.lines) == 7  # six modes and the zero line
    other = modal_analysis(MDOF(chain={"count": 6, "mass": 1.1, "stiffness": 1}))
    ax = r.plot_mac(other)
    assert ax.images[0].get_array().shape == (6, 6)
    # M-orthonormal modes against themselves: the diagonal printed, the zeros left blank
    assert [t.get_text() for t in r.plot_mac().texts] == ["1.00"] * 6
    assert set(r.figures()) == {"mode_shapes", "mac"}
    assert s.properties().plot() is not None


def test_big_mode_shapes_are_drawn_through_2000_points():
    r = modal_analysis(MDOF(chain={"count": 50_000, "mass": 1, "stiffness": 1}), count=3)
    ax = r.plot()
    assert all(len(line.get_xdata()) <= 2000 for line in ax.lines)
    assert "envelope of all 50000" in ax.get_xlabel()


def test_the_mode_shape_envelope_keeps_every_column_span():
    """A spike at one DOF of 100,000 (which an evenly spaced sample would miss) is drawn, and
    each column's min and max are those of the whole row."""
    from aerovib.mdof.mode_shape_plots import _envelope

    rng = np.random.default_rng(3)
    rows = rng.standard_normal((2, 100_003))
    rows[1, 54_321] = 40.0
    for row, (x, y) in zip(rows, _envelope(rows, 999), strict=True):
        assert len(x) <= 2000 and x[0] == 0 and x[-1] == 100_002
        assert np.all(np.diff(x) > 0) and np.array_equal(y, row[x])
        assert y.max() == row.max() and y.min() == row.min()
        width = -(-row.size // 999)
        for c in (0, 543, (row.size - 1) // width):
            part = row[c * width : (c + 1) * width]
            kept = y[(x >= c * width) & (x < (c + 1) * width)]
            assert kept.max() == part.max() and kept.min() == part.min()
    assert 54_321 in _envelope(rows, 999)[1][0]


def test_mac_of_scaled_and_complex_shapes():
    a = np.array([[1.0, 2.0, 3.0], [3.0, 0.0, -1.0]]).T  # two modes, one per column
    assert mac(a, -2.5 * a) == pytest.approx(np.eye(2), abs=1e-15)
    z = a[:, 0] * np.exp(0.7j)
    assert mac(z, a[:, 0]) == pytest.approx(np.ones((1, 1)))


@st.composite
def systems(draw):
    n = draw(st.integers(1, 7))
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    A = rng.standard_normal((n, n))
    B = rng.standard_normal((n, n))
    return A @ A.T + n * np.eye(n), B @ B.T + 0.1 * np.eye(n)


@settings(max_examples=50, deadline=None)
@given(systems())
def test_orthogonality_on_random_spd_pairs(pair):
    M, K = pair
    r = modal_analysis(MDOF(mass_matrix=M, stiffness_matrix=K))
    phi = r.mode_shapes
    w2 = r.natural_frequencies_rad_s**2
    assert r.orthogonality_error < 1e-10
    assert phi.T @ M @ phi == pytest.approx(np.eye(len(M)), abs=1e-10)
    assert phi.T @ K @ phi == pytest.approx(np.diag(w2), abs=1e-10 * w2.max())
    assert np.all(r.residuals < 1e-8)


@pytest.mark.slow
def test_million_dof_chain_from_python_and_the_cli(tmp_path):
    n = 1_000_000
    w, _ = chain_closed_form(n, "fixed-free", modes=10)
    s = MDOF(chain={"count": n, "mass": "1 kg", "stiffness": "1 N/m"})
    assert s.K.nnz == 3 * n - 2  # memory linear in the DOFs
    # the modes are solved once, through the command line (the same modal_analysis)
    model = tmp_path / "chain.toml"
    model.write_text(
        '[model]\ntitle = "1e6 chain"\n[system]\nkind = "mdof"\n'
        f'chain = {{ count = {n}, mass = "1 kg", stiffness = "1 N/m" }}\n'
        '[[analysis]]\nkind = "modes"\n',
        encoding="utf-8",
    )
    done = subprocess.run(
        [sys.executable, "-m", "aerovib", "run", str(model), "--json"],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        timeout=120,
        check=False,
    )
    assert done.returncode == 0, done.stderr
    out = json.loads(done.stdout)["analyses"][0]["results"]
    assert out["mode_count"] == 10 and out["method"] == "shift-invert" and out["dof"] == n
    assert out["natural_frequencies_rad_s"] == pytest.approx(
        w[:10], rel=1e-11
    )  # Rayleigh-Ritz refined
    # --json names the arrays file by its path, as the output folder was given (out/<stem>/)
    npz = Path(out["mode_shapes"]["npz"])
    assert npz.name == "arrays.npz" and out["mode_shapes"]["shape"] == [10, n]
    assert (tmp_path / npz).is_file()
    assert len(out["residuals"]) == 10 and max(out["residuals"]) < 1e-3  # ~ eps w_max^2 / w^2


# -- ill-conditioned models (issue 22, item 10) -----------------------------------------------


def two_mass_exact(m1: float, m2: float, kg: float, kc: float) -> tuple[float, float]:
    """lambda_1, lambda_2 of masses m1, m2, a spring kg from mass 1 to ground, kc between them.

    det(K - lambda M) = m1 m2 lambda^2 - ((kg + kc) m2 + kc m1) lambda + kg kc = 0 (the
    characteristic quadratic), solved in 60-digit arithmetic, the small root as the product
    of the roots over the large one (no cancellation).
    """
    mp = pytest.importorskip("mpmath").mp
    mp.dps = 60
    a = mp.mpf(m1) * mp.mpf(m2)
    b = (mp.mpf(kg) + mp.mpf(kc)) * mp.mpf(m2) + mp.mpf(kc) * mp.mpf(m1)
    c = mp.mpf(kg) * mp.mpf(kc)
    big = (b + mp.sqrt(b * b - 4 * a * c)) / (2 * a)
    return float(c / (a * big)), float(big)


def two_masses(m1: float, m2: float, kg: float, kc: float) -> MDOF:
    return MDOF(
        masses=[m1, m2],
        springs=[
            {"between": [0, "ground"], "stiffness": kg},
            {"between": [0, 1], "stiffness": kc},
        ],
    )


@pytest.mark.parametrize(
    ("m1", "m2", "kg", "kc"),
    [
        (1.0, 1.0, 1.0, 1e16),  # K = [[1 + 1e16, ...]] is singular in float64
        (1.0, 1.0, 1.0, 1e12),  # K's Cholesky loses 12 digits: 6e-5 before
        (1.0, 1e-300, 1.0, 1.0),  # w2 = 1e150
        (1.0, 1e300, 1.0, 1.0),  # w1 = sqrt(1 / 2e300): slow, not rigid
        (1.0, 1.0, 1.0, 1.0),
        (3.0, 1e-8, 1e9, 2e-3),
    ],
)
def test_stiff_and_graded_two_mass_models_keep_every_frequency(m1, m2, kg, kc):
    # derivation: a huge coupling makes the masses move together, lambda_1 -> kg / (m1 + m2);
    # exact roots of the characteristic quadratic (two_mass_exact)
    exact = two_mass_exact(m1, m2, kg, kc)
    r = modal_analysis(two_masses(m1, m2, kg, kc))
    assert r.rigid_body_modes == 0  # never invented
    assert r.natural_frequencies_rad_s**2 == pytest.approx(exact, rel=1e-13)
    if kc >= 1e12:  # the ill-conditioned ones take the strain factor
        assert r.method == "strain-factor"
        assert np.all(r.residuals < 1e-14)  # componentwise backward error: about eps


def test_huge_coupling_tends_to_the_two_masses_on_the_ground_spring():
    w1 = modal_analysis(two_masses(1.0, 1.0, 1.0, 1e16)).natural_frequencies_rad_s[0]
    assert w1 == pytest.approx(math.sqrt(0.5), rel=2e-15)  # exact: sqrt(0.5) (1 - 2.5e-17)


def test_strain_factor_rigid_body_modes_come_from_the_spring_graph():
    # two free masses joined by a spring and a third with no spring at all: two rigid-body
    # modes; the elastic one w^2 = k (m1 + m2) / (m1 m2) (two masses and a spring)
    s = MDOF(masses=[1.0, 2.0, 3.0], springs=[{"between": [0, 1], "stiffness": 4.0}])
    r = modal_analysis(s)
    assert r.rigid_body_modes == 2
    assert np.all(r.natural_frequencies_rad_s[:2] == 0.0)
    assert r.natural_frequencies_rad_s[2] ** 2 == pytest.approx(4.0 * 3.0 / 2.0, rel=1e-14)
    K = s.K
    assert np.linalg.norm(K @ r.mode_shapes[:, :2]) < 1e-14  # the rigid shapes have no strain
    # a tiny elastic frequency beside a rigid mode stays elastic: m2 = 1e300
    heavy = MDOF(
        masses=[1.0, 1e300, 1.0],
        springs=[{"between": [0, 1], "stiffness": 1.0}, {"between": [1, 2], "stiffness": 1.0}],
    )
    r = modal_analysis(heavy)
    assert r.rigid_body_modes == 1
    # the free-free three-mass chain's lowest elastic mode: the outer masses swing against
    # each other with the heavy one still, w^2 = k / m (Rao section 5.7 type: symmetric
    # chain m, M, m, modes w^2 = 0, k/m, k/m + 2k/M)
    assert r.natural_frequencies_rad_s[1] ** 2 == pytest.approx(1.0, rel=1e-14)
    assert r.natural_frequencies_rad_s[2] ** 2 == pytest.approx(1.0 + 2e-300, rel=1e-14)


def test_strain_factor_with_a_full_mass_matrix_matches_60_digit_arithmetic():
    # M not diagonal: A = B S L^-T. A coupling of 1e14 makes K's assembly lose 14 digits; the
    # reference is L^-1 K L^-T (M = L L^T) in 60-digit arithmetic, K exact from the springs
    mp = pytest.importorskip("mpmath").mp
    mp.dps = 60
    M = [[2.0, 0.5, 0.0], [0.5, 3.0, 0.2], [0.0, 0.2, 1.0]]
    k = [5.0, 1e14, 7.0]  # 0 to ground, 0-1, 1-2
    springs = [
        {"between": [0, "ground"], "stiffness": k[0]},
        {"between": [0, 1], "stiffness": k[1]},
        {"between": [1, 2], "stiffness": k[2]},
    ]
    r = modal_analysis(MDOF(mass_matrix=M, springs=springs))
    assert r.method == "strain-factor"
    K = mp.matrix([[k[0] + k[1], -k[1], 0], [-k[1], k[1] + k[2], -k[2]], [0, -k[2], k[2]]])
    L = mp.cholesky(mp.matrix(M))
    A = mp.inverse(L) * K * mp.inverse(L).T
    reference = sorted(float(x) for x in mp.eigsy(A, eigvals_only=True))
    assert r.natural_frequencies_rad_s**2 == pytest.approx(reference, rel=1e-12)
    assert r.orthogonality_error < 1e-13


def test_eigenvalues_outside_float64_are_refused_with_one_line():
    # k = 1e-300 on m = 1e300: lambda = 1e-600 is not a float64; never a rigid-body mode
    s = MDOF(masses=[1e300], springs=[{"between": [0, "ground"], "stiffness": 1e-300}])
    with pytest.raises(AnalysisError, match="outside float64's range") as info:
        modal_analysis(s)
    assert "\n" not in str(info.value)


def test_heavy_mass_on_a_stiffness_matrix_is_elastic():
    # the same pencil as (1, 1e300, 1, 1) above from its matrix: K positive definite, so the
    # tiny lambda_1 = 5e-301 is not taken for a rigid-body mode
    exact = two_mass_exact(1.0, 1e300, 1.0, 1.0)
    r = modal_analysis(MDOF(masses=[1.0, 1e300], stiffness_matrix=[[2.0, -1.0], [-1.0, 1.0]]))
    assert r.rigid_body_modes == 0
    assert r.natural_frequencies_rad_s**2 == pytest.approx(exact, rel=1e-12)


def test_a_pencil_float64_cannot_resolve_is_refused_with_its_condition_number(monkeypatch):
    # a long grounded chain of soft and stiff springs has a scaled condition of order n; with
    # the accuracy asked beyond what that allows, the model is refused, never answered wrongly
    springs = [{"between": [0, "ground"], "stiffness": 1.0}]
    springs += [{"between": [i, i + 1], "stiffness": 10.0 ** (i % 5)} for i in range(49)]
    s = MDOF(masses=[1.0] * 50, springs=springs)
    condition = s.pencil.solve().condition
    assert 1 < condition < 1e6
    monkeypatch.setattr(eigen, "RESOLVABLE", 2 * 50 * np.finfo(float).eps * condition / 2)
    fresh = MDOF(masses=[1.0] * 50, springs=springs)
    with pytest.raises(AnalysisError, match=r"condition number \d") as info:
        modal_analysis(fresh)
    assert "\n" not in str(info.value)


def test_stiff_joint_example():
    # examples/stiff_joint_modes.toml: the roots of its characteristic quadratic (two_mass_exact)
    r = run(examples_dir() / "stiff_joint_modes.toml").analyses[0].result
    exact = two_mass_exact(50.0, 30.0, 2e4, 2e15)
    assert exact[0] == pytest.approx(249.999999999648, rel=1e-14)
    assert r.method == "strain-factor" and r.rigid_body_modes == 0
    assert r.natural_frequencies_rad_s**2 == pytest.approx(exact, rel=1e-13)
