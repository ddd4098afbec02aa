"""Examples 6.1 (book line 4142) and 6.2 (book line 4195), with ERRATA 23 and 25-27.

The set-up is checked against the printed data; short runs are in the quick
suite, the book's 60 s and 10 s runs (the acceptance numbers of issue 20) are
``slow``.
"""

from __future__ import annotations

import functools
import math

import numpy as np
import pytest

from tenseg.control import B_D_6_1, AffineDynamics, example_6_1, example_6_2
from tenseg.dynamics import RK4

TOPS = [1, 3, 5]


def test_example_6_1_set_up_book_line_4142():
    p = example_6_1()
    model = p.model
    # m = 1, l = 1, sigma = 0: f = 1/2, J = 1/3, q = b
    assert model.sigma.tolist() == [0.0] and model.f.tolist() == [0.5]
    assert model.J[0] == pytest.approx(1 / 3) and model.n_coordinates == 3
    # C = [1 -I] (each string from the rod's end n_1 to an anchor), anchors at radius 1.2
    # (ERRATA 26), n_i = 1.2 (cos 2 pi (i - 2)/3, sin 2 pi (i - 2)/3, 0)
    N = model.nodes(p.x0)
    for i in (2, 3, 4):
        ang = 2 * np.pi * (i - 2) / 3
        np.testing.assert_allclose(N[:, i], 1.2 * np.array([np.cos(ang), np.sin(ang), 0]),
                                   atol=1e-15)
    Cs = model.C_s.toarray()
    np.testing.assert_array_equal(np.abs(Cs[:, 1]), 1)
    np.testing.assert_array_equal(np.abs(Cs[:, 2:]), np.eye(3))
    # Phi = [l I 0 0 0]^T over (pin, n_1, anchors), y = (0, 0, n_2, n_3, n_4)
    Phi = model.Phi.toarray()
    np.testing.assert_array_equal(Phi[3:6], np.eye(3))
    np.testing.assert_array_equal(np.delete(Phi, [3, 4, 5], axis=0), 0)
    # b(0) = (0, -sqrt 2, 1)/sqrt 3, b_d = (1, sqrt 2, sqrt 2)/sqrt 5, delta = 0.15
    np.testing.assert_allclose(p.x0[:3], np.array([0, -np.sqrt(2), 1]) / np.sqrt(3))
    np.testing.assert_allclose(p.target[:3], B_D_6_1)
    assert p.delta == 0.15 and p.t == 60.0
    w = p.weights
    assert (w.X_b, w.Y_b, w.Z_b) == (1.0, 1.0, 1.5)


def test_example_6_2_states_are_the_exact_prisms_of_the_printed_roundings_book_line_4207():
    # ERRATA 27: the printed 4-decimal vectors are roundings of the exact 30 deg twist
    # minimal prisms of heights 0.8 and 0.6 (sides 0.5379 and 0.7173)
    p = example_6_2()
    x0, xd = p.x0, p.target
    printed_0 = {"b1": [0.4243, 0.4243, 0.8], "z2": [0.4659, 0.2690], "b2": [-0.5796, 0.1553, 0.8],
                 "z3": [0.5379], "b3": [0.1553, -0.5796, 0.8]}
    printed_d = {"b1": [0.5657, 0.5657, 0.6], "z2": [0.6212, 0.3586], "b2": [-0.7727, 0.2071, 0.6],
                 "z3": [0.7173], "b3": [0.2071, -0.7727, 0.6]}
    # q = (b_1, z_2, b_2, z_3, b_3) (Example 5.8)
    slices = {"b1": slice(0, 3), "z2": slice(3, 5), "b2": slice(5, 8), "z3": slice(8, 9),
              "b3": slice(9, 12)}
    for key, where in slices.items():
        np.testing.assert_allclose(x0[where], printed_0[key], atol=5e-5)
        np.testing.assert_allclose(xd[where], printed_d[key], atol=5e-5)
    # exact: unit rods; the printed roundings are not (||b_1|| = 1.00003)
    dyn = AffineDynamics(p.model)
    np.testing.assert_allclose(np.linalg.norm(dyn.b_of(x0[:12]), axis=1), 1.0, rtol=1e-15)
    assert np.linalg.norm(printed_0["b1"]) - 1 > 3e-5
    assert p.model.nodes(x0)[2, TOPS].tolist() == pytest.approx([0.8] * 3)
    assert p.model.nodes(xd)[2, TOPS].tolist() == pytest.approx([0.6] * 3)
    assert p.delta == 1.0 and p.t == 10.0
    # 12 strings (ERRATA 23: the printed C_S has 9 rows) or the printed 9
    assert example_6_2(9).model.structure.n_strings == 9
    assert p.model.structure.n_strings == 12


