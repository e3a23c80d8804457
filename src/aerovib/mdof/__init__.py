"""Multi-degree-of-freedom systems: assembly, modal analysis, damping, complex modes, response.

The system and modal API (see :mod:`aerovib.mdof.system` and :mod:`aerovib.mdof.modal`):

* ``MDOF`` (kind ``mdof``): its fields are the inputs as given; the assembled ``M``, ``K``,
  ``C`` (dense ndarrays, or scipy.sparse CSR for chains and big models; C None when
  undamped), ``dof``, ``is_sparse``, ``damping_kind``, ``rayleigh``, ``modal_damping``,
  ``pencil``;
* ``undamped_modes(system, count=None, sigma=None) -> Modes`` (shapes (dof, n),
  mass-normalized), ``modal_damping_ratios(system, modes)``, ``complex_modes(system)``,
  ``modal_analysis`` (analysis ``modes``) ``-> ModalResult``, ``principal_coordinates``,
  ``mac``, ``RayleighDamping.fit``, ``save_matrices`` / ``load_matrices``.

Each public name is imported from its module on first use (PEP 562), so that building a
system loads no analysis module.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from ..lazy import lazy_attributes, places

_FROM: dict[str, tuple[str, ...]] = {
    "absorber": (
        "AbsorberDesign",
        "den_hartog_damping",
        "den_hartog_tuning",
        "vibration_absorber",
    ),
    "modal": (
        "ComplexModes",
        "ModalResult",
        "Modes",
        "PrincipalCoordinates",
        "complex_modes",
        "mac",
        "modal_analysis",
        "modal_damping_ratios",
        "principal_coordinates",
        "undamped_modes",
    ),
    "forcing": ("ForcedResponse", "forced_response"),
    "free": ("MDOFFreeResponse", "free_vibration"),
    "frf": ("FrequencyResponse", "frequency_response"),
    "harmonic": ("MDOFHarmonicResponse", "harmonic_response"),
    "shock": ("MDOFShockSpectrum", "shock_spectrum"),
    "transient": ("MDOFTimeResponse", "time_response"),
    "statespace": ("StateSpace", "to_statespace"),
    "system": ("MDOF", "MDOFProperties", "RayleighDamping", "load_matrices", "save_matrices"),
}

__all__ = [
    "MDOF",
    "AbsorberDesign",
    "ComplexModes",
    "ForcedResponse",
    "FrequencyResponse",
    "MDOFFreeResponse",
    "MDOFHarmonicResponse",
    "MDOFProperties",
    "MDOFShockSpectrum",
    "MDOFTimeResponse",
    "ModalResult",
    "Modes",
    "PrincipalCoordinates",
    "RayleighDamping",
    "StateSpace",
    "complex_modes",
    "den_hartog_damping",
    "den_hartog_tuning",
    "forced_response",
    "free_vibration",
    "frequency_response",
    "harmonic_response",
    "load_matrices",
    "mac",
    "modal_analysis",
    "modal_damping_ratios",
    "principal_coordinates",
    "save_matrices",
    "shock_spectrum",
    "time_response",
    "to_statespace",
    "undamped_modes",
    "vibration_absorber",
]


__getattr__, __dir__ = lazy_attributes(
    globals(),
    places(__name__, _FROM),
    deprecated={
        "HarmonicResponse": "aerovib.mdof:MDOFHarmonicResponse",
        "TimeResponse": "aerovib.mdof:MDOFTimeResponse",
    },
)


if TYPE_CHECKING:
    from .absorber import (
        AbsorberDesign,
        den_hartog_damping,
        den_hartog_tuning,
        vibration_absorber,
    )
    from .forcing import ForcedResponse, forced_response
    from .free import MDOFFreeResponse, free_vibration
    from .frf import FrequencyResponse, frequency_response
    from .harmonic import MDOFHarmonicResponse, harmonic_response
    from .modal import (
        ComplexModes,
        ModalResult,
        Modes,
        PrincipalCoordinates,
        complex_modes,
        mac,
        modal_analysis,
        modal_damping_ratios,
        principal_coordinates,
        undamped_modes,
    )
    from .shock import MDOFShockSpectrum, shock_spectrum
    from .statespace import StateSpace, to_statespace
    from .system import MDOF, MDOFProperties, RayleighDamping, load_matrices, save_matrices
    from .transient import MDOFTimeResponse, time_response
