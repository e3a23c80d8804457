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


def aerovib(*args: str, cwd: Path, **env_vars: str) -> subprocess.CompletedProcess:
    env = {**os.environ, "MPLBACKEND": "Agg", **env_vars}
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


def test_bad_input_exits_2_with_one_clear_message_and_writes_nothing(
    aerovib_main, tmp_path, monkeypatch
):
    monkeypatch.chdir(tmp_path)
    bad = tmp_path / "bad.toml"
    bad.write_text(MODEL.replace('"10 kg"', '"-1 kg"'))
    for command in ("run", "check"):
        code, captured = aerovib_main(command, str(bad))
        assert code == 2
        assert captured.err.strip() == f"{bad}: [system].mass: must be positive (got -1 kg)"
        assert "Traceback" not in captured.err
    assert not (tmp_path / "out").exists()


def test_a_rule_across_keys_is_refused_by_check_as_by_run(aerovib_main, tmp_path, monkeypatch):
    """Giving one forcing only is a rule on two keys: check finds it without running."""
    monkeypatch.chdir(tmp_path)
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
        code, captured = aerovib_main(command, str(bad))
        assert code == 2
        assert captured.err.strip() == line
    assert not (tmp_path / "out").exists()


def test_missing_file_exits_2(aerovib_main, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code, captured = aerovib_main("run", "nothing.toml")
    assert code == 2 and "nothing.toml: no such file" in captured.err


def test_usage_error_exits_2(tmp_path):  # the installed script's own exit, in a process
    r = aerovib("run", cwd=tmp_path)
    assert r.returncode == 2 and "Traceback" not in r.stderr


def test_examples_list_and_copy(aerovib_main, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code, captured = aerovib_main("examples")
    assert code == 0
    names = [p.stem for p in examples_dir().glob("*.toml")]
    assert len(names) >= 5 and all(n in captured.out for n in names)
    code, _ = aerovib_main("examples", names[0], "--dest", "copy")
    assert code == 0 and (tmp_path / "copy" / f"{names[0]}.toml").exists()
    code, _ = aerovib_main("examples", "no_such_example")
    assert code == 2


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


HOSTILE = "[/bold red] \x1b]0;owned\x07 \x1b[2J\x9b31m [/] [x"


def test_user_text_is_printed_escaped_and_never_as_markup(aerovib_main, tmp_path, monkeypatch):
    """Issue 22.6, 22.7: a title with terminal escapes and rich markup, in a model path that
    is markup too, is shown as text: no control character reaches the terminal and rich
    parses nothing."""
    monkeypatch.chdir(tmp_path)
    folder = tmp_path / "["
    folder.mkdir()
    toml = MODEL.replace("CLI test <b>bold</b>", HOSTILE.replace("\x1b", "\\u001b")
                         .replace("\x07", "\\u0007").replace("\x9b", "\\u009b"))  # fmt: skip
    (folder / "x].toml").write_text(toml)
    code, captured = aerovib_main("run", "[/x].toml", "--out", "o")
    assert code == 0, captured.err
    text = captured.out + captured.err
    assert not any(c in text for c in "\x1b\x07\x9b")
    assert "[/bold red] \\x1b]0;owned\\x07 \\x1b[2J\\x9b31m [/] [x" in captured.out
    assert "wrote o/report.html" in captured.out
    code, captured = aerovib_main("check", "[/x].toml")
    assert code == 0 and captured.out.strip() == "[/x].toml: ok (sdof system, 1 analysis)"


def test_values_in_errors_are_escaped(aerovib_main, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "m.toml").write_text(MODEL.replace('"10 kg"', '"\\u001b[2J10 kg"'))
    code, captured = aerovib_main("check", "m.toml")
    assert code == 2 and "\x1b" not in captured.err
    assert captured.err.startswith("m.toml: [system].mass: ") and "\\x1b[2J" in captured.err


def test_allow_path_opens_a_folder_to_the_model(aerovib_main, tmp_path, monkeypatch):
    """Issue 22.5: a data file outside the model's folder needs --allow-path."""
    monkeypatch.chdir(tmp_path)
    (tmp_path / "data").mkdir()
    (tmp_path / "data" / "force.csv").write_text("time,value\n0,1\n0.1,1\n")
    (tmp_path / "models").mkdir()
    (tmp_path / "models" / "m.toml").write_text(
        '[system]\nkind = "sdof"\nmass = 1\nstiffness = 100\n[[analysis]]\nkind = "forcing"\n'
        'duration = "0.2 s"\nforce = { file = "../data/force.csv" }\n'
    )
    code, captured = aerovib_main("check", "models/m.toml")
    assert code == 2
    assert captured.err.startswith(
        "models/m.toml: [analysis.0].force.file: '../data/force.csv' is outside the model "
        "file's folder"
    )
    code, captured = aerovib_main("check", "models/m.toml", "--allow-path", "data")
    assert code == 0, captured.err


def test_examples_cannot_leave_their_folder(aerovib_main, tmp_path, monkeypatch):
    """Issue 22.5: only a shipped example is copied, never a path out of the folder."""
    monkeypatch.chdir(tmp_path)
    for name in ("../../pyproject", "../README.md", "/etc/passwd", "../examples/x"):
        code, captured = aerovib_main("examples", name, "--dest", "c")
        assert code == 2 and captured.err.startswith(f"no example named {name!r}")
    assert not (tmp_path / "c").exists()


def test_wrong_output_places_are_one_line(aerovib_main, model, tmp_path, monkeypatch):
    """Issue 22.8: --out a file, figures a file: exit 2 before running; a full disk: exit 1,
    one line, the old outputs kept."""
    monkeypatch.chdir(tmp_path)
    (tmp_path / "afile").write_text("x")
    code, captured = aerovib_main("run", "machine.toml", "--out", "afile")
    assert code == 2 and captured.err.strip() == "afile: is a file, where the output folder goes"
    (tmp_path / "o").mkdir()
    (tmp_path / "o" / "figures").write_text("x")
    code, captured = aerovib_main("run", "machine.toml", "--out", "o")
    assert code == 2
    assert captured.err.strip() == "o/figures: is a file, where the figures folder goes"

    code, captured = aerovib_main("run", "machine.toml", "--out", "ok")
    assert code == 0
    before = (tmp_path / "ok" / "results.json").read_bytes()

    def full_disk(path, data):
        raise OSError(28, "No space left on device", str(path))

    monkeypatch.setattr("aerovib.report.output._write_file", full_disk)
    code, captured = aerovib_main("run", "machine.toml", "--out", "ok")
    assert code == 1 and "Traceback" not in captured.err
    *status, error = captured.err.strip().splitlines()  # each analysis's line, then the error
    assert error == "cannot write ok: No space left on device"
    assert len(status) == 1 and status[0].startswith("1. free ... done in ")
    assert (tmp_path / "ok" / "results.json").read_bytes() == before


def test_option_errors_are_one_line(aerovib_main, model, tmp_path, monkeypatch):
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
        code, captured = aerovib_main(*args)
        assert code == 2 and captured.err.startswith(message), captured.err
        assert len(captured.err.strip().splitlines()) == 1 and "╭" not in captured.err


def test_figures_none_writes_no_figures(aerovib_main, model, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code, captured = aerovib_main("run", "machine.toml", "--figures", "none")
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
        (
            ["check", "m.toml", "bad.toml", "m.toml"],
            ["check", "m.toml", "bad.toml", "--", "m.toml"],
        ),
        (
            ["check", "m.toml", "--set", "system.mass=40 kg", "--set", "system.mas=1"],
            ["check", "m.toml", "--set=system.mass=40 kg", "--set=system.mas=1"],
        ),
    ],
)
def test_check_without_typer_answers_as_typer_does(
    aerovib_main, tmp_path, monkeypatch, plain, parsed
):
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
        assert aerovib.cli._plain_check(plain) == 0 and aerovib.cli._plain_check(parsed) is None
    (code_a, out_a), (code_b, out_b) = (aerovib_main(*a) for a in (plain, parsed))
    assert code_a == code_b and (out_a.out, out_a.err) == (out_b.out, out_b.err)


# --- issue 17.4: help, status, check of several files, --set, schema, --json, examples -------


COMMANDS = [
    [],
    ["run"],
    ["check"],
    ["schema"],
    ["sweep"],
    ["examples"],
    ["identify"],
    ["identify", "decay"],
    ["identify", "frf"],
]


def test_help_keeps_brackets_shows_no_bool_and_offers_completion(aerovib_main):
    """Issue 17: rich markup ate "[sweep]" and "[s]"; every flag showed <bool>; completion
    was off."""
    helps = {}
    for command in COMMANDS:
        code, captured = aerovib_main(*command, "--help")
        assert code == 0 and captured.err == ""
        helps[" ".join(command)] = " ".join(captured.out.split())  # the lines unwrapped
    assert "Run the [sweep] of MODEL" in helps[""]
    assert "Run the [sweep] of MODEL" in helps["sweep"]
    assert "CSV with columns time [s], displacement [m]." in helps["identify decay"]
    assert "magnitude [m/N], optional phase [rad]" in helps["identify frf"]
    assert all("<bool>" not in text for text in helps.values())
    assert "-q, --quiet Print nothing but errors" in helps["run"]
    assert "--set KEY=VALUE" in helps["run"] and "--set KEY=VALUE" in helps["check"]
    assert "--install-completion" in helps[""] and "--show-completion" in helps[""]


def test_show_completion_prints_a_completion_script(tmp_path):
    """Completion is on: ``--show-completion bash`` prints the script a shell sources (typer
    takes the shell's name only with its detection of the parent shell off: the parent may be
    ``sh``, as under make, which typer does not support)."""
    r = aerovib(
        "--show-completion", "bash", cwd=tmp_path, _TYPER_COMPLETE_TEST_DISABLE_SHELL_DETECTION="1"
    )
    assert r.returncode == 0, r.stderr
    assert "complete" in r.stdout and "_AEROVIB_COMPLETE" in r.stdout


TWO = MODEL + '[[analysis]]\nkind = "harmonic"\nfrequency = "10 rad/s"\nforce_amplitude = "1 N"\n'


def test_run_says_each_analysis_as_it_finishes_numbered_from_1(aerovib_main, tmp_path, monkeypatch):
    """A line per analysis on stderr, named as in the report ("1. free"); the summary tables
    use the same names."""
    monkeypatch.chdir(tmp_path)
    (tmp_path / "two.toml").write_text(TWO)
    code, captured = aerovib_main("run", "two.toml")
    assert code == 0, captured.err
    lines = captured.err.strip().splitlines()
    assert [line.split(" ... ")[0] for line in lines] == ["1. free", "2. harmonic"]
    assert all(" ... done in " in line and line.endswith(("ms", " s")) for line in lines)
    assert "1. free" in captured.out and "2. harmonic" in captured.out
    assert "analysis 0" not in captured.out


def test_quiet_prints_nothing_but_errors(aerovib_main, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "two.toml").write_text(TWO)
    code, captured = aerovib_main("run", "two.toml", "--quiet", "--out", "o")
    assert code == 0 and (captured.out, captured.err) == ("", "")
    assert json.loads((tmp_path / "o" / "results.json").read_text())["analyses"][1]["kind"]
    assert (tmp_path / "o" / "report.html").exists()
    (tmp_path / "bad.toml").write_text(TWO.replace('"10 kg"', '"-1 kg"'))
    code, captured = aerovib_main("run", "bad.toml", "-q", "--out", "p")
    assert code == 2 and captured.out == ""
    assert captured.err == "bad.toml: [system].mass: must be positive (got -1 kg)\n"
    assert not (tmp_path / "p").exists()


def test_check_takes_several_files_and_stdin(aerovib_main, tmp_path, monkeypatch):
    """One line per file (ok) or per problem; exit 2 when any fails, after checking all."""
    (tmp_path / "m.toml").write_text(MODEL)
    (tmp_path / "bad.toml").write_text(
        MODEL.replace('"10 kg"', '"-1 kg"').replace("points = 201", "points = 1")
    )
    r = subprocess.run(
        [str(EXE), "check", "m.toml", "bad.toml", "-"],
        cwd=tmp_path,
        input=MODEL.replace('"sdof"', '"sdof"\n'),
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert r.returncode == 2
    assert r.stdout.splitlines() == [
        "m.toml: ok (sdof system, 1 analysis)",
        "<stdin>: ok (sdof system, 1 analysis)",
    ]
    assert r.stderr.splitlines() == [
        "bad.toml: [system].mass: must be positive (got -1 kg)",
        "bad.toml: [analysis.0].points: must be at least 2 (got 1)",
    ]
    monkeypatch.chdir(tmp_path)
    code, captured = aerovib_main("check", "m.toml", "m.toml")
    assert code == 0 and len(captured.out.splitlines()) == 2


def test_check_of_stdin_names_it_and_refuses_what_is_not_a_model(
    aerovib_main, tmp_path, monkeypatch
):
    import io

    monkeypatch.chdir(tmp_path)
    for given, line in (
        (b"\xff\xfe", "<stdin>: is not UTF-8 text"),
        (b"[system\n", "<stdin>: invalid TOML: "),
        (MODEL.encode().replace(b'"10 kg"', b'"10 s"'), "<stdin>: [system].mass: "),
    ):
        monkeypatch.setattr(sys, "stdin", io.TextIOWrapper(io.BytesIO(given)))
        code, captured = aerovib_main("check", "-")
        assert code == 2 and captured.err.startswith(line) and captured.out == ""
        assert len(captured.err.splitlines()) == 1


def test_set_overrides_values_of_the_model_file(aerovib_main, model, tmp_path):
    """--set system.mass="40 kg": omega_n = sqrt(k/m) = sqrt(4000/40) = 10 rad/s; the
    initial displacement 20 mm: X = x0 / sqrt(1 - zeta^2) (Rao section 2.6), with zeta
    = c / (2 sqrt(k m)) unchanged (damping_ratio is given)."""
    r = aerovib(
        "run",
        str(model),
        "--json",
        "--set",
        "system.mass=40 kg",
        "--set",
        'analysis.0.initial_displacement="20 mm"',
        "--set",
        "model.title=a = b",
        cwd=tmp_path,
    )
    assert r.returncode == 0, r.stderr
    data = json.loads(r.stdout)
    assert data["system"]["properties"]["natural_frequency_rad_s"] == pytest.approx(10.0)
    assert data["analyses"][0]["results"]["amplitude"] == pytest.approx(
        0.02 / (1 - 0.05**2) ** 0.5, rel=1e-12
    )
    assert data["model"]["title"] == "a = b"
    code, captured = aerovib_main("check", str(model), "--set", "analysis.0.points=3")
    assert code == 0 and captured.out.strip() == f"{model}: ok (sdof system, 1 analysis)"


def test_set_is_recorded_in_the_model_text():
    """The report echoes the model text: the overrides are at its end, as TOML comments
    that keep it the same TOML (a sweep reads it again)."""
    import tomllib

    from aerovib.model.loader import loads

    # a title with a newline, as text (not TOML) and as a TOML string with an escape
    for title in ("model.title=x\ny", 'model.title="x\\ny"'):
        model = loads(MODEL, "m.toml", overrides=["system.mass=40 kg", title])
        assert model.system.mass == 40.0 and model.title == "x\ny"
        head, note = model.text.split("# overridden on the command line:\n")
        assert head == MODEL and note.splitlines() == [
            '# --set "system.mass=40 kg"',
            f"# --set {json.dumps(title)}",
        ]
        assert tomllib.loads(model.text) == tomllib.loads(MODEL)


@pytest.mark.parametrize(
    "override, line",
    [
        ("system.mas=20", "m.toml: [system].mas: unknown key (did you mean 'mass'?)"),
        ("system.mass=-2 kg", "m.toml: [system].mass: must be positive (got -2 kg)"),
        ("system.mass=2 s", "m.toml: [system].mass: "),
        ("analysis.0.points=two", "m.toml: [analysis.0].points: must be an integer"),
        (
            "analysis.1.points=5",
            "m.toml: --set analysis.1.points=5: the model has 1 [[analysis]] table (index 0 to 0)",
        ),
        (
            "analysis.first.points=5",
            "m.toml: --set analysis.first.points=5: analysis is an array: name an entry by its "
            "index, not 'first'",
        ),
        (
            "system.mass.value=5",
            "m.toml: --set system.mass.value=5: system.mass is a value (10 kg), not a table",
        ),
        ("system.mass", "m.toml: --set system.mass: has no '=': give KEY=VALUE"),
        ("system.mass=", "m.toml: --set system.mass=: give a value after '='"),
        ("=5", "m.toml: --set =5: is not KEY=VALUE"),
    ],
)
def test_a_bad_override_is_one_line_exit_2_and_nothing_written(
    aerovib_main, override, line, tmp_path, monkeypatch
):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "m.toml").write_text(MODEL)
    for command in ("check", "run"):
        code, captured = aerovib_main(command, "m.toml", "--set", override)
        assert code == 2 and captured.out == ""
        assert captured.err.startswith(line) and len(captured.err.splitlines()) == 1
    assert not (tmp_path / "out").exists()


def test_json_names_the_arrays_file_by_its_path(model, tmp_path):
    """Arrays of more than 100,000 numbers go to arrays.npz: the printed JSON names it with
    the output folder; results.json, beside it, by its bare name."""
    import numpy as np

    r = aerovib(
        "run", str(model), "--json", "--out", "o", "--set", "analysis.0.points=100001",
        cwd=tmp_path,
    )  # fmt: skip
    assert r.returncode == 0, r.stderr
    printed = json.loads(r.stdout)["analyses"][0]["results"]
    stored = json.loads((tmp_path / "o" / "results.json").read_text())["analyses"][0]["results"]
    moved = [key for key, value in printed.items() if isinstance(value, dict) and "npz" in value]
    assert moved and all(printed[key]["npz"] == str(Path("o") / "arrays.npz") for key in moved)
    assert all(stored[key]["npz"] == "arrays.npz" for key in moved)
    with np.load(tmp_path / printed[moved[0]]["npz"]) as arrays:
        assert arrays[printed[moved[0]]["name"]].shape == (100001,)
    assert {k: v for k, v in printed.items() if k not in moved} == {
        k: v for k, v in stored.items() if k not in moved
    }


def test_examples_as_json_and_by_kind(aerovib_main):
    code, captured = aerovib_main("examples", "--json")
    assert code == 0
    listed = json.loads(captured.out)
    files = sorted(examples_dir().glob("*.toml"))
    assert [e["name"] for e in listed] == [f.stem for f in files]
    goland = next(e for e in listed if e["name"] == "goland_wing")
    assert goland["system"] == "wing" and "flutter" in goland["analyses"]
    assert Path(goland["path"]) == examples_dir() / "goland_wing.toml"

    code, captured = aerovib_main("examples", "--kind", "flutter", "--json")
    flutter = json.loads(captured.out)
    assert code == 0 and "goland_wing" in {e["name"] for e in flutter}
    assert flutter == [e for e in listed if "flutter" in e["analyses"]]
    code, captured = aerovib_main("examples", "--kind", "beam", "--json")
    assert code == 0 and json.loads(captured.out) == [e for e in listed if e["system"] == "beam"]
    code, captured = aerovib_main("examples", "--kind", "flutter")
    assert code == 0 and "goland_wing" in captured.out and "machine_on_springs" not in captured.out

    code, captured = aerovib_main("examples", "--kind", "fluter")
    assert code == 2 and captured.out == ""
    assert captured.err.startswith("--kind: unknown kind 'fluter' (did you mean 'flutter'?)")
    assert len(captured.err.splitlines()) == 1


# --- aerovib schema -------------------------------------------------------------------------
# jsonschema is not a dependency: a validator of the keywords the schema uses (JSON Schema
# 2020-12, https://json-schema.org/draft/2020-12/json-schema-validation) checks it instead;
# a keyword it does not know fails the test, so the schema cannot outgrow it unseen.

TYPES = {
    "object": lambda v: isinstance(v, dict),
    "array": lambda v: isinstance(v, list),
    "string": lambda v: isinstance(v, str),
    "boolean": lambda v: isinstance(v, bool),
    "integer": lambda v: (
        (isinstance(v, int) and not isinstance(v, bool))
        or (isinstance(v, float) and v.is_integer())
    ),
    "number": lambda v: isinstance(v, int | float) and not isinstance(v, bool),
    "null": lambda v: v is None,
}
ANNOTATIONS = {"$schema", "title", "description", "default", "examples", "$defs", "format"}


def errors(value, schema, root, where="") -> list[str]:
    """Where ``value`` breaks ``schema`` (empty: it is valid)."""
    found = []
    for keyword, rule in schema.items():
        if keyword in ANNOTATIONS or keyword.startswith("x-"):
            continue
        if keyword == "$ref":
            target = root
            for part in rule.removeprefix("#/").split("/"):
                target = target[part]
            found += errors(value, target, root, where)
        elif keyword == "type":
            names = [rule] if isinstance(rule, str) else rule
            if not any(TYPES[name](value) for name in names):
                found.append(f"{where}: {value!r} is not {rule}")
        elif keyword == "enum":
            found += [] if value in rule else [f"{where}: {value!r} not in {rule}"]
        elif keyword == "const":
            found += [] if value == rule else [f"{where}: {value!r} is not {rule!r}"]
        elif keyword in ("minimum", "maximum", "exclusiveMinimum", "exclusiveMaximum"):
            if TYPES["number"](value):
                ok = {
                    "minimum": value >= rule,
                    "maximum": value <= rule,
                    "exclusiveMinimum": value > rule,
                    "exclusiveMaximum": value < rule,
                }[keyword]
                found += [] if ok else [f"{where}: {value!r} breaks {keyword} {rule}"]
        elif keyword in ("minItems", "maxItems"):
            if isinstance(value, list):
                ok = len(value) >= rule if keyword == "minItems" else len(value) <= rule
                found += [] if ok else [f"{where}: {len(value)} items breaks {keyword}"]
        elif keyword in ("properties", "additionalProperties", "required"):
            if not isinstance(value, dict):
                continue
            if keyword == "properties":
                for key, sub in rule.items():
                    if key in value:
                        found += errors(value[key], sub, root, f"{where}.{key}")
            elif keyword == "required":
                found += [f"{where}: {key} is required" for key in rule if key not in value]
            elif rule is False:
                known = schema.get("properties", {})
                found += [f"{where}.{key}: unknown key" for key in value if key not in known]
            else:
                for key in set(value) - set(schema.get("properties", {})):
                    found += errors(value[key], rule, root, f"{where}.{key}")
        elif keyword == "items":
            if isinstance(value, list):
                for i, item in enumerate(value):
                    found += errors(item, rule, root, f"{where}.{i}")
        elif keyword == "prefixItems":
            if isinstance(value, list):
                for i, (item, sub) in enumerate(zip(value, rule, strict=False)):
                    found += errors(item, sub, root, f"{where}.{i}")
        elif keyword in ("anyOf", "oneOf"):
            passing = [not errors(value, sub, root, where) for sub in rule]
            count = sum(passing)
            if count == 0 or (keyword == "oneOf" and count > 1):
                found.append(f"{where}: {count} of the {keyword} branches match {value!r:.80}")
        elif keyword == "allOf":
            for sub in rule:
                found += errors(value, sub, root, where)
        elif keyword == "if":
            branch = "then" if not errors(value, rule, root, where) else "else"
            found += errors(value, schema.get(branch, {}), root, where)
        elif keyword in ("then", "else"):
            continue
        else:
            raise AssertionError(f"the test's validator does not know {keyword!r} ({where})")
    return found


@pytest.fixture(scope="module")
def file_schema():
    from aerovib.model.file_schema import model_file_schema

    return model_file_schema()


def test_schema_command_prints_the_json_schema(tmp_path, file_schema):
    r = aerovib("schema", cwd=tmp_path)
    assert r.returncode == 0 and r.stderr == ""
    assert json.loads(r.stdout) == json.loads(json.dumps(file_schema))
    assert file_schema["$schema"] == "https://json-schema.org/draft/2020-12/schema"


def test_the_schema_validates_every_shipped_example(file_schema):
    import tomllib

    files = sorted(examples_dir().glob("*.toml"))
    assert len(files) >= 50
    for path in files:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
        assert errors(data, file_schema, file_schema) == [], path.name


def test_the_schema_knows_every_key_and_kind(file_schema):
    """The schema's keys are the registry's: every system kind and its keys, every analysis
    kind of each system and its keys, with units and types."""
    from aerovib.model.registry import ANALYSES, SYSTEMS
    from aerovib.schema import system_keys

    defs = file_schema["$defs"]
    assert file_schema["properties"]["system"]["properties"]["kind"]["enum"] == list(SYSTEMS)
    for kind, cls in SYSTEMS.items():
        table = defs[f"system.{kind}"]
        assert set(table["properties"]) == {"kind", *system_keys(cls)}
        assert table["additionalProperties"] is False
        for name, function in ANALYSES.get(kind, {}).items():
            entry = defs[f"analysis.{kind}.{name}"]
            assert set(entry["properties"]) == {"kind", *function.keys}
            assert entry["properties"]["kind"] == {"const": name}
    every = file_schema["properties"]["analysis"]["items"]["anyOf"]  # for any editor
    kinds = {defs[ref["$ref"].rsplit("/", 1)[1]]["properties"]["kind"]["const"] for ref in every}
    assert kinds == {name for table in ANALYSES.values() for name in table}
    mass = defs["system.sdof"]["properties"]["mass"]
    assert {"number", "string", "object"} <= set(mass["type"]) and "kg" in mass["x-unit"]
    duration = defs["analysis.sdof.free"]["properties"]["duration"]  # optional: no null
    assert duration["type"] == ["number", "string"] and duration["x-unit"] == "s"
    points = defs["analysis.sdof.free"]["properties"]["points"]
    assert points["type"] == "integer" and points["default"] == 1001
    assert "Number of samples" in points["description"]
    assert defs["system.sdof"]["properties"]["coordinate"]["enum"] == ["translation", "rotation"]
    assert "null" not in json.dumps(file_schema)  # TOML has no null: an optional key is left out


@pytest.mark.parametrize(
    "change, complaint",
    [
        (lambda d: d["system"].update(mas=1), ".system: 0 of the anyOf"),
        (lambda d: d["analysis"][0].update(points="many"), ".analysis.0: 0 of the anyOf"),
        (lambda d: d["analysis"][0].update(kind="flutter"), ".analysis.0: 0 of the anyOf"),
        (lambda d: d["system"].update(kind="sdfo"), ".system.kind: 'sdfo' not in"),
        (lambda d: d.update(modle={}), ".modle: unknown key"),
        (lambda d: d["model"].update(title=3), ".model.title: 3 is not string"),
        (lambda d: d.update(sweep={"parameter": [{"values": [1]}]}), "path is required"),
    ],
)
def test_the_schema_refuses_what_check_refuses(file_schema, change, complaint):
    import tomllib

    data = tomllib.loads(MODEL)
    assert errors(data, file_schema, file_schema) == []
    change(data)
    found = errors(data, file_schema, file_schema)
    assert any(complaint in line for line in found), found


def test_quiet_sweep_and_identify_print_nothing(aerovib_main, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    sweep = '[sweep]\nbackend = "serial"\n[[sweep.parameter]]\npath = "system.mass"\n'
    (tmp_path / "s.toml").write_text(MODEL + sweep + 'values = ["10 kg", "40 kg"]\n')
    code, captured = aerovib_main("sweep", "s.toml", "-q", "--out", "sw")
    assert code == 0 and (captured.out, captured.err) == ("", ""), captured.err
    records = (tmp_path / "sw" / "sweep.jsonl").read_text().splitlines()
    assert len(records) == 2 and (tmp_path / "sw" / "report.html").exists()
    source = examples_dir() / "identify_decay"
    data = next(source.glob("*.csv"))
    code, captured = aerovib_main("identify", "decay", str(data), "-q", "--out", "d")
    assert code == 0 and (captured.out, captured.err) == ("", ""), captured.err
    assert (tmp_path / "d" / "results.json").exists()
