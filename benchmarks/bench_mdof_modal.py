"""Modal analysis: aerovib against dense scipy.linalg.eigh (2,000 DOF, lowest 10 modes) and
against a direct call of the sparse solver it wraps (eigsh shift-invert, 1,000,000 DOF); and
``aerovib run`` on a 1,000,000-DOF chain model, report and figures included, against a script
that calls ``eigsh(K, k=10, sigma=0)``, both timed as whole processes.

The model is the equal-mass fixed-free chain, whose frequencies are known in closed form:
w_j = 2 sqrt(k/m) sin((2j - 1) pi / (2 (2n + 1))).

Timings that were noted in the code (the 1e6-DOF chain, 10 modes, CPU of one process on the
loaded 2-core machine):

- ``numerics/eigen.py`` runs ARPACK in its standard mode for a diagonal M (on D^1/2 (K -
  sigma M)^-1 D^1/2): the Lanczos iteration 2.3-2.4 s against 2.7-3.0 s in the generalized
  mode with M as an operator.
- The eigen post-processing (Rayleigh-Ritz refinement, M-normalization, residuals) with
  one n-by-k temporary per step instead of up to five: ``modal_analysis`` 4.6 s of CPU
  before, 3.5 s after, the Lanczos change included. A new 80 MB array costs 0.02-0.15 s of
  page faults (more on a loaded machine), about what the work on it costs.

How the CLI row is timed: the bare script and ``aerovib run`` alternate, twice (once with
``--quick``), as whole processes under the same ``nice``, and each side's shortest wall time
is kept, so that a burst of load from elsewhere does not decide the ratio; the accuracy
column gives both sides' CPU time (children included) too. Wall time is what the row
compares, and the bare script's eigsh may run two OpenBLAS threads: at load 2 it took
4.0-4.7 s of wall for 6.8-7.2 s of CPU, so where a core is free it has two, and ``aerovib
run`` (ARPACK on one BLAS thread, 5.2-6.3 s) was behind; at load 4 the bare script took
6.5-7.4 s and ``aerovib run`` was ahead (ratios 1.08-1.11). A Lanczos of 500,000 DOFs or
more now runs on the environment's BLAS threads as the bare script's does
(``aerovib.numerics.eigen.WIDE_LANCZOS``): ``modal_analysis`` of the chain 2.41-2.77 s
against 2.82-3.16 s on one thread, and in ``make bench`` the CLI row went from 0.71-0.74x to
0.82x (4.34 s against 3.55 s; by hand, alternating, best 4.43 s against 3.52 s). The max
residual moves in its fifth digit with the thread count (1.315227e-4 against 1.315294e-4 on
one), and is the same from run to run on one set-up.
Where ``aerovib run`` on the 1e6-DOF chain spends its wall time (timestamps in the process,
with the figure process of ``aerovib.report.figure_process``): the interpreter, the command
line, the model's modules and its K and M 0.45-0.8 s (the bare script's imports and K:
0.32-0.34 s), the eigen-solve 1.7-2.3 s (ARPACK's dsaupd 1.1 s, the 34 tridiagonal solves
0.24 s, the Ritz vectors, refinement, M-normalization and checks 0.4-0.6 s; the bare
script's eigsh 2.5-2.9 s), then 0.3-0.5 s for the outputs: arrays.npz (the two mode-shape
sets, 160 MB, 0.12-0.3 s) in a thread, and the figures, sent pickled (0.03 s) to the figure
process, which draws them in 0.3-0.4 s with a fork of it. Before the figure process a
thread imported matplotlib beside the solve (0.6 s of Python that took the GIL in turns
with it: the solve 2.1-2.9 s) and the figures took 0.55-0.62 s after it, so the row was
0.7-0.89x; with it, 0.9-1.05x, at parity within this machine's noise (the figures cost
0.1-0.3 s over ``--figures none``). The figure process imports matplotlib in a nice-19
thread, which gets a core only once OpenBLAS's idle threads sleep: at OpenBLAS's default
they spin 2^28 cycles after each call, longer than a Lanczos step, and the process was
ready only after the solve (2.0-2.2 s); the ``aerovib`` command sets
``OPENBLAS_THREAD_TIMEOUT=20`` (1.16-1.45 s, the solve unchanged). At nice 0 the same
process lengthened the solve by 0.3-0.6 s.
Tried and dropped, each measured side by side with main in one script on the loaded
machine: the figures drawn in two processes (a forked child drawing every second one, its
parent's objects frozen for the collector): half the parent's drawing CPU, but the same wall
time where no core is free (ratios 1.01-1.47 at load 3.5-6 against main's 0.82-1.11, and
0.65-0.89 against 0.70-0.80 at load 2: round to round the noise exceeds the gain); and a
process forked before the analyses that imports matplotlib on the other core (off the GIL
that ARPACK's loop holds) and draws from the run sent to it pickled (136 MB, about 0.45 s
through the pipe): wall ratios 0.92, 0.90, 0.78 against 1.00, 0.90, 0.99. Also dropped:
the chain's K and M built as CSR arrays directly rather than through ``sp.diags`` (the same
0.1 s, page faults included), and a shorter GIL switch interval beside the imports' thread
(above).
"""

