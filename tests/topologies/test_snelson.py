"""Snelson-style class-1 towers of overlapping alternating prisms (Sec. 1.4.3, Fig. 1.14)."""

import numpy as np
import pytest
import scipy.linalg as sla

from tenseg import InfeasibleError, Structure, StructureError, nodal_forces
from tenseg.statics.selfstress import self_stress
from tenseg.topologies.registry import build
from tenseg.topologies.snelson import snelson_tower, snelson_tower_geometry


def dense_A(s):
    """Equilibrium matrix built here (columns: -m_k at node i, +m_k at node j)."""
    d, n, m = s.dim, s.n_nodes, s.n_members
    A = np.zeros((d * n, m))
    for k, (i, j) in enumerate(s.members):
        A[d * i:d * i + d, k] -= s.M[:, k]
        A[d * j:d * j + d, k] += s.M[:, k]
    return A


@pytest.mark.parametrize("p", [3, 4, 5, 6, 8])
@pytest.mark.parametrize("n", [2, 3, 6])
def test_strictly_feasible_prestress(n, p):
    s = snelson_tower(n, p, r=0.8, h=1.5, lambda_=2.0)
    assert (s.n_nodes, s.n_bars, s.n_strings) == (2 * p * n, p * n, 3 * p * n + 4 * p * (n - 1))
    assert s.class_k == 1
    # overlap: every stage's top is above the next stage's bottom
    z = s.nodes[2].reshape(n, 2, p)
    assert np.all(z[:-1, 1] > z[1:, 0])
    # the solver's force densities, checked independently of it
    assert np.abs(dense_A(s) @ s.force_density).max() < 1e-11 * np.abs(s.member_forces).max()
    assert np.abs(nodal_forces(s)).max() < 1e-11 * np.abs(s.member_forces).max()
    assert s.gamma.min() > 1e-3 * s.gamma.max()
    assert s.lambda_.min() > 0 and s.lambda_.max() == pytest.approx(2.0)


@pytest.mark.parametrize("n", [2, 3, 4])
def test_counts(n):
    # No internal first-order mechanism, by a pivoted QR built here (rank 3 n_nodes - 6);
    # then Maxwell-Calladine gives s = m - 3 n_nodes + 6 = 6 (n - 1) for p = 3
    s = snelson_tower_geometry(n, 3)
    R = sla.qr(dense_A(s) / s.lengths, mode="r", pivoting=True)[0]
    diag = np.abs(np.diag(R))
    rank = int(np.count_nonzero(diag > 1e-9 * diag[0]))
    assert rank == 3 * s.n_nodes - 6
    assert s.n_members - rank == 6 * (n - 1)
    r = self_stress(s)
    assert (r.rank, r.n_self_stress, r.n_internal_mechanisms) == (rank, 6 * (n - 1), 0)


def test_saddle_strings_alone_cannot_all_pull():
    # the virtual-work argument of the module docstring: without the links, every
    # self-stress has saddle force densities summing to zero (equal shortening)
    g = snelson_tower_geometry(2, 3)
    p = 3
    keep = 3 * p * 2 + 2 * p  # verticals, rings, saddles
    s = Structure(g.nodes, bars=g.bars, strings=g.strings[:keep])
    X = self_stress(s).self_stress
    saddle = slice(s.n_bars + 3 * p * 2, s.n_members)
    np.testing.assert_allclose(X[saddle].sum(axis=0), 0.0, atol=1e-12)


def test_registry():
    s = build("snelson-tower", n=2, p=4, overlap=0.4)
    assert s.n_bars == 8 and s.gamma.min() > 0


def test_bad_input():
    for kw, msg in [({"n": 1}, "n must be an integer >= 2"),
                    ({"p": 2}, "p must be an integer >= 3"), ({"r": 0.0}, "r must"),
                    ({"h": -1.0}, "h must"), ({"overlap": 1.0}, "overlap"),
                    ({"overlap": 0.0}, "overlap"), ({"alpha": 2.5}, "twist alpha"),
                    ({"lambda_": 0.0}, "lambda_")]:
        with pytest.raises(StructureError, match=msg):
            snelson_tower(**{"n": 2, **kw})
    with pytest.raises(InfeasibleError, match="no strictly feasible prestress"):
        snelson_tower(3, 3, alpha=np.pi / 6)
