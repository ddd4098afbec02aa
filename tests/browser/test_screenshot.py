"""tenseg.view.screenshot (the gallery's screenshots, docs/gallery/make_screenshots.py).

Chromium's own ``--screenshot`` of a page, after a few seconds of virtual
time for its scripts; the picture is kept in ``build/browser/``.  The report
holds the interactive view, so one page covers both kinds (the playwright
tests photograph each view page).
"""

from __future__ import annotations

import numpy as np
import pytest

from tenseg.errors import TensegError
from tenseg.topologies import GENERATORS
from tenseg.view.screenshot import screenshot

pytestmark = pytest.mark.browser


def _pixels(png):
    from PIL import Image

    return np.asarray(Image.open(png).convert("RGB")).astype(int)


def test_chromium_draws_the_report(chromium, tmp_path, shots):
    pytest.importorskip("matplotlib", reason="the report's pictures are drawn with matplotlib")
    from tenseg.report import analyze
    from tenseg.view.page import write_report

    s = GENERATORS["prism"]()
    write_report(s, analyze(s, name="prism"), tmp_path / "r.html")
    # time for plotly.js to draw the interactive view (the still picture without plotly)
    png = screenshot(tmp_path / "r.html", shots / "screenshot_report.png", size=(1000, 1400),
                     wait_ms=3000, chromium=chromium)
    im = _pixels(png)
    assert im.shape == (1400, 1000, 3)
    # the green verdict box and the dark-red bars of the structure are on the first screen
    green = (np.abs(im - [231, 245, 234]).sum(axis=2) < 12)
    bars = (im[..., 0] > 110) & (im[..., 1] < 50) & (im[..., 2] < 50)
    assert green.sum() > 20_000, "no verdict box"
    assert bars.sum() > 300, "no structure drawn"


def test_screenshot_errors_are_one_line(chromium, tmp_path):
    with pytest.raises(TensegError, match="no such file"):
        screenshot(tmp_path / "missing.html", tmp_path / "x.png", chromium=chromium)
    with pytest.raises(TensegError, match="Chromium could not screenshot"):
        (tmp_path / "p.html").write_text("<p>hi</p>", encoding="utf-8")
        screenshot(tmp_path / "p.html", tmp_path / "x.png", chromium="/bin/false")
