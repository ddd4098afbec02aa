"""Tests of tenseg.statics.stability_check: elastic basis, K_E, verdicts, sparse path, bad input."""

from __future__ import annotations

import json

import matplotlib
import numpy as np
import pytest

from plot_checks import check_displacement_plot
from tenseg import Structure, StructureError
from tenseg.statics.rigid import rigid_body_motions
from tenseg.statics.stability_check import (
    StabilityResult,
    elastic_basis,
    elastic_stiffness,
    stability,
)
from tenseg.statics.stiffness import stiffness_matrix
from tenseg.topologies import planar_cross, prism_tower, simple_planar

matplotlib.use("Agg")


def tower(n: int = 10, sign: float = 1.0) -> Structure:
    """The benchmark scaling: max |sigma| = 1, unit stiffness."""
    t = prism_tower(n=n)
    sigma = sign * t.force_density / np.abs(t.force_density).max()
    return t.with_force_density(sigma).with_stiffness(np.ones(t.n_members))


def test_elastic_basis_properties_3d_and_supports():
    for s in (tower(3), tower(3).with_supports([(0, "xyz"), (1, "z")])):
        BE = elastic_basis(s)
        BR = rigid_body_motions(s)
        n = len(s.free_dofs)
        assert BE.shape == (n, n - BR.shape[1])
        np.testing.assert_allclose(BE.T @ BE, np.eye(BE.shape[1]), atol=1e-12)
        np.testing.assert_allclose(BE.T @ BR, 0.0, atol=1e-12)
    full = tower(2).with_supports([(0, "xyz"), (1, "xyz"), (2, "xyz")])
    assert rigid_body_motions(full).shape[1] == 0
    np.testing.assert_allclose(elastic_basis(full), np.eye(len(full.free_dofs)))


def test_elastic_stiffness_eigenvalues_are_the_elastic_modes():
    s = tower(3)
    KE = elastic_stiffness(s)
    xi = np.linalg.eigvalsh(stiffness_matrix(s).toarray())
    # K has 6 zero rigid modes at equilibrium; the rest are the eigenvalues of K_E.
    np.testing.assert_allclose(np.linalg.eigvalsh(KE), xi[6:], atol=1e-12)


def test_tower_stable_only_through_prestress():
    """Each stage has one infinitesimal mechanism, stiffened by prestress."""
    s = tower(10)
    res = stability(s)
    assert isinstance(res, StabilityResult)
    assert res.verdict == "stable" and res.stable
    assert res.n_rigid_modes == 6
    assert res.method == "dense"
    assert 0 < res.smallest_elastic_eigenvalue < 1e-2 * res.scale
    assert len(res.lowest_elastic_eigenvalues) == 20
    # Without prestress the same geometry has 10 zero elastic modes.
    bare = stability(s, force_density=np.zeros(s.n_members))
    assert bare.verdict == "infinitesimal mechanism"
    assert bare.n_zero_modes == 10


@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_sparse_path_matches_dense(sign):
    s = tower(25, sign)
    dense = stability(s, k=10, method="dense")
    sparse = stability(s, k=10, method="sparse")
    assert sparse.method == "sparse"
    assert dense.verdict == sparse.verdict == ("stable" if sign > 0 else "unstable")
    # Both are accurate to rounding relative to ||K|| (about 12).
    np.testing.assert_allclose(sparse.lowest_elastic_eigenvalues,
                               dense.lowest_elastic_eigenvalues, atol=1e-11)
    BR = rigid_body_motions(s)
    np.testing.assert_allclose(BR.T @ sparse.vectors, 0.0, atol=1e-10)


def test_sparse_path_with_supports():
    s = tower(25).with_supports([(0, "xyz"), (1, "xyz"), (2, "z")])
    dense = stability(s, k=5, method="dense")
    sparse = stability(s, k=5, method="sparse")
    assert dense.n_rigid_modes == sparse.n_rigid_modes == 0
    np.testing.assert_allclose(sparse.lowest_elastic_eigenvalues,
                               dense.lowest_elastic_eigenvalues, atol=1e-11)


def test_out_of_equilibrium_falls_back_to_dense():
    """K B_R != 0 off equilibrium: the sparse Ritz pairs fail their check, dense K_E is used."""
    s = tower(25)
    rng = np.random.default_rng(0)
    sigma = s.force_density * (1 + 0.3 * rng.standard_normal(s.n_members))
    res = stability(s, k=5, force_density=sigma, method="sparse")
    ref = stability(s, k=5, force_density=sigma, method="dense")
    assert res.rigid_residual > 1e-6
    assert res.method == "dense"
    np.testing.assert_allclose(res.lowest_elastic_eigenvalues, ref.lowest_elastic_eigenvalues)


def test_rtol_widens_the_zero_band():
    s = simple_planar(0.3, 1e-6).with_stiffness(bars=5.0, strings=2.0)
    assert stability(s).verdict == "stable"
    loose = stability(s, rtol=1e-3)
    assert loose.verdict == "infinitesimal mechanism"
    assert loose.rounding_level == pytest.approx(1e-3 * loose.scale)
    assert loose.tolerance == pytest.approx(loose.error_bound + 1e-3 * loose.scale)
    assert stability(s).rtol is None


