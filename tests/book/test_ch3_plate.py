"""Tensegrity plates under a crushing load: Secs. 3.8.3-3.8.4, (3.62)-(3.65), Example 3.18.

Book lines 2355-2414.  The aspect parameter is z^4 = A/l0^2; the printed
"z^2 = sqrt(A/l0)" is dimensionally inconsistent and does not reproduce
Example 3.18 (ERRATA 17).
"""

from __future__ import annotations

import numpy as np
import pytest

from tenseg.design.plate import (
    PLATE_AREA_FACTOR_LIMIT,
    PLATE_UNIT_SPACING,
    check_plate,
    hexagonal_plate_mass_ratio,
    hexagonal_plate_units,
    plate_area_factor,
    plate_design,
    plate_mass_ratio,
    plate_mass_ratios,
    plate_unit_radius,
)
from tenseg.design.prism import prism_mass_ratio


def test_xi_3_65_values():
    # book line 2405: xi ~ {0.60, 0.68, 0.75, 0.80} for n_r -> {2, 3, 6, infinity};
    # to 3 digits 0.602, 0.684, 0.751 and the limit ||t3||^2/3 = 3 (2 - sqrt 3) = 0.804
    np.testing.assert_allclose(plate_area_factor([2, 3, 6]), [0.602, 0.684, 0.751], atol=5e-4)
    np.testing.assert_allclose(plate_area_factor([2, 3, 6]), [0.60, 0.68, 0.75], atol=5e-3)
    assert PLATE_AREA_FACTOR_LIMIT == pytest.approx(0.804, abs=5e-4)
    assert PLATE_AREA_FACTOR_LIMIT == pytest.approx(PLATE_UNIT_SPACING**2 / 3, rel=1e-15)
    assert plate_area_factor(10**6) == pytest.approx(PLATE_AREA_FACTOR_LIMIT, rel=1e-5)
    # "xi grows with the number of rings" (book line 2407)
    assert np.all(np.diff(plate_area_factor(np.arange(1, 60))) > 0)
    # (3.65) is R^2/(n r^2) with R = (1/2 + ||t3|| (n_r - 1)) r and n of (3.64)
    for nr in (2, 5, 9):
        R = 0.5 + PLATE_UNIT_SPACING * (nr - 1)
        assert plate_area_factor(nr) == pytest.approx(R**2 / hexagonal_plate_units(nr),
                                                      rel=1e-14)


def test_3_64_unit_counts():
    # (3.64) (book line 2399): n = 1 + 3 n_r (n_r - 1): 7, 19, 37 for 2, 3, 4 rings
    assert [hexagonal_plate_units(k) for k in (1, 2, 3, 4)] == [1, 7, 19, 37]


def test_example_3_18_minima_errata_17():
    # Example 3.18 / Fig. 3.42 (book line 2412): eps = 0.05, A/l0^2 = {5, 10, 20}; the
    # minima (squares) with z^4 = A/l0^2 are at n_r = 3, 4, 5
    assert [plate_mass_ratios(a, 0.05).optimal_n for a in (5.0, 10.0, 20.0)] == [3, 4, 5]
    # the printed z^2 = sqrt(A/l0), read as z^4 = sqrt(A/l0^2), puts them at 2, 2, 3
    assert [plate_mass_ratios(np.sqrt(a), 0.05).optimal_n for a in (5.0, 10.0, 20.0)] == [
        2, 2, 3]


def test_3_62_3_63_formula():
    # (3.62)-(3.63) at one point, written out
    n, z4, eps, xi = 19, 10.0, 0.05, 0.684
    k = 2 + np.sqrt(3)
    mu = plate_mass_ratio(n, z4, eps, xi=xi)
    assert mu.bars == pytest.approx(np.sqrt(3) / (n**0.75 * np.pi**1.25)
                                    * (n * np.pi + k * z4 / xi) ** 1.25, rel=1e-14)
    assert mu.strings == pytest.approx(eps * (1 + k * z4 / (n * np.pi * xi)), rel=1e-14)
    # each prism is a unit of Sec. 3.6.2 carrying f/n: with (3.51) at z^2 = l0/(2r), its
    # bars weigh (f/n)^(1/2)/f^(1/2) mu_b1 m(l0), n of them sqrt(n) mu_b1; its strings
    # (f/n) mu_s1/eps over eps, n of them the plate's mu_s = eps mu_s1(eps = 1)
    r = np.sqrt(z4 / (xi * n * np.pi))  # l0 = 1
    aspect = 1 / (2 * r)
    one = prism_mass_ratio(3, aspect, 1.0)
    assert mu.bars == pytest.approx(np.sqrt(n) * one.bars, rel=1e-13)
    assert mu.strings == pytest.approx(eps * one.strings, rel=1e-13)


def test_string_mass_decreases_with_rings():
    # book line 2375: for plates the string mass does decrease with n (unlike columns)
    s = hexagonal_plate_mass_ratio(np.arange(1, 30), 10.0, 0.05).strings
    assert np.all(np.diff(s) < 0) and s[-1] > 0.05


def test_unit_radius():
    # A = xi n pi r^2 (book line 2363)
    for nr, a, l0 in ((2, 5.0, 1.0), (4, 10.0, 0.3)):
        r = plate_unit_radius(nr, a, l0)
        n = hexagonal_plate_units(nr)
        assert plate_area_factor(nr) * n * np.pi * r**2 == pytest.approx(a * l0**2, rel=1e-14)


@pytest.mark.parametrize("topology", ["A", "B"])
@pytest.mark.parametrize(("rings", "area_ratio"), [(2, 5.0), (3, 5.0), (4, 10.0), (5, 20.0)])
def test_plate_mass_equals_the_generated_plate(topology, rings, area_ratio):
    # acceptance: generate, solve the n prestress states, size, sum: rounding only; the
    # two topologies have the same mass (Sec. 3.10, book line 2460)
    c = check_plate(rings=rings, area_ratio=area_ratio, eps=0.05, topology=topology)
    assert c.agrees and c.relative_difference < 1e-12


def test_design_at_example_3_18():
    for a, nr in ((5.0, 3), (10.0, 4), (20.0, 5)):
        d = plate_design(area_ratio=a, eps=0.05)
        assert d.n == nr and d.parameters["units"] == hexagonal_plate_units(nr)
        assert d.structure is not None
        assert d.structure.total_mass == pytest.approx(d.total_mass, rel=1e-12)
