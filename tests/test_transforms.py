"""Transforms (tenseg.transforms): affine maps, duals, rigid motions, mirrors, merges.

Sec. 2.4.1 (affine maps keep equilibrium with the same force densities) and
Sec. 2.4.2 (the dual is in equilibrium with -Sigma), checked on generated
structures and on random maps; every field of Structure is carried.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from support import same_up_to_node_order
from tenseg import STEEL, Structure, StructureError, nodal_forces
from tenseg.sections import CrossSection, Sections
from tenseg.statics.equilibrium import equilibrium_residual
from tenseg.supports import Roller
from tenseg.topologies import planar_cross, prism_tower, regular_prism, simple_planar
from tenseg.transforms import (
    affine,
    dual,
    field_layout,
    merge,
    mirror,
    rotate,
    rotation_matrix,
    translate,
)

#: Rounding only: a handful of O(1) terms cancel per node.
EXACT = 1e-12

BASES = {
    "cross": planar_cross(),
    "simple": simple_planar(0.35),
    "prism": regular_prism(4, rt=0.6),
    "tower": prism_tower(n=3, p=4),
}


def residual(s, sigma=None):
    """Largest unbalanced nodal force relative to the largest member force."""
    sigma = s.force_density if sigma is None else sigma
    return np.abs(nodal_forces(s, sigma)).max() / np.abs(sigma * s.lengths).max()


# ------------------------------------------------------------- affine maps
def test_affine_example_2_3():
    # Example 2.3 (book line 871) with ERRATA 5: the printed N~ needs t = (1, 1).
    s = planar_cross()
    t = affine(s, [[1, 1], [0, 1]], [1, 1])
    np.testing.assert_allclose(t.nodes, [[2, 2, 0, 0], [1, 2, 1, 0]])
    np.testing.assert_array_equal(t.force_density, s.force_density)
    assert residual(t) < EXACT
    with pytest.raises(StructureError, match="singular"):
        affine(s, [[1, 1], [1, 1]])
    with pytest.raises(StructureError, match="shape"):
        affine(s, np.eye(3))
    with pytest.raises(StructureError, match="non-finite"):
        affine(s, [[1, np.nan], [0, 1]])
    with pytest.raises(StructureError, match="t must be"):
        affine(s, None, [1, 2, 3])
    with pytest.raises(StructureError, match="Structure"):
        affine("s")


def test_affine_loads_kept_only_by_orthogonal_maps():
    s = planar_cross().with_loads(np.ones((2, 4)))
    R = rotation_matrix(0.4)
    np.testing.assert_allclose(affine(s, R).loads, R @ s.loads, rtol=EXACT)
    assert affine(s, [[2.0, 0.0], [0.0, 1.0]]).loads is None


def test_translate_rotate_keep_equilibrium():
    s = regular_prism(4, rt=0.6)
    t = translate(s, (1.0, -2.0, 3.0))
    np.testing.assert_allclose(t.nodes, s.nodes + np.array([[1.0], [-2.0], [3.0]]))
    R = rotation_matrix(0.7, (1.0, 2.0, -0.5))
    np.testing.assert_allclose(R.T @ R, np.eye(3), atol=1e-15)
    assert np.linalg.det(R) == pytest.approx(1.0, rel=1e-15)
    for moved in (t, rotate(s, R), rotate(s, angle=1.1, axis=(0, 1, 1), center=(1, 1, 1))):
        assert residual(moved) < 1e-13
        np.testing.assert_allclose(moved.lengths, s.lengths, rtol=1e-13)
    np.testing.assert_allclose(rotate(s, angle=np.pi / 2).nodes[:, 0], [0.0, 1.0, 0.0],
                               atol=1e-15)
    # n -> R (n - c) + c
    c = np.array([[1.0], [2.0], [3.0]])
    moved = rotate(s, angle=0.3, axis=(1, 1, 0), center=c.ravel())
    R = rotation_matrix(0.3, (1, 1, 0))
    np.testing.assert_allclose(moved.nodes, R @ (s.nodes - c) + c, atol=1e-14)


def test_planar_rotation():
    s = planar_cross()
    r = rotate(s, angle=np.pi / 2)
    np.testing.assert_allclose(r.nodes, np.array([[0.0, -1.0], [1.0, 0.0]]) @ s.nodes,
                               atol=1e-15)
    with pytest.raises(StructureError, match="do not give axis"):
        rotate(s, angle=0.1, axis=(0, 0, 1))


@pytest.mark.parametrize("p", [3, 4, 7])
def test_mirror_flips_handedness(p):
    # a mirrored right-handed prism is a left-handed one (up to node order)
    right = regular_prism(p, rt=0.8, h=1.2)
    left = regular_prism(p, rt=0.8, h=1.2, handedness="left")
    same_up_to_node_order(mirror(right, (0, 1, 0)), left)
    # another mirror plane: equal up to a rotation about the axis (x-mirror = y-mirror + pi)
    same_up_to_node_order(rotate(mirror(right, (1, 0, 0)), angle=np.pi), left)
    assert residual(mirror(right, (1, 2, 3), point=(0, 0, 5))) < 1e-13
    with pytest.raises(AssertionError):
        same_up_to_node_order(right, left)


def test_bad_transform_input():
    s = regular_prism(3)
    with pytest.raises(StructureError, match="exactly one"):
        rotate(s)
    with pytest.raises(StructureError, match="not a rotation"):
        rotate(s, np.diag([1.0, 1.0, -1.0]))
    with pytest.raises(StructureError, match="finite 3 x 3"):
        rotate(s, np.eye(2))
    with pytest.raises(StructureError, match="zero vector"):
        mirror(s, (0, 0, 0))
    with pytest.raises(StructureError, match="zero vector"):
        rotation_matrix(0.1, (0, 0, 0))
    with pytest.raises(StructureError, match="finite"):
        rotation_matrix(np.inf)
    with pytest.raises(StructureError, match="t must be"):
        translate(s, (1.0, 2.0))
    roller = s.with_supports([(0, "z")])
    with pytest.raises(StructureError, match="node 0 is fixed in only some coordinates"):
        rotate(roller, angle=0.3, axis=(1, 0, 0))
    assert rotate(roller, angle=0.3).supports[2, 0]  # about z keeps a z-roller
    with pytest.raises(StructureError, match="node 0 is fixed in only some coordinates"):
        mirror(roller, (1, 0, 1))
    with pytest.raises(StructureError, match="Structure"):
        translate("s", (0, 0, 0))


def test_oblique_rollers_turn_with_the_map():
    # a roller's fixed direction f (f . u = 0) maps to T^-T f: still normal to the moved plane
    s = regular_prism(3).with_supports([Roller.plane(0, [1.0, 1.0, 0.0]), (1, "xyz")])
    T = np.array([[2.0, 0.5, 0.0], [0.0, 1.0, 0.3], [0.1, 0.0, 1.5]])
    out = affine(s, T)
    (r,) = out.rollers
    assert r.node == 0
    tangent = np.array([1.0, -1.0, 0.0])  # in the old plane
    assert abs(r.fixed @ (T @ tangent)).max() < EXACT
    np.testing.assert_array_equal(out.supports[:, 1], True)
    R = rotation_matrix(0.8, (0, 1, 1))
    (r,) = rotate(s, R).rollers
    np.testing.assert_allclose(r.fixed[0], R @ s.rollers[0].fixed[0], atol=EXACT)


# -------------------------------------------------------------------- dual
def test_dual_swaps_and_flips():
    # Sec. 2.4.2: bars become strings, Sigma changes sign.
    s = simple_planar(alpha=0.3).with_stiffness(bars=5.0, strings=2.0)
    d = dual(s)
    assert (d.n_bars, d.n_strings) == (2, 1)
    np.testing.assert_array_equal(d.bars, s.strings)
    np.testing.assert_allclose(d.force_density, -np.r_[s.force_density[1:], s.force_density[:1]])
    np.testing.assert_array_equal(d.stiffness, [2, 2, 5])
    assert d.bar_names == s.string_names
    dd = dual(d)
    np.testing.assert_allclose(dd.force_density, s.force_density)
    np.testing.assert_array_equal(dd.bars, s.bars)
    assert residual(d) < EXACT
    with pytest.raises(StructureError, match="Structure"):
        dual(None)


def test_dual_carries_every_member_field():
    s = regular_prism(3)
    m = s.n_members
    s = s.replace(mass=np.arange(1.0, m + 1), materials=(STEEL,) * 3 + (None,) * 9,
                  sections=Sections(np.linspace(0.01, 0.02, m), np.zeros(m)),
                  loads=np.ones((3, 6)), supports=[Roller.plane(2, [0, 0, 1.0])])
    d = dual(s)
    order = np.r_[3:12, 0:3]
    np.testing.assert_array_equal(d.mass, s.mass[order])
    assert d.materials == tuple(s.materials[i] for i in order)
    np.testing.assert_array_equal(d.sections.radius, s.sections.radius[order])
    np.testing.assert_array_equal(d.loads, -s.loads)
    assert d.rollers[0].node == 2
    assert d.string_names == s.bar_names and d.node_names == s.node_names


def test_dual_of_an_elastic_structure_drops_the_rest_lengths():
    # with stiffness and rest length given, -Sigma would contradict (2.6)
    s = regular_prism(3).with_stiffness(bars=100.0, strings=50.0)
    s = s.with_rest_length(s.lengths * (1 - s.force_density / s.stiffness))
    d = dual(s)
    assert d.rest_length is None
    np.testing.assert_array_equal(d.force_density[9:], -s.force_density[:3])
    mp = d.member_properties
    np.testing.assert_allclose(mp.force_density, d.force_density, rtol=EXACT)


# ------------------------------------------------------------------- merge
def test_merge_500_prisms():
    # linear merge; 500 prisms give 3000 nodes, 1500 bars, 4500 strings
    unit = regular_prism(3)
    parts = [translate(unit, (3.0 * k, 0.0, 0.0)) for k in range(500)]
    s = merge(parts)
    assert (s.n_nodes, s.n_bars, s.n_strings) == (3000, 1500, 4500)
    np.testing.assert_array_equal(s.bars[3:6], unit.bars + 6)
    np.testing.assert_allclose(s.force_density[:1500], -1.0)
    assert residual(s) < 1e-13
    assert s.bar_names[3] == "b0"


def test_merge_fields_and_errors():
    a = regular_prism(3).with_stiffness(bars=10.0, strings=5.0)
    b = regular_prism(3).with_stiffness(bars=20.0, strings=6.0).with_loads(np.ones((3, 6)))
    s = merge(a, b)
    np.testing.assert_allclose(s.stiffness[:6], [10] * 3 + [20] * 3)
    np.testing.assert_allclose(s.stiffness[6:], [5] * 9 + [6] * 9)
    np.testing.assert_allclose(s.loads[:, :6], 0.0)
    np.testing.assert_allclose(s.loads[:, 6:], 1.0)
    assert merge(a).n_nodes == a.n_nodes
    with pytest.raises(StructureError, match="structure 1 has no stiffness"):
        merge(a, regular_prism(3))
    with pytest.raises(StructureError, match="2-D"):
        merge(a, Structure(np.eye(2), bars=[[0, 1]]))
    with pytest.raises(StructureError, match="argument 1"):
        merge(a, "prism")
    with pytest.raises(StructureError, match="at least one"):
        merge()


def test_merge_carries_sections_supports_and_rollers():
    a = regular_prism(3).replace(sections=CrossSection(0.01),
                                 supports=[(0, "xyz"), Roller.plane(1, [0, 0, 1.0])])
    b = translate(regular_prism(3), (5.0, 0, 0)).replace(
        sections=CrossSection(0.02, 0.01), supports=[Roller.line(4, [1.0, 0, 0])])
    s = merge(a, b)
    # bars of both parts first, then strings; sections follow their members
    np.testing.assert_array_equal(s.sections.radius, [0.01] * 3 + [0.02] * 3 + [0.01] * 9
                                  + [0.02] * 9)
    np.testing.assert_array_equal(s.sections.inner_radius[3:6], 0.01)
    np.testing.assert_array_equal(s.supports[:, 0], True)
    assert not s.supports[:, 6:].any()
    assert sorted(r.node for r in s.rollers) == [1, 10]
    line = next(r for r in s.rollers if r.node == 10)
    np.testing.assert_allclose(line.fixed @ [1.0, 0, 0], 0.0, atol=EXACT)
    with pytest.raises(StructureError, match="structure 1 has no sections"):
        merge(a, regular_prism(3))


# ------------------------------------------------------------ field layout
def test_field_layout_of_every_field():
    s = regular_prism(3)
    layouts = {f.name: field_layout(f.name, s) for f in dataclasses.fields(Structure)
               if f.name not in ("nodes", "bars", "strings", "bar_names", "string_names")}
    assert layouts["supports"] == layouts["loads"] == layouts["node_names"] == "node"
    for name in ("force_density", "stiffness", "rest_length", "mass", "materials", "sections"):
        assert layouts[name] == "member"
    assert layouts["rollers"] == "node_ref"
    with pytest.raises(StructureError, match="no field"):
        field_layout("colour", s)


def test_field_layout_from_sizes():
    # a field not known to the transforms is classified by its sizes
    from tenseg._fields import _candidates

    s = regular_prism(3)  # 6 nodes, 12 members
    assert _candidates(s, np.zeros(12)) == {"member"}
    assert _candidates(s, np.zeros((12, 2))) == {"member"}
    assert _candidates(s, (None,) * 12) == {"member"}
    assert _candidates(s, np.zeros((3, 6))) == {"node"}
    assert _candidates(s, np.zeros(6)) == {"node"}
    assert _candidates(s, 2.5) == {"structure"}
    assert _candidates(s, (Roller(0, [[1.0, 0, 0]]),)) == {"node_ref"}
    # (d, n) with d = m: the layout of N wins
    tiny = Structure(np.eye(3), bars=[[0, 1]], strings=[[1, 2], [2, 0]])
    assert _candidates(tiny, np.zeros((3, 3))) == {"node"}


# ---------------------------------------------------------- property tests
finite = st.floats(-3.0, 3.0, allow_nan=False, allow_infinity=False)


@st.composite
def affine_maps(draw, dim):
    T = np.array(draw(st.lists(finite, min_size=dim * dim, max_size=dim * dim)))
    T = T.reshape(dim, dim) + 3.5 * np.eye(dim)  # keep it well away from singular
    t = np.array(draw(st.lists(finite, min_size=dim, max_size=dim)))
    return T, t


@settings(max_examples=30, deadline=None)
@given(name=st.sampled_from(sorted(BASES)), data=st.data())
def test_affine_invariance_of_the_equilibrium_residual(name, data):
    s = BASES[name]
    T, t = data.draw(affine_maps(s.dim))
    if np.linalg.cond(T) > 1e3:
        return
    moved = affine(s, T, t)
    np.testing.assert_array_equal(moved.force_density, s.force_density)
    # the residual maps with T: N~ C^T Sigma C = T (N C^T Sigma C); both are rounding only
    scale = np.abs(s.force_density * s.lengths).max() * max(1.0, np.abs(T).max())
    assert np.abs(equilibrium_residual(moved, s.force_density)).max() < 1e-12 * scale
    sigma = s.force_density * (1 + 0.1 * np.arange(s.n_members))  # not an equilibrium
    np.testing.assert_allclose(nodal_forces(moved, sigma), T @ nodal_forces(s, sigma),
                               atol=1e-12 * scale)


@settings(max_examples=20, deadline=None)
@given(name=st.sampled_from(sorted(BASES)), factor=st.floats(0.1, 10.0))
def test_dual_twice_is_identity(name, factor):
    s = BASES[name]
    s = s.with_force_density(factor * s.force_density).with_stiffness(
        np.linspace(1.0, 2.0, s.n_members)).with_loads(np.ones(s.nodes.shape))
    d = dual(s)
    assert residual(d, d.force_density) < 1e-12 * max(1, s.n_members)
    dd = dual(d)
    for f in dataclasses.fields(Structure):
        a, b = getattr(s, f.name), getattr(dd, f.name)
        if isinstance(a, np.ndarray):
            np.testing.assert_array_equal(a, b)
        else:
            assert a == b, f.name


@settings(max_examples=30, deadline=None)
@given(angle=st.floats(-np.pi, np.pi), ax=st.tuples(*[st.floats(-1, 1)] * 3),
       t=st.tuples(*[st.floats(-5, 5)] * 3), c=st.tuples(*[st.floats(-5, 5)] * 3))
def test_rotate_preserves_lengths_and_equilibrium(angle, ax, t, c):
    if np.linalg.norm(ax) < 1e-3:
        ax = (0.0, 0.0, 1.0)
    s0 = regular_prism(5, diagonal=True, alpha=1.3)
    s = translate(rotate(s0, angle=angle, axis=ax, center=c), t)
    np.testing.assert_allclose(s.lengths, s0.lengths, rtol=1e-13)
    assert residual(s) < 1e-12
    m = mirror(s, ax, point=c)
    np.testing.assert_allclose(m.lengths, s0.lengths, rtol=1e-13)
