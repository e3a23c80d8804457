"""The HTML report: one self-contained page from Jinja2 templates, tables and inline SVG.

The page has no scripts, loads nothing from the network (its Content-Security-Policy forbids
it) and needs no fonts: the CSS is inline and the figures are inline SVG with text drawn as
paths. It opens with the answers each analysis exists for (its result class's ``headline``
keys), each linked to its row or table, then a section per system and analysis: the
settings as written beside their SI values, the scalars, the list tables
(:mod:`aerovib.report.tables`) and the figures, each with a caption. Its print stylesheet
lays it out on A4 (or Letter) pages.

The templates (``templates/*.j2``) escape every value: a string from a model file (title,
description, reference, settings, the model text, figure captions, text values in tables)
can never become markup. Only the report's own HTML (symbols, SVG figures) is marked safe.

>>> _text("<b>&</b>")
'&lt;b&gt;&amp;&lt;/b&gt;'
>>> _text(None)
'—'
"""

from __future__ import annotations

import base64
import functools
import hashlib
import html
import re
from collections.abc import Iterable, Mapping
from datetime import UTC, datetime
from typing import TYPE_CHECKING, Any

from .. import __version__
from .figures import SYSTEM, Figure, figure_path
from .tables import (
    comparison_table,
    headline,
    list_tables,
    matrix_tables,
    scalar_rows,
    setting_rows,
)

if TYPE_CHECKING:
    from jinja2 import Environment

    from ..model.loader import RunResult

__all__ = [
    "REPORT_TEMPLATE",
    "analysis_label",
    "environment",
    "figure_element",
    "page",
    "render_report",
]

MISSING = "—"
"""Shown for a value that does not exist for this case (``None``, ``null`` in JSON)."""

_CSP = (
    "default-src 'none'; style-src 'unsafe-inline'; img-src data:; base-uri 'none'; "
    "form-action 'none'"
)


def analysis_label(index: int, kind: str) -> str:
    """How the report and the CLI name an analysis: 1-based, with its kind.

    >>> analysis_label(0, "flutter")
    '1. flutter'
    """
    return f"{index + 1}. {kind}"


REPORT_TEMPLATE = "report.html.j2"
"""The template of the report page (``report/templates/``)."""


@functools.cache
def environment() -> Environment:
    """The Jinja2 environment of the report templates (autoescape on for every template)."""
    from jinja2 import Environment, PackageLoader, StrictUndefined

    return Environment(
        loader=PackageLoader("aerovib.report", "templates"),
        autoescape=True,
        undefined=StrictUndefined,
        trim_blocks=True,
        lstrip_blocks=True,
        keep_trailing_newline=True,
    )


def render_report(
    run: RunResult,
    figures: Mapping[str | int, Iterable[Figure]],
    *,
    generated: datetime | None = None,
) -> str:
    """The report of a run, as one self-contained HTML5 page.

    Parameters
    ----------
    run : RunResult
        The model, the system's properties and each analysis result.
    figures : mapping
        Rendered figures by section, as :func:`aerovib.report.figures.render_figures` gives
        them: the system's under ``"system"``, each analysis's under its 0-based index.
        A missing section has no figures.
    generated : datetime, optional
        Date shown in the header (default: now, UTC).

    Returns
    -------
    str
        The HTML page.
    """
    from markupsafe import Markup

    model = run.model
    when = (generated or datetime.now(UTC)).strftime("%Y-%m-%d %H:%M %Z").strip()
    numbering = _Numbering()
    kind = model.system_kind
    sections = [
        _section(
            "system",
            f"System: {kind}",
            "system.properties",
            run.properties,
            figures.get(SYSTEM, ()),
            figure_files=lambda name: figure_path(SYSTEM, kind, name),
            numbering=numbering,
            system=True,
        )
    ]
    sections[0]["tables"] += matrix_tables(model.system, "system")
    specs = list(getattr(model, "analyses", None) or [])
    for i, analysis in enumerate(run.analyses):
        spec = specs[i] if i < len(specs) and specs[i].kind == analysis.kind else None
        section = _section(
            f"analysis-{i + 1}",
            analysis_label(i, analysis.kind),
            f"analyses[{i}]",
            analysis.result,
            figures.get(i, ()),
            figure_files=lambda name, i=i, k=analysis.kind: figure_path(i, k, name),
            numbering=numbering,
        )
        given = getattr(spec, "given", None) if spec is not None else None
        section["settings"] = setting_rows(
            analysis.settings,
            given,
            getattr(spec, "function", None),
            rotational=getattr(model.system, "coordinate", None) == "rotation",
        )
        section["written"] = given is not None
        section["tables"] = _compared(run, i, section["id"]) + section["tables"]
        sections.append(section)
    later = {(a.key, a.text) for s in sections[1:] for a in s["answers"]}
    sections[0]["answers"] = [a for a in sections[0]["answers"] if (a.key, a.text) not in later]
    for section in sections:  # the system's answers an analysis repeats are shown there only
        for f in section["figures"]:
            f["plot"] = Markup(f["plot"])
    return (
        environment()
        .get_template(REPORT_TEMPLATE)
        .render(
            model=model,
            version=__version__,
            when=when,
            csp=Markup(_CSP),
            title=model.title,
            sections=sections,
            analyses=run.analyses,
            answers=any(s["answers"] for s in sections),
        )
    )


