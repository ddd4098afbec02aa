"""Render the gallery pictures of the Chapter 3 compressive and Chapter 4 Michell generators.

Run from the repository root::

    .venv/bin/python docs/gallery/make_gallery_b.py

Writes ``docs/gallery/<name>.png`` with :func:`tenseg.plot.structure.draw`:
bars thick, strings thin (slack strings, i.e. zero force in the drawn design
case, in the slack colour), supports marked, loads as arrows, equal aspect.
"""

from __future__ import annotations

import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

from tenseg.plot.structure import draw, save_figure
from tenseg.topologies.dbars import dbar
from tenseg.topologies.michell import michell_topology
from tenseg.topologies.selfsimilar import (
    box,
    c4t16,
    deployable_column,
    uss_box,
    uss_dbar,
    uss_tbar,
)
from tenseg.topologies.tbars import tbar, tbar_constant_width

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

WIDE = {"tbar_constant_width", "deployable_column", "uss_box", "uss_dbar", "uss_tbar"}


def main() -> None:
    for name, (title, make) in PICTURES.items():
        s = make()
        # long slender columns get a wide canvas
        fig = plt.figure(figsize=(9, 3.5) if name in WIDE else (6, 6))
        ax = fig.add_subplot(111, projection="3d" if s.dim == 3 else None)
        draw(s, ax, title=title)
        if s.dim == 3:
            ax.view_init(elev=12, azim=-25)   # side view: the axis (z) upright, tips apart
        save_figure(fig, os.path.join(HERE, f"{name}.png"))
        plt.close(fig)
        print("wrote", name)


if __name__ == "__main__":
    main()
