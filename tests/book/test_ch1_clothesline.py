"""Chapter 1, Fig. 1.7 (book lines 107-115): the minimal-mass clothesline, ERRATA 1."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import minimize_scalar

from tenseg.design.clothesline import (
    clothesline_mass,
    clothesline_optimal_angle,
    clothesline_pole_angle,
    clothesline_yield_angle,
    clothesline_yield_angles,
)

A45 = math.pi / 4


#: a minimum of a smooth function is located only to about sqrt(machine eps) ~ 1.5e-8 relative
#: (the function is flat there to rounding), hence abs=1e-7 rad on every argmin below
ARGMIN_TOL = 1e-7


def _argmin(fun):
    # bounded Brent search
    return minimize_scalar(fun, bounds=(0.0, math.radians(89.0)), method="bounded",
                           options={"xatol": 1e-12}).x


def test_buckling_relation_gives_9_95_deg_from_the_vertical():
    # book line 113: 4 tan^2 b + 5 tan a tan b = 1; a = 45 deg fixes "beta = 80 deg", which is
    # measured from the ground: 9.95 deg from the vertical (ERRATA 1); the text rounds 80.05
    b = clothesline_pole_angle(A45)
    assert 4 * math.tan(b) ** 2 + 5 * math.tan(b) == pytest.approx(1.0, rel=1e-14)
    assert math.degrees(b) == pytest.approx(9.95, abs=5e-3)
    assert 90 - math.degrees(b) == pytest.approx(80.05, abs=5e-3)


@pytest.mark.parametrize("alpha_deg", [20.0, 45.0, 70.0])
def test_the_derived_pole_mass_is_smallest_where_the_book_says(alpha_deg):
    # the pole by buckling, mass c_b L^2 sqrt(C) with C from the top's equilibrium, minimised
    # numerically: the minimum is the book's relation (to the search tolerance)
    a = math.radians(alpha_deg)
    # exactly: d/db ln[sec^2 b (tan a cos b + sin b)^(-1/2)] vanishes at the book's angle
    bb, ta = clothesline_pole_angle(a), math.tan(a)
    slope = 2 * math.tan(bb) - 0.5 * (math.cos(bb) - ta * math.sin(bb)) / (
        ta * math.cos(bb) + math.sin(bb))
    assert abs(slope) < 1e-14
    b = _argmin(lambda x: clothesline_mass(x, a).pole)
    assert b == pytest.approx(clothesline_pole_angle(a), abs=ARGMIN_TOL)
    # with the guy wire (yield) the optimum moves up by O(eps_c): 0.0185 deg for steel,
    # h = 1 m, t = 1 N at 45 deg; material- and load-independence holds only as eps_c -> 0
    full = clothesline_optimal_angle(a)
    assert full > clothesline_pole_angle(a)
    assert full == pytest.approx(_argmin(lambda x: clothesline_mass(x, a).total),
                                 abs=ARGMIN_TOL)
    if alpha_deg == 45.0:
        assert math.degrees(full - clothesline_pole_angle(a)) == pytest.approx(0.0185, abs=5e-4)


def test_yield_gives_alpha_equal_beta_45_deg():
    # book line 115: "the math of Chapter 3 would require alpha = beta = 45 deg" when the pole
    # yields: pole and guy by yield, one material
    b = clothesline_yield_angle(A45)
    assert math.degrees(b) == pytest.approx(45.0, abs=1e-12)
    assert _argmin(lambda x: clothesline_mass(x, A45, mode="yield").total) == pytest.approx(
        b, abs=ARGMIN_TOL)
    # and over both angles the optimum is 45/45 (tan a = sqrt(k), tan b = 1/sqrt(k), k = 1)
    a2, b2 = clothesline_yield_angles()
    assert math.degrees(a2) == pytest.approx(45.0) and math.degrees(b2) == pytest.approx(45.0)
    grid = np.radians(np.linspace(30, 60, 61))
    m = np.array([[clothesline_mass(y, x, mode="yield").total for y in grid] for x in grid])
    i, j = np.unravel_index(np.argmin(m), m.shape)
    assert math.degrees(grid[i]) == pytest.approx(45.0) and math.degrees(grid[j]) == \
        pytest.approx(45.0)


def test_yield_result_needs_the_guy_wire():
    # without the guy's mass the yielding pole would lean to 45 - alpha/2 = 22.5 deg
    b = _argmin(lambda x: clothesline_mass(x, A45, mode="yield").pole)
    assert math.degrees(b) == pytest.approx(22.5, abs=1e-6)
    assert clothesline_optimal_angle(A45, mode="yield", guy=False) == pytest.approx(
        b, abs=ARGMIN_TOL)
