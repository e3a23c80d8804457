r"""The typical section: a rigid airfoil on plunge and pitch springs, with an optional flap.

Sign conventions (Hodges & Pierce, *Introduction to Structural Dynamics and Aeroelasticity*,
2nd ed., 2011, chapters 3 and 5; Theodorsen, NACA Report 496, 1935)::

                 L (lift, up)
                 ^
                 |          theta (pitch, nose up) .-->.
         U  ---> |                                  \   \
      ------------------------(EA)----(CG)-------|hinge|----     chord 2b
      -b      -b/2 (AC)       a b   (a+x_theta)b   c b     +b     x aft of mid-chord
     leading edge   |           |                          trailing edge
                    |         h (plunge, down)             beta (flap, trailing edge down)
                    v           v
                 k_h: plunge spring, k_theta: pitch spring at the elastic axis EA

x is measured aft of mid-chord in semichords b: the elastic axis at x = a, the centre of
gravity at x = a + x_theta, the flap hinge at x = c (``flap_hinge``), the aerodynamic centre
at x = -1/2. The equations of motion per unit span (H&P chapter 5, with Theodorsen's flap) are

.. math::

    M \ddot x + C \dot x + K x = [-L,\ M_{EA},\ H]^T,\qquad x = [h,\ \theta,\ \beta]^T

    M = \begin{bmatrix} m & S_\theta & S_\beta\\ S_\theta & I_\theta & I_\beta + b(c-a)S_\beta\\
        S_\beta & I_\beta + b(c-a)S_\beta & I_\beta\end{bmatrix},\quad
    K = \mathrm{diag}(k_h, k_\theta, k_\beta)

with S_theta = m b x_theta, I_theta = m b^2 r^2, mu = m / (pi rho b^2), sigma = omega_h /
omega_theta, omega_h^2 = k_h / m, omega_theta^2 = k_theta / I_theta; S_beta and I_beta are the
flap's static moment (positive with its centre of gravity aft of the hinge) and inertia about
the hinge. Without ``flap_stiffness`` the flap is rigid and its angle is a control input.

Aerodynamics (Theodorsen; Bisplinghoff, Ashley & Halfman, *Aeroelasticity*, chapter
5): with p = s b / U (p = ik in harmonic motion) and the T functions of
:class:`aerovib.aero.theodorsen.FlapGeometry`, the forces per unit dynamic pressure are

.. math::

    Q(k) = N_0 + ik N_1 - k^2 N_2 + C(k)\, r\, (w_0 + ik\,w_1)^T

where r (w0 + p w1)^T x is the circulatory part, w . x = (the downwash at 3/4 chord) / U,
and N_2 is the apparent mass. ``steady``: Q(0) only (L = 2 pi rho U^2 b theta, as in H&P
chapter 5); ``quasi_steady``: C = 1; ``unsteady``: Theodorsen's C(k) (or an approximation).
``apparent_mass = false`` drops N_2.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Annotated, Any, Literal

import numpy as np
from pydantic import Field

from ..errors import ModelError, Problem
from ..results import Result, new_axes, value
from ..schema import analysis, system
from ..units import quantity
from .flutter import (
    Aerodynamics,
    AeroelasticSystem,
    FlutterResult,
    hysteretic_damping,
    k_grid,
    solve_flutter,
)
from .theodorsen import FlapGeometry, theodorsen

__all__ = [
    "SectionProperties",
    "TypicalSection",
    "aerodynamic_terms",
    "flutter_analysis",
    "flutter_setting_problems",
]

CONVENTIONS = (
    "h plunge down, theta pitch nose up, beta flap trailing edge down; lift L up; "
    "x aft of mid-chord in semichords b: elastic axis a, centre of gravity a + x_theta, "
    "flap hinge c, aerodynamic centre -1/2"
)

NONDIMENSIONAL = ("mu", "r2", "sigma", "omega_theta", "x_theta")
DIMENSIONAL = ("mass", "static_moment", "inertia", "plunge_stiffness", "pitch_stiffness")
FLAP = ("flap_stiffness", "flap_inertia", "flap_static_moment")


@system
class TypicalSection:
    """A typical section: an airfoil on plunge and pitch springs, with an optional flap.

    Give either the nondimensional inputs (``mu``, ``r2``, ``sigma``, ``omega_theta``,
    ``x_theta``) or the dimensional ones (``mass``, ``static_moment``, ``inertia``,
    ``plunge_stiffness``, ``pitch_stiffness``) of a section of span ``span``; the model
    itself is per unit span (strip theory), so the span only divides the dimensional inputs.

    Parameters
    ----------
    semichord : float or str [m]
        b, half the chord.
    a : float
        Elastic axis aft of mid-chord, in semichords (-1: leading edge, 1: trailing edge).
    air_density : float or str [kg/m^3]
        rho (default sea level, 1.225 kg/m^3).
    mu : float
        Mass ratio m / (pi rho b^2).
    r2 : float
        Radius of gyration about the elastic axis squared, in semichords squared:
        I_theta / (m b^2); more than x_theta^2.
    sigma : float
        Frequency ratio omega_h / omega_theta of the uncoupled modes.
    omega_theta : float or str [rad/s]
        Uncoupled pitch frequency sqrt(k_theta / I_theta).
    x_theta : float
        Centre of gravity aft of the elastic axis, in semichords (default 0).
    span : float or str [m]
        Span of the section that the dimensional inputs describe (default 1 m).
    mass : float or str [kg]
        Mass of the section, m times the span (dimensional inputs).
    static_moment : float or str [kg m]
        S_theta = m b x_theta about the elastic axis, times the span (default 0).
    inertia : float or str [kg m^2]
        I_theta about the elastic axis, times the span.
    plunge_stiffness : float or str [N/m]
        k_h of the span.
    pitch_stiffness : float or str [N m/rad]
        k_theta of the span.
    plunge_damping_ratio, pitch_damping_ratio, flap_damping_ratio : float
        Structural viscous damping of each uncoupled spring, zeta = c / (2 sqrt(k m))
        (default 0).
    flap_hinge : float, optional
        Hinge line aft of mid-chord, in semichords (-1 < c < 1).
    flap_stiffness : float or str [N m/rad], optional
        Hinge spring k_beta of the span; absent: a rigid flap whose angle is a control input.
    flap_inertia : float or str [kg m^2], optional
        I_beta about the hinge, of the span (needed for flutter with a flexible flap).
    flap_static_moment : float or str [kg m], optional
        S_beta about the hinge, of the span, positive with the flap's centre of gravity aft.

    Examples
    --------
    >>> s = TypicalSection(semichord=1, a=-0.2, x_theta=0.1, mu=20, r2=0.24, sigma=0.4,
    ...                    omega_theta=1)
    >>> round(s.properties().divergence_speed_ratio, 6)   # sqrt(mu r2 / (1 + 2 a))
    2.828427
    """

    kind = "typical_section"

    semichord: quantity("length", "positive")
    a: Annotated[float, Field(ge=-1, le=1)] = 0.0
    air_density: quantity("density", "positive") = 1.225
    mu: quantity("dimensionless", "positive") | None = None
    r2: quantity("dimensionless", "positive") | None = None
    sigma: quantity("dimensionless", "positive") | None = None
    omega_theta: quantity("frequency", "positive") | None = None
    x_theta: quantity("dimensionless") | None = None
    span: quantity("length", "positive") = 1.0
    mass: quantity("mass", "positive") | None = None
    static_moment: quantity("mass_length") | None = None
    inertia: quantity("inertia", "positive") | None = None
    plunge_stiffness: quantity("stiffness", "positive") | None = None
    pitch_stiffness: quantity("rotational_stiffness", "positive") | None = None
    plunge_damping_ratio: quantity("dimensionless", "nonnegative") = 0.0
    pitch_damping_ratio: quantity("dimensionless", "nonnegative") = 0.0
    flap_damping_ratio: quantity("dimensionless", "nonnegative") = 0.0
    flap_hinge: Annotated[float, Field(gt=-1, lt=1)] | None = None
    flap_stiffness: quantity("rotational_stiffness", "positive") | None = None
    flap_inertia: quantity("inertia", "positive") | None = None
    flap_static_moment: quantity("mass_length") | None = None

    def __post_init__(self) -> None:
        problems = []
        dim = [k for k in DIMENSIONAL if getattr(self, k) is not None]
        nondim = [k for k in NONDIMENSIONAL if getattr(self, k) is not None]
        if dim and nondim:
            problems.append(
                Problem(
                    nondim[0], f"give nondimensional or dimensional inputs, not both ({dim[0]})"
                )
            )
        else:
            required = (
                ("mass", "inertia", "plunge_stiffness", "pitch_stiffness")
                if dim
                else ("mu", "r2", "sigma", "omega_theta")
            )
            form = "dimensional" if dim else "nondimensional"
            for key in required:
                if getattr(self, key) is None:
                    problems.append(Problem(key, f"is required with the {form} inputs"))
        if not problems and self.r2_value <= self.x_theta_value**2:
            key = "inertia" if dim else "r2"
            problems.append(
                Problem(
                    key, "must exceed x_theta^2 (I_theta > S_theta^2 / m: positive mass matrix)"
                )
            )
        if self.flap_hinge is None:
            for key in FLAP:
                if getattr(self, key) is not None:
                    problems.append(Problem(key, "needs flap_hinge"))
        elif self.flap_stiffness is None:
            for key in ("flap_inertia", "flap_static_moment"):
                if getattr(self, key) is not None:
                    problems.append(Problem(key, "needs flap_stiffness (a flexible flap)"))
        if not problems and self.flexible_flap and self.flap_inertia is not None:
            if np.linalg.eigvalsh(self.mass_matrix).min() <= 0:
                problems.append(
                    Problem("flap_inertia", "makes the mass matrix not positive definite")
                )
        if problems:
            raise ModelError(problems)

    # -- the section in both forms --------------------------------------------------------
    @property
    def b(self) -> float:
        return self.semichord

    @property
    def m(self) -> float:
        """Mass per unit span [kg/m]."""
        if self.mass is not None:
            return self.mass / self.span
        return self.mu * math.pi * self.air_density * self.b**2

    @property
    def x_theta_value(self) -> float:
        if self.mass is not None:
            return (self.static_moment or 0.0) / (self.mass * self.b)
        return self.x_theta or 0.0

    @property
    def r2_value(self) -> float:
        return self.inertia / (self.mass * self.b**2) if self.mass is not None else self.r2

    @property
    def mu_value(self) -> float:
        return self.m / (math.pi * self.air_density * self.b**2)

    @property
    def i_theta(self) -> float:
        return self.m * self.b**2 * self.r2_value

    @property
    def k_theta(self) -> float:
        if self.mass is not None:
            return self.pitch_stiffness / self.span
        return self.i_theta * self.omega_theta**2

    @property
    def k_h(self) -> float:
        if self.mass is not None:
            return self.plunge_stiffness / self.span
        return self.m * (self.sigma * self.omega_theta) ** 2

    @property
    def omega_theta_value(self) -> float:
        return math.sqrt(self.k_theta / self.i_theta)

    @property
    def omega_h(self) -> float:
        return math.sqrt(self.k_h / self.m)

    @property
    def flexible_flap(self) -> bool:
        return self.flap_stiffness is not None

    @property
    def flap(self) -> FlapGeometry | None:
        return FlapGeometry(self.flap_hinge, self.a) if self.flap_hinge is not None else None

    @property
    def coordinates(self) -> tuple[str, ...]:
        return ("plunge", "pitch", "flap") if self.flexible_flap else ("plunge", "pitch")

    @property
    def scales(self) -> np.ndarray:
        """Typical sizes: plunge in semichords, angles in radians."""
        return np.array([self.b, 1.0, 1.0][: len(self.coordinates)])

    # -- matrices ---------------------------------------------------------------------------
    @property
    def mass_matrix(self) -> np.ndarray:
        m, b = self.m, self.b
        s_t = m * b * self.x_theta_value
        mat = np.array([[m, s_t], [s_t, self.i_theta]])
        if not self.flexible_flap:
            return mat
        s_b = (self.flap_static_moment or 0.0) / self.span
        i_b = (self.flap_inertia or 0.0) / self.span
        cross = i_b + b * (self.flap_hinge - self.a) * s_b
        return np.array([[m, s_t, s_b], [s_t, self.i_theta, cross], [s_b, cross, i_b]])

    @property
    def stiffness_matrix(self) -> np.ndarray:
        k = [self.k_h, self.k_theta]
        if self.flexible_flap:
            k.append(self.flap_stiffness / self.span)
        return np.diag(k)

    @property
    def damping_matrix(self) -> np.ndarray:
        diag_m = np.diag(self.mass_matrix)
        zeta = [self.plunge_damping_ratio, self.pitch_damping_ratio, self.flap_damping_ratio]
        k = np.diag(self.stiffness_matrix)
        return np.diag(2 * np.array(zeta[: k.size]) * np.sqrt(k * diag_m))

    def aerodynamic_terms(self, apparent_mass: bool = True) -> dict[str, np.ndarray]:
        """N0, N1, N2 and r, w0, w1 of Q(k); see :func:`aerodynamic_terms`."""
        return aerodynamic_terms(self.a, self.b, self.flap, apparent_mass)

    def aerodynamics(
        self,
        model: Literal["steady", "quasi_steady", "unsteady"] = "unsteady",
        *,
        apparent_mass: bool = True,
        theodorsen_function: Literal["exact", "rt_jones", "wp_jones"] = "exact",
        coordinates: int | None = None,
    ) -> Aerodynamics:
        """Q(k) on the section's coordinates (or the first ``coordinates`` of h, theta, beta)."""
        t = self.aerodynamic_terms(apparent_mass)
        n = coordinates or len(self.coordinates)
        sl = slice(0, n)
        n0, n1, n2 = (t[key][sl, sl] for key in ("n0", "n1", "n2"))
        r, w0, w1 = t["r"][sl], t["w0"][sl], t["w1"][sl]
        a0 = n0 + np.outer(r, w0)
        if model == "steady":
            return Aerodynamics.from_polynomial(a0, np.zeros_like(a0), np.zeros_like(a0), "steady")
        if model == "quasi_steady":
            label = "quasi-steady" + ("" if apparent_mass else ", no apparent mass")
            return Aerodynamics.from_polynomial(a0, n1 + np.outer(r, w1), n2, label)
        rw0, rw1 = np.outer(r, w0), np.outer(r, w1)

        def matrix(k: np.ndarray) -> np.ndarray:
            kk = k[:, None, None]
            c = theodorsen(k, theodorsen_function)[:, None, None]
            return n0 + 1j * kk * n1 - kk**2 * n2 + c * (rw0 + 1j * kk * rw1)

        names = {"exact": "Theodorsen", "rt_jones": "R.T. Jones", "wp_jones": "W.P. Jones"}
        label = names[theodorsen_function] + ("" if apparent_mass else ", no apparent mass")
        return Aerodynamics(matrix, None, label, apparent_mass=n2)

    def aeroelastic_system(self, **aerodynamics: Any) -> AeroelasticSystem:
        """The section for :func:`aerovib.aero.flutter.solve_flutter`."""
        return AeroelasticSystem(
            mass=self.mass_matrix,
            stiffness=self.stiffness_matrix,
            damping=self.damping_matrix,
            aerodynamics=self.aerodynamics(**aerodynamics),
            semichord=self.b,
            air_density=self.air_density,
            coordinates=self.coordinates,
            scales=self.scales,
            reference_frequency=self.omega_theta_value,
            mode_names=tuple(self._mode_names()),
        )

    def _modes(self) -> tuple[np.ndarray, np.ndarray]:
        import scipy.linalg

        w2, phi = scipy.linalg.eigh(self.stiffness_matrix, self.mass_matrix)
        return np.sqrt(w2), phi

    def _mode_names(self) -> list[str]:
        """Each in-vacuo mode named by the spring it strains most (k_i phi_i^2)."""
        _, phi = self._modes()
        energy = np.diag(self.stiffness_matrix)[:, None] * phi**2
        dominant = [self.coordinates[i] for i in np.argmax(energy, axis=0)]
        return [
            name if dominant.count(name) == 1 else f"{name} {dominant[: j + 1].count(name)}"
            for j, name in enumerate(dominant)
        ]

    @property
    def reference_speed(self) -> float:
        """b omega_theta [m/s], the unit of the speed ratios."""
        return self.b * self.omega_theta_value

    def properties(self) -> SectionProperties:
        """Both forms of the inputs, the in-vacuo modes and the steady divergence speed."""
        w, phi = self._modes()
        q_d = _steady_divergence(self)
        flap = self.flap
        return SectionProperties(
            semichord=self.b,
            a=self.a,
            x_theta=self.x_theta_value,
            mu=self.mu_value,
            r2=self.r2_value,
            sigma=self.omega_h / self.omega_theta_value,
            omega_theta_rad_s=self.omega_theta_value,
            omega_h_rad_s=self.omega_h,
            air_density=self.air_density,
            mass=self.m,
            static_moment=self.m * self.b * self.x_theta_value,
            inertia=self.i_theta,
            plunge_stiffness=self.k_h,
            pitch_stiffness=self.k_theta,
            reference_speed=self.reference_speed,
            coordinates=list(self.coordinates),
            mode_names=self._mode_names(),
            natural_frequencies_rad_s=w,
            natural_frequencies_hz=w / (2 * math.pi),
            mode_shapes=(phi / np.max(np.abs(phi / self.scales[:, None]), axis=0)).T,
            divergence_speed=math.sqrt(2 * q_d / self.air_density) if q_d else None,
            divergence_speed_ratio=(
                math.sqrt(2 * q_d / self.air_density) / self.reference_speed if q_d else None
            ),
            flap_hinge=self.flap_hinge,
            flap_lift_slope=flap.cl_beta if flap else None,
            flap_moment_slope=flap.cm_beta if flap else None,
            conventions=CONVENTIONS,
            elastic_axis=self.a,
            center_of_gravity=self.a + self.x_theta_value,
        )

    # -- analyses as methods ----------------------------------------------------------------
    def flutter(self, **settings: Any) -> FlutterResult:
        """Flutter; see :func:`aerovib.aero.section.flutter_analysis`."""
        return flutter_analysis(self, **settings)

    def divergence(self, **settings: Any) -> Any:
        """Static divergence; see :func:`aerovib.aero.static.divergence`."""
        from .static import divergence

        return divergence(self, **settings)

    def reversal(self, **settings: Any) -> Any:
        """Control reversal; see :func:`aerovib.aero.static.reversal`."""
        from .static import reversal

        return reversal(self, **settings)


