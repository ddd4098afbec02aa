"""tenseg analyze and tenseg.report.analyze: which numbers the verdicts use, and what they say.

Every test states the number it expects and why: the force densities exactly as
given, the sign conditions of DESIGN.md (strings sigma >= 0, bars sigma < 0),
the stiffness the report names, the reactions rho = -(F + W) at the supports
(Sec. 2.6.1), the linearised response K h = w (Sec. 2.5.4).
"""

import json
import re

import numpy as np
import pytest
from click.testing import CliRunner

import tenseg
from tenseg.cli import main
from tenseg.errors import StaticsError, StructureError
from tenseg.geometry import geometry_warnings, segment_distances
from tenseg.report import DEFAULT_STIFFNESS_RATIO, analyze
from tenseg.results import format_number as _fmt
from tenseg.statics import static_displacements, support_reactions
from tenseg.topologies import GENERATORS, planar_cross, regular_prism, tbar

ROUND = 1e-12  # sums of a few O(1) products: rounding only
NEGATIVE_ZERO = re.compile(r"(?<![\w.])-0(?![\w.])")


@pytest.fixture
def runner():
    return CliRunner()


def _pinned_prism(stiff=True):
    """The prism on three pins at its bottom ring, 1 N down on each top node."""
    s = regular_prism()
    if stiff:
        s = s.with_stiffness(bars=1e4, strings=1e3)
    s = s.with_supports([(0, "xyz"), (1, "xyz"), (2, "xyz")])
    W = np.zeros((3, 6))
    W[2, 3:] = -1.0
    return s.with_loads(W), W


# ------------------------------------------------------------- force densities and signs
def test_the_given_force_densities_are_used_as_given():
    s = regular_prism()
    r = analyze(s)
    np.testing.assert_array_equal(r.force_density, s.force_density)
    assert r.prestress_used == "given" and r.sign_status == "strict"
    # no stiffness: kappa = 10 max|sigma| for every member, and the report says so
    peak = np.abs(s.force_density).max()
    np.testing.assert_array_equal(r.stiffness, DEFAULT_STIFFNESS_RATIO * peak)
    assert r.stiffness_used == "default" and "10 x the largest |sigma|" in r.stiffness_source
    assert "scaled" not in r.force_density_source


def test_strings_that_push_are_named_and_not_stable():
    """The prism's self-stress with the sign flipped is in equilibrium, but every string pushes."""
    s = regular_prism()
    flipped = s.with_force_density(-np.asarray(s.force_density))
    r = analyze(flipped, name="flipped")
    assert r.prestress_status == "not_run"  # the given ones are analysed, without the LP
    assert analyze(flipped, prestress="lp").prestress_feasible  # it finds the right one
    assert r.prestress_used == "given"  # ... but the verdict is about the given one
    assert r.sign_status == "violated"
    assert r.compressed_strings == tuple(s.member_label(k) for k in range(3, 12))
    assert r.tensioned_bars == tuple(s.member_label(k) for k in range(3))
    assert r.stable is False
    assert r.verdict.startswith("not a tensegrity prestress: 9 string(s) push")
    assert r.equilibrium_residual < ROUND  # still an equilibrium: the signs are the problem
    text = r.to_text()
    assert "VIOLATED" in text and "PUSHES (string)" in text
    data = json.loads(r.to_json())
    assert data["sign_status"] == "violated" and len(data["compressed_strings"]) == 9


def test_the_lp_prestress_on_request(runner):
    s = regular_prism().with_force_density(-np.asarray(regular_prism().force_density))
    r = analyze(s, prestress="lp")
    assert r.prestress_used == "lp" and r.sign_status == "strict" and r.stable
    assert any("own force densities are not used" in n for n in r.notes)
    with pytest.raises(StructureError, match="prestress must be 'given' or 'lp'"):
        analyze(s, prestress="auto")


