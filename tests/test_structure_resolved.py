"""The resolved data of a structure (tenseg.resolved): built once, the elastic law applied."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from tenseg import STEEL, Structure, StructureError
from tenseg.resolved import ResolvedStructure
from tenseg.supports import Roller
from tenseg.topologies import planar_cross, prism_tower


def test_it_holds_the_arrays_of_the_structure():
    s = prism_tower(n=2).with_supports([(0, "xyz"), (1, "z")])
    r = s.resolved()
    assert (r.dim, r.n_nodes, r.n_bars, r.n_strings, r.n_members) == \
        (s.dim, s.n_nodes, s.n_bars, s.n_strings, s.n_members)
    assert r.C.shape == (s.n_members, s.n_nodes)
    assert (r.C != s.C).nnz == 0
    np.testing.assert_array_equal(r.C @ np.ones(s.n_nodes), 0.0)  # C 1 = 0
    np.testing.assert_array_equal(r.M, s.nodes @ s.C.T.toarray())  # M = N C^T (2.3)
    np.testing.assert_array_equal(r.lengths, np.linalg.norm(r.M, axis=0))
    np.testing.assert_array_equal(r.is_bar[: s.n_bars], True)
    assert r.n_free == s.n_free == 3 * s.n_nodes - 4
    np.testing.assert_array_equal(r.free_dofs, s.free_dofs)
    np.testing.assert_array_equal(r.supports, s.supports)
    assert not r.has_rollers
    np.testing.assert_array_equal(r.force_density, s.force_density)
    assert r.loads is None
    assert r.member_label(s.n_bars) == s.member_label(s.n_bars)


def test_member_data_follow_the_elastic_law():
    s = planar_cross().with_materials(STEEL).with_sections(bars=0.01, strings=0.001)
    r = s.resolved()
    props = s.member_properties
    assert r.properties is props
    for name in ("force_density", "stiffness", "rest_length", "mass"):
        np.testing.assert_array_equal(getattr(r, name), getattr(props, name))
    area = np.pi * np.where(r.is_bar, 0.01, 0.001) ** 2
    np.testing.assert_allclose(r.mass, STEEL.density * area * r.lengths, rtol=1e-15)
    # kappa = E A / l + sigma (E A / l0 with l0 from (2.6)), and (2.7) gives l0 back
    np.testing.assert_allclose(r.rest_length, r.lengths * (1 - r.force_density / r.stiffness),
                               rtol=1e-15)
    # without member data: nan where the law cannot know
    bare = Structure(s.nodes, bars=s.bars, strings=s.strings).resolved()
    assert np.isnan(bare.force_density).all() and np.isnan(bare.mass).all()


def test_built_once_per_structure_and_not_reused_by_copies_that_change_member_data():
    s = planar_cross()
    r = s.resolved()
    assert s.resolved() is r
    assert ResolvedStructure.of(s) is r and ResolvedStructure.of(r) is r
    doubled = s.with_force_density(2 * s.force_density)
    assert doubled.resolved() is not r
    np.testing.assert_array_equal(doubled.resolved().force_density, 2 * s.force_density)
    # the geometry cache is shared by copies that keep nodes, members and supports ...
    assert doubled.resolved().cache is r.cache
    assert s.with_stiffness(5.0).resolved().cache is r.cache
    # ... and not by the others
    assert s.with_nodes(2 * s.nodes).resolved().cache is not r.cache
    assert s.with_supports([(0, "xy")]).resolved().cache is not r.cache
    loaded = s.with_loads(np.ones_like(s.nodes))
    np.testing.assert_array_equal(loaded.resolved().loads, 1.0)
    assert r.loads is None


def test_it_is_frozen_and_refuses_what_is_not_a_structure():
    r = planar_cross().resolved()
    with pytest.raises(dataclasses.FrozenInstanceError):
        r.lengths = np.ones(6)  # type: ignore[misc]
    with pytest.raises(StructureError, match="expected a tenseg Structure"):
        ResolvedStructure.of(np.eye(2))


def test_rollers_have_no_axis_free_coordinates():
    s = planar_cross().with_supports([(0, "xy"), Roller(1, [1.0, 1.0])])
    r = s.resolved()
    assert r.has_rollers and r.n_free == s.n_free
    with pytest.raises(StructureError, match="oblique"):
        _ = r.free_dofs
    assert r.topology.restrict(s.nodes).shape == (s.n_free,)
