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

EPS = 0.05
ALPHAS_DEG = (10.0, 20.0, 25.0)
N_MAX = 10


def main(path: str | None = None) -> dict[str, Any]:
    n = np.arange(1, N_MAX + 1)
    dbar = {a: dbar_complexity(math.radians(a), EPS, n_min=1, n_max=N_MAX) for a in ALPHAS_DEG}
    tbar = {a: tbar_mass_ratio(n, math.radians(a), EPS) for a in ALPHAS_DEG}
    floor = {a: dbar_optimal_complexity(math.radians(a), EPS).floor for a in ALPHAS_DEG}
    if path:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        from tenseg.plot import save_figure

        fig, ax = plt.subplots(figsize=(7, 5.6))
        for k, a in enumerate(ALPHAS_DEG):
            color = f"C{k}"
            c = dbar[a]
            ax.plot(c.n, c.mass_ratio, "-o", color=color, ms=3,
                    label=rf"D-Bar, $\alpha$ = {a:g}$^\circ$ (3.41)")
            ax.plot(n, tbar[a], "--", color=color, label=rf"T-Bar, $\alpha$ = {a:g}$^\circ$ (3.17)")
            ax.plot([c.optimal_n], [c.optimal_mass_ratio], "s", color=color, ms=8, mfc="none",
                    mew=1.5, label=rf"optimum n = {c.optimal_n}")
        ax.axhline(1.0, color="0.4", lw=0.8, ls=":")
        ax.set_xlabel("complexity n (self-similar iterations)")
        ax.set_ylabel(r"mass ratio $\mu_n = m_n / m(\ell_0)$")
        ax.set_title(rf"Fig. 3.20: $\mu_n$ versus n, $\epsilon$ = {EPS:g} (D-Bar solid, "
                     "T-Bar dashed)")
        ax.set_xticks(n)
        ax.set_ylim(0, 1.5)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7.5, ncol=3, loc="upper center", bbox_to_anchor=(0.5, -0.13))
        fig.tight_layout()
        save_figure(fig, path)
    return {"n": n, "dbar": {a: c.mass_ratio for a, c in dbar.items()},
            "tbar": tbar, "optimal_n": {a: c.optimal_n for a, c in dbar.items()},
            "floor_3_43": floor}


def test_fig3_20_numbers():
    r = main()
    # Example 3.12 (book line 2010) prints 4, 4, 3; (3.41) gives 5, 4, 2 (ERRATA 13)
    assert r["optimal_n"] == {10.0: 5, 20.0: 4, 25.0: 2}
    assert r["floor_3_43"] == r["optimal_n"]
    # mu_1 of the D-Bar at 10 deg: (3.37) with eps = 0.05
    assert abs(r["dbar"][10.0][0] - ((2 * math.cos(math.radians(10)) ** 5) ** -0.5
                                     + 0.05 / math.cos(math.radians(10)) ** 2)) < 1e-14


def test_fig3_20_draws(tmp_path):
    import matplotlib.pyplot as plt

    out = tmp_path / "fig3_20.png"
    r = main(str(out))
    assert out.exists() and out.stat().st_size > 0
    ax = plt.gcf().axes[0]
    # per angle: D-Bar curve, T-Bar curve, optimum marker; plus the mu = 1 guide
    assert len(ax.lines) == 3 * len(ALPHAS_DEG) + 1
    for k, a in enumerate(ALPHAS_DEG):
        d, t, opt = ax.lines[3 * k: 3 * k + 3]
        np.testing.assert_allclose(d.get_ydata(), r["dbar"][a])
        np.testing.assert_allclose(t.get_ydata(), r["tbar"][a])
        assert opt.get_marker() == "s" and int(opt.get_xdata()[0]) == r["optimal_n"][a]
    assert "Fig. 3.20" in ax.get_title() and ax.get_legend() is not None
    plt.close("all")


if __name__ == "__main__":
    print(main(sys.argv[1] if len(sys.argv) > 1 else "fig3_20_dbar_complexity.png")["optimal_n"])
