"""The documentation site (``make docs``): built once per session with warnings as errors,
its links checked offline, every public name in its API reference, and three of its pages
opened in headless Chromium.

``make test`` builds the site first (``make docs``) and points ``AEROVIB_SITE`` at it; run
alone, the fixture runs ``sphinx-build -W --keep-going`` in a subprocess on ``docs/`` into a
temporary folder, with this tree's ``src`` first on the path; the gallery and the tutorial run the
shipped examples during it, so a broken example fails here. The tests share the one build:
they are one xdist group (``site``, with ``--dist loadgroup`` as in ``make test``).
"""

from __future__ import annotations

import functools
import html.parser
import importlib
import inspect
import os
import pkgutil
import re
import subprocess
import sys
import typing
import zlib
from dataclasses import dataclass
from pathlib import Path
from types import ModuleType
from urllib.parse import unquote, urlsplit

import pytest

ROOT = Path(__file__).resolve().parents[2]
DOCS = ROOT / "docs"

pytestmark = pytest.mark.xdist_group("site")


@dataclass(frozen=True)
class Site:
    html: Path
    returncode: int
    stderr: str


@pytest.fixture(scope="session")
def site(tmp_path_factory) -> Site:
    """The site: the one ``make docs`` built (``AEROVIB_SITE``, set by ``make test``, which
    builds it first: its log and exit status beside it), else a build of its own."""
    built = os.environ.get("AEROVIB_SITE")
    if built:
        html = (ROOT / built).resolve()
        log, status = html.parent / "sphinx.log", html.parent / "sphinx.status"
        assert status.is_file(), f"AEROVIB_SITE={built}, but no build there (make docs)"
        return Site(html, int(status.read_text()), log.read_text(encoding="utf-8"))
    for module in ("sphinx", "myst_nb", "numpydoc", "pydata_sphinx_theme", "sphinx_copybutton"):
        pytest.importorskip(module, reason="the docs extra (pip install '.[docs]')")
    out = tmp_path_factory.mktemp("site")
    env = dict(os.environ, MPLBACKEND="Agg")
    env["PYTHONPATH"] = os.pathsep.join(filter(None, [str(ROOT / "src"), env.get("PYTHONPATH")]))
    env.pop("PYTEST_XDIST_WORKER", None)
    command = [sys.executable, "-m", "sphinx", "-W", "--keep-going", "-q", "-j", "auto"]
    command += ["-b", "html"]
    command += ["-d", str(out / "doctrees"), str(DOCS), str(out / "html")]
    done = subprocess.run(
        command,
        cwd=ROOT,
        env=env,
        capture_output=True,
        text=True,
        timeout=900,
        check=False,
    )
    return Site(out / "html", done.returncode, done.stderr)


SPHINX_PROBLEM = re.compile(r"(^|: )(WARNING|ERROR|CRITICAL|SEVERE):")
"""A message of Sphinx or docutils (``docs/x.md:3: WARNING: ...``); the notebooks' kernels
write log lines of their own (``[IPKernelApp] WARNING | ...``), which are not the site's."""


def _built(site: Site) -> None:
    """The build went through (with ``--keep-going`` a warning fails only the test above;
    the pages are still written, and the other tests check them)."""
    assert (site.html / "index.html").is_file(), site.stderr[-3000:]


def test_site_builds_without_warnings(site):
    assert site.returncode == 0, site.stderr[-5000:]
    problems = [line for line in site.stderr.splitlines() if SPHINX_PROBLEM.search(line)]
    assert problems == [], "\n".join(problems[:40])
    assert (site.html / "index.html").is_file()


# --- links, offline -----------------------------------------------------------------------


class _Page(html.parser.HTMLParser):
    """The ids of one page and the URLs it links to (href and src)."""

    def __init__(self) -> None:
        super().__init__(convert_charrefs=True)
        self.ids: set[str] = set()
        self.links: list[str] = []

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        for name, value in attrs:
            if value is None:
                continue
            if name in ("id", "name") and tag != "meta":
                self.ids.add(value)
            elif name in ("href", "src"):
                self.links.append(value)


_SVG = re.compile(r"<svg\b.*?</svg>", re.DOTALL)
"""An inline SVG element: a report's figure (matplotlib's glyph and artist ids, and no href
or src: its own references are ``xlink:href`` within it), or an icon of the theme."""


@functools.cache
def _parsed(path: Path) -> _Page:
    """The page's ids and links, its inline SVG figures left out: most of a report's tags
    (hundreds of thousands on the gallery's reports), none of them a link or a link's target."""
    page = _Page()
    page.feed(_SVG.sub("<svg></svg>", path.read_text(encoding="utf-8")))
    return page


