"""Records on disk: JSON Lines and Parquet parts give the same records, to the bit.

What is checked is exactness, not a formula: a float64 column holds an IEEE double exactly,
and JSON writes the shortest decimal that reads back as the same double (Python's ``repr``,
Steele & White / Gay), so a record read back from either store must compare equal to the
record computed, and ``float.hex`` of every number must agree. The sweep's numbers are the
closed form w_n = sqrt(k / m) (Rao, Mechanical Vibrations, 6th ed., section 2.2).
"""

import json
import math
import subprocess
import sys

import pytest

import aerovib
from aerovib import ModelError
from aerovib.sweeps import read_records, read_table
from aerovib.sweeps.run import DEFINITION, PARTS, RECORDS
from aerovib.sweeps.store import ParquetWriter, read_parts, records_to_table, table_to_records

pa = pytest.importorskip("pyarrow")
pq = pytest.importorskip("pyarrow.parquet")

SECTION = """
[model]
title = "section"
[system]
kind = "typical_section"
semichord = "0.5 m"
a = -0.2
x_theta = 0.1
mu = 20
r2 = 0.24
sigma = 0.4
omega_theta = "10 Hz"
[[analysis]]
kind = "flutter"
method = "p"
aerodynamics = "quasi_steady"
speed_max = "80 m/s"
points = 41
[sweep]
outputs = ["analysis.0.flutter_speed", "analysis.0.damping.max", "analysis.0.crossings",
           "system.natural_frequencies_rad_s", "system.mode_names", "system.mu",
           "analysis.0.unconverged_points"]
[[sweep.parameter]]
path = "system.mu"
values = [10, 20, 40]
[[sweep.parameter]]
path = "system.x_theta"
values = [0.05, 0.1, 0.6]
"""

SDOF = """
[model]
title = "machine"
[system]
kind = "sdof"
mass = "10 kg"
stiffness = "4 kN/m"
[sweep]
backend = "serial"
format = "parquet"
outputs = ["system.natural_frequency_rad_s"]
[[sweep.parameter]]
path = "system.mass"
start = "1 kg"
stop = "50 kg"
num = 50
"""


def hexes(value):
    """Every float in a JSON-ready value as its exact hexadecimal form."""
    if isinstance(value, float):
        return value.hex()
    if isinstance(value, dict):
        return {k: hexes(v) for k, v in value.items()}
    if isinstance(value, list):
        return [hexes(v) for v in value]
    return value


@pytest.fixture(scope="module")
def section():
    return aerovib.loads(SECTION, source="section.toml")


@pytest.fixture(scope="module")
def both(section, tmp_path_factory):
    """The section's sweep written as JSON Lines and as Parquet."""
    jsonl, parquet = tmp_path_factory.mktemp("jsonl"), tmp_path_factory.mktemp("parquet")
    a = aerovib.sweep(section, backend="serial", out=jsonl)
    b = aerovib.sweep(section, backend="serial", out=parquet, format="parquet")
    return a, b, jsonl, parquet


def test_parquet_and_jsonl_hold_the_same_records_to_the_bit(both):
    a, b, jsonl, parquet = both
    assert (a.format, b.format) == ("jsonl", "parquet")
    from_jsonl = sorted(read_records(jsonl / RECORDS), key=lambda r: r["index"])
    from_parquet = sorted(read_records(parquet), key=lambda r: r["index"])
    assert from_parquet == from_jsonl == a.records == b.records
    assert hexes(from_parquet) == hexes(from_jsonl)  # not only ==: the same doubles
    # the points that failed validation and the lists and tables among the outputs
    assert sum(r["status"] == "failed" for r in from_parquet) == 3
    assert from_parquet[0]["outputs"]["system.mode_names"] == ["plunge", "pitch"]
    assert from_parquet[0]["outputs"]["analysis.0.crossings"][0]["type"] == "flutter"
    assert json.loads((parquet / DEFINITION).read_text())["format"] == "parquet"
    assert not (parquet / RECORDS).exists()


def test_a_finished_sweep_merges_its_parts_into_one_any_reader_can_read(both):
    pd = pytest.importorskip("pandas")
    a, _, _, parquet = both
    files = sorted(p.name for p in (parquet / PARTS).iterdir())
    assert len(files) == 1 and files[0].startswith("part-") and files[0].endswith(".parquet")
    frame = pd.read_parquet(parquet / PARTS)  # no aerovib needed to read the records
    assert list(frame["index"]) == list(range(9))
    assert frame["system.mu"].tolist() == [10.0] * 3 + [20.0] * 3 + [40.0] * 3
    assert frame["analysis.0.flutter_speed"].dtype == "float64"
    assert frame.loc[2, "status"] == "failed" and "r2" in frame.loc[2, "error"]
    table = read_table(parquet)
    assert table.equals(a.table)  # the result's own table, from disk


