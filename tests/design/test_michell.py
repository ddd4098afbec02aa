"""tenseg.design.michell: Chapter 4 closed forms against the general machinery (lines 2591-3230).

The recursion (4.14)-(4.23) against the general equilibrium solver and the LP prestress on
the generated structure, Theorem 4.2's sign pattern, J_q = q J_1, the optimum (4.26)-(4.33)
against a numerical minimisation, the thresholds of Sec. 4.6, the joint-mass optimum, the
design and its cross-validation, and bad input.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from scipy.optimize import brentq, minimize, minimize_scalar

import tenseg
from tenseg.design.michell import (
    MAX_BUILD_ORDER,
    check_michell,
    michell_band_matrices,
    michell_continuous_spiral,
    michell_cost,
    michell_cost_limit,
    michell_design,
    michell_forces,
    michell_geometry,
    michell_joint_complexity,
    michell_joint_cost,
    michell_load_forces,
    michell_node_index,
    michell_normalized_cost,
    michell_optimal_beta,
    michell_optimal_cost,
    michell_optimal_phi,
    michell_optimum,
    michell_overlap_rho,
    michell_parameters,
    michell_sign_pattern,
    michell_spiral,
    michell_total_angle,
    michell_total_angle_limit,
    michell_volume,
)
from tenseg.design.verification import verify_design
from tenseg.errors import StructureError
from tenseg.materials import STEEL, Material
from tenseg.topologies import michell_topology

RHO_PI = math.exp(-math.pi)
# (phi, beta) with q phi < pi for every q tested: phi = SPAN / q
BETAS = (0.3, math.pi / 6, 0.9, 1.3)


def _phi(q: int, span: float = 2.0, beta: float = 0.0) -> float:
    """phi with q phi <= span < pi and phi + 2 beta < pi (4.24)."""
    return min(span / q, 0.9 * (math.pi - 2 * beta))


def _random_loads(q: int, rng: np.random.Generator, count: int | None = None) -> np.ndarray:
    """Loads (2, n_nodes) at random free nodes (count of them; all free nodes if None)."""
    n = (q + 1) * (q + 2) // 2
    free = np.arange(n - (q + 1))
    pick = free if count is None else rng.choice(free, size=min(count, free.size),
                                                 replace=False)
    W = np.zeros((2, n))
    W[:, pick] = rng.normal(size=(2, pick.size))
    return W


# ---------------------------------------------------------------------------
# Force propagation against the general solver (Theorem 4.1)
# ---------------------------------------------------------------------------

@pytest.mark.parametrize("q", range(1, 13))
@pytest.mark.parametrize("beta", BETAS)
def test_recursion_equals_general_solver_single_load(q: int, beta: float) -> None:
    """(4.14)-(4.17) with one load at n_00 = solve_member_forces on the generated structure
    (foundation nodes as supports; determinate, so unique).  rtol 1e-10: rounding of a
    q-band recursion against a sparse least-squares solve."""
    phi = _phi(q, 2.2, beta)
    for theta in (math.pi / 2, 0.3, -2.0, math.pi):
        s = michell_topology(q, phi, beta, r0=1.7, theta=theta, w=5.0)
        x = s.force_density * s.lengths
        r = tenseg.solve_member_forces(s, loads=s.loads)
        np.testing.assert_allclose(r.force, x, rtol=0, atol=1e-10 * np.abs(x).max())
        assert r.residual < 1e-12
        if theta == math.pi / 2:      # and the LP prestress with the same loads and supports
            p = tenseg.prestress(s, loads=s.loads)
            assert p.feasible
            np.testing.assert_allclose(p.force_density * s.lengths, x, rtol=0,
                                       atol=1e-10 * np.abs(x).max())


@pytest.mark.parametrize("q", range(1, 13))
@pytest.mark.parametrize("count", [2, 3, None])
def test_recursion_equals_general_solver_multiple_loads(q: int, count: int | None) -> None:
    """Theorem 4.1: loads at any free nodes; recursion vs solve_member_forces and vs the LP
    prestress (tenseg.prestress), which for a determinate truss with the bars and strings
    the recursion assigned has the unique equilibrium as its only admissible point."""
    rng = np.random.default_rng(100 * q + (count or 0))
    beta = 0.55
    phi = _phi(q, 2.5, beta)
    W = _random_loads(q, rng, count)
    s = michell_topology(q, phi, beta, r0=0.8, loads=W)
    np.testing.assert_array_equal(s.loads, W)
    x = s.force_density * s.lengths
    scale = np.abs(x).max()
    r = tenseg.solve_member_forces(s, loads=W)
    np.testing.assert_allclose(r.force, x, rtol=0, atol=1e-10 * scale)
    p = tenseg.prestress(s, loads=W)
    # "feasible", or "not_strictly_feasible" when a random load leaves a member nearly slack
    assert p.status in ("feasible", "not_strictly_feasible") and p.residual < 1e-10 * scale
    np.testing.assert_allclose(p.force_density * s.lengths, x, rtol=0, atol=1e-10 * scale)


def test_prestress_of_the_unloaded_truss() -> None:
    """Without loads the determinate truss has no self-stress: prestress says so (s = 0)."""
    s = michell_topology(4)
    p = tenseg.prestress(s, loads=np.zeros_like(s.loads))
    assert not p.feasible and "s = 0" in p.message


def test_load_formats_agree() -> None:
    """A mapping {(i, k): complex or 2-vector}, a complex [i, k] array and a (2, n) array."""
    q, phi, beta = 4, 0.3, 0.6
    rng = np.random.default_rng(3)
    W = _random_loads(q, rng)
    idx = michell_node_index(q)
    Wc = np.zeros((q + 1, q + 1), dtype=complex)
    mapping: dict[tuple[int, int], object] = {}
    for i in range(q + 1):
        for k in range(q + 1 - i):
            z = complex(W[0, idx[i, k]], W[1, idx[i, k]])
            Wc[i, k] = z
            mapping[(i, k)] = z if (i + k) % 2 else (z.real, z.imag)
    a = michell_load_forces(q, phi, beta, W)
    b = michell_load_forces(q, phi, beta, Wc)
    c = michell_load_forces(q, phi, beta, mapping)
    for other in (b, c):
        np.testing.assert_allclose(other.natural_force, a.natural_force, rtol=1e-14, atol=0)
        np.testing.assert_array_equal(other.loads, a.loads)


def test_foundation_loads_go_to_the_supports() -> None:
    q, phi, beta = 3, 0.4, 0.5
    r = michell_load_forces(q, phi, beta, {(0, 0): 1j, (1, 2): 5.0 + 2j, (3, 0): -4j})
    r0 = michell_load_forces(q, phi, beta, {(0, 0): 1j})
    np.testing.assert_array_equal(r.natural_force, r0.natural_force)


def test_forces_do_not_depend_on_r0() -> None:
    """Example 4.1 (line 2738): 'the forces do not depend directly on p_0 or r_0'."""
    W = {(0, 0): 1 + 2j, (1, 1): -0.5j, (0, 2): 0.3}
    a = michell_load_forces(5, 0.3, 0.7, W, r0=1.0)
    b = michell_load_forces(5, 0.3, 0.7, W, r0=13.0)
    np.testing.assert_allclose(a.natural_force, b.natural_force, rtol=1e-14)
    np.testing.assert_allclose(b.lengths, 13.0 * a.lengths, rtol=1e-14)


def test_michell_forces_is_the_single_load_case() -> None:
    f, t = michell_forces(6, 0.3, 0.6, 1.1, 2.5)
    r = michell_load_forces(6, 0.3, 0.6, {(0, 0): 2.5 * complex(math.cos(1.1), math.sin(1.1))})
    np.testing.assert_array_equal(f, r.spiral)
    np.testing.assert_array_equal(t, r.conjugate)


@pytest.mark.parametrize("q", [1, 2, 5, 9])
def test_band_matrices_4_20_to_4_23(q: int) -> None:
    """x_{alpha+1} = A_alpha x_alpha + B_alpha u_alpha (4.20), with the blocks of (4.22)-(4.23),
    reproduces the node recursion band by band; Lemma 4.1: y_{alpha+1}^T A_alpha = y_alpha^T."""
    beta = 0.65
    phi = _phi(q, 2.0, beta)
    rng = np.random.default_rng(q)
    W = _random_loads(q, rng)
    r = michell_load_forces(q, phi, beta, W, r0=1.3)
    idx = michell_node_index(q)
    z = W[0] + 1j * W[1]
    x = r.band(0)
    w00 = z[idx[0, 0]]
    _, B0 = michell_band_matrices(0, phi, beta, np.angle(w00))
    # (4.15): x_0 = Phi_00 w_00; B's first block is Phi / p (normalisation p = 1)
    np.testing.assert_allclose(x, B0[0:2, 0] * abs(w00) * r.lengths[0], rtol=1e-13)
    for alpha in range(q - 1):
        k = np.arange(alpha + 2)
        i = alpha + 1 - k
        w = z[idx[i, k]]
        theta = np.angle(w) - (i - k) * phi          # (4.12)
        A, B = michell_band_matrices(alpha, phi, beta, theta)
        assert A.shape == (2 * (alpha + 2), 2 * (alpha + 1)) and B.shape == (2 * (alpha + 2),
                                                                             alpha + 2)
        nxt = A @ x + B @ np.abs(w) * r.lengths[alpha + 1]
        np.testing.assert_allclose(nxt, r.band(alpha + 1), rtol=0,
                                   atol=1e-12 * np.abs(nxt).max())
        y0 = np.tile([1.0, -1.0], alpha + 1)
        y1 = np.tile([1.0, -1.0], alpha + 2)
        np.testing.assert_allclose(y1 @ A, y0, atol=1e-14)   # Lemma 4.1 (4.30), g + h = 2
        x = nxt


# ---------------------------------------------------------------------------
# Theorem 4.2 and J_q = q J_1
# ---------------------------------------------------------------------------

@pytest.mark.parametrize("q", [1, 2, 3, 5, 8, 12])
@pytest.mark.parametrize("beta", BETAS)
def test_theorem_4_2_sign_pattern(q: int, beta: float) -> None:
    phi = _phi(q, 1.9, beta)
    if not phi + 2 * beta < math.pi:
        pytest.skip("(4.24) fails")
    inside = np.linspace(beta, math.pi - beta, 6)[1:-1]
    for theta in np.concatenate([inside, -inside]):
        sp = michell_sign_pattern(q, phi, beta, float(theta))
        assert sp.theorem_applies and sp.bending and sp.changed == ()
        assert sp.compressed == ("conjugates" if theta > 0 else "spirals")
        s = michell_topology(q, phi, beta, theta=float(theta))
        prefix = "mbar_" if theta > 0 else "m_"
        assert all(name.startswith(prefix) for name in s.bar_names)
    # outside beta < |theta| < pi - beta: Example 4.1's cases at n_00, and beyond
    for theta in (0.0, 0.5 * beta, -0.5 * beta, math.pi, math.pi - 0.5 * beta):
        sp = michell_sign_pattern(q, phi, beta, theta)
        assert not sp.theorem_applies and not sp.bending and sp.compressed == "mixed"
        if theta >= 0 and abs(theta) < beta:
            assert "mbar_0_0" in sp.changed             # t_00 < 0: both members pull
        if abs(theta) > math.pi - beta:
            assert "m_0_0" in sp.changed or "mbar_0_0" in sp.changed   # both push
        # the sign changes listed are exactly the members whose force has the other sign
        s = michell_topology(q, phi, beta, theta=theta)
        names = set(sp.changed)
        want_bar = "mbar_" if theta >= 0 else "m_"
        wrong = {n for n in s.bar_names if not n.startswith(want_bar)}
        wrong |= {n for n in s.string_names if n.startswith(want_bar)}
        assert wrong == names


def test_theorem_4_2_mixed_signs_beyond_the_tip() -> None:
    """For q > 1 a load just outside the range flips some members, not all (Fig. 4.6)."""
    q, phi, beta = 4, math.pi / 16, math.pi / 6
    sp = michell_sign_pattern(q, phi, beta, 0.9 * beta)
    assert 0 < len(sp.changed) < q * (q + 1)
    assert sp.changed[0].startswith("m") and "mbar_0_0" in sp.changed


@pytest.mark.parametrize("q", [1, 2, 4, 7, 12])
@pytest.mark.parametrize("beta", [0.35, 0.7, 1.1])
def test_J_q_equals_q_J_1(q: int, beta: float) -> None:
    """Lemma 4.1 / Theorem 4.3 (4.25): sum (t_ik - f_ik) p_{i+k} = q J_1 for one bending
    load, i.e. sum |F| l = r0 w sin|theta| J'_q.  rtol 1e-12: rounding only."""
    phi, r0, w = _phi(q, 1.5, beta), 1.4, 3.0
    if not phi + 2 * beta < math.pi:
        pytest.skip("(4.24) fails")
    for theta in np.linspace(beta, math.pi - beta, 5)[1:-1]:
        for sign in (1.0, -1.0):
            r = michell_load_forces(q, phi, beta, {(0, 0): w * np.exp(1j * sign * theta)},
                                    r0=r0)
            J = michell_cost(q, phi, beta, r0=r0, w=w, theta=sign * theta)
            J1 = michell_cost(1, phi, beta, r0=r0, w=w, theta=sign * theta)
            assert J == pytest.approx(q * J1, rel=1e-14)
            assert 2 * r.total_cost() == pytest.approx(J, rel=1e-12)   # lambda + gamma = 2
            assert np.sum(np.abs(r.natural_force) * np.concatenate(
                [r.lengths[michell_geometry(q, phi, beta).member_i
                           + michell_geometry(q, phi, beta).member_k]] * 2)) * 2 == \
                pytest.approx(J, rel=1e-12)


