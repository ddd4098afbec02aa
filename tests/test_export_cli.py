"""``tenseg export``: formats from the file ending, the CSV naming, MuJoCo options, errors."""

from __future__ import annotations

import csv
import xml.etree.ElementTree as ET

import numpy as np
import pytest
from click.testing import CliRunner

import tenseg
from tenseg.cli import main
from tenseg.export import to_csv, to_mjcf, to_vtk
from tenseg.member_model import DEFAULT_MEMBERS, MemberModel
from tenseg.topologies import regular_prism


def members_of(s, **options):
    """The structure as every command completes it: the member model (issue 16)."""
    model = MemberModel(**options) if options else DEFAULT_MEMBERS
    return model.apply(s).structure


def invoke(*args: str):
    return CliRunner().invoke(main, ["export", *args])


def one_line_error(res) -> str:
    assert res.exit_code == 2, res.output
    lines = [ln for ln in res.output.strip().splitlines() if ln.strip()]
    assert len(lines) == 1, res.output
    assert lines[0].startswith("error: ") and "Traceback" not in res.output
    return lines[0]


@pytest.fixture
def prism_file(tmp_path):
    path = tmp_path / "prism.json"
    tenseg.save(regular_prism(4), path)
    return path


def test_csv_writes_both_tables(tmp_path, prism_file):
    res = invoke(str(prism_file), "-o", str(tmp_path / "out.csv"))
    assert res.exit_code == 0, res.output
    members, nodes = tmp_path / "out.members.csv", tmp_path / "out.nodes.csv"
    assert f"wrote {members} and {nodes}" in res.stderr
    s = tenseg.load(prism_file)
    assert members.read_text() == to_csv(members_of(s), "members")
    assert "assumed: no sections given: solid bars of radius 10 mm" in res.stderr
    assert len(list(csv.DictReader(nodes.open()))) == 8


def test_generator_parameters_and_one_table(tmp_path):
    out = tmp_path / "nodes.csv"
    res = invoke("prism", "--p", "5", "--table", "nodes", "-o", str(out))
    assert res.exit_code == 0, res.output
    assert out.read_text() == to_csv(members_of(regular_prism(5)), "nodes")


def test_vtk_and_an_explicit_format(tmp_path, prism_file):
    out = tmp_path / "prism.vtp"
    assert invoke(str(prism_file), "-o", str(out)).exit_code == 0
    assert out.read_text() == to_vtk(members_of(tenseg.load(prism_file)))
    other = tmp_path / "prism.data"
    assert invoke(str(prism_file), "--format", "vtk", "-o", str(other)).exit_code == 0
    assert ET.parse(other).getroot().get("type") == "PolyData"


def test_mjcf_options_reach_the_model(tmp_path, prism_file):
    out = tmp_path / "prism.mjcf"
    res = invoke(str(prism_file), "--stiffness", "80", "--rod-mass", "1.5", "--damping", "0.1",
                 "--gravity", "--actuated", "--timestep", "2e-4", "--integrator",
                 "implicitfast", "-o", str(out))
    assert res.exit_code == 0, res.output
    expected = to_mjcf(members_of(tenseg.load(prism_file), stiffness=80.0), rod_mass=1.5,
                       damping=0.1,
                       gravity=True, actuated=True, timestep=2e-4, integrator="implicitfast")
    assert out.read_text() == expected
    mujoco = pytest.importorskip("mujoco", reason="MuJoCo is not installed; the file is "
                                 "checked as text above")
    model = mujoco.MjModel.from_xml_path(str(out))
    assert (model.nu, model.opt.timestep) == (12, 2e-4)
    np.testing.assert_allclose(model.actuator_gainprm[:, 0], 80.0)


@pytest.mark.parametrize("args, message", [
    (["-o", "x.txt"], "cannot tell the format of x.txt from its ending"),
    (["-o", "x.vtk"], r"name ends in \.vtp"),
    (["--format", "stl", "-o", "x.csv"], "--format must be one of csv, vtk, mjcf"),
    (["--rod-mass", "3", "-o", "x.csv"], "--rod-mass applies to MuJoCo files"),
    (["--gravity", "-o", "x.vtp"], "--gravity applies to MuJoCo files"),
    (["--table", "nodes", "-o", "x.xml"], "--table applies to CSV files"),
    (["--table", "bars", "-o", "x.csv"], "--table must be one of 'members', 'nodes'"),
    (["--stiffness", "abc", "-o", "x.xml"], "--stiffness expects a number; got 'abc'"),
    (["-o", "x.xml", "--stiffness"], "requires an argument"),
    (["--prestress-level", "2", "-o", "x.xml"], "--prestress-level must be at most 1"),
    (["--string-radius", "0", "-o", "x.csv"], "--string-radius must be a positive"),
    (["--material", "wood", "-o", "x.csv"], "unknown material 'wood'"),
    (["--stiffness", "100", "--rod-mass", "1", "--integrator", "leapfrog", "-o", "x.xml"],
     "integrator must be one of"),
    (["--p", "1", "-o", "x.csv"], "p must be an integer >= 2"),
    (["--q", "1", "-o", "x.csv"], "has no parameter --q"),
])
def test_errors_are_one_line(tmp_path, monkeypatch, args, message):
    import re

    monkeypatch.chdir(tmp_path)
    line = one_line_error(invoke("prism", *args))
    assert re.search(message, line), line
    assert not list(tmp_path.iterdir())  # nothing written


