"""D-Bar closed forms (tenseg.design.dbar) against the book and the generated D-Bars."""

from __future__ import annotations

import math

import numpy as np
import pytest

from tenseg import STEEL, Material, StructureError
from tenseg.design.dbar import (
    _dbar_axial_strings,
    _dbar_cases,
    check_dbar,
    dbar_angle_limit,
    dbar_bar_force_ratio,
    dbar_complexity,
    dbar_design,
    dbar_mass_parts,
    dbar_mass_ratio,
    dbar_mass_ratio_levels,
    dbar_member_groups,
    dbar_optimal_complexity,
    dbar_unit_forces,
    dbar_unit_lengths,
    dbar_yield_limit,
    dbar_yield_volume,
)
from tenseg.design.sizing import size_members
from tenseg.design.verification import verify_design
from tenseg.materials import load_for_epsilon
from tenseg.topologies import dbar


def test_planar_unit_3_31_3_32_match_the_generated_unit():
    alpha, length, f = math.radians(15.0), 2.0, 1.5
    s = dbar(1, alpha, length=length, f=f, case="unloaded")
    L = dbar_unit_lengths(length, alpha)
    forces = dbar_unit_forces(alpha, f)
    # 4 bars; strings: 2 axial halves, then the 2 lateral strings to the centre
    np.testing.assert_allclose(s.bar_lengths, L.bar, rtol=1e-14)
    np.testing.assert_allclose(s.string_lengths[:2], L.axial, rtol=1e-14)
    np.testing.assert_allclose(s.string_lengths[2:], L.lateral, rtol=1e-14)
    force = np.abs(s.member_forces)
    np.testing.assert_allclose(force[:4], forces.bar, rtol=1e-13)
    np.testing.assert_allclose(force[4:6], forces.axial, rtol=1e-13)
    np.testing.assert_allclose(force[6:], forces.lateral, rtol=1e-13)
    # (3.31) and (3.32), book lines 1884-1886, with t(s_1) = f (unloaded, book line 1912)
    assert L.bar == pytest.approx(length / (2 * math.cos(alpha)), rel=1e-15)
    assert L.axial == pytest.approx(L.bar * math.cos(alpha), rel=1e-15)
    assert 2 * forces.bar * math.cos(alpha) == pytest.approx(forces.axial, rel=1e-15)
    assert forces.lateral == pytest.approx(2 * forces.bar * math.sin(alpha), rel=1e-15)
    assert dbar_unit_forces(alpha, f, case="loaded").axial == 0.0


@pytest.mark.parametrize("N", [3, 4, 6])
def test_spatial_unit_matches_the_generated_unit(N):
    alpha, length, f = math.radians(12.0), 1.0, 1.0
    s = dbar(1, alpha, N=N, length=length, f=f, case="unloaded")
    L = dbar_unit_lengths(length, alpha, N=N)
    forces = dbar_unit_forces(alpha, f, N=N)
    # 2N bars; strings: one axial string end to end (2 s_1), then the ring of N
    np.testing.assert_allclose(s.bar_lengths, L.bar, rtol=1e-14)
    assert s.string_lengths[0] == pytest.approx(2 * L.axial, rel=1e-14)
    np.testing.assert_allclose(s.string_lengths[1:], L.lateral, rtol=1e-13)
    force = np.abs(s.member_forces)
    np.testing.assert_allclose(force[:2 * N], forces.bar, rtol=1e-13)
    np.testing.assert_allclose(force[2 * N + 1:], forces.lateral, rtol=1e-13)
    assert forces.bar == pytest.approx(f / (N * math.cos(alpha)), rel=1e-15)


def test_errata_14_agrees_with_the_printed_form_for_three_bars():
    # Sec. 3.3.4, book line 2044: s_v1 = 2 l0 cos(pi/(2N)) sin(alpha) / (2 cos alpha) and
    # t(s_v1) = f(l_1) sin(alpha) / cos(pi/(2N)); the built unit has sin(pi/N) (ERRATA 14)
    alpha, l0 = 0.2, 1.0
    for N, same in ((3, True), (4, False), (5, False)):
        printed = 2 * l0 * math.cos(math.pi / (2 * N)) * math.sin(alpha) / (2 * math.cos(alpha))
        assert math.isclose(dbar_unit_lengths(l0, alpha, N=N).lateral, printed,
                            rel_tol=1e-14) is same
        f = dbar_unit_forces(alpha, 1.0, N=N)
        assert math.isclose(f.lateral, f.bar * math.sin(alpha) / math.cos(math.pi / (2 * N)),
                            rel_tol=1e-14) is same