def test_vectorised_cost() -> None:
    q = np.array([1, 2, 3])
    phi = np.array([[0.1], [0.2]])
    beta = 0.6
    got = michell_normalized_cost(q, phi, beta)
    assert got.shape == (2, 3)
    for r in range(2):
        for c in range(3):
            assert got[r, c] == pytest.approx(michell_normalized_cost(int(q[c]),
                                                                      float(phi[r, 0]), beta))


# ---------------------------------------------------------------------------
# The optimum (4.26)-(4.33) and its limits
# ---------------------------------------------------------------------------

@pytest.mark.parametrize("q", [1, 2, 3, 5, 10, 25])
@pytest.mark.parametrize("rho", [0.9, 0.5, 0.2, RHO_PI, 0.01])
def test_optimum_matches_numerical_minimisation(q: int, rho: float) -> None:
    """min J'_q(phi, beta) subject to a^q = rho = (4.26), (4.33), J'_q*; and
    tan(phi*) tan(2 beta*) = 1 (4.28).  Numerically, without the book's algebra (4.31)-(4.33):
    beta(phi) solves a(phi, beta)^q = rho by root finding, phi minimises J'_q(phi, beta(phi)).
    rtol 1e-9 on J'* and 1e-5 on the angles: the optimiser's tolerance (J' is flat there)."""
    opt = michell_optimum(rho, q)

    def beta_of(phi: float) -> float:      # a rises with beta on (0, (pi - phi)/2)
        return brentq(lambda b: q * math.log(math.sin(b) / math.sin(b + phi)) - math.log(rho),
                      1e-12, (math.pi - phi) / 2 - 1e-12, xtol=1e-15, rtol=1e-15)

    def J(phi: float) -> float:
        b = beta_of(phi)
        return q * math.sin(phi) / (math.sin(b) * math.sin(b + phi))

    res = minimize_scalar(J, bounds=(1e-6, math.pi / 2 - 1e-6), method="bounded",
                          options={"xatol": 1e-12})
    assert res.success
    assert res.fun == pytest.approx(opt.J_prime, rel=1e-9)
    np.testing.assert_allclose([res.x, beta_of(res.x)], [opt.phi, opt.beta], rtol=1e-5)
    if q <= 5:   # and a two-variable constrained search where SLSQP converges well
        res2 = minimize(lambda x: q * np.sin(x[0]) / (np.sin(x[1]) * np.sin(x[1] + x[0])),
                        np.array([0.8 * opt.phi, 0.9 * opt.beta]), method="SLSQP",
                        constraints=[{"type": "eq", "fun": lambda x: q * np.log(
                            np.sin(x[1]) / np.sin(x[1] + x[0])) - math.log(rho)}],
                        bounds=[(1e-9, math.pi / 2), (1e-9, math.pi / 2)],
                        options={"ftol": 1e-15, "maxiter": 1000})
        assert res2.success and res2.fun == pytest.approx(opt.J_prime, rel=1e-8)
    assert math.tan(opt.phi) * math.tan(2 * opt.beta) == pytest.approx(1.0, rel=1e-12)
    assert opt.a ** q == pytest.approx(rho, rel=1e-12)
    assert michell_normalized_cost(q, opt.phi, opt.beta) == pytest.approx(opt.J_prime,
                                                                          rel=1e-12)


