"""Worked examples 2.1-2.5 of Chapter 2 (equilibrium), book lines 762-952.

Book indices are 1-based; the code's are 0-based (node n1 is column 0, bar b1
is member 0, string s1 is member m_b).
"""

from __future__ import annotations

import numpy as np
import pytest

from tenseg import Structure
from tenseg.statics.class1 import class1_partition, class1_residuals
from tenseg.statics.equilibrium import equilibrium_matrix, equilibrium_residual
from tenseg.statics.feasibility import prestress
from tenseg.statics.selfstress import self_stress
from tenseg.topologies import planar_cross, simple_planar

# exact small-integer data: only rounding of a few operations separates the results
EXACT = 1e-12


def _parallel(x: np.ndarray, y: np.ndarray) -> float:
    """|sin| of the angle between two vectors (0 when proportional)."""
    x = x / np.linalg.norm(x)
    y = y / np.linalg.norm(y)
    return float(np.linalg.norm(x - (x @ y) * y))


# ----------------------------------------------------------------- Example 2.1
def test_example_2_1_connectivity_and_member_matrix():
    """Example 2.1 (line 762): C_B, C_S and M = N C^T exactly as printed."""
    s = planar_cross()
    C_B = np.array([[-1, 0, 1, 0], [0, -1, 0, 1]])
    C_S = np.array([[-1, 1, 0, 0], [0, -1, 1, 0], [0, 0, -1, 1], [1, 0, 0, -1]])
    np.testing.assert_array_equal(s.C_b.toarray(), C_B)
    np.testing.assert_array_equal(s.C_s.toarray(), C_S)
    np.testing.assert_array_equal(s.nodes, np.hstack([np.eye(2), -np.eye(2)]))
    M = np.array([[-2, 0, -1, -1, 1, 1], [0, -2, 1, -1, -1, 1]])
    np.testing.assert_allclose(s.M, M, atol=EXACT)


def test_example_2_1_equilibrium_matrix_form():
    """Example 2.1: [-B Lambda, S Gamma] C as printed (line 790), for arbitrary values."""
    s = planar_cross()
    lam = np.array([0.7, 1.3])
    g = np.array([0.2, 0.5, 1.1, 1.9])
    sigma = np.concatenate([-lam, g])
    printed = np.array([
        [g[0] + g[3] - 2 * lam[0], g[1] - g[0], 2 * lam[0] - g[1] - g[2], g[2] - g[3]],
        [g[3] - g[0], g[0] + g[1] - 2 * lam[1], g[2] - g[1], 2 * lam[1] - g[2] - g[3]],
    ])
    np.testing.assert_allclose(equilibrium_residual(s, sigma), printed, atol=EXACT)


def test_example_2_1_self_stress_is_all_equal():
    """Example 2.1: equilibrium needs lambda_1 = lambda_2 = gamma_1..4: s = 1, (-1,-1,1,1,1,1)."""
    s = planar_cross()
    r = self_stress(s)
    assert r.n_self_stress == 1
    assert r.rank == 5
    assert r.n_rigid_modes == 3 and r.n_internal_mechanisms == 0
    assert _parallel(r.self_stress[:, 0], np.array([-1, -1, 1, 1, 1, 1.0])) < EXACT
    p = prestress(s)
    assert p.feasible
    np.testing.assert_allclose(p.force_density, [-1, -1, 1, 1, 1, 1], atol=1e-9)  # LP tol


def test_example_2_1_dropping_a_column_of_C():
    """Example 2.1 (line 800): dropping one column of C leaves 6 equations in 6 unknowns.

    The text calls that system "square and nonsingular"; it is square but has
    rank 5 (a nonsingular homogeneous system would force Lambda = Gamma = 0).
    The dropped node's equations follow from the others because C 1 = 0."""
    s = planar_cross()
    A = equilibrium_matrix(s).toarray()
    reduced = A[2:]  # drop node n1 (column 1 of C): its two rows
    assert reduced.shape == (6, 6)
    assert np.linalg.matrix_rank(A) == np.linalg.matrix_rank(reduced) == 5


# ----------------------------------------------------------------- Example 2.2
@pytest.mark.parametrize("alpha", [0.1, 0.3, 0.5, 0.77])
def test_example_2_2_simple_structure(alpha):
    """Example 2.2 (line 806, ERRATA 4: N = [n1 n2 n3]): sigma_2 = -sigma_1/alpha,
    sigma_3 = -sigma_1/(1 - alpha)."""
    s = simple_planar(alpha)
    C = np.array([[-1, 1, 0], [0, -1, 1], [1, 0, -1]])
    np.testing.assert_array_equal(s.C.toarray(), C)
    r = self_stress(s)
    # collinear: 3 members along one line, rank 2 in the plane
    assert r.n_self_stress == 1
    sigma1 = -1.0
    expected = np.array([sigma1, -sigma1 / alpha, -sigma1 / (1 - alpha)])
    assert _parallel(r.self_stress[:, 0], expected) < EXACT
    p = prestress(s)
    assert p.feasible
    assert _parallel(p.force_density, expected) < 1e-9  # LP tolerance


