"""The sweep report: which plots for which design, the tables, and a self-contained page."""

import numpy as np
import pytest

import aerovib
from aerovib.sweeps.report import correlations, render_sweep_report, sweep_figures, write_report

MODEL = """
[model]
title = "Isolator <script>"
reference = "Rao, Mechanical Vibrations, 6th ed., chapter 9"
[system]
kind = "sdof"
mass = "10 kg"
stiffness = "4 kN/m"
damping_ratio = 0.1
[[analysis]]
kind = "harmonic"
force_amplitude = "10 N"
frequency = "20 rad/s"
"""
OUTPUTS = ["analysis.0.transmissibility", "system.natural_frequency_rad_s", "system.damping_class"]


@pytest.fixture(scope="module")
def model():
    return aerovib.loads(MODEL, source="iso.toml")


def test_one_parameter_gives_lines(model):
    r = aerovib.sweep(model, {"analysis.0.frequency": {"start": 5, "stop": 60, "num": 12}},
                      OUTPUTS, backend="serial")  # fmt: skip
    # the natural frequency does not vary with the forcing: no plot, a row of the table
    assert list(sweep_figures(r)) == ["analysis.0.transmissibility_vs_analysis.0.frequency"]
    ax = r.plot()
    x, y = ax.get_lines()[0].get_data()
    np.testing.assert_allclose(x, np.linspace(5, 60, 12))
    np.testing.assert_allclose(y, r.column("analysis.0.transmissibility"))


def test_two_parameters_give_a_map_and_a_family(model, tmp_path):
    r = aerovib.sweep(
        model,
        {"analysis.0.frequency": {"start": 5, "stop": 60, "num": 12, "spacing": "log"},
         "system.damping_ratio": [0.05, 0.2, -0.5]},
        OUTPUTS, backend="serial",
    )  # fmt: skip
    names = list(sweep_figures(r))
    assert names == [
        "analysis.0.transmissibility_map",
        "analysis.0.transmissibility_vs_analysis.0.frequency",
    ]
    written = write_report(r, tmp_path)
    assert set(written) == {"report.html", *(f"figures/sweep_{n}.png" for n in names)}
    html = (tmp_path / "report.html").read_text()
    assert "<script" not in html and "Isolator &lt;script&gt;" in html
    assert "Content-Security-Policy" in html and html.count("<svg") == 2
    assert "Failed points (12)" in html  # negative damping: no steady state, recorded
    assert "negative damping" in html
    assert "underdamped" in html  # a text output is summarized by its values
    assert not [p for p in tmp_path.rglob("*") if ".tmp" in p.name]


def test_a_monte_carlo_gives_histograms_scatters_and_sensitivities(model):
    r = aerovib.sweep(
        model,
        {"system.stiffness": {"distribution": "normal", "mean": "4 kN/m", "cov": 0.05},
         "system.mass": {"distribution": "uniform", "lower": "9 kg", "upper": "11 kg"}},
        ["system.natural_frequency_rad_s"], backend="serial", samples=400, seed=1,
    )  # fmt: skip
    names = list(sweep_figures(r))
    o = "system.natural_frequency_rad_s"
    assert names == [f"{o}_vs_system.stiffness", f"{o}_vs_system.mass", f"{o}_histogram",
                     f"{o}_sensitivity"]  # fmt: skip
    page = render_sweep_report(r, [])
    assert "Sensitivity" in page and "5 %" in page and "median" in page
    # w = sqrt(k/m) rises with k and falls with m
    r_k, rho_k = correlations(r.column("system.stiffness"), r.column(o))
    r_m, rho_m = correlations(r.column("system.mass"), r.column(o))
    assert r_k > 0.5 and rho_k > 0.5 and r_m < -0.5 and rho_m < -0.5


def test_correlations():
    x = np.linspace(0, 1, 50)
    assert correlations(x, 3 * x + 1) == pytest.approx((1.0, 1.0))
    assert correlations(x, -np.exp(5 * x))[1] == pytest.approx(-1.0)
    assert all(np.isnan(correlations(x, np.ones(50))))  # a constant has no correlation
    assert all(np.isnan(correlations(x[:2], x[:2])))