def test_optimum_vectorised_and_consistent() -> None:
    rho = np.geomspace(1e-3, 0.999, 50)[:, None]
    q = np.arange(1, 30)[None, :]
    phi, beta = michell_optimal_phi(rho, q), michell_optimal_beta(rho, q)
    x = rho ** (1.0 / q)
    np.testing.assert_allclose(np.cos(phi), 2 / (1 / x + x), rtol=1e-13)        # (4.26)
    np.testing.assert_allclose(np.tan(phi), (1 / x - x) / 2, rtol=1e-10)         # (4.32)
    np.testing.assert_allclose(np.tan(beta), x, rtol=1e-14)
    # rtol 1e-10: 1/x - x cancels near rho = 1 (the module uses 2 q sinh(ln(1/rho)/q))
    np.testing.assert_allclose(michell_optimal_cost(rho, q), q * (1 / x - x), rtol=1e-10)
    np.testing.assert_allclose(michell_total_angle(rho, q), q * phi, rtol=1e-15)
    # J'_q* falls with q towards 2 ln(1/rho); q phi* rises towards ln(1/rho)
    J = michell_optimal_cost(rho, q)
    assert np.all(np.diff(J, axis=1) < 0) and np.all(J > michell_cost_limit(rho))
    assert np.all(michell_total_angle(rho, q) < michell_total_angle_limit(rho))
    assert np.all(np.diff(michell_total_angle(rho, q), axis=1) > 0)


