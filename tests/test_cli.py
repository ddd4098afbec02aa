"""The tenseg command line: analyze, generate, draw."""

import json

import numpy as np
import pytest
from click.testing import CliRunner

from tenseg.cli import main, parse_generator_args
from tenseg.errors import StructureError
from tenseg.io import load
from tenseg.materials import STEEL

REQUIRED = {"dim", "nodes", "bars", "strings", "class_k", "rank", "self_stress_count",
            "mechanism_count", "rigid_mode_count", "internal_mechanism_count",
            "isolated_node_count", "prestress_feasible", "prestress_used", "force_density",
            "sign_status", "stiffness", "lowest_elastic_eigenvalues", "stiffness_verdict",
            "stable", "verdict", "load_case", "member_forces", "displacements", "reactions",
            "warnings"}


@pytest.fixture
def runner():
    return CliRunner()


def test_analyze_builtin_json(runner):
    res = runner.invoke(main, ["analyze", "cross", "--json"])
    assert res.exit_code == 0, res.output
    out = json.loads(res.output)
    assert REQUIRED <= set(out)
    assert (out["dim"], out["nodes"], out["bars"], out["strings"]) == (2, 4, 2, 4)
    # Example 2.1: one self-stress state, three rigid mechanisms (Maxwell-Calladine 8 - 5)
    assert (out["rank"], out["self_stress_count"], out["mechanism_count"],
            out["rigid_mode_count"]) == (5, 1, 3, 3)
    # the generator's own force densities are analysed: the prestress LP is not run
    assert out["prestress_feasible"] is None and out["prestress_margin"] is None
    assert out["prestress_status"] == "not_run" and "--prestress lp" in out["prestress_message"]
    assert out["null_reasons"]["prestress_feasible"] == out["prestress_message"]
    assert (out["prestress_used"], out["sign_status"]) == ("given", "strict")
    lp = json.loads(runner.invoke(main, ["analyze", "cross", "--json", "--prestress",
                                         "lp"]).output)
    assert lp["prestress_feasible"] is True and lp["prestress_status"] == "feasible"
    assert lp["prestress_margin"] == pytest.approx(1.0)  # gamma = lambda: every |sigma| = 1
    # the member model of every command (issue 16): steel, bars of 10 mm, strings of 1 mm,
    # the generator's self-stress (gamma = 1, lambda = 1) scaled so that the most stressed
    # string is at 30 % of yield; kappa = E A / l0 from the material, said so
    fd = np.array(out["force_density"])
    np.testing.assert_allclose(fd / fd[2], [-1, -1, 1, 1, 1, 1], rtol=1e-12)
    lengths = np.array(out["member_lengths"])
    area = np.pi * np.array([0.01, 0.01, 0.001, 0.001, 0.001, 0.001]) ** 2
    stress = fd * lengths / area
    assert stress[2:].max() == pytest.approx(0.3 * STEEL.yield_strength, rel=1e-12)
    assert "scaled by" in out["force_density_source"]
    E = STEEL.youngs_modulus
    np.testing.assert_allclose(out["stiffness"], E * area / lengths + fd, rtol=1e-12)
    assert out["stiffness_used"] == "materials"
    assert any(n.startswith("6 members without a material: steel") for n in out["assumed"])
    assert out["stable"] is True and out["warnings"] == [] and out["load_case"] == "none"
    # --prestress-level given: the generator's own numbers, exactly as given
    out = json.loads(runner.invoke(main, ["analyze", "cross", "--json", "--prestress-level",
                                          "given"]).output)
    np.testing.assert_array_equal(out["force_density"], [-1, -1, 1, 1, 1, 1])
    assert out["force_density_source"] == "as given in the structure"


