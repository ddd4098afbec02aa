"""Self-stress and mechanism counts of the benchmark towers, checked by an independent rank.

The sparse method (block inverse iteration + Rayleigh–Ritz) is compared with
LAPACK's QR with column pivoting (``scipy.linalg.qr(..., pivoting=True)``) on
the same normalised matrix and the same tolerance, and with an explicit lower
bound: every prism stage carries its own self-stress.  The QR runs at 200
stages (about 2 s; at 500 it took 37 s); the 500-stage counts are checked by
the certified sparse LU count against the explicit lower bound.
"""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg as sla
import scipy.sparse.linalg as spla

from tenseg.statics.equilibrium import equilibrium_matrix
from tenseg.statics.selfstress import rank_tolerance, self_stress
from tenseg.topologies import prism_tower


def _qr_rank(A_norm) -> tuple[int, float, float]:
    """Rank from the diagonal of R of a pivoted QR, with the gap around the tolerance."""
    # sigma_max by ARPACK, independent of the power iteration used by self_stress
    smax = float(spla.svds(A_norm, k=1, return_singular_vectors=False, random_state=0)[0])
    tol = rank_tolerance(A_norm.shape, smax)
    R = sla.qr(A_norm.toarray(), pivoting=True, mode="r")[0]
    d = np.abs(np.diag(R))
    rank = int(np.count_nonzero(d > tol))
    return rank, float(d[rank - 1]), float(d[rank:].max(initial=0.0)) / tol


def _stage_self_stresses(n: int, p: int = 3) -> np.ndarray:
    """One self-stress per stage: the minimal prism's force densities on that stage only."""
    tower = prism_tower(n=n, p=p)
    X = np.zeros((tower.n_members, n))
    ring = 1.0 / (2 * np.sin(np.pi / p))
    j = np.arange(p)
    for k in range(n):  # a loop over stages building test data, not a hot path
        X[k * p + j, k] = -1.0                        # bars of stage k
        X[n * p + k * p + j, k] = 1.0                 # its vertical strings
        X[2 * n * p + k * p + j, k] = ring            # the ring below ...
        X[2 * n * p + (k + 1) * p + j, k] = ring      # ... and the ring above
    return X


@pytest.mark.parametrize("n", [50, 200])
def test_tower_counts(n):
    tower = prism_tower(n=n)
    A = equilibrium_matrix(tower)
    r = self_stress(tower, method="sparse")
    assert r.method == "sparse"
    # independent rank: pivoted QR, same tolerance, a clear gap on both sides
    rank_qr, last_kept, dropped_over_tol = _qr_rank(equilibrium_matrix(tower, normalized=True))
    assert r.rank == rank_qr
    assert last_kept > 1e6 * r.tolerance and dropped_over_tol < 0.1
    assert r.n_self_stress == n
    assert r.n_mechanisms == n + 6 and r.n_rigid_modes == 6
    assert r.n_internal_mechanisms == n
    assert r.smallest_nonzero_singular_value > 1e6 * r.largest_zero_singular_value
    # every returned column is a null vector (rounding of O(1) sums: 1e-12)
    assert np.abs(A @ r.self_stress).max() < 1e-12
    assert np.abs(A.T @ r.mechanisms).max() < 1e-12
    # explicit lower bound s >= n: each stage's own self-stress, all independent
    X = _stage_self_stresses(n)
    assert np.abs(A @ X).max() < 1e-12
    assert np.linalg.matrix_rank(X) == n
    # ... and they lie in the computed self-stress space
    Q = np.linalg.qr(r.self_stress)[0]
    assert np.abs(X - Q @ (Q.T @ X)).max() < 1e-9
    # the fast count agrees with both
    fast = self_stress(tower, bases=False)
    assert fast.method == "lu" and fast.rank == rank_qr


@pytest.mark.parametrize("n", [500])
def test_500_stage_counts_by_the_certified_lu(n):
    """The 500-stage counts (s = 500, k = 506, 6 rigid) by the fast method, with bounds.

    s >= 500 from the explicit per-stage self-stresses; r >= 4003 from the
    certified pivots, so s = m - r <= 500: the two together fix s, and then
    k = n_free - r.  The certificate (pivot gap, null-vector residual) is
    the LU's own; the QR cross-check above runs at 200 stages.
    """
    tower = prism_tower(n=n)
    A = equilibrium_matrix(tower)
    r = self_stress(tower, bases=False)
    assert r.method == "lu"
    assert r.gap >= 1e6
    X = _stage_self_stresses(n)
    assert np.abs(A @ X).max() < 1e-12 and np.linalg.matrix_rank(X) == n  # s >= n
    assert r.n_self_stress == n
    assert (r.n_mechanisms, r.n_rigid_modes, r.n_internal_mechanisms) == (n + 6, 6, n)
