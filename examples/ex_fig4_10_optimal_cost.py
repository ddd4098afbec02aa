r"""The optimal volume index :math:`J'^*_q` over :math:`\rho`, Fig. 4.10 (book line 2954).

.. math:: J'^*_q = q(\rho^{-1/q} - \rho^{1/q})
          \ \xrightarrow[q\to\infty]{}\ J'^*_\infty = 2\ln\rho^{-1}

for q = 1, 2, 3, 4, 5, 10 and Michell's continuum (dashed, Sec. 4.5.1).
The yield volume of the optimal truss is :math:`r_0 w\sin|\theta| J'^*_q/\sigma`.
Circles mark :math:`\rho = e^{-\pi}` (dotted), left of which the material
overlaps (grey).  Run it to draw the figure::

    .venv/bin/python examples/ex_fig4_10_optimal_cost.py [out.png]
"""

from __future__ import annotations

import itertools
import math
import sys
from typing import Any

import numpy as np

from tenseg.design.michell import michell_cost_limit, michell_optimal_cost
from tenseg.plot import evaluate_curves, plot_curves_over, render_figure

ORDERS = (1, 2, 3, 4, 5, 10)
RHO_PI = math.exp(-math.pi)


def main(path: str | None = None) -> dict[str, Any]:
    rho = np.geomspace(1e-3, 0.999, 500)
    out: dict[str, Any] = {"rho": rho, "limit": michell_cost_limit(rho),
                           **evaluate_curves(michell_optimal_cost, rho, ORDERS)}
    out["at_rho_pi"] = evaluate_curves(michell_optimal_cost, RHO_PI, ORDERS)
    if path:
        render_figure(draw, path, out)
    return out


def draw(out: dict[str, Any]) -> Any:
    """The figure of the numbers ``main`` returns."""
    return plot_curves_over(
        None, out["rho"], [out[q] for q in ORDERS], labels=[f"q = {q}" for q in ORDERS],
        shade=(1e-3, RHO_PI, r"material overlap, $\rho \leq e^{-\pi}$"),
        limit=(out["limit"], r"q $\to\infty$: $J'^*_\infty = 2\ln\rho^{-1}$"),
        points=(RHO_PI, list(out["at_rho_pi"].values()), r"$J'^*_q$ at $\rho = e^{-\pi}$"),
        vlines=(RHO_PI,), xlim=(1e-3, 1), ylim=(0, 20), xlabel=r"$\rho = r_q / r_0$",
        ylabel=r"optimal cost $J'^*_q = q(\rho^{-1/q} - \rho^{1/q})$",
        title=r"Optimal cost $J'^*_q$ (book Fig. 4.10)", legend={"loc": "upper right"}).figure


def test_fig4_10_numbers():
    out = main()
    rho = out["rho"]
    for q in ORDERS:
        x = rho ** (1 / q)
        # rtol 1e-10: 1/x - x cancels near rho = 1
        np.testing.assert_allclose(out[q], q * (1 / x - x), rtol=1e-10)
        assert np.all(out[q] > out["limit"])
    for q1, q2 in itertools.pairwise(ORDERS):
        assert np.all(out[q2] < out[q1])                 # the optimum at q -> infinity
    np.testing.assert_allclose(out["limit"], -2 * np.log(rho), rtol=1e-14)
    # at rho = e^-pi: J'_inf* = 2 pi; q = 1: e^pi - e^-pi = 2 sinh(pi)
    assert abs(out["at_rho_pi"][1] / (2 * math.sinh(math.pi)) - 1) < 1e-14
    assert abs(float(michell_cost_limit(RHO_PI)) / (2 * math.pi) - 1) < 1e-15


def test_fig4_10_draws(tmp_path):
    from tenseg.plot import example_figure, labelled_lines

    with example_figure(main, draw, tmp_path / "fig4_10.png") as (out, ax):
        curves = labelled_lines(ax, "q = ")
        assert [ln.get_label() for ln in curves] == [f"q = {q}" for q in ORDERS]
        np.testing.assert_array_equal(curves[4].get_ydata(), out[5])
        (limit,) = labelled_lines(ax, "q $\\to")
        np.testing.assert_array_equal(limit.get_ydata(), out["limit"])
        assert "Fig. 4.10" in ax.get_title()


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "fig4_10_optimal_cost.png")
