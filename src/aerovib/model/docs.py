"""The model-file reference, generated from the schemas so that it cannot drift from the code.

``python -m aerovib.model.docs > docs/model-reference.md`` (or ``make docs``) writes it; a test
checks that the committed file equals what this module generates.
"""

from __future__ import annotations

import importlib
import inspect
import re
import types
import typing
from dataclasses import MISSING, fields
from typing import Any

from ..units import DIMENSIONS, QuantitySpec

HEADER = """# Model-file reference

Generated from the schemas by `make docs` (`python -m aerovib.model.docs`); do not edit by
hand. A test fails when this file and the code disagree.

A model file has a `[model]` table (`title`, `description`, `reference`: free text), one
`[system]` table with its `kind`, and any number of `[[analysis]]` tables, each with a `kind`.
A value is a number in SI units or a string `"value unit"` (`"4 kN/m"`, `"10 Hz"`,
`"300 rpm"`); its unit must have the dimension the key expects. A frequency in hertz means
cycles per second (`"10 Hz"` is 62.83 rad/s). Unknown keys are errors.

Element forms (stiffness, damping, mass) are one-key tables, nestable: see
[the element forms](#element-forms).

An optional `[sweep]` table turns the model into a parameter study (`aerovib sweep`):
`backend` (`serial` | `processes` | `dask`), `outputs` (result key paths such as
`system.natural_frequency_rad_s` or `analysis.0.flutter_speed`; a list entry by index, e.g.
`analysis.0.natural_frequencies_rad_s.1`, or an array reduced by a final `max`, `min` or
`mean`), `design` (`grid` | `latin_hypercube` | `random`, with `samples` and `seed`) and
`[[sweep.parameter]]` tables: `path` (e.g. `system.mass`, `analysis.0.frequency`) with
`values`, or `start`/`stop`/`num` and `spacing` (`linear` | `log`), or `distribution`
(`normal` | `lognormal` | `uniform`) and its parameters. Results go to `sweep.jsonl`, one
record per point, written as they arrive (`format = "parquet"`: Parquet parts in
`records/`, needs pyarrow); `--resume` computes only what is missing.
"""


SUM = "Masses that move together add: m = m_1 + m_2 + ... (with equivalent masses)."

# element forms whose Python function has another name
ELEMENT_FUNCTIONS = {
    ("mass", "sum"): "parallel",
    ("mass", "spring"): "spring_equivalent_mass",
    ("mass", "cantilever"): "cantilever_equivalent_mass",
    ("mass", "simply_supported"): "simply_supported_equivalent_mass",
    ("mass", "fixed_fixed"): "fixed_fixed_equivalent_mass",
}


def _describe_type(annotation: Any) -> str:
    """The unit or type of a field, read from its annotation's metadata."""
    for arg in [annotation, *typing.get_args(annotation)]:
        for meta in getattr(arg, "__metadata__", ()):
            if isinstance(meta, QuantitySpec):
                unit = DIMENSIONS[meta.dimension].si_unit.replace("*", " ") or "-"
                rule = f", {meta.rule}" if meta.rule else ""
                return f"{DIMENSIONS[meta.dimension].label} [{unit}]{rule}"
            if type(meta).__name__ == "ElementSpec":
                return f"{meta.quantity} or element form"
    origin = typing.get_origin(annotation)
    if origin is typing.Literal:
        return " \\| ".join(f"`{a!r}`".replace("'", '"') for a in typing.get_args(annotation))
    args = [a for a in typing.get_args(annotation) if a is not type(None)]
    if origin in (typing.Union, types.UnionType):
        return " or ".join(_describe_type(a) for a in args)
    if origin is typing.Annotated:
        return _describe_type(args[0])
    name = getattr(origin or annotation, "__name__", str(annotation))
    return TYPE_NAMES.get(name, name)


TYPE_NAMES = {
    "dict": "table",
    "list": "list",
    "str": "string",
    "int": "integer",
    "float": "number",
    "bool": "true or false",
    "Path": "file path (relative to the model file)",
}


