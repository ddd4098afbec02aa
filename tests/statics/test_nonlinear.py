"""Nonlinear statics (issue 22): Newton with line search, load steps, arc length, slack strings.

Cross-checks: the first Newton step is the linear response of
:func:`tenseg.statics.static_displacements` (Sec. 2.6, K h = w); Newton, dynamic
relaxation (and, in tests/formfind/test_three_methods.py, the damped rod dynamics)
reach one equilibrium; the limit load of the shallow two-bar (von Mises) truss is
the maximum of its closed-form load-deflection curve.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import minimize_scalar

from tenseg import Structure
from tenseg.errors import SolverError, StructureError
from tenseg.formfind.relaxation import dynamic_relaxation
from tenseg.statics import static_displacements
from tenseg.statics.nonlinear import nonlinear_statics
from tenseg.statics.nonlinear_model import elastic_model
from tenseg.topologies import prism_tower, regular_prism


def supported_prism():
    s = regular_prism(3).with_stiffness(bars=1e4, strings=1e3)
    return s.with_supports([(i, "xyz") for i in range(3)])


def tower(n=3):
    s = prism_tower(n).with_stiffness(bars=1e3, strings=1e2)
    return s.with_supports([(i, "xyz") for i in range(3)])


def top_load(s, fz=-1.0, fx=0.3):
    W = np.zeros(s.nodes.shape)
    top = np.flatnonzero(np.isclose(s.nodes[2], s.nodes[2].max()))
    W[2, top] = fz
    W[0, top[0]] = fx
    return W


def first_step(s, W):
    m = elastic_model(s, loads=W)
    ev = m.evaluate(np.zeros(m.n_free), 1.0)
    lu, G, scale = m.factor(ev)
    dz, _ = m.solve(lu, G, scale, ev.g, ev.c, ev)
    return m.topology.expand(dz)


@pytest.mark.parametrize("make", [supported_prism, tower])
def test_first_newton_step_is_the_linear_displacement(make):
    s = make()
    W = 1e-6 * top_load(s)
    lin = static_displacements(s, loads=W).displacements
    H = first_step(s, W)
    assert np.abs(H - lin).max() <= 1e-8 * np.abs(lin).max()


def test_first_step_of_a_free_prism_under_a_balanced_load():
    s = regular_prism(4).with_stiffness(bars=1e4, strings=1e3)
    W = np.zeros(s.nodes.shape)
    W[2, :4], W[2, 4:] = 1e-6, -1e-6  # crushing, self-equilibrated
    lin = static_displacements(s, loads=W).displacements
    assert np.abs(first_step(s, W) - lin).max() <= 1e-8 * np.abs(lin).max()


@pytest.mark.slow
@pytest.mark.parametrize("make", [supported_prism, tower])
@pytest.mark.parametrize("rigid", [False, True])
def test_newton_and_dynamic_relaxation_agree(make, rigid):
    s = make()
    if rigid and s.class_k > 1:
        pytest.skip("rigid bars by projection need class 1")
    W = top_load(s)
    p = nonlinear_statics(s, loads=W, steps=4, rigid_bars=rigid)
    assert p.converged and p.final.residual <= 1e-10
    d = dynamic_relaxation(s, loads=W, rigid_bars=rigid, tol=1e-12)
    assert d.converged
    scale = np.abs(p.final.displacements).max()
    assert np.abs(d.structure.nodes - p.final.nodes).max() <= 1e-8 * scale
    assert p.final.verdict == "stable"


def test_slackening_is_followed_with_the_energy_falling():
    s = supported_prism()
    N = s.nodes
    e = (N[:, 4] - N[:, 3]) / np.linalg.norm(N[:, 4] - N[:, 3])
    W = np.zeros(N.shape)
    W[:, 3], W[:, 4] = 5 * e, -5 * e  # pinch the top string 3-4 until it goes slack
    p = nonlinear_statics(s, loads=W, steps=20)
    assert p.converged
    slack = [st.slack_members.size for st in p.states]
    assert slack[0] == 0 and slack[-1] > 0  # strings went slack along the path
    E = p.energies
    assert np.all(np.diff(E) < 0)  # dPi/dt = -w.u < 0
    assert all(st.residual <= 1e-10 for st in p.states)
    assert p.final.slack_members.tolist() == [6]  # string st0 (nodes 3-4)
    d = dynamic_relaxation(s, loads=W, tol=1e-12)
    assert np.abs(d.structure.nodes - p.final.nodes).max() <= 1e-8 * p.final.max_displacement


def von_mises(a=1.0, h=0.1, EA=1e4):
    L0 = math.hypot(a, h)
    s = Structure(np.array([[0, a, 2 * a], [0, h, 0.0]]), bars=[[0, 1], [1, 2]],
                  supports=[(0, "xy"), (2, "xy")], stiffness=[EA / L0] * 2,
                  rest_length=[L0, L0])

    def P(v):  # the apex load at the deflection v: two bars of force EA (L0 - L) / L0
        L = math.hypot(a, h - v)
        return 2 * EA * (L0 - L) / L0 * (h - v) / L

    vmax = minimize_scalar(lambda v: -P(v), bounds=(0, h), method="bounded",
                           options={"xatol": 1e-14}).x
    return s, P(vmax)


def test_limit_point_load_control_reports_it_and_arc_length_passes_it():
    s, Pmax = von_mises()
    W = np.zeros((2, 3))
    W[1, 1] = -1.37 * Pmax
    p = nonlinear_statics(s, loads=W, steps=10)
    assert not p.converged and p.limit_point
    assert "limit point" in p.reason
    assert p.load_factor * 1.37 < 1.0 and p.load_factor * 1.37 > 0.99
    a = nonlinear_statics(s, loads=W, steps=10, method="arc-length")
    assert a.converged and a.limit_point
    assert a.limit_load_factor * 1.37 == pytest.approx(1.0, rel=1e-9)
    assert a.final.nodes[1, 1] < 0  # snapped through
    assert a.final.verdict == "stable"


def test_rest_length_actuation_newton_and_relaxation_agree():
    s = supported_prism()
    l0 = s.resolved().rest_length.copy()
    l0[9] *= 0.98  # shorten the vertical string sv0 by 2 %
    p = nonlinear_statics(s, rest_length=l0, steps=3)
    assert p.converged
    d = dynamic_relaxation(s, rest_length=l0, tol=1e-11)
    assert np.abs(d.structure.nodes - p.final.nodes).max() <= 1e-8 * p.final.max_displacement
    np.testing.assert_allclose(p.final.rest_length, l0)


def test_bad_input_one_clear_message_each_and_no_nan():
    s = supported_prism()
    W = top_load(s)
    # a mechanism under load: the prism without prestress (rest lengths = lengths)
    bare = s.replace(force_density=None, rest_length=s.lengths.copy())
    with pytest.raises(SolverError, match=r"mechanism|singular"):
        nonlinear_statics(bare, loads=W)
    # non-convergence: one Newton iteration allowed
    p = nonlinear_statics(s, loads=100 * W, steps=1, max_iterations=1)
    assert not p.converged and "did not converge" in p.reason
    assert len(p.states) == 1 and p.states[0].load_factor == 0.0
    assert "NaN" not in p.to_json()
    # every string slack: rest lengths 10 % longer than the strings
    l0 = s.resolved().rest_length.copy()
    l0[3:] = 1.1 * s.lengths[3:]
    with pytest.raises(SolverError, match="every string is slack"):
        nonlinear_statics(s.replace(force_density=None, rest_length=l0), loads=W)
    with pytest.raises(StructureError, match=r"no stiffness|has no"):
        nonlinear_statics(regular_prism(3), loads=W)


@pytest.mark.parametrize("load, steps", [(40.0, 10), (200.0, 10), (40.0, 3), (80.0, 10)])
def test_arc_length_finds_the_limit_of_a_load_far_beyond_it_with_long_steps(load, steps):
    """Long arc-length steps past a limit point (the load 10-52 times the von Mises truss's
    limit load): a step that jumped over the limit (or over both turning points of the
    snap) reported no limit point at 200 N, and at 40 N in 10 steps the refinement, stuck
    below its residual floor at 1e-14, reported 0.160 N for 3.811 N.  The steps whose
    determinant sign changes are halved now, and the refinement converges at 1e-12."""
    s, Pmax = von_mises()
    W = np.zeros((2, 3))
    W[1, 1] = -load
    a = nonlinear_statics(s, loads=W, steps=steps, method="arc-length")
    assert a.converged and a.limit_point
    assert a.limit_load_factor * load == pytest.approx(Pmax, rel=1e-9)
    assert a.final.nodes[1, 1] < 0  # snapped through


def test_newton_stops_at_the_rounding_floor_and_says_so():
    """Stiff members and little prestress: the coordinates' rounding alone leaves a relative
    residual of eps max|x| kappa / (largest member force) = 2.5e-8 here, far above 1e-10; the
    iteration stalled there and the start was called "no equilibrium" (the rest lengths
    'do not hold the given shape').  Now Newton stops within 10x that floor and the path's
    reason names it; the answer is the equilibrium all the same (the linear response of a
    small load to 1e-6)."""
    from tenseg.statics import static_displacements

    s = regular_prism(12).with_stiffness(bars=2e8, strings=2e6)
    s = s.with_supports([(i, "xyz") for i in range(12)])
    W = np.zeros((3, 24))
    W[0, 12:] = 1e-3
    p = nonlinear_statics(s, loads=W, steps=1)
    assert p.converged
    assert "rounding floor" in p.reason and "above the tolerance" in p.reason
    assert 1e-10 < max(st.residual for st in p.states) < 1e-6
    lin = static_displacements(s.with_loads(W)).displacements
    d = p.final.displacements
    assert np.abs(d - lin).max() <= 1e-6 * np.abs(lin).max()

