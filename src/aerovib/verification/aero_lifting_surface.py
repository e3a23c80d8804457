"""Verification cases of the lifting surface on structural modes: the infinite plate spline
on a plane (Harder & Desmarais, J. Aircraft 9(2), 1972), the flutter-speed index and
mass ratio of Yates's AGARD 445.6 tables (AGARD R-765, 1988; NASA TM 100492, 1987), and
the swept beam: its kinematics on a rigid pitch (Bisplinghoff, Ashley & Halfman 1955,
sec. 8-6) and the structure of NASTRAN's 15-degree swept demonstration wing, and the vortex
lattice against a published lattice solution (Bertin & Cummings).

The comparisons (:attr:`~aerovib.verification.case.Case.reference_kind`), each a shipped
example's flutter point against another code or the wind tunnel, with the band its source
supports: the Goland wing's doublet lattice (examples/goland_wing_dlm.toml) against SHARPy's
UVLM; NASTRAN's swept demonstration wing (examples/swept_wing_flutter.toml) against the point
its demo quotes from Yates & Bennett (NASA TN D-1824); the AGARD 445.6 weakened wing
(examples/agard_445_6.toml) against Yates's wind-tunnel table at its three Mach numbers below
the transonic dip. The mesh studies behind the bands are in tests/aero/test_lifting_surface.py,
test_lifting_surface_swept.py and test_agard_445_6.py.
"""

from __future__ import annotations

import math
from functools import cache
from typing import Any

import numpy as np

from .case import CLOSED_FORM, Case, digits
from .models import aerovib, example_analysis, example_system

__all__ = ["CASES"]

YATES = "Yates, AGARD R-765 (1988) / NASA TM 100492 (1987), weakened model 3 in air"
_FT = 0.3048
_SLUG_FT3 = 515.37882  # kg/m^3 per slug/ft^3


@cache
def _plane_slope() -> float:
    """-dz/dx at the collocation points of a plane z = 0.01 + 0.2 x - 0.1 y carried from 30
    scattered grids to 3 x 4 boxes: the largest deviation from -0.2, plus -0.2."""
    from ..aero.modal_lifting_surface import plate_planform
    from ..aero.splines import infinite_plate_spline

    rng = np.random.default_rng(1)
    grid = rng.uniform([0, 0], [0.4, 0.5], size=(30, 2))
    z = (0.01 + 0.2 * grid[:, 0] - 0.1 * grid[:, 1])[:, None]
    plate = aerovib().Plate(root_chord=0.3, tip_chord=0.2, span=0.5, thickness=0.002,
                  youngs_modulus=70e9, poissons_ratio=0.3, density=2700)  # fmt: skip
    points = plate_planform(plate, 3, 4).panels().collocation_points
    slope = -infinite_plate_spline(grid, points, z).slope[:, 0]
    return -0.2 + float(np.abs(slope + 0.2).max())


def _rigid_pitch() -> float:
    """-dz/dx / alpha at the collocation points of a 30-degree swept wing's boxes under a
    rigid pitch alpha (twist alpha cos(Lambda) about the axis, bending slope -alpha
    sin(Lambda)): 1 plus the largest deviation from 1."""
    from ..aero.lifting_surface import LiftingSurfaceWing
    from ..aero.splines import swept_beam_spline

    sweep, alpha = math.radians(30), 0.01
    model = LiftingSurfaceWing(wing=example_system("goland_wing"), sweep=sweep,
                               chordwise_panels=4, spanwise_panels=8)  # fmt: skip
    axis = model.properties().elastic_axis_points
    eta = np.hypot(*(axis - axis[0]).T)
    u = np.zeros((eta.size, 4))
    u[:, 0] = -alpha * eta * math.sin(sweep)  # z
    u[:, 1] = alpha * math.cos(sweep)  # theta about the axis
    u[:, 2] = -alpha * math.sin(sweep)  # z' along it
    points = model.boxes.panels().collocation_points
    slope = swept_beam_spline(eta, axis[0], sweep, points).slope @ u.ravel()
    return 1.0 + float(np.abs(-slope / alpha - 1.0).max())


def _nastran_bending() -> float:
    """The first bending frequency of examples/swept_wing_flutter.toml [rad/s]."""
    wing = example_system("swept_wing_flutter").wing
    return float(wing.properties().natural_frequencies_rad_s[0])


def _index() -> float:
    from ..aero.modal_lifting_surface import flutter_speed_index

    return flutter_speed_index(565.8 * _FT, 0.9165 * _FT, 239.3, 33.465)


