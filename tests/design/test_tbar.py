"""T-Bar closed forms (tenseg.design.tbar) against the book and the generated T-Bars."""

from __future__ import annotations

import math

import numpy as np
import pytest

import tenseg
from tenseg import StructureError
from tenseg.design.tbar import constant_width_angles, tbar_unit_forces, tbar_unit_lengths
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


@pytest.mark.parametrize(("N", "n"),
                         [(3, 1), (3, 3), (3, 5), (3, 8), (4, 1), (4, 4), (4, 8), (5, 8)])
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
    from tenseg.design.families import FAMILIES
    from tenseg.design.tbar import check_tbar
    from tenseg.design.verification import verify_design

    assert FAMILIES["tbar"].check is check_tbar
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


# --- tbar_design ---------------------------------------------------------------------------

def test_design_example_3_4_default_angle():
    """Example 3.4 (book line 1730): tan(alpha) = 0.25, eps = 0.001 -> n* = 9, mu = 0.0427."""
    from tenseg.design.tbar import DEFAULT_ALPHA_DEG, tbar_design, tbar_mass_ratio
    from tenseg.materials import STEEL

    r = tbar_design(eps=1e-3)
    assert r.parameters["alpha_deg"] == DEFAULT_ALPHA_DEG == pytest.approx(14.036, abs=5e-4)
    assert (r.family, r.n, r.optimal_n) == ("tbar", 9, 9)
    assert r.mass_ratio == pytest.approx(0.0427, abs=5e-5)
    assert r.curve.limit_n == 9                                   # n** = 9.97 (3.26)
    m0 = STEEL.c_bar * math.sqrt(r.parameters["load"])
    # groups from the closed-form forces; the built structure sized over its n + 1 cases
    assert r.total_mass == pytest.approx(r.mass_ratio * m0, rel=1e-12)
    assert r.structure is not None and r.structure.n_members == 7 * 2**9 - 6
    assert r.structure.total_mass == pytest.approx(r.total_mass, rel=1e-12)
    assert r.mass_ratio == tbar_mass_ratio(9, math.radians(DEFAULT_ALPHA_DEG), 1e-3)
    names = [g.name for g in r.groups]
    assert names[:2] == ["radial bars l_v1", "strings s_1"] and names[-1] == "axial bars l_9"
    assert [g.count for g in r.groups[-3:]] == [2**8 * 2, 2**8 * 4, 2**9]


def test_design_constant_width_example_3_8():
    """Example 3.8 (book line 1790): l0/w = 10, eps = 0.02 -> n* = 5, k = 4 (Fig. 3.13)."""
    from tenseg.design.tbar import tbar_design

    r = tbar_design(aspect=10.0, eps=0.02, length=2.0)
    assert (r.n, r.parameters["k"]) == (5, 4)
    assert list(r.curve.local_minima) == [3, 5]
    assert any("Example 3.6" in note for note in r.notes)
    assert np.abs(r.structure.nodes[1]).max() == pytest.approx(0.1, rel=1e-12)    # w / 2
    m0 = r.structure.total_mass / r.mass_ratio
    assert m0 == pytest.approx(
        tenseg.STEEL.c_bar * 4.0 * math.sqrt(r.parameters["load"]), rel=1e-12)


def test_design_3d_force_consistent_with_printed_note():
    from tenseg.design.tbar import tbar_design, tbar_mass_ratio

    r = tbar_design(N=3, alpha_deg=20.0, eps=0.01)
    assert r.structure.dim == 3
    assert r.mass_ratio == tbar_mass_ratio(r.n, math.radians(20.0), 0.01, N=3)
    assert r.structure.total_mass == pytest.approx(r.total_mass, rel=1e-12)
    assert any("ERRATA 12" in note for note in r.notes)
    # 42 deg is admissible for N = 3 (force-consistent limit 42.68 deg) though above 40.374
    assert tbar_design(N=3, alpha_deg=42.0, n=2, build=False).n == 2


def test_design_given_n_yield_limit_and_size_limit():
    from tenseg.design.tbar import MAX_BUILD_MEMBERS, tbar_design

    r = tbar_design(n=7, eps=0.05, build=True)            # n** = 4.32 for eps = 0.05
    assert r.n == 7 and r.optimal_n <= 4
    assert any("beyond the yield limit" in note for note in r.notes)
    big = tbar_design(n=10, eps=1e-4)
    assert big.structure is None and any(str(MAX_BUILD_MEMBERS) in note for note in big.notes)
    assert tbar_design(n=2, build=False).structure is None
    assert tbar_design(n=20, n_max=12, build=False).curve.n[-1] == 20


def test_design_to_dict():
    from tenseg.design.tbar import tbar_design

    d = tbar_design(n=3).to_dict()
    assert d["family"] == "tbar" and d["n"] == 3 and len(d["groups"]) == 7
    assert d["structure"]["bars"] == 22