def test_analyze_computes_prestress_when_none_given(runner, tmp_path):
    path = tmp_path / "cross.json"
    path.write_text(json.dumps({
        "format": "tenseg/1", "dim": 2, "nodes": [[1, 0], [0, 1], [-1, 0], [0, -1]],
        "bars": [[0, 2], [1, 3]], "strings": [[0, 1], [1, 2], [2, 3], [3, 0]]}))
    res = runner.invoke(main, ["analyze", str(path), "--json"])
    assert res.exit_code == 0, res.output
    out = json.loads(res.output)
    assert out["prestress_feasible"] and out["stable"]
    fd = np.array(out["force_density"])
    np.testing.assert_allclose(fd / fd[2], [-1, -1, 1, 1, 1, 1], rtol=1e-9)
    assert out["prestress_used"] == "lp" and "prestress LP" in out["force_density_source"]
    gamma = fd[2]
    # the member model scales the LP's pattern: the strings (all alike) at 30 % of yield
    area = np.pi * 0.001 ** 2
    assert gamma * np.sqrt(2) / area == pytest.approx(0.3 * STEEL.yield_strength, rel=1e-9)
    assert out["stiffness_used"] == "materials"
    # with --stiffness 5 the level is not scaled (the stiffness fixes it): the LP's pattern,
    # and Example 2.11's lowest elastic eigenvalue 2 (kappa_S - gamma)
    out = json.loads(runner.invoke(main, ["analyze", str(path), "--json", "--stiffness",
                                          "5"]).output)
    gamma = np.array(out["force_density"])[2]
    assert out["stiffness"] == [5.0] * 6 and out["stiffness_used"] == "option"
    assert out["lowest_elastic_eigenvalues"][0] == pytest.approx(2 * (5 - gamma), rel=1e-9)
    text = runner.invoke(main, ["analyze", str(path)]).output
    assert "self-stress states  1" in text and "stable" in text


def test_analyze_with_parameters(runner):
    res = runner.invoke(main, ["analyze", "tower", "--n", "3", "--p", "4", "--json"])
    assert res.exit_code == 0, res.output
    out = json.loads(res.output)
    assert (out["nodes"], out["bars"], out["class_k"]) == (16, 12, 2)
    assert out["self_stress_count"] == 3


def test_analyze_errors(runner, tmp_path):
    res = runner.invoke(main, ["analyze", "no-such-thing"])
    assert res.exit_code == 2
    assert "neither a file nor a built-in" in res.output
    res = runner.invoke(main, ["analyze", "tower", "--q", "3"])
    assert res.exit_code == 2 and "has no parameter --q" in res.output
    assert "did you mean" not in res.output  # nothing near --q
    # a misspelt option of the command reaches the generator's parameters: the nearest named
    res = runner.invoke(main, ["analyze", "tower", "--mdoes", "3"])
    assert res.exit_code == 2 and "did you mean --modes (an option of tenseg analyze)?" in \
        res.output
    res = runner.invoke(main, ["formfind", "prism", "--methd", "afdm"])
    assert res.exit_code == 2 and "did you mean --method (an option of tenseg formfind)?" in \
        res.output
    res = runner.invoke(main, ["analyze", "prism", "--pp", "3"])
    assert res.exit_code == 2 and res.output.strip().endswith("did you mean --p?")
    res = runner.invoke(main, ["analyze", "tower", "--n"])
    assert res.exit_code == 2 and "--n needs a value" in res.output
    res = runner.invoke(main, ["analyze", "tower", "--n", "x"])
    assert res.exit_code == 2 and "--n expects int" in res.output
    bad = tmp_path / "bad.json"
    bad.write_text('{"format": "tenseg/1", "dim": 2, "nodes": [[0, 0], [1, 0]], '
                   '"bars": [[0, 2]], "strings": []}')
    res = runner.invoke(main, ["analyze", str(bad)])
    assert res.exit_code == 2 and "bars/0" in res.output
    res = runner.invoke(main, ["analyze", str(bad), "--n", "3"])
    assert res.exit_code == 2 and "apply to built-in structures" in res.output


def test_generate_list_and_file(runner, tmp_path):
    res = runner.invoke(main, ["generate", "--list"])
    assert res.exit_code == 0
    assert "tower:" in res.output and "--alpha-deg" in res.output
    out = tmp_path / "t.json"
    res = runner.invoke(main, ["generate", "tower", "--n", "2", "-o", str(out)])
    assert res.exit_code == 0, res.output
    s = load(out)
    assert (s.n_nodes, s.n_bars, s.n_strings) == (9, 6, 15)
    res = runner.invoke(main, ["generate", "tower", "--n", "2"])
    assert json.loads(res.output)["format"] == "tenseg/1"
    res = runner.invoke(main, ["generate", "nope"])
    assert res.exit_code == 2 and "no built-in structure 'nope'" in res.output


