"""Step, impulse, pulse, table and CSV forcing of an sdof system against closed forms.

References: Rao, Mechanical Vibrations, 6th ed. (SI), section 4.5.1 (impulse response
h = e^{-zeta wn t} sin(wd t)/(m wd)), section 4.5.2 (Duhamel's integral: the responses to a
rectangular pulse, x = F0/k [cos wn (t - td) - cos wn t] after it, and to a half-sine pulse),
section 4.7 (step response x = F0/k [1 - e^{-zeta wn t}(cos wd t + zeta/sqrt(1-zeta^2) sin wd
t)], peak time pi/wd, overshoot e^{-zeta pi/sqrt(1-zeta^2)}); Ogata, Modern Control
Engineering, 5th ed., section 5-3 (2 % settling time); superposition of delayed steps and
ramps for the polyline pulses (the ramp response is the particular solution (t - 2 zeta/wn)/k
plus the free response that starts it at rest).
"""

import json
import math

import numpy as np
import pytest
import scipy.optimize

from aerovib import SDOF, ModelError, loads, run
from aerovib.cli import examples_dir
from aerovib.report.output import write_json_only
from aerovib.sdof import free_response
from aerovib.sdof.transient import forced_response, impulse_response, step_response

REL = 1e-6


def step_formula(m, k, zeta, f0, t):
    """Rao section 4.7, zeta < 1; 0 before t = 0."""
    wn = math.sqrt(k / m)
    wd = wn * math.sqrt(1 - zeta**2)
    t = np.asarray(t, dtype=float)
    x = (f0 / k) * (
        1
        - np.exp(-zeta * wn * t) * (np.cos(wd * t) + zeta / math.sqrt(1 - zeta**2) * np.sin(wd * t))
    )
    return np.where(t >= 0, x, 0.0)


def ramp_formula(m, k, zeta, slope, t):
    """Response to F = slope * t from rest (zeta < 1), 0 before t = 0."""
    wn = math.sqrt(k / m)
    wd = wn * math.sqrt(1 - zeta**2)
    t = np.asarray(t, dtype=float)
    x = (slope / k) * (
        t
        - 2 * zeta / wn
        + np.exp(-zeta * wn * t)
        * (2 * zeta / wn * np.cos(wd * t) - (1 - 2 * zeta**2) / wd * np.sin(wd * t))
    )
    return np.where(t >= 0, x, 0.0)


M, K, ZETA = 10.0, 4000.0, 0.1  # wn = 20 rad/s
WN = 20.0
WD = WN * math.sqrt(1 - ZETA**2)
SYSTEM = SDOF(mass=M, stiffness=K, damping_ratio=ZETA)


def last_crossing(function, final, band, t_end):
    """The 2 % settling time found independently: dense scan for the last excursion, then brentq."""
    t = np.linspace(0, t_end, 400_001)
    outside = np.flatnonzero(np.abs(function(t) - final) > band)
    i = outside[-1]
    return scipy.optimize.brentq(
        lambda s: abs(function(np.array([s]))[0] - final) - band, t[i], t[i + 1], xtol=1e-15
    )


# -- step -----------------------------------------------------------------------------------------


def test_step_response_closed_form_and_specifications():
    r = step_response(SYSTEM, force_amplitude="100 N")
    np.testing.assert_allclose(
        r.displacement, step_formula(M, K, ZETA, 100, r.time), rtol=0, atol=1e-15
    )
    assert r.final_displacement == pytest.approx(0.025, rel=1e-14)
    assert r.peak_time == pytest.approx(math.pi / WD, rel=1e-14)
    overshoot = math.exp(-ZETA * math.pi / math.sqrt(1 - ZETA**2))
    assert r.overshoot == pytest.approx(overshoot, rel=1e-14)
    assert r.peak_displacement == pytest.approx(0.025 * (1 + overshoot), rel=1e-14)
    # the true peak of the curve is where the closed form says
    assert r.peak_displacement == pytest.approx(
        step_formula(M, K, ZETA, 100, math.pi / WD), rel=1e-14
    )
    expected = last_crossing(lambda t: step_formula(M, K, ZETA, 100, t), 0.025, 0.0005, 3.0)
    assert r.settling_time == pytest.approx(expected, rel=1e-9)
    assert r.settling_time == pytest.approx(4 / (ZETA * WN), rel=0.1)  # Ogata's 4 / (zeta wn)