@pytest.mark.parametrize(("kwargs", "match"), [
    (dict(alpha_deg=50.0), r"alpha_deg = 50 deg is outside \(0, 45\) deg"),
    (dict(alpha_deg=43.0, N=3), r"alpha_deg = 43 deg is outside \(0, 42.6794\) deg"),
    (dict(alpha_deg=0.0), r"alpha_deg = 0 deg is outside"),
    (dict(alpha_deg="x"), "alpha_deg must be a finite number"),
    (dict(n=0), "n must be an integer from 1 to 200"),
    (dict(eps=0.0), "eps must be positive"),
    (dict(eps=-1.0), "eps must be positive"),
    (dict(aspect=0.5), r"aspect must be a finite number with 1 <= aspect"),
    (dict(aspect=3.0, alpha_deg=10.0), "not both"),
    (dict(aspect=3.0, N=3), "planar"),
    (dict(N=1), "N must be an integer >= 2"),
    (dict(length=-1.0), "length must be positive"),
    (dict(material="steel"), "material must be a tenseg.Material"),
    (dict(n_max=1), "n_max must be an integer from 2 to 200"),
])
def test_design_bad_input(kwargs, match):
    from tenseg.design.tbar import tbar_design

    with pytest.raises(StructureError, match=match):
        tbar_design(build=False, **kwargs)


@pytest.mark.parametrize(("call", "match"), [
    (lambda tb: tb.tbar_mass_ratio(3, [0.1, 0.2], 0.01), "alpha has 2 angles; n = 3"),
    (lambda tb: tb.tbar_mass_ratio(np.arange(1, 4), [0.1, 0.2, 0.3], 0.01), "n must be one"),
    (lambda tb: tb.tbar_mass_ratio(0, 0.2, 0.01), "n must be an integer >= 1"),
    (lambda tb: tb.tbar_mass_ratio(np.array([0, 1]), 0.2, 0.01), "n must be integers >= 1"),
    (lambda tb: tb.tbar_mass_ratio(2, [0.1, 1.6], 0.01),
     r"alpha\[1\] = 91.6732 deg is outside \(0, 90\) deg"),
    (lambda tb: tb.tbar_mass_ratio(2, 0.2, -0.1), "eps must be a finite number with 0 <= eps"),
    (lambda tb: tb.tbar_unit_mass_ratio(np.radians([10.0, 95.0])), r"alpha\[1\] = 95 deg"),
    (lambda tb: tb.tbar_optimal_complexity(math.radians(46.0), 0.01),
     r"alpha = 46 deg is outside \(0, 45\) deg"),
    (lambda tb: tb.tbar_optimal_complexity(math.radians(41.0), 0.01, N=3, printed=True),
     r"alpha = 41 deg is outside \(0, 40.3739\) deg"),
    (lambda tb: tb.tbar_optimal_complexity(0.2, 0.0), "eps must be positive"),
    (lambda tb: tb.tbar_angle_limit(1), "N must be an integer >= 2"),
    (lambda tb: tb.tbar_yield_volume(0.3, -0.1), "t_hat must be a finite number with 0 <="),
    (lambda tb: tb.tbar_yield_volume(0.3, [0.1, -0.1]), "t_hat must be >= 0"),
    (lambda tb: tb.tbar_two_load_forces(0.3, 1.0, -0.5), "zeta must be a finite number"),
    (lambda tb: tb.tbar_two_load_forces(0.3, 0.0, 0.5), "f0 must be positive"),
    (lambda tb: tb.tbar_two_load_bar_mass_ratio(0.3, [0.1, -1.0]), "zeta must be >= 0"),
    (lambda tb: tb.constant_width_levels(0.9), "aspect must be a finite number with 1 <= aspect"),
    (lambda tb: tb.constant_width_mass_ratio(3, 10.0, -1.0), "eps must be"),
    (lambda tb: tb.constant_width_phi(3, 0, 10.0, 0.01), "k must be an integer >= 1"),
    (lambda tb: tb.tbar_yield_limit(0.0), "f must be positive"),
    (lambda tb: tb.tbar_yield_limit(1.0, material="steel"), "material must be a tenseg"),
    (lambda tb: tb.tbar_complexity(0.2, 0.01, n_max=1), "n_max must be an integer >= 2"),
    (lambda tb: tb.tbar_complexity(0.2, 0.01, yield_limit=math.nan), "yield_limit must be"),
    (lambda tb: tb.tbar_member_counts(0), "n must be an integer >= 1"),
    (lambda tb: tb.tbar_member_groups(2, [0.1], 1.0), "alpha has 1 angles; n = 2"),
])
def test_closed_forms_bad_input(call, match):
    from tenseg.design import tbar as tb

    with pytest.raises(StructureError, match=match):
        call(tb)


def test_yield_limit_below_one_caps_at_one():
    from tenseg.design.tbar import tbar_complexity

    c = tbar_complexity(0.2, 0.01, yield_limit=0.4)
    assert c.limit_n == 1 and c.optimal_n == 1 and "< 1" in c.limit_reason


def test_member_groups_sum_to_the_mass_ratio():
    from tenseg.design.tbar import tbar_mass_ratio, tbar_member_counts, tbar_member_groups
    from tenseg.materials import STEEL

    alphas = np.radians([30.0, 20.0, 10.0])
    for N in (2, 3, 5):
        groups = tbar_member_groups(3, alphas, 5.0, 2.0, N=N)
        total = sum(g.total_mass for g in groups)
        eps = STEEL.c_string * math.sqrt(5.0) / (STEEL.c_bar * 2.0)
        assert total == pytest.approx(tbar_mass_ratio(3, alphas, eps, N=N)
                                      * STEEL.c_bar * 4.0 * math.sqrt(5.0), rel=1e-13)
        assert sum(g.count for g in groups) == tbar_member_counts(3, N)["members"]
