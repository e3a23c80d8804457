"""Tests of aerovib.elements: springs, dampers, equivalent masses and element forms.

References: Rao, *Mechanical Vibrations*, 6th ed. (R): section 1.7.4 (springs in series and
parallel), 1.9 (dampers), Table 1.1 (spring constants of typical elements), section 1.8.1
(rotational and translational masses coupled), Rayleigh's energy method of chapter 2
(equivalent masses, checked here against their derivation from the static deflection curve).
Closed forms are checked to 1e-12 relative.
"""

from __future__ import annotations

import math
from typing import Literal

import pydantic
import pytest
from hypothesis import given
from hypothesis import strategies as st
from numpy.polynomial import Polynomial
from pydantic.dataclasses import dataclass

from aerovib import elements
from aerovib.elements import (
    FORMS,
    ElementSpec,
    axial_bar,
    beam_second_moment,
    cantilever,
    cantilever_equivalent_mass,
    element_quantity,
    evaluate,
    fixed_fixed_center,
    fixed_fixed_equivalent_mass,
    helical,
    inertia_at_radius,
    parallel,
    series,
    simply_supported_center,
    simply_supported_equivalent_mass,
    spring_equivalent_mass,
    torsion_shaft,
)
from aerovib.errors import ModelError, Problem
from aerovib.schema import problems_from, system

REL = 1e-12


def problems(form, quantity="stiffness", **kwargs) -> list[Problem]:
    with pytest.raises(ModelError) as info:
        evaluate(form, quantity, **kwargs)
    return info.value.problems


def one_problem(form, quantity="stiffness") -> Problem:
    found = problems(form, quantity)
    assert len(found) == 1, found
    return found[0]


BEAM = {"youngs_modulus": "200 GPa", "second_moment": "1e-8 m^4", "length": "1 m"}


# -- combinations: R 1.7.4 (springs), 1.9 (dampers) ------------------------------------------


def test_series_two_springs_closed_form():
    # R 1.7.4: 1/k = 1/k1 + 1/k2 -> 3000 * 6000 / 9000 = 2000 N/m
    assert series(3000, 6000) == pytest.approx(2000.0, rel=REL)
    assert series(1000, 2000, 4000) == pytest.approx(1 / (1 / 1000 + 1 / 2000 + 1 / 4000), rel=REL)


def test_parallel_springs_closed_form():
    # R 1.7.4: k = k1 + k2
    assert parallel(3000, "6 kN/m") == pytest.approx(9000.0, rel=REL)


def test_series_and_parallel_with_units():
    assert series("8 kN/m", "8 kN/m") == pytest.approx(4000.0, rel=REL)
    assert parallel("4 kN/m", "1000 N/m") == pytest.approx(5000.0, rel=REL)
    assert series("2 N*m/rad", "2 N*m/rad") == pytest.approx(1.0, rel=REL)


def test_dampers_combine_like_springs():
    # R 1.9: dampers in parallel add, in series add reciprocally
    assert parallel("100 N*s/m", "50 N*s/m") == pytest.approx(150.0, rel=REL)
    assert series("100 N*s/m", "100 N*s/m") == pytest.approx(50.0, rel=REL)


def test_single_value_is_itself():
    assert series(1234.5) == pytest.approx(1234.5, rel=REL)
    assert parallel("3 kN/m") == pytest.approx(3000.0, rel=REL)


@given(
    k=st.floats(min_value=1e-3, max_value=1e9, allow_nan=False, allow_infinity=False),
    n=st.integers(min_value=1, max_value=50),
)
def test_equal_springs_series_is_k_over_n_parallel_is_n_k(k, n):
    # R 1.7.4 with k1 = ... = kn = k
    assert series(*[k] * n) == pytest.approx(k / n, rel=REL)
    assert parallel(*[k] * n) == pytest.approx(n * k, rel=REL)


