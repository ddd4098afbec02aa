"""The checks before a run: rod constraints of the states, the target an equilibrium (LP)."""

from __future__ import annotations

import numpy as np
import pytest

from control.control_cases import SUPPORTS_5_8, soft
from tenseg.control import AffineDynamics, ControlError, control, equilibrium_inputs
from tenseg.control.target import resolve_state
from tenseg.dynamics import rod_model
from tenseg.topologies import class1_prism

PRISM = soft(class1_prism()).with_supports(SUPPORTS_5_8)
MODEL = rod_model(PRISM)
DYN = AffineDynamics(MODEL)


def test_target_prism_is_an_equilibrium_and_u_d_holds_it_book_line_4063():
    x_d = resolve_state(MODEL, class1_prism(h=0.6).nodes, "the target")
    u_d = equilibrium_inputs(DYN, x_d, np.zeros(12))
    assert np.all(u_d >= 0) and u_d.sum() == pytest.approx(1.0)   # u_d != 0 (line 4083)
    # at rest under u_d the prism does not move: q'' = 0
    acc = DYN.accelerations(x_d, u_d)
    assert np.abs(acc).max() < 1e-9
    # a floor of 0.1 N/m on the nine strings of the minimal prism: its self-stress, scaled
    floor = np.r_[np.full(9, 0.1), np.zeros(3)]
    u_f = equilibrium_inputs(DYN, x_d, floor)
    assert np.all(u_f >= floor - 1e-12)
    assert np.abs(DYN.accelerations(x_d, u_f)).max() < 1e-9
    # but the diagonals carry nothing at the 30 degree twist (Example 5.4, ERRATA 23): with a
    # floor on them too the target is no equilibrium, and the error says by how much
    with pytest.raises(ControlError, match=r"u >= u_min \(largest 0.1 N/m\): .* residual of at "
                                           r"least 0.\d+ N per N/m .* at rod \d"):
        equilibrium_inputs(DYN, x_d, np.full(12, 0.1))


def test_target_that_is_no_equilibrium_names_the_residual():
    # the prism at another twist (45 deg) is no equilibrium of the 9 minimal strings
    nine = PRISM.replace(strings=PRISM.strings[:9], force_density=None, rest_length=None,
                         stiffness=None, mass=None)
    model = rod_model(soft(nine))
    twisted = class1_prism(h=0.6, alpha=np.radians(45)).nodes
    with pytest.raises(ControlError, match=r"no equilibrium for any string force densities "
                                           r"u >= 0, u != 0: .* residual of at least .* N"):
        control(model, twisted, t=1.0)


def test_rounded_book_states_break_the_rod_constraint_errata_27():
    # the printed 4-decimal b_1(0) = (0.4243, 0.4243, 0.8) has ||b|| = 1.00003
    x = MODEL.initial_state().copy()
    x[0:3] = [0.4243, 0.4243, 0.8]
    with pytest.raises(ControlError, match=r"violates the rod constraint \|\|b_j\|\| = 1 .* "
                                           r"by 3\.\d+e-05 at rod 0"):
        control(MODEL, x, t=1.0)
    with pytest.raises(ControlError, match="the initial state violates"):
        control(MODEL, class1_prism(h=0.6).nodes, x0=x, t=1.0)


def test_states_off_the_supports_or_rods():
    nodes = class1_prism(h=0.6).nodes.copy()
    nodes[2, 2] = 0.1  # rod 2's bottom off the xy-plane (with its rod moved along)
    nodes[2, 3] += 0.1
    with pytest.raises(ControlError, match=r"the target violates the rod constraints: .*support"):
        control(MODEL, nodes, t=1.0)
    nodes = class1_prism(h=0.6).nodes.copy()
    nodes[:, 1] *= 1.1
    with pytest.raises(ControlError, match="rods are rigid"):
        control(MODEL, nodes, t=1.0)
    x = MODEL.initial_state()
    x[12:15] = x[0:3]  # bdot along b stretches rod 1
    with pytest.raises(ControlError, match="stretches rod 0"):
        control(MODEL, class1_prism(h=0.6).nodes, x0=x, t=1.0)


def test_target_with_a_different_topology():
    nine = class1_prism(h=0.6).replace(strings=class1_prism().strings[:9],
                                       force_density=None)
    with pytest.raises(ControlError, match="different topology: 9 strings, the controlled "
                                           "structure 12"):
        control(MODEL, nine, t=1.0)
    with pytest.raises(ControlError, match="different supports"):
        control(MODEL, class1_prism(h=0.6), t=1.0)
    with pytest.raises(ControlError, match="has 5 numbers"):
        control(MODEL, np.zeros(5), t=1.0)
