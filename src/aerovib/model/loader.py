"""Model files: TOML in, a validated :class:`Model` out, and :func:`run` for its results.

A model file has a ``[model]`` table (title), one ``[system]`` table with its ``kind``,
any number of ``[[analysis]]`` tables, each with a ``kind``, and optionally a ``[sweep]``
table (a parameter study of the model, see :mod:`aerovib.sweep`). :func:`load` checks
everything and reports every problem at once::

    machine.toml: [system].mass: must be positive (got -1 kg)
    machine.toml: [analysis.0].duraton: unknown key (did you mean 'duration'?)
"""

from __future__ import annotations

import dataclasses
import tomllib
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from .. import __version__
from ..errors import AnalysisError, ModelError, Problem
from ..io.files import MAX_MODEL_BYTES, read_bytes
from ..io.paths import allowing
from ..results import Result, jsonable
from .schema import problems_from, suggest, system_keys, unknown_keys

__all__ = ["AnalysisRun", "Model", "RunResult", "from_data", "load", "loads", "run"]

TOP_LEVEL = ["model", "system", "analysis", "sweep"]
MODEL_KEYS = ["title", "description", "reference"]


@dataclass(frozen=True)
class AnalysisSpec:
    """One ``[[analysis]]`` table, validated: its kind, function and SI settings."""

    kind: str
    function: Any
    settings: dict[str, Any]


@dataclass(frozen=True)
class Model:
    """A validated model file: metadata, the system and its analyses."""

    title: str
    source: str
    text: str
    system_kind: str
    system: Any
    analyses: list[AnalysisSpec]
    description: str = ""
    reference: str = ""
    sweep: dict[str, Any] | None = None  # the [sweep] table as written (aerovib.sweep)
    allow_paths: tuple[str, ...] = ()  # folders opened to its data files (aerovib.io.paths)

    @property
    def base_dir(self) -> Path:
        return Path(self.source).resolve().parent


@dataclass(frozen=True)
class AnalysisRun:
    kind: str
    settings: dict[str, Any]
    result: Result


@dataclass(frozen=True)
class RunResult:
    """Everything a run produced: the model, the system's properties, each analysis result."""

    model: Model
    properties: Result
    analyses: list[AnalysisRun] = field(default_factory=list)

    def to_dict(self, arrays: dict[str, np.ndarray] | None = None) -> dict[str, Any]:
        """The results.json document (big arrays moved to ``arrays`` when it is given)."""
        return {
            "aerovib_version": __version__,
            "model": {"title": self.model.title, "source": self.model.source},
            "system": {
                "kind": self.model.system_kind,
                "properties": self.properties.to_dict("system.properties", arrays),
            },
            "analyses": [
                {
                    "kind": a.kind,
                    "settings": jsonable(a.settings),
                    "results": a.result.to_dict(f"analyses.{i}.results", arrays),
                }
                for i, a in enumerate(self.analyses)
            ],
        }


def load(path: str | Path, *, allow_paths: Iterable[str | Path] = ()) -> Model:
    """Read and validate a model file; raise ModelError naming the file on any problem.

    ``allow_paths``: folders its data files may be read from besides the model file's own
    (``aerovib run --allow-path DIR``); see :mod:`aerovib.io.paths`.
    """
    name = str(path)
    try:
        raw = read_bytes(path, "model file", MAX_MODEL_BYTES)
    except ModelError as error:
        raise error.within(file=name) from None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError:
        raise ModelError("is not UTF-8 text", file=name) from None
    return loads(text, source=name, allow_paths=allow_paths)


def loads(text: str, source: str = "<string>", *, allow_paths: Iterable[str | Path] = ()) -> Model:
    """Validate a model given as TOML text (``source`` names it in messages)."""
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as error:
        raise ModelError(f"invalid TOML: {error}", file=source) from None
    return from_data(data, text, source, allow_paths=allow_paths)


def from_data(
    data: dict[str, Any],
    text: str = "",
    source: str = "<data>",
    *,
    allow_paths: Iterable[str | Path] = (),
) -> Model:
    """Validate a model given as the parsed TOML tables (``text`` is kept for the report)."""
    with allowing(allow_paths) as allowed:
        model = _from_data(data, text, source)
    return dataclasses.replace(model, allow_paths=tuple(str(p) for p in allowed))


