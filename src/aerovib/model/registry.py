"""From a model file's ``kind`` to the system class and the analysis functions.

Adding an analysis is one module (the function, declared with
:func:`aerovib.model.schema.analysis`) plus one line here.
"""

from __future__ import annotations

from ..aero import TypicalSection, divergence, flutter_analysis, reversal
from ..aero.gust import section_buffet, section_gust, wing_buffet, wing_gust
from ..aero.servo import servo_analysis, simulate_analysis
from ..aero.wing import Wing, wing_divergence, wing_flutter, wing_reversal
from ..approx import compare_methods, dunkerley, matrix_iteration, rayleigh, rayleigh_ritz
from ..continuous import Beam, Rod, Shaft, String, modes
from ..continuous import response as member_response
from ..harmonic import HarmonicMotion, beats, harmonic_sum
from ..mdof import MDOF, absorber, modal_analysis, response
from ..mdof import shock as mdof_shock
from ..sdof import SDOF, free_vibration
from ..sdof.forced import frequency_sweep, harmonic_response
from ..sdof.identify import identification
from ..sdof.instruments import design_instrument, instrument_response
from ..sdof.shock import shock_spectrum
from ..sdof.transient import forced_response, impulse_response, step_response
from ..symbolic import LagrangeSystem, lagrange_modes, simulate

SYSTEMS: dict[str, type] = {
    "sdof": SDOF,
    "harmonic_motion": HarmonicMotion,
    "mdof": MDOF,
    "lagrange": LagrangeSystem,
    "typical_section": TypicalSection,
    "wing": Wing,
    "string": String,
    "rod": Rod,
    "shaft": Shaft,
    "beam": Beam,
}

ANALYSES: dict[str, dict[str, object]] = {
    "sdof": {
        "free": free_vibration,
        "harmonic": harmonic_response,
        "frequency_sweep": frequency_sweep,
        "step": step_response,
        "impulse": impulse_response,
        "forcing": forced_response,
        "shock_spectrum": shock_spectrum,
        "instrument": instrument_response,
        "instrument_design": design_instrument,
        "identify": identification,
    },
    "harmonic_motion": {
        "sum": harmonic_sum,
        "beats": beats,
    },
    "mdof": {
        "modes": modal_analysis,
        "free": response.free_vibration,
        "harmonic": response.harmonic_response,
        "frf": response.frequency_response,
        "time_response": response.time_response,
        "forcing": response.forced_response,
        "shock_spectrum": mdof_shock.shock_spectrum,
        "absorber": absorber.vibration_absorber,
    },
    "lagrange": {
        "modes": lagrange_modes,
        "simulate": simulate,
    },
    "typical_section": {
        "divergence": divergence,
        "reversal": reversal,
        "flutter": flutter_analysis,
        "gust": section_gust,
        "buffet": section_buffet,
        "servo": servo_analysis,
        "simulate": simulate_analysis,
    },
    "wing": {
        "divergence": wing_divergence,
        "reversal": wing_reversal,
        "flutter": wing_flutter,
        "gust": wing_gust,
        "buffet": wing_buffet,
        "servo": servo_analysis,
        "simulate": simulate_analysis,
    },
    **{
        member: {"modes": modes, "response": member_response}
        for member in ("string", "rod", "shaft", "beam")
    },
}

APPROXIMATE_METHODS = {
    "rayleigh": rayleigh,
    "dunkerley": dunkerley,
    "rayleigh_ritz": rayleigh_ritz,
    "matrix_iteration": matrix_iteration,
    "compare_methods": compare_methods,
}
for _kind in ("mdof", "string", "rod", "shaft", "beam"):
    ANALYSES[_kind] |= APPROXIMATE_METHODS
