r"""The harmonic response of a continuous member to a point load, by modal superposition.

Forced response. A harmonic force F (or moment M_0, or torque) at x = a excites

.. math::

    w(x) = w_s(x) + \sum_n \phi_n(x)\,f_n\left[\frac{1}{\omega_n^2 - \Omega^2 +
    2 i \zeta \omega_n \Omega} - \frac{1}{\omega_n^2}\right],\qquad
    f_n = F \phi_n(a) + M_0 \phi_n'(a)

with mass-normalized modes phi_n (Rao, *Mechanical Vibrations*, 6th ed., section 8.5.4;
Meirovitch, *Fundamentals of Vibrations*, 2001, section 8.13). w_s is the exact static
deflection: the mode-acceleration form (Craig & Kurdila, *Fundamentals of Structural
Dynamics*, 2nd ed., section 14.5) whose truncated terms fall off like Omega^2 / omega_n^4,
so that a few dozen modes converge where the plain modal sum needs thousands (for a rod).
The static deflection under point loads is piecewise cubic (beam) or linear (rod), which
Hermite (linear) elements reproduce exactly: it comes from a small finite-element model with
a node at the load. A member with rigid-body modes has no static solution and takes the
plain sum. The convergence check compares the sum over all modes with the sum over half
of them.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Annotated, Any, Literal

import numpy as np
import scipy.sparse.linalg as spla
from pydantic import Field

from ..budget import require_memory
from ..errors import ModelError, Problem
from ..schema import analysis
from ..units import quantity
from .basis import _basis, _method_problems
from .fem import Attachment
from .member import Member
from .member_results import MemberResponse

__all__ = ["MemberResponse", "response"]


def _static(system: Member, position: float, force: float, moment: float) -> Any:
    """The exact static deflection under the point load (a FE model with a node there)."""
    if not hasattr(system, "fe_model"):
        return None
    model = system.fe_model(64, False, extra=(Attachment(position),))
    if model.rigid_body_modes:
        return None
    load = np.zeros(model.nodes.size * model.dofs_per_node)
    node = int(np.argmin(np.abs(model.nodes - position)))
    load[model.dofs_per_node * node] += force
    if model.dofs_per_node == 2:
        load[2 * node + 1] += moment
    u = np.zeros_like(load)
    u[model.free] = spla.spsolve(model.stiffness.tocsc(), load[model.free])
    return lambda x: model.interpolate(u[:, None], x)[0]


def _response_problems(system: Member, settings: Mapping[str, Any]) -> list[Problem]:
    """The load of this kind of member, one frequency or a range, positions on the member."""
    problems = []
    get = settings.__getitem__
    force, moment, torque = get("force"), get("moment"), get("torque")
    frequency, low, high = get("frequency"), get("frequency_min"), get("frequency_max")
    shaft = system.kind == "shaft"
    if shaft and force:
        problems.append(Problem("force", "is not used by a shaft (give torque)"))
    if not shaft and torque:
        problems.append(Problem("torque", f"is for shafts; a {system.kind} takes force"))
    if system.kind != "beam" and moment:
        problems.append(Problem("moment", f"is for beams; a {system.kind} takes force"))
    load = torque if shaft else force
    if not load and not moment:
        problems.append(Problem("torque" if shaft else "force", "give a nonzero load"))
    if frequency is not None and (low is not None or high is not None):
        problems.append(Problem("frequency", "give frequency or frequency_min/max, not both"))
    if frequency is None and high is None:
        problems.append(Problem("frequency", "is required (or frequency_min and frequency_max)"))
    if high is not None and (low or 0.0) >= high:
        problems.append(Problem("frequency_max", "must exceed frequency_min"))
    length = system.total_length
    for key in ("position", "response_position"):
        x = get(key)
        if x is not None and x > length * (1 + 1e-12):
            problems.append(Problem(key, f"must lie on the member, 0 to {length:g} m (got {x:g})"))
    problems += _method_problems(system, get("method"), get("elements"), None, False)
    modes, points = get("modes") or 2000, 1 if frequency is not None else get("points")
    samples = get("samples") + 1
    try:  # complex sums over modes x frequencies, responses over frequencies x samples
        what = f"{modes:,} modes at {points:,} frequencies and {samples:,} positions"
        require_memory(16 * 4 * points * (modes + samples), what, "points")
    except ModelError as error:
        problems += error.problems
    from .analysis import _memory_problems  # the modes' memory rule (analysis imports this module)

    fem = get("method") == "fem"
    return problems + _memory_problems(system, modes, samples, "modes", fem, nodal=False)


@analysis(check=_response_problems)
def response(
    system: Member,
    *,
    frequency: quantity("frequency", "nonnegative") | None = None,
    frequency_min: quantity("frequency", "nonnegative") | None = None,
    frequency_max: quantity("frequency", "positive") | None = None,
    points: Annotated[int, Field(ge=2, le=100_000)] = 400,
    force: quantity("force") = 0.0,
    moment: quantity("torque") = 0.0,
    torque: quantity("torque") = 0.0,
    position: quantity("length", "nonnegative") | None = None,
    response_position: quantity("length", "nonnegative") | None = None,
    damping_ratio: Annotated[float, Field(ge=0, lt=1)] = 0.0,
    modes: Annotated[int, Field(ge=1, le=20_000)] | None = None,
    method: Literal["analytic", "fem"] | None = None,
    elements: Annotated[int, Field(ge=1, le=5_000_000)] | None = None,
    samples: Annotated[int, Field(ge=2, le=10_001)] = 101,
) -> MemberResponse:
    """Steady response to a harmonic point force (moment, torque), by modal superposition.

    Parameters
    ----------
    system : String, Rod, Shaft or Beam
    frequency : float or str [rad/s], optional
        One forcing frequency; or a sweep from ``frequency_min`` to ``frequency_max``.
    frequency_min, frequency_max : float or str [rad/s], optional
    points : int
        Frequencies in a sweep.
    force : float or str [N]
        Transverse (string, beam) or axial (rod) force amplitude.
    moment : float or str [N m]
        Bending moment amplitude (beam).
    torque : float or str [N m]
        Torque amplitude (shaft).
    position : float or str [m], optional
        Where the load acts; default the free end x = L if it is free, else mid-span.
    response_position : float or str [m], optional
        The point of the FRF; default the load position.
    damping_ratio : float
        Modal damping ratio zeta, the same for every mode.
    modes : int, optional
        Modes in the sum; default every mode up to 4 times the highest forcing frequency
        (at least 40).
    method : {"analytic", "fem"}, optional
    elements : int, optional
        Finite elements (method = "fem").
    samples : int
        Positions where the response is sampled.

    Returns
    -------
    MemberResponse
    """
    shaft = system.kind == "shaft"
    load = torque if shaft else force
    length = system.total_length
    if frequency is not None:
        omega = np.array([frequency])
    else:
        omega = np.linspace(frequency_min or 0.0, frequency_max, points)
    if position is None:
        position = length if system.ends()[1] in ("free", "sliding") else length / 2
    if response_position is None:
        response_position = position

    count = modes or 40
    if elements is None and (method == "fem" or system.analytic_reason() is not None):
        elements = 400  # one mesh (the modes' errors matter less than the truncation here)
    while True:
        basis = _basis(system, count, method, elements, None, False)
        if modes or basis.omega[-1] >= 4 * omega.max() or count >= 2000:
            break
        count *= 2
    if basis.rigid and omega.min() == 0:
        key = "frequency" if frequency is not None else "frequency_min"
        raise ModelError(
            Problem(key, "must be above 0: the member has rigid-body modes (no static solution)")
        )
    n = basis.omega.size
    x = np.linspace(0.0, length, samples)
    at = np.array([position])
    f_n = load * basis.shape(at)[:, 0] + moment * basis.slope(at)[:, 0]
    where = np.concatenate([x, [response_position]])
    shapes = basis.shape(where)  # (modes, points)
    static = _static(system, position, load, moment) if basis.rigid == 0 else None
    w2 = basis.omega**2

    def superpose(k: int) -> np.ndarray:
        denom = (
            w2[:k, None]
            - omega[None, :] ** 2
            + 2j * damping_ratio * basis.omega[:k, None] * omega[None, :]
        )
        with np.errstate(divide="ignore", invalid="ignore"):
            h = 1.0 / denom
            if static is not None:
                h = h - 1.0 / w2[:k, None]
        out = np.einsum("mp,m,mf->fp", shapes[:k], f_n[:k], h)
        if static is not None:
            out = out + static(where)[None, :]
        return out

    full = superpose(n)
    half = superpose(max(1, n // 2))
    scale = np.nanmax(np.abs(full)) if np.any(np.isfinite(full)) else 1.0
    with np.errstate(invalid="ignore"):
        change = np.abs(full - half)
        trunc = float(np.nanmax(change[np.isfinite(change)]) / scale) if scale else 0.0
    phase = -np.angle(full)
    return MemberResponse(
        frequency_rad_s=omega,
        frequency_hz=omega / (2 * math.pi),
        load_position=position,
        positions=x,
        amplitude=np.abs(full[:, :-1]),
        phase=phase[:, :-1],
        response_position=response_position,
        response_amplitude=np.abs(full[:, -1]),
        response_phase=phase[:, -1],
        modes_used=n,
        truncation_error=trunc,
        static_correction=static is not None,
        natural_frequencies_rad_s=basis.omega,
        unit=system.dimension_unit,
    )
