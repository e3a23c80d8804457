"""Tests of aerovib.harmonic_motion against closed forms and Rao, Mechanical Vibrations.

Reference: S. S. Rao, *Mechanical Vibrations*, 6th ed. in SI units (Pearson, 2017),
section 1.10 (harmonic motion): eqs. (1.35)-(1.38) amplitude and phase, (1.54)-(1.56)
velocity and acceleration, (1.57)-(1.58) and Example 1.18 addition, (1.63)-(1.67) and
Example 1.22 beats. Closed forms are checked to 1e-9 relative (exact arithmetic differs
only by round-off); Rao's printed values to the six figures he prints.
"""

from __future__ import annotations

import doctest
import json
import math

import matplotlib
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import aerovib.harmonic_motion
from aerovib.errors import ModelError
from aerovib.harmonic_motion import (
    Beats,
    HarmonicMotion,
    HarmonicMotionProperties,
    HarmonicSum,
    beats,
    from_amplitude_phase,
    harmonic_sum,
)

matplotlib.use("Agg")

REL = 1e-9
TIMES = np.linspace(0.0, 3.0, 1001)


@pytest.fixture
def classic() -> HarmonicMotion:
    """x(t) = 0.03 cos 30t + 0.4 sin 30t (A = 0.03, B = 0.4, w = 30 rad/s)."""
    return HarmonicMotion(cos_amplitude=0.03, sin_amplitude=0.4, frequency=30)


@pytest.fixture
def close_figures():
    import matplotlib.pyplot as plt

    yield
    plt.close("all")


def test_module_doctests():
    """The docstring examples (the classic example, Rao Examples 1.18 and 1.22) run."""
    result = doctest.testmod(aerovib.harmonic_motion, optionflags=doctest.ELLIPSIS)
    assert result.attempted > 10
    assert result.failed == 0


# --- the classic example, closed forms (Rao eqs. 1.37, 1.38; section 1.10.5) ---------------


def test_classic_example_properties(classic):
    p = classic.properties()
    assert isinstance(p, HarmonicMotionProperties)
    # X = sqrt(A^2 + B^2) = sqrt(0.03^2 + 0.4^2) = 0.401123...
    assert p.amplitude == pytest.approx(math.sqrt(0.03**2 + 0.4**2), rel=REL)
    assert p.amplitude == pytest.approx(0.401123, abs=5e-7)
    # period 2 pi / 30 = 0.20944 s; f = 30 / (2 pi) = 4.77465 Hz; 60 f = 286.479 rpm
    assert p.period == pytest.approx(2 * math.pi / 30, rel=REL)
    assert p.frequency_rad_s == pytest.approx(30.0, rel=REL)
    assert p.frequency_hz == pytest.approx(30 / (2 * math.pi), rel=REL)
    assert p.frequency_hz == pytest.approx(4.77465, abs=5e-6)
    assert p.frequency_rpm == pytest.approx(30 * 60 / (2 * math.pi), rel=REL)
    assert p.frequency_rpm == pytest.approx(286.479, abs=5e-4)
    # x = X sin(wt + phi), phi = atan(A / B) = atan(0.03 / 0.4) = 0.0748... rad
    assert p.sine_phase == pytest.approx(math.atan(0.03 / 0.4), rel=REL)
    assert 0.0748 < p.sine_phase < 0.0749
    # x = X cos(wt - phi), phi = atan(B / A) = atan(0.4 / 0.03)
    assert p.cosine_phase == pytest.approx(math.atan(0.4 / 0.03), rel=REL)
    assert p.sine_phase + p.cosine_phase == pytest.approx(math.pi / 2, rel=REL)
    # velocity and acceleration amplitudes w X and w^2 X (Rao eqs. 1.55, 1.56)
    x_amp = math.sqrt(0.03**2 + 0.4**2)
    assert p.velocity_amplitude == pytest.approx(30 * x_amp, rel=REL)
    assert p.acceleration_amplitude == pytest.approx(900 * x_amp, rel=REL)
    # the phasor Z = A - iB
    assert p.phasor == complex(0.03, -0.4)