def test_combination_errors():
    with pytest.raises(ModelError) as info:
        series()
    assert info.value.problems == [Problem("values", "needs at least one value")]
    with pytest.raises(ModelError) as info:
        parallel("1 kN/m", "1 N*s/m")
    assert info.value.problems[0].key == "values"
    assert "mixes dimensions" in info.value.problems[0].message
    with pytest.raises(ModelError) as info:
        series(1000, -1, "3 kg")
    assert [p.key for p in info.value.problems] == ["values[1]", "values[2]"]
    assert info.value.problems[0].message == "must be positive (got -1)"


# -- stiffness of elastic elements: R Table 1.1 ----------------------------------------------


def test_beam_stiffnesses_closed_form():
    # R Table 1.1: 3EI/L^3, 48EI/L^3, 192EI/L^3 with E I = 2000 N m^2
    ei = 200e9 * 1e-8
    assert cantilever(200e9, 1e-8, 1.0) == pytest.approx(3 * ei / 1.0**3, rel=REL)
    assert simply_supported_center(200e9, 1e-8, 2.0) == pytest.approx(48 * ei / 8.0, rel=REL)
    assert fixed_fixed_center(200e9, 1e-8, 2.0) == pytest.approx(192 * ei / 8.0, rel=REL)
    assert cantilever("200 GPa", "1e-8 m^4", "1000 mm") == pytest.approx(6000.0, rel=REL)


def test_beam_section_by_diameter_and_rectangle():
    # I = pi d^4 / 64 (solid), pi (d^4 - di^4) / 64 (tube), b h^3 / 12 (rectangle)
    solid = math.pi * 0.02**4 / 64
    tube = math.pi * (0.02**4 - 0.015**4) / 64
    rectangle = 0.03 * 0.01**3 / 12
    assert beam_second_moment(diameter="20 mm") == pytest.approx(solid, rel=REL)
    assert beam_second_moment(diameter="20 mm", inner_diameter="15 mm") == pytest.approx(
        tube, rel=REL
    )
    assert beam_second_moment(width="30 mm", height="10 mm") == pytest.approx(rectangle, rel=REL)
    assert beam_second_moment("2e-8 m^4") == pytest.approx(2e-8, rel=REL)
    k = cantilever(70e9, length=0.5, diameter=0.02, inner_diameter=0.015)
    assert k == pytest.approx(3 * 70e9 * tube / 0.5**3, rel=REL)
    k = fixed_fixed_center(70e9, length=0.5, width=0.03, height=0.01)
    assert k == pytest.approx(192 * 70e9 * rectangle / 0.5**3, rel=REL)


def test_torsion_shaft_solid_and_hollow():
    # R Table 1.1 / section 2.3: k_t = G J / L, J = pi (d^4 - di^4) / 32
    solid = 80e9 * (math.pi * 0.01**4 / 32) / 1.0  # = 25 pi N m/rad
    assert torsion_shaft("80 GPa", "1 m", diameter="10 mm") == pytest.approx(solid, rel=REL)
    assert solid == pytest.approx(25 * math.pi, rel=REL)
    hollow = 80e9 * math.pi * (0.02**4 - 0.01**4) / 32 / 0.5
    k = torsion_shaft(80e9, 0.5, diameter=0.02, inner_diameter=0.01)
    assert k == pytest.approx(hollow, rel=REL)
    assert torsion_shaft(80e9, 2.0, polar_moment=1e-8) == pytest.approx(400.0, rel=REL)


def test_helical_spring_hand_value():
    # R Table 1.1: k = G d^4 / (8 n D^3) = 80e9 * 0.005^4 / (8 * 10 * 0.05^3) = 5000 N/m
    assert helical(80e9, 0.005, 0.05, 10) == pytest.approx(5000.0, rel=REL)
    assert helical("80 GPa", "5 mm", "50 mm", 10) == pytest.approx(5000.0, rel=REL)


def test_axial_bar():
    # R Table 1.1: k = E A / L = 200e9 * 1e-4 / 2 = 1e7 N/m
    assert axial_bar("200 GPa", "2 m", area="1 cm^2") == pytest.approx(1e7, rel=REL)
    tube = math.pi * (0.02**2 - 0.01**2) / 4
    k = axial_bar(200e9, 2.0, diameter=0.02, inner_diameter=0.01)
    assert k == pytest.approx(200e9 * tube / 2.0, rel=REL)


