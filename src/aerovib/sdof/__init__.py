"""Single-degree-of-freedom systems: properties, free and forced vibration, shock,
measuring instruments, and identification from measured data (``aerovib.sdof.identify``).

Each public name is imported from its module the first time it is used (PEP 562 module
``__getattr__``), so that building an :class:`SDOF` or running one analysis does not load the
others (the identification fits, the shock spectrum, scipy's filters).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from ..lazy import lazy_attributes, places

_FROM: dict[str, tuple[str, ...]] = {
    "system": ("SDOF", "SDOFProperties"),
    "free": ("FreeResponse", "coulomb_response", "free_response", "free_vibration"),
    "steady": ("magnification_factor", "phase_lag", "transmissibility"),
    "forced": ("HarmonicResponse", "harmonic_response"),
    "sweep": ("FrequencySweep", "frequency_sweep"),
    "transient": ("TimeResponse", "forced_response", "impulse_response", "step_response"),
    "periodic": (
        "FourierSeries",
        "fourier_series",
        "periodic_steady_state",
        "table_fourier_series",
    ),
    "shock": ("ShockSpectrum", "shock_spectrum"),
    "instruments": (
        "InstrumentDesign",
        "InstrumentResponse",
        "design_instrument",
        "instrument_response",
        "optimal_damping_ratio",
        "usable_frequency_ratio",
    ),
    "decay_fit": ("DecayFit",),
    "frf_fit": ("FrfFit",),
}
_SUBMODULES = ("identify",)

__all__ = [
    "SDOF",
    "DecayFit",
    "FourierSeries",
    "FreeResponse",
    "FrequencySweep",
    "FrfFit",
    "HarmonicResponse",
    "InstrumentDesign",
    "InstrumentResponse",
    "SDOFProperties",
    "ShockSpectrum",
    "TimeResponse",
    "coulomb_response",
    "design_instrument",
    "forced_response",
    "fourier_series",
    "free_response",
    "free_vibration",
    "frequency_sweep",
    "harmonic_response",
    "identify",
    "impulse_response",
    "instrument_response",
    "magnification_factor",
    "optimal_damping_ratio",
    "periodic_steady_state",
    "phase_lag",
    "shock_spectrum",
    "step_response",
    "table_fourier_series",
    "transmissibility",
    "usable_frequency_ratio",
]

if TYPE_CHECKING:  # what IDEs and type checkers see; at run time __getattr__ imports
    from . import identify
    from .decay_fit import DecayFit
    from .forced import HarmonicResponse, harmonic_response
    from .free import FreeResponse, coulomb_response, free_response, free_vibration
    from .frf_fit import FrfFit
    from .instruments import (
        InstrumentDesign,
        InstrumentResponse,
        design_instrument,
        instrument_response,
        optimal_damping_ratio,
        usable_frequency_ratio,
    )
    from .periodic import (
        FourierSeries,
        fourier_series,
        periodic_steady_state,
        table_fourier_series,
    )
    from .shock import ShockSpectrum, shock_spectrum
    from .steady import magnification_factor, phase_lag, transmissibility
    from .sweep import FrequencySweep, frequency_sweep
    from .system import SDOF, SDOFProperties
    from .transient import TimeResponse, forced_response, impulse_response, step_response


__getattr__, __dir__ = lazy_attributes(
    globals(),
    {
        **places(__name__, _FROM),
        **{name: f"{__name__}.{name}:" for name in _SUBMODULES},
    },
)
