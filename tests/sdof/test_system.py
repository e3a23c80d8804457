"""sdof system properties against their closed forms.

References: Rao, Mechanical Vibrations, 6th ed. (SI), sections 2.2 (natural frequency, static
deflection), 2.6 (critical damping, damping ratio, damped frequency, logarithmic decrement);
Inman, Engineering Vibration, 4th ed., section 1.3 (quality factor Q = 1 / 2 zeta, time
constant 1 / zeta wn).
"""

import json
import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from aerovib import SDOF, ModelError
from aerovib.sdof import free_vibration


def test_underdamped_properties():
    m, k, zeta = 10.0, 4000.0, 0.1
    p = SDOF(mass="10 kg", stiffness="4 kN/m", damping_ratio=zeta).properties()
    wn = math.sqrt(k / m)  # 20 rad/s
    wd = wn * math.sqrt(1 - zeta**2)
    assert p.natural_frequency_rad_s == pytest.approx(wn, rel=1e-12)
    assert p.natural_frequency_hz == pytest.approx(wn / (2 * math.pi), rel=1e-12)
    assert p.period == pytest.approx(2 * math.pi / wn, rel=1e-12)
    assert p.critical_damping == pytest.approx(2 * math.sqrt(k * m), rel=1e-12)  # 400 N s/m
    assert p.damping == pytest.approx(40.0, rel=1e-12)
    assert p.damping_ratio == zeta
    assert p.damped_frequency_rad_s == pytest.approx(wd, rel=1e-12)
    assert p.damped_frequency_hz == pytest.approx(wd / (2 * math.pi), rel=1e-12)
    assert p.log_decrement == pytest.approx(2 * math.pi * zeta / math.sqrt(1 - zeta**2), rel=1e-12)
    assert p.time_constant == pytest.approx(1 / (zeta * wn), rel=1e-12)  # = 2m/c = 0.5 s
    assert p.quality_factor == pytest.approx(1 / (2 * zeta), rel=1e-12)
    assert p.damping_class == "underdamped"
    assert p.stability == "asymptotically_stable"


def test_damping_given_as_coefficient():
    p = SDOF(mass=2, stiffness=200, damping="4 N s/m").properties()
    assert p.damping_ratio == pytest.approx(4 / (2 * math.sqrt(400)), rel=1e-12)  # 0.1


@pytest.mark.parametrize(
    ("kwargs", "damping_class", "stability"),
    [
        ({"stiffness": 100}, "undamped", "marginally_stable"),
        ({"stiffness": 100, "damping_ratio": 0.5}, "underdamped", "asymptotically_stable"),
        ({"stiffness": 100, "damping_ratio": 1.0}, "critically_damped", "asymptotically_stable"),
        ({"stiffness": 100, "damping": 20.0}, "critically_damped", "asymptotically_stable"),
        ({"stiffness": 100, "damping_ratio": 3.0}, "overdamped", "asymptotically_stable"),
        ({"stiffness": 100, "damping": -1.0}, "negatively_damped", "unstable"),
        ({"stiffness": -100}, "undamped", "unstable"),
        ({"stiffness": -100, "damping": 5.0}, "overdamped", "unstable"),
        ({"stiffness": 0, "damping": 5.0}, "overdamped", "marginally_stable"),
        ({"stiffness": 0}, "undamped", "unstable"),
    ],
)
def test_damping_class_and_stability(kwargs, damping_class, stability):
    p = SDOF(mass=1, **kwargs).properties()
    assert p.damping_class == damping_class
    assert p.stability == stability


def test_values_that_do_not_exist_are_null():
    p = SDOF(mass=1, stiffness=100, damping_ratio=2).properties()
    d = json.loads(json.dumps(p.to_dict()))
    assert d["damped_frequency_rad_s"] is None and d["log_decrement"] is None
    # overdamped time constant: the slow root wn (zeta - sqrt(zeta^2 - 1))
    assert p.time_constant == pytest.approx(1 / (10 * (2 - math.sqrt(3))), rel=1e-12)
    p0 = SDOF(mass=1, stiffness=100).properties()
    assert p0.quality_factor is None and p0.time_constant is None and p0.log_decrement == 0.0