@pytest.mark.parametrize("N", [2, 3])
def test_bar_force_3_38_matches_the_last_level(N):
    alphas = np.radians([20.0, 12.0, 8.0])
    s = dbar(3, alphas, N=N, f=2.0)
    ratio = dbar_bar_force_ratio(alphas, N=N)
    np.testing.assert_allclose(-s.member_forces[:s.n_bars] / 2.0, ratio, rtol=1e-12)
    # (3.38), book line 1950, printed for N = 2
    assert ratio == pytest.approx(1 / np.prod(N * np.cos(alphas)), rel=1e-15)


def test_bad_input():
    with pytest.raises(StructureError, match="alpha must be"):
        dbar_unit_lengths(1.0, 0.0)
    with pytest.raises(StructureError, match="f must be positive"):
        dbar_unit_forces(0.3, -1.0)
    with pytest.raises(StructureError, match=r"f\[1\]"):
        dbar_unit_forces(0.3, [1.0, np.nan])
    with pytest.raises(StructureError, match="N must be an integer >= 2"):
        dbar_bar_force_ratio([0.1], N=1)
    with pytest.raises(StructureError, match=r"alphas\[1\]"):
        dbar_bar_force_ratio([0.1, 2.0])


# ---- mass, complexity, design and cross-validation (Secs. 3.3.1-3.3.4) ----



@pytest.mark.parametrize("n", range(1, 7))
def test_planar_dbar_cross_validation(n):
    # generate, solve the loaded case and one prestress case per level, size, sum: (3.41)
    # exact arithmetic apart from rounding, so 1e-9 holds with a wide margin
    c = check_dbar(n=n, alpha_deg=15.0, eps=0.05)
    assert c.agrees and c.relative_difference < 1e-12
    assert c.cases == n + 1 and max(c.residuals) < 1e-12


@pytest.mark.parametrize(("N", "n_top"), [(3, 5), (4, 4), (5, 4)])
def test_spatial_dbar_cross_validation(N, n_top):
    # (3.46) with the ring strings of ERRATA 14, N = 3, 4, 5
    for n in range(1, n_top + 1):
        c = check_dbar(n=n, alpha_deg=12.0, eps=0.01, N=N)
        assert c.agrees and c.relative_difference < 1e-12, (N, n, c.summary())


def test_variable_angles_cross_validate_3_40():
    c = check_dbar(n=3, alpha_deg=[20.0, 12.0, 8.0], eps=0.02)
    assert c.agrees and c.relative_difference < 1e-12
    c3 = check_dbar(n=2, alpha_deg=[14.0, 9.0], eps=0.02, N=3)
    assert c3.agrees and c3.relative_difference < 1e-12
    # constant angles: (3.40) reduces to (3.41)
    assert dbar_mass_ratio_levels([0.2] * 4, 0.03) == pytest.approx(
        dbar_mass_ratio(4, 0.2, 0.03), rel=1e-13)


def test_the_generator_cases_alone_leave_deeper_axial_strings_unsized():
    # with only the loaded and the level-1 unloaded case, the axial strings of levels >= 2 carry
    # nothing; the built structure is then lighter than (3.41) by
    # eps sum_{i=2}^n sec^(2(i-1)) alpha m(l0): the book sizes them by their own unit's prestress
    n, a, eps = 4, math.radians(15.0), 0.05
    f = load_for_epsilon(eps, 1.0)
    s = dbar(n, a, f=f)
    two = size_members(s, cases=[s, dbar(n, a, f=f, case="unloaded")])
    m0 = STEEL.c_bar * math.sqrt(f)
    missing = eps * sum(math.cos(a) ** (-2 * (i - 1)) for i in range(2, n + 1)) * m0
    closed = dbar_mass_ratio(n, a, eps) * m0
    assert closed - two.total_mass == pytest.approx(missing, rel=1e-10)
    assert (closed - two.total_mass) / closed == pytest.approx(0.2915, abs=5e-5)


