"""Deprecated names of the aero package: each warns once used, naming its new place."""

from __future__ import annotations

import importlib
import warnings
from collections.abc import Mapping
from typing import Any


def moved(module: str, name: str, names: Mapping[str, str]) -> Any:
    """The object ``names[name]`` (``"package.module:attribute"``) for a module's
    ``__getattr__``, with a DeprecationWarning naming it; AttributeError for other names."""
    target = names.get(name)
    if target is None:
        raise AttributeError(f"module {module!r} has no attribute {name!r}")
    where, attribute = target.split(":")
    warnings.warn(
        f"{module}.{name} is deprecated: use {where}.{attribute}",
        DeprecationWarning,
        stacklevel=3,
    )
    return getattr(importlib.import_module(where), attribute)
