"""aerovib: mechanical vibration and aeroelasticity.

Systems are immutable descriptions, analyses are functions of a system, results carry
``to_dict()``, ``plot()`` and ``summary()``::

    >>> import aerovib
    >>> machine = aerovib.SDOF(mass="10 kg", stiffness="4 kN/m", damping_ratio=0.1)
    >>> response = aerovib.free_vibration(machine, initial_displacement="10 mm")
    >>> round(response.amplitude, 6)   # x0 / sqrt(1 - zeta^2)
    0.01005

A model file runs the same way: ``aerovib.run("model.toml")``.

``import aerovib`` is cheap: each public name is imported from its module the first time it
is used (PEP 562 module ``__getattr__``), so a command, a sweep's worker or a script that
needs one part of the package does not load the others (numpy, scipy, sympy, pint).
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

__version__ = "0.1.0"

_SUBMODULES = {
    "approx": "approx",
    "continuous": "continuous",
    "eigen": "numerics.eigen",
    "elements": "elements",
    "numerics": "numerics",
    "units": "units",
}
_FROM: dict[str, tuple[str, ...]] = {
    "aero": (
        "TypicalSection",
        "Wing",
        "divergence",
        "flutter_analysis",
        "reversal",
        "section_gust",
        "servo_analysis",
        "theodorsen",
        "wing_flutter",
        "wing_gust",
    ),
    "approx": ("compare_methods", "dunkerley", "matrix_iteration", "rayleigh", "rayleigh_ritz"),
    "continuous": ("Beam", "Rod", "Shaft", "String"),
    "numerics.discretize": ("modal_response",),
    "errors": ("AerovibError", "AnalysisError", "ModelError"),
    "harmonic": ("HarmonicMotion",),
    "mdof": (
        "MDOF",
        "frequency_response",
        "modal_analysis",
        "time_response",
        "to_statespace",
        "vibration_absorber",
    ),
    "model.loader": ("RunResult", "load", "loads", "run"),
    "sdof": (
        "SDOF",
        "design_instrument",
        "forced_response",
        "free_vibration",
        "frequency_sweep",
        "harmonic_response",
        "identify",
        "impulse_response",
        "instrument_response",
        "shock_spectrum",
        "step_response",
    ),
    "sweeps": ("sweep",),
    "symbolic": ("LagrangeSystem",),
    "units": ("to_si", "ureg"),
}
_MODULE_OF = {name: module for module, names in _FROM.items() for name in names}

__all__ = [
    "MDOF",
    "SDOF",
    "AerovibError",
    "AnalysisError",
    "Beam",
    "HarmonicMotion",
    "LagrangeSystem",
    "ModelError",
    "Rod",
    "RunResult",
    "Shaft",
    "String",
    "TypicalSection",
    "Wing",
    "approx",
    "compare_methods",
    "continuous",
    "design_instrument",
    "divergence",
    "dunkerley",
    "eigen",
    "elements",
    "flutter_analysis",
    "forced_response",
    "free_vibration",
    "frequency_response",
    "frequency_sweep",
    "harmonic_response",
    "identify",
    "impulse_response",
    "instrument_response",
    "load",
    "loads",
    "matrix_iteration",
    "modal_analysis",
    "modal_response",
    "numerics",
    "rayleigh",
    "rayleigh_ritz",
    "reversal",
    "run",
    "section_gust",
    "servo_analysis",
    "shock_spectrum",
    "step_response",
    "sweep",
    "theodorsen",
    "time_response",
    "to_si",
    "to_statespace",
    "units",
    "ureg",
    "vibration_absorber",
    "wing_flutter",
    "wing_gust",
]


def __getattr__(name: str) -> Any:
    """``aerovib.<name>``: import the public name from its module on first use, and keep it."""
    if name in _SUBMODULES:
        found = importlib.import_module(f"{__name__}.{_SUBMODULES[name]}")
    elif name in _MODULE_OF:
        module = importlib.import_module(f"{__name__}.{_MODULE_OF[name]}")
        found = getattr(module, name)
    else:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    globals()[name] = found  # the next look-up is a plain attribute
    return found


def __dir__() -> list[str]:
    return sorted({*globals(), *__all__})


if TYPE_CHECKING:  # what type checkers and IDEs see: the names, eagerly
    from . import approx, continuous, elements, numerics, units
    from .aero import (
        TypicalSection,
        Wing,
        divergence,
        flutter_analysis,
        reversal,
        section_gust,
        servo_analysis,
        theodorsen,
        wing_flutter,
        wing_gust,
    )
    from .approx import compare_methods, dunkerley, matrix_iteration, rayleigh, rayleigh_ritz
    from .continuous import Beam, Rod, Shaft, String
    from .errors import AerovibError, AnalysisError, ModelError
    from .harmonic import HarmonicMotion
    from .mdof import (
        MDOF,
        frequency_response,
        modal_analysis,
        time_response,
        to_statespace,
        vibration_absorber,
    )
    from .model.loader import RunResult, load, loads, run
    from .numerics import eigen
    from .numerics.discretize import modal_response
    from .sdof import (
        SDOF,
        design_instrument,
        forced_response,
        free_vibration,
        frequency_sweep,
        harmonic_response,
        identify,
        impulse_response,
        instrument_response,
        shock_spectrum,
        step_response,
    )
    from .sweeps import sweep
    from .symbolic import LagrangeSystem
    from .units import to_si, ureg
