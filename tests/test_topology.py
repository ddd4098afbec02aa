"""The validated topology shared by copies, and the geometry cache (tenseg.topology)."""

import numpy as np
import pytest

from tenseg import Structure, StructureError, self_stress
from tenseg.structure import derived
from tenseg.topologies import planar_cross, prism_tower


def test_copies_share_the_topology_and_its_patterns():
    t = prism_tower(n=20)
    moved = t.with_nodes(t.nodes * 1.5)
    loaded = t.with_loads(np.ones_like(t.nodes))
    assert moved.topology is t.topology
    assert loaded.topology is t.topology
    assert t.with_stiffness(3.0).topology is t.topology
    # connectivity built once: the same sparse object
    assert moved.C is t.C
    np.testing.assert_allclose(moved.lengths, 1.5 * t.lengths, rtol=1e-15)


def test_geometry_cache_is_shared_by_member_copies_not_by_moved_ones():
    t = prism_tower(n=5)
    calls = []

    def factory():
        calls.append(1)
        return object()

    a = derived(t, "probe", factory)
    assert derived(t.with_force_density(t.force_density * 2), "probe", factory) is a
    assert derived(t.with_stiffness(5.0), "probe", factory) is a
    assert derived(t.with_loads(np.zeros_like(t.nodes)), "probe", factory) is a
    assert len(calls) == 1
    b = derived(t.with_nodes(t.nodes + 0.1), "probe", factory)
    assert b is not a
    c = derived(t.with_supports([(0, "xyz")]), "probe", factory)
    assert c is not a
    assert len(calls) == 3


def test_with_supports_keeps_members_and_recomputes_free_map():
    s = planar_cross()
    p = s.with_supports([(0, "xy"), (2, "y")])
    assert p.topology is not s.topology
    assert p.C is s.C  # members unchanged: connectivity shared
    np.testing.assert_array_equal(p.free_dofs, [2, 3, 4, 6, 7])
    np.testing.assert_array_equal(s.free_dofs, np.arange(8))


def test_with_nodes_checks_only_the_nodes():
    s = planar_cross()
    # the zero-length test runs at the first use of the copy's geometry
    bad = s.with_nodes(np.array([[1.0, 0, 1, 0], [0, 1, 0, -1]]))
    with pytest.raises(StructureError, match=r"bar 0 .* has zero length") as err:
        self_stress(bad)
    assert err.value.path == ("bars", 0)
    with pytest.raises(StructureError, match=r"bar 0 .* has zero length"):
        _ = bad.lengths
    with pytest.raises(StructureError, match="non-finite coordinate y") as err:
        s.with_nodes(np.array([[1.0, 0, -1, 0], [0, np.nan, 0, -1]]))
    assert err.value.path == ("nodes", 1)
    with pytest.raises(StructureError, match="expected \\(2, 4\\)"):
        s.with_nodes(np.zeros((2, 5)))


def test_duplicate_members_named_with_their_path():
    N = np.array([[0.0, 1, 0], [0, 0, 1]])
    with pytest.raises(StructureError, match="string 1 duplicates bar 0") as err:
        Structure(N, bars=[[0, 1]], strings=[[1, 2], [1, 0]])
    assert err.value.path == ("strings", 1)
    with pytest.raises(StructureError, match="string 1 duplicates string 0"):
        Structure(N, strings=[[1, 2], [2, 1]])


@pytest.mark.parametrize("scale", [1e-13, 1e13])
def test_scaled_cross_is_a_valid_structure(scale):
    s = planar_cross()
    t = s.with_nodes(s.nodes * scale)
    np.testing.assert_allclose(t.lengths, s.lengths * scale, rtol=1e-15)


def test_names_change_shares_connectivity():
    s = planar_cross()
    n = s.with_names(bars=["u0", "u1"])
    assert n.C is s.C
    assert n.member_label(1) == "bar 1 ('u1')"
    assert s.member_label(1) == "bar 1 ('b2')"


def test_replace_members_rebuilds_and_checks():
    s = planar_cross()
    with pytest.raises(StructureError, match="joins node 1 to itself"):
        s.replace(bars=[[0, 2], [1, 1]])
    t = s.replace(strings=[[0, 1], [1, 2]], force_density=None)
    assert t.n_strings == 2 and t.topology is not s.topology


def test_renamed_copy_keeps_the_geometry_cache():
    t = prism_tower(n=3)
    probe = derived(t, "probe", object)
    renamed = t.with_names(bars=[f"b{k}" for k in range(t.n_bars)])
    assert derived(renamed, "probe", object) is probe
    assert renamed.replace(bar_names=None).bar_names is None  # replace with None drops them
