r"""Discrete Michell spirals of order 3, 4, 6, 12 and the continuous one, Fig. 4.11 (line 2972).

Every spiral sweeps q phi = pi with beta = pi/4 (so phi = pi/q), from
n_00 at radius r0 clockwise, :func:`tenseg.design.michell.michell_spiral`.  As
q -> infinity they tend to the logarithmic spiral of Sec. 4.7.5 (book lines
3168-3217), :func:`tenseg.design.michell.michell_continuous_spiral`,
x(eta) = r0 e^(-eta cot beta) e^(-j eta): a normalised secant of a discrete
spiral, (a e^(-j phi) - 1)/c = -e^(j beta), makes the angle beta with the
radius whatever phi (book line 3180, the mirror image of the printed
(a e^(j phi) - 1)/c = -e^(-j beta)), and so does the tangent of the curve.
The discrete spirals do not lie on the curve: their radii shrink by
a = sin(beta)/sin(beta + phi) per step, slower than e^(-phi cot beta), so
they end at r_q = a^q r0 = 0.392, 0.25, 0.154, 0.088 r0 (q = 3, 4, 6, 12)
against e^(-pi) r0 = 0.0432 r0 for the curve (the "0.0432 = e^(-pi)" of book
line 2928), and q (ln(r_q/r0) + pi cot beta) -> (pi^2/2)/sin^2(beta) = pi^2:
the gap closes like 1/q.  With q phi = pi the end node lies on the negative
x axis, where the conjugate spiral (dotted) ends too: the limit of no
overlapping material.  The caption lists orders 3, 4, 6, 12 and infinity; the
text (book line 2985) names only 3, 4 and 12.  Run it to draw the figure::

    .venv/bin/python examples/ex_fig4_11_discrete_spirals.py [out.png]
"""

from __future__ import annotations

import math
import sys
from typing import Any

import numpy as np

from tenseg.design.michell import michell_continuous_spiral, michell_parameters, michell_spiral
from tenseg.plot import render_figure

ORDERS = (3, 4, 6, 12)
SWEEP = math.pi            # q phi
BETA = math.pi / 4
R0 = 1.0


def main(path: str | None = None) -> dict[str, Any]:
    discrete = {q: michell_spiral(q, SWEEP / q, BETA, R0) for q in ORDERS}
    a = {q: float(michell_parameters(SWEEP / q, BETA)[0]) for q in ORDERS}
    curve = michell_continuous_spiral(BETA, R0, angle=SWEEP, num=400)
    mirror = michell_continuous_spiral(BETA, R0, angle=SWEEP, num=400, family="conjugate")
    out = {"discrete": discrete, "a": a, "continuous": curve, "continuous_conjugate": mirror,
           "end_radius": {q: float(np.hypot(*discrete[q][:, -1])) for q in ORDERS},
           "continuous_end_radius": float(np.hypot(*curve[:, -1]))}
    if path:
        render_figure(draw, path, out)
    return out


def draw(out: dict[str, Any]) -> Any:
    """The figure of the numbers ``main`` returns."""
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(8.5, 5.2))
    colors = plt.get_cmap("plasma")(np.linspace(0.0, 0.8, len(ORDERS)))
    for (q, N), color in zip(out["discrete"].items(), colors, strict=True):
        ax.plot(N[0], N[1], "-o", color=color, lw=1.5, ms=4,
                label=f"q = {q}: $\\phi = \\pi/{q}$, $r_q$ = {out['end_radius'][q]:.3f} $r_0$")
    x = out["continuous"]
    ax.plot(x[0], x[1], color="black", lw=2.2,
            label="q = $\\infty$: $r_0 e^{-\\eta\\cot\\beta} e^{-j\\eta}$, "
                  f"$r$ = {out['continuous_end_radius']:.4f} $r_0$ at $\\eta = \\pi$")
    xc = out["continuous_conjugate"]
    ax.plot(xc[0], xc[1], color="0.5", lw=1.0, ls=":", label="its conjugate (mirror image)")
    ax.plot([0], [0], "ks", ms=4)
    ax.annotate("$\\mathbf{0}$", (0, 0), textcoords="offset points", xytext=(4, 4))
    ax.set_aspect("equal")
    ax.set_xlabel("x / $r_0$")
    ax.set_ylabel("y / $r_0$")
    ax.set_title("Fig. 4.11: discrete Michell spirals of order 3, 4, 6, 12 and $\\infty$ "
                 "(continuous),\n$q\\phi = \\pi$, $\\beta = \\pi/4$")
    ax.grid(alpha=0.25)
    ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=8.5)
    fig.tight_layout()
    return fig


