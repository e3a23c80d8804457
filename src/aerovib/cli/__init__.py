"""The ``aerovib`` command: run, check, sweep and list model files.

Exit codes: 0 success; 2 invalid input (the message names the file, the key and the rule;
also a wrong place for the outputs, such as a file where the output folder goes); 3 an
analysis found no answer; 1 an output folder the machine cannot write (a full disk, no
permission), said in one line, and bugs (with a traceback); 130 a sweep interrupted
(Ctrl-C, SIGTERM).

Everything printed that can come from the user (titles, keys, paths, values in messages)
goes through :func:`terminal_text`: control characters are shown escaped (an ``ESC``
sequence in a title cannot retitle, clear or recolour the terminal), and rich prints it as
plain text (``title = "[/]"`` is shown, not parsed as markup).

The commands and their options are declared with typer in :mod:`aerovib.cli.commands`.
``aerovib check MODEL...`` in its plain form (model files or ``-`` for standard input,
``--allow-path DIR``, ``--max-memory SIZE``, ``--set KEY=VALUE``) runs without it: checking a
model imports neither typer nor rich.
Any other command line, ``--help`` included, goes to typer.
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

from .. import __version__
from ..errors import AnalysisError, ModelError, OutputError
from ..model.examples import examples_dir
from ..numerics.collector import collect_less_often
from ..numerics.threads import let_idle_blas_threads_sleep

__all__ = [
    "EXIT_ANALYSIS_FAILED",
    "EXIT_BAD_INPUT",
    "check_model",
    "check_models",
    "examples_dir",
    "main",
]

EXIT_BAD_INPUT = 2
EXIT_ANALYSIS_FAILED = 3

_CONTROL = re.compile(r"[\x00-\x08\x0b-\x1f\x7f-\x9f\u202a-\u202e\u2066-\u2069]")


class CommandLineError(Exception):
    """A command line the parser refuses (a missing argument, an unknown option): exit 2."""


def terminal_text(value: object) -> str:
    """``value`` as text safe for a terminal: control characters (C0 but newline and tab,
    DEL, C1, and the bidirectional overrides that reorder what is shown) as escapes.

    >>> terminal_text("a\\x1b]0;owned\\x07b\\tc")
    'a\\\\x1b]0;owned\\\\x07b\\tc'
    """
    return _CONTROL.sub(_escape, str(value))


def _escape(match: re.Match[str]) -> str:
    code = ord(match.group())
    return f"\\x{code:02x}" if code < 0x100 else f"\\u{code:04x}"


def echo(value: object, err: bool = False) -> None:
    """Print user text, escaped (:func:`terminal_text`), on stdout or stderr."""
    print(terminal_text(value), file=sys.stderr if err else sys.stdout, flush=True)


def set_limits(max_memory: str | None, console: object | None = None) -> None:
    """The memory limit of the analyses, and their progress shown on ``console`` (None: no
    progress shown)."""
    from .. import budget

    if max_memory is not None:
        budget.set_max_memory(max_memory)
    budget.set_progress(console is not None, console)


STDIN = "-"
"""The model-file name that reads the model from standard input (``aerovib check -``)."""
STDIN_NAME = "<stdin>"
"""Standard input as named in messages."""


def check_model(
    model: Path, allow_path: list[Path] | None, overrides: list[str] | None = None
) -> None:
    """Validate MODEL (``-``: standard input) without running it, and say so in one line;
    a ModelError lists its problems."""
    from ..model.loader import load, loads

    if str(model) == STDIN:
        loaded = loads(
            _read_stdin(), STDIN_NAME, allow_paths=allow_path or (), overrides=overrides or ()
        )
    else:
        loaded = load(model, allow_paths=allow_path or (), overrides=overrides or ())
    n = len(loaded.analyses)
    swept = ""
    if loaded.sweep is not None:
        from ..sweeps import spec_of

        swept = f", a sweep of {spec_of(loaded).size:,} points"
    analyses = f"{n} analys{'is' if n == 1 else 'es'}"
    echo(f"{loaded.source}: ok ({loaded.system_kind} system, {analyses}{swept})")


def _read_stdin() -> str:
    """The model text on standard input (at most the size of a model file, UTF-8)."""
    from ..io.files import MAX_MODEL_BYTES, size_text

    data = sys.stdin.buffer.read(MAX_MODEL_BYTES + 1)
    if len(data) > MAX_MODEL_BYTES:
        raise ModelError(
            f"is over the limit of {size_text(MAX_MODEL_BYTES)} for a model file", STDIN_NAME
        )
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError:
        raise ModelError("is not UTF-8 text", file=STDIN_NAME) from None


def check_models(
    models: list[Path],
    allow_path: list[Path] | None,
    max_memory: str | None,
    overrides: list[str] | None = None,
) -> int:
    """``aerovib check``: each model's line (``ok`` on stdout, or one line per problem on
    stderr); the exit code, 2 when any model fails."""
    set_limits(max_memory)
    failed = False
    for model in models:
        try:
            check_model(model, allow_path, overrides)
        except ModelError as error:
            echo(error, err=True)
            failed = True
    return EXIT_BAD_INPUT if failed else 0


_CHECK_OPTIONS = {"--allow-path", "--max-memory", "--set"}


def _plain_check(argv: list[str]) -> int | None:
    """Run ``check MODEL... [--allow-path DIR]... [--max-memory SIZE] [--set KEY=VALUE]...``
    without typer: its exit code; None (nothing done) for any other command line, which
    typer then parses and answers."""
    if not argv or argv[0] != "check":
        return None
    models, allowed, memory, overrides = [], [], None, []
    tokens = iter(argv[1:])
    for token in tokens:
        if token in _CHECK_OPTIONS:
            value = next(tokens, None)
            if value is None or value.startswith("-") or (token == "--max-memory" and memory):
                return None
            if token == "--allow-path":
                allowed.append(Path(value))
            elif token == "--set":
                overrides.append(value)
            else:
                memory = value
        elif token.startswith("-") and token != STDIN:
            return None
        else:
            models.append(Path(token))
    if not models:
        return None
    return check_models(models, allowed, memory, overrides)


def main() -> None:
    """Entry point: run the command and map errors to exit codes (no traceback for bad input).

    Usage errors (a missing argument, an unknown option, a value of the wrong type) are the
    command-line parser's own: one line and a pointer to ``--help``, exit 2, like a bad
    model file.
    """
    collect_less_often()
    let_idle_blas_threads_sleep()
    try:
        code = _plain_check(sys.argv[1:])
        if code is None:
            from .commands import run_app

            code = run_app()
    except (CommandLineError, ModelError) as error:
        echo(error, err=True)
        sys.exit(EXIT_BAD_INPUT)
    except OutputError as error:
        echo(error, err=True)
        sys.exit(error.exit_code)
    except AnalysisError as error:
        echo(f"analysis failed: {error}", err=True)
        sys.exit(EXIT_ANALYSIS_FAILED)
    except KeyboardInterrupt:
        echo("interrupted", err=True)
        sys.exit(130)
    except Exception as error:
        import traceback

        traceback.print_exc()
        echo(f"aerovib {__version__}: internal error (a bug, please report it): {error}", err=True)
        sys.exit(1)
    sys.exit(code)
