"""One point of a sweep: the model with its parameter values put in, validated, run and read.

Every rule of a model file applies to a point, but the model is not loaded again for each
one: the base model is validated once per worker (:class:`PointModels`), and each point
validates what its values change. A point that varies the system validates the system's
table with the new values (each key and the system's cross-key rules, as the loader does),
then gives every analysis the new system: an analysis whose keys are swept is validated
again, the others keep their settings and run their cross-key rules (``check``) on the new
system. A point the fast route refuses, or cannot take, goes through the loader
(:func:`aerovib.model.loader.from_data`) on the model file's tables with its values put in,
which gives the one-line error of the file, the key and the rule. A point whose input is
invalid or whose analysis fails is recorded with its error, and the sweep goes on.

:func:`run_chunk` computes a chunk of points where a backend runs it
(:mod:`aerovib.sweeps.backends`) and sends back a :class:`ChunkResult`: the outputs of its
points as one array when they are all numbers, the errors and warnings of the few points
that have them; :meth:`ChunkResult.records` makes the records where the sweep runs.
"""

from __future__ import annotations

import threading
import time
import warnings
from collections.abc import Callable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import AnalysisError, ModelError
from ..io.paths import allowing
from ..model.loader import AnalysisSpec, Model, from_data, run
from ..model.sweep import REDUCTIONS
from ..results import Result, jsonable

__all__ = [
    "ChunkResult",
    "PointChunk",
    "PointContext",
    "PointModels",
    "evaluate",
    "extract",
    "parsed_once",
    "run_chunk",
    "substitute",
]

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


# -- the model of a point -----------------------------------------------------------------
class _Refused(Exception):
    """The fast route cannot build this point: the loader builds it (and says why)."""


class PointModels:
    """The base model validated once, and the points' models built from it.

    :meth:`model_at` validates only what a point's values change (see the module's
    docstring); it raises for any point the loader would refuse, and for any it cannot
    take, so that the caller loads that point the normal way. ``usable`` is False when the
    base model itself does not load, or warns while it is validated (then every point is
    loaded, so that each records its warnings).
    """

    def __init__(self, context: PointContext) -> None:
        self.context = context
        self.usable = False
        try:
            with warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter("always")
                model = from_data(
                    context.data, context.text, context.source, allow_paths=context.allow_paths
                )
        except Exception:  # every point then loads, and fails with the loader's message
            return
        if caught or model.system is None:
            return
        self.model = model
        self.base_dir = Path(context.source).resolve().parent  # as the loader finds data files
        system = context.data["system"]
        self.system_table = {k: v for k, v in system.items() if k != "kind"}
        tables = context.data.get("analysis", [])
        self.analysis_tables = [{k: v for k, v in t.items() if k != "kind"} for t in tables]
        self.system_keys: list[tuple[int, list[str]]] = []
        self.analysis_keys: dict[int, list[tuple[int, list[str]]]] = {}
        for j, path in enumerate(context.paths):
            keys = path.split(".")
            if keys[0] == "system":
                self.system_keys.append((j, keys[1:]))
            else:
                self.analysis_keys.setdefault(int(keys[1]), []).append((j, keys[2:]))
        self.coordinate = getattr(model.system, "coordinate", None)
        self.usable = True

    def model_at(self, values: Sequence[Any]) -> Model:
        """The model of the point with ``values`` (in the order of the context's paths).

        The loader ignores the RuntimeWarnings of validation (an overflow while reading a
        value is a "must be finite" problem): :func:`_point` drops those of this call."""
        base = self.model
        if self.context.allow_paths:
            with allowing(self.context.allow_paths):
                system, analyses = self._validated(base, values)
        else:
            system, analyses = self._validated(base, values)
        model = object.__new__(Model)  # dataclasses.replace, without checking every field
        vars(model).update(vars(base), system=system, analyses=analyses)
        return model

    def _validated(self, base: Model, values: Sequence[Any]) -> tuple[Any, list[AnalysisSpec]]:
        system = base.system
        if self.system_keys:
            table = self.system_table
            for j, keys in self.system_keys:
                table = substitute(table, keys, values[j])
            validator = type(base.system).__pydantic_validator__
            system = validator.validate_python(table, context={"base_dir": self.base_dir})
        new_system = system is not base.system
        same_context = getattr(system, "coordinate", None) == self.coordinate
        analyses = []
        for i, spec in enumerate(base.analyses):
            swept = self.analysis_keys.get(i)
            if swept or (new_system and not same_context):
                table = self.analysis_tables[i]
                for j, keys in swept or ():
                    table = substitute(table, keys, values[j])
                settings = spec.function.validate(table, system, base_dir=self.base_dir)
                spec = AnalysisSpec(spec.kind, spec.function, settings)
            elif new_system and spec.function.problems(system, spec.settings):
                raise _Refused  # a cross-key rule of the analysis on this system
            analyses.append(spec)
        return system, analyses


