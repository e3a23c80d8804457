"""The [sweep] table: paths, values with units, ranges, grids, sampled designs and outputs.

References: McKay, Beckman & Conover, Technometrics 21 (1979) 239-245 (Latin hypercube
sampling: one point in each of n equal-probability strata of every parameter); the lognormal
distribution of a value with mean m and coefficient of variation v: ln X is normal with
variance s^2 = ln(1 + v^2) and mean ln m - s^2 / 2 (Ang & Tang, Probability Concepts in
Engineering, 2nd ed., section 3.2).
"""

import math

import numpy as np
import pytest
from scipy.special import ndtr

import aerovib
from aerovib import ModelError
from aerovib.sweeps import parse_sweep, spec_of

SDOF = {
    "system": {"kind": "sdof", "mass": "10 kg", "stiffness": "4 kN/m"},
    "analysis": [{"kind": "harmonic", "force_amplitude": "1 N", "frequency": "10 rad/s"}],
}


def spec(parameters, **table):
    return parse_sweep({"parameter": parameters, **table}, SDOF)


def test_grid_of_lists_and_ranges_first_parameter_slowest():
    s = spec(
        [
            {"path": "system.mass", "values": ["1 kg", "2 kg", 3000.0]},
            {"path": "analysis.0.frequency", "start": "1 Hz", "stop": "2 Hz", "num": 2},
        ]
    )
    assert s.design == "grid" and s.shape == (3, 2) and s.size == 6
    w1, w2 = 2 * math.pi, 4 * math.pi  # hertz are cycles per second
    assert s.points == [(1.0, w1), (1.0, w2), (2.0, w1), (2.0, w2), (3000.0, w1), (3000.0, w2)]
    assert [p.unit for p in s.parameters] == ["kg", "rad/s"]


def test_log_spacing_and_a_single_value():
    s = spec([{"path": "system.mass", "start": 1, "stop": 1000, "num": 4, "spacing": "log"}])
    np.testing.assert_allclose([p[0] for p in s.points], [1, 10, 100, 1000], rtol=1e-15)
    one = spec([{"path": "system.mass", "start": 2, "stop": 2, "num": 1}])
    assert one.points == [(2.0,)]


def test_nested_paths_and_text_values():
    data = {
        "system": {"kind": "sdof", "mass": 1, "stiffness": {"series": ["8 kN/m", "8 kN/m"]}},
        "analysis": [{"kind": "free", "initial_displacement": 0.01}],
    }
    s = parse_sweep(
        {"parameter": [{"path": "system.stiffness.series.1", "values": ["4 kN/m", "2 N/mm"]}]},
        data,
    )
    assert s.points == [(4000.0,), (2000.0,)]
    assert s.parameters[0].unit == ""  # a nested value: its unit gives the dimension
    flutter = {
        "system": {"kind": "typical_section", "semichord": 1, "mu": 20, "r2": 0.24,
                   "sigma": 0.4, "omega_theta": 1},
        "analysis": [{"kind": "flutter"}],
    }  # fmt: skip
    s = parse_sweep({"parameter": [{"path": "analysis.0.method", "values": ["p", "pk"]}]}, flutter)
    assert s.points == [("p",), ("pk",)] and not s.parameters[0].numeric


def test_default_outputs_are_the_scalar_numbers():
    s = spec([{"path": "system.mass", "values": [1, 2]}])
    assert "analysis.0.amplitude" in s.outputs and "analysis.0.phase" in s.outputs
    assert all(o.startswith("analysis.0.") for o in s.outputs)
    assert s.output_units["analysis.0.amplitude"] == "m"
    alone = parse_sweep({"parameter": [{"path": "system.mass", "values": [1]}]},
                        {"system": SDOF["system"]})  # fmt: skip
    assert "system.natural_frequency_rad_s" in alone.outputs
    assert "system.damping_class" not in alone.outputs  # text is not collected by default


