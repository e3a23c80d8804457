"""Reading data files: the one layer that opens the files a model names.

- :mod:`aerovib.io.files`: opening a file (regular files only, size limits, capped
  decompression), shared by every reader and by the model-file loader;
- :mod:`aerovib.io.paths`: where a model file may read from (its folder, and folders
  opened with ``--allow-path`` or ``allow_paths=``);
- :mod:`aerovib.io.tables`: the CSV reader (numeric columns, streamed);
- :mod:`aerovib.io.matrices`: Matrix Market, ``.npy`` and ``.npz`` matrices.

This package imports the vocabulary (:mod:`aerovib.errors`) and nothing of the physics:
the systems and analyses import it, never the reverse. Its readers raise
:class:`~aerovib.errors.ModelError` with one line that names line numbers, columns or
sizes, never a file's content; the caller adds the file and the key.
"""

from .files import open_regular, read_bytes
from .matrices import load_matrices, read_matrix, save_matrices
from .paths import allowing, confine
from .tables import read_columns, read_csv

__all__ = [
    "allowing",
    "confine",
    "load_matrices",
    "open_regular",
    "read_bytes",
    "read_columns",
    "read_csv",
    "read_matrix",
    "save_matrices",
]
