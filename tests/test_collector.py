"""The garbage collector kept to the objects that can be garbage (aerovib.numerics.collector).

What is measured is in the module's docstring (CPU of the collector, timed with
``gc.callbacks``); here, that each process sets what it says, and that garbage is still
collected.
"""

import gc
import subprocess
import sys
import weakref

from aerovib.numerics.collector import YOUNG_OBJECTS, collect_less_often, only_new_objects


class _Node:
    """An object in a reference cycle: only the garbage collector frees it."""

    def __init__(self) -> None:
        self.me = self


def _threshold_in(code: str) -> tuple[int, ...]:
    done = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, stdin=subprocess.DEVNULL
    )
    return tuple(int(x) for x in done.stderr.split()[-3:])


def test_the_command_and_its_figure_process_collect_less_often():
    default = _threshold_in("import gc, sys; print(*gc.get_threshold(), file=sys.stderr)")
    command = (
        "import gc, sys\n"
        "from aerovib.cli import main\n"
        "sys.argv = ['aerovib', '--version']\n"
        "try:\n    main()\nexcept SystemExit:\n    pass\n"
        "print(*gc.get_threshold(), file=sys.stderr)\n"
    )
    # the figure process with nothing sent: stdin closed, it returns
    figures = (
        "import gc, sys\n"
        "from aerovib.report.figure_process import _serve\n"
        "_serve(('svg',), 0)\n"
        "print(*gc.get_threshold(), file=sys.stderr)\n"
    )
    assert _threshold_in(command) == (YOUNG_OBJECTS, *default[1:])
    assert _threshold_in(figures) == (YOUNG_OBJECTS, *default[1:])


def test_collect_less_often_keeps_the_older_generations_and_still_collects():
    before = gc.get_threshold()
    try:
        gc.set_threshold(700, 7, 9)
        collect_less_often()
        assert gc.get_threshold() == (YOUNG_OBJECTS, 7, 9)
        made = _Node()
        gone = weakref.ref(made)
        del made
        # enough new containers kept alive for a young collection
        cycles = [_Node() for _ in range(YOUNG_OBJECTS + 1000)]
        del cycles
        assert gone() is None  # collected without gc.collect()
    finally:
        gc.set_threshold(*before)


def test_only_new_objects_freezes_the_old_and_gives_them_back():
    gc.unfreeze()  # whatever this test process froze before
    old = _Node()
    with only_new_objects():
        assert gc.get_freeze_count() > 0
        made = _Node()
        gone = weakref.ref(made)
        del made
        gc.collect()
        assert gone() is None  # the new garbage is collected
    assert gc.get_freeze_count() == 0
    gone = weakref.ref(old)
    del old
    gc.collect()
    assert gone() is None  # the old objects are collectable again


def test_only_new_objects_leaves_someone_elses_freeze_alone():
    gc.freeze()
    try:
        frozen = gc.get_freeze_count()
        with only_new_objects():
            pass
        # still frozen (the count drops only by the frozen objects freed meanwhile)
        assert gc.get_freeze_count() > frozen // 2
    finally:
        gc.unfreeze()
