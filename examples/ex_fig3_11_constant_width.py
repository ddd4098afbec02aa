r"""Constant-width T-Bar columns: mu_n over n for several l0/w, (3.23), Fig. 3.11 (book line 1770).

Example 3.5 (book line 1764), eps = 0.001.  Solid: (3.23), the radial bars
of levels 1..k on the boundary (k of (3.22)), deeper levels at
:math:`\alpha_1`; dashed: :math:`\phi(n, n)`, every level on the boundary
(angles past 45 deg).  The two coincide up to n = k (star) and split after
it; squares mark the optima, all at :math:`n^* = 9`.  Run it to draw the
figure::

    .venv/bin/python examples/ex_fig3_11_constant_width.py [out.png]
"""

from __future__ import annotations

import sys
from typing import Any

import numpy as np

from tenseg.design.tbar import (
    constant_width_complexity,
    constant_width_levels,
    constant_width_mass_ratio,
)

EPS = 0.001
ASPECTS = (2.3, 5.0, 10.0, 20.0, 50.0)
N_MAX = 14


def main(path: str | None = None) -> dict[str, Any]:
    n = np.arange(1, N_MAX + 1)
    out: dict[str, Any] = {"n": n}
    for aspect in ASPECTS:
        c = constant_width_complexity(aspect, EPS, n_max=N_MAX)
        out[aspect] = {"mu": c.mass_ratio, "phi_nn": constant_width_mass_ratio(
            n, aspect, EPS, capped=False), "k": constant_width_levels(aspect),
            "optimal_n": c.optimal_n, "optimal_mu": c.optimal_mass_ratio}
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

    fig, ax = plt.subplots(figsize=(7.5, 5.2))
    n = out["n"]
    for j, aspect in enumerate(ASPECTS):
        c, color = out[aspect], f"C{j}"
        ax.plot(n, c["mu"], "-", marker=".", color=color,
                label=f"$\\ell_0/w$ = {aspect:g} (k = {c['k']})")
        ax.plot(n, c["phi_nn"], "--", color=color, lw=1)
        ax.plot(c["k"], c["mu"][c["k"] - 1], "*", ms=11, color=color)
        ax.plot(c["optimal_n"], c["optimal_mu"], "s", ms=8, mfc="none", mew=1.5, color=color)
    ax.plot([], [], "k--", lw=1, label="$\\phi(n, n)$: all levels on the boundary")
    ax.plot([], [], "k*", ms=9, label="n = k")
    ax.plot([], [], "ks", mfc="none", label="optimum $n^*$")
    ax.set_yscale("log")
    ax.set_ylim(0.01, 1.5)
    ax.set_xticks(n)
    ax.set_xlabel("order n (self-similar iterations)")
    ax.set_ylabel("mass ratio $\\mu_n = m_n/m(\\ell_0)$")
    ax.set_title(f"Constant-width T-Bar column: $\\mu_n$ versus n, $\\epsilon$ = {EPS:g}, (3.23)"
                 " (book Fig. 3.11)", fontsize=10.5)
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=3)
    fig.tight_layout()
    return fig


def test_fig3_11_numbers():
    out = main()
    for aspect in ASPECTS:
        c = out[aspect]
        # Example 3.5 (book line 1767): all optima at n* = 9
        assert c["optimal_n"] == 9
        k = c["k"]
        np.testing.assert_array_equal(c["mu"][:k], c["phi_nn"][:k])     # coincide up to n = k
        assert np.all(c["mu"][k:] < c["phi_nn"][k:])                    # and split after it
    assert [out[a]["k"] for a in ASPECTS] == [2, 3, 4, 5, 6]            # (3.22)


def test_fig3_11_draws(tmp_path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    path = tmp_path / "fig3_11.png"
    out = main(str(path))
    assert path.stat().st_size > 0
    fig = draw(out)
    ax = fig.axes[0]
    solid = [ln for ln in ax.lines if ln.get_label().startswith("$\\ell_0/w$")]
    assert len(solid) == len(ASPECTS)
    np.testing.assert_array_equal(solid[2].get_ydata(), out[10.0]["mu"])
    squares = [ln for ln in ax.lines if ln.get_marker() == "s" and len(ln.get_xdata())]
    assert [int(ln.get_xdata()[0]) for ln in squares] == [9] * len(ASPECTS)
    assert ax.get_yscale() == "log" and "Fig. 3.11" in ax.get_title()
    plt.close(fig)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "fig3_11_constant_width.png")
