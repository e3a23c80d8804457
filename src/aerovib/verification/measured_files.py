"""Verification cases of measured data through aerovib's readers (:mod:`aerovib.io`).

- Universal files: datasets 151 and 164 (header, units), 15 (nodes), 55 (normal modes) and 58
  (functions: an FRF and a time response) written by :func:`aerovib.io.uff.write_uff` and read
  back by :func:`~aerovib.io.uff.read_uff`: the largest difference is zero, the values chosen
  with the six significant digits that datasets 15 and 55 print (format E13.5), dataset 58
  written as binary doubles; and a file in millimetres (dataset 164, written through pyuff)
  read in metres.
- The course's instruments (Rao, *Mechanical Vibrations*, section 10.3) and its log decrement
  (section 2.6) as test records: CSV files with the units in their headers (``Time [ms]``,
  ``Base displacement [mm]``, ``Base acceleration [g]``, ``Displacement [mm]``) or a UFF 58
  time response, read by aerovib, identified (the H1 estimator, the decay fit), against the
  closed form. The records are the closed-form steady-state or free response sampled at
  17 digits, so the cases check the reading (units, the lone ``g`` as 9.80665 m/s^2) and the
  identification, exact to round-off: the instrument records hold whole periods in one
  rectangular-window segment (no leakage), the decay is fitted by least squares.
"""

from __future__ import annotations

import math
import tempfile
from functools import cache
from pathlib import Path
from typing import Any

import numpy as np

from .case import CLOSED_FORM, Case
from .models import example_system
from .sources import RAO

__all__ = ["CASES"]

_M, _K, _ZETA = 10.0, 4000.0, 0.1  # Rao section 2.6: the sdof of the sdof-log-decrement case
_G = 9.80665  # m/s^2, the standard gravity a lone ``g`` stands for (aerovib.io.measurements)

_ROUND_TRIP = (
    "a round trip through pyuff: datasets 15 and 55 print six significant digits (E13.5), "
    "which the values have, dataset 58 binary doubles; the reader returns what was written"
)


def _uff_functions() -> list[Any]:
    """An accelerance FRF (the sdof of Rao's section 2.6 example, 0-50 Hz by 0.5 Hz) and a
    time response (its first second of free decay, :func:`_decay_record`): arbitrary
    doubles, as measured data are."""
    from ..io.uff import UffFunction

    wn = math.sqrt(_K / _M)
    w = 2 * np.pi * np.arange(0, 50.5, 0.5)
    frf = -(w**2) / (_K - _M * w**2 + 2j * _ZETA * wn * _M * w)
    t, x = (a[:1000] for a in _decay_record())
    return [
        UffFunction(w, frf, 4, (2, 3), (1, 3), "accelerance", "H21"),
        UffFunction(t, x, 1, (2, 3), (0, 0), None, "free decay"),
    ]


_NODES = (np.array([1, 2, 5]), np.array([[0, 0, 0], [0.25, 0.5, 0], [1.25, -0.375, 0.125]]))


def _uff_modes() -> Any:
    from ..io.uff import UffModes

    first = [0.0, 0.123456, -1.5, 0.5, 0.25, 7.5e-3, 1.0, -0.25, 0.987654]
    second = [1.0, -0.654321, 0.0, 2.5, -1.25e-4, 0.333333, 0.5, 1.5, -1.0]
    return UffModes(
        frequencies_hz=np.array([10.5, 22.25]),
        shapes=np.column_stack([first, second]),
        dofs=np.column_stack([np.repeat(_NODES[0], 3), np.tile([1, 2, 3], 3)]),
        modal_masses=np.array([1.0, 2.5]),
        damping_ratios=np.array([0.0125, 0.02]),
    )


@cache
def _uff_round_trip() -> Any:
    """The file aerovib writes (title, nodes, modes, two functions) read back by aerovib."""
    from ..io.uff import read_uff, write_uff

    with tempfile.TemporaryDirectory() as folder:
        path = write_uff(Path(folder) / "test.uff", node_ids=_NODES[0],
                         node_coordinates=_NODES[1], modes=_uff_modes(),
                         functions=_uff_functions(), title="aerovib round trip")  # fmt: skip
        back = read_uff(path)
    if back.title != "aerovib round trip" or (back.length_factor, back.force_factor) != (1, 1):
        raise ValueError(f"datasets 151/164 came back as {back.title!r}, {back.units!r}")
    return back


