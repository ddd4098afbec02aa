"""Chapter 2, Secs. 2.5-2.5.4: stiffness, modes, rigid modes, stability, condensation.

Book text: /work/shared/book/000_3ffd2cce26bca385.txt.  Nodes and members are
0-based here; the book's n1 is node 0, its member k (bars first) is member
k - 1.  Coordinates are ordered as vec(H): x1, y1, x2, y2, ...

Tolerances: the examples are exact rational/surd numbers, so ``1e-12``
(rounding only) unless stated.
"""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg as sla

from tenseg.statics.condensation import condense
from tenseg.statics.rigid import rigid_body_motions
from tenseg.statics.stability_check import elastic_basis, elastic_stiffness, stability
from tenseg.statics.stiffness import stiffness_blocks, stiffness_matrix
from tenseg.topologies import planar_cross, simple_planar

KB, KS, GAMMA = 5.0, 2.0, 0.5  # the values the issue fixes for Examples 2.8-2.13
ATOL = 1e-12


def cross(gamma: float = GAMMA, kb: float = KB, ks: float = KS):
    return planar_cross(gamma=gamma).with_stiffness(bars=kb, strings=ks)


def simple(alpha: float = 0.3, gamma: float = GAMMA, kb: float = KB, ks: float = KS):
    return simple_planar(alpha, gamma).with_stiffness(bars=kb, strings=ks)


def block(K: np.ndarray, i: int, j: int, d: int = 2) -> np.ndarray:
    return K[d * i : d * i + d, d * j : d * j + d]


def same_span(A: np.ndarray, B: np.ndarray, tol: float = 1e-10) -> bool:
    """Two sets of column vectors span the same subspace."""
    QA, QB = sla.orth(A), sla.orth(B)
    return QA.shape[1] == QB.shape[1] and np.linalg.norm(QA - QB @ (QB.T @ QA)) < tol


def test_example_2_6_cross_L_blocks_and_K_structure():
    """Example 2.6 (book line 985): L blocks of the cross and the block pattern of K."""
    kb, ks, g = KB, KS, GAMMA
    L = stiffness_blocks(cross())
    np.testing.assert_allclose(L[0], np.diag([kb, -g]), atol=ATOL)
    np.testing.assert_allclose(L[1], np.diag([-g, kb]), atol=ATOL)
    L35 = 0.5 * np.array([[ks + g, -(ks - g)], [-(ks - g), ks + g]])
    L46 = 0.5 * np.array([[ks + g, ks - g], [ks - g, ks + g]])
    for k in (2, 4):  # the book's i = 3, 5
        np.testing.assert_allclose(L[k], L35, atol=ATOL)
    for k in (3, 5):  # the book's i = 4, 6
        np.testing.assert_allclose(L[k], L46, atol=ATOL)
    K = stiffness_matrix(cross()).toarray()
    L1, L2, L3, L4, L5, L6 = L
    expected = [
        [L1 + L3 + L6, -L3, -L1, -L6],
        [-L3, L2 + L3 + L4, -L4, -L2],
        [-L1, -L4, L1 + L4 + L5, -L5],
        [-L6, -L2, -L5, L2 + L5 + L6],
    ]
    for i in range(4):
        for j in range(4):
            np.testing.assert_allclose(block(K, i, j), expected[i][j], atol=ATOL)


@pytest.mark.parametrize("alpha", [0.3, 0.5, 0.8])
def test_example_2_7_simple_structure_L_blocks(alpha):
    """Example 2.7 (book line 1000): n1 = e_x, n2 = -e_x, sigma = (-g, g/alpha, g/(1-alpha))."""
    s = simple(alpha)
    np.testing.assert_allclose(s.nodes[:, 0], [1.0, 0.0])
    np.testing.assert_allclose(s.nodes[:, 1], [-1.0, 0.0])
    np.testing.assert_allclose(s.force_density, [-GAMMA, GAMMA / alpha, GAMMA / (1 - alpha)])
    L = stiffness_blocks(s)
    np.testing.assert_allclose(L[0], np.diag([KB, -GAMMA]), atol=ATOL)
    np.testing.assert_allclose(L[1], np.diag([KS, GAMMA / alpha]), atol=ATOL)
    np.testing.assert_allclose(L[2], np.diag([KS, GAMMA / (1 - alpha)]), atol=ATOL)
    K = stiffness_matrix(s).toarray()
    L1, L2, L3 = L
    expected = [[L1 + L3, -L1, -L3], [-L1, L1 + L2, -L2], [-L3, -L2, L2 + L3]]
    for i in range(3):
        for j in range(3):
            np.testing.assert_allclose(block(K, i, j), expected[i][j], atol=ATOL)