def aerodynamic_terms(
    a: float, b: float, flap: FlapGeometry | None = None, apparent_mass: bool = True
) -> dict[str, np.ndarray]:
    """The pieces of Q(k) = N0 + ik N1 - k^2 N2 + C(k) r (w0 + ik w1)^T (module docstring).

    On the coordinates (h, theta, beta), rows the generalized forces (-L, M_EA, H) per unit
    dynamic pressure and unit span; Theodorsen's noncirculatory terms (NACA Report 496,
    eqs. for P, M_alpha and T_beta) with his T functions for the hinge of ``flap`` (the flap
    row and column are zero without one).
    """
    pi = math.pi
    f = flap or _NO_FLAP
    c = flap.c if flap is not None else 1.0
    n0 = np.array(
        [
            [0, 0, 0],
            [0, 0, -2 * b * b * (f.T4 + f.T10)],
            [0, 0, -(2 * b * b / pi) * (f.T5 - f.T4 * f.T10)],
        ]
    )
    n1 = np.array(
        [
            [0, -2 * pi * b, 2 * b * f.T4],
            [
                0,
                -2 * pi * b * b * (0.5 - a),
                -2 * b * b * (f.T1 - f.T8 - (c - a) * f.T4 + f.T11 / 2),
            ],
            [
                0,
                -2 * b * b * (-2 * f.T9 - f.T1 + f.T4 * (a - 0.5)),
                (b * b / pi) * f.T4 * f.T11,
            ],
        ]
    )
    n2 = np.array(
        [
            [-2 * pi, 2 * pi * a * b, 2 * b * f.T1],
            [
                2 * pi * a * b,
                -2 * pi * b * b * (1 / 8 + a * a),
                2 * b * b * (f.T7 + (c - a) * f.T1),
            ],
            [2 * b * f.T1, -4 * b * b * f.T13, (2 * b * b / pi) * f.T3],
        ]
    )
    if not apparent_mass:
        n2 = np.zeros((3, 3))
    r = np.array([-4 * pi * b, 4 * pi * b * b * (a + 0.5), -2 * b * b * f.T12])
    w0 = np.array([0.0, 1.0, f.T10 / pi])
    w1 = np.array([1.0 / b, 0.5 - a, f.T11 / (2 * pi)])
    return {"n0": n0, "n1": n1, "n2": n2, "r": r, "w0": w0, "w1": w1}


