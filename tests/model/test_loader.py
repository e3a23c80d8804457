"""Model files: every error the loader can give, all problems at once, and a full run."""

import json
from pathlib import Path

import pytest

from aerovib import ModelError, load, loads, run

GOOD = """
[model]
title = "Machine on an isolator"

[system]
kind = "sdof"
mass = "10 kg"
stiffness = { series = ["8 kN/m", "8 kN/m"] }
damping_ratio = 0.1

[[analysis]]
kind = "free"
initial_displacement = "10 mm"
initial_velocity = "0.1 m/s"
duration = "2 s"
"""


def messages(text: str, source: str = "m.toml") -> list[str]:
    with pytest.raises(ModelError) as info:
        loads(text, source=source)
    return str(info.value).splitlines()


def test_good_model_runs():
    model = loads(GOOD, source="m.toml")
    assert model.title == "Machine on an isolator"
    result = run(model)
    d = json.loads(json.dumps(result.to_dict()))
    assert d["aerovib_version"]
    assert d["system"]["kind"] == "sdof"
    assert d["system"]["properties"]["natural_frequency_rad_s"] == pytest.approx(20.0)
    assert d["analyses"][0]["kind"] == "free"
    assert d["analyses"][0]["settings"]["initial_displacement"] == pytest.approx(0.01)
    assert len(d["analyses"][0]["results"]["time"]) == 1001


def test_every_problem_is_reported_at_once():
    text = GOOD.replace('mass = "10 kg"', 'mass = "-1 kg"').replace(
        'duration = "2 s"', 'duraton = "2 s"'
    )
    text = text.replace("damping_ratio = 0.1", "damping_ratio = 0.1\ncolour = 'red'")
    lines = messages(text)
    assert "m.toml: [system].mass: must be positive (got -1 kg)" in lines
    assert "m.toml: [system].colour: unknown key" in lines
    assert "m.toml: [analysis.0].duraton: unknown key (did you mean 'duration'?)" in lines
    assert len(lines) == 3


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("[system\nkind='sdof'", "m.toml: invalid TOML: "),
        ("", "m.toml: [system]: is required"),
        ("system = 3", "m.toml: [system]: must be a table"),
        ("[system]\nmass = 1", "m.toml: [system].kind: is required, one of sdof"),
        (
            "[system]\nkind = 'sdfo'",
            "m.toml: [system].kind: unknown system kind: 'sdfo' (did you mean 'sdof'?)",
        ),
        ("[sytem]\nkind = 'sdof'", "m.toml: sytem: unknown key (did you mean 'system'?)"),
        (
            "model = 'x'\n[system]\nkind='sdof'\nmass=1\nstiffness=1",
            "m.toml: [model]: must be a table",
        ),
        (
            "[model]\ntitle = 3\n[system]\nkind='sdof'\nmass=1\nstiffness=1",
            "m.toml: [model].title: must be a string (got 3)",
        ),
        (
            "[model]\ntitel = 'x'\n[system]\nkind='sdof'\nmass=1\nstiffness=1",
            "m.toml: [model].titel: unknown key (did you mean 'title'?)",
        ),
        (
            "[system]\nkind='sdof'\nmass=1\nstiffness=1\n[analysis]\nkind='free'",
            "m.toml: [analysis]: must be an array of tables",
        ),
        (
            "analysis = [1]\n[system]\nkind='sdof'\nmass=1\nstiffness=1",
            "m.toml: [analysis.0]: must be a table",
        ),
        (
            "[system]\nkind='sdof'\nmass=1\nstiffness=1\n[[analysis]]\nduration=1",
            "m.toml: [analysis.0].kind: is required, one of free",
        ),
        (
            "[system]\nkind='sdof'\nmass=1\nstiffness=1\n[[analysis]]\nkind='fre'",
            "m.toml: [analysis.0].kind: unknown analysis for a sdof system: 'fre' (did you mean 'free'?)",
        ),
        (
            "[system]\nkind='sdof'\nmass=1\nstiffness=1\n[[analysis]]\nkind='free'\npoints='many'",
            "m.toml: [analysis.0].points: must be an integer (got 'many')",
        ),
        (
            "[system]\nkind='sdof'\nmass=1\nstiffness=1\n[[analysis]]\nkind='free'\nduration='-2 s'",
            "m.toml: [analysis.0].duration: must be positive (got -2 s)",
        ),
        (
            "[system]\nkind='sdof'\nmass='10 kgs'\nstiffness=1",
            "m.toml: [system].mass: unknown unit 'kgs' (got '10 kgs')",
        ),
        (
            "[system]\nkind='sdof'\nmass='3 m'\nstiffness=1",
            "m.toml: [system].mass: must be a mass in kg",
        ),
        (
            "[system]\nkind='sdof'\nmass=1\nstiffness={series=['1 kN/m', -3]}",
            "m.toml: [system].stiffness.series[1]: must be positive (got -3)",
        ),
        (
            "[system]\nkind='sdof'\nmass=1\nstiffness={cantilevr={length=1}}",
            "m.toml: [system].stiffness.cantilevr: unknown",
        ),
        (
            "[system]\nkind='sdof'\nmass=1\nstiffness=1\ndamping=1\ndamping_ratio=0.1",
            "m.toml: [system].damping_ratio: give damping or damping_ratio, not both",
        ),
        (
            "[system]\nkind='sdof'\ncoordinate='rotation'\ninertia=1\nstiffness={cantilever={youngs_modulus='200 GPa', second_moment='1 cm^4', length='1 m'}}",
            "m.toml: [system].stiffness: ",
        ),
        (
            "[system]\nkind='sdof'\nmass=true\nstiffness=1",
            "m.toml: [system].mass: must be a number",
        ),
    ],
)
def test_loader_errors(text, expected):
    lines = messages(text)
    assert any(line.startswith(expected) for line in lines), lines


