r"""Modal analysis of an mdof system: undamped modes, damping ratios, complex modes, MAC.

Undamped modes solve K phi = omega^2 M phi through :mod:`aerovib.numerics.eigen` (dense ``eigh`` for
small models, shift-invert Lanczos for the lowest ``count`` of big sparse ones; a small model
given by its springs takes the strain-factor route, K = B^T B, whose SVD keeps every
frequency to relative round-off however stiff or graded the springs and masses are, and counts
the rigid-body modes from the spring graph); the shapes are
mass-normalized, Phi^T M Phi = I and Phi^T K Phi = diag(omega^2) (Rao, *Mechanical
Vibrations*, 6th ed., sections 6.9-6.10; Meirovitch, *Fundamentals of Vibrations*, section
7.5). Rigid-body modes have omega = 0; a repeated frequency gives an M-orthonormal basis of its
subspace, rotated so that it also diagonalizes a proportional C.

Damping. With proportional (classical) damping Phi^T C Phi is diagonal and mode j has the
ratio zeta_j = phi_j^T C phi_j / (2 omega_j) (for Rayleigh damping, alpha / (2 omega_j) +
beta omega_j / 2). General viscous damping couples the modes; the first-order form

.. math::

    \begin{bmatrix} I & 0 \\ 0 & M \end{bmatrix} \dot z =
    \begin{bmatrix} 0 & I \\ -K & -C \end{bmatrix} z, \qquad z = (x, \dot x)

gives 2n poles lambda, in conjugate pairs when underdamped; each pair is a complex mode with
natural frequency |lambda|, damping ratio -Re(lambda) / |lambda| and damped frequency
|Im(lambda)| (Meirovitch section 7.15; Inman, *Engineering Vibration*, 4th ed., section 4.9).

The API (stable; the response analyses build on it):

* :func:`undamped_modes` -> :class:`Modes` (``frequencies_rad_s``, ``shapes`` (dof, n),
  ``residuals``, ``rigid_body_modes``, ``eigenvalues``, ``method``, ``count``); cached on the
  system, so that properties and analyses share one solve.
* :func:`modal_damping_ratios` -> ndarray (proportional damping) or None (general).
* :func:`complex_modes` -> :class:`ComplexModes`.
* :func:`modal_analysis` (model-file analysis ``modes``) -> :class:`ModalResult`.
* :func:`principal_coordinates` -> :class:`PrincipalCoordinates`; :func:`mac`.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Annotated, Any

import numpy as np
import scipy.linalg as la
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from pydantic import Field

from ..errors import AnalysisError, ModelError, Problem
from ..numerics import eigen
from ..numerics.assurance import mac, plot_mac
from ..results import Result, new_axes, value
from ..schema import analysis
from ..units import quantity
from .mode_shape_plots import mode_shapes_plot, plot_mode_shapes
from .system import MDOF

__all__ = [
    "DEFAULT_COUNT",
    "ComplexModes",
    "ModalResult",
    "Modes",
    "PrincipalCoordinates",
    "complex_modes",
    "mac",
    "modal_analysis",
    "modal_damping_ratios",
    "plot_mode_shapes",
    "principal_coordinates",
    "undamped_modes",
]

DEFAULT_COUNT = 10
"""Modes computed by default for a big sparse model (the lowest ones)."""

CLUSTER = 1e-8
"""Frequencies closer than this (relative) are one repeated frequency."""

OFF_DIAGONAL = 1e-8
"""max |off-diagonal of Phi^T C Phi| / max |Phi^T C Phi| above this is non-proportional."""

MAC_SELF = "mode (this set)"
"""Label of the MAC matrix's columns when a set is drawn against itself."""


@dataclass(frozen=True)
class Modes:
    """Undamped modes of a system (internal to the mdof analyses).

    Attributes
    ----------
    frequencies_rad_s : ndarray, shape (n,)
        omega_j ascending, 0 for rigid-body modes.
    shapes : ndarray, shape (dof, n)
        Mass-normalized mode shapes in columns.
    residuals : ndarray, shape (n,)
        ||K phi - omega^2 M phi|| / ||K phi|| per mode (see :mod:`aerovib.numerics.eigen`).
    rigid_body_modes : int
        Number of zero frequencies.
    eigenvalues : ndarray, shape (n,)
        omega_j^2.
    method : str
        ``dense`` or ``shift-invert``.
    """

    frequencies_rad_s: np.ndarray
    shapes: np.ndarray
    residuals: np.ndarray
    rigid_body_modes: int
    eigenvalues: np.ndarray
    method: str
    orthogonality_error: float = math.nan

    @property
    def count(self) -> int:
        return len(self.frequencies_rad_s)


