"""The points of a sweep: the fast route (the base model validated once, each point's values
validated where they land) gives the records the loader gives, every rule included; the
backends give the same records from compact chunks; the kept pools serve later sweeps.

Reference values are closed forms: w_n = sqrt(k / m), f_n = w_n / (2 pi) and the static
deflection m g / k (Rao, Mechanical Vibrations, 6th ed., section 2.2).
"""

import math

import numpy as np
import pytest

import aerovib
from aerovib.sweeps import backends, point

SDOF = """
[system]
kind = "sdof"
mass = "10 kg"
stiffness = { series = ["8 kN/m", "8 kN/m"] }
damping_ratio = 0.1
[[analysis]]
kind = "harmonic"
force_amplitude = "10 N"
frequency = "20 rad/s"
[[analysis]]
kind = "free"
initial_displacement = "1 mm"
duration = "1 s"
"""

# each sweep meets a rule of another kind: a key's own rule, a cross-key rule of the system,
# an analysis's cross-key rule on the new system (its keys not swept: the rule the fast
# route could skip), a swept analysis key, a coordinate that changes how the analyses read
# their keys, a nested value, and text
SWEEPS = [
    {"system.damping_ratio": [0.1, -0.5, 0.0, 2.0]},
    {"system.mass": ["10 kg", "-1 kg", 1e-320, "2 g"]},
    {"analysis.0.frequency": ["10 rad/s", "-1 Hz", "0 Hz"], "system.damping_ratio": [0.1, -0.1]},
    {"analysis.1.duration": [1.0, -1.0], "system.coordinate": ["translation", "rotation"]},
    {"system.stiffness.series.1": ["4 kN/m", "-2 N/mm", "0 N/m"]},
]


@pytest.fixture(scope="module")
def model():
    return aerovib.loads(SDOF, source="m.toml")


@pytest.mark.parametrize("parameters", SWEEPS)
def test_the_fast_route_gives_the_records_of_the_loader(model, parameters, monkeypatch):
    loads = []
    from_data = point.from_data
    monkeypatch.setattr(point, "from_data", lambda *a, **k: loads.append(1) or from_data(*a, **k))
    fast = aerovib.sweep(model, parameters, backend="serial")
    # the fast route loaded the base model once, and the loader only the refused points
    assert len(loads) == 1 + fast.failed_points
    assert fast.succeeded >= 1 and fast.failed_points >= 1

    def refuse(self, values):
        raise RuntimeError("every point through the loader")

    monkeypatch.setattr(point.PointModels, "model_at", refuse)
    slow = aerovib.sweep(model, parameters, backend="serial")
    assert fast.records == slow.records


def test_an_analysis_rule_on_the_new_system_is_kept(model):
    """Only the system is swept; the harmonic analysis refuses a negatively damped system."""
    r = aerovib.sweep(model, {"system.damping_ratio": [0.1, -0.5]}, backend="serial")
    assert [x["status"] for x in r.records] == ["ok", "failed"]
    assert r.records[1]["error"] == (
        "m.toml: [analysis.0]: needs a system with non-negative damping: with negative "
        "damping there is no steady state (got c = -200)"
    )


def test_closed_forms_through_the_fast_route():
    text = SDOF.replace("damping_ratio = 0.1", "damping_ratio = 0.1\ngravity = 9.81")
    m = aerovib.loads(text.split("[[analysis]]")[0], source="g.toml")
    masses = [1.0, 2.5, 40.0]
    r = aerovib.sweep(m, {"system.mass": masses}, backend="serial")
    for rec, mass in zip(r.records, masses, strict=True):
        wn = math.sqrt(4000.0 / mass)
        out = rec["outputs"]
        assert out["system.natural_frequency_rad_s"] == pytest.approx(wn, rel=1e-12)
        assert out["system.natural_frequency_hz"] == pytest.approx(wn / 2 / math.pi, rel=1e-12)
        assert out["system.static_deflection"] == pytest.approx(mass * 9.81 / 4000, rel=1e-12)


def test_chunks_are_compact_and_give_the_records_of_single_points(model):
    import tomllib

    data = tomllib.loads(SDOF)
    paths, outputs = ("system.mass", "analysis.1.duration"), ("analysis.0.amplitude",)
    context = point.PointContext(data, SDOF, "m.toml", paths, outputs)
    chunk = [(4, (10.0, 1.0)), (7, (-1.0, 1.0)), (9, (20.0, 2.0))]
    result = point.run_chunk(context, chunk)
    assert isinstance(result.values, np.ndarray) and result.values.shape == (3, 1)
    assert list(result.errors) == [1]
    records = result.records(point.PointChunk.of(chunk))
    assert records == [point.evaluate(context, i, v) for i, v in chunk]
    # outputs that are not all numbers travel as rows; values that are not, as tuples
    context = point.PointContext(
        data, SDOF, "m.toml", ("system.coordinate",), ("system.damping_class",)
    )
    chunk = [(0, ("translation",)), (1, ("rotation",))]
    result = point.run_chunk(context, chunk)
    assert result.values == [["underdamped"], [None]]
    sent = point.PointChunk.of(chunk)
    assert list(sent) == chunk and not isinstance(sent.values, np.ndarray)
    sent = point.PointChunk.of([(3, (1.5, 2.0)), (8, (-0.0, math.inf))])
    assert sent.values.dtype == float and list(sent) == [(3, (1.5, 2.0)), (8, (-0.0, math.inf))]


