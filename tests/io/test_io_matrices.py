"""Matrix files (aerovib.io.matrices): what a header declares is checked before allocating."""

from __future__ import annotations

import gzip
import zipfile

import numpy as np
import pytest
import scipy.io
import scipy.sparse as sp

from aerovib.errors import ModelError
from aerovib.io import matrices
from aerovib.io.matrices import load_matrices, read_matrix, save_matrices
from aerovib.mdof import MDOF

BANNER = b"%%MatrixMarket matrix coordinate real symmetric\n"


def problem(function, path):
    with pytest.raises(ModelError) as info:
        function(path)
    (one,) = info.value.problems
    text = str(one)
    assert "\n" not in text and "allow_pickle" not in text
    return text


def test_every_format_reads(tmp_path):
    K = sp.csr_matrix([[2.0, -1.0], [-1.0, 1.0]])
    scipy.io.mmwrite(tmp_path / "K.mtx", K, symmetry="symmetric")
    with gzip.open(tmp_path / "K.mtx.gz", "wb") as g:
        g.write((tmp_path / "K.mtx").read_bytes())
    sp.save_npz(tmp_path / "K.npz", K)
    np.save(tmp_path / "K.npy", K.toarray())
    np.savez(tmp_path / "one.npz", K=K.toarray())
    for name in ("K.mtx", "K.mtx.gz", "K.npz", "K.npy", "one.npz"):
        found = read_matrix(tmp_path / name)
        dense = found.toarray() if sp.issparse(found) else found
        np.testing.assert_array_equal(dense, K.toarray(), err_msg=name)
    path = save_matrices(tmp_path / "s.npz", np.eye(2), K, damping_matrix=0.1 * K)
    found = load_matrices(path)
    assert sorted(found) == ["damping_matrix", "mass_matrix", "stiffness_matrix"]
    assert (found["damping_matrix"] != 0.1 * K).nnz == 0


def test_a_dense_header_too_big_is_refused_before_allocating(tmp_path):
    """Issue 22.2: 200000 x 200000 dense would take 320 GB; the size line says so."""
    path = tmp_path / "dense.mtx"
    path.write_bytes(b"%%MatrixMarket matrix array real general\n200000 200000\n1.0\n")
    text = problem(read_matrix, path)
    assert text.startswith("a dense 200,000 x 200,000 matrix would take 298 GiB of memory")
    path.write_bytes(BANNER + b"1000000 1000000 1000000000000\n1 1 1.0\n")
    assert problem(read_matrix, path).startswith("a sparse matrix of 1,000,000,000,000 entries")
    path.write_bytes(BANNER + b"2 2 5\n1 1 1.0\n")
    assert problem(read_matrix, path) == "declares 5 entries for a 2 x 2 matrix (more than it has)"


def test_the_budget_is_the_rule(tmp_path, monkeypatch):
    path = tmp_path / "K.mtx"
    path.write_bytes(b"%%MatrixMarket matrix array real general\n10 10\n" + b"1.0\n" * 100)
    assert read_matrix(path).shape == (10, 10)
    monkeypatch.setattr(matrices, "memory_budget", lambda: 799)  # 10 x 10 x 8 bytes = 800
    assert "would take 800 bytes of memory, over the budget of 799 bytes" in problem(
        read_matrix, path
    )


def test_a_gzip_bomb_stops_at_the_decompressed_limit(tmp_path, monkeypatch):
    """Issue 22.2: a small .mtx.gz that expands without bound is cut at the limit."""
    monkeypatch.setattr(matrices, "MAX_DECOMPRESSED_BYTES", 2**20)
    path = tmp_path / "bomb.mtx.gz"
    with gzip.open(path, "wb") as g:
        g.write(BANNER + b"2 2 1\n")
        for _ in range(16):
            g.write(b"%" + b" " * (2**20) + b"\n")  # 16 MiB of comment lines
    assert path.stat().st_size < 100_000
    assert problem(read_matrix, path) == "expands to more than 1 MiB, the limit for a .gz matrix"


@pytest.mark.parametrize(
    ("content", "message"),
    [
        (b"1 2 3\n", "is not a Matrix Market file (no %%MatrixMarket banner)"),
        (b"%%MatrixMarket matrix coordinate complex general\n1 1 1\n1 1 1 0\n", "must hold real"),
        (BANNER + b"% only comments\n", "is not a Matrix Market file (no size line)"),
        (BANNER + b"2 two 1\n", "its size line must be 3 whole numbers"),
        (BANNER + b"2 2 2\n1 1 1.0\n", "is not a valid Matrix Market file"),
    ],
)
def test_market_errors(tmp_path, content, message):
    path = tmp_path / "m.mtx"
    path.write_bytes(content)
    assert message in problem(read_matrix, path)


def test_npy_without_pickles(tmp_path):
    """Issue 22.16: a text .npy and an object array get a line of their own, never numpy's
    advice to allow pickles."""
    text = tmp_path / "text.npy"
    text.write_text("1 2\n3 4\n")
    assert problem(read_matrix, text) == "is not a NumPy .npy file (no NumPy header: a text file?)"
    objects = tmp_path / "objects.npy"
    np.save(objects, np.array([{"a": 1}], dtype=object), allow_pickle=True)
    assert problem(read_matrix, objects) == (
        "must hold numbers (the .npy file holds object, not numbers)"
    )
    pickled = tmp_path / "pickled.npz"
    np.savez(pickled, M=np.array([None, 1], dtype=object))
    assert problem(read_matrix, pickled) == (
        "must hold numbers (the array in the .npz holds object, not numbers)"
    )


def test_npy_header_too_big_is_refused(tmp_path):
    path = tmp_path / "huge.npy"
    with path.open("wb") as f:
        header = {"descr": "<f8", "fortran_order": False, "shape": (10**7, 10**7)}
        np.lib.format.write_array_header_1_0(f, header)
    assert problem(read_matrix, path).startswith(
        "an array of shape (10000000, 10000000) would take 728 TiB of memory"
    )


def test_npz_that_is_not_one(tmp_path):
    path = tmp_path / "m.npz"
    path.write_text("not a zip")
    assert problem(read_matrix, path) == "is not a NumPy .npz file (not a zip archive)"
    with zipfile.ZipFile(path, "w") as archive:
        archive.writestr("notes.txt", "hello")
    assert problem(load_matrices, path) == (
        "is not a NumPy .npz file (it holds 'notes.txt', not an array)"
    )
    np.savez(path, a=np.eye(2), b=np.eye(2))
    assert problem(read_matrix, path).startswith("holds 2 arrays; a matrix file holds one")


def test_errors_reach_the_model_key(tmp_path):
    path = tmp_path / "M.npy"
    path.write_text("1 0\n0 1\n")
    with pytest.raises(ModelError, match=r"^mass_matrix: is not a NumPy \.npy file"):
        MDOF(mass_matrix={"file": str(path)}, stiffness_matrix=[[1, 0], [0, 1]])
    with pytest.raises(ModelError, match=r"^matrices: is not a NumPy \.npz file"):
        MDOF(matrices=str(path.rename(tmp_path / "M.npz")))