def _default_count(system: MDOF) -> int | None:
    sparse_big = system.is_sparse and system.dof > eigen.DENSE_SIZE
    return min(DEFAULT_COUNT, system.dof) if sparse_big else None


def count_problems(count: int | None, dof: int) -> list[Problem]:
    """A mode count between 1 and the DOFs (None: the default count)."""
    if count is not None and not 1 <= count <= dof:
        return [Problem("count", f"must be between 1 and {dof} (got {count})")]
    return []


def undamped_modes(system: MDOF, count: int | None = None, sigma: float | None = None) -> Modes:
    """The undamped modes: all for a dense model, the lowest ``count`` for a big sparse one.

    Parameters
    ----------
    system : MDOF
    count : int, optional
        How many modes (default: all; 10 for a sparse model above
        :data:`aerovib.numerics.eigen.DENSE_SIZE` DOFs).
    sigma : float, optional
        Find the ``count`` modes with omega^2 nearest this shift [rad^2/s^2] instead of the
        lowest.

    Returns
    -------
    Modes

    Raises
    ------
    ModelError
        ``count`` not between 1 and the number of DOFs.
    AnalysisError
        The eigen-solver did not converge.

    Examples
    --------
    >>> s = MDOF(masses=[10, 1], stiffness_matrix=[[35, -5], [-5, 5]])
    >>> np.round(undamped_modes(s).frequencies_rad_s ** 2, 9)  # Rao, 6th ed., example 5.3
    array([2.5, 6. ])
    """
    problems = count_problems(count, system.dof)
    if problems:
        raise ModelError(problems)
    if count is None:
        count = _default_count(system)
    damping = None
    if system.damping_kind in ("proportional", "modal"):
        damping = system.C  # modal damping: built from (and caching) the modes it needs
    return solved_modes(system, count, sigma, damping)


def solved_modes(
    system: MDOF, count: int | None, sigma: float | None = None, damping: Any = None
) -> Modes:
    """The modes of :func:`undamped_modes` (``count`` None: all), cached on the system.

    A repeated frequency's basis is rotated to diagonalize ``damping`` when it is given (a
    proportional C); :attr:`MDOF.C` of modal damping is built from the unrotated modes.
    """
    key = ("modes", count, sigma)
    cache = system._cache
    if key not in cache:
        if count == system.dof and ("modes", None, sigma) in cache:
            cache[key] = cache[("modes", None, sigma)]
            return cache[key]
        try:
            pairs = system.pencil.solve(count, sigma)
        except eigen.IllConditionedError as error:
            raise AnalysisError(f"the modes cannot be computed in float64: {error}") from None
        except (np.linalg.LinAlgError, spla.ArpackNoConvergence, spla.ArpackError) as error:
            raise AnalysisError(f"the eigen-solver failed: {error}") from None
        vectors = pairs.vectors
        if damping is not None:
            vectors = _diagonalize_clusters(pairs.eigenvalues, vectors, damping)
        cache[key] = Modes(
            frequencies_rad_s=np.sqrt(np.maximum(pairs.eigenvalues, 0.0)),
            shapes=vectors,
            residuals=pairs.residuals,
            rigid_body_modes=pairs.rigid_body_modes,
            eigenvalues=pairs.eigenvalues,
            method=pairs.method,
            # the solver's check holds for these shapes unless a cluster was rotated
            orthogonality_error=pairs.orthogonality_error if vectors is pairs.vectors else math.nan,
        )
    return cache[key]


def _clusters(eigenvalues: np.ndarray) -> list[np.ndarray]:
    """Index groups of equal frequencies (relative gap below CLUSTER), singletons dropped."""
    w = np.sqrt(np.maximum(eigenvalues, 0.0))
    scale = max(float(np.max(w, initial=0.0)), 1e-300)
    breaks = np.flatnonzero(np.diff(w) > CLUSTER * np.maximum(w[1:], scale * 1e-12)) + 1
    return [g for g in np.split(np.arange(len(w)), breaks) if len(g) > 1]