def test_random_design_maps_uniform_numbers_through_each_distribution():
    params = [
        {"path": "system.stiffness", "distribution": "normal", "mean": "4 kN/m", "std": "400 N/m"},
        {"path": "system.mass", "distribution": "lognormal", "mean": 10, "cov": 0.1},
        {"path": "system.damping_ratio", "distribution": "uniform", "lower": 0.01, "upper": 0.05},
        {"path": "analysis.0.frequency", "start": 1, "stop": 100, "spacing": "log"},
        {"path": "analysis.0.force_amplitude", "values": [1, 2, 3]},
    ]
    s = spec(params, samples=4000, seed=7)
    assert s.design == "random"  # the default with a distribution
    x = np.array(s.points, dtype=float)
    assert x.shape == (4000, 5)
    assert s.points == spec(params, samples=4000, seed=7).points  # the seed fixes them
    assert s.points != spec(params, samples=4000, seed=8).points
    # the uniform numbers behind the first column: Phi((k - mean) / std)
    u = ndtr((x[:, 0] - 4000) / 400)
    assert 0.45 < u.mean() < 0.55 and u.min() > 0 and u.max() < 1
    s2 = math.log1p(0.01)
    np.testing.assert_allclose(np.median(np.log(x[:, 1])), math.log(10) - s2 / 2, atol=0.01)
    assert 0.01 <= x[:, 2].min() and x[:, 2].max() <= 0.05
    assert 1 <= x[:, 3].min() and x[:, 3].max() <= 100
    assert set(x[:, 4]) == {1.0, 2.0, 3.0}


def test_latin_hypercube_puts_one_point_in_each_stratum():
    n = 50
    params = [
        {"path": "system.mass", "distribution": "uniform", "lower": 1, "upper": 2},
        {"path": "system.stiffness", "distribution": "normal", "mean": 100, "std": 5},
    ]
    s = spec(params, design="latin_hypercube", samples=n, seed=3)
    x = np.array(s.points)
    assert sorted(np.floor((x[:, 0] - 1) * n).astype(int)) == list(range(n))
    u = ndtr((x[:, 1] - 100) / 5)
    assert sorted(np.floor(u * n).astype(int)) == list(range(n))


def test_lognormal_quantiles_are_the_closed_form():
    s = spec([{"path": "system.mass", "distribution": "lognormal", "mean": 10, "std": 2}],
             samples=1)  # fmt: skip
    p = s.parameters[0]
    s2 = math.log1p(0.04)
    u = np.array([0.1, 0.5, 0.9])
    expected = np.exp(
        math.log(10)
        - s2 / 2
        + math.sqrt(s2) * np.array([-1.2815515655446004, 0, 1.2815515655446004])
    )
    np.testing.assert_allclose(p.quantile(u), expected, rtol=1e-12)


def test_samples_and_seed_may_be_given_with_the_parameter():
    s = spec([{"path": "system.mass", "distribution": "normal", "mean": 10, "std": 1,
               "samples": 5, "seed": 11}])  # fmt: skip
    assert s.size == 5 and s.seed == 11


def test_the_loader_keeps_the_sweep_table_and_checks_it():
    text = """
[system]
kind = "sdof"
mass = 1
stiffness = 1
[sweep]
outputs = ["system.natural_frequency_rad_s"]
[[sweep.parameter]]
path = "system.mass"
values = [1, 4]
"""
    model = aerovib.loads(text, source="m.toml")
    assert model.sweep["parameter"][0]["values"] == [1, 4]
    assert spec_of(model).size == 2
    result = aerovib.run(model)  # the base case runs as before
    assert result.properties.natural_frequency_rad_s == 1.0
    bad = text.replace('path = "system.mass"', 'path = "system.mas"')
    with pytest.raises(ModelError) as info:
        aerovib.loads(bad, source="m.toml")
    assert str(info.value) == (
        "m.toml: [sweep.parameter.0].path: 'system.mas': 'mas' is not a key of [system] "
        "(did you mean 'mass'?)"
    )


BAD = [
    ({"parameter": []}, "[sweep].parameter: must be an array of tables: write [[sweep.parameter]]"),
    (
        {"parameter": None},
        "[sweep].parameter: is required: one [[sweep.parameter]] table per parameter",
    ),
    ({"desing": "grid"}, "[sweep].desing: unknown key (did you mean 'design'?)"),
    (
        {"design": "sobol"},
        "[sweep].design: must be one of grid, latin_hypercube, random (got 'sobol')",
    ),
    ({"backend": "mpi"}, "[sweep].backend: must be one of serial, processes, dask (got 'mpi')"),
    ({"workers": 0}, "[sweep].workers: must be a positive integer (got 0)"),
    ({"scheduler": "tcp://127.0.0.1:8786"}, "[sweep].scheduler: needs backend = 'dask'"),
    ({"samples": 10}, "[sweep].samples: is for design = 'random' or 'latin_hypercube'"),
    ({"design": "random"}, "[sweep].samples: is required with design = 'random'"),
    (
        {"design": "random", "samples": 2.5},
        "[sweep].samples: must be an integer from 1 to 10,000,000 (got 2.5)",
    ),
    (
        {"design": "random", "samples": 3, "seed": -1},
        "[sweep].seed: must be an integer from 0 to 18,446,744,073,709,551,615 (got -1)",
    ),
    (
        {"outputs": "system.period"},
        "[sweep].outputs: must be a non-empty list of result key paths (got 'system.period')",
    ),
    (
        {"outputs": ["system.perid"]},
        "[sweep].outputs[0]: 'system.perid': 'perid' is not one of the system's properties (did you mean 'period'?)",
    ),
    (
        {"outputs": ["analysis.3.amplitude"]},
        "[sweep].outputs[0]: 'analysis.3.amplitude': the model has no analysis 3",
    ),
    (
        {"outputs": ["amplitude"]},
        "[sweep].outputs[0]: 'amplitude' is not a result key path: start with 'system.' or 'analysis.<i>.'",
    ),
    (
        {"outputs": ["system.period", "system.period"]},
        "[sweep].outputs[1]: 'system.period' is listed twice",
    ),
]


