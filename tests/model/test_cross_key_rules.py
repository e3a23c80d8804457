"""Rules across keys (``@analysis(check=...)``): found by ``aerovib check``, not only at run.

Every rule that ties an analysis's settings together, or to its system, is broken once here
in a model file. ``aerovib check`` (its entry point, in-process) must exit 2 with the one
line ``FILE: [analysis.0].KEY: RULE``, and the Python call of the analysis must raise the
same ModelError (``KEY: RULE``), word for word what the analysis body used to raise at run
time. The rules are the analyses' own (their docstrings and modules name the sources); this
file checks where they are applied, not the physics.
"""

from __future__ import annotations

import sys
import tomllib
from pathlib import Path

import pytest

import aerovib
from aerovib import ModelError, loads
from aerovib.errors import Problem
from aerovib.model.registry import ANALYSES
from aerovib.schema import Analysis, analysis

SDOF = "kind = 'sdof'\nmass = 1\nstiffness = 100\ndamping_ratio = 0.1"
ROTOR = "kind = 'sdof'\ncoordinate = 'rotation'\ninertia = 1\nstiffness = 100\ndamping_ratio = 0.1"
RUBBING = "kind = 'sdof'\nmass = 1\nstiffness = 100\nfriction_force = 1"
SOFT = "kind = 'sdof'\nmass = 1\nstiffness = -100"
UNSTABLE = "kind = 'sdof'\nmass = 1\nstiffness = 100\ndamping = -1"
MOTION = "kind = 'harmonic_motion'\ncos_amplitude = 1\nfrequency = 20"
MDOF = "kind = 'mdof'\nmasses = [1, 1]\nstiffness_matrix = [[2, -1], [-1, 1]]"
CHAIN = "kind = 'mdof'\nchain = { count = 20001, mass = 1, stiffness = 1, ends = 'fixed-free' }"
GENERAL = MDOF + "\ndamping_matrix = [[1, 0], [0, 0]]"  # C M^-1 K != K M^-1 C
MODAL_CHAIN = (
    "kind = 'mdof'\nchain = { count = 3, mass = 1, stiffness = 1 }\ndamping = { modal = [0.01] }"
)
LONG = "kind = 'mdof'\nchain = { count = 2001, mass = 1, stiffness = 1 }"
LONG_GENERAL = LONG + "\ndampers = [{ between = [0, 'ground'], damping = 1 }]"
BEAM = "kind = 'beam'\nlength = 1\nyoungs_modulus = 1\nsecond_moment = 1\nmass_per_length = 1"
STEPPED = BEAM + "\npoint_masses = [{ position = 0.5, mass = 1 }]"
THICK = (
    "kind = 'beam'\nlength = 1\nyoungs_modulus = 210e9\nshear_modulus = 80e9\n"
    "shear_coefficient = 0.8333\nsecond_moment = 8.3e-6\narea = 0.01\ndensity = 7850\n"
    "theory = 'timoshenko'"
)
ROD = "kind = 'rod'\nlength = 1\nyoungs_modulus = 1\ndensity = 1\narea = 1"
SHAFT = "kind = 'shaft'\nlength = 1\nshear_modulus = 1\npolar_moment = 1\ndensity = 1"
PENDULUM = (
    "kind = 'lagrange'\ncoordinates = ['theta']\nparameters = { g = 9.81, L = 1 }\n"
    "kinetic_energy = 'L^2*theta_dot^2/2'\npotential_energy = '-g*L*cos(theta)'"
)
PARTICLE = (
    "kind = 'lagrange'\ncoordinates = ['x']\nparameters = { m = 1 }\n"
    "kinetic_energy = 'm*x_dot^2/2'\npotential_energy = '0'"
)
SECTION = (
    "kind = 'typical_section'\nsemichord = 1\na = -0.2\nx_theta = 0.1\nmu = 20\nr2 = 0.24\n"
    "sigma = 0.4\nomega_theta = 1"
)
DAMPED_SECTION = SECTION + "\npitch_damping_ratio = 0.01"
FLAPPED = SECTION + "\nflap_hinge = 0.6"
FLEXIBLE_FLAP = FLAPPED + "\nflap_stiffness = 100"

