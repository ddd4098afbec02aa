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
