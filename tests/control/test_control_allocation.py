"""Lemma 6.2 (book line 4106): the closed-form inputs against general solvers."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import linprog, lsq_linear

from tenseg.control import ControlError, minimal_inputs
from tenseg.control.allocation import check_norm


def _cases(seed: int, count: int = 60):
    """Random (v, alpha): most feasible, some infeasible (every v_i / alpha <= 0)."""
    rng = np.random.default_rng(seed)
    for trial in range(count):
        n = int(rng.integers(1, 9))
        v = rng.standard_normal(n)
        alpha = float(rng.standard_normal()) * 3
        if trial % 4 == 0:  # all on the wrong side of alpha: infeasible
            v = -np.sign(alpha) * np.abs(v)
        if trial % 7 == 0:  # a zero coefficient
            v[0] = 0.0
        yield v, alpha


def _lp_norm1(v, alpha, floor):
    n = v.size
    return linprog(np.ones(n), A_eq=v[None, :], b_eq=[alpha],
                   bounds=[(lo, None) for lo in floor], method="highs")


def _lp_norm_inf(v, alpha, floor):
    # variables (u, y): min y, floor <= u, u - floor <= y
    n = v.size
    A_ub = np.hstack([np.eye(n), -np.ones((n, 1))])
    return linprog(np.r_[np.zeros(n), 1.0], A_ub=A_ub, b_ub=floor,
                   A_eq=np.r_[v, 0.0][None, :], b_eq=[alpha],
                   bounds=[(lo, None) for lo in floor] + [(0, None)], method="highs")


@pytest.mark.parametrize("floor_level", [0.0, 0.4])
def test_lemma_6_2_p1_and_pinf_against_linprog_book_line_4106(floor_level):
    for v, alpha in _cases(11):
        floor = np.full(v.size, floor_level)
        one = minimal_inputs(v, alpha, 1, floor)
        inf = minimal_inputs(v, alpha, "inf", floor)
        lp1, lpinf = _lp_norm1(v, alpha, floor), _lp_norm_inf(v, alpha, floor)
        # the feasibility verdict of (6.25) is the LP's (status 2: infeasible)
        assert one.feasible == inf.feasible == (lp1.status == 0), (v, alpha)
        assert (lpinf.status == 0) == one.feasible
        if not one.feasible:
            assert one.margin <= 0
            np.testing.assert_array_equal(one.u, floor)  # the floor, never NaN
            continue
        for a in (one, inf):
            assert a.margin > 0
            assert np.all(a.u >= floor)
            assert v @ a.u == pytest.approx(alpha, rel=1e-12, abs=1e-12)
        # optimal: the least ||u - u_min||_1 and ||u - u_min||_inf
        assert np.sum(one.u - floor) == pytest.approx(lp1.fun - floor.sum(), rel=1e-9,
                                                      abs=1e-12)
        assert np.max(inf.u - floor) == pytest.approx(lpinf.fun, rel=1e-9, abs=1e-12)
        # (a): one string only, u_i* = 1/gamma
        assert np.count_nonzero(one.u - floor) == 1
        assert np.max(one.u - floor) == pytest.approx(1 / one.margin, rel=1e-14)


@pytest.mark.parametrize("floor_level", [0.0, 0.4])
def test_lemma_6_2_p2_against_a_qp_book_line_4106(floor_level):
    for v, alpha in _cases(12, 40):
        floor = np.full(v.size, floor_level)
        two = minimal_inputs(v, alpha, 2, floor)
        if not two.feasible:
            assert minimal_inputs(v, alpha, 1, floor).feasible is False
            continue
        # min ||w||^2 s.t. v^T w = alpha', w = u - u_min >= 0, as bounded least squares with
        # the equality a row of weight W (its solution is within 1/W^2 of the QP's)
        W = 1e6
        rest = alpha - v @ floor
        qp = lsq_linear(np.vstack([np.eye(v.size), W * v[None, :]]),
                        np.r_[np.zeros(v.size), W * rest], bounds=(0, np.inf),
                        method="bvls", tol=1e-14)
        assert qp.success
        np.testing.assert_allclose(two.u - floor, qp.x, atol=1e-8 * max(1.0, np.abs(qp.x).max()))
        assert v @ two.u == pytest.approx(alpha, rel=1e-12, abs=1e-12)
        # (b): u^2 = c+ / ||c+||^2 with c = v / alpha'
        c = v / (alpha - v @ floor)
        cp = np.maximum(c, 0)
        np.testing.assert_allclose(two.u - floor, cp / (cp @ cp), rtol=1e-12)


def test_margin_is_the_largest_ratio_6_25_and_the_existence_condition():
    a = minimal_inputs([1.0, -2.0, 3.0], 6.0)
    assert a.margin == pytest.approx(0.5)
    # alpha < 0 flips the signs: the negative coefficient is the one that helps
    b = minimal_inputs([1.0, -2.0, 3.0], -4.0, norm=1)
    assert b.margin == pytest.approx(0.5) and b.u.tolist() == [0.0, 2.0, 0.0]
    # no coefficient on the side of alpha: no solution (Farkas, book line 4271)
    assert not minimal_inputs([1.0, 2.0], -1.0).feasible
    assert not minimal_inputs([0.0, 0.0], 1.0).feasible


def test_alpha_zero_is_solved_by_the_floor_and_nothing_is_nan():
    a = minimal_inputs([1.0, -1.0], 0.0)
    assert a.feasible and a.margin == math.inf and a.u.tolist() == [0.0, 0.0]
    # the floor variant: alpha' = alpha - v^T u_min = 0
    b = minimal_inputs([1.0, 1.0], 2.0, norm=1, u_min=1.0)
    assert b.feasible and b.u.tolist() == [1.0, 1.0]
    for v, alpha in (([np.inf, 1.0], 1.0), ([1e-320, 0.0], 1e300), ([np.nan], 1.0)):
        r = minimal_inputs(v, alpha)
        assert not r.feasible and np.all(np.isfinite(r.u))


@pytest.mark.parametrize("norm", [1, "inf"])
def test_band_keeps_the_constraint_and_is_continuous(norm):
    # the band (beyond the book) blends the strings near a switch: still f^T u = alpha,
    # at most 1/(1 - band) above the least norm, and continuous across the switch
    band = 1e-2
    v0 = np.array([1.0, 1.0, -0.5])
    prev = None
    for eps in np.linspace(-0.05, 0.05, 401):
        v = v0 + np.array([eps, 0.0, 0.0]) if norm == 1 else np.array([1.0, eps, 0.3])
        a = minimal_inputs(v, 2.0, norm, band=band)
        exact = minimal_inputs(v, 2.0, norm)
        assert a.feasible and v @ a.u == pytest.approx(2.0, rel=1e-12)
        p = 1 if norm == 1 else np.inf
        assert np.linalg.norm(a.u, p) <= np.linalg.norm(exact.u, p) / (1 - band) * (1 + 1e-12)
        if prev is not None:
            assert np.abs(a.u - prev).max() < 0.05
        prev = a.u


def test_norm_names():
    assert [check_norm(n) for n in (1, 2, math.inf, "1", "2", "inf", "infinity")] == \
        ["1", "2", "inf", "1", "2", "inf", "inf"]
    for bad in (3, "two", True, None, 0.5):
        with pytest.raises(ControlError, match="not one of 1, 2, inf"):
            check_norm(bad)