NEGATIVE_DAMPING = (
    "needs a system with non-negative damping: with negative damping there is no steady "
    "state (got c = -1)"
)
PERIODIC = "is not used with a periodic force: the response is its steady state (give the "
PERIODIC += "force as a table for the start-up)"
NO_CONTROL = "needs a control surface (flap_hinge, or aileron_start ...)"
THEORY = "uses Euler-Bernoulli beam theory (the beam has theory = 'timoshenko')"
SIZE = (
    "20001 DOFs x 3000 points is more than 50,000,000 numbers: choose fewer DOFs "
    "(output = [...]) or fewer points"
)
COUPLED = (
    "general damping couples the modes in a dense state space of twice their number: at most "
    "2000 modes (this would take 2001); give modes = ... (the static correction covers the rest)"
)
GENERAL_MODAL = (
    "modal superposition needs proportional damping; this system's damping is general "
    "(non-proportional): "
)

# (id, [system], [[analysis]] body after its kind, key, rule)
CASES = [
    # sdof, harmonic and frequency_sweep: the forcing (Rao section 3.3-3.7)
    ("no forcing", SDOF, "kind = 'harmonic'\nfrequency = 5", "force_amplitude",
     "is required: give one of force_amplitude, base_amplitude or unbalance"),
    ("two forcings", SDOF, "kind = 'harmonic'\nfrequency = 5\nforce_amplitude = 1\n"
     "base_amplitude = 0.01", "base_amplitude",
     "give one forcing only (force_amplitude and base_amplitude are both given)"),
    ("unbalance of a rotor", ROTOR, "kind = 'harmonic'\nfrequency = 5\nunbalance = 0.01",
     "unbalance", "needs coordinate = 'translation'"),
    ("base motion with friction", RUBBING, "kind = 'harmonic'\nfrequency = 5\n"
     "base_amplitude = 0.01", "base_amplitude",
     "is not supported with Coulomb friction: give force_amplitude or unbalance"),
    ("initial conditions with friction", RUBBING, "kind = 'harmonic'\nfrequency = 5\n"
     "force_amplitude = 10\ninitial_displacement = 0.01", "initial_displacement",
     "is not used with Coulomb friction: the result is the steady state alone"),
    ("steady state of a negative stiffness", SOFT, "kind = 'harmonic'\nfrequency = 5\n"
     "force_amplitude = 1", "", "needs a system with a positive stiffness (got k = -100)"),
    ("steady state of negative damping", UNSTABLE, "kind = 'frequency_sweep'\n"
     "force_amplitude = 1", "", NEGATIVE_DAMPING),
    ("sweep range", SDOF, "kind = 'frequency_sweep'\nforce_amplitude = 1\n"
     "frequency_min = 10\nfrequency_max = 5", "frequency_max",
     "must be greater than frequency_min (10 rad/s) (got 5 rad/s)"),
    ("log sweep from 0", SDOF, "kind = 'frequency_sweep'\nforce_amplitude = 1\n"
     "spacing = 'log'\nfrequency_min = 0", "frequency_min",
     "must be positive with spacing = 'log' (got 0 rad/s)"),
    # sdof, transient and shock
    ("step on a negative stiffness", SOFT, "kind = 'step'\nforce_amplitude = 1",
     "stiffness", "must be positive for a step response (x -> F0/k)"),
    ("start-up of a periodic force", SDOF, "kind = 'forcing'\n"
     "force = { periodic = { wave = 'square', amplitude = 1, period = 1 } }\n"
     "initial_velocity = 0.1", "initial_velocity", PERIODIC),
    ("shock of neither kind", SDOF, "kind = 'shock_spectrum'", "base_acceleration",
     "give base_acceleration or force (exactly one)"),
    ("shock without a damping ratio", UNSTABLE, "kind = 'shock_spectrum'\n"
     "force = { pulse = 'half_sine', amplitude = 1, duration = 0.1 }", "damping_ratio",
     "is required: the system has no damping ratio >= 0"),
    ("shock frequency range", SDOF, "kind = 'shock_spectrum'\n"
     "force = { pulse = 'half_sine', amplitude = 1, duration = 0.1 }\n"
     "frequency_min = 10\nfrequency_max = 5", "frequency_max",
     "must be above frequency_min (got 5 rad/s)"),
    # sdof, instruments and identification (Rao section 10.3, 2.6)
    ("instrument of a negative stiffness", SOFT, "kind = 'instrument'\n"
     "type = 'seismometer'\nmax_error = 0.01", "",
     "needs a system with a positive stiffness (got -100)"),
    ("recorded amplitude without its frequency", SDOF, "kind = 'instrument'\n"
     "type = 'seismometer'\nmax_error = 0.01\nrecorded_amplitude = 0.001",
     "recorded_amplitude", "needs the frequency it was recorded at"),
    ("seismometer design without its frequency", SDOF, "kind = 'instrument_design'\n"
     "type = 'seismometer'\nmax_error = 0.01", "frequency_min",
     "is required for a seismometer"),
    ("accelerometer design from below", SDOF, "kind = 'instrument_design'\n"
     "type = 'accelerometer'\nmax_error = 0.01\nfrequency_max = 100\nfrequency_min = 1",
     "frequency_min", "is not used for a accelerometer: it is usable from 0"),
    ("cycles of a receptance", SDOF, "kind = 'identify'\ntype = 'frf'\ndata = '{data}'\n"
     "cycles = 3", "cycles", "is used with type = 'decay' only"),
    # harmonic motion (Rao section 1.10.5)
    ("beats of one frequency", MOTION, "kind = 'beats'\nfrequency = '20 rad/s'", "frequency",
     "must differ from the system's frequency (20 rad/s) for beats (got 20 rad/s); for "
     "equal frequencies use the harmonic sum"),
    # mdof
    ("more modes than DOFs", MDOF, "kind = 'modes'\ncount = 3", "count",
     "must be between 1 and 2 (got 3)"),
    ("absorber sized twice", MDOF, "kind = 'absorber'\nmass_ratio = 0.1\n"
     "absorber_mass = 0.1", "absorber_mass",
     "give one of mass_ratio, absorber_mass or absorber_amplitude"),
    ("absorber on no DOF", MDOF, "kind = 'absorber'\nmass_ratio = 0.1\ndof = 5", "dof",
     "DOF 5 is out of range: the system has 2 DOFs (0 to 1)"),
    ("amplitude limit without a force", MDOF, "kind = 'absorber'\nmass_ratio = 0.1\n"
     "amplitude_limit = 0.01", "amplitude_limit", "needs force_amplitude"),
    ("damped absorber from its amplitude", MDOF, "kind = 'absorber'\n"
     "absorber_amplitude = 0.01\nforce_amplitude = 10\ndamped = true", "absorber_amplitude",
     "is for the undamped absorber"),
    # mdof free, harmonic, frf and time_response (Rao sections 6.12-6.14; Ewins 2.3-2.4)
    ("free initial displacements", MDOF, "kind = 'free'\ninitial_displacement = [1, 2, 3]",
     "initial_displacement", "must have one value per DOF (2), got 3"),
    ("free initial velocities", MDOF, "kind = 'free'\ninitial_velocity = [1]",
     "initial_velocity", "must have one value per DOF (2), got 1"),
    ("free output of no DOF", MDOF, "kind = 'free'\ninitial_displacement = [1, 0]\n"
     "output = [0, 2]", "output", "DOF 2 is out of range: the system has 2 DOFs (0 to 1)"),
    ("free too many numbers", CHAIN, "kind = 'free'\nduration = 1\npoints = 3000", "output",
     SIZE),
    ("free coupled modes", LONG_GENERAL, "kind = 'free'\nduration = 1\nmodes = 2001",
     "modes", COUPLED),
    ("harmonic forces", MDOF, "kind = 'harmonic'\nforce = [1]\nfrequency = 1", "force",
     "must have one value per DOF (2), got 1"),
    ("frf input of no DOF", MDOF, "kind = 'frf'\ninput = 2", "input",
     "DOF 2 is out of range: the system has 2 DOFs (0 to 1)"),
    ("frf output of no DOF", MDOF, "kind = 'frf'\noutput = [0, 5]", "output",
     "DOF 5 is out of range: the system has 2 DOFs (0 to 1)"),
    ("frf range", MDOF, "kind = 'frf'\nfrequency_min = 10\nfrequency_max = 5",
     "frequency_min", "must not exceed frequency_max"),
    ("frf log sweep from 0", MDOF, "kind = 'frf'\nspacing = 'log'\nfrequency_min = 0",
     "frequency_min", "must be positive with spacing = 'log'"),
    ("frf too many numbers", CHAIN, "kind = 'frf'\noutput = 'all'\nfrequency_max = 1\n"
     "points = 3000", "output", SIZE),
    ("frf direct with modal damping", MODAL_CHAIN, "kind = 'frf'\nmethod = 'direct'",
     "method", "direct needs a damping matrix; the modal damping of a sparse model is known "
     "through its modes: use method = 'modal'"),
    ("frf modal with general damping", GENERAL, "kind = 'frf'\nmethod = 'modal'\n"
     "frequency_max = 3", "method", GENERAL_MODAL + "use method = 'direct'"),
    ("time response force on no DOF", MDOF, "kind = 'time_response'\n"
     "force = [{ dof = 2, time = [0, 1], value = [1, 1] }]", "force[0].dof",
     "DOF 2 is out of range: the system has 2 DOFs (0 to 1)"),
    ("time response modal with general damping", GENERAL, "kind = 'time_response'\n"
     "method = 'modal'", "method", GENERAL_MODAL + "use method = 'state_space' (or 'auto')"),
    ("time response initial displacements", MDOF, "kind = 'time_response'\n"
     "initial_displacement = [1]", "initial_displacement",
     "must have one value per DOF (2), got 1"),
    ("time response initial velocities", MDOF, "kind = 'time_response'\n"
     "initial_velocity = [1, 2, 3]", "initial_velocity", "must have one value per DOF (2), got 3"),
    ("time response output of no DOF", MDOF, "kind = 'time_response'\noutput = 3", "output",
     "DOF 3 is out of range: the system has 2 DOFs (0 to 1)"),
    ("time response too many numbers", CHAIN, "kind = 'time_response'\nduration = 1\n"
     "points = 3000", "output", SIZE),
    ("time response coupled modes", LONG, "kind = 'time_response'\nmethod = 'state_space'\n"
     "duration = 1\nmodes = 2001", "modes", COUPLED),
    # approximate methods on an mdof system (Rao sections 7.2-7.5)
    ("rayleigh shape by name", MDOF, "kind = 'rayleigh'\nshape = 'linear'", "shape",
     "an mdof system takes 'static' or a list of 2 DOF values (got 'linear')"),
    ("rayleigh shape size", MDOF, "kind = 'rayleigh'\nshape = [1, 2, 3]", "shape",
     "must have 2 values, one per DOF (got 3)"),
    ("rayleigh shape zero", MDOF, "kind = 'rayleigh'\nshape = [0, 0]", "shape",
     "must be finite and not all zero"),
    ("ritz polynomials of an mdof", MDOF, "kind = 'rayleigh_ritz'\nfamily = 'polynomial'",
     "family", "'polynomial' is for members; an mdof uses krylov"),
    ("ritz vectors and a family", MDOF, "kind = 'rayleigh_ritz'\nfamily = 'krylov'\n"
     "vectors = [[1, 2]]", "vectors", "give vectors or family, not both"),
    ("ritz terms", MDOF, "kind = 'rayleigh_ritz'\nterms = 3", "terms",
     "must be at most the 2 DOFs (got 3)"),
    ("ritz vector size", MDOF, "kind = 'rayleigh_ritz'\nvectors = [[1, 2, 3]]", "vectors",
     "each vector must have 2 values (one per DOF)"),
    ("ritz without vectors", MDOF, "kind = 'rayleigh_ritz'\nvectors = []", "vectors",
     "must hold at least one vector"),
    ("ritz count", MDOF, "kind = 'rayleigh_ritz'\nterms = 2\ncount = 3", "count",
     "must be at most the 2 terms (got 3)"),
    ("iteration modes", MDOF, "kind = 'matrix_iteration'\nmodes = 3", "modes",
     "must be at most the 2 DOFs (got 3)"),
    ("iteration start size", MDOF, "kind = 'matrix_iteration'\nstart = [1, 2, 3]", "start",
     "must have 2 values, one per DOF (got 3)"),
    ("iteration start zero", MDOF, "kind = 'matrix_iteration'\nstart = [0, 0]", "start",
     "must be finite and not all zero"),
    ("dunkerley of a big model", CHAIN, "kind = 'dunkerley'", "kind",
     "dunkerley needs the diagonal of K^-1 M: at most 20,000 DOFs (got 20,001; use "
     "matrix_iteration or modes)"),
    # approximate methods on members (Rao sections 8.7, 8.8)
    ("rayleigh list of a member", BEAM, "kind = 'rayleigh'\nshape = [1, 2]", "shape",
     "a list of values is for mdof systems; give a member 'static' or an expression in x, "
     "like 'x^2*(3*L - x)'"),
    ("rayleigh shape off the supports", BEAM, "kind = 'rayleigh'\nshape = 'x'", "shape",
     "must satisfy the geometric boundary conditions w(0) = 0, w'(0) = 0 (got w'(0) = 1)"),
    ("rayleigh shape that does not parse", BEAM, "kind = 'rayleigh'\nshape = 'x^2*(3*L - x'",
     "shape", None),
    ("rayleigh of a timoshenko beam", THICK, "kind = 'rayleigh'", "kind", "rayleigh " + THEORY),
    ("dunkerley of a timoshenko beam", THICK, "kind = 'dunkerley'", "kind",
     "dunkerley " + THEORY),
    ("comparison on a timoshenko beam", THICK, "kind = 'compare_methods'", "kind",
     "compare_methods " + THEORY),
    ("ritz krylov of a member", BEAM, "kind = 'rayleigh_ritz'\nfamily = 'krylov'", "family",
     "krylov is for mdof systems"),
    ("ritz vectors of a member", BEAM, "kind = 'rayleigh_ritz'\nvectors = [[1, 2]]",
     "vectors", "are for mdof systems (a member takes family)"),
    ("iteration start of a member", BEAM, "kind = 'matrix_iteration'\nstart = [1, 2]",
     "start", "is for mdof systems (a member starts from ones)"),
    # strings, rods, shafts and beams
    ("analytic modes on a mesh", BEAM, "kind = 'modes'\nmethod = 'analytic'\nelements = 10",
     "elements", "is used only with method = 'fem'"),
    ("analytic modes without a closed form", STEPPED, "kind = 'modes'\nmethod = 'analytic'",
     "method", "'analytic': a stepped beam or point masses or springs have no closed form; "
     "use method = 'fem'"),
    ("analytic response without a closed form", STEPPED, "kind = 'response'\n"
     "method = 'analytic'\nforce = 1\nfrequency = 1", "method",
     "'analytic': a stepped beam or point masses or springs have no closed form; "
     "use method = 'fem'"),
    ("torque on a beam", BEAM, "kind = 'response'\nforce = 1\ntorque = 1\nfrequency = 1",
     "torque", "is for shafts; a beam takes force"),
    ("force on a shaft", SHAFT, "kind = 'response'\nforce = 1\ntorque = 1\nfrequency = 1",
     "force", "is not used by a shaft (give torque)"),
    ("moment on a rod", ROD, "kind = 'response'\nforce = 1\nmoment = 1\nfrequency = 1",
     "moment", "is for beams; a rod takes force"),
    ("no load", BEAM, "kind = 'response'\nfrequency = 1", "force", "give a nonzero load"),
    ("one frequency and a range", BEAM, "kind = 'response'\nforce = 1\nfrequency = 1\n"
     "frequency_max = 2", "frequency", "give frequency or frequency_min/max, not both"),
    ("no frequency", BEAM, "kind = 'response'\nforce = 1", "frequency",
     "is required (or frequency_min and frequency_max)"),
    ("response range", BEAM, "kind = 'response'\nforce = 1\nfrequency_min = 5\n"
     "frequency_max = 2", "frequency_max", "must exceed frequency_min"),
    ("load off the member", BEAM, "kind = 'response'\nforce = 1\nfrequency = 1\n"
     "position = 2", "position", "must lie on the member, 0 to 1 m (got 2)"),
    # Lagrange's equations
    ("initial value of no coordinate", PENDULUM, "kind = 'simulate'\ninitial = { phi = 1 }",
     "initial.phi", "'phi' is not a coordinate or velocity"),
    ("simulation without a time scale", PARTICLE, "kind = 'simulate'", "duration",
     "is required (the system has no natural frequency to use)"),
    ("more modes than coordinates", PENDULUM, "kind = 'modes'\ncount = 2", "count",
     "must be between 1 and 1 (got 2)"),
    # typical section (Hodges & Pierce chapters 3 and 5)
    ("p method with Theodorsen", SECTION, "kind = 'flutter'\nmethod = 'p'", "method",
     "'p' needs aerodynamics = 'steady' or 'quasi_steady' (use 'pk')"),
    ("k method with steady forces", SECTION, "kind = 'flutter'\nmethod = 'k'\n"
     "aerodynamics = 'steady'", "method",
     "'k' needs forces that depend on k ('quasi_steady', 'unsteady')"),
    ("k method with structural damping", DAMPED_SECTION, "kind = 'flutter'\nmethod = 'k'",
     "method", "'k' takes no structural damping ratios (use 'pk')"),
    ("flutter speed range", SECTION, "kind = 'flutter'\nspeed_min = '10 m/s'\n"
     "speed_max = '5 m/s'", "speed_max", "must exceed speed_min (10 m/s)"),
    ("flutter speed range by default", SECTION, "kind = 'flutter'\nspeed_min = '100 m/s'",
     "speed_max", "must exceed speed_min (100 m/s)"),
    ("flexible flap without inertia", FLEXIBLE_FLAP, "kind = 'flutter'", "flap_inertia",
     "is required for flutter with a flexible flap (flap_stiffness)"),
    ("reversal without a flap", SECTION, "kind = 'reversal'", "flap_hinge",
     "is required for the reversal analysis"),
    ("buffet frequencies", SECTION, "kind = 'buffet'\nspeed = 1\nfrequencies = [2, 1]\n"
     "psd = [1, 1]", "frequencies", "must be at least two increasing values >= 0"),
    ("buffet table size", SECTION, "kind = 'buffet'\nspeed = 1\nfrequencies = [1, 2]\n"
     "psd = [1]", "psd", "must have one value per frequency (2)"),
    ("buffet negative psd", SECTION, "kind = 'buffet'\nspeed = 1\nfrequencies = [1, 2]\n"
     "psd = [1, -1]", "psd", "must be finite values >= 0"),
    ("servo gains without a flap", SECTION, "kind = 'servo'\ngains = { pitch = 1 }", "gains",
     NO_CONTROL),
    ("servo on a flexible flap", FLEXIBLE_FLAP, "kind = 'servo'", "flap_stiffness",
     "must be absent: the flap is driven by the actuator"),
    ("servo speed range", FLAPPED, "kind = 'servo'\nspeed_min = '100 m/s'\n"
     "speed_max = '50 m/s'", "speed_max", "must exceed speed_min (100 m/s)"),
    ("simulation gains without a flap", SECTION, "kind = 'simulate'\nspeed = 1\n"
     "duration = 1\ngains = { pitch = 1 }", "gains", NO_CONTROL),
    ("simulation on a flexible flap", FLEXIBLE_FLAP, "kind = 'simulate'\nspeed = 1\n"
     "duration = 1", "flap_stiffness", "must be absent: the flap is driven by the actuator"),
]  # fmt: skip