class _NoFlap:
    T1 = T3 = T4 = T5 = T7 = T8 = T9 = T10 = T11 = T12 = T13 = 0.0


_NO_FLAP = _NoFlap()


def _steady_divergence(section: TypicalSection) -> float | None:
    from .flutter import divergence_pressures

    a0 = section.aerodynamics("steady").polynomial[0]
    q = divergence_pressures(section.stiffness_matrix, a0)
    return float(q[0]) if q.size else None


@dataclass(frozen=True)
class SectionProperties(Result):
    """The properties of a typical section, in both forms (docs/model-reference.md)."""

    semichord: float = value("m", "b")
    a: float = value("", "elastic axis aft of mid-chord, in semichords")
    x_theta: float = value("", "centre of gravity aft of the elastic axis, in semichords")
    mu: float = value("", "mass ratio m / (pi rho b^2)")
    r2: float = value("", "I_theta / (m b^2)")
    sigma: float = value("", "omega_h / omega_theta")
    omega_theta_rad_s: float = value("rad/s", "uncoupled pitch frequency")
    omega_h_rad_s: float = value("rad/s", "uncoupled plunge frequency")
    air_density: float = value("kg/m^3", "rho")
    mass: float = value("kg/m", "m, per unit span")
    static_moment: float = value("kg", "S_theta = m b x_theta, per unit span")
    inertia: float = value("kg m", "I_theta about the elastic axis, per unit span")
    plunge_stiffness: float = value("N/m^2", "k_h per unit span")
    pitch_stiffness: float = value("N/rad", "k_theta per unit span")
    reference_speed: float = value("m/s", "b omega_theta")
    coordinates: list = value("", "the coordinates, in order")
    mode_names: list = value("", "in-vacuo modes by their largest coordinate")
    natural_frequencies_rad_s: np.ndarray = value("rad/s", "coupled in-vacuo frequencies")
    natural_frequencies_hz: np.ndarray = value("Hz", "coupled in-vacuo frequencies")
    mode_shapes: np.ndarray = value("", "in-vacuo modes, one list per mode (h [m], theta ...)")
    divergence_speed: float | None = value("m/s", "steady-aerodynamics divergence speed")
    divergence_speed_ratio: float | None = value("", "U_D / (b omega_theta)")
    flap_hinge: float | None = value("", "c, hinge aft of mid-chord in semichords")
    flap_lift_slope: float | None = value("1/rad", "c_l_beta = 2 T10 (thin airfoil)")
    flap_moment_slope: float | None = value("1/rad", "c_m_beta about the quarter chord")
    conventions: str = value("", "sign conventions")
    elastic_axis: float = value("", "x of the elastic axis / b", table=False)
    center_of_gravity: float = value("", "x of the centre of gravity / b", table=False)

    def plot(self, ax: Any = None) -> Any:
        """The section: chord, elastic axis, centre of gravity, aerodynamic centre, hinge."""
        ax = new_axes(ax)
        b = 1.0
        ax.plot([-b, b], [0, 0], color="k", lw=3)
        marks = [
            (-0.5, "AC", "^", "C2"),
            (self.elastic_axis, "EA", "o", "C0"),
            (self.center_of_gravity, "CG", "s", "C3"),
        ]
        if self.flap_hinge is not None:
            marks.append((self.flap_hinge, "hinge", "D", "C1"))
        for x, label, marker, color in marks:
            ax.plot([x], [0], marker, color=color, ms=9, label=f"{label} (x/b = {x:g})")
        ea = self.elastic_axis
        ax.annotate("", (ea, -0.35), (ea, -0.05), arrowprops={"arrowstyle": "->"})
        ax.text(ea + 0.03, -0.3, "h (down)")
        ax.annotate("", (-0.5, 0.4), (-0.5, 0.05), arrowprops={"arrowstyle": "->"})
        ax.text(-0.47, 0.35, "L (up)")
        ax.annotate(  # nose up: the side ahead of the elastic axis moves up (clockwise)
            "",
            (ea - 0.12, 0.16),
            (ea - 0.16, -0.08),
            arrowprops={"arrowstyle": "->", "connectionstyle": "arc3,rad=-0.5"},
        )
        ax.text(ea - 0.08, 0.2, "θ (nose up)")
        ax.annotate("U", (-1.05, 0.15), (-1.4, 0.15), va="center", arrowprops={"arrowstyle": "->"})
        ax.set_xlim(-1.5, 1.2)
        ax.set_ylim(-0.5, 0.5)
        ax.set_xlabel("x / b (aft of mid-chord)")
        ax.set_yticks([])
        ax.set_title("Typical section and sign conventions")
        ax.legend(loc="lower right", fontsize="small")
        return ax


