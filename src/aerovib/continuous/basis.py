"""A modal basis of a member, whatever its source (closed form or finite elements), and the
checks on the settings that choose it: the method and the mesh."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import Problem
from .fem import ROUNDOFF_LIMIT, ConvergedModes, converged_modes, roundoff_estimate, single_mesh
from .member import Member

# -- a modal basis, whatever its source ----------------------------------------------------


@dataclass(frozen=True)
class _Basis:
    omega: np.ndarray
    shape: Any  # shape(x) -> (modes, points)
    slope: Any
    method: str
    beta: np.ndarray | None = None
    errors: np.ndarray | None = None
    meshes: list[int] | None = None
    rigid: int = 0
    nodes: Any = None  # nodes(i) -> positions (closed form), else found from samples
    pairs: Any = None  # pairs(index, x) -> mode index[i] at x[i]


def _method_problems(
    system: Member, method: str | None, elements: int | None, tolerance: float | None, lumped: bool
) -> list[Problem]:
    """``method = "analytic"``: a closed form exists, and no finite-element settings."""
    if method != "analytic":
        return []
    given = (("elements", elements), ("tolerance", tolerance), ("mass_matrix", lumped))
    bad = [key for key, v in given if v]
    if bad:
        return [Problem(bad[0], "is used only with method = 'fem'")]
    reason = system.analytic_reason()
    if reason is not None:
        return [Problem("method", f"'analytic': {reason}; use method = 'fem'")]
    return []


def _basis(
    system: Member,
    count: int,
    method: str | None,
    elements: int | None,
    tolerance: float | None,
    lumped: bool,
) -> _Basis:
    reason = system.analytic_reason()
    if method is None:
        method = "analytic" if reason is None and not (elements or tolerance or lumped) else "fem"
    if method == "analytic":
        m = system.analytic_modes(count)
        w = system.frequencies(m)
        return _Basis(
            w,
            m.shape,
            m.slope,
            "analytic",
            system.analytic_beta(m),
            rigid=int(np.count_nonzero(w == 0)),
            nodes=getattr(m, "closed_form_nodes", None),
            pairs=getattr(m, "pairs", None),
        )

    def build(n: int, base: int) -> Any:
        return system.fe_model(n, lumped, base=base)

    rate = system.fe_rate(lumped)
    if tolerance is None and elements is not None:
        found: ConvergedModes = single_mesh(build, elements, count, rate)
    else:
        start = elements or system.fe_start()
        found = converged_modes(build, count, tolerance or 1e-6, rate, start, 0.5)
    model, vectors = found.model, found.vectors
    if found.rigid_body_modes == 2:
        vectors = _canonical_rigid(model, vectors)
    lam = np.maximum(found.eigenvalues, 0.0)
    return _Basis(
        np.sqrt(lam),
        lambda x: model.interpolate(vectors, x),
        lambda x: model.interpolate(vectors, x, derivative=2 if model.dofs_per_node == 2 else 1),
        "fem",
        errors=found.errors,
        meshes=found.meshes,
        rigid=found.rigid_body_modes,
        pairs=lambda index, x: model.pairs(vectors, index, x),
    )


def _unresolved(system: Member, count: int, elements: int, lumped: bool) -> Problem | None:
    """A single mesh that cannot estimate the error of every mode asked for.

    The estimate compares the mesh with one of half as many elements; a mode that mesh
    does not have has no estimate, and a frequency from the mesh alone is no answer."""
    if elements > 4 * count + 8:  # half of it has more than 2 count + 4 elements: enough
        return None
    available = system.fe_model(max(1, elements // 2), lumped).free.size
    if available >= count:
        return None
    need = elements
    while need < 4 * count + 8:  # the fewest elements whose companion mesh has them all
        need += 1
        if system.fe_model(max(1, need // 2), lumped).free.size >= count:
            break
    plural = "s resolve" if elements > 1 else " resolves"
    return Problem(
        "elements",
        f"{elements} element{plural} {available} of the {count} modes asked for with an error "
        f"estimate; give elements >= {need}, or leave elements out to refine the mesh to a "
        "tolerance",
    )


def _too_fine(system: Member, elements: int, lumped: bool) -> Problem | None:
    """A mesh so fine that float64 round-off can take every digit of its lowest frequency.

    The a-priori bound ROUNDOFF_FACTOR eps kappa / 2 of :func:`fem.roundoff_estimate`
    (kappa = lambda_max / lambda_1, growing as N^4 for beam elements) above ROUNDOFF_LIMIT:
    no significant digit is guaranteed, whatever the discretization error."""
    coarse = system.fe_model(max(16, system.fe_start()), lumped)
    kappa, bound = roundoff_estimate(coarse, elements)
    if bound <= ROUNDOFF_LIMIT:
        return None
    most = max(1, math.floor(elements * (ROUNDOFF_LIMIT / bound) ** (1 / coarse.spectrum_order)))
    return Problem(
        "elements",
        f"a mesh of {elements:,} elements is too fine for double precision: its condition "
        f"number lambda_max / lambda_1 is about {kappa:.1e}, and round-off bounds its lowest "
        f"frequency only to {bound:.2g} (relative); give elements <= {most:,}, or leave "
        "elements out to refine the mesh to a tolerance",
    )


def _canonical_rigid(model: Any, vectors: np.ndarray) -> np.ndarray:
    """A free-free beam's two rigid-body modes as the closed form has them: a translation and
    a rotation about the centre of mass (M-orthonormal), not the solver's arbitrary pair."""
    translation = np.zeros(vectors.shape[0])
    translation[0::2] = 1.0
    rotation = np.zeros(vectors.shape[0])
    rotation[0::2], rotation[1::2] = model.nodes[-1] - model.nodes, -1.0  # w(0) > 0
    mass = model.mass
    out = vectors.copy()
    t, r = translation[model.free], rotation[model.free]
    t = t / math.sqrt(t @ (mass @ t))
    r = r - (t @ (mass @ r)) * t
    out[:, 0], out[:, 1] = 0.0, 0.0
    out[model.free, 0], out[model.free, 1] = t, r / math.sqrt(r @ (mass @ r))
    return out
