"""Self-similar D-Bar: mu_n over n at eps = 0.05, Fig. 3.20 and Example 3.12.

(3.41), book line 1975, solid lines, against the T-Bar of (3.17), dashed, for
the same angles.  Example 3.12 (book line 2010) reads the optimum off the
figure as n* = 4, 4, 3 for alpha = 10, 20, 25 deg; (3.41) has its minima at
n = 5, 4, 2 (marked), which (3.42)-(3.43) with sin^2(alpha) in the denominator
also give (ERRATA 13).  Run it to draw the figure::

    .venv/bin/python examples/ex_fig3_20_dbar_complexity.py [out.png]
"""

from __future__ import annotations

import math
import sys
from typing import Any

import numpy as np

from tenseg.design.dbar import dbar_complexity, dbar_optimal_complexity
from tenseg.design.tbar import tbar_mass_ratio
from tenseg.plot import plot_mass_ratio_curves, render_figure

EPS = 0.05
ALPHAS_DEG = (10.0, 20.0, 25.0)
N_MAX = 10


def main(path: str | None = None) -> dict[str, Any]:
    n = np.arange(1, N_MAX + 1)
    dbar = {a: dbar_complexity(math.radians(a), EPS, n_min=1, n_max=N_MAX) for a in ALPHAS_DEG}
    tbar = {a: tbar_mass_ratio(n, math.radians(a), EPS) for a in ALPHAS_DEG}
    floor = {a: dbar_optimal_complexity(math.radians(a), EPS).floor for a in ALPHAS_DEG}
    out = {"n": n, "dbar": {a: c.mass_ratio for a, c in dbar.items()},
           "tbar": tbar, "optimal_n": {a: c.optimal_n for a, c in dbar.items()},
           "floor_3_43": floor}
    if path:
        render_figure(draw, path, out)
    return out


def draw(out: dict[str, Any]) -> Any:
    """The figure of the numbers ``main`` returns."""
    n, opt = out["n"], out["optimal_n"]
    ax = plot_mass_ratio_curves(
        None, [(n, out["dbar"][a], opt[a], np.interp(opt[a], n, out["dbar"][a]))
             for a in ALPHAS_DEG],
        figsize=(7, 5.6), labels=[rf"D-Bar, $\alpha$ = {a:g}$^\circ$ (3.41)" for a in ALPHAS_DEG],
        marker="o", marker_size=3, companions=[(n, out["tbar"][a]) for a in ALPHAS_DEG],
        companion_labels=[rf"T-Bar, $\alpha$ = {a:g}$^\circ$ (3.17)" for a in ALPHAS_DEG],
        companion_width=1.5, optimum_label=[f"optimum n = {opt[a]}" for a in ALPHAS_DEG],
        reference_style=":", xlabel="complexity n (self-similar iterations)",
        ylabel=r"mass ratio $\mu_n = m_n / m(\ell_0)$", ylim=(0, 1.5), title_size=12,
        title=rf"Fig. 3.20: $\mu_n$ versus n, $\epsilon$ = {EPS:g} (D-Bar solid, T-Bar dashed)",
        legend={"below": 3, "fontsize": 7.5})
    return ax.figure


def test_fig3_20_numbers():
    r = main()
    # Example 3.12 (book line 2010) prints 4, 4, 3; (3.41) gives 5, 4, 2 (ERRATA 13)
    assert r["optimal_n"] == {10.0: 5, 20.0: 4, 25.0: 2}
    assert r["floor_3_43"] == r["optimal_n"]
    # mu_1 of the D-Bar at 10 deg: (3.37) with eps = 0.05
    assert abs(r["dbar"][10.0][0] - ((2 * math.cos(math.radians(10)) ** 5) ** -0.5
                                     + 0.05 / math.cos(math.radians(10)) ** 2)) < 1e-14


def test_fig3_20_draws(tmp_path):
    from tenseg.plot import example_figure

    with example_figure(main, draw, tmp_path / "fig3_20.png") as (r, ax):
        # per angle: D-Bar curve, T-Bar curve, optimum marker; plus the mu = 1 guide
        assert len(ax.lines) == 3 * len(ALPHAS_DEG) + 1
        for k, a in enumerate(ALPHAS_DEG):
            d, t, opt = ax.lines[3 * k: 3 * k + 3]
            np.testing.assert_allclose(d.get_ydata(), r["dbar"][a])
            np.testing.assert_allclose(t.get_ydata(), r["tbar"][a])
            assert opt.get_marker() == "s" and int(opt.get_xdata()[0]) == r["optimal_n"][a]
        assert "Fig. 3.20" in ax.get_title() and ax.get_legend() is not None


if __name__ == "__main__":
    print(main(sys.argv[1] if len(sys.argv) > 1 else "fig3_20_dbar_complexity.png")["optimal_n"])
