"""Verification cases of the single-degree-of-freedom oscillator (Rao, chapters 2 to 4).

Free vibration, harmonic forcing (with Coulomb friction against Den Hartog's exact solution),
vibration instruments and transient responses (steps, impulses, pulses, shock spectra,
periodic forcing). The systems that ship as examples are read from ``examples/``.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

from .case import CLOSED_FORM, Case, digits
from .models import aerovib, example_system, sdof_system
from .sources import RAO

__all__ = ["CASES"]


def _step() -> Any:
    return aerovib().step(example_system("step_and_impulse"), force_amplitude="100 N")


def _impulse() -> Any:
    return aerovib().impulse(example_system("step_and_impulse"), impulse="5 N s")


def _blast() -> Any:
    force = {"table": {"time": [0, 0.1], "value": ["100 kN", "0 kN"]}}
    return aerovib().forcing(
        example_system("blast_load"), force=force, duration="1 s", time_step="1 ms"
    )


def _shock() -> Any:
    system = example_system("packaged_instrument_shock")  # 2 kg at 25 Hz
    pulse = {"pulse": "half_sine", "amplitude": "30 g_n", "duration": "11 ms"}
    return aerovib().shock_spectrum(
        system, base_acceleration=pulse, frequency_min="1 Hz", frequency_max="1 kHz"
    )


def _square_wave() -> Any:
    force = {
        "periodic": {"wave": "square", "amplitude": "10 N", "period": "1 s", "tolerance": 1e-8}
    }
    return aerovib().forcing(example_system("square_wave_forcing"), force=force)


def _road(speed_kmh: float) -> Any:
    w = 2 * math.pi * (speed_kmh / 3.6) / 6.0
    system = example_system("vehicle_on_sinusoidal_road")
    return aerovib().harmonic(system, base_amplitude="0.05 m", frequency=w)


def _fan() -> Any:
    system = example_system("unbalanced_fan")  # 380 kg, 45 mm static deflection
    return aerovib().harmonic(system, unbalance="0.15 kg m", frequency="1750 rpm")


def _accelerometer() -> Any:
    system = example_system("accelerometer_design")
    return aerovib().instrument_design(
        system, type="accelerometer", max_error="1 %", frequency_max="1 kHz"
    )


def _vibrometer() -> Any:
    return aerovib().instrument(
        example_system("vibrometer"),
        type="seismometer",
        max_error="1 %",
        frequency="40 rad/s",
        recorded_amplitude="4 mm",
    )


def _coulomb_forced(key: str = "amplitude") -> Callable[[], float]:
    def compute() -> float:
        system = sdof_system(mass=10, stiffness=1000, friction_force=20)
        return getattr(aerovib().harmonic(system, force_amplitude=100, frequency=6), key)

    return compute


_B = 4 * 20 / (math.pi * 100)  # Coulomb: 4 F_friction / (pi F0)


def _den_hartog_coulomb(r: float, beta: float) -> float:
    """Den Hartog (1931): X k / F0 of the continuous motion without viscous damping."""
    u = math.sin(math.pi / r) / (r * (1 + math.cos(math.pi / r)))
    return math.sqrt(1 / (1 - r * r) ** 2 - (beta * u) ** 2)


CASES: tuple[Case, ...] = (
    # -- sdof properties and free vibration ------------------------------------------------
    Case(
        id="sdof-natural-frequency",
        area="sdof free",
        problem="10 kg on 4 kN/m: w_n = sqrt(k / m)",
        source=f"{RAO}, section 2.2",
        reference=20.0,
        compute=lambda: sdof_system(mass="10 kg", stiffness="4 kN/m").natural_frequency_rad_s,
        tolerance=CLOSED_FORM,
        unit="rad/s",
        value="exact",
        method="closed form",
    ),
    Case(
        id="sdof-static-deflection",
        area="sdof free",
        problem="10 kg on 4 kN/m: static deflection m g / k",
        source=f"{RAO}, section 2.2",
        reference=10 * 9.81 / 4000,
        compute=lambda: (
            sdof_system(mass=10, stiffness=4000, gravity="9.81 m/s^2")
            .properties()
            .static_deflection
        ),
        tolerance=CLOSED_FORM,
        unit="m",
        value="exact",
        method="closed form",
    ),
    Case(
        id="sdof-torsional-pendulum",
        area="sdof free",
        problem="disc J = 0.05 kg m^2 on a steel wire G = 80 GPa, d = 3 mm, L = 1 m: w_n",
        source=f"{RAO}, section 2.3 (closed form)",
        reference=math.sqrt(80e9 * math.pi * 0.003**4 / 32 / 0.05),
        compute=lambda: example_system("torsional_pendulum").natural_frequency_rad_s,
        tolerance=CLOSED_FORM,
        unit="rad/s",
        value="exact",
        method="closed form",
    ),
    Case(
        id="sdof-rayleigh-cantilever",
        area="sdof free",
        problem="50 kg on the tip of a 42.4 kg steel cantilever (60 x 60 mm, 1.5 m): "
        "w_n with m_eq = M + 33/140 m_beam",
        source=f"{RAO}, section 2.5 (Rayleigh)",
        reference=math.sqrt(3 * 210e9 * (0.06**4 / 12) / 1.5**3 / (50 + 33 / 140 * 42.4)),
        compute=lambda: example_system("cantilever_tip_mass").natural_frequency_rad_s,
        tolerance=CLOSED_FORM,
        unit="rad/s",
        value="approximate",
        method="Rayleigh's effective mass, 33/140 of the beam's",
    ),
    Case(
        id="sdof-critical-damping",
        area="sdof free",
        problem="gun barrel 500 kg, recoil spring 10 kN/m: c_c",
        source=f"{RAO}, section 2.6 (gun recoil example)",
        reference=2 * math.sqrt(10_000 * 500),
        compute=lambda: example_system("gun_recoil").properties().critical_damping,
        tolerance=CLOSED_FORM,
        unit="N s/m",
        value="exact",
        method="closed form",
    ),
    Case(
        id="sdof-log-decrement",
        area="sdof free",
        problem="zeta = 0.1: log decrement 2 pi zeta / sqrt(1 - zeta^2)",
        source=f"{RAO}, section 2.6",
        reference=2 * math.pi * 0.1 / math.sqrt(0.99),
        compute=lambda: (
            sdof_system(mass=10, stiffness=4000, damping_ratio=0.1).properties().log_decrement
        ),
        tolerance=CLOSED_FORM,
        value="exact",
        method="closed form",
    ),
    Case(
        id="sdof-gun-recoil",
        area="sdof free",
        problem="the barrel returns critically damped from v0 = 4.86261 m/s: x at t = 1 / w_n",
        source=f"{RAO}, section 2.6 (gun recoil example: recoil 0.4 m)",
        reference=0.4,
        compute=lambda: (
            aerovib()
            .free(
                example_system("gun_recoil"),
                initial_velocity="4.86261 m/s",
                duration=1 / math.sqrt(20),
                points=2,
            )
            .displacement[-1]
        ),
        tolerance=1e-5,
        unit="m",
        value="exact",
        method="closed form, critically damped free vibration",
    ),
    Case(
        id="sdof-coulomb-half-cycles",
        area="sdof free",
        problem="Coulomb friction F/k = 1.25 mm, x0 = 10 cm: half cycles until it stops",
        source=f"{RAO}, section 2.9",
        reference=40,
        compute=lambda: (
            aerovib()
            .free(
                example_system("damped_friction_oscillator"),
                initial_displacement="10 cm",
                points=4001,
            )
            .half_cycles
        ),
        tolerance=0.0,
        value="exact",
        method="closed form, half cycle by half cycle",
    ),
    Case(
        id="sdof-gun-recoil-peak",
        area="sdof free",
        problem="the barrel recoils critically damped from v0 = 4.86261 m/s: the peak of x(t)",
        source=f"{RAO}, section 2.6 (gun recoil example: maximum recoil 0.4 m)",
        reference=0.4,
        compute=lambda: (
            aerovib()
            .free(
                example_system("gun_recoil"),
                initial_velocity="4.86261 m/s",
            )
            .peak_displacement
        ),
        tolerance=1e-5,
        unit="m",
        value="exact",
        method="closed form, critically damped free vibration",
    ),
    # -- sdof forced -----------------------------------------------------------------------
    Case(
        id="forced-peak",
        area="sdof forced",
        problem="zeta = 0.1: peak magnification 1 / (2 zeta sqrt(1 - zeta^2))",
        source=f"{RAO}, eq. 3.34",
        reference=1 / (2 * 0.1 * math.sqrt(0.99)),
        compute=lambda: (
            aerovib()
            .harmonic(
                sdof_system(mass=4, stiffness=1600, damping_ratio=0.1),
                force_amplitude=10,
                frequency=7,
            )
            .peak_magnification
        ),
        tolerance=CLOSED_FORM,
        value="exact",
        method="closed form",
    ),
    Case(
        id="forced-isolator",
        area="sdof forced",
        problem="fan of 40 kg at 1000 rpm on springs with r^2 = 11: transmissibility",
        source=f"{RAO}, chapter 9 (exhaust-fan isolation)",
        reference=0.1,
        compute=lambda: (
            aerovib()
            .harmonic(
                sdof_system(mass="40 kg", stiffness=40 * (1000 * 2 * math.pi / 60) ** 2 / 11),
                force_amplitude="500 N",
                frequency="1000 rpm",
            )
            .transmissibility
        ),
        tolerance=CLOSED_FORM,
        value="exact",
        method="closed form",
    ),
    Case(
        id="forced-road-20",
        area="sdof forced",
        problem="car 1200 kg, 400 kN/m, zeta = 0.5 on a road of Y = 5 cm, wavelength 6 m, 20 km/h: "
        "X",
        source=f"{RAO}, section 3.6 (vehicle on a rough road)",
        reference=0.0550,
        compute=lambda: _road(20).amplitude,
        tolerance=5e-5 / 0.0550,
        unit="m",
        value="exact",
        method="closed form",
    ),
    Case(
        id="forced-road-100",
        area="sdof forced",
        problem="the same car at 100 km/h: X",
        source=f"{RAO}, section 3.6 (closed form 0.0424660 m)",
        reference=0.0424660,
        compute=lambda: _road(100).amplitude,
        tolerance=5e-7 / 0.0424660,
        unit="m",
        value="exact",
        method="closed form",
    ),
    Case(
        id="forced-fan-amplitude",
        area="sdof forced",
        problem="fan 380 kg, static deflection 45 mm, unbalance 0.15 kg m at 1750 rpm: X",
        source=f"{RAO}, chapter 3 problems (rotating unbalance)",
        reference=0.3973e-3,
        compute=lambda: _fan().amplitude,
        tolerance=5e-8 / 0.3973e-3,
        unit="m",
        value="exact",
        method="closed form",
    ),
    Case(
        id="forced-fan-force",
        area="sdof forced",
        problem="the same fan: force transmitted",
        source=f"{RAO}, chapter 3 problems (rotating unbalance; rounded intermediates)",
        reference=32.92,
        compute=lambda: _fan().transmitted_force,
        tolerance=5e-4,
        unit="N",
        value="exact",
        method="closed form",
    ),
    Case(
        id="forced-coulomb",
        area="sdof forced",
        problem="10 kg, 1000 N/m, Coulomb 20 N, F0 = 100 N at r = 0.6: X, exact (continuous "
        "motion)",
        source="Den Hartog, Trans. ASME APM-53-9 (1931), closed form X k / F0 = sqrt(V0^2 - "
        "(F/F0)^2 U^2), V0 = 1/(1 - r^2), U = sin(pi/r) / (r (1 + cos(pi/r)))",
        reference=100 / 1000 * _den_hartog_coulomb(0.6, 0.2),
        compute=_coulomb_forced(),
        tolerance=CLOSED_FORM,
        unit="m",
        value="exact",
        method="Den Hartog's exact solution",
    ),
    Case(
        id="forced-coulomb-equivalent-viscous",
        area="sdof forced",
        problem="the same: X of the equivalent viscous approximation "
        "(equivalent_viscous_amplitude; 2.6 % below the exact X)",
        source=f"{RAO}, forced vibration with Coulomb damping (closed form of the approximation)",
        reference=100 / 1000 * math.sqrt(1 - _B**2) / (1 - 0.36),
        compute=_coulomb_forced("equivalent_viscous_amplitude"),
        tolerance=CLOSED_FORM,
        unit="m",
        value="approximate",
        method="equivalent viscous damping",
    ),
    # -- instruments -----------------------------------------------------------------------
    Case(
        id="instrument-vibrometer",
        area="sdof instruments",
        problem="vibrometer w_n = 4 rad/s, zeta = 0.2, record 8 mm peak to peak at 40 rad/s: Y",
        source=f"{RAO}, section 10.3 (vibrometer example)",
        reference=3.96e-3,
        compute=lambda: _vibrometer().vibration_amplitude,
        tolerance=5e-6 / 3.96e-3,
        unit="m",
        value="exact",
        method="closed form",
    ),
    Case(
        id="instrument-accelerometer-zeta",
        area="sdof instruments",
        problem="accelerometer for 0-1 kHz within 1 %: the damping ratio of the widest range",
        source=f"{RAO}, section 10.3 (zeta 0.65-0.7); the peak touching 1 + e",
        reference=0.655602,
        compute=lambda: _accelerometer().damping_ratio,
        tolerance=5e-7 / 0.655602,
        value="exact",
        method="closed form of the optimum damping",
    ),
    Case(
        id="instrument-accelerometer-fn",
        area="sdof instruments",
        problem="the same design: natural frequency",
        source=f"{RAO}, section 10.3 (closed form 1714.00 Hz)",
        reference=1714.00,
        compute=lambda: _accelerometer().natural_frequency_hz,
        tolerance=5e-3 / 1714.0,
        unit="Hz",
        value="exact",
        method="closed form",
    ),
    Case(
        id="instrument-accelerometer-c",
        area="sdof instruments",
        problem="the same design with a 10 g seismic mass: damping c",
        source=f"{RAO}, section 10.3 (closed form)",
        reference=141.209,
        compute=lambda: _accelerometer().damping,
        tolerance=5e-4 / 141.209,
        unit="N s/m",
        value="exact",
        method="closed form",
    ),
    # -- transient -------------------------------------------------------------------------
    Case(
        id="step-peak-time",
        area="sdof transient",
        problem="10 kg, 4 kN/m, zeta = 0.1, step of 100 N: peak time pi / w_d",
        source=f"{RAO}, section 4.7",
        reference=0.157871,
        compute=lambda: _step().peak_time,
        tolerance=5e-7 / 0.157871,
        unit="s",
        value="exact",
        method="closed form",
    ),
    Case(
        id="step-overshoot",
        area="sdof transient",
        problem="the same step: overshoot e^(-zeta pi / sqrt(1 - zeta^2))",
        source=f"{RAO}, section 4.7",
        reference=0.729248,
        compute=lambda: _step().overshoot,
        tolerance=5e-7 / 0.729248,
        value="exact",
        method="closed form",
    ),
    Case(
        id="step-peak",
        area="sdof transient",
        problem="the same step: peak displacement",
        source=f"{RAO}, section 4.7",
        reference=0.0432312,
        compute=lambda: _step().peak_displacement,
        tolerance=5e-8 / 0.0432312,
        unit="m",
        value="exact",
        method="closed form",
    ),
    Case(
        id="impulse-peak-time",
        area="sdof transient",
        problem="the same system, impulse 5 N s: peak time",
        source=f"{RAO}, section 4.5.1",
        reference=0.0739019,
        compute=lambda: _impulse().peak_time,
        tolerance=5e-8 / 0.0739019,
        unit="s",
        value="exact",
        method="closed form",
    ),
    Case(
        id="impulse-peak",
        area="sdof transient",
        problem="the same impulse: peak displacement",
        source=f"{RAO}, section 4.5.1",
        reference=0.0215650,
        compute=lambda: _impulse().peak_displacement,
        tolerance=5e-8 / 0.021565,
        unit="m",
        value="exact",
        method="closed form",
    ),
    Case(
        id="transient-blast",
        area="sdof transient",
        problem="frame 10 t, 4 MN/m, blast decaying from 100 kN to 0 in 0.1 s: peak displacement",
        source=f"{RAO}, section 4.5.2; Biggs, Introduction to Structural Dynamics, ch. 2",
        reference=0.022344,
        compute=lambda: abs(_blast().peak_displacement),
        tolerance=5e-7 / 0.022344,
        unit="m",
        value="exact",
        method="exact discretization, first-order hold; peak between samples to 4e-10",
    ),
    Case(
        id="shock-amplification",
        area="sdof transient",
        problem="25 Hz isolator, half-sine base shock 30 g_n, 11 ms: residual amplification",
        source=f"{RAO}, section 4.6; Harris' Shock and Vibration Handbook, 5th ed., ch. 8",
        reference=1.024219,
        compute=lambda: _shock().system_amplification,
        tolerance=5e-7 / 1.024219,
        value="exact",
        method="exact discretization, peak between samples to 1e-13",
    ),
    Case(
        id="shock-acceleration",
        area="sdof transient",
        problem="the same shock: peak absolute acceleration",
        source=f"{RAO}, section 4.6",
        reference=301.325,
        compute=lambda: _shock().system_max_absolute_acceleration,
        tolerance=5e-4 / 301.325,
        unit="m/s^2",
        value="exact",
        method="exact discretization, peak between samples to 1e-13",
    ),
    Case(
        id="shock-deflection",
        area="sdof transient",
        problem="the same shock: peak isolator deflection",
        source=f"{RAO}, section 4.6",
        reference=0.0122122,
        compute=lambda: _shock().system_max_relative_displacement,
        tolerance=5e-8 / 0.0122122,
        unit="m",
        value="exact",
        method="exact discretization, peak between samples to 1e-13",
    ),
    *(
        Case(
            id=f"periodic-x{n}",
            area="sdof transient",
            problem=problem,
            source=f"{RAO}, section 4.2",
            reference=printed,
            compute=(lambda n=n: _square_wave().response_amplitudes[n]),
            tolerance=digits(printed, 6) / printed,
            unit="m",
            value="exact",
            method="closed form of each harmonic",
        )
        for n, printed, problem in (
            (
                1,
                0.0352952,
                "1 kg, 400 N/m, zeta = 0.05, square wave +-10 N of period 1 s: harmonic X_1",
            ),
            (3, 0.0725859, "the same forcing: harmonic X_3 (near resonance)"),
            (5, 0.00431377, "the same forcing: harmonic X_5"),
        )
    ),
    Case(
        id="periodic-peak",
        area="sdof transient",
        problem="the same forcing: peak of the periodic response",
        source=f"{RAO}, section 4.2 (exact periodic solution)",
        reference=0.100248,
        compute=lambda: abs(_square_wave().peak_displacement),
        tolerance=5e-7 / 0.100248,
        unit="m",
        value="exact",
        method="Fourier series summed to 1e-8, peak read between samples",
    ),
)
