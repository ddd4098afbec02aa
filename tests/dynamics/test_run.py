"""tenseg.dynamics.run: one simulation of a structure summed up (what ``tenseg simulate`` prints).

The command (tests/test_cli_simulate.py) checks its options and prints; the run itself,
its summary and its JSON are the library's, the same object either way.
"""

from __future__ import annotations

import json
import math

import numpy as np

from tenseg.dynamics import RK4, Adaptive
from tenseg.dynamics.run import SimulationRun, energy_parts, simulation_run, structure_size
from tenseg.topologies import class1_prism

#: Timings, which differ from run to run.
TIMINGS = ("wall_s", "steps_per_s", "simulated_per_wall_s", "simulated_s_per_wall_s")


def _untimed(data: dict) -> dict:
    return {k: v for k, v in data.items() if k not in TIMINGS}


def test_the_command_prints_the_librarys_run():
    import tenseg.cli.simulate as command
    from tenseg.member_model import DEFAULT_MEMBERS
    from tenseg.topologies import GENERATORS

    assert command.SimulationRun is SimulationRun
    printed: list[str] = []
    run = command.run_simulate("prism", t=0.002, echo=lambda s, **kw: printed.append(s),
                               as_json=True)
    done = DEFAULT_MEMBERS.apply(GENERATORS["prism"]())
    again = simulation_run(done.structure, 0.002, RK4(1e-4), label="prism", perturb=1e-4,
                           assumed=done.notes, save_every=1)
    assert _untimed(json.loads(printed[0])) == _untimed(again.to_dict())
    assert again.to_text().splitlines()[0] == "tenseg simulate: prism"
    assert type(run).__module__ == "tenseg.dynamics.run"  # plot.results finds it by name


def test_a_run_sums_up_the_integration():
    s = class1_prism()
    run = simulation_run(s, 0.001, RK4(1e-4), perturb=1e-4, seed=3)
    assert (run.steps, run.saved, run.dt, run.formulation) == (10, 11, 1e-4, "free")
    assert (run.rods, run.strings, run.nodes) == (s.n_bars, s.n_strings, s.n_nodes)
    assert run.energy_change == run.energy_final - run.energy_initial
    assert math.isclose(sum(run.energy_parts_initial.values()), run.energy_initial)
    assert run.size == structure_size(s) > 0 and 0 < run.max_motion < 1e-2 * run.size
    assert run.max_motion_node in {s.topology.node_label(i) for i in range(s.n_nodes)}
    assert run.gravity == (0.0, 0.0, 0.0) and 0 <= run.slack_final <= run.strings
    json.dumps(run.to_dict(), allow_nan=False)


def test_at_rest_nothing_moves_and_gravity_is_the_standard_one():
    run = simulation_run(class1_prism(), 0.001, RK4(1e-4), gravity=True)
    assert run.perturb == 0 and run.gravity == (0.0, 0.0, -9.80665)
    assert run.max_motion > 0  # gravity pulls the rods down
    still = simulation_run(class1_prism(), 0.001, RK4(1e-4))
    assert still.energy_parts_initial["kinetic"] == 0.0


def test_the_step_of_an_adaptive_run_is_its_largest_or_none():
    s = class1_prism()
    assert simulation_run(s, 0.001, Adaptive()).dt is None
    assert simulation_run(s, 0.001, Adaptive(max_step=2e-4)).dt == 2e-4


def test_energy_parts_never_say_minus_zero():
    parts = energy_parts(np.array([-0.0, 1.5, -0.0, 1.5]))
    assert parts == {"kinetic": 0.0, "strings": 1.5, "gravity": 0.0}
    assert all(math.copysign(1.0, v) > 0 for v in parts.values())


def test_output_writes_the_whole_run(tmp_path):
    from tenseg.dynamics import load_simulation

    path = tmp_path / "run.npz"
    run = simulation_run(class1_prism(), 0.001, RK4(1e-4), perturb=1e-4, output=str(path))
    assert run.output == str(path)
    assert load_simulation(path).steps == run.steps
