"""The base class of every result: ``to_dict()``, ``plot()``, ``summary()``.

A result is a frozen dataclass whose fields are the result keys of docs/model-reference.md.
Declare each field with :func:`value` to give its unit (shown by ``summary()`` and the
report) and a one-line description::

    @dataclass(frozen=True)
    class FreeResponse(Result):
        time: np.ndarray = value("s", "sample times")
        amplitude: float | None = value("m", "initial amplitude of the oscillation")

Results never unpack as tuples. ``to_dict()`` is JSON-ready: arrays become lists, NaN and
missing values become ``None`` (``null``), complex numbers become ``[re, im]``.
"""

from __future__ import annotations

import html
import math
from collections.abc import Callable
from dataclasses import dataclass, field, fields
from typing import Any

import numpy as np

from .units import format_value

__all__ = ["BIG_ARRAY", "Result", "jsonable", "new_axes", "value"]

BIG_ARRAY = 100_000
"""Arrays with more numbers than this go to ``arrays.npz`` instead of results.json."""


def value(unit: str = "", doc: str = "", *, default: Any = None, table: bool = True) -> Any:
    """A result field with its unit and description (``table=False`` keeps it out of tables)."""
    return field(default=default, metadata={"unit": unit, "doc": doc, "table": table})


def new_axes(ax: Any = None, **subplot: Any) -> Any:
    """``ax`` itself, or a new pyplot axes when ``ax`` is None (matplotlib loads lazily)."""
    if ax is not None:
        return ax
    import matplotlib.pyplot as plt

    _, ax = plt.subplots(**subplot)
    return ax


def jsonable(obj: Any, path: str = "", arrays: dict[str, np.ndarray] | None = None) -> Any:
    """A JSON-ready copy of ``obj``.

    With an ``arrays`` dict, arrays of more than :data:`BIG_ARRAY` numbers are moved into it
    under their key path and replaced by ``{"npz": "arrays.npz", "name": path, "shape": ...}``.
    """
    if isinstance(obj, Result):
        return obj.to_dict(path=path, arrays=arrays)
    if isinstance(obj, dict):
        return {k: jsonable(v, _sub(path, k), arrays) for k, v in obj.items()}
    if isinstance(obj, np.ndarray) and obj.dtype.kind in "biufc":
        if arrays is not None and obj.size > BIG_ARRAY:
            arrays[path] = obj
            return {"npz": "arrays.npz", "name": path, "shape": list(obj.shape)}
        if obj.dtype.kind == "c":
            return jsonable(np.stack([obj.real, obj.imag], axis=-1).tolist())
        return jsonable(obj.tolist())
    if isinstance(obj, list | tuple):
        return [jsonable(v, _sub(path, str(i)), arrays) for i, v in enumerate(obj)]
    if isinstance(obj, bool | np.bool_):
        return bool(obj)
    if isinstance(obj, int | np.integer):
        return int(obj)
    if isinstance(obj, float | np.floating):
        x = float(obj)
        return x if math.isfinite(x) else None
    if isinstance(obj, complex | np.complexfloating):
        return [jsonable(obj.real), jsonable(obj.imag)]
    return obj


def _sub(path: str, key: str) -> str:
    return f"{path}.{key}" if path else key


@dataclass(frozen=True)
class Result:
    """Base of all results. Subclasses are frozen dataclasses declared with :func:`value`."""

    def to_dict(self, path: str = "", arrays: dict[str, np.ndarray] | None = None) -> dict:
        """The result keys and their values, JSON-ready (see :func:`jsonable`)."""
        return {
            f.name: jsonable(getattr(self, f.name), _sub(path, f.name), arrays)
            for f in fields(self)
        }

    def summary(self) -> list[tuple[str, str, str]]:
        """Rows ``(key, value with unit, description)`` for the scalar results."""
        rows = []
        for f in fields(self):
            v = getattr(self, f.name)
            if not f.metadata.get("table", True) or isinstance(v, np.ndarray | list | dict):
                continue
            if isinstance(v, Result):
                continue
            rows.append(
                (f.name, format_value(v, f.metadata.get("unit", "")), f.metadata.get("doc", ""))
            )
        return rows

    def figures(self) -> dict[str, Callable[[Any], Any]]:
        """The plots a report shows for this result, by name: ``{name: plot(ax)}``."""
        return {"plot": self.plot} if type(self).plot is not Result.plot else {}

    def plot(self, ax: Any = None) -> Any:
        """Plot the result on ``ax`` (a new axes if None) and return the axes."""
        raise NotImplementedError(f"{type(self).__name__} has no plot")

    def _repr_html_(self) -> str:
        rows = "".join(
            f"<tr><th>{html.escape(k)}</th><td>{html.escape(v)}</td><td>{html.escape(d)}</td></tr>"
            for k, v, d in self.summary()
        )
        return f"<table><caption>{type(self).__name__}</caption>{rows}</table>"
