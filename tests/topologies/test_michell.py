"""Michell topology, Sec. 4.1-4.4 (book lines 2597-2800): geometry, statics, theorems."""

from __future__ import annotations

import math

import numpy as np
import pytest

import tenseg
from support import check_counts
from tenseg.errors import StructureError
from tenseg.statics.equilibrium import free_dof_residual
from tenseg.statics.selfstress import self_stress
from tenseg.topologies.michell import (
    michell_angles,
    michell_forces,
    michell_node_index,
    michell_parameters,
    michell_topology,
)
from tenseg.topologies.registry import build

ANGLES = [(math.pi / 16, math.pi / 6), (math.pi / 30, math.pi / 4), (0.2, 0.5), (0.05, 1.2)]


def complex_nodes(s: tenseg.Structure) -> np.ndarray:
    return s.nodes[0] + 1j * s.nodes[1]


@pytest.mark.parametrize("q", range(1, 7))
@pytest.mark.parametrize("phi,beta", ANGLES)
@pytest.mark.parametrize("theta", [math.pi / 2, 1.0, 2.5, -1.3, 0.1, math.pi])
def test_equilibrium_with_supports(q: int, phi: float, beta: float, theta: float) -> None:
    """The book's forces (4.14)-(4.17) balance every free node; the foundation nodes
    (rows of fixed coordinates) take the reactions.  rtol 1e-12: rounding only."""
    s = michell_topology(q, phi, beta, r0=2.0, theta=theta, w=3.0)
    scale = max(3.0, np.abs(s.force_density * s.lengths).max())
    assert np.abs(free_dof_residual(s)).max() < 1e-12 * scale
    F = tenseg.nodal_forces(s) + s.loads
    free = ~s.supports
    assert np.abs(F[free]).max() < 1e-12 * scale
    # the reactions rho = -(F + W) at the supports balance the load: sum rho = -sum W
    rho = -F[:, s.supports[0]].sum(axis=1)
    np.testing.assert_allclose(rho, -s.loads.sum(axis=1), atol=1e-12 * scale)


@pytest.mark.parametrize("q", range(1, 7))
def test_geometry_4_5_to_4_10(q: int) -> None:
    phi, beta, r0 = math.pi / 16, math.pi / 6, 1.5
    s = michell_topology(q, phi, beta, r0)
    a, c = michell_parameters(phi, beta)
    z = complex_nodes(s)
    idx = michell_node_index(q)
    for i in range(q + 1):
        for k in range(q + 1 - i):
            n = z[idx[i, k]]
            assert abs(n) == pytest.approx(r0 * a ** (i + k), rel=1e-14)          # (4.5), (4.8)
            assert np.angle(n) == pytest.approx((i - k) * phi, abs=1e-14)
            assert s.node_names[idx[i, k]] == f"n_{i}_{k}"
            for m in range(-i, k + 1):                                         # (4.6)
                assert z[idx[i + m, k - m]] == pytest.approx(np.exp(2j * m * phi) * n, abs=1e-14)
    names = list(s.bar_names) + list(s.string_names)
    vec = s.M[0] + 1j * s.M[1]
    for i in range(q):
        for k in range(q - i):           # (4.10): m_ik = p_{i+k} e^{j(beta + (i-k) phi)}
            m = names.index(f"m_{i}_{k}")
            want = c * r0 * a ** (i + k) * np.exp(1j * (beta + (i - k) * phi))
            assert vec[m] == pytest.approx(-want, abs=1e-14)   # stored n_{i,k+1} -> n_ik
            mb = names.index(f"mbar_{i}_{k}")                  # (4.9): conjugate
            assert vec[mb] == pytest.approx(-np.conj(want), abs=1e-14)
    assert s.n_members == q * (q + 1)
    assert int(s.supports[0].sum()) == q + 1


def test_support_span_errata_19() -> None:
    """Fig. 4.3, q = 4, phi = pi/16: q phi = pi/4; the foundation spans 2 q phi = pi/2."""
    s = michell_topology()
    z = complex_nodes(s)[s.supports[0]]
    assert np.ptp(np.angle(z)) == pytest.approx(math.pi / 2, rel=1e-14)


def test_parameters_and_angles_4_2() -> None:
    for phi, beta in ANGLES:
        a, c = michell_parameters(phi, beta)
        # (4.3)-(4.4) with r_l = 1
        assert a * math.cos(phi) + c * math.cos(beta) == pytest.approx(1.0, rel=1e-14)
        assert a * math.sin(phi) == pytest.approx(c * math.sin(beta), rel=1e-14)
        assert michell_angles(a, c) == pytest.approx((phi, beta), rel=1e-12)
        s1 = michell_topology(3, phi, beta)
        s2 = michell_topology(3, a=a, c=c)
        np.testing.assert_allclose(s1.nodes, s2.nodes, atol=1e-13)


