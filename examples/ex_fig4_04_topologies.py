r"""Michell topologies of order 8, Fig. 4.4 (book line 2680).

The caption gives only q = 8; the text (book line 2916) gives the total
angles, q phi = pi/6 for (a) and q phi = 2 pi/3 for (b), so phi = pi/48 and
pi/12.  The book does not give beta: it is taken as pi/6, the value of every
other figure of Secs. 4.1-4.3 (Figs. 4.1-4.3, 4.6).  q phi is read as the
text defines it in Sec. 4.5, the half-span of the foundation (the nodes lie at
phases -q phi .. q phi); the same sentence calls the truss of Fig. 4.3
"q phi = pi/2" where its q phi is pi/4 (ERRATA 19), so (a) and (b) may also
be meant as whole spans, i.e. q phi = pi/12 and pi/3: ``main(half_span=False)``
draws that reading.  "As q phi -> 0 the Michell topology approaches a standard
triangular-shaped trellis" (book line 2676): the outer spiral turns by
(q - 1) phi in all, 26.25 deg in (a) against 105 deg in (b).  Spirals are drawn
black, conjugates grey.  Run it to draw the figure::

    .venv/bin/python examples/ex_fig4_04_topologies.py [out.png]
"""

from __future__ import annotations

import math
import sys
from typing import Any

import numpy as np

from tenseg.plot import render_figure
from tenseg.topologies import michell_node_index, michell_parameters, michell_topology

Q = 8
BETA = math.pi / 6          # not given for Fig. 4.4: the chapter's value
TOTAL_ANGLES = {"a": math.pi / 6, "b": 2 * math.pi / 3}   # q phi, book line 2916
R0 = 1.0


def case_numbers(total_angle: float, beta: float = BETA, q: int = Q) -> dict[str, Any]:
    """Nodes, members and foundation of the topology of order q with q phi = total_angle."""
    phi = total_angle / q
    s = michell_topology(q, phi, beta, R0)
    names = np.array((s.bar_names or ()) + (s.string_names or ()))
    z = s.nodes[0] + 1j * s.nodes[1]
    idx = michell_node_index(q)
    outer = z[idx[0, : q + 1]]                      # the outer spiral n_00 .. n_0q
    heading = np.unwrap(np.angle(np.diff(outer)))
    a, c = michell_parameters(phi, beta)
    return {"phi": phi, "beta": beta, "total_angle": total_angle, "a": a, "c": c,
            "rho": a ** q, "nodes": s.nodes, "members": s.members,
            "spiral": np.char.startswith(names, "m_"), "support": s.topology.supported_nodes,
            "support_phase": np.sort(np.angle(z[s.topology.supported_nodes])),
            "lengths": s.lengths, "names": names,
            "outer_turning": float(heading[0] - heading[-1])}


def main(path: str | None = None, *, half_span: bool = True) -> dict[str, Any]:
    scale = 1.0 if half_span else 0.5
    out = {key: case_numbers(scale * angle) for key, angle in TOTAL_ANGLES.items()}
    if path:
        render_figure(draw, path, out)
    return out


def _draw_case(r: dict[str, Any], ax: Any) -> None:
    from matplotlib.collections import LineCollection

    N, pairs, spiral = r["nodes"], r["members"], r["spiral"]
    seg = np.stack([N[:, pairs[:, 0]].T, N[:, pairs[:, 1]].T], axis=1)
    ax.add_collection(LineCollection(seg[spiral], colors="black", linewidths=1.2,
                                     label="spirals $\\mathbf{m}_{ik}$"))
    ax.add_collection(LineCollection(seg[~spiral], colors="0.55", linewidths=1.2,
                                     label="conjugates $\\overline{\\mathbf{m}}_{ik}$"))
    span = r["total_angle"]
    rq = R0 * r["rho"]
    t = np.linspace(-1.03 * span, 1.03 * span, 80)
    ax.plot(rq * np.cos(t), rq * np.sin(t), color="tab:green", lw=3, alpha=0.35,
            label="foundation $r_8$")
    ends = rq * np.exp(1j * np.array([-span, span]))
    ax.plot([ends[0].real, 0, ends[1].real], [ends[0].imag, 0, ends[1].imag],
            color="tab:green", lw=0.8, ls="--", label="span")
    ax.plot([0], [0], "ks", ms=4)
    fixed = r["support"]
    ax.scatter(*N[:, fixed], marker="^", s=30, facecolors="none", edgecolors="green",
               linewidths=1.0, zorder=4)
    ax.scatter(*N[:, ~fixed], s=6, color="black", zorder=3)
    ax.set_aspect("equal")
    ax.autoscale_view()
    ax.set_xlabel("x / $r_0$")
    ax.set_ylabel("y / $r_0$")
    ax.grid(alpha=0.25)