def test_column_types_and_the_values_that_need_json():
    records = [
        {"index": 0, "parameters": {"p": -0.0, "q": "pk"},
         "outputs": {"x": 5e-324, "n": 2**62, "big": 2**70, "b": True, "s": "é ∞", "l": [1.5, None],
                     "d": {"k": [[1.0, 2.0]]}, "m": None, "p": 1.0},
         "status": "ok", "error": None, "warnings": ["did not converge"]},
        {"index": 7, "parameters": {"p": 1.7976931348623157e308, "q": "p"},
         "outputs": {"x": None, "n": None, "big": 3, "b": None, "s": None, "l": None, "d": None,
                     "m": None, "p": None},
         "status": "failed", "error": "machine.toml: [system].mass: must be positive"},
    ]  # fmt: skip
    outputs = ["x", "n", "big", "b", "s", "l", "d", "m", "p"]
    table = records_to_table(records, ["p", "q"], outputs)
    types = {f.name: str(f.type) for f in table.schema}
    assert types == {
        "index": "int64", "p": "double", "q": "string", "x": "double", "n": "int64",
        "big": "string", "b": "bool", "s": "string", "l": "string", "d": "string",
        "m": "double", "p (output)": "double", "status": "string", "error": "string",
        "warnings": "list<item: string>",
    }  # fmt: skip
    back = table_to_records(table)
    assert back == records and hexes(back) == hexes(records)
    assert math.copysign(1.0, back[0]["parameters"]["p"]) == -1.0  # -0.0 stays negative
    assert "warnings" not in back[1]


def test_parts_are_written_whole_or_not_at_all_and_read_once(tmp_path):
    records = [{"index": i, "parameters": {"m": float(i)}, "outputs": {"w": math.sqrt(i)},
                "status": "ok", "error": None} for i in range(6)]  # fmt: skip
    writer = ParquetWriter(tmp_path, ["m"], ["w"])
    writer.append(records[:2])
    writer.append(records[2:4])
    assert sorted(p.name for p in tmp_path.iterdir()) == [
        "part-000000.parquet", "part-000001.parquet"]  # fmt: skip
    # a crash while writing the third part leaves only its temporary file, which is not read
    (tmp_path / ".part-000002.parquet.tmp").write_bytes(b"PAR1 half a part")
    assert read_parts(tmp_path) == records[:4]
    assert read_parts(tmp_path, clean=True) == records[:4]
    assert not list(tmp_path.glob(".*.tmp"))
    # a crash between a merged part and the removal of the older ones: each index once
    again = ParquetWriter(tmp_path, ["m"], ["w"])
    assert again.next == 2
    again.append(records[4:])
    (tmp_path / "part-000009.parquet").write_bytes((tmp_path / "part-000000.parquet").read_bytes())
    assert sorted(r["index"] for r in read_parts(tmp_path)) == list(range(6))
    again.finish(records)
    assert [p.name for p in tmp_path.iterdir()] == ["part-000010.parquet"]
    assert read_parts(tmp_path) == records


def test_a_merge_while_reading_loses_nothing(tmp_path, monkeypatch):
    # a reader (a user's read_records, a watching test) lists the parts of a running sweep;
    # the sweep finishes and merges them before the reader opens the second: it reads
    # again, from the merged part, every record (was: "is not a Parquet part", the part gone)
    import aerovib.sweeps.store as store

    records = [{"index": i, "parameters": {"m": float(i)}, "outputs": {"w": math.sqrt(i)},
                "status": "ok", "error": None} for i in range(4)]  # fmt: skip
    writer = ParquetWriter(tmp_path, ["m"], ["w"])
    writer.append(records[:2])
    writer.append(records[2:])
    read_table = store.pyarrow_modules()[1].read_table
    opened = []

    def merge_after_the_first(path, *args, **kwargs):
        opened.append(path.name)
        if len(opened) == 2:
            writer.finish(records)
        return read_table(path, *args, **kwargs)

    monkeypatch.setattr(pq, "read_table", merge_after_the_first)
    assert read_parts(tmp_path) == records
    assert opened == ["part-000000.parquet", "part-000001.parquet", "part-000002.parquet"]


