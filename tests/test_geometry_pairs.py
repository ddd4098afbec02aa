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
