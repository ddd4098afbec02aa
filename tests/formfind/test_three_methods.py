"""Three methods, one equilibrium (issue 22): Newton with rigid bars, dynamic relaxation with
rigid bars, and the damped rod dynamics of tenseg.dynamics (Chapter 5) settled to rest."""

from __future__ import annotations

import numpy as np
import pytest

from tenseg.dynamics import Adaptive, rod_model, simulate
from tenseg.formfind.relaxation import dynamic_relaxation
from tenseg.statics.nonlinear import nonlinear_statics
from tenseg.topologies import regular_prism


@pytest.mark.slow
def test_loaded_prism_newton_relaxation_and_damped_dynamics_agree():
    s = regular_prism(3).with_stiffness(bars=1e4, strings=1e3)
    s = s.with_supports([(i, "xyz") for i in range(3)]).with_mass(np.full(12, 0.01))
    W = np.zeros((3, 6))
    W[2, 3:] = -1.0
    W[0, 3] = 0.3
    p = nonlinear_statics(s, loads=W, steps=5, rigid_bars=True)
    d = dynamic_relaxation(s, loads=W, rigid_bars=True, tol=1e-12)
    scale = np.abs(p.final.displacements).max()
    assert np.abs(d.structure.nodes - p.final.nodes).max() <= 1e-8 * scale
    # string damping c = 5 N s/m, 15 s: measured 3.0e-9 (DOP853, rtol 1e-12), 100 s of CPU
    m = rod_model(s.with_loads(W), damping=5.0)
    r = simulate(m, 15.0, integrator=Adaptive(rtol=1e-12, atol=1e-14), save_every=1000)
    assert np.abs(r.nodes[-1] - p.final.nodes).max() <= 1e-8 * scale
