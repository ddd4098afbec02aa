"""A sparse factorisation that fails (SuperLU out of memory) is reported as a SolverError."""

import pytest
import scipy.sparse.linalg as spla

from tenseg.errors import SolverError
from tenseg.statics.selfstress import self_stress
from tenseg.statics.stability_check import stability
from tenseg.topologies import prism_tower


def _out_of_memory(*args, **kwargs):
    # what SuperLU raises when gstrf cannot allocate
    raise SystemError("gstrf was called with invalid arguments")


def test_sparse_self_stress_reports_a_failed_factorisation(monkeypatch):
    monkeypatch.setattr(spla, "splu", _out_of_memory)
    with pytest.raises(SolverError, match=r"sparse factorisation .* failed"):
        self_stress(prism_tower(n=20), method="sparse")


def test_sparse_stability_reports_a_failed_factorisation(monkeypatch):
    tower = prism_tower(n=60).with_stiffness(1.0)
    monkeypatch.setattr(spla, "splu", _out_of_memory)
    with pytest.raises(SolverError, match="ran out of memory"):
        stability(tower, method="sparse")
