"""Screenshots of the interactive view and the HTML report (``make screenshots``).

Run from the repository root::

    .venv/bin/python docs/gallery/make_screenshots.py [--keep DIR]

Writes, for the regular 3-bar prism, the interactive view
(:func:`tenseg.view.write_view`) as it opens, the same view showing its lowest
elastic mode at the largest displacement, a simulation of its motion
(Chapter 5, RK4, from a 5 % perturbation) half-way through, and the analysis
report of ``tenseg analyze prism --report`` (the whole page),
and screenshots each page in headless Chromium into ``docs/gallery/view/*.png``.
The HTML pages (about 5 MB each: plotly.js is inside) go to a temporary folder,
or to ``--keep DIR``.

An animation is photographed at one of its frames: the figure's traces are set
to that frame's data, so that the picture does not depend on how far the
browser played.
"""

from __future__ import annotations

import argparse
import io
import os
import sys
import tempfile
from pathlib import Path
from typing import Any

from tenseg.dynamics import RK4, rod_model, simulate
from tenseg.io.atomic import atomic_write
from tenseg.report import analyze
from tenseg.topologies import regular_prism
from tenseg.view import structure_figure, write_report, write_view
from tenseg.view.interactive import MODE_FRAMES, figure_html
from tenseg.view.screenshot import find_chromium, screenshot

OUT = Path(__file__).resolve().parent / "view"


def _at_frame(fig: Any, index: int) -> Any:
    """Show frame ``index`` of an animated figure as its initial state."""
    frame = fig.frames[index]
    for i, data in zip(frame.traces, frame.data, strict=True):
        trace = fig.data[i]
        trace.update(x=data.x, y=data.y, z=data.z)
        if data.line is not None and data.line.color is not None:
            trace.line.color = data.line.color
        if data.marker is not None and data.marker.color is not None:
            trace.marker.color = data.marker.color
        if data.hovertext is not None:
            trace.hovertext = data.hovertext
    if frame.layout is not None and frame.layout.title.text:
        fig.layout.title.text = frame.layout.title.text
    for slider in fig.layout.sliders:
        slider.active = index - (len(fig.frames) - len(slider.steps))
    return fig


def _write_figure(fig: Any, path: Path) -> None:
    atomic_write(path, figure_html(fig).encode("utf-8"))


def _trim(png: Path) -> None:
    """Cut the empty window below the end of the page (rows of the background colour)."""
    import numpy as np
    from PIL import Image

    im = Image.open(png).convert("RGB")
    rows = np.asarray(im).astype(int)
    # the page is a white column on a grey background: its last white row ends it
    centre = rows[:, rows.shape[1] // 2]
    white = np.flatnonzero((centre >= 254).all(axis=1))
    end = int(white[-1]) + 24 if white.size else rows.shape[0]
    out = io.BytesIO()
    im.crop((0, 0, im.width, min(end, im.height))).save(out, format="PNG", optimize=True)
    atomic_write(png, out.getvalue())


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--keep", type=Path, default=None,
                        help="write the HTML pages to this folder and keep them")
    args = parser.parse_args(argv)
    if find_chromium() is None:
        print("error: no Chromium found; install chromium (or set $CHROMIUM)", file=sys.stderr)
        return 2
    OUT.mkdir(exist_ok=True)
    with tempfile.TemporaryDirectory() as scratch:
        pages = args.keep or Path(scratch)
        pages.mkdir(parents=True, exist_ok=True)
        prism = regular_prism()

        write_view(prism, pages / "view_prism.html", title="prism (tenseg view prism)")
        shots = [("view_prism.html", "view_prism.png", (1400, 1000))]

        fig = structure_figure(prism, modes=3, title="prism (tenseg view prism --modes 3)")
        _write_figure(_at_frame(fig, MODE_FRAMES // 4), pages / "view_prism_mode.html")
        shots.append(("view_prism_mode.html", "view_prism_mode.png", (1400, 1000)))

        # what tenseg view prism --simulate runs: the member model, 1 s from a 1e-4 push
        from tenseg.member_model import DEFAULT_MEMBERS

        members = DEFAULT_MEMBERS.apply(prism).structure
        model = rod_model(members)
        run = simulate(model, 1.0, model.perturbed_state(1e-4), integrator=RK4(1e-4),
                       save_every=50, project=True)
        fig = structure_figure(members, simulation=run,
                               title="prism (tenseg view prism --simulate)")
        _write_figure(_at_frame(fig, len(fig.frames) // 2), pages / "view_simulation.html")
        shots.append(("view_simulation.html", "view_simulation.png", (1400, 1000)))

        report = analyze(prism, name="prism")
        write_report(prism, report, pages / "report_prism.html")
        # the whole page in one tall window, then cut to its length
        shots.append(("report_prism.html", "report_prism.png", (1100, 6000)))

        for page, png, size in shots:
            screenshot(pages / page, OUT / png, size=size, wait_ms=4000)
            print(f"wrote {os.path.relpath(OUT / png)}")
        _trim(OUT / "report_prism.png")
    return 0


if __name__ == "__main__":
    sys.exit(main())
