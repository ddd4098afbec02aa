"""The Integrator protocol (issue 19): step and run, a plug-in integrator, a run's evaluation.

simulate calls ``integrator.run`` and dispatches on nothing else; RK4.run steps with
RK4.step, so one step of a run is one call of step; a model wrapper with its own
right-hand side (the form a controller takes) is stepped through that right-hand side.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pytest

from tenseg.dynamics.integrate import RK4, Adaptive, Integrator, simulate
from tenseg.dynamics.integrators import Recorder
from tenseg.dynamics.model import rod_model
from tenseg.errors import SolverError, StructureError
from tenseg.topologies import class1_prism


@pytest.fixture(scope="module")
def prism():
    model = rod_model(class1_prism())
    return model, model.perturbed_state(1e-3, seed=2)


def _oscillator(omega: float):
    def f(t: float, x: np.ndarray) -> np.ndarray:
        return np.array([x[1], -omega ** 2 * x[0]])
    return f


def test_both_integrators_are_integrators_and_other_things_are_not():
    assert isinstance(RK4(1e-3), Integrator)
    assert isinstance(Adaptive(), Integrator)
    assert not isinstance("rk4", Integrator)


def test_rk4_step_is_one_step_of_a_run(prism):
    model, x0 = prism
    run = simulate(model, 1e-4, x0, integrator=RK4(1e-4))
    x1 = RK4(1e-4).step(model.rhs, 0.0, x0, 1e-4)
    np.testing.assert_array_equal(x1, run.states[-1])
    np.testing.assert_array_equal(x0, prism[1])  # the step leaves x alone
    # the step of the default size, with k1 given, with work arrays: the same numbers
    np.testing.assert_array_equal(RK4(1e-4).step(model.rhs, 0.0, x0), x1)
    work = (np.empty_like(x0), np.empty_like(x0))
    np.testing.assert_array_equal(
        RK4(1e-4).step(model.rhs, 0.0, x0, k1=model.rhs(0.0, x0), work=work), x1)


def test_rk4_step_of_any_right_hand_side_is_fourth_order():
    f = _oscillator(2 * math.pi)
    x0 = np.array([1.0, 0.0])
    errors = []
    for n in (50, 100):
        x, h = x0, 1.0 / n
        for k in range(n):
            x = RK4(h).step(f, k * h, x)
        errors.append(float(np.abs(x - x0).max()))  # one period: back at the start
    assert errors[0] / errors[1] == pytest.approx(16.0, rel=0.1)


def test_adaptive_step_reaches_t_plus_h(prism):
    model, x0 = prism
    ad = Adaptive(rtol=1e-10, atol=1e-12)
    x1 = ad.step(model.rhs, 0.0, x0, 2e-3)
    run = simulate(model, 2e-3, x0, integrator=ad)
    np.testing.assert_allclose(x1, run.states[-1], rtol=0, atol=1e-9)
    f = _oscillator(1.0)
    np.testing.assert_allclose(ad.step(f, 0.0, np.array([1.0, 0.0]), 1.0),
                               [math.cos(1.0), -math.sin(1.0)], atol=1e-8)


def test_adaptive_step_keeps_its_step_bound():
    with pytest.raises(SolverError, match=r"took max_steps = 3 steps from t = 0 s"):
        Adaptive(max_steps=3).step(_oscillator(100.0), 0.0, np.array([1.0, 0.0]), 10.0)


@dataclass(frozen=True)
class Euler:
    """A plug-in integrator: explicit Euler, its own loop, the same recorder."""

    dt: float

    def step(self, f, t, x, h):
        return x + h * f(t, x)

    def run(self, model, x, t0, t1, recorder: Recorder, *, project, limit):
        n = round((t1 - t0) / self.dt)
        for k in range(1, n + 1):
            x = self.step(model.rhs, t0 + (k - 1) * self.dt, x, self.dt)
            recorder.step(k, t0 + k * self.dt, x, k == n)
        return n, n

    def blow_up_cause(self, model, start):
        return "explicit Euler"


def test_a_plug_in_integrator_runs_through_simulate(prism):
    model, x0 = prism
    run = simulate(model, 1e-3, x0, integrator=Euler(1e-5), save_every=10)
    assert run.steps == run.rhs_calls == 100
    assert run.times.shape == (11,) and run.integrator.startswith("Euler(")
    assert np.all(np.isfinite(run.nodes))


def test_an_integrator_missing_run_is_refused_with_the_same_message():
    class StepOnly:
        def step(self, f, t, x, h):
            return x

    with pytest.raises(StructureError, match=r"integrator must be RK4\(dt\) or Adaptive\(\.\.\.\); "
                                             r"got StepOnly"):
        simulate(rod_model(class1_prism()), 1e-3, integrator=StepOnly())


class Pushed:
    """A model with a control input: the rod model plus a constant generalized force on q.

    It forwards everything else to the rod model (``evaluation`` too): the integrators
    must step its own ``rhs``, not the evaluation of the model inside.
    """

    def __init__(self, model, push: float) -> None:
        self.inner = model
        self.push = push

    def rhs(self, t, x):
        out = self.inner.rhs(t, x)
        out[self.inner.n_state // 2:] += self.push
        return out

    def __getattr__(self, name):
        return getattr(self.inner, name)


def test_a_model_wrapper_is_stepped_through_its_own_rhs(prism):
    model, x0 = prism
    plain = simulate(model, 1e-3, x0, integrator=RK4(1e-4))
    same = simulate(Pushed(model, 0.0), 1e-3, x0, integrator=RK4(1e-4))
    pushed = simulate(Pushed(model, 1.0), 1e-3, x0, integrator=RK4(1e-4))
    np.testing.assert_array_equal(same.states, plain.states)
    assert same.slack_events == plain.slack_events
    assert not np.allclose(pushed.states[-1], plain.states[-1], rtol=0, atol=1e-9)


def test_a_run_keeps_its_evaluation_and_the_model_nothing(prism):
    model, x0 = prism
    first = simulate(model, 1e-3, x0, integrator=RK4(1e-4))
    again = simulate(model, 1e-3, x0, integrator=RK4(1e-4))
    np.testing.assert_array_equal(first.states, again.states)
    one, two = model.evaluation(), model.evaluation()
    one.rhs(0.0, x0)
    assert two.last_slack() is None and one.last_slack() is not None