@pytest.mark.parametrize(("table", "message"), BAD, ids=[m.split(":")[0] for _, m in BAD])
def test_sweep_table_errors(table, message):
    table = {"parameter": [{"path": "system.mass", "values": [1]}]} | table
    with pytest.raises(ModelError) as info:
        parse_sweep(table, SDOF)
    assert message in str(info.value).splitlines()


PARAMETER_ERRORS = [
    ({"values": [1]}, "[sweep.parameter.0].path: is required, e.g. 'system.mass'"),
    ({"path": 3, "values": [1]}, "[sweep.parameter.0].path: must be a string (got 3)"),
    (
        {"path": "mass", "values": [1]},
        "[sweep.parameter.0].path: 'mass' is not a key path: start with 'system.' or 'analysis.<index>.'",
    ),
    (
        {"path": "system.kind", "values": ["mdof"]},
        "[sweep.parameter.0].path: 'system.kind': the kind cannot be swept",
    ),
    (
        {"path": "analysis.2.frequency", "values": [1]},
        "[sweep.parameter.0].path: 'analysis.2.frequency': the model has no analysis 2 (1 [[analysis]] tables)",
    ),
    (
        {"path": "analysis.0.frequncy", "values": [1]},
        "[sweep.parameter.0].path: 'analysis.0.frequncy': 'frequncy' is not a key of [analysis.0] (did you mean 'frequency'?)",
    ),
    (
        {"path": "system.stiffness.series.0", "values": [1]},
        "[sweep.parameter.0].path: 'system.stiffness.series.0': the model file has no value at 'system.stiffness.series' to vary",
    ),
    (
        {"path": "system.mass"},
        "[sweep.parameter.0]: give one of values, start and stop, or distribution",
    ),
    (
        {"path": "system.mass", "values": [1], "start": 1},
        "[sweep.parameter.0]: give one of values, start and stop, or distribution (got values and range)",
    ),
    (
        {"path": "system.mass", "values": []},
        "[sweep.parameter.0].values: must be a non-empty list (got [])",
    ),
    (
        {"path": "system.mass", "values": ["1 m"]},
        "[sweep.parameter.0].values[0]: must be a mass in kg or a compatible unit (got 1 m)",
    ),
    (
        {"path": "system.mass", "values": ["heavy"]},
        "[sweep.parameter.0].values[0]: must be a number or 'value unit' for a mass (got 'heavy')",
    ),
    (
        {"path": "system.mass", "values": ["1 kgg"]},
        "[sweep.parameter.0].values[0]: unknown unit 'kgg' (got '1 kgg')",
    ),
    (
        {"path": "system.mass", "values": [1], "num": 3},
        "[sweep.parameter.0].num: does not go with values",
    ),
    (
        {"path": "system.mass", "start": 1, "num": 3},
        "[sweep.parameter.0].stop: is required with a range (start and stop)",
    ),
    (
        {"path": "system.mass", "start": 1, "stop": 2},
        "[sweep.parameter.0].num: is required with a range in a grid",
    ),
    (
        {"path": "system.mass", "start": 1, "stop": 2, "num": 0},
        "[sweep.parameter.0].num: must be an integer from 1 to 10,000,000 (got 0)",
    ),
    (
        {"path": "system.mass", "start": 1, "stop": 1, "num": 3},
        "[sweep.parameter.0].stop: must differ from start (got 1)",
    ),
    (
        {"path": "system.mass", "start": 0, "stop": 2, "num": 3, "spacing": "log"},
        "[sweep.parameter.0].start: start and stop must be positive with spacing = 'log'",
    ),
    (
        {"path": "system.mass", "start": 1, "stop": 2, "num": 3, "spacing": "geometric"},
        "[sweep.parameter.0].spacing: must be one of linear, log (got 'geometric')",
    ),
    (
        {"path": "system.mass", "distribution": "normal", "mean": 1, "std": 0.1},
        "[sweep.parameter.0].distribution: needs design = 'random' or 'latin_hypercube'",
    ),
]


