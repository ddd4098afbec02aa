"""Editing tools: merge coincident nodes, find nodes on strings, split strings.

The transforms (translate, rotate, mirror, merge, affine, dual) are tested in
tests/test_transforms.py; this module re-exports them.
"""

import numpy as np
import pytest

import tenseg.transforms
from support import same_up_to_node_order
from tenseg import STEEL, Structure, StructureError, nodal_forces
from tenseg.sections import CrossSection
from tenseg.supports import Roller
from tenseg.topologies import geometry
from tenseg.topologies.geometry import (
    find_nodes_on_strings,
    merge,
    merge_coincident_nodes,
    rotate,
    split_string_at_node,
    translate,
)
from tenseg.topologies.prism import regular_prism
from tenseg.topologies.tower import prism_tower


def residual(s):
    return np.abs(nodal_forces(s)).max() / np.abs(s.member_forces).max()


def test_transforms_are_re_exported():
    for name in ("merge", "mirror", "rotate", "rotation_matrix", "translate"):
        assert getattr(geometry, name) is getattr(tenseg.transforms, name)


def test_merge_coincident_nodes_builds_the_column():
    # stacking prisms and merging the shared rings gives the benchmark tower:
    # ring strings become one with the sum of the force densities (parallel members)
    p, n, a = 3, 4, np.pi / 6
    unit = regular_prism(p).with_stiffness(bars=100.0, strings=10.0)
    parts = [translate(rotate(unit, angle=k * a), (0.0, 0.0, float(k))) for k in range(n)]
    s = merge_coincident_nodes(merge(parts))
    tower = prism_tower(n, p)
    assert (s.n_nodes, s.n_bars, s.n_strings) == (tower.n_nodes, tower.n_bars, tower.n_strings)
    same_up_to_node_order(s, tower, tol=1e-9)
    assert residual(s) < 1e-13
    ring = 1 / (2 * np.sin(np.pi / p))
    np.testing.assert_allclose(np.sort(np.unique(s.gamma.round(12))), [ring, 1.0, 2 * ring])
    assert set(np.unique(s.stiffness[s.n_bars:])) == {10.0, 20.0}


def test_merge_coincident_nodes_details():
    a = Structure(np.array([[0.0, 1, 1 + 1e-12, 2], [0, 0, 0, 0]]), bars=[[0, 1]],
                  strings=[[2, 3]], supports=[(1, "x"), (2, "y"), Roller.plane(3, [1.0, 1.0])],
                  loads=np.ones((2, 4)), force_density=[-1.0, 2.0], stiffness=[5.0, 3.0],
                  materials=[STEEL, None], sections=[CrossSection(0.01), CrossSection(0.02)])
    s = merge_coincident_nodes(a)
    assert s.n_nodes == 3
    assert s.supports[:, 1].all()
    np.testing.assert_allclose(s.loads[:, 1], 2.0)
    np.testing.assert_array_equal(s.strings, [[1, 2]])
    assert s.materials == (STEEL, None)
    np.testing.assert_array_equal(s.sections.radius, [0.01, 0.02])
    assert [r.node for r in s.rollers] == [2]  # node 3 became node 2
    # parallel strings: force densities and stiffness add, rest length weighted; the
    # merged string obeys (2.6) with the sum of the parts' force densities
    b = Structure(np.array([[0.0, 1, 0, 1], [0, 0, 1e-13, 0]]), strings=[[0, 1], [3, 2]],
                  stiffness=[1.0, 3.0], rest_length=[0.5, 0.9])
    m = merge_coincident_nodes(b, tol=1e-9)
    assert m.n_strings == 1
    assert m.stiffness[0] == pytest.approx(4.0)
    assert m.rest_length[0] == pytest.approx((0.5 + 2.7) / 4)
    parts = b.member_properties.force_density
    assert m.member_properties.force_density[0] == pytest.approx(parts.sum(), rel=1e-12)
    c = b.replace(stiffness=None, rest_length=None, force_density=[1.0, 2.0])
    assert merge_coincident_nodes(c, tol=1e-9).force_density[0] == pytest.approx(3.0)
    with pytest.raises(StructureError, match="bar and a string"):
        merge_coincident_nodes(Structure(np.array([[0.0, 1, 0, 1], [0, 0, 0, 0]]),
                                         bars=[[0, 1]], strings=[[2, 3]]))
    with pytest.raises(StructureError, match="to itself"):
        merge_coincident_nodes(Structure(np.array([[0.0, 1e-3], [0, 0]]), bars=[[0, 1]]),
                               tol=0.1)
    with pytest.raises(StructureError, match="tol"):
        merge_coincident_nodes(a, tol=-1.0)