# Example 2.8's modal vector matrix H_xi (book line 1035); the illegible entry in row 3,
# column 8 is 0 (ERRATA 7).
H_2_8 = np.array([
    [-1, 1, 1, 1, 0, 0, -1, -1],
    [2, 0, -1, 0, -1, -1, 0, 0],
    [-2, 1, 2, 0, -1, 0, 1, 0],
    [1, 0, 0, -1, 0, 1, 0, -1],
    [-1, 1, 1, -1, 0, 0, -1, 1],
    [0, 0, 1, 0, 1, -1, 0, 0],
    [0, 1, 0, 0, 1, 0, 1, 0],
    [1, 0, 0, 1, 0, 1, 0, 1],
], dtype=float)


def test_example_2_8_cross_modes():
    """Example 2.8 (book line 1035): modes 0,0,0,2(kB+g),2(kS-g),2(kS+g),2(kS+g),2(kB+kS)."""
    kb, ks, g = KB, KS, GAMMA
    symbolic = [0, 0, 0, 2 * (kb + g), 2 * (ks - g), 2 * (ks + g), 2 * (ks + g), 2 * (kb + ks)]
    K = stiffness_matrix(cross()).toarray()
    xi = np.linalg.eigvalsh(K)
    np.testing.assert_allclose(xi, np.sort(symbolic), atol=1e-12)
    np.testing.assert_allclose(xi, [0, 0, 0, 3, 5, 5, 11, 14], atol=1e-12)


def test_example_2_8_cross_modal_vectors_span_eigenspaces():
    """Example 2.8: each printed column of H_xi lies in the eigenspace of its mode (ERRATA 7).

    Repeated modes (0 three times, 2(kS+g) twice) are compared as subspaces.
    """
    kb, ks, g = KB, KS, GAMMA
    symbolic = np.array([0, 0, 0, 2 * (kb + g), 2 * (ks - g), 2 * (ks + g), 2 * (ks + g),
                         2 * (kb + ks)])
    K = stiffness_matrix(cross()).toarray()
    np.testing.assert_allclose(K @ H_2_8, H_2_8 * symbolic, atol=1e-12)
    vals, vecs = np.linalg.eigh(K)
    for value in np.unique(symbolic):
        cols = np.isclose(symbolic, value)
        mine = vecs[:, np.isclose(vals, value, atol=1e-9)]
        assert same_span(H_2_8[:, cols], mine)


def test_example_2_9_simple_structure_modes():
    """Example 2.9 (book line 1062): alpha = 0.3 gives 0, 0, 0, 3.762, 6, 12."""
    alpha = 0.3
    xi = np.linalg.eigvalsh(stiffness_matrix(simple(alpha)).toarray())
    symbolic = [0, 0, 0, 2 * (1 / (alpha * (1 - alpha)) - 1) * GAMMA, 3 * KS, 2 * KB + KS]
    np.testing.assert_allclose(xi, np.sort(symbolic), atol=1e-12)
    # 3.762 printed to 4 digits: rtol 1e-3.
    np.testing.assert_allclose(xi[3:], [3.762, 6, 12], rtol=1e-3)


@pytest.mark.parametrize("alpha", [0.3, 0.6])
def test_example_2_9_modal_vectors(alpha):
    """Example 2.9: the printed H_xi columns are eigenvectors of their modes."""
    a = alpha
    H = np.array([
        [0, 1, 0, 0, -0.5, -1],
        [1 / a, 0, -(1 - a) / a, -a, 0, 0],
        [0, 1, 0, 0, -0.5, 1],
        [0, 0, 1, -(1 - a), 0, 0],
        [0, 1, 0, 0, 1, 0],
        [1, 0, 0, 1, 0, 0],
    ])
    xi = np.array([0, 0, 0, 2 * (1 / (a * (1 - a)) - 1) * GAMMA, 3 * KS, 2 * KB + KS])
    K = stiffness_matrix(simple(alpha)).toarray()
    np.testing.assert_allclose(K @ H, H * xi, atol=1e-12)
    _, vecs = np.linalg.eigh(K)
    assert same_span(H[:, :3], vecs[:, :3])


