"""Self-stress states and mechanisms (rank of the equilibrium matrix, Maxwell–Calladine)."""

from __future__ import annotations

import json

import numpy as np
import pytest

from tenseg import Structure, StructureError
from tenseg.statics.equilibrium import equilibrium_matrix
from tenseg.statics.selfstress import SelfStressResult, rank_tolerance, self_stress
from tenseg.topologies import planar_cross, prism_tower, simple_planar

# residuals of null vectors of an O(1) matrix: rounding of a few hundred terms
NULL = 1e-12


def _check(s: Structure, r: SelfStressResult) -> None:
    A = equilibrium_matrix(s)
    # Maxwell–Calladine from the explicit sets: the basis columns are checked below to
    # be null vectors (residuals) and counted by an independent rank (matrix_rank).
    s_explicit = np.linalg.matrix_rank(r.self_stress) if r.n_self_stress else 0
    k_explicit = np.linalg.matrix_rank(r.mechanisms) if r.n_mechanisms else 0
    assert s_explicit - k_explicit == s.n_members - len(s.free_dofs)
    assert (s_explicit, k_explicit) == (r.n_self_stress, r.n_mechanisms)
    assert r.self_stress.shape == (s.n_members, r.n_self_stress)
    assert r.mechanisms.shape == (len(s.free_dofs), r.n_mechanisms)
    if r.n_self_stress:
        np.testing.assert_allclose(np.linalg.norm(r.self_stress, axis=0), 1.0, rtol=1e-12)
        assert np.abs(A @ r.self_stress).max() < NULL * max(1.0, s.lengths.max())
        assert np.linalg.matrix_rank(r.self_stress) == r.n_self_stress
    if r.n_mechanisms:
        np.testing.assert_allclose(r.mechanisms.T @ r.mechanisms, np.eye(r.n_mechanisms),
                                   atol=1e-10)
        assert np.abs(A.T @ r.mechanisms).max() < NULL * max(1.0, s.lengths.max())


@pytest.mark.parametrize("method", ["dense", "sparse"])
@pytest.mark.parametrize(("s", "counts"), [
    (planar_cross(), (5, 1, 3, 3)),
    (simple_planar(0.3), (2, 1, 4, 3)),
    (prism_tower(n=1), (11, 1, 7, 6)),   # the minimal 3-bar prism: one self-stress, one mode
    (prism_tower(n=6, p=4), (70, 6, 14, 6)),  # one self-stress per stage
], ids=["cross", "simple", "prism", "tower6x4"])
def test_counts_dense_and_sparse(s, counts, method):
    r = self_stress(s, method=method)
    assert r.method == method
    assert (r.rank, r.n_self_stress, r.n_mechanisms, r.n_rigid_modes) == counts
    assert r.n_internal_mechanisms == counts[2] - counts[3]
    _check(s, r)
    assert r.largest_zero_singular_value <= r.tolerance < r.smallest_nonzero_singular_value


def test_dense_and_sparse_span_the_same_spaces():
    s = prism_tower(n=8)
    d = self_stress(s, method="dense")
    sp_ = self_stress(s, method="sparse")
    # projectors onto the null spaces agree
    for a, b in ((d.self_stress, sp_.self_stress), (d.mechanisms, sp_.mechanisms)):
        Qa, Qb = np.linalg.qr(a)[0], np.linalg.qr(b)[0]
        np.testing.assert_allclose(Qa @ Qa.T, Qb @ Qb.T, atol=1e-9)
    # a Ritz value bounds the true singular value from above; the block is not
    # iterated to convergence on the nonzero part, hence the loose tolerance
    assert sp_.smallest_nonzero_singular_value >= d.smallest_nonzero_singular_value * (1 - 1e-12)
    np.testing.assert_allclose(sp_.smallest_nonzero_singular_value,
                               d.smallest_nonzero_singular_value, rtol=1e-3)


def test_scale_invariance_of_the_decision():
    s = prism_tower(n=3)
    big = s.affine(1e6 * np.eye(3))
    small = s.affine(1e-6 * np.eye(3))
    base = self_stress(s)
    for t in (big, small):
        r = self_stress(t)
        assert (r.rank, r.n_self_stress) == (base.rank, base.n_self_stress)
        assert r.tolerance == pytest.approx(base.tolerance, rel=1e-9)


@pytest.mark.parametrize("method", ["dense", "sparse"])
def test_supports_remove_rigid_modes(method):
    s = planar_cross().with_supports([(0, "xy"), (2, "y")])
    r = self_stress(s, method=method)
    assert r.n_rigid_modes == 0
    assert (r.n_self_stress, r.n_mechanisms) == (1, 0)
    _check(s, r)
    t = prism_tower(n=5).with_supports([(0, "xyz"), (1, "xyz"), (2, "xyz")])
    r = self_stress(t, method=method)
    # 5 stages + the 3 bottom ring strings, whose ends are both fixed (zero columns)
    assert (r.n_self_stress, r.n_rigid_modes, r.n_internal_mechanisms) == (8, 0, 5)
    _check(t, r)


def test_rtol_changes_the_rank():
    s = prism_tower(n=20)
    r = self_stress(s, rtol=0.5)  # a huge tolerance: more "zero" singular values
    assert r.rank < self_stress(s).rank
    assert r.tolerance == pytest.approx(0.5 * r.sigma_max)
    assert rank_tolerance((10, 20), 2.0) == pytest.approx(20 * np.finfo(float).eps * 2.0)


def test_auto_switch_and_degenerate_cases(monkeypatch):
    assert self_stress(planar_cross()).method == "dense"
    import tenseg.statics.selfstress as mod

    monkeypatch.setattr(mod, "AUTO_SPARSE_SIZE", 100)
    assert self_stress(prism_tower(n=2)).method == "sparse"
    monkeypatch.undo()
    lone = Structure(np.eye(2))  # two nodes, no members
    r = self_stress(lone)
    assert (r.rank, r.n_self_stress, r.n_mechanisms) == (0, 0, 4)
    fixed = planar_cross().with_supports(np.ones((2, 4), dtype=bool))
    r = self_stress(fixed)
    assert (r.rank, r.n_self_stress, r.n_mechanisms) == (0, 6, 0)


def test_to_dict_is_json_and_plot(tmp_path):
    r = self_stress(prism_tower(n=2))
    d = r.to_dict()
    json.dumps(d)
    assert d["n_self_stress"] == 2 and len(d["self_stress"]) == r.n_members
    assert "self_stress" not in r.to_dict(bases=False)
    import matplotlib

    matplotlib.use("Agg")
    ax = r.plot()
    ax.figure.savefig(tmp_path / "sv.png")
    import matplotlib.pyplot as plt

    plt.close(ax.figure)


def test_bad_input():
    s = planar_cross()
    with pytest.raises(StructureError, match="method"):
        self_stress(s, method="svd")
    with pytest.raises(StructureError, match="rtol"):
        self_stress(s, rtol=2.0)
    with pytest.raises(StructureError, match="rtol"):
        self_stress(s, rtol="tiny")
    with pytest.raises(StructureError, match="Structure"):
        self_stress(s.nodes)
    with pytest.raises(StructureError, match="sigma_max"):
        rank_tolerance((3, 3), float("nan"))
    with pytest.raises(StructureError, match="rtol"):
        rank_tolerance((3, 3), 1.0, rtol=0.0)
