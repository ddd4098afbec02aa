r"""Hexagonal three-bar tensegrity plates: mu over the rings n_r, Fig. 3.42 (book line 2410).

(3.62)-(3.63) with n = 1 + 3 n_r (n_r - 1) prisms (3.64) and the overlap factor
xi(n_r) of (3.65), eps = 0.05, A/l0^2 = 5, 10, 20 (Example 3.18), with
z^4 = A/l0^2 (ERRATA 17: the printed z^2 = sqrt(A/l0) is dimensionally
inconsistent).  Squares mark the minima, at n_r = 3, 4, 5.  The ratio is to a
single bar under the lumped load and is not to be compared with 1 (book line
2373).  Run it to draw the figure::

    .venv/bin/python examples/ex_fig3_42_plate.py [out.png]
"""

from __future__ import annotations

import sys
from typing import Any

import numpy as np

from tenseg.design.plate import plate_area_factor, plate_mass_ratios
from tenseg.plot import plot_mass_ratio_curves, render_figure

EPS = 0.05
AREA_RATIOS = (5.0, 10.0, 20.0)
RINGS_MAX = 10


def main(path: str | None = None) -> dict[Any, Any]:
    out: dict[Any, Any] = {}
    for a in AREA_RATIOS:
        c = plate_mass_ratios(a, EPS, rings_max=RINGS_MAX)
        out[a] = {"rings": c.n, "mu": c.mass_ratio, "optimal_rings": c.optimal_n,
                  "optimal_mu": c.optimal_mass_ratio}
    out["xi"] = plate_area_factor(out[AREA_RATIOS[0]]["rings"])
    if path:
        render_figure(draw, path, out)
    return out


def draw(out: dict[Any, Any]) -> Any:
    """The figure of the numbers ``main`` returns."""
    cs = [out[a] for a in AREA_RATIOS]
    # no guide at mu = 1: the ratio is to a bar under the lumped load (book line 2373)
    ax = plot_mass_ratio_curves(
        None, [(c["rings"], c["mu"], c["optimal_rings"], c["optimal_mu"]) for c in cs],
        figsize=(7, 4.8), labels=[f"$A/\\ell_0^2$ = {a:g}" for a in AREA_RATIOS],
        optimum_label="minimum", reference=None, ylim=(0, 55),
        xlabel="number of rings $n_r$  (n = 1 + 3 $n_r$($n_r$ - 1) prisms, (3.64))",
        title=f"Three-bar tensegrity plate: $\\mu_n$ versus $n_r$, $\\epsilon$ = {EPS:g}, "
              "(3.62)-(3.65) (book Fig. 3.42)",
        legend={"loc": "upper right"})
    for j, c in enumerate(cs):   # the helper's default colours: C0, C1, ...
        ax.annotate(f"$n_r$ = {c['optimal_rings']}", (c["optimal_rings"], c["optimal_mu"]),
                    textcoords="offset points", xytext=(0, 9), ha="center", fontsize=8,
                    color=f"C{j}")
    return ax.figure


def test_fig3_42_numbers():
    # Example 3.18 (book line 2412): the minima (squares) are at n_r = 3, 4, 5
    out = main()
    assert [out[a]["optimal_rings"] for a in AREA_RATIOS] == [3, 4, 5]
    # xi(n_r) of (3.65): 0.602, 0.684 at 2, 3 rings (book line 2405 prints 0.60, 0.68)
    np.testing.assert_allclose(out["xi"][:2], [0.602, 0.684], atol=5e-4)
    # more area needs more mass at every ring count
    mus = np.array([out[a]["mu"] for a in AREA_RATIOS])
    assert np.all(np.diff(mus, axis=0) > 0)


def test_fig3_42_draws(tmp_path):
    from tenseg.plot import example_figure, labelled_lines, marked_lines

    with example_figure(main, draw, tmp_path / "fig3_42.png") as (out, ax):
        curves = labelled_lines(ax, "$A/")
        assert len(curves) == len(AREA_RATIOS)
        np.testing.assert_array_equal(curves[1].get_ydata(), out[10.0]["mu"])
        assert [int(ln.get_xdata()[0]) for ln in marked_lines(ax, "s")] == [3, 4, 5]
        assert "Fig. 3.42" in ax.get_title()



if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "fig3_42_plate.png")