@pytest.mark.parametrize("zeta", [1.0, 1.0 + 1e-9, 1.0 - 1e-9])
def test_step_critically_damped(zeta):
    # Rao section 4.7 with zeta = 1: x = F0/k [1 - (1 + wn t) e^{-wn t}], no overshoot
    r = step_response(SDOF(mass=1, stiffness=100, damping_ratio=zeta), force_amplitude=100)
    wn = 10.0
    expected = 1 - (1 + wn * r.time) * np.exp(-wn * r.time)
    np.testing.assert_allclose(r.displacement, expected, rtol=0, atol=2e-9)
    assert np.all(np.isfinite(r.displacement))
    if zeta == 1.0:
        assert r.overshoot == 0.0 and r.peak_time is None and r.peak_displacement == 1.0
        settle = scipy.optimize.brentq(lambda t: (1 + wn * t) * math.exp(-wn * t) - 0.02, 0.1, 2)
        assert r.settling_time == pytest.approx(settle, rel=1e-9)


def test_step_overdamped():
    # zeta = 2: x = F0/k [1 + (s2 e^{s1 t} - s1 e^{s2 t})/(s1 - s2)] (Rao section 2.6 roots)
    r = step_response(SDOF(mass=1, stiffness=100, damping_ratio=2.0), force_amplitude=1.0)
    s1, s2 = (-2 + math.sqrt(3)) * 10, (-2 - math.sqrt(3)) * 10
    expected = (1 + (s2 * np.exp(s1 * r.time) - s1 * np.exp(s2 * r.time)) / (s1 - s2)) / 100
    np.testing.assert_allclose(r.displacement, expected, rtol=1e-12, atol=1e-17)
    settle = scipy.optimize.brentq(
        lambda t: abs((s2 * math.exp(s1 * t) - s1 * math.exp(s2 * t)) / (s1 - s2)) - 0.02, 0.01, 5
    )
    assert r.settling_time == pytest.approx(settle, rel=1e-9)
    assert r.overshoot == 0.0


def test_step_undamped_never_settles():
    r = step_response(SDOF(mass=1, stiffness=100), force_amplitude=1.0)
    assert r.overshoot == pytest.approx(1.0) and r.peak_displacement == pytest.approx(0.02)
    assert r.peak_time == pytest.approx(math.pi / 10, rel=1e-14)
    assert r.settling_time is None and r.final_displacement is None


def test_step_needs_positive_stiffness():
    with pytest.raises(ModelError, match="stiffness: must be positive"):
        step_response(SDOF(mass=1, stiffness=-10), force_amplitude=1.0)
    with pytest.raises(ModelError, match="force_amplitude: must not be zero"):
        step_response(SYSTEM, force_amplitude=0)


# -- impulse --------------------------------------------------------------------------------------


def test_impulse_response_function():
    # Rao section 4.5.1: x = I e^{-zeta wn t} sin(wd t) / (m wd), peak where tan(wd t) = wd/sigma
    r = impulse_response(SYSTEM, impulse="5 N s")
    sigma = ZETA * WN
    expected = 5 * np.exp(-sigma * r.time) * np.sin(WD * r.time) / (M * WD)
    np.testing.assert_allclose(r.displacement, expected, rtol=0, atol=1e-15)  # 1.2e-17 seen
    tp = math.atan2(WD, sigma) / WD
    assert r.peak_time == pytest.approx(tp, rel=1e-12)
    assert r.peak_displacement == pytest.approx(
        5 * math.exp(-sigma * tp) * math.sin(WD * tp) / (M * WD), rel=1e-12
    )
    band = 0.02 * r.peak_displacement
    h = lambda t: 5 * np.exp(-sigma * t) * np.sin(WD * t) / (M * WD)  # noqa: E731
    assert r.settling_time == pytest.approx(last_crossing(h, 0.0, band, 3.0), rel=1e-9)
    assert r.force is None


