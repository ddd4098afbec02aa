"""The prestress LP's solvers agree with the reference LP (issue 21).

The reference is the LP as it was before issue 21: HiGHS's dual simplex with its default
options on every size (``TUNED_MEMBERS`` set beyond any structure).  The tuned simplex
(no presolve, Devex pricing) and Clarabel's interior point method must give the same
status and verdict and the same margin (and, loaded, the same least peak p*) to 1e-9 on
every built-in structure, loaded and unloaded, feasible or not (the least peak p* of a
loaded case, the bound of the margin LP and not a reported verdict, to 1e-8).
"""

from __future__ import annotations

import re

import numpy as np
import pytest

from tenseg import StructureError
from tenseg.statics import feasibility, lp_solvers
from tenseg.statics.feasibility import prestress
from tenseg.topologies import GENERATORS, planar_cross, prism_tower
from tenseg.topologies.snelson import snelson_tower_geometry

MARGIN = 1e-9  # the margins agree to this (N/m, max |sigma| = 1, or relative to p*)


def _solve(s, how, monkeypatch, loads=None):
    """prestress(s) by the reference LP, the tuned simplex or the interior point method."""
    with monkeypatch.context() as mp:
        mp.setattr(feasibility, "_CLOSED_FORM_MEMBERS", -1)  # the LP for every structure
        if how == "reference":
            mp.setattr(lp_solvers, "TUNED_MEMBERS", 10**12)
            return prestress(s, loads=loads, lp_method="simplex")
        mp.setattr(lp_solvers, "TUNED_MEMBERS", -1)
        return prestress(s, loads=loads, lp_method="simplex" if how == "tuned" else "ipm")


def _same(ref, new):
    assert (new.status, new.feasible) == (ref.status, ref.feasible), new.message
    if np.isfinite(ref.margin):
        scale = ref.peak if ref.loaded else 1.0
        assert abs(new.margin - ref.margin) <= MARGIN * scale, (new.margin, ref.margin)
        assert abs(new.peak - ref.peak) <= 10 * MARGIN * scale  # p* of phase 1: the bound only
        assert new.residual <= 1e-8 * max(scale, 1.0)
        bound = 2 * new.peak if ref.loaded else 1.0  # peak_factor 2 times p*, else 1 N/m
        assert np.abs(new.force_density).max() <= bound * (1 + MARGIN)
    else:
        assert not np.isfinite(new.margin)


def _methods():
    out = ["tuned"]
    if lp_solvers.available("clarabel"):
        out.append("ipm")
    return out


@pytest.mark.parametrize("how", _methods())
@pytest.mark.parametrize("name", sorted(GENERATORS))
def test_every_generator_same_margin_unloaded_and_loaded(name, how, monkeypatch):
    s = GENERATORS[name]()
    _same(_solve(s, "reference", monkeypatch), _solve(s, how, monkeypatch))
    if s.loads is not None and np.any(s.loads):
        _same(_solve(s, "reference", monkeypatch, loads=s.loads),
              _solve(s, how, monkeypatch, loads=s.loads))


@pytest.mark.parametrize("how", _methods())
def test_infeasible_and_unstressable_same_diagnosis(how, monkeypatch):
    # one diagonal a bar, the other a string: the single state pushes that string
    pushed = planar_cross().replace(bars=[[0, 2]], strings=[[1, 3], [0, 1], [1, 2], [2, 3],
                                                            [3, 0]], force_density=None)
    ref, new = _solve(pushed, "reference", monkeypatch), _solve(pushed, how, monkeypatch)
    _same(ref, new)
    numbers = re.compile(r"-?[0-9.]+e-?[0-9]+|-?[0-9]+\.[0-9]+|\b0\b")  # the margin, ~0
    assert numbers.sub("#", new.message) == numbers.sub("#", ref.message)
    # loads no admissible force densities carry
    s = planar_cross()
    W = np.zeros((s.dim, s.n_nodes))
    W[0, 0] = 1.0
    _same(_solve(s, "reference", monkeypatch, loads=W), _solve(s, how, monkeypatch, loads=W))


@pytest.mark.parametrize("how", _methods())
@pytest.mark.parametrize("build", [lambda: prism_tower(n=600),
                                   lambda: snelson_tower_geometry(60, 3)])
def test_towers_same_margin(build, how, monkeypatch):
    """A class-2 tower past the size where the tuned options start (5,403 members) and a
    class-1 Snelson tower (whose HiGHS vertex is the least accurate, residual 1e-8)."""
    s = build()
    ref, new = _solve(s, "reference", monkeypatch), _solve(s, how, monkeypatch)
    _same(ref, new)
    assert new.solver == ("clarabel" if how == "ipm" else "highs-ds tuned")


def test_auto_picks_by_size_and_without_clarabel_the_simplex(monkeypatch):
    small = prestress(prism_tower(n=3))
    assert small.solver == "highs-ds"
    monkeypatch.setattr(lp_solvers, "IPM_MEMBERS", 0)
    monkeypatch.setattr(lp_solvers, "available", lambda module: False)
    s = prism_tower(n=3)
    r = prestress(s.with_nodes(s.nodes), lp_method="ipm")
    assert r.solver == "highs-ds" and r.feasible


def test_bad_lp_method():
    with pytest.raises(StructureError, match="lp_method must be one of 'auto', 'simplex'"):
        prestress(prism_tower(n=2), lp_method="interior")