def test_draw(runner, tmp_path, monkeypatch):
    """The figure written holds the cross of Example 2.1: 2 bars, 4 strings, 4 labelled nodes."""
    import tenseg.plot

    drawn = []
    save = tenseg.plot.save_figure
    monkeypatch.setattr(tenseg.plot, "save_figure",
                        lambda fig, path, **kw: (drawn.append(fig), save(fig, path, **kw)))
    out = tmp_path / "cross.png"
    res = runner.invoke(main, ["draw", "cross", "-o", str(out), "--labels"])
    assert res.exit_code == 0, res.output
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    (ax,) = drawn[0].axes
    strings, bars, nodes = ax.collections
    assert len(strings.get_segments()) == 4 and len(bars.get_segments()) == 2
    np.testing.assert_allclose(nodes.get_offsets(), [[1, 0], [0, 1], [-1, 0], [0, -1]])
    assert sorted(t.get_text().strip() for t in ax.texts) == ["0", "1", "2", "3"]
    assert ax.get_xlim()[0] < -1 < 1 < ax.get_xlim()[1]


def test_parse_generator_args():
    assert parse_generator_args("tower", ["--n", "4", "--alpha-deg=20"]) == {
        "n": 4, "alpha_deg": 20.0}
    with pytest.raises(StructureError, match="unexpected argument"):
        parse_generator_args("tower", ["4"])
    with pytest.raises(StructureError, match="--n is given twice"):
        parse_generator_args("tower", ["--n", "4", "--n", "5"])


def test_analyze_flags_force_densities_out_of_equilibrium(runner, tmp_path):
    path = tmp_path / "off.json"
    path.write_text(json.dumps({
        "format": "tenseg/1", "dim": 2, "nodes": [[1, 0], [0, 1], [-1, 0], [0, -1]],
        "bars": [[0, 2], [1, 3]], "strings": [[0, 1], [1, 2], [2, 3], [3, 0]],
        "force_density": [-1, -1, 1, 2, 1, 1], "bar_stiffness": 10, "string_stiffness": 10}))
    out = json.loads(runner.invoke(main, ["analyze", str(path), "--json"]).output)
    assert out["equilibrium_residual"] > 0.1
    assert any("not in equilibrium" in note for note in out["notes"])


# ------------------------------------------------------- argument checks of the generators
@pytest.mark.parametrize("value", ["0", "1", "no", ""])
def test_flag_with_a_value_is_refused(runner, value):
    """``--diagonal=0`` used to turn the flag on (any inline value was ignored)."""
    with pytest.raises(StructureError, match="--diagonal is a flag"):
        parse_generator_args("prism", [f"--diagonal={value}"])
    res = runner.invoke(main, ["analyze", "prism", f"--diagonal={value}"])
    assert res.exit_code == 2
    assert "--diagonal is a flag" in res.output
    assert "Traceback" not in res.output


@pytest.mark.parametrize(("name", "args", "option"), [
    ("tbar", ["--n", "40"], "n"),
    ("tbar", ["--n", "100000"], "n"),
    ("tbar-constant-width", ["--n", "64"], "n"),
    ("deployable-column", ["--n", "64"], "n"),
    ("dbar", ["--n", "100000"], "n"),
])
def test_exponential_orders_are_capped_with_the_admissible_range(runner, name, args, option):
    """T-Bar and D-Bar member counts grow like 2^n and (2N)^n: a large order used to run
    out of memory (T-Bar) or fail formatting a 60,000-digit count (D-Bar, ValueError)."""
    res = runner.invoke(main, ["analyze", name, *args])
    assert res.exit_code == 2, res.output
    assert f"{option} must be at most" in res.output
    assert res.exception is None or isinstance(res.exception, SystemExit)


@pytest.mark.parametrize(("name", "args"), [
    ("box", ["--width", "1e300"]),
    ("class1-prism", ["--length", "1e300"]),
    ("column", ["--length", "1e300"]),
    ("plate", ["--r", "1e300"]),
])
def test_absurd_values_give_a_clean_error_not_a_traceback(runner, name, args):
    """Values that overflow a generator's arithmetic (OverflowError, numpy's ValueError)
    used to escape the CLI as a traceback; now exit code 2 naming the parameters."""
    res = runner.invoke(main, ["analyze", name, *args])
    assert res.exit_code == 2, res.output
    assert res.exception is None or isinstance(res.exception, SystemExit)
    assert args[0] in res.output


