r"""Discrete 1-cosine gusts of every aeroelastic model: the tuned-gust search of CS-25.341(a)
(FAR 25.341(a)) over the gust gradient lengths, by the frequency domain and by the
rational-function state space.

**The gust** (CS-25.341(a)(2), (4)): a vertical gust met in level flight,

.. math:: U(s) = \frac{U_{ds}}{2}\Big[1 - \cos\frac{\pi s}{H}\Big],\quad 0 \le s \le 2H,
          \qquad U_{ds} = U_{ref}\,F_g\,\Big(\frac{H}{350\ \mathrm{ft}}\Big)^{1/6},

s the distance penetrated (s = U t), H the gradient length (the distance along the flight
path for the gust to reach its peak), searched from 30 to 350 ft (9.144 to 106.68 m) for
the critical response of each load (14 CFR 25.341(a)(3); CS-25.341(a)(3) writes the range
in rounded metres, 9 to 107 m, and U_ds with (H / 107 m)^(1/6): 0.05 % below the feet's at
the same H, which is what is computed here). U_ref (EAS) at airplane speeds between V_B and
V_C falls linearly from 17.07 m/s (56.0 ft/s) at sea level to 13.41 m/s (44.0 ft/s) at
4,572 m (15,000 ft) and on to 6.36 m/s (20.86 ft/s) at 18,288 m (60,000 ft) (14 CFR
25.341(a)(5)(i), Amdt 25-86, 1996; the metres are CS-25's); at the dive speed V_D it is half
(25.341(a)(5)(ii)). The flight profile alleviation factor (25.341(a)(6)) is F_g = (F_gz +
F_gm) / 2 at sea level, F_gz = 1 - Z_mo / 250,000 ft (76,200 m), F_gm = (R_2 tan(pi R_1 /
4))^(1/2) (R_1 = MLW / MTOW, R_2 = MZFW / MTOW, Z_mo the maximum operating altitude of
25.1527), rising linearly to 1 at Z_mo (:func:`flight_profile_alleviation`). The EAS is
turned into the true gust velocity with the model's density, U_TAS = U_EAS (rho_0 /
rho)^(1/2). The continuous turbulence of 25.341(b) and Appendix G (von Karman, L = 2,500
ft) is :func:`aerovib.aero.random.gust`.

**Frequency domain** (Hoblit, *Gust Loads on Aircraft*, AIAA, 1988, chapter 4; Wright &
Cooper, *Introduction to Aircraft Aeroelasticity and Loads*, 2nd ed., 2015, chapter 16): on
one time grid of N samples (dt, N dt long enough for the slowest aeroelastic pole to decay
by e^-10 after the longest gust), the gust's discrete Fourier transform W(omega_j) (of its
samples, real FFT) times the aeroelastic transfer function of each output,

.. math:: H_y(\omega) = c \cdot [K - \omega^2 M + i\omega C - q Q(k)]^{-1}\,
          \frac{q}{U}\,G(k) \quad(\text{or the summed loads}),

transformed back, y(t) = IFFT[H_y W]. The time is penetration from the gust's phase
reference (the leading edge at the root, x = 0). The loads are the root shear, bending
moment and torque by force summation (the model's ``summed_loads``), and by the
mode-displacement method where the model has it, as in :func:`aerovib.aero.random.gust`.

**State space**: the same encounter by the rational-function model of
:mod:`aerovib.aero.control` (Roger's fit of Q(k) and of the gust forces,
:mod:`aerovib.aero.rational`) integrated exactly with a first-order hold; its peaks of the
model's own output rows (displacements, the mode-displacement loads) against the frequency
domain's give ``state_space_difference``, which must lie near the fits' errors. On the
lifting surface the forces above the tabulated k_max are continuations
(:mod:`aerovib.aero.lattice_loads`): ``share_above_table`` says how much of the gust's
energy lies there (the shortest gust the most).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Annotated, Any, Literal

import numpy as np
from pydantic import Field

from ..errors import Problem
from ..results import Result, new_axes, value
from ..schema import analysis
from ..units import quantity
from .lifting_surface import LiftingSurfaceWing
from .modal_lifting_surface import LiftingSurface
from .modal_lifting_surface_loads import noted_rows, why_no_root_loads
from .section import TypicalSection
from .wing import Wing

__all__ = [
    "GRADIENT_LENGTHS",
    "DiscreteGustResult",
    "design_gust_velocity",
    "discrete_gust",
    "flight_profile_alleviation",
    "one_minus_cosine",
    "reference_gust_velocity",
]

FOOT = 0.3048
GRADIENT_LENGTHS = (30 * FOOT, 350 * FOOT)
"""H from 30 to 350 ft [m] (14 CFR 25.341(a)(3); CS-25's 9 to 107 m rounded)."""

REFERENCE_GUST = ((0.0, 17.07), (4572.0, 13.41), (18288.0, 6.36))
"""(altitude [m], U_ref EAS [m/s]) between V_B and V_C, linear between (25.341(a)(5)(i):
56.0, 44.0 and 20.86 ft/s EAS at 0, 15,000 and 60,000 ft)."""


def reference_gust_velocity(altitude: float, design_speed: Literal["vc", "vd"] = "vc") -> float:
    """U_ref [m/s EAS] at ``altitude`` [m] (25.341(a)(5)): between V_B and V_C linear from
    17.07 m/s (56.0 ft/s) at sea level to 13.41 m/s at 4,572 m and 6.36 m/s at 18,288 m
    (constant beyond: the rule stops at 60,000 ft); at V_D half (25.341(a)(5)(ii)).

    >>> reference_gust_velocity(0.0), reference_gust_velocity(4572.0, "vd")
    (17.07, 6.705)
    """
    h, u = zip(*REFERENCE_GUST, strict=True)
    value_ = float(np.interp(altitude, h, u))
    return value_ / 2 if design_speed == "vd" else value_


def flight_profile_alleviation(
    altitude: float,
    max_operating_altitude: float,
    landing_weight_ratio: float,
    zero_fuel_weight_ratio: float,
) -> float:
    """F_g (25.341(a)(6)): (F_gz + F_gm) / 2 at sea level, F_gz = 1 - Z_mo / 250,000 ft
    (76,200 m), F_gm = (R_2 tan(pi R_1 / 4))^(1/2) with R_1 = MLW / MTOW and R_2 = MZFW /
    MTOW, rising linearly to 1 at Z_mo [m], the maximum operating altitude (25.1527).

    >>> round(flight_profile_alleviation(0.0, 12_500.0, 0.85, 0.75), 6)
    0.802444
    """
    f_gz = 1.0 - max_operating_altitude / 76_200.0
    f_gm = math.sqrt(zero_fuel_weight_ratio * math.tan(math.pi * landing_weight_ratio / 4))
    sea = 0.5 * (f_gz + f_gm)
    return float(np.interp(altitude, [0.0, max_operating_altitude], [sea, 1.0]))


def design_gust_velocity(gradient_length: Any, reference: float, alleviation: float) -> Any:
    """U_ds = U_ref F_g (H / 350 ft)^(1/6) (25.341(a)(4)), in the units of ``reference``."""
    return reference * alleviation * (np.asarray(gradient_length) / (350 * FOOT)) ** (1 / 6)


def one_minus_cosine(time: Any, speed: float, gradient_length: float, velocity: float) -> Any:
    """w_g(t) = (U_ds / 2)(1 - cos(pi U t / H)) for 0 <= U t <= 2H, else 0 [m/s]."""
    s = speed * np.asarray(time, dtype=float)
    inside = (s >= 0) & (s <= 2 * gradient_length)
    return np.where(inside, 0.5 * velocity * (1 - np.cos(math.pi * s / gradient_length)), 0.0)


# -- the result ---------------------------------------------------------------------------------
@dataclass(frozen=True)
class DiscreteGustResult(Result):
    """The tuned 1-cosine gust search (docs/model-reference.md, ``discrete_gust``)."""

    headline = ("peak_root_moment", "critical_gradient_length", "state_space_difference")

    speed: float = value("m/s", "U (true airspeed)")
    altitude: float = value("m", "the altitude of U_ref (ISA of the model's density if not given)")
    reference_gust_velocity: float = value("m/s", "U_ref, EAS (CS-25.341(a)(5))")
    flight_profile_alleviation: float = value("", "F_g")
    gradient_lengths: np.ndarray = value("m", "H searched", axis="gradient length")
    design_gust_velocities: np.ndarray = value("m/s", "U_ds at each H, true airspeed")
    peaks: dict = value("", "each output's largest |value| at each H (frequency domain)")
    peak: dict = value("", "each output's largest |value| over the H")
    critical_gradient_lengths: dict = value("m", "each output's H of its largest peak")
    peak_root_moment: float | None = value("N m", "wing: largest |root bending moment|, summed")
    critical_gradient_length: float = value("m", "H of the headline load's largest peak")
    units: dict = value("", "unit of every output")
    time: np.ndarray = value("s", "sample times of the histories", axis="time")
    gust_velocity: np.ndarray = value("m/s", "w_g at the critical H")
    responses: dict = value("", "each output against time at the critical H")
    state_space_peaks: dict | None = value(
        "", "peaks of the model's output rows by the rational-function state space, per H"
    )
    state_space_difference: float | None = value(
        "", "max over those outputs and H of |peak (state space) / peak (frequency) - 1|"
    )
    fit_error: float | None = value("", "fit error of Q(k) of the state-space model")
    gust_fit_error: float | None = value("", "Roger fit error of the gust forces")
    samples: int = value("", "samples of the FFT time grid")
    share_above_table: float | None = value(
        "", "lattice: the largest share over H of the gust's energy above the tabulated k_max"
    )
    root_loads_note: str | None = value(
        "", "why peak_root_moment is null (a mode set without grid masses)", table=False
    )

    def summary(self) -> list[tuple[str, str, str]]:
        rows = noted_rows(super().summary(), ("peak_root_moment",), self.root_loads_note)
        for name, v in self.peak.items():
            h = self.critical_gradient_lengths[name]
            rows.append((f"peak {name}", f"{v:.6g} {self.units[name]}", f"at H = {h:.4g} m"))
        return rows

    def figures(self) -> dict[str, Any]:
        return {"peaks": self.plot, "response": self.plot_response}

    def plot(self, ax: Any = None) -> Any:
        """Each output's peak, divided by its largest, against the gradient length."""
        ax = new_axes(ax)
        for name, p in self.peaks.items():
            p = np.asarray(p)
            if p.max() > 0:
                ax.plot(self.gradient_lengths, p / p.max(), ".-", label=name)
        ax.set_xlabel("gradient length H [m]")
        ax.set_ylabel("peak / largest peak")
        ax.set_title(f"Tuned 1-cosine gust at {self.speed:.4g} m/s")
        ax.legend(loc="best", fontsize="small")
        return ax

    def plot_response(self, ax: Any = None) -> Any:
        """Each output divided by its peak against time, at the critical H."""
        ax = new_axes(ax)
        for name, y in self.responses.items():
            y = np.asarray(y)
            top = np.abs(y).max()
            if top > 0:
                ax.plot(self.time, y / top, label=name)
        ax.set_xlabel("t [s]")
        ax.set_ylabel("response / peak")
        ax.set_title(f"1-cosine gust, H = {self.critical_gradient_length:.4g} m")
        ax.legend(loc="best", fontsize="small")
        return ax


# -- the analysis -------------------------------------------------------------------------------
Model = TypicalSection | Wing | LiftingSurfaceWing | LiftingSurface


def _problems(system: Model, settings: Mapping[str, Any]) -> list[Problem]:
    """Gradient lengths positive and distinct; the model's own rules."""
    problems = []
    h = settings.get("gradient_lengths")
    if h is not None and (len(h) < 1 or len(set(h)) != len(h)):
        problems.append(Problem("gradient_lengths", "must be distinct lengths"))
    return problems + system.analysis_problems("discrete_gust", settings)


def _grid(poles: np.ndarray, speed: float, lengths: np.ndarray, samples: int | None):
    """dt and N of the FFT grid: the shortest gust resolved (64 samples) and the highest
    pole (10 per period); the longest gust and e^-10 of the slowest decay."""
    decay = np.abs(poles.real)
    decay = float(decay[decay > 1e-9 * np.abs(poles).max()].min(initial=np.inf))
    top = float(np.abs(poles.imag).max(initial=0.0))
    dt = 2 * lengths.min() / speed / 64
    if top > 0:
        dt = min(dt, 2 * math.pi / top / 10)
    duration = 2 * lengths.max() / speed + (10 / decay if np.isfinite(decay) else 0.0)
    duration = max(duration, 4 * 2 * lengths.max() / speed)
    n = samples or int(2 ** math.ceil(math.log2(duration / dt)))
    return min(dt, duration / n) if samples is None else duration / n, n


@analysis(check=_problems)
def discrete_gust(
    system: Model,
    *,
    speed: quantity("velocity", "positive"),
    altitude: quantity("length") | None = None,
    gradient_lengths: list[quantity("length", "positive")] | None = None,
    gradient_points: Annotated[int, Field(ge=1, le=200)] = 12,
    design_speed: Literal["vc", "vd"] = "vc",
    flight_profile_alleviation: Annotated[float, Field(gt=0, le=1)] = 1.0,
    reference_gust_velocity: quantity("velocity", "positive") | None = None,
    samples: Annotated[int, Field(ge=256, le=2**20)] | None = None,
    sears: Literal["exact", "kussner", "quasi_steady"] = "exact",
    state_space: bool = True,
    lag_roots: list[Annotated[float, Field(gt=0)]] | None = None,
    reduced_frequency_max: Annotated[float, Field(gt=0, le=100)] = 2.0,
    approximation: Literal["roger", "minimum_state"] = "roger",
) -> DiscreteGustResult:
    """Tuned discrete 1-cosine gusts (CS-25.341(a)): peaks of every output against H.

    Parameters
    ----------
    system : TypicalSection, Wing, LiftingSurfaceWing or LiftingSurface
    speed : float or str [m/s]
        U (true airspeed), below the flutter and divergence speeds.
    altitude : float or str [m], optional
        Where U_ref is read (default the ISA altitude of the model's air density).
    gradient_lengths : list of float or str [m], optional
        H to search (default ``gradient_points`` from 30 to 350 ft).
    gradient_points : int
        H of the default search (default 12).
    design_speed : {"vc", "vd"}
        U_ref at the design cruise speed, or half of it at the dive speed.
    flight_profile_alleviation : float
        F_g, 0 < F_g <= 1 (default 1: no alleviation; see :func:`flight_profile_alleviation`
        for CS-25's formula).
    reference_gust_velocity : float or str [m/s], optional
        U_ref (EAS) in place of CS-25's value at ``altitude``.
    samples : int, optional
        N of the FFT time grid (default: from the poles and the gusts, a power of 2).
    sears : {"exact", "kussner", "quasi_steady"}
        Strip theory's Sears function (the frequency domain's; the state space fits Sears &
        Sparks' ``kussner`` form, so that ``kussner`` compares the two on one gust model).
        The doublet lattice has its own gust.
    state_space : bool
        Also run each gust through the rational-function state space and compare.
    lag_roots : list of float, optional
        Roger's lag roots of the state space (default 0.05, 0.2, 0.5, 1.0).
    reduced_frequency_max : float
        End of the fitted k range (default 2).
    approximation : {"roger", "minimum_state"}
        The rational function of Q(k) in the state space (:mod:`aerovib.aero.rational`).

    Returns
    -------
    DiscreteGustResult
        ``peaks`` per output and H, ``critical_gradient_lengths``, ``peak_root_moment``,
        the time histories at the critical H, ``state_space_difference``.
    """
    from .atmosphere import SEA_LEVEL_DENSITY, density_altitude
    from .random import _frf, _poles

    aero = system.aeroelastic_system()
    rho = system.air_density
    h_alt = altitude if altitude is not None else density_altitude(rho)
    u_ref = reference_gust_velocity or _reference(h_alt, design_speed)
    lengths = np.asarray(
        gradient_lengths
        if gradient_lengths is not None
        else np.linspace(*GRADIENT_LENGTHS, gradient_points),
        dtype=float,
    )
    lengths = np.sort(lengths)
    u_ds = design_gust_velocity(lengths, u_ref, flight_profile_alleviation)
    u_ds = u_ds * math.sqrt(SEA_LEVEL_DENSITY / rho)  # EAS to TAS
    poles = _poles(aero, speed)
    dt, n = _grid(poles, speed, lengths, samples)
    t = dt * np.arange(n)
    omega = 2 * math.pi * np.fft.rfftfreq(n, dt)
    k = omega * aero.semichord / speed
    q = 0.5 * rho * speed**2
    x = _frf(aero, speed, omega, q / speed * system.gust_force(k, sears))
    outputs = system.response_outputs()
    transfer, units = {}, {}
    summed = None
    if any(row is None for row, _ in outputs.values()):
        applied = q / speed * system.gust_strips(k, sears)
        summed = system.summed_loads(omega, k, x, applied, q, "unsteady", True)
    for name, (row, unit) in outputs.items():
        transfer[name] = summed[name] if row is None else x @ row
        units[name] = unit
    gusts = np.stack([one_minus_cosine(t, speed, h, u) for h, u in zip(lengths, u_ds, strict=True)])
    spectrum = np.fft.rfft(gusts, axis=1)  # (H, n/2 + 1)
    table = getattr(system, "frequencies", None)  # the lattice's tabulated k, if any
    share = None
    if table is not None:
        energy = np.abs(spectrum) ** 2
        above = energy[:, k > table[-1]].sum(axis=1) / energy.sum(axis=1)
        share = float(above.max())
    histories = {
        name: np.fft.irfft(tf[None] * spectrum, n, axis=1) for name, tf in transfer.items()
    }
    peaks = {name: np.abs(y).max(axis=1) for name, y in histories.items()}
    head = "root_moment" if "root_moment" in peaks else next(iter(peaks))
    critical = int(np.argmax(peaks[head]))
    ss_peaks = difference = fit_error = gust_fit_error = None
    if state_space:
        low = np.abs(poles.imag)
        low = float(low[low > 0].min(initial=2 * math.pi / t[-1]))
        window = 2 * lengths.max() / speed + 3 * 2 * math.pi / low  # the gust, 3 periods more
        ss_peaks, fd, fit_error, gust_fit_error = _state_space(
            system,
            speed,
            t,
            gusts,
            x,
            spectrum,
            lag_roots,
            reduced_frequency_max,
            window,
            approximation,
        )
        difference = max(float(np.max(np.abs(ss_peaks[name] / fd[name] - 1))) for name in ss_peaks)
        ss_peaks = {name: v.tolist() for name, v in ss_peaks.items()}
    note = why_no_root_loads(system, peaks)
    return DiscreteGustResult(
        speed=speed,
        altitude=float(h_alt),
        reference_gust_velocity=float(u_ref),
        flight_profile_alleviation=flight_profile_alleviation,
        gradient_lengths=lengths,
        design_gust_velocities=u_ds,
        peaks={name: p.tolist() for name, p in peaks.items()},
        peak={name: float(p.max()) for name, p in peaks.items()},
        critical_gradient_lengths={name: float(lengths[np.argmax(p)]) for name, p in peaks.items()},
        peak_root_moment=float(peaks["root_moment"].max()) if "root_moment" in peaks else None,
        critical_gradient_length=float(lengths[critical]),
        units=units,
        time=t,
        gust_velocity=gusts[critical],
        responses={name: y[critical] for name, y in histories.items()},
        state_space_peaks=ss_peaks,
        state_space_difference=difference,
        fit_error=fit_error,
        gust_fit_error=gust_fit_error,
        samples=n,
        share_above_table=share,
        root_loads_note=note,
    )


def _reference(altitude: float, design_speed: str) -> float:
    return reference_gust_velocity(altitude, design_speed)


def _state_space(
    system, speed, t, gusts, x, spectrum, lag_roots, reduced_frequency_max, window, approximation
):
    """Peaks of the model's output rows by the Roger state space (each H), and the same
    rows' peaks by the frequency domain, over the first ``window`` seconds (the gust and
    three periods of the lowest mode: where the peaks are)."""
    from .control import LAG_ROOTS, _actuator, control_plant, first_order_hold, roger_fit
    from .control import state_space as build

    plant = control_plant(system)
    rfa = roger_fit(plant, lag_roots or LAG_ROOTS, reduced_frequency_max, approximation)
    ss, *_ = build(plant, rfa, speed, actuator_frequency=_actuator(plant, None))
    rows = {name: row for name, (row, _) in plant.outputs.items()}
    n = t.size
    steps = min(n, math.ceil(window / (t[1] - t[0])) + 1)
    phi, g0, g1 = first_order_hold(ss, float(t[1] - t[0]))
    # the gusts are the second input; every H at once
    top = _output_peaks(phi, g0[:, 1], g1[:, 1], ss.C[: len(rows)], gusts, steps)
    ss_peaks = {name: top[:, i] for i, name in enumerate(rows)}
    fd = {
        name: np.abs(np.fft.irfft((x @ row)[None] * spectrum, n, axis=1)[:, :steps]).max(axis=1)
        for name, row in rows.items()
    }
    return ss_peaks, fd, rfa.fit_error, rfa.gust_fit_error


BLOCK_STEPS = 64
"""Steps per block of :func:`_output_peaks`."""


def _output_peaks(
    phi: np.ndarray,
    g0: np.ndarray,
    g1: np.ndarray,
    c: np.ndarray,
    u: np.ndarray,
    steps: int,
    block: int = BLOCK_STEPS,
) -> np.ndarray:
    """max over k < ``steps`` of |C x_k|, x_{k+1} = Phi x_k + g0 u_k + g1 (u_{k+1} - u_k) from
    x_0 = 0, for each row of ``u`` (one input history each): shape (rows of u, rows of C).

    The recurrence is lifted to blocks of L = ``block`` steps (block-state form; Chen,
    *Linear System Theory and Design*, 3rd ed., section 4.2's solution of the discrete state
    equation, taken L steps at a time). From a block's first state x_s,

        y_{s+i} = C Phi^i x_s + sum_{k<i} (h0_{i-1-k} u_{s+k} + h1_{i-1-k} du_{s+k}),

    with the Markov parameters h_m = C Phi^m g, and the next block starts at
    x_{s+L} = Phi^L x_s + sum_k Phi^{L-1-k} (g0 u_{s+k} + g1 du_{s+k}). Only the block starts
    are stepped one by one (steps / L small products); the outputs are matrix products over
    all blocks at once, the same numbers as the step-by-step recurrence to round-off, in
    O(steps L) per output instead of a Python step per sample.
    """
    count, n = u.shape[0], phi.shape[0]
    blocks = -(-(steps - 1) // block) if steps > 1 else 0
    if blocks == 0:
        return np.zeros((count, c.shape[0]))
    span = blocks * block
    v = np.zeros((count, span + 1))  # the inputs, padded: only outputs at k >= steps see it
    v[:, : min(span + 1, u.shape[1])] = u[:, : span + 1]
    du = np.diff(v, axis=1)[:, :span].reshape(count, blocks, block)
    v = v[:, :span].reshape(count, blocks, block)
    powers = [np.eye(n)]
    for _ in range(block):
        powers.append(phi @ powers[-1])
    within = np.stack(powers[:block])  # Phi^i, i < L: (L, n, n)
    cp = c @ within  # C Phi^i: (L, r, n)
    h0, h1 = cp @ g0, cp @ g1  # Markov parameters (L, r)
    lower = np.arange(block)[:, None] > np.arange(block)[None, :]  # i > k
    lag = np.clip(np.subtract.outer(np.arange(block), np.arange(block)) - 1, 0, None)  # i-1-k
    t0 = np.where(lower[..., None], h0[lag], 0.0)  # (i, k, r)
    t1 = np.where(lower[..., None], h1[lag], 0.0)
    into = within[::-1]  # Phi^{L-1-k}, k < L
    w0, w1 = into @ g0, into @ g1  # (L, n)
    forcing = v @ w0 + du @ w1  # (count, blocks, n)
    starts = np.zeros((count, blocks, n))
    last = powers[block].T
    for b in range(blocks - 1):
        starts[:, b + 1] = starts[:, b] @ last + forcing[:, b]
    y = np.einsum("cbn,irn->cbir", starts, cp, optimize=True)
    y += np.einsum("cbk,ikr->cbir", v, t0, optimize=True)
    y += np.einsum("cbk,ikr->cbir", du, t1, optimize=True)
    y = y.reshape(count, span, -1)[:, :steps]
    return np.max(np.abs(y), axis=1)
