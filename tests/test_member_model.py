"""The member model: cross-sections, materials and one elastic law (tenseg.elastic)."""

import math

import numpy as np
import pytest
import scipy.linalg as sla

from tenseg import STEEL, Structure, StructureError
from tenseg.members import lumped_node_masses, mass_matrix
from tenseg.sections import CrossSection, Sections
from tenseg.statics.modal import modes
from tenseg.statics.stiffness import stiffness_matrix
from tenseg.statics.vibration import natural_frequencies
from tenseg.topologies import planar_cross, prism_tower, regular_prism


def steel_prism():
    s = regular_prism(p=3)
    return s.with_materials(STEEL).with_sections(bars=CrossSection(0.01),
                                                 strings=CrossSection(0.002))


def test_sections_area_and_second_moment():
    c = CrossSection(0.02, 0.015)
    assert c.area == pytest.approx(math.pi * (0.02**2 - 0.015**2), rel=1e-15)
    assert c.second_moment == pytest.approx(math.pi / 4 * (0.02**4 - 0.015**4), rel=1e-15)
    assert CrossSection.from_area(c.area, inner_radius=0.015).radius == pytest.approx(0.02)
    s = Sections.from_area([1e-4, 2e-4], 2)
    np.testing.assert_allclose(s.area, [1e-4, 2e-4], rtol=1e-15)
    with pytest.raises(StructureError, match="inner radius"):
        CrossSection(0.01, 0.02)
    with pytest.raises(StructureError, match="positive"):
        CrossSection(0.0)


def test_steel_members_have_EA_over_l0_and_rho_A_l():
    # Acceptance: stiffness E A / l0 and mass rho A l per member.
    s = steel_prism().with_force_density(None)
    p = s.member_properties
    A = np.where(s.is_bar, math.pi * 0.01**2, math.pi * 0.002**2)
    # no rest length and no prestress given: unstressed at the current length
    np.testing.assert_allclose(p.stiffness, STEEL.youngs_modulus * A / s.lengths, rtol=1e-15)
    np.testing.assert_allclose(p.mass, STEEL.density * A * s.lengths, rtol=1e-15)
    assert p.sources["stiffness"].startswith("E A / l")
    assert p.sources["mass"] == "rho A l"
    l0 = 0.99 * s.lengths
    q = s.with_force_density(None).with_rest_length(l0).member_properties
    np.testing.assert_allclose(q.stiffness, STEEL.youngs_modulus * A / l0, rtol=1e-15)
    # (2.6) then gives the force densities of the stretched members
    np.testing.assert_allclose(q.force_density, q.stiffness * (1 - l0 / s.lengths), rtol=1e-14)


def test_prescribed_force_density_gives_consistent_rest_length():
    # sigma given with a material: kappa = E A / l + sigma, so that E A / l0 = kappa holds
    s = steel_prism()
    sigma = s.force_density * 1e3  # the prism's self-stress, scaled
    p = s.with_force_density(sigma).member_properties
    EA = STEEL.youngs_modulus * s.sections.area
    np.testing.assert_allclose(p.stiffness * p.rest_length, EA, rtol=1e-13)
    np.testing.assert_allclose(p.stiffness * (1 - p.rest_length / s.lengths), sigma,
                               rtol=1e-9, atol=1e-9 * np.abs(sigma).max())


def test_contradictory_sigma_kappa_l0_is_an_error_naming_the_member():
    # The review's case: a cross given l0 = 10 with its sigma and kappa.
    s = planar_cross(gamma=0.5).with_stiffness(bars=5.0, strings=2.0)
    with pytest.raises(StructureError, match=r"bar 0 .*disagrees with the elastic law") as err:
        s.with_rest_length(10.0)
    assert err.value.path == ("members", 0)
    # consistent data are accepted, and follow the law when the nodes move
    l0 = s.lengths * (1 - s.force_density / s.stiffness)
    t = s.with_rest_length(l0)
    moved = t.with_nodes(t.nodes * 1.01)
    np.testing.assert_allclose(moved.force_density,
                               moved.stiffness * (1 - l0 / moved.lengths), rtol=1e-14)


def test_kappa_from_sigma_and_l0():
    s = planar_cross(gamma=0.5)
    l0 = s.lengths * np.where(s.is_bar, 1.1, 0.8)
    p = s.with_rest_length(l0).member_properties
    np.testing.assert_allclose(p.force_density, s.force_density, rtol=1e-14)
    np.testing.assert_allclose(p.stiffness, s.force_density * s.lengths / (s.lengths - l0))


