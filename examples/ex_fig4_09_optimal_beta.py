r"""The optimal angle :math:`\beta^* = \arctan\rho^{1/q}` over :math:`\rho`, Fig. 4.9 (line 2946).

(4.33); :math:`\beta^* < 45^\circ` for every finite q and
:math:`\beta^* \to 45^\circ` as :math:`q \to \infty` (dashed; line 2976): the
members of Michell's continuum cross at right angles (:math:`2\beta = 90^\circ`).
Run it to draw the figure::

    .venv/bin/python examples/ex_fig4_09_optimal_beta.py [out.png]
"""

from __future__ import annotations

import itertools
import math
import sys
from typing import Any

import numpy as np

from tenseg.design.michell import michell_optimal_beta, michell_optimal_phi
from tenseg.plot import evaluate_curves, plot_curves_over, render_figure

ORDERS = (1, 2, 3, 4, 5, 10, 20)
RHO_PI = math.exp(-math.pi)
DEG = 180.0 / math.pi


def main(path: str | None = None) -> dict[str, Any]:
    rho = np.geomspace(1e-3, 0.999, 500)
    out: dict[str, Any] = {"rho": rho, "limit": np.full_like(rho, 45.0),
                           **evaluate_curves(michell_optimal_beta, rho, ORDERS, scale=DEG)}
    if path:
        render_figure(draw, path, out)
    return out


def draw(out: dict[str, Any]) -> Any:
    """The figure of the numbers ``main`` returns."""
    return plot_curves_over(
        None, out["rho"], [out[q] for q in ORDERS], labels=[f"q = {q}" for q in ORDERS],
        shade=(1e-3, RHO_PI, r"material overlap, $\rho \leq e^{-\pi}$"),
        limit=(out["limit"], r"q $\to\infty$: $45^\circ$"), vlines=(RHO_PI,),
        xlim=(1e-3, 1), ylim=(0, 62), xlabel=r"$\rho = r_q / r_0$",
        ylabel=r"optimal angle $\beta^*$ (deg)",
        title=r"Optimal angle $\beta^* = \arctan\rho^{1/q}$ (4.33) (book Fig. 4.9)",
        legend={"fontsize": 8.5, "loc": "upper left", "ncol": 3}).figure


def test_fig4_09_numbers():
    out = main()
    rho = out["rho"]
    for q in ORDERS:
        np.testing.assert_allclose(np.tan(out[q] / DEG), rho ** (1 / q), rtol=1e-13)
        assert np.all(out[q] < 45.0)
        # (4.28): tan(phi*) tan(2 beta*) = 1
        np.testing.assert_allclose(np.tan(michell_optimal_phi(rho, q)) * np.tan(2 * out[q] / DEG),
                                   1.0, rtol=1e-9)
    for q1, q2 in itertools.pairwise(ORDERS):
        assert np.all(out[q2] > out[q1])                     # rising towards 45 deg


def test_fig4_09_draws(tmp_path):
    from tenseg.plot import example_figure, labelled_lines

    with example_figure(main, draw, tmp_path / "fig4_09.png") as (out, ax):
        curves = labelled_lines(ax, "q = ")
        assert len(curves) == len(ORDERS)
        np.testing.assert_array_equal(curves[-1].get_ydata(), out[20])
        assert len(labelled_lines(ax, "q $\\to")) == 1
        assert "Fig. 4.9" in ax.get_title() and "deg" in ax.get_ylabel()


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "fig4_09_optimal_beta.png")
