"""Tests of the Structure model (Sec. 2.1) and its validation."""

import numpy as np
import pytest
import scipy.sparse as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from tenseg import STEEL, Structure, StructureError
from tenseg.topologies import planar_cross, prism_tower, simple_planar

CROSS_N = np.array([[1.0, 0, -1, 0], [0, 1, 0, -1]])


def test_example_2_1_connectivity_and_member_matrix():
    # Example 2.1 (book line 762): C_B, C_S and M = N C^T as printed.
    s = planar_cross()
    assert sp.issparse(s.C)
    np.testing.assert_array_equal(s.C_b.toarray(), [[-1, 0, 1, 0], [0, -1, 0, 1]])
    np.testing.assert_array_equal(
        s.C_s.toarray(), [[-1, 1, 0, 0], [0, -1, 1, 0], [0, 0, -1, 1], [1, 0, 0, -1]]
    )
    np.testing.assert_array_equal(s.M, [[-2, 0, -1, -1, 1, 1], [0, -2, 1, -1, -1, 1]])
    np.testing.assert_array_equal(s.C.toarray() @ np.ones(4), 0)  # C 1_n = 0
    np.testing.assert_allclose(s.B, s.nodes @ s.C_b.T.toarray())
    np.testing.assert_allclose(s.S, s.nodes @ s.C_s.T.toarray())


def test_basic_properties():
    s = Structure(CROSS_N, bars=[[0, 2], [1, 3]], strings=[[0, 1], [1, 2], [2, 3], [3, 0]])
    assert (s.dim, s.n_nodes, s.n_bars, s.n_strings, s.n_members) == (2, 4, 2, 4, 6)
    assert s.class_k == 1
    assert s.n_rigid_modes == 3
    np.testing.assert_allclose(s.lengths, [2, 2] + [np.sqrt(2)] * 4)
    np.testing.assert_allclose(np.linalg.norm(s.directions, axis=0), 1.0)
    assert not s.nodes.flags.writeable
    assert "Structure(dim=2" in repr(s)


def test_class_k():
    assert prism_tower(n=1).class_k == 1
    assert prism_tower(n=3).class_k == 2
    # three bars at one node
    N = np.array([[0.0, 1, 0, -1], [0, 0, 1, 0]])
    s = Structure(N, bars=[[0, 1], [0, 2], [0, 3]])
    assert s.class_k == 3
    assert Structure(N, strings=[[0, 1]]).class_k == 0


def test_supports_forms_agree():
    s = planar_cross()
    a = s.with_supports([(0, "xy"), (2, "y")])
    b = s.with_supports({0: "xy", 2: "y"})
    mask = np.zeros((2, 4), dtype=bool)
    mask[:, 0] = True
    mask[1, 2] = True
    c = s.with_supports(mask)
    for x in (a, b, c):
        np.testing.assert_array_equal(x.supports, mask)
    np.testing.assert_array_equal(a.free_dofs, [2, 3, 4, 6, 7])


def test_with_methods_copy_and_validate():
    s = planar_cross(gamma=2.0)
    t = s.with_stiffness(bars=5.0, strings=2.0)
    np.testing.assert_array_equal(t.stiffness, [5, 5, 2, 2, 2, 2])
    np.testing.assert_array_equal(t.bar_stiffness, [5, 5])
    assert s.stiffness is None
    np.testing.assert_array_equal(t.lambda_, [2, 2])
    np.testing.assert_array_equal(t.gamma, [2, 2, 2, 2])
    np.testing.assert_allclose(t.member_forces, [-4, -4] + [2 * np.sqrt(2)] * 4)
    u = t.with_names(nodes=["a", "b", "c", "d"])
    assert u.node_names == ("a", "b", "c", "d")
    with pytest.raises(StructureError, match=r"stiffness of bar 1 \(.b2.\) is -1.0; it must be"):
        s.with_stiffness([1, -1, 1, 1, 1, 1])
    with pytest.raises(StructureError, match="no field"):
        s.replace(colour="red")
    v = s.replace(materials=[STEEL] * 6, mass=np.ones(6), rest_length=np.ones(6))
    assert v.materials[0] is STEEL


def test_dual_swaps_and_flips():
    # Sec. 2.4.2: bars become strings, Sigma changes sign.
    s = simple_planar(alpha=0.3).with_stiffness(bars=5.0, strings=2.0)
    d = s.dual()
    assert (d.n_bars, d.n_strings) == (2, 1)
    np.testing.assert_array_equal(d.bars, s.strings)
    np.testing.assert_allclose(d.force_density, -np.r_[s.force_density[1:], s.force_density[:1]])
    np.testing.assert_array_equal(d.stiffness, [2, 2, 5])
    assert d.bar_names == s.string_names
    dd = d.dual()
    np.testing.assert_allclose(dd.force_density, s.force_density)
    np.testing.assert_array_equal(dd.bars, s.bars)


