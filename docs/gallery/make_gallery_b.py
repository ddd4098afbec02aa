"""Render the gallery pictures of the Chapter 3 compressive and Chapter 4 Michell generators.

Run from the repository root::

    .venv/bin/python docs/gallery/make_gallery_b.py

Writes ``docs/gallery/<name>.png`` with :func:`tenseg.plot.draw`, every member
coloured by its force in the drawn design case (compression red, tension
blue, a colour bar in newtons), bars thick, strings thin, supports marked,
loads as arrows, equal scales on every axis.
"""

from __future__ import annotations

import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

from tenseg.plot import draw, figure_size, save_figure
from tenseg.topologies import (
    box,
    c4t16,
    dbar,
    deployable_column,
    michell_topology,
    tbar,
    tbar_constant_width,
    uss_box,
    uss_dbar,
    uss_tbar,
)

HERE = os.path.dirname(os.path.abspath(__file__))

PICTURES = {
    "tbar": ("T-Bar unit, loaded (Fig. 3.3)", lambda: tbar(1, math.atan(0.25))),
    "tbar_n4": ("T-Bar n = 4, alpha = 20 deg, unloaded (Fig. 3.9)",
                lambda: tbar(4, math.radians(20.0), case="unloaded")),
    "tbar_constant_width": ("constant-width T-Bar, l0/w = 10, n = 5 (Fig. 3.13)",
                            lambda: tbar_constant_width(5, length=10.0, width=1.0,
                                                        case="unloaded")),
    "tbar_3d": ("3-D T-Bar, N = 3, unloaded (Fig. 3.15)",
                lambda: tbar(1, math.radians(30.0), N=3, case="unloaded")),
    "dbar": ("D-Bar unit, loaded (Fig. 3.4)", lambda: dbar(1, math.radians(20.0))),
    "dbar_n3": ("D-Bar n = 3, alpha = 15 deg (Fig. 3.17)", lambda: dbar(3, math.radians(15.0))),
    "dbar_3d": ("3-D D-Bar unit, N = 3 (Fig. 3.22)", lambda: dbar(1, math.radians(15.0), N=3)),
    "box": ("Box unit, loaded at its corners (Fig. 3.2)", lambda: box()),
    "c4t16": ("C4T16 (reconstructed, Fig. 3.1)", lambda: c4t16(h=0.3)),
    "uss_box": ("USS Box column, n = 4 (Fig. 3.24)", lambda: uss_box(4, width=0.25)),
    "uss_dbar": ("USS D-Bar column, n = 4 (Fig. 3.25)", lambda: uss_dbar(4)),
    "uss_tbar": ("USS T-Bar column, n = 4 (Fig. 3.26)", lambda: uss_tbar(4)),
    "deployable_column": ("deployable column, l0/w = 10, n = 5 (Fig. 3.21)",
                          lambda: deployable_column(5, length=10.0, width=1.0)),
    "michell": ("Michell topology q = 4, phi = pi/16, beta = pi/6 (Figs. 4.3, 4.6)",
                lambda: michell_topology(4)),
    "michell_q8": ("Michell topology q = 8, phi = pi/32, beta = pi/5 (Fig. 4.4)",
                   lambda: michell_topology(8, math.pi / 32, math.pi / 5)),
}

SIDE = (12, -25)  # 3-D side view: the axis (z) upright, the tips apart


def main() -> None:
    for name, (title, make) in PICTURES.items():
        s = make()
        width, height = figure_size(s, base=6.0, view=SIDE)
        fig = plt.figure(figsize=(width + 1.2, height))  # + the colour bar
        ax = fig.add_subplot(111, projection="3d" if s.dim == 3 else None)
        if s.dim == 3:
            ax.view_init(elev=SIDE[0], azim=SIDE[1])
        draw(s, ax, title=title, color_by="force" if s.force_density is not None else None)
        save_figure(fig, os.path.join(HERE, f"{name}.png"), dpi=100)
        plt.close(fig)
        print("wrote", name)


if __name__ == "__main__":
    main()
