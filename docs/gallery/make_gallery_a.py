"""Render the gallery pictures of the Chapter 2, prism, column, plate and small structures.

Run from the repository root::

    .venv/bin/python docs/gallery/make_gallery_a.py

Writes ``docs/gallery/<name>.png`` with :func:`tenseg.plot.draw` (bars thick,
strings thin, supports and loads marked, equal scales on every axis with the
3-D box following the structure: towers tall, plates flat) and the modal
vectors of the planar cross and the prism with :func:`tenseg.plot.draw_modes`
(as the book's Figs. 2.5 and 2.6, the magnification of each panel stated).
"""

from __future__ import annotations

import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from tenseg.plot import draw, draw_modes, figure_size, save_figure
from tenseg.statics import modes
from tenseg.topologies import (
    class1_prism,
    clothesline,
    column,
    pinned_rod,
    planar_cross,
    plate,
    prism_tower,
    regular_prism,
    simple_planar,
    six_bar_ball,
    snelson_tower,
    two_bar_unit,
)

HERE = os.path.dirname(os.path.abspath(__file__))
TOP = (90, -90)


def pictures():
    """(file name, structure, title, views) for every picture; a view is (elev, azim)."""
    persp = (20, -60)
    return [
        ("cross", planar_cross(), "planar tensegrity cross, Fig. 2.1", [None]),
        ("simple", simple_planar(0.3), "simple planar structure, alpha=0.3, Fig. 2.2", [None]),
        ("tower", prism_tower(n=8), "tower of 8 stacked 3-bar prisms", [persp]),
        ("prism", regular_prism(3), "prism p=3 (minimal, alpha=30 deg), Fig. 3.28",
         [persp, TOP]),
        ("prism_p5", regular_prism(5), "prism p=5 (minimal, alpha=54 deg), Fig. 3.29(b)",
         [persp, TOP]),
        ("prism_diagonal", regular_prism(3, alpha=np.radians(50), diagonal=True),
         "prism p=3 with diagonals, alpha=50 deg, Fig. 3.43", [persp, TOP]),
        ("prism_left_rho", regular_prism(4, rt=0.6, handedness="left"),
         "left-handed prism p=4, r_t/r_b=0.6", [persp, TOP]),
        ("column", column(6, 3, length=6.0, width=1.0), "column n=6 p=3, l0=6, w=1, Fig. 1.27",
         [persp]),
        ("column_diagonal", column(4, 4, length=4.0, width=1.2, alpha=np.radians(60),
                                   diagonal=True),
         "column n=4 p=4 with diagonals, alpha=60 deg", [persp]),
        ("plate_A", plate(3, topology="A", h=0.5), "plate topology A, 3 rings, Fig. 3.39",
         [TOP, (35, -60)]),
        ("plate_B", plate(3, topology="B", h=0.5), "plate topology B, 3 rings, Fig. 3.41",
         [TOP, (35, -60)]),
        ("clothesline", clothesline(), "clothesline alpha=45 deg, beta=9.95 deg, Fig. 1.7", [None]),
        ("two_bar_unit", two_bar_unit(2.0, 1.0), "two-bar unit, Fig. 1.18", [None]),
        ("pinned_rod", pinned_rod(), "pinned rod, b(0)=(0,-sqrt2,1)/sqrt3, Fig. 6.2",
         [(15, -100)]),
        ("class1_prism", class1_prism(), "class-1 prism, 3 rods, 12 strings, Fig. 5.3",
         [persp, TOP]),
        ("ball", six_bar_ball(), "six-bar ball (expanded octahedron)", [(25, -50)]),
        ("snelson_tower", snelson_tower(),
         "Snelson-style tower n=3 p=3, overlap 0.3h, alpha=40 deg, Fig. 1.14", [persp]),
    ]


def structure_pictures() -> None:
    for name, s, title, views in pictures():
        width, height = figure_size(s, base=5.0, view=views[-1])
        fig = plt.figure(figsize=(width * len(views), height))
        for k, view in enumerate(views):
            ax = fig.add_subplot(1, len(views), k + 1,
                                 projection="3d" if s.dim == 3 else None)
            if view is not None and s.dim == 3:
                ax.view_init(elev=view[0], azim=view[1])
            draw(s, ax, title=title if k == 0 else "top view" if view == TOP else None)
        save_figure(fig, os.path.join(HERE, f"{name}.png"), dpi=100)
        plt.close(fig)
        print("wrote", name)


def mode_pictures() -> None:
    """All eight modal vectors of the cross (Figs. 2.5, 2.6), four elastic ones of the prism."""
    cross = planar_cross(gamma=0.5).with_stiffness(bars=5.0, strings=2.0)
    md = modes(cross)
    kind = ["rigid"] * 3 + ["elastic"] * 5
    fig = draw_modes(cross, [md.shape(i) for i in range(len(md))],
                     [f"{kind[i]} mode {i}: xi = {md.eigenvalues[i]:.3g} N/m"
                      for i in range(len(md))], columns=4,
                     title="planar cross: modal vectors of K (Figs. 2.5, 2.6), undeformed faint, "
                           "nodal displacements as arrows")
    save_figure(fig, os.path.join(HERE, "modes_cross.png"), dpi=90)
    plt.close(fig)
    prism = regular_prism(3).with_stiffness(bars=100.0, strings=10.0)
    md = modes(prism)
    elastic = [i for i in range(len(md)) if md.eigenvalues[i] > 1e-8 * md.eigenvalues[-1]][:4]
    fig = draw_modes(prism, [md.shape(i) for i in elastic],
                     [f"mode {i}: xi = {md.eigenvalues[i]:.3g} N/m" for i in elastic],
                     columns=4, size=3.2,
                     title="prism p=3: the four lowest elastic modes (the six rigid ones left out)")
    save_figure(fig, os.path.join(HERE, "modes_prism.png"), dpi=90)
    plt.close(fig)
    print("wrote modes_cross, modes_prism")


def main() -> None:
    structure_pictures()
    mode_pictures()


if __name__ == "__main__":
    main()
