"""The commands of ``aerovib`` and their options, declared with typer (see :mod:`aerovib.cli`
for the exit codes and for ``check``'s path without typer).

rich is imported when something is first shown (a status line, a table), not with the
commands.
"""

from __future__ import annotations

import functools
import shlex
import shutil
import signal
import sys
import tomllib
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer

from ..errors import AnalysisError, ModelError, OutputError, Problem
from . import check_models, echo, examples_dir, set_limits, terminal_text

try:  # typer >= 0.17 carries its own copy of click
    from typer._click.exceptions import UsageError
except ImportError:  # pragma: no cover - older typer on click
    from click.exceptions import UsageError

if TYPE_CHECKING:
    from rich.console import Console
    from rich.text import Text

# rich_markup_mode=None: help is plain text (rich markup would eat "[sweep]"), flags show
# no type; completion: --install-completion / --show-completion
app = typer.Typer(
    add_completion=True,
    rich_markup_mode=None,
    no_args_is_help=True,
    pretty_exceptions_enable=False,
    help="aerovib: mechanical vibration and aeroelasticity from model files.",
)


@functools.cache
def console() -> Console:
    """The terminal, through rich (imported on first use)."""
    from rich.console import Console

    return Console()


@functools.cache
def status_console() -> Console:
    """Standard error, through rich: status lines and progress bars."""
    from rich.console import Console

    return Console(stderr=True, highlight=False)


def _plain(value: object, style: str = "") -> Text:
    """User text for rich: escaped control characters, no markup."""
    from rich.text import Text

    return Text(terminal_text(value), style=style)


def _table(title: object = None, *columns: str, **options: Any) -> Any:
    from rich.table import Table

    return Table(*columns, title=None if title is None else _plain(title), **options)


AllowOption = Annotated[
    list[Path] | None,
    typer.Option(
        "--allow-path",
        metavar="DIR",
        help="Let the model read data files in DIR too (besides its own folder); repeatable.",
    ),
]
SetOption = Annotated[
    list[str] | None,
    typer.Option(
        "--set",
        metavar="KEY=VALUE",
        help=(
            'Override a value of the model file, e.g. --set system.mass="2 kg" or '
            "--set analysis.0.n_modes=5 (a dotted TOML key, arrays from 0; the value a TOML "
            "value or text); repeatable."
        ),
    ),
]
QuietOption = Annotated[
    bool, typer.Option("--quiet", "-q", help="Print nothing but errors (the files are written).")
]


def _version(flag: bool) -> None:
    if flag:
        from .. import __version__

        echo(f"aerovib {__version__}")
        raise typer.Exit()


@app.callback()
def _main(
    version: Annotated[
        bool, typer.Option("--version", callback=_version, is_eager=True, help="Show the version.")
    ] = False,
) -> None:
    """aerovib: mechanical vibration and aeroelasticity from model files."""


FiguresOption = Annotated[
    str,
    typer.Option(
        "--figures",
        metavar="FORMAT",
        help="both (SVG in the page and figures/*.png, the default), svg, png or none.",
    ),
]


MemoryOption = Annotated[
    str | None,
    typer.Option(
        "--max-memory",
        metavar="SIZE",
        help="Refuse analyses estimated to need more memory, e.g. 8GB (default: half the RAM).",
    ),
]


ModelArgument = Annotated[Path, typer.Argument(metavar="MODEL", help="The model file (TOML).")]