def _param_docs(obj: Any) -> dict[str, str]:
    """numpydoc ``Parameters`` descriptions by name (first sentence, one line)."""
    doc = inspect.getdoc(obj) or ""
    match = re.search(r"Parameters\n-+\n(.*?)(\n\n[A-Z][a-z]+\n-+|\Z)", doc, re.S)
    docs: dict[str, str] = {}
    if not match:
        return docs
    name = None
    for line in match.group(1).splitlines():
        if line and not line.startswith(" "):
            names = line.split(" : ")[0]
            name = [n.strip() for n in names.split(",")]
            for n in name:
                docs[n] = ""
        elif name and line.strip():
            for n in name:
                docs[n] = (docs[n] + " " + line.strip()).strip()
    return {n: _cell(text) for n, text in docs.items()}


def _default(value: Any) -> str:
    if value is MISSING or value is ...:
        return "required"
    if value is None:
        return "optional"
    return f"`{value!r}`".replace("'", '"')


def _cell(text: str) -> str:
    """Text fit for a Markdown table cell: numpydoc's double backquotes single, pipes escaped."""
    return text.replace("``", "`").replace("|", "\\|")


def _first_line(obj: Any) -> str:
    return _cell((inspect.getdoc(obj) or "").split("\n\n")[0].replace("\n", " "))


def _result_table(cls: Any) -> list[str]:
    lines = ["| result key | unit | meaning |", "| --- | --- | --- |"]
    for f in fields(cls):
        unit = f.metadata.get("unit", "") or "-"
        lines.append(f"| `{f.name}` | {unit} | {_cell(f.metadata.get('doc', ''))} |")
    return lines


def generate() -> str:
    """The whole reference as Markdown."""
    from .. import elements
    from .registry import ANALYSES, SYSTEMS

    out = [HEADER]
    for kind, cls in SYSTEMS.items():
        out += [f"## System `{kind}`", "", _first_line(cls), ""]
        docs = _param_docs(cls)
        hints = typing.get_type_hints(cls, include_extras=True)
        out += ["| key | value | default | meaning |", "| --- | --- | --- | --- |"]
        for f in fields(cls):
            default = f.default if f.default is not MISSING else MISSING
            out.append(
                f"| `{f.name}` | {_describe_type(hints[f.name])} | {_default(default)} "
                f"| {docs.get(f.name, '')} |"
            )
        props = typing.get_type_hints(cls.properties).get("return")
        if props is not None:
            out += ["", "Properties (`system.properties` in results.json):", ""]
            out += _result_table(props)
        for name, function in ANALYSES.get(kind, {}).items():
            out += ["", f"### Analysis `{name}` (system `{kind}`)", "", _first_line(function), ""]
            docs = _param_docs(function.function)
            out += ["| key | value | default | meaning |", "| --- | --- | --- | --- |"]
            for key, info in function.settings_model.model_fields.items():
                hint = info.annotation
                if info.metadata:
                    hint = typing.Annotated[(hint, *info.metadata)]
                default = ... if info.is_required() else info.default
                described = _describe_type(hint)
                out.append(f"| `{key}` | {described} | {_default(default)} | {docs.get(key, '')} |")
            returns = typing.get_type_hints(function.function).get("return")
            if name in getattr(cls, "result_types", {}):  # one function, a result per system
                module, attribute = cls.result_types[name].split(":")
                returns = getattr(importlib.import_module(module), attribute)
            if returns is not None:
                out += ["", *_result_table(returns)]
        out.append("")
    out += ["## Element forms", "", _first_line(elements), ""]
    out += ["| quantity | form | keys | meaning |", "| --- | --- | --- | --- |"]
    for quantity, names in elements.FORMS.items():
        for name in names:
            function = getattr(elements, ELEMENT_FUNCTIONS.get((quantity, name), name))
            keys = list(inspect.signature(function).parameters)
            if name in ("series", "parallel", "sum"):
                listed = "a list of values or forms"
            elif len(keys) == 1:
                listed = f"a value (the {keys[0].replace('_', ' ')})"
            else:
                listed = "a table: " + ", ".join(keys)
            meaning = SUM if name == "sum" else _first_line(function)
            out.append(f"| {quantity} | `{name}` | {listed} | {meaning} |")
    out.append("")
    return "\n".join(out)


if __name__ == "__main__":  # pragma: no cover
    print(generate(), end="")
