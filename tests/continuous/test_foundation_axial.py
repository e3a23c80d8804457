"""Beams on a Winkler foundation and under an axial force; buckling as the limit.

References: EI w'''' - P w'' + k_f w + m w_tt = 0 (Timoshenko, Young & Weaver, Vibration
Problems in Engineering, 4th ed., 1974, chapter 5; Rao, Mechanical Vibrations, 6th
ed., section 8.5, the effect of axial force): pinned-pinned omega_n^2 = (EI k^4 + P k^2 + k_f)
/ m, k = n pi / L; a uniform foundation alone shifts every omega^2 by k_f / m (Blevins,
Formulas for Natural Frequency and Mode Shape, 1979, section 8.3). Euler loads pi^2 EI /
(K L)^2 with K = 2, 1, 0.5 and the clamped-pinned tan(kL) = kL, kL = 4.493409457909064
(Timoshenko & Gere, Theory of Elastic Stability, 2nd ed., 1961, chapter 2). The
cantilever under axial load from its own frequency equation in 40-digit arithmetic (mpmath):
w = A cosh(a x) + B sinh(a x) + C cos(b x) + D sin(b x), with the free-end shear
EI w''' - P w' = 0. Galef, J. Acoust. Soc. Am. 44 (1968) 643 and Bokaian, J. Sound Vib.
126 (1988) 49: omega^2 / omega_0^2 = 1 + P / P_cr, exact pinned-pinned, close otherwise.
"""

import json
import math
import os
import subprocess
import sys
from pathlib import Path

import mpmath as mp
import numpy as np
import pytest

from aerovib import ModelError, loads, run
from aerovib.continuous import Beam

EI, M, L = 2.0e4, 3.0, 1.5
BASE = {"length": L, "youngs_modulus": EI, "second_moment": 1.0, "mass_per_length": M}
EULER = math.pi**2 * EI / L**2


def euler_load(boundary: str) -> float:
    return {
        "pinned-pinned": EULER,
        "sliding-sliding": EULER,
        "clamped-free": EULER / 4,
        "clamped-clamped": 4 * EULER,
        "clamped-sliding": EULER,
        "pinned-sliding": EULER / 4,
        "clamped-pinned": 4.493409457909064**2 * EI / L**2,
    }[boundary]


@pytest.mark.parametrize("axial", [-0.6 * EULER, -1e3, 0.0, 5e3, 3 * EULER])
@pytest.mark.parametrize("foundation", [0.0, 4e5])
def test_pinned_pinned_closed_form_and_finite_elements(axial, foundation):
    beam = Beam(
        **BASE, boundary="pinned-pinned", axial_force=axial, foundation_stiffness=foundation
    )
    r = beam.modes(count=6)
    k = np.arange(1, 21) * math.pi / L
    exact = np.sort(np.sqrt((EI * k**4 + axial * k**2 + foundation) / M))[:6]
    np.testing.assert_allclose(r.natural_frequencies_rad_s, exact, rtol=1e-12)
    fem = beam.modes(count=6, method="fem", tolerance=1e-8)
    err = np.abs(fem.natural_frequencies_rad_s / exact - 1)
    assert np.all(err <= fem.error_estimates) and err.max() < 1e-8
    if axial:
        assert r.buckling_load == pytest.approx(
            min(EI * kn**2 + foundation / kn**2 for kn in k), rel=1e-14
        )
        assert r.buckling_load_error == 0.0
        assert fem.buckling_load == r.buckling_load  # the closed form either way
    else:
        assert r.buckling_load is None


def test_a_strong_foundation_buckles_in_a_higher_mode_and_reorders_the_frequencies():
    # k_f L^4 / (pi^4 EI) = 16: P_n = EI k^2 + k_f / k^2 is least at n = 2 (Timoshenko & Gere
    # chapter 2), and near it mode n = 2 vibrates slowest
    kf = 16 * math.pi**4 * EI / L**4
    beam = Beam(**BASE, boundary="pinned-pinned", foundation_stiffness=kf, axial_force=-1.0)
    p_cr = beam.buckling()[0]
    assert p_cr == pytest.approx(8 * EULER, rel=1e-14)  # EI (2 pi / L)^2 + k_f (L / 2 pi)^2
    near = Beam(**BASE, boundary="pinned-pinned", foundation_stiffness=kf, axial_force=-0.99 * p_cr)
    r = near.modes(count=3)
    assert [n.size for n in r.nodal_points] == [1, 0, 2]  # modes 2, 1, 3 of the bare beam
    fem = near.modes(count=3, method="fem", tolerance=1e-6)  # round-off grows near buckling
    err = np.abs(fem.natural_frequencies_rad_s / r.natural_frequencies_rad_s - 1)
    assert np.all(err <= fem.error_estimates)


