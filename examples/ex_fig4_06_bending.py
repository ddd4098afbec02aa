r"""Michell topology of order 4 under a bending load, Fig. 4.6 (book line 2818).

phi = pi/16, beta = pi/6, a single load w = w e^(j theta) at n_00.  Theorem
4.2 (book line 2798): for beta < |theta| < pi - beta every spiral force and
its conjugate have opposite signs, t_ik f_ik < 0; for beta < theta < pi - beta
all conjugates are in compression (t_ik > 0) and all spirals in tension
(f_ik < 0), whatever the magnitude of the load — the shaded cone of the
figure, 30..150 deg here; beta - pi < theta < -beta reverses every member.
The members are drawn for pure bending, theta = pi/2 (book line 2820), with
the forces of (4.14)-(4.17) from :func:`tenseg.topologies.michell_forces`;
they are checked against the general equilibrium solver.

Colours: the caption's, *blue* compression and *red* tension.  This is the
reverse of :func:`tenseg.plot.draw`, which draws bars (compression) dark red
and strings (tension) blue; the figure follows the book so that it can be
read against its caption, and says so in its legend.  Line widths grow with
the force.  Example 4.1 (book line 2724, q = 1): both members in tension for
|theta| < beta, both in compression for |theta - pi| < beta, one of each
(bending) otherwise.  Run it to draw the figure::

    .venv/bin/python examples/ex_fig4_06_bending.py [out.png]
"""

from __future__ import annotations

import math
import sys
from typing import Any

import numpy as np

import tenseg
from tenseg.plot import render_figure
from tenseg.topologies import michell_forces, michell_topology

Q = 4
PHI = math.pi / 16
BETA = math.pi / 6
THETA = math.pi / 2          # pure bending
W = 1.0
R0 = 1.0
COMPRESSION = "tab:blue"     # the book's colours (caption of Fig. 4.6)
TENSION = "tab:red"


def main(path: str | None = None) -> dict[str, Any]:
    s = michell_topology(Q, PHI, BETA, R0, theta=THETA, w=W)
    f, t = michell_forces(Q, PHI, BETA, THETA, W)
    names = np.array((s.bar_names or ()) + (s.string_names or ()))
    # the member's force in the book's sign, compression positive (Example 4.1)
    compression = -np.asarray(s.member_forces)
    solved = tenseg.solve_member_forces(s)
    out = {"structure": s, "f": f, "t": t, "names": names, "compression": compression,
           "solver_compression": -solved.force, "solver_residual": solved.residual,
           "cone_deg": (math.degrees(BETA), math.degrees(math.pi - BETA))}
    if path:
        render_figure(draw, path, out)
    return out


def draw(out: dict[str, Any]) -> Any:
    """The figure of the numbers ``main`` returns."""
    import matplotlib.pyplot as plt
    from matplotlib.collections import LineCollection
    from matplotlib.patches import Wedge

    s, force = out["structure"], out["compression"]
    N, pairs = s.nodes, s.members
    seg = np.stack([N[:, pairs[:, 0]].T, N[:, pairs[:, 1]].T], axis=1)
    width = 1.0 + 3.0 * np.abs(force) / np.abs(force).max()
    fig, ax = plt.subplots(figsize=(11, 4.6))
    lo, hi = out["cone_deg"]
    ax.add_patch(Wedge((R0, 0.0), 0.3, lo, hi, color="0.6", alpha=0.35, lw=0,
                       label=f"$\\beta < \\theta < \\pi - \\beta$ ({lo:g}..{hi:g}$^\\circ$): "
                             "these member signs"))
    ax.add_patch(Wedge((R0, 0.0), 0.3, lo - 180, hi - 180, fill=False, hatch="///",
                       edgecolor="0.6", lw=0,
                       label="$\\beta - \\pi < \\theta < -\\beta$: every sign reversed"))
    comp = force > 0
    ax.add_collection(LineCollection(seg[comp], colors=COMPRESSION, linewidths=width[comp],
                                     capstyle="round",
                                     label="compression (bars; book's blue)"))
    ax.add_collection(LineCollection(seg[~comp], colors=TENSION, linewidths=width[~comp],
                                     capstyle="round",
                                     label="tension (strings; book's red)"))
    for k in range(len(pairs)):
        mid = seg[k].mean(axis=0)
        ax.annotate(f"{force[k]:+.2f}", mid, fontsize=7, ha="center", va="center",
                    color="black", bbox={"boxstyle": "round,pad=0.1", "fc": "white",
                                         "ec": "none", "alpha": 0.8})
    fixed = s.topology.supported_nodes
    ax.scatter(*N[:, fixed], marker="^", s=70, facecolors="none", edgecolors="green",
               linewidths=1.5, zorder=4, label="foundation supports")
    ax.scatter(*N[:, ~fixed], s=12, color="black", zorder=3)
    ax.annotate("", xy=(R0 + 0.25 * math.cos(THETA), 0.25 * math.sin(THETA)), xytext=(R0, 0),
                arrowprops={"arrowstyle": "-|>", "color": "darkorange", "lw": 2})
    ax.plot([], [], color="darkorange", lw=2,
            label="load $\\mathbf{w}$ at $\\mathbf{n}_{00}$, $\\theta = \\pi/2$ (pure bending)")
    ax.set_aspect("equal")
    ax.set_xlim(0.15, 1.35)
    ax.set_ylim(-0.34, 0.34)
    ax.set_xlabel("x / $r_0$")
    ax.set_ylabel("y / $r_0$")
    ax.set_title("Fig. 4.6: Michell topology of order 4, $\\phi = \\pi/16$, $\\beta = \\pi/6$, "
                 "in bending\nmember forces / w (compression +), (4.14)-(4.17)")
    ax.grid(alpha=0.25)
    ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=8.5)
    fig.text(0.99, 0.01, "colours as the book's caption; tenseg.plot.draw uses the reverse "
             "(bars dark red, strings blue)", ha="right", fontsize=7, color="0.4")
    fig.tight_layout()
    return fig


