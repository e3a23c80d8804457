r"""What the flutter and response solvers need of an aeroelastic model, in any coordinates.

:class:`Aerodynamics` is the generalized aerodynamic matrix Q(k) per unit dynamic pressure
(f = q Q(k) x in harmonic motion, k = omega b / U); :class:`AeroelasticSystem` joins it to the
structural matrices, M x'' + C x' + K x = q Q(k) x: the one plant that the flutter sweeps
(:mod:`aerovib.aero.sweeps`), the random response (:mod:`aerovib.aero.random`) and the
aeroservoelastic model (:mod:`aerovib.aero.servo`) work on. Every model of
:class:`aerovib.aero.model.AeroelasticModel` builds one (``aeroelastic_system``).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import scipy.linalg

from ..units import quantity

__all__ = [
    "Aerodynamics",
    "AeroelasticSystem",
    "StructuralDamping",
    "hysteretic_damping",
    "k_grid",
    "with_structural_damping",
]


@dataclass(frozen=True, eq=False)
class Aerodynamics:
    """Generalized aerodynamic forces f = q Q(k) x, per unit dynamic pressure.

    Parameters
    ----------
    matrix : callable
        ``matrix(k)`` with ``k`` an array of shape (m,) returns Q, complex, shape (m, n, n).
    polynomial : (A0, A1, A2), optional
        When Q = A0 + p A1 + p^2 A2 exactly, with p = s b / U (then Q(k) = A0 + ik A1 -
        k^2 A2): the p method can use it.
    label : str
        A name for reports (``"Theodorsen"``).
    apparent_mass : array (n, n), optional
        A2 = -lim Q(k) / k^2 as k -> oo: the still-air added mass is -rho b^2 A2 / 2, the
        limit of the aerodynamic forces as U -> 0 at a fixed frequency. Default: A2 of
        ``polynomial``, else estimated from Q(1e7).
    """

    matrix: Callable[[np.ndarray], np.ndarray]
    polynomial: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None
    label: str = ""
    apparent_mass: np.ndarray | None = None

    def still_air(self) -> np.ndarray:
        """A2, the apparent-mass matrix (see ``apparent_mass``)."""
        if self.apparent_mass is not None:
            return np.asarray(self.apparent_mass, dtype=float)
        if self.polynomial is not None:
            return self.polynomial[2]
        big = 1e7
        return -self(np.array([big]))[0].real / big**2

    @classmethod
    def from_polynomial(cls, a0: Any, a1: Any, a2: Any, label: str = "") -> Aerodynamics:
        """Aerodynamics Q(p) = A0 + p A1 + p^2 A2 (real matrices)."""
        a0, a1, a2 = (np.asarray(a, dtype=float) for a in (a0, a1, a2))

        def matrix(k: np.ndarray) -> np.ndarray:
            k = np.asarray(k, dtype=float)[..., None, None]
            return a0 + 1j * k * a1 - k**2 * a2

        return cls(matrix, (a0, a1, a2), label)

    def __call__(self, k: Any) -> np.ndarray:
        return self.matrix(np.atleast_1d(np.asarray(k, dtype=float)))


@dataclass(frozen=True, eq=False)
class AeroelasticSystem:
    """M x'' + C x' + K x = q Q(k) x: what the flutter solver needs, in any coordinates.

    Parameters
    ----------
    mass, stiffness : array (n, n)
        Structural mass (positive definite) and stiffness matrices.
    aerodynamics : Aerodynamics
        Q(k).
    semichord : float [m]
        The reference length b of k = omega b / U.
    air_density : float [kg/m^3]
    damping : array (n, n), optional
        Structural viscous damping C.
    coordinates : tuple of str
        Names of the coordinates x.
    scales : array (n,), optional
        Typical sizes of the coordinates, so that mode shapes are compared (MAC) in
        comparable units: ``(b, 1)`` for plunge [m] and pitch [rad].
    reference_frequency : float [rad/s], optional
        omega_ref of the speed ratio U / (b omega_ref); default the highest in-vacuo one.
    mode_names : tuple of str, optional
        A name per in-vacuo mode (lowest first).
    hysteretic : array (n, n), optional
        Structural (hysteretic) damping G: the stiffness is K + iG in harmonic motion
        (:func:`hysteretic_damping`); the k method takes it as it is, the p-k method as the
        equivalent viscous damping G / omega at the root's frequency.
    """

    mass: np.ndarray
    stiffness: np.ndarray
    aerodynamics: Aerodynamics
    semichord: float
    air_density: float
    damping: np.ndarray | None = None
    coordinates: tuple[str, ...] = ()
    scales: np.ndarray | None = None
    reference_frequency: float | None = None
    mode_names: tuple[str, ...] = ()
    hysteretic: np.ndarray | None = None
    _cache: dict = field(default_factory=dict, repr=False)

    @property
    def n(self) -> int:
        return self.mass.shape[0]

    @property
    def damping_matrix(self) -> np.ndarray:
        return np.zeros((self.n, self.n)) if self.damping is None else np.asarray(self.damping)

    @property
    def coordinate_scales(self) -> np.ndarray:
        return np.ones(self.n) if self.scales is None else np.asarray(self.scales, dtype=float)

    def vacuum_modes(self) -> tuple[np.ndarray, np.ndarray]:
        """In-vacuo natural frequencies [rad/s] (ascending) and mode shapes (columns)."""
        if "modes" not in self._cache:
            w2, phi = scipy.linalg.eigh(self.stiffness, self.mass)
            self._cache["modes"] = (np.sqrt(np.clip(w2, 0, None)), phi)
        return self._cache["modes"]

    @property
    def still_air_mass(self) -> np.ndarray:
        """M - rho b^2 A2 / 2: the structure with the air's apparent mass (the U -> 0 limit)."""
        a2 = self.aerodynamics.still_air()
        return self.mass - 0.5 * self.air_density * self.semichord**2 * a2

    def still_air_modes(self) -> tuple[np.ndarray, np.ndarray]:
        """Natural frequencies [rad/s] and mode shapes at U -> 0 (apparent mass included).

        The sweeps start from these: at a small speed the forces keep the apparent mass
        (q k^2 = rho omega^2 b^2 / 2), so a light structure is far from its in-vacuo modes.
        """
        if "still" not in self._cache:
            w2, phi = scipy.linalg.eigh(self.stiffness, self.still_air_mass)
            self._cache["still"] = (np.sqrt(np.clip(w2, 0, None)), phi)
        return self._cache["still"]

    @property
    def omega_ref(self) -> float:
        return self.reference_frequency or float(self.vacuum_modes()[0][-1])

    @property
    def names(self) -> list[str]:
        return list(self.mode_names) or [f"mode {j + 1}" for j in range(self.n)]

    def _minv(self, still: bool = False) -> np.ndarray:
        key = "minv_still" if still else "minv"
        if key not in self._cache:
            self._cache[key] = np.linalg.inv(self.still_air_mass if still else self.mass)
        return self._cache[key]

    def _reference_shapes(self) -> np.ndarray:
        """Still-air mode shapes, scaled, one row per mode: where the tracking starts."""
        return (self.still_air_modes()[1] / self.coordinate_scales[:, None]).T.astype(complex)