def _diagonalize_clusters(eigenvalues: np.ndarray, vectors: np.ndarray, C: Any) -> np.ndarray:
    """Rotate each repeated-frequency subspace so that Phi^T C Phi is diagonal in it."""
    groups = _clusters(eigenvalues)
    if not groups:
        return vectors
    vectors = vectors.copy()
    for g in groups:
        block = vectors[:, g]
        P = block.T @ (C @ block)
        _, R = np.linalg.eigh((P + P.T) / 2)
        vectors[:, g] = block @ R
    return vectors


def _projected_damping(system: MDOF, modes: Modes) -> np.ndarray:
    P = modes.shapes.T @ (system.C @ modes.shapes)
    return (P + P.T) / 2


def modal_damping_ratios(system: MDOF, modes: Modes) -> np.ndarray | None:
    """Modal damping ratios zeta_j of proportional damping; None for general damping.

    zeta_j = phi_j^T C phi_j / (2 omega_j) from the mass-normalized shapes (Rao section 6.13);
    for Rayleigh damping the closed form alpha / (2 omega_j) + beta omega_j / 2. A damping
    matrix counts as proportional when Caughey and O'Kelly's test passes
    (``system.damping_kind``) and Phi^T C Phi is diagonal to 1e-8 relative. Rigid-body modes
    have no damping ratio (NaN, ``null`` in JSON) unless they are undamped (0).

    Returns
    -------
    ndarray, shape (n,) or None
        Zeros when the system is undamped.

    Examples
    --------
    >>> s = MDOF(masses=[1, 1], stiffness_matrix=[[2, -1], [-1, 2]],
    ...          damping_matrix=[[0.2, -0.1], [-0.1, 0.2]])  # C = 0.1 K
    >>> modes = undamped_modes(s)
    >>> np.round(modal_damping_ratios(s, modes), 12)  # beta w / 2, w = 1, sqrt 3
    array([0.05      , 0.08660254])
    """
    kind = system.damping_kind
    w = modes.frequencies_rad_s
    if kind == "none":
        return np.zeros_like(w)
    if kind == "general":
        return None
    if kind == "rayleigh":
        r = system.rayleigh
        with np.errstate(divide="ignore", invalid="ignore"):
            zeta = r.alpha / (2 * w) + r.beta * w / 2
        return np.where(w > 0, zeta, 0.0 if r.alpha == 0 else np.nan)
    P = _projected_damping(system, modes)
    size = np.max(np.abs(P), initial=0.0)
    off = np.abs(P - np.diag(np.diagonal(P)))
    if size > 0 and np.max(off, initial=0.0) > OFF_DIAGONAL * size:
        return None
    d = np.diagonal(P)
    with np.errstate(divide="ignore", invalid="ignore"):
        zeta = d / (2 * w)
    return np.where(w > 0, zeta, np.where(np.abs(d) <= OFF_DIAGONAL * size, 0.0, np.nan))


# -- complex modes ----------------------------------------------------------------------------


@dataclass(frozen=True)
class ComplexModes(Result):
    """Complex modes of a viscously damped system, one per conjugate pair (or real pole)."""

    headline = ("natural_frequencies_rad_s", "damping_ratios")

    poles: np.ndarray = value("1/s", "lambda (upper half plane: Im >= 0), by increasing |lambda|")
    natural_frequencies_rad_s: np.ndarray = value("rad/s", "|lambda|")
    damped_frequencies_rad_s: np.ndarray = value("rad/s", "|Im lambda| (0 for a real pole)")
    damping_ratios: np.ndarray = value("", "-Re(lambda) / |lambda| (NaN for lambda = 0)")
    mode_shapes: np.ndarray = value(
        "",
        "displacement part of each mode, largest entry 1; one list per mode (Python: columns)",
        rows=True,
        dims=("coordinate", "mode"),
    )

    def summary(self) -> list[tuple[str, str, str]]:
        return _mode_rows(self.natural_frequencies_rad_s, self.damping_ratios)

    def plot(self, ax: Any = None) -> Any:
        """The poles in the complex plane."""
        ax = new_axes(ax)
        p = np.concatenate([self.poles, np.conj(self.poles[self.poles.imag > 0])])
        ax.plot(p.real, p.imag, "x", ms=9, mew=2, color="C3")
        ax.axvline(0, color="0.6", lw=0.8)
        ax.axhline(0, color="0.6", lw=0.8)
        ax.set_xlabel("Re lambda [1/s]")
        ax.set_ylabel("Im lambda [rad/s]")
        ax.set_title("Poles of the damped system")
        return ax