def test_fig4_06_theorem_4_2_signs():
    r = main()
    f, t = r["f"], r["t"]
    band = np.add.outer(np.arange(Q), np.arange(Q)) < Q
    # Theorem 4.2 (book line 2798), theta = pi/2: conjugates compressed, spirals in tension
    assert np.all(t[band] > 0) and np.all(f[band] < 0)
    names, force = r["names"], r["compression"]
    spiral = np.char.startswith(names, "m_")
    assert np.all(force[~spiral] > 0) and np.all(force[spiral] < 0)
    # the same pattern for every direction inside the cone and any magnitude
    for theta in np.linspace(BETA + 1e-3, math.pi - BETA - 1e-3, 9):
        for w in (1e-3, 1.0, 1e4):
            fq, tq = michell_forces(Q, PHI, BETA, theta, w)
            assert np.all(tq[band] > 0) and np.all(fq[band] < 0)
            fr, tr = michell_forces(Q, PHI, BETA, -theta, w)     # the reversed cone
            assert np.all(tr[band] < 0) and np.all(fr[band] > 0)
    # outside the cone the signs mix: at theta = beta/2 not every t_ik f_ik < 0
    fo, to = michell_forces(Q, PHI, BETA, BETA / 2, W)
    assert not np.all(fo[band] * to[band] < 0)


def test_fig4_06_forces_against_general_solver():
    r = main()
    # the recursion's forces are those of equilibrium on the generated truss
    # (foundation nodes supported): statically determinate, rounding only
    np.testing.assert_allclose(r["compression"], r["solver_compression"], rtol=1e-10,
                               atol=1e-12)
    assert r["solver_residual"] < 1e-12


def test_fig4_06_example_4_1_and_volume():
    # Example 4.1 (book line 2724): t_00 = w sin(theta - beta)/sin 2beta,
    # f_00 = -w sin(theta + beta)/sin 2beta; at theta = pi/2, beta = pi/6: t = 1, f = -1
    f1, t1 = michell_forces(1, PHI, BETA, THETA, W)
    np.testing.assert_allclose([t1[0, 0], f1[0, 0]], [1.0, -1.0], rtol=1e-14)
    r = main()
    np.testing.assert_allclose([r["t"][0, 0], r["f"][0, 0]], [1.0, -1.0], rtol=1e-14)
    # Example 4.1's three cases: tension, compression, bending
    for theta, kind in ((0.5 * BETA, "tension"), (math.pi - 0.5 * BETA, "compression"),
                        (THETA, "bending")):
        fq, tq = michell_forces(1, PHI, BETA, theta, W)
        signs = {(True, True): "compression", (False, False): "tension"}
        assert signs.get((tq[0, 0] > 0, fq[0, 0] > 0), "bending") == kind
    # the drawn forces give Theorem 4.3's volume sum (t - f) p = q J_1 (4.25),
    # J_1 / (r0 w) = sin(theta) sin(phi) / (sin(beta) sin(beta + phi)) (Example 4.2)
    s = r["structure"]
    total = float(np.sum(np.abs(r["compression"]) * s.lengths))
    j1 = math.sin(THETA) * math.sin(PHI) / (math.sin(BETA) * math.sin(BETA + PHI))
    np.testing.assert_allclose(total, Q * R0 * W * j1, rtol=1e-13)


def test_fig4_06_draws(tmp_path):
    from matplotlib.collections import LineCollection
    from matplotlib.colors import to_rgba

    from tenseg.plot import example_figure

    with example_figure(main, draw, tmp_path / "fig4_06.png") as (r, ax):
        comp, tens = [c for c in ax.collections if isinstance(c, LineCollection)]
        # compression blue, tension red, as the book's caption
        assert tuple(comp.get_colors()[0]) == to_rgba(COMPRESSION)
        assert tuple(tens.get_colors()[0]) == to_rgba(TENSION)
        n_comp = int((r["compression"] > 0).sum())
        assert len(comp.get_segments()) == n_comp == 10 and len(tens.get_segments()) == 10
        assert len(ax.patches) == 2          # the shaded and the hatched cones
        assert "Fig. 4.6" in ax.get_title() and ax.get_legend() is not None


if __name__ == "__main__":
    print(main(sys.argv[1] if len(sys.argv) > 1 else "fig4_06_bending.png")["compression"])
