r"""Michell spirals of order 0 .. 4, Fig. 4.2 (book line 2633), phi = pi/16, beta = pi/6.

The spiral of order q - i of the Michell topology of order q = 4 joins the
nodes n_i0, n_i1, .., n_i,q-i (book line 2635: n_00 .. n_04 is of order 4,
n_10 .. n_13 of order 3, n_30 n_31 of order 1, the single node n_40 of order
0).  Nodes on one radius have one magnitude, (4.5), and differ by a phase
2 m phi, (4.6) (book lines 2640-2644).  The nodes are those of
:func:`tenseg.topologies.michell_topology`.  Run it to draw the figure::

    .venv/bin/python examples/ex_fig4_02_spirals.py [out.png]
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
    idx = michell_node_index(Q)
    # spiral of order Q - i: the nodes n_i0 .. n_i,Q-i
    spirals = {Q - i: s.nodes[:, idx[i, : Q - i + 1]] for i in range(Q + 1)}
    z = s.nodes[0] + 1j * s.nodes[1]
    node = {(i, k): complex(z[idx[i, k]]) for i in range(Q + 1) for k in range(Q + 1 - i)}
    out = {"phi": PHI, "beta": BETA, "a": michell_parameters(PHI, BETA)[0], "spirals": spirals,
           "node": node}
    if path:
        render_figure(draw, path, out)
    return out


def draw(out: dict[str, Any]) -> Any:
    """The figure of the numbers ``main`` returns."""
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(8.5, 5.5))
    for ell in range(Q + 1):
        # the arc through the nodes of band ell, phases -ell phi .. ell phi (4.8)
        t = np.linspace(-(ell + 0.4) * PHI, (ell + 0.4) * PHI, 60)
        r = R0 * out["a"] ** ell
        ax.plot(r * np.cos(t), r * np.sin(t), color="0.7", lw=0.7, ls=":",
                label="radii $r_\\ell = a^\\ell r_0$, (4.5)" if ell == 0 else None)
    colors = plt.get_cmap("viridis")(np.linspace(0.0, 0.85, Q + 1))
    for order, color in zip(sorted(out["spirals"], reverse=True), colors, strict=True):
        N = out["spirals"][order]
        ax.plot(N[0], N[1], "-o", color=color, lw=2, ms=6 if order else 9,
                label=f"order {order}: " + (f"$\\mathbf{{n}}_{{{Q - order}0}}$ .. "
                                            f"$\\mathbf{{n}}_{{{Q - order}{order}}}$"
                                            if order else f"$\\mathbf{{n}}_{{{Q}0}}$ alone"))
    for (i, k), zik in out["node"].items():
        ax.annotate(f"$\\mathbf{{n}}_{{{i}{k}}}$", (zik.real, zik.imag),
                    textcoords="offset points", xytext=(5, 5), fontsize=9)
    ax.set_aspect("equal")
    ax.set_xlabel("x / $r_0$")
    ax.set_ylabel("y / $r_0$")
    ax.set_title("Fig. 4.2: Michell spirals of order 0, 1, 2, 3 and 4, "
                 "$\\phi = \\pi/16$, $\\beta = \\pi/6$")
    ax.grid(alpha=0.25)
    ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=9)
    fig.tight_layout()
    return fig


def test_fig4_02_spirals():
    r = main()
    node, a = r["node"], r["a"]
    # book line 2635: order 4 is n_00..n_04, order 3 n_10..n_13, order 1 n_30 n_31, order 0 n_40
    assert sorted(r["spirals"]) == [0, 1, 2, 3, 4]
    for order, N in r["spirals"].items():
        assert N.shape == (2, order + 1)
    np.testing.assert_allclose(r["spirals"][1][:, 0], [node[3, 0].real, node[3, 0].imag])
    np.testing.assert_allclose(r["spirals"][0][:, 0], [node[4, 0].real, node[4, 0].imag])
    for (i, k), z in node.items():
        # (4.8), book line 2654: n_ik = r_(i+k) e^(j (i - k) phi), r_l = a^l r0 (4.1)
        assert abs(z - R0 * a ** (i + k) * np.exp(1j * (i - k) * PHI)) < 1e-14
        # (4.5), book line 2640: equal magnitudes on a radius; (4.6), line 2644: a phase 2 m phi
        for m in range(-i, k + 1):
            assert abs(abs(node[i + m, k - m]) - abs(z)) < 1e-14
            assert abs(node[i + m, k - m] - np.exp(2j * m * PHI) * z) < 1e-14
    # each spiral is a Michell spiral, (4.1)-(4.2): successive radii shrink by a,
    # successive lines have length c r_l and turn by phi
    c = math.sin(PHI) / math.sin(BETA + PHI)
    for N in r["spirals"].values():
        zs = N[0] + 1j * N[1]
        np.testing.assert_allclose(np.abs(zs[1:]) / np.abs(zs[:-1]), a, rtol=1e-13)
        np.testing.assert_allclose(np.abs(np.diff(zs)), c * np.abs(zs[:-1]), rtol=1e-13)


def test_fig4_02_draws(tmp_path):
    from tenseg.plot import example_figure, marked_lines

    with example_figure(main, draw, tmp_path / "fig4_02.png") as (r, ax):
        drawn = marked_lines(ax, "o")
        assert len(drawn) == Q + 1          # one line per spiral, order 4 down to 0
        for ln, order in zip(drawn, range(Q, -1, -1), strict=True):
            np.testing.assert_allclose(ln.get_xydata().T, r["spirals"][order])
        assert "Fig. 4.2" in ax.get_title() and ax.get_legend() is not None


if __name__ == "__main__":
    print(main(sys.argv[1] if len(sys.argv) > 1 else "fig4_02_spirals.png")["spirals"][4])
