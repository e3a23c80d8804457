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


# --- in-process: terminals, paths, output places (issue 22) ---------------------------------


def run_main(monkeypatch, capsys, *args):
    from aerovib import cli

    monkeypatch.setattr(sys, "argv", ["aerovib", *args])
    with pytest.raises(SystemExit) as info:
        cli.main()
    return info.value.code or 0, capsys.readouterr()


HOSTILE = "[/bold red] \x1b]0;owned\x07 \x1b[2J\x9b31m [/] [x"


def test_user_text_is_printed_escaped_and_never_as_markup(tmp_path, monkeypatch, capsys):
    """Issue 22.6, 22.7: a title with terminal escapes and rich markup, in a model path that
    is markup too, is shown as text: no control character reaches the terminal and rich
    parses nothing."""
    monkeypatch.chdir(tmp_path)
    folder = tmp_path / "["
    folder.mkdir()
    toml = MODEL.replace("CLI test <b>bold</b>", HOSTILE.replace("\x1b", "\\u001b")
                         .replace("\x07", "\\u0007").replace("\x9b", "\\u009b"))  # fmt: skip
    (folder / "x].toml").write_text(toml)
    code, captured = run_main(monkeypatch, capsys, "run", "[/x].toml", "--out", "o")
    assert code == 0, captured.err
    text = captured.out + captured.err
    assert not any(c in text for c in "\x1b\x07\x9b")
    assert "[/bold red] \\x1b]0;owned\\x07 \\x1b[2J\\x9b31m [/] [x" in captured.out
    assert "wrote o/report.html" in captured.out
    code, captured = run_main(monkeypatch, capsys, "check", "[/x].toml")
    assert code == 0 and captured.out.strip() == "[/x].toml: ok (sdof system, 1 analysis)"


def test_values_in_errors_are_escaped(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "m.toml").write_text(MODEL.replace('"10 kg"', '"\\u001b[2J10 kg"'))
    code, captured = run_main(monkeypatch, capsys, "check", "m.toml")
    assert code == 2 and "\x1b" not in captured.err
    assert captured.err.startswith("m.toml: [system].mass: ") and "\\x1b[2J" in captured.err


def test_allow_path_opens_a_folder_to_the_model(tmp_path, monkeypatch, capsys):
    """Issue 22.5: a data file outside the model's folder needs --allow-path."""
    monkeypatch.chdir(tmp_path)
    (tmp_path / "data").mkdir()
    (tmp_path / "data" / "force.csv").write_text("time,value\n0,1\n0.1,1\n")
    (tmp_path / "models").mkdir()
    (tmp_path / "models" / "m.toml").write_text(
        '[system]\nkind = "sdof"\nmass = 1\nstiffness = 100\n[[analysis]]\nkind = "forcing"\n'
        'duration = "0.2 s"\nforce = { file = "../data/force.csv" }\n'
    )
    code, captured = run_main(monkeypatch, capsys, "check", "models/m.toml")
    assert code == 2
    assert captured.err.startswith(
        "models/m.toml: [analysis.0].force.file: '../data/force.csv' is outside the model "
        "file's folder"
    )
    code, captured = run_main(monkeypatch, capsys, "check", "models/m.toml", "--allow-path", "data")
    assert code == 0, captured.err


def test_examples_cannot_leave_their_folder(tmp_path, monkeypatch, capsys):
    """Issue 22.5: only a shipped example is copied, never a path out of the folder."""
    monkeypatch.chdir(tmp_path)
    for name in ("../../pyproject", "../README.md", "/etc/passwd", "../examples/x"):
        code, captured = run_main(monkeypatch, capsys, "examples", name, "--dest", "c")
        assert code == 2 and captured.err.startswith(f"no example named {name!r}")
    assert not (tmp_path / "c").exists()