@app.command()
def run(
    model: ModelArgument,
    out: Annotated[
        Path | None,
        typer.Option("--out", metavar="DIR", help="Output folder (default out/<model-stem>/)."),
    ] = None,
    json: Annotated[
        bool,
        typer.Option("--json", help="Print only the results JSON (arrays.npz named by its path)."),
    ] = False,
    quiet: QuietOption = False,
    figures: FiguresOption = "both",
    allow_path: AllowOption = None,
    max_memory: MemoryOption = None,
    set_: SetOption = None,
) -> None:
    """Run every analysis of MODEL; write results.json, report.html and figures/.

    Each analysis is named "1. flutter" as in the report; a line on stderr says when it is
    done and how long it took.
    """
    from ..model.loader import load
    from ..model.loader import run as run_model
    from ..report.figure_process import START_AFTER, start_after
    from ..report.output import check_out_dir, saved_formats, write_json_only, write_outputs

    _check_choice(figures, "--figures", ("both", "svg", "png", "none"), model)
    shown = not (json or quiet)
    set_limits(max_memory, status_console() if shown else None)
    loaded = load(model, allow_paths=allow_path or (), overrides=set_ or ())
    out_dir = out if out is not None else Path("out") / model.stem
    if json:
        result = run_model(loaded)
        sys.stdout.write(_npz_named(write_json_only(result, out_dir), out_dir))
        return
    check_out_dir(out_dir)  # a wrong place is said before the analyses run
    with start_after(START_AFTER, saved_formats(figures)) as figure_process:
        if not shown:
            result = run_model(loaded)
            write_outputs(result, out_dir, figure_formats=figures, figure_process=figure_process())
            return
        from .status import AnalysisStatus

        with AnalysisStatus(status_console(), len(loaded.analyses)) as status:
            result = run_model(loaded, on_start=status.start, on_done=status.done)
        with status_console().status("writing the report"):
            written = write_outputs(
                result, out_dir, figure_formats=figures, figure_process=figure_process()
            )
    _print_summary(result)
    _wrote(out_dir / "report.html", f" and {len(written) - 1} more files")
    if loaded.sweep is not None:
        text = f"this model defines a [sweep]: run it with 'aerovib sweep {model}'"
        console().print(_plain(text))


def _npz_named(text: str, out_dir: Path) -> str:
    """The results JSON of ``--json`` with each array moved to arrays.npz named by its path
    (``out/beam/arrays.npz``, as the output folder was given); results.json, beside the
    file, keeps the bare name."""
    import json

    from ..report.output import ARRAYS

    if ARRAYS not in text:  # no array moved (the JSON names none)
        return text
    path = str(out_dir / ARRAYS)

    def named(node: Any) -> Any:
        if isinstance(node, dict):
            if node.get("npz") == ARRAYS and "name" in node:
                return {**node, "npz": path}
            return {key: named(value) for key, value in node.items()}
        if isinstance(node, list):
            return [named(value) for value in node]
        return node

    document = named(json.loads(text))
    return json.dumps(document, allow_nan=False, indent=1, ensure_ascii=False) + "\n"


@app.command()
def check(
    models: Annotated[
        list[Path],
        typer.Argument(
            metavar="MODEL", help="Model files (TOML); - reads one from standard input."
        ),
    ],
    allow_path: AllowOption = None,
    max_memory: MemoryOption = None,
    set_: SetOption = None,
) -> None:
    """Validate each MODEL without running it: every key, and each analysis's rules across
    keys. One line per model (ok) or per problem; exit 2 when any model fails."""
    code = check_models(models, allow_path, max_memory, set_)
    if code:
        raise typer.Exit(code)


@app.command()
def schema() -> None:
    """Print a JSON Schema of the model file, for editors: save it as aerovib.schema.json
    and start a model file with the line #:schema ./aerovib.schema.json (taplo, Even Better
    TOML)."""
    import json

    from ..model.file_schema import model_file_schema

    sys.stdout.write(json.dumps(model_file_schema(), indent=1, ensure_ascii=False) + "\n")


