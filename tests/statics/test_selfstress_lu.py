"""The sparse LU count of self_stress(bases=False), checked against a dense SVD.

The LU count is accepted only with its certificate (pivot gap >= LU_MIN_GAP and
null vectors whose residual is below the rank tolerance); these tests check the
counts it then reports against ``scipy.linalg.svdvals`` of the same normalised
matrix with the same tolerance, on every registered generator at its default
parameters and on prism towers, and that a geometry is factored once per
analysis (``tenseg.report.analyze``).
"""

from __future__ import annotations

import importlib

import numpy as np
import pytest
import scipy.linalg as sla

from tenseg.report import analyze
from tenseg.statics.equilibrium import equilibrium_matrix
from tenseg.statics.selfstress import LU_MIN_GAP, rank_tolerance, self_stress
from tenseg.topologies import GENERATORS, build, prism_tower

# the modules (the package re-exports functions of the same names)
prestress_mod = importlib.import_module("tenseg.statics.feasibility")
rigid_mod = importlib.import_module("tenseg.statics.rigid")
ss_mod = importlib.import_module("tenseg.statics.selfstress")
eq_mod = importlib.import_module("tenseg.statics.equilibrium")


def _svd_counts(structure) -> tuple[int, int, int]:
    """(rank, s, k) from all singular values of the dense normalised matrix."""
    A = equilibrium_matrix(structure, normalized=True)
    rows, cols = A.shape
    sv = sla.svdvals(A.toarray()) if min(rows, cols) else np.zeros(0)
    tol = rank_tolerance((rows, cols), float(sv[0]) if sv.size else 0.0)
    rank = int(np.count_nonzero(sv > tol))
    return rank, cols - rank, rows - rank


@pytest.mark.parametrize("name", sorted(GENERATORS))
def test_lu_count_matches_dense_svd_on_every_generator(name):
    s = build(name)
    r = self_stress(s, bases=False)
    assert r.self_stress is None and r.mechanisms is None
    assert (r.rank, r.n_self_stress, r.n_mechanisms) == _svd_counts(s)
    if r.method == "lu":
        # the certificate the result reports
        assert r.gap >= LU_MIN_GAP
        assert not r.largest_zero_singular_value > r.tolerance  # nan: nothing is zero


@pytest.mark.parametrize(("n", "p"), [(1, 3), (7, 3), (20, 4), (60, 3), (30, 5)])
def test_lu_count_matches_dense_svd_on_towers(n, p):
    t = prism_tower(n=n, p=p)
    r = self_stress(t, bases=False)
    assert r.method == "lu"
    assert (r.rank, r.n_self_stress, r.n_mechanisms) == _svd_counts(t)
    assert r.n_self_stress == n and r.n_rigid_modes == 6  # one self-stress per stage


def test_lu_and_dense_agree_under_supports_and_scaling():
    t = prism_tower(n=5).with_supports({0: "xyz", 1: "xyz", 2: "z"}) \
        if hasattr(prism_tower(n=5), "with_supports") else prism_tower(n=5)
    for s in (t, t.affine(1e5 * np.eye(3)), t.affine(1e-5 * np.eye(3))):
        lu = self_stress(s, method="lu", bases=False)
        dense = self_stress(s, method="dense")
        assert (lu.rank, lu.n_self_stress, lu.n_mechanisms, lu.n_rigid_modes) == \
            (dense.rank, dense.n_self_stress, dense.n_mechanisms, dense.n_rigid_modes)


def test_lu_method_refuses_bases():
    from tenseg import StructureError

    with pytest.raises(StructureError, match="bases=False"):
        self_stress(prism_tower(n=2), method="lu")


def test_uncertified_lu_falls_back_and_says_so(monkeypatch):
    monkeypatch.setattr(ss_mod, "LU_MIN_GAP", np.inf)
    t = prism_tower(n=4, p=4)  # a geometry not cached by the other tests
    r = self_stress(t, bases=False)
    assert r.method == "dense"
    assert any("not certified" in n for n in r.notes)
    assert (r.rank, r.n_self_stress, r.n_mechanisms) == _svd_counts(t)


def _count_calls(monkeypatch, module, name):
    calls = {"n": 0}
    original = getattr(module, name)

    def counted(*args, **kwargs):
        calls["n"] += 1
        return original(*args, **kwargs)

    monkeypatch.setattr(module, name, counted)
    return calls


def test_analyze_builds_each_derived_quantity_once(monkeypatch):
    """The equilibrium matrix, the rigid motions and the rank are computed once per analysis."""
    matrix = _count_calls(monkeypatch, eq_mod, "equilibrium_columns")  # the builder
    rigid = _count_calls(monkeypatch, rigid_mod, "_rigid_motions")
    lu = _count_calls(monkeypatch, ss_mod, "_lu")
    dense = _count_calls(monkeypatch, ss_mod, "_dense")
    sparse = _count_calls(monkeypatch, ss_mod, "_sparse")
    t = prism_tower(n=50)
    report = analyze(t)
    counts = (report.self_stress_count, report.mechanism_count, report.rigid_mode_count)
    assert counts == (50, 56, 6)
    assert report.verdict == "stable"
    assert matrix["n"] == 1
    assert rigid["n"] == 1
    assert lu["n"] + dense["n"] + sparse["n"] == 1
    # prestress uses the same normalised matrix object as self_stress
    assert prestress_mod.normalized_equilibrium_matrix(t) is \
        ss_mod.normalized_equilibrium_matrix(t)


def test_public_matrices_are_copies():
    from tenseg.statics.rigid import rigid_body_motions

    t = prism_tower(n=3)
    BR = rigid_body_motions(t)
    BR[:] = 0.0  # a caller may write into its own copy ...
    assert np.abs(rigid_body_motions(t)).max() > 0.1  # ... without touching the cache
