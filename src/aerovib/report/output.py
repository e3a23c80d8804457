"""Writing a run's outputs: results.json, arrays.npz, ``figures/*.png`` and report.html.

Everything is computed in memory first (the JSON text, the arrays, every figure, the HTML
page); only then is anything written. The output folder is one transaction: the whole set
is written into a hidden sibling folder (``.<name>.aerovib-<pid>-<token>.tmp``), renamed to
``.new`` once complete, and swapped with the output folder in one atomic exchange
(``renameat2(RENAME_EXCHANGE)`` on Linux; elsewhere two renames, which the next run
completes if it finds them cut in between). A reader sees the previous complete set or the
new one, never a mix: no figure of an earlier run with more analyses stays behind, and a
``results.json`` never sits beside another run's ``arrays.npz``. Entries of the folder that
are not outputs of a run (a ``sweep/`` folder, the user's notes) are carried over.

The temporary folders of a killed run (their process is gone) are removed, or completed,
by the next run that writes beside them. A folder that cannot be written (a full disk, a
read-only folder) raises :class:`OutputError` with one line, the old set untouched.

Layout of the output directory::

    results.json          run.to_dict(), big arrays replaced by references
    arrays.npz            the big arrays (more than 100,000 numbers), only when there are some
    vgf.csv               each result's tables (``result.tables()``, :data:`TABLES`) as CSV
    report.html           one self-contained page
    figures/system_<name>.png
    figures/<analysis index>_<kind>_<name>.png

Single files outside a run's folder (the sweep's records and report) are written by
:func:`atomic_write`: a temporary file beside the target, then a rename.
"""

from __future__ import annotations

import contextlib
import csv
import errno
import glob
import io
import json
import os
import re
import shutil
import sys
import tempfile
import threading
import zipfile
from collections.abc import Callable, Iterable, Iterator, Mapping
from pathlib import Path, PurePath
from typing import TYPE_CHECKING, BinaryIO

import numpy as np

from ..errors import OutputError
from .figures import SYSTEM, Figure, figure_path, submit_figures
from .html import REPORT_TEMPLATE, environment, render_report

if TYPE_CHECKING:
    from ..model.loader import RunResult
    from .figure_process import FigureProcess

__all__ = [
    "ARRAYS",
    "FIGURES",
    "FIGURE_FORMATS",
    "REPORT",
    "RESULTS",
    "TABLES",
    "OutputError",
    "atomic_write",
    "check_out_dir",
    "recover",
    "saved_formats",
    "write_folder",
    "write_json_only",
    "write_outputs",
]

RESULTS = "results.json"
ARRAYS = "arrays.npz"
REPORT = "report.html"


def atomic_write(path: str | os.PathLike[str], data: bytes | str) -> Path:
    """Write ``data`` to ``path`` atomically: a temporary file beside it, then a rename.

    Text is written as UTF-8. If anything fails (or the process is interrupted) before the
    rename, ``path`` keeps its previous content and the temporary file is removed.

    Parameters
    ----------
    path : str or path-like
        Destination; its directory must exist.
    data : bytes or str
        The whole content.

    Returns
    -------
    Path
        ``path``.
    """
    path = Path(path)
    payload = data.encode("utf-8") if isinstance(data, str) else bytes(data)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as handle:
            handle.write(payload)
            handle.flush()
            os.fsync(handle.fileno())
        os.chmod(tmp, _mode(path))
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise
    return path


FIGURES = "figures"
OUTPUTS = (RESULTS, ARRAYS, REPORT, FIGURES)
"""The entries of an output folder that a run writes; any other entry is carried over."""
TABLES = ("vgf",)
"""The names of the results' tables (``result.tables()``: name -> ``{"columns", "data"}``),
written beside results.json as ``<name>.csv``, or ``<index>_<kind>_<name>.csv`` when several
analyses of the run give a table of that name. Their files are run outputs too."""
_TABLE_FILE = re.compile(rf"(?:\d+_[a-z_]+_)?(?:{'|'.join(TABLES)})\.csv")

FIGURE_FORMATS = ("both", "svg", "png", "none")
"""``--figures``: SVG in the page and PNG files (both, the default), SVG only, PNG only (the
page shows the PNGs), or no figures at all."""