def _mass_ratio() -> float:
    from ..aero.modal_lifting_surface import cone_mass_ratio

    c_r, c_t, s = 1.833 * _FT, 1.208 * _FT, 2.5 * _FT
    volume = math.pi * s * (c_r**2 + c_r * c_t + c_t**2) / 12
    mass = 33.465 * 0.830e-3 * _SLUG_FT3 * volume  # the panel mass of the M = 0.499 row
    return cone_mass_ratio(mass, 0.404e-3 * _SLUG_FT3, c_r, c_t, s)


def _bertin_lift_slope() -> float:
    """C_L per degree of the AR 5, 45 deg swept, untapered wing on four horseshoe vortices per
    half wing (one chordwise): A0 of the vortex lattice between a plunge (the lift's work) and
    a unit angle of attack (normalwash w = 1), per unit area and degree."""
    from ..aero.lattice_forces import LatticeForces
    from ..aero.planform import PlanformSegment, Surface

    half = PlanformSegment(span=2.5, root_chord=1.0, sweep="45 deg", spanwise_panels=4)
    surface = Surface(segments=[half], chordwise_panels=1)
    ones = np.ones((surface.panels().n, 1))
    lattice = LatticeForces(panels=surface.panels(), symmetry="symmetric", mach=0.0,
                            reduced_frequencies=np.zeros(1), reference_semichord=0.5,
                            z_force=ones, slope=ones, z=0 * ones)  # fmt: skip
    return float(lattice.steady_matrix[0, 0]) / surface.area * math.pi / 180


@cache
def _example_flutter(name: str, index: int = 0) -> Any:
    """The flutter result of the ``[[analysis]]`` number ``index`` of ``examples/NAME.toml``
    (``aerovib.flutter(system, **keys)``, as the model file runs it), computed once."""
    return aerovib().flutter(example_system(name), **example_analysis(name, index))


_IN = 0.0254  # m per inch
_AGARD_YATES = {  # Mach: (flutter-speed index, omega_F / omega_alpha), Yates's table; the
    # example's analyses 0, 1, 2 in this order
    0.499: (0.4459, 0.5353),
    0.678: (0.4174, 0.4722),
    0.901: (0.3700, 0.4225),
}
_SHARPY = (
    "SHARPy's linear UVLM (del Carre, Muñoz-Simón, Goizueta & Palacios, J. Open Source Softw. "
    "4(44), 1885, 2019, its Goland flutter case)"
)
_GOLAND_DLM = (
    "Goland wing (examples/goland_wing_dlm.toml: 4 + 3 assumed modes, rho = 1.02 kg/m^3, "
    "Mach 0), doublet lattice on 8 x 16 boxes, p-k"
)
_NASTRAN_DEMO = (
    "COSMIC NASTRAN demonstration problem D10-02-1A's reference point, from Yates & Bennett, "
    "NASA TN D-1824, 1963 (modified strip analysis and experiment: the demo does not say "
    "which; k = 0.1314, omega / omega_alpha = 0.51)"
)
_SWEPT = (
    "NASTRAN's 15-degree swept demonstration wing (examples/swept_wing_flutter.toml), doublet "
    "lattice at M = 0.45 on 4 x 8 boxes, root on the wall, p-k"
)
_AGARD = (
    "AGARD 445.6 weakened wing (examples/agard_445_6.toml: orthotropic plate, 5 modes, "
    "6 x 9 doublet-lattice boxes), p-k at the test point's Mach number and density"
)
_AGARD_MODES = (
    "the equivalent plate's modes are within 6 % of the measured ones (its torsion 5 % stiff, "
    "its panel 7 % light: tests/aero/test_agard_445_6.py), so linear potential flow on it "
    "stands a few per cent off the tunnel below the transonic dip: on 12 x 18 boxes the index "
    "is +4.9, +7.0 and +5.0 % off"
)

