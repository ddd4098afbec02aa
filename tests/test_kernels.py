"""Array kernels (tenseg.kernels) against the book's matrix forms and finite differences."""

import numpy as np

from tenseg import kernels as kn
from tenseg.topologies import prism_tower

S = prism_tower(n=3)
N, MEM, n, d = S.nodes, S.members, S.n_nodes, S.dim
C = S.C.toarray()
RNG = np.random.default_rng(7)
SIGMA = RNG.standard_normal(S.n_members)


def test_member_vectors_and_internal_forces_match_matrix_forms():
    np.testing.assert_allclose(kn.member_vectors(N, MEM), N @ C.T, atol=1e-15)
    # F = -N C^T Sigma C (Sec. 2.2, ERRATA 3)
    np.testing.assert_allclose(kn.internal_forces(N, MEM, SIGMA),
                               -N @ C.T @ np.diag(SIGMA) @ C, atol=1e-13)


def test_equilibrium_columns_vectorise_the_equilibrium_equation():
    A = kn.equilibrium_columns(kn.member_vectors(N, MEM), MEM, n)
    # A sigma = vec(N C^T Sigma C), node-major
    np.testing.assert_allclose(A @ SIGMA, (N @ C.T @ np.diag(SIGMA) @ C).T.ravel(), atol=1e-13)


def test_length_derivatives_match_finite_differences():
    l0 = kn.member_lengths(kn.member_vectors(N, MEM))
    J = kn.length_gradient(N, MEM).toarray()
    h = 1e-6
    v = RNG.standard_normal(N.shape)
    Np, Nm = N + h * v, N - h * v
    fd = (kn.member_lengths(kn.member_vectors(Np, MEM))
          - kn.member_lengths(kn.member_vectors(Nm, MEM))) / (2 * h)
    np.testing.assert_allclose(J @ v.T.ravel(), fd, rtol=1e-7, atol=1e-9)
    # second derivative along v: dm^T H dm with dm the change of the member vector
    H = kn.length_hessian_blocks(kn.member_vectors(N, MEM), l0)
    dm = kn.member_vectors(v, MEM)
    second = np.einsum("im,mij,jm->m", dm, H, dm)
    h2 = 1e-4  # central second difference: O(h^2) truncation, O(eps / h^2) rounding
    fd2 = (kn.member_lengths(kn.member_vectors(N + h2 * v, MEM)) - 2 * l0
           + kn.member_lengths(kn.member_vectors(N - h2 * v, MEM))) / h2**2
    np.testing.assert_allclose(second, fd2, rtol=1e-5, atol=1e-6)


def test_assembly_matches_the_kronecker_sum():
    kappa = 1.0 + RNG.random(S.n_members)
    M = kn.member_vectors(N, MEM)
    u = M / kn.member_lengths(M)
    L = kn.stiffness_blocks(u, SIGMA, kappa - SIGMA)
    K = kn.assemble_blocks(kn.stiffness_pattern(MEM, n, d), L).toarray()
    # K = sum_k d_k d_k^T (x) L_k (Sec. 2.5)
    ref = sum(np.kron(np.outer(C[k], C[k]), L[k]) for k in range(S.n_members))
    np.testing.assert_allclose(K, ref, atol=1e-12)
    free = np.arange(3, d * n)
    Kf = kn.assemble_blocks(kn.stiffness_pattern(MEM, n, d, free), L).toarray()
    np.testing.assert_allclose(Kf, ref[np.ix_(free, free)], atol=1e-12)


def test_laws_2_6_and_2_7():
    is_bar = np.array([True, False, False])
    kappa = np.array([10.0, 10.0, 10.0])
    l = np.array([1.0, 1.0, 1.0])
    sigma = kn.force_density_law(kappa, np.array([1.1, 0.9, 1.2]), l, is_bar)
    # the bar pushes, the stretched string pulls, the short string is slack
    np.testing.assert_allclose(sigma, [-1.0, 1.0, 0.0], atol=1e-15)
    np.testing.assert_allclose(kn.rest_length_law(kappa[:2], sigma[:2], l[:2]), [1.1, 0.9])