def _frf_csv(folder: Path) -> Path:
    """A receptance of m = 1 kg, k = 100 N/m, zeta = 0.1, for the identify analysis."""
    lines = ["frequency_rad_s,magnitude"]
    for i in range(1, 200):
        w = 0.1 * i
        lines.append(f"{w},{1 / abs(100 - w * w + 2j * w)}")
    path = folder / "frf.csv"
    path.write_text("\n".join(lines) + "\n")
    return path


def _model(case: tuple, folder: Path) -> tuple[Path, str, str]:
    _, system, body, _, _ = case
    body = body.replace("{data}", _frf_csv(folder).as_posix())
    path = folder / "model.toml"
    path.write_text(f"[system]\n{system}\n\n[[analysis]]\n{body}\n")
    return path, system, body


def _check(path: Path, monkeypatch, capsys) -> tuple[int, str]:
    """``aerovib check PATH`` through the command's entry point (cli.main)."""
    from aerovib import cli

    monkeypatch.setattr(sys, "argv", ["aerovib", "check", str(path)])
    with pytest.raises(SystemExit) as info:
        cli.main()
    return info.value.code, capsys.readouterr().err


def _python_error(system_text: str, body: str) -> ModelError:
    system = loads(f"[system]\n{system_text}\n").system
    settings = tomllib.loads(body)
    kind = settings.pop("kind")
    function = ANALYSES[tomllib.loads(system_text)["kind"]][kind]
    with pytest.raises(ModelError) as info:
        function(system, **settings)
    return info.value


