"""V (6.12)-(6.14) and the quantities of Theorem 6.1 (6.19)-(6.21), book lines 4003-4083."""

from __future__ import annotations

import numpy as np
import pytest

from control.control_cases import models, moving_state
from tenseg.control import (
    AffineDynamics,
    ControlError,
    LyapunovController,
    LyapunovDesign,
    LyapunovWeights,
)

MODELS = models()


def _design(name: str, weights: LyapunovWeights | None = None, seed: int = 99):
    model = MODELS[name]
    dyn = AffineDynamics(model)
    target = moving_state(model, seed)[:dyn.n_coordinates]
    return dyn, LyapunovDesign(dyn, target, weights)


@pytest.mark.parametrize("name", list(MODELS))
def test_theorem_6_1_vdot_is_beta_minus_f_u_book_line_4051(name):
    # along (6.10), dV/dt = beta - f^T u for any u: a central difference of V along xdot
    weights = LyapunovWeights(X_b=[[2.0, 0.3, 0.0], [0.3, 1.0, 0.0], [0.0, 0.0, 1.5]],
                              Y_b=0.7, Z_b=1.3, X_z=1.2, Y_z=0.5, Z_z=2.0)
    dyn, design = _design(name, weights)
    rng = np.random.default_rng(3)
    for seed in range(3):
        x = moving_state(dyn.model, seed)
        u = rng.uniform(0, 2, dyn.n_strings)
        xdot = dyn.rhs(x, u)
        h = 1e-6
        numeric = (design.value(x + h * xdot) - design.value(x - h * xdot)) / (2 * h)
        terms = design.terms(x)
        assert terms.V == pytest.approx(design.value(x), rel=1e-14)
        assert terms.beta - terms.f @ u == pytest.approx(numeric, rel=1e-7,
                                                         abs=1e-9 * abs(terms.beta))


def test_eq_6_20_f_is_B_T_Phi_H_T_a_and_a_is_M_T_inverse_book_line_4069():
    dyn, design = _design("constrained")
    x = moving_state(dyn.model, 1)
    nq = dyn.n_coordinates
    q, qd = x[:nq], x[nq:]
    terms = design.terms(x)
    e = q - design.target
    X, Y, Z = (A.toarray() for A in (design.X, design.Y, design.Z))
    M, H, B = dyn.mass_matrix(q), dyn.input_gain(q), dyn.B(q)
    a = np.linalg.solve(M.T, Z.T @ qd + Y.T @ e)                              # (6.21)
    np.testing.assert_allclose(terms.a, a, rtol=1e-12, atol=1e-14)
    Phi = dyn.model.Phi.toarray()
    np.testing.assert_allclose(terms.f, B.T @ Phi @ H.T @ a, rtol=1e-11, atol=1e-13)  # (6.20)
    gamma = (X.T @ e + Y.T @ qd) @ qd                                         # (6.21)
    assert terms.gamma == pytest.approx(gamma, rel=1e-12)
    g = dyn.drift(q, qd)
    assert terms.beta == pytest.approx(gamma + a @ g, rel=1e-12)            # (6.19), w = 0


def test_eq_6_22_the_law_gives_vdot_minus_delta_v_with_alpha_beta_plus_delta_v():
    # ERRATA 25: alpha = beta + delta V (the text after Lemma 6.2 prints beta - delta V)
    dyn, design = _design("constrained")
    law = LyapunovController(design, delta=0.7)
    for seed in range(4):
        x = moving_state(dyn.model, seed, speed=0.05)
        step = law.step(0.0, x, record=False)
        if not step.feasible:
            continue
        terms = design.terms(x)
        assert step.alpha == pytest.approx(terms.beta + 0.7 * terms.V)
        assert terms.beta - terms.f @ step.u == pytest.approx(-0.7 * terms.V, rel=1e-10)


def test_eq_6_16_6_17_v_b_in_the_angles_phi_theta_book_line_4031():
    # X_b = alpha I, Y_b = beta I, Z_b = gamma I, b_d = (0, 0, 1):
    # V_b = alpha (1 - cos phi) + beta sin phi phidot + gamma/2 phidot^2
    #       + gamma/2 sin^2 phi thetadot^2
    al, be, ga = 1.0, 1.0, 1.5
    dyn = AffineDynamics(MODELS["pinned"])
    design = LyapunovDesign(dyn, [0.0, 0.0, 1.0], LyapunovWeights(X_b=al, Y_b=be, Z_b=ga))
    rng = np.random.default_rng(5)
    for _ in range(10):
        th, ph = rng.uniform(-np.pi, np.pi), rng.uniform(0, np.pi)
        thd, phd = rng.standard_normal(2)
        b = np.array([np.cos(th) * np.sin(ph), np.sin(th) * np.sin(ph), np.cos(ph)])
        bd = np.sin(ph) * thd * np.array([-np.sin(th), np.cos(th), 0.0]) + phd * np.array(
            [np.cos(th) * np.cos(ph), np.sin(th) * np.cos(ph), -np.sin(ph)])
        V_phi = al * (1 - np.cos(ph)) + be * np.sin(ph) * phd + ga / 2 * phd ** 2
        V_theta = ga / 2 * np.sin(ph) ** 2 * thd ** 2
        assert design.value(np.r_[b, bd]) == pytest.approx(V_phi + V_theta, rel=1e-12)


def test_weights_projected_on_the_free_directions_of_a_constrained_rod():
    # a d x d weight on a z block of r = D^+ r_bar + E z becomes E^T X E
    W = np.diag([2.0, 3.0, 5.0])
    dyn, design = _design("constrained", LyapunovWeights(X_z=W))
    X = design.X.toarray()
    (z2, _), (z3, _) = dyn.rod_columns[1], dyn.rod_columns[2]
    np.testing.assert_array_equal(X[np.ix_(z2, z2)], np.diag([2.0, 3.0]))   # xy-plane
    np.testing.assert_array_equal(X[np.ix_(z3, z3)], [[3.0]])               # y-axis
    # per rod: a sequence, one entry per rod
    _, per = _design("constrained", LyapunovWeights(Z_b=[2.0, 3.0, 4.0]))
    Z = per.Z.toarray()
    assert [Z[bc[0], bc[0]] for _, bc in dyn.rod_columns] == [2.0, 3.0, 4.0]


@pytest.mark.parametrize("weights, match", [
    (LyapunovWeights(Y_b=2.0), r"Q_b .* not positive definite \(smallest eigenvalue"),
    (LyapunovWeights(Z_z=-1.0), r"Q_z .* not positive definite"),
    (LyapunovWeights(X_b=[[1.0, 0.5, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]),
     "not symmetric"),
    (LyapunovWeights(X_b=np.eye(2)), "shape"),
    (LyapunovWeights(Z_b=[1.0, 2.0]), "one per rod"),
    (LyapunovWeights(Y_z="a"), "number or a matrix"),
])
def test_weights_that_are_not_positive_definite_6_14(weights, match):
    with pytest.raises(ControlError, match=match):
        _design("constrained", weights)


def test_target_of_the_wrong_size():
    dyn = AffineDynamics(MODELS["constrained"])
    with pytest.raises(ControlError, match="12 finite numbers"):
        LyapunovDesign(dyn, np.zeros(5))
