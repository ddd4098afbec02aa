"""The HTML analysis report: self-contained, complete, and written for a newcomer."""

import base64
import dataclasses
import re

import numpy as np
import pytest

from tenseg.errors import OutputError, StructureError
from tenseg.report import AnalysisReport, analyze
from tenseg.topologies import GENERATORS
from tenseg.view.page import report_html, write_report
from tenseg.view.screenshot import find_chromium, screenshot

pytest.importorskip("matplotlib", reason="the report's pictures are drawn with matplotlib")

# anything the page would fetch: src/href to another site, CSS imports or urls
REMOTE = re.compile(r"(?:src|href)\s*=\s*[\"']?(?:https?:)?//|@import|url\(", re.I)


@pytest.fixture(scope="module")
def prism_page():
    s = GENERATORS["prism"]()
    report = analyze(s, name="prism")
    return s, report, report_html(s, report)


def _images(page):
    return re.findall(r'src="data:image/png;base64,([A-Za-z0-9+/=]+)"', page)


def test_the_page_is_self_contained(prism_page):
    _, _, page = prism_page
    assert page.startswith("<!DOCTYPE html>") and page.rstrip().endswith("</html>")
    assert not REMOTE.search(page)
    assert "<script" not in page
    # the structure and its lowest mode, as inline PNG pictures
    images = _images(page)
    assert len(images) == 2
    for data in images:
        assert base64.b64decode(data)[:8] == b"\x89PNG\r\n\x1a\n"


def test_the_page_has_every_section_with_the_numbers(prism_page):
    s, report, page = prism_page
    for heading in ("The structure", "Counts", "Prestress", "Members",
                    "Stiffness and the lowest modes", "Glossary"):
        assert re.search(rf'<h2 id="\w+">{heading}</h2>', page)
    # the verdict in words, first and last
    assert page.count("Stable.") == 1 and "Verdict: stable." in page
    assert page.index("Stable.") < page.index('<h2 id="structure">')
    # the contents link to the sections
    for anchor in re.findall(r'<a href="#(\w+)">', page):
        assert f'<h2 id="{anchor}">' in page
    # counts with their plain meaning: one self-stress state, 6 rigid + 1 internal mechanism
    assert re.search(r"<td>Self-stress states</td><td class=\"num\">1</td><td class=\"explain\">"
                     r"Ways the structure can hold tension without loads", page)
    assert re.search(r"<td>of which internal</td><td class=\"num\">1</td>", page)
    assert "(12 − 11 = 1)" in page
    # the prestress and its sign check
    assert f"margin {report.prestress_margin:.4g}" in page
    assert "every string in tension, every bar in compression" in page
    # one row per member with its force: bar 0 at sigma = -1 over 2.175 m
    members = page[page.index('<h2 id="members">'):page.index('<h2 id="modes">')]
    rows = re.findall(r"<tr><td class=\"num\">(\d+)</td>", members)
    assert rows == [str(k) for k in range(s.n_members)]
    assert re.search(r"bar 0 \(&#x27;b0&#x27;\)</td><td>0 – 3 \(n0 – n3\)</td>"
                     r"<td class=\"num\">2.175</td><td class=\"num\">-1</td>"
                     r"<td class=\"num\">-2.175</td><td class=\"num\">10</td>"
                     r"<td>compression</td>", page)
    # the eigenvalues, lowest first
    for v in report.lowest_elastic_eigenvalues:
        assert f"{v:.6g}" in page
    assert "<dt>Self-stress state</dt>" in page


def test_loads_displacements_and_reactions():
    s = GENERATORS["tbar"]()
    report = analyze(s, name="tbar")
    assert report.load_case != "none"
    page = report_html(s, report)
    assert '<h2 id="loads">Loads</h2>' in page and "<h3>Applied loads</h3>" in page
    assert f"Largest: {report.max_displacement:.4g} m at {report.max_displacement_node}" in page
    # the displaced shape is a third picture
    assert len(_images(page)) == 3
    # the unloaded bars have sigma = -0.0: the page prints 0, never -0
    assert not re.search(r">-0<", page)
    michell = GENERATORS["michell"]()
    rm = analyze(michell, name="michell")
    pm = report_html(michell, rm)
    if rm.reactions is not None:
        assert "<h3>Support reactions</h3>" in pm
    assert "Fixed coordinates" in pm


def test_a_pushing_string_is_shown_as_such():
    s = GENERATORS["prism"]()
    flipped = s.with_force_density(-np.asarray(s.force_density))
    report = analyze(flipped, name="flipped")
    page = report_html(flipped, report)
    assert report.sign_status == "violated"
    assert 'class="verdict bad"' in page
    assert "Strings that push (strings cannot)" in page
    assert page.count("pushes (a string cannot)") == s.n_strings


def test_fields_the_page_does_not_know_are_listed():
    @dataclasses.dataclass(frozen=True, eq=False)
    class Extended(AnalysisReport):
        buckling_factor: float = 3.25
        member_utilisation: tuple = (0.5, 0.25)

    s = GENERATORS["cross"]()
    base = analyze(s, name="cross")
    report = Extended(**{f.name: getattr(base, f.name) for f in dataclasses.fields(base)})
    page = report_html(s, report)
    assert '<h2 id="more">More results</h2>' in page
    assert re.search(r"<td>buckling factor</td><td>3.25</td>", page)
    assert "[0.5, 0.25]" in page
    assert "More results" not in report_html(s, base)


def test_bad_arguments_and_paths(prism_page, tmp_path):
    s, report, _ = prism_page
    with pytest.raises(StructureError, match="AnalysisReport"):
        report_html(s, report.to_dict())
    with pytest.raises(StructureError, match="analyse this structure"):
        report_html(GENERATORS["prism"](p=4), report)
    with pytest.raises(StructureError, match="needs a Structure"):
        report_html("prism.json", report)
    with pytest.raises(OutputError, match="does not exist"):
        write_report(s, report, tmp_path / "missing" / "r.html")
    write_report(s, report, tmp_path / "r.html", title="My prism")
    text = (tmp_path / "r.html").read_text(encoding="utf-8")
    assert "<title>My prism</title>" in text and "<h1>My prism</h1>" in text


@pytest.mark.skipif(find_chromium() is None, reason="no Chromium to open the page in")
def test_chromium_draws_the_report(prism_page, tmp_path):
    from PIL import Image

    s, report, _ = prism_page
    write_report(s, report, tmp_path / "r.html")
    png = screenshot(tmp_path / "r.html", tmp_path / "r.png", size=(1000, 1400), wait_ms=500)
    im = np.asarray(Image.open(png).convert("RGB")).astype(int)
    assert im.shape == (1400, 1000, 3)
    # the green verdict box and the dark-red bars of the picture are on the first screen
    green = (np.abs(im - [231, 245, 234]).sum(axis=2) < 12)
    bars = (im[..., 0] > 110) & (im[..., 1] < 50) & (im[..., 2] < 50)
    assert green.sum() > 20_000, "no verdict box"
    assert bars.sum() > 300, "no structure picture"
