"""The base class of every result: ``to_dict()``, ``plot()``, ``summary()``.

A result is a frozen dataclass whose fields are the result keys of docs/model-reference.md.
Declare each field with :func:`value` to give its unit (shown by ``summary()`` and the
report) and a one-line description::

    @dataclass(frozen=True)
    class FreeResponse(Result):
        time: np.ndarray = value("s", "sample times", axis="time")
        amplitude: float | None = value("m", "initial amplitude of the oscillation")

Results never unpack as tuples. ``to_dict()`` is JSON-ready: arrays become lists, NaN and
missing values become ``None`` (``null``), complex numbers become ``[re, im]``.

In a notebook a result shows itself as a table (``_repr_html_``: every value with its unit
and an engineering prefix, lists shown compactly). A result with curves names their
independent variable (``axis="time"`` on that field): ``to_pandas()`` is then a DataFrame
indexed by it, one column per curve, named with its coordinate and unit (``"roof [m]"``).
``to_xarray()`` gives every array with its dimensions (``dims=("coordinate", "mode")``, or
inferred from the axis) and its unit in ``attrs``. pandas and xarray are the ``data`` extra
(``pip install aerovib[data]``), imported only there. ``key_units()`` is the key -> unit map
that results.json carries beside each analysis.
"""

from __future__ import annotations

import html
import math
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field, fields, is_dataclass
from typing import Any, ClassVar

import numpy as np

from .units import engineering, prefixed

__all__ = [
    "BIG_ARRAY",
    "Result",
    "html_table",
    "jsonable",
    "new_axes",
    "system_html",
    "value",
]

BIG_ARRAY = 100_000
"""Arrays with more numbers than this go to ``arrays.npz`` instead of results.json."""


def value(
    unit: str = "",
    doc: str = "",
    *,
    default: Any = None,
    table: bool = True,
    axis: str | None = None,
    dims: tuple[str, ...] | None = None,
    rows: bool = False,
) -> Any:
    """A result field with its unit and description.

    Parameters
    ----------
    unit, doc : str
        The SI unit (``""``: none) and a one-line description.
    table : bool
        False keeps the field out of the summary tables.
    axis : str, optional
        This field is the independent variable of the result's curves, and ``axis`` the name
        of its dimension (``"time"``, ``"frequency"``, ``"speed"``): ``to_pandas()`` indexes
        by it.
    dims : tuple of str, optional
        The dimensions of an array field, for ``to_xarray()`` (``("coordinate", "mode")``);
        by default inferred from the axis (``(row, axis)``).
    rows : bool
        An array held in Python with one item per column, along its last axis (mode j is
        ``mode_shapes[:, j]``, as numpy, scipy and MATLAB hold eigenvectors) that results.json
        writes as one list per item (rows): ``to_dict()`` moves the last axis first.
    """
    metadata = {"unit": unit, "doc": doc, "table": table, "axis": axis, "dims": dims}
    metadata["rows"] = rows
    return field(default=default, metadata=metadata)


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
            obj = np.stack([obj.real, obj.imag], axis=-1)
        if obj.dtype.kind == "f":
            finite = np.isfinite(obj)
            if not finite.all():
                obj = np.where(finite, obj, None)  # inf and nan: null
        return obj.tolist()  # Python bools, ints and floats (and None), as below, at C speed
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


# -- values in one table cell -----------------------------------------------------------------


def _number(x: Any, unit: str) -> str:
    """A number with an SI-prefixed unit (:func:`aerovib.units.engineering`), complex too."""
    if isinstance(x, complex | np.complexfloating):
        z = complex(x)
        scale, shown_unit = prefixed(max(abs(z.real), abs(z.imag)), unit)
        return f"{engineering(z.real / scale)}{z.imag / scale:+.4g}j {shown_unit}".strip()
    return engineering(x, unit)


LIST_SHOWN = 6
"""A list shows at most this many values in a table (then ``...`` and its size)."""


