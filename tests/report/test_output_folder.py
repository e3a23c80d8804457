"""The output folder is one transaction (issue 22.8), and each figure is drawn once (15.3)."""

from __future__ import annotations

import errno
import functools
import json
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from aerovib.model.loader import loads, run
from aerovib.report import figures as figmod
from aerovib.report import output
from aerovib.report.figures import render_figures
from aerovib.report.output import OutputError, check_out_dir, recover, write_outputs

MODEL = """
[model]
title = "{title}"
[system]
kind = "sdof"
mass = "10 kg"
stiffness = "4 kN/m"
damping_ratio = 0.05
"""
FREE = """
[[analysis]]
kind = "free"
initial_displacement = "10 mm"
points = 101
"""


@functools.cache
def make_run(title="A", analyses=1):
    return run(loads(MODEL.format(title=title) + FREE * analyses, source="machine.toml"))


@functools.cache
def drawn(title="A", analyses=1):
    """The figures of :func:`make_run` (rendered once for the whole module: drawing is the
    slow part, and the tests of the folder do not depend on it)."""
    return render_figures(make_run(title, analyses))


def write(out, title="A", analyses=1):
    return write_outputs(make_run(title, analyses), out, figures=drawn(title, analyses))


def hidden(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.parent.iterdir() if p.name.startswith("."))


def figures_of(folder: Path) -> list[str]:
    return sorted(p.name for p in (folder / "figures").iterdir())


def test_a_later_run_with_fewer_analyses_leaves_no_figure_behind(tmp_path):
    out = tmp_path / "out" / "machine"
    write(out, "A", analyses=3)
    assert len([f for f in figures_of(out) if f.startswith("2_")]) > 0
    written = write(out, "B", analyses=1)
    assert figures_of(out) == sorted(Path(n).name for n in written if n.startswith("figures/"))
    assert not [f for f in figures_of(out) if f.startswith(("1_", "2_"))]
    assert json.loads((out / "results.json").read_text())["model"]["title"] == "B"
    assert hidden(out) == []


def test_other_entries_are_carried_over(tmp_path):
    out = tmp_path / "machine"
    write(out, "A")
    (out / "sweep").mkdir()
    (out / "sweep" / "sweep.jsonl").write_text('{"index": 0}\n')
    (out / "notes.txt").write_text("mine")
    (out / ".results.json.abc.tmp").write_text("left by an older version")
    os.chmod(out, 0o750)
    write(out, "B")
    assert (out / "sweep" / "sweep.jsonl").read_text() == '{"index": 0}\n'
    assert (out / "notes.txt").read_text() == "mine"
    assert not (out / ".results.json.abc.tmp").exists()
    assert out.stat().st_mode & 0o777 == 0o750  # the folder keeps its permissions
    assert hidden(out) == []


def full_disk(path, data):
    raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC), str(path))


def test_a_full_disk_leaves_the_old_set(tmp_path, monkeypatch):
    out = tmp_path / "machine"
    write(out, "A", analyses=2)
    before = {p: p.read_bytes() for p in out.rglob("*") if p.is_file()}
    monkeypatch.setattr(output, "_write_file", full_disk)
    with pytest.raises(OutputError) as info:
        write(out, "B", analyses=1)
    assert str(info.value) == f"cannot write {out}: No space left on device"
    assert info.value.exit_code == 1
    assert {p: p.read_bytes() for p in out.rglob("*") if p.is_file()} == before
    assert hidden(out) == []


def test_a_failed_swap_keeps_the_old_set_and_what_it_carried(tmp_path, monkeypatch):
    out = tmp_path / "machine"
    write(out, "A")
    (out / "notes.txt").write_text("mine")
    before = {p: p.read_bytes() for p in out.rglob("*") if p.is_file()}

    def busy(a, b):
        raise OSError(errno.EBUSY, os.strerror(errno.EBUSY), str(b))

    monkeypatch.setattr(output, "_exchange", busy)
    with pytest.raises(OutputError, match="Device or resource busy"):
        write(out, "B")
    assert {p: p.read_bytes() for p in out.rglob("*") if p.is_file()} == before
    assert hidden(out) == []