def test_equivalent_forms_reproduce_the_motion(classic):
    """X sin(wt + phi_s) and X cos(wt - phi_c) equal A cos wt + B sin wt (1e-12)."""
    p = classic.properties()
    w, x_amp = p.frequency_rad_s, p.amplitude
    direct = 0.03 * np.cos(30 * TIMES) + 0.4 * np.sin(30 * TIMES)
    np.testing.assert_allclose(classic.evaluate(TIMES), direct, rtol=0, atol=1e-12)
    np.testing.assert_allclose(x_amp * np.sin(w * TIMES + p.sine_phase), direct, atol=1e-12)
    np.testing.assert_allclose(x_amp * np.cos(w * TIMES - p.cosine_phase), direct, atol=1e-12)
    np.testing.assert_allclose(np.real(p.phasor * np.exp(1j * w * TIMES)), direct, atol=1e-12)


@pytest.mark.parametrize(
    ("a", "b"), [(1.0, 0.0), (0.0, 1.0), (-1.0, 0.0), (0.0, -1.0), (-0.3, -0.7), (0.5, -2.0)]
)
def test_phases_in_every_quadrant(a, b):
    """atan2 keeps the quadrant: the forms hold for signs of A and B in all quadrants."""
    m = HarmonicMotion(cos_amplitude=a, sin_amplitude=b, frequency=7.0)
    p = m.properties()
    direct = a * np.cos(7 * TIMES) + b * np.sin(7 * TIMES)
    np.testing.assert_allclose(p.amplitude * np.sin(7 * TIMES + p.sine_phase), direct, atol=1e-12)
    np.testing.assert_allclose(p.amplitude * np.cos(7 * TIMES - p.cosine_phase), direct, atol=1e-12)
    assert -math.pi < p.sine_phase <= math.pi
    assert -math.pi < p.cosine_phase <= math.pi


def test_velocity_and_acceleration_are_derivatives(classic):
    """dx/dt and d2x/dt2 (Rao eqs. 1.52-1.56), checked against central differences."""
    h = 1e-6
    numeric_v = (classic.evaluate(TIMES + h) - classic.evaluate(TIMES - h)) / (2 * h)
    np.testing.assert_allclose(classic.velocity(TIMES), numeric_v, atol=1e-6)
    np.testing.assert_allclose(
        classic.acceleration(TIMES), -900 * classic.evaluate(TIMES), rtol=0, atol=1e-12
    )
    p = classic.properties()
    assert np.max(np.abs(classic.velocity(TIMES))) == pytest.approx(p.velocity_amplitude, rel=1e-4)


def test_zero_motion():
    p = HarmonicMotion(frequency=1).properties()
    assert p.amplitude == 0.0
    assert p.velocity_amplitude == 0.0
    assert p.phasor == 0j


# --- from_amplitude_phase ---------------------------------------------------------------------


def test_from_amplitude_phase_round_trip(classic):
    p = classic.properties()
    by_sine = from_amplitude_phase(p.amplitude, p.sine_phase, 30.0, form="sine")
    by_cosine = from_amplitude_phase(p.amplitude, p.cosine_phase, 30.0, form="cosine")
    for m in (by_sine, by_cosine):
        assert m.cos_amplitude == pytest.approx(0.03, rel=REL)
        assert m.sin_amplitude == pytest.approx(0.4, rel=REL)
        assert m.frequency == 30.0


def test_from_amplitude_phase_with_units():
    """2 sin(wt + 30 deg) at 1 Hz: A = 2 sin 30 deg = 1, B = 2 cos 30 deg = sqrt 3."""
    m = from_amplitude_phase(2.0, "30 deg", "1 Hz")
    assert m.cos_amplitude == pytest.approx(1.0, rel=REL)
    assert m.sin_amplitude == pytest.approx(math.sqrt(3.0), rel=REL)
    assert m.frequency == pytest.approx(2 * math.pi, rel=REL)


def test_from_amplitude_phase_lists_every_problem():
    with pytest.raises(ModelError) as info:
        from_amplitude_phase(-1.0, "3 m", 0.0, form="tangent")
    keys = [p.key for p in info.value.problems]
    assert keys == ["amplitude", "phase", "form", "frequency"]
    assert "tangent" in str(info.value)


# --- sum of harmonic motions (Rao eqs. 1.49, 1.57, 1.58; Example 1.18) ------------------------


