"""``aerovib identify decay|frf``: through the real entry point in a subprocess, and the
bad-data messages through ``cli.main`` in-process (same code path, without a process each).

The records are the closed-form free response and receptance (Rao, Mechanical Vibrations, 6th
ed., sections 2.6 and 3.4), so the identified values are known exactly.
"""

import json
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from aerovib import __version__
from aerovib.sdof.free import free_response

EXE = Path(sys.executable).with_name("aerovib")
WN, ZETA = 6 * math.pi, 0.03  # 3 Hz


def aerovib(*args: str, cwd: Path) -> subprocess.CompletedProcess:
    env = {**os.environ, "MPLBACKEND": "Agg"}
    return subprocess.run(
        [str(EXE), *args], cwd=cwd, capture_output=True, text=True, env=env, timeout=120
    )


def table(path: Path, columns: dict) -> Path:
    rows = zip(*columns.values(), strict=True)
    path.write_text(
        ",".join(columns) + "\n" + "".join(",".join(f"{v:.17g}" for v in r) + "\n" for r in rows)
    )
    return path


@pytest.fixture
def decay_csv(tmp_path: Path) -> Path:
    t = np.arange(0.0, 4.0, 1 / 600)
    x, _ = free_response(2.0, 2 * ZETA * 2.0 * WN, 2.0 * WN**2, 0.01, 0.0, t + 0.1)
    return table(tmp_path / "decay.csv", {"time": t, "displacement": x + 0.002})


@pytest.fixture
def frf_csv(tmp_path: Path) -> Path:
    k, m, zeta = 4.0e4, 10.0, 0.02
    f = np.linspace(5.0, 15.0, 401)
    w = 2 * math.pi * f
    h = 1 / (k - m * w**2 + 2j * zeta * math.sqrt(k * m) * w)
    return table(
        tmp_path / "frf.csv", {"frequency_hz": f, "magnitude": np.abs(h), "phase": np.angle(h)}
    )


def test_identify_decay_writes_results_report_and_figures(decay_csv, tmp_path):
    r = aerovib("identify", "decay", decay_csv.name, "--mass", "2 kg", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    out = tmp_path / "out" / "decay"
    data = json.loads((out / "results.json").read_text())
    assert data["aerovib_version"] == __version__
    assert data["model"]["source"] == "decay.csv"
    results = data["analyses"][0]["results"]
    assert data["analyses"][0]["kind"] == "identify"
    assert results["natural_frequency_rad_s"] == pytest.approx(WN, rel=1e-9)
    assert results["damping_ratio"] == pytest.approx(ZETA, rel=1e-9)
    assert results["damping_ratio_log_decrement"] == pytest.approx(ZETA, rel=1e-6)
    assert results["stiffness"] == pytest.approx(2.0 * WN**2, rel=1e-9)  # k = m wn^2
    # the system of the report is the identified one
    assert data["system"]["properties"]["damping_ratio"] == pytest.approx(ZETA, rel=1e-9)
    html = (out / "report.html").read_text()
    assert "<svg" in html and "damping_ratio_log_decrement" in html
    assert {p.name for p in (out / "figures").glob("*.png")} >= {
        "0_identify_fit.png",
        "0_identify_log_decrement.png",
    }
    assert "damping_ratio" in r.stdout


def test_identify_frf_json(frf_csv, tmp_path):
    r = aerovib("identify", "frf", str(frf_csv), "--json", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    results = json.loads(r.stdout)["analyses"][0]["results"]
    assert results["natural_frequency_rad_s"] == pytest.approx(math.sqrt(4000.0), rel=1e-9)
    assert results["damping_ratio"] == pytest.approx(0.02, rel=1e-9)
    assert results["stiffness"] == pytest.approx(4.0e4, rel=1e-9)
    assert results["mass"] == pytest.approx(10.0, rel=1e-9)
    assert len(results["half_power_frequencies_rad_s"]) == 2
    assert not (tmp_path / "out").exists()


def test_bad_data_exits_2_with_one_line(aerovib_main, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    rows = "".join(f"{i},0\n" for i in range(1, 9))
    (tmp_path / "bad.csv").write_text("time,displacement\n0,1\n0.2,2\n0.1,3\n" + rows)
    code, captured = aerovib_main("identify", "decay", "bad.csv", "--out", "o")
    assert code == 2
    message = "time: must increase from sample to sample (sample 2: 0.1 after 0.2)"
    assert captured.err.strip() == f"bad.csv: {message}"
    assert "Traceback" not in captured.err and not (tmp_path / "o").exists()


def _decay_text(t, x):
    return "time,displacement\n" + "".join(
        f"{a:.17g},{b:.17g}\n" for a, b in zip(t, x, strict=True)
    )


T = np.arange(0.0, 2.0, 1 / 300)
X, _ = free_response(1.0, 2 * ZETA * WN, WN**2, 0.01, 0.0, T)
X_NAN = X.copy()
X_NAN[10] = np.nan


@pytest.mark.parametrize(
    ("command", "content", "message"),
    [
        ("decay", _decay_text(T[:70], X[:70]), "displacement: too few cycles: only 0 cycle(s)"),
        ("decay", _decay_text(T, X_NAN), "line 12, column 'displacement': nan is not a finite"),
        ("decay", b"\x89PNG\r\n\x1a\n\x00\x00", "is not a CSV file (binary data)"),
        ("decay", "This is a letter, not data.\nRegards\n", "missing column 'time'"),
        ("frf", _decay_text(T, X), "missing column 'frequency' (the header row has 'time'"),
        ("decay", "time,displacement\n", "has a header row but no data rows"),
        ("frf", "", "is empty: expected a header row naming the columns, then data rows"),
    ],
)
def test_bad_data_messages(tmp_path, monkeypatch, capsys, command, content, message):
    from aerovib import cli

    path = tmp_path / "bad.csv"
    path.write_bytes(content if isinstance(content, bytes) else content.encode())
    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(sys, "argv", ["aerovib", "identify", command, "bad.csv"])
    with pytest.raises(SystemExit) as info:
        cli.main()
    assert info.value.code == 2
    err = capsys.readouterr().err
    assert err.startswith(f"bad.csv: {message}") and err.count("\n") == 1
    assert not (tmp_path / "out").exists()


def test_bad_mass_and_missing_file(tmp_path, decay_csv, monkeypatch, capsys):
    from aerovib import cli

    monkeypatch.chdir(tmp_path)
    for argv, message in [
        (["decay", "decay.csv", "--mass", "2 m"], "--mass: must be a mass in kg"),
        (["decay", "nothing.csv"], "nothing.csv: no such file"),
        (["decay", "decay.csv", "--cycles", "0"], ""),  # usage error of the parser
    ]:
        monkeypatch.setattr(sys, "argv", ["aerovib", "identify", *argv])
        with pytest.raises(SystemExit) as info:
            cli.main()
        assert info.value.code == 2
        assert message in capsys.readouterr().err
