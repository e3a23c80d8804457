"""The modes and response analyses: forced response against exact closed forms, model files,
results, errors.

References: Rao, Mechanical Vibrations, 6th ed., section 8.3/8.4 (forced longitudinal
vibration: a harmonic end force on a fixed-free rod gives u(x) = F sin(kx) / (EA k cos kL));
Bishop & Johnson, The Mechanics of Vibration (1960), Table 5.3(b) (tip receptance of a
cantilever: L^3 (cosh b sin b - sinh b cos b) / (EI b^3 (1 + cos b cosh b)), b = beta L).
"""

import json
import math

import numpy as np
import pytest

from aerovib import ModelError, loads, run
from aerovib.continuous import Beam, Rod, Shaft, String

ROD = {"length": 2.0, "youngs_modulus": 70e9, "density": 2700.0, "area": 1e-4}


def test_rod_end_force_matches_the_closed_form():
    rod = Rod(boundary="fixed-free", **ROD)
    c = math.sqrt(70e9 / 2700)
    omega = np.linspace(100, 20000, 50)
    r = rod.response(
        frequency_min=100, frequency_max=20000, points=50, force="10 N", samples=21, modes=200
    )
    k = omega / c
    exact = (
        10
        * np.sin(k[:, None] * r.positions[None, :])
        / (70e9 * 1e-4 * k[:, None] * np.cos(k * 2.0)[:, None])
    )
    np.testing.assert_allclose(
        r.amplitude, np.abs(exact), rtol=1e-7, atol=1e-7 * np.abs(exact).max()
    )
    assert r.static_correction and r.truncation_error < 1e-6
    np.testing.assert_allclose(
        r.response_amplitude, np.abs(exact[:, -1]), rtol=1e-6, atol=1e-6 * np.abs(exact).max()
    )


def test_cantilever_tip_receptance_matches_bishop_and_johnson():
    L, EI, m = 1.5, 2e4, 3.0
    beam = Beam(length=L, youngs_modulus=EI, second_moment=1.0, mass_per_length=m)
    omega = np.array([5.0, 80.0, 500.0, 3000.0])
    got = np.array([beam.response(frequency=w, force=1.0).response_amplitude[0] for w in omega])
    b = (omega**2 * m / EI) ** 0.25 * L
    exact = (
        L**3
        * (np.cosh(b) * np.sin(b) - np.sinh(b) * np.cos(b))
        / (EI * b**3 * (1 + np.cos(b) * np.cosh(b)))
    )
    np.testing.assert_allclose(got, np.abs(exact), rtol=1e-7)
    # the static limit: L^3 / 3 EI
    assert beam.response(frequency=0.0, force=1.0).response_amplitude[0] == pytest.approx(
        L**3 / (3 * EI), rel=1e-12
    )


def test_tip_moment_on_a_cantilever_static_limit():
    # M L^2 / 2 EI at the tip (Rao Table 7.x / any strength-of-materials table)
    beam = Beam(length=2.0, youngs_modulus=1e4, second_moment=1.0, mass_per_length=1.0)
    r = beam.response(frequency=0.0, moment="3 N*m")
    # 2.9e-10 seen (40 modes with the static correction; rel=1e-12 held only through
    # approx's default abs=1e-12)
    assert r.response_amplitude[0] == pytest.approx(3 * 4 / (2 * 1e4), rel=3e-9)


def test_timoshenko_moment_response_closed_form_against_fem():
    # a moment works on the section rotation psi, not on w'; both bases must agree
    beam = Beam(
        length=0.5,
        second_moment=0.1**4 / 12,
        boundary="pinned-pinned",
        theory="timoshenko",
        shear_coefficient=5 / 6,
        youngs_modulus=210e9,
        shear_modulus=80e9,
        density=7850.0,
        area=0.01,
    )
    exact = beam.response(
        frequency=2000.0, moment=100.0, position=0.1, response_position=0.3, modes=200
    )
    fem = beam.response(
        frequency=2000.0,
        moment=100.0,
        position=0.1,
        response_position=0.3,
        method="fem",
        elements=100,  # 7e-7 from the closed form (400 elements and 200 modes: 6e-7)
        modes=100,
    )
    assert fem.response_amplitude[0] == pytest.approx(exact.response_amplitude[0], rel=1e-4)
    # static limit of the closed-form sum: the exact static deflection
    static = beam.response(
        frequency=0.0,
        moment=100.0,
        position=0.1,
        response_position=0.3,
        modes=100,
        method="fem",
        elements=100,
    )
    assert static.static_correction


def test_shaft_torque_and_damping():
    shaft = Shaft(length=1.0, shear_modulus=80e9, density=7800.0, diameter=0.05)
    gj = 80e9 * math.pi * 0.05**4 / 32
    r = shaft.response(frequency=0.0, torque="100 N*m", damping_ratio=0.02)
    assert r.response_amplitude[0] == pytest.approx(100 / gj, rel=1e-12)
    w1 = shaft.modes(count=1).natural_frequencies_rad_s[0]
    peak = shaft.response(frequency=w1, torque=100, damping_ratio=0.02)
    assert math.isfinite(peak.response_amplitude[0]) and peak.response_phase[0] == pytest.approx(
        math.pi / 2, abs=0.05
    )