def _largest_difference(pairs: list[tuple[Any, Any]]) -> float:
    """max |read - written| / max |written| over the arrays (0: the same to the bit)."""
    worst = 0.0
    for read, written in pairs:
        read, written = np.asarray(read), np.asarray(written)
        if read.shape != written.shape:
            raise ValueError(f"shape {read.shape} read back, {written.shape} written")
        scale = max(float(np.abs(written).max()), 1e-300)
        worst = max(worst, float(np.abs(read - written).max()) / scale)
    return worst


def _nodes_difference() -> float:
    back = _uff_round_trip()
    return _largest_difference([(back.node_ids, _NODES[0]), (back.node_coordinates, _NODES[1])])


def _modes_difference() -> float:
    read, modes = _uff_round_trip().modes, _uff_modes()
    return _largest_difference(
        [(getattr(read, f), getattr(modes, f)) for f in
         ("frequencies_hz", "shapes", "dofs", "modal_masses", "damping_ratios")]
    )  # fmt: skip


def _function_difference(index: int) -> float:
    read, written = _uff_round_trip().functions[index], _uff_functions()[index]
    if (read.function_type, read.response, read.reference, read.kind) != (
        written.function_type, written.response, written.reference, written.kind,
    ):  # fmt: skip
        raise ValueError(f"dataset 58 {index}: its labels came back as {read}")
    return _largest_difference(
        [(read.abscissa, written.abscissa), (read.ordinate, written.ordinate)]
    )


def _millimetres() -> float:
    """The x of node 1 of a file in mm and N (dataset 164, length factor 1000 per m), in m."""
    import pyuff

    from ..io.uff import read_uff

    sets = [
        pyuff.prepare_164(units_code=9, units_description="mm N", temp_mode=1, length=1000.0,
                          force=1.0, temp=1.0, temp_offset=273.15),
        pyuff.prepare_15(node_nums=[1], def_cs=[0], disp_cs=[0], color=[1], x=[250.0],
                         y=[0.0], z=[10.0]),
    ]  # fmt: skip
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "mm.uff"
        pyuff.UFF(str(path)).write_sets(sets, mode="add")
        return float(read_uff(path).node_coordinates[0, 0])


# -- the instruments, as test records --------------------------------------------------------


def _write_csv(path: Path, headers: list[str], columns: list[np.ndarray]) -> Path:
    np.savetxt(path, np.column_stack(columns), fmt="%.17g", delimiter=",",
               header=",".join(headers), comments="")  # fmt: skip
    return path


def _ratio(r: float, zeta: float) -> complex:
    """1 / (1 - r^2 + 2 i zeta r): the displacement response of the sdof per static one."""
    return 1 / (1 - r * r + 2j * zeta * r)