def test_split_string_keeps_tension_and_equilibrium():
    s = regular_prism(3).with_stiffness(bars=100.0, strings=10.0)
    # rest lengths that agree with (2.6): l0 = L (1 - sigma / kappa)
    s = s.with_rest_length(s.lengths * (1 - s.force_density / s.stiffness))
    s = s.replace(mass=np.ones(12), sections=CrossSection(0.01))
    # add a free node in the middle of vertical string sv0 (string 6)
    i, j = s.strings[6]
    mid = 0.25 * s.nodes[:, i] + 0.75 * s.nodes[:, j]
    t = Structure(np.column_stack([s.nodes, mid]), bars=s.bars, strings=s.strings,
                  force_density=s.force_density, stiffness=s.stiffness,
                  rest_length=s.rest_length, mass=s.mass, sections=s.sections,
                  bar_names=s.bar_names, string_names=s.string_names)
    out = split_string_at_node(t, 6, 6)
    assert out.n_strings == 10
    np.testing.assert_array_equal(out.strings[6], [i, 6])
    np.testing.assert_array_equal(out.strings[9], [6, j])
    L = s.string_lengths[6]
    np.testing.assert_allclose(out.member_forces[[9, 12]], s.member_forces[9], rtol=1e-13)
    np.testing.assert_allclose(out.force_density[[9, 12]], s.force_density[9] * L /
                               out.string_lengths[[6, 9]], rtol=1e-13)
    l0 = s.rest_length[9]
    np.testing.assert_allclose(out.rest_length[[9, 12]], [0.75 * l0, 0.25 * l0], rtol=1e-13)
    np.testing.assert_array_equal(out.sections.radius, 0.01)
    np.testing.assert_allclose(out.stiffness[[9, 12]], [10 / 0.75, 10 / 0.25])
    np.testing.assert_allclose(out.mass[[9, 12]], [0.75, 0.25])
    assert out.string_names[6] == "sv0/1" and out.string_names[9] == "sv0/2"
    assert residual(out) < 1e-13
    from tenseg import force_density_from_rest_length
    np.testing.assert_allclose(force_density_from_rest_length(out)[[9, 12]],
                               out.force_density[[9, 12]], rtol=1e-12)


def test_split_string_at_several_nodes():
    nodes = np.array([[0.0, 4.0, 3.0, 1.0], [0.0, 0.0, 0.0, 0.0]])
    s = Structure(nodes, strings=[[0, 1]], force_density=[2.0])
    out = split_string_at_node(s, [0, 0], [2, 3])
    np.testing.assert_array_equal(out.strings, [[0, 3], [3, 2], [2, 1]])
    np.testing.assert_allclose(out.member_forces, 8.0)
    assert (find_nodes_on_strings(s)[1] == [2, 3]).all()


def test_split_string_bad_input():
    s = Structure(np.array([[0.0, 2.0, 1.0, 1.0], [0.0, 0.0, 0.0, 0.5]]), strings=[[0, 1]])
    with pytest.raises(StructureError, match="node 3 does not lie on string 0"):
        split_string_at_node(s, 0, 3)
    with pytest.raises(StructureError, match="node 1 is an end of string 0"):
        split_string_at_node(s, 0, 1)
    with pytest.raises(StructureError, match="string 4 does not exist"):
        split_string_at_node(s, 4, 2)
    with pytest.raises(StructureError, match="node 9 does not exist"):
        split_string_at_node(s, 0, 9)
    with pytest.raises(StructureError, match="equal"):
        split_string_at_node(s, [0, 0], [2])
    out = split_string_at_node(s, 0, 3, tol=0.6)  # within a loose tolerance
    assert out.n_strings == 2
