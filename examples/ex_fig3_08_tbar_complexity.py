r"""T-Bar columns of constant angle: mu_n over the order n, (3.17), Fig. 3.8 (book line 1699).

.. math:: \mu_n = 2^{-n} + \tan^{5/2}\alpha\,(1 - 2^{-n}) + n\epsilon(1 + \tan^2\alpha)

with eps = 0.05.  Squares mark the integer optimum of each curve
(:func:`tenseg.design.tbar.tbar_complexity`), crosses the stationary point
(3.20) of the smooth extension; the floor (3.21) of the stationary point is
not always the integer optimum (it is the floor or the ceiling).  Run it to
draw the figure::

    .venv/bin/python examples/ex_fig3_08_tbar_complexity.py [out.png]
"""

from __future__ import annotations

import math
import sys
from typing import Any

import numpy as np

from tenseg.design.tbar import tbar_complexity, tbar_optimal_complexity
from tenseg.plot import MarkedPoints, plot_mass_ratio_curves, render_figure

EPS = 0.05
ALPHAS_DEG = (5.0, 10.0, 15.0, 20.0, 25.0, 30.0)
N_MAX = 12


def main(path: str | None = None) -> dict[str, Any]:
    out: dict[str, Any] = {"n": np.arange(1, N_MAX + 1)}
    for deg in ALPHAS_DEG:
        curve = tbar_complexity(math.radians(deg), EPS, n_max=N_MAX)
        star = tbar_optimal_complexity(math.radians(deg), EPS)
        out[deg] = {"mu": curve.mass_ratio, "optimal_n": curve.optimal_n,
                    "optimal_mu": curve.optimal_mass_ratio, "n_star": star.continuous,
                    "mu_star": star.mass_ratio, "floor": star.floor}
    if path:
        render_figure(draw, path, out)
    return out


def draw(out: dict[str, Any]) -> Any:
    """The figure of the numbers ``main`` returns."""
    n, cs = out["n"], [out[deg] for deg in ALPHAS_DEG]
    ax = plot_mass_ratio_curves(
        None, [(n, c["mu"], c["optimal_n"], c["optimal_mu"]) for c in cs],
        figsize=(7, 4.8), labels=[f"$\\alpha$ = {deg:g}°" for deg in ALPHAS_DEG],
        marks=[MarkedPoints([c["n_star"] for c in cs], "stationary point (3.20)",
                            y=[c["mu_star"] for c in cs])],
        title=f"T-Bar, constant $\\alpha$: $\\mu_n$ versus n, $\\epsilon$ = {EPS:g}, (3.17) "
              "(book Fig. 3.8)",
        ylim=(0, 1.05), legend={"ncol": 2, "loc": "upper right"})
    return ax.figure


def test_fig3_08_numbers():
    out = main()
    t = np.tan(np.radians(15.0))
    n = out["n"]
    np.testing.assert_allclose(out[15.0]["mu"],
                               2.0**-n + t**2.5 * (1 - 2.0**-n) + n * EPS * (1 + t * t),
                               rtol=1e-14)
    for deg in ALPHAS_DEG:
        c = out[deg]
        assert c["optimal_n"] in (max(c["floor"], 1), c["floor"] + 1)
        assert c["optimal_mu"] == c["mu"].min()
        assert c["mu_star"] <= c["optimal_mu"]
    # "clearly there exists a minimum mass at a finite number of iterations" (book line 1713)
    assert all(out[d]["optimal_n"] < N_MAX for d in ALPHAS_DEG)


def test_fig3_08_draws(tmp_path):
    from tenseg.plot import example_figure, labelled_lines, marked_lines

    with example_figure(main, draw, tmp_path / "fig3_08.png") as (out, ax):
        curves = labelled_lines(ax, "$\\alpha$")
        assert len(curves) == len(ALPHAS_DEG)
        np.testing.assert_array_equal(curves[2].get_ydata(), out[15.0]["mu"])
        assert [int(ln.get_xdata()[0]) for ln in marked_lines(ax, "s")] == [
            out[d]["optimal_n"] for d in ALPHAS_DEG]
        assert "Fig. 3.8" in ax.get_title()


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "fig3_08_tbar_complexity.png")
