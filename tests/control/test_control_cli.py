"""``tenseg control``: the book's examples, files, the summary, and one clear line per bad input."""

from __future__ import annotations

import json

import numpy as np
import pytest
from click.testing import CliRunner

from control.control_cases import one_string_rod
from tenseg.cli import main
from tenseg.control import load_control
from tenseg.io import save
from tenseg.topologies import class1_prism

KEYS = ("V_initial", "V_final", "t_final", "feasible", "min_margin", "final_error", "max_u",
        "steps")


def _run(*args: str):
    return CliRunner().invoke(main, ["control", *args])


def _one_line_error(res, pattern: str) -> None:
    assert res.exit_code == 2, res.output
    lines = res.output.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: "), res.output
    import re

    assert re.search(pattern, lines[0]), lines[0]


def test_example_6_1_json_summary():
    res = _run("ex6.1", "--t", "2", "--json")
    assert res.exit_code == 0, res.output
    data = json.loads(res.output)
    for key in KEYS:
        assert key in data
    assert data["feasible"] is True and data["t_final"] == 2.0 and data["steps"] == 2000
    assert data["V_ratio"] == pytest.approx(np.exp(-0.3), rel=1e-9)
    assert data["label"] == "Example 6.1"


@pytest.mark.parametrize("norm", ["1", "inf"])
def test_example_6_1_norms_and_text_summary(norm):
    res = _run("ex6.1", "--norm", norm, "--t", "1", "--dt", "1e-2")
    assert res.exit_code == 0, res.output
    for text in ("tenseg control: Example 6.1", f"least {norm}-norm inputs", "V ratio",
                 "final error", "largest input", "feasible            yes", "smallest margin"):
        assert text in res.output


def test_example_6_2_nine_strings_adaptive_to_a_file(tmp_path):
    out = tmp_path / "run.npz"
    res = _run("ex6.2", "--strings", "9", "--t", "0.5", "--adaptive", "--json", "-o", str(out))
    assert res.exit_code == 0, res.output
    data = json.loads(res.output.splitlines()[0])
    run = load_control(out)
    assert run.inputs.shape[1] == 9 and data["steps"] == run.steps
    assert data["integrator"].startswith("DOP853")


def test_files_start_and_target(tmp_path):
    s = class1_prism().with_supports([(0, "xyz"), (2, "z"), (4, "xz")])
    save(s.with_mass(np.r_[np.ones(3), np.zeros(12)]), tmp_path / "start.json")
    save(class1_prism(h=0.7).with_supports([(0, "xyz"), (2, "z"), (4, "xz")]),
         tmp_path / "goal.json")
    res = _run(str(tmp_path / "start.json"), "--to", str(tmp_path / "goal.json"),
               "--t", "0.5", "--delta", "2", "--weights", "1,1,1.5", "--json")
    assert res.exit_code == 0, res.output
    assert json.loads(res.output)["delta"] == 2.0
    # a target of another topology
    save(class1_prism(h=0.7).replace(strings=class1_prism().strings[:9], force_density=None)
         .with_supports([(0, "xyz"), (2, "z"), (4, "xz")]), tmp_path / "nine.json")
    _one_line_error(_run(str(tmp_path / "start.json"), "--to", str(tmp_path / "nine.json")),
                    "different topology: 9 strings, the controlled structure 12")
    # a target that is no equilibrium for any u >= 0
    twisted = class1_prism(h=0.7, alpha=np.radians(50)).replace(
        strings=class1_prism().strings[:9], force_density=None)
    save(twisted.with_supports([(0, "xyz"), (2, "z"), (4, "xz")]), tmp_path / "twisted.json")
    save(s.replace(strings=s.strings[:9], force_density=None), tmp_path / "start9.json")
    _one_line_error(_run(str(tmp_path / "start9.json"), "--to", str(tmp_path / "twisted.json")),
                    r"no equilibrium for any string force densities u >= 0, u != 0: .* "
                    r"residual of at least")


def test_infeasible_step_is_reported_with_t_and_the_margin(tmp_path):
    s, target = one_string_rod()
    save(s, tmp_path / "rod.json")
    save(s.with_nodes(target), tmp_path / "rod_goal.json")
    _one_line_error(_run(str(tmp_path / "rod.json"), "--to", str(tmp_path / "rod_goal.json")),
                    r"at t = 0 s: the margin gamma = .* -\d\.\d+ <= 0")
    res = _run(str(tmp_path / "rod.json"), "--to", str(tmp_path / "rod_goal.json"), "--t",
               "0.2", "--on-infeasible", "hold", "--json")
    assert res.exit_code == 0 and json.loads(res.output)["feasible"] is False


#: argv after "tenseg control", then the pattern of the one error line
BAD = """
ex6.1 --norm 3                  norm = '3' is not one of 1, 2, inf
ex6.1 --delta 0                 delta = 0 must be > 0
ex6.1 --delta -0.5              delta = -0.5 must be > 0
ex6.1 --weights 1,2,1           Q_b .* not positive definite
ex6.1 --weights 1,1             --weights '1,1': give X_b,Y_b,Z_b
ex6.1 --u-min -1                u_min must be
ex6.1 --on-infeasible wait      on_infeasible
ex6.1 --t 0                     --t must be positive
ex6.1 --strings 9               --strings is for ex6.2
ex6.2 --strings 10              strings = 10: Example 6.2 has the 12 strings
ex6.2 --to x.json               --to: ex6.2 has its own target
ex6.2 --u-min 0.2               no equilibrium for any string force densities u >= u_min
prism                           --to FILE is needed
ex6.1 --delta abc               --delta
"""


@pytest.mark.parametrize("line", BAD.strip().splitlines())
def test_bad_input_is_one_line_exit_2(line):
    args, pattern = line[:32].split(), line[32:]
    _one_line_error(_run(*args), pattern)


def test_a_coarse_integration_is_noted():
    # RK4 at dt = 0.05 s cannot follow Example 6.2's closed loop: the summary says so
    res = _run("ex6.2", "--t", "2", "--dt", "0.05")
    assert res.exit_code == 0, res.output
    assert "Note: V left V(0) e^(-delta t) by" in res.output and "--adaptive" in res.output
