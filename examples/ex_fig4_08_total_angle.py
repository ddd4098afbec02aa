r"""The optimal total angle :math:`q\phi^*` over :math:`\rho`, Fig. 4.8 (book line 2922).

.. math:: q\phi^* = q\arctan\frac{\rho^{-1/q} - \rho^{1/q}}{2}
          \ \xrightarrow[q\to\infty]{}\ \ln\rho^{-1}

for q = 1, 2, 3, 4, 5, 10 and the limit (dashed).  The curves cross the
dotted line :math:`q\phi^* = 180^\circ` (the foundation circle fully used) at
:math:`\rho_\pi` of (4.27), marked by circles, only for q >= 3 (ERRATA 20);
the limit crosses it at :math:`\rho = e^{-\pi}` (dotted vertical), to the
left of which the material overlaps (grey).  Run it to draw the figure::

    .venv/bin/python examples/ex_fig4_08_total_angle.py [out.png]
"""

from __future__ import annotations

import math
import sys
from typing import Any

import numpy as np

from tenseg.design.michell import (
    michell_overlap_rho,
    michell_total_angle,
    michell_total_angle_limit,
)
from tenseg.plot import evaluate_curves, plot_curves_over, render_figure

ORDERS = (1, 2, 3, 4, 5, 10)
RHO_PI = math.exp(-math.pi)
DEG = 180.0 / math.pi


def main(path: str | None = None) -> dict[str, Any]:
    rho = np.geomspace(1e-3, 0.999, 500)
    out: dict[str, Any] = {"rho": rho, "limit": michell_total_angle_limit(rho) * DEG,
                           **evaluate_curves(michell_total_angle, rho, ORDERS, scale=DEG)}
    out["rho_pi"] = {q: float(michell_overlap_rho(q)) for q in ORDERS if q >= 3}
    if path:
        render_figure(draw, path, out)
    return out


def draw(out: dict[str, Any]) -> Any:
    """The figure of the numbers ``main`` returns."""
    return plot_curves_over(
        None, out["rho"], [out[q] for q in ORDERS], labels=[f"q = {q}" for q in ORDERS],
        shade=(1e-3, RHO_PI, r"material overlap, $\rho \leq e^{-\pi}$"),
        limit=(out["limit"], r"q $\to\infty$: $\ln\rho^{-1}$"),
        points=(list(out["rho_pi"].values()), 180.0, r"$\rho_\pi$ (4.27), $q \geq 3$"),
        point_size=7, hlines=(180.0,), vlines=(RHO_PI,), xlim=(1e-3, 1), ylim=(0, 270),
        xlabel=r"$\rho = r_q / r_0$", ylabel=r"total angle $q\,\phi^*$ (deg)",
        title=r"Optimal total angle $q\phi^*$ (book Fig. 4.8)",
        legend={"loc": "upper right"}).figure


def test_fig4_08_numbers():
    import pytest

    out = main()
    rho = out["rho"]
    for q in ORDERS:
        # q phi* = q arctan((rho^-1/q - rho^1/q)/2) (4.32), below its limit ln(1/rho)
        x = rho ** (1 / q)
        np.testing.assert_allclose(out[q], q * np.arctan((1 / x - x) / 2) * DEG, rtol=1e-10)
        assert np.all(out[q] < out["limit"])
    # q = 1, 2 never reach 180 deg (book line 2932); rho_pi (4.27) only for q >= 3 (ERRATA 20)
    assert out[1].max() < 90 and out[2].max() < 180
    for q, rp in out["rho_pi"].items():
        assert float(michell_total_angle(rp, q)) * DEG == pytest.approx(180.0, rel=1e-12)
        assert rp < RHO_PI
    assert float(michell_total_angle_limit(RHO_PI)) * DEG == pytest.approx(180.0, rel=1e-12)


def test_fig4_08_draws(tmp_path):
    from tenseg.plot import example_figure, labelled_lines

    with example_figure(main, draw, tmp_path / "fig4_08.png") as (out, ax):
        curves = labelled_lines(ax, "q = ")
        assert [ln.get_label() for ln in curves] == [f"q = {q}" for q in ORDERS]
        np.testing.assert_array_equal(curves[3].get_ydata(), out[4])
        (limit,) = labelled_lines(ax, "q $\\to")
        np.testing.assert_array_equal(limit.get_ydata(), out["limit"])
        (marks,) = labelled_lines(ax, "$\\rho_\\pi$")
        np.testing.assert_allclose(marks.get_xdata(), list(out["rho_pi"].values()))
        assert "Fig. 4.8" in ax.get_title() and "deg" in ax.get_ylabel()


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "fig4_08_total_angle.png")
