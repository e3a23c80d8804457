r"""Aerodynamic influence matrices of lifting surfaces: the vortex and doublet lattices.

A thin lifting surface is cut into quadrilateral boxes (panels) whose side edges lie along
the flow (x). Box j carries a pressure jump Delta c_p,j, concentrated on its quarter-chord
line, and its boundary condition is met at its three-quarter-chord point (the collocation,
or downwash, point). The aerodynamic influence coefficient (AIC) matrix Q maps the
normalwash there to the pressure jumps,

.. math:: \Delta c_{p} = Q(M, k)\, w,\qquad
          w_j = \frac{\mathbf V \cdot \mathbf n_j}{U}
              = -\frac{\partial z}{\partial x} - i\,\frac{\omega}{U}\,z
          \quad\text{(harmonic motion } z\,e^{i\omega t}\text{, flow along +x)},

and the force on box j is q A_j Delta c_p,j along its unit normal n_j (up), at its quarter
chord: a positive angle of attack alpha gives w = alpha and a positive lift.

* **Steady** (the vortex lattice, VLM): horseshoe vortices on the quarter-chord lines, trailing
  to infinity (Katz & Plotkin, *Low-Speed Aerodynamics*, 2nd ed., 2001, section 10.4 and
  chapter 12), with the Prandtl-Glauert stretch x / beta, beta = sqrt(1 - M^2), for compressibility
  (Hedman, *Vortex lattice method for calculation of quasi steady state loadings on thin
  elastic wings*, FFA Report 105, 1965).
* **Unsteady** (the doublet lattice, DLM): acceleration-potential doublets on the quarter-chord
  lines with the subsonic kernel function (Albano & Rodden, AIAA J. 7(2), 1969, 279-285),
  the steady part from the vortex lattice and the oscillatory increment by the parabolic
  approximation of the kernel across each box with Laschka's integral approximation (Rodden,
  Giesing & Kalman, AGARD CP-80-71, 1971; Rodden, Taylor & McIntosh, J. Aircraft 35(5), 1998):
  the method of MSC Nastran's SOL 145. At k = 0 it is the vortex lattice.

Both come from PanelAero (DLR, BSD-3, its AICs validated against MSC Nastran; Voß,
*An Implementation of the Vortex Lattice and the Doublet Lattice Method*, DLR-IB-AE-GO-2020-137),
imported on first use (the ``aero`` extra); this module turns plain panel corners into its
inputs and folds half-models. The subsonic kernel holds for Mach 0 to 0.95: a higher Mach
number is refused (:data:`MACH_MAX`). The lattice converges as the boxes shrink: the
rule of thumb of the DLM is at least 12 boxes per wavelength, a box chord below
0.08 U / f (Rodden & Johnson, *MSC Nastran Aeroelastic Analysis User's Guide*, 1994).

Symmetric and antisymmetric half-models: only the right half (y >= 0) is given; its mirror
image (y -> -y, each box defined again from left to right, normals up) completes the
full surface, and with Q_RL the influence of the mirrored boxes on the given ones the
half-model's AIC is Q_RR + Q_RL (symmetric motion: the same z at mirror points) or
Q_RR - Q_RL (antisymmetric).
"""

from __future__ import annotations

import contextlib
import copy
import hashlib
import logging
import threading
from collections import OrderedDict
from collections.abc import Iterator
from dataclasses import dataclass
from functools import cached_property
from typing import Any, Literal

import numpy as np

from ..errors import ModelError, Problem

__all__ = [
    "AIC_CACHE_BYTES",
    "ASPECT_MAX",
    "MACH_MAX",
    "BoxAspectWarning",
    "PanelSet",
    "clear_aic_cache",
    "mach_problems",
    "steady_aic",
    "unsteady_aic",
]

MACH_MAX = 0.95
"""The highest Mach number of the subsonic vortex and doublet lattices."""

ASPECT_MAX = 4.0
"""The largest box aspect ratio (span / chord) without a warning: beyond it the lattice's
spanwise resolution of the loading (and the DLM's parabolic kernel fit across a box) are
poor (Rodden & Johnson, *MSC Nastran Aeroelastic Analysis User's Guide*, 1994, on box
layout)."""

Symmetry = Literal["none", "symmetric", "antisymmetric"]


class BoxAspectWarning(UserWarning):
    """Boxes with an aspect ratio (span / chord) above :data:`ASPECT_MAX`."""