def test_impulse_undamped_and_critical():
    r = impulse_response(SDOF(mass=2, stiffness=200), impulse=1.0)
    assert r.peak_time == pytest.approx(math.pi / 20, rel=1e-14)  # pi / (2 wn)
    assert r.peak_displacement == pytest.approx(1 / (2 * 10), rel=1e-14)  # I / (m wn)
    r = impulse_response(SDOF(mass=1, stiffness=100, damping_ratio=1.0), impulse=1.0)
    assert r.peak_time == pytest.approx(0.1, rel=1e-12)  # x = I t e^{-wn t}/m peaks at 1/wn
    assert r.peak_displacement == pytest.approx(0.1 / math.e, rel=1e-12)


# -- pulses ---------------------------------------------------------------------------------------

UNDAMPED = SDOF(mass=1, stiffness=(2 * math.pi) ** 2)  # T = 1 s


@pytest.mark.parametrize("td", [0.1, 0.5, 0.8])
def test_rectangular_pulse_undamped(td):
    # Rao section 4.5.2: x = F0/k (1 - cos wn t) during, F0/k [cos wn (t - td) - cos wn t] after;
    # x_max = 2 F0/k for td >= T/2, else 2 F0/k sin(pi td / T)
    k = UNDAMPED.stiffness
    r = forced_response(
        UNDAMPED, force={"pulse": "rectangular", "amplitude": 10.0, "duration": td}, duration=3.0
    )
    w, t = 2 * math.pi, r.time
    expected = np.where(t <= td, 1 - np.cos(w * t), np.cos(w * (t - td)) - np.cos(w * t)) * 10 / k
    np.testing.assert_allclose(r.displacement, expected, rtol=0, atol=1e-10 * 10 / k)
    dlf = 2.0 if td >= 0.5 else 2 * math.sin(math.pi * td)
    assert abs(r.peak_displacement) * k / 10 == pytest.approx(dlf, rel=REL)
    assert td in set(np.round(t, 12))  # the pulse's end is a sample


def test_rectangular_pulse_damped_is_two_steps():
    r = forced_response(
        SYSTEM, force={"pulse": "rectangular", "amplitude": "100 N", "duration": "0.1 s"}
    )
    t = r.time
    expected = step_formula(M, K, ZETA, 100, t) - step_formula(M, K, ZETA, 100, t - 0.1)
    np.testing.assert_allclose(r.displacement, expected, rtol=0, atol=1e-12)
    assert r.final_displacement == 0.0
    h = lambda s: step_formula(M, K, ZETA, 100, s) - step_formula(M, K, ZETA, 100, s - 0.1)  # noqa: E731
    settle = last_crossing(h, 0.0, 0.02 * abs(r.peak_displacement), t[-1])
    assert r.settling_time == pytest.approx(settle, rel=1e-6)