@pytest.mark.parametrize("phi,beta", ANGLES)
@pytest.mark.parametrize("theta", [0.0, 0.4, math.pi / 2, 2.0, -2.0, math.pi])
def test_example_4_1(phi: float, beta: float, theta: float) -> None:
    """Example 4.1 (line 2700): q = 1, (t00, f00) = w/sin(2 beta) (sin(theta - beta),
    -sin(theta + beta)), independent of r0; the three sign cases."""
    w = 2.0
    f, t = michell_forces(1, phi, beta, theta, w)
    assert t[0, 0] == pytest.approx(w * math.sin(theta - beta) / math.sin(2 * beta), abs=1e-14)
    assert f[0, 0] == pytest.approx(-w * math.sin(theta + beta) / math.sin(2 * beta), abs=1e-14)
    for r0 in (0.5, 3.0):
        s = michell_topology(1, phi, beta, r0, theta=theta, w=w)
        force = -s.force_density * s.lengths
        names = list(s.bar_names) + list(s.string_names)
        assert force[names.index("m_0_0")] == pytest.approx(f[0, 0], abs=1e-13)
        assert force[names.index("mbar_0_0")] == pytest.approx(t[0, 0], abs=1e-13)
    if abs(theta) < beta:
        assert t[0, 0] < 0 and f[0, 0] < 0          # both in tension
    elif abs(theta - math.pi) < beta:
        assert t[0, 0] > 0 and f[0, 0] > 0          # both in compression
    elif beta < abs(theta) < math.pi - beta:
        assert t[0, 0] * f[0, 0] < 0                # bending


@pytest.mark.parametrize("q", range(1, 7))
@pytest.mark.parametrize("phi,beta", ANGLES)
def test_theorem_4_2_and_4_3(q: int, phi: float, beta: float) -> None:
    """Theorem 4.2 (line 2760): beta < theta < pi - beta gives t > 0 > f everywhere; the
    mirror range gives t < 0 < f.  Theorem 4.3 (4.25): sum (t - f) p = q r0 w
    sin|theta| sin(phi) / (sin(beta) sin(beta + phi)) (J_q = q J_1)."""
    r0, w = 1.3, 2.0
    tri = np.add.outer(np.arange(q), np.arange(q)) < q
    a, c = michell_parameters(phi, beta)
    p = c * r0 * a ** np.add.outer(np.arange(q), np.arange(q))
    for theta in np.linspace(beta, math.pi - beta, 7)[1:-1]:
        for sign in (1, -1):
            f, t = michell_forces(q, phi, beta, sign * theta, w)
            assert np.all(sign * t[tri] > 0) and np.all(sign * f[tri] < 0)
            J = np.sum(sign * (t - f)[tri] * p[tri])
            assert J == pytest.approx(q * r0 * w * math.sin(theta) * math.sin(phi)
                                      / (math.sin(beta) * math.sin(beta + phi)), rel=1e-12)
            s = michell_topology(q, phi, beta, r0, theta=sign * theta, w=w)
            # conjugates are the bars for theta > 0, the spirals for theta < 0
            want = "mbar_" if sign > 0 else "m_"
            assert all(name.startswith(want) for name in s.bar_names)
            assert s.n_bars == q * (q + 1) // 2


@pytest.mark.parametrize("q", range(1, 7))
def test_statically_determinate(q: int) -> None:
    """q(q+1) members on q(q+1)/2 free nodes: no self-stress and no mechanism."""
    check_counts(michell_topology(q), 0, 0)
    assert self_stress(michell_topology(q, 0.05, 1.2)).n_self_stress == 0


def test_registry_michell() -> None:
    s = build("michell", q=3, phi_deg=10.0, beta_deg=40.0, theta_deg=60.0)
    assert np.abs(free_dof_residual(s)).max() < 1e-12


@pytest.mark.parametrize("call,match", [
    (lambda: michell_topology(0), "q must be an integer >= 1"),
    (lambda: michell_topology(2, phi=0.0), "phi must be a positive angle"),
    (lambda: michell_topology(2, beta=-0.1), "beta must be a positive angle"),
    (lambda: michell_topology(2, phi=0.5, beta=1.4), r"phi \+ 2 beta = .* < 180 deg"),
    (lambda: michell_topology(6, phi=0.6, beta=0.3), "q phi = .* below 180 deg"),
    (lambda: michell_topology(2, r0=0.0), "r0 must be positive"),
    (lambda: michell_topology(2, w=-1.0), "w must be positive"),
    (lambda: michell_topology(2, a=0.9), "give both a and c"),
    (lambda: michell_topology(2, 0.1, 0.5, a=0.9, c=0.2), "not both"),
    (lambda: michell_angles(0.5, 2.0), r"\|1 - a\| < c < 1 \+ a"),
    (lambda: michell_forces(2, 0.1, 0.5, theta=math.inf), "theta must be a finite number"),
    (lambda: michell_node_index(0), "q must be an integer >= 1"),
])
def test_bad_input(call, match: str) -> None:
    with pytest.raises(StructureError, match=match):
        call()


@pytest.mark.parametrize("q", [1, 3, 6])
def test_loads_at_any_nodes(q: int) -> None:
    """Theorem 4.1 (line 2786): loads at any free nodes balance with the recursion's forces;
    the members in compression are the bars; loads on the foundation go to the supports."""
    rng = np.random.default_rng(q)
    idx = michell_node_index(q)
    loads = {(i, k): complex(*rng.normal(size=2)) for i in range(q + 1)
             for k in range(q + 1 - i)}
    s = michell_topology(q, 0.2, 0.6, r0=1.5, loads=loads)
    assert s.loads[0, idx[q, 0]] == pytest.approx(loads[(q, 0)].real)
    scale = np.abs(s.force_density * s.lengths).max()
    assert np.abs(free_dof_residual(s)).max() < 1e-12 * scale
    assert np.all(s.force_density[: s.n_bars] < 0) and np.all(s.force_density[s.n_bars:] >= 0)


def test_closed_forms_live_in_the_design_package() -> None:
    """The generator re-exports tenseg.design.michell's closed forms under the old names."""
    import tenseg.design.michell as dm
    import tenseg.topologies as tp

    for name in ("michell_angles", "michell_forces", "michell_node_index",
                 "michell_parameters"):
        assert getattr(tp, name) is getattr(dm, name)
