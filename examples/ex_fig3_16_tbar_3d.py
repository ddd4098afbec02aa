r"""Planar and three-dimensional T-Bars: mu_n over n, (3.17) and (3.28), Fig. 3.16 (book line 1843).

eps = 0.05; dashed: planar (N = 2, (3.17)); solid: N = 3 as the book prints
it, (3.28),

.. math:: \mu_n^3 = 2^{-n} + \tfrac32\tan^{5/2}\alpha\,(1 - 2^{-n})
          + \tfrac32 n\epsilon(1 + \tan^2\alpha);

dotted: N = 3 with the forces a built unit carries in equilibrium
(:math:`\sqrt{3/2}` on the radial bars, 1 on the strings; ERRATA 12), which
is what the generated, solved and sized structure weighs
(:func:`tenseg.design.tbar.check_tbar`).  Squares: integer optima.  Run it
to draw the figure::

    .venv/bin/python examples/ex_fig3_16_tbar_3d.py [out.png]
"""

from __future__ import annotations

import math
import sys
from typing import Any

import numpy as np

from tenseg.design.tbar import tbar_complexity
from tenseg.plot import plot_mass_ratio_curves, render_figure

EPS = 0.05
ALPHAS_DEG = (10.0, 20.0, 30.0)
N_MAX = 12
KINDS = (("planar", 2, False, "--"), ("printed", 3, True, "-"), ("consistent", 3, False, ":"))


def main(path: str | None = None) -> dict[str, Any]:
    out: dict[str, Any] = {"n": np.arange(1, N_MAX + 1)}
    for deg in ALPHAS_DEG:
        for kind, N, printed, _ in KINDS:
            c = tbar_complexity(math.radians(deg), EPS, N=N, printed=printed, n_max=N_MAX)
            out[(kind, deg)] = {"mu": c.mass_ratio, "optimal_n": c.optimal_n,
                                "optimal_mu": c.optimal_mass_ratio}
    if path:
        render_figure(draw, path, out)
    return out


def draw(out: dict[str, Any]) -> Any:
    """The figure of the numbers ``main`` returns."""
    names = {"planar": "N = 2, (3.17)", "printed": "N = 3, (3.28) printed",
             "consistent": "N = 3, force-consistent"}
    # per angle one colour; per kind one line style (the solid one drawn heavier)
    keys = [(kind, deg, style, f"C{j}") for j, deg in enumerate(ALPHAS_DEG)
            for kind, _, _, style in KINDS]
    cs = [out[(kind, deg)] for kind, deg, _, _ in keys]
    ax = plot_mass_ratio_curves(
        None, [(out["n"], c["mu"], c["optimal_n"], c["optimal_mu"]) for c in cs],
        figsize=(7.5, 6.2), labels=[f"$\\alpha$ = {d:g}°, {names[kind]}" for kind, d, _, _ in keys],
        colors=[k[3] for k in keys], styles=[k[2] for k in keys],
        linewidths=[1.6 if k[2] == "-" else 1.2 for k in keys], marker=None,
        optimum_label="integer optimum", optimum_size=7,
        ylabel="mass ratio $\\mu_n^N = m_n/m(\\ell_0)$", ylim=(0, 1.3),
        title=f"T-Bar, planar and 3-D: $\\mu_n$ versus n, $\\epsilon$ = {EPS:g} "
              "(book Fig. 3.16)",
        legend={"below": 3, "fontsize": 7.5})
    return ax.figure


def test_fig3_16_numbers():
    out = main()
    n = out["n"]
    for deg in ALPHAS_DEG:
        t = math.tan(math.radians(deg))
        np.testing.assert_allclose(       # (3.28), book line 1853
            out[("printed", deg)]["mu"],
            2.0**-n + 1.5 * t**2.5 * (1 - 2.0**-n) + 1.5 * n * EPS * (1 + t * t), rtol=1e-14)
        # "the price for three-dimensional stability ... is less mass savings" (book line 1858)
        assert np.all(out[("printed", deg)]["mu"] > out[("planar", deg)]["mu"])
        assert np.all(out[("consistent", deg)]["mu"] > out[("planar", deg)]["mu"])
        assert np.all(out[("consistent", deg)]["mu"] < out[("printed", deg)]["mu"])


def test_fig3_16_draws(tmp_path):
    from tenseg.plot import example_figure, labelled_lines

    with example_figure(main, draw, tmp_path / "fig3_16.png") as (out, ax):
        curves = labelled_lines(ax, "$\\alpha$")
        assert len(curves) == 3 * len(ALPHAS_DEG)
        assert [ln.get_linestyle() for ln in curves[:3]] == ["--", "-", ":"]
        np.testing.assert_array_equal(curves[1].get_ydata(), out[("printed", 10.0)]["mu"])
        assert "Fig. 3.16" in ax.get_title()



if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "fig3_16_tbar_3d.png")