def test_limits_which_is_which() -> None:
    """q phi* -> ln(1/rho) (line 2925) and J'_q* -> 2 ln(1/rho) (line 2978)."""
    for rho in (0.7, 0.1, RHO_PI):
        L = math.log(1 / rho)
        assert michell_total_angle_limit(rho) == pytest.approx(L, rel=1e-15)
        assert michell_cost_limit(rho) == pytest.approx(2 * L, rel=1e-15)
        assert float(michell_total_angle(rho, 10**6)) == pytest.approx(L, rel=1e-9)
        assert float(michell_optimal_cost(rho, 10**6)) == pytest.approx(2 * L, rel=1e-9)
        assert float(michell_optimal_beta(rho, 10**6)) == pytest.approx(math.pi / 4, rel=1e-5)


def test_relative_cost_thresholds_are_tight() -> None:
    """Sec. 4.6 (line 3031): J'_q*/J'_inf* within 7 % for q >= 5, within 2 % for q >= 10,
    for every rho in [e^-pi, 1); q = 4 and q = 9 miss them (worst case rho = e^-pi)."""
    rho = np.concatenate([np.geomspace(RHO_PI, 0.999999, 400), [RHO_PI]])
    ratio = {q: michell_optimal_cost(rho, q) / michell_cost_limit(rho) for q in range(1, 40)}
    for q in range(5, 40):
        assert ratio[q].max() < 1.07
    for q in range(10, 40):
        assert ratio[q].max() < 1.02
    assert ratio[4].max() > 1.07 and ratio[9].max() > 1.02
    # the ratio is sinh(s)/s, s = ln(1/rho)/q: largest at rho = e^-pi
    s = np.log(1 / rho) / 7
    np.testing.assert_allclose(ratio[7], np.sinh(s) / s, rtol=1e-12)