def complex_modes(system: MDOF, count: int | None = None) -> ComplexModes:
    """Poles and complex modes from the first-order form (module docstring).

    Dense :func:`scipy.linalg.eig` of the 2n x 2n state matrix for small models; for a big
    sparse one, the ``count`` (default 10) poles nearest the origin by shift-invert Arnoldi
    (:func:`scipy.sparse.linalg.eigs`) on that pair.

    Parameters
    ----------
    system : MDOF
    count : int, optional
        Number of modes (conjugate pairs) for a big sparse model; all for a dense one.

    Returns
    -------
    ComplexModes
        Poles with Im >= 0 (one per conjugate pair; an overdamped mode gives two real poles),
        sorted by |lambda|.

    Examples
    --------
    >>> s = MDOF(masses=[1.0], stiffness_matrix=[[100.0]], damping_matrix=[[2.0]])
    >>> c = complex_modes(s)  # lambda = -1 + i sqrt(99)
    >>> round(float(c.natural_frequencies_rad_s[0]), 12), round(float(c.damping_ratios[0]), 12)
    (10.0, 0.1)
    """
    n = system.dof
    M, K = system.M, system.K
    C = system.C
    sparse_big = system.is_sparse and n > eigen.DENSE_SIZE
    if C is not None and not isinstance(C, np.ndarray) and not sp.issparse(C):
        C = C @ np.eye(n) if not sparse_big else C  # modal damping operator (dense: small)
    if not sparse_big:
        Md = M.toarray() if sp.issparse(M) else M
        Kd = K.toarray() if sp.issparse(K) else K
        Cd = np.zeros((n, n)) if C is None else (C.toarray() if sp.issparse(C) else C)
        # the state matrix A = [[0, I], [-M^-1 K, -M^-1 C]] (M is positive definite)
        MK, MC = np.hsplit(la.solve(Md, np.hstack([Kd, Cd]), assume_a="pos"), 2)
        A = np.block([[np.zeros((n, n)), np.eye(n)], [-MK, -MC]])
        lam, Z = la.eig(A)
    elif system.damping_kind != "general":
        count = count or DEFAULT_COUNT
        lam, Z = _proportional_poles(system, count)
    else:
        count = count or DEFAULT_COUNT
        lam, Z = _sparse_poles(system, M, K, C, count)
    scale = math.sqrt(system.pencil.scale)
    lam = np.where(np.abs(lam) <= 1e-7 * scale, 0.0, lam)  # rigid-body poles
    lam = np.where(np.abs(lam.imag) <= 1e-12 * np.abs(lam), lam.real + 0j, lam)
    keep = lam.imag >= 0
    lam, Z = lam[keep], Z[:n, keep]
    order = np.lexsort((-lam.imag, np.abs(lam)))
    if sparse_big:
        order = order[:count]
    lam, X = lam[order], Z[:, order]
    big = np.argmax(np.abs(X), axis=0)
    X = X / X[big, np.arange(X.shape[1])]
    size = np.abs(lam)
    with np.errstate(divide="ignore", invalid="ignore"):
        zeta = np.where(size > 0, -lam.real / np.where(size > 0, size, 1.0), np.nan)
    return ComplexModes(
        poles=lam,
        natural_frequencies_rad_s=size,
        damped_frequencies_rad_s=np.abs(lam.imag),
        damping_ratios=zeta,
        mode_shapes=X,
    )


def _sparse_poles(system: MDOF, M: Any, K: Any, C: Any, count: int) -> tuple[np.ndarray, ...]:
    n = system.dof
    eye = sp.identity(n, format="csr")
    Cs = C if C is not None else sp.csr_matrix((n, n))
    A = sp.bmat([[None, eye], [-K, -Cs]], format="csc")
    B = sp.block_diag([eye, M], format="csc")
    shift = system.pencil.shift()
    sigma = 0.0 if shift == 0 else -math.sqrt(-shift)
    lu = spla.splu(A - sigma * B if sigma else A)
    op = spla.LinearOperator(A.shape, matvec=lu.solve, dtype=float)
    v0 = np.random.default_rng(0).standard_normal(2 * n)
    try:
        lam, Z = spla.eigs(A, k=2 * count + 2, M=B, sigma=sigma, OPinv=op, v0=v0, tol=0.0)
    except (spla.ArpackNoConvergence, spla.ArpackError) as error:
        raise AnalysisError(f"the complex eigen-solver failed: {error}") from None
    return lam, Z


