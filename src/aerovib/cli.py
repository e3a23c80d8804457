"""The ``aerovib`` command: run, check, sweep and list model files.

Exit codes: 0 success; 2 invalid input (the message names the file, the key and the rule);
3 an analysis found no answer; 1 only for bugs; 130 a sweep interrupted (Ctrl-C, SIGTERM).
"""

from __future__ import annotations

import shutil
import signal
import sys
import tomllib
import traceback
from pathlib import Path
from typing import Annotated

import typer
from rich.console import Console
from rich.table import Table

from . import __version__
from .errors import AnalysisError, ModelError, Problem

EXIT_BAD_INPUT = 2
EXIT_ANALYSIS_FAILED = 3

app = typer.Typer(
    add_completion=False,
    no_args_is_help=True,
    pretty_exceptions_enable=False,
    help="aerovib: mechanical vibration and aeroelasticity from model files.",
)
console = Console()


def _version(flag: bool) -> None:
    if flag:
        typer.echo(f"aerovib {__version__}")
        raise typer.Exit()


@app.callback()
def _main(
    version: Annotated[
        bool, typer.Option("--version", callback=_version, is_eager=True, help="Show the version.")
    ] = False,
) -> None:
    """aerovib: mechanical vibration and aeroelasticity from model files."""


MemoryOption = Annotated[
    str | None,
    typer.Option(
        "--max-memory",
        help="Refuse analyses estimated to need more memory, e.g. 8GB (default: half the RAM).",
    ),
]


def _limits(max_memory: str | None, progress: bool = True) -> None:
    from . import budget

    if max_memory is not None:
        budget.set_max_memory(max_memory)
    budget.set_progress(progress, console if progress else None)


@app.command()
def run(
    model: Annotated[Path, typer.Argument(help="The model file (TOML).")],
    out: Annotated[
        Path | None, typer.Option("--out", help="Output folder (default out/<model-stem>/).")
    ] = None,
    json: Annotated[bool, typer.Option("--json", help="Print only the results JSON.")] = False,
    max_memory: MemoryOption = None,
) -> None:
    """Run every analysis of MODEL; write results.json, report.html and figures/."""
    from .model.loader import load
    from .model.loader import run as run_model
    from .report.output import write_json_only, write_outputs

    _limits(max_memory, progress=not json)
    loaded = load(model)
    out_dir = out if out is not None else Path("out") / model.stem
    if json:
        result = run_model(loaded)
        sys.stdout.write(write_json_only(result, out_dir) + "\n")
        return
    with console.status(f"running {len(loaded.analyses)} analyses of {model}"):
        result = run_model(loaded)
    with console.status("writing the report"):
        written = write_outputs(result, out_dir)
    _print_summary(result)
    console.print(f"[green]wrote[/] {out_dir / 'report.html'} and {len(written) - 1} more files")
    if loaded.sweep is not None:
        text = f"this model defines a [sweep]: run it with 'aerovib sweep {model}'"
        console.print(text, markup=False)


@app.command()
def check(
    model: Annotated[Path, typer.Argument(help="The model file (TOML).")],
    max_memory: MemoryOption = None,
) -> None:
    """Validate MODEL without running it: every key, and each analysis's rules across keys."""
    from .model.loader import load

    _limits(max_memory, progress=False)
    loaded = load(model)
    n = len(loaded.analyses)
    swept = ""
    if loaded.sweep is not None:
        from .sweep import spec_of

        swept = f", a sweep of {spec_of(loaded).size:,} points"
    typer.echo(
        f"{model}: ok ({loaded.system_kind} system, {n} analys{'is' if n == 1 else 'es'}{swept})"
    )