def _record_h1(example: str, omega: float, base: str, unit: float) -> tuple[complex, float]:
    """H1 of the relative displacement (mm) over the base motion ``base`` (its header names
    the unit, ``unit`` SI units per file unit) at omega [rad/s], from a CSV record of
    ``examples/NAME.toml``'s instrument in steady state: 64 periods, 32 samples a period;
    and the instrument's natural frequency [rad/s]."""
    from ..io.measurements import read_time_histories
    from ..measured.estimation import estimate_frf

    system = example_system(example)
    wn, zeta = system.properties().natural_frequency_rad_s, system.damping_ratio
    r = omega / wn
    periods, per_period = 64, 32
    n = periods * per_period
    t = np.arange(n) * (2 * np.pi / omega) / per_period
    amplitude = 1.0  # in the file's unit of the base motion
    motion = amplitude * np.cos(omega * t)
    # the seismic mass's motion z relative to the base, m z'' + c z' + k z = -m y'': for a
    # base displacement y = Re(Y e^(iwt)), z = r^2 H Y (the vibrometer); for a base
    # acceleration a, z = -H a / wn^2 (the accelerometer), H = _ratio(r, zeta); in mm
    if base.startswith("Base displacement"):
        z = (r * r * _ratio(r, zeta) * amplitude * unit * np.exp(1j * omega * t)).real / 1e-3
    else:
        z = (-_ratio(r, zeta) * amplitude * unit / wn**2 * np.exp(1j * omega * t)).real / 1e-3
    with tempfile.TemporaryDirectory() as folder:
        path = _write_csv(Path(folder) / "record.csv",
                          ["Time [ms]", base, "Relative displacement [mm]"],
                          [t * 1e3, motion, z])  # fmt: skip
        record = read_time_histories(path)
    channels = list(record.channels.values())
    estimate = estimate_frf(channels[0].values, channels[1].values, record.sample_rate_hz,
                            segment_samples=n, overlap=0.0, window="boxcar")  # fmt: skip
    line = int(np.argmin(np.abs(estimate.frequency_hz - omega / (2 * np.pi))))
    return complex(estimate.values[0, line]), wn


@cache
def _vibrometer() -> complex:
    """Z / Y of the vibrometer of examples/vibrometer.toml at 40 rad/s (Rao's example)."""
    return _record_h1("vibrometer", 40.0, "Base displacement [mm]", 1e-3)[0]


@cache
def _accelerometer() -> complex:
    """wn^2 Z / A of the accelerometer of examples/accelerometer_design.toml at 1 kHz, the
    base acceleration written in g."""
    h, wn = _record_h1("accelerometer_design", 2 * np.pi * 1000, "Base acceleration [g]", _G)
    return wn**2 * h


def _vibrometer_closed_form() -> complex:
    """Rao eq. (10.3): Z / Y = r^2 / (1 - r^2 + 2 i zeta r), w_n = 4 rad/s, zeta = 0.2, r = 10."""
    return 100 * _ratio(10.0, 0.2)


def _accelerometer_closed_form() -> complex:
    """Rao eq. (10.8): -w_n^2 Z / A = 1 / (1 - r^2 + 2 i zeta r) at 1 kHz for the design of
    examples/accelerometer_design.toml (its w_n and zeta)."""
    system = example_system("accelerometer_design")
    wn = system.properties().natural_frequency_rad_s
    return _ratio(2 * math.pi * 1000 / wn, system.damping_ratio)


def _lag_deg(h: complex) -> float:
    """The phase lag of a response, 0 to 360 degrees."""
    return math.degrees(-math.atan2(h.imag, h.real)) % 360


# -- the log decrement, as test records ------------------------------------------------------


def _decay_record() -> tuple[np.ndarray, np.ndarray]:
    """x(t) = e^(-zeta wn t) cos(wd t) [m], 0-1.5 s at 1 kHz (about 5 cycles)."""
    wn = math.sqrt(_K / _M)
    t = np.arange(1500) / 1000.0
    return t, np.exp(-_ZETA * wn * t) * np.cos(wn * math.sqrt(1 - _ZETA**2) * t)


@cache
def _decay_from_csv() -> Any:
    """``aerovib identify decay``'s reader and fit on ``Time [ms], Displacement [mm]``."""
    from ..sdof.identify import fit_file

    t, x = _decay_record()
    with tempfile.TemporaryDirectory() as folder:
        path = _write_csv(Path(folder) / "decay.csv", ["Time [ms]", "Displacement [mm]"],
                          [t * 1e3, x * 1e3])  # fmt: skip
        return fit_file(path, "decay", mass=_M)


