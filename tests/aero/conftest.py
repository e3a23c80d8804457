"""Shared reference models of the aero tests, loaded from the shipped examples
(tests/aero/shipped.py)."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))
from shipped import example_system


@pytest.fixture
def goland_wing():
    """The Goland wing of examples/goland_wing.toml (Goland, J. Appl. Mech. 12, 1945)."""
    return example_system("goland_wing")
