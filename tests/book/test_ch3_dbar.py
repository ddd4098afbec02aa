"""Chapter 3, Secs. 3.1.1, 3.3 and 3.4: the D-Bar, its self-similar rule and USS columns.

Each test cites the book line of the number it reproduces
(/work/shared/book/000_3ffd2cce26bca385.txt); values recomputed here.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from tenseg import STEEL
from tenseg.design.dbar import (
    dbar_angle_limit,
    dbar_complexity,
    dbar_mass_ratio,
    dbar_optimal_complexity,
    dbar_unit_mass_ratio,
    dbar_yield_limit,
    dbar_yield_volume,
)
from tenseg.design.selfsimilar import (
    box_column_bar_mass,
    two_bar_column_units,
    uss_complexity,
    uss_stationary_units,
)
from tenseg.materials import epsilon

DEG = math.pi / 180


def test_eq_3_5_dbar_yield_volume_is_at_least_one():
    # (3.5), book line 1510: J-hat = 1 + 2 tan^2 a + 2 t-hat / cos^2 a >= 1
    a = np.radians([5.0, 20.0, 40.0])
    for t in (0.0, 0.3):
        J = dbar_yield_volume(a, t)
        np.testing.assert_allclose(J, 1 + 2 * np.tan(a) ** 2 + 2 * t / np.cos(a) ** 2,
                                   rtol=1e-15)
        assert np.all(J >= 1)
    # from the members (3.5): 4 l1 f1 + 2 s_v1 t_v1 + 2 s1 t1 over l0 f0, l0 = f0 = 1
    a, t = 0.4, 0.25
    l1, f1 = 1 / (2 * math.cos(a)), (1 + t) / (2 * math.cos(a))
    J = 4 * l1 * f1 + 2 * (l1 * math.sin(a)) * (2 * math.sin(a) * f1) + 2 * 0.5 * t
    assert dbar_yield_volume(a, t) == pytest.approx(J, rel=1e-15)


def test_eq_3_35_angle_limit_29_477_deg():
    # book line 1910: sqrt(2) cos^(5/2) a > 1 iff a < 29.477 deg (the book prints 3 decimals)
    assert math.degrees(dbar_angle_limit(2)) == pytest.approx(29.477, abs=5e-4)
    assert dbar_unit_mass_ratio(dbar_angle_limit(2)) == pytest.approx(1.0, rel=1e-14)
    # lower bound 1/sqrt(2) as alpha -> 0 (book line 1908)
    assert dbar_unit_mass_ratio(1e-8) == pytest.approx(1 / math.sqrt(2), rel=1e-12)


def test_example_3_10_mu_1():
    # Example 3.10 (book line 1941): steel, f = 2.942 l0^2 gives eps = 0.001; alpha = 10 deg:
    # (3.37) gives mu_1 = 0.7357 (the book prints "0.73", truncated)
    eps = epsilon(2.942, 1.0, bars=STEEL)
    assert eps == pytest.approx(0.001, rel=2e-4)  # 2.942 is rounded to 4 digits
    mu = dbar_unit_mass_ratio(10 * DEG, eps)
    assert mu == pytest.approx(0.7357, abs=5e-5)
    assert mu == pytest.approx((2 * math.cos(10 * DEG) ** 5) ** -0.5
                               + 0.001 * (1 + math.tan(10 * DEG) ** 2), rel=2e-7)


def test_eq_3_41_closed_form_equals_the_sum_3_40():
    # (3.41), book line 1975: the geometric sum of (3.40) at a constant angle
    a, eps = 17 * DEG, 0.03
    for n in range(0, 8):
        bars = 2 ** (2 * n) * (2 * math.cos(a)) ** (-5 * n / 2)
        strings = eps * sum(2 ** (2 * i - 2) * (1 + math.tan(a) ** 2)
                            * (2 * math.cos(a)) ** (-2 * (i - 1)) for i in range(1, n + 1))
        assert dbar_mass_ratio(n, a, eps) == pytest.approx(bars + strings, rel=1e-13)


@pytest.mark.parametrize(("alpha_deg", "continuous", "printed_n"),
                         [(10.0, 5.3222, 4), (20.0, 4.0544, 4), (25.0, 2.0266, 3)])
def test_example_3_12_optimal_complexity(alpha_deg, continuous, printed_n):
    # Example 3.12 (book line 2010): eps = 0.05; the book prints n* = 4, 4, 3 for 10, 20, 25 deg.
    # (3.42)-(3.43) with sin^2 in the denominator (ERRATA 13) give 5.32, 4.05, 2.03 -> 5, 4, 2,
    # and the integer search of (3.41) agrees: 5, 4, 2.  The printed values are not reproduced
    # (no eps gives 4, 4, 3 together).
    a = alpha_deg * DEG
    star = dbar_optimal_complexity(a, 0.05)
    assert star.continuous == pytest.approx(continuous, abs=5e-5)
    curve = dbar_complexity(a, 0.05)
    assert curve.optimal_n == star.floor
    assert curve.optimal_n != printed_n or alpha_deg == 20.0
    # the printed (3.42) (sin^2 in the numerator) is far off: 26.0, 17.7, 13.6
    printed = dbar_optimal_complexity(a, 0.05, printed=True).continuous
    assert printed > 3 * star.continuous


def test_eq_3_42_is_the_stationary_point_of_3_41():
    # ERRATA 13: with sin^2(alpha) in the denominator (3.42) zeroes d mu_n / dn of (3.41)
    for a, eps in ((10 * DEG, 0.05), (15 * DEG, 0.001), (25 * DEG, 0.01)):
        n = dbar_optimal_complexity(a, eps).continuous
        c, s2 = math.cos(a), math.sin(a) ** 2
        d = (0.5 * math.log(1 / (2 * c**5)) * (2 * c**5) ** (-n / 2)
             - 2 * eps * math.log(c) * c ** (-2 * n) / s2)
        assert abs(d) < 1e-12


def test_example_3_14_yield_order():
    # Example 3.14 (book line 2030): steel, alpha = pi/18, l0^2 / f = 1: (3.45) n = 21.97 ("22")
    n = dbar_yield_limit(math.pi / 18, 1.0, 1.0, material=STEEL)
    assert n == pytest.approx(21.974, abs=5e-4)
    assert round(n) == 22
    # (3.44): (2 cos a)^n = 4 sigma^2 / (pi E) l0^2 / f
    assert (2 * math.cos(math.pi / 18)) ** n == pytest.approx(
        4 * STEEL.yield_strength**2 / (math.pi * STEEL.youngs_modulus), rel=1e-12)


def test_yield_limit_caps_the_optimum():
    # Sec. 3.3.3: "the optimal complexity is the smaller of the buckling optimum and the yield
    # limit"; one material: (2 cos a)^n = eps^-2
    a, eps = 10 * DEG, 0.001
    n_y = dbar_yield_limit(a, 2.942, 1.0)
    assert (2 * math.cos(a)) ** n_y == pytest.approx(epsilon(2.942, 1.0) ** -2, rel=1e-12)
    free = dbar_complexity(a, eps, n_max=40)
    capped = dbar_complexity(a, eps, n_max=40, yield_limit=10.5)
    assert free.optimal_n == 17 and capped.optimal_n == 10
    assert capped.limit_n == 10 and "(3.44)" in capped.limit_reason


def test_eq_3_47_three_dimensional_unit_and_19_25_deg():
    # (3.47), book line 2062, and "4 cos^5 a > 3, or a < 19.25 deg" (book line 2070)
    a, eps = 12 * DEG, 0.002
    assert dbar_unit_mass_ratio(a, eps, N=3) == pytest.approx(
        math.sqrt(3 / (4 * math.cos(a) ** 5)) + eps * (1 + math.tan(a) ** 2), rel=1e-15)
    assert math.degrees(dbar_angle_limit(3)) == pytest.approx(19.25, abs=5e-3)
    assert 4 * math.cos(dbar_angle_limit(3)) ** 5 == pytest.approx(3.0, rel=1e-14)
    # the planar case "required only alpha < 29.48 deg" (book line 2070)
    assert math.degrees(dbar_angle_limit(2)) == pytest.approx(29.48, abs=5e-3)
    # (3.46): the string part does not depend on N
    for n in (1, 3, 6):
        d = dbar_mass_ratio(n, a, eps, N=3) - dbar_mass_ratio(n, a, eps, N=2)
        assert d == pytest.approx(dbar_mass_ratio(n, a, 0.0, N=3)
                                  - dbar_mass_ratio(n, a, 0.0, N=2), rel=1e-12)


def test_eq_3_48_box_column_optimum_and_the_book_mass():
    # (3.48), book line 2103: n = (l0 / w) sqrt(2/3) zeroes the slope of the bar mass printed
    # on book line 2099, m = 2 n c_b [w^2 + (l0/n)^2] {f^2 [1 + (n w / l0)^2]}^(1/4)
    def printed(k, aspect, w=1.0, f=1.0):  # the printed expression, real k
        l0 = aspect * w
        return 2 * k * STEEL.c_bar * (w**2 + (l0 / k) ** 2) * (f**2 * (1 + (k * w / l0) ** 2)) \
            ** 0.25

    for aspect in (2.0, 5.0, 12.0):
        n = uss_stationary_units(aspect)
        assert n == pytest.approx(aspect * math.sqrt(2 / 3), rel=1e-15)
        h = 1e-5 * n
        slope = (printed(n + h, aspect) - printed(n - h, aspect)) / (2 * h)
        assert abs(slope) < 1e-8 * printed(n, aspect)
        k = np.arange(1, 20)
        # exact arithmetic apart from rounding: the same expression
        np.testing.assert_allclose(box_column_bar_mass(k, aspect, 1.0), printed(k, aspect),
                                   rtol=1e-14)


def test_chapter_1_two_bar_unit_column_is_eq_3_48():
    # Chapter 1, Fig. 1.38 (book line 474): p = closest integer to (L/D) sqrt(2/3) -- (3.48)
    assert two_bar_column_units(10.0, 1.0) == round(10 * math.sqrt(2 / 3)) == 8
    # the closest integer is not always the integer optimum of the bar mass: L/D = 1.8 gives
    # p = 1.47 -> 1, but two units are lighter (mu_1 = 1.3997, mu_2 = 1.3660)
    assert two_bar_column_units(1.8, 1.0) == 1
    curve = uss_complexity(1.8, 0.0)
    assert curve.optimal_n == 2
    assert curve.at(1) == pytest.approx(1.3997, abs=5e-5)
    assert curve.at(2) == pytest.approx(1.3660, abs=5e-5)


@pytest.mark.parametrize("n", [3, 4, 5, 6])
def test_example_3_11_dbars_of_fig_3_17(n):
    # Example 3.11 (book line 2006): the D-Bars of order n = 3, 4, 5, 6 of Fig. 3.17.  The book
    # shows them only as pictures; built, solved in their n + 1 design cases and sized, each
    # weighs mu_n m(l0) of (3.41), and has 2^(2n) bars (the bars of level n, Sec. 3.3.2).
    from tenseg.design import verify_design
    from tenseg.topologies import dbar

    check = verify_design("dbar", n=n, alpha_deg=15.0, eps=0.05)
    assert check.agrees and check.relative_difference < 1e-12
    assert check.closed_form == pytest.approx(
        dbar_mass_ratio(n, 15 * DEG, 0.05) * STEEL.c_bar * math.sqrt(check_load(0.05)),
        rel=1e-12)
    assert dbar(n, 15 * DEG).n_bars == 4**n


def check_load(eps: float) -> float:
    """f(l0) for eps on l0 = 1 m of steel, (3.11)."""
    from tenseg.materials import load_for_epsilon

    return load_for_epsilon(eps, 1.0)