def test_prestress_given_needs_force_densities(runner, tmp_path):
    path = tmp_path / "bare.json"
    tenseg.save(planar_cross().replace(force_density=None), path)
    with pytest.raises(StructureError, match="--prestress lp"):
        analyze(tenseg.load(path), prestress="given")
    res = runner.invoke(main, ["analyze", str(path), "--prestress", "given"])
    assert res.exit_code == 2
    assert res.output.count("\n") == 1 and res.output.startswith("error: ")
    out = json.loads(runner.invoke(main, ["analyze", str(path), "--json"]).output)
    assert out["prestress_used"] == "lp"


def test_loaded_tbar_names_its_slack_strings_and_prints_no_negative_zero():
    """The loaded T-Bar (book line 1580): strings and radial bars carry nothing."""
    s = tbar()
    r = analyze(s, name="tbar")
    assert r.sign_status == "slack"
    assert r.slack_strings == tuple(s.member_label(k) for k in range(4, 8))
    assert r.unloaded_bars == (s.member_label(0), s.member_label(1))
    text = r.to_text()
    assert NEGATIVE_ZERO.search(text) is None, text
    assert "in tension" not in text.split("Members")[0]
    assert "slack" in text
    assert _fmt(-0.0) == "0" and _fmt(0.0) == "0" and _fmt(-1e-3) == "-0.001"


def test_stiffness_option_fills_the_members_without_one(runner):
    r = analyze(regular_prism(), stiffness=250.0)
    assert r.stiffness == (250.0,) * 12 and r.stiffness_used == "option"
    given = regular_prism().with_stiffness(bars=1e4, strings=1e3)
    r = analyze(given, stiffness=250.0)
    assert r.stiffness_used == "given" and r.stiffness[0] == 1e4
    assert any("250 N/m is not used" in n for n in r.notes)
    for bad in (0.0, -1.0, float("nan"), float("inf")):
        with pytest.raises(StructureError, match="stiffness must be a positive number"):
            analyze(regular_prism(), stiffness=bad)
    res = runner.invoke(main, ["analyze", "prism", "--stiffness", "abc"])
    assert res.exit_code == 2 and "--stiffness expects a number; got 'abc'" in res.output
    res = runner.invoke(main, ["analyze", "prism", "--stiffness", "-1"])
    assert res.exit_code == 2 and "--stiffness must be a positive finite number" in res.output
    # the Example 2.11 identity: the cross's lowest elastic eigenvalue is 2 (kappa_S - gamma)
    out = json.loads(runner.invoke(main, ["analyze", "cross", "--stiffness", "7",
                                          "--json"]).output)
    assert out["lowest_elastic_eigenvalues"][0] == pytest.approx(2 * (7 - 1), rel=1e-12)


# ------------------------------------------------------------------------------ loads
def test_loads_on_a_prestressed_structure_give_displacements_reactions_and_forces():
    s, W = _pinned_prism()
    r = analyze(s, name="pinned")
    assert r.load_case == "increment"
    d = static_displacements(s)
    np.testing.assert_allclose(r.displacements, d.displacements, atol=ROUND)
    norms = np.linalg.norm(d.displacements, axis=0)
    assert r.max_displacement == pytest.approx(norms.max(), rel=1e-12)
    # member forces: prestress sigma l plus the increments kappa delta l
    np.testing.assert_allclose(r.member_forces, s.force_density * s.lengths
                               + d.member_force_changes, atol=ROUND)
    # the pins carry the loads: total reaction + total load = 0
    np.testing.assert_allclose(np.asarray(r.reactions).sum(axis=1) + W.sum(axis=1), 0,
                               atol=1e-10)
    assert np.all(np.asarray(r.reactions)[:, 3:] == 0)
    data = json.loads(r.to_json())
    assert data["load_case"] == "increment" and len(data["displacements"]) == 3
    text = r.to_text()
    assert "Loads (Secs. 2.5.4 and 2.6)" in text and "R_z (N)" in text
    assert "largest displacement" in text


