"""Opening a data file: regular files only, with a size limit, before anything is read.

Every reader of :mod:`aerovib.io` (and the model-file loader) opens its file here, so that the
same rules hold for all of them:

1. Only a regular file is read. A FIFO would block forever, ``/dev/urandom`` or ``/dev/zero``
   never end: they are refused from ``fstat``, before the first byte is read (the file is
   opened with ``O_NONBLOCK``, so that even opening a FIFO cannot block).
2. A file over its limit is refused from its size; a file whose size ``stat`` does not tell
   (``/proc``) is read up to the limit and refused when it goes on.
3. A compressed file is decompressed through :class:`Capped`, which stops at a limit on the
   decompressed size (a 2 MB gzip bomb expands to gigabytes).

Messages name the file's kind and the rule, never its content.
"""

from __future__ import annotations

import io
import os
import stat
from typing import BinaryIO

from ..errors import ModelError

__all__ = [
    "MAX_DATA_BYTES",
    "MAX_DECOMPRESSED_BYTES",
    "MAX_MODEL_BYTES",
    "Capped",
    "open_regular",
    "read_bytes",
    "size_text",
]

MAX_MODEL_BYTES = 16 * 2**20
"""Largest model file [bytes]: 16 MiB (the largest example is under 20 kB)."""

MAX_DATA_BYTES = 2 * 2**30
"""Largest data file (CSV, matrix) [bytes], on disk: 2 GiB."""

MAX_DECOMPRESSED_BYTES = 2 * 2**30
"""Largest content of a compressed data file (``.mtx.gz``, ``.mtx.bz2``) [bytes]: 2 GiB."""

_KINDS = (
    (stat.S_ISFIFO, "a FIFO"),
    (stat.S_ISCHR, "a character device"),
    (stat.S_ISBLK, "a block device"),
    (stat.S_ISSOCK, "a socket"),
)


def size_text(n: float) -> str:
    """A size in bytes as text, in binary units.

    >>> size_text(512), size_text(3 * 2**20), size_text(2 * 2**30)
    ('512 bytes', '3 MiB', '2 GiB')
    """
    for unit, scale in (("TiB", 2**40), ("GiB", 2**30), ("MiB", 2**20), ("KiB", 2**10)):
        if n >= scale:
            return f"{n / scale:.3g} {unit}"
    return f"{int(n)} bytes"


def open_regular(path: str | os.PathLike[str], what: str, limit: int) -> BinaryIO:
    """Open a regular file for reading, refusing anything else and anything over ``limit``.

    Parameters
    ----------
    path : path-like
        The file.
    what : str
        What the file should be, for messages (``"CSV file"``, ``"model file"``).
    limit : int
        Largest size accepted [bytes].

    Returns
    -------
    binary file
        Open, positioned at the start (the caller closes it).

    Raises
    ------
    ModelError
        One line, without a key: ``no such file``, ``is a directory, not a CSV file``,
        ``is not a regular file (a FIFO)...``, ``is 3 GiB, over the limit...``,
        ``cannot be read (...)``.
    """
    flags = os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_CLOEXEC", 0)
    try:
        fd = os.open(os.fspath(path), flags)
    except FileNotFoundError:
        raise ModelError("no such file") from None
    except IsADirectoryError:
        raise ModelError(f"is a directory, not a {what}") from None
    except (OSError, ValueError) as error:
        raise ModelError(f"cannot be read ({_reason(error)})") from None
    try:
        info = os.fstat(fd)
        if stat.S_ISDIR(info.st_mode):
            raise ModelError(f"is a directory, not a {what}")
        if not stat.S_ISREG(info.st_mode):
            kind = next((name for test, name in _KINDS if test(info.st_mode)), "not a file")
            raise ModelError(f"is not a regular file ({kind}): give a {what}")
        if info.st_size > limit:
            raise ModelError(
                f"is {size_text(info.st_size)}, over the limit of {size_text(limit)} for a {what}"
            )
        if getattr(os, "O_NONBLOCK", 0):
            os.set_blocking(fd, True)
        return os.fdopen(fd, "rb")
    except BaseException:
        os.close(fd)
        raise


def read_bytes(path: str | os.PathLike[str], what: str, limit: int) -> bytes:
    """The whole content of a regular file of at most ``limit`` bytes (see :func:`open_regular`).

    A file that grows past ``limit`` while it is read (or whose size ``stat`` does not give,
    as in ``/proc``) is refused at ``limit``.
    """
    with open_regular(path, what, limit) as handle:
        try:
            data = handle.read(limit + 1)
        except OSError as error:
            raise ModelError(f"cannot be read ({_reason(error)})") from None
    if len(data) > limit:
        raise ModelError(f"is over the limit of {size_text(limit)} for a {what}")
    return data


class Capped(io.RawIOBase):
    """A binary stream that refuses to give more than ``limit`` bytes of ``stream``.

    For decompressing: ``Capped(gzip.open(file), limit, "the .mtx.gz file")`` raises a
    :class:`~aerovib.errors.ModelError` once the decompressed content passes ``limit``,
    having held only one read's worth of it.
    """

    def __init__(self, stream: BinaryIO, limit: int, what: str) -> None:
        self.stream, self.limit, self.what, self.given = stream, limit, what, 0

    def readable(self) -> bool:
        return True

    def readinto(self, buffer: bytearray | memoryview) -> int:  # type: ignore[override]
        data = self.stream.read(len(buffer))
        self.given += len(data)
        if self.given > self.limit:
            raise ModelError(
                f"expands to more than {size_text(self.limit)}, the limit for {self.what}"
            )
        buffer[: len(data)] = data
        return len(data)


def _reason(error: BaseException) -> str:
    return getattr(error, "strerror", None) or type(error).__name__
