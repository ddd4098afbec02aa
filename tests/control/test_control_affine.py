"""(6.9)-(6.10): the dynamics affine in the string force densities, against the rod model."""

from __future__ import annotations

import numpy as np
import pytest

from control.control_cases import SUPPORTS_5_8, models, moving_state, soft
from tenseg.control import AffineDynamics, ControlError
from tenseg.dynamics import rod_model
from tenseg.topologies import class1_prism, pinned_rod

MODELS = models()


def _with_rest_lengths(model, x, u):
    """The rod model whose strings, at the state x, pull with the force densities u:
    l0 = ||s|| (1 - u / kappa) (6.6)."""
    s = model.structure
    props = s.member_properties
    lengths = np.linalg.norm(AffineDynamics(model).string_vectors(x), axis=0)
    kappa = props.stiffness[s.n_bars:]
    l0 = lengths * (1.0 - u / kappa)
    assert np.all(l0 > 0)
    return rod_model(s.replace(rest_length=np.r_[props.rest_length[:s.n_bars], l0]),
                     formulation=model.formulation, reference=model.sigma,
                     gravity=model.gravity)


@pytest.mark.parametrize("name", list(MODELS))
def test_eq_6_10_with_u_equals_the_rod_model_rhs_book_line_3991(name):
    # M q'' = g + H Phi^T w - H Phi^T B u: with u the force densities of strings of rest
    # lengths ||s|| (1 - u/kappa), the rod model's own right-hand side (5.49)-(5.51)
    model = MODELS[name]
    dyn = AffineDynamics(model)
    rng = np.random.default_rng(1)
    for seed in range(3):
        x = moving_state(model, seed)
        u = rng.uniform(0.0, 2.0, dyn.n_strings)  # kappa = 10 N/m: rest lengths > 0
        plant = _with_rest_lengths(model, x, u)
        want = plant.rhs(0.0, x)
        got = dyn.rhs(x, u)
        np.testing.assert_allclose(got, want, rtol=0, atol=1e-12 * np.abs(want).max())


@pytest.mark.parametrize("name", list(MODELS))
def test_eq_6_10_the_books_dense_form_book_line_3991(name):
    # q'' = M(q)^-1 (g + H Phi^T w - H Phi^T B(q) u) with the dense M, H, g of (6.5)
    # and B of (6.9)
    model = MODELS[name]
    dyn = AffineDynamics(model)
    nq = dyn.n_coordinates
    x = moving_state(model, 4)
    u = np.random.default_rng(2).uniform(0, 3, dyn.n_strings)
    q, qd = x[:nq], x[nq:]
    M, H, g, B = dyn.mass_matrix(q), dyn.input_gain(q), dyn.drift(q, qd), dyn.B(q)
    Phi = model.Phi.toarray()
    book = np.linalg.solve(M, g + H @ dyn.external_coordinate_forces() - H @ Phi.T @ B @ u)
    np.testing.assert_allclose(dyn.accelerations(x, u), book, rtol=0,
                               atol=1e-12 * np.abs(book).max())


def test_eq_6_9_B_columns_are_the_string_vectors_at_their_nodes_book_line_3985():
    # column i of B(q) = (C_Si^T C_Si kron I)(Phi q + y): +s_i at the string's end node,
    # -s_i at its start node, zero elsewhere
    model = MODELS["constrained"]
    dyn = AffineDynamics(model)
    x = moving_state(model, 5)
    q = x[:dyn.n_coordinates]
    B = dyn.B(q)
    S = dyn.string_vectors(x)
    Cs = model.C_s.toarray()
    for i in range(dyn.n_strings):
        col = B[:, i].reshape(-1, 3).T
        np.testing.assert_allclose(col, np.outer(S[:, i], Cs[i]), atol=1e-15)
    # and S = N C_S^T with the model's nodes
    np.testing.assert_allclose(S, model.nodes(x) @ Cs.T, atol=1e-14)


