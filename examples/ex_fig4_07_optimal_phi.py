r"""The optimal angle :math:`\phi^*` over :math:`\rho`, (4.26), Fig. 4.7 (book line 2912).

.. math:: \phi^* = \arccos\frac{2}{\rho^{-1/q} + \rho^{1/q}}

for q = 1, 2, 3, 4, 5, 10, 20: :math:`\phi^*` lies in :math:`[0, 90^\circ]`
(line 2914) and tends to 0 as q grows (while :math:`q\phi^*` does not,
Fig. 4.8).  Circles mark :math:`\phi^*` at :math:`\rho = e^{-\pi}` (dotted),
left of which the material overlaps (grey).  Run it to draw the figure::

    .venv/bin/python examples/ex_fig4_07_optimal_phi.py [out.png]
"""

from __future__ import annotations

import itertools
import math
import sys
from typing import Any

import numpy as np

from tenseg.design.michell import michell_optimal_phi
from tenseg.plot import evaluate_curves, plot_curves_over, render_figure

ORDERS = (1, 2, 3, 4, 5, 10, 20)
RHO_PI = math.exp(-math.pi)
DEG = 180.0 / math.pi


def main(path: str | None = None) -> dict[str, Any]:
    rho = np.geomspace(1e-3, 0.999, 500)
    out: dict[str, Any] = {"rho": rho, **evaluate_curves(michell_optimal_phi, rho, ORDERS,
                                                         scale=DEG)}
    out["at_rho_pi"] = evaluate_curves(michell_optimal_phi, RHO_PI, ORDERS, scale=DEG)
    if path:
        render_figure(draw, path, out)
    return out


def draw(out: dict[str, Any]) -> Any:
    """The figure of the numbers ``main`` returns."""
    return plot_curves_over(
        None, out["rho"], [out[q] for q in ORDERS], labels=[f"q = {q}" for q in ORDERS],
        shade=(1e-3, RHO_PI, r"material overlap, $\rho \leq e^{-\pi}$"),
        points=(RHO_PI, list(out["at_rho_pi"].values()), r"$\phi^*$ at $\rho = e^{-\pi}$"),
        vlines=(RHO_PI,), xlim=(1e-3, 1), ylim=(0, 90), xlabel=r"$\rho = r_q / r_0$",
        ylabel=r"optimal angle $\phi^*$ (deg)",
        title=r"Optimal angle $\phi^*$ (4.26) (book Fig. 4.7)",
        legend={"loc": "upper right"}).figure


def test_fig4_07_numbers():
    out = main()
    rho = out["rho"]
    for q in ORDERS:
        x = rho ** (1 / q)
        # (4.26), line 2912; in [0, 90] deg (line 2914); rtol: arccos loses digits near 0
        np.testing.assert_allclose(out[q], np.arccos(2 / (1 / x + x)) * DEG, rtol=1e-6)
        assert np.all((out[q] > 0) & (out[q] < 90))
        assert np.all(np.diff(out[q]) < 0)                 # falls as rho rises
    # lim phi* = 0 as q grows (line 2914): each order below the previous one
    for q1, q2 in itertools.pairwise(ORDERS):
        assert np.all(out[q2] < out[q1])


def test_fig4_07_draws(tmp_path):
    from tenseg.plot import example_figure, labelled_lines

    with example_figure(main, draw, tmp_path / "fig4_07.png") as (out, ax):
        curves = labelled_lines(ax, "q = ")
        assert [ln.get_label() for ln in curves] == [f"q = {q}" for q in ORDERS]
        np.testing.assert_array_equal(curves[0].get_ydata(), out[1])
        (marks,) = labelled_lines(ax, "$\\phi^*$ at")
        np.testing.assert_allclose(marks.get_ydata(), list(out["at_rho_pi"].values()))
        assert "Fig. 4.7" in ax.get_title() and "deg" in ax.get_ylabel()


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "fig4_07_optimal_phi.png")