def test_harmonic_sum_against_numeric_sum(classic):
    r = harmonic_sum(classic, cos_amplitude=-0.2, sin_amplitude=0.15)
    assert isinstance(r, HarmonicSum)
    numeric = classic.evaluate(TIMES) + (-0.2 * np.cos(30 * TIMES) + 0.15 * np.sin(30 * TIMES))
    assert r.cos_amplitude == pytest.approx(0.03 - 0.2, rel=REL)
    assert r.sin_amplitude == pytest.approx(0.4 + 0.15, rel=REL)
    np.testing.assert_allclose(
        r.amplitude * np.sin(30 * TIMES + r.sine_phase), numeric, rtol=0, atol=1e-12
    )
    np.testing.assert_allclose(
        r.amplitude * np.cos(30 * TIMES - r.cosine_phase), numeric, rtol=0, atol=1e-12
    )
    np.testing.assert_allclose(np.real(r.phasor * np.exp(30j * TIMES)), numeric, atol=1e-12)
    assert r.amplitude == pytest.approx(np.max(np.abs(numeric)), rel=1e-4)
    assert r.phasor == pytest.approx(classic.properties().phasor + complex(-0.2, -0.15), rel=REL)


def test_harmonic_sum_rao_example_1_18():
    """Rao Example 1.18: 10 cos wt + 15 cos(wt + 2) = 14.1477 cos(wt + 74.5963 deg).

    Closed form (eqs. 1.57, 1.58): X = sqrt((10 + 15 cos 2)^2 + (15 sin 2)^2) and
    alpha = atan(15 sin 2 / (10 + 15 cos 2)); Rao prints them to six figures from rounded
    intermediates, so the printed values are checked to 1e-5.
    """
    m = HarmonicMotion(cos_amplitude=10, frequency=3.0)
    r = m.sum(cos_amplitude=15 * math.cos(2), sin_amplitude=-15 * math.sin(2))
    exact_x = math.hypot(10 + 15 * math.cos(2), 15 * math.sin(2))
    exact_alpha = math.atan2(15 * math.sin(2), 10 + 15 * math.cos(2))
    assert r.amplitude == pytest.approx(exact_x, rel=REL)
    assert -r.cosine_phase == pytest.approx(exact_alpha, rel=REL)  # x = X cos(wt + alpha)
    assert r.amplitude == pytest.approx(14.1477, rel=1e-5)
    assert math.degrees(-r.cosine_phase) == pytest.approx(74.5963, rel=1e-5)
    assert -r.cosine_phase == pytest.approx(1.30, abs=5e-3)


def test_harmonic_sum_defaults_add_nothing(classic):
    r = harmonic_sum(classic)
    assert r.amplitude == pytest.approx(classic.properties().amplitude, rel=REL)


# --- beats (Rao eqs. 1.63-1.67, Fig. 1.53, Example 1.22) -------------------------------------


def test_beats_rao_example_1_22():
    """X = 1 cm, w = 20 rad/s, d = 1 rad/s: beat frequency d = 1 rad/s, period 2 pi / d."""
    m = HarmonicMotion(cos_amplitude=0.01, frequency=20.0)
    r = beats(m, frequency=21.0)
    assert isinstance(r, Beats)
    assert r.beat_frequency_rad_s == pytest.approx(1.0, rel=REL)
    assert r.beat_frequency_hz == pytest.approx(1 / (2 * math.pi), rel=REL)
    assert r.beat_period == pytest.approx(2 * math.pi, rel=REL)
    assert r.carrier_frequency_rad_s == pytest.approx(20.5, rel=REL)  # w + d/2, eq. 1.67
    assert r.max_amplitude == pytest.approx(0.02, rel=REL)  # 2X
    assert r.min_amplitude == 0.0
    # eq. (1.67): x = 2X cos(dt/2) cos((w + d/2)t)
    t = np.linspace(0.0, 15.0, 3001)
    closed = 2 * 0.01 * np.cos(0.5 * t) * np.cos(20.5 * t)
    np.testing.assert_allclose(r.evaluate(t), closed, rtol=0, atol=1e-14)
    np.testing.assert_allclose(r.envelope(t), np.abs(2 * 0.01 * np.cos(0.5 * t)), atol=1e-12)