def test_static_deflection_and_equivalent_mass():
    # Rao section 2.2: wn = sqrt(g / delta_st); Rayleigh's correction adds m_s/3 of the spring
    p = SDOF(mass="20 kg", stiffness="5 kN/m", gravity="9.81 m/s^2").properties()
    assert p.static_deflection == pytest.approx(20 * 9.81 / 5000, rel=1e-12)
    assert p.natural_frequency_rad_s == pytest.approx(
        math.sqrt(9.81 / p.static_deflection), rel=1e-12
    )
    s = SDOF(mass={"sum": ["20 kg", {"spring": "3 kg"}]}, stiffness="5 kN/m")
    assert s.natural_frequency_rad_s == pytest.approx(math.sqrt(5000 / 21), rel=1e-12)


def test_series_springs_from_the_element_forms():
    s = SDOF(mass=10, stiffness={"series": ["8 kN/m", "8 kN/m"]})
    assert s.natural_frequency_rad_s == pytest.approx(20.0, rel=1e-12)


@pytest.mark.parametrize(
    ("kwargs", "pattern"),
    [
        ({"mass": -1, "stiffness": 1}, r"mass: must be positive \(got -1\)"),
        ({"mass": "10 m", "stiffness": 1}, r"mass: must be a mass"),
        ({"stiffness": 1}, r"mass: is required"),
        ({"mass": 1}, r"stiffness: is required"),
        ({"mass": 1, "stiffness": 1, "damping": 1, "damping_ratio": 0.1}, r"not both"),
        (
            {"mass": 1, "stiffness": -1, "damping_ratio": 0.1},
            r"damping_ratio: needs a positive stiffness",
        ),
        ({"mass": 1, "stiffness": 1, "friction_coefficient": 0.3}, r"normal_force: is required"),
        ({"inertia": 1, "stiffness": 1}, r"inertia: is not used"),
        ({"coordinate": "rotation", "mass": 1, "stiffness": 1}, r"mass: is not used"),
        ({"coordinate": "spin", "mass": 1, "stiffness": 1}, r"coordinate: must be one of"),
        (
            {"mass": 1, "stiffness": 1, "friction_force": -2},
            r"friction_force: must not be negative",
        ),
    ],
)
def test_bad_input_names_the_key(kwargs, pattern):
    with pytest.raises(ModelError, match=pattern):
        SDOF(**kwargs)


def test_several_problems_reported_at_once():
    with pytest.raises(ModelError) as info:
        SDOF(mass=-1, stiffness="3 kg", damping="x")
    keys = [p.key for p in info.value.problems]
    assert keys == ["mass", "stiffness", "damping"]


def test_properties_plot():
    ax = SDOF(mass=1, stiffness=100, damping_ratio=0.2).properties().plot()
    assert ax.get_lines()


@settings(max_examples=50, deadline=None)
@given(
    m=st.floats(1e-3, 1e4),
    k=st.floats(-1e6, 1e6),
    c=st.floats(-10, 1e3),
    friction=st.sampled_from([None, 0.5]),
)
def test_properties_and_responses_survive_a_json_round_trip(m, k, c, friction):
    """to_dict() is JSON-ready for every system: NaN/inf become null, arrays lists."""
    if friction and k <= 0:
        k = 1.0
    try:
        s = SDOF(mass=m, stiffness=k, damping=c, friction_force=friction)
    except ModelError:  # rates beyond float64 (test_values_beyond_float64_are_refused_...)
        assert 0 < abs(k) < 1e-290 or 0 < abs(c) < 1e-290
        return
    p = s.properties()
    back = json.loads(json.dumps(p.to_dict(), allow_nan=False))
    assert back["damping_class"] == p.damping_class and back["stability"] == p.stability
    for key, v in back.items():
        original = getattr(p, key)
        if isinstance(original, float):
            assert v == pytest.approx(original, rel=1e-15)
    r = free_vibration(s, initial_displacement=0.01, points=21)
    back = json.loads(json.dumps(r.to_dict(), allow_nan=False))
    assert len(back["time"]) == 21


# -- the edges of float64 ---------------------------------------------------------------


def test_huge_mass_and_stiffness_compute_in_scaled_form():
    # omega_n = sqrt(k/m) = 1 rad/s, poles -zeta +- i sqrt(1 - zeta^2) (Rao eq. 2.64): the
    # same numbers as m = k = 1, though k m = 1e600 is beyond float64
    big = SDOF(mass=1e300, stiffness=1e300, damping_ratio=0.5).properties()
    unit = SDOF(mass=1, stiffness=1, damping_ratio=0.5).properties()
    assert big.natural_frequency_rad_s == pytest.approx(1.0, rel=1e-15)
    assert big.damping_class == "underdamped" and big.stability == "asymptotically_stable"
    assert big.poles[0] == pytest.approx(complex(-0.5, math.sqrt(0.75)), rel=1e-14)
    assert big.critical_damping == pytest.approx(2e300, rel=1e-14)
    assert big.damped_frequency_rad_s == pytest.approx(unit.damped_frequency_rad_s, rel=1e-14)
    r = free_vibration(SDOF(mass=1e300, stiffness=1e300, damping_ratio=0.5), initial_displacement=1)
    ref = free_vibration(SDOF(mass=1, stiffness=1, damping_ratio=0.5), initial_displacement=1)
    assert r.displacement == pytest.approx(ref.displacement, rel=1e-12, abs=1e-15)