import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import scipy.linalg as la
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from run import Row, best_of
from threadpoolctl import threadpool_limits

from aerovib.mdof import MDOF, modal_analysis


def exact(n: int, count: int = 10) -> np.ndarray:
    j = np.arange(1, count + 1)
    return 2 * np.sin((2 * j - 1) * np.pi / (2 * (2 * n + 1)))


def error(w: np.ndarray, n: int) -> float:
    return float(np.max(np.abs(w / exact(n, len(w)) - 1)))


def run(quick: bool = False) -> list[Row]:
    rows = []
    n = 500 if quick else 2000
    chain = {"count": n, "mass": 1.0, "stiffness": 1.0}
    sparse = MDOF(chain=chain)
    K, M = sparse.K.toarray(), sparse.M.toarray()

    def baseline_dense():  # frequencies and mode shapes, as the modal analysis gives
        values, _ = la.eigh(K, M, subset_by_index=[0, 9])
        return np.sqrt(values)

    def ours_dense():  # from the same dense arrays: validation, inverted pair, residuals
        return modal_analysis(MDOF(mass_matrix=M, stiffness_matrix=K), count=10)

    def ours_chain():  # the chain as aerovib stores it: sparse, shift-invert
        return modal_analysis(MDOF(chain=chain), count=10)

    t_base, w_base = best_of(baseline_dense)
    t_dense, r_dense = best_of(ours_dense)
    t_chain, r_chain = best_of(ours_chain)
    base_note = f"eigh {error(w_base, n):.1e}"
    rows.append(
        Row(
            f"lowest 10 modes, {n:,} DOF, dense matrices",
            t_dense,
            "scipy.linalg.eigh(K, M, subset)",
            t_base,
            f"rel. error {error(r_dense.natural_frequencies_rad_s, n):.1e} ({base_note})",
        )
    )
    rows.append(
        Row(
            f"lowest 10 modes, {n:,} DOF chain (sparse)",
            t_chain,
            "scipy.linalg.eigh(K, M, subset)",
            t_base,
            f"rel. error {error(r_chain.natural_frequencies_rad_s, n):.1e} ({base_note})",
        )
    )

    big = 30_000 if quick else 1_000_000
    system = MDOF(chain={"count": big, "mass": 1.0, "stiffness": 1.0})
    Kb, Mb = system.K, system.M
    v0 = np.random.default_rng(0).standard_normal(big)

    def baseline_sparse():
        lu = spla.splu(
            sp.csc_matrix(Kb),
            permc_spec="MMD_AT_PLUS_A",
            diag_pivot_thresh=0.0,
            options={"SymmetricMode": True},
        )
        op = spla.LinearOperator(Kb.shape, matvec=lu.solve, dtype=float)
        values = spla.eigsh(Kb, k=10, M=Mb, sigma=0.0, OPinv=op, v0=v0, tol=0.0)[0]
        return np.sqrt(np.sort(values))

    def ours_sparse():  # a fresh system: factorization, solve, residuals, orthogonality
        return modal_analysis(MDOF(chain={"count": big, "mass": 1.0, "stiffness": 1.0}))

    def baseline_one_thread():  # one BLAS thread (aerovib's Lanczos below WIDE_LANCZOS DOFs)
        with threadpool_limits(limits=1, user_api="blas"):
            return baseline_sparse()

    t_ours, r = best_of(ours_sparse, repeat=1)
    accuracy = (
        f"rel. error {error(r.natural_frequencies_rad_s, big):.1e}; "
        f"max residual {r.residuals.max():.1e}"
    )
    for name, baseline in [
        ("eigsh(sigma=0, OPinv=SuperLU) direct", baseline_sparse),
        ("the same, 1 BLAS thread", baseline_one_thread),
    ]:
        t_base, w_base = best_of(baseline, repeat=1)
        rows.append(
            Row(
                f"lowest 10 modes, {big:,} DOF chain",
                t_ours,
                name,
                t_base,
                f"{accuracy} (eigsh {error(w_base, big):.1e})",
            )
        )
    rows.extend(cli_rows(big, rounds=1 if quick else 3))
    return rows


