r"""Refinement to an accuracy: a wing's flutter point, divergence pressure and random-response
RMS values on a sequence of finer models (modes doubled, or the element length halved), with
a Richardson error estimate that bounds the truncation error of the model's own result.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass, fields
from typing import TYPE_CHECKING, Any

import numpy as np
import scipy.linalg

from .aerodynamics import Aerodynamics, AeroelasticSystem, with_structural_damping
from .sweeps import flutter_point
from .wing_structure import (
    ASSUMED_MODES,
    FE_MODES,
    _modal_damping,
    _mode_names,
    _reference_frequency,
)

if TYPE_CHECKING:
    from .wing import Wing

__all__ = [
    "ACCURACY",
    "ASSUMED_MAX",
    "Refinement",
    "extrapolate",
    "mesh_roundoff",
    "refine_divergence",
    "refine_flutter",
    "wing_flutter_result",
]

ACCURACY = 1e-6
"""Default relative accuracy of the flutter and divergence results (``accuracy``)."""

SAFETY = 2.0
"""The error estimate is SAFETY times the Richardson correction |extrapolated - finest|."""

RATES = (1.0, 4.0)
"""Bounds of the observed convergence rate (in halvings of the mode spacing or the element
length): below 1 the sequence is not yet asymptotic, above 4 round-off sets the differences."""

MESH_RATE = 2.0
"""The rate assumed from two meshes (finite elements; 3 to 4 is observed): a lower rate than
the true one overestimates the error, so the estimate stays a bound."""

ASSUMED_MAX = 40
"""Most assumed modes of either kind (``modes``)."""


def mesh_roundoff(elements: int) -> float:
    """Relative round-off of a flutter point on every DOF of a mesh: 1e-8 (elements / 80)^4.

    The stiffness grows like h^-4 against the mass, and so does the round-off of the
    Newton solution: observed 1e-10 to 2.4e-9 at 40 to 160 elements (against the exact
    transfer-matrix flutter point, tests/aero/test_wing_fe.py) and 6e-8 at 320; this bound
    enters the error estimate, so that refinement stops where round-off takes over.
    """
    return 1e-8 * (elements / 80.0) ** 4


@dataclass(frozen=True)
class Refinement:
    """A result on a sequence of finer models, with its Richardson extrapolation.

    ``values`` are on models each twice as fine as the one before (modes doubled, or the
    element length halved); the observed rate p = log2(|v_1 - v_0| / |v_2 - v_1|) of the
    last three (bounded by :data:`RATES`; with two values :data:`MESH_RATE` for meshes, 1
    for modes) gives v_oo = v_n + (v_n - v_n-1) / (2^p - 1) and the error estimate of the
    finest, SAFETY |v_oo - v_n| (Richardson; Roache, *Verification and Validation in
    Computational Science and Engineering*, 1998, chapter 5, the grid convergence index).
    """

    values: list[float]
    extrapolated: float
    error_estimate: float
    rate: float
    levels: list[dict]

    @property
    def value(self) -> float:
        return self.values[-1]


def extrapolate(values: list[float], mesh: bool) -> tuple[float, float, float]:
    """(extrapolated value, error estimate of the last value, rate) (:class:`Refinement`)."""
    v = [float(x) for x in values]
    if len(v) < 2:
        return v[-1], math.inf, math.nan
    d = v[-1] - v[-2]
    p = MESH_RATE if mesh else RATES[0]
    if len(v) >= 3:
        d0 = v[-2] - v[-3]
        p = math.log2(abs(d0) / abs(d)) if d and d0 else RATES[1]
        p = min(max(p, RATES[0]), RATES[1])
    correction = d / (2.0**p - 1.0)
    return v[-1] + correction, SAFETY * abs(correction), p


def _finer(wing: Wing) -> Wing | None:
    """The wing with its element length halved (FE) or its assumed modes of both kinds
    doubled (None past 2000 elements or :data:`ASSUMED_MAX` modes)."""
    if wing.finite_elements:
        e = 2 * wing.mesh_elements
        return None if e > 2000 else dataclasses.replace(wing, elements=e)
    nb, nt = wing.modes or ASSUMED_MODES
    if 2 * max(nb, nt) > ASSUMED_MAX:  # only whole doublings keep the Richardson ratio
        return None
    return dataclasses.replace(wing, modes=(2 * nb, 2 * nt))


def _level(wing: Wing, **values: Any) -> dict[str, Any]:
    if wing.finite_elements:
        return {"elements": wing.mesh_elements, "every_dof": True, **values}
    nb, nt = wing.modes or ASSUMED_MODES
    return {"bending_modes": nb, "torsion_modes": nt, **values}


def _lift(x: np.ndarray, counts: tuple[int, int], finer: tuple[int, int]) -> np.ndarray:
    """Assumed-mode coordinates on more modes (the new ones zero)."""
    out = np.zeros(sum(finer), complex)
    out[: counts[0]] = x[: counts[0]]
    out[finer[0] : finer[0] + counts[1]] = x[counts[0] :]
    return out


def _per_mode(g: float | list[float], n: int) -> float | list[float]:
    """Structural damping on a model with n modes: a list is extended by its last value."""
    if isinstance(g, list | tuple) and len(g) < n:
        return [*g, *[g[-1]] * (n - len(g))]
    return g


def refine_flutter(
    wing: Wing,
    speed: float,
    frequency: float,
    shape: np.ndarray,
    accuracy: float,
    structural_damping: float | list[float] = 0.0,
    **aerodynamics: Any,
) -> Refinement | None:
    """The flutter point (U, omega, the modal shape) of ``wing`` on finer models until its
    error estimate is within ``accuracy`` (relative), by Newton's method from the coarser
    model's point (:func:`aerovib.aero.flutter.flutter_point`).

    Finite elements: every DOF of the mesh (no modal truncation), then meshes of half the
    element length. Assumed modes: the model itself, then twice the modes of each kind.
    None when Newton's method fails on the first finer model.
    """
    values, levels = [], []
    u, w = speed, frequency
    mesh = wing.finite_elements
    current: Wing | None = wing
    x = np.asarray(shape, dtype=complex)
    if not mesh:
        values.append(u)
        levels.append(_level(wing, flutter_speed=u, flutter_frequency_rad_s=w))
        current = _finer(wing)
    estimate = (math.inf, math.inf, math.nan)
    while current is not None:
        if mesh:
            system = current.full_system(structural_damping, **aerodynamics)
            start = current.basis.vectors[3:] @ np.asarray(shape, dtype=complex)
        else:
            system = with_structural_damping(
                current.aeroelastic_system(**aerodynamics),
                _per_mode(structural_damping, current.n),
            )
            previous = levels[-1]["bending_modes"], levels[-1]["torsion_modes"]
            start = _lift(x, previous, current.modes)
        found = flutter_point(system, u, w, start)
        if found is None:
            break
        u, w, x = found
        values.append(u)
        levels.append(_level(current, flutter_speed=u, flutter_frequency_rad_s=w))
        if len(values) >= 2:
            estimate = extrapolate(values, mesh)
            if mesh:  # the round-off of the finest mesh bounds the estimate from below
                floor = mesh_roundoff(current.mesh_elements) * abs(u)
                estimate = (estimate[0], max(estimate[1], floor), estimate[2])
            if len(values) >= (2 if mesh else 3) and estimate[1] <= accuracy * abs(u):
                break
            if mesh and floor > accuracy * abs(u):  # finer meshes only add round-off
                break
        current = _finer(current)
    if len(values) < 2:
        return None
    return Refinement(values, *estimate, levels)


def refine_divergence(wing: Wing, accuracy: float) -> Refinement | None:
    """The lowest divergence pressure q_D on finer static models (:func:`_finer`) until its
    error estimate is within ``accuracy`` (relative); None without divergence."""
    values, levels = [], []
    mesh = wing.finite_elements
    current: Wing | None = wing
    estimate = (math.inf, math.inf, math.nan)
    while current is not None:
        q = current.divergence_dynamic_pressure()
        if q is None:
            break
        values.append(q)
        levels.append(_level(current, divergence_dynamic_pressure=q))
        if len(values) >= 2:
            estimate = extrapolate(values, mesh)
            if len(values) >= (2 if mesh else 3) and estimate[1] <= accuracy * q:
                break
        current = _finer(current)
    if not values:
        return None
    if len(values) < 2:
        return Refinement(values, values[-1], math.inf, math.nan, levels)
    return Refinement(values, *estimate, levels)


def _subsystem(full: AeroelasticSystem, wing: Wing, idx: np.ndarray) -> AeroelasticSystem:
    """The Ritz model on the coordinates ``idx`` (nested bases)."""
    m = full.mass[np.ix_(idx, idx)]
    k = full.stiffness[np.ix_(idx, idx)]
    w2, phi = scipy.linalg.eigh(k, m)
    aero = full.aerodynamics
    poly = aero.polynomial
    sub = Aerodynamics(
        lambda kk: aero.matrix(kk)[:, idx][:, :, idx],
        tuple(p[np.ix_(idx, idx)] for p in poly) if poly is not None else None,
        aero.label,
        apparent_mass=aero.still_air()[np.ix_(idx, idx)],
    )
    names = _mode_names(*wing.strain_energies(phi, idx))
    w = np.sqrt(np.clip(w2, 0, None))
    return AeroelasticSystem(
        mass=m,
        stiffness=k,
        damping=_modal_damping(m, w, phi, wing.damping_ratio),
        aerodynamics=sub,
        semichord=full.semichord,
        air_density=full.air_density,
        coordinates=tuple(np.asarray(full.coordinates)[idx]),
        scales=full.coordinate_scales[idx],
        reference_frequency=_reference_frequency(w, names),
        mode_names=tuple(names),
        hysteretic=None if full.hysteretic is None else full.hysteretic[np.ix_(idx, idx)],
    )


def wing_flutter_result(
    wing: Wing, result: Any, full: AeroelasticSystem, settings: Mapping[str, Any]
) -> Any:
    """The wing's flutter result from the sweep's ``result`` on its modes (``full``): the
    flutter point polished by Newton's method and refined on finer models to ``accuracy``
    (:func:`refine_flutter`), the flutter speed with fewer modes (``convergence``), the
    flutter mode along the span."""
    from .flutter import FlutterResult
    from .wing_results import WingFlutterResult

    system = wing
    accuracy = ACCURACY if settings.get("accuracy") is None else settings["accuracy"]
    convergence = settings.get("convergence") is not False
    structural_damping = settings.get("structural_damping", 0.0)
    aerodynamics = settings["aerodynamics"]
    apparent_mass, theodorsen_function = settings["apparent_mass"], settings["theodorsen_function"]
    q_d = system.refined_divergence(accuracy)
    onset = next(
        (c for c in result.crossings if c["type"] == "flutter" and c["direction"] == "unstable"),
        None,
    )
    refined = point = None
    if onset is not None and not onset.get("at_speed_min"):
        # the sweep's crossing polished by Newton's method on the same model (the p-k
        # tolerance in k leaves ~1e-7 in U), then refined on finer models
        point = flutter_point(
            full,
            result.flutter_speed,
            result.flutter_frequency_rad_s,
            np.asarray(result.flutter_mode_shape),
        )
    if point is not None:
        aero = {
            "model": aerodynamics,
            "apparent_mass": apparent_mass,
            "theodorsen_function": theodorsen_function,
        }
        refined = refine_flutter(system, *point, accuracy, structural_damping, **aero)
    table = []
    if convergence and point is not None:
        for idx in system.basis.subsets():  # Newton from the full model's point
            sub = _subsystem(full, system, idx)
            found = flutter_point(sub, point[0], point[1], point[2][idx])
            table.append(_convergence_row(system, idx, sub.mode_names, found))
    table.append(_convergence_row(system, np.arange(system.n), full.mode_names, point))
    change = None
    if len(table) > 1 and table[-1]["flutter_speed"] and table[-2]["flutter_speed"]:
        change = abs(table[-1]["flutter_speed"] / table[-2]["flutter_speed"] - 1)
    y = np.linspace(0.0, system.semispan, 41)
    deflection = twist = None
    if result.flutter_mode_shape is not None:
        deflection, twist = system.shapes(np.asarray(result.flutter_mode_shape), y)
        size = max(np.max(np.abs(deflection)) / system.reference_semichord, np.max(np.abs(twist)))
        deflection, twist = deflection / size, twist / size
    base = {f.name: getattr(result, f.name) for f in fields(FlutterResult)}
    modal = float(point[0]) if point is not None else result.flutter_speed
    if refined is not None:  # the flutter point of the finest model
        u, omega = refined.value, refined.levels[-1]["flutter_frequency_rad_s"]
        base |= {
            "flutter_speed": u,
            "flutter_speed_ratio": u / result.reference_speed,
            "flutter_dynamic_pressure": 0.5 * system.air_density * u * u,
            "flutter_frequency_rad_s": omega,
            "flutter_frequency_hz": omega / (2 * math.pi),
            "flutter_frequency_ratio": omega / result.reference_frequency_rad_s,
            "reduced_frequency": omega * result.semichord / u,
        }
    return WingFlutterResult(
        **base,
        modal_flutter_speed=modal,
        flutter_speed_error_estimate=refined.error_estimate if refined else None,
        flutter_speed_extrapolated=refined.extrapolated if refined else None,
        convergence_rate=refined.rate if refined else None,
        accuracy=accuracy,
        accuracy_met=bool(refined.error_estimate <= accuracy * refined.value) if refined else None,
        refinement=refined.levels if refined else [],
        divergence_speed_error_estimate=(
            result.divergence_speed * q_d.error_estimate / (2 * q_d.value)
            if q_d and result.divergence_speed is not None
            else None
        ),
        structure=system.structure,
        bending_modes=system.bending_modes,
        torsion_modes=system.torsion_modes,
        positions=y,
        flutter_deflection=deflection,
        flutter_twist=twist,
        convergence=table,
        convergence_change=change,
    )


def _convergence_row(
    wing: Wing, idx: np.ndarray, names: tuple[str, ...], point: tuple | None
) -> dict[str, Any]:
    bending, torsion = wing.basis.counts(idx, list(names))
    return {
        "modes": len(names),
        "bending_modes": bending,
        "torsion_modes": torsion,
        "flutter_speed": None if point is None else float(point[0]),
        "flutter_frequency_rad_s": None if point is None else float(point[1]),
    }


def finer_modes(wing: Wing) -> Wing | None:
    """The wing with twice its modes: assumed modes of both kinds doubled (up to 40), or twice
    the coupled FE modes (up to the mesh's DOFs); None when there are no more."""
    if wing.finite_elements:
        n = 2 * (wing.modes or FE_MODES)
        return None if n > min(60, 4 * wing.mesh_elements) else dataclasses.replace(wing, modes=n)
    nb, nt = wing.modes or ASSUMED_MODES
    if 2 * max(nb, nt) > ASSUMED_MAX:
        return None
    return dataclasses.replace(wing, modes=(2 * nb, 2 * nt))


def estimate_rms(wing: Wing, analyse: Any, accuracy: float | None = None) -> Any:
    """The response of ``wing`` with error estimates: 2 |rms_2n - rms_n| per output, from the
    same analysis with twice the modes (:func:`_finer_modes`). The error of the n-mode value
    is |rms_n - rms_2n| (1 + 1 / (2^p - 1)) for convergence like n^-p, within the estimate
    for any p >= 1 (the modal truncation of displacements and of loads by force summation
    converges faster than 1/n).

    With ``accuracy``, the modes are doubled (each finer run serving as the next coarse one)
    until every estimate is at most ``accuracy`` times its RMS or no finer model exists."""
    result = analyse(wing)
    finer = finer_modes(wing)
    if finer is None:  # no estimate, so an accuracy asked for is not shown to be met
        return dataclasses.replace(
            result, accuracy=accuracy, accuracy_met=None if accuracy is None else False
        )
    while True:
        fine = analyse(finer)
        estimates = {name: 2.0 * abs(fine.rms[name] - v) for name, v in result.rms.items()}
        met = accuracy is not None and all(
            e <= accuracy * abs(result.rms[name]) for name, e in estimates.items()
        )
        further = finer_modes(finer)
        if accuracy is None or met or further is None:
            break
        wing, result, finer = finer, fine, further
    return dataclasses.replace(
        result,
        rms_error_estimates=estimates,
        estimate_modes=finer.n,
        accuracy=accuracy,
        accuracy_met=None if accuracy is None else bool(met),
    )