def test_k_is_capped_and_results_export():
    s = planar_cross(gamma=0.5).with_stiffness(bars=5.0, strings=2.0)
    res = stability(s, k=50)
    assert len(res.lowest_elastic_eigenvalues) == 5
    d = res.to_dict()
    json.dumps(d)
    assert d["verdict"] == "stable" and d["n_rigid_modes"] == 3
    assert np.asarray(d["mode"]).shape == (2, 4)
    assert res.mode_shape(4).shape == (2, 4)
    check_displacement_plot(res.plot(), s, res.mode_shape(0))
    t3 = stability(tower(2), k=3)
    check_displacement_plot(t3.plot(2), t3.structure, t3.mode_shape(2))
    with pytest.raises(StructureError, match="out of range"):
        res.mode_shape(7)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"k": 0}, "k = 0"),
        ({"k": True}, "k = True"),
        ({"method": "lobpcg"}, "method"),
        ({"rtol": -1.0}, "rtol"),
        ({"rtol": "tight"}, "rtol"),
        ({"stiffness": [1.0]}, "stiffness"),
    ],
)
def test_bad_arguments(kwargs, match):
    s = planar_cross(gamma=0.5).with_stiffness(bars=5.0, strings=2.0)
    with pytest.raises(StructureError, match=match):
        stability(s, **kwargs)


def test_bad_structures():
    with pytest.raises(StructureError, match="expected a tenseg Structure"):
        stability(np.eye(4))
    with pytest.raises(StructureError, match="expected a tenseg Structure"):
        elastic_basis(None)
    with pytest.raises(StructureError, match="stiffness"):
        stability(planar_cross(gamma=0.5))
    with pytest.raises(StructureError, match="stiffness"):
        elastic_stiffness(planar_cross(gamma=0.5))
    lone = Structure(np.array([[0.0, 1.0], [0.0, 0.0]]), bars=[[0, 1]], force_density=[-1.0],
                     stiffness=[1.0], supports=[(0, "xy"), (1, "xy")])
    with pytest.raises(StructureError, match="no elastic coordinates"):
        stability(lone)


def test_elastic_basis_refuses_huge_dense():
    with pytest.raises(StructureError, match="stability"):
        elastic_basis(prism_tower(n=700))


def _steel_tower(n: int):
    """Prism tower of steel (E = 2.06e11 Pa): bars r = 1 cm, strings r = 2 mm, kappa = E A / L.

    Force densities from the prestress LP (largest |sigma| = 1 N/m): a light
    pretension against stiff members, so the prestress-stabilised mechanisms
    are soft and the lowest elastic eigenvalue is about 6e-12 ||K||_inf.
    """
    from tenseg.statics.feasibility import prestress

    t = prism_tower(n=n)
    radius = np.where(t.is_bar, 0.01, 0.002)
    kappa = 2.06e11 * np.pi * radius**2 / t.lengths
    return t, prestress(t).force_density, kappa


def test_steel_tower_is_stable_against_the_rounding_level():
    """The 100-stage steel tower: xi_min / ||K|| ~ 6e-12 is far above eps, so "stable".

    The former fixed rtol = 1e-11 called it an infinitesimal mechanism.
    """
    t, sigma, kappa = _steel_tower(100)
    res = stability(t, k=6, force_density=sigma, stiffness=kappa)
    assert res.verdict == "stable"
    ratio = res.smallest_elastic_eigenvalue / res.scale
    assert 1e-12 < ratio < 1e-10
    assert res.tolerance == pytest.approx(res.error_bound + res.rounding_level)
    assert res.margin == pytest.approx(res.smallest_elastic_eigenvalue / res.tolerance)
    assert res.margin > 10
    assert res.to_dict()["margin"] == pytest.approx(res.margin)
    # the dense elastic spectrum agrees with the deflated sparse one
    ref = stability(t, k=6, force_density=sigma, stiffness=kappa, method="dense")
    np.testing.assert_allclose(res.lowest_elastic_eigenvalues, ref.lowest_elastic_eigenvalues,
                               rtol=1e-6, atol=100 * res.tolerance)
    # the old fixed threshold, still available as an override, says otherwise
    assert stability(t, k=6, force_density=sigma, stiffness=kappa,
                     rtol=1e-11).verdict == "infinitesimal mechanism"


@pytest.mark.slow
def test_tall_tower_stable_with_unit_stiffness():
    """2000 stages: the deflated shift-invert solve gives "stable" (lowest ~ 1e-12 ||K||)."""
    from tenseg.statics.feasibility import prestress

    t = prism_tower(n=2000)
    sigma = prestress(t).force_density * 0.1
    res = stability(t, k=3, force_density=sigma, stiffness=np.ones(t.n_members))
    assert res.method == "sparse" and res.verdict == "stable" and res.margin > 1