def _default_speed_max(section: TypicalSection) -> float:
    return 3.0 * section.reference_speed * math.sqrt(section.mu_value * section.r2_value)


StructuralDamping = (
    quantity("dimensionless", "nonnegative") | list[quantity("dimensionless", "nonnegative")]
)
"""``structural_damping``: g of every mode, or one g per in-vacuo mode."""


def with_structural_damping(system: AeroelasticSystem, g: float | list[float]):
    """``system`` with the hysteretic damping G of g (:func:`.flutter.hysteretic_damping`)."""
    hysteretic = hysteretic_damping(system.mass, system.stiffness, g)
    return system if hysteretic is None else dataclasses.replace(system, hysteretic=hysteretic)


def flutter_setting_problems(
    settings: Mapping[str, Any],
    speed_max: float,
    damping: str | None = None,
    modes: int | None = None,
) -> list[Problem]:
    """The cross-key rules of a flutter analysis's settings, for any system (model.schema).

    ``method = "p"`` needs aerodynamics without C(k) (steady or quasi-steady), ``"k"`` forces
    that depend on k, and no structural damping (``damping`` names the system's, when it has
    some); ``speed_max`` (the one used: given, or the system's default) exceeds
    ``speed_min``; ``structural_damping`` is one number or one per mode (``modes``), and
    not with ``"p"``.
    """
    method, aerodynamics = settings["method"], settings["aerodynamics"]
    problems = []
    if method == "p" and aerodynamics == "unsteady":
        problems.append(
            Problem("method", "'p' needs aerodynamics = 'steady' or 'quasi_steady' (use 'pk')")
        )
    if method == "k" and aerodynamics == "steady":
        problems.append(
            Problem("method", "'k' needs forces that depend on k ('quasi_steady', 'unsteady')")
        )
    if method == "k" and damping is not None:
        problems.append(Problem("method", f"'k' takes no {damping} (use 'pk')"))
    g = np.atleast_1d(np.asarray(settings.get("structural_damping", 0.0), dtype=float))
    if method == "p" and np.any(g):
        problems.append(Problem("method", "'p' takes no structural_damping (use 'pk' or 'k')"))
    if modes is not None and g.size not in (1, modes):
        problems.append(
            Problem(
                "structural_damping",
                f"must be one number or one per mode ({modes} modes, got {g.size})",
            )
        )
    low = settings["speed_min"]
    if speed_max <= low:
        problems.append(Problem("speed_max", f"must exceed speed_min ({low:g} m/s)"))
    return problems


