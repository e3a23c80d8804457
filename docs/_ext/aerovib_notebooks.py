"""Sphinx extension: the site's notebooks share a Jupyter kernel per reading process.

myst-nb runs each notebook (``nb_execution_mode = "force"``) in a kernel of its own, started
for it and shut down after it. Measured on 2 cores: starting a kernel costs about 0.9 s,
and the imports that every chapter repeats (numpy, matplotlib, aerovib) another 0.9 s,
against about 1.5 s of a chapter's own work. Here a process's first notebook starts the
kernel and the next notebooks that process reads reuse it, each after a reset: the
kernel's namespace emptied (IPython's ``%reset -f``) and its working directory the
notebook's folder, as a fresh kernel would start; its figures are already closed, as the
inline backend closes them after every cell. What a notebook leaves behind beyond that is
the modules it imported, and the modules' own state (aerovib keeps none that a notebook
sets, and draws its figures in an ``rc_context``). The kernel ends with its process.

Execution errors and timeouts are reported as myst-nb's own executor reports them (the
build fails on the first, ``nb_execution_raise_on_error``); a kernel that cannot be reset
(it died) is replaced by a new one.
"""

from __future__ import annotations

import multiprocessing.util
import os
import time
import traceback
from typing import Any

from jupyter_cache.executors.utils import ExecutionResult
from jupyter_core.utils import run_sync
from nbclient import NotebookClient
from nbclient.exceptions import CellExecutionError, CellTimeoutError
from nbformat import NotebookNode

RESET = """\
%reset -f
import os as _os
_os.chdir({cwd!r})
del _os
"""
"""What a kept kernel runs before the next notebook: a fresh kernel's namespace and folder."""

_KEPT: dict[int, NotebookClient] = {}
"""The client of each process's kept kernel, by process id (reading processes are forked:
a child must not use its parent's kernel)."""


def _close(client: NotebookClient) -> None:
    """Shut the kept kernel down (at the end of its process)."""
    try:
        client._cleanup_kernel()
    except Exception:  # the process is ending: the kernel exits with it
        pass


def _reset(kept: NotebookClient, cwd: str) -> bool:
    """Reset the kept kernel for a notebook in ``cwd``; False if it no longer answers."""

    async def run() -> bool:
        if not await kept.km.is_alive():
            return False
        reply = await kept.kc.execute_interactive(
            RESET.format(cwd=cwd), store_history=False, timeout=60, output_hook=lambda _: None
        )
        return reply["content"]["status"] == "ok"

    try:
        return run_sync(run)()
    except Exception:  # a stuck kernel: start another
        return False


def _join_streams(nb: NotebookNode) -> None:
    """Join each cell's consecutive outputs to the same stream, as Jupyter shows them (a
    kernel sends a print as one message or as several, as its output thread flushes)."""
    for cell in nb.cells:
        joined: list[Any] = []
        for output in cell.get("outputs", ()):
            last = joined[-1] if joined else None
            if (
                output.output_type == "stream"
                and last is not None
                and last.output_type == "stream"
                and last.name == output.name
            ):
                last.text += output.text
            else:
                joined.append(output)
        if "outputs" in cell:
            cell.outputs = joined


def execute_in_kept_kernel(
    nb: NotebookNode,
    cwd: str | None,
    timeout: int | None,
    allow_errors: bool,
    meta_override: bool = True,
    record_timing: bool = False,
    **kwargs: Any,
) -> ExecutionResult:
    """``jupyter_cache.executors.utils.single_nb_execution``, in this process's kept kernel.

    The same arguments and result: ``nb`` executed in place, in ``cwd``; a cell's error or
    timeout in the result's ``err`` and ``exc_string``.
    """
    if meta_override and "execution" in nb.metadata:
        timeout = nb.metadata.execution.get("timeout", timeout)
        allow_errors = nb.metadata.execution.get("allow_errors", allow_errors)
    cwd = os.path.abspath(cwd or os.getcwd())
    pid = os.getpid()
    kept = _KEPT.get(pid)
    if kept is not None and not _reset(kept, cwd):
        _close(_KEPT.pop(pid))
        kept = None
    client = NotebookClient(
        nb,
        resources={"metadata": {"path": cwd}},
        timeout=timeout,
        allow_errors=allow_errors,
        record_timing=record_timing,
        km=None if kept is None else kept.km,
        **kwargs,
    )
    if kept is not None:
        client.kc = kept.kc
    error = exc_string = None
    start = time.perf_counter()
    try:
        client.execute(cleanup_kc=False)
    except (CellExecutionError, CellTimeoutError) as err:
        error, exc_string = err, traceback.format_exc()
    _join_streams(nb)
    if kept is None and client.kc is not None:
        _KEPT[pid] = client
        multiprocessing.util.Finalize(None, _close, args=(client,), exitpriority=10)
    return ExecutionResult(nb, cwd, time.perf_counter() - start, error, exc_string)


def setup(app: Any) -> dict[str, Any]:
    # myst-nb's direct executor (modes "force" and "auto") calls this name
    from myst_nb.core.execute import direct

    direct.single_nb_execution = execute_in_kept_kernel
    return {"parallel_read_safe": True, "parallel_write_safe": True}
