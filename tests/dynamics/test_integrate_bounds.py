"""Bounded integration (issue 18): step bounds, wall-clock guards, step underflow, --perturb range.

Every case is one line ``error: ...`` with exit 2 and no numerical warning on
the way; the bounds are made small through their overrides so that each test
is quick (no test asserts a wall-clock time).
"""

from __future__ import annotations

import math
import subprocess
import sys
import warnings

import numpy as np
import pytest
from click.testing import CliRunner

from tenseg.cli.simulate import simulate_command
from tenseg.dynamics.integrate import ADAPTIVE_MAX_STEPS, RK4, Adaptive, simulate
from tenseg.dynamics.model import rod_model
from tenseg.errors import SolverError, StructureError
from tenseg.member_model import DEFAULT_MEMBERS
from tenseg.topologies import class1_prism


@pytest.fixture(scope="module")
def prism():
    model = rod_model(DEFAULT_MEMBERS.apply(class1_prism()).structure)
    return model, model.perturbed_state(1e-4)


def invoke(*args: str):
    from tenseg.cli import main

    cmd, head = (main, ["simulate"]) if "simulate" in main.commands else (simulate_command, [])
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        res = CliRunner().invoke(cmd, [*head, *args])
    numeric = [w for w in caught if issubclass(w.category, RuntimeWarning)]
    assert not numeric, [str(w.message) for w in numeric]
    return res


def one_line_error(res) -> str:
    assert res.exit_code == 2, res.output
    lines = [ln for ln in res.output.strip().splitlines() if ln.strip()]
    assert len(lines) == 1, res.output
    assert lines[0].startswith("error: ")
    assert "Traceback" not in res.output and "RuntimeWarning" not in res.output
    return lines[0]


# --------------------------------------------------------------------------- the library
def test_adaptive_has_a_stated_default_bound_and_checks_its_overrides():
    assert Adaptive().max_steps == ADAPTIVE_MAX_STEPS == 1_000_000
    assert math.isinf(Adaptive().max_wall_s) and math.isinf(RK4(1e-4).max_wall_s)
    assert str(Adaptive(max_steps=5, max_wall_s=1.0)) == str(Adaptive())  # recorded name
    for bad in (dict(max_steps=0), dict(max_steps=1.5), dict(max_wall_s=0.0),
                dict(max_wall_s=math.nan), dict(max_wall_s="1")):
        with pytest.raises(StructureError, match=r"max_steps|max_wall_s"):
            Adaptive(**bad)
    with pytest.raises(StructureError, match="max_wall_s"):
        RK4(1e-4, max_wall_s=-1.0)


def test_adaptive_stops_at_max_steps(prism):
    model, x0 = prism
    with pytest.raises(SolverError, match=r"took max_steps = 30 steps \(--max-steps\)"):
        simulate(model, 1.0, x0, integrator=Adaptive(max_steps=30))
    run = simulate(model, 0.002, x0, integrator=Adaptive(max_steps=1000))  # within: a result
    assert run.steps < 1000


def test_adaptive_refuses_a_span_longer_than_max_steps_largest_steps(prism):
    model, x0 = prism
    with pytest.raises(StructureError, match=r"at least 1e\+09 steps, more than max_steps"):
        simulate(model, 1.0, x0, integrator=Adaptive(max_step=1e-9))


def test_adaptive_refuses_a_span_its_steps_cannot_cover(prism):
    model, x0 = prism
    with pytest.raises(SolverError, match=r"the span of 1e[+]300 s needs more than"):
        simulate(model, 1e300, x0, integrator=Adaptive())


def test_adaptive_projects_the_steps_it_still_needs(prism, monkeypatch):
    import tenseg.dynamics.integrators as integrators

    model, x0 = prism
    monkeypatch.setattr(integrators, "_PROJECT_EVERY", 10)
    # about 1200 steps for 0.1 s: more than max_steps = 100 at the first projection (step 10)
    with pytest.raises(SolverError, match=r"would need about .* steps, more than max_steps = 100"):
        simulate(model, 0.1, x0, integrator=Adaptive(max_steps=100))