def write_outputs(
    run: RunResult,
    out_dir: str | os.PathLike[str],
    *,
    figures: Mapping[str | int, Iterable[Figure]] | None = None,
    figure_formats: str = "both",
    figure_process: FigureProcess | None = None,
) -> dict[str, Path]:
    """Write results.json, arrays.npz (when needed), ``figures/*.png`` and report.html.

    Parameters
    ----------
    run : RunResult
        What to write.
    out_dir : str or path-like
        Output directory (created if missing; replaced as a whole, see the module notes).
    figures : mapping, optional
        Figures already rendered by :func:`~aerovib.report.figures.render_figures`
        (rendered here when not given). Failed figures appear in the report, without a PNG.
    figure_formats : {"both", "svg", "png", "none"}
        ``both``: SVG in the page and ``figures/*.png``; ``svg``: the page only; ``png``:
        the PNG files, shown in the page; ``none``: no figures (nothing drawn). Each figure
        is drawn once, in the formats asked for.
    figure_process : FigureProcess, optional
        A started process that draws the figures it can (:mod:`.figure_process`) while
        this one writes the JSON and the arrays; the figures are the same without it.

    Returns
    -------
    dict of str to Path
        The files written, by name relative to ``out_dir`` (``"results.json"``,
        ``"figures/0_free_plot.png"``...).

    Raises
    ------
    OutputError
        ``out_dir`` is a file, holds ``figures`` as a file (or results.json as a folder), is
        the working folder, or cannot be written (full disk, read-only): nothing changed.

    Notes
    -----
    Nothing is written unless the JSON, the arrays, the figures and the page were all
    produced; then the folder holds exactly this run's set.
    """
    if figure_formats not in FIGURE_FORMATS:
        raise ValueError(f"figure_formats must be one of {', '.join(FIGURE_FORMATS)}")
    out = Path(out_dir)
    check_out_dir(out)
    text, arrays = _json_and_arrays(run)
    with _Staging(out) as staging:
        if arrays:  # written (and synced) in a thread while the figures are drawn
            staging.write_meanwhile(ARRAYS, _npz(arrays))
        if figures is None:  # sent to the figure process, which draws while this one works
            drawing = submit_figures(run, saved_formats(figure_formats), figure_process)
        else:
            given = {} if figure_formats == "none" else figures
            drawing = lambda: given  # noqa: E731
        environment().get_template(REPORT_TEMPLATE)  # compiled while the process draws
        figures = {key: list(figs) for key, figs in drawing().items()}
        page = render_report(run, figures)
        files: dict[str, Data] = {RESULTS: text, REPORT: page, **_tables(run)}
        if figure_formats in ("both", "png"):
            files |= _pngs(run, figures)
        return staging.commit(files)


def saved_formats(figure_formats: str) -> tuple[str, ...]:
    """The formats each figure is saved in for a ``--figures`` choice.

    >>> saved_formats("both"), saved_formats("none")
    (('svg', 'png'), ())
    """
    return {"both": ("svg", "png"), "svg": ("svg",), "png": ("png",), "none": ()}[figure_formats]


def check_out_dir(out: str | os.PathLike[str]) -> Path:
    """Refuse an output folder that cannot hold a run's outputs, before anything is computed.

    Returns the folder; raises :class:`OutputError` (exit code 2) for a file where the folder
    goes (or an ancestor that is a file), ``figures`` that is a file or ``results.json`` /
    ``report.html`` / ``arrays.npz`` that is a folder, or the working folder (or one holding
    it), which the swap would move away from under the shell.
    """
    out = Path(out)
    for parent in (out, *out.parents):
        if parent.exists() and not parent.is_dir():
            what = "the output folder" if parent == out else f"a parent of {out}"
            raise OutputError(f"{parent}: is a file, where {what} goes", 2)
    if out.is_dir():
        for name in OUTPUTS:
            entry = out / name
            if name == FIGURES and entry.exists() and not entry.is_dir():
                raise OutputError(f"{entry}: is a file, where the figures folder goes", 2)
            if name != FIGURES and entry.is_dir():
                raise OutputError(f"{entry}: is a folder, where the {name} file goes", 2)
        try:
            cwd = Path.cwd().resolve()
        except OSError:
            cwd = None
        real = out.resolve()
        if cwd is not None and (cwd == real or cwd.is_relative_to(real)):
            raise OutputError(
                f"{out}: is the working folder (or holds it); give the outputs a folder "
                "of their own (--out out/NAME)",
                2,
            )
    return out


