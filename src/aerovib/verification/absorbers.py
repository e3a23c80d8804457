"""Verification cases of vibration absorbers (Rao, section 9.11; Den Hartog's optimum tuning).

The diesel engine keeps its own numbers: ``examples/tuned_absorber.toml`` is the same engine
with its mass and stiffness rounded to five digits, which the closed forms here do not take.
"""

from __future__ import annotations

import math
from functools import cache
from typing import Any

from .case import CLOSED_FORM, Case
from .models import aerovib, mdof_system, spring
from .sources import RAO

__all__ = ["CASES"]


def _absorber(system: Any, **settings: Any) -> Any:
    return aerovib().absorber(system, **settings)


def _primary(m: float = 100.0, k: float = 1e6) -> Any:
    return mdof_system(masses=[m], springs=[spring(0, "ground", k)])


_DIESEL_W = 200 * math.pi  # 6000 rpm
_DIESEL_M = 3000 / 9.81  # a 3000 N engine


@cache
def _diesel() -> Any:
    engine = _primary(_DIESEL_M, _DIESEL_M * _DIESEL_W**2)  # resonant at 6000 rpm
    return _absorber(
        engine, absorber_amplitude="2 mm", force_amplitude="250 N", frequency="6000 rpm"
    )


def _diesel_closed_form(mode: int) -> float:
    mu = 125e3 / _DIESEL_W**2 / _DIESEL_M
    sign = -1 if mode == 0 else 1
    return _DIESEL_W * math.sqrt(1 + mu / 2 + sign * math.sqrt(mu + mu * mu / 4))


@cache
def _den_hartog() -> Any:
    return _absorber(_primary(), mass_ratio=0.25, damped=True)


@cache
def _band() -> Any:
    return _absorber(_primary(), mass_ratio=0.2, force_amplitude=100.0, amplitude_limit=1e-4)


def _band_closed_form(end: int) -> float:
    # |X1| = X_st with y = (w / w1)^2: below w1, y^2 - (3 + mu) y + 2 = 0; above, y = 1 + mu
    mu = 0.2
    if end == 1:
        return 100 * math.sqrt(1 + mu)
    return 100 * math.sqrt(((3 + mu) - math.sqrt((3 + mu) ** 2 - 8)) / 2)


