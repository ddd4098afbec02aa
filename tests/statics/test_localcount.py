"""The count of self-stress states by local null vectors (tenseg.statics.localcount, issue 21).

It decides where the sparse LU's count is not certified (plates beyond about ten rings);
on every structure where both decide, and against the dense SVD, it gives the same rank.
"""

from __future__ import annotations

import numpy as np
import pytest

from tenseg.statics.localcount import local_count
from tenseg.statics.selfstress import (
    LU_MIN_GAP,
    _sigma_max,
    normalized_equilibrium_matrix,
    rank_tolerance,
    self_stress,
)
from tenseg.topologies import GENERATORS, plate, prism_tower


def _local(s):
    r = s.resolved()
    A = normalized_equilibrium_matrix(r)
    smax = _sigma_max(A)
    return local_count(A, r.members, r.n_nodes, rank_tolerance(A.shape, smax), smax,
                       LU_MIN_GAP), A


@pytest.mark.parametrize("build", [lambda: plate(rings=3), lambda: plate(rings=5),
                                   lambda: plate(rings=4, topology="B"),
                                   lambda: prism_tower(n=20),
                                   lambda: prism_tower(n=4).with_supports([(0, "xyz")])])
def test_the_local_count_is_the_dense_one_and_its_vectors_are_states(build):
    s = build()
    out, A = _local(s)
    dense = self_stress(s, method="dense")
    assert out is not None and out["rank"] == dense.rank
    Z = out["basis"]
    assert Z.shape == (s.n_members, dense.n_self_stress)
    # each vector a state to rounding, local (a few dozen members), and independent
    assert np.abs(A @ Z).max() <= out["tol"]
    assert Z.getnnz(axis=0).max() <= 100
    assert np.linalg.matrix_rank(Z.toarray()) == dense.n_self_stress
    assert out["gap"] >= LU_MIN_GAP


def test_the_plate_beyond_the_lu_is_counted_locally():
    """Twelve rings (5,784 members, 397 prisms): the LU's pad is refused, the local count
    decides, with one state per prism as the book says (Sec. 3.8.3: each keeps its own
    equilibrium), and Maxwell-Calladine holds."""
    s = plate(rings=12)
    r = self_stress(s, bases=False)
    units = 1 + 3 * 12 * 11
    assert r.method == "local" and r.n_self_stress == units
    assert r.n_self_stress - r.n_mechanisms == s.n_members - r.n_free_dofs
    assert "decided by the local states" in r.notes[0]


@pytest.mark.parametrize("name", ["prism", "ball", "tbar", "dbar", "snelson-tower", "cross"])
def test_the_local_count_agrees_or_declines(name):
    """On other families it gives the dense rank, or None (a state not local to two
    hops), never another number."""
    s = GENERATORS[name]()
    out, _ = _local(s)
    if out is not None:
        assert out["rank"] == self_stress(s, method="dense").rank
