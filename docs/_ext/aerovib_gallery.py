"""Sphinx extension: the gallery of the shipped examples, run when the site is built.

At ``builder-inited`` every ``examples/*.toml`` starts to run, once, in a process of its
own (:func:`aerovib.run`), while Sphinx reads the other pages (in parallel with ``-j``, as
``make docs`` builds; the tutorial's notebooks run in their own kernels), so that they all
share the cores; the gallery's pages are read last, once the examples are done. Each
example's figures are drawn once as SVG (:func:`aerovib.report.figures.render_figures`)
and its outputs are written by the package's own writer
(:func:`aerovib.report.output.write_outputs`, as ``aerovib run --out DIR --figures svg``
writes them: report.html, results.json and the tables). Each example gets
a page ``gallery/generated/<stem>.rst``: its title, description and source reference, its
headline answers (each result class's ``headline`` keys, as the report's answers box shows
them, each linked into the report), its key figures (the first of each analysis), links to
its report, results.json and model file, and the model file itself. The gallery's index
(``docs/gallery/index.md``) shows them by topic (:data:`TOPICS`) with a thumbnail each,
through the ``aerovib-gallery`` directive.

An example that raises, or whose figure cannot be drawn, stops the build with its name.

The outputs (report.html, results.json, the model file and its data files) are staged in
``gallery/generated/_extra/`` and copied into the site by ``html_extra_path``, at
``gallery/generated/files/<stem>/``. Everything generated is kept with a stamp, a hash of
the example's files, of the package's sources and of this file: a rebuild with nothing
changed reruns nothing (``AEROVIB_GALLERY_RERUN=1`` reruns all).

Each example's run is kept too, pickled (``gallery/generated/_runs/<stem>.pickle``) under
the same stamp: the test suite, which ``make test`` starts after this build, checks those
runs instead of running every example a second time (:func:`kept_run`; tests/conftest.py),
and runs an example itself where its kept run is missing or its stamp is not the sources'.
"""

from __future__ import annotations

import hashlib
import html
import itertools
import os
import pickle
import re
import shutil
import time
from pathlib import Path
from typing import Any

from docutils import nodes
from docutils.parsers.rst import Directive
from sphinx.errors import ExtensionError
from sphinx.util import logging

logger = logging.getLogger(__name__)

DOCS = Path(__file__).resolve().parent.parent
ROOT = DOCS.parent
EXAMPLES = ROOT / "examples"
SOURCES = ROOT / "src" / "aerovib"
GENERATED = DOCS / "gallery" / "generated"
EXTRA = GENERATED / "_extra"
FAILED = GENERATED / ".failed"
"""The gallery process's first failure, for the readers that wait on it (``-j``)."""
RUNS = GENERATED / "_runs"
"""The examples' runs, pickled (:func:`kept_run`)."""
FILES = "files"
"""Folder of each example's outputs, beside its page (``files/<stem>/report.html``)."""
KEY_FIGURES = 4
"""At most this many figures on an example's page (the report has them all)."""

