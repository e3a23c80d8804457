"""Start-up: whole ``aerovib check`` and ``aerovib run`` processes on an sdof model, in CPU time,
against ``python -c "import numpy, scipy.linalg"`` measured in the same run.

Each repetition runs the three processes one after the other (so that a load on the machine
weighs on all three alike) and takes the CPU time (user + system) of each finished child from
``resource.getrusage(RUSAGE_CHILDREN)``; the table gives the medians. Goals: ``check`` at most
2x the baseline, ``run`` (results.json, report.html and figures included) at most 4x.
``python benchmarks/bench_startup.py [--quick]`` prints the ratios alone.
"""

from __future__ import annotations

import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

from run import Row

MODEL = """\
[model]
title = "machine on a spring"
reference = "start-up benchmark"
[system]
kind = "sdof"
mass = "10 kg"
stiffness = "4 kN/m"
damping_ratio = 0.05
[[analysis]]
kind = "free"
initial_displacement = "10 mm"
"""

GOALS = {"check": 2.0, "run": 4.0}
"""The largest CPU time of each command, in multiples of the baseline's."""


def aerovib_command() -> list[str]:
    """The installed ``aerovib`` script beside this interpreter, else ``python -m aerovib``."""
    script = Path(sys.executable).with_name("aerovib")
    return [str(script)] if script.exists() else [sys.executable, "-m", "aerovib"]


def cpu_seconds(command: list[str], cwd: Path) -> float:
    """The CPU time [s] (user + system) of one whole process running ``command``."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    subprocess.run(command, cwd=cwd, check=True, stdout=subprocess.DEVNULL)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def measure(repeat: int) -> dict[str, float]:
    """The median CPU time [s] of the baseline, of ``check`` and of ``run``."""
    exe = aerovib_command()
    commands = {
        "baseline": [sys.executable, "-c", "import numpy, scipy.linalg"],
        "check": [*exe, "check", "machine.toml"],
        "run": [*exe, "run", "machine.toml", "--out", "out"],
    }
    times: dict[str, list[float]] = {name: [] for name in commands}
    folder = Path(tempfile.mkdtemp(prefix="aerovib-bench-startup-"))
    try:
        (folder / "machine.toml").write_text(MODEL)
        for command in commands.values():  # a first, unmeasured round warms the disk cache
            cpu_seconds(command, folder)
        for _ in range(repeat):
            for name, command in commands.items():
                times[name].append(cpu_seconds(command, folder))
    finally:
        shutil.rmtree(folder, ignore_errors=True)
    return {name: statistics.median(values) for name, values in times.items()}


def run(quick: bool = False) -> list[Row]:
    repeat = 3 if quick else 7
    cpu = measure(repeat)
    base = cpu["baseline"]
    rows = []
    for name, goal in GOALS.items():
        ratio = cpu[name] / base
        verdict = "met" if ratio <= goal else "NOT met"
        rows.append(
            Row(
                f"aerovib {name} sdof model, CPU, median of {repeat}",
                cpu[name],
                'python -c "import numpy, scipy.linalg"',
                base,
                f"{ratio:.2f}x the baseline's CPU (goal <= {goal:g}x): {verdict}",
            )
        )
    return rows


if __name__ == "__main__":
    for row in run(quick="--quick" in sys.argv):
        print(f"{row.task}: {row.aerovib_s:.3f} s against {row.baseline_s:.3f} s, {row.accuracy}")
