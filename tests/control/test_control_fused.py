"""The fused pass of the closed loop (tenseg.control.fused) gives the book path's numbers.

The book path is V, beta, f term by term (LyapunovDesign.terms, (6.19)-(6.21), book
lines 4051-4083), Lemma 6.2 (book line 4106) and (6.10) (AffineDynamics.rhs); the fused
pass computes the same from one kinematics and one matrix per rod, on numpy and compiled
(numba, where installed).  Equal to 1e-12 (relative to the largest entry) on the models
of control_cases, oblique rollers, a planar cross (free and on a roller) and the book's
Examples 6.1 and 6.2 (9 and 12 strings), for the three norms, the floor u_min, the band
and the infeasible policies; the allocation against Lemma 6.2 written out entry by entry.
"""

from __future__ import annotations

import math
import sys

import numpy as np
import pytest

from control.control_cases import models, moving_state, one_string_rod, soft
from tenseg import Structure
from tenseg.control import (
    AffineDynamics,
    ClosedLoop,
    InfeasibleControlError,
    LyapunovController,
    LyapunovDesign,
    LyapunovWeights,
    example_6_1,
    example_6_2,
    minimal_inputs,
)
from tenseg.control.allocation import allocate
from tenseg.control.fused import FusedLaw, compiled_available
from tenseg.control.target import resolve_state
from tenseg.dynamics import RK4, rod_model, simulate
from tenseg.errors import MissingDependencyError
from tenseg.supports import Roller
from tenseg.topologies import class1_prism

RTOL = 1e-12
#: The implementations of the pass on this machine: numpy always, numba with the fast extra.
BACKENDS = ["numpy", *(["numba"] if compiled_available() else [])]


def _models():
    out = dict(models())
    oblique = soft(class1_prism()).with_supports(
        [(0, "xyz"), Roller.plane(2, [0.0, 1.0, 1.0]), Roller.line(4, [1.0, 1.0, 0.0])])
    out["oblique rollers"] = rod_model(oblique)
    cross = soft(Structure(np.array([[0.0, 1.0, 1.0, 0.0], [0.0, 0.0, 1.0, 1.0]]),
                           bars=[[0, 2], [1, 3]], strings=[[0, 1], [1, 2], [2, 3], [3, 0]]))
    out["planar, free"] = rod_model(cross, prestress="none")
    out["planar, on a roller"] = rod_model(cross.with_supports([(0, "y")]), prestress="none")
    out["Example 6.1"] = example_6_1().model
    out["Example 6.2, 12 strings"] = example_6_2(12).model
    out["Example 6.2, 9 strings"] = example_6_2(9).model
    return out


MODELS = _models()
WEIGHTS = {"book": None,
           "general": LyapunovWeights(X_b=[[2.0, 0.3, 0.0], [0.3, 1.0, 0.0], [0.0, 0.0, 1.5]],
                                      Y_b=0.7, Z_b=1.3, X_z=1.2, Y_z=[[0.5, 0.1, 0.0],
                                                                      [0.0, 0.4, 0.2],
                                                                      [0.1, 0.0, 0.6]],
                                      Z_z=2.0)}
#: The general weights in the plane.
PLANAR = LyapunovWeights(X_b=[[2.0, 0.3], [0.3, 1.0]], Y_b=0.7, Z_b=1.3, X_z=1.2,
                         Y_z=[[0.5, 0.1], [0.0, 0.4]], Z_z=2.0)


def _close(got, want, what):
    scale = max(float(np.max(np.abs(want), initial=0.0)), 1e-300)
    np.testing.assert_allclose(got, want, rtol=RTOL, atol=RTOL * scale, err_msg=what)


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("weights", list(WEIGHTS))
@pytest.mark.parametrize("name", list(MODELS))
def test_one_pass_gives_v_beta_f_of_theorem_6_1_and_6_10(name, weights, backend):
    model = MODELS[name]
    dyn = AffineDynamics(model)
    chosen = PLANAR if weights == "general" and dyn.dim == 2 else WEIGHTS[weights]
    design = LyapunovDesign(dyn, moving_state(model, 99)[:dyn.n_coordinates], chosen)
    fused = FusedLaw(design, backend=backend)
    assert fused.backend == backend
    rng = np.random.default_rng(5)
    for seed in range(3):
        x = moving_state(model, seed)
        book, got = design.terms(x), fused.terms(x)
        _close(got.V, book.V, "V (6.12)")
        _close(got.beta, book.beta, "beta (6.19)")
        _close(got.f, book.f, "f (6.20)")
        u = rng.uniform(0.0, 2.0, dyn.n_strings)
        _close(fused.rhs(x, got, u), dyn.rhs(x, u), "(6.10)")
        _close(fused.accelerations(got, u), dyn.accelerations(x, u), "(6.10)")


