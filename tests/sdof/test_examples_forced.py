"""The forced-vibration and instrument examples give the answers their comments state.

Each example names its source (Rao, Mechanical Vibrations, 6th ed. (SI)); the closed forms
are recomputed here, and the book's rounded answers are checked to the book's precision.
"""

import json
import math

import pytest

from aerovib.report.output import write_outputs

NAMES = [
    "machine_on_isolators",
    "vehicle_on_sinusoidal_road",
    "unbalanced_fan",
    "accelerometer_design",
    "vibrometer",
]


@pytest.fixture
def result(shipped_example):
    """``result(name)``: the shared run of a shipped example (tests/conftest.py)."""
    return shipped_example


def test_machine_on_isolators(result):
    # Rao chapter 9 (exhaust fan): TR = 1 / (r^2 - 1) = 0.1 with four springs of 9969.30 N/m
    r = result("machine_on_isolators")
    w = 1000 * 2 * math.pi / 60
    assert r.properties.stiffness == pytest.approx(40 * w * w / 11, rel=1e-9)
    h = r.analyses[0].result
    assert h.frequency_ratio**2 == pytest.approx(11, rel=1e-9)
    assert h.transmissibility == pytest.approx(0.1, rel=1e-9)
    assert h.isolation_efficiency == pytest.approx(0.9, rel=1e-9)
    assert h.transmitted_force == pytest.approx(50.0, rel=1e-9)
    sweep = r.analyses[1].result
    assert sweep.transmissibility.shape == (6, 2000)
    assert sweep.isolation_frequency_rad_s == pytest.approx(math.sqrt(2) * w / math.sqrt(11))


def test_vehicle_on_sinusoidal_road(result):
    # Rao section 3.6: X = 0.0550 m at 20 km/h
    r = result("vehicle_on_sinusoidal_road")
    wn = math.sqrt(400e3 / 1200)
    for analysis, speed, rounded in [(0, 20, 0.0550), (1, 100, 0.0425)]:
        h = r.analyses[analysis].result
        w = 2 * math.pi * (speed / 3.6) / 6
        ratio, q = w / wn, w / wn  # zeta = 0.5: 2 zeta r = r
        td = math.sqrt((1 + q * q) / ((1 - ratio**2) ** 2 + q * q))
        assert h.frequency_rad_s == pytest.approx(w, rel=1e-12)
        assert h.displacement_transmissibility == pytest.approx(td, rel=1e-12)
        assert h.amplitude == pytest.approx(0.05 * td, rel=1e-12)
        assert h.amplitude == pytest.approx(rounded, abs=5e-5)
    assert r.analyses[0].result.amplitude == pytest.approx(0.0550481, rel=1e-6)


def test_unbalanced_fan(result):
    # Rao chapter 3 problem: X = 0.3973 mm, F_T = 32.92 N
    h = result("unbalanced_fan").analyses[0].result
    k, m, me = 82840.0, 380.0, 0.15
    ratio = 1750 * 2 * math.pi / 60 / math.sqrt(k / m)
    x = me / m * ratio**2 / (ratio**2 - 1)
    assert h.amplitude == pytest.approx(x, rel=1e-12)
    assert h.transmitted_force == pytest.approx(k * x, rel=1e-12)
    assert h.amplitude == pytest.approx(0.3973e-3, rel=2e-4)
    assert h.transmitted_force == pytest.approx(32.92, rel=5e-4)
    assert h.phase == pytest.approx(math.pi)


def test_accelerometer_design(result):
    r = result("accelerometer_design")
    design, check = r.analyses[0].result, r.analyses[1].result
    e = 0.01
    s = math.sqrt(1 - 1 / (1 + e) ** 2)
    zeta = math.sqrt((1 - s) / 2)
    r_max = math.sqrt(s + math.sqrt(1 / (1 - e) ** 2 - 1 / (1 + e) ** 2))
    wn = 2 * math.pi * 1000 / r_max
    assert design.damping_ratio == pytest.approx(zeta, rel=1e-14)
    assert design.damping_ratio == pytest.approx(0.655602, abs=1e-6)
    assert design.usable_frequency_ratio == pytest.approx(r_max, rel=1e-12)
    assert design.natural_frequency_hz == pytest.approx(1714.00, abs=0.005)
    assert design.stiffness == pytest.approx(0.01 * wn * wn, rel=1e-12)
    assert design.damping == pytest.approx(141.209, rel=1e-5)
    # the system of the file is that design: it measures up to 1 kHz within 1 %
    assert check.usable_frequency_max_hz == pytest.approx(1000.0, rel=1e-9)
    assert check.sensitivity == pytest.approx(8.6222e-9, rel=1e-4)


def test_vibrometer(result):
    # Rao section 10.3: Y = 3.96 mm
    res = result("vibrometer").analyses[0].result
    assert res.vibration_amplitude == pytest.approx(
        0.004 / (100 / math.sqrt(99**2 + 16)), rel=1e-12
    )
    assert res.vibration_amplitude == pytest.approx(3.96e-3, abs=5e-6)
    assert res.usable_frequency_ratio == pytest.approx(9.63512, rel=1e-6)
    ratio = res.usable_frequency_ratio
    assert ratio**2 / math.sqrt((1 - ratio**2) ** 2 + (0.4 * ratio) ** 2) == pytest.approx(1.01)


def test_example_writes_its_outputs(result, tmp_path):
    """results.json, report.html and the figures, for a result that nests another."""
    written = write_outputs(result("accelerometer_design"), tmp_path)
    assert (tmp_path / "report.html").exists()
    assert sum(str(p).endswith(".png") for p in written) == 5  # system, 2 + 2 curves
    out = json.loads((tmp_path / "results.json").read_text())
    assert out["analyses"][0]["results"]["instrument"]["type"] == "accelerometer"


@pytest.mark.parametrize("name", NAMES)
def test_example_results_are_json(result, name):
    json.dumps(result(name).to_dict(), allow_nan=False)
