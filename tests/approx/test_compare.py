"""All approximate methods on one system bracket the exact fundamental.

Reference: Rao, Mechanical Vibrations, 6th ed., chapter 7 (Dunkerley's lower bound,
Rayleigh's upper bound, matrix iteration); the three equal masses and springs have
omega_1 = 2 sin(pi/14) sqrt(k/m), Dunkerley 1/sqrt(6), Rayleigh (static shape) sqrt(1/5).
"""

import json
import math

import numpy as np
import pytest

from aerovib import loads, run
from aerovib.approx import compare_methods
from aerovib.continuous import Beam
from aerovib.mdof import MDOF


def test_three_masses_closed_forms():
    s = MDOF(masses=[1, 1, 1], stiffness_matrix=[[2, -1, 0], [-1, 2, -1], [0, -1, 1]])
    r = compare_methods(s, terms=2)
    exact = 2 * math.sin(math.pi / 14)
    assert r.methods == ["dunkerley", "rayleigh", "rayleigh_ritz", "matrix_iteration"]
    w = r.natural_frequency_rad_s
    assert w[0] == pytest.approx(1 / math.sqrt(6), rel=1e-12)
    assert w[1] == pytest.approx(math.sqrt(1 / 5), rel=1e-12)
    assert w[3] == pytest.approx(exact, rel=1e-12)
    assert w[0] < exact < w[2] < w[1]  # Ritz on (K^-1 M 1, ...) improves on Rayleigh
    assert r.bound == ["lower", "upper", "upper", None]
    assert r.exact_natural_frequency_rad_s == pytest.approx(exact, rel=1e-12)
    # round-off of w / exact - 1: 2.8e-16 seen
    np.testing.assert_allclose(r.relative_error, w / exact - 1, rtol=1e-9, atol=1e-14)


def test_beam_with_masses_and_a_free_beam():
    beam = Beam(
        length=2,
        youngs_modulus=70e9,
        second_moment=4e-7,
        mass_per_length=5,
        point_masses=[{"position": 1, "mass": 10}, {"position": 2, "mass": 10}],
    )
    r = compare_methods(beam)
    low, high, ritz, iteration = r.natural_frequency_rad_s
    exact = r.exact_natural_frequency_rad_s
    assert low < exact < ritz < high
    assert iteration == pytest.approx(exact, rel=1e-6)  # 20 elements against converged ones
    r.plot()
    free = Beam(
        length=1, youngs_modulus=1, second_moment=1, mass_per_length=1, boundary="free-free"
    )
    r = compare_methods(free)
    data = json.loads(json.dumps(r.to_dict()))
    assert data["natural_frequency_rad_s"][0] is None and data["bound"][0] is None
    assert r.notes[0].startswith("not applicable: dunkerley needs a supported system")
    assert r.natural_frequency_rad_s[2] > r.exact_natural_frequency_rad_s  # Ritz still works
    assert [row[0] for row in r.summary()][-1] == "exact"
    r.plot()


def test_from_a_model_file():
    text = """
    [system]
    kind = "rod"
    length = 1
    youngs_modulus = 1
    density = 1
    area = 1
    tip_mass = 1
    [[analysis]]
    kind = "compare_methods"
    terms = 3
    """
    r = run(loads(text)).analyses[0].result
    low, high, ritz, _ = r.natural_frequency_rad_s
    assert low < r.exact_natural_frequency_rad_s < ritz <= high