TOPICS: dict[str, tuple[str, str, tuple[str, ...]]] = {
    "sdof": (
        "Single degree of freedom",
        "Free vibration, damping, harmonic and support excitation, pulses and shock.",
        (
            "harmonic_motion",
            "machine_on_springs",
            "torsional_pendulum",
            "cantilever_tip_mass",
            "gun_recoil",
            "damped_friction_oscillator",
            "unbalanced_fan",
            "machine_on_isolators",
            "vehicle_on_sinusoidal_road",
            "square_wave_forcing",
            "step_and_impulse",
            "blast_load",
            "packaged_instrument_shock",
        ),
    ),
    "instruments": (
        "Instruments",
        "Vibrometers and accelerometers: what they read and how to design them.",
        ("vibrometer", "accelerometer_design"),
    ),
    "mdof": (
        "Several degrees of freedom",
        "Modes, response, ground motion, absorbers and large sparse models.",
        (
            "two_storey_building",
            "two_storey_building_response",
            "two_storey_ground_motion",
            "two_dof_car",
            "stiff_joint_modes",
            "mdof_nonproportional_damping",
            "tuned_absorber",
            "large_chain_mtx",
        ),
    ),
    "lagrange": (
        "Lagrange's equations",
        "Systems written as energies: equations of motion derived, linearized and simulated.",
        (
            "simple_pendulum",
            "double_pendulum",
            "pendulum_on_cart",
            "two_dof_chain",
            "rolling_cylinder",
            "damped_oscillator_lagrange",
            "compound_pendulum_rayleigh",
            "bead_on_hoop",
        ),
    ),
    "continuous": (
        "Strings, rods, shafts and beams",
        "Exact modes of continuous members, axial loads, foundations and tip masses.",
        (
            "guitar_string",
            "stepped_shaft_disk",
            "bridge_girder",
            "cantilever_beam_tip_mass",
            "pretensioned_beam",
            "column_near_buckling",
            "rail_on_elastic_foundation",
        ),
    ),
    "approximate": (
        "Approximate methods",
        "Rayleigh, Dunkerley, Rayleigh-Ritz and matrix iteration, against the exact answers.",
        (
            "rayleigh_cantilever_tip_mass",
            "dunkerley_shaft_three_pulleys",
            "ritz_cantilever",
            "matrix_iteration_shear_frame",
            "approximate_methods_comparison",
        ),
    ),
    "plates": (
        "Plates",
        "Finite-element plates against Leissa's tables.",
        ("plate_cantilever",),
    ),
    "section": (
        "Aeroelasticity: the typical section",
        "Divergence, control reversal, flutter by each aerodynamic model, and flutter control.",
        ("typical_section_flutter", "hump_mode_flutter", "flap_reversal", "flutter_suppression"),
    ),
    "wing": (
        "Aeroelasticity: wings",
        "Straight wings on strip theory: flutter, divergence, reversal and gusts.",
        (
            "goland_wing",
            "hale_wing_flutter",
            "wing_tip_store",
            "wing_aileron_reversal",
            "wing_gust",
        ),
    ),
    "lifting_surface": (
        "Aeroelasticity: lifting surfaces",
        "Doublet-lattice aerodynamics on wings and plate wings, AGARD 445.6.",
        (
            "goland_wing_dlm",
            "goland_wing_flutter_boundary",
            "goland_wing_dlm_gust",
            "swept_wing_flutter",
            "plate_wing_modes",
            "plate_wing_aileron",
            "agard_445_6",
        ),
    ),
    "measured": (
        "Measured data",
        "Damping, frequencies and modes identified from test data; model against test.",
        (
            "identify_decay",
            "identify_frf",
            "building_modal_test",
            "ambient_frame",
            "building_test_correlation",
            "goland_wing_gvt",
            "plate_wing_gvt",
        ),
    ),
    "sweeps": (
        "Parameter studies",
        "Models with a [sweep] table (run by aerovib sweep); their base point runs here.",
        ("absorber_tuning_map", "typical_section_flutter_map", "monte_carlo_natural_frequency"),
    ),
}
"""The gallery's topics: name -> (heading, one line, example stems in order). Every shipped
example belongs to one (tests/docs/test_tutorial.py); one that is not yet listed is shown
under :data:`OTHER`. A listed stem that is not shipped is left out (the examples of the
branches merged beside this one are listed already)."""

OTHER = ("other", "Other examples", "Examples not yet given a topic.")


def examples() -> list[Path]:
    """The shipped model files, by name."""
    return sorted(EXAMPLES.glob("*.toml"))


def topic_of() -> dict[str, str]:
    """Each listed example's topic."""
    return {stem: topic for topic, (_, _, stems) in TOPICS.items() for stem in stems}


# -- running the examples ------------------------------------------------------------------


def _digest(paths: list[Path]) -> str:
    h = hashlib.sha256()
    for path in paths:
        h.update(str(path.relative_to(ROOT)).encode())
        h.update(path.read_bytes())
    return h.hexdigest()


def package_digest() -> str:
    """A hash of aerovib's sources (and of this extension): what the built pages depend on."""
    files = sorted(
        p for p in SOURCES.rglob("*") if p.is_file() and p.suffix in (".py", ".j2", ".css")
    )
    return _digest([*files, Path(__file__).resolve()])