def write_folder(
    out: str | os.PathLike[str], files: Mapping[str, Data], *, carry: bool = True
) -> dict[str, Path]:
    """Make ``out`` hold exactly ``files`` (names relative to it), as one transaction.

    The set is written into a hidden sibling, renamed ``.new`` once complete and exchanged
    with ``out`` atomically; entries of ``out`` that are not run outputs (:data:`OUTPUTS`)
    are moved into the new set first, unless ``carry`` is False (a folder of figures only).
    A failure (or an interruption) before the exchange leaves ``out`` as it was, and the
    temporary folder is removed. A file's data is bytes, text (UTF-8), or a function that
    writes it to a binary file handle.

    Returns
    -------
    dict of str to Path
        Each name and its path in ``out``.
    """
    with _Staging(out) as staging:
        return staging.commit(files, carry=carry)


Data = bytes | str | Callable[[BinaryIO], object]
"""What a file of an output folder holds: bytes, text (UTF-8), or a writer of it."""


class _Staging:
    """The hidden sibling folder that a transaction of :func:`write_folder` fills.

    ``with _Staging(out) as staging: ... staging.commit(files)``: the folder is made on
    entry; :meth:`write_meanwhile` writes a file in a thread (a big arrays.npz while the
    figures are drawn: its writing and fsync leave the interpreter free); :meth:`commit`
    writes the rest, waits for those threads and swaps the set in. Leaving the block any
    other way removes the folder; an ``OSError`` is an :class:`OutputError` naming ``out``.
    """

    def __init__(self, out: str | os.PathLike[str]) -> None:
        out = Path(out)
        if out.is_symlink():
            out = out.resolve()
        self.out = out
        self.tmp: Path | None = None
        self.threads: list[tuple[threading.Thread, str, list[BaseException]]] = []

    def __enter__(self) -> _Staging:
        out = self.out
        check_out_dir(out)
        parent = out.parent
        try:
            with self._errors():
                parent.mkdir(parents=True, exist_ok=True)
                recover(out)
                prefix = f"{_prefix(out)}{os.getpid()}-"
                self.tmp = Path(tempfile.mkdtemp(suffix=".tmp", prefix=prefix, dir=parent))
                os.chmod(self.tmp, _mode(out) if out.is_dir() else 0o777 & ~_umask())
        except BaseException:
            self.__exit__()
            raise
        return self

    def write_meanwhile(self, name: str, data: Data) -> None:
        """Start writing ``name`` in a thread; :meth:`commit` waits for it."""
        failed: list[BaseException] = []
        target = self._target(name)

        def write() -> None:
            try:
                _write_file(target, data)
            except BaseException as error:  # raised again by commit
                failed.append(error)

        thread = threading.Thread(target=write, name=f"aerovib-write-{name}")
        thread.start()
        self.threads.append((thread, name, failed))

    def commit(self, files: Mapping[str, Data], *, carry: bool = True) -> dict[str, Path]:
        """Write ``files``, wait for the files written meanwhile, swap the set in."""
        with self._errors():
            for name, data in files.items():
                _write_file(self._target(name), data)
            names = [*files, *self._join()]
            for folder in {(self.tmp / name).parent for name in names}:
                _fsync_folder(folder)
            new = _rename(self.tmp, self.tmp.with_suffix(".new"))
            self.tmp = new
            _swap(new, self.out, carry)
            self.tmp = None
        return {name: self.out / name for name in names}

    def _target(self, name: str) -> Path:
        target = self.tmp / name
        target.parent.mkdir(parents=True, exist_ok=True)
        return target

    def _join(self) -> list[str]:
        """Wait for the threads; the names they wrote (raise the first failure)."""
        threads, self.threads = self.threads, []
        for thread, _, _ in threads:
            thread.join()
        for _, _, failed in threads:
            if failed:
                raise failed[0]
        return [name for _, name, _ in threads]

    @contextlib.contextmanager
    def _errors(self) -> Iterator[None]:
        try:
            yield
        except OSError as error:
            raise OutputError(f"cannot write {self.out}: {error.strerror or error}") from None

    def __exit__(self, *exc: object) -> None:
        try:
            self._join()
        except BaseException:  # the block's own exception is the one to report
            pass
        finally:
            if self.tmp is not None:
                shutil.rmtree(self.tmp, ignore_errors=True)


