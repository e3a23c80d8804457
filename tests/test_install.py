"""The plain ``pip install .`` path (no make): a fresh virtual environment, the package built
and installed from a copy of the source, then ``aerovib run`` on an example in another folder.

To stay offline and fast the fresh environment installs the package alone
(``--no-deps --no-build-isolation --no-index``) and finds the dependencies and the build
backend (hatchling, in the ``dev`` extra) in this interpreter's site-packages, named by a
``.pth`` file: a path line in a ``.pth`` file only extends ``sys.path`` (the ``.pth`` files
of that folder, such as an editable install of aerovib, are not run), and it comes after the
fresh environment's own site-packages, so ``import aerovib`` finds the installed copy. What
is tested is the build (the wheel with its examples) and the installed command, not pip's
resolver.
"""

import json
import math
import os
import shutil
import subprocess
import sys
import sysconfig
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SOURCE = ("pyproject.toml", "README.md", "LICENSE", "src", "examples")
"""What the build reads (the wheel's packages, its force-included examples, its metadata)."""


def run(*command: str | Path, cwd: Path, env: dict[str, str]) -> subprocess.CompletedProcess:
    done = subprocess.run(
        [str(c) for c in command], cwd=cwd, env=env, capture_output=True, text=True, timeout=120
    )
    assert done.returncode == 0, f"{command}: {done.stdout[-2000:]}\n{done.stderr[-2000:]}"
    return done


@pytest.mark.slow  # builds a wheel and installs it: about 10 s
def test_pip_install_then_run_an_example_elsewhere(tmp_path):
    pytest.importorskip("hatchling", reason="the build backend (in the dev extra)")
    if not all((ROOT / name).exists() for name in SOURCE):
        pytest.skip(f"not a source checkout: {ROOT} lacks one of {', '.join(SOURCE)}")
    source = tmp_path / "aerovib-src"
    source.mkdir()
    for name in SOURCE:
        if (ROOT / name).is_dir():
            ignore = shutil.ignore_patterns("__pycache__", "*.pyc", "out")
            shutil.copytree(ROOT / name, source / name, ignore=ignore)
        else:
            shutil.copy2(ROOT / name, source / name)

    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "PYTHONHOME")}
    env |= {"MPLBACKEND": "Agg", "PIP_DISABLE_PIP_VERSION_CHECK": "1"}
    venv = tmp_path / "venv"
    run(sys.executable, "-m", "venv", "--without-pip", venv, cwd=tmp_path, env=env)
    python = venv / ("Scripts/python.exe" if os.name == "nt" else "bin/python")
    purelib = run(
        python,
        "-c",
        "import sysconfig; print(sysconfig.get_paths()['purelib'])",
        cwd=tmp_path,
        env=env,
    ).stdout.strip()
    outer = dict.fromkeys([sysconfig.get_paths()["purelib"], sysconfig.get_paths()["platlib"]])
    (Path(purelib) / "_aerovib_test_dependencies.pth").write_text("\n".join(outer) + "\n")

    pip = [sys.executable, "-m", "pip", "--python", python, "install", "--quiet", "--no-compile"]
    run(*pip, "--no-deps", "--no-build-isolation", "--no-index", ".", cwd=source, env=env)

    exe = python.with_name("aerovib.exe" if os.name == "nt" else "aerovib")
    where = run(python, "-c", "import aerovib; print(aerovib.__file__)", cwd=tmp_path, env=env)
    assert Path(where.stdout.strip()).is_relative_to(Path(purelib)), "not the installed copy"

    shipped = Path(purelib) / "aerovib" / "_examples"
    assert (shipped / "torsional_pendulum.toml").is_file() and (shipped / "identify_decay").is_dir()

    work = tmp_path / "student"  # another folder: nothing of the source tree around
    work.mkdir()
    run(exe, "examples", "torsional_pendulum", cwd=work, env=env)
    run(exe, "run", "torsional_pendulum.toml", "--out", "results", cwd=work, env=env)
    assert (work / "results" / "report.html").is_file()
    data = json.loads((work / "results" / "results.json").read_text())
    # Rao section 2.3: k_t = G pi d^4 / (32 L), wn = sqrt(k_t / J0), with the example's values
    kt = 80e9 * math.pi * 0.003**4 / 32
    wn = data["system"]["properties"]["natural_frequency_rad_s"]
    assert wn == pytest.approx(math.sqrt(kt / 0.05), rel=1e-12)

    # the verification manual reads its shared models (here the Goland wing) from the
    # examples the wheel installs inside the package
    case = "next(c for c in CASES if c.id == 'wing-divergence')"
    check = f"from aerovib.verification import CASES, verify; assert verify({case}).passed"
    run(python, "-c", check, cwd=work, env=env)