def stamp_of(model: Path, package: str | None = None) -> str:
    """What an example's generated files depend on: aerovib's version and sources, this
    extension and the example's files."""
    import aerovib

    package = package_digest() if package is None else package
    return f"{aerovib.__version__} {package} {_digest(_inputs(model))}\n"


def kept_run(model: Path, package: str | None = None) -> Any | None:
    """The run of ``model`` that the last build kept, or None where there is none or the
    sources changed since (its stamp is not theirs)."""
    stamp_file = GENERATED / f".{model.stem}.stamp"
    kept = RUNS / f"{model.stem}.pickle"
    if not (stamp_file.is_file() and kept.is_file()):
        return None
    if stamp_file.read_text() != stamp_of(model, package):
        return None
    with kept.open("rb") as file:
        return pickle.load(file)


def _keep_run(model: Path, run: Any) -> None:
    RUNS.mkdir(parents=True, exist_ok=True)
    partial = RUNS / f".{model.stem}.pickle.partial"
    partial.write_bytes(pickle.dumps(run, protocol=pickle.HIGHEST_PROTOCOL))
    partial.replace(RUNS / f"{model.stem}.pickle")


def _inputs(model: Path) -> list[Path]:
    """The model file and its data files (the folder of its name, by the examples' rule)."""
    data = model.with_suffix("")
    found = sorted(p for p in data.rglob("*") if p.is_file()) if data.is_dir() else []
    return [model, *found]


class _Runs:
    """The examples being run, in processes of their own (spawned, one per core: they share
    nothing with Sphinx's), while Sphinx reads the other pages, itself in parallel with ``-j`` (each
    reader's notebooks execute in their own kernels): they share the machine's cores. A
    gallery page is read only once its example is done. A reader forked by ``-j`` does not
    see this object's process: it waits for the examples' stamps to appear instead."""

    def __init__(self, failed: Path = FAILED) -> None:
        self.failed = failed  # where the first failure is written, for the readers
        self.stale: list[Path] = []
        self.stamps: dict[str, str] = {}
        self.pool: Any = None
        self.futures: list[Any] = []
        self.owner = os.getpid()
        self.begin = 0.0
        self.reported = False

    def start(self, models: list[Path], stamps: dict[str, str]) -> None:
        import multiprocessing
        from concurrent.futures import ProcessPoolExecutor

        self.stale, self.stamps = models, stamps
        self.failed.unlink(missing_ok=True)
        if models:
            self.begin = time.perf_counter()
            workers = min(len(models), os.cpu_count() or 1)
            context = multiprocessing.get_context("spawn")
            self.pool = ProcessPoolExecutor(workers, mp_context=context)
            self.futures = [
                self.pool.submit(_run_one, str(model), stamps[model.stem], str(self.failed))
                for model in models
            ]

    def wait(self) -> None:
        """Block until every example has run; raise the first failure (with its name)."""
        if not self.futures:
            return
        if os.getpid() != self.owner:
            return self._wait_for_stamps()
        try:
            for future in self.futures:
                future.result()
        except ExtensionError:
            raise
        except BaseException as error:
            raise ExtensionError(f"gallery: {error}", modname=__name__) from error
        finally:
            self.pool.shutdown(cancel_futures=True)
        if not self.reported:
            self.reported = True
            logger.info(
                f"aerovib gallery: {len(self.stale)} of {len(examples())} examples run in "
                f"{time.perf_counter() - self.begin:.1f} s (beside the other pages)"
            )

    def _wait_for_stamps(self) -> None:
        deadline = time.monotonic() + 3600
        waiting = {m.stem for m in self.stale}
        while waiting:
            if self.failed.is_file():
                raise ExtensionError(f"gallery: {self.failed.read_text()}", modname=__name__)
            if time.monotonic() > deadline:
                raise ExtensionError(f"gallery: no page yet for {sorted(waiting)}")
            waiting = {
                stem
                for stem in waiting
                if not (GENERATED / f".{stem}.stamp").is_file()
                or (GENERATED / f".{stem}.stamp").read_text() != self.stamps[stem]
            }
            time.sleep(0.1)


