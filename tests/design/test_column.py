"""The (3.54) column (tenseg.design.column) against Example 3.15 and the generated column."""

from __future__ import annotations

import numpy as np
import pytest

from tenseg import StructureError
from tenseg.design import column_optimal_units
from tenseg.topologies import column


def test_example_3_15():
    # book line 2244: n* = 4, 8, 84 for l0/w = 5, 10, 100 and p = 3
    assert [column_optimal_units(L, 1.0) for L in (5.0, 10.0, 100.0)] == [4, 8, 84]
    assert column_optimal_units(0.1, 1.0) == 1


@pytest.mark.parametrize(("length", "width", "p"), [(10.0, 1.0, 3), (7.0, 0.5, 4),
                                                    (30.0, 2.0, 5)])
def test_generated_column_has_the_optimal_geometry(length, width, p):
    n = column_optimal_units(length, width, p)
    # the floor of (3.54): n* <= 2/sqrt(3(1 + sin(pi/p))) l0/w < n* + 1
    x = 2 / np.sqrt(3 * (1 + np.sin(np.pi / p))) * length / width
    assert n <= x < n + 1
    s = column(p=p, length=length, width=width)
    assert s.n_bars == n * p
    # n + 1 rings of p nodes at radius w/2, spaced l0/n, from z = 0 to z = l0
    assert s.n_nodes == (n + 1) * p
    np.testing.assert_allclose(np.hypot(s.nodes[0], s.nodes[1]), width / 2, rtol=1e-14)
    np.testing.assert_allclose(np.unique(s.nodes[2].round(12)), np.arange(n + 1) * length / n,
                               rtol=1e-12, atol=1e-12)


def test_bad_input():
    with pytest.raises(StructureError, match="width must be"):
        column_optimal_units(1.0, 0.0)
    with pytest.raises(StructureError, match="p must be an integer >= 3"):
        column_optimal_units(1.0, 1.0, p=2)
