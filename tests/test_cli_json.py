"""Every JSON the ``tenseg`` command prints is strict JSON (no NaN, Infinity, -Infinity).

``tenseg analyze --json`` used to print ``"prestress_margin": -Infinity`` for a
structure whose loads no admissible force densities carry: Python's json
module reads that, but JSON parsers in other languages (and ``jq``) refuse it.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from click.testing import CliRunner

import tenseg
from tenseg.cli import main
from tenseg.topologies import GENERATORS, planar_cross, prism_tower


def _refuse(name: str) -> Any:
    raise ValueError(f"not strict JSON: {name}")


def strict_loads(text: str) -> Any:
    """json.loads that refuses the NaN, Infinity and -Infinity that json.dumps may write."""
    return json.loads(text, parse_constant=_refuse)


def analyze_json(*args: str) -> dict[str, Any]:
    res = CliRunner().invoke(main, ["analyze", *args, "--json"])
    assert res.exit_code == 0, res.output
    out = strict_loads(res.stdout)
    assert isinstance(out, dict)
    return out


def _infeasible_loaded() -> tenseg.Structure:
    """A free prism pushed up at one node: the load cannot be balanced (phase 1 LP infeasible)."""
    s = prism_tower(1)
    W = np.zeros((3, s.n_nodes))
    W[2, 0] = 1.0
    return s.with_loads(W)


def _square_mechanism() -> tenseg.Structure:
    """Two bars and two strings around a unit square: s = 0, one internal mechanism."""
    return tenseg.Structure(np.array([[0.0, 1.0, 1.0, 0.0], [0.0, 0.0, 1.0, 1.0]]),
                            bars=np.array([[0, 1], [2, 3]]), strings=np.array([[1, 2], [3, 0]]))


@pytest.mark.parametrize("name", sorted(GENERATORS))
def test_analyze_json_of_every_generator_is_strict(name):
    out = analyze_json(name)
    assert out["nodes"] == GENERATORS[name]().n_nodes
    # every generator gives its force densities: the prestress LP is not run (issue 21)
    assert out["prestress_status"] == "not_run"
    assert set(out["null_reasons"]) == {"prestress_feasible", "prestress_margin"}
    out = analyze_json(name, "--prestress", "lp")
    assert set(out["null_reasons"]) <= {"prestress_margin"}


def test_analyze_json_of_an_infeasible_loaded_structure(tmp_path: Path):
    path = tmp_path / "loaded.json"
    tenseg.save(_infeasible_loaded(), path)
    out = analyze_json(str(path), "--prestress", "lp")
    assert out["prestress_feasible"] is False and out["prestress_status"] == "infeasible"
    assert out["prestress_margin"] is None
    reason = out["null_reasons"]["prestress_margin"]
    assert reason.startswith("infeasible: ") and "balance the loads" in reason


def test_analyze_json_of_an_unloaded_structure_without_prestress(tmp_path: Path):
    path = tmp_path / "cross.json"
    tenseg.save(planar_cross().replace(force_density=None), path)
    out = analyze_json(str(path))
    assert out["prestress_feasible"] is True and out["null_reasons"] == {}
    assert out["prestress_margin"] == pytest.approx(1.0)  # max |sigma| = 1 in the LP
    assert out["stable"] is True


def test_analyze_json_of_a_structure_with_an_internal_mechanism(tmp_path: Path):
    path = tmp_path / "square.json"
    tenseg.save(_square_mechanism(), path)
    out = analyze_json(str(path))
    assert (out["self_stress_count"], out["mechanism_count"],
            out["internal_mechanism_count"]) == (0, 4, 1)
    assert out["prestress_feasible"] is False and out["force_density"] is None
    assert out["verdict"] == "infinitesimal mechanism" and out["stable"] is False
    assert "s = 0 self-stress states" in out["prestress_message"]


def test_strict_parser_refuses_what_the_old_output_printed():
    with pytest.raises(ValueError, match="-Infinity"):
        strict_loads('{"prestress_margin": -Infinity}')


@pytest.mark.parametrize("name", sorted(GENERATORS))
def test_generate_prints_strict_json(name):
    """``tenseg generate NAME`` without -o prints the structure file (it has no --json)."""
    res = CliRunner().invoke(main, ["generate", name])
    assert res.exit_code == 0, res.output
    doc = strict_loads(res.stdout)
    assert doc["format"] == "tenseg/1" and len(doc["nodes"]) == GENERATORS[name]().n_nodes