CASES: tuple[Case, ...] = (
    Case(
        id="absorber-diesel-stiffness",
        area="absorbers",
        problem="diesel engine 3000 N, 250 N at 6000 rpm, absorber amplitude 2 mm: k2 = F / X2",
        source=f"{RAO}, section 9.11.1 (the diesel-engine absorber)",
        reference=125_000.0,
        compute=lambda: _diesel().absorber_stiffness,
        tolerance=CLOSED_FORM,
        unit="N/m",
        value="exact",
        method="closed form",
    ),
    Case(
        id="absorber-diesel-mass",
        area="absorbers",
        problem="the same absorber: m2 = k2 / w^2",
        source=f"{RAO}, section 9.11.1 (the diesel-engine absorber)",
        reference=0.3166,
        compute=lambda: _diesel().absorber_mass,
        tolerance=5e-5,
        unit="kg",
        absolute=True,
        value="exact",
        method="closed form",
    ),
    Case(
        id="absorber-diesel-w1",
        area="absorbers",
        problem="the same engine resonant at 6000 rpm: lower natural frequency "
        "w sqrt(1 + mu/2 - sqrt(mu + mu^2/4))",
        source=f"{RAO}, eq. 9.166",
        reference=_diesel_closed_form(0),
        compute=lambda: _diesel().natural_frequencies_rad_s[0],
        tolerance=CLOSED_FORM,
        unit="rad/s",
        value="exact",
        method="eigenvalues of K and M",
    ),
    Case(
        id="absorber-diesel-w2",
        area="absorbers",
        problem="the same: upper natural frequency w sqrt(1 + mu/2 + sqrt(mu + mu^2/4))",
        source=f"{RAO}, eq. 9.166",
        reference=_diesel_closed_form(1),
        compute=lambda: _diesel().natural_frequencies_rad_s[1],
        tolerance=CLOSED_FORM,
        unit="rad/s",
        value="exact",
        method="eigenvalues of K and M",
    ),
    Case(
        id="absorber-band-low",
        area="absorbers",
        problem="undamped absorber, mu = 0.2 on 100 kg / 1 MN/m: lower end of the band where X1 <= "
        "F / k1 (the smaller root of y^2 - (3 + mu) y + 2)",
        source=f"{RAO}, section 9.11.1, eq. 9.159 solved for |X1| = F / k1",
        reference=_band_closed_form(0),
        compute=lambda: _band().operating_band_rad_s[0],
        tolerance=CLOSED_FORM,
        unit="rad/s",
        value="exact",
        method="closed form, roots of |X1| = limit",
    ),
    Case(
        id="absorber-band-high",
        area="absorbers",
        problem="the same band: upper end w1 sqrt(1 + mu)",
        source=f"{RAO}, section 9.11.1, eq. 9.159 solved for |X1| = F / k1",
        reference=_band_closed_form(1),
        compute=lambda: _band().operating_band_rad_s[1],
        tolerance=CLOSED_FORM,
        unit="rad/s",
        value="exact",
        method="closed form, roots of |X1| = limit",
    ),
    Case(
        id="absorber-den-hartog-tuning",
        area="absorbers",
        problem="damped absorber, mu = 1/4: optimum tuning f = 1 / (1 + mu)",
        source="Den Hartog, Mechanical Vibrations, 4th ed., section 3.3",
        reference=0.8,
        compute=lambda: _den_hartog().optimal_frequency_ratio,
        tolerance=CLOSED_FORM,
        value="exact",
        method="Den Hartog's closed form",
    ),
    Case(
        id="absorber-den-hartog-damping",
        area="absorbers",
        problem="the same: optimum damping zeta^2 = 3 mu / (8 (1 + mu)^3)",
        source="Den Hartog, Mechanical Vibrations, 4th ed., section 3.3",
        reference=math.sqrt(3 * 0.25 / (8 * 1.25**3)),
        compute=lambda: _den_hartog().optimal_damping_ratio,
        tolerance=CLOSED_FORM,
        value="exact",
        method="Den Hartog's closed form",
    ),
    Case(
        id="absorber-den-hartog-p",
        area="absorbers",
        problem="the same: height of the fixed point P, sqrt(1 + 2/mu)",
        source="Den Hartog, Mechanical Vibrations, 4th ed., section 3.3",
        reference=3.0,
        compute=lambda: _den_hartog().fixed_point_magnifications[0],
        tolerance=CLOSED_FORM,
        value="exact",
        method="Den Hartog's closed form",
    ),
    Case(
        id="absorber-den-hartog-q",
        area="absorbers",
        problem="the same: height of the fixed point Q (equal to P at the optimum tuning)",
        source="Den Hartog, Mechanical Vibrations, 4th ed., section 3.3",
        reference=3.0,
        compute=lambda: _den_hartog().fixed_point_magnifications[1],
        tolerance=CLOSED_FORM,
        value="exact",
        method="Den Hartog's closed form",
    ),
    Case(
        id="absorber-den-hartog-p-frequency",
        area="absorbers",
        problem="the same: frequency of P, w1 sqrt((1 - sqrt(mu / (2 + mu))) / (1 + mu))",
        source="Den Hartog, Mechanical Vibrations, 4th ed., section 3.3",
        reference=100 * math.sqrt((1 - math.sqrt(0.25 / 2.25)) / 1.25),
        compute=lambda: _den_hartog().fixed_point_frequencies_rad_s[0],
        tolerance=CLOSED_FORM,
        unit="rad/s",
        value="exact",
        method="Den Hartog's closed form",
    ),
)
