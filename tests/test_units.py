"""Quantity parsing: SI numbers, "value unit" strings, the dimension check, pint's 2 pi trap."""

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from aerovib import ModelError, to_si, ureg
from aerovib.units import DIMENSIONS


@pytest.mark.parametrize(
    ("text", "dimension", "expected"),
    [
        ("4 kN/m", "stiffness", 4000.0),
        ("10 mm", "length", 0.01),
        ("22.046226218 lb", "mass", 10.0),
        ("2 deg", "angle", math.radians(2)),
        ("10 Hz", "frequency", 20 * math.pi),  # cycles per second: 2 pi f rad/s
        ("2 kHz", "frequency", 4000 * math.pi),
        ("60 rpm", "frequency", 2 * math.pi),  # one revolution per second
        ("1 cycle/s", "frequency", 2 * math.pi),
        ("30 rad/s", "frequency", 30.0),
        ("80 GPa", "modulus", 80e9),
        ("5 %", "dimensionless", 0.05),
        ("1.5e3 N*m/rad", "rotational_stiffness", 1500.0),
        ("  7   kg  ", "mass", 7.0),
        (3, "mass", 3.0),
        (2.5, "length", 2.5),
    ],
)
def test_conversions(text, dimension, expected):
    assert to_si(text, dimension) == pytest.approx(expected, rel=1e-9)


def test_pint_quantity_accepted():
    assert to_si(ureg.Quantity(3, "kN/m"), "stiffness") == pytest.approx(3000.0)


@pytest.mark.parametrize(
    ("value", "message"),
    [
        ("3 m", "must be a mass in kg or a compatible unit (got 3 m)"),
        ("10 kgs", "unknown unit 'kgs' (got '10 kgs')"),
        ("abc", "must be a number with an optional unit"),
        (float("nan"), "must be finite (got nan)"),
        (float("inf"), "must be finite (got inf)"),
        ("1e999 kg", "must be finite"),
        ("nan kg", "must be a number with an optional unit"),
        (True, "must be a number or a string 'value unit' (got True)"),
        ([1, 2], "must be a number or a string"),
        ("2 kg; import os", "is not a unit"),
        ("__import__('os')", "must be a number with an optional unit"),
    ],
)
def test_errors_name_the_key_and_rule(value, message):
    with pytest.raises(ModelError) as info:
        to_si(value, "mass", key="[system].mass")
    assert str(info.value) == f"[system].mass: {message}" or message in str(info.value)
    assert str(info.value).startswith("[system].mass: ")


def test_rules():
    with pytest.raises(ModelError, match=r"must be positive \(got -1 kg\)"):
        to_si("-1 kg", "mass", rule="positive")
    with pytest.raises(ModelError, match="must not be negative"):
        to_si(-0.5, "length", rule="nonnegative")
    assert to_si(0, "length", rule="nonnegative") == 0.0


@given(st.floats(1e-6, 1e6))
def test_unit_round_trip(x):
    """A value written in another unit comes back as the same SI value."""
    assert to_si(f"{x / 1000!r} kN/m", "stiffness") == pytest.approx(x, rel=1e-12)
    assert to_si(f"{x!r} Hz", "frequency") == pytest.approx(2 * math.pi * x, rel=1e-12)
    assert to_si(f"{x * 60!r} rpm", "frequency") == pytest.approx(2 * math.pi * x, rel=1e-12)


# -- aerovib's grammar of "value unit": nothing reaches pint's expression evaluator ---------