def test_beats_unequal_amplitudes_closed_form(classic):
    """x1 = X1 sin(w1 t + phi), x2 = X2 sin(w2 t + phi), w2 below w1."""
    r = classic.beats(frequency=27.5, amplitude=0.1)
    x1 = math.hypot(0.03, 0.4)
    phi = math.atan2(0.03, 0.4)
    assert r.beat_frequency_rad_s == pytest.approx(2.5, rel=REL)
    assert r.beat_period == pytest.approx(2 * math.pi / 2.5, rel=REL)
    assert r.carrier_frequency_rad_s == pytest.approx((30 + 27.5) / 2, rel=REL)
    assert r.max_amplitude == pytest.approx(x1 + 0.1, rel=REL)
    assert r.min_amplitude == pytest.approx(x1 - 0.1, rel=REL)
    t = np.linspace(0.0, 2 * r.beat_period, 4001)
    numeric = classic.evaluate(t) + 0.1 * np.sin(27.5 * t + phi)
    np.testing.assert_allclose(r.evaluate(t), numeric, rtol=0, atol=1e-12)
    envelope = r.envelope(t)
    assert np.all(np.abs(numeric) <= envelope + 1e-12)
    assert envelope.max() == pytest.approx(r.max_amplitude, rel=1e-9)
    assert envelope.min() == pytest.approx(r.min_amplitude, rel=1e-6)


def test_beats_with_units():
    m = HarmonicMotion(sin_amplitude=1.0, frequency="10 Hz")
    r = beats(m, frequency="10.5 Hz")
    assert r.beat_frequency_hz == pytest.approx(0.5, rel=REL)
    assert r.beat_period == pytest.approx(2.0, rel=REL)


def test_beats_equal_frequencies_is_an_error():
    m = HarmonicMotion(cos_amplitude=1.0, frequency="10 Hz")
    with pytest.raises(ModelError) as info:
        beats(m, frequency=2 * math.pi * 10)
    assert info.value.problems[0].key == "frequency"
    assert "must differ from the system's frequency" in str(info.value)


# --- units -------------------------------------------------------------------------------------


def test_frequency_units():
    """A hertz is a cycle per second: "10 Hz" = 2 pi 10 rad/s; "300 rpm" = 2 pi 5 rad/s."""
    assert HarmonicMotion(frequency="10 Hz").frequency == pytest.approx(2 * math.pi * 10, rel=REL)
    assert HarmonicMotion(frequency="300 rpm").frequency == pytest.approx(
        2 * math.pi * 300 / 60, rel=REL
    )
    assert HarmonicMotion(frequency="30 rad/s").frequency == pytest.approx(30.0, rel=REL)
    p = HarmonicMotion(frequency="300 rpm").properties()
    assert p.frequency_rpm == pytest.approx(300.0, rel=REL)
    assert p.frequency_hz == pytest.approx(5.0, rel=REL)


# --- errors ------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("kwargs", "key", "text"),
    [
        ({"frequency": -1.0}, "frequency", "must be positive"),
        ({"frequency": 0}, "frequency", "must be positive"),
        ({"frequency": "10 kg"}, "frequency", "10 kg"),
        ({"cos_amplitude": 1.0}, "frequency", "is required"),
        ({"frequency": 1.0, "cos_amplitude": float("nan")}, "cos_amplitude", "finite"),
        ({"frequency": 1.0, "sin_amplitude": "3 kgs"}, "sin_amplitude", "unknown unit 'kgs'"),
        ({"frequency": 1.0, "sin_amplitude": True}, "sin_amplitude", "must be a number"),
        (
            {"frequency": 1.0, "cos_amplitude": "3 cm", "sin_amplitude": "2 deg"},
            "sin_amplitude",
            "must have the dimension of cos_amplitude (m; got rad)",
        ),
        ({"frequency": 1.0, "sin_amplitude": "5 m^9^9^9"}, "sin_amplitude", "chained exponents"),
        ({"frequency": 1.0, "frequncy": 2.0}, "frequncy", "unknown key"),
    ],
)
def test_system_errors(kwargs, key, text):
    with pytest.raises(ModelError) as info:
        HarmonicMotion(**kwargs)
    assert isinstance(info.value, ValueError)
    assert key in [p.key for p in info.value.problems]
    assert key in str(info.value)
    assert text in str(info.value)


def test_analysis_errors_name_the_key(classic):
    with pytest.raises(ModelError) as info:
        beats(classic, frequency=29.0, amplitud=0.1)
    assert "amplitud: unknown key (did you mean 'amplitude'?)" in str(info.value)
    with pytest.raises(ModelError, match="frequency: is required"):
        beats(classic)
    with pytest.raises(ModelError, match="amplitude: must not be negative"):
        beats(classic, frequency=29.0, amplitude=-0.1)
    with pytest.raises(ModelError, match="frequency: must be positive"):
        beats(classic, frequency="-29 rad/s")
    with pytest.raises(ModelError, match="cos_amplitud"):
        harmonic_sum(classic, cos_amplitud=1.0)
    with pytest.raises(ModelError, match="sin_amplitude: must be finite"):
        harmonic_sum(classic, sin_amplitude=math.inf)
    with pytest.raises(TypeError, match=r"^harmonic_sum takes a HarmonicMotion, not an object"):
        harmonic_sum(object())