def test_file_errors(tmp_path: Path):
    with pytest.raises(ModelError, match=r"nope\.toml: no such file"):
        load(tmp_path / "nope.toml")
    with pytest.raises(ModelError, match="is a directory"):
        load(tmp_path)
    bad = tmp_path / "latin1.toml"
    bad.write_bytes(b"[model]\ntitle = '\xe9'\n")
    with pytest.raises(ModelError, match="is not UTF-8 text"):
        load(bad)


def test_model_without_analyses_reports_properties():
    result = run(loads("[system]\nkind='sdof'\nmass=1\nstiffness=100\n"))
    d = result.to_dict()
    assert d["analyses"] == [] and d["system"]["properties"]["natural_frequency_rad_s"] == 10.0


# -- hostile structure: one line each, never a traceback ------------------------------------

SDOF_HEAD = '[system]\nkind = "sdof"\nmass = 1\n'


@pytest.mark.parametrize(
    ("text", "line"),
    [
        ('[system]\nkind = ["sdof"]\n', "[system].kind: must be a string naming the system kind"),
        ("[system]\nkind = {a = 1}\n", "[system].kind: must be a string naming the system kind"),
        ("[system]\nkind = 3\n", "(got 3)"),
        (
            SDOF_HEAD + 'stiffness = 1\n[[analysis]]\nkind = ["free"]\n',
            "[analysis.0].kind: must be a string naming the analysis for a sdof system",
        ),
        # tomllib recurses once per level and fails with RecursionError beyond some hundreds
        (SDOF_HEAD + "stiffness = " + "[" * 500 + "1" + "]" * 500, "nests tables and arrays"),
        (SDOF_HEAD + "stiffness = " + "{a = " * 2000 + "1" + "}" * 2000, "nests tables"),
        (
            SDOF_HEAD + "stiffness = " + "{ series = [ " * 200 + "1" + ", 1 ] }" * 200,
            "at most 64 levels",
        ),
        (
            SDOF_HEAD + "stiffness = " + "{ series = [ " * 40 + "1" + ", 1 ] }" * 40,
            "system.stiffness.series[0].series[0]",  # parsed, then refused with its place
        ),
        ("[model]\ntitle = " + "1" * 5000 + "\n", "invalid TOML: an integer has more than 4300"),
    ],
)
def test_hostile_structure_is_one_line(text, line):
    found = messages(text)
    assert len(found) == 1 and line in found[0], found
    assert found[0].startswith("m.toml: ")


def test_a_byte_order_mark_is_accepted(tmp_path):
    """Windows editors write a UTF-8 BOM; tomllib reads it as an invalid statement."""
    text = SDOF_HEAD + "stiffness = 4\n"
    assert loads("\ufeff" + text).system.stiffness == 4.0
    path = tmp_path / "bom.toml"
    path.write_bytes(b"\xef\xbb\xbf" + text.encode())
    assert load(path).system.stiffness == 4.0


@pytest.mark.parametrize(
    "text",
    [
        SDOF_HEAD.replace("mass = 1", 'mass = "' + "x" * 1_000_000 + '"') + "stiffness = 1\n",
        SDOF_HEAD + "y" * 100_000 + " = 1\nstiffness = 1\n",
        '[system]\nkind = "' + "y" * 100_000 + '"\n',
        SDOF_HEAD
        + "stiffness = 1\n[[analysis]]\nkind = 'free'\nduration = ["
        + "1," * 50_000
        + "]\n",
        "[model]\ntitle = [" + "'abc'," * 20_000 + "]\n" + SDOF_HEAD + "stiffness = 1\n",
    ],
)
def test_messages_never_echo_a_huge_value(text):
    for line in messages(text):
        assert len(line) <= 400, line[:500]


def test_overflow_is_a_problem_line():
    """1e308 kN/m overflows in the conversion to SI: a problem line, not a warning (the
    suite turns warnings into errors, so a leak would fail here), nor a traceback."""
    found = messages(SDOF_HEAD + 'stiffness = "1e308 kN/m"\n')
    assert found == ["m.toml: [system].stiffness: must be finite (got '1e308 kN/m')"]
    section = """
    [system]
    kind = "typical_section"
    semichord = 1e308
    mu = 20
    r2 = 0.25
    sigma = 0.4
    omega_theta = 10
    [[analysis]]
    kind = "flutter"
    """  # the mass mu pi rho b^2 overflows (OverflowError in math)
    (line,) = messages(section)
    assert "out of the range of float64 arithmetic" in line, line


def test_duplicate_mdof_coordinates_are_refused():
    text = """
    [system]
    kind = "mdof"
    mass_matrix = [[1, 0], [0, 1]]
    stiffness_matrix = [[2, -1], [-1, 2]]
    coordinates = ["x", "x"]
    """
    assert messages(text) == ["m.toml: [system].coordinates: names 'x' twice"]
