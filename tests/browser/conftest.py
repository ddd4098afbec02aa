"""The browser tests: the real pages of tenseg view and tenseg analyze --report in Chromium.

Headless Chromium (the system's: ``tools/install_chromium.sh``, which ``make
test-all`` runs, installs Debian's where none is on PATH) is driven by
playwright (the ``browser`` extra; its own browser downloads are not used).
Without either the tests skip and say which is missing.

A page is written by the command line, opened once per test module
(:func:`open_page`), and the tests of the module act on it in order: every
console error and uncaught exception of the page is kept and must stay
empty, and any request to the network is refused and kept (the pages work
offline).  Screenshots go to ``build/browser/`` (look at them).
"""

from __future__ import annotations

import re
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
from click.testing import CliRunner

from tenseg.view.screenshot import CHROMIUM_NAMES, find_chromium

#: Where the screenshots are kept (build/ is not tracked).
SHOTS = Path(__file__).resolve().parents[2] / "build" / "browser"

#: Wall-clock limit of one browser action (ms): plotly.js (5 MB) takes seconds to start on
#: 2 busy cores.
TIMEOUT_MS = 60_000

#: The window: SwiftShader draws the WebGL scene on the CPU, so a smaller one is quicker.
VIEWPORT = {"width": 1000, "height": 750}

#: The figure is drawn: its 3-D scene exists.
READY = """() => { const g = document.querySelector('.js-plotly-plot');
    return !!(g && g._fullData && g._fullLayout && g._fullLayout.scene
              && g._fullLayout.scene._scene && g._fullLayout.scene._scene.glplot); }"""

#: Screen positions (CSS pixels of the viewport) of points in data coordinates: the scene's
#: model, view and projection matrices (as gl-plot3d draws them) applied to the points.
PROJECT = """(pts) => { const g = document.querySelector('.js-plotly-plot');
    const sc = g._fullLayout.scene._scene, cp = sc.glplot.cameraParams, ds = sc.dataScale;
    const mul = (m, v) => [0, 1, 2, 3].map(r => m[r] * v[0] + m[4 + r] * v[1]
                                                + m[8 + r] * v[2] + m[12 + r] * v[3]);
    const box = sc.container.getBoundingClientRect();
    return pts.map(p => {
        const scaled = [p[0] * ds[0], p[1] * ds[1], p[2] * ds[2], 1];
        const v = mul(cp.projection, mul(cp.view, mul(cp.model, scaled)));
        return [box.left + (v[0] / v[3] + 1) / 2 * box.width,
                box.top + (1 - v[1] / v[3]) / 2 * box.height]; }); }"""


@pytest.fixture(scope="session")
def chromium() -> str:
    exe = find_chromium()
    if exe is None:
        pytest.skip(f"no Chromium found (tried $CHROMIUM, {', '.join(CHROMIUM_NAMES)}): "
                    "run tools/install_chromium.sh (make test-all does)")
    return exe


@pytest.fixture(scope="session")
def browser(chromium: str) -> Iterator[Any]:
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        pytest.skip("playwright is not installed: pip install \"tenseg[browser]\" (or [test])")
    with sync_playwright() as pw:
        # --no-sandbox: the tests may run as root (containers, CI)
        b = pw.chromium.launch(executable_path=chromium, args=["--no-sandbox"])
        yield b
        b.close()


@pytest.fixture(scope="session")
def shots() -> Path:
    SHOTS.mkdir(parents=True, exist_ok=True)
    return SHOTS


def _tenseg(*args: str) -> None:
    from tenseg.cli import main

    res = CliRunner().invoke(main, list(args))
    assert res.exit_code == 0, f"tenseg {' '.join(args)}: {res.output}"


@pytest.fixture(scope="session")
def tenseg() -> Any:
    """``tenseg(*args)``: run the command line (in this process); fail on a non-zero exit."""
    return _tenseg