@app.command()
def sweep(
    model: Annotated[
        Path,
        typer.Argument(metavar="MODEL", help="The model file (TOML) with a [sweep] table."),
    ],
    out: Annotated[
        Path | None,
        typer.Option(
            "--out", metavar="DIR", help="Output folder (default out/<model-stem>/sweep/)."
        ),
    ] = None,
    backend: Annotated[
        str | None,
        typer.Option(
            "--backend", metavar="BACKEND", help="serial, processes (the default) or dask."
        ),
    ] = None,
    workers: Annotated[
        int | None,
        typer.Option("--workers", metavar="N", help="Processes or Dask workers (the cores)."),
    ] = None,
    scheduler: Annotated[
        str | None,
        typer.Option(
            "--scheduler",
            metavar="ADDRESS",
            help="Address of a running Dask scheduler (backend dask).",
        ),
    ] = None,
    resume: Annotated[
        bool, typer.Option("--resume", help="Compute only the points missing from DIR.")
    ] = False,
    overwrite: Annotated[
        bool,
        typer.Option("--overwrite", help="Start again over the records already in DIR."),
    ] = False,
    records_format: Annotated[
        str | None,
        typer.Option(
            "--format",
            metavar="FORMAT",
            help="Records as jsonl (DIR/sweep.jsonl, the default) or parquet.",
        ),
    ] = None,
    quiet: QuietOption = False,
    allow_path: AllowOption = None,
    max_memory: MemoryOption = None,
) -> None:
    """Run the [sweep] of MODEL: DIR/sweep.jsonl as points finish, then DIR/report.html."""
    from ..model.loader import load
    from ..sweeps import check_scheduler, default_out, spec_of
    from ..sweeps.run import read_records, run_sweep
    from ..sweeps.store import stored_format, where

    if workers is not None and workers < 1:
        raise ModelError(Problem("--workers", f"must be at least 1 (got {workers})"), str(model))
    set_limits(max_memory)  # the sweep's own bar shows the progress
    loaded = load(model, allow_paths=allow_path or ())
    if loaded.sweep is None:
        text = "is required by 'aerovib sweep': a table with [[sweep.parameter]] tables"
        raise ModelError(Problem("[sweep]", text), file=str(model))
    if scheduler is not None and backend is None:
        backend = "dask"
    spec = spec_of(
        loaded, backend=backend, workers=workers, scheduler=scheduler, format=records_format
    )
    out_dir = out if out is not None else default_out(model)
    _check_sweep_folder(out_dir, model, resume, overwrite)
    if spec.backend == "dask" and spec.scheduler is not None:
        check_scheduler(spec.scheduler, source=str(model))  # before anything is written
    signal.signal(signal.SIGTERM, _interrupt)  # a polite kill stops like Ctrl-C
    try:
        result = run_sweep(loaded, spec, out=out_dir, resume=resume, progress=not quiet)
    except KeyboardInterrupt:
        done = len(read_records(out_dir))
        stored = where(out_dir, stored_format(out_dir) or spec.format or "jsonl")
        again = ["aerovib", "sweep", str(model), "--out", str(out_dir)]
        for flag, given in (
            ("--backend", backend),
            ("--workers", workers),
            ("--scheduler", scheduler),
            ("--format", records_format),
        ):
            if given is not None:
                again += [flag, str(given)]
        for folder in allow_path or ():
            again += ["--allow-path", str(folder)]
        again.append("--resume")
        echo(
            f"interrupted: {done:,} of {spec.size:,} points are in {stored}; "
            f"'{shlex.join(again)}' computes the rest",
            err=True,
        )
        raise typer.Exit(130) from None
    if quiet:
        result.write_report(out_dir)
    else:
        with status_console().status("writing the report"):
            result.write_report(out_dir)
        table = _table(f"sweep of {loaded.title}", show_header=False)
        for key, text, _ in result.summary():
            table.add_row(_plain(key), _plain(text))
        console().print(table)
        _wrote(out_dir / "report.html", f" and {where(out_dir, result.format)}")
    if result.succeeded == 0:
        raise AnalysisError(f"every point failed; the first: {result.failed[0]['error']}")


def _check_sweep_folder(out: Path, model: Path, resume: bool, overwrite: bool) -> None:
    """Refuse a sweep folder that cannot be written, or whose records would be lost."""
    from ..sweeps.run import DEFINITION
    from ..sweeps.store import PARTS, RECORDS, stored_format

    for parent in (out, *out.parents):
        if parent.exists() and not parent.is_dir():
            raise OutputError(f"{parent}: is a file, where the sweep's folder goes", 2)
    for name, folder in ((RECORDS, False), (DEFINITION, False), (PARTS, True)):
        entry = out / name
        if entry.exists() and entry.is_dir() != folder:
            what = "a folder" if entry.is_dir() else "a file"
            raise OutputError(f"{entry}: is {what}, where the sweep's {name} goes", 2)
    if resume and overwrite:
        text = "give --resume (go on) or --overwrite (start again), not both"
        raise ModelError(Problem("--overwrite", text), file=str(model))
    if not resume and not overwrite and out.is_dir() and stored_format(out) is not None:
        text = (
            f"{out} holds the records of a sweep: give --resume to compute only the points "
            "missing, or --overwrite to start again"
        )
        raise ModelError(Problem("--out", text), file=str(model))


def _interrupt(signum: int, frame: object) -> None:
    raise KeyboardInterrupt


def _check_choice(value: str, option: str, choices: tuple[str, ...], source: Path) -> None:
    if value not in choices:
        text = f"must be one of {', '.join(choices)} (got {value!r})"
        raise ModelError(Problem(option, text), file=str(source))


def _wrote(path: Path, rest: str) -> None:
    from rich.text import Text

    console().print(Text.assemble(("wrote", "green"), " ", _plain(path), _plain(rest)))


