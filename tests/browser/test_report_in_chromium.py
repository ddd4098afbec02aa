"""The page of ``tenseg analyze prism --report r.html`` in headless Chromium.

The report embeds the interactive view drawn with the report's numbers
(the force densities and stiffnesses of its members table) and animates the
lowest mode; without plotly it shows the still picture and one
line naming the extra.  Screenshots: ``build/browser/report_*.png``.
"""

from __future__ import annotations

import numpy as np
import pytest

pytestmark = pytest.mark.browser
pytest.importorskip("matplotlib", reason="the report's pictures are drawn with matplotlib")


@pytest.fixture(scope="module")
def report(tmp_path_factory, tenseg, open_page):
    pytest.importorskip("plotly", reason="the report's interactive view needs plotly")
    path = tmp_path_factory.mktemp("report") / "r.html"
    tenseg("analyze", "prism", "--report", str(path))
    return open_page(path)


def test_the_report_loads_without_errors(report):
    report.check_clean()
    assert report.title() == "prism"
    text = report.evaluate("() => document.body.innerText")
    assert "tenseg view prism --modes 6" in text and "TARGET" not in text
    # on screen the interactive view, the still picture only on paper
    shown = report.evaluate("""() => [document.querySelector('.interactive'),
        document.querySelector('.figures.still')].map(e => getComputedStyle(e).display)""")
    assert shown[0] != "none" and shown[1] == "none"
    assert report.page.locator("#no-plotly").count() == 0


def _table(report):
    """The members table of the page: one list of cell texts per member."""
    return report.evaluate("""() => Array.from(document.querySelectorAll(
        'h2#members + div.scroll tr')).slice(1).map(
            r => Array.from(r.cells).map(c => c.textContent))""")


def test_the_report_view_hovers_with_the_reports_numbers(report):
    texts = report.trace(2, "hovertext")
    rows = _table(report)
    assert len(texts) == len(rows) == 12
    # each member's hover text gives the numbers of its row: length, sigma, force, stiffness
    # (the stiffness the report used, and the rest length it implies by (2.7))
    for text, (k, member, _, length, sigma, force, kappa, state) in zip(texts, rows,
                                                                        strict=True):
        assert text.startswith(f"<b>{member.split(' (')[0]} (")
        assert f"force {force} N {state}<br>force density σ {sigma} N/m" in text, (text, k)
        assert f"length {length} m, rest length " in text and "not known" not in text
        assert text.endswith(f"stiffness κ {kappa} N/m")
    mid = [report.trace(2, axis)[0] for axis in "xyz"]
    points, label = report.hover(tuple(mid))
    assert points and points[0]["text"].startswith("<b>bar 0 (")
    force, kappa = rows[0][5], rows[0][6]
    assert f"bar 0 ('b0') (n0–n3): force {force} N compression" in label
    assert f"stiffness κ {kappa} N/m" in label
    report.check_clean()


def test_the_report_plays_the_lowest_mode(report):
    rest = report.nodes()
    header = report.page.locator("g.updatemenu-header")
    assert header.text_content().startswith("mode 1: ξ = ")
    report.click_menu("▶ play all modes")
    report.wait_for_frames(4)
    report.click_menu("■ stop")
    assert report.frames_shown()[:2] == ["mode1-00", "mode1-01"]
    moved = np.abs(np.asarray(report.nodes()) - np.asarray(rest)).max()
    assert moved > 1e-3, "the nodes do not move"
    report.click_menu("rest shape")
    report.page.wait_for_function("() => window.__frames.slice(-1)[0] === 'mode1-00'",
                                  polling=50)
    report.check_clean()


def test_the_report_is_drawn(report, shots, red_pixels):
    import matplotlib.image as mpimg

    report.page.evaluate("() => window.scrollTo(0, 0)")
    first = report.screenshot(shots / "report_prism_top.png")
    im = (mpimg.imread(first)[..., :3] * 255).astype(int)
    green = np.abs(im - [231, 245, 234]).sum(axis=2) < 12
    assert green.sum() > 20_000, "no verdict box"
    assert red_pixels(first)[0] > 300, "no structure drawn"
    report.screenshot(shots / "report_prism.png", full_page=True)
    report.check_clean()


def test_without_plotly_the_report_shows_the_still_picture(tmp_path, monkeypatch, open_page,
                                                           shots, red_pixels):
    import sys

    from tenseg.report import analyze
    from tenseg.topologies import GENERATORS
    from tenseg.view.page import NO_PLOTLY, write_report

    # an install without the view extra: import plotly fails
    for name in [m for m in sys.modules if m == "plotly" or m.startswith("plotly.")]:
        monkeypatch.setitem(sys.modules, name, None)
    monkeypatch.setitem(sys.modules, "plotly", None)
    s = GENERATORS["prism"](p=5)
    write_report(s, analyze(s, name="prism --p 5"), tmp_path / "r.html")
    page = open_page(tmp_path / "r.html", figure=False)
    page.check_clean()
    text = page.evaluate("() => document.body.innerText")
    assert f"{NO_PLOTLY}." in text and 'pip install "tenseg[view]"' in text
    assert "tenseg view prism --p 5 --modes 6" in text
    assert page.evaluate("() => getComputedStyle(document.querySelector('.figures.still'))"
                         ".display") != "none"
    png = page.screenshot(shots / "report_no_plotly_top.png")
    assert red_pixels(png)[0] > 300, "no still picture"