@pytest.mark.parametrize("td", [0.3, 0.5, 1.7])
def test_half_sine_pulse_undamped(td):
    # Duhamel's integral (Rao section 4.5.2): during the pulse, with w = pi/td and r = w/wn,
    # x = (F0/k) (sin wt - r sin wn t)/(1 - r^2), at r = 1 (td = T/2) the resonant limit
    # x = (F0/2k)(sin wn t - wn t cos wn t); after it, free vibration from x(td), x'(td)
    wn, w = 2 * math.pi, math.pi / td
    ratio = w / wn
    k, f0 = UNDAMPED.stiffness, 3.0
    r = forced_response(UNDAMPED, force={"pulse": "half_sine", "amplitude": f0, "duration": td})
    t = r.time
    if ratio == 1:
        x_in = lambda s: f0 / (2 * k) * (np.sin(wn * s) - wn * s * np.cos(wn * s))  # noqa: E731
        v_end = f0 / (2 * k) * wn**2 * td * math.sin(wn * td)
    else:
        x_in = lambda s: f0 / k * (np.sin(w * s) - ratio * np.sin(wn * s)) / (1 - ratio**2)  # noqa: E731
        v_end = f0 / k * (w * math.cos(w * td) - ratio * wn * math.cos(wn * td)) / (1 - ratio**2)
    x_after, _ = free_response(1.0, 0.0, wn**2, float(x_in(td)), v_end, np.maximum(t - td, 0))
    expected = np.where(t <= td, x_in(t), x_after)
    np.testing.assert_allclose(r.displacement, expected, rtol=0, atol=REL * np.abs(expected).max())
    assert abs(r.peak_displacement) == pytest.approx(np.abs(expected).max(), rel=REL)


def test_polyline_pulses_are_superposed_ramps():
    # triangular = (2F0/td)[R(t) - 2R(t - td/2) + R(t - td)]; sawtooth (terminal peak)
    # = (F0/td)[R(t) - R(t - td)] - F0 S(t - td); ramp (rise then hold) = (F0/td)[R(t) - R(t - td)]
    f0, td = 50.0, 0.12
    R = lambda s: ramp_formula(M, K, ZETA, 1.0, s)  # noqa: E731
    S = lambda s: step_formula(M, K, ZETA, 1.0, s)  # noqa: E731
    cases = {
        "triangular": lambda t: 2 * f0 / td * (R(t) - 2 * R(t - td / 2) + R(t - td)),
        "sawtooth": lambda t: f0 / td * (R(t) - R(t - td)) - f0 * S(t - td),
        "ramp": lambda t: f0 / td * (R(t) - R(t - td)),
    }
    for shape, exact in cases.items():
        r = forced_response(SYSTEM, force={"pulse": shape, "amplitude": f0, "duration": td})
        expected = exact(r.time)
        np.testing.assert_allclose(
            r.displacement, expected, rtol=0, atol=1e-10 * np.abs(expected).max(), err_msg=shape
        )
    # the ramp settles at F0/k, with an overshoot
    r = forced_response(SYSTEM, force={"pulse": "ramp", "amplitude": f0, "duration": td})
    assert r.final_displacement == pytest.approx(f0 / K, rel=1e-14)
    assert r.overshoot == pytest.approx((r.peak_displacement - f0 / K) / (f0 / K), rel=1e-12)
    assert 0 < r.overshoot < math.exp(-ZETA * math.pi / math.sqrt(1 - ZETA**2))  # below a step's


# -- tables and files -----------------------------------------------------------------------------


def test_table_of_a_polyline_equals_the_pulse():
    td = 0.12
    pulse = forced_response(SYSTEM, force={"pulse": "triangular", "amplitude": 50, "duration": td})
    table = forced_response(
        SYSTEM,
        force={"table": {"time": [0, td / 2, td], "value": [0, 50, 0]}},
        duration=pulse.time[-1],
        time_step=pulse.time[1] - pulse.time[0],
    )
    np.testing.assert_allclose(table.displacement, pulse.displacement, rtol=0, atol=1e-15)


def test_table_values_may_carry_units():
    a = forced_response(SYSTEM, force={"table": {"time": [0, 0.1], "value": ["1 kN", "0 N"]}})
    b = forced_response(SYSTEM, force={"table": {"time": [0, 0.1], "value": [1000, 0]}})
    np.testing.assert_array_equal(a.displacement, b.displacement)