@app.command()
def examples(
    name: Annotated[
        str | None, typer.Argument(metavar="NAME", help="Copy this example out.")
    ] = None,
    dest: Annotated[
        Path, typer.Option("--dest", metavar="DIR", help="Folder to copy into.")
    ] = Path("."),
    kind: Annotated[
        str | None,
        typer.Option(
            "--kind",
            metavar="KIND",
            help="List only the examples with this system or analysis kind (e.g. flutter).",
        ),
    ] = None,
    json: Annotated[
        bool,
        typer.Option(
            "--json", help="List as JSON: name, title, system, analyses and path of each."
        ),
    ] = False,
) -> None:
    """List the shipped examples, or copy one (and its data files) to DEST."""
    folder = examples_dir()
    files = sorted(folder.glob("*.toml"))
    if name is None:
        _list_examples(files, kind, json)
        return
    stem = name.removesuffix(".toml")
    names = [f.stem for f in files]
    if stem not in names:  # only a shipped example: never a path out of the folder
        from ..schema import suggest

        raise ModelError(f"no example named {name!r}{suggest(stem, names)}; see 'aerovib examples'")
    source = folder / f"{stem}.toml"
    dest.mkdir(parents=True, exist_ok=True)
    copied = [shutil.copy2(source, dest / source.name)]
    data = folder / stem
    if data.is_dir() and not data.is_symlink():  # data files it reads, in a folder of its name
        copied.append(shutil.copytree(data, dest / stem, dirs_exist_ok=True))
    for path in copied:
        echo(f"copied {path}")


def _list_examples(files: list[Path], kind: str | None, as_json: bool) -> None:
    """The examples (those with ``kind`` as their system or an analysis kind), as a table
    or as JSON."""
    entries = [_example(path) for path in files]
    if kind is not None:
        from ..model.registry import ANALYSES, SYSTEMS

        kinds = {*SYSTEMS, *(name for table in ANALYSES.values() for name in table)}
        if kind not in kinds:
            from ..schema import suggest

            text = f"unknown kind {kind!r}{suggest(kind, kinds)}; a system or analysis kind"
            raise ModelError(Problem("--kind", text))
        entries = [e for e in entries if kind == e["system"] or kind in e["analyses"]]
    if as_json:
        import json

        sys.stdout.write(json.dumps(entries, indent=1, ensure_ascii=False) + "\n")
        return
    if not entries:
        echo(f"no example has the kind {kind!r}")
        return
    from rich.table import Column

    name = Column("example", no_wrap=True)  # names in full: 'aerovib examples NAME' copies
    table = _table(None, name, "title", "analyses", box=None, header_style="bold")
    for entry in entries:
        analyses = ", ".join(dict.fromkeys(entry["analyses"]))  # each kind once
        table.add_row(_plain(entry["name"]), _plain(entry["title"]), _plain(analyses))
    console().print(table)


def _example(path: Path) -> dict[str, Any]:
    """What ``aerovib examples`` lists of one example (read as TOML, not validated)."""
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, tomllib.TOMLDecodeError):
        data = {}
    model, system = data.get("model", {}), data.get("system", {})
    tables = data.get("analysis", [])
    return {
        "name": path.stem,
        "title": str(model.get("title", "")) if isinstance(model, dict) else "",
        "system": str(system.get("kind", "")) if isinstance(system, dict) else "",
        "analyses": [str(t.get("kind", "")) for t in tables if isinstance(t, dict)]
        if isinstance(tables, list)
        else [],
        "path": str(path),
    }


identify_app = typer.Typer(
    no_args_is_help=True,
    help="Identify natural frequencies and damping from measured data: one mode from a decay "
    "or FRF (decay, frf), or several from FRFs (modes).",
)
app.add_typer(identify_app, name="identify")

from .modes import modes_app  # noqa: E402  (the modes commands, in their own module)

app.add_typer(modes_app, name="modes")

OutOption = Annotated[
    Path | None,
    typer.Option("--out", metavar="DIR", help="Output folder (default out/<data-stem>/)."),
]
JsonOption = Annotated[bool, typer.Option("--json", help="Print only the results JSON.")]
BandStartOption = Annotated[
    str | None, typer.Option("--frequency-min", metavar="F", help="Band start, e.g. '2 Hz'.")
]
BandEndOption = Annotated[
    str | None, typer.Option("--frequency-max", metavar="F", help="Band end, e.g. '60 Hz'.")
]


