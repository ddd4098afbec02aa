r"""Constant-width T-Bar column, l0/w = 10: mu_n over n for several eps, (3.23), Fig. 3.12.

Example 3.6 (book line 1774), figure at book line 1780.  k = 4 for every
eps.  Solid: (3.23); dashed: :math:`\phi(n, n)`.  (3.23) is not
differentiable at n = k, so a zero slope need not be the optimum: for
eps = 0.05 (red) the minimum at n = 3 is global; for eps = 0.02 (green) n = 3
is only a local minimum (circle) and the optimum is :math:`n^* = 5`
(squares; Example 3.8).  The optima come from an integer search
(:func:`tenseg.design.tbar.constant_width_complexity`).  Run it to draw the
figure::

    .venv/bin/python examples/ex_fig3_12_constant_width.py [out.png]
"""

from __future__ import annotations

import sys
from typing import Any

import numpy as np

from tenseg.design.tbar import (
    constant_width_complexity,
    constant_width_levels,
    constant_width_mass_ratio,
)
from tenseg.plot import MarkedPoints, plot_mass_ratio_curves, render_figure

ASPECT = 10.0
EPS = (0.001, 0.005, 0.01, 0.02, 0.05)
COLORS = {0.001: "C0", 0.005: "C1", 0.01: "C4", 0.02: "green", 0.05: "red"}
N_MAX = 12


def main(path: str | None = None) -> dict[str, Any]:
    n = np.arange(1, N_MAX + 1)
    out: dict[str, Any] = {"n": n, "k": constant_width_levels(ASPECT)}
    for eps in EPS:
        c = constant_width_complexity(ASPECT, eps, n_max=N_MAX)
        out[eps] = {"mu": c.mass_ratio,
                    "phi_nn": constant_width_mass_ratio(n, ASPECT, eps, capped=False),
                    "optimal_n": c.optimal_n, "optimal_mu": c.optimal_mass_ratio,
                    "local_minima": c.local_minima}
    if path:
        render_figure(draw, path, out)
    return out


def draw(out: dict[str, Any]) -> Any:
    """The figure of the numbers ``main`` returns."""
    n, k, cs = out["n"], out["k"], [out[eps] for eps in EPS]
    # a local minimum that is not the optimum: the zero slope that misleads (Example 3.6)
    local = [[m for m in c["local_minima"] if m != c["optimal_n"]] for c in cs]
    ax = plot_mass_ratio_curves(
        None, [(n, c["mu"], c["optimal_n"], c["optimal_mu"]) for c in cs], figsize=(7.5, 5.4),
        labels=[f"$\\epsilon$ = {eps:g}" for eps in EPS], colors=[COLORS[e] for e in EPS],
        companions=[(n, c["phi_nn"]) for c in cs], companion_labels="$\\phi(n, n)$",
        optimum_label="optimum $n^*$", optimum_size=9, reference=None,
        marks=[MarkedPoints(local, "local, not global minimum", marker="o", size=11,
                            filled=False)],
        ylim=(0, 0.7),
        title=f"Constant-width T-Bar column: $\\mu_n$ versus n, $\\ell_0/w$ = {ASPECT:g}, "
              "(3.23) (book Fig. 3.12)", title_size=10.5,
        legend={"below": 4})
    ax.axvline(k, color="0.4", lw=0.8, ls=":")
    ax.text(k + 0.08, 0.015, f"n = k = {k}", color="0.3", fontsize=9)
    return ax.figure


def test_fig3_12_numbers():
    out = main()
    assert out["k"] == 4
    # Example 3.6 (book line 1777): red (0.05) zero slope at n = 3, global
    assert out[0.05]["optimal_n"] == 3 and list(out[0.05]["local_minima"]) == [3]
    # green (0.02): zero slope at n = 3 is local; the global minimum is n* = 5 (Example 3.8)
    assert out[0.02]["optimal_n"] == 5 and list(out[0.02]["local_minima"]) == [3, 5]
    for eps in EPS:
        np.testing.assert_array_equal(out[eps]["mu"][:4], out[eps]["phi_nn"][:4])


def test_fig3_12_draws(tmp_path):
    from tenseg.plot import example_figure, labelled_lines, marked_lines

    with example_figure(main, draw, tmp_path / "fig3_12.png") as (out, ax):
        solid = labelled_lines(ax, "$\\epsilon$")
        assert [ln.get_color() for ln in solid[-2:]] == ["green", "red"]
        np.testing.assert_array_equal(solid[3].get_ydata(), out[0.02]["mu"])
        circles = marked_lines(ax, "o")
        assert len(circles) == 1 and list(circles[0].get_xdata()) == [3]
        assert circles[0].get_color() == "green"
        assert "Fig. 3.12" in ax.get_title()



if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "fig3_12_constant_width.png")
