"""The generalized eigen-solver front against closed forms.

References:
- chains of n equal masses m and springs k: lambda_j = 4 (k/m) sin^2(theta_j / 2), the
  eigenvalues of the tridiagonal Toeplitz matrix tridiag(-1, 2, -1) with modified corners
  (Yueh, "Eigenvalues of several tridiagonal matrices", Applied Mathematics E-Notes 5 (2005)
  66-74): theta_j = (2j - 1) pi / (2n + 1) fixed-free (the issue's formula), j pi / (n + 1)
  fixed-fixed, (j - 1) pi / n free-free;
- K = T^2 (T the fixed-fixed chain matrix): the finite-difference simply supported beam, with
  eigenvalues (4 sin^2(j pi / (2 (n + 1))))^2, exactly representable integer entries and a
  condition number ~ n^4 (stiff models: benchmarks/bench_continuous.py);
- residual definition ||K phi - lambda M phi|| / ||K phi|| (issue 4).
"""

import numpy as np
import pytest
import scipy.linalg as la
import scipy.sparse as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from aerovib.numerics.eigen import (
    Eigenpairs,
    NotSemidefiniteError,
    Pencil,
    eigensolve,
    factorize,
    residuals,
)


def chain(n: int, ends: str = "fixed-free", sparse: bool = True):
    main = np.full(n, 2.0)
    if ends in ("fixed-free", "free-free"):
        main[-1] = 1.0
    if ends == "free-free":
        main[0] = 1.0
    K = sp.diags([-np.ones(n - 1), main, -np.ones(n - 1)], [-1, 0, 1], format="csr")
    return K if sparse else K.toarray()


def chain_eigenvalues(n: int, ends: str) -> np.ndarray:
    j = np.arange(1, n + 1)
    theta = {
        "fixed-free": (2 * j - 1) * np.pi / (2 * n + 1),
        "fixed-fixed": j * np.pi / (n + 1),
        "free-free": (j - 1) * np.pi / n,
    }[ends]
    return 4 * np.sin(theta / 2) ** 2


def check_pairs(K, M, pairs: Eigenpairs, tol: float = 1e-10):
    phi = pairs.vectors
    k = phi.shape[1]
    assert np.allclose(phi.T @ (M @ phi), np.eye(k), atol=tol)
    top = max(pairs.eigenvalues.max(), 1e-300)
    assert np.allclose(phi.T @ (K @ phi), np.diag(pairs.eigenvalues), atol=tol * top)


@pytest.mark.parametrize("ends", ["fixed-free", "fixed-fixed", "free-free"])
def test_dense_chain_matches_closed_form(ends):
    n = 40
    pairs = eigensolve(chain(n, ends, sparse=False), np.eye(n))
    exact = chain_eigenvalues(n, ends)
    assert pairs.method == "dense"
    assert pairs.eigenvalues == pytest.approx(exact, rel=1e-10, abs=1e-14)
    assert pairs.rigid_body_modes == (1 if ends == "free-free" else 0)
    check_pairs(chain(n, ends), np.eye(n), pairs)


@pytest.mark.parametrize("ends", ["fixed-free", "fixed-fixed", "free-free"])
def test_shift_invert_chain_matches_closed_form(ends):
    n = 20_000
    M = sp.identity(n, format="csr")
    pairs = eigensolve(chain(n, ends), M, count=6)
    exact = chain_eigenvalues(n, ends)[:6]
    assert pairs.method == "shift-invert"
    if ends == "free-free":
        assert pairs.eigenvalues[0] == 0.0 and pairs.rigid_body_modes == 1
        assert pairs.sigma < 0  # singular K: a negative shift
        assert pairs.eigenvalues[1:] == pytest.approx(exact[1:], rel=1e-6)
    else:
        assert pairs.sigma == 0.0
        assert pairs.eigenvalues == pytest.approx(exact, rel=1e-6)
    check_pairs(chain(n, ends), M, pairs)
    assert np.all(pairs.residuals < 1e-5)


