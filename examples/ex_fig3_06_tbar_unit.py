r"""T-Bar unit: mass ratio mu_1 over the string angle alpha_1, (3.10), Fig. 3.6 (book line 1622).

.. math:: \mu_1 = \tfrac12\left[\tan^{5/2}\alpha_1 + 1\right]
          + \epsilon(1 + \tan^2\alpha_1)

for several values of epsilon (3.11).  The square is Example 3.1 (book line
1624): tan(alpha_1) = 0.25, eps = 0.001, mu_1 = 0.517.  Without strings
(eps = 0) the unit saves mass below 45 deg (book line 1596).  Run it to draw
the figure::

    .venv/bin/python examples/ex_fig3_06_tbar_unit.py [out.png]
"""

from __future__ import annotations

import math
import sys
from typing import Any

import numpy as np

from tenseg.design.tbar import tbar_unit_mass_ratio
from tenseg.plot import plot_mass_ratio_curves, render_figure

EPS = (0.0, 0.001, 0.01, 0.05, 0.1, 0.2)
EXAMPLE = (math.degrees(math.atan(0.25)), 0.001)      # Example 3.1: alpha_1 (deg), eps


def draw(out: dict[str, np.ndarray]) -> Any:
    """The figure of the numbers ``main`` returns."""
    ax = plot_mass_ratio_curves(
        None, [(out["alpha_deg"], out[f"eps={eps:g}"]) for eps in EPS],
        labels=[f"$\\epsilon$ = {eps:g}" for eps in EPS], marker=None,
        xlabel="string angle $\\alpha_1$ (deg)", ylabel="mass ratio $\\mu_1 = m/m(\\ell_0)$",
        title="T-Bar unit: $\\mu_1$ versus $\\alpha_1$, (3.10) (book Fig. 3.6)", title_size=12,
        xlim=(0, 50), ylim=(0.45, 1.6), legend={"show": False})
    ax.axvline(45.0, color="0.4", lw=0.8, ls=":")
    ax.text(45.3, 0.56, "45°", color="0.3")
    ax.plot(*out["example_3_1"], "ks", ms=8, mfc="none", mew=1.5,
            label="Example 3.1: $\\tan\\alpha_1$ = 0.25, $\\epsilon$ = 0.001")
    ax.legend(fontsize=8, loc="upper left")
    return ax.figure


def main(path: str | None = None) -> dict[str, np.ndarray]:
    alpha_deg = np.linspace(0.25, 50.0, 199)
    out = {"alpha_deg": alpha_deg}
    for eps in EPS:
        out[f"eps={eps:g}"] = tbar_unit_mass_ratio(np.radians(alpha_deg), eps)
    out["example_3_1"] = np.array([EXAMPLE[0],
                                   tbar_unit_mass_ratio(math.radians(EXAMPLE[0]), EXAMPLE[1])])
    if path:
        render_figure(draw, path, out)
    return out


def test_fig3_06_numbers():
    out = main()
    # Example 3.1 (book line 1624): mu_1 = 0.517 (3 digits)
    assert abs(out["example_3_1"][1] - 0.517) <= 5e-4
    # eps = 0 crosses 1 at 45 deg (book line 1596); mu_1 >= 1/2 + eps (book line 1612)
    a = out["alpha_deg"]
    assert np.all(out["eps=0"][a < 45] < 1) and np.all(out["eps=0"][a > 45] > 1)
    for eps in EPS:
        assert np.all(out[f"eps={eps:g}"] >= 0.5 + eps)


def test_fig3_06_draws(tmp_path):
    from tenseg.plot import example_figure

    with example_figure(main, draw, tmp_path / "fig3_06.png") as (out, ax):
        lines = [ln for ln in ax.lines if not ln.get_label().startswith("_")]
        assert [ln.get_label() for ln in lines[:len(EPS)]] == [f"$\\epsilon$ = {e:g}" for e in EPS]
        np.testing.assert_array_equal(lines[1].get_ydata(), out["eps=0.001"])
        assert lines[-1].get_marker() == "s" and "Example 3.1" in lines[-1].get_label()
        assert "Fig. 3.6" in ax.get_title() and "alpha" in ax.get_xlabel()



if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "fig3_06_tbar_unit.png")
