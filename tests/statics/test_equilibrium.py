"""Equilibrium matrix, residuals and support reactions (Secs. 2.4, 2.6)."""

from __future__ import annotations

import numpy as np
import pytest

from tenseg import Structure, StructureError
from tenseg.members import nodal_forces
from tenseg.statics.equilibrium import (
    equilibrium_matrix,
    equilibrium_residual,
    free_dof_residual,
    resolve_loads,
    support_reactions,
)
from tenseg.topologies import planar_cross, prism_tower, simple_planar

ROUND = 1e-12  # exact up to rounding of O(1) numbers


def _dense_A(s: Structure) -> np.ndarray:
    """Reference: column k = vec(m_k c_k^T), from dense C (small structures only)."""
    C = s.C.toarray()
    cols = [np.outer(s.M[:, k], C[k]).T.ravel() for k in range(s.n_members)]
    return np.column_stack(cols)[s.free_dofs]


@pytest.mark.parametrize("s", [planar_cross(), simple_planar(0.4), prism_tower(n=3, p=4)],
                         ids=["cross", "simple", "tower"])
def test_matrix_matches_definition(s):
    A = equilibrium_matrix(s)
    assert A.format == "csr"
    np.testing.assert_allclose(A.toarray(), _dense_A(s), atol=ROUND)
    An = equilibrium_matrix(s, normalized=True).toarray()
    np.testing.assert_allclose(An * s.lengths, A.toarray(), atol=ROUND)
    np.testing.assert_allclose(np.linalg.norm(An, axis=0), np.sqrt(2.0), rtol=ROUND)


def test_matrix_times_sigma_is_vec_of_NCSC():
    s = prism_tower(n=4)
    rng = np.random.default_rng(1)
    sigma = rng.standard_normal(s.n_members)
    NCSC = s.nodes @ s.C.T.toarray() @ np.diag(sigma) @ s.C.toarray()
    np.testing.assert_allclose(equilibrium_matrix(s) @ sigma, NCSC.T.ravel(), atol=ROUND)
    np.testing.assert_allclose(equilibrium_residual(s, sigma), NCSC, atol=ROUND)
    np.testing.assert_allclose(equilibrium_residual(s, sigma), -nodal_forces(s, sigma),
                               atol=ROUND)


def test_supports_remove_rows_and_give_reactions():
    s = planar_cross().with_supports([(0, "xy"), (2, "y")])
    A = equilibrium_matrix(s)
    assert A.shape == (5, 6)
    np.testing.assert_array_equal(s.free_dofs, [2, 3, 4, 6, 7])
    W = np.zeros((2, 4))
    W[1, 1] = -1.0
    sigma = np.array([-0.75, -1.0, 0.5, 0.5, 1.0, 1.0])
    np.testing.assert_allclose(free_dof_residual(s, sigma, loads=W), 0, atol=ROUND)
    R = support_reactions(s, sigma, loads=W)
    # rho = -(F + W) at the fixed coordinates, F = -N C^T Sigma C (Sec. 2.6.1)
    F = -(s.nodes @ s.C.T.toarray() @ np.diag(sigma) @ s.C.toarray())
    np.testing.assert_allclose(R[s.supports], -(F + W)[s.supports], atol=ROUND)
    assert np.all(R[~s.supports] == 0)
    # the residual leaves the supports' share out: zero at fixed coordinates
    np.testing.assert_array_equal(equilibrium_residual(s, sigma, loads=W)[s.supports], 0)
    # global balance: loads plus reactions sum to zero
    np.testing.assert_allclose((W + R).sum(axis=1), 0, atol=ROUND)


def test_loads_default_to_structure_loads():
    W = np.arange(8.0).reshape(2, 4)
    s = planar_cross().with_loads(W)
    np.testing.assert_array_equal(resolve_loads(s), W)
    np.testing.assert_allclose(equilibrium_residual(s), -W, atol=ROUND)
    np.testing.assert_array_equal(resolve_loads(planar_cross()), np.zeros((2, 4)))


def test_no_members():
    s = Structure(np.eye(2))
    assert equilibrium_matrix(s).shape == (4, 0)


# ------------------------------------------------------------------ bad input
def test_bad_structure_argument():
    with pytest.raises(StructureError, match="Structure"):
        equilibrium_matrix(np.eye(2))
    with pytest.raises(StructureError, match="Structure"):
        equilibrium_residual("cross")


def test_wrong_length_force_density():
    s = planar_cross()
    with pytest.raises(StructureError, match=r"expected \(6,\)"):
        equilibrium_residual(s, np.ones(5))
    with pytest.raises(StructureError, match=r"force density of string 0 \(.s1.\) is nan"):
        equilibrium_residual(s, [1, 1, np.nan, 1, 1, 1])
    with pytest.raises(StructureError, match="no force densities"):
        equilibrium_residual(Structure(s.nodes, bars=s.bars, strings=s.strings))


def test_bad_loads():
    s = planar_cross()
    with pytest.raises(StructureError, match=r"expected \(2, 4\).*transpose"):
        equilibrium_residual(s, loads=np.zeros((4, 2)))
    W = np.zeros((2, 4))
    W[1, 3] = np.nan
    with pytest.raises(StructureError, match=r"node 3 .*non-finite y"):
        support_reactions(s, loads=W)
    with pytest.raises(StructureError, match=r"loads has shape \(2, 3\)"):
        resolve_loads(s, np.zeros((2, 3)))
    with pytest.raises(StructureError, match="Structure"):
        resolve_loads(None)
    with pytest.raises(StructureError, match="numeric"):
        free_dof_residual(s, loads=[["a", "b"]])
