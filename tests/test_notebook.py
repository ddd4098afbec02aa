"""Notebook views (tenseg.plot.notebook): summary tables with an inline PNG, escaped, no leaks."""

from __future__ import annotations

import base64
import re
import sys

import matplotlib
import numpy as np
import pytest

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # after choosing the backend

from tenseg.plot import notebook
from tenseg.report import analyze
from tenseg.statics import modes
from tenseg.structure import Structure
from tenseg.topologies import planar_cross, regular_prism

PNG = b"\x89PNG\r\n\x1a\n"
IMG = re.compile(r'<img src="data:image/png;base64,([A-Za-z0-9+/=]+)"')


def _row(html: str, key: str) -> str:
    m = re.search(rf"<th[^>]*>{re.escape(key)}</th><td[^>]*>([^<]*)</td>", html)
    assert m, f"no row {key!r}"
    return m.group(1)


def _picture(html: str) -> bytes:
    (data,) = IMG.findall(html)
    return base64.b64decode(data)


def test_structure_view_has_the_counts_and_a_picture_and_leaves_no_figure_open():
    s = regular_prism(3)
    before = plt.get_fignums()
    html = s._repr_html_()
    assert plt.get_fignums() == before
    assert (_row(html, "nodes"), _row(html, "bars"), _row(html, "strings")) == ("6", "3", "9")
    assert _row(html, "dimension") == "3-D" and _row(html, "class k") == "1"
    assert _picture(html).startswith(PNG)
    png = s._repr_png_()
    assert png is not None and png.startswith(PNG)


def test_structure_view_of_supports_and_loads():
    W = np.zeros((2, 3))
    W[1, 1] = -1.0
    s = Structure(np.array([[0.0, 1.0, 2.0], [0.0, 0.5, 0.0]]), bars=[[0, 1], [1, 2]],
                  strings=[[0, 2]], supports=[(0, "xy"), (2, "y")], loads=W)
    html = notebook.structure_html(s)
    assert _row(html, "fixed coordinates") == "3" and _row(html, "loaded nodes") == "1"


def test_result_view_has_the_summary_and_the_figure():
    md = modes(planar_cross(gamma=0.5).with_stiffness(bars=5.0, strings=2.0))
    html = md._repr_html_()
    assert "ModesResult" in html and _row(html, "method") == "dense"
    assert _row(html, "n_nodes") == "4"
    assert _picture(html).startswith(PNG)


def test_text_is_escaped():
    report = analyze(planar_cross(), name="<script>alert(1)</script> & co")
    html = report._repr_html_()
    assert "<script>" not in html
    assert "&lt;script&gt;alert(1)&lt;/script&gt; &amp; co" in html
    assert "<pre>" in html and _picture(html).startswith(PNG)


# The main results; every result's figure is drawn on given axes in test_plot_structure.py
# (the path result_png takes), rendering each view here as well would cost ~10 s.
MAIN = {"SelfStressResult", "PrestressResult", "StabilityResult", "ModesResult",
        "DisplacementResult", "VibrationResult", "AnalysisReport", "DesignResult",
        "SimulationResult"}


def test_the_main_results_have_a_view_with_their_picture():
    from test_results import BUILDERS

    before = plt.get_fignums()
    chosen = {cls: build for cls, build in BUILDERS.items() if cls.__name__ in MAIN}
    assert {c.__name__ for c in chosen} == MAIN
    for cls, build in chosen.items():
        html = build()._repr_html_()
        assert cls.__name__ in html
        assert _picture(html).startswith(PNG), cls.__name__
    assert plt.get_fignums() == before


def test_a_result_without_a_figure_gets_the_table(monkeypatch):
    from tenseg.plot import results

    md = modes(planar_cross(gamma=0.5).with_stiffness(bars=5.0, strings=2.0))
    drawn = results.has_plot
    # as if ModesResult had no figure registered (tenseg.plot.results dispatches by type)
    monkeypatch.setattr(results, "has_plot",
                        lambda r: not isinstance(r, type(md)) and drawn(r))
    html = notebook.result_html(md)
    assert IMG.search(html) is None and _row(html, "method") == "dense"


def test_without_matplotlib_the_views_are_tables(monkeypatch):
    monkeypatch.setitem(sys.modules, "matplotlib", None)  # import matplotlib now fails
    s = planar_cross()
    html = notebook.structure_html(s)
    assert IMG.search(html) is None and _row(html, "nodes") == "4"
    assert s._repr_png_() is None
    html = notebook.result_html(modes(s.with_stiffness(bars=5.0, strings=2.0)))
    assert IMG.search(html) is None and "ModesResult" in html


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")
