r"""Assembly of an mdof system's M, K and C from its inputs, and their validation.

A spring k between DOFs i and j adds k to K_ii and K_jj and -k to K_ij and K_ji; to ground it
adds k to K_ii only (Rao, *Mechanical Vibrations*, 6th ed., section 6.3, influence
coefficients; the same for dampers and C).

Validation (every problem reported at once, keyed): one source for each matrix; square,
matching sizes; finite; symmetric (|A - A^T| <= 1e-10 max|A|); DOF indices in range; M
positive definite (Cholesky; for a sparse diagonal M, positive diagonal; for another sparse M,
positive LDL^T pivots); K positive semi-definite when given as a matrix (K - sigma M with
sigma = -1e-10 max K_ii/M_ii must have positive pivots, see :mod:`aerovib.numerics.eigen`;
springs and chains are positive semi-definite by construction). C is checked for symmetry only
(negative damping is allowed).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np
import scipy.sparse as sp

from ..errors import ModelError, Problem
from ..io.matrices import load_matrices
from ..numerics import eigen
from ..numerics.factorization import is_diagonal
from ..units import shown

if TYPE_CHECKING:
    from .system import MDOF

__all__ = ["DENSE_LIMIT", "SYMMETRY_TOLERANCE"]


DENSE_LIMIT = 1000
"""Models built from lists with more DOFs than this are stored sparse."""


SYMMETRY_TOLERANCE = 1e-10
"""|A - A^T| above this times max |A| is not symmetric."""


class _Assembled(NamedTuple):
    """The matrices of a system's inputs: M, K and C (None when no damping matrix is given)."""

    M: Any
    K: Any
    C: Any


_SOURCES = (
    "masses",
    "mass_matrix",
    "springs",
    "stiffness_matrix",
    "dampers",
    "damping_matrix",
    "damping",
    "chain",
    "matrices",
)


def _assemble(system: MDOF) -> _Assembled:
    """M, K and C from whichever input form was given, or a ModelError listing every problem.

    Rayleigh and modal damping are not assembled here: :attr:`MDOF.C` builds them from M and K
    (modal damping needs the modes) on first use.
    """
    problems: list[Problem] = []
    given = {k for k in _SOURCES if getattr(system, k) is not None}
    from_file: dict[str, Any] = {}
    if system.matrices is not None:
        try:
            from_file = load_matrices(system.matrices)
        except (ValueError, OSError) as error:
            raise ModelError([Problem("matrices", str(error))]) from None
        for name in ("mass_matrix", "stiffness_matrix"):
            if name not in from_file:
                problems.append(Problem("matrices", f"the file has no {name}"))

    def one_of(what: str, keys: Sequence[str], required: bool) -> str | None:
        present = [k for k in keys if k in given]
        if len(present) > 1:
            problems.append(Problem(present[1], f"give one of {', '.join(present)}"))
        if not present and required:
            problems.append(
                Problem(keys[0], f"is required: give {what}, one of " + ", ".join(keys))
            )
        return present[0] if present else None

    chain = system.chain
    mass_source = one_of("the masses", ["masses", "mass_matrix", "chain", "matrices"], True)
    stiff_source = one_of(
        "the stiffness", ["springs", "stiffness_matrix", "chain", "matrices"], True
    )
    damp_keys = ["dampers", "damping_matrix", "damping"]
    if chain is not None and chain.damping is not None:
        damp_keys.append("chain")
    if "damping_matrix" in from_file:
        damp_keys.append("matrices")
    damp_source = one_of("the damping", damp_keys, False)
    if problems:
        raise ModelError(problems)

    # the mass matrix fixes the number of DOFs
    if mass_source == "masses":
        if not system.masses:
            raise ModelError([Problem("masses", "needs at least one mass")])
        n = len(system.masses)
        M = _diagonal(np.asarray(system.masses, float), sparse=n > DENSE_LIMIT)
    elif mass_source == "mass_matrix":
        M = system.mass_matrix
    elif mass_source == "chain":
        M = _diagonal(np.full(chain.count, chain.mass), sparse=True)
    else:
        M = from_file["mass_matrix"]
    n = M.shape[0]
    problems += _check_matrix(M, mass_source, n)
    if not problems and not _positive_definite(M):
        problems.append(Problem(mass_source, "must be positive definite (the mass matrix)"))

    big = n > DENSE_LIMIT or sp.issparse(M)
    if stiff_source == "springs":
        K, found = _assemble_elements(system.springs, "springs", "stiffness", n, big)
        problems += found
    elif stiff_source == "stiffness_matrix":
        K = system.stiffness_matrix
    elif stiff_source == "chain":
        K = _chain_stiffness(chain.count, chain.stiffness, chain.ends)
    else:
        K = from_file.get("stiffness_matrix")
    if K is not None and stiff_source != "springs":
        problems += _check_matrix(K, stiff_source, n)

    C = None
    if damp_source == "dampers":
        C, found = _assemble_elements(system.dampers, "dampers", "damping", n, big)
        problems += found
    elif damp_source == "damping_matrix":
        C = system.damping_matrix
        problems += _check_matrix(C, "damping_matrix", n)
    elif damp_source == "matrices":
        C = from_file["damping_matrix"]
        problems += _check_matrix(C, "matrices", n)
    elif damp_source == "chain":
        C = (chain.damping / chain.stiffness) * K
    if system.coordinates is not None and len(system.coordinates) != n:
        problems.append(
            Problem("coordinates", f"must name all {n} DOFs (got {len(system.coordinates)})")
        )
    kinds = system.coordinate_kinds
    if kinds is not None and len(kinds) != n:
        problems.append(Problem("coordinate_kinds", f"must give all {n} DOFs (got {len(kinds)})"))
    seen: set[str] = set()
    for name in system.coordinates or []:
        if name in seen:
            problems.append(Problem("coordinates", f"names {shown(name)} twice"))
            break
        seen.add(name)
    modal = system.damping.modal if system.damping is not None else None
    if modal is not None and len(modal) > n:
        problems.append(Problem("damping.modal", f"has {len(modal)} ratios for {n} modes"))
    if problems:
        raise ModelError(problems)

    # one storage for all three: sparse if any is sparse
    if any(sp.issparse(A) for A in (M, K, C) if A is not None):
        M, K = sp.csr_matrix(M), sp.csr_matrix(K)
        C = sp.csr_matrix(C) if C is not None else None
    if stiff_source in ("stiffness_matrix", "matrices"):
        pencil = eigen.Pencil(K, M)
        try:
            pencil.shift()
        except eigen.NotSemidefiniteError as error:
            raise ModelError([Problem(stiff_source, f"{error} (the stiffness matrix)")]) from None
        system.__dict__["pencil"] = pencil  # the cached property, with its factorization
    return _Assembled(M, K, C)