@dataclass(frozen=True, eq=False)
class PanelSet:
    r"""Quadrilateral boxes of a lifting surface, by their corners.

    Parameters
    ----------
    corners : array (n, 4, 3) [m]
        Each box's corners (x along the flow, y to the right, z up), in PanelAero's and
        Nastran's CAERO1 order: 1 the inboard (left) leading edge, 2 the inboard trailing
        edge, 3 the outboard trailing edge, 4 the outboard leading edge. The side edges 1-2
        and 4-3 should lie along x; 1 to 4 runs left to right, so that the normal
        (p3 - p1) x (p4 - p2) points up.

    Notes
    -----
    The derived points follow PanelAero's ``aerogrid``: the vortex (doublet) line from a
    quarter of the inboard chord (P1) to a quarter of the outboard chord (P3), its midpoint
    (the sending point, where the box's force acts), the three-quarter-chord point at mid-span
    (the downwash point), the box centre, the mid-span chord, the area and the unit normal.
    """

    corners: np.ndarray

    def __post_init__(self) -> None:
        c = np.asarray(self.corners, dtype=float)
        if c.ndim != 3 or c.shape[1:] != (4, 3) or c.shape[0] == 0:
            raise ModelError(
                [Problem("corners", f"must be an array (n, 4, 3) (got shape {c.shape})")]
            )
        if not np.all(np.isfinite(c)):
            raise ModelError([Problem("corners", "must be finite")])
        object.__setattr__(self, "corners", c)
        if np.any(self.areas <= 0):
            raise ModelError(
                [Problem("corners", "every box needs a positive area (corners 1, 2, 3, 4)")]
            )

    @property
    def n(self) -> int:
        """Number of boxes."""
        return self.corners.shape[0]

    def _chordwise(self, fraction: float) -> tuple[np.ndarray, np.ndarray]:
        c = self.corners
        return (
            c[:, 0] + fraction * (c[:, 1] - c[:, 0]),
            c[:, 3] + fraction * (c[:, 2] - c[:, 3]),
        )

    @cached_property
    def vortex_ends(self) -> tuple[np.ndarray, np.ndarray]:
        """P1 and P3, the ends of the quarter-chord vortex (doublet) line, each (n, 3)."""
        return self._chordwise(0.25)

    @cached_property
    def force_points(self) -> np.ndarray:
        """The quarter-chord points at mid-span (n, 3) [m], where each box's force acts."""
        p1, p3 = self.vortex_ends
        return 0.5 * (p1 + p3)

    @cached_property
    def collocation_points(self) -> np.ndarray:
        """The three-quarter-chord points at mid-span (n, 3) [m], where w is imposed."""
        a, b = self._chordwise(0.75)
        return 0.5 * (a + b)

    @cached_property
    def centers(self) -> np.ndarray:
        """The half-chord points at mid-span (n, 3) [m]."""
        a, b = self._chordwise(0.5)
        return 0.5 * (a + b)

    @cached_property
    def _cross(self) -> np.ndarray:
        c = self.corners
        return np.cross(c[:, 2] - c[:, 0], c[:, 3] - c[:, 1])

    @cached_property
    def areas(self) -> np.ndarray:
        """Box areas (n,) [m^2]: half the cross product of the diagonals."""
        return 0.5 * np.linalg.norm(self._cross, axis=1)

    @cached_property
    def normals(self) -> np.ndarray:
        """Unit normals (n, 3), up for a box defined left to right."""
        return self._cross / (2 * self.areas[:, None])

    @cached_property
    def chords(self) -> np.ndarray:
        """Box chords at mid-span (n,) [m]."""
        c = self.corners
        return np.linalg.norm(0.5 * (c[:, 1] + c[:, 2]) - 0.5 * (c[:, 0] + c[:, 3]), axis=1)

    @property
    def widths(self) -> np.ndarray:
        """Box spans, area / chord (n,) [m]."""
        return self.areas / self.chords

    @property
    def aspect_ratios(self) -> np.ndarray:
        """Box aspect ratios, span / chord (n,)."""
        return self.widths / self.chords

    def mirrored(self) -> PanelSet:
        """The mirror image in the plane y = 0, each box again from left to right."""
        m = self.corners[:, [3, 2, 1, 0]].copy()  # outboard edge first: left to right
        m[..., 1] *= -1
        return PanelSet(m)

    def joined(self, other: PanelSet) -> PanelSet:
        """These boxes, then ``other``'s."""
        return PanelSet(np.concatenate([self.corners, other.corners]))

    def aerogrid(self) -> dict[str, Any]:
        """The ``aerogrid`` dictionary of PanelAero (fresh arrays: PanelAero scales some in
        place)."""
        p1, p3 = self.vortex_ends
        return {
            "offset_j": self.collocation_points.copy(),
            "offset_l": self.force_points.copy(),
            "offset_k": self.centers.copy(),
            "offset_P1": p1.copy(),
            "offset_P3": p3.copy(),
            "N": self.normals.copy(),
            "A": self.areas.copy(),
            "l": self.chords.copy(),
            "n": self.n,
        }


