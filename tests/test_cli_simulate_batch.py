"""``tenseg simulate --core`` and batches from the command line (issue 21).

The compiled core (:class:`~tenseg.dynamics.CompiledRK4`) and the numpy reference give
one trajectory to rounding (tests/dynamics/test_compiled.py); here the command's choice
of core (``--core auto|compiled|numpy``, the rule of
:func:`tenseg.dynamics.fast.choose_core`), the one note of the numpy fallback where numba
is missing, the JSON keys, the batches (``--copies``, ``--prestress-levels``,
``--damping-levels``; copy k is the single run of seed ``--seed`` + k), their ``.npz``
and the refusals (one line, exit 2).  Runs are 100-1000 steps of the 3-bar prism.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from click.testing import CliRunner

from tenseg.cli import main
from tenseg.cli.simulate import run_simulate
from tenseg.dynamics import BatchResult, fast
from tenseg.dynamics.batch import BATCH_FORMAT
from tenseg.dynamics.fast import AUTO_NUMPY_S, FALLBACK_NOTE, choose_core, numpy_run_seconds


def invoke(*args: str):
    return CliRunner().invoke(main, ["simulate", *args])


def invoke_json(*args: str) -> dict:
    res = invoke(*args, "--json")
    assert res.exit_code == 0, res.output
    return json.loads(res.stdout, parse_constant=lambda c: pytest.fail(f"non-strict {c}"))


def one_line_error(res) -> str:
    assert res.exit_code == 2, res.output
    lines = [ln for ln in res.output.strip().splitlines() if ln.strip()]
    assert len(lines) == 1 and lines[0].startswith("error: "), res.output
    return lines[0]


@pytest.fixture
def no_numba(monkeypatch):
    """The compiled core unavailable, as where numba is not installed."""
    monkeypatch.setattr(fast, "compiled_available", lambda: False)


# --------------------------------------------------------------------------- --core
def test_the_auto_rule():
    """auto: compiled where the numpy run is estimated above AUTO_NUMPY_S, numpy for short
    and adaptive runs; an explicit core is kept."""
    assert choose_core("auto", 100, 12) == "numpy"
    long = int(2 * AUTO_NUMPY_S / numpy_run_seconds(1, 12))
    assert choose_core("auto", long, 12) == "compiled"
    assert choose_core("auto", None, 12) == "numpy"
    assert choose_core("numpy", 10**9, 12) == "numpy"
    assert choose_core("compiled", 1, 12) == "compiled"
    # the default run of the prism (1 s, 10^4 steps) is about 2 s of numpy work
    assert choose_core("auto", 10_000, 12) == "compiled"


@pytest.mark.parametrize(("args", "core", "integrator"), [
    (["--t", "0.01"], "numpy", "RK4(dt=0.0001)"),
    (["--t", "0.01", "--core", "compiled"], "compiled", "RK4(dt=0.0001, compiled)"),
    (["--t", "1"], "compiled", "RK4(dt=0.0001, compiled)"),  # 10^4 steps: auto
    (["--t", "0.01", "--core", "numpy", "--dt", "1e-3"], "numpy", "RK4(dt=0.001)"),
    (["--t", "0.01", "--adaptive"], "numpy", "DOP853"),
])
def test_the_summary_says_which_core_ran(args, core, integrator):
    data = invoke_json("prism", *args)
    assert data["core"] == core and data["integrator"].startswith(integrator)
    assert FALLBACK_NOTE not in data["notes"]
    text = invoke("prism", *args).stdout
    assert f"core                {core}" in text


def test_the_two_cores_give_one_trajectory():
    a = invoke_json("prism", "--t", "0.05", "--perturb", "1e-3", "--core", "numpy")
    b = invoke_json("prism", "--t", "0.05", "--perturb", "1e-3", "--core", "compiled")
    assert (a["core"], b["core"]) == ("numpy", "compiled")
    for key in ("energy_final", "max_motion", "tension_final_min", "tension_final_max"):
        assert b[key] == pytest.approx(a[key], rel=1e-11, abs=1e-14), key
    assert a["slack_events"] == b["slack_events"]


@pytest.mark.parametrize("core", ["compiled", "auto"])
def test_without_numba_the_numpy_path_runs_and_says_so_once(no_numba, monkeypatch, core):
    monkeypatch.setattr(fast, "AUTO_NUMPY_S", 0.01)  # auto picks the compiled core for 100 steps
    args = ["prism", "--t", "0.01", "--core", core]
    data = invoke_json(*args)
    assert data["core"] == "numpy" and data["notes"].count(FALLBACK_NOTE) == 1
    assert invoke(*args).stdout.count(FALLBACK_NOTE) == 1
    batch = invoke_json("prism", "--t", "0.01", "--copies", "2", "--core", core)
    assert batch["core"] == "numpy" and batch["threads"] == 0
    assert batch["notes"].count(FALLBACK_NOTE) == 1


def test_a_short_auto_run_without_numba_has_no_note(no_numba):
    data = invoke_json("prism", "--t", "0.01")
    assert data["core"] == "numpy" and FALLBACK_NOTE not in data["notes"]
    assert FALLBACK_NOTE not in invoke_json("prism", "--t", "0.01", "--copies", "2",
                                            "--core", "numpy")["notes"]


# --------------------------------------------------------------------------- batches
def test_copy_k_is_the_single_run_of_seed_plus_k():
    batch = invoke_json("prism", "--t", "0.02", "--perturb", "1e-3", "--seed", "5",
                        "--copies", "3")
    assert batch["copies"] == 3 and batch["label"] == "prism" and len(batch["table"]) == 3
    for row in batch["table"]:
        single = invoke_json("prism", "--t", "0.02", "--perturb", "1e-3", "--seed",
                             str(5 + row["copy"]))
        assert row["perturb_seed"] == 5 + row["copy"] and row["status"] == "ok"
        assert row["max_motion"] == pytest.approx(single["max_motion"], rel=1e-9)
        assert row["slack_events"] == single["slack_events"]


def test_levels_make_the_copies_and_the_table():
    data = invoke_json("prism", "--t", "0.01", "--prestress-levels", "0.5,1,2",
                       "--damping-levels", "0,3,30")
    assert data["copies"] == 3 and data["failed"] == 0
    expected = {"label", "core", "copies", "rods", "steps", "dt", "t_end", "saved", "wall_s",
                "steps_per_s", "rod_steps_per_s", "lanes", "threads", "integrator", "failed",
                "table", "notes"}
    assert expected <= set(data)
    assert [r["prestress"] for r in data["table"]] == [0.5, 1.0, 2.0]
    assert [r["damping"] for r in data["table"]] == [0.0, 3.0, 30.0]
    assert {"copy", "status", "slack_events", "energy_drift", "max_unit_error",
            "max_motion"} <= set(data["table"][0])
    one = invoke_json("prism", "--t", "0.01", "--copies", "2", "--prestress-levels", "2")
    assert one["copies"] == 2 and [r["prestress"] for r in one["table"]] == [2.0, 2.0]
    text = invoke("prism", "--t", "0.01", "--prestress-levels", "0.5,1").stdout
    assert text.startswith("tenseg simulate: prism\nbatch of 2 copies") and "prestress" in text


def test_the_batch_file_is_written_atomically(tmp_path):
    out = tmp_path / "batch.npz"
    res = invoke("prism", "--t", "0.01", "--copies", "3", "--save-every", "10", "-o", str(out))
    assert res.exit_code == 0, res.output
    assert "a batch of 3 copies, 11 states each" in res.stderr
    with np.load(out) as f:
        assert str(f["format"]) == BATCH_FORMAT and f["states"].shape == (3, 11, 36)
        assert f["parameter_perturb_seed"].tolist() == [0.0, 1.0, 2.0]
        assert str(f["core"]) in ("compiled", "numpy") and f["failure"].shape == (3,)
    assert [p.name for p in tmp_path.iterdir()] == ["batch.npz"]  # no temporary left
    bad = invoke("prism", "--t", "0.01", "--copies", "2", "-o", str(tmp_path))
    assert "error: " in bad.output and bad.exit_code == 2


def test_run_simulate_returns_the_batch():
    lines: list[str] = []
    got = run_simulate("prism", t="0.005", copies="2", echo=lambda s, **k: lines.append(s))
    assert isinstance(got, BatchResult) and got.copies == 2 and got.to_text() == lines[0]


# --------------------------------------------------------------------------- refusals
@pytest.mark.parametrize(("args", "words"), [
    (["--core", "fast"], ["--core 'fast'", "auto, compiled or numpy"]),
    (["--core", ""], ["--core ''", "auto, compiled or numpy"]),
    (["--core", "compiled", "--adaptive"], ["--core compiled", "drop --adaptive"]),
    (["--copies", "0"], ["--copies", ">= 1"]),
    (["--copies", "abc"], ["--copies", "abc"]),
    (["--copies", "2.5"], ["--copies"]),
    (["--copies", "2", "--adaptive"], ["a batch", "drop --adaptive"]),
    (["--prestress-levels", "1,,2"], ["--prestress-levels", "separated by commas"]),
    (["--prestress-levels", "1,-2"], ["--prestress-levels", "0 <="]),
    (["--prestress-levels", "nan"], ["--prestress-levels"]),
    (["--damping-levels", "x"], ["--damping-levels", "'x'"]),
    (["--copies", "3", "--prestress-levels", "1,2"],
     ["--prestress-levels gives 2 values for --copies 3", "one per copy"]),
    (["--prestress-levels", "1,2", "--damping-levels", "1,2,3"],
     ["--prestress-levels gives 2 values", "--damping-levels 3"]),
    (["--prestress-levels", "1e6"], ["prestress level 1e+06", "rest length <= 0"]),
    # (found by the fuzz harness: an overflow warning on the way to this error)
    (["--prestress-levels", "1e308"], ["prestress level 1e+308", "rest length <= 0"]),
    (["--copies", "100000", "--t", "1"], ["1e+09 copy-steps", "--max-steps", "fewer --copies"]),
    (["--copies", "10", "--t", "1", "--max-steps", "1000"],
     ["1e+05 copy-steps", "--max-steps 1,000"]),
    (["--copies", "1000", "--t", "10", "--save-every", "1"],
     ["a batch of 1,000 copies", "memory", "fewer --copies", "TENSEG_MAX_MEMORY"]),
    (["--t", "1000", "--save-every", "1"],
     ["saved states (--save-every 1)", "memory", "larger --save-every", "TENSEG_MAX_MEMORY"]),
])
def test_bad_values_are_one_line_naming_the_option(args, words):
    line = one_line_error(invoke("prism", *args))
    for w in words:
        assert w in line, (w, line)


@pytest.mark.slow
@pytest.mark.parametrize("target", ["planar-cross", "pinned-rod", "six-bar-ball"])
def test_batches_of_the_two_cores_agree(target):
    """Planar (its own kernels), constrained and 3-D batches: the compiled lanes and the
    numpy copies give one table."""
    args = [target, "--t", "0.02", "--perturb", "1e-4", "--prestress-levels", "0.5,1,2",
            "--gravity"]
    fast_rows = invoke_json(*args, "--core", "compiled")
    ref_rows = invoke_json(*args, "--core", "numpy")
    assert (fast_rows["core"], ref_rows["core"]) == ("compiled", "numpy")
    for a, b in zip(fast_rows["table"], ref_rows["table"], strict=True):
        assert a["status"] == b["status"] == "ok"
        assert a["max_motion"] == pytest.approx(b["max_motion"], rel=1e-9, abs=1e-15)
        assert a["slack_events"] == b["slack_events"]
