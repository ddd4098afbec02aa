r"""Constant-width T-Bar column with the yield limit: mu_n over n, (3.23) and (3.26), Fig. 3.14.

Book line 1833, Sec. 3.2.4.  l0/w = 10, steel bars and strings.  Beyond
:math:`n^{**}` of (3.26) the axial bars yield before they buckle and (3.23)
no longer holds; with one material :math:`2^{n^{**}} = 1/\epsilon`.  The
green area lies right of the points :math:`(n^{**}, \mu_{n^{**}})`
(triangles) of the curves: there yielding is the mode of failure.  Squares:
the optimum on :math:`n \le n^{**}`, "the smaller of the two numbers
computed from (3.23) and (3.26)" (book line 1821).  Run it to draw the
figure::

    .venv/bin/python examples/ex_fig3_14_tbar_yield.py [out.png]
"""

from __future__ import annotations

import sys
from typing import Any

import numpy as np

from tenseg.design.tbar import constant_width_complexity, tbar_yield_limit
from tenseg.materials import STEEL, load_for_epsilon

ASPECT = 10.0
LENGTH = 1.0
EPS = (0.001, 0.005, 0.01, 0.02, 0.05)
COLORS = {0.001: "C0", 0.005: "C1", 0.01: "C4", 0.02: "green", 0.05: "red"}
N_MAX = 12


def main(path: str | None = None) -> dict[str, Any]:
    n = np.arange(1, N_MAX + 1)
    out: dict[str, Any] = {"n": n}
    for eps in EPS:
        f = load_for_epsilon(eps, LENGTH, bars=STEEL)
        n_y = tbar_yield_limit(f, LENGTH, material=STEEL)
        c = constant_width_complexity(ASPECT, eps, n_max=N_MAX, yield_limit=n_y)
        free = constant_width_complexity(ASPECT, eps, n_max=N_MAX)
        out[eps] = {"mu": c.mass_ratio, "load": f, "n_yield": n_y,
                    "mu_yield": float(np.interp(n_y, n, c.mass_ratio)),
                    "optimal_n": c.optimal_n, "optimal_mu": c.optimal_mass_ratio,
                    "buckling_optimal_n": free.optimal_n, "limit_n": c.limit_n}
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

    fig, ax = plt.subplots(figsize=(7.5, 5.4))
    n = out["n"]
    top = 0.7
    locus = sorted((out[e]["n_yield"], out[e]["mu_yield"]) for e in EPS)
    # right of the points (n**, mu(n**)), down to the axis and up to the top of the frame
    right = n[-1] + 0.5
    xs = [p[0] for p in locus] + [locus[-1][0], right, right, locus[0][0]]
    ys = [p[1] for p in locus] + [0.0, 0.0, top, top]
    ax.fill(xs, ys, color="green", alpha=0.15, lw=0, label="yielding governs ($n > n^{**}$)")
    for eps in EPS:
        c, color = out[eps], COLORS[eps]
        ax.plot(n, c["mu"], "-", marker=".", color=color,
                label=f"$\\epsilon$ = {eps:g}: $n^{{**}}$ = {c['n_yield']:.2f}")
        ax.plot(c["n_yield"], c["mu_yield"], "^", ms=8, color=color)
        ax.plot(c["optimal_n"], c["optimal_mu"], "s", ms=9, mfc="none", mew=1.5, color=color)
    ax.plot([], [], "k^", label="$n^{**}$ (3.26)")
    ax.plot([], [], "ks", mfc="none", label="optimum on $n \\leq n^{**}$")
    ax.set_xlim(0.5, n[-1] + 0.5)
    ax.set_ylim(0, top)
    ax.set_xticks(n)
    ax.set_xlabel("order n (self-similar iterations)")
    ax.set_ylabel("mass ratio $\\mu_n = m_n/m(\\ell_0)$")
    ax.set_title(f"Constant-width T-Bar column, steel: $\\mu_n$ versus n, $\\ell_0/w$ = "
                 f"{ASPECT:g}, yield limit (book Fig. 3.14)", fontsize=10.5)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=3)
    fig.tight_layout()
    return fig


def test_fig3_14_numbers():
    out = main()
    for eps in EPS:
        c = out[eps]
        # one material: 2^n** = 1 / eps, (3.26) (book line 1814)
        assert abs(2.0 ** c["n_yield"] * eps - 1) < 1e-12
        assert c["limit_n"] == int(np.floor(c["n_yield"]))
        # the optimum is the smaller of the buckling optimum and n** (book line 1821)
        assert c["optimal_n"] == min(c["buckling_optimal_n"], c["limit_n"])
    assert [out[e]["optimal_n"] for e in EPS] == [9, 7, 6, 5, 3]


def test_fig3_14_draws(tmp_path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    path = tmp_path / "fig3_14.png"
    out = main(str(path))
    assert path.stat().st_size > 0
    fig = draw(out)
    ax = fig.axes[0]
    curves = [ln for ln in ax.lines if ln.get_label().startswith("$\\epsilon$")]
    assert len(curves) == len(EPS)
    np.testing.assert_array_equal(curves[0].get_ydata(), out[0.001]["mu"])
    assert len(ax.patches) == 1 and ax.patches[0].get_facecolor()[1] > 0.4   # the green area
    assert "Fig. 3.14" in ax.get_title()
    plt.close(fig)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "fig3_14_tbar_yield.png")