_MODELS: tuple[PointContext, PointModels] | None = None


def _point_models(context: PointContext) -> PointModels:
    """The :class:`PointModels` of ``context``, built once per process for the latest context."""
    global _MODELS
    if _MODELS is None or _MODELS[0] is not context:
        _MODELS = (context, PointModels(context))
    return _MODELS[1]


def _model_of(context: PointContext, fast: PointModels, values: Sequence[Any]) -> Model:
    if fast.usable:
        try:
            return fast.model_at(values)
        except Exception:  # refused, or a rule broken: the loader says which, as for a file
            pass
    data = context.data
    for path, v in zip(context.paths, values, strict=True):
        data = substitute(data, path.split("."), v)
    return from_data(data, context.text, context.source, allow_paths=context.allow_paths)


# -- points ---------------------------------------------------------------------------------
@dataclass(frozen=True)
class ChunkResult:
    """What a worker sends back for a chunk of points: compact, not one object per point.

    ``values`` holds the outputs of every point, one row per point: a float array (NaN for
    a missing output; a finite number is never NaN in a record) when every output is a
    float or missing, else a list of rows. ``errors`` and ``warnings`` are keyed by the
    point's place in the chunk. ``seconds`` and ``cpu`` are the wall and CPU time of the
    chunk's points (the CPU of the thread that computed them: BLAS runs in it).
    """

    paths: tuple[str, ...]
    outputs: tuple[str, ...]
    values: Any
    errors: dict[int, str] = field(default_factory=dict)
    warnings: dict[int, list[str]] = field(default_factory=dict)
    seconds: float = 0.0
    cpu: float = 0.0

    def records(self, chunk: PointChunk) -> list[dict[str, Any]]:
        """The records of the chunk's ``(index, values)`` points, by their place in it.

        The chunk's arrays become Python numbers in one pass each (``tolist``), a missing
        output None: what is left per point is making its record.
        """
        paths, outputs = self.paths, self.outputs
        # each row has a value per path by construction; strict zips cost a third more
        out = [
            {
                "index": index,
                "parameters": dict(zip(paths, values, strict=False)),
                "outputs": dict(zip(outputs, row, strict=False)),
                "status": "ok",
                "error": None,
            }
            for index, values, row in zip(
                chunk.indices.tolist(), chunk.plain_values(), _rows(self.values), strict=True
            )
        ]
        for place, error in self.errors.items():
            out[place]["status"], out[place]["error"] = "failed", error
        for place, notes in self.warnings.items():
            out[place]["warnings"] = notes
        return out


def _rows(values: Any) -> list[list[Any]]:
    """A chunk's outputs as rows of Python values, NaN (a missing output) as None."""
    if not isinstance(values, np.ndarray):
        return values
    missing = np.isnan(values)
    if missing.any():
        values = values.astype(object)
        values[missing] = None
    return values.tolist()


def _plain(value: Any) -> Any:
    """:func:`~aerovib.results.jsonable` of a parameter value, a finite float at once."""
    return value if type(value) is float and value - value == 0.0 else jsonable(value)