EXTERNAL = ("http:", "https:", "mailto:", "data:", "javascript:", "tel:")


@functools.cache
def _target(folder: Path, path: str) -> Path:
    """Where a relative link from a page in ``folder`` leads (each page of a folder links
    to much the same places: the theme's navigation)."""
    return (folder / path).resolve()


@functools.cache
def _kind(path: Path) -> str:
    return "folder" if path.is_dir() else "file" if path.is_file() else "none"


def test_internal_links_and_anchors_resolve(site):
    _built(site)
    root = site.html.resolve()
    pages = sorted(p for p in root.rglob("*.html") if "_static" not in p.relative_to(root).parts)
    assert len(pages) > 30
    broken = []
    for page in pages:
        for link in _parsed(page).links:
            if link.startswith(EXTERNAL) or link.startswith("//"):
                continue
            parts = urlsplit(link)
            target = _target(page.parent, unquote(parts.path)) if parts.path else page
            where = f"{page.relative_to(root)}: {link}"
            if not target.is_relative_to(root):
                broken.append(f"{where} (outside the site)")
            elif _kind(target) == "folder":
                if _kind(target / "index.html") != "file":
                    broken.append(f"{where} (a folder without index.html)")
            elif _kind(target) != "file":
                broken.append(f"{where} (no such file)")
            elif parts.fragment and target.suffix == ".html":
                if unquote(parts.fragment) not in _parsed(target).ids:
                    broken.append(f"{where} (no such anchor)")
    assert broken == [], f"{len(broken)} broken links:\n" + "\n".join(broken[:40])


# --- the API reference ----------------------------------------------------------------------


def _inventory(site: Site) -> dict[str, str]:
    """The built site's objects.inv: each object's name and its page (Sphinx's format 2)."""
    data = (site.html / "objects.inv").read_bytes()
    header = data.split(b"\n", 4)
    assert header[0] == b"# Sphinx inventory version 2"
    names = {}
    for line in zlib.decompress(header[4]).decode().splitlines():
        match = re.match(r"(.+?)\s+(\S+?):(\S+)\s+(-?\d+)\s+(\S*)\s+(.*)", line.rstrip())
        if match and match[2] == "py":
            names[match[1]] = match[5]
    return names


def _public_modules() -> list[ModuleType]:
    """aerovib and every module below it without a private part (``_x``) in its path."""
    import aerovib

    found = [aerovib]
    for info in pkgutil.walk_packages(aerovib.__path__, "aerovib."):
        if not any(part.startswith("_") for part in info.name.split(".")):
            found.append(importlib.import_module(info.name))
    return found


def _public_names() -> list[tuple[str, str, object]]:
    """Every (module, name, object) of every ``__all__``."""
    return [
        (module.__name__, name, getattr(module, name))
        for module in _public_modules()
        for name in getattr(module, "__all__", ()) or ()
    ]


def _resolve(path: str) -> object:
    """The object of a documented dotted path (module, then attributes)."""
    parts = path.split(".")
    for split in range(len(parts), 0, -1):
        try:
            obj = importlib.import_module(".".join(parts[:split]))
        except ImportError:
            continue
        for part in parts[split:]:
            obj = getattr(obj, part)
        return obj
    raise ImportError(path)


def _identity(obj: object, name: str) -> tuple[int, str]:
    """The same class, function or module; for a constant the same object under the same
    name (``MAX_ROWS = 20`` and ``TABLE_MODES = 20`` are one small int, two names)."""
    if isinstance(obj, ModuleType) or inspect.isclass(obj) or inspect.isroutine(obj):
        return (id(obj), "")
    return (id(obj), name)


def test_every_public_name_is_in_the_api_reference(site):
    """A name in any ``__all__`` of aerovib is documented on an API page (at its own path or
    at the one other path where the same object is documented)."""
    _built(site)
    inventory = _inventory(site)
    documented = {
        _identity(_resolve(path), path.rsplit(".", 1)[-1])
        for path, page in inventory.items()
        if page.startswith("api/")
    }
    missing = [f"{m}.{n}" for m, n, obj in _public_names() if _identity(obj, n) not in documented]
    assert missing == [], f"{len(missing)} public names not in docs/api:\n" + "\n".join(missing)
    for module in _public_modules():
        assert module.__name__ in inventory, f"no API entry for the module {module.__name__}"