def draw(out: dict[str, Any]) -> Any:
    """The figure of the numbers ``main`` returns: one panel per case."""
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(12, 4.2))
    for ax, (key, r) in zip(axes, out.items(), strict=True):
        _draw_case(r, ax)
        ax.set_title(f"({key}) $q\\phi$ = {math.degrees(r['total_angle']):g}$^\\circ$: "
                     f"$\\phi$ = {math.degrees(r['phi']):.4g}$^\\circ$, "
                     f"$\\beta$ = {math.degrees(r['beta']):g}$^\\circ$, "
                     f"$\\rho = r_8/r_0$ = {r['rho']:.3f}", fontsize=10)
    fig.suptitle("Fig. 4.4: Michell topologies of order 8 (72 members each; "
                 "$\\beta$ not given in the book, taken as $\\pi/6$)")
    handles, labels = axes[0].get_legend_handles_labels()
    # the span differs per panel: its entry is the dashed lines of each panel
    labels[-1] = "radii to the outermost supports, phases $\\pm q\\phi$"
    fig.legend(handles, labels, loc="lower center", ncol=4, fontsize=9)
    fig.tight_layout(rect=(0, 0.07, 1, 1))
    return fig


def test_fig4_04_topologies():
    r = main()
    for key, case in r.items():
        # book line 2916: q phi = pi/6 (a) and 2 pi/3 (b)
        assert math.isclose(Q * case["phi"], TOTAL_ANGLES[key])
        # Definition 4.2: q (q + 1) = 72 members on (q + 1)(q + 2)/2 = 45 nodes, 9 supported
        assert len(case["members"]) == 72 and case["nodes"].shape[1] == 45
        assert int(case["support"].sum()) == Q + 1 and case["spiral"].sum() == 36
        # foundation at phases -q phi .. q phi and radius rho r0 = a^q r0 (4.1)
        np.testing.assert_allclose(case["support_phase"],
                                   np.linspace(-TOTAL_ANGLES[key], TOTAL_ANGLES[key], Q + 1),
                                   atol=1e-14)
        band = np.array([int(i) + int(k) for _, i, k in np.char.split(case["names"], "_")])
        # (4.10): every member of band i + k is p_(i+k) = c a^(i+k) r0 long
        np.testing.assert_allclose(case["lengths"], case["c"] * R0 * case["a"] ** band,
                                   rtol=1e-13)
    # the trellis limit (book line 2676): the outer spiral turns by (q - 1) phi,
    # 26.25 deg for (a) and 105 deg for (b)
    np.testing.assert_allclose(math.degrees(r["a"]["outer_turning"]), 26.25, rtol=1e-12)
    np.testing.assert_allclose(math.degrees(r["b"]["outer_turning"]), 105.0, rtol=1e-12)
    # rho = (sin beta / sin(beta + phi))^8: 0.4304 for (a), exactly 1/16 for (b) (a = 1/sqrt 2)
    np.testing.assert_allclose([r["a"]["rho"], r["b"]["rho"]], [0.4303762, 1 / 16], rtol=2e-7)


def test_fig4_04_whole_span_reading():
    r = main(half_span=False)
    # the ERRATA 19 reading: pi/6 and 2 pi/3 as whole spans 2 q phi
    np.testing.assert_allclose([Q * r["a"]["phi"], Q * r["b"]["phi"]],
                               [math.pi / 12, math.pi / 3], rtol=1e-14)


def test_fig4_04_draws(tmp_path):
    from matplotlib.collections import LineCollection

    from tenseg.plot import example_figure

    with example_figure(main, draw, tmp_path / "fig4_04.png") as (r, first):
        fig = first.figure
        assert len(fig.axes) == 2 and "Fig. 4.4" in fig.texts[0].get_text() and fig.legends
        for ax, case in zip(fig.axes, r.values(), strict=True):
            segs = [c.get_segments() for c in ax.collections if isinstance(c, LineCollection)]
            assert [len(s) for s in segs] == [36, 36]
            np.testing.assert_allclose(np.vstack(segs[0] + segs[1])[:, 0].max(), R0)
            assert f"{math.degrees(case['total_angle']):g}" in ax.get_title()


if __name__ == "__main__":
    print({k: v["rho"] for k, v in main(sys.argv[1] if len(sys.argv) > 1
                                        else "fig4_04_topologies.png").items()})