def test_overlap_rho_4_27() -> None:
    """(4.27): q phi* = pi exactly at rho_pi; rho_pi < e^-pi rising towards it (q >= 3)."""
    q = np.arange(3, 60)
    rp = michell_overlap_rho(q)
    np.testing.assert_allclose(michell_total_angle(rp, q), math.pi, rtol=1e-12)
    assert np.all(np.diff(rp) > 0) and np.all(rp < RHO_PI)
    assert float(michell_overlap_rho(10**5)) == pytest.approx(RHO_PI, rel=1e-4)
    # below rho_pi the optimal truss overlaps and cannot be generated
    opt = michell_optimum(0.99 * float(michell_overlap_rho(5)), 5)
    assert opt.overlaps
    with pytest.raises(StructureError, match="q phi"):
        michell_topology(5, opt.phi, opt.beta)


@pytest.mark.parametrize(("mu", "q_star"), [(0.001, 10), (0.01, 6), (0.05, 4)])
def test_joint_mass_optimum(mu: float, q_star: int) -> None:
    """Fig. 4.13 (line 3003), rho = e^-pi: q* = 10, 6, 4 ("around q = 10", "q <= 6")."""
    c = michell_joint_complexity(RHO_PI, mu)
    assert c.optimal_n == q_star
    assert c.optimal_mass_ratio == pytest.approx(
        float(michell_joint_cost(RHO_PI, q_star, mu)), rel=1e-15)
    assert list(c.local_minima) == [q_star]
    assert "ERRATA 18" in c.formula
    # the corrected sign: J_total > J'_q* > 0 (the printed form is negative)
    J = michell_joint_cost(RHO_PI, c.n, mu)
    assert np.all(J > michell_optimal_cost(RHO_PI, c.n)) and np.all(J > 0)