def _compact(v: Any, unit: str) -> str:
    """A list or array in one cell: its values with one prefix, or its size when large."""
    if isinstance(v, dict):
        items = [f"{k}: {_compact(x, '') if _is_list(x) else _number(x, '')}" for k, x in v.items()]
        return ", ".join(items[:LIST_SHOWN]) + (
            f", ... ({len(items)} items)" if len(items) > LIST_SHOWN else ""
        )
    a = np.asarray(v)
    if a.dtype.kind not in "biufc":
        words = [str(x) for x in np.ravel(a)] if a.ndim else [str(a)]
        more = f", ... ({len(words)} items)" if len(words) > LIST_SHOWN else ""
        return ", ".join(words[:LIST_SHOWN]) + more
    if a.ndim > 1:
        kind = "complex " if a.dtype.kind == "c" else ""
        return f"{' × '.join(map(str, a.shape))} {kind}array {unit}".strip()
    finite = np.abs(a[np.isfinite(a)]) if a.size else a
    scale, shown_unit = prefixed(float(np.max(finite)) if finite.size else 0.0, unit)
    if a.dtype.kind in "iub":
        scale, shown_unit = 1.0, unit
    shown = [_number(x / scale if scale != 1.0 else x, "") for x in a[:LIST_SHOWN]]
    text = ", ".join(shown) + (f", ... ({a.size} values)" if a.size > LIST_SHOWN else "")
    return f"{text} {shown_unit}".strip()


def _is_list(v: Any) -> bool:
    return isinstance(v, np.ndarray | list | tuple | dict)


def html_table(caption: str, rows: list[tuple[str, str, str]]) -> str:
    """An HTML table of ``(key, value, description)`` rows, every text escaped."""
    e = html.escape
    body = "".join(
        f'<tr><th style="text-align:left">{e(k)}</th><td>{v if _is_html(v) else e(v)}</td>'
        f'<td style="text-align:left">{e(d)}</td></tr>'
        for k, v, d in rows
    )
    return f"<table><caption>{e(caption)}</caption><tbody>{body}</tbody></table>"


class _Html(str):
    """Text already escaped (a nested table)."""


def _is_html(text: str) -> bool:
    return isinstance(text, _Html)


# -- the system tables (every @system class) --------------------------------------------------


def system_html(system: Any) -> str:
    """The HTML view of a system: the keys given (with their units) and its properties.

    Serves every ``@system`` class (``aerovib.schema.system`` sets it as ``_repr_html_``);
    every text is escaped.
    """
    tables = [html_table(type(system).__name__, _key_rows(system, "model-file key"))]
    try:
        properties = system.properties()
    except Exception as error:  # a notebook view never raises: it says why it has no table
        rows = [("error", f"{type(error).__name__}: {error}", "properties() failed")]
        tables.append(html_table("properties", rows))
    else:
        if isinstance(properties, Result):
            tables.append(properties._repr_html_())
    return "".join(tables)


def _key_rows(obj: Any, doc: str) -> list[tuple[str, str, str]]:
    """``(key, value with unit, doc)`` of each field of a dataclass given (not None)."""
    import typing

    try:
        hints = typing.get_type_hints(type(obj), include_extras=True)
    except Exception:  # an annotation that does not resolve: no units, the values still show
        hints = {}
    rotation = getattr(obj, "coordinate", None) == "rotation"
    rows = []
    for f in fields(obj):
        v = getattr(obj, f.name)
        if v is not None:
            rows.append((f.name, _cell(v, _annotation_unit(hints.get(f.name), rotation)), doc))
    return rows


def _annotation_unit(annotation: Any, rotation: bool) -> str:
    """The SI unit of a field from its annotation: a ``quantity`` (its dimension) or an
    element form (the ``x-unit`` of its JSON schema, translational then rotational)."""
    import typing

    from .units import DIMENSIONS, QuantitySpec

    stack = [annotation]
    while stack:
        item = stack.pop()
        for meta in getattr(item, "__metadata__", ()):
            if isinstance(meta, QuantitySpec):
                name = meta.rotational if rotation and meta.rotational else meta.dimension
                dimension = DIMENSIONS.get(name) if isinstance(name, str) else None
                if dimension is not None:
                    return dimension.si_unit.replace("*", " ")
            unit = getattr(meta, "json_schema", {}).get("x-unit")
            if isinstance(unit, list) and len(unit) == 2:
                return str(unit[1 if rotation else 0]).replace("*", " ")
        stack.extend(typing.get_args(item))
    return ""


