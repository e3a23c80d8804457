"""ARPACK's shift-invert Lanczos with the Ritz vectors from its factorization, against eigsh.

References:
- the fixed-fixed chain tridiag(-1, 2, -1) of order n: lambda_j = 4 sin^2(j pi / (2 (n + 1)))
  (Yueh, "Eigenvalues of several tridiagonal matrices", Applied Mathematics E-Notes 5 (2005)
  66-74);
- the same stiffness with the consistent mass of linear elements, M = tridiag(1, 4, 1) / 6:
  lambda_j = 4 sin^2(t / 2) / ((2 + cos t) / 3), t = j pi / (n + 1) (both matrices are
  Toeplitz with the same sine eigenvectors);
- scipy's ``eigsh`` on the same operator, start vector and tolerance: the same ARPACK
  iteration, whose ``dseupd`` forms the same vectors by Householder reflectors (seen: 6e-17
  to 8e-17 apart here).
"""

import numpy as np
import pytest
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from aerovib.numerics import arpack
from aerovib.numerics.arpack import shift_invert_lanczos

N, COUNT = 2000, 6


def tridiagonal(n: int, off: float, diagonal: float) -> sp.csc_matrix:
    band = np.ones(n - 1)
    return sp.diags([off * band, diagonal * np.ones(n), off * band], [-1, 0, 1], format="csc")


def exact(n: int, consistent: bool) -> np.ndarray:
    t = np.arange(1, COUNT + 1) * np.pi / (n + 1)
    values = 4 * np.sin(t / 2) ** 2
    return values / ((2 + np.cos(t)) / 3) if consistent else values


@pytest.fixture(params=["identity", "consistent"])
def problem(request):
    K = tridiagonal(N, -1.0, 2.0)
    M = None if request.param == "identity" else tridiagonal(N, 1 / 6, 4 / 6)
    shift = -1e-3  # below the lowest mode, so K - shift M is positive definite
    solve = spla.factorized((K - shift * (sp.identity(N) if M is None else M)).tocsc())
    inverse = spla.LinearOperator((N, N), matvec=solve, dtype=float)
    v0 = np.random.default_rng(7).standard_normal(N)
    return K, M, shift, inverse, v0, exact(N, M is not None)


def ours(problem, tol=1e-12):
    _, M, shift, inverse, v0, _ = problem
    return shift_invert_lanczos(
        inverse, COUNT, shift, mass=None if M is None else M.dot, v0=v0, tol=tol,
        maxiter=1000, ncv=None,
    )  # fmt: skip


def ordered(values, vectors):
    order = np.argsort(values)
    vectors = vectors[:, order]
    return values[order], vectors * np.sign(vectors[0])  # the sign fixed by the first entry


def test_the_private_driver_is_in_use_with_the_installed_scipy(problem, monkeypatch):
    # Not a silent fallback: dseupd is never called; the vectors come from the factorization.
    assert arpack._SymmetricArpackParams is not None
    extract, calls = arpack._SymmetricArpackParams.extract, []

    def spy(self, return_eigenvectors):
        calls.append(return_eigenvectors)
        return extract(self, return_eigenvectors)

    monkeypatch.setattr(arpack._SymmetricArpackParams, "extract", spy)
    values, vectors = ours(problem)
    assert calls == []
    assert vectors.shape == (N, COUNT)
    assert np.sort(values) == pytest.approx(problem[-1], rel=1e-10)


@pytest.mark.parametrize("tol", [1e-12, 1e-4])
def test_values_and_vectors_are_eigshs(problem, tol):
    # At tol 1e-4 the purification term f (e_m^T s) / theta moves the vectors by 6e-7: without
    # it they would miss eigsh's by that much (seen), with it they agree to 1e-16.
    K, M, shift, inverse, v0, reference = problem
    values, vectors = ordered(*ours(problem, tol))
    expected, expected_vectors = ordered(
        *spla.eigsh(K, COUNT, M, sigma=shift, which="LM", OPinv=inverse, v0=v0, tol=tol)
    )
    assert values == pytest.approx(expected, rel=1e-12)
    assert np.max(np.abs(vectors - expected_vectors)) <= 1e-12  # 6e-17 to 8e-17 seen
    if tol > 1e-6:
        return
    assert values == pytest.approx(reference, rel=1e-10)
    mass = np.eye(N) if M is None else M
    gram = vectors.T @ (mass @ vectors)
    assert np.max(np.abs(gram - np.eye(COUNT))) <= 1e-12
    residual = K @ vectors - (mass @ vectors) * values
    assert np.max(np.linalg.norm(residual, axis=0)) <= 1e-9


@pytest.mark.parametrize("check", ["_orthonormal", "_agree"])
def test_a_failed_check_takes_dseupds_vectors(problem, monkeypatch, check):
    monkeypatch.setattr(arpack, check, lambda *args: False)
    values, vectors = ordered(*ours(problem))
    assert values == pytest.approx(problem[-1], rel=1e-10)
    K, M = problem[0], problem[1]
    mass = np.eye(N) if M is None else M
    residual = K @ vectors - (mass @ vectors) * values
    assert np.max(np.linalg.norm(residual, axis=0)) <= 1e-9


def test_a_factorization_that_does_not_converge_raises_as_eigsh_does(problem):
    _, M, shift, inverse, v0, _ = problem
    with pytest.raises(spla.ArpackNoConvergence):
        shift_invert_lanczos(
            inverse, COUNT, shift, mass=None if M is None else M.dot, v0=v0, tol=1e-15,
            maxiter=1, ncv=COUNT + 1,
        )  # fmt: skip


def test_the_checks_reject_what_they_should():
    rng = np.random.default_rng(1)
    Q = np.linalg.qr(rng.standard_normal((50, 2)))[0]
    assert arpack._orthonormal(Q, None)
    assert not arpack._orthonormal(2 * Q, None)
    assert arpack._orthonormal(Q / np.sqrt(3.0), lambda x: 3.0 * x)
    values = np.array([1.0, 2.0, 3.0])
    assert arpack._agree(values, values[::-1] * (1 + 1e-13))
    assert not arpack._agree(values, values * (1 + 1e-6))
    assert not arpack._agree(values, values[:2])


def test_the_vectors_come_in_c_order(problem):
    # The sparse products that follow (K phi, the springs' extensions) copy any other order.
    assert ours(problem)[1].flags.c_contiguous
