r"""A Michell spiral of order 4, Fig. 4.1 (book line 2607), phi = pi/16, beta = pi/6.

Definition 4.1 (book line 2609): lines of length p_l join a point at radius
r_l to one at r_(l+1), with (4.1) r_(l+1) = a r_l, p_l = c r_l and, (4.2),
a = sin(beta) / sin(beta + phi), c = sin(phi) / sin(beta + phi): the angle
at the origin between two successive radii is phi, the angle at a node
between its radius (towards the origin) and the next line is beta, (4.3)-(4.4)
(book lines 2621-2623).  The spiral drawn is the outer one of the Michell
topology, nodes n_00 .. n_04 (phases 0, -phi, .., -4 phi, (4.8)), taken from
:func:`tenseg.topologies.michell_topology`.  Run it to draw the figure::

    .venv/bin/python examples/ex_fig4_01_spiral.py [out.png]
"""

from __future__ import annotations

import math
import sys
from typing import Any

import numpy as np

from tenseg.plot import render_figure
from tenseg.topologies import michell_node_index, michell_parameters, michell_topology

Q = 4
PHI = math.pi / 16
BETA = math.pi / 6
R0 = 1.0


def main(path: str | None = None) -> dict[str, Any]:
    s = michell_topology(Q, PHI, BETA, R0)
    nodes = s.nodes[:, michell_node_index(Q)[0, : Q + 1]]        # n_00 .. n_04
    a, c = michell_parameters(PHI, BETA)
    radius = np.linalg.norm(nodes, axis=0)
    length = np.linalg.norm(np.diff(nodes, axis=1), axis=0)
    out = {"phi": PHI, "beta": BETA, "a": a, "c": c, "nodes": nodes, "radius": radius,
           "length": length, "phase": np.arctan2(nodes[1], nodes[0])}
    if path:
        render_figure(draw, path, out)
    return out


def _angle_arc(ax: Any, centre: np.ndarray, start: float, stop: float, radius: float,
               text: str, color: str) -> None:
    """Mark the angle from direction ``start`` to ``stop`` (rad) at ``centre``."""
    t = np.linspace(start, stop, 30)
    ax.plot(centre[0] + radius * np.cos(t), centre[1] + radius * np.sin(t), color=color, lw=1)
    mid = 0.5 * (start + stop)
    ax.annotate(text, centre + 1.35 * radius * np.array([math.cos(mid), math.sin(mid)]),
                color=color, ha="center", va="center", fontsize=12)


def draw(out: dict[str, Any]) -> Any:
    """The figure of the numbers ``main`` returns."""
    import matplotlib.pyplot as plt

    N = out["nodes"]
    fig, ax = plt.subplots(figsize=(7.5, 6))
    for ell in range(Q + 1):
        ax.plot([0, N[0, ell]], [0, N[1, ell]], color="0.55", lw=0.8, ls="--",
                label="radii $r_\\ell$ from the origin" if ell == 0 else None)
        ax.annotate(f"$r_{ell}$", 0.55 * N[:, ell], textcoords="offset points",
                    xytext=(-4, 6), color="0.35", fontsize=10)
    ax.plot(N[0], N[1], "-o", color="black", lw=2.2, ms=5,
            label=f"spiral of order {Q}: $p_\\ell = c\\,r_\\ell$, $r_{{\\ell+1}} = a\\,r_\\ell$")
    for ell in range(Q):
        mid = 0.5 * (N[:, ell] + N[:, ell + 1])
        normal = np.array([N[1, ell + 1] - N[1, ell], N[0, ell] - N[0, ell + 1]])
        # above the line (towards 0), except p_0, whose upper side holds the beta arc
        side = -0.045 if ell == 0 else 0.035
        ax.annotate(f"$p_{ell}$", mid + side * normal / np.linalg.norm(normal),
                    ha="center", va="center", fontsize=11)
    for ell in range(Q + 1):
        ax.annotate(f"$\\mathbf{{n}}_{{0{ell}}}$", N[:, ell], textcoords="offset points",
                    xytext=(6, -12), fontsize=10)
    ax.plot([0], [0], "ks", ms=6)
    ax.annotate("$\\mathbf{0}$", (0, 0), textcoords="offset points", xytext=(-14, -4))
    # phi between the first two radii at the origin, beta at n_00 between the
    # radius back to the origin (direction pi) and the first line p_0
    phases = out["phase"]
    _angle_arc(ax, np.zeros(2), phases[1], phases[0], 0.22, "$\\phi$", "tab:blue")
    p0 = N[:, 1] - N[:, 0]
    _angle_arc(ax, N[:, 0], math.pi, math.atan2(p0[1], p0[0]) + 2 * math.pi, 0.12,
               "$\\beta$", "tab:red")
    ax.set_aspect("equal")
    ax.set_xlim(-0.12, 1.12)
    ax.set_ylim(-0.45, 0.2)
    ax.set_xlabel("x / $r_0$")
    ax.set_ylabel("y / $r_0$")
    ax.set_title("Fig. 4.1: a Michell spiral of order 4, $\\phi = \\pi/16$, $\\beta = \\pi/6$\n"
                 f"(4.2): a = {out['a']:.4f}, c = {out['c']:.4f}")
    ax.grid(alpha=0.25)
    ax.legend(loc="lower right", fontsize=9)
    fig.tight_layout()
    return fig