def test_loads_carried_by_the_force_densities():
    """The loaded cross pinned at nodes 0 and 2 (test_equilibrium): sigma balances the load."""
    s = planar_cross().with_supports([(0, "xy"), (2, "y")])
    W = np.zeros((2, 4))
    W[1, 1] = -1.0
    sigma = np.array([-0.75, -1.0, 0.5, 0.5, 1.0, 1.0])
    s = s.with_force_density(sigma).with_loads(W).with_stiffness(bars=100.0, strings=100.0)
    r = analyze(s)
    assert r.load_case == "carried"
    np.testing.assert_allclose(r.member_forces, sigma * s.lengths, atol=ROUND)
    np.testing.assert_allclose(r.reactions, support_reactions(s), atol=ROUND)
    # rho = -(F + W) at the fixed coordinates, with F = -N C^T Sigma C
    F = -(s.nodes @ s.C.T.toarray() @ np.diag(sigma) @ s.C.toarray())
    np.testing.assert_allclose(np.asarray(r.reactions)[s.supports], -(F + W)[s.supports],
                               atol=ROUND)
    assert "already carry the loads" in r.displacement_message


def test_support_reactions_refuse_force_densities_that_do_not_carry_the_loads():
    s, _ = _pinned_prism()
    with pytest.raises(StaticsError, match=r"node 3 \('n3'\) is out of balance by 1 N along z.*"
                                           r"static_displacements"):
        support_reactions(s)
    # what they used to return: -W at the fixed coordinates only, i.e. zero here
    np.testing.assert_allclose(support_reactions(s, rtol=None), 0, atol=ROUND)


def test_cli_shows_the_loaded_structure(runner, tmp_path):
    s, _ = _pinned_prism()
    path = tmp_path / "pinned.json"
    tenseg.save(s, path)
    out = json.loads(runner.invoke(main, ["analyze", str(path), "--json"]).output)
    assert out["load_case"] == "increment"
    assert out["max_displacement"] == pytest.approx(
        float(np.linalg.norm(static_displacements(s).displacements, axis=0).max()), rel=1e-9)
    assert out["reactions"][2][:3] == pytest.approx([1.0, 1.0, 1.0], rel=1e-9)
    text = runner.invoke(main, ["analyze", str(path)]).output
    assert "total reaction        (0, 0, 3) N" in text


# --------------------------------------------------------------------- geometry warnings
def test_bars_that_cross_are_flagged():
    w = geometry_warnings(regular_prism(2))
    assert [x.kind for x in w] == ["intersecting bars"] and w[0].members == (0, 1)
    r = analyze(regular_prism(2), name="prism --p 2")
    assert r.warnings[0].kind == "intersecting bars"
    assert "pass through each other" in r.to_text()
    assert json.loads(r.to_json())["warnings"][0]["kind"] == "intersecting bars"


def test_coincident_isolated_and_separate_parts():
    s = regular_prism()
    N = np.concatenate([s.nodes, s.nodes + 5.0, s.nodes[:, :1], np.full((3, 1), 9.0)], axis=1)
    two = tenseg.Structure(N, bars=np.concatenate([s.bars, s.bars + 6]),
                           strings=np.concatenate([s.strings, s.strings + 6]))
    kinds = {w.kind: w for w in geometry_warnings(two)}
    assert set(kinds) == {"coincident nodes", "isolated nodes", "disconnected parts"}
    assert kinds["coincident nodes"].nodes == (0, 12)
    assert kinds["isolated nodes"].nodes == (12, 13)
    assert kinds["disconnected parts"].nodes == tuple(range(6, 12))
    r = analyze(two)
    # 2 x 6 rigid motions of the parts less the 6 of the whole = 6 internal mechanisms, plus
    # the 2 internal ones of the prisms; the isolated nodes' 6 coordinates counted apart
    assert r.isolated_node_count == 2
    assert r.mechanism_count == r.rigid_mode_count + r.internal_mechanism_count + 6
    assert r.internal_mechanism_count == 6 + 2


def test_supports_join_parts_through_the_ground():
    """Two separate rods, each pinned to the ground, are one structure with the ground."""
    N = np.array([[0.0, 1.0, 3.0, 4.0], [0.0, 0.0, 0.0, 0.0]])
    s = tenseg.Structure(N, bars=[[0, 1], [2, 3]], supports={0: "xy", 2: "xy"})
    assert geometry_warnings(s) == ()
    free = tenseg.Structure(N, bars=[[0, 1], [2, 3]])
    assert [w.kind for w in geometry_warnings(free)] == ["disconnected parts"]


