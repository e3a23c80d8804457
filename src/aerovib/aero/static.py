r"""Static aeroelasticity of the typical section: divergence, control reversal, effectiveness.

Steady thin-airfoil aerodynamics, f = q A0 x (A0 = Q(0) of :mod:`aerovib.aero.section`),
against the springs K::

        L = q S (c_l_alpha (alpha_0 + theta) + c_l_beta beta)         S = 2b per unit span
        M_EA = e L + q S c c_m_beta beta                              e = b (1/2 + a)
                                    k_theta theta = M_EA

**Divergence** (Hodges & Pierce, *Introduction to Structural Dynamics and Aeroelasticity*,
2nd ed., chapter 3): det(K - q A0) = 0, for the section q_D = k_theta / (S e c_l_alpha),
i.e. U_D / (b omega_theta) = sqrt(mu r^2 / (1 + 2a)); none when a <= -1/2. An initial angle
alpha_0 twists the section by theta = alpha_0 (q/q_D) / (1 - q/q_D): the lift
effectiveness (elastic lift / rigid lift) is 1 / (1 - q/q_D).

**Control reversal** (H&P chapter 3): the flap's lift c_l_beta beta comes with a nose-down
moment c_m_beta < 0 that twists the section nose down, so the lift per flap angle falls with
q and vanishes at

.. math:: q_R = -\frac{k_\theta\, c_{l_\beta}}{S\, c\, c_{l_\alpha}\, c_{m_\beta}},\qquad
          \frac{L}{L_{rigid}} = \frac{1 - q/q_R}{1 - q/q_D}

(rigid flap; c_l_beta, c_m_beta from thin-airfoil theory for the hinge at x = c b). With a
hinge spring k_beta the commanded angle beta_c gives k_beta (beta - beta_c) = H, the hinge
moment; reversal is then the root of L(q) = 0, a generalized eigenvalue of the bordered
pencil [[K - q A0, e_beta], [l^T, 0]], found in the same way as divergence.

Collar's triangle: both are static, aerodynamic and elastic forces only (no inertia);
flutter joins the inertial forces to them.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Annotated, Any

import numpy as np
import scipy.linalg
from pydantic import Field

from ..errors import Problem
from ..results import Result, new_axes, value
from ..schema import analysis
from ..units import quantity
from .flutter import divergence_pressures
from .section import TypicalSection

__all__ = [
    "DivergenceResult",
    "ReversalResult",
    "divergence",
    "reversal",
    "reversal_pressures",
]

DIVERGENCE_NOTE = (
    "static (Collar's triangle: aerodynamic and elastic forces, no inertia): the lift acts "
    "at the aerodynamic centre, ahead of the elastic axis, so its moment twists the section "
    "nose up and adds lift; the lift effectiveness 1 / (1 - q/q_D) grows without bound as "
    "q -> q_D (none when a <= -1/2)"
)
REVERSAL_NOTE = (
    "static (Collar's triangle: aerodynamic and elastic forces, no inertia): a flap "
    "deflected trailing edge down adds lift, and its nose-down moment (c_m_beta < 0) twists "
    "the section nose down, taking lift away; the effectiveness falls with q, is 0 at q_R and "
    "negative beyond (the control acts the wrong way)"
)


def reversal_pressures(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Positive real finite q with det(A - q B) = 0, ascending (a bordered pencil)."""
    lam = scipy.linalg.eigvals(a, b)
    lam = lam[np.isfinite(lam)]
    real = lam[(np.abs(lam.imag) <= 1e-9 * np.abs(lam)) & (lam.real > 0)].real
    return np.sort(real)


def _solve(stack: np.ndarray, rhs: np.ndarray) -> np.ndarray:
    """Stacked solves, with NaN where a matrix is singular (at a divergence pressure)."""
    try:
        return np.linalg.solve(stack, rhs[..., None])[..., 0]
    except np.linalg.LinAlgError:
        out = np.full(rhs.shape, np.nan)
        for i in range(stack.shape[0]):
            try:
                out[i] = np.linalg.solve(stack[i], rhs[i])
            except np.linalg.LinAlgError:
                pass
        return out


def _speeds(section: TypicalSection, top: float | None, pressures: list, points: int):
    if top is None:
        known = [math.sqrt(2 * q / section.air_density) for q in pressures if q]
        top = 1.5 * max(known) if known else 3.0 * section.reference_speed
    speeds = np.linspace(0.0, top, points)
    return speeds, 0.5 * section.air_density * speeds**2


def _speed(section: TypicalSection, q: float | None) -> float | None:
    return math.sqrt(2 * q / section.air_density) if q is not None else None