def hysteretic_damping(
    mass: np.ndarray, stiffness: np.ndarray, g: float | Any
) -> np.ndarray | None:
    """G with K + iG = sum_j (1 + i g_j) omega_j^2 M phi_j phi_j^T M: the structural
    (hysteretic) damping g_j of every in-vacuo mode (Bisplinghoff, Ashley & Halfman,
    *Aeroelasticity*, 1955, chapter 9; H&P chapter 5). One number g gives G = g K.

    Returns None when every g_j is zero.
    """
    g_j = np.atleast_1d(np.asarray(g, dtype=float))
    if not np.any(g_j):
        return None
    if g_j.size == 1:
        return float(g_j[0]) * np.asarray(stiffness, dtype=float)
    w2, phi = scipy.linalg.eigh(stiffness, mass)
    if g_j.size != w2.size:
        raise ValueError(f"structural_damping needs one value per mode ({w2.size})")
    mp = mass @ phi
    return (mp * (g_j * w2)) @ mp.T


def k_grid(system: AeroelasticSystem, speed_min: float, speed_max: float, points: int):
    """Reduced frequencies of a k-method sweep, decreasing: from the highest still-air mode
    at the lowest speed (max(speed_min, speed_max / 50)) to the lowest mode at twice
    ``speed_max``. Points outside the speeds are left out of the curves
    (:func:`solve_flutter`)."""
    w = system.still_air_modes()[0]
    b = system.semichord
    lo = max(speed_min, speed_max / 50)
    return np.geomspace(2 * w[-1] * b / lo, 0.5 * max(w[0], 1e-3 * w[-1]) * b / speed_max, points)


StructuralDamping = (
    quantity("dimensionless", "nonnegative") | list[quantity("dimensionless", "nonnegative")]
)
"""``structural_damping``: g of every mode, or one g per in-vacuo mode."""


def with_structural_damping(system: AeroelasticSystem, g: float | list[float]) -> AeroelasticSystem:
    """``system`` with the hysteretic damping G of g (:func:`hysteretic_damping`)."""
    hysteretic = hysteretic_damping(system.mass, system.stiffness, g)
    return system if hysteretic is None else dataclasses.replace(system, hysteretic=hysteretic)
