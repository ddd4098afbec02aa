"""D-Bar unit: mass ratio mu_1 over the bar angle alpha_1, Fig. 3.19 and Example 3.10.

(3.37), book line 1930: mu_1 = (2 cos^5 a)^(-1/2) + eps (1 + tan^2 a).  The bar
part is below 1 only for a < 29.477 deg (book line 1910); mu_1 >= 1/sqrt(2) + eps,
so eps = 1/3 saves nothing.  Example 3.10 (book line 1941): eps = 0.001 and
a = 10 deg give mu_1 = 0.7357 (the square).  Run it to draw the figure::

    .venv/bin/python examples/ex_fig3_19_dbar_unit.py [out.png]
"""

from __future__ import annotations

import math
import sys
from typing import Any

import numpy as np

from tenseg.design.dbar import dbar_angle_limit, dbar_unit_mass_ratio
from tenseg.plot import plot_mass_ratio_curves, render_figure

EPS = (0.001, 0.01, 0.05, 0.1, 1 / 3)
EXAMPLE = (10.0, 0.001)  # Example 3.10: alpha_1 (deg), eps


def main(path: str | None = None) -> dict[str, Any]:
    alpha_deg = np.linspace(0.25, 45.0, 180)
    curves = {eps: dbar_unit_mass_ratio(np.radians(alpha_deg), eps) for eps in EPS}
    limit = math.degrees(dbar_angle_limit(2))
    point = float(dbar_unit_mass_ratio(math.radians(EXAMPLE[0]), EXAMPLE[1]))
    out = {"alpha_deg": alpha_deg, "mass_ratio": curves, "angle_limit_deg": limit,
           "example_3_10": point}
    if path:
        render_figure(draw, path, out)
    return out


def draw(out: dict[str, Any]) -> Any:
    """The figure of the numbers ``main`` returns."""
    limit = out["angle_limit_deg"]
    ax = plot_mass_ratio_curves(
        None, [(out["alpha_deg"], mu) for mu in out["mass_ratio"].values()],
        figsize=(7, 4.8), labels=[rf"$\epsilon$ = {'1/3' if e == 1 / 3 else f'{e:g}'}"
                                  for e in EPS],
        marker=None, reference_style=":", reference_label=r"$\mu_1 = 1$ (the bar)",
        xlabel=r"bar angle $\alpha_1$ (deg)", ylabel=r"mass ratio $\mu_1 = m_1 / m(\ell_0)$",
        title="Fig. 3.19: D-Bar unit, $\\mu_1$ versus $\\alpha_1$, (3.37)", title_size=12,
        xlim=(0, 45), ylim=(0.6, 1.6), legend={"show": False})
    ax.axvline(limit, color="0.4", lw=0.8, ls="--",
               label=rf"$\alpha_1$ = {limit:.3f}$^\circ$ (bars alone save mass below)")
    ax.plot([EXAMPLE[0]], [out["example_3_10"]], "ks", ms=7,
            label=rf"Example 3.10: $\mu_1$ = {out['example_3_10']:.4f}")
    ax.legend(fontsize=8, loc="upper left")
    return ax.figure


def test_fig3_19_numbers():
    r = main()
    # Example 3.10 (book line 1941): 0.7357 (printed "0.73"); 4 decimals
    assert abs(r["example_3_10"] - 0.7357) < 5e-5
    # book line 1910: 29.477 deg
    assert abs(r["angle_limit_deg"] - 29.477) < 5e-4
    # eps = 1/3: no mass reduction at any angle (book line 1935)
    assert np.all(r["mass_ratio"][1 / 3] > 1.0)
    assert np.all(r["mass_ratio"][0.001] >= 1 / math.sqrt(2) + 0.001)


def test_fig3_19_draws(tmp_path):
    from tenseg.plot import example_figure

    with example_figure(main, draw, tmp_path / "fig3_19.png") as (r, ax):
        # one curve per eps, the mu = 1 and angle-limit guides, the Example 3.10 square
        assert len(ax.lines) == len(EPS) + 3
        for line, mu in zip(ax.lines, r["mass_ratio"].values(), strict=False):
            np.testing.assert_allclose(line.get_ydata(), mu)
        square = ax.lines[-1]
        assert square.get_marker() == "s"
        assert float(square.get_ydata()[0]) == r["example_3_10"]
        assert "Fig. 3.19" in ax.get_title() and ax.get_legend() is not None


if __name__ == "__main__":
    print(main(sys.argv[1] if len(sys.argv) > 1 else "fig3_19_dbar_unit.png")["example_3_10"])
