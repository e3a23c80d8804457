"""The reports of the shipped examples in headless Chromium, at 800 and 1400 px and printed.

Each report is measured by a copy of it with a script added at the end (the report itself
runs no script: its content policy forbids them): the page is no wider than the window,
every table fits its container, every figure has a caption. The screenshots of the Goland
wing, a beam, the two-storey building and a sweep are kept in ``tests/report/artifacts/``
(see its README). Printed, the Goland report fits A4 and Letter: page 1 holds the answers
and the first tables.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from aerovib.model.loader import AnalysisRun, Model, RunResult
from aerovib.report.output import write_outputs

from .test_report import Decay, FakeSystem

ARTIFACTS = Path(__file__).with_name("artifacts")
WIDTHS = (800, 1400)
EXAMPLES = {
    "goland": "goland_wing",
    "beam": "cantilever_beam_tip_mass",
    "building": "two_storey_building",
}
A4_WIDTH_PX = round((210 - 24) / 25.4 * 96)
"""The printed width of a page (A4, 12 mm margins) in CSS pixels."""
PAGE_HEIGHT_PX = round((279.4 - 26) / 25.4 * 96)
"""The printed height of a page in CSS pixels: Letter's, the shorter (12 + 14 mm margins)."""

MEASURE = """
<script>
window.addEventListener("load", () => {
  const root = document.documentElement;
  const box = (el) => el ? el.getBoundingClientRect().bottom + window.scrollY : null;
  const out = {
    body: [document.body.scrollWidth, root.clientWidth],
    height: root.scrollHeight,
    tables: [...document.querySelectorAll("table")].map(
      (t) => [t.id || t.className, t.scrollWidth, t.parentElement.clientWidth]),
    captions: [...document.querySelectorAll("figure")].map(
      (f) => (f.querySelector("figcaption") || {textContent: ""}).textContent.trim()),
    answers: box(document.getElementById("answers")),
    first_table: box(document.querySelector("section table")),
    pwned: document.body.dataset.pwned || null,
  };
  const pre = document.createElement("pre");
  pre.id = "measured";
  pre.style.display = "none";
  pre.textContent = JSON.stringify(out);
  document.body.appendChild(pre);
});
</script>
"""


def _harness(report: Path, name: str, print_media: bool = False) -> Path:
    """A copy of ``report`` that measures itself (its content policy removed, so that the
    script runs: the page's own escaping is then all that keeps user text inert)."""
    page = report.read_text(encoding="utf-8")
    page = re.sub(r'<meta http-equiv="Content-Security-Policy"[^>]*>\n?', "", page)
    if print_media:  # lay the page out as printed, on one long sheet of the page's width
        page = page.replace("@media print", "@media all")
    page = page.replace("</body>", MEASURE + "</body>")
    copy = report.with_name(f"{name}.html")
    copy.write_text(page, encoding="utf-8")
    return copy


def measure(browser, page: Path, width: int) -> dict:
    """What the measuring script of ``page`` (a :func:`_harness` copy) found at ``width``."""
    with browser.open(page.resolve().as_uri(), width) as tab:
        found = tab.evaluate("(document.getElementById('measured') || {}).textContent")
        assert found, "the measuring script did not run:\n" + tab.dom()[-2000:]
    return json.loads(found)


def screenshot(browser, page: Path, width: int, height: int, name: str) -> Path:
    ARTIFACTS.mkdir(exist_ok=True)
    with browser.open(page.resolve().as_uri(), width) as tab:
        return tab.screenshot(
            ARTIFACTS / f"{name}_{width}.png", width, min(max(height, 600), 12000)
        )


def assert_fits(measured: dict, width: int, name: str) -> None:
    body, client = measured["body"]
    assert body <= client, f"{name} at {width} px: the page is {body} px wide in {client} px"
    wide = [t for t in measured["tables"] if t[1] > t[2]]
    assert not wide, f"{name} at {width} px: tables wider than their container: {wide}"
    assert all(measured["captions"]), f"{name}: a figure without a caption"
    assert all(re.match(r"Figure \d+\. \S", c) for c in measured["captions"])


