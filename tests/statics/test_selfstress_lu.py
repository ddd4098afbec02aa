"""The sparse LU count of self_stress(bases=False), checked against a dense SVD.

The LU count is accepted only with its certificate (pivot gap >= LU_MIN_GAP and
null vectors whose residual is below the rank tolerance); these tests check the
counts it then reports against ``scipy.linalg.svdvals`` of the same normalised
matrix with the same tolerance, on every registered generator at its default
parameters and on prism towers, and that a geometry is factored once per
analysis (``tenseg.report.analyze``), and not again by the report page and the view
that draw it.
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
stability_mod = importlib.import_module("tenseg.statics.stability_check")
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


def _counters(monkeypatch) -> dict[str, list[dict[str, int]]]:
    """Counters of the builders of each derived quantity and of the stability test."""
    return {
        "matrix": [_count_calls(monkeypatch, eq_mod, "equilibrium_columns")],  # the builder
        "rigid": [_count_calls(monkeypatch, rigid_mod, "_rigid_motions")],
        "rank": [_count_calls(monkeypatch, ss_mod, name) for name in ("_lu", "_dense", "_sparse")],
        "stability": [_count_calls(monkeypatch, stability_mod, "_stability")],
    }


def _built(counters) -> dict[str, int]:
    return {what: sum(c["n"] for c in calls) for what, calls in counters.items()}


ONCE = {"matrix": 1, "rigid": 1, "rank": 1, "stability": 1}


def test_analyze_builds_each_derived_quantity_once(monkeypatch):
    """The equilibrium matrix, the rigid motions, the rank and the stability test are computed
    once per analysis, and the report page draws the report's results without computing any
    of them again."""
    pytest.importorskip("matplotlib")
    from tenseg.view.page import report_html

    counters = _counters(monkeypatch)
    t = prism_tower(n=50)
    report = analyze(t)
    counts = (report.self_stress_count, report.mechanism_count, report.rigid_mode_count)
    assert counts == (50, 56, 6)
    assert report.verdict == "stable"
    assert _built(counters) == ONCE
    # prestress uses the same normalised matrix object as self_stress
    assert prestress_mod.normalized_equilibrium_matrix(t) is \
        ss_mod.normalized_equilibrium_matrix(t)
    page = report_html(t, report)
    assert 'alt="lowest mode"' in page  # the lowest mode is drawn: the report's own
    assert _built(counters) == ONCE


def test_the_view_analyses_once(monkeypatch, tmp_path):
    """The page of tenseg view --modes and structure_figure(modes=k) analyse the structure
    once: its lowest modes are those of the analysis."""
    pytest.importorskip("plotly")
    from click.testing import CliRunner

    from tenseg.cli import main
    from tenseg.view import structure_figure

    counters = _counters(monkeypatch)
    out = tmp_path / "tower.html"
    # large enough for the prestress LP (a small structure's closed form takes the dense
    # self-stress basis: a second factorisation, of the statics)
    res = CliRunner().invoke(main, ["view", "prism-tower", "--n", "50", "--modes", "3",
                                    "-o", str(out)])
    assert res.exit_code == 0, res.output
    assert out.stat().st_size > 0
    assert _built(counters) == ONCE
    fig = structure_figure(prism_tower(n=40), modes=2)
    assert len({f.name.split("-")[0] for f in fig.frames}) == 2
    assert _built(counters) == {what: 2 for what in ONCE}


def test_public_matrices_are_copies():
    from tenseg.statics.rigid import rigid_body_motions

    t = prism_tower(n=3)
    BR = rigid_body_motions(t)
    BR[:] = 0.0  # a caller may write into its own copy ...
    assert np.abs(rigid_body_motions(t)).max() > 0.1  # ... without touching the cache