def mach_problems(mach: float, key: str = "mach") -> list[Problem]:
    """The rule of the subsonic lattices: 0 <= M <= 0.95 (:data:`MACH_MAX`)."""
    if not (np.isfinite(mach) and 0.0 <= mach <= MACH_MAX):
        return [
            Problem(
                key,
                f"must be from 0 to {MACH_MAX} for the subsonic vortex and doublet lattices "
                f"(got {mach:g})",
            )
        ]
    return []


def _check_mach(mach: float) -> None:
    problems = mach_problems(float(mach))
    if problems:
        raise ModelError(problems)


def _panelaero() -> tuple[Any, Any]:
    """PanelAero's VLM and DLM modules, leaving numpy's floating-point error state as it was
    (importing PanelAero's DLM sets ``np.seterr(all='ignore')`` for the whole process)."""
    state = np.geterr()
    try:
        from panelaero import DLM, VLM
    except ImportError as error:  # pragma: no cover - the extra is installed in the tests
        raise ImportError(
            "the vortex and doublet lattices need PanelAero: pip install 'aerovib[aero]'"
        ) from error
    finally:
        np.seterr(**state)
    return VLM, DLM


@contextlib.contextmanager
def _root_logger_kept() -> Iterator[None]:
    """The root logger left as the caller has it while PanelAero runs.

    PanelAero logs through the logging module's own functions (``logging.debug`` on every
    doublet-lattice call), and these configure the root logger when it has no handler
    (``logging.basicConfig``): after one lattice, a process printed every propagated record
    of its libraries (Dask's INFO lines in a sweep), and the user's own ``basicConfig`` did
    nothing. PanelAero's warnings still reach stderr, through Python's last-resort handler,
    as any unconfigured warning does.
    """
    root = logging.getLogger()
    if root.handlers:
        yield
        return
    handler = logging.lastResort or logging.NullHandler()
    root.addHandler(handler)
    try:
        yield
    finally:
        root.removeHandler(handler)


def _full(panels: PanelSet, symmetry: Symmetry) -> PanelSet:
    wide = panels.aspect_ratios > ASPECT_MAX
    if np.any(wide):
        import warnings

        warnings.warn(
            f"{int(wide.sum())} of {panels.n} boxes have an aspect ratio (span / chord) above "
            f"{ASPECT_MAX:g} (largest {panels.aspect_ratios.max():.3g}): refine along the span",
            BoxAspectWarning,
            stacklevel=3,
        )
    if symmetry not in ("none", "symmetric", "antisymmetric"):
        raise ModelError(
            [Problem("symmetry", f"must be none, symmetric or antisymmetric (got {symmetry!r})")]
        )
    return panels if symmetry == "none" else panels.joined(panels.mirrored())


def _fold(q: np.ndarray, n: int, symmetry: Symmetry) -> np.ndarray:
    """The half-model's AIC from the full one: Q_RR +- Q_RL."""
    if symmetry == "none":
        return q
    sign = 1.0 if symmetry == "symmetric" else -1.0
    return q[..., :n, :n] + sign * q[..., :n, n:]


def vlm_downwash(panels: PanelSet, mach: float = 0.0) -> np.ndarray:
    """The vortex lattice's downwash matrix A (n, n): w = A Delta c_p (so Q = -A^-1)."""
    _check_mach(mach)
    VLM, _ = _panelaero()
    # self-induced terms are 0/0, set to zero by PanelAero
    with np.errstate(all="ignore"), _root_logger_kept():
        a, _ = VLM.calc_Ajj(aerogrid=panels.aerogrid(), Ma=float(mach))
    return a


def steady_aic(panels: PanelSet, mach: float = 0.0, symmetry: Symmetry = "none") -> np.ndarray:
    r"""The vortex lattice's AIC, Delta c_p = Q w (module docstring).

    Parameters
    ----------
    panels : PanelSet
        The boxes (the right half with a half-model).
    mach : float
        Free-stream Mach number, 0 to 0.95 (Prandtl-Glauert).
    symmetry : {"none", "symmetric", "antisymmetric"}
        A full surface, or the right half of a surface symmetric about y = 0 in symmetric
        or antisymmetric motion.

    Returns
    -------
    numpy.ndarray
        Q (n, n), real.

    Examples
    --------
    A flat rectangular wing of aspect ratio 6 (semispan 3 m, chord 1 m; 4 x 8 boxes on the
    half wing) at a unit angle of attack: C_L = sum A Delta c_p / S.

    >>> x, y = np.meshgrid(np.linspace(0, 1, 5), np.linspace(0, 3, 9), indexing="ij")
    >>> grid = np.stack([x, y, 0 * x], axis=-1)
    >>> corners = np.stack([grid[:-1, :-1], grid[1:, :-1], grid[1:, 1:], grid[:-1, 1:]], 2)
    >>> p = PanelSet(corners.reshape(-1, 4, 3))
    >>> cp = steady_aic(p, 0.0, "symmetric") @ np.ones(p.n)
    >>> round(float(p.areas @ cp / p.areas.sum()), 3)
    4.377
    """
    full = _full(panels, symmetry)
    q = -np.linalg.inv(vlm_downwash(full, mach))
    return _fold(q, panels.n, symmetry)