@pytest.fixture(scope="module")
def reports(tmp_path_factory, shipped_example, kept_example_report) -> dict[str, Path]:
    """The report.html of each shipped example of :data:`EXAMPLES` (the one the site's
    gallery wrote, where it is the sources' own: the same writer, with the figures as the
    SVG the page holds), and of a small sweep; each copied into a folder of its own."""
    import shutil

    import aerovib

    folder = tmp_path_factory.mktemp("reports")
    out = {}
    for name, example in EXAMPLES.items():
        kept = kept_example_report(example)
        if kept is None:
            written = write_outputs(shipped_example(example), folder / name, figure_formats="svg")
            out[name] = written["report.html"]
        else:
            (folder / name).mkdir()
            out[name] = Path(shutil.copy(kept, folder / name / "report.html"))
    from aerovib.cli import examples_dir

    sweep = aerovib.sweep(
        examples_dir() / "typical_section_flutter_map.toml",
        {
            "system.x_theta": {"start": 0.0, "stop": 0.3, "num": 3},  # a map: 3 x 2 points
            "system.mu": {"start": 5, "stop": 80, "num": 2, "spacing": "log"},
        },
        backend="serial",
    )
    out["sweep"] = sweep.write_report(folder / "sweep")["report.html"]
    return out


@pytest.mark.browser
@pytest.mark.parametrize("name", [*EXAMPLES, "sweep"])
def test_reports_fit_at_800_and_1400_px(name, reports, browser):
    page = _harness(reports[name], f"measured_{name}")
    for width in WIDTHS:
        measured = measure(browser, page, width)
        assert_fits(measured, width, name)
        if name != "sweep":
            assert measured["answers"] is not None, "the answers box is missing"
        shot = screenshot(browser, reports[name], width, measured["height"], f"after_{name}")
        import matplotlib.image

        pixels = matplotlib.image.imread(shot)[..., :3]
        assert pixels.shape[1] == width and pixels.std() > 0.02, "a blank screenshot"


@pytest.mark.browser
def test_no_script_runs_from_user_text(tmp_path, browser):
    evil = '<script>document.body.dataset.pwned = "title"</script>'
    text = f'[model]\ntitle = "{evil}"\n'
    model = Model(
        title=evil,
        source="evil.toml",
        text=text,
        system_kind="sdof",
        system=FakeSystem(),
        analyses=[],
        description="<img src=x onerror=\"document.body.dataset.pwned = 'img'\">",
        reference="<svg onload=\"document.body.dataset.pwned = 'svg'\"></svg>",
    )
    import numpy as np

    t = np.linspace(0.0, 1.0, 11)
    result = Decay(time=t, displacement=np.cos(t), amplitude=1.0, note=evil)
    settings = {"label": "<b onmouseover=alert(1)>x</b>", "duration": 1.0}
    run = RunResult(model, FakeSystem().properties(), [AnalysisRun("free", settings, result)])
    report = write_outputs(run, tmp_path / "evil")["report.html"]
    measured = measure(browser, _harness(report, "measured_evil"), 800)
    assert measured["pwned"] is None, f"a script ran from the model file ({measured['pwned']})"
    with browser.open(report.resolve().as_uri(), 800) as tab:
        dom = tab.dom()
    assert "<script" not in dom and "<img src=" not in dom and "<svg onload" not in dom
    assert "&lt;script&gt;document.body.dataset.pwned" in dom  # shown as text


@pytest.mark.browser
def test_goland_report_prints_on_a4_and_letter(reports, tmp_path, browser):
    printed = _harness(reports["goland"], "measured_print", print_media=True)
    measured = measure(browser, printed, A4_WIDTH_PX)
    assert_fits(measured, A4_WIDTH_PX, "goland (print)")  # nothing clipped on the right
    assert measured["answers"] < PAGE_HEIGHT_PX
    assert measured["first_table"] < PAGE_HEIGHT_PX, "page 1 does not hold the first table"

    with browser.open(reports["goland"].resolve().as_uri(), A4_WIDTH_PX) as tab:
        pdf = tab.pdf(tmp_path / "goland.pdf")
    pages = len(re.findall(rb"/Type\s*/Page(?![s\w])", pdf.read_bytes()))
    # the answers, the tables of the wing and its two analyses, nine figures, the model file
    assert 3 <= pages <= 9, f"{pages} pages"
    ARTIFACTS.mkdir(exist_ok=True)
    (ARTIFACTS / "after_goland.pdf").write_bytes(pdf.read_bytes())