def _cell(v: Any, unit: str) -> str:
    if isinstance(v, Result):
        return _Html(v._repr_html_())
    if is_dataclass(v) and not isinstance(v, type):
        return ", ".join(f"{k} = {text}" for k, text, _ in _key_rows(v, ""))
    if hasattr(v, "shape") and hasattr(v, "nnz"):  # scipy.sparse
        return f"{' × '.join(map(str, v.shape))} sparse matrix ({v.nnz} entries) {unit}".strip()
    if isinstance(v, list | tuple) and v and all(is_dataclass(x) for x in v):
        return "; ".join(_cell(x, unit) for x in v[:LIST_SHOWN]) + (
            f"; ... ({len(v)} items)" if len(v) > LIST_SHOWN else ""
        )
    if _is_list(v):
        try:
            return _compact(v, unit)
        except (TypeError, ValueError):
            return f"{len(v)} items"
    if isinstance(v, int | float | complex | np.number) and not isinstance(v, bool):
        return _number(v, unit)
    return str(v)


# -- the result base class --------------------------------------------------------------------


@dataclass(frozen=True)
class Result:
    """Base of all results. Subclasses are frozen dataclasses declared with :func:`value`."""

    row_dim: ClassVar[str] = "row"
    """The name of the first dimension of a 2-D curve array (``"coordinate"``, ``"mode"``)."""
    row_names: ClassVar[str | None] = None
    """The field that names the rows of the 2-D curve arrays (``"mode_names"``), if any."""

    def to_dict(self, path: str = "", arrays: dict[str, np.ndarray] | None = None) -> dict:
        """The result keys and their values, JSON-ready (see :func:`jsonable`)."""
        out = {}
        for f in fields(self):
            v = getattr(self, f.name)
            if f.metadata.get("rows") and isinstance(v, np.ndarray) and v.ndim >= 2:
                v = np.moveaxis(v, -1, 0)  # the item axis, last in Python, first in JSON
            out[f.name] = jsonable(v, _sub(path, f.name), arrays)
        return out

    def summary(self) -> list[tuple[str, str, str]]:
        """Rows ``(key, value with unit, description)`` for the scalar results: 6 significant
        digits and an SI prefix in the unit the result holds (:meth:`field_unit`), as
        :func:`aerovib.units.engineering` writes them (0.397316 mm, 38.982 kPa)."""
        rows = []
        for f in fields(self):
            v = getattr(self, f.name)
            if not f.metadata.get("table", True) or isinstance(v, np.ndarray | list | dict):
                continue
            if isinstance(v, Result):
                continue
            rows.append(
                (f.name, engineering(v, self.field_unit(f.name), 6), f.metadata.get("doc", ""))
            )
        return rows

    def figures(self) -> dict[str, Callable[[Any], Any]]:
        """The plots a report shows for this result, by name: ``{name: plot(ax)}``."""
        return {"plot": self.plot} if type(self).plot is not Result.plot else {}

    def plot(self, ax: Any = None) -> Any:
        """Plot the result on ``ax`` (a new axes if None) and return the axes."""
        raise NotImplementedError(f"{type(self).__name__} has no plot")

    # -- units and labels ---------------------------------------------------------------------
    def field_unit(self, name: str) -> str:
        """The SI unit of the field ``name`` as this result holds it (``""``: none)."""
        return {f.name: f.metadata.get("unit", "") for f in fields(self)}.get(name, "")

    def key_units(self) -> dict[str, str]:
        """The unit of every key that has one, ``{key: unit}``; a nested result's keys as
        dotted paths (``"fe.natural_frequencies_rad_s"``). A key not in the map carries no
        unit (a ratio, a count, a name)."""
        out = {}
        for f in fields(self):
            v = getattr(self, f.name)
            if isinstance(v, Result):
                out.update({f"{f.name}.{k}": u for k, u in v.key_units().items()})
            elif self.field_unit(f.name):
                out[f.name] = self.field_unit(f.name)
        return out

    def curve_labels(self, name: str, shape: tuple[int, ...]) -> list[tuple[str, str]]:
        """``(label, unit)`` of each curve of the array field ``name`` whose leading dimensions
        are ``shape`` (the axis dimension removed), in C order: by default the field's unit
        and the indices (``"1"``, ``"0, 1"``). Results whose rows are coordinates or modes
        name them here."""
        unit = self.field_unit(name)
        names = getattr(self, self.row_names, None) if self.row_names else None
        if names is not None and len(shape) == 1 and len(names) == shape[0]:
            return [(str(n), unit) for n in names]
        if self.row_dim == "mode" and len(shape) == 1:
            return [(f"mode {j + 1}", unit) for j in range(shape[0])]
        return [(", ".join(map(str, i)), unit) for i in np.ndindex(*shape)]

    def _axis(self) -> tuple[str, str] | None:
        """``(field, dimension)`` of the independent variable, or None."""
        for f in fields(self):
            if f.metadata.get("axis") and getattr(self, f.name) is not None:
                return f.name, f.metadata["axis"]
        return None

    def _axis_curves(self) -> Iterator[tuple[str, str, str, np.ndarray]]:
        """``(field, label, unit, values)`` of every curve over the axis (1-D axis only)."""
        name, _ = self._axis()  # type: ignore[misc]
        n = np.shape(getattr(self, name))[-1]
        for f in fields(self):
            v = getattr(self, f.name)
            if f.name == name or not isinstance(v, np.ndarray) or v.dtype.kind not in "biufc":
                continue
            if v.ndim == 2 and v.shape[-1] != n and v.shape[0] == n:
                v = v.T  # one column per item (mode shapes over positions)
            if v.ndim == 0 or v.shape[-1] != n:
                continue
            if v.ndim == 1:
                yield f.name, "", self.field_unit(f.name), v
                continue
            flat = v.reshape(-1, n)
            labels = self.curve_labels(f.name, v.shape[:-1])
            for (label, unit), row in zip(labels, flat, strict=True):
                yield f.name, label, unit, row

    # -- notebooks ----------------------------------------------------------------------------
    def to_pandas(self, key: str | None = None) -> Any:
        """The curves as a ``pandas.DataFrame`` indexed by the independent variable.

        One column per curve, named ``"<key> <coordinate> [<unit>]"`` (``"displacement roof
        [m]"``, ``"frequency_hz [Hz]"``); with ``key`` only that key's curves, named
        ``"<coordinate> [<unit>]"`` (``"roof [m]"``). Values are the result's arrays (SI),
        complex ones stay complex. Where the axis differs per row (a k-method sweep, one
        speed list per mode), the index is ``(row, axis)``.

        Raises
        ------
        TypeError
            The result has no curves (no field is an axis).
        ImportError
            pandas is not installed (``pip install aerovib[data]``).
        """
        pd = _optional("pandas", "to_pandas")
        axis = self._axis()
        if axis is None:
            raise TypeError(
                f"{type(self).__name__} has no curves over time, frequency or speed: "
                "to_pandas() needs one (use to_dict() or to_xarray())"
            )
        name, dim = axis
        x = np.asarray(getattr(self, name))
        index_name = _label(dim if dim != name else name, self.field_unit(name))
        if x.ndim == 2:
            return self._stacked_frame(pd, name, key, x, index_name)
        if key is not None and key not in {f.name for f in fields(self)}:
            raise KeyError(f"{type(self).__name__} has no key {key!r}")
        columns = {}
        for field_name, label, unit, values in self._axis_curves():
            if key is not None and field_name != key:
                continue
            if key is not None:
                text = label or field_name
            else:
                text = f"{field_name} {label}" if label else field_name
            columns[_label(text, unit)] = values
        return pd.DataFrame(columns, index=pd.Index(x, name=index_name))

    def _stacked_frame(self, pd: Any, name: str, key: str | None, x: np.ndarray, index: str) -> Any:
        """A long frame, for an axis given per row: index (row label, axis value)."""
        labels = self.curve_labels(name, x.shape[:1])
        frames = []
        for r, (label, _) in enumerate(labels):
            columns = {}
            for f in fields(self):
                v = getattr(self, f.name)
                if f.name == name or not isinstance(v, np.ndarray) or v.shape != x.shape:
                    continue
                if key is None or f.name == key:
                    columns[_label(f.name, self.field_unit(f.name))] = v[r]
            frame = pd.DataFrame(columns, index=pd.Index(x[r], name=index))
            frames.append(pd.concat({label: frame}, names=[self.row_dim]))
        return pd.concat(frames)

    def to_xarray(self) -> Any:
        """Every array (and number) of the result as an ``xarray.Dataset``.

        Each array has its dimensions (declared with ``value(dims=...)``, else inferred:
        ``(axis,)`` or ``(row, axis)`` for curves), coordinates where the result names them
        (modes from 1, coordinate names, the axis values), and ``attrs`` ``units`` and
        ``description``.

        Raises
        ------
        ImportError
            xarray is not installed (``pip install aerovib[data]``).
        """
        xr = _optional("xarray", "to_xarray")
        axis = self._axis()
        axis_len = np.shape(getattr(self, axis[0]))[-1] if axis else None
        data, coords = {}, {}
        for f in fields(self):
            v = getattr(self, f.name)
            attrs = {"units": self.field_unit(f.name), "description": f.metadata.get("doc", "")}
            if isinstance(v, bool | np.bool_ | str) or v is None or isinstance(v, Result):
                continue
            if isinstance(v, int | float | complex | np.number):
                data[f.name] = xr.Variable((), v, attrs)
                continue
            if not isinstance(v, np.ndarray) or v.dtype.kind not in "biufc":
                continue
            dims = f.metadata.get("dims")
            if dims is None or len(dims) != v.ndim:
                dims = self._inferred_dims(f.name, v, axis, axis_len)
            if axis and f.name == axis[0] and v.ndim == 1:
                coords[axis[1]] = (axis[1], v, attrs)  # the axis values label its dimension
                continue
            data[f.name] = xr.Variable(dims, v, attrs)
        dataset = xr.Dataset(data, coords=coords, attrs={"result": type(self).__name__})
        for dim, size in dataset.sizes.items():
            if dim not in dataset.coords:
                labels = self.dim_labels(dim, size)
                if labels is not None:
                    dataset = dataset.assign_coords({dim: labels})
        return dataset

    def _inferred_dims(
        self, name: str, v: np.ndarray, axis: tuple[str, str] | None, n: int | None
    ) -> tuple[str, ...]:
        if axis is not None and v.shape[-1] == n:
            lead = (self.row_dim, *[f"{name}_dim{i}" for i in range(1, v.ndim - 1)])
            return (*lead[: v.ndim - 1], axis[1])
        return tuple(f"{name}_dim{i}" for i in range(v.ndim))

    def dim_labels(self, dim: str, size: int) -> list[Any] | None:
        """The coordinate values of dimension ``dim`` (of length ``size``) in ``to_xarray()``:
        modes numbered from 1, coordinates by name where the result has ``coordinates``."""
        if dim == self.row_dim and self.row_names:
            labels = [label for label, _ in self.curve_labels("", (size,))]
            if len(set(labels)) == size:
                return labels
        if dim == "mode":
            return list(range(1, size + 1))
        names = getattr(self, "coordinates", None)
        if dim == "coordinate" and names is not None and len(names) == size:
            return list(names)
        if dim == self.row_dim:
            labels = [label for label, _ in self.curve_labels("", (size,))]
            return labels if len(set(labels)) == size else None
        return None

    def _repr_html_(self) -> str:
        rows = []
        for f in fields(self):
            v = getattr(self, f.name)
            if v is None or (isinstance(v, list | dict) and not v):
                continue
            rows.append((f.name, _cell(v, self.field_unit(f.name)), f.metadata.get("doc", "")))
        return html_table(type(self).__name__, rows)


def _label(text: str, unit: str) -> str:
    return f"{text} [{unit}]" if unit else text


def _optional(module: str, method: str) -> Any:
    import importlib

    try:
        return importlib.import_module(module)
    except ImportError:
        raise ImportError(
            f"{method}() needs {module}: pip install aerovib[data] (or pip install {module})"
        ) from None
