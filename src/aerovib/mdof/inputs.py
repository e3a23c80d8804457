"""The input tables of an mdof system: springs, dampers, a uniform chain, Rayleigh and modal
damping, and matrices given as rows, files or arrays (validated to SI, as the model file
gives them)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Any, Literal

import numpy as np
import scipy.sparse as sp
from pydantic import (
    BeforeValidator,
    Field,
    PlainValidator,
    TypeAdapter,
    ValidationError,
    ValidationInfo,
    WithJsonSchema,
)
from pydantic.dataclasses import dataclass as pydantic_dataclass

from ..budget import require_memory
from ..elements import ElementSpec, evaluate
from ..errors import ModelError, Problem
from ..io.matrices import read_matrix
from ..schema import CONFIG, DataFile, fail, problems_from
from ..units import parse_quantity, quantity, shown

__all__ = ["Chain", "Damper", "Damping", "Rayleigh", "RayleighDamping", "Spring"]


def _element(quantity_name: str) -> Any:
    """A value or element form of either dimension (translational or rotational DOFs)."""

    def validate(v: Any) -> float:
        try:
            number, _ = evaluate(v, quantity_name)
        except ModelError as error:
            first, *others = error.problems
            raise fail("; ".join([first.message, *map(str, others)]), key=first.key) from None
        return number

    schema = {"type": ["number", "string", "object"], "x-element": quantity_name}
    return Annotated[
        float, BeforeValidator(validate), WithJsonSchema(schema), ElementSpec(quantity_name)
    ]


def _between(v: Any) -> tuple[int | str, int | str]:
    rule = "must be two DOF indices (integers from 0) or 'ground'"
    if not isinstance(v, list | tuple) or len(v) != 2:
        raise fail(f"{rule} (got {v!r})")
    ends = []
    for end in v:
        if end == "ground":
            ends.append("ground")
        elif isinstance(end, int | np.integer) and not isinstance(end, bool) and end >= 0:
            ends.append(int(end))
        else:
            raise fail(f"{rule} (got {v!r})")
    if ends[0] == ends[1]:
        raise fail(f"must join two different DOFs (got {v!r})")
    return ends[0], ends[1]


Between = Annotated[Any, PlainValidator(_between), WithJsonSchema({"type": "array"})]


@pydantic_dataclass(frozen=True, kw_only=True, config=CONFIG)
class Spring:
    """A spring between two DOFs (or a DOF and ``"ground"``).

    Parameters
    ----------
    between : [int or "ground", int or "ground"]
        The DOF indices (from 0) it joins.
    stiffness : float or str or table [N/m or N m/rad]
        A value or an element form (``series``, ``cantilever``, ``torsion_shaft``, ...).
    """

    between: Between
    stiffness: _element("stiffness")


@pydantic_dataclass(frozen=True, kw_only=True, config=CONFIG)
class Damper:
    """A viscous damper between two DOFs (or a DOF and ``"ground"``).

    Parameters
    ----------
    between : [int or "ground", int or "ground"]
        The DOF indices (from 0) it joins.
    damping : float or str or table [N s/m or N m s/rad]
        A value or an element form (``series``, ``parallel``).
    """

    between: Between
    damping: _element("damping")


@pydantic_dataclass(frozen=True, kw_only=True, config=CONFIG)
class Chain:
    """A uniform chain of ``count`` equal masses joined by equal springs (and dampers).

    Parameters
    ----------
    count : int
        Number of masses (DOFs).
    mass : float or str or table [kg or kg m^2]
        Each mass (or inertia, for a torsional chain).
    stiffness : float or str or table [N/m or N m/rad]
        Each spring.
    damping : float or str or table [N s/m or N m s/rad], optional
        A damper beside each spring: C = (c/k) K, Rayleigh damping with beta = c/k.
    ends : {"fixed-free", "fixed-fixed", "free-free"}
        ``fixed-free``: a spring from ground to mass 0, none after the last (count springs);
        ``fixed-fixed``: springs to ground at both ends (count + 1); ``free-free``: none
        (count - 1 springs, one rigid-body mode).
    """

    count: Annotated[int, Field(ge=1)]
    mass: _element("mass")
    stiffness: _element("stiffness")
    damping: _element("damping") | None = None
    ends: Literal["fixed-free", "fixed-fixed", "free-free"] = "fixed-free"

    def __post_init__(self) -> None:
        if self.ends == "free-free" and self.count < 2:
            raise ModelError([Problem("count", "must be at least 2 for a free-free chain")])
        # sparse M, K (and C) with their assembly: 172 bytes a DOF measured, int64 indices more
        require_memory(250 * self.count, f"a chain of {self.count:,} masses", "count")


@pydantic_dataclass(frozen=True, kw_only=True, config=CONFIG)
class Rayleigh:
    """Rayleigh damping C = alpha M + beta K, given or fitted to two damping ratios.

    Parameters
    ----------
    alpha : float [1/s], optional
        Mass-proportional coefficient.
    beta : float or str [s], optional
        Stiffness-proportional coefficient.
    ratios : [float, float], optional
        Instead of alpha and beta: the damping ratios wanted at ``frequencies``.
    frequencies : [float or str, float or str] [rad/s], optional
        The two frequencies of ``ratios`` (``"2 Hz"`` is cycles per second).
    """

    alpha: float | None = None
    beta: quantity("time") | None = None
    ratios: list[quantity("dimensionless", "nonnegative")] | None = None
    frequencies: list[quantity("frequency", "positive")] | None = None

    def __post_init__(self) -> None:
        direct = self.alpha is not None or self.beta is not None
        fitted = self.ratios is not None or self.frequencies is not None
        problems = []
        if direct and fitted:
            problems.append(Problem("ratios", "give alpha and beta, or ratios and frequencies"))
        elif not direct and not fitted:
            problems.append(Problem("", "give alpha and beta, or ratios and frequencies"))
        elif fitted:
            for name in ("ratios", "frequencies"):
                given = getattr(self, name)
                if given is None:
                    problems.append(Problem(name, "is required with " + _other(name)))
                elif len(given) != 2:
                    problems.append(Problem(name, f"must be two values (got {len(given)})"))
            if not problems and self.frequencies[0] == self.frequencies[1]:
                problems.append(Problem("frequencies", "must be two different frequencies"))
        if problems:
            raise ModelError(problems)

    def coefficients(self) -> RayleighDamping:
        """alpha and beta, fitted when ratios and frequencies were given."""
        if self.ratios is not None:
            return RayleighDamping.fit(self.ratios, self.frequencies)
        return RayleighDamping(self.alpha or 0.0, self.beta or 0.0)


def _other(name: str) -> str:
    return "frequencies" if name == "ratios" else "ratios"


@pydantic_dataclass(frozen=True, kw_only=True, config=CONFIG)
class Damping:
    """Proportional damping: ``rayleigh = {...}`` or ``modal = [zeta_1, ...]``.

    Parameters
    ----------
    rayleigh : table, optional
        ``{alpha, beta}`` or ``{ratios = [z1, z2], frequencies = [w1, w2]}``.
    modal : list of float, optional
        Damping ratios of the lowest modes, in order; higher modes are undamped.
    """

    rayleigh: Rayleigh | None = None
    modal: list[quantity("dimensionless", "nonnegative")] | None = None

    def __post_init__(self) -> None:
        if (self.rayleigh is None) == (self.modal is None):
            raise ModelError([Problem("", "give exactly one of rayleigh or modal")])
        if self.modal is not None and not self.modal:
            raise ModelError([Problem("modal", "needs at least one damping ratio")])


@dataclass(frozen=True)
class RayleighDamping:
    """C = alpha M + beta K, with modal damping ratio zeta(w) = alpha / (2 w) + beta w / 2.

    Chopra, *Dynamics of Structures*, 4th ed., section 11.4.1, eq. 11.4.3; Clough & Penzien,
    *Dynamics of Structures*, 2nd ed., section 12.3.

    Examples
    --------
    >>> r = RayleighDamping.fit([0.05, 0.05], ["1 Hz", "10 Hz"])
    >>> [round(float(z), 12) for z in r.damping_ratio(2 * np.pi * np.array([1.0, 10.0]))]
    [0.05, 0.05]
    """

    alpha: float
    beta: float

    @classmethod
    def fit(cls, ratios: Sequence[Any], frequencies: Sequence[Any]) -> RayleighDamping:
        """alpha and beta giving damping ratios z_1, z_2 at w_1, w_2.

        alpha = 2 w1 w2 (z1 w2 - z2 w1) / (w2^2 - w1^2),
        beta = 2 (z2 w2 - z1 w1) / (w2^2 - w1^2) (Chopra, eq. 11.4.9, solved).

        Parameters
        ----------
        ratios : two floats
            zeta_1, zeta_2.
        frequencies : two floats or str [rad/s]
            omega_1, omega_2, different.
        """
        from ..units import to_si

        z1, z2 = (to_si(z, "dimensionless", key="ratios") for z in ratios)
        w1, w2 = (to_si(w, "frequency", key="frequencies", rule="positive") for w in frequencies)
        if w1 == w2:
            raise ModelError([Problem("frequencies", "must be two different frequencies")])
        d = w2 * w2 - w1 * w1
        return cls(alpha=2 * w1 * w2 * (z1 * w2 - z2 * w1) / d, beta=2 * (z2 * w2 - z1 * w1) / d)

    def damping_ratio(self, frequency_rad_s: Any) -> np.ndarray:
        """zeta(w) = alpha / (2 w) + beta w / 2 (infinite at w = 0 when alpha > 0)."""
        w = np.asarray(frequency_rad_s, dtype=float)
        with np.errstate(divide="ignore"):
            return np.where(
                w > 0,
                self.alpha / (2 * np.where(w > 0, w, 1)) + self.beta * w / 2,
                np.inf if self.alpha else self.beta * w / 2,
            )

    def matrix(self, mass: Any, stiffness: Any) -> Any:
        """alpha M + beta K (dense or sparse like the inputs)."""
        return self.alpha * mass + self.beta * stiffness


class Matrix:
    """A matrix input: a list of rows (numbers or ``"value unit"``), ``{ file = "M.mtx" }``,
    a numpy array or a scipy.sparse matrix (the name shown in the model-file reference)."""


_ENTRY_UNITS = {
    "mass_matrix": ("kg", "kg*m", "kg*m^2"),
    "stiffness_matrix": ("N/m", "N", "N*m"),
    "damping_matrix": ("N*s/m", "N*s", "N*m*s"),
}


def _entry(x: Any, units: Sequence[str]) -> float:
    if isinstance(x, bool) or x is None:
        raise ValueError(f"an entry must be a number (got {x!r})")
    if isinstance(x, int | float | np.number):
        return float(x)
    if isinstance(x, str):
        try:
            magnitude, unit = parse_quantity(x)  # aerovib's grammar: nothing is evaluated
        except ModelError as error:
            why = error.problems[0].message
            if why.startswith("must be a number"):
                why = f"must be a number or 'value unit' (got {shown(x)})"
            joiner = " " if why.startswith(("must", "is ")) else ": "
            raise ValueError(f"an entry{joiner}{why}") from None
        if unit is None:
            return magnitude
        for name in units:
            _, target = parse_quantity(f"1 {name}")
            if unit.dimensionality == target.dimensionality:
                try:
                    return float((magnitude * unit).to(target).magnitude)
                except (OverflowError, TypeError, ValueError):  # pint's errors are these
                    text = f"an entry cannot be converted to {name} (got {shown(x)})"
                    raise ValueError(text) from None
        raise ValueError(f"an entry must be in {', '.join(units)} (got {shown(x)})")
    raise ValueError(f"an entry must be a number (got {shown(x)})")


_DATA_FILE = TypeAdapter(DataFile)


def _data_file(path: Any, info: ValidationInfo) -> Path:
    """A file path resolved like every data file of a model (relative to the model file)."""
    try:
        return _DATA_FILE.validate_python(path, context=info.context)
    except ValidationError as error:
        raise ValueError(problems_from(error)[0].message) from None


def _as_matrix(v: Any, units: Sequence[str]) -> Any:
    """A float ndarray (or CSR matrix) from rows of entries, an array or a sparse matrix."""
    if sp.issparse(v) or isinstance(v, np.ndarray):
        if v.ndim != 2:
            raise ValueError(f"must be a matrix (got {v.ndim} dimensions)")
        if v.dtype.kind not in "biuf":
            raise ValueError(f"must hold real numbers (got {v.dtype})")
        return sp.csr_matrix(v, dtype=float) if sp.issparse(v) else np.array(v, dtype=float)
    if not isinstance(v, list | tuple):
        raise ValueError(
            "must be a list of rows, { file = 'M.mtx' }, a numpy array or a scipy.sparse matrix"
        )
    if not v or not all(isinstance(row, list | tuple) for row in v):
        raise ValueError("must be a matrix: a list of rows")
    if len({len(row) for row in v}) != 1:
        raise ValueError("must be a matrix: its rows have different lengths")
    return np.array([[_entry(x, units) for x in row] for row in v], dtype=float)


def _matrix_type(name: str) -> Any:
    units = _ENTRY_UNITS[name]

    def validate(v: Any, info: ValidationInfo) -> Any:
        try:
            if isinstance(v, Mapping):
                if set(v) != {"file"}:
                    raise ValueError(f"a matrix table has one key, file (got {sorted(v)})")
                return _as_matrix(read_matrix(_data_file(v["file"], info)), units)
            return _as_matrix(v, units)
        except ValueError as error:
            raise fail(str(error)) from None
        except OSError as error:
            raise fail(f"cannot be read ({error})") from None

    schema = {"type": ["array", "object"], "x-matrix": name}
    return Annotated[Matrix, PlainValidator(validate), WithJsonSchema(schema)]