def test_fig4_11_spirals():
    r = main()
    for q, N in r["discrete"].items():
        z = N[0] + 1j * N[1]
        a = r["a"][q]
        c = math.sin(SWEEP / q) / math.sin(BETA + SWEEP / q)
        # (4.1)-(4.2): r_l = a^l r0; all start at n_00 = r0 and sweep q phi = pi
        np.testing.assert_allclose(np.abs(z), R0 * a ** np.arange(q + 1), rtol=1e-13)
        assert abs(z[0] - R0) < 1e-15
        np.testing.assert_allclose(np.angle(z[-1]), -math.pi, atol=1e-12)
        # book line 3180 (mirrored): every normalised secant is -e^(j beta) times n/|n|
        secant = np.diff(z) / (c * np.abs(z[:-1]))
        np.testing.assert_allclose(secant, -np.exp(1j * BETA) * z[:-1] / np.abs(z[:-1]),
                                   atol=1e-14)
    # end radii a^q r0 (computed; a = 1/sqrt 2 for q = 4): 0.392, 0.25, 0.154, 0.088
    np.testing.assert_allclose([r["end_radius"][q] for q in ORDERS],
                               [0.3923048, 0.25, 0.1539031, 0.0877915], rtol=1e-6)
    # they fall towards the curve's end radius e^(-pi cot beta) = e^(-pi) = 0.0432 (line 2928)
    ends = np.array([r["end_radius"][q] for q in ORDERS])
    assert np.all(np.diff(ends) < 0) and np.all(ends > r["continuous_end_radius"])
    np.testing.assert_allclose(r["continuous_end_radius"], math.exp(-math.pi), rtol=1e-14)
    assert round(r["continuous_end_radius"], 4) == 0.0432


def test_fig4_11_convergence_rate():
    # ln(a^q) = -pi cot(beta) + (pi^2 / (2 q)) / sin^2(beta) + O(q^-2): the gap
    # times q tends to pi^2 for beta = pi/4 (O(1/q) from the next term: 2e-4 at q = 1e4)
    for q, tol in ((1000, 3e-3), (10000, 3e-4)):
        a = float(michell_parameters(SWEEP / q, BETA)[0])
        gap = q * math.log(a) + math.pi / math.tan(BETA)
        np.testing.assert_allclose(q * gap, math.pi ** 2, rtol=tol)


def test_fig4_11_continuous_spiral():
    r = main()
    x = r["continuous"]
    z = x[0] + 1j * x[1]
    # Sec. 4.7.5: x(eta) = r0 e^(-eta cot beta) e^(-j eta); its tangent makes beta with the radius
    eta = np.linspace(0, SWEEP, z.size)
    np.testing.assert_allclose(z, R0 * np.exp(-eta / math.tan(BETA) - 1j * eta), atol=1e-14)
    dz = np.gradient(z, eta)
    angle = np.angle(dz / -z)            # from the radius towards the origin
    np.testing.assert_allclose(np.abs(angle[1:-1]), BETA, atol=1e-4)   # finite differences
    # the conjugate is its mirror image, and both end at -e^(-pi) r0 on the x axis
    zc = r["continuous_conjugate"][0] + 1j * r["continuous_conjugate"][1]
    np.testing.assert_allclose(zc, np.conj(z), atol=1e-15)
    np.testing.assert_allclose(z[-1], -math.exp(-math.pi) * R0, atol=1e-15)
    # tangents of the spiral and its conjugate cross at 2 beta = 90 deg (book line 3225)
    assert math.isclose(2 * BETA, math.pi / 2)


def test_fig4_11_draws(tmp_path):
    from tenseg.plot import example_figure, marked_lines

    with example_figure(main, draw, tmp_path / "fig4_11.png") as (r, ax):
        drawn = marked_lines(ax, "o")
        assert len(drawn) == len(ORDERS)
        for ln, N in zip(drawn, r["discrete"].values(), strict=True):
            np.testing.assert_allclose(ln.get_xydata().T, N)
        np.testing.assert_allclose(ax.lines[len(ORDERS)].get_xydata().T, r["continuous"])
        assert "Fig. 4.11" in ax.get_title() and ax.get_legend() is not None


if __name__ == "__main__":
    print(main(sys.argv[1] if len(sys.argv) > 1 else "fig4_11_discrete_spirals.png")["end_radius"])
