"""Aeroelasticity by phenomenon: divergence and reversal (:mod:`.static`), flutter
(:mod:`.flutter`), gust and buffet responses (:mod:`.random`), aeroservoelasticity
(:mod:`.servo`), each one function serving every model.

The models implement one contract, :class:`AeroelasticModel` (:mod:`.model`): the typical
section (:class:`TypicalSection`, Theodorsen's Q(k)) and the cantilever wing (:class:`Wing`,
strip theory over its assumed or finite-element modes). The flutter sweeps (p, k, p-k) are in
:mod:`.sweeps`, the one plant they work on in :mod:`.aerodynamics`, the roots of
det(A - q B) = 0 in :mod:`.roots`.

Each public name is imported from its module on first use (PEP 562), so that a model of one
kind loads only the modules it needs (the typical section's flutter no lifting surface).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from ..lazy import lazy_attributes, places

# imported here: the function is named as its module, which importing the module would
# otherwise bind in its place (and Theodorsen's function needs only numpy and scipy.special)
from .theodorsen import FlapGeometry, theodorsen

_FROM: dict[str, tuple[str, ...]] = {
    "aerodynamics": ("Aerodynamics", "AeroelasticSystem"),
    "control": ("roger_fit",),
    "flutter": ("FlutterConvergenceWarning", "FlutterResult", "solve_flutter"),
    "model": ("AeroelasticModel", "StaticModel", "default_speed_max"),
    "properties": ("SectionProperties", "WingProperties"),
    "random": ("BuffetResponse", "GustResponse", "buffet"),
    "roots": ("positive_roots",),
    "section": ("TypicalSection",),
    "servo": ("servo_analysis", "simulate_analysis"),
    "spectra": ("dryden_psd", "sears_function", "von_karman_psd"),
    "static": (
        "DivergenceResult",
        "ReversalResult",
        "WingDivergenceResult",
        "WingReversalResult",
        "divergence",
        "reversal",
    ),
    "sweeps": ("k_sweep", "p_sweep", "pk_sweep"),
    "wing": ("ConcentratedMass", "Wing"),
    "wing_results": ("WingFlutterResult",),
}

__all__ = [
    "Aerodynamics",
    "AeroelasticModel",
    "AeroelasticSystem",
    "BuffetResponse",
    "ConcentratedMass",
    "DivergenceResult",
    "FlapGeometry",
    "FlutterConvergenceWarning",
    "FlutterResult",
    "GustResponse",
    "ReversalResult",
    "SectionProperties",
    "StaticModel",
    "TypicalSection",
    "Wing",
    "WingDivergenceResult",
    "WingFlutterResult",
    "WingProperties",
    "WingReversalResult",
    "buffet",
    "default_speed_max",
    "divergence",
    "dryden_psd",
    "k_sweep",
    "p_sweep",
    "pk_sweep",
    "positive_roots",
    "reversal",
    "roger_fit",
    "sears_function",
    "servo_analysis",
    "simulate_analysis",
    "solve_flutter",
    "theodorsen",
    "von_karman_psd",
]

_MOVED = {
    "flutter_analysis": "aerovib.aero.flutter:flutter",
    "wing_flutter": "aerovib.aero.flutter:flutter",
    "wing_divergence": "aerovib.aero.static:divergence",
    "wing_reversal": "aerovib.aero.static:reversal",
    "section_gust": "aerovib.aero.random:gust",
    "wing_gust": "aerovib.aero.random:gust",
    "section_buffet": "aerovib.aero.random:buffet",
    "wing_buffet": "aerovib.aero.random:buffet",
    "divergence_pressures": "aerovib.aero.roots:positive_roots",
}


__getattr__, __dir__ = lazy_attributes(globals(), places(__name__, _FROM), _MOVED)

if TYPE_CHECKING:
    from .aerodynamics import Aerodynamics, AeroelasticSystem
    from .control import roger_fit
    from .flutter import FlutterConvergenceWarning, FlutterResult, solve_flutter
    from .model import AeroelasticModel, StaticModel, default_speed_max
    from .properties import SectionProperties, WingProperties
    from .random import BuffetResponse, GustResponse, buffet
    from .roots import positive_roots
    from .section import TypicalSection
    from .servo import servo_analysis, simulate_analysis
    from .spectra import dryden_psd, sears_function, von_karman_psd
    from .static import (
        DivergenceResult,
        ReversalResult,
        WingDivergenceResult,
        WingReversalResult,
        divergence,
        reversal,
    )
    from .sweeps import k_sweep, p_sweep, pk_sweep
    from .wing import ConcentratedMass, Wing
    from .wing_results import WingFlutterResult
