r"""Unit-self-similar three-bar prism columns: mu_n over n, (3.52)-(3.53), Fig. 3.32 (line 2246).

.. math:: \mu_n = \frac{\sqrt p}{n z^5}\left(\frac{n^2 + 2z^4 + n^2\sin(\pi/p)}{2}\right)^{5/4}
          + \epsilon\left(1 + \frac{n^2[1+\sin(\pi/p)]}{2z^4}\right),\qquad z^2 = \ell_0/w,

for p = 3, eps = 0.001 and l0/w = 5, 10, 100 (Example 3.15).  Squares mark the
global (integer) minima, 0.0405 at n = 82 for l0/w = 100; triangles mark (3.54)'s
n* = 4, 8, 84.  Run it to draw the figure::

    .venv/bin/python examples/ex_fig3_32_prism_column.py [out.png]
"""

from __future__ import annotations

import sys
from typing import Any

import numpy as np

from tenseg.design.column import column_mass_ratios, column_optimal_units
from tenseg.plot import MarkedPoints, plot_mass_ratio_curves, render_figure

EPS = 0.001
ASPECTS = (5.0, 10.0, 100.0)
N_MAX = 200


def main(path: str | None = None) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for a in ASPECTS:
        c = column_mass_ratios(a, EPS, n_max=N_MAX)
        n_star = column_optimal_units(a, 1.0)
        out[a] = {"n": c.n, "mu": c.mass_ratio, "optimal_n": c.optimal_n,
                  "optimal_mu": c.optimal_mass_ratio, "n_star": n_star,
                  "mu_star": c.at(n_star)}
    if path:
        render_figure(draw, path, out)
    return out


def draw(out: dict[str, Any]) -> Any:
    """The figure of the numbers ``main`` returns."""
    cs = [out[a] for a in ASPECTS]
    ax = plot_mass_ratio_curves(
        None, [(c["n"], c["mu"], c["optimal_n"], c["optimal_mu"]) for c in cs],
        figsize=(7, 4.8), labels=[f"$\\ell_0/w$ = {a:g}" for a in ASPECTS], marker=None,
        optimum_label="global minimum",
        marks=[MarkedPoints([c["n_star"] for c in cs], "$n^*$ of (3.54)",
                            y=[c["mu_star"] for c in cs], marker="^", size=5)],
        xscale="log", yscale="log", ylim=(0.015, 150), xlabel="number of units n",
        title=f"Three-bar prism column: $\\mu_n$ versus n, $\\epsilon$ = {EPS:g}, "
              "(3.52)-(3.53) (book Fig. 3.32)",
        legend={"loc": "upper left"})
    rows = [f"$\\ell_0/w$ = {a:g}: minimum $\\mu_{{{c['optimal_n']}}}$ = "
            f"{c['optimal_mu']:.4f}; $n^*$ = {c['n_star']}" for a, c in zip(ASPECTS, cs,
                                                                           strict=True)]
    ax.text(0.03, 0.04, "\n".join(rows), transform=ax.transAxes, fontsize=8, va="bottom",
            bbox={"fc": "white", "ec": "0.7", "alpha": 0.9})
    return ax.figure


def test_fig3_32_numbers():
    # Example 3.15 (book line 2248): global minimum 0.0405 at n = 82 for l0/w = 100
    # (rtol 1.5e-3: three digits printed); n* = {4, 8, 84} (book line 2250)
    out = main()
    assert out[100.0]["optimal_n"] == 82
    assert abs(out[100.0]["optimal_mu"] / 0.0405 - 1) < 1.5e-3
    assert [out[a]["n_star"] for a in ASPECTS] == [4, 8, 84]
    assert [out[a]["optimal_n"] for a in ASPECTS] == [4, 8, 82]
    # "one needs n >= 2 to obtain some mass savings" (book line 2248)
    assert all(out[a]["mu"][0] > 1 for a in ASPECTS)
    z4 = 100.0**2
    n = out[100.0]["n"]
    s = np.sin(np.pi / 3)
    np.testing.assert_allclose(out[100.0]["mu"], np.sqrt(3) / (n * z4**1.25)
                               * ((n**2 * (1 + s) + 2 * z4) / 2) ** 1.25
                               + EPS * (1 + n**2 * (1 + s) / (2 * z4)), rtol=1e-13)


def test_fig3_32_draws(tmp_path):
    from tenseg.plot import example_figure, labelled_lines, marked_lines

    with example_figure(main, draw, tmp_path / "fig3_32.png") as (out, ax):
        curves = labelled_lines(ax, "$\\ell_0/w$")
        assert len(curves) == len(ASPECTS)
        np.testing.assert_array_equal(curves[2].get_ydata(), out[100.0]["mu"])
        assert [int(ln.get_xdata()[0]) for ln in marked_lines(ax, "s")] == [4, 8, 82]
        assert "Fig. 3.32" in ax.get_title()



if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "fig3_32_prism_column.png")