def _point_segment(X, A, B):
    u = B - A
    s = np.clip(np.einsum("ij,ij->j", X - A, u) / np.einsum("ij,ij->j", u, u), 0.0, 1.0)
    return np.linalg.norm(X - A - s * u, axis=0)


def test_segment_distances_against_the_case_analysis():
    """The minimum over the square [0, 1]^2 is at the interior critical point or on an edge,
    where it is a point-to-segment distance: an independent exact reference."""
    rng = np.random.default_rng(7)
    P0, P1, Q0, Q1 = (rng.standard_normal((3, 500)) for _ in range(4))
    Q1[:, :50] = Q0[:, :50] + 0.7 * (P1 - P0)[:, :50]  # parallel pairs: no interior point
    edges = np.min([_point_segment(P0, Q0, Q1), _point_segment(P1, Q0, Q1),
                    _point_segment(Q0, P0, P1), _point_segment(Q1, P0, P1)], axis=0)
    u, v, w = P1 - P0, Q1 - Q0, P0 - Q0
    M = np.stack([np.stack([np.einsum("ij,ij->j", u, u), -np.einsum("ij,ij->j", u, v)], -1),
                  np.stack([-np.einsum("ij,ij->j", u, v), np.einsum("ij,ij->j", v, v)], -1)],
                 -2)
    rhs = np.stack([-np.einsum("ij,ij->j", u, w), np.einsum("ij,ij->j", v, w)], -1)
    exact = edges.copy()
    ok = np.abs(np.linalg.det(M)) > 1e-9
    st = np.linalg.solve(M[ok], rhs[ok][..., None])[..., 0]
    inside = np.all((st > 0) & (st < 1), axis=1)
    idx = np.flatnonzero(ok)[inside]
    s, t_ = st[inside, 0], st[inside, 1]
    exact[idx] = np.linalg.norm(w[:, idx] + s * u[:, idx] - t_ * v[:, idx], axis=0)
    np.testing.assert_allclose(segment_distances(P0, P1, Q0, Q1), exact, rtol=1e-9,
                               atol=1e-12)
    assert inside.sum() > 50  # both cases are exercised


@pytest.mark.parametrize("name", sorted(GENERATORS))
def test_the_generators_have_no_geometry_warnings(name):
    assert geometry_warnings(GENERATORS[name]()) == ()


# -------------------------------------------------------------------- names and the CLI
def test_one_name_per_generator_with_the_old_names_as_aliases(runner):
    assert GENERATORS["tower"] is GENERATORS["prism-tower"]
    assert GENERATORS["tower"].func is tenseg.topologies.prism_tower
    for alias, name in (("cross", "planar-cross"), ("ball", "six-bar-ball"),
                        ("prism", "regular-prism"), ("simple", "simple-planar")):
        assert GENERATORS[alias].func.__name__ == name.replace("-", "_")
        assert alias in GENERATORS and alias not in list(GENERATORS)
    listing = runner.invoke(main, ["generate", "--list"]).output
    assert "prism-tower (also: tower):" in listing and "--r: the same as --rb" in listing
    # --r for the prism as for the towers and plates: both radii
    a = json.loads(runner.invoke(main, ["generate", "prism", "--r", "2"]).output)
    assert np.hypot(*np.array(a["nodes"])[0, :2]) == pytest.approx(2.0, rel=1e-14)


def test_the_json_name_is_the_command_line(runner):
    out = json.loads(runner.invoke(main, ["analyze", "prism", "--diagonal", "--p", "4",
                                          "--json"]).output)
    assert out["name"] == "prism --diagonal --p 4"


