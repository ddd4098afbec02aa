"""``tenseg formfind`` and ``tenseg solve`` (issue 22, deliverable 5): every method and option,
the output file, the JSON, the defaults, and the bad input of the issue's acceptance.

Bad input (issue 22: "a force density set whose matrix has the wrong rank, a mechanism
under load, non-convergence, a slack-everything state, each give a clear message naming
the cause; never a NaN in a result"): one line ``error: ...`` and exit status 2 on the
command line, and the named :mod:`tenseg.errors` exception from the library.
"""

from __future__ import annotations

import json
import math
import re

import numpy as np
import pytest
from click.testing import CliRunner

import tenseg
from tenseg import Structure
from tenseg.cli import main
from tenseg.errors import ConvergenceError, ResourceLimitError, SolverError, StructureError
from tenseg.formfind import force_density_method
from tenseg.formfind.afdm import adaptive_force_density, target_length_fdm
from tenseg.formfind.relaxation import dynamic_relaxation
from tenseg.statics.nonlinear import nonlinear_statics
from tenseg.topologies import regular_prism

FORMFIND_KEYS = {"converged", "iterations", "residual", "self_stress_count", "verdict"}
SOLVE_KEYS = FORMFIND_KEYS | {"load_factor", "max_displacement", "slack_members",
                              "limit_point"}


def invoke(*args: str):
    return CliRunner().invoke(main, list(args))


def strict(text: str) -> dict:
    """One strict-JSON object (no NaN, no infinity) and nothing else."""
    def refuse(name):
        raise AssertionError(f"{name} in the JSON")

    assert len(text.strip().splitlines()) == 1, text
    data = json.loads(text, parse_constant=refuse)
    assert isinstance(data, dict)
    return data


def invoke_json(*args: str, keys=FORMFIND_KEYS) -> dict:
    res = invoke(*args, "--json")
    assert res.exit_code == 0, res.output
    data = strict(res.stdout)
    assert keys <= set(data), sorted(keys - set(data))
    return data


def one_line_error(res, *words: str) -> str:
    assert res.exit_code == 2, res.output
    lines = [ln for ln in res.output.strip().splitlines() if ln.strip()]
    assert len(lines) == 1, res.output
    assert lines[0].startswith("error: ") and "Traceback" not in res.output
    assert not res.stdout.strip()
    for w in words:
        assert w in lines[0], lines[0]
    return lines[0]


def supported_prism() -> Structure:
    s = regular_prism(3).with_stiffness(bars=1e4, strings=1e3)
    return s.with_supports([(i, "xyz") for i in range(3)])


def von_mises(P: float) -> Structure:
    """The shallow two-bar truss (limit load 2 EA ((h/L0)^(2/3) ... ) about 3.8 N here,
    tests/statics/test_nonlinear.py) under the apex load P (N, downwards)."""
    a, h, EA = 1.0, 0.1, 1e4
    L0 = math.hypot(a, h)
    W = np.zeros((2, 3))
    W[1, 1] = -P
    return Structure(np.array([[0, a, 2 * a], [0, h, 0.0]]), bars=[[0, 1], [1, 2]],
                     supports=[(0, "xy"), (2, "xy")], stiffness=[EA / L0] * 2,
                     rest_length=[L0, L0]).with_loads(W)


