"""USS, Box and C4T16 closed forms (tenseg.design.selfsimilar) against the generators."""

from __future__ import annotations

import math

import numpy as np
import pytest

from tenseg import StructureError
from tenseg.design import box_optimal_units, box_unit_forces, c4t16_forces, uss_unit_angle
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