@pytest.mark.parametrize(("integrator", "span"), [(Adaptive(max_wall_s=60.0), 1e5),
                                                  (RK4(1e-4, max_wall_s=60.0), 1e4)])
def test_a_run_whose_pace_projects_past_the_wall_guard_stops_at_once(prism, monkeypatch,
                                                                     integrator, span):
    import tenseg.dynamics.integrators as integrators

    model, x0 = prism
    monkeypatch.setattr(integrators, "_PROJECT_EVERY", 10)
    with pytest.raises(SolverError, match=r"\(step 10\): at its pace so far the run would take "
                                          r"about .* more than the wall-clock guard"):
        simulate(model, span, x0, integrator=integrator)


@pytest.mark.parametrize("integrator", [Adaptive(max_wall_s=1e-9), RK4(1e-4, max_wall_s=1e-9)])
def test_wall_clock_guard(prism, integrator):
    model, x0 = prism
    with pytest.raises(SolverError, match=r"wall-clock guard max_wall_s = 1e-09 s"):
        simulate(model, 1.0, x0, integrator=integrator)


def test_perturbed_state_refuses_an_overflowing_eps(prism):
    model, _ = prism
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(StructureError, match=r"eps = 1e\+308 is out of range"):
            model.perturbed_state(1e308)
        assert np.all(np.isfinite(model.perturbed_state(1e100)))


# --------------------------------------------------------------------------- the command
@pytest.mark.parametrize(("args", "words"), [
    (["--adaptive", "--dt", "1e-9", "--t", "1"],
     ["--adaptive --dt 1e-09", "1e+09 steps", "--max-steps 1,000,000"]),
    (["--adaptive", "--t", "1e300"], ["adaptive step", "1e+300 s needs more than", "--max-steps"]),
    (["--adaptive", "--t", "1", "--max-steps", "30"], ["max_steps = 30", "--max-steps"]),
    (["--t", "1", "--max-steps", "30"], ["1e+04 steps", "--max-steps 30"]),
    (["--t", "1", "--max-wall", "1e-9"], ["wall-clock guard", "--max-wall"]),
    (["--t", "1e4", "--max-wall", "100", "--core", "numpy"],
     ["step 1000", "would take about", "--max-wall"]),
    # the compiled loop projects after its first chunk of steps
    (["--t", "1e4", "--max-wall", "100", "--core", "compiled"],
     ["(step ", "would take about", "--max-wall"]),
    (["--adaptive", "--t", "1", "--max-wall", "1e-9"], ["wall-clock guard", "--max-wall"]),
    (["--max-steps", "0"], ["--max-steps", ">= 1"]),
    (["--max-wall", "-1"], ["--max-wall", "positive"]),
    (["--adaptive", "--t", "1", "--stiffness", "1e30"],
     ["adaptive step of DOP853 fell to", "too stiff for this span"]),
    (["--t", "0.005", "--perturb", "1e308"], ["--perturb 1e+308 is out of range", "--perturb <="]),
])
def test_bounded_runs_are_one_line_errors(args, words):
    line = one_line_error(invoke("prism", *args))
    for w in words:
        assert w in line, (w, line)
    assert "x0" not in line and "np." not in line and "model." not in line


def test_overflowing_perturb_prints_no_warning_in_a_real_terminal_run():
    code = "import sys; from tenseg.cli import main; sys.exit(main())"
    res = subprocess.run([sys.executable, "-c", code, "simulate", "prism", "--t", "0.005",
                          "--perturb", "1e308"], capture_output=True, text=True, timeout=60)
    assert res.returncode == 2, res.stderr
    assert res.stderr.strip().splitlines() == [res.stderr.strip()], res.stderr
    assert res.stderr.startswith("error: --perturb") and "Warning" not in res.stderr


def test_help_states_the_bounds():
    res = CliRunner().invoke(simulate_command, ["--help"], terminal_width=200)
    assert res.exit_code == 0
    text = " ".join(res.output.split())
    for w in ("--max-steps", "100,000,000 with RK4", "1,000,000 with --adaptive", "--max-wall",
              "[default 3600]", "underflows"):
        assert w in text, w
