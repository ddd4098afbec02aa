"""The HTML analysis report: self-contained, complete, and written for a newcomer."""

import base64
import dataclasses
import html
import json
import re
import sys

import numpy as np
import pytest
from click.testing import CliRunner

from tenseg.cli import main
from tenseg.errors import OutputError, StructureError
from tenseg.io import save
from tenseg.report import AnalysisReport, analyze
from tenseg.results import format_number
from tenseg.topologies import GENERATORS
from tenseg.view.page import NO_PLOTLY, report_html, view_target, write_report

pytest.importorskip("matplotlib", reason="the report's pictures are drawn with matplotlib")

# anything the page would fetch: src/href to another site, CSS imports or urls
REMOTE = re.compile(r"(?:src|href)\s*=\s*[\"']?(?:https?:)?//|@import|url\(", re.I)
SCRIPT = re.compile(r"<script\b[^>]*>.*?</script>", re.S | re.I)


@pytest.fixture(scope="module")
def prism_page():
    s = GENERATORS["prism"]()
    report = analyze(s, name="prism", prestress="lp")  # the LP, its margin on the page
    return s, report, report_html(s, report)


def _images(page):
    """The page's own pictures (plotly.js holds one of its own)."""
    return re.findall(r'src="data:image/png;base64,([A-Za-z0-9+/=]+)"', SCRIPT.sub("", page))


def _no_plotly(monkeypatch):
    """Make ``import plotly`` fail, as in an install without the view extra."""
    for name in [m for m in sys.modules if m == "plotly" or m.startswith("plotly.")]:
        monkeypatch.setitem(sys.modules, name, None)
    monkeypatch.setitem(sys.modules, "plotly", None)


def _figure(page):
    """The data and layout of the page's plotly figure (the JSON given to Plotly.newPlot)."""
    start = page.index('Plotly.newPlot(')
    decode = json.JSONDecoder().raw_decode
    data, end = decode(page, page.index("[", start))
    layout, _ = decode(page, page.index("{", end))
    return data, layout


def test_the_page_is_self_contained(prism_page):
    _, _, page = prism_page
    assert page.startswith("<!DOCTYPE html>") and page.rstrip().endswith("</html>")
    # scripts only inline (plotly.js and the figure), nothing fetched
    assert not re.search(r"<script\b[^>]*\bsrc\s*=", page, re.I)
    assert not REMOTE.search(SCRIPT.sub("", page))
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


# ------------------------------------------------------------------ the interactive view
def test_the_page_embeds_the_interactive_view(prism_page):
    """--report promises an interactive structure: the view of tenseg view, with the report's
    numbers on hover and the lowest mode animated (the page was static before)."""
    pytest.importorskip("plotly", reason="the interactive view needs plotly")
    s, report, page = prism_page
    assert page.count('<div class="interactive">') == 1 and 'id="structure-view"' in page
    assert page.count("Plotly.newPlot(") == 1
    assert NO_PLOTLY not in page
    data, layout = _figure(page)
    assert [t.get("name") for t in data[:5]] == ["bars", "strings", "member midpoints", "nodes",
                                                 "supports"]
    texts = data[2]["hovertext"]
    assert len(texts) == s.n_members
    sigma = np.asarray(report.force_density)
    lengths = np.asarray(report.member_lengths)
    for k, text in enumerate(texts):
        assert text.startswith(f"<b>{s.member_label(k)}</b>")
        assert f"force {format_number(sigma[k] * lengths[k])} N" in text
        assert f"force density σ {format_number(sigma[k])} N/m" in text
        # the stiffness the report used (not the structure's, which the prism lacks)
        assert text.endswith(f"stiffness κ {format_number(report.stiffness[k])} N/m")
        assert "not known" not in text
    # the lowest mode, from the report's eigenvalue, plays from the menu below the scene
    buttons = layout["updatemenus"][0]["buttons"]
    assert [b["label"] for b in buttons] == [
        f"mode 1: ξ = {report.lowest_elastic_eigenvalues[0]:.4g} N/m"]
    assert "mode1-00" in page
    # an interrupted animation logs no error
    assert "unhandledrejection" in page
    # on screen the view, on paper the still picture
    assert "@media screen { .interactive ~ .figures.still { display: none; } }" in page
    assert page.index('<div class="interactive">') < page.index('<div class="figures still">')


def test_the_report_is_written_without_plotly(tmp_path, monkeypatch):
    """Without the view extra the report is still written, with one line naming the extra."""
    _no_plotly(monkeypatch)
    monkeypatch.chdir(tmp_path)
    res = CliRunner().invoke(main, ["analyze", "prism", "--report", "r.html"])
    assert res.exit_code == 0, res.output
    page = (tmp_path / "r.html").read_text(encoding="utf-8")
    assert page.count(html.escape(NO_PLOTLY)) == 1
    assert NO_PLOTLY == ("The interactive 3-D view needs plotly, which is not installed: "
                         'pip install "tenseg[view]"')
    assert "<script" not in page and "interactive" not in page.split("<main>")[1].split(
        '<h2 id="counts">')[0].replace("interactive 3-D view needs", "")
    assert len(_images(page)) == 2  # the still picture and the lowest mode
    assert "tenseg view prism --modes 6" in page


# ------------------------------------------------------------------ the tenseg view command
def test_the_page_gives_the_view_command_of_this_structure(tmp_path, monkeypatch):
    """The page told the reader to run `tenseg view TARGET` literally."""
    s = GENERATORS["prism"](p=5)
    page = report_html(s, analyze(s, name="prism --p 5", n_modes=4))
    assert "TARGET" not in page
    assert "<code>tenseg view prism --p 5 --modes 4</code>" in page
    # from the command line, with a structure file in another folder: its name
    monkeypatch.chdir(tmp_path)
    (tmp_path / "data").mkdir()
    save(GENERATORS["prism"](), tmp_path / "data" / "my prism.json")
    res = CliRunner().invoke(main, ["analyze", "data/my prism.json", "--report", "r.html"])
    assert res.exit_code == 0, res.output
    page = (tmp_path / "r.html").read_text(encoding="utf-8")
    assert "TARGET" not in page
    assert re.search(r"<code>tenseg view (&#x27;|')(data/)?my prism\.json(&#x27;|') --modes 6"
                     r"</code>", page)
    # given the file as typed, the page names it so
    s = GENERATORS["prism"]()
    page = report_html(s, analyze(s, name="my prism.json"), target="data/my prism.json")
    assert "<code>tenseg view &#x27;data/my prism.json&#x27; --modes 6</code>" in page


def test_view_target():
    assert view_target("prism --p 5") == "prism --p 5"
    assert view_target("class1-prism") == "class1-prism"
    assert view_target("builtin:prism") == "builtin:prism"
    assert view_target("tower.yaml") == "tower.yaml"
    assert view_target("my tower.yaml") == "'my tower.yaml'"
    assert view_target("x", target="a b/c.json") == "'a b/c.json'"
    # a structure built in Python has no command: the page gives the Python call
    assert view_target("structure") is None
    s = GENERATORS["cross"]()
    page = report_html(s, analyze(s))
    assert "<code>tenseg.view.write_view(structure, &quot;view.html&quot;, modes=" in page
    assert "tenseg view structure" not in page