def _line(key: str, rule: str) -> str:
    return str(Problem(key, rule))


@pytest.mark.parametrize("case", CASES, ids=[c[0] for c in CASES])
def test_check_names_file_key_and_rule_and_python_raises_the_same(
    case, tmp_path, monkeypatch, capsys
):
    path, system, body = _model(case, tmp_path)
    key, rule = case[3], case[4]
    python = _python_error(system, body)
    assert len(python.problems) == 1, str(python)
    if rule is None:  # a parser's message: whatever it says, check says the same
        rule = python.problems[0].message
        assert rule
    assert str(python) == _line(key, rule)
    code, err = _check(path, monkeypatch, capsys)
    where = f"[analysis.0].{key}" if key else "[analysis.0]"
    assert code == 2
    assert err.strip() == f"{path}: {where}: {rule}"
    assert "Traceback" not in err


def test_each_case_breaks_only_its_rule(tmp_path):
    """The same models with the offending line removed are valid (the cases are minimal)."""
    fixed = {
        "two forcings": "base_amplitude = 0.01",
        "sweep range": "frequency_min = 10",
        "flutter speed range": "speed_min = '10 m/s'",
        "rayleigh shape by name": "shape = 'linear'",
        "servo speed range": "speed_min = '100 m/s'",
        "more modes than DOFs": "count = 3",
        "initial value of no coordinate": "initial = { phi = 1 }",
        "free output of no DOF": "output = [0, 2]",
        "frf range": "frequency_min = 10",
        "frf direct with modal damping": "method = 'direct'",
        "time response modal with general damping": "method = 'modal'",
        "time response coupled modes": "modes = 2001",
    }
    for case in CASES:
        if case[0] in fixed:
            path, _, _ = _model(case, tmp_path)
            text = path.read_text().replace(fixed[case[0]] + "\n", "")
            assert loads(text, source=str(path)).analyses