def _run_one(model: str, stamp: str, failed: str = str(FAILED)) -> None:
    """Run one example (:func:`_run_example`), write its page, then its stamp; in one of the
    gallery's processes. A failure is written to ``failed`` (:data:`FAILED`) and raised."""
    path = Path(model)
    try:
        _write_if_changed(GENERATED / f"{path.stem}.rst", _run_example(path))
        (GENERATED / f".{path.stem}.stamp").write_text(stamp)
    except BaseException as error:
        Path(failed).write_text(str(error))
        raise


_RUNS = _Runs()


def generate(app: Any) -> None:
    """Find the examples whose stamp says they changed and start running them (a thread);
    each example's page exists before Sphinx looks for sources (a placeholder until run)."""
    GENERATED.mkdir(parents=True, exist_ok=True)
    (GENERATED / "figures").mkdir(exist_ok=True)
    package = package_digest()
    models = examples()
    stems = {m.stem for m in models}
    stale, stamps = [], {}
    for model in models:
        stamp = stamp_of(model, package)
        stamp_file = GENERATED / f".{model.stem}.stamp"
        page = GENERATED / f"{model.stem}.rst"
        fresh = (
            stamp_file.is_file()
            and stamp_file.read_text() == stamp
            and page.is_file()
            and (EXTRA / _files(model.stem) / "report.html").is_file()
            and not os.environ.get("AEROVIB_GALLERY_RERUN")
        )
        if not fresh:
            stamp_file.unlink(missing_ok=True)
            (RUNS / f"{model.stem}.pickle").unlink(missing_ok=True)
            if not page.is_file():
                page.write_text(f"{model.stem}\n{'=' * len(model.stem)}\n")
            stale.append(model)
            stamps[model.stem] = stamp
    for old in GENERATED.glob("*.rst"):  # an example removed: its page goes
        if old.stem not in stems:
            old.unlink()
            shutil.rmtree(EXTRA / _files(old.stem), ignore_errors=True)
            shutil.rmtree(GENERATED / "figures" / old.stem, ignore_errors=True)
            (RUNS / f"{old.stem}.pickle").unlink(missing_ok=True)
    global _RUNS
    _RUNS = _Runs()
    _RUNS.start(stale, stamps)


def _gallery_doc(docname: str) -> bool:
    return docname.startswith("gallery/")


def _order(app: Any, env: Any, docnames: list[str]) -> None:
    """Read the gallery's pages last (their examples run meanwhile), the index after them;
    a page whose example reruns is read again. The notebooks, the costly pages (a kernel
    each, about 3 s), are dealt in turn to the chunks that ``-j`` reads (:func:`_deal`)."""
    for model in _RUNS.stale:
        name = f"gallery/generated/{model.stem}"
        if name not in docnames:
            docnames.append(name)
    if _RUNS.stale and "gallery/index" not in docnames:
        docnames.append("gallery/index")
    gallery = sorted((d for d in docnames if _gallery_doc(d)), key=lambda d: d == "gallery/index")
    notebooks, others = [], []
    for d in docnames:
        if not _gallery_doc(d):
            (notebooks if _is_notebook(env.doc2path(d)) else others).append(d)
    docnames[:] = _deal(notebooks, others, len(docnames), max(1, app.parallel)) + gallery


def _is_notebook(path: Path) -> bool:
    """A page that myst-nb executes: a MyST notebook with code cells."""
    return path.suffix == ".md" and "```{code-cell}" in Path(path).read_text(encoding="utf-8")