@pytest.fixture
def folder(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    return tmp_path


# --------------------------------------------------------------------------- formfind
@pytest.mark.parametrize("method", ["fdm", "afdm", "dr"])
@pytest.mark.parametrize("shape", ["reference", "canonical"])
def test_formfind_every_method_and_shape(method, shape):
    d = invoke_json("formfind", "prism", "--p", "5", "--method", method, "--shape", shape)
    assert d["converged"] is True and d["method"] == method
    assert d["residual"] <= 1e-10
    assert d["self_stress_count"] == 1 and d["verdict"] == "stable"
    assert d["deficiency"] == (4 if method != "dr" else -1)


def test_formfind_tol_and_max_iterations():
    d = invoke_json("formfind", "prism", "--method", "dr", "--tol", "1e-6")
    assert d["residual"] <= 1e-6 and "1e-06" in d["reason"]
    r = one_line_error(invoke("formfind", "prism", "--method", "dr", "--tol", "1e-14",
                              "--max-iterations", "3"), "did not converge", "3 time steps")
    assert not re.search(r"\bnan\b", r.lower())
    one_line_error(invoke("formfind", "prism", "--tol", "0"), "--tol")
    one_line_error(invoke("formfind", "prism", "--tol", "1.5"), "--tol")
    one_line_error(invoke("formfind", "prism", "--max-iterations", "0"), "--max-iterations")


def test_formfind_member_options_reach_dynamic_relaxation():
    soft = invoke_json("formfind", "prism", "--method", "dr", "--stiffness", "100")
    steel = invoke_json("formfind", "prism", "--method", "dr")
    assert soft["converged"] and steel["converged"]
    one_line_error(invoke("formfind", "prism", "--bar-radius", "-1"), "--bar-radius")


def test_formfind_writes_a_loadable_structure_atomically(folder):
    res = invoke("formfind", "sphere", "--struts", "30", "-o", "sphere.json")
    assert res.exit_code == 0, res.output
    assert "converged" in res.stdout and "wrote sphere.json" in res.stderr
    found = tenseg.load("sphere.json")
    assert found.n_bars == 30 and found.n_strings == 90
    q = found.force_density
    assert force_density_method(found, q).residual <= 1e-12
    # a failed run leaves the earlier file as it was, and no temporary file behind
    before = (folder / "sphere.json").read_bytes()
    one_line_error(invoke("formfind", "sphere", "--method", "dr", "--tol", "1e-15",
                          "--max-iterations", "2",
                          "-o", "sphere.json"), "did not converge")
    assert (folder / "sphere.json").read_bytes() == before
    assert sorted(p.name for p in folder.iterdir()) == ["sphere.json"]
    one_line_error(invoke("formfind", "prism", "-o", "shape.txt"), "extension")
    assert not (folder / "shape.txt").exists()


def test_formfind_defaults_use_the_file(folder):
    """A file's own force densities (fdm) and its names' groups (afdm) are the defaults."""
    s = regular_prism(6)
    tenseg.save(s, "p6.json")
    d = invoke_json("formfind", "p6.json")
    assert d["method"] == "fdm" and d["residual"] <= 1e-13 and d["notes"] == []
    a = invoke_json("formfind", "p6.json", "--method", "afdm")
    assert a["converged"] and a["deficiency"] == 4


def test_formfind_text_output():
    res = invoke("formfind", "prism", "--p", "4")
    assert res.exit_code == 0, res.output
    assert res.stdout.startswith("formfind prism --p 4 (fdm): converged after 1 iteration")
    assert "self-stress states 1; verdict stable" in res.stdout


def test_formfind_wrong_rank_is_one_line_and_a_structure_error(folder):
    s = regular_prism(4)
    q = s.force_density.copy()
    q[:4] *= 1.3  # the bars' force densities off the rank condition
    tenseg.save(s.with_force_density(q), "off.json")
    one_line_error(invoke("formfind", "off.json"), "rank deficiency 1, below d + 1 = 4",
                   "afdm")
    with pytest.raises(StructureError, match="rank deficiency 1"):
        force_density_method(s, q)
    # the adaptive method repairs exactly that
    assert invoke_json("formfind", "off.json", "--method", "afdm")["converged"]


def test_formfind_slack_everything_is_refused(folder):
    """Dynamic relaxation of rest lengths longer than every string: nothing pulls."""
    s = regular_prism(3).with_stiffness(bars=1e4, strings=1e3)
    l0 = s.lengths.copy()
    l0[3:] *= 1.2
    tenseg.save(s.replace(force_density=None, rest_length=l0), "loose.json")
    one_line_error(invoke("formfind", "loose.json", "--method", "dr"), "every string is slack")


def test_formfind_hostile_sizes_are_refused_before_the_work():
    one_line_error(invoke("formfind", "prism", "--p", "2000", "--method", "afdm"),
                   "at most 3,000 nodes")
    one_line_error(invoke("formfind", "prism", "--p", "1000", "--method", "dr",
                          "--max-iterations", "10000000"), "member-steps")
    with pytest.raises(ResourceLimitError, match="member-steps"):
        dynamic_relaxation(supported_prism(), max_iterations=10 ** 9)


def test_formfind_library_errors_are_named():
    s = regular_prism(3)
    with pytest.raises(StructureError, match="tol"):
        adaptive_force_density(s, tol=0.0)
    with pytest.raises(StructureError, match="tol"):
        dynamic_relaxation(supported_prism(), tol=float("nan"))
    with pytest.raises(StructureError, match="supports"):
        adaptive_force_density(supported_prism())
    with pytest.raises(StructureError, match="fixed nodes"):
        target_length_fdm(s, s.lengths)
    r = adaptive_force_density(s.replace(nodes=np.random.default_rng(2).standard_normal(
        s.nodes.shape)), max_iterations=2)
    assert not r.converged and "did not reach the tolerance" in r.reason
    assert "NaN" not in r.to_json() and np.all(np.isfinite(r.structure.nodes))


# --------------------------------------------------------------------------- solve
def test_solve_every_option(folder):
    base = ["solve", "prism", "--fix", "0", "--fix", "1", "--fix", "2"]
    d = invoke_json(*base, "--load", "3:0,0,-10", keys=SOLVE_KEYS)
    assert d["converged"] and d["load_factor"] == 1.0 and d["limit_point"] is False
    assert d["residual"] <= 1e-10 and d["max_displacement"] > 0
    assert d["slack_members"] == [] and d["verdict"] == "stable"
    arc = invoke_json(*base, "--load", "3:0,0,-10", "--method", "arc-length",
                      keys=SOLVE_KEYS)
    assert arc["max_displacement"] == pytest.approx(d["max_displacement"], rel=1e-8)
    steps = invoke_json(*base, "--load", "3:0,0,-10", "--steps", "3", keys=SOLVE_KEYS)
    # (Newton stops at the relative residual 1e-10 of the largest member force, some
    # 1e-7 N here, on a soft mode of 800 N/m: the states agree to about 1e-10 m)
    assert steps["max_displacement"] == pytest.approx(d["max_displacement"], rel=1e-6)
    rigid = invoke_json(*base, "--load", "3:0,0,-10", "--rigid-bars", keys=SOLVE_KEYS)
    assert 0 < rigid["max_displacement"] < d["max_displacement"]
    act = invoke_json(*base, "--rest-length", "9:0.98", keys=SOLVE_KEYS)
    assert act["converged"] and act["max_displacement"] > 0
    soft = invoke_json(*base, "--load", "3:0,0,-10", "--stiffness", "1e3", keys=SOLVE_KEYS)
    assert soft["max_displacement"] > d["max_displacement"]
    text = invoke(*base, "--load", "3:0,0,-10")
    assert text.exit_code == 0 and "reached the full load" in text.stdout


def test_solve_defaults_are_the_files_loads_and_rest_lengths(folder):
    s = supported_prism()
    W = np.zeros(s.nodes.shape)
    W[2, 3:] = -5.0
    l0 = s.resolved().rest_length.copy()
    l0[9] *= 0.99
    tenseg.save(s.replace(rest_length=l0, force_density=None).with_loads(W), "loaded.json")
    d = invoke_json("solve", "loaded.json", keys=SOLVE_KEYS)
    lib = nonlinear_statics(tenseg.load("loaded.json"))
    assert d["converged"] and d["max_displacement"] == pytest.approx(
        lib.final.max_displacement, rel=1e-10)
    assert d["max_displacement"] > 1e-4
    # --load adds to the stored load
    more = invoke_json("solve", "loaded.json", "--load", "3:0,0,-5", keys=SOLVE_KEYS)
    assert more["max_displacement"] > d["max_displacement"]


def test_solve_limit_point_arc_length_passes_and_load_control_refuses(folder):
    tenseg.save(von_mises(5.0), "arch.json")  # beyond the limit load, about 3.8 N
    arc = invoke_json("solve", "arch.json", "--method", "arc-length", keys=SOLVE_KEYS)
    assert arc["converged"] and arc["limit_point"] is True
    assert 0 < arc["limit_load_factor"] < 1
    one_line_error(invoke("solve", "arch.json"), "limit point", "--method arc-length")


def test_solve_mechanism_under_load(folder):
    s = supported_prism()
    tenseg.save(s.replace(force_density=None, rest_length=s.lengths.copy()), "bare.json")
    one_line_error(invoke("solve", "bare.json", "--load", "3:0.3,0,-1"), "mechanism")
    with pytest.raises(SolverError, match="mechanism"):
        nonlinear_statics(tenseg.load("bare.json"), loads=np.eye(3, 6, 3))


def test_solve_slack_everything(folder):
    s = supported_prism()
    l0 = s.resolved().rest_length.copy()
    l0[3:] = 1.1 * s.lengths[3:]
    tenseg.save(s.replace(force_density=None, rest_length=l0), "loose.json")
    one_line_error(invoke("solve", "loose.json", "--load", "3:0.3,0,-1"),
                   "every string is slack")
    # actuated to rest lengths beyond the strings: the path stops, the cause named
    args = [f"--rest-length={k}:5" for k in range(3, 12)]
    r = one_line_error(invoke("solve", "prism", "--fix", "0", "--fix", "1", "--fix", "2",
                              *args), "slack")
    assert not re.search(r"\bnan\b", r.lower())
    # the bars alone are a mechanism there: no advice to follow a limit point by arc length
    assert "strings going slack took the tangent stiffness away" in r and "arc-length" not in r
    with pytest.raises(SolverError, match="every string is slack"):
        nonlinear_statics(tenseg.load("loose.json"), loads=np.eye(3, 6, 3))


def test_solve_non_convergence_names_the_failed_step(folder, monkeypatch):
    import tenseg.statics.nonlinear as nl

    real = nl.nonlinear_statics
    monkeypatch.setattr(nl, "nonlinear_statics",
                        lambda *a, **k: real(*a, **{**k, "max_iterations": 1, "steps": 1}))
    one_line_error(invoke("solve", "prism", "--fix", "0", "--fix", "1", "--fix", "2",
                          "--load", "3:0,0,-1000"), "did not converge", "load factor")
    p = real(supported_prism(), loads=100 * np.eye(3, 6, 3), steps=1, max_iterations=1)
    assert not p.converged and "NaN" not in p.to_json()
    with pytest.raises(ConvergenceError):
        from tenseg.cli.solve import _check_path

        _check_path(p, "x", None)


@pytest.mark.parametrize(("args", "words"), [
    (["--load", "3:0,0"], "3 components"),
    (["--load", "99:0,0,1"], "node must be 0..5"),
    (["--load", "x"], "NODE:FX,FY"),
    (["--rest-length", "99:1"], "member must be 0..11"),
    (["--rest-length", "3:-1"], "L0 positive"),
    (["--fix", "9"], "--fix 9"),
    (["--steps", "0"], "--steps"),
    (["--load", "3:0,0,-1"], "not self-equilibrated"),
])
def test_solve_bad_options_are_one_line(args, words):
    one_line_error(invoke("solve", "prism", *args), words)


def test_solve_path_budget_and_huge_values():
    """A path that halves its steps for ever stops at its budget of Newton iterations (the
    sphere actuated far, found by the fuzz harness: 36,676 iterations, minutes, before)."""
    one_line_error(invoke("solve", "sphere", "--fix", "0", "--fix", "1", "--fix", "2",
                          "--load", "4:0.3,0,-1", "--rest-length", "11:0.9", "--steps", "20"),
                   "more Newton iterations than the command line gives it", "--steps")
    one_line_error(invoke("solve", "prism", "--fix", "0", "--fix", "1", "--fix", "2", "--load",
                          "5:1e308,0,0"), "beyond 1e50")
    one_line_error(invoke("solve", "prism", "--fix", "0", "--rest-length", "9:1e308"),
                   "beyond 1e50")
    p = nonlinear_statics(supported_prism(), loads=np.eye(3, 6, 3), steps=4,
                          max_path_iterations=3)
    assert not p.converged and "beyond the budget of 3" in p.reason


def test_solve_hostile_sizes_are_refused_before_the_work():
    one_line_error(invoke("solve", "prism", "--p", "6000", "--fix", "0", "--steps", "10000"),
                   "step-members", "--steps")
    one_line_error(invoke("solve", "prism", "--p", "20000", "--fix", "0"),
                   "to solve the nonlinear statics", "TENSEG_MAX_MEMORY")
    one_line_error(invoke("formfind", "grid", "--nx", "300"), "to form-find and analyse",
                   "TENSEG_MAX_MEMORY")