def test_a_folder_that_cannot_be_made(tmp_path, monkeypatch):
    def read_only(*args, **kwargs):
        raise OSError(errno.EROFS, os.strerror(errno.EROFS))

    monkeypatch.setattr(output.tempfile, "mkdtemp", read_only)
    with pytest.raises(OutputError, match=r"^cannot write .*: Read-only file system$"):
        write(tmp_path / "machine")
    assert not (tmp_path / "machine").exists()


def test_wrong_places_are_refused_before_anything_is_written(tmp_path, monkeypatch):
    afile = tmp_path / "results"
    afile.write_text("a file")
    cases = {
        afile: f"{afile}: is a file, where the output folder goes",
        afile / "sub": f"{afile}: is a file, where a parent of {afile / 'sub'} goes",
    }
    out = tmp_path / "machine"
    (out / "figures").parent.mkdir()
    (out / "figures").write_text("a file")
    cases[out] = f"{out / 'figures'}: is a file, where the figures folder goes"
    other = tmp_path / "other"
    (other / "results.json").mkdir(parents=True)
    (tmp_path / "work").mkdir()
    cases[other] = f"{other / 'results.json'}: is a folder, where the results.json file goes"
    for place, message in cases.items():
        with pytest.raises(OutputError) as info:
            write(place)
        assert str(info.value) == message and info.value.exit_code == 2
    assert afile.read_text() == "a file" and (out / "figures").read_text() == "a file"
    monkeypatch.chdir(tmp_path / "work")
    with pytest.raises(OutputError, match="is the working folder"):
        check_out_dir(".")
    with pytest.raises(OutputError, match="is the working folder"):
        check_out_dir(tmp_path)


def dead_pid() -> int:
    child = subprocess.Popen([sys.executable, "-c", "pass"])
    child.wait()
    return child.pid


def test_stale_temporaries_of_killed_runs_are_cleaned_up(tmp_path):
    out = tmp_path / "machine"
    write(out, "A")
    pid = dead_pid()
    prefix = f".machine.aerovib-{pid}-"
    (tmp_path / f"{prefix}x1.tmp" / "figures").mkdir(parents=True)  # cut while writing
    (tmp_path / f"{prefix}x2.old").mkdir()  # cut before removing the old set
    live = tmp_path / f".machine.aerovib-{os.getpid()}-x3.tmp"  # a run still going: kept
    live.mkdir()
    write(out, "B")
    assert hidden(out) == [live.name]


def test_a_cut_fallback_swap_is_completed(tmp_path):
    """Without an atomic exchange the swap is two renames; a kill between them leaves the
    new complete set as .new and no folder: the next writer puts it in place."""
    out = tmp_path / "machine"
    write(out, "A")
    new = tmp_path / f".machine.aerovib-{dead_pid()}-x.new"
    old = new.with_suffix(".old")
    write(new, "B")  # a complete set
    os.rename(out, old)
    recover(out)
    assert json.loads((out / "results.json").read_text())["model"]["title"] == "B"
    assert hidden(out) == []


def test_the_fallback_swap_when_the_file_system_cannot_exchange(tmp_path, monkeypatch):
    monkeypatch.setattr(output, "_exchange", lambda a, b: False)
    out = tmp_path / "machine"
    write(out, "A", analyses=2)
    (out / "notes.txt").write_text("mine")
    write(out, "B", analyses=1)
    assert json.loads((out / "results.json").read_text())["model"]["title"] == "B"
    assert (out / "notes.txt").read_text() == "mine"
    assert not [f for f in figures_of(out) if f.startswith("1_")]
    assert hidden(out) == []