def test_axial_string_bookkeeping_matches_the_generator():
    for N, n in ((2, 3), (3, 2)):
        a = math.radians(14.0)
        s = dbar(n, a, N=N)
        ell = 1.0
        for idx in _dbar_axial_strings(n, N):
            # level i + 1 axial strings: s_i = l_{i-1} / 2 (planar halves), 2 s_i in space
            expected = ell / 2 if N == 2 else ell
            np.testing.assert_allclose(s.lengths[idx], expected, rtol=1e-13)
            assert not s.is_bar[idx].any()
            ell /= 2 * math.cos(a)


def test_cases_are_equilibria_with_the_book_forces():
    n, a, f = 3, math.radians(15.0), 2.0
    s = dbar(n, a, f=f)
    cases = _dbar_cases(s, n, np.full(n, a), 2, f)
    loaded = cases[0].force
    # loaded: last-level bars carry f / (2 cos a)^n (3.38); axial strings slack
    np.testing.assert_allclose(-loaded[:s.n_bars], f / (2 * math.cos(a)) ** n, rtol=1e-12)
    for i, case in enumerate(cases[1:]):
        idx = _dbar_axial_strings(n, 2)[i]
        np.testing.assert_allclose(case.force[idx], f / (2 * math.cos(a)) ** i, rtol=1e-12)
        # the prestressed units' bars carry their loaded force; nothing pushes a string
        np.testing.assert_allclose(case.force[:s.n_bars], loaded[:s.n_bars], rtol=1e-10)
        assert case.compressed_strings.size == 0


def test_mass_parts_and_limits():
    a = math.radians(15.0)
    p = dbar_mass_parts(np.arange(0, 5), a, 0.05)
    np.testing.assert_allclose(p.total, p.bars + p.strings, rtol=1e-15)
    assert p.total[0] == 1.0  # n = 0: the bar itself
    np.testing.assert_allclose(p.bars, (2 * math.cos(a) ** 5) ** (-np.arange(5) / 2), rtol=1e-14)
    assert dbar_angle_limit(4) == 0.0 and dbar_angle_limit(7) == 0.0
    # N >= 4: every D-Bar is heavier than the bar, so the optimum is n = 0
    assert dbar_complexity(math.radians(5.0), 0.01, N=4).optimal_n == 0
    # beyond the angle limit the planar optimum is n = 0 as well
    assert dbar_complexity(math.radians(35.0), 0.01).optimal_n == 0


def test_floor_of_3_43_can_miss_the_integer_optimum():
    # alpha = 15 deg, eps = 0.05: n* = 4.90, floor 4, but mu_5 < mu_4 -- the search finds 5
    a = math.radians(15.0)
    star = dbar_optimal_complexity(a, 0.05)
    assert star.floor == 4
    curve = dbar_complexity(a, 0.05)
    assert curve.optimal_n == 5 and curve.at(5) < curve.at(4)


def test_member_groups_sum_to_the_closed_form():
    for N, n in ((2, 4), (3, 3), (5, 2)):
        a, eps = math.radians(11.0), 0.02
        f = load_for_epsilon(eps, 2.0)
        groups = dbar_member_groups(n, a, f, 2.0, N=N)
        total = sum(g.total_mass for g in groups)
        assert total == pytest.approx(dbar_mass_ratio(n, a, eps, N=N) * STEEL.c_bar * 4.0
                                      * math.sqrt(f), rel=1e-13)
        assert groups[-1].count == (2 * N) ** n and groups[-1].kind == "bar"