BARE = """
import json
import numpy as np, scipy.sparse as sp, scipy.sparse.linalg as spla
n = {n}
K = sp.diags([-np.ones(n - 1), np.r_[np.full(n - 1, 2.0), 1.0], -np.ones(n - 1)], [-1, 0, 1],
             format="csc")
values = spla.eigsh(K, k=10, sigma=0, which="LM")[0]
print(json.dumps(np.sqrt(np.sort(values)).tolist()))
"""

CHAIN = """[system]
kind = "mdof"
chain = {{ count = {n}, mass = "1 kg", stiffness = "1 N/m" }}
[[analysis]]
kind = "modes"
"""


def cli_rows(n: int, rounds: int = 2) -> list[Row]:
    """``aerovib run`` on a chain model against the bare eigsh script, as processes: each
    side's shortest wall time of ``rounds``, the three alternating (module docstring). The
    second row runs with ``--figures none``: the same results and report, without the figures
    (matplotlib's import and the drawing), which the bare script does not make either."""
    import json
    import resource

    with tempfile.TemporaryDirectory() as folder:
        here = Path(folder)
        (here / "chain.toml").write_text(CHAIN.format(n=n), encoding="utf-8")
        (here / "bare.py").write_text(BARE.format(n=n), encoding="utf-8")

        def process(*args: str) -> tuple[float, float, str]:
            before = resource.getrusage(resource.RUSAGE_CHILDREN)
            start = time.perf_counter()
            done = subprocess.run(
                [sys.executable, *args], cwd=folder, capture_output=True, text=True, check=True
            )
            wall = time.perf_counter() - start
            after = resource.getrusage(resource.RUSAGE_CHILDREN)
            cpu = after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime
            return wall, cpu, done.stdout

        def frequencies(out: str) -> np.ndarray:
            results = json.loads((here / out / "results.json").read_text(encoding="utf-8"))
            return np.array(results["analyses"][0]["results"]["natural_frequencies_rad_s"])

        command = ("-m", "aerovib", "run", "chain.toml", "--out")
        bare, cli, tables = [], [], []
        for _ in range(rounds):
            bare.append(process("bare.py"))
            cli.append(process(*command, "out"))
            tables.append(process(*command, "tables", "--figures", "none"))
        w_bare = np.array(json.loads(bare[-1][2].strip().splitlines()[-1]))
        w, w_tables = frequencies("out"), frequencies("tables")
    t_bare, cpu_bare, _ = min(bare)
    rows = []
    for task, runs, omega in [
        ("report included", cli, w),
        ("report without figures, --figures none", tables, w_tables),
    ]:
        t, cpu, _ = min(runs)
        rows.append(
            Row(
                f"`aerovib run` on a {n:,}-DOF chain model (process, {task})",
                t,
                "python script calling eigsh(K, k=10, sigma=0)",
                t_bare,
                f"rel. error {error(omega, n):.1e} (eigsh {error(w_bare, n):.1e}); "
                f"CPU {cpu:.2f} s (eigsh {cpu_bare:.2f} s); best of {rounds}",
            )
        )
    return rows
