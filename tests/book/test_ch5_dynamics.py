"""Chapter 5 examples, lemma and theorem (book lines 3231-3890): rods, maps, equations of motion.

One test per worked Example 5.1-5.9, Lemma 5.1 and the equations with
structure (5.21), (5.28)/(5.32), (5.37)-(5.40), (5.43), (5.49)-(5.50); each
cites its number and book line.  Book node and rod numbers are 1-based, the
code's 0-based: book node n_k is node k-1.  The examples are symbolic (no
printed digits), so the tolerances are those of rounding.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import quad

from tenseg.dynamics.model import rod_model
from tenseg.dynamics.rod import (
    RodInertia,
    constrained_acceleration,
    constrained_mass_matrix,
    lagrange_b_acceleration,
    lumped_rod,
    newton_b_acceleration,
    skew,
    uniform_rod,
)
from tenseg.topologies import class1_prism, pinned_rod

SIGMAS = np.linspace(0.0, 1.0, 11)


def _random_rod_state(rng: np.random.Generator, d: int = 3) -> tuple[np.ndarray, np.ndarray]:
    b = rng.standard_normal(d)
    b /= np.linalg.norm(b)
    bd = rng.standard_normal(d)
    return b, bd - b * (b @ bd)


def test_example_5_1_uniform_rod_moments_book_line_3334():
    # f(sigma) = m l (1 - 2 sigma) / 2, J(sigma) = m l^2 (1 - 3 sigma + 3 sigma^2) / 3, from the
    # definitions (book line 3309) integrated with rho(mu) = m (ERRATA 21; the printed m/l does
    # not integrate to m); rtol 1e-12: quadrature of a polynomial
    m, ell = 2.5, 1.7
    rod = uniform_rod(m, ell)
    assert quad(lambda mu: m, 0, 1)[0] == pytest.approx(m, rel=1e-14)
    for s in SIGMAS:
        f_num = quad(lambda eta: m * eta, -s * ell, (1 - s) * ell)[0] / ell
        J_num = quad(lambda eta: m * eta ** 2, -s * ell, (1 - s) * ell)[0] / ell
        got = rod.moments(s)
        assert got.m == m
        assert got.f == pytest.approx(f_num, rel=1e-12, abs=1e-14)
        assert got.J == pytest.approx(J_num, rel=1e-12)
        assert got.f == pytest.approx(0.5 * m * ell * (1 - 2 * s), abs=1e-14)
        assert got.J == pytest.approx(m * ell ** 2 * (1 - 3 * s + 3 * s * s) / 3, rel=1e-14)
        # Schur complement m - f^2/J = m / (4 (1 - 3 sigma + 3 sigma^2)) > 0: J > 0 (5.14)
        assert got.schur_complement() == pytest.approx(m / (4 * (1 - 3 * s + 3 * s * s)),
                                                       rel=1e-13)
        assert rod.is_positive_definite(s)
        assert np.all(np.linalg.eigvalsh(rod.kinetic_matrix(s)) > 0)
    # the familiar values: f(1/2) = 0, J(1/2) = m l^2/12; f(0) = m l/2, J(0) = m l^2/3
    assert rod.moments(0.5) == pytest.approx((m, 0.0, m * ell ** 2 / 12), rel=1e-15)
    assert rod.moments(0.0) == pytest.approx((m, m * ell / 2, m * ell ** 2 / 3), rel=1e-15)
    assert rod.center_of_mass == 0.5
    # 1 - 3 sigma + 3 sigma^2 has no real root ("two imaginary roots")
    assert np.all(np.iscomplex(np.roots([3.0, -3.0, 1.0])))


def test_example_5_2_lumped_masses_book_line_3364():
    # f = l sum m_k (mu_k - sigma), J = l^2 sum m_k (mu_k - sigma)^2
    ell = 2.0
    mk, muk = np.array([0.3, 1.2, 0.5]), np.array([0.0, 0.4, 1.0])
    rod = lumped_rod(mk, muk, ell)
    assert rod.mass == pytest.approx(2.0, rel=1e-15)
    for s in SIGMAS:
        got = rod.moments(s)
        assert got.f == pytest.approx(ell * np.sum(mk * (muk - s)), rel=1e-14, abs=1e-15)
        assert got.J == pytest.approx(ell ** 2 * np.sum(mk * (muk - s) ** 2), rel=1e-14)
        # m - f^2/J >= 0, and > 0 because the masses are at different points: J > 0
        assert got.schur_complement() > 0
        assert rod.is_positive_definite(s)
    # f vanishes at the centre of mass
    assert rod.moments(rod.center_of_mass).f == pytest.approx(0.0, abs=1e-15)
    # K = 2: m - f^2/J = l^2 m1 m2 (mu1 - mu2)^2 / J for all sigma
    two = lumped_rod([0.7, 1.1], [0.2, 0.9], ell)
    for s in SIGMAS:
        g = two.moments(s)
        assert g.schur_complement() == pytest.approx(
            ell ** 2 * 0.7 * 1.1 * (0.2 - 0.9) ** 2 / g.J, rel=1e-13)
    # one point mass (or all at one point): only semidefinite
    one = lumped_rod([1.0], [0.3], ell)
    assert not one.is_positive_definite(0.0)
    assert np.linalg.eigvalsh(one.kinetic_matrix(0.0))[0] == pytest.approx(0.0, abs=1e-14)


def test_example_5_3_pinned_rod_configuration_map_book_line_3402():
    # N = Q [[1, 1, 0, 0, 0], [0, l, 0, 0, 0]] + [0, 0, n3, n4, n5], r = v(0) at the pin
    ell = 1.3
    s = pinned_rod(length=ell)
    model = rod_model(s)
    assert model.formulation == "constrained"
    assert model.sigma[0] == 0.0
    Psi_T = np.array([[1, 1, 0, 0, 0], [0, ell, 0, 0, 0]], dtype=float)
    np.testing.assert_allclose(model.Psi.toarray().T, Psi_T, rtol=1e-15)
    Y = s.nodes.copy()
    Y[:, :2] = 0.0
    np.testing.assert_array_equal(model.Y, Y)
    x = model.initial_state()
    R, B = model.rod_coordinates(x)
    np.testing.assert_allclose(np.hstack([R, B]) @ Psi_T + Y, s.nodes, atol=1e-15)


def test_examples_5_5_to_5_7_rod_on_a_plane_book_line_3632():
    # r_z = 0: D = [0 0 1], r_bar = 0, D^+ = [0 0 1]^T, E = [I_2; 0] (Example 5.7), and
    # Phi = [[E, 0], [E, l I], [0, 0], [0, 0], [0, 0]], y = (0, 0, n3, n4, n5) (5.44)
    ell = 1.0
    base = pinned_rod(length=ell)
    s = base.with_supports([(0, "z"), (2, "xyz"), (3, "xyz"), (4, "xyz")])
    model = rod_model(s)
    con = model.constraints[0]
    np.testing.assert_array_equal(con.D, [[0.0, 0.0, 1.0]])
    np.testing.assert_array_equal(con.r_bar, [0.0])
    np.testing.assert_array_equal(con.D_pinv, [[0.0], [0.0], [1.0]])
    E = np.array([[1.0, 0.0], [0.0, 1.0], [0.0, 0.0]])
    np.testing.assert_array_equal(con.E, E)
    Phi = np.zeros((15, 5))
    Phi[0:3, 0:2] = E
    Phi[3:6, 0:2] = E
    Phi[3:6, 2:5] = ell * np.eye(3)
    np.testing.assert_allclose(model.Phi.toarray(), Phi, rtol=1e-15)
    y = np.concatenate([np.zeros(6), s.nodes[:, 2:].T.ravel()])
    np.testing.assert_allclose(model.y, y, rtol=1e-15)
    # Phi differs from Psi kron I_3 (15 x 6, book line 3650): z has 2 entries, not 3
    assert model.Phi.shape == (15, 5)
    # n = Phi q + y at the model's state
    x = model.initial_state()
    np.testing.assert_allclose(model.Phi @ x[:5] + model.y, s.nodes.T.ravel(), atol=1e-15)


def _book_prism():
    """Example 5.4's prism with the book's rod vectors b_j = (n_{2j-1} - n_{2j}) / l_j."""
    s = class1_prism()
    return s.replace(bars=s.bars[:, ::-1])


def test_example_5_4_class1_prism_book_line_3596():
    s = _book_prism()
    ell = s.bar_lengths
    model = rod_model(s)
    assert model.formulation == "free"
    # Psi is n x 2k = 6 x 6 (ERRATA 23, 24): the printed 2 x 6 lacks a 1 and is its transpose
    # of one rod block; column j = rod j, column 3 + j = eta of its nodes (+l/2 at the bottom
    # node n_{2j-1}, -l/2 at the top n_{2j}, for b_j = (n_{2j-1} - n_{2j}) / l_j)
    Psi = np.zeros((6, 6))
    for j in range(3):
        Psi[2 * j: 2 * j + 2, j] = 1.0
        Psi[2 * j, 3 + j] = ell[j] / 2
        Psi[2 * j + 1, 3 + j] = -ell[j] / 2
    np.testing.assert_allclose(model.Psi.toarray(), Psi, rtol=1e-15)
    # R = (n1 + n2)/2 ..., B = (n1 - n2)/l1 ...
    R, B = model.rod_coordinates(model.initial_state())
    N = s.nodes
    np.testing.assert_allclose(R, 0.5 * (N[:, 0::2] + N[:, 1::2]), atol=1e-15)
    np.testing.assert_allclose(B, (N[:, 0::2] - N[:, 1::2]) / ell, atol=1e-15)
    # f_j = 0 and J_j = m_j l_j^2 / 12 (uniform rods, r at the centre)
    np.testing.assert_allclose(model.f, 0.0, atol=1e-15)
    np.testing.assert_allclose(model.J, model.masses * ell ** 2 / 12, rtol=1e-15)
    # C_S: the 9 printed rows (with the opposite row sign: the book's rows are +1 at the first
    # node), then the three diagonals n2-n5, n4-n1, n6-n3 the printed matrix lacks: 12 strings
    printed = np.array([[1, 0, -1, 0, 0, 0], [0, 0, 1, 0, -1, 0], [-1, 0, 0, 0, 1, 0],
                        [0, 1, 0, -1, 0, 0], [0, 0, 0, 1, 0, -1], [0, -1, 0, 0, 0, 1],
                        [0, 1, -1, 0, 0, 0], [0, 0, 0, 1, -1, 0], [-1, 0, 0, 0, 0, 1]])
    Cs = model.C_s.toarray()
    assert Cs.shape == (12, 6)
    np.testing.assert_array_equal(-Cs[:9], printed)
    pairs = {tuple(sorted(np.flatnonzero(row))) for row in Cs[9:]}
    assert pairs == {(1, 4), (0, 3), (2, 5)}
    # every pair of nodes on different rods is a string
    allpairs = {tuple(sorted(np.flatnonzero(row))) for row in Cs}
    assert allpairs == {(i, j) for i in range(6) for j in range(i + 1, 6) if i // 2 != j // 2}
    # the prism is an equilibrium: zero accelerations at rest (rounding of the prestress)
    x = model.initial_state()
    acc = model.rhs(0.0, x)[model.n_coordinates:]
    scale = np.abs(model.generalized_forces(x)).max() / model.masses.min()
    assert np.abs(acc).max() < 1e-9 * scale


def _example_5_8_structure():
    """Rod 1's bottom node pinned at the origin, rod 2's on the xy-plane, rod 3's on the y-axis."""
    return class1_prism().with_supports([(0, "xyz"), (2, "z"), (4, "xz")])


