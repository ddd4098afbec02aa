"""tenseg's rod model against an independent formulation (issue 9 acceptance).

The reference (tests/dynamics/reference.py) integrates the node coordinates of
the bar ends with one Lagrange multiplier per bar length, solving a KKT system
at every call; the model integrates the rod coordinates q = (r, b) of Chapter 5
(Theorem 5.1, book line 3560, or (5.49)-(5.51), line 3780).  Both start from
the same node positions and velocities and run 1 s with DOP853 at rtol 1e-12;
the nodes must agree to 1e-9 m (the issue's bound).  Measured, the two differ
by 4e-15 to 5e-14 m after 1 s (nodes moved 4e-3 to 5 m), about the global
error of DOP853 at these tolerances; any modelling difference (a wrong mass
moment, force or constraint) changes the nodes by far more than 1e-9 m.
"""

from __future__ import annotations

import numpy as np
import pytest

from dynamics.reference import NodalModel
from tenseg import Structure
from tenseg.dynamics.integrate import Adaptive, simulate
from tenseg.dynamics.model import rod_model
from tenseg.topologies import class1_prism, pinned_rod, planar_cross, regular_prism, six_bar_ball

TIGHT = Adaptive(rtol=1e-12, atol=1e-13)
AGREE = 1e-9  # m, see the module notes


def _masses(s: Structure, m: float | np.ndarray = 1.0) -> Structure:
    return s.with_mass(np.r_[np.broadcast_to(m, (s.n_bars,)), np.zeros(s.n_strings)])


def _prism() -> Structure:
    # strings stretched 3-5 % by the prestress: no slack in these small motions
    s = regular_prism(3, lambda_=10.0).with_stiffness(bars=1e6, strings=200.0)
    return _masses(s, np.array([1.0, 1.5, 2.0]))


def _ball() -> Structure:
    return _masses(six_bar_ball(gamma=10.0).with_stiffness(bars=1e6, strings=300.0), 0.8)


def _example_5_8() -> Structure:
    # Example 5.8 (book line 3800): r_1 = n_1 at the origin, n_3 on the xy-plane, n_5 on the
    # y-axis (0-based nodes 0, 2, 4); prestress scaled so that no string slackens
    s = class1_prism(lambda_=10.0, alpha=np.deg2rad(40.0))
    s = s.with_stiffness(bars=1e6, strings=300.0)
    s = s.with_supports([(0, "xyz"), (2, "z"), (4, "xz")])
    return _masses(s, 1.0)


def _pinned() -> Structure:
    # prestress large against gravity (about 20 N per string, 2 N of weight): no slack
    s = pinned_rod(lambda_=50.0).with_stiffness(bars=1e6, strings=1000.0)
    return _masses(s, 0.2)


def _cross() -> Structure:
    # the planar cross in the plane: d = 2, two free bars
    s = planar_cross(gamma=5.0).with_stiffness(bars=1e6, strings=150.0)
    return _masses(s, np.array([1.0, 0.7]))


CASES = {
    "prism": (_prism, {}, 0.02),
    "ball": (_ball, {}, 0.02),
    "prism-constrained-sigma0": (_prism, {"formulation": "constrained", "reference": "start"},
                                 0.02),
    "prism-gravity-damping": (_prism, {"gravity": [0.0, 0.0, -9.81], "damping": 0.5}, 0.02),
    "example-5.8": (_example_5_8, {}, 0.02),
    "pinned-rod-gravity": (_pinned, {"gravity": [0.0, 0.0, -9.81]}, 0.1),
    "planar-cross": (_cross, {}, 0.02),
}


def _pair(case: str, seed: int = 0):
    build, options, speed = CASES[case]
    s = build()
    ref = NodalModel(s, gravity=options.get("gravity"), damping=options.get("damping", 0.0))
    model = rod_model(s, **options)
    xr = ref.perturbed_state(2e-3, speed=speed, seed=seed)
    x0 = model.initial_state(ref.nodes(xr), ref.node_velocities(xr))
    return s, ref, xr, model, x0


@pytest.mark.parametrize("case", sorted(CASES))
def test_model_agrees_with_nodal_reference(case):
    _, ref, xr, model, x0 = _pair(case)
    np.testing.assert_allclose(model.nodes(x0), ref.nodes(xr), atol=1e-12)
    np.testing.assert_allclose(model.node_velocities(x0), ref.node_velocities(xr), atol=1e-12)
    # same forces at the start: the energies agree to rounding
    np.testing.assert_allclose(tuple(model.energy(x0)), tuple(ref.energy(xr)), rtol=1e-10,
                               atol=1e-12)
    run = simulate(model, 1.0, x0, integrator=TIGHT)
    sol = ref.solve(1.0, xr)
    assert not run.slack.any(), "a slack string makes the comparison non-smooth"
    N_ref = ref.nodes(sol.y[:, -1])
    assert run.times[-1] == 1.0
    err = np.abs(run.nodes[-1] - N_ref).max()
    moved = np.abs(N_ref - ref.nodes(xr)).max()
    assert moved > 1e-3, "the motion must be large enough to test something"
    assert err < AGREE, (case, err, moved)
    np.testing.assert_allclose(run.energy[-1, 3], ref.energy(sol.y[:, -1]).total,
                               rtol=1e-8, atol=1e-10)


def test_reference_mid_run_agreement():
    # the prism also at t = 0.25, 0.5, 0.75 (the model restarted from the reference's t = 0)
    _, ref, xr, model, x0 = _pair("prism", seed=5)
    times = [0.25, 0.5, 0.75]
    sol = ref.solve(0.75, xr, t_eval=times)
    for i, t in enumerate(times):
        run = simulate(model, t, x0, integrator=TIGHT, save_every=10 ** 6)
        assert np.abs(run.nodes[-1] - ref.nodes(sol.y[:, i])).max() < AGREE


def test_reference_itself_conserves_energy_and_lengths():
    # sanity of the reference: undamped, its energy and bar lengths hold to the tolerance
    _, ref, xr, _, _ = _pair("ball")
    sol = ref.solve(1.0, xr)
    E = np.array([ref.energy(y).total for y in sol.y.T])
    assert np.abs(E - E[0]).max() < 1e-9 * max(abs(E[0]), 1.0)
    assert max(ref.unit_error(y) for y in sol.y.T) < 1e-10
