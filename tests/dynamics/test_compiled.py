"""The compiled core (tenseg.dynamics.compiled, .fast, .packed) against the numpy reference.

The compiled RK4 takes the stages of RK4.step in the same order; only the sums of the
string forces at the nodes run in another order, so the two trajectories differ by
rounding.  How far rounding grows is the model's own property: the numpy reference
started 1e-16 apart from itself differs by 1.4e-14 after 100 steps and 1.5e-11 after
1000 on the prism at eps = 1e-3 (strings going slack and taut again: 61 switches), so
the trajectories are compared over 300 steps, to 1e-12 of the state's size.

The kernels compile on first use (about 15 s per kernel on this machine) and are cached
on disk; the quick tests use the 3-D kernels only (one lane and many lanes), the planar
ones are in the slow tests.
"""

from __future__ import annotations

import dataclasses
import sys

import numpy as np
import pytest

from tenseg import Structure
from tenseg.dynamics import RK4, rod_model, simulate
from tenseg.dynamics.batch import BatchResult, prestress_rest_lengths, simulate_batch, variant
from tenseg.dynamics.fast import FALLBACK_NOTE, CompiledRHS, CompiledRK4
from tenseg.dynamics.run import simulation_run
from tenseg.errors import SolverError, StructureError
from tenseg.topologies import class1_prism, pinned_rod, planar_cross, regular_prism, six_bar_ball

pytest.importorskip("numba")

STEPS = 300
DT = 1e-4


def _soft(s: Structure, mass: float = 1.0, kappa: float = 50.0) -> Structure:
    return s.with_mass(np.r_[np.full(s.n_bars, mass), np.zeros(s.n_strings)]).with_stiffness(
        bars=1e6, strings=kappa)


def _example_5_8() -> Structure:
    """The prism of Example 5.8: node 0 pinned, node 2 on a plane, node 4 on a line."""
    return _soft(class1_prism(lambda_=5.0)).with_supports([(0, "xyz"), (2, "z"), (4, "xz")])


# name -> (model, eps, dt): free and constrained, slack, gravity, damping, loads, point masses
CASES = {
    "prism, slack (eps 1e-3)": (lambda: rod_model(regular_prism(3)), 1e-3, DT),
    "ball, gravity, damping": (lambda: rod_model(six_bar_ball(), gravity=True, damping=50.0),
                               1e-3, DT),
    "prism, loads, reference 0.3": (lambda: rod_model(_soft(class1_prism(lambda_=5.0))
                                                      .with_loads(np.full((3, 6), 0.2)),
                                                      reference=0.3, gravity=True), 0.02, 1e-3),
    "Example 5.8 (constrained), gravity": (lambda: rod_model(_example_5_8(),
                                                             gravity=[0.3, -1.0, -9.0]),
                                           0.02, 1e-3),
    "pinned rod (constrained), damping": (lambda: rod_model(pinned_rod(), damping=2.0,
                                                            gravity=True), 1e-3, DT),
}


def _compare(model, eps, dt, steps=STEPS, save_every=7, **options):
    x0 = model.perturbed_state(eps, seed=3)
    a = simulate(model, steps * dt, x0, integrator=RK4(dt), save_every=save_every, **options)
    b = simulate(model, steps * dt, x0, integrator=CompiledRK4(dt), save_every=save_every,
                 **options)
    return a, b


@pytest.mark.parametrize("name", sorted(CASES))
def test_compiled_rk4_gives_the_numpy_trajectory(name):
    build, eps, dt = CASES[name]
    model = build()
    a, b = _compare(model, eps, dt)
    assert b.integrator == f"RK4(dt={dt:g}, compiled)"
    np.testing.assert_array_equal(a.times, b.times)
    scale = np.abs(a.states).max()
    assert np.abs(a.states - b.states).max() <= 1e-12 * scale
    np.testing.assert_allclose(b.nodes, a.nodes, rtol=0, atol=1e-12 * np.abs(a.nodes).max())
    assert (a.steps, a.rhs_calls) == (b.steps, b.rhs_calls)
    assert a.slack_events == b.slack_events
    assert FALLBACK_NOTE not in b.notes