def _from_data(data: dict[str, Any], text: str, source: str) -> Model:
    from .registry import ANALYSES, SYSTEMS

    problems = unknown_keys(data, TOP_LEVEL)
    base_dir = Path(source).resolve().parent  # relative data files are found here
    meta = data.get("model", {})
    if not isinstance(meta, dict):
        problems.append(Problem("[model]", "must be a table"))
        meta = {}
    problems += unknown_keys(meta, MODEL_KEYS, "[model]")
    for key in MODEL_KEYS:
        if key in meta and not isinstance(meta[key], str):
            problems.append(Problem(f"[model].{key}", f"must be a string (got {meta[key]!r})"))

    system, kind = None, None
    table = data.get("system")
    if table is None:
        problems.append(Problem("[system]", "is required (a table with a kind)"))
    elif not isinstance(table, dict):
        problems.append(Problem("[system]", "must be a table"))
    else:
        kind = table.get("kind")
        if kind is None:
            problems.append(Problem("[system].kind", f"is required, one of {', '.join(SYSTEMS)}"))
        elif kind not in SYSTEMS:
            problems.append(Problem("[system].kind", _unknown_kind(kind, SYSTEMS)))
            kind = None
        else:
            system, found = _build_system(SYSTEMS[kind], table, base_dir)
            problems += found

    analyses = []
    tables = data.get("analysis", [])
    if not isinstance(tables, list):
        problems.append(Problem("[analysis]", "must be an array of tables: write [[analysis]]"))
        tables = []
    for i, entry in enumerate(tables):
        where = f"[analysis.{i}]"
        if not isinstance(entry, dict):
            problems.append(Problem(where, "must be a table"))
            continue
        akind = entry.get("kind")
        if kind is None:
            continue  # the system is unknown; its analyses cannot be checked
        choices = ANALYSES.get(kind, {})
        if akind is None:
            problems.append(Problem(f"{where}.kind", f"is required, one of {', '.join(choices)}"))
            continue
        if akind not in choices:
            problems.append(Problem(f"{where}.kind", _unknown_kind(akind, choices, kind)))
            continue
        function = choices[akind]
        settings_table = {k: v for k, v in entry.items() if k != "kind"}
        try:
            settings = function.validate(settings_table, system, base_dir=base_dir)
        except ModelError as error:
            problems += error.within(where).problems
            continue
        analyses.append(AnalysisSpec(akind, function, settings))

    if "sweep" in data and kind is not None:
        from ..sweep.spec import sweep_problems

        problems += sweep_problems(data)
    if problems:
        raise ModelError(problems, file=source)
    return Model(
        title=meta.get("title", Path(source).stem),
        source=source,
        text=text,
        system_kind=kind,
        system=system,
        analyses=analyses,
        description=meta.get("description", ""),
        reference=meta.get("reference", ""),
        sweep=data.get("sweep"),
    )


def _unknown_kind(kind: Any, choices: dict[str, Any], system: str | None = None) -> str:
    what = f"analysis for a {system} system" if system else "system kind"
    hint = suggest(kind, choices) if isinstance(kind, str) else ""
    return f"unknown {what}: {kind!r}{hint}; choose one of {', '.join(choices)}"


def _build_system(
    cls: type, table: dict[str, Any], base_dir: Path | None = None
) -> tuple[Any, list[Problem]]:
    """The system of a ``[system]`` table; relative file paths in it are found in ``base_dir``
    (the model file's folder), given to the fields' validators as the context ``base_dir``."""
    from pydantic import ValidationError

    values = {k: v for k, v in table.items() if k != "kind"}
    keys = system_keys(cls)
    problems = unknown_keys(values, keys, "[system]")
    given = {k: v for k, v in values.items() if k in keys}
    try:
        validator = cls.__pydantic_validator__
        return validator.validate_python(given, context={"base_dir": base_dir}), problems
    except ModelError as error:
        return None, problems + error.within("[system]").problems
    except ValidationError as error:
        return None, problems + ModelError(problems_from(error)).within("[system]").problems


def run(model: Model | str | Path) -> RunResult:
    """Run every analysis of a model (a :class:`Model` or a model-file path)."""
    if not isinstance(model, Model):
        model = load(model)
    runs = []
    for i, spec in enumerate(model.analyses):
        try:
            result = spec.function.function(model.system, **spec.settings)
        except ModelError as error:
            raise error.within(f"[analysis.{i}]", file=model.source) from None
        except AnalysisError as error:
            raise AnalysisError(f"{model.source}: [analysis.{i}] ({spec.kind}): {error}") from None
        runs.append(AnalysisRun(spec.kind, spec.settings, result))
    return RunResult(model=model, properties=model.system.properties(), analyses=runs)
