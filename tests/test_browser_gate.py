"""The browser tests' gate (tests/conftest.py): skipped with one line where Chromium is
missing, failed under CI, run where it is there."""

from pathlib import Path

import matplotlib.pyplot  # noqa: F401  (before the inline runs: see suite)
import pytest

CONFTEST = Path(__file__).with_name("conftest.py")
QUIET = ("-p", "no:cacheprovider", "-p", "no:hypothesispytest")
"""The inner runs without the plugins they do not need (hypothesis': 3 s each inline)."""
TESTS = """
import pytest

@pytest.mark.browser
def test_in_browser(chromium_program):
    assert chromium_program.is_file()

@pytest.mark.browser
def test_in_browser_too(chromium_program):
    assert chromium_program.is_file()

def test_elsewhere():
    pass
"""


@pytest.fixture
def suite(pytester: pytest.Pytester) -> pytest.Pytester:
    """A small suite with this conftest, run in this process (pytester's inline run). That run
    removes afterwards the modules it imported; pyplot, which the conftest's fixture imports,
    is imported beforehand so that the figures of later tests keep one pyplot."""
    pytester.makeconftest(CONFTEST.read_text().replace('pytest_plugins = ["pytester"]', ""))
    pytester.makeini("[pytest]\nmarkers =\n    browser: needs headless Chromium\n")
    pytester.makepyfile(test_gate=TESTS)
    return pytester


def test_a_missing_browser_is_skipped_with_one_line(suite, monkeypatch):
    monkeypatch.setenv("AEROVIB_CHROMIUM", "/nonexistent/chromium")
    monkeypatch.delenv("CI", raising=False)
    result = suite.runpytest("-ra", *QUIET)
    result.assert_outcomes(passed=1, skipped=2)
    lines = [line for line in result.outlines if line.startswith("SKIPPED")]
    assert len(lines) == 1, lines
    assert "/nonexistent/chromium not found" in lines[0]
    assert "sudo apt-get install chromium" in lines[0]


def test_a_missing_browser_fails_under_ci(suite, monkeypatch):
    monkeypatch.setenv("AEROVIB_CHROMIUM", "/nonexistent/chromium")
    monkeypatch.setenv("CI", "true")
    result = suite.runpytest(*QUIET)
    result.assert_outcomes(passed=1, errors=2)
    result.stdout.fnmatch_lines(["*/nonexistent/chromium not found*CI=true*"])


def test_a_present_browser_runs(suite, monkeypatch, tmp_path):
    program = tmp_path / "chromium"
    program.write_text("#!/bin/sh\n")
    program.chmod(0o755)
    monkeypatch.setenv("AEROVIB_CHROMIUM", str(program))
    monkeypatch.setenv("CI", "true")
    suite.runpytest(*QUIET).assert_outcomes(passed=3)