def test_every_public_class_and_function_has_a_docstring():
    """A new public name must come with its documentation: a docstring (the numpydoc one
    the API page shows); a type alias or constant documented by the string after it."""
    undocumented = []
    for module, name, obj in _public_names():
        if isinstance(obj, ModuleType) or typing.get_origin(obj) is not None:
            continue
        if (inspect.isclass(obj) or inspect.isroutine(obj)) and not inspect.getdoc(obj):
            undocumented.append(f"{module}.{name}")
    assert undocumented == [], "public names without a docstring:\n" + "\n".join(undocumented)


ROLE = re.compile(r"\{py:(?:func|class|data|mod|meth|attr|obj|exc)\}`~?([\w.]+)`")


def test_api_roles_in_the_pages_resolve(site):
    """Every ``{py:func}`aerovib...``` of a markdown page names a documented object: Sphinx
    leaves an unresolved one as plain text, silently."""
    _built(site)
    inventory = _inventory(site)
    unknown = []
    for page in sorted(DOCS.rglob("*.md")):
        if "_build" in page.parts:
            continue
        for target in ROLE.findall(page.read_text(encoding="utf-8")):
            if target.startswith("aerovib") and target not in inventory:
                unknown.append(f"{page.relative_to(DOCS)}: {target}")
    assert unknown == [], "roles that name no API entry:\n" + "\n".join(unknown)


def test_the_theory_pages_give_equations_sources_and_api_links(site):
    _built(site)
    pages = sorted((DOCS / "theory").glob("*.md"))
    assert len(pages) == 10  # the index and nine topics
    for page in pages:
        if page.name == "index.md":
            continue
        text = page.read_text(encoding="utf-8")
        built = (site.html / "theory" / page.with_suffix(".html").name).read_text()
        assert "## Sources" in text, page.name
        assert ROLE.search(text), f"{page.name} links to no API entry"
        if page.name != "model-file.md":
            assert 'class="math' in built, f"{page.name} shows no equation"
        assert 'href="../api/' in built or page.name == "model-file.md", page.name


# --- in a browser ----------------------------------------------------------------------------


MATHJAX_CDN = "cdn.jsdelivr.net/npm/mathjax"
"""Sphinx loads MathJax from this CDN (no copy ships with Sphinx or this repository);
offline, as here, that one request fails and the equations stay TeX source."""


FIRST_VISIT = "Got invalid theme mode: . Resetting to auto."
"""What the pydata theme logs, as an error, on a first visit: no colour mode is stored yet
(its page script reads ``localStorage`` and finds nothing), so it takes ``auto``."""


def _console(said: list[str]) -> list[str]:
    """The page's console warnings and errors, but for the theme's first-visit line and the
    offline MathJax request."""
    quiet = ("log:", "info:", "debug:", "verbose:")
    return [
        line
        for line in said
        if not line.startswith(quiet) and MATHJAX_CDN not in line and FIRST_VISIT not in line
    ]


def _gallery_page(site: Site) -> Path:
    if not (DOCS / "_ext" / "aerovib_gallery.py").is_file():
        pytest.skip("the gallery extension (docs/_ext/aerovib_gallery.py) is not in this tree")
    pages = sorted((site.html / "gallery" / "generated").glob("*.html"))
    assert pages, "the gallery built no example page"
    preferred = site.html / "gallery" / "generated" / "goland_wing.html"
    return preferred if preferred in pages else pages[0]


@pytest.mark.browser  # skipped where Chromium is missing, failed under CI (tests/conftest.py)
def test_home_api_and_gallery_pages_render_in_a_browser(site, tmp_path, browser):
    _built(site)
    pages = {
        "home": (site.html / "index.html", "aerovib"),
        "api": (site.html / "api" / "sdof.html", "aerovib.sdof.SDOF"),
        "gallery": (_gallery_page(site), "<figure"),
    }
    for what, (page, expected) in pages.items():
        with browser.open(page.as_uri(), 1200, 1600) as tab:
            dom = tab.dom()
            assert expected in dom, f"{what} page: {expected!r} not in its DOM"
            assert "bd-sidebar-primary" in dom, f"{what} page: not the pydata theme's layout"
            console = _console(tab.console())
            assert console == [], f"{what} page, console messages:\n" + "\n".join(console)
            shot = tab.screenshot(tmp_path / f"{what}.png", 1200, 1600)
        import matplotlib.image

        pixels = matplotlib.image.imread(shot)[..., :3]
        assert pixels.std() > 0.02, f"the {what} page's screenshot is blank"
        dark = (pixels.mean(axis=-1) < 0.5).mean()
        assert 0.002 < dark < 0.5, f"{what} page: {dark:.1%} dark pixels, not a page of text"
    gallery = pages["gallery"][0].read_text(encoding="utf-8")
    assert "<svg" in gallery or "<img" in gallery, "the gallery page has no figure"