def test_example_6_1_short_run():
    r = example_6_1().run(t=5.0)
    assert r.all_feasible and r.decay_error() < 1e-9
    assert r.V[-1] / r.V[0] == pytest.approx(math.exp(-0.75), rel=1e-9)


def test_example_6_2_short_run():
    r = example_6_2().run(t=1.0)
    assert r.all_feasible and r.decay_error() < 1e-9 and r.inputs.min() >= 0


# --------------------------------------------------------------------------- the book's runs
@functools.cache
def _run_6_1(norm: str):
    return example_6_1().run(norm=norm, band=1e-3 if norm == "1" else 0.0)


@functools.cache
def _run_6_2(strings: int):
    return example_6_2(strings).run()


@pytest.mark.slow
@pytest.mark.parametrize("norm", ["2", "1", "inf"])
def test_example_6_1_sixty_seconds_book_line_4142(norm):
    r = _run_6_1(norm)
    # feasible for all 60 s; V(60)/V(0) = e^-9 within 1e-4 relative (adaptive integration;
    # measured: 1e-10)
    assert r.all_feasible and r.times[-1] == 60.0
    assert r.V[-1] / r.V[0] == pytest.approx(math.exp(-9.0), rel=1e-4)
    assert r.decay_error() < 1e-8
    # b approaches b_d: from |b(0) - b_d| = 1.52 to below 0.02
    err = np.linalg.norm(r.rod_vectors[:, :, 0] - B_D_6_1, axis=1)
    assert err[0] > 1.5 and err[-1] < 0.02
    assert r.unit_error.max() < 1e-9


@pytest.mark.slow
def test_example_6_1_switching_of_the_1_and_inf_norm_inputs_book_line_4131():
    # p = 1: one string at a time (two share it only within the 0.1 % band, on the surfaces
    # along which the 1-norm law slides); the active string changes abruptly
    one = _run_6_1("1")
    active = (one.inputs > 0).sum(axis=1)
    assert active.max() <= 2 and np.mean(active == 1) > 0.1
    assert np.count_nonzero(np.diff(np.argmax(one.inputs, axis=1))) >= 5
    # p = inf: every active string the same force density, strings dropping in and out
    inf = _run_6_1("inf")
    for u in inf.inputs:
        on = u[u > 0]
        np.testing.assert_allclose(on, on[0], rtol=1e-12)
    assert np.count_nonzero(np.diff((inf.inputs > 0).astype(int), axis=0).any(axis=1)) >= 5
    # p = 2 is continuous: no jumps between saved states larger than those of its smooth parts
    two = _run_6_1("2")
    assert np.abs(np.diff(two.inputs, axis=0)).max() < 0.02


@pytest.mark.slow
@pytest.mark.parametrize("strings", [12, 9])
def test_example_6_2_ten_seconds_book_line_4195(strings):
    r = _run_6_2(strings)
    # V(10)/V(0) = e^-10 to integration accuracy (measured: 1e-11)
    assert r.V[-1] / r.V[0] == pytest.approx(math.exp(-10.0), rel=1e-8)
    # no string is ever asked to push: feasible at every evaluation, u >= 0
    assert r.all_feasible and r.inputs.min() >= 0.0
    # the prism reaches height 0.6 (V(10) = 7e-6: the top nodes within 2 mm)
    heights = r.nodes[-1, 2, TOPS]
    np.testing.assert_allclose(heights, 0.6, atol=2e-3)
    assert r.error[-1] < 0.01 and r.unit_error.max() < 1e-9


@pytest.mark.slow
def test_example_6_2_nine_strings_stiff_transient_errata_27():
    # near t = 6.1 s the 9-string inputs peak and the adaptive steps shrink below 1e-4 s;
    # RK4 at dt = 1e-3 loses the exponential decay there, the adaptive run does not
    r = _run_6_2(9)
    t_peak = r.times[int(np.argmax(r.inputs.max(axis=1)))]
    assert 5.9 < t_peak < 6.4
    steps = np.diff(r.times)
    assert steps[(r.times[1:] > 6.0) & (r.times[1:] < 6.3)].min() < 1e-4
    fixed = example_6_2(9).run(integrator=RK4(1e-3), save_every=100)
    assert fixed.V[-1] / fixed.V[0] > 2 * math.exp(-10.0)
    assert r.decay_error() < 1e-8