def test_element_function_errors_are_collected():
    with pytest.raises(ModelError) as info:
        cantilever(-1, None, None)
    assert info.value.problems == [
        Problem("youngs_modulus", "must be positive (got -1)"),
        Problem("length", "is required"),
        Problem("second_moment", "is required (or give diameter, or width and height)"),
    ]
    with pytest.raises(ModelError) as info:
        torsion_shaft(80e9, 1.0, polar_moment=1e-8, diameter=0.01)
    assert info.value.problems == [
        Problem("diameter", "conflicts with polar_moment; give only one of polar_moment, diameter")
    ]
    with pytest.raises(ModelError, match=r"inner_diameter: must be smaller than diameter"):
        torsion_shaft(80e9, 1.0, diameter="10 mm", inner_diameter="10 mm")
    with pytest.raises(ModelError, match=r"coil_diameter: must be larger than wire_diameter"):
        helical(80e9, 0.05, 0.005, 10)
    with pytest.raises(ModelError, match=r"length: must be a length in m"):
        axial_bar(200e9, "2 kg", area=1e-4)


# -- equivalent masses: Rayleigh's energy method, from the static deflection curves ----------


def kinetic_fraction(shape: Polynomial, upper: float, symmetric: bool) -> float:
    """(1/L) int y(x)^2 dx / y_ref^2 for a unit-length member: the equivalent-mass factor."""
    integral = (shape**2).integ()
    value = integral(upper) - integral(0.0)
    return 2 * value if symmetric else value


def test_spring_equivalent_mass_is_one_third():
    # R ch. 2, Rayleigh's method, effect of the mass of a spring: v(y) = v_end y / l
    fraction = kinetic_fraction(Polynomial([0, 1]), 1.0, symmetric=False)
    assert fraction == pytest.approx(1 / 3, rel=REL)
    assert spring_equivalent_mass(3.0) == pytest.approx(3.0 * fraction, rel=REL)
    assert spring_equivalent_mass("600 g") == pytest.approx(0.2, rel=REL)


def test_cantilever_equivalent_mass_from_tip_load_curve():
    # static curve under a tip load: y / y_tip = (3 s^2 - s^3) / 2, s = x / L -> 33/140
    fraction = kinetic_fraction(Polynomial([0, 0, 1.5, -0.5]), 1.0, symmetric=False)
    assert fraction == pytest.approx(33 / 140, rel=REL)
    assert cantilever_equivalent_mass(2.0) == pytest.approx(2.0 * fraction, rel=REL)


def test_simply_supported_equivalent_mass_from_central_load_curve():
    # static curve under a central load: y / y_mid = 3 s - 4 s^3 on 0 <= s <= 1/2 -> 17/35
    fraction = kinetic_fraction(Polynomial([0, 3, 0, -4]), 0.5, symmetric=True)
    assert fraction == pytest.approx(17 / 35, rel=REL)
    assert simply_supported_equivalent_mass(2.0) == pytest.approx(2.0 * fraction, rel=REL)


def test_fixed_fixed_equivalent_mass_from_central_load_curve():
    # static curve under a central load: y / y_mid = 12 s^2 - 16 s^3 on 0 <= s <= 1/2 -> 13/35
    fraction = kinetic_fraction(Polynomial([0, 0, 12, -16]), 0.5, symmetric=True)
    assert fraction == pytest.approx(13 / 35, rel=REL)
    assert fixed_fixed_equivalent_mass(2.0) == pytest.approx(2.0 * fraction, rel=REL)


def test_inertia_at_radius():
    # R 1.8.1: (1/2) J theta'^2 = (1/2) (J / r^2) x'^2 with x = r theta
    assert inertia_at_radius("0.5 kg*m^2", "0.5 m") == pytest.approx(2.0, rel=REL)
    assert inertia_at_radius(0.9, 0.3) == pytest.approx(0.9 / 0.09, rel=REL)


