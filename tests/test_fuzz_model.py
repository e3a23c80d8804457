"""The bad-input contract on any model file, by Hypothesis over values and structures.

Whatever a model file holds, ``aerovib check`` ends within a time budget with exit 0 (a
valid model), 2 (a ModelError: one line per problem, naming the file and the key) or 3 (an
AnalysisError), never another exception, a traceback or a warning (the suite turns warnings
into errors). The files are random TOML: examples with values replaced or keys added, and
tables built from the registry's kinds and the schemas' keys, with values drawn from
numbers (huge, tiny, NaN, infinite), unit strings (valid and hostile), expressions, long and
odd text, and nested tables and arrays. The Python entry is the one the CLI's ``check``
uses (:func:`aerovib.model.loader.loads`, then the sweep's size); a handful of hostile files
also go through the real CLI in a subprocess.
"""

from __future__ import annotations

import json
import math
import os
import re
import subprocess
import sys
import tomllib
from datetime import timedelta
from pathlib import Path
from typing import Any

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from aerovib.errors import AnalysisError, ModelError
from aerovib.model.loader import loads
from aerovib.model.registry import ANALYSES, SYSTEMS
from aerovib.schema import system_keys

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
SOURCE = "fuzz.toml"
BUDGET = timedelta(seconds=30)  # per example; the hangs this guards against took minutes
EXAMPLES_PER_TEST = int(os.environ.get("AEROVIB_FUZZ_EXAMPLES", "40"))
"""Examples per fuzz test: 40 in ``make test``; set AEROVIB_FUZZ_EXAMPLES for a longer hunt."""

UNITS = ["kg", "g", "lb", "m", "mm", "in", "s", "ms", "N", "kN", "N/m", "kN/mm", "N*s/m",
         "N m/rad", "kg*m^2", "Pa", "GPa", "Hz", "rpm", "rev/min", "rad/s", "deg", "rad", "%",
         "m/s", "m/s^2", "kg/m^3", "m^4", "N*m^2", "kg/m", "kgs", "degC", "1/s"]  # fmt: skip
HOSTILE = [
    "5 N/m^9^9^9",
    "5 N/m**9**9",
    "(2 + 3) * kg / 5",
    "2 kg; import os",
    "__import__('os').system('true')",
    "1e999 kg",
    "6 deg",
    "nan",
    "inf m",
    "5 " + "(" * 30 + "m" + ")" * 30,
    "5 Qm^12/qm^12",
    "exp(" * 38 + "theta_dot" + ")" * 38,
    "(2^100)^40",
    "+".join(f"sin(sin(sin(sin(x+y*{i}))))" for i in range(20)),
    "theta.real",
    "x" * 5000,
    "1" * 400 + " kg",
    "\x1b]0;title\x07\x1b[2J",
    "[/bold red]",
    "../../etc/passwd",
    "/dev/zero",
    "",
    " ",
]

numbers = st.one_of(
    st.integers(-(10**6), 10**6),
    st.integers(-(2**63), 2**63 - 1),
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from([0, 1, -1, 0.5, 1e-320, 5e-324, 1e308, -1e308, 1e6, 2**53 + 1]),
)
unit_strings = st.builds(
    lambda x, unit: f"{x!r} {unit}", st.floats(-1e6, 1e6, allow_nan=False), st.sampled_from(UNITS)
)
texts = st.text(st.characters(blacklist_categories=("Cs",)), max_size=40)
leaves = st.one_of(numbers, unit_strings, st.sampled_from(HOSTILE), texts, st.booleans())
values = st.recursive(
    leaves,
    lambda inner: (
        st.lists(inner, max_size=4)
        | st.dictionaries(
            st.sampled_from(["series", "parallel", "kind", "file", "a"]), inner, max_size=3
        )
    ),
    max_leaves=10,
)

# -- TOML text from Python data (tomllib reads, it does not write) ---------------------------

_BARE = re.compile(r"^[A-Za-z0-9_-]+$")