def test_help_lists_the_builtins_and_units(runner):
    for cmd in ("analyze", "draw", "generate", "simulate"):
        text = runner.invoke(main, [cmd, "--help"]).output
        assert "Built-in structures" in text, cmd
        assert "regular-prism (also prism): --p --rb --rt" in text, cmd
    text = runner.invoke(main, ["analyze", "--help"]).output
    assert "--stiffness KAPPA" in text and "(N/m" in text and "--prestress [given|lp]" in text
    assert "SI units" in runner.invoke(main, ["--help"]).output


def test_an_output_without_a_known_extension_speaks_of_the_command_line(runner, tmp_path):
    res = runner.invoke(main, ["generate", "prism", "-o", str(tmp_path / "p.txt")])
    assert res.exit_code == 2 and "format=" not in res.output
    assert "give the file a .json, .yaml, .yml or .mat extension" in res.output


def test_debug_shows_the_traceback(runner):
    res = runner.invoke(main, ["analyze", "no-such-thing"])
    assert res.exit_code == 2 and res.output.startswith("error: ") and res.exception is not None
    assert isinstance(res.exception, SystemExit)
    res = runner.invoke(main, ["--debug", "analyze", "no-such-thing"])
    assert isinstance(res.exception, StructureError)


def test_progress_stages_in_order():
    seen = []
    analyze(regular_prism(), progress=seen.append, prestress="lp")
    assert seen == ["geometry", "self-stress", "prestress", "stiffness", "modes", "stability",
                    "loads"]
    seen.clear()
    analyze(regular_prism(), progress=seen.append)  # its own force densities: no LP
    assert seen == ["geometry", "self-stress", "stiffness", "modes", "stability", "loads"]


def test_report_page_and_its_errors(runner, tmp_path):
    pytest.importorskip("plotly")
    page = tmp_path / "prism.html"
    res = runner.invoke(main, ["analyze", "prism", "--report", str(page)])
    assert res.exit_code == 0, res.output
    assert page.stat().st_size > 1000 and "<html" in page.read_text()[:2000].lower()
    res = runner.invoke(main, ["analyze", "prism", "--report",
                               str(tmp_path / "missing" / "x.html")])
    assert res.exit_code == 2 and res.output.strip().splitlines()[-1].startswith("error: ")


def test_geometry_warning_plot_marks_its_members_and_nodes():
    """A warning carries its structure: .plot() marks the bars that cross, in red."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from tenseg import geometry_warnings
    from tenseg.topologies import regular_prism

    (w,) = geometry_warnings(regular_prism(2))
    assert "structure" not in w.to_dict()
    ax = w.plot()
    marked = [ln for ln in ax.get_lines() if ln.get_color() == "#d62728"]
    assert len(marked) == 2  # bars 0 and 1
    plt.close(ax.figure)


# --------------------------------------------------------------------------- the LP's turn
@pytest.mark.parametrize("name", ["prism", "tower", "tbar", "plate"])
def test_the_lp_runs_only_when_asked_for_or_without_force_densities(name, monkeypatch):
    """Issue 21: the structure's own force densities are analysed without the prestress LP
    (its fields say "not_run", no verdict and no margin); without any, or asked for, the LP
    runs and its report is the one it always was."""
    from tenseg.report import analysis

    s = GENERATORS[name]()
    calls = []
    real = analysis.run_prestress
    monkeypatch.setattr(analysis, "run_prestress",
                        lambda *a, **k: calls.append(1) or real(*a, **k))
    given = analyze(s)
    assert not calls and given.results.prestress is None
    assert (given.prestress_status, given.prestress_feasible, given.prestress_margin) == \
        ("not_run", None, None)
    d = json.loads(given.to_json())
    assert d["prestress_feasible"] is None and d["prestress_margin"] is None
    assert d["null_reasons"]["prestress_feasible"].startswith("not run: the structure's own")
    asked = analyze(s, prestress="lp")
    assert calls and asked.prestress_status in ("feasible", "not_strictly_feasible")
    # without force densities the LP runs by itself: the same report as asking for it
    bare = s.replace(force_density=None)
    assert analyze(bare).to_json() == analyze(bare, prestress="lp").to_json()
    assert analyze(bare).prestress_used in ("lp", "none")
