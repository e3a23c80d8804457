"""The aeroelasticity examples give the values their comments name.

Sources as in the examples: Hodges & Pierce, Introduction to Structural Dynamics and
Aeroelasticity, 2nd ed., chapter 5 (flutter, divergence) and chapter 3 (reversal).
"""

import math

import pytest

U_REF = 0.5 * 2 * math.pi * 10  # b omega_theta of the examples [m/s]


@pytest.fixture
def analyses(shipped_example):
    """``analyses(name)``: the results of the shared run of a shipped example."""
    return lambda name: [a.result for a in shipped_example(name).analyses]


def test_typical_section_flutter_example(analyses):
    steady, quasi, pk, k, jones, div = analyses("typical_section_flutter")
    assert steady.flutter_speed_ratio == pytest.approx(1.8425, abs=5e-5)
    assert quasi.flutter_speed_ratio == pytest.approx(0.9376, abs=5e-5)
    assert pk.flutter_speed_ratio == pytest.approx(2.1839, abs=5e-5)
    assert k.flutter_speed == pytest.approx(pk.flutter_speed, rel=1e-6)
    assert jones.flutter_speed_ratio == pytest.approx(2.1704, abs=5e-5)
    assert div.divergence_speed == pytest.approx(math.sqrt(8) * U_REF, rel=1e-9)


def test_flap_reversal_example(analyses):
    rev, div = analyses("flap_reversal")
    assert rev.reversal_dynamic_pressure == pytest.approx(3915.6, abs=0.05)
    assert rev.reversal_speed_ratio == pytest.approx(2.5451, abs=5e-5)
    assert div.divergence_dynamic_pressure == pytest.approx(4836.1, abs=0.05)


def test_hump_mode_example(analyses):
    pk, k = analyses("hump_mode_flutter")
    expected = [
        ("unstable", "pitch", 0.3224),
        ("stable", "pitch", 2.9813),
        ("unstable", "flap", 3.1815),
    ]
    for result in (pk, k):
        got = [(c["direction"], c["mode_name"], c["speed_ratio"]) for c in result.crossings]
        assert [g[:2] for g in got[:3]] == [e[:2] for e in expected]
        for g, e in zip(got, expected, strict=False):
            assert g[2] == pytest.approx(e[2], abs=5e-5)
        assert result.hump_modes == [2]
        assert result.divergence_speed_ratio == pytest.approx(4.8184, abs=5e-5)
