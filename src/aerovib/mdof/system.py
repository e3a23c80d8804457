r"""The multi-degree-of-freedom system: M x'' + C x' + K x = f(t).

::

            x_0 -->         x_1 -->              a graph, not only a chain: springs and
    k_0   +-----+   k_1   +-----+                dampers join any two DOFs, or a DOF and
  /\/\/\--| m_0 |--/\/\/\-| m_1 |-- ...          "ground"; DOFs may be translations or
  --[==---|     |--[==----|     |                rotations (then kg m^2, N m/rad, N m s/rad)
    c_0   +-----+   c_1   +-----+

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

The input tables are in :mod:`aerovib.mdof.inputs`; their assembly into M, K and C and the
rules every input meets (one source per matrix, sizes, symmetry, M positive definite, K positive
semi-definite) in :mod:`aerovib.mdof.assembly`.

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
from dataclasses import dataclass
from functools import cached_property
from typing import Any, Literal

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from ..io.matrices import load_matrices, save_matrices
from ..numerics import eigen
from ..numerics.factorization import is_diagonal
from ..results import Result, value
from ..schema import DataFile, system
from .assembly import DENSE_LIMIT, _assemble, _Assembled, _mass_solver
from .inputs import (
    Chain,
    Damper,
    Damping,
    Rayleigh,
    RayleighDamping,
    Spring,
    _element,
    _matrix_type,
)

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


PROPORTIONAL_TOLERANCE = 1e-9
"""Relative size of C M^-1 K - K M^-1 C below which C is proportional (classical) damping."""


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
    coordinate_kinds : list of str
        ``"translation"`` or ``"rotation"`` for each DOF (default all translations): the
        unit results and plots give each DOF (m or rad).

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
    coordinate_kinds: list[Literal["translation", "rotation"]] | None = None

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
            if self.dynamic_coupling:
                X = C @ np.linalg.solve(M, K)  # C M^-1 K; its transpose is K M^-1 C
            else:
                X = C @ (K / np.diagonal(M)[:, None])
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
        return not is_diagonal(self.K)

    @property
    def dynamic_coupling(self) -> bool:
        """True when M has off-diagonal terms (coupled by inertia)."""
        return not is_diagonal(self.M)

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
            mode_shapes=modes.shapes,
            rigid_body_modes=modes.rigid_body_modes,
            damping_ratios=ratios,
            mode_count=modes.count,
            lowest_only=modes.count < self.dof,
            max_residual=float(np.max(modes.residuals, initial=0.0)),
            coordinates=list(self.coordinates) if self.coordinates else None,
        )

    # -- one method per analysis kind of the model file (the same implementation) ---------
    def free(self, **settings: Any) -> Any:
        """Free vibration (kind ``free``); see :func:`aerovib.mdof.free.free_vibration`."""
        from .free import free_vibration

        return free_vibration(self, **settings)

    def harmonic(self, **settings: Any) -> Any:
        """Harmonic steady state (kind ``harmonic``); see
        :func:`aerovib.mdof.harmonic.harmonic_response`."""
        from .harmonic import harmonic_response

        return harmonic_response(self, **settings)

    def frf(self, **settings: Any) -> Any:
        """Frequency response functions (kind ``frf``); see
        :func:`aerovib.mdof.frf.frequency_response`."""
        from .frf import frequency_response

        return frequency_response(self, **settings)

    def time_response(self, **settings: Any) -> Any:
        """Response to force histories (kind ``time_response``); see
        :func:`aerovib.mdof.transient.time_response`."""
        from .transient import time_response

        return time_response(self, **settings)

    def forcing(self, **settings: Any) -> Any:
        """Pulses, records and periodic forces (kind ``forcing``); see
        :func:`aerovib.mdof.forcing.forced_response`."""
        from .forcing import forced_response

        return forced_response(self, **settings)

    def shock_spectrum(self, **settings: Any) -> Any:
        """Shock response spectrum of a support motion (kind ``shock_spectrum``); see
        :func:`aerovib.mdof.shock.shock_spectrum`."""
        from .shock import shock_spectrum

        return shock_spectrum(self, **settings)

    def correlation(self, **settings: Any) -> Any:
        """The model's modes against modes identified from measured FRFs (kind
        ``correlation``); see :func:`aerovib.mdof.correlation.correlation`."""
        from .correlation import correlation

        return correlation(self, **settings)

    def absorber(self, **settings: Any) -> Any:
        """A vibration absorber (kind ``absorber``); see
        :func:`aerovib.mdof.absorber.vibration_absorber`."""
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

    headline = ("natural_frequencies_rad_s", "damping_ratios")

    dof: int = value("", "number of degrees of freedom")
    static_coupling: bool = value("", "K has off-diagonal terms")
    dynamic_coupling: bool = value("", "M has off-diagonal terms")
    is_sparse: bool = value("", "matrices stored sparse")
    damping_kind: str = value("", "none, rayleigh, modal, proportional or general")
    natural_frequencies_rad_s: np.ndarray = value("rad/s", "undamped natural frequencies")
    natural_frequencies_hz: np.ndarray = value("Hz", "undamped natural frequencies / 2 pi")
    mode_shapes: np.ndarray = value(
        "",
        "mass-normalized mode shapes, one list per mode (Python: a column each, [:, j])",
        rows=True,
        dims=("coordinate", "mode"),
    )
    rigid_body_modes: int = value("", "number of rigid-body modes (zero frequency)")
    damping_ratios: np.ndarray | None = value("", "modal damping ratios (proportional damping)")
    mode_count: int = value("", "number of modes listed")
    lowest_only: bool = value("", "true when only the lowest modes were computed (big models)")
    max_residual: float = value("", "largest ||K phi - w^2 M phi|| / ||K phi|| of the modes")
    coordinates: list[str] | None = value("", "names of the DOFs", table=False)

    def plot(self, ax: Any = None) -> Any:
        """The mode shapes, drawn as lines over the DOFs."""
        from .mode_shape_plots import plot_mode_shapes

        return plot_mode_shapes(
            self.natural_frequencies_rad_s, self.mode_shapes, self.coordinates, ax=ax
        )

    def figures(self) -> dict[str, Any]:
        from .mode_shape_plots import mode_shapes_plot

        return {
            "plot": mode_shapes_plot(
                self.natural_frequencies_rad_s, self.mode_shapes, self.coordinates
            )
        }
