"""Module attributes imported on first use (PEP 562), and deprecated names that warn.

A package whose ``__init__`` would otherwise import every module (and numpy, scipy, sympy
with them) declares where each public name lives and gets its module ``__getattr__`` and
``__dir__`` from :func:`lazy_attributes`; the name is imported the first time it is asked
for and kept, so the next look-up is a plain attribute. A name that moved warns each time it
is used (:func:`moved`) and is never kept, so every use is seen.
"""

from __future__ import annotations

import importlib
import warnings
from collections.abc import Callable, Mapping, Sequence
from typing import Any

__all__ = ["lazy_attributes", "moved", "places"]


def places(package: str, modules: Mapping[str, Sequence[str]]) -> dict[str, str]:
    """Each public name's place for :func:`lazy_attributes`, from the names each module of
    ``package`` holds.

    >>> places("aerovib.sdof", {"free": ("free_response",), "shock": ("ShockSpectrum",)})
    {'free_response': 'aerovib.sdof.free', 'ShockSpectrum': 'aerovib.sdof.shock'}
    """
    return {name: f"{package}.{module}" for module, names in modules.items() for name in names}


def _resolve(name: str, target: str) -> Any:
    """``"module"``: the attribute ``name`` of it; ``"module:attribute"``: that attribute;
    ``"module:"``: the module itself."""
    where, colon, attribute = target.partition(":")
    module = importlib.import_module(where)
    if not colon:
        return getattr(module, name)
    return getattr(module, attribute) if attribute else module


def lazy_attributes(
    namespace: dict[str, Any],
    where: Mapping[str, str],
    deprecated: Mapping[str, str] | None = None,
) -> tuple[Callable[[str], Any], Callable[[], list[str]]]:
    """The module ``__getattr__`` and ``__dir__`` of a lazy package.

    Parameters
    ----------
    namespace
        The module's ``globals()``: where a name, once imported, is kept.
    where
        Each public name and its place (module path, see :func:`_resolve`).
    deprecated
        Old names and their new places (``"module:attribute"``): each use warns
        (:func:`moved`).
    """
    old = dict(deprecated or {})

    def __getattr__(name: str) -> Any:
        if name in where:
            value = _resolve(name, where[name])
            namespace[name] = value
            return value
        return moved(namespace["__name__"], name, old)

    def __dir__() -> list[str]:
        return sorted({*namespace, *where})

    return __getattr__, __dir__


def moved(module: str, name: str, names: Mapping[str, str]) -> Any:
    """The object ``names[name]`` (``"package.module:attribute"``) for a module's
    ``__getattr__``, with a DeprecationWarning naming it; AttributeError for other names."""
    target = names.get(name)
    if target is None:
        raise AttributeError(f"module {module!r} has no attribute {name!r}")
    where, _, attribute = target.partition(":")
    warnings.warn(
        f"{module}.{name} is deprecated: use {where}.{attribute}",
        DeprecationWarning,
        stacklevel=3,
    )
    return getattr(importlib.import_module(where), attribute)