def test_sparse_and_dense_agree_on_a_graph():
    # a random connected spring network (symmetric, diagonally dominant) with random masses
    rng = np.random.default_rng(3)
    n = 350
    i = rng.integers(0, n, 3 * n)
    j = rng.integers(0, n, 3 * n)
    keep = i != j
    k = rng.uniform(1, 10, keep.sum())
    A = sp.coo_matrix((-k, (i[keep], j[keep])), shape=(n, n)).tocsr()
    A = A + A.T
    K = A - sp.diags(np.asarray(A.sum(axis=1)).ravel()) + sp.identity(n)  # grounded
    M = sp.diags(rng.uniform(1, 3, n), format="csr")
    sparse = eigensolve(K, M, count=8)
    dense = eigensolve(K.toarray(), M.toarray())
    assert sparse.method == "shift-invert" and dense.method == "dense"
    assert sparse.eigenvalues == pytest.approx(dense.eigenvalues[:8], rel=1e-9)
    overlap = np.abs(sparse.vectors.T @ (M @ dense.vectors[:, :8]))
    assert np.diagonal(overlap) == pytest.approx(np.ones(8), abs=1e-7)


def test_inverted_pair_keeps_the_lowest_modes_of_a_stiff_model():
    # K = T^2 at n = 600: cond ~ 8e10. eigh(K, M) loses ~2e-6 on mode 1 (measured), the
    # inverted pair keeps ~1e-8 (benchmarks/bench_continuous.py).
    n = 600
    T = chain(n, "fixed-fixed", sparse=False)
    K = T @ T
    exact = chain_eigenvalues(n, "fixed-fixed") ** 2
    direct = la.eigh(K, np.eye(n), eigvals_only=True, subset_by_index=[0, 4])
    ours = eigensolve(K, np.eye(n), count=5).eigenvalues
    direct_error = np.abs(direct / exact[:5] - 1).max()
    ours_error = np.abs(ours / exact[:5] - 1).max()
    assert ours_error < 1e-7 < direct_error


def test_whole_spectrum_of_a_wide_pencil_is_accurate_at_both_ends():
    # the upper modes come from the direct pair when the spectrum is wide (cond ~ 1.6e9)
    n = 200
    T = chain(n, "fixed-fixed", sparse=False)
    K = T @ T
    exact = chain_eigenvalues(n, "fixed-fixed") ** 2
    pairs = eigensolve(K, np.eye(n))
    assert pairs.eigenvalues == pytest.approx(exact, rel=1e-8)
    check_pairs(K, np.eye(n), pairs, tol=1e-9)


def test_two_rigid_body_modes_dense_and_sparse():
    # two disconnected free-free chains: two zero eigenvalues, each twice repeated spectrum
    n = 200
    K = sp.block_diag([chain(n, "free-free"), chain(n, "free-free")], format="csr")
    M = sp.identity(2 * n, format="csr")
    exact = np.repeat(chain_eigenvalues(n, "free-free"), 2)
    for pairs in (eigensolve(K, M, count=6), eigensolve(K.toarray(), M.toarray())):
        assert pairs.rigid_body_modes == 2
        assert np.all(pairs.eigenvalues[:2] == 0.0)
        assert pairs.eigenvalues[:6] == pytest.approx(exact[:6], rel=1e-8, abs=1e-15)
        check_pairs(K, M, pairs)
        rigid = pairs.vectors[:, :2]
        assert np.linalg.norm(K @ rigid) < 1e-10  # in the null space of K


def test_repeated_eigenvalues_give_an_orthonormal_basis():
    # K = diag(1, 1, 1, 4) with a full (SPD) mass matrix: a triple eigenvalue of the pencil
    rng = np.random.default_rng(0)
    Q = la.qr(rng.standard_normal((4, 4)))[0]
    M = Q @ np.diag([1.0, 2.0, 3.0, 4.0]) @ Q.T
    L = np.linalg.cholesky(M)
    K = L @ np.diag([5.0, 5.0, 5.0, 20.0]) @ L.T  # K phi = lambda M phi: lambda = 5, 5, 5, 20
    pairs = eigensolve(K, M)
    assert pairs.eigenvalues == pytest.approx([5, 5, 5, 20], rel=1e-12)
    check_pairs(K, M, pairs, tol=1e-12)