# ---------------------------------------------------------------------------
# Geometry and spirals
# ---------------------------------------------------------------------------

def test_geometry_matches_the_generator() -> None:
    g = michell_geometry(5, 0.25, 0.7, 2.0)
    s = michell_topology(5, 0.25, 0.7, 2.0)
    np.testing.assert_array_equal(g.nodes, s.nodes)
    assert g.node_names == s.node_names
    names = list(s.bar_names) + list(s.string_names)
    for j, name in enumerate(g.member_names):
        m = names.index(name)
        assert sorted(s.members[m]) == sorted(g.members[j])
        assert s.lengths[m] == pytest.approx(g.member_lengths[j], rel=1e-14)
    np.testing.assert_allclose(g.radii, 2.0 * g.a ** np.arange(6), rtol=1e-15)
    np.testing.assert_allclose(g.lengths, g.c * g.radii[:5], rtol=1e-15)
    assert list(g.foundation) == list(np.flatnonzero(s.supports[0]))


def test_discrete_spirals() -> None:
    """Definition 4.1: consecutive nodes n_ik, n_{i,k+1} are p_{i+k} apart, radii r0 a^l."""
    q, phi, beta, r0 = 4, math.pi / 16, math.pi / 6, 1.0
    a, c = michell_parameters(phi, beta)
    g = michell_geometry(q, phi, beta, r0)
    z = g.complex_nodes
    idx = michell_node_index(q)
    for i in range(q + 1):
        for conj in (False, True):
            pts = michell_spiral(q, phi, beta, r0, i=i, conjugate=conj)
            assert pts.shape == (2, q - i + 1)
            want = [z[idx[i, k]] if not conj else z[idx[k, i]] for k in range(q - i + 1)]
            np.testing.assert_allclose(pts[0] + 1j * pts[1], want, atol=1e-15)
            seg = np.abs(np.diff(pts[0] + 1j * pts[1]))
            np.testing.assert_allclose(seg, c * r0 * a ** (i + np.arange(q - i)), rtol=1e-13)


def test_continuous_spiral_is_the_limit() -> None:
    """Sec. 4.7.5: x(eta) = r0 e^{-eta cot beta} e^{-j eta}; the discrete spirals with q phi
    fixed approach it (Fig. 4.11: q phi = pi, beta = pi/4), the error falling like 1/q."""
    beta, span = math.pi / 4, math.pi
    curve = michell_continuous_spiral(beta, 1.0, angle=span, num=5)
    eta = np.linspace(0, span, 5)
    np.testing.assert_allclose(curve[0] + 1j * curve[1],
                               np.exp(-eta / math.tan(beta)) * np.exp(-1j * eta), atol=1e-15)
    errors = []
    for q in (3, 6, 12, 24, 48):
        pts = michell_spiral(q, span / q, beta)
        z = pts[0] + 1j * pts[1]
        eta = np.arange(q + 1) * span / q
        exact = np.exp(-eta / math.tan(beta)) * np.exp(-1j * eta)
        errors.append(np.abs(z - exact).max())
    assert all(0.4 * e1 < e2 < 0.6 * e1 for e1, e2 in itertools.pairwise(errors))
    assert errors[-1] < 0.03
    conj = michell_continuous_spiral(beta, 2.0, angle=1.0, num=7, family="conjugate")
    np.testing.assert_allclose(conj[1], -michell_continuous_spiral(beta, 2.0, angle=1.0,
                                                                    num=7)[1], atol=0)
    # the secant direction is independent of phi (line 3180): (a e^{j phi} - 1)/c = -e^{-j beta}
    for phi in (0.05, 0.3, 0.9):
        a, c = michell_parameters(phi, beta)
        assert (a * np.exp(1j * phi) - 1) / c == pytest.approx(-np.exp(-1j * beta), abs=1e-14)


# ---------------------------------------------------------------------------
# The design and its cross-validation
# ---------------------------------------------------------------------------

