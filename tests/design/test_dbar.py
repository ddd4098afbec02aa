"""D-Bar closed forms (tenseg.design.dbar) against the book and the generated D-Bars."""

from __future__ import annotations

import math

import numpy as np
import pytest

from tenseg import StructureError
from tenseg.design import dbar_bar_force_ratio, dbar_unit_forces, dbar_unit_lengths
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
