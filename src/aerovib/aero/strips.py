r"""Strip theory on the wing: each spanwise strip carries the typical section's Theodorsen
forces per unit span at its own reduced frequency, projected on the wing's coordinates.

.. math:: Q(k) = \int_0^L T^T\, Q_s(k\,b(y)/b_{ref};\ a(y), b(y))\, T\,dy

(T(y) maps the coordinates to the strip's (w, theta); b_ref the mean semichord). The
circulatory part is scaled by a_0 / (2 pi) (``lift_curve_slope``), and with ``tip_loss`` by
sqrt(1 - (y/L)^2). The same strips give the gust and buffet forces and, by force summation,
the root loads.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Literal

import numpy as np

from .aerodynamics import Aerodynamics
from .section import aerodynamic_terms
from .spectra import sears_function
from .theodorsen import FlapGeometry, theodorsen
from .wing_structure import WingStrips

if TYPE_CHECKING:
    pass

__all__ = [
    "StripAerodynamics",
    "buffet_strips",
    "gust_strips",
    "pitch_column",
    "root_loads",
    "strip_matrices",
    "strip_terms",
]


def strip_terms(s: WingStrips, hinge: float | None) -> tuple[np.ndarray, ...]:
    """Each strip's Theodorsen terms on its (w, theta, beta): N0, N1, N2 (G, 2, 3), the
    circulatory lift vector r (G, 2, scaled by a0/2pi and the tip loss) and the downwash rows
    w0, w1 (G, 3) of :func:`aerovib.aero.section.aerodynamic_terms`."""
    terms = [
        aerodynamic_terms(float(a), float(bb), FlapGeometry(hinge, float(a)) if on else None, True)
        for a, bb, on in zip(s.a, s.chord / 2, s.aileron, strict=True)
    ]
    n0, n1, n2 = (np.stack([t[key][:2] for t in terms]) for key in ("n0", "n1", "n2"))
    r = np.stack([t["r"][:2] for t in terms]) * s.lift_scale[:, None]
    return n0, n1, n2, r, np.stack([t["w0"] for t in terms]), np.stack([t["w1"] for t in terms])


@dataclass(frozen=True, eq=False)
class StripAerodynamics:
    """Strip theory projected on the assumed modes, split by how each term depends on k.

    On X = [coordinates, aileron angle] (the aileron column is zero without one):
    Q(k) = N0 + ik N1 - k^2 N2 + sum_u C(k beta_u) (R0_u + ik R1_u), beta_u = b_u / b_ref
    over the distinct semichords b_u (one for a uniform wing); gust forces
    G(k) = sum_u S(k beta_u) g_u.
    """

    n0: np.ndarray
    n1: np.ndarray
    n2: np.ndarray
    beta: np.ndarray
    r0: np.ndarray
    r1: np.ndarray
    g: np.ndarray
    lift: np.ndarray
    roll: np.ndarray
    t2: np.ndarray
    semichord: float

    @classmethod
    def build(cls, s: WingStrips, b_ref: float, terms: tuple[np.ndarray, ...]) -> StripAerodynamics:
        G, n = s.w.shape
        t3 = np.zeros((G, 3, n + 1))
        t3[:, 0, :n] = s.w
        t3[:, 1, :n] = s.theta
        t3[:, 2, n] = 1.0
        t2 = t3[:, :2, :n]
        n0, n1, n2, r, w0, w1 = terms
        beta = s.chord / 2 / b_ref
        w = s.weight
        rows = t2.transpose(2, 0, 1).reshape(n, 2 * G)  # T2^T, the strips' (w, theta) side by side

        def project(mat, scale):  # sum_g w_g T2_g^T mat_g T3_g, as one matrix product
            return rows @ np.einsum("gab,gbm->gam", mat * (w * scale)[:, None, None], t3).reshape(
                2 * G, n + 1
            )

        u = np.einsum("gan,ga->gn", t2, r)  # T2^T r
        v0 = np.einsum("gam,ga->gm", t3, w0)
        v1 = np.einsum("gam,ga->gm", t3, w1)
        keys, group = np.unique(np.round(beta, 12), return_inverse=True)
        r0 = np.zeros((keys.size, n, n + 1))
        r1 = np.zeros((keys.size, n, n + 1))
        g = np.zeros((keys.size, n))
        for j in range(keys.size):
            sel = group == j
            r0[j] = (u[sel] * w[sel, None]).T @ v0[sel]
            r1[j] = (u[sel] * (w * beta)[sel, None]).T @ v1[sel]
            g[j] = w[sel] @ u[sel]
        # steady lift and rolling moment per unit q: L = -(row 0 of A0_s) . X_s
        a0_row = n0[:, 0, :] + r[:, 0, None] * w0
        lift_local = -np.einsum("ga,gam->gm", a0_row, t3)
        return cls(
            n0=project(n0, 1.0),
            n1=project(n1, beta),
            n2=project(n2, beta**2),
            beta=keys,
            r0=r0,
            r1=r1,
            g=g,
            lift=w @ lift_local,
            roll=(w * s.y) @ lift_local,
            t2=t2,
            semichord=b_ref,
        )

    def steady(self) -> dict[str, np.ndarray]:
        return {"a0": self.n0 + self.r0.sum(axis=0), "lift": self.lift, "roll": self.roll}

    def aerodynamics(
        self, model: str, apparent_mass: bool, theodorsen_function: str, control: bool
    ) -> Aerodynamics:
        n = self.n0.shape[0]
        cols = slice(0, n + 1 if control else n)
        n0, n1 = self.n0[:, cols], self.n1[:, cols]
        n2 = self.n2[:, cols] if apparent_mass else np.zeros_like(self.n2[:, cols])
        r0, r1 = self.r0[:, :, cols], self.r1[:, :, cols]
        a0 = n0 + r0.sum(axis=0)
        if model == "steady":
            z = np.zeros_like(a0)
            return Aerodynamics.from_polynomial(a0, z, z, "steady strip theory")
        if model == "quasi_steady":
            label = "quasi-steady strips" + ("" if apparent_mass else ", no apparent mass")
            return Aerodynamics.from_polynomial(a0, n1 + r1.sum(axis=0), n2, label)
        beta = self.beta

        def matrix(k: np.ndarray) -> np.ndarray:
            k = np.asarray(k, dtype=float)
            c = theodorsen(k[:, None] * beta[None, :], theodorsen_function)  # (m, U)
            kk = k[:, None, None]
            q = n0 + 1j * kk * n1 - kk**2 * n2
            return q + np.einsum("mu,uij->mij", c, r0) + 1j * kk * np.einsum("mu,uij->mij", c, r1)

        names = {"exact": "Theodorsen", "rt_jones": "R.T. Jones", "wp_jones": "W.P. Jones"}
        label = f"{names[theodorsen_function]} strips" + (
            "" if apparent_mass else ", no apparent mass"
        )
        return Aerodynamics(matrix, None, label, apparent_mass=n2[:, :n] if not control else n2)

    def gust(self, k: np.ndarray, sears: str) -> np.ndarray:
        s = sears_function(k[:, None] * self.beta[None, :], sears, reference="leading_edge")
        return s @ self.g


def strip_matrices(
    wing,
    k: np.ndarray,
    model: Literal["steady", "quasi_steady", "unsteady"] = "unsteady",
    apparent_mass: bool = True,
    theodorsen_function: Literal["exact", "rt_jones", "wp_jones"] = "exact",
) -> np.ndarray:
    """Each strip's Q_s (per unit q and unit span) on its (w, theta) at reduced
    frequencies k (of b_ref), (m, G, 2, 2): N0 + ik_s N1 - k_s^2 N2 + C(k_s)
    (r w0^T + ik_s r w1^T), k_s = k b / b_ref (the strips of :meth:`aerodynamics`)."""
    n0, n1, n2, r, w0, w1 = wing._strip_terms
    n0, n1, n2, w0, w1 = n0[..., :2], n1[..., :2], n2[..., :2], w0[:, :2], w1[:, :2]
    if model == "steady":
        n1, n2, w1 = 0 * n1, 0 * n2, 0 * w1
    if not apparent_mass:
        n2 = 0 * n2
    beta = wing.strips.chord / 2 / wing.reference_semichord
    keys, group = np.unique(np.round(beta, 12), return_inverse=True)
    k = np.atleast_1d(np.asarray(k, dtype=float))
    ks = k[:, None] * beta[None, :]  # (m, G)
    c = np.ones((k.size, keys.size), complex)
    if model == "unsteady":
        c = theodorsen(k[:, None] * keys[None, :], theodorsen_function)
    c = c[:, group][:, :, None, None]
    kk = ks[:, :, None, None]
    q = n0 + 1j * kk * n1 - kk**2 * n2
    return q + c * (r[None, :, :, None] * (w0 + 1j * ks[:, :, None] * w1)[:, :, None, :])


def gust_strips(wing, k: np.ndarray, sears: str = "exact") -> np.ndarray:
    """Each strip's gust forces on its (w, theta) per unit q and unit w_g / U, (m, G, 2):
    the circulatory lift vector r times the Sears function at the strip's own k, phase at
    its leading edge (the strips of :meth:`gust_force`)."""
    _, _, _, r, _, _ = wing._strip_terms
    beta = wing.strips.chord / 2 / wing.reference_semichord
    k = np.atleast_1d(np.asarray(k, dtype=float))
    # once per distinct chord: the Bessel functions of a complex argument are most of a
    # gust analysis's time, and a wing of constant chord has one for all its strips
    chords, strip = np.unique(beta, return_inverse=True)
    s = sears_function(k[:, None] * chords[None, :], sears, reference="leading_edge")[:, strip]
    return s[:, :, None] * r[None]


def buffet_strips(wing, center_of_pressure: float = 0.5) -> np.ndarray:
    """Each strip's forces on its (w, theta) per unit pressure (G, 2): (-c, c (x_ea -
    x_cp) c), the strips of :meth:`buffet_force`."""
    s = wing.strips
    arm = (s.elastic_axis - center_of_pressure) * s.chord
    return np.stack([-s.chord, s.chord * arm], axis=1)


def root_loads(
    wing,
    omega: np.ndarray,
    x: np.ndarray,
    q: float,
    aero: np.ndarray | None,
    applied: np.ndarray | None,
) -> dict[str, np.ndarray]:
    """Root shear, bending moment and torque by force summation (harmonic motion).

    At each frequency omega (m,) with coordinates x (m, n), every strip carries the
    D'Alembert inertia omega^2 [[m, S], [S, I_EA]] (w, theta), the motion's aerodynamic
    forces q Q_s (w, theta) (``aero``: :meth:`strip_matrices`, (m, G, 2, 2)) and the
    ``applied`` forces (m, G, 2), per unit span on (w, theta); the point masses their
    inertia. With f_w the load on w (down) and t the torque (nose up), equilibrium of
    the wing outboard of the root (the tip free) gives

    V(0) = int f_w dy,  M(0) = EI w''(0) = int y f_w dy,  T(0) = GJ theta'(0) = int t dy

    (the force-summation method: Bisplinghoff, Ashley & Halfman, *Aeroelasticity*, 1955;
    Wright & Cooper, *Introduction to Aircraft Aeroelasticity and Loads*, 2nd ed., 2015,
    on internal loads): the loads converge as fast as the displacements, where EI w''
    and GJ theta' of the modes converge like 1/n.
    """
    s = wing.strips
    w = x @ s.w.T  # (m, G)
    t = x @ s.theta.T
    motion = np.stack([w, t], axis=-1)
    w2 = (np.asarray(omega, dtype=float) ** 2)[:, None]
    inertia = np.stack(
        [w2 * (s.mass * w + s.static_moment * t), w2 * (s.static_moment * w + s.inertia * t)],
        axis=-1,
    )
    total = inertia  # aero or applied None: none (the lattice's own box forces)
    if aero is not None:
        total = total + q * np.einsum("mgab,mgb->mga", aero, motion)
    if applied is not None:
        total = total + applied
    shear = total[..., 0] @ s.weight
    moment = total[..., 0] @ (s.weight * s.y)
    torque = total[..., 1] @ s.weight
    for p in wing.point_masses or ():
        y = np.array([p.position * wing.semispan])
        pw, _, pt, _ = wing.basis.fields(y)
        wp, tp = x @ pw[0], x @ pt[0]
        force = w2[:, 0] * p.mass * (wp + p.offset * tp)
        shear = shear + force
        moment = moment + y[0] * force
        torque = torque + w2[:, 0] * (
            p.mass * p.offset * wp + (p.inertia + p.mass * p.offset**2) * tp
        )
    return {"root_shear": shear, "root_moment": moment, "root_torque": torque}


def pitch_column(s: WingStrips) -> np.ndarray:
    """Each strip's steady (-L, M_EA) per unit q for a unit rigid angle of attack, (G, 2)."""
    b = s.chord / 2
    lift = 4 * math.pi * b * s.lift_scale  # 2 pi c, times a0 / 2 pi
    return np.stack([-lift, lift * b * (s.a + 0.5)], axis=1)