def toml_value(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    if isinstance(value, str):
        return json.dumps(value, ensure_ascii=True)  # a JSON string is a TOML basic string
    if isinstance(value, list):
        return "[" + ", ".join(toml_value(v) for v in value) + "]"
    if isinstance(value, dict):
        return "{" + ", ".join(f"{toml_key(k)} = {toml_value(v)}" for k, v in value.items()) + "}"
    raise TypeError(type(value))


def toml_key(key: str) -> str:
    return key if _BARE.match(key) else json.dumps(key, ensure_ascii=True)


def toml_document(data: dict[str, Any]) -> str:
    """Each top-level table as one inline value: ``system = { kind = "sdof", ... }``."""
    return "".join(f"{toml_key(k)} = {toml_value(v)}\n" for k, v in data.items())


# -- the contract ------------------------------------------------------------------------


def outcome(text: str, source: str = SOURCE) -> int:
    """The exit code ``aerovib check`` would give (0, 2 or 3); anything else propagates."""
    try:
        model = loads(text, source=source)
        if model.sweep is not None:
            from aerovib.sweeps import spec_of

            assert spec_of(model).size >= 0
        return 0
    except ModelError as error:
        lines = str(error).splitlines()
        assert lines, "a ModelError without a message"
        for line in lines:
            assert line.startswith(f"{source}: "), line[:200]
            assert len(line) <= 600, f"a message of {len(line)} characters: {line[:200]}"
        return 2
    except AnalysisError:
        return 3


def _examples() -> list[tuple[Path, dict[str, Any]]]:
    found = []
    for path in sorted(EXAMPLES.glob("*.toml")):
        data = tomllib.loads(path.read_text(encoding="utf-8"))
        if data.get("system", {}).get("kind") not in ("wing",):  # the FE wing: seconds each
            found.append((path, data))
    return found


EXAMPLE_DATA = _examples()


def _paths(node: Any, prefix: tuple = ()) -> list[tuple]:
    """Every path to a value in ``node`` (keys and list indices)."""
    out = [prefix] if prefix else []
    if isinstance(node, dict):
        for k, v in node.items():
            out += _paths(v, (*prefix, k))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            out += _paths(v, (*prefix, i))
    return out


def _replace(node: Any, path: tuple, new: Any) -> Any:
    if not path:
        return new
    head, rest = path[0], path[1:]
    if isinstance(node, dict):
        return {**node, head: _replace(node[head], rest, new)}
    copy = list(node)
    copy[head] = _replace(node[head], rest, new)
    return copy


@st.composite
def mutated_examples(draw: Any) -> tuple[str, str]:
    """An example with one to three values replaced, or a key added to one of its tables."""
    path, data = draw(st.sampled_from(EXAMPLE_DATA))
    for _ in range(draw(st.integers(1, 3))):
        spots = _paths(data)
        spot = draw(st.sampled_from(spots))
        if draw(st.booleans()) or not isinstance(data.get("system"), dict):
            data = _replace(data, spot, draw(values))
        else:
            kind = data["system"].get("kind")
            keys = (
                system_keys(SYSTEMS[kind])
                if isinstance(kind, str) and kind in SYSTEMS
                else ["kind"]
            )
            data = _replace(
                data, ("system",), {**data["system"], draw(st.sampled_from(keys)): draw(values)}
            )
    return toml_document(data), str(path)


@st.composite
def built_models(draw: Any) -> str:
    """A model built from the registry: a kind, some of its keys, analyses of its kind."""
    kind = draw(st.sampled_from(sorted(SYSTEMS)) | values)
    keys = system_keys(SYSTEMS[kind]) if isinstance(kind, str) and kind in SYSTEMS else ["mass"]
    system = {"kind": kind}
    for key in draw(st.lists(st.sampled_from([*keys, "bogus_key"]), max_size=6, unique=True)):
        system[key] = draw(values)
    data: dict[str, Any] = {"system": system}
    choices = ANALYSES.get(kind, {}) if isinstance(kind, str) else {}
    analyses = []
    for _ in range(draw(st.integers(0, 2))):
        akind = draw(st.sampled_from(sorted(choices)) | values) if choices else draw(values)
        table = {"kind": akind}
        function = choices.get(akind) if isinstance(akind, str) else None
        if function is not None:
            for key in draw(
                st.lists(st.sampled_from(function.keys or ["x"]), max_size=4, unique=True)
            ):
                table[key] = draw(values)
        analyses.append(table)
    if analyses:
        data["analysis"] = analyses
    if draw(st.booleans()):
        data["model"] = {"title": draw(leaves)}
    return toml_document(data)


FUZZ = settings(
    max_examples=EXAMPLES_PER_TEST,
    deadline=BUDGET,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
    database=None,
)


@FUZZ
@given(mutated_examples())
def test_mutated_examples_keep_the_contract(case):
    text, source = case
    assert outcome(text, source) in (0, 2, 3)


@FUZZ
@given(built_models())
def test_built_models_keep_the_contract(text):
    assert outcome(text) in (0, 2, 3)


@settings(max_examples=EXAMPLES_PER_TEST * 3 // 2, deadline=BUDGET, database=None)
@given(values)
def test_any_value_in_any_quantity_key(value):
    """One random value in the quantity keys of an sdof system and its free analysis."""
    for key in ("mass", "stiffness", "damping_ratio"):
        system = {"kind": "sdof", "mass": 1, "stiffness": 1, key: value}
        assert outcome(toml_document({"system": system})) in (0, 2)
    analysis = {"kind": "free", "initial_displacement": value}
    data = {"system": {"kind": "sdof", "mass": 1, "stiffness": 1}, "analysis": [analysis]}
    assert outcome(toml_document(data)) in (0, 2)


@pytest.mark.parametrize(
    "text",
    [
        '[system]\nkind = "sdof"\nmass = 1\nstiffness = "5 N/m^9^9^9"\n',
        '[system]\nkind = ["sdof"]\n' + "x = " + "[" * 600 + "]" * 600 + "\n",
        "\ufeff" + '[system]\nkind = "lagrange"\ncoordinates = ["theta"]\n'
        'kinetic_energy = "' + "exp(" * 38 + "theta_dot" + ")" * 38 + '"\n',
    ],
)
def test_the_cli_keeps_the_contract(tmp_path, text):
    """The real ``aerovib check`` in a subprocess: exit 2, one line per problem, no traceback."""
    model = tmp_path / "hostile.toml"
    model.write_text(text, encoding="utf-8")
    done = subprocess.run(
        [sys.executable, "-m", "aerovib", "check", str(model)],
        capture_output=True,
        text=True,
        timeout=BUDGET.total_seconds() * 2,
    )
    assert done.returncode == 2, done.stderr[-2000:]
    assert "Traceback" not in done.stderr and "Warning" not in done.stderr, done.stderr[-2000:]
    lines = [line for line in done.stderr.splitlines() if line.strip()]
    assert lines and all(str(model) in line for line in lines), done.stderr[-2000:]