@pytest.mark.parametrize(
    ("text", "dimension", "expected"),
    [
        ("5 kN·m", "torque", 5000.0),
        ("5 kN m", "torque", 5000.0),
        ("5 kg*m**2", "inertia", 5.0),
        ("5 kg m^2", "inertia", 5.0),
        ("5 kg m²", "inertia", 5.0),
        ("5 m ^ 2", "area", 5.0),
        ("3 N s/m", "damping", 3.0),  # pint's reading, left to right: (N / m) s
        ("3 N/m s", "damping", 3.0),
        ("1.5 1/s", "frequency", 1.5),
        ("4 m^-2 m^3", "length", 4.0),
        ("2 m^(-1) m^2", "length", 2.0),
        ("-3e-2 kN/mm", "stiffness", -30000.0),
        (".5 %", "dimensionless", 0.005),
        ("0.1 kg/kg", "dimensionless", 0.1),  # a ratio of like units
        ("7 in", "length", 7 * 0.0254),
    ],
)
def test_the_grammar_reads_what_pint_would(text, dimension, expected):
    assert to_si(text, dimension) == pytest.approx(expected, rel=1e-12)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("5 N/m^9^9^9", "chained exponents (a^b^c) are not allowed"),  # 9^387420489 in pint
        ("5 N/m**9**9", "chained exponents"),
        ("5 N/m^13", "exponents are at most 12 in magnitude"),
        ("5 N/m^99999999999999", "exponents are at most 12 in magnitude"),
        ("5 (N^6)^6", "exponents are at most 12 in magnitude"),  # combined: N^36
        ("5 N/m^0.5", "unexpected '.'"),
        ("5 N/(m*s)^-1", "must be a stiffness in N/m"),  # N / (m s)^-1 = N m s
        ("5 N/m^x", "an exponent must be an integer"),
        ("(2 + 3) * kg / 5", "must be a number with an optional unit"),  # pint: 1 kg
        ("5 kg / 5", "a number inside a unit can only be 1"),
        ("5 ((((((N))))))", "parentheses nest at most 4 deep"),
        ("5 (N/m", "unbalanced parentheses"),
        ("5 N/", "it ends too early"),
        ("5 N m; import os", "unexpected ';'"),
        ("5 __import__", "unknown unit '__import__'"),
        ("5 N[0]", "unexpected '['"),
        ("inf N/m", "must be a number with an optional unit"),
        ("nan", "must be a number with an optional unit"),
        ("1e999 N/m", "must be finite"),
        ("5 " + "m*" * 60 + "m", "is too long for a number with a unit (at most 100 characters)"),
    ],
)
def test_the_grammar_refuses_with_the_reason(text, message):
    with pytest.raises(ModelError) as info:
        to_si(text, "stiffness", key="[system].stiffness")
    assert message in str(info.value)
    assert str(info.value).startswith("[system].stiffness: ")
    assert "\n" not in str(info.value)


def test_a_huge_value_is_not_echoed():
    """A 1 MB value is refused before it is read, and the message shows 80 characters."""
    with pytest.raises(ModelError) as info:
        to_si("1" * 1_000_000 + " kg", "mass", key="mass")
    assert len(str(info.value)) < 250 and "1000003 characters" in str(info.value)


def test_prefix_overflow_is_a_model_error():
    """(1e30 m)^12 / (1e-30 m)^12 = 1e720: beyond float64, refused without a warning."""
    with pytest.raises(ModelError, match="out of the range of a float64"):
        to_si("5 Qm^12 / qm^12", "dimensionless")


def test_rev_per_min_is_rpm():
    """pint's revolution (rev, turn, cycle) is 2 pi rad: 1750 rev/min = 1750 2 pi / 60 rad/s."""
    expected = 183.2595714594046
    assert 1750 * 2 * math.pi / 60 == pytest.approx(expected, rel=1e-15)
    for text in ("1750 rev/min", "1750 rpm", "1750 revolution/minute", "1750 turn/min"):
        assert to_si(text, "frequency") == pytest.approx(expected, rel=1e-12)
    assert to_si("1750 rev", "angle") == pytest.approx(1750 * 2 * math.pi, rel=1e-12)
    assert to_si("1 Hz", "frequency") == pytest.approx(to_si("60 rev/min", "frequency"))


@pytest.mark.parametrize("text", ["6 deg", "0.1 rad", "1 rev", "2 sr", "3 deg/rad/rad"])
def test_a_ratio_is_not_an_angle(text):
    """pint counts the radian as dimensionless; a damping ratio of 6 deg is refused."""
    with pytest.raises(
        ModelError, match=r"^damping_ratio: must be dimensionless, not an angle: a plain"
    ):
        to_si(text, "dimensionless", key="damping_ratio")


@pytest.mark.parametrize("text", ["5 %", "2 kg/kg", "3", "0.5 m/m"])
def test_an_angle_is_an_angle(text):
    with pytest.raises(ModelError, match=r"^phase: must be an angle in rad"):
        to_si(text if text != "3" else "3 m", "angle", key="phase")
    assert to_si("30 deg", "angle") == pytest.approx(math.pi / 6, rel=1e-12)
    assert to_si("3 rad/rad", "dimensionless") == 3.0  # the radians cancel


def test_a_damping_ratio_in_degrees_names_the_key_in_a_model():
    from aerovib.model.loader import loads

    text = '[system]\nkind = "sdof"\nmass = 1\nstiffness = 1\ndamping_ratio = "6 deg"\n'
    with pytest.raises(ModelError, match=r"^m.toml: \[system\].damping_ratio: must be dimen"):
        loads(text, source="m.toml")


def test_matrix_entries_use_the_grammar():
    from aerovib import MDOF

    ok = MDOF(mass_matrix=[["2 kg", 0], [0, "3000 g"]], stiffness_matrix=[["1 kN/m", 0], [0, 1]])
    assert ok.mass_matrix[1][1] == pytest.approx(3.0, rel=1e-12)
    for entry, message in [
        ("(2 + 3) * kg / 5", "an entry must be a number or 'value unit'"),  # pint said 1 kg
        ("5 kg^9^9^9", "an entry: 'kg^9^9^9' is not a unit: chained exponents"),
        ("5 N", "an entry must be in kg, kg*m, kg*m^2"),
    ]:
        with pytest.raises(ModelError) as info:
            MDOF(mass_matrix=[[entry]], stiffness_matrix=[[1]])
        assert str(info.value).startswith(f"mass_matrix: {message}"), str(info.value)


