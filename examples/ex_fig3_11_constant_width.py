r"""Constant-width T-Bar columns: mu_n over n for several l0/w, (3.23), Fig. 3.11 (book line 1770).

Example 3.5 (book line 1764), eps = 0.001.  Solid: (3.23), the radial bars
of levels 1..k on the boundary (k of (3.22)), deeper levels at
:math:`\alpha_1`; dashed: :math:`\phi(n, n)`, every level on the boundary
(angles past 45 deg).  The two coincide up to n = k (star) and split after
it; squares mark the optima, all at :math:`n^* = 9`.  Run it to draw the
figure::

    .venv/bin/python examples/ex_fig3_11_constant_width.py [out.png]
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

EPS = 0.001
ASPECTS = (2.3, 5.0, 10.0, 20.0, 50.0)
N_MAX = 14


def main(path: str | None = None) -> dict[str, Any]:
    n = np.arange(1, N_MAX + 1)
    out: dict[str, Any] = {"n": n}
    for aspect in ASPECTS:
        c = constant_width_complexity(aspect, EPS, n_max=N_MAX)
        out[aspect] = {"mu": c.mass_ratio, "phi_nn": constant_width_mass_ratio(
            n, aspect, EPS, capped=False), "k": constant_width_levels(aspect),
            "optimal_n": c.optimal_n, "optimal_mu": c.optimal_mass_ratio}
    if path:
        render_figure(draw, path, out)
    return out


def draw(out: dict[str, Any]) -> Any:
    """The figure of the numbers ``main`` returns."""
    n, cs = out["n"], [out[aspect] for aspect in ASPECTS]
    ax = plot_mass_ratio_curves(
        None, [(n, c["mu"], c["optimal_n"], c["optimal_mu"]) for c in cs],
        figsize=(7.5, 5.2),
        labels=[f"$\\ell_0/w$ = {a:g} (k = {c['k']})" for a, c in zip(ASPECTS, cs, strict=True)],
        companions=[(n, c["phi_nn"]) for c in cs],
        companion_labels="$\\phi(n, n)$: all levels on the boundary",
        marks=[MarkedPoints([c["k"] for c in cs], "n = k", marker="*", size=11)],
        optimum_label="optimum $n^*$", reference=None, yscale="log", ylim=(0.01, 1.5),
        title=f"Constant-width T-Bar column: $\\mu_n$ versus n, $\\epsilon$ = {EPS:g}, (3.23)"
              " (book Fig. 3.11)", title_size=10.5,
        legend={"below": 3})
    return ax.figure


def test_fig3_11_numbers():
    out = main()
    for aspect in ASPECTS:
        c = out[aspect]
        # Example 3.5 (book line 1767): all optima at n* = 9
        assert c["optimal_n"] == 9
        k = c["k"]
        np.testing.assert_array_equal(c["mu"][:k], c["phi_nn"][:k])     # coincide up to n = k
        assert np.all(c["mu"][k:] < c["phi_nn"][k:])                    # and split after it
    assert [out[a]["k"] for a in ASPECTS] == [2, 3, 4, 5, 6]            # (3.22)


def test_fig3_11_draws(tmp_path):
    from tenseg.plot import example_figure, labelled_lines, marked_lines

    with example_figure(main, draw, tmp_path / "fig3_11.png") as (out, ax):
        solid = labelled_lines(ax, "$\\ell_0/w$")
        assert len(solid) == len(ASPECTS)
        np.testing.assert_array_equal(solid[2].get_ydata(), out[10.0]["mu"])
        squares = marked_lines(ax, "s")
        assert [int(ln.get_xdata()[0]) for ln in squares] == [9] * len(ASPECTS)
        assert ax.get_yscale() == "log" and "Fig. 3.11" in ax.get_title()



if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "fig3_11_constant_width.png")
