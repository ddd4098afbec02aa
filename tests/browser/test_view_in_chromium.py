"""The pages of ``tenseg view`` in headless Chromium: loaded, hovered, played, photographed.

Three pages of the regular 3-bar prism (bars 0-2, strings 0-8, 6 nodes):
the plain view, ``--modes 3`` and a saved simulation (``--simulation
run.npz``).  The tests of a page share
one load and run in order; each ends by checking that the page logged no
console error, raised no exception and asked nothing of the network.
Screenshots: ``build/browser/view_*.png``.
"""

from __future__ import annotations

import re

import numpy as np
import pytest

pytest.importorskip("plotly", reason="the interactive view needs plotly (tenseg[view])")
pytestmark = pytest.mark.browser

#: The prism's first bar, as its hover text (and label) writes it.
BAR0 = re.compile(r"bar 0 \('b0'\) \(n0–n3\): force -[\d.e+]+ N compression")

#: The numbers of a member's hover text.
NUMBERS = re.compile(r"force (?P<f>\S+) N.*force density σ (?P<sigma>\S+) N/m"
                     r".*length (?P<l>\S+) m, rest length (?P<l0>.+?)<br>"
                     r"stiffness κ (?P<kappa>.+)$")


def _moved(a, b) -> float:
    return float(np.abs(np.asarray(a, dtype=float) - np.asarray(b, dtype=float)).max())


# --------------------------------------------------------------------- tenseg view prism
@pytest.fixture(scope="module")
def view(tmp_path_factory, tenseg, open_page):
    path = tmp_path_factory.mktemp("view") / "view.html"
    tenseg("view", "prism", "-o", str(path))
    return open_page(path)


def test_the_view_loads_without_errors(view):
    view.check_clean()
    names = [view.evaluate(f"() => document.querySelector('.js-plotly-plot')._fullData[{i}].name")
             for i in range(5)]
    assert names == ["bars", "strings", "member midpoints", "nodes", "supports"]
    assert view.title() == "prism"
    # a still view: no frames, no buttons
    assert view.evaluate("() => document.querySelector('.js-plotly-plot')"
                         "._transitionData._frames.length") == 0
    assert view.page.locator("g.updatemenu-button").count() == 0


def test_every_member_and_node_has_a_hover_text(view):
    members = view.trace(2, "hovertext")
    assert len(members) == 12
    for k, text in enumerate(members):
        who = f"bar {k}" if k < 3 else f"string {k - 3}"
        assert text.startswith(f"<b>{who} ("), text
        assert re.search(r"force -?[\d.e+]+ N (compression|tension)<br>force density σ ", text)
        # force = sigma * length, each to 4 digits
        n = NUMBERS.search(text)
        assert n, text
        assert float(n["f"]) == pytest.approx(float(n["sigma"]) * float(n["l"]), rel=2e-3)
    assert BAR0.search(members[0].replace("<b>", "").replace("</b>", ""))
    # the lines carry the same text on each vertex (and the gap after it)
    assert view.trace(0, "hovertext")[:3] == [members[0]] * 3
    nodes = view.trace(3, "hovertext")
    assert [t.split("<br>")[0] for t in nodes] == [f"<b>node {i}</b> 'n{i}'" for i in range(6)]


def test_hovering_a_bar_shows_its_force(view):
    mid = [view.trace(2, axis)[0] for axis in "xyz"]  # the midpoint of bar 0
    points, label = view.hover(tuple(mid))
    assert points, "no hover event at the midpoint of bar 0"
    assert points[0]["text"].startswith("<b>bar 0 (")
    assert BAR0.search(label) and "stiffness κ" in label
    x, y, z = view.nodes()
    points, label = view.hover((x[4], y[4], z[4]))
    assert points and any("node 4" in p["text"] or "(n4–" in p["text"] or "–n4)" in p["text"]
                          for p in points), points
    view.check_clean()


def test_the_view_is_drawn(view, shots, red_pixels):
    png = view.screenshot(shots / "view_prism.png")
    red, spread = red_pixels(png)
    assert red > 500, "no bar drawn"
    assert spread > 10, "the picture is one colour"
    view.check_clean()


# --------------------------------------------------------------------- --modes 3
@pytest.fixture(scope="module")
def modes(tmp_path_factory, tenseg, open_page):
    path = tmp_path_factory.mktemp("modes") / "modes.html"
    tenseg("view", "prism", "--modes", "3", "-o", str(path))
    return open_page(path)