WRITER = """
import os, random, signal, sys, time
from aerovib.model.loader import loads, run
from aerovib.report.figures import render_figures
from aerovib.report.output import write_outputs
model = '''{model}'''
free = '''{free}'''
runs = [run(loads(model.format(title=t) + free * n, source="m.toml")) for t, n in (("A", 1), ("B", 3))]
sets = [(r, render_figures(r)) for r in runs]
out, kills = sys.argv[1], int(sys.argv[2])
write_outputs(sets[0][0], out, figures=sets[0][1])
rng = random.Random(22)
for _ in range(kills):
    child = os.fork()
    if child == 0:  # the writer: two different sets in turn, until killed
        i = 1
        while True:
            r, figures = sets[i % 2]
            write_outputs(r, out, figures=figures)
            i += 1
    time.sleep(rng.uniform(0.0, 0.5))
    os.kill(child, signal.SIGKILL)
    os.waitpid(child, 0)
    print("killed", flush=True)
    sys.stdin.readline()  # the test has looked at the folder
print("done", flush=True)
"""


def complete(out: Path) -> str:
    """The title of the set in ``out``, after checking that the set is whole and one run's."""
    doc = json.loads((out / "results.json").read_text())
    title, count = doc["model"]["title"], len(doc["analyses"])
    page = (out / "report.html").read_text()
    assert page.rstrip().endswith("</html>") and f"<h1>{title}</h1>" in page
    stems = {name.split("_")[0] for name in figures_of(out)}
    assert stems == {"system", *map(str, range(count))}, (title, figures_of(out))
    return title


def test_a_killed_writer_leaves_a_complete_old_or_new_set(tmp_path):
    """SIGKILL at random moments of a process that writes two different sets in turn (each
    writer is forked from one process that has rendered both sets, so that a kill can come
    at any point of many writes)."""
    script = tmp_path / "writer.py"
    script.write_text(textwrap.dedent(WRITER).format(model=MODEL, free=FREE))
    out = tmp_path / "machine"
    env = {**os.environ, "MPLBACKEND": "Agg"}
    kills = 12
    seen = set()
    process = subprocess.Popen(
        [sys.executable, str(script), str(out), str(kills)],
        stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True, env=env,
    )  # fmt: skip
    try:
        for _ in range(kills):
            assert process.stdout.readline().strip() == "killed"
            seen.add(complete(out))
            process.stdin.write("next\n")
            process.stdin.flush()
        assert process.stdout.readline().strip() == "done"
    finally:
        process.kill()
        process.communicate(timeout=30)
    assert seen <= {"A", "B"}
    write(out, "C")  # the next run cleans up what the kills left
    assert complete(out) == "C" and hidden(out) == []


# --- figures: drawn once, in the formats asked -----------------------------------------------


@pytest.fixture
def draws(monkeypatch):
    """Counts the drawings of each figure (calls of the plot function)."""
    counts: dict[str, int] = {}
    real = figmod.render

    def counting(plotter, title, name="plot", formats=figmod.FORMATS):
        def counted(ax):
            counts[title] = counts.get(title, 0) + 1
            return plotter(ax)

        return real(counted, title, name, formats)

    monkeypatch.setattr(figmod, "render", counting)
    return counts


def test_each_figure_is_drawn_once_for_svg_and_png(tmp_path, draws):
    written = write_outputs(make_run(analyses=2), tmp_path / "m")
    pngs = [n for n in written if n.endswith(".png")]
    assert len(draws) == len(pngs) >= 3 and set(draws.values()) == {1}
    page = (tmp_path / "m" / "report.html").read_text()
    assert page.count("<svg") == len(pngs)


@pytest.mark.parametrize(
    ("formats", "svgs", "pngs", "images"),
    [("svg", True, False, False), ("png", False, True, True), ("none", False, False, False)],
)
def test_figure_formats(tmp_path, draws, formats, svgs, pngs, images):
    out = tmp_path / "m"
    write_outputs(make_run(analyses=1), out, figure_formats="both")
    draws.clear()
    written = write_outputs(make_run(analyses=1), out, figure_formats=formats)
    page = (out / "report.html").read_text()
    assert ("<svg" in page) is svgs
    assert ("data:image/png;base64," in page) is images
    assert (out / "figures").exists() is pngs
    assert any(n.startswith("figures/") for n in written) is pngs
    if formats == "none":
        assert "<figure" not in page and draws == {}  # nothing drawn
    else:
        assert set(draws.values()) == {1}  # each figure drawn once