@pytest.mark.parametrize(
    "kwargs, key",
    [
        ({"mass": 1e308, "stiffness": 1}, "mass"),  # omega_n = 1e-154 rad/s
        ({"mass": 1e-320, "stiffness": 1}, "mass"),  # subnormal: digits lost
        ({"mass": 1, "stiffness": 1e308}, "stiffness"),
        ({"mass": 1, "stiffness": 1e-320}, "stiffness"),
        ({"mass": 1e308, "stiffness": 1e-320}, "stiffness"),  # reported: w = 0, "underdamped"
        ({"mass": 1e308, "stiffness": 1e308, "damping_ratio": 0.1}, "stiffness"),  # c_c = 2e308
        ({"mass": 1, "stiffness": 1, "damping_ratio": 1e308}, "damping_ratio"),
        ({"mass": 1, "stiffness": 1, "damping": 1e308}, "damping"),  # c/2m = 5e307 1/s
        ({"mass": 1, "stiffness": 1, "damping_ratio": 1e200}, "damping_ratio"),  # c/2m = 1e200
        ({"mass": 1, "stiffness": 1e-300, "damping": 1e150}, "damping"),  # slow pole 1e-450
        ({"mass": 1, "stiffness": 1e-34, "damping_ratio": 1e-307}, "damping_ratio"),  # c -> 0
        ({"mass": 4, "stiffness": 1, "damping_ratio": 5e-324}, "damping_ratio"),  # c/2m -> 0
        ({"mass": 1, "stiffness": 1, "damping": 5e-324}, "damping"),  # c/2m -> 0
        ({"mass": 1, "stiffness": -1e-320}, "stiffness"),
    ],
)
def test_values_beyond_float64_are_refused_naming_the_key(kwargs, key):
    with pytest.raises(ModelError) as info:
        SDOF(**kwargs)
    assert str(info.value).startswith(f"{key}: ")
    assert len(str(info.value).splitlines()) == 1


def test_a_subnormal_damping_that_keeps_its_sign_is_consistent():
    # zeta = 1e-320 has few digits but a sign: underdamped and decaying, poles -1e-320 +- i
    p = SDOF(mass=1, stiffness=1, damping_ratio=1e-320).properties()
    assert p.damping_class == "underdamped" and p.stability == "asymptotically_stable"
    assert p.poles[0].real == -1e-320 and p.poles[0].imag == 1.0


def test_model_file_names_the_key_beyond_float64(tmp_path):
    from aerovib.model.loader import loads

    text = '[system]\nkind = "sdof"\nmass = 1e308\nstiffness = 1e-320\n'
    with pytest.raises(ModelError, match=r"^m\.toml: \[system\]\.stiffness: is 1e-320, below"):
        loads(text, source="m.toml")


def test_scaled_poles_keep_both_roots():
    # m s^2 + c s + k with c^2 = 1e400 beyond float64: s1 s2 = k/m, s1 + s2 = -c/m (Vieta)
    from aerovib.sdof.system import poles

    s1, s2 = poles(1.0, 1e200, 1.0)
    assert s2.real == pytest.approx(-1e200, rel=1e-15, abs=0)
    assert s1.real == pytest.approx(-1e-200, rel=1e-15, abs=0)
    s1, s2 = poles(1.0, 2e100, 1e-200)  # slow root k/c = 5e-301, though (k/m) / (c/m)^2 = 0
    assert s1.real == pytest.approx(-5e-301, rel=1e-15, abs=0)
    assert s2.real == pytest.approx(-2e100, rel=1e-15, abs=0)
    s1, s2 = poles(1e-300, 0.0, 1e-300)  # k/m = 1: +- i
    assert (s1, s2) == (pytest.approx(1j, abs=0), pytest.approx(-1j, abs=0))
    s1, s2 = poles(1.0, 0.0, -4.0)  # +- 2
    assert (s1, s2) == (2.0, -2.0)


