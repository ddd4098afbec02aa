"""USS, Box and C4T16 closed forms (tenseg.design.selfsimilar) against the generators."""

from __future__ import annotations

import math

import numpy as np
import pytest

from tenseg import STEEL, StructureError
from tenseg.design.selfsimilar import (
    box_column_bar_mass,
    box_design,
    box_optimal_units,
    box_unit_forces,
    c4t16_forces,
    check_box,
    uss_complexity,
    uss_mass_parts,
    uss_mass_ratio,
    uss_member_groups,
    uss_stationary_units,
    uss_unit_angle,
)
from tenseg.design.verification import verify_design
from tenseg.materials import load_for_epsilon
from tenseg.topologies import c4t16, uss_box, uss_dbar, uss_tbar


def box_column_mass(n, ratio):
    """The Box column's bar mass (book line 2099) / (c_b f^(1/2) w^2), w = 1."""
    return 2 * n * (1 + (ratio / n) ** 2) * (1 + (n / ratio) ** 2) ** 0.25


@pytest.mark.parametrize("ratio", [2.0, 5.0, 10.0, 37.0])
def test_box_optimum_3_48_minimises_the_mass(ratio):
    n_star = ratio * math.sqrt(2 / 3)  # (3.48), book line 2103
    h = 1e-4 * n_star
    slope = (box_column_mass(n_star + h, ratio) - box_column_mass(n_star - h, ratio)) / (2 * h)
    assert abs(slope) < 1e-6 * box_column_mass(n_star, ratio)
    n = box_optimal_units(ratio, 1.0)
    assert n == round(n_star)
    # the integer optimum is one of the neighbours of n*
    best = min(range(1, 4 * int(ratio) + 2), key=lambda k: box_column_mass(k, ratio))
    assert best in (math.floor(n_star), math.ceil(n_star))


@pytest.mark.parametrize("n", [1, 3, 6])
def test_box_forces_match_the_generated_column(n):
    length, width, f = 1.0, 0.3, 2.0
    s = uss_box(n, length=length, width=width, f=f)
    alpha = uss_unit_angle(n, length, width)
    forces = box_unit_forces(alpha, f)
    force = np.abs(s.member_forces)
    np.testing.assert_allclose(force[:2 * n], forces.bar, rtol=1e-13)
    verticals = force[-(n + 1):]  # end verticals t(s), inner ones 2 t(s)
    np.testing.assert_allclose(verticals[[0, -1]], forces.vertical, rtol=1e-13)
    np.testing.assert_allclose(verticals[1:-1], 2 * forces.vertical, rtol=1e-13)
    # the bars are the unit diagonals: tan(alpha_n) = n w / l0 (book line 2090)
    assert math.tan(alpha) == pytest.approx(n * width / length, rel=1e-15)
    np.testing.assert_allclose(s.bar_lengths, math.hypot(width, length / n), rtol=1e-14)


@pytest.mark.parametrize("generator", [uss_dbar, uss_tbar])
def test_uss_units_reach_the_boundary(generator):
    n, length, width = 4, 1.0, 0.25
    s = generator(n, length=length, width=width)
    alpha = uss_unit_angle(n, length, width)
    # side nodes (D-Bar) or tips (T-Bar) at (l0 / 2n) tan(alpha) = w / 2 from the axis
    assert np.abs(s.nodes[1]).max() == pytest.approx(length / (2 * n) * math.tan(alpha),
                                                      rel=1e-13)
    assert np.abs(s.nodes[1]).max() == pytest.approx(width / 2, rel=1e-13)


def test_c4t16_forces_match_the_generated_unit():
    length, width, o, h, f = 1.0, 0.5, 0.3, 0.4, 2.0
    s = c4t16(length=length, width=width, overlap=o, h=h, f=f)
    forces = c4t16_forces(length, width, o, h, f)
    force = np.abs(s.member_forces)
    np.testing.assert_allclose(force[:4], forces.bar, rtol=1e-13)
    np.testing.assert_allclose(force[4:6], forces.end_pair, rtol=1e-13)
    np.testing.assert_allclose(force[6:8], forces.tip_pair, rtol=1e-13)
    np.testing.assert_allclose(force[8:10], forces.inner_side, rtol=1e-13)


def test_bad_input():
    with pytest.raises(StructureError, match="width must be positive"):
        box_optimal_units(1.0, 0.0)
    with pytest.raises(StructureError, match="n must be an integer >= 1"):
        uss_unit_angle(0, 1.0, 1.0)
    with pytest.raises(StructureError, match="alpha must be"):
        box_unit_forces(-0.1)
    with pytest.raises(StructureError, match="overlap 1 must be smaller than length 1"):
        c4t16_forces(1.0, 0.5, 1.0, 0.5)


# ---- USS column masses, design and cross-validation (Sec. 3.4, Chapter 1) ----