@identify_app.command("decay")
def identify_decay(
    data: Annotated[
        Path,
        typer.Argument(metavar="DATA", help="CSV with columns time [s], displacement [m]."),
    ],
    mass: Annotated[
        str | None,
        typer.Option(
            "--mass", metavar="MASS", help="Known mass, e.g. '2 kg': gives stiffness and damping."
        ),
    ] = None,
    cycles: Annotated[
        int | None,
        typer.Option("--cycles", metavar="N", help="Cycles for the log decrement (at least 1)."),
    ] = None,
    out: OutOption = None,
    json: JsonOption = False,
    quiet: QuietOption = False,
    figures: FiguresOption = "both",
) -> None:
    """Free decay: log decrement and a least-squares fit of a damped cosine (Rao 2.6)."""
    if cycles is not None and cycles < 1:
        raise ModelError(Problem("--cycles", f"must be at least 1 (got {cycles})"), str(data))
    from ..model.identification import identification_run

    _identify(
        lambda: identification_run(data, "decay", mass=mass, cycles=cycles),
        data,
        out,
        json,
        quiet,
        figures,
    )


@identify_app.command("frf")
def identify_frf(
    data: Annotated[
        Path,
        typer.Argument(
            metavar="DATA",
            help="CSV with frequency_hz or frequency_rad_s, magnitude [m/N], optional phase [rad].",
        ),
    ],
    out: OutOption = None,
    json: JsonOption = False,
    quiet: QuietOption = False,
    figures: FiguresOption = "both",
) -> None:
    """Receptance FRF: half-power points and a least-squares fit of 1/(k - m w^2 + i c w)."""
    from ..model.identification import identification_run

    _identify(lambda: identification_run(data, "frf"), data, out, json, quiet, figures)


@identify_app.command("modes")
def identify_modes_command(
    data: Annotated[
        Path,
        typer.Argument(
            metavar="DATA",
            help="FRFs: CSV with units in its headers (Frequency (Hz), Real [g/N], ...), a "
            "universal file (.uff/.unv, dataset 58) or .mat (frequency_hz, H).",
        ),
    ],
    kind: Annotated[
        str | None,
        typer.Option(
            "--kind",
            metavar="KIND",
            help="receptance, mobility or accelerance, where the file states no unit.",
        ),
    ] = None,
    frequency_min: BandStartOption = None,
    frequency_max: BandEndOption = None,
    max_order: Annotated[
        int | None,
        typer.Option("--max-order", metavar="N", help="Highest LSCF model order (default 40)."),
    ] = None,
    pole: Annotated[
        list[str] | None,
        typer.Option("--pole", metavar="F", help="Take the stable pole nearest F (repeatable)."),
    ] = None,
    reference: Annotated[
        str | None,
        typer.Option("--reference", metavar="NAME", help="The driving-point response."),
    ] = None,
    out: OutOption = None,
    json: JsonOption = False,
    quiet: QuietOption = False,
    figures: FiguresOption = "both",
) -> None:
    """Several modes: LSCF stabilization diagram, then LSFD shapes (Peeters et al. 2004)."""
    from ..model.identification import modes_run

    settings = {
        "frf_kind": kind,
        "frequency_min": frequency_min,
        "frequency_max": frequency_max,
        "max_order": max_order,
        "poles": pole or None,
        "reference": reference,
    }
    options = {
        "frf_kind": "--kind",
        "poles": "--pole",
        "max_order": "--max-order",
        "frequency_min": "--frequency-min",
        "frequency_max": "--frequency-max",
        "reference": "--reference",
    }
    _identify_modes(lambda: modes_run(data, **settings), options, data, out, json, quiet, figures)


