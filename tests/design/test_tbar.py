"""T-Bar closed forms (tenseg.design.tbar) against the book and the generated T-Bars."""

from __future__ import annotations

import math

import numpy as np
import pytest

from tenseg import StructureError
from tenseg.design import constant_width_angles, tbar_unit_forces, tbar_unit_lengths
from tenseg.topologies import tbar, tbar_constant_width


@pytest.mark.parametrize("N", [2, 3, 5])
def test_unit_lengths_match_the_generated_unit(N):
    alpha, length = math.radians(20.0), 1.7
    s = tbar(1, alpha, N=N, length=length)
    L = tbar_unit_lengths(length, alpha)
    # members: N radial bars, the 2 axial bars, then 2N strings (Fig. 3.3)
    np.testing.assert_allclose(s.bar_lengths[:N], L.radial, rtol=1e-14)
    np.testing.assert_allclose(s.bar_lengths[N:], L.axial, rtol=1e-14)
    np.testing.assert_allclose(s.string_lengths, L.string, rtol=1e-14)
    # Sec. 3.2.2, book line 1646: l_v = l tan(alpha), s = l / cos(alpha), l = l0 / 2
    assert (L.axial, L.radial, L.string) == pytest.approx(
        (length / 2, length / 2 * math.tan(alpha), length / 2 / math.cos(alpha)), rel=1e-15)


@pytest.mark.parametrize("N", [2, 3, 4])
def test_unit_forces_match_the_generated_prestress(N):
    alpha, f = math.radians(25.0), 3.0
    s = tbar(1, alpha, N=N, f=f, case="unloaded")
    forces = tbar_unit_forces(alpha, f, N=N)
    member = np.abs(s.member_forces)
    np.testing.assert_allclose(member[:N], forces.radial, rtol=1e-13)
    np.testing.assert_allclose(member[N:s.n_bars], forces.axial, rtol=1e-13)
    np.testing.assert_allclose(member[s.n_bars:], forces.string, rtol=1e-13)
    loaded = tbar_unit_forces(alpha, f, N=N, case="loaded")
    assert loaded == (f, 0.0, 0.0)  # book line 1580


def test_planar_unloaded_forces_book_line_1575():
    # f(l_v1) = f tan(alpha), t(s_1) = f / (2 cos alpha); (3.27) keeps these for any N
    alpha, f = 0.4, 2.0
    for forces in (tbar_unit_forces(alpha, f, N=2), tbar_unit_forces(alpha, f, N=5,
                                                                     printed=True)):
        assert forces.radial == pytest.approx(f * math.tan(alpha), rel=1e-15)
        assert forces.string == pytest.approx(f / (2 * math.cos(alpha)), rel=1e-15)


def test_constant_width_angles_3_22_figures():
    # Fig. 3.10: l0/w = 2.3, n = 3, k = 2; Fig. 3.13 and Example 3.8: l0/w = 10, n = 5, k = 4
    alphas, k = constant_width_angles(3, 2.3, 1.0)
    assert k == 2
    np.testing.assert_allclose(np.tan(alphas), [1 / 2.3, 2 / 2.3, 1 / 2.3], rtol=1e-14)
    alphas, k = constant_width_angles(5, 10.0, 1.0)
    assert k == 4
    assert np.all(np.degrees(alphas[:k]) <= 45.0)
    assert constant_width_angles(4, 8.0, 1.0)[1] == 4  # alpha_4 = 45 deg exactly


@pytest.mark.parametrize(("n", "ratio"), [(3, 2.3), (5, 10.0)])
def test_constant_width_column_reaches_the_boundary(n, ratio):
    width = 1.0 / ratio
    s = tbar_constant_width(n, length=1.0, width=width)
    _, k = constant_width_angles(n, 1.0, width)
    assert np.abs(s.nodes[1]).max() == pytest.approx(width / 2, rel=1e-13)
    # the radial bars of levels 1..k end on the boundary: 2 + 4 + ... + 2^k tips there
    on_boundary = np.isclose(np.abs(s.nodes[1]), width / 2, rtol=1e-12)
    assert on_boundary.sum() == sum(2**i for i in range(1, k + 1))


def test_bad_input():
    with pytest.raises(StructureError, match="alpha must be"):
        tbar_unit_lengths(1.0, math.pi / 2)
    with pytest.raises(StructureError, match="length"):
        tbar_unit_lengths([1.0, -1.0], 0.3)
    with pytest.raises(StructureError, match="case must be"):
        tbar_unit_forces(0.3, case="x")
    with pytest.raises(StructureError, match="N must be an integer >= 2"):
        tbar_unit_forces(0.3, N=1)
    with pytest.raises(StructureError, match="width 2 exceeds length 1"):
        constant_width_angles(2, 1.0, 2.0)


