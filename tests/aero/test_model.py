"""The model contract (aerovib.aero.model.AeroelasticModel): both models implement every
member, the phenomenon functions serve both through one function each, and the old names
are deprecated aliases that name the new ones."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

from aerovib import ModelError
from aerovib.aero import TypicalSection
from aerovib.aero.flutter import flutter
from aerovib.aero.model import AeroelasticModel, default_speed_max
from aerovib.aero.random import buffet, gust
from aerovib.aero.static import divergence, reversal
from aerovib.model.registry import ANALYSES

SECTION = TypicalSection(
    semichord=1, a=-0.2, x_theta=0.1, mu=20, r2=0.24, sigma=0.4, omega_theta=1, flap_hinge=0.6
)


def _members(protocol: type) -> set[str]:
    names = set(vars(protocol)) | set(getattr(protocol, "__annotations__", {}))
    return {n for n in names if not n.startswith("_")}


@pytest.mark.parametrize("model", ["section", "wing"])
def test_both_models_implement_every_member_of_the_contract(model, goland_wing):
    system = SECTION if model == "section" else goland_wing
    missing = [name for name in _members(AeroelasticModel) if not hasattr(system, name)]
    assert missing == []
    n = len(system.coordinates)
    assert system.mass_matrix.shape == system.stiffness_matrix.shape == (n, n)
    assert system.gust_force(np.array([0.1, 1.0])).shape == (2, n)
    assert system.buffet_force().shape == (n,)
    assert system.sensor().shape == (2, n)
    assert system.aerodynamics(control=True)(np.array([0.3])).shape == (1, n, n + 1)


def test_one_default_speed_range_for_every_model(goland_wing):
    # 3 b omega_ref sqrt(mu r^2): the section's own inputs (H&P chapter 3: its divergence
    # speed scale), the wing's mean section
    assert default_speed_max(SECTION) == pytest.approx(3 * math.sqrt(20 * 0.24), rel=1e-14)
    w = goland_wing
    mu = 35.71 / (math.pi * 1.225 * (1.8288 / 2) ** 2)
    r2 = 8.64 / (35.71 * (1.8288 / 2) ** 2)
    expected = 3 * w.reference_semichord * w.reference_frequency * math.sqrt(mu * r2)
    assert default_speed_max(w) == pytest.approx(expected, rel=1e-12)


@pytest.mark.parametrize("kind", ["divergence", "reversal", "flutter", "gust", "buffet"])
def test_each_kind_points_at_one_function_for_both_systems(kind):
    assert ANALYSES["typical_section"].path(kind) == ANALYSES["wing"].path(kind)
    assert ANALYSES["typical_section"][kind] is ANALYSES["wing"][kind]


def test_a_wing_key_given_to_a_section_is_refused():
    with pytest.raises(ModelError, match=r"^accuracy: is a wing's key"):
        flutter(SECTION, accuracy=1e-6)
    with pytest.raises(ModelError, match=r"^accuracy: is a wing's key"):
        gust(SECTION, speed=1.0, accuracy=1e-3)


def test_methods_call_the_phenomenon_functions(goland_wing):
    assert SECTION.divergence().divergence_speed == divergence(SECTION).divergence_speed
    assert SECTION.reversal().reversal_speed == reversal(SECTION).reversal_speed
    r = SECTION.flutter(method="p", aerodynamics="steady", speed_max=3)
    assert r.flutter_speed_ratio == pytest.approx(1.8425, abs=5e-5)  # H&P chapter 5
    b = SECTION.buffet(speed=0.5, frequencies=[0.1, 2.0], psd=[1.0, 1.0])
    assert b.rms == buffet(SECTION, speed=0.5, frequencies=[0.1, 2.0], psd=[1.0, 1.0]).rms
    for name in ("gust", "buffet", "servo", "simulate", "flutter", "divergence", "reversal"):
        assert callable(getattr(goland_wing, name)) and callable(getattr(SECTION, name))


@pytest.mark.parametrize(
    ("module", "old", "new"),
    [
        ("aerovib.aero", "flutter_analysis", "aerovib.aero.flutter.flutter"),
        ("aerovib.aero.section", "flutter_analysis", "aerovib.aero.flutter.flutter"),
        ("aerovib.aero.wing", "wing_flutter", "aerovib.aero.flutter.flutter"),
        ("aerovib.aero.wing", "wing_divergence", "aerovib.aero.static.divergence"),
        ("aerovib.aero.wing", "wing_reversal", "aerovib.aero.static.reversal"),
        ("aerovib.aero.wing", "PointMass", "aerovib.aero.wing_structure.ConcentratedMass"),
        ("aerovib.aero.gust", "section_gust", "aerovib.aero.random.gust"),
        ("aerovib.aero.gust", "wing_buffet", "aerovib.aero.random.buffet"),
        ("aerovib.aero.gust", "sears_function", "aerovib.aero.spectra.sears_function"),
        ("aerovib.aero.flutter", "pk_sweep", "aerovib.aero.sweeps.pk_sweep"),
        ("aerovib.aero.servo", "to_statespace", "aerovib.aero.control.to_statespace"),
        ("aerovib.aero.static", "reversal_pressures", "aerovib.aero.roots.positive_roots"),
        (
            "aerovib.aero.section",
            "StructuralDamping",
            "aerovib.aero.aerodynamics.StructuralDamping",
        ),
        (
            "aerovib.aero.flutter",
            "AeroelasticSystem",
            "aerovib.aero.aerodynamics.AeroelasticSystem",
        ),
    ],
)
def test_old_names_are_deprecated_aliases_of_the_new(module, old, new):
    import importlib

    mod = importlib.import_module(module)
    with pytest.warns(DeprecationWarning, match=f"{module}.{old} is deprecated: use {new}"):
        alias = getattr(mod, old)
    where, name = new.rsplit(".", 1)
    assert alias is getattr(importlib.import_module(where), name)


@pytest.mark.parametrize(
    ("old", "new"),
    [
        ("mu_value", "mass_ratio"),
        ("r2_value", "gyration_ratio"),
        ("x_theta_value", "center_of_gravity_offset"),
        ("omega_theta_value", "pitch_frequency"),
    ],
)
def test_section_value_twins_are_deprecated(old, new):
    with pytest.warns(DeprecationWarning, match=f"TypicalSection.{old} is deprecated"):
        value = getattr(SECTION, old)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert value == getattr(SECTION, new)
