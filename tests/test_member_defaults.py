"""One member model for every command (issue 16, item 4): tenseg.member_model.

The commands analyze, simulate, export and view complete a structure's missing member data
with the same MemberModel (steel, bars of 10 mm, strings of 1 mm, the most stressed string
at 30 % of yield), print what they assumed, and accept the same options.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from click.testing import CliRunner

from tenseg.cli import main
from tenseg.errors import StructureError
from tenseg.materials import STEEL, Material
from tenseg.member_model import (
    DEFAULT_BAR_RADIUS,
    DEFAULT_MEMBERS,
    DEFAULT_PRESTRESS_LEVEL,
    DEFAULT_STRING_RADIUS,
    MemberModel,
)
from tenseg.topologies import planar_cross, regular_prism, tbar


def string_stress_ratio(s):
    """Largest string stress sigma l / A over the yield strength."""
    stress = s.force_density * s.lengths / s.sections.area
    fy = np.array([m.yield_strength for m in s.materials])
    return float((stress / fy)[s.n_bars:].max())


def test_default_model_fills_materials_sections_and_the_prestress_level():
    done = DEFAULT_MEMBERS.apply(regular_prism())
    s = done.structure
    assert all(m is STEEL for m in s.materials)
    np.testing.assert_array_equal(s.sections.radius[:3], DEFAULT_BAR_RADIUS)
    np.testing.assert_array_equal(s.sections.radius[3:], DEFAULT_STRING_RADIUS)
    # one common factor: the self-stress stays a self-stress, at 30 % of yield
    assert string_stress_ratio(s) == pytest.approx(DEFAULT_PRESTRESS_LEVEL, rel=1e-12)
    np.testing.assert_allclose(s.force_density, done.scale * regular_prism().force_density,
                               rtol=1e-15)
    # the elastic law then gives kappa = E A / l0 with l0 = l (1 - sigma/kappa), (2.6)-(2.7)
    props = s.member_properties
    np.testing.assert_allclose(props.stiffness * props.rest_length,
                               STEEL.youngs_modulus * s.sections.area, rtol=1e-12)
    assert np.all(props.rest_length[3:] < s.lengths[3:])  # strings stretched
    assert any("scaled by" in n for n in done.notes)
    assert any("no sections given" in n for n in done.notes)


def test_given_data_win_and_tie_the_level():
    # the structure's own stiffness fixes the level: force densities as given
    s = regular_prism().with_stiffness(bars=1e4, strings=1e3)
    done = DEFAULT_MEMBERS.apply(s)
    np.testing.assert_array_equal(done.structure.force_density, s.force_density)
    np.testing.assert_array_equal(done.structure.stiffness, s.stiffness)
    assert done.scale == 1.0 and not any("scaled" in n for n in done.notes)
    # a material of its own is kept
    alu = Material("aluminium", 2700.0, 70e9, 2.7e8)
    done = DEFAULT_MEMBERS.apply(regular_prism().with_materials(alu))
    assert all(m is alu for m in done.structure.materials) and done.scale == 1.0
    # the stiffness option: every member without one; the level is then not scaled
    done = MemberModel(stiffness=250.0).apply(regular_prism())
    np.testing.assert_array_equal(done.structure.stiffness, 250.0)
    assert done.scale == 1.0
    # prestress_level None keeps the force densities as given
    done = MemberModel(prestress_level=None).apply(regular_prism())
    np.testing.assert_array_equal(done.structure.force_density, regular_prism().force_density)


def test_loaded_structures_keep_the_force_densities_that_carry_the_loads():
    s = tbar(n=1)
    assert s.loads is not None and np.any(s.loads)
    done = DEFAULT_MEMBERS.apply(s)
    np.testing.assert_array_equal(done.structure.force_density, s.force_density)
    assert any("loaded" in n for n in done.notes)


def test_the_lp_gives_the_pattern_when_there_is_none():
    bare = planar_cross().replace(force_density=None)
    done = DEFAULT_MEMBERS.apply(bare)
    assert string_stress_ratio(done.structure) == pytest.approx(0.3, rel=1e-9)
    assert any("prestress of the LP" in n for n in done.notes)
    assert DEFAULT_MEMBERS.apply(bare, lp_when_missing=False).structure.force_density is None


@pytest.mark.parametrize(("options", "match"), [
    ({"prestress_level": 0.0}, "prestress level must be a positive"),
    ({"prestress_level": 1.5}, "at most 1"),
    ({"bar_radius": -1.0}, "bar radius must be a positive"),
    ({"string_radius": float("nan")}, "string radius must be a positive"),
    ({"stiffness": float("inf")}, "stiffness must be a positive"),
    ({"material": "steel"}, "must be a tenseg.Material"),
    # refused before anything is computed: no overflow warning, no derived quantity named
    ({"bar_radius": 1e300}, "bar radius must lie within 1e-50..1e"),
    ({"string_radius": 1e-300}, "string radius must lie within"),
    ({"stiffness": 1e300}, "stiffness must lie within"),
    ({"prestress_level": 1e-13}, "prestress level must be at least 1e-12"),
])
def test_bad_models_are_refused(options, match):
    with pytest.raises(StructureError, match=match):
        MemberModel(**options)


def test_a_material_beyond_the_range_is_refused_when_it_is_made():
    # the constants are bounded by Material itself, before a member model or any product
    with pytest.raises(StructureError, match=r"'x': density must lie within 1e-50\.\.1e"):
        MemberModel(material=Material("x", 1e308, 1e308, 1e-308))
    with pytest.raises(StructureError, match="material 'x': yield_strength must lie within"):
        MemberModel.from_options(material="x:1,1,1e-308")


def test_from_options_reads_the_command_line_values():
    m = MemberModel.from_options(material="alu:2700,70e9,2.7e8", prestress_level="given",
                                 bar_radius=0.02)
    assert (m.material.density, m.prestress_level, m.bar_radius) == (2700.0, None, 0.02)
    assert MemberModel.from_options() == DEFAULT_MEMBERS
    with pytest.raises(StructureError, match="or 'given'"):
        MemberModel.from_options(prestress_level="half")


# ------------------------------------------------------------ the same in every command
def test_analyze_simulate_and_export_use_the_same_members(tmp_path):
    runner = CliRunner()
    report = json.loads(runner.invoke(main, ["analyze", "prism", "--json"]).output)
    expected = DEFAULT_MEMBERS.apply(regular_prism()).structure
    np.testing.assert_allclose(report["force_density"], expected.force_density, rtol=1e-12)
    np.testing.assert_allclose(report["stiffness"], expected.member_properties.stiffness,
                               rtol=1e-12)
    assert report["assumed"]
    # export: the CSV table holds the same stiffnesses and force densities
    out = tmp_path / "p.csv"
    res = runner.invoke(main, ["export", "prism", "--table", "members", "-o", str(out)])
    assert res.exit_code == 0, res.output
    assert "assumed: no sections given" in res.stderr
    rows = out.read_text().splitlines()
    head = rows[0].split(",")
    kappa = [float(r.split(",")[head.index("stiffness_N_per_m")]) for r in rows[1:]]
    np.testing.assert_allclose(kappa, report["stiffness"], rtol=1e-12)
    # simulate: the same tensions at the start (kappa (l - l0) of the same rest lengths)
    res = runner.invoke(main, ["simulate", "prism", "--t", "0.001", "--perturb", "0",
                               "--json"])
    assert res.exit_code == 0, res.output
    run = json.loads(res.output)
    assert run["assumed"] == report["assumed"]
    forces = np.array(report["force_density"]) * np.array(report["member_lengths"])
    assert run["tension_final_max"] == pytest.approx(forces[3:].max(), rel=1e-6)
    assert run["slack_final"] == 0


def test_member_options_are_accepted_alike(tmp_path):
    runner = CliRunner()
    for command in (["analyze", "prism"], ["simulate", "prism", "--t", "0.001"],
                    ["export", "prism", "-o", str(tmp_path / "x.csv")],
                    ["view", "prism", "-o", str(tmp_path / "x.html")]):
        res = runner.invoke(main, [*command, "--prestress-level", "0.1", "--material",
                                   "steel", "--bar-radius", "0.012", "--string-radius",
                                   "0.002"])
        assert res.exit_code == 0, (command, res.output)
        res = runner.invoke(main, [*command, "--prestress-level", "2"])
        assert res.exit_code == 2
        assert res.output.strip() == ("error: --prestress-level must be at most 1 (the yield "
                                      "strength); got 2"), (command, res.output)


def test_simulate_with_no_options_shows_motion_and_keeps_the_strings_taut():
    """`tenseg simulate prism` with no options moves (issue 16): perturbed by 1e-4, the
    strings at 30 % of yield stay taut.  (0.2 s here of the default 1 s.)"""
    from tenseg.cli.simulate import DEFAULT_PERTURB, DEFAULT_T

    assert (DEFAULT_T, DEFAULT_PERTURB) == (1.0, 1e-4)
    res = CliRunner().invoke(main, ["simulate", "prism", "--t", "0.2", "--json"])
    assert res.exit_code == 0, res.output
    run = json.loads(res.output)
    assert run["perturb"] == 1e-4
    assert 1e-6 < run["max_motion"] / run["size"] < 1e-2
    assert run["slack_events"] == 0 and run["slack_final"] == 0
    text = CliRunner().invoke(main, ["simulate", "prism", "--t", "0.01"]).output
    assert "largest motion" in text and "Assumed" in text


@pytest.mark.slow
def test_the_default_run_moves_without_slack():
    res = CliRunner().invoke(main, ["simulate", "prism", "--json"])
    run = json.loads(res.output)
    assert run["t_end"] == 1.0 and run["steps"] == 10_000
    assert run["max_motion"] > 0 and run["slack_events"] == 0


def test_every_command_says_what_it_assumed(tmp_path):
    runner = CliRunner()
    wanted = "no sections given: solid bars of radius 10 mm, strings of radius 1 mm"
    assert wanted in runner.invoke(main, ["analyze", "prism"]).output
    assert wanted in runner.invoke(main, ["simulate", "prism", "--t", "0.001"]).output
    for command in (["export", "prism", "-o", str(tmp_path / "x.vtp")],
                    ["view", "prism", "-o", str(tmp_path / "x.html")]):
        res = runner.invoke(main, command)
        assert f"assumed: {wanted}" in res.stderr, command
    # nothing to assume: a structure with its own members says nothing
    own = DEFAULT_MEMBERS.apply(regular_prism()).structure
    assert DEFAULT_MEMBERS.apply(own).notes == ()


def test_export_of_the_ball_to_mujoco_needs_no_options(tmp_path):
    """Issue 16: `tenseg export ball -o ball.xml` refused ("stiffness of string 0 is
    unknown") though `tenseg simulate ball` ran; both take the member model now."""
    out = tmp_path / "ball.xml"
    res = CliRunner().invoke(main, ["export", "ball", "-o", str(out)])
    assert res.exit_code == 0, res.output
    mujoco = pytest.importorskip("mujoco", reason="MuJoCo is not installed")
    model = mujoco.MjModel.from_xml_path(str(out))
    assert model.ntendon == 24
    # the same string stiffnesses as the analysis: E A / l0 of 1 mm steel strings
    report = json.loads(CliRunner().invoke(main, ["analyze", "ball", "--json"]).output)
    np.testing.assert_allclose(model.tendon_stiffness, report["stiffness"][6:], rtol=1e-9)


@pytest.mark.parametrize(("option", "value"), [
    ("--bar-radius", "1e300"), ("--string-radius", "1e-300"), ("--stiffness", "1e300"),
    ("--prestress-level", "1e-300"), ("--material", "x:1e308,1e308,1e-308")])
def test_huge_member_options_are_one_line_without_warnings(option, value):
    import subprocess
    import sys

    proc = subprocess.run([sys.executable, "-m", "tenseg.cli", "analyze", "prism", option,
                           value], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"error: {option}"), proc.stderr
