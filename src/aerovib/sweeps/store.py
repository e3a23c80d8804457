"""Where a sweep's records live: JSON Lines or Parquet parts, each batch written atomically.

Two formats, chosen by ``[sweep].format`` (``--format``, ``format=``):

- ``jsonl`` (the default): ``DIR/sweep.jsonl``, one JSON object per line. A batch of
  records is appended with one ``write`` of whole lines, then ``fsync``: a crash can cut
  only the last line, which is dropped on reading (and cut off on resume).
- ``parquet`` (needs pyarrow: ``pip install 'aerovib[parquet]'``): ``DIR/records/``, one
  Parquet file per batch, ``part-000000.parquet``, ``part-000001.parquet``... Each part is
  written to a hidden temporary name (``.part-000001.parquet.tmp``), ``fsync``-ed, renamed
  into place and the folder ``fsync``-ed: a part is there whole or not at all, so there is
  nothing to repair. A sweep that runs to its end merges its parts into one (written the
  same way before the others are removed), so a finished folder holds one file;
  ``pandas.read_parquet(DIR / "records")`` reads it, and so does any Parquet reader.

A Parquet part has one row per record and the columns of the sweep's table: ``index``
(int64), one column per parameter path and per output path (an output that is also swept is
``"<path> (output)"``), ``status`` and ``error`` (strings) and ``warnings`` (a list of
strings, null when the point did not warn). A parameter or output column holds float64,
int64, bool or string values when all its values in the part are of that one type (or null;
a column of nulls only is float64), and otherwise, e.g. lists of mode shapes, their JSON
text, marked so in the field's metadata (``aerovib.encoding = json``). Each field's
metadata also names its role (``parameter`` or ``output``) and path, so a part is read back
into the very records that were written: JSON and Parquet give the same records, to the
bit (float64 holds a float exactly, and JSON writes the shortest text that reads back as the
same float).
"""

from __future__ import annotations

import contextlib
import json
import os
import re
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from ..errors import ModelError, Problem
from ..model.sweep import NEEDS_PYARROW

__all__ = [
    "PARTS",
    "RECORDS",
    "JsonLinesWriter",
    "ParquetWriter",
    "clear",
    "read_records",
    "records_to_table",
    "table_to_records",
    "writer",
]

RECORDS = "sweep.jsonl"
PARTS = "records"
"""The folder of the Parquet parts, in the sweep's folder."""
_PART = re.compile(r"^part-(\d+)\.parquet$")
_INT64 = (-(2**63), 2**63 - 1)


# -- JSON Lines ---------------------------------------------------------------------------
class JsonLinesWriter:
    """Appends batches of records to sweep.jsonl: whole lines, one write, flushed, fsync-ed."""

    def __init__(self, path: Path) -> None:
        self.path = path
        self.fd = os.open(path, os.O_WRONLY | os.O_APPEND | os.O_CREAT, 0o666)

    def append(self, records: list[dict[str, Any]]) -> None:
        text = "".join(
            json.dumps(r, allow_nan=False, separators=(",", ":")) + "\n" for r in records
        )
        data = memoryview(text.encode("utf-8"))
        while data:
            data = data[os.write(self.fd, data) :]
        os.fsync(self.fd)

    def finish(self, records: list[dict[str, Any]]) -> None:
        """Nothing to do: the file is whole after every batch."""

    def close(self) -> None:
        os.close(self.fd)


def read_jsonl(path: Path, truncate: bool = False) -> list[dict[str, Any]]:
    """The records of a sweep.jsonl, ignoring a partial last line (cut off when ``truncate``)."""
    try:
        raw = path.read_bytes()
    except FileNotFoundError:
        return []
    end = raw.rfind(b"\n") + 1
    if truncate and end < len(raw):  # the write a crash interrupted
        os.truncate(path, end)
    records = []
    for n, line in enumerate(raw[:end].splitlines(), 1):
        if not line.strip():
            continue
        try:
            record = json.loads(line)
        except ValueError:
            record = None
        if not isinstance(record, dict) or not isinstance(record.get("index"), int):
            raise ModelError(Problem(f"line {n}", "is not a sweep record"), file=str(path))
        records.append(record)
    return records


# -- Parquet ------------------------------------------------------------------------------
def pyarrow_modules() -> tuple[Any, Any]:
    """``(pyarrow, pyarrow.parquet)``, or a ModelError saying how to install them."""
    try:
        import pyarrow as pa
        import pyarrow.parquet as pq
    except ImportError:
        raise ModelError(Problem("[sweep].format", NEEDS_PYARROW)) from None
    return pa, pq


def _column(values: list[Any]) -> tuple[str, list[Any]]:
    """The encoding of one column's values (``float``, ``int``, ``bool``, ``str``, ``json``)
    and the values to store."""
    given = [v for v in values if v is not None]
    kinds = {type(v) for v in given}
    if not given or kinds == {float}:
        return "float", values
    if kinds == {bool} or kinds == {str}:
        return kinds.pop().__name__, values
    if kinds == {int} and all(_INT64[0] <= v <= _INT64[1] for v in given):
        return "int", values
    text = [None if v is None else json.dumps(v, allow_nan=False, separators=(",", ":"))
            for v in values]  # fmt: skip
    return "json", text


