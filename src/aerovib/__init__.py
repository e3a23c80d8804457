"""aerovib: mechanical vibration and aeroelasticity.

Systems are immutable descriptions, analyses are functions of a system, results carry
``to_dict()``, ``plot()`` and ``summary()``::

    >>> import aerovib
    >>> machine = aerovib.SDOF(mass="10 kg", stiffness="4 kN/m", damping_ratio=0.1)
    >>> response = aerovib.free(machine, initial_displacement="10 mm")
    >>> round(response.amplitude, 6)   # x0 / sqrt(1 - zeta^2)
    0.01005

A model file runs the same way: ``aerovib.run("model.toml")``.

The model-file ``kind`` of an analysis is its name: ``aerovib.<kind>(system, **keys)`` runs
it on any system that has it (``aerovib.flutter(section)``, ``aerovib.flutter(wing)``), as
the method ``system.<kind>(**keys)`` and ``kind = "<kind>"`` in a model file do
(:mod:`aerovib.analyses`, docs/names.md). The former names (``aerovib.free_vibration``,
``aerovib.wing_flutter`` ...) still work for one release, with a ``DeprecationWarning``.

``import aerovib`` is cheap: each public name is imported from its module the first time it
is used (PEP 562 module ``__getattr__``), so a command, a sweep's worker or a script that
needs one part of the package does not load the others (numpy, scipy, sympy, pint).
"""

from __future__ import annotations

import importlib
import warnings
from typing import TYPE_CHECKING, Any

from .lazy import lazy_attributes as _lazy_attributes
from .lazy import places as _places

__version__ = "0.1.0"

_SUBMODULES = {
    **{
        name: name
        for name in (
            "aero",
            "approx",
            "budget",
            "continuous",
            "elements",
            "errors",
            "harmonic_motion",
            "io",
            "mdof",
            "measured",
            "model",
            "numerics",
            "plates",
            "results",
            "schema",
            "sdof",
            "sweeps",
            "symbolic",
            "units",
        )
    },
    "eigen": "numerics.eigen",
}
"""The subpackages reached as attributes (``aerovib.sdof.SDOF`` after ``import aerovib``)."""
KINDS = (
    "free",
    "harmonic",
    "frequency_sweep",
    "step",
    "impulse",
    "forcing",
    "shock_spectrum",
    "instrument",
    "instrument_design",
    "identify",
    "sum",
    "beats",
    "modes",
    "frf",
    "time_response",
    "absorber",
    "response",
    "divergence",
    "reversal",
    "flutter",
    "gust",
    "discrete_gust",
    "buffet",
    "servo",
    "simulate",
    "rayleigh",
    "dunkerley",
    "rayleigh_ritz",
    "matrix_iteration",
    "compare_methods",
    "identify_modes",
    "correlation",
    "operational_modes",
    "measured_flutter",
)
"""The analysis kinds: ``aerovib.<kind>(system, **keys)`` (:mod:`aerovib.analyses`)."""

_FROM: dict[str, tuple[str, ...]] = {
    "aero": ("TypicalSection", "Wing", "theodorsen"),
    "analyses": KINDS,
    "continuous": ("Beam", "Rod", "Shaft", "String"),
    "numerics.discretize": ("modal_response",),
    "plates": ("Plate",),
    "errors": ("AerovibError", "AnalysisError", "ModelError"),
    "harmonic_motion": ("HarmonicMotion",),
    "mdof": ("MDOF", "to_statespace"),
    "model.loader": ("RunResult", "load", "loads", "run"),
    "sdof": ("SDOF",),
    "sweeps": ("sweep",),
    "symbolic": ("LagrangeSystem",),
    "units": ("to_si", "ureg"),
}

