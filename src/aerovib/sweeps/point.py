"""One point of a sweep: the model with its parameter values put in, loaded, run and read.

A point goes through the normal loader (so every rule of a model file applies to it) and
:func:`aerovib.model.loader.run`; a point whose input is invalid or whose analysis fails is
recorded with its error (:func:`evaluate`), and the sweep goes on. :func:`run_chunk` computes
a chunk of points where a backend runs it (:mod:`aerovib.sweeps.backends`).
"""

from __future__ import annotations

import threading
import time
import warnings
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import AnalysisError, ModelError
from ..model.loader import Model, from_data, run
from ..model.sweep import REDUCTIONS
from ..results import Result, jsonable

__all__ = ["PointContext", "evaluate", "extract", "parsed_once", "run_chunk", "substitute"]

_MAX_ERROR = 500


@dataclass(frozen=True)
class PointContext:
    """What computing a point needs: the model's tables, the parameter and output paths."""

    data: dict[str, Any]
    text: str
    source: str
    paths: tuple[str, ...]
    outputs: tuple[str, ...]
    allow_paths: tuple[str, ...] = ()  # folders opened to its data files (--allow-path)


# -- one point ----------------------------------------------------------------------------
def evaluate(context: PointContext, index: int, values: Sequence[Any]) -> dict[str, Any]:
    """The record of one point: its model loaded and run, its outputs read.

    Parameters
    ----------
    context : PointContext
        The model and the paths.
    index : int
        The point's index (its place in the sweep).
    values : sequence
        The parameter values, SI, in the order of ``context.paths``.

    Returns
    -------
    dict
        ``index``, ``parameters``, ``outputs``, ``status`` (``ok`` or ``failed``), ``error``
        and, when the point warned, ``warnings``.
    """
    record: dict[str, Any] = {
        "index": index,
        "parameters": {p: jsonable(v) for p, v in zip(context.paths, values, strict=True)},
        "outputs": dict.fromkeys(context.outputs),
        "status": "ok",
        "error": None,
    }
    # the lock: warnings.catch_warnings changes process-wide state (threaded Dask workers)
    with _ONE_POINT_AT_A_TIME, warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            data = context.data
            for path, v in zip(context.paths, values, strict=True):
                data = substitute(data, path.split("."), v)
            model = from_data(data, context.text, context.source, allow_paths=context.allow_paths)
            result = run(model)
            record["outputs"] = {p: extract(result, p) for p in context.outputs}
        except (ModelError, AnalysisError) as error:
            record |= {"status": "failed", "error": _one_line(str(error))}
        except Exception as error:  # a bug met at this point: recorded, the sweep goes on
            text = f"internal error (a bug, please report it): {type(error).__name__}: {error}"
            record |= {"status": "failed", "error": _one_line(text)}
    notes = list(dict.fromkeys(_one_line(str(w.message)) for w in caught))
    if notes:
        record["warnings"] = notes
    return record


def substitute(data: Any, keys: Sequence[str], new: Any) -> Any:
    """A copy of ``data`` with ``new`` at the key path ``keys`` (only the path is copied).

    >>> substitute({"system": {"mass": 1, "stiffness": 2}}, ["system", "mass"], 3.0)
    {'system': {'mass': 3.0, 'stiffness': 2}}
    >>> substitute({"analysis": [{"kind": "free"}]}, ["analysis", "0", "duration"], 2.0)
    {'analysis': [{'kind': 'free', 'duration': 2.0}]}
    """
    head, rest = keys[0], keys[1:]
    if isinstance(data, list):
        copy, slot = list(data), int(head)
        copy[slot] = substitute(data[slot], rest, new) if rest else new
    else:
        copy, slot = dict(data), head
        copy[slot] = substitute(data[slot], rest, new) if rest else new
    return copy


def extract(result: Any, path: str) -> Any:
    """The JSON-ready value at an output path of a run (None where it does not exist).

    ``system.<key>`` reads the system's properties, ``analysis.<i>.<key>`` a result; then
    list indices, table keys, and a last ``max``, ``min`` or ``mean`` over an array.
    """
    keys = path.split(".")
    if keys[0] == "system":
        node, rest = result.properties, keys[1:]
    else:
        node, rest = result.analyses[int(keys[1])].result, keys[2:]
    for depth, key in enumerate(rest):
        if node is None:
            return None
        if depth == len(rest) - 1 and key in REDUCTIONS and not isinstance(node, Result | Mapping):
            numbers = np.asarray(node, dtype=float)
            return jsonable(REDUCTIONS[key](numbers)) if numbers.size else None
        if isinstance(node, Result) and hasattr(node, key):
            node = getattr(node, key)
        elif isinstance(node, Mapping):
            node = node.get(key)
        elif isinstance(node, list | tuple | np.ndarray) and key.lstrip("-").isdigit():
            i = int(key)
            node = node[i] if -len(node) <= i < len(node) else None
        else:
            raise ModelError(f"output {path!r}: {key!r} is not a key or index of its value")
    return jsonable(node)


def run_chunk(
    context: PointContext, chunk: Sequence[tuple[int, Sequence[Any]]]
) -> tuple[list[dict[str, Any]], float, float]:
    """The records of a chunk of ``(index, values)`` points, the seconds they took and the
    CPU seconds of the thread that computed them (BLAS runs in it: one thread)."""
    start, cpu = time.perf_counter(), time.thread_time()
    records = [evaluate(context, i, v) for i, v in chunk]
    return records, time.perf_counter() - start, time.thread_time() - cpu


_ONE_POINT_AT_A_TIME = threading.Lock()


def _one_line(text: str) -> str:
    line = "; ".join(part.strip() for part in text.splitlines() if part.strip())
    return line if len(line) <= _MAX_ERROR else line[: _MAX_ERROR - 1] + "…"


def parsed_once(data: Mapping[str, Any], model: Model) -> dict[str, Any]:
    """The model's tables with each top-level ``"value unit"`` replaced by its SI number.

    The loader has turned them into SI floats already (``model.system``, the settings of
    ``model.analyses``); giving the points those numbers spares every point the parsing of
    the same units again, and changes nothing else: the numbers are the ones the strings
    gave. Nested values, text and element forms stay as they are.
    """

    def numbers(table: Mapping[str, Any], validated: Callable[[str], Any]) -> dict[str, Any]:
        out = dict(table)
        for key, raw in table.items():
            new = validated(key) if isinstance(raw, str) and key != "kind" else None
            if isinstance(new, float):
                out[key] = new
        return out

    out = dict(data)
    if isinstance(data.get("system"), Mapping) and model.system is not None:
        out["system"] = numbers(data["system"], lambda k: getattr(model.system, k, None))
    tables = data.get("analysis")
    if isinstance(tables, list) and len(tables) == len(model.analyses):
        out["analysis"] = [
            numbers(t, spec.settings.get) for t, spec in zip(tables, model.analyses, strict=True)
        ]
    return out