def test_plain_numbers_and_si_units_do_not_load_pint():
    """Importing aerovib.units and reading plain numbers, or values in the SI unit of their
    key, builds no unit registry; any other unit does."""
    import subprocess
    import sys

    code = (
        "import sys; from aerovib.units import to_si; to_si(3, 'mass'); to_si('2.5', 'length');"
        "to_si('3 kg', 'mass'); to_si('2 m N', 'torque'); to_si('1 rad/s', 'frequency');"
        "assert 'pint' not in sys.modules, 'pint was imported'; "
        "to_si('3 g', 'mass'); assert 'pint' in sys.modules"
    )
    subprocess.run([sys.executable, "-c", code], check=True)


@pytest.mark.parametrize("dimension", sorted(DIMENSIONS))
def test_a_value_in_its_si_unit_reads_as_pint_reads_it(dimension):
    """The short cut of a value written in its key's SI unit (no pint) against pint's own
    conversion of the same text, the factors of the unit reversed too; a value in the SI
    unit of another dimension is refused as before."""
    from aerovib.units import _convert, _in_own_si_unit, parse_quantity, registry, written_in_si

    si = DIMENSIONS[dimension].si_unit
    if not si:
        assert not written_in_si("0.25", dimension)
        return
    for text in (f"0.25 {si}", "-3e5 " + " ".join(reversed(si.split("*")))):
        magnitude, unit = parse_quantity(text)
        by_pint = _convert(registry().Quantity(magnitude, unit), DIMENSIONS[dimension], text)
        assert written_in_si(text, dimension), text
        assert _in_own_si_unit(text, DIMENSIONS[dimension]) == by_pint == to_si(text, dimension)
    others = [d for d in DIMENSIONS.values() if d.si_unit and d.name != dimension]
    for other in others:
        if other.dimensionality != DIMENSIONS[dimension].dimensionality:
            with pytest.raises(ModelError, match="or a compatible unit"):
                to_si(f"1 {other.si_unit}", dimension)


def test_one_registry():
    import aerovib.units as units

    assert units.ureg is units.registry() is ureg


def test_identify_mass_option_uses_the_grammar():
    """``aerovib identify decay --mass`` reads its value like any model-file quantity."""
    from pathlib import Path

    from aerovib.model.identification import identification_run

    data = Path(__file__).parent.parent / "examples" / "identify_decay" / "decay.csv"
    with pytest.raises(ModelError, match=r"^--mass: 'kg\^9\^9\^9' is not a unit: chained"):
        identification_run(data, "decay", mass="2 kg^9^9^9")
    with pytest.raises(ModelError, match=r"^--mass: must be a number with an optional unit"):
        identification_run(data, "decay", mass="(2 + 3) * kg / 5")


def test_lagrange_parameters_and_sweep_values_use_the_grammar():
    from aerovib.model.loader import loads

    lagrange = """
    [system]
    kind = "lagrange"
    coordinates = ["x"]
    parameters = { m = "2 kg", k = "5 N/m^9^9^9" }
    kinetic_energy = "m*x_dot^2/2"
    potential_energy = "k*x^2/2"
    """
    with pytest.raises(ModelError, match=r"\[system\]\.parameters\.k: 'N/m\^9\^9\^9' is not a"):
        loads(lagrange)
    swept = """
    [system]
    kind = "sdof"
    mass = 1
    stiffness = 1
    [[analysis]]
    kind = "free"
    initial_displacement = 0.01
    [sweep]
    parameter = [{ path = "system.stiffness", values = ["1 N/m", "5 N/m^9^9^9"] }]
    """
    with pytest.raises(ModelError, match=r"values\[1\]: 'N/m\^9\^9\^9' is not a unit: chained"):
        loads(swept)


@given(
    st.text(alphabet="kgmNsHzrevpi^*/()· 0123456789.-+eEµ%°²_", max_size=40)
    | st.builds(lambda x, u: f"{x!r} {u}", st.floats(), st.text("kgmNsrad^*/()2-1 ", max_size=20))
)
def test_any_text_is_a_quantity_or_a_model_error(text):
    """Whatever the text, the grammar answers with a float or a ModelError, never another
    exception (pint's own errors, OverflowError) and never a warning."""
    for dimension in ("mass", "dimensionless", "angle", "frequency"):
        try:
            value = to_si(text, dimension, key="k")
        except ModelError as error:
            assert str(error).startswith("k: ") and "\n" not in str(error)
        else:
            assert math.isfinite(value)
