r"""Constant-width T-Bar column with the yield limit: mu_n over n, (3.23) and (3.26), Fig. 3.14.

Book line 1833, Sec. 3.2.4.  l0/w = 10, steel bars and strings.  Beyond
:math:`n^{**}` of (3.26) the axial bars yield before they buckle and (3.23)
no longer holds; with one material :math:`2^{n^{**}} = 1/\epsilon`.  The
green area lies right of the points :math:`(n^{**}, \mu_{n^{**}})`
(triangles) of the curves: there yielding is the mode of failure.  Squares:
the optimum on :math:`n \le n^{**}`, "the smaller of the two numbers
computed from (3.23) and (3.26)" (book line 1821).  Run it to draw the
figure::

    .venv/bin/python examples/ex_fig3_14_tbar_yield.py [out.png]
"""

from __future__ import annotations

import sys
from typing import Any

import numpy as np

from tenseg.design.tbar import constant_width_complexity, tbar_yield_limit
from tenseg.materials import STEEL, load_for_epsilon
from tenseg.plot import MarkedPoints, plot_mass_ratio_curves, render_figure

ASPECT = 10.0
LENGTH = 1.0
EPS = (0.001, 0.005, 0.01, 0.02, 0.05)
COLORS = {0.001: "C0", 0.005: "C1", 0.01: "C4", 0.02: "green", 0.05: "red"}
N_MAX = 12


def main(path: str | None = None) -> dict[str, Any]:
    n = np.arange(1, N_MAX + 1)
    out: dict[str, Any] = {"n": n}
    for eps in EPS:
        f = load_for_epsilon(eps, LENGTH, bars=STEEL)
        n_y = tbar_yield_limit(f, LENGTH, material=STEEL)
        c = constant_width_complexity(ASPECT, eps, n_max=N_MAX, yield_limit=n_y)
        free = constant_width_complexity(ASPECT, eps, n_max=N_MAX)
        out[eps] = {"mu": c.mass_ratio, "load": f, "n_yield": n_y,
                    "mu_yield": float(np.interp(n_y, n, c.mass_ratio)),
                    "optimal_n": c.optimal_n, "optimal_mu": c.optimal_mass_ratio,
                    "buckling_optimal_n": free.optimal_n, "limit_n": c.limit_n}
    if path:
        render_figure(draw, path, out)
    return out


def draw(out: dict[str, Any]) -> Any:
    """The figure of the numbers ``main`` returns."""
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7.5, 5.4))
    n, cs = out["n"], [out[eps] for eps in EPS]
    top = 0.7
    locus = sorted((c["n_yield"], c["mu_yield"]) for c in cs)
    # right of the points (n**, mu(n**)), down to the axis and up to the top of the frame
    right = n[-1] + 0.5
    xs = [p[0] for p in locus] + [locus[-1][0], right, right, locus[0][0]]
    ys = [p[1] for p in locus] + [0.0, 0.0, top, top]
    ax.fill(xs, ys, color="green", alpha=0.15, lw=0, label="yielding governs ($n > n^{**}$)")
    plot_mass_ratio_curves(
        ax, [(n, c["mu"], c["optimal_n"], c["optimal_mu"]) for c in cs],
        labels=[f"$\\epsilon$ = {eps:g}: $n^{{**}}$ = {c['n_yield']:.2f}"
                for eps, c in zip(EPS, cs, strict=True)],
        colors=[COLORS[e] for e in EPS],
        marks=[MarkedPoints([c["n_yield"] for c in cs], "$n^{**}$ (3.26)",
                            y=[c["mu_yield"] for c in cs], marker="^", size=8)],
        optimum_label="optimum on $n \\leq n^{**}$", optimum_size=9, reference=None,
        xlim=(0.5, n[-1] + 0.5), ylim=(0, top),
        title=f"Constant-width T-Bar column, steel: $\\mu_n$ versus n, $\\ell_0/w$ = "
              f"{ASPECT:g}, yield limit (book Fig. 3.14)", title_size=10.5,
        legend={"below": 3})
    fig.tight_layout()
    return fig


def test_fig3_14_numbers():
    out = main()
    for eps in EPS:
        c = out[eps]
        # one material: 2^n** = 1 / eps, (3.26) (book line 1814)
        assert abs(2.0 ** c["n_yield"] * eps - 1) < 1e-12
        assert c["limit_n"] == int(np.floor(c["n_yield"]))
        # the optimum is the smaller of the buckling optimum and n** (book line 1821)
        assert c["optimal_n"] == min(c["buckling_optimal_n"], c["limit_n"])
    assert [out[e]["optimal_n"] for e in EPS] == [9, 7, 6, 5, 3]


def test_fig3_14_draws(tmp_path):
    from tenseg.plot import example_figure, labelled_lines

    with example_figure(main, draw, tmp_path / "fig3_14.png") as (out, ax):
        curves = labelled_lines(ax, "$\\epsilon$")
        assert len(curves) == len(EPS)
        np.testing.assert_array_equal(curves[0].get_ydata(), out[0.001]["mu"])
        assert len(ax.patches) == 1 and ax.patches[0].get_facecolor()[1] > 0.4  # the green area
        assert "Fig. 3.14" in ax.get_title()



if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "fig3_14_tbar_yield.png")
