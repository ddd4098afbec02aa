"""Render the gallery pictures of the Chapter 2, prism, column, plate and small structures.

Run from the repository root::

    .venv/bin/python docs/gallery/make_gallery_a.py

Writes ``docs/gallery/<name>.png`` with :func:`tenseg.plot.structure.draw`
(bars thick, strings thin, equal aspect in 3-D).
"""

from __future__ import annotations

import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from tenseg.plot.structure import draw, save_figure
from tenseg.topologies.columns import column
from tenseg.topologies.planar import planar_cross, simple_planar
from tenseg.topologies.plates import plate
from tenseg.topologies.prism import regular_prism
from tenseg.topologies.small import (
    class1_prism,
    clothesline,
    pinned_rod,
    six_bar_ball,
    two_bar_unit,
)
from tenseg.topologies.snelson import snelson_tower
from tenseg.topologies.tower import prism_tower

HERE = os.path.dirname(os.path.abspath(__file__))


def pictures():
    """(file name, structure, title, views) for every picture; a view is (elev, azim)."""
    top = (90, -90)
    persp = (20, -60)
    return [
        ("cross", planar_cross(), "planar tensegrity cross, Fig. 2.1", [None]),
        ("simple", simple_planar(0.3), "simple planar structure, alpha=0.3, Fig. 2.2", [None]),
        ("tower", prism_tower(n=8), "tower of 8 stacked 3-bar prisms (benchmark family)",
         [persp]),
        ("prism", regular_prism(3), "prism p=3 (minimal, alpha=30 deg), Fig. 3.28",
         [persp, top]),
        ("prism_p5", regular_prism(5), "prism p=5 (minimal, alpha=54 deg), Fig. 3.29(b)",
         [persp, top]),
        ("prism_diagonal", regular_prism(3, alpha=np.radians(50), diagonal=True),
         "prism p=3 with diagonals, alpha=50 deg, Fig. 3.43", [persp, top]),
        ("prism_left_rho", regular_prism(4, rt=0.6, handedness="left"),
         "left-handed prism p=4, r_t/r_b=0.6", [persp, top]),
        ("column", column(6, 3, length=6.0, width=1.0), "column n=6 p=3, l0=6, w=1, Fig. 1.27",
         [persp]),
        ("column_diagonal", column(4, 4, length=4.0, width=1.2, alpha=np.radians(60),
                                   diagonal=True),
         "column n=4 p=4 with diagonals, alpha=60 deg", [persp]),
        ("plate_A", plate(3, topology="A", h=0.5), "plate topology A, 3 rings, Fig. 3.39",
         [top, (35, -60)]),
        ("plate_B", plate(3, topology="B", h=0.5), "plate topology B, 3 rings, Fig. 3.41",
         [top, (35, -60)]),
        ("clothesline", clothesline(), "clothesline alpha=45 deg, beta=9.95 deg, Fig. 1.7", [None]),
        ("two_bar_unit", two_bar_unit(2.0, 1.0), "two-bar unit, Fig. 1.18", [None]),
        ("pinned_rod", pinned_rod(), "pinned rod, b(0)=(0,-sqrt2,1)/sqrt3, Fig. 6.2",
         [(15, -100)]),
        ("class1_prism", class1_prism(), "class-1 prism, 3 rods, 12 strings, Fig. 5.3",
         [persp, top]),
        ("ball", six_bar_ball(), "six-bar ball (expanded octahedron)", [(25, -50)]),
        ("snelson_tower", snelson_tower(),
         "Snelson-style tower n=3 p=3, overlap 0.3h, alpha=40 deg, Fig. 1.14", [persp]),
    ]


def main() -> None:
    for name, s, title, views in pictures():
        if s is None:
            continue
        fig = plt.figure(figsize=(5.5 * len(views), 5.5))
        for k, view in enumerate(views):
            ax = fig.add_subplot(1, len(views), k + 1,
                                 projection="3d" if s.dim == 3 else None)
            draw(s, ax, title=title if k == 0 else "top view" if view == (90, -90) else None)
            if view is not None and s.dim == 3:
                ax.view_init(elev=view[0], azim=view[1])
        save_figure(fig, os.path.join(HERE, f"{name}.png"), dpi=80)
        plt.close(fig)
        print("wrote", name)


if __name__ == "__main__":
    main()
