"""Shared test set-up: a non-interactive matplotlib, figures closed after each test, the runs
of the shipped examples (each once), and the headless browser of the ``browser`` tests.

Where ``/usr/bin/chromium`` (or the program ``AEROVIB_CHROMIUM`` names) is missing, the
``browser`` tests are skipped with one line that names it and the command that installs it
(``make test`` installs it itself where it may). Under CI (``CI=true``) a missing browser
fails those tests instead.
"""

import functools
import os
from pathlib import Path

import matplotlib
import pytest

matplotlib.use("Agg")

pytest_plugins = ["pytester"]  # tests/test_browser_gate.py runs this file's hooks

INSTALL_CHROMIUM = "sudo apt-get install chromium"
"""Debian's package (``make test`` runs it when it may: as root, with apt-get)."""


def chromium() -> Path:
    """The headless browser: ``/usr/bin/chromium``, or the program ``AEROVIB_CHROMIUM`` names."""
    return Path(os.environ.get("AEROVIB_CHROMIUM", "/usr/bin/chromium"))


def chromium_missing() -> str | None:
    """Why the browser tests cannot run, or None where the browser is there."""
    program = chromium()
    if program.is_file() and os.access(program, os.X_OK):
        return None
    return f"{program} not found: the browser tests need headless Chromium; {INSTALL_CHROMIUM}"


def under_ci() -> bool:
    return os.environ.get("CI", "").strip().lower() in ("true", "1", "yes")


@functools.cache
def _run_shipped_example(name: str):
    from aerovib import run
    from aerovib.cli import examples_dir

    return run(examples_dir() / f"{name}.toml")


@pytest.fixture(scope="session")
def shipped_example():
    """``shipped_example(name)``: the run of ``examples/NAME.toml``, done once per test process
    and shared by every test that asks for it (treat it as read-only). Under xdist these tests
    go to one worker (the group ``examples``, with ``--dist loadgroup`` as in ``make test``),
    so that each example runs once in the whole suite."""
    return _run_shipped_example


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    for item in items:
        if "shipped_example" in getattr(item, "fixturenames", ()):
            item.add_marker(pytest.mark.xdist_group("examples"))


def pytest_runtest_setup(item: pytest.Item) -> None:
    if item.get_closest_marker("browser") is None or under_ci():  # under CI: the fixture fails
        return
    missing = chromium_missing()
    if missing is not None:
        pytest.skip(missing)  # raised here, all these skips fold into one summary line


@pytest.fixture
def chromium_program() -> Path:
    """The headless browser; fails the test where it is missing (that is, under CI: elsewhere
    :func:`pytest_runtest_setup` has skipped the test before)."""
    missing = chromium_missing()
    if missing is not None:
        pytest.fail(f"{missing} (CI=true: a missing browser fails the run)", pytrace=False)
    return chromium()


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    import matplotlib.pyplot as plt

    plt.close("all")