def recover(out: str | os.PathLike[str]) -> None:
    """Clean up after runs that were killed while writing ``out``.

    A run's folder is ``.<name>.aerovib-<pid>-<token>`` with the suffix ``.tmp`` (being
    written), ``.new`` (complete, about to be swapped in) or ``.old`` (the previous set,
    about to be removed). Those of processes that are gone are dealt with: a ``.tmp`` is
    removed; a ``.new`` becomes ``out`` when ``out`` is missing (a kill between the two
    renames of the fallback swap), else its carried-over entries go back to ``out`` and it is
    removed; an ``.old`` becomes ``out`` when nothing else can, else it is removed.
    """
    out = Path(out)
    parent = out.parent
    if not parent.is_dir():
        return
    stale: dict[str, list[Path]] = {".tmp": [], ".new": [], ".old": []}
    for entry in parent.glob(f"{glob.escape(_prefix(out))}*"):
        pid = entry.name[len(_prefix(out)) :].split("-", 1)[0]
        if entry.suffix in stale and pid.isdigit() and not _alive(int(pid)):
            stale[entry.suffix].append(entry)
    for entry in stale[".tmp"]:
        shutil.rmtree(entry, ignore_errors=True)
    for kind in (".new", ".old"):
        for entry in stale[kind]:
            if not out.exists():
                os.rename(entry, out)
                continue
            if kind == ".new":
                for item in entry.iterdir():
                    if _carried(item.name) and not (out / item.name).exists():
                        os.rename(item, out / item.name)
            shutil.rmtree(entry, ignore_errors=True)


def _prefix(out: Path) -> str:
    return f".{out.name}.aerovib-"


def _alive(pid: int) -> bool:
    if pid == os.getpid():
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def _rename(src: Path, dst: Path) -> Path:
    os.rename(src, dst)
    return dst


def _carried(name: str) -> bool:
    """An entry of an output folder kept from one run to the next: not a run output, nor a
    per-file temporary left by an older version."""
    return (
        name not in OUTPUTS
        and not _TABLE_FILE.fullmatch(name)
        and not (name.startswith(".") and name.endswith(".tmp"))
    )


def _tables(run: RunResult) -> dict[str, str]:
    """Each result's tables as CSV text, by file name (:data:`TABLES`); an empty cell for
    NaN, floats to round-trip precision."""
    found = [
        (i, a.kind, name, table)
        for i, a in enumerate(run.analyses)
        for name, table in (a.result.tables() if hasattr(a.result, "tables") else {}).items()
    ]
    names = [name for _, _, name, _ in found]
    files = {}
    for i, kind, name, table in found:
        buf = io.StringIO()
        writer = csv.writer(buf, lineterminator="\n")
        writer.writerow(table["columns"])
        writer.writerows(
            ["" if not np.isfinite(x) else repr(float(x)) for x in row] for row in table["data"]
        )
        files[f"{name}.csv" if names.count(name) == 1 else f"{i}_{kind}_{name}.csv"] = (
            buf.getvalue()
        )
    return files


def _swap(new: Path, out: Path, carry: bool = True) -> None:
    """Put ``new`` in place of ``out``, carrying over what is not a run output; if that
    fails, ``out`` is left as it was (the carried entries moved back)."""
    if not out.exists():
        os.rename(new, out)
        _fsync_folder(out.parent)
        return
    moved: list[str] = []
    try:
        for item in out.iterdir() if carry else ():
            if _carried(item.name):
                os.rename(item, new / item.name)
                moved.append(item.name)
        if _exchange(new, out):
            old = new  # the exchange left the previous set at the new set's name
        else:
            old = _rename(out, new.with_suffix(".old"))
            try:
                os.rename(new, out)
            except OSError:
                os.rename(old, out)
                raise
    except OSError:
        for name in moved:
            with contextlib.suppress(OSError):
                if (new / name).exists():
                    os.rename(new / name, out / name)
        raise
    _fsync_folder(out.parent)
    shutil.rmtree(old, ignore_errors=True)


def _exchange(a: Path, b: Path) -> bool:
    """Swap two paths atomically (Linux ``renameat2(RENAME_EXCHANGE)``); False if this
    system cannot."""
    if not sys.platform.startswith("linux"):
        return False
    try:
        import ctypes

        libc = ctypes.CDLL(None, use_errno=True)
        renameat2 = libc.renameat2
    except (OSError, AttributeError):
        return False
    renameat2.argtypes = [
        ctypes.c_int,
        ctypes.c_char_p,
        ctypes.c_int,
        ctypes.c_char_p,
        ctypes.c_uint,
    ]
    at_fdcwd, rename_exchange = -100, 2
    if renameat2(at_fdcwd, os.fsencode(a), at_fdcwd, os.fsencode(b), rename_exchange) == 0:
        return True
    errno_ = ctypes.get_errno()
    if errno_ in (errno.EINVAL, errno.ENOSYS, errno.ENOTSUP):
        return False  # the file system cannot exchange: two renames instead
    raise OSError(errno_, os.strerror(errno_), str(b))


