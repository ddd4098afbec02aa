"""simulate(), RK4, Adaptive and SimulationResult (issue 9, items 5 and 6).

The integrators are tested on models with known answers first (a harmonic
oscillator, exact solution cos(omega t)), then on rod models: the nodal
reference of tests/dynamics/reference.py and tenseg's own RodModel.
"""

from __future__ import annotations

import json
import math
from typing import NamedTuple

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from dynamics.reference import NodalModel
from tenseg.dynamics.integrate import RK4, Adaptive, simulate
from tenseg.dynamics.result import ENERGY_COLUMNS, SimulationResult, load_simulation
from tenseg.errors import FileFormatError, SolverError, StructureError
from tenseg.topologies import regular_prism


class _Energy(NamedTuple):
    kinetic: float
    strings: float
    gravity: float
    total: float


class Oscillator:
    """x'' = -omega^2 x as a duck-typed model: one 'string' that is slack while x < 0."""

    def __init__(self, omega: float = 2 * np.pi) -> None:
        self.omega = omega
        self.n_state = 2
        self.notes = ("toy oscillator",)
        self.calls = 0

    def initial_state(self) -> np.ndarray:
        return np.array([1.0, 0.0])

    def exact(self, t: float) -> np.ndarray:
        w = self.omega
        return np.array([np.cos(w * t), -w * np.sin(w * t)])

    def rhs(self, t: float, x: np.ndarray) -> np.ndarray:
        self.calls += 1
        return np.array([x[1], -self.omega ** 2 * x[0]])

    def nodes(self, x: np.ndarray) -> np.ndarray:
        return x[:1].reshape(1, 1)

    def string_tensions(self, x: np.ndarray) -> np.ndarray:
        return np.array([max(x[0], 0.0)])

    def slack(self, x: np.ndarray) -> np.ndarray:
        return np.array([x[0] < 0.0])

    def energy(self, x: np.ndarray) -> _Energy:
        k, v = 0.5 * x[1] ** 2, 0.5 * self.omega ** 2 * x[0] ** 2
        return _Energy(k, v, 0.0, k + v)

    def unit_error(self, x: np.ndarray) -> float:
        return 0.0

    def project(self, x: np.ndarray) -> np.ndarray:
        return x.copy()

    def rod_coordinates(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return np.zeros((1, 0)), np.zeros((1, 0))


def prism_reference(kappa: float = 200.0) -> NodalModel:
    """The regular 3-bar prism, 1 kg bars, strings of stiffness kappa stretched 3-5 % by a
    prestress of bar force density 10 N/m (so that small motions never slacken them)."""
    s = regular_prism(3, lambda_=10.0).with_stiffness(bars=1e6, strings=kappa)
    s = s.with_mass(np.r_[np.ones(3), np.zeros(s.n_strings)])
    return NodalModel(s)


# ------------------------------------------------------------------ RK4 accuracy
def test_rk4_fourth_order_on_oscillator():
    # Global RK4 error ~ C dt^4: halving dt divides it by 16 (15-17: the O(dt^5) rest).
    model = Oscillator()
    errs = []
    for dt in (0.02, 0.01, 0.005):
        r = simulate(model, 1.0, integrator=RK4(dt))
        errs.append(np.abs(r.states[-1] - model.exact(1.0)).max())
    ratios = np.array(errs[:-1]) / np.array(errs[1:])
    assert np.all((ratios > 15.0) & (ratios < 17.0)), ratios


def test_rk4_fourth_order_on_rods():
    # The nonlinear prism (nodal reference, no slack): errors against DOP853 at rtol 1e-13
    # shrink about 16-fold per halving of dt.  The observed order log2(ratio) approaches 4
    # from above (4.19, then 4.09: the dt^5 term still counts at dt = 4 ms), hence the bounds.
    model = prism_reference()
    x0 = model.perturbed_state(1e-3, speed=0.02, seed=3)
    ref = simulate(model, 0.5, x0, integrator=Adaptive(rtol=1e-13, atol=1e-14))
    assert not ref.slack.any()
    errs = []
    for dt in (0.004, 0.002, 0.001):
        r = simulate(model, 0.5, x0, integrator=RK4(dt))
        errs.append(np.abs(r.nodes[-1] - ref.nodes[-1]).max())
    order = np.log2(np.array(errs[:-1]) / np.array(errs[1:]))
    assert np.all((order > 3.8) & (order < 4.3)), (errs, order)
    assert abs(order[-1] - 4.0) < 0.15, (errs, order)


def test_adaptive_on_oscillator():
    # DOP853 at rtol 1e-10 over one period: error at the level of the tolerance.
    model = Oscillator()
    r = simulate(model, 1.0, integrator=Adaptive(rtol=1e-10, atol=1e-12))
    assert r.times[-1] == 1.0
    assert np.abs(r.states[-1] - model.exact(1.0)).max() < 1e-8
    assert r.rhs_calls > r.steps > 1
    assert r.integrator == "DOP853(rtol=1e-10, atol=1e-12)"
    for method in ("RK45", "RK23", "Radau", "BDF", "LSODA"):
        r = simulate(model, 0.2, integrator=Adaptive(method, rtol=1e-8, atol=1e-10))
        assert np.abs(r.states[-1] - model.exact(0.2)).max() < 1e-5, method


def test_adaptive_max_step():
    model = Oscillator()
    r = simulate(model, 1.0, integrator=Adaptive(max_step=0.01, rtol=1e-6))
    assert np.diff(r.times).max() <= 0.01 + 1e-15
    assert "max_step=0.01" in r.integrator


# ------------------------------------------------------------------ steps and saving
def test_steps_saving_and_last_step():
    model = Oscillator()
    r = simulate(model, (0.0, 1.0), integrator=RK4(0.01), save_every=7)
    assert r.steps == 100 and r.rhs_calls == 400
    np.testing.assert_allclose(r.times[:-1], 0.07 * np.arange(15), rtol=0, atol=1e-14)
    assert r.times[-1] == 1.0 and r.n_saved == 16
    # 0.0105 / 0.001 is not an integer: 11 steps, the last one 0.5 ms long, ending at t1
    r = simulate(model, (0.0, 0.0105), integrator=RK4(1e-3))
    assert r.steps == 11 and r.times[-1] == 0.0105
    np.testing.assert_allclose(r.states[-1], model.exact(0.0105), atol=1e-12)
    # a start time other than 0
    r = simulate(model, (2.0, 3.0), integrator=RK4(0.01), save_every=50)
    np.testing.assert_allclose(r.times, [2.0, 2.5, 3.0], atol=1e-14)


def test_slack_events_counted_at_every_step():
    # x = cos(2 pi t) turns negative at t = 0.25, 1.25, 2.25: three taut -> slack switches,
    # whatever the saving interval.
    model = Oscillator()
    for k in (1, 1000):
        r = simulate(model, 3.2, integrator=RK4(1e-3), save_every=k)
        assert r.slack_events == 3
    assert r.n_saved == 5


def test_progress_callback():
    seen: list[float] = []
    simulate(Oscillator(), 1.0, integrator=RK4(1e-4), progress=seen.append)
    assert seen[-1] == 1.0
    assert np.all(np.diff(seen) > 0) and 0 < seen[0] <= 0.02
    assert 50 <= len(seen) <= 102
    seen.clear()
    simulate(Oscillator(), 1.0, integrator=Adaptive(rtol=1e-8), progress=seen.append)
    assert seen[-1] == 1.0 and np.all(np.diff(seen) > 0)


# ------------------------------------------------------------------ projection
def test_projection_rk4_and_adaptive():
    model = prism_reference()
    model.project = _nodal_projection(model)  # the reference has none of its own
    x0 = model.perturbed_state(1e-3, speed=0.05, seed=1)
    r = simulate(model, 0.2, x0, integrator=RK4(0.01), project=True)
    assert r.projected and 0 < r.max_drift_corrected < 1e-6
    assert r.unit_error.max() < 1e-14
    r = simulate(model, 0.2, x0, integrator=Adaptive(rtol=1e-6, atol=1e-9), project=True)
    assert r.unit_error.max() < 1e-14 and r.max_drift_corrected > 0
    with pytest.raises(StructureError, match="project=True works with RK4"):
        simulate(model, 0.2, x0, integrator=Adaptive("Radau"), project=True)


def _nodal_projection(model: NodalModel):
    """Free bars only: scale each bar about its midpoint to its length, remove the
    stretching part of its end velocities."""
    def project(x: np.ndarray) -> np.ndarray:
        N, V = model.nodes(x), model.node_velocities(x)
        a, b = model.bars[:, 0], model.bars[:, 1]
        mid, D = 0.5 * (N[:, a] + N[:, b]), N[:, b] - N[:, a]
        u = D / np.linalg.norm(D, axis=0)
        half = 0.5 * model.lengths * u
        N[:, a], N[:, b] = mid - half, mid + half
        rate = ((V[:, b] - V[:, a]) * u).sum(axis=0)
        V[:, a] += 0.5 * rate * u
        V[:, b] -= 0.5 * rate * u
        return model.state_from(N, V)
    return project


# ------------------------------------------------------------------ blow-up and bad input
def test_blow_up_is_a_clear_error_never_nan():
    # omega dt = 2.89, past the imaginary axis's 2.83 but inside the 2.96 that every
    # direction exceeds: not refused at the start, RK4 amplifies every step until the
    # state overflows, and the error explains it
    with pytest.raises(SolverError, match=r"stopped at t = .*dt = 0\.46 is too large.*"
                                          r"rate of about 6\.\d"):
        simulate(Oscillator(), 20000.0, integrator=RK4(0.46))
    # omega dt = 6.3 > 2.96: outside RK4's region in every direction, refused at once
    with pytest.raises(SolverError, match=r"refused before its first step: dt = 1 is too "
                                          r"large.*rate of about 6\.\d.*dt <= 0\.41"):
        simulate(Oscillator(), 2000.0, integrator=RK4(1.0))
    # rods: dt far too large for the stiffest string (it would lose ||b|| = 1 first)
    model = prism_reference()
    x0 = model.perturbed_state(1e-2, speed=0.5, seed=0)
    with pytest.raises(SolverError, match=r"refused before its first step: dt = 0\.5 is too "
                                          r"large"):
        simulate(model, 50.0, x0, integrator=RK4(0.5))


def test_a_damping_too_strong_for_the_step_is_refused_not_left_bounded_and_wrong():
    """A string damping whose decay rate puts RK4 outside its region (issue 22's three-method
    tower: c = 20 N s/m at dt = 1e-4 s): the run would stay bounded because strings slacken,
    at 2.7e-3 to 0.3 of the displacement from the equilibrium, and look settled; it is
    refused before its first step, with the step that works; half the damping runs."""
    from tenseg.dynamics import CompiledRK4, rod_model
    from tenseg.topologies import snelson_tower

    s = snelson_tower(2).with_stiffness(bars=1e4, strings=1e3)
    z = s.nodes[2]
    base = np.flatnonzero(z <= z.min() + 1e-9)
    s = s.with_supports([(int(i), "xyz") for i in base]).with_mass(np.full(s.n_members, 0.01))
    for integrator in (RK4(1e-4), CompiledRK4(1e-4)):
        with pytest.raises(SolverError, match=r"refused before its first step: dt = 0\.0001 "
                                              r"is too large.*rate of about 3\.1e\+04.*"
                                              r"dt <= 8\.4\de-05 s, less damping"):
            simulate(rod_model(s, damping=20.0), 0.01, integrator=integrator)
    r = simulate(rod_model(s, damping=10.0), 0.01, integrator=RK4(1e-4))
    assert np.isfinite(r.states).all()
    # a batch checks the copies of the fastest rates: here the most damped one
    from tenseg.dynamics import simulate_batch

    with pytest.raises(SolverError, match=r"the batch \(copy 1\) refused before its first "
                                          r"step: dt = 0\.0001 is too large"):
        simulate_batch(rod_model(s), 0.01, copies=3, damping=[1.0, 20.0, 10.0], perturb=1e-4)


def test_bad_input():
    model = Oscillator()
    for dt in (0.0, -1e-3, math.nan, math.inf, "0.1"):
        with pytest.raises(StructureError, match="dt"):
            RK4(dt)  # type: ignore[arg-type]
    with pytest.raises(StructureError, match="reversed"):
        simulate(model, (1.0, 0.5))
    with pytest.raises(StructureError, match="reversed"):
        simulate(model, (1.0, 1.0))
    with pytest.raises(StructureError, match="t_span"):
        simulate(model, -1.0)
    with pytest.raises(StructureError, match="t_span"):
        simulate(model, (0.0, math.inf))
    with pytest.raises(StructureError, match="save_every"):
        simulate(model, 1.0, save_every=0)
    with pytest.raises(StructureError, match="n_state = 2"):
        simulate(model, 1.0, np.zeros(3))
    with pytest.raises(StructureError, match=r"x0\[1\]"):
        simulate(model, 1.0, np.array([0.0, np.nan]))
    with pytest.raises(StructureError, match="integrator"):
        simulate(model, 1.0, integrator=1e-3)  # type: ignore[arg-type]
    with pytest.raises(StructureError, match="progress"):
        simulate(model, 1.0, progress=3)  # type: ignore[arg-type]
    with pytest.raises(StructureError, match="max_unit_error"):
        simulate(model, 1.0, max_unit_error=0.0)
    with pytest.raises(StructureError, match="method"):
        Adaptive("Euler")
    with pytest.raises(StructureError, match="rtol"):
        Adaptive(rtol=0.0)
    with pytest.raises(StructureError, match="atol"):
        Adaptive(atol=-1.0)
    with pytest.raises(StructureError, match="max_step"):
        Adaptive(max_step=0.0)
    # rods not unit in x0
    rods = prism_reference()
    x0 = rods.initial_state()
    x0[0] += 0.1
    with pytest.raises(StructureError, match="must be unit"):
        simulate(rods, 1.0, x0)


# ------------------------------------------------------------------ the result
def _small_run() -> SimulationResult:
    model = prism_reference()
    x0 = model.perturbed_state(1e-3, speed=0.02, seed=2)
    return simulate(model, 0.1, x0, integrator=RK4(1e-3), save_every=10)


def test_result_fields_and_summary():
    r = _small_run()
    T = r.n_saved
    assert T == 11
    assert r.states.shape == (T, 36) and r.nodes.shape == (T, 3, 6)
    assert r.rod_points.shape == r.rod_vectors.shape == (T, 3, 3)
    assert r.tensions.shape == r.slack.shape == (T, 9) and r.slack.dtype == bool
    assert r.energy.shape == (T, 4) and ENERGY_COLUMNS[3] == "total"
    np.testing.assert_allclose(r.energy[:, 3], r.energy[:, :3].sum(axis=1), rtol=1e-14)
    np.testing.assert_allclose(np.linalg.norm(r.rod_vectors, axis=1), 1.0, atol=1e-12)
    assert not r.states.flags.writeable
    s = r.summary()
    for key in ("steps", "wall_s", "energy_initial", "energy_final", "max_unit_error",
                "slack_events"):
        assert key in s
    assert s["steps"] == 100 and s["saved"] == T and s["integrator"] == "RK4(dt=0.001)"
    assert s["energy_initial"] == r.energy[0, 3]
    json.dumps(s, allow_nan=False)
    d = json.loads(r.to_json())
    assert d["null_reasons"] == {} and len(d["times"]) == T


def test_save_and_load(tmp_path):
    r = _small_run()
    path = r.save(tmp_path / "run.npz")
    back = load_simulation(path)
    for name in ("times", "states", "nodes", "rod_points", "rod_vectors", "tensions",
                 "slack", "energy", "unit_error"):
        np.testing.assert_array_equal(getattr(back, name), getattr(r, name))
        assert getattr(back, name).dtype == getattr(r, name).dtype
    for name in ("steps", "rhs_calls", "wall_s", "integrator", "slack_events", "projected",
                 "max_drift_corrected", "notes"):
        assert getattr(back, name) == getattr(r, name)
    assert back.summary() == r.summary()
    # atomic: no temporary file left next to it
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run.npz"]


def test_load_bad_files(tmp_path):
    with pytest.raises(FileNotFoundError):
        load_simulation(tmp_path / "none.npz")
    bad = tmp_path / "bad.npz"
    bad.write_text("not a zip file")
    with pytest.raises(FileFormatError, match=r"not a \.npz file"):
        load_simulation(bad)
    other = tmp_path / "other.npz"
    np.savez(other, a=np.zeros(3))
    with pytest.raises(FileFormatError, match="not a tenseg simulation"):
        load_simulation(other)
    r = _small_run()
    path = r.save(tmp_path / "run.npz")
    with np.load(path) as f:
        data = {k: f[k] for k in f.files}
    data.pop("energy")
    np.savez(tmp_path / "short.npz", **data)
    with pytest.raises(FileFormatError, match="lacks energy"):
        load_simulation(tmp_path / "short.npz")
    data["energy"] = np.zeros((3, 4))
    np.savez(tmp_path / "shape.npz", **data)
    with pytest.raises(FileFormatError, match="energy has shape"):
        load_simulation(tmp_path / "shape.npz")


def test_plots(tmp_path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    r = _small_run()
    ax = r.plot()
    assert [ln.get_label() for ln in ax.get_lines()] == ["kinetic T", "strings V_s", "total E"]
    assert ax.get_xlabel() == "time t (s)"
    ax = r.plot(kind="tensions")
    assert len(ax.get_lines()) == 9 + 1  # nine strings and the zero line
    ax = r.plot(kind="nodes", axes=(0, 2))
    assert ax.get_xlabel() == "x (m)" and ax.get_ylabel() == "z (m)"
    assert len(ax.get_lines()) == 6 + 2  # six paths, start and end markers
    ax = r.plot("unit_error")
    assert ax.get_yscale() == "log"
    ax.figure.savefig(tmp_path / "u.png")
    assert (tmp_path / "u.png").stat().st_size > 0
    with pytest.raises(StructureError, match="kind"):
        r.plot(kind="phase")
    with pytest.raises(StructureError, match="axes"):
        r.plot(kind="nodes", axes=(0, 3))
    with pytest.raises(StructureError, match="strings"):
        r.plot(kind="tensions", strings=[20])
    plt.close("all")


# ------------------------------------------------------------------ tenseg's rod model
def _prism_structure():
    from tenseg.topologies import regular_prism as prism

    s = prism(3, lambda_=10.0).with_stiffness(bars=1e6, strings=200.0)
    return s.with_mass(np.r_[np.ones(3), np.zeros(s.n_strings)])


def _rod_prism(**options):
    from tenseg.dynamics.model import rod_model

    return rod_model(_prism_structure(), **options)


def test_rod_model_energy_conserved():
    # Undamped, no slack: the energy is a constant of (5.37).  RK4 is not symplectic and
    # its energy error is O(dt^4): measured 3.6e-8 relative over 10 s at dt = 1 ms (4 cm
    # motions of the 2 m prism), 1e-6 is the bound; the error shrinks >= 16x per halving.
    model = _rod_prism()
    x0 = model.perturbed_state(1e-2, seed=1)
    drifts = []
    for dt in (2e-3, 1e-3):
        r = simulate(model, 10.0, x0, integrator=RK4(dt), save_every=100)
        assert r.slack_events == 0 and not r.slack.any()
        drifts.append(r.energy_drift())
    assert drifts[1] < 1e-6
    assert drifts[0] / drifts[1] > 12.0, drifts  # measured 31: at least 4th order
    # DOP853 at rtol 1e-12: the energy holds to 1e-10 (measured 5e-12)
    r = simulate(model, 2.0, x0, integrator=Adaptive(rtol=1e-12, atol=1e-13))
    assert r.energy_drift() < 1e-10
    # constrained formulation, sigma = 0 at every rod (f != 0 in (5.50)): conserved as well
    model = _rod_prism(formulation="constrained", reference="start")
    x0 = model.perturbed_state(1e-2, seed=1)
    r = simulate(model, 2.0, x0, integrator=RK4(1e-3), save_every=100)
    assert r.energy_drift() < 1e-6


@pytest.mark.slow
def test_unit_length_kept_over_1e5_steps_without_projection():
    # ||b_j|| = 1 is kept only through (5.25): RK4 lets it drift by its local error, which
    # goes as dt^6 here (measured: 4.3e-9 at dt = 2 ms, 7.1e-11 at 1 ms over 1e4 steps).
    # At dt = 0.5 ms, 1e5 steps (50 s of 4 cm motions) stay within 1e-9 without projection.
    # (About 13 s on two cores: the length of the run is the point of the test.)
    model = _rod_prism()
    x0 = model.perturbed_state(1e-2, seed=1)
    r = simulate(model, 50.0, x0, integrator=RK4(5e-4), save_every=10_000)
    assert r.steps == 100_000 and not r.projected
    assert r.unit_error.max() < 1e-9
    np.testing.assert_allclose(np.linalg.norm(r.rod_vectors, axis=1), 1.0, atol=1e-9)
    assert np.abs(r.nodes - r.nodes[0]).max() > 1e-2  # it moved


def test_rk4_fourth_order_on_rod_model():
    # the rate test on (5.37) itself: node errors against DOP853 (rtol 1e-13) at t = 1 s
    # (seed 1: no string slackens, the motion is smooth; with slack the order drops)
    model = _rod_prism()
    x0 = model.perturbed_state(1e-2, seed=1)
    ref = simulate(model, 1.0, x0, integrator=Adaptive(rtol=1e-13, atol=1e-14))
    assert ref.slack_events == 0
    errs = [np.abs(simulate(model, 1.0, x0, integrator=RK4(dt), save_every=10 ** 6).nodes[-1]
                   - ref.nodes[-1]).max() for dt in (4e-3, 2e-3, 1e-3)]
    order = np.log2(np.array(errs[:-1]) / np.array(errs[1:]))
    assert np.all((order > 3.8) & (order < 4.3)), (errs, order)


def test_rod_model_blow_up_and_projection():
    model = _rod_prism()
    x0 = model.perturbed_state(1e-2, seed=0)
    with pytest.raises(SolverError, match=r"dt = 0\.2 is too large"):
        simulate(model, 20.0, x0, integrator=RK4(0.2))
    # a large but stable dt drifts; projection removes the drift after every step
    free = simulate(model, 2.0, x0, integrator=RK4(0.01), max_unit_error=1.0)
    proj = simulate(model, 2.0, x0, integrator=RK4(0.01), project=True)
    assert free.unit_error.max() > 1e-9
    assert proj.unit_error.max() < 1e-14 and proj.max_drift_corrected > 0
    assert proj.summary()["projected"] is True


def test_rod_model_histories_save_and_plot(tmp_path):
    model = _rod_prism(gravity=[0.0, 0.0, -9.81], damping=0.2)
    x0 = model.perturbed_state(1e-2, seed=4)
    r = simulate(model, 0.2, x0, integrator=RK4(1e-3), save_every=20)
    x = r.states[-1]
    np.testing.assert_array_equal(r.nodes[-1], model.nodes(x))
    R, B = model.rod_coordinates(x)
    np.testing.assert_array_equal(r.rod_points[-1], R)
    np.testing.assert_array_equal(r.rod_vectors[-1], B)
    np.testing.assert_array_equal(r.tensions[-1], model.string_tensions(x))
    np.testing.assert_array_equal(r.energy[-1], tuple(model.energy(x)))
    assert r.energy[-1, 2] != 0.0  # gravity
    assert any("gravity" in n for n in r.notes)
    back = load_simulation(r.save(tmp_path / "prism.npz"))
    np.testing.assert_array_equal(back.states, r.states)
    assert back.notes == r.notes
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ax = back.plot("energy")
    assert "gravity V_g" in [ln.get_label() for ln in ax.get_lines()]
    plt.close("all")


def test_damping_dissipates():
    # a taut string's damper c ldot only takes energy out: E(t) never rises (to rounding)
    model = _rod_prism(damping=2.0)
    x0 = model.perturbed_state(1e-2, seed=1)
    r = simulate(model, 2.0, x0, integrator=RK4(1e-3), save_every=10)
    E = r.energy[:, 3]
    assert np.all(np.diff(E) < 1e-9 * E[0])
    assert E[-1] < 0.9 * E[0] + 0.1 * r.energy[:, 1].min()


def test_topologies_simulate_with_defaults():
    # the generators of Chapter 5 and 6 with the documented defaults (steel rods and wires)
    from tenseg.dynamics.model import rod_model
    from tenseg.topologies import class1_prism, pinned_rod, planar_cross, six_bar_ball

    for s in (class1_prism(), six_bar_ball(), pinned_rod(), planar_cross()):
        model = rod_model(s)
        r = simulate(model, 0.01, model.perturbed_state(1e-3), integrator=RK4(1e-5),
                     save_every=100)
        assert np.all(np.isfinite(r.states)) and r.steps == 1000
        assert r.unit_error.max() < 1e-9


def test_zero_strings_of_example_5_4():
    # Example 5.4 (book line 3596): at 30 deg the three diagonals of the class-1 prism carry
    # no force (ERRATA 23), so they sit at their rest length and switch between slack and
    # taut as the prism moves: counted at every step, never NaN.
    from tenseg.dynamics.model import rod_model
    from tenseg.topologies import class1_prism

    s = class1_prism(lambda_=10.0).with_stiffness(bars=1e6, strings=300.0)
    s = s.with_mass(np.r_[np.ones(3), np.zeros(12)])
    model = rod_model(s)
    # small motions (1e-3): the prestressed strings stay taut, only the zero strings switch
    r = simulate(model, 1.0, model.perturbed_state(1e-3, seed=3), integrator=RK4(1e-3))
    zero = np.arange(9, 12)
    assert r.slack[:, zero].any() and not r.slack[:, :9].any()
    assert r.slack_events > 0
    assert np.all(np.isfinite(r.energy))


# ------------------------------------------------------------------ property tests
@settings(max_examples=8, deadline=None)
@given(seed=st.integers(0, 2 ** 31 - 1), eps=st.floats(1e-4, 2e-2),
       structure=st.sampled_from(["prism", "ball", "example-5.8"]),
       formulation=st.sampled_from(["auto", "constrained"]))
def test_property_energy_and_unit_length_kept(seed, eps, structure, formulation):
    # Undamped motion from any small perturbation conserves the energy and ||b_j|| = 1,
    # slack or not (the string energy 1/2 kappa (l - l0)_+^2 is C^1, so a switch keeps it).
    # DOP853 at rtol 1e-11 over 0.3 s, measured: energy to 1e-13 without slack, up to 7e-9
    # with slack switches (the force has a kink there, which the error control steps
    # across at reduced order), ||b|| to 2e-14; the bounds 1e-7 and 1e-10 leave room.
    from tenseg.dynamics.model import rod_model
    from tenseg.topologies import class1_prism, six_bar_ball

    if structure == "prism":
        s = _prism_structure()
    elif structure == "ball":
        s = six_bar_ball(gamma=10.0).with_stiffness(bars=1e6, strings=300.0)
        s = s.with_mass(np.r_[np.ones(6), np.zeros(24)])
    else:
        s = class1_prism(lambda_=10.0).with_stiffness(bars=1e6, strings=300.0)
        s = s.with_mass(np.r_[np.ones(3), np.zeros(12)])
        s = s.with_supports([(0, "xyz"), (2, "z"), (4, "xz")])
    model = rod_model(s, formulation=formulation)
    r = simulate(model, 0.3, model.perturbed_state(eps, seed=seed),
                 integrator=Adaptive(rtol=1e-11, atol=1e-13))
    assert np.all(np.isfinite(r.states))
    assert r.energy_drift() < 1e-7
    assert r.unit_error.max() < 1e-10


def test_slack_events_from_the_first_stage_equal_a_separate_count():
    # RK4 reads the slack flags of a step's start state from the first stage of its run's
    # evaluation (model.evaluation().last_slack) instead of evaluating the strings again:
    # the same count, the same motion
    from tenseg.dynamics import RK4, rod_model, simulate
    from tenseg.topologies import class1_prism

    m = rod_model(class1_prism())
    x0 = m.perturbed_state(5e-3, seed=3)
    fast = simulate(m, 0.05, x0, integrator=RK4(1e-4), save_every=50)

    class WithoutLastSlack:
        def __init__(self, model):
            self.model = model

        def __getattr__(self, name):
            if name == "evaluation":
                raise AttributeError(name)
            return getattr(self.model, name)

    slow = simulate(WithoutLastSlack(m), 0.05, x0, integrator=RK4(1e-4), save_every=50)
    assert fast.slack_events == slow.slack_events > 0
    np.testing.assert_array_equal(fast.states, slow.states)
