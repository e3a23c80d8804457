"""``import aerovib`` is cheap, and every public name is still there (PEP 562 lazy attributes).

The check is on what gets imported, not on a time: a bare ``import aerovib`` must load none
of the heavy dependencies; the first use of a name loads its module.
"""

import subprocess
import sys

import pytest

import aerovib

HEAVY = ["numpy", "scipy", "sympy", "pint", "pydantic", "matplotlib", "dask", "aerovib.units"]


def imported_after(code: str) -> set[str]:
    """The modules of HEAVY that a fresh interpreter has imported after running ``code``."""
    probe = f"import sys\n{code}\nprint(' '.join(m for m in {HEAVY!r} if m in sys.modules))"
    done = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, check=True)
    return set(done.stdout.split())


def test_import_loads_no_heavy_dependency():
    assert imported_after("import aerovib; aerovib.__version__") == set()


def test_a_name_loads_its_module_on_first_use():
    assert "numpy" in imported_after("import aerovib; aerovib.SDOF")
    # pint's registry is built on first use of a unit other than the key's SI unit
    # (aerovib.units.registry, written_in_si)
    assert "pint" not in imported_after("import aerovib; aerovib.SDOF")
    assert "pint" not in imported_after("import aerovib; aerovib.SDOF(mass='1 kg', stiffness=1)")
    assert "pint" in imported_after("import aerovib; aerovib.SDOF(mass='1 g', stiffness=1)")
    assert "sympy" not in imported_after("import aerovib; aerovib.ModelError")


@pytest.mark.parametrize("name", aerovib.__all__)
def test_every_public_name_resolves(name):
    value = getattr(aerovib, name)
    assert value is getattr(aerovib, name)  # kept after the first look-up
    assert name in dir(aerovib)


def test_the_names_are_those_of_their_modules():
    from aerovib.model.loader import load
    from aerovib.sdof import SDOF
    from aerovib.sweeps import sweep

    assert aerovib.SDOF is SDOF and aerovib.load is load
    model = aerovib.loads('[system]\nkind = "sdof"\nmass = 1\nstiffness = 4')
    result = aerovib.sweep(model, {"system.mass": [1.0]}, backend="serial")
    assert result.records[0]["outputs"]["system.natural_frequency_rad_s"] == 2.0  # sqrt(4 / 1)
    assert aerovib.sweep is sweep


def test_star_import_and_unknown_names():
    namespace: dict = {}
    exec("from aerovib import *", namespace)
    assert set(aerovib.__all__) <= set(namespace)
    with pytest.raises(AttributeError, match="module 'aerovib' has no attribute 'SDOFF'"):
        aerovib.SDOFF  # noqa: B018


def test_the_kind_functions_load_no_physics_until_called():
    """``aerovib.<kind>`` is built from the registry's import paths (aerovib.analyses)."""
    assert imported_after("import aerovib; aerovib.flutter; aerovib.modes; aerovib.sum") == set()
    assert "sympy" not in imported_after(
        "import aerovib; aerovib.modes(aerovib.MDOF(mass_matrix=[[1.0]], stiffness_matrix=[[4.0]]))"
    )


def test_former_names_warn_and_stay_out_of_all_and_dir():
    for name in aerovib.DEPRECATED:
        assert name not in aerovib.__all__ and name not in dir(aerovib)
        with pytest.warns(DeprecationWarning, match=f"aerovib.{name} is deprecated"):
            getattr(aerovib, name)


def test_a_public_name_stays_itself_once_its_namesake_module_is_imported():
    """A public name spelled as a submodule of its package (``aerovib.aero.theodorsen``, the
    function, beside the module ``aerovib.aero.theodorsen``) is still the same object once
    that module has been imported, which binds the module in the package; walked over every
    package, in one fresh interpreter (``aerovib.sdof.identify`` is the module itself)."""
    code = """
import importlib, pkgutil, aerovib
clashes = []
for info in pkgutil.walk_packages(aerovib.__path__, "aerovib."):
    if not info.ispkg:
        continue
    package = importlib.import_module(info.name)
    for name in getattr(package, "__all__", ()):
        if importlib.util.find_spec(f"{info.name}.{name}") is not None:
            before = getattr(package, name)
            importlib.import_module(f"{info.name}.{name}")
            clashes.append(f"{info.name}.{name}")
            assert getattr(package, name) is before, clashes[-1]
assert "aerovib.aero.theodorsen" in clashes, clashes
"""
    subprocess.run([sys.executable, "-c", code], check=True)
