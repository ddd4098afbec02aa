r"""T-Bar columns of constant angle: mu_n over the order n, (3.17), Fig. 3.8 (book line 1699).

.. math:: \mu_n = 2^{-n} + \tan^{5/2}\alpha\,(1 - 2^{-n}) + n\epsilon(1 + \tan^2\alpha)

with eps = 0.05.  Squares mark the integer optimum of each curve
(:func:`tenseg.design.tbar.tbar_complexity`), crosses the stationary point
(3.20) of the smooth extension; the floor (3.21) of the stationary point is
not always the integer optimum (it is the floor or the ceiling).  Run it to
draw the figure::

    .venv/bin/python examples/ex_fig3_08_tbar_complexity.py [out.png]
"""

from __future__ import annotations

import math
import sys
from typing import Any

import numpy as np

from tenseg.design.tbar import tbar_complexity, tbar_optimal_complexity

EPS = 0.05
ALPHAS_DEG = (5.0, 10.0, 15.0, 20.0, 25.0, 30.0)
N_MAX = 12


def main(path: str | None = None) -> dict[str, Any]:
    out: dict[str, Any] = {"n": np.arange(1, N_MAX + 1)}
    for deg in ALPHAS_DEG:
        curve = tbar_complexity(math.radians(deg), EPS, n_max=N_MAX)
        star = tbar_optimal_complexity(math.radians(deg), EPS)
        out[deg] = {"mu": curve.mass_ratio, "optimal_n": curve.optimal_n,
                    "optimal_mu": curve.optimal_mass_ratio, "n_star": star.continuous,
                    "mu_star": star.mass_ratio, "floor": star.floor}
    if path:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        from tenseg.plot import save_figure

        fig = draw(out)
        save_figure(fig, path)
        plt.close(fig)
    return out


def draw(out: dict[str, Any]) -> Any:
    """The figure of the numbers ``main`` returns."""
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 4.8))
    n = out["n"]
    for deg in ALPHAS_DEG:
        c = out[deg]
        (line,) = ax.plot(n, c["mu"], "-", marker=".", label=f"$\\alpha$ = {deg:g}°")
        ax.plot(c["optimal_n"], c["optimal_mu"], "s", ms=8, mfc="none", mew=1.5,
                color=line.get_color())
        ax.plot(c["n_star"], c["mu_star"], "x", ms=6, color=line.get_color())
    ax.plot([], [], "ks", mfc="none", label="integer optimum $n^*$")
    ax.plot([], [], "kx", label="stationary point (3.20)")
    ax.axhline(1.0, color="0.4", lw=0.8, ls="--")
    ax.set_xlabel("order n (self-similar iterations)")
    ax.set_ylabel("mass ratio $\\mu_n = m_n/m(\\ell_0)$")
    ax.set_title(f"T-Bar, constant $\\alpha$: $\\mu_n$ versus n, $\\epsilon$ = {EPS:g}, (3.17) "
                 "(book Fig. 3.8)", fontsize=11)
    ax.set_xticks(n)
    ax.set_ylim(0, 1.05)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, ncol=2, loc="upper right")
    fig.tight_layout()
    return fig


def test_fig3_08_numbers():
    out = main()
    t = np.tan(np.radians(15.0))
    n = out["n"]
    np.testing.assert_allclose(out[15.0]["mu"],
                               2.0**-n + t**2.5 * (1 - 2.0**-n) + n * EPS * (1 + t * t),
                               rtol=1e-14)
    for deg in ALPHAS_DEG:
        c = out[deg]
        assert c["optimal_n"] in (max(c["floor"], 1), c["floor"] + 1)
        assert c["optimal_mu"] == c["mu"].min()
        assert c["mu_star"] <= c["optimal_mu"]
    # "clearly there exists a minimum mass at a finite number of iterations" (book line 1713)
    assert all(out[d]["optimal_n"] < N_MAX for d in ALPHAS_DEG)


def test_fig3_08_draws(tmp_path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    path = tmp_path / "fig3_08.png"
    out = main(str(path))
    assert path.stat().st_size > 0
    fig = draw(out)
    ax = fig.axes[0]
    curves = [ln for ln in ax.lines if ln.get_label().startswith("$\\alpha$")]
    assert len(curves) == len(ALPHAS_DEG)
    np.testing.assert_array_equal(curves[2].get_ydata(), out[15.0]["mu"])
    squares = [ln for ln in ax.lines if ln.get_marker() == "s" and len(ln.get_xdata())]
    assert [int(ln.get_xdata()[0]) for ln in squares] == [out[d]["optimal_n"]
                                                          for d in ALPHAS_DEG]
    assert "Fig. 3.8" in ax.get_title()
    plt.close(fig)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "fig3_08_tbar_complexity.png")