def _write_file(path: Path, data: Data) -> None:
    with open(path, "wb") as handle:
        if callable(data):
            data(handle)
        else:
            handle.write(data.encode("utf-8") if isinstance(data, str) else bytes(data))
        handle.flush()
        os.fsync(handle.fileno())


def _fsync_folder(folder: Path) -> None:
    try:
        fd = os.open(folder, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)


def write_json_only(run: RunResult, out_dir: str | os.PathLike[str]) -> str:
    """The results.json text of a run, for ``aerovib run --json``.

    Nothing is written unless some array was too big for the JSON; then ``out_dir`` becomes
    the set of this run that the printed JSON refers to, ``results.json`` (the same text) and
    ``arrays.npz``, written as one transaction like :func:`write_outputs` (a report and
    figures of an earlier run go: they would describe other arrays).

    Parameters
    ----------
    run : RunResult
        What to print.
    out_dir : str or path-like
        Where arrays.npz goes when needed (created then).

    Returns
    -------
    str
        The JSON document (the caller prints it).
    """
    text, arrays = _json_and_arrays(run)
    if arrays:
        write_folder(out_dir, {RESULTS: text, ARRAYS: _npz(arrays)})
    return text


def _json_and_arrays(run: RunResult) -> tuple[str, dict[str, np.ndarray]]:
    """The results.json text and the big arrays it refers to (by name in arrays.npz)."""
    arrays: dict[str, np.ndarray] = {}
    doc = run.to_dict(arrays)
    text = json.dumps(doc, allow_nan=False, indent=1, ensure_ascii=False, default=_json_default)
    return text + "\n", arrays


def _npz(arrays: Mapping[str, np.ndarray]) -> Callable[[BinaryIO], object]:
    """A writer of arrays.npz: the file ``np.savez`` writes, each array's bytes written
    from its own memory (numeric arrays only: jsonable moves no others).

    ``np.savez`` writes an array into a zip member in 16 MB chunks, each a new copy: for the
    160 MB of a 1e6-DOF chain's two mode-shape sets, the first write of a process took
    0.20-0.35 s against 0.09-0.10 s from the arrays themselves (the chunks' page faults).
    """

    def write(handle: BinaryIO) -> None:
        with zipfile.ZipFile(handle, "w", zipfile.ZIP_STORED, allowZip64=True) as archive:
            for name, array in arrays.items():
                header = np.lib.format.header_data_from_array_1_0(array)
                data = array.T if header["fortran_order"] else np.ascontiguousarray(array)
                with archive.open(f"{name}.npy", "w", force_zip64=True) as member:
                    np.lib.format.write_array_header_1_0(member, header)
                    member.write(data.reshape(-1).view(np.uint8))

    return write


def _json_default(obj: object) -> str:
    """Paths (a data file named in the settings) as text; anything else is a bug."""
    if isinstance(obj, PurePath):
        return str(obj)
    raise TypeError(f"{type(obj).__name__} is not JSON serializable")


def _pngs(run: RunResult, figures: Mapping[str | int, list[Figure]]) -> dict[str, bytes]:
    pngs: dict[str, bytes] = {}
    kinds: dict[str | int, str] = {SYSTEM: run.model.system_kind}
    kinds.update({i: a.kind for i, a in enumerate(run.analyses)})
    for key, figs in figures.items():
        for fig in figs:
            if fig.ok and fig.png is not None:
                pngs[figure_path(key, kinds.get(key, "analysis"), fig.name)] = fig.png
    return pngs


def _mode(path: Path) -> int:
    """Permissions for a new file: those of the file it replaces, else 0o666 less the umask."""
    try:
        return path.stat().st_mode & 0o7777
    except OSError:
        return 0o666 & ~_umask()


def _umask() -> int:
    try:  # Linux: read it without changing it (os.umask would, for every thread)
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith("Umask:"):
                return int(line.split()[1], 8)
    except (OSError, ValueError, IndexError):
        pass
    return 0o022