@pytest.mark.parametrize(
    "boundary", ["clamped-free", "clamped-clamped", "free-free", "pinned-free", "clamped-sliding"]
)
def test_a_foundation_shifts_every_frequency_squared_by_kf_over_m(boundary):
    kf = 2.5e5
    bare = Beam(**BASE, boundary=boundary).modes(count=6).natural_frequencies_rad_s
    beam = Beam(**BASE, boundary=boundary, foundation_stiffness=kf)
    r = beam.modes(count=6)
    np.testing.assert_allclose(r.natural_frequencies_rad_s**2, bare**2 + kf / M, rtol=1e-13)
    assert r.rigid_body_modes == 0
    fem = beam.modes(count=6, method="fem", tolerance=1e-8)
    err = np.abs(fem.natural_frequencies_rad_s / r.natural_frequencies_rad_s - 1)
    assert np.all(err <= fem.error_estimates) and fem.rigid_body_modes == 0


def _cantilever_frequency(axial: float, foundation: float, guess: float) -> float:
    """The loaded cantilever's frequency equation (module docstring), 40 digits."""
    mp.mp.dps = 40
    ei, p, m, kf, length = (mp.mpf(v) for v in (EI, axial, M, foundation, L))

    def det(omega):
        lam = (m * omega**2 - kf) / ei
        root = mp.sqrt((p / ei) ** 2 + 4 * lam)
        a, b = mp.sqrt((p / ei + root) / 2), mp.sqrt((-p / ei + root) / 2)
        x = length
        # derivatives 0..3 of cosh ax, sinh ax, cos bx, sin bx
        f = [
            [1, 0, 1, 0],  # w(0)
            [0, a, 0, b],  # w'(0)
        ]
        d = [
            [mp.cosh(a * x), mp.sinh(a * x), mp.cos(b * x), mp.sin(b * x)],
            [a * mp.sinh(a * x), a * mp.cosh(a * x), -b * mp.sin(b * x), b * mp.cos(b * x)],
            [
                a**2 * mp.cosh(a * x),
                a**2 * mp.sinh(a * x),
                -(b**2) * mp.cos(b * x),
                -(b**2) * mp.sin(b * x),
            ],
            [
                a**3 * mp.sinh(a * x),
                a**3 * mp.cosh(a * x),
                b**3 * mp.sin(b * x),
                -(b**3) * mp.cos(b * x),
            ],
        ]
        shear = [ei * d[3][j] - p * d[1][j] for j in range(4)]
        return mp.det(mp.matrix([*f, d[2], shear]))

    return float(mp.findroot(det, mp.mpf(guess)))


@pytest.mark.parametrize("axial", [-0.9 * EULER / 4, -0.3 * EULER / 4, 2e4, 2e5])
def test_loaded_cantilever_by_finite_elements_against_its_frequency_equation(axial):
    beam = Beam(**BASE, axial_force=axial, foundation_stiffness=1e4)
    assert beam.analytic_reason() is not None
    fem = beam.modes(count=5, tolerance=1e-9)
    for w, bound in zip(fem.natural_frequencies_rad_s, fem.error_estimates, strict=True):
        exact = _cantilever_frequency(axial, 1e4, w)
        assert abs(w / exact - 1) <= bound and bound < 1e-8


@pytest.mark.parametrize(
    "boundary",
    [
        "pinned-pinned",
        "clamped-free",
        "clamped-clamped",
        "clamped-pinned",
        "clamped-sliding",
        "pinned-sliding",
        "sliding-sliding",
    ],
)
def test_buckling_load_is_the_euler_load(boundary):
    r = Beam(**BASE, boundary=boundary, axial_force=-1.0).modes(count=2)
    exact = euler_load(boundary)
    assert abs(r.buckling_load / exact - 1) <= max(r.buckling_load_error, 1e-14)
    assert r.buckling_load_error < 1e-8


