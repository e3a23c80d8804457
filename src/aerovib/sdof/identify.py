r"""Identification of an sdof system from measured data: a free decay or a receptance FRF.

The fits are :mod:`aerovib.sdof.decay_fit` (:func:`decay`: the logarithmic decrement and a
least-squares damped cosine) and :mod:`aerovib.sdof.frf_fit` (:func:`frf`: half-power points
and a least-squares receptance); their names stay importable from here.

Data files are CSV with a header row, read by :func:`aerovib.io.tables.read_csv` (also
``aerovib.sdof.identify.read_csv``); the model-file analysis is
:func:`identification` (``kind = "identify"``).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import replace
from pathlib import Path
from typing import Annotated, Any, Literal

from pydantic import Field

from ..errors import ModelError, Problem
from ..io.tables import describe_header, read_columns, read_csv
from ..schema import DataFile, analysis
from .decay_fit import DecayFit, Identification, decay
from .frf_fit import FrfFit, frf
from .system import SDOF

__all__ = [
    "DecayFit",
    "FrfFit",
    "Identification",
    "decay",
    "fit_file",
    "frf",
    "identification",
    "read_csv",
]

# -- data files -------------------------------------------------------------------------------

TITLES = {"decay": "free decay", "frf": "receptance FRF"}
COLUMNS = {
    "decay": "a decay record needs columns time, displacement",
    "frf": "an FRF needs columns frequency_hz or frequency_rad_s, magnitude, optional phase",
}


def _columns(names: list[str], type: str) -> dict[str, str]:
    """The columns to read, by the argument of :func:`decay` or :func:`frf` they give."""
    found = describe_header(names)

    def missing(what: str) -> ModelError:
        return ModelError(f"missing column {what} (the header row has {found}; {COLUMNS[type]})")

    if type == "decay":
        for name in ("time", "displacement"):
            if name not in names:
                raise missing(repr(name))
        return {"time": "time", "displacement": "displacement"}
    units = [u for u in ("hz", "rad_s") if f"frequency_{u}" in names]
    if not units:
        raise missing("'frequency_hz' or 'frequency_rad_s'")
    if len(units) == 2:
        raise ModelError("has both frequency_hz and frequency_rad_s: give one")
    if "magnitude" not in names:
        raise missing("'magnitude'")
    picked = {"frequency": f"frequency_{units[0]}", "magnitude": "magnitude"}
    return picked | ({"phase": "phase"} if "phase" in names else {})


def fit_file(
    path: str | Path,
    type: Literal["decay", "frf"],
    *,
    mass: float | None = None,
    cycles: int | None = None,
) -> DecayFit | FrfFit:
    """Identify from a CSV file: :func:`decay` or :func:`frf` on its columns.

    Errors name the file: ``decay.csv: time: must increase from sample to sample (...)``.
    """
    try:
        picked: dict[str, str] = {}

        def pick(names: list[str]) -> list[str]:
            picked.update(_columns(names, type))
            return list(picked.values())

        _, values = read_columns(path, pick)
        args = {arg: values[name] for arg, name in picked.items()}
        if type == "decay":
            return decay(**args, mass=mass, cycles=cycles)
        return frf(**args, frequency_unit=picked["frequency"].removeprefix("frequency_"))
    except ModelError as error:
        raise error.within(file=str(path)) from None


def _identification_problems(system: SDOF, settings: Mapping[str, Any]) -> list[Problem]:
    """``cycles`` only with a decay."""
    if settings["cycles"] is not None and settings["type"] != "decay":
        return [Problem("cycles", "is used with type = 'decay' only")]
    return []


@analysis(check=_identification_problems)
def identification(
    system: SDOF,
    *,
    data: DataFile,
    type: Literal["decay", "frf"],
    cycles: Annotated[int, Field(ge=1)] | None = None,
) -> Identification:
    """Natural frequency and damping identified from measured data (a CSV file).

    The system's mass (or inertia) is taken as known: a decay then also gives
    k = m omega_n^2 and c = 2 zeta m omega_n. The system's stiffness and damping are not
    used (nominal values will do). A receptance gives k, m and c itself.

    Parameters
    ----------
    system : SDOF
    data : str
        CSV file with a header row, relative to the model file: columns ``time`` [s] and
        ``displacement`` [m] for a decay; ``frequency_hz`` or ``frequency_rad_s``,
        ``magnitude`` [m/N] and optional ``phase`` [rad] for a receptance FRF.
    type : {"decay", "frf"}
        ``decay``: log decrement and a fit of a damped cosine (Rao section 2.6); ``frf``:
        half-power points and a fit of the sdof receptance (Rao section 3.4).
    cycles : int, optional
        Cycles used for the logarithmic decrement (decay; default: all clear of the noise).

    Returns
    -------
    Identification
        :class:`DecayFit` or :class:`FrfFit`.
    """
    try:
        result = fit_file(data, type, mass=system.m, cycles=cycles)
    except ModelError as error:
        raise ModelError(
            [
                p if p.key == "cycles" else Problem("data", f"{Path(data).name}: {p}")
                for p in error.problems
            ]
        ) from None
    if type == "decay":
        result = replace(result, coordinate=system.coordinate)
    return result