def _proportional_poles(system: MDOF, count: int) -> tuple[np.ndarray, np.ndarray]:
    """Poles of classically damped modes, lambda = -zeta w +- i w sqrt(1 - zeta^2) (Rao 6.13).

    An overdamped mode (zeta > 1) gives its two real poles w (-zeta +- sqrt(zeta^2 - 1)); the
    shapes are the undamped ones (in the layout of the state vector's displacement part).
    """
    modes = undamped_modes(system, count=count)
    w = modes.frequencies_rad_s
    zeta = np.nan_to_num(modal_damping_ratios(system, modes), nan=0.0)
    over = zeta > 1
    root = np.sqrt(np.abs((1 - zeta) * (1 + zeta)))
    # Im >= 0 for an oscillating mode; the slower real root of an overdamped one
    lam = np.where(over, w * (-zeta + root) + 0j, w * (-zeta + 1j * root))
    fast = w[over] * (-zeta[over] - root[over]) + 0j
    shapes = np.hstack([modes.shapes, modes.shapes[:, over]])
    return np.concatenate([lam, fast]), shapes


# -- the modes analysis -----------------------------------------------------------------------


@dataclass(frozen=True)
class ModalResult(Result):
    """The modes of an mdof system (docs/model-reference.md, analysis ``modes``)."""

    headline = ("natural_frequencies_rad_s", "damping_ratios", "effective_modal_masses")

    natural_frequencies_rad_s: np.ndarray = value(
        "rad/s", "undamped natural frequencies", dims=("mode",)
    )
    natural_frequencies_hz: np.ndarray = value(
        "Hz", "undamped natural frequencies / 2 pi", dims=("mode",)
    )
    mode_shapes: np.ndarray = value(
        "",
        "mass-normalized mode shapes, one list per mode (Python: a column each, [:, j])",
        rows=True,
        dims=("coordinate", "mode"),
    )
    damping_ratios: np.ndarray | None = value(
        "",
        "modal (proportional) or complex-mode (general) damping ratios; null if undamped",
        dims=("mode",),
    )
    damped_frequencies_rad_s: np.ndarray | None = value(
        "rad/s", "omega_j sqrt(1 - zeta_j^2), or |Im lambda| of the complex modes"
    )
    modal_masses: np.ndarray = value(
        "kg", "phi^T M phi of each shape scaled to a largest entry 1", dims=("mode",)
    )
    modal_stiffnesses: np.ndarray = value(
        "N/m", "phi^T K phi of the same shapes = omega^2 m_j", dims=("mode",)
    )
    orthogonality_error: float = value(
        "", "max of |Phi^T M Phi - I| and |Phi^T K Phi - diag w^2| / max w^2"
    )
    residuals: np.ndarray = value(
        "", "||K phi - w^2 M phi|| / ||K phi|| per mode (strain-factor: componentwise)"
    )
    rigid_body_modes: int = value("", "number of rigid-body modes (zero frequency)")
    mode_count: int = value("", "number of modes computed")
    dof: int = value("", "degrees of freedom of the system")
    method: str = value("", "eigen-solver: dense, strain-factor or shift-invert")
    damping_kind: str = value("", "none, rayleigh, modal, proportional or general")
    poles: np.ndarray | None = value("1/s", "complex poles (general damping), Im >= 0")
    complex_mode_shapes: np.ndarray | None = value(
        "",
        "complex mode shapes (general damping), largest entry 1, one list per mode "
        "(Python: columns)",
        table=False,
        rows=True,
        dims=("coordinate", "mode"),
    )
    coordinates: list[str] | None = value("", "names of the DOFs", table=False)
    participation_factors: np.ndarray | None = value(
        "", "Gamma_j = phi_j^T M iota / phi_j^T M phi_j, shapes scaled to a largest entry 1"
    )
    effective_modal_masses: np.ndarray | None = value(
        "kg", "M_j* = (phi_j^T M iota)^2 / phi_j^T M phi_j; all modes sum to iota^T M iota"
    )
    effective_mass_fractions: np.ndarray | None = value(
        "", "M_j* / iota^T M iota (the total mass for a chain)"
    )

    def summary(self) -> list[tuple[str, str, str]]:
        rows = _mode_rows(self.natural_frequencies_rad_s, self.damping_ratios, self.residuals)
        return rows + [row for row in super().summary() if getattr(self, row[0]) is not None]

    def plot(self, ax: Any = None) -> Any:
        """The mode shapes, drawn as lines over the DOFs (chains: over position)."""
        return plot_mode_shapes(
            self.natural_frequencies_rad_s, self.mode_shapes, self.coordinates, ax=ax
        )

    def plot_mac(self, other: ModalResult | np.ndarray | None = None, ax: Any = None) -> Any:
        """The MAC matrix between these modes and ``other`` (default: themselves)."""
        theirs = self.mode_shapes if other is None else _shapes_of(other)
        columns = "mode (other set)" if other is not None else MAC_SELF
        return plot_mac(mac(self.mode_shapes, theirs), ax, columns=columns)

    def figures(self) -> dict[str, Any]:
        figures = {
            "mode_shapes": mode_shapes_plot(
                self.natural_frequencies_rad_s, self.mode_shapes, self.coordinates
            )
        }
        if 1 < self.mode_count <= 50:
            shapes = self.mode_shapes  # the MAC, not the shapes, for the report's figure process
            figures["mac"] = functools.partial(plot_mac, mac(shapes, shapes), columns=MAC_SELF)
        return figures


