r"""The discrete optimum relative to Michell's continuum, :math:`J'^*_q/J'^*_\infty`, Fig. 4.12.

Book line 2986:

.. math:: \frac{J'^*_q}{J'^*_\infty} = \frac{q(\rho^{-1/q} - \rho^{1/q})}{2\ln\rho^{-1}}
          = \frac{\sinh s}{s},\qquad s = \frac{\ln\rho^{-1}}{q},

largest at the worst buildable case :math:`\rho = e^{-\pi}` (dotted; grey:
material overlap).  The summary (line 3034) says the optimum is within 7 %
of the continuum for q >= 5 and within 2 % for q >= 10: the dash-dotted
lines; circles mark q = 4, 5, 9, 10 at :math:`\rho = e^{-\pi}` (q = 4 and 9
miss the thresholds, so they are tight).  Run it to draw the figure::

    .venv/bin/python examples/ex_fig4_12_relative_cost.py [out.png]
"""

from __future__ import annotations

import math
import sys
from typing import Any

import numpy as np

from tenseg.design.michell import michell_cost_limit, michell_optimal_cost
from tenseg.plot import evaluate_curves, plot_curves_over, render_figure

ORDERS = (1, 2, 3, 4, 5, 9, 10, 20)
MARKED = (4, 5, 9, 10)
RHO_PI = math.exp(-math.pi)


def _relative_cost(rho: Any, q: int) -> Any:
    """J'*_q / J'*_inf, the discrete optimum over the continuum's."""
    return michell_optimal_cost(rho, q) / michell_cost_limit(rho)


def main(path: str | None = None) -> dict[str, Any]:
    rho = np.geomspace(1e-3, 0.999, 500)
    out: dict[str, Any] = {"rho": rho, **evaluate_curves(_relative_cost, rho, ORDERS)}
    out["at_rho_pi"] = evaluate_curves(_relative_cost, RHO_PI, MARKED)
    if path:
        render_figure(draw, path, out)
    return out


def draw(out: dict[str, Any]) -> Any:
    """The figure of the numbers ``main`` returns."""
    return plot_curves_over(
        None, out["rho"], [out[q] for q in ORDERS], labels=[f"q = {q}" for q in ORDERS],
        shade=(1e-3, RHO_PI, r"material overlap, $\rho \leq e^{-\pi}$"),
        points=(RHO_PI, list(out["at_rho_pi"].values()),
                r"q = 4, 5, 9, 10 at $\rho = e^{-\pi}$"),
        hlines={1.07: {"color": "0.3", "ls": "-.", "label": "7 % (q >= 5) and 2 % (q >= 10)"},
                1.02: {"color": "0.3", "ls": "-."}, 1.0: {"color": "k", "ls": "--"}},
        vlines=(RHO_PI,), xlim=(1e-3, 1), ylim=(0.98, 1.5), xlabel=r"$\rho = r_q / r_0$",
        ylabel=r"relative cost $J'^*_q / J'^*_\infty$",
        title=r"Relative optimal discrete cost $J'^*_q/J'^*_\infty$ (book Fig. 4.12)",
        legend={"fontsize": 8.5, "loc": "upper left", "bbox_to_anchor": (1.01, 1.0)}).figure


def test_fig4_12_numbers():
    out = main()
    rho = out["rho"]
    for q in ORDERS:
        s = np.log(1 / rho) / q
        np.testing.assert_allclose(out[q], np.sinh(s) / s, rtol=1e-12)
        assert np.all(np.diff(out[q]) < 0)           # worst at the smallest rho
    keep = rho >= RHO_PI
    # line 3034: within 7 % for q >= 5, 2 % for q >= 10 on [e^-pi, 1); q = 4, 9 miss them
    assert out[5][keep].max() < 1.07 and out[10][keep].max() < 1.02
    assert out["at_rho_pi"][4] > 1.07 and out["at_rho_pi"][9] > 1.02
    assert abs(out["at_rho_pi"][5] - 1.0671) < 5e-5 and abs(out["at_rho_pi"][10] - 1.0165) < 5e-5


def test_fig4_12_draws(tmp_path):
    from tenseg.plot import example_figure, labelled_lines

    with example_figure(main, draw, tmp_path / "fig4_12.png") as (out, ax):
        curves = labelled_lines(ax, "q = ")
        assert [ln.get_label() for ln in curves[:len(ORDERS)]] == [f"q = {q}" for q in ORDERS]
        np.testing.assert_array_equal(curves[6].get_ydata(), out[10])
        (marks,) = labelled_lines(ax, "q = 4, 5")
        np.testing.assert_allclose(marks.get_ydata(), list(out["at_rho_pi"].values()))
        assert "Fig. 4.12" in ax.get_title()


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "fig4_12_relative_cost.png")