# ----------------------------------------------------------------- Example 2.3
def test_example_2_3_affine_cross():
    """Example 2.3 (line 871, ERRATA 5): N~ = T N + t 1^T with t = (1, 1), not (1, 0);
    Sigma is unchanged and V'_k = sigma_k ||T m_k|| is proportional to
    [2, 2 sqrt 2, 1, sqrt 5, 1, sqrt 5]."""
    s = planar_cross()
    T = np.array([[1.0, 1.0], [0.0, 1.0]])
    printed = np.array([[2, 2, 0, 0], [1, 2, 1, 0.0]])
    np.testing.assert_allclose(s.affine(T, [1.0, 1.0]).nodes, printed, atol=EXACT)
    assert not np.allclose(s.affine(T, [1.0, 0.0]).nodes, printed)  # the printed t
    st = s.affine(T, [1.0, 1.0])
    np.testing.assert_allclose(equilibrium_residual(st, s.force_density), 0, atol=EXACT)
    forces = np.abs(s.force_density) * st.lengths
    expected = np.array([2, 2 * np.sqrt(2), 1, np.sqrt(5), 1, np.sqrt(5)])
    np.testing.assert_allclose(forces / forces[0], expected / expected[0], rtol=EXACT)
    assert self_stress(st).n_self_stress == 1
    assert prestress(st).feasible


# ----------------------------------------------------------------- Example 2.4
@pytest.mark.parametrize("primal", [planar_cross(), simple_planar(0.3)], ids=["cross", "simple"])
def test_example_2_4_duals(primal):
    """Example 2.4 (line 905, Fig. 2.4): a dual is in equilibrium with -Sigma.

    The brief for this test claimed the dual cross and the dual simple structure
    have no strictly feasible prestress.  That is not so: the dual keeps
    equilibrium with -Sigma *and* swaps bars and strings, so every sign
    constraint still holds (the square of four bars braced by two crossing
    strings; a string along two collinear bars).  What fails is -Sigma on the
    primal itself (strings would push)."""
    dual = primal.dual()
    np.testing.assert_allclose(equilibrium_residual(dual), 0, atol=EXACT)
    assert self_stress(dual).n_self_stress == self_stress(primal).n_self_stress == 1
    p = prestress(dual)
    assert p.feasible
    # the dual's prestress is the primal's, reversed and re-ordered
    mb = primal.n_bars
    back = -np.concatenate([p.force_density[dual.n_bars:], p.force_density[: dual.n_bars]])
    assert _parallel(back, primal.force_density) < 1e-9  # LP tolerance
    flipped = -primal.force_density
    assert np.any(flipped[mb:] < 0)  # -Sigma on the primal: its strings would push
    # the same members with no bars at all admit no prestress
    all_strings = Structure(primal.nodes, strings=primal.members)
    q = prestress(all_strings)
    assert not q.feasible
    assert "string" in q.message


# ----------------------------------------------------------------- Example 2.5
def test_example_2_5_class1_cross():
    """Example 2.5 (line 931): C_S1, C_S2 as printed; with ERRATA 6,
    B Lambda = -S Gamma C_S1 = S Gamma C_S2, and all force densities equal."""
    s = planar_cross()
    part = class1_partition(s)
    np.testing.assert_array_equal(part.permutation, [0, 1, 2, 3])
    C_S1 = np.array([[-1, 1], [0, -1], [0, 0], [1, 0]])
    C_S2 = np.array([[0, 0], [1, 0], [-1, 1], [0, -1]])
    np.testing.assert_array_equal(part.C_s1.toarray(), C_S1)
    np.testing.assert_array_equal(part.C_s2.toarray(), C_S2)
    g = np.array([0.2, 0.5, 1.1, 1.9])
    lam = np.array([0.7, 1.3])
    S = s.S
    SGC1 = S @ np.diag(g) @ C_S1
    SGC2 = S @ np.diag(g) @ C_S2
    np.testing.assert_allclose(SGC1, [[g[0] + g[3], g[1] - g[0]], [g[3] - g[0], g[0] + g[1]]],
                               atol=EXACT)
    np.testing.assert_allclose(SGC2, [[-(g[1] + g[2]), g[2] - g[3]],
                                      [g[2] - g[1], -(g[2] + g[3])]], atol=EXACT)
    np.testing.assert_allclose(s.B @ np.diag(lam), np.diag(-2 * lam), atol=EXACT)
    # at the book's equilibrium (all equal) both corrected residuals vanish ...
    res = class1_residuals(s, s.force_density)
    assert res.max_abs < EXACT
    # ... and the printed signs B Lambda = S Gamma C_S1 would need bars in tension
    BL = s.B * (-s.force_density[:2])
    SG = s.S * s.force_density[2:]
    assert not np.allclose(BL, SG @ C_S1)