def records_to_table(
    records: Sequence[dict[str, Any]], paths: Sequence[str], outputs: Sequence[str]
) -> Any:
    """A pyarrow Table of records, one row each (the columns of the module's docstring)."""
    pa, _ = pyarrow_modules()
    types = {"float": pa.float64(), "int": pa.int64(), "bool": pa.bool_(), "str": pa.string(),
             "json": pa.string()}  # fmt: skip
    arrays, fields = [], []

    def add(name: str, values: list[Any], meta: dict[str, str] | None = None) -> None:
        encoding, stored = ("str", values) if name in ("status", "error") else _column(values)
        meta = {**(meta or {}), "aerovib.encoding": encoding}
        arrays.append(pa.array(stored, type=types[encoding]))
        fields.append(pa.field(name, types[encoding], metadata=meta))

    add("index", [r["index"] for r in records])
    for path in paths:
        add(path, [r["parameters"].get(path) for r in records],
            {"aerovib.role": "parameter", "aerovib.path": path})  # fmt: skip
    for path in outputs:
        name = f"{path} (output)" if path in paths else path
        add(name, [r["outputs"].get(path) for r in records],
            {"aerovib.role": "output", "aerovib.path": path})  # fmt: skip
    add("status", [r["status"] for r in records])
    add("error", [r["error"] for r in records])
    warned = [r.get("warnings") for r in records]
    arrays.append(pa.array(warned, type=pa.list_(pa.string())))
    fields.append(pa.field("warnings", pa.list_(pa.string())))
    return pa.Table.from_arrays(arrays, schema=pa.schema(fields, metadata={"aerovib": "records"}))


def table_to_records(table: Any) -> list[dict[str, Any]]:
    """The records a table of :func:`records_to_table` holds (the same, to the bit)."""
    columns: dict[str, list[Any]] = {}
    roles: list[tuple[str, str, str]] = []  # (column, role, path)
    for field, column in zip(table.schema, table.columns, strict=True):
        meta = {k.decode(): v.decode() for k, v in (field.metadata or {}).items()}
        values = column.to_pylist()
        if meta.get("aerovib.encoding") == "json":
            values = [None if v is None else json.loads(v) for v in values]
        columns[field.name] = values
        if "aerovib.role" in meta:
            roles.append((field.name, meta["aerovib.role"], meta["aerovib.path"]))
    missing = [name for name in ("index", "status", "error") if name not in columns]
    if missing:
        raise ValueError(f"it has no column {', '.join(missing)}")
    parameters = [(name, path) for name, role, path in roles if role == "parameter"]
    outputs = [(name, path) for name, role, path in roles if role == "output"]
    warned = columns.get("warnings", [None] * table.num_rows)
    records = []
    for row in range(table.num_rows):
        record = {
            "index": columns["index"][row],
            "parameters": {path: columns[name][row] for name, path in parameters},
            "outputs": {path: columns[name][row] for name, path in outputs},
            "status": columns["status"][row],
            "error": columns["error"][row],
        }
        if warned[row] is not None:
            record["warnings"] = warned[row]
        records.append(record)
    return records


def _fsync_folder(folder: Path) -> None:
    try:
        fd = os.open(folder, os.O_RDONLY)
    except OSError:  # pragma: no cover - a platform without directory descriptors
        return
    try:
        os.fsync(fd)
    except OSError:  # pragma: no cover
        pass
    finally:
        os.close(fd)


def _parts(folder: Path) -> list[tuple[int, Path]]:
    """The whole parts in ``folder``, by number."""
    if not folder.is_dir():
        return []
    found = [(int(m.group(1)), p) for p in folder.iterdir() if (m := _PART.match(p.name))]
    return sorted(found)


class ParquetWriter:
    """Writes each batch of records as its own Parquet part: temporary name, fsync, rename."""

    def __init__(self, folder: Path, paths: Sequence[str], outputs: Sequence[str]) -> None:
        self.folder, self.paths, self.outputs = folder, tuple(paths), tuple(outputs)
        self.folder.mkdir(parents=True, exist_ok=True)
        parts = _parts(folder)
        self.next = parts[-1][0] + 1 if parts else 0

    def _write(self, records: Sequence[dict[str, Any]]) -> Path:
        _, pq = pyarrow_modules()
        table = records_to_table(records, self.paths, self.outputs)
        name = f"part-{self.next:06d}.parquet"
        final, temporary = self.folder / name, self.folder / f".{name}.tmp"
        with open(temporary, "wb") as handle:
            pq.write_table(table, handle)
            handle.flush()
            os.fsync(handle.fileno())
        os.replace(temporary, final)
        _fsync_folder(self.folder)
        self.next += 1
        return final

    def append(self, records: list[dict[str, Any]]) -> None:
        if records:
            self._write(records)

    def finish(self, records: list[dict[str, Any]]) -> None:
        """All the points are in: merge the parts into one holding ``records`` (by index).

        The merged part is written whole first and the older ones removed after it: a crash
        in between leaves the same records twice, which reading takes once.
        """
        older = _parts(self.folder)
        if len(older) <= 1:
            return
        self.next = max(self.next, older[-1][0] + 1)  # after every part there is
        merged = self._write(sorted(records, key=lambda r: r["index"]))
        for _, path in older:
            if path != merged:
                path.unlink(missing_ok=True)
        _fsync_folder(self.folder)

    def close(self) -> None:
        pass