@pytest.mark.parametrize(("entry", "message"), PARAMETER_ERRORS, ids=range(len(PARAMETER_ERRORS)))
def test_parameter_errors(entry, message):
    with pytest.raises(ModelError) as info:
        parse_sweep({"parameter": [entry], "design": "grid"}, SDOF)
    assert message in str(info.value).splitlines()


DISTRIBUTION_ERRORS = [
    (
        {"distribution": "weibull"},
        "[sweep.parameter.0].distribution: must be one of normal, lognormal, uniform (got 'weibull')",
    ),
    (
        {"distribution": "normal", "std": 1},
        "[sweep.parameter.0].mean: is required with distribution = 'normal'",
    ),
    (
        {"distribution": "normal", "mean": 1},
        "[sweep.parameter.0].std: give one of std or cov (the coefficient of variation, std / mean)",
    ),
    (
        {"distribution": "normal", "mean": 1, "std": -1},
        "[sweep.parameter.0].std: must be positive (got -1)",
    ),
    (
        {"distribution": "normal", "mean": 0, "cov": 0.1},
        "[sweep.parameter.0].cov: needs a nonzero mean",
    ),
    (
        {"distribution": "lognormal", "mean": -1, "cov": 0.1},
        "[sweep.parameter.0].mean: must be positive (got -1)",
    ),
    (
        {"distribution": "normal", "mean": 1, "std": 1, "lower": 0},
        "[sweep.parameter.0].lower: is not a setting of the normal distribution",
    ),
    (
        {"distribution": "uniform", "lower": 2},
        "[sweep.parameter.0].upper: is required with distribution = 'uniform'",
    ),
    (
        {"distribution": "uniform", "lower": 2, "upper": 1},
        "[sweep.parameter.0].upper: must exceed lower (got 1)",
    ),
    (
        {"distribution": "uniform", "lower": 1, "upper": 2, "num": 3},
        "[sweep.parameter.0].num: does not go with distribution",
    ),
    (
        {"distribution": "uniform", "lower": "1 m", "upper": 2},
        "[sweep.parameter.0].lower: must be a mass in kg or a compatible unit (got 1 m)",
    ),
    (
        {"start": 1, "stop": 2, "num": 5},
        "[sweep.parameter.0].num: is for a grid; design = 'random' takes [sweep].samples",
    ),
    (
        {"distribution": "normal", "mean": 1, "std": 1, "samples": 4, "seed": 1, "_": 0},
        "[sweep.parameter.0]._: unknown key",
    ),
]


@pytest.mark.parametrize(
    ("entry", "message"), DISTRIBUTION_ERRORS, ids=range(len(DISTRIBUTION_ERRORS))
)
def test_distribution_errors(entry, message):
    table = {"parameter": [{"path": "system.mass", **entry}], "design": "random", "samples": 4}
    with pytest.raises(ModelError) as info:
        parse_sweep(table, SDOF)
    assert message in str(info.value).splitlines()


def test_disagreeing_samples_and_a_path_swept_twice():
    table = {
        "samples": 4,
        "parameter": [
            {"path": "system.mass", "distribution": "normal", "mean": 1, "std": 0.1, "samples": 5},
            {"path": "system.mass", "values": [1, 2]},
        ],
    }
    with pytest.raises(ModelError) as info:
        parse_sweep(table, SDOF)
    lines = str(info.value).splitlines()
    assert "[sweep.parameter.0].samples: disagrees with [sweep].samples (4)" in lines
    assert "[sweep.parameter.1].path: is swept by [sweep.parameter.0]" in lines


def test_a_grid_too_big_to_list():
    table = {"parameter": [{"path": "system.mass", "start": 1, "stop": 2, "num": 10_000},
                           {"path": "system.stiffness", "start": 1, "stop": 2, "num": 10_000}]}  # fmt: skip
    with pytest.raises(
        ModelError, match=r"^\[sweep\]: the grid has 100,000,000 points \(at most 10,000,000\)$"
    ):
        parse_sweep(table, SDOF)
