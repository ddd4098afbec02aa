"""Close pairs of points for the geometry warnings: NumPy for small sets, a k-d tree beyond.

Small structures find their coincident nodes and crossing bars from all pairwise distances,
so that `tenseg analyze` of a prism does not import scipy.spatial (issue 16, start-up); both
ways give the pairs of cKDTree.query_pairs.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial import cKDTree

from tenseg import geometry
from tenseg.geometry import geometry_warnings
from tenseg.topologies import prism_tower, regular_prism


@pytest.mark.parametrize("k", [2, 17, 256, 257, 600])
def test_close_pairs_are_the_kd_tree_pairs(k):
    rng = np.random.default_rng(k)
    points = rng.random((3, k))
    points[:, 1] = points[:, 0]  # one exact duplicate
    radius = 0.08
    expected = cKDTree(points.T).query_pairs(radius, output_type="ndarray")
    expected = expected[np.lexsort((expected[:, 1], expected[:, 0]))]
    got = geometry._close_pairs(points, radius)
    np.testing.assert_array_equal(got, expected)
    assert got.dtype == np.intp and got.shape[1] == 2


def test_the_warnings_are_the_same_either_way(monkeypatch):
    s = regular_prism(p=2)  # crossing bars: the warning of Sec. 2 analyses
    t = prism_tower(n=3).replace(nodes=np.c_[prism_tower(n=3).nodes[:, :-1],
                                             prism_tower(n=3).nodes[:, :1]])
    small = [w.message for x in (s, t) for w in geometry_warnings(x)]
    monkeypatch.setattr(geometry, "_DENSE_PAIRS_MAX", 0)  # the tree for every size
    tree = [w.message for x in (s, t) for w in geometry_warnings(x)]
    assert small == tree and any("same place" in m for m in small)
    assert any("bars" in m for m in small)


def _groups(pairs: np.ndarray, n: int) -> set[frozenset[int]]:
    import scipy.sparse as sp
    from scipy.sparse.csgraph import connected_components

    graph = sp.coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(n, n))
    _, labels = connected_components(graph, directed=False)
    involved = np.unique(pairs.ravel())
    return {frozenset(involved[labels[involved] == g].tolist())
            for g in np.unique(labels[involved])}


def test_near_links_group_coincident_nodes_as_all_pairs_do():
    """Issue 18: the coincident-node search formed all N^2/2 pairs (10^5 nodes at one point:
    17 GB).  Beyond 256 nodes each node links to a few nearest: O(n) pairs, the same groups."""
    rng = np.random.default_rng(3)
    points = rng.random((3, 600))
    points[:, 1:4] = points[:, :1]                      # exact duplicates
    points[:, 10] = points[:, 9] + 1e-12                # a near one
    points[:, 20:30] = points[:, 19:20] + 1e-13 * rng.random((3, 10))
    radius = 1e-9
    expected = _groups(geometry._close_pairs(points, radius), 600)
    links = geometry._near_links(points, radius)
    assert _groups(links, 600) == expected
    assert len(links) <= 600 * geometry._NEAR_LINKS


def test_many_nodes_at_one_place_are_one_warning_in_linear_memory():
    n = 20_000
    nodes = np.zeros((3, n))
    nodes[:, -1] = [1.0, 0.0, 0.0]
    from tenseg import Structure

    s = Structure(nodes=nodes, bars=[[0, n - 1]], strings=[[1, n - 1]])
    links = geometry._near_links(s.nodes, 1e-9)
    assert len(links) == n - 2  # each duplicate linked once to the first at its place
    (warning,) = [w for w in geometry_warnings(s) if w.kind == "coincident nodes"]
    assert f"and {n - 1 - 6} more are at the same place" in warning.message
    assert len(warning.nodes) == n - 1