@app.command()
def sweep(
    model: Annotated[Path, typer.Argument(help="The model file (TOML) with a [sweep] table.")],
    out: Annotated[
        Path | None, typer.Option("--out", help="Output folder (default out/<model-stem>/sweep/).")
    ] = None,
    backend: Annotated[
        str | None, typer.Option("--backend", help="serial, processes (the default) or dask.")
    ] = None,
    workers: Annotated[
        int | None, typer.Option("--workers", min=1, help="Processes or Dask workers (the cores).")
    ] = None,
    scheduler: Annotated[
        str | None,
        typer.Option("--scheduler", help="Address of a running Dask scheduler (backend dask)."),
    ] = None,
    resume: Annotated[
        bool, typer.Option("--resume", help="Compute only the points missing from DIR.")
    ] = False,
    records_format: Annotated[
        str | None,
        typer.Option(
            "--format", help="Records as jsonl (DIR/sweep.jsonl, the default) or parquet."
        ),
    ] = None,
    max_memory: MemoryOption = None,
) -> None:
    """Run the [sweep] of MODEL: DIR/sweep.jsonl as points finish, then DIR/report.html."""
    from .model.loader import load
    from .sweep import default_out, spec_of
    from .sweep.run import read_records, run_sweep
    from .sweep.store import stored_format, where

    _limits(max_memory, progress=False)  # the sweep's own bar shows the progress
    loaded = load(model)
    if loaded.sweep is None:
        text = "is required by 'aerovib sweep': a table with [[sweep.parameter]] tables"
        raise ModelError(Problem("[sweep]", text), file=str(model))
    if scheduler is not None and backend is None:
        backend = "dask"
    spec = spec_of(
        loaded, backend=backend, workers=workers, scheduler=scheduler, format=records_format
    )
    out_dir = out if out is not None else default_out(model)
    signal.signal(signal.SIGTERM, _interrupt)  # a polite kill stops like Ctrl-C
    try:
        result = run_sweep(loaded, spec, out=out_dir, resume=resume, progress=True)
    except KeyboardInterrupt:
        done = len(read_records(out_dir))
        stored = where(out_dir, stored_format(out_dir) or spec.format or "jsonl")
        typer.echo(
            f"interrupted: {done:,} of {spec.size:,} points are in {stored}; "
            f"'aerovib sweep {model} --resume' computes the rest",
            err=True,
        )
        raise typer.Exit(130) from None
    with console.status("writing the report"):
        result.write_report(out_dir)
    table = Table(title=f"sweep of {loaded.title}", show_header=False)
    for key, text, _ in result.summary():
        table.add_row(key, text)
    console.print(table)
    console.print(f"[green]wrote[/] {out_dir / 'report.html'} and {where(out_dir, result.format)}")
    if result.succeeded == 0:
        raise AnalysisError(f"every point failed; the first: {result.failed[0]['error']}")


def _interrupt(signum: int, frame: object) -> None:
    raise KeyboardInterrupt


@app.command()
def examples(
    name: Annotated[str | None, typer.Argument(help="Copy this example out.")] = None,
    dest: Annotated[Path, typer.Option("--dest", help="Folder to copy into.")] = Path("."),
) -> None:
    """List the shipped examples, or copy one (and its data files) to DEST."""
    folder = examples_dir()
    files = sorted(folder.glob("*.toml"))
    if name is None:
        table = Table("example", "title", box=None, header_style="bold")
        for f in files:
            table.add_row(f.stem, _title(f))
        console.print(table)
        return
    stem = name.removesuffix(".toml")
    source = folder / f"{stem}.toml"
    if not source.exists():
        from .model.schema import suggest

        names = [f.stem for f in files]
        raise ModelError(f"no example named {name!r}{suggest(stem, names)}; see 'aerovib examples'")
    dest.mkdir(parents=True, exist_ok=True)
    copied = [shutil.copy2(source, dest / source.name)]
    data = folder / stem
    if data.is_dir():  # data files the example reads, kept in a folder of its name
        copied.append(shutil.copytree(data, dest / stem, dirs_exist_ok=True))
    for path in copied:
        typer.echo(f"copied {path}")