def test_every_problem_of_every_analysis_is_reported_at_once():
    text = f"""
[system]
{SECTION}

[[analysis]]
kind = "flutter"
method = "p"
speed_min = "100 m/s"
speed_max = "50 m/s"

[[analysis]]
kind = "divergence"
points = 1

[[analysis]]
kind = "reversal"
"""
    with pytest.raises(ModelError) as info:
        loads(text, source="m.toml")
    assert str(info.value).splitlines() == [
        "m.toml: [analysis.0].method: 'p' needs aerodynamics = 'steady' or 'quasi_steady' "
        "(use 'pk')",
        "m.toml: [analysis.0].speed_max: must exceed speed_min (100 m/s)",
        "m.toml: [analysis.1].points: must be at least 2 (got 1)",
        "m.toml: [analysis.2].flap_hinge: is required for the reversal analysis",
    ]


def test_every_rule_an_mdof_response_breaks_is_reported_at_once():
    text = f"""
[system]
{GENERAL}

[[analysis]]
kind = "time_response"
method = "modal"
force = [{{ dof = 3, time = [0, 1], value = [1, 1] }}]
initial_velocity = [1]
output = [0, 4]

[[analysis]]
kind = "frf"
input = 2
output = 0
frequency_min = 10
frequency_max = 5
method = "modal"
"""
    with pytest.raises(ModelError) as info:
        loads(text, source="m.toml")
    rule = "is out of range: the system has 2 DOFs (0 to 1)"
    assert str(info.value).splitlines() == [
        f"m.toml: [analysis.0].force[0].dof: DOF 3 {rule}",
        f"m.toml: [analysis.0].method: {GENERAL_MODAL}use method = 'state_space' (or 'auto')",
        "m.toml: [analysis.0].initial_velocity: must have one value per DOF (2), got 1",
        f"m.toml: [analysis.0].output: DOF 4 {rule}",
        f"m.toml: [analysis.1].input: DOF 2 {rule}",
        "m.toml: [analysis.1].frequency_min: must not exceed frequency_max",
        f"m.toml: [analysis.1].method: {GENERAL_MODAL}use method = 'direct'",
    ]


