"""Shared test set-up: a non-interactive matplotlib, figures closed after each test, the runs
of the shipped examples (each once), ``aerovib`` run in the test's own process
(``aerovib_main``), and the headless browser of the ``browser`` tests.

Where ``/usr/bin/chromium`` (or the program ``AEROVIB_CHROMIUM`` names) is missing, the
``browser`` tests are skipped with one line that names it and the command that installs it
(``make test`` installs it itself where it may). Under CI (``CI=true``) a missing browser
fails those tests instead.
"""

import functools
import gc
import os
import sys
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


DOCS = Path(__file__).resolve().parent.parent / "docs"


@functools.cache
def _gallery():
    """The site's gallery extension (docs/_ext/aerovib_gallery.py), or None without Sphinx."""
    import sys

    sys.path.insert(0, str(DOCS / "_ext"))
    try:
        import aerovib_gallery
    except ImportError:  # no docs extra: every example runs here
        return None
    return aerovib_gallery


@functools.cache
def _package_digest() -> str:
    return _gallery().package_digest()


def kept_run(name: str):
    """The run of ``examples/NAME.toml`` that the last site build kept (``make test`` builds
    the site first, and its gallery runs every example), or None where the build kept none
    or the sources changed since (their stamp differs)."""
    from aerovib.cli import examples_dir

    gallery = _gallery()
    if gallery is None:
        return None
    return gallery.kept_run(examples_dir() / f"{name}.toml", _package_digest())


def kept_report(name: str) -> Path | None:
    """The report.html of ``examples/NAME.toml`` that the last site build wrote (by
    ``write_outputs(..., figure_formats="svg")``, as ``aerovib run --figures svg`` writes it),
    where its kept run is the sources' own (:func:`kept_run`), else None."""
    gallery = _gallery()
    if gallery is None or kept_run(name) is None:
        return None
    report = gallery.EXTRA / gallery._files(name) / "report.html"
    return report if report.is_file() else None


@functools.cache
def _run_shipped_example(name: str):
    from aerovib import run
    from aerovib.cli import examples_dir

    kept = kept_run(name)
    return kept if kept is not None else run(examples_dir() / f"{name}.toml")


@pytest.fixture(scope="session")
def shipped_example():
    """``shipped_example(name)``: the run of ``examples/NAME.toml``, done once per test process
    and shared by every test that asks for it (treat it as read-only). Under ``make test`` it
    is the run the site's gallery did a moment before, on the same sources (:func:`kept_run`:
    each example runs once in ``make test``); elsewhere it runs here. Under xdist these tests
    go to one worker (the group ``examples``, with ``--dist loadgroup`` as in ``make test``),
    so that each example runs once in the whole suite."""
    return _run_shipped_example


@pytest.fixture(scope="session")
def kept_example_report():
    """``kept_example_report(name)``: :func:`kept_report`, the report the site's gallery
    wrote for ``examples/NAME.toml`` on the sources' own run, or None."""
    return kept_report


@pytest.fixture(scope="session")
def kept_example():
    """``kept_example(name)``: :func:`kept_run`, the run the site's gallery kept, or None."""
    return kept_run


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


@pytest.fixture(scope="session")
def browser(tmp_path_factory: pytest.TempPathFactory):
    """One headless Chromium for the test process (tests/headless.py): ``browser.open(url,
    width)`` loads a page in a tab of it. Fails where the browser is missing, as
    :func:`chromium_program` does."""
    missing = chromium_missing()
    if missing is not None:
        pytest.fail(f"{missing} (CI=true: a missing browser fails the run)", pytrace=False)
    import sys

    sys.path.insert(0, str(Path(__file__).parent))
    from headless import Browser

    with Browser(chromium(), tmp_path_factory.mktemp("chromium")) as running:
        yield running


@pytest.fixture
def aerovib_main(monkeypatch, capsys):
    """``aerovib ARGS`` run in this process, as the installed script runs it: ``main(*args)``
    gives the exit code and what was printed (``capsys.readouterr()``). For tests whose point
    is a message, an exit code or the files written, not the process itself: it saves the
    start-up of a process (about 1.5 s of CPU) per call."""

    def main(*args: str):
        from aerovib import cli

        monkeypatch.setattr(sys, "argv", ["aerovib", *args])
        monkeypatch.delenv("OPENBLAS_THREAD_TIMEOUT", raising=False)  # main sets it
        thresholds = gc.get_threshold()  # and these, for its own process
        try:
            with pytest.raises(SystemExit) as info:
                cli.main()
        finally:
            gc.set_threshold(*thresholds)
        return info.value.code or 0, capsys.readouterr()

    return main


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    import matplotlib.pyplot as plt

    plt.close("all")
