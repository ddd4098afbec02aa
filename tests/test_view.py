"""The interactive HTML view: hover texts, colours, animated modes and simulations, offline."""

import re

import numpy as np
import pytest
from click.testing import CliRunner

pytest.importorskip("plotly", reason="the view needs plotly (pip install tenseg[view])")

from tenseg.cli import main
from tenseg.errors import OutputError, StructureError
from tenseg.report import analyze
from tenseg.statics.stability_check import stability
from tenseg.topologies import GENERATORS
from tenseg.view import modal_inputs, structure_figure, view_html, write_view
from tenseg.view.interactive import MODE_AMPLITUDE, MODE_FRAMES

# a <script>, <link>, <img> or <iframe> that loads something from the network
REMOTE = re.compile(r"<(?:script|link|img|iframe)\b[^>]*\b(?:src|href)\s*=\s*[\"']?(?:https?:)?//",
                    re.I)


@pytest.fixture(scope="module")
def prism():
    return GENERATORS["prism"]()


def _xyz(trace):
    return np.array([trace.x, trace.y, trace.z], dtype=float)


def test_members_carry_their_forces_on_hover_and_in_colour(prism):
    fig = structure_figure(prism, title="prism")
    bars, strings, mid, nodes, supports, bar_key, string_key = fig.data
    # the legend shows the kinds in their plain colours, grouped with the coloured lines
    assert (bar_key.line.color, bar_key.legendgroup, bars.showlegend) == ("#8b1a1a", "bars", False)
    assert string_key.legendgroup == strings.legendgroup == "strings"
    force = prism.force_density * prism.lengths
    # bar 0 joins n0 and n3 at sigma = -1 over 2.175 m: 2.175 N of compression
    assert mid.hovertext[0].startswith("<b>bar 0 ('b0')</b> (n0–n3): force -2.175 N compression")
    assert "force density σ -1 N/m" in mid.hovertext[0]
    assert "length 2.175 m" in mid.hovertext[0]
    assert "tension" in mid.hovertext[3] and "string 0 ('sb0')" in mid.hovertext[3]
    # the colour is the force, member by member, on a scale symmetric about zero
    np.testing.assert_allclose(mid.marker.color, force, rtol=1e-12)
    np.testing.assert_allclose(np.asarray(bars.line.color)[::3], force[:3], rtol=1e-12)
    np.testing.assert_allclose(np.asarray(strings.line.color)[::3], force[3:], rtol=1e-12)
    assert mid.marker.cmin == -mid.marker.cmax == -np.abs(force).max()
    assert bars.line.width > strings.line.width
    # each member is a segment from its first node to its second, then a gap
    P = _xyz(bars)
    np.testing.assert_array_equal(P[:, 0], prism.nodes[:, prism.bars[0, 0]])
    np.testing.assert_array_equal(P[:, 1], prism.nodes[:, prism.bars[0, 1]])
    assert np.isnan(P[:, 2]).all()
    np.testing.assert_allclose(_xyz(mid)[:, 0], prism.nodes[:, prism.bars[0]].mean(axis=1))
    assert nodes.hovertext[4].startswith("<b>node 4</b> 'n4'") and "supports: free" in \
        nodes.hovertext[4]
    assert len(supports.x) == 0


def test_force_density_colouring_and_plain_colours(prism):
    fig = structure_figure(prism, color_by="force_density")
    np.testing.assert_allclose(fig.data[2].marker.color, prism.force_density)
    plain = structure_figure(prism, color_by=None)
    assert plain.data[0].line.color == "#8b1a1a" and plain.data[1].line.color == "#1f5fbf"
    assert len(plain.data) == 5  # the lines are their own legend
    # without force densities the members are coloured by kind, and the page says why
    bare = prism.replace(force_density=None)
    fig = structure_figure(bare)
    assert fig.data[0].line.color == "#8b1a1a"
    assert "no force densities known" in fig.layout.title.subtitle.text
    assert "force not known" in fig.data[2].hovertext[0]


def test_axes_have_one_scale(prism):
    scene = structure_figure(prism).layout.scene
    spans = np.array([np.ptp(scene.xaxis.range), np.ptp(scene.yaxis.range),
                      np.ptp(scene.zaxis.range)])
    ratio = np.array([scene.aspectratio.x, scene.aspectratio.y, scene.aspectratio.z])
    np.testing.assert_allclose(ratio, spans / spans.max(), rtol=1e-12)
    lo = np.array([scene.xaxis.range[0], scene.yaxis.range[0], scene.zaxis.range[0]])
    assert (lo <= prism.nodes.min(axis=1)).all()