def _deal(costly: list[str], cheap: list[str], total: int, processes: int) -> list[str]:
    """``costly`` and then ``cheap`` pages, ordered so that the chunks Sphinx's parallel read
    starts first (``sphinx.util.parallel.make_chunks`` of the first ``total`` names, one per
    process) each hold their share of the costly ones. Sphinx starts the chunks after those
    in no fixed order (from the last, in Sphinx 9), and sorted, the notebooks would share one
    chunk, read by one process after the gallery's examples are done: about 20-40 s of an
    idle core.

    >>> _deal(["n1", "n2", "n3", "n4"], list("abcdefgh"), 12, 2)
    ['n1', 'n3', 'a', 'b', 'c', 'd', 'n2', 'n4', 'e', 'f', 'g', 'h']
    """
    from sphinx.util.parallel import make_chunks

    size = len(make_chunks(range(total), processes)[0]) if total else 1
    rest = iter(cheap)
    out: list[str] = []
    for i in range(processes):
        hand = costly[i::processes]
        out += hand + list(itertools.islice(rest, max(0, size - len(hand))))
    return out + list(rest)


def _source(app: Any, docname: str, source: list[str]) -> None:
    """A gallery page is read once the examples have run: its text as they wrote it."""
    if _gallery_doc(docname):
        _RUNS.wait()
        if docname.startswith("gallery/generated/"):
            source[0] = (DOCS / f"{docname}.rst").read_text()


def _finish(app: Any, env: Any = None) -> None:
    _RUNS.wait()


def _files(stem: str) -> str:
    return f"gallery/generated/{FILES}/{stem}"


