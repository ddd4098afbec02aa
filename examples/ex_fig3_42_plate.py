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
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        from tenseg.plot import save_figure

        fig = draw(out)
        save_figure(fig, path)
        plt.close(fig)
    return out


def draw(out: dict[Any, Any]) -> Any:
    """The figure of the numbers ``main`` returns."""
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 4.8))
    for a in AREA_RATIOS:
        c = out[a]
        (line,) = ax.plot(c["rings"], c["mu"], "-", marker=".", label=f"$A/\\ell_0^2$ = {a:g}")
        ax.plot(c["optimal_rings"], c["optimal_mu"], "s", ms=8, mfc="none", mew=1.5,
                color=line.get_color())
        ax.annotate(f"$n_r$ = {c['optimal_rings']}", (c["optimal_rings"], c["optimal_mu"]),
                    textcoords="offset points", xytext=(0, 9), ha="center", fontsize=8,
                    color=line.get_color())
    ax.plot([], [], "ks", mfc="none", label="minimum")
    ax.set_xlabel("number of rings $n_r$  (n = 1 + 3 $n_r$($n_r$ - 1) prisms, (3.64))")
    ax.set_ylabel("mass ratio $\\mu_n = m_n/m(\\ell_0)$")
    ax.set_title(f"Three-bar tensegrity plate: $\\mu_n$ versus $n_r$, $\\epsilon$ = {EPS:g}, "
                 "(3.62)-(3.65) (book Fig. 3.42)", fontsize=11)
    ax.set_xticks(out[AREA_RATIOS[0]]["rings"])
    ax.set_ylim(0, 55)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="upper right")
    fig.tight_layout()
    return fig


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
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    path = tmp_path / "fig3_42.png"
    out = main(str(path))
    assert path.stat().st_size > 0
    fig = draw(out)
    ax = fig.axes[0]
    curves = [ln for ln in ax.lines if ln.get_label().startswith("$A/")]
    assert len(curves) == len(AREA_RATIOS)
    np.testing.assert_array_equal(curves[1].get_ydata(), out[10.0]["mu"])
    squares = [ln for ln in ax.lines if ln.get_marker() == "s" and len(ln.get_xdata())]
    assert [int(ln.get_xdata()[0]) for ln in squares] == [3, 4, 5]
    assert "Fig. 3.42" in ax.get_title()
    plt.close(fig)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "fig3_42_plate.png")
