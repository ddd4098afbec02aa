r"""Joint mass gives a finite optimal complexity: :math:`J^*_{total}` over q, Fig. 4.13 (line 3002).

.. math:: J^*_{total} = q(\rho^{-1/q} - \rho^{1/q}) + \mu q(q+1)

at the worst buildable case :math:`\rho = e^{-\pi}`, for :math:`\mu` = 0.001,
0.01, 0.05 (the book prints the first term with its sign flipped, ERRATA 18)
and, for comparison, without joints (:math:`\mu = 0`, dashed, falling towards
the continuum's :math:`2\pi`, dotted).  Squares mark the integer optima
(:func:`tenseg.design.michell.michell_joint_complexity`): q* = 10, 6, 4 (book
line 3008: "around q = 10", ":math:`q \le 6`").  Run it to draw the figure::

    .venv/bin/python examples/ex_fig4_13_joint_mass.py [out.png]
"""

from __future__ import annotations

import math
import sys
from typing import Any

import numpy as np

from tenseg.design.michell import (
    michell_cost_limit,
    michell_joint_complexity,
    michell_optimal_cost,
)
from tenseg.plot import plot_mass_ratio_curves, render_figure

RHO = math.exp(-math.pi)
MUS = (0.001, 0.01, 0.05)
Q_MAX = 20


def _joint_optimum(mu: float) -> dict[str, Any]:
    """J*_total over q = 1 .. Q_MAX for joint mass mu, and its integer optimum."""
    c = michell_joint_complexity(RHO, mu, q_max=Q_MAX)
    return {"J_total": c.mass_ratio, "optimal_q": c.optimal_n, "optimal_J": c.optimal_mass_ratio}


def main(path: str | None = None) -> dict[str, Any]:
    q = np.arange(1, Q_MAX + 1)
    out: dict[str, Any] = {"q": q, "no_joints": michell_optimal_cost(RHO, q),
                           "limit": float(michell_cost_limit(RHO)),
                           **{mu: _joint_optimum(mu) for mu in MUS}}
    if path:
        render_figure(draw, path, out)
    return out


def draw(out: dict[str, Any]) -> Any:
    """The figure of the numbers ``main`` returns."""
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 4.8))
    q = out["q"]
    ax.axhline(out["limit"], color="0.4", ls=":", lw=1,
               label=r"continuum $J'^*_\infty = 2\ln\rho^{-1} = 2\pi$")
    ax.plot(q, out["no_joints"], "k--", marker=".", label=r"$\mu$ = 0: $J'^*_q$ (no joints)")
    plot_mass_ratio_curves(
        ax, [(q, out[mu]["J_total"], out[mu]["optimal_q"], out[mu]["optimal_J"]) for mu in MUS],
        labels=[f"$\\mu$ = {mu:g}" for mu in MUS], reference=None,
        xlabel="complexity q (order of the Michell topology)",
        ylabel=r"$J^*_{total} = J'^*_q + \mu\, q(q+1)$",
        optimum_label="integer optimum $q^*$",
        title=r"Joint-mass optimal cost $J^*_{total}$, $\rho = e^{-\pi}$ (book Fig. 4.13)",
        ylim=(5.5, 14.0), legend={"loc": "upper right", "fontsize": 9})
    fig.tight_layout()
    return fig


def test_fig4_13_numbers():
    out = main()
    q = out["q"]
    x = RHO ** (1 / q)
    for mu, q_star in zip(MUS, (10, 6, 4), strict=True):
        np.testing.assert_allclose(out[mu]["J_total"], q * (1 / x - x) + mu * q * (q + 1),
                                   rtol=1e-12)
        assert out[mu]["optimal_q"] == q_star               # book line 3008
        assert out[mu]["optimal_J"] == out[mu]["J_total"].min()
    assert np.all(np.diff(out["no_joints"]) < 0) and np.all(out["no_joints"] > out["limit"])


def test_fig4_13_draws(tmp_path):
    from tenseg.plot import example_figure, labelled_lines, marked_lines

    with example_figure(main, draw, tmp_path / "fig4_13.png") as (out, ax):
        curves = labelled_lines(ax, "$\\mu$ = 0.")
        assert len(curves) == len(MUS)
        np.testing.assert_array_equal(curves[1].get_ydata(), out[0.01]["J_total"])
        assert [int(ln.get_xdata()[0]) for ln in marked_lines(ax, "s")] == [10, 6, 4]
        assert len(labelled_lines(ax, "$\\mu$ = 0:")) == 1
        assert "Fig. 4.13" in ax.get_title()


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "fig4_13_joint_mass.png")