COMPARISON_CASES = [
    Case(
        id="goland-dlm-uvlm-speed",
        area="lifting surface",
        problem=f"{_GOLAND_DLM}: flutter speed",
        source=f"{_SHARPY}: 165.8 m/s",
        reference=165.8,
        compute=lambda: _example_flutter("goland_wing_dlm").flutter_speed,
        tolerance=0.03,
        unit="m/s",
        value="approximate",
        method="doublet lattice (PanelAero), 8 x 16 boxes, p-k on Q(k) interpolated",
        reference_kind="another code",
        band=(
            "the gap between the two potential-flow theories: the converged doublet lattice "
            "is 2.3 % above the UVLM (169.6 m/s, Richardson on 6 x 12 to 16 x 32 boxes, "
            "tests/aero/test_lifting_surface.py), the example's 8 x 16 boxes 2.1 % under it "
            "(their error estimate: 3 %); 3 % holds both"
        ),
    ),
    Case(
        id="goland-dlm-uvlm-frequency",
        area="lifting surface",
        problem=f"{_GOLAND_DLM}: flutter frequency",
        source=f"{_SHARPY}: 69.25 rad/s",
        reference=69.25,
        compute=lambda: _example_flutter("goland_wing_dlm").flutter_frequency_rad_s,
        tolerance=0.02,
        unit="rad/s",
        value="approximate",
        method="doublet lattice (PanelAero), 8 x 16 boxes, p-k on Q(k) interpolated",
        reference_kind="another code",
        band=(
            "the converged doublet lattice is 0.4 % below the UVLM's frequency (69.0 rad/s, "
            "the same mesh study), the example's 8 x 16 boxes 1.7 % above it (within their "
            "error estimate); 2 % holds both"
        ),
    ),
    Case(
        id="swept-wing-nastran-speed",
        area="lifting surface",
        problem=f"{_SWEPT}: flutter speed",
        source=f"{_NASTRAN_DEMO}: 5980 in/s",
        reference=5980 * _IN,
        compute=lambda: _example_flutter("swept_wing_flutter").flutter_speed,
        tolerance=0.05,
        unit="m/s",
        value="approximate",
        method="doublet lattice (PanelAero), 4 x 8 boxes, p-k",
        reference_kind="another code",
        band=(
            "the gap between a lifting-surface theory and the strip analysis or test the demo "
            "quotes (the demo calls the agreement good, without a figure): the converged "
            "lattice is +3.8 % (6209 in/s, 12 x 24 boxes, tests/aero/test_lifting_surface_"
            "swept.py); 5 % holds it and the example's +1.9 %"
        ),
    ),
    Case(
        id="swept-wing-nastran-frequency",
        area="lifting surface",
        problem=f"{_SWEPT}: flutter frequency",
        source=f"{_NASTRAN_DEMO}: 121 Hz",
        reference=121.0,
        compute=lambda: _example_flutter("swept_wing_flutter").flutter_frequency_hz,
        tolerance=0.05,
        unit="Hz",
        value="approximate",
        method="doublet lattice (PanelAero), 4 x 8 boxes, p-k",
        reference_kind="another code",
        band=(
            "as for the speed: the converged lattice is -3.5 % (116.8 Hz, 12 x 24 boxes); "
            "5 % holds it and the example's -1.2 %"
        ),
    ),
    *(
        Case(
            id=f"agard-445-6-index-m{mach:.3f}".replace("0.", ""),
            area="lifting surface",
            problem=f"{_AGARD}, M = {mach}: flutter-speed index U_F / (b_s omega_alpha sqrt(mu))",
            source=f"{YATES}, the table of flutter results: {_AGARD_YATES[mach][0]}",
            reference=_AGARD_YATES[mach][0],
            compute=lambda i=i: _example_flutter("agard_445_6", i).flutter_speed_index,
            tolerance=0.07,
            value="approximate",
            method="plate modes (Argyris, 12 cells) splined to a 6 x 9 doublet lattice, p-k",
            reference_kind="experiment",
            band=f"{_AGARD_MODES}; 7 % holds them",
        )
        for i, mach in enumerate(_AGARD_YATES)
    ),
    *(
        Case(
            id=f"agard-445-6-frequency-m{mach:.3f}".replace("0.", ""),
            area="lifting surface",
            problem=f"{_AGARD}, M = {mach}: flutter frequency over omega_alpha = 239.3 rad/s",
            source=f"{YATES}, the table of flutter results: {_AGARD_YATES[mach][1]}",
            reference=_AGARD_YATES[mach][1],
            compute=lambda i=i: _example_flutter("agard_445_6", i).flutter_frequency_ratio,
            tolerance=0.15,
            value="approximate",
            method="plate modes (Argyris, 12 cells) splined to a 6 x 9 doublet lattice, p-k",
            reference_kind="experiment",
            band=(
                "the flutter frequency lies between the first bending and the first torsion, "
                "and the plate's torsion is 5 % stiff: the frequency ratio follows it more "
                "than the index does (+11.5, +14.7 and +2.5 % on the example's boxes, "
                "tests/aero/test_agard_445_6.py); 15 % holds them"
            ),
        )
        for i, mach in enumerate(_AGARD_YATES)
    ),
]
"""The comparisons with another code or the wind tunnel (the manual's own section)."""

