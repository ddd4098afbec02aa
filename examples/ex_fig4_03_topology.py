r"""The Michell topology of order 4, Fig. 4.3 (book line 2657), phi = pi/16, beta = pi/6.

Definition 4.2 (book line 2674): the spirals of order <= q, members
m_ik = n_ik - n_i,k+1 (4.7), and their mirror images about the axis 0 - n_00,
the conjugates conj(m_ik) = n_ki - n_k+1,i (4.9); every member of band
i + k has length p_(i+k) and m_ik = p_(i+k) e^(j [beta + (i - k) phi]) (4.10).
The q + 1 nodes of radius r_q are the foundation (supports); the truss has
q (q + 1) = 20 members and q (q + 1)/2 = 10 free nodes, so it is statically
determinate.  The foundation nodes lie at phases -q phi .. q phi: the text's
"q phi = pi/2" for this truss (book line 2916) is the whole support span 2 q phi;
q phi itself is pi/4 (ERRATA 19).  Spirals are drawn black, conjugates grey
(compression and tension are Fig. 4.6).  Run it to draw the figure::

    .venv/bin/python examples/ex_fig4_03_topology.py [out.png]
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


def topology_numbers(q: int, phi: float, beta: float, r0: float = R0) -> dict[str, Any]:
    """Nodes, members (split into spirals and conjugates) and supports of the generator."""
    s = michell_topology(q, phi, beta, r0)
    names = np.array((s.bar_names or ()) + (s.string_names or ()))
    spiral = np.char.startswith(names, "m_")
    support = s.topology.supported_nodes
    z = s.nodes[0] + 1j * s.nodes[1]
    return {"q": q, "phi": phi, "beta": beta, "structure": s, "nodes": s.nodes,
            "members": s.members, "names": names, "spiral": spiral, "support": support,
            "lengths": s.lengths, "support_phase": np.sort(np.angle(z[support])),
            "index": michell_node_index(q), "a": michell_parameters(phi, beta)[0]}


def main(path: str | None = None) -> dict[str, Any]:
    out = topology_numbers(Q, PHI, BETA)
    if path:
        render_figure(draw, path, out)
    return out


def draw_topology(out: dict[str, Any], ax: Any, *, labels: bool = True) -> None:
    """Spirals black, conjugates grey, foundation arc and supports, node labels."""
    from matplotlib.collections import LineCollection

    N, pairs, spiral = out["nodes"], out["members"], out["spiral"]
    seg = np.stack([N[:, pairs[:, 0]].T, N[:, pairs[:, 1]].T], axis=1)
    ax.add_collection(LineCollection(seg[spiral], colors="black", linewidths=1.8,
                                     label="spirals $\\mathbf{m}_{ik}$ (4.7)"))
    ax.add_collection(LineCollection(seg[~spiral], colors="0.55", linewidths=1.8,
                                     label="conjugates $\\overline{\\mathbf{m}}_{ik}$ (4.9)"))
    q, phi = out["q"], out["phi"]
    rq = R0 * out["a"] ** q
    t = np.linspace(-q * phi - 0.25 * phi, q * phi + 0.25 * phi, 80)
    ax.plot(rq * np.cos(t), rq * np.sin(t), color="tab:green", lw=3, alpha=0.35,
            label=(f"foundation $r_q$, phases $\\pm q\\phi = \\pm$"
                   f"{math.degrees(q * phi):g}$^\\circ$"))
    # the origin, the axis 0 - n_00 and the radii to the outermost foundation nodes
    ends = rq * np.exp(1j * np.array([-q * phi, q * phi]))
    ax.plot([ends[0].real, 0, ends[1].real], [ends[0].imag, 0, ends[1].imag], color="tab:green",
            lw=0.8, ls="--")
    ax.plot([0, R0], [0, 0], color="0.6", lw=0.7, ls=":")
    ax.plot([0], [0], "ks", ms=5)
    ax.annotate("$\\mathbf{0}$", (0, 0), textcoords="offset points", xytext=(-12, -4))
    fixed = out["support"]
    ax.scatter(*N[:, fixed], marker="^", s=70, facecolors="none", edgecolors="green",
               linewidths=1.5, zorder=4, label=f"supports ({int(fixed.sum())})")
    ax.scatter(*N[:, ~fixed], s=14, color="black", zorder=3)
    if labels:
        idx = out["index"]
        for i, k in zip(*np.nonzero(idx >= 0), strict=True):
            ax.annotate(f"$\\mathbf{{n}}_{{{i}{k}}}$", N[:, idx[i, k]], textcoords="offset points",
                        xytext=(4, 5), fontsize=8)
    ax.set_aspect("equal")
    ax.autoscale_view()
    ax.set_xlabel("x / $r_0$")
    ax.set_ylabel("y / $r_0$")
    ax.grid(alpha=0.25)


def draw(out: dict[str, Any]) -> Any:
    """The figure of the numbers ``main`` returns."""
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(8.5, 5.5))
    draw_topology(out, ax)
    ax.set_title("Fig. 4.3: Michell topology of order 4, $\\phi = \\pi/16$, $\\beta = \\pi/6$\n"
                 f"{len(out['members'])} members, {int((~out['support']).sum())} free nodes")
    ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=9)
    fig.tight_layout()
    return fig


def test_fig4_03_topology():
    r = main()
    N, pairs, spiral, names = r["nodes"], r["members"], r["spiral"], r["names"]
    # Definition 4.2 (book line 2674): q (q + 1) members, half spirals; (q+1)(q+2)/2 nodes
    assert len(pairs) == Q * (Q + 1) == 20 and spiral.sum() == 10
    assert N.shape[1] == (Q + 1) * (Q + 2) // 2 and r["support"].sum() == Q + 1
    # statically determinate: 2 equations per free node, one unknown per member
    assert 2 * int((~r["support"]).sum()) == len(pairs)
    z = N[0] + 1j * N[1]
    a = r["a"]
    c = math.sin(PHI) / math.sin(BETA + PHI)
    for (name, (u, v)) in zip(names, pairs, strict=True):
        kind, i, k = name.split("_")
        i, k = int(i), int(k)
        m = z[u] - z[v]
        p = c * R0 * a ** (i + k)                       # (4.1): p_l = c r_l
        expected = p * np.exp(1j * (BETA + (i - k) * PHI))   # (4.10), book line 2668
        if kind == "mbar":                               # (4.9), book line 2664
            expected = np.conj(expected)
        assert abs(m - expected) < 1e-14, name
    # (4.9) as printed: conj(n_ik - n_i,k+1) = n_ki - n_k+1,i
    idx = r["index"]
    for i in range(Q):
        for k in range(Q - i):
            lhs = np.conj(z[idx[i, k]] - z[idx[i, k + 1]])
            assert abs(lhs - (z[idx[k, i]] - z[idx[k + 1, i]])) < 1e-15
    # the foundation spans -q phi .. q phi: q phi = pi/4, the whole span pi/2
    # (book line 2916 prints "q phi = pi/2", ERRATA 19)
    np.testing.assert_allclose(r["support_phase"], np.linspace(-Q * PHI, Q * PHI, Q + 1),
                               atol=1e-14)
    assert math.isclose(Q * PHI, math.pi / 4)
    np.testing.assert_allclose(np.abs(z[r["support"]]), R0 * a ** Q, rtol=1e-14)


def test_fig4_03_draws(tmp_path):
    from matplotlib.collections import LineCollection

    from tenseg.plot import example_figure

    with example_figure(main, draw, tmp_path / "fig4_03.png") as (r, ax):
        segs = [c.get_segments() for c in ax.collections if isinstance(c, LineCollection)]
        assert [len(s) for s in segs] == [10, 10]       # spirals, conjugates
        # the foundation arc, the support span, the axis 0 - n_00, the origin
        assert len(ax.lines) == 4
        assert "Fig. 4.3" in ax.get_title() and ax.get_legend() is not None
        assert int(r["support"].sum()) == 5


if __name__ == "__main__":
    print(main(sys.argv[1] if len(sys.argv) > 1 else "fig4_03_topology.png")["support_phase"])