def test_michell_angle_message_speaks_degrees_on_the_command_line(runner):
    """``--beta-deg 0`` used to answer "beta must be a positive angle in radians; got 0.0"."""
    res = runner.invoke(main, ["analyze", "michell", "--beta-deg", "0"])
    assert res.exit_code == 2
    assert "beta" in res.output and "deg" in res.output
    assert "(0, 180) deg" in res.output


# ------------------------------------------------------------ outputs that cannot be written
def _one_line_error(res, path):
    assert res.exit_code == 2, res.output
    lines = [line for line in res.output.splitlines() if line]
    assert len(lines) == 1 and lines[0].startswith("error: "), res.output
    assert str(path) in lines[0] and ".tmp" not in lines[0]
    assert "Traceback" not in res.output


def _unwritable(tmp_path):
    """(name, path, check that it is untouched) for each target the writer refuses."""
    import os
    import stat

    d = tmp_path / "d.json"
    d.mkdir()
    fifo = tmp_path / "p.json"
    os.mkfifo(fifo)
    ro = tmp_path / "ro.json"
    ro.write_bytes(b"old")
    ro.chmod(0o444)
    a, b = tmp_path / "a.json", tmp_path / "b.json"
    a.symlink_to(b)
    b.symlink_to(a)
    return [("directory", d, lambda: d.is_dir() and not any(d.iterdir())),
            ("fifo", fifo, lambda: stat.S_ISFIFO(os.lstat(fifo).st_mode)),
            ("read-only", ro, lambda: ro.read_bytes() == b"old"),
            ("missing folder", tmp_path / "no" / "s.json", lambda: not (tmp_path / "no").exists()),
            ("symlink loop", a, lambda: a.is_symlink()),
            ("name too long", tmp_path / ("s" * 300 + ".json"), lambda: True)]


@pytest.mark.skipif(not hasattr(__import__("os"), "mkfifo"), reason="POSIX FIFOs")
@pytest.mark.parametrize("command", [["generate", "prism"], ["design", "tbar", "--n", "1"]])
def test_structure_outputs_refused_with_one_line(runner, tmp_path, command):
    for _, path, untouched in _unwritable(tmp_path):
        res = runner.invoke(main, [*command, "-o", str(path)])
        _one_line_error(res, path)
        assert untouched()
    assert not [p for p in tmp_path.iterdir() if p.name.endswith(".tmp")]


@pytest.mark.skipif(not hasattr(__import__("os"), "mkfifo"), reason="POSIX FIFOs")
def test_draw_and_simulate_outputs_refused_with_one_line(runner, tmp_path):
    import os

    fig, npz = tmp_path / "f.png", tmp_path / "r.npz"
    os.mkfifo(fig)
    os.mkfifo(npz)
    _one_line_error(runner.invoke(main, ["draw", "cross", "-o", str(fig)]), fig)
    _one_line_error(runner.invoke(main, ["draw", "cross", "-o", str(tmp_path)]), tmp_path)
    _one_line_error(runner.invoke(main, ["simulate", "prism", "--t", "0.001", "-o", str(npz)]),
                    npz)
    missing = tmp_path / "no" / "r.npz"
    _one_line_error(runner.invoke(main, ["simulate", "prism", "--t", "0.001", "-o",
                                         str(missing)]), missing)
    assert not [p for p in tmp_path.iterdir() if p.name.endswith(".tmp")]


def test_draw_unknown_extension_names_the_supported_ones(runner, tmp_path):
    out = tmp_path / "x.foo"
    res = runner.invoke(main, ["draw", "cross", "-o", str(out)])
    _one_line_error(res, out)
    assert "cannot write .foo figures" in res.output and ".png" in res.output
    assert list(tmp_path.iterdir()) == []


def test_full_disk_while_saving_is_one_line(runner, tmp_path, monkeypatch):
    import errno
    import os

    def full(fd):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(os, "fsync", full)
    out = tmp_path / "s.json"
    res = runner.invoke(main, ["generate", "prism", "-o", str(out)])
    _one_line_error(res, out)
    assert "no space left" in res.output and not out.exists()