def test_example_5_8_constrained_prism_book_line_3720():
    s = _example_5_8_structure()
    model = rod_model(s)
    ell, m = model.lengths, model.masses
    assert model.formulation == "constrained"
    # r_j = v(0): sigma_j = 0, f_j = m_j l_j / 2, J_j = m_j l_j^2 / 3 (ERRATA 22: not m l / 3)
    np.testing.assert_array_equal(model.sigma, 0.0)
    np.testing.assert_allclose(model.f, m * ell / 2, rtol=1e-15)
    np.testing.assert_allclose(model.J, m * ell ** 2 / 3, rtol=1e-15)
    c1, c2, c3 = model.constraints
    assert c1.rank == 3 and c1.E.shape == (3, 0)           # r_1 = 0 (5.48): q_1 = b_1
    np.testing.assert_array_equal(c1.r_bar, [0.0, 0.0, 0.0])
    np.testing.assert_array_equal(c2.D, [[0.0, 0.0, 1.0]])
    np.testing.assert_array_equal(c2.E, [[1.0, 0.0], [0.0, 1.0], [0.0, 0.0]])
    np.testing.assert_allclose(c2.r_bar, [0.0], atol=1e-15)
    np.testing.assert_array_equal(c3.D, [[1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    np.testing.assert_array_equal(c3.E, [[0.0], [1.0], [0.0]])
    np.testing.assert_allclose(c3.r_bar, [0.0, 0.0], atol=1e-15)
    # q in R^12 is (b_1, z_2, b_2, z_3, b_3)
    assert model.n_coordinates == 12
    x = model.initial_state()
    q = x[:12]
    R, B = model.rod_coordinates(x)
    np.testing.assert_allclose(q[0:3], B[:, 0], rtol=1e-15)
    np.testing.assert_allclose(q[3:5], R[:2, 1], rtol=1e-15)
    np.testing.assert_allclose(q[5:8], B[:, 1], rtol=1e-15)
    np.testing.assert_allclose(q[8:9], R[1:2, 2], rtol=1e-15)
    np.testing.assert_allclose(q[9:12], B[:, 2], rtol=1e-15)
    # the six constraints remove the six rigid-body modes: 12 = 3 * 6 - 6 coordinates


def test_example_5_9_phi_book_line_3735():
    # Phi in R^{15 x 12} for the 5 nodes that move (the fixed origin n_1 dropped):
    # rows n2: [l1 I, 0, 0, 0, 0]; n3: [0, E2, 0, 0, 0]; n4: [0, E2, l2 I, 0, 0];
    # n5: [0, 0, 0, E3, 0]; n6: [0, 0, 0, E3, l3 I]; y = 0.  (The example prints no
    # connectivity matrix, ERRATA 23; it is Example 5.4's.)
    model = rod_model(_example_5_8_structure())
    ell = model.lengths
    E2 = np.array([[1.0, 0.0], [0.0, 1.0], [0.0, 0.0]])
    E3 = np.array([[0.0], [1.0], [0.0]])
    I3 = np.eye(3)
    blocks = [(slice(0, 3), slice(0, 3), ell[0] * I3),
              (slice(3, 6), slice(3, 5), E2),
              (slice(6, 9), slice(3, 5), E2), (slice(6, 9), slice(5, 8), ell[1] * I3),
              (slice(9, 12), slice(8, 9), E3),
              (slice(12, 15), slice(8, 9), E3), (slice(12, 15), slice(9, 12), ell[2] * I3)]
    book = np.zeros((15, 12))
    for r, c, v in blocks:
        book[r, c] = v
    Phi = model.Phi.toarray()
    assert Phi.shape == (18, 12)
    np.testing.assert_array_equal(Phi[:3], 0.0)  # node n1 is the fixed origin
    np.testing.assert_allclose(Phi[3:], book, rtol=1e-15)
    np.testing.assert_allclose(model.y, 0.0, atol=1e-15)
    # and n = Phi q + y reproduces the nodes
    x = model.initial_state()
    np.testing.assert_allclose(Phi @ x[:12] + model.y, model.structure.nodes.T.ravel(),
                               atol=1e-15)


def test_lemma_5_1_mass_matrix_nonsingular_book_line_3708():
    # J > 0 (positive definite kinetic matrix): M(q) of (5.50) nonsingular for unit b, any E
    rng = np.random.default_rng(51)
    rod = uniform_rod(1.3, 0.9)
    for trial in range(60):
        s = float(rng.uniform(0, 1))
        b, _ = _random_rod_state(rng)
        p = trial % 4
        E = np.linalg.qr(rng.standard_normal((3, 3)))[0][:, :p]
        M = constrained_mass_matrix(rod.moments(s), b, E)
        sv = np.linalg.svd(M, compute_uv=False)
        # the smallest singular value is bounded below by the Schur complement (book line 3880)
        assert sv[-1] > 1e-3 * sv[0]
        assert abs(np.linalg.det(M)) > 0
    # only semidefinite: all the mass at mu = 0.3, r = v(0): m = f^2 / J, Sigma = f^2/J E^T u u^T E
    # has rank 1, so M(q) is singular once E has two columns (or E^T b = 0)
    point = lumped_rod([1.0], [0.3], 1.0).moments(0.0)
    b = np.array([0.0, 0.6, 0.8])
    E2 = np.eye(3)[:, :2]
    sv = np.linalg.svd(constrained_mass_matrix(point, b, E2), compute_uv=False)
    assert sv[-1] < 1e-14 * sv[0]
    E1 = np.array([[1.0], [0.0], [0.0]])  # E^T b = 0
    sv = np.linalg.svd(constrained_mass_matrix(point, b, E1), compute_uv=False)
    assert sv[-1] < 1e-14 * sv[0]


def test_eq_5_28_newton_equals_eq_5_32_lagrange_book_line_3481():
    # b'' from the torques (5.26) and from the multiplier (5.31)-(5.32) agree, rtol 1e-12
    rng = np.random.default_rng(528)
    for _ in range(30):
        b, bd = _random_rod_state(rng)
        J = float(rng.uniform(0.1, 3.0))
        eta = rng.uniform(-1, 1, 4)
        forces = rng.standard_normal((4, 3))
        tau = sum(e * skew(b) @ fi for e, fi in zip(eta, forces, strict=True))
        f_b = (eta[:, None] * forces).sum(axis=0)
        # sum of torques = b~ f_b (book line 3448)
        np.testing.assert_allclose(tau, skew(b) @ f_b, atol=1e-14)
        newton = newton_b_acceleration(b, bd, J, tau)
        lagrange = lagrange_b_acceleration(b, bd, J, f_b)
        np.testing.assert_allclose(newton, lagrange, rtol=1e-12, atol=1e-13)
        # (5.25): b . b'' + ||b'||^2 = 0
        assert b @ lagrange + bd @ bd == pytest.approx(0.0, abs=1e-12)


def _dense_forces(model, x):
    """F_Q of (5.21) with dense matrices: [W - N C_S^T Gamma C_S] Psi."""
    N = model.nodes(x)
    Cs = model.C_s.toarray()
    S = N @ Cs.T
    length = np.linalg.norm(S, axis=0)
    kappa = model.structure.member_properties.stiffness[model.n_rods:]
    l0 = model.structure.member_properties.rest_length[model.n_rods:]
    gamma = np.maximum(0.0, kappa * (length - l0) / length)   # (5.20)
    W = np.zeros_like(N) if model.structure.loads is None else model.structure.loads
    return (W - N @ Cs.T @ np.diag(gamma) @ Cs) @ model.Psi.toarray()


def _moving_state(model, seed):
    rng = np.random.default_rng(seed)
    x = model.perturbed_state(0.02, seed=seed).copy()
    nq = model.n_coordinates
    x[nq:] = rng.standard_normal(nq)
    return model.project(x)


def test_theorem_5_1_matrix_form_book_line_3560():
    # (Q'' + Q Xi) M = F_Q with Xi = diag(0, xi_j) (5.39), xi_j of (5.40); F_Q of (5.21)
    s = class1_prism().with_loads(np.random.default_rng(3).standard_normal((3, 6)))
    model = rod_model(s)
    assert model.formulation == "free"
    x = _moving_state(model, 7)
    FQ = _dense_forces(model, x)
    np.testing.assert_allclose(model.generalized_forces(x), FQ, rtol=1e-12,
                               atol=1e-12 * np.abs(FQ).max())
    k, nq = model.n_rods, model.n_coordinates
    Q = np.hstack(model.rod_coordinates(x))
    Qd = np.hstack(model.rod_velocities(x))
    Qdd = model.rhs(0.0, x)[nq:].reshape(2 * k, 3).T
    B, Bd, FB = Q[:, k:], Qd[:, k:], FQ[:, k:]
    J = model.J
    xi = (Bd * Bd).sum(0) / (B * B).sum(0) + (B * FB).sum(0) / (J * (B * B).sum(0))
    Xi = np.diag(np.concatenate([np.zeros(k), xi]))
    lhs = (Qdd + Q @ Xi) @ model.M
    np.testing.assert_allclose(lhs, FQ, rtol=1e-10, atol=1e-10 * np.abs(FQ).max())
    # column by column this is (5.30) with (5.31) for every rod
    for j in range(k):
        np.testing.assert_allclose(Qdd[:, k + j], lagrange_b_acceleration(
            B[:, j], Bd[:, j], J[j], FB[:, j]), rtol=1e-10, atol=1e-8)


def test_eq_5_43_generalized_forces_on_q_book_line_3645():
    # f_q = Phi^T w - Phi^T (C_S^T Gamma C_S kron I_3)(Phi q + y), dense, for Example 5.8
    s = _example_5_8_structure()
    s = s.with_loads(np.random.default_rng(4).standard_normal((3, 6)))
    model = rod_model(s)
    x = _moving_state(model, 11)
    nq = model.n_coordinates
    Phi, y = model.Phi.toarray(), model.y
    n = Phi @ x[:nq] + y
    Cs = model.C_s.toarray()
    N = n.reshape(-1, 3).T
    length = np.linalg.norm(N @ Cs.T, axis=0)
    props = model.structure.member_properties
    kappa, l0 = props.stiffness[3:], props.rest_length[3:]
    gamma = np.maximum(0.0, kappa * (length - l0) / length)
    w = s.loads.T.ravel()
    fq = Phi.T @ w - Phi.T @ np.kron(Cs.T @ np.diag(gamma) @ Cs, np.eye(3)) @ n
    got = model.coordinate_forces(x)
    np.testing.assert_allclose(got, fq, rtol=1e-11, atol=1e-11 * np.abs(fq).max())


def test_eq_5_49_constrained_equations_per_rod_book_line_3696():
    # the model's vectorised solve equals the dense solve of M(q) q'' + g = H f_q (5.49)-(5.50)
    # rod by rod for Example 5.8 (fixed, planar and line-constrained reference points)
    model = rod_model(_example_5_8_structure(), gravity=True)
    x = _moving_state(model, 5)
    nq = model.n_coordinates
    qdd = model.rhs(0.0, x)[nq:]
    fq = model.coordinate_forces(x)
    q, qd = x[:nq], x[nq:]
    at = 0
    for j, con in enumerate(model.constraints):
        p = con.E.shape[1]
        sl = slice(at, at + p + 3)
        b, bd = q[at + p: at + p + 3], qd[at + p: at + p + 3]
        ref = constrained_acceleration(model.inertia(j), b, bd, con.E, fq[at:at + p],
                                       fq[at + p: at + p + 3])
        np.testing.assert_allclose(qdd[sl], ref, rtol=1e-10,
                                   atol=1e-10 * np.abs(ref).max())
        at += p + 3
    assert at == nq


def test_eq_5_10_kinetic_energy_book_line_3316():
    # T = 1/2 int rho |v'|^2 dmu = 1/2 q'^T (J(sigma) kron I) q' for the uniform rod
    rng = np.random.default_rng(10)
    m, ell = 1.5, 0.8
    for s in (0.0, 0.3, 0.5, 1.0):
        _, bd = _random_rod_state(rng)
        rd = rng.standard_normal(3)
        T_num = quad(lambda mu, s=s, rd=rd, bd=bd: 0.5 * m * np.sum(
            (rd + ell * (mu - s) * bd) ** 2), 0, 1)[0]
        Jm = uniform_rod(m, ell).kinetic_matrix(s)
        qd = np.concatenate([rd, bd])
        assert 0.5 * qd @ np.kron(Jm, np.eye(3)) @ qd == pytest.approx(T_num, rel=1e-12)
    # and the model's kinetic energy is this sum over rods
    model = rod_model(class1_prism(), reference="start")
    x = _moving_state(model, 2)
    R, B = model.rod_velocities(x)
    T = sum(0.5 * np.concatenate([R[:, j], B[:, j]]) @ np.kron(
        model.inertia(j).kinetic_matrix(), np.eye(3)) @ np.concatenate([R[:, j], B[:, j]])
        for j in range(3))
    assert model.energy(x).kinetic == pytest.approx(T, rel=1e-12)


def test_rod_inertia_is_the_books_triple():
    assert RodInertia(1.0, 0.5, 1 / 3).is_positive_definite()