READ_ATTEMPTS = 10
"""Listings of a folder of parts tried while a running sweep's merge removes parts."""


def read_parts(folder: Path, clean: bool = False) -> list[dict[str, Any]]:
    """The records of the Parquet parts in ``folder`` (each index once: the first part's).

    ``clean`` removes the temporary files of a write that a crash interrupted. A part removed
    while it is read (a running sweep that finishes merges its parts) means the folder is
    read again.

    Raises
    ------
    ModelError
        A part that is not a Parquet file of sweep records (naming it); parts still vanishing
        after ``READ_ATTEMPTS`` readings.
    """
    if clean and folder.is_dir():
        for stale in folder.glob(".part-*.parquet.tmp"):
            stale.unlink(missing_ok=True)
    for _ in range(READ_ATTEMPTS):
        records = _read_listed(_parts(folder))
        if records is not None:
            return records
    raise ModelError("parts keep vanishing while being read", file=str(folder))


def _read_listed(parts: list[tuple[int, Path]]) -> list[dict[str, Any]] | None:
    """The records of ``parts``, or None when one of them was removed meanwhile: a sweep
    that just finished merged its parts (:meth:`ParquetWriter.finish` writes the merged part
    whole before it removes any), so a new listing holds every record."""
    if not parts:
        return []
    _, pq = pyarrow_modules()
    seen: set[int] = set()
    records = []
    for _, path in parts:
        try:
            found = table_to_records(pq.read_table(path))
        except FileNotFoundError:
            return None
        except Exception as error:  # pyarrow's own errors, or columns that are not ours
            text = f"is not a Parquet part of sweep records ({_first_line(error)})"
            raise ModelError(text, file=str(path)) from None
        for record in found:
            if record["index"] not in seen:
                seen.add(record["index"])
                records.append(record)
    return records


def _first_line(error: BaseException) -> str:
    text = str(error).strip().splitlines()
    return text[0] if text else type(error).__name__


# -- either -------------------------------------------------------------------------------
def writer(folder: Path, form: str, paths: Sequence[str], outputs: Sequence[str]) -> Any:
    """The writer of the records of a sweep in ``folder``, in format ``form``."""
    if form == "parquet":
        return ParquetWriter(folder / PARTS, paths, outputs)
    return JsonLinesWriter(folder / RECORDS)


def clear(folder: Path, form: str) -> None:
    """Start the records of ``folder`` again: no records in either format, an empty store."""
    parts = folder / PARTS
    for _, path in _parts(parts):
        path.unlink()
    if parts.is_dir():
        for stale in parts.glob(".part-*.parquet.tmp"):
            stale.unlink(missing_ok=True)
    if form == "parquet":
        (folder / RECORDS).unlink(missing_ok=True)
        parts.mkdir(exist_ok=True)
    else:
        from ..report.output import atomic_write

        with contextlib.suppress(OSError):  # gone, or holding files that are not ours
            parts.rmdir()
        atomic_write(folder / RECORDS, b"")


def stored_format(folder: Path) -> str | None:
    """The format of the records in ``folder`` (None: it holds none)."""
    if _parts(folder / PARTS):
        return "parquet"
    try:
        return "jsonl" if (folder / RECORDS).stat().st_size > 0 else None
    except FileNotFoundError:
        return None


def read_records(path: str | os.PathLike[str], truncate: bool = False) -> list[dict[str, Any]]:
    """The records of a sweep: its folder, its ``sweep.jsonl``, its ``records/`` folder of
    Parquet parts, or one part.

    A partial last line of a sweep.jsonl is ignored (cut off when ``truncate``, as resuming
    does). In a folder, the Parquet parts are read when there are any, else sweep.jsonl.

    Raises
    ------
    ModelError
        A complete line that is not a record, or a part that is not one (naming the file).
    """
    path = Path(path)
    if path.is_dir():
        if _parts(path) or path.name == PARTS:
            return read_parts(path)
        if stored_format(path) == "parquet":
            return read_parts(path / PARTS)
        return read_jsonl(path / RECORDS, truncate)
    if path.suffix == ".parquet":
        _, pq = pyarrow_modules()
        try:
            return table_to_records(pq.read_table(path))
        except FileNotFoundError:
            return []
        except Exception as error:
            text = f"is not a Parquet part of sweep records ({_first_line(error)})"
            raise ModelError(text, file=str(path)) from None
    return read_jsonl(path, truncate)


def where(folder: Path, form: str) -> Path:
    """The file or folder the records of ``folder`` go to, in format ``form``."""
    return folder / (PARTS if form == "parquet" else RECORDS)
