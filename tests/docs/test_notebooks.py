"""The site's notebooks in a kept kernel (docs/_ext/aerovib_notebooks.py): each notebook
starts as in a fresh kernel, errors are reported as myst-nb's own executor reports them, and
a dead kernel is replaced."""

import sys
from pathlib import Path

import pytest

pytest.importorskip("nbclient", reason="the docs extra runs the site's notebooks")
from nbclient.exceptions import CellExecutionError
from nbformat.v4 import new_code_cell, new_notebook

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "docs" / "_ext"))
import aerovib_notebooks as kept

pytestmark = pytest.mark.xdist_group("kept_kernel")  # one worker, one kernel for them all

WHERE = "import os\nprint(os.getpid(), os.getcwd())"


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    """Execute a notebook of the given cells in a folder of its own, in the kept kernel."""

    def execute(name, *cells):
        folder = tmp_path_factory.mktemp(name)
        nb = new_notebook(cells=[new_code_cell(c) for c in cells])
        return kept.execute_in_kept_kernel(nb, str(folder), 60, False), folder

    yield execute
    for client in kept._KEPT.values():
        kept._close(client)
    kept._KEPT.clear()


def text(result, cell=0):
    return "".join(o.get("text", "") for o in result.nb.cells[cell].outputs)


def test_each_notebook_starts_as_in_a_fresh_kernel(run):
    one, first = run("one", "x = 1\nimport matplotlib.pyplot as plt\nplt.figure()", WHERE)
    two, second = run(
        "two", "import matplotlib.pyplot as plt\nprint('x' in dir(), plt.get_fignums())", WHERE
    )
    assert one.err is None and two.err is None
    assert text(two) == "False []\n"  # the first one's names and figures are gone
    pid_one, cwd_one = text(one, 1).split()
    pid_two, cwd_two = text(two, 1).split()
    assert pid_one == pid_two  # one kernel, kept
    assert (Path(cwd_one), Path(cwd_two)) == (first, second)


def test_an_error_is_reported_and_the_next_notebook_runs(run):
    bad, _ = run("bad", "1 / 0", "print('never')")
    assert isinstance(bad.err, CellExecutionError) and "ZeroDivisionError" in bad.exc_string
    assert bad.nb.cells[1].outputs == []
    good, _ = run("good", "print(6 * 7)")
    assert good.err is None and text(good) == "42\n"


def test_a_dead_kernel_is_replaced(run):
    first, _ = run("first", WHERE)
    kept.run_sync(kept._KEPT[next(iter(kept._KEPT))].km.shutdown_kernel)(now=True)
    second, _ = run("second", WHERE)
    assert second.err is None
    assert text(first).split()[0] != text(second).split()[0]


def test_consecutive_prints_are_one_output(run):
    result, _ = run("prints", "import sys\nsys.stdout.write('a')\nsys.stdout.flush()\nprint('b')")
    assert [o.output_type for o in result.nb.cells[0].outputs] == ["stream"]
    assert text(result) == "ab\n"