def test_output_errors_are_one_line(tmp_path):
    line = one_line_error(invoke("prism", "-o", str(tmp_path / "missing" / "x.vtp")))
    assert "the folder" in line and "does not exist" in line
    line = one_line_error(invoke("prism", "--format", "csv", "-o", str(tmp_path)))
    assert "is a directory" in line
    assert "Missing option '-o'" in one_line_error(invoke("prism"))


def test_guide_commands_and_code_run(tmp_path, monkeypatch):
    """docs/export.md: its command lines and its Python blocks run as written."""
    import re
    import shlex
    from pathlib import Path

    text = (Path(__file__).resolve().parents[1] / "docs" / "export.md").read_text()
    monkeypatch.chdir(tmp_path)
    commands = [c for c in re.findall(r"^(tenseg export .*?)(?:\s+#.*)?$", text, re.M)
                if "TARGET" not in c]
    assert len(commands) >= 4
    for line in commands:
        res = CliRunner().invoke(main, shlex.split(line)[1:])
        assert res.exit_code == 0, (line, res.output)
    assert (tmp_path / "prism.members.csv").is_file() and (tmp_path / "prism5.vtp").is_file()
    blocks = re.findall(r"```python\n(.*?)```", text, re.S)
    assert len(blocks) == 3
    namespace: dict = {}
    for block in blocks:
        if "import mujoco" in block:
            pytest.importorskip("mujoco", reason="MuJoCo is not installed: the guide's "
                                "MuJoCo code is not run")
        exec(compile(block, "docs/export.md", "exec"), namespace)
    assert namespace["data"].time == pytest.approx(2.0)
    assert (namespace["data"].ctrl[6:9] < namespace["l0"][6:9]).all()


# ------------------------------------------------------------------ exports that run (issue 18)
@pytest.mark.parametrize("args, names", [
    # MuJoCo would load timestep="0.0" and never advance
    (["prism", "--stiffness", "1e308", "--rod-mass", "1", "-o", "p.xml"], r"--stiffness 1e\+308"),
    # zero inertias, which MuJoCo refuses
    (["prism", "--stiffness", "1e200", "--rod-mass", "1e-200", "-o", "p.xml"],
     r"--stiffness 1e\+200"),
    (["prism", "--stiffness", "100", "--rod-mass", "1e-200", "-o", "p.xml"],
     "--rod-mass 1e-200 is below 1e-50"),
    # an overflow inside the generator: "length[0] is np.float64(inf)" and RuntimeWarnings
    (["dbar", "--length", "1e300", "-o", "d.xml"], r"dbar --length 1e\+300 is beyond 1e50"),
    (["dbar", "--length", "1e300", "-o", "d.vtp"], r"dbar --length 1e\+300 is beyond 1e50"),
    (["dbar", "--length", "1e300", "-o", "d.csv"], r"dbar --length 1e\+300 is beyond 1e50"),
    (["dbar", "--length", "1e400", "-o", "d.csv"], "dbar --length inf: it must be a finite"),
    # within range, but a time step MuJoCo cannot take (4.5e-27 s) or an inertia it refuses
    (["prism", "--stiffness", "1e50", "--rod-mass", "1", "-o", "p.xml"],
     "time step .* is 4.5e-27 s, below 1e-15 s.*--stiffness.*--rod-mass"),
    (["prism", "--stiffness", "1e6", "--rod-mass", "1e-20", "-o", "p.xml"],
     r"--rod-mass of bar 0 \('b0'\) is 1e-20 kg: .* below 1e-12"),
    (["prism", "--stiffness", "1e6", "--rod-mass", "1", "--timestep", "1e-20", "-o", "p.xml"],
     "--timestep must be a finite number with 1e-15 <= timestep"),
    (["prism", "--stiffness", "1e6", "--rod-mass", "1", "--timestep", "1e300", "-o", "p.xml"],
     r"--timestep 1e\+300 is beyond 1e50"),
])
def test_exports_that_cannot_run_are_refused(tmp_path, monkeypatch, args, names):
    import re

    monkeypatch.chdir(tmp_path)
    res = CliRunner().invoke(main, ["export", *args])
    line = one_line_error(res)
    assert re.search(names, line), line
    for internal in ("np.float64", "[0]", "Warning", "x0", "inf)"):
        assert internal not in res.output, res.output
    assert not list(tmp_path.iterdir())  # nothing written


def test_a_runnable_export_keeps_its_warnings_and_timestep(tmp_path):
    # the extreme that still runs: a positive, representable step and positive inertias
    out = tmp_path / "p.xml"
    res = invoke("prism", "--stiffness", "1e12", "--rod-mass", "1e-6", "-o", str(out))
    assert res.exit_code == 0, res.output
    root = ET.parse(out).getroot()
    option = root.find("option")
    assert option is not None
    assert float(str(option.get("timestep"))) >= 1e-15
    for inertial in root.iter("inertial"):
        I6 = np.array(str(inertial.get("fullinertia")).split(), dtype=float)
        I = np.array([[I6[0], I6[3], I6[4]], [I6[3], I6[1], I6[5]], [I6[4], I6[5], I6[2]]])
        assert np.linalg.eigvalsh(I).min() >= 1e-12 * 0.99
