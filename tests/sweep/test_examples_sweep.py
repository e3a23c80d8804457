"""The sweep examples give the values their comments state.

Sources as in the examples: Hodges & Pierce, Introduction to Structural Dynamics and
Aeroelasticity, 2nd ed., chapter 5 (the typical section); Den Hartog, Mechanical Vibrations,
4th ed., section 3.3 (the damped absorber); Ang & Tang, Probability Concepts in Engineering,
2nd ed., section 3.2 (the lognormal distribution).
"""

import math

import numpy as np
import pytest

import aerovib
from aerovib.cli import examples_dir
from aerovib.sweeps import spec_of
from aerovib.sweeps.report import correlations


def example(name):
    return aerovib.load(examples_dir() / f"{name}.toml")


def test_flutter_map_example():
    model = example("typical_section_flutter_map")
    spec = spec_of(model)
    assert spec.shape == (13, 9)
    assert (0.1, pytest.approx(20.0)) in [(round(x, 12), mu) for x, mu in spec.points]
    # the anchor of the map, and its trends, on a few of its points
    r = aerovib.sweep(
        model, {"system.x_theta": [0.05, 0.1, 0.2], "system.mu": [10, 20, 40]}, backend="serial"
    )
    ratio = r.column("analysis.0.flutter_speed_ratio").reshape(3, 3)
    assert ratio[1, 1] == pytest.approx(2.1839, abs=5e-5)  # x_theta = 0.1, mu = 20
    assert r.column("analysis.0.flutter_speed")[4] == pytest.approx(2.1839 * math.pi * 10, rel=3e-5)
    assert np.all(np.diff(ratio, axis=0) < 0)  # the centre of gravity aft: flutter sooner
    assert np.all(np.diff(ratio, axis=1) > 0)  # a heavier section: later


def test_absorber_map_example():
    model = example("absorber_tuning_map")
    assert spec_of(model).size == 315
    mu, k1, m2, w1 = 0.1, 1e5, 10.0, math.sqrt(1e3)
    f, zeta = 1 / (1 + mu), math.sqrt(3 * mu / (8 * (1 + mu) ** 3))
    k2, c2 = m2 * (f * w1) ** 2, 2 * zeta * m2 * w1
    assert (k2, c2) == (pytest.approx(8264.5, abs=0.05), pytest.approx(106.16, abs=0.005))
    # around Den Hartog's optimum, the optimum is the lowest peak, close to sqrt(1 + 2/mu)
    r = aerovib.sweep(
        model,
        {"system.springs.1.stiffness": [k2 - 400, k2, k2 + 400],
         "system.dampers.0.damping": [c2 - 50, c2, c2 + 50]},
        ["analysis.0.magnitude.max"], backend="serial",
    )  # fmt: skip
    peak = r.column("analysis.0.magnitude.max") * k1
    assert np.argmin(peak) == 4
    assert peak[4] == pytest.approx(math.sqrt(1 + 2 / mu), rel=0.005)


def test_monte_carlo_example():
    model = example("monte_carlo_natural_frequency")
    r = aerovib.sweep(model, backend="serial")
    w = r.column("system.natural_frequency_rad_s")
    assert w.size == 10_000 and r.succeeded == 10_000
    s_w = math.sqrt(math.log1p(0.1**2)) / 2
    median = math.sqrt(4000 / math.sqrt(1.01) / 10)
    mean = median * math.exp(s_w**2 / 2)
    std = mean * math.sqrt(math.expm1(s_w**2))
    assert (median, mean, std) == (
        pytest.approx(19.950, abs=5e-4), pytest.approx(19.975, abs=5e-4),
        pytest.approx(0.99689, abs=5e-6),
    )  # fmt: skip
    # Latin-hypercube strata: the sample moments and quantiles are those of the distribution
    assert np.median(w) == pytest.approx(median, rel=1e-4)
    assert w.mean() == pytest.approx(mean, rel=1e-4)
    assert w.std(ddof=1) == pytest.approx(std, rel=2e-3)
    z = 1.6448536269514722  # the 95 % quantile of the standard normal
    np.testing.assert_allclose(
        np.percentile(w, [5, 95]),
        [median * math.exp(-z * s_w), median * math.exp(z * s_w)],
        rtol=1e-3,
    )
    assert correlations(r.column("system.stiffness"), w)[1] == pytest.approx(1.0)
