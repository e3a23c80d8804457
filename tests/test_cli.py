"""The ``aerovib`` command through its real entry point, in a subprocess."""

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from aerovib import __version__
from aerovib.cli import examples_dir

EXE = Path(sys.executable).with_name("aerovib")
MODEL = """
[model]
title = "CLI test <b>bold</b>"
[system]
kind = "sdof"
mass = "10 kg"
stiffness = "4 kN/m"
damping_ratio = 0.05
[[analysis]]
kind = "free"
initial_displacement = "10 mm"
points = 201
"""


def aerovib(*args: str, cwd: Path) -> subprocess.CompletedProcess:
    env = {**os.environ, "MPLBACKEND": "Agg"}
    return subprocess.run(
        [str(EXE), *args], cwd=cwd, capture_output=True, text=True, env=env, timeout=120
    )


@pytest.fixture
def model(tmp_path: Path) -> Path:
    path = tmp_path / "machine.toml"
    path.write_text(MODEL)
    return path


def test_version(tmp_path):
    r = aerovib("--version", cwd=tmp_path)
    assert r.returncode == 0 and r.stdout.strip() == f"aerovib {__version__}"


def test_run_writes_results_report_and_figures(model, tmp_path):
    r = aerovib("run", model.name, cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    out = tmp_path / "out" / "machine"
    data = json.loads((out / "results.json").read_text())
    assert data["aerovib_version"] == __version__
    assert data["system"]["properties"]["natural_frequency_rad_s"] == pytest.approx(20.0)
    html = (out / "report.html").read_text()
    assert "<svg" in html and "&lt;b&gt;bold&lt;/b&gt;" in html and "<b>bold</b>" not in html
    assert list((out / "figures").glob("*.png"))
    assert not [p for p in out.rglob("*") if ".tmp" in p.name]


def test_run_json_prints_only_json(model, tmp_path):
    r = aerovib("run", str(model), "--json", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    data = json.loads(r.stdout)
    # x0 only: X = x0 / sqrt(1 - zeta^2) (Rao section 2.6)
    assert data["analyses"][0]["results"]["amplitude"] == pytest.approx(
        0.01 / (1 - 0.05**2) ** 0.5, rel=1e-12
    )


def test_run_custom_out(model, tmp_path):
    r = aerovib("run", str(model), "--out", "here", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "here" / "results.json").exists()


def test_check(model, tmp_path):
    r = aerovib("check", str(model), cwd=tmp_path)
    assert r.returncode == 0 and "ok" in r.stdout


def test_bad_input_exits_2_with_one_clear_message_and_writes_nothing(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text(MODEL.replace('"10 kg"', '"-1 kg"'))
    for command in ("run", "check"):
        r = aerovib(command, str(bad), cwd=tmp_path)
        assert r.returncode == 2
        assert r.stderr.strip() == f"{bad}: [system].mass: must be positive (got -1 kg)"
        assert "Traceback" not in r.stderr
    assert not (tmp_path / "out").exists()


def test_a_rule_across_keys_is_refused_by_check_as_by_run(tmp_path):
    """Giving one forcing only is a rule on two keys: check finds it without running."""
    bad = tmp_path / "two_forcings.toml"
    bad.write_text(
        MODEL + '[[analysis]]\nkind = "harmonic"\nfrequency = "10 rad/s"\n'
        'force_amplitude = "1 N"\nunbalance = "1 kg mm"\n'
    )
    line = (
        f"{bad}: [analysis.1].unbalance: give one forcing only "
        "(force_amplitude and unbalance are both given)"
    )
    for command in ("check", "run"):
        r = aerovib(command, str(bad), cwd=tmp_path)
        assert r.returncode == 2
        assert r.stderr.strip() == line
    assert not (tmp_path / "out").exists()


def test_missing_file_exits_2(tmp_path):
    r = aerovib("run", "nothing.toml", cwd=tmp_path)
    assert r.returncode == 2 and "nothing.toml: no such file" in r.stderr


def test_usage_error_exits_2(tmp_path):
    r = aerovib("run", cwd=tmp_path)
    assert r.returncode == 2 and "Traceback" not in r.stderr


def test_examples_list_and_copy(tmp_path):
    r = aerovib("examples", cwd=tmp_path)
    assert r.returncode == 0
    names = [p.stem for p in examples_dir().glob("*.toml")]
    assert len(names) >= 5 and all(n in r.stdout for n in names)
    r = aerovib("examples", names[0], "--dest", "copy", cwd=tmp_path)
    assert r.returncode == 0 and (tmp_path / "copy" / f"{names[0]}.toml").exists()
    r = aerovib("examples", "no_such_example", cwd=tmp_path)
    assert r.returncode == 2


def test_analysis_failure_exits_3(monkeypatch, capsys):
    """AnalysisError maps to exit code 3 (in-process: the failure is injected)."""
    from aerovib import cli
    from aerovib.errors import AnalysisError

    def fail(*_args, **_kwargs):
        raise AnalysisError("no convergence")

    monkeypatch.setattr("aerovib.model.loader.run", fail)
    monkeypatch.setattr(
        sys, "argv", ["aerovib", "run", str(examples_dir() / "machine_on_springs.toml")]
    )
    with pytest.raises(SystemExit) as info:
        cli.main()
    assert info.value.code == 3
    assert "no convergence" in capsys.readouterr().err