@pytest.mark.parametrize("boundary", ["clamped-free", "clamped-clamped", "clamped-pinned"])
def test_fundamental_frequency_squared_falls_to_zero_at_the_euler_load(boundary):
    p_cr = euler_load(boundary)
    w0 = Beam(**BASE, boundary=boundary).modes(count=1).natural_frequencies_rad_s[0]
    ratio = []
    for fraction in (0.25, 0.5, 0.75, 0.97, 0.98, 0.99):
        beam = Beam(**BASE, boundary=boundary, axial_force=-fraction * p_cr)
        w = beam.modes(count=1, tolerance=1e-7).natural_frequencies_rad_s[0]
        ratio.append((w / w0) ** 2)
    ratio = np.array(ratio)
    # Galef's line 1 - P / P_cr, within a few per cent (Bokaian 1988, Table 1) ...
    np.testing.assert_allclose(ratio, 1 - np.array([0.25, 0.5, 0.75, 0.97, 0.98, 0.99]), atol=0.03)
    # ... and exactly zero at P_cr: the near-critical points extrapolate to it
    fit = np.polyfit([0.97, 0.98, 0.99], ratio[3:], 2)
    assert np.polyval(fit, 1.0) == pytest.approx(0.0, abs=1e-6)


def test_pinned_pinned_frequency_squared_is_linear_in_the_load():
    w0 = Beam(**BASE, boundary="pinned-pinned").modes(count=1).natural_frequencies_rad_s[0]
    for fraction in (-0.99, -0.5, 0.5, 2.0):
        beam = Beam(**BASE, boundary="pinned-pinned", axial_force=fraction * EULER)
        for method in ("analytic", "fem"):
            w = beam.modes(count=1, method=method).natural_frequencies_rad_s[0]
            assert (w / w0) ** 2 == pytest.approx(
                1 + fraction, rel=1e-12 if method == "analytic" else 1e-7
            )


def test_compression_at_or_beyond_buckling_is_refused():
    with pytest.raises(
        ModelError, match=r"^axial_force: a compression of 1.1e\+06 N reaches the buckling load"
    ):
        Beam(**BASE, boundary="pinned-pinned", axial_force=-1.1e6)
    with pytest.raises(ModelError, match=r"buckling load of this beam, 0 N"):
        Beam(**BASE, boundary="pinned-free", axial_force=-1.0)  # it topples
    with pytest.raises(ModelError, match=r"finite elements"):
        Beam(**BASE, boundary="clamped-free", axial_force=-1.01 * EULER / 4)
    # a foundation holds the pinned-free beam up
    assert Beam(**BASE, boundary="pinned-free", axial_force=-1.0, foundation_stiffness=1e3)


def test_tension_keeps_a_translation_rigid_and_stiffens_a_rotation():
    sliding = Beam(**BASE, boundary="sliding-sliding", axial_force=1e4).modes(count=3, method="fem")
    assert sliding.rigid_body_modes == 1
    free = Beam(**BASE, boundary="free-free", axial_force=1e4).modes(count=3, method="fem")
    assert free.rigid_body_modes == 1 and free.natural_frequencies_rad_s[1] > 0
    # below the Rayleigh quotient of the rotation about the centre, w = x - L/2:
    # P int w'^2 / int m w^2 (the mode bends a little as well)
    assert free.natural_frequencies_rad_s[1] < math.sqrt(1e4 * L / (M * L**3 / 12))


def test_timoshenko_pinned_pinned_on_a_foundation_under_tension_by_finite_elements():
    # w = W sin kx, psi = Psi cos kx: the 2 x 2 determinant with k_f + P k^2 on the w-w term
    e, g, rho, kappa, side, length = 210e9, 80e9, 7850.0, 5 / 6, 0.1, 0.5
    area, inertia = side**2, side**4 / 12
    kf, axial = 5e9, 2e6
    beam = Beam(
        length=length,
        boundary="pinned-pinned",
        theory="timoshenko",
        youngs_modulus=e,
        shear_modulus=g,
        shear_coefficient=kappa,
        density=rho,
        area=area,
        second_moment=inertia,
        foundation_stiffness=kf,
        axial_force=axial,
    )
    fem = beam.modes(count=4, tolerance=1e-9)
    kga = kappa * g * area
    exact = []
    for n in range(1, 5):
        k = n * math.pi / length
        K = np.array(
            [[kga * k**2 + kf + axial * k**2, -kga * k], [-kga * k, e * inertia * k**2 + kga]]
        )
        Mm = np.diag([rho * area, rho * inertia])
        exact.append(math.sqrt(np.min(np.linalg.eigvals(np.linalg.solve(Mm, K)).real)))
    err = np.abs(fem.natural_frequencies_rad_s / np.array(exact) - 1)
    assert np.all(err <= fem.error_estimates) and err.max() < 1e-8