@pytest.mark.parametrize("q", range(1, 13))
@pytest.mark.parametrize("rho", [0.5, 0.2, RHO_PI])
def test_check_michell_agrees(q: int, rho: float) -> None:
    """Built at (phi*, beta*), solved by solve_member_forces, sized by yield: the mass is the
    closed form r0 w sin|theta| J'_q* rho_m / sigma to 1e-9 (rounding only)."""
    if michell_optimum(rho, q).overlaps:
        with pytest.raises(StructureError, match="overlaps"):
            check_michell(rho=rho, q=q)
        return
    c = check_michell(rho=rho, q=q, r0=2.0, w=1500.0, theta_deg=70.0)
    assert c.agrees and c.relative_difference < 1e-12, c.summary()
    assert c.members == q * (q + 1) and c.cases == 1 and max(c.residuals) < 1e-12


def test_verify_design_by_name() -> None:
    c = verify_design("michell", rho=0.3, q=5, theta_deg=-100.0)
    assert c.family == "michell" and c.agrees


def test_design_values_and_structure() -> None:
    r = michell_design(rho=0.25, q=6, r0=3.0, w=2000.0, theta_deg=80.0)
    opt = michell_optimum(0.25, 6)
    v = r.values
    assert r.family == "michell" and r.n == 6 and r.curve is None
    assert v["phi"] == opt.phi and v["beta"] == opt.beta
    assert v["J_prime"] == pytest.approx(6 * (0.25 ** (-1 / 6) - 0.25 ** (1 / 6)), rel=1e-14)
    assert v["J_prime_limit"] == pytest.approx(2 * math.log(4), rel=1e-15)
    assert v["total_angle"] == pytest.approx(6 * opt.phi, rel=1e-15)
    assert r.mass_ratio == v["J_prime"]
    vol = 3.0 * 2000.0 * math.sin(math.radians(80)) * v["J_prime"] / STEEL.yield_strength
    assert v["volume"] == pytest.approx(vol, rel=1e-14)
    assert v["volume"] == pytest.approx(float(michell_volume(6, opt.phi, opt.beta, r0=3.0,
                                                             w=2000.0,
                                                             theta=math.radians(80))),
                                        rel=1e-14)
    s = r.structure
    assert s is not None and s.n_members == 42
    assert all(n.startswith("mbar_") for n in s.bar_names)      # theta > 0: conjugates push
    assert s.total_mass == pytest.approx(v["mass"], rel=1e-12)
    assert r.total_mass == pytest.approx(v["mass"], rel=1e-12)  # the groups add up
    assert sum(g.count for g in r.groups) == 42
    data = r.to_dict()
    for key in ("phi", "beta", "J_prime", "J_prime_limit", "total_angle"):
        assert data[key] == pytest.approx(v[key])
    assert "optimal_q" not in data
    assert "design michell" in r.to_text()


def test_design_with_joint_mass() -> None:
    r = michell_design(rho=RHO_PI, joint_mass=0.01, build=False)
    assert r.n == 6 and r.values["optimal_q"] == 6 and r.structure is None
    assert r.curve is not None and r.curve.optimal_n == 6 and "J_total" in r.curve.formula
    assert r.mass_ratio == pytest.approx(r.values["J_total"])
    assert r.to_dict()["optimal_q"] == 6
    # q given with the joint mass: the curve still shows the optimum
    r2 = michell_design(rho=RHO_PI, joint_mass=0.01, q=3, build=False)
    assert r2.n == 3 and r2.values["optimal_q"] == 6


def test_design_from_radii_and_families() -> None:
    r = michell_design(r0=2.0, rq=0.5, q=3, build=False)
    assert r.parameters["rho"] == 0.25
    from tenseg.design.families import FAMILIES, design

    if "michell" in FAMILIES:         # registered by the package's family table
        assert design("michell", rho=0.25, q=3, build=False).values["J_prime"] == \
            r.values["J_prime"]


def test_design_that_overlaps_is_not_built() -> None:
    q = 6
    rho = 0.9 * float(michell_overlap_rho(q))
    r = michell_design(rho=rho, q=q)
    assert r.structure is None and any("overlaps" in n for n in r.notes)


def test_design_of_a_large_order_is_not_built() -> None:
    r = michell_design(rho=0.5, q=MAX_BUILD_ORDER + 1)
    assert r.structure is None and any("not built" in n for n in r.notes)


def test_design_with_another_material() -> None:
    alu = Material("aluminium", 2700.0, 7.0e10, 2.7e8)
    r = michell_design(rho=0.3, q=4, material=alu, w=10.0)
    assert r.values["mass"] == pytest.approx(2700.0 * 10.0 * r.values["J_prime"] / 2.7e8,
                                             rel=1e-14)
    assert r.structure is not None and r.structure.total_mass == pytest.approx(
        r.values["mass"], rel=1e-12)