MONTE_CARLO = """
[system]
kind = "sdof"
mass = "10 kg"
stiffness = "4 kN/m"
[sweep]
design = "latin_hypercube"
samples = 300
seed = 7
outputs = ["system.natural_frequency_rad_s", "system.damping_class"]
[[sweep.parameter]]
path = "system.stiffness"
distribution = "lognormal"
mean = "4 kN/m"
cov = 0.1
[[sweep.parameter]]
path = "system.coordinate"
values = ["translation", "rotation"]
"""


def test_the_backends_give_the_same_records_and_the_pools_are_kept():
    """A small Monte Carlo (half its points refused: rotation takes an inertia) on the three
    backends; the second sweep on processes or Dask runs on the workers of the first."""
    model = aerovib.loads(MONTE_CARLO, source="mc.toml")
    serial = aerovib.sweep(model, backend="serial")
    assert 0 < serial.succeeded < 300
    ok = [r for r in serial.records if r["status"] == "ok"]
    k = np.array([r["parameters"]["system.stiffness"] for r in ok])
    wn = np.array([r["outputs"]["system.natural_frequency_rad_s"] for r in ok])
    np.testing.assert_allclose(wn, np.sqrt(k / 10.0), rtol=1e-12)
    for backend in ("processes", "dask"):
        first = aerovib.sweep(model, backend=backend, workers=2)
        kept = backends._KEPT[backend]
        second = aerovib.sweep(model, backend=backend, workers=2)
        assert backends._KEPT[backend] is kept
        assert first.records == second.records == serial.records
    backends.close_pools()
    assert not backends._KEPT
    # another number of workers: a new pool
    one = aerovib.sweep(model, backend="processes", workers=1)
    assert one.records == serial.records and backends._KEPT["processes"].workers == 1
    backends.close_pools()


FORCING = """
[system]
kind = "sdof"
mass = 1
stiffness = 100
[[analysis]]
kind = "forcing"
duration = "0.2 s"
force = {{ file = "{data}" }}
"""


def test_data_files_stay_confined_on_the_fast_route(tmp_path, monkeypatch):
    """A force file in a folder opened with allow_paths: a point may name another file in it,
    not one outside it (the loader's confinement, the same one-line error)."""
    model_dir, opened, closed = tmp_path / "models", tmp_path / "opened", tmp_path / "closed"
    for folder in (model_dir, opened, closed):
        folder.mkdir()
    for folder in (opened, closed):
        (folder / "force.csv").write_text("time,value\n0,1\n0.1,1\n")
    (opened / "other.csv").write_text("time,value\n0,2\n0.1,2\n")
    text = FORCING.format(data=str(opened / "force.csv"))
    model = aerovib.loads(text, source=str(model_dir / "m.toml"), allow_paths=[opened])
    files = [str(opened / "other.csv"), str(closed / "force.csv"), str(opened / "force.csv")]
    parameters = {"analysis.0.force.file": files, "system.stiffness": [100.0, 400.0]}
    outputs = ["analysis.0.displacement.max"]
    fast = aerovib.sweep(model, parameters, outputs, backend="serial")
    assert [r["status"] for r in fast.records] == ["ok", "ok", "failed", "failed", "ok", "ok"]
    assert "is outside the model file's folder" in fast.records[2]["error"]
    peak = [r["outputs"]["analysis.0.displacement.max"] for r in fast.records]
    assert peak[0] > peak[4] > 0 and peak[1] > peak[5] > 0  # twice the force: more motion
    processes = aerovib.sweep(model, parameters, outputs, backend="processes", workers=2)
    assert processes.records == fast.records

    def refuse(self, values):
        raise RuntimeError("every point through the loader")

    monkeypatch.setattr(point.PointModels, "model_at", refuse)
    assert aerovib.sweep(model, parameters, outputs, backend="serial").records == fast.records


def test_sweeps_in_two_threads_at_once_each_have_their_workers(monkeypatch):
    """A kept pool serves one sweep at a time: a sweep started meanwhile in another thread
    runs on a pool of its own (closed when it ends), with its own model."""
    import threading

    both = threading.Barrier(2, timeout=120)  # each sweep holds its pool until both do
    begin = backends._Processes.begin

    def begin_together(self, context):
        begin(self, context)
        both.wait()

    monkeypatch.setattr(backends._Processes, "begin", begin_together)
    light = aerovib.loads(MONTE_CARLO, source="mc.toml")
    heavy = aerovib.loads(MONTE_CARLO.replace('"10 kg"', '"40 kg"'), source="heavy.toml")
    expected = {m.source: aerovib.sweep(m, backend="serial").records for m in (light, heavy)}
    got = {}

    def run(model):
        got[model.source] = aerovib.sweep(model, backend="processes", workers=2).records

    threads = [threading.Thread(target=run, args=(m,)) for m in (light, heavy)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    assert got == expected and expected["mc.toml"] != expected["heavy.toml"]
    assert list(backends._KEPT) == ["processes"] and not backends._KEPT["processes"].busy
    backends.close_pools()