# --- Example 3.2: the unit under both loads, solved by the general solver ---------------------

@pytest.mark.parametrize("alpha_deg", [10.0, 25.0, 40.0])
@pytest.mark.parametrize("zeta", [0.05, 0.3, 1.0])
def test_two_load_forces_match_the_solved_unit(alpha_deg, zeta):
    """Example 3.2 (book line 1628): f0 along, f1 = zeta f0 down on the upper tip, upper strings
    slack; supports at the ends carry f1/2 each (given here as loads)."""
    from tenseg.design.tbar import tbar_two_load_bar_mass_ratio, tbar_two_load_forces
    from tenseg.statics import solve_member_forces

    alpha, f0 = math.radians(alpha_deg), 2.0
    s = tbar(1, alpha, f=f0)
    upper = int(np.argmax(s.nodes[1]))                    # the tip above the axis
    F = tbar_two_load_forces(alpha, f0, zeta)
    W = s.loads.copy()
    W[1, [0, 1]] = F.reaction
    W[1, upper] = -zeta * f0
    slack = [s.n_bars + k for k in range(s.n_strings) if upper in s.strings[k]]
    r = solve_member_forces(s, loads=W, zero=slack)
    assert r.residual < 1e-12
    force = r.force
    np.testing.assert_allclose(-force[:2], F.radial, rtol=1e-12)          # both radial bars
    np.testing.assert_allclose(-force[2:4], F.axial, rtol=1e-12)
    lower = [s.n_bars + k for k in range(s.n_strings) if upper not in s.strings[k]]
    np.testing.assert_allclose(force[lower], F.lower_string, rtol=1e-12)
    # bar part of (3.13): the bars sized by this case over m(l0) = c_b l0^2 sqrt(f0)
    from tenseg.design.sizing import size_members
    from tenseg.materials import STEEL

    sized = size_members(s, cases=[force])
    assert sized.bar_mass / (STEEL.c_bar * math.sqrt(f0)) == pytest.approx(
        tbar_two_load_bar_mass_ratio(alpha, zeta), rel=1e-12)


# --- cross-validation: generated, solved, sized and summed ------------------------------------

@pytest.mark.parametrize("n", range(1, 9))
def test_check_planar_tbar(n):
    from tenseg.design.tbar import check_tbar

    c = check_tbar(n, 20.0, eps=0.01)
    assert c.agrees and c.relative_difference < 1e-12, c.summary()
    assert c.cases == n + 1 and max(c.residuals) < 1e-12
    assert c.members == 7 * 2**n - 6


@pytest.mark.parametrize(("N", "n"), [(3, 1), (3, 3), (3, 5), (4, 1), (4, 4)])
def test_check_3d_tbar_consistent_and_printed(N, n):
    from tenseg.design.tbar import check_tbar, tbar_mass_ratio

    c = check_tbar(n, 30.0, N=N, eps=0.02)
    assert c.agrees and c.relative_difference < 1e-12, c.summary()
    printed = check_tbar(n, 30.0, N=N, eps=0.02, printed=True)
    assert not printed.agrees and "ERRATA 12" in printed.note
    assert printed.numerical == pytest.approx(c.numerical, rel=1e-14)
    # the size of the difference is that of the two closed forms
    a = math.radians(30.0)
    ratio = (tbar_mass_ratio(n, a, 0.02, N=N, printed=True) / tbar_mass_ratio(n, a, 0.02, N=N))
    assert printed.relative_difference == pytest.approx(1 - 1 / ratio, rel=1e-10)
    assert printed.relative_difference > 0.01


@pytest.mark.parametrize(("aspect", "n"), [(2.3, 3), (10.0, 5), (10.0, 2), (4.0, 6)])
def test_check_constant_width_column(aspect, n):
    from tenseg.design.tbar import check_tbar

    c = check_tbar(n, aspect=aspect, eps=0.02, length=3.0)
    assert c.agrees and c.relative_difference < 1e-12, c.summary()


def test_verify_design_finds_the_tbar_check():
    from tenseg.design.tbar import check_tbar
    from tenseg.design.verification import CHECKS, verify_design

    assert CHECKS["tbar"] is check_tbar
    pytest.importorskip("tenseg.design.clothesline")      # verify_design loads every family
    c = verify_design("tbar", n=2, alpha_deg=15.0)
    assert c.family == "tbar" and c.agrees


def test_check_bad_input():
    from tenseg.design.tbar import check_tbar

    with pytest.raises(StructureError, match="aspect"):
        check_tbar(2, 15.0, aspect=3.0)
    with pytest.raises(StructureError, match=r"alpha_deg = 95 deg is outside \(0, 90\) deg"):
        check_tbar(2, 95.0)
    with pytest.raises(StructureError, match="eps must be positive"):
        check_tbar(2, eps=0.0)
