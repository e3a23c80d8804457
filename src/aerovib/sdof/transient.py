r"""Transient and arbitrary forcing of an sdof system: step, impulse, pulses, tables, periodic.

Step and impulse are closed forms (Rao, *Mechanical Vibrations*, 6th ed., sections 4.5.1
and 4.7; Inman, *Engineering Vibration*, 4th ed., sections 3.2 and 3.3). From rest, with zeta < 1,

.. math::

    x_{step}(t) = \frac{F_0}{k}\Big[1 - e^{-\zeta\omega_n t}\big(\cos\omega_d t
        + \frac{\zeta}{\sqrt{1-\zeta^2}}\sin\omega_d t\big)\Big],\qquad
    x_{impulse}(t) = \frac{I}{m\omega_d} e^{-\zeta\omega_n t}\sin\omega_d t,

the step peaking at t_p = pi / omega_d with the overshoot e^{-zeta pi / sqrt(1 - zeta^2)}
(Ogata, *Modern Control Engineering*, 5th ed., section 5-3). Both are the free response
(:func:`aerovib.sdof.free.free_response`) from the right initial state, so that every damping
class, zeta = 1 exactly and zeta > 1 included, is exact.

Every other force goes through the one integrator,
:func:`aerovib.numerics.discretize.modal_response`
(exact for a force that is piecewise linear between samples). A force is one of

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

Peaks and the 2 % settling time are read between samples on the cubic Hermite interpolant of
the exact samples (:func:`aerovib.numerics.discretize.peak`).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Any, Literal

import numpy as np
import pydantic
from pydantic import BeforeValidator, Field, ValidationInfo, WithJsonSchema

from ..budget import require_memory
from ..errors import ModelError, Problem
from ..numerics.discretize import peak, second_order_response, settling_time
from ..results import Result, new_axes, value
from ..schema import DataFile, analysis, fail, suggest
from ..units import quantity, to_si
from .free import _time_to_rest, free_response
from .periodic import (
    MAX_HARMONICS,
    WAVES,
    SteadyState,
    periodic_force,
    periodic_steady_state,
)
from .system import SDOF, rotational_rows

__all__ = [
    "PULSES",
    "Excitation",
    "TimeResponse",
    "aligned_time_step",
    "excitation",
    "forced_response",
    "impulse_response",
    "signal",
    "step_response",
]

PULSES: dict[str, Callable[[np.ndarray], np.ndarray]] = {
    "rectangular": np.ones_like,
    "half_sine": lambda u: np.sin(np.pi * u),
    "triangular": lambda u: 1.0 - np.abs(2.0 * u - 1.0),
    "sawtooth": lambda u: u,
    "ramp": lambda u: u,
}
"""Pulse shapes on 0 <= u = t / t_d <= 1 (times the amplitude)."""

SETTLING_BAND = 0.02
"""The 2 % criterion of the settling time."""

SAMPLES_PER_PERIOD = 50
"""Default time step: a fiftieth of the damped (or natural) period."""

SMOOTH_PULSE_SAMPLES = 2000
"""At least this many steps across a half-sine pulse (FOH error (pi / n)^2 / 12)."""

MAX_STEPS = 20_000_000

BYTES_PER_SAMPLE = 160
"""Peak memory of one time sample of a response [bytes]: time, force, x, v and the
recurrence's temporaries (measured: 94 for a force history, 130 for a step)."""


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
        return values.astype(float).reshape(-1) if values.ndim == 1 else None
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
    bad = np.flatnonzero(np.diff(time) <= 0)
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
    bad = np.flatnonzero(np.diff(time) <= 0)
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


def _even_spacing(time: np.ndarray) -> float | None:
    """The spacing of evenly spaced times (to 1e-6 of a step, as CSV files print), else None."""
    h = (time[-1] - time[0]) / (time.size - 1)
    ideal = time[0] + h * np.arange(time.size)
    return float(h) if np.max(np.abs(time - ideal)) <= 1e-6 * h else None


