"""The law on a second plant: the MuJoCo model of Example 6.2 (12 strings) in a closed loop.

MuJoCo RK4 at dt = 1e-4 s, the force densities held over each step
(``tenseg.control.run_mujoco``); V(t) and the shape against tenseg's own run.
"""

from __future__ import annotations

import functools
import math

import numpy as np
import pytest

from tenseg.control import ControlError, example_6_2

pytest.importorskip("mujoco")

TOPS = [1, 3, 5]


@functools.cache
def _runs(t: float):
    p = example_6_2()
    return p.run(t=t), p.run_mujoco(t=t)


def _agree(t: float, rtol: float) -> None:
    ours, theirs = _runs(t)
    assert theirs.all_feasible and theirs.integrator.startswith("MuJoCo")
    assert theirs.times[-1] == pytest.approx(t)
    # V(t) of the MuJoCo states against tenseg's (log-interpolated at MuJoCo's times)
    V = np.exp(np.interp(theirs.times, ours.times, np.log(ours.V)))
    np.testing.assert_allclose(theirs.V, V, rtol=rtol)
    # the same shape at the end
    np.testing.assert_allclose(theirs.nodes[-1], ours.nodes[-1], atol=1e-3)
    return ours, theirs


def test_mujoco_closed_loop_follows_tenseg_short():
    _agree(0.3, 1e-4)


def test_mujoco_run_starts_at_rest():
    p = example_6_2()
    x = p.x0.copy()
    x[12] = 0.1
    with pytest.raises(ControlError, match="starts at rest"):
        p.run_mujoco(t=0.01, x0=p.model.project(x))


@pytest.mark.slow
def test_mujoco_closed_loop_example_6_2_ten_seconds():
    # acceptance of issue 20: V(t) to 1e-3 relative over 10 s, the same final height
    ours, theirs = _agree(10.0, 1e-3)
    assert theirs.V[-1] / theirs.V[0] == pytest.approx(math.exp(-10.0), rel=1e-3)
    np.testing.assert_allclose(theirs.nodes[-1, 2, TOPS], ours.nodes[-1, 2, TOPS], atol=1e-4)
    np.testing.assert_allclose(theirs.nodes[-1, 2, TOPS], 0.6, atol=2e-3)