def test_equivalent_mass_errors():
    with pytest.raises(ModelError) as info:
        cantilever_equivalent_mass("-1 kg")
    assert info.value.problems == [Problem("beam_mass", "must be positive (got -1 kg)")]
    with pytest.raises(ModelError, match=r"spring_mass: must be a mass in kg"):
        spring_equivalent_mass("1 m")
    with pytest.raises(ModelError) as info:
        inertia_at_radius("1 kg", 0)
    assert [p.key for p in info.value.problems] == ["inertia", "radius"]


# -- evaluate: model-file forms (docs/user-guide.md, element forms) ----------------------------------------


def test_plain_values_and_their_dimension():
    assert evaluate(4000, "stiffness") == (4000.0, None)
    assert evaluate("4000", "stiffness") == (4000.0, None)
    assert evaluate("4 kN/m", "stiffness") == (4000.0, "stiffness")
    assert evaluate("3 N*m/rad", "stiffness") == (3.0, "rotational_stiffness")
    assert evaluate("20 N*s/m", "damping") == (20.0, "damping")
    assert evaluate("2 N*m*s/rad", "damping") == (2.0, "rotational_damping")
    assert evaluate("22 lb", "mass")[1] == "mass"
    assert evaluate("2 kg*m^2", "mass") == (2.0, "inertia")


def test_design_example_series():
    # docs/user-guide.md, element forms: { series = ["8 kN/m", "8 kN/m"] } -> 4 kN/m
    assert evaluate({"series": ["8 kN/m", "8 kN/m"]}, "stiffness") == (4000.0, "stiffness")


def test_nested_series_and_parallel():
    # k = 1 / (1/k_a + 1/(k_b + k_c)) with k_a = 6000 (cantilever), k_b = 1000, k_c = 2000
    form = {"series": [{"cantilever": BEAM}, {"parallel": ["1 kN/m", {"series": [4000, 4000]}]}]}
    value, dimension = evaluate(form, "stiffness")
    assert value == pytest.approx(1 / (1 / 6000 + 1 / 3000), rel=REL)
    assert dimension == "stiffness"


def test_dimension_propagates_from_one_item():
    assert evaluate({"parallel": [1000, 2000]}, "stiffness") == (3000.0, None)
    assert evaluate({"parallel": [1000, "2 kN/m"]}, "stiffness") == (3000.0, "stiffness")
    shaft = {"shear_modulus": "80 GPa", "diameter": "10 mm", "length": "1 m"}
    value, dimension = evaluate({"series": [{"torsion_shaft": shaft}, 25 * math.pi]}, "stiffness")
    assert value == pytest.approx(12.5 * math.pi, rel=REL)
    assert dimension == "rotational_stiffness"


def test_every_stiffness_form_matches_its_function():
    shaft = {"shear_modulus": "80 GPa", "length": "1 m", "diameter": "20 mm"}
    shaft["inner_diameter"] = "10 mm"
    coil = {"shear_modulus": 80e9, "wire_diameter": 0.005, "coil_diameter": 0.05}
    coil["active_turns"] = 10
    bar = {"youngs_modulus": 200e9, "length": 2, "diameter": 0.01}
    rect = {"youngs_modulus": 70e9, "length": 0.5, "width": 0.03, "height": 0.01}
    cases = [
        ({"cantilever": BEAM}, cantilever(**BEAM), "stiffness"),
        ({"simply_supported_center": rect}, simply_supported_center(**rect), "stiffness"),
        ({"fixed_fixed_center": rect}, fixed_fixed_center(**rect), "stiffness"),
        ({"helical": coil}, 5000.0, "stiffness"),
        ({"axial_bar": bar}, 200e9 * math.pi * 0.01**2 / 4 / 2, "stiffness"),
        (
            {"torsion_shaft": shaft},
            80e9 * math.pi * (0.02**4 - 0.01**4) / 32,
            "rotational_stiffness",
        ),
    ]
    for form, expected, dimension in cases:
        value, got = evaluate(form, "stiffness")
        assert value == pytest.approx(expected, rel=REL), form
        assert got == dimension


def test_damping_forms():
    assert evaluate({"parallel": ["100 N*s/m", 50]}, "damping") == (150.0, "damping")
    assert evaluate({"series": [100, 100]}, "damping") == (50.0, None)