def _table_excitation(time: np.ndarray, values: np.ndarray, label: str) -> Excitation:
    return Excitation(
        label=label,
        start=float(time[0]),
        end=float(time[-1]),
        after=0.0,
        function=lambda t: np.interp(t, time, values),
        spacing=_even_spacing(time),
        finest=float(np.min(np.diff(time))),
        peak=float(np.max(np.abs(values))),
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


def _period(system: SDOF) -> float | None:
    """The time scale of the system: damped or natural period, else the time constant."""
    p = system.properties()
    return p.damped_period or p.period or p.time_constant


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


def _steps(duration: float, dt: float, key: str) -> int:
    n = math.ceil(duration / dt - 1e-9)
    if n > MAX_STEPS:
        raise ModelError(
            Problem(
                key,
                f"needs {n:,} time steps, more than {MAX_STEPS:,}; shorten the "
                "duration or give a longer time_step",
            )
        )
    require_memory(BYTES_PER_SAMPLE * n, f"{n:,} time steps", key)
    return n


def _sample_problems(system: SDOF, settings: Mapping[str, Any]) -> list[Problem]:
    """The memory of ``points`` samples."""
    points = settings["points"]
    try:
        require_memory(BYTES_PER_SAMPLE * points, f"{points:,} samples", "points")
    except ModelError as error:
        return error.problems
    return []


def _integrate(
    system: SDOF,
    exc: Excitation,
    dt: float,
    end: float,
    x0: float,
    v0: float,
    hold: str,
    method: str,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Time, force, displacement and velocity from exc.start to ``end`` (or just past it).

    The span of the force and what follows it are two runs of the integrator, the second
    starting from the state the first ends in: a jump at the end of the force is exact.
    """
    m, c, k = system.m, system.c, system.k
    n_force = _steps(exc.end - exc.start, dt, "time_step")
    n_total = _steps(end - exc.start, dt, "duration")
    t = exc.start + dt * np.arange(max(n_total, n_force) + 1)
    t[n_force] = exc.end
    force = np.empty(t.size)
    force[: n_force + 1] = exc.function(t[: n_force + 1])
    force[n_force + 1 :] = exc.after
    x, v = (
        a[0]
        for a in second_order_response(
            k / m, c / m, force[: n_force + 1] / m, dt, x0, v0, hold, method
        )
    )
    if n_total > n_force:
        f_after = np.full(n_total - n_force + 1, exc.after / m)
        x2, v2 = (
            a[0]
            for a in second_order_response(k / m, c / m, f_after, dt, x[-1], v[-1], hold, method)
        )
        x, v = np.concatenate([x, x2[1:]]), np.concatenate([v, v2[1:]])
    keep = n_total + 1
    return t[:keep], force[:keep], x[:keep], v[:keep]


# -- results -----------------------------------------------------------------------------------


@dataclass(frozen=True)
class TimeResponse(Result):
    """Response of an sdof system to a step, an impulse or a force history."""

    coordinate: str = value("", "translation or rotation")
    excitation: str = value("", "the force applied")
    time: np.ndarray = value("s", "sample times")
    force: np.ndarray | None = value(
        "N", "F(t) at the sample times (none for an impulse)", table=False
    )
    displacement: np.ndarray = value("m", "x(t)")
    velocity: np.ndarray = value("m/s", "x'(t)")
    peak_time: float | None = value("s", "when |x| is largest (first peak of a step or impulse)")
    peak_displacement: float | None = value("m", "x at peak_time (the largest |x|)")
    final_displacement: float | None = value("m", "where x settles (F_end / k), when stable")
    overshoot: float | None = value("", "(peak - final) / final, for a nonzero final value")
    settling_time: float | None = value(
        "s", "from then on within 2 % of the final value (of the peak when it is 0)"
    )
    period: float | None = value("s", "period of a periodic force")
    harmonics: np.ndarray | None = value("", "harmonic numbers n = 0 .. N kept", table=False)
    harmonic_frequencies_rad_s: np.ndarray | None = value(
        "rad/s", "n omega of each harmonic", table=False
    )
    force_coefficients: np.ndarray | None = value(
        "N", "rows [a_n, b_n] of F = a_0/2 + sum a_n cos n w t + b_n sin n w t", table=False
    )
    force_amplitudes: np.ndarray | None = value(
        "N", "sqrt(a_n^2 + b_n^2) (n = 0: the mean)", table=False
    )
    response_amplitudes: np.ndarray | None = value(
        "m", "amplitude of each harmonic of x (n = 0: the mean)", table=False
    )
    response_phases: np.ndarray | None = value(
        "rad", "lag of each harmonic of x behind that of F", table=False
    )
    force_synthesis_error: float | None = value(
        "", "relative RMS error of the truncated force series (Parseval)"
    )
    response_synthesis_error: float | None = value(
        "", "relative RMS error of the truncated displacement series"
    )
    stiffness: float = value("N/m", "k", table=False)

    def summary(self) -> list[tuple[str, str, str]]:
        rows = super().summary()
        return rotational_rows(rows) if self.coordinate == "rotation" else rows

    def figures(self) -> dict[str, Any]:
        found = {"response": self.plot}
        if self.force is not None:
            found["force"] = self.plot_force
        if self.harmonics is not None:
            found["spectrum"] = self.plot_spectrum
        return found

    def plot(self, ax: Any = None) -> Any:
        """x(t), with the peak, the final value and its 2 % band."""
        ax = new_axes(ax)
        unit = "rad" if self.coordinate == "rotation" else "m"
        ax.plot(self.time, self.displacement, color="C0", label="x(t)")
        if self.final_displacement is not None and self.settling_time is not None:
            final = self.final_displacement
            band = SETTLING_BAND * (abs(final) or abs(self.peak_displacement or 0.0))
            ax.axhspan(final - band, final + band, color="C2", alpha=0.15, label="±2 % band")
            ax.axvline(self.settling_time, color="C2", lw=0.8, ls="--", label="settling time")
        if self.peak_time is not None and self.time[0] <= self.peak_time <= self.time[-1]:
            ax.plot([self.peak_time], [self.peak_displacement], "o", color="C3", label="peak")
        ax.axhline(0, color="0.6", lw=0.6)
        ax.set_xlabel("time [s]")
        ax.set_ylabel(f"displacement [{unit}]")
        ax.set_title(f"Response to {self.excitation}")
        ax.legend(loc="best")
        return ax

    def plot_force(self, ax: Any = None) -> Any:
        """F(t) at the sample times."""
        ax = new_axes(ax)
        ax.plot(self.time, self.force, color="C1")
        ax.axhline(0, color="0.6", lw=0.6)
        ax.set_xlabel("time [s]")
        ax.set_ylabel("torque [N m]" if self.coordinate == "rotation" else "force [N]")
        ax.set_title(f"Force: {self.excitation}")
        return ax

    def plot_spectrum(self, ax: Any = None) -> Any:
        """Force (as the static displacement |F_n| / k) and response amplitude per harmonic.

        Shown up to the last harmonic whose response is 1e-3 of the largest (at most 60).
        """
        ax = new_axes(ax)
        unit = "rad" if self.coordinate == "rotation" else "m"
        x = self.response_amplitudes
        big = np.flatnonzero(x >= 1e-3 * x.max()) if x.max() > 0 else np.array([0])
        n = self.harmonics[: min(max(int(big[-1]), 10), 60) + 1]
        x = x[n]
        if self.stiffness:
            static = self.force_amplitudes[n] / abs(self.stiffness)
            on = static > 0
            ax.plot(n[on], static[on], "s", mfc="none", color="C1", label="|F_n| / k")
        ax.stem(n[x > 0], x[x > 0], basefmt=" ", label="|X_n|")
        ax.set_yscale("log")
        ax.set_xlabel("harmonic n")
        ax.set_ylabel(f"amplitude [{unit}]")
        ax.set_title("Harmonic spectrum of force and response")
        ax.legend(loc="best")
        return ax


# -- analyses ----------------------------------------------------------------------------------


def _final_and_band(system: SDOF, force_after: float, peak_value: float | None):
    """The value x settles to and the 2 % half-band, or (None, None) when it does not settle."""
    if system.stability != "asymptotically_stable":
        return None, None
    final = force_after / system.k
    band = SETTLING_BAND * (abs(final) if final != 0 else abs(peak_value or 0.0))
    return final, band


def _overshoot(final: float | None, peak_value: float | None) -> float | None:
    if not final or peak_value is None:
        return None
    return max((peak_value - final) / final, 0.0)


def _closed_form_settling(t, x, v, final, band, response):
    """Settling time read on the samples, then solved on the closed form ``response(t)``."""
    dt = t[1] - t[0]
    ts = settling_time(x, v, dt, final, band, t0=t[0])
    if ts is None or ts == t[0]:
        return ts
    import scipy.optimize

    def excess(time: float) -> float:
        return abs(float(response(np.array([time]))[0]) - final) - band

    lo, hi = max(ts - dt, t[0]), min(ts + dt, t[-1])
    if excess(lo) > 0 > excess(hi):
        return scipy.optimize.brentq(excess, lo, hi, xtol=1e-15 * max(ts, 1.0))
    return ts


def _settling_duration(system: SDOF) -> float:
    """Long enough to settle within 2 %: 1.5 times the envelope's settling time."""
    p = system.properties()
    zeta, wn = p.damping_ratio, p.natural_frequency_rad_s
    if zeta is not None and 0 < zeta < 1:
        settle = -math.log(SETTLING_BAND * math.sqrt(1 - zeta * zeta)) / (zeta * wn)
        return max(1.5 * settle, 3 * p.damped_period)
    if p.time_constant and zeta and zeta >= 1:  # x ~ t e^{-t/tau} at worst (critical)
        return 3.0 * math.log(1 / SETTLING_BAND) * p.time_constant
    return 10 * (p.period or p.time_constant or 1.0)


def _step_problems(system: SDOF, settings: Mapping[str, Any]) -> list[Problem]:
    """A positive stiffness: the response tends to F0 / k."""
    if system.k <= 0:
        return [Problem("stiffness", "must be positive for a step response (x -> F0/k)")]
    return _sample_problems(system, settings)


@analysis(check=_step_problems)
def step_response(
    system: SDOF,
    *,
    force_amplitude: quantity("force", "nonzero", rotational="torque"),
    duration: quantity("time", "positive") | None = None,
    points: Annotated[int, Field(ge=2, le=10_000_000)] = 1001,
) -> TimeResponse:
    r"""Response from rest to a step force F0 applied at t = 0, in closed form.

    x = F0/k plus the free response from x(0) = -F0/k, for zeta < 1
    x = F0/k [1 - e^{-zeta wn t}(cos wd t + zeta/sqrt(1-zeta^2) sin wd t)] (Rao section 4.7,
    the step response and its specifications; Inman section 3.2). The first peak is at
    t_p = pi/wd with the overshoot e^{-zeta pi/sqrt(1 - zeta^2)}; a critically damped or
    overdamped system creeps up to F0/k without overshoot.

    Parameters
    ----------
    system : SDOF
        Needs a positive stiffness (the final value F0 / k).
    force_amplitude : float or str [N or N m]
        F0, the height of the step.
    duration : float or str [s], optional
        Default: 1.5 times the 2 % settling time (ten periods when undamped).
    points : int
        Number of samples, 2 to 10,000,000.

    Returns
    -------
    TimeResponse
        ``time``, ``displacement``, ``peak_time``, ``peak_displacement``, ``overshoot``,
        ``settling_time`` (2 % of F0/k), ``final_displacement`` = F0/k.

    Examples
    --------
    >>> from aerovib import SDOF
    >>> r = step_response(SDOF(mass=1, stiffness=100, damping_ratio=0.1), force_amplitude=100)
    >>> round(r.overshoot, 6), round(r.peak_time, 6)   # e^{-0.1 pi/sqrt(0.99)}, pi/wd
    (0.729248, 0.315742)
    """
    m, c, k = system.m, system.c, system.k
    f0 = force_amplitude
    final = f0 / k
    t = np.linspace(0.0, duration or _settling_duration(system), points)

    def response(times: np.ndarray) -> np.ndarray:
        return final + free_response(m, c, k, -final, 0.0, times)[0]

    dx, v = free_response(m, c, k, -final, 0.0, t)
    x = final + dx
    props = system.properties()
    zeta = props.damping_ratio
    peak_time = peak_value = overshoot = settling = None
    if zeta is not None and 0 <= zeta < 1:
        wd = props.damped_frequency_rad_s
        peak_time = math.pi / wd
        overshoot = math.exp(-zeta * math.pi / math.sqrt((1 - zeta) * (1 + zeta)))
        peak_value = final * (1 + overshoot)
    elif zeta is not None and zeta >= 1:
        peak_value, overshoot = final, 0.0  # approached, never passed
    if system.stability == "asymptotically_stable":
        settling = _closed_form_settling(t, x, v, final, SETTLING_BAND * abs(final), response)
    return TimeResponse(
        coordinate=system.coordinate,
        excitation=f"a step of {f0:.6g} {'N m' if system.coordinate == 'rotation' else 'N'}",
        time=t,
        force=np.full(t.size, f0),
        displacement=x,
        velocity=v,
        peak_time=peak_time,
        peak_displacement=peak_value,
        final_displacement=final if system.stability == "asymptotically_stable" else None,
        overshoot=overshoot,
        settling_time=settling,
        stiffness=k,
    )


@analysis(check=_sample_problems)
def impulse_response(
    system: SDOF,
    *,
    impulse: quantity("impulse", "nonzero", rotational="rotational_damping"),
    duration: quantity("time", "positive") | None = None,
    points: Annotated[int, Field(ge=2, le=10_000_000)] = 1001,
) -> TimeResponse:
    r"""Response from rest to an impulse I at t = 0 (a blow), in closed form.

    x = I h(t), with the impulse response function h(t) = e^{-zeta wn t} sin(wd t) / (m wd)
    for zeta < 1 (Rao section 4.5.1, the impulse response function): the free response from
    x(0) = 0, x'(0) = I/m, exact for every damping class. Its peak is the first stationary point,
    t_p = atan2(wd, zeta wn) / wd (pi / (2 wn) undamped, 1/wn at zeta = 1).

    Parameters
    ----------
    system : SDOF
    impulse : float or str [N s, or N m s for rotation]
        I, the time integral of the blow.
    duration : float or str [s], optional
        Default: 1.5 times the 2 % settling time (ten periods when undamped).
    points : int
        Number of samples, 2 to 10,000,000.

    Returns
    -------
    TimeResponse
        ``time``, ``displacement``, ``peak_time``, ``peak_displacement``, ``settling_time``
        (within 2 % of the peak about 0).

    Examples
    --------
    >>> from aerovib import SDOF
    >>> r = impulse_response(SDOF(mass=2, stiffness=200), impulse="1 N s")
    >>> round(r.peak_displacement, 6), round(r.peak_time, 6)   # I/(m wn), pi/(2 wn)
    (0.05, 0.15708)
    """
    m, c, k = system.m, system.c, system.k
    v0 = impulse / m
    t = np.linspace(0.0, duration or _settling_duration(system), points)
    x, v = free_response(m, c, k, 0.0, v0, t)
    stable = system.stability in ("asymptotically_stable", "marginally_stable") and k > 0
    peak_time = peak_value = settling = None
    if stable:
        peak_time = _time_to_rest(m, c, k, 0.0, v0)
        peak_value = float(free_response(m, c, k, 0.0, v0, np.array([peak_time]))[0][0])
    elif t.size > 1:
        peak_time, peak_value = (float(a) for a in peak(x, v, t[1] - t[0]))
    final, band = _final_and_band(system, 0.0, peak_value) if stable else (None, None)
    if final is not None:
        settling = _closed_form_settling(
            t, x, v, final, band, lambda s: free_response(m, c, k, 0.0, v0, s)[0]
        )
    unit = "N m s" if system.coordinate == "rotation" else "N s"
    return TimeResponse(
        coordinate=system.coordinate,
        excitation=f"an impulse of {impulse:.6g} {unit}",
        time=t,
        force=None,
        displacement=x,
        velocity=v,
        peak_time=peak_time,
        peak_displacement=peak_value,
        final_displacement=final,
        settling_time=settling,
        stiffness=k,
    )


def _periodic_response(
    system: SDOF,
    spec: Mapping[str, Any],
    duration: float | None,
    time_step: float | None,
) -> TimeResponse:
    m, c, k = system.m, system.c, system.k
    full, label, force_of = periodic_force(spec, "N m" if system.coordinate == "rotation" else "N")
    period = full.period
    steady: SteadyState = periodic_steady_state(
        m, c, k, full, harmonics=spec["harmonics"], tolerance=spec["tolerance"]
    )
    scale = _period(system)
    wanted = time_step or min(period / 200, scale / SAMPLES_PER_PERIOD if scale else period)
    per_period = math.ceil(period / wanted - 1e-9)  # the step divides the period
    dt = period / per_period
    end = duration or 2 * period
    t = np.arange(_steps(end, dt, "duration") + 1) * dt
    x, v = steady.sampled(per_period, t.size)
    series = steady.series
    tp, xp = peak(x, v, dt)
    return TimeResponse(
        coordinate=system.coordinate,
        excitation=label,
        time=t,
        force=force_of(t),
        displacement=x,
        velocity=v,
        peak_time=float(tp),
        peak_displacement=float(xp),
        period=period,
        harmonics=series.harmonics,
        harmonic_frequencies_rad_s=series.frequencies_rad_s,
        force_coefficients=np.stack([series.cos_coefficients, series.sin_coefficients], axis=1),
        force_amplitudes=series.amplitudes,
        response_amplitudes=steady.amplitudes,
        response_phases=steady.phases,
        force_synthesis_error=series.synthesis_error,
        response_synthesis_error=steady.response_error,
        stiffness=k,
    )


def _forced_problems(system: SDOF, settings: Mapping[str, Any]) -> list[Problem]:
    """No initial conditions with a periodic force (its response is the steady state)."""
    if "periodic" in settings["force"]:
        for key in ("initial_displacement", "initial_velocity"):
            if settings[key] is not None:
                message = (
                    "is not used with a periodic force: the response is its steady "
                    "state (give the force as a table for the start-up)"
                )
                return [Problem(key, message)]
    return []


@analysis(check=_forced_problems)
def forced_response(
    system: SDOF,
    *,
    force: signal("force", rotational="torque"),
    duration: quantity("time", "positive") | None = None,
    time_step: quantity("time", "positive") | None = None,
    initial_displacement: quantity("length", rotational="angle") | None = None,
    initial_velocity: quantity("velocity", rotational="frequency") | None = None,
    hold: Literal["foh", "zoh"] = "foh",
    method: Literal["exact", "duhamel"] = "exact",
) -> TimeResponse:
    """Response to a pulse, a table, a CSV file or a periodic force (see the module docstring).

    Parameters
    ----------
    system : SDOF
    force : table
        One of ``{ pulse = "half_sine", amplitude = F0, duration = t_d }`` (pulses
        rectangular, half_sine, triangular, sawtooth, ramp), ``{ table = { time = [...],
        value = [...] } }``, ``{ file = "force.csv" }`` (columns time, value; relative to the
        model file) or ``{ periodic = { wave = "square", amplitude = F0, period = tau } }``
        (waves square, triangle, sawtooth; optional mean, and harmonics = N or tolerance on
        the displacement, default 1e-6; or table or file giving one period).
    duration : float or str [s], optional
        Default: past the end of the force, 1.5 times the system's 2 % settling time (two
        periods of a periodic force).
    time_step : float or str [s], optional
        Default: a fiftieth of the system's period, made to divide the pulse (or the
        record's own spacing, or the period of a periodic force, of which it is at most
        1/200); at least 2000 steps across a half-sine.
    initial_displacement, initial_velocity : float or str [m, m/s], optional
        Default: at rest. Not used with a periodic force, whose response is the steady state.
    hold : {"foh", "zoh"}
        Force between samples: piecewise linear or held constant.
    method : {"exact", "duhamel"}
        Exact recurrence or the Duhamel convolution (the same numbers; for comparison).

    Returns
    -------
    TimeResponse
        ``time``, ``force``, ``displacement``, ``velocity``, ``peak_time``,
        ``peak_displacement``, ``final_displacement``, ``overshoot``, ``settling_time``;
        periodic: ``harmonics``, ``force_coefficients``, ``response_amplitudes``,
        ``response_phases``, the synthesis errors.

    Examples
    --------
    >>> from aerovib import SDOF
    >>> s = SDOF(mass=1, stiffness=(2 * np.pi) ** 2)           # T = 1 s, undamped
    >>> r = forced_response(s, force={"pulse": "rectangular", "amplitude": 1, "duration": 0.5})
    >>> round(r.peak_displacement * s.k, 9)                    # 2 F0/k for t_d >= T/2
    2.0
    """
    if "periodic" in force:
        return _periodic_response(system, force["periodic"], duration, time_step)
    exc = excitation(force, "N m" if system.coordinate == "rotation" else "N")
    scale = _period(system)
    wanted = time_step or (scale / SAMPLES_PER_PERIOD if scale else (exc.end - exc.start) / 1000)
    dt = aligned_time_step(exc, wanted, smooth_floor=time_step is None)
    end = duration if duration is not None else exc.end + _settling_duration(system)
    x0, v0 = initial_displacement or 0.0, initial_velocity or 0.0
    t, f, x, v = _integrate(system, exc, dt, max(end, exc.start + dt), x0, v0, hold, method)
    tp, xp = (float(a) for a in peak(x, v, dt, t0=t[0]))
    final, band = _final_and_band(system, exc.after, xp)
    settling = None
    if final is not None and t[-1] > exc.end:  # the force has ended: x settles to `final`
        settling = settling_time(x, v, dt, final, band, t0=t[0])
    return TimeResponse(
        coordinate=system.coordinate,
        excitation=exc.label,
        time=t,
        force=f,
        displacement=x,
        velocity=v,
        peak_time=tp,
        peak_displacement=xp,
        final_displacement=final,
        overshoot=_overshoot(final, xp),
        settling_time=settling,
        stiffness=system.k,
    )