def _speed_max(section: TypicalSection, speed_max: float | None) -> float:
    """The end of the sweep: given, or 3 b omega_theta sqrt(mu r2)."""
    return speed_max if speed_max is not None else _default_speed_max(section)


def _flutter_problems(system: TypicalSection, settings: Mapping[str, Any]) -> list[Problem]:
    """The flutter settings (:func:`flutter_setting_problems`), and a flap inertia for a
    flexible flap."""
    damping = "structural damping ratios" if np.any(system.damping_matrix) else None
    top = _speed_max(system, settings["speed_max"])
    problems = flutter_setting_problems(settings, top, damping, len(system.coordinates))
    if system.flexible_flap and system.flap_inertia is None:
        problems.append(
            Problem("flap_inertia", "is required for flutter with a flexible flap (flap_stiffness)")
        )
    return problems


@analysis(check=_flutter_problems)
def flutter_analysis(
    system: TypicalSection,
    *,
    method: Literal["p", "k", "pk"] = "pk",
    aerodynamics: Literal["steady", "quasi_steady", "unsteady"] = "unsteady",
    apparent_mass: bool = True,
    theodorsen_function: Literal["exact", "rt_jones", "wp_jones"] = "exact",
    speed_min: quantity("velocity", "nonnegative") = 0.0,
    speed_max: quantity("velocity", "positive") | None = None,
    points: Annotated[int, Field(ge=2, le=1_000_000)] = 201,
    tolerance: Annotated[float, Field(gt=0, lt=0.1)] = 1e-10,
    max_iterations: Annotated[int, Field(ge=1, le=10_000)] = 100,
    structural_damping: StructuralDamping = 0.0,
) -> FlutterResult:
    """Flutter (and divergence) of a typical section by the p, k or p-k method.

    Parameters
    ----------
    system : TypicalSection
    method : {"pk", "p", "k"}
        ``p``: exact eigenvalues with steady or quasi-steady aerodynamics; ``k``: V-g with
        artificial structural damping (no viscous damping; not with steady aerodynamics,
        whose forces do not depend on k, so that g = 0 says nothing); ``pk``: iteration on
        k per speed and mode (any aerodynamics).
    aerodynamics : {"unsteady", "quasi_steady", "steady"}
        Theodorsen's C(k); C = 1; or the steady lift 2 pi rho U^2 b theta.
    apparent_mass : bool
        Keep the apparent-mass (acceleration) terms (quasi-steady and unsteady).
    theodorsen_function : {"exact", "rt_jones", "wp_jones"}
        C(k) exact, or R.T. Jones's or W.P. Jones's approximation.
    speed_min : float or str [m/s]
        Lowest speed of the sweep (default 0).
    speed_max : float or str [m/s], optional
        Highest speed (default 3 b omega_theta sqrt(mu r2)).
    points : int
        Speeds in the sweep (k method: reduced frequencies).
    tolerance : float
        p-k convergence in k (relative).
    max_iterations : int
        p-k iterations per point.
    structural_damping : float or list of float
        Structural (hysteretic) damping g: one for every mode (the stiffness K (1 + i g)), or
        one per in-vacuo mode, lowest first. The k method takes K + iG as it is; the p-k
        method the equivalent viscous damping G / omega (H&P chapter 5); not with ``p``.

    Returns
    -------
    FlutterResult
        ``flutter_speed``, ``flutter_speed_ratio``, ``flutter_frequency_rad_s``,
        ``reduced_frequency``, ``crossings``, ``hump_modes``, ``divergence_speed``, and the
        V-g / V-f curves (``speeds``, ``damping``, ``frequencies_rad_s``, one list per mode).

    Examples
    --------
    >>> s = TypicalSection(semichord=1, a=-0.2, x_theta=0.1, mu=20, r2=0.24, sigma=0.4,
    ...                    omega_theta=1)
    >>> r = flutter_analysis(s, method="p", aerodynamics="steady", speed_max=3)
    >>> round(r.flutter_speed_ratio, 4), round(r.divergence_speed_ratio, 4)
    (1.8425, 2.8284)
    """
    top = _speed_max(system, speed_max)
    aero = system.aeroelastic_system(
        model=aerodynamics, apparent_mass=apparent_mass, theodorsen_function=theodorsen_function
    )
    aero = with_structural_damping(aero, structural_damping)
    speeds = np.linspace(speed_min, top, points)
    return solve_flutter(
        aero,
        method=method,
        speeds=speeds,
        reduced_frequencies=k_grid(aero, speed_min, top, points) if method == "k" else None,
        tolerance=tolerance,
        max_iterations=max_iterations,
    )
