"""Self-stress and mechanism counts (tenseg.statics.selfstress) checked independently of the
rank that self_stress decides: explicit states, a pivoted QR, and the drawn spectrum."""

from __future__ import annotations

import json

import matplotlib
import numpy as np
import pytest

from tenseg import Structure
from tenseg.statics import rigid_body_motions, self_stress
from tenseg.statics.equilibrium import equilibrium_matrix
from tenseg.topologies import GENERATORS, planar_cross, prism_tower, simple_planar

matplotlib.use("Agg")


def _projector(X: np.ndarray) -> np.ndarray:
    Q = np.linalg.qr(X)[0]
    return Q @ Q.T


def _cross_states():
    """Example 2.1 (book line 762): the self-stress (-1, -1, 1, 1, 1, 1); the mechanisms
    are the three rigid motions (two translations and the rotation, vec(H) node-major)."""
    s = planar_cross()
    X = np.array([[-1.0, -1, 1, 1, 1, 1]]).T
    N = s.nodes
    rot = np.vstack([-N[1], N[0]]).T.ravel()
    K = np.column_stack([np.tile([1.0, 0.0], 4), np.tile([0.0, 1.0], 4), rot])
    return s, X, K


def _simple_states(alpha: float = 0.3):
    """Example 2.2 (line 806): sigma = (sigma1, -sigma1/alpha, -sigma1/(1-alpha)); the three
    collinear members also leave a first-order mechanism: node n3 moving across the line
    (Example 2.12, line 1141), besides the three rigid motions."""
    s = simple_planar(alpha)
    X = np.array([[-1.0, 1 / alpha, 1 / (1 - alpha)]]).T
    N = s.nodes
    rot = np.vstack([-N[1], N[0]]).T.ravel()
    across = np.zeros(6)
    across[5] = 1.0  # y of node 2
    K = np.column_stack([np.tile([1.0, 0.0], 3), np.tile([0.0, 1.0], 3), rot, across])
    return s, X, K


@pytest.mark.parametrize("method", ["dense", "sparse"])
@pytest.mark.parametrize("states", [_cross_states, _simple_states], ids=["cross", "simple"])
def test_maxwell_calladine_from_explicit_states(states, method):
    """s and k from explicit independent states (A X = 0, A^T K = 0), not from a rank;
    then s - k = m - n_f is a check: 1 - 3 = 6 - 8 for the cross, 1 - 4 = 3 - 6 for the
    simple structure."""
    s, X, K = states()
    A = equilibrium_matrix(s).toarray()
    assert np.abs(A @ X).max() < 1e-12 and np.abs(A.T @ K).max() < 1e-12
    n_s, n_k = np.linalg.matrix_rank(X), np.linalg.matrix_rank(K)
    assert n_s - n_k == s.n_members - len(s.free_dofs)
    r = self_stress(s, method=method)
    assert (r.n_self_stress, r.n_mechanisms) == (n_s, n_k)
    # the computed bases span exactly the explicit states
    np.testing.assert_allclose(_projector(r.self_stress), _projector(X), atol=1e-10)
    np.testing.assert_allclose(_projector(r.mechanisms), _projector(K), atol=1e-10)
    assert r.n_rigid_modes == rigid_body_motions(s).shape[1] == 3


def test_sparse_self_stress_of_an_all_zero_equilibrium_matrix():
    """A bar perpendicular to the only free coordinate: A = 0 (rank 0, one mechanism).

    The sparse path used to factor A^T A + delta I with delta = 1e-12 sigma_max^2 = 0 and
    stopped with "Factor is exactly singular" although the dense path answers.
    """
    s = Structure(np.array([[0.0, 1.0], [0.0, 0.0]]), bars=[[0, 1]],
                  supports=[(0, "xy"), (1, "x")])
    dense = self_stress(s, method="dense")
    sparse = self_stress(s, method="sparse")
    assert (dense.rank, dense.n_self_stress, dense.n_mechanisms) == (0, 1, 1)
    assert (sparse.rank, sparse.n_self_stress, sparse.n_mechanisms) == (0, 1, 1)
    np.testing.assert_allclose(np.abs(sparse.self_stress), [[1.0]])
    np.testing.assert_allclose(np.abs(sparse.mechanisms), [[1.0]])  # y of node 1
    assert json.loads(json.dumps(sparse.to_dict(), allow_nan=False))["rank"] == 0


@pytest.mark.parametrize("name", sorted(GENERATORS))
def test_dense_and_sparse_self_stress_agree_on_the_generators(name):
    """The SVD and the block inverse iteration decide the same rank and spaces (the counts
    of the report against a pivoted QR: test_public_api.py::test_every_generator_analyses)."""
    s = GENERATORS[name]()
    dense, sparse = self_stress(s, method="dense"), self_stress(s, method="sparse")
    assert (sparse.rank, sparse.n_rigid_modes, sparse.n_internal_mechanisms) == \
        (dense.rank, dense.n_rigid_modes, dense.n_internal_mechanisms)
    if dense.n_self_stress:
        np.testing.assert_allclose(_projector(sparse.self_stress), _projector(dense.self_stress),
                                   atol=1e-8)
    for res in (dense, sparse):
        json.dumps(res.to_dict(), allow_nan=False)


def test_plot_shows_the_singular_values_and_the_tolerance():
    """Two-stage tower: one self-stress per stage (s = 2), k = n + 6 = 8, rank 27 - 8 = 19."""
    import matplotlib.pyplot as plt

    r = self_stress(prism_tower(n=2))
    ax = r.plot()
    assert ax.get_title() == "dense: rank 19, s = 2, k = 8"
    assert ax.get_yscale() == "log"
    nonzero, zero, tol = ax.lines
    assert len(nonzero.get_xdata()) == 19 and len(zero.get_xdata()) == 2
    np.testing.assert_allclose(np.sort(np.r_[zero.get_ydata(), nonzero.get_ydata()]),
                               r.singular_values)
    assert np.all(zero.get_ydata() < r.tolerance) and np.all(nonzero.get_ydata() > r.tolerance)
    np.testing.assert_array_equal(tol.get_ydata(), [r.tolerance, r.tolerance])
    assert [t.get_text() for t in ax.get_legend().get_texts()] == [
        "nonzero", "zero (null space)", "tolerance"]
    plt.close(ax.figure)
