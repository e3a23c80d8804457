"""``aerovib.sweep`` is the function, whatever was imported before: the package is
``aerovib.sweeps`` (issue 16: the name used to hold the package or the function, by import
order)."""

import subprocess
import sys

import pytest

PROBES = [
    "import aerovib.sweeps.run",
    "import aerovib.sweeps",
    "from aerovib.sweeps import store, report",
    "import aerovib.model.sweep",
    "",
]


@pytest.mark.parametrize("first", PROBES)
def test_aerovib_sweep_is_the_function_after_any_import(first):
    code = (
        f"{first}\nimport types, aerovib, aerovib.sweeps\n"
        "assert isinstance(aerovib.sweep, types.FunctionType), type(aerovib.sweep)\n"
        "assert aerovib.sweep is aerovib.sweeps.sweep\n"
        "assert isinstance(aerovib.sweeps, types.ModuleType)\n"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr


def test_the_old_package_path_is_gone():
    """``aerovib.sweep.run`` cannot be kept: ``aerovib.sweep`` is a function, not a package."""
    code = "import aerovib.sweep.run"
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert done.returncode != 0 and "ModuleNotFoundError" in done.stderr