def test_mass_forms():
    # m = M + m_s/3 + 33/140 m_b + 17/35 m_b + 13/35 m_b + J/r^2
    form = {
        "sum": [
            "10 kg",
            {"spring": "3 kg"},
            {"cantilever": 1.4},
            {"simply_supported": 3.5},
            {"fixed_fixed": 3.5},
            {"inertia_at_radius": {"inertia": "0.5 kg*m^2", "radius": "0.5 m"}},
        ]
    }
    value, dimension = evaluate(form, "mass")
    assert value == pytest.approx(10 + 1 + 0.33 + 1.7 + 1.3 + 2, rel=REL)
    assert dimension == "mass"
    assert evaluate({"sum": ["1 kg*m^2", 2]}, "mass") == (3.0, "inertia")


def test_forms_table():
    assert FORMS["damping"] == ("series", "parallel")
    assert "torsion_shaft" in FORMS["stiffness"]
    assert set(FORMS["mass"]) == {
        "sum",
        "spring",
        "cantilever",
        "simply_supported",
        "fixed_fixed",
        "inertia_at_radius",
    }


def test_allow_negative_applies_to_the_top_level_value_only():
    assert evaluate("-3 N/m", "stiffness", allow_negative=True) == (-3.0, "stiffness")
    assert evaluate(0, "damping", allow_negative=True) == (0.0, None)
    found = problems({"series": [-3, 1]}, allow_negative=True)
    assert found == [Problem("series[0]", "must be positive (got -3)")]


# -- evaluate: every error path ---------------------------------------------------------------


def test_negative_value_inside_a_form_names_its_path():
    beam = dict(BEAM, length="-1 m")
    p = one_problem({"series": ["1 kN/m", {"cantilever": beam}]})
    assert p == Problem("series[1].cantilever.length", "must be positive (got -1 m)")


def test_negative_top_level_value():
    assert one_problem("-3 N/m") == Problem("", "must be positive (got -3 N/m)")
    assert one_problem(0, "mass") == Problem("", "must be positive (got 0)")


def test_wrong_unit():
    p = one_problem("10 kg")
    assert p == Problem(
        "", "must be a stiffness in N/m or a rotational stiffness in N m/rad (got 10 kg)"
    )
    p = one_problem({"cantilever": dict(BEAM, youngs_modulus="200 m")})
    assert p.key == "cantilever.youngs_modulus"
    assert p.message == "must be a modulus (pressure) in Pa or a compatible unit (got 200 m)"
    assert one_problem("3 N", "mass").message.startswith("must be a mass in kg or a mass moment")


def test_unknown_unit_and_not_a_number():
    assert one_problem("10 blorps").message.startswith("unknown unit 'blorps'")
    assert one_problem(True) == Problem("", "must be a number or a string 'value unit' (got True)")
    assert one_problem([1, 2]).message.startswith("must be a value or a one-key table")


def test_unknown_key_with_suggestion():
    beam = {"youngs_modulu": "200 GPa", "second_moment": 1e-8, "length": 1}
    assert problems({"cantilever": beam}) == [
        Problem("cantilever.youngs_modulu", "unknown key (did you mean 'youngs_modulus'?)"),
        Problem("cantilever.youngs_modulus", "is required"),
    ]


def test_unknown_form_with_and_without_suggestion():
    assert one_problem({"seires": [1]}) == Problem("seires", "unknown key (did you mean 'series'?)")
    p = one_problem({"spaghetti": [1]}, "damping")
    assert p == Problem("spaghetti", "unknown key; a damping form is one of series, parallel")


def test_mixed_dimensions():
    p = one_problem({"parallel": ["1 kN/m", {"series": ["1 N*m/rad", 2]}]})
    assert p.key == "parallel"
    assert p.message == (
        "mixes translational and rotational items ([0] is a translational stiffness (N/m), "
        "[1] is a rotational stiffness (N m/rad)); use one kind"
    )
    assert one_problem({"sum": ["1 kg", "1 kg*m^2"]}, "mass").key == "sum"


