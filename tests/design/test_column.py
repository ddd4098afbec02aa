"""The (3.54) column (tenseg.design.column) against Example 3.15 and the generated column."""

from __future__ import annotations

import numpy as np
import pytest

from tenseg import StructureError
from tenseg.design.column import column_optimal_units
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


# ------------------------------------------------------------ mass (3.52)-(3.55), design
from tenseg.design.column import (  # noqa: E402
    column_mass_ratio,
    column_mass_ratios,
    column_optimal_mass_ratio,
    prism_column_design,
)
from tenseg.design.verification import verify_design  # noqa: E402


def test_radius_form_1_3():
    assert column_optimal_units(10.0, radius=0.5) == column_optimal_units(10.0, 1.0) == 8
    with pytest.raises(StructureError, match="give the column's width w or its radius r"):
        column_optimal_units(10.0, 1.0, radius=0.5)
    with pytest.raises(StructureError, match="give the column's width w or its radius r"):
        column_optimal_units(10.0)


def test_mass_ratio_vectorised_and_curve():
    n = np.arange(1, 30)
    mu = column_mass_ratio(n, 10.0, 0.001)
    np.testing.assert_allclose(mu.total, [column_mass_ratio(int(k), 10.0, 0.001).total
                                          for k in n], rtol=1e-15)
    c = column_mass_ratios(10.0, 0.001)
    assert c.n[0] == 1 and c.n[-1] == 20  # max(20, 2 ceil(n_c)), n_c = 8.45
    np.testing.assert_allclose(c.mass_ratio, column_mass_ratio(c.n, 10.0, 0.001).total)
    assert c.formula == "(3.52)-(3.53)"


def test_design_results():
    d = prism_column_design(n=3, p=4, aspect=7.0, eps=0.01, length=2.0)
    assert d.family == "prism-column" and d.n == 3
    assert [g.name for g in d.groups] == ["bars", "vertical strings", "end rings",
                                          "interior rings"]
    assert [g.count for g in d.groups] == [12, 12, 8, 8]
    assert d.groups[3].force == pytest.approx(2 * d.groups[2].force, rel=1e-15)
    assert d.structure is not None
    assert d.structure.total_mass == pytest.approx(d.total_mass, rel=1e-12)
    assert d.curve is not None and d.curve.optimal_n == column_mass_ratios(7.0, 0.01,
                                                                           p=4).optimal_n
    one = prism_column_design(n=1)
    assert [g.name for g in one.groups] == ["bars", "vertical strings", "end rings"]
    big = prism_column_design(n=50, n_max=10, build=False)
    assert big.n == 50 and big.curve is not None and big.curve.n[-1] == 50
    assert verify_design("prism-column", n=3, p=4).agrees


def test_design_bad_input():
    with pytest.raises(StructureError, match="n must be an integer >= 1"):
        prism_column_design(n=0)
    with pytest.raises(StructureError, match="p must be an integer >= 3"):
        prism_column_design(p=2)
    with pytest.raises(StructureError, match="aspect must be a positive finite number"):
        prism_column_design(aspect=0.0)
    with pytest.raises(StructureError, match="eps must be positive"):
        prism_column_design(eps=-1.0)
    with pytest.raises(StructureError, match="n_max must be an integer >= 1"):
        prism_column_design(n_max=0)
    with pytest.raises(StructureError, match=r"n\[1\] = 0: n must be integers >= 1"):
        column_mass_ratio(np.array([1, 0]), 10.0, 0.0)
    with pytest.raises(StructureError, match="n must be integers >= 1"):
        column_mass_ratio(np.array([1.5]), 10.0, 0.0)
    with pytest.raises(StructureError, match="aspect must be a positive finite number"):
        column_optimal_mass_ratio(0.0, 0.0)
