"""``tenseg simulate`` (issue 9, item 7): options, summary, JSON, output file, errors; the guide.

The command is run through ``tenseg.cli.main`` when it is registered there,
and through :data:`tenseg.cli.simulate.simulate_command` otherwise (the same
command object).  Runs are short (100-500 RK4 steps of the 3-bar prism) so
the file stays fast.
"""

from __future__ import annotations

import io
import json
import math
import re
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from tenseg.cli.simulate import SimulationRun, _Progress, run_simulate, simulate_command

ROOT = Path(__file__).resolve().parents[1]


def _command():
    from tenseg.cli import main

    if "simulate" in main.commands:
        return main, ["simulate"]
    return simulate_command, []


def invoke(*args: str):
    cmd, head = _command()
    return CliRunner().invoke(cmd, [*head, *args])


def invoke_json(*args: str) -> dict:
    res = invoke(*args, "--json")
    assert res.exit_code == 0, res.output
    return json.loads(res.stdout)


def one_line_error(res) -> str:
    assert res.exit_code == 2, res.output
    lines = [ln for ln in res.output.strip().splitlines() if ln.strip()]
    assert len(lines) == 1, res.output
    assert lines[0].startswith("error: ")
    assert "Traceback" not in res.output
    return lines[0]


# --------------------------------------------------------------------------- summary
def test_text_summary_of_a_short_run():
    res = invoke("prism", "--t", "0.01", "--perturb", "1e-5")
    assert res.exit_code == 0, res.output
    out = res.stdout
    assert out.startswith("tenseg simulate: prism")
    assert "3-D, 6 nodes, 3 rods, 9 strings" in out
    assert "free rods, Theorem 5.1 (5.37)" in out
    assert "RK4(dt=0.0001)" in out
    assert re.search(r"steps\s+100 \(", out)
    for key in ("kinetic", "string potential", "gravity", "total", "max | ||b|| - 1 |",
                "slack events", "Defaults and notes"):
        assert key in out, key
    # the defaults the model applied are printed (steel members of stated radii)
    assert "steel" in out and "radius" in out
    assert "nan" not in out.lower().split()


def test_json_summary_has_the_issue_keys_and_is_strict():
    # The prism's prestress is small (force densities of 1 N/m against steel strings of
    # 1e5 N/m): a displacement of 1e-7 keeps every string taut.
    data = invoke_json("prism", "--t", "0.01", "--dt", "1e-4", "--perturb", "1e-7")
    for key in ("steps", "wall_s", "energy_initial", "energy_final", "max_unit_error",
                "slack_events"):
        assert key in data, key
    assert data["steps"] == 100
    assert data["saved"] <= 101
    # energy = kinetic + string potential + gravity (issue 9, item 7)
    for when in ("initial", "final"):
        parts = data[f"energy_parts_{when}"]
        np.testing.assert_allclose(parts["kinetic"] + parts["strings"] + parts["gravity"],
                                   data[f"energy_{when}"], rtol=1e-12)
    assert data["energy_parts_initial"]["kinetic"] == 0.0       # released at rest
    # undamped and without slack: energy conserved to RK4's error over 100 steps (measured
    # 3e-14 J of 1.1e-5 J; the largest drift 2.7e-9 of the energy in motion)
    assert data["slack_events"] == 0
    assert abs(data["energy_change"]) <= 1e-8 * data["energy_initial"]
    assert data["energy_drift"] < 1e-7
    assert data["max_unit_error"] < 1e-9
    assert data["null_reasons"] == {}
    json.loads(json.dumps(data, allow_nan=False))


def test_perturbation_is_reproducible_with_the_seed():
    a = invoke_json("prism", "--t", "0.001", "--perturb", "1e-4", "--seed", "3")
    b = invoke_json("prism", "--t", "0.001", "--perturb", "1e-4", "--seed", "3")
    c = invoke_json("prism", "--t", "0.001", "--perturb", "1e-4", "--seed", "4")
    assert a["energy_initial"] == b["energy_initial"]
    assert a["energy_initial"] != c["energy_initial"]
    rest = invoke_json("prism", "--t", "0.001")
    assert a["energy_initial"] > rest["energy_initial"]   # the displacement stretches strings


def test_gravity_damping_adaptive_and_save_every():
    g = invoke_json("prism", "--t", "0.01", "--gravity")
    np.testing.assert_allclose(g["gravity"], [0.0, 0.0, -9.80665])
    # falling freely: the kinetic energy gained is the gravity energy lost
    assert g["energy_parts_final"]["kinetic"] > 0
    assert g["energy_parts_final"]["gravity"] < g["energy_parts_initial"]["gravity"]
    assert abs(g["energy_change"]) < 1e-6 * g["energy_parts_final"]["kinetic"]
    d = invoke_json("prism", "--t", "0.01", "--perturb", "1e-4", "--damping", "50")
    assert d["damping"] == 50.0
    assert d["energy_final"] < d["energy_initial"]         # dissipation
    a = invoke_json("prism", "--t", "0.005", "--adaptive", "--perturb", "1e-5")
    assert a["integrator"].startswith("DOP853") and a["dt"] is None
    s = invoke_json("prism", "--t", "0.01", "--save-every", "10")
    assert s["saved"] == 11


def test_generator_parameters_pass_through():
    data = invoke_json("ball", "--length", "2", "--t", "0.001")
    assert data["label"] == "ball --length 2.0"
    assert data["rods"] == 6 and data["strings"] == 24