def _shapes_of(other: Any) -> np.ndarray:
    if isinstance(other, ModalResult | ComplexModes):
        return other.mode_shapes
    return np.asarray(other)


def _mode_rows(
    w: np.ndarray, zeta: np.ndarray | None, residuals: np.ndarray | None = None, limit: int = 20
) -> list[tuple[str, str, str]]:
    rows = []
    for j in range(min(len(w), limit)):
        text = f"{w[j]:.6g} rad/s ({w[j] / (2 * math.pi):.6g} Hz)"
        if zeta is not None and np.isfinite(zeta[j]):
            text += f", zeta {zeta[j]:.4g}"
        doc = "rigid-body mode" if w[j] == 0 else "natural frequency"
        if residuals is not None:
            doc += f", residual {residuals[j]:.1e}"
        rows.append((f"mode {j + 1}", text, doc))
    if len(w) > limit:
        rows.append(("...", f"{len(w) - limit} more modes", "see results.json"))
    return rows


Count = Annotated[int, Field(ge=1)]


def _modes_problems(system: MDOF, settings: Mapping[str, Any]) -> list[Problem]:
    """At most as many modes as DOFs."""
    return count_problems(settings["count"], system.dof)


@analysis(check=_modes_problems)
def modal_analysis(
    system: MDOF,
    *,
    count: Count | None = None,
    near: quantity("frequency", "nonnegative") | None = None,
) -> ModalResult:
    """Natural frequencies, mode shapes, damping ratios and orthogonality check.

    Parameters
    ----------
    count : int, optional
        Number of modes: default all for a small model, the lowest 10 for a big sparse one.
    near : float or str [rad/s], optional
        Find the ``count`` modes nearest this frequency instead of the lowest (shift-invert
        at omega^2).

    Returns
    -------
    ModalResult

    Examples
    --------
    >>> s = MDOF(masses=[2.0, 1.0], stiffness_matrix=[[3.0, -1.0], [-1.0, 1.0]])
    >>> r = modal_analysis(s)  # two-storey shear frame: w^2 = k / 2m, 2k / m
    >>> np.round(r.natural_frequencies_rad_s ** 2, 12)
    array([0.5, 2. ])
    """
    modes = undamped_modes(system, count=count, sigma=None if near is None else near**2)
    w, phi = modes.frequencies_rad_s, modes.shapes
    error = modes.orthogonality_error
    if math.isnan(error):
        M, K = system.M, system.K
        error = eigen.orthogonality(modes.eigenvalues, phi, K @ phi, M @ phi)
    peak = np.maximum(np.max(phi, axis=0), -np.min(phi, axis=0))  # max |phi|, no temporary
    masses = 1.0 / peak**2
    kind = system.damping_kind
    poles = complex_shapes = None
    if kind == "general":
        c = complex_modes(system, count=modes.count if system.is_sparse else None)
        zeta, damped = c.damping_ratios, c.damped_frequencies_rad_s
        poles, complex_shapes = c.poles, c.mode_shapes
    else:
        zeta = modal_damping_ratios(system, modes) if kind != "none" else None
        damped = None
        if zeta is not None:
            with np.errstate(invalid="ignore"):
                damped = np.where(zeta < 1, w * np.sqrt(np.clip(1 - zeta**2, 0, None)), np.nan)
    return ModalResult(
        natural_frequencies_rad_s=w,
        natural_frequencies_hz=w / (2 * math.pi),
        mode_shapes=phi,
        damping_ratios=zeta,
        damped_frequencies_rad_s=damped,
        modal_masses=masses,
        modal_stiffnesses=modes.eigenvalues * masses,
        orthogonality_error=error,
        residuals=modes.residuals,
        rigid_body_modes=modes.rigid_body_modes,
        mode_count=modes.count,
        dof=system.dof,
        method=modes.method,
        damping_kind=kind,
        poles=poles,
        complex_mode_shapes=complex_shapes,
        coordinates=list(system.coordinates) if system.coordinates else None,
        **participation(system.M, phi, peak),
    )