@dataclass(frozen=True)
class DivergenceResult(Result):
    """Static divergence of a typical section (docs/model-reference.md, ``divergence``)."""

    divergence_speed: float | None = value("m/s", "U_D (null: no divergence)")
    divergence_dynamic_pressure: float | None = value("Pa", "q_D")
    divergence_speed_ratio: float | None = value("", "U_D / (b omega_theta)")
    phenomenon: str = value("", "which forces, and which way it goes")
    speeds: np.ndarray = value("m/s", "speeds of the curves")
    dynamic_pressures: np.ndarray = value("Pa", "rho U^2 / 2")
    lift_effectiveness: np.ndarray = value("", "elastic lift / rigid lift at an angle alpha_0")
    twist_per_angle: np.ndarray = value("", "elastic twist theta / alpha_0")
    lift_per_angle: np.ndarray = value("N/(m rad)", "elastic lift per unit span / alpha_0")
    reference_speed: float = value("m/s", "b omega_theta", table=False)

    def figures(self) -> dict[str, Any]:
        return {"lift_effectiveness": self.plot, "twist": self.plot_twist}

    def plot(self, ax: Any = None) -> Any:
        """Lift effectiveness against speed ratio, with U_D."""
        return _plot_curve(
            self,
            self.lift_effectiveness,
            "lift effectiveness L / L_rigid",
            ax,
            [("U_D", self.divergence_speed)],
            (-2, 6),
        )

    def plot_twist(self, ax: Any = None) -> Any:
        """Elastic twist per unit angle of attack against speed ratio."""
        return _plot_curve(
            self,
            self.twist_per_angle,
            "twist θ / α_0",
            ax,
            [("U_D", self.divergence_speed)],
            (-3, 5),
        )


@dataclass(frozen=True)
class ReversalResult(Result):
    """Control reversal of a typical section with a flap (docs/model-reference.md, ``reversal``)."""

    reversal_speed: float | None = value("m/s", "U_R (null: none)")
    reversal_dynamic_pressure: float | None = value("Pa", "q_R")
    reversal_speed_ratio: float | None = value("", "U_R / (b omega_theta)")
    divergence_speed: float | None = value("m/s", "U_D of the same section")
    divergence_dynamic_pressure: float | None = value("Pa", "q_D")
    flap_lift_slope: float = value("1/rad", "c_l_beta = 2 T10")
    flap_moment_slope: float = value("1/rad", "c_m_beta about the quarter chord")
    flexible_flap: bool = value("", "a hinge spring between command and flap")
    phenomenon: str = value("", "which forces, and which way it goes")
    speeds: np.ndarray = value("m/s", "speeds of the curves")
    dynamic_pressures: np.ndarray = value("Pa", "rho U^2 / 2")
    lift_effectiveness: np.ndarray = value("", "aileron effectiveness: L / L_rigid per flap angle")
    twist_per_flap_angle: np.ndarray = value("", "elastic twist theta / beta_c")
    flap_angle_per_command: np.ndarray = value("", "beta / beta_c (1: rigid flap)")
    lift_per_flap_angle: np.ndarray = value("N/(m rad)", "lift per unit span / beta_c")
    reference_speed: float = value("m/s", "b omega_theta", table=False)

    def plot(self, ax: Any = None) -> Any:
        """Aileron effectiveness against speed ratio, with U_R and U_D."""
        return _plot_curve(
            self,
            self.lift_effectiveness,
            "lift effectiveness L / L_rigid",
            ax,
            [("U_R", self.reversal_speed), ("U_D", self.divergence_speed)],
            (-3, 3),
        )


def _plot_curve(result, y, label, ax, marks, limits):
    ax = new_axes(ax)
    x = result.speeds / result.reference_speed
    ax.plot(x, y, color="C0")
    ax.axhline(0, color="0.5", lw=0.8)
    for name, speed in marks:
        if speed is not None and speed <= result.speeds[-1]:
            ax.axvline(speed / result.reference_speed, ls="--", color="C3", lw=1)
            ax.text(speed / result.reference_speed, limits[1] * 0.9, f" {name}", color="C3")
    ax.set_ylim(*limits)
    ax.set_xlabel("U / (b ω_θ)")
    ax.set_ylabel(label)
    return ax


@analysis
def divergence(
    system: TypicalSection,
    *,
    speed_max: quantity("velocity", "positive") | None = None,
    points: Annotated[int, Field(ge=2, le=1_000_000)] = 201,
) -> DivergenceResult:
    """Static divergence: det(K - q A0) = 0, and the elastic twist and lift against speed.

    Parameters
    ----------
    system : TypicalSection
    speed_max : float or str [m/s], optional
        End of the curves (default 1.5 U_D, or 3 b omega_theta without divergence).
    points : int
        Points of the curves.

    Returns
    -------
    DivergenceResult

    Examples
    --------
    >>> from aerovib.aero import TypicalSection
    >>> s = TypicalSection(semichord=1, a=-0.2, mu=20, r2=0.24, sigma=0.4, omega_theta=1)
    >>> round(divergence(s).divergence_speed_ratio, 6)   # sqrt(20 * 0.24 / 0.6)
    2.828427
    """
    k = system.stiffness_matrix
    a0 = system.aerodynamics("steady").polynomial[0]
    qs = divergence_pressures(k, a0)
    q_d = float(qs[0]) if qs.size else None
    speeds, q = _speeds(system, speed_max, [q_d], points)
    n = k.shape[0]
    e = np.zeros(n)
    e[1] = 1.0  # a unit rigid angle of attack acts like pitch
    stack = k - q[:, None, None] * a0
    x = _solve(stack, q[:, None] * (a0 @ e))
    lift_row = -a0[0]  # the first generalized force is -L
    lift = q * ((x + e) @ lift_row)
    rigid = lift_row @ e
    with np.errstate(invalid="ignore", divide="ignore"):
        eff = np.where(q > 0, lift / (q * rigid), 1.0)
    u_d = _speed(system, q_d)
    return DivergenceResult(
        divergence_speed=u_d,
        divergence_dynamic_pressure=q_d,
        divergence_speed_ratio=u_d / system.reference_speed if u_d else None,
        phenomenon=DIVERGENCE_NOTE,
        speeds=speeds,
        dynamic_pressures=q,
        lift_effectiveness=eff,
        twist_per_angle=x[:, 1],
        lift_per_angle=lift,
        reference_speed=system.reference_speed,
    )