CASES = [
    Case(
        id="ips-plane-slope",
        area="lifting surface",
        problem=(
            "a plane z = 0.01 + 0.2 x - 0.1 y at 30 scattered grids, by the infinite plate "
            "spline to the collocation points of 3 x 4 boxes: -dz/dx"
        ),
        source="Harder & Desmarais, J. Aircraft 9(2), 1972: the spline reproduces planes",
        reference=-0.2,
        compute=_plane_slope,
        tolerance=CLOSED_FORM,
        value="exact",
        method="infinite plate spline (a dense solve)",
    ),
    Case(
        id="swept-beam-rigid-pitch",
        area="lifting surface",
        problem=(
            "the Goland wing's beam swept aft 30 deg, 4 x 8 boxes: a rigid pitch alpha "
            "(twist alpha cos(Lambda), bending slope -alpha sin(Lambda)) carried to the "
            "collocation points: the streamwise angle over alpha"
        ),
        source=(
            "Bisplinghoff, Ashley & Halfman, Aeroelasticity, 1955, sec. 8-6: the streamwise "
            "angle theta cos(Lambda) - w' sin(Lambda); a rigid pitch is alpha everywhere"
        ),
        reference=1.0,
        compute=_rigid_pitch,
        tolerance=CLOSED_FORM,
        value="exact",
        method="swept beam spline",
    ),
    Case(
        id="swept-wing-nastran-bending",
        area="lifting surface",
        problem=(
            "NASTRAN's 15-degree swept demonstration wing (examples/swept_wing_flutter.toml: "
            "5.72 in along the axis, EI = 102.232 lbf in^2, 1.87268e-5 lbf s^2/in^2): the "
            "first bending frequency"
        ),
        source=(
            "COSMIC NASTRAN demonstration problem D10-02-1A, its real-eigenvalue table: "
            "251.0857 rad/s (10 Hermite bars: their h^4 error, 2.4e-6 here, within 1e-5)"
        ),
        reference=251.0857,
        compute=_nastran_bending,
        tolerance=1e-5,
        unit="rad/s",
        value="exact",
        method="closed form (clamped-free beam)",
    ),
    Case(
        id="agard-445-6-index-formula",
        area="lifting surface",
        problem=(
            "AGARD 445.6, M = 0.499: U_F = 565.8 ft/s, b_s = 0.9165 ft, omega_alpha = "
            "239.3 rad/s, mu = 33.465: U_F / (b_s omega_alpha sqrt(mu))"
        ),
        source=(
            f"{YATES}, the table of flutter results: 0.4459 (its inputs to four digits: "
            "3.5e-4 relative)"
        ),
        reference=0.4459,
        compute=_index,
        tolerance=4e-4,
        value="exact",
        method="closed form",
    ),
    Case(
        id="agard-445-6-mass-ratio",
        area="lifting surface",
        problem=(
            "AGARD 445.6: the panel mass of the M = 0.499 row (mu = 33.465 at 0.830e-3 "
            "slug/ft^3) at 0.404e-3 slug/ft^3: m / (rho V), V the truncated cone"
        ),
        source=f"{YATES}, the table: mu = 68.753 at M = 0.678 (its densities to three digits)",
        reference=68.753,
        compute=_mass_ratio,
        tolerance=2e-3,
        value="exact",
        method="closed form",
    ),
    Case(
        id="vlm-bertin-swept-wing",
        area="lifting surface",
        problem=(
            "vortex lattice, incompressible: the untapered wing of aspect ratio 5 swept 45 deg, "
            "four horseshoe vortices on each half wing (one chordwise, bound vortex at the "
            "quarter chord, control point at three quarters): C_L per degree"
        ),
        source=(
            "Bertin & Cummings, Aerodynamics for Engineers, chapter 7, example 7.2 (the "
            "vortex-lattice worked example): C_L = 0.0601 alpha, alpha in degrees (three digits)"
        ),
        reference=0.0601,
        compute=_bertin_lift_slope,
        tolerance=digits(0.0601, 3) / 0.0601,
        unit="1/deg",
        value="exact",
        method="vortex lattice (PanelAero), the book's four horseshoes per half wing",
    ),
]

CASES += COMPARISON_CASES
