"""Three methods, one equilibrium (issue 22): Newton with rigid bars, dynamic relaxation with
rigid bars, and the damped rod dynamics of tenseg.dynamics (Chapter 5) settled to rest.

A loaded prism and a loaded tower (the 2-stage Snelson tower, class 1, so that the rod
model takes it; the three bottom nodes pinned, every top node loaded down by 1 N and one
sideways by 0.3 N).  The dynamics is settled by string damping chosen near the fastest
decay (c = 20 and 10 N s/m; the decay to 1e-8 of the displacement takes 0.95 and 0.8 s of
motion, measured), integrated by the compiled RK4 (step 1e-4 s) with projection onto
the rod constraints.  The rest state is compared with Newton's and its speed checked,
not only its sampled positions: with too much damping for the step (the tower at
c = 20 N s/m and 1e-4 s, or c = 5 and 5e-4 s) RK4 is beyond its stability limit on
the damped fast modes and falls into a bounded oscillation (strings slackening), whose
samples every 0.5 s stand still 2.7e-3 and 0.30 of the displacement away from the
equilibrium at a speed of 0.02 and 0.23 m/s (measured).
"""

from __future__ import annotations

import numpy as np
import pytest

from tenseg.dynamics import Adaptive, CompiledRK4, rod_model, simulate
from tenseg.formfind.relaxation import dynamic_relaxation
from tenseg.statics.nonlinear import nonlinear_statics
from tenseg.topologies import regular_prism, snelson_tower

# structure, string damping (N s/m)
CASES = {"prism": (lambda: regular_prism(3), 20.0), "tower": (lambda: snelson_tower(2), 10.0)}


def loaded(name):
    """The structure (base pinned, masses 0.01 kg) and its top load."""
    s = CASES[name][0]().with_stiffness(bars=1e4, strings=1e3)
    z = s.nodes[2]
    base = np.flatnonzero(np.isclose(z, z.min()))
    top = np.flatnonzero(np.isclose(z, z.max()))
    s = s.with_supports([(int(i), "xyz") for i in base]).with_mass(np.full(s.n_members, 0.01))
    W = np.zeros(s.nodes.shape)
    W[2, top] = -1.0
    W[0, top[0]] = 0.3
    return s, W


@pytest.mark.parametrize("name", list(CASES))
def test_loaded_prism_and_tower_newton_relaxation_and_damped_dynamics_agree(name):
    s, W = loaded(name)
    p = nonlinear_statics(s, loads=W, steps=5, rigid_bars=True)
    assert p.converged and p.final.verdict == "stable"
    scale = np.abs(p.final.displacements).max()
    # relative residual 1e-10: measured 6.3e-11 (prism), 3.8e-10 (tower, 1,250 steps, 2 s)
    d = dynamic_relaxation(s, loads=W, rigid_bars=True, tol=1e-10)
    assert d.converged
    assert np.abs(d.structure.nodes - p.final.nodes).max() <= 1e-8 * scale
    # 2.5 s of motion, 25,000 steps: measured 9e-14 (prism), 9e-13 (tower), 0.55 and
    # 0.25 s of wall time once compiled
    m = rod_model(s.with_loads(W), damping=CASES[name][1])
    r = simulate(m, 2.5, integrator=CompiledRK4(1e-4), save_every=25_000, project=True)
    assert np.abs(r.nodes[-1] - p.final.nodes).max() <= 1e-8 * scale
    speed = np.abs(m.node_velocities(r.states[-1])).max()
    assert speed <= 1e-8 * scale  # at rest


@pytest.mark.slow
def test_loaded_prism_settled_by_the_adaptive_integrator():
    """The same rest state by scipy's DOP853 (an integrator independent of the compiled RK4)."""
    s, W = loaded("prism")
    p = nonlinear_statics(s, loads=W, steps=5, rigid_bars=True)
    scale = np.abs(p.final.displacements).max()
    # string damping c = 5 N s/m, 15 s: measured 3.0e-9 (DOP853, rtol 1e-12), 100 s of CPU
    m = rod_model(s.with_loads(W), damping=5.0)
    r = simulate(m, 15.0, integrator=Adaptive(rtol=1e-12, atol=1e-14), save_every=1000)
    assert np.abs(r.nodes[-1] - p.final.nodes).max() <= 1e-8 * scale