def test_csv_file_equals_the_table(tmp_path):
    t = np.linspace(0, 0.2, 41)
    f = 100 * np.sin(15 * t)
    (tmp_path / "force.csv").write_text(
        "# a force record\ntime,value\n"
        + "".join(f"{float(a)!r},{float(b)!r}\n" for a, b in zip(t, f, strict=True))
    )
    model = loads(
        """
        [model]
        title = "csv"
        [system]
        kind = "sdof"
        mass = 10
        stiffness = 4000
        damping_ratio = 0.1
        [[analysis]]
        kind = "forcing"
        force = { file = "force.csv" }
        """,
        source=str(tmp_path / "model.toml"),
    )
    from_file = run(model).analyses[0].result
    from_table = forced_response(SYSTEM, force={"table": {"time": t, "value": f}})
    np.testing.assert_array_equal(from_file.displacement, from_table.displacement)
    assert "force.csv" in from_file.excitation
    text = write_json_only(run(model), tmp_path / "out")  # the settings hold a Path
    assert json.loads(text)["analyses"][0]["settings"]["force"]["file"].endswith("force.csv")


def test_uneven_table_is_resampled_on_an_even_step():
    # a ramp 0 -> 1 kN over 0.1 s then held, given with uneven samples on the line
    t = [0.0, 0.013, 0.05, 0.1, 0.4]
    v = [0.0, 130.0, 500.0, 1000.0, 1000.0]
    r = forced_response(SYSTEM, force={"table": {"time": t, "value": v}}, duration=0.4)
    dt = r.time[1] - r.time[0]
    np.testing.assert_allclose(np.diff(r.time), dt, rtol=1e-9)
    R = lambda s: ramp_formula(M, K, ZETA, 1e4, s)  # noqa: E731
    inside = r.time <= 0.4
    expected = R(r.time) - R(r.time - 0.1)
    assert np.max(np.abs(r.displacement[inside] - expected[inside])) < 1e-3 * 0.25


@pytest.mark.parametrize("jitter", [0.0, 1e-7])
def test_an_even_record_sampled_finer_is_its_polyline(jitter):
    # an even record on its own grid is read without resampling; at a quarter of its spacing
    # its samples are the polyline's (np.interp), as for a record whose times carry print
    # noise (jitter: 1e-7 of a step, inside the 1e-6 that counts as even)
    rng = np.random.default_rng(7)
    t = np.linspace(0.0, 0.5, 51)
    t[1:-1] += jitter * 0.01 * rng.standard_normal(49)
    v = 100.0 * rng.standard_normal(t.size)
    table = {"table": {"time": t, "value": v}}
    own = forced_response(SYSTEM, force=table, time_step=0.01, duration=0.5)
    np.testing.assert_allclose(own.force, np.interp(own.time, t, v), rtol=0, atol=1e-12)
    fine = forced_response(SYSTEM, force=table, time_step=0.0025, duration=0.5)
    assert fine.time.size == 201
    np.testing.assert_allclose(fine.force, np.interp(fine.time, t, v), rtol=0, atol=1e-12)
    if jitter:
        return  # the coarse run then holds the polyline through the ideal times
    # the polyline is integrated exactly either way: the samples of the fine run that fall
    # on the coarse grid are the coarse run's
    np.testing.assert_allclose(
        fine.displacement[::4],
        own.displacement,
        rtol=1e-9,
        atol=1e-12 * np.abs(own.displacement).max(),
    )


@pytest.mark.parametrize(
    "text, message",
    [
        ("time,force\n0,1\n1,2\n", "needs the columns time and value (missing value"),
        ("time,value\n0,1\n0.2,2\n0.1,3\n", "time must increase from row to row"),
        ("time,value\n0,1\n0.1,nan\n", "is not a finite number"),
        ("time,value\n0,1\n", "needs at least 2 data rows"),
        ("time,value\n0,1\n0.1,abc\n", "column 'value': not a number"),
    ],
)
def test_csv_errors_name_the_file_and_key(tmp_path, text, message):
    (tmp_path / "bad.csv").write_text(text)
    toml = """
        [system]
        kind = "sdof"
        mass = 1
        stiffness = 100
        [[analysis]]
        kind = "forcing"
        force = { file = "bad.csv" }
        """
    with pytest.raises(ModelError) as info:
        loads(toml, source=str(tmp_path / "m.toml"))
    (problem,) = info.value.problems
    assert problem.key == "[analysis.0].force.file"
    assert "bad.csv" in problem.message and message in problem.message


