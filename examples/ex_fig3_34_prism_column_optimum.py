r"""Optimal p-bar prism columns: mu_{n*} over l0/w, (3.55), Fig. 3.34 (book line 2270).

.. math:: \mu_{n^*} = \frac{1}{\ell_0/w}\,\frac{5\times 15^{1/4}}{6}\sqrt{p[1+\sin(\pi/p)]}
          + \frac{10}{6}\epsilon

for p = 3, 4, 5, 6 and eps = 0.001 (the book does not state eps for this
figure; 0.001 is Fig. 3.32's).  Squares mark where mu_{n*} = 1, the smallest
aspect ratio that saves mass (Example 3.17): 3.89 for p = 3.  Dots are the
true integer optimum of (3.52)-(3.53) at some aspect ratios: above (3.55) for
stubby columns (few units, far from the real optimum), slightly below it for
slender ones (0.04045 against 0.04047 at l0/w = 100: the string mass at n = 82
is below (3.55)'s 10 eps/6).
Run it to draw the figure::

    .venv/bin/python examples/ex_fig3_34_prism_column_optimum.py [out.png]
"""

from __future__ import annotations

import sys
from typing import Any

import numpy as np

from tenseg.design.column import column_mass_ratios, column_optimal_mass_ratio
from tenseg.plot import MarkedPoints, plot_mass_ratio_curves, render_figure

EPS = 0.001
PS = (3, 4, 5, 6)
ASPECTS = np.geomspace(1.0, 100.0, 200)
SAMPLES = (3.0, 5.0, 10.0, 30.0, 100.0)


def main(path: str | None = None) -> dict[Any, Any]:
    out: dict[Any, Any] = {"aspect": ASPECTS, "samples": np.array(SAMPLES)}
    for p in PS:
        c = 5 * 15**0.25 / 6 * np.sqrt(p * (1 + np.sin(np.pi / p)))
        out[p] = {"mu": column_optimal_mass_ratio(ASPECTS, EPS, p=p),
                  "aspect_min": c / (1 - 10 / 6 * EPS),
                  "integer": np.array([column_mass_ratios(a, EPS, p=p).optimal_mass_ratio
                                       for a in SAMPLES])}
    if path:
        render_figure(draw, path, out)
    return out


def draw(out: dict[Any, Any]) -> Any:
    """The figure of the numbers ``main`` returns."""
    cs = [out[p] for p in PS]
    # the square is where (3.55) reaches 1: the least aspect ratio that saves mass
    ax = plot_mass_ratio_curves(
        None, [(out["aspect"], c["mu"], c["aspect_min"], 1.0) for c in cs],
        figsize=(7, 4.8), labels=[f"p = {p}" for p in PS], marker=None,
        optimum_label="$\\mu_{n^*}$ = 1: least $\\ell_0/w$ saving mass",
        marks=[MarkedPoints([out["samples"]] * len(PS), "integer optimum of (3.52)-(3.53)",
                            y=[c["integer"] for c in cs], marker=".", size=7)],
        xscale="log", yscale="log", xlabel="aspect ratio $\\ell_0/w$",
        ylabel="optimal mass ratio $\\mu_{n^*}$",
        title=f"p-bar prism column: $\\mu_{{n^*}}$ versus $\\ell_0/w$, $\\epsilon$ = {EPS:g}, "
              "(3.55) (book Fig. 3.34)",
        legend={"loc": "lower left"})
    return ax.figure


def test_fig3_34_numbers():
    out = main()
    for p in PS:
        c = out[p]
        # (3.55) is 1 at the boxed point and falls as 1/(l0/w)
        assert abs(column_optimal_mass_ratio(c["aspect_min"], EPS, p=p) - 1.0) < 1e-14
        assert np.all(np.diff(c["mu"]) < 0)
        # the integer optimum is close to (3.55) for slender columns (within 0.5 % at 100)
        assert abs(c["integer"][-1] / column_optimal_mass_ratio(100.0, EPS, p=p) - 1) < 5e-3
    # "for a given p a certain minimum aspect ratio is needed" (book line 2268): 3.887 for
    # p = 3, growing with p
    assert abs(out[3]["aspect_min"] - 3.8867) < 1e-4
    assert np.all(np.diff([out[p]["aspect_min"] for p in PS]) > 0)


def test_fig3_34_draws(tmp_path):
    from tenseg.plot import example_figure, labelled_lines, marked_lines

    with example_figure(main, draw, tmp_path / "fig3_34.png") as (out, ax):
        curves = labelled_lines(ax, "p = ")
        assert len(curves) == len(PS)
        np.testing.assert_array_equal(curves[0].get_ydata(), out[3]["mu"])
        np.testing.assert_allclose([ln.get_xdata()[0] for ln in marked_lines(ax, "s")],
                                   [out[p]["aspect_min"] for p in PS])
        assert "Fig. 3.34" in ax.get_title()



if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "fig3_34_prism_column_optimum.png")
