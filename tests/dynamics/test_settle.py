"""Equilibrium by dynamics (issue 9, item 6): a perturbed, damped prism settles where the
statics says it should.

The structure is the class-1 prism of Fig. 5.3 (Example 5.4, book line 3596) at a
twist of 40 deg, where its three diagonal strings carry force ((3.66), book line
2436) and the prism has no infinitesimal mechanism: every motion stretches some
string at first order, so the string dampers (beyond the book: tension
:math:`\\kappa(\\ell - l_0) + c\\,\\dot\\ell` while taut) take out every mode.  (The
minimal 3-bar prism's twisting mechanism stretches its strings only at second
order; string damping leaves it ringing for a long time, so it is not used here.)

The rest lengths come from the prestress through (2.7),
:math:`l^0 = \\ell(1 - \\gamma/\\kappa)`, so the static equilibrium is the
structure's own geometry with its own member forces.

Every run projects the state after each step.  Without projection the drift of
:math:`\\|\\mathbf b\\|` does not settle: (5.25) enforces only
:math:`\\tfrac{d^2}{dt^2}\\|\\mathbf b\\|^2 = 0`, so the radial rate
:math:`\\mathbf b^T\\dot{\\mathbf b}` left by the integration error of the transient
is conserved and :math:`\\|\\mathbf b\\|` keeps growing linearly at rest (measured:
1e-8 per second after this transient), which the dampers cannot remove.
"""

from __future__ import annotations

import numpy as np
import pytest

from tenseg import Structure
from tenseg.dynamics.integrate import RK4, simulate
from tenseg.dynamics.model import rod_model
from tenseg.statics.forces import solve_member_forces
from tenseg.topologies import class1_prism

G = 9.81


def _prism(supports=None) -> Structure:
    s = class1_prism(lambda_=10.0, alpha=np.deg2rad(40.0)).with_stiffness(bars=1e6,
                                                                        strings=300.0)
    s = s.with_mass(np.r_[np.ones(3), np.zeros(12)])
    return s if supports is None else s.with_supports(supports)


def _align(P: np.ndarray, Q: np.ndarray) -> np.ndarray:
    """P (3, n) moved by the rigid motion that best fits it onto Q (Kabsch)."""
    pc, qc = P.mean(axis=1, keepdims=True), Q.mean(axis=1, keepdims=True)
    U, _, Vt = np.linalg.svd((P - pc) @ (Q - qc).T)
    D = np.diag([1.0, 1.0, np.sign(np.linalg.det(Vt.T @ U.T))])
    return Vt.T @ D @ U.T @ (P - pc) + qc


def _settle(s: Structure, **options):
    model = rod_model(s, damping=20.0, **options)
    x0 = model.perturbed_state(1e-2, seed=1)
    run = simulate(model, 8.0, x0, integrator=RK4(1e-3), save_every=1000, project=True)
    return model, x0, run


def _static_residual(s: Structure, nodes: np.ndarray, tensions: np.ndarray,
                     loads: np.ndarray | None = None) -> tuple[float, np.ndarray]:
    """Equilibrium of the final geometry with the simulated string tensions: the statics
    finds the bar forces, and must find them in equilibrium (StaticsError otherwise)."""
    final = Structure(nodes, bars=s.bars, strings=s.strings, supports=s.supports)
    given = {s.n_bars + i: float(t) for i, t in enumerate(tensions)}
    r = solve_member_forces(final, loads=0 if loads is None else loads, given=given,
                            rtol=1e-6)
    return r.residual, r.force[:s.n_bars]


def test_free_prism_settles_to_its_equilibrium():
    s = _prism()
    model, _, run = _settle(s)
    assert model.formulation == "free"
    moved = np.abs(_align(run.nodes[0], s.nodes) - s.nodes).max()
    assert moved > 5e-3  # a 1 % perturbation: nodes 1 cm off
    final = _align(run.nodes[-1], s.nodes)
    # settled: the nodes are the structure's up to a rigid motion (the perturbation has no
    # momentum, so the prism comes to rest), to 1e-9 m after 8 s (measured 9e-16)
    np.testing.assert_allclose(final, s.nodes, rtol=0, atol=1e-9)
    assert np.abs(model.node_velocities(run.states[-1])).max() < 1e-9
    assert run.energy[-1, 0] < 1e-18
    # the string tensions are the prestress forces sigma l of the structure (rest lengths
    # from (2.7)), and the statics finds the bars' -10 N/m in equilibrium with them
    forces = s.member_forces
    assert forces is not None
    np.testing.assert_allclose(run.tensions[-1], forces[3:], rtol=1e-7)
    residual, bar_forces = _static_residual(s, run.nodes[-1], run.tensions[-1])
    assert residual < 1e-8
    np.testing.assert_allclose(bar_forces, forces[:3], rtol=1e-7)
    assert run.summary()["slack_final"] == 0


def test_supported_prism_settles_without_a_rigid_motion():
    # Example 5.8's supports (book line 3800): n_1 fixed, n_3 on the xy-plane, n_5 on the
    # y-axis; six constraints, no rigid motion left, so the nodes return exactly
    s = _prism([(0, "xyz"), (2, "z"), (4, "xz")])
    model, _, run = _settle(s)
    assert model.formulation == "constrained"
    assert np.abs(run.nodes[0] - s.nodes).max() > 5e-3
    np.testing.assert_allclose(run.nodes[-1], s.nodes, rtol=0, atol=1e-9)
    forces = s.member_forces
    assert forces is not None
    np.testing.assert_allclose(run.tensions[-1], forces[3:], rtol=1e-7)


@pytest.mark.slow
def test_supported_prism_under_gravity_settles_to_the_loaded_equilibrium():
    # With gravity the prism sags onto its supports: the final state is not the structure's
    # geometry, but it is a static equilibrium of the weights m g / 2 at every bar end with
    # the simulated string tensions (statics: solve_member_forces, supports take reactions)
    s = _prism([(0, "xyz"), (2, "z"), (4, "xz")])
    model, _, run = _settle(s, gravity=[0.0, 0.0, -G])
    sag = np.abs(run.nodes[-1] - s.nodes).max()
    assert sag > 1e-3
    assert np.abs(model.node_velocities(run.states[-1])).max() < 1e-9
    W = np.zeros((3, 6))
    W[2, s.bars.ravel()] = -0.5 * G  # 1 kg rods: half the weight at each end
    residual, bar_forces = _static_residual(s, run.nodes[-1], run.tensions[-1], W)
    assert residual < 1e-8
    assert np.all(bar_forces < 0)  # the rods are still in compression