def test_slack_events_projection_and_a_span_dt_does_not_divide():
    model = rod_model(regular_prism(3))
    a, b = _compare(model, 1e-3, DT, steps=250, save_every=40, project=True)
    assert a.slack_events == b.slack_events > 0
    assert b.projected and b.max_drift_corrected == pytest.approx(a.max_drift_corrected,
                                                                  rel=1e-6)
    x0 = model.perturbed_state(1e-3)
    a = simulate(model, 0.01234, x0, integrator=RK4(DT), save_every=25)
    b = simulate(model, 0.01234, x0, integrator=CompiledRK4(DT), save_every=25)
    np.testing.assert_array_equal(a.times, b.times)  # the last step shortened to end at t1
    assert b.times[-1] == 0.01234 and b.steps == a.steps == 124
    assert np.abs(a.states - b.states).max() <= 1e-12 * np.abs(a.states).max()


def test_blow_up_and_drift_stop_with_the_numpy_message():
    model = rod_model(regular_prism(3))
    x0 = model.perturbed_state(1e-3)
    messages = []
    for integrator in (RK4(5e-2), CompiledRK4(5e-2)):
        with pytest.raises(SolverError) as err:
            simulate(model, 2.0, x0, integrator=integrator)
        messages.append(str(err.value).replace(", compiled", ""))
    assert messages[0] == messages[1]
    for integrator in (RK4(2e-4), CompiledRK4(2e-4)):
        with pytest.raises(SolverError, match=r"exceeds max_unit_error = 1e-13"):
            simulate(model, 0.05, x0, integrator=integrator, max_unit_error=1e-13)


def test_without_numba_the_numpy_path_runs_and_the_notes_say_so_once(monkeypatch):
    monkeypatch.setitem(sys.modules, "numba", None)  # import numba fails
    model = rod_model(regular_prism(3))
    a, b = _compare(model, 1e-3, DT, steps=40)
    np.testing.assert_array_equal(a.states, b.states)
    assert b.notes.count(FALLBACK_NOTE) == 1
    run = simulation_run(regular_prism(3), 0.002, CompiledRK4(DT), perturb=1e-4)
    assert run.notes.count(FALLBACK_NOTE) == 1 and FALLBACK_NOTE in run.to_text()
    rhs = CompiledRHS(model)
    assert rhs.backend == "numpy"
    x = model.perturbed_state(1e-3)
    np.testing.assert_array_equal(rhs(0.0, x), model.rhs(0.0, x))
    batch = simulate_batch(model, 0.001, perturb=1e-3, copies=2)
    assert batch.threads == 0 and FALLBACK_NOTE in batch.notes


def test_a_model_that_wraps_a_rod_model_runs_its_own_rhs():
    class Doubled:
        """Forwards everything to the rod model but its right-hand side."""

        def __init__(self, inner):
            self.inner = inner

        def __getattr__(self, name):
            return getattr(self.inner, name)

        def rhs(self, t, x):
            return 2.0 * self.inner.rhs(t, x)

    model = rod_model(regular_prism(3))
    wrapped = Doubled(model)
    x0 = model.perturbed_state(1e-3)
    a = simulate(wrapped, 0.002, x0, integrator=RK4(DT))
    b = simulate(wrapped, 0.002, x0, integrator=CompiledRK4(DT))
    np.testing.assert_array_equal(a.states, b.states)


def test_compiled_rhs_takes_the_rest_lengths_of_each_call():
    model = rod_model(six_bar_ball(), damping=20.0, gravity=True)
    rhs = CompiledRHS(model)
    assert rhs.backend == "numba"
    x = model.perturbed_state(1e-3, seed=1)
    x[model.n_coordinates:] = 0.01
    ref = model.rhs(0.0, x)
    np.testing.assert_allclose(rhs(0.0, x), ref, rtol=0, atol=1e-12 * np.abs(ref).max())
    l0 = model.equations.l0 * np.linspace(0.999, 1.001, model.equations.m_s)
    other = dataclasses.replace(model.equations, l0=l0).rhs(x)
    np.testing.assert_allclose(rhs(0.0, x, rest_lengths=l0), other, rtol=0,
                               atol=1e-12 * np.abs(other).max())
    # a zero-order hold: 20 RK4 steps with the rest lengths held
    f = dataclasses.replace(model.equations, l0=l0)
    y = x.copy()
    for _ in range(20):
        y = RK4(DT).step(lambda t, z: f.rhs(z), 0.0, y)
    np.testing.assert_allclose(rhs.advance(x, DT, 20, rest_lengths=l0), y, rtol=0,
                               atol=1e-12 * np.abs(y).max())
    with pytest.raises(StructureError, match="rest_lengths must be 24"):
        rhs(0.0, x, rest_lengths=l0[:3])


