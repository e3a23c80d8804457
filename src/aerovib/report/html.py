"""The HTML report: one self-contained page, tables and inline SVG figures.

The page has no scripts, loads nothing from the network (its Content-Security-Policy forbids
it) and needs no fonts: the CSS is inline and the figures are inline SVG with text drawn as
paths. It prints cleanly (figures and tables are not split across pages).

Every string that can come from a model file (title, description, reference, settings,
the model text itself, figure captions, text values in tables) is HTML-escaped.

>>> _text("<b>&</b>")
'&lt;b&gt;&amp;&lt;/b&gt;'
>>> _text(None)
'—'
"""

from __future__ import annotations

import base64
import html
import json
import re
from collections.abc import Iterable, Mapping
from datetime import UTC, datetime
from pathlib import PurePath
from typing import TYPE_CHECKING, Any

import numpy as np

from .. import __version__
from ..results import jsonable
from ..units import format_value
from .figures import SYSTEM, Figure, figure_path

if TYPE_CHECKING:
    from ..model.loader import RunResult

__all__ = ["figure_element", "page", "render_report"]

MISSING = "—"
"""Shown for a value that does not exist for this case (``None``, ``null`` in JSON)."""

_MAX_SETTING = 400

CSS = """
:root { --ink: #1c2430; --muted: #5b6676; --rule: #d3d9e1; --head: #eef2f6;
        --stripe: #f7f9fb; --accent: #1f5f99; --bad: #9b1c1c; --badbg: #fdf1f1; }
* { box-sizing: border-box; }
html { -webkit-text-size-adjust: 100%; }
body { margin: 0 auto; max-width: 62rem; padding: 2rem 1.5rem 4rem; color: var(--ink);
       background: #fff; line-height: 1.45; font-size: 15px;
       font-family: system-ui, -apple-system, "Segoe UI", Roboto, "Helvetica Neue", Arial,
                    sans-serif; }
header { border-bottom: 3px solid var(--accent); padding-bottom: .8rem; margin-bottom: 1.2rem; }
h1 { font-size: 1.7rem; margin: 0 0 .4rem; line-height: 1.2; overflow-wrap: anywhere; }
h2 { font-size: 1.3rem; margin: 2.2rem 0 .6rem; padding-bottom: .25rem;
     border-bottom: 1px solid var(--rule); }
h3 { font-size: 1rem; margin: 1.2rem 0 .4rem; color: var(--muted); text-transform: uppercase;
     letter-spacing: .04em; }
p { margin: .4rem 0; }
.description { white-space: pre-line; overflow-wrap: anywhere; }
.reference { color: var(--muted); white-space: pre-line; overflow-wrap: anywhere; }
.meta { color: var(--muted); font-size: .85rem; }
.meta span + span::before { content: " · "; }
.tag { color: var(--muted); font-size: .8rem; font-weight: normal; margin-left: .5rem;
       font-family: ui-monospace, "SFMono-Regular", Menlo, Consolas, monospace; }
nav { font-size: .9rem; margin: 0 0 1rem; }
nav ol { margin: .2rem 0; padding-left: 1.4rem; columns: 2; }
nav a, nav a:visited { color: var(--accent); text-decoration: none; }
table { border-collapse: collapse; width: 100%; margin: .4rem 0 1rem; font-size: .9rem; }
th, td { border: 1px solid var(--rule); padding: .3rem .55rem; text-align: left;
         vertical-align: top; }
table.settings { width: auto; min-width: 50%; }
thead th { background: var(--head); font-weight: 600; }
tbody tr:nth-child(even) td { background: var(--stripe); }
td.key { font-family: ui-monospace, "SFMono-Regular", Menlo, Consolas, monospace;
         font-size: .85rem; white-space: nowrap; }
td.value { font-variant-numeric: tabular-nums; white-space: nowrap; }
td.value.long { white-space: normal; overflow-wrap: anywhere;
                font-family: ui-monospace, Menlo, Consolas, monospace; font-size: .8rem; }
td.doc { color: var(--muted); }
.empty { color: var(--muted); font-style: italic; }
figure { margin: 1rem 0 1.6rem; }
figure .plot svg, figure .plot img { display: block; width: 100%; max-width: 46rem;
                                     height: auto; margin: 0 auto; }
figcaption { text-align: center; font-size: .88rem; margin-top: .3rem; }
figcaption .file { color: var(--muted); font-size: .8rem;
                   font-family: ui-monospace, Menlo, Consolas, monospace; }
.failed .plot { border: 1px dashed var(--bad); background: var(--badbg); color: var(--bad);
                padding: 1.2rem; text-align: center; max-width: 46rem; margin: 0 auto; }
.note { color: var(--muted); font-size: .8rem; text-align: center; }
pre { background: var(--stripe); border: 1px solid var(--rule); padding: .8rem 1rem;
      overflow-x: auto; font-size: .82rem; line-height: 1.35; tab-size: 4;
      font-family: ui-monospace, "SFMono-Regular", Menlo, Consolas, monospace; }
footer { margin-top: 3rem; color: var(--muted); font-size: .8rem;
         border-top: 1px solid var(--rule); padding-top: .5rem; }
@media print {
  @page { margin: 14mm; }
  body { max-width: none; padding: 0; font-size: 10pt; }
  nav { display: none; }
  h2 { break-after: avoid; }
  h3 { break-after: avoid; }
  figure, table, tr { break-inside: avoid; }
  pre { white-space: pre-wrap; overflow-wrap: anywhere; }
}
"""

