"""Where a model file may read data from: its own folder, and folders opened explicitly.

A model file names data files (``data = "decay.csv"``, ``mass_matrix = { file = "M.mtx" }``,
``force = { file = "force.csv" }``). Whoever runs a model file from elsewhere should not have
it read ``/etc/shadow`` or ``~/.ssh/id_rsa`` and print it back in an error. So a data file
named in a model file must resolve, after every symbolic link, inside the model file's
folder, or inside a folder that whoever runs it opened explicitly: ``aerovib run --allow-path
DIR`` (repeatable), or ``aerovib.load(path, allow_paths=[DIR])`` from Python. A key in the
model file cannot open a folder by itself.

The folders opened are held in a context variable for the time a model is validated
(:func:`allowing`), so that every validator down the tree sees them without each one passing
them on.

A path given from Python (``MDOF(mass_matrix={"file": ...})``, no model file) is the
programmer's own and is not confined.
"""

from __future__ import annotations

import contextlib
import contextvars
import os
from collections.abc import Iterable, Iterator
from pathlib import Path

__all__ = ["allowed", "allowing", "confine"]

_ALLOWED: contextvars.ContextVar[tuple[Path, ...]] = contextvars.ContextVar(
    "aerovib_allowed_paths", default=()
)


@contextlib.contextmanager
def allowing(folders: Iterable[str | os.PathLike[str]] = ()) -> Iterator[tuple[Path, ...]]:
    """Open ``folders`` (besides the model file's own) to the data files of the models
    validated inside this ``with`` block."""
    resolved = tuple(Path(f).expanduser().resolve() for f in folders)
    token = _ALLOWED.set(resolved)
    try:
        yield resolved
    finally:
        _ALLOWED.reset(token)


def allowed() -> tuple[Path, ...]:
    """The folders opened by the innermost :func:`allowing` (none outside one)."""
    return _ALLOWED.get()


def confine(path: Path, base_dir: str | os.PathLike[str], given: object) -> Path:
    """``path`` if it resolves inside ``base_dir`` or an opened folder, else a ValueError.

    Parameters
    ----------
    path : Path
        The data file, already joined to ``base_dir`` when it was relative.
    base_dir : path-like
        The model file's folder.
    given : object
        What the model file wrote, for the message.

    Returns
    -------
    Path
        ``path`` itself (not resolved: messages keep showing what the user wrote).
    """
    real = Path(os.path.realpath(path))
    roots = (Path(os.path.realpath(base_dir)), *allowed())
    if any(real == root or real.is_relative_to(root) for root in roots):
        return path
    linked = real != Path(os.path.abspath(path))  # through a symbolic link
    where = f" (a link to {real})" if linked else ""
    raise ValueError(
        f"{str(given)!r} is outside the model file's folder{where}: a model file reads data "
        "from its own folder only; open another folder with 'aerovib run --allow-path DIR' "
        "(Python: allow_paths=[DIR])"
    )
