r"""Three-bar prism columns of aspect 10: mu_n over n for several eps, Fig. 3.33 (book line 2256).

(3.52)-(3.53) with p = 3, l0/w = 10 and eps = 0.001, 0.01, 0.05, 0.1 (the book
names only 0.05, Example 3.16).  Squares mark the global (integer) minima; for
eps = 0.05 it is n = 8 = n* of (3.54).  The string term grows with n (ERRATA 15),
so larger eps moves the minimum to fewer units.  Run it to draw the figure::

    .venv/bin/python examples/ex_fig3_33_prism_column.py [out.png]
"""

from __future__ import annotations

import sys
from typing import Any

import numpy as np

from tenseg.design.column import column_mass_ratios, column_optimal_units
from tenseg.plot import plot_mass_ratio_curves, render_figure

ASPECT = 10.0
EPSILONS = (0.001, 0.01, 0.05, 0.1)
N_MAX = 30


def main(path: str | None = None) -> dict[str, Any]:
    out: dict[str, Any] = {"n_star": column_optimal_units(ASPECT, 1.0)}
    for e in EPSILONS:
        c = column_mass_ratios(ASPECT, e, n_max=N_MAX)
        out[e] = {"n": c.n, "mu": c.mass_ratio, "optimal_n": c.optimal_n,
                  "optimal_mu": c.optimal_mass_ratio}
    if path:
        render_figure(draw, path, out)
    return out


def draw(out: dict[str, Any]) -> Any:
    """The figure of the numbers ``main`` returns."""
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 4.8))
    cs = [out[e] for e in EPSILONS]
    ax.axvline(out["n_star"], color="0.5", lw=0.8, ls=":",
               label=f"$n^*$ = {out['n_star']} (3.54)")
    plot_mass_ratio_curves(
        ax, [(c["n"], c["mu"], c["optimal_n"], c["optimal_mu"]) for c in cs],
        labels=[f"$\\epsilon$ = {e:g}" for e in EPSILONS], optimum_label="global minimum",
        xlabel="number of units n", ylim=(0, 2.0), xlim=(0.5, cs[0]["n"][-1] + 0.5),
        title=f"Three-bar prism column: $\\mu_n$ versus n, $\\ell_0/w$ = {ASPECT:g}, "
              "(3.52)-(3.53) (book Fig. 3.33)",
        legend={"loc": "upper center", "ncol": 2})
    fig.tight_layout()
    return fig


def test_fig3_33_numbers():
    # Example 3.16 (book line 2254): eps = 0.05 gives n* = 8, again the global minimum
    out = main()
    assert out["n_star"] == 8
    assert out[0.05]["optimal_n"] == 8
    assert [out[e]["optimal_n"] for e in EPSILONS] == [8, 8, 8, 7]
    # mu grows with eps at every n (the string term eps (1 + n^2 (1 + sin 60)/(2 z^4)))
    mus = np.array([out[e]["mu"] for e in EPSILONS])
    assert np.all(np.diff(mus, axis=0) > 0)


def test_fig3_33_draws(tmp_path):
    from tenseg.plot import example_figure, labelled_lines, marked_lines

    with example_figure(main, draw, tmp_path / "fig3_33.png") as (out, ax):
        curves = labelled_lines(ax, "$\\epsilon$")
        assert len(curves) == len(EPSILONS)
        np.testing.assert_array_equal(curves[2].get_ydata(), out[0.05]["mu"])
        assert [int(ln.get_xdata()[0]) for ln in marked_lines(ax, "s")] == [8, 8, 8, 7]
        assert "Fig. 3.33" in ax.get_title()



if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "fig3_33_prism_column.png")
