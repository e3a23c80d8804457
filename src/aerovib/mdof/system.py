r"""The multi-degree-of-freedom system: M x'' + C x' + K x = f(t).

::

            x_0 -->         x_1 -->              a graph, not only a chain: springs and
    k_0   +-----+   k_1   +-----+                dampers join any two DOFs, or a DOF and
  /\/\/\--| m_0 |--/\/\/\-| m_1 |-- ...          "ground"; DOFs may be translations or
  --[==---|     |--[==----|     |                rotations (then kg m^2, N m/rad, N m s/rad)
    c_0   +-----+   c_1   +-----+

A spring k between DOFs i and j adds k to K_ii and K_jj and -k to K_ij and K_ji; to ground it
adds k to K_ii only (Rao, *Mechanical Vibrations*, 6th ed., section 6.3, influence
coefficients; the same for dampers and C).

The API (stable; the response analyses build on it):

* :class:`MDOF` (model-file kind ``mdof``). Its fields are the inputs, kept as given (so
  ``dataclasses.replace(system, masses=[2, 2])`` builds the changed system); the assembled
  matrices, whatever the input form, are ``M``, ``K`` and ``C`` (as python-control's
  ``StateSpace.A``): dense ndarrays for small models, ``scipy.sparse`` CSR matrices for
  chains, sparse and big (more than :data:`DENSE_LIMIT` DOFs) models; ``C`` is None when
  undamped (for modal damping on a sparse model it is a low-rank
  :class:`scipy.sparse.linalg.LinearOperator`, built from the modes on first use). Also
  ``dof``, ``is_sparse``,
  ``damping_kind`` (``"none" | "proportional" | "rayleigh" | "modal" | "general"``),
  ``rayleigh`` (a :class:`RayleighDamping` when C = alpha M + beta K), ``modal_damping``
  (the given ratios), ``static_coupling``, ``dynamic_coupling``, ``pencil`` (the
  :class:`aerovib.numerics.eigen.Pencil`), and one method per analysis kind (``modes()``,
  ``free()``, ``harmonic()``, ``frf()``, ``time_response()``, ``forcing()``,
  ``shock_spectrum()``, ``absorber()``) beside ``undamped_modes()``, ``complex_modes()``,
  ``principal_coordinates()``, ``properties()``, ``to_statespace()``. Building a system
  validates and assembles; it imports no analysis module.
* :class:`RayleighDamping` with :meth:`RayleighDamping.fit` (two target damping ratios).
* :func:`save_matrices` / :func:`load_matrices`: the ``matrices = "file.npz"`` format.

Validation (every problem reported at once, keyed): one source for each matrix; square,
matching sizes; finite; symmetric (|A - A^T| <= 1e-10 max|A|); DOF indices in range; M
positive definite (Cholesky; for a sparse diagonal M, positive diagonal; for another sparse M,
positive LDL^T pivots); K positive semi-definite when given as a matrix (K - sigma M with
sigma = -1e-10 max K_ii/M_ii must have positive pivots, see :mod:`aerovib.numerics.eigen`;
springs and
chains are positive semi-definite by construction). C is checked for symmetry only (negative
damping is allowed).

>>> s = MDOF(masses=["10 kg", "1 kg"],
...          springs=[{"between": [0, "ground"], "stiffness": 30},
...                   {"between": [0, 1], "stiffness": 5}])
>>> s.K
array([[35., -5.],
       [-5.,  5.]])
>>> s.static_coupling, s.dynamic_coupling
(True, False)
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path
from typing import Annotated, Any, Literal, NamedTuple

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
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
from ..io.matrices import load_matrices, read_matrix, save_matrices
from ..numerics import eigen
from ..results import Result, value
from ..schema import CONFIG, DataFile, fail, problems_from, system
from ..units import parse_quantity, quantity, shown

__all__ = [
    "DENSE_LIMIT",
    "MDOF",
    "Chain",
    "Damper",
    "Damping",
    "MDOFProperties",
    "Rayleigh",
    "RayleighDamping",
    "Spring",
    "load_matrices",
    "save_matrices",
]

DENSE_LIMIT = 1000
"""Models built from lists with more DOFs than this are stored sparse."""

SYMMETRY_TOLERANCE = 1e-10
"""|A - A^T| above this times max |A| is not symmetric."""

PROPORTIONAL_TOLERANCE = 1e-9
"""Relative size of C M^-1 K - K M^-1 C below which C is proportional (classical) damping."""

# -- input types -----------------------------------------------------------------------------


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


# -- matrices from values and files ----------------------------------------------------------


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


# -- the system ------------------------------------------------------------------------------


@system
class MDOF:
    """A linear multi-degree-of-freedom system M x'' + C x' + K x = f.

    Parameters
    ----------
    masses : list of float or str or table [kg or kg m^2]
        The masses (or inertias) of the DOFs: a diagonal mass matrix. Element forms allowed.
    mass_matrix : list of rows or table [kg, kg m, kg m^2]
        M itself, or ``{ file = "M.mtx" }`` (Matrix Market, also ``.mtx.gz``; ``.npz``
        written by ``scipy.sparse.save_npz``; ``.npy``), path relative to the model file.
    springs : list of tables
        ``{ between = [i, j], stiffness = ... }``, j may be ``"ground"``; DOFs from 0.
    stiffness_matrix : list of rows or table [N/m, N, N m]
        K itself, or ``{ file = "K.mtx" }``.
    dampers : list of tables
        ``{ between = [i, j], damping = ... }``.
    damping_matrix : list of rows or table [N s/m, N s, N m s]
        C itself, or ``{ file = "C.mtx" }``.
    damping : table
        ``{ rayleigh = { alpha = .., beta = .. } }``, ``{ rayleigh = { ratios = [z1, z2],
        frequencies = [w1, w2] } }`` or ``{ modal = [zeta1, ...] }`` (the lowest modes; higher
        ones undamped).
    chain : table
        ``{ count, mass, stiffness, damping, ends }``: a uniform chain, built sparse (ends
        ``fixed-free``, ``fixed-fixed`` or ``free-free``).
    matrices : str
        A ``.npz`` file with ``mass_matrix``, ``stiffness_matrix`` and optionally
        ``damping_matrix`` (see :func:`save_matrices`), relative to the model file.
    coordinates : list of str
        Names of the DOFs (``["x", "theta"]``), for tables and plots.

    Examples
    --------
    >>> car = MDOF(mass_matrix=[["1000 kg", 0], [0, "810 kg m^2"]],
    ...            stiffness_matrix=[[40e3, 15e3], [15e3, 67.5e3]])
    >>> np.round(car.properties().natural_frequencies_rad_s, 4)
    array([5.8593, 9.4341])
    >>> MDOF(chain={"count": 1_000_000, "mass": 1, "stiffness": 1}).is_sparse
    True
    """

    masses: list[_element("mass")] | None = None
    mass_matrix: _matrix_type("mass_matrix") | None = None
    springs: list[Spring] | None = None
    stiffness_matrix: _matrix_type("stiffness_matrix") | None = None
    dampers: list[Damper] | None = None
    damping_matrix: _matrix_type("damping_matrix") | None = None
    damping: Damping | None = None
    chain: Chain | None = None
    matrices: DataFile | None = None
    coordinates: list[str] | None = None

    def __post_init__(self) -> None:
        # assemble and validate (every problem of the inputs at once); kept in the cache of
        # the property below, which rebuilds it for a copy made without __init__
        self.__dict__["_matrices"] = _assemble(self)

    # -- the assembled matrices -------------------------------------------------------------
    @cached_property
    def _matrices(self) -> _Assembled:
        return _assemble(self)

    @property
    def M(self) -> Any:
        """The mass matrix [kg, kg m, kg m^2]: a dense ndarray, or scipy.sparse CSR for chains,
        sparse and big models."""
        return self._matrices.M

    @property
    def K(self) -> Any:
        """The stiffness matrix [N/m, N, N m], stored like :attr:`M`."""
        return self._matrices.K

    @cached_property
    def C(self) -> Any:
        """The damping matrix [N s/m, N s, N m s], stored like :attr:`M`; None when undamped.

        Modal damping (``damping = { modal = [...] }``) is C = M (sum_j 2 zeta_j w_j phi_j
        phi_j^T) M over the given modes (Chopra, *Dynamics of Structures*, 4th ed., section
        11.5.1), computed from the undamped modes on first use; on a sparse model it is a
        low-rank :class:`scipy.sparse.linalg.LinearOperator`.
        """
        if self.damping is not None and self.damping.rayleigh is not None:
            return self.rayleigh.matrix(self.M, self.K)
        if self.damping is not None and self.damping.modal is not None:
            return self._modal_damping_matrix()
        return self._matrices.C

    # -- what the system is ---------------------------------------------------------------
    @property
    def dof(self) -> int:
        """Number of degrees of freedom."""
        return self.M.shape[0]

    @property
    def is_sparse(self) -> bool:
        """True when the matrices are scipy.sparse (chains, sparse and big models)."""
        return sp.issparse(self.M)

    @cached_property
    def pencil(self) -> eigen.Pencil:
        """The (K, M) pair of the eigen-solver front, with its cached factorization."""
        springs = None
        if self.springs is not None:  # K = B^T B: the strain-factor route for dense models
            ends = [sorted(e.between, key=lambda d: d == "ground") for e in self.springs]
            first = np.array([a for a, _ in ends], dtype=int)
            second = np.array([-1 if b == "ground" else b for _, b in ends], dtype=int)
            k = np.array([e.stiffness for e in self.springs], dtype=float)
            springs = eigen.Springs(first, second, k)
        return eigen.Pencil(self.K, self.M, springs=springs)

    @cached_property
    def _cache(self) -> dict[Any, Any]:
        return {}

    def __getstate__(self) -> dict[str, Any]:
        # the factorization, the solved modes and the modal damping built from them are
        # rebuilt when needed, not pickled
        return {k: v for k, v in self.__dict__.items() if k not in ("pencil", "_cache", "C")}

    @property
    def rayleigh(self) -> RayleighDamping | None:
        """alpha and beta when C = alpha M + beta K was given (a chain's dampers: beta = c/k)."""
        if self.damping is not None and self.damping.rayleigh is not None:
            return self.damping.rayleigh.coefficients()
        if self.chain is not None and self.chain.damping is not None:
            return RayleighDamping(0.0, self.chain.damping / self.chain.stiffness)
        return None

    @property
    def modal_damping(self) -> tuple[float, ...] | None:
        """The damping ratios of ``damping = { modal = [...] }`` (lowest modes first)."""
        if self.damping is not None and self.damping.modal is not None:
            return tuple(self.damping.modal)
        return None

    @cached_property
    def damping_kind(self) -> str:
        """none | rayleigh | modal | proportional | general.

        ``proportional``: a damping matrix (or dampers) satisfying Caughey and O'Kelly's
        condition C M^-1 K = K M^-1 C, under which the undamped modes diagonalize C
        (Caughey & O'Kelly, *J. Appl. Mech.* 32 (1965) 583), tested to 1e-9 relative.
        """
        if self.rayleigh is not None:
            return "rayleigh"
        if self.modal_damping is not None:
            return "modal"
        if self.C is None:
            return "none"
        return "proportional" if self._commutes() else "general"

    def _commutes(self) -> bool:
        M, K, C = self.M, self.K, self.C
        if not self.is_sparse:
            X = C @ np.linalg.solve(M, K)  # C M^-1 K; its transpose is K M^-1 C
            size = np.max(np.abs(X))
            return bool(size == 0 or np.max(np.abs(X - X.T)) <= PROPORTIONAL_TOLERANCE * size)
        # sparse: probe with random vectors, x -> C M^-1 K x - K M^-1 C x
        solve = _mass_solver(M)
        x = np.random.default_rng(1).standard_normal((self.dof, 3))
        a, b = C @ solve(K @ x), K @ solve(C @ x)
        size = max(np.linalg.norm(a), np.linalg.norm(b))
        return bool(size == 0 or np.linalg.norm(a - b) <= PROPORTIONAL_TOLERANCE * size)

    @property
    def static_coupling(self) -> bool:
        """True when K has off-diagonal terms (the coordinates are coupled by stiffness)."""
        return _off_diagonal(self.K)

    @property
    def dynamic_coupling(self) -> bool:
        """True when M has off-diagonal terms (coupled by inertia)."""
        return _off_diagonal(self.M)

    def _modal_damping_matrix(self) -> Any:
        """C = M (sum_j 2 zeta_j w_j phi_j phi_j^T) M over the given modes (Chopra 11.5.1)."""
        from .modal import solved_modes  # an analysis: on first use of C, never when built

        ratios = np.asarray(self.damping.modal, float)
        modes = solved_modes(self, len(ratios) if self.is_sparse else None)
        phi = modes.shapes[:, : len(ratios)]
        d = 2 * ratios * modes.frequencies_rad_s[: len(ratios)]
        B = self.M @ phi
        if not self.is_sparse:
            C = (B * d) @ B.T
            return (C + C.T) / 2
        n = self.dof
        return spla.LinearOperator(
            (n, n),
            matvec=lambda x: B @ (d * (B.T @ x)),
            matmat=lambda X: B @ (d[:, None] * (B.T @ X)),
            rmatvec=lambda x: B @ (d * (B.T @ x)),
            dtype=float,
        )

    # -- analyses as thin calls --------------------------------------------------------------
    def undamped_modes(self, count: int | None = None, sigma: float | None = None) -> Any:
        """See :func:`aerovib.mdof.modal.undamped_modes`."""
        from .modal import undamped_modes

        return undamped_modes(self, count=count, sigma=sigma)

    def modes(self, **settings: Any) -> Any:
        """Modal analysis; see :func:`aerovib.mdof.modal.modal_analysis`."""
        from .modal import modal_analysis

        return modal_analysis(self, **settings)

    def complex_modes(self, count: int | None = None) -> Any:
        """See :func:`aerovib.mdof.modal.complex_modes`."""
        from .modal import complex_modes

        return complex_modes(self, count=count)

    def principal_coordinates(self) -> Any:
        """See :func:`aerovib.mdof.modal.principal_coordinates`."""
        from .modal import principal_coordinates

        return principal_coordinates(self)

    def properties(self) -> MDOFProperties:
        """The properties of docs/model-reference.md (mdof); a big sparse model lists its lowest 10
        modes only (``lowest_only`` says so)."""
        from .modal import modal_damping_ratios, undamped_modes

        modes = undamped_modes(self)
        ratios = modal_damping_ratios(self, modes) if self.damping_kind != "general" else None
        return MDOFProperties(
            dof=self.dof,
            static_coupling=self.static_coupling,
            dynamic_coupling=self.dynamic_coupling,
            is_sparse=self.is_sparse,
            damping_kind=self.damping_kind,
            natural_frequencies_rad_s=modes.frequencies_rad_s,
            natural_frequencies_hz=modes.frequencies_rad_s / (2 * math.pi),
            mode_shapes=modes.shapes.T,
            rigid_body_modes=modes.rigid_body_modes,
            damping_ratios=ratios,
            mode_count=modes.count,
            lowest_only=modes.count < self.dof,
            max_residual=float(np.max(modes.residuals, initial=0.0)),
            coordinates=list(self.coordinates) if self.coordinates else None,
        )

    # -- response analyses as thin calls (aerovib.mdof.response, .absorber, .statespace) ----
    def free(self, **settings: Any) -> Any:
        """Free vibration; see :func:`aerovib.mdof.response.free_vibration`."""
        from .response import free_vibration

        return free_vibration(self, **settings)

    def harmonic(self, **settings: Any) -> Any:
        """Harmonic steady state; see :func:`aerovib.mdof.response.harmonic_response`."""
        from .response import harmonic_response

        return harmonic_response(self, **settings)

    def frf(self, **settings: Any) -> Any:
        """Frequency response function; see :func:`aerovib.mdof.response.frequency_response`."""
        from .response import frequency_response

        return frequency_response(self, **settings)

    def time_response(self, **settings: Any) -> Any:
        """Response to force histories; see :func:`aerovib.mdof.response.time_response`."""
        from .response import time_response

        return time_response(self, **settings)

    def absorber(self, **settings: Any) -> Any:
        """A vibration absorber; see :func:`aerovib.mdof.absorber.vibration_absorber`."""
        from .absorber import vibration_absorber

        return vibration_absorber(self, **settings)

    def to_statespace(self, **options: Any) -> Any:
        """(A, B, C, D), or a python-control StateSpace; see
        :func:`aerovib.mdof.statespace.to_statespace`."""
        from .statespace import to_statespace

        return to_statespace(self, **options)


@dataclass(frozen=True)
class MDOFProperties(Result):
    """The properties of an mdof system (docs/model-reference.md)."""

    dof: int = value("", "number of degrees of freedom")
    static_coupling: bool = value("", "K has off-diagonal terms")
    dynamic_coupling: bool = value("", "M has off-diagonal terms")
    is_sparse: bool = value("", "matrices stored sparse")
    damping_kind: str = value("", "none, rayleigh, modal, proportional or general")
    natural_frequencies_rad_s: np.ndarray = value("rad/s", "undamped natural frequencies")
    natural_frequencies_hz: np.ndarray = value("Hz", "undamped natural frequencies / 2 pi")
    mode_shapes: np.ndarray = value("", "mass-normalized mode shapes, one row per mode")
    rigid_body_modes: int = value("", "number of rigid-body modes (zero frequency)")
    damping_ratios: np.ndarray | None = value("", "modal damping ratios (proportional damping)")
    mode_count: int = value("", "number of modes listed")
    lowest_only: bool = value("", "true when only the lowest modes were computed (big models)")
    max_residual: float = value("", "largest ||K phi - w^2 M phi|| / ||K phi|| of the modes")
    coordinates: list[str] | None = value("", "names of the DOFs", table=False)

    def plot(self, ax: Any = None) -> Any:
        """The mode shapes, drawn as lines over the DOFs."""
        from .modal import plot_mode_shapes

        return plot_mode_shapes(
            self.natural_frequencies_rad_s, self.mode_shapes, self.coordinates, ax=ax
        )


# -- assembly ------------------------------------------------------------------------------


class _Assembled(NamedTuple):
    """The matrices of a system's inputs: M, K and C (None when no damping matrix is given)."""

    M: Any
    K: Any
    C: Any


_SOURCES = (
    "masses",
    "mass_matrix",
    "springs",
    "stiffness_matrix",
    "dampers",
    "damping_matrix",
    "damping",
    "chain",
    "matrices",
)


def _assemble(system: MDOF) -> _Assembled:
    """M, K and C from whichever input form was given, or a ModelError listing every problem.

    Rayleigh and modal damping are not assembled here: :attr:`MDOF.C` builds them from M and K
    (modal damping needs the modes) on first use.
    """
    problems: list[Problem] = []
    given = {k for k in _SOURCES if getattr(system, k) is not None}
    from_file: dict[str, Any] = {}
    if system.matrices is not None:
        try:
            from_file = load_matrices(system.matrices)
        except (ValueError, OSError) as error:
            raise ModelError([Problem("matrices", str(error))]) from None
        for name in ("mass_matrix", "stiffness_matrix"):
            if name not in from_file:
                problems.append(Problem("matrices", f"the file has no {name}"))

    def one_of(what: str, keys: Sequence[str], required: bool) -> str | None:
        present = [k for k in keys if k in given]
        if len(present) > 1:
            problems.append(Problem(present[1], f"give one of {', '.join(present)}"))
        if not present and required:
            problems.append(
                Problem(keys[0], f"is required: give {what}, one of " + ", ".join(keys))
            )
        return present[0] if present else None

    chain = system.chain
    mass_source = one_of("the masses", ["masses", "mass_matrix", "chain", "matrices"], True)
    stiff_source = one_of(
        "the stiffness", ["springs", "stiffness_matrix", "chain", "matrices"], True
    )
    damp_keys = ["dampers", "damping_matrix", "damping"]
    if chain is not None and chain.damping is not None:
        damp_keys.append("chain")
    if "damping_matrix" in from_file:
        damp_keys.append("matrices")
    damp_source = one_of("the damping", damp_keys, False)
    if problems:
        raise ModelError(problems)

    # the mass matrix fixes the number of DOFs
    if mass_source == "masses":
        if not system.masses:
            raise ModelError([Problem("masses", "needs at least one mass")])
        n = len(system.masses)
        M = _diagonal(np.asarray(system.masses, float), sparse=n > DENSE_LIMIT)
    elif mass_source == "mass_matrix":
        M = system.mass_matrix
    elif mass_source == "chain":
        M = _diagonal(np.full(chain.count, chain.mass), sparse=True)
    else:
        M = from_file["mass_matrix"]
    n = M.shape[0]
    problems += _check_matrix(M, mass_source, n)
    if not problems and not _positive_definite(M):
        problems.append(Problem(mass_source, "must be positive definite (the mass matrix)"))

    big = n > DENSE_LIMIT or sp.issparse(M)
    if stiff_source == "springs":
        K, found = _assemble_elements(system.springs, "springs", "stiffness", n, big)
        problems += found
    elif stiff_source == "stiffness_matrix":
        K = system.stiffness_matrix
    elif stiff_source == "chain":
        K = _chain_stiffness(chain.count, chain.stiffness, chain.ends)
    else:
        K = from_file.get("stiffness_matrix")
    if K is not None and stiff_source != "springs":
        problems += _check_matrix(K, stiff_source, n)

    C = None
    if damp_source == "dampers":
        C, found = _assemble_elements(system.dampers, "dampers", "damping", n, big)
        problems += found
    elif damp_source == "damping_matrix":
        C = system.damping_matrix
        problems += _check_matrix(C, "damping_matrix", n)
    elif damp_source == "matrices":
        C = from_file["damping_matrix"]
        problems += _check_matrix(C, "matrices", n)
    elif damp_source == "chain":
        C = (chain.damping / chain.stiffness) * K
    if system.coordinates is not None and len(system.coordinates) != n:
        problems.append(
            Problem("coordinates", f"must name all {n} DOFs (got {len(system.coordinates)})")
        )
    seen: set[str] = set()
    for name in system.coordinates or []:
        if name in seen:
            problems.append(Problem("coordinates", f"names {shown(name)} twice"))
            break
        seen.add(name)
    modal = system.damping.modal if system.damping is not None else None
    if modal is not None and len(modal) > n:
        problems.append(Problem("damping.modal", f"has {len(modal)} ratios for {n} modes"))
    if problems:
        raise ModelError(problems)

    # one storage for all three: sparse if any is sparse
    if any(sp.issparse(A) for A in (M, K, C) if A is not None):
        M, K = sp.csr_matrix(M), sp.csr_matrix(K)
        C = sp.csr_matrix(C) if C is not None else None
    if stiff_source in ("stiffness_matrix", "matrices"):
        pencil = eigen.Pencil(K, M)
        try:
            pencil.shift()
        except eigen.NotSemidefiniteError as error:
            raise ModelError([Problem(stiff_source, f"{error} (the stiffness matrix)")]) from None
        system.__dict__["pencil"] = pencil  # the cached property, with its factorization
    return _Assembled(M, K, C)


# -- assembly helpers ------------------------------------------------------------------------


def _diagonal(values: np.ndarray, sparse: bool) -> Any:
    return sp.diags(values, format="csr") if sparse else np.diag(values)


def _chain_stiffness(count: int, k: float, ends: str) -> sp.csr_matrix:
    """Tridiagonal K of a uniform chain: k [2 on the diagonal, -1 beside], ends per ``ends``."""
    main = np.full(count, 2.0 * k)
    if ends in ("fixed-free", "free-free"):
        main[-1] = k
    if ends == "free-free":
        main[0] = k
    off = np.full(count - 1, -k)
    return sp.diags([off, main, off], [-1, 0, 1], format="csr")


def _assemble_elements(
    elements: Sequence[Any], key: str, attribute: str, n: int, sparse: bool
) -> tuple[Any, list[Problem]]:
    """K (or C) of springs (dampers) between DOFs, with index problems keyed by element."""
    problems, rows, cols, vals = [], [], [], []
    for i, e in enumerate(elements):
        a, b = e.between
        bad = [d for d in (a, b) if d != "ground" and d >= n]
        if bad:
            problems.append(
                Problem(
                    f"{key}[{i}].between",
                    f"DOF {bad[0]} is out of range (the system has {n} DOFs: 0 to {n - 1})",
                )
            )
            continue
        v = getattr(e, attribute)
        if "ground" in (a, b):
            j = b if a == "ground" else a
            rows.append(j), cols.append(j), vals.append(v)
        else:
            rows += [a, b, a, b]
            cols += [a, b, b, a]
            vals += [v, v, -v, -v]
    A = sp.coo_matrix((vals, (rows, cols)), shape=(n, n)).tocsr()
    return (A if sparse else A.toarray()), problems


def _check_matrix(A: Any, key: str, n: int) -> list[Problem]:
    if A.ndim != 2 or A.shape[0] != A.shape[1]:
        return [Problem(key, f"must be square (got shape {tuple(A.shape)})")]
    if A.shape[0] != n:
        return [
            Problem(
                key, f"must be {n} x {n} like the mass matrix (got {A.shape[0]} x {A.shape[1]})"
            )
        ]
    data = A.data if sp.issparse(A) else A
    if not np.all(np.isfinite(data)):
        return [Problem(key, "must hold finite numbers (found NaN or infinity)")]
    size = np.max(np.abs(data), initial=0.0)
    asym = abs(A - A.T).max() if sp.issparse(A) else np.max(np.abs(A - A.T), initial=0.0)
    if asym > SYMMETRY_TOLERANCE * size:
        return [
            Problem(key, f"must be symmetric (max |A - A^T| = {asym:.3g}, max |A| = {size:.3g})")
        ]
    return []


def _positive_definite(M: Any) -> bool:
    """Cholesky (dense) or LDL^T pivots (sparse) all positive; a diagonal M by its diagonal."""
    if not _off_diagonal(M):
        return bool(np.all(M.diagonal() > 0))
    if sp.issparse(M):
        return bool(eigen.factorize(M).positive_definite)
    try:
        np.linalg.cholesky(M)
    except np.linalg.LinAlgError:
        return False
    return True


def _off_diagonal(A: Any) -> bool:
    if sp.issparse(A):
        off = sp.triu(A, k=1, format="csr")
        off.eliminate_zeros()
        return bool(off.nnz > 0)
    return bool(np.count_nonzero(A) > np.count_nonzero(np.diagonal(A)))


def _mass_solver(M: Any) -> Any:
    """x -> M^-1 x for a sparse M (diagonal: a division)."""
    if not _off_diagonal(M):
        d = M.diagonal()
        return lambda x: x / (d[:, None] if x.ndim == 2 else d)
    return eigen.factorize(M).solve
