"""Member sizing (tenseg.design.sizing) against (3.1)-(3.9) and Sec. 3.2.1."""

from __future__ import annotations

import math

import numpy as np
import pytest

from tenseg import STEEL, Material, StructureError
from tenseg.design import (
    bar_mass_buckling,
    bar_mass_yield,
    bar_radius_buckling,
    hollow_bar_mass,
    size_members,
    string_mass,
)
from tenseg.statics import solve_member_forces
from tenseg.topologies import planar_cross, tbar

ALU = Material("aluminium", density=2700.0, youngs_modulus=7.0e10, yield_strength=2.7e8)


def test_euler_radius_buckles_at_the_force():
    # (3.6), book line 1532: f = E pi^3 r^4 / (4 l^2); exact up to rounding
    f, ell = 123.0, 2.5
    r = bar_radius_buckling(f, ell, STEEL)
    assert STEEL.youngs_modulus * math.pi**3 * r**4 / (4 * ell**2) == pytest.approx(f, rel=1e-14)
    # (3.7): m = rho pi r^2 l = c_b l^2 sqrt(f)
    assert STEEL.density * math.pi * r**2 * ell == pytest.approx(bar_mass_buckling(f, ell),
                                                                 rel=1e-14)
    # (3.8): a tube r_i = xi r buckles at E pi^3 (r^4 - r_i^4) / (4 l^2)
    r = bar_radius_buckling(f, ell, STEEL, inner_ratio=0.8)
    ri = 0.8 * r
    assert STEEL.youngs_modulus * math.pi**3 * (r**4 - ri**4) / (4 * ell**2) == pytest.approx(
        f, rel=1e-14)


def test_string_and_yield_masses():
    # (3.1)-(3.2), book line 1481: m(s) = c_s s t; a bar sized by yield has (rho/sigma) l f
    assert string_mass(10.0, 3.0, STEEL) == pytest.approx(STEEL.density * 3.0 * 10.0
                                                         / STEEL.yield_strength, rel=1e-15)
    assert bar_mass_yield(10.0, 3.0, ALU) == pytest.approx(2700 * 3 * 10 / 2.7e8, rel=1e-15)
    np.testing.assert_allclose(string_mass([1.0, 2.0], 1.0), [STEEL.c_string, 2 * STEEL.c_string])


def test_hollow_mass_solves_the_quadratic_and_falls_with_the_inner_radius():
    # (3.9), book line 1538: m^2 + 2 pi rho l r_i^2 m - 4 rho^2 l^4 f / (pi E) = 0
    f, ell, ri = 50.0, 1.3, 0.01
    m = hollow_bar_mass(f, ell, ri)
    rho, E = STEEL.density, STEEL.youngs_modulus
    assert m**2 + 2 * math.pi * rho * ell * ri**2 * m == pytest.approx(
        4 * rho**2 * ell**4 * f / (math.pi * E), rel=1e-12)
    assert hollow_bar_mass(f, ell, 0.0) == pytest.approx(bar_mass_buckling(f, ell), rel=1e-15)
    masses = hollow_bar_mass(f, ell, np.array([0.0, 0.01, 0.1, 1.0, 10.0]))
    assert np.all(np.diff(masses) < 0) and masses[-1] < 1e-6 * masses[0]
    # a tube of that inner radius and the mass's outer radius buckles at f
    r = math.sqrt(m / (math.pi * rho * ell) + ri**2)
    assert E * math.pi**3 * (r**4 - ri**4) / (4 * ell**2) == pytest.approx(f, rel=1e-10)


def test_tbar_unit_mass_is_mu1_times_the_bar():
    # Sec. 3.2.1 (book line 1590): each member takes the larger of its loaded and unloaded
    # forces; the total is mu_1 m(l0) of (3.10) with eps = c_s sqrt(f) / (c_b l0)
    a, f, l0 = math.atan(0.25), 2.942, 1.0
    res = size_members(tbar(1, a, f=f, length=l0),
                       cases=[tbar(1, a, f=f), tbar(1, a, f=f, case="unloaded")])
    m0 = STEEL.c_bar * l0**2 * math.sqrt(f)
    eps = STEEL.c_string * math.sqrt(f) / (STEEL.c_bar * l0)
    mu1 = 0.5 * (0.25**2.5 + 1) + eps * (1 + 0.25**2)
    assert res.total_mass / m0 == pytest.approx(mu1, rel=1e-13)
    assert round(res.total_mass / m0, 3) == 0.517          # Example 3.1, book line 1624
    assert res.mode == ("buckling",) * 4 + ("yield",) * 4
    # radial bars sized by the unloaded case (1), axial bars by both (equal: first, 0)
    np.testing.assert_array_equal(res.governing_case, [1, 1, 0, 0, 1, 1, 1, 1])
    assert res.bar_mass + res.string_mass == pytest.approx(res.total_mass, rel=1e-15)


