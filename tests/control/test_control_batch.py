"""Batches under the law of Theorem 6.1 with per-copy gains (issue 21, Deliver 2).

``simulate_batch(model, t, controller=batch_controllers(model, target, delta=[...]))``
runs copy k under the law of ``delta[k]``: the single closed-loop run of
:func:`tenseg.control.control` with that delta and RK4 from the batch's start of copy k
(the perturbed state of seed ``seed + k``), with the law's pass compiled where numba is
installed and its numpy pass otherwise (the same numbers to 1e-12).  Example 6.2 (the
prism to a target 0.6 m high, 12 strings), 30 steps of 1 ms.
"""

from __future__ import annotations

import sys

import numpy as np
import pytest

from tenseg.control import ControlError, batch_controllers, control, example_6_2
from tenseg.dynamics import RK4, simulate_batch
from tenseg.dynamics.fast import FALLBACK_NOTE
from tenseg.errors import StructureError

DELTAS = [0.5, 1.0, 2.0]
T, DT, EPS, SEED = 0.03, 1e-3, 1e-3, 3


@pytest.fixture(scope="module")
def problem():
    return example_6_2()


def _close(a: np.ndarray, b: np.ndarray) -> None:
    assert a.shape == b.shape
    assert np.abs(a - b).max() <= 1e-12 * max(np.abs(b).max(), 1.0)


def _singles(p) -> list:
    m = p.model
    return [control(m, p.target, x0=m.perturbed_state(EPS, seed=SEED + k), t=T, delta=d,
                    integrator=RK4(DT)) for k, d in enumerate(DELTAS)]


def test_copy_k_is_the_closed_loop_run_with_gains_k(problem):
    laws = batch_controllers(problem.model, problem.target, delta=DELTAS)
    assert [law.delta for law in laws] == DELTAS
    batch = simulate_batch(problem.model, T, perturb=EPS, seed=SEED, controller=laws, dt=DT)
    assert batch.copies == 3 and not batch.failed_step.any()
    np.testing.assert_array_equal(batch.parameters["delta"], DELTAS)
    assert "u_min" not in batch.parameters  # the same for every copy: no column
    assert [row["delta"] for row in batch.table()] == DELTAS
    for k, single in enumerate(_singles(problem)):
        np.testing.assert_array_equal(batch.times, single.times)
        _close(batch.states[k], single.states)
        _close(batch.copy(k).nodes, single.nodes)
    # a faster decay moves the structure further in the same time
    assert batch.max_motion[0] < batch.max_motion[1] < batch.max_motion[2]
    assert batch.integrator.startswith("RK4(dt=0.001, closed loop")
    assert any("each copy's law" in n for n in batch.notes)
    assert batch.to_json()  # strict JSON


def test_the_numpy_pass_gives_the_same_copies(problem, monkeypatch):
    compiled = simulate_batch(problem.model, T, perturb=EPS, seed=SEED, dt=DT,
                              controller=batch_controllers(problem.model, problem.target,
                                                           delta=DELTAS))
    monkeypatch.setitem(sys.modules, "numba", None)  # import numba fails
    monkeypatch.delitem(sys.modules, "tenseg.control.compiled", raising=False)
    laws = batch_controllers(problem.model, problem.target, delta=DELTAS)
    assert {law.backend for law in laws} == {"numpy"}
    batch = simulate_batch(problem.model, T, perturb=EPS, seed=SEED, controller=laws, dt=DT)
    assert batch.core == "numpy" and batch.notes.count(FALLBACK_NOTE) == 1
    for k, single in enumerate(_singles(problem)):
        _close(batch.states[k], single.states)
        _close(batch.states[k], compiled.states[k])


def test_one_law_for_every_copy_and_the_errors(problem):
    m = problem.model
    (law,) = batch_controllers(m, problem.target, delta=1.0)
    batch = simulate_batch(m, 0.005, perturb=EPS, copies=2, controller=law, dt=DT)
    assert batch.copies == 2 and "delta" not in batch.parameters  # the same for both
    assert np.abs(batch.states[0] - batch.states[1]).max() > 0  # other starts
    with pytest.raises(StructureError, match=r"controller gives 2 laws for 3 copies"):
        simulate_batch(m, 0.005, copies=3, controller=[law, law], dt=DT)
    with pytest.raises(StructureError, match=r"controller 0 \(str\) is not a control law"):
        simulate_batch(m, 0.005, copies=1, controller=["fast"], dt=DT)
    with pytest.raises(ControlError, match=r"delta = -1 must be > 0"):
        batch_controllers(m, problem.target, delta=[1.0, -1.0])


@pytest.mark.slow
def test_example_6_1_copies_with_gains_are_the_single_runs():
    """The constrained pinned rod of Example 6.1, 1 s of 1 ms steps under four decay rates."""
    from tenseg.control import example_6_1

    p = example_6_1()
    deltas = [0.05, 0.15, 0.5, 1.5]
    laws = batch_controllers(p.model, p.target, delta=deltas)
    batch = simulate_batch(p.model, 1.0, x0=p.x0, controller=laws, dt=1e-3, save_every=50)
    for k, d in enumerate(deltas):
        single = control(p.model, p.target, x0=p.x0, t=1.0, delta=d, integrator=RK4(1e-3),
                         save_every=50)
        _close(batch.states[k], single.states)