@cache
def _decay_of_acceleration() -> tuple[Any, Any]:
    """The decay fit on the acceleration of the same motion, in g, read from a CSV
    (``Time [s], Acceleration [g]``) and from a UFF 58 time response: an acceleration of a
    free damped oscillation decays as its displacement does (the same sigma and wd)."""
    from ..io.measurements import read_time_histories
    from ..io.uff import UffFunction, read_uff, write_uff
    from ..sdof.decay_fit import decay

    wn = math.sqrt(_K / _M)
    t, _ = _decay_record()
    s = complex(-_ZETA * wn, wn * math.sqrt(1 - _ZETA**2))
    a = (s * s * np.exp(s * t)).real  # d2/dt2 of Re(e^(st)) = x
    with tempfile.TemporaryDirectory() as folder:
        csv = _write_csv(Path(folder) / "a.csv", ["Time [s]", "Acceleration [g]"],
                         [t, a / _G])  # fmt: skip
        record = read_time_histories(csv)
        uff = write_uff(
            Path(folder) / "a.uff", functions=[UffFunction(t, a, 1, (1, 3), (0, 0), None, "decay")]
        )
        function = read_uff(uff).functions[0]
    channel = record.channels["acceleration"].values
    return decay(record.time, channel), decay(function.abscissa, function.ordinate)


def _log_decrement() -> float:
    """Rao eq. (2.85): delta = 2 pi zeta / sqrt(1 - zeta^2)."""
    return 2 * math.pi * _ZETA / math.sqrt(1 - _ZETA**2)


def _round_trip(id: str, problem: str, compute: Any, source: str = _ROUND_TRIP) -> Case:
    """A round-trip row: what aerovib writes, read back by aerovib, differs by nothing."""
    return Case(id=id, area="measured data files", problem=problem, source=source,
                reference=0.0, compute=compute, tolerance=CLOSED_FORM, value="exact",
                method="aerovib.io.uff (pyuff) write and read")  # fmt: skip