class LivePage:
    """A page open in Chromium, with what went wrong in it so far."""

    def __init__(self, page: Any, path: Path) -> None:
        self.page = page
        self.path = path
        self.errors: list[str] = []
        self.requests: list[str] = []
        page.on("console", self._console)
        page.on("pageerror", lambda exc: self.errors.append(f"exception: {exc}"))

    def _console(self, msg: Any) -> None:
        if msg.type == "error":
            self.errors.append(f"console.error: {msg.text}")

    def check_clean(self) -> None:
        """No console error, no exception and no network request so far."""
        assert not self.errors, "\n".join(self.errors)
        assert not self.requests, f"the page asked the network for {self.requests}"

    # ---------------------------------------------------------------- the figure
    def evaluate(self, script: str, arg: Any = None) -> Any:
        return self.page.evaluate(script, arg)

    def wait_for_figure(self) -> None:
        self.page.wait_for_function(READY, polling=100)

    def trace(self, index: int, key: str) -> list[Any]:
        """A field of a trace as drawn (plotly's full data: arrays decoded)."""
        return self.evaluate(f"""() => Array.from(document.querySelector('.js-plotly-plot')
                                 ._fullData[{index}].{key} || [])""")

    def nodes(self) -> list[list[float]]:
        """The node markers (trace 3) as drawn: x, y, z."""
        return [self.trace(3, axis) for axis in "xyz"]

    def title(self) -> str:
        return str(self.evaluate(
            "() => document.querySelector('.js-plotly-plot')._fullLayout.title.text"))

    def record_events(self) -> None:
        """Keep plotly's hover events and the names of the animation frames shown."""
        self.evaluate("""() => { const g = document.querySelector('.js-plotly-plot');
            window.__hovers = []; window.__frames = [];
            g.on('plotly_hover', e => window.__hovers.push(e.points.map(
                p => ({curve: p.curveNumber, point: p.pointNumber,
                       text: String(p.hovertext || p.text || '')}))));
            g.on('plotly_animatingframe', e => window.__frames.push(e.name)); }""")

    def frames_shown(self) -> list[str]:
        return list(self.evaluate("() => window.__frames"))

    def hover(self, point: tuple[float, float, float]) -> tuple[list[dict[str, Any]], str]:
        """Move the mouse onto a point of the scene (data coordinates).

        Returns the points of the first hover event there and the text of the hover label.
        """
        self.evaluate("() => { window.__hovers = []; }")
        self.page.locator(".js-plotly-plot").scroll_into_view_if_needed()
        x, y = self.evaluate(PROJECT, [list(point)])[0]
        # the scene picks what is under the mouse as it renders: wiggle by a pixel until
        # plotly reports a hover
        for dx in (0, 1, -1, 2, -2, 0):
            self.page.mouse.move(x + dx, y)
            try:
                self.page.wait_for_function("() => window.__hovers.length > 0", polling=50,
                                            timeout=1500)
                break
            except Exception:  # playwright's TimeoutError: try a pixel over
                continue
        points = list(self.evaluate("() => window.__hovers[0] || []"))
        label = ""
        if points:
            self.page.wait_for_function("() => document.querySelector('g.hovertext')",
                                        polling=50)
            label = str(self.evaluate(
                "() => Array.from(document.querySelectorAll('g.hovertext'))"
                ".map(e => e.textContent).join(' | ')"))
        self.page.mouse.move(2, 2)  # off the scene again
        return points, label

    def click_menu(self, text: str) -> None:
        """Click the button of an updatemenu (a button, or an entry of a dropdown) by its text."""
        button = self.page.locator("g.updatemenu-button", has_text=text)
        if button.count() == 0:  # an entry of a closed dropdown: open it first
            self.page.locator("g.updatemenu-header-group").filter(
                has=self.page.locator("g.updatemenu-header")).first.click()
            button = self.page.locator("g.updatemenu-dropdown-button", has_text=text)
        button.first.click()

    def wait_for_frames(self, count: int) -> None:
        self.page.wait_for_function(f"() => window.__frames.length >= {count}", polling=50)

    def screenshot(self, path: Path, *, full_page: bool = False) -> Path:
        self.page.screenshot(path=str(path), full_page=full_page)
        return path


@pytest.fixture(scope="module")
def open_page(browser: Any) -> Iterator[Any]:
    """``open_page(path)``: a :class:`LivePage` of the local file, loaded, for the module."""
    contexts: list[Any] = []

    def open_(path: Path, *, figure: bool = True) -> LivePage:
        context = browser.new_context(viewport=VIEWPORT, device_scale_factor=1)
        contexts.append(context)
        context.set_default_timeout(TIMEOUT_MS)
        page = context.new_page()
        live = LivePage(page, path)

        def refuse(route: Any) -> None:
            live.requests.append(route.request.url)
            route.abort()

        context.route(re.compile(r"^(https?|wss?|ftp)://"), refuse)
        page.goto(path.resolve().as_uri(), wait_until="load")
        if figure:
            live.wait_for_figure()
            live.record_events()
        return live

    yield open_
    for context in contexts:
        context.close()


def _red_pixels(png: Path) -> tuple[int, float]:
    import numpy as np
    from PIL import Image

    im = np.asarray(Image.open(png).convert("RGB")).astype(int)
    red = (im[..., 0] > 90) & (im[..., 1] < 60) & (im[..., 2] < 70)
    return int(red.sum()), float(im.std(axis=(0, 1)).min())


@pytest.fixture(scope="session")
def red_pixels() -> Any:
    """``red_pixels(png)``: pixels of the bars' dark red, and the least spread of a colour
    channel (0 for a picture of one colour)."""
    return _red_pixels