def _run_example(model: Path) -> str:
    """Run one example, write its outputs and figures; the page's rST text."""
    import aerovib
    from aerovib.report.figures import SYSTEM, render_figures
    from aerovib.report.output import write_outputs

    name = f"examples/{model.name}"
    try:
        run = aerovib.run(model)
        _keep_run(model, run)  # before the figures: as the run came, for the tests
        figures = render_figures(run, formats=("svg",))
    except Exception as error:
        raise ExtensionError(f"gallery: {name} failed: {error}", modname=__name__) from error
    failed = [f"{f.title}: {f.error}" for figs in figures.values() for f in figs if not f.ok]
    if failed:
        raise ExtensionError(f"gallery: {name}: figure not drawn: {'; '.join(failed)}")
    out = EXTRA / _files(model.stem)
    if out.exists():
        shutil.rmtree(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    write_outputs(run, out, figures=figures, figure_formats="svg")
    for source in _inputs(model):
        target = out / source.relative_to(EXAMPLES)
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(source, target)
    shown = _key_figures(figures, SYSTEM, len(run.analyses))
    folder = GENERATED / "figures" / model.stem
    if folder.exists():
        shutil.rmtree(folder)
    folder.mkdir(parents=True)
    for n, fig in enumerate(shown, 1):
        (folder / f"{n}.svg").write_text(_standalone(fig.svg))
    return _page(model, run, [f.title for f in shown])


def _key_figures(figures: dict, system: str, count: int) -> list:
    """The first figure of each analysis (the system's first when it has none), each once,
    at most :data:`KEY_FIGURES`."""
    order = [i for i in range(count) if figures.get(i)] or [system]
    picked, seen = [], set()
    for key in order:
        for fig in figures.get(key, ())[:1]:
            if fig.svg not in seen:
                seen.add(fig.svg)
                picked.append(fig)
    if len(picked) < 2:  # one analysis: its other figures (or the system's) too
        for fig in [f for key in (*order, system) for f in figures.get(key, ())]:
            if fig.svg not in seen and len(picked) < 3:
                seen.add(fig.svg)
                picked.append(fig)
    return picked[:KEY_FIGURES]


def _standalone(svg: str) -> str:
    return '<?xml version="1.0" encoding="utf-8" standalone="no"?>\n' + svg + "\n"


def _write_if_changed(path: Path, text: str) -> None:
    if not path.is_file() or path.read_text() != text:
        path.write_text(text)


# -- the pages ------------------------------------------------------------------------------


def description(model: Path, written: str = "") -> str:
    """The model's ``description``, else its opening comment (the examples' worked text),
    one line per indented line of the comment."""
    if written.strip():
        return " ".join(written.split())
    lines: list[str] = []
    item: tuple[str, int] | None = None  # in a list: ("dash", indent) or ("indent", indent)
    for line in model.read_text().splitlines():
        if not line.startswith("#"):
            break
        if line.startswith("#:"):  # a directive (#:schema), not text
            continue
        text = line[1:]
        indent = len(text) - len(text.lstrip())
        new = not lines
        if text.lstrip().startswith("- "):
            new, item = True, ("dash", indent)
        elif indent <= 1:
            new, item = new or item is not None, None
        elif item is None or (item[0] == "indent" and indent <= item[1]):
            new, item = True, ("indent", indent)
        if new:
            lines.append(text.strip())
        else:
            lines[-1] += " " + text.strip()
    return "\n".join(" ".join(line.split()) for line in lines if line.strip())


def answers(run: Any) -> list[tuple[str, str, list[Any]]]:
    """The report's answers box: (section id, heading, answers) per section that has any."""
    from aerovib.report.html import analysis_label
    from aerovib.report.tables import headline, list_tables

    sections = [("system", f"System: {run.model.system_kind}", run.properties)]
    sections += [
        (f"analysis-{i + 1}", analysis_label(i, a.kind), a.result)
        for i, a in enumerate(run.analyses)
    ]
    found = [(sid, heading, headline(r, sid, list_tables(r, sid))) for sid, heading, r in sections]
    later = {(a.key, a.text) for _, _, given in found[1:] for a in given}
    found[0] = (found[0][0], found[0][1], [a for a in found[0][2] if (a.key, a.text) not in later])
    return [entry for entry in found if entry[2]]


def _rst(text: str) -> str:
    """Text safe in an rST paragraph or title (every markup character escaped)."""
    return re.sub(r"([\\`*_|<>\[\]:#=\-+.!~^'\"])", r"\\\1", " ".join(str(text).split()))


def _raw(html_text: str) -> str:
    body = "\n".join(f"   {line}" for line in html_text.splitlines())
    return f".. raw:: html\n\n{body}\n"


def _page(model: Path, run: Any, captions: list[str]) -> str:
    stem = model.stem
    title = run.model.title or stem
    files = f"{FILES}/{stem}"
    links = " · ".join(
        f'<a class="reference internal" href="{files}/{target}">{label}</a>'
        for target, label in (
            ("report.html", "the full report"),
            (model.name, f"the model file ({model.name})"),
            ("results.json", "results.json"),
        )
    )
    parts = [
        f".. _gallery-{stem}:\n",
        f"{_rst(title)}\n{'=' * len(_rst(title))}\n",
    ]
    text = html.escape(description(model, run.model.description)).replace("\n", "<br>\n")
    head = [f'<p class="aerovib-description">{text}</p>']
    if run.model.reference:
        head.append(
            f'<p class="aerovib-reference"><strong>Source:</strong> '
            f"{html.escape(run.model.reference)}</p>"
        )
    head.append(f'<p class="aerovib-links">Open {links}.</p>')
    if "[sweep]" in model.read_text():
        head.append(
            "<p>This model defines a <code>[sweep]</code>: here its base point runs; "
            f"<code>aerovib sweep examples/{html.escape(model.name)}</code> runs the study.</p>"
        )
    parts.append(_raw("\n".join(head)))
    parts.append(f"Answers\n-------\n\n{_raw(_answers_table(run, files))}")
    if captions:
        parts.append("Figures\n-------\n")
        for n, caption in enumerate(captions, 1):
            parts.append(
                f".. figure:: figures/{stem}/{n}.svg\n   :alt: {' '.join(caption.split())}\n"
                f"   :width: 100%\n\n   {_rst(caption)}\n"
            )
    parts.append(
        "Model file\n----------\n\n"
        f".. literalinclude:: ../../../examples/{model.name}\n   :language: toml\n\n"
        f"Run it with ``aerovib run examples/{model.name}`` or, in Python, "
        f'``aerovib.run("examples/{model.name}")``.\n'
    )
    return "\n".join(parts)


def _answers_table(run: Any, files: str) -> str:
    rows = []
    for _, heading, given in answers(run):
        for a in given:
            symbol = f'<span class="aerovib-symbol">{a.symbol}</span> ' if a.symbol else ""
            rows.append(
                f'<tr title="{html.escape(a.doc)}"><td>{html.escape(heading)}</td>'
                f"<td>{symbol}<code>{html.escape(a.key)}</code></td>"
                f'<td><a href="{files}/report.html{html.escape(a.href)}">'
                f"{html.escape(a.text)}</a></td></tr>"
            )
    if not rows:
        return "<p>This model's results are tables and figures (see the report).</p>"
    return (
        '<table class="table aerovib-answers"><thead><tr><th>Section</th><th>Answer</th>'
        "<th>Value</th></tr></thead><tbody>\n" + "\n".join(rows) + "\n</tbody></table>"
    )


# -- the index ------------------------------------------------------------------------------

_CSS = """<style>
.aerovib-gallery-grid{display:grid;grid-template-columns:repeat(auto-fill,minmax(12rem,1fr));
gap:1rem;margin:1rem 0 2rem}
.aerovib-gallery-card{border:1px solid var(--pst-color-border,#ccc);border-radius:.4rem;
padding:.5rem;font-size:.9rem}
.aerovib-gallery-card img{width:100%;height:auto}
.aerovib-gallery-card p{margin:.3rem 0 0}
</style>"""


class GalleryDirective(Directive):
    """``aerovib-gallery``: every example by topic, each a thumbnail and its title."""

    has_content = False

    def run(self) -> list[nodes.Node]:
        env = self.state.document.settings.env
        builder = env.app.builder
        listed = topic_of()
        groups: dict[str, list[str]] = {t: list(s) for t, (_, _, s) in TOPICS.items()}
        groups[OTHER[0]] = [m.stem for m in examples() if m.stem not in listed]
        present = {m.stem for m in examples()}
        titles = {**{t: (h, b) for t, (h, b, _) in TOPICS.items()}, OTHER[0]: OTHER[1:]}
        out: list[nodes.Node] = [nodes.raw("", _CSS, format="html")]
        for topic, stems in groups.items():
            stems = [s for s in stems if s in present]
            if not stems:
                continue
            heading, blurb = titles[topic]
            section = nodes.section(ids=[f"topic-{topic}"], names=[f"topic-{topic}"])
            section += nodes.title(text=heading)
            section += nodes.paragraph(text=blurb)
            grid = nodes.container(classes=["aerovib-gallery-grid"])
            for stem in stems:
                grid += self._card(env, builder, stem)
            section += grid
            out.append(section)
        return out

    def _card(self, env: Any, builder: Any, stem: str) -> nodes.Node:
        target = f"gallery/generated/{stem}"
        uri = builder.get_relative_uri(env.docname, target)
        env.note_dependency(str(GENERATED / f"{stem}.rst"))
        text = _title_of(stem)
        card = nodes.container(classes=["aerovib-gallery-card"])
        thumb = GENERATED / "figures" / stem / "1.svg"
        if thumb.is_file():
            link = nodes.reference("", "", internal=True, refuri=uri)
            link += nodes.image(uri=f"generated/figures/{stem}/1.svg", alt=text)
            card += link
        para = nodes.paragraph()
        para += nodes.reference("", text, internal=True, refuri=uri)
        card += para
        return card


def _title_of(stem: str) -> str:
    page = GENERATED / f"{stem}.rst"
    if page.is_file():
        lines = page.read_text().splitlines()
        for line, under in itertools.pairwise(lines):
            if under and set(under) == {"="} and line:
                return re.sub(r"\\(.)", r"\1", line)
    return stem


def _extra_path(app: Any, config: Any) -> None:
    EXTRA.mkdir(parents=True, exist_ok=True)
    config.html_extra_path = [*config.html_extra_path, str(EXTRA)]


def setup(app: Any) -> dict[str, Any]:
    app.add_config_value("aerovib_sources", "", "env")  # a new digest reads every page again
    app.connect("config-inited", _extra_path)
    app.connect("builder-inited", generate)
    app.connect("env-before-read-docs", _order)
    app.connect("source-read", _source)
    app.connect("env-updated", _finish)
    app.add_directive("aerovib-gallery", GalleryDirective)
    return {"version": "1", "parallel_read_safe": True, "parallel_write_safe": True}