def unsteady_aic(
    panels: PanelSet,
    mach: float,
    reduced_frequencies: Any,
    reference_semichord: float,
    symmetry: Symmetry = "none",
) -> np.ndarray:
    r"""The doublet lattice's AICs, Delta c_p = Q(k) w, at several reduced frequencies.

    Parameters
    ----------
    panels : PanelSet
        The boxes (the right half with a half-model).
    mach : float
        Free-stream Mach number, 0 to 0.95.
    reduced_frequencies : array_like (m,)
        k = omega b_ref / U, nonnegative (k = 0: the vortex lattice).
    reference_semichord : float [m]
        b_ref (PanelAero's frequency parameter is omega / U = k / b_ref).
    symmetry : {"none", "symmetric", "antisymmetric"}
        As :func:`steady_aic`.

    Returns
    -------
    numpy.ndarray
        Q (m, n, n), complex; w = -dz/dx - i (k / b_ref) z for harmonic z.

    Notes
    -----
    The steady vortex-lattice part, the geometry's, is computed once for all k (PanelAero's
    ``calc_Qjjs`` loop); each k adds the DLM's oscillatory increment and one inversion. The
    AICs are kept in the process (by geometry, symmetry, Mach and omega / U, within
    :data:`AIC_CACHE_BYTES`), so that a model rebuilt on the same boxes finds them again.
    """
    _check_mach(mach)
    k = np.atleast_1d(np.asarray(reduced_frequencies, dtype=float))
    if k.ndim != 1 or not np.all(np.isfinite(k)) or np.any(k < 0):
        raise ModelError([Problem("reduced_frequencies", "must be finite and nonnegative")])
    if not reference_semichord > 0:
        raise ModelError([Problem("reference_semichord", "must be positive")])
    geometry = hashlib.blake2b(np.ascontiguousarray(panels.corners).tobytes()).digest()
    keys = [(geometry, symmetry, float(mach), float(ki) / reference_semichord) for ki in k]
    out = np.empty((k.size, panels.n, panels.n), complex)
    missing = []
    for i, key in enumerate(keys):
        known = _AICS.get(key)
        if known is None:
            missing.append(i)
        else:
            out[i] = known
    if not missing:
        return out
    _, DLM = _panelaero()
    full = _full(panels, symmetry)
    grid = full.aerogrid()
    steady = vlm_downwash(full, mach)
    with np.errstate(all="ignore"), _root_logger_kept():
        for i in missing:
            a = steady.astype(complex)
            if k[i] > 0:
                a = a + DLM.calc_Ajj(
                    aerogrid=copy.deepcopy(grid),
                    Ma=float(mach),
                    k=float(k[i]) / reference_semichord,
                    method="parabolic",
                )
            out[i] = _fold(-np.linalg.inv(a), panels.n, symmetry)
            _AICS.put(keys[i], out[i].copy())
    return out


class _AicCache:
    """The doublet lattice's AICs computed in this process, by geometry, symmetry, Mach and
    omega / U: a model rebuilt with another structure, density or speed range (a sweep, a
    matched-point iteration back at a Mach number, a model updated to a test) finds them
    again. Least recently used first out, within :data:`AIC_CACHE_BYTES`."""

    def __init__(self, budget: int) -> None:
        self.budget, self.size = budget, 0
        self._items: OrderedDict[tuple, np.ndarray] = OrderedDict()
        self._lock = threading.Lock()

    def get(self, key: tuple) -> np.ndarray | None:
        with self._lock:
            value = self._items.get(key)
            if value is not None:
                self._items.move_to_end(key)
            return value

    def put(self, key: tuple, value: np.ndarray) -> None:
        if value.nbytes > self.budget:
            return
        with self._lock:
            if key in self._items:
                return
            self._items[key] = value
            self.size += value.nbytes
            while self.size > self.budget:
                _, old = self._items.popitem(last=False)
                self.size -= old.nbytes

    def clear(self) -> None:
        with self._lock:
            self._items.clear()
            self.size = 0


AIC_CACHE_BYTES = 256 * 2**20
"""The memory the AICs kept in a process may take (256 MiB: 1,000 boxes at 16 k)."""
_AICS = _AicCache(AIC_CACHE_BYTES)


def clear_aic_cache() -> None:
    """Forget the AICs kept in this process (benchmarks time the lattice from nothing)."""
    _AICS.clear()
