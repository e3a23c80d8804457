r"""The mass of the modal lifting surface, for its root loads by force summation.

A mode set alone has no mass distribution: its modes are mass-normalized, but the inertia
forces of the root loads need where the mass is. It comes from the file's lumped grid masses
(``grid_masses`` of :mod:`aerovib.io.modeset`, as Nastran's CONM2) or, for a plate, from its
finite elements. Either way what the loads need of it is each mode's first moments of mass

.. math:: P_j = \int \phi_j \,(1,\ x,\ y)\, dm \quad (3, n),

(:attr:`aerovib.mdof.modeset.ModeSet.mass_moments`): a sum over the grids, m_g phi_j(g)
(1, x_g, y_g), or the integral of rho h phi_j (1, x, y) over the plate's elements at their
quadrature points plus its point masses. The structure moving as z = Phi q e^{i omega t}
(up) carries the D'Alembert forces omega^2 z dm (up); about the root axis, the line
parallel to x through (x_0, y_0) for the bending moment and the line parallel to y through
it for the torque, with the beam wing's signs (the load on w, down;
:func:`aerovib.aero.strips.root_loads`),

.. math:: V = -\omega^2 P_1 q,\quad M = -\omega^2 (P_y - y_0 P_1)\, q,\quad
          T = \omega^2 (x_0 P_1 - P_x)\, q

(Bisplinghoff, Ashley & Halfman, *Aeroelasticity*, 1955, section 9-6; Wright & Cooper,
*Introduction to Aircraft Aeroelasticity and Loads*, 2nd ed., 2015, chapter 18). Lumped
grid masses carry no rotary inertia: a mode set whose grids have it (CONM2's I11 ...) loses
its share of the torque and the moment. The boxes' forces are added by
:meth:`aerovib.aero.lattice_loads.LatticeLoads.summed_loads`. Every box and every mass of the
model counts (with several surfaces, their sum about the one axis).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from ..io.modeset import ModeSetData

if TYPE_CHECKING:
    from ..plates import Plate

__all__ = ["noted_rows", "plate_modes", "root_inertia_rows", "why_no_root_loads"]


def root_inertia_rows(moments: np.ndarray, axis: tuple[float, float]) -> np.ndarray:
    """The root shear, bending moment and torque (3, n) per unit omega^2 and unit modal
    coordinate of the inertia forces (module docstring), about ``axis`` (x_0, y_0) [m]."""
    p1, px, py = np.asarray(moments, dtype=float)
    x0, y0 = axis
    return np.stack([-p1, -(py - y0 * p1), x0 * p1 - px])


def noted_rows(
    rows: list[tuple[str, str, str]], keys: tuple[str, ...], note: str | None
) -> list[tuple[str, str, str]]:
    """Summary rows with the null root loads ``keys`` described by ``note`` (why they are
    null: no mass), unchanged without a note."""
    if not note:
        return rows
    return [(k, v, note if k in keys else d) for k, v, d in rows]


def why_no_root_loads(model: object, loads: dict) -> str | None:
    """Why a response's root loads are null: the model's ``root_loads_note`` where ``loads``
    (the response's values by output name) has no ``root_moment``, else None."""
    return None if "root_moment" in loads else getattr(model, "root_loads_note", None)


def plate_modes(plate: Plate, count: int, divisions: int) -> tuple[ModeSetData, np.ndarray]:
    """A plate's lowest ``count`` modes (Argyris elements, one mesh of ``divisions`` cells
    along the longer side, as :func:`aerovib.plates.modes` solves them) at the vertices where
    it samples them, in the layout of the files (z only, unit generalized masses), and their
    first moments of mass (3, count) from the elements: rho h at the quadrature points and
    the point masses (module docstring)."""
    from ..plates.assembly import point_values
    from ..plates.modes import solved_modes

    result, (x, y, _), shapes = solved_modes(plate, count, "argyris", divisions)
    model, vectors = result.model, result.vectors
    omega = np.sqrt(np.maximum(result.eigenvalues, 0.0))
    basis = model.basis
    points = basis.mapping.F(basis.X)  # (2, triangles, quadrature points)
    dm = model.coefficients["rhoh"] * basis.dx
    moments = np.empty((3, vectors.shape[1]))
    for j in range(vectors.shape[1]):
        z = np.asarray(basis.interpolate(vectors[:, j])) * dm
        moments[:, j] = [z.sum(), (z * points[0]).sum(), (z * points[1]).sum()]
    if plate.point_masses:
        where = np.array([[p.x, p.y] for p in plate.point_masses]).T
        mass = np.array([p.mass for p in plate.point_masses])
        z = point_values(basis, where) @ vectors  # (p, n)
        moments += np.stack([mass, mass * where[0], mass * where[1]]) @ z
    n = x.size
    ids = np.arange(1, n + 1)
    data = ModeSetData(
        grid_ids=ids,
        coordinates=np.column_stack([x, y, np.zeros(n)]),
        frequencies_hz=omega / (2 * np.pi),
        shapes=shapes.T,
        dofs=np.column_stack([ids, np.full(n, 3)]),
        source=f"plate, Argyris, {divisions} divisions",
    )
    return data, moments
