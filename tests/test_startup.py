"""``aerovib check`` and ``aerovib run`` import only what the model's kinds need.

The registry names each system and analysis by its import path and imports it on first use
(:mod:`aerovib.model.registry`). The check is on what a fresh interpreter has imported after
the command, not on a time (timings are in ``benchmarks/bench_startup.py``).
"""

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from aerovib.cli import examples_dir
from aerovib.model.registry import ANALYSES, APPROXIMATE_METHODS, SYSTEMS, LazyTable

SDOF = """
[model]
title = "machine"
reference = "a start-up probe"
[system]
kind = "sdof"
mass = "10 kg"
stiffness = "4 kN/m"
damping_ratio = 0.05
[[analysis]]
kind = "free"
initial_displacement = "10 mm"
"""

HEAVY = ("sympy", "scipy.stats", "aerovib.aero", "aerovib.symbolic", "aerovib.mdof")
"""Modules an sdof model does not need: the symbolic and the aeroelastic models."""

PROBE = """
import json, sys
from aerovib.cli import main
sys.argv = ["aerovib", *sys.argv[2:]]
try:
    main()
except SystemExit as stop:
    code = stop.code
else:
    code = 0
with open({out!r}, "w") as file:
    json.dump({{"code": code, "modules": sorted(sys.modules)}}, file)
"""


def imported_by(tmp_path: Path, *args: str) -> tuple[int, set[str]]:
    """The exit code of ``aerovib ARGS`` in a fresh interpreter and the modules it imported."""
    out = tmp_path / "modules.json"
    probe = PROBE.format(out=str(out))
    env = {**os.environ, "MPLBACKEND": "Agg"}
    done = subprocess.run(
        [sys.executable, "-c", probe, "-", *args],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        env=env,
        timeout=120,
    )
    assert out.exists(), done.stderr
    data = json.loads(out.read_text())
    return data["code"], set(data["modules"])


def heavy(modules: set[str]) -> list[str]:
    return sorted(m for m in modules if any(m == h or m.startswith(h + ".") for h in HEAVY))


@pytest.mark.parametrize("command", ["check", "run"])
def test_an_sdof_model_imports_no_heavy_module(tmp_path, command):
    (tmp_path / "machine.toml").write_text(SDOF)
    args = [command, "machine.toml"] + (["--out", "out"] if command == "run" else [])
    code, modules = imported_by(tmp_path, *args)
    assert code == 0
    assert "aerovib.sdof" in modules  # the probe sees what the command imported
    assert heavy(modules) == []
    if command == "run":
        assert (tmp_path / "out" / "results.json").exists()


def test_a_section_model_imports_its_aero_modules(tmp_path):
    # the same probe on an aeroelastic model: the registry imports its kind on first use
    model = examples_dir() / "typical_section_flutter.toml"
    code, modules = imported_by(tmp_path, "check", str(model))
    assert code == 0
    assert "aerovib.aero" in modules and "sympy" not in modules


def test_listing_the_kinds_imports_nothing():
    table = LazyTable({"dumps": "json:dumps", "missing": "aerovib_no_such_module:x"})
    assert list(table) == ["dumps", "missing"] and len(table) == 2 and "missing" in table
    assert table.path("missing") == "aerovib_no_such_module:x"
    assert table["dumps"] is json.dumps and table["dumps"] is table["dumps"]
    with pytest.raises(ModuleNotFoundError):
        table["missing"]
    assert "other" not in table and table.get("other") is None


def test_every_path_of_the_registry_resolves():
    from aerovib import aero, approx, sdof
    from aerovib.model.schema import Analysis

    assert SYSTEMS["sdof"] is sdof.SDOF and SYSTEMS["typical_section"] is aero.TypicalSection
    assert ANALYSES["sdof"]["free"] is sdof.free_vibration
    assert APPROXIMATE_METHODS["rayleigh"] is approx.rayleigh
    for kind, analyses in ANALYSES.items():
        assert kind in SYSTEMS
        for name, function in analyses.items():
            assert isinstance(function, Analysis), (kind, name)
    for member in ("string", "rod", "shaft", "beam", "mdof"):
        assert set(APPROXIMATE_METHODS) <= set(ANALYSES[member])