def participation(M: Any, phi: np.ndarray, peak: np.ndarray) -> dict[str, np.ndarray]:
    r"""Participation factors and effective modal masses for a unit influence vector.

    With iota = 1 on every DOF (the whole system moved as one by its support: a chain, a
    shear building), L_j = phi_j^T M iota, Gamma_j = L_j / (phi_j^T M phi_j) and
    M_j* = L_j^2 / (phi_j^T M phi_j); over all modes the M_j* sum to iota^T M iota, the
    total mass of a chain (Chopra, Dynamics of Structures, 4th ed., eqs. 13.2.3, 13.2.12,
    13.2.14). ``phi`` is mass-normalized, one column per mode; Gamma_j is that of the shape
    scaled to a largest entry 1 (``peak``), as ``modal_masses`` are.
    """
    iota = np.ones(phi.shape[0])
    total = float(iota @ (M @ iota))
    L = phi.T @ (M @ iota)  # phi_j^T M phi_j = 1
    effective = L**2
    with np.errstate(divide="ignore", invalid="ignore"):
        fractions = effective / total if total > 0 else np.full_like(effective, np.nan)
    return {
        "participation_factors": L * peak,
        "effective_modal_masses": effective,
        "effective_mass_fractions": fractions,
    }


# -- principal coordinates --------------------------------------------------------------------


@dataclass(frozen=True)
class PrincipalCoordinates(Result):
    """x = Phi q: the coordinates in which M and K are both diagonal.

    With mass-normalized Phi, Phi^T M Phi = I and Phi^T K Phi = diag(omega^2) (Rao section
    6.14, expansion theorem and principal coordinates); Phi^T C Phi is diagonal for
    proportional damping. For a big sparse model Phi holds the lowest modes only (a
    truncated, reduced-order basis).
    """

    transformation: np.ndarray = value("", "Phi (dof x modes): x = Phi q", table=False)
    mass_matrix: np.ndarray = value("", "Phi^T M Phi (identity)", table=False)
    stiffness_matrix: np.ndarray = value("", "Phi^T K Phi = diag(omega^2)", table=False)
    damping_matrix: np.ndarray | None = value("", "Phi^T C Phi", table=False)
    natural_frequencies_rad_s: np.ndarray = value("rad/s", "omega_j")

    def to_principal(self, x: np.ndarray, mass_matrix: Any) -> np.ndarray:
        """q = Phi^T M x (x one vector, or one column per vector)."""
        return self.transformation.T @ (mass_matrix @ np.asarray(x, dtype=float))

    def to_physical(self, q: np.ndarray) -> np.ndarray:
        """x = Phi q."""
        return self.transformation @ np.asarray(q)


def principal_coordinates(system: MDOF) -> PrincipalCoordinates:
    """The transformation to principal coordinates, x = Phi q (mass-normalized modes).

    Examples
    --------
    >>> s = MDOF(masses=[10, 1], stiffness_matrix=[[35, -5], [-5, 5]])
    >>> p = principal_coordinates(s)
    >>> np.round(p.stiffness_matrix, 9) + 0.0
    array([[2.5, 0. ],
           [0. , 6. ]])
    """
    modes = undamped_modes(system)
    phi = modes.shapes
    C = system.C
    return PrincipalCoordinates(
        transformation=phi,
        mass_matrix=phi.T @ (system.M @ phi),
        stiffness_matrix=phi.T @ (system.K @ phi),
        damping_matrix=None if C is None else phi.T @ (C @ phi),
        natural_frequencies_rad_s=modes.frequencies_rad_s,
    )