@identify_app.command("ambient")
def identify_ambient_command(
    data: Annotated[
        Path,
        typer.Argument(
            metavar="DATA",
            help="Ambient responses: CSV with units in its headers, a time column "
            "(Time [s]) and one column per channel.",
        ),
    ],
    sample_rate: Annotated[
        str | None,
        typer.Option("--sample-rate", metavar="F", help="For a file without a time column."),
    ] = None,
    frequency_min: BandStartOption = None,
    frequency_max: BandEndOption = None,
    max_order: Annotated[
        int | None,
        typer.Option("--max-order", metavar="N", help="Highest SSI model order (default 40)."),
    ] = None,
    block_rows: Annotated[
        int | None,
        typer.Option("--block-rows", metavar="I", help="Block rows of the Toeplitz matrix."),
    ] = None,
    channel: Annotated[
        list[str] | None,
        typer.Option("--channel", metavar="NAME", help="Use this channel (repeatable)."),
    ] = None,
    blocks: Annotated[
        int | None,
        typer.Option("--blocks", metavar="N", help="Blocks behind the standard errors."),
    ] = None,
    out: OutOption = None,
    json: JsonOption = False,
    quiet: QuietOption = False,
    figures: FiguresOption = "both",
) -> None:
    """Operational modes from ambient responses: SSI-COV (Peeters & De Roeck 1999)."""
    from ..model.identification import ambient_run

    settings = {
        "sample_rate": sample_rate,
        "frequency_min": frequency_min,
        "frequency_max": frequency_max,
        "max_order": max_order,
        "block_rows": block_rows,
        "channels": channel or None,
        "blocks": blocks,
    }
    options = {
        "sample_rate": "--sample-rate",
        "blocks": "--blocks",
        "frequency_min": "--frequency-min",
        "frequency_max": "--frequency-max",
        "max_order": "--max-order",
        "block_rows": "--block-rows",
        "channels": "--channel",
    }
    _identify_modes(lambda: ambient_run(data, **settings), options, data, out, json, quiet, figures)


def _identify_modes(
    identified: Callable[[], Any],
    options: dict[str, str],
    data: Path,
    out: Path | None,
    json: bool,
    quiet: bool,
    figures: str,
) -> None:
    """:func:`_identify` for several modes: with ``--json`` the modes themselves (one entry
    per stable pole, by frequency); a bad setting named by the option that set it."""
    try:
        if json:
            import json as json_module

            found = identified().analyses[0].result
            sys.stdout.write(json_module.dumps(found.to_dict(), indent=1) + "\n")
            return
        _identify(identified, data, out, json, quiet, figures)
    except ModelError as error:
        raise ModelError(
            [Problem(_option(p.key, options), p.message) for p in error.problems], str(data)
        ) from None


def _option(key: str, options: dict[str, str]) -> str:
    """A model-file key as the option that set it (``[analysis.0].max_order`` ->
    ``--max-order``); other keys (the data file's own) as they are."""
    return options.get(key.rpartition(".")[2].rpartition("]")[2], key) if key else key


def _identify(
    identified: Callable[[], Any],
    data: Path,
    out: Path | None,
    json: bool,
    quiet: bool,
    figures: str,
) -> None:
    """Run ``identified()`` (a RunResult of the data) and write or print it as ``run`` does."""
    from ..report.output import check_out_dir, write_json_only, write_outputs

    _check_choice(figures, "--figures", ("both", "svg", "png", "none"), data)
    out_dir = out if out is not None else Path("out") / data.stem
    if not json:
        check_out_dir(out_dir)
    result = identified()
    if json:
        sys.stdout.write(_npz_named(write_json_only(result, out_dir), out_dir))
        return
    if quiet:
        write_outputs(result, out_dir, figure_formats=figures)
        return
    with status_console().status("writing the report"):
        written = write_outputs(result, out_dir, figure_formats=figures)
    _print_summary(result)
    _wrote(out_dir / "report.html", f" and {len(written) - 1} more files")


def _print_summary(result: Any) -> None:
    title = f"{result.model.title}: {result.model.system_kind}"
    table = _table(title, show_header=False)
    for key, text, _ in result.properties.summary():
        table.add_row(_plain(key), _plain(text))
    console().print(table)
    from .status import analysis_label

    for i, a in enumerate(result.analyses):
        rows = a.result.summary()
        if rows:
            t = _table(analysis_label(i, a.kind), show_header=False)
            for key, text, _ in rows:
                t.add_row(_plain(key), _plain(text))
            console().print(t)


def run_app() -> int:
    """Parse the command line with typer and run the command: its exit code. A command line
    typer refuses raises :class:`~aerovib.cli.CommandLineError` (one line naming the command
    and ``--help``); Ctrl-C at a prompt raises KeyboardInterrupt."""
    from . import CommandLineError

    try:
        code = app(prog_name="aerovib", standalone_mode=False)  # typer.Exit's code, or None
    except UsageError as error:
        where = error.ctx.command_path if error.ctx is not None else "aerovib"
        text = f"{where}: {error.format_message()} (see '{where} --help')"
        raise CommandLineError(text) from None
    except typer.Abort:
        raise KeyboardInterrupt from None
    return code if isinstance(code, int) else 0
