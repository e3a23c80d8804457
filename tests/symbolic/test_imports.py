"""What each step of a lagrange model imports: sympy once a system is built, scipy.integrate
once a simulation starts, neither when the package is imported.

The check is on the modules a fresh interpreter holds after each step (``sys.modules``), not
on a time.
"""

import json
import os
import subprocess
import sys

from aerovib.cli import examples_dir

PROBE = """
import json, sys

def loaded():
    return {name: name in sys.modules for name in ("sympy", "scipy.integrate")}

steps = {}
import aerovib.symbolic
from aerovib.symbolic import LagrangeSystem, lagrange_modes, simulate
from aerovib.symbolic.lagrange import MAX_TOTAL_WORK, LagrangeProperties, Simulation
steps["import"] = loaded()
system = LagrangeSystem(
    coordinates=["theta"],
    parameters={"g": 9.81, "L": 1.0},
    kinetic_energy="L^2*theta_dot^2/2",
    potential_energy="-g*L*cos(theta)",
)
lagrange_modes(system)
steps["build"] = loaded()
simulate(system, duration=1.0, points=11)
steps["simulate"] = loaded()
print(json.dumps(steps))
"""

CHECK = """
import sys
from aerovib.cli import main
sys.argv = ["aerovib", "check", sys.argv[1]]
try:
    main()
except SystemExit as stop:
    assert not stop.code, stop.code
print("scipy.integrate" in sys.modules, "sympy" in sys.modules)
"""


def run(code: str, *args: str) -> str:
    done = subprocess.run(
        [sys.executable, "-c", code, *args],
        capture_output=True,
        text=True,
        env={**os.environ, "MPLBACKEND": "Agg"},
        timeout=120,
    )
    assert done.returncode == 0, done.stderr
    return done.stdout.strip().splitlines()[-1]


def test_sympy_is_imported_when_a_system_is_built_and_scipy_integrate_when_it_moves():
    steps = json.loads(run(PROBE))
    assert steps["import"] == {"sympy": False, "scipy.integrate": False}
    assert steps["build"] == {"sympy": True, "scipy.integrate": False}
    assert steps["simulate"] == {"sympy": True, "scipy.integrate": True}


def test_check_of_a_lagrange_model_with_a_simulation_does_not_load_the_integrator():
    model = examples_dir() / "double_pendulum.toml"
    assert 'kind = "simulate"' in model.read_text()
    assert run(CHECK, str(model)) == "False True"


OLD_NAMES = (
    "ACCELERATION MAX_COORDINATES MAX_EXPANDED_TERMS MAX_NAME MAX_STEPS MAX_TOTAL_WORK "
    "RANGE_SAMPLES RESERVED STEPS_PER_PERIOD TIME VELOCITY Compiled Derivation Expression "
    "LagrangeProperties LagrangeSystem Linearization Simulation Value derive lagrange_modes "
    "simulate to_base_si"
).split()
"""The names aerovib.symbolic.lagrange defined before it was split into modules."""


def test_every_name_of_the_former_lagrange_module_is_still_there():
    from aerovib import symbolic
    from aerovib.symbolic import lagrange

    for name in OLD_NAMES:
        assert getattr(lagrange, name) is not None, name
    for name in symbolic.__all__:
        assert getattr(symbolic, name) is getattr(lagrange, name, getattr(symbolic, name))
    assert set(lagrange.__all__) <= set(dir(lagrange))
