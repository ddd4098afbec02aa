"""Planar against three-dimensional D-Bar columns: mu_n over n at eps = 0.05, Fig. 3.23.

(3.46), book line 2056, for N = 3 (solid) and (3.41) for N = 2 (dashed), at
constant angles below the 3-D limit 19.25 deg (4 cos^5 a > 3, book line 2070).
The string part does not depend on N; the 3-D bars save less per level
(sqrt(3/(4 cos^5 a)) against (2 cos^5 a)^(-1/2)).  Run it to draw the figure::

    .venv/bin/python examples/ex_fig3_23_dbar_3d.py [out.png]
"""

from __future__ import annotations

import math
import sys
from typing import Any

import numpy as np

from tenseg.design.dbar import dbar_angle_limit, dbar_complexity, dbar_optimal_complexity
from tenseg.plot import plot_mass_ratio_curves, render_figure

EPS = 0.05
ALPHAS_DEG = (5.0, 10.0, 15.0)
N_MAX = 8


def main(path: str | None = None) -> dict[str, Any]:
    curves = {(N, a): dbar_complexity(math.radians(a), EPS, N=N, n_min=1, n_max=N_MAX)
              for N in (2, 3) for a in ALPHAS_DEG}
    out = {"mass_ratio": {key: c.mass_ratio for key, c in curves.items()},
           "optimal_n": {key: c.optimal_n for key, c in curves.items()},
           "limit_deg": math.degrees(dbar_angle_limit(3))}
    if path:
        render_figure(draw, path, out)
    return out


def draw(out: dict[str, Any]) -> Any:
    """The figure of the numbers ``main`` returns."""
    n, mu, opt = np.arange(1, N_MAX + 1), out["mass_ratio"], out["optimal_n"]
    # solid: 3-D (N = 3) with its optimum; dashed companion: the planar D-Bar (N = 2)
    ax = plot_mass_ratio_curves(
        None, [(n, mu[(3, a)], opt[(3, a)], np.interp(opt[(3, a)], n, mu[(3, a)]))
             for a in ALPHAS_DEG],
        figsize=(7, 5.6), labels=[rf"3-D, N = 3 (3.46), $\alpha$ = {a:g}$^\circ$"
                                  for a in ALPHAS_DEG],
        marker="o", marker_size=3, companions=[(n, mu[(2, a)]) for a in ALPHAS_DEG],
        companion_labels=[rf"planar, N = 2 (3.41), $\alpha$ = {a:g}$^\circ$"
                          for a in ALPHAS_DEG],
        companion_width=1.5, optimum_label=[f"3-D optimum n = {opt[(3, a)]}"
                                            for a in ALPHAS_DEG],
        reference_style=":", xlabel="complexity n (self-similar iterations)",
        ylabel=r"mass ratio $\mu_n = m_n / m(\ell_0)$", ylim=(0, 1.6), title_size=12,
        title=rf"Fig. 3.23: D-Bar $\mu_n$ versus n, $\epsilon$ = {EPS:g}: "
              "N = 3 solid, N = 2 dashed",
        legend={"below": 3, "fontsize": 7.5})
    return ax.figure


def test_fig3_23_numbers():
    r = main()
    # book line 2070: 19.25 deg for N = 3
    assert abs(r["limit_deg"] - 19.25) < 5e-3
    for a in ALPHAS_DEG:
        mu3, mu2 = r["mass_ratio"][(3, a)], r["mass_ratio"][(2, a)]
        # (3.47) at n = 1 and the N-independent string part of (3.46)
        c = math.cos(math.radians(a))
        assert abs(mu3[0] - (math.sqrt(3 / (4 * c**5)) + EPS / c**2)) < 1e-14
        bars3 = (3 / (4 * c**5)) ** (np.arange(1, N_MAX + 1) / 2)
        bars2 = (2 * c**5) ** (-np.arange(1, N_MAX + 1) / 2)
        np.testing.assert_allclose(mu3 - bars3, mu2 - bars2, rtol=1e-12)
        assert np.all(mu3 > mu2)
    # the integer optimum is the floor or the ceiling of the stationary point (3.42), N = 3
    for a in ALPHAS_DEG:
        star = dbar_optimal_complexity(math.radians(a), EPS, N=3).continuous
        assert r["optimal_n"][(3, a)] in (max(1, math.floor(star)), max(1, math.ceil(star)))
    assert r["optimal_n"][(3, 5.0)] == 7 and r["optimal_n"][(3, 15.0)] == 1


def test_fig3_23_draws(tmp_path):
    from tenseg.plot import example_figure

    with example_figure(main, draw, tmp_path / "fig3_23.png") as (r, ax):
        assert len(ax.lines) == 3 * len(ALPHAS_DEG) + 1
        for k, a in enumerate(ALPHAS_DEG):
            three, two, opt = ax.lines[3 * k: 3 * k + 3]
            np.testing.assert_allclose(three.get_ydata(), r["mass_ratio"][(3, a)])
            np.testing.assert_allclose(two.get_ydata(), r["mass_ratio"][(2, a)])
            assert opt.get_marker() == "s" and int(opt.get_xdata()[0]) == r["optimal_n"][(3, a)]
        assert "Fig. 3.23" in ax.get_title() and ax.get_legend() is not None


if __name__ == "__main__":
    print(main(sys.argv[1] if len(sys.argv) > 1 else "fig3_23_dbar_3d.png")["optimal_n"])