class _Numbering:
    """Running figure numbers, and the system's figures by content."""

    def __init__(self) -> None:
        self.n = 0
        self.seen: dict[str, int] = {}

    def next(self) -> int:
        self.n += 1
        return self.n


def _section(
    id_: str,
    heading: str,
    tag: str,
    result: Any,
    figs: Iterable[Figure],
    *,
    figure_files: Any,
    numbering: _Numbering,
    system: bool = False,
) -> dict[str, Any]:
    tables = list_tables(result, id_)
    return {
        "id": id_,
        "heading": heading,
        "tag": tag,
        "system": system,
        "settings": None,
        "written": False,
        "rows": scalar_rows(result, id_, tables),
        "tables": tables,
        "answers": headline(result, id_, tables),
        **_figures(figs, heading, result, figure_files, numbering, system),
    }


def _compared(run: RunResult, index: int, prefix: str) -> list[Any]:
    """The natural frequencies of an analysis beside those of an earlier one of the same
    kind by another method (a beam's finite elements against its closed form)."""
    this = run.analyses[index]
    method = getattr(this.result, "method", None)
    for j, earlier in enumerate(run.analyses[:index]):
        other = getattr(earlier.result, "method", None)
        if (
            earlier.kind == this.kind
            and other is not None
            and method is not None
            and other != method
        ):
            table = comparison_table(
                earlier.result,
                this.result,
                f"{other}, {analysis_label(j, earlier.kind)}",
                str(method),
                prefix,
            )
            return [table] if table is not None else []
    return []


def _figures(
    figs: Iterable[Figure],
    heading: str,
    result: Any,
    files: Any,
    numbering: _Numbering,
    system: bool = False,
) -> dict[str, list[Any]]:
    """The figures of a section; one that repeats a figure of the system's section (the
    mode shapes of the system and of its modes analysis) is a line pointing to it."""
    out, repeats = [], []
    for fig in figs:
        drawn = fig.ok and (fig.svg is not None or fig.png is not None)
        digest = hashlib.sha256((fig.svg or "").encode() + (fig.png or b"")).hexdigest()
        if drawn and digest in numbering.seen:
            what = _what(fig, result)
            repeats.append(f"The {what} are drawn in Figure {numbering.seen[digest]}, above.")
            continue
        n = numbering.next()
        entry = {
            "id": f"figure-{n}",
            "number": n,
            "caption": f"{heading}: {_what(fig, result)}",
            "notes": fig.notes,
            "file": "",
            "cls": "figure",
        }
        if drawn:
            if system:
                numbering.seen[digest] = n
            if fig.svg is not None:
                entry["plot"] = _scoped_svg(fig.svg, f"f{n}-")
            else:  # PNG only (--figures png): the page shows the same image as the file
                data = base64.b64encode(fig.png).decode("ascii")
                entry["plot"] = f'<img src="data:image/png;base64,{data}" alt="{_text(fig.title)}">'
            if fig.png is not None:
                entry["file"] = files(fig.name)
        else:
            entry["plot"] = f"Figure could not be drawn: {_text(fig.error)}"
            entry["cls"] = "figure failed"
        out.append(entry)
    return {"figures": out, "repeats": repeats}


def _what(fig: Figure, result: Any) -> str:
    """What a figure shows, for its caption: the plot's name, or for the one plot of a
    result, the plot's own title (the figure's caption given by the caller)."""
    if ": " in fig.title:
        name = fig.title.rsplit(": ", 1)[1]
    else:
        name = fig.title
    if name in ("plot", "figures"):
        doc = (type(result).plot.__doc__ or "").strip().split("\n")[0].rstrip(".")
        generic = doc.startswith("Plot the result") or not doc
        return type(result).__name__ if generic else doc[:1].lower() + doc[1:]
    return name


def page(title: str, parts: Iterable[str]) -> str:
    """A whole report page: the head (the content policy, the style) and ``parts`` as its
    body, the empty ones left out. ``title`` and ``parts`` are HTML already (escaped by the
    caller): the sweep report builds its body this way."""
    from markupsafe import Markup

    body = "\n".join(p for p in parts if p)
    return (
        environment()
        .get_template("base.html.j2")
        .render(title=Markup(title), body=Markup(body), csp=Markup(_CSP), version=__version__)
    )


def _text(value: Any) -> str:
    """A value as escaped HTML text; ``None`` is :data:`MISSING`."""
    if value is None:
        return MISSING
    return html.escape(str(value), quote=True)


def figure_element(fig: Figure, cls: str, plot: str, caption: str) -> str:
    """A ``<figure>`` of the page: the plot (HTML), its caption and the figure's warnings."""
    notes = "".join(f'<p class="note">Warning while drawing: {_text(w)}</p>' for w in fig.notes)
    return (
        f'<figure class="{cls}"><div class="plot">{plot}</div>'
        f"<figcaption>{caption}</figcaption>{notes}</figure>"
    )


_ID = re.compile(r'\bid="')
_HREF = re.compile(r'(\b(?:xlink:)?href=")#')
_URL = re.compile(r"url\(#")


def _scoped_svg(svg: str, prefix: str) -> str:
    """Prefix every id (and reference to it) so that several SVGs can share one page."""
    svg = _ID.sub(f'id="{prefix}', svg)
    svg = _HREF.sub(rf"\1#{prefix}", svg)
    return _URL.sub(f"url(#{prefix}", svg)