def test_dbar_design_defaults_and_structure():
    r = dbar_design()
    assert r.family == "dbar" and r.parameters["alpha_deg"] == 15.0 and r.parameters["eps"] == 0.05
    assert r.n == r.curve.optimal_n == 5
    assert r.mass_ratio == pytest.approx(r.curve.at(5), rel=1e-15)
    # the built, sized structure weighs what the groups (the closed form) say
    assert r.structure is not None and r.structure.n_bars == 4**5
    assert r.structure.total_mass == pytest.approx(r.total_mass, rel=1e-9)
    assert any("ERRATA 13" in note for note in r.notes)
    # a given order, a 3-D design, no build
    r3 = dbar_design(n=2, N=3, alpha_deg=12.0, build=False)
    assert r3.n == 2 and r3.structure is None
    assert r3.mass_ratio == pytest.approx(dbar_mass_ratio(2, math.radians(12.0), 0.05, N=3))
    assert any("ERRATA 14" in note for note in r3.notes)
    # past the angle limit: the bar itself is the optimum
    r0 = dbar_design(alpha_deg=35.0)
    assert r0.n == 0 and r0.structure is None and r0.mass_ratio == 1.0
    # a small eps: the optimum is limited by yield only when it lies beyond (3.44)
    ry = dbar_design(alpha_deg=10.0, eps=0.001, build=False)
    assert ry.n == 17 and ry.curve.limit_n == 20
    assert ry.to_dict()["n"] == 17


def test_dbar_design_with_other_string_material():
    spectra = Material("spectra", density=970.0, youngs_modulus=1.1e11, yield_strength=3.0e9)
    # strong strings make f = (eps c_b l0 / c_s)^2 large: at eps = 0.05 the bars already yield
    with pytest.raises(StructureError, match="yield before they buckle"):
        dbar_design(n=3, strings=spectra)
    r = dbar_design(n=3, eps=0.005, strings=spectra)
    assert r.structure is not None
    assert r.structure.total_mass == pytest.approx(r.total_mass, rel=1e-9)


def test_verify_design_runs_the_dbar_check():
    c = verify_design("dbar", n=2, N=3, alpha_deg=10.0)
    assert c.family == "dbar" and c.agrees


def test_design_bad_input():
    with pytest.raises(StructureError, match=r"alpha_deg must be .* 0 < alpha_deg < 90"):
        dbar_design(alpha_deg=95.0)
    with pytest.raises(StructureError, match="eps must be positive"):
        dbar_design(eps=0.0)
    with pytest.raises(StructureError, match="n must be an integer from 1 to 200"):
        dbar_design(n=-1)
    with pytest.raises(StructureError, match="N must be an integer >= 2"):
        dbar_design(N=1)
    with pytest.raises(StructureError, match=r"material must be a tenseg\.Material"):
        dbar_design(material="steel")
    with pytest.raises(StructureError, match=r"alpha = 35 deg is outside \(0, 29.4773\) deg"):
        dbar_optimal_complexity(math.radians(35.0), 0.05)
    with pytest.raises(StructureError, match="N = 4: no bar angle"):
        dbar_optimal_complexity(0.1, 0.05, N=4)
    with pytest.raises(StructureError, match="n must be integers >= 0"):
        dbar_mass_ratio(np.array([1.5]), 0.2, 0.01)
    with pytest.raises(StructureError, match=r"alpha\[1\] = 90 deg is outside"):
        dbar_mass_ratio(2, [0.1, math.pi / 2], 0.01)
    with pytest.raises(StructureError, match=r"yield_limit = 0\.5"):
        dbar_complexity(0.2, 0.01, yield_limit=0.5)
    with pytest.raises(StructureError, match="t_hat must be"):
        dbar_yield_volume(0.2, -1.0)
    with pytest.raises(StructureError, match="f must be positive"):
        dbar_yield_limit(0.2, 0.0)
    with pytest.raises(StructureError, match="alpha_deg must be one angle or 3 angles"):
        check_dbar(n=3, alpha_deg=[10.0, 12.0])


@pytest.mark.slow
def test_spatial_dbar_of_order_6_cross_validates():
    # the acceptance's largest 3-D case: N = 3, n = 6 (83,980 members, 7 load cases) in seconds
    c = check_dbar(n=6, alpha_deg=12.0, eps=0.01, N=3)
    assert c.members == 83980 and c.cases == 7
    assert c.agrees and c.relative_difference < 1e-12