def test_empty_list_and_not_a_list():
    assert one_problem({"series": []}) == Problem(
        "series", "needs at least one item (got an empty list)"
    )
    assert one_problem({"parallel": "1 kN/m"}) == Problem(
        "parallel", "must be a list of stiffness values or forms (got 1 kN/m)"
    )


def test_zero_key_and_two_key_tables_list_the_forms():
    allowed = ", ".join(FORMS["stiffness"])
    assert one_problem({}) == Problem(
        "",
        f"a stiffness form is a table with exactly one key, one of {allowed} (got an empty table)",
    )
    p = one_problem({"parallel": [{"series": [1], "parallel": [2]}]})
    assert p.key == "parallel[0]"
    assert p.message.endswith("(got keys 'series', 'parallel')")
    assert "one of series, parallel" in one_problem({}, "damping").message


def test_damping_form_with_cantilever():
    assert one_problem({"cantilever": BEAM}, "damping") == Problem(
        "cantilever",
        "'cantilever' is a stiffness form, not a damping one; a damping form is one of "
        "series, parallel",
    )
    assert one_problem({"spring": "1 kg"}).message.startswith("'spring' is a mass form")


def test_form_body_not_a_table():
    p = one_problem({"helical": "5 kN/m"})
    assert p.key == "helical"
    assert p.message.startswith("must be a table of shear_modulus, wire_diameter")


def test_missing_keys_and_section_rules():
    assert problems({"helical": {}}) == [
        Problem(f"helical.{key}", "is required")
        for key in ("shear_modulus", "wire_diameter", "coil_diameter", "active_turns")
    ]
    beam = {"youngs_modulus": 1, "length": 1, "width": "1 cm"}
    assert problems({"cantilever": beam}) == [Problem("cantilever.height", "is required")]
    beam = dict(BEAM, inner_diameter="1 mm")
    assert problems({"cantilever": beam}) == [
        Problem(
            "cantilever.inner_diameter",
            "conflicts with second_moment; give only one of second_moment, diameter, "
            "width and height",
        )
    ]
    shaft = {"shear_modulus": 1, "length": 1, "diameter": "10 mm", "inner_diameter": "12 mm"}
    assert problems({"torsion_shaft": shaft}) == [
        Problem(
            "torsion_shaft.inner_diameter", "must be smaller than diameter (got 12 mm >= 10 mm)"
        )
    ]
    bar = {"youngs_modulus": 1, "length": 1}
    assert problems({"axial_bar": bar}) == [
        Problem("axial_bar.area", "is required (or give diameter)")
    ]


def test_every_problem_in_the_tree_is_collected():
    form = {
        "series": [
            -1,
            {"parallel": [{"cantilever": {"youngs_modulus": "1 kg", "length": 1}}, []]},
            {"helical": {"shear_modulus": 1, "wire_diameter": 1, "coil_diameter": 2}},
        ]
    }
    assert [p.key for p in problems(form)] == [
        "series[0]",
        "series[1].parallel[0].cantilever.youngs_modulus",
        "series[1].parallel[0].cantilever.second_moment",
        "series[1].parallel[1]",
        "series[2].helical.active_turns",
    ]


def test_unknown_quantity_is_a_programming_error():
    with pytest.raises(ValueError, match="quantity must be one of"):
        evaluate(1.0, "stiffnes")
    with pytest.raises(ValueError, match="quantity must be one of"):
        element_quantity("weight")


# -- element_quantity: the pydantic field type -----------------------------------------------


@dataclass
class Oscillator:
    coordinate: Literal["translation", "rotation"] = "translation"
    stiffness: element_quantity("stiffness") = 1.0
    damping: element_quantity("damping", allow_negative=True) | None = None
    mass: element_quantity("mass") = 1.0


def errors_of(**kwargs) -> list[Problem]:
    with pytest.raises(pydantic.ValidationError) as info:
        Oscillator(**kwargs)
    return problems_from(info.value)


def test_element_field_evaluates_forms():
    o = Oscillator(stiffness={"series": ["8 kN/m", "8 kN/m"]}, mass={"sum": [1, {"spring": 3}]})
    assert (o.stiffness, o.mass, o.damping) == (4000.0, 2.0, None)
    shaft = {"shear_modulus": "80 GPa", "diameter": "10 mm", "length": "1 m"}
    o = Oscillator(coordinate="rotation", stiffness={"torsion_shaft": shaft}, mass="2 kg*m^2")
    assert o.stiffness == pytest.approx(25 * math.pi, rel=REL)
    assert o.damping is None