def test_fig4_01_spiral_geometry():
    r = main()
    # (4.2), book line 2617: a = sin(beta)/sin(beta + phi), c = sin(phi)/sin(beta + phi),
    # here 0.75832 and 0.29589 (computed, the book prints no digits); exact formulae
    np.testing.assert_allclose([r["a"], r["c"]], [0.5 / math.sin(math.radians(41.25)),
                                                 math.sin(math.radians(11.25))
                                                 / math.sin(math.radians(41.25))], rtol=1e-14)
    ell = np.arange(Q + 1)
    # (4.1), book line 2611: r_l = r0 a^l and p_l = c r_l; rtol: rounding only
    np.testing.assert_allclose(r["radius"], R0 * r["a"] ** ell, rtol=1e-13)
    np.testing.assert_allclose(r["length"], r["c"] * r["radius"][:-1], rtol=1e-13)
    # (4.3)-(4.4), book lines 2621-2623, as residuals of the drawn geometry
    rl, rn, p = r["radius"][:-1], r["radius"][1:], r["length"]
    np.testing.assert_allclose(rn * math.cos(PHI) + p * math.cos(BETA), rl, rtol=1e-13)
    np.testing.assert_allclose(rn * math.sin(PHI), p * math.sin(BETA), rtol=1e-13)
    # (4.8): node n_0l at phase -l phi; the angle at each node between its radius
    # (towards 0) and the next line is beta (Fig. 4.1)
    np.testing.assert_allclose(r["phase"], -PHI * ell, atol=1e-14)
    N = r["nodes"]
    to_origin, along = -N[:, :-1], np.diff(N, axis=1)
    cosine = np.sum(to_origin * along, axis=0) / (r["radius"][:-1] * r["length"])
    np.testing.assert_allclose(np.arccos(cosine), BETA, rtol=1e-12)
    # a < 1 since phi + 2 beta < pi (book line 2625): the spiral converges to 0
    assert PHI + 2 * BETA < math.pi and r["a"] < 1


def test_fig4_01_draws(tmp_path):
    from tenseg.plot import example_figure, marked_lines

    with example_figure(main, draw, tmp_path / "fig4_01.png") as (r, ax):
        spiral = marked_lines(ax, "o")
        assert len(spiral) == 1
        np.testing.assert_allclose(spiral[0].get_xydata().T, r["nodes"])
        # Q + 1 dashed radii, the two angle arcs, the origin
        assert sum(ln.get_linestyle() == "--" for ln in ax.lines) == Q + 1
        assert "Fig. 4.1" in ax.get_title() and ax.get_legend() is not None


if __name__ == "__main__":
    print(main(sys.argv[1] if len(sys.argv) > 1 else "fig4_01_spiral.png")["radius"])