_CSP = (
    "default-src 'none'; style-src 'unsafe-inline'; img-src data:; base-uri 'none'; "
    "form-action 'none'"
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
    model = run.model
    when = (generated or datetime.now(UTC)).strftime("%Y-%m-%d %H:%M %Z").strip()
    counter = _Counter()
    parts: list[str] = []

    parts.append("<header>")
    parts.append(f"<h1>{_text(model.title)}</h1>")
    if model.description:
        parts.append(f'<p class="description">{_text(model.description)}</p>')
    if model.reference:
        parts.append(f'<p class="reference">Reference: {_text(model.reference)}</p>')
    parts.append(
        '<p class="meta">'
        f"<span>aerovib {_text(__version__)}</span>"
        f"<span>generated {_text(when)}</span>"
        f"<span>model file <code>{_text(model.source)}</code></span>"
        "</p>"
    )
    parts.append("</header>")

    parts.append(_nav(run))

    kind = model.system_kind
    parts.append('<section id="system">')
    parts.append(f'<h2>System: {_text(kind)}<span class="tag">system.properties</span></h2>')
    parts.append("<h3>Properties</h3>")
    parts.append(_summary_table(run.properties.summary()))
    parts.append(_figures(figures.get(SYSTEM, ()), SYSTEM, kind, counter))
    parts.append("</section>")

    if not run.analyses:
        parts.append(
            '<p class="empty">This model has no analyses: the system\'s properties are the'
            " results.</p>"
        )
    for i, analysis in enumerate(run.analyses):
        parts.append(f'<section id="analysis-{i + 1}">')
        parts.append(
            f"<h2>Analysis {i + 1}: {_text(analysis.kind)}"
            f'<span class="tag">analyses[{i}]</span></h2>'
        )
        parts.append("<h3>Settings (SI)</h3>")
        parts.append(_settings_table(analysis.settings))
        parts.append("<h3>Results</h3>")
        parts.append(_summary_table(analysis.result.summary()))
        parts.append(_figures(figures.get(i, ()), i, analysis.kind, counter))
        parts.append("</section>")

    parts.append('<section id="model-file">')
    parts.append(f'<h2>Model file<span class="tag">{_text(model.source)}</span></h2>')
    parts.append(f"<pre>{_text(model.text)}</pre>")
    parts.append("</section>")
    parts.append(
        f"<footer>Generated by aerovib {_text(__version__)}. All values in SI units; "
        "the full results, arrays included, are in results.json.</footer>"
    )

    return page(_text(model.title), parts)


class _Counter:
    """Running figure number, for captions and unique SVG ids."""

    def __init__(self) -> None:
        self.n = 0

    def next(self) -> int:
        self.n += 1
        return self.n


def page(title: str, parts: Iterable[str]) -> str:
    """A whole report page: the head (the content policy, the style) and ``parts`` as its
    body, the empty ones left out. ``title`` is HTML already (escaped by the caller)."""
    body = "\n".join(p for p in parts if p)
    return (
        "<!DOCTYPE html>\n"
        '<html lang="en">\n<head>\n<meta charset="utf-8">\n'
        f'<meta http-equiv="Content-Security-Policy" content="{_CSP}">\n'
        '<meta name="viewport" content="width=device-width, initial-scale=1">\n'
        f'<meta name="generator" content="aerovib {_text(__version__)}">\n'
        f"<title>{title} — aerovib report</title>\n"
        f"<style>{CSS}</style>\n</head>\n<body>\n{body}\n</body>\n</html>\n"
    )


def _text(value: Any) -> str:
    """A value as escaped HTML text; ``None`` is :data:`MISSING`."""
    if value is None:
        return MISSING
    return html.escape(str(value), quote=True)


def _nav(run: RunResult) -> str:
    items = [f'<li><a href="#system">System: {_text(run.model.system_kind)}</a></li>']
    items += [
        f'<li><a href="#analysis-{i + 1}">Analysis {i + 1}: {_text(a.kind)}</a></li>'
        for i, a in enumerate(run.analyses)
    ]
    items.append('<li><a href="#model-file">Model file</a></li>')
    return f"<nav><strong>Contents</strong><ol>{''.join(items)}</ol></nav>"


def _summary_table(rows: Iterable[tuple[Any, ...]]) -> str:
    body = []
    for row in rows:
        key, value, doc = (*tuple(row), None, None, None)[:3]
        if not isinstance(value, str) and value is not None:
            value = format_value(value) if isinstance(value, int | float) else str(value)
        body.append(
            f'<tr><td class="key">{_text(key)}</td><td class="value">{_text(value)}</td>'
            f'<td class="doc">{"" if doc is None else _text(doc)}</td></tr>'
        )
    if not body:
        return '<p class="empty">No scalar results (see the figures and results.json).</p>'
    return (
        "<table><thead><tr><th>key</th><th>value</th><th>description</th></tr></thead>"
        f"<tbody>{''.join(body)}</tbody></table>"
    )


def _settings_table(settings: Mapping[str, Any]) -> str:
    if not settings:
        return '<p class="empty">No settings (defaults).</p>'
    body = []
    for key, value in settings.items():
        text = _setting(value)
        cls = "value long" if len(text) > 40 else "value"
        body.append(
            f'<tr><td class="key">{_text(key)}</td><td class="{cls}">{_text(text)}</td></tr>'
        )
    return (
        '<table class="settings"><thead><tr><th>key</th><th>value (SI)</th></tr></thead>'
        f"<tbody>{''.join(body)}</tbody></table>"
    )


def _setting(value: Any) -> str:
    """A setting as plain (unescaped) text: numbers in SI, structures as compact JSON."""
    if value is None:
        return MISSING
    if isinstance(value, bool | np.bool_):
        return "true" if value else "false"
    if isinstance(value, int | float | np.integer | np.floating):
        return format_value(float(value)) if isinstance(value, float | np.floating) else str(value)
    if isinstance(value, str | PurePath):
        return str(value)
    try:
        text = json.dumps(jsonable(value), ensure_ascii=False, default=str, separators=(", ", ": "))
    except (TypeError, ValueError):
        text = str(value)
    if len(text) > _MAX_SETTING:
        text = text[: _MAX_SETTING - 1] + "…"
    return text


def _figures(figs: Iterable[Figure], section: str | int, kind: str, counter: _Counter) -> str:
    out = []
    for fig in figs:
        n = counter.next()
        file = figure_path(section, kind, fig.name)
        caption = f"<strong>Figure {n}.</strong> {_text(fig.title)}"
        if fig.ok and (fig.svg is not None or fig.png is not None):
            if fig.svg is not None:
                plot = _scoped_svg(fig.svg, f"f{n}-")
            else:  # PNG only (--figures png): the page shows the same image as the file
                data = base64.b64encode(fig.png).decode("ascii")
                plot = f'<img src="data:image/png;base64,{data}" alt="{_text(fig.title)}">'
            cls = "figure"
            if fig.png is not None:
                caption += f' <span class="file">{_text(file)}</span>'
        else:
            plot = f"Figure could not be drawn: {_text(fig.error)}"
            cls = "figure failed"
        out.append(figure_element(fig, cls, plot, caption))
    return "\n".join(out)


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
