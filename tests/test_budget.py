"""Bounded work: memory and steps estimated from the settings and refused before they start.

Each estimate is checked against the memory the work really allocates (tracemalloc's peak,
which numpy reports to) or the steps the integrator really takes: it must bound them, and
not by more than a small factor, so that what fits is not refused.
"""

import io
import os
import subprocess
import sys
import tracemalloc
from pathlib import Path

import pytest

from aerovib import SDOF, ModelError, budget
from aerovib.continuous import Beam, Rod
from aerovib.continuous.analysis import modes, response
from aerovib.model.loader import loads
from aerovib.sdof import free_vibration
from aerovib.sdof.transient import forced_response

EXE = Path(sys.executable).with_name("aerovib")
BEAM = """
[system]
kind = "beam"
length = 1
youngs_modulus = 1
second_moment = 1
mass_per_length = 1
[[analysis]]
kind = "modes"
count = {count}
"""


@pytest.fixture(autouse=True)
def default_limit(monkeypatch):
    """Every test starts from the default limit and leaves the environment as it was."""
    monkeypatch.delenv(budget.ENVIRONMENT, raising=False)


def peak_bytes(work) -> int:
    tracemalloc.start()
    try:
        work()
        return tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()


# -- the limit -------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "text, size",
    [
        ("8GB", 8 * 10**9),
        ("8 gb", 8 * 10**9),
        ("512MiB", 512 * 2**20),
        ("1.5 G", 15 * 10**8),
        ("2e9", 2 * 10**9),
        (3_000_000, 3_000_000),
        ("1 TiB", 2**40),
    ],
)
def test_sizes_parse(text, size):
    assert budget.parse_bytes(text) == size


@pytest.mark.parametrize("text", ["2XB", "-1GB", "", "GB", "1e400", "0", True, "9" * 100])
def test_bad_sizes_name_the_option(text):
    with pytest.raises(ModelError, match=r"^--max-memory: must be a") as info:
        budget.parse_bytes(text)
    assert len(str(info.value)) < 120


def test_default_is_half_the_physical_memory():
    total = budget.physical_memory()
    meminfo = Path("/proc/meminfo")
    if meminfo.exists():  # MemTotal [kB] is the RAM less the kernel's own reserve
        kb = int(
            next(x for x in meminfo.read_text().splitlines() if x.startswith("MemTotal"))[9:-2]
        )
        assert 1024 * kb <= total <= 1.1 * 1024 * kb
    assert budget.max_memory() == total // 2


def test_set_and_restore_the_limit():
    with budget.memory_limit("2GB"):
        assert budget.max_memory() == 2 * 10**9
        assert os.environ[budget.ENVIRONMENT] == "2000000000"  # inherited by sweep workers
        with budget.memory_limit(None):
            assert budget.max_memory() == budget.physical_memory() // 2
        assert budget.max_memory() == 2 * 10**9
    assert budget.ENVIRONMENT not in os.environ
    budget.set_max_memory("1 MiB")
    assert budget.max_memory() == 2**20
    budget.set_max_memory(None)
    assert budget.ENVIRONMENT not in os.environ


def test_require_memory_and_steps_say_what_is_needed():
    with budget.memory_limit("1GB"):
        budget.require_memory(10**9, "fits")
        with pytest.raises(ModelError) as info:
            budget.require_memory(6.1e9, "1,000 modes", "count")
    assert str(info.value) == (
        "count: 1,000 modes would need about 6.1 GB of memory, more than the limit of 1 GB "
        "(raise it with --max-memory, or AEROVIB_MAX_MEMORY)"
    )
    budget.require_steps(100, "ok", 100)
    with pytest.raises(ModelError, match=r"^max_steps: it takes about 101 steps, more than"):
        budget.require_steps(101, "it", 100)


# -- continuous members ------------------------------------------------------------------


def test_reported_beam_mode_counts_are_refused_in_check():
    # reported: count = 5000 killed at 24 GB, count = 100000 accepted by check
    for count, need in ((5000, "168 GB"), (100_000, "67.2 TB")):
        with budget.memory_limit("16GB"), pytest.raises(ModelError) as info:
            loads(BEAM.format(count=count), source="beam.toml")
        message = str(info.value)
        assert message.startswith(f"beam.toml: [analysis.0].count: {count:,} modes sampled at")
        assert f"about {need} of memory, more than the limit of 16 GB" in message
        assert len(message.splitlines()) == 1
    with budget.memory_limit("16GB"):  # count = 1000 took 6 GB: it fits in 16
        loads(BEAM.format(count=1000), source="beam.toml")
    with budget.memory_limit("4GB"), pytest.raises(ModelError, match=r"about 6\.75 GB"):
        loads(BEAM.format(count=1000), source="beam.toml")


