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
seen = []
for command in json.loads(sys.argv[1]):
    sys.argv = ["aerovib", *command]
    try:
        main()
    except SystemExit as stop:
        code = stop.code
    else:
        code = 0
    seen.append({{"code": code, "modules": sorted(sys.modules)}})
with open({out!r}, "w") as file:
    json.dump(seen, file)
"""


def imported_by(tmp_path: Path, *commands: list[str]) -> list[tuple[int, set[str]]]:
    """Run the ``aerovib`` commands one after the other in one fresh interpreter: the exit
    code of each and the modules imported once it is done."""
    out = tmp_path / "modules.json"
    env = {**os.environ, "MPLBACKEND": "Agg"}
    done = subprocess.run(
        [sys.executable, "-c", PROBE.format(out=str(out)), json.dumps(commands)],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        env=env,
        timeout=120,
    )
    assert out.exists(), done.stderr
    return [(step["code"], set(step["modules"])) for step in json.loads(out.read_text())]


def heavy(modules: set[str]) -> list[str]:
    return sorted(m for m in modules if any(m == h or m.startswith(h + ".") for h in HEAVY))


def test_check_and_run_of_an_sdof_model_import_no_heavy_module(tmp_path):
    (tmp_path / "machine.toml").write_text(SDOF)
    section = str(examples_dir() / "typical_section_flutter.toml")
    checked, several, ran, other = imported_by(
        tmp_path,
        ["check", "machine.toml"],
        ["check", "machine.toml", "machine.toml", "--set", "system.mass=20 kg"],
        ["run", "machine.toml", "--out", "out"],
        ["check", section],
    )
    assert checked[0] == 0 and several[0] == 0 and ran[0] == 0 and other[0] == 0
    assert "aerovib.sdof" in checked[1]  # the probe sees what the command imported
    assert heavy(checked[1]) == []
    # the plain 'check' line runs without the command-line framework (aerovib.cli)
    assert not {"typer", "rich", "click", "matplotlib"} & {m.split(".")[0] for m in checked[1]}
    # several files and --set take the same path: nothing more than one file imports
    assert several[1] == checked[1]
    assert heavy(ran[1]) == []
    assert (tmp_path / "out" / "results.json").exists()
    # then an aeroelastic model in the same process: its kind's modules come on first use,
    # not the whole package (aerovib.aero's names are lazy too): no gust, no servo loop
    assert "aerovib.aero.section" in other[1] and "sympy" not in other[1]
    assert not {"aerovib.aero.random", "aerovib.aero.servo", "panelaero"} & other[1]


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
    from aerovib.schema import Analysis

    assert SYSTEMS["sdof"] is sdof.SDOF and SYSTEMS["typical_section"] is aero.TypicalSection
    assert ANALYSES["sdof"]["free"] is sdof.free_vibration
    assert APPROXIMATE_METHODS["rayleigh"] is approx.rayleigh
    for kind, analyses in ANALYSES.items():
        assert kind in SYSTEMS
        for name, function in analyses.items():
            assert isinstance(function, Analysis), (kind, name)
    for member in ("string", "rod", "shaft", "beam", "mdof"):
        assert set(APPROXIMATE_METHODS) <= set(ANALYSES[member])


# -- the sdof package: building a system imports no analysis ------------------------------

BUILD = """
import json, sys
import aerovib.sdof
machine = aerovib.sdof.SDOF(mass="10 kg", stiffness="4 kN/m", damping_ratio=0.05)
machine.properties()
built = sorted(sys.modules)
machine.free(initial_displacement=0.01)
print(json.dumps([built, sorted(sys.modules)]))
"""


def test_building_an_sdof_imports_no_analysis_module():
    done = subprocess.run(
        [sys.executable, "-c", BUILD], capture_output=True, text=True, timeout=120, check=True
    )
    built, freed = (set(names) for names in json.loads(done.stdout))
    own = {m for m in built if m.startswith("aerovib.sdof")}
    assert own == {"aerovib.sdof", "aerovib.sdof.system"}
    assert not {m for m in built if m.startswith(("aerovib.numerics", "scipy.signal"))}
    # a method imports its own analysis only: free vibration, not forcing, shock or fits
    assert "aerovib.sdof.free" in freed
    assert not {m for m in freed if m.startswith("aerovib.sdof.")} - {
        "aerovib.sdof.system",
        "aerovib.sdof.free",
    }


def test_every_public_name_of_sdof_resolves_lazily():
    import aerovib.sdof as sdof

    assert "SDOF" in dir(sdof) and "nothing_of_the_kind" not in sdof.__all__
    for name in sdof.__all__:
        assert getattr(sdof, name) is not None, name
    assert sdof.identify.__name__ == "aerovib.sdof.identify"
    assert sdof.free_vibration is sdof.free.free_vibration
    with pytest.raises(AttributeError, match="nothing_of_the_kind"):
        sdof.nothing_of_the_kind  # noqa: B018


FORCED = """
[model]
title = "machine under a blow"
reference = "a start-up probe"
[system]
kind = "sdof"
mass = "10 kg"
stiffness = "4 kN/m"
damping_ratio = 0.05
[[analysis]]
kind = "forcing"
force = { pulse = "half_sine", amplitude = "1 kN", duration = "10 ms" }
[[analysis]]
kind = "shock_spectrum"
base_acceleration = { pulse = "half_sine", amplitude = 100, duration = "10 ms" }
[[analysis]]
kind = "harmonic"
force_amplitude = 10
frequency = 5
"""


def test_checking_a_time_integration_loads_no_scipy_solver(tmp_path):
    # the integrator's module is imported to validate the kinds; scipy's filters, matrix
    # exponential and root finders only when an analysis runs
    (tmp_path / "forced.toml").write_text(FORCED)
    ((code, modules),) = imported_by(tmp_path, ["check", "forced.toml"])
    assert code == 0 and "aerovib.numerics.discretize" in modules
    solvers = ("scipy.linalg", "scipy.signal", "scipy.optimize", "threadpoolctl")
    assert sorted(m for m in modules if m.startswith(solvers)) == []


def test_the_unit_registry_is_cached_and_a_broken_cache_is_rebuilt(tmp_path):
    """pint parses its definitions once per machine (aerovib's cache folder); a cache file
    cut short (another process writing it) is removed and the registry built without it.
    pint is imported without its dask support (aerovib makes no dask arrays of units)."""
    probe = (
        "import sys; from aerovib.units import to_si\n"
        "print(to_si('4 kN/m', 'stiffness'), to_si('10 Hz', 'frequency'), 'dask' in sys.modules)"
    )
    env = {**os.environ, "XDG_CACHE_HOME": str(tmp_path)}

    def convert() -> str:
        done = subprocess.run(
            [sys.executable, "-W", "error", "-c", probe], capture_output=True, text=True, env=env
        )
        assert done.returncode == 0, done.stderr
        return done.stdout.split()

    expected = ["4000.0", repr(2 * 3.141592653589793 * 10), "False"]  # 10 Hz = 20 pi rad/s
    assert convert() == expected
    cached = sorted((tmp_path / "aerovib").rglob("*.pickle"))
    assert cached
    for path in cached:
        path.write_bytes(path.read_bytes()[:20])
    assert convert() == expected  # the broken cache is read, refused and removed
    assert not any((tmp_path / "aerovib").rglob("*.pickle"))
    assert convert() == expected and any((tmp_path / "aerovib").rglob("*.pickle"))
