r"""The force histories of the time analyses: pulses, tables, CSV records and periodic
forces, as model-file fields (:func:`signal`) and as sampled histories (:func:`excitation`).

A force is one of

* a pulse, ``{ pulse = "half_sine", amplitude = "1 kN", duration = "10 ms" }``, starting at
  t = 0; shapes over 0 <= t <= t_d (u = t / t_d)::

      rectangular  ┌──┐     half_sine   ╭─╮     triangular  /\      sawtooth   /|     ramp   /‾‾‾
                   ┘  └              ─╯   ╰─              _/  \_             _/ |_         _/
      F0           1                 sin(pi u)            1 - |2u - 1|       u (then 0)   u (then 1)

  The ramp rises over t_d and then holds F0: a step with a finite rise time (Rao section 4.5).
  The step is chosen so that t_d (and t_d/2) are samples, so the polyline pulses are
  integrated exactly; the half-sine takes at least 2000 samples (error (pi/n)^2/12 of the
  response, 2e-7).
* a table, ``{ table = { time = [...], value = [...] } }``: the polyline through the samples,
  zero after the last (evenly spaced samples are integrated exactly; uneven ones are
  resampled linearly to an even step);
* a CSV file, ``{ file = "force.csv" }``, with a header row naming the columns ``time`` and
  ``value`` (a path relative to the model file), read as a table;
* a periodic force, ``{ periodic = { wave = "square", amplitude = "100 N", period = "0.5 s" } }``
  (``square``, ``triangle``, ``sawtooth``; or ``table`` / ``file`` giving one period), whose
  steady state is the sum of the harmonic responses (:mod:`aerovib.sdof.periodic`), with
  ``harmonics = N`` or automatic to ``tolerance`` (relative RMS error of the displacement,
  default 1e-6).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Any

import numpy as np
import pydantic
from pydantic import BeforeValidator, ValidationInfo, WithJsonSchema

from ..errors import ModelError
from ..schema import DataFile, fail, suggest
from ..units import to_si
from .periodic import MAX_HARMONICS, WAVES

__all__ = [
    "PULSES",
    "Excitation",
    "aligned_time_step",
    "excitation",
    "read_table_file",
    "signal",
]

PULSES: dict[str, Callable[[np.ndarray], np.ndarray]] = {
    "rectangular": np.ones_like,
    "half_sine": lambda u: np.sin(np.pi * u),
    "triangular": lambda u: 1.0 - np.abs(2.0 * u - 1.0),
    "sawtooth": lambda u: u,
    "ramp": lambda u: u,
}
"""Pulse shapes on 0 <= u = t / t_d <= 1 (times the amplitude)."""

SMOOTH_PULSE_SAMPLES = 2000
"""At least this many steps across a half-sine pulse (FOH error (pi / n)^2 / 12)."""

# -- force definitions (model-file tables) -------------------------------------------------------

_FORMS = ("pulse", "table", "file", "periodic")
_FORM_KEYS = {
    "pulse": ("pulse", "amplitude", "duration"),
    "table": ("table",),
    "file": ("file",),
    "periodic": ("periodic",),
}
_PERIODIC_KEYS = ("wave", "table", "file", "amplitude", "period", "mean", "harmonics", "tolerance")
_FILE_ADAPTER = pydantic.TypeAdapter(DataFile)


class _Collect:
    """Problems found in one force table, each with its sub-key."""

    def __init__(self, info: ValidationInfo):
        self.items: list[tuple[str, str]] = []
        self.context = info.context or {}

    def add(self, key: str, message: str) -> None:
        self.items.append((key, message))

    def quantity(self, value: Any, dimension: str, key: str, rule: str | None = None) -> Any:
        try:
            return to_si(value, dimension, rule=rule)
        except ModelError as error:
            self.add(key, error.problems[0].message)
            return None

    def raise_if_any(self) -> None:
        if self.items:
            (key, message), rest = self.items[0], self.items[1:]
            message += "".join(f"; {k}: {m}" for k, m in rest)
            raise fail(message, key=key)


def _series(values: Any, key: str, out: _Collect, dimension: str) -> np.ndarray | None:
    """A list (or array) of numbers, or of ``"value unit"`` strings, as SI floats."""
    if isinstance(values, np.ndarray) and values.dtype.kind in "biuf":
        return np.asarray(values, dtype=float) if values.ndim == 1 else None
    if not isinstance(values, list | tuple):
        out.add(key, f"must be a list of numbers (got {values!r})")
        return None
    array = np.empty(len(values))
    for i, v in enumerate(values):
        if isinstance(v, int | float) and not isinstance(v, bool) and math.isfinite(v):
            array[i] = v
            continue
        x = out.quantity(v, dimension, f"{key}[{i}]")
        if x is None:
            return None
        array[i] = x
    return array


def _check_samples(time: np.ndarray, values: np.ndarray, where: str, out: _Collect) -> bool:
    if time.size != values.size:
        out.add(f"{where}value", f"has {values.size} samples, time has {time.size}")
        return False
    if time.size < 2:
        out.add(f"{where}time", f"needs at least 2 samples (got {time.size})")
        return False
    bad = np.flatnonzero(time[1:] <= time[:-1])
    if bad.size:
        i = int(bad[0]) + 1
        out.add(
            f"{where}time",
            f"must increase from sample to sample (sample {i}: {time[i]:g} after {time[i - 1]:g})",
        )
        return False
    return True


def _table(body: Any, key: str, out: _Collect, dimension: str) -> dict[str, np.ndarray] | None:
    if not isinstance(body, Mapping):
        out.add(key, f"must be a table with time and value lists (got {body!r})")
        return None
    for name in body:
        if name not in ("time", "value"):
            out.add(f"{key}.{name}", "unknown key" + suggest(str(name), ["time", "value"]))
    missing = [name for name in ("time", "value") if name not in body]
    for name in missing:
        out.add(f"{key}.{name}", "is required")
    if missing:
        return None
    time = _series(body["time"], f"{key}.time", out, "time")
    values = _series(body["value"], f"{key}.value", out, dimension)
    if time is None or values is None or not _check_samples(time, values, f"{key}.", out):
        return None
    return {"time": time, "value": values}


def read_table_file(path: Path) -> tuple[np.ndarray, np.ndarray]:
    """The ``time`` and ``value`` columns of a CSV file (header row), checked.

    Raises
    ------
    ModelError
        Naming the file: not a CSV file, a missing column, a cell that is not a finite
        number, fewer than 2 rows, or times that do not increase.
    """
    from ..io.tables import describe_header, read_csv

    try:
        columns = read_csv(path)
    except ModelError as error:
        raise ModelError(f"{path.name}: {error.problems[0].message}") from None
    missing = [name for name in ("time", "value") if name not in columns]
    if missing:
        found = describe_header(list(columns)) or "none"
        raise ModelError(
            f"{path.name}: needs the columns time and value (missing {', '.join(missing)}; "
            f"the header has {found})"
        )
    time, values = columns["time"], columns["value"]
    if time.size < 2:
        raise ModelError(f"{path.name}: needs at least 2 data rows (got {time.size})")
    bad = np.flatnonzero(time[1:] <= time[:-1])
    if bad.size:
        i = int(bad[0]) + 1
        raise ModelError(
            f"{path.name}: time must increase from row to row (data row {i + 1}: "
            f"{time[i]:g} after {time[i - 1]:g})"
        )
    return time, values


def _file(value: Any, key: str, out: _Collect) -> Path | None:
    try:
        path = _FILE_ADAPTER.validate_python(value, context=out.context)
    except pydantic.ValidationError as error:
        out.add(key, error.errors()[0]["msg"])
        return None
    try:
        read_table_file(path)  # checked now, so that a bad file fails `aerovib check`
    except ModelError as error:
        out.add(key, error.problems[0].message)
        return None
    return path


def _periodic(body: Any, out: _Collect, dimension: str) -> dict[str, Any] | None:
    key = "periodic"
    if not isinstance(body, Mapping):
        out.add(key, f"must be a table with a wave, table or file (got {body!r})")
        return None
    for name in body:
        if name not in _PERIODIC_KEYS:
            out.add(f"{key}.{name}", "unknown key" + suggest(str(name), _PERIODIC_KEYS))
    forms = [name for name in ("wave", "table", "file") if name in body]
    if len(forms) != 1:
        given = f" (got {', '.join(forms)})" if forms else ""
        out.add(key, f"needs exactly one of wave, table or file{given}")
        return None
    spec: dict[str, Any] = {}
    form = forms[0]
    if form == "wave":
        if not isinstance(body["wave"], str) or body["wave"] not in WAVES:
            out.add(f"{key}.wave", f"must be one of {', '.join(WAVES)} (got {body['wave']!r})")
        spec["wave"] = body["wave"]
        for name, dim, rule in (("amplitude", dimension, None), ("period", "time", "positive")):
            if name not in body:
                out.add(f"{key}.{name}", f"is required with wave = {body['wave']!r}")
            else:
                spec[name] = out.quantity(body[name], dim, f"{key}.{name}", rule)
        spec["mean"] = out.quantity(body.get("mean", 0.0), dimension, f"{key}.mean")
    else:
        for name in ("amplitude", "period", "mean"):
            if name in body:
                out.add(f"{key}.{name}", f"is not used with {form} (one period is given)")
        if form == "table":
            spec["table"] = _table(body["table"], f"{key}.table", out, dimension)
        else:
            spec["file"] = _file(body["file"], f"{key}.file", out)
    harmonics = body.get("harmonics")
    if harmonics is not None and (
        isinstance(harmonics, bool)
        or not isinstance(harmonics, int)
        or not 1 <= harmonics <= MAX_HARMONICS
    ):
        out.add(
            f"{key}.harmonics", f"must be an integer from 1 to {MAX_HARMONICS} (got {harmonics!r})"
        )
    if harmonics is not None and "tolerance" in body:
        out.add(f"{key}.tolerance", "give harmonics or tolerance, not both")
    tolerance = out.quantity(body.get("tolerance", 1e-6), "dimensionless", f"{key}.tolerance")
    if tolerance is not None and not 0 < tolerance < 1:
        out.add(f"{key}.tolerance", f"must be between 0 and 1 (got {tolerance!r})")
    spec.update(harmonics=harmonics, tolerance=tolerance)
    return spec


def _parse_signal(
    value: Any, info: ValidationInfo, dimension: str, rotational: str | None, periodic: bool
) -> dict[str, Any]:
    if rotational and (info.context or {}).get("coordinate") == "rotation":
        dimension = rotational
    out = _Collect(info)
    forms = _FORMS if periodic else _FORMS[:3]
    if not isinstance(value, Mapping):
        raise fail(f"must be a table with one of {', '.join(forms)} (got {value!r})")
    given = [name for name in _FORMS if name in value]
    if len(given) == 1 and given[0] not in forms:
        raise fail(f"cannot be {given[0]} here; give one of {', '.join(forms)}", key=given[0])
    if len(given) != 1:
        what = f" (got {', '.join(given)})" if given else ""
        raise fail(f"needs exactly one of {', '.join(forms)}{what}")
    form = given[0]
    allowed = _FORM_KEYS[form]
    for name in value:
        if name not in allowed:
            out.add(str(name), f"unknown key with {form}" + suggest(str(name), allowed))
    spec: dict[str, Any] = {}
    if form == "pulse":
        shape = value["pulse"]
        if not isinstance(shape, str) or shape not in PULSES:
            out.add(
                "pulse",
                f"must be one of {', '.join(PULSES)} (got {shape!r})" + suggest(str(shape), PULSES),
            )
        spec["pulse"] = shape
        for name in ("amplitude", "duration"):
            if name not in value:
                out.add(name, f"is required with pulse = {shape!r}")
        if "amplitude" in value:
            spec["amplitude"] = out.quantity(value["amplitude"], dimension, "amplitude")
        if "duration" in value:
            spec["duration"] = out.quantity(value["duration"], "time", "duration", "positive")
    elif form == "table":
        spec["table"] = _table(value["table"], "table", out, dimension)
    elif form == "file":
        spec["file"] = _file(value["file"], "file", out)
    else:
        spec["periodic"] = _periodic(value["periodic"], out, dimension)
    out.raise_if_any()
    return spec


@dataclass(frozen=True)
class SignalSpec:
    """Metadata of a force (or base acceleration) field: the dimension of its values."""

    dimension: str
    rotational: str | None = None
    periodic: bool = True


def signal(dimension: str, *, rotational: str | None = None, periodic: bool = True) -> Any:
    """The field type of a force-like setting: a pulse, table, file or periodic table.

    Validates to a plain dict in SI (``{"pulse": "half_sine", "amplitude": 1000.0,
    "duration": 0.01}``, ``{"file": Path(...)}``, ...), read by :func:`excitation`.
    """

    def validate(value: Any, info: ValidationInfo) -> dict[str, Any]:
        return _parse_signal(value, info, dimension, rotational, periodic)

    schema = {"type": "object", "x-forms": list(_FORMS if periodic else _FORMS[:3])}
    return Annotated[
        dict,
        BeforeValidator(validate),
        WithJsonSchema(schema),
        SignalSpec(dimension, rotational, periodic),
    ]


# -- force histories ---------------------------------------------------------------------------


@dataclass(frozen=True)
class Excitation:
    """A force history: ``function`` on [start, end], then the constant ``after``.

    Attributes
    ----------
    label : str
        What it is, for titles and tables.
    start, end : float
        The span of the record [s].
    after : float
        The value after ``end`` (0 for a pulse or a record; the amplitude for a ramp).
    function : callable
        Values at times in [start, end] (at a jump, the value inside the span).
    corners : tuple of float
        Times that must be samples for the polyline to be exact (the pulse's corners).
    spacing : float or None
        The record's own even sample spacing (tables), else None.
    finest : float or None
        The smallest sample spacing of a record (tables), else None.
    smooth : bool
        Curved between its corners (half-sine): fine sampling needed.
    peak : float
        Largest |value|.
    samples : ndarray or None
        The values of an even record whose times are t_k = start + k spacing to round-off:
        sampled at a whole fraction of its spacing, it is interpolated without a search.
    """

    label: str
    start: float
    end: float
    after: float
    function: Callable[[np.ndarray], np.ndarray]
    corners: tuple[float, ...] = ()
    spacing: float | None = None
    finest: float | None = None
    smooth: bool = False
    peak: float = 0.0
    samples: np.ndarray | None = None

    def sampled(self, t: np.ndarray, dt: float) -> np.ndarray:
        """The values at the times ``t`` = start + k dt inside [start, end]."""
        if self.samples is None or self.spacing is None:
            return self.function(t)
        steps = round(self.spacing / dt)  # dt divides the spacing (aligned_time_step)
        if steps == 1 and t.size == self.samples.size:
            return self.samples
        values = self.samples
        whole = values[:-1, None] + np.outer(np.diff(values), np.arange(steps) / steps)
        out = np.empty(t.size)
        n = min(t.size, whole.size)
        out[:n] = whole.reshape(-1)[:n]
        out[n:] = values[-1]
        return out


def _even_spacing(time: np.ndarray) -> tuple[float | None, bool]:
    """The spacing of evenly spaced times (to 1e-6 of a step, as CSV files print), else None;
    and whether they are the grid t_0 + k h itself, to round-off (no resampling needed)."""
    h = (time[-1] - time[0]) / (time.size - 1)
    off = np.arange(time.size, dtype=float)
    off *= h
    off += time[0]
    off -= time
    worst = max(float(off.max()), -float(off.min()))
    if worst > 1e-6 * h:
        return None, False
    return float(h), worst <= 8 * np.finfo(float).eps * max(abs(time[0]), abs(time[-1]))


def _table_excitation(time: np.ndarray, values: np.ndarray, label: str) -> Excitation:
    spacing, on_grid = _even_spacing(time)
    return Excitation(
        label=label,
        start=float(time[0]),
        end=float(time[-1]),
        after=0.0,
        function=lambda t: np.interp(t, time, values),
        spacing=spacing,
        finest=None if spacing is not None else float(np.min(np.diff(time))),
        peak=max(float(values.max()), -float(values.min())),
        samples=values if on_grid else None,
    )


def excitation(spec: Mapping[str, Any], unit: str = "N") -> Excitation:
    """The force history of a validated (non-periodic) force table (see :func:`signal`).

    ``unit`` is the unit of its values, for the label (``"N"``, ``"N m"``, ``"m/s^2"``).
    """
    if "pulse" in spec:
        shape, amplitude, duration = spec["pulse"], spec["amplitude"], spec["duration"]
        function = PULSES[shape]
        corners = (0.0, duration / 2, duration) if shape == "triangular" else (0.0, duration)
        return Excitation(
            label=f"a {shape.replace('_', '-')} pulse, {amplitude:.6g} {unit} for {duration:.6g} s",
            start=0.0,
            end=duration,
            after=amplitude if shape == "ramp" else 0.0,
            function=lambda t: amplitude * function(np.clip(t / duration, 0.0, 1.0)),
            corners=corners,
            smooth=shape == "half_sine",
            peak=abs(amplitude),
        )
    if "table" in spec:
        table = spec["table"]
        return _table_excitation(
            table["time"], table["value"], f"a table of {table['time'].size} samples"
        )
    if "file" in spec:
        path = Path(spec["file"])
        time, values = read_table_file(path)
        return _table_excitation(time, values, f"the record {path.name} ({time.size} samples)")
    raise ModelError("a periodic force has no transient history; see forced_response")


def aligned_time_step(exc: Excitation, wanted: float, smooth_floor: bool = True) -> float:
    """The largest step <= ``wanted`` that divides the force: its corners (or its own samples)
    are samples, so that a polyline force is integrated exactly; a half-sine gets at least
    ``SMOOTH_PULSE_SAMPLES`` steps when ``smooth_floor``."""
    span = exc.end - exc.start
    if exc.spacing is not None:  # an even record: a whole number of steps per sample
        return exc.spacing / max(1, math.ceil(exc.spacing / wanted - 1e-9))
    if exc.finest is not None:  # an uneven record: resolve its closest samples
        wanted = min(wanted, exc.finest)
    n = math.ceil(span / wanted - 1e-9)
    if exc.corners:
        if exc.smooth and smooth_floor:
            n = max(n, SMOOTH_PULSE_SAMPLES)
        parts = len(exc.corners) - 1  # 2 with a corner at mid-pulse
        n = parts * math.ceil(n / parts)
    return span / n  # an uneven record: its ends are samples, the rest is resampled