def test_sparse_repeated_eigenvalues_are_all_found():
    n = 3000
    K = sp.block_diag([chain(n), chain(n)], format="csr")
    M = sp.identity(2 * n, format="csr")
    pairs = eigensolve(K, M, count=8)
    exact = np.repeat(chain_eigenvalues(n, "fixed-free")[:4], 2)
    assert pairs.eigenvalues == pytest.approx(exact, rel=1e-8)
    check_pairs(K, M, pairs)


def test_modes_nearest_a_shift():
    n = 5000
    K, M = chain(n), sp.identity(n, format="csr")
    exact = chain_eigenvalues(n, "fixed-free")
    target = exact[100] * 1.0001
    pairs = eigensolve(K, M, count=3, sigma=target)
    nearest = np.sort(exact[np.argsort(np.abs(exact - target))[:3]])
    assert pairs.eigenvalues == pytest.approx(nearest, rel=1e-9)
    dense = eigensolve(chain(60, sparse=False), np.eye(60), count=2, sigma=1.0)
    exact60 = chain_eigenvalues(60, "fixed-free")
    assert dense.eigenvalues == pytest.approx(
        np.sort(exact60[np.argsort(np.abs(exact60 - 1.0))[:2]]), rel=1e-12
    )


def test_residuals_follow_their_definition():
    K = np.array([[2.0, -1.0], [-1.0, 1.0]])
    M = np.diag([1.0, 2.0])
    pairs = eigensolve(K, M)
    phi = pairs.vectors + 1e-3  # perturbed vectors give a known residual
    lam = pairs.eigenvalues
    r = residuals(K, M, lam, phi)
    expected = [
        np.linalg.norm(K @ phi[:, j] - lam[j] * M @ phi[:, j]) / np.linalg.norm(K @ phi[:, j])
        for j in range(2)
    ]
    assert r == pytest.approx(expected, rel=1e-12)
    assert np.all(pairs.residuals < 1e-14)
    # a rigid-body mode is measured against the stiffness scale s = max K_ii / M_ii
    Kf = np.array([[1.0, -1.0], [-1.0, 1.0]])
    v = np.array([[1.0], [1.0 + 1e-6]]) / np.sqrt(2)
    r0 = residuals(Kf, np.eye(2), np.array([0.0]), v)
    assert r0[0] == pytest.approx(np.linalg.norm(Kf @ v) / (1.0 * np.linalg.norm(v)), rel=1e-12)


def test_indefinite_stiffness_is_refused():
    K = np.array([[1.0, 0.0], [0.0, -1e-3]])
    with pytest.raises(NotSemidefiniteError, match="positive semi-definite"):
        Pencil(K, np.eye(2)).shift()
    Ks = sp.csr_matrix(K)
    with pytest.raises(NotSemidefiniteError, match="positive semi-definite"):
        Pencil(Ks, sp.identity(2, format="csr")).shift()
    # round-off-sized negative eigenvalues of a semi-definite K are accepted
    Kr = chain(50, "free-free", sparse=False) - 1e-14 * np.eye(50)
    assert Pencil(Kr, np.eye(50)).shift() < 0


def test_factorize_solves_and_reads_definiteness():
    K = chain(1000)
    f = factorize(K, "superlu")
    b = np.arange(1000.0)
    assert K @ f.solve(b) == pytest.approx(b, rel=1e-8)  # residual round-off: 1.8e-10 seen
    assert f.positive_definite is True and f.pivot_ratio > 1e-6
    assert f.operator().matmat(np.eye(1000)[:, :2]).shape == (1000, 2)
    indefinite = factorize(K - 0.5 * sp.identity(1000), "superlu")
    assert indefinite.positive_definite is False
    singular = factorize(sp.csr_matrix((3, 3)), "superlu")
    assert singular.positive_definite is False
    with pytest.raises(np.linalg.LinAlgError):
        singular.solve(np.ones(3))