def test_binary_and_missing_files(tmp_path):
    (tmp_path / "image.csv").write_bytes(b"\x89PNG\r\n\x1a\n\0\0\0")
    for name, message in (("image.csv", "not a CSV file"), ("nowhere.csv", "no such file")):
        with pytest.raises(ModelError, match=message) as info:
            loads(
                f'[system]\nkind = "sdof"\nmass = 1\nstiffness = 1\n[[analysis]]\nkind = "forcing"\n'
                f'force = {{ file = "{name}" }}\n',
                source=str(tmp_path / "m.toml"),
            )
        assert info.value.problems[0].key == "[analysis.0].force.file"


@pytest.mark.parametrize(
    "force, key, message",
    [
        (
            {"pulse": "half_sin", "amplitude": 1, "duration": 1},
            "force.pulse",
            "did you mean 'half_sine'",
        ),
        ({"pulse": "rectangular", "duration": 1}, "force.amplitude", "is required"),
        (
            {"pulse": "rectangular", "amplitude": 1, "duration": "-1 s"},
            "force.duration",
            "must be positive",
        ),
        (
            {"pulse": "rectangular", "amplitude": "1 m", "duration": 1},
            "force.amplitude",
            "must be a force",
        ),
        (
            {"pulse": "rectangular", "amplitude": 1, "duration": 1, "start": 0},
            "force.start",
            "unknown key",
        ),
        ({"table": {"time": [0, 1]}, "file": "f.csv"}, "force", "needs exactly one of"),
        ({"table": {"time": [0, 1], "value": [1]}}, "force.table.value", "has 1 samples"),
        ({"table": {"time": [0, 1, 1], "value": [1, 2, 3]}}, "force.table.time", "must increase"),
        ({"table": {"time": [0, 1], "vale": [1, 2]}}, "force.table.vale", "did you mean 'value'"),
        (
            {"periodic": {"wave": "sine", "amplitude": 1, "period": 1}},
            "force.periodic.wave",
            "must be one of",
        ),
        ({"periodic": {"wave": "square", "amplitude": 1}}, "force.periodic.period", "is required"),
        (
            {
                "periodic": {
                    "wave": "square",
                    "amplitude": 1,
                    "period": 1,
                    "harmonics": 5,
                    "tolerance": 1e-3,
                }
            },
            "force.periodic.tolerance",
            "not both",
        ),
        (
            {"periodic": {"wave": "square", "amplitude": 1, "period": 1, "harmonics": 0}},
            "force.periodic.harmonics",
            "must be an integer",
        ),
        ("100 N", "force", "must be a table"),
    ],
)
def test_bad_force_tables_name_the_key(force, key, message):
    with pytest.raises(ModelError) as info:
        forced_response(SYSTEM, force=force)
    problem = info.value.problems[0]
    assert problem.key == key and message in problem.message


def test_too_many_steps_is_a_model_error():
    with pytest.raises(ModelError, match=r"duration: needs .* time steps"):
        forced_response(
            SYSTEM,
            force={"pulse": "rectangular", "amplitude": 1, "duration": 0.1},
            duration="1e6 s",
        )


# -- options: initial conditions, holds, methods, rotation ----------------------------------------


def test_initial_conditions_with_zero_force_are_free_vibration():
    r = forced_response(
        SYSTEM,
        force={"table": {"time": [0, 1], "value": [0, 0]}},
        initial_displacement="10 mm",
        initial_velocity="0.1 m/s",
        duration=1.0,
    )
    x, _ = free_response(M, SYSTEM.c, K, 0.01, 0.1, r.time)
    np.testing.assert_allclose(r.displacement, x, rtol=0, atol=1e-13)


