"""The vortex and doublet lattices (aerovib.numerics.lattice, PanelAero) and the planform grammar
(aerovib.aero.planform), verified against closed forms and published values.

Sign conventions: normalwash w = -dz/dx - i (k/b) z (z up), Delta c_p = Q w, the force
q A Delta c_p up at each box's quarter chord; a unit angle of attack is w = 1.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from aerovib.aero.planform import ControlSurface, Planform, PlanformSegment, Surface, spacing
from aerovib.aero.section import aerodynamic_terms
from aerovib.aero.theodorsen import theodorsen
from aerovib.errors import ModelError
from aerovib.numerics.lattice import MACH_MAX, PanelSet, steady_aic, unsteady_aic


def wing(aspect, taper=1.0, sweep_le_deg=0.0, spanwise=32, chordwise=8, **keys) -> Surface:
    """A half wing of (full) aspect ratio ``aspect``, semispan 1 m."""
    root = 4.0 / aspect / (1 + taper)  # S/2 = (c_r + c_t)/2, A = 4 / S
    seg = PlanformSegment(
        span=1.0,
        root_chord=root,
        tip_chord=taper * root,
        sweep=math.radians(sweep_le_deg),
        spanwise_panels=spanwise,
        **keys,
    )
    return Surface(segments=[seg], chordwise_panels=chordwise)


def lift_slope(surface: Surface, mach: float = 0.0) -> float:
    """C_L per radian of a symmetric half wing: sum A Delta c_p / S at w = 1."""
    p = surface.panels()
    cp = steady_aic(p, mach, "symmetric") @ np.ones(p.n)
    return float(p.areas @ cp / p.areas.sum())


def helmbold(aspect, tan_half_chord_sweep=0.0, beta=1.0, kappa=1.0) -> float:
    """DATCOM's lift-curve slope (USAF DATCOM section 4.1.3.2, Helmbold's equation with
    Diederich's sweep and Prandtl-Glauert terms): 2 pi A / (2 + sqrt(A^2 beta^2 / kappa^2
    (1 + tan^2 Lambda_c/2 / beta^2) + 4))."""
    a2 = aspect**2 * beta**2 / kappa**2 * (1 + tan_half_chord_sweep**2 / beta**2)
    return 2 * math.pi * aspect / (2 + math.sqrt(a2 + 4))


# -- the lattices -------------------------------------------------------------------------------
def test_bertin_example_four_horseshoes():
    """Bertin & Cummings, *Aerodynamics for Engineers* (chapter 7, the worked vortex-lattice
    example): the swept wing of aspect ratio 5, untapered, 45 deg sweep, four horseshoe
    vortices on the semispan (one chordwise): C_L = 0.0601 alpha (alpha in degrees), 3.4435
    per radian. The lattice is the same, so it gives the same number to the book's three
    digits."""
    s = Surface(
        segments=[PlanformSegment(span=2.5, root_chord=1.0, sweep="45 deg", spanwise_panels=4)],
        chordwise_panels=1,
    )
    assert lift_slope(s) == pytest.approx(0.0601 * 180 / math.pi, rel=1e-3)


@pytest.mark.parametrize(
    ("aspect", "taper", "sweep", "seen"),
    [
        (6.0, 1.0, 0.0, -0.060),  # rectangular
        (6.0, 0.4, 0.0, -0.028),  # tapered
        (6.0, 0.5, 35.0, -0.021),  # swept and tapered
        (4.0, 1.0, 45.0, -0.037),  # swept
    ],
)
def test_lift_slope_against_helmbold(aspect, taper, sweep, seen):
    """Flat-plate C_L_alpha against Helmbold's equation (DATCOM 4.1.3.2, kappa = 1). Helmbold's
    is a lifting-line formula for elliptic loading, bridged to slender-wing theory: it is
    approximate by a few per cent, and above a lattice for rectangular wings, whose loading is
    farther from elliptic (Glauert's tau). The lattice, 32 x 8 boxes per half wing (4 % to
    spanwise convergence, the rest is the formula), lies 2 % to 6 % below; the test holds it
    within 8 % below and not above, and the deviation seen to 0.5 %."""
    s = wing(aspect, taper, sweep)
    root = s.segments[0].root_chord
    tan_half = math.tan(math.radians(sweep)) - 0.5 * (root - taper * root) / 1.0
    ratio = lift_slope(s) / helmbold(aspect, tan_half) - 1
    assert -0.08 < ratio < 0.0
    assert ratio == pytest.approx(seen, abs=0.005)


def test_lift_slope_converges_with_the_boxes():
    """The lattice converges to lifting-surface theory like 1 / N spanwise (the rectangular
    tip): the successive differences halve, so the Richardson estimate of the remaining error
    of 32 spanwise boxes is the last difference, under 1 %."""
    values = [lift_slope(wing(6.0, spanwise=n, chordwise=4)) for n in (8, 16, 32)]
    d1, d2 = values[0] - values[1], values[1] - values[2]
    assert d1 > 0 and d2 > 0
    assert 0.4 < d2 / d1 < 0.65
    assert d2 / values[2] < 0.01


def test_prandtl_glauert_goethert_rule_is_exact():
    """Göthert's rule, exact in linear subsonic theory: beta C_L_alpha(M) of a wing equals the
    incompressible C_L_alpha of the wing stretched along the flow by 1/beta (Göthert, NACA TM
    1105, 1946; PanelAero applies it as x / beta). Round-off only."""
    for mach in (0.5, 0.8, 0.95):
        beta = math.sqrt(1 - mach**2)
        given = Surface(
            segments=[PlanformSegment(span=3.0, root_chord=1.0, spanwise_panels=12)],
            chordwise_panels=4,
        )
        stretched = Surface(
            segments=[PlanformSegment(span=3.0, root_chord=1 / beta, spanwise_panels=12)],
            chordwise_panels=4,
        )
        assert beta * lift_slope(given, mach) == pytest.approx(lift_slope(stretched), rel=1e-10)


def test_prandtl_glauert_scaling_of_a_high_aspect_ratio_wing():
    """Prandtl-Glauert: beta C_L_alpha(M) tends to the incompressible C_L_alpha as the aspect
    ratio grows (the 2-D limit, a = 2 pi / beta). The deficit 1 - beta C_L_alpha(M) /
    C_L_alpha(0) of a finite wing is a 3-D effect (the wing's effective aspect ratio is beta A)
    and falls like 1 / A: seen 7.5 % and 4.3 % at M = 0.8 for A = 20 and 40 (1.9 % and 1.0 %
    at M = 0.5), each within 1.5 % of Helmbold's equation with beta (DATCOM 4.1.3.2), which
    is exact in the same limit."""
    deficits = []
    for aspect in (20.0, 40.0):
        s = wing(aspect, spanwise=40, chordwise=4)
        low = lift_slope(s)
        for mach in (0.5, 0.8):
            beta = math.sqrt(1 - mach**2)
            lattice = beta * lift_slope(s, mach) / low
            theory = beta * helmbold(aspect, beta=beta) / helmbold(aspect)
            assert lattice == pytest.approx(theory, rel=0.015)
            deficits.append(1 - lattice)
    assert all(0 < d < 0.08 for d in deficits)
    assert deficits[2] < 0.65 * deficits[0] and deficits[3] < 0.65 * deficits[1]


def test_dlm_tends_to_vlm_as_k_tends_to_zero():
    """At k = 0 the doublet lattice is the vortex lattice (its steady part, by construction),
    and as k -> 0 it tends to it as Q(k) = Q_VLM + ik Q_1 + O(k^2): the imaginary part of
    the difference is linear in k, the real part quadratic (seen: max |Im dQ| / max |Q_VLM|
    = 0.134 k and max |Re dQ| = 0.21 k^2, to 1e-7 from k = 1e-6 to 1e-3). Tolerance 1e-4 on
    the slopes' constancy: the kernel's approximation (Laschka's exponentials) is smooth
    in k, so only round-off of the difference (1e-16 / 1e-6 at the smallest k) enters."""
    p = wing(6.0, spanwise=8, chordwise=4).panels()
    q0 = steady_aic(p, 0.0, "symmetric")
    ks = np.array([0.0, 1e-6, 1e-4, 1e-3])
    q = unsteady_aic(p, 0.0, ks, 0.5, "symmetric")
    scale = np.abs(q0).max()
    assert np.abs(q[0] - q0).max() <= 1e-12 * scale
    d = (q[1:] - q0) / scale
    im = np.abs(d.imag).max(axis=(1, 2)) / ks[1:]
    re = np.abs(d.real).max(axis=(1, 2)) / ks[1:] ** 2
    assert im == pytest.approx(np.full(3, im[0]), rel=1e-4)
    assert re[1:] == pytest.approx(np.full(2, re[1]), rel=1e-3)
    assert 0.05 < im[0] < 0.5


def section_aerodynamics(a: float, b: float, k: float) -> np.ndarray:
    """Theodorsen's Q_s on (h down, theta nose up), rows (-L, M_EA) per unit q and span."""
    t = aerodynamic_terms(a, b)
    c = theodorsen(np.array([k]))[0]
    full = (
        t["n0"]
        + 1j * k * t["n1"]
        - k**2 * t["n2"]
        + c * np.outer(t["r"], t["w0"] + 1j * k * t["w1"])
    )
    return full[:2, :2]


def midspan_section(aspect: float, k: float, b: float = 0.5, a: float = -0.2) -> np.ndarray:
    """The doublet lattice's lift and moment per unit span at mid-span of a rectangular wing
    (the first strip of the symmetric half-model), as a 2 x 2 like Theodorsen's."""
    spanwise = {4.0: 16, 8.0: 24, 16.0: 32}[aspect]
    surf = Surface(
        segments=[
            PlanformSegment(
                span=aspect * b,
                root_chord=2 * b,
                spanwise_panels=spanwise,
                spanwise_spacing="cosine",
            )
        ],
        chordwise_panels=8,
    )
    p = surf.panels()
    q = unsteady_aic(p, 0.0, [k], b, "symmetric")[0]
    x_ea = (1 + a) * b
    x = p.collocation_points[:, 0]
    strip = slice(0, 8)
    dy = p.widths[0]
    out = np.zeros((2, 2), complex)
    for j, w in enumerate([np.full(p.n, 1j * k / b), 1.0 + 1j * (k / b) * (x - x_ea)]):
        lift = p.areas[strip] * (q @ w)[strip] / dy
        out[0, j] = -lift.sum()
        out[1, j] = lift @ (x_ea - p.force_points[strip, 0])
    return out


def test_high_aspect_ratio_wing_tends_to_theodorsen_strips():
    """Strip theory is the limit of the lifting surface as the aspect ratio grows: at
    mid-span of a rectangular wing the lattice's lift and moment of a plunging and pitching
    section (a = -0.2, k = 0.1) tend to Theodorsen's (NACA Report 496, 1935). The 3-D part
    falls like the wake's downwash, faster than 1 / A; seen: 22 %, 8.8 %, 3.0 % at aspect
    ratios 4, 8, 16 (of the largest entry), with a floor near 1 % from 8 chordwise boxes.
    The test: each doubling of A at least halves the error, and 4 % at A = 16."""
    errors = []
    for aspect in (4.0, 8.0, 16.0):
        th = section_aerodynamics(-0.2, 0.5, 0.1)
        errors.append(np.abs(midspan_section(aspect, 0.1) - th).max() / np.abs(th).max())
    assert errors[1] < 0.5 * errors[0]
    assert errors[2] < 0.5 * errors[1]
    assert errors[2] < 0.04


def test_half_models_fold_the_full_surface():
    """A symmetric (antisymmetric) half-model's AIC is the full surface's response to a
    symmetric (antisymmetric) normalwash, on the right half: the mirror images folded."""
    half = wing(5.0, 0.6, 20.0, spanwise=6, chordwise=3).panels()
    full = half.joined(half.mirrored())
    rng = np.random.default_rng(1)
    w = rng.standard_normal(half.n)
    for k in (0.0, 0.4):
        qf = unsteady_aic(full, 0.3, [k], 0.4)[0]
        for sym, sign in (("symmetric", 1.0), ("antisymmetric", -1.0)):
            qh = unsteady_aic(half, 0.3, [k], 0.4, sym)[0]
            expect = (qf @ np.concatenate([w, sign * w]))[: half.n]
            assert np.allclose(qh @ w, expect, rtol=1e-10, atol=1e-10 * np.abs(expect).max())


def test_mach_above_the_subsonic_lattice_is_refused():
    p = wing(6.0, spanwise=2, chordwise=2).panels()
    for call in (lambda: steady_aic(p, 0.96), lambda: unsteady_aic(p, 1.2, [0.1], 1.0)):
        with pytest.raises(ModelError) as err:
            call()
        assert str(err.value).count("\n") == 0
        assert f"{MACH_MAX}" in str(err.value) and "mach" in str(err.value)
    assert steady_aic(p, MACH_MAX).shape == (p.n, p.n)


def test_wide_boxes_warn():
    """Boxes wider than 4 chords (span / chord) warn, naming the rule, once per call."""
    from aerovib.numerics.lattice import BoxAspectWarning

    p = wing(6.0, spanwise=2, chordwise=4).panels()  # boxes 0.5 m wide, 0.083 m long
    with pytest.warns(BoxAspectWarning, match="aspect ratio"):
        steady_aic(p)


def test_panel_set_rejects_bad_corners():
    with pytest.raises(ModelError, match=r"\(n, 4, 3\)"):
        PanelSet(np.zeros((3, 3, 3)))
    with pytest.raises(ModelError, match="positive area"):
        PanelSet(np.zeros((1, 4, 3)))


# -- the planform -------------------------------------------------------------------------------
def test_planform_geometry():
    """Areas, the sweep and the tip leading edge, the dihedral, two segments."""
    inner = PlanformSegment(
        span=2.0, root_chord=2.0, tip_chord=1.5, sweep="30 deg", spanwise_panels=4
    )
    outer = PlanformSegment(
        span=1.0,
        root_chord=1.5,
        tip_chord=1.0,
        tip_leading_edge=0.5,
        dihedral="10 deg",
        spanwise_panels=3,
        spanwise_spacing="cosine",
    )
    s = Surface(segments=[inner, outer], chordwise_panels=5, chordwise_spacing="cosine")
    p = s.panels()
    assert p.n == 5 * 7 and s.shape == (5, 7)
    area = 0.5 * (2.0 + 1.5) * 2.0 + 0.5 * (1.5 + 1.0) * 1.0  # in each segment's plane
    assert p.areas.sum() == pytest.approx(area, rel=1e-12)
    assert s.area == pytest.approx(3.5 + 1.25 * math.cos(math.radians(10)), rel=1e-12)
    tip = p.corners[-5, 3]  # outboard leading edge of the tip's first chordwise box
    expect = [
        2.0 * math.tan(math.radians(30)) + 0.5,
        2.0 + math.cos(math.radians(10)),
        math.sin(math.radians(10)),
    ]
    assert np.allclose(tip, expect, atol=1e-12)
    assert np.all(p.normals[:, 2] > 0.98)
    assert np.allclose(
        spacing(4, "cosine"), [0, (1 - math.sqrt(0.5)) / 2, 0.5, (1 + math.sqrt(0.5)) / 2, 1]
    )


def test_control_surface_boxes():
    """The hinge line and the span ends are box edges; the boxes behind the hinge within the
    span range are the control surface's."""
    aileron = ControlSurface(name="aileron", hinge=0.75, start=0.5, end=0.9)
    s = Surface(
        segments=[PlanformSegment(span=4.0, root_chord=1.0, spanwise_panels=8)],
        chordwise_panels=8,
        control_surfaces=[aileron],
    )
    assert 0.75 in s.chord_fractions
    plan = Planform(surfaces=[s], symmetry="antisymmetric")
    mask = plan.control_boxes("aileron")
    p = plan.panels()
    assert p.areas[mask].sum() == pytest.approx(0.25 * 1.0 * 0.4 * 4.0, rel=1e-12)
    assert np.all(p.corners[mask][..., 0] >= 0.75 - 1e-12)
    with pytest.raises(ModelError, match="no control surface"):
        plan.control_boxes("rudder")


def test_planform_rules():
    with pytest.raises(ValueError, match="sweep or this"):
        PlanformSegment(span=1.0, root_chord=1.0, sweep=0.1, tip_leading_edge=0.2)
    left = Surface(
        segments=[PlanformSegment(span=1.0, root_chord=1.0)], root_leading_edge=(0, -2, 0)
    )
    with pytest.raises(ValueError, match="right"):
        Planform(surfaces=[left])
    assert Planform(surfaces=[left], symmetry="none").panels().n == 64
    with pytest.raises(ValueError, match="own name"):
        Planform(surfaces=[left, left], symmetry="none")


def test_wing_and_tail_together_and_the_plot():
    w = Surface(
        segments=[PlanformSegment(span=5.0, root_chord=1.5, tip_chord=0.8, sweep="5 deg")],
        control_surfaces=[ControlSurface(name="flap", hinge=0.7, end=0.4)],
    )
    t = Surface(
        name="tail",
        root_leading_edge=(6.0, 0.0, 0.5),
        segments=[PlanformSegment(span=1.8, root_chord=0.9, tip_chord=0.5, sweep="25 deg")],
        chordwise_panels=4,
    )
    plan = Planform(surfaces=[w, t])
    where = plan.surface_boxes()
    assert where["tail"].stop - where["tail"].start == 32
    assert plan.reference_area == pytest.approx(w.area + t.area)
    ax = plan.plot(structure=np.array([[0.5, 0.0], [0.5, 5.0]]))
    assert "boxes" in ax.get_title()


def test_aics_are_kept_by_geometry_mach_and_frequency(monkeypatch):
    """The AICs computed once are found again, bit for bit, for the same boxes, symmetry,
    Mach and omega / U (also through another b_ref with the same k / b), and computed anew
    otherwise; the cache keeps to its byte budget, least recently used first out."""
    from aerovib.numerics import lattice

    lattice.clear_aic_cache()
    p = wing(6.0, spanwise=4, chordwise=2).panels()
    calls = []
    real = lattice._fold
    monkeypatch.setattr(lattice, "_fold", lambda *a: calls.append(1) or real(*a))
    first = unsteady_aic(p, 0.3, [0.0, 0.2, 0.4], 1.0, "symmetric")
    assert len(calls) == 3
    again = unsteady_aic(p, 0.3, [0.4, 0.8], 2.0, "symmetric")  # k / b = 0.2, 0.4
    assert len(calls) == 3
    np.testing.assert_array_equal(again, first[1:])
    unsteady_aic(p, 0.5, [0.2], 1.0, "symmetric")  # another Mach
    unsteady_aic(p, 0.3, [0.2], 1.0, "antisymmetric")  # another symmetry
    assert len(calls) == 5
    small = lattice._AicCache(budget=2 * first[0].nbytes)
    for i in range(3):
        small.put(("key", i), first[i])
    assert small.get(("key", 0)) is None and small.get(("key", 2)) is not None
    assert small.size == 2 * first[0].nbytes
    lattice.clear_aic_cache()


def test_the_lattices_leave_the_root_logger_unconfigured(monkeypatch, capsys):
    """PanelAero's ``logging.debug`` would otherwise call ``logging.basicConfig`` (Python's
    rule for the module's functions on a root logger without handlers); its warnings still
    reach stderr through the last-resort handler."""
    import logging

    from aerovib.numerics import lattice

    root = logging.getLogger()
    monkeypatch.setattr(root, "handlers", [])  # a process that configured no logging
    lattice.clear_aic_cache()
    p = wing(6.0, spanwise=4, chordwise=2).panels()
    unsteady_aic(p, 0.5, [0.0, 0.3], 0.5, "symmetric")
    assert root.handlers == []
    with lattice._root_logger_kept():
        logging.warning("flipped panels")
    assert root.handlers == []
    assert "flipped panels" in capsys.readouterr().err
