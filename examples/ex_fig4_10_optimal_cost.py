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
from tenseg.plot import render_figure

ORDERS = (1, 2, 3, 4, 5, 10)
RHO_PI = math.exp(-math.pi)


def main(path: str | None = None) -> dict[str, Any]:
    rho = np.geomspace(1e-3, 0.999, 500)
    out: dict[str, Any] = {"rho": rho, "limit": michell_cost_limit(rho)}
    for q in ORDERS:
        out[q] = michell_optimal_cost(rho, q)
    out["at_rho_pi"] = {q: float(michell_optimal_cost(RHO_PI, q)) for q in ORDERS}
    if path:
        render_figure(draw, path, out)
    return out


def draw(out: dict[str, Any]) -> Any:
    """The figure of the numbers ``main`` returns."""
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 4.8))
    rho = out["rho"]
    ax.axvspan(1e-3, RHO_PI, color="0.88", label=r"material overlap, $\rho \leq e^{-\pi}$")
    for j, q in enumerate(ORDERS):
        ax.plot(rho, out[q], color=f"C{j}", label=f"q = {q}")
    ax.plot(rho, out["limit"], "k--", label=r"q $\to\infty$: $J'^*_\infty = 2\ln\rho^{-1}$")
    pts = out["at_rho_pi"]
    ax.plot([RHO_PI] * len(pts), list(pts.values()), "o", mfc="none", mec="k", ms=6,
            label=r"$J'^*_q$ at $\rho = e^{-\pi}$")
    ax.axvline(RHO_PI, color="0.4", ls=":", lw=1)
    ax.set_xscale("log")
    ax.set_xlim(1e-3, 1)
    ax.set_ylim(0, 20)
    ax.set_xlabel(r"$\rho = r_q / r_0$")
    ax.set_ylabel(r"optimal cost $J'^*_q = q(\rho^{-1/q} - \rho^{1/q})$")
    ax.set_title(r"Optimal cost $J'^*_q$ (book Fig. 4.10)")
    ax.legend(fontsize=9, loc="upper right")
    ax.grid(True, which="major", alpha=0.3)
    fig.tight_layout()
    return fig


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
