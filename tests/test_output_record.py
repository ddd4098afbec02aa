"""benchmarks/compare_outputs.py: two records of one tree agree byte for byte."""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path

SCRIPT = Path(__file__).resolve().parent.parent / "benchmarks" / "compare_outputs.py"


def _script():
    spec = importlib.util.spec_from_file_location("compare_outputs", SCRIPT)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_two_records_agree_and_a_change_is_named(tmp_path, capsys):
    co = _script()
    assert co.record(tmp_path / "a") == 0 and co.record(tmp_path / "b") == 0
    files = sorted(p.name for p in (tmp_path / "a").glob("*.json"))
    assert len(files) == 91 and "design-michell-verify.json" in files
    assert co.compare(tmp_path / "a", tmp_path / "b") == 0
    assert "91 of 91 outputs identical" in capsys.readouterr().out
    # timings are nulled; a changed number is found and named by its key path
    sim = json.loads((tmp_path / "a" / "simulate-class1-prism.json").read_text())
    assert sim["wall_s"] is None and sim["steps"] > 0
    sim["steps"] += 1
    (tmp_path / "b" / "simulate-class1-prism.json").write_text(json.dumps(sim))
    assert co.compare(tmp_path / "a", tmp_path / "b") == 1
    assert "simulate-class1-prism.json: /steps:" in capsys.readouterr().out
