"""The reference models that ship in examples/, for the aero tests and benchmarks: one copy of
each, read from its model file (the conftest fixtures and the test modules use these)."""

from __future__ import annotations

import functools
from typing import Any

from aerovib import load
from aerovib.cli import examples_dir

WING_KEYS = (
    "semispan",
    "chord",
    "mass_per_length",
    "inertia_per_length",
    "bending_stiffness",
    "torsional_stiffness",
    "elastic_axis",
    "center_of_gravity",
)


@functools.cache
def example_system(name: str) -> Any:
    """The system of examples/NAME.toml."""
    return load(examples_dir() / f"{name}.toml").system


def goland_keys() -> dict[str, float]:
    """The uniform Goland wing's keys (examples/goland_wing.toml; Goland, J. Appl. Mech.
    12(4), 1945), in SI: 6.096 m semispan, 1.8288 m chord, 35.71 kg/m, 8.64 kg m,
    EI 9.77e6 N m^2, GJ 0.987e6 N m^2, x_ea 0.33, x_cg 0.43."""
    wing = example_system("goland_wing")
    return {key: getattr(wing, key) for key in WING_KEYS}


GOLAND = goland_keys()