def _book_law(law, x):
    """The book path: LyapunovDesign.terms, alpha = beta + delta V, Lemma 6.2."""
    terms = law.design.terms(x)
    alpha = terms.beta + law.delta * terms.V
    return terms, alpha, minimal_inputs(terms.f, alpha, law.norm, law.u_min, band=law.band)


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize(("u_min", "band"), [(0.0, 0.0), (0.3, 0.0), ("per string", 0.0),
                                             (0.0, 1e-3), (0.2, 0.05)])
@pytest.mark.parametrize("norm", ["1", "2", "inf"])
@pytest.mark.parametrize("problem", ["6.1", "6.2-12", "6.2-9"])
def test_the_law_and_the_closed_loop_give_the_book_path_numbers(problem, norm, u_min, band,
                                                                 backend):
    p = {"6.1": example_6_1, "6.2-12": lambda: example_6_2(12),
         "6.2-9": lambda: example_6_2(9)}[problem]()
    dyn = AffineDynamics(p.model)
    floor = np.linspace(0.1, 0.5, dyn.n_strings) if u_min == "per string" else u_min
    law = LyapunovController(LyapunovDesign(dyn, p.target[:dyn.n_coordinates], p.weights),
                             delta=p.delta, norm=norm, u_min=floor, band=band,
                             on_infeasible="hold")
    law.fused = FusedLaw(law.design, backend=backend)
    loop = ClosedLoop(p.model, law)
    feasible = 0
    for seed in range(4):
        x = moving_state(p.model, seed, speed=0.05) if seed else p.x0
        terms, alpha, alloc = _book_law(law, x)
        step = law.step(0.0, x, record=False)
        _close(step.V, terms.V, "V")
        _close(step.alpha, alpha, "alpha")
        assert step.feasible == alloc.feasible
        _close(step.margin, alloc.margin, "margin (6.25)")
        if alloc.feasible:
            feasible += 1
            _close(step.u, alloc.u, "u (Lemma 6.2)")
            _close(loop.rhs(0.0, x), dyn.rhs(x, alloc.u), "the closed loop's (6.10)")
    assert feasible >= 1


@pytest.mark.parametrize("policy", ["raise", "hold", "passive"])
def test_infeasible_steps_are_handled_as_on_the_book_path(policy):
    s, target = one_string_rod()
    model = rod_model(s)
    dyn = AffineDynamics(model)
    x_d = resolve_state(model, target, "the target")
    u_d = np.array([0.7])
    law = LyapunovController(LyapunovDesign(dyn, x_d[:dyn.n_coordinates]), delta=1.0,
                             u_min=0.05, on_infeasible=policy, u_passive=u_d)
    x = model.initial_state()
    terms, alpha, alloc = _book_law(law, x)
    assert not alloc.feasible
    if policy == "raise":
        with pytest.raises(InfeasibleControlError) as err:
            law.step(0.25, x)
        assert err.value.t == 0.25
        _close(err.value.margin, alloc.margin, "the margin of the error")
        return
    step = law.step(0.25, x)
    assert not step.feasible and step.action == policy
    _close(step.margin, alloc.margin, "margin")
    _close(step.V, terms.V, "V")
    _close(step.alpha, alpha, "alpha")
    np.testing.assert_array_equal(step.u, u_d if policy == "passive" else [0.05])
    assert law.log.infeasible == 1 and law.log.times == [0.25]


class _BookLoop(ClosedLoop):
    """The closed loop on the book path: the terms, Lemma 6.2 and (6.10) term by term, and
    the slack flags from the law at every step (no evaluation of its own)."""

    evaluation = None

    def _u(self, x):
        alloc = _book_law(self.controller, x)[2]
        assert alloc.feasible
        return alloc.u

    def rhs(self, t, x):
        self._last_u = self._u(x)
        return self.dynamics.rhs(x, self._last_u)

    def slack(self, x):
        return self._u(x) <= 0.0


@pytest.mark.parametrize(("problem", "norm"), [("6.1", "1"), ("6.1", "2"), ("6.1", "inf"),
                                               ("6.2-12", "2"), ("6.2-9", "inf")])
def test_rk4_runs_of_the_closed_loop_follow_the_book_path(problem, norm):
    p = (example_6_1(norm) if problem == "6.1"
         else example_6_2(int(problem.rsplit("-", 1)[1]), norm))
    dyn = AffineDynamics(p.model)

    def loop(cls):
        law = LyapunovController(LyapunovDesign(dyn, p.target[:dyn.n_coordinates], p.weights),
                                 delta=p.delta, norm=norm)
        return cls(p.model, law)

    runs = [simulate(loop(cls), 0.1, p.x0, integrator=RK4(1e-3), save_every=25)
            for cls in (ClosedLoop, _BookLoop)]
    fast, book = runs
    _close(fast.states, book.states, "the states")
    assert fast.slack_events == book.slack_events


