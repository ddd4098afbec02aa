"""Chapter 4, Michell topologies: every formula and stated number, book lines 2591-3230.

Examples 4.1-4.2, (4.2)-(4.4), (4.17) (g + h = 2), Theorems 4.1-4.3, Lemma 4.1, the optimum
(4.26)-(4.33), the limits of Sec. 4.5.1, rho_pi (4.27, ERRATA 20), the joint-mass optimum
(Sec. 4.5.2, ERRATA 18), the support span of Fig. 4.3 (ERRATA 19) and the claims of the
summary (Sec. 4.6).  The general-solver cross-validation is in tests/design/test_michell.py.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from tenseg.design.michell import (
    check_michell,
    michell_cost,
    michell_cost_limit,
    michell_forces,
    michell_joint_complexity,
    michell_joint_cost,
    michell_load_forces,
    michell_optimal_beta,
    michell_optimal_cost,
    michell_optimal_phi,
    michell_optimum,
    michell_overlap_rho,
    michell_parameters,
    michell_sign_pattern,
    michell_total_angle,
    michell_total_angle_limit,
)
from tenseg.errors import StructureError
from tenseg.topologies import michell_topology

RHO_PI = math.exp(-math.pi)


def test_spiral_relations_4_2_to_4_4():
    # (4.2)-(4.4) (book lines 2616-2624), r_l = 1: a cos(phi) + c cos(beta) = 1,
    # a sin(phi) = c sin(beta)
    for phi, beta in [(math.pi / 16, math.pi / 6), (0.4, 0.3), (0.05, 1.5)]:
        a, c = michell_parameters(phi, beta)
        assert a * math.cos(phi) + c * math.cos(beta) == pytest.approx(1.0, rel=1e-15)
        assert a * math.sin(phi) == pytest.approx(c * math.sin(beta), rel=1e-15)
    # line 2624: a = 1 <=> phi + 2 beta = pi (secants of a circle); a < 1 <=> phi + 2 beta < pi
    a, _ = michell_parameters(0.4, (math.pi - 0.4) / 2 - 1e-9)
    assert a == pytest.approx(1.0, abs=1e-8) and a < 1


def test_g_plus_h_is_2_line_2722():
    from tenseg.formulas.michell import _omega

    for phi, beta in [(math.pi / 16, math.pi / 6), (0.7, 0.2), (0.01, 1.5)]:
        Om = _omega(phi, beta)
        assert 2 * (Om[0, 0] - Om[0, 1]) == pytest.approx(2.0, rel=1e-15)   # g + h = 2


@pytest.mark.parametrize("theta", [0.1, 0.4, math.pi / 2, 2.0, 3.0, -0.2, -1.0, -2.9])
def test_example_4_1(theta):
    # Example 4.1 (line 2724): (t00, f00) = w00/sin(2 beta) (sin(theta - beta), -sin(theta + beta))
    beta, w = math.pi / 6, 2.0
    f, t = michell_forces(1, math.pi / 16, beta, theta, w)
    assert t[0, 0] == pytest.approx(w * math.sin(theta - beta) / math.sin(2 * beta), rel=1e-14)
    assert f[0, 0] == pytest.approx(-w * math.sin(theta + beta) / math.sin(2 * beta), rel=1e-14)
    # the three cases of line 2730: tension, compression, bending
    if abs(theta) < beta:
        assert t[0, 0] < 0 and f[0, 0] < 0
    elif abs(abs(theta) - math.pi) < beta:
        assert t[0, 0] > 0 and f[0, 0] > 0
    else:
        assert t[0, 0] * f[0, 0] < 0


def test_example_4_2_and_theorem_4_3():
    # Example 4.2 (line 2864): J_1 = r0 w00 (lam + gam) sin(theta)/sin(beta) sin(phi)/sin(beta+phi)
    phi, beta, theta, r0, w = 0.3, 0.6, 1.2, 2.0, 5.0
    f, t = michell_forces(1, phi, beta, theta, w)
    _, c = michell_parameters(phi, beta)
    J1 = c * r0 * 2.0 * (t[0, 0] - f[0, 0])           # p_0 (lam + gam)(t00 - f00), lam = gam = 1
    want = r0 * w * 2.0 * math.sin(theta) / math.sin(beta) * math.sin(phi) / math.sin(beta + phi)
    assert J1 == pytest.approx(want, rel=1e-14)
    assert michell_cost(1, phi, beta, r0=r0, w=w, theta=theta) == pytest.approx(want, rel=1e-14)
    # (4.25), line 2890: J_q = q J_1, with |theta| for beta - pi < theta < -beta
    for q in (2, 5, 11):
        phi_q = 2.0 / q
        r = michell_load_forces(q, phi_q, beta, {(0, 0): w * np.exp(-1j * theta)}, r0=r0)
        J = michell_cost(q, phi_q, beta, r0=r0, w=w, theta=-theta)
        assert 2 * r.total_cost() == pytest.approx(J, rel=1e-12)
        assert J == pytest.approx(q * michell_cost(1, phi_q, beta, r0=r0, w=w, theta=theta),
                                  rel=1e-14)


def test_theorem_4_2_line_2798():
    # Fig. 4.6: q = 4, phi = pi/16, beta = pi/6; the shaded region beta < |theta| < pi - beta
    q, phi, beta = 4, math.pi / 16, math.pi / 6
    for theta in np.linspace(beta + 1e-6, math.pi - beta - 1e-6, 9):
        up = michell_sign_pattern(q, phi, beta, float(theta))
        down = michell_sign_pattern(q, phi, beta, -float(theta))
        assert up.compressed == "conjugates" and down.compressed == "spirals"
        assert up.changed == down.changed == ()
    assert michell_sign_pattern(q, phi, beta, 0.5 * beta).changed


def test_fig_4_3_support_span_errata_19():
    # line 2916 says q phi = pi/2 for Fig. 4.3 (q = 4, phi = pi/16): it is pi/4 (ERRATA 19);
    # pi/2 = 2 q phi is the full span of the foundation nodes
    s = michell_topology(4, math.pi / 16, math.pi / 6)
    z = s.nodes[0] + 1j * s.nodes[1]
    ang = np.angle(z[s.supports[0]])
    assert ang.max() == pytest.approx(math.pi / 4, rel=1e-14)
    assert np.ptp(ang) == pytest.approx(math.pi / 2, rel=1e-14)


def test_fig_4_4_total_angles_line_2916():
    # Fig. 4.4 (q = 8): q phi = pi/6 and 2 pi/3, i.e. phi = pi/48 and pi/12
    for phi, total in [(math.pi / 48, math.pi / 6), (math.pi / 12, 2 * math.pi / 3)]:
        s = michell_topology(8, phi, math.pi / 5)
        z = s.nodes[0] + 1j * s.nodes[1]
        assert np.angle(z[s.supports[0]]).max() == pytest.approx(total, rel=1e-14)


@pytest.mark.parametrize("q", [1, 2, 3, 4, 8, 20])
@pytest.mark.parametrize("rho", [0.95, 0.5, 0.1, RHO_PI, 1e-3])
def test_optimum_4_26_to_4_33(q, rho):
    x = rho ** (1 / q)
    phi, beta = michell_optimal_phi(rho, q), michell_optimal_beta(rho, q)
    # (4.26), line 2912; (4.32), line 3144
    assert math.cos(phi) == pytest.approx(2 / (1 / x + x), rel=1e-13)
    assert math.sin(phi) == pytest.approx((1 / x - x) / (1 / x + x), rel=1e-10)
    assert 0 < phi < math.pi / 2                                 # line 2914
    # beta* = arctan(rho^(1/q)) (line 2946) = (4.33), line 3164
    assert math.tan(beta) == pytest.approx(x, rel=1e-14)
    assert math.tan(beta) == pytest.approx(math.sin(phi) / (1 / x - math.cos(phi)), rel=1e-9)
    # (4.28): tan(phi*) tan(2 beta*) = 1
    assert math.tan(phi) * math.tan(2 * beta) == pytest.approx(1.0, rel=1e-12)
    # (4.31): sin(beta + phi)/sin(beta) = rho^(-1/q), i.e. a^q = rho
    a, _ = michell_parameters(phi, beta)
    assert a**q == pytest.approx(rho, rel=1e-12)
    # line 2954: J'_q* = q rho^(1/q) sin(phi*)(1 + 1/tan^2 beta*) = q (rho^(-1/q) - rho^(1/q))
    J = michell_optimal_cost(rho, q)
    assert J == pytest.approx(q * x * math.sin(phi) * (1 + 1 / math.tan(beta) ** 2), rel=1e-10)
    assert J == pytest.approx(q * (1 / x - x), rel=1e-10)
    # Sec. 4.7.4 (line 3130): J'_q = q/sin(phi) (rho^(-1/q) + rho^(1/q) - 2 cos phi) on (4.31)
    assert J == pytest.approx(q / math.sin(phi) * (1 / x + x - 2 * math.cos(phi)), rel=1e-9)


def test_limits_sec_4_5_1():
    # line 2925 and 2980: lim q phi* = ln(1/rho); line 2976: lim beta* = pi/4;
    # line 2984: J'_inf* = 2 ln(1/rho); "lim phi* = 0" (line 2914)
    for rho in (0.9, 0.3, RHO_PI):
        L = math.log(1 / rho)
        q = 10**7
        assert michell_total_angle(rho, q) == pytest.approx(L, rel=1e-10)
        assert michell_total_angle_limit(rho) == pytest.approx(L, rel=1e-15)
        # beta* = pi/4 - ln(1/rho)/(2q) + ...: rel 1e-6 at q = 1e7
        assert michell_optimal_beta(rho, q) == pytest.approx(math.pi / 4, rel=1e-6)
        assert michell_optimal_cost(rho, q) == pytest.approx(2 * L, rel=1e-10)
        assert michell_cost_limit(rho) == pytest.approx(2 * L, rel=1e-15)
        assert michell_optimal_phi(rho, q) < 1e-6
    # line 2928: 0.0432 ~ e^-pi <= rho <= 1 => lim q phi* <= pi
    assert RHO_PI == pytest.approx(0.0432, abs=5e-5)    # the book prints 3 digits
    assert michell_total_angle_limit(RHO_PI) == pytest.approx(math.pi, rel=1e-15)
    # line 2930: q phi* <= lim q phi* for every q
    q = np.arange(1, 200)
    assert np.all(michell_total_angle(RHO_PI, q) < math.pi)


def test_q_1_and_2_never_reach_pi_line_2932():
    # "optimal trusses with q = 1 or q = 2 never reach q phi* = pi for any rho in (0, 1]"
    rho = np.geomspace(1e-12, 0.999, 200)
    assert np.all(michell_total_angle(rho, 1) < math.pi / 2)
    assert np.all(michell_total_angle(rho, 2) < math.pi)
    # "For q = 10 this difference is already negligible": 1.6 % below pi at rho = e^-pi
    assert michell_total_angle(RHO_PI, 10) / math.pi == pytest.approx(0.98395, abs=5e-6)


@pytest.mark.parametrize("q", [3, 4, 6, 12, 50])
def test_rho_pi_4_27(q):
    # (4.27), lines 2936 and 3158: q phi* = pi exactly at rho_pi; 1/x - x = 2 tan(pi/q)
    rp = michell_overlap_rho(q)
    x = rp ** (1 / q)
    assert 1 / x - x == pytest.approx(2 * math.tan(math.pi / q), rel=1e-12)
    assert michell_total_angle(rp, q) == pytest.approx(math.pi, rel=1e-12)
    assert (math.sqrt(1 + math.tan(math.pi / q) ** 2) - math.tan(math.pi / q)) ** q == \
        pytest.approx(rp, rel=1e-13)
    assert rp < RHO_PI


def test_rho_pi_errata_20():
    # line 3156: "For q >= 2 the above equation is solved by" (4.27); at q = 2 tan(pi/2) is
    # infinite (rho_pi -> 0) and q phi* < pi for every rho: only q >= 3 has a solution
    with pytest.raises(StructureError, match="ERRATA 20"):
        michell_overlap_rho(2)
    # q = 1: the formula's x = 1 (rho = 1) is spurious: q phi* -> 0 there, not pi
    assert (1 / math.cos(math.pi) - math.tan(math.pi)) ** 1 == pytest.approx(-1.0)


def test_summary_thresholds_line_3034():
    # Sec. 4.6, line 3034, Fig. 4.12: within 7 % of the continuum for q >= 5, within 2 % for
    # q >= 10, over e^-pi <= rho < 1 (worst at rho = e^-pi: the ratio is sinh(s)/s, s = pi/q)
    def worst(q):
        return float(michell_optimal_cost(RHO_PI, q) / michell_cost_limit(RHO_PI))

    assert worst(5) == pytest.approx(1.0671, abs=5e-5) and worst(5) < 1.07
    assert worst(10) == pytest.approx(1.0165, abs=5e-5) and worst(10) < 1.02
    assert worst(4) > 1.07 and worst(9) > 1.02       # the thresholds are tight
    # "even if joint mass is ignored, the reduction in mass is negligible beyond q = 5" (3012)
    assert worst(5) - 1 < 0.07


def test_joint_mass_sec_4_5_2_errata_18():
    # line 3000 prints J*_total = q (rho^(1/q) - rho^(-1/q)) + mu q (q + 1): its first term is
    # negative; the definition J_total = J'_q + mu q (q + 1) (line 2996) gives the + sign
    rho, mu = RHO_PI, 0.01
    q = np.arange(1, 30)
    printed = q * (rho ** (1 / q) - rho ** (-1 / q)) + mu * q * (q + 1)
    J = michell_joint_cost(rho, q, mu)
    np.testing.assert_allclose(J, michell_optimal_cost(rho, q) + mu * q * (q + 1), rtol=1e-15)
    np.testing.assert_allclose(J - printed, 2 * michell_optimal_cost(rho, q), rtol=1e-12)
    assert int(q[np.argmin(printed)]) == 1     # the printed sign has no interior optimum
    # Fig. 4.13, line 3008: mu = 0.001 -> "around q = 10"; mu = 0.01, 0.05 -> "q <= 6"
    assert michell_joint_complexity(rho, 0.001).optimal_n == 10
    assert michell_joint_complexity(rho, 0.01).optimal_n == 6
    assert michell_joint_complexity(rho, 0.05).optimal_n == 4


def test_class_2_and_q_q_plus_1_members_line_3016():
    # "the number of members (= q(q + 1))"; the Michell Topology is class 2 (two members at the
    # tip... every free node joins 4 members, n_00 and the boundary nodes fewer)
    for q in (1, 4, 9):
        s = michell_topology(q)
        assert s.n_members == q * (q + 1)


def test_optimal_design_is_material_and_load_independent_line_3022():
    # "the optimal material topology depends on neither material choice nor magnitude of the
    # load" (Sec. 4.6): phi*, beta* depend on rho and q only; the mass scales with w
    a = check_michell(rho=0.2, q=5, w=1.0)
    b = check_michell(rho=0.2, q=5, w=250.0)
    assert a.agrees and b.agrees
    assert b.closed_form == pytest.approx(250.0 * a.closed_form, rel=1e-14)
    assert michell_optimum(0.2, 5).phi == pytest.approx(float(michell_optimal_phi(0.2, 5)))