DEPRECATED: dict[str, str] = {
    "free_vibration": "free",
    "harmonic_response": "harmonic",
    "forced_response": "forcing",
    "step_response": "step",
    "impulse_response": "impulse",
    "instrument_response": "instrument",
    "design_instrument": "instrument_design",
    "modal_analysis": "modes",
    "frequency_response": "frf",
    "vibration_absorber": "absorber",
    "flutter_analysis": "flutter",
    "wing_flutter": "flutter",
    "section_gust": "gust",
    "wing_gust": "gust",
    "servo_analysis": "servo",
}
"""The former top-level names of analyses and their kinds. Each still works for one release,
with a ``DeprecationWarning``: it gives ``aerovib.<kind>``, which runs the same function on
the system it took (and takes the kind's other systems too)."""

# every public name; the analysis kinds but ``sum`` (a star import would shadow the builtin)
__all__ = [
    "MDOF",
    "SDOF",
    "AerovibError",
    "AnalysisError",
    "Beam",
    "HarmonicMotion",
    "LagrangeSystem",
    "ModelError",
    "Plate",
    "Rod",
    "RunResult",
    "Shaft",
    "String",
    "TypicalSection",
    "Wing",
    "absorber",
    "approx",
    "beats",
    "buffet",
    "compare_methods",
    "continuous",
    "correlation",
    "discrete_gust",
    "divergence",
    "dunkerley",
    "eigen",
    "elements",
    "flutter",
    "forcing",
    "free",
    "frequency_sweep",
    "frf",
    "gust",
    "harmonic",
    "identify",
    "identify_modes",
    "impulse",
    "instrument",
    "instrument_design",
    "load",
    "loads",
    "matrix_iteration",
    "measured_flutter",
    "modal_response",
    "modes",
    "numerics",
    "operational_modes",
    "plates",
    "rayleigh",
    "rayleigh_ritz",
    "response",
    "reversal",
    "run",
    "servo",
    "shock_spectrum",
    "simulate",
    "step",
    "sweep",
    "theodorsen",
    "time_response",
    "to_si",
    "to_statespace",
    "units",
    "ureg",
]


_lazy_getattr, _ = _lazy_attributes(
    globals(),
    {
        **{name: f"{__name__}.{module}:" for name, module in _SUBMODULES.items()},
        **_places(__name__, _FROM),
    },
)


def __getattr__(name: str) -> Any:
    """``aerovib.<name>``: import the public name from its module on first use, and keep it."""
    if name in DEPRECATED:  # not kept: each use warns
        kind = DEPRECATED[name]
        warnings.warn(
            f"aerovib.{name} is deprecated: use aerovib.{kind}, which takes every system"
            " that has the analysis",
            DeprecationWarning,
            stacklevel=2,
        )
        return getattr(importlib.import_module(f"{__name__}.analyses"), kind)
    return _lazy_getattr(name)


def __dir__() -> list[str]:
    return sorted({*globals(), *__all__})


if TYPE_CHECKING:  # what type checkers and IDEs see: the names, eagerly
    from . import approx, continuous, elements, numerics, plates, units
    from .aero import TypicalSection, Wing, theodorsen
    from .analyses import (
        absorber,
        beats,
        buffet,
        compare_methods,
        correlation,
        divergence,
        dunkerley,
        flutter,
        forcing,
        free,
        frequency_sweep,
        frf,
        gust,
        harmonic,
        identify,
        identify_modes,
        impulse,
        instrument,
        instrument_design,
        matrix_iteration,
        measured_flutter,
        modes,
        operational_modes,
        rayleigh,
        rayleigh_ritz,
        response,
        reversal,
        servo,
        shock_spectrum,
        simulate,
        step,
        time_response,
    )
    from .analyses import sum as sum
    from .continuous import Beam, Rod, Shaft, String
    from .errors import AerovibError, AnalysisError, ModelError
    from .harmonic_motion import HarmonicMotion
    from .mdof import MDOF, to_statespace
    from .model.loader import RunResult, load, loads, run
    from .numerics import eigen
    from .numerics.discretize import modal_response
    from .plates import Plate
    from .sdof import SDOF
    from .sweeps import sweep
    from .symbolic import LagrangeSystem
    from .units import to_si, ureg
