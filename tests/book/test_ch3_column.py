"""Unit-self-similar prism columns: Sec. 3.7, (3.52)-(3.55), Examples 3.15-3.17 (lines 2214-2270).

(3.54)'s n* is the floor of the real minimiser of the bar mass (3.52); the
true integer optimum of the whole mass (3.52)-(3.53) is found by
tenseg.formulas.complexity.optimal_complexity.  The string mass (3.53) grows
with n (ERRATA 15: the book says it decreases).
"""

from __future__ import annotations

import numpy as np
import pytest

from tenseg.design.column import (
    check_prism_column,
    column_bar_optimum,
    column_mass_ratio,
    column_mass_ratios,
    column_optimal_mass_ratio,
    column_optimal_units,
    prism_column_design,
)
from tenseg.design.prism import prism_mass_ratio


def test_3_52_at_n_1_is_3_51():
    for p in (3, 4, 7):
        a, b = column_mass_ratio(1, 4.0, 0.01, p=p), prism_mass_ratio(p, 4.0, 0.01)
        assert a.total == pytest.approx(b.total, rel=1e-14)


def test_example_3_15_n_star():
    # Example 3.15 (book line 2250): n*(l0/w) = {4, 8, 84} for l0/w = {5, 10, 100}
    assert [column_optimal_units(a, 1.0) for a in (5.0, 10.0, 100.0)] == [4, 8, 84]


def test_example_3_15_global_minimum():
    # Example 3.15 (book line 2248): the global minimum for l0/w = 100 (eps = 0.001) is
    # mu_n = 0.0405 at n = 82; rtol 1.5e-3: the book prints 3 digits
    c = column_mass_ratios(100.0, 0.001)
    assert c.optimal_n == 82
    assert c.optimal_mass_ratio == pytest.approx(0.0405, rel=1.5e-3)
    assert c.optimal_mass_ratio == pytest.approx(0.0404514, rel=1e-6)
    # for 5 and 10 the integer optimum is n* itself
    assert [column_mass_ratios(a, 0.001).optimal_n for a in (5.0, 10.0)] == [4, 8]
    # "one needs n >= 2 to obtain some mass savings" (book line 2248): necessary, and for
    # l0/w = 5 not sufficient (mu_2 = 1.032, mu_3 = 0.84)
    for a in (5.0, 10.0, 100.0):
        assert column_mass_ratio(1, a, 0.001).total > 1
    assert column_mass_ratio(2, 5.0, 0.001).total == pytest.approx(1.03169, rel=1e-5)
    assert column_mass_ratio(3, 5.0, 0.001).total < 1
    assert column_mass_ratio(2, 10.0, 0.001).total < 1
    assert column_mass_ratio(2, 100.0, 0.001).total < 1


def test_floor_3_54_is_not_the_integer_bar_optimum():
    # the bar mass alone (eps = 0) is least at n = 85 for l0/w = 100, not at 84:
    # (3.54) floors the real minimiser 84.53
    assert column_bar_optimum(100.0) == pytest.approx(84.5299, rel=1e-5)
    assert column_mass_ratios(100.0, 0.0).optimal_n == 85


def test_example_3_16_eps_0_05():
    # Example 3.16 (book line 2254): l0/w = 10, eps = 0.05: n* = 8, again the global minimum
    assert column_optimal_units(10.0, 1.0) == 8
    assert column_mass_ratios(10.0, 0.05).optimal_n == 8


def test_string_mass_increases_errata_15():
    # (3.53): mu_sn = eps (1 + n^2 (1 + sin(pi/p)) / (2 z^4)) grows with n
    s = column_mass_ratio(np.arange(1, 50), 10.0, 0.01).strings
    assert np.all(np.diff(s) > 0)
    assert s[0] > 0.01


@pytest.mark.parametrize("p", [3, 4, 5, 6, 10])
@pytest.mark.parametrize("aspect", [5.0, 10.0, 100.0])
def test_3_55_is_3_52_at_the_real_optimum(p, aspect):
    # (3.55) (book line 2262): mu_n* = (w/l0) 5 15^(1/4)/6 sqrt(p (1 + sin(pi/p))) + 10 eps/6
    eps = 0.001
    n_c = column_bar_optimum(aspect, p)
    at = column_mass_ratio(n_c, aspect, eps, p=p, continuous=True)
    assert column_optimal_mass_ratio(aspect, eps, p=p) == pytest.approx(at.total, rel=1e-13)
    assert at.strings == pytest.approx(10 / 6 * eps, rel=1e-13)
    # its bar part is below the bar mass of every integer design
    bars = column_mass_ratio(np.arange(1, 400), aspect, 0.0, p=p).bars
    assert at.bars <= bars.min() * (1 + 1e-14)
    # and the real optimum is a zero of the derivative
    h = 1e-4 * n_c
    d = (column_mass_ratio(n_c + h, aspect, 0, p=p, continuous=True).bars
         - column_mass_ratio(n_c - h, aspect, 0, p=p, continuous=True).bars) / (2 * h)
    assert abs(d) < 1e-7 * at.bars


@pytest.mark.parametrize("p", [3, 4, 6])
def test_example_3_17_minimum_aspect(p):
    # Example 3.17 (book line 2266): a minimum aspect ratio is needed for mass savings,
    # where (3.55) crosses 1
    eps = 0.001
    c = 5 * 15**0.25 / 6 * np.sqrt(p * (1 + np.sin(np.pi / p)))
    a_min = c / (1 - 10 / 6 * eps)
    assert column_optimal_mass_ratio(a_min, eps, p=p) == pytest.approx(1.0, rel=1e-14)
    assert column_optimal_mass_ratio(0.99 * a_min, eps, p=p) > 1
    # and (3.55) grows with p at a given aspect ratio
    assert column_optimal_mass_ratio(10.0, eps, p=p) < column_optimal_mass_ratio(10.0, eps,
                                                                                 p=p + 1)


@pytest.mark.parametrize(("n", "p", "aspect"), [(1, 3, 10.0), (4, 3, 10.0), (8, 3, 10.0),
                                                (5, 4, 7.0), (3, 6, 20.0), (12, 5, 30.0)])
def test_column_mass_equals_the_generated_column(n, p, aspect):
    # acceptance: generate, solve the n prestress states, size, sum: rounding only
    c = check_prism_column(n=n, p=p, aspect=aspect, eps=0.001)
    assert c.agrees and c.relative_difference < 1e-12


def test_design_at_example_3_15():
    d = prism_column_design(aspect=100.0, eps=0.001)
    assert d.n == 82 and d.parameters["n_star"] == 84
    assert d.mass_ratio == pytest.approx(0.0405, rel=1.5e-3)
    assert d.structure is not None and d.structure.n_bars == 82 * 3
    assert d.structure.total_mass == pytest.approx(d.total_mass, rel=1e-12)