# ------------------------------------------------------------------ batches
def test_batch_copies_are_the_single_runs():
    model = rod_model(regular_prism(3))
    levels = [0.5, 1.0, 2.0]
    batch = simulate_batch(model, 0.02, perturb=1e-3, prestress=levels, damping=[0.0, 30.0, 5.0],
                           gravity=[0.0, 9.8, 3.0], save_every=20)
    assert isinstance(batch, BatchResult) and batch.copies == 3 and batch.threads >= 1
    for i, level in enumerate(levels):
        single = variant(model, rest_lengths=prestress_rest_lengths(model, level),
                         damping=[0.0, 30.0, 5.0][i], gravity=[0.0, 9.8, 3.0][i])
        run = simulate(single, 0.02, single.perturbed_state(1e-3, seed=i), integrator=RK4(DT),
                       save_every=20)
        np.testing.assert_array_equal(batch.times, run.times)
        assert np.abs(batch.states[i] - run.states).max() <= 1e-12 * np.abs(run.states).max()
        assert batch.slack_events[i] == run.slack_events
        assert batch.energy_drift[i] == pytest.approx(run.energy_drift(), rel=1e-6, abs=1e-12)
        assert batch.max_unit_error[i] == pytest.approx(run.unit_error.max(), rel=1e-3,
                                                        abs=1e-15)
        np.testing.assert_allclose(batch.copy(i).energy, run.energy, rtol=1e-9, atol=1e-9)
    rows = batch.table()
    assert [r["prestress"] for r in rows] == levels and rows[0]["status"] == "ok"
    data = batch.to_dict()
    assert data["copies"] == 3 and len(data["table"]) == 3
    assert "prestress" in batch.to_text()


def test_a_copy_that_fails_stops_alone():
    model = rod_model(regular_prism(3))
    x0 = np.stack([model.perturbed_state(1e-3, seed=0)] * 5)
    x0[3, model.n_coordinates:] = 1e3  # far too fast for dt: blows up
    batch = simulate_batch(model, 0.01, x0, save_every=10)
    assert np.count_nonzero(batch.failed_step) == 1 and batch.failed_step[3] > 0
    assert "exceeds max_unit_error" in batch.failure[3] or "finite" in batch.failure[3]
    assert np.all(np.isfinite(batch.states[[0, 1, 2, 4]]))
    assert batch.table()[3]["status"] != "ok"
    run = simulate(model, 0.01, x0[0], integrator=RK4(DT), save_every=10)
    assert np.abs(batch.states[4] - run.states).max() <= 1e-12 * np.abs(run.states).max()
    assert batch.to_json()  # strict JSON with a failed copy


def test_batch_of_models_of_one_topology_and_its_errors():
    a = rod_model(_example_5_8(), gravity=True)
    b = rod_model(_soft(class1_prism(lambda_=5.0), mass=2.0).with_supports(
        [(0, "xyz"), (2, "z"), (4, "xz")]), gravity=True)
    batch = simulate_batch([a, b], 0.01, perturb=0.02, dt=1e-3, save_every=5)
    for i, m in enumerate((a, b)):
        run = simulate(m, 0.01, m.perturbed_state(0.02, seed=i), integrator=RK4(1e-3),
                       save_every=5)
        assert np.abs(batch.states[i] - run.states).max() <= 1e-12 * np.abs(run.states).max()
    with pytest.raises(StructureError, match="another topology"):
        simulate_batch([a, rod_model(regular_prism(3))], 0.001)
    with pytest.raises(StructureError, match="prestress has shape"):
        simulate_batch(a, 0.001, copies=3, prestress=[1.0, 2.0])


@pytest.mark.slow
def test_planar_models_compile_and_agree():
    model = rod_model(_soft(planar_cross(gamma=2.0)), gravity=2.0, damping=0.5)
    a, b = _compare(model, 0.02, 1e-3)
    assert np.abs(a.states - b.states).max() <= 1e-12 * np.abs(a.states).max()
    batch = simulate_batch(model, 0.05, perturb=0.02, copies=3, dt=1e-3, save_every=10)
    run = simulate(model, 0.05, model.perturbed_state(0.02, seed=1), integrator=RK4(1e-3),
                   save_every=10)
    assert np.abs(batch.states[1] - run.states).max() <= 1e-12 * np.abs(run.states).max()