def test_without_numba_the_numpy_pass_runs_with_the_same_numbers(monkeypatch):
    p = example_6_2(12)
    dyn = AffineDynamics(p.model)
    design = LyapunovDesign(dyn, p.target[:dyn.n_coordinates], p.weights)
    x = moving_state(p.model, 3)
    before = FusedLaw(design)
    want = before.terms(x)
    monkeypatch.setitem(sys.modules, "numba", None)  # import numba fails
    monkeypatch.delitem(sys.modules, "tenseg.control.compiled", raising=False)
    assert not compiled_available()
    fused = FusedLaw(design)
    assert fused.backend == "numpy"
    got = fused.terms(x)
    for name in ("V", "beta", "f", "T", "k0", "St"):
        _close(getattr(got, name), getattr(want, name), name)
    u = np.linspace(0.0, 1.0, dyn.n_strings)
    _close(fused.rhs(x, got, u), before.rhs(x, want, u), "(6.10)")
    with pytest.raises(MissingDependencyError, match=r'backend=.numba. needs numba: pip '
                       r'install "tenseg\[fast\]"'):
        FusedLaw(design, backend="numba")
    law = LyapunovController(design, delta=p.delta)  # the law runs on numpy
    assert law.fused.backend == "numpy" and law.step(0.0, x, record=False).feasible


def _lemma_6_2(v, alpha, p, floor, band):
    """Lemma 6.2 and the floor written out entry by entry (book line 4106), for finite data."""
    rest = alpha - sum(float(a) * float(b) for a, b in zip(v, floor, strict=True))
    if rest == 0.0:
        return list(floor), math.inf, True
    c = [float(a) / rest for a in v]
    margin = max(c)
    if not margin > 0:
        return list(floor), margin, False
    if p == "2":
        cp = [max(ci, 0.0) for ci in c]
        w = [ci / sum(x * x for x in cp) for ci in cp]
    elif band > 0:
        theta = [min(max(1.0 - (margin - ci) / (band * margin), 0.0), 1.0) if p == "1"
                 else min(max(ci / (band * margin), 0.0), 1.0) for ci in c]
        w = [t / sum(a * b for a, b in zip(theta, c, strict=True)) for t in theta]
    elif p == "1":
        first = c.index(margin)
        w = [1.0 / margin if i == first else 0.0 for i in range(len(c))]
    else:
        total = sum(ci for ci in c if ci > 0)
        w = [1.0 / total if ci > 0 else 0.0 for ci in c]
    return [a + b for a, b in zip(floor, w, strict=True)], margin, True


@pytest.mark.parametrize("band", [0.0, 0.01, 0.3])
@pytest.mark.parametrize("p", ["1", "2", "inf"])
def test_allocation_is_lemma_6_2_entry_by_entry(p, band):
    rng = np.random.default_rng(17)
    for trial in range(150):
        n = int(rng.integers(1, 12))
        v = rng.standard_normal(n) * 10.0 ** rng.uniform(-6, 6)
        alpha = float(rng.standard_normal()) * 10.0 ** rng.uniform(-8, 4)
        floor = np.zeros(n) if trial % 3 else rng.uniform(0.0, 1.0, n)
        if trial % 5 == 0:
            v[rng.integers(n)] = 0.0
        got = allocate(v, alpha, p, floor, band)
        u, margin, feasible = _lemma_6_2(v, alpha, p, floor, band)
        assert got.feasible == feasible
        assert got.margin == pytest.approx(margin, rel=1e-14)
        np.testing.assert_allclose(got.u, u, rtol=1e-13, atol=1e-13 * max(map(abs, u)))


def test_allocation_at_the_edges_of_the_floats_is_never_nan():
    floor = np.zeros(2)
    for v, alpha, margin, feasible in (
            ([1.0, -1.0], 0.0, math.inf, True),         # alpha' = 0: the floor
            ([np.inf, 1.0], 1.0, -math.inf, False),     # no usable direction
            ([np.nan, 1.0], 1.0, -math.inf, False),
            ([1.0, 1.0], math.inf, -math.inf, False),
            ([1e300, 1.0], 1e-300, -math.inf, False),   # a ratio beyond the floats
            ([1e-320, 0.0], 1e300, 0.0, False)):        # 1 / margin beyond the floats
        for p in ("1", "2", "inf"):
            got = allocate(np.array(v), alpha, p, floor, 0.0)
            assert (got.margin, got.feasible) == (margin, feasible), (v, alpha, p)
            assert np.all(np.isfinite(got.u))
    # v^T u_min beyond the floats (numpy warns of it): every ratio v_i / alpha' is 0
    with np.errstate(over="ignore"):
        got = allocate(np.array([1e300, 1e300]), 1.0, "2", np.array([1e10, 1e10]), 0.0)
    assert got.margin == 0.0 and not got.feasible
    # a tiny margin whose weights stay finite is feasible
    got = allocate(np.array([1e-152, -1.0]), 1.0, "2", floor, 0.0)
    assert got.feasible and got.u[0] == pytest.approx(1e152)