MODEL = """
[system]
kind = "beam"
length = "1.5 m"
boundary = "pinned-pinned"
youngs_modulus = "20 kPa"
second_moment = "1 m^4"
mass_per_length = "3 kg/m"
foundation_stiffness = "400 kN/m^2"
axial_force = "-5 kN"

[[analysis]]
kind = "modes"
count = 3
"""


def test_model_file_keys():
    result = json.loads(json.dumps(run(loads(MODEL)).to_dict()))
    out = result["analyses"][0]["results"]
    k = np.arange(1, 4) * math.pi / L
    exact = np.sqrt((EI * k**4 - 5e3 * k**2 + 4e5) / M)
    np.testing.assert_allclose(out["natural_frequencies_rad_s"], exact, rtol=1e-12)
    assert out["buckling_load"] == pytest.approx(EULER + 4e5 / (math.pi / L) ** 2, rel=1e-12)
    with pytest.raises(ModelError, match=r"\[system\].axial_force: a compression of 2e\+06 N"):
        loads(MODEL.replace('"-5 kN"', '"-2 MN"'))
    with pytest.raises(ModelError, match=r"\[system\].foundation_stiffness: must not be negative"):
        loads(MODEL.replace('"400 kN/m^2"', '"-1 kN/m^2"'))


def _cli(*args: str, cwd) -> subprocess.CompletedProcess:
    exe = Path(sys.executable).with_name("aerovib")
    env = {**os.environ, "MPLBACKEND": "Agg"}
    return subprocess.run(
        [str(exe), *args], cwd=cwd, capture_output=True, text=True, env=env, timeout=300
    )


def test_the_new_keys_from_the_command_line(aerovib_main, tmp_path, monkeypatch):
    model = tmp_path / "column.toml"
    model.write_text(MODEL)
    r = _cli("run", str(model), "--out", str(tmp_path / "out"), cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    saved = json.loads((tmp_path / "out" / "results.json").read_text())
    assert saved["analyses"][0]["results"]["buckling_load"] == pytest.approx(
        EULER + 4e5 / (math.pi / L) ** 2, rel=1e-12
    )
    bad = tmp_path / "bad.toml"
    bad.write_text(MODEL.replace('"-5 kN"', '"-2 MN"'))
    coarse = tmp_path / "coarse.toml"
    coarse.write_text(MODEL.replace("count = 3", "count = 3\nelements = 1"))
    for path, line in (
        (bad, "[system].axial_force: a compression of 2e+06 N reaches the buckling load"),
        (coarse, "[analysis.0].elements: 1 element resolves 2 of the 3 modes asked for"),
    ):
        for command in ("check", "run"):  # the messages: in this process
            monkeypatch.chdir(tmp_path)
            code, captured = aerovib_main(command, str(path))
            assert code == 2 and "Traceback" not in captured.err
            assert captured.err.strip().startswith(f"{path}: {line}")
            assert len(captured.err.strip().splitlines()) == 1


def test_response_on_a_foundation_under_tension_against_the_sine_series():
    # w(x) = sum_n phi_n(a) phi_n(x) F / (omega_n^2 - Omega^2), phi_n = sqrt(2 / mL) sin(k x):
    # the series converges like n^-4; 20,000 terms leave ~1e-13
    kf, axial, force, a, x = 4e5, 5e3, 10.0, 0.4, 1.1
    beam = Beam(**BASE, boundary="pinned-pinned", foundation_stiffness=kf, axial_force=axial)
    for omega in (0.0, 150.0, 900.0):
        r = beam.response(frequency=omega, force=force, position=a, response_position=x)
        k = np.arange(1, 20001) * math.pi / L
        w2 = (EI * k**4 + axial * k**2 + kf) / M
        exact = np.sum(2 / (M * L) * np.sin(k * a) * np.sin(k * x) * force / (w2 - omega**2))
        assert r.response_amplitude[0] == pytest.approx(abs(exact), rel=1e-9)