def _diagonal(values: np.ndarray, sparse: bool) -> Any:
    return sp.diags(values, format="csr") if sparse else np.diag(values)


def _chain_stiffness(count: int, k: float, ends: str) -> sp.csr_matrix:
    """Tridiagonal K of a uniform chain: k [2 on the diagonal, -1 beside], ends per ``ends``."""
    main = np.full(count, 2.0 * k)
    if ends in ("fixed-free", "free-free"):
        main[-1] = k
    if ends == "free-free":
        main[0] = k
    off = np.full(count - 1, -k)
    return sp.diags([off, main, off], [-1, 0, 1], format="csr")


def _assemble_elements(
    elements: Sequence[Any], key: str, attribute: str, n: int, sparse: bool
) -> tuple[Any, list[Problem]]:
    """K (or C) of springs (dampers) between DOFs, with index problems keyed by element."""
    problems, rows, cols, vals = [], [], [], []
    for i, e in enumerate(elements):
        a, b = e.between
        bad = [d for d in (a, b) if d != "ground" and d >= n]
        if bad:
            problems.append(
                Problem(
                    f"{key}[{i}].between",
                    f"DOF {bad[0]} is out of range (the system has {n} DOFs: 0 to {n - 1})",
                )
            )
            continue
        v = getattr(e, attribute)
        if "ground" in (a, b):
            j = b if a == "ground" else a
            rows.append(j), cols.append(j), vals.append(v)
        else:
            rows += [a, b, a, b]
            cols += [a, b, b, a]
            vals += [v, v, -v, -v]
    A = sp.coo_matrix((vals, (rows, cols)), shape=(n, n)).tocsr()
    return (A if sparse else A.toarray()), problems


def _check_matrix(A: Any, key: str, n: int) -> list[Problem]:
    if A.ndim != 2 or A.shape[0] != A.shape[1]:
        return [Problem(key, f"must be square (got shape {tuple(A.shape)})")]
    if A.shape[0] != n:
        return [
            Problem(
                key, f"must be {n} x {n} like the mass matrix (got {A.shape[0]} x {A.shape[1]})"
            )
        ]
    data = A.data if sp.issparse(A) else A
    if not np.all(np.isfinite(data)):
        return [Problem(key, "must hold finite numbers (found NaN or infinity)")]
    size = np.max(np.abs(data), initial=0.0)
    asym = abs(A - A.T).max() if sp.issparse(A) else np.max(np.abs(A - A.T), initial=0.0)
    if asym > SYMMETRY_TOLERANCE * size:
        return [
            Problem(key, f"must be symmetric (max |A - A^T| = {asym:.3g}, max |A| = {size:.3g})")
        ]
    return []


def _positive_definite(M: Any) -> bool:
    """Cholesky (dense) or LDL^T pivots (sparse) all positive; a diagonal M by its diagonal."""
    if is_diagonal(M):
        return bool(np.all(M.diagonal() > 0))
    if sp.issparse(M):
        return bool(eigen.factorize(M).positive_definite)
    try:
        np.linalg.cholesky(M)
    except np.linalg.LinAlgError:
        return False
    return True


def _mass_solver(M: Any) -> Any:
    """x -> M^-1 x for a sparse M (diagonal: a division)."""
    if is_diagonal(M):
        d = M.diagonal()
        return lambda x: x / (d[:, None] if x.ndim == 2 else d)
    return eigen.factorize(M).solve