@settings(max_examples=300, deadline=None)
@given(
    log_m=st.floats(-323, 308.2),  # 10^-323.5 is the smallest float, 10^-324 is 0
    log_k=st.floats(-323, 308.2),
    log_zeta=st.one_of(st.none(), st.floats(-330, 308.2)),
)
def test_any_accepted_system_is_consistent(log_m, log_k, log_zeta):
    """Accepted or refused in one line; when accepted, finite and one classification."""
    kwargs = {"mass": 10.0**log_m, "stiffness": 10.0**log_k}
    if log_zeta is not None:
        kwargs["damping_ratio"] = 10.0**log_zeta
    try:
        s = SDOF(**kwargs)
    except ModelError as error:
        assert len(str(error).splitlines()) >= 1
        assert all(": " in line for line in str(error).splitlines())
        return
    p = s.properties()
    wn = p.natural_frequency_rad_s
    assert wn is not None and 0 < wn < math.inf
    assert wn == pytest.approx(math.sqrt(s.stiffness) / math.sqrt(s.m), rel=1e-15, abs=0)
    s1, s2 = p.poles
    assert all(math.isfinite(abs(x)) and x != 0 for x in (s1, s2))
    zeta = p.damping_ratio
    if not kwargs.get("damping_ratio"):  # none, or 10^-324 = 0
        assert p.damping_class == "undamped" and p.stability == "marginally_stable"
        assert s1.imag == pytest.approx(wn, rel=1e-14, abs=0)
    else:
        assert p.stability == "asymptotically_stable"
        assert p.damping_class == (
            "critically_damped"
            if abs(zeta - 1) <= 1e-12
            else "underdamped"
            if zeta < 1
            else "overdamped"
        )
        assert (s1.imag != 0) == (p.damping_class == "underdamped")
        product = s1.real * s2.real if s1.imag == 0 else abs(s1) ** 2  # Vieta: k/m
        # A slow root below the smallest normal float (zeta = 1e186 on k = 1e-252 N/m: the
        # slow root is -wn / 2 zeta = -5e-313) is subnormal and holds fewer than 53 bits, so
        # the product of the two roots can only match k/m to that root's own spacing.
        spacing = 2.0**-1074 * abs(s1.real if abs(s1) > abs(s2) else s2.real)
        assert product == pytest.approx(wn * wn, rel=1e-12, abs=spacing)
    r = free_vibration(s, initial_displacement=1.0, points=11)
    assert all(math.isfinite(x) for x in r.displacement)
    assert r.displacement[0] == 1.0


# -- names: one attribute per quantity, one method per analysis kind --------------------------


def test_k_is_a_deprecated_alias_of_stiffness():
    s = SDOF(mass="10 kg", stiffness="4 kN/m", damping_ratio=0.05)
    with pytest.warns(DeprecationWarning, match="use SDOF.stiffness"):
        assert s.k == s.stiffness == 4000.0
    # the derived coefficients are not twins of the inputs: m is the inertia of a rotation,
    # c comes from the ratio (c = 2 zeta sqrt(k m) = 2 * 0.05 * 200 = 20 N s/m)
    assert s.damping is None and s.c == pytest.approx(20.0, rel=1e-15)
    turn = SDOF(coordinate="rotation", inertia=2.0, stiffness=8.0, damping=0.8)
    assert turn.mass is None and turn.m == 2.0
    assert turn.damping_ratio is None and turn.zeta == pytest.approx(0.1, rel=1e-15)  # 0.8/(2*4)


def test_every_sdof_kind_is_a_method_calling_the_same_function():
    from aerovib.model.registry import ANALYSES

    meter = SDOF(mass=1, stiffness=16, damping_ratio=0.2)
    kinds = ANALYSES["sdof"]
    missing = [kind for kind in kinds if not callable(getattr(SDOF, kind, None))]
    assert missing == []
    # the method and the function give the same result (the examples of instruments.py)
    settings = {"type": "seismometer", "max_error": 0.01, "frequency": 40}
    assert (
        meter.instrument(**settings).to_dict() == kinds["instrument"](meter, **settings).to_dict()
    )
    design = {"type": "accelerometer", "max_error": "1 %", "frequency_max": "1 kHz"}
    light = SDOF(mass="10 g", stiffness=1)
    assert (
        light.instrument_design(**design).to_dict()
        == kinds["instrument_design"](light, **design).to_dict()
    )
    pulse = {"pulse": "half_sine", "amplitude": 1.0, "duration": 0.01}
    by_method = meter.shock_spectrum(base_acceleration=pulse, points=5)
    by_function = kinds["shock_spectrum"](meter, base_acceleration=pulse, points=5)
    assert by_method.to_dict() == by_function.to_dict()