def test_analysis_settings_validate_without_running():
    assert beats.validate({"frequency": "10 Hz"}) == {
        "frequency": pytest.approx(20 * math.pi),
        "amplitude": None,
    }
    assert harmonic_sum.keys == ["cos_amplitude", "sin_amplitude"]


def test_system_is_immutable(classic):
    with pytest.raises(AttributeError):
        classic.frequency = 3.0  # type: ignore[misc]


# --- results: JSON, summary, plots -------------------------------------------------------------


def test_to_dict_json_round_trip(classic):
    for result in (
        classic.properties(),
        classic.sum(cos_amplitude=0.1),
        classic.beats(frequency=31.0),
    ):
        data = result.to_dict()
        assert json.loads(json.dumps(data)) == data
    data = classic.properties().to_dict()
    for key in ("amplitude", "frequency_rad_s", "frequency_hz", "frequency_rpm", "period",
                "sine_phase", "cosine_phase"):  # fmt: skip
        assert isinstance(data[key], float)
    assert data["phasor"] == [0.03, -0.4]
    beat_keys = {"beat_frequency_rad_s", "beat_frequency_hz", "beat_period",
                 "carrier_frequency_rad_s", "max_amplitude", "min_amplitude"}  # fmt: skip
    assert beat_keys <= set(classic.beats(frequency=31.0).to_dict())
    sum_keys = {"amplitude", "sine_phase", "cosine_phase", "cos_amplitude", "sin_amplitude"}
    assert sum_keys <= set(classic.sum().to_dict())


def test_summary_and_html(classic):
    rows = dict((k, v) for k, v, _ in classic.properties().summary())
    assert rows["period"] == "0.20944 s"
    assert rows["frequency_hz"] == "4.77465 Hz"
    assert "<table>" in classic.properties()._repr_html_()


@pytest.mark.usefixtures("close_figures")
def test_plots_return_axes(classic):
    from matplotlib.axes import Axes

    p = classic.properties()
    assert set(p.figures()) == {"time_history", "phasor"}
    for plot in p.figures().values():
        assert isinstance(plot(), Axes)
    assert isinstance(classic.sum(sin_amplitude=0.2).plot(), Axes)
    assert isinstance(classic.beats(frequency=31.0).plot(), Axes)
    assert isinstance(HarmonicMotion(frequency=1.0).properties().plot_phasor(), Axes)


@pytest.mark.usefixtures("close_figures")
def test_plot_draws_on_the_given_axes(classic):
    import matplotlib.pyplot as plt

    _, ax = plt.subplots()
    assert classic.properties().plot(ax) is ax
    line = ax.get_lines()[0]
    t, x = line.get_data()
    assert t[-1] == pytest.approx(2 * 2 * math.pi / 30, rel=REL)  # two periods
    np.testing.assert_allclose(x, classic.evaluate(t), atol=1e-12)


# --- property test -----------------------------------------------------------------------------

finite = st.floats(min_value=-1e3, max_value=1e3, allow_nan=False, allow_infinity=False)


@settings(max_examples=200, deadline=None, database=None)
@given(a=finite, b=finite, w=st.floats(min_value=1e-2, max_value=1e3))
def test_phasor_reproduces_the_motion(a, b, w):
    """Re(Z e^{iwt}) = X sin(wt + phi_s) = X cos(wt - phi_c) = A cos wt + B sin wt."""
    m = HarmonicMotion(cos_amplitude=a, sin_amplitude=b, frequency=w)
    p = m.properties()
    t = np.linspace(0.0, 2 * p.period, 50)
    direct = a * np.cos(w * t) + b * np.sin(w * t)
    tol = 1e-12 * max(1.0, abs(a) + abs(b)) * 10
    assert abs(p.phasor) == pytest.approx(p.amplitude, rel=1e-12, abs=1e-300)
    np.testing.assert_allclose(np.real(p.phasor * np.exp(1j * w * t)), direct, rtol=0, atol=tol)
    np.testing.assert_allclose(p.amplitude * np.sin(w * t + p.sine_phase), direct, atol=tol)
    np.testing.assert_allclose(p.amplitude * np.cos(w * t - p.cosine_phase), direct, atol=tol)
    back = from_amplitude_phase(p.amplitude, p.sine_phase, w)
    assert back.cos_amplitude == pytest.approx(a, rel=1e-9, abs=1e-12 * p.amplitude + 1e-300)
    assert back.sin_amplitude == pytest.approx(b, rel=1e-9, abs=1e-12 * p.amplitude + 1e-300)


