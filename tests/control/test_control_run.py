"""The closed loop: simulate runs it unchanged (RK4, adaptive), the record, the policies, errors."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from control.control_cases import one_string_rod
from tenseg.control import (
    CONTROL_PLOTS,
    ClosedLoop,
    ControlError,
    InfeasibleControlError,
    LyapunovController,
    LyapunovDesign,
    LyapunovWeights,
    control,
    example_6_1,
    load_control,
)
from tenseg.dynamics import RK4, Adaptive, simulate
from tenseg.errors import FileFormatError, SolverError

EX61 = example_6_1()


@pytest.fixture(scope="module")
def run61():
    return EX61.run(t=4.0)


def test_closed_loop_is_a_simulation_model_for_rk4_and_adaptive():
    # ClosedLoop plugs into tenseg.dynamics.simulate as it is
    dyn_target = EX61.target[:3]
    from tenseg.control import AffineDynamics

    design = LyapunovDesign(AffineDynamics(EX61.model), dyn_target)
    for integrator, tol in ((RK4(1e-2), 1e-8), (Adaptive(), 1e-10)):
        law = LyapunovController(design, delta=0.15)
        loop = ClosedLoop(EX61.model, law)
        sim = simulate(loop, 2.0, EX61.x0, integrator=integrator)
        V = np.array([design.value(x) for x in sim.states])
        np.testing.assert_allclose(V, V[0] * np.exp(-0.15 * sim.times), rtol=tol)
        assert law.log.evaluations >= sim.rhs_calls and law.log.infeasible == 0
        # the recorded string forces are u ||s|| >= 0; the energy has no string term
        assert np.all(sim.tensions >= 0) and np.all(sim.energy[:, 1] == 0)


def test_result_records_v_inputs_margin_norm_and_constraint_error(run61):
    r = run61
    T = r.times.size
    assert r.V.shape == r.margin.shape == r.input_norm.shape == r.error.shape == (T,)
    assert r.inputs.shape == r.forces.shape == (T, 3)
    assert r.all_feasible and np.all(r.margin > 0) and np.all(r.inputs >= 0)
    assert r.decay_error() < 1e-9
    np.testing.assert_allclose(r.input_norm, np.linalg.norm(r.inputs, axis=1))
    np.testing.assert_allclose(r.forces, r.inputs * r.string_lengths)
    assert r.unit_error.max() < 1e-9
    assert r.min_margin <= r.margin.min()
    assert r.error[-1] < r.error[0]
    np.testing.assert_allclose(r.target_rod_vectors[:, 0], EX61.target[:3])


def test_summary_is_strict_json_with_the_cli_keys(run61):
    s = run61.summary()
    text = json.dumps(s, allow_nan=False)
    for key in ("V_initial", "V_final", "t_final", "feasible", "min_margin", "final_error",
                "max_u", "steps"):
        assert key in s
    assert s["feasible"] is True and s["t_final"] == 4.0
    assert s["V_ratio"] == pytest.approx(math.exp(-0.6), rel=1e-9)
    data = json.loads(run61.to_json())
    assert len(data["V"]) == run61.times.size and data["norm"] == "2"
    assert "null_reasons" in data and text


def test_save_and_load_round_trip(run61, tmp_path):
    path = run61.save(tmp_path / "run.npz")
    back = load_control(path)
    for name in ("times", "states", "V", "inputs", "margin", "feasible", "target",
                 "event_times", "target_rod_vectors"):
        np.testing.assert_array_equal(getattr(back, name), getattr(run61, name))
    assert back.summary() == run61.summary()
    with pytest.raises(FileFormatError, match="not a tenseg control run"):
        np.savez(tmp_path / "other.npz", a=np.zeros(2))
        load_control(tmp_path / "other.npz")
    with pytest.raises(FileFormatError, match="no control run"):
        load_control(tmp_path / "missing.npz")


@pytest.mark.parametrize("kind", CONTROL_PLOTS)
def test_plots(run61, kind):
    pytest.importorskip("matplotlib")
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ax = run61.plot(kind=kind)
    assert ax.lines
    if kind == "lyapunov":
        assert ax.get_yscale() == "log" and len(ax.lines) == 2
    if kind == "inputs":
        assert len(ax.lines) == 3
    plt.close("all")
    with pytest.raises(ControlError, match="not one of"):
        run61.plot(kind="energy")


def test_rest_lengths_of_a_run(run61):
    r = run61.rest_lengths()  # steel strings: the rest length is the length, to 1e-6
    assert r.ok and r.rest_length.shape == run61.inputs.shape
    soft = run61.rest_lengths(0.05)  # 0.05 N/m strings cannot give u up to 0.09 N/m
    assert not soft.ok and soft.first_bad is not None
    assert "rest length <= 0" in soft.message()


def test_on_infeasible_raise_names_t_and_the_margin():
    s, target = one_string_rod()
    with pytest.raises(InfeasibleControlError, match=r"at t = 0 s: the margin gamma = .* = "
                                                     r"-\d\.\d+ <= 0 \(Lemma 6.2") as info:
        control(s, target, t=1.0)
    assert info.value.t == 0.0 and info.value.margin < 0


@pytest.mark.parametrize("policy", ["hold", "passive"])
def test_on_infeasible_hold_and_passive_are_logged_never_nan(policy):
    s, target = one_string_rod()
    r = control(s, target, t=0.5, on_infeasible=policy, integrator=RK4(1e-2))
    assert not r.all_feasible and not r.summary()["feasible"]
    assert r.infeasible_evaluations > 0 and r.event_times.size > 0
    assert r.event_times[0] == 0.0 and np.all(r.event_margins <= 0)
    assert np.all(np.isfinite(r.inputs)) and np.all(np.isfinite(r.states))
    want = r.target_inputs if policy == "passive" else np.zeros(1)
    np.testing.assert_allclose(r.inputs[0], want)
    assert r.summary()["first_infeasible_t"] == 0.0
    json.dumps(r.summary(), allow_nan=False)


def test_u_min_floor_is_kept():
    r = EX61.run(t=2.0, u_min=0.05)
    assert np.all(r.inputs >= 0.05) and r.decay_error() < 1e-9


@pytest.mark.parametrize("norm", [1, "inf"])
def test_norms_1_and_inf_switch_and_keep_the_decay(norm):
    # the book's discontinuous 1- and inf-norm laws with RK4, and the banded ones adaptively
    fixed = EX61.run(t=3.0, norm=norm, integrator=RK4(1e-3), save_every=10)
    assert fixed.all_feasible and fixed.decay_error() < 1e-4
    active = (fixed.inputs > 0).sum(axis=1)
    if norm == 1:
        assert active.max() == 1  # one string at a time (Lemma 6.2 (a))
    banded = EX61.run(t=3.0, norm=norm, band=1e-3)
    assert banded.decay_error() < 1e-8


def test_adaptive_without_band_explains_the_switching():
    with pytest.raises(SolverError, match=r"switch discontinuously .* give band = 1e-3"):
        EX61.run(norm=1, integrator=Adaptive(max_steps=60))


@pytest.mark.parametrize("settings, match", [
    ({"delta": 0.0}, r"delta = 0 must be > 0"),
    ({"delta": -1.0}, r"delta = -1 must be > 0"),
    ({"norm": 3}, "norm = 3 is not one of 1, 2, inf"),
    ({"weights": LyapunovWeights(Z_b=0.5)}, "not positive definite"),
    ({"on_infeasible": "ignore"}, "on_infeasible"),
    ({"band": 0.9}, "band"),
    ({"u_min": -1.0}, "u_min"),
])
def test_bad_settings_are_one_clear_error(settings, match):
    with pytest.raises(ControlError, match=match):
        EX61.run(t=1.0, **settings)
