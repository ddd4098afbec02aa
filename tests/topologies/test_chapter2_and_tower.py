"""Generators of Chapter 2 (cross, simple structure) and the stacked-prism tower."""

import numpy as np
import pytest

from tenseg import StructureError, nodal_forces
from tenseg.topologies import GENERATORS, build, planar_cross, prism_tower, simple_planar


def test_simple_structure_example_2_2():
    # Example 2.2 (line 806, ERRATA 4): n3 = alpha n1 + (1 - alpha) n2,
    # sigma2 = -sigma1/alpha, sigma3 = -sigma1/(1-alpha).
    for alpha in (0.1, 0.3, 0.5, 0.9):
        s = simple_planar(alpha=alpha, gamma=2.0)
        np.testing.assert_allclose(s.nodes[:, 2], [2 * alpha - 1, 0.0])
        sig = s.force_density
        np.testing.assert_allclose(sig[1:], [-sig[0] / alpha, -sig[0] / (1 - alpha)])
        np.testing.assert_allclose(nodal_forces(s), 0.0, atol=1e-14)


@pytest.mark.parametrize("p", [3, 4, 5, 8])
@pytest.mark.parametrize("n", [1, 2, 7])
def test_tower_counts_and_equilibrium(n, p):
    s = prism_tower(n=n, p=p, r=0.7, h=1.3)
    assert s.n_nodes == p * (n + 1)
    assert s.n_bars == p * n
    assert s.n_strings == p * n + p * (n + 1)
    assert s.class_k == (1 if n == 1 else 2)
    scale = np.abs(s.member_forces).max()
    # superposition of stage self-stresses (3.49): exact up to rounding
    assert np.abs(nodal_forces(s)).max() < 1e-13 * scale * s.n_members


def test_benchmark_tower_size():
    s = prism_tower(n=500)
    assert (s.n_nodes, s.n_members) == (1503, 4503)


def test_tower_bad_input():
    with pytest.raises(StructureError, match="n must be an integer >= 1"):
        prism_tower(n=0)
    with pytest.raises(StructureError, match="p must be an integer >= 3"):
        prism_tower(p=2)
    with pytest.raises(StructureError, match="positive and finite"):
        prism_tower(r=-1)
    with pytest.raises(StructureError, match="0 < alpha < 1"):
        simple_planar(alpha=1.0)
    with pytest.raises(StructureError, match="finite"):
        planar_cross(gamma=float("nan"))


def test_registry_builds_by_name():
    assert {"planar-cross", "simple-planar", "prism-tower"} <= set(GENERATORS)
    assert all(alias in GENERATORS for alias in ("cross", "simple", "tower"))
    s = build("tower", n=3, p=4, alpha_deg=45.0)
    assert s.n_bars == 12
    with pytest.raises(StructureError, match="no built-in structure 'nope'"):
        build("nope")
    with pytest.raises(StructureError, match="has no parameter --q"):
        build("tower", q=3)