def test_plain_number_fits_both_coordinates():
    assert Oscillator(coordinate="rotation", stiffness=5, mass=2).stiffness == 5.0
    assert Oscillator(coordinate="translation", stiffness=5, mass=2).stiffness == 5.0


def test_allow_negative_field():
    assert Oscillator(damping="-0.5 N*s/m").damping == -0.5
    assert errors_of(stiffness=-1) == [Problem("stiffness", "must be positive (got -1)")]


def test_translational_form_in_a_rotational_system():
    beam_form = {"cantilever": BEAM}
    assert errors_of(coordinate="rotation", stiffness=beam_form, mass=1) == [
        Problem(
            "stiffness",
            "a cantilever gives a translational stiffness (N/m); coordinate = 'rotation' needs a "
            "rotational one (N m/rad)",
        )
    ]
    assert errors_of(coordinate="rotation", mass="3 kg") == [
        Problem(
            "mass",
            "'3 kg' is a mass (kg); coordinate = 'rotation' needs a mass moment of inertia "
            "(kg m^2)",
        )
    ]
    assert errors_of(damping="2 N*m*s/rad") == [
        Problem(
            "damping",
            "'2 N*m*s/rad' is a rotational damping coefficient (N m s/rad); coordinate = "
            "'translation' needs a translational one (N s/m)",
        )
    ]


def test_field_problem_keys_are_sub_paths_and_none_is_lost():
    beam = dict(BEAM, length="-1 m")
    form = {"series": [{"cantilever": beam}, {"parallel": []}]}
    assert errors_of(stiffness=form) == [
        Problem(
            "stiffness.series[0].cantilever.length",
            "must be positive (got -1 m); series[1].parallel: needs at least one item "
            "(got an empty list)",
        )
    ]


def test_field_inside_an_aerovib_system_raises_model_error():
    @system
    class Mount:
        coordinate: Literal["translation", "rotation"] = "translation"
        stiffness: element_quantity("stiffness")

    assert Mount(stiffness="4 kN/m").stiffness == 4000.0
    with pytest.raises(ModelError) as info:
        Mount(stiffness={"parallel": ["1 kN/m", {"cantilever": dict(BEAM, lenght=1)}]})
    assert info.value.problems == [
        Problem("stiffness.parallel[1].cantilever.lenght", "unknown key (did you mean 'length'?)")
    ]


def test_field_metadata_and_json_schema():
    annotation = element_quantity("stiffness")
    assert annotation.__metadata__[-1] == ElementSpec("stiffness", "coordinate", False)
    schema = pydantic.TypeAdapter(annotation).json_schema()
    assert schema["x-element"] == "stiffness"
    assert schema["x-dimension"] == ["stiffness", "rotational_stiffness"]
    assert schema["x-forms"] == list(FORMS["stiffness"])


def test_module_exports_exist():
    for name in elements.__all__:
        assert hasattr(elements, name), name


def test_the_formulas_import_neither_pydantic_nor_the_schema():
    """The springs, masses and combinations are formulas: the model-file grammar and the
    pydantic field type import them, never the reverse (read with ast: nothing runs)."""
    import ast
    from pathlib import Path

    package = Path(elements.__file__).parent
    formulas = ("inputs", "sections", "springs", "masses", "combinations")
    for name in formulas:
        tree = ast.parse((package / f"{name}.py").read_text())
        found = set()
        for node in ast.walk(tree):
            if isinstance(node, ast.Import):
                found.update(a.name for a in node.names)
            elif isinstance(node, ast.ImportFrom):
                found.add("." * node.level + (node.module or ""))
        assert not any(m.split(".")[0] == "pydantic" for m in found), (name, found)
        below = {m.lstrip(".").removeprefix("aerovib.") for m in found}
        assert not below & {"schema", "grammar", "field"}, (name, found)
