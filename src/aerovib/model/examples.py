"""Where the shipped example model files are: inside the installed package, or the source tree.

The wheel carries ``examples/`` as ``aerovib/_examples`` (``pyproject.toml``, force-include);
a source checkout has it at the repository's root. ``aerovib examples`` lists and copies from
here, and the verification manual reads its shared reference models from here.
"""

from __future__ import annotations

from pathlib import Path

__all__ = ["examples_dir"]

_PACKAGE = Path(__file__).resolve().parents[1]


def examples_dir() -> Path:
    """The folder of the shipped examples (``*.toml``, with their data folders)."""
    packaged = _PACKAGE / "_examples"
    return packaged if packaged.is_dir() else _PACKAGE.parents[1] / "examples"