def test_example_2_10_elastic_basis():
    """Example 2.10 (book line 1115): B_E is orthonormal and orthogonal to B_R.

    Our B_E is another basis of the same space; the printed one satisfies the same
    properties, and both give K_E with the elastic modes 3, 5, 5, 11, 14 of Example 2.8.
    """
    s = cross()
    BR = rigid_body_motions(s)
    BE = elastic_basis(s)
    r3, r15 = np.sqrt(3), np.sqrt(15)
    BE_book = 0.5 * np.array([
        [1, -r15 / 3, 0, -r3 / 3, 0],
        [-1, -r15 / 5, -r15 / 15, 0, -r3 / 3],
        [-1, r15 / 15, -r15 / 5, -r3 / 3, 0],
        [0, 0, 0, 0, r3],
        [0, 0, 0, r3, 0],
        [0, 0, r15 / 3, 0, -r3 / 3],
        [0, 4 * r15 / 15, r15 / 5, -r3 / 3, 0],
        [1, r15 / 5, -4 * r15 / 15, 0, -r3 / 3],
    ])
    K = stiffness_matrix(s).toarray()
    for basis in (BE, BE_book):
        assert basis.shape == (8, 5)
        np.testing.assert_allclose(basis.T @ basis, np.eye(5), atol=1e-12)
        np.testing.assert_allclose(basis.T @ BR, 0.0, atol=1e-12)
        np.testing.assert_allclose(np.linalg.eigvalsh(basis.T @ K @ basis), [3, 5, 5, 11, 14],
                                   atol=1e-12)
    np.testing.assert_allclose(np.linalg.eigvalsh(elastic_stiffness(s)), [3, 5, 5, 11, 14],
                               atol=1e-12)
    # The book's B_R = [h2, h1 + h3, h2 - h3] spans the rigid modal vectors of Example 2.8.
    h1, h2, h3 = H_2_8[:, 0], H_2_8[:, 1], H_2_8[:, 2]
    assert same_span(np.column_stack([h2, h1 + h3, h2 - h3]), BR)


@pytest.mark.parametrize(("kb", "ks", "gamma"), [(5.0, 2.0, 0.5), (1.0, 3.0, 0.5), (0.2, 4.0, 1.5)])
def test_example_2_11_cross_smallest_elastic_eigenvalue(kb, ks, gamma):
    """Example 2.11 (book line 1133): min xi(K_E) = 2 min{kB + g, kS - g} > 0 (stable)."""
    res = stability(cross(gamma, kb, ks))
    assert res.verdict == "stable" and res.stable
    assert res.n_rigid_modes == 3
    assert res.smallest_elastic_eigenvalue == pytest.approx(2 * min(kb + gamma, ks - gamma),
                                                            rel=1e-12)


@pytest.mark.parametrize(("gamma", "verdict"), [(0.5, "stable"), (0.0, "infinitesimal mechanism"),
                                                (-0.5, "unstable")])
@pytest.mark.parametrize("alpha", [0.3, 0.5])
def test_example_2_12_simple_structure_verdicts(alpha, gamma, verdict):
    """Example 2.12 (book line 1141): stable for g > 0, infinitesimal mechanism at g = 0,
    unstable for g < 0; the smallest elastic eigenvalue is 2[1/(alpha(1-alpha)) - 1] g."""
    res = stability(simple(alpha, gamma))
    assert res.verdict == verdict
    assert res.stable is (verdict == "stable")
    expected = 2 * (1 / (alpha * (1 - alpha)) - 1) * gamma
    assert res.smallest_elastic_eigenvalue == pytest.approx(expected, abs=1e-12)
    # The mode moves the nodes perpendicular to the (collinear) members.
    H = res.mode
    np.testing.assert_allclose(H[0], 0.0, atol=1e-12)


def test_example_2_13_condensing_n3():
    """Example 2.13 (book line 1188): condensing n3 leaves 0, 0, 0, 2 kB + kS."""
    s = simple()
    res = condense(s, [2])
    assert res.method == "cholesky"
    np.testing.assert_allclose(np.linalg.eigvalsh(res.K_e), [0, 0, 0, 2 * KB + KS], atol=1e-12)
    # The book's expression with the L blocks (K_ei^T K_ii^-1 K_ei with internal rows).
    L1, L2, L3 = stiffness_blocks(s)
    Kee = np.block([[L1 + L3, -L1], [-L1, L1 + L2]])
    Kie = np.block([[-L3, -L2]])
    Ke_book = Kee - Kie.T @ np.linalg.inv(L2 + L3) @ Kie
    np.testing.assert_allclose(res.K_e, Ke_book, atol=1e-12)