def test_the_tridiagonal_route_is_taken_for_every_storage_of_a_tridiagonal_matrix():
    """The pattern test reads CSR and CSC as they are and converts the rest: a tridiagonal
    matrix in any format (a diagonal one too) takes the banded route, one entry outside the
    band (a corner, a pentadiagonal band) does not."""
    K = chain(200)
    for A in (K.tocsr(), K.tocsc(), K.tocoo(), K.toarray(), sp.diags([np.full(200, 2.0)], [0])):
        assert factorize(A).backend == "banded", type(A)
    corner = K.tolil()
    corner[0, 199] = corner[199, 0] = -1e-3
    assert factorize(corner.tocsr()).backend != "banded"
    assert factorize((K @ K).tocsc()).backend != "banded"
    b = np.arange(200.0)
    assert K @ factorize(K.toarray()).solve(b) == pytest.approx(b, rel=1e-8)


def test_tridiagonal_factorization_eliminates_from_the_better_end():
    """LAPACK's pttrf on a fixed-free unit chain: from the free end every pivot is 1 (ratio
    1/2 against the diagonal 2), from the fixed end the last is 1/(n+1) (ratio 1e-3)."""
    K = chain(1000)
    f = factorize(K)
    assert f.backend == "banded"
    assert f.pivot_ratio == pytest.approx(0.5, rel=1e-12)
    flipped = factorize(K[::-1, ::-1])  # the fixed end last: the other order is kept
    assert flipped.pivot_ratio == pytest.approx(0.5, rel=1e-12)
    b = np.arange(1000.0)
    for g, A in ((f, K), (flipped, K[::-1, ::-1])):
        assert A @ g.solve(b) == pytest.approx(b, rel=1e-8)  # exact here; SuperLU left 1.8e-10
        X = np.column_stack([b, -b])
        assert A @ g.solve(X) == pytest.approx(X, rel=1e-8)
        # the solve overwrites a copy of its own: never the caller's vector, in any layout
        for rhs in (b, b[::-1], X, np.asfortranarray(X), X[::-1]):
            kept = rhs.copy()
            g.solve(rhs)
            assert np.array_equal(rhs, kept)
    assert factorize(K - 0.5 * sp.identity(1000)).positive_definite is False
    singular = factorize(chain(50, "free-free") - 1e-3 * sp.identity(50))
    assert singular.positive_definite is False
    with pytest.raises(np.linalg.LinAlgError):
        singular.solve(np.ones(50))
    with pytest.raises(ValueError, match="tridiagonal"):
        factorize(K @ K, "banded")
    # the same modes as SuperLU's
    M = sp.identity(1000, format="csr")
    a = Pencil(K, M).solve(5)
    c = Pencil(K, M, backend="superlu").solve(5)
    assert a.eigenvalues == pytest.approx(c.eigenvalues, rel=1e-10)
    assert a.eigenvalues == pytest.approx(chain_eigenvalues(1000, "fixed-free")[:5], rel=1e-10)