def test_rules_hollow_bars_and_two_materials():
    s = planar_cross(gamma=2.0)
    buck = size_members(s, bars="buckling")
    yld = size_members(s, bars="yield")
    both = size_members(s, bars="both")
    assert np.all(both.area >= np.maximum(buck.area, yld.area) * (1 - 1e-15))
    assert set(both.mode[:2]) <= {"buckling", "yield"}
    # a hollow bar of the same strength is lighter by sqrt((1 - xi^2) / (1 + xi^2))
    tube = size_members(s, inner_ratio=0.5)
    np.testing.assert_allclose(tube.mass[:2] / buck.mass[:2], math.sqrt(0.75 / 1.25), rtol=1e-14)
    np.testing.assert_allclose(tube.inner_radius[:2], 0.5 * tube.radius[:2], rtol=1e-15)
    two = size_members(s, STEEL, strings=ALU)
    np.testing.assert_allclose(two.mass[2:], ALU.c_string * s.member_forces[2:] * s.lengths[2:],
                               rtol=1e-14)


def test_apply_gives_a_structure_whose_mass_matches():
    s = planar_cross(gamma=2.0)
    res = size_members(s)
    sized = res.apply(s)
    assert sized.total_mass == pytest.approx(res.total_mass, rel=1e-13)
    np.testing.assert_allclose(sized.sections.radius, res.radius, rtol=1e-15)
    assert sized.materials[0] is STEEL


def test_idle_members_have_no_section_until_asked():
    s = tbar(2, 0.3)
    res = size_members(s)          # the loaded case alone: strings and radial bars idle
    assert res.mode.count("none") == s.n_members - 4
    with pytest.raises(StructureError, match=r"carries nothing in every case.*minimum_radius"):
        res.apply(s)
    assert res.apply(s, minimum_radius=1e-4).sections.radius.min() == 1e-4


def test_solver_cases_size_like_the_generator_cases():
    a = 0.35
    s = tbar(1, a, f=3.0)
    idle = [0, 1, *range(s.n_bars, s.n_members)]
    loaded = solve_member_forces(s, zero=idle)
    t = 3.0 / (2 * math.cos(a))
    unloaded = solve_member_forces(s, loads=0, given={s.n_bars: t})
    a_res = size_members(s, cases=[loaded, unloaded])
    b_res = size_members(s, cases=[s, tbar(1, a, f=3.0, case="unloaded")])
    np.testing.assert_allclose(a_res.mass, b_res.mass, rtol=1e-13)


def test_bad_input_is_named():
    s = planar_cross()
    with pytest.raises(StructureError, match=r"string 0 \('s1'\) is pushed \(-1 N\) in case 0"):
        f = s.member_forces.copy()
        f[2] = -1.0
        size_members(s, cases=[f])
    with pytest.raises(StructureError, match="case 0 has 3 member forces; expected 6"):
        size_members(s, cases=[np.ones(3)])
    with pytest.raises(StructureError, match="bars"):
        size_members(s, bars="euler")
    with pytest.raises(StructureError, match="inner_ratio"):
        size_members(s, inner_ratio=1.0)
    with pytest.raises(StructureError, match=r"tenseg.Material"):
        size_members(s, "steel")  # type: ignore[arg-type]
    with pytest.raises(StructureError, match="other members"):
        size_members(s, cases=[tbar(1, 0.3)])
    with pytest.raises(StructureError, match=r"force.*non-negative"):
        string_mass(-1.0, 1.0)
    with pytest.raises(StructureError, match=r"length.*positive"):
        bar_mass_buckling(1.0, 0.0)


def test_result_exports_strict_json():
    res = size_members(planar_cross())
    data = res.to_dict()
    assert data["bars"]["name"] == "steel" and data["mode"][0] in ("buckling", "yield")
    assert data["null_reasons"] == {}


def test_forces_and_lengths_beyond_1e50_are_refused_before_any_mass():
    import warnings

    from tenseg.design.sizing import bar_mass_buckling, hollow_bar_mass, string_mass

    with warnings.catch_warnings():
        warnings.simplefilter("error")  # an overflow warning would fail here
        with pytest.raises(StructureError, match=r"^force is 1e\+300; it must be at most 1e\+50"):
            string_mass(1e300, 1.0)
        with pytest.raises(StructureError, match=r"^length\[1\] is 1e\+60; it must be at most"):
            bar_mass_buckling(1.0, np.array([1.0, 1e60]))
        with pytest.raises(StructureError, match=r"^force is inf; it must be non-negative"):
            bar_mass_buckling(np.inf, 1.0)  # a Python float in the message, no np.float64(
        # within the bounds the tube's mass is finite, though 4 rho^2 l^4 f / (pi E) is not
        heavy = Material("heavy", density=1e50, youngs_modulus=1e-50, yield_strength=1.0)
        m = hollow_bar_mass(1e50, 1e50, 1.0, heavy)
        assert np.isfinite(m) and m > 0
        assert hollow_bar_mass(0.0, 1.0, 0.0) == 0.0  # no force, no mass (was 0/0 = nan)