CASES = [
    _round_trip(
        "uff-round-trip-nodes",
        "UFF datasets 151, 164 and 15 written by aerovib (title, SI, three nodes) and read "
        "back: the largest difference of the node ids and coordinates, relative",
        _nodes_difference,
        _ROUND_TRIP + "; datasets 151 and 164 return the title and SI",
    ),
    _round_trip(
        "uff-round-trip-modes",
        "UFF dataset 55, two normal modes at three nodes (frequencies, shapes, DOFs, modal "
        "masses, damping ratios) written by aerovib and read back: the largest difference, "
        "relative",
        _modes_difference,
    ),
    _round_trip(
        "uff-round-trip-frf",
        "UFF dataset 58, an accelerance FRF (0-50 Hz by 0.5 Hz, 101 complex values) written "
        "by aerovib and read back: the largest difference of its frequencies and values, "
        "relative; its kind and DOFs the same",
        lambda: _function_difference(0),
    ),
    _round_trip(
        "uff-round-trip-time",
        "UFF dataset 58, a time response (1000 samples at 1 kHz) written by aerovib and read "
        "back: the largest difference of its times and values, relative",
        lambda: _function_difference(1),
    ),
    Case(
        id="uff-dataset-164-mm",
        area="measured data files",
        problem="a universal file in mm and N (dataset 164: 1000 length units per m) with a "
        "node at x = 250 mm, read by aerovib: x in SI",
        source="UFF dataset 164 (SDRL's definition: the length factor converts the file's "
        "units to m): 0.25 m",
        reference=0.25,
        compute=_millimetres,
        tolerance=CLOSED_FORM,
        unit="m",
        value="exact",
        method="aerovib.io.uff (pyuff) read, dataset 164 applied",
    ),
    Case(
        id="instrument-vibrometer-record-ratio",
        area="measured data files",
        problem="the vibrometer of examples/vibrometer.toml (w_n = 4 rad/s, zeta = 0.2) at "
        "40 rad/s, recorded as CSV (Time [ms], Base displacement [mm], Relative displacement "
        "[mm]): |Z / Y| by the H1 estimator",
        source=f"{RAO}, section 10.3, eq. (10.3): r^2 / sqrt((1 - r^2)^2 + (2 zeta r)^2)",
        reference=abs(_vibrometer_closed_form()),
        compute=lambda: abs(_vibrometer()),
        tolerance=1e-8,
        value="exact",
        method="aerovib.io CSV reader, H1 (one rectangular segment of 64 periods)",
    ),
    Case(
        id="instrument-vibrometer-record-phase",
        area="measured data files",
        problem="the same record: the phase lag of Z behind Y",
        source=f"{RAO}, section 10.3, eq. (10.4): atan(2 zeta r / (1 - r^2)), past 90 deg for "
        "r > 1",
        reference=_lag_deg(_vibrometer_closed_form()),
        compute=lambda: _lag_deg(_vibrometer()),
        tolerance=1e-8,
        unit="deg",
        value="exact",
        method="aerovib.io CSV reader, H1 (one rectangular segment of 64 periods)",
    ),
    Case(
        id="instrument-accelerometer-record-ratio",
        area="measured data files",
        problem="the accelerometer of examples/accelerometer_design.toml (f_n = 1714 Hz, "
        "zeta = 0.6556) at 1 kHz, recorded as CSV (Time [ms], Base acceleration [g], "
        "Relative displacement [mm]): w_n^2 |Z / A| by the H1 estimator",
        source=f"{RAO}, section 10.3, eq. (10.8): 1 / sqrt((1 - r^2)^2 + (2 zeta r)^2), "
        "which the design within 1 % makes 0.99 at its band edge; g = 9.80665 m/s^2",
        reference=0.99,
        compute=lambda: abs(_accelerometer()),
        tolerance=1e-8,
        value="exact",
        method="aerovib.io CSV reader (g as 9.80665 m/s^2), H1",
    ),
    Case(
        id="instrument-accelerometer-record-phase",
        area="measured data files",
        problem="the same record: the phase lag of -Z behind A",
        source=f"{RAO}, section 10.3: atan(2 zeta r / (1 - r^2))",
        reference=_lag_deg(_accelerometer_closed_form()),
        compute=lambda: _lag_deg(-_accelerometer()),
        tolerance=1e-8,
        unit="deg",
        value="exact",
        method="aerovib.io CSV reader (g as 9.80665 m/s^2), H1",
    ),
    Case(
        id="decay-record-csv-log-decrement",
        area="measured data files",
        problem="the free decay of the sdof of sdof-log-decrement (m = 10 kg, k = 4 kN/m, "
        "zeta = 0.1) recorded as CSV (Time [ms], Displacement [mm]), identified as "
        "`aerovib identify decay` does: the logarithmic decrement of the fit",
        source=f"{RAO}, section 2.6, eq. (2.85): 2 pi zeta / sqrt(1 - zeta^2)",
        reference=_log_decrement(),
        compute=lambda: _decay_from_csv().log_decrement,
        tolerance=1e-6,
        value="exact",
        method="aerovib.io CSV reader, the decay fit (least-squares damped cosine)",
    ),
    Case(
        id="decay-record-csv-stiffness",
        area="measured data files",
        problem="the same record with the known mass: the stiffness k = m w_n^2",
        source=f"{RAO}, section 2.6 (the record's k)",
        reference=_K,
        compute=lambda: _decay_from_csv().stiffness,
        tolerance=1e-6,
        unit="N/m",
        value="exact",
        method="aerovib.io CSV reader, the decay fit (least-squares damped cosine)",
    ),
    Case(
        id="decay-record-g-damping",
        area="measured data files",
        problem="the same motion's acceleration recorded as CSV (Time [s], Acceleration [g]): "
        "the damping ratio of the decay fit",
        source=f"{RAO}, section 2.6: an acceleration of the free response decays with the "
        "same zeta (x'' = Re(s^2 e^(st)))",
        reference=_ZETA,
        compute=lambda: _decay_of_acceleration()[0].damping_ratio,
        tolerance=1e-6,
        value="exact",
        method="aerovib.io CSV reader (g), the decay fit",
    ),
    Case(
        id="decay-record-uff-damping",
        area="measured data files",
        problem="the same acceleration as a UFF 58 time response written and read by aerovib: "
        "the damping ratio of the decay fit",
        source=f"{RAO}, section 2.6",
        reference=_ZETA,
        compute=lambda: _decay_of_acceleration()[1].damping_ratio,
        tolerance=1e-6,
        value="exact",
        method="aerovib.io.uff reader, the decay fit",
    ),
]