def test_known_rigid_motions_give_the_lowest_modes_by_the_pseudo_inverse():
    """A free-free unit chain of 20,000 masses, its translation given: lambda_j = 4
    sin^2((j - 1) pi / (2 n)) (the module's chain_eigenvalues), at shift 0 on the elastic
    subspace; the rigid mode is the given one, lambda = 0 exactly."""
    from aerovib.numerics.eigen import RigidMotions

    n = 20_000
    K, M = chain(n, "free-free"), sp.identity(n, format="csr")
    rigid = RigidMotions(np.ones((n, 1)), np.array([n // 2]))
    pairs = eigensolve(K, M, count=5, rigid_body_modes=1, rigid_motions=rigid)
    exact = chain_eigenvalues(n, "free-free")[:5]
    assert pairs.sigma == 0.0 and pairs.rigid_body_modes == 1 and pairs.eigenvalues[0] == 0
    assert pairs.eigenvalues[1:] == pytest.approx(exact[1:], rel=1e-12)  # 1.6e-15 seen
    assert pairs.vectors[:, 0] == pytest.approx(np.full(n, 1 / np.sqrt(n)), rel=1e-12)
    assert pairs.orthogonality_error < 1e-10
    # shapes that are no null space of K: the shifted route, the same modes
    wrong = RigidMotions(np.arange(n, dtype=float)[:, None], np.array([n // 2]))
    shifted = eigensolve(K, M, count=5, rigid_body_modes=1, rigid_motions=wrong)
    assert shifted.sigma < 0 and shifted.rigid_body_modes == 1
    assert shifted.eigenvalues[1:] == pytest.approx(exact[1:], rel=1e-6)


def test_cholmod_backend_agrees_with_superlu():
    pytest.importorskip("sksparse.cholmod")
    K, M = chain(5000), sp.identity(5000, format="csr")
    a = Pencil(K, M, backend="cholmod").solve(5)
    b = Pencil(K, M, backend="superlu").solve(5)
    assert a.eigenvalues == pytest.approx(b.eigenvalues, rel=1e-10)
    assert factorize(K, "cholmod").backend == "cholmod"


def test_count_must_fit():
    with pytest.raises(ValueError, match="count must be between 1 and 2"):
        eigensolve(np.eye(2), np.eye(2), count=3)


@st.composite
def spd_pairs(draw):
    n = draw(st.integers(1, 8))
    seed = draw(st.integers(0, 2**32 - 1))
    rank = draw(st.integers(0, n))
    rng = np.random.default_rng(seed)
    A = rng.standard_normal((n, n))
    M = A @ A.T + n * np.eye(n)
    B = rng.standard_normal((n, rank)) * draw(st.sampled_from([1e-3, 1.0, 1e3]))
    K = B @ B.T  # semi-definite of rank `rank`: n - rank rigid-body modes
    return K, M, n - rank


@settings(max_examples=60, deadline=None)
@given(spd_pairs())
def test_modes_of_random_pairs_are_orthogonal(pair):
    K, M, rigid = pair
    pairs = eigensolve(K, M)
    check_pairs(K, M, pairs, tol=1e-9)
    assert pairs.rigid_body_modes == rigid
    scale = np.max(np.diag(K) / np.diag(M)) or 1.0
    error = K @ pairs.vectors - M @ pairs.vectors * pairs.eigenvalues
    assert np.max(np.abs(error)) <= 1e-9 * scale * np.max(np.abs(M))


def test_stiff_beam_mesh_keeps_its_lowest_mode_elastic():
    """A 1,000-element Hermite cantilever: lambda_1 / lambda_max ~ 4e-13, well above the
    round-off floor; it must not be taken for a rigid-body mode. Exact: omega_1 =
    1.87510407^2 sqrt(EI / (m L^4)) (Blevins, Formulas for Natural Frequency, Table 8-1)."""
    from aerovib.continuous.fem import Interval, beam_model

    model = beam_model([Interval(1, 1, 1)], 1000, "clamped", "free")  # EI = m = L = 1
    big_k, big_m = sp.csr_matrix(model.stiffness), sp.csr_matrix(model.mass)
    pairs = eigensolve(big_k.tocsr(), big_m.tocsr(), count=2)
    assert pairs.rigid_body_modes == 0
    assert np.sqrt(pairs.eigenvalues[0]) == pytest.approx(1.8751040687**2, rel=1e-6)


def test_scaled_condition_ignores_row_and_column_grading():
    # A = D1 C D2 with C = [[2, 1], [1, 2]] (cond 3): the scaled condition is C's, not A's
    # (Demmel et al., Linear Algebra Appl. 299 (1999) 21, section 5)
    from aerovib.numerics.eigen import _scaled_condition

    C = np.array([[2.0, 1.0], [1.0, 2.0]])
    A = np.diag([1e10, 1.0]) @ C @ np.diag([1.0, 1e-150])
    assert np.linalg.cond(A) > 1e100
    assert 1.0 <= _scaled_condition(A, 2) < 10.0
    # a near-mechanism: two almost parallel springs, cond ~ 4e12 whatever the scaling
    near = np.array([[1.0, 1.0], [1.0, 1.0 + 1e-12]])
    assert _scaled_condition(near, 2) > 1e11


def test_springs_factor_and_floating_parts():
    from aerovib.numerics.eigen import Springs

    # 0-1 joined, 1 to ground; 2-3 joined, floating; 4 alone: two floating parts
    springs = Springs(np.array([0, 1, 2]), np.array([1, -1, 3]), np.array([4.0, 9.0, 1.0]))
    B = springs.factor(5)
    K = np.zeros((5, 5))
    K[np.ix_([0, 1], [0, 1])] += 4.0 * np.array([[1, -1], [-1, 1]])
    K[1, 1] += 9.0
    K[np.ix_([2, 3], [2, 3])] += np.array([[1, -1], [-1, 1]])
    assert np.array_equal(B.T @ B, K)
    assert springs.floating_parts(5) == 2
    pairs = Pencil(K, np.eye(5), springs=springs).solve()
    assert pairs.method == "strain-factor" and pairs.rigid_body_modes == 2
    assert pairs.eigenvalues == pytest.approx(la.eigh(K, eigvals_only=True), abs=1e-13)


def test_shift_invert_eigenvalues_are_refined_to_round_off():
    # fixed-free chain of 100,000 unit masses and springs (Yueh 2005, the module's reference):
    # ARPACK's 1/mu alone is 5e-10 off (measured); the Rayleigh-Ritz step with K projected in
    # spring-network form (a sum of squared extensions) brings it to about 1e-14
    n = 100_000
    pairs = eigensolve(chain(n), sp.identity(n, format="csr"), count=5)
    assert pairs.method == "shift-invert"
    assert pairs.eigenvalues == pytest.approx(chain_eigenvalues(n, "fixed-free")[:5], rel=1e-12)
    assert pairs.orthogonality_error < 1e-12


def test_spring_network_form_is_exact_and_only_for_spring_networks():
    # x^T K x = sum_i g_i x_i^2 + sum_{i<j} (-K_ij) (x_i - x_j)^2 for any symmetric K
    rng = np.random.default_rng(3)
    K = chain(50, "fixed-fixed")
    G, w, g = Pencil(K, sp.identity(50, format="csr"))._spring_network
    x = rng.standard_normal((50, 3))
    D = G @ x
    assert x.T @ (g[:, None] * x) + D.T @ (w[:, None] * D) == pytest.approx(x.T @ (K @ x))
    T = chain(50, "fixed-fixed")
    beam = sp.csr_matrix(T @ T)  # positive off-diagonal entries: no spring network
    assert Pencil(beam, sp.identity(50, format="csr"))._spring_network is None


@pytest.mark.parametrize(("n", "scale", "seed"), [(7, 1e-3, 45), (8, 1.0, 174), (5, 1.0, 64)])
def test_rank_deficient_k_that_factors_keeps_its_rigid_body_mode(n, scale, seed):
    # K = B B^T of rank n - 1 (one rigid-body mode, exactly), whose floating-point Cholesky
    # succeeds with a smallest pivot ratio of 1.4e-12 to 1.0e-9 (found by Hypothesis in
    # test_modes_of_random_pairs_are_orthogonal): the null vector's strain energy is at K's
    # round-off, so it is rigid however the factorization went
    rng = np.random.default_rng(seed)
    A = rng.standard_normal((n, n))
    M = A @ A.T + n * np.eye(n)
    B = rng.standard_normal((n, n - 1)) * scale
    pairs = eigensolve(B @ B.T, M)
    assert pairs.rigid_body_modes == 1 and pairs.eigenvalues[0] == 0.0
    assert pairs.eigenvalues[1] > 1e-6 * pairs.eigenvalues[-1]


def test_arpack_is_bounded_and_retried_at_a_relaxed_tolerance(monkeypatch):
    # ARPACK's default of 10 n restarts lets an ill-conditioned pencil run for many minutes:
    # the restarts are bounded, a second try relaxes the tolerance (the Rayleigh-Ritz step
    # refines the values), and a third failure is an AnalysisError (exit 3), never a hang.
    # Reference: the fixed-fixed chain, lambda_j = 4 sin^2(j pi / (2 (n + 1)))
    import aerovib.numerics.eigen as eigen
    from aerovib import AnalysisError

    n = 2000
    K = sp.diags([-np.ones(n - 1), 2 * np.ones(n), -np.ones(n - 1)], [-1, 0, 1], format="csc")
    M = sp.identity(n, format="csc")
    exact = 4 * np.sin(np.arange(1, 4) * np.pi / (2 * (n + 1))) ** 2
    real = eigen.shift_invert_lanczos
    tolerances = []

    def stubborn(*args, **kwargs):
        tolerances.append(kwargs["tol"])
        assert kwargs["maxiter"] == eigen.ARPACK_RESTARTS
        if kwargs["tol"] == eigen.LANCZOS_TOLERANCE:
            raise eigen.spla.ArpackNoConvergence("no convergence", np.empty(0), np.empty((n, 0)))
        return real(*args, **kwargs)

    monkeypatch.setattr(eigen, "shift_invert_lanczos", stubborn)
    pairs = eigensolve(K, M, count=3)
    assert tolerances == [eigen.LANCZOS_TOLERANCE, eigen.RELAXED_TOLERANCE]
    assert pairs.eigenvalues == pytest.approx(exact, rel=1e-9)

    def never(*args, **kwargs):
        raise eigen.spla.ArpackNoConvergence("no convergence", np.empty(0), np.empty((n, 0)))

    monkeypatch.setattr(eigen, "shift_invert_lanczos", never)
    with pytest.raises(AnalysisError, match="within 1,000 restarts"):
        eigensolve(K, M, count=3)


def test_a_few_modes_of_a_big_dense_pair_take_lanczos_on_its_cholesky_factor():
    # the lowest modes of a 1,200-DOF fixed-free chain (closed form, chain_eigenvalues): a
    # tenth of the modes or fewer come from shift-invert Lanczos on the Cholesky factor of
    # K (2 n^2 a step) instead of a tridiagonal reduction of the whole pencil (n^3)
    n = 1200
    K = chain(n, "fixed-free", sparse=False)
    M = np.diag(np.linspace(1.0, 2.0, n))
    few = eigensolve(K, np.eye(n), count=8)
    assert few.method == "shift-invert"
    assert few.eigenvalues == pytest.approx(chain_eigenvalues(n, "fixed-free")[:8], rel=1e-12)
    check_pairs(K, np.eye(n), few)
    graded = eigensolve(K, M, count=8)
    reference = la.eigh(K, M, subset_by_index=[0, 7])[0]
    assert graded.method == "shift-invert"
    assert graded.eigenvalues == pytest.approx(reference, rel=1e-8)  # eigh's own round-off
    many = eigensolve(K, np.eye(n), count=n // 10 + 1)
    assert many.method == "dense"
    assert many.eigenvalues[:8] == pytest.approx(few.eigenvalues, rel=1e-12)


def test_a_spring_network_given_as_a_matrix_keeps_its_soft_spring():
    # masses [1, 1], a spring of 1 to ground and a coupling c = 1e12, given as K itself: the
    # Cholesky pivot K_22 - K_12^2 / K_11 cancels to 1e-12 of its terms and the dense route
    # left lambda_1 6e-5 off. Read as springs from the entries, the pencil takes the strain
    # factor. Closed form: lambda_1,2 roots of lambda^2 - (1 + 2c) lambda + c = 0, the
    # smaller as 2c / ((1 + 2c) + sqrt((1 + 2c)^2 - 4c)) without cancellation.
    import mpmath as mp

    c = 1e12
    pairs = eigensolve(np.array([[1 + c, -c], [-c, c]]), np.eye(2))
    with mp.workdps(40):
        trace = 1 + 2 * mp.mpf(c)
        low = 2 * mp.mpf(c) / (trace + mp.sqrt(trace**2 - 4 * mp.mpf(c)))
        exact = [float(low), float(mp.mpf(c) / low)]
    assert pairs.method == "strain-factor"
    assert pairs.eigenvalues == pytest.approx(exact, rel=1e-13)
    # a free chain as a matrix: its row sums are zero, so it keeps its rigid-body mode
    free = eigensolve(chain(6, "free-free", sparse=False), np.eye(6))
    assert free.rigid_body_modes == 1 and free.eigenvalues[0] == 0.0
    assert free.eigenvalues == pytest.approx(
        chain_eigenvalues(6, "free-free"), rel=1e-12, abs=1e-15
    )


def test_lumped_masses_take_arpacks_standard_mode_and_consistent_ones_the_general(monkeypatch):
    # A diagonal M = D: Lanczos on D^1/2 (K - sigma M)^-1 D^1/2 with M=None (bmat 'I'), then
    # phi = D^-1/2 y. References: the fixed-free chain of masses m = 2.5, lambda_j = (k / m)
    # 4 sin^2(theta_j / 2) (Yueh 2005, the module docstring); random lumped masses against
    # dense eigh(K, M); a consistent (tridiagonal) M keeps the general mode.
    import aerovib.numerics.eigen as eigen

    real, masses = eigen.shift_invert_lanczos, []

    def spy(*args, **kwargs):
        masses.append(kwargs["mass"])
        return real(*args, **kwargs)

    monkeypatch.setattr(eigen, "shift_invert_lanczos", spy)
    n = 2000
    pairs = eigensolve(chain(n), 2.5 * sp.identity(n, format="csr"), count=5)
    assert masses == [None] and pairs.method == "shift-invert"
    exact = chain_eigenvalues(n, "fixed-free")[:5] / 2.5
    assert pairs.eigenvalues == pytest.approx(exact, rel=1e-10)
    check_pairs(chain(n), 2.5 * sp.identity(n), pairs)

    n = 600
    m = np.random.default_rng(3).uniform(0.5, 4.0, n)
    M = sp.diags(m, format="csr")
    pairs = eigensolve(chain(n), M, count=5)
    reference = la.eigh(chain(n, sparse=False), np.diag(m), eigvals_only=True)[:5]
    assert masses[-1] is None
    assert pairs.eigenvalues == pytest.approx(reference, rel=1e-10)
    check_pairs(chain(n), M, pairs)
    assert np.all(pairs.residuals < 1e-8)

    consistent = sp.diags([np.ones(n - 1), 4 * np.ones(n), np.ones(n - 1)], [-1, 0, 1]) / 6
    pairs = eigensolve(chain(n), consistent.tocsr(), count=5)
    reference = la.eigh(chain(n, sparse=False), consistent.toarray(), eigvals_only=True)[:5]
    assert masses[-1] is not None
    assert pairs.eigenvalues == pytest.approx(reference, rel=1e-10)


def test_many_modes_take_a_shorter_lanczos_basis():
    # ncv = k + 0.7 k above 10 modes (scipy's max(2k + 1, 20) up to 10); 60 modes of the
    # fixed-fixed chain against lambda_j = 4 sin^2(j pi / (2 (n + 1)))
    from aerovib.numerics.eigen import _lanczos_vectors

    assert _lanczos_vectors(10, 10_000) is None
    assert (_lanczos_vectors(50, 10_000), _lanczos_vectors(100, 10_000)) == (85, 170)
    assert _lanczos_vectors(50, 70) == 70
    n = 3000
    pairs = eigensolve(chain(n, "fixed-fixed"), sp.identity(n, format="csr"), count=60)
    exact = chain_eigenvalues(n, "fixed-fixed")[:60]
    assert pairs.method == "shift-invert"
    assert pairs.eigenvalues == pytest.approx(exact, rel=1e-10)
    check_pairs(chain(n, "fixed-fixed"), sp.identity(n), pairs)