def test_the_mode_menu_lists_the_modes(modes):
    modes.check_clean()
    header = modes.page.locator("g.updatemenu-header")
    assert header.text_content().startswith("mode 1: ξ = ")
    header.click()  # opens the dropdown (drawn on the first opening)
    labels = modes.evaluate("() => Array.from(document.querySelectorAll("
                            "'g.updatemenu-dropdown-button')).map(e => e.textContent)")
    header.click()
    assert [t.split(":")[0] for t in labels] == ["mode 1", "mode 2", "mode 3"]
    assert all(re.search(r"ξ = [\d.e+]+ N/m$", t) for t in labels), labels
    buttons = modes.evaluate("() => Array.from(document.querySelectorAll("
                             "'g.updatemenu-button')).map(e => e.textContent)")
    assert buttons == ["▶ play all modes", "■ stop", "rest shape"]
    frames = modes.evaluate("() => document.querySelector('.js-plotly-plot')"
                            "._transitionData._frames.map(f => f.name)")
    assert len(frames) == 3 * 32 and frames[0] == "mode1-00" and frames[-1] == "mode3-31"


def test_clicking_a_mode_plays_it(modes, shots, red_pixels):
    rest = modes.nodes()
    modes.click_menu("mode 2:")
    modes.wait_for_frames(2)
    shown = modes.frames_shown()
    assert shown[:2] == ["mode2-00", "mode2-01"]
    assert "mode 2" in modes.title()
    assert _moved(modes.nodes(), rest) > 1e-3, "the nodes do not move"
    modes.click_menu("■ stop")
    modes.page.wait_for_timeout(50)
    stopped = len(modes.frames_shown())
    modes.page.wait_for_timeout(250)
    assert len(modes.frames_shown()) == stopped, "the animation goes on after stop"
    png = modes.screenshot(shots / "view_prism_mode2.png")
    assert red_pixels(png)[0] > 500
    # back to the rest shape (frame 0: sin 0 = 0), in single precision
    modes.click_menu("rest shape")
    modes.page.wait_for_function("() => window.__frames.slice(-1)[0] === 'mode1-00'",
                                 polling=50)
    modes.page.wait_for_timeout(100)
    assert _moved(modes.nodes(), rest) < 1e-6
    before = len(modes.frames_shown())
    modes.click_menu("▶ play all modes")
    modes.wait_for_frames(before + 2)
    assert modes.frames_shown()[before:before + 2] == ["mode1-00", "mode1-01"]
    modes.click_menu("■ stop")
    modes.check_clean()


# --------------------------------------------------------------------- --simulation run.npz
@pytest.fixture(scope="module")
def simulation(tmp_path_factory, tenseg, open_page):
    from tenseg.dynamics import RK4, rod_model, simulate
    from tenseg.topologies import GENERATORS

    folder = tmp_path_factory.mktemp("simulation")
    model = rod_model(GENERATORS["prism"]())
    run = simulate(model, (0.0, 0.2), model.perturbed_state(0.05), integrator=RK4(1e-4),
                   save_every=40, project=True)
    run.save(folder / "run.npz")
    tenseg("view", "prism", "--simulation", str(folder / "run.npz"),
           "-o", str(folder / "sim.html"))
    return open_page(folder / "sim.html"), run


def test_the_simulation_has_its_frames(simulation):
    page, run = simulation
    page.check_clean()
    frames = page.evaluate("() => document.querySelector('.js-plotly-plot')"
                           "._transitionData._frames.map(f => f.name)")
    assert len(frames) == run.n_saved == 51
    assert frames[:2] == ["t000", "t001"]
    steps = page.evaluate("() => document.querySelector('.js-plotly-plot')"
                          "._fullLayout.sliders[0].steps.length")
    assert steps == len(frames)
    # the page opens on the first saved state
    first = np.asarray(run.nodes)[0]
    assert _moved(page.nodes(), first) < 1e-12
    texts = page.trace(2, "hovertext")
    assert texts[0].startswith("<b>bar 0 (") and "at t = 0 s" in texts[0]
    assert "tension" in texts[3] and "N" in texts[3]


def test_playing_the_simulation_moves_the_nodes(simulation, shots, red_pixels):
    page, run = simulation
    start = page.nodes()
    page.click_menu("▶ play simulation")
    page.wait_for_frames(5)
    page.click_menu("■ pause")
    shown = page.frames_shown()
    assert shown[:3] == ["t000", "t001", "t002"]
    assert _moved(page.nodes(), start) > 1e-4, "the nodes do not move"
    assert re.search(r"t = [\d.]+ s", page.title())
    active = page.evaluate("() => document.querySelector('.js-plotly-plot')"
                           "._fullLayout.sliders[0].active")
    assert active >= 4
    # the frame shown is a saved state of the run, its motion from the first state perhaps
    # drawn larger (one factor for the whole run), in single precision
    page.page.wait_for_timeout(200)
    name = page.frames_shown()[-1]
    i = int(name[1:])
    base = np.asarray(run.nodes)[0]
    true = np.asarray(run.nodes)[i] - base
    drawn = np.asarray(page.nodes()) - base
    factor = float((drawn * true).sum() / (true * true).sum())
    assert factor >= 1.0 - 1e-6
    assert np.abs(drawn - factor * true).max() < 1e-5 * factor
    texts = page.trace(2, "hovertext")
    assert f"at t = {float(run.times[i]):.4g} s" in texts[0]
    png = page.screenshot(shots / "view_simulation.png")
    assert red_pixels(png)[0] > 500
    page.check_clean()