@pytest.mark.parametrize(
    "member, settings",
    [
        (Beam(length=1, youngs_modulus=1, second_moment=1, mass_per_length=1), {"count": 150}),
        (Beam(length=1, youngs_modulus=1, second_moment=1, mass_per_length=1), {"points": 20001}),
        (
            Beam(length=1, youngs_modulus=1, second_moment=1, mass_per_length=1),
            {"count": 30, "method": "fem"},
        ),
        (Rod(length=1, youngs_modulus=1, area=1, density=1), {"count": 300, "points": 2001}),
    ],
)
def test_member_estimate_bounds_the_memory_used(member, settings):
    full = modes.validate(settings, member)
    used = peak_bytes(lambda: modes.function(member, **full))
    needed = {}

    def spy(nbytes, what, key=""):
        needed["bytes"] = nbytes

    original = budget.require_memory
    import aerovib.continuous.analysis as analysis

    analysis.require_memory = spy
    try:
        modes.problems(member, full)
    finally:
        analysis.require_memory = original
    assert used <= needed["bytes"] <= 30 * used + 2e6


def test_member_response_sweep_is_refused():
    beam = Beam(length=1, youngs_modulus=1, second_moment=1, mass_per_length=1)
    settings = {"force": 1, "frequency_max": 100, "points": 100_000, "modes": 20_000}
    with budget.memory_limit("8GB"), pytest.raises(ModelError, match=r"^points: 20,000 modes"):
        response(beam, samples=10_001, **settings)


# -- mdof chains -----------------------------------------------------------------------------


def test_reported_chain_is_refused_without_a_memory_error():
    text = '[system]\nkind = "mdof"\nchain = { count = 1e11, mass = 1, stiffness = 1 }\n'
    with pytest.raises(ModelError) as info:
        loads(text, source="chain.toml")
    assert str(info.value).startswith(
        "chain.toml: [system].chain.count: a chain of 100,000,000,000 masses would need about "
        "25 TB of memory"
    )


def test_chain_estimate_bounds_the_memory_used():
    from aerovib.mdof import MDOF

    n = 200_000
    used = peak_bytes(lambda: MDOF(chain={"count": n, "mass": 1, "stiffness": 1, "damping": 1}))
    assert used <= 250 * n <= 2 * used


# -- sdof ------------------------------------------------------------------------------------


def test_sdof_samples_and_steps_are_bounded():
    s = SDOF(mass=1, stiffness=100, damping_ratio=0.05)
    with budget.memory_limit("10MB"):
        with pytest.raises(ModelError, match=r"^points: 1,000,000 samples would need about"):
            free_vibration(s, initial_displacement=1, points=1_000_000)
        with pytest.raises(ModelError, match=r"^duration: 10,000,000 time steps would need"):
            forced_response(
                s,
                force={"pulse": "rectangular", "amplitude": 1, "duration": 0.5},
                duration=1e5,
                time_step=0.01,
            )
    used = peak_bytes(lambda: free_vibration(s, initial_displacement=1, points=200_000))
    from aerovib.sdof.free import FREE_BYTES_PER_POINT

    assert used <= FREE_BYTES_PER_POINT * 200_000 <= 3 * used


# -- long simulations ------------------------------------------------------------------------


def pendulum():
    from aerovib.symbolic.lagrange import LagrangeSystem

    return LagrangeSystem(
        coordinates=["theta"],
        parameters={"g": 9.81, "L": 1.0},
        kinetic_energy="L^2*theta_dot^2/2",
        potential_energy="-g*L*cos(theta)",
    )


def test_reported_long_simulation_is_refused_before_it_starts():
    from aerovib.symbolic.lagrange import simulate

    text = """
[system]
kind = "lagrange"
coordinates = ["theta"]
parameters = { g = 9.81, L = 1.0 }
kinetic_energy = "L^2*theta_dot^2/2"
potential_energy = "-g*L*cos(theta)"
[[analysis]]
kind = "simulate"
initial = { theta = "10 deg" }
duration = "1e6 s"
"""
    with pytest.raises(ModelError) as info:
        loads(text, source="pendulum.toml")  # aerovib check
    assert str(info.value).startswith(
        "pendulum.toml: [analysis.0].max_steps: DOP853 over 1e+06 s at rtol = 1e-10 takes about"
    )
    assert "more than max_steps = 100,000" in str(info.value)
    loads(text + "max_steps = 20_000_000\n", source="pendulum.toml")  # the user may raise it
    with pytest.raises(ModelError, match=r"^max_steps: "):
        simulate(pendulum(), initial={"theta": 0.1}, duration=1e6)


def test_step_estimate_bounds_the_steps_taken():
    # DOP853 takes 12 evaluations a step (Hairer, Norsett & Wanner, Solving ODEs I, sec. II.10)
    from aerovib.symbolic.lagrange import simulate
    from aerovib.symbolic.simulation import _estimated_steps

    p = pendulum()
    for rtol in (1e-6, 1e-10):
        r = simulate(p, initial={"theta": 0.1}, duration=20.0, rtol=rtol, linearized=False)
        taken = r.function_evaluations / 12
        estimate = _estimated_steps(p, 20.0, "DOP853", rtol)
        assert taken <= estimate <= 3 * taken


