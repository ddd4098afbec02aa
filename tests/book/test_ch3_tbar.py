"""T-Bar examples and formulas of the book (Secs. 3.1-3.2, book lines 1431-1875).

One test per worked Example 3.1-3.9 and per numbered formula with numbers; each
cites its number and book line.  Book values printed with 3 significant digits
are compared at half a unit of their last digit.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from tenseg.design import tbar as tb
from tenseg.design.sizing import bar_mass_buckling, string_mass
from tenseg.materials import STEEL, epsilon, load_for_epsilon, mass_reduction_threshold
from tenseg.topologies import tbar

TAN = 0.25                      # tan(alpha) of Examples 3.1, 3.3, 3.4
ALPHA = math.atan(TAN)
EPS = 1e-3


def test_sec_3_1_1_yield_volume_book_line_1506():
    # J-hat = 1 + 4 t-hat / cos(alpha) >= 1: under yield the unit never saves mass
    alpha, t_hat = math.radians(30.0), 0.2
    assert tb.tbar_yield_volume(alpha, t_hat) == pytest.approx(1 + 0.8 / math.cos(alpha),
                                                               rel=1e-15)
    # recompute J from the member forces (3.4) of the built unit with t(s_1) = t_hat f
    f, ell0 = 1.0, 1.0
    t = t_hat * f
    l1, lv, s1 = tb.tbar_unit_lengths(ell0, alpha)
    J = 2 * l1 * (f + 2 * math.cos(alpha) * t) + 2 * lv * 2 * math.sin(alpha) * t + 4 * s1 * t
    assert tb.tbar_yield_volume(alpha, t_hat) == pytest.approx(J / (ell0 * f), rel=1e-14)
    assert np.all(tb.tbar_yield_volume(np.radians([1.0, 45.0, 89.0]), 0.0) == 1.0)


def test_example_3_1_book_line_1624():
    # c_s / c_b = 0.5829e-3 for steel (printed to 4 digits: rtol 1e-4)
    assert STEEL.c_string / STEEL.c_bar == pytest.approx(0.5829e-3, rel=1e-4)
    # f(l0) = 2.942 l0^2 N gives eps = 0.001 for any l0 (the load printed to 4 digits)
    for ell0 in (0.5, 1.0, 3.0):
        assert epsilon(2.942 * ell0**2, ell0) == pytest.approx(1e-3, rel=2e-4)
    # (3.10) with tan(alpha) = 0.25: mu_1 = 0.517 (3 digits)
    assert tb.tbar_unit_mass_ratio(ALPHA, EPS) == pytest.approx(0.517, abs=5e-4)
    assert tb.tbar_unit_mass_ratio(ALPHA, EPS) == pytest.approx(0.5166875, rel=1e-14)


def test_eq_3_10_bar_ratio_below_one_iff_alpha_below_45_deg_book_line_1596():
    assert tb.tbar_unit_mass_ratio(math.radians(45.0)) == pytest.approx(1.0, rel=1e-14)
    assert tb.tbar_unit_mass_ratio(math.radians(45.0) * (1 - 1e-9)) < 1.0
    assert tb.tbar_unit_mass_ratio(math.radians(45.0) * (1 + 1e-9)) > 1.0
    assert tb.tbar_angle_limit() == pytest.approx(math.pi / 4, rel=1e-15)
    # mu_1 >= 1/2 + eps (book line 1612)
    alphas = np.radians(np.linspace(0.5, 60, 50))
    assert np.all(tb.tbar_unit_mass_ratio(alphas, 0.1) >= 0.6)


def test_eq_3_11_and_3_12_threshold_book_lines_1610_1614():
    # eps = 1/2 exactly at the threshold f/l0^2 of (3.12): 7.36e5 N/m^2 for steel (ERRATA 8;
    # the text prints 0.001 N/m^2)
    threshold = mass_reduction_threshold()
    assert threshold == pytest.approx(7.36e5, rel=5e-4)
    assert epsilon(threshold * 2.0**2, 2.0) == pytest.approx(0.5, rel=1e-14)
    assert load_for_epsilon(0.5, 1.0) == pytest.approx(threshold, rel=1e-14)
    # mu_1 > 1 for every alpha once eps >= 1/2
    assert np.all(tb.tbar_unit_mass_ratio(np.radians(np.linspace(0.1, 89, 200)), 0.5) > 1.0)


def test_example_3_2_bar_terms_of_3_13_book_line_1632():
    # the built unit under f0 along, f1 = zeta f0 across (upper strings slack) carries the
    # forces of tbar_two_load_forces; its bars weigh the bar part of (3.13)
    alpha, zeta = math.radians(20.0), 0.1
    F = tb.tbar_two_load_forces(alpha, 1.0, zeta)
    assert F.axial == pytest.approx(1 + zeta / (2 * math.tan(alpha)), rel=1e-15)
    assert (F.radial, F.upper_string, F.reaction) == (zeta, 0.0, zeta / 2)
    bars = 2 * bar_mass_buckling(F.axial, 0.5) + 2 * bar_mass_buckling(F.radial,
                                                                         0.5 * math.tan(alpha))
    mu = tb.tbar_two_load_bar_mass_ratio(alpha, zeta)
    assert bars / STEEL.c_bar == pytest.approx(mu, rel=1e-14)
    t = math.tan(alpha)
    assert mu == pytest.approx(0.5 * (math.sqrt(1 + zeta / (2 * t)) + t * t * math.sqrt(zeta)))
    # zeta = 0: the axial bars alone, 1/2 (the radial bars have no load in this case)
    assert tb.tbar_two_load_bar_mass_ratio(alpha, 0.0) == 0.5
    # sized also for the prestress case, the radial bars need max(zeta, tan alpha) f0
    assert tb.tbar_two_load_bar_mass_ratio(alpha, 0.0, with_prestress=True) == pytest.approx(
        tb.tbar_unit_mass_ratio(alpha), rel=1e-14)


def test_eq_3_14_3_15_and_string_sum_book_lines_1663_1689():
    alphas = np.radians([30.0, 20.0, 10.0])
    p = tb.tbar_mass_parts(3, alphas, 0.01)
    assert p.axial == 2.0**-3                                         # (3.14)
    t = np.tan(alphas)
    assert p.radial == pytest.approx(np.sum(t**2.5 / 2.0 ** np.arange(1, 4)), rel=1e-14)  # (3.15)
    assert p.strings == pytest.approx(0.01 * np.sum(1 + t**2), rel=1e-14)
    assert p.total == pytest.approx(p.axial + p.radial + p.strings, rel=1e-15)  # (3.16)


def test_eq_3_16_from_built_members_book_line_1691():
    # each member of the built T-Bar sized by the force (3.16) assumes: c_b l^2 sqrt(f) for the
    # bars, c_s s t for the strings, over m(l0) = c_b l0^2 sqrt(f)
    alphas, f, ell0 = np.radians([25.0, 35.0, 15.0, 40.0]), 4.0, 2.0
    eps = epsilon(f, ell0)
    total = 0.0
    for i in range(1, 5):         # level i: the unloaded unit of length l_(i-1), 2^(i-1) copies
        unit = tbar(1, alphas[i - 1], length=ell0 * 2.0 ** (1 - i), f=f, case="unloaded")
        force = np.abs(unit.member_forces)
        total += 2 ** (i - 1) * (np.sum(bar_mass_buckling(force[:2], unit.lengths[:2]))
                                 + np.sum(string_mass(force[4:], unit.lengths[4:])))
    total += 2**4 * bar_mass_buckling(f, ell0 / 16)
    m0 = bar_mass_buckling(f, ell0)
    assert total / m0 == pytest.approx(tb.tbar_mass_ratio(4, alphas, eps), rel=1e-13)


def test_eq_3_17_constant_angle_and_45_deg_book_line_1697():
    n = np.arange(1, 30)
    t = math.tan(math.radians(30.0))
    expected = 2.0**-n + t**2.5 * (1 - 2.0**-n) + n * 0.05 * (1 + t * t)
    np.testing.assert_allclose(tb.tbar_mass_ratio(n, math.radians(30.0), 0.05), expected,
                               rtol=1e-14)
    # (3.17) is (3.16) with alpha_i = alpha
    assert tb.tbar_mass_ratio(7, math.radians(30.0), 0.05) == pytest.approx(
        tb.tbar_mass_ratio(7, np.full(7, math.radians(30.0)), 0.05), rel=1e-14)
    # eps = 0: mu_n < 1 for all n iff alpha < 45 deg (book line 1713)
    assert np.all(tb.tbar_mass_ratio(n, math.radians(44.9), 0.0) < 1)
    assert np.all(tb.tbar_mass_ratio(n, math.radians(45.1), 0.0) > 1)


def test_eq_3_18_3_19_geometric_sums_book_lines_1704_1708():
    n = 12
    assert sum(0.5**i for i in range(1, n + 1)) == pytest.approx(1 - 2.0**-n, rel=1e-15)
    beta, m = 0.3, 2
    assert sum(beta**i for i in range(m, n + 1)) == pytest.approx(
        (beta**m - beta ** (n + 1)) / (1 - beta), rel=1e-14)


def test_example_3_3_book_line_1726():
    # mu_6 = 0.0528 (3 digits)
    assert tb.tbar_mass_ratio(6, ALPHA, EPS) == pytest.approx(0.0528, abs=5e-5)
    # ERRATA 9: "q = 190 components" counts the bars; the built structure has 442 members,
    # which the printed sum 2^n + sum(2^i + 2^(i+1)) gives, not 3 (2^n) - 2
    counts = tb.tbar_member_counts(6)
    assert counts["bars"] == 190 == 3 * 2**6 - 2
    assert counts["members"] == 442 == 2**6 + sum(2**i + 2 ** (i + 1) for i in range(1, 7))
    s = tbar(6, ALPHA)
    assert (s.n_bars, s.n_members) == (190, 442)


def test_example_3_4_and_eq_3_20_3_21_book_lines_1717_1730():
    c = tb.tbar_optimal_complexity(ALPHA, EPS)
    # (3.20): 2^n* = ln 2 (1 - tan^(5/2)) / ((1 + tan^2) eps) = 632.0
    assert 2.0**c.continuous == pytest.approx(math.log(2) * (1 - TAN**2.5) / (1.0625 * EPS),
                                              rel=1e-14)
    assert c.floor == 9                                                # (3.21)
    curve = tb.tbar_complexity(ALPHA, EPS)
    assert curve.optimal_n == 9                                        # integer search agrees
    assert curve.optimal_mass_ratio == pytest.approx(0.0427, abs=5e-5)
    assert curve.at(9) < curve.at(10) < curve.at(11)
    assert c.mass_ratio < curve.optimal_mass_ratio                     # continuous lower bound


def test_eq_3_21_floor_can_miss_the_integer_optimum():
    # the stationary point's floor is not always the integer argmin: find a case where the
    # ceiling is better; the search returns it
    for deg in np.linspace(5, 40, 36):
        for eps in (1e-3, 3e-3, 0.01, 0.03):
            c = tb.tbar_optimal_complexity(math.radians(deg), eps)
            curve = tb.tbar_complexity(math.radians(deg), eps)
            assert curve.optimal_n in (max(c.floor, 1), c.floor + 1)
            assert curve.optimal_mass_ratio == pytest.approx(
                min(curve.at(max(c.floor, 1)), curve.at(c.floor + 1)), rel=1e-15)
    ceil_cases = [(deg, eps) for deg in np.linspace(5, 40, 36) for eps in (1e-3, 0.01)
                  if tb.tbar_complexity(math.radians(deg), eps).optimal_n
                  == tb.tbar_optimal_complexity(math.radians(deg), eps).floor + 1]
    assert ceil_cases, "the floor of (3.21) was always optimal in this range"


def test_eq_3_22_levels_book_line_1745():
    # Fig. 3.10: l0/w = 2.3 -> k = 2; Example 3.6: l0/w = 10 -> k = 4
    assert tb.constant_width_levels(2.3) == 2
    assert tb.constant_width_levels(10.0) == 4
    assert tb.constant_width_levels(8.0) == 4
    alphas, k = tb.constant_width_angles(6, 10.0, 1.0)
    assert k == 4 and np.tan(alphas[k - 1]) <= 1 < 2 * np.tan(alphas[k - 1])


@pytest.mark.parametrize("aspect", [2.3, 5.0, 10.0, 37.0])
def test_eq_3_23_closed_form_equals_3_16_book_line_1758(aspect):
    # phi(n, k) sums (3.16) with the angles of (3.22)
    for n in range(1, 12):
        alphas, _ = tb.constant_width_angles(n, aspect, 1.0)
        assert tb.constant_width_mass_ratio(n, aspect, 0.003) == pytest.approx(
            tb.tbar_mass_ratio(n, alphas, 0.003), rel=1e-13)
        # phi(n, n): every level on the boundary (angles beyond 45 deg allowed)
        tan = 2.0 ** np.arange(n) / aspect
        assert tb.constant_width_mass_ratio(n, aspect, 0.003, capped=False) == pytest.approx(
            tb.tbar_mass_ratio(n, np.arctan(tan), 0.003), rel=1e-13)


def test_example_3_5_optimum_n_9_book_line_1764():
    # eps = 0.001: the minimum is at n* = 9 for these aspect ratios (Fig. 3.11); n = 5 costs
    # little more: under 0.03 m(l0)
    for aspect in (2.3, 5.0, 10.0, 50.0):
        curve = tb.constant_width_complexity(aspect, 1e-3)
        assert curve.optimal_n == 9
        assert curve.at(5) - curve.optimal_mass_ratio < 0.03
        # the two curves coincide up to n = k and split after it
        k = tb.constant_width_levels(aspect)
        dashed = tb.constant_width_mass_ratio(curve.n, aspect, 1e-3, capped=False)
        np.testing.assert_array_equal(curve.mass_ratio[:k], dashed[:k])
        assert np.all(curve.mass_ratio[k:] < dashed[k:])


def test_example_3_6_local_is_not_global_book_line_1774():
    # l0/w = 10, k = 4 for every eps
    red = tb.constant_width_complexity(10.0, 0.05)
    assert red.optimal_n == 3 and list(red.local_minima) == [3]       # zero slope, global
    green = tb.constant_width_complexity(10.0, 0.02)
    assert 3 in green.local_minima                                    # zero slope, local only
    assert green.optimal_n == 5 and list(green.local_minima) == [3, 5]
    assert green.at(3) > green.at(5)


def test_example_3_7_limit_without_strings_book_line_1782():
    # eps = 0: phi decreases in n towards the limit, which carries z^-5 (ERRATA 10)
    aspect = 10.0
    z = math.sqrt(aspect)
    k = tb.constant_width_levels(aspect)
    printed = (2 ** (1.5 * k) - 1) / (2 * (2**1.5 - 1)) + 2.0**-k
    assert printed == pytest.approx(17.29, abs=5e-3)          # as printed: above the bar itself
    limit = tb.constant_width_bar_limit(aspect)
    assert limit == pytest.approx(printed * z**-5, rel=1e-15)
    mu = tb.constant_width_mass_ratio(np.arange(1, 41), aspect, 0.0)
    assert np.all(np.diff(mu) < 0)
    # the remaining gap is 2^-40 (1 - z^-5)
    assert mu[-1] - limit == pytest.approx(2.0**-40 * (1 - z**-5), rel=1e-3)


def test_example_3_8_book_line_1790():
    curve = tb.constant_width_complexity(10.0, 0.02)
    assert (curve.optimal_n, tb.constant_width_levels(10.0)) == (5, 4)
    s = tbar(5, tb.constant_width_angles(5, 10.0, 1.0)[0], length=10.0)
    assert np.abs(s.nodes[1]).max() == pytest.approx(0.5, rel=1e-13)   # Fig. 3.13: width w = 1


def test_eq_3_24_to_3_26_yield_limit_book_line_1814():
    f, ell0 = 1.0, 1.0
    n2 = tb.tbar_yield_limit(f, ell0)
    # (3.24) = sqrt of (3.25) at n**
    r2_yield = f / (math.pi * STEEL.yield_strength)
    r4_buckle = 4 * f * ell0**2 / (2 ** (2 * n2) * math.pi**3 * STEEL.youngs_modulus)
    assert r2_yield == pytest.approx(math.sqrt(r4_buckle), rel=1e-13)
    # second form of (3.26): (rho_s/sigma_s) / (rho_b/sigma_b) / eps, = 1/eps for one material
    assert 2.0**n2 == pytest.approx(1 / epsilon(f, ell0), rel=1e-13)
    # scaling: f^(-1/2) and l0
    assert 2.0 ** tb.tbar_yield_limit(16.0, 3.0) == pytest.approx(2.0**n2 * 3 / 4, rel=1e-13)


def test_example_3_9_book_line_1825():
    # (3.26) for steel, l0 = 1 m, f = 1 N: n** = 10.74 (ERRATA 11); the book prints
    # 2^n** = 232.9 f^(-1/4), n** = 7.86 - 0.36 ln f, "7 iterations", which (3.26) cannot give
    n2 = tb.tbar_yield_limit(1.0, 1.0)
    assert n2 == pytest.approx(10.74, abs=5e-3)
    assert math.log2(232.9) == pytest.approx(7.86, abs=5e-3)     # the printed value, for record
    assert abs(n2 - 7.86) > 2.8
    # the axial bar l_n buckles below n**, yields above: compare the two radii
    for n, buckles in ((10, True), (11, False)):
        ell = 2.0**-n
        r_buckle = (4 * ell**2 / (math.pi**3 * STEEL.youngs_modulus)) ** 0.25
        r_yield = math.sqrt(1 / (math.pi * STEEL.yield_strength))
        assert (r_buckle > r_yield) is buckles
    # the optimal complexity is the smaller of the buckling optimum and n** (book line 1821):
    # Example 3.4's n* = 9 at f = 2.942 N stays (n** = 9.97); a heavier load caps it
    curve = tb.tbar_complexity(ALPHA, EPS, yield_limit=tb.tbar_yield_limit(2.942))
    assert (curve.optimal_n, curve.limit_n) == (9, 9)
    capped = tb.tbar_complexity(ALPHA, EPS, yield_limit=7.5)
    assert (capped.optimal_n, capped.limit_n) == (7, 7)
    assert "n** = 7.5" in capped.limit_reason


def test_eq_3_27_printed_and_consistent_book_lines_1848_1858():
    alphas, eps = np.radians([20.0, 30.0]), 0.01
    t = np.tan(alphas)
    for N in (3, 4, 6):
        printed = tb.tbar_mass_ratio(2, alphas, eps, N=N, printed=True)
        assert printed == pytest.approx(
            0.25 + N / 2 * np.sum(t**2.5 / [2, 4]) + N / 2 * eps * np.sum(1 + t**2), rel=1e-14)
        consistent = tb.tbar_mass_ratio(2, alphas, eps, N=N)
        assert consistent == pytest.approx(
            0.25 + math.sqrt(N / 2) * np.sum(t**2.5 / [2, 4]) + eps * np.sum(1 + t**2),
            rel=1e-14)
    # N = 2: both are (3.16)
    assert tb.tbar_mass_ratio(2, alphas, eps, N=2, printed=True) == tb.tbar_mass_ratio(
        2, alphas, eps)


def test_eq_3_28_angle_limits_book_line_1858():
    # printed: tan alpha < (2/N)^(2/5), 40.374 deg for N = 3, "at least 4.63 deg smaller"
    printed = math.degrees(tb.tbar_angle_limit(3, printed=True))
    assert printed == pytest.approx(40.374, abs=5e-4)
    assert 45 - printed == pytest.approx(4.63, abs=5e-3)
    # force-consistent (ERRATA 12): tan alpha < (2/N)^(1/5), 42.68 deg
    assert math.degrees(tb.tbar_angle_limit(3)) == pytest.approx(42.68, abs=5e-3)
    n = np.arange(1, 20)
    t = math.tan(math.radians(25.0))
    np.testing.assert_allclose(          # (3.28) as printed
        tb.tbar_mass_ratio(n, math.radians(25.0), 0.05, N=3, printed=True),
        2.0**-n + 1.5 * t**2.5 * (1 - 2.0**-n) + 1.5 * n * 0.05 * (1 + t * t), rtol=1e-14)


@pytest.mark.parametrize("printed", [True, False])
@pytest.mark.parametrize("N", [2, 3, 4])
def test_eq_3_29_3_30_and_mu_star_book_lines_1863_1872(N, printed):
    alpha, eps = math.radians(20.0), 0.01
    c = tb.tbar_optimal_complexity(alpha, eps, N=N, printed=printed)
    t = math.tan(alpha)
    if printed:     # (3.30) as printed
        assert 2.0**c.continuous == pytest.approx(
            2 * math.log(2) * (1 - N / 2 * t**2.5) / (eps * N * (1 + t * t)), rel=1e-13)
        # mu_n* after (3.30), book line 1872 (its exponents read as tan^(5/2) alpha)
        assert c.mass_ratio == pytest.approx(
            N / 2 * t**2.5 + eps * N * (1 + t * t) / (2 * math.log(2))
            * (1 + math.log(2.0**c.continuous)), rel=1e-13)
    # the stationary point: mu at n* +- h is above mu(n*), and mu(n*) is the formula's value
    a, b = (N / 2, N / 2) if printed else (math.sqrt(N / 2), 1.0)

    def mu(x: float) -> float:
        return 2.0**-x + a * t**2.5 * (1 - 2.0**-x) + b * x * eps * (1 + t * t)

    assert mu(c.continuous) == pytest.approx(c.mass_ratio, rel=1e-13)
    h = 1e-3
    assert mu(c.continuous - h) > mu(c.continuous) < mu(c.continuous + h)
    # and the integer search agrees with the floor or ceiling
    curve = tb.tbar_complexity(alpha, eps, N=N, printed=printed)
    assert curve.optimal_n in (c.floor, c.floor + 1)