def test_duhamel_and_zoh_options():
    force = {"pulse": "half_sine", "amplitude": 100, "duration": 0.2}
    exact = forced_response(SYSTEM, force=force)
    duhamel = forced_response(SYSTEM, force=force, method="duhamel")
    scale = abs(exact.peak_displacement)
    np.testing.assert_allclose(duhamel.displacement, exact.displacement, rtol=0, atol=1e-10 * scale)
    zoh = forced_response(SYSTEM, force=force, hold="zoh")
    assert (
        0
        < np.max(np.abs(zoh.displacement - exact.displacement))
        < 1e-2 * abs(exact.peak_displacement)
    )


def test_rotational_system_takes_torques():
    shaft = SDOF(
        coordinate="rotation", inertia="0.5 kg m^2", stiffness="200 N m/rad", damping_ratio=0.05
    )
    r = step_response(shaft, force_amplitude="10 N m")
    assert r.final_displacement == pytest.approx(0.05)
    units = {key: text for key, text, _ in r.summary()}
    assert units["final_displacement"].endswith("rad")
    with pytest.raises(ModelError, match="must be a torque"):
        forced_response(shaft, force={"pulse": "rectangular", "amplitude": "10 N", "duration": 1})


def test_results_plot_and_serialize():
    r = forced_response(SYSTEM, force={"pulse": "half_sine", "amplitude": 100, "duration": 0.2})
    for name, plot in r.figures().items():
        assert plot(None) is not None, name
    assert set(r.figures()) == {"response", "force"}
    doc = json.loads(json.dumps(r.to_dict()))
    assert doc["harmonics"] is None and len(doc["time"]) == r.time.size
    assert SYSTEM.step(force_amplitude=1).final_displacement == pytest.approx(1 / K)
    assert SYSTEM.impulse(impulse=1).peak_time is not None
    assert SYSTEM.forcing(force={"pulse": "ramp", "amplitude": 1, "duration": 1}).overshoot >= 0


# -- the shipped examples -------------------------------------------------------------------------


def test_step_and_impulse_example():
    # the comment of examples/step_and_impulse.toml: Rao sections 4.5.1 and 4.7
    step, impulse, pulse = (
        a.result for a in run(examples_dir() / "step_and_impulse.toml").analyses
    )
    assert step.final_displacement == pytest.approx(0.025, rel=REL)
    assert step.peak_time == pytest.approx(0.157871, rel=REL)
    assert step.overshoot == pytest.approx(0.729248, rel=REL)
    assert step.peak_displacement == pytest.approx(0.0432312, rel=REL)
    assert impulse.peak_time == pytest.approx(0.0739019, rel=REL)
    assert impulse.peak_displacement == pytest.approx(0.0215650, rel=REL)
    expected = step_formula(M, K, ZETA, 100, pulse.time) - step_formula(
        M, K, ZETA, 100, pulse.time - 0.1
    )
    np.testing.assert_allclose(pulse.displacement, expected, rtol=0, atol=1e-12)


def test_blast_load_example():
    # the comment of examples/blast_load.toml: a linearly decaying pulse, undamped, wn = 20 rad/s
    r = run(examples_dir() / "blast_load.toml").analyses[0].result
    f0, k, w, td = 1e5, 4e6, 20.0, 0.1
    x_end = f0 / k * (1 - math.cos(w * td) + math.sin(w * td) / (w * td) - 1)
    v_end = f0 / k * (w * math.sin(w * td) + math.cos(w * td) / td - 1 / td)
    assert x_end == pytest.approx(0.021770, rel=1e-4)
    assert abs(r.peak_displacement) == pytest.approx(math.hypot(x_end, v_end / w), rel=REL)
    assert abs(r.peak_displacement) == pytest.approx(0.022344, rel=1e-4)
    during = r.time <= td
    t = r.time[during]
    expected = f0 / k * (1 - np.cos(w * t) + np.sin(w * t) / (w * td) - t / td)
    np.testing.assert_allclose(r.displacement[during], expected, rtol=0, atol=1e-12)
