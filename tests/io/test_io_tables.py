"""The one CSV reader (aerovib.io.tables): rules, limits, and messages that never echo data."""

from __future__ import annotations

import os
import threading

import numpy as np
import pytest

from aerovib.errors import ModelError
from aerovib.io import tables
from aerovib.io.tables import MAX_CELL, describe_header, read_columns, read_csv

SHADOW = "root:$6$Gq2hL0kP$u1/very.secret.hash:19000:0:99999:7:::\n"


def write(path, content):
    path.write_bytes(content if isinstance(content, bytes) else content.encode("utf-8"))
    return path


def problem(path, **kwargs):
    with pytest.raises(ModelError) as info:
        read_csv(path, **kwargs)
    (one,) = info.value.problems
    assert "\n" not in str(one)
    return str(one)


def test_columns_comments_delimiters_bom_and_case(tmp_path):
    path = write(tmp_path / "a.csv", "\ufeff# measured\n\nTime ; X [m]\n0;1\n\n 0.5 ; -2e-3\n")
    table = read_csv(path)
    assert list(table) == ["time", "x [m]"]
    np.testing.assert_array_equal(table["time"], [0.0, 0.5])
    np.testing.assert_array_equal(table["x [m]"], [1.0, -2e-3])
    path = write(tmp_path / "t.csv", "time\tvalue\tnote\n0\t1\tanything\n1\t2\t\n")
    names, columns = read_columns(path, lambda names: ["value"])
    assert names == ["time", "value", "note"] and columns["value"].tolist() == [1.0, 2.0]


def test_quoted_cells(tmp_path):
    path = write(tmp_path / "q.csv", '"time","value"\n"0","1.5"\n1,"2"\n')
    assert read_csv(path)["value"].tolist() == [1.5, 2.0]


@pytest.mark.parametrize(
    ("content", "message"),
    [
        ("time,x\n0,1\n1,abc\n", "line 3, column 'x': not a number"),
        ("time,x\n0,1\n1,\n", "line 3, column 'x': empty cell"),
        ("time,x\n0,1\n1,nan\n", "line 3, column 'x': nan is not a finite number"),
        ("time,x\n0,1\n1,-inf\n", "line 3, column 'x': -inf is not a finite number"),
        ("time,x\n0,1,2\n", "line 2: 3 fields where the header has 2"),
        ("time,TIME\n0,1\n", "line 1: the header row repeats a column name"),
        ("time,x\n", "has a header row but no data rows"),
        ("", "is empty: expected a header row naming the columns, then data rows"),
        ('time,x\n0,"1\n', 'line 2: a quote (") is not closed'),
        ('time,x\n0,"1"2\n', "line 2: a quoted cell has text after its closing quote"),
    ],
)
def test_rules(tmp_path, content, message):
    assert problem(write(tmp_path / "d.csv", content)) == message


def test_a_300_digit_number_is_not_echoed(tmp_path):
    """Issue 22.16: a number beyond float64 (1e400 here, 401 digits) is named, not shown."""
    digits = "1" + "0" * 400
    text = problem(write(tmp_path / "f.csv", f"time,value\n0,1\n1,{digits}\n"))
    assert text == (
        "line 3, column 'value': a number beyond the float64 range (1.8e308) is not a finite number"
    )
    assert "0000" not in text


def test_a_cell_over_the_limit_and_a_long_line_give_one_line(tmp_path):
    path = write(tmp_path / "big.csv", "time,x\n0," + "1" * (MAX_CELL + 1) + "\n")
    assert problem(path) == "line 2: a cell is longer than 131,072 characters (the limit)"
    path = write(tmp_path / "wide.csv", "time,x\n" + "1," * (tables.MAX_LINE // 2 + 10) + "\n")
    assert problem(path) == "line 2: longer than 1,048,576 characters (the limit)"


def test_row_limit(tmp_path, monkeypatch):
    monkeypatch.setattr(tables, "MAX_ROWS", 3)
    path = write(tmp_path / "rows.csv", "t\n1\n2\n3\n")
    assert read_csv(path)["t"].tolist() == [1.0, 2.0, 3.0]
    write(path, "t\n1\n2\n3\n4\n")
    assert problem(path) == "has more than 3 data rows (the limit)"


def test_binary_and_encoding(tmp_path):
    assert problem(write(tmp_path / "p.csv", b"\x89PNG\r\n\x1a\n\0\0")) == (
        "is not a CSV file (binary data)"
    )
    assert (
        problem(write(tmp_path / "l.csv", b"t,x\n0,\xe9\n")) == "is not a CSV file (not UTF-8 text)"
    )
    later_nul = b"t,x\n" + b"0,1\n" * 5000 + b"0,\0\n"
    assert problem(write(tmp_path / "n.csv", later_nul)) == "is not a CSV file (binary data)"


def test_file_contents_are_never_echoed(tmp_path):
    """Issue 22.5: a password file given as data is described, not printed."""
    path = write(tmp_path / "shadow", SHADOW + "daemon:*:19000:0:99999:7:::\n")
    for columns in (None, ["time"]):
        text = problem(path, columns=columns)
        assert "$6$" not in text and "secret" not in text and "root" not in text
    assert problem(path) == "line 2, column 1: not a number"
    assert problem(path, columns=["time"]) == (
        "missing column 'time' (the header row has 1 cell that is not a column name)"
    )


def test_describe_header():
    assert describe_header(["time", "x [m]", "F (N)"]) == "'time', 'x [m]', 'F (N)'"
    assert describe_header(["time", "a=b"]) == "1 cell that is not a column name (of 2)"
    assert describe_header(["$1", "$2"]) == "2 cells that are not a column name"


def test_only_regular_files(tmp_path):
    assert problem(tmp_path / "none.csv") == "no such file"
    assert problem(tmp_path) == "is a directory, not a CSV file"
    fifo = tmp_path / "fifo.csv"
    os.mkfifo(fifo)
    done = threading.Event()
    result = {}

    def read():
        try:
            read_csv(fifo)
        except ModelError as error:
            result["message"] = str(error)
        done.set()

    threading.Thread(target=read, daemon=True).start()
    assert done.wait(10), "a FIFO blocked the reader"
    assert result["message"] == "is not a regular file (a FIFO): give a CSV file"
    assert problem("/dev/zero") == "is not a regular file (a character device): give a CSV file"
