"""``tenseg design FAMILY``: tables, optimum, members, --json, --verify, -o, bad input."""

from __future__ import annotations

import json

import pytest
from click.testing import CliRunner

from tenseg.cli import main
from tenseg.design.families import FAMILIES
from tenseg.io import load

JSON_KEYS = {"mass_ratio", "optimal_n", "optimal_mass_ratio", "curve"}


def _run(*args: str):
    return CliRunner().invoke(main, ["design", *args])


# one call per family, with options that apply to it
CALLS = {
    "tbar": ["--eps", "0.05", "--alpha-deg", "15", "--n", "3"],
    "dbar": ["--eps", "0.05", "--alpha-deg", "15", "--n", "3"],
    "box": ["--aspect", "10", "--eps", "0.05", "--n", "4"],
    "prism": ["--p", "4", "--eps", "0.05"],
    "prism-column": ["--aspect", "10", "--eps", "0.001", "--n", "3"],
    "plate": ["--area-ratio", "10", "--eps", "0.05", "--rings", "2"],
    "clothesline": ["--alpha-deg", "45", "--mode", "buckling"],
    "michell": ["--rho", "0.2", "--q", "6"],
}


@pytest.mark.parametrize("family", sorted(FAMILIES))
def test_every_family_prints_json_with_the_required_keys(family):
    res = _run(family, *CALLS[family], "--json")
    assert res.exit_code == 0, res.output
    data = json.loads(res.output)
    assert JSON_KEYS <= set(data)
    assert data["family"] == family and data["null_reasons"] == {}
    if data["curve"]:
        n, mu = zip(*data["curve"], strict=True)
        assert data["optimal_mass_ratio"] == pytest.approx(min(
            m for k, m in zip(n, mu, strict=True)
            if data["limit_n"] is None or k <= data["limit_n"]), rel=1e-15)
        if data["n"] in n:
            assert data["mass_ratio"] == pytest.approx(mu[n.index(data["n"])], rel=1e-12)


@pytest.mark.parametrize("family", sorted(FAMILIES))
def test_every_family_prints_a_table_and_verifies(family):
    res = _run(family, *CALLS[family], "--verify")
    assert res.exit_code == 0, res.output
    assert f"design {family}:" in res.output
    assert "verify: " in res.output and "(agrees" in res.output, res.output


def test_dbar_writes_the_designed_structure(tmp_path):
    path = tmp_path / "dbar.json"
    res = _run("dbar", "--n", "2", "--N", "3", "-o", str(path))
    assert res.exit_code == 0, res.output
    s = load(path)
    assert s.sections is not None and s.materials is not None
    assert s.materials[0].name == "steel"
    data = json.loads(_run("dbar", "--n", "2", "--N", "3", "--json").output)
    assert s.total_mass == pytest.approx(data["structure"]["total_mass"], rel=1e-12)


@pytest.mark.parametrize("args, message", [
    (["nope"], "no design family 'nope'; known: tbar"),
    (["dbar", "--eps", "0"], "eps"),
    (["dbar", "--eps", "-1"], "eps"),
    (["dbar", "--n", "0"], "n"),
    (["dbar", "--n", "x"], "--n expects an integer; got 'x'"),
    (["dbar", "--alpha-deg", "95"], "alpha"),
    (["dbar", "--rings", "2"], "design dbar has no option --rings; its options:"),
    (["dbar", "--bogus", "1"], "unknown argument '--bogus'"),
    (["dbar", "--material", "wood"], "unknown material 'wood'"),
    (["tbar", "--alpha-deg", "0"], "alpha"),
    (["tbar", "--n", "-2"], "n"),
    (["prism", "--p", "2"], "p"),
    (["prism-column", "--aspect", "-3"], "aspect"),
    (["plate", "--area-ratio", "0"], "area"),
    (["michell", "--rho", "1.5", "--q", "3"], "rho"),
    (["tbar", "--n", "100000"], "n must be an integer from 1 to 200"),
    (["dbar", "--n-max", "1000000"], "--n-max must be an integer from 1 to 200"),
    (["tbar", "--eps", "1e300"], "gives a load f(l0) beyond any design"),
    (["michell", "--rho", "0.2", "--q", "0"], "q"),
    (["michell", "--q", "3"], "rho"),
])
def test_bad_input_is_one_line_and_exit_2(args, message):
    res = _run(*args)
    assert res.exit_code == 2, res.output
    lines = res.output.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: "), res.output
    assert message in lines[0]
