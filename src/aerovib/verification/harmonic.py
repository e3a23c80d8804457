"""Verification cases: harmonic motion (Rao, chapter 1) and the equivalent elements (Table 1.1)."""

from __future__ import annotations

import math
from typing import Any

from .case import CLOSED_FORM, Case
from .models import aerovib, example_system
from .sources import RAO

__all__ = ["CASES"]


def _harmonic_motion() -> Any:
    """x = 0.03 cos 30t + 0.4 sin 30t (examples/harmonic_motion.toml)."""
    return example_system("harmonic_motion")


def _rao_1_18() -> Any:
    motion = aerovib().HarmonicMotion(cos_amplitude=10, frequency=3.0)
    return motion.sum(cos_amplitude=15 * math.cos(2), sin_amplitude=-15 * math.sin(2))


def _beats() -> Any:
    from ..harmonic_motion import beats

    return beats(aerovib().HarmonicMotion(cos_amplitude=0.01, frequency=20.0), frequency=21.0)


def _elements() -> Any:
    return aerovib().elements


CASES: tuple[Case, ...] = (
    # -- harmonic motion -------------------------------------------------------------------
    Case(
        id="harmonic-amplitude",
        area="harmonic motion",
        problem="x = 0.03 cos 30t + 0.4 sin 30t: amplitude X",
        source=f"{RAO}, section 1.10",
        reference=0.401123,
        compute=lambda: _harmonic_motion().properties().amplitude,
        tolerance=5e-7 / 0.401123,
        unit="m",
        value="exact",
        method="closed form",
    ),
    Case(
        id="harmonic-hz",
        area="harmonic motion",
        problem="the same motion: frequency",
        source=f"{RAO}, section 1.10",
        reference=4.77465,
        compute=lambda: _harmonic_motion().properties().frequency_hz,
        tolerance=5e-6 / 4.77465,
        unit="Hz",
        value="exact",
        method="closed form",
    ),
    Case(
        id="harmonic-rpm",
        area="harmonic motion",
        problem="the same motion: frequency in rpm",
        source=f"{RAO}, section 1.10",
        reference=286.479,
        compute=lambda: _harmonic_motion().properties().frequency_rpm,
        tolerance=5e-4 / 286.479,
        unit="rpm",
        value="exact",
        method="closed form",
    ),
    Case(
        id="harmonic-sum-amplitude",
        area="harmonic motion",
        problem="10 cos wt + 15 cos(wt + 2) = X cos(wt + alpha): X",
        source=f"{RAO}, Example 1.18 (from rounded intermediates)",
        reference=14.1477,
        compute=lambda: _rao_1_18().amplitude,
        tolerance=1e-5,
        value="exact",
        method="closed form, phasor sum",
    ),
    Case(
        id="harmonic-sum-phase",
        area="harmonic motion",
        problem="the same sum: alpha",
        source=f"{RAO}, Example 1.18 (from rounded intermediates)",
        reference=74.5963,
        compute=lambda: math.degrees(-_rao_1_18().cosine_phase),
        tolerance=1e-5,
        unit="deg",
        value="exact",
        method="closed form, phasor sum",
    ),
    Case(
        id="harmonic-beats",
        area="harmonic motion",
        problem="beats of 1 cm at 20 and 21 rad/s: beat period 2 pi / (w2 - w1)",
        source=f"{RAO}, Example 1.22 (closed form)",
        reference=2 * math.pi,
        compute=lambda: _beats().beat_period,
        tolerance=CLOSED_FORM,
        unit="s",
        value="exact",
        method="closed form",
    ),
    # -- elements --------------------------------------------------------------------------
    Case(
        id="elements-helical",
        area="elements",
        problem="helical spring G = 80 GPa, d = 5 mm, D = 50 mm, n = 10: k = G d^4 / (8 n D^3)",
        source=f"{RAO}, Table 1.1",
        reference=5000.0,
        compute=lambda: _elements().helical("80 GPa", "5 mm", "50 mm", 10),
        tolerance=CLOSED_FORM,
        unit="N/m",
        value="exact",
        method="closed form",
    ),
    Case(
        id="elements-axial-bar",
        area="elements",
        problem="bar E = 200 GPa, A = 1 cm^2, L = 2 m: k = E A / L",
        source=f"{RAO}, Table 1.1",
        reference=1e7,
        compute=lambda: _elements().axial_bar("200 GPa", "2 m", area="1 cm^2"),
        tolerance=CLOSED_FORM,
        unit="N/m",
        value="exact",
        method="closed form",
    ),
    Case(
        id="elements-cantilever",
        area="elements",
        problem="cantilever E I = 2000 N m^2, L = 1 m, tip load: k = 3 E I / L^3",
        source=f"{RAO}, Table 1.1",
        reference=6000.0,
        compute=lambda: _elements().cantilever("200 GPa", "1e-8 m^4", "1 m"),
        tolerance=CLOSED_FORM,
        unit="N/m",
        value="exact",
        method="closed form",
    ),
    Case(
        id="elements-simply-supported",
        area="elements",
        problem="simply supported beam E I = 2000 N m^2, L = 2 m, central load: k = 48 E I / L^3",
        source=f"{RAO}, Table 1.1",
        reference=12000.0,
        compute=lambda: _elements().simply_supported_center(200e9, 1e-8, 2.0),
        tolerance=CLOSED_FORM,
        unit="N/m",
        value="exact",
        method="closed form",
    ),
    Case(
        id="elements-torsion-shaft",
        area="elements",
        problem="solid shaft G = 80 GPa, d = 10 mm, L = 1 m: k_t = G pi d^4 / (32 L)",
        source=f"{RAO}, Table 1.1 and section 2.3",
        reference=25 * math.pi,
        compute=lambda: _elements().torsion_shaft("80 GPa", "1 m", diameter="10 mm"),
        tolerance=CLOSED_FORM,
        unit="N m/rad",
        value="exact",
        method="closed form",
    ),
    Case(
        id="elements-series",
        area="elements",
        problem="two springs of 8 kN/m in series",
        source=f"{RAO}, section 1.7.4",
        reference=4000.0,
        compute=lambda: _elements().evaluate({"series": ["8 kN/m", "8 kN/m"]}, "stiffness")[0],
        tolerance=CLOSED_FORM,
        unit="N/m",
        value="exact",
        method="closed form",
    ),
)