def test_output_file_loads_back(tmp_path):
    from tenseg.dynamics.result import load_simulation

    out = tmp_path / "run.npz"
    res = invoke("prism", "--t", "0.01", "--perturb", "1e-5", "-o", str(out))
    assert res.exit_code == 0, res.output
    assert out.is_file()
    assert f"to {out}" in res.stderr
    run = load_simulation(out)
    assert run.steps == 100
    assert run.nodes.shape[1:] == (3, 6)


def test_run_simulate_returns_what_it_printed():
    printed: list[str] = []
    run = run_simulate("prism", t=0.005, perturb=1e-5, echo=lambda s, **kw: printed.append(s))
    assert isinstance(run, SimulationRun)
    assert printed == [run.to_text()]
    assert run.steps == 50 and run.formulation == "free"
    assert math.isclose(run.simulated_per_wall_s * run.wall_s, 0.005)


# --------------------------------------------------------------------------- errors
@pytest.mark.parametrize(("args", "words"), [
    (["prism", "--dt", "0"], ["--dt", "positive", "0.0"]),
    (["prism", "--dt", "-1e-4"], ["--dt", "positive"]),
    (["prism", "--dt", "abc"], ["--dt", "number", "abc"]),
    (["prism", "--t", "0"], ["--t", "positive"]),
    (["prism", "--t", "inf"], ["--t"]),
    (["prism", "--damping", "-1"], ["--damping", "0 <="]),
    (["prism", "--perturb", "nan"], ["--perturb"]),
    (["prism", "--seed", "-2"], ["--seed", ">= 0"]),
    (["prism", "--save-every", "0"], ["--save-every", ">= 1"]),
    (["prism", "--frobnicate", "3"], ["unknown option", "--frobnicate", "--dt", "--p"]),
    (["prism", "--dt"], ["--dt", "argument"]),
    (["prism", "--t", "10", "--dt", "1e-9"], ["steps", "--dt"]),
    (["prism", "--t", "1e300"], ["1e+304 steps", "--dt"]),
    (["nowhere"], ["neither a file nor a built-in"]),
    (["tower", "--n", "2"], ["class 2", "class-1"]),
    (["prism", "--t", "1", "--dt", "0.1", "--perturb", "0.01"],
     ["dt = 0.1 is too large", "--adaptive"]),
    # a stable step that is still too coarse for a 5 % shake: not called "too large"
    (["class1-prism", "--t", "1", "--dt", "1e-4", "--perturb", "0.05"],
     ["within RK4's stability bound", "--adaptive"]),
])
def test_bad_input_is_one_line_and_exit_2(args, words):
    line = one_line_error(invoke(*args))
    for w in words:
        assert w in line, (w, line)


def test_a_structure_without_bars_is_refused(tmp_path):
    from tenseg import Structure
    from tenseg.io import save

    s = Structure(np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [0.0, 0.0, 0.0]]),
                  np.zeros((0, 2), dtype=int), np.array([[0, 1], [1, 2]]))
    path = tmp_path / "strings.json"
    save(s, path)
    line = one_line_error(invoke(str(path), "--t", "0.01"))
    assert "no bars" in line and "strings.json" in line


# --------------------------------------------------------------------------- progress
def test_progress_bar_only_when_asked_or_on_a_terminal():
    quiet = io.StringIO()
    bar = _Progress("prism", stream=quiet)           # not a terminal: nothing
    for f in (0.0, 0.5, 1.0):
        bar(f)
    bar.close()
    assert quiet.getvalue() == ""
    loud = io.StringIO()
    bar = _Progress("prism", force=True, stream=loud)
    for f in (0.0, 0.5, 1.0):
        bar(f)
    bar.close()
    text = loud.getvalue()
    assert "\rsimulating prism [" in text and "100%" in text and text.endswith("\n")

    class Terminal(io.StringIO):
        def isatty(self) -> bool:
            return True

    tty = Terminal()
    bar = _Progress("prism", stream=tty, delay=3600.0)   # a short run on a terminal: quiet
    bar(0.5)
    assert tty.getvalue() == ""
    bar(1.0)                                              # but the end is shown
    assert "100%" in tty.getvalue()


# --------------------------------------------------------------------------- the guide
GUIDE = ROOT / "docs" / "dynamics.md"


def test_guide_is_linked_and_shows_every_dynamics_figure():
    text = GUIDE.read_text()
    assert "(dynamics.md)" in (ROOT / "docs" / "index.md").read_text()
    figures = sorted(p.name for p in (ROOT / "docs" / "gallery" / "dynamics").glob("*.png"))
    shown = re.findall(r"\]\(gallery/dynamics/([^)]+\.png)\)", text)
    assert figures and sorted(shown) == figures


def test_guide_python_blocks_run(tmp_path, monkeypatch):
    text = GUIDE.read_text()
    blocks = re.findall(r"```python\n(.*?)```", text, re.S)
    assert blocks
    monkeypatch.chdir(tmp_path)
    namespace: dict = {}
    for block in blocks:              # one namespace: later blocks use earlier names
        exec(compile(block, "docs/dynamics.md", "exec"), namespace)


def test_guide_commands_run(tmp_path, monkeypatch):
    text = GUIDE.read_text()
    lines = re.findall(r"^\$ (tenseg simulate .*)$", text, re.M)   # the "$ " examples
    assert lines
    monkeypatch.chdir(tmp_path)
    for line in lines:
        cmd = line.split("#")[0].split()
        res = invoke(*cmd[2:])
        assert res.exit_code == 0, (line, res.output)