# ---------------------------------------------------------------------------
# Bad input
# ---------------------------------------------------------------------------

@pytest.mark.parametrize(("call", "match"), [
    (lambda: michell_design(rho=1.0, q=3), r"rho.*\(0, 1\)"),
    (lambda: michell_design(rho=0.0, q=3), r"rho.*\(0, 1\)"),
    (lambda: michell_design(rho=0.3, q=0), "q must be an integer >= 1"),
    (lambda: michell_design(rho=0.3), "give q .* or joint_mass"),
    (lambda: michell_design(q=3), "give rho"),
    (lambda: michell_design(rho=0.3, rq=0.2, q=3), "not both"),
    (lambda: michell_design(rq=2.0, r0=1.0, q=3), r"rq = 2 m must be below r0"),
    (lambda: michell_design(rho=0.3, joint_mass=0.0), "joint_mass must be positive"),
    (lambda: michell_design(rho=0.3, q=4, theta_deg=10.0),
     r"theta_deg = 10 deg: \|theta\| is outside \(.*\) deg .* members change sign"),
    (lambda: michell_design(rho=0.3, q=4, theta_deg=200.0), r"theta_deg .*180"),
    (lambda: michell_design(rho=0.3, q=4, material="steel"), "material must be a tenseg"),
    (lambda: michell_optimal_phi(1.5, 3), r"rho must be .* 0 < rho < 1 .*got 1.5"),
    (lambda: michell_optimal_cost([0.5, -1.0], 3), r"rho\[1\] = -1.0 is outside"),
    (lambda: michell_optimal_beta(0.5, 0), "q must be an integer >= 1"),
    (lambda: michell_overlap_rho(2), r"q must be an integer >= 3 .*ERRATA 20"),
    (lambda: michell_joint_cost(0.5, 3, -0.1), "mu must be a finite number with 0 <= mu"),
    (lambda: michell_joint_complexity(0.5, 0.0), "mu must be positive"),
    (lambda: michell_normalized_cost(2, 0.5, 1.4), r"phi \+ 2 beta = .* outside"),
    (lambda: michell_normalized_cost(2, [0.1, -0.2], 0.5), r"phi\[1\] = -0.2"),
    (lambda: michell_cost(2, 0.2, 0.5, theta=0.2), r"\|theta\| = 11.4592 deg is outside"),
    (lambda: michell_cost(2, 0.2, 0.5, r0=0.0), "r0 must be positive"),
    (lambda: michell_load_forces(2, 0.2, 0.5, {(2, 1): 1j}), r"loads key \(2, 1\) is no node"),
    (lambda: michell_load_forces(2, 0.2, 0.5, {(0, 0): "x"}), "complex number or a 2-vector"),
    (lambda: michell_load_forces(2, 0.2, 0.5, {(0, 0): complex("nan")}), "not finite"),
    (lambda: michell_load_forces(2, 0.2, 0.5, np.zeros((2, 5))), r"shape \(2, 6\)"),
    (lambda: michell_load_forces(2, 0.2, 0.5, np.ones((3, 3), complex)), "i \\+ k > q"),
    (lambda: michell_load_forces(7, 0.5, 0.5, {}), "q phi = .* below 180 deg"),
    (lambda: michell_sign_pattern(2, 0.2, 0.5, 4.0), r"theta must be a finite number"),
    (lambda: michell_spiral(3, 0.2, 0.5, i=4), "i must be an integer from 0 to 3"),
    (lambda: michell_continuous_spiral(1.6, angle=1.0), r"beta must be .* beta < 1.5708"),
    (lambda: michell_continuous_spiral(0.5, angle=0.0), "angle must be positive"),
    (lambda: michell_continuous_spiral(0.5, angle=1.0, family="x"), "family must be"),
    (lambda: michell_band_matrices(-1, 0.2, 0.5), "alpha must be an integer >= 0"),
    (lambda: michell_topology(3, loads={(0, 0): 1j}, w=2.0), "not both"),
    (lambda: check_michell(rho=0.9 * float(michell_overlap_rho(6)), q=6), "overlaps"),
])
def test_bad_input(call, match: str) -> None:
    with pytest.raises(StructureError, match=match):
        call()