def test_lemma_6_1_blocks_of_example_5_8_book_line_3907():
    # q = (b_1, z_2, b_2, z_3, b_3): z_1 empty (pinned), E_2 the xy-plane, E_3 the y-axis
    dyn = AffineDynamics(MODELS["constrained"])
    sizes = [(zc.size, bc.size) for zc, bc in dyn.rod_columns]
    assert sizes == [(0, 3), (2, 3), (1, 3)]
    np.testing.assert_array_equal(dyn.E[1], [[1, 0], [0, 1], [0, 0]])
    np.testing.assert_array_equal(dyn.E[2], [[0], [1], [0]])
    # the mass matrix of a pinned rod (sigma = 0: f = m l / 2, J = m l^2 / 3) is the identity
    # (q = b only), H = J^-1 P(b)
    pin = AffineDynamics(MODELS["pinned"])
    b = np.array([0.0, -np.sqrt(2), 1]) / np.sqrt(3)
    np.testing.assert_allclose(pin.mass_matrix(b), np.eye(3))
    np.testing.assert_allclose(pin.input_gain(b), 3.0 * (np.eye(3) - np.outer(b, b)))


def test_free_rod_is_the_special_case_z_r_e_identity_book_line_3937():
    # the free formulation (r at the centre of mass, f = 0): M = diag(m I, I), g = (0, -w^2 b)
    dyn = AffineDynamics(MODELS["free"])
    x = moving_state(MODELS["free"], 6)
    nq = dyn.n_coordinates
    M = dyn.mass_matrix(x[:nq])
    assert all(np.array_equal(E, np.eye(3)) for E in dyn.E)
    np.testing.assert_allclose(M, np.eye(nq), atol=1e-15)  # 1 kg rods
    g = dyn.drift(x[:nq], x[nq:])
    for zc, _ in dyn.rod_columns:
        np.testing.assert_array_equal(g[zc], 0.0)


def test_external_forces_are_the_loads_and_gravity():
    model = MODELS["loads+gravity"]
    dyn = AffineDynamics(model)
    x = moving_state(model, 8)
    # with every string slack (u = 0) the model's forces are the external ones alone
    slack = rod_model(model.structure.replace(rest_length=np.r_[
        model.structure.member_properties.rest_length[:3], np.full(12, 1e3)]), gravity=True)
    np.testing.assert_allclose(dyn.accelerations(x, np.zeros(12)),
                               slack.rhs(0.0, x)[model.n_coordinates:], atol=1e-12)


def test_models_the_law_cannot_take():
    s = soft(class1_prism())
    with pytest.raises(ControlError, match="damping"):
        AffineDynamics(rod_model(s, damping=1.0))
    with pytest.raises(ControlError, match="RodModel"):
        AffineDynamics(s)
    bare = soft(pinned_rod()).replace(strings=np.zeros((0, 2), dtype=int),
                                      force_density=None, rest_length=None,
                                      stiffness=None, mass=None)
    with pytest.raises(ControlError, match="no strings"):
        AffineDynamics(rod_model(bare.with_mass(1.0)))
    with pytest.raises(ControlError, match="n_q"):
        AffineDynamics(rod_model(s.with_supports(SUPPORTS_5_8))).B(np.zeros(3))


def test_rod_forces_are_the_bar_force_densities_at_an_equilibrium():
    # the prism of Example 5.4 with its prestress (3.66): under u = the string force densities
    # it is at rest, and lambda_j / l_j^2 is the bar's force density (negative: compression)
    s = class1_prism()
    model = rod_model(soft(s))
    dyn = AffineDynamics(model)
    x = model.initial_state()
    sigma = s.force_density
    u = sigma[3:]
    assert np.abs(dyn.accelerations(x, u)).max() < 1e-12
    lam = dyn.rod_forces(x, u)
    np.testing.assert_allclose(lam / model.lengths ** 2, sigma[:3], rtol=1e-12)
    # the pinned rod with equal force densities 1/3: a compression of 1 N in the 1 m rod
    pin = rod_model(soft(pinned_rod()))
    assert AffineDynamics(pin).rod_forces(pin.initial_state(), np.full(3, 1 / 3))[0] == \
        pytest.approx(-1.0)
