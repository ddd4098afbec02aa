"""Class-2 columns of stacked regular prisms (Sec. 3.7, Figs. 1.27, 3.31)."""

import numpy as np
import pytest

from tenseg import StructureError, nodal_forces
from tenseg.statics.selfstress import self_stress
from tenseg.topologies.columns import column, column_optimal_units
from tenseg.topologies.prism import prism_twist
from tenseg.topologies.registry import build
from tenseg.topologies.tower import prism_tower


def residual(s):
    return np.abs(nodal_forces(s)).max() / np.abs(s.member_forces).max()


def test_optimal_units_example_315():
    # Example 3.15 (book line 2244): n* = 4, 8, 84 for l0/w = 5, 10, 100, p = 3 (3.54)
    assert [column_optimal_units(L, 1.0) for L in (5, 10, 100)] == [4, 8, 84]
    assert column_optimal_units(0.1, 1.0) == 1
    assert column(length=10.0, width=1.0).n_bars == 3 * 8


@pytest.mark.parametrize("p", range(3, 13))
def test_minimal_column_is_the_tower(p):
    c = column(5, p, length=4.0, width=1.4)
    t = prism_tower(5, p, r=0.7, h=0.8)
    np.testing.assert_array_equal(c.members, t.members)
    np.testing.assert_allclose(c.nodes, t.nodes, atol=1e-15)
    np.testing.assert_allclose(c.force_density, t.force_density)
    assert c.class_k == 2
    assert residual(c) < 1e-13


@pytest.mark.parametrize("p", [3, 4, 6, 9])
@pytest.mark.parametrize("frac", [0.0, 0.5, 1.0])
def test_nonminimal_column_equilibrium(p, frac):
    lo = prism_twist(p)
    c = column(4, p, length=6.0, r=0.5, alpha=lo + frac * (np.pi / 2 - lo), diagonal=True)
    assert c.n_strings == 3 * 4 * p + p
    assert residual(c) < 1e-13
    assert np.all(c.gamma >= 0)


def test_nonminimal_three_bar_column_has_no_internal_mechanism():
    # Sec. 3.9.1 (line 2447): columns of stiff non-minimal units are free of mechanisms
    r = self_stress(column(3, 3, length=3.0, alpha=0.8, diagonal=True))
    assert r.n_internal_mechanisms == 0
    # minimal column: n units, each with its own soft twist -> n internal mechanisms
    r = self_stress(column(3, 3, length=3.0))
    assert (r.n_self_stress, r.n_internal_mechanisms) == (3, 3)


def test_registry():
    s = build("column", n=3, p=4, length=2.0, width=0.5)
    assert s.n_bars == 12 and residual(s) < 1e-13


def test_bad_input():
    for kw, msg in [({"n": 0}, "n must be an integer >= 1"),
                    ({"n": 2.5}, "n must be an integer >= 1"),
                    ({"p": 2}, "p must be an integer >= 3"),
                    ({"length": -1.0}, "length"), ({"width": 0.0}, "width"),
                    ({"width": 1.0, "r": 0.5}, "not both"), ({"alpha": 1.0}, "only at the twist"),
                    ({"alpha": 2.0, "diagonal": True}, "admissible range"),
                    ({"lambda_": -1.0}, "lambda_")]:
        with pytest.raises(StructureError, match=msg):
            column(**{"n": 3, **kw})
