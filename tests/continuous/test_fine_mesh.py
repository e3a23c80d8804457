"""Very fine meshes: the solver keeps shift 0 on a definite K, and check refuses a mesh that
float64 cannot resolve.

Reference: the Euler-Bernoulli cantilever, beta_n L = 1.8751, 4.6941, 7.8548, ... (Blevins,
*Formulas for Natural Frequency and Mode Shape*, 1979, table 8-1), omega_n = (beta_n L)^2
with EI = m = L = 1. A Hermite mesh of N elements has lambda_max / lambda_1 of order N^4
(Strang & Fix, *An Analysis of the Finite Element Method*, 1973, section 6.3).
"""

import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from aerovib.continuous import Beam, beta_roots
from aerovib.errors import ModelError
from aerovib.numerics.eigen import Pencil

UNIT = {"length": 1.0, "youngs_modulus": 1.0, "second_moment": 1.0, "mass_per_length": 1.0}

MODEL = """\
[model]
title = "A cantilever on a very fine mesh"

[system]
kind = "beam"
length = 1
boundary = "clamped-free"
youngs_modulus = 1
second_moment = 1
mass_per_length = 1

[[analysis]]
kind = "modes"
count = 5
method = "fem"
elements = 20000
"""


def test_a_definite_stiff_mesh_keeps_shift_zero():
    # the 20,000-element cantilever's smallest pivot is about 1e-13 of its diagonal entry,
    # below the zero-pivot tolerance: without the mesh's word that K is definite, the
    # solver took K for singular and shifted by -1e-10 s = -6.7e9, crowding every low mode
    # at mu ~ 1/6.7e9, and the Lanczos iteration ran for minutes
    model = Beam(**UNIT).fe_model(20000)
    assert model.rigid_body_modes == 0
    assert Pencil(model.stiffness, model.mass).shift() < 0
    assert Pencil(model.stiffness, model.mass, rigid_body_modes=0).shift() == 0.0
    lam, _, roundoff, rigid = model.solve(5)
    assert rigid == 0
    error = np.abs(np.sqrt(lam) / beta_roots(5) ** 2 - 1)
    # the mesh's own error (h^4) is below 1e-12 here: what is left is round-off, within
    # the first-order bound that solve reports (relative on lambda, so half on omega)
    assert np.all(error <= roundoff / 2)


def test_a_mesh_too_fine_for_float64_is_refused():
    beam = Beam(**UNIT)
    with pytest.raises(ModelError) as caught:
        beam.modes(count=5, method="fem", elements=20000)
    (problem,) = caught.value.problems
    assert problem.key == "elements"
    assert "too fine for double precision" in problem.message
    # kappa = s / lambda_1: s = max K_ii / M_ii = (8 EI/h) / (8 m h^3/420) = 420 N^4 at an
    # interior rotation of the Hermite element (Przemieniecki, Theory of Matrix Structural
    # Analysis, 1968, the consistent beam mass matrix), lambda_1 = 1.8751^4 = 12.36 (Blevins,
    # above): 420 (2e4)^4 / 12.36 = 5.4e18
    assert "condition number lambda_max / lambda_1 is about 5.4e+18" in problem.message


def test_the_finest_accepted_mesh_meets_its_error_estimates():
    # the refusal names the finest mesh it accepts; that mesh's frequencies lie within the
    # error estimates it reports
    with pytest.raises(ModelError) as caught:
        Beam(**UNIT).modes(count=5, method="fem", elements=20000)
    most = int(re.search(r"give elements <= ([\d,]+)", str(caught.value))[1].replace(",", ""))
    found = Beam(**UNIT).modes(count=5, method="fem", elements=most)
    error = np.abs(found.natural_frequencies_rad_s / beta_roots(5) ** 2 - 1)
    assert np.all(error <= found.error_estimates)
    with pytest.raises(ModelError, match="too fine"):
        Beam(**UNIT).modes(count=5, method="fem", elements=int(most * 1.05))


def test_check_refuses_the_fine_mesh_in_one_line(tmp_path):
    model = tmp_path / "fine.toml"
    model.write_text(MODEL)
    exe = Path(sys.executable).with_name("aerovib")
    env = {**os.environ, "MPLBACKEND": "Agg"}
    r = subprocess.run(
        [str(exe), "check", str(model)], capture_output=True, text=True, env=env, timeout=300
    )
    assert r.returncode == 2
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1, r.stderr
    assert "[analysis.0].elements: a mesh of 20,000 elements is too fine" in lines[0]
    assert "5.4e+18" in lines[0]