def test_a_part_that_is_not_one(tmp_path):
    (tmp_path / "part-000000.parquet").write_bytes(b"not parquet")
    with pytest.raises(ModelError, match=r"part-000000\.parquet: is not a Parquet part of sweep"):
        read_parts(tmp_path)
    pq.write_table(pa.table({"x": [1.0]}), tmp_path / "part-000000.parquet")
    with pytest.raises(ModelError, match=r"records \(it has no column index, status, error\)$"):
        read_records(tmp_path)


def test_format_from_the_model_file_and_resume_in_the_format_of_the_records(tmp_path):
    model = aerovib.loads(SDOF, source="machine.toml")
    first = aerovib.sweep(model, out=tmp_path)
    assert first.format == "parquet" and first.records[0]["outputs"] == {
        "system.natural_frequency_rad_s": math.sqrt(4000 / 1.0)
    }
    # a stop after part 0: the later parts are gone; resume computes only those points
    part = next((tmp_path / PARTS).iterdir())
    kept = pq.read_table(part).slice(0, 20)
    part.unlink()
    pq.write_table(kept, tmp_path / PARTS / "part-000000.parquet")
    plain = aerovib.loads(SDOF.replace('format = "parquet"\n', ""), source="machine.toml")
    again = aerovib.sweep(plain, out=tmp_path, resume=True)  # no format: the records'
    assert again.format == "parquet" and again.computed == 30
    assert again.records == first.records
    assert read_records(tmp_path) == first.records
    with pytest.raises(ModelError) as info:
        aerovib.sweep(plain, out=tmp_path, resume=True, format="jsonl")
    assert str(info.value) == (
        f"[sweep].format: {tmp_path} holds the parquet records of this sweep (records/): "
        "resume with format = 'parquet', or run without --resume to start again"
    )
    # a fresh run in the other format replaces the records
    jsonl = aerovib.sweep(plain, out=tmp_path)
    assert jsonl.format == "jsonl" and not (tmp_path / PARTS).exists()
    assert read_records(tmp_path) == first.records


def test_a_bad_format_and_a_missing_pyarrow(monkeypatch):
    with pytest.raises(ModelError) as info:
        aerovib.loads(SDOF.replace('format = "parquet"', 'format = "parket"'), source="m.toml")
    assert str(info.value) == (
        "m.toml: [sweep].format: must be one of jsonl, parquet (got 'parket') "
        "(did you mean 'parquet'?)"
    )
    import importlib.util

    real = importlib.util.find_spec
    monkeypatch.setattr(
        importlib.util, "find_spec", lambda name, *a: None if name == "pyarrow" else real(name, *a)
    )
    with pytest.raises(ModelError) as info:
        aerovib.loads(SDOF, source="m.toml")
    assert str(info.value) == (
        "m.toml: [sweep].format: 'parquet' needs pyarrow, which is not installed: "
        "pip install 'aerovib[parquet]' (or use format = 'jsonl')"
    )


def test_the_command_line_without_pyarrow_says_so_in_one_line(tmp_path):
    (tmp_path / "m.toml").write_text(SDOF.replace('format = "parquet"\n', ""))
    code = (
        "import sys; sys.modules['pyarrow'] = None; sys.argv = ['aerovib', 'sweep', 'm.toml', "
        "'--format', 'parquet']; from aerovib.cli import main; main()"
    )
    done = subprocess.run(
        [sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True, timeout=120
    )
    assert done.returncode == 2, done.stderr
    assert done.stderr.strip() == (
        "m.toml: [sweep].format: 'parquet' needs pyarrow, which is not installed: "
        "pip install 'aerovib[parquet]' (or use format = 'jsonl')"
    )
    assert not (tmp_path / "out").exists()  # nothing half-written


def test_the_report_says_where_the_records_are(both):
    from aerovib.sweeps.report import render_sweep_report

    a, b, _, _ = both
    assert "errors included, is in records/*.parquet.</footer>" in render_sweep_report(b, [])
    assert "errors included, is in sweep.jsonl.</footer>" in render_sweep_report(a, [])


def test_resume_of_a_sweep_stopped_before_its_first_record_takes_the_format_asked(tmp_path):
    plain = aerovib.loads(SDOF.replace('format = "parquet"\n', ""), source="machine.toml")
    aerovib.sweep(plain, out=tmp_path)
    (tmp_path / RECORDS).write_bytes(b"")  # stopped before its first batch
    again = aerovib.sweep(plain, out=tmp_path, resume=True, format="parquet")
    assert again.format == "parquet" and again.computed == 50 and not (tmp_path / RECORDS).exists()
    assert read_records(tmp_path) == again.records
