"""The mdof package's names: one module per idea, every old import path kept, one method per
analysis kind of the model file, and the deprecated names of the result classes."""

import importlib
import inspect
from pathlib import Path

import numpy as np
import pytest

import aerovib.mdof
from aerovib.mdof import MDOF
from aerovib.model.registry import ANALYSES

OLD_RESPONSE_NAMES = [  # aerovib.mdof.response's __all__ before the split
    "BaseAcceleration",
    "DofSelection",
    "ForceHistory",
    "ForcedResponse",
    "FrequencyResponse",
    "MDOFFreeResponse",
    "Receptance",
    "dof_indices",
    "dof_values",
    "forced_response",
    "free_vibration",
    "frequency_response",
    "harmonic_response",
    "harmonic_solve",
    "modal_free_response",
    "receptance",
    "receptance_direct",
    "receptance_estimated",
    "receptance_modal",
    "residual_flexibility",
    "support_load",
    "support_motion",
    "time_response",
    "truncation_bound",
    "modal_basis",
    "ModalBasis",
    "coupled_modal_response",
    "MODAL_MAX",
]


def test_every_old_response_name_imports_from_its_old_place():
    response = importlib.import_module("aerovib.mdof.response")
    for name in OLD_RESPONSE_NAMES:
        assert getattr(response, name) is not None, name


def test_every_public_name_of_the_package_imports():
    for name in aerovib.mdof.__all__:
        assert getattr(aerovib.mdof, name) is not None, name


@pytest.mark.parametrize(
    ("old", "new"),
    [("HarmonicResponse", "MDOFHarmonicResponse"), ("TimeResponse", "MDOFTimeResponse")],
)
@pytest.mark.parametrize("where", ["aerovib.mdof", "aerovib.mdof.response"])
def test_the_old_class_names_warn_and_give_the_new_classes(old, new, where):
    module = importlib.import_module(where)
    with pytest.warns(DeprecationWarning, match=f"use aerovib.mdof.{new}"):
        found = getattr(module, old)
    assert found is getattr(aerovib.mdof, new)


def test_no_mdof_result_class_shares_a_name_with_an_sdof_one():
    import aerovib.sdof

    sdof = {n for n in dir(aerovib.sdof) if inspect.isclass(getattr(aerovib.sdof, n, None))}
    mdof = {n for n in aerovib.mdof.__all__ if inspect.isclass(getattr(aerovib.mdof, n))}
    assert not sdof & mdof


def test_no_module_of_the_package_is_over_800_lines():
    folder = Path(aerovib.mdof.__file__).parent
    long = {p.name: n for p in folder.glob("*.py") if (n := len(p.read_text().splitlines())) > 800}
    assert not long, long


# kinds of the approximate methods live in aerovib.approx, which imports mdof: a method on MDOF
# would import approx in a circle (tests/test_layering.py); aerovib.<kind>(system) serves them
APPROXIMATE = {"rayleigh", "dunkerley", "rayleigh_ritz", "matrix_iteration", "compare_methods"}


def test_a_method_for_every_kind_of_the_mdof_analyses():
    kinds = set(ANALYSES["mdof"]) - APPROXIMATE
    missing = [kind for kind in sorted(kinds) if not callable(getattr(MDOF, kind, None))]
    assert not missing, missing


def _two_storey():
    return MDOF(
        masses=[1.0, 1.0],
        springs=[
            {"between": [0, "ground"], "stiffness": 200.0},
            {"between": [0, 1], "stiffness": 100.0},
        ],
        damping={"modal": [0.05, 0.05]},
    )


def test_the_methods_call_the_analyses_of_the_model_file():
    s = _two_storey()
    pulse = {"pulse": "half_sine", "amplitude": 10.0, "duration": 0.1}
    by_method = s.forcing(force=pulse, dof=1, duration=2.0)
    by_function = ANALYSES["mdof"]["forcing"](_two_storey(), force=pulse, dof=1, duration=2.0)
    np.testing.assert_array_equal(by_method.displacement, by_function.displacement)
    ground = {"pulse": "half_sine", "amplitude": 3.0, "duration": 0.1}
    spectrum = s.shock_spectrum(base_acceleration=ground)
    again = ANALYSES["mdof"]["shock_spectrum"](_two_storey(), base_acceleration=ground)
    np.testing.assert_array_equal(spectrum.peak_time_history, again.peak_time_history)


def test_every_analysis_names_mdof_as_its_system():
    """The first parameter's annotation is what the wrong-system TypeError names."""
    for kind in set(ANALYSES["mdof"]) - APPROXIMATE:
        function = ANALYSES["mdof"][kind]
        function = getattr(function, "function", function)
        first = next(iter(inspect.signature(function, eval_str=True).parameters.values()))
        assert first.annotation is MDOF, (kind, first.annotation)
