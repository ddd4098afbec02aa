"""Single-rod functions of tenseg.dynamics.rod: distributions, algebra, constrained rods, errors."""

from __future__ import annotations

import numpy as np
import pytest

from tenseg.dynamics.rod import (
    RodInertia,
    constrained_acceleration,
    constrained_bias,
    constrained_input_matrix,
    constrained_mass_matrix,
    kinetic_matrix,
    lagrange_b_acceleration,
    lagrange_multiplier,
    lumped_rod,
    newton_b_acceleration,
    projection,
    skew,
    uniform_rod,
)
from tenseg.errors import StructureError


def test_uniform_equals_many_lumped_masses():
    # the uniform rod is the limit of equal point masses at the midpoints of K cells:
    # f exactly, J up to the cells' own inertia m l^2 / (12 K^2)
    K, m, ell = 400, 3.0, 2.0
    lumped = lumped_rod(np.full(K, m / K), (np.arange(K) + 0.5) / K, ell)
    uni = uniform_rod(m, ell)
    for s in (0.0, 0.25, 0.5, 1.0):
        a, b = uni.moments(s), lumped.moments(s)
        assert b.f == pytest.approx(a.f, abs=1e-12)
        assert b.J + m * ell ** 2 / (12 * K ** 2) == pytest.approx(a.J, rel=1e-12)


def test_kinetic_matrix_and_definiteness():
    Jm = kinetic_matrix(2.0, 0.5, 1.0)
    np.testing.assert_array_equal(Jm, [[2.0, 0.5], [0.5, 1.0]])
    assert RodInertia(2.0, 0.5, 1.0).is_positive_definite()
    assert not RodInertia(1.0, 1.0, 1.0).is_positive_definite()  # m J = f^2
    assert not RodInertia(1.0, 0.0, 0.0).is_positive_definite()
    assert np.isnan(RodInertia(1.0, 0.0, 0.0).schur_complement())


def test_skew_and_projection():
    rng = np.random.default_rng(0)
    b, f = rng.standard_normal(3), rng.standard_normal(3)
    np.testing.assert_allclose(skew(b) @ f, np.cross(b, f), atol=1e-15)
    P = projection(b)
    np.testing.assert_allclose(P @ b, 0.0, atol=1e-15)
    np.testing.assert_allclose(P @ P, P, atol=1e-15)
    # (5.54): b~^2 = b b^T - b^T b I = -P(b) ||b||^2
    np.testing.assert_allclose(skew(b) @ skew(b), -P * (b @ b), atol=1e-14)
    # the plane: P is 2 x 2
    assert projection([1.0, 1.0]).shape == (2, 2)


def test_lagrange_multiplier_enforces_the_constraint_in_the_plane():
    # (5.31) in 2-D: b . b'' + |b'|^2 = 0 and b'' = P f_b / J - w^2 b
    b = np.array([0.6, 0.8])
    bd = np.array([-0.8, 0.6]) * 2.0
    f_b = np.array([1.0, -3.0])
    J = 0.7
    bdd = lagrange_b_acceleration(b, bd, J, f_b)
    assert b @ bdd + bd @ bd == pytest.approx(0.0, abs=1e-13)
    np.testing.assert_allclose(bdd, projection(b) @ f_b / J - (bd @ bd) * b, atol=1e-13)
    assert lagrange_multiplier(b, bd, J, f_b) == pytest.approx(bd @ bd + b @ f_b / J)


def test_constrained_equations_reduce_to_free_rod_at_the_centre():
    # f = 0, E = I: M = diag(m I, I), H = diag(I, P/J), so r'' = f_r/m and b'' is (5.32)
    rng = np.random.default_rng(2)
    b = rng.standard_normal(3)
    b /= np.linalg.norm(b)
    bd = rng.standard_normal(3)
    bd -= b * (b @ bd)
    inertia = uniform_rod(2.0, 1.5).moments(0.5)
    f_r, f_b = rng.standard_normal(3), rng.standard_normal(3)
    qdd = constrained_acceleration(inertia, b, bd, np.eye(3), f_r, f_b)
    np.testing.assert_allclose(qdd[:3], f_r / 2.0, rtol=1e-13)
    np.testing.assert_allclose(qdd[3:], lagrange_b_acceleration(b, bd, inertia.J, f_b),
                               rtol=1e-12, atol=1e-13)
    np.testing.assert_allclose(constrained_mass_matrix(inertia, b, np.eye(3)),
                               np.diag([2.0] * 3 + [1.0] * 3), atol=1e-15)
    H = constrained_input_matrix(inertia, b, np.eye(3))
    np.testing.assert_allclose(H[3:, 3:], projection(b) / inertia.J, atol=1e-15)
    g = constrained_bias(inertia, b, bd, np.eye(3))
    np.testing.assert_allclose(g, np.concatenate([np.zeros(3), (bd @ bd) * b]), atol=1e-15)


def test_constrained_rod_keeps_its_length_and_constraint():
    # pinned at an end (E empty): b . b'' + |b'|^2 = 0; a rod sliding on a plane: z'' has 2 rows
    rng = np.random.default_rng(3)
    b = np.array([0.0, 0.6, 0.8])
    bd = np.array([1.0, 0.0, 0.0])
    inertia = uniform_rod(1.0, 1.0).moments(0.0)
    qdd = constrained_acceleration(inertia, b, bd, np.zeros((3, 0)), [], rng.standard_normal(3))
    assert qdd.shape == (3,)
    assert b @ qdd + bd @ bd == pytest.approx(0.0, abs=1e-13)
    E = np.eye(3)[:, :2]
    qdd = constrained_acceleration(inertia, b, bd, E, [0.3, -0.2], rng.standard_normal(3))
    assert qdd.shape == (5,)
    assert b @ qdd[2:] + bd @ bd == pytest.approx(0.0, abs=1e-13)


@pytest.mark.parametrize(("call", "match"), [
    (lambda: uniform_rod(0.0, 1.0), "m must be positive"),
    (lambda: uniform_rod(1.0, -2.0), "l must be positive"),
    (lambda: lumped_rod([1.0, -1.0], [0.0, 1.0], 1.0), r"masses\[1\] = -1.0 is outside"),
    (lambda: lumped_rod([1.0], [1.5], 1.0), r"mu\[0\] = 1.5 is outside \[0, 1\]"),
    (lambda: lumped_rod([1.0, 2.0], [0.5], 1.0), "one length"),
    (lambda: uniform_rod(1.0, 1.0).moments(1.2), "sigma"),
    (lambda: projection([0.0, 0.0, 0.0]), "b = 0 is not a rod vector"),
    (lambda: skew([1.0, 2.0]), "length 3"),
    (lambda: newton_b_acceleration([1.0, 0.0, 0.0], [0, 1, 0], -1.0, [0, 0, 1]), "J must be"),
    (lambda: constrained_mass_matrix(RodInertia(1, 0, 1), [1, 0, 0], np.ones((3, 1))),
     "orthonormal"),
    (lambda: constrained_mass_matrix(RodInertia(1, 0, 0), [1, 0, 0], np.eye(3)),
     r"J = 0.0 is outside \(0, inf\)"),
    (lambda: constrained_acceleration(RodInertia(1, 0, 1), [1, 0, 0], [0, 1, 0], np.eye(3),
                                      [1.0], [0, 0, 0]), "f_z has 1 entries; expected 3"),
])
def test_bad_input_names_the_argument(call, match):
    with pytest.raises(StructureError, match=match):
        call()