@pytest.mark.parametrize("unit", ["box", "dbar", "tbar"])
@pytest.mark.parametrize("n", [1, 2, 3, 5, 8])
def test_uss_column_cross_validation(unit, n):
    # generate, solve loaded and unloaded cases, size, sum: exact apart from rounding
    c = check_box(n=n, unit=unit, aspect=4.0, eps=0.05)
    assert c.agrees and c.relative_difference < 1e-12, c.summary()
    assert c.cases == 2


def test_uss_mass_parts_formulas():
    n = np.arange(1, 9)
    aspect, eps = 5.0, 0.02
    x = n / aspect
    box = uss_mass_parts(n, aspect, eps)
    np.testing.assert_allclose(box.bars, (1 + x**2) ** 1.25 / n, rtol=1e-15)
    np.testing.assert_allclose(box.strings, eps * (1 + x**2), rtol=1e-15)
    # a D-Bar column's bars: n units (3.37) of length l0/n at tan(alpha) = n w / l0
    d = uss_mass_parts(n, aspect, 0.0, unit="dbar").bars
    alpha = np.arctan(x)
    np.testing.assert_allclose(d, (2 * np.cos(alpha) ** 5) ** -0.5 / n, rtol=1e-14)
    # a T-Bar column's bars: n units (3.10)
    t = uss_mass_parts(n, aspect, 0.0, unit="tbar").bars
    np.testing.assert_allclose(t, 0.5 * (x**2.5 + 1) / n, rtol=1e-14)
    # the Box bar part is the printed mass (book line 2099) over 2 c_b l0^2 sqrt(f)
    f = 3.0
    np.testing.assert_allclose(box_column_bar_mass(n, 2.0, 2.0 / aspect, f),
                               box.bars * 2 * STEEL.c_bar * 4.0 * math.sqrt(f), rtol=1e-14)


def test_uss_optima_bars_only_and_with_strings():
    for aspect in (3.0, 6.0, 10.0):
        for unit in ("box", "dbar", "tbar"):
            star = uss_stationary_units(aspect, unit=unit)
            best = uss_complexity(aspect, 0.0, unit=unit).optimal_n
            assert best in (math.floor(star), math.ceil(star))
        # the strings (eps (1 + x^2), growing with n) move the optimum down
        assert uss_complexity(aspect, 0.2).optimal_n <= uss_complexity(aspect, 0.0).optimal_n
    assert uss_stationary_units(10.0, unit="tbar") == pytest.approx(10 * (2 / 3) ** 0.4)
    assert uss_complexity(10.0, 0.2).optimal_n < uss_complexity(10.0, 0.0).optimal_n


def test_uss_member_groups_sum_to_the_closed_form():
    f, length = load_for_epsilon(0.05, 1.5), 1.5
    for unit, ref in (("box", 2.0), ("dbar", 1.0), ("tbar", 1.0)):
        groups = uss_member_groups(4, 4.0, f, length, unit=unit)
        total = sum(g.total_mass for g in groups)
        assert total == pytest.approx(uss_mass_ratio(4, 4.0, 0.05, unit=unit) * ref
                                      * STEEL.c_bar * length**2 * math.sqrt(f), rel=1e-13)


def test_box_design():
    r = box_design()
    assert r.family == "box" and r.parameters["aspect"] == 4.0 and r.n == r.curve.optimal_n
    assert r.structure is not None
    assert r.structure.total_mass == pytest.approx(r.total_mass, rel=1e-9)
    assert any("(3.48)" in note for note in r.notes)
    rd = box_design(n=4, unit="dbar")
    assert rd.n == 4 and rd.structure is not None
    # boundary strings carry nothing; the built column gives them a nominal radius
    assert rd.structure.total_mass > rd.total_mass
    assert any("boundary strings" in note for note in rd.notes)
    rt = box_design(n=12, unit="tbar", build=False)
    assert rt.n == 12 and rt.structure is None and rt.curve.n[-1] >= 12


def test_box_design_bad_input():
    with pytest.raises(StructureError, match="aspect must be a positive finite number"):
        box_design(aspect=0.0)
    with pytest.raises(StructureError, match="aspect must be a positive finite number"):
        box_design(aspect=float("inf"))
    with pytest.raises(StructureError, match="n must be an integer >= 1"):
        box_design(n=0)
    with pytest.raises(StructureError, match="eps must be positive"):
        box_design(eps=-0.1)
    with pytest.raises(StructureError, match="unit must be one of"):
        box_design(unit="prism")
    with pytest.raises(StructureError, match="n must be integers >= 1"):
        uss_mass_ratio(np.array([0, 1]), 2.0)
    with pytest.raises(StructureError, match="width must be positive"):
        box_column_bar_mass(2, 1.0, -1.0)


def test_verify_design_runs_the_box_check():
    c = verify_design("box", n=2, unit="tbar")
    assert c.family == "box" and c.agrees