def test_a_motion_faster_than_its_linearization_stops_at_max_steps():
    # V = k x^4 has no linear stiffness (no linearized frequency, no estimate): the steps are
    # counted as they are taken, and the integration stops at max_steps
    from aerovib.symbolic.lagrange import LagrangeSystem, simulate

    stiff = LagrangeSystem(
        coordinates=["x"],
        parameters={"k": 1e12},
        kinetic_energy="x_dot^2/2",
        potential_energy="k*x^4",
    )
    with pytest.raises(ModelError) as info:
        simulate(stiff, initial={"x": 1.0}, duration=10.0, max_steps=300)
    message = str(info.value)
    assert message.startswith("max_steps: the integration passed max_steps = 300 steps at t = ")
    assert "'Radau' or 'BDF'" in message


# -- progress --------------------------------------------------------------------------------


def test_no_progress_output_in_tests(capfd):
    with budget.progress(10.0, "simulate") as report:
        for t in range(11):
            report(t)
    out, err = capfd.readouterr()
    assert out == "" and err == ""


def test_progress_off_reaches_worker_processes(monkeypatch):
    monkeypatch.delenv(budget.PROGRESS_ENVIRONMENT, raising=False)
    monkeypatch.setattr(budget, "_progress", {"enabled": True, "console": None})
    budget.set_progress(False)  # aerovib sweep, --json
    assert os.environ[budget.PROGRESS_ENVIRONMENT] == "0"
    budget.set_progress(True)
    assert budget.PROGRESS_ENVIRONMENT not in os.environ


def test_progress_bar_on_a_terminal(monkeypatch):
    from rich.console import Console

    monkeypatch.setattr(budget, "PROGRESS_AFTER", 0.0)
    buffer = io.StringIO()
    console = Console(file=buffer, force_terminal=True, width=80)
    bar = budget._Progress(10.0, "simulate [x]", console)
    for t in range(11):
        bar(t)
    bar.close()
    assert "simulate [x]" in buffer.getvalue()
    quiet = budget._Progress(10.0, "simulate", None)  # no terminal: nothing, no error
    quiet(5.0)
    quiet.close()


# -- the command line ------------------------------------------------------------------------


def aerovib(*args: str, cwd: Path) -> subprocess.CompletedProcess:
    env = {k: v for k, v in os.environ.items() if k != budget.ENVIRONMENT}
    return subprocess.run(
        [str(EXE), *args], cwd=cwd, capture_output=True, text=True, env=env, timeout=120
    )


def test_max_memory_option(tmp_path):
    path = tmp_path / "beam.toml"
    path.write_text(BEAM.format(count=1000))
    r = aerovib("check", str(path), "--max-memory", "1GB", cwd=tmp_path)
    assert r.returncode == 2 and r.stdout == ""
    assert r.stderr.strip().endswith(
        "more than the limit of 1 GB (raise it with --max-memory, or AEROVIB_MAX_MEMORY)"
    )
    assert len(r.stderr.strip().splitlines()) == 1 and "Traceback" not in r.stderr
    r = aerovib("run", str(path), "--max-memory", "1GB", "--json", cwd=tmp_path)
    assert r.returncode == 2 and "[analysis.0].count: 1,000 modes" in r.stderr
    assert not (tmp_path / "out").exists()
    r = aerovib("check", str(path), "--max-memory", "lots", cwd=tmp_path)
    assert r.returncode == 2
    assert r.stderr.startswith("--max-memory: must be a memory size like '8GB'")


def test_sweep_grid_memory_is_estimated_in_check():
    text = """
[system]
kind = "sdof"
mass = 1
stiffness = 100
[sweep]
outputs = ["system.natural_frequency_rad_s"]
[[sweep.parameter]]
path = "system.mass"
start = 1
stop = 2
num = 1000
[[sweep.parameter]]
path = "system.stiffness"
start = 100
stop = 200
num = 1000
"""
    loads(text, source="grid.toml")  # 1e6 points of 72 bytes: 72 MB
    with budget.memory_limit("10MB"), pytest.raises(ModelError) as info:
        loads(text, source="grid.toml")
    assert str(info.value).startswith(
        "grid.toml: [sweep]: a sweep of 1,000,000 points would need about 72 MB of memory"
    )
    from aerovib.sweeps import spec_of

    spec = spec_of(loads(text, source="grid.toml"))
    assert 64 * spec.size <= peak_bytes(lambda: spec.points) <= 72 * spec.size


def test_an_explicit_mesh_is_estimated_before_it_is_built():
    # elements = 5,000,000 (the largest the key takes) would need about 20 GB: refused in
    # check under a 16 GB limit, in one line naming elements
    model = BEAM.format(count=5).replace('kind = "modes"', 'kind = "modes"\nelements = 5_000_000')
    with budget.memory_limit("16GB"), pytest.raises(ModelError) as info:
        loads(model, source="beam.toml")
    message = str(info.value)
    assert message.startswith("beam.toml: [analysis.0].elements: a mesh of 5,000,000 elements")
    assert "about 20 GB of memory" in message and len(message.splitlines()) == 1