def _reversal_problems(system: TypicalSection, settings: Mapping[str, Any]) -> list[Problem]:
    """A flap, whose lift is reversed."""
    if system.flap is None:
        return [Problem("flap_hinge", "is required for the reversal analysis")]
    return []


@analysis(check=_reversal_problems)
def reversal(
    system: TypicalSection,
    *,
    speed_max: quantity("velocity", "positive") | None = None,
    points: Annotated[int, Field(ge=2, le=1_000_000)] = 201,
) -> ReversalResult:
    """Control reversal: the speed at which a flap's lift is cancelled by the twist it causes.

    Parameters
    ----------
    system : TypicalSection
        With ``flap_hinge`` (and ``flap_stiffness`` for a spring-restrained flap).
    speed_max : float or str [m/s], optional
        End of the curves (default 1.5 times the larger of U_R and U_D).
    points : int
        Points of the curves.

    Returns
    -------
    ReversalResult

    Examples
    --------
    >>> from aerovib.aero import TypicalSection
    >>> s = TypicalSection(semichord=1, a=-0.2, mu=20, r2=0.24, sigma=0.4, omega_theta=1,
    ...                    flap_hinge=0.6)
    >>> r = reversal(s)
    >>> round(r.reversal_speed_ratio, 6)
    2.545065
    """
    full = system.aerodynamics("steady", coordinates=3).polynomial[0]
    lift_row = -full[0]
    if system.flexible_flap:
        k = system.stiffness_matrix
        n = 3
        big_a = np.zeros((4, 4))
        big_a[:3, :3], big_a[:3, 3], big_a[3, :3] = k, np.eye(3)[2], lift_row
        big_b = np.zeros((4, 4))
        big_b[:3, :3] = full
    else:
        k = system.stiffness_matrix
        n = 2
        big_a = np.zeros((3, 3))
        big_a[:2, :2], big_a[2, :2], big_a[2, 2] = k, lift_row[:2], lift_row[2]
        big_b = np.zeros((3, 3))
        big_b[:2, :2], big_b[:2, 2] = full[:2, :2], full[:2, 2]
    qr = reversal_pressures(big_a, big_b)
    qd = divergence_pressures(k, full[:n, :n])
    q_r = float(qr[0]) if qr.size else None
    q_d = float(qd[0]) if qd.size else None
    speeds, q = _speeds(system, speed_max, [q_r, q_d], points)
    stack = k - q[:, None, None] * full[:n, :n]
    if system.flexible_flap:  # (K - q A0) x = k_beta beta_c e_beta, beta_c = 1
        x = _solve(stack, np.broadcast_to(k[2, 2] * np.eye(3)[2], (q.size, 3)))
        beta = x[:, 2]
        lift = q * (x @ lift_row)
    else:  # beta = beta_c = 1: (K - q A_xx) x = q A_xbeta
        x = _solve(stack, q[:, None] * full[:2, 2])
        beta = np.ones(q.size)
        lift = q * (x @ lift_row[:2] + lift_row[2])
    with np.errstate(invalid="ignore", divide="ignore"):
        eff = np.where(q > 0, lift / (q * lift_row[2]), 1.0)
    u_r, u_d = _speed(system, q_r), _speed(system, q_d)
    flap = system.flap
    return ReversalResult(
        reversal_speed=u_r,
        reversal_dynamic_pressure=q_r,
        reversal_speed_ratio=u_r / system.reference_speed if u_r else None,
        divergence_speed=u_d,
        divergence_dynamic_pressure=q_d,
        flap_lift_slope=flap.cl_beta,
        flap_moment_slope=flap.cm_beta,
        flexible_flap=system.flexible_flap,
        phenomenon=REVERSAL_NOTE,
        speeds=speeds,
        dynamic_pressures=q,
        lift_effectiveness=eff,
        twist_per_flap_angle=x[:, 1],
        flap_angle_per_command=beta,
        lift_per_flap_angle=lift,
        reference_speed=system.reference_speed,
    )