identify_app = typer.Typer(
    no_args_is_help=True,
    help="Identify natural frequency and damping from measured data (CSV with a header row).",
)
app.add_typer(identify_app, name="identify")

OutOption = Annotated[
    Path | None, typer.Option("--out", help="Output folder (default out/<data-stem>/).")
]
JsonOption = Annotated[bool, typer.Option("--json", help="Print only the results JSON.")]


@identify_app.command("decay")
def identify_decay(
    data: Annotated[Path, typer.Argument(help="CSV with columns time [s], displacement [m].")],
    mass: Annotated[
        str | None,
        typer.Option("--mass", help="Known mass, e.g. '2 kg': gives stiffness and damping."),
    ] = None,
    cycles: Annotated[
        int | None, typer.Option("--cycles", min=1, help="Cycles for the log decrement.")
    ] = None,
    out: OutOption = None,
    json: JsonOption = False,
) -> None:
    """Free decay: log decrement and a least-squares fit of a damped cosine (Rao 2.6)."""
    _identify("decay", data, out, json, mass=mass, cycles=cycles)


@identify_app.command("frf")
def identify_frf(
    data: Annotated[
        Path,
        typer.Argument(
            help="CSV with frequency_hz or frequency_rad_s, magnitude [m/N], optional phase [rad]."
        ),
    ],
    out: OutOption = None,
    json: JsonOption = False,
) -> None:
    """Receptance FRF: half-power points and a least-squares fit of 1/(k - m w^2 + i c w)."""
    _identify("frf", data, out, json)


def _identify(type: str, data: Path, out: Path | None, json: bool, **settings: object) -> None:
    from .report.output import write_json_only, write_outputs
    from .sdof.identify import identification_run

    result = identification_run(data, type, **settings)
    out_dir = out if out is not None else Path("out") / data.stem
    if json:
        sys.stdout.write(write_json_only(result, out_dir) + "\n")
        return
    with console.status("writing the report"):
        written = write_outputs(result, out_dir)
    _print_summary(result)
    console.print(f"[green]wrote[/] {out_dir / 'report.html'} and {len(written) - 1} more files")


def examples_dir() -> Path:
    """Where the examples are: inside the installed package, or the source tree's examples/."""
    packaged = Path(__file__).parent / "_examples"
    return packaged if packaged.is_dir() else Path(__file__).resolve().parents[2] / "examples"


def _title(path: Path) -> str:
    try:
        return str(
            tomllib.loads(path.read_text(encoding="utf-8")).get("model", {}).get("title", "")
        )
    except (OSError, tomllib.TOMLDecodeError):
        return ""


def _print_summary(result: object) -> None:
    table = Table(title=f"{result.model.title}: {result.model.system_kind}", show_header=False)
    for key, text, _ in result.properties.summary():
        table.add_row(key, text)
    console.print(table)
    for i, a in enumerate(result.analyses):
        rows = a.result.summary()
        if rows:
            t = Table(title=f"analysis {i}: {a.kind}", show_header=False)
            for key, text, _ in rows:
                t.add_row(key, text)
            console.print(t)


def main() -> None:
    """Entry point: run the app and map errors to exit codes (no traceback for bad input).

    Usage errors (a missing argument, an unknown option) are the command-line parser's own
    and exit with 2, like a bad model file.
    """
    try:
        app()  # standalone: exits itself on success, --help and usage errors
    except ModelError as error:
        typer.echo(str(error), err=True)
        sys.exit(EXIT_BAD_INPUT)
    except AnalysisError as error:
        typer.echo(f"analysis failed: {error}", err=True)
        sys.exit(EXIT_ANALYSIS_FAILED)
    except Exception as error:
        traceback.print_exc()
        typer.echo(
            f"aerovib {__version__}: internal error (a bug, please report it): {error}", err=True
        )
        sys.exit(1)


if __name__ == "__main__":  # pragma: no cover
    main()