def test_statics_use_the_law():
    # stiffness matrix from E A / l0 without any stiffness given
    s = steel_prism()
    K = stiffness_matrix(s)
    K_ref = stiffness_matrix(s, stiffness=s.member_properties.stiffness)
    assert abs(K - K_ref).max() == 0.0


def test_mass_matrices_sum_to_total_mass():
    s = steel_prism()
    total = s.total_mass
    assert total == pytest.approx(float(s.member_properties.mass.sum()), rel=1e-15)
    e = np.zeros((3, s.n_nodes))
    for kind in ("lumped", "consistent"):
        M = mass_matrix(s, kind, keep_supports=True)
        assert abs(M - M.T).max() == 0.0
        for c in range(3):  # a unit translation along each axis carries the whole mass
            e[:] = 0.0
            e[c] = 1.0
            v = e.T.ravel()
            assert v @ (M @ v) == pytest.approx(total, rel=1e-13)
        assert np.linalg.eigvalsh(M.toarray()).min() > 0
    np.testing.assert_allclose(lumped_node_masses(s).sum(), total, rtol=1e-14)


def test_natural_frequencies_match_dense_generalized_eigenproblem():
    t = prism_tower(n=40)
    A = np.where(t.is_bar, math.pi * 0.01**2, math.pi * 0.002**2)
    s = t.with_materials(STEEL).with_sections(Sections(np.sqrt(A / math.pi), 0.0))
    s = s.with_force_density(t.force_density * 1e3).with_supports(
        [(i, "xyz") for i in range(3)])
    for kind in ("lumped", "consistent"):
        K = stiffness_matrix(s).toarray()
        M = mass_matrix(s, kind).toarray()
        ref = sla.eigh(K, M, eigvals_only=True)
        sparse = natural_frequencies(s, mass=kind, k=8, method="sparse")
        dense = natural_frequencies(s, mass=kind, k=8, method="dense")
        # steel members: omega^2 spans ~1e10, so the lowest carry a rounding error of
        # about eps * omega^2_max / omega^2_min ~ 1e-6 relative in any solver
        np.testing.assert_allclose(sparse.eigenvalues, ref[:8], rtol=1e-6)
        np.testing.assert_allclose(dense.eigenvalues, ref[:8], rtol=1e-6)
        np.testing.assert_allclose(dense.frequencies, np.sqrt(ref[:8]) / (2 * np.pi),
                                   rtol=1e-6)
        # M-orthonormal modal vectors
        H = sparse.vectors
        np.testing.assert_allclose(H.T @ M @ H, np.eye(8), atol=1e-8)


def test_free_structure_has_rigid_zero_frequencies():
    s = steel_prism().with_force_density(regular_prism(p=3).force_density * 100)
    r = natural_frequencies(s, mass="consistent")
    # six rigid motions, below the rounding level, are exactly 0; the elastic ones are not
    np.testing.assert_array_equal(r.frequencies[:6], 0.0)
    assert r.frequencies[6] > 0


def test_node_without_mass_is_named():
    N = np.array([[0.0, 1.0, 2.0], [0.0, 0.0, 0.0]])
    s = Structure(N, strings=[[0, 1], [1, 2]], mass=[1.0, 0.0], stiffness=1.0,
                  force_density=0.0, supports=[(0, "xy")])
    with pytest.raises(StructureError, match="node 2 has no mass"):
        natural_frequencies(s)


def test_modes_with_mass_gives_natural_frequencies():
    # modes(s, mass=...) is the natural-frequency problem K h = omega^2 M h
    t = prism_tower(n=5)
    s = (t.with_materials(STEEL).with_sections(bars=CrossSection(0.01), strings=0.002)
         .with_force_density(t.force_density * 100).with_supports([(i, "xyz") for i in range(3)]))
    r = modes(s, mass="consistent", k=5)
    K = stiffness_matrix(s).toarray()
    M = mass_matrix(s, "consistent").toarray()
    np.testing.assert_allclose(r.eigenvalues, sla.eigh(K, M, eigvals_only=True)[:5], rtol=1e-6)
    np.testing.assert_allclose(r.frequencies, np.sqrt(r.eigenvalues) / (2 * np.pi), rtol=1e-12)
    assert r.mass == "consistent"
    assert r.to_dict()["frequencies"] == pytest.approx(list(r.frequencies))
    with pytest.raises(StructureError, match="need a Structure"):
        modes(K, mass="lumped")
