"""Opening files (aerovib.io.files): regular files only, bounded sizes, also for model files."""

from __future__ import annotations

import gzip
import io
import os
import threading

import pytest

import aerovib
from aerovib.errors import ModelError
from aerovib.io.files import Capped, read_bytes, size_text
from aerovib.model import loader


def message(function, *args):
    with pytest.raises(ModelError) as info:
        function(*args)
    return str(info.value)


def test_model_files_are_regular_files_of_bounded_size(tmp_path, monkeypatch):
    """Issue 22.2: `aerovib check /dev/zero` grew to 5 GB; a FIFO blocked forever."""
    assert message(aerovib.load, "/dev/zero") == (
        "/dev/zero: is not a regular file (a character device): give a model file"
    )
    fifo = tmp_path / "m.toml"
    os.mkfifo(fifo)
    found = {}
    reader = threading.Thread(target=lambda: found.update(text=message(aerovib.load, fifo)))
    reader.start()
    reader.join(10)
    assert not reader.is_alive(), "a FIFO blocked the loader"
    assert found["text"] == f"{fifo}: is not a regular file (a FIFO): give a model file"
    big = tmp_path / "big.toml"
    big.write_text("# " + "x" * 2044 + "\n")
    monkeypatch.setattr(loader, "MAX_MODEL_BYTES", 1000)
    assert message(aerovib.load, big) == (
        f"{big}: is 2 KiB, over the limit of 1000 bytes for a model file"
    )
    assert message(aerovib.load, tmp_path) == f"{tmp_path}: is a directory, not a model file"


def test_a_file_that_grows_past_its_limit(tmp_path):
    """/proc files say size 0 and go on: the read stops at the limit."""
    assert len(read_bytes("/proc/self/status", "status file", 1 << 20)) > 0
    assert message(read_bytes, "/proc/self/status", "status file", 10) == (
        "is over the limit of 10 bytes for a status file"
    )


def test_capped_decompression():
    data = gzip.compress(b"0" * 10_000)
    stream = io.BufferedReader(Capped(gzip.GzipFile(fileobj=io.BytesIO(data)), 20_000, "x"))
    assert stream.read() == b"0" * 10_000
    stream = io.BufferedReader(Capped(gzip.GzipFile(fileobj=io.BytesIO(data)), 5_000, "a .gz"))
    assert message(stream.read) == "expands to more than 4.88 KiB, the limit for a .gz"


def test_size_text():
    assert [size_text(n) for n in (0, 1023, 1024, 1.5 * 2**30)] == [
        "0 bytes",
        "1023 bytes",
        "1 KiB",
        "1.5 GiB",
    ]