def test_wrong_output_places_are_one_line(model, tmp_path, monkeypatch, capsys):
    """Issue 22.8: --out a file, figures a file: exit 2 before running; a full disk: exit 1,
    one line, the old outputs kept."""
    monkeypatch.chdir(tmp_path)
    (tmp_path / "afile").write_text("x")
    code, captured = run_main(monkeypatch, capsys, "run", "machine.toml", "--out", "afile")
    assert code == 2 and captured.err.strip() == "afile: is a file, where the output folder goes"
    (tmp_path / "o").mkdir()
    (tmp_path / "o" / "figures").write_text("x")
    code, captured = run_main(monkeypatch, capsys, "run", "machine.toml", "--out", "o")
    assert code == 2
    assert captured.err.strip() == "o/figures: is a file, where the figures folder goes"

    code, captured = run_main(monkeypatch, capsys, "run", "machine.toml", "--out", "ok")
    assert code == 0
    before = (tmp_path / "ok" / "results.json").read_bytes()

    def full_disk(path, data):
        raise OSError(28, "No space left on device", str(path))

    monkeypatch.setattr("aerovib.report.output._write_file", full_disk)
    code, captured = run_main(monkeypatch, capsys, "run", "machine.toml", "--out", "ok")
    assert code == 1 and "Traceback" not in captured.err
    assert captured.err.strip() == "cannot write ok: No space left on device"
    assert (tmp_path / "ok" / "results.json").read_bytes() == before


def test_option_errors_are_one_line(model, tmp_path, monkeypatch, capsys):
    """Issue 22.16: --cycles 0, a bad --figures, an unknown option: one line, exit 2."""
    monkeypatch.chdir(tmp_path)
    (tmp_path / "d.csv").write_text("time,displacement\n0,1\n1,0.5\n")
    cases = {
        (
            "identify",
            "decay",
            "d.csv",
            "--cycles",
            "0",
        ): "d.csv: --cycles: must be at least 1 (got 0)",
        ("run", "machine.toml", "--figures", "jpeg"): (
            "machine.toml: --figures: must be one of both, svg, png, none (got 'jpeg')"
        ),
        ("run", "machine.toml", "--nope"): (
            "aerovib run: No such option: --nope (see 'aerovib run --help')"
        ),
        (
            "sweep",
            "machine.toml",
            "--workers",
            "two",
        ): "aerovib sweep: Invalid value for '--workers'",
    }
    for args, message in cases.items():
        code, captured = run_main(monkeypatch, capsys, *args)
        assert code == 2 and captured.err.startswith(message), captured.err
        assert len(captured.err.strip().splitlines()) == 1 and "╭" not in captured.err


def test_figures_none_writes_no_figures(model, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    code, captured = run_main(monkeypatch, capsys, "run", "machine.toml", "--figures", "none")
    assert code == 0, captured.err
    out = tmp_path / "out" / "machine"
    assert not (out / "figures").exists() and "<svg" not in (out / "report.html").read_text()
    assert json.loads((out / "results.json").read_text())["analyses"][0]["kind"] == "free"


@pytest.mark.parametrize(
    "plain, parsed",
    [
        (["check", "m.toml"], ["check", "--", "m.toml"]),
        (["check", "m.toml", "--allow-path", "data"], ["check", "m.toml", "--allow-path=data"]),
        (["check", "--max-memory", "1KB", "bad.toml"], ["check", "--max-memory=1KB", "bad.toml"]),
        (["check", "nowhere.toml"], ["check", "nowhere.toml", "--allow-path=."]),
    ],
)
def test_check_without_typer_answers_as_typer_does(tmp_path, monkeypatch, capsys, plain, parsed):
    """``aerovib check`` in its plain form skips the command-line parser (aerovib.cli); the
    same command line written so that only typer reads it (``--``, ``--opt=value``) gives the
    same output and exit code."""
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("AEROVIB_MAX_MEMORY", str(2**40))  # --max-memory sets it: undone after
    (tmp_path / "data").mkdir()
    (tmp_path / "m.toml").write_text(MODEL)
    (tmp_path / "bad.toml").write_text(MODEL.replace('"10 kg"', '"-1 kg"'))
    import aerovib.cli

    with monkeypatch.context() as patch:  # which path each line takes
        patch.setattr(aerovib.cli, "check_model", lambda *given: None)
        assert aerovib.cli._plain_check(plain) and not aerovib.cli._plain_check(parsed)
    (code_a, out_a), (code_b, out_b) = (run_main(monkeypatch, capsys, *a) for a in (plain, parsed))
    assert code_a == code_b and (out_a.out, out_a.err) == (out_b.out, out_b.err)