def test_affine_example_2_3():
    # Example 2.3 (line 871) with ERRATA 5: the printed N~ needs t = (1, 1).
    s = planar_cross()
    t = s.affine([[1, 1], [0, 1]], [1, 1])
    np.testing.assert_allclose(t.nodes, [[2, 2, 0, 0], [1, 2, 1, 0]])
    np.testing.assert_array_equal(t.force_density, s.force_density)
    with pytest.raises(StructureError, match="singular"):
        s.affine([[1, 1], [1, 1]])
    with pytest.raises(StructureError, match="shape"):
        s.affine(np.eye(3))


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"nodes": np.zeros((4, 3))}, r"expected \(d, n\) with d = 2 or 3"),
        ({"nodes": np.zeros(3)}, r"expected \(d, n\)"),
        ({"nodes": np.array([[0.0, np.nan], [0, 1]])}, "node 1 has a non-finite coordinate x"),
        ({"nodes": np.eye(2), "bars": [[0, 5]]}, r"bar 0 joins nodes \[0, 5\]"),
        ({"nodes": np.eye(2), "strings": [[0, -1]]}, "string 0 joins nodes"),
        ({"nodes": np.eye(2), "strings": [[1, 1]]}, "string 0 joins node 1 to itself"),
        ({"nodes": np.eye(2), "bars": [[0, 1]], "strings": [[1, 0]]}, "duplicates bar 0"),
        ({"nodes": np.zeros((2, 2)), "bars": [[0, 1]]}, "bar 0 has zero length"),
        ({"nodes": np.eye(2), "bars": [[0, 1, 2]]}, r"shape \(m, 2\)"),
        ({"nodes": np.eye(2), "bars": [[0.5, 1]]}, "non-integer"),
        ({"nodes": np.eye(2), "bars": [[0, 1]], "force_density": [1, 2]}, "one value per member"),
        ({"nodes": np.eye(2), "bars": [[0, 1]], "force_density": [np.inf]}, "must be finite"),
        ({"nodes": np.eye(2), "bars": [[0, 1]], "supports": [(3, "x")]}, "names node 3"),
        ({"nodes": np.eye(2), "bars": [[0, 1]], "supports": [(0, "z")]}, "letters 'xy'"),
        ({"nodes": np.eye(2), "bars": [[0, 1]], "loads": np.zeros((3, 2))}, "loads has shape"),
        ({"nodes": np.eye(2), "bars": [[0, 1]], "mass": [-1.0]}, "cannot be negative"),
        ({"nodes": np.eye(2), "bars": [[0, 1]], "node_names": ["a"]}, "node_names has 1"),
    ],
)
def test_bad_input_is_named(kwargs, message):
    with pytest.raises(StructureError, match=message):
        Structure(**kwargs)


def test_names_in_messages():
    with pytest.raises(StructureError, match=r"string 0 \('tie'\) joins node 1 to itself"):
        Structure(np.eye(2), strings=[[1, 1]], string_names=["tie"])


def test_errors_are_value_errors():
    with pytest.raises(ValueError):
        Structure(np.zeros((5, 2)))


@settings(max_examples=30, deadline=None)
@given(st.integers(2, 3), st.integers(2, 12), st.integers(0, 2**31 - 1))
def test_connectivity_matches_member_vectors(d, n, seed):
    rng = np.random.default_rng(seed)
    N = rng.standard_normal((d, n))
    pairs = np.array([(i, j) for i in range(n) for j in range(i + 1, n)])
    pairs = pairs[rng.permutation(len(pairs))[: max(1, len(pairs) // 2)]]
    flip = rng.random(len(pairs)) < 0.5
    pairs[flip] = pairs[flip][:, ::-1]
    nb = len(pairs) // 2
    s = Structure(N, bars=pairs[:nb], strings=pairs[nb:])
    np.testing.assert_allclose(s.M, N @ s.C.T.toarray(), atol=1e-14)
    np.testing.assert_array_equal(s.C.toarray().sum(axis=1), 0)


def test_zero_length_is_relative_to_the_size_of_the_structure():
    # a nanometre-scale structure is fine; a member 1e-13 of its size is not
    nm = np.array([[0.0, 1e-9, 2e-9], [0.0, 0.0, 1e-9]])
    assert Structure(nm, bars=[[0, 1]], strings=[[1, 2], [2, 0]]).n_members == 3
    with pytest.raises(StructureError, match="string 0 has zero length"):
        Structure(np.array([[0.0, 1e-9, 1e-9 + 1e-22], [0.0, 0.0, 0.0]]),
                  bars=[[0, 1]], strings=[[1, 2]])


def test_transposed_nodes_are_stored_in_c_order():
    """Same numbers, same layout: a transposed (Fortran-order) input is copied to C order,
    so that results do not depend on how the caller built the node matrix."""
    X = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]])
    s = Structure(X.T, strings=[[0, 1], [1, 2], [2, 0]])
    assert not X.T.flags.c_contiguous and s.nodes.flags.c_contiguous
    np.testing.assert_array_equal(s.nodes, X.T)