def test_planar_structures_lie_in_the_plane_seen_from_above():
    michell = GENERATORS["michell"]()
    fig = structure_figure(michell)
    assert np.all(np.asarray(fig.data[3].z) == 0)
    cam = fig.layout.scene.camera
    assert cam.projection.type == "orthographic" and (cam.eye.x, cam.eye.y) == (0, 0)
    # the supported nodes are marked, and say how they are held
    held = np.flatnonzero(michell.topology.supported_nodes)
    assert len(fig.data[4].x) == held.size
    assert "supports: fixed in x, y" in fig.data[4].hovertext[0]


def test_animated_modes_are_the_lowest_elastic_modes(prism):
    fig = structure_figure(prism, modes=3)
    assert len(fig.frames) == 3 * MODE_FRAMES
    sigma, kappa, loads, _ = modal_inputs(prism)
    report = analyze(prism)
    np.testing.assert_array_equal(sigma, report.force_density)
    np.testing.assert_array_equal(kappa, report.stiffness)
    st = stability(prism, k=3, force_density=sigma, stiffness=kappa, loads=loads)
    span = np.ptp(prism.nodes, axis=1).max()
    for i in range(3):
        # a quarter period: sin = 1, the largest displacement
        frame = fig.frames[i * MODE_FRAMES + MODE_FRAMES // 4]
        assert frame.name == f"mode{i + 1}-{MODE_FRAMES // 4:02d}"
        H = _xyz(frame.data[3]) - prism.nodes
        # frames are stored in single precision
        assert np.abs(H).max() == pytest.approx(MODE_AMPLITUDE * span, rel=1e-6)
        # parallel to the mode of K_E (a mode's sign is arbitrary); modes 2 and 3 are a
        # double eigenvalue, so only their common plane is fixed: test the first alone
        if i == 0:
            h = st.mode_shape(0).ravel()
            cos = abs(H.ravel() @ h) / np.linalg.norm(H) / np.linalg.norm(h)
            assert cos == pytest.approx(1.0, abs=1e-6)
        assert f"mode {i + 1}: ξ = {st.lowest_elastic_eigenvalues[i]:.4g} N/m" in \
            frame.layout.title.text
    # the rest frame of every mode is the structure itself
    np.testing.assert_allclose(_xyz(fig.frames[0].data[3]), prism.nodes, atol=1e-6)
    menu, buttons = fig.layout.updatemenus
    assert len(menu.buttons) == 3 and menu.buttons[1].method == "animate"
    played = list(menu.buttons[1].args[0])
    assert played == [f"mode2-{j:02d}" for j in range(MODE_FRAMES)] * (len(played) // MODE_FRAMES)
    assert buttons.buttons[0].label.endswith("play all modes")


def test_modes_from_a_result(prism):
    sigma, kappa, loads, _ = modal_inputs(prism)
    st = stability(prism, k=2, force_density=sigma, stiffness=kappa, loads=loads)
    fig = structure_figure(prism, modes=st)
    assert len(fig.frames) == 2 * MODE_FRAMES
    with pytest.raises(StructureError, match="modes of this structure"):
        structure_figure(GENERATORS["prism"](p=4), modes=st)


def test_a_report_gives_its_own_modes(prism, monkeypatch):
    """With an analysis report the view animates the modes of its stability test, and tests
    again (with the report's numbers) only for more modes than the report holds."""
    import importlib

    report = analyze(prism)
    held = report.results.stability
    module = importlib.import_module("tenseg.statics.stability_check")
    calls = []
    original = module._stability
    monkeypatch.setattr(module, "_stability", lambda *a, **k: calls.append(1) or original(*a, **k))
    fig = structure_figure(prism, modes=2, report=report)
    assert calls == [] and len(fig.frames) == 2 * MODE_FRAMES
    quarter = fig.frames[MODE_FRAMES // 4]  # sin = 1: the mode at its full amplitude
    H = _xyz(quarter.data[3]) - prism.nodes
    h = held.mode_shape(0)
    np.testing.assert_allclose(H, h * MODE_AMPLITUDE * np.ptp(prism.nodes, axis=1).max()
                               / np.abs(h).max(), atol=1e-6)
    more = held.lowest_elastic_eigenvalues.size + 1
    fig = structure_figure(prism, modes=more, report=report)
    assert calls == [1] and len(fig.frames) == more * MODE_FRAMES


@pytest.fixture(scope="module")
def run():
    from tenseg.dynamics import RK4, rod_model, simulate

    s = GENERATORS["class1-prism"]()
    model = rod_model(s)
    return s, simulate(model, 0.05, model.perturbed_state(0.02), integrator=RK4(1e-4))


def test_animated_simulation_follows_the_node_history(run):
    s, result = run
    fig = structure_figure(s, simulation=result, max_frames=40, magnify=1.0)
    assert len(fig.frames) == 40 < result.n_saved
    last = fig.frames[-1]
    np.testing.assert_allclose(_xyz(last.data[3]), result.nodes[-1], rtol=1e-6, atol=1e-7)
    # by default the motion is drawn as SimulationResult.plot(kind="nodes") draws it, about
    # the first frame, and the title says by how much
    from tenseg.dynamics.result import motion_magnification

    shown = structure_figure(s, simulation=result, max_frames=40)
    picks = np.linspace(0, result.n_saved - 1, 40).round().astype(int)
    mag = motion_magnification(result.nodes[picks])
    assert mag > 1
    base = result.nodes[0]
    np.testing.assert_allclose(_xyz(shown.frames[-1].data[3]),
                               base + mag * (result.nodes[-1] - base), rtol=1e-6, atol=1e-6)
    assert f"(motion × {mag:.3g})" in shown.frames[-1].layout.title.text
    # the strings are coloured by their tension at that time, and hover shows it
    np.testing.assert_allclose(np.asarray(last.data[1].line.color)[::3], result.tensions[-1])
    k = s.n_bars
    assert f"at t = {result.times[-1]:.4g} s" in last.data[2].hovertext[k]
    assert f"tension {result.tensions[-1, 0]:.4g} N" in last.data[2].hovertext[k]
    slider = fig.layout.sliders[0]
    assert len(slider.steps) == 40 and list(slider.steps[-1].args[0]) == [last.name]
    # the scene holds every frame
    lo = np.array([fig.layout.scene.xaxis.range[0], fig.layout.scene.yaxis.range[0],
                   fig.layout.scene.zaxis.range[0]])
    assert (lo <= result.nodes.min(axis=(0, 2))).all()


def test_simulation_of_another_structure_is_refused(run, prism):
    _, result = run
    with pytest.raises(StructureError, match="simulate this structure"):
        structure_figure(prism, simulation=result)
    with pytest.raises(StructureError, match="SimulationResult"):
        structure_figure(prism, simulation=np.zeros((3, 3, 6)))


@pytest.mark.parametrize(("kwargs", "match"), [
    ({"color_by": "colour"}, "color_by must be"),
    ({"modes": 0}, "at least 1"),
    ({"modes": "3"}, "number of modes"),
    ({"modes": True}, "number of modes"),
    ({"max_frames": 1}, "max_frames"),
    ({"force_density": [1.0, 2.0]}, r"expected \(12,\)"),
    ({"force_density": [np.nan] * 12}, "bar 0"),
])
def test_bad_options_name_themselves(prism, kwargs, match):
    with pytest.raises(StructureError, match=match):
        structure_figure(prism, **kwargs)


def test_the_page_opens_offline(prism, tmp_path):
    html = view_html(prism, modes=1, title="prism <p=3>")
    assert html.lower().startswith("<!doctype html>")
    assert "prism &lt;p=3&gt;" in html or "prism \\u003cp=3\\u003e" in html
    assert not REMOTE.search(html), REMOTE.search(html).group(0)
    assert "plotly" in html.lower() and len(html) > 1_000_000  # plotly.js is inside
    # hover texts and frames are in the page
    assert "(n0\\u2013n3): force -2.175 N compression" in html  # JSON escapes the dash
    assert '"name":"mode1-00"' in html.replace(" ", "")
    path = write_view(prism, tmp_path / "p.html")
    assert path.read_text(encoding="utf-8").count("Plotly.newPlot") == 1
    with pytest.raises(OutputError, match="does not exist"):
        write_view(prism, tmp_path / "missing" / "p.html")


def test_cli_writes_the_view(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    runner = CliRunner()
    res = runner.invoke(main, ["view", "prism", "--p", "4", "--modes", "2"])
    assert res.exit_code == 0, res.output
    assert "wrote prism_p_4.html" in res.output
    text = (tmp_path / "prism_p_4.html").read_text(encoding="utf-8")
    assert "mode2-00" in text and "bar 3" in text
    res = runner.invoke(main, ["view", "class1-prism", "--simulate", "--t", "0.002", "--dt",
                               "1e-4", "-o", "sim.html", "--color-by", "kind"])
    assert res.exit_code == 0, res.output
    page = (tmp_path / "sim.html").read_text(encoding="utf-8")
    assert "t000" in page
    # the motion of 1e-4 of the size is drawn larger, and the page says by how much
    assert "times larger" in page and "(motion \\u00d7" in page
    res = runner.invoke(main, ["view", "class1-prism", "--simulate", "--t", "0.002", "--dt",
                               "1e-4", "-o", "sim1.html", "--magnify", "1"])
    assert res.exit_code == 0, res.output
    assert "times larger" not in (tmp_path / "sim1.html").read_text(encoding="utf-8")


@pytest.mark.parametrize(("args", "match"), [
    (["prism", "--modes", "x"], "--modes expects an integer"),
    (["prism", "--modes", "0"], "--modes must be"),
    (["prism", "--color-by", "red"], "--color-by must be one of"),
    (["prism", "--perturb", "0.1"], "give --simulate"),
    (["prism", "--simulate", "--t", "-1"], "--t must be"),
    (["prism", "--simulate", "2"], "--simulate takes no value; give the simulated time as --t 2"),
    (["prism", "--t", "2"], "give --simulate as well"),
    (["prism", "--simulate", "--magnify", "0"], "--magnify must be"),
    (["prism", "--simulate", "--t", "1", "--dt", "1e-9"], "more than"),
    (["tower", "--simulate", "--t", "0.01"], "class 2"),
    (["prism", "--color-by", "none"], "--color-by must be one of kind, force, force-density"),
    (["prism", "--prestress-level", "0"], "--prestress-level must be a positive"),
    (["prism", "--q", "3"], "prism has no parameter --q"),
    (["nowhere"], "neither a file nor a built-in"),
    (["prism", "-o", "no/such/folder/v.html"], "does not exist"),
    (["prism", "-o"], "requires an argument"),
])
def test_cli_errors_are_one_line(tmp_path, monkeypatch, args, match):
    monkeypatch.chdir(tmp_path)
    res = CliRunner().invoke(main, ["view", *args])
    assert res.exit_code == 2, res.output
    lines = res.output.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: ") and re.search(match, lines[0])
    assert "Traceback" not in res.output


# the page in a real browser (hover, buttons, animations): tests/browser/


def test_large_structures_get_fewer_frames():
    from tenseg.view.interactive import MAX_FRAME_POINTS

    tower = GENERATORS["tower"](n=300)
    fig = structure_figure(tower, modes=2)
    per_mode = len(fig.frames) // 2
    points = 3 * tower.n_members + 2 * tower.n_nodes
    assert 8 <= per_mode < MODE_FRAMES and per_mode % 4 == 0
    assert 2 * per_mode * points <= MAX_FRAME_POINTS
    # a period lasts as long as with the full count of frames
    duration = fig.layout.updatemenus[0].buttons[0].args[1]["frame"]["duration"]
    assert duration * per_mode == pytest.approx(40 * MODE_FRAMES)


def test_hover_texts_never_print_minus_zero():
    """The loaded T-Bar's unloaded bars have sigma = -0.0: the hover says 0."""
    from tenseg.view import view_html

    page = view_html(GENERATORS["tbar"]())
    assert "force -0 N" not in page and "\u03c3 -0 " not in page
    assert "force 0 N" in page


def test_view_simulate_has_the_wall_clock_guard_of_simulate(tmp_path, monkeypatch):
    import tenseg.cli.simulate as dcli
    from tenseg.cli import main

    monkeypatch.setattr(dcli, "MAX_WALL_S", 1e-9)
    monkeypatch.chdir(tmp_path)
    res = CliRunner().invoke(main, ["view", "prism", "--simulate", "--t", "0.01", "-o", "v.html"])
    lines = [ln for ln in res.output.splitlines() if not ln.startswith("assumed:")]
    assert res.exit_code == 2 and len(lines) == 1, res.output
    assert lines[0].startswith("error: simulation stopped") and "wall-clock guard" in lines[0]
    assert not (tmp_path / "v.html").exists()