@pytest.mark.skipif(not __import__("os").path.exists("/dev/full"), reason="needs /dev/full")
def test_stdout_on_a_full_device_is_one_line():
    import subprocess
    import sys

    with open("/dev/full", "w") as full:
        proc = subprocess.run([sys.executable, "-m", "tenseg.cli", "generate", "prism"],
                              stdout=full, stderr=subprocess.PIPE, text=True, timeout=120)
    assert proc.returncode == 2, proc.stderr
    assert proc.stderr.strip().splitlines() == [
        "error: cannot write the standard output: No space left on device"]


def test_draw_colours_by_force_with_a_colour_bar(runner, tmp_path):
    out = tmp_path / "t.png"
    res = runner.invoke(main, ["draw", "tbar", "--n", "2", "--color-by", "force", "-o", str(out)])
    assert res.exit_code == 0, res.output
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    # a structure without force densities cannot be coloured by them: one line, exit 2
    doc = tmp_path / "s.json"
    doc.write_text('{"format": "tenseg/1", "dim": 2, "nodes": [[0, 0], [1, 0]], '
                   '"bars": [], "strings": [[0, 1]]}')
    res = runner.invoke(main, ["draw", str(doc), "--color-by", "force", "-o", str(out)])
    assert res.exit_code == 2 and res.output.count("\n") == 1 and "force densit" in res.output


@pytest.mark.parametrize("args", [
    ["draw", "prism", "--color-by", "bogus", "-o", "x.png"],
    ["analyze", "prism", "--modes", "0"],
    ["analyze", "prism", "--prestress", "maybe"],
    ["design", "tbar", "--material"],
    ["generate", "prism", "-o"],
])
def test_usage_errors_are_one_line(runner, args):
    res = runner.invoke(main, args)
    assert res.exit_code == 2
    assert res.output.startswith("error: ") and res.output.count("\n") == 1, res.output


def test_design_help_names_every_family(runner):
    """Issue 16: `tenseg design --help` omitted michell; it names every family there is."""
    from tenseg.design.families import FAMILIES

    text = " ".join(runner.invoke(main, ["design", "--help"]).output.split())
    for family in FAMILIES:
        assert family in text, family


def test_the_package_description_claims_only_what_is_there():
    """Issue 16: the description said "control", which Chapter 6 brings later."""
    from importlib.metadata import metadata

    assert "control" not in metadata("tenseg")["Summary"].lower()


def test_a_file_named_like_a_builtin_is_not_silently_preferred(runner, tmp_path, monkeypatch):
    """Issue 16: after `tenseg draw prism -o prism`, `tenseg analyze prism` read the PNG."""
    monkeypatch.chdir(tmp_path)
    (tmp_path / "prism").write_bytes(b"\x89PNG not a structure")
    res = runner.invoke(main, ["analyze", "prism"])
    assert res.exit_code == 2
    assert res.output.strip() == ("error: 'prism' is both a file here and a built-in "
                                  "structure: write ./prism for the file or builtin:prism for "
                                  "the built-in")
    res = runner.invoke(main, ["analyze", "builtin:prism", "--json"])
    assert res.exit_code == 0 and json.loads(res.output)["nodes"] == 6
    res = runner.invoke(main, ["analyze", "./prism"])
    assert res.exit_code == 2 and "./prism" in res.output and "built-in" not in res.output
    res = runner.invoke(main, ["analyze", "builtin:nothing"])
    assert res.exit_code == 2 and "no built-in structure 'nothing'" in res.output


def test_the_clothesline_tension_has_a_name_that_view_does_not_take_for_time(tmp_path):
    # view and simulate read --t as the simulated time; --tension reaches the generator
    from click.testing import CliRunner

    from tenseg.cli import main

    res = CliRunner().invoke(main, ["analyze", "clothesline", "--tension", "2", "--json"])
    assert res.exit_code == 0 and '"clothesline --t 2.0"' in res.stdout
    pytest.importorskip("plotly")
    res = CliRunner().invoke(main, ["view", "clothesline", "--tension", "2", "-o",
                                    str(tmp_path / "c.html")])
    assert res.exit_code == 0, res.output
    res = CliRunner().invoke(main, ["generate", "--list"])
    assert "--tension: the same as --t" in res.output