@dataclass(frozen=True)
class PointChunk:
    """A chunk of ``(index, values)`` points as a backend sends it to a worker: the indices
    and the values as arrays (the values as tuples unless they are all floats), which pickle
    as a few blocks of bytes and which Dask does not walk value by value."""

    indices: np.ndarray
    values: Any

    @classmethod
    def of(cls, chunk: Sequence[tuple[int, Sequence[Any]]]) -> PointChunk:
        indices = np.fromiter((i for i, _ in chunk), dtype=np.int64, count=len(chunk))
        values: Any = [v for _, v in chunk]
        if values and all(type(x) is float for v in values for x in v):
            values = np.array(values, dtype=float).reshape(len(chunk), -1)
        return cls(indices, values)

    def __len__(self) -> int:
        return len(self.indices)

    def __getitem__(self, where: slice) -> PointChunk:
        """The points of a slice of this chunk (views of its arrays)."""
        return PointChunk(self.indices[where], self.values[where])

    def plain_values(self) -> list[list[Any]]:
        """The points' values as a record holds them (JSON-ready: an infinity None)."""
        values = self.values
        if isinstance(values, np.ndarray):
            if np.isfinite(values).all():
                return values.tolist()
            values = values.tolist()
        return [list(map(_plain, v)) for v in values]

    def __iter__(self) -> Iterator[tuple[int, Sequence[Any]]]:
        values = self.values
        if isinstance(values, np.ndarray):
            values = map(tuple, values.tolist())
        return zip(self.indices.tolist(), values, strict=True)


def _point(
    context: PointContext, fast: PointModels, values: Sequence[Any]
) -> tuple[list[Any], str | None, list[str]]:
    """The outputs of one point, its error (None) and its warnings."""
    outputs, error = [None] * len(context.outputs), None
    # the lock: warnings.catch_warnings changes process-wide state (threaded Dask workers)
    with _ONE_POINT_AT_A_TIME, warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            model = _model_of(context, fast, values)
            if caught:  # as the loader: no RuntimeWarning of validation
                caught[:] = [w for w in caught if not issubclass(w.category, RuntimeWarning)]
            result = run(model)
            outputs = [extract(result, p) for p in context.outputs]
        except (ModelError, AnalysisError) as failure:
            error = _one_line(str(failure))
        except Exception as failure:  # a bug met at this point: recorded, the sweep goes on
            text = f"internal error (a bug, please report it): {type(failure).__name__}: {failure}"
            error = _one_line(text)
        if error is not None:
            outputs = [None] * len(context.outputs)
    return outputs, error, list(dict.fromkeys(_one_line(str(w.message)) for w in caught))


def run_chunk(context: PointContext, chunk: Sequence[tuple[int, Sequence[Any]]]) -> ChunkResult:
    """The outputs, errors and warnings of a chunk of ``(index, values)`` points."""
    with _ONE_POINT_AT_A_TIME:
        fast = _point_models(context)  # once per context in this process, before the clock
    start, cpu = time.perf_counter(), time.thread_time()
    rows, errors, notes = [], {}, {}
    for place, (_, values) in enumerate(chunk):
        outputs, error, caught = _point(context, fast, values)
        rows.append(outputs)
        if error is not None:
            errors[place] = error
        if caught:
            notes[place] = caught
    if all(type(x) is float or x is None for row in rows for x in row):
        values: Any = np.array(rows, dtype=float).reshape(len(rows), len(context.outputs))
    else:
        values = rows
    return ChunkResult(
        context.paths,
        context.outputs,
        values,
        errors,
        notes,
        time.perf_counter() - start,
        time.thread_time() - cpu,
    )


def evaluate(context: PointContext, index: int, values: Sequence[Any]) -> dict[str, Any]:
    """The record of one point: its model validated and run, its outputs read.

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
    chunk = PointChunk.of([(index, values)])
    return run_chunk(context, chunk).records(chunk)[0]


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