def test_rules_run_only_on_valid_keys_and_a_valid_system():
    """A key broken on its own is reported alone (the rules need every key in SI); an invalid
    system is reported alone (its analyses' rules need the system)."""
    text = f"[system]\n{SECTION}\n[[analysis]]\nkind = 'flutter'\nmethod = 'p'\npoints = 1\n"
    with pytest.raises(ModelError) as info:
        loads(text, source="m.toml")
    assert str(info.value) == "m.toml: [analysis.0].points: must be at least 2 (got 1)"
    text = text.replace("points = 1\n", "").replace("mu = 20", "mu = -20")
    with pytest.raises(ModelError) as info:
        loads(text, source="m.toml")
    assert str(info.value).startswith("m.toml: [system].mu: ")
    assert "[analysis.0]" not in str(info.value)


def test_the_hook_sees_si_settings_with_defaults_and_may_raise():
    seen = []

    def rules(system, settings):
        seen.append(dict(settings))
        with pytest.raises(TypeError):
            settings["length"] = 0.0  # read-only
        if settings["length"] > 1:
            raise ModelError(Problem("length", "must be at most 1 m"))
        return []

    @analysis(check=rules)
    def measure(system, *, length: aerovib.units.quantity("length") = 0.5, points: int = 3):
        return length

    assert isinstance(measure, Analysis) and measure.check is rules
    assert measure(object(), length="20 cm") == pytest.approx(0.2)
    assert seen == [{"length": pytest.approx(0.2), "points": 3}]
    with pytest.raises(ModelError, match=r"^length: must be at most 1 m$"):
        measure(object(), length="2 m")
    with pytest.raises(ModelError, match=r"^points: must be an integer"):
        measure(object(), length="2 m", points="many")  # the rule does not run
    assert len(seen) == 2
    assert measure.problems(object(), {"length": 3.0, "points": 3}) == [
        Problem("length", "must be at most 1 m")
    ]


def test_a_sweep_records_points_that_break_a_rule_as_failed():
    text = f"""
[model]
title = "section"
[system]
{SECTION}
[[analysis]]
kind = "flutter"
method = "p"
aerodynamics = "quasi_steady"
speed_max = "3 m/s"
points = 11
[sweep]
backend = "serial"
outputs = ["analysis.0.flutter_speed"]
[[sweep.parameter]]
path = "analysis.0.speed_min"
values = ["0 m/s", "5 m/s", "1 m/s"]
"""
    result = aerovib.sweep(loads(text, source="section.toml"), backend="serial")
    assert [r["status"] for r in result.records] == ["ok", "failed", "ok"]
    assert result.records[1]["error"] == (
        "section.toml: [analysis.0].speed_max: must exceed speed_min (5 m/s)"
    )