# -- amplitudes with units (Rao's x(t) = 0.03 cos 30t + 0.4 sin 30t, here in metres) --------


def test_amplitudes_with_units_report_in_their_si_unit():
    """X = sqrt(0.03^2 + 0.4^2) = 0.401123 m whatever units A and B are written in (Rao,
    6th ed., eq. 1.37); velocity w X and acceleration w^2 X in m/s and m/s^2 (eqs. 1.55-1.56)."""
    plain = HarmonicMotion(cos_amplitude=0.03, sin_amplitude=0.4, frequency=30).properties()
    given = HarmonicMotion(cos_amplitude="30 mm", sin_amplitude="40 cm", frequency=30)
    p = given.properties()
    assert p.unit == "m" and plain.unit == ""
    x = math.hypot(0.03, 0.4)
    assert p.amplitude == pytest.approx(x, rel=1e-12)
    assert p.velocity_amplitude == pytest.approx(30 * x, rel=1e-12)
    assert p.acceleration_amplitude == pytest.approx(900 * x, rel=1e-12)
    assert p.sine_phase == pytest.approx(plain.sine_phase, rel=1e-12)
    assert type(given.cos_amplitude) is float and given.cos_amplitude == pytest.approx(0.03)
    assert p.to_dict()["unit"] == "m"


@pytest.mark.parametrize(
    ("cos", "sin", "unit", "amplitude"),
    [
        ("3 deg", "4 deg", "rad", math.radians(5)),  # an angle: stored in rad
        ("0.3 m/s", 0.4, "m/s", 0.5),  # a plain number beside a unit is in that SI unit
        (0, "5 N", "N", 5.0),
        ("30 %", "40 %", "", 0.5),  # a ratio: a plain number
    ],
)
def test_any_dimension(cos, sin, unit, amplitude):
    p = HarmonicMotion(cos_amplitude=cos, sin_amplitude=sin, frequency=1).properties()
    assert p.unit == unit and p.amplitude == pytest.approx(amplitude, rel=1e-12)


def test_analyses_keep_the_unit():
    motion = HarmonicMotion(cos_amplitude="10 mm", frequency=20)
    total = motion.sum(cos_amplitude="5 mm", sin_amplitude=0.02)
    assert total.unit == "m" and total.cos_amplitude == pytest.approx(0.015, rel=1e-12)
    assert total.amplitude == pytest.approx(0.025, rel=1e-12)  # 3-4-5: 15 mm and 20 mm
    beat = motion.beats(frequency=21, amplitude="1 cm")
    assert beat.unit == "m" and beat.max_amplitude == pytest.approx(0.02, rel=1e-12)
    with pytest.raises(ModelError, match=r"^cos_amplitude: must be in the unit of the motion's"):
        motion.sum(cos_amplitude="5 deg")
    with pytest.raises(ModelError, match=r"^amplitude: is in m while the motion's amplitudes"):
        HarmonicMotion(cos_amplitude=1, frequency=20).beats(frequency=21, amplitude="1 cm")
    m = from_amplitude_phase("2 mm", "90 deg", 5.0)
    assert m.unit == "m" and m.cos_amplitude == pytest.approx(0.002, rel=1e-12)


def test_amplitudes_with_units_in_a_model_file():
    from aerovib.model.loader import loads, run

    text = """
    [system]
    kind = "harmonic_motion"
    cos_amplitude = "0.03 m"
    sin_amplitude = "400 mm"
    frequency = "30 rad/s"
    [[analysis]]
    kind = "sum"
    cos_amplitude = "1 cm"
    """
    result = run(loads(text))
    assert result.properties.unit == "m"
    assert result.properties.amplitude == pytest.approx(math.hypot(0.03, 0.4), rel=1e-12)
    assert result.analyses[0].result.cos_amplitude == pytest.approx(0.04, rel=1e-12)


def test_sum_is_the_method_of_the_kind_and_harmonic_sum_its_deprecated_alias(classic):
    new = classic.sum(cos_amplitude=0.1)
    with pytest.warns(DeprecationWarning, match="use HarmonicMotion.sum"):
        old = classic.harmonic_sum(cos_amplitude=0.1)
    assert old.to_dict() == new.to_dict()