def test_unknown_figure_format():
    with pytest.raises(ValueError, match="figure_formats must be one of both, svg, png, none"):
        write_outputs(make_run(), "never", figure_formats="jpeg")


def test_big_arrays_are_written_meanwhile_in_the_same_transaction(tmp_path, monkeypatch):
    """arrays.npz is written in a thread while the figures are drawn: its content is the
    run's arrays, and a failure writing it leaves the old set as any other failure does."""
    import numpy as np

    long = run(loads(MODEL.format(title="L") + FREE.replace("101", "150001")))
    out = tmp_path / "machine"
    written = write_outputs(long, out, figure_formats="none")
    assert set(written) == {"results.json", "report.html", "arrays.npz"}
    doc = json.loads((out / "results.json").read_text())
    reference = doc["analyses"][0]["results"]["displacement"]
    with np.load(out / "arrays.npz") as npz:
        assert np.array_equal(npz[reference["name"]], long.analyses[0].result.displacement)
    before = {p: p.read_bytes() for p in out.rglob("*") if p.is_file()}
    real = output._write_file

    def full_on_npz(path, data):
        if path.name == "arrays.npz":
            full_disk(path, data)
        real(path, data)

    monkeypatch.setattr(output, "_write_file", full_on_npz)
    with pytest.raises(OutputError) as info:
        write_outputs(long, out, figure_formats="none")
    assert str(info.value) == f"cannot write {out}: No space left on device"
    assert {p: p.read_bytes() for p in out.rglob("*") if p.is_file()} == before
    assert hidden(out) == []


@pytest.mark.parametrize(
    ("formats", "imported", "not_imported"),
    [
        ((), [], ["matplotlib"]),
        (("png",), ["matplotlib.backends.backend_agg"], ["matplotlib.backends.backend_svg"]),
        (
            ("svg", "png"),
            ["matplotlib.backends.backend_svg", "matplotlib.backends.backend_agg"],
            [],
        ),
    ],
)
def test_prepare_imports_what_the_figure_formats_need(formats, imported, not_imported):
    """The figure process calls prepare before its first figure: it imports only what the
    formats asked for will use (nothing of matplotlib with --figures none)."""
    code = (
        "import json, sys\n"
        "from aerovib.report.figures import prepare\n"
        f"prepare({formats!r})\n"
        "print(json.dumps(sorted(sys.modules)))\n"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    modules = set(json.loads(done.stdout))
    assert all(m in modules for m in imported), done.stderr
    assert not any(m in modules for m in not_imported)


def test_arrays_npz_holds_what_np_savez_writes(tmp_path):
    """arrays.npz is written from each array's memory: every member (its .npy header and
    bytes) is the one np.savez writes, for C and Fortran order, strided views, complex,
    integer, boolean and empty arrays; np.load reads each back."""
    import io
    import zipfile

    import numpy as np

    rng = np.random.default_rng(1)
    square = rng.standard_normal((300, 7))
    arrays = {
        "c": square,
        "fortran": np.asfortranarray(square),
        "strided": square[::3, 1::2],
        "complex": square[:, :2] @ np.array([1.0, 1j]),
        "int": np.arange(-5, 5, dtype=np.int32),
        "bool": square > 0,
        "empty": np.empty((0, 3)),
    }
    ours, theirs = io.BytesIO(), io.BytesIO()
    output._npz(arrays)(ours)
    np.savez(theirs, **arrays)
    with zipfile.ZipFile(ours) as a, zipfile.ZipFile(theirs) as b:
        assert a.namelist() == b.namelist() == [f"{name}.npy" for name in arrays]
        for name in a.namelist():
            assert a.read(name) == b.read(name), name
    ours.seek(0)
    with np.load(ours) as npz:
        for name, array in arrays.items():
            loaded = npz[name]
            assert loaded.dtype == array.dtype and np.array_equal(loaded, array), name
