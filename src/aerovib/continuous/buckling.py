"""The buckling load of a beam by finite elements, with a bound on its error."""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import TYPE_CHECKING

import numpy as np
import scipy.linalg

from .accuracy import FLOOR

if TYPE_CHECKING:
    from .fem import FEModel

__all__ = ["buckling_load"]


def buckling_load(
    build: Callable[[int, int], FEModel], axial: float, rate: int, start: int
) -> tuple[float, float]:
    """The critical compression P_cr [N] of a beam model, and a bound on its relative error.

    K_0 v = P_cr K_g v, K_0 = K - P K_g the stiffness without the axial force ``axial``
    (bending, foundation, springs), solved densely on meshes of ``start``, 2 and 4 times as
    many elements, and extrapolated (Richardson) at the observed rate, clipped to
    1 ... ``rate`` as in :func:`single_mesh`; the error bound is the extrapolation's own
    correction, which exceeds what is left of the error once the meshes are asymptotic. A
    translation that neither matrix resists (w = const: sliding or free ends, no foundation)
    is removed first; a rigid rotation that the stiffness does not resist gives P_cr = 0 (any
    compression topples it).
    """
    values = []
    for factor in (1, 2, 4):
        model = build(start * factor, start)
        k0 = (model.stiffness - axial * model.geometric).toarray()
        kg = model.geometric.toarray()
        n = model.nodes.size
        translation = np.zeros(2 * n)
        translation[0::2] = 1.0
        rotation = np.zeros(2 * n)
        rotation[0::2], rotation[1::2] = model.nodes, 1.0
        rigid = np.stack([translation[model.free], rotation[model.free]], 1)
        rigid /= np.linalg.norm(rigid, axis=0)
        # the rigid motions K_0 does not resist: their energy, from the element strains (a
        # sum of squares), at round-off level
        strained = model.strain @ rigid
        energy = strained.T @ strained - max(axial, 0.0) * (rigid.T @ (model.geometric @ rigid))
        level, directions = np.linalg.eigh(energy)
        null = directions[:, level <= (1e-9 * abs(model.strain).max()) ** 2].T
        keep = np.ones(k0.shape[0], bool)
        if null.shape[0]:
            z = rigid @ null[0]
            if null.shape[0] > 1 or z @ kg @ z > 1e-12 * np.abs(kg).max():
                return 0.0, 0.0  # a rigid rotation: any compression topples it
            keep[int(np.argmax(np.abs(z)))] = False  # a translation, neutral in both
        last = int(keep.sum()) - 1
        _, vector = scipy.linalg.eigh(
            kg[np.ix_(keep, keep)], k0[np.ix_(keep, keep)], subset_by_index=[last, last]
        )
        v = np.zeros(keep.size)
        v[keep] = vector[:, 0]
        # its Rayleigh quotient from the element strains (a sum of squares: no cancellation
        # in v^T K_0 v, which a stiff mesh's round-off would spoil; module docstring)
        geometric = v @ (model.geometric @ v)
        strain = np.sum((model.strain @ v) ** 2) - max(axial, 0.0) * geometric
        values.append(strain / geometric)
    p0, p1, p2 = values
    step = abs(p1 - p2)
    with np.errstate(divide="ignore", invalid="ignore"):
        observed = math.log(abs(p0 - p1) / step) / math.log(2.0) if step > 0 else rate
    slow = min(max(observed, 1.0), rate) if math.isfinite(observed) else 1.0
    correction = (p2 - p1) / (2.0**slow - 1)
    best = p2 + correction  # Richardson: the error left is of the next order
    return float(best), max(abs(correction) / best, FLOOR)