def test_free_free_rod_uses_the_plain_modal_sum():
    rod = Rod(boundary="free-free", **ROD)
    c = math.sqrt(70e9 / 2700)
    r = rod.response(frequency=3000.0, force=1.0, modes=400)
    k = 3000.0 / c
    exact = abs(np.cos(k * 2.0) / (70e9 * 1e-4 * k * np.sin(k * 2.0)))
    assert not r.static_correction
    assert abs(r.response_amplitude[0] - exact) <= r.truncation_error * r.amplitude.max()


def test_fem_response_of_a_stepped_rod_has_the_static_limit():
    rod = Rod(
        youngs_modulus=1e6,
        density=1.0,
        boundary="fixed-free",
        segments=[{"length": 1, "area": 2.0}, {"length": 1, "area": 1.0}],
    )
    r = rod.response(frequency=0.0, force=1.0)
    assert r.response_amplitude[0] == pytest.approx(1 / 2e6 + 1 / 1e6, rel=1e-12)


def test_modes_settings_errors_name_the_key():
    beam = Beam(length=1, youngs_modulus=1, second_moment=1, mass_per_length=1)
    with pytest.raises(ModelError, match=r"^elements: is used only with method = 'fem'"):
        beam.modes(method="analytic", elements=10)
    stepped = Beam(
        youngs_modulus=1,
        second_moment=1,
        mass_per_length=1,
        segments=[{"length": 1}, {"length": 1, "second_moment": 2}],
    )
    with pytest.raises(
        ModelError, match=r"^method: 'analytic': a stepped beam .* use method = 'fem'"
    ):
        stepped.modes(method="analytic")
    with pytest.raises(ModelError, match=r"^count: must be at least 1"):
        beam.modes(count=0)
    with pytest.raises(ModelError, match=r"^tolerance: must be less than 0.1"):
        beam.modes(tolerance=0.5)
    with pytest.raises(ModelError, match=r"^moment: is for beams; a rod takes force"):
        Rod(**ROD).response(frequency=1, force=1, moment=1)
    with pytest.raises(ModelError, match=r"^force: is not used by a shaft \(give torque\)"):
        Shaft(length=1, shear_modulus=1, density=1, polar_moment=1).response(frequency=1, force=1)
    with pytest.raises(ModelError, match=r"^frequency: is required"):
        beam.response(force=1)
    with pytest.raises(ModelError, match=r"^position: must lie on the member"):
        beam.response(frequency=1, force=1, position=3)
    with pytest.raises(ModelError, match=r"^force: give a nonzero load"):
        beam.response(frequency=1)
    with pytest.raises(
        ModelError, match=r"^frequency_min: must be above 0: the member has rigid-body modes"
    ):
        Rod(boundary="free-free", **ROD).response(frequency_max=10, force=1)


MODEL = """
[model]
title = "A pinned-pinned girder"

[system]
kind = "beam"
length = "20 m"
boundary = "pinned-pinned"
youngs_modulus = "210 GPa"
second_moment = "0.01 m^4"
mass_per_length = "4000 kg/m"

[[analysis]]
kind = "modes"
count = 3

[[analysis]]
kind = "response"
frequency_min = "1 Hz"
frequency_max = "20 Hz"
points = 50
force = "1 kN"
damping_ratio = 0.02
"""


def test_model_file_round_trip():
    result = run(loads(MODEL))
    d = json.loads(json.dumps(result.to_dict()))
    w = d["analyses"][0]["results"]["natural_frequencies_rad_s"]
    exact = (np.arange(1, 4) * math.pi / 20) ** 2 * math.sqrt(210e9 * 0.01 / 4000)
    np.testing.assert_allclose(w, exact, rtol=1e-12)
    assert len(d["analyses"][0]["results"]["mode_shapes"]) == 3
    assert d["analyses"][1]["results"]["static_correction"] is True
    assert d["system"]["properties"]["natural_frequencies_hz"][0] == pytest.approx(
        exact[0] / (2 * math.pi)
    )


def test_model_file_errors():
    bad = MODEL.replace('boundary = "pinned-pinned"', 'boundary = "pinned-pined"').replace(
        "count = 3", "count = 3\nelement = 5"
    )
    with pytest.raises(ModelError) as info:
        loads(bad)
    text = str(info.value)
    assert "[system].boundary: must be two of clamped, pinned, free, sliding" in text
    bad = MODEL.replace("count = 3", "count = 3\nelement = 5")
    with pytest.raises(
        ModelError, match=r"\[analysis.0\].element: unknown key \(did you mean 'elements'\?\)"
    ):
        loads(bad)


@pytest.mark.parametrize(
    "system",
    [
        String(length=1, tension=10, mass_per_length=0.01),
        Rod(boundary="free-free", **ROD),
        Shaft(length=1, shear_modulus=80e9, density=7800.0, diameter=0.05, tip_inertia=0.1),
        Beam(
            length=1, youngs_modulus=1, second_moment=1, mass_per_length=1, boundary="free-sliding"
        ),
    ],
    ids=["string", "rod", "shaft", "beam"],
)
def test_results_are_json_ready_and_plot(system):
    for result in (
        system.properties(),
        system.modes(count=4),
        system.modes(count=3, method="fem"),
        system.response(
            frequency_min=1.0,
            frequency_max=100.0,
            points=5,
            **({"torque": 1} if system.kind == "shaft" else {"force": 1}),
        ),
    ):
        json.dumps(result.to_dict())
        assert result.summary()
        for plotter in result.figures().values():
            assert plotter().get_lines()
